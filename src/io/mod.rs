//! File formats: the linear controller file read by the `HinfController` FMU and the plant file
//! of `mvms hinf`.

pub mod controller;
pub mod plant;
