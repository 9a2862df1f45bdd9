//! The extern "C" entry points of FMI 2.0 (Co-Simulation; the Model Exchange functions exist
//! and refuse). Each is thin: catch panics, turn raw pointers into checked slices, dispatch
//! to [`Instance`], log a refusal through the importer's logger.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::instance::{is_boolean, is_integer, is_real, is_string, Instance};
use super::logging::Logger;
use super::phase::{Call, CallResult, Phase, Refusal};
use super::snapshot::{Snapshot, SnapshotBox, SNAPSHOT_MAGIC};
use fmi2_schema::types::*;

/// The message of a caught panic (also what `campaign` records of a case that panicked).
pub fn panic_text(payload: Box<dyn std::any::Any + Send>) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The instance behind a component pointer, if it is one of ours and alive.
///
/// # Safety
/// `c` must be null or a pointer returned by [`fmi2Instantiate`]; the magic check only
/// catches the common misuse of a freed or foreign pointer.
unsafe fn instance<'a>(c: fmi2Component) -> Option<&'a mut Instance> {
    let inst = (c as *mut Instance).as_mut()?;
    inst.is_live().then_some(inst)
}

/// Runs `body` on the instance, catching panics and logging refusals.
fn call(c: fmi2Component, function: &'static str, body: impl FnOnce(&mut Instance) -> CallResult) -> fmi2Status {
    // SAFETY: see `instance`.
    let Some(inst) = (unsafe { instance(c) }) else { return fmi2Error };
    let inst_ptr: *mut Instance = inst;
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the pointer was checked above and the importer calls one instance from one
        // thread at a time, as the standard requires.
        let inst = unsafe { &mut *inst_ptr };
        if inst.phase == Phase::Fatal {
            return Err(Refusal::error(format!(
                "{function}: the instance hit an internal error earlier; only fmi2FreeInstance is possible"
            )));
        }
        body(inst)
    }));
    // SAFETY: as above; the closure's borrow has ended.
    let inst = unsafe { &mut *inst_ptr };
    match outcome {
        Ok(Ok(status)) => status,
        Ok(Err(refusal)) => {
            inst.logger.log(refusal.status, Logger::status_category(refusal.status), &refusal.message);
            refusal.status
        }
        Err(payload) => {
            inst.phase = Phase::Fatal;
            let message = format!("{function}: internal error (a bug, please report it): {}", panic_text(payload));
            // Logging cannot panic in a way that matters here; guard it anyway.
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.log(fmi2Fatal, "logStatusFatal", &message)));
            fmi2Fatal
        }
    }
}

/// A checked view of an importer's array; a zero length needs no pointer.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, function: &str, what: &str) -> Result<&'a [T], Refusal> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(Refusal::error(format!("{function}: {what} is NULL but {n} elements were announced")))
    } else {
        Ok(std::slice::from_raw_parts(ptr, n))
    }
}

unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, function: &str, what: &str) -> Result<&'a mut [T], Refusal> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(Refusal::error(format!("{function}: {what} is NULL but {n} elements were announced")))
    } else {
        Ok(std::slice::from_raw_parts_mut(ptr, n))
    }
}

unsafe fn string(ptr: fmi2String) -> Option<String> {
    (!ptr.is_null()).then(|| CStr::from_ptr(ptr).to_string_lossy().into_owned())
}

fn nonnull_out<'a, T>(ptr: *mut T, function: &str, what: &str) -> Result<&'a mut T, Refusal> {
    // SAFETY: a non-null output pointer from the importer points to writable memory.
    unsafe { ptr.as_mut() }.ok_or_else(|| Refusal::error(format!("{function}: {what} is NULL")))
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
        let pointers = unsafe { slice(categories, nCategories, "fmi2SetDebugLogging", "categories")? };
        let mut names = Vec::with_capacity(pointers.len());
        for &p in pointers {
            // SAFETY: each non-null entry is a C string.
            names.push(unsafe { string(p) }.ok_or_else(|| Refusal::error("fmi2SetDebugLogging: a category is NULL"))?);
        }
        inst.logger.configure(loggingOn != fmi2False, &names)?;
        Ok(fmi2OK)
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
        let logger = Logger::new(functions.logger, functions.componentEnvironment, &name, loggingOn != fmi2False);
        let refuse = |message: String| {
            logger.log(fmi2Error, "logStatusError", &format!("fmi2Instantiate: {message}"));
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
                    fmi2Warning,
                    "logStatusWarning",
                    &format!("fmi2Instantiate: resource location ignored: {reason}"),
                );
                None
            }
            Some(Err(reason)) => return refuse(format!("resource location: {reason}")),
        };
        match Instance::new(spec, guid, resources, logger) {
            Ok(inst) => {
                inst.logger.log(fmi2OK, "logEvents", &format!("instantiated {}", spec.identifier));
                Some(Box::into_raw(Box::new(inst)) as fmi2Component)
            }
            Err(refusal) => {
                // The logger moved into the failed instance; report through a fresh one.
                let logger = Logger::new(functions.logger, functions.componentEnvironment, &name, true);
                logger.log(fmi2Error, "logStatusError", &refusal.message);
                None
            }
        }
    }));
    outcome.ok().flatten().unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: see `instance`; the box was made by fmi2Instantiate.
        if let Some(inst) = unsafe { instance(c) } {
            inst.invalidate();
            drop(unsafe { Box::from_raw(c as *mut Instance) });
        }
    }));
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

/// The snapshot behind an fmi2FMUstate pointer handed out by this library.
unsafe fn snapshot_box<'a>(state: fmi2FMUstate, function: &str) -> Result<&'a mut SnapshotBox, Refusal> {
    match (state as *mut SnapshotBox).as_mut() {
        Some(b) if b.magic == SNAPSHOT_MAGIC => Ok(b),
        Some(_) => Err(Refusal::error(format!("{function}: the FMU state was not made by this FMU or was freed"))),
        None => Err(Refusal::error(format!("{function}: the FMU state is NULL"))),
    }
}

fn hand_out(slot: &mut fmi2FMUstate, snapshot: Snapshot) {
    // Reuse the importer's previous state object when it passes one, as the standard allows.
    // SAFETY: a non-null *slot is a state this library handed out (checked by magic).
    if let Ok(existing) = unsafe { snapshot_box(*slot, "") } {
        existing.snapshot = snapshot;
    } else {
        *slot = Box::into_raw(Box::new(SnapshotBox { magic: SNAPSHOT_MAGIC, snapshot })) as fmi2FMUstate;
    }
}

#[no_mangle]
pub extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    call(c, F, |inst| {
        let slot = nonnull_out(FMUstate, F, "FMUstate")?;
        let snapshot = inst.snapshot()?;
        hand_out(slot, snapshot);
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    call(c, F, |inst| {
        // SAFETY: see snapshot_box.
        let snapshot = unsafe { snapshot_box(FMUstate, F)? };
        inst.restore(&snapshot.snapshot)
    })
}

#[no_mangle]
pub extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    call(c, F, |_| {
        let slot = nonnull_out(FMUstate, F, "FMUstate")?;
        if slot.is_null() {
            return Ok(fmi2OK);
        }
        // SAFETY: see snapshot_box; the box was made by hand_out.
        let snapshot = unsafe { snapshot_box(*slot, F)? };
        snapshot.magic = 0;
        drop(unsafe { Box::from_raw(*slot as *mut SnapshotBox) });
        *slot = std::ptr::null_mut();
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    call(c, F, |_| {
        // SAFETY: see snapshot_box.
        let snapshot = unsafe { snapshot_box(FMUstate, F)? };
        *nonnull_out(size, F, "size")? = snapshot.snapshot.serialize().len();
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    call(c, F, |_| {
        // SAFETY: see snapshot_box.
        let snapshot = unsafe { snapshot_box(FMUstate, F)? };
        let blob = snapshot.snapshot.serialize();
        if size < blob.len() {
            return Err(Refusal::error(format!("{F}: the buffer holds {size} bytes, the state needs {}", blob.len())));
        }
        // SAFETY: the importer passes `size` writable bytes.
        let out = unsafe { slice_mut(serializedState as *mut u8, blob.len(), F, "serializedState")? };
        out.copy_from_slice(&blob);
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    call(c, F, |inst| {
        // SAFETY: the importer passes `size` readable bytes.
        let blob = unsafe { slice(serializedState as *const u8, size, F, "serializedState")? };
        let slot = nonnull_out(FMUstate, F, "FMUstate")?;
        let snapshot = Snapshot::deserialize(blob).map_err(|e| Refusal::error(format!("{F}: {e}")))?;
        if snapshot.guid != inst.guid {
            return Err(Refusal::error(format!(
                "{F}: the state was serialized by the model with GUID {}, this is {} ({})",
                snapshot.guid, inst.spec.identifier, inst.guid
            )));
        }
        hand_out(slot, snapshot);
        Ok(fmi2OK)
    })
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
        answer(inst).map(|()| fmi2OK)
    })
}

fn discard(function: &str, s: fmi2StatusKind) -> Result<(), Refusal> {
    Err(Refusal { status: fmi2Discard, message: format!("{function}: status kind {s} is not available") })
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
    use std::ffi::CString;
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
