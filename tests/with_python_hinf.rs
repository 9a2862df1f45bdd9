//! H-infinity synthesis against python-control's hinfsyn (SLICOT SB10AD through slycot) on
//! random stable and unstable plants with valid rank conditions, and on the MPLAT problem.
//! python-control also forms each closed loop from our controller by itself and sweeps it.

mod common;

use std::path::PathBuf;
use std::process::Command;

use mvms::control::hinf::{synthesize, GeneralizedPlant, HinfOptions};
use mvms::control::mplat::{generalized_plant, MplatWeights, SensorModePlant};
use mvms::lti::StateSpace;
use nalgebra::DMatrix;

/// Twenty-four random problems of orders 2 to 20 with one to four disturbances, one or two
/// performance outputs beyond the controls, one or two controls and measurements; half of them stable, half
/// with unstable modes (up to real part 0.5); some with D11 and D22 nonzero.
fn random_problems() -> Vec<(String, GeneralizedPlant)> {
    let mut random = common::GaussianMatrices::new(6);
    let mut list = Vec::new();
    let orders = [2usize, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 20];
    for k in 0..24 {
        let n = orders[k % orders.len()];
        let (m2, p2) = (1 + k % 2, 1 + (k / 2) % 2);
        let m1 = p2 + k % 3;
        let p1 = m2 + 1 + (k / 3) % 2;
        let mut a = random.next(n, n) * (1.0 / (n as f64).sqrt());
        // Even problems stable (abscissa -0.2), odd ones with unstable modes up to +0.5.
        let target = if k % 2 == 0 { -0.2 } else { 0.5 };
        let abscissa = a.complex_eigenvalues().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
        for i in 0..n {
            a[(i, i)] -= abscissa - target;
        }
        let b = random.next(n, m1 + m2);
        let c = random.next(p1 + p2, n);
        let mut d = DMatrix::zeros(p1 + p2, m1 + m2);
        d.view_mut((0, m1), (p1, m2)).copy_from(&random.next(p1, m2));
        d.view_mut((p1, 0), (p2, m1)).copy_from(&random.next(p2, m1));
        if k % 4 == 1 {
            d.view_mut((0, 0), (p1, m1)).copy_from(&(random.next(p1, m1) * 0.3));
        }
        if k % 4 == 3 {
            d.view_mut((p1, m1), (p2, m2)).copy_from(&(random.next(p2, m2) * 0.5));
        }
        let unstable = a.complex_eigenvalues().iter().filter(|l| l.re > 0.0).count();
        let name = format!("random #{k}: order {n}, {unstable} unstable, w {m1} u {m2} z {p1} v {p2}");
        let system = StateSpace::new(a, b, c, d).unwrap();
        list.push((name, GeneralizedPlant::new(system, m2, p2).unwrap()));
    }
    list
}

fn rows(m: &DMatrix<f64>) -> serde_json::Value {
    serde_json::Value::from(
        (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<f64>>()).collect::<Vec<_>>(),
    )
}

fn system_json(s: &StateSpace) -> serde_json::Map<String, serde_json::Value> {
    let mut map = serde_json::Map::new();
    for (key, m) in [("A", s.a()), ("B", s.b()), ("C", s.c()), ("D", s.d())] {
        map.insert(key.into(), rows(m));
    }
    map
}

#[test]
#[ignore = "needs target/venv (python-control, slycot): tests/run.sh runs it"]
fn gamma_matches_slycot_and_the_closed_loop_stays_below_it() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let python = root.join("target/venv/bin/python");
    assert!(
        python.exists(),
        "run the README's test command once: it creates target/venv with python-control and slycot"
    );
    let mut problems = random_problems();
    let mplat = generalized_plant(&SensorModePlant::study(), &MplatWeights::default()).unwrap();
    // SB10AD works on the matrices as given; the balanced realisation is the same plant.
    problems.push(("MPLAT problem (docs/models.md 4) with the default weights".into(), mplat.balanced()));
    let mut payload = Vec::new();
    let mut designs = Vec::new();
    for (name, plant) in &problems {
        // The MPLAT problem is designed as the CLI does, 1.5 times above the optimum.
        let options = if name.starts_with("MPLAT") {
            HinfOptions { suboptimality: 1.5, ..HinfOptions::default() }
        } else {
            HinfOptions::default()
        };
        let design = synthesize(plant, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut entry = system_json(plant.system());
        entry.insert("controls".into(), plant.controls().into());
        entry.insert("measurements".into(), plant.measurements().into());
        entry.insert("ours".into(), serde_json::Value::Object(system_json(&design.controller)));
        payload.push(serde_json::Value::Object(entry));
        designs.push(design);
    }
    let dir = tempfile::tempdir().unwrap();
    let (input, output) = (dir.path().join("problems.json"), dir.path().join("answers.json"));
    std::fs::write(&input, serde_json::to_string(&payload).unwrap()).unwrap();
    if let Ok(keep) = std::env::var("MVMS_KEEP_PROBLEMS") {
        std::fs::copy(&input, keep).unwrap();
    }
    let status =
        Command::new(&python).arg(root.join("tests/peers/hinfsyn.py")).arg(&input).arg(&output).status().unwrap();
    assert!(status.success());
    let answers: Vec<serde_json::Value> = serde_json::from_str(&std::fs::read_to_string(&output).unwrap()).unwrap();
    let mut failures = Vec::new();
    for (((name, _), design), answer) in problems.iter().zip(&designs).zip(&answers) {
        let peak = answer["closed_loop_peak"].as_f64().unwrap();
        let abscissa = answer["closed_loop_abscissa"].as_f64().unwrap();
        let how = answer["slycot_how"].as_str().unwrap_or("?");
        let (Some(reported), Some(achieved)) = (answer["slycot_gamma"].as_f64(), answer["slycot_achieved"].as_f64())
        else {
            failures.push(format!("{name}: no answer from slycot ({how})"));
            continue;
        };
        let ours = design.gamma_optimal;
        // SB10AD's bisection keeps a gamma as long as its controller stabilises the plant; on
        // some problems that controller then misses the reported gamma. There the reference is
        // what its controller achieves, which no correct optimum may exceed.
        let genuine = achieved <= reported * 1.001;
        let reference = if genuine { reported } else { achieved };
        let relative = ours / reference - 1.0;
        println!(
            "{name}: gamma {ours:.6e}; slycot reports {reported:.6e}, its controller reaches {achieved:.6e} ({how}); \
             ours vs {}: {relative:+.2e}; our closed-loop peak {peak:.6e} = our gamma x {:.6}, poles up to {abscissa:.3e}",
            if genuine { "reported" } else { "reached" },
            peak / design.gamma,
        );
        let agrees = if genuine { relative.abs() <= 0.01 } else { relative <= 0.01 };
        if !agrees {
            failures.push(format!("{name}: gamma {ours:e} against slycot's {reference:e}"));
            for (gamma, verdict) in &design.trace {
                println!("    tried {gamma:.6e}: {}", verdict.as_deref().unwrap_or("feasible"));
            }
        }
        if abscissa >= 0.0 {
            failures.push(format!("{name}: closed loop unstable"));
        }
        if peak > design.gamma * 1.001 {
            failures.push(format!("{name}: closed-loop peak {peak:e} exceeds gamma {:e}", design.gamma));
        }
        // And the optimum is tight: at the optimum the closed loop does reach gamma.
        if design.gamma == design.gamma_optimal && peak < design.gamma * 0.97 {
            failures.push(format!(
                "{name}: closed-loop peak {peak:e} well below gamma {:e}: the search stopped early",
                design.gamma
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
