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

/// Why a sparse matrix was refused or could not be factorised.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SparseError {
    /// Rows and columns are shown 1-based, as the matrix files count them.
    #[error("entry ({}, {}) lies outside the {rows} x {cols} matrix (rows and columns from 1)", .row + 1, .col + 1)]
    OutOfBounds { row: usize, col: usize, rows: usize, cols: usize },
    #[error("entry ({}, {}) is {value}, not a finite number (rows and columns from 1)", .row + 1, .col + 1)]
    NotFinite { row: usize, col: usize, value: f64 },
    #[error("the matrix is {rows} x {cols}; this needs a square matrix")]
    NotSquare { rows: usize, cols: usize },
    #[error("the matrix is not positive definite: the Cholesky factorisation met a pivot that is not positive")]
    NotPositiveDefinite,
    #[error("not enough memory for the sparse matrix")]
    OutOfMemory,
    /// The factorisation failed for another reason than a pivot (faer's own words).
    #[error("the sparse Cholesky factorisation failed: {0} (is the matrix singular, or a mechanism?)")]
    Factorisation(String),
}

/// A sparse real matrix in compressed columns (faer's `SparseColMat`), for products and
/// factorisations of the structural matrices. Duplicate triplets are summed on conversion.
#[derive(Debug, Clone)]
pub struct SparseMatrix {
    inner: faer::sparse::SparseColMat<usize, f64>,
}

impl SparseMatrix {
    pub fn from_triplets(triplets: &Triplets) -> Result<Self, SparseError> {
        let (rows, cols) = (triplets.rows, triplets.cols);
        let mut entries = Vec::with_capacity(triplets.entries.len());
        for &(row, col, value) in &triplets.entries {
            if row >= rows || col >= cols {
                return Err(SparseError::OutOfBounds { row, col, rows, cols });
            }
            if !value.is_finite() {
                return Err(SparseError::NotFinite { row, col, value });
            }
            entries.push(faer::sparse::Triplet::new(row, col, value));
        }
        let inner = faer::sparse::SparseColMat::try_new_from_triplets(rows, cols, &entries)
            .map_err(|_| SparseError::OutOfMemory)?;
        Ok(SparseMatrix { inner })
    }

    pub fn nrows(&self) -> usize {
        self.inner.nrows()
    }

    pub fn ncols(&self) -> usize {
        self.inner.ncols()
    }

    /// Stored entries (after duplicates are summed).
    pub fn nnz(&self) -> usize {
        self.inner.val().len()
    }

    /// Columns as (row indices, values), in order.
    fn columns(&self) -> impl Iterator<Item = (&[usize], &[f64])> {
        let (pointers, rows, values) =
            (self.inner.symbolic().col_ptr(), self.inner.symbolic().row_idx(), self.inner.val());
        pointers.windows(2).map(move |w| (&rows[w[0]..w[1]], &values[w[0]..w[1]]))
    }

    /// y = A x for every column of x.
    pub fn mul_dense(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        assert_eq!(
            x.nrows(),
            self.ncols(),
            "product of a {} x {} sparse matrix with {} rows",
            self.nrows(),
            self.ncols(),
            x.nrows()
        );
        let mut y = DMatrix::zeros(self.nrows(), x.ncols());
        for k in 0..x.ncols() {
            let (source, target) = (x.column(k), &mut y.column_mut(k));
            for (j, (rows, values)) in self.columns().enumerate() {
                let xj = source[j];
                if xj != 0.0 {
                    for (&i, &a) in rows.iter().zip(values) {
                        target[i] += a * xj;
                    }
                }
            }
        }
        y
    }

    /// sqrt of the sum of the squared entries.
    pub fn frobenius_norm(&self) -> f64 {
        self.inner.val().iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    /// y = A x for one vector, into a buffer (no allocation).
    pub fn mul_vector(&self, x: &[f64], y: &mut [f64]) {
        assert!(
            x.len() == self.ncols() && y.len() == self.nrows(),
            "product of a {} x {} sparse matrix with a vector of {}",
            self.nrows(),
            self.ncols(),
            x.len()
        );
        y.fill(0.0);
        for ((rows, values), &xj) in self.columns().zip(x) {
            if xj != 0.0 {
                for (&i, &a) in rows.iter().zip(values) {
                    y[i] += a * xj;
                }
            }
        }
    }

    /// The largest |A - A^T| entry relative to the largest |A| entry (0 for a symmetric matrix).
    pub fn asymmetry(&self) -> f64 {
        let mut difference: std::collections::HashMap<(usize, usize), f64> = std::collections::HashMap::new();
        let mut largest = 0.0f64;
        for (j, (rows, values)) in self.columns().enumerate() {
            for (&i, &a) in rows.iter().zip(values) {
                largest = largest.max(a.abs());
                if i != j {
                    let (key, sign) = if i < j { ((i, j), 1.0) } else { ((j, i), -1.0) };
                    *difference.entry(key).or_insert(0.0) += sign * a;
                }
            }
        }
        let worst = difference.values().fold(0.0f64, |m, d| m.max(d.abs()));
        if largest > 0.0 {
            worst / largest
        } else {
            0.0
        }
    }

    /// The sparse Cholesky factorisation A = L L^T of a symmetric positive definite matrix,
    /// with faer's fill-reducing (AMD) ordering; only the lower triangle is read.
    pub fn cholesky(&self) -> Result<SparseCholesky, SparseError> {
        if self.nrows() != self.ncols() {
            return Err(SparseError::NotSquare { rows: self.nrows(), cols: self.ncols() });
        }
        let llt = self.inner.sp_cholesky(faer::Side::Lower).map_err(|e| match e {
            faer::sparse::linalg::LltError::Numeric(_) => SparseError::NotPositiveDefinite,
            faer::sparse::linalg::LltError::Generic(e) => SparseError::Factorisation(e.to_string()),
        })?;
        Ok(SparseCholesky { llt, size: self.nrows() })
    }
}

/// A sparse Cholesky factorisation, reused for many right-hand sides.
#[derive(Debug, Clone)]
pub struct SparseCholesky {
    llt: faer::sparse::linalg::solvers::Llt<usize, f64>,
    size: usize,
}

impl SparseCholesky {
    pub fn size(&self) -> usize {
        self.size
    }

    /// Overwrites every column b of `rhs` with A^-1 b.
    pub fn solve_in_place(&self, rhs: &mut DMatrix<f64>) {
        use faer::linalg::solvers::Solve;
        assert_eq!(
            rhs.nrows(),
            self.size,
            "right-hand side of {} rows for a {} x {} factorisation",
            rhs.nrows(),
            self.size,
            self.size
        );
        let (rows, cols) = rhs.shape();
        if cols == 0 {
            return;
        }
        let view = faer::MatMut::from_column_major_slice_mut(rhs.as_mut_slice(), rows, cols);
        self.llt.solve_in_place(view);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1D Laplacian plus a diagonal shift: its Cholesky solve against nalgebra's dense one,
    /// the product against the dense product, and the refusals.
    #[test]
    fn cholesky_solve_and_product_agree_with_dense_algebra() {
        let n = 40;
        let mut t = Triplets::new(n, n);
        for i in 0..n {
            t.entries.push((i, i, 2.5));
            if i + 1 < n {
                t.entries.push((i, i + 1, -1.0));
                t.entries.push((i + 1, i, -1.0));
            }
        }
        t.entries.push((3, 3, 0.25)); // a duplicate, summed
        let sparse = SparseMatrix::from_triplets(&t).unwrap();
        let dense = t.to_dense();
        assert_eq!(sparse.nnz(), 3 * n - 2);
        assert_eq!(sparse.asymmetry(), 0.0);
        let b = DMatrix::from_fn(n, 3, |i, j| ((i * 7 + j * 3) % 11) as f64 - 5.0);
        assert!((sparse.mul_dense(&b) - &dense * &b).amax() < 1e-13);
        let mut y = vec![0.0; n];
        sparse.mul_vector(b.column(1).as_slice(), &mut y);
        assert!((nalgebra::DVector::from_vec(y) - &dense * b.column(1)).amax() < 1e-13);
        let mut x = b.clone();
        sparse.cholesky().unwrap().solve_in_place(&mut x);
        let expected = dense.clone().cholesky().unwrap().solve(&b);
        assert!((&x - expected).amax() < 1e-12 * x.amax());

        let mut indefinite = t.clone();
        indefinite.entries.push((20, 20, -10.0));
        assert_eq!(
            SparseMatrix::from_triplets(&indefinite).unwrap().cholesky().unwrap_err(),
            SparseError::NotPositiveDefinite
        );
        let mut outside = t.clone();
        outside.entries.push((n, 0, 1.0));
        assert!(matches!(SparseMatrix::from_triplets(&outside), Err(SparseError::OutOfBounds { row, .. }) if row == n));
        let mut nan = t.clone();
        nan.entries.push((1, 2, f64::NAN));
        assert!(SparseMatrix::from_triplets(&nan).unwrap_err().to_string().contains("(2, 3)"));
        let mut skew = t;
        skew.entries.push((0, 5, 0.5));
        assert!((SparseMatrix::from_triplets(&skew).unwrap().asymmetry() - 0.5 / 2.75).abs() < 1e-15);
    }
}
