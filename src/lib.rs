//! MVMS FMUs: the dynamic models and controllers of ESA's 6-DoF Micro Vibrations Measurement
//! System as FMI 2.0 and FMI 3.0 Co-Simulation FMUs.
//!
//! Layers, each depending only on those below it (ARCHITECTURE.md draws them and follows one
//! fmi2DoStep through them; docs/ holds the physics and the catalogue):
//! - [`fmi2`], [`fmi3`]: the C interface of each standard, its modelDescription.xml (and for
//!   FMI 2.0 the GUID, which FMI 3.0 uses as its instantiation token);
//! - [`fmi`]: what both standards share: the state machine, logging, snapshots;
//! - [`models`]: the catalogue, one file per FMU, and the adapters they share;
//! - [`model`]: the `Model` trait, the values of an instance and the variable declarations;
//! - [`io`]: file formats;
//! - [`control`], [`structure`]: the controllers and the plants;
//! - [`lti`], [`sparse`], [`validate`]: the numerics, free of FMI.

pub mod control;
pub mod fmi;
pub mod fmi2;
pub mod fmi3;
pub mod io;
pub mod lti;
pub mod model;
pub mod models;
pub mod packaging;
pub mod sensors;
pub mod sparse;
pub mod structure;
pub mod validate;

// Digests of the files under data/, computed by build.rs, so that the GUID of an FMU changes
// with the data it embeds.
include!(concat!(env!("OUT_DIR"), "/data_digests.rs"));

/// The digest build.rs computed for a file under data/.
pub fn data_digest(path: &str) -> Option<&'static str> {
    DATA_DIGESTS.iter().find(|(p, _)| *p == path).map(|(_, d)| *d)
}
