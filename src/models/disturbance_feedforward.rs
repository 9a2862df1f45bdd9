//! `DisturbanceFeedforward`: the VIBISIO feedforward FF(s) of docs/models.md [3.54] on the measured
//! ground acceleration.

use super::linear::{configuration, Linear, LinearModel};
use crate::lti::StateSpace;
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "DisturbanceFeedforward",
    description: "VIBISIO disturbance feedforward FF(s) = -1/(s+alpha) (c1_hat + k1_hat/(s+alpha)) on the measured ground acceleration [3.54]; c1_hat = k1_hat = 0 switches it off",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[],
};

crate::variables! {
    ALPHA = Variable::parameter("alpha",
        Kind::Real(Unit::RADIAN_PER_SECOND),
        2.0 * std::f64::consts::PI * 0.209,
        "Leak of the two integrators",
        )
        .min(1e-6),
    C1_HAT = Variable::parameter("c1_hat",
        Kind::Real(Unit::NEWTON_SECOND_PER_METRE),
        92.3824,
        "Estimate of the VIBISIO damping c1",
        )
        .min(0.0),
    K1_HAT = Variable::parameter("k1_hat",
        Kind::Real(Unit::NEWTON_PER_METRE),
        2500.0,
        "Estimate of the VIBISIO stiffness k1",
        )
        .min(0.0),
    A0_MEAS = Variable::input("a0_meas", Kind::Real(Unit::METRE_PER_SECOND2), 0.0, "Measured ground acceleration"),
    F_FF = Variable::output("f_ff", Kind::Real(Unit::NEWTON), "Feedforward force demand"),
}

fn create(_: Resources) -> Result<Box<dyn Model>, ModelError> {
    Ok(Linear::boxed(DisturbanceFeedforward))
}

struct DisturbanceFeedforward;

impl LinearModel for DisturbanceFeedforward {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        crate::control::disturbance_feedforward(values.get(vr::ALPHA), values.get(vr::C1_HAT), values.get(vr::K1_HAT))
            .and_then(|tf| tf.to_state_space())
            .map_err(configuration)
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        u[0] = values.get(vr::A0_MEAS);
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        values.set(vr::F_FF, y[0]);
    }
}
