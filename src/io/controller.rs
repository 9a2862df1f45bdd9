//! The controller file of the `HinfController` FMU: any single-input single-output linear
//! time-invariant controller, as a state space or a transfer function, in JSON so that it can
//! be written from MATLAB (jsonencode), Python (json) or by hand. The README documents it.
//!
//! ```json
//! { "format": "mvms-lti-controller", "version": 1,
//!   "description": "what it is and how it was designed",
//!   "state_space": { "A": [[...], ...], "B": [[...], ...], "C": [[...]], "D": [[...]] } }
//! ```
//! or, in place of `state_space`,
//! `"transfer_function": { "numerator": [...], "denominator": [...] }` (descending powers of s).
//! The controller maps the measured displacement d_meas [m] to the force f_c [N].

use std::path::Path;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::lti::{LtiError, StateSpace, TransferFunction};

pub const FORMAT: &str = "mvms-lti-controller";
pub const VERSION: u32 = 1;

#[derive(Debug, thiserror::Error)]
pub enum ControllerFileError {
    #[error("{path}: cannot read it: {reason}")]
    Read { path: String, reason: String },
    #[error("{path}: line {line}, column {column}: {reason}")]
    Syntax { path: String, line: usize, column: usize, reason: String },
    #[error("{path}: {reason}")]
    Content { path: String, reason: String },
    #[error("{path}: {problem}")]
    Model { path: String, problem: ControllerModelError },
}

/// Why a parsed controller file gives no state-space model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControllerModelError {
    #[error("the controller has {0} states, more than the {MAX_STATES} this FMU takes")]
    TooManyStates(usize),
    #[error("the transfer function has order {0}, more than the {MAX_STATES} states this FMU takes")]
    OrderTooHigh(usize),
    #[error(transparent)]
    Shape(#[from] ShapeError),
    #[error("{0}")]
    System(#[from] LtiError),
    #[error("give either state_space or transfer_function, not both")]
    BothForms,
    #[error("neither state_space nor transfer_function is given")]
    NeitherForm,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerFile {
    pub format: String,
    pub version: u32,
    #[serde(default)]
    pub description: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub state_space: Option<StateSpaceMatrices>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transfer_function: Option<TransferFunctionCoefficients>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct StateSpaceMatrices {
    pub A: Vec<Vec<f64>>,
    pub B: Vec<Vec<f64>>,
    pub C: Vec<Vec<f64>>,
    pub D: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransferFunctionCoefficients {
    pub numerator: Vec<f64>,
    pub denominator: Vec<f64>,
}

/// A JSON matrix (a list of rows) that does not have the size its place asks for.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("matrix {name} must be {rows}x{columns}, it has {} rows of lengths {row_lengths:?}", row_lengths.len())]
pub struct ShapeError {
    pub name: &'static str,
    pub rows: usize,
    pub columns: usize,
    pub row_lengths: Vec<usize>,
}

/// Rows of a JSON matrix as a matrix of `rows` x `cols` (an empty list is a 0-row matrix).
pub(crate) fn matrix(
    name: &'static str,
    rows: &[Vec<f64>],
    expected_rows: usize,
    expected_cols: usize,
) -> Result<DMatrix<f64>, ShapeError> {
    if rows.len() != expected_rows || rows.iter().any(|r| r.len() != expected_cols) {
        return Err(ShapeError {
            name,
            rows: expected_rows,
            columns: expected_cols,
            row_lengths: rows.iter().map(Vec::len).collect(),
        });
    }
    Ok(DMatrix::from_fn(expected_rows, expected_cols, |i, j| rows[i][j]))
}

/// The most states a controller file may have. The FMU discretises its controller with a
/// dense matrix exponential, whose cost grows as n^3 (a 5,000-state controller blocked the
/// first step for minutes); the project's designs have 4 to 30 states, and a reduced-order
/// design of the whole condensed plant stays far below this.
pub const MAX_STATES: usize = 200;
/// The largest controller file read: a 200-state controller in JSON is below 2 MB.
pub const MAX_FILE_BYTES: u64 = 8 << 20;

impl ControllerFile {
    pub fn read(path: &Path) -> Result<Self, ControllerFileError> {
        let shown = path.display().to_string();
        let size = std::fs::metadata(path)
            .map_err(|e| ControllerFileError::Read { path: shown.clone(), reason: e.to_string() })?
            .len();
        if size > MAX_FILE_BYTES {
            return Err(ControllerFileError::Content {
                path: shown,
                reason: format!("the file has {size} bytes, more than the {MAX_FILE_BYTES} a controller file may have"),
            });
        }
        let text = std::fs::read_to_string(path)
            .map_err(|e| ControllerFileError::Read { path: shown.clone(), reason: e.to_string() })?;
        Self::parse(&text, &shown)
    }

    /// `origin` names the file in error messages.
    pub fn parse(text: &str, origin: &str) -> Result<Self, ControllerFileError> {
        let file: ControllerFile = serde_json::from_str(text).map_err(|e| ControllerFileError::Syntax {
            path: origin.into(),
            line: e.line(),
            column: e.column(),
            reason: e.to_string(),
        })?;
        if file.format != FORMAT || file.version != VERSION {
            return Err(ControllerFileError::Content {
                path: origin.into(),
                reason: format!(
                    "format \"{}\" version {} is not \"{FORMAT}\" version {VERSION}",
                    file.format, file.version
                ),
            });
        }
        file.state_space_model().map_err(|problem| ControllerFileError::Model { path: origin.into(), problem })?;
        Ok(file)
    }

    /// The controller as a state space with one input (d_meas) and one output (f_c).
    pub fn state_space_model(&self) -> Result<StateSpace, ControllerModelError> {
        match (&self.state_space, &self.transfer_function) {
            (Some(ss), None) => {
                let n = ss.A.len();
                if n > MAX_STATES {
                    return Err(ControllerModelError::TooManyStates(n));
                }
                let a = matrix("A", &ss.A, n, n)?;
                let b = matrix("B", &ss.B, n, 1)?;
                let c = matrix("C", &ss.C, 1, n)?;
                let d = matrix("D", &ss.D, 1, 1)?;
                Ok(StateSpace::new(a, b, c, d)?)
            }
            (None, Some(tf)) if tf.denominator.len() > MAX_STATES + 1 => {
                Err(ControllerModelError::OrderTooHigh(tf.denominator.len() - 1))
            }
            (None, Some(tf)) => {
                Ok(TransferFunction::new(tf.numerator.clone(), tf.denominator.clone())?.to_state_space()?)
            }
            (Some(_), Some(_)) => Err(ControllerModelError::BothForms),
            (None, None) => Err(ControllerModelError::NeitherForm),
        }
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a controller file serialises")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_forms_parse_and_agree() {
        let tf = r#"{"format": "mvms-lti-controller", "version": 1,
                     "transfer_function": {"numerator": [2.0, 3.0], "denominator": [1.0, 4.0, 5.0]}}"#;
        let ss = r#"{"format": "mvms-lti-controller", "version": 1, "description": "x",
                     "state_space": {"A": [[-4.0, -5.0], [1.0, 0.0]], "B": [[1.0], [0.0]], "C": [[2.0, 3.0]], "D": [[0.0]]}}"#;
        let a = ControllerFile::parse(tf, "tf").unwrap().state_space_model().unwrap();
        let b = ControllerFile::parse(ss, "ss").unwrap().state_space_model().unwrap();
        for w in [0.1, 1.0, 10.0] {
            let (ga, gb) = (a.frequency_response(w).unwrap()[(0, 0)], b.frequency_response(w).unwrap()[(0, 0)]);
            assert!((ga - gb).norm() < 1e-12);
        }
    }

    #[test]
    fn bad_files_say_what_is_wrong() {
        let wrong_size = r#"{"format": "mvms-lti-controller", "version": 1,
            "state_space": {"A": [[1.0, 0.0], [0.0]], "B": [[1.0], [0.0]], "C": [[2.0, 3.0]], "D": [[0.0]]}}"#;
        let e = ControllerFile::parse(wrong_size, "c.json").unwrap_err().to_string();
        assert!(e.contains("c.json") && e.contains("matrix A must be 2x2"), "{e}");
        let overflow = r#"{"format": "mvms-lti-controller", "version": 1,
            "transfer_function": {"numerator": [1e999], "denominator": [1.0]}}"#;
        let e = ControllerFile::parse(overflow, "c.json").unwrap_err().to_string();
        assert!(e.contains("line 2"), "{e}");
        let nan = r#"{"format": "mvms-lti-controller", "version": 1,
            "transfer_function": {"numerator": [NaN], "denominator": [1.0]}}"#;
        assert!(ControllerFile::parse(nan, "c.json").is_err());
        let neither = r#"{"format": "mvms-lti-controller", "version": 1}"#;
        assert!(ControllerFile::parse(neither, "c.json").unwrap_err().to_string().contains("neither"));
        let typo = r#"{"format": "mvms-lti-controller", "version": 1, "transfer_fuction": {}}"#;
        assert!(ControllerFile::parse(typo, "c.json").unwrap_err().to_string().contains("unknown field"));
        let improper = r#"{"format": "mvms-lti-controller", "version": 1,
            "transfer_function": {"numerator": [1.0, 0.0, 0.0], "denominator": [1.0, 1.0]}}"#;
        assert!(ControllerFile::parse(improper, "c.json").unwrap_err().to_string().contains("improper"));
    }
}
