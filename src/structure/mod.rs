//! Structural dynamics: the 2DoF/3DoF equivalent model of the vertical axis, and the finite
//! elements of the full model.

pub mod assembly;
pub mod condensed;
pub mod craig_bampton;
pub mod eigen;
pub mod electromechanical;
pub mod elements;
pub mod equivalent;
mod error;
pub mod geometry;
pub mod modal;
pub mod plant;
pub mod plant_data;
pub mod ports;
pub mod reference;
pub mod reference_plant;
pub mod wrench_estimate;

pub use equivalent::{Actuators, Damping, EquivalentModel, Excitation};
pub use error::StructureError;
