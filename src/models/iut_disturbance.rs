//! `IutDisturbance`: the force of the item under test on the MPLAT: independent uniform
//! samples in [f_min, f_max] held over a sample time [3.75], a harmonic unbalance force, a
//! multisine (the test signal of a frequency-response measurement), or their sum.

use super::source::{Source, SourceModel};
use crate::model::{
    require_non_negative, require_positive, Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable,
};
use mvms_signal::noise::{sample_index, SampleStream};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "IutDisturbance",
    description: "IUT force: seeded uniform random samples in [f_min, f_max] held over sample_time, a harmonic unbalance amplitude sin(2 pi frequency t + phase), a multisine of `sines` sines of sine_amplitude at f_k = f_first (f_last/f_first)^(k/(sines-1)) with Schroeder phases -pi k (k+1) / sines, or their sum",
    variables,
    create,
    default_stop_time: 100.0,
    resource_files: &[],
};

const NEWTON: Kind = Kind::Real(Unit::NEWTON);

crate::variables! {
    RANDOM = Variable::parameter("random", Kind::Boolean, 1.0, "Include the random part"),
    F_MIN = Variable::parameter("f_min", NEWTON, 1e-5, "Lower bound of the random force [3.75]"),
    F_MAX = Variable::parameter("f_max", NEWTON, 0.1, "Upper bound of the random force"),
    SAMPLE_TIME = Variable::parameter("sample_time", Kind::Real(Unit::SECOND), 0.01, "Time each random sample is held")
        .min(1e-9),
    SEED = Variable::parameter("seed", Kind::Integer, 2.0, "Seed of the random part"),
    HARMONIC = Variable::parameter("harmonic", Kind::Boolean, 0.0, "Include the harmonic (unbalance) part"),
    AMPLITUDE = Variable::parameter("amplitude", NEWTON, 0.01, "Amplitude of the harmonic force").tunable(),
    // Up to 1 MHz: far above any step a master takes, and 2 pi f t stays exact enough
    // for sin() over runs of days.
    FREQUENCY = Variable::parameter("frequency", Kind::Real(Unit::HERTZ), 10.0, "Frequency of the harmonic force")
        .min(0.0)
        .max(1e6),
    PHASE = Variable::parameter("phase", Kind::Real(Unit::RADIAN), 0.0, "Phase of the harmonic force at t = 0"),
    F_IUT = Variable::output("f_iut", NEWTON, "Force of the item under test"),
    // Added after the first release's variables, so that their value references stay.
    MULTISINE = Variable::parameter("multisine", Kind::Boolean, 0.0, "Include the multisine"),
    SINES = Variable::parameter("sines", Kind::Integer, 8.0, "Number of sines in the multisine").min(1.0).max(1000.0),
    F_FIRST = Variable::parameter("f_first", Kind::Real(Unit::HERTZ), 0.03, "Frequency of the multisine's first sine").min(1e-6).max(1e6),
    F_LAST = Variable::parameter("f_last", Kind::Real(Unit::HERTZ), 10.0, "Frequency of the multisine's last sine (log-spaced from f_first, above it when sines > 1)").min(1e-6).max(1e6),
    SINE_AMPLITUDE = Variable::parameter("sine_amplitude", NEWTON, 0.01, "Amplitude of each sine of the multisine").tunable(),
}

fn create(_: Resources) -> Result<Box<dyn Model>, ModelError> {
    Ok(Source::boxed(IutDisturbance { random: None, harmonic: None, multisine: Vec::new() }))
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
    /// The multisine's sines, empty when it is off.
    multisine: Vec<HarmonicPart>,
}

/// The multisine's sines: log-spaced frequencies, and Schroeder's phases -pi k (k + 1) / n,
/// which keep the sum's peak well below the n amplitudes of sines started in phase.
fn multisine(values: &Values) -> Result<Vec<HarmonicPart>, ModelError> {
    let n = values.get_int(vr::SINES);
    if n < 1 {
        return Err(ModelError::InvalidParameter { name: "sines", value: f64::from(n), reason: "must be at least 1" });
    }
    let (first, last) = (require_positive("f_first", values.get(vr::F_FIRST))?, require_positive("f_last", values.get(vr::F_LAST))?);
    if n > 1 && last <= first {
        return Err(ModelError::Configuration(format!("f_last = {last} Hz must be above f_first = {first} Hz for {n} sines")));
    }
    Ok((0..n)
        .map(|k| {
            let k = f64::from(k);
            let n = f64::from(n);
            let f = if n > 1.0 { first * (last / first).powf(k / (n - 1.0)) } else { first };
            HarmonicPart { angular_frequency: 2.0 * std::f64::consts::PI * f, phase: -std::f64::consts::PI * k * (k + 1.0) / n }
        })
        .collect())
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
                angular_frequency: 2.0
                    * std::f64::consts::PI
                    * require_non_negative("frequency", values.get(vr::FREQUENCY))?,
                phase: values.get(vr::PHASE),
            })
        } else {
            None
        };
        self.multisine = if values.get(vr::MULTISINE) != 0.0 { multisine(values)? } else { Vec::new() };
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
        let amplitude = values.get(vr::SINE_AMPLITUDE);
        for sine in &self.multisine {
            force += amplitude * (sine.angular_frequency * time + sine.phase).sin();
        }
        values.set(vr::F_IUT, force);
    }
}
