//! The MPLAT problem of docs/models.md 4 (sensor mode) as a generalised plant for H-infinity
//! synthesis, and the design of the MPLAT controller from it.
//!
//! The plant maps the IUT force f_iut and the MPLAT actuator force f_c to the plate's
//! displacement relative to the VIBISIO frame, d = u2 - u1: that is what the interferometers
//! measure and what the zero-displacement principle holds at zero. (The study writes u2; with
//! u2 held instead, f_c / f_iut would tend to -(1 + k2/k1) at low frequency rather than -1.)
//!
//! Generalised plant, with w = [f_iut / disturbance_scale; n], u = f_c, z = [z_d; z_f]:
//!
//! ```text
//! z_d = W_d(s) d,    W_d = s / (s + w_l) / Target, Target(s) = target_gain (s + c)(s + d) / (s + e)   [3.72-3.73]
//! z_f = effort_weight f_c                                  (control effort, open point 6)
//! v   = H_int(s) d + noise_weight n,  H_int = s / (s + h)  [3.74], (sensor noise, open point 6)
//! ```
//!
//! Internally displacements are in micrometres, so that the matrices the Riccati solver sees
//! are of comparable size; the controller returned maps metres to newtons.

use nalgebra::DMatrix;

use super::analysis::{hinf_norm, lower_lft, series, spectral_abscissa};
use super::hinf::{GeneralizedPlant, HinfDesign, HinfError, HinfOptions, Problem};
use crate::lti::{StateSpace, TransferFunction};
use crate::structure::equivalent::EquivalentModel;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;
/// Micrometres per metre: the unit of displacement inside the design.
const MICRO: f64 = 1e6;

/// Why the MPLAT problem could not be set up or solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MplatError {
    #[error("weight {name} = {value} {reason}")]
    Weight { name: &'static str, value: f64, reason: &'static str },
    #[error("plant: {0}")]
    Plant(String),
    #[error(transparent)]
    Synthesis(#[from] HinfError),
}

/// The weights of the MPLAT problem, with the defaults the shipped controller uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MplatWeights {
    /// Gain of Target(s) [3.72], m/N. Default 1e-6 m/N: the study's 0.001 read as mm/N. Read as
    /// m/N, 0.001 would put the target above the open-loop compliance at every frequency
    /// (1.07e-3 m/N static) and ask nothing of the controller.
    pub target_gain: f64,
    /// The corners c, d (zeros of Target) and e (its pole), Hz: 0.45, 0.93, 0.05 [3.73].
    pub target_c_hz: f64,
    pub target_d_hz: f64,
    pub target_e_hz: f64,
    /// z_f = effort_weight f_c (N/N). Default 3e-3: the closed loop crosses over near 50 Hz.
    pub effort_weight: f64,
    /// The sensor noise the design expects, m. Default 1e-9 m, the interferometer's noise floor.
    pub noise_weight: f64,
    /// The IUT force the design expects, N (f_iut = disturbance_scale w1). Default 1 N.
    pub disturbance_scale: f64,
    /// Corner of the interferometer's high-pass H_int [3.74], Hz. Default 1e-3 Hz.
    pub high_pass_hz: f64,
    /// Lower end of the band the performance weight covers, Hz. Default 0.01 Hz, the lowest
    /// measurement frequency of docs/models.md 1.
    pub band_low_hz: f64,
}

impl Default for MplatWeights {
    fn default() -> Self {
        MplatWeights {
            target_gain: 1e-6,
            target_c_hz: 0.45,
            target_d_hz: 0.93,
            target_e_hz: 0.05,
            effort_weight: 3e-3,
            noise_weight: 1e-9,
            disturbance_scale: 1.0,
            high_pass_hz: 1e-3,
            band_low_hz: 0.01,
        }
    }
}

impl MplatWeights {
    fn validate(&self) -> Result<(), MplatError> {
        let positive = [
            ("target_gain", self.target_gain),
            ("target_c_hz", self.target_c_hz),
            ("target_d_hz", self.target_d_hz),
            ("target_e_hz", self.target_e_hz),
            ("effort_weight", self.effort_weight),
            ("noise_weight", self.noise_weight),
            ("disturbance_scale", self.disturbance_scale),
            ("high_pass_hz", self.high_pass_hz),
            ("band_low_hz", self.band_low_hz),
        ];
        for (name, value) in positive {
            if !(value > 0.0 && value.is_finite()) {
                let reason = match name {
                    "effort_weight" => "must be positive and finite: without a control-effort weight D12 = 0 and the problem is singular",
                    "noise_weight" => "must be positive and finite: without sensor noise D21 = 0 and the problem is singular",
                    _ => "must be positive and finite",
                };
                return Err(MplatError::Weight { name, value, reason });
            }
        }
        Ok(())
    }

    /// W_d(s) = s / (s + w_l) / Target(s) = s (s + e) / (target_gain (s + w_l)(s + c)(s + d)),
    /// in 1/(m/N): the study's 1 / Target [3.72] with a high-pass at the lower end of the band.
    /// The band edge matters because the interferometer is blind at DC (H_int(0) = 0): weighted
    /// down to DC, the optimum would be pinned at w = 0 by the open-loop compliance, and the
    /// central controller would cancel the interferometer's zero at s = 0 with a pole next to it.
    pub fn performance_weight(&self) -> TransferFunction {
        let (c, d, e) = (TWO_PI * self.target_c_hz, TWO_PI * self.target_d_hz, TWO_PI * self.target_e_hz);
        let l = TWO_PI * self.band_low_hz;
        let g = self.target_gain;
        let denominator = vec![1.0, c + d + l, c * d + l * (c + d), l * c * d];
        TransferFunction { numerator: vec![1.0 / g, e / g, 0.0], denominator }
    }

    /// H_int(s) = s / (s + h) [3.74].
    pub fn interferometer(&self) -> TransferFunction {
        TransferFunction { numerator: vec![1.0, 0.0], denominator: vec![1.0, TWO_PI * self.high_pass_hz] }
    }
}

/// A sensor-mode plant: inputs [f_iut, f_c] (N), output d (m).
#[derive(Debug, Clone, PartialEq)]
pub struct SensorModePlant {
    system: StateSpace,
}

impl SensorModePlant {
    pub fn new(system: StateSpace) -> Result<Self, MplatError> {
        if system.inputs() != 2 || system.outputs() != 1 {
            return Err(MplatError::Plant(format!(
                "a sensor-mode plant has inputs [f_iut, f_c] and output d; this one has {} inputs and {} outputs",
                system.inputs(),
                system.outputs()
            )));
        }
        Ok(SensorModePlant { system })
    }

    /// A structural plant in sensor mode, ground held: inputs the IUT force along `load` and the
    /// MPLAT actuator force along `actuator` (coil on the MPLAT, body on the VIBISIO), output
    /// d = the actuator's coil-to-body displacement (u2 - u1); modal damping `xi` on every mode.
    /// With `max_frequency`, only the modes below it are kept (modal truncation: the design
    /// model; the controller is then checked on the whole plant).
    pub fn from_structural(
        data: &crate::structure::plant_data::PlantData,
        load: &str,
        actuator: &str,
        xi: f64,
        max_frequency: Option<f64>,
    ) -> Result<Self, MplatError> {
        use crate::structure::plant::{Derivative, Observation, PlantDamping, PlantOptions, StructuralPlant};
        let held = data.with_ground_held();
        let index = |name: &str| {
            held.ports
                .iter()
                .position(|p| p.name == name)
                .ok_or_else(|| MplatError::Plant(format!("the plant has no port {name}")))
        };
        let (load, actuator) = (index(load)?, index(actuator)?);
        let options = PlantOptions {
            damping: PlantDamping::Modal { xi },
            mass_ratio: 1.0,
            ground_spring: 1.0,
            actuators: crate::structure::Actuators::Force,
            actuator_ports: vec![actuator],
            load_ports: vec![load],
            outputs: vec![Observation::Port(actuator, Derivative::Displacement)],
        };
        let plant = StructuralPlant::build(&held, &options).map_err(|e| MplatError::Plant(e.to_string()))?;
        let s = &plant.system;
        // States [omega q; q'] of the modes in ascending frequency (structure::plant).
        let size = plant.frequencies.len();
        let kept = plant.frequencies.iter().take_while(|&&f| max_frequency.is_none_or(|m| f < m)).count();
        let states: Vec<usize> = (0..kept).chain(size..size + kept).collect();
        let a = s.a().select_rows(&states).select_columns(&states);
        // The plant's inputs are [f_c, f_iut]; a sensor-mode plant takes [f_iut, f_c].
        let b = s.b().select_rows(&states).select_columns(&[1, 0]);
        let c = s.c().select_columns(&states);
        let d = s.d().select_columns(&[1, 0]);
        SensorModePlant::new(StateSpace::new(a, b, c, d).map_err(|e| MplatError::Plant(e.to_string()))?)
    }

    /// The equivalent model in sensor mode, ground fixed [3.70-3.71]:
    /// M u'' + C u' + K u = [-f_c; f_c + f_iut], d = u2 - u1. Only the structure is used
    /// (masses, stiffnesses, damping); the actuators are taken as force sources.
    pub fn from_equivalent(model: &EquivalentModel) -> Result<Self, MplatError> {
        model.validate().map_err(|e| MplatError::Plant(e.to_string()))?;
        let (m, k) = model.relative_mass_stiffness();
        let c = model.relative_damping();
        let mut a = DMatrix::zeros(4, 4);
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        for i in 0..2 {
            for j in 0..2 {
                a[(2 + i, j)] = -k[(i, j)] / m[(i, i)];
                a[(2 + i, 2 + j)] = -c[(i, j)] / m[(i, i)];
            }
        }
        // Columns f_iut, f_c: the IUT force on m2; the actuator between m1 (body) and m2 (coil).
        let b = DMatrix::from_row_slice(
            4,
            2,
            &[0.0, 0.0, 0.0, 0.0, 0.0, -1.0 / m[(0, 0)], 1.0 / m[(1, 1)], 1.0 / m[(1, 1)]],
        );
        let output = DMatrix::from_row_slice(1, 4, &[-1.0, 1.0, 0.0, 0.0]);
        let system =
            StateSpace::new(a, b, output, DMatrix::zeros(1, 2)).map_err(|e| MplatError::Plant(e.to_string()))?;
        SensorModePlant::new(system)
    }

    /// The plant of the study's design (docs/models.md 4): the equivalent model with the
    /// control-design Rayleigh damping (xi = 0.05 at 0.4 and 0.9 Hz).
    pub fn study() -> Self {
        let model = EquivalentModel {
            damping: crate::structure::equivalent::Damping::rayleigh_from_ratio(0.05, 0.4, 0.9),
            ..EquivalentModel::study()
        };
        SensorModePlant::from_equivalent(&model).expect("the study's plant is valid")
    }

    pub fn system(&self) -> &StateSpace {
        &self.system
    }

    /// d / f_iut and d / f_c as single-input systems.
    pub fn channel(&self, input: usize) -> StateSpace {
        let s = &self.system;
        StateSpace::new(
            s.a().clone(),
            s.b().columns(input, 1).into_owned(),
            s.c().clone(),
            s.d().columns(input, 1).into_owned(),
        )
        .expect("a column of a valid system is valid")
    }
}

/// The generalised plant P of the MPLAT problem, displacements in micrometres: inputs
/// [w1 (f_iut / disturbance_scale), w2 (noise), f_c], outputs [z_d, z_f, v (um)].
pub fn generalized_plant(plant: &SensorModePlant, weights: &MplatWeights) -> Result<GeneralizedPlant, MplatError> {
    generalized_plant_with_zero(plant, weights, 0.0)
}

/// [`generalized_plant`] with the interferometer's zero at s = -`zero` rad/s instead of 0:
/// H_int(s) = (s + zero) / (s + h) (see [`design`]).
fn generalized_plant_with_zero(
    plant: &SensorModePlant,
    weights: &MplatWeights,
    zero: f64,
) -> Result<GeneralizedPlant, MplatError> {
    weights.validate()?;
    let s = plant.system();
    let to_ss = |tf: TransferFunction| tf.to_state_space().map_err(|e| MplatError::Plant(e.to_string()));
    // W_d acts on d in micrometres: its gain is divided by MICRO.
    let performance = to_ss(weights.performance_weight())?;
    let mut sensor = weights.interferometer();
    sensor.numerator[1] = zero;
    let interferometer = to_ss(sensor)?;
    let (n, nw, nh) = (s.states(), performance.states(), interferometer.states());
    let total = n + nh + nw;
    // d_um = MICRO (C x + D [f_iut, f_c]).
    let (cd, dd) = (s.c() * MICRO, s.d() * MICRO);
    let (iut, control) = (0, 1);
    let mut a = DMatrix::zeros(total, total);
    a.view_mut((0, 0), (n, n)).copy_from(s.a());
    a.view_mut((n, 0), (nh, n)).copy_from(&(interferometer.b() * &cd));
    a.view_mut((n, n), (nh, nh)).copy_from(interferometer.a());
    // W_d acts on d in metres.
    a.view_mut((n + nh, 0), (nw, n)).copy_from(&(performance.b() * &cd / MICRO));
    a.view_mut((n + nh, n + nh), (nw, nw)).copy_from(performance.a());
    let input_column = |k: usize, scale: f64| {
        let mut column = DMatrix::zeros(total, 1);
        column.view_mut((0, 0), (n, 1)).copy_from(&(s.b().column(k) * scale));
        column.view_mut((n, 0), (nh, 1)).copy_from(&(interferometer.b() * dd[(0, k)] * scale));
        column.view_mut((n + nh, 0), (nw, 1)).copy_from(&(performance.b() * dd[(0, k)] * scale / MICRO));
        column
    };
    let mut b = DMatrix::zeros(total, 3);
    b.view_mut((0, 0), (total, 1)).copy_from(&input_column(iut, weights.disturbance_scale));
    b.view_mut((0, 2), (total, 1)).copy_from(&input_column(control, 1.0));
    let mut c = DMatrix::zeros(3, total);
    c.view_mut((0, 0), (1, n)).copy_from(&(performance.d() * &cd / MICRO));
    c.view_mut((0, n + nh), (1, nw)).copy_from(performance.c());
    c.view_mut((2, 0), (1, n)).copy_from(&(interferometer.d() * &cd));
    c.view_mut((2, n), (1, nh)).copy_from(interferometer.c());
    let mut d = DMatrix::zeros(3, 3);
    let (dw, dh) = (performance.d()[(0, 0)] / MICRO, interferometer.d()[(0, 0)]);
    d[(0, 0)] = dw * dd[(0, iut)] * weights.disturbance_scale;
    d[(0, 2)] = dw * dd[(0, control)];
    d[(1, 2)] = weights.effort_weight;
    d[(2, 0)] = dh * dd[(0, iut)] * weights.disturbance_scale;
    d[(2, 1)] = weights.noise_weight * MICRO;
    d[(2, 2)] = dh * dd[(0, control)];
    let system = StateSpace::new(a, b, c, d).map_err(|e| MplatError::Plant(e.to_string()))?;
    Ok(GeneralizedPlant::new(system, 1, 1)?)
}

/// An MPLAT controller and what it achieves.
#[derive(Debug, Clone)]
pub struct MplatDesign {
    /// f_c = K(s) d_meas, d_meas in metres, f_c in newtons (the `HinfController` convention).
    pub controller: StateSpace,
    /// The synthesis result on the generalised plant (micrometre units). Its closed loop and
    /// norm are always on the true generalised plant; its gammas are the searched problem's.
    pub synthesis: HinfDesign,
    /// The generalised plant, with the true interferometer.
    pub generalized: GeneralizedPlant,
    /// `Some(REGULARISED_ZERO)` if the synthesis ran with the interferometer's zero moved off
    /// the origin, because the first search refused gammas on rounding (see [`design`]).
    pub regularised: Option<f64>,
}

impl MplatDesign {
    /// The return ratio L = -K H_int G_fc of the loop f_c -> d -> d_meas -> f_c, closed as
    /// 1 / (1 + L) (the loop is u = K v, positive feedback, so the minus sign goes into L).
    pub fn loop_gain(&self, plant: &SensorModePlant, weights: &MplatWeights) -> Result<StateSpace, MplatError> {
        let interferometer = weights.interferometer().to_state_space().map_err(|e| MplatError::Plant(e.to_string()))?;
        let path = series(&plant.channel(1), &interferometer).map_err(|e| MplatError::Plant(e.to_string()))?;
        let open = series(&path, &self.controller).map_err(|e| MplatError::Plant(e.to_string()))?;
        let (a, b, c, d) = (open.a().clone(), open.b().clone(), -open.c(), -open.d());
        StateSpace::new(a, b, c, d).map_err(|e| MplatError::Plant(e.to_string()))
    }

    /// The closed loop from f_iut (N) to [d (m), f_c (N)] with the noiseless interferometer.
    pub fn disturbance_response(
        &self,
        plant: &SensorModePlant,
        weights: &MplatWeights,
    ) -> Result<StateSpace, MplatError> {
        let interferometer = weights.interferometer().to_state_space().map_err(|e| MplatError::Plant(e.to_string()))?;
        // P: inputs [f_iut, f_c], outputs [d, f_c, d_meas].
        let s = plant.system();
        let (n, nh) = (s.states(), interferometer.states());
        let mut a = DMatrix::zeros(n + nh, n + nh);
        a.view_mut((0, 0), (n, n)).copy_from(s.a());
        a.view_mut((n, 0), (nh, n)).copy_from(&(interferometer.b() * s.c()));
        a.view_mut((n, n), (nh, nh)).copy_from(interferometer.a());
        let mut b = DMatrix::zeros(n + nh, 2);
        b.view_mut((0, 0), (n, 2)).copy_from(s.b());
        b.view_mut((n, 0), (nh, 2)).copy_from(&(interferometer.b() * s.d()));
        let mut c = DMatrix::zeros(3, n + nh);
        c.view_mut((0, 0), (1, n)).copy_from(s.c());
        c.view_mut((2, 0), (1, n)).copy_from(&(interferometer.d() * s.c()));
        c.view_mut((2, n), (1, nh)).copy_from(interferometer.c());
        let mut d = DMatrix::zeros(3, 2);
        d.view_mut((0, 0), (1, 2)).copy_from(s.d());
        d[(1, 1)] = 1.0;
        d.view_mut((2, 0), (1, 2)).copy_from(&(interferometer.d() * s.d()));
        let p = StateSpace::new(a, b, c, d).map_err(|e| MplatError::Plant(e.to_string()))?;
        lower_lft(&p, &self.controller).map_err(|e| MplatError::Plant(e.to_string()))
    }
}

/// Designs the MPLAT controller: the optimal gamma to `options.tolerance`, the controller at
/// gamma_optimal * `options.suboptimality`, converted to metres in and newtons out.
///
/// The interferometer is blind at DC (H_int(0) = 0), so the filter Riccati equation has a pair
/// of eigenvalues next to the origin, about 1e-9 rad/s on the shipped weights. When the plant's
/// fastest modes make the Hamiltonian's norm large (every mode of the condensed plant: 1e4
/// rad/s), rounding puts that pair within the imaginary-axis tolerance at some gammas and not
/// at others, and the bisection ends far above the optimum. The search itself shows it: the
/// controller it builds achieves less than gammas it refused (`refused_on_rounding`). Only
/// then is the design redone with the interferometer's zero moved from s = 0 to
/// -[`REGULARISED_ZERO`] h, which separates the pair from the axis and changes the model only
/// below about 1e-6 Hz, four decades under the performance band (docs/models.md 4.1). The
/// controller is then checked on the true generalised plant, and kept only if it holds it
/// better than the first.
pub fn design(
    plant: &SensorModePlant,
    weights: &MplatWeights,
    options: &HinfOptions,
) -> Result<MplatDesign, MplatError> {
    let generalized = generalized_plant(plant, weights)?;
    let mut synthesis = Problem::new(&generalized)?.synthesize(options)?;
    let mut regularised = None;
    if !synthesis.refused_on_rounding().is_empty() {
        let moved = generalized_plant_with_zero(plant, weights, REGULARISED_ZERO * TWO_PI * weights.high_pass_hz)?;
        if let Ok(second) = Problem::new(&moved).and_then(|p| p.synthesize(options)) {
            // Its closed loop on the true generalised plant: stable, and below the first's norm.
            let closed_loop = lower_lft(generalized.system(), &second.controller);
            let holds = closed_loop.as_ref().ok().and_then(|c| {
                let stable = spectral_abscissa(c.a()).is_ok_and(|a| a < 0.0);
                hinf_norm(c, 1e-7).ok().filter(|_| stable).map(|(norm, _)| norm)
            });
            if let (Some(norm), Ok(closed_loop)) = (holds, closed_loop) {
                if norm < synthesis.norm {
                    regularised = Some(REGULARISED_ZERO);
                    synthesis = HinfDesign { closed_loop, norm, ..second };
                }
            }
        }
    }
    let k = &synthesis.controller;
    // The design's measurement is in micrometres: K_SI(d) = K(MICRO d).
    let controller = StateSpace::new(k.a().clone(), k.b() * MICRO, k.c().clone(), k.d() * MICRO)
        .map_err(|e| MplatError::Plant(e.to_string()))?;
    Ok(MplatDesign { controller, synthesis, generalized, regularised })
}

/// Where [`design`] moves the interferometer's zero when the search refused gammas on
/// rounding, as a fraction of the high-pass corner h: -1e-3 h is -6.3e-6 rad/s for the 1 mHz
/// interferometer, 1e3 times the rounding of the Hamiltonian's eigenvalues on the whole
/// condensed plant (1e-8).
pub const REGULARISED_ZERO: f64 = 1e-3;
