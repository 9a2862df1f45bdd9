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

/// Rows of a JSON matrix as a matrix of `rows` x `cols` (an empty list is a 0-row matrix).
pub(crate) fn matrix(name: &'static str, rows: &[Vec<f64>], expected_rows: usize, expected_cols: usize) -> Result<DMatrix<f64>, String> {
    if rows.len() != expected_rows || rows.iter().any(|r| r.len() != expected_cols) {
        let shape: Vec<usize> = rows.iter().map(Vec::len).collect();
        return Err(format!(
            "matrix {name} must be {expected_rows}x{expected_cols}, it has {} rows of lengths {shape:?}",
            rows.len()
        ));
    }
    Ok(DMatrix::from_fn(expected_rows, expected_cols, |i, j| rows[i][j]))
}

impl ControllerFile {
    pub fn read(path: &Path) -> Result<Self, ControllerFileError> {
        let shown = path.display().to_string();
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
        let content = |reason: String| ControllerFileError::Content { path: origin.into(), reason };
        if file.format != FORMAT || file.version != VERSION {
            return Err(content(format!(
                "format \"{}\" version {} is not \"{FORMAT}\" version {VERSION}",
                file.format, file.version
            )));
        }
        file.state_space_model().map_err(content)?;
        Ok(file)
    }

    /// The controller as a state space with one input (d_meas) and one output (f_c).
    pub fn state_space_model(&self) -> Result<StateSpace, String> {
        match (&self.state_space, &self.transfer_function) {
            (Some(ss), None) => {
                let n = ss.A.len();
                let a = matrix("A", &ss.A, n, n)?;
                let b = matrix("B", &ss.B, n, 1)?;
                let c = matrix("C", &ss.C, 1, n)?;
                let d = matrix("D", &ss.D, 1, 1)?;
                StateSpace::new(a, b, c, d).map_err(|e: LtiError| e.to_string())
            }
            (None, Some(tf)) => TransferFunction::new(tf.numerator.clone(), tf.denominator.clone())
                .and_then(|tf| tf.to_state_space())
                .map_err(|e| e.to_string()),
            (Some(_), Some(_)) => Err("give either state_space or transfer_function, not both".into()),
            (None, None) => Err("neither state_space nor transfer_function is given".into()),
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
