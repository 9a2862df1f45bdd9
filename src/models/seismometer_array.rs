//! `SeismometerArray`: the four tri-axial seismometers of the full plant (docs/models.md 1) as
//! one FMU of twelve channels, each the band-pass H(s) = s/(s+a) b/(s+b) of [3.38] on the
//! plant's absolute velocity at the seismometer (the instrument is a velocity sensor: its
//! voltage is the sensitivity times H(s) v). The channels are named like the plant's outputs, so
//! that `MvmsCB.v_seismometer1_x` connects to `v_seismometer1_x`.

use super::linear::{configuration, Linear, LinearModel};
use crate::lti::{sum_of_paths, Path, StateSpace};
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "SeismometerArray",
    description: "The four tri-axial seismometers (Guralp CMG-3T) of MvmsCB as twelve channels: volt = sensitivity H(s) v with the band-pass H(s) = s/(s+a) b/(s+b), a = 2 pi f_low, b = 2 pi f_high [3.38], on each absolute velocity",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[],
};

pub const CHANNELS: usize = 12;

/// `[prefix]seismometer<k>_<axis>` for the four seismometers and their axes.
macro_rules! channels {
    ($prefix:literal) => {
        [
            concat!($prefix, "seismometer1_x"),
            concat!($prefix, "seismometer1_y"),
            concat!($prefix, "seismometer1_z"),
            concat!($prefix, "seismometer2_x"),
            concat!($prefix, "seismometer2_y"),
            concat!($prefix, "seismometer2_z"),
            concat!($prefix, "seismometer3_x"),
            concat!($prefix, "seismometer3_y"),
            concat!($prefix, "seismometer3_z"),
            concat!($prefix, "seismometer4_x"),
            concat!($prefix, "seismometer4_y"),
            concat!($prefix, "seismometer4_z"),
        ]
    };
}
pub(crate) use channels;

const VELOCITY_NAMES: [&str; CHANNELS] = channels!("v_");
pub const VOLT_NAMES: [&str; CHANNELS] = channels!("volt_");
const HZ: Kind = Kind::Real(Unit::HERTZ);

crate::variables! {
    F_LOW = Variable::parameter("f_low", HZ, 0.01, "Lower corner frequency of every channel's band-pass (below f_high)")
        .min(1e-6)
        .max(1.0),
    F_HIGH = Variable::parameter("f_high", HZ, 100.0, "Upper corner frequency of every channel's band-pass (above f_low)")
        .min(2.0)
        .max(1e5),
    SENSITIVITY = Variable::parameter("sensitivity", Kind::Real(Unit::VOLT_SECOND_PER_METRE), 2000.0, "Velocity sensitivity of every channel").tunable(),
    /// Seismometers 1-3 hang from the VIBISIO, 4 stands on the base; x, y, z each.
    VELOCITIES[CHANNELS] = |k| Variable::input(VELOCITY_NAMES[k], Kind::Real(Unit::METRE_PER_SECOND), 0.0, "Absolute velocity at the seismometer along the axis the name ends with"),
    VOLTS[CHANNELS] = |k| Variable::output(VOLT_NAMES[k], Kind::Real(Unit::VOLT), "Output voltage of the channel: sensitivity times the band-passed velocity"),
}

fn create(_: Resources) -> Result<Box<dyn Model>, ModelError> {
    Ok(Linear::boxed(SeismometerArray))
}

struct SeismometerArray;

impl LinearModel for SeismometerArray {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        let channel = crate::sensors::seismometer_on_velocity(values.get(vr::F_LOW), values.get(vr::F_HIGH))
            .and_then(|tf| tf.to_state_space())
            .map_err(configuration)?;
        let paths: Vec<Path> = (0..CHANNELS)
            .map(|k| Path { system: channel.clone(), weights: unit(k), output: k })
            .collect();
        sum_of_paths(&paths, CHANNELS, CHANNELS).map_err(configuration)
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        for (k, slot) in u.iter_mut().enumerate() {
            *slot = values.get(vr::VELOCITIES + k as u32);
        }
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        let sensitivity = values.get(vr::SENSITIVITY);
        for (k, band_passed) in y.iter().enumerate() {
            values.set(vr::VOLTS + k as u32, sensitivity * band_passed);
        }
    }
}

fn unit(k: usize) -> Vec<f64> {
    let mut e = vec![0.0; CHANNELS];
    e[k] = 1.0;
    e
}
