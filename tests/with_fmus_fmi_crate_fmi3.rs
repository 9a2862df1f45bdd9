//! The Rust `fmi` crate's FMI 3.0 importer on the FMI 3.0 twins under fmu/fmi3/: it unpacks each,
//! loads its binary and drives it through the C interface, as tests/with_fmus_fmi_crate.rs does
//! with the FMI 2.0 FMUs.
//!
//! Gaps of the crate's FMI 3.0 reader (fmi-schema 0.8) shape this test; FMPy validates our
//! descriptions against the FMI 3.0 schema itself (tests/python/fmi_interface/test_fmi3.py).
//! The reader spells the ampere and kelvin exponents of a BaseUnit `a` and `k` where the schema
//! says `A` and `K`, knows no `unit` attribute on a Float64 variable (only units through a
//! declared type), and refuses what it does not know. So each FMU is handed to the crate as a
//! copy whose description spells BaseUnits the crate's way and leaves the variables' units out;
//! the binary and every other byte are the FMU's. The reader also skips Enumeration variables,
//! so the value references come from the models' own variable tables, the source both
//! descriptions are written from.

use std::io::{Read, Write};

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;

/// A copy of fmu/fmi3/<identifier>.fmu whose BaseUnits spell the ampere the crate's way.
fn fmu(identifier: &str, folder: &std::path::Path) -> std::path::PathBuf {
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fmu").join("fmi3").join(format!("{identifier}.fmu"));
    let mut original = zip::ZipArchive::new(std::fs::File::open(&path).expect("the FMU")).expect("a zip");
    let copy_path = folder.join(format!("{identifier}.fmu"));
    let mut copy = zip::ZipWriter::new(std::fs::File::create(&copy_path).expect("the copy"));
    for index in 0..original.len() {
        let mut entry = original.by_index(index).expect("an entry");
        let name = entry.name().to_owned();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).expect("read");
        if name == "modelDescription.xml" {
            bytes = for_the_crate(&String::from_utf8(bytes).expect("UTF-8")).into_bytes();
        }
        copy.start_file(name, zip::write::SimpleFileOptions::default()).expect("start");
        copy.write_all(&bytes).expect("write");
    }
    copy.finish().expect("finish");
    copy_path
}

/// The description as the crate reads it: the BaseUnit lines with ` A="` and ` K="` in lower
/// case, the Float64 lines without their ` unit="..."`.
fn for_the_crate(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim_start();
        if trimmed.starts_with("<BaseUnit") {
            out.push_str(&line.replace(" A=\"", " a=\"").replace(" K=\"", " k=\""));
        } else if let (true, Some(start)) = (trimmed.starts_with("<Float64 "), line.find(" unit=\"")) {
            let end = line[start + 7..].find('"').map(|k| start + 7 + k + 1).expect("a closing quote");
            out.push_str(&line[..start]);
            out.push_str(&line[end..]);
        } else {
            out.push_str(line);
        }
    }
    out
}

fn import(identifier: &str, folder: &tempfile::TempDir) -> Fmi3Import {
    fmi::import::from_path(fmu(identifier, folder.path())).expect("import")
}

/// The value reference of `name` in `identifier`'s variable table.
fn vr(identifier: &str, name: &str) -> u32 {
    let spec = mvms::models::find_by_identifier(identifier).expect("a model");
    let table = (spec.variables)();
    table.variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}")).vr
}

/// One step of `instance`, which must report no event, no early return and its end.
fn step(instance: &mut impl CoSimulation, t: f64, h: f64) -> Result<(), String> {
    let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
    instance
        .do_step(t, h, true, &mut event, &mut terminate, &mut early, &mut last)
        .map_err(|e| format!("step at {t}: {e:?}"))?;
    assert!(!event && !terminate && !early, "flags after the step at {t}");
    assert_eq!(last, t + h);
    Ok(())
}

#[test]
#[ignore = "needs fmu/fmi3/ from `cargo build --release`: tests/run.sh runs it"]
fn fmi_crate_runs_mvms2dof_to_the_static_deflection() {
    let folder = tempfile::tempdir().expect("a folder");
    let import = import("Mvms2Dof", &folder);
    assert_eq!(import.model_description().fmi_version, "3.0");
    let mut instance = import.instantiate_cs("fmi-crate", false, true, false, false, &[]).expect("instantiate");
    assert_eq!(Common::get_version(&instance), "3.0");
    instance.enter_initialization_mode(None, 0.0, None).expect("enter");
    instance.exit_initialization_mode().expect("exit");

    let (f_c1, a1, u1, u2) = (vr("Mvms2Dof", "f_c1"), vr("Mvms2Dof", "a1"), vr("Mvms2Dof", "u1"), vr("Mvms2Dof", "u2"));
    instance.set_float64(&[f_c1], &[1.0]).expect("set");
    let mut out = [0.0; 3];
    instance.get_float64(&[a1, u1, u2], &mut out).expect("get");
    // At rest, a 1 N force accelerates the VIBISIO by 1/m1 (docs/models.md 2.5: m1 = 202.5 kg).
    assert!((out[0] - 1.0 / 202.5).abs() < 1e-15, "{out:?}");

    // 300 s later the motion has died out: u1 = u2 = f / k1 (k1 = 2500 N/m), the static
    // deflection of the lower spring with the upper one unloaded.
    let h = 0.01;
    for k in 0..30_000 {
        step(&mut instance, k as f64 * h, h).expect("step");
    }
    instance.get_float64(&[a1, u1, u2], &mut out).expect("get");
    assert!(out[0].abs() < 1e-12, "{out:?}");
    assert!((out[1] * 2500.0 - 1.0).abs() < 1e-9, "{out:?}");
    assert!((out[2] * 2500.0 - 1.0).abs() < 1e-9, "{out:?}");
    instance.terminate().expect("terminate");
}

#[test]
#[ignore = "needs fmu/fmi3/ from `cargo build --release`: tests/run.sh runs it"]
fn fmi_crate_sets_a_choice_as_an_enumeration_and_sees_refusals_as_errors() {
    let folder = tempfile::tempdir().expect("a folder");
    let import = import("Mvms2Dof", &folder);
    let mut instance = import.instantiate_cs("fmi-crate", false, false, false, false, &[]).expect("instantiate");
    let mut flags = (false, false, false, 0.0);
    // Stepping before initialisation is a state-machine violation.
    assert!(instance.do_step(0.0, 1e-3, true, &mut flags.0, &mut flags.1, &mut flags.2, &mut flags.3).is_err());
    instance.enter_initialization_mode(None, 0.0, None).expect("enter");
    let actuators = vr("Mvms2Dof", "actuators");
    // The items are 1 (force) and 2 (voltage); 3 is none of them.
    assert!(instance.set_int64(&[actuators], &[3]).is_err());
    instance.set_int64(&[actuators], &[2]).expect("voltage actuators");
    let mut choice = [0i64];
    instance.get_int64(&[actuators], &mut choice).expect("get");
    assert_eq!(choice, [2]);
    // An Enumeration is not an Int32.
    assert!(instance.get_int32(&[actuators], &mut [0]).is_err());
    instance.exit_initialization_mode().expect("exit");
    assert!(instance.set_float64(&[vr("Mvms2Dof", "a0")], &[f64::NAN]).is_err());
    step(&mut instance, 0.0, 1e-3).expect("the instance is still usable");
}

#[test]
#[ignore = "needs fmu/fmi3/ from `cargo build --release`: tests/run.sh runs it"]
fn fmi_crate_imports_and_steps_every_fmu() {
    let folder = tempfile::tempdir().expect("a folder");
    let mut seen = 0;
    for spec in mvms::models::catalogue() {
        let import = import(spec.identifier, &folder);
        assert_eq!(import.model_description().model_name, spec.identifier);
        let mut instance =
            import.instantiate_cs(spec.identifier, false, false, false, false, &[]).expect("instantiate");
        instance.enter_initialization_mode(None, 0.0, None).expect("enter");
        instance.exit_initialization_mode().expect("exit");
        for k in 0..10 {
            step(&mut instance, k as f64 * 1e-4, 1e-4).unwrap_or_else(|e| panic!("{}: {e}", spec.identifier));
        }
        instance.terminate().expect("terminate");
        seen += 1;
    }
    assert_eq!(seen, mvms::models::catalogue().len());
}
