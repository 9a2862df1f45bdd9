#![allow(non_upper_case_globals)]
//! FMI 2.0 Co-Simulation plumbing, and nothing else: the C entry points, the instance state
//! machine, logging, FMU state snapshots and the resource URI. Nothing here knows what a
//! model computes.

pub mod exports;
pub mod instance;
pub mod snapshot;
pub mod types;
pub mod uri;
