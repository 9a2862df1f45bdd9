//! Repackaging one of this build's FMUs with other resources (a controller for `mvms hinf
//! --fmu`, a plant for `mvms export-plant`): the binary and the interface stay, the data change.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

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
/// replaced entry must exist in the template (else it is not the FMU the caller thinks).
pub fn repackage(template: &Path, output: &Path, replacements: &[(&str, &[u8])]) -> Result<(), String> {
    let source = std::fs::File::open(template).map_err(|e| {
        format!("{}: {e} (build the FMUs with `cargo build --release`, or give --template)", template.display())
    })?;
    let mut archive = zip::ZipArchive::new(source).map_err(|e| format!("{}: {e}", template.display()))?;
    // The new archive is built in memory and written atomically at the end, so that a refused
    // template or a failure half-way leaves whatever FMU was at `output`.
    let mut writer = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let mut replaced = vec![false; replacements.len()];
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).map_err(|e| format!("{}: {e}", template.display()))?;
        let name = entry.name().to_string();
        if entry.is_dir() {
            writer.add_directory(name, options).map_err(|e| e.to_string())?;
            continue;
        }
        writer.start_file(name.clone(), options).map_err(|e| e.to_string())?;
        if let Some(k) = replacements.iter().position(|(n, _)| *n == name) {
            writer.write_all(replacements[k].1).map_err(|e| e.to_string())?;
            replaced[k] = true;
        } else {
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).map_err(|e| e.to_string())?;
            writer.write_all(&bytes).map_err(|e| e.to_string())?;
        }
    }
    if let Some(k) = replaced.iter().position(|r| !r) {
        return Err(format!("{} has no {}: is it the right FMU?", template.display(), replacements[k].0));
    }
    let bytes = writer.finish().map_err(|e| e.to_string())?.into_inner();
    mvms_files::write_atomically(output, &bytes).map_err(|e| format!("{}: {e}", output.display()))
}

/// The entry of an FMU as text.
pub fn read_entry(fmu: &Path, name: &str) -> Result<String, String> {
    let source = std::fs::File::open(fmu).map_err(|e| {
        format!("{}: {e} (build the FMUs with `cargo build --release`, or give --template)", fmu.display())
    })?;
    let mut archive = zip::ZipArchive::new(source).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut entry = archive.by_name(name).map_err(|e| format!("{}: {name}: {e}", fmu.display()))?;
    let mut text = String::new();
    entry.read_to_string(&mut text).map_err(|e| format!("{}: {name}: {e}", fmu.display()))?;
    Ok(text)
}
