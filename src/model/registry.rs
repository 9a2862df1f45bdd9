//! The registry of every FMU the crate exports. Adding an FMU means adding one line here and
//! one file under `src/models/`.

use super::{Model, ModelError, Resources, VariableTable};
use crate::models;

/// Everything the plumbing, the XML writer and the packager need to know about one FMU.
pub struct ModelSpec {
    /// The FMI model identifier: the FMU's file name and its binary's name.
    pub identifier: &'static str,
    pub description: &'static str,
    /// The variable table; a function so that each instance owns its copy.
    pub variables: fn() -> VariableTable,
    /// Creates a model instance; called by fmi2Instantiate with the FMU's resources folder.
    pub create: fn(Resources) -> Result<Box<dyn Model>, ModelError>,
    /// Stop time of the DefaultExperiment, s (the step is always 1e-4 s).
    pub default_stop_time: f64,
    /// Files under `data/` that the packager copies into the FMU's resources/ folder and that
    /// take part in the GUID.
    pub resource_files: &'static [&'static str],
}

static REGISTRY: &[ModelSpec] = &[
    models::mvms_2dof::SPEC,
    models::mvms_condensed_cb::SPEC,
    models::mvms_cb::SPEC,
    models::seismometer::SPEC,
    models::interferometer::SPEC,
    models::ground_noise::SPEC,
    models::iut_disturbance::SPEC,
    models::skyhook_feedback::SPEC,
    models::disturbance_feedforward::SPEC,
    models::hinf_controller::SPEC,
];

/// All registered models, in a fixed order.
pub fn registry() -> &'static [ModelSpec] {
    REGISTRY
}

pub fn find_by_identifier(identifier: &str) -> Option<&'static ModelSpec> {
    REGISTRY.iter().find(|m| m.identifier == identifier)
}

/// The model whose GUID is `guid`; this is how one shared library serves every FMU.
pub fn find_by_guid(guid: &str) -> Option<&'static ModelSpec> {
    REGISTRY
        .iter()
        .find(|m| crate::describe::guid(m).map(|g| g == guid).unwrap_or(false))
}
