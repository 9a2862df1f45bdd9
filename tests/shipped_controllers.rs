//! The controllers the FMUs ship are the designs `mvms hinf` makes today, and each holds the
//! whole plant it was designed for (the frequency responses of the shipped and the recomputed
//! controller agree to rounding; the closed loops are stable).

use std::path::PathBuf;

use mvms::control::mplat::{MplatWeights, SensorModePlant};

/// The controller the HinfController FMU ships is the one `mvms hinf` designs with its
/// defaults today: the same frequency response to rounding.
#[test]
fn shipped_controller_is_the_default_design() {
    use mvms::control::hinf::HinfOptions;
    use mvms::control::mplat::design;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let shipped = mvms::io::controller::ControllerFile::read(&root.join("data/hinf_controller.json")).unwrap();
    let shipped = shipped.state_space_model().unwrap();
    let options = HinfOptions { suboptimality: 1.5, ..HinfOptions::default() };
    let today = design(&SensorModePlant::study(), &MplatWeights::default(), &options).unwrap().controller;
    for hz in [0.001, 0.01, 0.1, 0.48, 1.0, 10.0, 100.0, 1000.0] {
        let w = 2.0 * std::f64::consts::PI * hz;
        let (a, b) = (shipped.frequency_response(w).unwrap()[(0, 0)], today.frequency_response(w).unwrap()[(0, 0)]);
        assert!((a - b).norm() <= 1e-9 * b.norm(), "{hz} Hz: shipped {a} against today's {b}; run `target/release/mvms hinf --output data/hinf_controller.json`");
    }
}

/// The second controller the HinfController FMU ships (`design` = 2) is the one `mvms hinf
/// --plant condensed-cb --design-modes-below 200` designs today on the condensed plant that
/// MvmsCondensedCB carries, and it stabilises that whole plant, not only the modes it saw.
#[test]
fn shipped_condensed_controller_is_todays_design_and_holds_the_whole_plant() {
    use mvms::control::analysis::poles;
    use mvms::control::hinf::HinfOptions;
    use mvms::control::mplat::design;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let shipped =
        mvms::io::controller::ControllerFile::read(&root.join("data/hinf_controller_condensed_cb.json")).unwrap();
    let shipped = shipped.state_space_model().unwrap();
    let data = mvms::structure::plant_data::PlantData::read(&root.join("data/mvms_condensed_cb.plant")).unwrap();
    let truncated = SensorModePlant::from_structural(&data, "mplat", "actuator2", 0.05, Some(200.0)).unwrap();
    let whole = SensorModePlant::from_structural(&data, "mplat", "actuator2", 0.05, None).unwrap();
    assert!(truncated.system().states() < whole.system().states());
    let options = HinfOptions { suboptimality: 1.5, ..HinfOptions::default() };
    let weights = MplatWeights::default();
    let today = design(&truncated, &weights, &options).unwrap();
    for hz in [0.001, 0.01, 0.1, 0.48, 1.0, 10.0, 100.0, 1000.0] {
        let w = 2.0 * std::f64::consts::PI * hz;
        let (a, b) =
            (shipped.frequency_response(w).unwrap()[(0, 0)], today.controller.frequency_response(w).unwrap()[(0, 0)]);
        assert!((a - b).norm() <= 1e-9 * b.norm(), "{hz} Hz: shipped {a} against today's {b}; run `target/release/mvms hinf --plant condensed-cb --design-modes-below 200 --output data/hinf_controller_condensed_cb.json`");
    }
    let closed = today.disturbance_response(&whole, &weights).unwrap();
    let abscissa = poles(&closed).unwrap().iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
    assert!(abscissa < 0.0, "the controller leaves the whole condensed plant unstable: {abscissa}");
}

/// Issue 15: the design can keep every mode of the condensed plant. The (A4) check used to
/// refuse it: the Hamiltonian's slow eigenvalues (the interferometer's 1 mHz high-pass) fell
/// within 1e3 eps ||H|| of the imaginary axis; the Riccati solver now retries after balancing.
/// The closed loop on the whole plant must be stable and stay below gamma, and the gamma search
/// must agree with the controller it builds (docs/models.md 4.1: the filter's eigenvalues next to
/// the origin made it end at 27.7 against an achieved 8.7e-3); the delay margins of both designs
/// on the whole plant are printed for comparison.
#[test]
fn a_design_on_every_mode_of_the_condensed_plant_holds_the_whole_plant() {
    use mvms::control::analysis::{hinf_norm, loop_margins, poles};
    use mvms::control::hinf::HinfOptions;
    use mvms::control::mplat::design;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let data = mvms::structure::plant_data::PlantData::read(&root.join("data/mvms_condensed_cb.plant")).unwrap();
    let whole = SensorModePlant::from_structural(&data, "mplat", "actuator2", 0.05, None).unwrap();
    let truncated = SensorModePlant::from_structural(&data, "mplat", "actuator2", 0.05, Some(200.0)).unwrap();
    let options = HinfOptions { suboptimality: 1.5, ..HinfOptions::default() };
    let weights = MplatWeights::default();
    let full = design(&whole, &weights, &options).unwrap();
    let closed = full.disturbance_response(&whole, &weights).unwrap();
    let abscissa = poles(&closed).unwrap().iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
    assert!(abscissa < 0.0, "the full design leaves the whole plant unstable: {abscissa}");
    let (norm, _) = hinf_norm(&full.synthesis.closed_loop, 1e-6).unwrap();
    let gamma = full.synthesis.gamma;
    assert!(norm <= gamma * 1.001, "closed-loop norm {norm} above gamma {gamma}");
    // The search must agree with the controller it builds: no gamma refused that the
    // controller beats, and an optimum no higher than what the controller achieves (before
    // the regularisation of docs/models.md 4.1 it was 27.7 against a norm of 8.7e-3).
    assert!(full.synthesis.refused_on_rounding().is_empty(), "{:?}", full.synthesis.trace);
    // (The optimum is the top of the bisection's last bracket, so it may sit above the
    // achieved norm by the tolerance.)
    let bound = norm * (1.0 + 2.0 * options.tolerance);
    assert!(
        full.synthesis.gamma_optimal <= bound,
        "optimum {} above the achieved {norm}",
        full.synthesis.gamma_optimal
    );
    assert_eq!(full.regularised, Some(mvms::control::mplat::REGULARISED_ZERO));
    let delay = |controller: &mvms::control::mplat::MplatDesign| {
        loop_margins(&controller.loop_gain(&whole, &weights).unwrap(), 1e-4, 1e5).unwrap().delay_margin
    };
    let short = design(&truncated, &weights, &options).unwrap();
    // Keeping the modes above 200 Hz costs little performance: the achieved norms agree to 10 %.
    let (short_norm, _) = hinf_norm(&short.synthesis.closed_loop, 1e-6).unwrap();
    assert!(norm <= 1.1 * short_norm, "{norm} against {short_norm}");
    println!(
        "on the whole plant: the design on every mode has closed-loop norm {norm:.4e} (gamma {gamma:.4e}, optimum {:.4e}) and delay margin {:?} s; the design on the modes below 200 Hz (not regularised: {}) {:?} s",
        full.synthesis.gamma_optimal,
        delay(&full),
        short.regularised.is_none(),
        delay(&short)
    );
    assert!(short.regularised.is_none(), "the truncated design's search was consistent, so it keeps its bits");
}
