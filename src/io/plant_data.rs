//! The structural plant data that the `MvmsCB` and `MvmsCondensedCB` FMUs read from their
//! resources/ (and that `mvms export-plant` writes): mass, stiffness and optional damping
//! matrices, which rows are tied to the ground in each direction, which are modal, and named
//! *ports*. A port is a vector over the DoFs used both ways: as the pattern of a force input
//! (a unit force at a point along a direction; +1 on an actuator's coil and -1 on its body) and,
//! transposed, as an observation (the displacement at that point, or the coil-to-body
//! displacement of that actuator). Collocated inputs and outputs share a port by reciprocity.
//!
//! Binary, little-endian, so that 100 x 100 matrices load in microseconds and bit for bit:
//!
//! ```text
//! magic "MVMSPLNT", u32 version (1), u32 dofs n, u32 flags (bit 0: damping present),
//! u32 ground groups G, u32 modal rows R, u32 ports P,
//! f64[n*n] mass, f64[n*n] stiffness, [f64[n*n] damping]   (column-major)
//! G x { u16 name length, name (UTF-8), u32 row count, u32 rows[] }   (0-based rows)
//! u32 modal rows[R]
//! P x { u16 name length, name, f64[n] vector }
//! u16 description length, description
//! u32 defaults D, D x { u16 name length, name, f64 value }
//! u64 FNV-1a of every byte before it
//! ```
//!
//! The defaults are start values of the FMU's parameters that this plant brings along (the
//! damping ratio `mvms export-plant --xi` chose, for example).
//!
//! [`PlantData::check`] runs at every read: sizes, finiteness, symmetry of M, K (and C),
//! positive definiteness of M, rows in range, unique names, and the checksum (a truncated or
//! altered file is refused).

use std::path::Path;

use nalgebra::{DMatrix, DVector};

pub const MAGIC: &[u8; 8] = b"MVMSPLNT";
pub const VERSION: u32 = 1;

/// Relative asymmetry |a_ij - a_ji| / max |a| accepted in a plant file. The writer stores
/// exactly symmetric matrices, so anything above rounding means the file is not ours or is
/// damaged.
pub const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// The rows that move with the ground along one direction.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundGroup {
    /// "x", "y" or "z" for the facility's ground; any name for a user's plant.
    pub name: String,
    pub rows: Vec<usize>,
}

/// A named vector over the DoFs (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Port {
    pub name: String,
    pub vector: DVector<f64>,
}

/// The data of one structural plant.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantData {
    pub mass: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    pub damping: Option<DMatrix<f64>>,
    pub ground: Vec<GroundGroup>,
    /// Rows that are modal coordinates of a Craig-Bampton model (damped by the
    /// fixed-interface modal damping of [2.2]).
    pub modal: Vec<usize>,
    pub ports: Vec<Port>,
    pub description: String,
    /// (parameter name, start value) that replace the FMU's own start values.
    pub defaults: Vec<(String, f64)>,
}

/// Why plant data was refused; every message names the file part at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantDataError {
    #[error("{path}: cannot read it: {reason}")]
    Read { path: String, reason: String },
    #[error("not a plant file: {0}")]
    Format(String),
    #[error("matrix {matrix} has a non-finite entry at row {row}, column {column} (1-based)")]
    NotFinite { matrix: &'static str, row: usize, column: usize },
    #[error("matrix {matrix} is not symmetric: entry ({row}, {column}) differs from its transpose by {relative:.2e} of the largest entry (1-based)")]
    NotSymmetric { matrix: &'static str, row: usize, column: usize, relative: f64 },
    #[error("the mass matrix is not positive definite")]
    MassNotPositiveDefinite,
    #[error("{what} names row {row} (1-based), but the plant has {dofs} DoFs")]
    RowOutOfRange { what: String, row: usize, dofs: usize },
    #[error("{0}")]
    Inconsistent(String),
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3))
}

/// Reads the binary layout in order, refusing to run past the end.
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], PlantDataError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| PlantDataError::Format(format!("the file ends inside {what} (byte {} of {})", self.at, self.bytes.len())))?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }
    fn u16(&mut self, what: &str) -> Result<usize, PlantDataError> {
        let b = self.take(2, what)?;
        Ok(u16::from_le_bytes([b[0], b[1]]) as usize)
    }
    fn u32(&mut self, what: &str) -> Result<usize, PlantDataError> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
    }
    fn f64s(&mut self, n: usize, what: &str) -> Result<Vec<f64>, PlantDataError> {
        let bytes = self.take(n.checked_mul(8).ok_or_else(|| PlantDataError::Format(format!("{what} is too large")))?, what)?;
        Ok(bytes.chunks_exact(8).map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]])).collect())
    }
    fn text(&mut self, what: &str) -> Result<String, PlantDataError> {
        let n = self.u16(what)?;
        let bytes = self.take(n, what)?;
        String::from_utf8(bytes.to_vec()).map_err(|_| PlantDataError::Format(format!("{what} is not UTF-8")))
    }
}

fn put_text(out: &mut Vec<u8>, text: &str) {
    // Names and descriptions are short; a longer one is cut at a character boundary.
    let mut end = text.len().min(u16::MAX as usize);
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    out.extend_from_slice(&(end as u16).to_le_bytes());
    out.extend_from_slice(&text.as_bytes()[..end]);
}

fn put_matrix(out: &mut Vec<u8>, m: &DMatrix<f64>) {
    for x in m.iter() {
        out.extend_from_slice(&x.to_le_bytes());
    }
}

/// The first entry of `m` that is not finite, 1-based.
fn check_finite(matrix: &'static str, m: &DMatrix<f64>) -> Result<(), PlantDataError> {
    match m.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) => Err(PlantDataError::NotFinite { matrix, row: k % m.nrows() + 1, column: k / m.nrows() + 1 }),
    }
}

/// The worst asymmetry of a square matrix, refused above [`SYMMETRY_TOLERANCE`] (or `tolerance`).
pub fn check_symmetric(matrix: &'static str, m: &DMatrix<f64>, tolerance: f64) -> Result<(), PlantDataError> {
    let scale = m.amax();
    let mut worst = (0.0, 0, 0);
    for j in 0..m.ncols() {
        for i in 0..j {
            let d = (m[(i, j)] - m[(j, i)]).abs();
            if d > worst.0 {
                worst = (d, i, j);
            }
        }
    }
    let relative = if scale > 0.0 { worst.0 / scale } else { 0.0 };
    if relative > tolerance {
        return Err(PlantDataError::NotSymmetric { matrix, row: worst.1 + 1, column: worst.2 + 1, relative });
    }
    Ok(())
}

impl PlantData {
    pub fn dofs(&self) -> usize {
        self.mass.nrows()
    }

    /// The port called `name`.
    pub fn port(&self, name: &str) -> Option<&Port> {
        self.ports.iter().find(|p| p.name == name)
    }

    /// Every check the FMUs make before they use the data.
    pub fn check(&self) -> Result<(), PlantDataError> {
        let n = self.dofs();
        if n == 0 {
            return Err(PlantDataError::Inconsistent("the plant has no DoFs".into()));
        }
        let mut matrices = vec![("mass", &self.mass), ("stiffness", &self.stiffness)];
        if let Some(c) = &self.damping {
            matrices.push(("damping", c));
        }
        for (name, m) in &matrices {
            if m.nrows() != n || m.ncols() != n {
                return Err(PlantDataError::Inconsistent(format!("matrix {name} is {}x{}, the mass matrix {n}x{n}", m.nrows(), m.ncols())));
            }
            check_finite(name, m)?;
            check_symmetric(name, m, SYMMETRY_TOLERANCE)?;
        }
        if self.mass.clone().cholesky().is_none() {
            return Err(PlantDataError::MassNotPositiveDefinite);
        }
        let in_range = |what: String, row: usize| if row < n { Ok(()) } else { Err(PlantDataError::RowOutOfRange { what, row: row + 1, dofs: n }) };
        let mut grounded = vec![false; n];
        for group in &self.ground {
            if group.rows.is_empty() {
                return Err(PlantDataError::Inconsistent(format!("ground group {} has no rows", group.name)));
            }
            for &row in &group.rows {
                in_range(format!("ground group {}", group.name), row)?;
                if std::mem::replace(&mut grounded[row], true) {
                    return Err(PlantDataError::Inconsistent(format!("row {} is tied to the ground twice", row + 1)));
                }
            }
        }
        for &row in &self.modal {
            in_range("the modal rows".into(), row)?;
        }
        for (k, port) in self.ports.iter().enumerate() {
            if port.vector.len() != n {
                return Err(PlantDataError::Inconsistent(format!("port {} has {} entries, the plant {n} DoFs", port.name, port.vector.len())));
            }
            if let Some(row) = port.vector.iter().position(|x| !x.is_finite()) {
                return Err(PlantDataError::Inconsistent(format!("port {} has a non-finite entry at row {}", port.name, row + 1)));
            }
            if self.ports[..k].iter().any(|p| p.name == port.name) {
                return Err(PlantDataError::Inconsistent(format!("port {} is named twice", port.name)));
            }
        }
        if let Some((name, value)) = self.defaults.iter().find(|(_, v)| !v.is_finite()) {
            return Err(PlantDataError::Inconsistent(format!("the default of parameter {name} is {value}")));
        }
        let names: Vec<&str> = self.ground.iter().map(|g| g.name.as_str()).collect();
        if (1..names.len()).any(|k| names[..k].contains(&names[k])) {
            return Err(PlantDataError::Inconsistent("a ground group is named twice".into()));
        }
        Ok(())
    }

    /// The plant with its ground rows held (removed): the structure on a rigid, fixed ground,
    /// as the sensor-mode design of mvms.md 4 sees it.
    pub fn with_ground_held(&self) -> PlantData {
        let held: Vec<usize> = self.ground.iter().flat_map(|g| g.rows.iter().copied()).collect();
        let keep: Vec<usize> = (0..self.dofs()).filter(|r| !held.contains(r)).collect();
        let new_row = |r: usize| keep.iter().position(|&k| k == r);
        let pick = |m: &DMatrix<f64>| DMatrix::from_fn(keep.len(), keep.len(), |i, j| m[(keep[i], keep[j])]);
        PlantData {
            mass: pick(&self.mass),
            stiffness: pick(&self.stiffness),
            damping: self.damping.as_ref().map(pick),
            ground: Vec::new(),
            modal: self.modal.iter().filter_map(|&r| new_row(r)).collect(),
            ports: self.ports.iter().map(|p| Port { name: p.name.clone(), vector: DVector::from_iterator(keep.len(), keep.iter().map(|&r| p.vector[r])) }).collect(),
            description: format!("{} (ground held)", self.description),
            defaults: self.defaults.clone(),
        }
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        let n = self.dofs();
        let mut out = Vec::with_capacity(64 + 8 * n * n * 3 + 8 * n * self.ports.len());
        out.extend_from_slice(MAGIC);
        for value in [VERSION as usize, n, usize::from(self.damping.is_some()), self.ground.len(), self.modal.len(), self.ports.len()] {
            out.extend_from_slice(&(value as u32).to_le_bytes());
        }
        put_matrix(&mut out, &self.mass);
        put_matrix(&mut out, &self.stiffness);
        if let Some(c) = &self.damping {
            put_matrix(&mut out, c);
        }
        for group in &self.ground {
            put_text(&mut out, &group.name);
            out.extend_from_slice(&(group.rows.len() as u32).to_le_bytes());
            for &r in &group.rows {
                out.extend_from_slice(&(r as u32).to_le_bytes());
            }
        }
        for &r in &self.modal {
            out.extend_from_slice(&(r as u32).to_le_bytes());
        }
        for port in &self.ports {
            put_text(&mut out, &port.name);
            for x in port.vector.iter() {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        put_text(&mut out, &self.description);
        out.extend_from_slice(&(self.defaults.len() as u32).to_le_bytes());
        for (name, value) in &self.defaults {
            put_text(&mut out, name);
            out.extend_from_slice(&value.to_le_bytes());
        }
        let digest = fnv1a(&out);
        out.extend_from_slice(&digest.to_le_bytes());
        out
    }

    /// Parses and checks; `origin` names the file in errors.
    pub fn from_bytes(bytes: &[u8]) -> Result<PlantData, PlantDataError> {
        if bytes.len() < 8 + 6 * 4 + 8 || &bytes[..8] != MAGIC {
            return Err(PlantDataError::Format("it does not start with MVMSPLNT".into()));
        }
        let (body, digest) = bytes.split_at(bytes.len() - 8);
        let mut c = Cursor { bytes: body, at: 8 };
        let version = c.u32("the header")?;
        if version != VERSION as usize {
            return Err(PlantDataError::Format(format!("version {version}, this build reads version {VERSION}")));
        }
        let n = c.u32("the header")?;
        let flags = c.u32("the header")?;
        let (groups, modal, ports) = (c.u32("the header")?, c.u32("the header")?, c.u32("the header")?);
        // The size the header announces must fit the file before anything is allocated.
        let matrices = if flags & 1 == 1 { 3 } else { 2 };
        let announced = (n as u128) * (n as u128) * 8 * matrices + (ports as u128) * (n as u128) * 8;
        if announced > body.len() as u128 {
            return Err(PlantDataError::Format(format!("the file is truncated: the header announces {n} DoFs and {ports} ports, more than its {} bytes hold", bytes.len())));
        }
        if fnv1a(body).to_le_bytes() != digest {
            return Err(PlantDataError::Format("the checksum does not match: the file is truncated or was altered".into()));
        }
        let square = |c: &mut Cursor, what: &str| c.f64s(n * n, what).map(|v| DMatrix::from_vec(n, n, v));
        let mass = square(&mut c, "the mass matrix")?;
        let stiffness = square(&mut c, "the stiffness matrix")?;
        let damping = if flags & 1 == 1 { Some(square(&mut c, "the damping matrix")?) } else { None };
        let mut ground = Vec::with_capacity(groups);
        for _ in 0..groups {
            let name = c.text("a ground group's name")?;
            let count = c.u32("a ground group")?;
            let rows = (0..count).map(|_| c.u32("a ground group's rows")).collect::<Result<_, _>>()?;
            ground.push(GroundGroup { name, rows });
        }
        let modal = (0..modal).map(|_| c.u32("the modal rows")).collect::<Result<_, _>>()?;
        let mut port_list = Vec::with_capacity(ports);
        for _ in 0..ports {
            let name = c.text("a port's name")?;
            let vector = DVector::from_vec(c.f64s(n, "a port's vector")?);
            port_list.push(Port { name, vector });
        }
        let description = c.text("the description")?;
        let count = c.u32("the defaults")?;
        let mut defaults = Vec::with_capacity(count.min(1024));
        for _ in 0..count {
            let name = c.text("a default's name")?;
            let value = c.f64s(1, "a default's value")?[0];
            defaults.push((name, value));
        }
        if c.at != body.len() {
            return Err(PlantDataError::Format(format!("{} bytes follow the defaults", body.len() - c.at)));
        }
        let data = PlantData { mass, stiffness, damping, ground, modal, ports: port_list, description, defaults };
        data.check()?;
        Ok(data)
    }

    pub fn read(path: &Path) -> Result<PlantData, PlantDataError> {
        let bytes = std::fs::read(path).map_err(|e| PlantDataError::Read { path: path.display().to_string(), reason: e.to_string() })?;
        PlantData::from_bytes(&bytes)
    }

    pub fn write(&self, path: &Path) -> Result<(), PlantDataError> {
        self.check()?;
        std::fs::write(path, self.to_bytes()).map_err(|e| PlantDataError::Read { path: path.display().to_string(), reason: e.to_string() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> PlantData {
        let mass = DMatrix::from_row_slice(3, 3, &[2.0, 0.1, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0, 1.0]);
        let stiffness = DMatrix::from_row_slice(3, 3, &[3.0, -1.0, 0.0, -1.0, 2.0, -1.0, 0.0, -1.0, 1.0]);
        PlantData {
            mass,
            stiffness,
            damping: None,
            ground: vec![GroundGroup { name: "z".into(), rows: vec![2] }],
            modal: vec![],
            ports: vec![Port { name: "tip".into(), vector: DVector::from_vec(vec![1.0, 0.0, 0.0]) }],
            description: "three masses".into(),
            defaults: vec![("xi".into(), 0.02)],
        }
    }

    #[test]
    fn a_plant_survives_the_round_trip_bit_for_bit() {
        let data = small();
        let bytes = data.to_bytes();
        assert_eq!(PlantData::from_bytes(&bytes).unwrap(), data);
    }

    #[test]
    fn truncated_altered_and_foreign_files_are_refused() {
        let bytes = small().to_bytes();
        assert!(matches!(PlantData::from_bytes(&bytes[..bytes.len() - 3]), Err(PlantDataError::Format(_))));
        let mut altered = bytes.clone();
        altered[60] ^= 1;
        assert!(matches!(PlantData::from_bytes(&altered), Err(PlantDataError::Format(m)) if m.contains("checksum")));
        assert!(PlantData::from_bytes(b"PK\x03\x04 not a plant at all, a zip").is_err());
        // A header that announces more than the file holds is refused before any allocation.
        let mut huge = bytes.clone();
        huge[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(PlantData::from_bytes(&huge), Err(PlantDataError::Format(m)) if m.contains("announces")));
    }

    #[test]
    fn bad_matrices_and_rows_are_named() {
        let mut data = small();
        data.stiffness[(0, 1)] = -1.5;
        assert!(matches!(data.check(), Err(PlantDataError::NotSymmetric { matrix: "stiffness", row: 1, column: 2, .. })));
        let mut data = small();
        data.mass[(2, 2)] = -1.0;
        assert_eq!(data.check(), Err(PlantDataError::MassNotPositiveDefinite));
        let mut data = small();
        data.mass[(1, 1)] = f64::NAN;
        assert!(matches!(data.check(), Err(PlantDataError::NotFinite { matrix: "mass", row: 2, column: 2 })));
        let mut data = small();
        data.ground[0].rows = vec![3];
        assert!(matches!(data.check(), Err(PlantDataError::RowOutOfRange { row: 4, dofs: 3, .. })));
    }
}
