//! The `mvms` command line.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "mvms", version, about = "MVMS FMUs: list, describe, estimate transmissibilities, design the MPLAT controller")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The FMUs this build exports.
    List,
    /// Print a model's modelDescription.xml.
    Describe { model: String },
    /// Estimate a frequency response from two columns of a CSV file as MATLAB's tfestimate
    /// does (Hann window, 50 % overlap, H1 = Pxy/Pxx); prints CSV: frequency [Hz], real,
    /// imaginary, magnitude [dB], phase [deg], coherence.
    Tfestimate {
        /// CSV file with a header line naming the columns.
        file: PathBuf,
        /// Column of the input (e.g. the ground acceleration).
        input: String,
        /// Column of the output (e.g. the platform acceleration).
        output: String,
        /// Sampling frequency of the rows, Hz.
        #[arg(long, default_value_t = mvms::estimate::STUDY_SAMPLING_FREQUENCY)]
        fs: f64,
        /// Segment length, samples.
        #[arg(long, default_value_t = mvms::estimate::STUDY_SEGMENT)]
        segment: usize,
    },
    /// Design the MPLAT controller by H-infinity synthesis (mvms.md 4) on the built-in 2DoF
    /// plant or a plant file, print gamma, the closed-loop poles and the margins, and write the
    /// controller in the HinfController format, as an FMU, and as PNG plots.
    Hinf(hinf_command::HinfArgs),
}

#[path = "mvms/hinf_command.rs"]
mod hinf_command;

fn read_columns(file: &PathBuf, names: [&str; 2]) -> Result<[Vec<f64>; 2], String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or_else(|| format!("{}: empty file", file.display()))?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let index = |name: &str| {
        columns
            .iter()
            .position(|c| *c == name)
            .ok_or_else(|| format!("{}: no column \"{name}\" (columns: {})", file.display(), columns.join(", ")))
    };
    let wanted = [index(names[0])?, index(names[1])?];
    let mut data = [Vec::new(), Vec::new()];
    for (number, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        for (slot, &column) in data.iter_mut().zip(&wanted) {
            let field = fields
                .get(column)
                .ok_or_else(|| format!("{}: line {}: too few fields", file.display(), number + 1))?;
            slot.push(field.parse().map_err(|_| format!("{}: line {}: \"{field}\" is not a number", file.display(), number + 1))?);
        }
    }
    Ok(data)
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::List => {
            for spec in mvms::model::registry() {
                println!("{:<24} {}", spec.identifier, spec.description);
            }
        }
        Command::Describe { model } => {
            let spec = mvms::model::find_by_identifier(&model).ok_or_else(|| format!("no model named {model}; `mvms list` shows them"))?;
            print!("{}", mvms::describe::model_description(spec).map_err(|e| e.to_string())?);
        }
        Command::Tfestimate { file, input, output, fs, segment } => {
            let [x, y] = read_columns(&file, [&input, &output])?;
            let estimate = mvms::estimate::tfestimate(&x, &y, fs, segment).map_err(|e| e.to_string())?;
            println!("frequency,real,imaginary,magnitude_db,phase_deg,coherence");
            for ((f, h), c) in estimate.frequency.iter().zip(&estimate.response).zip(&estimate.coherence) {
                println!("{f},{},{},{},{},{c}", h.re, h.im, 20.0 * h.norm().log10(), h.arg().to_degrees());
            }
        }
        Command::Hinf(args) => hinf_command::run(args)?,
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("mvms: {message}");
            ExitCode::FAILURE
        }
    }
}
