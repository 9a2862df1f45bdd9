//! The structural plant data that the `MvmsCB` and `MvmsCondensedCB` FMUs read from their
//! resources/ (and that `mvms export-plant` writes): mass, stiffness and optional damping
//! matrices, which rows are tied to the ground in each direction, which are modal, and named
//! *ports*. A port is a vector over the DoFs used both ways: as the pattern of a force input
//! (a unit force at a point along a direction; +1 on an actuator's coil and -1 on its body) and,
//! transposed, as an observation (the displacement at that point, or the coil-to-body
//! displacement of that actuator). Collocated inputs and outputs share a port by reciprocity.
//!
//! The file format is io/plant_data.rs; [`PlantData::check`] runs at every read.

use nalgebra::{DMatrix, DVector};

/// Relative asymmetry |a_ij - a_ji| / max |a| accepted in a plant file. The writer stores
/// exactly symmetric matrices, so anything above rounding means the file is not ours or is
/// damaged.
pub const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// The rows that move with the ground along one direction.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundGroup {
    /// "x", "y" or "z" for the facility's ground; any name for a user's plant.
    pub name: String,
    pub rows: Vec<usize>,
}

/// A named vector over the DoFs (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Port {
    pub name: String,
    pub vector: DVector<f64>,
}

/// The data of one structural plant.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantData {
    pub mass: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    pub damping: Option<DMatrix<f64>>,
    pub ground: Vec<GroundGroup>,
    /// Rows that are modal coordinates of a Craig-Bampton model (damped by the
    /// fixed-interface modal damping of [2.2]).
    pub modal: Vec<usize>,
    pub ports: Vec<Port>,
    pub description: String,
    /// (parameter name, start value) that replace the FMU's own start values.
    pub defaults: Vec<(String, f64)>,
    /// Eigen-decompositions of the coupled components of the plant's system matrix for the
    /// settings the writer chose (the FMU's defaults, for each actuator mode and damping
    /// model): an instance whose matrix one of them decomposes takes it instead of computing
    /// it, after checking that it reproduces the matrix (docs/models.md 2.4).
    pub decompositions: Vec<crate::lti::ComponentDecomposition>,
}

/// Why plant data was refused; every message names the file part at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantDataError {
    #[error("{path}: cannot read it: {reason}")]
    Read { path: String, reason: String },
    #[error("not a plant file: {0}")]
    Format(String),
    #[error("matrix {matrix} has a non-finite entry at row {row}, column {column} (1-based)")]
    NotFinite { matrix: &'static str, row: usize, column: usize },
    #[error("matrix {matrix} is not symmetric: entry ({row}, {column}) differs from its transpose by {relative:.2e} of the largest entry (1-based)")]
    NotSymmetric { matrix: &'static str, row: usize, column: usize, relative: f64 },
    #[error("the mass matrix is not positive definite")]
    MassNotPositiveDefinite,
    #[error("{what} names row {row} (1-based), but the plant has {dofs} DoFs")]
    RowOutOfRange { what: String, row: usize, dofs: usize },
    #[error("{0}")]
    Inconsistent(String),
}

/// The first entry of `m` that is not finite, 1-based.
fn check_finite(matrix: &'static str, m: &DMatrix<f64>) -> Result<(), PlantDataError> {
    match m.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) => Err(PlantDataError::NotFinite { matrix, row: k % m.nrows() + 1, column: k / m.nrows() + 1 }),
    }
}

/// The worst asymmetry of a square matrix, refused above [`SYMMETRY_TOLERANCE`] (or `tolerance`).
pub fn check_symmetric(matrix: &'static str, m: &DMatrix<f64>, tolerance: f64) -> Result<(), PlantDataError> {
    let scale = m.amax();
    let mut worst = (0.0, 0, 0);
    for j in 0..m.ncols() {
        for i in 0..j {
            let d = (m[(i, j)] - m[(j, i)]).abs();
            if d > worst.0 {
                worst = (d, i, j);
            }
        }
    }
    let relative = if scale > 0.0 { worst.0 / scale } else { 0.0 };
    if relative > tolerance {
        return Err(PlantDataError::NotSymmetric { matrix, row: worst.1 + 1, column: worst.2 + 1, relative });
    }
    Ok(())
}

impl PlantData {
    pub fn dofs(&self) -> usize {
        self.mass.nrows()
    }

    /// The port called `name`.
    pub fn port(&self, name: &str) -> Option<&Port> {
        self.ports.iter().find(|p| p.name == name)
    }

    /// Every check the FMUs make before they use the data.
    pub fn check(&self) -> Result<(), PlantDataError> {
        let n = self.dofs();
        if n == 0 {
            return Err(PlantDataError::Inconsistent("the plant has no DoFs".into()));
        }
        let mut matrices = vec![("mass", &self.mass), ("stiffness", &self.stiffness)];
        if let Some(c) = &self.damping {
            matrices.push(("damping", c));
        }
        for (name, m) in &matrices {
            if m.nrows() != n || m.ncols() != n {
                return Err(PlantDataError::Inconsistent(format!(
                    "matrix {name} is {}x{}, the mass matrix {n}x{n}",
                    m.nrows(),
                    m.ncols()
                )));
            }
            check_finite(name, m)?;
            check_symmetric(name, m, SYMMETRY_TOLERANCE)?;
        }
        if self.mass.clone().cholesky().is_none() {
            return Err(PlantDataError::MassNotPositiveDefinite);
        }
        let in_range = |what: String, row: usize| {
            if row < n {
                Ok(())
            } else {
                Err(PlantDataError::RowOutOfRange { what, row: row + 1, dofs: n })
            }
        };
        let mut grounded = vec![false; n];
        for group in &self.ground {
            if group.rows.is_empty() {
                return Err(PlantDataError::Inconsistent(format!("ground group {} has no rows", group.name)));
            }
            for &row in &group.rows {
                in_range(format!("ground group {}", group.name), row)?;
                if std::mem::replace(&mut grounded[row], true) {
                    return Err(PlantDataError::Inconsistent(format!("row {} is tied to the ground twice", row + 1)));
                }
            }
        }
        for &row in &self.modal {
            in_range("the modal rows".into(), row)?;
        }
        for (k, port) in self.ports.iter().enumerate() {
            if port.vector.len() != n {
                return Err(PlantDataError::Inconsistent(format!(
                    "port {} has {} entries, the plant {n} DoFs",
                    port.name,
                    port.vector.len()
                )));
            }
            if let Some(row) = port.vector.iter().position(|x| !x.is_finite()) {
                return Err(PlantDataError::Inconsistent(format!(
                    "port {} has a non-finite entry at row {}",
                    port.name,
                    row + 1
                )));
            }
            if self.ports[..k].iter().any(|p| p.name == port.name) {
                return Err(PlantDataError::Inconsistent(format!("port {} is named twice", port.name)));
            }
        }
        if let Some((name, value)) = self.defaults.iter().find(|(_, v)| !v.is_finite()) {
            return Err(PlantDataError::Inconsistent(format!("the default of parameter {name} is {value}")));
        }
        let names: Vec<&str> = self.ground.iter().map(|g| g.name.as_str()).collect();
        if (1..names.len()).any(|k| names[..k].contains(&names[k])) {
            return Err(PlantDataError::Inconsistent("a ground group is named twice".into()));
        }
        Ok(())
    }

    /// The plant with its ground rows held (removed): the structure on a rigid, fixed ground,
    /// as the sensor-mode design of docs/models.md 4 sees it.
    pub fn with_ground_held(&self) -> PlantData {
        let held: Vec<usize> = self.ground.iter().flat_map(|g| g.rows.iter().copied()).collect();
        let keep: Vec<usize> = (0..self.dofs()).filter(|r| !held.contains(r)).collect();
        let new_row = |r: usize| keep.iter().position(|&k| k == r);
        let pick = |m: &DMatrix<f64>| DMatrix::from_fn(keep.len(), keep.len(), |i, j| m[(keep[i], keep[j])]);
        PlantData {
            mass: pick(&self.mass),
            stiffness: pick(&self.stiffness),
            damping: self.damping.as_ref().map(pick),
            ground: Vec::new(),
            modal: self.modal.iter().filter_map(|&r| new_row(r)).collect(),
            ports: self
                .ports
                .iter()
                .map(|p| Port {
                    name: p.name.clone(),
                    vector: DVector::from_iterator(keep.len(), keep.iter().map(|&r| p.vector[r])),
                })
                .collect(),
            description: format!("{} (ground held)", self.description),
            defaults: self.defaults.clone(),
            // Decompositions of the free plant are no use to the held one.
            decompositions: Vec::new(),
        }
    }
}
