//! The IUT wrench estimate fitted on the plant (docs/models.md 4.3): a constant 6 x 45 matrix
//! that turns what the six-DoF MPLAT controller measures and commands into the wrench at the
//! top-plate centre, chosen by least squares so that it reads the plant's own frequency
//! response right over the measuring band.
//!
//! The rigid-body estimate of docs/models.md 4.2, M (a_VIBISIO + d'') minus the coils' wrench,
//! takes the MPLAT for a rigid body held only by its coils. On the Craig-Bampton plant the
//! plate and the frame deform between the mirrors, the seismometers and the isolator, so part
//! of the load takes another path, and how much depends on what holds the VIBISIO: its
//! isolator at low frequency, its inertia above the isolator's modes. No constant correction
//! of that estimate fixes both ends. The forces along those paths are, over the band, linear
//! in quantities the controller has: the VIBISIO's motion (seismometers 1-3) and the ground's
//! (seismometer 4), the MPLAT's relative motion (interferometers), and the forces of both
//! sets of coils. So the estimate is a constant combination of those 45 signals, fitted to
//! read a unit IUT wrench component as itself and any coil force or ground acceleration as
//! nothing, at every frequency of the band.
//!
//! The plant is the one `MvmsCB` steps by default: ground rows tied on large masses, force
//! actuators, damping ratio `xi` on every mode.

use nalgebra::{Complex, DMatrix};

use super::geometry::{Geometry, Mapping};
use super::plant::{Derivative, Observation, PlantDamping, PlantOptions, StructuralPlant};
use super::plant_data::PlantData;
use super::ports::{
    with_actuator_labels, ACTUATOR_LABELS, DOF_NAMES, INTERFEROMETER_PORTS, SEISMOMETER_PORTS, TOP_PLATE_PORTS,
};
use super::{Actuators, StructureError};

/// The band the fit reads the plant over, Hz: a decade below and a little above the 0.03 to
/// 10 Hz the sensor-mode test measures, log spaced.
pub const FIT_BAND: (f64, f64) = (0.01, 30.0);
pub const FIT_POINTS: usize = 81;
/// The band the fit's residual is reported over, Hz.
pub const REPORT_BAND: (f64, f64) = (0.03, 10.0);
/// The damping ratio of MvmsCB's default (modal) damping, which the geometry files' estimates
/// are fitted at.
pub const DEFAULT_XI: f64 = 0.05;
/// MvmsCB's defaults: the large mass over the structure's and the spring that holds it.
const MASS_RATIO: f64 = 1e6;
const GROUND_SPRING: f64 = 1.0;
/// A singular value of the scaled regressors below this fraction of the largest is a
/// combination of signals the plant cannot tell apart.
const RANK_TOLERANCE: f64 = 1e-10;

/// The signals the estimate combines, in its columns' order: 33 motions, then the coil forces.
/// By rows: the VIBISIO's acceleration at the top-plate centre and its velocity; the ground's
/// velocity (seismometer 4); the MPLAT's acceleration, velocity and displacement relative to
/// the VIBISIO.
#[rustfmt::skip]
pub const MOTION_SIGNALS: [&str; 33] = [
    "a_x", "a_y", "a_z", "a_rx", "a_ry", "a_rz",
    "v_x", "v_y", "v_z", "v_rx", "v_ry", "v_rz",
    "v_ground_x", "v_ground_y", "v_ground_z",
    "d2_x", "d2_y", "d2_z", "d2_rx", "d2_ry", "d2_rz",
    "d1_x", "d1_y", "d1_z", "d1_rx", "d1_ry", "d1_rz",
    "d_x", "d_y", "d_z", "d_rx", "d_ry", "d_rz",
];

/// `[$prefix + label]` for the MPLAT's six actuators, then the VIBISIO's.
macro_rules! mplat_first {
    ($prefix:literal, $v1:literal, $v2:literal, $v3:literal, $v4:literal, $v5:literal, $v6:literal, $m1:literal, $m2:literal, $m3:literal, $m4:literal, $m5:literal, $m6:literal) => {
        [
            concat!($prefix, $m1),
            concat!($prefix, $m2),
            concat!($prefix, $m3),
            concat!($prefix, $m4),
            concat!($prefix, $m5),
            concat!($prefix, $m6),
            concat!($prefix, $v1),
            concat!($prefix, $v2),
            concat!($prefix, $v3),
            concat!($prefix, $v4),
            concat!($prefix, $v5),
            concat!($prefix, $v6),
        ]
    };
}
/// The coil forces the estimate reads: the MPLAT's own commands, then the VIBISIO's.
pub const COIL_SIGNALS: [&str; 12] = with_actuator_labels!(mplat_first, "f_c_");
pub const SIGNAL_COUNT: usize = 45;

/// All [`SIGNAL_COUNT`] signal names, in order.
pub fn signals() -> impl Iterator<Item = &'static str> {
    MOTION_SIGNALS.iter().chain(&COIL_SIGNALS).copied()
}

/// Where each group of the signals starts.
pub mod column {
    pub const ACCELERATION: usize = 0;
    pub const VELOCITY: usize = 6;
    pub const GROUND_VELOCITY: usize = 12;
    pub const RELATIVE_ACCELERATION: usize = 15;
    pub const RELATIVE_VELOCITY: usize = 21;
    pub const RELATIVE_DISPLACEMENT: usize = 27;
    pub const MPLAT_FORCES: usize = 33;
    pub const VIBISIO_FORCES: usize = 39;
}

/// The fitted estimate: `mapping` has the 45 signals as inputs and the six wrench components
/// as outputs; its `condition` is the condition number of the (row-scaled) regressors.
#[derive(Debug, Clone, PartialEq)]
pub struct WrenchEstimate {
    pub mapping: Mapping,
    /// The damping ratio of the plant it was fitted on.
    pub xi: f64,
    /// Over [`REPORT_BAND`]: the largest error of a component's reading of its own unit load,
    /// in dB; the largest reading of a unit of another component or of a coil force (N or N m
    /// per N or N m); and the largest reading of a unit ground acceleration (per m/s^2).
    pub gain_error_db: f64,
    pub leak: f64,
    pub ground_leak: f64,
}

fn indices(data: &PlantData, names: &[&str]) -> Option<Vec<usize>> {
    names
        .iter()
        .map(|name| data.ports.iter().position(|p| p.name == *name && p.vector.iter().any(|&x| x != 0.0)))
        .collect()
}

/// The regressors (45 rows) and targets (6 rows) at one angular frequency, a column per load:
/// the ground accelerations, the 12 coil forces (VIBISIO then MPLAT, as the plant orders
/// them), the six IUT components. `response` is the plant's displacements at the seismometers
/// (12) and the interferometers (6) per load.
fn regressors(
    omega: f64,
    response: &DMatrix<Complex<f64>>,
    geometry: (&DMatrix<f64>, &DMatrix<f64>),
    groups: usize,
) -> (DMatrix<Complex<f64>>, DMatrix<Complex<f64>>) {
    let (seismometers, interferometers) = geometry;
    let loads = response.ncols();
    let s = Complex::new(0.0, omega);
    let complex = |m: &DMatrix<f64>| m.map(|x| Complex::new(x, 0.0));
    let vibisio = complex(seismometers) * response.rows(0, 9);
    let ground = response.rows(9, 3).into_owned();
    let relative = complex(interferometers) * response.rows(12, 6);
    let mut a = DMatrix::zeros(SIGNAL_COUNT, loads);
    a.rows_mut(column::ACCELERATION, 6).copy_from(&(&vibisio * (s * s)));
    a.rows_mut(column::VELOCITY, 6).copy_from(&(&vibisio * s));
    a.rows_mut(column::GROUND_VELOCITY, 3).copy_from(&(&ground * s));
    a.rows_mut(column::RELATIVE_ACCELERATION, 6).copy_from(&(&relative * (s * s)));
    a.rows_mut(column::RELATIVE_VELOCITY, 6).copy_from(&(&relative * s));
    a.rows_mut(column::RELATIVE_DISPLACEMENT, 6).copy_from(&relative);
    let mut target = DMatrix::zeros(6, loads);
    for j in 0..6 {
        // The plant's actuator columns are VIBISIO then MPLAT; the signals MPLAT then VIBISIO.
        a[(column::MPLAT_FORCES + j, groups + 6 + j)] = Complex::new(1.0, 0.0);
        a[(column::VIBISIO_FORCES + j, groups + j)] = Complex::new(1.0, 0.0);
        target[(j, groups + 12 + j)] = Complex::new(1.0, 0.0);
    }
    (a, target)
}

/// The estimate of `data` with the `geometry` derived for it, on the plant damped at `xi` on
/// every mode; `None` when the plant lacks a sensor or actuator it needs (the seismometers, the
/// interferometers, both sets of coils, the top plate).
pub fn fit(data: &PlantData, geometry: &Geometry, xi: f64) -> Result<Option<WrenchEstimate>, StructureError> {
    let (Some(seismometers), Some(interferometers)) = (&geometry.seismometers, &geometry.interferometers) else {
        return Ok(None);
    };
    let sensors: Vec<&str> = SEISMOMETER_PORTS.iter().chain(&INTERFEROMETER_PORTS).copied().collect();
    let (Some(actuator_ports), Some(load_ports), Some(sensor_ports)) =
        (indices(data, &ACTUATOR_LABELS), indices(data, &TOP_PLATE_PORTS), indices(data, &sensors))
    else {
        return Ok(None);
    };
    let plant = StructuralPlant::build(
        data,
        &PlantOptions {
            damping: PlantDamping::Modal { xi },
            mass_ratio: MASS_RATIO,
            ground_spring: GROUND_SPRING,
            actuators: Actuators::Force,
            actuator_ports,
            load_ports,
            outputs: sensor_ports.iter().map(|&p| Observation::Port(p, Derivative::Displacement)).collect(),
        },
    )?;
    let groups = data.ground.len();
    let kinematics = (&seismometers.matrix, &interferometers.matrix);
    let at = |f: f64| -> Result<_, StructureError> {
        let omega = 2.0 * std::f64::consts::PI * f;
        let response = plant.system.frequency_response(omega).map_err(|e| StructureError::Interface(e.to_string()))?;
        Ok(regressors(omega, &response, kinematics, groups))
    };
    let (low, high) = FIT_BAND;
    let loads = groups + 18;
    let mut a = DMatrix::zeros(SIGNAL_COUNT, 2 * FIT_POINTS * loads);
    let mut t = DMatrix::zeros(6, 2 * FIT_POINTS * loads);
    for k in 0..FIT_POINTS {
        let f = low * (high / low).powf(k as f64 / (FIT_POINTS - 1) as f64);
        let (ak, tk) = at(f)?;
        // Real and imaginary parts as separate equations: the estimate is real.
        let (re, im) = (2 * k * loads, (2 * k + 1) * loads);
        a.columns_mut(re, loads).copy_from(&ak.map(|z| z.re));
        a.columns_mut(im, loads).copy_from(&ak.map(|z| z.im));
        t.columns_mut(re, loads).copy_from(&tk.map(|z| z.re));
        t.columns_mut(im, loads).copy_from(&tk.map(|z| z.im));
    }
    // Each regressor scaled to unit norm: accelerations and displacements differ by 1e8.
    let scale: Vec<f64> = a.row_iter().map(|r| 1.0 / r.norm().max(f64::MIN_POSITIVE)).collect();
    for (i, s) in scale.iter().enumerate() {
        a.row_mut(i).scale_mut(*s);
    }
    let svd = a.transpose().svd(true, true);
    let (largest, smallest) = (svd.singular_values.max(), svd.singular_values.min());
    let condition = largest / smallest;
    // Written so that a NaN singular value counts as singular too.
    if smallest.is_nan() || smallest <= RANK_TOLERANCE * largest {
        return Err(StructureError::Interface(format!(
            "the wrench estimate's signals are not independent on this plant (condition number {condition:.1e})"
        )));
    }
    // Least squares E a = t: E^T = pinv(a^T) t^T.
    let pinv = svd.pseudo_inverse(0.0).map_err(|e| StructureError::Interface(e.to_string()))?;
    let mut matrix = (pinv * t.transpose()).transpose();
    for (j, s) in scale.iter().enumerate() {
        matrix.column_mut(j).scale_mut(*s);
    }
    // The residual over the reported band.
    let (mut gain_error_db, mut leak, mut ground_leak) = (0.0f64, 0.0f64, 0.0f64);
    let complex = matrix.map(|x| Complex::new(x, 0.0));
    let (low, high) = REPORT_BAND;
    for k in 0..FIT_POINTS {
        let f = low * (high / low).powf(k as f64 / (FIT_POINTS - 1) as f64);
        let (ak, _) = at(f)?;
        let read = &complex * ak;
        for d in 0..6 {
            for j in 0..loads {
                let value = read[(d, j)].norm();
                if j == groups + 12 + d {
                    gain_error_db = gain_error_db.max((20.0 * value.log10()).abs());
                } else if j < groups {
                    ground_leak = ground_leak.max(value);
                } else {
                    leak = leak.max(value);
                }
            }
        }
    }
    let strings = |names: &[&str]| names.iter().map(|s| (*s).to_string()).collect();
    Ok(Some(WrenchEstimate {
        mapping: Mapping {
            inputs: signals().map(String::from).collect(),
            outputs: strings(&DOF_NAMES),
            matrix,
            condition,
        },
        xi,
        gain_error_db,
        leak,
        ground_leak,
    }))
}
