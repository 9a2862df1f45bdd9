//! Craig-Bampton reduction of the reference model at about 113,000 DoFs (74 cells) with every
//! fixed-interface mode to 500 Hz, against SciPy in the same run on the same matrices written
//! to Matrix Market: scipy.sparse.linalg.splu for the constraint modes, eigsh in shift-invert
//! mode for the fixed-interface modes. Prints both times, their ratio and the peak memory of
//! each process. Run with `cargo bench --bench craig_bampton` after the README's test command
//! has made target/venv. `MVMS_BENCH_CELLS` changes the mesh.
//!
//! The interface is the MVMS set of docs/models.md 2.2 with each actuator's and interferometer's axis
//! replaced by the global axis nearest to it, so that SciPy, which has no local frames, does the
//! same partition of the same matrices.

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

use mvms::structure::craig_bampton::{CraigBampton, InterfaceDof};
use mvms::structure::eigen::LanczosOptions;
use mvms::structure::reference::{ReferenceModel, ReferenceOptions};

/// Peak resident memory of this process so far, MiB (VmHWM).
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let cells: usize = std::env::var("MVMS_BENCH_CELLS").ok().and_then(|v| v.parse().ok()).unwrap_or(74);
    let started = Instant::now();
    let reference =
        ReferenceModel::build(&ReferenceOptions { cells, ..ReferenceOptions::default() }).expect("reference model");
    let assembled = reference.assemble(false).expect("assembly");
    let built = started.elapsed().as_secs_f64();
    let interface: Vec<InterfaceDof> = reference
        .interface(&assembled)
        .expect("interface")
        .into_iter()
        .map(|dof| match dof {
            InterfaceDof::Along { translations, axis } => {
                let nearest = (0..3).max_by(|&a, &b| axis[a].abs().total_cmp(&axis[b].abs())).unwrap_or(2);
                InterfaceDof::Row(translations[nearest])
            }
            row => row,
        })
        .collect();
    let rows: Vec<usize> =
        interface.iter().map(|d| if let InterfaceDof::Row(r) = d { *r } else { unreachable!() }).collect();
    println!(
        "reference model: {cells} cells, {} DoFs, {} interface DoFs; built and assembled in {built:.2} s",
        assembled.dofs.len(),
        rows.len()
    );
    let memory_before = peak_memory_mib();

    let options = LanczosOptions::default();
    let started = Instant::now();
    let cb = CraigBampton::reduce(&assembled.stiffness, &assembled.mass, &interface, &options).expect("reduction");
    let ours = started.elapsed().as_secs_f64();
    let peak = peak_memory_mib();
    println!(
        "ours  (faer Cholesky + block Lanczos): {ours:8.2} s, {} fixed-interface modes to {} Hz (highest {:.2} Hz), peak memory {:.0} MiB (before the reduction {:.0} MiB)",
        cb.modal_len(),
        options.max_frequency,
        cb.frequencies.last().copied().unwrap_or(0.0),
        peak.unwrap_or(f64::NAN),
        memory_before.unwrap_or(f64::NAN)
    );

    let folder = root.join("target/bench-craig-bampton");
    std::fs::create_dir_all(&folder).expect("bench folder");
    std::fs::write(folder.join("stiffness.mtx"), mvms::io::matrix_market::to_text(&assembled.stiffness))
        .expect("write K");
    std::fs::write(folder.join("mass.mtx"), mvms::io::matrix_market::to_text(&assembled.mass)).expect("write M");
    let list: Vec<String> = rows.iter().map(|r| (r + 1).to_string()).collect();
    std::fs::write(folder.join("interface.txt"), list.join("\n") + "\n").expect("write interface");
    std::fs::write(
        folder.join("ours.txt"),
        cb.frequencies.iter().map(|f| format!("{f:.17e}")).collect::<Vec<_>>().join("\n") + "\n",
    )
    .expect("write ours");

    let python = root.join("target/venv/bin/python");
    let output = Command::new(&python)
        .arg(root.join("tests/peers/craig_bampton_peer.py"))
        .arg(&folder)
        .arg(options.max_frequency.to_string())
        .output();
    match output {
        Ok(out) if out.status.success() => {
            let text = String::from_utf8_lossy(&out.stdout);
            print!("{text}");
            if let Some(seconds) =
                text.lines().find_map(|l| l.strip_prefix("scipy_seconds ")).and_then(|v| v.trim().parse::<f64>().ok())
            {
                println!("ratio scipy / ours: {:.2}", seconds / ours);
            }
        }
        Ok(out) => println!("SciPy peer failed: {}", String::from_utf8_lossy(&out.stderr)),
        Err(_) => println!("SciPy peer unavailable: run `bash tests/run.sh` once to create target/venv"),
    }
}
