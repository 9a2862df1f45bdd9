//! fmuResourceLocation: a URI (RFC 3986) naming the unpacked FMU's resources folder.
//!
//! The path a URI names depends on the platform that reads it. Windows importers pass
//! `file:///C:/Users/...` (RFC 8089's form of a drive letter) or `file://server/share/...` for
//! a UNC path; a POSIX importer passes `file:///tmp/...`. The reading is a pure function of
//! the location and a [`PathStyle`], so that both platforms' readings are unit-tested on either.

use std::path::PathBuf;

/// A resource location that names no local folder, with the location as the importer gave it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ResourceLocationError {
    #[error("\"{location}\" is not a URI: {reason}")]
    NotAUri { location: String, reason: String },
    #[error("\"{location}\" has scheme \"{scheme}\"; only file: resource locations can be read")]
    Scheme { location: String, scheme: String },
    #[error("\"{location}\" names the remote host \"{host}\"")]
    RemoteHost { location: String, host: String },
    #[error("\"{location}\" has a percent-encoding that is not UTF-8")]
    NotUtf8 { location: String },
}

/// How a platform spells a local path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathStyle {
    /// `/tmp/fmu/resources`; a URI's host other than localhost is refused.
    Posix,
    /// `C:\Users\fmu\resources`, or `\\server\share\fmu\resources` for a URI's host.
    Windows,
}

impl PathStyle {
    /// The style of the platform this code runs on.
    pub const HOST: PathStyle = if cfg!(windows) { PathStyle::Windows } else { PathStyle::Posix };
}

/// Whether `path` starts with a drive letter and a colon: `C:`, `d:`.
fn has_drive(path: &str) -> bool {
    let bytes = path.as_bytes();
    bytes.len() >= 2 && bytes[0].is_ascii_alphabetic() && bytes[1] == b':'
}

/// Whether `location` is already a Windows path rather than a URI: `C:\...`, `C:/...` or a UNC
/// `\\server\share`. Some importers pass one although the standard asks for a URI.
fn is_windows_path(location: &str) -> bool {
    (has_drive(location) && location[2..].starts_with(['\\', '/'])) || location.starts_with("\\\\")
}

/// The local folder behind a resource location, as this platform spells it.
pub fn resource_folder(location: &str) -> Result<PathBuf, ResourceLocationError> {
    local_path(location, PathStyle::HOST).map(PathBuf::from)
}

/// The local folder behind a resource location, in `style`. Accepts `file:/p`, `file:///p`,
/// `file://localhost/p` with percent-encoding (spaces, non-ASCII names); for Windows also the
/// drive form `file:///C:/p` (and `file:/C:/p`) and a host as a UNC path; and a bare absolute
/// path of the style.
pub fn local_path(location: &str, style: PathStyle) -> Result<String, ResourceLocationError> {
    match style {
        PathStyle::Posix if location.starts_with('/') => return Ok(location.into()),
        PathStyle::Windows if is_windows_path(location) => return Ok(location.replace('/', "\\")),
        _ => {}
    }
    let url = url::Url::parse(location)
        .map_err(|e| ResourceLocationError::NotAUri { location: location.into(), reason: e.to_string() })?;
    if url.scheme() != "file" {
        return Err(ResourceLocationError::Scheme { location: location.into(), scheme: url.scheme().into() });
    }
    // Decode the path directly rather than through Url::to_file_path, which reads it only in
    // the style of the platform it was compiled for and refuses "localhost" on some.
    let path = percent_encoding::percent_decode_str(url.path())
        .decode_utf8()
        .map_err(|_| ResourceLocationError::NotUtf8 { location: location.into() })?;
    let host = url.host_str().filter(|h| !h.is_empty() && *h != "localhost");
    match (style, host) {
        (PathStyle::Posix, None) => Ok(path.into_owned()),
        (PathStyle::Posix, Some(host)) => {
            Err(ResourceLocationError::RemoteHost { location: location.into(), host: host.into() })
        }
        (PathStyle::Windows, None) => {
            // "/C:/Users/x" is the drive C:; a path without a drive stays on the current one.
            let path = match path.strip_prefix('/') {
                Some(rest) if has_drive(rest) => rest,
                _ => path.as_ref(),
            };
            Ok(path.replace('/', "\\"))
        }
        (PathStyle::Windows, Some(host)) => Ok(format!("\\\\{host}{}", path.replace('/', "\\"))),
    }
}

#[cfg(test)]
mod tests {
    use super::{local_path, resource_folder, PathStyle, ResourceLocationError};
    use std::path::PathBuf;

    #[test]
    fn the_uri_forms_posix_importers_use() {
        let expected = PathBuf::from("/tmp/my fmu/resources");
        for uri in [
            "file:/tmp/my%20fmu/resources",
            "file:///tmp/my%20fmu/resources",
            "file://localhost/tmp/my%20fmu/resources",
            "/tmp/my fmu/resources",
        ] {
            assert_eq!(local_path(uri, PathStyle::Posix).unwrap(), "/tmp/my fmu/resources", "{uri}");
            if PathStyle::HOST == PathStyle::Posix {
                assert_eq!(resource_folder(uri).unwrap(), expected, "{uri}");
            }
        }
        assert_eq!(local_path("file:///tmp/%C3%A9t%C3%A9", PathStyle::Posix).unwrap(), "/tmp/été");
    }

    #[test]
    fn the_uri_forms_windows_importers_use() {
        let windows = |uri: &str| local_path(uri, PathStyle::Windows).unwrap();
        for uri in [
            "file:///C:/Users/Test%20Bench/AppData/Local/Temp/fmu/resources",
            "file:/C:/Users/Test%20Bench/AppData/Local/Temp/fmu/resources",
            "file://localhost/C:/Users/Test%20Bench/AppData/Local/Temp/fmu/resources",
            "C:\\Users\\Test Bench\\AppData\\Local\\Temp\\fmu\\resources",
            "C:/Users/Test Bench/AppData/Local/Temp/fmu/resources",
        ] {
            assert_eq!(windows(uri), "C:\\Users\\Test Bench\\AppData\\Local\\Temp\\fmu\\resources", "{uri}");
        }
        // A UNC share, from a URI's host or as a path.
        assert_eq!(windows("file://server/share/fmu/resources"), "\\\\server\\share\\fmu\\resources");
        assert_eq!(windows("\\\\server\\share\\fmu\\resources"), "\\\\server\\share\\fmu\\resources");
        // Non-ASCII names, percent-encoded as UTF-8.
        assert_eq!(windows("file:///D:/Pr%C3%BCfstand/%C3%A9t%C3%A9/resources"), "D:\\Prüfstand\\été\\resources");
        // The drive form read as a POSIX path is the plain path it spells there.
        assert_eq!(local_path("file:///C:/x", PathStyle::Posix).unwrap(), "/C:/x");
    }

    #[test]
    fn what_cannot_be_read_is_refused() {
        for style in [PathStyle::Posix, PathStyle::Windows] {
            assert!(matches!(local_path("http://example.invalid/r", style), Err(ResourceLocationError::Scheme { .. })));
            assert!(matches!(local_path("relative/path", style), Err(ResourceLocationError::NotAUri { .. })));
            assert!(matches!(local_path("file:///tmp/%ff%fe", style), Err(ResourceLocationError::NotUtf8 { .. })));
        }
        assert!(matches!(
            local_path("file://otherhost/r", PathStyle::Posix),
            Err(ResourceLocationError::RemoteHost { .. })
        ));
    }
}
