//! Closed-loop analysis for controller design: the lower linear fractional transformation
//! F_l(P, K) [3.67], the H-infinity norm, singular values over frequency and the stability
//! margins of a single loop.

use nalgebra::{Complex, DMatrix};

use crate::lti::{LtiError, StateSpace};

/// Schur sweeps allowed per row before an eigenvalue computation gives up.
const SCHUR_SWEEPS_PER_ROW: usize = 200;

/// Why a closed-loop analysis could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    #[error("the matrix has a non-finite entry")]
    NonFinite,
    #[error("{0} did not converge")]
    NotConverged(&'static str),
    /// Systems whose sizes do not fit together.
    #[error("{0}")]
    Dimensions(String),
    /// A matrix that must be inverted is singular; the text says which.
    #[error("{0}")]
    Singular(&'static str),
    #[error("the system is not stable (a pole at real part {abscissa:e}): its H-infinity norm is infinite")]
    Unstable { abscissa: f64 },
    #[error(transparent)]
    Lti(#[from] LtiError),
}

/// The command line and the synthesis report errors as text.
impl From<AnalysisError> for String {
    fn from(e: AnalysisError) -> Self {
        e.to_string()
    }
}

/// The eigenvalues of a real square matrix, from nalgebra's real Schur form with an iteration
/// limit: nalgebra's own `complex_eigenvalues` iterates without one and, on some inputs (any
/// non-finite entry among them), never returns.
pub fn eigenvalues(m: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, AnalysisError> {
    if m.iter().any(|x| !x.is_finite()) {
        return Err(AnalysisError::NonFinite);
    }
    // Scaled to unit norm first, so that tiny or huge entries do not stall the convergence test.
    let scale = m.amax();
    if scale == 0.0 {
        return Ok(vec![Complex::new(0.0, 0.0); m.nrows()]);
    }
    let limit = SCHUR_SWEEPS_PER_ROW * m.nrows().max(1);
    let schur = nalgebra::linalg::Schur::try_new(m / scale, f64::EPSILON, limit)
        .ok_or(AnalysisError::NotConverged("the Schur iteration for the eigenvalues"))?;
    Ok(schur.complex_eigenvalues().iter().map(|l| l * scale).collect())
}

/// The largest real part of the eigenvalues of `a` (negative: stable).
pub fn spectral_abscissa(a: &DMatrix<f64>) -> Result<f64, AnalysisError> {
    Ok(eigenvalues(a)?.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max))
}

/// The poles of a system, sorted by real part and then imaginary part.
pub fn poles(system: &StateSpace) -> Result<Vec<Complex<f64>>, AnalysisError> {
    let mut poles = eigenvalues(system.a())?;
    poles.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    Ok(poles)
}

/// F_l(P, K) = P11 + P12 K (I - P22 K)^-1 P21 [3.67], as a state space with the plant's states
/// first. `plant` has inputs [w; u] and outputs [z; v], with u as many as K's outputs and v as
/// many as K's inputs; the loop is u = K v.
pub fn lower_lft(plant: &StateSpace, k: &StateSpace) -> Result<StateSpace, AnalysisError> {
    let (m2, p2) = (k.outputs(), k.inputs());
    if m2 >= plant.inputs() || p2 >= plant.outputs() {
        return Err(AnalysisError::Dimensions(format!(
            "a controller with {p2} inputs and {m2} outputs does not fit a plant with {} inputs and {} outputs",
            plant.inputs(),
            plant.outputs()
        )));
    }
    let (n, nk) = (plant.states(), k.states());
    let (m1, p1) = (plant.inputs() - m2, plant.outputs() - p2);
    let view = |m: &DMatrix<f64>, r: usize, c: usize, nr: usize, nc: usize| m.view((r, c), (nr, nc)).into_owned();
    let (a, b, c, d) = (plant.a(), plant.b(), plant.c(), plant.d());
    let (b1, b2) = (view(b, 0, 0, n, m1), view(b, 0, m1, n, m2));
    let (c1, c2) = (view(c, 0, 0, p1, n), view(c, p1, 0, p2, n));
    let (d11, d12) = (view(d, 0, 0, p1, m1), view(d, 0, m1, p1, m2));
    let (d21, d22) = (view(d, p1, 0, p2, m1), view(d, p1, m1, p2, m2));
    // u = Ck xk + Dk v, v = C2 x + D21 w + D22 u: u = S (Dk C2 x + Ck xk + Dk D21 w), S = (I - Dk D22)^-1.
    let s = (DMatrix::identity(m2, m2) - k.d() * &d22)
        .try_inverse()
        .ok_or(AnalysisError::Singular("the loop is ill-posed: I - Dk D22 is singular"))?;
    let mut u_of_state = DMatrix::zeros(m2, n + nk);
    u_of_state.view_mut((0, 0), (m2, n)).copy_from(&(&s * k.d() * &c2));
    u_of_state.view_mut((0, n), (m2, nk)).copy_from(&(&s * k.c()));
    let u_of_input = &s * k.d() * &d21;
    // v as a function of the same: v = C2 x + D21 w + D22 u.
    let mut v_of_state = &d22 * &u_of_state;
    v_of_state.view_mut((0, 0), (p2, n)).add_assign(&c2);
    let v_of_input = &d21 + &d22 * &u_of_input;

    let mut acl = DMatrix::zeros(n + nk, n + nk);
    acl.view_mut((0, 0), (n, n)).copy_from(a);
    acl.view_mut((n, n), (nk, nk)).copy_from(k.a());
    let mut top = &b2 * &u_of_state;
    top.view_mut((0, 0), (n, n)).add_assign(a);
    acl.view_mut((0, 0), (n, n + nk)).copy_from(&top);
    let mut bottom = k.b() * &v_of_state;
    bottom.view_mut((0, n), (nk, nk)).add_assign(k.a());
    acl.view_mut((n, 0), (nk, n + nk)).copy_from(&bottom);
    let mut bcl = DMatrix::zeros(n + nk, m1);
    bcl.view_mut((0, 0), (n, m1)).copy_from(&(&b1 + &b2 * &u_of_input));
    bcl.view_mut((n, 0), (nk, m1)).copy_from(&(k.b() * &v_of_input));
    let mut ccl = &d12 * &u_of_state;
    ccl.view_mut((0, 0), (p1, n)).add_assign(&c1);
    let dcl = &d11 + &d12 * &u_of_input;
    Ok(StateSpace::new(acl, bcl, ccl, dcl)?)
}

trait AddAssign {
    fn add_assign(&mut self, other: &DMatrix<f64>);
}

impl<S: nalgebra::storage::StorageMut<f64, nalgebra::Dyn, nalgebra::Dyn>> AddAssign
    for nalgebra::Matrix<f64, nalgebra::Dyn, nalgebra::Dyn, S>
{
    fn add_assign(&mut self, other: &DMatrix<f64>) {
        for j in 0..self.ncols() {
            for i in 0..self.nrows() {
                self[(i, j)] += other[(i, j)];
            }
        }
    }
}

/// The largest singular value of a real matrix (0 for an empty one).
pub fn largest_singular_value(m: &DMatrix<f64>) -> f64 {
    if m.is_empty() {
        return 0.0;
    }
    m.clone().svd(false, false).singular_values.iter().copied().fold(0.0, f64::max)
}

/// The largest singular value of G(j omega).
pub fn largest_gain(system: &StateSpace, omega: f64) -> Result<f64, AnalysisError> {
    let g = system.frequency_response(omega)?;
    if g.is_empty() {
        return Ok(0.0);
    }
    Ok(g.svd(false, false).singular_values.iter().copied().fold(0.0, f64::max))
}

/// All singular values of G(j omega), largest first.
pub fn singular_values(system: &StateSpace, omega: f64) -> Result<Vec<f64>, AnalysisError> {
    let g = system.frequency_response(omega)?;
    let mut sigma: Vec<f64> = g.svd(false, false).singular_values.iter().copied().collect();
    sigma.sort_by(|a, b| b.total_cmp(a));
    Ok(sigma)
}

/// ||G||_inf of a stable system to relative accuracy `tolerance`, and the frequency (rad/s)
/// of the peak, by the algorithm of Bruinsma & Steinbuch ("A fast algorithm to compute the
/// H-infinity norm of a transfer function matrix", Systems & Control Letters 14, 1990): for a
/// level gamma above every gain found so far, the imaginary eigenvalues of the Hamiltonian
/// H(gamma) are the frequencies where a singular value crosses gamma; the gain at their
/// midpoints raises the lower bound, and the loop ends when H has none.
pub fn hinf_norm(system: &StateSpace, tolerance: f64) -> Result<(f64, f64), AnalysisError> {
    let abscissa = spectral_abscissa(system.a())?;
    if system.states() > 0 && abscissa >= 0.0 {
        return Err(AnalysisError::Unstable { abscissa });
    }
    let (a, b, c, d) = (system.a(), system.b(), system.c(), system.d());
    let n = a.nrows();
    // Initial lower bound: the gains at zero, at infinity and at each pole's natural frequency.
    let mut best = (largest_singular_value(d), f64::INFINITY);
    let mut candidates = vec![0.0];
    for pole in eigenvalues(a)? {
        candidates.push(pole.norm());
        candidates.push(pole.im.abs());
    }
    for omega in candidates {
        let gain = largest_gain(system, omega)?;
        if gain > best.0 {
            best = (gain, omega);
        }
    }
    if n == 0 {
        return Ok(best);
    }
    for _iteration in 0..100 {
        let gamma = (1.0 + 2.0 * tolerance) * best.0.max(f64::MIN_POSITIVE);
        let p = d.ncols();
        let mut r = d.transpose() * d;
        for i in 0..p {
            r[(i, i)] -= gamma * gamma;
        }
        let r_inverse = r.try_inverse().ok_or(AnalysisError::Singular("singular R in the norm Hamiltonian"))?;
        let q = d.nrows();
        let s = DMatrix::identity(q, q) - d * &r_inverse * d.transpose();
        let top_left = a - b * &r_inverse * d.transpose() * c;
        let mut h = DMatrix::zeros(2 * n, 2 * n);
        h.view_mut((0, 0), (n, n)).copy_from(&top_left);
        h.view_mut((0, n), (n, n)).copy_from(&(-(b * &r_inverse * b.transpose())));
        h.view_mut((n, 0), (n, n)).copy_from(&(-(c.transpose() * &s * c)));
        h.view_mut((n, n), (n, n)).copy_from(&(-top_left.transpose()));
        // Only frequencies where the Hamiltonian's eigenvalue is imaginary to rounding count.
        let scale = h.norm();
        let mut crossings: Vec<f64> = eigenvalues(&h)?
            .iter()
            .filter(|l| l.re.abs() <= 1e-8 * scale.max(1.0) && l.im >= 0.0)
            .map(|l| l.im)
            .collect();
        if crossings.is_empty() {
            return Ok(best);
        }
        crossings.sort_by(f64::total_cmp);
        let mut improved = false;
        let points: Vec<f64> = if crossings.len() == 1 {
            vec![crossings[0]]
        } else {
            crossings.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect()
        };
        for omega in points {
            let gain = largest_gain(system, omega)?;
            if gain > best.0 {
                best = (gain, omega);
                improved = true;
            }
        }
        if !improved {
            return Ok(best);
        }
    }
    Ok(best)
}

/// Stability margins of a single loop with return ratio L(s), closed as 1 / (1 + L).
#[derive(Debug, Clone, PartialEq)]
pub struct Margins {
    /// Smallest phase margin over all gain crossovers, degrees, and where (rad/s).
    pub phase_margin: Option<(f64, f64)>,
    /// Factor by which the gain may grow before instability (at a phase crossover), and where.
    pub gain_margin_up: Option<(f64, f64)>,
    /// Factor by which the gain may shrink before instability (conditionally stable loops).
    pub gain_margin_down: Option<(f64, f64)>,
    /// The time delay the loop tolerates at its worst gain crossover, s.
    pub delay_margin: Option<f64>,
}

/// Margins of the SISO return ratio `loop_gain` (one input, one output) from a dense
/// logarithmic sweep between `omega_min` and `omega_max` rad/s with each crossing refined by
/// bisection.
pub fn loop_margins(loop_gain: &StateSpace, omega_min: f64, omega_max: f64) -> Result<Margins, AnalysisError> {
    if loop_gain.inputs() != 1 || loop_gain.outputs() != 1 {
        return Err(AnalysisError::Dimensions("margins are defined here for one loop (one input, one output)".into()));
    }
    let at = |omega: f64| -> Result<Complex<f64>, AnalysisError> { Ok(loop_gain.frequency_response(omega)?[(0, 0)]) };
    let points = 20_000;
    let ratio = (omega_max / omega_min).ln();
    let omega_of = |i: usize| omega_min * (ratio * i as f64 / (points - 1) as f64).exp();
    let refine =
        |mut lo: f64, mut hi: f64, f: &dyn Fn(f64) -> Result<f64, AnalysisError>| -> Result<f64, AnalysisError> {
            let flo = f(lo)?;
            for _ in 0..60 {
                let mid = (lo * hi).sqrt();
                if (f(mid)? > 0.0) == (flo > 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            Ok((lo * hi).sqrt())
        };
    let magnitude = |omega: f64| -> Result<f64, AnalysisError> { Ok(at(omega)?.norm() - 1.0) };
    // Phase crossover: L real and negative, i.e. Im L changes sign while Re L < 0.
    let imaginary = |omega: f64| -> Result<f64, AnalysisError> { Ok(at(omega)?.im) };
    let mut margins = Margins { phase_margin: None, gain_margin_up: None, gain_margin_down: None, delay_margin: None };
    let mut previous = (omega_of(0), at(omega_of(0))?);
    for i in 1..points {
        let omega = omega_of(i);
        let value = at(omega)?;
        if (previous.1.norm() - 1.0) * (value.norm() - 1.0) < 0.0 {
            let crossover = refine(previous.0, omega, &magnitude)?;
            let l = at(crossover)?;
            // Phase margin: the angle from -1 to L on the unit circle, in (-180, 180].
            let margin = (-l).arg().to_degrees();
            let margin_abs = margin.abs();
            if margins.phase_margin.is_none_or(|(pm, _)| margin_abs < pm.abs()) {
                margins.phase_margin = Some((margin, crossover));
            }
            let delay = margin.to_radians() / crossover;
            if margin > 0.0 && margins.delay_margin.is_none_or(|d| delay < d) {
                margins.delay_margin = Some(delay);
            }
        }
        if previous.1.im * value.im < 0.0 {
            let crossing = refine(previous.0, omega, &imaginary)?;
            let l = at(crossing)?;
            if l.re < 0.0 {
                let factor = 1.0 / l.norm();
                if factor > 1.0 {
                    if margins.gain_margin_up.is_none_or(|(g, _)| factor < g) {
                        margins.gain_margin_up = Some((factor, crossing));
                    }
                } else if margins.gain_margin_down.is_none_or(|(g, _)| factor > g) {
                    margins.gain_margin_down = Some((factor, crossing));
                }
            }
        }
        previous = (omega, value);
    }
    Ok(margins)
}

/// Series connection `second` after `first` (y = second(first(u))).
pub fn series(first: &StateSpace, second: &StateSpace) -> Result<StateSpace, AnalysisError> {
    if first.outputs() != second.inputs() {
        return Err(AnalysisError::Dimensions(format!(
            "{} outputs cannot feed {} inputs",
            first.outputs(),
            second.inputs()
        )));
    }
    let (n1, n2) = (first.states(), second.states());
    let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
    a.view_mut((0, 0), (n1, n1)).copy_from(first.a());
    a.view_mut((n1, 0), (n2, n1)).copy_from(&(second.b() * first.c()));
    a.view_mut((n1, n1), (n2, n2)).copy_from(second.a());
    let mut b = DMatrix::zeros(n1 + n2, first.inputs());
    b.view_mut((0, 0), (n1, first.inputs())).copy_from(first.b());
    b.view_mut((n1, 0), (n2, first.inputs())).copy_from(&(second.b() * first.d()));
    let mut c = DMatrix::zeros(second.outputs(), n1 + n2);
    c.view_mut((0, 0), (second.outputs(), n1)).copy_from(&(second.d() * first.c()));
    c.view_mut((0, n1), (second.outputs(), n2)).copy_from(second.c());
    Ok(StateSpace::new(a, b, c, second.d() * first.d())?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first_order(pole: f64, gain: f64) -> StateSpace {
        StateSpace::new(
            DMatrix::from_element(1, 1, -pole),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::from_element(1, 1, gain),
            DMatrix::zeros(1, 1),
        )
        .unwrap()
    }

    #[test]
    fn norm_of_a_resonance_is_its_closed_form_peak() {
        // 1 / (s^2 + 2 xi w s + w^2): peak 1 / (2 xi sqrt(1 - xi^2) w^2) at w sqrt(1 - 2 xi^2).
        let (w, xi) = (3.0f64, 0.05f64);
        let system = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * xi * w]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
            DMatrix::zeros(1, 1),
        )
        .unwrap();
        let (norm, omega) = hinf_norm(&system, 1e-10).unwrap();
        let peak = 1.0 / (2.0 * xi * (1.0 - xi * xi).sqrt() * w * w);
        assert!((norm / peak - 1.0).abs() < 1e-8, "{norm} vs {peak}");
        assert!((omega / (w * (1.0 - 2.0 * xi * xi).sqrt()) - 1.0).abs() < 1e-4);
    }

    #[test]
    fn feedback_through_the_lft_matches_the_closed_form() {
        // P = [[0, 1], [1, G]] with G = 1/(s + 1): F_l = K / (1 - G K); with K = -2,
        // F_l = -2 (s + 1) / (s + 3).
        let plant = StateSpace::new(
            DMatrix::from_element(1, 1, -1.0),
            DMatrix::from_row_slice(1, 2, &[0.0, 1.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]),
        )
        .unwrap();
        let k = StateSpace::new(
            DMatrix::zeros(0, 0),
            DMatrix::zeros(0, 1),
            DMatrix::zeros(1, 0),
            DMatrix::from_element(1, 1, -2.0),
        )
        .unwrap();
        let closed = lower_lft(&plant, &k).unwrap();
        for omega in [0.0, 0.5, 3.0, 40.0] {
            let s = Complex::new(0.0, omega);
            let expected = -2.0 * (s + 1.0) / (s + 3.0);
            assert!((closed.frequency_response(omega).unwrap()[(0, 0)] - expected).norm() < 1e-12);
        }
    }

    #[test]
    fn margins_of_a_delay_free_integrator_loop() {
        // L = 10 / (s (s + 1))... as 10 / s times 1 / (s + 1): crossover where w sqrt(w^2 + 1) = 10.
        let loop_gain = series(&first_order(1e-9, 10.0), &first_order(1.0, 1.0)).unwrap();
        let margins = loop_margins(&loop_gain, 1e-3, 1e3).unwrap();
        let wc = ((-1.0 + (1.0f64 + 400.0).sqrt()) / 2.0).sqrt();
        let (pm, w) = margins.phase_margin.unwrap();
        assert!((w / wc - 1.0).abs() < 1e-6);
        assert!((pm - (90.0 - wc.atan().to_degrees())).abs() < 1e-3, "{pm}");
        assert!(margins.gain_margin_up.is_none());
    }
}
