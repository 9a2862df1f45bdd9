//! One file per FMU of the catalogue (shared/spec/fmus.md). Each declares its variables and
//! wires the physics and numerics layers; none of them sees an FMI type.

pub mod disturbance_feedforward;
pub mod ground_noise;
pub mod hinf_controller;
pub mod interferometer;
pub mod iut_disturbance;
mod linear;
mod source;
mod structural;
pub mod mvms_2dof;
pub mod mvms_cb;
pub mod mvms_condensed_cb;
pub mod seismometer;
pub mod skyhook_feedback;
