//! The C boundary both standards cross the same way: finding our instance behind an opaque
//! pointer, catching panics so that none unwinds into the importer, checked views of the
//! importer's arrays, and the FMU-state objects handed out and taken back. An instance pointer
//! (fmi2Component, fmi3Instance) and an FMU-state pointer (fmi2FMUstate, fmi3FMUState) are
//! `void *` in both standards' headers, so the functions here take `*mut c_void`, and return a
//! [`Status`] that each layer turns into its C status.
//!
//! The functions take the importer's raw pointers and are safe to call, as the C entry points
//! that call them must be: each checks its pointers (null, magic) before it uses them, which is
//! all the standards let an FMU do.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::{c_void, CStr};
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::instance::Instance;
use super::logging::Logger;
use super::phase::{CallResult, Phase, Refusal, Status};
use super::snapshot::{Snapshot, SnapshotBox, SNAPSHOT_MAGIC};

/// The message of a caught panic (also what `campaign` records of a case that panicked).
pub fn panic_text(payload: Box<dyn std::any::Any + Send>) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The instance behind an instance pointer, if it is one of ours and alive.
///
/// # Safety
/// `c` must be null or a pointer returned by one of the instantiate functions; the magic check
/// only catches the common misuse of a freed or foreign pointer.
unsafe fn instance<'a>(c: *mut c_void) -> Option<&'a mut Instance> {
    let inst = (c as *mut Instance).as_mut()?;
    inst.is_live().then_some(inst)
}

/// Runs `body` on the instance, catching panics and logging refusals. A pointer that is not a
/// live instance of ours gets an error, with nobody to log it to.
pub fn call(c: *mut c_void, function: &'static str, body: impl FnOnce(&mut Instance) -> CallResult) -> Status {
    // SAFETY: see `instance`.
    let Some(inst) = (unsafe { instance(c) }) else { return Status::Error };
    let inst_ptr: *mut Instance = inst;
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the pointer was checked above and the importer calls one instance from one
        // thread at a time, as both standards require.
        let inst = unsafe { &mut *inst_ptr };
        if inst.phase == Phase::Fatal {
            return Err(Refusal::error(format!(
                "{function}: the instance hit an internal error earlier; only freeing it is possible"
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
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.log(Status::Fatal, "logStatusFatal", &message)));
            Status::Fatal
        }
    }
}

/// Boxes a new instance and hands its pointer out.
pub fn hand_out_instance(inst: Instance) -> *mut c_void {
    Box::into_raw(Box::new(inst)) as *mut c_void
}

/// Frees an instance made by [`hand_out_instance`]; a null, foreign or freed pointer is left
/// alone.
pub fn free_instance(c: *mut c_void) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: see `instance`; the box was made by hand_out_instance.
        if let Some(inst) = unsafe { instance(c) } {
            inst.invalidate();
            drop(unsafe { Box::from_raw(c as *mut Instance) });
        }
    }));
}

/// A checked view of an importer's array; a zero length needs no pointer.
///
/// # Safety
/// A non-null `ptr` must point to `n` readable elements.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, function: &str, what: &str) -> Result<&'a [T], Refusal> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(Refusal::error(format!("{function}: {what} is NULL but {n} elements were announced")))
    } else {
        Ok(std::slice::from_raw_parts(ptr, n))
    }
}

/// As [`slice`], writable.
///
/// # Safety
/// A non-null `ptr` must point to `n` writable elements.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, function: &str, what: &str) -> Result<&'a mut [T], Refusal> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(Refusal::error(format!("{function}: {what} is NULL but {n} elements were announced")))
    } else {
        Ok(std::slice::from_raw_parts_mut(ptr, n))
    }
}

/// A C string of the importer, or None for NULL.
///
/// # Safety
/// A non-null `ptr` must be a NUL-terminated string.
pub unsafe fn string(ptr: *const c_char) -> Option<String> {
    (!ptr.is_null()).then(|| CStr::from_ptr(ptr).to_string_lossy().into_owned())
}

/// The importer's strings, each required to be non-null.
///
/// # Safety
/// As [`slice`] and [`string`].
pub unsafe fn strings(ptr: *const *const c_char, n: usize, function: &str, what: &str) -> Result<Vec<String>, Refusal> {
    let pointers = slice(ptr, n, function, what)?;
    let mut texts = Vec::with_capacity(pointers.len());
    for &p in pointers {
        texts.push(string(p).ok_or_else(|| Refusal::error(format!("{function}: an element of {what} is NULL")))?);
    }
    Ok(texts)
}

pub fn nonnull_out<'a, T>(ptr: *mut T, function: &str, what: &str) -> Result<&'a mut T, Refusal> {
    // SAFETY: a non-null output pointer from the importer points to writable memory.
    unsafe { ptr.as_mut() }.ok_or_else(|| Refusal::error(format!("{function}: {what} is NULL")))
}

/// The snapshot behind an FMU-state pointer handed out by this library.
///
/// # Safety
/// `state` must be null or a pointer the importer got from this library (checked by magic).
unsafe fn snapshot_box<'a>(state: *mut c_void, function: &str) -> Result<&'a mut SnapshotBox, Refusal> {
    match (state as *mut SnapshotBox).as_mut() {
        Some(b) if b.magic == SNAPSHOT_MAGIC => Ok(b),
        Some(_) => Err(Refusal::error(format!("{function}: the FMU state was not made by this FMU or was freed"))),
        None => Err(Refusal::error(format!("{function}: the FMU state is NULL"))),
    }
}

fn hand_out_state(slot: &mut *mut c_void, snapshot: Snapshot) {
    // Reuse the importer's previous state object when it passes one, as both standards allow.
    // SAFETY: a non-null *slot is a state this library handed out (checked by magic).
    if let Ok(existing) = unsafe { snapshot_box(*slot, "") } {
        existing.snapshot = snapshot;
    } else {
        *slot = Box::into_raw(Box::new(SnapshotBox { magic: SNAPSHOT_MAGIC, snapshot })) as *mut c_void;
    }
}

/// fmi2GetFMUstate, fmi3GetFMUState.
pub fn get_state(inst: &mut Instance, function: &str, slot: *mut *mut c_void) -> CallResult {
    let slot = nonnull_out(slot, function, "FMUstate")?;
    let snapshot = inst.snapshot()?;
    hand_out_state(slot, snapshot);
    Ok(Status::Ok)
}

/// fmi2SetFMUstate, fmi3SetFMUState.
pub fn set_state(inst: &mut Instance, function: &str, state: *mut c_void) -> CallResult {
    // SAFETY: see snapshot_box.
    let snapshot = unsafe { snapshot_box(state, function)? };
    inst.restore(&snapshot.snapshot)
}

/// fmi2FreeFMUstate, fmi3FreeFMUState: a null state is nothing to free.
pub fn free_state(function: &str, slot: *mut *mut c_void) -> CallResult {
    let slot = nonnull_out(slot, function, "FMUstate")?;
    if slot.is_null() {
        return Ok(Status::Ok);
    }
    // SAFETY: see snapshot_box; the box was made by hand_out_state.
    let snapshot = unsafe { snapshot_box(*slot, function)? };
    snapshot.magic = 0;
    drop(unsafe { Box::from_raw(*slot as *mut SnapshotBox) });
    *slot = std::ptr::null_mut();
    Ok(Status::Ok)
}

/// fmi2SerializedFMUstateSize, fmi3SerializedFMUStateSize.
pub fn serialized_size(function: &str, state: *mut c_void, size: *mut usize) -> CallResult {
    // SAFETY: see snapshot_box.
    let snapshot = unsafe { snapshot_box(state, function)? };
    *nonnull_out(size, function, "size")? = snapshot.snapshot.serialize().len();
    Ok(Status::Ok)
}

/// fmi2SerializeFMUstate, fmi3SerializeFMUState.
pub fn serialize_state(function: &str, state: *mut c_void, out: *mut u8, size: usize) -> CallResult {
    // SAFETY: see snapshot_box.
    let snapshot = unsafe { snapshot_box(state, function)? };
    let blob = snapshot.snapshot.serialize();
    if size < blob.len() {
        return Err(Refusal::error(format!(
            "{function}: the buffer holds {size} bytes, the state needs {}",
            blob.len()
        )));
    }
    // SAFETY: the importer passes `size` writable bytes.
    let out = unsafe { slice_mut(out, blob.len(), function, "serializedState")? };
    out.copy_from_slice(&blob);
    Ok(Status::Ok)
}

/// fmi2DeSerializeFMUstate, fmi3DeserializeFMUState: only a state of this very model is taken.
pub fn deserialize_state(
    inst: &mut Instance,
    function: &str,
    blob: *const u8,
    size: usize,
    slot: *mut *mut c_void,
) -> CallResult {
    // SAFETY: the importer passes `size` readable bytes.
    let blob = unsafe { slice(blob, size, function, "serializedState")? };
    let slot = nonnull_out(slot, function, "FMUstate")?;
    let snapshot = Snapshot::deserialize(blob).map_err(|e| Refusal::error(format!("{function}: {e}")))?;
    if snapshot.guid != inst.guid {
        return Err(Refusal::error(format!(
            "{function}: the state was serialized by the model with GUID {}, this is {} ({})",
            snapshot.guid, inst.spec.identifier, inst.guid
        )));
    }
    hand_out_state(slot, snapshot);
    Ok(Status::Ok)
}

/// A refusal of a function the FMU exports only so that every symbol of the standard resolves.
pub fn unsupported(c: *mut c_void, function: &'static str, reason: &str) -> Status {
    call(c, function, |_| Err(Refusal::error(format!("{function}: {reason}"))))
}
