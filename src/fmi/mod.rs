//! The FMI plumbing both standards share, and nothing else: one instance's state machine and
//! its call-legality table, logging by category, FMU state snapshots. Nothing here knows what
//! a model computes (it sees models only through `model::Model`, their variable tables and the
//! catalogue), nor which standard the importer speaks: [`crate::fmi2`] and [`crate::fmi3`]
//! are the thin layers that turn C calls of FMI 2.0 and FMI 3.0 into calls of an
//! [`instance::Instance`] (docs/fmi.md).

pub mod boundary;
pub mod instance;
pub mod logging;
pub mod phase;
pub mod snapshot;
