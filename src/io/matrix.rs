//! What the structural matrix readers return: a sparse matrix as (row, column, value) triplets,
//! and the error every reader uses, which names the file, where in it, and the problem.

use nalgebra::DMatrix;

/// A real matrix of `rows` x `cols` with the listed entries (zero-based; duplicates add up, as
/// in every sparse assembly). Symmetric storage is expanded: both triangles are listed.
#[derive(Debug, Clone, PartialEq)]
pub struct Triplets {
    pub rows: usize,
    pub cols: usize,
    pub entries: Vec<(usize, usize, f64)>,
}

impl Triplets {
    pub fn new(rows: usize, cols: usize) -> Self {
        Triplets { rows, cols, entries: Vec::new() }
    }

    pub fn to_dense(&self) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.rows, self.cols);
        for &(i, j, v) in &self.entries {
            m[(i, j)] += v;
        }
        m
    }

    pub fn from_dense(m: &DMatrix<f64>) -> Self {
        let mut t = Triplets::new(m.nrows(), m.ncols());
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                if m[(i, j)] != 0.0 {
                    t.entries.push((i, j, m[(i, j)]));
                }
            }
        }
        t
    }
}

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
