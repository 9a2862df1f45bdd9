//! File formats: the linear controller file read by the `HinfController` FMU, the plant file of
//! `mvms hinf`, and the readers of structural matrices (Matrix Market, MATLAB MAT v5, Nastran OP4 and DMIG).

pub mod controller;
pub mod dmig;
pub mod dof_map;
pub mod geometry;
pub mod mat5;
pub mod matrix;
pub mod matrix_file;
pub mod matrix_market;
pub mod op4;
pub mod plant;
pub mod plant_data;
