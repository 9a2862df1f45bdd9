//! Signals, for the models and for the campaigns alike: counter-based random sample streams
//! (the value of sample n depends on the seed and n alone, so any instant is reproducible) and
//! MATLAB-style transfer-function estimates. It knows neither FMI nor the MVMS.

pub mod estimate;
pub mod noise;
