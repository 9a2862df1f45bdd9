//! Ground excitation, condensation and frequency responses of structural models: the feet tied
//! to one vertical ground DoF, the large-mass method on it (docs/models.md 2.7), the 14-DoF condensed
//! model of docs/models.md 2.8, and transmissibilities by a sparse direct solve per frequency [2.23],
//! with or without the large mass.

use nalgebra::{Complex, DMatrix};

use super::craig_bampton::{CraigBampton, InterfaceDof};
use super::eigen::LanczosOptions;
use super::StructureError;
use crate::sparse::{SparseError, Triplets};

/// A model after `tie`: its matrices and where the rows went.
#[derive(Debug, Clone, PartialEq)]
pub struct Tied {
    pub stiffness: Triplets,
    pub mass: Triplets,
    /// The new row of every old row (None where it was held).
    pub row_of: Vec<Option<usize>>,
    /// The row of the tied DoF.
    pub tied: usize,
}

/// Ties the rows `tie` into one DoF (they move as one: a rigid link along them, T^T K T with
/// T's column of ones) and holds the rows `hold` (removed). The tied DoF comes last.
pub fn tie(stiffness: &Triplets, mass: &Triplets, tie: &[usize], hold: &[usize]) -> Result<Tied, StructureError> {
    let n = stiffness.rows;
    if tie.is_empty() {
        return Err(StructureError::Interface("nothing to tie".into()));
    }
    for &row in tie.iter().chain(hold) {
        if row >= n {
            return Err(StructureError::Interface(format!("row {row} does not exist: the model has {n} DoFs")));
        }
    }
    let mut row_of: Vec<Option<usize>> = vec![None; n];
    let mut next = 0;
    for (row, slot) in row_of.iter_mut().enumerate() {
        if !tie.contains(&row) && !hold.contains(&row) {
            *slot = Some(next);
            next += 1;
        }
    }
    let tied = next;
    for &row in tie {
        row_of[row] = Some(tied);
    }
    let map = |t: &Triplets| {
        let mut out = Triplets::new(tied + 1, tied + 1);
        out.entries.extend(t.entries.iter().filter_map(|&(i, j, v)| Some((row_of[i]?, row_of[j]?, v))));
        out
    };
    Ok(Tied { stiffness: map(stiffness), mass: map(mass), row_of, tied })
}

/// How the ground DoF is driven in a transmissibility.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GroundMotion {
    /// Enforced motion: the ground row is prescribed and moved to the right-hand side (exact).
    Enforced,
    /// The large-mass method (docs/models.md 2.7): `mass` added on the ground DoF, tied to a fixed
    /// point by the soft spring `spring`, driven by the force mass x acceleration.
    LargeMass { mass: f64, spring: f64 },
}

/// Transmissibilities u_out / u_ground (= a_out / a_ground) of (K (1 + j eta) - w^2 M) u = F at
/// each frequency [2.23], with structural damping eta (docs/models.md 2.5, frequency domain only),
/// by faer's sparse LU of the complex dynamic stiffness. Rows are outputs, columns frequencies.
pub fn transmissibility(
    stiffness: &Triplets,
    mass: &Triplets,
    eta: f64,
    ground: usize,
    outputs: &[usize],
    frequencies: &[f64],
    motion: GroundMotion,
) -> Result<DMatrix<Complex<f64>>, StructureError> {
    use faer::linalg::solvers::Solve;
    let n = stiffness.rows;
    if ground >= n || outputs.iter().any(|&o| o >= n || o == ground) {
        return Err(StructureError::Interface(format!(
            "ground row {ground} or an output row {outputs:?} is outside the model's {n} DoFs (or is the ground)"
        )));
    }
    let mut response = DMatrix::from_element(outputs.len(), frequencies.len(), Complex::new(0.0, 0.0));
    let mut symbolic: Option<faer::sparse::linalg::solvers::SymbolicLu<usize>> = None;
    for (column, &f) in frequencies.iter().enumerate() {
        let w2 = (2.0 * std::f64::consts::PI * f).powi(2);
        let mut entries = Vec::with_capacity(stiffness.entries.len() + mass.entries.len() + 1);
        let (keep, rhs_row): (Box<dyn Fn(usize) -> Option<usize>>, usize) = match motion {
            GroundMotion::Enforced => (
                Box::new(move |i: usize| if i == ground { None } else { Some(if i > ground { i - 1 } else { i }) }),
                usize::MAX,
            ),
            GroundMotion::LargeMass { .. } => (Box::new(Some), ground),
        };
        let size = if rhs_row == usize::MAX { n - 1 } else { n };
        let mut rhs = vec![Complex::new(0.0, 0.0); size];
        {
            let mut add = |i: usize, j: usize, value: Complex<f64>| match (keep(i), keep(j)) {
                (Some(r), Some(c)) => entries.push(faer::sparse::Triplet::new(r, c, value)),
                (Some(r), None) => rhs[r] -= value, // the enforced unit ground displacement
                _ => {}
            };
            for &(i, j, v) in &stiffness.entries {
                add(i, j, Complex::new(v, eta * v));
            }
            for &(i, j, v) in &mass.entries {
                add(i, j, Complex::new(-w2 * v, 0.0));
            }
            if let GroundMotion::LargeMass { mass: m0, spring } = motion {
                add(ground, ground, Complex::new(spring - w2 * m0, 0.0));
            }
        }
        if let GroundMotion::LargeMass { mass: m0, .. } = motion {
            rhs[ground] = Complex::new(m0, 0.0);
        }
        let a = faer::sparse::SparseColMat::<usize, Complex<f64>>::try_new_from_triplets(size, size, &entries)
            .map_err(|_| StructureError::Matrix { matrix: "dynamic stiffness", source: SparseError::OutOfMemory })?;
        // The pattern is the same at every frequency: one symbolic factorisation serves all.
        if symbolic.is_none() {
            symbolic = Some(faer::sparse::linalg::solvers::SymbolicLu::try_new(a.symbolic()).map_err(|_| {
                StructureError::Matrix { matrix: "dynamic stiffness", source: SparseError::OutOfMemory }
            })?);
        }
        let pattern = symbolic
            .clone()
            .ok_or(StructureError::Matrix { matrix: "dynamic stiffness", source: SparseError::OutOfMemory })?;
        let lu = faer::sparse::linalg::solvers::Lu::try_new_with_symbolic(pattern, a.as_ref()).map_err(|_| {
            StructureError::Matrix {
                matrix: "dynamic stiffness (singular at this frequency)",
                source: SparseError::NotPositiveDefinite,
            }
        })?;
        let mut x = faer::Mat::<Complex<f64>>::from_fn(size, 1, |i, _| rhs[i]);
        lu.solve_in_place(x.as_mut());
        let u_ground = if rhs_row == usize::MAX { Complex::new(1.0, 0.0) } else { x[(ground, 0)] };
        for (k, &o) in outputs.iter().enumerate() {
            let row = keep(o).unwrap_or(o);
            response[(k, column)] = x[(row, 0)] / u_ground;
        }
    }
    Ok(response)
}

/// The condensed model of docs/models.md 2.8: a Craig-Bampton model whose interface is the listed
/// physical DoFs (MPLAT, VIBISIO and ground vertical) and whose modal part is the
/// fixed-interface modes that take the largest share of the interface's rigid vertical motion.
#[derive(Debug, Clone)]
pub struct Condensed {
    pub stiffness: DMatrix<f64>,
    pub mass: DMatrix<f64>,
    /// Frequencies of the modal DoFs kept, Hz.
    pub frequencies: Vec<f64>,
}

/// Condenses (K, M) onto `physical` rows and `modes` fixed-interface modes, chosen by the
/// effective mass L_k^2 of their coupling to a rigid motion of the interface (L = M_kb 1).
pub fn condense(
    stiffness: &Triplets,
    mass: &Triplets,
    physical: &[usize],
    modes: usize,
    max_frequency: f64,
) -> Result<Condensed, StructureError> {
    let interface: Vec<InterfaceDof> = physical.iter().map(|&r| InterfaceDof::Row(r)).collect();
    let cb = CraigBampton::reduce(
        stiffness,
        mass,
        &interface,
        &LanczosOptions { max_frequency, ..LanczosOptions::default() },
    )?;
    let (nb, nk) = (cb.boundary_len(), cb.modal_len());
    if nk < modes {
        return Err(StructureError::Parameter {
            name: "modal DoFs",
            value: modes as f64,
            reason: "exceed the fixed-interface modes below max_frequency",
        });
    }
    let coupling: Vec<f64> = (0..nk).map(|k| (0..nb).map(|b| cb.mass[(nb + k, b)]).sum::<f64>().powi(2)).collect();
    let mut order: Vec<usize> = (0..nk).collect();
    order.sort_by(|&a, &b| coupling[b].total_cmp(&coupling[a]));
    let mut chosen: Vec<usize> = order.into_iter().take(modes).collect();
    chosen.sort_unstable();
    let keep: Vec<usize> = (0..nb).chain(chosen.iter().map(|k| nb + k)).collect();
    let pick = |a: &DMatrix<f64>| DMatrix::from_fn(keep.len(), keep.len(), |i, j| a[(keep[i], keep[j])]);
    Ok(Condensed {
        stiffness: pick(&cb.stiffness),
        mass: pick(&cb.mass),
        frequencies: chosen.iter().map(|&k| cb.frequencies[k]).collect(),
    })
}
