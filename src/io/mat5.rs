//! MATLAB Level 5 MAT-files (what `save` writes up to -v7, and scipy.io.savemat): real dense
//! and sparse numeric arrays, compressed or not, either byte order. Written here because the
//! `matfile` crate drops sparse arrays and prints to stdout. Layout: MathWorks, "MAT-File
//! Format" (the 128-byte header, 8-byte tags, small data elements, miCOMPRESSED = zlib).

use std::io::Read;
use std::path::Path;

use super::matrix::{read_bytes, MatrixFileError, Triplets};

const MI_INT8: u32 = 1;
const MI_UINT8: u32 = 2;
const MI_INT16: u32 = 3;
const MI_UINT16: u32 = 4;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_SINGLE: u32 = 7;
const MI_DOUBLE: u32 = 9;
const MI_INT64: u32 = 12;
const MI_UINT64: u32 = 13;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;

const CLASS_SPARSE: u32 = 5;
const COMPLEX_FLAG: u32 = 0x0800;

/// A named variable of the file: its matrix, or why it cannot be one (a cell array, a complex
/// matrix, ...), so that a file with such variables still yields its numeric ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub matrix: Result<Triplets, MatrixFileError>,
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    big_endian: bool,
    origin: &'a str,
    /// Offset of `bytes` in the file (or "in the compressed element at ...") for messages.
    context: String,
}

impl<'a> Reader<'a> {
    fn error(&self, reason: impl Into<String>) -> MatrixFileError {
        MatrixFileError::format(self.origin, format!("byte {}{}", self.at, self.context), reason)
    }

    fn u32_at(&self, at: usize) -> Result<u32, MatrixFileError> {
        let b: [u8; 4] = self
            .bytes
            .get(at..at + 4)
            .and_then(|s| s.try_into().ok())
            .ok_or_else(|| self.error("the file ends inside a tag"))?;
        Ok(if self.big_endian { u32::from_be_bytes(b) } else { u32::from_le_bytes(b) })
    }

    /// The next data element: (type, its bytes). Handles the small-element form.
    fn element(&mut self) -> Result<(u32, &'a [u8]), MatrixFileError> {
        let first = self.u32_at(self.at)?;
        if first >> 16 != 0 {
            // Small data element: 2 bytes of size, 2 of type, 4 of data.
            let (size, kind) = ((first >> 16) as usize, first & 0xFFFF);
            if size > 4 {
                return Err(self.error(format!("a small data element claims {size} bytes (at most 4)")));
            }
            let data = self
                .bytes
                .get(self.at + 4..self.at + 4 + size)
                .ok_or_else(|| self.error("the file ends inside a small data element"))?;
            self.at += 8;
            return Ok((kind, data));
        }
        let size = self.u32_at(self.at + 4)? as usize;
        let start = self.at + 8;
        let data = self.bytes.get(start..start.saturating_add(size)).ok_or_else(|| {
            self.error(format!("an element of {size} bytes runs past the end of the file (truncated?)"))
        })?;
        // Elements are padded to 8 bytes, except compressed ones.
        self.at = if first == MI_COMPRESSED { start + size } else { start + size.div_ceil(8) * 8 };
        Ok((first, data))
    }

    fn done(&self) -> bool {
        self.at >= self.bytes.len()
    }
}

fn numbers(kind: u32, data: &[u8], big_endian: bool) -> Option<Vec<f64>> {
    macro_rules! decode {
        ($t:ty, $n:expr) => {
            data.chunks_exact($n)
                .map(|c| {
                    let b: [u8; $n] = c.try_into().unwrap_or([0; $n]);
                    (if big_endian { <$t>::from_be_bytes(b) } else { <$t>::from_le_bytes(b) }) as f64
                })
                .collect()
        };
    }
    Some(match kind {
        MI_INT8 => data.iter().map(|&b| b as i8 as f64).collect(),
        MI_UINT8 => data.iter().map(|&b| b as f64).collect(),
        MI_INT16 => decode!(i16, 2),
        MI_UINT16 => decode!(u16, 2),
        MI_INT32 => decode!(i32, 4),
        MI_UINT32 => decode!(u32, 4),
        MI_SINGLE => decode!(f32, 4),
        MI_DOUBLE => decode!(f64, 8),
        MI_INT64 => decode!(i64, 8),
        MI_UINT64 => decode!(u64, 8),
        _ => return None,
    })
}

fn class_name(class: u32) -> &'static str {
    match class {
        1 => "cell array",
        2 => "struct",
        3 => "object",
        4 => "char array",
        5 => "sparse",
        6 => "double",
        7 => "single",
        8..=15 => "integer",
        _ => "unknown class",
    }
}

/// One miMATRIX element's contents as a named real matrix.
fn matrix(reader: &mut Reader) -> Result<Option<Variable>, MatrixFileError> {
    if reader.done() {
        return Ok(None); // an empty miMATRIX
    }
    let (kind, flags) = reader.element()?;
    let flags = numbers(kind, flags, reader.big_endian)
        .filter(|f| f.len() == 2)
        .ok_or_else(|| reader.error("the array flags are malformed"))?;
    let (class, complex) = (flags[0] as u32 & 0xFF, flags[0] as u32 & COMPLEX_FLAG != 0);
    let (kind, dims) = reader.element()?;
    let dims = numbers(kind, dims, reader.big_endian).ok_or_else(|| reader.error("the dimensions are malformed"))?;
    let (_, name) = reader.element()?;
    let name = String::from_utf8_lossy(name).into_owned();
    let (origin, location) = (reader.origin, format!("variable \"{name}\"{}", reader.context));
    let here = |what: String| MatrixFileError::format(origin, location.clone(), what);
    let unsupported = if !(class == CLASS_SPARSE || (6..=15).contains(&class)) {
        Some(format!("a {} is not a numeric matrix", class_name(class)))
    } else if complex {
        Some("complex matrices are not supported (mass, stiffness and damping are real)".into())
    } else if dims.len() != 2 {
        Some(format!("has {} dimensions; only 2-D matrices are supported", dims.len()))
    } else {
        None
    };
    if let Some(reason) = unsupported {
        return Ok(Some(Variable { matrix: Err(here(reason)), name }));
    }
    // Dimensions are whole, non-negative and within the readers' limit before anything is
    // sized by them (stored as doubles, they can be anything).
    if let Some(d) = dims.iter().find(|d| !(d.is_finite() && **d >= 0.0 && d.fract() == 0.0)) {
        return Err(here(format!("dimension {d} is not a non-negative whole number")));
    }
    if dims.iter().any(|&d| d > super::matrix::MAX_DIMENSION as f64) {
        return Err(here(format!(
            "a {} x {} matrix is larger than the {} rows and columns a reader accepts",
            dims[0],
            dims[1],
            super::matrix::MAX_DIMENSION
        )));
    }
    let (rows, cols) = (dims[0] as usize, dims[1] as usize);
    let mut out = Triplets::new(rows, cols);
    if class == CLASS_SPARSE {
        let mut part = |what: &str| -> Result<Vec<f64>, MatrixFileError> {
            let (kind, data) = reader.element()?;
            numbers(kind, data, reader.big_endian).ok_or_else(|| here(format!("the {what} array has data type {kind}")))
        };
        let (ir, jc, pr) = (part("row index")?, part("column pointer")?, part("value")?);
        if jc.len() != cols + 1 {
            return Err(here(format!("{} column pointers for {cols} columns", jc.len())));
        }
        // Indices are whole and non-negative (a -1 must not pass for row 1).
        if let Some(x) = ir.iter().chain(&jc).find(|x| !(x.is_finite() && **x >= 0.0 && x.fract() == 0.0)) {
            return Err(here(format!("the index {x} is not a non-negative whole number")));
        }
        for j in 0..cols {
            let (from, to) = (jc[j] as usize, jc[j + 1] as usize);
            if from > to || to > ir.len() || to > pr.len() {
                return Err(here(format!(
                    "column {} points at entries {from}..{to} of {}",
                    j + 1,
                    ir.len().min(pr.len())
                )));
            }
            for k in from..to {
                let i = ir[k] as usize;
                if i >= rows || !pr[k].is_finite() {
                    return Err(here(format!(
                        "entry {} of column {} (row {}, value {}) is out of range or not finite",
                        k + 1,
                        j + 1,
                        i + 1,
                        pr[k]
                    )));
                }
                out.entries.push((i, j, pr[k]));
            }
        }
    } else {
        let (kind, data) = reader.element()?;
        let values = numbers(kind, data, reader.big_endian)
            .ok_or_else(|| here(format!("the real part has data type {kind}")))?;
        if Some(values.len()) != rows.checked_mul(cols) {
            return Err(here(format!("{} values for a {rows}x{cols} matrix", values.len())));
        }
        for j in 0..cols {
            for i in 0..rows {
                let v = values[i + rows * j]; // column-major
                if !v.is_finite() {
                    return Err(here(format!("entry ({}, {}) is {v}", i + 1, j + 1)));
                }
                if v != 0.0 {
                    out.entries.push((i, j, v));
                }
            }
        }
    }
    Ok(Some(Variable { name, matrix: Ok(out) }))
}

fn elements(reader: &mut Reader, variables: &mut Vec<Variable>) -> Result<(), MatrixFileError> {
    while !reader.done() {
        let start = reader.at;
        let (kind, data) = reader.element()?;
        match kind {
            MI_COMPRESSED => {
                // Inflate at most one byte more than the limit, to tell a bomb from a file
                // that fits.
                let limit = super::matrix::MAX_INFLATED_BYTES;
                let mut inflated = Vec::new();
                flate2::read::ZlibDecoder::new(data).take(limit + 1).read_to_end(&mut inflated).map_err(|e| {
                    MatrixFileError::format(
                        reader.origin,
                        format!("byte {start}"),
                        format!("the compressed element does not inflate: {e}"),
                    )
                })?;
                if inflated.len() as u64 > limit {
                    return Err(MatrixFileError::format(
                        reader.origin,
                        format!("byte {start}"),
                        format!("the compressed element inflates to more than {limit} bytes, the limit of a MAT-file element"),
                    ));
                }
                let mut inner = Reader {
                    bytes: &inflated,
                    at: 0,
                    big_endian: reader.big_endian,
                    origin: reader.origin,
                    context: format!(" (in the compressed element at byte {})", start + 128),
                };
                elements(&mut inner, variables)?;
            }
            MI_MATRIX => {
                let mut inner = Reader {
                    bytes: data,
                    at: 0,
                    big_endian: reader.big_endian,
                    origin: reader.origin,
                    context: reader.context.clone(),
                };
                if let Some(v) = matrix(&mut inner)? {
                    variables.push(v);
                }
            }
            other => {
                return Err(MatrixFileError::format(
                    reader.origin,
                    format!("byte {start}"),
                    format!("data type {other} at the top level (expected a matrix)"),
                ))
            }
        }
    }
    Ok(())
}

/// Reads every numeric variable of a Level 5 MAT-file, in file order.
pub fn read(path: &Path) -> Result<Vec<Variable>, MatrixFileError> {
    let bytes = read_bytes(path)?;
    parse(&bytes, &path.display().to_string())
}

pub fn parse(bytes: &[u8], origin: &str) -> Result<Vec<Variable>, MatrixFileError> {
    if bytes.len() < 128 {
        return Err(MatrixFileError::format(
            origin,
            "header",
            format!("{} bytes, shorter than the 128-byte header", bytes.len()),
        ));
    }
    if bytes.starts_with(b"\x89HDF") || bytes[..128].windows(8).any(|w| w == b"\x89HDF\r\n\x1a\n") {
        return Err(MatrixFileError::format(
            origin,
            "header",
            "a -v7.3 (HDF5) MAT-file; save with -v7 or scipy.io.savemat",
        ));
    }
    let big_endian = match &bytes[126..128] {
        b"IM" => false,
        b"MI" => true,
        other => {
            return Err(MatrixFileError::format(
                origin,
                "header",
                format!("endian indicator {other:?} is neither IM nor MI: not a Level 5 MAT-file"),
            ))
        }
    };
    let mut reader = Reader { bytes: &bytes[128..], at: 0, big_endian, origin, context: String::new() };
    let mut variables = Vec::new();
    elements(&mut reader, &mut variables)?;
    Ok(variables)
}

/// The variable called `name`, or an error that lists the names there are.
pub fn variable<'a>(variables: &'a [Variable], name: &str, origin: &str) -> Result<&'a Triplets, MatrixFileError> {
    let found = variables.iter().find(|v| v.name == name).ok_or_else(|| {
        let names: Vec<&str> = variables.iter().map(|v| v.name.as_str()).collect();
        MatrixFileError::format(
            origin,
            "variables",
            format!("no variable \"{name}\" (there are: {})", names.join(", ")),
        )
    })?;
    found.matrix.as_ref().map_err(Clone::clone)
}
