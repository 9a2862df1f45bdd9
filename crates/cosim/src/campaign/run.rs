//! Running a campaign: the baseline first, then the grid's cases and the searches on `jobs`
//! threads, each finished case written to the store by the one thread that owns it.

use std::collections::{BTreeMap, HashMap, VecDeque};
use std::panic::AssertUnwindSafe;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Mutex};
use std::time::Instant;

use super::expand::{search_case_id, Case};
use super::file::{Campaign, Factor, Search};
use super::metrics::{judge, measure, value};
use super::store::{CaseError, CaseRecord, CaseResults, OverRealisations, SearchRecord, Store};
use super::{CampaignError, SystemCatalogue};
use crate::fmu::read_description;
use crate::{Algorithm, CsvWriter, FmuCache, History, Observer, Options, Setting, Simulation, System};

#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The folder of the results database (and of the histories).
    pub output: PathBuf,
    /// Threads running cases; 0: one per core.
    pub jobs: usize,
    /// Discard the results of another version of the campaign file instead of refusing.
    pub restart: bool,
}

/// How far a run has come, for a progress display.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    /// Cases (and expected search evaluations) this run has to do.
    pub total: usize,
    pub done: usize,
    pub failed: usize,
    /// Finished before this run, skipped.
    pub skipped: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub tally: Tally,
    pub searches: Vec<SearchRecord>,
    pub wall_seconds: f64,
}

/// The baseline case's measured metrics and values, which relative metrics and requirements
/// are taken against.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Baseline {
    pub raw: BTreeMap<String, f64>,
    pub values: BTreeMap<String, f64>,
}

impl Baseline {
    /// Baseline case `id` as the store holds it; an error when it failed or has not run.
    pub fn from_store(store: &Store, id: i64) -> Result<Baseline, CampaignError> {
        let failed =
            |why: String| CampaignError::Baseline(if id == 0 { why } else { format!("baseline case {id}: {why}") });
        match store.results(id)? {
            Some(Ok(results)) => Ok(Baseline {
                raw: results.metrics.iter().map(|(n, (raw, _))| (n.clone(), *raw)).collect(),
                values: results.metrics.iter().map(|(n, (_, v))| (n.clone(), *v)).collect(),
            }),
            Some(Err(message)) => Err(failed(message)),
            None => Err(failed("it has not run".into())),
        }
    }
}

/// Every baseline case's results, by id: what each case's relative metrics are taken against.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Baselines(pub BTreeMap<i64, Baseline>);

impl Baselines {
    /// Every baseline of `campaign` as the store holds it; an error when one failed or has not
    /// run.
    pub fn from_store(store: &Store, campaign: &Campaign) -> Result<Baselines, CampaignError> {
        let mut all = BTreeMap::new();
        for id in campaign.baseline_ids() {
            all.insert(id, Baseline::from_store(store, id)?);
        }
        Ok(Baselines(all))
    }

    /// The baseline a case is compared with: none for a baseline case (its own).
    pub fn of(&self, case: &Case) -> Result<Option<&Baseline>, CaseError> {
        match case.baseline {
            None => Ok(None),
            Some(id) => self.0.get(&id).map(Some).ok_or(CaseError::MissingBaseline(id)),
        }
    }
}

/// Runs cases of one campaign: the system read once, its FMUs loaded once.
pub struct Runner<'a> {
    campaign: &'a Campaign,
    system: &'a System,
    cache: &'a FmuCache,
    histories: Option<PathBuf>,
}

impl<'a> Runner<'a> {
    /// `histories`: the folder for each case's recorded signals, or none.
    pub fn new(campaign: &'a Campaign, system: &'a System, cache: &'a FmuCache, histories: Option<PathBuf>) -> Self {
        Runner { campaign, system, cache, histories }
    }

    /// Runs one case; never fails: a case that cannot run is a failed case with the reason.
    /// Without a baseline, the case is its own (as the baseline case is).
    pub fn run(&self, case: &Case, baseline: Option<&Baseline>) -> CaseRecord {
        let begin = Instant::now();
        let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| self.evaluate(case, baseline)))
            .unwrap_or_else(|payload| Err(CaseError::Internal(panic_text(payload))));
        record(case, outcome, begin.elapsed().as_secs_f64())
    }

    /// Runs one case against its own baseline of `baselines`; a case whose baseline is missing
    /// is a failed case with the reason.
    pub fn run_against(&self, case: &Case, baselines: &Baselines) -> CaseRecord {
        match baselines.of(case) {
            Ok(baseline) => self.run(case, baseline),
            Err(why) => record(case, Err(why), 0.0),
        }
    }

    fn evaluate(&self, case: &Case, baseline: Option<&Baseline>) -> Result<CaseResults, CaseError> {
        let campaign = self.campaign;
        let options = Options {
            start: campaign.start,
            stop: campaign.stop,
            step: campaign.step,
            parameter_sets: Vec::new(),
            settings: case
                .overrides
                .values
                .iter()
                .map(|(target, value)| Setting { target: target.clone(), value: value.clone() })
                .collect(),
            replacements: case.overrides.replacements.clone(),
            record: Some(campaign.record.clone()),
            record_every: campaign.record_every,
            record_mean: campaign.record_mean,
            quiet: true,
            algorithm: Algorithm::Jacobi,
            // The runner keeps the cores busy with cases, one thread each.
            threads: 1,
        };
        let simulation_failed = |e: crate::CosimError| CaseError::Simulation(e.to_string());
        let mut simulation = Simulation::with_fmus(self.system, &options, self.cache).map_err(simulation_failed)?;
        let sampling_frequency = 1.0 / (simulation.step_size() * campaign.record_every as f64);
        let mut history = History { names: simulation.recorded_names.clone(), ..History::default() };
        simulation.run(&mut history, &mut |_| {}).map_err(simulation_failed)?;
        drop(simulation);
        if let Some(folder) = &self.histories {
            write_history(&folder.join(format!("case-{}.csv", case.id)), &history)
                .map_err(|e| CaseError::History(e.to_string()))?;
        }

        let mut results = CaseResults::default();
        let mut raw = BTreeMap::new();
        for metric in &campaign.metrics {
            let measured = measure(metric, &history, sampling_frequency).map_err(CaseError::Evaluation)?;
            raw.insert(metric.name.clone(), measured.raw);
            if let Some(curve) = measured.curve {
                results.curves.insert(metric.name.clone(), curve);
            }
            if let Some(mut envelope) = measured.envelope {
                // The limit as the case sets it (a factor, a baseline, a search or the file's
                // `set`); a case that leaves it at the system's value draws none.
                envelope.limit = metric.limit.as_ref().and_then(|limit| {
                    let set = case.overrides.values.iter().rev().find(|(path, _)| path == limit)?;
                    set.1.parse::<f64>().ok().filter(|x| x.is_finite())
                });
                results.envelopes.insert(metric.name.clone(), envelope);
            }
        }
        // The baseline case is its own baseline.
        let reference_raw = baseline.map_or(&raw, |b| &b.raw);
        let mut values = BTreeMap::new();
        for metric in &campaign.metrics {
            let measured = raw[&metric.name];
            let v = value(metric, measured, reference_raw).map_err(CaseError::Evaluation)?;
            values.insert(metric.name.clone(), v);
            results.metrics.insert(metric.name.clone(), (measured, v));
        }
        let reference_values = baseline.map_or(&values, |b| &b.values);
        for requirement in &campaign.requirements {
            let verdict = judge(requirement, &values, reference_values).map_err(CaseError::Evaluation)?;
            results.verdicts.insert(requirement.name.clone(), verdict);
        }
        Ok(results)
    }
}

/// The record of a finished case.
fn record(case: &Case, outcome: Result<CaseResults, CaseError>, wall_seconds: f64) -> CaseRecord {
    CaseRecord {
        id: case.id,
        kind: case.kind,
        label: case.label.clone(),
        columns: case.columns.clone(),
        outcome,
        wall_seconds,
        baseline: case.baseline,
    }
}

fn write_history(path: &std::path::Path, history: &History) -> Result<(), CampaignError> {
    if let Some(folder) = path.parent() {
        std::fs::create_dir_all(folder)
            .map_err(|e| CampaignError::Output { path: folder.to_path_buf(), reason: e.to_string() })?;
    }
    let mut csv = CsvWriter::create(path, &history.names)?;
    let mut row = vec![0.0; history.columns.len()];
    for (k, &time) in history.time.iter().enumerate() {
        for (slot, column) in row.iter_mut().zip(&history.columns) {
            *slot = column[k];
        }
        csv.record(time, &row)?;
    }
    Ok(csv.finish()?)
}

enum Task {
    Case(Case),
    Search(usize),
}

enum Outcome {
    Case(CaseRecord),
    Search(SearchRecord),
}

/// The most evaluations a search makes: both ends, then one per halving to the tolerance.
pub fn most_evaluations(campaign: &Campaign, s: usize) -> usize {
    let search = &campaign.searches[s];
    2 + ((search.high - search.low) / search.tolerance).log2().ceil().max(0.0) as usize
}

/// The most runs a search makes: each evaluation runs every realisation of a search over them.
pub fn most_runs(campaign: &Campaign, s: usize) -> usize {
    most_evaluations(campaign, s) * campaign.runs_per_evaluation(s)
}

/// Runs the campaign into `options.output`, resuming what the store holds; `progress` hears
/// of every finished case.
///
/// # Errors
/// The system cannot be read, the store cannot be opened (another campaign's without
/// `restart`, a folder another run holds) or written, or the baseline case failed. A case
/// that fails is not an error: it is stored as failed, with its reason.
pub fn run(
    campaign: &Campaign,
    options: &RunOptions,
    progress: &mut dyn FnMut(&Tally),
) -> Result<Summary, CampaignError> {
    let begin = Instant::now();
    let system = System::read(&campaign.system)?;
    let store = open_store(campaign, &system, &options.output, options.restart)?;
    let cache = FmuCache::default();
    let histories = campaign.histories.then(|| options.output.join("histories"));
    let runner = Runner::new(campaign, &system, &cache, histories);
    let finished = store.finished()?;
    let mut tally = Tally::default();

    // The baselines first: every other case is compared with one of them.
    let mut first = VecDeque::new();
    for case in campaign.baseline_cases() {
        if finished.contains_key(&case.id) {
            tally.skipped += 1;
        } else {
            first.push_back(Task::Case(case));
            tally.total += 1;
        }
    }
    let mut tasks = VecDeque::new();
    for id in 1..=campaign.case_count() as i64 {
        if finished.contains_key(&id) {
            tally.skipped += 1;
        } else if let Some(case) = campaign.case(id) {
            tasks.push_back(Task::Case(case));
            tally.total += 1;
        }
    }
    // What a resumed search has already evaluated: (id -> the requirement passed, or failed).
    let mut evaluated: HashMap<i64, Result<bool, String>> = HashMap::new();
    for (s, search) in campaign.searches.iter().enumerate() {
        if store.search_finished(&search.name)? {
            continue;
        }
        let most = most_runs(campaign, s);
        for k in 0..most {
            let id = search_case_id(s, k);
            if let Some(result) = store.results(id)? {
                evaluated.insert(id, result.map(|r| r.verdicts.get(&search.requirement).is_some_and(|v| v.pass)));
                tally.skipped += 1;
            }
        }
        tasks.push_back(Task::Search(s));
        tally.total += most;
    }
    progress(&tally);

    let jobs = match options.jobs {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    };
    let mut searches = Vec::new();
    let pool = Pool { runner: &runner, store: &store, evaluated: &evaluated, jobs };
    pool.execute(first, &Baselines::default(), &mut tally, &mut searches, progress)?;
    let baselines = Baselines::from_store(&store, campaign)?;
    pool.execute(tasks, &baselines, &mut tally, &mut searches, progress)?;
    Ok(Summary { tally, searches: store.searches()?, wall_seconds: begin.elapsed().as_secs_f64() })
}

/// The threads that run a campaign's tasks, and the one thread (the caller's) that writes
/// what they finish.
struct Pool<'a> {
    runner: &'a Runner<'a>,
    store: &'a Store,
    /// What a resumed search has already evaluated.
    evaluated: &'a HashMap<i64, Result<bool, String>>,
    jobs: usize,
}

impl Pool<'_> {
    /// Runs `tasks` on `jobs` threads, each case against its baseline in `baselines`, writing
    /// each finished case and search as it comes; stops at the first write that fails.
    fn execute(
        &self,
        tasks: VecDeque<Task>,
        baselines: &Baselines,
        tally: &mut Tally,
        searches: &mut Vec<SearchRecord>,
        progress: &mut dyn FnMut(&Tally),
    ) -> Result<(), CampaignError> {
        let queue = Mutex::new(tasks);
        let stop = AtomicBool::new(false);
        let (sender, receiver) = mpsc::channel::<Outcome>();
        let mut failure = None;
        std::thread::scope(|scope| {
            for _ in 0..self.jobs {
                let sender = sender.clone();
                let (queue, stop, runner, evaluated, jobs) = (&queue, &stop, self.runner, self.evaluated, self.jobs);
                scope.spawn(move || loop {
                    if stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let task = match queue.lock() {
                        Ok(mut q) => q.pop_front(),
                        Err(_) => None,
                    };
                    match task {
                        None => break,
                        Some(Task::Case(case)) => {
                            if sender.send(Outcome::Case(runner.run_against(&case, baselines))).is_err() {
                                break;
                            }
                        }
                        Some(Task::Search(s)) => {
                            let record = bisect(runner, s, baselines, evaluated, jobs, &mut |record| {
                                sender.send(Outcome::Case(record)).is_ok()
                            });
                            if sender.send(Outcome::Search(record)).is_err() {
                                break;
                            }
                        }
                    }
                });
            }
            drop(sender);
            // Only this thread writes: one finished case, one transaction.
            for outcome in receiver {
                if failure.is_some() {
                    continue;
                }
                let written = match &outcome {
                    Outcome::Case(record) => {
                        let written = self.store.insert_case(record);
                        if written.is_ok() {
                            tally.done += 1;
                            tally.failed += usize::from(record.outcome.is_err());
                        }
                        written
                    }
                    Outcome::Search(record) => self.store.insert_search(record),
                };
                match written {
                    Ok(()) => {
                        if let Outcome::Search(record) = outcome {
                            searches.push(record);
                        }
                        progress(tally);
                    }
                    Err(e) => {
                        stop.store(true, Ordering::Relaxed);
                        failure = Some(e);
                    }
                }
            }
        });
        failure.map_or(Ok(()), Err)
    }
}

/// Opens the campaign's store in `output` (refusing another campaign's unless `restart`, which
/// also removes the old histories) and records the GUIDs of the FMUs it may run.
pub fn open_store(
    campaign: &Campaign,
    system: &System,
    output: &std::path::Path,
    restart: bool,
) -> Result<Store, CampaignError> {
    let store = Store::open(output, &campaign.digest, &campaign.text, restart)?;
    let histories = output.join("histories");
    if restart && histories.is_dir() {
        std::fs::remove_dir_all(&histories)
            .map_err(|e| CampaignError::Output { path: histories.clone(), reason: e.to_string() })?;
    }
    store.record_fmus(&fmus_of(campaign, system)?)?;
    store.set_campaign_value(super::summary::LAYOUT_KEY, &super::summary::Layout::of(campaign).to_json())?;
    Ok(store)
}

/// The GUID of every FMU the campaign may run: the system's, and every swap's.
fn fmus_of(campaign: &Campaign, system: &System) -> Result<Vec<(String, String, String)>, CampaignError> {
    let mut fmus = SystemCatalogue::of(system)?.fmus;
    let mut swaps: Vec<PathBuf> = Vec::new();
    for factor in &campaign.factors {
        if let Factor::Swap { fmus, .. } = factor {
            swaps.extend(fmus.iter().cloned());
        }
    }
    let overrides = std::iter::once(&campaign.base)
        .chain(campaign.baselines.iter().map(|b| &b.overrides))
        .chain(campaign.searches.iter().map(|s| &s.overrides));
    for o in overrides {
        swaps.extend(o.replacements.iter().map(|(_, f)| f.clone()));
    }
    swaps.sort();
    swaps.dedup();
    for path in swaps {
        let description = read_description(&path)?;
        fmus.push((path.display().to_string(), description.guid, description.model_name));
    }
    Ok(fmus)
}

/// Runs `cases` on up to `jobs` threads, each against its baseline; the records in the order
/// of `cases`.
fn run_all(runner: &Runner, cases: &[Case], baselines: &Baselines, jobs: usize) -> Vec<CaseRecord> {
    if jobs <= 1 || cases.len() <= 1 {
        return cases.iter().map(|case| runner.run_against(case, baselines)).collect();
    }
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<CaseRecord>>> = cases.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..jobs.min(cases.len()) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(case) = cases.get(k) else { break };
                let done = runner.run_against(case, baselines);
                *slots[k].lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(done);
            });
        }
    });
    slots
        .into_iter()
        .zip(cases)
        .map(|(slot, case)| {
            slot.into_inner()
                .unwrap_or_else(|poisoned| poisoned.into_inner())
                .unwrap_or_else(|| record(case, Err(CaseError::Internal("the run left no record".into())), 0.0))
        })
        .collect()
}

/// The boundary of a search's requirement by bisection ([`bisect_bracket`]), each value
/// evaluated by running the system.
///
/// A search over realisations runs every realisation at each value (on up to `jobs` threads),
/// and a value passes when the requirement passes in at least `fraction` of them: the
/// boundary of that fraction, with the counts at both ends of the final bracket.
pub fn bisect(
    runner: &Runner,
    s: usize,
    baselines: &Baselines,
    evaluated: &HashMap<i64, Result<bool, String>>,
    jobs: usize,
    record: &mut dyn FnMut(CaseRecord) -> bool,
) -> SearchRecord {
    let campaign = runner.campaign;
    let search = &campaign.searches[s];
    let runs = campaign.runs_per_evaluation(s);
    let needed = needed_passes(search.fraction, runs);
    let mut evaluations = 0;
    let mut passing = |value: f64| {
        let evaluation = SearchEvaluation { runner, search: s, index: evaluations, value, runs };
        evaluations += 1;
        evaluation.passing_runs(baselines, evaluated, jobs, record)
    };
    let outcome = bisect_bracket(search, runs, needed, &mut passing);
    let over = match (search.fraction, runs > 1, &outcome) {
        (Some(fraction), true, Ok(bracket)) => Some(OverRealisations {
            realisations: runs,
            passing_count: bracket.passing_count,
            failing_count: bracket.failing_count,
            fraction,
        }),
        _ => None,
    };
    SearchRecord {
        name: search.name.clone(),
        parameter: search.parameter.to_string(),
        outcome: outcome.map(|b| (b.passing_end, b.failing_end)),
        evaluations: evaluations * runs,
        over,
    }
}

/// The fewest of `runs` passing runs that make a value pass: all of them, or with a
/// `fraction` of realisations at least that fraction (and at least one).
pub fn needed_passes(fraction: Option<f64>, runs: usize) -> usize {
    match fraction {
        // The small allowance keeps 0.3 of 10 at 3 although 0.3 * 10 rounds above 3.
        Some(fraction) if runs > 1 => ((fraction * runs as f64) - 1e-9).ceil().max(1.0) as usize,
        _ => runs,
    }
}

/// The final bracket of a bisection: its passing and failing ends, and how many runs passed
/// at each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    pub passing_end: f64,
    pub failing_end: f64,
    pub passing_count: usize,
    pub failing_count: usize,
}

/// Bisection on the search's bracket: `passing(value)` says how many of `runs` runs pass at a
/// value, and a value passes with `needed` of them. The requirement must pass at one end of
/// the bracket and fail at the other; the bracket then halves, keeping that so, until it is no
/// wider than the tolerance. An evaluation's error ends the search, naming the value.
pub fn bisect_bracket(
    search: &Search,
    runs: usize,
    needed: usize,
    passing: &mut dyn FnMut(f64) -> Result<usize, String>,
) -> Result<Bracket, String> {
    let mut count_at = |value: f64| passing(value).map_err(|e| format!("at {} = {value}: {e}", search.parameter));
    let at_low = count_at(search.low)?;
    let at_high = count_at(search.high)?;
    let (low_passes, high_passes) = (at_low >= needed, at_high >= needed);
    if low_passes == high_passes {
        let counted = if runs > 1 {
            format!(
                " (it passes in {at_low} of {runs} realisations at {}, in {at_high} at {}; a value passes with {needed})",
                search.low, search.high
            )
        } else {
            String::new()
        };
        return Err(format!(
            "requirement {} {} at both ends of [{}, {}]: the bracket holds no boundary{counted}",
            search.requirement,
            if low_passes { "passes" } else { "fails" },
            search.low,
            search.high
        ));
    }
    // Invariant: the verdict at `low` is `low_passes`, at `high` the other.
    let (mut low, mut high) = (search.low, search.high);
    let (mut count_low, mut count_high) = (at_low, at_high);
    while high - low > search.tolerance {
        let middle = 0.5 * (low + high);
        let count = count_at(middle)?;
        if (count >= needed) == low_passes {
            (low, count_low) = (middle, count);
        } else {
            (high, count_high) = (middle, count);
        }
    }
    Ok(if low_passes {
        Bracket { passing_end: low, failing_end: high, passing_count: count_low, failing_count: count_high }
    } else {
        Bracket { passing_end: high, failing_end: low, passing_count: count_high, failing_count: count_low }
    })
}

/// One evaluation of a search: its runs (one per realisation) at one value.
struct SearchEvaluation<'r, 'a> {
    runner: &'r Runner<'a>,
    search: usize,
    /// The how-manieth evaluation of the search (it names the runs' case ids).
    index: usize,
    value: f64,
    runs: usize,
}

impl SearchEvaluation<'_, '_> {
    /// How many runs pass at the value: the ones `evaluated` knows (a resumed search) are not
    /// run again; each new one is handed to `record`, which stops the search by returning false.
    fn passing_runs(
        &self,
        baselines: &Baselines,
        evaluated: &HashMap<i64, Result<bool, String>>,
        jobs: usize,
        record: &mut dyn FnMut(CaseRecord) -> bool,
    ) -> Result<usize, String> {
        let campaign = self.runner.campaign;
        let requirement = &campaign.searches[self.search].requirement;
        let cases: Vec<Case> =
            (0..self.runs).map(|r| campaign.search_case(self.search, self.index, r, self.value)).collect();
        let known: Vec<Option<Result<bool, String>>> = cases.iter().map(|c| evaluated.get(&c.id).cloned()).collect();
        let todo: Vec<Case> = cases.iter().zip(&known).filter(|(_, k)| k.is_none()).map(|(c, _)| c.clone()).collect();
        let mut fresh = run_all(self.runner, &todo, baselines, jobs).into_iter();
        let mut count = 0;
        let mut failure = None;
        for (case, known) in cases.iter().zip(known) {
            let pass = match known {
                Some(pass) => pass,
                None => {
                    let Some(result) = fresh.next() else { return Err("the run was stopped".into()) };
                    let pass = match &result.outcome {
                        Ok(r) => Ok(r.verdicts.get(requirement).is_some_and(|v| v.pass)),
                        Err(error) => Err(error.to_string()),
                    };
                    if !record(result) {
                        return Err("the run was stopped".into());
                    }
                    pass
                }
            };
            match pass {
                Ok(pass) => count += usize::from(pass),
                Err(message) if failure.is_none() => {
                    failure = Some(if self.runs > 1 { format!("{}: {message}", case.label) } else { message })
                }
                Err(_) => {}
            }
        }
        failure.map_or(Ok(count), Err)
    }
}

/// What a caught panic said: its message where it carried one.
fn panic_text(payload: Box<dyn std::any::Any + Send>) -> String {
    match payload.downcast::<String>() {
        Ok(text) => *text,
        Err(payload) => payload.downcast_ref::<&str>().map_or_else(|| "unknown panic".into(), |s| (*s).to_owned()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::VariablePath;

    fn search(low: f64, high: f64, tolerance: f64) -> Search {
        Search {
            name: "edge".into(),
            parameter: VariablePath::parse("controller.gain").unwrap(),
            low,
            high,
            tolerance,
            requirement: "quiet".into(),
            overrides: Default::default(),
            baseline: None,
            fraction: None,
        }
    }

    #[test]
    fn the_needed_passes_are_the_fraction_rounded_up() {
        assert_eq!(needed_passes(None, 10), 10);
        assert_eq!(needed_passes(Some(0.5), 1), 1);
        assert_eq!(needed_passes(Some(0.5), 10), 5);
        assert_eq!(needed_passes(Some(0.3), 10), 3);
        assert_eq!(needed_passes(Some(0.55), 10), 6);
        assert_eq!(needed_passes(Some(0.01), 10), 1);
        assert_eq!(needed_passes(Some(1.0), 20), 20);
    }

    /// A requirement that passes below 0.3 finds 0.3 within the tolerance, from either side,
    /// with the passing end on the passing side, in the evaluations `most_evaluations` counts.
    #[test]
    fn bisection_brackets_the_boundary_within_the_tolerance() {
        for passes_below in [true, false] {
            let s = search(0.0, 1.0, 1e-3);
            let mut evaluations = 0;
            let mut passing = |x: f64| {
                evaluations += 1;
                Ok(usize::from((x < 0.3) == passes_below))
            };
            let bracket = bisect_bracket(&s, 1, 1, &mut passing).unwrap();
            assert!((bracket.passing_end - bracket.failing_end).abs() <= 1e-3);
            assert!(bracket.passing_end.min(bracket.failing_end) <= 0.3);
            assert!(bracket.passing_end.max(bracket.failing_end) >= 0.3);
            assert_eq!(bracket.passing_end < 0.3, passes_below);
            assert_eq!((bracket.passing_count, bracket.failing_count), (1, 0));
            // Both ends, then one per halving of 1 to 1e-3: 2 + ceil(log2(1000)) = 12.
            assert_eq!(evaluations, 12);
        }
    }

    #[test]
    fn over_realisations_a_value_passes_with_the_needed_count() {
        // Of 4 realisations, 4 - floor(4 x) pass at x: with 2 needed, the boundary is x = 0.75.
        let s = search(0.0, 1.0, 1e-4);
        let mut passing = |x: f64| Ok(4 - ((4.0 * x).floor() as usize).min(4));
        let bracket = bisect_bracket(&s, 4, 2, &mut passing).unwrap();
        assert!(bracket.passing_end < 0.75 && bracket.failing_end >= 0.75 && bracket.failing_end - 0.75 <= 1e-4);
        assert_eq!((bracket.passing_count, bracket.failing_count), (2, 1));
    }

    #[test]
    fn a_bracket_without_a_boundary_and_a_failed_evaluation_are_refused_by_name() {
        let s = search(0.0, 1.0, 0.1);
        let refused = bisect_bracket(&s, 1, 1, &mut |_| Ok(1)).unwrap_err();
        assert_eq!(refused, "requirement quiet passes at both ends of [0, 1]: the bracket holds no boundary");
        let refused = bisect_bracket(&s, 3, 2, &mut |_| Ok(0)).unwrap_err();
        assert!(
            refused.contains("fails at both ends") && refused.contains("it passes in 0 of 3 realisations at 0"),
            "{refused}"
        );
        let mut calls = 0;
        let mut failing_in_the_middle = |x: f64| {
            calls += 1;
            if calls == 3 {
                Err("the FMU refused".to_string())
            } else {
                Ok(usize::from(x < 0.3))
            }
        };
        let refused = bisect_bracket(&s, 1, 1, &mut failing_in_the_middle).unwrap_err();
        assert_eq!(refused, "at controller.gain = 0.5: the FMU refused");
    }

    #[test]
    fn a_caught_panic_keeps_its_message() {
        assert_eq!(panic_text(Box::new("a &str")), "a &str");
        assert_eq!(panic_text(Box::new(String::from("a String"))), "a String");
        assert_eq!(panic_text(Box::new(42)), "unknown panic");
    }
}
