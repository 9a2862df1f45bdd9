//! cargo fuzz run plant_file: the reader on arbitrary bytes returns Ok or an error, never panics,
//! never allocates beyond its documented limits (see fuzz/README.md).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = mvms::structure::plant_data::PlantData::from_bytes(data);
});
