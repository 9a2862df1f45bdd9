//! cargo fuzz run model_description: see master_inputs.rs for the properties checked.
#![no_main]

#[path = "master_inputs.rs"]
mod master_inputs;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        master_inputs::model_description(text);
    }
});
