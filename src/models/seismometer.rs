//! `Seismometer`: the band-pass sensor model H(s) of docs/models.md [3.38] on an acceleration.

use super::linear::{configuration, Linear, LinearModel};
use crate::lti::StateSpace;
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "Seismometer",
    description: "Seismometer (Guralp CMG-3T) as the band-pass H(s) = s/(s+a) b/(s+b) on the acceleration, a = 2 pi f_low, b = 2 pi f_high; velocity output in volts",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[],
};

const HZ: Kind = Kind::Real(Unit::HERTZ);

crate::variables! {
    F_LOW = Variable::parameter("f_low", HZ, 0.01, "Lower corner frequency of the band-pass (below f_high)")
        .min(1e-6)
        .max(1.0),
    F_HIGH = Variable::parameter("f_high", HZ, 100.0, "Upper corner frequency of the band-pass (above f_low)")
        .min(2.0)
        .max(1e5),
    SENSITIVITY = Variable::parameter("sensitivity",
        Kind::Real(Unit::VOLT_SECOND_PER_METRE),
        2000.0,
        "Velocity sensitivity",
        )
        .tunable(),
    A = Variable::input("a", Kind::Real(Unit::METRE_PER_SECOND2), 0.0, "Acceleration at the sensor"),
    A_MEAS = Variable::output("a_meas", Kind::Real(Unit::METRE_PER_SECOND2), "Measured (band-passed) acceleration"),
    V_MEAS = Variable::output("v_meas", Kind::Real(Unit::METRE_PER_SECOND), "Measured (band-passed) velocity"),
    VOLT = Variable::output("volt", Kind::Real(Unit::VOLT), "Velocity output voltage: sensitivity times v_meas"),
}

fn create(_: Resources) -> Result<Box<dyn Model>, ModelError> {
    Ok(Linear::boxed(Seismometer))
}

struct Seismometer;

impl LinearModel for Seismometer {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        crate::sensors::seismometer(values.get(vr::F_LOW), values.get(vr::F_HIGH)).map_err(configuration)
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        u[0] = values.get(vr::A);
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        values.set(vr::A_MEAS, y[0]);
        values.set(vr::V_MEAS, y[1]);
        values.set(vr::VOLT, values.get(vr::SENSITIVITY) * y[1]);
    }
}
