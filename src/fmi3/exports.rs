//! The extern "C" entry points of FMI 3.0 (Co-Simulation; the Model Exchange and Scheduled
//! Execution functions exist and refuse, so that every symbol of fmi3Functions.h resolves).
//! Each is thin: it turns FMI 3.0's C types into the shared boundary's
//! ([`crate::fmi::boundary`]: panics caught, checked slices, refusals logged) and dispatches to
//! the shared [`Instance`], the same one that serves FMI 2.0.
//!
//! What FMI 3.0 adds over FMI 2.0 and how it maps (docs/fmi.md, "FMI 3.0"):
//! - the experiment comes with fmi3EnterInitializationMode, not with a call of its own;
//! - every variable is a scalar, so a getter's or setter's nValues must equal its number of
//!   value references;
//! - a choice among items is an Enumeration, read and written with fmi3GetInt64/fmi3SetInt64;
//!   the Integers are Int32, the Reals Float64; no model has a variable of the other types,
//!   whose accessors refuse every value reference;
//! - fmi3DoStep never ends early and never asks for event handling: the models have no events.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::not_unsafe_ptr_arg_deref, clippy::too_many_arguments)]

use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use super::describe::time_reference;
use super::types::*;
use crate::fmi::boundary::{self, nonnull_out, slice, slice_mut, string};
use crate::fmi::instance::{is_boolean, is_real, Instance};
use crate::fmi::logging::{to_c_string, LogSink, Logger};
use crate::fmi::phase::{CallResult, FunctionNames, Refusal, Status};
use crate::model::Kind;

/// The C names the shared instance words its messages with.
pub static NAMES: FunctionNames = FunctionNames {
    instantiate: "fmi3InstantiateCoSimulation",
    setup_experiment: "fmi3EnterInitializationMode",
    enter_initialization_mode: "fmi3EnterInitializationMode",
    exit_initialization_mode: "fmi3ExitInitializationMode",
    terminate: "fmi3Terminate",
    reset: "fmi3Reset",
    do_step: "fmi3DoStep",
    get_state: "fmi3GetFMUState",
    set_state: "fmi3SetFMUState",
};

/// fmi3Status of a shared status: the numbers are the same.
fn status(status: Status) -> fmi3Status {
    status.code() as fmi3Status
}

/// Runs `body` on the instance behind `c` (see [`boundary::call`]).
fn call(c: fmi3Instance, function: &'static str, body: impl FnOnce(&mut Instance) -> CallResult) -> fmi3Status {
    status(boundary::call(c, function, body))
}

/// A refusal of a function this FMU has no use for.
fn unsupported(c: fmi3Instance, function: &'static str, reason: &str) -> fmi3Status {
    status(boundary::unsupported(c, function, reason))
}

/// FMI 3.0's logger callback: a finished message (no printf format), no instance name.
struct Fmi3Log {
    callback: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
}

impl LogSink for Fmi3Log {
    fn emit(&self, level: Status, category: &str, message: &str) {
        let Some(callback) = self.callback else { return };
        let message = to_c_string(message);
        let category = to_c_string(category);
        // SAFETY: the importer gave this callback for exactly this use; the strings outlive
        // the call.
        unsafe { callback(self.environment, status(level), category.as_ptr(), message.as_ptr()) }
    }
}

fn fmi3_logger(callback: fmi3LogMessageCallback, environment: fmi3InstanceEnvironment, logging_on: bool) -> Logger {
    Logger::new(Box::new(Fmi3Log { callback, environment }), logging_on)
}

/// The kinds each typed accessor reads and writes.
fn is_int32(kind: &Kind) -> bool {
    matches!(kind, Kind::Integer)
}
fn is_enumeration(kind: &Kind) -> bool {
    matches!(kind, Kind::Enumeration(_))
}
/// The kinds of the accessors no model has a variable for.
fn none(_: &Kind) -> bool {
    false
}

/// The independent variable is the master's to advance, never set.
fn refuse_time(inst: &Instance, vrs: &[fmi3ValueReference]) -> Result<(), Refusal> {
    let time = time_reference(inst.variable_count());
    if vrs.contains(&time) {
        return Err(Refusal::error(format!(
            "fmi3SetFloat64: value reference {time} is time, the independent variable, which cannot be set"
        )));
    }
    Ok(())
}

/// Every variable is a scalar: one value per value reference.
fn scalars(function: &str, n_value_references: usize, n_values: usize) -> Result<(), Refusal> {
    if n_values == n_value_references {
        Ok(())
    } else {
        Err(Refusal::error(format!(
            "{function}: nValues = {n_values} for {n_value_references} value references; every variable of this FMU is a scalar"
        )))
    }
}

// ---------------------------------------------------------------------------------------
// Inquiry and life cycle
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    const F: &str = "fmi3SetDebugLogging";
    call(instance, F, |inst| {
        // SAFETY: the importer passes nCategories strings.
        let names = unsafe { boundary::strings(categories, nCategories, F, "categories")? };
        inst.logger.configure(F, loggingOn, &names)?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    // The FMU never returns early, which an importer that allows it accepts.
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let logger = fmi3_logger(logMessage, instanceEnvironment, loggingOn);
        let refuse = |message: String| {
            logger.log(Status::Error, "logStatusError", &format!("{F}: {message}"));
            None
        };
        // SAFETY: C strings or NULL.
        let name = unsafe { string(instanceName) }.unwrap_or_default();
        if name.is_empty() {
            return refuse("the instance name is NULL or empty".into());
        }
        // After fmi3ExitInitializationMode an importer that uses event mode expects Event
        // Mode, which this FMU (hasEventMode=false) does not have: refused here, where the
        // reason is plain, rather than at the first call of event mode.
        if eventModeUsed {
            return refuse("event mode requested (eventModeUsed); this FMU has none (hasEventMode=false)".into());
        }
        if nRequiredIntermediateVariables > 0 {
            return refuse(format!(
                "{nRequiredIntermediateVariables} intermediate variables requested; this FMU provides no intermediate update (providesIntermediateUpdate=false)"
            ));
        }
        let Some(token) = (unsafe { string(instantiationToken) }) else {
            return refuse("the instantiation token is NULL".into());
        };
        let Some(spec) = crate::fmi2::describe::find_by_guid(&token) else {
            return refuse(format!(
                "instantiation token {token} is not that of any model in this binary: the modelDescription.xml and the binary do not belong together"
            ));
        };
        // FMI 3.0 passes the resources folder as a native path, not as a URI.
        let resources = unsafe { string(resourcePath) }.filter(|path| !path.is_empty()).map(PathBuf::from);
        match Instance::new(spec, token, resources, logger, &NAMES) {
            Ok(inst) => {
                inst.logger.log(Status::Ok, "logEvents", &format!("instantiated {}", spec.identifier));
                Some(boundary::hand_out_instance(inst))
            }
            Err(refusal) => {
                // The logger moved into the failed instance; report through a fresh one.
                fmi3_logger(logMessage, instanceEnvironment, true).log(
                    Status::Error,
                    "logStatusError",
                    &refusal.message,
                );
                None
            }
        }
    }));
    outcome.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// The instantiation of an interface type this FMU does not implement: NULL, with the reason.
fn not_this_interface(
    function: &str,
    environment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    interface: &str,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        fmi3_logger(logMessage, environment, true).log(
            Status::Error,
            "logStatusError",
            &format!("{function}: {interface} is not supported, this is a Co-Simulation FMU"),
        )
    }));
    std::ptr::null_mut()
}

#[no_mangle]
pub extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    not_this_interface("fmi3InstantiateModelExchange", instanceEnvironment, logMessage, "Model Exchange")
}

#[no_mangle]
pub extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    not_this_interface("fmi3InstantiateScheduledExecution", instanceEnvironment, logMessage, "Scheduled Execution")
}

#[no_mangle]
pub extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    boundary::free_instance(instance)
}

#[no_mangle]
pub extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    call(instance, "fmi3EnterInitializationMode", |inst| {
        // FMI 2.0's two calls in one: both are legal in the same phase only, and the
        // experiment is checked before the phase changes.
        inst.setup_experiment(startTime, stopTimeDefined.then_some(stopTime))?;
        inst.enter_initialization_mode()
    })
}

#[no_mangle]
pub extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    call(instance, "fmi3ExitInitializationMode", |inst| inst.exit_initialization_mode())
}

#[no_mangle]
pub extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    call(instance, "fmi3Terminate", |inst| inst.terminate())
}

#[no_mangle]
pub extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    call(instance, "fmi3Reset", |inst| inst.reset())
}

#[no_mangle]
pub extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(instance, "fmi3EnterEventMode", "the models have no events (hasEventMode=false)")
}

#[no_mangle]
pub extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(instance, "fmi3EnterConfigurationMode", "the models have no structural parameters")
}

#[no_mangle]
pub extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(instance, "fmi3ExitConfigurationMode", "the models have no structural parameters")
}

// ---------------------------------------------------------------------------------------
// Getting and setting values
// ---------------------------------------------------------------------------------------

/// A getter of the type `$ty`, for the kinds `$kinds`, converting the held f64 with `$convert`.
macro_rules! getter {
    ($name:ident, $ty:ty, $kinds:expr, $convert:expr) => {
        #[no_mangle]
        pub extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *mut $ty,
            nValues: usize,
        ) -> fmi3Status {
            const F: &str = stringify!($name);
            call(instance, F, |inst| {
                scalars(F, nValueReferences, nValues)?;
                // SAFETY: the importer passes nValueReferences and nValues elements.
                let (vrs, out) = unsafe {
                    (
                        slice(valueReferences, nValueReferences, F, "valueReferences")?,
                        slice_mut(values, nValues, F, "values")?,
                    )
                };
                inst.get(F, vrs, out, $kinds, $convert)
            })
        }
    };
}

/// A setter of the type `$ty`, for the kinds `$kinds`, the value widened to f64 by `$convert`.
macro_rules! setter {
    ($name:ident, $ty:ty, $kinds:expr, $convert:expr) => {
        #[no_mangle]
        pub extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *const $ty,
            nValues: usize,
        ) -> fmi3Status {
            const F: &str = stringify!($name);
            call(instance, F, |inst| {
                scalars(F, nValueReferences, nValues)?;
                // SAFETY: the importer passes nValueReferences and nValues elements.
                let (vrs, values) = unsafe {
                    (
                        slice(valueReferences, nValueReferences, F, "valueReferences")?,
                        slice(values, nValues, F, "values")?,
                    )
                };
                let widened: Vec<f64> = values.iter().map($convert).collect();
                inst.set(F, vrs, &widened, $kinds)
            })
        }
    };
}

/// fmi3GetFloat64: the models' Reals, and the independent variable `time`, which FMI 3.0
/// declares and the shared instance does not hold (docs/fmi.md, "FMI 3.0").
#[no_mangle]
pub extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetFloat64";
    call(instance, F, |inst| {
        scalars(F, nValueReferences, nValues)?;
        // SAFETY: the importer passes nValueReferences and nValues elements.
        let (vrs, out) = unsafe {
            (slice(valueReferences, nValueReferences, F, "valueReferences")?, slice_mut(values, nValues, F, "values")?)
        };
        let time = time_reference(inst.variable_count());
        if !vrs.contains(&time) {
            return inst.get(F, vrs, out, is_real, |x| x);
        }
        // Read the others first (which also checks the phase), then put the time in its slots.
        let others: Vec<fmi3ValueReference> = vrs.iter().copied().filter(|&vr| vr != time).collect();
        let mut read = vec![0.0; others.len()];
        inst.get(F, &others, &mut read, is_real, |x| x)?;
        let mut read = read.into_iter();
        for (slot, &vr) in out.iter_mut().zip(vrs) {
            *slot = if vr == time { inst.time() } else { read.next().unwrap_or(f64::NAN) };
        }
        Ok(Status::Ok)
    })
}
getter!(fmi3GetInt32, fmi3Int32, is_int32, |x| x as fmi3Int32);
getter!(fmi3GetInt64, fmi3Int64, is_enumeration, |x| x as fmi3Int64);
getter!(fmi3GetBoolean, fmi3Boolean, is_boolean, |x| x != 0.0);
getter!(fmi3GetFloat32, fmi3Float32, none, |x| x as f32);
getter!(fmi3GetInt8, fmi3Int8, none, |x| x as i8);
getter!(fmi3GetUInt8, fmi3UInt8, none, |x| x as u8);
getter!(fmi3GetInt16, fmi3Int16, none, |x| x as i16);
getter!(fmi3GetUInt16, fmi3UInt16, none, |x| x as u16);
getter!(fmi3GetUInt32, fmi3UInt32, none, |x| x as u32);
getter!(fmi3GetUInt64, fmi3UInt64, none, |x| x as u64);
getter!(fmi3GetString, fmi3String, none, |_| std::ptr::null());

/// fmi3SetFloat64: the values go to the instance as they are (a master sets inputs every step,
/// so no copy), after the independent variable `time` is refused.
#[no_mangle]
pub extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetFloat64";
    call(instance, F, |inst| {
        scalars(F, nValueReferences, nValues)?;
        // SAFETY: the importer passes nValueReferences and nValues elements.
        let (vrs, values) = unsafe {
            (slice(valueReferences, nValueReferences, F, "valueReferences")?, slice(values, nValues, F, "values")?)
        };
        refuse_time(inst, vrs)?;
        inst.set(F, vrs, values, is_real)
    })
}
setter!(fmi3SetInt32, fmi3Int32, is_int32, |&x| f64::from(x));
// An enumeration's values are small; one that is not an item is refused by the variable's check.
setter!(fmi3SetInt64, fmi3Int64, is_enumeration, |&x| x as f64);

/// fmi3SetBoolean: the values are read as bytes, any byte but 0 being true, because a byte other
/// than 0 or 1 in a Rust `bool` is undefined behaviour, and a foreign caller may pass one.
#[no_mangle]
pub extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetBoolean";
    call(instance, F, |inst| {
        scalars(F, nValueReferences, nValues)?;
        // SAFETY: the importer passes nValueReferences and nValues elements; a bool is one byte.
        let (vrs, bytes) = unsafe {
            (
                slice(valueReferences, nValueReferences, F, "valueReferences")?,
                slice(values as *const u8, nValues, F, "values")?,
            )
        };
        let widened: Vec<f64> = bytes.iter().map(|&b| if b != 0 { 1.0 } else { 0.0 }).collect();
        inst.set(F, vrs, &widened, is_boolean)
    })
}
setter!(fmi3SetFloat32, fmi3Float32, none, |&x| f64::from(x));
setter!(fmi3SetInt8, fmi3Int8, none, |&x| f64::from(x));
setter!(fmi3SetUInt8, fmi3UInt8, none, |&x| f64::from(x));
setter!(fmi3SetInt16, fmi3Int16, none, |&x| f64::from(x));
setter!(fmi3SetUInt16, fmi3UInt16, none, |&x| f64::from(x));
setter!(fmi3SetUInt32, fmi3UInt32, none, |&x| f64::from(x));
setter!(fmi3SetUInt64, fmi3UInt64, none, |&x| x as f64);
setter!(fmi3SetString, fmi3String, none, |_| 0.0);

#[no_mangle]
pub extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetBinary";
    call(instance, F, |inst| {
        scalars(F, nValueReferences, nValues)?;
        // SAFETY: the importer passes nValueReferences and nValues elements.
        let (vrs, out) = unsafe {
            (slice(valueReferences, nValueReferences, F, "valueReferences")?, slice_mut(values, nValues, F, "values")?)
        };
        inst.get(F, vrs, out, none, |_| std::ptr::null())
    })
}

#[no_mangle]
pub extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    _values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetBinary";
    call(instance, F, |inst| {
        scalars(F, nValueReferences, nValues)?;
        // SAFETY: the importer passes nValueReferences elements.
        let vrs = unsafe { slice(valueReferences, nValueReferences, F, "valueReferences")? };
        inst.set(F, vrs, &vec![0.0; vrs.len()], none)
    })
}

#[no_mangle]
pub extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Clock,
) -> fmi3Status {
    const F: &str = "fmi3GetClock";
    call(instance, F, |inst| {
        // SAFETY: the importer passes nValueReferences elements behind each pointer.
        let (vrs, out) = unsafe {
            (
                slice(valueReferences, nValueReferences, F, "valueReferences")?,
                slice_mut(values, nValueReferences, F, "values")?,
            )
        };
        inst.get(F, vrs, out, none, |_| false)
    })
}

#[no_mangle]
pub extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    const F: &str = "fmi3SetClock";
    call(instance, F, |inst| {
        // SAFETY: the importer passes nValueReferences elements.
        let vrs = unsafe { slice(valueReferences, nValueReferences, F, "valueReferences")? };
        inst.set(F, vrs, &vec![0.0; vrs.len()], none)
    })
}

#[no_mangle]
pub extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    _valueReference: fmi3ValueReference,
    _nDependencies: *mut usize,
) -> fmi3Status {
    unsupported(
        instance,
        "fmi3GetNumberOfVariableDependencies",
        "not provided; the dependencies are those of modelDescription.xml's ModelStructure",
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    _dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut usize,
    _dependencyKinds: *mut fmi3DependencyKind,
    _nDependencies: usize,
) -> fmi3Status {
    unsupported(
        instance,
        "fmi3GetVariableDependencies",
        "not provided; the dependencies are those of modelDescription.xml's ModelStructure",
    )
}

// ---------------------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi3GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    const F: &str = "fmi3GetFMUState";
    call(instance, F, |inst| boundary::get_state(inst, F, FMUState))
}

#[no_mangle]
pub extern "C" fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
    const F: &str = "fmi3SetFMUState";
    call(instance, F, |inst| boundary::set_state(inst, F, FMUState))
}

#[no_mangle]
pub extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    const F: &str = "fmi3FreeFMUState";
    call(instance, F, |_| boundary::free_state(F, FMUState))
}

#[no_mangle]
pub extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    const F: &str = "fmi3SerializedFMUStateSize";
    call(instance, F, |_| boundary::serialized_size(F, FMUState, size))
}

#[no_mangle]
pub extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    const F: &str = "fmi3SerializeFMUState";
    call(instance, F, |_| boundary::serialize_state(F, FMUState, serializedState, size))
}

#[no_mangle]
pub extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3DeserializeFMUState";
    call(instance, F, |inst| boundary::deserialize_state(inst, F, serializedState, size, FMUState))
}

// ---------------------------------------------------------------------------------------
// Derivatives, clocks and discrete states: not provided
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetDirectionalDerivative", "not provided (providesDirectionalDerivatives=false)")
}

#[no_mangle]
pub extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetAdjointDerivative", "not provided (providesAdjointDerivatives=false)")
}

/// The clock functions: the models have no clocks.
macro_rules! no_clocks {
    ($name:ident ( $($arg:ident : $ty:ty),* )) => {
        #[no_mangle]
        pub extern "C" fn $name(instance: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
            let _ = ($($arg),*);
            unsupported(instance, stringify!($name), "the models have no clocks")
        }
    };
}

no_clocks!(fmi3GetIntervalDecimal(
    vrs: *const fmi3ValueReference,
    n: usize,
    intervals: *mut fmi3Float64,
    qualifiers: *mut fmi3IntervalQualifier
));
no_clocks!(fmi3GetIntervalFraction(
    vrs: *const fmi3ValueReference,
    n: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
    qualifiers: *mut fmi3IntervalQualifier
));
no_clocks!(fmi3GetShiftDecimal(vrs: *const fmi3ValueReference, n: usize, shifts: *mut fmi3Float64));
no_clocks!(fmi3GetShiftFraction(
    vrs: *const fmi3ValueReference,
    n: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64
));
no_clocks!(fmi3SetIntervalDecimal(vrs: *const fmi3ValueReference, n: usize, intervals: *const fmi3Float64));
no_clocks!(fmi3SetIntervalFraction(
    vrs: *const fmi3ValueReference,
    n: usize,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64
));
no_clocks!(fmi3SetShiftDecimal(vrs: *const fmi3ValueReference, n: usize, shifts: *const fmi3Float64));
no_clocks!(fmi3SetShiftFraction(
    vrs: *const fmi3ValueReference,
    n: usize,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64
));
no_clocks!(fmi3ActivateModelPartition(clock: fmi3ValueReference, time: fmi3Float64));

#[no_mangle]
pub extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    unsupported(instance, "fmi3EvaluateDiscreteStates", "not provided (providesEvaluateDiscreteStates=false)")
}

#[no_mangle]
pub extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    _discreteStatesNeedUpdate: *mut fmi3Boolean,
    _terminateSimulation: *mut fmi3Boolean,
    _nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    _valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    _nextEventTimeDefined: *mut fmi3Boolean,
    _nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    unsupported(instance, "fmi3UpdateDiscreteStates", "the models have no events (hasEventMode=false)")
}

// ---------------------------------------------------------------------------------------
// Co-Simulation
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(
        instance,
        "fmi3EnterStepMode",
        "there is no event mode to leave (hasEventMode=false); fmi3ExitInitializationMode enters Step Mode",
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _nValues: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetOutputDerivatives", "not provided (maxOutputDerivativeOrder=0)")
}

#[no_mangle]
pub extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    call(instance, F, |inst| {
        let event_handling_needed = nonnull_out(eventHandlingNeeded, F, "eventHandlingNeeded")?;
        let terminate_simulation = nonnull_out(terminateSimulation, F, "terminateSimulation")?;
        let early_return = nonnull_out(earlyReturn, F, "earlyReturn")?;
        let last_successful_time = nonnull_out(lastSuccessfulTime, F, "lastSuccessfulTime")?;
        // No events, no early return; a step that fails leaves the instance at its start, which
        // is then the last successful time.
        *event_handling_needed = false;
        *terminate_simulation = false;
        *early_return = false;
        let outcome = inst.do_step(currentCommunicationPoint, communicationStepSize);
        *last_successful_time = inst.time();
        outcome
    })
}

// ---------------------------------------------------------------------------------------
// Model Exchange: not supported; present so that every fmi3 symbol resolves.
// ---------------------------------------------------------------------------------------

/// A Model Exchange function: this is a Co-Simulation FMU.
macro_rules! model_exchange {
    ($name:ident ( $($arg:ident : $ty:ty),* )) => {
        #[no_mangle]
        pub extern "C" fn $name(instance: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
            let _ = ($($arg),*);
            unsupported(instance, stringify!($name), "Model Exchange is not supported, this is a Co-Simulation FMU")
        }
    };
}

model_exchange!(fmi3EnterContinuousTimeMode());
model_exchange!(fmi3CompletedIntegratorStep(
    no_set_state_prior: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean
));
model_exchange!(fmi3SetTime(time: fmi3Float64));
model_exchange!(fmi3SetContinuousStates(states: *const fmi3Float64, n: usize));
model_exchange!(fmi3GetContinuousStateDerivatives(derivatives: *mut fmi3Float64, n: usize));
model_exchange!(fmi3GetEventIndicators(indicators: *mut fmi3Float64, n: usize));
model_exchange!(fmi3GetContinuousStates(states: *mut fmi3Float64, n: usize));
model_exchange!(fmi3GetNominalsOfContinuousStates(nominals: *mut fmi3Float64, n: usize));
model_exchange!(fmi3GetNumberOfEventIndicators(n: *mut usize));
model_exchange!(fmi3GetNumberOfContinuousStates(n: *mut usize));

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;
    use std::sync::Mutex;

    type Log = Mutex<Vec<(fmi3Status, String)>>;

    unsafe extern "C" fn record(env: fmi3InstanceEnvironment, status: fmi3Status, _: fmi3String, message: fmi3String) {
        let log = &*(env as *const Log);
        log.lock().unwrap().push((status, CStr::from_ptr(message).to_string_lossy().into_owned()));
    }

    fn instantiate(log: &Log, name: &CStr, intermediate: usize) -> fmi3Instance {
        instantiate_with(log, name, intermediate, false)
    }

    fn instantiate_with(log: &Log, name: &CStr, intermediate: usize, event_mode: bool) -> fmi3Instance {
        let spec = crate::models::find_by_identifier("Mvms2Dof").unwrap();
        let token = std::ffi::CString::new(crate::fmi2::describe::guid(spec).unwrap()).unwrap();
        let required = [0u32; 2];
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            event_mode,
            false,
            required.as_ptr(),
            intermediate,
            log as *const _ as fmi3InstanceEnvironment,
            Some(record),
            None,
        )
    }

    #[test]
    fn a_panic_becomes_fmi3_fatal_and_the_instance_refuses_further_calls() {
        let log: Log = Mutex::new(Vec::new());
        let c = instantiate(&log, c"unit", 0);
        assert!(!c.is_null());
        assert_eq!(call(c, "fmi3DoStep", |_| panic!("deliberate")), fmi3Fatal);
        assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), fmi3Error);
        let messages = log.lock().unwrap().clone();
        assert_eq!(messages[0].0, fmi3Fatal);
        assert!(messages[0].1.contains("deliberate"), "{messages:?}");
        assert!(messages[1].1.contains("internal error earlier"), "{messages:?}");
        fmi3FreeInstance(c);
    }

    #[test]
    fn scalars_only_and_the_flags_of_a_step() {
        let log: Log = Mutex::new(Vec::new());
        let c = instantiate(&log, c"unit", 0);
        let vr = [0u32];
        let mut value = [0.0f64; 2];
        assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), fmi3OK);
        assert_eq!(fmi3GetFloat64(c, vr.as_ptr(), 1, value.as_mut_ptr(), 2), fmi3Error);
        assert!(log.lock().unwrap().last().unwrap().1.contains("nValues = 2 for 1"));
        assert_eq!(fmi3ExitInitializationMode(c), fmi3OK);
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, -1.0);
        assert_eq!(fmi3DoStep(c, 0.0, 1e-3, false, &mut event, &mut terminate, &mut early, &mut last), fmi3OK);
        assert_eq!((event, terminate, early, last), (false, false, false, 1e-3));
        // Out of sequence: refused, and the last successful time is where the instance is.
        assert_eq!(fmi3DoStep(c, 5.0, 1e-3, false, &mut event, &mut terminate, &mut early, &mut last), fmi3Error);
        assert_eq!(last, 1e-3);
        assert!(log.lock().unwrap().last().unwrap().1.starts_with("fmi3DoStep: communication point 5"));
        fmi3FreeInstance(c);
    }

    #[test]
    fn intermediate_variables_event_mode_other_interfaces_and_bad_names_give_null() {
        let log: Log = Mutex::new(Vec::new());
        assert!(instantiate(&log, c"x", 1).is_null());
        assert!(instantiate(&log, c"", 0).is_null());
        assert!(instantiate_with(&log, c"x", 0, true).is_null());
        let env = &log as *const _ as fmi3InstanceEnvironment;
        let null = std::ptr::null();
        assert!(fmi3InstantiateModelExchange(null, null, null, false, false, env, Some(record)).is_null());
        let messages = log.lock().unwrap().clone();
        assert_eq!(messages.len(), 4, "{messages:?}");
        assert!(messages[0].1.contains("intermediate update"), "{messages:?}");
        assert!(messages[1].1.contains("instance name"), "{messages:?}");
        assert!(messages[2].1.contains("hasEventMode=false"), "{messages:?}");
        assert!(messages[3].1.contains("Model Exchange"), "{messages:?}");
    }
}
