//! `Interferometer`: the high-pass H_int(s) of docs/models.md [3.74] plus uniform measurement noise
//! [3.76], held over its own sample time and reproducible from a seed.

use super::linear::{configuration, Linear, LinearModel};
use crate::lti::StateSpace;
use crate::model::{require_positive, Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable};
use mvms_signal::noise::{sample_index, SampleStream};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "Interferometer",
    description: "Interferometer: high-pass H_int(s) = s/(s+h), h = 2 pi f_high_pass, plus measurement noise uniform in +-noise, a new seeded sample every sample_time",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[],
};

const METRE: Kind = Kind::Real(Unit::METRE);

crate::variables! {
    F_HIGH_PASS = Variable::parameter("f_high_pass",
        Kind::Real(Unit::HERTZ),
        1e-3,
        "Corner frequency of the high-pass",
        )
        .min(1e-6),
    NOISE = Variable::parameter("noise", METRE, 1e-9, "Amplitude of the uniform measurement noise (0 switches it off)")
        .min(0.0),
    SAMPLE_TIME = Variable::parameter("sample_time", Kind::Real(Unit::SECOND), 1e-4, "Time each noise sample is held")
        .min(1e-9),
    SEED = Variable::parameter("seed", Kind::Integer, 3.0, "Seed of the noise"),
    D = Variable::input("d", METRE, 0.0, "Displacement seen by the interferometer"),
    D_MEAS = Variable::output("d_meas", METRE, "Measured displacement").depends_on(&[D]),
}

fn create(_: Resources) -> Result<Box<dyn Model>, ModelError> {
    Ok(Linear::boxed(Interferometer { noise: 0.0, sample_time: 1.0, stream: SampleStream::new(0) }))
}

struct Interferometer {
    noise: f64,
    sample_time: f64,
    stream: SampleStream,
}

impl LinearModel for Interferometer {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        self.noise = values.get(vr::NOISE);
        self.sample_time = require_positive("sample_time", values.get(vr::SAMPLE_TIME))?;
        self.stream = SampleStream::new(values.get_int(vr::SEED).into());
        crate::sensors::interferometer(values.get(vr::F_HIGH_PASS)).map_err(configuration)
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        u[0] = values.get(vr::D);
    }

    fn publish(&self, y: &[f64], time: f64, values: &mut Values) {
        let n = sample_index(time, self.sample_time);
        let noise = self.noise * (2.0 * self.stream.uniform(n) - 1.0);
        values.set(vr::D_MEAS, y[0] + noise);
    }
}
