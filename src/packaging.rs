//! What build.rs reads out of the built library to package the FMUs: the registered models,
//! their modelDescription.xml and their resource files. Exported with C linkage because a
//! build script cannot link the crate it builds; it loads the cdylib instead.

use std::os::raw::c_char;

use crate::models::catalogue;

/// What [`mvms_model_info`] returns.
pub const INFO_IDENTIFIER: u32 = 0;
pub const INFO_MODEL_DESCRIPTION: u32 = 1;
/// Resource files under data/, one per line.
pub const INFO_RESOURCE_FILES: u32 = 2;
/// The C header of the model's value references (`describe::c_header`).
pub const INFO_C_HEADER: u32 = 3;
/// The model's FMI 3.0 modelDescription.xml (`fmi3::describe::model_description`).
pub const INFO_FMI3_MODEL_DESCRIPTION: u32 = 4;
/// The C header of the FMI 3.0 twin (`fmi3::describe::c_header`).
pub const INFO_FMI3_C_HEADER: u32 = 5;

/// The number of registered models.
#[no_mangle]
pub extern "C" fn mvms_model_count() -> usize {
    catalogue().len()
}

/// Writes the requested text of model `index` into `buffer` (at most `capacity` bytes, not
/// NUL-terminated) and returns its full length, or -1 if the index or kind is unknown or the
/// description could not be generated.
///
/// # Safety
/// `buffer` must be null or point to `capacity` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn mvms_model_info(index: usize, what: u32, buffer: *mut c_char, capacity: usize) -> isize {
    let text = std::panic::catch_unwind(|| {
        let spec = catalogue().get(index)?;
        match what {
            INFO_IDENTIFIER => Some(spec.identifier.to_owned()),
            INFO_MODEL_DESCRIPTION => crate::fmi2::describe::model_description(spec).ok(),
            INFO_RESOURCE_FILES => Some(spec.resource_files.join("\n")),
            INFO_C_HEADER => crate::fmi2::describe::c_header(spec).ok(),
            INFO_FMI3_MODEL_DESCRIPTION => crate::fmi3::describe::model_description(spec).ok(),
            INFO_FMI3_C_HEADER => crate::fmi3::describe::c_header(spec).ok(),
            _ => None,
        }
    });
    let Ok(Some(text)) = text else { return -1 };
    if !buffer.is_null() {
        let n = text.len().min(capacity);
        std::ptr::copy_nonoverlapping(text.as_ptr(), buffer as *mut u8, n);
    }
    text.len() as isize
}
