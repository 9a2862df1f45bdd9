//! cargo fuzz run dmig: the reader on arbitrary text returns Ok or an error, never panics,
//! never allocates beyond its documented limits (see fuzz/README.md).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = mvms::io::dmig::parse(text, "f.pch");
    }
});
