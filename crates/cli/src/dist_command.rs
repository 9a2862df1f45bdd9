//! `mvms dist`: the distribution's archives (`fmu_archive::dist`). `package` puts other
//! platforms' binaries into the FMUs and systems of this build; `merge` joins the builds of
//! one FMU (or one `.ssp`) made on several platforms.

use std::path::PathBuf;

use clap::Subcommand;
use fmu_archive::dist::{merge_files, package, Platform};

#[derive(Subcommand)]
pub enum DistCommand {
    /// Each <id>.fmu and <name>.ssp of --source with the binary of each PLATFORM=LIBRARY put in
    /// binaries/PLATFORM/ (the host build's replaced, another platform's added), written to
    /// --output; the FMI 3.0 FMUs of --source/fmi3 likewise into --output/fmi3 (the folders
    /// named by FMI 3.0's platform tuples); the headers of --source/include are copied beside
    /// them.
    Package {
        /// PLATFORM=LIBRARY, PLATFORM one of linux64, linux32, win64, win32, darwin64.
        #[arg(long = "library", required = true, value_name = "PLATFORM=LIBRARY")]
        libraries: Vec<String>,
        #[arg(long, default_value = "fmu")]
        source: PathBuf,
        #[arg(long, default_value = "dist")]
        output: PathBuf,
    },
    /// One FMU with the binaries/ folders of all the inputs, which must be builds of the same
    /// FMU (every file outside binaries/ the same, so the same GUID); .ssp files merge FMU by FMU.
    Merge {
        /// Two or more FMUs, or two or more .ssp files.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        #[arg(long)]
        output: PathBuf,
    },
}

/// `PLATFORM=LIBRARY`: the platform and the library's bytes.
fn library(pair: &str) -> Result<(Platform, Vec<u8>), String> {
    let (platform, path) = pair.split_once('=').filter(|(_, p)| !p.is_empty()).ok_or_else(|| {
        format!("--library {pair}: expected PLATFORM=LIBRARY, PLATFORM one of linux64, linux32, win64, win32, darwin64")
    })?;
    let platform: Platform = platform.parse().map_err(|e| format!("--library {pair}: {e}"))?;
    let bytes = std::fs::read(path).map_err(|e| format!("--library {pair}: {path}: {e}"))?;
    Ok((platform, bytes))
}

pub fn run(command: DistCommand) -> Result<(), String> {
    match command {
        DistCommand::Package { libraries, source, output } => {
            let libraries = libraries.iter().map(|pair| library(pair)).collect::<Result<Vec<_>, _>>()?;
            let packaged = package(&source, &output, &libraries).map_err(|e| e.to_string())?;
            let platforms: Vec<String> = libraries.iter().map(|(p, _)| format!("binaries/{}", p.folder())).collect();
            println!(
                "{} FMUs and {} systems, {} FMI 3.0 FMUs and {} systems, with {} in {}/ ({} headers)",
                packaged.fmus,
                packaged.systems,
                packaged.fmi3_fmus,
                packaged.fmi3_systems,
                platforms.join(", "),
                output.display(),
                packaged.headers
            );
        }
        DistCommand::Merge { inputs, output } => {
            merge_files(&inputs, &output).map_err(|e| e.to_string())?;
            println!("{}: merged from {} builds", output.display(), inputs.len());
        }
    }
    Ok(())
}
