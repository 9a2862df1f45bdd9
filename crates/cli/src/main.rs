//! The `mvms` command line.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "mvms",
    version,
    about = "MVMS FMUs: list, describe, estimate transmissibilities, design the MPLAT controller, build and reduce structural models"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The FMUs this build exports.
    List,
    /// Print a model's modelDescription.xml.
    Describe {
        model: String,
        /// The FMI version of the description: 2 (the default) or 3.
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(2..=3))]
        fmi: u8,
    },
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
        #[arg(long, default_value_t = mvms_signal::estimate::STUDY_SAMPLING_FREQUENCY)]
        fs: f64,
        /// Segment length, samples.
        #[arg(long, default_value_t = mvms_signal::estimate::STUDY_SEGMENT)]
        segment: usize,
    },
    /// Design the MPLAT controller by H-infinity synthesis (docs/models.md 4) on the built-in 2DoF
    /// plant or a plant file, print gamma, the closed-loop poles and the margins, and write the
    /// controller in the HinfController format, as an FMU, and as PNG plots.
    Hinf(hinf_command::HinfArgs),
    /// Read a matrix from a Matrix Market (.mtx, .mm), MATLAB MAT v5 (.mat), Nastran OP4 (.op4) or
    /// DMIG (.pch, .bdf, .dat, .blk) file and write it
    /// as Matrix Market (coordinate, 17 significant digits), to check what the readers see.
    Convert {
        /// The input file.
        input: PathBuf,
        /// The Matrix Market file to write.
        output: PathBuf,
        /// The variable (MAT) or matrix name (OP4) to take, when the file holds more than one.
        #[arg(long)]
        variable: Option<String>,
    },
    /// Write the project's reference MVMS finite-element model (K, M, influence vectors, the
    /// MVMS interface set, the DoF table) at a chosen mesh density.
    Reference(structure_command::ReferenceArgs),
    /// Craig-Bampton reduction of a user's K and M onto a list of interface DoFs, writing
    /// M_CB and K_CB [2.9-2.10] as Matrix Market.
    Reduce(structure_command::ReduceArgs),
    /// The modal table of a model: frequencies and, with influence vectors, the effective masses
    /// T1..R3 [2.38-2.42].
    Modes(structure_command::ModesArgs),
    /// Write the plant data of the MvmsCB and MvmsCondensedCB FMUs (the project's data/) from
    /// the reference model: its Craig-Bampton model with ports, and the 14-DoF condensed model.
    ReferencePlants(plant_command::ReferencePlantsArgs),
    /// Build an MvmsCB plant FMU from a user's Craig-Bampton (or, with --cut-off, full) mass,
    /// stiffness and optional damping matrices and a DOF map (TOML).
    ExportPlant(plant_command::ExportPlantArgs),
    /// Run an SSP system of FMI 2.0 or 3.0 Co-Simulation FMUs (an .ssp, or an .ssd beside its .fmu
    /// files) with a fixed-step Jacobi master in libcosim's order, and write the recorded
    /// variables as CSV (docs/simulate.md).
    Simulate(simulate_command::SimulateArgs),
    /// Virtual-testing campaigns: one system over factors, each case measured and judged
    /// against requirements, results in a SQLite database that a rerun resumes
    /// (docs/campaigns.md).
    #[command(subcommand)]
    Campaign(campaign_command::CampaignCommand),
    /// Compute again every committed file that the project's code generates (the plants and
    /// geometry in data/, the controller designs, the six-DoF SSDs); with --check, write nothing
    /// and fail naming each that is stale (docs/regenerate.md).
    Regenerate(regenerate::RegenerateArgs),
    /// The distribution's archives: put other platforms' binaries into this build's FMUs and
    /// systems (package), or join the builds of one FMU made on several platforms (merge).
    #[command(subcommand)]
    Dist(dist_command::DistCommand),
}

mod campaign_command;
mod dist_command;
mod hinf_command;
mod plant_command;
mod regenerate;
mod repackage;
mod simulate_command;
mod structure_command;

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
            let field =
                fields.get(column).ok_or_else(|| format!("{}: line {}: too few fields", file.display(), number + 1))?;
            slot.push(
                field
                    .parse()
                    .map_err(|_| format!("{}: line {}: \"{field}\" is not a number", file.display(), number + 1))?,
            );
        }
    }
    Ok(data)
}

/// A matrix from any file the readers take (`mvms::io::matrix_file`).
fn read_matrix(path: &std::path::Path, variable: Option<&str>) -> Result<mvms::io::matrix::Triplets, String> {
    mvms::io::matrix_file::read_matrix(path, variable).map_err(|e| e.to_string())
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::List => {
            for spec in mvms::models::catalogue() {
                println!("{:<24} {}", spec.identifier, spec.description);
            }
        }
        Command::Describe { model, fmi } => {
            let spec = mvms::models::find_by_identifier(&model)
                .ok_or_else(|| format!("no model named {model}; `mvms list` shows them"))?;
            let description = if fmi == 3 {
                mvms::fmi3::describe::model_description(spec)
            } else {
                mvms::fmi2::describe::model_description(spec)
            };
            print!("{}", description.map_err(|e| e.to_string())?);
        }
        Command::Tfestimate { file, input, output, fs, segment } => {
            let [x, y] = read_columns(&file, [&input, &output])?;
            let estimate = mvms_signal::estimate::tfestimate(&x, &y, fs, segment).map_err(|e| e.to_string())?;
            println!("frequency,real,imaginary,magnitude_db,phase_deg,coherence");
            for ((f, h), c) in estimate.frequency.iter().zip(&estimate.response).zip(&estimate.coherence) {
                println!("{f},{},{},{},{},{c}", h.re, h.im, 20.0 * h.norm().log10(), h.arg().to_degrees());
            }
        }
        Command::Hinf(args) => hinf_command::run(args)?,
        Command::Reference(args) => structure_command::reference(args)?,
        Command::Reduce(args) => structure_command::reduce(args)?,
        Command::Modes(args) => structure_command::modes(args)?,
        Command::ReferencePlants(args) => plant_command::reference_plants(&args)?,
        Command::ExportPlant(args) => plant_command::export_plant(&args)?,
        Command::Simulate(args) => simulate_command::run(args)?,
        Command::Campaign(command) => campaign_command::run(command)?,
        Command::Regenerate(args) => regenerate::run(&args)?,
        Command::Dist(command) => dist_command::run(command)?,
        Command::Convert { input, output, variable } => {
            let matrix = read_matrix(&input, variable.as_deref())?;
            mvms_files::write_atomically(&output, mvms::io::matrix_market::to_text(&matrix).as_bytes())
                .map_err(|e| format!("{}: {e}", output.display()))?;
            println!(
                "{}: {} x {} with {} stored entries",
                input.display(),
                matrix.rows,
                matrix.cols,
                matrix.entries.len()
            );
        }
    }
    Ok(())
}

/// On SIGINT or SIGTERM, the run's unpacked FMUs and half-written outputs go before the
/// process exits (130, as a shell reports an interrupted command); a database transaction
/// under way is rolled back by SQLite's log. Folders that a killed run left behind are removed
/// by the next run that unpacks FMUs (docs/simulate.md, "Unpacked FMUs").
fn handle_signals() {
    let installed = ctrlc::set_handler(|| {
        mvms_cosim::scratch::remove_everything();
        eprintln!("mvms: interrupted; the run's temporary files were removed");
        std::process::exit(130);
    });
    if let Err(e) = installed {
        eprintln!("mvms: warning: cannot handle signals ({e}); an interrupted run may leave temporary files");
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if matches!(cli.command, Command::Simulate(_) | Command::Campaign(_)) {
        handle_signals();
        mvms_cosim::scratch::sweep_abandoned();
    }
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("mvms: {message}");
            ExitCode::FAILURE
        }
    }
}
