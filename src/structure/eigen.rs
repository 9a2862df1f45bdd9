//! The lowest natural frequencies and mass-normalised modes of a large sparse model,
//! K phi = w^2 M phi, up to a cut-off frequency: the fixed-interface modes of a Craig-Bampton
//! reduction (docs/models.md 2.2) and the reference modes of a full model.
//!
//! Method: block Lanczos on the shift-inverted operator K^-1 M (shift 0), which is symmetric in
//! the M inner product and whose largest eigenvalues theta = 1/w^2 are the lowest modes
//! (Ericsson & Ruhe, "The spectral transformation Lanczos method", Math. Comp. 35, 1980;
//! Grimes, Lewis & Simon, "A shifted block Lanczos algorithm", SIAM J. Matrix Anal. Appl. 15,
//! 1994, the method of Nastran's Lanczos). Every new block is orthogonalised twice against the
//! whole basis (full reorthogonalisation, so no spurious copies appear), and a block of several
//! vectors finds the repeated frequencies of a symmetric structure, which one vector cannot.
//! faer supplies the sparse Cholesky factorisation; it offers no sparse eigensolver, so the
//! iteration is written here.
//!
//! Because the shift is 0, K must be positive definite: every rigid-body motion restrained.
//! A singular M (DoFs without mass) is fine: they are condensed statically by K^-1 M.

use nalgebra::DMatrix;

use super::modal::Modes;
use super::StructureError;
use crate::sparse::{SparseCholesky, SparseMatrix};

/// What the eigensolver computes and how hard it tries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LanczosOptions {
    /// Every mode up to this frequency, Hz.
    pub max_frequency: f64,
    /// Vectors per Lanczos block; at least the largest multiplicity expected (3 for a model
    /// with three-fold symmetry).
    pub block_size: usize,
    /// Converged when the residual of a Ritz value is below this fraction of it.
    pub tolerance: f64,
    /// The largest Krylov basis before the solver gives up.
    pub max_basis: usize,
    /// Seed of the starting block (same seed, same bits).
    pub seed: u64,
}

impl Default for LanczosOptions {
    fn default() -> Self {
        LanczosOptions { max_frequency: 500.0, block_size: 6, tolerance: 1e-10, max_basis: 4000, seed: 1 }
    }
}

/// A converged mode set is accepted only if every mode's backward error
/// ||K phi - w^2 M phi|| / ((||K|| + w^2 ||M||) ||phi||) is below this. (Relative to ||K phi||
/// instead, a low isolator mode of a model with stiff steel members would look inaccurate: its
/// K phi is a small difference of large terms.)
const ACCEPTED_RESIDUAL: f64 = 1e-10;

/// Ritz values down to this fraction of the cut-off's theta (frequencies up to 1.118 times the
/// cut-off) must have converged, and one beyond it, before the iteration stops: Ritz values
/// converge from the end of the spectrum inwards, so a mode just below the cut-off whose Ritz
/// value is still climbing towards it is not missed.
const SAFETY: f64 = 0.8;

/// Deterministic uniform numbers in [-1, 1] for the starting block (SplitMix64).
struct StartVectors(u64);

impl StartVectors {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The Krylov basis Q (M-orthonormal columns) and M Q, grown in blocks.
struct Basis {
    q: DMatrix<f64>,
    mq: DMatrix<f64>,
    len: usize,
}

impl Basis {
    fn new(n: usize, capacity: usize) -> Self {
        Basis { q: DMatrix::zeros(n, capacity), mq: DMatrix::zeros(n, capacity), len: 0 }
    }

    /// Removes from w its M-projection on the basis, twice ("twice is enough", Kahan-Parlett),
    /// and returns the coefficients Q^T M w. The two products are faer's blocked matrix
    /// products on the basis in place: this is where a Lanczos step spends its time.
    fn orthogonalise(&self, w: &mut DMatrix<f64>) -> DMatrix<f64> {
        let (n, p, len) = (w.nrows(), w.ncols(), self.len);
        let mut coefficients = DMatrix::zeros(len, p);
        if len == 0 {
            return coefficients;
        }
        let q = faer::MatRef::from_column_major_slice(&self.q.as_slice()[..n * len], n, len);
        let mq = faer::MatRef::from_column_major_slice(&self.mq.as_slice()[..n * len], n, len);
        let mut c = DMatrix::<f64>::zeros(len, p);
        for _ in 0..2 {
            {
                let source = faer::MatRef::from_column_major_slice(w.as_slice(), n, p);
                let target = faer::MatMut::from_column_major_slice_mut(c.as_mut_slice(), len, p);
                faer::linalg::matmul::matmul(target, faer::Accum::Replace, mq.transpose(), source, 1.0, faer::Par::Seq);
            }
            {
                let projection = faer::MatRef::from_column_major_slice(c.as_slice(), len, p);
                let target = faer::MatMut::from_column_major_slice_mut(w.as_mut_slice(), n, p);
                faer::linalg::matmul::matmul(target, faer::Accum::Add, q, projection, -1.0, faer::Par::Seq);
            }
            coefficients += &c;
        }
        coefficients
    }

    fn push(&mut self, block: &DMatrix<f64>, m_block: &DMatrix<f64>) {
        let needed = self.len + block.ncols();
        if needed > self.q.ncols() {
            let capacity = needed.max(2 * self.q.ncols());
            self.q = std::mem::replace(&mut self.q, DMatrix::zeros(0, 0)).resize_horizontally(capacity, 0.0);
            self.mq = std::mem::replace(&mut self.mq, DMatrix::zeros(0, 0)).resize_horizontally(capacity, 0.0);
        }
        self.q.columns_mut(self.len, block.ncols()).copy_from(block);
        self.mq.columns_mut(self.len, block.ncols()).copy_from(m_block);
        self.len = needed;
    }
}

/// A new M-orthonormal block V, M V, and R of W = V R.
struct Block {
    vectors: DMatrix<f64>,
    m_vectors: DMatrix<f64>,
    r: DMatrix<f64>,
}

/// The M-norm of every column.
fn m_norms(w: &DMatrix<f64>, mass: &SparseMatrix) -> Vec<f64> {
    let mw = mass.mul_dense(w);
    (0..w.ncols()).map(|c| w.column(c).dot(&mw.column(c)).max(0.0).sqrt()).collect()
}

/// M-orthonormalises the columns of `w` against each other by modified Gram-Schmidt (the
/// caller has removed the basis): w = V R with R upper triangular. A column whose M-norm falls
/// below 1e-10 of `scales` (its norm before any orthogonalisation: the Krylov space has become
/// invariant) is replaced by a fresh start vector, with R's diagonal 0.
fn m_orthonormalise(
    mut w: DMatrix<f64>,
    scales: &[f64],
    mass: &SparseMatrix,
    basis: &Basis,
    start: &mut StartVectors,
) -> Result<Block, StructureError> {
    let (n, p) = w.shape();
    let mut r = DMatrix::zeros(p, p);
    let mut mw = DMatrix::zeros(n, p);
    let mut m_column = nalgebra::DVector::zeros(n);
    for c in 0..p {
        let mut column = w.column(c).clone_owned();
        let mut scale = scales[c];
        let mut fresh = false;
        for attempt in 0..4 {
            for _ in 0..2 {
                for k in 0..c {
                    let h = mw.column(k).dot(&column);
                    column.axpy(-h, &w.column(k), 1.0);
                    if !fresh {
                        r[(k, c)] += h;
                    }
                }
            }
            mass.mul_vector(column.as_slice(), m_column.as_mut_slice());
            let norm = column.dot(&m_column).max(0.0).sqrt();
            if norm > 1e-10 * scale && norm > 0.0 {
                if !fresh {
                    r[(c, c)] = norm;
                }
                w.column_mut(c).copy_from(&(&column / norm));
                mw.column_mut(c).copy_from(&(&m_column / norm));
                break;
            }
            // Deflation: a new direction, orthogonal to the basis, stands in for this column.
            if attempt == 3 {
                return Err(StructureError::NotConverged(
                    "no new M-orthogonal direction after three fresh start vectors (is M zero on most DoFs?)".into(),
                ));
            }
            fresh = true;
            let mut candidate = DMatrix::from_fn(n, 1, |_, _| start.next());
            scale = m_norms(&candidate, mass)[0];
            basis.orthogonalise(&mut candidate);
            column = candidate.column(0).clone_owned();
        }
    }
    Ok(Block { vectors: w, m_vectors: mw, r })
}

fn check(stiffness: &SparseMatrix, mass: &SparseMatrix, options: &LanczosOptions) -> Result<(), StructureError> {
    let n = stiffness.nrows();
    let sizes_agree = stiffness.ncols() == n && mass.nrows() == n && mass.ncols() == n;
    if !sizes_agree || n == 0 {
        return Err(StructureError::Parameter {
            name: "matrix size",
            value: n as f64,
            reason: "K and M must be square, non-empty and of one size",
        });
    }
    if !(options.max_frequency > 0.0 && options.max_frequency.is_finite()) {
        return Err(StructureError::Parameter {
            name: "max_frequency",
            value: options.max_frequency,
            reason: "must be positive and finite",
        });
    }
    if options.block_size == 0 {
        return Err(StructureError::Parameter { name: "block_size", value: 0.0, reason: "must be at least 1" });
    }
    Ok(())
}

/// Every mode with a frequency up to `options.max_frequency`, lowest first, mass-normalised.
pub fn lowest_modes(
    stiffness: &SparseMatrix,
    mass: &SparseMatrix,
    options: &LanczosOptions,
) -> Result<Modes, StructureError> {
    check(stiffness, mass, options)?;
    let factor = stiffness.cholesky().map_err(|source| StructureError::Matrix {
        matrix: "stiffness (is every rigid-body motion restrained?)",
        source,
    })?;
    lowest_modes_factored(stiffness, mass, &factor, options)
}

/// `lowest_modes` with the Cholesky factor of K given (a Craig-Bampton reduction has it already).
pub fn lowest_modes_factored(
    stiffness: &SparseMatrix,
    mass: &SparseMatrix,
    factor: &SparseCholesky,
    options: &LanczosOptions,
) -> Result<Modes, StructureError> {
    check(stiffness, mass, options)?;
    let n = stiffness.nrows();
    let p = options.block_size.min(n);
    if n <= DENSE_LIMIT.max(4 * p) {
        return dense_lowest_modes(stiffness, mass, options.max_frequency);
    }
    let theta_cut = (2.0 * std::f64::consts::PI * options.max_frequency).powi(-2);
    let mut start = StartVectors(options.seed);
    let mut basis = Basis::new(n, 8 * p);
    // H = Q^T M K^-1 M Q, collected from the orthogonalisation coefficients: block tridiagonal
    // but for rounding, since K^-1 M is M-symmetric.
    let mut h = DMatrix::<f64>::zeros(0, 0);
    let mut next_check = 0;

    let first = DMatrix::from_fn(n, p, |_, _| start.next());
    let scales = m_norms(&first, mass);
    let Block { vectors: mut block, m_vectors: mut m_block, .. } =
        m_orthonormalise(first, &scales, mass, &basis, &mut start)?;
    loop {
        let j0 = basis.len;
        if j0 + 2 * p > n {
            // The cut-off lies above (nearly) the whole spectrum: a dense solve, where that fits.
            if n <= DENSE_FALLBACK_LIMIT {
                return dense_lowest_modes(stiffness, mass, options.max_frequency);
            }
            return Err(StructureError::NotConverged(format!(
                "the Krylov basis would exceed the model's {n} DoFs: lower max_frequency"
            )));
        }
        basis.push(&block, &m_block);
        let m = basis.len;
        h = h.resize(m, m, 0.0);

        let mut w = m_block.clone();
        factor.solve_in_place(&mut w);
        let scales = m_norms(&w, mass);
        let coefficients = basis.orthogonalise(&mut w);
        h.view_mut((0, j0), (m, p)).copy_from(&coefficients);
        let Block { vectors: next, m_vectors: m_next, r } = m_orthonormalise(w, &scales, mass, &basis, &mut start)?;

        // Rayleigh-Ritz on the symmetric part of H, checked at a geometric series of basis sizes
        // so that the dense eigenproblems cost a small multiple of the last one. The residual
        // of a Ritz pair (theta, s) is ||R s_last||, s_last the rows of s on the newest block.
        if m >= next_check {
            next_check = m + (m / 6).max(p);
            let symmetric = (&h + h.transpose()) * 0.5;
            let eigen = symmetric.symmetric_eigen();
            let mut order: Vec<usize> = (0..m).collect();
            order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
            let unconverged = |i: usize| {
                (&r * eigen.eigenvectors.view((j0, i), (p, 1))).norm() > options.tolerance * eigen.eigenvalues[i]
            };
            let wanted: Vec<usize> =
                order.iter().copied().filter(|&i| eigen.eigenvalues[i] >= SAFETY * theta_cut).collect();
            let open = wanted.iter().filter(|&&i| unconverged(i)).count();
            // Ritz values converge from the ends of the spectrum inwards, so a converged one
            // beyond the cut-off (below SAFETY theta_cut) shows that the wanted end is complete.
            // A Ritz value beyond it that has not converged proves nothing: an early, small
            // basis has all its Ritz values there.
            let seen_beyond = order.iter().any(|&i| eigen.eigenvalues[i] < SAFETY * theta_cut && !unconverged(i));
            if open == 0 && seen_beyond {
                let modes: Vec<usize> = order.into_iter().filter(|&i| eigen.eigenvalues[i] >= theta_cut).collect();
                let s = DMatrix::from_fn(m, modes.len(), |row, k| eigen.eigenvectors[(row, modes[k])]);
                let frequencies =
                    modes.iter().map(|&i| 1.0 / (2.0 * std::f64::consts::PI * eigen.eigenvalues[i].sqrt())).collect();
                let modes = Modes { frequencies, shapes: basis.q.columns(0, m) * s };
                verify(stiffness, mass, &modes)?;
                return Ok(modes);
            }
            if m + p > options.max_basis {
                return Err(StructureError::NotConverged(format!(
                    "{open} modes below {:.4} Hz were not converged with a basis of {m} vectors (max_basis)",
                    options.max_frequency / SAFETY.sqrt()
                )));
            }
        }
        h = h.resize(m + p, m, 0.0);
        h.view_mut((m, j0), (p, p)).copy_from(&r);
        block = next;
        m_block = m_next;
    }
}

/// Below this many DoFs the dense symmetric eigensolver is used.
const DENSE_LIMIT: usize = 400;
/// Up to this many DoFs a Lanczos basis that would outgrow the model falls back to it.
const DENSE_FALLBACK_LIMIT: usize = 2000;

/// The same problem by a dense solve for small models: with K = L L^T, the symmetric
/// L^-1 M L^-T y = theta y, phi = L^-T y / sqrt(theta) (mass-normalised), w^2 = 1/theta. Works
/// with a singular M, as the Lanczos iteration does.
fn dense_lowest_modes(
    stiffness: &SparseMatrix,
    mass: &SparseMatrix,
    max_frequency: f64,
) -> Result<Modes, StructureError> {
    let n = stiffness.nrows();
    let k_dense = stiffness.mul_dense(&DMatrix::identity(n, n));
    let l = k_dense
        .cholesky()
        .ok_or(StructureError::Matrix { matrix: "stiffness", source: crate::sparse::SparseError::NotPositiveDefinite })?
        .l();
    let l_inverse = l.try_inverse().ok_or(StructureError::Matrix {
        matrix: "stiffness",
        source: crate::sparse::SparseError::NotPositiveDefinite,
    })?;
    let a = &l_inverse * mass.mul_dense(&l_inverse.transpose());
    let eigen = ((&a + a.transpose()) * 0.5).symmetric_eigen();
    let theta_cut = (2.0 * std::f64::consts::PI * max_frequency).powi(-2);
    let mut order: Vec<usize> = (0..n).filter(|&i| eigen.eigenvalues[i] >= theta_cut).collect();
    order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
    let y = DMatrix::from_fn(n, order.len(), |row, k| {
        eigen.eigenvectors[(row, order[k])] / eigen.eigenvalues[order[k]].sqrt()
    });
    let frequencies = order.iter().map(|&i| 1.0 / (2.0 * std::f64::consts::PI * eigen.eigenvalues[i].sqrt())).collect();
    let modes = Modes { frequencies, shapes: l_inverse.transpose() * y };
    verify(stiffness, mass, &modes)?;
    Ok(modes)
}

/// Checks the returned pairs against the original problem.
fn verify(stiffness: &SparseMatrix, mass: &SparseMatrix, modes: &Modes) -> Result<(), StructureError> {
    let k_phi = stiffness.mul_dense(&modes.shapes);
    let m_phi = mass.mul_dense(&modes.shapes);
    for (k, f) in modes.frequencies.iter().enumerate() {
        let w2 = (2.0 * std::f64::consts::PI * f).powi(2);
        let scale = (stiffness.frobenius_norm() + w2 * mass.frobenius_norm()) * modes.shapes.column(k).norm();
        let residual = (k_phi.column(k) - m_phi.column(k) * w2).norm() / scale;
        if residual.is_nan() || residual > ACCEPTED_RESIDUAL {
            return Err(StructureError::NotConverged(format!(
                "mode {} at {f} Hz has a relative residual of {residual:.3e}",
                k + 1
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sparse::Triplets;
    use crate::structure::modal::dense_modes;

    /// A fixed-free chain of n equal springs and masses: w_k = 2 sqrt(k/m) sin((2k-1) pi / (4n+2)).
    fn chain(n: usize, k: f64, m: f64) -> (Triplets, Triplets) {
        let (mut stiffness, mut mass) = (Triplets::new(n, n), Triplets::new(n, n));
        for i in 0..n {
            stiffness.entries.push((i, i, if i + 1 < n { 2.0 * k } else { k }));
            if i + 1 < n {
                stiffness.entries.push((i, i + 1, -k));
                stiffness.entries.push((i + 1, i, -k));
            }
            mass.entries.push((i, i, m));
        }
        (stiffness, mass)
    }

    #[test]
    fn a_spring_chain_has_its_closed_form_frequencies() {
        let (n, k, m) = (2000, 4.0e6, 0.5);
        let (kt, mt) = chain(n, k, m);
        let (stiffness, mass) = (SparseMatrix::from_triplets(&kt).unwrap(), SparseMatrix::from_triplets(&mt).unwrap());
        let options = LanczosOptions { max_frequency: 100.0, block_size: 3, ..LanczosOptions::default() };
        let modes = lowest_modes(&stiffness, &mass, &options).unwrap();
        let exact: Vec<f64> = (1..=n)
            .map(|j| {
                2.0 * (k / m).sqrt() * ((2 * j - 1) as f64 * std::f64::consts::PI / (4 * n + 2) as f64).sin()
                    / (2.0 * std::f64::consts::PI)
            })
            .take_while(|f| *f <= options.max_frequency)
            .collect();
        assert!(exact.len() > 20, "{}", exact.len());
        assert_eq!(modes.frequencies.len(), exact.len());
        for (ours, expected) in modes.frequencies.iter().zip(&exact) {
            assert!((ours / expected - 1.0).abs() < 1e-9, "{ours} vs {expected}");
        }
        let orthogonality = modes.shapes.transpose() * mass.mul_dense(&modes.shapes);
        assert!((orthogonality - DMatrix::identity(exact.len(), exact.len())).amax() < 1e-9);
        // Same seed, same bits.
        let again = lowest_modes(&stiffness, &mass, &options).unwrap();
        assert_eq!(modes.frequencies, again.frequencies);
        assert_eq!(modes.shapes, again.shapes);
    }

    /// Triple frequencies (three identical uncoupled chains) are all found, and a small model
    /// returns its whole spectrum.
    #[test]
    fn repeated_frequencies_are_found_and_small_models_are_exact() {
        let length = 150;
        let (kt, mt) = chain(length, 1.0e4, 1.0);
        let copies = 3;
        let n = length * copies;
        let (mut k3, mut m3) = (Triplets::new(n, n), Triplets::new(n, n));
        for c in 0..copies {
            k3.entries.extend(kt.entries.iter().map(|&(i, j, v)| (i + length * c, j + length * c, v)));
            m3.entries.extend(mt.entries.iter().map(|&(i, j, v)| (i + length * c, j + length * c, v)));
        }
        let dense = dense_modes(&k3.to_dense(), &m3.to_dense()).unwrap();
        let (stiffness, mass) = (SparseMatrix::from_triplets(&k3).unwrap(), SparseMatrix::from_triplets(&m3).unwrap());
        let options = LanczosOptions { max_frequency: 10.0, block_size: 4, ..LanczosOptions::default() };
        let modes = lowest_modes(&stiffness, &mass, &options).unwrap();
        let expected: Vec<f64> = dense.frequencies.iter().copied().filter(|f| *f <= 10.0).collect();
        assert_eq!(expected.len() % copies, 0);
        assert_eq!(modes.frequencies.len(), expected.len(), "{:?}", modes.frequencies);
        for (ours, reference) in modes.frequencies.iter().zip(&expected) {
            assert!((ours / reference - 1.0).abs() < 1e-9, "{ours} vs {reference}");
        }
        // A small model goes to the dense solver and can return its whole spectrum.
        let (small_k, small_m) = chain(40, 1.0e4, 1.0);
        let small_dense = dense_modes(&small_k.to_dense(), &small_m.to_dense()).unwrap();
        let everything = LanczosOptions { max_frequency: 1e6, ..LanczosOptions::default() };
        let all = lowest_modes(
            &SparseMatrix::from_triplets(&small_k).unwrap(),
            &SparseMatrix::from_triplets(&small_m).unwrap(),
            &everything,
        )
        .unwrap();
        assert_eq!(all.frequencies.len(), 40);
        for (ours, reference) in all.frequencies.iter().zip(&small_dense.frequencies) {
            assert!((ours / reference - 1.0).abs() < 1e-9, "{ours} vs {reference}");
        }
    }

    /// A cut-off above the whole spectrum of a mid-size model: the basis would outgrow the
    /// model, and the dense solver answers instead, with every mode.
    #[test]
    fn a_cut_off_above_the_spectrum_falls_back_to_the_dense_solver() {
        let (n, k, m) = (600, 1.0e4, 1.0);
        let (kt, mt) = chain(n, k, m);
        let modes = lowest_modes(
            &SparseMatrix::from_triplets(&kt).unwrap(),
            &SparseMatrix::from_triplets(&mt).unwrap(),
            &LanczosOptions { max_frequency: 1e9, ..LanczosOptions::default() },
        )
        .unwrap();
        assert_eq!(modes.frequencies.len(), n);
        let highest = 2.0 * (k / m).sqrt() * ((2 * n - 1) as f64 * std::f64::consts::PI / (4 * n + 2) as f64).sin()
            / (2.0 * std::f64::consts::PI);
        assert!((modes.frequencies[n - 1] / highest - 1.0).abs() < 1e-9);
    }

    #[test]
    fn an_unrestrained_model_is_refused_with_a_reason() {
        let mut kt = Triplets::new(2, 2);
        kt.entries.extend([(0, 0, 1.0), (0, 1, -1.0), (1, 0, -1.0), (1, 1, 1.0)]);
        let mut mt = Triplets::new(2, 2);
        mt.entries.extend([(0, 0, 1.0), (1, 1, 1.0)]);
        let error = lowest_modes(
            &SparseMatrix::from_triplets(&kt).unwrap(),
            &SparseMatrix::from_triplets(&mt).unwrap(),
            &LanczosOptions::default(),
        )
        .unwrap_err();
        assert!(error.to_string().contains("rigid-body motion"), "{error}");
    }
}
