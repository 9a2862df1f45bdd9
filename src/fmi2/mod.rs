#![allow(non_upper_case_globals)]
//! FMI 2.0 Co-Simulation plumbing, and nothing else: the C entry points, the instance state
//! machine, logging, FMU state snapshots, the resource URI, and the description of every model
//! (modelDescription.xml, the C header, the GUID). Nothing here knows what a model computes:
//! it sees models only through `model::Model`, their variable tables and the catalogue.

pub mod describe;
pub mod exports;
pub mod instance;
pub mod logging;
pub mod phase;
pub mod snapshot;
pub mod uri;
