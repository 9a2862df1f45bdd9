//! `cargo bench --bench campaign`: the whole study campaign (campaigns/study.toml) through
//! `mvms campaign run` on every core, beside the same cases run one by one through libcosim
//! (the first few, extrapolated to the campaign's count), and the study tables it gives.

use std::process::Command;

use mvms_cosim::campaign::summary::{design_points, spread_text, Layout};
use mvms_cosim::campaign::{Campaign, RunOptions, Store};

fn main() {
    // This bench belongs to crates/cosim; the FMUs, campaigns and peers are at the workspace's
    // root, two folders up.
    let root = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let file = root.join("campaigns/study.toml");
    let campaign = match Campaign::read(&file) {
        Ok(c) => c,
        Err(e) => {
            println!("study campaign not run: {e} (run `cargo build --release` first: it builds fmu/)");
            return;
        }
    };
    let folder = tempfile::tempdir().expect("a temporary folder");
    let options = RunOptions { output: folder.path().to_path_buf(), jobs: 0, restart: false };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let summary = match mvms_cosim::campaign::run(&campaign, &options, &mut |_| {}) {
        Ok(summary) => summary,
        Err(e) => {
            println!("study campaign failed: {e}");
            return;
        }
    };
    let runs = summary.tally.done;
    println!(
        "Study campaign (campaigns/study.toml, 30 scenarios x 20 seeds, 40 open loops and the searches' runs): {runs} runs of 1000 s at 1 ms ({} failed) on {cores} cores: {:.1} s wall, {:.2} s a run",
        summary.tally.failed,
        summary.wall_seconds,
        summary.wall_seconds / runs as f64
    );

    let python = root.join("target/venv/bin/python");
    let sample = 2;
    match Command::new(&python).arg(root.join("tests/peers/campaign_peer.py")).arg(sample.to_string()).output() {
        Ok(out) if out.status.success() => {
            let text = String::from_utf8_lossy(&out.stdout);
            let numbers: Vec<f64> = text.split_whitespace().filter_map(|s| s.parse().ok()).collect();
            if let [n, per_case] = numbers[..] {
                let total = per_case * runs as f64;
                println!(
                    "  libcosim, one case after the other: {per_case:.2} s a run ({n} runs timed), so {total:.0} s for the campaign's {runs}: mvms campaign is {:.1}x faster",
                    total / summary.wall_seconds
                );
            }
        }
        other => {
            println!("  libcosim peer not run ({other:?}); run the README's test command once to create target/venv")
        }
    }

    // The study's tables, as the campaign prints them: dB above the target of 20 dB below the
    // open loop, at the first and second resonance, for a1 and a2, each the mean ± the standard
    // deviation over the seeds and, in brackets, seed 1's value.
    let Ok(store) = Store::open_existing(folder.path()) else { return };
    let (Ok(cases), Ok(layout)) = (store.cases(), Layout::from_store(&store)) else { return };
    let wanted = ["a1_first", "a1_second", "a2_first", "a2_second", "force_peak"];
    println!("\n  {:<46} {}", "scenario", wanted.map(|w| format!("{w:>22}")).join(" "));
    for point in design_points(&cases, &layout).iter().filter(|p| p.kind == mvms_cosim::campaign::CaseKind::Grid) {
        let cells = wanted.map(|w| format!("{:>22}", point.metrics.get(w).map(spread_text).unwrap_or_default()));
        println!("  {:<46} {}", point.label, cells.join(" "));
    }
    for search in &summary.searches {
        println!("  {}", mvms_cosim::campaign::report::search_text(search));
    }
}
