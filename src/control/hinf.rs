//! H-infinity output-feedback synthesis by the two-Riccati formulas [3.63-3.67].
//!
//! The algorithm, and where each part comes from:
//! - the conditions (A1)-(A4) and the two Riccati equations X_inf, Y_inf with the coupling
//!   condition rho(X Y) < gamma^2: Glover & Doyle, "State-space formulae for all stabilizing
//!   controllers that satisfy an H-infinity norm bound", Systems & Control Letters 11, 1988,
//!   and Doyle, Glover, Khargonekar & Francis, IEEE TAC 34(8), 1989;
//! - the central controller for a general D11: Zhou, Doyle & Glover, "Robust and Optimal
//!   Control", 1996, section 17.3 (the D11-partitioned formulas);
//! - the normalisation of D12 to [0; I] and of D21 to [0 I] by orthogonal transformations of
//!   z and w and a change of variables in u and v, and the loop shift that removes D22: as
//!   SLICOT's SB10PD does before SB10QD/SB10RD;
//! - the gamma iteration: bisection to a relative tolerance, as SLICOT's SB10AD.
//!
//! Written here because no maintained Rust crate does continuous H-infinity synthesis. The
//! Riccati equations are solved by [`super::riccati::solve_care`].

use nalgebra::DMatrix;

use super::analysis::{eigenvalues, hinf_norm, largest_singular_value, lower_lft, spectral_abscissa};
use super::riccati::{solve_care, RiccatiError};
use crate::lti::StateSpace;

/// Why no controller was produced. Every message says which condition fails and what to add.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HinfError {
    #[error("a plant with {inputs} inputs and {outputs} outputs cannot have {controls} control inputs and {measurements} measurements: both must be at least 1 and leave at least one disturbance input and one performance output")]
    Partition { inputs: usize, outputs: usize, controls: usize, measurements: usize },
    #[error("(A2) D12 has rank {rank} but there are {controls} control inputs: every control must reach the performance outputs directly; add a control-effort weight (for example z = rho u)")]
    ControlNotPenalised { rank: usize, controls: usize },
    #[error("(A2) D21 has rank {rank} but there are {measurements} measurements: every measurement must carry noise; add a sensor-noise weight (for example v = y + sigma n)")]
    MeasurementNoiseless { rank: usize, measurements: usize },
    #[error(
        "(A1) (A, B2) is not stabilisable: the mode at {re:e} {im:+e}i is not stable and the controls cannot reach it"
    )]
    NotStabilisable { re: f64, im: f64 },
    #[error(
        "(A1) (C2, A) is not detectable: the mode at {re:e} {im:+e}i is not stable and the measurements do not see it"
    )]
    NotDetectable { re: f64, im: f64 },
    #[error("(A3) [A - jwI, B2; C1, D12] loses rank at w = {omega:e} rad/s: the performance outputs miss a mode on the imaginary axis, or the control path has a zero there; add damping to the mode or a performance weight that sees it")]
    ControlAxis { omega: f64 },
    #[error("(A4) [A - jwI, B1; C2, D21] loses rank at w = {omega:e} rad/s: the disturbances miss a mode on the imaginary axis, or the measurement path has a zero there; add damping to the mode or a disturbance input that excites it")]
    MeasurementAxis { omega: f64 },
    #[error("no controller reaches gamma = {gamma:e} (the search limit): {reason}")]
    Infeasible { gamma: f64, reason: String },
    #[error("gamma = {gamma:e} is below the optimum: {reason}")]
    GammaTooSmall { gamma: f64, reason: String },
    #[error("the loop is ill-posed: I + Dk D22 is singular")]
    IllPosed,
    #[error("synthesis option {name} = {value} {reason}")]
    Option { name: &'static str, value: f64, reason: &'static str },
    #[error("numerical failure: {0}")]
    Numerical(String),
}

/// A plant P with inputs [w; u] and outputs [z; v]: w disturbances, u controls, z performance
/// outputs, v measurements. The controller closes u = K v [3.63-3.67].
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralizedPlant {
    system: StateSpace,
    controls: usize,
    measurements: usize,
}

impl GeneralizedPlant {
    /// `controls` are the last inputs, `measurements` the last outputs of `system`.
    pub fn new(system: StateSpace, controls: usize, measurements: usize) -> Result<Self, HinfError> {
        let (inputs, outputs) = (system.inputs(), system.outputs());
        if controls == 0 || measurements == 0 || controls >= inputs || measurements >= outputs {
            return Err(HinfError::Partition { inputs, outputs, controls, measurements });
        }
        Ok(GeneralizedPlant { system, controls, measurements })
    }

    pub fn system(&self) -> &StateSpace {
        &self.system
    }
    pub fn controls(&self) -> usize {
        self.controls
    }
    pub fn measurements(&self) -> usize {
        self.measurements
    }

    /// The same plant after the state scaling the synthesis applies ([`balance`]): the same
    /// transfer function, with matrices of comparable size. Hand this one to other tools.
    pub fn balanced(&self) -> GeneralizedPlant {
        let mut blocks = self.blocks();
        balance(&mut blocks);
        let b = concat_columns(&blocks.b1, &blocks.b2);
        let c = concat_rows(&blocks.c1, &blocks.c2);
        let d = self.system.d().clone();
        let system = StateSpace::new(blocks.a, b, c, d).expect("a state scaling keeps the system valid");
        GeneralizedPlant { system, ..self.clone() }
    }

    fn blocks(&self) -> Blocks {
        let s = &self.system;
        let (m2, p2) = (self.controls, self.measurements);
        let (m1, p1) = (s.inputs() - m2, s.outputs() - p2);
        let n = s.states();
        let part = |m: &DMatrix<f64>, r: usize, c: usize, nr: usize, nc: usize| m.view((r, c), (nr, nc)).into_owned();
        Blocks {
            a: s.a().clone(),
            b1: part(s.b(), 0, 0, n, m1),
            b2: part(s.b(), 0, m1, n, m2),
            c1: part(s.c(), 0, 0, p1, n),
            c2: part(s.c(), p1, 0, p2, n),
            d11: part(s.d(), 0, 0, p1, m1),
            d12: part(s.d(), 0, m1, p1, m2),
            d21: part(s.d(), p1, 0, p2, m1),
            d22: part(s.d(), p1, m1, p2, m2),
        }
    }
}

/// Settings of [`synthesize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HinfOptions {
    /// The bisection stops when the bracket of the optimal gamma is narrower than this,
    /// relative to its upper end.
    pub tolerance: f64,
    /// The search gives up above this gamma.
    pub gamma_max: f64,
    /// The controller is built for gamma_optimal * suboptimality (>= 1). At the optimum the
    /// central controller is ill-conditioned (I - Y X / gamma^2 nearly singular); a few per cent
    /// above it gives a well-conditioned controller that still nearly meets the optimum.
    pub suboptimality: f64,
}

impl Default for HinfOptions {
    fn default() -> Self {
        HinfOptions { tolerance: 1e-6, gamma_max: 1e12, suboptimality: 1.0 }
    }
}

/// A controller and what it guarantees.
#[derive(Debug, Clone)]
pub struct HinfDesign {
    /// u = K v: inputs the measurements, outputs the controls.
    pub controller: StateSpace,
    /// The bound the controller is built for: ||F_l(P, K)||_inf < gamma.
    pub gamma: f64,
    /// The smallest feasible gamma the bisection found (the optimum to `tolerance`).
    pub gamma_optimal: f64,
    /// F_l(P, K), from w to z.
    pub closed_loop: StateSpace,
    /// ||F_l(P, K)||_inf, as the verification computed it (at most gamma).
    pub norm: f64,
    /// Every gamma the search tried, with the reason it was refused (None: feasible).
    pub trace: Vec<(f64, Option<String>)>,
}

impl HinfDesign {
    /// The gammas the search refused although this controller achieves less: the controller
    /// proves each of them feasible, so the Riccati tests refused them on rounding, and the
    /// bisection's optimum is not to be trusted. Empty for a consistent search.
    pub fn refused_on_rounding(&self) -> Vec<f64> {
        self.trace.iter().filter(|(gamma, why)| why.is_some() && *gamma > self.norm).map(|(gamma, _)| *gamma).collect()
    }
}

#[derive(Debug, Clone)]
struct Blocks {
    a: DMatrix<f64>,
    b1: DMatrix<f64>,
    b2: DMatrix<f64>,
    c1: DMatrix<f64>,
    c2: DMatrix<f64>,
    d11: DMatrix<f64>,
    d12: DMatrix<f64>,
    d21: DMatrix<f64>,
    d22: DMatrix<f64>,
}

impl Blocks {
    fn system(&self) -> StateSpace {
        let top = concat_columns(&self.d11, &self.d12);
        let bottom = concat_columns(&self.d21, &self.d22);
        StateSpace::new(
            self.a.clone(),
            concat_columns(&self.b1, &self.b2),
            concat_rows(&self.c1, &self.c2),
            concat_rows(&top, &bottom),
        )
        .expect("blocks of a valid plant form a valid plant")
    }
    fn m1(&self) -> usize {
        self.b1.ncols()
    }
    fn m2(&self) -> usize {
        self.b2.ncols()
    }
    fn p1(&self) -> usize {
        self.c1.nrows()
    }
    fn p2(&self) -> usize {
        self.c2.nrows()
    }
}

/// The problem with D12 = [0; I], D21 = [0 I] and the changes of variables that got there:
/// u = r12_inverse u~ and v~ = r21_inverse v (z and w are only rotated, which leaves norms alone).
struct Normalized {
    blocks: Blocks,
    r12_inverse: DMatrix<f64>,
    r21_inverse: DMatrix<f64>,
}

/// Columns that complete the orthonormal columns of `u` to an orthonormal basis: the
/// eigenvectors of I - U U^T with eigenvalue 1.
fn orthogonal_complement(u: &DMatrix<f64>) -> DMatrix<f64> {
    let p = u.nrows();
    let projector = DMatrix::identity(p, p) - u * u.transpose();
    let eigen = projector.symmetric_eigen();
    let keep: Vec<usize> = (0..p).filter(|&i| eigen.eigenvalues[i] > 0.5).collect();
    DMatrix::from_fn(p, keep.len(), |i, j| eigen.eigenvectors[(i, keep[j])])
}

/// Rank decisions on D12 and D21, relative to the largest singular value (as SB10PD's TOL).
const RANK_TOLERANCE: f64 = 1e-10;

/// Thin SVD of a full-rank-by-assumption matrix: (U, singular values, V), or the rank.
/// (U, singular values, V) of a thin SVD.
type Svd = (DMatrix<f64>, Vec<f64>, DMatrix<f64>);

fn svd_full_rank(m: &DMatrix<f64>, wanted: usize) -> Result<Svd, usize> {
    let svd = m.clone().svd(true, true);
    let sigma: Vec<f64> = svd.singular_values.iter().copied().collect();
    let largest = sigma.iter().copied().fold(0.0, f64::max);
    let rank = sigma.iter().filter(|&&s| s > RANK_TOLERANCE * largest.max(f64::MIN_POSITIVE) && s > 0.0).count();
    if rank < wanted {
        return Err(rank);
    }
    let (u, vt) = (svd.u.expect("requested"), svd.v_t.expect("requested"));
    Ok((u, sigma, vt.transpose()))
}

/// SB10PD's normalisation. D12 = U S V^T: z~ = [U_perp^T; U^T] z and u~ = S V^T u turn D12 into
/// [0; I]. D21 = U S V^T: w = [V_perp, V] w~ and v~ = (U S)^-1 v turn D21 into [0 I].
fn normalize(p: &Blocks) -> Result<Normalized, HinfError> {
    let (m1, m2, p1, p2) = (p.m1(), p.m2(), p.p1(), p.p2());
    let (u12, s12, v12) =
        svd_full_rank(&p.d12, m2).map_err(|rank| HinfError::ControlNotPenalised { rank, controls: m2 })?;
    if p1 < m2 {
        return Err(HinfError::ControlNotPenalised { rank: p1, controls: m2 });
    }
    let (u21, s21, v21) =
        svd_full_rank(&p.d21, p2).map_err(|rank| HinfError::MeasurementNoiseless { rank, measurements: p2 })?;
    if m1 < p2 {
        return Err(HinfError::MeasurementNoiseless { rank: m1, measurements: p2 });
    }
    // Rotation of z: first the directions D12 does not reach, then U12.
    let mut qz = DMatrix::zeros(p1, p1);
    qz.view_mut((0, 0), (p1 - m2, p1)).copy_from(&orthogonal_complement(&u12).transpose());
    qz.view_mut((p1 - m2, 0), (m2, p1)).copy_from(&u12.transpose());
    // u = V12 S12^-1 u~.
    let r12_inverse = DMatrix::from_fn(m2, m2, |i, j| v12[(i, j)] / s12[j]);
    // Rotation of w: w = Qw^T w~ with Qw = [V21_perp^T; V21^T].
    let mut qw = DMatrix::zeros(m1, m1);
    qw.view_mut((0, 0), (m1 - p2, m1)).copy_from(&orthogonal_complement(&v21).transpose());
    qw.view_mut((m1 - p2, 0), (p2, m1)).copy_from(&v21.transpose());
    // v~ = S21^-1 U21^T v.
    let r21_inverse = DMatrix::from_fn(p2, p2, |i, j| u21[(j, i)] / s21[i]);

    let mut d12 = DMatrix::zeros(p1, m2);
    d12.view_mut((p1 - m2, 0), (m2, m2)).fill_with_identity();
    let mut d21 = DMatrix::zeros(p2, m1);
    d21.view_mut((0, m1 - p2), (p2, p2)).fill_with_identity();
    let blocks = Blocks {
        a: p.a.clone(),
        b1: &p.b1 * qw.transpose(),
        b2: &p.b2 * &r12_inverse,
        c1: &qz * &p.c1,
        c2: &r21_inverse * &p.c2,
        d11: &qz * &p.d11 * qw.transpose(),
        d12,
        d21,
        d22: &r21_inverse * &p.d22 * &r12_inverse,
    };
    Ok(Normalized { blocks, r12_inverse, r21_inverse })
}

/// A diagonal similarity of the states that evens out the row and column norms of
/// [A B; C 0], in powers of two so that it adds no rounding (the idea of SLICOT's TB01ID and
/// LAPACK's DGEBAL). Structural plants mix displacements of micrometres with forces of newtons;
/// unbalanced, their Hamiltonians lose digits.
fn balance(p: &mut Blocks) {
    let n = p.a.nrows();
    for _sweep in 0..64 {
        let mut changed = false;
        for i in 0..n {
            let column: f64 = (0..n).filter(|&j| j != i).map(|j| p.a[(j, i)].powi(2)).sum::<f64>()
                + p.c1.column(i).norm_squared()
                + p.c2.column(i).norm_squared();
            let row: f64 = (0..n).filter(|&j| j != i).map(|j| p.a[(i, j)].powi(2)).sum::<f64>()
                + p.b1.row(i).norm_squared()
                + p.b2.row(i).norm_squared();
            let (column, row) = (column.sqrt(), row.sqrt());
            if column == 0.0 || row == 0.0 {
                continue;
            }
            // State i scaled by t: column norm c t, row norm r / t; best t = sqrt(r / c).
            let t = 2f64.powi((0.5 * (row / column).log2()).round() as i32);
            if t != 1.0 && column * t + row / t < 0.95 * (column + row) {
                p.a.column_mut(i).scale_mut(t);
                p.a.row_mut(i).scale_mut(1.0 / t);
                p.c1.column_mut(i).scale_mut(t);
                p.c2.column_mut(i).scale_mut(t);
                p.b1.row_mut(i).scale_mut(1.0 / t);
                p.b2.row_mut(i).scale_mut(1.0 / t);
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}

fn symmetrize(m: DMatrix<f64>) -> DMatrix<f64> {
    (&m + m.transpose()) * 0.5
}

fn inverse(m: &DMatrix<f64>, what: &'static str) -> Result<DMatrix<f64>, Formation> {
    if m.is_empty() {
        return Ok(m.clone());
    }
    m.clone().try_inverse().ok_or(Formation::Singular(what))
}

/// The lower Cholesky factor, for the D-hat blocks (empty stays empty).
fn cholesky_lower(m: &DMatrix<f64>, what: &'static str) -> Result<DMatrix<f64>, Formation> {
    if m.is_empty() {
        return Ok(m.clone());
    }
    symmetrize(m.clone()).cholesky().map(|c| c.l()).ok_or(Formation::NotPositiveDefinite(what))
}

/// Why the central controller at a gamma cannot be formed: a block to invert or factor
/// (named as in the formulas of `central_controller`) that does not allow it, or the
/// controller and loop built from it are not a valid system.
#[derive(Debug, Clone)]
enum Formation {
    Singular(&'static str),
    NotPositiveDefinite(&'static str),
    System(String),
}

impl std::fmt::Display for Formation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Formation::Singular(what) => write!(f, "{what} is singular"),
            Formation::NotPositiveDefinite(what) => write!(f, "{what} is not positive definite"),
            Formation::System(why) => f.write_str(why),
        }
    }
}

/// The D11 blocks of the normalised problem: rows split into p1 - m2 and m2, columns into
/// m1 - p2 and p2.
struct D11Parts {
    d1111: DMatrix<f64>,
    d1112: DMatrix<f64>,
    d1121: DMatrix<f64>,
    d1122: DMatrix<f64>,
}

fn split_d11(p: &Blocks) -> D11Parts {
    let (r, c) = (p.p1() - p.m2(), p.m1() - p.p2());
    let part = |i: usize, j: usize, nr: usize, nc: usize| p.d11.view((i, j), (nr, nc)).into_owned();
    D11Parts {
        d1111: part(0, 0, r, c),
        d1112: part(0, c, r, p.p2()),
        d1121: part(r, 0, p.m2(), c),
        d1122: part(r, c, p.m2(), p.p2()),
    }
}

/// The bound below which no controller exists whatever its dynamics: gamma must exceed
/// max(||[D1111 D1112]||, ||[D1111; D1121]||) (Zhou, Doyle & Glover, section 17.3).
fn feedthrough_bound(p: &Blocks) -> f64 {
    let d = split_d11(p);
    let top = if d.d1111.nrows() == 0 { DMatrix::zeros(0, 0) } else { concat_columns(&d.d1111, &d.d1112) };
    let left = if d.d1111.ncols() == 0 { DMatrix::zeros(0, 0) } else { concat_rows(&d.d1111, &d.d1121) };
    largest_singular_value(&top).max(largest_singular_value(&left))
}

fn concat_columns(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(a.nrows(), a.ncols() + b.ncols());
    m.view_mut((0, 0), a.shape()).copy_from(a);
    m.view_mut((0, a.ncols()), b.shape()).copy_from(b);
    m
}

fn concat_rows(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(a.nrows() + b.nrows(), a.ncols());
    m.view_mut((0, 0), a.shape()).copy_from(a);
    m.view_mut((a.nrows(), 0), b.shape()).copy_from(b);
    m
}

/// Why a gamma is not achievable.
#[derive(Debug, Clone)]
enum Infeasibility {
    Feedthrough(f64),
    XRiccati(RiccatiError),
    XIndefinite(f64),
    YRiccati(RiccatiError),
    YIndefinite(f64),
    Coupling(f64),
    Controller(Formation),
    Unstable(f64),
}

impl std::fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Infeasibility::Feedthrough(bound) => write!(f, "gamma must exceed the feedthrough bound {bound:e} of D11"),
            Infeasibility::XRiccati(e) => write!(f, "the X Riccati equation has no stabilising solution ({e})"),
            Infeasibility::XIndefinite(l) => write!(f, "X_inf is not positive semidefinite (eigenvalue {l:e})"),
            Infeasibility::YRiccati(e) => write!(f, "the Y Riccati equation has no stabilising solution ({e})"),
            Infeasibility::YIndefinite(l) => write!(f, "Y_inf is not positive semidefinite (eigenvalue {l:e})"),
            Infeasibility::Coupling(rho) => write!(f, "the coupling condition fails: rho(X Y) = {rho:e} >= gamma^2"),
            Infeasibility::Controller(why) => write!(f, "the central controller cannot be formed: {why}"),
            Infeasibility::Unstable(re) => write!(
                f,
                "the central controller does not stabilise the plant (a closed-loop pole at real part {re:e})"
            ),
        }
    }
}

/// The Riccati solutions at one gamma, with the gains F_inf and L_inf.
struct RiccatiPair {
    x: DMatrix<f64>,
    y: DMatrix<f64>,
    f: DMatrix<f64>,
    l: DMatrix<f64>,
}

fn smallest_eigenvalue(m: &DMatrix<f64>) -> f64 {
    m.clone().symmetric_eigen().eigenvalues.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Positive semidefinite up to rounding relative to the matrix's size.
fn semidefinite(m: &DMatrix<f64>) -> Result<(), f64> {
    let smallest = smallest_eigenvalue(m);
    if smallest >= -1e-9 * m.norm().max(f64::MIN_POSITIVE) {
        Ok(())
    } else {
        Err(smallest)
    }
}

/// X_inf and Y_inf of the normalised problem (D12 = [0; I], D21 = [0 I], D22 = 0) at `gamma`,
/// for a general D11 (Zhou, Doyle & Glover, section 17.3):
/// R = D1.^T D1. - diag(gamma^2 I, 0), X_inf = Ric([A 0; -C1^T C1 -A^T] - [B; -C1^T D1.] R^-1 [D1.^T C1 B^T]),
/// and the dual for Y_inf with R~ = D.1 D.1^T - diag(gamma^2 I, 0).
/// `bound` is [`feedthrough_bound`] of `p`, computed once per problem.
fn riccati_pair(p: &Blocks, bound: f64, gamma: f64) -> Result<RiccatiPair, Infeasibility> {
    if gamma <= bound * (1.0 + 1e-12) {
        return Err(Infeasibility::Feedthrough(bound));
    }
    let (m1, p1) = (p.m1(), p.p1());
    let g2 = gamma * gamma;
    let b = concat_columns(&p.b1, &p.b2);
    let c = concat_rows(&p.c1, &p.c2);
    let d1dot = concat_columns(&p.d11, &p.d12);
    let ddot1 = concat_rows(&p.d11, &p.d21);

    let mut r = d1dot.transpose() * &d1dot;
    for i in 0..m1 {
        r[(i, i)] -= g2;
    }
    let r_inverse = inverse(&r, "R").map_err(Infeasibility::Controller)?;
    let ax = &p.a - &b * &r_inverse * d1dot.transpose() * &p.c1;
    let gx = symmetrize(&b * &r_inverse * b.transpose());
    let qx =
        symmetrize(p.c1.transpose() * (DMatrix::identity(p1, p1) - &d1dot * &r_inverse * d1dot.transpose()) * &p.c1);
    let x = solve_care(&ax, &gx, &qx).map_err(Infeasibility::XRiccati)?.x;
    semidefinite(&x).map_err(Infeasibility::XIndefinite)?;

    let mut rt = &ddot1 * ddot1.transpose();
    for i in 0..p1 {
        rt[(i, i)] -= g2;
    }
    let rt_inverse = inverse(&rt, "R~").map_err(Infeasibility::Controller)?;
    let ay = p.a.transpose() - c.transpose() * &rt_inverse * &ddot1 * p.b1.transpose();
    let gy = symmetrize(c.transpose() * &rt_inverse * &c);
    let qy =
        symmetrize(&p.b1 * (DMatrix::identity(m1, m1) - ddot1.transpose() * &rt_inverse * &ddot1) * p.b1.transpose());
    let y = solve_care(&ay, &gy, &qy).map_err(Infeasibility::YRiccati)?.x;
    semidefinite(&y).map_err(Infeasibility::YIndefinite)?;

    // rho(X Y) = lambda_max(X^1/2 Y X^1/2) for semidefinite X and Y: a symmetric problem.
    let eigen = x.clone().symmetric_eigen();
    let root = &eigen.eigenvectors
        * DMatrix::from_diagonal(&eigen.eigenvalues.map(|l| l.max(0.0).sqrt()))
        * eigen.eigenvectors.transpose();
    let rho = symmetrize(&root * &y * &root).symmetric_eigen().eigenvalues.iter().copied().fold(0.0, f64::max);
    if rho >= g2 {
        return Err(Infeasibility::Coupling(rho));
    }
    let f = -&r_inverse * (d1dot.transpose() * &p.c1 + b.transpose() * &x);
    let l = -(&p.b1 * ddot1.transpose() + &y * c.transpose()) * &rt_inverse;
    Ok(RiccatiPair { x, y, f, l })
}

/// The central controller v~ -> u~ of the normalised problem with D22 = 0 (Zhou, Doyle & Glover,
/// section 17.3, the D11-partitioned formulas):
/// D^11 = -D1121 D1111^T (g^2 I - D1111 D1111^T)^-1 D1112 - D1122,
/// D^12 D^12^T = I - D1121 (g^2 I - D1111^T D1111)^-1 D1121^T,
/// D^21^T D^21 = I - D1112^T (g^2 I - D1111 D1111^T)^-1 D1112,
/// Z = (I - Y X / g^2)^-1, B^2 = Z (B2 + L12) D^12, C^2 = -D^21 (C2 + F12),
/// B^1 = -Z L2 + B^2 D^12^-1 D^11, C^1 = F2 + D^11 D^21^-1 C^2, A^ = A + B F + B^1 D^21^-1 C^2.
fn central_controller(p: &Blocks, gamma: f64, pair: &RiccatiPair) -> Result<StateSpace, Formation> {
    let (n, m1, m2, p1, p2) = (p.a.nrows(), p.m1(), p.m2(), p.p1(), p.p2());
    let g2 = gamma * gamma;
    let d = split_d11(p);
    let (r, c) = (p1 - m2, m1 - p2);
    let (f, l) = (&pair.f, &pair.l);
    let f12 = f.view((c, 0), (p2, n)).into_owned();
    let f2 = f.view((m1, 0), (m2, n)).into_owned();
    let l12 = l.view((0, r), (n, m2)).into_owned();
    let l2 = l.view((0, p1), (n, p2)).into_owned();

    let row_gram = inverse(&(DMatrix::identity(r, r) * g2 - &d.d1111 * d.d1111.transpose()), "g^2 I - D1111 D1111^T")?;
    let column_gram =
        inverse(&(DMatrix::identity(c, c) * g2 - d.d1111.transpose() * &d.d1111), "g^2 I - D1111^T D1111")?;
    let d11_hat = -&d.d1121 * d.d1111.transpose() * &row_gram * &d.d1112 - &d.d1122;
    let d12_hat =
        cholesky_lower(&(DMatrix::identity(m2, m2) - &d.d1121 * &column_gram * d.d1121.transpose()), "D^12 D^12^T")?;
    let d21_hat =
        cholesky_lower(&(DMatrix::identity(p2, p2) - d.d1112.transpose() * &row_gram * &d.d1112), "D^21^T D^21")?
            .transpose();
    let z = inverse(&(DMatrix::identity(n, n) - &pair.y * &pair.x / g2), "I - Y X / gamma^2")?;
    let b2_hat = &z * (&p.b2 + &l12) * &d12_hat;
    let c2_hat = -&d21_hat * (&p.c2 + &f12);
    let d12_hat_inverse = inverse(&d12_hat, "D^12")?;
    let d21_hat_inverse = inverse(&d21_hat, "D^21")?;
    let b1_hat = -&z * &l2 + &b2_hat * &d12_hat_inverse * &d11_hat;
    let c1_hat = &f2 + &d11_hat * &d21_hat_inverse * &c2_hat;
    let b = concat_columns(&p.b1, &p.b2);
    let a_hat = &p.a + &b * f + &b1_hat * &d21_hat_inverse * &c2_hat;
    StateSpace::new(a_hat, b1_hat, c1_hat, d11_hat).map_err(|e| Formation::System(e.to_string()))
}

/// Puts back what the normalisation took out: the loop shift for D22 (u = K0 (v - D22 u) gives
/// K = K0 (I + D22 K0)^-1) and the changes of variables u = R12^-1 u~, v~ = R21^-1 v.
fn denormalize(k: &StateSpace, normalized: &Normalized) -> Result<StateSpace, HinfError> {
    let k = denormalize_shift(k, &normalized.blocks.d22)?;
    let (r12, r21) = (&normalized.r12_inverse, &normalized.r21_inverse);
    StateSpace::new(k.a().clone(), k.b() * r21, r12 * k.c(), r12 * k.d() * r21)
        .map_err(|e| HinfError::Numerical(e.to_string()))
}

/// The loop shift alone: K = K0 (I + D22 K0)^-1.
fn denormalize_shift(k: &StateSpace, d22: &DMatrix<f64>) -> Result<StateSpace, HinfError> {
    let (ak, bk, ck, dk) = (k.a(), k.b(), k.c(), k.d());
    let m2 = ck.nrows();
    let shift = (DMatrix::identity(m2, m2) + dk * d22).try_inverse().ok_or(HinfError::IllPosed)?;
    let a = ak - bk * d22 * &shift * ck;
    let b = bk - bk * d22 * &shift * dk;
    StateSpace::new(a, b, &shift * ck, &shift * dk).map_err(|e| HinfError::Numerical(e.to_string()))
}

/// (A1) by the Popov-Belevitch-Hautus test on every mode that is not clearly stable.
fn check_stabilisable_detectable(p: &Blocks) -> Result<(), HinfError> {
    use nalgebra::Complex;
    let n = p.a.nrows();
    let scale = p.a.norm().max(1.0);
    for lambda in eigenvalues(&p.a).map_err(|e| HinfError::Numerical(e.to_string()))?.iter() {
        if lambda.re < -1e-9 * scale {
            continue;
        }
        let shifted = p.a.map(|x| Complex::new(x, 0.0)) - DMatrix::<Complex<f64>>::identity(n, n) * *lambda;
        let rank_deficient = |m: DMatrix<Complex<f64>>| {
            let sigma = m.svd(false, false).singular_values;
            let largest = sigma.iter().copied().fold(0.0, f64::max);
            sigma.len() < n || sigma.iter().copied().fold(f64::INFINITY, f64::min) <= 1e-10 * largest.max(scale)
        };
        let b2 = p.b2.map(|x| Complex::new(x, 0.0));
        let mut controllability = DMatrix::zeros(n, n + b2.ncols());
        controllability.view_mut((0, 0), (n, n)).copy_from(&shifted);
        controllability.view_mut((0, n), b2.shape()).copy_from(&b2);
        if rank_deficient(controllability) {
            return Err(HinfError::NotStabilisable { re: lambda.re, im: lambda.im });
        }
        let c2 = p.c2.map(|x| Complex::new(x, 0.0));
        let mut observability = DMatrix::zeros(n + c2.nrows(), n);
        observability.view_mut((0, 0), (n, n)).copy_from(&shifted);
        observability.view_mut((n, 0), c2.shape()).copy_from(&c2);
        if rank_deficient(observability) {
            return Err(HinfError::NotDetectable { re: lambda.re, im: lambda.im });
        }
    }
    Ok(())
}

/// (A3) and (A4) as gamma goes to infinity: the two Hamiltonians of the H2 problem have no
/// eigenvalue on the imaginary axis exactly when the rank conditions hold.
fn check_axis_conditions(p: &Blocks) -> Result<(), HinfError> {
    let ax = &p.a - &p.b2 * p.d12.transpose() * &p.c1;
    let gx = symmetrize(&p.b2 * p.b2.transpose());
    let p1 = p.p1();
    let qx = symmetrize(p.c1.transpose() * (DMatrix::identity(p1, p1) - &p.d12 * p.d12.transpose()) * &p.c1);
    match solve_care(&ax, &gx, &qx) {
        Err(RiccatiError::ImaginaryAxis { im, .. }) => return Err(HinfError::ControlAxis { omega: im.abs() }),
        Err(e @ RiccatiError::Schur) | Err(e @ RiccatiError::NonFinite(_)) => {
            return Err(HinfError::Numerical(e.to_string()))
        }
        _ => {}
    }
    let ay = p.a.transpose() - p.c2.transpose() * &p.d21 * p.b1.transpose();
    let gy = symmetrize(p.c2.transpose() * &p.c2);
    let m1 = p.m1();
    let qy = symmetrize(&p.b1 * (DMatrix::identity(m1, m1) - p.d21.transpose() * &p.d21) * p.b1.transpose());
    match solve_care(&ay, &gy, &qy) {
        Err(RiccatiError::ImaginaryAxis { im, .. }) => Err(HinfError::MeasurementAxis { omega: im.abs() }),
        Err(e @ RiccatiError::Schur) | Err(e @ RiccatiError::NonFinite(_)) => Err(HinfError::Numerical(e.to_string())),
        _ => Ok(()),
    }
}

/// The checked, normalised and balanced problem, ready for any gamma.
pub struct Problem {
    normalized: Normalized,
    plant: GeneralizedPlant,
    /// The feedthrough bound of D11, below which no gamma is feasible.
    floor: f64,
}

impl Problem {
    /// Checks (A1)-(A4) and normalises; the errors say which assumption fails.
    pub fn new(plant: &GeneralizedPlant) -> Result<Problem, HinfError> {
        let mut normalized = normalize(&plant.blocks())?;
        balance(&mut normalized.blocks);
        check_stabilisable_detectable(&normalized.blocks)?;
        check_axis_conditions(&normalized.blocks)?;
        let floor = feedthrough_bound(&normalized.blocks);
        Ok(Problem { normalized, plant: plant.clone(), floor })
    }

    /// The controller of the normalised problem at `gamma`, if gamma is feasible. As in SB10AD,
    /// feasible also means that the controller, put back into the plant, stabilises it: near the
    /// optimum the Riccati tests can pass on rounding while the controller no longer stabilises.
    fn attempt(&self, gamma: f64) -> Result<StateSpace, Infeasibility> {
        let blocks = &self.normalized.blocks;
        let pair = riccati_pair(blocks, self.floor, gamma)?;
        let k = central_controller(blocks, gamma, &pair).map_err(Infeasibility::Controller)?;
        let shifted = denormalize_shift(&k, &blocks.d22)
            .map_err(|e| Infeasibility::Controller(Formation::System(e.to_string())))?;
        let normalized_plant = blocks.system();
        let closed = lower_lft(&normalized_plant, &shifted)
            .map_err(|e| Infeasibility::Controller(Formation::System(e.to_string())))?;
        let abscissa =
            spectral_abscissa(closed.a()).map_err(|e| Infeasibility::Controller(Formation::System(e.to_string())))?;
        if abscissa >= 0.0 {
            return Err(Infeasibility::Unstable(abscissa));
        }
        Ok(k)
    }

    /// The central controller for a given gamma, or why that gamma is below the optimum.
    pub fn controller_at(&self, gamma: f64) -> Result<StateSpace, HinfError> {
        if !(gamma > 0.0 && gamma.is_finite()) {
            return Err(HinfError::Option { name: "gamma", value: gamma, reason: "must be positive and finite" });
        }
        let k = self.attempt(gamma).map_err(|why| HinfError::GammaTooSmall { gamma, reason: why.to_string() })?;
        denormalize(&k, &self.normalized)
    }

    /// The smallest feasible gamma to `options.tolerance`, and the controller for it.
    pub fn synthesize(&self, options: &HinfOptions) -> Result<HinfDesign, HinfError> {
        if !(options.tolerance > 0.0 && options.tolerance < 1.0) {
            return Err(HinfError::Option {
                name: "tolerance",
                value: options.tolerance,
                reason: "must lie in (0, 1)",
            });
        }
        if !(options.suboptimality >= 1.0 && options.suboptimality.is_finite()) {
            return Err(HinfError::Option {
                name: "suboptimality",
                value: options.suboptimality,
                reason: "must be at least 1",
            });
        }
        if !(options.gamma_max > 0.0 && options.gamma_max.is_finite()) {
            return Err(HinfError::Option {
                name: "gamma_max",
                value: options.gamma_max,
                reason: "must be positive and finite",
            });
        }
        let floor = self.floor;
        let mut trace = Vec::new();
        let mut feasible = |gamma: f64| {
            let verdict = self.attempt(gamma).err().map(|why| why.to_string());
            let ok = verdict.is_none();
            trace.push((gamma, verdict));
            ok
        };
        // Bracket the optimum within a factor of ten, walking down or up from 1 (or from
        // twice the feedthrough bound).
        let start = (2.0 * floor).max(1.0);
        let (mut low, mut high);
        if feasible(start) {
            high = start;
            while high / 10.0 > floor && high > 1e-300 && feasible(high / 10.0) {
                high /= 10.0;
            }
            low = (high / 10.0).max(floor);
        } else {
            low = start;
            high = start * 10.0;
            loop {
                if high > options.gamma_max {
                    let reason = match self.attempt(options.gamma_max) {
                        Err(why) => why.to_string(),
                        Ok(_) => "the bisection bracket was lost".into(),
                    };
                    return Err(HinfError::Infeasible { gamma: options.gamma_max, reason });
                }
                if feasible(high) {
                    break;
                }
                low = high;
                high *= 10.0;
            }
        }
        while high - low > options.tolerance * high {
            let middle = 0.5 * (low + high);
            if feasible(middle) {
                high = middle;
            } else {
                low = middle;
            }
        }
        // The controller is verified, not trusted: its closed loop must be stable and its norm
        // (computed from the frequency response) below gamma. Next to the optimum, rounding in
        // the Riccati solutions can break the bound; a slightly larger gamma then restores it.
        let mut last_failure = String::new();
        for relaxation in VERIFICATION_STEPS {
            let gamma = high * options.suboptimality * relaxation;
            let controller = match self.controller_at(gamma) {
                Ok(k) => k,
                Err(e) => {
                    last_failure = e.to_string();
                    continue;
                }
            };
            let closed_loop =
                lower_lft(self.plant.system(), &controller).map_err(|e| HinfError::Numerical(e.to_string()))?;
            match hinf_norm(&closed_loop, 1e-7) {
                Ok((norm, _)) if norm <= gamma * (1.0 + VERIFICATION_MARGIN) => {
                    return Ok(HinfDesign { controller, gamma, gamma_optimal: high, closed_loop, norm, trace });
                }
                Ok((norm, _)) => last_failure = format!("the closed loop reaches {norm:e} at gamma = {gamma:e}"),
                Err(why) => last_failure = format!("at gamma = {gamma:e}: {why}"),
            }
        }
        Err(HinfError::Numerical(format!(
            "no controller near the optimum {high:e} passed verification: {last_failure}"
        )))
    }
}

/// Factors on gamma tried, in order, until a controller passes verification.
const VERIFICATION_STEPS: [f64; 6] = [1.0, 1.0001, 1.001, 1.01, 1.03, 1.1];
/// The verified closed-loop norm may exceed gamma by this much (the norm's own tolerance).
const VERIFICATION_MARGIN: f64 = 1e-6;

/// Checks the plant and designs the controller for the optimal gamma (times
/// `options.suboptimality`).
pub fn synthesize(plant: &GeneralizedPlant, options: &HinfOptions) -> Result<HinfDesign, HinfError> {
    Problem::new(plant)?.synthesize(options)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plant(a: f64, b1: f64, b2: f64, c1: f64, c2: f64, d12: f64, d21: f64) -> GeneralizedPlant {
        // One state; z = [c1 x; d12 u], v = c2 x + d21 w2; w = [w1; w2].
        let sys = StateSpace::new(
            DMatrix::from_element(1, 1, a),
            DMatrix::from_row_slice(1, 3, &[b1, 0.0, b2]),
            DMatrix::from_row_slice(3, 1, &[c1, 0.0, c2]),
            DMatrix::from_row_slice(3, 3, &[0.0, 0.0, 0.0, 0.0, 0.0, d12, 0.0, d21, 0.0]),
        )
        .unwrap();
        GeneralizedPlant::new(sys, 1, 1).unwrap()
    }

    /// The defining property of the optimum: the closed loop's norm (computed independently of
    /// the Riccati equations, from the frequency response) reaches gamma but does not exceed it.
    #[test]
    fn closed_loop_norm_meets_gamma_on_a_scalar_problem() {
        let design = synthesize(&plant(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.1), &HinfOptions::default()).unwrap();
        let norm = super::super::analysis::hinf_norm(&design.closed_loop, 1e-9).unwrap().0;
        assert!(norm <= design.gamma * (1.0 + 1e-6), "{norm} > {}", design.gamma);
        assert!(norm >= design.gamma * 0.99, "{norm} well below {}: the bisection stopped early", design.gamma);
    }

    #[test]
    fn rank_conditions_name_what_to_add() {
        let no_effort = synthesize(&plant(1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.1), &HinfOptions::default()).unwrap_err();
        assert!(matches!(no_effort, HinfError::ControlNotPenalised { rank: 0, controls: 1 }), "{no_effort}");
        assert!(no_effort.to_string().contains("control-effort weight"));
        let no_noise = synthesize(&plant(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0), &HinfOptions::default()).unwrap_err();
        assert!(matches!(no_noise, HinfError::MeasurementNoiseless { .. }), "{no_noise}");
        assert!(no_noise.to_string().contains("sensor-noise weight"));
    }

    #[test]
    fn a_mode_on_the_imaginary_axis_that_no_weight_sees_is_reported() {
        // An undamped oscillator at 1 rad/s, excited by w1 and moved by u, but z = [0; u]
        // does not see it: (A3) fails at w = 1 rad/s.
        let sys = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]),
            DMatrix::from_row_slice(2, 3, &[0.0, 0.0, 0.0, 1.0, 0.0, 1.0]),
            DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
            DMatrix::from_row_slice(3, 3, &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0]),
        )
        .unwrap();
        let error = synthesize(&GeneralizedPlant::new(sys, 1, 1).unwrap(), &HinfOptions::default()).unwrap_err();
        match error {
            HinfError::ControlAxis { omega } => assert!((omega - 1.0).abs() < 1e-6, "{omega}"),
            other => panic!("expected the (A3) error, got {other}"),
        }
        assert!(error.to_string().contains("add damping"));
    }

    #[test]
    fn an_uncontrollable_unstable_mode_is_reported() {
        // x2' = x2 is unstable and neither u nor anything else reaches it.
        let sys = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 1.0]),
            DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
            DMatrix::from_row_slice(3, 2, &[1.0, 1.0, 0.0, 0.0, 1.0, 1.0]),
            DMatrix::from_row_slice(3, 3, &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0]),
        )
        .unwrap();
        let error = synthesize(&GeneralizedPlant::new(sys, 1, 1).unwrap(), &HinfOptions::default()).unwrap_err();
        assert!(matches!(error, HinfError::NotStabilisable { re, .. } if (re - 1.0).abs() < 1e-9), "{error}");
    }
}
