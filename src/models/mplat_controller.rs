//! `MplatController`: the MPLAT's zero-displacement control in six DoF and the IUT wrench it
//! measures (docs/models.md 4.3). From the six interferometers it forms the MPLAT's six motions
//! relative to the VIBISIO at the top-plate centre; per DoF an H-infinity design of `mvms hinf`
//! on that axis (resources/hinf_mplat_<axis>.json, each normalised to a 67.1 kg MPLAT) gives
//! an acceleration command, the MPLAT's mass matrix makes it a wrench, and the wrench goes to
//! the six MPLAT coils, each saturated at its own limit.
//!
//! The IUT wrench is a constant combination of 45 signals: the VIBISIO's acceleration and
//! velocity (seismometers 1 to 3), the ground's velocity (seismometer 4), the MPLAT's relative
//! displacement and its two derivatives (the interferometers), and the forces of both sets of
//! coils. The combination is the geometry's `wrench_estimate`, fitted on the plant
//! (structure/wrench_estimate.rs); without one, or with `rigid_estimate`, it is the rigid-body
//! estimate of docs/models.md 4.2, the MPLAT's mass matrix times its absolute acceleration
//! minus the coils' wrench. The geometry comes from resources/mvms_cb.geometry.json.

use nalgebra::{DMatrix, Matrix6, Vector6};

use super::hinf_controller::read_controller;
use super::linear::{configuration, Linear, LinearModel};
use super::seismometer_array::VOLT_NAMES;
use super::vibisio_controller::{read_geometry, required, FORCE_NAMES as VIBISIO_FORCE_NAMES, WRENCH_NAMES};
use super::GEOMETRY_RESOURCE;
use crate::control::saturate;
use crate::lti::{sum_of_paths, Path, StateSpace};
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable};
use crate::structure::ports::{with_actuator_labels, ACTUATOR_LABELS};
use crate::structure::wrench_estimate::{column, signals, SIGNAL_COUNT};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "MplatController",
    description: "MPLAT controller in six DoF: the six interferometers to the MPLAT's motions relative to the VIBISIO at the top-plate centre, an H-infinity design per DoF (resources/hinf_mplat_<axis>.json, `mvms hinf` on the axis's 2DoF equivalent) as an acceleration command, the MPLAT's mass matrix, the six MPLAT coil forces each saturated at its own limit; and the IUT wrench measured: the geometry's wrench estimate fitted on the plant, a constant combination of the four seismometers' motions, the interferometers' and both sets of coil forces (or the rigid-body estimate, the MPLAT's mass matrix times its acceleration minus the coils' wrench); geometry from resources/mvms_cb.geometry.json",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[
        GEOMETRY_RESOURCE,
        "hinf_mplat_x.json",
        "hinf_mplat_y.json",
        "hinf_mplat_z.json",
        "hinf_mplat_rx.json",
        "hinf_mplat_ry.json",
        "hinf_mplat_rz.json",
    ],
};

/// `[$prefix + label]` for the six MPLAT actuators.
macro_rules! mplat_prefixed {
    ($prefix:literal, $v1:literal, $v2:literal, $v3:literal, $v4:literal, $v5:literal, $v6:literal, $a:literal, $b:literal, $c:literal, $d:literal, $e:literal, $f:literal) => {
        [concat!($prefix, $a), concat!($prefix, $b), concat!($prefix, $c), concat!($prefix, $d), concat!($prefix, $e), concat!($prefix, $f)]
    };
}

pub const FORCE_NAMES: [&str; 6] = with_actuator_labels!(mplat_prefixed, "f_c_");
const LIMIT_NAMES: [&str; 6] = with_actuator_labels!(mplat_prefixed, "f_sat_");
const D_MEAS_NAMES: [&str; 6] = ["d_meas1", "d_meas2", "d_meas3", "d_meas4", "d_meas5", "d_meas6"];
const ESTIMATE_NAMES: [&str; 6] = ["f_iut_est_x", "f_iut_est_y", "f_iut_est_z", "m_iut_est_x", "m_iut_est_y", "m_iut_est_z"];
const AXES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];
/// Seismometers 1 to 3, on the VIBISIO, then seismometer 4 on the base.
const VIBISIO_CHANNELS: usize = 9;
const GROUND_CHANNELS: usize = 3;
/// The inputs of the stepped system: the interferometers, the twelve channels, then the
/// MPLAT's coil forces (its own last commands, which the plant applies over the step) and the
/// VIBISIO's.
const CHANNELS_END: usize = 6 + VIBISIO_CHANNELS + GROUND_CHANNELS;
const INPUTS: usize = CHANNELS_END + 12;

fn wrench_kind(dof: usize) -> Kind {
    Kind::Real(if dof < 3 { Unit::NEWTON } else { Unit::NEWTON_METRE })
}


const HERTZ: Kind = Kind::Real(Unit::HERTZ);

crate::variables! {
    DESIGN_MASS = Variable::parameter("design_mass", Kind::Real(Unit::KILOGRAM), 67.1, "The MPLAT mass the per-axis designs are normalised to: a design's force over it is the axis's acceleration command").min(1e-9),
    SENSITIVITY = Variable::parameter("sensitivity", Kind::Real(Unit::VOLT_SECOND_PER_METRE), 2000.0, "Velocity sensitivity of the seismometers (volts per m/s)").min(1e-9),
    F_LOW = Variable::parameter("f_low", HERTZ, 0.01, "Lower corner of the seismometers' band-pass, which the estimate undoes").min(1e-6).max(1.0),
    F_HIGH = Variable::parameter("f_high", HERTZ, 100.0, "Upper corner of the seismometers' band-pass, which the estimate undoes").min(2.0).max(1e5),
    F_ESTIMATE = Variable::parameter("f_estimate", HERTZ, 500.0, "Corner of the four-pole low-pass behind the estimate's differentiations (its phase at f is 4 atan(f / f_estimate)); keep 2 pi f_estimate h below about 0.3 for a communication step h").min(1e-6),
    LIMITS[6] = |j| Variable::parameter(LIMIT_NAMES[j], Kind::Real(Unit::NEWTON), 3.0, "Saturation of this actuator's force; 0 disables it").min(0.0).tunable(),
    D_MEAS[6] = |k| Variable::input(D_MEAS_NAMES[k], Kind::Real(Unit::METRE), 0.0, "Measured displacement of this interferometer (Interferometer)"),
    /// Seismometers 1-3 on the VIBISIO, x, y, z each.
    VOLTS[VIBISIO_CHANNELS] = |k| Variable::input(VOLT_NAMES[k], Kind::Real(Unit::VOLT), 0.0, "Seismometer channel voltage (SeismometerArray)"),
    FORCES[6] = |j| Variable::output(FORCE_NAMES[j], Kind::Real(Unit::NEWTON), "Force command of the MPLAT actuator, saturated at its limit"),
    WRENCH[6] = |d| Variable::output(WRENCH_NAMES[d], wrench_kind(d), "Wrench demanded of the MPLAT at the top-plate centre, before the saturation"),
    ESTIMATE[6] = |d| Variable::output(ESTIMATE_NAMES[d], wrench_kind(d), "IUT wrench measured at the top-plate centre (docs/models.md 4.3)"),
    SATURATED = Variable::output("saturated", Kind::Boolean, "Whether any actuator's demand exceeds its limit"),
    /// Seismometer 4, on the base: the ground's motion, which the fitted estimate reads.
    GROUND_VOLTS[GROUND_CHANNELS] = |k| Variable::input(VOLT_NAMES[VIBISIO_CHANNELS + k], Kind::Real(Unit::VOLT), 0.0, "Seismometer channel voltage (SeismometerArray); the fitted estimate reads it"),
    VIBISIO_FORCES[6] = |j| Variable::input(VIBISIO_FORCE_NAMES[j], Kind::Real(Unit::NEWTON), 0.0, "Force command of the VIBISIO actuator (VibisioController); the fitted estimate reads it"),
    F_VELOCITY = Variable::parameter("f_velocity", HERTZ, 0.001, "Corner of the high-pass that the seismometers' velocity estimate keeps in place of the band-pass's lower corner (docs/models.md 4.3)").min(1e-6).max(1.0),
    RIGID_ESTIMATE = Variable::parameter("rigid_estimate", Kind::Boolean, 0.0, "Measure the IUT wrench with the rigid-body estimate (docs/models.md 4.2) rather than the geometry's fitted one; a geometry without a fitted one always uses it"),
}

fn create(resources: Resources) -> Result<Box<dyn Model>, ModelError> {
    let folder = resources.0;
    let (file, path) = read_geometry(resources)?;
    let g = &file.geometry;
    let seismometers = required(&g.seismometers, "seismometer mapping", (6, 9), &path)?;
    let interferometers = required(&g.interferometers, "interferometer mapping", (6, 6), &path)?;
    let actuators = required(&g.mplat_actuators, "MPLAT actuator mapping", (6, 6), &path)?;
    if let Some(m) = &g.mplat_actuators {
        if m.outputs.iter().map(String::as_str).ne(ACTUATOR_LABELS[6..].iter().copied()) {
            return Err(ModelError::Resource { path, reason: format!("the MPLAT actuators are {:?}, not {:?}", m.outputs, &ACTUATOR_LABELS[6..]) });
        }
    }
    let mass = file.mplat_mass.clone().ok_or_else(|| ModelError::Resource {
        path: path.clone(),
        reason: "the geometry has no mplat_mass, which the wrench and its estimate need (give the DOF map of `mvms export-plant` an mplat_mass)".into(),
    })?;
    // The coils' wrench from their forces: the actuator mapping is square and, for any usable
    // layout, well conditioned (docs/models.md 2.10).
    let wrench_of_forces = actuators.clone().try_inverse().ok_or_else(|| ModelError::Resource {
        path: path.clone(),
        reason: "the MPLAT actuator mapping is singular".into(),
    })?;
    let folder = folder.ok_or_else(|| ModelError::Resource { path: path.clone(), reason: "no resource location".into() })?;
    let mut designs = Vec::with_capacity(6);
    for axis in AXES {
        let controller = read_controller(folder, &format!("hinf_mplat_{axis}.json"))?;
        if controller.inputs() != 1 || controller.outputs() != 1 {
            return Err(ModelError::Resource {
                path: folder.join(format!("hinf_mplat_{axis}.json")).display().to_string(),
                reason: format!("a {}x{} controller; each axis takes one measurement to one force", controller.outputs(), controller.inputs()),
            });
        }
        designs.push(controller);
    }
    // The shapes are checked above (`required`, and the mass's own read), so these are 6 x 6.
    let six = |m: &DMatrix<f64>| Matrix6::from_iterator(m.iter().copied());
    let mass = six(&mass);
    let wrench_of_forces = six(&wrench_of_forces);
    let fitted = match &file.wrench_estimate {
        Some(e) => {
            let m = &e.mapping;
            if m.inputs.iter().map(String::as_str).ne(signals()) || m.matrix.shape() != (6, SIGNAL_COUNT) {
                return Err(ModelError::Resource {
                    path,
                    reason: format!(
                        "the wrench estimate reads {} signals ({:?}...), this controller gives the {SIGNAL_COUNT} of docs/models.md 4.3",
                        m.inputs.len(),
                        m.inputs.iter().take(3).collect::<Vec<_>>()
                    ),
                });
            }
            Some(m.matrix.clone())
        }
        None => None,
    };
    Ok(Linear::boxed(MplatController {
        seismometers,
        interferometers,
        actuators: six(&actuators),
        mass,
        fitted,
        rigid: rigid_estimate(&mass, &wrench_of_forces),
        designs,
    }))
}

/// The rigid-body estimate of docs/models.md 4.2 over the fitted estimate's signals:
/// M (a_VIBISIO + d'') minus the wrench of the MPLAT's coil forces.
fn rigid_estimate(mass: &Matrix6<f64>, wrench_of_forces: &Matrix6<f64>) -> DMatrix<f64> {
    let mut e = DMatrix::zeros(6, SIGNAL_COUNT);
    for d in 0..6 {
        for j in 0..6 {
            e[(d, column::ACCELERATION + j)] = mass[(d, j)];
            e[(d, column::RELATIVE_ACCELERATION + j)] = mass[(d, j)];
            e[(d, column::MPLAT_FORCES + j)] = -wrench_of_forces[(d, j)];
        }
    }
    e
}

struct MplatController {
    /// The VIBISIO's six motions from the nine channels of seismometers 1 to 3.
    seismometers: DMatrix<f64>,
    /// The MPLAT's six motions relative to the VIBISIO from the six interferometers.
    interferometers: DMatrix<f64>,
    /// The six coil forces of a wrench at the top-plate centre.
    actuators: Matrix6<f64>,
    /// The MPLAT's rigid-body mass matrix at the top-plate centre, with the IUT.
    mass: Matrix6<f64>,
    /// The IUT wrench over the signals of docs/models.md 4.3: the geometry's fitted estimate and
    /// the rigid-body one (`build` takes one of them).
    fitted: Option<DMatrix<f64>>,
    rigid: DMatrix<f64>,
    /// K_d(s) per DoF, x to rz.
    designs: Vec<StateSpace>,
}

impl LinearModel for MplatController {
    /// Inputs: the six interferometers, the nine VIBISIO channels and the three ground ones,
    /// the twelve coil forces. Outputs: each DoF's K_d(s) d_d, then the estimate.
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        let estimate = match (&self.fitted, values.get(vr::RIGID_ESTIMATE) != 0.0) {
            (Some(fitted), false) => fitted,
            _ => &self.rigid,
        };
        let corner = values.get(vr::F_ESTIMATE);
        // Every channel's [acceleration, velocity] and every relative DoF's [d, d', d''] in
        // shared states (docs/models.md 4.3).
        let seismometer = crate::sensors::seismometer_estimates(
            values.get(vr::F_LOW),
            values.get(vr::F_HIGH),
            values.get(vr::F_VELOCITY),
            corner,
        )
        .map_err(configuration)?;
        let relative = crate::sensors::displacement_estimates(corner).map_err(configuration)?;
        let sensitivity = values.get(vr::SENSITIVITY);
        let mut paths = Vec::with_capacity(21);
        for (d, design) in self.designs.iter().enumerate() {
            let mut weights = vec![0.0; INPUTS];
            for (j, w) in weights.iter_mut().take(6).enumerate() {
                *w = self.interferometers[(d, j)];
            }
            paths.push(Path { system: design.clone(), weights, output: d });
        }
        // The signal each output of the banks is, from output 6 on (None: not used).
        let mut signal_of = Vec::with_capacity(39);
        for d in 0..6 {
            // The filters are the same on every channel, so they act after the mixing.
            let mut weights = vec![0.0; INPUTS];
            for j in 0..VIBISIO_CHANNELS {
                weights[6 + j] = self.seismometers[(d, j)] / sensitivity;
            }
            paths.push(Path { system: seismometer.clone(), weights, output: 6 + signal_of.len() });
            signal_of.extend([Some(column::ACCELERATION + d), Some(column::VELOCITY + d)]);
        }
        for g in 0..GROUND_CHANNELS {
            let mut weights = vec![0.0; INPUTS];
            weights[6 + VIBISIO_CHANNELS + g] = 1.0 / sensitivity;
            paths.push(Path { system: seismometer.clone(), weights, output: 6 + signal_of.len() });
            signal_of.extend([None, Some(column::GROUND_VELOCITY + g)]);
        }
        for d in 0..6 {
            let mut weights = vec![0.0; INPUTS];
            for (j, w) in weights.iter_mut().take(6).enumerate() {
                *w = self.interferometers[(d, j)];
            }
            paths.push(Path { system: relative.clone(), weights, output: 6 + signal_of.len() });
            signal_of.extend([
                Some(column::RELATIVE_DISPLACEMENT + d),
                Some(column::RELATIVE_VELOCITY + d),
                Some(column::RELATIVE_ACCELERATION + d),
            ]);
        }
        // The coil forces' part, behind the motions' low-pass, one filter per component.
        let forces = crate::sensors::estimate_low_pass_filter(corner).map_err(configuration)?;
        let force_output = 6 + signal_of.len();
        for d in 0..6 {
            let mut weights = vec![0.0; INPUTS];
            for j in 0..12 {
                weights[CHANNELS_END + j] = estimate[(d, column::MPLAT_FORCES + j)];
            }
            paths.push(Path { system: forces.clone(), weights, output: force_output + d });
        }
        let banks = sum_of_paths(&paths, INPUTS, force_output + 6).map_err(configuration)?;
        // The designs' outputs, then the estimate's motion part: its matrix over the banks'.
        let mut mixing = DMatrix::zeros(12, banks.outputs());
        for d in 0..6 {
            mixing[(d, d)] = 1.0;
            for (k, signal) in signal_of.iter().enumerate() {
                if let Some(j) = *signal {
                    mixing[(6 + d, 6 + k)] = estimate[(d, j)];
                }
            }
            mixing[(6 + d, force_output + d)] = 1.0;
        }
        StateSpace::new(banks.a().clone(), banks.b().clone(), &mixing * banks.c(), &mixing * banks.d())
            .map_err(configuration)
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        // In the order of INPUTS; the MPLAT's forces are the ones this controller published
        // last, which the plant holds over the step.
        let groups = [
            (vr::D_MEAS, 6),
            (vr::VOLTS, VIBISIO_CHANNELS),
            (vr::GROUND_VOLTS, GROUND_CHANNELS),
            (vr::FORCES, 6),
            (vr::VIBISIO_FORCES, 6),
        ];
        let references = groups.iter().flat_map(|&(first, count)| (0..count as u32).map(move |k| first + k));
        for (slot, reference) in u.iter_mut().zip(references) {
            *slot = values.get(reference);
        }
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        // Each design holds a 67.1 kg MPLAT: its force over that mass is the DoF's
        // acceleration command, and the mass matrix turns the six into a wrench
        // (docs/models.md 4.3), which decouples the DoFs the mass matrix couples.
        let design_mass = values.get(vr::DESIGN_MASS);
        // Fixed-size: no allocation on the step.
        let command = Vector6::from_iterator(y[..6].iter().map(|f| f / design_mass));
        let wrench = self.mass * command;
        let demands = self.actuators * wrench;
        let mut forces = Vector6::zeros();
        let mut saturated = false;
        for (j, &demand) in demands.iter().enumerate() {
            let applied = saturate(demand, values.get(vr::LIMITS + j as u32));
            saturated |= applied != demand;
            forces[j] = applied;
            values.set(vr::FORCES + j as u32, applied);
        }
        for d in 0..6 {
            values.set(vr::WRENCH + d as u32, wrench[d]);
            values.set(vr::ESTIMATE + d as u32, y[6 + d]);
        }
        values.set(vr::SATURATED, if saturated { 1.0 } else { 0.0 });
    }
}
