//! A matrix from any file the readers take, the reader chosen by the file's extension, and
//! the matrix by its name where the file holds several (a MAT-file's variables, an OP4 file's
//! or a DMIG deck's matrices).

use std::path::Path;

use super::matrix::{MatrixFileError, Triplets};

/// The matrices a file holds, each by its name (a MAT-file variable may fail on its own).
type Named = Vec<(String, Result<Triplets, MatrixFileError>)>;

/// The extensions [`read_matrix`] knows, as its refusal lists them.
pub const KNOWN_EXTENSIONS: &str = "Matrix Market .mtx/.mm, MATLAB .mat, Nastran .op4, DMIG .pch/.bdf/.dat/.blk";

/// The matrix at `path`: the only one the file holds, or the one named `wanted`.
///
/// # Errors
/// An unknown extension ([`MatrixFileError::Choice`] naming the known ones), the reader's own
/// error, no matrix of that name (the message lists those there are), an empty file, or a file
/// of several matrices without `wanted`.
///
/// ```
/// let e = mvms::io::matrix_file::read_matrix(std::path::Path::new("k.xlsx"), None).unwrap_err();
/// assert!(e.to_string().starts_with("k.xlsx: unknown extension \"xlsx\""));
/// ```
pub fn read_matrix(path: &Path, wanted: Option<&str>) -> Result<Triplets, MatrixFileError> {
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let shown = path.display().to_string();
    let (what, named): (&str, Named) = match extension.as_str() {
        "mtx" | "mm" => return super::matrix_market::read(path),
        "mat" => ("variable", super::mat5::read(path)?.into_iter().map(|v| (v.name, v.matrix)).collect()),
        "op4" => ("matrix", super::op4::read(path)?.into_iter().map(|m| (m.name, Ok(m.matrix))).collect()),
        "pch" | "bdf" | "dat" | "blk" => {
            ("DMIG matrix", super::dmig::read(path)?.into_iter().map(|m| (m.name, Ok(m.matrix))).collect())
        }
        other => {
            return Err(MatrixFileError::Choice {
                path: shown,
                reason: format!("unknown extension \"{other}\" ({KNOWN_EXTENSIONS})"),
            })
        }
    };
    choose(&shown, what, named, wanted)
}

/// The matrix called `wanted` among those a file holds, or the only one.
fn choose(shown: &str, what: &str, mut named: Named, wanted: Option<&str>) -> Result<Triplets, MatrixFileError> {
    let list = named.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ");
    let refuse = |reason: String| MatrixFileError::Choice { path: shown.into(), reason };
    match wanted {
        Some(name) => match named.iter().position(|(n, _)| n == name) {
            Some(k) => named.swap_remove(k).1,
            None => Err(refuse(format!("no {what} \"{name}\" (there are: {list})"))),
        },
        None if named.len() == 1 => named.remove(0).1,
        None if named.is_empty() => Err(refuse(format!("holds no {what}"))),
        None => Err(refuse(format!("holds {} of them ({list}); choose one with --variable", named.len()))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triplets(value: f64) -> Result<Triplets, MatrixFileError> {
        Ok(Triplets::from_dense(&nalgebra::DMatrix::from_element(1, 1, value)))
    }

    #[test]
    fn the_named_matrix_or_the_only_one_is_chosen_and_every_other_case_says_why_not() {
        let two = || vec![("KAA".to_string(), triplets(1.0)), ("MAA".to_string(), triplets(2.0))];
        assert_eq!(choose("f.op4", "matrix", two(), Some("MAA")).unwrap().to_dense()[(0, 0)], 2.0);
        let e = choose("f.op4", "matrix", two(), Some("BAA")).unwrap_err().to_string();
        assert_eq!(e, "f.op4: no matrix \"BAA\" (there are: KAA, MAA)");
        let e = choose("f.op4", "matrix", two(), None).unwrap_err().to_string();
        assert_eq!(e, "f.op4: holds 2 of them (KAA, MAA); choose one with --variable");
        let e = choose("f.mat", "variable", Vec::new(), None).unwrap_err().to_string();
        assert_eq!(e, "f.mat: holds no variable");
        let one = vec![("K".to_string(), triplets(3.0))];
        assert_eq!(choose("f.mat", "variable", one, None).unwrap().to_dense()[(0, 0)], 3.0);
    }
}
