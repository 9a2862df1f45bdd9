//! File formats. So far: the linear controller file read by the `HinfController` FMU.

pub mod controller;
