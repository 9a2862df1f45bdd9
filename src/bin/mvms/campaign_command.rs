//! `mvms campaign run | report | export`: a thin layer over `mvms::campaign`.

use std::io::IsTerminal;
use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use mvms::campaign::{Campaign, RunOptions, Store};

#[derive(clap::Subcommand)]
pub enum CampaignCommand {
    /// Run every case of a campaign file into DIR/results.db, resuming what it holds.
    Run {
        /// The campaign file (TOML, docs/campaigns.md).
        file: PathBuf,
        /// The results folder (its results.db, and histories/ when the file asks for them).
        #[arg(long)]
        output: PathBuf,
        /// Cases run at once (default: one per core).
        #[arg(long, default_value_t = 0)]
        jobs: usize,
        /// Discard results of another version of the campaign file instead of refusing.
        #[arg(long)]
        restart: bool,
    },
    /// Write DIR/report/index.html: the verdicts, the searches, a table per swept factor, the
    /// metrics against each factor and the transmissibility curves overlaid (SVG), every case.
    Report {
        /// The results folder of `campaign run`.
        dir: PathBuf,
    },
    /// Write the results as one table, one row per case: its factors (Component.variable),
    /// metrics, verdicts and margins.
    Export {
        /// The results folder of `campaign run`.
        dir: PathBuf,
        /// Write CSV to this file (default: standard output).
        #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
        csv: Option<String>,
    },
}

pub fn run(command: CampaignCommand) -> Result<(), String> {
    let text = |e: mvms::campaign::CampaignError| e.to_string();
    match command {
        CampaignCommand::Run { file, output, jobs, restart } => {
            let campaign = Campaign::read(&file).map_err(text)?;
            let bar = if std::io::stderr().is_terminal() { ProgressBar::new(0) } else { ProgressBar::hidden() };
            if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {msg} (ETA {eta})") {
                bar.set_style(style);
            }
            let mut progress = |tally: &mvms::campaign::run::Tally| {
                bar.set_length(tally.total as u64);
                bar.set_position(tally.done as u64);
                bar.set_message(format!("{} failed, {} done before", tally.failed, tally.skipped));
            };
            let summary =
                mvms::campaign::run(&campaign, &RunOptions { output: output.clone(), jobs, restart }, &mut progress)
                    .map_err(text)?;
            bar.finish_and_clear();
            let t = summary.tally;
            eprintln!(
                "{}: {} cases run ({} failed), {} done before, in {:.2} s; results in {}",
                file.display(),
                t.done,
                t.failed,
                t.skipped,
                summary.wall_seconds,
                output.join("results.db").display()
            );
            for search in &summary.searches {
                match &search.outcome {
                    Ok((boundary, failing)) => eprintln!(
                        "search {}: {} = {boundary} passes, {failing} fails ({} evaluations)",
                        search.name, search.parameter, search.evaluations
                    ),
                    Err(message) => eprintln!("search {} failed: {message}", search.name),
                }
            }
            Ok(())
        }
        CampaignCommand::Report { dir } => {
            let page = mvms::campaign::report::write_report(&dir).map_err(text)?;
            eprintln!("{}", page.display());
            Ok(())
        }
        CampaignCommand::Export { dir, csv } => {
            let store = Store::open_existing(&dir).map_err(text)?;
            let (header, rows) = store.table().map_err(text)?;
            let mut out = String::new();
            for line in std::iter::once(&header).chain(&rows) {
                let fields: Vec<String> = line.iter().map(|f| csv_field(f)).collect();
                out.push_str(&fields.join(","));
                out.push('\n');
            }
            match csv.as_deref() {
                None | Some("-") => print!("{out}"),
                Some(path) => mvms::io::write_atomically(std::path::Path::new(path), out.as_bytes())
                    .map_err(|e| format!("{path}: {e}"))?,
            }
            Ok(())
        }
    }
}

/// A field quoted as RFC 4180 asks when it holds a comma, a quote or a line break.
fn csv_field(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_string()
    }
}
