//! cargo fuzz run op4: the reader on arbitrary bytes returns Ok or an error, never panics,
//! never allocates beyond its documented limits (see fuzz/README.md).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = mvms::io::op4::parse(data, "f.op4");
});
