//! The Rust `fmi` crate as importer: it unpacks fmu/Mvms2Dof.fmu, loads its binary and drives it
//! through the C interface.

mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

#[test]
#[ignore = "needs fmu/ from `cargo build --release`: tests/run.sh runs it"]
fn fmi_crate_runs_mvms2dof_to_the_static_deflection() {
    let import: Fmi2Import = fmi::import::from_path(common::fmu("Mvms2Dof")).expect("import");
    assert_eq!(import.model_description().fmi_version, "2.0");
    let mut instance = import.instantiate_cs("fmi-crate", false, true).expect("instantiate");
    assert_eq!(Common::get_version(&instance), "2.0");
    Common::setup_experiment(&mut instance, None, 0.0, None).expect("setup");
    Common::enter_initialization_mode(&mut instance).expect("enter");
    Common::exit_initialization_mode(&mut instance).expect("exit");

    let (f_c1, a1, u1, u2) = (vr(&import, "f_c1"), vr(&import, "a1"), vr(&import, "u1"), vr(&import, "u2"));
    Common::set_real(&mut instance, &[f_c1], &[1.0]).expect("set");
    let mut out = [0.0; 3];
    Common::get_real(&mut instance, &[a1, u1, u2], &mut out).expect("get");
    // At rest, a 1 N force accelerates the VIBISIO by 1/m1 (docs/models.md 2.5: m1 = 202.5 kg).
    assert!((out[0] - 1.0 / 202.5).abs() < 1e-15, "{out:?}");

    // 300 s later the motion has died out: u1 = u2 = f / k1 (k1 = 2500 N/m), the static
    // deflection of the lower spring with the upper one unloaded.
    let step = 0.01;
    for k in 0..30_000 {
        CoSimulation::do_step(&instance, k as f64 * step, step, true).expect("step");
    }
    Common::get_real(&mut instance, &[a1, u1, u2], &mut out).expect("get");
    assert!(out[0].abs() < 1e-12, "{out:?}");
    assert!((out[1] * 2500.0 - 1.0).abs() < 1e-9, "{out:?}");
    assert!((out[2] * 2500.0 - 1.0).abs() < 1e-9, "{out:?}");

    // The FMU state serialises and restores through the crate's API.
    let state = instance.get_fmu_state().expect("get state");
    let blob = instance.serialize_fmu_state(&state).expect("serialize");
    let restored = instance.deserialize_fmu_state(&blob).expect("deserialize");
    assert!(fmi::traits::FmiStatus::ok(instance.set_fmu_state(&restored)).is_ok());
    Common::terminate(&mut instance).expect("terminate");
}

#[test]
#[ignore = "needs fmu/ from `cargo build --release`: tests/run.sh runs it"]
fn fmi_crate_sees_a_refusal_as_an_error() {
    let import: Fmi2Import = fmi::import::from_path(common::fmu("Mvms2Dof")).expect("import");
    let mut instance = import.instantiate_cs("fmi-crate", false, false).expect("instantiate");
    // Stepping before initialisation is a state-machine violation.
    assert!(CoSimulation::do_step(&instance, 0.0, 1e-3, true).is_err());
    Common::setup_experiment(&mut instance, None, 0.0, None).expect("setup");
    Common::enter_initialization_mode(&mut instance).expect("enter");
    Common::exit_initialization_mode(&mut instance).expect("exit");
    assert!(Common::set_real(&mut instance, &[vr(&import, "a0")], &[f64::NAN]).is_err());
    CoSimulation::do_step(&instance, 0.0, 1e-3, true).expect("the instance is still usable");
}

#[test]
#[ignore = "needs fmu/ from `cargo build --release`: tests/run.sh runs it"]
fn fmi_crate_imports_and_steps_every_fmu() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fmu");
    let mut seen = 0;
    for spec in mvms::models::catalogue() {
        let import: Fmi2Import = fmi::import::from_path(dir.join(format!("{}.fmu", spec.identifier))).expect("import");
        assert_eq!(import.model_description().model_name, spec.identifier);
        let mut instance = import.instantiate_cs(spec.identifier, false, false).expect("instantiate");
        Common::setup_experiment(&mut instance, None, 0.0, None).expect("setup");
        Common::enter_initialization_mode(&mut instance).expect("enter");
        Common::exit_initialization_mode(&mut instance).expect("exit");
        for k in 0..100 {
            CoSimulation::do_step(&instance, k as f64 * 1e-3, 1e-3, true).expect("step");
        }
        Common::terminate(&mut instance).expect("terminate");
        seen += 1;
    }
    assert!(seen > 0);
}
