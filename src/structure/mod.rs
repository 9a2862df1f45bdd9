//! Structural dynamics: the 2DoF/3DoF equivalent model of the vertical axis, and the finite
//! elements of the full model.

pub mod assembly;
pub mod condensed;
pub mod craig_bampton;
pub mod elements;
pub mod eigen;
pub mod electromechanical;
pub mod equivalent;
pub mod modal;
pub mod plant;
pub mod reference;
pub mod reference_plant;

pub use equivalent::{Actuators, Damping, EquivalentModel, Excitation, StructureError};
