//! `cargo bench`: the cost of one communication step of Mvms2Dof at h = 1e-4 s through the C
//! interface (inputs set, step, outputs read), beside scipy.signal.dlsim computing the same
//! trajectory in the same run; then the study's two loops in `mvms simulate`'s master
//! (`mvms_cosim`) beside libcosim and the FMPy master, with the share spent inside the FMUs.
//! Prints figures; asserts nothing about time.

#[path = "../tests/common/mod.rs"]
mod common;

use std::process::Command;
use std::time::Instant;

use fmi::traits::FmiImport;

const STEPS: usize = 1_000_000;
const STEP: f64 = 1e-4;

/// The input sequence, the same formula as tests/peers/dlsim_peer.py.
fn inputs(k: usize) -> [f64; 4] {
    let t = k as f64 * STEP;
    [1e-3 * (7.0 * t).sin(), 0.5 * (3.0 * t).sin(), 0.2 * (11.0 * t).cos(), 0.01 * (29.0 * t).sin()]
}

fn main() {
    let import: fmi::fmi2::import::Fmi2Import = fmi::import::from_path(common::fmu("Mvms2Dof")).expect("import");
    let guid = import.model_description().guid.clone();
    let resources = import.canonical_resource_path_string();
    let (_library, api) = common::load(&import, "Mvms2Dof");
    let vr = |name| common::vr("Mvms2Dof", name);
    let input_vrs = [vr("a0"), vr("f_c1"), vr("f_c2"), vr("f_iut")];
    let output_names =
        ["a1", "a2", "v1", "v2", "u1", "u2", "d_mplat", "f_act1", "f_act2", "i1", "i2", "u0", "v0", "a_base"];
    let output_vrs: Vec<u32> = output_names.iter().map(|n| vr(n)).collect();
    let table: Vec<[f64; 4]> = (0..STEPS).map(inputs).collect();

    let mut best = f64::INFINITY;
    let mut checksum = 0.0;
    for _ in 0..5 {
        // SAFETY: the FMU's own entry points, called as the standard says.
        unsafe {
            let c = common::start(&api, &guid, &resources, &[(vr("f_sat"), 0.0)]);
            let mut y = vec![0.0; output_vrs.len()];
            let begin = Instant::now();
            for (k, u) in table.iter().enumerate() {
                (api.set_real)(c, input_vrs.as_ptr(), 4, u.as_ptr());
                (api.do_step)(c, k as f64 * STEP, STEP, 1);
                (api.get_real)(c, output_vrs.as_ptr(), y.len(), y.as_mut_ptr());
            }
            best = best.min(begin.elapsed().as_secs_f64());
            checksum = y[4];
            (api.free)(c);
        }
    }
    let ns_per_step = best / STEPS as f64 * 1e9;
    println!("Mvms2Dof, h = 1e-4 s, {STEPS} steps, best of 5");
    println!("  FMU through the C interface (set 4 inputs, fmi2DoStep, get 14 outputs): {ns_per_step:8.1} ns/step  ({:.0}x faster than real time)", STEP / (ns_per_step * 1e-9));

    let python = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/venv/bin/python");
    peer_dlsim(&python, ns_per_step, checksum);
    loop_share(&python);
    sensor_loop();
}

/// Seconds for `steps` steps of one FMU at h through the C interface, with its inputs set and
/// its outputs read every step.
fn fmu_seconds(identifier: &str, inputs: &[&str], outputs: &[&str], steps: usize, step: f64) -> f64 {
    let import: fmi::fmi2::import::Fmi2Import = fmi::import::from_path(common::fmu(identifier)).expect("import");
    let guid = import.model_description().guid.clone();
    let resources = import.canonical_resource_path_string();
    let (_library, api) = common::load(&import, identifier);
    let input_vrs: Vec<u32> = inputs.iter().map(|n| common::vr(identifier, n)).collect();
    let output_vrs: Vec<u32> = outputs.iter().map(|n| common::vr(identifier, n)).collect();
    let mut y = vec![0.0; output_vrs.len()];
    let mut u = vec![0.0; input_vrs.len()];
    // SAFETY: the FMU's own entry points, called as the standard says.
    unsafe {
        let c = common::start(&api, &guid, &resources, &[]);
        let begin = Instant::now();
        for k in 0..steps {
            for (j, v) in u.iter_mut().enumerate() {
                *v = 1e-3 * ((k + j) as f64 * 1e-3).sin();
            }
            if !u.is_empty() {
                (api.set_real)(c, input_vrs.as_ptr(), u.len(), u.as_ptr());
            }
            (api.do_step)(c, k as f64 * step, step, 1);
            (api.get_real)(c, output_vrs.as_ptr(), y.len(), y.as_mut_ptr());
        }
        let seconds = begin.elapsed().as_secs_f64();
        (api.free)(c);
        seconds
    }
}

/// The 1000 s actuator-mode loop at 1 ms: the masters' wall times, and the share of them that
/// the six FMUs themselves need (each FMU stepped alone through its C interface, summed).
fn loop_share(python: &std::path::Path) {
    let steps = 1_000_000;
    let components: [(&str, &[&str], &[&str]); 6] = [
        ("GroundNoise", &[], &["a0"]),
        ("Mvms2Dof", &["a0", "f_c1"], &["a1", "a2"]),
        ("Seismometer", &["a"], &["a_meas"]),
        ("Seismometer", &["a"], &["a_meas"]),
        ("DisturbanceFeedforward", &["a0_meas"], &["f_ff"]),
        ("SkyhookFeedback", &["a_meas", "f_ff"], &["f_c", "f_demand"]),
    ];
    println!("\nActuator-mode loop (6 FMUs), 1000 s at h = 1e-3 s");
    let (inside, ours) = our_master("ActuatorMode", &components, steps, 1e-3);
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/peers/loops_peer.py");
    match Command::new(python).arg(&script).output() {
        Ok(out) if out.status.success() => {
            let text = String::from_utf8_lossy(&out.stdout);
            let times: Vec<f64> = text.split_whitespace().filter_map(|s| s.parse().ok()).collect();
            if let [libcosim, fmpy] = times[..] {
                println!(
                    "  mvms simulate is {:.1}x faster than libcosim, {:.1}x faster than the FMPy master",
                    libcosim / ours,
                    fmpy / ours
                );
                println!(
                    "  libcosim (libcosimpy):  {libcosim:6.2} s wall, {:4.1} % of it inside our FMUs",
                    100.0 * inside / libcosim
                );
                println!(
                    "  FMPy fixed-step master: {fmpy:6.2} s wall, {:4.1} % of it inside our FMUs",
                    100.0 * inside / fmpy
                );
            }
        }
        other => println!("  loop peers not run ({other:?}); run the README's test command once to create target/venv"),
    }
}

/// The sensor-mode loop (4 FMUs) over 1000 s at h = 1e-4 s: the FMUs alone, and our master.
fn sensor_loop() {
    let steps = 10_000_000;
    let components: [(&str, &[&str], &[&str]); 4] = [
        ("IutDisturbance", &[], &["f_iut"]),
        ("Mvms2Dof", &["f_iut", "f_c2"], &["d_mplat"]),
        ("Interferometer", &["d"], &["d_meas"]),
        ("HinfController", &["d_meas"], &["f_c"]),
    ];
    println!("\nSensor-mode loop (4 FMUs), 1000 s at h = 1e-4 s");
    our_master("SensorMode", &components, steps, 1e-4);
}

/// Prints, for fmu/NAME.ssp over `steps` steps of h, the seconds the FMUs need alone and the
/// wall time of our master, with its own cost per component and step; returns both.
fn our_master(name: &str, components: &[(&str, &[&str], &[&str])], steps: usize, step: f64) -> (f64, f64) {
    let inside: f64 = components.iter().map(|(id, i, o)| fmu_seconds(id, i, o, steps, step)).sum();
    println!("  the FMUs alone through their C interface: {inside:.2} s");
    let ours = simulate_seconds(name, steps as f64 * step);
    println!(
        "  mvms simulate (mvms_cosim, Jacobi): {ours:6.2} s wall, {:4.1} % of it inside our FMUs; the master's own cost {:.0} ns per component and step",
        100.0 * inside / ours,
        (ours - inside) / (components.len() * steps) as f64 * 1e9
    );
    (inside, ours)
}

/// Counts the recorded points and keeps the last, so that recording costs what it would.
struct LastValue(usize, f64);

impl mvms_cosim::Observer for LastValue {
    fn record(&mut self, _time: f64, values: &[f64]) -> Result<(), mvms_cosim::CosimError> {
        self.0 += 1;
        self.1 = values.first().copied().unwrap_or(0.0);
        Ok(())
    }
}

/// Wall seconds of fmu/NAME.ssp over `stop` s with mvms_cosim, recording the plant's a1.
fn simulate_seconds(name: &str, stop: f64) -> f64 {
    use mvms_cosim::{Options, Simulation, System, VariablePath};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fmu").join(format!("{name}.ssp"));
    let system = System::read(&path).expect("the shipped system");
    let options = Options {
        stop: Some(stop),
        record: Some(vec![VariablePath { component: "plant".into(), variable: "a1".into() }]),
        quiet: true,
        ..Options::default()
    };
    let begin = Instant::now();
    let mut simulation = Simulation::new(&system, &options).expect("the shipped system sets up");
    let mut last = LastValue(0, 0.0);
    simulation.run(&mut last, &mut |_| {}).expect("the shipped system runs");
    let seconds = begin.elapsed().as_secs_f64();
    assert_eq!(last.0 as u64, simulation.steps() + 1);
    seconds
}

fn peer_dlsim(python: &std::path::Path, ns_per_step: f64, checksum: f64) {
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/peers/dlsim_peer.py");
    match Command::new(python).arg(&script).arg(STEPS.to_string()).output() {
        Ok(out) if out.status.success() => {
            let text = String::from_utf8_lossy(&out.stdout);
            let mut fields = text.split_whitespace();
            let seconds: f64 = fields.next().and_then(|s| s.parse().ok()).unwrap_or(f64::NAN);
            let peer_u1: f64 = fields.next().and_then(|s| s.parse().ok()).unwrap_or(f64::NAN);
            let scipy_ns = seconds / STEPS as f64 * 1e9;
            println!("  scipy.signal.dlsim, same system and inputs:                            {scipy_ns:8.1} ns/step");
            println!("  ratio dlsim / FMU: {:.2}", scipy_ns / ns_per_step);
            println!("  same trajectory: u1 at the end {checksum:.12e} (FMU) vs {peer_u1:.12e} (SciPy)");
        }
        other => println!("  scipy peer not run ({other:?}); run the README's test command once to create target/venv"),
    }
}
