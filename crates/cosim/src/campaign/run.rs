//! Running a campaign: the baseline first, then the grid's cases and the searches on `jobs`
//! threads, each finished case written to the store by the one thread that owns it.

use std::collections::{BTreeMap, HashMap, VecDeque};
use std::panic::AssertUnwindSafe;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Mutex};
use std::time::Instant;

use super::expand::{search_case_id, Case};
use super::file::{Campaign, Factor};
use super::metrics::{judge, measure, value};
use super::store::{CaseRecord, CaseResults, OverRealisations, SearchRecord, Store};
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
    pub fn of(&self, case: &Case) -> Result<Option<&Baseline>, String> {
        match case.baseline {
            None => Ok(None),
            Some(id) => {
                self.0.get(&id).map(Some).ok_or_else(|| format!("the results of baseline case {id} are missing"))
            }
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
        let outcome =
            std::panic::catch_unwind(AssertUnwindSafe(|| self.evaluate(case, baseline))).unwrap_or_else(|payload| {
                Err(format!("internal error (a bug; please report it): {}", panic_text(payload)))
            });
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

    fn evaluate(&self, case: &Case, baseline: Option<&Baseline>) -> Result<CaseResults, String> {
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
            record_mean: false,
            quiet: true,
            algorithm: Algorithm::Jacobi,
            // The runner keeps the cores busy with cases, one thread each.
            threads: 1,
        };
        let mut simulation = Simulation::with_fmus(self.system, &options, self.cache).map_err(|e| e.to_string())?;
        let sampling_frequency = 1.0 / (simulation.step_size() * campaign.record_every as f64);
        let mut history = History { names: simulation.recorded_names.clone(), ..History::default() };
        simulation.run(&mut history, &mut |_| {}).map_err(|e| e.to_string())?;
        drop(simulation);
        if let Some(folder) = &self.histories {
            write_history(&folder.join(format!("case-{}.csv", case.id)), &history).map_err(|e| e.to_string())?;
        }

        let mut results = CaseResults::default();
        let mut raw = BTreeMap::new();
        for metric in &campaign.metrics {
            let measured = measure(metric, &history, sampling_frequency)?;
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
            let v = value(metric, measured, reference_raw)?;
            values.insert(metric.name.clone(), v);
            results.metrics.insert(metric.name.clone(), (measured, v));
        }
        let reference_values = baseline.map_or(&values, |b| &b.values);
        for requirement in &campaign.requirements {
            results.verdicts.insert(requirement.name.clone(), judge(requirement, &values, reference_values)?);
        }
        Ok(results)
    }
}

/// The record of a finished case.
fn record(case: &Case, outcome: Result<CaseResults, String>, wall_seconds: f64) -> CaseRecord {
    CaseRecord {
        id: case.id,
        kind: case.kind.name().into(),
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
            slot.into_inner().unwrap_or_else(|poisoned| poisoned.into_inner()).unwrap_or_else(|| {
                record(case, Err("internal error (a bug; please report it): the run left no record".into()), 0.0)
            })
        })
        .collect()
}

/// The boundary of a search's requirement by bisection. The requirement must pass at one end
/// of the bracket and fail at the other; the bracket then halves, keeping that so, until it is
/// no wider than the tolerance. The boundary reported is the passing end.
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
    // The fewest passing runs that make a value pass.
    let needed = match search.fraction {
        Some(fraction) if runs > 1 => ((fraction * runs as f64) - 1e-9).ceil().max(1.0) as usize,
        _ => runs,
    };
    let mut evaluations = 0;
    // How many runs pass at `value`.
    let mut passing = |value: f64, evaluations: &mut usize| -> Result<usize, String> {
        let k = *evaluations;
        *evaluations += 1;
        let cases: Vec<Case> = (0..runs).map(|r| campaign.search_case(s, k, r, value)).collect();
        let known: Vec<Option<Result<bool, String>>> = cases.iter().map(|c| evaluated.get(&c.id).cloned()).collect();
        let todo: Vec<Case> = cases.iter().zip(&known).filter(|(_, k)| k.is_none()).map(|(c, _)| c.clone()).collect();
        let mut fresh = run_all(runner, &todo, baselines, jobs).into_iter();
        let mut count = 0;
        let mut failure = None;
        for (case, known) in cases.iter().zip(known) {
            let pass = match known {
                Some(pass) => pass,
                None => {
                    let Some(result) = fresh.next() else { return Err("the run was stopped".into()) };
                    let pass = match &result.outcome {
                        Ok(r) => Ok(r.verdicts.get(&search.requirement).is_some_and(|v| v.pass)),
                        Err(message) => Err(message.clone()),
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
                    failure = Some(if runs > 1 { format!("{}: {message}", case.label) } else { message })
                }
                Err(_) => {}
            }
        }
        failure.map_or(Ok(count), Err)
    };
    let mut counts = (0, 0);
    let outcome = (|| -> Result<(f64, f64), String> {
        let at_low = passing(search.low, &mut evaluations)
            .map_err(|e| format!("at {} = {}: {e}", search.parameter, search.low))?;
        let at_high = passing(search.high, &mut evaluations)
            .map_err(|e| format!("at {} = {}: {e}", search.parameter, search.high))?;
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
            let count =
                passing(middle, &mut evaluations).map_err(|e| format!("at {} = {middle}: {e}", search.parameter))?;
            if (count >= needed) == low_passes {
                (low, count_low) = (middle, count);
            } else {
                (high, count_high) = (middle, count);
            }
        }
        Ok(if low_passes {
            counts = (count_low, count_high);
            (low, high)
        } else {
            counts = (count_high, count_low);
            (high, low)
        })
    })();
    let over = match (search.fraction, runs > 1, &outcome) {
        (Some(fraction), true, Ok(_)) => {
            Some(OverRealisations { realisations: runs, passing_count: counts.0, failing_count: counts.1, fraction })
        }
        _ => None,
    };
    SearchRecord {
        name: search.name.clone(),
        parameter: search.parameter.to_string(),
        outcome,
        evaluations: evaluations * runs,
        over,
    }
}

/// What a caught panic said: its message where it carried one.
fn panic_text(payload: Box<dyn std::any::Any + Send>) -> String {
    match payload.downcast::<String>() {
        Ok(text) => *text,
        Err(payload) => payload.downcast_ref::<&str>().map_or_else(|| "unknown panic".into(), |s| (*s).to_owned()),
    }
}
