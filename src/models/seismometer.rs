//! `Seismometer`: the band-pass sensor model H(s) of mvms.md [3.38] on an acceleration.

use super::linear::{configuration, Linear, LinearModel};
use crate::lti::StateSpace;
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable, VariableTable};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "Seismometer",
    description: "Seismometer (Guralp CMG-3T) as the band-pass H(s) = s/(s+a) b/(s+b) on the acceleration, a = 2 pi f_low, b = 2 pi f_high; velocity output in volts",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[],
};

pub mod vr {
    use crate::model::ValueReference;
    pub const F_LOW: ValueReference = 0;
    pub const F_HIGH: ValueReference = 1;
    pub const SENSITIVITY: ValueReference = 2;
    pub const A: ValueReference = 3;
    pub const A_MEAS: ValueReference = 4;
    pub const V_MEAS: ValueReference = 5;
    pub const VOLT: ValueReference = 6;
}

fn variables() -> VariableTable {
    use Variable as V;
    let hz = Kind::Real(Unit::HERTZ);
    VariableTable::new(vec![
        V::parameter(vr::F_LOW, "f_low", hz, 0.01, "Lower corner frequency of the band-pass").min(0.0),
        V::parameter(vr::F_HIGH, "f_high", hz, 100.0, "Upper corner frequency of the band-pass").min(0.0),
        V::parameter(vr::SENSITIVITY, "sensitivity", Kind::Real(Unit::VOLT_SECOND_PER_METRE), 2000.0, "Velocity sensitivity").tunable(),
        V::input(vr::A, "a", Kind::Real(Unit::METRE_PER_SECOND2), 0.0, "Acceleration at the sensor"),
        V::output(vr::A_MEAS, "a_meas", Kind::Real(Unit::METRE_PER_SECOND2), "Measured (band-passed) acceleration"),
        V::output(vr::V_MEAS, "v_meas", Kind::Real(Unit::METRE_PER_SECOND), "Measured (band-passed) velocity"),
        V::output(vr::VOLT, "volt", Kind::Real(Unit::VOLT), "Velocity output voltage: sensitivity times v_meas"),
    ])
    .expect("Seismometer variable table")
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
