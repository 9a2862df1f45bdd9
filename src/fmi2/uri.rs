//! fmuResourceLocation: a URI (RFC 3986) naming the unpacked FMU's resources folder.

use std::path::PathBuf;

/// The local folder behind a resource location. Accepts `file:/p`, `file:///p`,
/// `file://localhost/p` with percent-encoding; also a bare absolute path, which some
/// importers pass although the standard asks for a URI.
pub fn resource_folder(location: &str) -> Result<PathBuf, String> {
    if location.starts_with('/') {
        return Ok(PathBuf::from(location));
    }
    let url = url::Url::parse(location).map_err(|e| format!("\"{location}\" is not a URI: {e}"))?;
    if url.scheme() != "file" {
        return Err(format!(
            "\"{location}\" has scheme \"{}\"; only file: resource locations can be read",
            url.scheme()
        ));
    }
    match url.host_str() {
        None | Some("") | Some("localhost") => {}
        Some(host) => return Err(format!("\"{location}\" names the remote host \"{host}\"")),
    }
    // With the host checked above, decode the path directly: Url::to_file_path refuses
    // "localhost" on some platforms.
    let decoded = percent_encoding::percent_decode_str(url.path())
        .decode_utf8()
        .map_err(|_| format!("\"{location}\" has a percent-encoding that is not UTF-8"))?;
    Ok(PathBuf::from(decoded.as_ref()))
}

#[cfg(test)]
mod tests {
    use super::resource_folder;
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
        assert!(resource_folder("http://example.invalid/r").is_err());
        assert!(resource_folder("file://otherhost/r").is_err());
        assert!(resource_folder("relative/path").is_err());
        assert!(resource_folder("file:///tmp/%ff%fe").is_err());
    }
}
