//! Structural dynamics. So far: the 2DoF/3DoF equivalent model of the vertical axis.

pub mod equivalent;

pub use equivalent::{Actuators, Damping, EquivalentModel, Excitation, StructureError};
