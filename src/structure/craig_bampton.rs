//! Craig-Bampton reduction [2.1-2.12] of a sparse model M u'' + K u = F onto a set of interface
//! (boundary) DoFs and the fixed-interface modes up to a cut-off frequency (docs/models.md 2.2).
//!
//! With u = [u_b; u_i] and u = T [u_b; q], T = [[I, 0], [Psi, Phi]]:
//! - constraint modes Psi = -K_ii^-1 K_ib, by one sparse Cholesky factorisation of K_ii;
//! - fixed-interface modes Phi (mass-normalised, K_ii Phi = M_ii Phi Omega^2), by block Lanczos
//!   on K_ii^-1 M_ii with the same factorisation (`eigen`);
//! - M_CB = T^T M T = [[M_bb', M_bk], [M_kb, I]], K_CB = T^T K T = [[K_bb + K_bi Psi, 0],
//!   [0, Omega^2]].
//!
//! An interface DoF may lie along any axis at a node (an actuator's line of action): the node's
//! three translations are first rotated into a frame whose first axes are the requested ones
//! (an orthogonal change of coordinates, so the model is the same), and the rotated DoFs are
//! the interface.

use std::collections::BTreeMap;

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::eigen::{lowest_modes_factored, LanczosOptions};
use super::StructureError;
use crate::sparse::{SparseMatrix, Triplets};

/// One interface DoF of a reduction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InterfaceDof {
    /// A row of the model as it stands.
    Row(usize),
    /// The translation along `axis` (normalised here) of the node whose x, y, z translations are
    /// the rows `translations`.
    Along { translations: [usize; 3], axis: Vector3<f64> },
}

/// A Craig-Bampton model: interface DoFs first (in the order they were asked for), then the
/// fixed-interface modal coordinates.
#[derive(Debug, Clone)]
pub struct CraigBampton {
    /// M_CB [2.9], (b + k) x (b + k).
    pub mass: DMatrix<f64>,
    /// K_CB [2.10], (b + k) x (b + k).
    pub stiffness: DMatrix<f64>,
    pub interface: Vec<InterfaceDof>,
    /// Frequencies of the fixed-interface modes kept, Hz.
    pub frequencies: Vec<f64>,
    frame: Frames,
    interior: Vec<usize>,
    boundary: Vec<usize>,
    constraint_modes: DMatrix<f64>,
    fixed_interface_modes: DMatrix<f64>,
    interior_mass: SparseMatrix,
}

/// The local frames of the nodes that carry interface DoFs along an axis: rows (x, y, z) and an
/// orthonormal R whose columns are the local axes (u_global = R u_local).
#[derive(Debug, Clone, Default)]
struct Frames {
    frames: Vec<([usize; 3], Matrix3<f64>)>,
}

impl Frames {
    /// Builds one frame per node from the requested axes: they must be at most three and
    /// mutually orthogonal at a node; the frame is completed by Gram-Schmidt. Returns the frames
    /// and, for every interface DoF, its row in the rotated model.
    fn new(interface: &[InterfaceDof], size: usize) -> Result<(Frames, Vec<usize>), StructureError> {
        let mut axes: BTreeMap<[usize; 3], Vec<Vector3<f64>>> = BTreeMap::new();
        let in_range = |row: usize| {
            if row < size {
                Ok(row)
            } else {
                Err(StructureError::Interface(format!("row {row} does not exist: the model has {size} DoFs")))
            }
        };
        for dof in interface {
            if let InterfaceDof::Along { translations, axis } = dof {
                for &row in translations {
                    in_range(row)?;
                }
                let norm = axis.norm();
                if !(norm > 0.0 && norm.is_finite()) {
                    return Err(StructureError::Interface(format!(
                        "the axis {axis:?} at rows {translations:?} has no direction"
                    )));
                }
                axes.entry(*translations).or_default().push(axis / norm);
            }
        }
        let mut frames = Vec::new();
        for (translations, given) in &axes {
            if given.len() > 3 {
                return Err(StructureError::Interface(format!("more than three axes at rows {translations:?}")));
            }
            for (a, first) in given.iter().enumerate() {
                for second in &given[a + 1..] {
                    if first.dot(second).abs() > 1e-9 {
                        return Err(StructureError::Interface(format!(
                            "the axes {first:?} and {second:?} at rows {translations:?} are not orthogonal"
                        )));
                    }
                }
            }
            let mut columns: Vec<Vector3<f64>> = given.clone();
            for candidate in [Vector3::x(), Vector3::y(), Vector3::z()] {
                if columns.len() == 3 {
                    break;
                }
                let mut v = candidate;
                for c in &columns {
                    v -= c * c.dot(&v);
                }
                if v.norm() > 0.1 {
                    columns.push(v.normalize());
                }
            }
            frames.push((*translations, Matrix3::from_columns(&columns)));
        }
        // Interface rows: a Row stays; an Along is the k-th local axis of its node, stored at the
        // node's k-th translation row.
        let mut used: BTreeMap<[usize; 3], usize> = BTreeMap::new();
        let mut rows = Vec::with_capacity(interface.len());
        for dof in interface {
            rows.push(match dof {
                InterfaceDof::Row(row) => in_range(*row)?,
                InterfaceDof::Along { translations, .. } => {
                    let k = used.entry(*translations).or_insert(0);
                    *k += 1;
                    translations[*k - 1]
                }
            });
        }
        let mut seen = std::collections::BTreeSet::new();
        for (dof, row) in interface.iter().zip(&rows) {
            if !seen.insert(*row) {
                return Err(StructureError::Interface(format!("{dof:?} names row {row} a second time")));
            }
        }
        Ok((Frames { frames }, rows))
    }

    /// For every row, the rows and coefficients it spreads to in the rotated model:
    /// u_global[row] = sum R[d, l] u_local[rows[l]].
    fn spread(&self, size: usize) -> Vec<Vec<(usize, f64)>> {
        let mut map: Vec<Vec<(usize, f64)>> = (0..size).map(|i| vec![(i, 1.0)]).collect();
        for (rows, r) in &self.frames {
            for d in 0..3 {
                map[rows[d]] = (0..3).map(|l| (rows[l], r[(d, l)])).filter(|(_, c)| *c != 0.0).collect();
            }
        }
        map
    }

    /// R^T A R of a square matrix given as triplets.
    fn rotate_matrix(&self, a: &Triplets) -> Triplets {
        if self.frames.is_empty() {
            return a.clone();
        }
        let map = self.spread(a.rows);
        let mut out = Triplets::new(a.rows, a.cols);
        for &(i, j, v) in &a.entries {
            for &(ri, ci) in &map[i] {
                for &(rj, cj) in &map[j] {
                    out.entries.push((ri, rj, ci * v * cj));
                }
            }
        }
        out
    }

    /// R^T u for full-size vectors (columns).
    fn to_local(&self, u: &DMatrix<f64>) -> DMatrix<f64> {
        let mut out = u.clone();
        for (rows, r) in &self.frames {
            for c in 0..u.ncols() {
                let global = Vector3::new(u[(rows[0], c)], u[(rows[1], c)], u[(rows[2], c)]);
                let local = r.transpose() * global;
                for l in 0..3 {
                    out[(rows[l], c)] = local[l];
                }
            }
        }
        out
    }

    /// R u_local for full-size vectors (columns).
    fn to_global(&self, u: &DMatrix<f64>) -> DMatrix<f64> {
        let mut out = u.clone();
        for (rows, r) in &self.frames {
            for c in 0..u.ncols() {
                let global = r * Vector3::new(u[(rows[0], c)], u[(rows[1], c)], u[(rows[2], c)]);
                for d in 0..3 {
                    out[(rows[d], c)] = global[d];
                }
            }
        }
        out
    }
}

/// The block of `a` on the listed rows and columns (positions given by `row_of` / `col_of`,
/// usize::MAX where a row is not in the block).
fn block(a: &Triplets, row_of: &[usize], rows: usize, col_of: &[usize], cols: usize) -> Triplets {
    let mut out = Triplets::new(rows, cols);
    for &(i, j, v) in &a.entries {
        let (r, c) = (row_of[i], col_of[j]);
        if r != usize::MAX && c != usize::MAX {
            out.entries.push((r, c, v));
        }
    }
    out
}

fn sparse(matrix: &'static str, t: &Triplets) -> Result<SparseMatrix, StructureError> {
    SparseMatrix::from_triplets(t).map_err(|source| StructureError::Matrix { matrix, source })
}

/// Refuses a stiffness or mass matrix that is not square, not finite or not symmetric.
pub fn check_symmetric(matrix: &'static str, a: &Triplets) -> Result<SparseMatrix, StructureError> {
    if a.rows != a.cols {
        return Err(StructureError::Matrix {
            matrix,
            source: crate::sparse::SparseError::NotSquare { rows: a.rows, cols: a.cols },
        });
    }
    let s = sparse(matrix, a)?;
    let asymmetry = s.asymmetry();
    if asymmetry > 1e-9 {
        return Err(StructureError::Parameter {
            name: matrix,
            value: asymmetry,
            reason: "is not symmetric (the value is the largest |A - A^T| relative to the largest |A|)",
        });
    }
    Ok(s)
}

/// Refuses a mass matrix that is not symmetric positive definite (a DoF without mass, a
/// negative mass, a sign error), naming which.
pub fn check_mass(a: &Triplets) -> Result<SparseMatrix, StructureError> {
    let s = check_symmetric("mass matrix", a)?;
    s.cholesky().map_err(|source| StructureError::Matrix {
        matrix: "mass matrix (a DoF without mass, or a negative mass?)",
        source,
    })?;
    Ok(s)
}

impl CraigBampton {
    /// Reduces (K, M) onto `interface` and the fixed-interface modes below
    /// `options.max_frequency`.
    pub fn reduce(
        stiffness: &Triplets,
        mass: &Triplets,
        interface: &[InterfaceDof],
        options: &LanczosOptions,
    ) -> Result<Self, StructureError> {
        check_symmetric("stiffness matrix", stiffness)?;
        check_mass(mass)?;
        let n = stiffness.rows;
        if mass.rows != n {
            return Err(StructureError::Parameter {
                name: "mass matrix size",
                value: mass.rows as f64,
                reason: "differs from the stiffness matrix's",
            });
        }
        if interface.is_empty() || interface.len() >= n {
            return Err(StructureError::Interface(format!(
                "{} interface DoFs for a model of {n}: at least one, and fewer than the model has",
                interface.len()
            )));
        }
        let (frame, boundary) = Frames::new(interface, n)?;
        let (k, m) = (frame.rotate_matrix(stiffness), frame.rotate_matrix(mass));

        let mut position = vec![usize::MAX; n];
        for (b, &row) in boundary.iter().enumerate() {
            position[row] = b;
        }
        let mut interior_of = vec![usize::MAX; n];
        let interior: Vec<usize> = (0..n).filter(|&row| position[row] == usize::MAX).collect();
        for (i, &row) in interior.iter().enumerate() {
            interior_of[row] = i;
        }
        let (nb, ni) = (boundary.len(), interior.len());
        let k_ii = sparse("interior stiffness", &block(&k, &interior_of, ni, &interior_of, ni))?;
        let m_ii = sparse("interior mass", &block(&m, &interior_of, ni, &interior_of, ni))?;
        // The coupling blocks are dense anyway once multiplied into Psi: build them so, once.
        let k_ib = block(&k, &interior_of, ni, &position, nb).to_dense();
        let m_ib = block(&m, &interior_of, ni, &position, nb).to_dense();
        let k_bb = block(&k, &position, nb, &position, nb).to_dense();
        let m_bb = block(&m, &position, nb, &position, nb).to_dense();

        let factor = k_ii.cholesky().map_err(|source| StructureError::Matrix {
            matrix: "interior stiffness K_ii (does the interface restrain every rigid-body motion?)",
            source,
        })?;
        // [2.4] Psi = -K_ii^-1 K_ib
        let mut psi = -&k_ib;
        factor.solve_in_place(&mut psi);
        // [2.5-2.6] fixed-interface modes
        let modes = lowest_modes_factored(&k_ii, &m_ii, &factor, options)?;
        let phi = modes.shapes;
        let nk = phi.ncols();

        // [2.9] M_CB; K_CB [2.10]
        let m_ii_psi = m_ii.mul_dense(&psi);
        let coupling = &m_ib + &m_ii_psi; // M_ib + M_ii Psi
        let m_bb_cb = &m_bb + m_ib.tr_mul(&psi) + psi.tr_mul(&coupling);
        let m_kb = phi.tr_mul(&coupling);
        let k_bb_cb = &k_bb + k_ib.tr_mul(&psi);
        let size = nb + nk;
        let mut mass_cb = DMatrix::zeros(size, size);
        let mut stiffness_cb = DMatrix::zeros(size, size);
        mass_cb.view_mut((0, 0), (nb, nb)).copy_from(&((&m_bb_cb + m_bb_cb.transpose()) * 0.5));
        mass_cb.view_mut((nb, 0), (nk, nb)).copy_from(&m_kb);
        mass_cb.view_mut((0, nb), (nb, nk)).copy_from(&m_kb.transpose());
        mass_cb.view_mut((nb, nb), (nk, nk)).fill_with_identity();
        stiffness_cb.view_mut((0, 0), (nb, nb)).copy_from(&((&k_bb_cb + k_bb_cb.transpose()) * 0.5));
        for (j, f) in modes.frequencies.iter().enumerate() {
            stiffness_cb[(nb + j, nb + j)] = (2.0 * std::f64::consts::PI * f).powi(2);
        }
        Ok(CraigBampton {
            mass: mass_cb,
            stiffness: stiffness_cb,
            interface: interface.to_vec(),
            frequencies: modes.frequencies,
            frame,
            interior,
            boundary,
            constraint_modes: psi,
            fixed_interface_modes: phi,
            interior_mass: m_ii,
        })
    }

    pub fn boundary_len(&self) -> usize {
        self.boundary.len()
    }

    pub fn modal_len(&self) -> usize {
        self.frequencies.len()
    }

    /// Modal damping [[0, 0], [0, diag(2 xi w_k)]] (docs/models.md 2.2).
    pub fn modal_damping(&self, xi: f64) -> DMatrix<f64> {
        let (nb, size) = (self.boundary_len(), self.mass.nrows());
        let mut damping = DMatrix::zeros(size, size);
        for (j, f) in self.frequencies.iter().enumerate() {
            damping[(nb + j, nb + j)] = 2.0 * xi * 2.0 * std::f64::consts::PI * f;
        }
        damping
    }

    /// Physical displacements (one column each, rows of the original model) from CB
    /// coordinates: u = T [u_b; q], back in the original axes.
    pub fn expand(&self, coordinates: &DMatrix<f64>) -> DMatrix<f64> {
        let nb = self.boundary_len();
        let n = self.boundary.len() + self.interior.len();
        let (u_b, q) = (coordinates.rows(0, nb), coordinates.rows(nb, self.modal_len()));
        let u_i = &self.constraint_modes * u_b + &self.fixed_interface_modes * q;
        let mut local = DMatrix::zeros(n, coordinates.ncols());
        for (b, &row) in self.boundary.iter().enumerate() {
            local.row_mut(row).copy_from(&u_b.row(b));
        }
        for (i, &row) in self.interior.iter().enumerate() {
            local.row_mut(row).copy_from(&u_i.row(i));
        }
        self.frame.to_global(&local)
    }

    /// The rows of T for physical DoFs `rows` of the original model (original axes):
    /// u[rows] = recovery(rows) [u_b; q]. This is how a DoF outside the interface (a sensor) is
    /// observed.
    pub fn recovery(&self, rows: &[usize]) -> Result<DMatrix<f64>, StructureError> {
        let (nb, nk) = (self.boundary_len(), self.modal_len());
        let n = nb + self.interior.len();
        let mut boundary_of = vec![usize::MAX; n];
        for (b, &row) in self.boundary.iter().enumerate() {
            boundary_of[row] = b;
        }
        let mut interior_of = vec![usize::MAX; n];
        for (i, &row) in self.interior.iter().enumerate() {
            interior_of[row] = i;
        }
        // A row of T in the rotated (local) coordinates.
        let local_row = |row: usize| -> DMatrix<f64> {
            let mut out = DMatrix::zeros(1, nb + nk);
            if boundary_of[row] != usize::MAX {
                out[(0, boundary_of[row])] = 1.0;
            } else {
                let i = interior_of[row];
                out.view_mut((0, 0), (1, nb)).copy_from(&self.constraint_modes.row(i));
                out.view_mut((0, nb), (1, nk)).copy_from(&self.fixed_interface_modes.row(i));
            }
            out
        };
        let spread = self.frame.spread(n);
        let mut out = DMatrix::zeros(rows.len(), nb + nk);
        for (k, &row) in rows.iter().enumerate() {
            if row >= n {
                return Err(StructureError::Interface(format!("row {row} does not exist: the model has {n} DoFs")));
            }
            for &(local, coefficient) in &spread[row] {
                let contribution = local_row(local) * coefficient;
                let mut target = out.row_mut(k);
                target += contribution.row(0);
            }
        }
        Ok(out)
    }

    /// CB coordinates of physical displacement fields (the inverse of `expand` on the span of
    /// T; elsewhere its M-orthogonal projection on the modes): u_b from the interface rows,
    /// q = Phi^T M_ii (u_i - Psi u_b). Used for the rigid-body vectors of effective masses.
    pub fn coordinates_of(&self, physical: &DMatrix<f64>) -> DMatrix<f64> {
        let local = self.frame.to_local(physical);
        let (nb, nk, cols) = (self.boundary_len(), self.modal_len(), physical.ncols());
        let u_b = DMatrix::from_fn(nb, cols, |b, c| local[(self.boundary[b], c)]);
        let u_i = DMatrix::from_fn(self.interior.len(), cols, |i, c| local[(self.interior[i], c)]);
        let q = self.fixed_interface_modes.transpose()
            * self.interior_mass.mul_dense(&(u_i - &self.constraint_modes * &u_b));
        let mut out = DMatrix::zeros(nb + nk, cols);
        out.rows_mut(0, nb).copy_from(&u_b);
        out.rows_mut(nb, nk).copy_from(&q);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::assembly::FeModel;
    use crate::structure::elements::{Material, Section};
    use crate::structure::modal::dense_modes;

    /// A small frame: a square of beams on four springs with corner masses, every DoF free
    /// except the spring feet.
    fn frame_model() -> (Triplets, Triplets, Vec<[usize; 3]>) {
        let material = Material::aisi_316();
        let mut model = FeModel::new();
        let corners: Vec<Vector3<f64>> = [(-0.5, -0.4), (0.5, -0.4), (0.5, 0.4), (-0.5, 0.4)]
            .iter()
            .map(|&(x, y)| Vector3::new(x, y, 0.5))
            .collect();
        let corner_nodes: Vec<usize> = corners.iter().map(|&p| model.add_node(p)).collect();
        for k in 0..4 {
            let (a, b) = (corner_nodes[k], corner_nodes[(k + 1) % 4]);
            let mut previous = a;
            for s in 1..4 {
                let node = model.add_node(corners[k] + (corners[(k + 1) % 4] - corners[k]) * (s as f64 / 4.0));
                model.add_beam(previous, node, Vector3::z(), material, Section::tube(0.05, 0.004)).unwrap();
                previous = node;
            }
            model.add_beam(previous, b, Vector3::z(), material, Section::tube(0.05, 0.004)).unwrap();
        }
        for &c in &corner_nodes {
            model.add_point_mass(c, 20.0, Vector3::new(0.05, 0.05, 0.05)).unwrap();
            let foot = model.add_node(model.nodes()[c] - Vector3::new(0.0, 0.0, 0.5));
            model.add_spring(foot, c, [3e3, 3e3, 1e4, 50.0, 50.0, 50.0], Matrix3::identity()).unwrap();
            model.fix(foot, &[0, 1, 2, 3, 4, 5]).unwrap();
        }
        let assembled = model.assemble().unwrap();
        let triples = corner_nodes.iter().map(|&c| [0, 1, 2].map(|d| assembled.row(c, d).unwrap())).collect();
        (assembled.stiffness, assembled.mass, triples)
    }

    /// With every fixed-interface mode kept, T is square and invertible: the CB model has the
    /// full model's frequencies exactly, whatever the interface (here along skew axes too).
    #[test]
    fn with_every_mode_kept_the_reduction_is_exact() {
        let (k, m, corners) = frame_model();
        let full = dense_modes(&k.to_dense(), &m.to_dense()).unwrap();
        let skew = Vector3::new(1.0, 1.0, 1.0);
        let interface = vec![
            InterfaceDof::Along { translations: corners[0], axis: skew },
            InterfaceDof::Along { translations: corners[0], axis: Vector3::new(1.0, -1.0, 0.0) },
            InterfaceDof::Along { translations: corners[1], axis: Vector3::z() },
            InterfaceDof::Row(corners[2][0]),
            InterfaceDof::Row(corners[3][2]),
        ];
        let options = LanczosOptions { max_frequency: 1e9, ..LanczosOptions::default() };
        let cb = CraigBampton::reduce(&k, &m, &interface, &options).unwrap();
        assert_eq!(cb.boundary_len() + cb.modal_len(), k.rows);
        let reduced = dense_modes(&cb.stiffness, &cb.mass).unwrap();
        for (ours, reference) in reduced.frequencies.iter().zip(&full.frequencies) {
            assert!((ours / reference - 1.0).abs() < 1e-8, "{ours} vs {reference}");
        }
        // The skew interface coordinate is the displacement along that axis: expand a unit
        // value and read it back along the axis (the second interface axis there stays at 0; the
        // third, interior, direction follows the constraint mode).
        let mut unit = DMatrix::zeros(cb.mass.nrows(), 1);
        unit[(0, 0)] = 1.0;
        let u = cb.expand(&unit);
        let at_corner = Vector3::new(u[(corners[0][0], 0)], u[(corners[0][1], 0)], u[(corners[0][2], 0)]);
        assert!((at_corner.dot(&skew.normalize()) - 1.0).abs() < 1e-12, "{at_corner:?}");
        assert!(at_corner.dot(&Vector3::new(1.0, -1.0, 0.0)).abs() < 1e-12, "{at_corner:?}");
        // recovery gives the rows of expand.
        let rows = [corners[0][0], corners[0][2], corners[2][1], 5, 17];
        let recovered = cb.recovery(&rows).unwrap() * &unit;
        for (k, &row) in rows.iter().enumerate() {
            assert!((recovered[(k, 0)] - u[(row, 0)]).abs() < 1e-12, "row {row}");
        }
        assert!(cb.recovery(&[k.rows]).is_err());
        // coordinates_of inverts expand.
        let coordinates = DMatrix::from_fn(cb.mass.nrows(), 2, |i, j| ((3 * i + 5 * j) % 7) as f64 - 3.0);
        assert!((cb.coordinates_of(&cb.expand(&coordinates)) - &coordinates).amax() < 1e-9);
    }

    /// With no modes kept the CB model is Guyan's: K_bb - K_bi K_ii^-1 K_ib, computed densely.
    #[test]
    fn without_modes_it_is_the_guyan_reduction() {
        let (k, m, corners) = frame_model();
        let interface: Vec<InterfaceDof> =
            corners.iter().flat_map(|t| t.iter().map(|&r| InterfaceDof::Row(r))).collect();
        let options = LanczosOptions { max_frequency: 1e-6, ..LanczosOptions::default() };
        let cb = CraigBampton::reduce(&k, &m, &interface, &options).unwrap();
        assert_eq!(cb.modal_len(), 0);
        let kd = k.to_dense();
        let b: Vec<usize> = corners.iter().flatten().copied().collect();
        let i: Vec<usize> = (0..k.rows).filter(|r| !b.contains(r)).collect();
        let pick =
            |rows: &[usize], cols: &[usize]| DMatrix::from_fn(rows.len(), cols.len(), |r, c| kd[(rows[r], cols[c])]);
        let guyan = pick(&b, &b) - pick(&b, &i) * pick(&i, &i).try_inverse().unwrap() * pick(&i, &b);
        assert!((&cb.stiffness - &guyan).amax() < 1e-9 * guyan.amax());
    }

    /// The CB frequencies converge to the full model's from above as the cut-off rises.
    #[test]
    fn frequencies_converge_from_above_as_modes_are_added() {
        let (k, m, corners) = frame_model();
        let full = dense_modes(&k.to_dense(), &m.to_dense()).unwrap();
        let interface: Vec<InterfaceDof> = corners.iter().map(|t| InterfaceDof::Row(t[2])).collect();
        let mut previous_error = f64::INFINITY;
        for cut_off in [50.0, 200.0, 1000.0] {
            let cb = CraigBampton::reduce(
                &k,
                &m,
                &interface,
                &LanczosOptions { max_frequency: cut_off, ..LanczosOptions::default() },
            )
            .unwrap();
            let reduced = dense_modes(&cb.stiffness, &cb.mass).unwrap();
            let mut worst = 0.0f64;
            for (ours, reference) in reduced.frequencies.iter().zip(&full.frequencies).take(8) {
                assert!(*ours >= reference * (1.0 - 1e-9), "{ours} below {reference}");
                worst = worst.max(ours / reference - 1.0);
            }
            assert!(worst <= previous_error, "{worst} after {previous_error}");
            previous_error = worst;
        }
        assert!(previous_error < 1e-3, "{previous_error}");
    }

    #[test]
    fn bad_interfaces_and_matrices_are_refused_with_reasons() {
        let (k, m, corners) = frame_model();
        let options = LanczosOptions::default();
        let message = |interface: &[InterfaceDof], k: &Triplets| {
            CraigBampton::reduce(k, &m, interface, &options).unwrap_err().to_string()
        };
        assert!(message(&[InterfaceDof::Row(k.rows)], &k).contains("does not exist"));
        assert!(message(&[InterfaceDof::Row(3), InterfaceDof::Row(3)], &k).contains("second time"));
        let oblique = [
            InterfaceDof::Along { translations: corners[0], axis: Vector3::x() },
            InterfaceDof::Along { translations: corners[0], axis: Vector3::new(1.0, 1.0, 0.0) },
        ];
        assert!(message(&oblique, &k).contains("not orthogonal"));
        let mut skew = k.clone();
        skew.entries.push((0, 1, 1e3));
        assert!(message(&[InterfaceDof::Row(0)], &skew).contains("not symmetric"));
        let mut negative = m.clone();
        negative.entries.push((4, 4, -1e3));
        let error = CraigBampton::reduce(&k, &negative, &[InterfaceDof::Row(0)], &options).unwrap_err().to_string();
        assert!(error.contains("mass matrix") && error.contains("not positive definite"), "{error}");
    }
}
