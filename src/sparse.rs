//! A sparse real matrix as (row, column, value) triplets: what the FE assembly produces and the
//! matrix readers return, before it is converted for a solver.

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

