//! One file per FMU of the catalogue (shared/spec/fmus.md). Each declares its variables and
//! wires the physics and numerics layers; none of them sees an FMI type.

pub mod mvms_2dof;
