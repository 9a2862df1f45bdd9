//! Reading a file a user named, with a bound: only a regular file (a FIFO would block forever,
//! `/dev/zero` would never end), and never more than a stated number of bytes, checked before
//! anything is allocated for it and again while reading (a file may grow between the two).

use std::io::Read;
use std::path::Path;

/// Why a named file is not read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BoundedReadError {
    #[error("cannot read it: {0}")]
    Io(String),
    #[error("it is not a regular file (a {0}); only regular files are read")]
    NotRegular(&'static str),
    #[error("it holds more than the {limit} bytes read from such a file")]
    TooLarge { limit: u64 },
    #[error("it is not UTF-8 text")]
    NotText,
}

/// What kind of file system object `metadata` describes, in a message's words.
fn kind(metadata: &std::fs::Metadata) -> &'static str {
    let file_type = metadata.file_type();
    if file_type.is_dir() {
        return "folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "named pipe";
        }
        if file_type.is_char_device() || file_type.is_block_device() {
            return "device";
        }
        if file_type.is_socket() {
            return "socket";
        }
    }
    "special file"
}

/// Opens `path` for reading if it is a regular file (after following links), refusing any
/// other kind before opening it: opening a FIFO for reading blocks until a writer comes.
///
/// # Errors
/// [`BoundedReadError::NotRegular`] naming the kind of file found, or
/// [`BoundedReadError::Io`] when it cannot be looked at or opened.
pub fn open_regular(path: &Path) -> Result<std::fs::File, BoundedReadError> {
    let metadata = std::fs::metadata(path).map_err(|e| BoundedReadError::Io(e.to_string()))?;
    if !metadata.is_file() {
        return Err(BoundedReadError::NotRegular(kind(&metadata)));
    }
    let file = std::fs::File::open(path).map_err(|e| BoundedReadError::Io(e.to_string()))?;
    // The name may have been swapped for something else between the two looks.
    let opened = file.metadata().map_err(|e| BoundedReadError::Io(e.to_string()))?;
    if !opened.is_file() {
        return Err(BoundedReadError::NotRegular(kind(&opened)));
    }
    Ok(file)
}

/// The bytes of the regular file `path`, at most `limit` of them.
///
/// # Errors
/// As [`open_regular`], and [`BoundedReadError::TooLarge`] for a file over `limit`.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, BoundedReadError> {
    let file = open_regular(path)?;
    let size = file.metadata().map_err(|e| BoundedReadError::Io(e.to_string()))?.len();
    if size > limit {
        return Err(BoundedReadError::TooLarge { limit });
    }
    read_at_most(file, limit)
}

/// The text of the regular file `path`, at most `limit` bytes of UTF-8.
///
/// # Errors
/// As [`read_bytes`], and [`BoundedReadError::NotText`] for bytes that are not UTF-8.
pub fn read_text(path: &Path, limit: u64) -> Result<String, BoundedReadError> {
    String::from_utf8(read_bytes(path, limit)?).map_err(|_| BoundedReadError::NotText)
}

/// Everything `source` gives, refusing it once it gives more than `limit` bytes.
///
/// # Errors
/// [`BoundedReadError::TooLarge`] past `limit`, [`BoundedReadError::Io`] if `source` fails.
pub fn read_at_most(source: impl Read, limit: u64) -> Result<Vec<u8>, BoundedReadError> {
    let mut bytes = Vec::new();
    source.take(limit.saturating_add(1)).read_to_end(&mut bytes).map_err(|e| BoundedReadError::Io(e.to_string()))?;
    if bytes.len() as u64 > limit {
        return Err(BoundedReadError::TooLarge { limit });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_within_the_limit_are_read() {
        let folder = tempfile_folder("bounded");
        let file = folder.join("a.txt");
        std::fs::write(&file, "twelve bytes").unwrap();
        assert_eq!(read_text(&file, 12).unwrap(), "twelve bytes");
        assert_eq!(read_text(&file, 11), Err(BoundedReadError::TooLarge { limit: 11 }));
        assert_eq!(read_text(&folder, 100), Err(BoundedReadError::NotRegular("folder")));
        #[cfg(unix)]
        assert_eq!(read_text(Path::new("/dev/zero"), 100), Err(BoundedReadError::NotRegular("device")));
        std::fs::write(&file, [0xff, 0xfe]).unwrap();
        assert_eq!(read_text(&file, 100), Err(BoundedReadError::NotText));
        // A source that never ends stops one byte past the limit.
        assert_eq!(read_at_most(std::io::repeat(0), 1000), Err(BoundedReadError::TooLarge { limit: 1000 }));
        std::fs::remove_dir_all(&folder).unwrap();
    }

    fn tempfile_folder(name: &str) -> std::path::PathBuf {
        let folder = std::env::temp_dir().join(format!("mvms-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        folder
    }
}
