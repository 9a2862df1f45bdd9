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
    /// The file is readable, but which matrix of it is meant is not (`io::matrix_file`).
    #[error("{path}: {reason}")]
    Choice { path: String, reason: String },
}

impl MatrixFileError {
    pub fn format(path: &str, location: impl Into<String>, reason: impl Into<String>) -> Self {
        MatrixFileError::Format { path: path.into(), location: location.into(), reason: reason.into() }
    }
}

pub(crate) fn read_bytes(path: &std::path::Path) -> Result<Vec<u8>, MatrixFileError> {
    std::fs::read(path).map_err(|e| MatrixFileError::Read { path: path.display().to_string(), reason: e.to_string() })
}

/// The largest row or column count any reader accepts: well above a full finite-element model
/// of the facility (113,000 DoFs at the finest mesh the project builds), and small enough that
/// nothing sized by a dimension can exhaust memory. A file that announces more is refused.
pub const MAX_DIMENSION: usize = 1_000_000;

/// The largest number of bytes a compressed element of a MAT-file may inflate to (a dense
/// 5,000 x 5,000 matrix is 200 MB).
pub const MAX_INFLATED_BYTES: u64 = 256 << 20;

/// Refuses a matrix size above [`MAX_DIMENSION`], naming the file and the place.
pub(crate) fn check_dimensions(path: &str, location: &str, rows: usize, cols: usize) -> Result<(), MatrixFileError> {
    if rows > MAX_DIMENSION || cols > MAX_DIMENSION {
        return Err(MatrixFileError::format(
            path,
            location,
            format!("a {rows} x {cols} matrix is larger than the {MAX_DIMENSION} rows and columns a reader accepts"),
        ));
    }
    Ok(())
}
