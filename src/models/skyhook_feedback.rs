//! `SkyhookFeedback`: the VIBISIO feedback f = sat(-g H~(s) a_meas + f_ff) of mvms.md 3.2, with
//! the feedforward force added before the common saturation.

use super::linear::{configuration, Linear, LinearModel};
use crate::control::saturate;
use crate::lti::StateSpace;
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable, VariableTable};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "SkyhookFeedback",
    description: "VIBISIO sky-hook feedback f_c = sat(-g H~(s) a_meas + f_ff) with the pseudo-integrator H~(s) = s/(s^2 + 2 xi w s + w^2), w = 2 pi f_int (mvms.md 3.2)",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[],
};

pub mod vr {
    use crate::model::ValueReference;
    pub const G: ValueReference = 0;
    pub const XI: ValueReference = 1;
    pub const F_INT: ValueReference = 2;
    pub const F_SAT: ValueReference = 3;
    pub const A_MEAS: ValueReference = 4;
    pub const F_FF: ValueReference = 5;
    pub const F_C: ValueReference = 6;
    pub const F_DEMAND: ValueReference = 7;
    pub const SATURATED: ValueReference = 8;
}

fn variables() -> VariableTable {
    use Variable as V;
    let newton = Kind::Real(Unit::NEWTON);
    VariableTable::new(vec![
        V::parameter(vr::G, "g", Kind::Real(Unit::NEWTON_SECOND_PER_METRE), 824.83, "Sky-hook gain: force per measured absolute velocity").tunable(),
        V::parameter(vr::XI, "xi", Kind::Real(Unit::ONE), 0.707, "Damping ratio of the pseudo-integrator").min(0.0),
        V::parameter(vr::F_INT, "f_int", Kind::Real(Unit::HERTZ), 0.01, "Corner frequency of the pseudo-integrator").min(0.0),
        V::parameter(vr::F_SAT, "f_sat", newton, 3.0, "Saturation of the total force; 0 disables it").min(0.0).tunable(),
        V::input(vr::A_MEAS, "a_meas", Kind::Real(Unit::METRE_PER_SECOND2), 0.0, "Measured VIBISIO acceleration"),
        V::input(vr::F_FF, "f_ff", newton, 0.0, "Feedforward force added before the saturation"),
        V::output(vr::F_C, "f_c", newton, "Actuator force command, saturated").feedthrough(),
        V::output(vr::F_DEMAND, "f_demand", newton, "Force demanded before the saturation").feedthrough(),
        V::output(vr::SATURATED, "saturated", Kind::Boolean, "Whether the demand exceeds the saturation").feedthrough(),
    ])
    .expect("SkyhookFeedback variable table")
}

fn create(_: Resources) -> Result<Box<dyn Model>, ModelError> {
    Ok(Linear::boxed(SkyhookFeedback))
}

struct SkyhookFeedback;

impl LinearModel for SkyhookFeedback {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        crate::control::pseudo_integrator(values.get(vr::XI), values.get(vr::F_INT))
            .and_then(|tf| tf.to_state_space())
            .map_err(configuration)
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        u[0] = values.get(vr::A_MEAS);
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        // [3.41]: f = -g H~ a_meas, plus the feedforward.
        let demand = -values.get(vr::G) * y[0] + values.get(vr::F_FF);
        publish_saturated(demand, values.get(vr::F_SAT), values, [vr::F_C, vr::F_DEMAND, vr::SATURATED]);
    }
}

/// Writes a saturated command, the demand and the saturation flag.
pub(crate) fn publish_saturated(demand: f64, level: f64, values: &mut Values, [command, demanded, flag]: [u32; 3]) {
    let applied = saturate(demand, level);
    values.set(command, applied);
    values.set(demanded, demand);
    values.set(flag, if applied != demand { 1.0 } else { 0.0 });
}
