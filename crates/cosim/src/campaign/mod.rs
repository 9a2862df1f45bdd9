//! Virtual-testing campaigns (`mvms campaign`, docs/campaigns.md): one system run over factors
//! (parameter levels, paired levels, FMU swaps, seeds, random samples), each case measured
//! (transmissibilities, RMS, peaks, saturation) and judged against requirements, boundaries
//! found by bisection, every finished case kept in a SQLite database that a rerun resumes.
//!
//! Above `cosim` (each case is a `cosim::Simulation`); like it, this layer knows nothing of the
//! MVMS: it names components and variables only as the campaign file does.

pub mod distributed;
pub mod expand;
pub mod file;
pub mod metrics;
pub mod report;
pub mod run;
pub mod store;
pub mod summary;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::fmu::{read_description, ModelDescription};
use crate::System;

pub use expand::{Case, CaseKind};
pub use file::Campaign;
pub use run::{run, RunOptions, Summary};
pub use store::Store;

/// Why a campaign cannot be read, run or exported. Each message names the file and, for the
/// campaign file, the line.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    #[error("{}{}: {reason}", path.display(), if *line > 0 { format!(": line {line}") } else { String::new() })]
    File { path: PathBuf, line: usize, reason: String },
    #[error("{0}")]
    System(#[from] crate::CosimError),
    #[error("{}: {reason}", path.display())]
    Store { path: PathBuf, reason: String },
    #[error("{}: {reason}", path.display())]
    Output { path: PathBuf, reason: String },
    #[error(
        "the baseline case failed, so no relative metric can be formed (mend the cause and rerun with --restart): {0}"
    )]
    Baseline(String),
}

/// The system's components and their FMUs' descriptions, for the campaign file's checks.
pub struct SystemCatalogue {
    components: HashMap<String, ModelDescription>,
    /// The variables of each component that connections name.
    connected: HashMap<String, Vec<String>>,
    /// Descriptions of swapped-in FMUs, by file.
    others: std::sync::Mutex<HashMap<PathBuf, Result<ModelDescription, String>>>,
    /// (file, GUID, model name) of the system's own FMUs.
    pub fmus: Vec<(String, String, String)>,
    /// The system's default experiment: start, stop and step, s.
    experiment: [Option<f64>; 3],
}

impl SystemCatalogue {
    pub fn load(path: &Path) -> Result<SystemCatalogue, CampaignError> {
        SystemCatalogue::of(&System::read(path)?)
    }

    /// The catalogue of a system already read.
    pub fn of(system: &System) -> Result<SystemCatalogue, CampaignError> {
        let mut components = HashMap::new();
        let mut fmus = Vec::new();
        for (component, source) in system.structure.components.iter().zip(&system.sources) {
            let description = read_description(source)?;
            fmus.push((component.source.clone(), description.guid.clone(), description.model_name.clone()));
            components.insert(component.name.clone(), description);
        }
        let mut connected: HashMap<String, Vec<String>> = HashMap::new();
        for c in &system.structure.connections {
            connected.entry(c.start_element.clone()).or_default().push(c.start_connector.clone());
            connected.entry(c.end_element.clone()).or_default().push(c.end_connector.clone());
        }
        let s = &system.structure;
        let experiment = [s.start_time, s.stop_time, s.step_size];
        Ok(SystemCatalogue { components, connected, others: Default::default(), fmus, experiment })
    }

    fn with_description<T>(
        &self,
        component: &str,
        fmu: Option<&Path>,
        f: impl FnOnce(&ModelDescription) -> T,
    ) -> Option<Result<T, String>> {
        let own = self.components.get(component)?;
        let Some(fmu) = fmu else { return Some(Ok(f(own))) };
        let mut others = self.others.lock().ok()?;
        let entry = others.entry(fmu.to_path_buf()).or_insert_with(|| read_description(fmu).map_err(|e| e.to_string()));
        Some(entry.as_ref().map(f).map_err(Clone::clone))
    }
}

impl file::Catalogue for SystemCatalogue {
    fn settable(&self, component: &str, fmu: Option<&Path>, variable: &str) -> Option<Result<(), String>> {
        let connected = self.connected.get(component).is_some_and(|list| list.iter().any(|v| v == variable));
        // The master's own rule, so that what `check` accepts, a run can set.
        self.with_description(component, fmu, |d| match d.variable(variable) {
            None => Err(format!("{} has no variable {variable}", d.model_name)),
            Some(v) => v.settable(connected).map_err(|why| format!("{why} (in {})", d.model_name)),
        })
        .map(|r| r.and_then(|inner| inner))
    }

    fn kind(&self, component: &str, fmu: Option<&Path>, variable: &str) -> Option<file::ValueKind> {
        use fmi2_schema::ValueType;
        self.with_description(component, fmu, |d| {
            d.variable(variable).map(|v| match v.value_type {
                ValueType::Real => file::ValueKind::Real,
                ValueType::Integer | ValueType::Enumeration => file::ValueKind::Integer,
                ValueType::Boolean => file::ValueKind::Boolean,
                ValueType::String => file::ValueKind::Other,
            })
        })?
        .ok()
        .flatten()
    }

    fn accepts(&self, component: &str, fmu: Option<&Path>, variable: &str, value: &str) -> Result<(), String> {
        let target = format!("{component}.{variable}");
        match self.with_description(component, fmu, |d| {
            d.variable(variable).map(|v| crate::parse_value(d, v, &target, value).map(drop))
        }) {
            Some(Ok(Some(Err(e)))) => Err(e.to_string()),
            _ => Ok(()),
        }
    }

    fn recordable(&self, component: &str, variable: &str) -> Option<Result<(), String>> {
        use fmi2_schema::ValueType;
        self.with_description(component, None, |d| match d.variable(variable) {
            None => Err(format!("{} has no variable {variable}", d.model_name)),
            Some(v) if v.value_type == ValueType::String => Err("is a String, which the master does not record".into()),
            Some(_) => Ok(()),
        })
        .map(|r| r.and_then(|inner| inner))
    }

    fn experiment(&self) -> Option<[Option<f64>; 3]> {
        Some(self.experiment)
    }

    fn swappable(&self, component: &str, fmu: &Path) -> Option<Result<(), String>> {
        let own = self.components.get(component)?;
        let needed = self.connected.get(component).cloned().unwrap_or_default();
        self.with_description(component, Some(fmu), |other| {
            for name in &needed {
                match (own.variable(name), other.variable(name)) {
                    (Some(a), Some(b)) if a.causality == b.causality => {}
                    (_, None) => return Err(format!("it has no variable {name}, which the system connects")),
                    (_, Some(b)) => return Err(format!("its {name} is an {}", b.causality)),
                }
            }
            Ok(())
        })
        .map(|r| r.and_then(|inner| inner))
    }
}
