//! FMU and SSP archives: the one routine that writes them, used by build.rs (every FMU and
//! `.ssp` of `cargo build --release`) and by the command line's repackaging (`mvms hinf --fmu`,
//! `mvms export-plant`).
//!
//! An archive is an ordered list of entries held in memory. Written, every entry carries the
//! same fixed timestamp, so the same entries give the same bytes; entries under `binaries/`
//! are executable. A file is written under a temporary name and renamed, so a reader never
//! sees half an archive and a failure leaves whatever was there.
//!
//! [`dist`] puts other platforms' binaries into the FMUs of a build and merges the builds of
//! several platforms (`mvms dist`, the distribution build).

use std::io::{Read, Write};
use std::path::Path;

pub mod dist;

/// The most bytes [`Archive::read`] takes out of one archive, over all its entries: our FMUs
/// are a few MB, the system structures that carry them a few tens.
pub const MAX_ARCHIVE_BYTES: u64 = 1 << 30;

/// How the entries are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compression {
    /// An FMU's entries.
    Deflated,
    /// A `.ssp`'s entries: the FMUs inside are compressed already.
    Stored,
}

#[derive(Debug, thiserror::Error)]
pub enum ArchiveError {
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("{path}: not a zip archive: {reason}")]
    NotAnArchive { path: String, reason: String },
    #[error("{path}: its entries hold more than {MAX_ARCHIVE_BYTES} bytes")]
    TooLarge { path: String },
    #[error("{path}: entry {name} is not UTF-8 text")]
    NotText { path: String, name: String },
    #[error("{path} has no entry {name}: is it the archive you meant?")]
    NoEntry { path: String, name: String },
    #[error("two entries are named {0}")]
    SameName(String),
    #[error("writing the archive: {0}")]
    Zip(String),
}

#[derive(Debug, Clone, PartialEq, Eq)]
struct Entry {
    name: String,
    bytes: Vec<u8>,
}

/// The entries of one archive, in order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Archive {
    compression: Compression,
    entries: Vec<Entry>,
    /// Where it was read from, for the messages.
    origin: String,
}

impl Archive {
    /// An empty archive.
    pub fn new(compression: Compression) -> Self {
        Archive { compression, entries: Vec::new(), origin: "the new archive".into() }
    }

    /// Adds an entry at the end.
    ///
    /// # Errors
    /// [`ArchiveError::SameName`] if an entry of that name is there already.
    ///
    /// ```
    /// use fmu_archive::{Archive, Compression};
    /// let mut fmu = Archive::new(Compression::Deflated);
    /// fmu.add("modelDescription.xml", b"<fmiModelDescription/>".to_vec()).unwrap();
    /// assert!(fmu.add("modelDescription.xml", Vec::new()).is_err());
    /// let bytes = fmu.to_bytes().unwrap();
    /// assert_eq!(bytes, fmu.to_bytes().unwrap(), "the same entries, the same bytes");
    /// ```
    pub fn add(&mut self, name: impl Into<String>, bytes: Vec<u8>) -> Result<(), ArchiveError> {
        let name = name.into();
        if self.entry(&name).is_some() {
            return Err(ArchiveError::SameName(name));
        }
        self.entries.push(Entry { name, bytes });
        Ok(())
    }

    /// The contents of entry `name`.
    pub fn entry(&self, name: &str) -> Option<&[u8]> {
        self.entries.iter().find(|e| e.name == name).map(|e| e.bytes.as_slice())
    }

    /// The entry `name` as text.
    ///
    /// # Errors
    /// [`ArchiveError::NoEntry`] if there is none, [`ArchiveError::NotText`] if it is not UTF-8.
    pub fn text(&self, name: &str) -> Result<&str, ArchiveError> {
        let bytes =
            self.entry(name).ok_or_else(|| ArchiveError::NoEntry { path: self.origin.clone(), name: name.into() })?;
        std::str::from_utf8(bytes).map_err(|_| ArchiveError::NotText { path: self.origin.clone(), name: name.into() })
    }

    /// The names of the entries, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|e| e.name.as_str())
    }

    /// Gives entry `name` new contents, in its place.
    ///
    /// # Errors
    /// [`ArchiveError::NoEntry`] if the archive has no such entry: then it is not the archive
    /// the caller thinks.
    pub fn replace(&mut self, name: &str, bytes: Vec<u8>) -> Result<(), ArchiveError> {
        let origin = &self.origin;
        let entry = self
            .entries
            .iter_mut()
            .find(|e| e.name == name)
            .ok_or_else(|| ArchiveError::NoEntry { path: origin.clone(), name: name.into() })?;
        entry.bytes = bytes;
        Ok(())
    }

    /// Reads every file entry of the archive at `path` (directory entries carry nothing).
    ///
    /// # Errors
    /// The file cannot be opened, is not a zip archive, or holds more than
    /// [`MAX_ARCHIVE_BYTES`].
    pub fn read(path: &Path, compression: Compression) -> Result<Self, ArchiveError> {
        let shown = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|source| ArchiveError::Io { path: shown.clone(), source })?;
        Self::from_reader(file, shown, compression)
    }

    /// Reads the archive held in `bytes` (an FMU inside an `.ssp`, say); `origin` names it in
    /// messages.
    ///
    /// # Errors
    /// As [`Archive::read`].
    pub fn from_bytes(bytes: &[u8], origin: impl Into<String>, compression: Compression) -> Result<Self, ArchiveError> {
        Self::from_reader(std::io::Cursor::new(bytes), origin.into(), compression)
    }

    fn from_reader<R: Read + std::io::Seek>(
        reader: R,
        shown: String,
        compression: Compression,
    ) -> Result<Self, ArchiveError> {
        let not_archive =
            |e: zip::result::ZipError| ArchiveError::NotAnArchive { path: shown.clone(), reason: e.to_string() };
        let mut zip = zip::ZipArchive::new(reader).map_err(not_archive)?;
        let mut archive = Archive { compression, entries: Vec::new(), origin: shown.clone() };
        let mut left = MAX_ARCHIVE_BYTES;
        for index in 0..zip.len() {
            let entry = zip.by_index(index).map_err(not_archive)?;
            if entry.is_dir() {
                continue;
            }
            let name = entry.name().to_owned();
            let mut bytes = Vec::new();
            // The sizes an archive declares are not trusted: at most what is left is read.
            entry
                .take(left + 1)
                .read_to_end(&mut bytes)
                .map_err(|source| ArchiveError::Io { path: format!("{shown}: {name}"), source })?;
            left =
                left.checked_sub(bytes.len() as u64).ok_or_else(|| ArchiveError::TooLarge { path: shown.clone() })?;
            archive.add(name, bytes)?;
        }
        Ok(archive)
    }

    /// Where the archive was read from, as messages name it.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// Removes every entry, keeping the compression and the origin.
    fn cleared(&self) -> Archive {
        Archive { compression: self.compression, entries: Vec::new(), origin: self.origin.clone() }
    }

    /// The archive's bytes: every entry with the same fixed timestamp, those under
    /// `binaries/` executable.
    ///
    /// # Errors
    /// [`ArchiveError::Zip`] if the zip writer refuses an entry.
    pub fn to_bytes(&self) -> Result<Vec<u8>, ArchiveError> {
        let method = match self.compression {
            Compression::Deflated => zip::CompressionMethod::Deflated,
            Compression::Stored => zip::CompressionMethod::Stored,
        };
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(method)
            .last_modified_time(zip::DateTime::default());
        let fail = |e: &dyn std::fmt::Display| ArchiveError::Zip(e.to_string());
        let mut writer = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
        for entry in &self.entries {
            let mode = if entry.name.starts_with("binaries/") { 0o755 } else { 0o644 };
            writer.start_file(entry.name.as_str(), options.unix_permissions(mode)).map_err(|e| fail(&e))?;
            writer.write_all(&entry.bytes).map_err(|e| fail(&e))?;
        }
        Ok(writer.finish().map_err(|e| fail(&e))?.into_inner())
    }

    /// Writes the archive to `path`, under a temporary name first.
    ///
    /// # Errors
    /// [`ArchiveError::Zip`] as [`Archive::to_bytes`], or the file cannot be written.
    pub fn write(&self, path: &Path) -> Result<(), ArchiveError> {
        let bytes = self.to_bytes()?;
        mvms_files::write_atomically(path, &bytes)
            .map_err(|source| ArchiveError::Io { path: path.display().to_string(), source })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder() -> std::path::PathBuf {
        let folder =
            std::env::temp_dir().join(format!("fmu-archive-{}-{:?}", std::process::id(), std::thread::current().id()));
        std::fs::create_dir_all(&folder).unwrap();
        folder
    }

    #[test]
    fn what_is_written_reads_back_entry_for_entry_and_the_binaries_are_executable() {
        let mut fmu = Archive::new(Compression::Deflated);
        fmu.add("modelDescription.xml", b"<x/>".to_vec()).unwrap();
        fmu.add("binaries/linux64/m.so", vec![0x7f, b'E', b'L', b'F']).unwrap();
        fmu.add("resources/data.json", vec![b'{'; 10_000]).unwrap();
        let path = folder().join("m.fmu");
        fmu.write(&path).unwrap();
        let back = Archive::read(&path, Compression::Deflated).unwrap();
        assert_eq!(
            back.names().collect::<Vec<_>>(),
            ["modelDescription.xml", "binaries/linux64/m.so", "resources/data.json"]
        );
        assert_eq!(back.entry("resources/data.json"), fmu.entry("resources/data.json"));
        // The modes as another reader sees them.
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        assert_eq!(zip.by_name("binaries/linux64/m.so").unwrap().unix_mode(), Some(0o100755));
        assert_eq!(zip.by_name("modelDescription.xml").unwrap().unix_mode(), Some(0o100644));
        assert_eq!(zip.by_name("resources/data.json").unwrap().compression(), zip::CompressionMethod::Deflated);
    }

    #[test]
    fn a_replacement_needs_the_entry_and_keeps_its_place() {
        let mut ssp = Archive::new(Compression::Stored);
        ssp.add("SystemStructure.ssd", b"a".to_vec()).unwrap();
        ssp.add("resources/A.fmu", b"b".to_vec()).unwrap();
        ssp.replace("SystemStructure.ssd", b"c".to_vec()).unwrap();
        assert_eq!(ssp.names().next(), Some("SystemStructure.ssd"));
        assert_eq!(ssp.text("SystemStructure.ssd").unwrap(), "c");
        let e = ssp.replace("resources/B.fmu", Vec::new()).unwrap_err().to_string();
        assert_eq!(e, "the new archive has no entry resources/B.fmu: is it the archive you meant?");
    }

    #[test]
    fn a_file_that_is_not_an_archive_is_named_and_nothing_is_left_half_written() {
        let folder = folder();
        let path = folder.join("not.fmu");
        std::fs::write(&path, b"plain text").unwrap();
        let e = Archive::read(&path, Compression::Deflated).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}: not a zip archive", path.display())), "{e}");
        let missing = Archive::read(&folder.join("missing.fmu"), Compression::Deflated).unwrap_err();
        assert!(matches!(missing, ArchiveError::Io { .. }));
        // A write into a folder that does not exist fails and leaves no file behind.
        let nowhere = folder.join("no/such/folder/a.fmu");
        assert!(Archive::new(Compression::Deflated).write(&nowhere).is_err());
        assert!(!nowhere.exists());
    }
}
