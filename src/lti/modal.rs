//! Exact zero-order-hold stepping in the real block-diagonal modal form.
//!
//! A = V Lambda V^-1 with Lambda made of 1x1 blocks (real eigenvalues) and 2x2 blocks
//! [[sigma, omega], [-omega, sigma]] (complex pairs, columns Re v and Im v). In the coordinates
//! z = V^-1 x the discrete system is z[k+1] = E z[k] + G V^-1 B u[k], y = C V z + D u, where each
//! block of E = e^{Lambda h} and of G = int_0^h e^{Lambda t} dt comes from that block alone. One
//! step then costs about n (m + p) multiply-adds plus 4 per state, against n^2 + n (m + p) for
//! the dense form: for the MvmsCB plant (n = 222) a third of the work, and no n x n matrix to
//! stream through the cache.
//!
//! The decomposition works per connected component of A's sparsity graph. A component of at
//! most two states (one mode of a modally damped structure in `structure::plant`'s scaled
//! coordinates) is its own block and needs no eigenvectors, which keeps critically damped and
//! repeated modes exact. A larger component (modes coupled through coil currents) goes through
//! faer's real eigensolver, whose eigenvalues carry an absolute error of order eps ||A|| (times
//! their condition): small against the stiffest mode's rate (3e4 rad/s in MvmsCB), not against
//! the 0.45 Hz mode's, whose phase error grows with time; unrefined, the modal and the dense
//! stepping of MvmsCB in voltage mode parted by 2e-8 within 10^5 steps. Every eigenpair is therefore refined by
//! Newton's method on [A - lambda I, -v; e_k^T, 0] (one complex LU per iteration), whose
//! residual A v - lambda v is computed with errors relative to the pair's own scale, as in
//! iterative refinement: the refined slow poles are accurate to their own precision, not the
//! stiffest mode's. A component whose eigenvectors cannot reproduce A to working accuracy
//! (defective or nearly so) is refused, so that the caller falls back to the dense form instead
//! of stepping a wrong system.
//!
//! The per-step kernels accumulate with fused multiply-adds in a fixed order (axpy over
//! columns, no reductions), so the result is the same bits whichever SIMD width the CPU offers.

use nalgebra::{Complex, DMatrix, DVector, Matrix4};

use super::panel::{PanelMatrix, RowSelection};
use super::{LtiError, StateSpace};

/// Why a system has no usable modal form.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModalError {
    #[error("the eigenvalue iteration did not converge on a component of {0} states")]
    NotConverged(usize),
    #[error("a component of {states} states is not diagonalisable to working accuracy (eigenvector reconstruction error {error:.1e}); use the dense form")]
    IllConditioned { states: usize, error: f64 },
    #[error("the stored modal decomposition of a component of {states} states does not reproduce its matrix (reconstruction error {error:.1e}): the stored data belongs to another system or was altered")]
    StoredMismatch { states: usize, error: f64 },
    #[error(transparent)]
    Lti(#[from] LtiError),
}

/// The continuous system in real block-diagonal modal form.
#[derive(Debug, Clone)]
pub struct ModalForm {
    /// (first state, size) of every block of Lambda.
    blocks: Vec<(usize, usize)>,
    /// Lambda's entries, one 2x2 (row-major) per block; a 1x1 block uses the first.
    lambda: Vec<[f64; 4]>,
    /// V^-1 B, column-major n x m.
    input: DMatrix<f64>,
    /// C V, column-major p x n.
    output: DMatrix<f64>,
    feedthrough: DMatrix<f64>,
    /// x = V z.
    transform: DMatrix<f64>,
    /// The number of connected components of A.
    components: usize,
}

/// Connected components of the graph with an edge wherever A has a non-zero entry.
fn components(a: &DMatrix<f64>) -> Vec<Vec<usize>> {
    let n = a.nrows();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for j in 0..n {
        for i in 0..n {
            if i != j && a[(i, j)] != 0.0 {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                if ri != rj {
                    parent[ri.max(rj)] = ri.min(rj);
                }
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut group_of = vec![usize::MAX; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        if group_of[r] == usize::MAX {
            group_of[r] = groups.len();
            groups.push(Vec::new());
        }
        groups[group_of[r]].push(i);
    }
    groups
}

/// A block of Lambda: (offset in the component, size, entries row-major; 1x1 uses the first).
type Block = (usize, usize, [f64; 4]);

/// Newton's method on one eigenpair (lambda, v) of `a`: at most a few iterations of
/// [A - lambda I] dv - v dlambda = -(A v - lambda v), dv_k = 0 with k the largest entry of v.
fn refine(a: &faer::Mat<faer::c64>, lambda: &mut Complex<f64>, v: &mut [Complex<f64>]) {
    use faer::linalg::solvers::Solve;
    let n = v.len();
    let k = (0..n).max_by(|&i, &j| v[i].norm().total_cmp(&v[j].norm())).unwrap_or(0);
    let pivot = v[k];
    if pivot.norm() == 0.0 {
        return;
    }
    for x in v.iter_mut() {
        *x /= pivot;
    }
    let c = |z: Complex<f64>| faer::c64::new(z.re, z.im);
    for _ in 0..3 {
        let shifted =
            faer::Mat::<faer::c64>::from_fn(n, n, |i, j| if i == j { a[(i, j)] - c(*lambda) } else { a[(i, j)] });
        // r = A v - lambda v, row by row.
        let mut rhs = faer::Mat::<faer::c64>::zeros(n, 2);
        for i in 0..n {
            let mut r = faer::c64::new(0.0, 0.0);
            for j in 0..n {
                r += shifted[(i, j)] * c(v[j]);
            }
            rhs[(i, 0)] = r;
            rhs[(i, 1)] = c(v[i]);
        }
        let lu = shifted.partial_piv_lu();
        let solution = lu.solve(&rhs);
        // dv = -(y_r - dlambda y_v) with dv_k = 0: dlambda = y_r[k] / y_v[k].
        let (yr, yv) = (solution.col(0), solution.col(1));
        if yv[k].re == 0.0 && yv[k].im == 0.0 {
            return;
        }
        let step = yr[k] / yv[k];
        if !(step.re.is_finite() && step.im.is_finite()) {
            return;
        }
        for i in 0..n {
            let d = -(yr[i] - step * yv[i]);
            v[i] += Complex::new(d.re, d.im);
        }
        *lambda += Complex::new(step.re, step.im);
        if (step.re * step.re + step.im * step.im).sqrt() <= 4.0 * f64::EPSILON * lambda.norm() {
            break;
        }
    }
}

/// Real eigen-decomposition of one component, refined: V with unit-norm columns (pairs) and
/// the blocks of Lambda.
fn decompose(a: &DMatrix<f64>, refined: bool) -> Result<(DMatrix<f64>, Vec<Block>), ModalError> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd;
    let n = a.nrows();
    let matrix = faer::Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let mut s_re = faer::diag::Diag::<f64>::zeros(n);
    let mut s_im = faer::diag::Diag::<f64>::zeros(n);
    let mut vectors = faer::Mat::<f64>::zeros(n, n);
    let par = faer::Par::Seq;
    let scratch = evd::evd_scratch::<f64>(
        n,
        evd::ComputeEigenvectors::No,
        evd::ComputeEigenvectors::Yes,
        par,
        Default::default(),
    );
    evd::evd_real(
        matrix.as_ref(),
        s_re.as_mut(),
        s_im.as_mut(),
        None,
        Some(vectors.as_mut()),
        par,
        MemStack::new(&mut MemBuffer::new(scratch)),
        Default::default(),
    )
    .map_err(|_| ModalError::NotConverged(n))?;
    let complex_a = faer::Mat::<faer::c64>::from_fn(n, n, |i, j| faer::c64::new(a[(i, j)], 0.0));
    let mut v = DMatrix::<f64>::zeros(n, n);
    let mut blocks = Vec::new();
    let mut k = 0;
    while k < n {
        let (re, im) = (s_re[k], s_im[k]);
        let pair = im != 0.0 && k + 1 < n;
        // LAPACK's convention: for a pair, columns k and k+1 hold Re v and Im v of re + j im.
        let sign = if im < 0.0 { -1.0 } else { 1.0 };
        let mut lambda = Complex::new(re, im.abs());
        let mut vector: Vec<Complex<f64>> = (0..n)
            .map(|i| Complex::new(vectors[(i, k)], if pair { sign * vectors[(i, k + 1)] } else { 0.0 }))
            .collect();
        if refined {
            // Newton may only polish a pair, never carry it to a neighbouring eigenvalue (two
            // nearly equal poles would otherwise both end on one).
            let separation = (0..n)
                .filter(|&j| j != k && !(pair && j == k + 1))
                .map(|j| (Complex::new(s_re[j], s_im[j]) - lambda).norm())
                .fold(f64::INFINITY, f64::min);
            let (start_lambda, start_vector) = (lambda, vector.clone());
            refine(&complex_a, &mut lambda, &mut vector);
            if (lambda - start_lambda).norm() >= 0.1 * separation || !lambda.re.is_finite() {
                lambda = start_lambda;
                vector = start_vector;
            }
        }
        let norm = vector.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
        let norm = if norm > 0.0 { norm } else { 1.0 };
        if pair {
            for i in 0..n {
                v[(i, k)] = vector[i].re / norm;
                v[(i, k + 1)] = vector[i].im / norm;
            }
            // A [a b] = [a b] [[re, im], [-im, re]] for v = a + j b, lambda = re + j im.
            blocks.push((k, 2, [lambda.re, lambda.im, -lambda.im, lambda.re]));
            k += 2;
        } else {
            for i in 0..n {
                v[(i, k)] = vector[i].re / norm;
            }
            blocks.push((k, 1, [lambda.re, 0.0, 0.0, 0.0]));
            k += 1;
        }
    }
    Ok((v, blocks))
}

/// The matrix of blocks.
fn block_matrix(n: usize, blocks: &[Block]) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(n, n);
    for &(start, size, e) in blocks {
        m[(start, start)] = e[0];
        if size == 2 {
            m[(start, start + 1)] = e[1];
            m[(start + 1, start)] = e[2];
            m[(start + 1, start + 1)] = e[3];
        }
    }
    m
}

/// e^{L h} and int_0^h e^{L t} dt of a block of at most 2 states.
fn small_exponential(size: usize, e: [f64; 4], step: f64) -> ([f64; 4], [f64; 4]) {
    if size == 1 {
        // int_0^h e^{lambda t} dt = h (e^{lambda h} - 1) / (lambda h).
        let x = e[0] * step;
        let phi1 = if x == 0.0 { 1.0 } else { x.exp_m1() / x };
        ([x.exp(), 0.0, 0.0, 0.0], [step * phi1, 0.0, 0.0, 0.0])
    } else {
        // Van Loan: exp([[L h, I h], [0, 0]]) = [[e^{L h}, G], [0, I]].
        let mut augmented = Matrix4::<f64>::zeros();
        augmented[(0, 0)] = e[0] * step;
        augmented[(0, 1)] = e[1] * step;
        augmented[(1, 0)] = e[2] * step;
        augmented[(1, 1)] = e[3] * step;
        augmented[(0, 2)] = step;
        augmented[(1, 3)] = step;
        let x = augmented.exp();
        ([x[(0, 0)], x[(0, 1)], x[(1, 0)], x[(1, 1)]], [x[(0, 2)], x[(0, 3)], x[(1, 2)], x[(1, 3)]])
    }
}

/// The eigen-decomposition of one coupled component of a system matrix (more than two states
/// that A couples), as [`ModalForm`] computes it: what a plant file stores so that an instance
/// need not compute it again (docs/models.md 2.4).
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentDecomposition {
    /// [`component_digest`] of the component's matrix: which matrix this decomposes.
    pub matrix_digest: u64,
    /// V, with unit-norm columns (Re v, Im v for a pair).
    pub vectors: DMatrix<f64>,
    /// The blocks of Lambda: (first column in V, size 1 or 2, entries row-major; a 1x1 block
    /// uses the first).
    pub blocks: Vec<(usize, usize, [f64; 4])>,
}

/// The digest that names a component's matrix: FNV-1a of its size and its entries' bytes,
/// column-major. Two matrices that differ in one bit have different digests (but for a
/// collision, which the reconstruction check behind it catches).
pub fn component_digest(a: &DMatrix<f64>) -> u64 {
    let mut bytes = Vec::with_capacity(8 + 8 * a.len());
    bytes.extend_from_slice(&(a.nrows() as u64).to_le_bytes());
    for x in a.iter() {
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    mvms_files::digest::fnv1a(&bytes)
}

/// The relative error of V Lambda V^-1 against A that a decomposition may have: far above a
/// sound decomposition's (about 1e-14 for MvmsCB), far below what would step another system.
const RECONSTRUCTION_TOLERANCE: f64 = 1e-10;

/// V, V^-1 and the blocks of Lambda of one component.
type Decomposed = (DMatrix<f64>, DMatrix<f64>, Vec<Block>);

/// ||V Lambda W - A|| / ||A||.
fn reconstruction_error(a: &DMatrix<f64>, v: &DMatrix<f64>, blocks: &[Block], w: &DMatrix<f64>) -> f64 {
    (v * block_matrix(a.nrows(), blocks) * w - a).norm() / a.norm().max(f64::MIN_POSITIVE)
}

/// V and Lambda of one coupled component, computed: the refined pairs are tried first, faer's
/// own if refinement spoilt a nearly defective pair; V Lambda V^-1 must give A back to working
/// accuracy.
fn compute_component(local: &DMatrix<f64>) -> Result<Decomposed, ModalError> {
    let size = local.nrows();
    let mut best: Result<_, ModalError> = Err(ModalError::NotConverged(size));
    for refined in [true, false] {
        let (v, local_blocks) = decompose(local, refined)?;
        let Some(w) = v.clone().lu().try_inverse() else {
            best = Err(ModalError::IllConditioned { states: size, error: f64::INFINITY });
            continue;
        };
        let error = reconstruction_error(local, &v, &local_blocks, &w);
        if error < RECONSTRUCTION_TOLERANCE {
            return Ok((v, w, local_blocks));
        }
        best = Err(ModalError::IllConditioned { states: size, error });
    }
    best
}

/// V, V^-1 and Lambda of one coupled component from a stored decomposition, which must tile
/// the component with blocks of one or two states and reproduce A as a computed one would;
/// otherwise the stored data belongs to another system and is refused.
fn stored_component(local: &DMatrix<f64>, stored: &ComponentDecomposition) -> Result<Decomposed, ModalError> {
    let size = local.nrows();
    let refuse = |error: f64| ModalError::StoredMismatch { states: size, error };
    let mut next = 0;
    for &(start, s, e) in &stored.blocks {
        if start != next || !(s == 1 || s == 2) || start + s > size || e.iter().any(|x| !x.is_finite()) {
            return Err(refuse(f64::INFINITY));
        }
        next += s;
    }
    if next != size || stored.vectors.shape() != (size, size) || stored.vectors.iter().any(|x| !x.is_finite()) {
        return Err(refuse(f64::INFINITY));
    }
    let v = stored.vectors.clone();
    let w = v.clone().lu().try_inverse().ok_or(refuse(f64::INFINITY))?;
    let error = reconstruction_error(local, &v, &stored.blocks, &w);
    // A NaN error is refused too.
    if error.is_nan() || error >= RECONSTRUCTION_TOLERANCE {
        return Err(refuse(error));
    }
    Ok((v, w, stored.blocks.clone()))
}

impl ModalForm {
    /// The modal form of `system`; refused when a coupled component is too close to defective.
    ///
    /// # Errors
    /// [`ModalError::NotConverged`] or [`ModalError::IllConditioned`] when a coupled component
    /// has no eigenvector basis to working accuracy.
    pub fn new(system: &StateSpace) -> Result<Self, ModalError> {
        Self::with_stored(system, &[])
    }

    /// The modal form of `system`, taking each coupled component's eigen-decomposition from
    /// `stored` when one there names the component's matrix ([`component_digest`]), and
    /// computing it otherwise. The result is the same bits as [`ModalForm::new`] when the stored
    /// decompositions are what [`ModalForm::decompositions`] returned for the same matrix.
    ///
    /// # Errors
    /// As [`ModalForm::new`], and [`ModalError::StoredMismatch`] when a stored decomposition
    /// that names a component's matrix does not reproduce it.
    pub fn with_stored(system: &StateSpace, stored: &[ComponentDecomposition]) -> Result<Self, ModalError> {
        Self::build(system, stored, &mut Vec::new())
    }

    /// The decompositions of `system`'s coupled components, to store beside the system (a
    /// plant file) for [`ModalForm::with_stored`].
    ///
    /// # Errors
    /// As [`ModalForm::new`].
    pub fn decompositions(system: &StateSpace) -> Result<Vec<ComponentDecomposition>, ModalError> {
        let mut computed = Vec::new();
        Self::build(system, &[], &mut computed)?;
        Ok(computed)
    }

    /// The modal form, with every decomposition it computed (not the stored ones) pushed to
    /// `computed`.
    fn build(
        system: &StateSpace,
        stored: &[ComponentDecomposition],
        computed: &mut Vec<ComponentDecomposition>,
    ) -> Result<Self, ModalError> {
        let a = system.a();
        let n = system.states();
        let mut transform = DMatrix::<f64>::zeros(n, n);
        let mut inverse = DMatrix::<f64>::zeros(n, n);
        let mut blocks = Vec::new();
        let mut lambda = Vec::new();
        let mut next = 0;
        let groups = components(a);
        for states in &groups {
            let size = states.len();
            let local = DMatrix::from_fn(size, size, |i, j| a[(states[i], states[j])]);
            let (v, w, local_blocks) = if size <= 2 {
                // The component is its own block: [[a, b], [c, d]] is stepped as it stands.
                let entries = if size == 1 {
                    [local[(0, 0)], 0.0, 0.0, 0.0]
                } else {
                    [local[(0, 0)], local[(0, 1)], local[(1, 0)], local[(1, 1)]]
                };
                (DMatrix::identity(size, size), DMatrix::identity(size, size), vec![(0, size, entries)])
            } else {
                let digest = component_digest(&local);
                match stored.iter().find(|d| d.matrix_digest == digest) {
                    Some(known) => stored_component(&local, known)?,
                    None => {
                        let (v, w, local_blocks) = compute_component(&local)?;
                        computed.push(ComponentDecomposition {
                            matrix_digest: digest,
                            vectors: v.clone(),
                            blocks: local_blocks.clone(),
                        });
                        (v, w, local_blocks)
                    }
                }
            };
            for (i, &row) in states.iter().enumerate() {
                for j in 0..size {
                    transform[(row, next + j)] = v[(i, j)];
                    inverse[(next + j, row)] = w[(j, i)];
                }
            }
            for (start, s, e) in local_blocks {
                blocks.push((next + start, s));
                lambda.push(e);
            }
            next += size;
        }
        Ok(ModalForm {
            blocks,
            lambda,
            input: &inverse * system.b(),
            output: system.c() * &transform,
            feedthrough: system.d().clone(),
            transform,
            components: groups.len(),
        })
    }

    pub fn states(&self) -> usize {
        self.transform.nrows()
    }

    /// The number of connected components of A (independent subsystems).
    pub fn components(&self) -> usize {
        self.components
    }

    /// The number of 1x1 and 2x2 blocks.
    pub fn blocks(&self) -> usize {
        self.blocks.len()
    }

    /// x = V z: the original system's state of a modal state.
    pub fn to_original(&self, z: &DVector<f64>) -> DVector<f64> {
        &self.transform * z
    }

    /// Multiply-adds of one step: G V^-1 B u, E z, C V z and D u.
    pub fn multiply_adds(&self) -> usize {
        let e: usize = self.blocks.iter().map(|&(_, s)| s * s).sum();
        self.input.len() + e + self.output.len() + self.feedthrough.len()
    }

    /// The discrete system for inputs held over `step`.
    pub fn discretize(&self, step: f64) -> Result<ModalDiscrete, LtiError> {
        if !(step > 0.0 && step.is_finite()) {
            return Err(LtiError::Step(step));
        }
        let mut transition = Vec::with_capacity(self.blocks.len());
        let mut input = self.input.clone();
        for (&(start, size), e) in self.blocks.iter().zip(&self.lambda) {
            // The bound of the dense discretisation (`super::MAX_EXPONENT_NORM`): beyond it
            // nalgebra's exponential of the 2x2 block's Van Loan matrix never returns.
            let norm = step * (e[0].abs().max(e[1].abs()) + e[2].abs().max(e[3].abs()) + 1.0);
            if norm.is_nan() || norm > super::MAX_EXPONENT_NORM {
                return Err(LtiError::Exponential(step));
            }
            let (exponential, gain) = small_exponential(size, *e, step);
            if exponential.iter().chain(&gain).any(|v| !v.is_finite()) {
                return Err(LtiError::Exponential(step));
            }
            // The block's rows of G V^-1 B.
            for column in 0..input.ncols() {
                let b0 = self.input[(start, column)];
                if size == 1 {
                    input[(start, column)] = gain[0] * b0;
                } else {
                    let b1 = self.input[(start + 1, column)];
                    input[(start, column)] = gain[0] * b0 + gain[1] * b1;
                    input[(start + 1, column)] = gain[2] * b0 + gain[3] * b1;
                }
            }
            transition.push(exponential);
        }
        Ok(ModalDiscrete { step, transition, input: PanelMatrix::new(&input) })
    }
}

/// One step size's discrete modal system.
#[derive(Debug, Clone)]
pub struct ModalDiscrete {
    step: f64,
    /// e^{Lambda h}, per block (row-major 2x2; a 1x1 block uses the first entry).
    transition: Vec<[f64; 4]>,
    /// G V^-1 B, n x m, packed for the step.
    input: PanelMatrix,
}

impl ModalDiscrete {
    pub fn step(&self) -> f64 {
        self.step
    }
}

/// A system stepped in modal form: its modal state, held inputs and outputs, with the
/// discretisations of the step sizes seen lately. Allocates nothing per step.
///
/// The modal state z and the held inputs u sit side by side in one vector, so that the outputs
/// are one product y = [C V, D] [z; u] over one packed matrix: C V z then D u, each y_i adding
/// its terms in that order, as the two products did before they were fused.
#[derive(Debug, Clone)]
pub struct ModalBlock {
    form: ModalForm,
    cache: Vec<ModalDiscrete>,
    /// [C V, D], p x (n + m).
    observation: PanelMatrix,
    /// [z; u].
    state_and_input: Vec<f64>,
    scratch: Vec<f64>,
    output: Vec<f64>,
    /// The outputs a step forms, when not all (see [`ModalBlock::focus`]).
    focus: Option<RowSelection>,
}

impl ModalBlock {
    pub fn new(form: ModalForm) -> Self {
        let (n, m, p) = (form.states(), form.input.ncols(), form.output.nrows());
        let observation = PanelMatrix::side_by_side(&form.output, &form.feedthrough);
        ModalBlock {
            form,
            cache: Vec::new(),
            observation,
            state_and_input: vec![0.0; n + m],
            scratch: vec![0.0; n],
            output: vec![0.0; p],
            focus: None,
        }
    }

    /// From the next step on, form only the outputs `rows` (None: all) at each step; the others
    /// keep their last values until [`ModalBlock::update_output`]. Each formed output has the
    /// bits it has when all are formed.
    pub fn focus(&mut self, rows: Option<&[usize]>) {
        self.focus = rows.map(|rows| RowSelection::new(&self.form.output, &self.form.feedthrough, rows));
    }

    pub fn form(&self) -> &ModalForm {
        &self.form
    }

    pub fn input_mut(&mut self) -> &mut [f64] {
        let n = self.form.states();
        &mut self.state_and_input[n..]
    }

    /// y = C V z + D u.
    pub fn update_output(&mut self) -> &[f64] {
        self.output.fill(0.0);
        self.observation.accumulate(&mut self.output, &self.state_and_input);
        &self.output
    }

    pub fn output(&self) -> &[f64] {
        &self.output
    }

    /// The bytes of step matrices one [`ModalBlock::advance`] streams (G V^-1 B, the blocks of
    /// E and [C V, D]), for the step size used last.
    pub fn bytes_per_step(&self) -> usize {
        let transition = self.form.lambda.len() * std::mem::size_of::<[f64; 4]>();
        let input = self.cache.first().map_or(0, |d| d.input.bytes());
        let observation = self.focus.as_ref().map_or(self.observation.bytes(), RowSelection::bytes);
        input + transition + observation
    }

    /// The cache entry for `step`, most recently used first, discretised on first use.
    fn discrete(&mut self, step: f64) -> Result<&ModalDiscrete, LtiError> {
        let same = |d: &ModalDiscrete| (d.step - step).abs() <= super::ZohCache::SAME_STEP * d.step;
        match self.cache.iter().position(same) {
            Some(0) => {}
            Some(k) => {
                let hit = self.cache.remove(k);
                self.cache.insert(0, hit);
            }
            None => {
                let fresh = self.form.discretize(step)?;
                self.cache.truncate(super::ZohCache::DEFAULT_CAPACITY - 1);
                self.cache.insert(0, fresh);
            }
        }
        Ok(&self.cache[0])
    }

    /// Advances over `step` with the inputs held, then updates the outputs; on error the
    /// state is unchanged.
    pub fn advance(&mut self, step: f64) -> Result<&[f64], LtiError> {
        self.discrete(step)?;
        let discrete = &self.cache[0];
        let n = self.form.states();
        let (z, u) = self.state_and_input.split_at_mut(n);
        let next = self.scratch.as_mut_slice();
        next.fill(0.0);
        discrete.input.accumulate(next, u);
        // Plain products and sums here (f64::mul_add outside a target_feature function is a
        // library call, several times slower than the multiply and add it replaces); the
        // order is fixed, so the bits are the same on every CPU.
        for (&(start, size), e) in self.form.blocks.iter().zip(&discrete.transition) {
            if size == 1 {
                next[start] += e[0] * z[start];
            } else {
                let (z0, z1) = (z[start], z[start + 1]);
                next[start] += e[0] * z0 + e[1] * z1;
                next[start + 1] += e[2] * z0 + e[3] * z1;
            }
        }
        z.copy_from_slice(next);
        match &self.focus {
            Some(selection) => {
                selection.product(&mut self.output, &self.state_and_input);
                Ok(&self.output)
            }
            None => Ok(self.update_output()),
        }
    }

    /// The modal state z (x = V z).
    pub fn state(&self) -> &[f64] {
        &self.state_and_input[..self.form.states()]
    }

    pub fn set_state(&mut self, state: &[f64]) -> Result<(), LtiError> {
        let n = self.form.states();
        super::restore_slice(&mut self.state_and_input[..n], state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::LinearBlock;

    /// A random system with real and complex, slow and fast poles, coupled into one component.
    fn coupled(seed: i64) -> StateSpace {
        let stream = mvms_signal::noise::SampleStream::new(seed);
        let mut k = 0;
        let mut uniform = || {
            k += 1;
            stream.uniform(k) * 2.0 - 1.0
        };
        let n = 9;
        let mut a = DMatrix::from_fn(n, n, |_, _| uniform() * 5.0);
        for i in 0..n {
            a[(i, i)] -= 20.0 + 3.0 * i as f64;
        }
        let b = DMatrix::from_fn(n, 2, |_, _| uniform());
        let c = DMatrix::from_fn(3, n, |_, _| uniform());
        let d = DMatrix::from_fn(3, 2, |_, _| uniform());
        StateSpace::new(a, b, c, d).unwrap()
    }

    fn compare(system: &StateSpace, step: f64, steps: usize) -> f64 {
        let mut dense = LinearBlock::new(system.clone());
        let mut modal = ModalBlock::new(ModalForm::new(system).unwrap());
        let stream = mvms_signal::noise::SampleStream::new(7);
        let mut k = 0;
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        for _ in 0..steps {
            let u: Vec<f64> = (0..system.inputs())
                .map(|_| {
                    k += 1;
                    stream.uniform(k) - 0.5
                })
                .collect();
            dense.input_mut().copy_from_slice(&u);
            modal.input_mut().copy_from_slice(&u);
            let yd = dense.advance(step).unwrap().to_vec();
            let ym = modal.advance(step).unwrap();
            for (a, b) in yd.iter().zip(ym) {
                worst = worst.max((a - b).abs());
                scale = scale.max(a.abs());
            }
        }
        worst / scale
    }

    #[test]
    fn a_coupled_system_steps_as_its_dense_discretisation() {
        for seed in 1..4 {
            let error = compare(&coupled(seed), 1e-2, 2000);
            assert!(error < 1e-12, "seed {seed}: {error:e}");
        }
    }

    #[test]
    fn uncoupled_modes_need_no_eigenvectors_even_when_critically_damped() {
        // [[0, w], [-w, -2 w]]: critically damped, a defective 2x2 block, exact in modal form.
        let w = 30.0;
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[0.0, w, 0.0, 0.0, -w, -2.0 * w, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        );
        let b = DMatrix::from_row_slice(4, 1, &[0.0, 1.0, 1.0, 1.0]);
        let system = StateSpace::new(a, b, DMatrix::identity(4, 4), DMatrix::zeros(4, 1)).unwrap();
        let form = ModalForm::new(&system).unwrap();
        assert_eq!(form.components(), 3);
        assert!(compare(&system, 1e-3, 5000) < 1e-12);
    }

    #[test]
    fn a_defective_coupled_component_is_refused() {
        // A 3x3 Jordan block: no eigenvector basis.
        let a = DMatrix::from_row_slice(3, 3, &[-1.0, 1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, -1.0]);
        let system = StateSpace::new(a, DMatrix::zeros(3, 1), DMatrix::zeros(1, 3), DMatrix::zeros(1, 1)).unwrap();
        assert!(matches!(ModalForm::new(&system), Err(ModalError::IllConditioned { states: 3, .. })));
    }

    /// The modal outputs of `form` under the inputs of [`compare`], over `steps` steps.
    fn history(form: ModalForm, step: f64, steps: usize) -> Vec<f64> {
        let mut block = ModalBlock::new(form);
        let stream = mvms_signal::noise::SampleStream::new(7);
        let mut k = 0;
        let mut out = Vec::new();
        for _ in 0..steps {
            for u in block.input_mut() {
                k += 1;
                *u = stream.uniform(k) - 0.5;
            }
            out.extend_from_slice(block.advance(step).unwrap());
        }
        out
    }

    #[test]
    fn a_stored_decomposition_steps_the_same_bits_as_a_computed_one() {
        let system = coupled(2);
        let stored = ModalForm::decompositions(&system).unwrap();
        assert_eq!(stored.len(), 1, "one coupled component of nine states");
        let computed = history(ModalForm::new(&system).unwrap(), 1e-2, 500);
        let from_store = history(ModalForm::with_stored(&system, &stored).unwrap(), 1e-2, 500);
        assert!(computed.iter().zip(&from_store).all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    #[test]
    fn a_stored_decomposition_that_does_not_reproduce_its_matrix_is_refused() {
        let system = coupled(3);
        let good = ModalForm::decompositions(&system).unwrap();
        // One eigenvector entry off by 1e-6: V Lambda V^-1 is no longer A.
        let mut altered = good.clone();
        altered[0].vectors[(4, 2)] += 1e-6;
        assert!(matches!(
            ModalForm::with_stored(&system, &altered),
            Err(ModalError::StoredMismatch { states: 9, error }) if error > RECONSTRUCTION_TOLERANCE
        ));
        // An eigenvalue moved, a block that overlaps the next, a non-finite entry.
        let mut moved = good.clone();
        moved[0].blocks[0].2[0] *= 1.0 + 1e-6;
        let mut overlapping = good.clone();
        overlapping[0].blocks[1].0 -= 1;
        let mut infinite = good.clone();
        infinite[0].vectors[(0, 0)] = f64::INFINITY;
        for bad in [moved, overlapping, infinite] {
            assert!(matches!(ModalForm::with_stored(&system, &bad), Err(ModalError::StoredMismatch { .. })));
        }
    }

    #[test]
    fn a_decomposition_of_another_matrix_is_not_used() {
        // Seed 1's decomposition names seed 1's matrix: seed 2's system computes its own.
        let other = ModalForm::decompositions(&coupled(1)).unwrap();
        let system = coupled(2);
        let computed = history(ModalForm::new(&system).unwrap(), 1e-2, 200);
        let beside = history(ModalForm::with_stored(&system, &other).unwrap(), 1e-2, 200);
        assert!(computed.iter().zip(&beside).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_ne!(other[0].matrix_digest, component_digest(&system.a().clone()));
    }
}
