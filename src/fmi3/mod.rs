#![allow(non_upper_case_globals, non_camel_case_types)]
//! FMI 3.0 Co-Simulation: the C entry points and the description of every model
//! (modelDescription.xml). The state machine, logging and snapshots behind the entry points are
//! the shared ones of [`crate::fmi`], the same that serve FMI 2.0; the variables are the same
//! tables under the same names and value references (docs/fmi.md, "FMI 3.0").

pub mod describe;
pub mod exports;
/// The C types, from the schema crate the master shares (one definition of the ABI).
pub use fmi3_schema::types;
