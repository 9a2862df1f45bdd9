//! `VibisioController`: the VIBISIO's sky-hook (and optional feedforward) in six DoF
//! (docs/models.md 3.5). From the twelve seismometer voltages of `SeismometerArray` it forms the
//! VIBISIO's six velocities at the top-plate centre (least squares over seismometers 1 to 3,
//! docs/models.md 2.10) and the ground's three (seismometer 4); per DoF it applies the sky-hook
//! W_d = -g_d H~_d(s) s v_d [3.41] (H~ s v is H~ a: the single-axis design on the velocity),
//! plus, for x, y, z, the feedforward FF_d(s) s v0_d [3.54]; it maps the wrench to the six
//! VIBISIO coil forces and saturates each at its own limit. The geometry comes from
//! resources/mvms_cb.geometry.json (`mvms reference-plants`, or `mvms export-plant` for a
//! user's plant).

use std::f64::consts::PI;

use super::linear::{configuration, Linear, LinearModel};
use super::seismometer_array::{channels, CHANNELS};
use super::GEOMETRY_RESOURCE;
use crate::control::saturate;
use crate::structure::geometry::GeometryData;
use crate::lti::{sum_of_paths, Path, StateSpace, TransferFunction};
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, ValueReference, Values, Variable};
use crate::structure::ports::{with_actuator_labels, ACTUATOR_LABELS};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "VibisioController",
    description: "VIBISIO controller in six DoF: the seismometers' voltages to the VIBISIO's rigid velocities at the top-plate centre (least squares), a sky-hook -g H~(s) per DoF [3.41] plus an optional feedforward per translation from the ground seismometer [3.54], the wrench mapped to the six VIBISIO coil forces, each saturated at its own limit; geometry from resources/mvms_cb.geometry.json",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[GEOMETRY_RESOURCE],
};

/// `[$prefix + label]` for the six VIBISIO actuators.
macro_rules! vibisio_prefixed {
    ($prefix:literal, $a:literal, $b:literal, $c:literal, $d:literal, $e:literal, $f:literal, $($rest:literal),*) => {
        [concat!($prefix, $a), concat!($prefix, $b), concat!($prefix, $c), concat!($prefix, $d), concat!($prefix, $e), concat!($prefix, $f)]
    };
}

pub const FORCE_NAMES: [&str; 6] = with_actuator_labels!(vibisio_prefixed, "f_c_");
const LIMIT_NAMES: [&str; 6] = with_actuator_labels!(vibisio_prefixed, "f_sat_");
const VOLT_NAMES: [&str; CHANNELS] = channels!("volt_");
const GAIN_NAMES: [&str; 6] = ["g_x", "g_y", "g_z", "g_rx", "g_ry", "g_rz"];
const XI_NAMES: [&str; 6] = ["xi_x", "xi_y", "xi_z", "xi_rx", "xi_ry", "xi_rz"];
const F_INT_NAMES: [&str; 6] = ["f_int_x", "f_int_y", "f_int_z", "f_int_rx", "f_int_ry", "f_int_rz"];
const ALPHA_NAMES: [&str; 3] = ["alpha_x", "alpha_y", "alpha_z"];
const C_HAT_NAMES: [&str; 3] = ["c_hat_x", "c_hat_y", "c_hat_z"];
const K_HAT_NAMES: [&str; 3] = ["k_hat_x", "k_hat_y", "k_hat_z"];
pub const WRENCH_NAMES: [&str; 6] = ["f_x", "f_y", "f_z", "m_x", "m_y", "m_z"];

/// The study's vertical design g = 824.83 N s/m [3.44] in every translation. For a rotation, the
/// same gain per unit of the VIBISIO's inertia: 824.83 J_d / m with the reference VIBISIO's
/// m = 202.5 kg and J = 21.75, 21.73, 18.69 kg m^2 about the top-plate centre (`vibisio_mass`
/// of data/mvms_cb.geometry.json), so that every DoF gets the damping per unit of inertia that
/// the vertical one has. (A sky-hook at the VIBISIO's centre of gravity, 0.20 m lower, where its
/// translations and rotations decouple, saturated less but reduced the lateral and rocking
/// peaks 1 to 3 dB less; docs/models.md 3.5.)
const DEFAULT_GAINS: [f64; 6] = [824.83, 824.83, 824.83, 88.60, 88.53, 76.13];

/// The feedforward's isolator estimates: vertically the study's k1 and c1 [3.54]; laterally the
/// reference model's VIBISIO isolator (6562.09 N/m, its tuned lateral stiffness) with the
/// vertical damping ratio 0.0649: c = 2 0.0649 sqrt(k 202.5 kg).
const DEFAULT_K_HAT: [f64; 3] = [6562.09, 6562.09, 2500.0];
const DEFAULT_C_HAT: [f64; 3] = [149.63, 149.63, 92.3824];

fn gain_kind(dof: usize) -> Kind {
    Kind::Real(if dof < 3 { Unit::NEWTON_SECOND_PER_METRE } else { Unit::NEWTON_METRE_SECOND_PER_RADIAN })
}

fn wrench_kind(dof: usize) -> Kind {
    Kind::Real(if dof < 3 { Unit::NEWTON } else { Unit::NEWTON_METRE })
}

fn inputs() -> Vec<ValueReference> {
    (vr::VOLTS..vr::VOLTS + CHANNELS as u32).collect()
}

/// What a wrench component reads at once: the VIBISIO's nine channels through the sky-hook's
/// direct term, and, for a translation, its ground channel through the feedforward's.
fn wrench_inputs(dof: usize) -> Vec<ValueReference> {
    let mut inputs: Vec<ValueReference> = (vr::VOLTS..vr::VOLTS + 9).collect();
    if dof < 3 {
        inputs.push(vr::VOLTS + 9 + dof as u32);
    }
    inputs
}

crate::variables! {
    SENSITIVITY = Variable::parameter("sensitivity", Kind::Real(Unit::VOLT_SECOND_PER_METRE), 2000.0, "Velocity sensitivity of the seismometers (volts per m/s)").min(1e-9),
    /// The sky-hook per DoF, x, y, z, rx, ry, rz.
    GAINS[6] = |d| Variable::parameter(GAIN_NAMES[d], gain_kind(d), DEFAULT_GAINS[d], "Sky-hook gain of the DoF: force (moment) per measured absolute velocity (angular velocity) of the VIBISIO at the top-plate centre").min(0.0).tunable(),
    XIS[6] = |d| Variable::parameter(XI_NAMES[d], Kind::Real(Unit::ONE), 0.707, "Damping ratio of the DoF's pseudo-integrator").min(1e-6),
    F_INTS[6] = |d| Variable::parameter(F_INT_NAMES[d], Kind::Real(Unit::HERTZ), 0.01, "Corner frequency of the DoF's pseudo-integrator").min(1e-6),
    FEEDFORWARD = Variable::parameter("feedforward", Kind::Boolean, 0.0, "Add the disturbance feedforward of each translation from the ground seismometer (seismometer 4)"),
    ALPHAS[3] = |d| Variable::parameter(ALPHA_NAMES[d], Kind::Real(Unit::RADIAN_PER_SECOND), 2.0 * PI * 0.209, "Leak of the feedforward's two integrators in this translation [3.54]").min(1e-6),
    C_HATS[3] = |d| Variable::parameter(C_HAT_NAMES[d], Kind::Real(Unit::NEWTON_SECOND_PER_METRE), DEFAULT_C_HAT[d], "Estimate of the VIBISIO isolator's damping in this translation (the study's c1 vertically, the same damping ratio laterally; c_hat = k_hat = 0 switches the translation's feedforward off)").min(0.0),
    K_HATS[3] = |d| Variable::parameter(K_HAT_NAMES[d], Kind::Real(Unit::NEWTON_PER_METRE), DEFAULT_K_HAT[d], "Estimate of the VIBISIO isolator's stiffness in this translation (the study's k1 vertically, the reference isolator's laterally)").min(0.0),
    LIMITS[6] = |j| Variable::parameter(LIMIT_NAMES[j], Kind::Real(Unit::NEWTON), 1.0, "Saturation of this actuator's force (the study's 1 N per actuator); 0 disables it").min(0.0).tunable(),
    /// Seismometers 1-3 on the VIBISIO, then 4 on the base, x, y, z each.
    VOLTS[CHANNELS] = |k| Variable::input(VOLT_NAMES[k], Kind::Real(Unit::VOLT), 0.0, "Seismometer channel voltage (SeismometerArray)"),
    FORCES[6] = |j| Variable::output(FORCE_NAMES[j], Kind::Real(Unit::NEWTON), "Force command of the VIBISIO actuator, saturated at its limit").depends_on(&inputs()),
    WRENCH[6] = |d| Variable::output(WRENCH_NAMES[d], wrench_kind(d), "Wrench demanded of the VIBISIO at the top-plate centre, before the saturation").depends_on(&wrench_inputs(d)),
    SATURATED = Variable::output("saturated", Kind::Boolean, "Whether any actuator's demand exceeds its limit").depends_on(&inputs()),
}

/// Reads the geometry file that every six-DoF controller carries.
pub(crate) fn read_geometry(resources: Resources) -> Result<(GeometryData, String), ModelError> {
    let folder = resources.0.ok_or_else(|| ModelError::Resource {
        path: GEOMETRY_RESOURCE.into(),
        reason: "the importer gave no resource location".into(),
    })?;
    let path = folder.join(GEOMETRY_RESOURCE);
    let name = path.display().to_string();
    let file = GeometryData::read(&path).map_err(|e| ModelError::Resource { path: name.clone(), reason: e.to_string() })?;
    Ok((file, name))
}

/// A mapping the geometry must have, with its shape.
pub(crate) fn required(
    mapping: &Option<crate::structure::geometry::Mapping>,
    what: &str,
    shape: (usize, usize),
    path: &str,
) -> Result<nalgebra::DMatrix<f64>, ModelError> {
    let missing = |reason: String| ModelError::Resource { path: path.into(), reason };
    let m = mapping.as_ref().ok_or_else(|| missing(format!("the geometry has no {what} (the plant had no such ports)")))?;
    if m.matrix.shape() != shape {
        return Err(missing(format!("{what} is {}x{}, this controller needs {}x{}", m.matrix.nrows(), m.matrix.ncols(), shape.0, shape.1)));
    }
    Ok(m.matrix.clone())
}

fn create(resources: Resources) -> Result<Box<dyn Model>, ModelError> {
    let (file, path) = read_geometry(resources)?;
    let g = &file.geometry;
    let seismometers = required(&g.seismometers, "seismometer mapping", (6, 9), &path)?;
    let actuators = required(&g.vibisio_actuators, "VIBISIO actuator mapping", (6, 6), &path)?;
    if let Some(m) = &g.vibisio_actuators {
        if m.outputs.iter().map(String::as_str).ne(ACTUATOR_LABELS[..6].iter().copied()) {
            return Err(ModelError::Resource { path, reason: format!("the VIBISIO actuators are {:?}, not {:?}", m.outputs, &ACTUATOR_LABELS[..6]) });
        }
    }
    Ok(Linear::boxed(VibisioController { seismometers, actuators }))
}

struct VibisioController {
    /// The VIBISIO's six motions from the nine channels of seismometers 1 to 3.
    seismometers: nalgebra::DMatrix<f64>,
    /// The six coil forces of a wrench at the top-plate centre.
    actuators: nalgebra::DMatrix<f64>,
}

/// The system's outputs: the six DoFs' H~(s) s v_d, then the three feedforward forces.
const FEEDFORWARD_OUTPUTS: usize = 3;

impl LinearModel for VibisioController {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        let sensitivity = values.get(vr::SENSITIVITY);
        let mut paths = Vec::new();
        for d in 0..6 {
            // [3.41]: H~(s) s = s^2 / (s^2 + 2 xi w s + w^2) on the velocity.
            let xi = values.get(vr::XIS + d as u32);
            let w = 2.0 * PI * values.get(vr::F_INTS + d as u32);
            let system = TransferFunction::new(vec![1.0, 0.0, 0.0], vec![1.0, 2.0 * xi * w, w * w])
                .and_then(|tf| tf.to_state_space())
                .map_err(configuration)?;
            let mut weights = vec![0.0; CHANNELS];
            for (j, w) in weights.iter_mut().take(9).enumerate() {
                *w = self.seismometers[(d, j)] / sensitivity;
            }
            paths.push(Path { system, weights, output: d });
        }
        if values.get(vr::FEEDFORWARD) != 0.0 {
            for d in 0..3 {
                // [3.54] on the ground's acceleration s v0: FF(s) s.
                let alpha = values.get(vr::ALPHAS + d as u32);
                let (c, k) = (values.get(vr::C_HATS + d as u32), values.get(vr::K_HATS + d as u32));
                let system = TransferFunction::new(vec![-c, -(c * alpha + k), 0.0], vec![1.0, 2.0 * alpha, alpha * alpha])
                    .and_then(|tf| tf.to_state_space())
                    .map_err(configuration)?;
                let mut weights = vec![0.0; CHANNELS];
                weights[9 + d] = 1.0 / sensitivity;
                paths.push(Path { system, weights, output: 6 + d });
            }
        }
        sum_of_paths(&paths, CHANNELS, 6 + FEEDFORWARD_OUTPUTS).map_err(configuration)
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        for (k, slot) in u.iter_mut().enumerate() {
            *slot = values.get(vr::VOLTS + k as u32);
        }
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        let mut wrench = [0.0; 6];
        for (d, w) in wrench.iter_mut().enumerate() {
            // [3.41]: W = -g H~ a, plus the feedforward in the translations.
            *w = -values.get(vr::GAINS + d as u32) * y[d] + if d < 3 { y[6 + d] } else { 0.0 };
            values.set(vr::WRENCH + d as u32, *w);
        }
        let mut saturated = false;
        for j in 0..6 {
            let demand: f64 = (0..6).map(|d| self.actuators[(j, d)] * wrench[d]).sum();
            let applied = saturate(demand, values.get(vr::LIMITS + j as u32));
            saturated |= applied != demand;
            values.set(vr::FORCES + j as u32, applied);
        }
        values.set(vr::SATURATED, if saturated { 1.0 } else { 0.0 });
    }
}
