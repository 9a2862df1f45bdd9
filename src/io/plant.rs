//! The plant file `mvms hinf --plant-file` reads: a linear plant with named inputs and outputs,
//! in JSON (as the controller file, so MATLAB's jsonencode or Python's json write it).
//!
//! ```json
//! { "format": "mvms-lti-plant", "version": 1, "description": "...",
//!   "inputs": ["f_iut", "f_c2", ...], "outputs": ["d_mplat", ...],
//!   "state_space": { "A": [[...]], "B": [[...]], "C": [[...]], "D": [[...]] } }
//! ```
//! The names are the FMU variable names of docs/fmus.md (`f_iut`, `f_c2`, `d_mplat` for the MPLAT
//! design); other inputs and outputs may be present and are ignored.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::controller::{matrix, StateSpaceMatrices};
use crate::lti::StateSpace;

pub const FORMAT: &str = "mvms-lti-plant";
pub const VERSION: u32 = 1;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantFile {
    pub format: String,
    pub version: u32,
    #[serde(default)]
    pub description: String,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    pub state_space: StateSpaceMatrices,
}

/// Why a plant file was refused; the message names the file where there is one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantFileError {
    #[error("{path}: cannot read it: {reason}")]
    Read { path: String, reason: String },
    #[error("{path}: line {line}, column {column}: {reason}")]
    Syntax { path: String, line: usize, column: usize, reason: String },
    #[error("{path}: format \"{format}\" version {version} is not \"{FORMAT}\" version {VERSION}")]
    Format { path: String, format: String, version: u32 },
    /// A matrix of the wrong size.
    #[error(transparent)]
    Matrix(#[from] super::controller::ShapeError),
    #[error(transparent)]
    Lti(#[from] crate::lti::LtiError),
    #[error("the plant has no {kind} named \"{name}\" (it has {known})")]
    NoSuchVariable { kind: &'static str, name: String, known: String },
    /// An error in the system of the file at `path`.
    #[error("{path}: {source}")]
    InFile { path: String, source: Box<PlantFileError> },
}

/// The command line reports errors as text.
impl From<PlantFileError> for String {
    fn from(e: PlantFileError) -> Self {
        e.to_string()
    }
}

impl PlantFile {
    /// Reads and checks a plant file; errors name the file and the problem.
    pub fn read(path: &Path) -> Result<PlantFile, PlantFileError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| PlantFileError::Read { path: shown.clone(), reason: e.to_string() })?;
        let file: PlantFile = serde_json::from_str(&text).map_err(|e| PlantFileError::Syntax {
            path: shown.clone(),
            line: e.line(),
            column: e.column(),
            reason: e.to_string(),
        })?;
        if file.format != FORMAT || file.version != VERSION {
            return Err(PlantFileError::Format { path: shown, format: file.format, version: file.version });
        }
        file.system().map_err(|e| PlantFileError::InFile { path: shown, source: Box::new(e) })?;
        Ok(file)
    }

    /// The whole plant as a state space, checked against the name lists.
    pub fn system(&self) -> Result<StateSpace, PlantFileError> {
        let ss = &self.state_space;
        let (n, m, p) = (ss.A.len(), self.inputs.len(), self.outputs.len());
        let a = matrix("A", &ss.A, n, n).map_err(PlantFileError::Matrix)?;
        let b = matrix("B", &ss.B, n, m).map_err(PlantFileError::Matrix)?;
        let c = matrix("C", &ss.C, p, n).map_err(PlantFileError::Matrix)?;
        let d = matrix("D", &ss.D, p, m).map_err(PlantFileError::Matrix)?;
        Ok(StateSpace::new(a, b, c, d)?)
    }

    /// The sub-system from the named inputs to the named outputs.
    pub fn select(&self, inputs: &[&str], outputs: &[&str]) -> Result<StateSpace, PlantFileError> {
        let index = |names: &[String], wanted: &str, kind: &'static str| {
            names.iter().position(|n| n == wanted).ok_or_else(|| PlantFileError::NoSuchVariable {
                kind,
                name: wanted.into(),
                known: names.join(", "),
            })
        };
        let columns = inputs.iter().map(|w| index(&self.inputs, w, "input")).collect::<Result<Vec<_>, _>>()?;
        let rows = outputs.iter().map(|w| index(&self.outputs, w, "output")).collect::<Result<Vec<_>, _>>()?;
        let full = self.system()?;
        let b = full.b().select_columns(columns.iter());
        let c = full.c().select_rows(rows.iter());
        let d = full.d().select_rows(rows.iter()).select_columns(columns.iter());
        Ok(StateSpace::new(full.a().clone(), b, c, d)?)
    }
}
