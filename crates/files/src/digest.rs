//! The one general-purpose digest of the project: 64-bit FNV-1a. It checks a plant file's
//! bytes, names the matrix a stored modal decomposition belongs to, and derives a campaign's
//! seeds from factor names. Not cryptographic: it guards against accidents (a truncated or
//! altered file, a decomposition of another matrix), not against an adversary, which the
//! residual checks behind it do.

/// The 64-bit FNV-1a digest of `bytes`.
///
/// ```
/// use mvms_files::digest::fnv1a;
/// assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c); // the published test vector
/// assert_ne!(fnv1a(b"plant v1"), fnv1a(b"plant v2"));
/// ```
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3))
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_published_test_vectors() {
        // The FNV-1a reference values for "" and "a".
        assert_eq!(super::fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(super::fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
