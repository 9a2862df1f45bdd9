//! FMU state snapshots (fmi2GetFMUstate, fmi3GetFMUState) and their serialised form, the same
//! bytes under both standards.
//!
//! Blob layout, little-endian throughout:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `MVMSFMU\x02` |
//! | 4 | format version (1) |
//! | 4 | n = length of the payload that follows, up to the checksum |
//! | n | payload: GUID (u16 length + UTF-8), phase (u8), flags (u8), start time, time (f64), values (u32 count + f64s), model state (u32 count + f64s) |
//! | 4 | CRC-32 of everything before it |
//!
//! Every f64 is stored by its bits, so a restored state continues bit for bit.

use super::phase::Phase;

const MAGIC: &[u8; 8] = b"MVMSFMU\x02";
const FORMAT_VERSION: u32 = 1;
const HEADER: usize = 16;

/// Everything needed to continue an instance from where it was.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub guid: String,
    pub phase: Phase,
    pub start_time: f64,
    pub time: f64,
    pub needs_initialize: bool,
    pub outputs_stale: bool,
    pub values: Vec<f64>,
    pub model_state: Vec<f64>,
}

/// Marks memory that holds a snapshot handed out by fmi2GetFMUstate or fmi3GetFMUState.
pub const SNAPSHOT_MAGIC: u64 = 0x4d56_4d53_5354_4154;

/// The boxed form behind an fmi2FMUstate or fmi3FMUState pointer.
pub struct SnapshotBox {
    pub magic: u64,
    pub snapshot: Snapshot,
}

#[derive(Debug, PartialEq, Eq, thiserror::Error)]
pub enum BlobError {
    #[error("the blob is {0} bytes long, too short to be a serialized state of this FMU")]
    TooShort(usize),
    #[error("the blob does not start with this FMU's magic number: it is not a state serialized by it")]
    Foreign,
    #[error("the blob has format version {0}; this FMU reads version {FORMAT_VERSION}")]
    Version(u32),
    #[error("the blob declares {declared} payload bytes but holds {actual}: it is truncated or padded")]
    Length { declared: usize, actual: usize },
    #[error("the blob's checksum does not match: it is corrupted")]
    Checksum,
    #[error("the blob's payload is malformed: {0}")]
    Malformed(&'static str),
}

impl Snapshot {
    pub fn serialize(&self) -> Vec<u8> {
        let mut payload = Vec::with_capacity(64 + 8 * (self.values.len() + self.model_state.len()));
        payload.extend_from_slice(&(self.guid.len() as u16).to_le_bytes());
        payload.extend_from_slice(self.guid.as_bytes());
        payload.push(self.phase.code());
        payload.push(u8::from(self.needs_initialize) | (u8::from(self.outputs_stale) << 1));
        payload.extend_from_slice(&self.start_time.to_bits().to_le_bytes());
        payload.extend_from_slice(&self.time.to_bits().to_le_bytes());
        for list in [&self.values, &self.model_state] {
            payload.extend_from_slice(&(list.len() as u32).to_le_bytes());
            for x in list.iter() {
                payload.extend_from_slice(&x.to_bits().to_le_bytes());
            }
        }
        let mut blob = Vec::with_capacity(HEADER + payload.len() + 4);
        blob.extend_from_slice(MAGIC);
        blob.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        blob.extend_from_slice(&(payload.len() as u32).to_le_bytes());
        blob.extend_from_slice(&payload);
        let crc = crc32fast::hash(&blob);
        blob.extend_from_slice(&crc.to_le_bytes());
        blob
    }

    pub fn deserialize(blob: &[u8]) -> Result<Snapshot, BlobError> {
        if blob.len() < HEADER + 4 {
            return Err(BlobError::TooShort(blob.len()));
        }
        if &blob[..8] != MAGIC {
            return Err(BlobError::Foreign);
        }
        let version = u32::from_le_bytes(blob[8..12].try_into().expect("4 bytes"));
        if version != FORMAT_VERSION {
            return Err(BlobError::Version(version));
        }
        let declared = u32::from_le_bytes(blob[12..16].try_into().expect("4 bytes")) as usize;
        let actual = blob.len() - HEADER - 4;
        if declared != actual {
            return Err(BlobError::Length { declared, actual });
        }
        let (body, crc) = blob.split_at(blob.len() - 4);
        if crc32fast::hash(body) != u32::from_le_bytes(crc.try_into().expect("4 bytes")) {
            return Err(BlobError::Checksum);
        }
        let mut reader = Reader { bytes: &body[HEADER..] };
        let guid_len = u16::from_le_bytes(reader.take::<2>()?) as usize;
        let guid = std::str::from_utf8(reader.take_slice(guid_len)?)
            .map_err(|_| BlobError::Malformed("GUID is not UTF-8"))?
            .to_owned();
        let phase = Phase::from_code(reader.take::<1>()?[0]).ok_or(BlobError::Malformed("unknown phase"))?;
        let flags = reader.take::<1>()?[0];
        let start_time = f64::from_bits(u64::from_le_bytes(reader.take::<8>()?));
        let time = f64::from_bits(u64::from_le_bytes(reader.take::<8>()?));
        let values = reader.take_f64_list()?;
        let model_state = reader.take_f64_list()?;
        if !reader.bytes.is_empty() {
            return Err(BlobError::Malformed("trailing bytes"));
        }
        Ok(Snapshot {
            guid,
            phase,
            start_time,
            time,
            needs_initialize: flags & 1 != 0,
            outputs_stale: flags & 2 != 0,
            values,
            model_state,
        })
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take_slice(&mut self, n: usize) -> Result<&'a [u8], BlobError> {
        if self.bytes.len() < n {
            return Err(BlobError::Malformed("payload ends early"));
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }

    fn take<const N: usize>(&mut self) -> Result<[u8; N], BlobError> {
        Ok(self.take_slice(N)?.try_into().expect("N bytes"))
    }

    fn take_f64_list(&mut self) -> Result<Vec<f64>, BlobError> {
        let count = u32::from_le_bytes(self.take::<4>()?) as usize;
        let raw = self.take_slice(count.checked_mul(8).ok_or(BlobError::Malformed("count overflows"))?)?;
        Ok(raw.chunks_exact(8).map(|c| f64::from_bits(u64::from_le_bytes(c.try_into().expect("8 bytes")))).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Snapshot {
        Snapshot {
            guid: "{abc}".into(),
            phase: Phase::StepComplete,
            start_time: 0.0,
            time: 1.2345678901234567,
            needs_initialize: false,
            outputs_stale: true,
            values: vec![1.0, -0.0, f64::MIN_POSITIVE, 3.3e-300],
            model_state: vec![0.1, 0.2],
        }
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let s = sample();
        let back = Snapshot::deserialize(&s.serialize()).unwrap();
        assert_eq!(back.values[1].to_bits(), (-0.0f64).to_bits());
        assert_eq!(back, s);
    }

    #[test]
    fn every_truncation_and_every_flipped_byte_is_refused() {
        let blob = sample().serialize();
        for n in 0..blob.len() {
            assert!(Snapshot::deserialize(&blob[..n]).is_err(), "truncated to {n}");
        }
        for i in 0..blob.len() {
            let mut bad = blob.clone();
            bad[i] ^= 0x10;
            assert!(Snapshot::deserialize(&bad).is_err(), "byte {i} flipped");
        }
        assert_eq!(Snapshot::deserialize(&[0u8; 64]), Err(BlobError::Foreign));
    }
}
