//! `cargo bench --bench cb_step`: one communication step of the full Craig-Bampton plant
//! MvmsCB (voltage mode, 222 states, 21 inputs, 57 outputs) at h = 1e-4 s through the C
//! interface, every input set and every output read each step, in the modal and the dense
//! form; the time to instantiate (read and check the plant file, build the modal form,
//! discretise); and scipy.signal.dlsim on the same plant, built by NumPy from the same plant
//! file, with the same inputs, in the same run. Prints figures; asserts nothing about time.

#[path = "../tests/common/mod.rs"]
mod common;

use std::process::Command;
use std::time::Instant;

use fmi::traits::FmiImport;

const STEPS: usize = 200_000;
const STEP: f64 = 1e-4;

/// The inputs at step k, the formula of tests/peers/cb_dlsim_peer.py.
fn input(k: usize, j: usize) -> f64 {
    1e-3 * ((k + j) as f64 * 1e-3).sin()
}

struct Measured {
    ns_per_step: f64,
    instantiate_ms: f64,
    /// d_interferometer1 and a_top_plate_z after the last step.
    last: [f64; 2],
}

fn measure(stepping: i32, inputs: &[u32], outputs: &[u32], picked: [usize; 2]) -> Measured {
    let import: fmi::fmi2::import::Fmi2Import = fmi::import::from_path(common::fmu("MvmsCB")).expect("import");
    let guid = import.model_description().guid.clone();
    let resources = import.canonical_resource_path_string();
    let (_library, api) = common::load(&import, "MvmsCB");
    let stepping_vr = common::vr("MvmsCB", "stepping");
    let table: Vec<f64> = (0..STEPS).flat_map(|k| (0..inputs.len()).map(move |j| input(k, j))).collect();
    let mut y = vec![0.0; outputs.len()];
    let (mut best, mut instantiate) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..3 {
        // SAFETY: the FMU's own entry points, called as the standard says.
        unsafe {
            let begin = Instant::now();
            let c = common::start_with(&api, &guid, &resources, |c| {
                assert_eq!((api.set_integer)(c, &stepping_vr, 1, &stepping), 0);
            });
            // The first step discretises; it belongs to the set-up.
            (api.set_real)(c, inputs.as_ptr(), inputs.len(), table.as_ptr());
            (api.do_step)(c, 0.0, STEP, 1);
            instantiate = instantiate.min(begin.elapsed().as_secs_f64());
            (api.free)(c);
            let c = common::start_with(&api, &guid, &resources, |c| {
                assert_eq!((api.set_integer)(c, &stepping_vr, 1, &stepping), 0);
            });
            let begin = Instant::now();
            for (k, u) in table.chunks_exact(inputs.len()).enumerate() {
                (api.set_real)(c, inputs.as_ptr(), inputs.len(), u.as_ptr());
                (api.do_step)(c, k as f64 * STEP, STEP, 1);
                (api.get_real)(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr());
            }
            best = best.min(begin.elapsed().as_secs_f64());
            (api.free)(c);
        }
    }
    Measured {
        ns_per_step: best / STEPS as f64 * 1e9,
        instantiate_ms: instantiate * 1e3,
        last: [y[picked[0]], y[picked[1]]],
    }
}

/// The read bandwidth, bytes/s, of one core over a buffer of `bytes` (which fits its L2 cache
/// but not its L1): the best of many passes, each summing the buffer with AVX2 loads.
fn l2_bandwidth(bytes: usize) -> f64 {
    let buffer: Vec<f64> = (0..bytes / 8).map(|k| k as f64 * 1e-9).collect();
    let mut best = f64::INFINITY;
    let mut total = 0.0;
    for _ in 0..2000 {
        let begin = Instant::now();
        total += sum(&buffer);
        best = best.min(begin.elapsed().as_secs_f64());
    }
    std::hint::black_box(total);
    bytes as f64 / best
}

/// Thirty-two independent sums (eight AVX2 registers), so that the loads, not the adds'
/// latency, bound the loop.
fn sum(values: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2")]
        unsafe fn wide(values: &[f64]) -> f64 {
            narrow(values)
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, checked just above.
            return unsafe { wide(values) };
        }
    }
    narrow(values)
}

#[inline(always)]
fn narrow(values: &[f64]) -> f64 {
    let mut sums = [0.0; 32];
    for chunk in values.chunks_exact(32) {
        for (s, &x) in sums.iter_mut().zip(chunk) {
            *s += x;
        }
    }
    sums.iter().sum()
}

fn main() {
    let spec = mvms::models::find_by_identifier("MvmsCB").expect("MvmsCB");
    let table = (spec.variables)();
    let names =
        |causality| table.variables().iter().filter(|v| v.causality == causality).map(|v| v.vr).collect::<Vec<u32>>();
    let inputs = names(mvms::model::Causality::Input);
    // The force demands are inputs too, but voltage mode ignores them: set the 21 the plant uses.
    let used: Vec<u32> = inputs
        .iter()
        .copied()
        .filter(|&vr| !table.get(vr).map(|v| v.name.starts_with("f_c_")).unwrap_or(false))
        .collect();
    let outputs = names(mvms::model::Causality::Output);
    let position = |name: &str| outputs.iter().position(|&vr| table.get(vr).map(|v| v.name) == Some(name)).expect(name);
    let picked = [position("d_interferometer1"), position("a_top_plate_z")];
    // The plant as the FMU forms it, from the same file, for its sizes and its modal form's
    // bytes per step.
    let data = mvms::structure::plant_data::PlantData::read(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/mvms_cb.plant"),
    )
    .expect("data/mvms_cb.plant");
    let system = mvms::models::mvms_cb::system(&data, &[("actuators", 2.0)]).expect("the voltage-mode plant");
    let (n, m, p) = (system.states(), system.inputs(), system.outputs());
    assert_eq!((m, p), (used.len(), outputs.len()));
    let mut block = mvms::lti::ModalBlock::new(
        mvms::lti::ModalForm::with_stored(&system, &data.decompositions).expect("the stored modal form"),
    );
    block.advance(STEP).expect("a step");
    let modal_bytes = block.bytes_per_step();

    println!(
        "MvmsCB (voltage mode: {n} states), h = 1e-4 s, {STEPS} steps, best of 3; {m} inputs set and {p} outputs read every step"
    );
    let modal = measure(1, &used, &outputs, picked);
    let dense = measure(2, &used, &outputs, picked);
    // Multiply-adds per step: modal G V^-1 B u (n m), the 2x2 blocks (2 n), C V z (p n), D u (p m);
    // dense Ad x (n^2), Bd u (n m), C x (p n), D u (p m).
    let modal_flops = 2.0 * (n * m + 2 * n + p * n + p * m) as f64;
    let dense_flops = 2.0 * (n * n + n * m + p * n + p * m) as f64;
    // Bytes of step matrices per step: the modal form's packed panels (lti/panel.rs) and its
    // 2x2 blocks, as the plant's own ModalBlock counts them; dense Ad, Bd, C and D at most.
    let dense_bytes = 8 * (n * n + n * m + p * n + p * m);
    let bandwidth = l2_bandwidth(modal_bytes);
    println!(
        "  this core reads a {:.0} kB buffer that sits in its L2 cache at {:.0} GB/s (the best of 2000 passes, AVX2 loads): \
         the modal step's matrices alone take {:.0} ns at that rate",
        modal_bytes as f64 / 1e3,
        bandwidth / 1e9,
        modal_bytes as f64 / bandwidth * 1e9,
    );
    for (name, r, flops, bytes) in
        [("modal", &modal, modal_flops, modal_bytes), ("dense", &dense, dense_flops, dense_bytes)]
    {
        println!(
            "  {name:5} form: {:7.1} ns/step ({:5.0}x faster than real time), {:6.0} flop/step, {:5.2} GFLOP/s, {:4.0} kB/step ({:3.0} GB/s); instantiate + first step {:6.1} ms",
            r.ns_per_step,
            STEP / (r.ns_per_step * 1e-9),
            flops,
            flops / r.ns_per_step,
            bytes as f64 / 1e3,
            bytes as f64 / r.ns_per_step,
            r.instantiate_ms
        );
    }
    println!(
        "  modal vs dense after {STEPS} steps: d_interferometer1 {:.12e} / {:.12e}, a_top_plate_z {:.12e} / {:.12e}",
        modal.last[0], dense.last[0], modal.last[1], dense.last[1]
    );

    let python = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/venv/bin/python");
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/peers/cb_dlsim_peer.py");
    match Command::new(&python).arg(&script).arg(STEPS.to_string()).output() {
        Ok(out) if out.status.success() => {
            let text = String::from_utf8_lossy(&out.stdout);
            let values: Vec<f64> = text.split_whitespace().filter_map(|s| s.parse().ok()).collect();
            if let [seconds, d1, az] = values[..] {
                let ns = seconds / STEPS as f64 * 1e9;
                println!("  scipy.signal.dlsim, same plant from the same file, same inputs: {ns:8.1} ns/step; modal form {:.1}x faster", ns / modal.ns_per_step);
                println!("  same trajectory: d_interferometer1 {d1:.12e}, a_top_plate_z {az:.12e} (SciPy)");
            }
        }
        other => println!("  scipy peer not run ({other:?}); run the README's test command once to create target/venv"),
    }
}
