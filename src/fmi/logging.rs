//! Logging through the importer's callback, and the log categories every FMU declares. The
//! callbacks of FMI 2.0 and FMI 3.0 differ (a printf format and the instance name in one, a
//! finished message in the other), so each standard's layer brings its own [`LogSink`]; the
//! filtering by category is the same for both.

use std::ffi::CString;

use super::phase::{Refusal, Status};

/// The log categories of every FMU, as (name, description); the model description lists them.
/// The descriptions name FMI 2.0's statuses; the FMI 3.0 description spells them fmi3 (the
/// statuses are the same), and the FMI 2.0 text stays as it was so that no GUID changes.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Life-cycle events: instantiation, initialisation, resets, step-size changes"),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    ("logStatusError", "Calls that returned fmi2Error, with the reason"),
    ("logStatusFatal", "Calls that returned fmi2Fatal, with the reason"),
];

/// Where one standard's importer receives messages.
pub trait LogSink {
    /// Hands one message to the importer.
    fn emit(&self, status: Status, category: &str, message: &str);
}

/// The sink of an importer that gave no callback.
pub struct Silent;

impl LogSink for Silent {
    fn emit(&self, _: Status, _: &str, _: &str) {}
}

/// The importer's sink and the categories it asked to see.
pub struct Logger {
    sink: Box<dyn LogSink>,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    pub fn new(sink: Box<dyn LogSink>, logging_on: bool) -> Self {
        Logger { sink, enabled: [logging_on; LOG_CATEGORIES.len()] }
    }

    /// Errors and warnings are always reported, so that a refusal never goes unexplained;
    /// other messages only when the importer switched their category on.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let always = matches!(status, Status::Warning | Status::Error | Status::Fatal);
        let wanted =
            LOG_CATEGORIES.iter().position(|(name, _)| *name == category).map(|i| self.enabled[i]).unwrap_or(false);
        if always || wanted {
            self.sink.emit(status, category, message);
        }
    }

    pub fn status_category(status: Status) -> &'static str {
        match status {
            Status::Warning => "logStatusWarning",
            Status::Fatal => "logStatusFatal",
            _ => "logStatusError",
        }
    }

    /// fmi2SetDebugLogging and fmi3SetDebugLogging (named by `function`): no categories means
    /// all of them. Nothing changes when a name is unknown.
    pub fn configure(&mut self, function: &str, logging_on: bool, categories: &[String]) -> Result<(), Refusal> {
        let mut indices = Vec::with_capacity(categories.len());
        for name in categories {
            match LOG_CATEGORIES.iter().position(|(known, _)| known == name) {
                Some(i) => indices.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(Refusal::error(format!(
                        "{function}: unknown log category \"{name}\" (known: {})",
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
