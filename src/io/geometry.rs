//! The geometry file (docs/models.md 2.10) that `mvms reference-plants` and `mvms export-plant`
//! write beside a plant and that the six-DoF controller FMUs read from their resources/: JSON,
//! so that it can be read and checked by eye, by MATLAB (jsondecode) or Python (json).
//!
//! ```json
//! { "format": "mvms-geometry", "version": 1, "description": "...",
//!   "seismometers": { "inputs": [...], "outputs": [...], "matrix": [[...], ...], "condition": 2.1 },
//!   "interferometers": {...}, "vibisio_actuators": {...}, "mplat_actuators": {...},
//!   "vibisio_mass": [[...6], ...6], "mplat_mass": [[...6], ...6],
//!   "wrench_estimate": { "inputs": [...45], "outputs": [...6], "matrix": [[...45], ...6],
//!     "condition": 545.0, "xi": 0.05, "gain_error_db": 0.01, "leak": 1e-3, "ground_leak": 1e-2 } }
//! ```
//! Matrices are lists of rows. A mapping's `matrix` has a row per output and a column per
//! input; every mapping and both masses are optional (a plant without interferometers has
//! no `interferometers`). The masses are the rigid-body mass matrices of the VIBISIO and of the
//! MPLAT with its specimen allowance, for motions of the top-plate centre. The wrench estimate
//! is the one fitted on the plant (structure/wrench_estimate.rs, docs/models.md 4.3), with its
//! fit's figures.

use std::path::Path;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::structure::geometry::{Geometry, GeometryData, Mapping};
use crate::structure::wrench_estimate::WrenchEstimate;

pub const FORMAT: &str = "mvms-geometry";
pub const VERSION: u32 = 1;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryFileError {
    #[error("{path}: cannot read it: {reason}")]
    Read { path: String, reason: String },
    #[error("{path}: line {line}, column {column}: {reason}")]
    Syntax { path: String, line: usize, column: usize, reason: String },
    #[error("{path}: {reason}")]
    Content { path: String, reason: String },
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MappingText {
    inputs: Vec<String>,
    outputs: Vec<String>,
    matrix: Vec<Vec<f64>>,
    condition: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GeometryText {
    format: String,
    version: u32,
    #[serde(default)]
    description: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    seismometers: Option<MappingText>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    interferometers: Option<MappingText>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    vibisio_actuators: Option<MappingText>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mplat_actuators: Option<MappingText>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    vibisio_mass: Option<Vec<Vec<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mplat_mass: Option<Vec<Vec<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    wrench_estimate: Option<EstimateText>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct EstimateText {
    inputs: Vec<String>,
    outputs: Vec<String>,
    matrix: Vec<Vec<f64>>,
    condition: f64,
    xi: f64,
    gain_error_db: f64,
    leak: f64,
    ground_leak: f64,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// A matrix from its rows, `shape` checked when given.
fn matrix(rows: &[Vec<f64>], shape: Option<(usize, usize)>, what: &str) -> Result<DMatrix<f64>, String> {
    let (n, m) = (rows.len(), rows.first().map_or(0, Vec::len));
    if let Some(k) = rows.iter().position(|r| r.len() != m) {
        return Err(format!("{what}: row {} has {} entries, row 1 has {m}", k + 1, rows[k].len()));
    }
    if let Some((r, c)) = shape.filter(|&s| s != (n, m)) {
        return Err(format!("{what} is {n}x{m}, it must be {r}x{c}"));
    }
    let out = DMatrix::from_fn(n, m, |i, j| rows[i][j]);
    if let Some(k) = out.iter().position(|x| !x.is_finite()) {
        return Err(format!("{what} has a non-finite entry at row {}, column {}", k % n + 1, k / n + 1));
    }
    Ok(out)
}

fn mapping_text(m: &Mapping) -> MappingText {
    MappingText {
        inputs: m.inputs.clone(),
        outputs: m.outputs.clone(),
        matrix: rows(&m.matrix),
        condition: m.condition,
    }
}

fn mapping(text: MappingText, what: &str) -> Result<Mapping, String> {
    let shape = (text.outputs.len(), text.inputs.len());
    let matrix = matrix(&text.matrix, Some(shape), &format!("{what}.matrix"))?;
    Ok(Mapping { inputs: text.inputs, outputs: text.outputs, matrix, condition: text.condition })
}

impl GeometryData {
    pub fn to_json(&self) -> String {
        let g = &self.geometry;
        let text = GeometryText {
            format: FORMAT.into(),
            version: VERSION,
            description: self.description.clone(),
            seismometers: g.seismometers.as_ref().map(mapping_text),
            interferometers: g.interferometers.as_ref().map(mapping_text),
            vibisio_actuators: g.vibisio_actuators.as_ref().map(mapping_text),
            mplat_actuators: g.mplat_actuators.as_ref().map(mapping_text),
            vibisio_mass: self.vibisio_mass.as_ref().map(rows),
            mplat_mass: self.mplat_mass.as_ref().map(rows),
            wrench_estimate: self.wrench_estimate.as_ref().map(|e| {
                let m = mapping_text(&e.mapping);
                EstimateText {
                    inputs: m.inputs,
                    outputs: m.outputs,
                    matrix: m.matrix,
                    condition: m.condition,
                    xi: e.xi,
                    gain_error_db: e.gain_error_db,
                    leak: e.leak,
                    ground_leak: e.ground_leak,
                }
            }),
        };
        // Serialising plain numbers and strings cannot fail.
        serde_json::to_string_pretty(&text).unwrap_or_default() + "\n"
    }

    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        mvms_files::write_atomically(path, self.to_json().as_bytes())
    }

    /// Parses a geometry file; `path` only names it in errors.
    pub fn parse(text: &str, path: &str) -> Result<GeometryData, GeometryFileError> {
        let parsed: GeometryText = serde_json::from_str(text).map_err(|e| GeometryFileError::Syntax {
            path: path.into(),
            line: e.line(),
            column: e.column(),
            reason: e.to_string(),
        })?;
        let content = |reason: String| GeometryFileError::Content { path: path.into(), reason };
        if parsed.format != FORMAT || parsed.version != VERSION {
            return Err(content(format!(
                "format {:?} version {}: this reader takes {FORMAT:?} version {VERSION}",
                parsed.format, parsed.version
            )));
        }
        let optional = |m: Option<MappingText>, what: &str| m.map(|m| mapping(m, what)).transpose();
        let mass = |m: Option<Vec<Vec<f64>>>, what: &str| m.map(|m| matrix(&m, Some((6, 6)), what)).transpose();
        Ok(GeometryData {
            description: parsed.description,
            geometry: Geometry {
                seismometers: optional(parsed.seismometers, "seismometers").map_err(content)?,
                interferometers: optional(parsed.interferometers, "interferometers").map_err(content)?,
                vibisio_actuators: optional(parsed.vibisio_actuators, "vibisio_actuators").map_err(content)?,
                mplat_actuators: optional(parsed.mplat_actuators, "mplat_actuators").map_err(content)?,
            },
            vibisio_mass: mass(parsed.vibisio_mass, "vibisio_mass").map_err(content)?,
            mplat_mass: mass(parsed.mplat_mass, "mplat_mass").map_err(content)?,
            wrench_estimate: parsed
                .wrench_estimate
                .map(|e| {
                    let text =
                        MappingText { inputs: e.inputs, outputs: e.outputs, matrix: e.matrix, condition: e.condition };
                    mapping(text, "wrench_estimate").map(|mapping| WrenchEstimate {
                        mapping,
                        xi: e.xi,
                        gain_error_db: e.gain_error_db,
                        leak: e.leak,
                        ground_leak: e.ground_leak,
                    })
                })
                .transpose()
                .map_err(content)?,
        })
    }

    pub fn read(path: &Path) -> Result<GeometryData, GeometryFileError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| GeometryFileError::Read { path: name.clone(), reason: e.to_string() })?;
        Self::parse(&text, &name)
    }
}
