//! Repackaging one of this build's FMUs with other resources (a controller for `mvms hinf
//! --fmu`, a plant for `mvms export-plant`): the binary and the interface stay, the data change.

use std::path::{Path, PathBuf};

use fmu_archive::Archive;

/// fmu/<name> beside this executable's build (target/release/mvms -> ./fmu), or in the
/// working folder.
pub fn default_template(name: &str) -> PathBuf {
    let beside =
        std::env::current_exe().ok().and_then(|exe| Some(exe.parent()?.parent()?.parent()?.join("fmu").join(name)));
    match beside {
        Some(path) if path.exists() => path,
        _ => Path::new("fmu").join(name),
    }
}

/// Copies `template` to `output`, each entry named in `replacements` with new contents; every
/// replaced entry must exist in the template (else it is not the FMU the caller thinks). The
/// new archive is written atomically at the end, so that a refused template or a failure
/// half-way leaves whatever FMU was at `output`.
pub fn repackage(template: &Path, output: &Path, replacements: &[(&str, &[u8])]) -> Result<(), String> {
    let mut fmu = read(template)?;
    for (name, bytes) in replacements {
        fmu.replace(name, bytes.to_vec()).map_err(|e| e.to_string())?;
    }
    fmu.write(output).map_err(|e| e.to_string())
}

/// The FMU at `fmu`, every entry in memory, for a caller that reads some of them and
/// replaces others.
pub fn read(fmu: &Path) -> Result<Archive, String> {
    mvms_plant_export::read_template(fmu).map_err(|e| e.to_string())
}
