//! The extern "C" entry points of FMI 2.0 (Co-Simulation; the Model Exchange functions exist
//! and refuse). Each is thin: it turns FMI 2.0's C types into the shared boundary's
//! ([`crate::fmi::boundary`]: panics caught, checked slices, refusals logged) and dispatches to
//! the shared [`Instance`].
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::CString;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::fmi::boundary::{self, nonnull_out, slice, slice_mut, string};
use crate::fmi::instance::{is_boolean, is_integer, is_real, is_string, Instance};
use crate::fmi::logging::{to_c_string, LogSink, Logger};
use crate::fmi::phase::{Call, CallResult, FunctionNames, Phase, Refusal, Status};
use fmi2_schema::types::*;

/// The C names the shared instance words its messages with.
pub static NAMES: FunctionNames = FunctionNames {
    instantiate: "fmi2Instantiate",
    setup_experiment: "fmi2SetupExperiment",
    enter_initialization_mode: "fmi2EnterInitializationMode",
    exit_initialization_mode: "fmi2ExitInitializationMode",
    terminate: "fmi2Terminate",
    reset: "fmi2Reset",
    do_step: "fmi2DoStep",
    get_state: "fmi2GetFMUstate",
    set_state: "fmi2SetFMUstate",
};

/// fmi2Status of a shared status: the numbers are the same.
fn status(status: Status) -> fmi2Status {
    status.code() as fmi2Status
}

/// Runs `body` on the instance behind `c` (see [`boundary::call`]).
fn call(c: fmi2Component, function: &'static str, body: impl FnOnce(&mut Instance) -> CallResult) -> fmi2Status {
    status(boundary::call(c, function, body))
}

/// FMI 2.0's logger callback: a printf format string, with the instance's name.
struct Fmi2Log {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
}

impl LogSink for Fmi2Log {
    fn emit(&self, level: Status, category: &str, message: &str) {
        let Some(callback) = self.callback else { return };
        // The message is a printf format string for the importer: double every '%'.
        let message = to_c_string(&message.replace('%', "%%"));
        let category = to_c_string(category);
        // SAFETY: the importer gave this callback for exactly this use; the strings outlive
        // the call, and no variadic argument is passed because the format has none.
        unsafe {
            callback(self.environment, self.instance_name.as_ptr(), status(level), category.as_ptr(), message.as_ptr());
        }
    }
}

fn fmi2_logger(functions: &fmi2CallbackFunctions, instance_name: &str, logging_on: bool) -> Logger {
    let sink = Fmi2Log {
        callback: functions.logger,
        environment: functions.componentEnvironment,
        instance_name: to_c_string(instance_name),
    };
    Logger::new(Box::new(sink), logging_on)
}

// ---------------------------------------------------------------------------------------
// Inquiry and life cycle
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetDebugLogging", |inst| {
        // SAFETY: the importer passes nCategories strings.
        let names = unsafe { boundary::strings(categories, nCategories, "fmi2SetDebugLogging", "categories")? };
        inst.logger.configure("fmi2SetDebugLogging", loggingOn != fmi2False, &names)?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the importer passes a valid callback structure or NULL.
        let functions = unsafe { functions.as_ref() }?;
        // SAFETY: C strings or NULL.
        let name = unsafe { string(instanceName) }.unwrap_or_default();
        let logger = fmi2_logger(functions, &name, loggingOn != fmi2False);
        let refuse = |message: String| {
            logger.log(Status::Error, "logStatusError", &format!("fmi2Instantiate: {message}"));
            None
        };
        if name.is_empty() {
            return refuse("the instance name is NULL or empty".into());
        }
        if fmuType != fmi2CoSimulation {
            return refuse(format!("fmuType {fmuType} requested; this FMU supports Co-Simulation (1) only"));
        }
        let Some(guid) = (unsafe { string(fmuGUID) }) else {
            return refuse("the GUID is NULL".into());
        };
        let Some(spec) = super::describe::find_by_guid(&guid) else {
            return refuse(format!(
                "GUID {guid} is not the GUID of any model in this binary: the modelDescription.xml and the binary do not belong together"
            ));
        };
        let resources = match unsafe { string(fmuResourceLocation) }.map(|l| super::uri::resource_folder(&l)) {
            None => None,
            Some(Ok(folder)) => Some(folder),
            Some(Err(reason)) if spec.resource_files.is_empty() => {
                logger.log(
                    Status::Warning,
                    "logStatusWarning",
                    &format!("fmi2Instantiate: resource location ignored: {reason}"),
                );
                None
            }
            Some(Err(reason)) => return refuse(format!("resource location: {reason}")),
        };
        match Instance::new(spec, guid, resources, logger, &NAMES) {
            Ok(inst) => {
                inst.logger.log(Status::Ok, "logEvents", &format!("instantiated {}", spec.identifier));
                Some(boundary::hand_out_instance(inst))
            }
            Err(refusal) => {
                // The logger moved into the failed instance; report through a fresh one.
                fmi2_logger(functions, &name, true).log(Status::Error, "logStatusError", &refusal.message);
                None
            }
        }
    }));
    outcome.ok().flatten().unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    boundary::free_instance(c)
}

#[no_mangle]
pub extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetupExperiment", |inst| {
        inst.setup_experiment(startTime, (stopTimeDefined != fmi2False).then_some(stopTime))
    })
}

#[no_mangle]
pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2EnterInitializationMode", |inst| inst.enter_initialization_mode())
}

#[no_mangle]
pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2ExitInitializationMode", |inst| inst.exit_initialization_mode())
}

#[no_mangle]
pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Terminate", |inst| inst.terminate())
}

#[no_mangle]
pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Reset", |inst| inst.reset())
}

// ---------------------------------------------------------------------------------------
// Getting and setting values
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetReal";
    call(c, F, |inst| {
        // SAFETY: the importer passes nvr elements behind each pointer.
        let (vrs, out) = unsafe { (slice(vr, nvr, F, "vr")?, slice_mut(value, nvr, F, "value")?) };
        inst.get(F, vrs, out, is_real, |x| x)
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2GetInteger";
    call(c, F, |inst| {
        // SAFETY: as in fmi2GetReal.
        let (vrs, out) = unsafe { (slice(vr, nvr, F, "vr")?, slice_mut(value, nvr, F, "value")?) };
        inst.get(F, vrs, out, is_integer, |x| x as fmi2Integer)
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBoolean";
    call(c, F, |inst| {
        // SAFETY: as in fmi2GetReal.
        let (vrs, out) = unsafe { (slice(vr, nvr, F, "vr")?, slice_mut(value, nvr, F, "value")?) };
        inst.get(F, vrs, out, is_boolean, |x| if x != 0.0 { fmi2True } else { fmi2False })
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetString";
    call(c, F, |inst| {
        // SAFETY: as in fmi2GetReal. No model has string variables, so any vr is refused.
        let (vrs, out) = unsafe { (slice(vr, nvr, F, "vr")?, slice_mut(value, nvr, F, "value")?) };
        inst.get(F, vrs, out, is_string, |_| std::ptr::null())
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetReal";
    call(c, F, |inst| {
        // SAFETY: as in fmi2GetReal.
        let (vrs, values) = unsafe { (slice(vr, nvr, F, "vr")?, slice(value, nvr, F, "value")?) };
        inst.set(F, vrs, values, is_real)
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2SetInteger";
    call(c, F, |inst| {
        // SAFETY: as in fmi2GetReal.
        let (vrs, values) = unsafe { (slice(vr, nvr, F, "vr")?, slice(value, nvr, F, "value")?) };
        let values: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
        inst.set(F, vrs, &values, is_integer)
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2SetBoolean";
    call(c, F, |inst| {
        // SAFETY: as in fmi2GetReal.
        let (vrs, values) = unsafe { (slice(vr, nvr, F, "vr")?, slice(value, nvr, F, "value")?) };
        let values: Vec<f64> = values.iter().map(|&v| if v != fmi2False { 1.0 } else { 0.0 }).collect();
        inst.set(F, vrs, &values, is_boolean)
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetString";
    call(c, F, |inst| {
        // SAFETY: as in fmi2GetReal. No model has string variables, so any vr is refused.
        let (vrs, _) = unsafe { (slice(vr, nvr, F, "vr")?, slice(value, nvr, F, "value")?) };
        inst.set(F, vrs, &vec![0.0; vrs.len()], is_string)
    })
}

// ---------------------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    call(c, F, |inst| boundary::get_state(inst, F, FMUstate))
}

#[no_mangle]
pub extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    call(c, F, |inst| boundary::set_state(inst, F, FMUstate))
}

#[no_mangle]
pub extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    call(c, F, |_| boundary::free_state(F, FMUstate))
}

#[no_mangle]
pub extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    call(c, F, |_| boundary::serialized_size(F, FMUstate, size))
}

#[no_mangle]
pub extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    call(c, F, |_| boundary::serialize_state(F, FMUstate, serializedState as *mut u8, size))
}

#[no_mangle]
pub extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    call(c, F, |inst| boundary::deserialize_state(inst, F, serializedState as *const u8, size, FMUstate))
}

#[no_mangle]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetDirectionalDerivative", |_| {
        Err(Refusal::error("fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative=false)"))
    })
}

// ---------------------------------------------------------------------------------------
// Co-Simulation
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetRealInputDerivatives", |_| {
        Err(Refusal::error(
            "fmi2SetRealInputDerivatives: inputs are held constant over a step (canInterpolateInputs=false)",
        ))
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetRealOutputDerivatives", |_| {
        Err(Refusal::error("fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder=0)"))
    })
}

#[no_mangle]
pub extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2DoStep", |inst| inst.do_step(currentCommunicationPoint, communicationStepSize))
}

#[no_mangle]
pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2CancelStep", |_| {
        Err(Refusal::error("fmi2CancelStep: steps run synchronously, there is none to cancel"))
    })
}

/// Status inquiries: steps finish synchronously, so only the last successful time and the
/// terminated flag carry information; the rest is fmi2Discard as the standard prescribes.
fn status_inquiry(
    c: fmi2Component,
    function: &'static str,
    answer: impl FnOnce(&Instance) -> Result<(), Refusal>,
) -> fmi2Status {
    call(c, function, |inst| {
        inst.require(function, Call::StatusInquiry)?;
        answer(inst).map(|()| Status::Ok)
    })
}

fn discard(function: &str, s: fmi2StatusKind) -> Result<(), Refusal> {
    Err(Refusal { status: Status::Discard, message: format!("{function}: status kind {s} is not available") })
}

#[no_mangle]
pub extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    const F: &str = "fmi2GetStatus";
    status_inquiry(c, F, |_| {
        let out = nonnull_out(value, F, "value")?;
        match s {
            fmi2DoStepStatus => {
                *out = fmi2OK;
                Ok(())
            }
            _ => discard(F, s),
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    status_inquiry(c, F, |inst| {
        let out = nonnull_out(value, F, "value")?;
        match s {
            fmi2LastSuccessfulTime => {
                *out = inst.time();
                Ok(())
            }
            _ => discard(F, s),
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
    const F: &str = "fmi2GetIntegerStatus";
    status_inquiry(c, F, |_| {
        nonnull_out(value, F, "value")?;
        discard(F, s)
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    status_inquiry(c, F, |inst| {
        let out = nonnull_out(value, F, "value")?;
        match s {
            fmi2Terminated => {
                *out = if inst.phase == Phase::Terminated { fmi2True } else { fmi2False };
                Ok(())
            }
            _ => discard(F, s),
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
    const F: &str = "fmi2GetStringStatus";
    status_inquiry(c, F, |_| {
        nonnull_out(value, F, "value")?;
        discard(F, s)
    })
}

// ---------------------------------------------------------------------------------------
// Model Exchange: not supported; present so that every fmi2 symbol resolves.
// ---------------------------------------------------------------------------------------

fn model_exchange(c: fmi2Component, function: &'static str) -> fmi2Status {
    call(c, function, |_| {
        Err(Refusal::error(format!("{function}: Model Exchange is not supported, this is a Co-Simulation FMU")))
    })
}

#[no_mangle]
pub extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    model_exchange(c, "fmi2EnterEventMode")
}

#[no_mangle]
pub extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, _fmi2eventInfo: *mut fmi2EventInfo) -> fmi2Status {
    model_exchange(c, "fmi2NewDiscreteStates")
}

#[no_mangle]
pub extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    model_exchange(c, "fmi2EnterContinuousTimeMode")
}

#[no_mangle]
pub extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    _enterEventMode: *mut fmi2Boolean,
    _terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    model_exchange(c, "fmi2CompletedIntegratorStep")
}

#[no_mangle]
pub extern "C" fn fmi2SetTime(c: fmi2Component, _time: fmi2Real) -> fmi2Status {
    model_exchange(c, "fmi2SetTime")
}

#[no_mangle]
pub extern "C" fn fmi2SetContinuousStates(c: fmi2Component, _x: *const fmi2Real, _nx: usize) -> fmi2Status {
    model_exchange(c, "fmi2SetContinuousStates")
}

#[no_mangle]
pub extern "C" fn fmi2GetDerivatives(c: fmi2Component, _derivatives: *mut fmi2Real, _nx: usize) -> fmi2Status {
    model_exchange(c, "fmi2GetDerivatives")
}

#[no_mangle]
pub extern "C" fn fmi2GetEventIndicators(c: fmi2Component, _eventIndicators: *mut fmi2Real, _ni: usize) -> fmi2Status {
    model_exchange(c, "fmi2GetEventIndicators")
}

#[no_mangle]
pub extern "C" fn fmi2GetContinuousStates(c: fmi2Component, _x: *mut fmi2Real, _nx: usize) -> fmi2Status {
    model_exchange(c, "fmi2GetContinuousStates")
}

#[no_mangle]
pub extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    _x_nominal: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    model_exchange(c, "fmi2GetNominalsOfContinuousStates")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::{CStr, CString};
    use std::sync::Mutex;

    type Log = Mutex<Vec<(fmi2Status, String)>>;

    /// A logger that records messages into the Mutex<Vec<..>> behind the environment pointer.
    /// Rust cannot define a C-variadic function; on the platforms we build for, a function
    /// that ignores the variadic part is called correctly through the variadic pointer.
    unsafe extern "C" fn record(
        env: fmi2ComponentEnvironment,
        _: fmi2String,
        status: fmi2Status,
        _: fmi2String,
        message: fmi2String,
    ) {
        let log = &*(env as *const Log);
        log.lock().unwrap().push((status, CStr::from_ptr(message).to_string_lossy().into_owned()));
    }

    fn instantiate(log: &Log) -> fmi2Component {
        let spec = crate::models::find_by_identifier("Mvms2Dof").unwrap();
        let guid = CString::new(crate::fmi2::describe::guid(spec).unwrap()).unwrap();
        let callbacks = fmi2CallbackFunctions {
            // SAFETY: see `record`.
            logger: unsafe { std::mem::transmute::<*const (), fmi2CallbackLogger>(record as *const ()) },
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: log as *const _ as fmi2ComponentEnvironment,
        };
        fmi2Instantiate(c"unit".as_ptr(), fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0)
    }

    #[test]
    fn a_panic_becomes_fmi2_fatal_and_the_instance_refuses_further_calls() {
        let log: Log = Mutex::new(Vec::new());
        let c = instantiate(&log);
        assert!(!c.is_null());
        assert_eq!(call(c, "fmi2DoStep", |_| panic!("deliberate")), fmi2Fatal);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Error);
        let messages = log.lock().unwrap().clone();
        assert_eq!(messages[0].0, fmi2Fatal);
        assert!(messages[0].1.contains("deliberate"), "{messages:?}");
        assert!(messages[1].1.contains("internal error earlier"), "{messages:?}");
        fmi2FreeInstance(c);
    }

    #[test]
    fn freed_and_foreign_pointers_are_refused() {
        let log: Log = Mutex::new(Vec::new());
        let c = instantiate(&log);
        // A pointer to memory that is not an instance.
        let mut not_an_instance = [0u64; 64];
        assert_eq!(fmi2Reset(not_an_instance.as_mut_ptr() as fmi2Component), fmi2Error);
        fmi2FreeInstance(c);
        fmi2FreeInstance(std::ptr::null_mut());
    }

    #[test]
    fn model_exchange_and_bad_arguments_to_instantiate_give_null() {
        let log: Log = Mutex::new(Vec::new());
        let spec = crate::models::find_by_identifier("Mvms2Dof").unwrap();
        let guid = CString::new(crate::fmi2::describe::guid(spec).unwrap()).unwrap();
        assert!(fmi2Instantiate(
            c"x".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0
        )
        .is_null());
        let callbacks = fmi2CallbackFunctions {
            // SAFETY: see `record`.
            logger: unsafe { std::mem::transmute::<*const (), fmi2CallbackLogger>(record as *const ()) },
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &log as *const _ as fmi2ComponentEnvironment,
        };
        assert!(fmi2Instantiate(c"x".as_ptr(), fmi2ModelExchange, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0)
            .is_null());
        assert!(fmi2Instantiate(c"".as_ptr(), fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0)
            .is_null());
        assert!(fmi2Instantiate(c"x".as_ptr(), 7, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0).is_null());
        let messages = log.lock().unwrap().clone();
        assert_eq!(messages.len(), 3, "{messages:?}");
        assert!(messages[0].1.contains("Co-Simulation"));
        assert!(messages[1].1.contains("instance name"));
    }
}
