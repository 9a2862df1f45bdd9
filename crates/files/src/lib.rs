//! Files read and written safely, for every layer above: reads bounded by a size limit (a
//! hostile file cannot make a reader allocate what it claims), writes that land whole or not
//! at all, CSV fields, and the stable digest behind GUIDs, plant-file checks and campaign
//! seeds. It knows neither FMI nor the MVMS.

pub mod atomic;
pub mod bounded;
pub mod csv;
pub mod digest;

pub use atomic::write_atomically;
