//! The names of the ports of the facility's plants (structure/plant_data.rs), defined once: the
//! plants built from the reference model name their ports with them, the plant FMUs find their
//! inputs and outputs by them, and `mvms export-plant` checks a user's plant against them.

/// Applies `$m!` to the actuator labels (docs/models.md 1), in the study's order, the order of
/// the plant file's actuator ports; `$prefix` is passed through first.
macro_rules! with_actuator_labels {
    ($m:ident, $prefix:literal) => {
        $m!(
            $prefix,
            "ACT_VB_L_-X-Y",
            "ACT_VB_H_-X-Y",
            "ACT_VB_L_-X+Y",
            "ACT_VB_H_-X+Y",
            "ACT_VB_L_+X",
            "ACT_VB_H_+X",
            "ACT_MP_L_+X",
            "ACT_MP_L_-X-Y",
            "ACT_MP_L_-X+Y",
            "ACT_MP_H_-X",
            "ACT_MP_H_+X-Y",
            "ACT_MP_H_+X+Y"
        )
    };
}
pub(crate) use with_actuator_labels;

macro_rules! labels {
    ($prefix:literal, $($label:literal),*) => {
        [$($label),*]
    };
}

/// The twelve actuators, in the study's order: each one's port is +1 on its coil and -1 on its
/// body along its axis.
pub const ACTUATOR_LABELS: [&str; 12] = with_actuator_labels!(labels, "");
/// The names of the six DoFs of a point, in the order of the FE node's DoFs (and of every
/// six-DoF motion and wrench).
pub const DOF_NAMES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];
/// The MPLAT plate centre in its six DoFs, where the IUT acts.
pub const TOP_PLATE_PORTS: [&str; 6] =
    ["top_plate.x", "top_plate.y", "top_plate.z", "top_plate.rx", "top_plate.ry", "top_plate.rz"];
/// The VIBISIO top-plate centre in six DoFs.
pub const VIBISIO_PORTS: [&str; 6] = ["vibisio.x", "vibisio.y", "vibisio.z", "vibisio.rx", "vibisio.ry", "vibisio.rz"];
/// The three seismometers hung from the VIBISIO, then the one on the base, in x, y, z.
pub const SEISMOMETER_PORTS: [&str; 12] = [
    "seismometer1.x",
    "seismometer1.y",
    "seismometer1.z",
    "seismometer2.x",
    "seismometer2.y",
    "seismometer2.z",
    "seismometer3.x",
    "seismometer3.y",
    "seismometer3.z",
    "seismometer4.x",
    "seismometer4.y",
    "seismometer4.z",
];
/// The interferometers: mirror (MPLAT) minus head (VIBISIO) along the beam.
pub const INTERFEROMETER_PORTS: [&str; 6] =
    ["interferometer1", "interferometer2", "interferometer3", "interferometer4", "interferometer5", "interferometer6"];

/// The ports of the condensed plant of the vertical axis (docs/models.md 2.8).
pub mod condensed {
    pub const MPLAT: &str = "mplat";
    pub const VIBISIO: &str = "vibisio";
    /// The VIBISIO actuator: its coil on the VIBISIO, its body on the ground.
    pub const ACTUATOR1: &str = "actuator1";
    /// The MPLAT actuator: its coil on the MPLAT, its body on the VIBISIO.
    pub const ACTUATOR2: &str = "actuator2";
}
