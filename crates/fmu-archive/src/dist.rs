//! The distribution's archives: an FMU of this machine's build with the binaries of other
//! platforms put in (`mvms dist package`), and the builds of one FMU on several platforms
//! merged into one (`mvms dist merge`). FMI 2.0 section 2.1.2: `binaries/<platform>/` holds
//! each platform's shared library, named by the modelIdentifier; FMI 3.0 names the folder by a
//! platform tuple (`x86_64-linux`) instead, and an FMU's description says which it follows.
//!
//! Two builds are of the same FMU when every entry outside `binaries/` is the same, byte for
//! byte (so the same description and GUID), and a platform both carry holds the same library.

use std::path::{Path, PathBuf};
use std::str::FromStr;

use crate::{Archive, ArchiveError, Compression};

/// A platform of FMI 2.0's `binaries/` folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Platform {
    Linux64,
    Linux32,
    Win64,
    Win32,
    Darwin64,
}

impl Platform {
    pub const ALL: [Platform; 5] =
        [Platform::Linux64, Platform::Linux32, Platform::Win64, Platform::Win32, Platform::Darwin64];

    /// The folder's name under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Linux32 => "linux32",
            Platform::Win64 => "win64",
            Platform::Win32 => "win32",
            Platform::Darwin64 => "darwin64",
        }
    }

    /// The folder's name under `binaries/` in an FMI 3.0 FMU: the platform tuple.
    pub fn fmi3_folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-linux",
            Platform::Linux32 => "x86-linux",
            Platform::Win64 => "x86_64-windows",
            Platform::Win32 => "x86-windows",
            Platform::Darwin64 => "x86_64-darwin",
        }
    }

    /// The shared library's file suffix on this platform.
    pub fn library_suffix(self) -> &'static str {
        match self {
            Platform::Linux64 | Platform::Linux32 => ".so",
            Platform::Win64 | Platform::Win32 => ".dll",
            Platform::Darwin64 => ".dylib",
        }
    }
}

impl FromStr for Platform {
    type Err = DistError;
    fn from_str(text: &str) -> Result<Self, DistError> {
        Platform::ALL.into_iter().find(|p| p.folder() == text).ok_or_else(|| DistError::Platform(text.into()))
    }
}

#[derive(Debug, thiserror::Error)]
pub enum DistError {
    #[error(transparent)]
    Archive(#[from] ArchiveError),
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("unknown platform \"{0}\": one of linux64, linux32, win64, win32, darwin64")]
    Platform(String),
    #[error("a second library for {0}")]
    SecondLibrary(&'static str),
    #[error("{0}: no FMU (run `cargo build --release` first)")]
    NoFmu(String),
    #[error("{0}: no binaries/<platform>/<modelIdentifier> entry, so not an FMU with a binary")]
    NoBinary(String),
    #[error("{fmu}: its {what} {entry} differs from the one in {other}: these are not builds of the same FMU")]
    Differs { fmu: String, what: &'static str, entry: String, other: String },
    #[error("{fmu}: its files other than binaries/ differ from {other}'s: {entries}")]
    OtherFiles { fmu: String, other: String, entries: String },
    #[error("{system}: holds other files than {other}")]
    OtherSystem { system: String, other: String },
    #[error("merge takes two or more FMUs, or two or more .ssp files")]
    TooFew,
    #[error("merge takes either FMUs or .ssp files, not both")]
    Mixed,
}

/// The modelIdentifier of an FMU, from the file name of its first binary.
fn identifier(fmu: &Archive) -> Result<String, DistError> {
    fmu.names()
        .find_map(|name| {
            let parts: Vec<&str> = name.split('/').collect();
            match parts.as_slice() {
                ["binaries", _, file] if !file.is_empty() => Some(Path::new(file).file_stem()?.to_str()?.to_string()),
                _ => None,
            }
        })
        .ok_or_else(|| DistError::NoBinary(fmu.origin().to_string()))
}

/// Whether the FMU's description is of FMI 3.0 (its root element's fmiVersion), which names
/// the binaries' folders by platform tuple.
fn is_fmi3(fmu: &Archive) -> bool {
    fmu.text("modelDescription.xml").is_ok_and(|text| {
        text.split_once("<fmiModelDescription").is_some_and(|(_, root)| {
            root.split('>').next().is_some_and(|attributes| attributes.contains("fmiVersion=\"3.0\""))
        })
    })
}

/// `fmu` with `binaries/<platform>/<id><suffix>` set to each library: a platform it has keeps
/// its place, another is added at the end.
///
/// # Errors
/// [`DistError::NoBinary`] for an archive without a binary to name the libraries after;
/// [`DistError::SecondLibrary`] for a platform given twice.
pub fn with_libraries(fmu: &Archive, libraries: &[(Platform, Vec<u8>)]) -> Result<Archive, DistError> {
    let identifier = identifier(fmu)?;
    let fmi3 = is_fmi3(fmu);
    let mut result = fmu.clone();
    for (platform, library) in libraries {
        let folder = if fmi3 { platform.fmi3_folder() } else { platform.folder() };
        let name = format!("binaries/{folder}/{identifier}{}", platform.library_suffix());
        if result.entry(&name).is_some() {
            result.replace(&name, library.clone())?;
        } else {
            result.add(name, library.clone())?;
        }
    }
    Ok(result)
}

/// Checks that no platform is given twice.
///
/// # Errors
/// [`DistError::SecondLibrary`] naming the platform.
pub fn check_libraries(libraries: &[(Platform, Vec<u8>)]) -> Result<(), DistError> {
    for (k, (platform, _)) in libraries.iter().enumerate() {
        if libraries[..k].iter().any(|(p, _)| p == platform) {
            return Err(DistError::SecondLibrary(platform.folder()));
        }
    }
    Ok(())
}

/// What [`package`] wrote.
#[derive(Debug, Default, PartialEq, Eq)]
pub struct Packaged {
    pub fmus: usize,
    /// The FMI 3.0 twins, from `source/fmi3` into `output/fmi3`.
    pub fmi3_fmus: usize,
    pub systems: usize,
    /// The systems of FMI 3.0 twins, from `source/fmi3` into `output/fmi3`.
    pub fmi3_systems: usize,
    pub headers: usize,
}

/// The files of a folder with this extension, sorted by name.
fn files_with_extension(folder: &Path, extension: &str) -> Result<Vec<PathBuf>, DistError> {
    let io = |source| DistError::Io { path: folder.display().to_string(), source };
    let mut files = Vec::new();
    for entry in std::fs::read_dir(folder).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.is_file() && path.extension().is_some_and(|e| e == extension) {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// Each `<id>.fmu` and `<name>.ssp` of `source` with the libraries put in (the FMUs inside a
/// system too), written to `output`; the FMI 3.0 FMUs and systems of `source/fmi3` likewise into
/// `output/fmi3`; the headers of `source/include` (and `include/fmi3`) are copied beside them.
/// Every file is written under a temporary name first.
///
/// # Errors
/// [`DistError::NoFmu`] for a `source` without FMUs, [`DistError::Io`] naming the file that
/// cannot be read or written, and the errors of [`with_libraries`] for each FMU.
pub fn package(source: &Path, output: &Path, libraries: &[(Platform, Vec<u8>)]) -> Result<Packaged, DistError> {
    check_libraries(libraries)?;
    let fmus = files_with_extension(source, "fmu")?;
    if fmus.is_empty() {
        return Err(DistError::NoFmu(source.display().to_string()));
    }
    package_fmus(&fmus, output, libraries)?;
    let systems = files_with_extension(source, "ssp")?;
    package_systems(&systems, output, libraries)?;
    let fmi3_source = source.join("fmi3");
    let (fmi3_fmus, fmi3_systems) = if fmi3_source.is_dir() {
        (files_with_extension(&fmi3_source, "fmu")?, files_with_extension(&fmi3_source, "ssp")?)
    } else {
        (Vec::new(), Vec::new())
    };
    package_fmus(&fmi3_fmus, &output.join("fmi3"), libraries)?;
    package_systems(&fmi3_systems, &output.join("fmi3"), libraries)?;
    let include = source.join("include");
    let headers = copy_headers(&include, &output.join("include"))?
        + copy_headers(&include.join("fmi3"), &output.join("include").join("fmi3"))?;
    Ok(Packaged {
        fmus: fmus.len(),
        fmi3_fmus: fmi3_fmus.len(),
        systems: systems.len(),
        fmi3_systems: fmi3_systems.len(),
        headers,
    })
}

/// Each system with the libraries put in the FMUs inside it, into `output`.
fn package_systems(systems: &[PathBuf], output: &Path, libraries: &[(Platform, Vec<u8>)]) -> Result<(), DistError> {
    for ssp in systems {
        let system = Archive::read(ssp, Compression::Stored)?;
        let mut rewritten = system.cleared();
        for entry in system.names() {
            let bytes = system.entry(entry).unwrap_or_default();
            let bytes = if entry.ends_with(".fmu") {
                let inner = Archive::from_bytes(bytes, format!("{}: {entry}", ssp.display()), Compression::Deflated)?;
                with_libraries(&inner, libraries)?.to_bytes()?
            } else {
                bytes.to_vec()
            };
            rewritten.add(entry, bytes)?;
        }
        rewritten.write(&output.join(file_name(ssp)))?;
    }
    Ok(())
}

fn file_name(path: &Path) -> PathBuf {
    path.file_name().map(PathBuf::from).unwrap_or_default()
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> DistError {
    let path = path.display().to_string();
    move |source| DistError::Io { path, source }
}

/// Each FMU with the libraries put in, into `output` (made when there is one to write).
fn package_fmus(fmus: &[PathBuf], output: &Path, libraries: &[(Platform, Vec<u8>)]) -> Result<(), DistError> {
    if !fmus.is_empty() {
        std::fs::create_dir_all(output).map_err(io_error(output))?;
    }
    for fmu in fmus {
        with_libraries(&Archive::read(fmu, Compression::Deflated)?, libraries)?.write(&output.join(file_name(fmu)))?;
    }
    Ok(())
}

/// The `.h` files of `from` copied into `to`; none when `from` is not a folder.
fn copy_headers(from: &Path, to: &Path) -> Result<usize, DistError> {
    if !from.is_dir() {
        return Ok(0);
    }
    std::fs::create_dir_all(to).map_err(io_error(to))?;
    let headers = files_with_extension(from, "h")?;
    for header in &headers {
        let bytes = std::fs::read(header).map_err(io_error(header))?;
        let written = to.join(file_name(header));
        mvms_files::write_atomically(&written, &bytes).map_err(io_error(&written))?;
    }
    Ok(headers.len())
}

/// One FMU from the builds of it on several platforms: every entry of every part, sorted by
/// name. Refused unless the parts are builds of the same FMU (the module's doc).
///
/// # Errors
/// [`DistError::TooFew`] without parts; [`DistError::Differs`] or [`DistError::OtherFiles`]
/// naming the entry where a part is not a build of the same FMU as the first.
pub fn merge_fmus(parts: &[Archive]) -> Result<Archive, DistError> {
    let first = parts.first().ok_or(DistError::TooFew)?;
    let outside_binaries =
        |fmu: &Archive| fmu.names().filter(|n| !n.starts_with("binaries/")).map(str::to_string).collect::<Vec<_>>();
    let mut expected = outside_binaries(first);
    expected.sort();
    // An entry that two builds hold differently is the plainer message, so it is looked for
    // before entries that one build lacks.
    let mut merged: Vec<(String, Vec<u8>, String)> = Vec::new();
    for part in parts {
        for name in part.names() {
            let bytes = part.entry(name).unwrap_or_default();
            match merged.iter().find(|(n, _, _)| n == name) {
                Some((_, held, origin)) if held.as_slice() != bytes => {
                    let what = if name.starts_with("binaries/") { "binary" } else { "entry" };
                    return Err(DistError::Differs {
                        fmu: part.origin().into(),
                        what,
                        entry: name.into(),
                        other: origin.clone(),
                    });
                }
                Some(_) => {}
                None => merged.push((name.to_string(), bytes.to_vec(), part.origin().to_string())),
            }
        }
    }
    for part in parts {
        let mut names = outside_binaries(part);
        names.sort();
        if names != expected {
            let differing: Vec<&String> = names
                .iter()
                .filter(|n| !expected.contains(n))
                .chain(expected.iter().filter(|n| !names.contains(n)))
                .collect();
            let entries = differing.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", ");
            return Err(DistError::OtherFiles { fmu: part.origin().into(), other: first.origin().into(), entries });
        }
    }
    merged.sort_by(|a, b| a.0.cmp(&b.0));
    let mut result = first.cleared();
    for (name, bytes, _) in merged {
        result.add(name, bytes)?;
    }
    Ok(result)
}

/// One `.ssp` from the builds of it on several platforms: the same entries, each FMU merged
/// by [`merge_fmus`], every other entry the same in all.
///
/// # Errors
/// [`DistError::TooFew`] without parts; [`DistError::OtherSystem`] for a part with other
/// entries, [`DistError::Differs`] for an entry that is not an FMU and differs; the errors of
/// [`merge_fmus`] for the FMUs inside.
pub fn merge_systems(parts: &[Archive]) -> Result<Archive, DistError> {
    let first = parts.first().ok_or(DistError::TooFew)?;
    let mut names: Vec<&str> = first.names().collect();
    names.sort();
    for part in parts {
        let mut held: Vec<&str> = part.names().collect();
        held.sort();
        if held != names {
            return Err(DistError::OtherSystem { system: part.origin().into(), other: first.origin().into() });
        }
    }
    let mut result = first.cleared();
    for name in names {
        let bytes = if name.ends_with(".fmu") {
            let fmus = parts
                .iter()
                .map(|p| {
                    let origin = format!("{}: {name}", p.origin());
                    Archive::from_bytes(p.entry(name).unwrap_or_default(), origin, Compression::Deflated)
                })
                .collect::<Result<Vec<_>, _>>()?;
            merge_fmus(&fmus)?.to_bytes()?
        } else {
            let bytes = first.entry(name).unwrap_or_default();
            if let Some(other) = parts.iter().find(|p| p.entry(name).unwrap_or_default() != bytes) {
                return Err(DistError::Differs {
                    fmu: other.origin().into(),
                    what: "entry",
                    entry: name.into(),
                    other: first.origin().into(),
                });
            }
            bytes.to_vec()
        };
        result.add(name, bytes)?;
    }
    Ok(result)
}

/// Merges the files `inputs` (all FMUs or all `.ssp` files) into `output`, written under a
/// temporary name first: nothing is written when they are refused.
///
/// # Errors
/// [`DistError::TooFew`] for fewer than two inputs, [`DistError::Mixed`] for FMUs and `.ssp`
/// files together, the errors of reading them and of [`merge_fmus`] or [`merge_systems`].
pub fn merge_files(inputs: &[PathBuf], output: &Path) -> Result<(), DistError> {
    if inputs.len() < 2 {
        return Err(DistError::TooFew);
    }
    let is = |extension: &str| inputs.iter().all(|p| p.extension().is_some_and(|e| e == extension));
    let merged = if is("ssp") {
        let parts = inputs.iter().map(|p| Archive::read(p, Compression::Stored)).collect::<Result<Vec<_>, _>>()?;
        merge_systems(&parts)?
    } else if is("fmu") {
        let parts = inputs.iter().map(|p| Archive::read(p, Compression::Deflated)).collect::<Result<Vec<_>, _>>()?;
        merge_fmus(&parts)?
    } else {
        return Err(DistError::Mixed);
    };
    merged.write(output)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An FMU of `identifier` built for `platform`, with a description that names `guid`.
    fn fmu(origin: &str, identifier: &str, platform: Platform, library: &[u8], guid: &str) -> Archive {
        let mut fmu = Archive::new(Compression::Deflated);
        fmu.add("modelDescription.xml", format!("<fmiModelDescription guid=\"{guid}\"/>").into_bytes()).unwrap();
        fmu.add("resources/data.bin", vec![1, 2, 3]).unwrap();
        let name = format!("binaries/{}/{identifier}{}", platform.folder(), platform.library_suffix());
        fmu.add(name, library.to_vec()).unwrap();
        Archive::from_bytes(&fmu.to_bytes().unwrap(), origin, Compression::Deflated).unwrap()
    }

    #[test]
    fn platforms_read_back_from_their_folder_names() {
        for platform in Platform::ALL {
            assert_eq!(platform.folder().parse::<Platform>().unwrap(), platform);
        }
        assert!(matches!("win128".parse::<Platform>(), Err(DistError::Platform(p)) if p == "win128"));
    }

    #[test]
    fn a_library_replaces_its_platform_in_place_and_adds_another_at_the_end() {
        let host = fmu("host", "Plant", Platform::Linux64, b"ELF host", "{1}");
        let libraries = [(Platform::Linux64, b"ELF portable".to_vec()), (Platform::Win64, b"MZ".to_vec())];
        let packaged = with_libraries(&host, &libraries).unwrap();
        let names: Vec<&str> = packaged.names().collect();
        assert_eq!(
            names,
            ["modelDescription.xml", "resources/data.bin", "binaries/linux64/Plant.so", "binaries/win64/Plant.dll"]
        );
        assert_eq!(packaged.entry("binaries/linux64/Plant.so").unwrap(), b"ELF portable");
        let twice = [(Platform::Win64, Vec::new()), (Platform::Win64, Vec::new())];
        assert!(matches!(check_libraries(&twice), Err(DistError::SecondLibrary("win64"))));
        let mut no_binary = Archive::new(Compression::Deflated);
        no_binary.add("modelDescription.xml", Vec::new()).unwrap();
        assert!(matches!(with_libraries(&no_binary, &libraries), Err(DistError::NoBinary(_))));
    }

    #[test]
    fn an_fmi3_fmu_takes_its_libraries_under_the_platform_tuples() {
        let mut host = Archive::new(Compression::Deflated);
        let description = "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"3.0\" modelName=\"Plant\">\n</fmiModelDescription>\n";
        host.add("modelDescription.xml", description.as_bytes().to_vec()).unwrap();
        host.add("binaries/x86_64-linux/Plant.so", b"ELF host".to_vec()).unwrap();
        let libraries = [(Platform::Linux64, b"ELF portable".to_vec()), (Platform::Win64, b"MZ".to_vec())];
        let packaged = with_libraries(&host, &libraries).unwrap();
        let names: Vec<&str> = packaged.names().collect();
        assert_eq!(
            names,
            ["modelDescription.xml", "binaries/x86_64-linux/Plant.so", "binaries/x86_64-windows/Plant.dll"]
        );
        assert_eq!(packaged.entry("binaries/x86_64-linux/Plant.so").unwrap(), b"ELF portable");
        // fmiVersion="3.0" elsewhere than on the root does not make an FMI 3.0 FMU.
        let mut fmi2 = Archive::new(Compression::Deflated);
        let description = "<fmiModelDescription fmiVersion=\"2.0\"><Note fmiVersion=\"3.0\"/></fmiModelDescription>";
        fmi2.add("modelDescription.xml", description.as_bytes().to_vec()).unwrap();
        assert!(!is_fmi3(&fmi2));
        assert!(is_fmi3(&host));
    }

    #[test]
    fn builds_of_one_fmu_merge_and_builds_of_two_are_refused_by_name() {
        let linux = fmu("linux/Plant.fmu", "Plant", Platform::Linux64, b"ELF", "{1}");
        let windows = fmu("windows/Plant.fmu", "Plant", Platform::Win64, b"MZ", "{1}");
        let merged = merge_fmus(&[linux.clone(), windows.clone()]).unwrap();
        let mut names: Vec<&str> = merged.names().collect();
        let sorted = names.clone();
        names.sort();
        assert_eq!(names, sorted, "the merged entries are sorted");
        assert_eq!(merged.entry("binaries/win64/Plant.dll").unwrap(), b"MZ");
        assert_eq!(merged.entry("binaries/linux64/Plant.so").unwrap(), b"ELF");
        // Another GUID: another FMU.
        let other = fmu("other/Plant.fmu", "Plant", Platform::Win64, b"MZ", "{2}");
        let refused = merge_fmus(&[linux.clone(), other]).unwrap_err().to_string();
        assert!(
            refused.contains("other/Plant.fmu: its entry modelDescription.xml differs from the one in linux/Plant.fmu"),
            "{refused}"
        );
        // The same platform with other bytes.
        let rebuilt = fmu("rebuilt/Plant.fmu", "Plant", Platform::Linux64, b"ELF2", "{1}");
        let refused = merge_fmus(&[linux.clone(), rebuilt]).unwrap_err().to_string();
        assert!(refused.contains("its binary binaries/linux64/Plant.so differs"), "{refused}");
        // A build with a resource the other lacks.
        let mut more =
            Archive::from_bytes(&windows.to_bytes().unwrap(), "more/Plant.fmu", Compression::Deflated).unwrap();
        more.add("resources/extra.bin", vec![0]).unwrap();
        let refused = merge_fmus(&[linux, more]).unwrap_err().to_string();
        assert!(
            refused.contains(
                "more/Plant.fmu: its files other than binaries/ differ from linux/Plant.fmu's: resources/extra.bin"
            ),
            "{refused}"
        );
    }

    #[test]
    fn systems_merge_fmu_by_fmu() {
        let system = |origin: &str, fmu: &Archive| {
            let mut ssp = Archive::new(Compression::Stored);
            ssp.add("SystemStructure.ssd", b"<ssd/>".to_vec()).unwrap();
            ssp.add("resources/Plant.fmu", fmu.to_bytes().unwrap()).unwrap();
            Archive::from_bytes(&ssp.to_bytes().unwrap(), origin, Compression::Stored).unwrap()
        };
        let linux = system("a.ssp", &fmu("x", "Plant", Platform::Linux64, b"ELF", "{1}"));
        let windows = system("b.ssp", &fmu("y", "Plant", Platform::Win64, b"MZ", "{1}"));
        let merged = merge_systems(&[linux, windows]).unwrap();
        let inner = Archive::from_bytes(merged.entry("resources/Plant.fmu").unwrap(), "m", Compression::Deflated);
        let inner = inner.unwrap();
        assert!(
            inner.entry("binaries/linux64/Plant.so").is_some() && inner.entry("binaries/win64/Plant.dll").is_some()
        );
    }

    #[test]
    fn a_refused_merge_writes_nothing() {
        let folder = std::env::temp_dir().join(format!("fmu-archive-dist-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        let a = folder.join("a.fmu");
        let b = folder.join("b.fmu");
        fmu("a", "Plant", Platform::Linux64, b"ELF", "{1}").write(&a).unwrap();
        fmu("b", "Plant", Platform::Win64, b"MZ", "{2}").write(&b).unwrap();
        let output = folder.join("merged.fmu");
        assert!(merge_files(&[a.clone(), b], &output).is_err());
        assert!(merge_files(std::slice::from_ref(&a), &output).is_err());
        assert!(matches!(merge_files(&[a, folder.join("c.ssp")], &output), Err(DistError::Mixed)));
        let left: Vec<_> = std::fs::read_dir(&folder).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left.len(), 2, "{left:?}");
        std::fs::remove_dir_all(&folder).unwrap();
    }
}
