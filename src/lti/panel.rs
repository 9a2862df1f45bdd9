//! y += M x for the modal form's step matrices, laid out so that one step streams every byte of
//! M that is not an exact zero once, and keeps the partial sums of y in registers.
//!
//! The rows of M are grouped by the columns they read (their entries that are not exactly
//! zero): in the modal form of a structure in force mode, for example, a velocity output reads
//! the modal velocities only and a displacement output the modal displacements only, so each
//! group stores half of the columns. A group is cut into panels of at most [`PANEL_ROWS`]
//! rows; a panel holds, column after column and contiguous, its rows' entries in the columns
//! its group reads, its height padded with zeros to a multiple of four (one 256-bit vector).
//! Rows that read fewer than [`LANES`] columns alike are gathered into one group with the
//! union of their columns, so that padding never costs more than the zeros it skips.
//!
//! A step walks each panel once from its first column to its last, with the panel's partial
//! sums held in at most eight vector registers: no y is loaded or stored between columns, and
//! no cache line of M is read twice. A column-major matrix walked four columns at a time (the
//! kernel this replaced) loaded and stored y once per four columns, read every exact zero, and,
//! for a height that is not a multiple of eight, fetched the cache lines at the ends of every
//! column twice.
//!
//! The result is the bits of the plain loop `for j { for i { y_i = fma(m_ij, x_j, y_i) } }`
//! over the entries that are not zero: each y_i adds its terms in column order, one fused
//! multiply-add each. Which rows are in flight together changes, never the order within a
//! row. A skipped exact zero adds nothing (for the finite inputs an FMU accepts) but might
//! turn a -0 into +0. That is what keeps the modal stepping's outputs identical to the
//! column-major kernel's, on every CPU and vector width.

use nalgebra::DMatrix;

/// The most rows a panel holds: 32 doubles are eight AVX2 registers of partial sums, which
/// leaves registers for the broadcast x_j and the loads, and eight independent FMA chains
/// cover the FMA latency (four or five cycles, two units) on current x86 cores.
pub const PANEL_ROWS: usize = 32;
/// The height of a panel is rounded up to this (one AVX2 register of f64).
const LANES: usize = 4;

/// One panel: some rows of M over the columns their group reads.
#[derive(Debug, Clone, PartialEq)]
struct Panel {
    /// The rows of M (and of y) it holds, in order.
    rows: Vec<usize>,
    /// The columns of M (and of x) it reads, in order.
    columns: Vec<usize>,
    /// `rows.len()` rounded up to a multiple of [`LANES`].
    height: usize,
    /// Where its `height * columns.len()` values start.
    offset: usize,
}

/// A matrix packed for [`PanelMatrix::accumulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct PanelMatrix {
    rows: usize,
    columns: usize,
    values: Vec<f64>,
    panels: Vec<Panel>,
}

/// The rows of `matrix` grouped by the columns they read, each group with those columns, in
/// order of their first row; rows that read nothing are in no group.
fn groups(matrix: &DMatrix<f64>) -> Vec<(Vec<usize>, Vec<usize>)> {
    let (rows, columns) = matrix.shape();
    let mut alike: Vec<(Vec<usize>, Vec<usize>)> = Vec::new();
    for i in 0..rows {
        let support: Vec<usize> = (0..columns).filter(|&j| matrix[(i, j)] != 0.0).collect();
        if support.is_empty() {
            continue;
        }
        match alike.iter_mut().find(|(_, s)| *s == support) {
            Some((members, _)) => members.push(i),
            None => alike.push((vec![i], support)),
        }
    }
    // Groups too small to fill a vector share one panel over the union of their columns.
    let (mut kept, small): (Vec<_>, Vec<_>) = alike.into_iter().partition(|(members, _)| members.len() >= LANES);
    if !small.is_empty() {
        let mut members: Vec<usize> = small.iter().flat_map(|(m, _)| m.iter().copied()).collect();
        members.sort_unstable();
        let mut union: Vec<usize> = small.iter().flat_map(|(_, s)| s.iter().copied()).collect();
        union.sort_unstable();
        union.dedup();
        kept.push((members, union));
    }
    kept
}

impl PanelMatrix {
    /// Packs `matrix`.
    pub fn new(matrix: &DMatrix<f64>) -> Self {
        let (rows, columns) = matrix.shape();
        let mut values = Vec::new();
        let mut panels = Vec::new();
        for (members, support) in groups(matrix) {
            for chunk in members.chunks(PANEL_ROWS) {
                let height = chunk.len().div_ceil(LANES) * LANES;
                let offset = values.len();
                for &j in &support {
                    values.extend((0..height).map(|r| chunk.get(r).map_or(0.0, |&i| matrix[(i, j)])));
                }
                panels.push(Panel { rows: chunk.to_vec(), columns: support.clone(), height, offset });
            }
        }
        PanelMatrix { rows, columns, values, panels }
    }

    /// Packs [left, right]: a product over the state and the inputs side by side.
    pub fn side_by_side(left: &DMatrix<f64>, right: &DMatrix<f64>) -> Self {
        let (rows, n, m) = (left.nrows(), left.ncols(), right.ncols());
        debug_assert_eq!(right.nrows(), rows);
        let mut joined = DMatrix::zeros(rows, n + m);
        joined.columns_mut(0, n).copy_from(left);
        joined.columns_mut(n, m).copy_from(right);
        Self::new(&joined)
    }

    /// The bytes one [`PanelMatrix::accumulate`] reads of the matrix (padding included).
    pub fn bytes(&self) -> usize {
        self.values.len() * std::mem::size_of::<f64>()
    }

    /// y += M x, each y_i summing its terms in column order with one rounding each.
    ///
    /// # Panics
    /// When `y` does not have M's rows or `x` its columns (a programming error: the callers
    /// size both from the same system).
    pub fn accumulate(&self, y: &mut [f64], x: &[f64]) {
        assert!(y.len() == self.rows && x.len() == self.columns, "PanelMatrix::accumulate: wrong lengths");
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                // SAFETY: the CPU has AVX2 and FMA, checked just above.
                unsafe { self.accumulate_avx2(y, x) };
                return;
            }
        }
        self.accumulate_portable(y, x)
    }

    /// The panels through AVX2 registers: one accumulator of four rows per register, at most
    /// eight, so that the partial sums never leave the registers between columns.
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn accumulate_avx2(&self, y: &mut [f64], x: &[f64]) {
        for panel in &self.panels {
            let values = &self.values[panel.offset..panel.offset + panel.height * panel.columns.len()];
            // One instance per number of registers: a fixed-size array of accumulators, indexed
            // by constants only, which the compiler keeps in registers.
            match panel.height / LANES {
                1 => avx2::panel::<1>(panel, values, y, x),
                2 => avx2::panel::<2>(panel, values, y, x),
                3 => avx2::panel::<3>(panel, values, y, x),
                4 => avx2::panel::<4>(panel, values, y, x),
                5 => avx2::panel::<5>(panel, values, y, x),
                6 => avx2::panel::<6>(panel, values, y, x),
                7 => avx2::panel::<7>(panel, values, y, x),
                _ => avx2::panel::<8>(panel, values, y, x),
            }
        }
    }

    /// The plain loop, row by row: the reference the vector kernel reproduces, and the kernel
    /// on a CPU without AVX2.
    fn accumulate_portable(&self, y: &mut [f64], x: &[f64]) {
        for panel in &self.panels {
            let values = &self.values[panel.offset..panel.offset + panel.height * panel.columns.len()];
            for (r, &i) in panel.rows.iter().enumerate() {
                let mut sum = y[i];
                for (c, &j) in panel.columns.iter().enumerate() {
                    sum = values[c * panel.height + r].mul_add(x[j], sum);
                }
                y[i] = sum;
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{Panel, LANES};
    use std::arch::x86_64::{_mm256_fmadd_pd, _mm256_loadu_pd, _mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd};

    /// One panel of `V` registers (4 V rows): y[rows] += values x[columns].
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA; `panel.height` is 4 V and `values` holds
    /// `panel.height * panel.columns.len()` values.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn panel<const V: usize>(panel: &Panel, values: &[f64], y: &mut [f64], x: &[f64]) {
        debug_assert_eq!(panel.height, V * LANES);
        debug_assert_eq!(values.len(), panel.height * panel.columns.len());
        // A full panel of consecutive rows (the common case: a dense matrix) loads and stores
        // its rows of y directly; any other gathers them, padded with zeros.
        let first = panel.rows[0];
        let direct = panel.rows.len() == V * LANES && panel.rows[V * LANES - 1] == first + V * LANES - 1;
        let mut start = [[0.0f64; LANES]; V];
        let mut sums = [_mm256_setzero_pd(); V];
        if direct {
            let rows = &y[first..first + V * LANES];
            for (v, sum) in sums.iter_mut().enumerate() {
                *sum = _mm256_loadu_pd(rows.as_ptr().add(v * LANES));
            }
        } else {
            for (r, &i) in panel.rows.iter().enumerate() {
                start[r / LANES][r % LANES] = y[i];
            }
            for (v, sum) in sums.iter_mut().enumerate() {
                *sum = _mm256_loadu_pd(start[v].as_ptr());
            }
        }
        let mut column = values.as_ptr();
        for &j in &panel.columns {
            let xj = _mm256_set1_pd(x[j]);
            for (v, sum) in sums.iter_mut().enumerate() {
                // SAFETY: `column` walks `values` in steps of 4 V, one step per column.
                *sum = _mm256_fmadd_pd(_mm256_loadu_pd(column.add(v * LANES)), xj, *sum);
            }
            column = column.add(V * LANES);
        }
        if direct {
            let rows = &mut y[first..first + V * LANES];
            for (v, sum) in sums.iter().enumerate() {
                _mm256_storeu_pd(rows.as_mut_ptr().add(v * LANES), *sum);
            }
        } else {
            for (v, sum) in sums.iter().enumerate() {
                _mm256_storeu_pd(start[v].as_mut_ptr(), *sum);
            }
            for (r, &i) in panel.rows.iter().enumerate() {
                y[i] = start[r / LANES][r % LANES];
            }
        }
    }
}

/// The rows of an observation [C, D] that a reader wants, packed on their own: the other rows
/// are zeroed before packing, so they fall in no group and a product leaves them as they were.
/// Each wanted row adds the same terms in the same order as in the whole matrix's product (see
/// the module's comment), so its bits are the same; the rows not wanted cost nothing.
#[derive(Debug, Clone)]
pub struct RowSelection {
    rows: Vec<usize>,
    packed: PanelMatrix,
}

impl RowSelection {
    /// `rows` of [`left`, `right`] (indices past the last row are ignored).
    pub fn new(left: &DMatrix<f64>, right: &DMatrix<f64>, rows: &[usize]) -> Self {
        let wanted: Vec<usize> = rows.iter().copied().filter(|&r| r < left.nrows()).collect();
        let keep = |matrix: &DMatrix<f64>| {
            let mut kept = DMatrix::zeros(matrix.nrows(), matrix.ncols());
            for &r in &wanted {
                kept.set_row(r, &matrix.row(r));
            }
            kept
        };
        RowSelection { packed: PanelMatrix::side_by_side(&keep(left), &keep(right)), rows: wanted }
    }

    /// y_r = the product's row r, for the selected rows r; the others keep their values.
    pub fn product(&self, y: &mut [f64], x: &[f64]) {
        for &r in &self.rows {
            y[r] = 0.0;
        }
        self.packed.accumulate(y, x);
    }

    pub fn bytes(&self) -> usize {
        self.packed.bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A matrix with exact zeros in a pattern (every `zero_every`-th entry), so that rows
    /// read different columns.
    fn sample(rows: usize, columns: usize, zero_every: usize) -> DMatrix<f64> {
        DMatrix::from_fn(rows, columns, |i, j| {
            if (i + 2 * j) % zero_every == 0 {
                0.0
            } else {
                ((i * 7919 + j * 104729) % 1000) as f64 / 997.0 - 0.5
            }
        })
    }

    /// The plain loop the panels must reproduce bit for bit.
    fn plain(y: &mut [f64], matrix: &DMatrix<f64>, x: &[f64]) {
        for (j, &xj) in x.iter().enumerate() {
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = matrix[(i, j)].mul_add(xj, *yi);
            }
        }
    }

    #[test]
    fn a_row_selection_forms_its_rows_with_the_whole_products_bits_and_leaves_the_rest() {
        let (left, right) = (sample(19, 40, 3), sample(19, 6, 5));
        let x: Vec<f64> = (0..46).map(|j| ((j * 7 + 3) as f64 * 0.37).sin()).collect();
        let mut whole = vec![0.0; 19];
        PanelMatrix::side_by_side(&left, &right).accumulate(&mut whole, &x);
        let rows = [0, 4, 5, 11, 18, 25];
        let mut picked = vec![7.5; 19];
        let selection = RowSelection::new(&left, &right, &rows);
        selection.product(&mut picked, &x);
        selection.product(&mut picked, &x);
        for r in 0..19 {
            let expected = if rows.contains(&r) { whole[r] } else { 7.5 };
            assert_eq!(picked[r].to_bits(), expected.to_bits(), "row {r}");
        }
        assert!(selection.bytes() < PanelMatrix::side_by_side(&left, &right).bytes());
    }

    #[test]
    fn every_height_gives_the_bits_of_the_plain_loop() {
        for rows in [1, 3, 4, 5, 31, 32, 33, 57, 64, 222] {
            let columns = 13;
            let matrix = DMatrix::from_fn(rows, columns, |i, j| ((i * 7919 + j * 104729) % 1000) as f64 / 997.0 - 0.5);
            let x: Vec<f64> = (0..columns).map(|k| (k as f64 * 0.7).sin()).collect();
            let start: Vec<f64> = (0..rows).map(|i| 0.25 - i as f64 * 1e-3).collect();
            let (mut packed, mut reference) = (start.clone(), start.clone());
            let panels = PanelMatrix::new(&matrix);
            panels.accumulate(&mut packed, &x);
            plain(&mut reference, &matrix, &x);
            assert!(packed.iter().zip(&reference).all(|(a, b)| a.to_bits() == b.to_bits()), "rows {rows}");
            let mut portable = start.clone();
            panels.accumulate_portable(&mut portable, &x);
            assert!(portable.iter().zip(&reference).all(|(a, b)| a.to_bits() == b.to_bits()), "rows {rows}");
            // No entry is zero: one group, every column.
            // No entry is zero: one group over every column, each panel padded to four rows.
            assert_eq!(panels.bytes(), 8 * columns * (rows.div_ceil(LANES) * LANES));
        }
    }

    #[test]
    fn rows_that_read_some_columns_store_only_those_and_give_the_same_bits() {
        // Interleaved: 24 rows on the even columns (displacements), 8 on the odd ones
        // (velocities), 16 on every column, 8 on column 3 alone; then 6 on every column, 2 on
        // column 5 alone (a group too small for a vector, packed with the union of its
        // columns), and 5 that read nothing.
        let (rows, columns) = (69, 30);
        let pattern = |i: usize, j: usize| match i {
            64.. => false,
            62..=63 => j == 5,
            56..=61 => true,
            _ => match i % 7 {
                0..=2 => j.is_multiple_of(2),
                3 => !j.is_multiple_of(2),
                4 | 5 => true,
                _ => j == 3,
            },
        };
        let matrix = DMatrix::from_fn(rows, columns, |i, j| {
            if pattern(i, j) {
                ((i * 7919 + j * 104729) % 1000) as f64 / 997.0 - 0.5
            } else {
                0.0
            }
        });
        let x: Vec<f64> = (0..columns).map(|k| (k as f64 * 0.3).cos()).collect();
        let start: Vec<f64> = (0..rows).map(|i| i as f64 * 1e-2 - 0.3).collect();
        let (mut packed, mut reference) = (start.clone(), start.clone());
        let panels = PanelMatrix::new(&matrix);
        panels.accumulate(&mut packed, &x);
        plain(&mut reference, &matrix, &x);
        assert!(packed.iter().zip(&reference).all(|(a, b)| a.to_bits() == b.to_bits()));
        let nonzero = matrix.iter().filter(|&&m| m != 0.0).count();
        assert!(panels.bytes() < 8 * (nonzero + nonzero / 4), "{} bytes for {nonzero} entries", panels.bytes());
    }

    #[test]
    fn an_empty_matrix_changes_nothing() {
        let panels = PanelMatrix::new(&DMatrix::zeros(3, 0));
        let mut y = [1.0, 2.0, 3.0];
        panels.accumulate(&mut y, &[]);
        assert_eq!(y, [1.0, 2.0, 3.0]);
        PanelMatrix::new(&DMatrix::zeros(0, 4)).accumulate(&mut [], &[1.0; 4]);
    }
}
/// `cargo test --release --lib time_the_kernel -- --ignored --nocapture`: the kernel alone on
/// dense matrices of the full plant's shapes (for profiling; benches/cb_step.rs is the
/// benchmark).
#[cfg(test)]
#[test]
#[ignore]
fn time_the_kernel() {
    for (rows, columns) in [(57usize, 231usize), (210, 21)] {
        let matrix = DMatrix::from_fn(rows, columns, |i, j| ((i * 7919 + j * 104729) % 1000) as f64 / 997.0 - 0.5);
        let panels = PanelMatrix::new(&matrix);
        let x: Vec<f64> = (0..columns).map(|k| (k as f64 * 0.3).cos()).collect();
        let mut y = vec![0.0; rows];
        let begin = std::time::Instant::now();
        for _ in 0..100_000 {
            panels.accumulate(&mut y, &x);
            std::hint::black_box(&mut y);
        }
        eprintln!("{rows}x{columns}: {:.1} ns", begin.elapsed().as_secs_f64() / 1e5 * 1e9);
    }
}
