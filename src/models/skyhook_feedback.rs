//! `SkyhookFeedback`: the VIBISIO feedback f = sat(-g H~(s) a_meas + f_ff) of docs/models.md 3.2, with
//! the feedforward force added before the common saturation.

use super::linear::{configuration, Linear, LinearModel};
use crate::control::saturate;
use crate::lti::StateSpace;
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "SkyhookFeedback",
    description: "VIBISIO sky-hook feedback f_c = sat(-g H~(s) a_meas + f_ff) with the pseudo-integrator H~(s) = s/(s^2 + 2 xi w s + w^2), w = 2 pi f_int [3.41]",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[],
};

/// The force variables' kind.
const NEWTON: Kind = Kind::Real(Unit::NEWTON);

// The pseudo-integrator is strictly proper, so a_meas reaches the force only through its state;
// the feedforward force is added at once [3.41].
crate::variables! {
    G = Variable::parameter(
        "g",
        Kind::Real(Unit::NEWTON_SECOND_PER_METRE),
        824.83,
        "Sky-hook gain: force per measured absolute velocity",
    )
    .tunable(),
    XI = Variable::parameter("xi", Kind::Real(Unit::ONE), 0.707, "Damping ratio of the pseudo-integrator").min(1e-6),
    F_INT = Variable::parameter("f_int", Kind::Real(Unit::HERTZ), 0.01, "Corner frequency of the pseudo-integrator")
        .min(1e-6),
    F_SAT = Variable::parameter("f_sat", NEWTON, 3.0, "Saturation of the total force; 0 disables it").min(0.0).tunable(),
    A_MEAS = Variable::input("a_meas", Kind::Real(Unit::METRE_PER_SECOND2), 0.0, "Measured VIBISIO acceleration"),
    F_FF = Variable::input("f_ff", NEWTON, 0.0, "Feedforward force added before the saturation"),
    F_C = Variable::output("f_c", NEWTON, "Actuator force command, saturated").depends_on(&[F_FF]),
    F_DEMAND = Variable::output("f_demand", NEWTON, "Force demanded before the saturation").depends_on(&[F_FF]),
    SATURATED = Variable::output("saturated", Kind::Boolean, "Whether the demand exceeds the saturation")
        .depends_on(&[F_FF]),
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
