//! `HinfController`: the MPLAT controller, any linear time-invariant controller read from
//! resources/hinf_controller.json (format: src/io/controller.rs and the README), with an
//! optional saturation, and the IUT force it measures: the measured-force principle with the
//! MPLAT's inertial force added (docs/models.md 4.2).

use std::path::PathBuf;

use super::linear::{configuration, Linear, LinearModel};
use super::skyhook_feedback::publish_saturated;
use crate::io::controller::ControllerFile;
use crate::lti::{sum_of_paths, Path, StateSpace};
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable};

pub const RESOURCE: &str = "hinf_controller.json";
/// The project's design for `MvmsCondensedCB` (`mvms hinf --plant condensed-cb
/// --design-modes-below 200`), chosen with `design` = 2.
pub const CONDENSED_RESOURCE: &str = "hinf_controller_condensed_cb.json";

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "HinfController",
    description: "MPLAT controller f_c = sat(K(s) d_meas), K read from resources/hinf_controller.json (state space or transfer function; replace the file, or run `mvms hinf --fmu`, to use another design). The shipped K is the project's H-infinity design for Mvms2Dof in sensor mode (`mvms hinf` with its default weights); design = 2 takes resources/hinf_controller_condensed_cb.json instead, the project's design for MvmsCondensedCB",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[RESOURCE, CONDENSED_RESOURCE],
};

const NEWTON: Kind = Kind::Real(Unit::NEWTON);
const HERTZ: Kind = Kind::Real(Unit::HERTZ);

crate::variables! {
    F_SAT = Variable::parameter("f_sat", NEWTON, 3.0, "Saturation of the force command; 0 disables it").min(0.0).tunable(),
    D_MEAS = Variable::input("d_meas", Kind::Real(Unit::METRE), 0.0, "Measured MPLAT displacement"),
    F_C = Variable::output("f_c", NEWTON, "MPLAT actuator force command, saturated"),
    F_DEMAND = Variable::output("f_demand", NEWTON, "Force demanded before the saturation"),
    SATURATED = Variable::output("saturated", Kind::Boolean, "Whether the demand exceeds the saturation"),
    DESIGN = Variable::parameter("design", Kind::Integer, 1.0, "Which controller file: 1 resources/hinf_controller.json (the design for Mvms2Dof, or what `mvms hinf --fmu` put there), 2 resources/hinf_controller_condensed_cb.json (the project's design for MvmsCondensedCB)").min(1.0).max(2.0),
    // Added after the first release's variables, so that their value references stay.
    M_MPLAT = Variable::parameter("m_mplat", Kind::Real(Unit::KILOGRAM), 67.1, "Mass of the MPLAT with the IUT, for the force estimate").min(0.0),
    SENSITIVITY = Variable::parameter("sensitivity", Kind::Real(Unit::VOLT_SECOND_PER_METRE), 2000.0, "Velocity sensitivity of the VIBISIO seismometer read at volt").min(1e-9),
    F_LOW = Variable::parameter("f_low", HERTZ, 0.01, "Lower corner of the VIBISIO seismometer's band-pass, which the estimate undoes").min(1e-6).max(1.0),
    F_HIGH = Variable::parameter("f_high", HERTZ, 100.0, "Upper corner of the VIBISIO seismometer's band-pass, which the estimate undoes").min(2.0).max(1e5),
    F_ESTIMATE = Variable::parameter("f_estimate", HERTZ, 500.0, "Corner of the four-pole low-pass behind the estimate's differentiations (its phase at f is 4 atan(f / f_estimate)); keep 2 pi f_estimate h below about 0.3 for a communication step h").min(1e-6),
    VOLT = Variable::input("volt", Kind::Real(Unit::VOLT), 0.0, "Voltage of the seismometer on the VIBISIO along this axis (Seismometer)"),
    F_IUT_EST = Variable::output("f_iut_est", NEWTON, "IUT force measured: m_mplat (a_VIBISIO + d_meas'') - f_c"),
}

/// Reads and checks one controller file of a resource folder: a strictly proper K(s) (the
/// controllers declare their forces independent of their measurements at the same instant).
pub(crate) fn read_controller(folder: &std::path::Path, name: &str) -> Result<StateSpace, ModelError> {
    let path: PathBuf = folder.join(name);
    let file = ControllerFile::read(&path)
        .map_err(|e| ModelError::Resource { path: path.display().to_string(), reason: e.to_string() })?;
    let controller = file.state_space_model().map_err(|e| ModelError::Configuration(e.to_string()))?;
    // The FMU declares f_c independent of d_meas at the same instant (no algebraic loop
    // through the controller), so a controller with direct feedthrough cannot be honoured.
    if let Some(d) = controller.d().iter().find(|d| **d != 0.0) {
        return Err(ModelError::Resource {
            path: path.display().to_string(),
            reason: format!("the controller has direct feedthrough (D = {d:e}); the controller FMUs declare their forces independent of their measurements at the same instant, so they take strictly proper controllers only (add a pole well above the loop's bandwidth)"),
        });
    }
    Ok(controller)
}

/// Reads and checks the controller file when the FMU is instantiated, so that a missing or
/// malformed file is reported at once.
fn create(resources: Resources) -> Result<Box<dyn Model>, ModelError> {
    let folder = resources.0.ok_or_else(|| ModelError::Resource {
        path: RESOURCE.into(),
        reason: "the importer gave no resource location".into(),
    })?;
    let read = |name: &str| read_controller(folder, name);
    Ok(Linear::boxed(HinfController { designs: [read(RESOURCE)?, read(CONDENSED_RESOURCE)?] }))
}

struct HinfController {
    /// The controllers of the two resource files, in `design` order.
    designs: [StateSpace; 2],
}

impl LinearModel for HinfController {
    /// Inputs [d_meas, volt]; outputs [the controller's demand, m_mplat times the MPLAT's
    /// acceleration].
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        let controller = match values.get_int(vr::DESIGN) {
            1 => self.designs[0].clone(),
            2 => self.designs[1].clone(),
            other => {
                return Err(ModelError::InvalidParameter {
                    name: "design",
                    value: f64::from(other),
                    reason: "must be 1 (hinf_controller.json) or 2 (hinf_controller_condensed_cb.json)",
                })
            }
        };
        let mass = values.get(vr::M_MPLAT);
        let corner = values.get(vr::F_ESTIMATE);
        let seismometer = crate::sensors::acceleration_from_seismometer(values.get(vr::F_LOW), values.get(vr::F_HIGH), corner)
            .and_then(|tf| tf.to_state_space())
            .map_err(configuration)?;
        let relative = crate::sensors::acceleration_from_displacement(corner)
            .and_then(|tf| tf.to_state_space())
            .map_err(configuration)?;
        let paths = [
            Path { system: controller, weights: vec![1.0, 0.0], output: 0 },
            // docs/models.md 4.2: the VIBISIO's acceleration plus the MPLAT's relative one, times its mass.
            Path { system: seismometer, weights: vec![0.0, mass / values.get(vr::SENSITIVITY)], output: 1 },
            Path { system: relative, weights: vec![mass, 0.0], output: 1 },
        ];
        sum_of_paths(&paths, 2, 2).map_err(configuration)
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        u[0] = values.get(vr::D_MEAS);
        u[1] = values.get(vr::VOLT);
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        publish_saturated(y[0], values.get(vr::F_SAT), values, [vr::F_C, vr::F_DEMAND, vr::SATURATED]);
        // The force the coil applies is the saturated one.
        values.set(vr::F_IUT_EST, y[1] - values.get(vr::F_C));
    }
}
