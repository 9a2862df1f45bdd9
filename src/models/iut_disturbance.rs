//! `IutDisturbance`: the force of the item under test on the MPLAT: independent uniform
//! samples in [f_min, f_max] held over a sample time [3.75], a harmonic unbalance force, or
//! their sum.

use super::source::{Source, SourceModel};
use crate::model::{require_non_negative, require_positive, Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable, VariableTable};
use crate::noise::{sample_index, SampleStream};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "IutDisturbance",
    description: "IUT force: seeded uniform random samples in [f_min, f_max] held over sample_time, a harmonic unbalance amplitude sin(2 pi frequency t + phase), or both",
    variables,
    create,
    default_stop_time: 100.0,
    resource_files: &[],
};

pub mod vr {
    use crate::model::ValueReference;
    pub const RANDOM: ValueReference = 0;
    pub const F_MIN: ValueReference = 1;
    pub const F_MAX: ValueReference = 2;
    pub const SAMPLE_TIME: ValueReference = 3;
    pub const SEED: ValueReference = 4;
    pub const HARMONIC: ValueReference = 5;
    pub const AMPLITUDE: ValueReference = 6;
    pub const FREQUENCY: ValueReference = 7;
    pub const PHASE: ValueReference = 8;
    pub const F_IUT: ValueReference = 9;
}

fn variables() -> VariableTable {
    use Variable as V;
    let newton = Kind::Real(Unit::NEWTON);
    VariableTable::new(vec![
        V::parameter(vr::RANDOM, "random", Kind::Boolean, 1.0, "Include the random part"),
        V::parameter(vr::F_MIN, "f_min", newton, 1e-5, "Lower bound of the random force (mvms.md [3.75])"),
        V::parameter(vr::F_MAX, "f_max", newton, 0.1, "Upper bound of the random force"),
        V::parameter(vr::SAMPLE_TIME, "sample_time", Kind::Real(Unit::SECOND), 0.01, "Time each random sample is held").min(0.0),
        V::parameter(vr::SEED, "seed", Kind::Integer, 2.0, "Seed of the random part"),
        V::parameter(vr::HARMONIC, "harmonic", Kind::Boolean, 0.0, "Include the harmonic (unbalance) part"),
        V::parameter(vr::AMPLITUDE, "amplitude", newton, 0.01, "Amplitude of the harmonic force").tunable(),
        V::parameter(vr::FREQUENCY, "frequency", Kind::Real(Unit::HERTZ), 10.0, "Frequency of the harmonic force").min(0.0),
        V::parameter(vr::PHASE, "phase", Kind::Real(Unit::RADIAN), 0.0, "Phase of the harmonic force at t = 0"),
        V::output(vr::F_IUT, "f_iut", newton, "Force of the item under test"),
    ])
    .expect("IutDisturbance variable table")
}

fn create(_: Resources) -> Result<Box<dyn Model>, ModelError> {
    Ok(Source::boxed(IutDisturbance {
        random: None,
        harmonic: None,
    }))
}

struct RandomPart {
    low: f64,
    span: f64,
    sample_time: f64,
    stream: SampleStream,
}

struct HarmonicPart {
    angular_frequency: f64,
    phase: f64,
}

struct IutDisturbance {
    random: Option<RandomPart>,
    harmonic: Option<HarmonicPart>,
}

impl SourceModel for IutDisturbance {
    fn configure(&mut self, values: &Values) -> Result<(), ModelError> {
        self.random = if values.get(vr::RANDOM) != 0.0 {
            let (low, high) = (values.get(vr::F_MIN), values.get(vr::F_MAX));
            if high < low {
                return Err(ModelError::Configuration(format!("f_max = {high} N is below f_min = {low} N")));
            }
            Some(RandomPart {
                low,
                span: high - low,
                sample_time: require_positive("sample_time", values.get(vr::SAMPLE_TIME))?,
                stream: SampleStream::new(values.get_int(vr::SEED).into()),
            })
        } else {
            None
        };
        self.harmonic = if values.get(vr::HARMONIC) != 0.0 {
            Some(HarmonicPart {
                angular_frequency: 2.0 * std::f64::consts::PI * require_non_negative("frequency", values.get(vr::FREQUENCY))?,
                phase: values.get(vr::PHASE),
            })
        } else {
            None
        };
        Ok(())
    }

    fn publish(&self, time: f64, values: &mut Values) {
        let mut force = 0.0;
        if let Some(r) = &self.random {
            force += r.low + r.span * r.stream.uniform(sample_index(time, r.sample_time));
        }
        if let Some(h) = &self.harmonic {
            force += values.get(vr::AMPLITUDE) * (h.angular_frequency * time + h.phase).sin();
        }
        values.set(vr::F_IUT, force);
    }
}
