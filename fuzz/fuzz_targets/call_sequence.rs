//! cargo fuzz run call_sequence: the bytes are read as a sequence of FMI calls with their
//! arguments (9 bytes a call: an opcode, then a value reference and an f64). No call panics
//! (a caught panic would return fmi2Fatal), every status is one of the standard's, and no
//! value read back is not finite.
#![no_main]

#[path = "common.rs"]
mod common;

use mvms::fmi2::exports::*;
use fmi2_schema::types::*;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let c = common::instantiate();
    let mut saved: fmi2FMUstate = std::ptr::null_mut();
    let mut time = 0.0;
    for call in data.chunks_exact(10) {
        let vr = u32::from(call[1]) % 48;
        let x = f64::from_le_bytes(call[2..10].try_into().unwrap());
        let status = match call[0] % 12 {
            0 => fmi2SetupExperiment(c, 0, 0.0, x, 0, 0.0),
            1 => fmi2EnterInitializationMode(c),
            2 => fmi2ExitInitializationMode(c),
            3 => fmi2SetReal(c, &vr, 1, &x),
            4 => fmi2SetInteger(c, &vr, 1, &(x as i32)),
            5 => {
                let mut value = 0.0;
                let status = fmi2GetReal(c, &vr, 1, &mut value);
                assert!(status != fmi2OK || value.is_finite(), "value reference {vr} reads {value}");
                status
            }
            6 => fmi2DoStep(c, x, 1e-3, 1),
            7 => {
                let status = fmi2DoStep(c, time, x, 1);
                if status == fmi2OK {
                    time += x;
                }
                status
            }
            8 => {
                if !saved.is_null() {
                    fmi2FreeFMUstate(c, &mut saved);
                }
                fmi2GetFMUstate(c, &mut saved)
            }
            9 if !saved.is_null() => fmi2SetFMUstate(c, saved),
            10 => {
                time = 0.0;
                fmi2Reset(c)
            }
            11 => fmi2Terminate(c),
            _ => fmi2OK,
        };
        assert!(
            [fmi2OK, fmi2Warning, fmi2Discard, fmi2Error].contains(&status),
            "opcode {} returned {status}",
            call[0] % 12
        );
    }
    if !saved.is_null() {
        fmi2FreeFMUstate(c, &mut saved);
    }
    common::assert_finite(c);
    fmi2FreeInstance(c);
});
