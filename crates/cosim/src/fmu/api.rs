//! The entry points the master calls, per standard, copied out of the loaded library through
//! the C types of `fmi2_schema::types` and `fmi3_schema::types` (the ones the FMUs export
//! with, so the exporter and the importer share one definition of each ABI); and the
//! callbacks the master hands the FMU (its logger, FMI 2.0's memory functions).

use std::ffi::{c_char, CStr};
use std::sync::Mutex;

use super::description::Standard;
use fmi2_schema::types::*;
use fmi3_schema::types::*;

/// The FMI 2.0 functions a co-simulation master calls.
pub(super) struct Fmi2Api {
    pub(super) instantiate: fmi2InstantiateTYPE,
    pub(super) free_instance: fmi2FreeInstanceTYPE,
    pub(super) setup_experiment: fmi2SetupExperimentTYPE,
    pub(super) enter_initialization_mode: fmi2EnterInitializationModeTYPE,
    pub(super) exit_initialization_mode: fmi2ExitInitializationModeTYPE,
    pub(super) terminate: fmi2TerminateTYPE,
    pub(super) get_real: fmi2GetRealTYPE,
    pub(super) get_integer: fmi2GetIntegerTYPE,
    pub(super) get_boolean: fmi2GetBooleanTYPE,
    pub(super) set_real: fmi2SetRealTYPE,
    pub(super) set_integer: fmi2SetIntegerTYPE,
    pub(super) set_boolean: fmi2SetBooleanTYPE,
    pub(super) do_step: fmi2DoStepTYPE,
}

/// The FMI 3.0 functions a co-simulation master calls. Enumerations are read and written
/// through the Int64 functions (FMI 3.0 section 2.2.6.2).
pub(super) struct Fmi3Api {
    pub(super) instantiate: fmi3InstantiateCoSimulationTYPE,
    pub(super) free_instance: fmi3FreeInstanceTYPE,
    pub(super) enter_initialization_mode: fmi3EnterInitializationModeTYPE,
    pub(super) exit_initialization_mode: fmi3ExitInitializationModeTYPE,
    pub(super) terminate: fmi3TerminateTYPE,
    pub(super) get_float64: fmi3GetFloat64TYPE,
    pub(super) get_int32: fmi3GetInt32TYPE,
    pub(super) get_int64: fmi3GetInt64TYPE,
    pub(super) get_boolean: fmi3GetBooleanTYPE,
    pub(super) set_float64: fmi3SetFloat64TYPE,
    pub(super) set_int32: fmi3SetInt32TYPE,
    pub(super) set_int64: fmi3SetInt64TYPE,
    pub(super) set_boolean: fmi3SetBooleanTYPE,
    pub(super) do_step: fmi3DoStepTYPE,
}

pub(super) enum Api {
    Fmi2(Fmi2Api),
    Fmi3(Fmi3Api),
}

/// The C names of what the master calls, for its messages: the standard's own.
pub(super) struct Names {
    pub(super) instantiate: &'static str,
    pub(super) enter_initialization_mode: &'static str,
    pub(super) exit_initialization_mode: &'static str,
    pub(super) get_real: &'static str,
    pub(super) get_integer: &'static str,
    pub(super) get_enumeration: &'static str,
    pub(super) get_boolean: &'static str,
    pub(super) set_real: &'static str,
    pub(super) set_integer: &'static str,
    pub(super) set_enumeration: &'static str,
    pub(super) set_boolean: &'static str,
    pub(super) do_step: &'static str,
}

pub(super) const FMI2_NAMES: Names = Names {
    instantiate: "fmi2Instantiate",
    enter_initialization_mode: "fmi2EnterInitializationMode",
    exit_initialization_mode: "fmi2ExitInitializationMode",
    get_real: "fmi2GetReal",
    get_integer: "fmi2GetInteger",
    get_enumeration: "fmi2GetInteger",
    get_boolean: "fmi2GetBoolean",
    set_real: "fmi2SetReal",
    set_integer: "fmi2SetInteger",
    set_enumeration: "fmi2SetInteger",
    set_boolean: "fmi2SetBoolean",
    do_step: "fmi2DoStep",
};

pub(super) const FMI3_NAMES: Names = Names {
    instantiate: "fmi3InstantiateCoSimulation",
    enter_initialization_mode: "fmi3EnterInitializationMode",
    exit_initialization_mode: "fmi3ExitInitializationMode",
    get_real: "fmi3GetFloat64",
    get_integer: "fmi3GetInt32",
    get_enumeration: "fmi3GetInt64",
    get_boolean: "fmi3GetBoolean",
    set_real: "fmi3SetFloat64",
    set_integer: "fmi3SetInt32",
    set_enumeration: "fmi3SetInt64",
    set_boolean: "fmi3SetBoolean",
    do_step: "fmi3DoStep",
};

impl Api {
    /// The functions of `standard`, from `library`; `missing` words the error for a function
    /// the binary does not export.
    pub(super) fn load(
        library: &libloading::Library,
        standard: Standard,
        missing: impl Fn(&str) -> String,
    ) -> Result<Api, String> {
        macro_rules! symbol {
            ($name:literal) => {
                // SAFETY: the symbol's type is the one the standard's fmi*FunctionTypes.h gives it.
                *unsafe { library.get(concat!($name, "\0").as_bytes()) }.map_err(|_| missing($name))?
            };
        }
        Ok(match standard {
            Standard::Fmi2 => Api::Fmi2(Fmi2Api {
                instantiate: symbol!("fmi2Instantiate"),
                free_instance: symbol!("fmi2FreeInstance"),
                setup_experiment: symbol!("fmi2SetupExperiment"),
                enter_initialization_mode: symbol!("fmi2EnterInitializationMode"),
                exit_initialization_mode: symbol!("fmi2ExitInitializationMode"),
                terminate: symbol!("fmi2Terminate"),
                get_real: symbol!("fmi2GetReal"),
                get_integer: symbol!("fmi2GetInteger"),
                get_boolean: symbol!("fmi2GetBoolean"),
                set_real: symbol!("fmi2SetReal"),
                set_integer: symbol!("fmi2SetInteger"),
                set_boolean: symbol!("fmi2SetBoolean"),
                do_step: symbol!("fmi2DoStep"),
            }),
            Standard::Fmi3 => Api::Fmi3(Fmi3Api {
                instantiate: symbol!("fmi3InstantiateCoSimulation"),
                free_instance: symbol!("fmi3FreeInstance"),
                enter_initialization_mode: symbol!("fmi3EnterInitializationMode"),
                exit_initialization_mode: symbol!("fmi3ExitInitializationMode"),
                terminate: symbol!("fmi3Terminate"),
                get_float64: symbol!("fmi3GetFloat64"),
                get_int32: symbol!("fmi3GetInt32"),
                get_int64: symbol!("fmi3GetInt64"),
                get_boolean: symbol!("fmi3GetBoolean"),
                set_float64: symbol!("fmi3SetFloat64"),
                set_int32: symbol!("fmi3SetInt32"),
                set_int64: symbol!("fmi3SetInt64"),
                set_boolean: symbol!("fmi3SetBoolean"),
                do_step: symbol!("fmi3DoStep"),
            }),
        })
    }

    pub(super) fn names(&self) -> &'static Names {
        match self {
            Api::Fmi2(_) => &FMI2_NAMES,
            Api::Fmi3(_) => &FMI3_NAMES,
        }
    }
}

/// Where an instance's log messages go: standard error with the component's name, and the last
/// warning or error kept for the report of a failure.
pub struct LogSink {
    pub component: String,
    pub last_message: Mutex<Option<String>>,
    pub quiet: bool,
}

impl LogSink {
    /// One message, `status` in the numbering both standards share (OK = 0 ... Fatal = 4).
    fn log(&self, status: u32, category: String, message: String) {
        let level = match status {
            0 => "ok",
            1 => "warning",
            2 => "discard",
            3 => "error",
            4 => "fatal",
            _ => "pending",
        };
        if status != 0 {
            if let Ok(mut last) = self.last_message.lock() {
                *last = Some(message.clone());
            }
        }
        if !self.quiet || status >= 1 {
            eprintln!("[{}] {level} {category}: {message}", self.component);
        }
    }
}

/// A C string the FMU passed, or "" for null; `percent` undoes FMI 2.0's doubled '%'.
///
/// # Safety
/// `s` is null or a NUL-terminated string valid for the call.
unsafe fn text(s: *const c_char, percent: bool) -> String {
    if s.is_null() {
        return String::new();
    }
    let text = unsafe { CStr::from_ptr(s) }.to_string_lossy();
    if percent {
        text.replace("%%", "%")
    } else {
        text.into_owned()
    }
}

/// The FMI 2.0 logger. C declares it variadic; a Rust function cannot be, so this one takes the
/// five named arguments only and is called through the variadic pointer type (see
/// [`fmi2_logger`]). On the C calling conventions of the supported platforms the named arguments
/// are passed alike either way; the message is printed as the FMU formatted it (the project's
/// FMUs double every '%', so their messages need no expansion; a third-party FMU's '%'
/// directives are shown unexpanded).
unsafe extern "C" fn log_fmi2(
    environment: fmi2ComponentEnvironment,
    _instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the environment is the LogSink this module passed at instantiation, alive until
    // after fmi2FreeInstance; the strings are C strings or null.
    let sink = unsafe { &*(environment as *const LogSink) };
    sink.log(status, unsafe { text(category, true) }, unsafe { text(message, true) });
}

/// The FMI 3.0 logger: not variadic, the message plain text.
pub(super) unsafe extern "C" fn log_fmi3(
    environment: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: as in `log_fmi2`, until after fmi3FreeInstance.
    let sink = unsafe { &*(environment as *const LogSink) };
    sink.log(status, unsafe { text(category, false) }, unsafe { text(message, false) });
}

/// [`log_fmi2`] as the variadic pointer type of fmi2CallbackFunctions.
pub(super) fn fmi2_logger() -> fmi2CallbackLogger {
    // SAFETY: transmuting between two function pointer types whose named arguments agree;
    // see `log_fmi2`.
    Some(unsafe {
        std::mem::transmute::<
            unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String),
            unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
        >(log_fmi2)
    })
}

pub(super) unsafe extern "C" fn allocate(count: usize, size: usize) -> *mut std::ffi::c_void {
    // SAFETY: calloc's contract, which fmi2CallbackAllocateMemory mirrors.
    unsafe { libc_calloc(count, size) }
}

pub(super) unsafe extern "C" fn free(object: *mut std::ffi::c_void) {
    unsafe { libc_free(object) }
}

extern "C" {
    #[link_name = "calloc"]
    fn libc_calloc(count: usize, size: usize) -> *mut std::ffi::c_void;
    #[link_name = "free"]
    fn libc_free(object: *mut std::ffi::c_void);
}
