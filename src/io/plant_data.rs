//! The byte layout of a plant file: how [`PlantData`] (structure/plant_data.rs) is written to and
//! read from the file the plant FMUs carry in their resources/ and `mvms export-plant` writes.
//!
//! Binary, little-endian, so that 100 x 100 matrices load in microseconds and bit for bit:
//!
//! ```text
//! magic "MVMSPLNT", u32 version (2), u32 dofs n, u32 flags (bit 0: damping present),
//! u32 ground groups G, u32 modal rows R, u32 ports P,
//! f64[n*n] mass, f64[n*n] stiffness, [f64[n*n] damping]   (column-major)
//! G x { u16 name length, name (UTF-8), u32 row count, u32 rows[] }   (0-based rows)
//! u32 modal rows[R]
//! P x { u16 name length, name, f64[n] vector }
//! u16 description length, description
//! u32 defaults D, D x { u16 name length, name, f64 value }
//! u32 decompositions K, K x { u64 matrix digest, u32 size s, f64[s*s] V (column-major),
//!                             u32 blocks B, B x { u32 first column, u32 size (1 or 2), f64[4] } }
//! u64 FNV-1a of every byte before it
//! ```
//!
//! Version 1 files end after the defaults (no decompositions) and are still read.
//!
//! The defaults are start values of the FMU's parameters that this plant brings along (the
//! damping ratio `mvms export-plant --xi` chose, for example). The decompositions are the
//! eigen-decompositions of the coupled components of the plant's system matrix for the
//! settings its writer chose (`lti::ComponentDecomposition`): they spare an instance the
//! eigenvalue computation, and a decomposition that does not reproduce the matrix it names
//! is refused when the instance is built (docs/models.md 2.4).
//!
//! [`PlantData::check`] runs at every read: sizes, finiteness, symmetry of M, K (and C),
//! positive definiteness of M, rows in range, unique names, and the checksum (a truncated or
//! altered file is refused).

use std::path::Path;

use nalgebra::{DMatrix, DVector};

// The plant's data is the structure layer's; this module gives it its byte layout.
use crate::structure::plant_data::{GroundGroup, PlantData, PlantDataError, Port};

pub const MAGIC: &[u8; 8] = b"MVMSPLNT";
/// The most DoFs a plant file may have: a Craig-Bampton plant is reduced, and 5,000 DoFs with
/// damping are 600 MB of matrices already.
pub const MAX_DOFS: usize = 5_000;
/// The largest plant file [`PlantData::read`] opens.
pub const MAX_FILE_BYTES: u64 = 3 * (MAX_DOFS * MAX_DOFS * 8) as u64 + (64 << 20);
pub const VERSION: u32 = 2;
/// The oldest version this build reads.
pub const FIRST_VERSION: u32 = 1;

use crate::lti::ComponentDecomposition;
use mvms_files::digest::fnv1a;

/// Reads the binary layout in order, refusing to run past the end.
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    /// The bytes not read yet: what bounds any allocation the file asks for.
    fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], PlantDataError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| {
            PlantDataError::Format(format!("the file ends inside {what} (byte {} of {})", self.at, self.bytes.len()))
        })?;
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
        let bytes =
            self.take(n.checked_mul(8).ok_or_else(|| PlantDataError::Format(format!("{what} is too large")))?, what)?;
        Ok(bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect())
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

/// The decompositions section (version 2); each count is bounded by the bytes left before
/// anything is allocated, as elsewhere in the file.
fn read_decompositions(c: &mut Cursor) -> Result<Vec<ComponentDecomposition>, PlantDataError> {
    let count = c.u32("the decompositions")?;
    // A decomposition takes at least 8 + 4 + 8 + 4 bytes (one state, no block).
    let mut list = Vec::with_capacity(count.min(c.remaining() / 24));
    for k in 0..count {
        let what = format!("decomposition {}", k + 1);
        let digest = c.take(8, &what)?;
        let matrix_digest = u64::from_le_bytes(digest.try_into().expect("8 bytes"));
        let size = c.u32(&what)?;
        if size > 2 * MAX_DOFS + 64 {
            return Err(PlantDataError::Format(format!("{what} announces {size} states, more than a plant has")));
        }
        let vectors = DMatrix::from_vec(size, size, c.f64s(size * size, &what)?);
        let blocks = c.u32(&what)?;
        if blocks > size {
            return Err(PlantDataError::Format(format!("{what} announces {blocks} blocks for {size} states")));
        }
        let mut list_of_blocks = Vec::with_capacity(blocks);
        for _ in 0..blocks {
            let (start, block) = (c.u32(&what)?, c.u32(&what)?);
            let e = c.f64s(4, &what)?;
            list_of_blocks.push((start, block, [e[0], e[1], e[2], e[3]]));
        }
        list.push(ComponentDecomposition { matrix_digest, vectors, blocks: list_of_blocks });
    }
    Ok(list)
}

impl PlantData {
    pub fn to_bytes(&self) -> Vec<u8> {
        let n = self.dofs();
        let mut out = Vec::with_capacity(64 + 8 * n * n * 3 + 8 * n * self.ports.len());
        out.extend_from_slice(MAGIC);
        for value in [
            VERSION as usize,
            n,
            usize::from(self.damping.is_some()),
            self.ground.len(),
            self.modal.len(),
            self.ports.len(),
        ] {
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
        out.extend_from_slice(&(self.decompositions.len() as u32).to_le_bytes());
        for d in &self.decompositions {
            out.extend_from_slice(&d.matrix_digest.to_le_bytes());
            out.extend_from_slice(&(d.vectors.nrows() as u32).to_le_bytes());
            put_matrix(&mut out, &d.vectors);
            out.extend_from_slice(&(d.blocks.len() as u32).to_le_bytes());
            for &(start, size, entries) in &d.blocks {
                out.extend_from_slice(&(start as u32).to_le_bytes());
                out.extend_from_slice(&(size as u32).to_le_bytes());
                for x in entries {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }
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
        if !(FIRST_VERSION as usize..=VERSION as usize).contains(&version) {
            return Err(PlantDataError::Format(format!(
                "version {version}, this build reads versions {FIRST_VERSION} to {VERSION}"
            )));
        }
        let n = c.u32("the header")?;
        if n > MAX_DOFS {
            return Err(PlantDataError::Format(format!(
                "the header announces {n} DoFs, more than the {MAX_DOFS} a plant file may have"
            )));
        }
        let flags = c.u32("the header")?;
        let (groups, modal, ports) = (c.u32("the header")?, c.u32("the header")?, c.u32("the header")?);
        // The size the header announces must fit the file before anything is allocated.
        let matrices = if flags & 1 == 1 { 3 } else { 2 };
        let announced = (n as u128) * (n as u128) * 8 * matrices + (ports as u128) * (n as u128) * 8;
        if announced > body.len() as u128 {
            return Err(PlantDataError::Format(format!(
                "the file is truncated: the header announces {n} DoFs and {ports} ports, more than its {} bytes hold",
                bytes.len()
            )));
        }
        if fnv1a(body).to_le_bytes() != digest {
            return Err(PlantDataError::Format(
                "the checksum does not match: the file is truncated or was altered".into(),
            ));
        }
        let square = |c: &mut Cursor, what: &str| c.f64s(n * n, what).map(|v| DMatrix::from_vec(n, n, v));
        let mass = square(&mut c, "the mass matrix")?;
        let stiffness = square(&mut c, "the stiffness matrix")?;
        let damping = if flags & 1 == 1 { Some(square(&mut c, "the damping matrix")?) } else { None };
        // Every count the file gives is bounded by the bytes left: a ground group takes at
        // least 6 bytes, a port at least 2 + 8 n.
        let mut ground = Vec::with_capacity(groups.min(c.remaining() / 6));
        for _ in 0..groups {
            let name = c.text("a ground group's name")?;
            let count = c.u32("a ground group")?;
            let rows = (0..count).map(|_| c.u32("a ground group's rows")).collect::<Result<_, _>>()?;
            ground.push(GroundGroup { name, rows });
        }
        let modal = (0..modal).map(|_| c.u32("the modal rows")).collect::<Result<_, _>>()?;
        let mut port_list = Vec::with_capacity(ports.min(c.remaining() / (2 + 8 * n)));
        for _ in 0..ports {
            let name = c.text("a port's name")?;
            let vector = DVector::from_vec(c.f64s(n, "a port's vector")?);
            port_list.push(Port { name, vector });
        }
        let description = c.text("the description")?;
        let count = c.u32("the defaults")?;
        let mut defaults = Vec::with_capacity(count.min(c.remaining() / 10));
        for _ in 0..count {
            let name = c.text("a default's name")?;
            let value = c.f64s(1, "a default's value")?[0];
            defaults.push((name, value));
        }
        let decompositions = if version >= 2 { read_decompositions(&mut c)? } else { Vec::new() };
        if c.at != body.len() {
            return Err(PlantDataError::Format(format!("{} bytes follow the last section", body.len() - c.at)));
        }
        let data = PlantData {
            mass,
            stiffness,
            damping,
            ground,
            modal,
            ports: port_list,
            description,
            defaults,
            decompositions,
        };
        data.check()?;
        Ok(data)
    }

    pub fn read(path: &Path) -> Result<PlantData, PlantDataError> {
        let size = std::fs::metadata(path)
            .map_err(|e| PlantDataError::Read { path: path.display().to_string(), reason: e.to_string() })?
            .len();
        if size > MAX_FILE_BYTES {
            return Err(PlantDataError::Format(format!(
                "the file has {size} bytes, more than the {MAX_FILE_BYTES} a plant file may have (about {MAX_DOFS} DoFs)"
            )));
        }
        let bytes = std::fs::read(path)
            .map_err(|e| PlantDataError::Read { path: path.display().to_string(), reason: e.to_string() })?;
        PlantData::from_bytes(&bytes)
    }

    pub fn write(&self, path: &Path) -> Result<(), PlantDataError> {
        self.check()?;
        mvms_files::write_atomically(path, &self.to_bytes())
            .map_err(|e| PlantDataError::Read { path: path.display().to_string(), reason: e.to_string() })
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
            decompositions: Vec::new(),
        }
    }

    #[test]
    fn a_plant_survives_the_round_trip_bit_for_bit() {
        let data = small();
        let bytes = data.to_bytes();
        assert_eq!(PlantData::from_bytes(&bytes).unwrap(), data);
    }

    /// Version 2's decompositions come back bit for bit; a version 1 file (no decompositions
    /// section) is still read; a decomposition section that announces more than the file holds
    /// is refused before anything is allocated.
    #[test]
    fn decompositions_survive_the_round_trip_and_version_1_is_read() {
        let mut data = small();
        data.decompositions = vec![ComponentDecomposition {
            matrix_digest: 0x0123_4567_89ab_cdef,
            vectors: DMatrix::from_fn(3, 3, |i, j| (i * 3 + j) as f64 - 0.5),
            blocks: vec![(0, 1, [-2.0, 0.0, 0.0, 0.0]), (1, 2, [-0.1, 3.0, -3.0, -0.1])],
        }];
        let bytes = data.to_bytes();
        assert_eq!(PlantData::from_bytes(&bytes).unwrap(), data);
        // Version 1: the same bytes up to the defaults, then the checksum.
        let plain = small();
        let mut old = plain.to_bytes();
        old.truncate(old.len() - 8 - 4);
        old[8..12].copy_from_slice(&1u32.to_le_bytes());
        let digest = fnv1a(&old);
        old.extend_from_slice(&digest.to_le_bytes());
        assert_eq!(PlantData::from_bytes(&old).unwrap(), plain);
        // A count of decompositions far beyond the bytes left.
        let mut huge = plain.to_bytes();
        let at = huge.len() - 8 - 4;
        huge[at..at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        huge.truncate(huge.len() - 8);
        let digest = fnv1a(&huge);
        huge.extend_from_slice(&digest.to_le_bytes());
        assert!(
            matches!(PlantData::from_bytes(&huge), Err(PlantDataError::Format(m)) if m.contains("decomposition 1"))
        );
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
        assert!(matches!(
            data.check(),
            Err(PlantDataError::NotSymmetric { matrix: "stiffness", row: 1, column: 2, .. })
        ));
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
