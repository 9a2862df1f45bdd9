//! The plant file `mvms hinf --plant-file` reads: a linear plant with named inputs and outputs,
//! in JSON (as the controller file, so MATLAB's jsonencode or Python's json write it).
//!
//! ```json
//! { "format": "mvms-lti-plant", "version": 1, "description": "...",
//!   "inputs": ["f_iut", "f_c2", ...], "outputs": ["d_mplat", ...],
//!   "state_space": { "A": [[...]], "B": [[...]], "C": [[...]], "D": [[...]] } }
//! ```
//! The names are the FMU variable names of fmus.md (`f_iut`, `f_c2`, `d_mplat` for the MPLAT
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

impl PlantFile {
    /// Reads and checks a plant file; errors name the file and the problem.
    pub fn read(path: &Path) -> Result<PlantFile, String> {
        let shown = path.display();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{shown}: cannot read it: {e}"))?;
        let file: PlantFile =
            serde_json::from_str(&text).map_err(|e| format!("{shown}: line {}, column {}: {e}", e.line(), e.column()))?;
        if file.format != FORMAT || file.version != VERSION {
            return Err(format!("{shown}: format \"{}\" version {} is not \"{FORMAT}\" version {VERSION}", file.format, file.version));
        }
        file.system().map_err(|e| format!("{shown}: {e}"))?;
        Ok(file)
    }

    /// The whole plant as a state space, checked against the name lists.
    pub fn system(&self) -> Result<StateSpace, String> {
        let ss = &self.state_space;
        let (n, m, p) = (ss.A.len(), self.inputs.len(), self.outputs.len());
        let a = matrix("A", &ss.A, n, n)?;
        let b = matrix("B", &ss.B, n, m)?;
        let c = matrix("C", &ss.C, p, n)?;
        let d = matrix("D", &ss.D, p, m)?;
        StateSpace::new(a, b, c, d).map_err(|e| e.to_string())
    }

    /// The sub-system from the named inputs to the named outputs.
    pub fn select(&self, inputs: &[&str], outputs: &[&str]) -> Result<StateSpace, String> {
        let index = |names: &[String], wanted: &str, kind: &str| {
            names.iter().position(|n| n == wanted).ok_or_else(|| format!("the plant has no {kind} named \"{wanted}\" (it has {})", names.join(", ")))
        };
        let columns = inputs.iter().map(|w| index(&self.inputs, w, "input")).collect::<Result<Vec<_>, _>>()?;
        let rows = outputs.iter().map(|w| index(&self.outputs, w, "output")).collect::<Result<Vec<_>, _>>()?;
        let full = self.system()?;
        let b = full.b().select_columns(columns.iter());
        let c = full.c().select_rows(rows.iter());
        let d = full.d().select_rows(rows.iter()).select_columns(columns.iter());
        StateSpace::new(full.a().clone(), b, c, d).map_err(|e| e.to_string())
    }
}
