//! What receives the recorded values at each recorded communication point: the histories in
//! memory, and the CSV file of `mvms simulate --output`.

use std::path::{Path, PathBuf};

use super::{scratch, CosimError, VariablePath};

/// What receives the recorded values at each recorded communication point.
pub trait Observer {
    fn record(&mut self, time: f64, values: &[f64]) -> Result<(), CosimError>;
}

/// The recorded histories in memory, one column per recorded variable.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    pub names: Vec<VariablePath>,
    pub time: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
}

impl Observer for History {
    fn record(&mut self, time: f64, values: &[f64]) -> Result<(), CosimError> {
        self.time.push(time);
        self.columns.resize(values.len(), Vec::new());
        for (column, &v) in self.columns.iter_mut().zip(values) {
            column.push(v);
        }
        Ok(())
    }
}

/// Hands `inner` the mean of every `every` points it is given, at the time of the last: each
/// point of the interval (t - every h, t] counted once (`mvms simulate --record-mean`,
/// docs/simulate.md). Points left over at the end of a run, fewer than `every`, are dropped.
pub struct IntervalMean<'a> {
    inner: &'a mut dyn Observer,
    every: usize,
    count: usize,
    sums: Vec<f64>,
    means: Vec<f64>,
}

impl<'a> IntervalMean<'a> {
    pub fn new(inner: &'a mut dyn Observer, every: usize) -> Self {
        IntervalMean { inner, every: every.max(1), count: 0, sums: Vec::new(), means: Vec::new() }
    }
}

impl Observer for IntervalMean<'_> {
    fn record(&mut self, time: f64, values: &[f64]) -> Result<(), CosimError> {
        self.sums.resize(values.len(), 0.0);
        for (sum, &value) in self.sums.iter_mut().zip(values) {
            *sum += value;
        }
        self.count += 1;
        if self.count < self.every {
            return Ok(());
        }
        let count = self.every as f64;
        self.means.clear();
        for sum in &mut self.sums {
            self.means.push(*sum / count);
            *sum = 0.0;
        }
        self.count = 0;
        self.inner.record(time, &self.means)
    }
}

/// Writes the recorded values as CSV: `time`, then one column per variable named
/// `Component.variable` (quoted, and guarded against spreadsheet formulas, as `io::csv` does);
/// every number in the shortest form that reads back to the same bits.
///
/// The file is written under a temporary name of its own beside the target and renamed when
/// finished, also after a failed run (then it holds every communication point up to the last
/// good one), so that two runs with the same output never cross their data and a reader never
/// sees half a file. A target that is a device or a pipe (`/dev/stdout`, a FIFO) is written to
/// directly instead of being replaced.
pub struct CsvWriter {
    path: PathBuf,
    /// The temporary file, until it takes the target's name; `None` for a device or a pipe.
    partial: Option<PathBuf>,
    out: std::io::BufWriter<std::fs::File>,
    line: String,
}

impl CsvWriter {
    /// A CSV file at `path` (written under a temporary name until [`CsvWriter::finish`]) with a
    /// header of `time` and `names`.
    ///
    /// # Errors
    /// [`CosimError::Output`] naming the file when it cannot be created or the header written.
    pub fn create(path: &Path, names: &[VariablePath]) -> Result<Self, CosimError> {
        let fail = |e: std::io::Error| CosimError::Output { path: path.to_path_buf(), reason: e.to_string() };
        let (partial, file) = if mvms_files::atomic::is_special(path) {
            (None, std::fs::OpenOptions::new().write(true).open(path).map_err(fail)?)
        } else {
            let (partial, file) = mvms_files::atomic::temporary_beside(path).map_err(fail)?;
            scratch::track(&partial);
            (Some(partial), file)
        };
        let mut writer =
            CsvWriter { path: path.to_path_buf(), partial, out: std::io::BufWriter::new(file), line: String::new() };
        let header: Vec<String> =
            std::iter::once("time".to_string()).chain(names.iter().map(|n| n.to_string())).collect();
        writer.line = mvms_files::csv::line(&header);
        writer.write_line()?;
        Ok(writer)
    }

    fn write_line(&mut self) -> Result<(), CosimError> {
        use std::io::Write;
        self.line.push('\n');
        self.out
            .write_all(self.line.as_bytes())
            .map_err(|e| CosimError::Output { path: self.path.clone(), reason: e.to_string() })?;
        self.line.clear();
        Ok(())
    }

    /// Flushes and moves the file into place.
    ///
    /// # Errors
    /// [`CosimError::Output`] naming the file when it cannot be flushed, synced or renamed; the
    /// temporary file is then removed.
    pub fn finish(mut self) -> Result<(), CosimError> {
        use std::io::Write;
        let fail =
            |e: std::io::Error, path: &Path| CosimError::Output { path: path.to_path_buf(), reason: e.to_string() };
        self.out.flush().map_err(|e| fail(e, &self.path))?;
        let Some(partial) = self.partial.take() else { return Ok(()) };
        self.out.get_ref().sync_all().map_err(|e| fail(e, &self.path))?;
        let renamed = std::fs::rename(&partial, &self.path).map_err(|e| fail(e, &self.path));
        if renamed.is_err() {
            let _ = std::fs::remove_file(&partial);
        }
        scratch::untrack(&partial);
        renamed
    }
}

impl Drop for CsvWriter {
    /// A writer dropped without `finish` (a failed header, a panic) leaves no temporary file.
    fn drop(&mut self) {
        if let Some(partial) = self.partial.take() {
            let _ = std::fs::remove_file(&partial);
            scratch::untrack(&partial);
        }
    }
}

impl Observer for CsvWriter {
    fn record(&mut self, time: f64, values: &[f64]) -> Result<(), CosimError> {
        number(&mut self.line, time);
        for &v in values {
            self.line.push(',');
            number(&mut self.line, v);
        }
        self.write_line()
    }
}

/// The shortest decimal that reads back to the same bits: plain between 1e-5 and 1e16, with
/// an exponent outside (Rust's plain form of 1e300 has 301 digits).
fn number(line: &mut String, v: f64) {
    use std::fmt::Write;
    let magnitude = v.abs();
    let _ = if v == 0.0 || (1e-5..1e16).contains(&magnitude) { write!(line, "{v}") } else { write!(line, "{v:e}") };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_to_read_back_to_the_same_bits() {
        for v in [0.0, -0.0, 1e-300, 1.5, 0.1 + 0.2, 1e300, f64::MIN_POSITIVE, -123456.789e-7, 2.5e15, 1e16] {
            let mut line = String::new();
            number(&mut line, v);
            assert_eq!(line.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{line}");
            assert!(line.len() < 26, "{line}");
        }
    }

    #[test]
    fn the_interval_mean_hands_on_the_mean_of_each_interval_at_its_end() {
        let mut history = History::default();
        {
            let mut means = IntervalMean::new(&mut history, 3);
            for k in 1..=7 {
                let x = k as f64;
                means.record(0.1 * x, &[x, x * x]).unwrap();
            }
        }
        // (1 + 2 + 3) / 3, (4 + 5 + 6) / 3; (1 + 4 + 9) / 3, (16 + 25 + 36) / 3; the seventh
        // point opens an interval that never closes.
        assert_eq!(history.time, vec![0.1 * 3.0, 0.1 * 6.0]);
        assert_eq!(history.columns, vec![vec![2.0, 5.0], vec![14.0 / 3.0, 77.0 / 3.0]]);
        // An interval of one point is the point itself.
        let mut every = History::default();
        IntervalMean::new(&mut every, 1).record(1.0, &[4.5]).unwrap();
        assert_eq!(every.columns, vec![vec![4.5]]);
    }
}
