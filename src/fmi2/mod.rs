#![allow(non_upper_case_globals)]
//! FMI 2.0 Co-Simulation: the C entry points, the resource URI and the description of every
//! model (modelDescription.xml, the C header, the GUID). The state machine, logging and
//! snapshots behind the entry points are the shared ones of [`crate::fmi`].

pub mod describe;
pub mod exports;
pub mod uri;
