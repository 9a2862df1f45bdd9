//! `mvms reference-plants` and `mvms export-plant`: the plant data the structural FMUs carry,
//! from the reference model or from a user's matrices.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use mvms::structure::reference::{ReferenceModel, ReferenceOptions};
use mvms::structure::reference_plant::{condensed_plant, craig_bampton_plant};

#[derive(Args)]
pub struct ReferencePlantsArgs {
    /// Cells per plate side of the reference model (8: 2,163 DoFs).
    #[arg(long, default_value_t = 8)]
    cells: usize,
    /// Fixed-interface modes of the Craig-Bampton plant up to this frequency, Hz.
    #[arg(long, default_value_t = 500.0)]
    cut_off: f64,
    /// Directory to write mvms_cb.plant and mvms_condensed_cb.plant (the project's data/).
    #[arg(long)]
    output: PathBuf,
}

pub fn reference_plants(args: &ReferencePlantsArgs) -> Result<(), String> {
    let begin = Instant::now();
    let reference = ReferenceModel::build(&ReferenceOptions { cells: args.cells, ..ReferenceOptions::default() }).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    for (file, data) in [
        ("mvms_cb.plant", craig_bampton_plant(&reference, args.cut_off)),
        ("mvms_condensed_cb.plant", condensed_plant(&reference)),
    ] {
        let data = data.map_err(|e| e.to_string())?;
        let path = args.output.join(file);
        data.write(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("{}: {} DoFs, {} ports; {}", path.display(), data.dofs(), data.ports.len(), data.description);
    }
    println!("built in {:.1} s", begin.elapsed().as_secs_f64());
    Ok(())
}
