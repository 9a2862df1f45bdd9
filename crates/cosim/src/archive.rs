//! Unpacking an FMU or an SSP (both zip archives) with bounds, so that no archive can fill the
//! disk, take the master's memory, or put a file outside the folder it is unpacked into.
//!
//! Before anything is written, the entry count and every entry's declared size are checked,
//! and each entry's name must stay inside the archive; links are refused (a link entry could
//! point at any file of the machine, which the master would then load or read). While
//! unpacking, the bytes actually inflated are counted against the same bounds, since a
//! declared size can lie.

use std::io::{Read, Write};
use std::path::Path;

use mvms_files::bounded::{open_regular, read_at_most};

/// The bounds one kind of archive is unpacked within (docs/simulate.md, "Limits").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// What the archive is, in messages: "FMU" or "SSP".
    pub kind: &'static str,
    pub entries: usize,
    /// All entries together, unpacked.
    pub total_bytes: u64,
}

/// An FMU: the largest of the catalogue unpacks to 12 MB; a user's exported plant with every
/// mode of a large model stays far below 1 GiB.
pub const FMU: Limits = Limits { kind: "FMU", entries: 10_000, total_bytes: 1 << 30 };

/// An SSP holds its FMUs: several of the largest.
pub const SSP: Limits = Limits { kind: "SSP", entries: 100_000, total_bytes: 4 << 30 };

/// The largest modelDescription.xml, SSD or SSV read: the SSD of a system of 100,000 components
/// and connections is about 30 MB.
pub const MAX_TEXT_BYTES: u64 = 64 << 20;

fn open(path: &Path, limits: Limits) -> Result<zip::ZipArchive<std::fs::File>, String> {
    let file = open_regular(path).map_err(|e| e.to_string())?;
    let archive =
        zip::ZipArchive::new(file).map_err(|e| format!("not a readable {} (zip) archive: {e}", limits.kind))?;
    if archive.len() > limits.entries {
        return Err(format!(
            "it has {} entries, more than the {} an {} may have",
            archive.len(),
            limits.entries,
            limits.kind
        ));
    }
    Ok(archive)
}

/// Unpacks the archive at `path` into the folder `into`, within `limits`.
pub fn unpack(path: &Path, into: &Path, limits: Limits) -> Result<(), String> {
    let mut archive = open(path, limits)?;
    let mut declared: u64 = 0;
    for i in 0..archive.len() {
        let entry = archive.by_index_raw(i).map_err(|e| format!("entry {i}: {e}"))?;
        if entry.enclosed_name().is_none() {
            return Err(format!("entry {:?} would leave the folder it is unpacked into", entry.name()));
        }
        if entry.is_symlink() {
            return Err(format!("entry {:?} is a link; links are not unpacked", entry.name()));
        }
        declared = declared.saturating_add(entry.size());
        if declared > limits.total_bytes {
            return Err(format!(
                "its entries unpack to more than the {} bytes an {} may hold (at entry {:?})",
                limits.total_bytes,
                limits.kind,
                entry.name()
            ));
        }
    }
    let mut written: u64 = 0;
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).map_err(|e| format!("entry {i}: {e}"))?;
        let name = entry.name().to_owned();
        let Some(relative) = entry.enclosed_name() else {
            return Err(format!("entry {name:?} would leave the folder it is unpacked into"));
        };
        let target = into.join(relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&target).map_err(|e| format!("{name}: {e}"))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| format!("{name}: {e}"))?;
        }
        let mut out = std::fs::File::create(&target).map_err(|e| format!("{name}: {e}"))?;
        let room = limits.total_bytes - written;
        let copied = std::io::copy(&mut (&mut entry).take(room.saturating_add(1)), &mut out)
            .map_err(|e| format!("cannot unpack {name}: {e}"))?;
        written += copied;
        if written > limits.total_bytes {
            return Err(format!(
                "its entries unpack to more than the {} bytes an {} may hold (at entry {name:?}, whose \
                 declared size is {})",
                limits.total_bytes,
                limits.kind,
                entry.size()
            ));
        }
        out.flush().map_err(|e| format!("{name}: {e}"))?;
    }
    Ok(())
}

/// The entry `name` of the archive at `path`, at most `limit` bytes, without unpacking the rest.
pub fn read_entry(path: &Path, name: &str, limit: u64, limits: Limits) -> Result<Vec<u8>, String> {
    let mut archive = open(path, limits)?;
    let entry = archive.by_name(name).map_err(|e| format!("{name}: {e}"))?;
    if entry.size() > limit {
        return Err(format!("{name} unpacks to {} bytes, more than the {limit} bytes read", entry.size()));
    }
    read_at_most(entry, limit).map_err(|e| format!("{name}: {e}"))
}

/// Whether a name given in a system or a description (a `source`, a `modelIdentifier`) is a
/// path relative to its folder that stays inside it: no root, no drive, no `..`, no backslash
/// (which Windows reads as a separator), no URI scheme, no NUL.
pub fn stays_inside(name: &str) -> bool {
    use std::path::Component;
    if name.is_empty() || name.contains(['\\', '\0']) {
        return false;
    }
    // A scheme ("file:", "http:") or a drive ("C:") before the first separator.
    if name.split('/').next().is_some_and(|first| first.contains(':')) {
        return false;
    }
    Path::new(name).components().all(|c| matches!(c, Component::Normal(_) | Component::CurDir))
}

/// Whether `name` is a plain file name: a relative path of one component.
pub fn is_plain_file_name(name: &str) -> bool {
    stays_inside(name) && !name.contains('/') && name != "."
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_leave_their_folder_are_told_apart() {
        for good in ["resources/A.fmu", "A.fmu", "./x/y.ssv", "a b/c.fmu"] {
            assert!(stays_inside(good), "{good}");
        }
        for bad in ["../A.fmu", "x/../../A.fmu", "/tmp/A.fmu", "C:/A.fmu", "file:///A.fmu", "a\\b", "", "x\0"] {
            assert!(!stays_inside(bad), "{bad}");
        }
        assert!(is_plain_file_name("Mvms2Dof"));
        for bad in ["../lib", "a/b", ".", "..", "/x", "c:x"] {
            assert!(!is_plain_file_name(bad), "{bad}");
        }
    }
}
