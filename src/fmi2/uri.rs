//! fmuResourceLocation: a URI (RFC 3986) naming the unpacked FMU's resources folder.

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

/// The local folder behind a resource location. Accepts `file:/p`, `file:///p`,
/// `file://localhost/p` with percent-encoding; also a bare absolute path, which some
/// importers pass although the standard asks for a URI.
pub fn resource_folder(location: &str) -> Result<PathBuf, ResourceLocationError> {
    if location.starts_with('/') {
        return Ok(PathBuf::from(location));
    }
    let url = url::Url::parse(location)
        .map_err(|e| ResourceLocationError::NotAUri { location: location.into(), reason: e.to_string() })?;
    if url.scheme() != "file" {
        return Err(ResourceLocationError::Scheme { location: location.into(), scheme: url.scheme().into() });
    }
    match url.host_str() {
        None | Some("") | Some("localhost") => {}
        Some(host) => return Err(ResourceLocationError::RemoteHost { location: location.into(), host: host.into() }),
    }
    // With the host checked above, decode the path directly: Url::to_file_path refuses
    // "localhost" on some platforms.
    let decoded = percent_encoding::percent_decode_str(url.path())
        .decode_utf8()
        .map_err(|_| ResourceLocationError::NotUtf8 { location: location.into() })?;
    Ok(PathBuf::from(decoded.as_ref()))
}

#[cfg(test)]
mod tests {
    use super::{resource_folder, ResourceLocationError};
    use std::path::PathBuf;

    #[test]
    fn the_uri_forms_importers_use() {
        let expected = PathBuf::from("/tmp/my fmu/resources");
        for uri in [
            "file:/tmp/my%20fmu/resources",
            "file:///tmp/my%20fmu/resources",
            "file://localhost/tmp/my%20fmu/resources",
            "/tmp/my fmu/resources",
        ] {
            assert_eq!(resource_folder(uri).unwrap(), expected, "{uri}");
        }
        assert_eq!(resource_folder("file:///tmp/%C3%A9t%C3%A9").unwrap(), PathBuf::from("/tmp/été"));
    }

    #[test]
    fn what_cannot_be_read_is_refused() {
        assert!(matches!(resource_folder("http://example.invalid/r"), Err(ResourceLocationError::Scheme { .. })));
        assert!(matches!(resource_folder("file://otherhost/r"), Err(ResourceLocationError::RemoteHost { .. })));
        assert!(matches!(resource_folder("relative/path"), Err(ResourceLocationError::NotAUri { .. })));
        assert!(matches!(resource_folder("file:///tmp/%ff%fe"), Err(ResourceLocationError::NotUtf8 { .. })));
    }
}
