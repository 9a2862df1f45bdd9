//! The error of the structural layer.

use crate::lti::LtiError;
use crate::validate::InvalidValue;

/// Why a structural model could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StructureError {
    #[error("parameter {name} = {value} {reason}")]
    Parameter { name: &'static str, value: f64, reason: &'static str },
    #[error(transparent)]
    Lti(#[from] LtiError),
    /// A structural matrix was refused or could not be factorised.
    #[error("{matrix}: {source}")]
    Matrix { matrix: &'static str, source: crate::sparse::SparseError },
    #[error("the eigensolver did not converge: {0}")]
    NotConverged(String),
    /// An interface (boundary) DoF set that a reduction cannot use.
    #[error("interface DoFs: {0}")]
    Interface(String),
}

/// A number the physics refused (validate.rs) is a parameter error that names it.
impl From<InvalidValue> for StructureError {
    fn from(e: InvalidValue) -> Self {
        StructureError::Parameter { name: e.name, value: e.value, reason: e.requirement.text() }
    }
}
