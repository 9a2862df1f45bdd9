//! Matrix Market exchange format (NIST): `coordinate` (sparse) and `array` (dense) real,
//! integer or pattern matrices, general, symmetric or skew-symmetric.

use std::path::Path;

use super::matrix::{read_bytes, MatrixFileError, Triplets};

#[derive(Clone, Copy, PartialEq)]
enum Field {
    Real,
    Integer,
    Pattern,
}

#[derive(Clone, Copy, PartialEq)]
enum Symmetry {
    General,
    Symmetric,
    SkewSymmetric,
}

/// Reads a Matrix Market file.
pub fn read(path: &Path) -> Result<Triplets, MatrixFileError> {
    let bytes = read_bytes(path)?;
    let shown = path.display().to_string();
    let text =
        std::str::from_utf8(&bytes).map_err(|e| MatrixFileError::format(&shown, "byte", format!("not text: {e}")))?;
    parse(text, &shown)
}

/// Parses Matrix Market text; `origin` names the source in errors.
///
/// # Errors
/// [`MatrixFileError`] naming the line: a banner this reader does not take, a size line that is
/// not counts, an index outside the size, a value that is not a finite number (or not an
/// integer in an integer file), an entry above the diagonal of symmetric storage, too few or
/// too many entries.
pub fn parse(text: &str, origin: &str) -> Result<Triplets, MatrixFileError> {
    let err = |line: usize, reason: String| MatrixFileError::format(origin, format!("line {line}"), reason);
    let mut lines = text.lines().enumerate().map(|(k, l)| (k + 1, l));
    let (_, banner_line) = lines.next().ok_or_else(|| err(1, "empty file".into()))?;
    let banner = Banner::parse(banner_line).map_err(|reason| err(1, reason))?;
    let mut data = lines.filter(|(_, l)| !l.trim_start().starts_with('%') && !l.trim().is_empty());
    let (size_line, size) = data.next().ok_or_else(|| err(2, "the size line is missing".into()))?;
    let numbers: Vec<&str> = size.split_whitespace().collect();
    let parse_count = |s: &str| s.parse::<usize>().map_err(|_| err(size_line, format!("\"{s}\" is not a count")));
    let expected = if banner.coordinate { 3 } else { 2 };
    if numbers.len() != expected {
        return Err(err(size_line, format!("the size line needs {expected} numbers, it has {}", numbers.len())));
    }
    let (rows, cols) = (parse_count(numbers[0])?, parse_count(numbers[1])?);
    if banner.symmetry != Symmetry::General && rows != cols {
        return Err(err(size_line, format!("a symmetric matrix must be square, this one is {rows}x{cols}")));
    }
    super::matrix::check_dimensions(origin, &format!("line {size_line}"), rows, cols)?;
    let mut body = Body { origin, banner, size_line, matrix: Triplets::new(rows, cols) };
    if banner.coordinate {
        body.coordinate_entries(&mut data, parse_count(numbers[2])?)?;
    } else {
        body.array_entries(&mut data)?;
    }
    if let Some((line, _)) = data.next() {
        return Err(err(line, "more entries than the size line announces".into()));
    }
    Ok(body.matrix)
}

/// What the banner line says: `%%MatrixMarket matrix <format> <field> <symmetry>`.
#[derive(Clone, Copy)]
struct Banner {
    /// `coordinate` (entries by index) or `array` (every entry, column by column).
    coordinate: bool,
    field: Field,
    symmetry: Symmetry,
}

impl Banner {
    fn parse(banner: &str) -> Result<Banner, String> {
        let words: Vec<String> = banner.split_whitespace().map(|w| w.to_ascii_lowercase()).collect();
        if words.len() != 5 || words[0] != "%%matrixmarket" || words[1] != "matrix" {
            return Err(format!(
                "the banner \"{banner}\" is not \"%%MatrixMarket matrix <format> <field> <symmetry>\""
            ));
        }
        let coordinate = match words[2].as_str() {
            "coordinate" => true,
            "array" => false,
            other => return Err(format!("format \"{other}\" is neither coordinate nor array")),
        };
        let field = match words[3].as_str() {
            "real" | "double" => Field::Real,
            "integer" => Field::Integer,
            "pattern" if coordinate => Field::Pattern,
            other => return Err(format!("field \"{other}\" is not supported (real, integer, pattern)")),
        };
        let symmetry = match words[4].as_str() {
            "general" => Symmetry::General,
            "symmetric" => Symmetry::Symmetric,
            "skew-symmetric" => Symmetry::SkewSymmetric,
            other => return Err(format!("symmetry \"{other}\" is not supported (general, symmetric, skew-symmetric)")),
        };
        Ok(Banner { coordinate, field, symmetry })
    }
}

/// The entries after the size line, read into `matrix`.
struct Body<'a> {
    origin: &'a str,
    banner: Banner,
    size_line: usize,
    matrix: Triplets,
}

impl Body<'_> {
    fn error(&self, line: usize, reason: String) -> MatrixFileError {
        MatrixFileError::format(self.origin, format!("line {line}"), reason)
    }

    fn value_of(&self, line: usize, s: &str) -> Result<f64, MatrixFileError> {
        let v: f64 = s.parse().map_err(|_| self.error(line, format!("\"{s}\" is not a number")))?;
        if !v.is_finite() {
            return Err(self.error(line, format!("{s} is not finite")));
        }
        if self.banner.field == Field::Integer && v.fract() != 0.0 {
            return Err(self.error(line, format!("{s} is not an integer")));
        }
        Ok(v)
    }

    /// An entry, and its mirror in symmetric storage.
    fn push(&mut self, i: usize, j: usize, v: f64) {
        self.matrix.entries.push((i, j, v));
        if i != j {
            match self.banner.symmetry {
                Symmetry::General => {}
                Symmetry::Symmetric => self.matrix.entries.push((j, i, v)),
                Symmetry::SkewSymmetric => self.matrix.entries.push((j, i, -v)),
            }
        }
    }

    fn coordinate_entries<'t>(
        &mut self,
        data: &mut impl Iterator<Item = (usize, &'t str)>,
        count: usize,
    ) -> Result<(), MatrixFileError> {
        let (rows, cols) = (self.matrix.rows, self.matrix.cols);
        for k in 0..count {
            let (line, text) = data
                .next()
                .ok_or_else(|| self.error(self.size_line, format!("the file ends after {k} of {count} entries")))?;
            let fields: Vec<&str> = text.split_whitespace().collect();
            let wanted = if self.banner.field == Field::Pattern { 2 } else { 3 };
            if fields.len() != wanted {
                return Err(self.error(line, format!("an entry needs {wanted} fields, this one has {}", fields.len())));
            }
            let index = |s: &str, limit: usize, what: &str| -> Result<usize, MatrixFileError> {
                let i: usize = s.parse().map_err(|_| self.error(line, format!("{what} \"{s}\" is not an index")))?;
                if i == 0 || i > limit {
                    return Err(self.error(line, format!("{what} {i} is outside 1..{limit}")));
                }
                Ok(i - 1)
            };
            let (i, j) = (index(fields[0], rows, "row")?, index(fields[1], cols, "column")?);
            if self.banner.symmetry != Symmetry::General && i < j {
                return Err(self.error(
                    line,
                    format!(
                        "entry ({}, {}) lies above the diagonal of a matrix stored as its lower triangle",
                        i + 1,
                        j + 1
                    ),
                ));
            }
            let v = if self.banner.field == Field::Pattern { 1.0 } else { self.value_of(line, fields[2])? };
            self.push(i, j, v);
        }
        Ok(())
    }

    /// Column by column; symmetric storage holds the lower triangle only.
    fn array_entries<'t>(&mut self, data: &mut impl Iterator<Item = (usize, &'t str)>) -> Result<(), MatrixFileError> {
        let (rows, cols) = (self.matrix.rows, self.matrix.cols);
        for j in 0..cols {
            let first = match self.banner.symmetry {
                Symmetry::General => 0,
                Symmetry::Symmetric => j,
                Symmetry::SkewSymmetric => j + 1,
            };
            for i in first..rows {
                let (line, text) = data.next().ok_or_else(|| {
                    self.error(self.size_line, format!("the file ends before entry ({}, {})", i + 1, j + 1))
                })?;
                let v = self.value_of(line, text.trim())?;
                if v != 0.0 {
                    self.push(i, j, v);
                }
            }
        }
        Ok(())
    }
}

/// Matrix Market text of a matrix, `coordinate real general`, values with 17 significant
/// digits so that they read back bit for bit. Duplicates are summed first.
pub fn to_text(matrix: &Triplets) -> String {
    let mut sorted: Vec<(usize, usize, f64)> = matrix.entries.clone();
    sorted.sort_by_key(|&(i, j, _)| (j, i));
    let mut merged: Vec<(usize, usize, f64)> = Vec::with_capacity(sorted.len());
    for (i, j, v) in sorted {
        match merged.last_mut() {
            Some(last) if last.0 == i && last.1 == j => last.2 += v,
            _ => merged.push((i, j, v)),
        }
    }
    let mut text =
        format!("%%MatrixMarket matrix coordinate real general\n{} {} {}\n", matrix.rows, matrix.cols, merged.len());
    for (i, j, v) in merged {
        text.push_str(&format!("{} {} {:.16e}\n", i + 1, j + 1, v));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_coordinate_is_expanded_and_errors_name_the_line() {
        let text = "%%MatrixMarket matrix coordinate real symmetric\n% comment\n2 2 2\n1 1 4.0\n2 1 -1.5\n";
        let m = parse(text, "k.mtx").unwrap().to_dense();
        assert_eq!(m, nalgebra::DMatrix::from_row_slice(2, 2, &[4.0, -1.5, -1.5, 0.0]));
        let bad = "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 3 4.0\n";
        let e = parse(bad, "k.mtx").unwrap_err().to_string();
        assert!(e.contains("k.mtx: line 3") && e.contains("column 3 is outside 1..2"), "{e}");
        let truncated = "%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 4.0\n";
        assert!(parse(truncated, "k.mtx").unwrap_err().to_string().contains("ends after 1 of 2"));
        let text_value = "%%MatrixMarket matrix array real general\n1 1\nabc\n";
        assert!(parse(text_value, "k.mtx").unwrap_err().to_string().contains("\"abc\" is not a number"));
    }
}
