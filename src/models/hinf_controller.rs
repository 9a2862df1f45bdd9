//! `HinfController`: the MPLAT controller, any linear time-invariant controller read from
//! resources/hinf_controller.json (format: src/io/controller.rs and the README), with an
//! optional saturation.

use std::path::PathBuf;

use super::linear::{Linear, LinearModel};
use super::skyhook_feedback::publish_saturated;
use crate::io::controller::ControllerFile;
use crate::lti::StateSpace;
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

crate::variables! {
    F_SAT = Variable::parameter("f_sat", NEWTON, 3.0, "Saturation of the force command; 0 disables it").min(0.0).tunable(),
    D_MEAS = Variable::input("d_meas", Kind::Real(Unit::METRE), 0.0, "Measured MPLAT displacement"),
    F_C = Variable::output("f_c", NEWTON, "MPLAT actuator force command, saturated"),
    F_DEMAND = Variable::output("f_demand", NEWTON, "Force demanded before the saturation"),
    SATURATED = Variable::output("saturated", Kind::Boolean, "Whether the demand exceeds the saturation"),
    DESIGN = Variable::parameter("design", Kind::Integer, 1.0, "Which controller file: 1 resources/hinf_controller.json (the design for Mvms2Dof, or what `mvms hinf --fmu` put there), 2 resources/hinf_controller_condensed_cb.json (the project's design for MvmsCondensedCB)").min(1.0).max(2.0),
}

/// Reads and checks the controller file when the FMU is instantiated, so that a missing or
/// malformed file is reported at once.
fn create(resources: Resources) -> Result<Box<dyn Model>, ModelError> {
    let folder = resources.0.ok_or_else(|| ModelError::Resource {
        path: RESOURCE.into(),
        reason: "the importer gave no resource location".into(),
    })?;
    let read = |name: &str| -> Result<StateSpace, ModelError> {
        let path: PathBuf = folder.join(name);
        let file = ControllerFile::read(&path)
            .map_err(|e| ModelError::Resource { path: path.display().to_string(), reason: e.to_string() })?;
        let controller = file.state_space_model().map_err(|e| ModelError::Configuration(e.to_string()))?;
        // The FMU declares f_c independent of d_meas at the same instant (no algebraic loop
        // through the controller), so a controller with direct feedthrough cannot be honoured.
        if let Some(d) = controller.d().iter().find(|d| **d != 0.0) {
            return Err(ModelError::Resource {
                path: path.display().to_string(),
                reason: format!("the controller has direct feedthrough (D = {d:e}); HinfController declares its force independent of d_meas at the same instant, so it takes strictly proper controllers only (add a pole well above the loop's bandwidth)"),
            });
        }
        Ok(controller)
    };
    Ok(Linear::boxed(HinfController { designs: [read(RESOURCE)?, read(CONDENSED_RESOURCE)?] }))
}

struct HinfController {
    /// The controllers of the two resource files, in `design` order.
    designs: [StateSpace; 2],
}

impl LinearModel for HinfController {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        match values.get_int(vr::DESIGN) {
            1 => Ok(self.designs[0].clone()),
            2 => Ok(self.designs[1].clone()),
            other => Err(ModelError::InvalidParameter {
                name: "design",
                value: f64::from(other),
                reason: "must be 1 (hinf_controller.json) or 2 (hinf_controller_condensed_cb.json)",
            }),
        }
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        u[0] = values.get(vr::D_MEAS);
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        publish_saturated(y[0], values.get(vr::F_SAT), values, [vr::F_C, vr::F_DEMAND, vr::SATURATED]);
    }
}
