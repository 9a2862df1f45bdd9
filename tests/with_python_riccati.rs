//! The Riccati solver against SciPy's solve_continuous_are on random stabilisable and
//! detectable problems up to order 50, and on a lightly damped structural problem with modes
//! from 0.01 Hz to 1 kHz.

mod common;

use std::path::PathBuf;
use std::process::Command;

use mvms::control::riccati::{relative_residual, solve_care};
use nalgebra::DMatrix;

struct Problem {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
}

fn problems() -> Vec<(String, Problem)> {
    let mut random = common::GaussianMatrices::new(2024);
    let mut list = Vec::new();
    for (k, n) in [2usize, 3, 5, 8, 10, 15, 20, 30, 40, 50].into_iter().enumerate() {
        let m = (n / 3).max(1);
        let a = random.next(n, n) * (1.0 / (n as f64).sqrt());
        let b = random.next(n, m);
        let c = random.next((n / 2).max(1), n);
        list.push((format!("random #{k}, order {n}"), Problem { a, q: c.transpose() * &c, b }));
    }
    // Twenty lightly damped modes (xi = 0.005) from 0.01 Hz to 1 kHz, in modal coordinates.
    let modes = 20;
    let n = 2 * modes;
    let mut a = DMatrix::zeros(n, n);
    for i in 0..modes {
        let w = 2.0 * std::f64::consts::PI * 0.01 * 1e5f64.powf(i as f64 / (modes - 1) as f64);
        a[(2 * i, 2 * i + 1)] = 1.0;
        a[(2 * i + 1, 2 * i)] = -w * w;
        a[(2 * i + 1, 2 * i + 1)] = -2.0 * 0.005 * w;
    }
    let b = random.next(n, 2);
    let c = random.next(3, n);
    list.push(("structural, 0.01 Hz to 1 kHz".into(), Problem { a, q: c.transpose() * &c, b }));
    list
}

fn rows(m: &DMatrix<f64>) -> String {
    let rows: Vec<String> = (0..m.nrows())
        .map(|i| format!("[{}]", (0..m.ncols()).map(|j| format!("{:e}", m[(i, j)])).collect::<Vec<_>>().join(",")))
        .collect();
    format!("[{}]", rows.join(","))
}

#[test]
#[ignore = "needs target/venv (SciPy): tests/run.sh runs it"]
fn riccati_matches_scipy_and_leaves_a_tiny_residual() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let python = root.join("target/venv/bin/python");
    assert!(python.exists(), "run the README's test command once: it creates target/venv with SciPy");
    let dir = tempfile::tempdir().unwrap();
    let problems = problems();
    let json: Vec<String> = problems
        .iter()
        .map(|(_, p)| format!("{{\"a\":{},\"b\":{},\"q\":{}}}", rows(&p.a), rows(&p.b), rows(&p.q)))
        .collect();
    let input = dir.path().join("problems.json");
    let output = dir.path().join("solutions.json");
    std::fs::write(&input, format!("[{}]", json.join(","))).unwrap();
    let status = Command::new(&python).arg(root.join("tests/peers/care.py")).arg(&input).arg(&output).status().unwrap();
    assert!(status.success());
    let scipy: Vec<Vec<Vec<f64>>> = serde_json::from_str(&std::fs::read_to_string(&output).unwrap()).unwrap();
    for ((name, p), reference) in problems.iter().zip(scipy) {
        let g = &p.b * p.b.transpose();
        let solution = solve_care(&p.a, &g, &p.q).unwrap_or_else(|e| panic!("{name}: {e}"));
        let n = p.a.nrows();
        let reference = DMatrix::from_fn(n, n, |i, j| reference[i][j]);
        let ours = solution.relative_residual;
        let theirs = relative_residual(&p.a, &g, &p.q, &reference);
        let difference = (&solution.x - &reference).norm() / reference.norm();
        println!(
            "{name}: relative residual {ours:.1e} (SciPy {theirs:.1e}), |X - X_scipy| / |X_scipy| = {difference:.1e}"
        );
        assert!(ours < 1e-10, "{name}: residual {ours:e}");
        assert!(difference < 1e-7, "{name}: differs from SciPy by {difference:e}");
        // Stabilising: A - G X has all eigenvalues in the left half-plane.
        let closed = &p.a - &g * &solution.x;
        let worst = closed.complex_eigenvalues().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
        assert!(worst < 0.0, "{name}: closed loop not stable ({worst})");
    }
}
