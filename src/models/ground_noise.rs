//! `GroundNoise`: band-limited white ground acceleration with the semantics of Simulink's
//! Band-Limited White Noise block (docs/models.md 3.4): a Gaussian value held over each sample time,
//! of variance noise_power / sample_time, scaled by k.

use super::source::{Source, SourceModel};
use crate::model::{require_positive, Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable};
use mvms_signal::noise::{sample_index, SampleStream};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "GroundNoise",
    description: "Band-limited white ground acceleration (Simulink Band-Limited White Noise semantics): a seeded Gaussian sample of variance noise_power/sample_time held over each sample_time, scaled by k",
    variables,
    create,
    default_stop_time: 1000.0,
    resource_files: &[],
};

crate::variables! {
    NOISE_POWER = Variable::parameter("noise_power",
        Kind::Real(Unit::ONE),
        1.0,
        "Height of the power spectral density of the unscaled noise, per Hz",
        )
        .min(0.0),
    SAMPLE_TIME = Variable::parameter("sample_time", Kind::Real(Unit::SECOND), 0.01, "Time each sample is held (1/fs)")
        .min(1e-9),
    K = Variable::parameter("k",
        Kind::Real(Unit::METRE_PER_SECOND2),
        0.00045,
        "Scale from the unit noise to the ground acceleration",
        ),
    SEED = Variable::parameter("seed", Kind::Integer, 1.0, "Seed of the noise"),
    A0 = Variable::output("a0", Kind::Real(Unit::METRE_PER_SECOND2), "Ground acceleration"),
}

fn create(_: Resources) -> Result<Box<dyn Model>, ModelError> {
    Ok(Source::boxed(GroundNoise { amplitude: 0.0, sample_time: 1.0, stream: SampleStream::new(0) }))
}

struct GroundNoise {
    /// k sqrt(power / Ts): the standard deviation of the held samples.
    amplitude: f64,
    sample_time: f64,
    stream: SampleStream,
}

impl SourceModel for GroundNoise {
    fn configure(&mut self, values: &Values) -> Result<(), ModelError> {
        self.sample_time = require_positive("sample_time", values.get(vr::SAMPLE_TIME))?;
        self.amplitude = values.get(vr::K) * (values.get(vr::NOISE_POWER) / self.sample_time).sqrt();
        self.stream = SampleStream::new(values.get_int(vr::SEED).into());
        Ok(())
    }

    fn publish(&self, time: f64, values: &mut Values) {
        let n = sample_index(time, self.sample_time);
        values.set(vr::A0, self.amplitude * self.stream.gaussian(n));
    }
}
