//! cargo fuzz run state_blob: an arbitrary blob given to fmi2DeSerializeFMUstate and
//! fmi2SetFMUstate is refused or restores an instance that holds finite values only.
#![no_main]

#[path = "common.rs"]
mod common;

use mvms::fmi2::exports::*;
use fmi2_schema::types::*;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let c = common::instantiate();
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    if fmi2DeSerializeFMUstate(c, data.as_ptr() as *const fmi2Byte, data.len(), &mut state) == fmi2OK {
        if fmi2SetFMUstate(c, state) == fmi2OK {
            common::assert_finite(c);
            let _ = fmi2DoStep(c, 0.0, 1e-3, 1);
            common::assert_finite(c);
        }
        fmi2FreeFMUstate(c, &mut state);
    }
    fmi2FreeInstance(c);
});
