//! Nastran OUTPUT4 (OP4) matrix files, ASCII and binary, real single and double precision,
//! dense columns and sparse strings (normal and BIGMAT), binary in either byte order.
//!
//! The layout (MSC Nastran DMAP Programmer's Guide, OUTPUT4): a header of NCOL, NROW (negative
//! for BIGMAT), FORM, TYPE (1 real single, 2 real double, 3/4 complex) and an 8-character name;
//! then one record per column that holds data: ICOL, IROW, NW and the values. IROW = 0 marks a
//! sparse column made of strings, each introduced by IS = IROW + 65536 (L + 1) (normal) or by
//! the pair L + 1, IROW (BIGMAT). A record with ICOL = NCOL + 1 ends the matrix.
//!
//! The ASCII reader does not trust NW or L: writers disagree on whether they count values or
//! 4-byte words. It reads value lines until the next line of integers instead.

use std::path::Path;

use super::matrix::{read_bytes, MatrixFileError, Triplets};

/// One matrix of an OP4 file.
#[derive(Debug, Clone, PartialEq)]
pub struct Op4Matrix {
    pub name: String,
    /// Nastran's FORM: 1 square, 2 rectangular, 6 symmetric, ...
    pub form: i32,
    pub matrix: Triplets,
}

/// Reads every matrix of an OP4 file, ASCII or binary (told apart by the first record).
pub fn read(path: &Path) -> Result<Vec<Op4Matrix>, MatrixFileError> {
    let bytes = read_bytes(path)?;
    parse(&bytes, &path.display().to_string())
}

pub fn parse(bytes: &[u8], origin: &str) -> Result<Vec<Op4Matrix>, MatrixFileError> {
    if bytes.len() >= 4 {
        let first = [bytes[0], bytes[1], bytes[2], bytes[3]];
        if u32::from_le_bytes(first) == 24 {
            return parse_binary(bytes, origin, false);
        }
        if u32::from_be_bytes(first) == 24 {
            return parse_binary(bytes, origin, true);
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| {
        MatrixFileError::format(
            origin,
            "byte 0",
            "neither an ASCII OP4 file nor a binary one (the first record is not the 24-byte header)",
        )
    })?;
    parse_ascii(text, origin)
}

fn check_type(kind: i32, origin: &str, location: &str) -> Result<(), MatrixFileError> {
    match kind {
        1 | 2 => Ok(()),
        3 | 4 => Err(MatrixFileError::format(
            origin,
            location,
            "complex matrices are not supported (mass, stiffness and damping are real)",
        )),
        other => Err(MatrixFileError::format(origin, location, format!("matrix type {other} is not 1 to 4"))),
    }
}

fn push(
    matrix: &mut Triplets,
    row: usize,
    col: usize,
    value: f64,
    origin: &str,
    location: &str,
) -> Result<(), MatrixFileError> {
    if row >= matrix.rows || col >= matrix.cols {
        return Err(MatrixFileError::format(
            origin,
            location,
            format!("entry ({}, {}) lies outside the {}x{} matrix", row + 1, col + 1, matrix.rows, matrix.cols),
        ));
    }
    if !value.is_finite() {
        return Err(MatrixFileError::format(origin, location, format!("entry ({}, {}) is {value}", row + 1, col + 1)));
    }
    if value != 0.0 {
        matrix.entries.push((row, col, value));
    }
    Ok(())
}

// ---------------------------------------------------------------- ASCII

/// The field width of a Fortran format such as `1P,3E23.16` or `5E16.9`.
fn field_width(format: &str) -> Option<usize> {
    let spec = format.rsplit(',').next()?.trim();
    let after = spec.trim_start_matches(|c: char| c.is_ascii_digit());
    let after = after.strip_prefix(['E', 'D', 'e', 'd'])?;
    // A field holds at least one character: a width of 0 is no format (found by fuzzing).
    after.split('.').next()?.parse().ok().filter(|&width| width > 0)
}

fn integers(line: &str) -> Option<Vec<i64>> {
    let fields: Vec<&str> = line.split_whitespace().collect();
    if fields.is_empty() {
        return None;
    }
    fields.iter().map(|f| f.parse::<i64>().ok()).collect()
}

/// Parses a Fortran real, also in the forms 1.5D+03 and 1.5+03 (exponent without its letter).
pub(crate) fn fortran_real(field: &str) -> Option<f64> {
    let s = field.trim().replace(['D', 'd'], "E");
    if let Ok(v) = s.parse::<f64>() {
        return Some(v);
    }
    // Nastran shorthand: a sign after the first character starts the exponent.
    let bytes = s.as_bytes();
    let split = (1..bytes.len()).find(|&k| (bytes[k] == b'+' || bytes[k] == b'-') && bytes[k - 1] != b'E')?;
    let (mantissa, exponent) = s.split_at(split);
    let mantissa: f64 = mantissa.parse().ok()?;
    let exponent: i32 = exponent.parse().ok()?;
    Some(mantissa * 10f64.powi(exponent))
}

/// Whether every fixed-width field of the line is a real number.
fn is_value_line(line: &str, width: usize) -> bool {
    let trimmed = line.trim_end();
    !trimmed.trim().is_empty()
        && (0..trimmed.len())
            .step_by(width)
            .all(|o| trimmed.get(o..(o + width).min(trimmed.len())).and_then(fortran_real).is_some())
}

fn parse_ascii(text: &str, origin: &str) -> Result<Vec<Op4Matrix>, MatrixFileError> {
    let lines: Vec<&str> = text.lines().collect();
    let at = |k: usize| format!("line {}", k + 1);
    let mut k = 0;
    let mut matrices = Vec::new();
    while k < lines.len() {
        if lines[k].trim().is_empty() {
            k += 1;
            continue;
        }
        let header = lines[k];
        let numbers = header.get(..32).and_then(integers).filter(|n| n.len() == 4).ok_or_else(|| {
            MatrixFileError::format(
                origin,
                at(k),
                format!("\"{header}\" is not an OP4 header (NCOL, NROW, FORM, TYPE in 4 fields of 8, then the name)"),
            )
        })?;
        let (ncol, nrow, form, kind) = (numbers[0], numbers[1], numbers[2] as i32, numbers[3] as i32);
        check_type(kind, origin, &at(k))?;
        if ncol < 0 || nrow == 0 {
            return Err(MatrixFileError::format(origin, at(k), format!("{ncol} columns and {nrow} rows")));
        }
        let name = header.get(32..40).unwrap_or("").trim().to_string();
        let format = header.get(40..).unwrap_or("").trim();
        let width = field_width(format).ok_or_else(|| {
            MatrixFileError::format(origin, at(k), format!("cannot read the value format \"{format}\""))
        })?;
        let bigmat = nrow < 0;
        super::matrix::check_dimensions(origin, &at(k), nrow.unsigned_abs() as usize, ncol as usize)?;
        let mut matrix = Triplets::new(nrow.unsigned_abs() as usize, ncol as usize);
        k += 1;
        loop {
            let line = *lines.get(k).ok_or_else(|| {
                MatrixFileError::format(
                    origin,
                    at(k),
                    format!("the file ends inside matrix {name} (no closing column {})", ncol + 1),
                )
            })?;
            let column = integers(line).filter(|n| n.len() == 3).ok_or_else(|| {
                MatrixFileError::format(
                    origin,
                    at(k),
                    format!("expected a column header ICOL IROW NW, found \"{line}\""),
                )
            })?;
            let (icol, irow) = (column[0], column[1]);
            k += 1;
            if icol == ncol + 1 {
                // The closing record: skip its dummy value lines.
                while k < lines.len() && integers(lines[k]).is_none() && is_value_line(lines[k], width) {
                    k += 1;
                }
                break;
            }
            if icol < 1 || icol > ncol {
                return Err(MatrixFileError::format(origin, at(k - 1), format!("column {icol} is outside 1..{ncol}")));
            }
            let col = (icol - 1) as usize;
            // Value lines until the next integer line; a string header starts a new run.
            let mut row = if irow == 0 { None } else { Some(irow - 1) };
            while k < lines.len() {
                let line = lines[k];
                if let Some(ints) = integers(line) {
                    match (irow == 0, ints.len(), bigmat) {
                        (true, 1, false) => row = Some(ints[0] % 65536 - 1),
                        (true, 2, true) => row = Some(ints[1] - 1),
                        _ => break, // the next column header
                    }
                    k += 1;
                    continue;
                }
                let start_row = row.ok_or_else(|| {
                    MatrixFileError::format(origin, at(k), "values before the first string header of a sparse column")
                })?;
                let mut r = start_row;
                let mut offset = 0;
                let trimmed = line.trim_end();
                while offset < trimmed.len() {
                    let field = trimmed.get(offset..(offset + width).min(trimmed.len())).unwrap_or("");
                    let value = fortran_real(field).ok_or_else(|| {
                        MatrixFileError::format(origin, at(k), format!("\"{}\" is not a number", field.trim()))
                    })?;
                    if r < 0 {
                        return Err(MatrixFileError::format(origin, at(k), format!("row {} is not positive", r + 1)));
                    }
                    push(&mut matrix, r as usize, col, value, origin, &at(k))?;
                    r += 1;
                    offset += width;
                }
                row = Some(r);
                k += 1;
            }
        }
        matrices.push(Op4Matrix { name, form, matrix });
    }
    Ok(matrices)
}

// ---------------------------------------------------------------- binary

struct Records<'a> {
    bytes: &'a [u8],
    at: usize,
    big_endian: bool,
    origin: &'a str,
    record: usize,
}

impl<'a> Records<'a> {
    fn word(&self, bytes: &[u8], k: usize) -> [u8; 4] {
        [bytes[4 * k], bytes[4 * k + 1], bytes[4 * k + 2], bytes[4 * k + 3]]
    }
    fn int(&self, bytes: &[u8], k: usize) -> i32 {
        let w = self.word(bytes, k);
        if self.big_endian {
            i32::from_be_bytes(w)
        } else {
            i32::from_le_bytes(w)
        }
    }
    fn error(&self, reason: impl Into<String>) -> MatrixFileError {
        MatrixFileError::format(self.origin, format!("record {} (byte {})", self.record, self.at), reason)
    }

    /// The next Fortran sequential record's contents (length, data, length).
    fn next(&mut self) -> Result<Option<&'a [u8]>, MatrixFileError> {
        if self.at >= self.bytes.len() {
            return Ok(None);
        }
        self.record += 1;
        let head =
            self.bytes.get(self.at..self.at + 4).ok_or_else(|| self.error("the file ends inside a record marker"))?;
        let length = self.int(head, 0);
        if length < 0 {
            return Err(self.error(format!("record length {length}")));
        }
        let length = length as usize;
        let data = self.bytes.get(self.at + 4..self.at + 4 + length).ok_or_else(|| {
            self.error(format!("a record of {length} bytes runs past the end of the file (truncated?)"))
        })?;
        let tail = self
            .bytes
            .get(self.at + 4 + length..self.at + 8 + length)
            .ok_or_else(|| self.error("the file ends before the record's closing marker"))?;
        if self.int(tail, 0) as usize != length {
            return Err(
                self.error(format!("the closing marker {} does not match the length {length}", self.int(tail, 0)))
            );
        }
        self.at += 8 + length;
        Ok(Some(data))
    }
}

fn parse_binary(bytes: &[u8], origin: &str, big_endian: bool) -> Result<Vec<Op4Matrix>, MatrixFileError> {
    let mut records = Records { bytes, at: 0, big_endian, origin, record: 0 };
    let mut matrices = Vec::new();
    while let Some(header) = records.next()? {
        if header.len() != 24 {
            return Err(records.error(format!("a matrix header is 24 bytes, this record has {}", header.len())));
        }
        let (ncol, nrow, form, kind) =
            (records.int(header, 0), records.int(header, 1), records.int(header, 2), records.int(header, 3));
        let name = String::from_utf8_lossy(&header[16..24]).trim().to_string();
        check_type(kind, origin, &format!("record {}", records.record))?;
        if ncol < 0 || nrow == 0 {
            return Err(records.error(format!("{ncol} columns and {nrow} rows")));
        }
        super::matrix::check_dimensions(
            origin,
            &format!("record {}", records.record),
            nrow.unsigned_abs() as usize,
            ncol as usize,
        )?;
        let mut matrix = BinaryMatrix {
            matrix: Triplets::new(nrow.unsigned_abs() as usize, ncol as usize),
            bigmat: nrow < 0,
            double: kind == 2,
            big_endian,
            origin,
        };
        loop {
            let record = records.next()?.ok_or_else(|| {
                records.error(format!("the file ends inside matrix {name} (no closing column {})", ncol + 1))
            })?;
            if record.len() < 12 || record.len() % 4 != 0 {
                return Err(records.error(format!("a column record of {} bytes", record.len())));
            }
            let (icol, irow, nw) = (records.int(record, 0), records.int(record, 1), records.int(record, 2));
            let words = record.len() / 4 - 3;
            if nw < 0 || nw as usize != words {
                return Err(records.error(format!("NW = {nw} but the record holds {words} words")));
            }
            if icol == ncol + 1 {
                break;
            }
            if icol < 1 || icol > ncol {
                return Err(records.error(format!("column {icol} is outside 1..{ncol}")));
            }
            if irow < 0 {
                return Err(records.error(format!("the column's first row {irow} is not positive")));
            }
            matrix.column(&records, (icol - 1) as usize, irow, &record[12..])?;
        }
        matrices.push(Op4Matrix { name, form, matrix: matrix.matrix });
    }
    Ok(matrices)
}

/// A binary matrix as its column records fill it.
struct BinaryMatrix<'a> {
    matrix: Triplets,
    /// Rows beyond 65535: the sparse strings' headers are two words.
    bigmat: bool,
    /// Values are 8-byte doubles (type 2), else 4-byte singles.
    double: bool,
    big_endian: bool,
    origin: &'a str,
}

impl BinaryMatrix<'_> {
    fn words_per_value(&self) -> usize {
        if self.double {
            2
        } else {
            1
        }
    }

    /// The value that starts at word `k` of a column's data.
    fn value_at(&self, data: &[u8], k: usize) -> f64 {
        if self.double {
            let mut b = [0u8; 8];
            b.copy_from_slice(&data[4 * k..4 * k + 8]);
            if self.big_endian {
                f64::from_be_bytes(b)
            } else {
                f64::from_le_bytes(b)
            }
        } else {
            let w = [data[4 * k], data[4 * k + 1], data[4 * k + 2], data[4 * k + 3]];
            (if self.big_endian { f32::from_be_bytes(w) } else { f32::from_le_bytes(w) }) as f64
        }
    }

    /// One column's record: dense from row `irow`, or (`irow` = 0) sparse strings, each a
    /// header (its length and first row) and its values.
    fn column(&mut self, records: &Records, col: usize, irow: i32, data: &[u8]) -> Result<(), MatrixFileError> {
        let words = data.len() / 4;
        let per_value = self.words_per_value();
        let location = format!("record {}", records.record);
        if irow != 0 {
            if !words.is_multiple_of(per_value) {
                return Err(records.error(format!("{words} words do not hold whole values")));
            }
            for v in 0..words / per_value {
                let value = self.value_at(data, v * per_value);
                push(&mut self.matrix, (irow - 1) as usize + v, col, value, self.origin, &location)?;
            }
            return Ok(());
        }
        let mut k = 0;
        while k < words {
            let (count_plus_one, row) = if self.bigmat {
                if k + 2 > words {
                    return Err(records.error("a BIGMAT string header is cut off"));
                }
                let pair = (records.int(data, k), records.int(data, k + 1));
                k += 2;
                pair
            } else {
                let is = records.int(data, k);
                k += 1;
                (is / 65536, is % 65536)
            };
            let string_words = (count_plus_one - 1).max(0) as usize;
            if row < 1 || k + string_words > words || !string_words.is_multiple_of(per_value) {
                return Err(records.error(format!(
                    "a string at row {row} of {string_words} words does not fit the column's {words} words"
                )));
            }
            for v in 0..string_words / per_value {
                let value = self.value_at(data, k + v * per_value);
                push(&mut self.matrix, (row - 1) as usize + v, col, value, self.origin, &location)?;
            }
            k += string_words;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fortran_and_nastran_reals() {
        assert_eq!(fortran_real(" 1.5E+03"), Some(1500.0));
        assert_eq!(fortran_real("1.5D+03"), Some(1500.0));
        assert_eq!(fortran_real("3.+5"), Some(3e5));
        assert_eq!(fortran_real("-1.25-3"), Some(-1.25e-3));
        assert_eq!(fortran_real("abc"), None);
        assert_eq!(field_width("1P,3E23.16"), Some(23));
        assert_eq!(field_width("5E16.9"), Some(16));
        assert_eq!(field_width("1P,3E0.16"), None);
    }
}
