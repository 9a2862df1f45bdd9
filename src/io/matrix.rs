//! What the structural matrix readers share: they return [`Triplets`], and the error every
//! reader uses names the file, where in it, and the problem.

pub use crate::sparse::Triplets;

/// Why a matrix file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MatrixFileError {
    #[error("{path}: cannot read it: {reason}")]
    Read { path: String, reason: String },
    /// `location` is "line 12", "record 3", "byte 1024" or similar.
    #[error("{path}: {location}: {reason}")]
    Format { path: String, location: String, reason: String },
}

impl MatrixFileError {
    pub fn format(path: &str, location: impl Into<String>, reason: impl Into<String>) -> Self {
        MatrixFileError::Format { path: path.into(), location: location.into(), reason: reason.into() }
    }
}

pub(crate) fn read_bytes(path: &std::path::Path) -> Result<Vec<u8>, MatrixFileError> {
    std::fs::read(path).map_err(|e| MatrixFileError::Read { path: path.display().to_string(), reason: e.to_string() })
}
