//! Where the master unpacks FMUs and SSPs, and what an interrupted run leaves
//! (docs/simulate.md, "Unpacked FMUs").
//!
//! Each unpacked archive gets a folder `mvms-fmu-*` (or `mvms-ssp-*`) in the temporary
//! directory and, beside it, a lock file of the same name plus `.lock` that the process holds
//! locked while the folder lives. The folder goes when its owner drops it; on SIGINT or SIGTERM
//! the command's signal handler calls [`remove_everything`]; a folder whose owner died without
//! either (SIGKILL, an abort) is found by the next run's [`sweep_abandoned`], which removes
//! every such folder whose lock it can take: no live process holds it.
//!
//! Files being written under a temporary name (the CSV of `mvms simulate`) are listed here
//! too, so that the signal handler removes them rather than leave half a file.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// The folders and files this process must remove if it is interrupted.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn live() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Lists `path` for removal on a signal, until [`untrack`].
pub fn track(path: &Path) {
    live().push(path.to_path_buf());
}

pub fn untrack(path: &Path) {
    live().retain(|p| p != path);
}

fn remove(path: &Path) {
    if path.is_dir() {
        let _ = std::fs::remove_dir_all(path);
    } else {
        let _ = std::fs::remove_file(path);
    }
}

/// Removes every folder and file still listed: what a signal handler calls before it exits.
pub fn remove_everything() {
    let mut list = live();
    for path in list.drain(..) {
        remove(&path);
        // A folder's lock file, which its own guard would have removed.
        let mut lock = path.into_os_string();
        lock.push(".lock");
        let _ = std::fs::remove_file(PathBuf::from(lock));
    }
}

/// The prefixes of the master's folders in the temporary directory.
const PREFIXES: [&str; 2] = ["mvms-fmu-", "mvms-ssp-"];

/// A folder of the temporary directory owned by this process while the value lives.
#[derive(Debug)]
pub struct ScratchFolder {
    path: PathBuf,
    lock_path: PathBuf,
    _lock: File,
}

impl ScratchFolder {
    /// A new folder named `prefix` (one of `mvms-fmu-`, `mvms-ssp-`) and a unique suffix.
    pub fn new(prefix: &str) -> std::io::Result<ScratchFolder> {
        debug_assert!(PREFIXES.contains(&prefix));
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let base = std::env::temp_dir();
        loop {
            let nanos =
                std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
            let name =
                format!("{prefix}{}-{}-{nanos:08x}", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed));
            let path = base.join(&name);
            let lock_path = base.join(format!("{name}.lock"));
            // The lock first, locked, then the folder: a sweeper that meets the folder meets
            // it locked. Should a sweeper take a lock file between its creation and its
            // locking, this name is given up for another.
            let lock = match std::fs::OpenOptions::new().write(true).create_new(true).open(&lock_path) {
                Ok(file) => file,
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            };
            if lock.try_lock().is_err() {
                continue;
            }
            if let Err(e) = std::fs::create_dir(&path) {
                let _ = std::fs::remove_file(&lock_path);
                if e.kind() == std::io::ErrorKind::AlreadyExists {
                    continue;
                }
                return Err(e);
            }
            track(&path);
            return Ok(ScratchFolder { path, lock_path, _lock: lock });
        }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for ScratchFolder {
    fn drop(&mut self) {
        untrack(&self.path);
        let _ = std::fs::remove_dir_all(&self.path);
        let _ = std::fs::remove_file(&self.lock_path);
    }
}

/// Removes the folders (and lone lock files) that processes which died left in the temporary
/// directory: those whose lock file no live process holds. Returns how many folders went.
pub fn sweep_abandoned() -> usize {
    let base = std::env::temp_dir();
    let Ok(entries) = std::fs::read_dir(&base) else { return 0 };
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(folder_name) = name.strip_suffix(".lock") else { continue };
        if !PREFIXES.iter().any(|p| folder_name.starts_with(p)) {
            continue;
        }
        let lock_path = entry.path();
        let Ok(lock) = File::open(&lock_path) else { continue };
        if lock.try_lock().is_err() {
            continue; // its owner lives
        }
        let folder = base.join(folder_name);
        if folder.is_dir() && std::fs::remove_dir_all(&folder).is_ok() {
            removed += 1;
        }
        let _ = std::fs::remove_file(&lock_path);
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_goes_with_its_guard_and_an_abandoned_one_with_the_next_sweep() {
        let kept = ScratchFolder::new("mvms-fmu-").unwrap();
        std::fs::write(kept.path().join("x"), b"x").unwrap();
        // An abandoned folder: its lock file exists and nobody holds it.
        let name = format!("mvms-fmu-test-abandoned-{}", std::process::id());
        let abandoned = std::env::temp_dir().join(&name);
        std::fs::create_dir_all(abandoned.join("binaries")).unwrap();
        std::fs::write(std::env::temp_dir().join(format!("{name}.lock")), b"").unwrap();
        assert!(sweep_abandoned() >= 1);
        assert!(!abandoned.exists());
        // A live folder is held by its lock and stays.
        assert!(kept.path().join("x").is_file());
        let path = kept.path().to_path_buf();
        drop(kept);
        assert!(!path.exists());
    }
}
