//! The properties the fuzz targets of the master's and the campaign's readers check, run here
//! on the project's own inputs (its system structures, model descriptions and campaigns) and on
//! every input of those readers that ever crashed a fuzz target (kept with the FMU crate's in
//! tests/fuzz_regressions/ as `<reader>-<what>.<extension>`): each must be read to Ok or to an
//! error, never a panic.

use std::path::{Path, PathBuf};

/// The properties of the fuzz targets of the master's and the campaign's readers.
#[path = "../../../fuzz/fuzz_targets/master_inputs.rs"]
mod master_inputs;

fn files(folder: &str, extension: &str) -> Vec<PathBuf> {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(folder);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&folder)
        .unwrap_or_else(|e| panic!("{}: {e}", folder.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == extension) || extension.is_empty())
        .collect();
    files.sort();
    files
}

fn text(path: &Path) -> String {
    String::from_utf8_lossy(&std::fs::read(path).unwrap()).into_owned()
}

#[test]
fn the_projects_own_inputs_keep_the_readers_properties() {
    let mut seen = 0;
    for (folder, extension, reader) in [
        ("ssp", "ssd", master_inputs::ssd as fn(&str)),
        ("modelDescription", "xml", master_inputs::model_description),
        ("modelDescription/fmi3", "xml", master_inputs::model_description),
        ("campaigns", "toml", master_inputs::campaign),
    ] {
        for path in files(folder, extension) {
            reader(&text(&path));
            seen += 1;
        }
    }
    assert!(seen >= 33, "only {seen} inputs found");
}

#[test]
fn every_cut_of_the_fmi3_descriptions_is_read_or_refused() {
    // The FMI 3.0 reader's inputs cut short at 97 places each, and with each attribute the
    // master reads taken out: the properties hold for every one.
    for path in files("modelDescription/fmi3", "xml") {
        let text = text(&path);
        for k in 0..97 {
            let mut cut = text.len() * k / 97;
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            master_inputs::model_description(&text[..cut]);
        }
        for attribute in ["valueReference=", "causality=", "variability=", "declaredType=", "dependencies=", "name="] {
            master_inputs::model_description(&text.replacen(attribute, "x=", 1));
            master_inputs::model_description(&text.replace(attribute, "x="));
        }
    }
}

#[test]
fn every_master_input_that_crashed_a_fuzz_target_is_now_an_error_or_ok() {
    for path in files("tests/fuzz_regressions", "") {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        match name.split('-').next().unwrap() {
            "ssd" => master_inputs::ssd(&text(&path)),
            "ssv" => master_inputs::ssv(&text(&path)),
            "md" => master_inputs::model_description(&text(&path)),
            "campaign" => master_inputs::campaign(&text(&path)),
            "ingest" => master_inputs::ingest(&text(&path)),
            // The FMU crate's readers (tests/hostile_files.rs).
            _ => {}
        }
    }
}
