//! The C types of FMI 3.0 (fmi3PlatformTypes.h, fmi3FunctionTypes.h), spelled as the standard
//! spells them. An instance and an FMU state are `void *`; fmi3Boolean is C's `bool`.
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use std::ffi::c_void;
use std::os::raw::c_char;

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;

/// fmi3Status, a C enum: an unsigned int, as bindgen and FMI 2.0's fmi2Status spell it.
pub type fmi3Status = u32;
pub const fmi3OK: fmi3Status = 0;
pub const fmi3Warning: fmi3Status = 1;
pub const fmi3Discard: fmi3Status = 2;
pub const fmi3Error: fmi3Status = 3;
pub const fmi3Fatal: fmi3Status = 4;

/// fmi3DependencyKind and fmi3IntervalQualifier, C enums.
pub type fmi3DependencyKind = u32;
pub type fmi3IntervalQualifier = u32;

pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

// The function types of fmi3FunctionTypes.h that a co-simulation master calls (`cosim` loads
// them from an FMU's shared library); the FMU crate's exports have these signatures.
//
// A Boolean the FMU writes (an array's values, doStep's flags) is C's `bool`; an importer
// should point them at bytes and read the bytes, since a byte other than 0 or 1 read as a Rust
// `bool` is undefined behaviour.
pub type fmi3InstantiateCoSimulationTYPE = unsafe extern "C" fn(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance;
pub type fmi3FreeInstanceTYPE = unsafe extern "C" fn(instance: fmi3Instance);
pub type fmi3EnterInitializationModeTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status;
pub type fmi3ExitInitializationModeTYPE = unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;
pub type fmi3TerminateTYPE = unsafe extern "C" fn(instance: fmi3Instance) -> fmi3Status;

/// fmi3GetFloat64TYPE, fmi3GetInt32TYPE, ...: one shape for every type.
pub type fmi3GetTYPE<T> = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut T,
    nValues: usize,
) -> fmi3Status;
/// fmi3SetFloat64TYPE, fmi3SetInt32TYPE, ...: one shape for every type.
pub type fmi3SetTYPE<T> = unsafe extern "C" fn(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const T,
    nValues: usize,
) -> fmi3Status;
pub type fmi3GetFloat64TYPE = fmi3GetTYPE<fmi3Float64>;
pub type fmi3GetInt32TYPE = fmi3GetTYPE<fmi3Int32>;
pub type fmi3GetInt64TYPE = fmi3GetTYPE<fmi3Int64>;
pub type fmi3GetBooleanTYPE = fmi3GetTYPE<fmi3Boolean>;
pub type fmi3SetFloat64TYPE = fmi3SetTYPE<fmi3Float64>;
pub type fmi3SetInt32TYPE = fmi3SetTYPE<fmi3Int32>;
pub type fmi3SetInt64TYPE = fmi3SetTYPE<fmi3Int64>;
pub type fmi3SetBooleanTYPE = fmi3SetTYPE<fmi3Boolean>;

pub type fmi3DoStepTYPE = unsafe extern "C" fn(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status;
