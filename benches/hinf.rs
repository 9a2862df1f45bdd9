//! Synthesis time of our H-infinity solver against python-control's hinfsyn (SLICOT SB10AD via
//! slycot) on the same problems in the same run: the MPLAT problem and a 50-state problem.
//! Run with `cargo bench --bench hinf` after the README's test command has made target/venv.

#[path = "../tests/common/mod.rs"]
mod common;

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

use mvms::control::hinf::{synthesize, GeneralizedPlant, HinfOptions};
use mvms::control::mplat::{generalized_plant, MplatWeights, SensorModePlant};
use mvms::lti::StateSpace;
use nalgebra::DMatrix;

fn random_plant(n: usize) -> GeneralizedPlant {
    let mut random = common::GaussianMatrices::new(50);
    let mut a = random.next(n, n) * (1.0 / (n as f64).sqrt());
    let abscissa = a.complex_eigenvalues().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    for i in 0..n {
        a[(i, i)] -= abscissa + 0.2;
    }
    let (m1, m2, p1, p2) = (2, 1, 2, 1);
    let b = random.next(n, m1 + m2);
    let c = random.next(p1 + p2, n);
    let mut d = DMatrix::zeros(p1 + p2, m1 + m2);
    d.view_mut((0, m1), (p1, m2)).copy_from(&random.next(p1, m2));
    d.view_mut((p1, 0), (p2, m1)).copy_from(&random.next(p2, m1));
    GeneralizedPlant::new(StateSpace::new(a, b, c, d).unwrap(), m2, p2).unwrap()
}

fn median_seconds(repeats: usize, mut run: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..repeats)
        .map(|_| {
            let start = Instant::now();
            run();
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[repeats / 2]
}

fn rows(m: &DMatrix<f64>) -> serde_json::Value {
    serde_json::Value::from(
        (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<f64>>()).collect::<Vec<_>>(),
    )
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mplat = generalized_plant(&SensorModePlant::study(), &MplatWeights::default()).unwrap();
    let problems = [("MPLAT problem (7 states)", mplat.balanced()), ("random stable, 50 states", random_plant(50))];
    let mut payload = Vec::new();
    let mut ours = Vec::new();
    for (name, plant) in &problems {
        let options = HinfOptions::default();
        let design = synthesize(plant, &options).unwrap();
        let seconds = median_seconds(if plant.system().states() > 20 { 5 } else { 50 }, || {
            synthesize(plant, &options).unwrap();
        });
        ours.push((name, seconds, design.gamma_optimal, design.trace.len()));
        let s = plant.system();
        payload.push(
            serde_json::json!({"name": name, "A": rows(s.a()), "B": rows(s.b()), "C": rows(s.c()), "D": rows(s.d()),
            "controls": plant.controls(), "measurements": plant.measurements()}),
        );
    }
    let dir = std::env::temp_dir().join(format!("mvms-hinf-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("problems.json");
    std::fs::write(&input, serde_json::to_string(&payload).unwrap()).unwrap();
    let python = root.join("target/venv/bin/python");
    let output = Command::new(&python).arg(root.join("tests/peers/hinf_peer.py")).arg(&input).output();
    let peer: Vec<serde_json::Value> = match output {
        Ok(out) if out.status.success() => serde_json::from_slice(&out.stdout).unwrap_or_default(),
        _ => {
            println!("python-control peer unavailable: run `bash tests/run.sh` once to create target/venv");
            Vec::new()
        }
    };
    for (k, (name, seconds, gamma, tried)) in ours.iter().enumerate() {
        println!("{name}: ours {:.3} ms (gamma {gamma:.6e}, {tried} values of gamma tried)", seconds * 1e3);
        if let Some(p) = peer.get(k) {
            let theirs = p["seconds"].as_f64().unwrap_or(f64::NAN);
            println!(
                "{:>width$}  python-control {} {:.3} ms (gamma {:.6e}): ours is {:.1} times faster",
                "",
                p["how"].as_str().unwrap_or("?"),
                theirs * 1e3,
                p["gamma"].as_f64().unwrap_or(f64::NAN),
                theirs / seconds,
                width = name.len()
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
