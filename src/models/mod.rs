//! The catalogue: one file per FMU (docs/fmus.md), each declaring its variables and wiring the
//! physics and numerics layers, and the adapters they share. None of them sees an FMI type.
//!
//! Adding an FMU is one file here and its name in the `catalogue!` list below, which both
//! declares the module and lists its `SPEC`.

use crate::model::ModelSpec;

mod linear;
mod plant_family;
mod source;

/// Declares each model's module and the catalogue of their specs, in this order.
macro_rules! catalogue {
    ($($model:ident),+ $(,)?) => {
        $(pub mod $model;)+

        static CATALOGUE: &[ModelSpec] = &[$($model::SPEC),+];
    };
}

catalogue![
    mvms_2dof,
    mvms_condensed_cb,
    mvms_cb,
    seismometer,
    interferometer,
    ground_noise,
    iut_disturbance,
    skyhook_feedback,
    disturbance_feedforward,
    hinf_controller,
    seismometer_array,
    vibisio_controller,
    mplat_controller,
];

/// The geometry file of the Craig-Bampton plant (io/geometry.rs) under data/, which the six-DoF
/// controllers carry in their resources/.
pub const GEOMETRY_RESOURCE: &str = "mvms_cb.geometry.json";

/// Every FMU of this binary, in a fixed order.
pub fn catalogue() -> &'static [ModelSpec] {
    CATALOGUE
}

/// The FMU named `identifier`.
pub fn find_by_identifier(identifier: &str) -> Option<&'static ModelSpec> {
    CATALOGUE.iter().find(|m| m.identifier == identifier)
}
