//! Writing a file so that a reader sees either the old file or the whole new one, never a
//! half-written one, and a failed command leaves what was there.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Where a file is written before it takes its name: a hidden name beside `path` that no other
/// writer uses, the process id, a counter of this process and the clock in it, opened with
/// `create_new` so that a name in use is never shared. The file is open for writing.
///
/// # Errors
/// The folder's error when a file cannot be created in it (it does not exist, it is not
/// writable).
pub fn temporary_beside(path: &Path) -> std::io::Result<(PathBuf, std::fs::File)> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    loop {
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
        let count = COUNTER.fetch_add(1, Ordering::Relaxed);
        let temporary = folder.join(format!(".{name}.{}-{count}-{nanos:08x}.partial", std::process::id()));
        match std::fs::OpenOptions::new().write(true).create_new(true).open(&temporary) {
            Ok(file) => return Ok((temporary, file)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Whether `path` names something that exists and is not a regular file or a folder: a
/// device, a pipe or a socket, which is written to as it is rather than replaced.
pub fn is_special(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Writes `content` to a temporary file beside `path`, flushes it to disk, then renames it
/// over `path` (atomic on one file system). On error the temporary file is removed and `path`
/// is as it was. A `path` that is a device or a pipe (`/dev/stdout`, a FIFO) is written to
/// directly: renaming over it would replace the device with a file.
///
/// # Errors
/// The first I/O error of creating, writing, syncing or renaming the temporary file, or of
/// writing the device; `path` then holds what it held before (a device may hold part).
pub fn write_atomically(path: &Path, content: &[u8]) -> std::io::Result<()> {
    if is_special(path) {
        let mut target = std::fs::OpenOptions::new().write(true).open(path)?;
        return target.write_all(content).and_then(|()| target.flush());
    }
    let (temporary, mut file) = temporary_beside(path)?;
    let result = (|| {
        file.write_all(content)?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&temporary, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let folder = std::env::temp_dir().join(format!("mvms-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        let target = folder.join("out.txt");
        write_atomically(&target, b"old").unwrap();
        // A target that is a folder cannot be renamed over: the write fails.
        let blocked = folder.join("blocked");
        std::fs::create_dir_all(blocked.join("inside")).unwrap();
        assert!(write_atomically(&blocked, b"new").is_err());
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        write_atomically(&target, b"new").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        let leftovers: Vec<_> = std::fs::read_dir(&folder)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
            .collect();
        assert!(leftovers.is_empty());
        std::fs::remove_dir_all(&folder).unwrap();
    }

    #[test]
    fn two_writers_of_one_name_never_share_a_temporary_and_a_device_stays_a_device() {
        let folder = std::env::temp_dir().join(format!("mvms-atomic-two-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        let target = folder.join("out.txt");
        let (a, _) = temporary_beside(&target).unwrap();
        let (b, _) = temporary_beside(&target).unwrap();
        assert_ne!(a, b);
        #[cfg(unix)]
        {
            write_atomically(Path::new("/dev/null"), b"gone").unwrap();
            assert!(is_special(Path::new("/dev/null")));
        }
        std::fs::remove_dir_all(&folder).unwrap();
    }
}
