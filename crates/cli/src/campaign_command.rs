//! `mvms campaign check | run | report | export`: a thin layer over `mvms_cosim::campaign`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// The most a distributed runner's records may be on standard input at once: a batch of a
/// thousand cases with their curves is a few megabytes.
const MAX_INGEST_BYTES: u64 = 256 << 20;

use indicatif::{ProgressBar, ProgressStyle};

use mvms_cosim::campaign::distributed::{self, Message};
use mvms_cosim::campaign::run::Baselines;
use mvms_cosim::campaign::summary::{design_points, spread_text, statistics_table, Layout};
use mvms_cosim::campaign::{Campaign, RunOptions, Store};

fn json<T: serde::Serialize>(value: &T) -> Result<String, String> {
    serde_json::to_string(value).map_err(|e| format!("cannot write JSON: {e}"))
}

fn parse_baselines(text: &str) -> Result<Baselines, String> {
    serde_json::from_str(text).map_err(|e| format!("--baseline: not the JSON of `mvms campaign baseline`: {e}"))
}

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
    /// Check a campaign file against its system's FMUs without running anything, and print
    /// what it would run: the cases, the baseline, the searches and their evaluations.
    Check {
        /// The campaign file.
        file: PathBuf,
    },
    /// Write DIR/report/index.html: the verdicts, the searches, a table per swept factor, the
    /// metrics against each factor and the transmissibility curves overlaid (SVG), every case.
    Report {
        /// The results folder of `campaign run`.
        dir: PathBuf,
    },
    /// For a distributed runner (mvms-campaign on Dask): open or create DIR/results.db as `run`
    /// does and print, as JSON, what is left to run.
    Plan {
        file: PathBuf,
        #[arg(long)]
        output: PathBuf,
        #[arg(long)]
        restart: bool,
    },
    /// For a distributed runner: run one case (0, -1, ...: a baseline) here and print its record
    /// as a JSON line.
    Case {
        file: PathBuf,
        #[arg(long)]
        id: i64,
        /// The baselines' results, as `campaign baseline` prints them.
        #[arg(long)]
        baseline: Option<String>,
    },
    /// For a distributed runner: run one search (by its index in the file) here and print its
    /// evaluations and result as JSON lines.
    Search {
        file: PathBuf,
        #[arg(long)]
        index: usize,
        #[arg(long)]
        baseline: Option<String>,
    },
    /// For a distributed runner: print the baselines' results from DIR/results.db as JSON.
    Baseline {
        /// The campaign file, whose baselines DIR holds.
        file: PathBuf,
        #[arg(long)]
        output: PathBuf,
    },
    /// For a distributed runner: write the JSON lines on standard input into DIR/results.db,
    /// each record checked against the campaign file's plan first.
    Ingest {
        /// The campaign file, whose results DIR holds.
        file: PathBuf,
        #[arg(long)]
        output: PathBuf,
    },
    /// Write the results as one table, one row per case: its factors (Component.variable),
    /// metrics, verdicts and margins.
    Export {
        /// The results folder of `campaign run`.
        dir: PathBuf,
        /// Write CSV to this file (default: standard output).
        #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
        csv: Option<String>,
        /// Also write, as CSV to this file, one row per design point: each metric's mean,
        /// standard deviation and reference realisation's value over the realisations.
        #[arg(long, value_name = "FILE")]
        statistics: Option<PathBuf>,
    },
}

fn text(e: mvms_cosim::campaign::CampaignError) -> String {
    e.to_string()
}

pub fn run(command: CampaignCommand) -> Result<(), String> {
    match command {
        CampaignCommand::Run { file, output, jobs, restart } => run_campaign(&file, &output, jobs, restart),
        CampaignCommand::Check { file } => check(&file),
        CampaignCommand::Plan { file, output, restart } => {
            let campaign = Campaign::read(&file).map_err(text)?;
            let plan = distributed::plan(&campaign, &output, restart).map_err(text)?;
            println!("{}", json(&plan)?);
            Ok(())
        }
        CampaignCommand::Case { file, id, baseline } => {
            let campaign = Campaign::read(&file).map_err(text)?;
            let baselines = baseline.map(|b| parse_baselines(&b)).transpose()?;
            let record = distributed::run_case(&campaign, id, baselines.as_ref()).map_err(text)?;
            println!("{}", json(&Message::Case(record))?);
            Ok(())
        }
        CampaignCommand::Search { file, index, baseline } => {
            let campaign = Campaign::read(&file).map_err(text)?;
            let baselines = baseline.map(|b| parse_baselines(&b)).transpose()?;
            for message in distributed::run_search(&campaign, index, baselines.as_ref()).map_err(text)? {
                println!("{}", json(&message)?);
            }
            Ok(())
        }
        CampaignCommand::Baseline { file, output } => {
            let campaign = Campaign::read(&file).map_err(text)?;
            let store = Store::open_existing(&output).map_err(text)?;
            println!("{}", json(&Baselines::from_store(&store, &campaign).map_err(text)?)?);
            Ok(())
        }
        CampaignCommand::Ingest { file, output } => ingest(&file, &output),
        CampaignCommand::Report { dir } => {
            let page = mvms_cosim::campaign::report::write_report(&dir).map_err(text)?;
            eprintln!("{}", page.display());
            Ok(())
        }
        CampaignCommand::Export { dir, csv, statistics } => export(&dir, csv.as_deref(), statistics.as_deref()),
    }
}

/// `campaign run`: with a progress bar on a terminal, then the statistics and the searches.
fn run_campaign(file: &Path, output: &Path, jobs: usize, restart: bool) -> Result<(), String> {
    let campaign = Campaign::read(file).map_err(text)?;
    let bar = if std::io::stderr().is_terminal() { ProgressBar::new(0) } else { ProgressBar::hidden() };
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {msg} (ETA {eta})") {
        bar.set_style(style);
    }
    let mut progress = |tally: &mvms_cosim::campaign::run::Tally| {
        bar.set_length(tally.total as u64);
        bar.set_position(tally.done as u64);
        bar.set_message(format!("{} failed, {} done before", tally.failed, tally.skipped));
    };
    let options = RunOptions { output: output.to_path_buf(), jobs, restart };
    let summary = mvms_cosim::campaign::run(&campaign, &options, &mut progress).map_err(text)?;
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
    let store = Store::open_existing(output).map_err(text)?;
    print_statistics(&store).map_err(text)?;
    for search in &summary.searches {
        println!("{}", mvms_cosim::campaign::report::search_text(search));
    }
    Ok(())
}

/// `campaign check`: what the file would run.
fn check(file: &Path) -> Result<(), String> {
    let campaign = Campaign::read(file).map_err(text)?;
    println!("{}: {} cases", file.display(), campaign.case_count());
    print_baselines(&campaign);
    for (s, search) in campaign.searches.iter().enumerate() {
        let mut against =
            search.baseline.map(|b| format!(", against baseline {}", campaign.baselines[b].name)).unwrap_or_default();
        if let (Some(fraction), Some(k)) = (search.fraction, campaign.realisations) {
            against.push_str(&format!(
                "; each evaluation runs the {} realisations of {}, a value passing in at least {} % of them",
                campaign.runs_per_evaluation(s),
                campaign.factors[k].name(),
                100.0 * fraction
            ));
        }
        println!(
            "search {}: {} in [{}, {}] to {}, at most {} evaluations{}",
            search.name,
            search.parameter,
            search.low,
            search.high,
            search.tolerance,
            mvms_cosim::campaign::run::most_evaluations(&campaign, s),
            against
        );
    }
    Ok(())
}

/// `campaign ingest`: the JSON lines of standard input into the store.
fn ingest(file: &Path, output: &Path) -> Result<(), String> {
    let campaign = Campaign::read(file).map_err(text)?;
    let bytes = mvms_files::bounded::read_at_most(std::io::stdin(), MAX_INGEST_BYTES)
        .map_err(|e| format!("standard input: {e}"))?;
    let input = String::from_utf8(bytes).map_err(|_| "standard input: not UTF-8 text".to_string())?;
    let messages = input
        .lines()
        .enumerate()
        .filter(|(_, line)| !line.trim().is_empty())
        .map(|(k, line)| {
            serde_json::from_str::<Message>(line)
                .map_err(|e| format!("standard input: line {}: not a case or search record: {e}", k + 1))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let written = distributed::ingest(&campaign, output, &messages).map_err(text)?;
    eprintln!("{}: {written} of {} records written", output.join("results.db").display(), messages.len());
    Ok(())
}

/// `campaign export`: the cases' table as CSV, and the design points' statistics.
fn export(dir: &Path, csv: Option<&str>, statistics: Option<&Path>) -> Result<(), String> {
    if let Some(path) = csv.filter(|p| *p != "-") {
        mvms_cosim::refuse_overwriting(Path::new(path), "--csv", &Store::files(dir)).map_err(|e| e.to_string())?;
    }
    if let Some(path) = statistics {
        mvms_cosim::refuse_overwriting(path, "--statistics", &Store::files(dir)).map_err(|e| e.to_string())?;
        if csv.is_some_and(|c| mvms_cosim::same_file(Path::new(c), path)) {
            return Err(format!("--statistics {}: is the --csv file too", path.display()));
        }
    }
    let store = Store::open_existing(dir).map_err(text)?;
    let (header, rows) = store.table().map_err(text)?;
    if let Some(path) = statistics {
        let cases = store.cases().map_err(text)?;
        let layout = Layout::from_store(&store).map_err(text)?;
        let (header, rows) = statistics_table(&design_points(&cases, &layout));
        mvms_files::write_atomically(path, csv_text(&header, &rows).as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let out = csv_text(&header, &rows);
    match csv {
        None | Some("-") => print!("{out}"),
        Some(path) => {
            mvms_files::write_atomically(Path::new(path), out.as_bytes()).map_err(|e| format!("{path}: {e}"))?
        }
    }
    Ok(())
}

fn csv_text(header: &[String], rows: &[Vec<String>]) -> String {
    let mut out = String::new();
    for line in std::iter::once(header).chain(rows.iter().map(Vec::as_slice)) {
        out.push_str(&mvms_files::csv::line(line));
        out.push('\n');
    }
    out
}

/// The grid's design points as `run` prints them: per metric the mean and standard deviation
/// over the realisations, and in brackets the reference realisation's value.
fn print_statistics(store: &Store) -> Result<(), mvms_cosim::campaign::CampaignError> {
    let cases = store.cases()?;
    let layout = Layout::from_store(store)?;
    let points: Vec<_> = design_points(&cases, &layout)
        .into_iter()
        .filter(|p| p.kind == mvms_cosim::campaign::expand::CaseKind::Grid)
        .collect();
    let metrics: Vec<&String> = layout.metrics.iter().map(|m| &m.name).collect();
    if points.is_empty() || metrics.is_empty() {
        return Ok(());
    }
    match &layout.realisations {
        Some(r) => println!(
            "each metric: mean ± standard deviation over {} realisations of {} ({} = {} in brackets)",
            r.count, r.factor, r.column, r.reference
        ),
        None => println!("each metric: its value"),
    }
    let width = points.iter().map(|p| p.label.chars().count()).max().unwrap_or(0).clamp(8, 48);
    let cells: Vec<Vec<String>> = points
        .iter()
        .map(|p| metrics.iter().map(|m| p.metrics.get(*m).map(spread_text).unwrap_or_else(|| "-".into())).collect())
        .collect();
    let widths: Vec<usize> = (0..metrics.len())
        .map(|k| cells.iter().map(|row| row[k].chars().count()).chain([metrics[k].len()]).max().unwrap_or(0))
        .collect();
    let mut line = format!("{:<width$}", "scenario");
    for (m, w) in metrics.iter().zip(&widths) {
        line.push_str(&format!("  {m:>w$}"));
    }
    println!("{line}");
    for (point, row) in points.iter().zip(&cells) {
        let mut line = format!("{:<width$}", point.label);
        for (cell, w) in row.iter().zip(&widths) {
            line.push_str(&format!("  {cell:>w$}"));
        }
        if point.failed() > 0 {
            line.push_str(&format!("  ({} failed)", point.failed()));
        }
        println!("{line}");
    }
    Ok(())
}

/// Which baseline each case is compared with: per baseline case, its label and the grid cases
/// that use it (as id ranges), so that a scenario table's groups can be checked at a glance
/// (each search's line names its own).
fn print_baselines(campaign: &Campaign) {
    let mut users: std::collections::BTreeMap<i64, Vec<i64>> = std::collections::BTreeMap::new();
    for id in 1..=campaign.case_count() as i64 {
        if let Some(baseline) = campaign.baseline_of(id) {
            users.entry(baseline).or_default().push(id);
        }
    }
    for baseline in campaign.baseline_cases() {
        let cases = users.get(&baseline.id).map(Vec::as_slice).unwrap_or(&[]);
        println!("baseline case {} ({}): for {} cases: {}", baseline.id, baseline.label, cases.len(), ranges(cases));
    }
}

/// Sorted ids as ranges: `1-9, 19, 21-25`.
fn ranges(ids: &[i64]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut k = 0;
    while k < ids.len() {
        let start = ids[k];
        while k + 1 < ids.len() && ids[k + 1] == ids[k] + 1 {
            k += 1;
        }
        out.push(if ids[k] == start { start.to_string() } else { format!("{start}-{}", ids[k]) });
        k += 1;
    }
    out.join(", ")
}
