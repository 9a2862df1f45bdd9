//! Nastran DMIG bulk-data cards (as in a punch file): small field (8 characters), large field
//! (`DMIG*`, 16 characters) and free field (commas); square (IFO 1), symmetric (IFO 6, one
//! triangle given), rectangular (IFO 2 and 9); real values in every Nastran spelling
//! (1.5E+3, 1.5D+3, 1.5+3, .5-2).
//!
//! Card layout (MSC Nastran Quick Reference Guide, DMIG): the header
//! `DMIG NAME 0 IFO TIN TOUT POLAR _ NCOL`, then one card per column
//! `DMIG NAME GJ CJ _ G1 C1 A1 B1` continued by `G2 C2 A2 B2 G3 C3 A3 B3 ...`.
//! Rows and columns are (grid, component) pairs; the matrix orders them by grid, then component.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use super::matrix::{read_bytes, MatrixFileError, Triplets};
use super::op4::fortran_real;

/// A degree of freedom: grid (or scalar point) and component (0 for a scalar point, 1-6).
pub type Dof = (u64, u32);

#[derive(Debug, Clone, PartialEq)]
pub struct DmigMatrix {
    pub name: String,
    /// 1 square, 2 rectangular, 6 symmetric, 9 rectangular by column number.
    pub form: u32,
    pub rows: Vec<Dof>,
    pub cols: Vec<Dof>,
    pub matrix: Triplets,
}

/// A logical card: its fields (the card name first) and the line it starts on.
struct Card {
    line: usize,
    fields: Vec<String>,
}

fn fixed_fields(text: &str, width: usize, count: usize) -> Vec<String> {
    (0..count)
        .map(|k| text.get(8 + k * width..(8 + (k + 1) * width).min(text.len())).unwrap_or("").trim().to_string())
        .collect()
}

/// Splits the bulk data into cards, joining continuations of all three field formats.
fn cards(text: &str) -> Vec<Card> {
    let mut cards: Vec<Card> = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = raw.split('$').next().unwrap_or("").trim_end();
        if line.trim().is_empty() {
            continue;
        }
        let line: String = line.chars().map(|c| if c == '\t' { ' ' } else { c }).collect();
        if line.contains(',') {
            // Free field: name (or a continuation marker) then up to 8 data fields and a marker.
            let mut fields: Vec<String> = line.split(',').map(|f| f.trim().to_string()).collect();
            let continuation = fields[0].is_empty() || fields[0].starts_with('+') || fields[0].starts_with('*');
            // A free-field line stands for one small-field line: 9 fields, the rest blank.
            fields.resize(9, String::new());
            if continuation {
                if let Some(last) = cards.last_mut() {
                    last.fields.extend(fields.into_iter().skip(1));
                }
            } else {
                cards.push(Card { line: k + 1, fields });
            }
            continue;
        }
        let first = line.get(..8.min(line.len())).unwrap_or("").trim().to_string();
        let large_continuation = line.starts_with('*');
        let continuation = first.is_empty() || first.starts_with('+') || large_continuation;
        let (width, count) = if large_continuation || first.ends_with('*') { (16, 4) } else { (8, 8) };
        let data = fixed_fields(&line, width, count);
        if continuation {
            if let Some(last) = cards.last_mut() {
                last.fields.extend(data);
            }
        } else {
            let mut fields = vec![first.trim_end_matches('*').to_string()];
            fields.extend(data);
            cards.push(Card { line: k + 1, fields });
        }
    }
    cards
}

/// Reads every DMIG matrix of a bulk-data or punch file (other cards are skipped).
pub fn read(path: &Path) -> Result<Vec<DmigMatrix>, MatrixFileError> {
    let bytes = read_bytes(path)?;
    let shown = path.display().to_string();
    let text = String::from_utf8_lossy(&bytes);
    parse(&text, &shown)
}

struct Pending {
    form: u32,
    ncol: usize,
    header_line: usize,
    /// (column, row) -> (value, line)
    entries: BTreeMap<(Dof, Dof), (f64, usize)>,
}

/// Every DMIG matrix of a bulk-data or punch file's text; `origin` names it in errors.
///
/// # Errors
/// [`MatrixFileError`] naming the line: a header or a column card that is malformed (a field
/// that is not a number, a form or a type this reader does not take, a component out of 0 to
/// 6), a column before its header, an entry given twice, a symmetric matrix with both triangles.
pub fn parse(text: &str, origin: &str) -> Result<Vec<DmigMatrix>, MatrixFileError> {
    let mut pending: BTreeMap<String, Pending> = BTreeMap::new();
    let mut order: Vec<String> = Vec::new();
    for card in cards(text) {
        if !card.fields[0].eq_ignore_ascii_case("DMIG") {
            continue;
        }
        let card = CardFields { card: &card, origin };
        let name = card.field(1).to_string();
        if name.is_empty() {
            return Err(card.error("a DMIG card without a matrix name".into()));
        }
        if card.field(2) == "0" {
            if pending.contains_key(&name) {
                return Err(card.error(format!("matrix {name} has a second header")));
            }
            order.push(name.clone());
            pending.insert(name, card.header()?);
        } else {
            let matrix = pending
                .get_mut(&name)
                .ok_or_else(|| card.error(format!("a column of matrix {name} before its header card")))?;
            card.column(&name, matrix)?;
        }
    }
    order.into_iter().map(|name| assemble(origin, &pending[&name], name)).collect()
}

/// One DMIG card and the checks of its fields.
struct CardFields<'a> {
    card: &'a Card,
    origin: &'a str,
}

impl CardFields<'_> {
    fn error(&self, reason: String) -> MatrixFileError {
        MatrixFileError::format(self.origin, format!("line {}", self.card.line), reason)
    }

    fn field(&self, k: usize) -> &str {
        self.card.fields.get(k).map(String::as_str).unwrap_or("")
    }

    fn integer(&self, k: usize, what: &str) -> Result<u64, MatrixFileError> {
        self.field(k).parse::<u64>().map_err(|_| {
            self.error(format!("{what} \"{}\" (field {}) is not a non-negative integer", self.field(k), k + 1))
        })
    }

    /// Numbers that name a form or a component are small: one that does not fit is refused,
    /// not cut to its low bits.
    fn small(&self, k: usize, what: &str) -> Result<u32, MatrixFileError> {
        let value = self.integer(k, what)?;
        u32::try_from(value).map_err(|_| self.error(format!("{what} = {value} (field {}) is out of range", k + 1)))
    }

    /// A header card (GJ = 0): the matrix's form, type and column count.
    fn header(&self) -> Result<Pending, MatrixFileError> {
        let form = self.small(3, "IFO")?;
        if ![1, 2, 6, 9].contains(&form) {
            return Err(
                self.error(format!("IFO = {form} is not supported (1 square, 2 or 9 rectangular, 6 symmetric)"))
            );
        }
        let tin = self.integer(4, "TIN")?;
        if tin != 1 && tin != 2 {
            return Err(self.error(format!("TIN = {tin}: complex matrices are not supported (1 or 2, real)")));
        }
        let ncol = if self.field(8).is_empty() { 0 } else { self.integer(8, "NCOL")? };
        if ncol > super::matrix::MAX_DIMENSION as u64 {
            return Err(self.error(format!(
                "NCOL = {ncol} is more than the {} columns a reader accepts",
                super::matrix::MAX_DIMENSION
            )));
        }
        Ok(Pending { form, ncol: ncol as usize, header_line: self.card.line, entries: BTreeMap::new() })
    }

    /// A column card: the groups (G, C, A, B) from field 6 on, each an entry of `matrix`.
    fn column(&self, name: &str, matrix: &mut Pending) -> Result<(), MatrixFileError> {
        let column: Dof = (self.integer(2, "GJ")?, self.small(3, "CJ")?);
        // Groups of (G, C, A, B) from field 6 (index 5) on.
        let mut k = 5;
        let mut groups = 0;
        while k < self.card.fields.len() {
            if self.field(k).is_empty() && self.field(k + 1).is_empty() && self.field(k + 2).is_empty() {
                k += 4;
                continue;
            }
            let row: Dof = (self.integer(k, "G")?, self.small(k + 1, "C")?);
            if row.1 > 6 || column.1 > 6 {
                return Err(self.error(format!("component {} is not 0 to 6", row.1.max(column.1))));
            }
            let value = fortran_real(self.field(k + 2))
                .ok_or_else(|| self.error(format!("A \"{}\" (field {}) is not a number", self.field(k + 2), k + 3)))?;
            if !value.is_finite() {
                return Err(self.error(format!("A = {value} is not finite")));
            }
            if matrix.entries.insert((column, row), (value, self.card.line)).is_some() {
                return Err(self.error(format!("entry (row {row:?}, column {column:?}) of {name} is given twice")));
            }
            groups += 1;
            k += 4;
        }
        if groups == 0 {
            return Err(self.error(format!("the column {column:?} of {name} has no entries")));
        }
        Ok(())
    }
}

/// A matrix from its cards: rows and columns indexed by the DoFs its entries name (square
/// forms over the union of both; form 9 over the columns 1..NCOL), a symmetric form mirrored.
fn assemble(origin: &str, p: &Pending, name: String) -> Result<DmigMatrix, MatrixFileError> {
    let at = format!("line {}", p.header_line);
    let row_set: BTreeSet<Dof> = p.entries.keys().map(|(_, r)| *r).collect();
    let col_set: BTreeSet<Dof> = p.entries.keys().map(|(c, _)| *c).collect();
    let (rows, cols): (Vec<Dof>, Vec<Dof>) = match p.form {
        1 | 6 => {
            let all: BTreeSet<Dof> = row_set.union(&col_set).copied().collect();
            let all: Vec<Dof> = all.into_iter().collect();
            (all.clone(), all)
        }
        9 => {
            let cols: Vec<Dof> = (1..=p.ncol as u64).map(|j| (j, 0)).collect();
            if let Some(bad) = col_set.iter().find(|c| c.0 == 0 || c.0 as usize > p.ncol) {
                let reason = format!("{name}: column {} outside 1..NCOL = {}", bad.0, p.ncol);
                return Err(MatrixFileError::format(origin, at, reason));
            }
            (row_set.into_iter().collect(), cols)
        }
        _ => (row_set.into_iter().collect(), col_set.into_iter().collect()),
    };
    let row_index: BTreeMap<Dof, usize> = rows.iter().enumerate().map(|(i, d)| (*d, i)).collect();
    let col_index: BTreeMap<Dof, usize> = cols.iter().enumerate().map(|(i, d)| (*d, i)).collect();
    super::matrix::check_dimensions(origin, &at, rows.len(), cols.len())?;
    let mut matrix = Triplets::new(rows.len(), cols.len());
    for ((c, r), (v, line)) in &p.entries {
        let c9 = if p.form == 9 { (c.0, 0) } else { *c };
        let (i, j) = (row_index[r], col_index[&c9]);
        matrix.entries.push((i, j, *v));
        if p.form == 6 && i != j {
            if p.entries.contains_key(&(*r, *c)) {
                return Err(MatrixFileError::format(
                    origin,
                    format!("line {line}"),
                    format!(
                        "{name} is symmetric (IFO 6) but gives both ({r:?}, {c:?}) and its mirror: give one triangle"
                    ),
                ));
            }
            matrix.entries.push((j, i, *v));
        }
    }
    Ok(DmigMatrix { name, form: p.form, rows, cols, matrix })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_field_symmetric_with_shorthand_reals() {
        let text = "\
$ a comment
DMIG    KAAX    0       6       2       0                       0
DMIG    KAAX    1       1               1       1       3.+5
+       2       3       -1.5-2
DMIG    KAAX    2       3               2       3       7.25D0
";
        let m = &parse(text, "k.pch").unwrap()[0];
        assert_eq!(m.rows, vec![(1, 1), (2, 3)]);
        let dense = m.matrix.to_dense();
        assert_eq!(dense, nalgebra::DMatrix::from_row_slice(2, 2, &[3e5, -1.5e-2, -1.5e-2, 7.25]));
        let bad = "DMIG    K       0       6       2       0                       0\nDMIG    K       1       1               1       1       abc\n";
        let e = parse(bad, "k.pch").unwrap_err().to_string();
        assert!(e.contains("k.pch: line 2") && e.contains("\"abc\""), "{e}");
    }
}
