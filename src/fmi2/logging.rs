//! Logging through the importer's callback, and the log categories every FMU declares.

use std::ffi::CString;

use super::phase::Refusal;
use fmi2_schema::types::*;

/// The log categories of every FMU, as (name, description); the model description lists them.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Life-cycle events: instantiation, initialisation, resets, step-size changes"),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    ("logStatusError", "Calls that returned fmi2Error, with the reason"),
    ("logStatusFatal", "Calls that returned fmi2Fatal, with the reason"),
];

/// The logger callback and the categories the importer asked to see.
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback,
            environment,
            instance_name: to_c_string(instance_name),
            enabled: [logging_on; LOG_CATEGORIES.len()],
        }
    }

    /// Errors and warnings are always reported, so that a refusal never goes unexplained;
    /// other messages only when the importer switched their category on.
    pub fn log(&self, status: fmi2Status, category: &str, message: &str) {
        let Some(callback) = self.callback else { return };
        let always = matches!(status, fmi2Warning | fmi2Error | fmi2Fatal);
        let wanted =
            LOG_CATEGORIES.iter().position(|(name, _)| *name == category).map(|i| self.enabled[i]).unwrap_or(false);
        if !(always || wanted) {
            return;
        }
        // The message is a printf format string for the importer: double every '%'.
        let message = to_c_string(&message.replace('%', "%%"));
        let category = to_c_string(category);
        // SAFETY: the importer gave this callback for exactly this use; the strings outlive
        // the call, and no variadic argument is passed because the format has none.
        unsafe {
            callback(self.environment, self.instance_name.as_ptr(), status, category.as_ptr(), message.as_ptr());
        }
    }

    pub fn status_category(status: fmi2Status) -> &'static str {
        match status {
            fmi2Warning => "logStatusWarning",
            fmi2Fatal => "logStatusFatal",
            _ => "logStatusError",
        }
    }

    /// fmi2SetDebugLogging: no categories means all of them. Nothing changes when a name is
    /// unknown.
    pub fn configure(&mut self, logging_on: bool, categories: &[String]) -> Result<(), Refusal> {
        let mut indices = Vec::with_capacity(categories.len());
        for name in categories {
            match LOG_CATEGORIES.iter().position(|(known, _)| known == name) {
                Some(i) => indices.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(Refusal::error(format!(
                        "fmi2SetDebugLogging: unknown log category \"{name}\" (known: {})",
                        known.join(", ")
                    )));
                }
            }
        }
        if indices.is_empty() {
            self.enabled = [logging_on; LOG_CATEGORIES.len()];
        } else {
            for i in indices {
                self.enabled[i] = logging_on;
            }
        }
        Ok(())
    }
}

pub fn to_c_string(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).unwrap_or_default()
}
