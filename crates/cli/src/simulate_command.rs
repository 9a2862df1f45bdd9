//! `mvms simulate`: a thin layer over `mvms_cosim`.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::time::Instant;

use mvms_cosim::{Algorithm, CosimError, CsvWriter, History, Options, Setting, Simulation, System, VariablePath};

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The system: an .ssp (with SystemStructure.ssd and its FMUs) or an .ssd whose components
    /// name .fmu files relative to it.
    system: PathBuf,
    /// Stop time, s (default: the SSD's DefaultExperiment).
    #[arg(long)]
    stop: Option<f64>,
    /// Start time, s (default: the SSD's DefaultExperiment, else 0).
    #[arg(long)]
    start: Option<f64>,
    /// Communication step, s (default: the SSD's FixedStepAlgorithm annotation).
    #[arg(long)]
    step: Option<f64>,
    /// Component.variable=value, for a parameter or an unconnected input (repeatable); an
    /// Enumeration by item name or number, a Boolean as true/false/1/0.
    #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE")]
    set: Vec<String>,
    /// file.ssv with parameters named Component.variable, or Component=file.ssv with the
    /// component's own names: applied (repeatable, in order) after the SSD's own values and
    /// before --set.
    #[arg(long = "parameter-set", value_name = "[COMPONENT=]FILE.ssv")]
    parameter_set: Vec<String>,
    /// Component=path/Other.fmu: run another FMU in a component's place (repeatable); every
    /// connected variable must exist in it with the same causality and a compatible type.
    #[arg(long = "replace", value_name = "COMPONENT=FMU")]
    replace: Vec<String>,
    /// Component.variable to record (repeatable; default: every connected output).
    #[arg(long = "record", value_name = "COMPONENT.VARIABLE")]
    record: Vec<String>,
    /// Record every this many seconds (a whole number of steps; default: every step).
    #[arg(long)]
    record_interval: Option<f64>,
    /// Record, at each interval's end, the mean over the interval's communication points
    /// rather than the point itself: a boxcar anti-alias filter for a signal with content above
    /// half the record rate, such as an estimate that differentiates a sensor's noise.
    #[arg(long, requires = "record_interval")]
    record_mean: bool,
    /// The CSV to write: time, then one column per recorded variable.
    #[arg(long)]
    output: Option<PathBuf>,
    /// Only the FMUs' warnings and errors on standard error.
    #[arg(long)]
    quiet: bool,
    /// jacobi: libcosim's order (every FMU steps with the inputs of the last communication
    /// point); gauss-seidel: one after the other in the order of the connections' dependency
    /// graph, each with what its sources have just reached.
    #[arg(long, value_enum, default_value = "jacobi")]
    algorithm: AlgorithmArg,
    /// Threads that step the FMUs under jacobi (0: one per core); the results are the same
    /// bits whatever the number. gauss-seidel steps on one.
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum AlgorithmArg {
    Jacobi,
    GaussSeidel,
}

fn pairs(list: &[String], option: &str) -> Result<Vec<(String, PathBuf)>, String> {
    list.iter()
        .map(|text| match text.split_once('=') {
            Some((component, path)) if !component.is_empty() && !path.is_empty() => Ok((component.into(), path.into())),
            _ => Err(format!("{option} {text}: expected COMPONENT=PATH")),
        })
        .collect()
}

/// `file.ssv` (an existing file, whatever its name holds) or `Component=file.ssv`.
fn parameter_sets(list: &[String]) -> Result<Vec<(Option<String>, PathBuf)>, String> {
    list.iter()
        .map(|text| {
            if std::path::Path::new(text).is_file() {
                return Ok((None, PathBuf::from(text)));
            }
            match text.split_once('=') {
                Some((component, path)) if !component.is_empty() && !path.is_empty() => {
                    Ok((Some(component.into()), path.into()))
                }
                _ => Err(format!("--parameter-set {text}: no such file (nor COMPONENT=FILE.ssv)")),
            }
        })
        .collect()
}

pub fn run(args: SimulateArgs) -> Result<(), String> {
    let text = |e: CosimError| e.to_string();
    let system = System::read(&args.system).map_err(text)?;
    let mut options = Options {
        start: args.start,
        stop: args.stop,
        step: args.step,
        parameter_sets: parameter_sets(&args.parameter_set)?,
        settings: args.set.iter().map(|s| Setting::parse(s)).collect::<Result<_, _>>().map_err(text)?,
        replacements: pairs(&args.replace, "--replace")?,
        record: None,
        record_every: 1,
        record_mean: args.record_mean,
        quiet: args.quiet,
        algorithm: match args.algorithm {
            AlgorithmArg::Jacobi => Algorithm::Jacobi,
            AlgorithmArg::GaussSeidel => Algorithm::GaussSeidel,
        },
        threads: match args.threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        },
    };
    if !args.record.is_empty() {
        options.record =
            Some(args.record.iter().map(|r| VariablePath::parse(r)).collect::<Result<_, _>>().map_err(text)?);
    }
    let step = options.step.or(system.structure.step_size);
    if let (Some(interval), Some(step)) = (args.record_interval, step) {
        let every = interval / step;
        if !(every >= 0.5 && (every - every.round()).abs() < 1e-9 * every.max(1.0)) {
            return Err(format!("--record-interval {interval} s is not a whole number of steps of {step} s"));
        }
        options.record_every = every.round() as usize;
    }
    if let Some(output) = &args.output {
        let mut inputs = system.input_files();
        inputs.extend(options.parameter_sets.iter().map(|(_, p)| p.clone()));
        inputs.extend(options.replacements.iter().map(|(_, p)| p.clone()));
        mvms_cosim::refuse_overwriting(output, "--output", &inputs).map_err(text)?;
    }
    let mut simulation = Simulation::new(&system, &options).map_err(text)?;
    if options.algorithm == Algorithm::GaussSeidel {
        eprintln!("stepping order: {}", simulation.order().join(", "));
    }
    let (steps, stop) = (simulation.steps(), options.stop.or(system.structure.stop_time).unwrap_or(0.0));
    // A progress bar with the simulated time and the real-time factor, when someone watches.
    let bar = if std::io::stderr().is_terminal() { ProgressBar::new(steps) } else { ProgressBar::hidden() };
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {msg} (ETA {eta})") {
        bar.set_style(style);
    }
    let begin = Instant::now();
    let mut calls = 0u64;
    let mut progress = |time: f64| {
        calls += 1;
        // A message costs a formatted string: one per 4096 steps is plenty for the eye.
        if calls.is_multiple_of(4096) && !bar.is_hidden() {
            bar.set_position(calls);
            let factor = time / begin.elapsed().as_secs_f64();
            bar.set_message(format!("t = {time:.3} s of {stop} s, {factor:.0}x real time"));
        }
    };
    let outcome = match &args.output {
        Some(path) => {
            let mut csv = CsvWriter::create(path, &simulation.recorded_names).map_err(text)?;
            let outcome = simulation.run(&mut csv, &mut progress);
            // The CSV holds every communication point up to the last good one, also after a
            // failure.
            csv.finish().map_err(text)?;
            outcome
        }
        None => simulation.run(&mut History::default(), &mut progress),
    };
    bar.finish_and_clear();
    outcome.map_err(text)?;
    let wall = begin.elapsed().as_secs_f64();
    eprintln!(
        "{}: {steps} steps of {} s in {wall:.3} s ({:.0}x real time)",
        args.system.display(),
        simulation.step_size(),
        steps as f64 * simulation.step_size() / wall
    );
    Ok(())
}
