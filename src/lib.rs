//! MVMS FMUs: the dynamic models and controllers of ESA's 6-DoF Micro Vibrations Measurement
//! System as FMI 2.0 Co-Simulation FMUs.
//!
//! Layers, each depending only on those below it:
//! - [`fmi2`]: the C interface and state machine;
//! - [`describe`]: modelDescription.xml and the GUID;
//! - [`model`]: the `Model` trait, variable descriptors and the registry;
//! - [`models`]: one file per FMU;
//! - [`structure`], [`lti`]: the physics and the numerics, free of FMI.

pub mod control;
pub mod describe;
pub mod estimate;
pub mod fmi2;
pub mod io;
pub mod lti;
pub mod model;
pub mod models;
pub mod noise;
pub mod packaging;
pub mod plot;
pub mod sensors;
pub mod sparse;
pub mod structure;

// Digests of the files under data/, computed by build.rs, so that the GUID of an FMU changes
// with the data it embeds.
include!(concat!(env!("OUT_DIR"), "/data_digests.rs"));

/// The digest build.rs computed for a file under data/.
pub fn data_digest(path: &str) -> Option<&'static str> {
    DATA_DIGESTS.iter().find(|(p, _)| *p == path).map(|(_, d)| *d)
}
