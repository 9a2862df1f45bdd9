//! Linear time-invariant systems: continuous state space, transfer functions, exact
//! zero-order-hold discretisation and frequency response.

mod modal;
mod panel;

pub use modal::{component_digest, ComponentDecomposition, ModalBlock, ModalDiscrete, ModalError, ModalForm};
use panel::PanelMatrix;

use nalgebra::{Complex, DMatrix};

/// The largest 1-norm of [[A, B], [0, 0]] h whose exponential is formed (see
/// `StateSpace::discretize_zoh`).
pub const MAX_EXPONENT_NORM: f64 = 1e30;

/// Why a linear system could not be built or discretised.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LtiError {
    #[error("matrix {name} is {rows}x{cols}, expected {expected_rows}x{expected_cols}")]
    Dimension { name: &'static str, rows: usize, cols: usize, expected_rows: usize, expected_cols: usize },
    #[error("matrix {name} has a non-finite entry at ({row}, {col})")]
    NonFinite { name: &'static str, row: usize, col: usize },
    #[error("communication step {0:e} s must be positive and finite")]
    Step(f64),
    #[error(
        "the matrix exponential for step {0:e} s cannot be formed (the system is too fast or unstable for this step)"
    )]
    Exponential(f64),
    #[error("transfer function: {0}")]
    TransferFunction(String),
    #[error("the system is singular at {0} rad/s (a pole on the imaginary axis)")]
    SingularAt(f64),
    /// A parameter of a transfer function refused by validate.rs.
    #[error(transparent)]
    Invalid(#[from] crate::validate::InvalidValue),
}

fn check_finite(name: &'static str, m: &DMatrix<f64>) -> Result<(), LtiError> {
    match m.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        // nalgebra stores column-major.
        Some(k) => Err(LtiError::NonFinite { name, row: k % m.nrows(), col: k / m.nrows() }),
    }
}

fn check_shape(name: &'static str, m: &DMatrix<f64>, rows: usize, cols: usize) -> Result<(), LtiError> {
    if m.nrows() == rows && m.ncols() == cols {
        Ok(())
    } else {
        Err(LtiError::Dimension { name, rows: m.nrows(), cols: m.ncols(), expected_rows: rows, expected_cols: cols })
    }
}

/// x' = A x + B u, y = C x + D u.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
}

impl StateSpace {
    /// Checks that the four matrices fit together and hold only finite numbers.
    pub fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> Result<Self, LtiError> {
        let n = a.nrows();
        check_shape("A", &a, n, n)?;
        check_shape("B", &b, n, b.ncols())?;
        check_shape("C", &c, c.nrows(), n)?;
        check_shape("D", &d, c.nrows(), b.ncols())?;
        for (name, m) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            check_finite(name, m)?;
        }
        Ok(StateSpace { a, b, c, d })
    }

    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }
    pub fn c(&self) -> &DMatrix<f64> {
        &self.c
    }
    pub fn d(&self) -> &DMatrix<f64> {
        &self.d
    }
    pub fn states(&self) -> usize {
        self.a.nrows()
    }
    pub fn inputs(&self) -> usize {
        self.b.ncols()
    }
    pub fn outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Exact discretisation for inputs held constant over `step`: the exponential of the
    /// augmented matrix [[A, B], [0, 0]] step gives Ad = e^{A h} and Bd = int_0^h e^{A t} dt B
    /// in one go (Van Loan's construction).
    pub fn discretize_zoh(&self, step: f64) -> Result<DiscreteStateSpace, LtiError> {
        if !(step > 0.0 && step.is_finite()) {
            return Err(LtiError::Step(step));
        }
        let (n, m) = (self.states(), self.inputs());
        let mut augmented = DMatrix::<f64>::zeros(n + m, n + m);
        augmented.view_mut((0, 0), (n, n)).copy_from(&(&self.a * step));
        augmented.view_mut((0, n), (n, m)).copy_from(&(&self.b * step));
        // nalgebra's exponential squares log2 of its norm estimate (from |A^8|^(1/8)) times:
        // once A h is so large that A^8 overflows, that count is infinite and the call never
        // returns. No system this crate steps comes near the bound (the stiffest plant mode,
        // 3e4 rad/s, times a 1e6 s step is 3e10); beyond it the exponential cannot be formed.
        let norm = (0..augmented.ncols())
            .map(|j| augmented.column(j).iter().map(|x| x.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        if norm.is_nan() || norm > MAX_EXPONENT_NORM {
            return Err(LtiError::Exponential(step));
        }
        let exponential = augmented.exp();
        if exponential.iter().any(|x| !x.is_finite()) {
            return Err(LtiError::Exponential(step));
        }
        let ad = exponential.view((0, 0), (n, n)).into_owned();
        let bd = exponential.view((0, n), (n, m)).into_owned();
        // The exponential of a block-diagonal A is block diagonal, and the Pade approximant
        // keeps the zeros exact: the packing skips whatever exact zeros there are.
        let packed = PanelMatrix::new(&exponential.view((0, 0), (n, n + m)).into_owned());
        Ok(DiscreteStateSpace { ad, bd, packed, step })
    }

    /// The complex gain matrix C (j omega I - A)^-1 B + D at `omega` rad/s.
    pub fn frequency_response(&self, omega: f64) -> Result<DMatrix<Complex<f64>>, LtiError> {
        let n = self.states();
        let to_complex = |m: &DMatrix<f64>| m.map(|x| Complex::new(x, 0.0));
        let mut resolvent = -to_complex(&self.a);
        for i in 0..n {
            resolvent[(i, i)] += Complex::new(0.0, omega);
        }
        let solution = resolvent.lu().solve(&to_complex(&self.b)).ok_or(LtiError::SingularAt(omega))?;
        Ok(to_complex(&self.c) * solution + to_complex(&self.d))
    }
}

/// The state update x[k+1] = Ad x[k] + Bd u[k] for one step size; the output equation is the
/// continuous system's, the same at every step.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteStateSpace {
    ad: DMatrix<f64>,
    bd: DMatrix<f64>,
    /// [Ad, Bd] packed for the step (panel.rs): the rows of a filter of a bank read only its
    /// own states and the inputs it takes, and the packing stores only those, so a bank steps
    /// each filter on its own at a cost of the sum of n_k (n_k + m_k) rather than n (n + m).
    packed: PanelMatrix,
    step: f64,
}

impl DiscreteStateSpace {
    pub fn ad(&self) -> &DMatrix<f64> {
        &self.ad
    }
    pub fn bd(&self) -> &DMatrix<f64> {
        &self.bd
    }
    pub fn step(&self) -> f64 {
        self.step
    }

    /// The bytes of [Ad, Bd] one step reads (panel.rs): only the entries that are not zero,
    /// grouped by the columns their rows read.
    pub fn packed_bytes(&self) -> usize {
        self.packed.bytes()
    }

    /// x <- Ad x + Bd u, with `joined` = [x; u], without allocating (`scratch` has the length
    /// of x). Each x_i adds Ad's entries then Bd's in column order, one fused multiply-add
    /// each, over the entries that are not zero (a skipped 0 u_j adds a zero, which changes no
    /// sum but the sign of a zero).
    #[inline]
    pub fn advance(&self, joined: &mut [f64], scratch: &mut [f64]) {
        let n = self.ad.nrows();
        scratch.fill(0.0);
        self.packed.accumulate(scratch, joined);
        joined[..n].copy_from_slice(scratch);
    }
}

/// A continuous system with its discretisations for the step sizes seen lately, so that a
/// master may vary the communication step without paying a matrix exponential per step.
#[derive(Debug, Clone)]
pub struct ZohCache {
    system: StateSpace,
    /// Most recently used first; keyed by the exact bits of the step.
    entries: Vec<DiscreteStateSpace>,
    capacity: usize,
    /// [C, D] packed for the outputs (panel.rs): a bank's outputs each read the states of a
    /// few filters, and the packing stores only those.
    observation: PanelMatrix,
}

impl ZohCache {
    /// The number of step sizes kept: enough for a master that alternates a few steps (for
    /// example a regular step and a shorter one to reach an event or the stop time).
    pub const DEFAULT_CAPACITY: usize = 8;

    pub fn new(system: StateSpace) -> Self {
        let observation = PanelMatrix::side_by_side(&system.c, &system.d);
        ZohCache { system, entries: Vec::new(), capacity: Self::DEFAULT_CAPACITY, observation }
    }

    pub fn system(&self) -> &StateSpace {
        &self.system
    }

    /// Steps closer than this (relative) share a discretisation. Masters that keep time in
    /// integers and convert each communication point to a double (libcosim does) pass steps
    /// that jitter by a few ulps around the nominal one; a fresh matrix exponential for each
    /// would cost time and make the result depend on the master's rounding (at t = 1000 s an
    /// ulp of t is 1e-13 s, 1e-10 of a 1 ms step). The master's clock stays the reference for
    /// time; only the discretisation is shared, and a relative change of 1e-9 in h moves it
    /// far less than the model's own uncertainty.
    pub const SAME_STEP: f64 = 1e-9;

    /// The discretisation for `step` (or for a cached step within [`Self::SAME_STEP`] of it),
    /// computed on first use.
    pub fn get(&mut self, step: f64) -> Result<&DiscreteStateSpace, LtiError> {
        match self.entries.iter().position(|e| (e.step - step).abs() <= Self::SAME_STEP * e.step) {
            Some(0) => {}
            Some(k) => {
                let hit = self.entries.remove(k);
                self.entries.insert(0, hit);
            }
            None => {
                let fresh = self.system.discretize_zoh(step)?;
                self.entries.truncate(self.capacity - 1);
                self.entries.insert(0, fresh);
            }
        }
        Ok(&self.entries[0])
    }

    /// y <- C x + D u of the continuous system (the same at every step size), with `joined` =
    /// [x; u], without allocating. Each output adds C's entries then D's in column order, one
    /// fused multiply-add each, over the entries that are not zero.
    #[inline]
    pub fn output(&self, joined: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        self.observation.accumulate(y, joined);
    }
}

/// A continuous system being stepped: its state, its held inputs and its outputs, with the
/// discretisations cached per step size. Allocates nothing per step.
#[derive(Debug, Clone)]
pub struct LinearBlock {
    zoh: ZohCache,
    /// [x; u]: the state and the held inputs side by side, as the packed products read them.
    joined: Vec<f64>,
    scratch: Vec<f64>,
    output: Vec<f64>,
    /// The outputs a step forms, when not all (see [`LinearBlock::focus`]).
    focus: Option<panel::RowSelection>,
}

impl LinearBlock {
    /// Starts at rest (zero state, zero inputs).
    pub fn new(system: StateSpace) -> Self {
        let (n, m, p) = (system.states(), system.inputs(), system.outputs());
        LinearBlock {
            zoh: ZohCache::new(system),
            joined: vec![0.0; n + m],
            scratch: vec![0.0; n],
            output: vec![0.0; p],
            focus: None,
        }
    }

    /// As [`ModalBlock::focus`]: a step forms only the outputs `rows` (None: all).
    pub fn focus(&mut self, rows: Option<&[usize]>) {
        let system = &self.zoh.system;
        self.focus = rows.map(|rows| panel::RowSelection::new(&system.c, &system.d, rows));
    }

    fn states(&self) -> usize {
        self.scratch.len()
    }

    /// The inputs held from now on.
    pub fn input_mut(&mut self) -> &mut [f64] {
        let n = self.states();
        &mut self.joined[n..]
    }

    /// y = C x + D u for the current state and inputs.
    pub fn update_output(&mut self) -> &[f64] {
        self.zoh.output(&self.joined, &mut self.output);
        &self.output
    }

    pub fn output(&self) -> &[f64] {
        &self.output
    }

    /// Advances the state over `step` with the inputs held, then updates the outputs. On
    /// error (a step the exponential cannot take) the state is unchanged.
    pub fn advance(&mut self, step: f64) -> Result<&[f64], LtiError> {
        let discrete = self.zoh.get(step)?;
        discrete.advance(&mut self.joined, &mut self.scratch);
        match &self.focus {
            Some(selection) => {
                selection.product(&mut self.output, &self.joined);
                Ok(&self.output)
            }
            None => Ok(self.update_output()),
        }
    }

    pub fn state(&self) -> &[f64] {
        &self.joined[..self.states()]
    }

    /// Restores a state saved with [`LinearBlock::state`].
    pub fn set_state(&mut self, state: &[f64]) -> Result<(), LtiError> {
        let n = self.states();
        restore_slice(&mut self.joined[..n], state)
    }
}

/// How a [`Stepper`] advances its system: both are the exact zero-order hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stepping {
    /// x <- Ad x + Bd u with dense Ad, Bd (the reference).
    Dense,
    /// The real block-diagonal modal form ([`ModalForm`]): cost n (m + p) per step.
    Modal,
}

/// A linear system being stepped in either form, behind one interface.
#[derive(Debug, Clone)]
pub enum Stepper {
    Dense(LinearBlock),
    Modal(ModalBlock),
}

impl Stepper {
    /// # Errors
    /// A [`ModalError`] when the modal form is asked for and `system` has none.
    pub fn new(system: StateSpace, stepping: Stepping) -> Result<Self, ModalError> {
        Self::with_stored(system, stepping, &[])
    }

    /// As [`Stepper::new`], the modal form taking the decompositions `stored` holds for its
    /// components ([`ModalForm::with_stored`]).
    ///
    /// # Errors
    /// As [`Stepper::new`], and [`ModalError::StoredMismatch`] when a stored decomposition
    /// names a component's matrix but does not reproduce it.
    pub fn with_stored(
        system: StateSpace,
        stepping: Stepping,
        stored: &[ComponentDecomposition],
    ) -> Result<Self, ModalError> {
        Ok(match stepping {
            Stepping::Dense => Stepper::Dense(LinearBlock::new(system)),
            Stepping::Modal => Stepper::Modal(ModalBlock::new(ModalForm::with_stored(&system, stored)?)),
        })
    }

    pub fn input_mut(&mut self) -> &mut [f64] {
        match self {
            Stepper::Dense(b) => b.input_mut(),
            Stepper::Modal(b) => b.input_mut(),
        }
    }

    pub fn update_output(&mut self) -> &[f64] {
        match self {
            Stepper::Dense(b) => b.update_output(),
            Stepper::Modal(b) => b.update_output(),
        }
    }

    pub fn advance(&mut self, step: f64) -> Result<&[f64], LtiError> {
        match self {
            Stepper::Dense(b) => b.advance(step),
            Stepper::Modal(b) => b.advance(step),
        }
    }

    /// The state in the stepper's own coordinates (x, or the modal z).
    pub fn state(&self) -> &[f64] {
        match self {
            Stepper::Dense(b) => b.state(),
            Stepper::Modal(b) => b.state(),
        }
    }

    pub fn set_state(&mut self, state: &[f64]) -> Result<(), LtiError> {
        match self {
            Stepper::Dense(b) => b.set_state(state),
            Stepper::Modal(b) => b.set_state(state),
        }
    }

    /// Form only the outputs `rows` at each step (None: all); see [`ModalBlock::focus`].
    pub fn focus(&mut self, rows: Option<&[usize]>) {
        match self {
            Stepper::Dense(b) => b.focus(rows),
            Stepper::Modal(b) => b.focus(rows),
        }
    }
}

/// Copies a saved state into a block's, refusing one of another length.
pub(crate) fn restore_slice(into: &mut [f64], state: &[f64]) -> Result<(), LtiError> {
    if state.len() != into.len() {
        return Err(LtiError::Dimension {
            name: "state",
            rows: state.len(),
            cols: 1,
            expected_rows: into.len(),
            expected_cols: 1,
        });
    }
    into.copy_from_slice(state);
    Ok(())
}

/// A single-input single-output transfer function num(s)/den(s), coefficients in descending
/// powers of s.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    pub numerator: Vec<f64>,
    pub denominator: Vec<f64>,
}

impl TransferFunction {
    pub fn new(numerator: Vec<f64>, denominator: Vec<f64>) -> Result<Self, LtiError> {
        let strip = |p: Vec<f64>| -> Vec<f64> {
            let first = p.iter().position(|c| *c != 0.0).unwrap_or(p.len());
            p[first..].to_vec()
        };
        let (numerator, denominator) = (strip(numerator), strip(denominator));
        if numerator.iter().chain(&denominator).any(|c| !c.is_finite()) {
            return Err(LtiError::TransferFunction("a coefficient is not finite".into()));
        }
        if denominator.is_empty() {
            return Err(LtiError::TransferFunction("the denominator is zero".into()));
        }
        if numerator.len() > denominator.len() {
            return Err(LtiError::TransferFunction(format!(
                "improper: numerator degree {} exceeds denominator degree {}",
                numerator.len() - 1,
                denominator.len() - 1
            )));
        }
        Ok(TransferFunction { numerator, denominator })
    }

    /// Several transfer functions over one denominator as one single-input system with an
    /// output each, in the controllable canonical form (which depends on the denominator only,
    /// so the outputs share its states): a bank of filters at the cost of one.
    pub fn bank(numerators: &[Vec<f64>], denominator: Vec<f64>) -> Result<StateSpace, LtiError> {
        let realised = numerators
            .iter()
            .map(|num| TransferFunction::new(num.clone(), denominator.clone())?.to_state_space())
            .collect::<Result<Vec<_>, _>>()?;
        let first = realised.first().ok_or_else(|| LtiError::TransferFunction("a bank of no filters".into()))?;
        let n = first.states();
        let c = DMatrix::from_fn(realised.len(), n, |o, j| realised[o].c()[(0, j)]);
        let d = DMatrix::from_fn(realised.len(), 1, |o, _| realised[o].d()[(0, 0)]);
        StateSpace::new(first.a().clone(), first.b().clone(), c, d)
    }

    /// The controllable canonical realisation.
    pub fn to_state_space(&self) -> Result<StateSpace, LtiError> {
        let lead = self.denominator[0];
        let den: Vec<f64> = self.denominator.iter().map(|c| c / lead).collect();
        let n = den.len() - 1;
        // Pad the numerator to the denominator's length, then split off the direct term.
        let mut num = vec![0.0; den.len() - self.numerator.len()];
        num.extend(self.numerator.iter().map(|c| c / lead));
        let direct = num[0];
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, 1);
        let mut c = DMatrix::zeros(1, n);
        if n > 0 {
            for j in 0..n {
                a[(0, j)] = -den[j + 1];
                c[(0, j)] = num[j + 1] - direct * den[j + 1];
            }
            for i in 1..n {
                a[(i, i - 1)] = 1.0;
            }
            b[(0, 0)] = 1.0;
        }
        StateSpace::new(a, b, c, DMatrix::from_element(1, 1, direct))
    }
}

/// One path of [`sum_of_paths`]: a single-input `system` that reads the weighted sum
/// `weights . u` of the inputs and adds its outputs to the outputs from `output` on (a bank of
/// filters that share their states, such as [`TransferFunction::bank`], fills several).
#[derive(Debug, Clone)]
pub struct Path {
    pub system: StateSpace,
    pub weights: Vec<f64>,
    pub output: usize,
}

/// The multi-input multi-output system y_o = sum over the paths into o of G_k(s) (w_k . u):
/// the paths' states side by side (A block diagonal), each path's B spread over the inputs by
/// its weights. A bank of filters, or a mixing matrix followed by one filter per channel.
pub fn sum_of_paths(paths: &[Path], inputs: usize, outputs: usize) -> Result<StateSpace, LtiError> {
    let states: usize = paths.iter().map(|p| p.system.states()).sum();
    let (mut a, mut b) = (DMatrix::zeros(states, states), DMatrix::zeros(states, inputs));
    let (mut c, mut d) = (DMatrix::zeros(outputs, states), DMatrix::zeros(outputs, inputs));
    let mut at = 0;
    for (k, path) in paths.iter().enumerate() {
        let g = &path.system;
        if g.inputs() != 1 || path.weights.len() != inputs || path.output + g.outputs() > outputs {
            return Err(LtiError::TransferFunction(format!(
                "path {k}: a {}x{} system with {} weights into output {} of a {inputs}-input, {outputs}-output sum",
                g.outputs(),
                g.inputs(),
                path.weights.len(),
                path.output
            )));
        }
        let n = g.states();
        a.view_mut((at, at), (n, n)).copy_from(g.a());
        for (j, &w) in path.weights.iter().enumerate() {
            for i in 0..n {
                b[(at + i, j)] += g.b()[(i, 0)] * w;
            }
            for o in 0..g.outputs() {
                d[(path.output + o, j)] += g.d()[(o, 0)] * w;
            }
        }
        for o in 0..g.outputs() {
            for i in 0..n {
                c[(path.output + o, at + i)] = g.c()[(o, i)];
            }
        }
        at += n;
    }
    StateSpace::new(a, b, c, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A first-order lag 1/(tau s + 1) has the closed-form ZOH discretisation
    /// Ad = e^{-h/tau}, Bd = 1 - e^{-h/tau}.
    #[test]
    fn zoh_of_first_order_lag_matches_closed_form() {
        let tau = 0.37;
        let ss = TransferFunction::new(vec![1.0], vec![tau, 1.0]).unwrap().to_state_space().unwrap();
        let h = 0.01;
        let d = ss.discretize_zoh(h).unwrap();
        let ad = (-h / tau).exp();
        assert!((d.ad()[(0, 0)] - ad).abs() < 1e-15);
        // Bd times C must equal 1 - ad for unit DC gain.
        let gain = d.bd()[(0, 0)] * ss.c()[(0, 0)];
        assert!((gain - (1.0 - ad)).abs() < 1e-15);
    }

    /// A double integrator discretises to [[1, h], [0, 1]], [h^2/2, h] exactly.
    #[test]
    fn zoh_of_double_integrator_is_exact() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let ss = StateSpace::new(a, b, DMatrix::identity(2, 2), DMatrix::zeros(2, 1)).unwrap();
        let h = 1e-3;
        let d = ss.discretize_zoh(h).unwrap();
        assert_eq!(d.ad()[(0, 1)], h);
        assert!((d.bd()[(0, 0)] - h * h / 2.0).abs() < 1e-20);
        assert_eq!(d.bd()[(1, 0)], h);
    }

    #[test]
    fn frequency_response_of_lag() {
        let tau = 0.2;
        let ss = TransferFunction::new(vec![1.0], vec![tau, 1.0]).unwrap().to_state_space().unwrap();
        let w = 3.0;
        let g = ss.frequency_response(w).unwrap()[(0, 0)];
        let expected = Complex::new(1.0, 0.0) / Complex::new(1.0, w * tau);
        assert!((g - expected).norm() < 1e-14);
    }

    #[test]
    fn cache_reuses_and_evicts() {
        let ss = TransferFunction::new(vec![1.0], vec![1.0, 1.0]).unwrap().to_state_space().unwrap();
        let mut cache = ZohCache::new(ss);
        for k in 0..20 {
            let h = 1e-3 * (1.0 + k as f64);
            assert_eq!(cache.get(h).unwrap().step(), h);
        }
        assert_eq!(cache.entries.len(), ZohCache::DEFAULT_CAPACITY);
        assert!(cache.get(0.0).is_err());
        assert!(cache.get(f64::NAN).is_err());
    }

    #[test]
    fn steps_within_rounding_share_one_discretisation() {
        let ss = TransferFunction::new(vec![1.0], vec![1.0, 1.0]).unwrap().to_state_space().unwrap();
        let mut cache = ZohCache::new(ss);
        let nominal = cache.get(1e-3).unwrap().ad()[(0, 0)];
        // 0.009 - 0.008 in doubles, as a master with an integer clock computes it.
        let jittered = 0.009f64 - 0.008;
        assert_ne!(jittered.to_bits(), 1e-3f64.to_bits());
        assert_eq!(cache.get(jittered).unwrap().ad()[(0, 0)].to_bits(), nominal.to_bits());
        assert_eq!(cache.entries.len(), 1);
        assert_eq!(cache.get(1.001e-3).unwrap().step(), 1.001e-3);
    }

    #[test]
    fn bad_shapes_and_values_are_refused() {
        let a = DMatrix::from_element(2, 2, 1.0);
        let b = DMatrix::from_element(3, 1, 1.0);
        assert!(matches!(
            StateSpace::new(a.clone(), b, DMatrix::zeros(1, 2), DMatrix::zeros(1, 1)),
            Err(LtiError::Dimension { name: "B", .. })
        ));
        let mut bad = a.clone();
        bad[(1, 0)] = f64::NAN;
        assert_eq!(
            StateSpace::new(bad, DMatrix::zeros(2, 1), DMatrix::zeros(1, 2), DMatrix::zeros(1, 1)),
            Err(LtiError::NonFinite { name: "A", row: 1, col: 0 })
        );
        assert!(TransferFunction::new(vec![1.0, 0.0, 0.0], vec![1.0, 1.0]).is_err());
    }

    /// Steps whose A h is too large for the exponential are refused at once. The last case was
    /// found by the call_sequence fuzz target (an Mvms2Dof step that never returned).
    #[test]
    fn a_step_that_overflows_a_h_is_refused_not_a_hang() {
        let fast = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1e300, -1e300]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
            DMatrix::zeros(1, 1),
        )
        .unwrap();
        assert_eq!(fast.discretize_zoh(1e10).unwrap_err(), LtiError::Exponential(1e10));
        // Entries that are finite but whose column sum overflows the norm.
        let sum = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[-1e308, 0.0, -1e308, -1.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
            DMatrix::zeros(1, 1),
        )
        .unwrap();
        assert_eq!(sum.discretize_zoh(1.0).unwrap_err(), LtiError::Exponential(1.0));
        // Finite, but A^8 overflows: this one hung in nalgebra's squaring loop.
        let lag = StateSpace::new(
            DMatrix::from_element(1, 1, -1.0),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::zeros(1, 1),
        )
        .unwrap();
        assert_eq!(lag.discretize_zoh(1e50).unwrap_err(), LtiError::Exponential(1e50));
        assert!(lag.discretize_zoh(1e6).is_ok());
    }

    /// A bank of filters steps filter by filter, and reads its outputs over the states they
    /// read, with the same bits as the plain fused products of the whole Ad, Bd, C and D in
    /// column order: the entries skipped are exact zeros.
    #[test]
    fn a_bank_of_filters_steps_block_by_block_with_the_dense_bits() {
        // (s + p)^n, the numerator one degree lower: three uncoupled filters of 10, 3 and 12
        // states, each reading two of the three inputs.
        let filter = |p: f64, n: usize| {
            let mut den = vec![1.0];
            for _ in 0..n {
                den = (0..=den.len())
                    .map(|k| den.get(k).copied().unwrap_or(0.0) + p * if k > 0 { den[k - 1] } else { 0.0 })
                    .collect();
            }
            let num: Vec<f64> = (0..n).map(|k| 1.0 + k as f64).collect();
            TransferFunction::new(num, den).unwrap().to_state_space().unwrap()
        };
        let paths = [
            Path { system: filter(2.0, 10), weights: vec![1.0, -0.5, 0.0], output: 0 },
            Path { system: filter(0.5, 3), weights: vec![0.0, 1.0, 2.0], output: 1 },
            Path { system: filter(3.0, 12), weights: vec![0.3, 0.0, -1.0], output: 0 },
        ];
        let system = sum_of_paths(&paths, 3, 2).unwrap();
        let discrete = system.discretize_zoh(1e-2).unwrap();
        // Each filter's rows are packed over its own states and its two inputs, their height
        // padded to four: at most 8 sum ceil4(n_k) (n_k + 2) bytes, against 8 * 25 * 28 dense.
        let own = 8 * (12 * (10 + 2) + 4 * (3 + 2) + 12 * (12 + 2));
        assert!(discrete.packed_bytes() <= own, "{} bytes, more than the filters' own {own}", discrete.packed_bytes());
        // The plain loop: every entry of [M, N] in column order, one fused multiply-add each.
        let plain = |m: &DMatrix<f64>, n: &DMatrix<f64>, x: &[f64], u: &[f64]| -> Vec<f64> {
            let mut y = vec![0.0; m.nrows()];
            for (j, &xj) in x.iter().enumerate() {
                for (i, yi) in y.iter_mut().enumerate() {
                    *yi = m[(i, j)].mul_add(xj, *yi);
                }
            }
            for (j, &uj) in u.iter().enumerate() {
                for (i, yi) in y.iter_mut().enumerate() {
                    *yi = n[(i, j)].mul_add(uj, *yi);
                }
            }
            y
        };
        let (mut joined, mut scratch, mut reference) = (vec![0.0; 28], vec![0.0; 25], vec![0.0; 25]);
        let cache = ZohCache::new(system.clone());
        let mut y = vec![0.0; 2];
        for k in 0..500 {
            let t = k as f64 * 1e-2;
            let u = [(3.0 * t).sin(), (0.7 * t).cos(), if k % 7 < 3 { 1.0 } else { -0.25 }];
            joined[25..].copy_from_slice(&u);
            discrete.advance(&mut joined, &mut scratch);
            reference = plain(discrete.ad(), discrete.bd(), &reference, &u);
            assert_eq!(&joined[..25], reference.as_slice(), "step {k}");
            cache.output(&joined, &mut y);
            assert_eq!(y, plain(system.c(), system.d(), &reference, &u), "output at step {k}");
        }
        // One entry that couples the last filter to the first: their rows read each other's
        // states, and the packing stores more.
        let mut coupled = system.a().clone();
        coupled[(20, 2)] = 0.1;
        let coupled = StateSpace::new(coupled, system.b().clone(), system.c().clone(), system.d().clone()).unwrap();
        let bytes = coupled.discretize_zoh(1e-2).unwrap().packed_bytes();
        assert!(bytes > discrete.packed_bytes() && bytes <= 8 * 28 * 28, "{bytes} bytes once coupled");
    }
}
