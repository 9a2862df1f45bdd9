//! `cargo bench --bench six_dof`: the two six-DoF loops on the full plant over 1000 s at
//! h = 1e-4 s through `mvms simulate`'s master: fmu/ActuatorModeCB.ssp (3 ground sources,
//! MvmsCB, SeismometerArray, VibisioController) and fmu/SensorModeCB.ssp (6 IUT sources, MvmsCB,
//! 6 Interferometers, SeismometerArray, MplatController, VibisioController). For each: its
//! real-time factor, the share of it spent stepping `MvmsCB` (the plant alone in the same
//! master, in the same force mode, over the same steps), on one thread and on one per core
//! (docs/simulate.md, "Threads"), and libcosim on the same .ssp over 10 s and the FMPy master
//! over 1 s, scaled to 1000 s.
//! Prints figures; asserts nothing about time.

use std::process::Command;
use std::time::Instant;

use mvms_cosim::{Observer, Options, Setting, Simulation, System, VariablePath};

const STEP: f64 = 1e-4;
const STOP: f64 = 1000.0;

struct Count(usize);

impl Observer for Count {
    fn record(&mut self, _time: f64, _values: &[f64]) -> Result<(), mvms_cosim::CosimError> {
        self.0 += 1;
        Ok(())
    }
}

/// Wall seconds of `system` over STOP at STEP on `threads` threads, recording one variable.
fn seconds(system: &System, record: (&str, &str), settings: &[&str], threads: usize) -> f64 {
    let options = Options {
        stop: Some(STOP),
        step: Some(STEP),
        record: Some(vec![VariablePath { component: record.0.into(), variable: record.1.into() }]),
        settings: settings.iter().map(|s| Setting::parse(s).expect("a setting")).collect(),
        quiet: true,
        threads,
        ..Options::default()
    };
    let begin = Instant::now();
    let mut simulation = Simulation::new(system, &options).expect("the system sets up");
    let mut count = Count(0);
    simulation.run(&mut count, &mut |_| {}).expect("the system runs");
    assert_eq!(count.0 as u64, simulation.steps() + 1);
    begin.elapsed().as_secs_f64()
}

fn main() {
    // This bench belongs to crates/cosim; the FMUs, campaigns and peers are at the workspace's
    // root, two folders up.
    let root = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    // The plant alone: a structure of MvmsCB only, in force mode, in the same master.
    let folder = tempfile::tempdir().expect("a temporary folder");
    std::fs::create_dir_all(folder.path().join("resources")).expect("resources/");
    std::fs::copy(root.join("fmu/MvmsCB.fmu"), folder.path().join("resources/MvmsCB.fmu")).expect("MvmsCB.fmu");
    let ssd = folder.path().join("PlantAlone.ssd");
    std::fs::write(&ssd, PLANT_ALONE).expect("the .ssd");
    let plant = System::read(&ssd).expect("the plant-alone structure");
    let alone = seconds(&plant, ("plant", "a_top_plate_z"), &["plant.actuators=1", "plant.f_sat=0"], 1);
    let steps = (STOP / STEP).round();
    for (name, contents, record) in [
        (
            "ActuatorModeCB",
            "6 FMUs: 3 GroundNoise, MvmsCB in force mode, SeismometerArray, VibisioController",
            ("plant", "a_top_plate_z"),
        ),
        (
            "SensorModeCB",
            "16 FMUs: 6 IutDisturbance, MvmsCB in force mode, 6 Interferometer, SeismometerArray, MplatController, VibisioController",
            ("mplat", "f_iut_est_z"),
        ),
    ] {
        let path = root.join(format!("fmu/{name}.ssp"));
        let system =
            System::read(&path).unwrap_or_else(|e| panic!("{}: {e} (cargo build --release first)", path.display()));
        println!("{name} ({contents}), {STOP} s at h = {STEP} s");
        let serial = seconds(&system, record, &[], 1);
        println!(
            "  mvms simulate, one thread: {serial:.2} s wall, {:.0}x real time, {:.2} us per step",
            STOP / serial,
            serial / steps * 1e6
        );
        println!("  MvmsCB alone: {alone:.2} s, {:.0} % of the one-thread wall time", 100.0 * alone / serial);
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let whole = seconds(&system, record, &[], cores);
        println!(
            "  mvms simulate, {cores} threads (its default): {whole:.2} s wall, {:.0}x real time, {:.2} us per step, {:.2}x the one thread",
            STOP / whole,
            whole / steps * 1e6,
            serial / whole
        );
        peer(root, name, record, whole);
    }
}

/// libcosim on the same .ssp over 10 s and the FMPy master over 1 s (tests/peers/six_dof_peer.py),
/// each scaled to 1000 s, beside `whole`.
fn peer(root: &std::path::Path, name: &str, record: (&str, &str), whole: f64) {
    let python = root.join("target/venv/bin/python");
    let script = root.join("tests/peers/six_dof_peer.py");
    match Command::new(&python).arg(&script).args([name, record.0, record.1]).output() {
        Ok(out) if out.status.success() => {
            let text = String::from_utf8_lossy(&out.stdout);
            let walls: Vec<f64> = text.split_whitespace().filter_map(|s| s.parse().ok()).collect();
            if let [libcosim, fmpy] = walls[..] {
                let scaled = libcosim * 100.0;
                println!("  libcosim (libcosimpy), 10 s of the same .ssp: {libcosim:.2} s, so about {scaled:.0} s for 1000 s");
                println!("  mvms simulate is {:.0}x faster than libcosim", scaled / whole);
                let scaled = fmpy * 1000.0;
                println!(
                    "  the FMPy master (tests/python/support/masters.py), 1 s: {fmpy:.2} s, so about {scaled:.0} s for 1000 s"
                );
                println!("  mvms simulate is {:.0}x faster than the FMPy master", scaled / whole);
            }
        }
        other => {
            println!("  libcosim peer not run ({other:?}); run the README's test command once to create target/venv")
        }
    }
}

const PLANT_ALONE: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="PlantAlone"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription">
  <ssd:System name="PlantAlone">
    <ssd:Elements>
      <ssd:Component name="plant" source="resources/MvmsCB.fmu" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors>
          <ssd:Connector name="a_top_plate_z" kind="output"><ssc:Real unit="m/s2"/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
  </ssd:System>
</ssd:SystemStructureDescription>
"#;
