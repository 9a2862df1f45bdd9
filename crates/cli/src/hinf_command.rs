//! `mvms hinf`: the MPLAT controller design of docs/models.md 4 from the command line.

use std::path::{Path, PathBuf};
use std::time::Instant;

use mvms::control::analysis::{loop_margins, poles};
use mvms::control::hinf::HinfOptions;
use mvms::control::mplat::{design, MplatDesign, MplatWeights, SensorModePlant};
use mvms::io::controller::{ControllerFile, StateSpaceMatrices};
use mvms::io::plant::PlantFile;
use mvms::lti::StateSpace;
use mvms::structure::equivalent::{Damping, EquivalentModel};
use mvms::structure::plant_data::PlantData;
use mvms_plot::{FrequencyPlot, Series};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

#[derive(clap::Args)]
pub struct HinfArgs {
    /// The built-in plant to design for: the 2DoF equivalent (`2dof`, docs/models.md 2.5) or the
    /// condensed Craig-Bampton model that MvmsCondensedCB carries (`condensed-cb`, docs/models.md 2.8,
    /// ground held, modal damping --xi on every mode).
    #[arg(long, default_value = "2dof", value_parser = ["2dof", "condensed-cb"])]
    plant: String,
    /// condensed-cb: design on the modes below this frequency, Hz (modal truncation); the
    /// closed loop is then checked on the whole plant.
    #[arg(long)]
    design_modes_below: Option<f64>,
    /// A plant file (format mvms-lti-plant, see the README) with inputs f_iut and f_c2 and
    /// output d_mplat; without it, the built-in 2DoF equivalent model (docs/models.md 2.5).
    #[arg(long)]
    plant_file: Option<PathBuf>,
    /// Built-in plant: VIBISIO mass, kg.
    #[arg(long, default_value_t = 202.5)]
    m1: f64,
    /// Built-in plant: MPLAT mass, kg.
    #[arg(long, default_value_t = 67.1)]
    m2: f64,
    /// Built-in plant: VIBISIO isolator stiffness, N/m.
    #[arg(long, default_value_t = 2500.0)]
    k1: f64,
    /// Built-in plant: MPLAT isolator stiffness, N/m.
    #[arg(long, default_value_t = 1499.0)]
    k2: f64,
    /// Built-in plant: Rayleigh damping ratio xi at f_m and f_n (the control-design values).
    #[arg(long, default_value_t = 0.05)]
    xi: f64,
    #[arg(long, default_value_t = 0.4)]
    f_m: f64,
    #[arg(long, default_value_t = 0.9)]
    f_n: f64,
    /// Gain of Target(s) = g (s + c)(s + d)/(s + e) [3.72], m/N.
    #[arg(long, default_value_t = MplatWeights::default().target_gain)]
    target_gain: f64,
    /// Corners c, d, e of Target, Hz [3.73].
    #[arg(long, default_value_t = MplatWeights::default().target_c_hz)]
    target_c: f64,
    #[arg(long, default_value_t = MplatWeights::default().target_d_hz)]
    target_d: f64,
    #[arg(long, default_value_t = MplatWeights::default().target_e_hz)]
    target_e: f64,
    /// Lower end of the weighted band, Hz.
    #[arg(long, default_value_t = MplatWeights::default().band_low_hz)]
    band_low: f64,
    /// Control-effort weight, N/N.
    #[arg(long, default_value_t = MplatWeights::default().effort_weight)]
    effort_weight: f64,
    /// Sensor noise the design expects, m.
    #[arg(long, default_value_t = MplatWeights::default().noise_weight)]
    noise_weight: f64,
    /// IUT force the design expects, N.
    #[arg(long, default_value_t = MplatWeights::default().disturbance_scale)]
    disturbance: f64,
    /// Interferometer high-pass corner, Hz [3.74].
    #[arg(long, default_value_t = MplatWeights::default().high_pass_hz)]
    high_pass: f64,
    /// Relative tolerance of the gamma bisection.
    #[arg(long, default_value_t = 1e-6)]
    tolerance: f64,
    /// The controller is built for gamma_optimal times this (>= 1).
    #[arg(long, default_value_t = DEFAULT_SUBOPTIMALITY)]
    suboptimality: f64,
    /// Write the controller here (HinfController format).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Package the controller as an FMU here: HinfController.fmu with the new controller file.
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// The HinfController.fmu to repackage (default: fmu/HinfController.fmu of this build).
    #[arg(long)]
    template: Option<PathBuf>,
    /// Write closed_loop_singular_values.png and weighted_sensitivity.png into this folder.
    #[arg(long)]
    plots: Option<PathBuf>,
}

/// The MPLAT optimum is pinned where f_c cannot move d (a lightly damped zero of the control
/// path near 0.48 Hz); just above it the central controller puts poles at that frequency with
/// vanishing damping. Half as much again gives a well-damped controller with the same
/// performance elsewhere.
pub const DEFAULT_SUBOPTIMALITY: f64 = 1.5;

/// The plant file MvmsCondensedCB carries, as this build has it.
pub fn shipped_condensed_plant() -> Result<PlantData, String> {
    let bytes = include_bytes!("../../../data/mvms_condensed_cb.plant");
    PlantData::from_bytes(bytes).map_err(|e| format!("data/mvms_condensed_cb.plant (built in): {e}"))
}

fn plant(args: &HinfArgs, condensed: &PlantData) -> Result<(SensorModePlant, String), String> {
    match &args.plant_file {
        Some(path) => {
            let file = PlantFile::read(path)?;
            let system =
                file.select(&["f_iut", "f_c2"], &["d_mplat"]).map_err(|e| format!("{}: {e}", path.display()))?;
            let plant = SensorModePlant::new(system).map_err(|e| e.to_string())?;
            Ok((plant, format!("plant file {}", path.display())))
        }
        None if args.plant == "condensed-cb" => {
            let data = condensed;
            let plant = SensorModePlant::from_structural(data, "mplat", "actuator2", args.xi, args.design_modes_below)
                .map_err(|e| e.to_string())?;
            let kept = args.design_modes_below.map(|f| format!(", the modes below {f} Hz")).unwrap_or_default();
            Ok((
                plant,
                format!("MvmsCondensedCB in sensor mode ({}), modal damping xi {}{kept}", data.description, args.xi),
            ))
        }
        None => {
            let model = EquivalentModel {
                m1: args.m1,
                m2: args.m2,
                k1: args.k1,
                k2: args.k2,
                damping: Damping::rayleigh_from_ratio(args.xi, args.f_m, args.f_n),
                ..EquivalentModel::study()
            };
            let plant = SensorModePlant::from_equivalent(&model).map_err(|e| e.to_string())?;
            let text = format!(
                "Mvms2Dof in sensor mode: m1 {} kg, m2 {} kg, k1 {} N/m, k2 {} N/m, Rayleigh xi {} at {} and {} Hz",
                args.m1, args.m2, args.k1, args.k2, args.xi, args.f_m, args.f_n
            );
            Ok((plant, text))
        }
    }
}

fn weights(args: &HinfArgs) -> MplatWeights {
    MplatWeights {
        target_gain: args.target_gain,
        target_c_hz: args.target_c,
        target_d_hz: args.target_d,
        target_e_hz: args.target_e,
        effort_weight: args.effort_weight,
        noise_weight: args.noise_weight,
        disturbance_scale: args.disturbance,
        high_pass_hz: args.high_pass,
        band_low_hz: args.band_low,
    }
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

fn controller_file(k: &StateSpace, description: String) -> ControllerFile {
    ControllerFile {
        format: mvms::io::controller::FORMAT.into(),
        version: mvms::io::controller::VERSION,
        description,
        state_space: Some(StateSpaceMatrices { A: rows(k.a()), B: rows(k.b()), C: rows(k.c()), D: rows(k.d()) }),
        transfer_function: None,
    }
}

fn gain(system: &StateSpace, row: usize, column: usize, hz: f64) -> Result<nalgebra::Complex<f64>, String> {
    Ok(system.frequency_response(TWO_PI * hz).map_err(|e| e.to_string())?[(row, column)])
}

fn log_frequencies(low: f64, high: f64, count: usize) -> Vec<f64> {
    (0..count).map(|i| low * (high / low).powf(i as f64 / (count - 1) as f64)).collect()
}

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

/// The band, around 0.03 Hz, where |f_c / f_iut| stays within `tolerance_db` of 0 dB and the
/// phase within 10 degrees of 180: where the measured-force principle holds.
fn force_band(response: &StateSpace, tolerance_db: f64) -> Result<Option<(f64, f64)>, String> {
    let frequencies = log_frequencies(1e-3, 1e3, 3001);
    let ok = |f: f64| -> Result<bool, String> {
        let r = gain(response, 1, 0, f)?;
        Ok(db(r.norm()).abs() <= tolerance_db && (r.arg().to_degrees().abs() - 180.0).abs() <= 10.0)
    };
    let start = frequencies.iter().position(|&f| f >= 0.03).unwrap_or(0);
    if !ok(frequencies[start])? {
        return Ok(None);
    }
    let (mut low, mut high) = (start, start);
    while low > 0 && ok(frequencies[low - 1])? {
        low -= 1;
    }
    while high + 1 < frequencies.len() && ok(frequencies[high + 1])? {
        high += 1;
    }
    Ok(Some((frequencies[low], frequencies[high])))
}

fn report(plant: &SensorModePlant, weights: &MplatWeights, result: &MplatDesign) -> Result<(), String> {
    let synthesis = &result.synthesis;
    println!(
        "gamma: optimum {:.6e}, controller built for {:.6e} ({} values of gamma tried)",
        synthesis.gamma_optimal,
        synthesis.gamma,
        synthesis.trace.len()
    );
    if let Some(zero) = result.regularised {
        println!(
            "the first search refused gammas that its own controller beats (the filter Riccati equation's eigenvalues next to the origin, from the interferometer's blindness at DC, within rounding of the imaginary axis); designed again with the interferometer's zero at -{zero:e} h instead of 0, and checked on the true plant (docs/models.md 4.1)"
        );
    }
    let (norm, peak) = mvms::control::analysis::hinf_norm(&synthesis.closed_loop, 1e-9)?;
    println!(
        "closed-loop H-infinity norm {norm:.6e} at {:.4} Hz (below gamma: {})",
        peak / TWO_PI,
        norm <= synthesis.gamma
    );
    let show = |list: Vec<nalgebra::Complex<f64>>| {
        list.iter().map(|p| format!("{:.4e}{:+.4e}i", p.re, p.im)).collect::<Vec<_>>().join(", ")
    };
    println!("closed-loop poles (rad/s): {}", show(poles(&synthesis.closed_loop)?));
    println!("controller: {} states; poles (rad/s): {}", result.controller.states(), show(poles(&result.controller)?));
    performance(plant, weights, result)
}

/// Margins, disturbance reduction and the measured-force band of the controller on `plant`.
fn performance(plant: &SensorModePlant, weights: &MplatWeights, result: &MplatDesign) -> Result<(), String> {
    let loop_gain = result.loop_gain(plant, weights).map_err(|e| e.to_string())?;
    let margins = loop_margins(&loop_gain, 1e-4, 1e5)?;
    if let Some((pm, w)) = margins.phase_margin {
        println!("phase margin {pm:.1} deg at {:.2} Hz", w / TWO_PI);
    }
    if let Some((g, w)) = margins.gain_margin_up {
        println!("gain margin {:.1} dB (gain may grow x{g:.2}) at {:.1} Hz", db(g), w / TWO_PI);
    }
    if let Some((g, w)) = margins.gain_margin_down {
        println!("lower gain margin {:.1} dB (gain may shrink x{g:.3}) at {:.2} Hz", db(g), w / TWO_PI);
    }
    if let Some(delay) = margins.delay_margin {
        println!("delay margin {:.3e} s ({:.0} steps of 1e-4 s)", delay, delay / 1e-4);
    }
    let closed = result.disturbance_response(plant, weights).map_err(|e| e.to_string())?;
    let open = plant.channel(0);
    println!("frequency [Hz]  |d/f_iut| open [m/N]  closed [m/N]  reduction  f_c/f_iut [dB]  phase [deg]");
    for f in [0.01, 0.03, 0.1, 0.3, 0.45, 0.93, 3.0, 10.0, 30.0, 100.0] {
        let (o, c, r) = (gain(&open, 0, 0, f)?.norm(), gain(&closed, 0, 0, f)?.norm(), gain(&closed, 1, 0, f)?);
        println!(
            "{f:>14}  {o:>20.3e}  {c:>12.3e}  {:>9.1}  {:>14.2}  {:>11.1}",
            o / c,
            db(r.norm()),
            r.arg().to_degrees()
        );
    }
    match force_band(&closed, 1.0)? {
        Some((low, high)) => {
            println!("measured-force principle |f_c/f_iut| within 1 dB of -1: {low:.4} to {high:.4} Hz")
        }
        None => println!("measured-force principle: |f_c/f_iut| is not within 1 dB of -1 at 0.03 Hz"),
    }
    Ok(())
}

fn plots(folder: &Path, plant: &SensorModePlant, weights: &MplatWeights, result: &MplatDesign) -> Result<(), String> {
    std::fs::create_dir_all(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let frequencies = log_frequencies(1e-3, 1e3, 1200);
    let closed_loop = &result.synthesis.closed_loop;
    let mut sigma: Vec<Vec<(f64, f64)>> = vec![Vec::new(); closed_loop.outputs().min(closed_loop.inputs())];
    for &f in &frequencies {
        let values = mvms::control::analysis::singular_values(closed_loop, TWO_PI * f)?;
        for (k, s) in values.iter().enumerate() {
            sigma[k].push((f, db(*s)));
        }
    }
    let colors = [[0, 90, 180], [220, 110, 0], [0, 150, 70]];
    let mut series: Vec<Series> = sigma
        .into_iter()
        .enumerate()
        .map(|(k, points)| Series {
            label: format!("singular value {}", k + 1),
            points,
            color: colors[k % 3],
            dashed: false,
        })
        .collect();
    let gamma = result.synthesis.gamma;
    series.push(Series {
        label: format!("gamma = {gamma:.4e}"),
        points: frequencies.iter().map(|&f| (f, db(gamma))).collect(),
        color: [200, 0, 0],
        dashed: true,
    });
    FrequencyPlot {
        title: "Closed loop w -> z (weighted): singular values against gamma".into(),
        y_label: "dB".into(),
        series,
    }
    .write_png(&folder.join("closed_loop_singular_values.png"))
    .map_err(|e| e.to_string())?;

    let closed = result.disturbance_response(plant, weights).map_err(|e| e.to_string())?;
    let open = plant.channel(0);
    let weight = weights.performance_weight().to_state_space().map_err(|e| e.to_string())?;
    let mut weighted = Vec::new();
    let mut compliance = Vec::new();
    let mut open_loop = Vec::new();
    let mut bound = Vec::new();
    for &f in &frequencies {
        let (c, o, w) = (gain(&closed, 0, 0, f)?.norm(), gain(&open, 0, 0, f)?.norm(), gain(&weight, 0, 0, f)?.norm());
        weighted.push((f, db(w * c * weights.disturbance_scale)));
        compliance.push((f, db(c)));
        open_loop.push((f, db(o)));
        bound.push((f, db(gamma / (w * weights.disturbance_scale))));
    }
    let series = vec![
        Series { label: "W_d d/f_iut, closed loop".into(), points: weighted, color: [0, 90, 180], dashed: false },
        Series { label: "d/f_iut closed loop [m/N]".into(), points: compliance, color: [0, 150, 70], dashed: false },
        Series { label: "d/f_iut open loop [m/N]".into(), points: open_loop, color: [120, 120, 120], dashed: false },
        Series {
            label: "gamma / W_d (what the design allows)".into(),
            points: bound,
            color: [200, 0, 0],
            dashed: true,
        },
    ];
    FrequencyPlot {
        title: "Weighted sensitivity of the MPLAT displacement to the IUT force".into(),
        y_label: "dB".into(),
        series,
    }
    .write_png(&folder.join("weighted_sensitivity.png"))
    .map_err(|e| e.to_string())
}

/// A design and the controller file that holds it.
pub struct Designed {
    plant: SensorModePlant,
    weights: MplatWeights,
    result: MplatDesign,
    /// The controller file's text (HinfController format), as `--output` writes it.
    pub json: String,
}

/// Designs the controller `args` ask for, on `condensed` where they name the condensed plant;
/// with `report`, prints the plant, the weights and the design's figures. Refuses a design on
/// part of the condensed plant that does not stabilise all of it.
pub fn design_controller(args: &HinfArgs, condensed: &PlantData, report: bool) -> Result<Designed, String> {
    let (plant, plant_text) = plant(args, condensed)?;
    let weights = weights(args);
    let options =
        HinfOptions { tolerance: args.tolerance, suboptimality: args.suboptimality, ..HinfOptions::default() };
    if report {
        println!("plant: {plant_text}");
        println!(
            "weights: Target gain {:e} m/N, c {} Hz, d {} Hz, e {} Hz, band from {} Hz; control effort {:e} N/N; sensor noise {:e} m; IUT force {} N; interferometer high-pass {} Hz",
            weights.target_gain, weights.target_c_hz, weights.target_d_hz, weights.target_e_hz, weights.band_low_hz,
            weights.effort_weight, weights.noise_weight, weights.disturbance_scale, weights.high_pass_hz
        );
    }
    let started = Instant::now();
    let result = design(&plant, &weights, &options).map_err(|e| e.to_string())?;
    if report {
        println!("synthesis took {:.1} ms", started.elapsed().as_secs_f64() * 1e3);
        self::report(&plant, &weights, &result)?;
    }
    if let (Some(f), None, "condensed-cb") = (args.design_modes_below, &args.plant_file, args.plant.as_str()) {
        check_whole_condensed_plant(args, condensed, &plant, &weights, &result, f, report)?;
    }
    let description = format!(
        "H-infinity MPLAT controller designed by `mvms hinf` ({}): {plant_text}. Weights: Target gain {:e} m/N with corners {}, {}, {} Hz and band from {} Hz, control effort {:e}, sensor noise {:e} m, IUT force {} N, interferometer high-pass {} Hz. gamma optimum {:.6e}, controller for {:.6e}. f_c = K(s) d_meas.",
        env!("CARGO_PKG_VERSION"), weights.target_gain, weights.target_c_hz, weights.target_d_hz, weights.target_e_hz,
        weights.band_low_hz, weights.effort_weight, weights.noise_weight, weights.disturbance_scale, weights.high_pass_hz,
        result.synthesis.gamma_optimal, result.synthesis.gamma
    );
    let json = controller_file(&result.controller, description).to_json() + "\n";
    Ok(Designed { plant, weights, result, json })
}

/// The design saw the modes below `below` Hz only: the controller must hold the whole plant.
fn check_whole_condensed_plant(
    args: &HinfArgs,
    condensed: &PlantData,
    plant: &SensorModePlant,
    weights: &MplatWeights,
    result: &MplatDesign,
    below: f64,
    report: bool,
) -> Result<(), String> {
    let whole =
        SensorModePlant::from_structural(condensed, "mplat", "actuator2", args.xi, None).map_err(|e| e.to_string())?;
    let closed = result.disturbance_response(&whole, weights).map_err(|e| e.to_string())?;
    let abscissa = poles(&closed)?.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
    if report {
        println!("on the whole condensed plant (all {} states, the design kept the modes below {below} Hz): closed loop {} (largest pole real part {abscissa:.3e} rad/s)", whole.system().states(), if abscissa < 0.0 { "stable" } else { "UNSTABLE" });
    }
    if abscissa >= 0.0 {
        return Err("the controller does not stabilise the whole plant: keep more modes in the design".into());
    }
    // A design that kept every mode was analysed on the whole plant already.
    if report && whole.system().states() != plant.system().states() {
        performance(&whole, weights, result)?;
    }
    Ok(())
}

pub fn run(args: HinfArgs) -> Result<(), String> {
    let designed = design_controller(&args, &shipped_condensed_plant()?, true)?;
    let json = &designed.json;
    if let Some(path) = &args.output {
        mvms_files::write_atomically(path, json.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("controller written to {}", path.display());
    }
    if let Some(path) = &args.fmu {
        let template =
            args.template.clone().unwrap_or_else(|| super::repackage::default_template("HinfController.fmu"));
        let resource = format!("resources/{}", mvms::models::hinf_controller::RESOURCE);
        super::repackage::repackage(&template, path, &[(resource.as_str(), json.as_bytes())])?;
        println!("FMU written to {} (from {})", path.display(), template.display());
    }
    if let Some(folder) = &args.plots {
        plots(folder, &designed.plant, &designed.weights, &designed.result)?;
        println!("plots written to {}", folder.display());
    }
    Ok(())
}
