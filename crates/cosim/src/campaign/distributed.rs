//! What a runner on other machines (python/mvms_campaign, on Dask) calls through the `mvms`
//! command: the plan of what is left, one case or one search run where the worker is, and
//! the results written into the database by the one process that owns it.
//!
//! A worker needs the `mvms` binary, the campaign file, and the system and FMUs it names at
//! the same paths (docs/campaigns.md). It sends back JSON, whose numbers serde_json writes in
//! the shortest form that reads back to the same bits, so a case run on a worker is stored as
//! the same bits as a case run locally.

use std::collections::HashMap;
use std::path::Path;

use super::expand::search_of_id;
use super::file::Campaign;
use super::run::{bisect, most_runs, open_store, Baselines, Runner};
use super::store::{CaseRecord, SearchRecord, Store};
use super::CampaignError;
use crate::{FmuCache, System};

/// What is left to run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Plan {
    /// The campaign file's digest, which `ingest` checks.
    pub digest: String,
    /// The campaign has baseline cases.
    pub has_baseline: bool,
    /// The baseline cases left to run: they run first, since the others are compared with them.
    pub baselines: Vec<i64>,
    pub cases: Vec<i64>,
    /// Indices of the searches not finished.
    pub searches: Vec<usize>,
}

/// One line a worker sends back.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Message {
    Case(CaseRecord),
    Search(SearchRecord),
}

/// Opens (or creates) the store as `campaign run` does and says what is left.
///
/// # Errors
/// The system cannot be read, or the errors of [`super::run::open_store`].
pub fn plan(campaign: &Campaign, output: &Path, restart: bool) -> Result<Plan, CampaignError> {
    let store = open_store(campaign, &System::read(&campaign.system)?, output, restart)?;
    let finished = store.finished()?;
    let mut searches = Vec::new();
    for (s, search) in campaign.searches.iter().enumerate() {
        if !store.search_finished(&search.name)? {
            searches.push(s);
        }
    }
    Ok(Plan {
        digest: campaign.digest.clone(),
        has_baseline: !campaign.baselines.is_empty(),
        baselines: campaign.baseline_ids().into_iter().filter(|id| !finished.contains_key(id)).collect(),
        cases: (1..=campaign.case_count() as i64).filter(|id| !finished.contains_key(id)).collect(),
        searches,
    })
}

fn needs_baselines(campaign: &Campaign, baselines: Option<&Baselines>) -> Result<(), CampaignError> {
    if !campaign.baselines.is_empty() && baselines.is_none() {
        return Err(CampaignError::Baseline(
            "this campaign has baselines: pass their results (--baseline, as `campaign baseline` prints them)".into(),
        ));
    }
    Ok(())
}

/// Runs case `id` (0, -1, ...: a baseline) where this process is.
///
/// # Errors
/// An id the campaign has no case for, a system that cannot be read, or a campaign with
/// baselines whose results are not passed or do not hold the case's. The case's own failure is in the record, not an error.
pub fn run_case(campaign: &Campaign, id: i64, baselines: Option<&Baselines>) -> Result<CaseRecord, CampaignError> {
    let case = if id <= 0 { campaign.baseline_case(id) } else { campaign.case(id) };
    let case = case.ok_or_else(|| CampaignError::File {
        path: campaign.path.clone(),
        line: 0,
        reason: format!(
            "the campaign has no case {id} (its cases are 1 to {}, its baselines 0 to -{})",
            campaign.case_count(),
            campaign.baseline_ids().len().saturating_sub(1)
        ),
    })?;
    if id > 0 {
        needs_baselines(campaign, baselines)?;
    }
    let system = System::read(&campaign.system)?;
    let cache = FmuCache::default();
    let own = Baselines::default();
    let baseline = baselines.unwrap_or(&own).of(&case).map_err(|e| CampaignError::Baseline(e.to_string()))?;
    Ok(Runner::new(campaign, &system, &cache, None).run(&case, baseline))
}

/// Runs search `s` from its start where this process is: its evaluations, then its result.
///
/// # Errors
/// A search the campaign does not have, a system that cannot be read, or a campaign with
/// baselines whose results are not passed.
pub fn run_search(campaign: &Campaign, s: usize, baselines: Option<&Baselines>) -> Result<Vec<Message>, CampaignError> {
    if s >= campaign.searches.len() {
        return Err(CampaignError::File {
            path: campaign.path.clone(),
            line: 0,
            reason: format!("the campaign has {} searches; there is no search {s}", campaign.searches.len()),
        });
    }
    needs_baselines(campaign, baselines)?;
    let system = System::read(&campaign.system)?;
    let cache = FmuCache::default();
    let runner = Runner::new(campaign, &system, &cache, None);
    let mut messages = Vec::new();
    let own = Baselines::default();
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let record = bisect(&runner, s, baselines.unwrap_or(&own), &HashMap::new(), jobs, &mut |case| {
        messages.push(Message::Case(case));
        true
    });
    messages.push(Message::Search(record));
    Ok(messages)
}

/// Writes what workers sent into the store of `folder`, which must hold `campaign`. Every
/// record is checked against the campaign's plan before anything is written: a case id the
/// plan has, of the kind and with the label and factor values the plan gives it, the metrics,
/// verdicts and curves the campaign defines with finite numbers and curves of matching lengths;
/// a search the campaign has, within its bracket and its most evaluations. A record that fails
/// the check refuses the whole input, naming the line. A case or search already there (a task
/// that ran twice after a worker was lost) is skipped. Returns how many were written.
///
/// # Errors
/// [`CampaignError::File`] naming the record that does not fit the plan (nothing is then
/// written); [`CampaignError::Store`] when the store cannot be opened or written.
pub fn ingest(campaign: &Campaign, folder: &Path, messages: &[Message]) -> Result<usize, CampaignError> {
    let store = Store::open_existing_locked(folder)?;
    let held = store.campaign_value("digest")?.unwrap_or_default();
    if held != campaign.digest {
        return Err(CampaignError::Store {
            path: store.path().to_path_buf(),
            reason: format!(
                "holds the campaign of digest {held}, not {} ({})",
                campaign.digest,
                campaign.path.display()
            ),
        });
    }
    for (k, message) in messages.iter().enumerate() {
        check_record(campaign, message).map_err(|reason| CampaignError::Store {
            path: store.path().to_path_buf(),
            reason: format!("record {} is not one of the campaign's plan: {reason}; nothing was written", k + 1),
        })?;
    }
    let finished = store.finished()?;
    let mut written = 0;
    for message in messages {
        match message {
            Message::Case(record) if !finished.contains_key(&record.id) => {
                store.insert_case(record)?;
                written += 1;
            }
            Message::Search(record) if !store.search_finished(&record.name)? => {
                store.insert_search(record)?;
                written += 1;
            }
            _ => {}
        }
    }
    Ok(written)
}

/// Whether a worker's record is one the campaign's plan can give (see [`ingest`]).
pub fn check_record(campaign: &Campaign, message: &Message) -> Result<(), String> {
    match message {
        Message::Case(record) => check_case(campaign, record),
        Message::Search(record) => {
            let (s, search) = campaign
                .searches
                .iter()
                .enumerate()
                .find(|(_, search)| search.name == record.name)
                .ok_or_else(|| format!("the campaign has no search {:?}", record.name))?;
            if record.parameter != search.parameter.to_string() {
                return Err(format!("search {} sets {}, not {}", search.name, search.parameter, record.parameter));
            }
            if record.evaluations > most_runs(campaign, s) {
                return Err(format!(
                    "search {} makes at most {} runs, not {}",
                    search.name,
                    most_runs(campaign, s),
                    record.evaluations
                ));
            }
            if let Some(over) = &record.over {
                let runs = campaign.runs_per_evaluation(s);
                if search.fraction != Some(over.fraction)
                    || over.realisations != runs
                    || over.passing_count > runs
                    || over.failing_count > runs
                {
                    return Err(format!(
                        "search {}: counts {} and {} of {} realisations at fraction {} are not the campaign's ({runs} realisations, fraction {:?})",
                        search.name, over.passing_count, over.failing_count, over.realisations, over.fraction, search.fraction
                    ));
                }
            }
            if let Ok((boundary, failing)) = record.outcome {
                let inside = |x: f64| x.is_finite() && search.low <= x && x <= search.high;
                if !(inside(boundary) && inside(failing)) {
                    return Err(format!(
                        "search {}: {boundary} and {failing} are not both in its bracket [{}, {}]",
                        search.name, search.low, search.high
                    ));
                }
            }
            Ok(())
        }
    }
}

fn check_case(campaign: &Campaign, record: &CaseRecord) -> Result<(), String> {
    let id = record.id;
    let expected = if id <= 0 {
        campaign.baseline_case(id).ok_or_else(|| {
            format!(
                "case {id} would be a baseline, and the campaign has {} baseline cases",
                campaign.baseline_ids().len()
            )
        })?
    } else if (1..=campaign.case_count() as i64).contains(&id) {
        campaign.case(id).ok_or_else(|| format!("the campaign has no case {id}"))?
    } else {
        let (s, run) = search_of_id(id).unwrap_or((usize::MAX, 0));
        if s >= campaign.searches.len() || run >= most_runs(campaign, s) {
            return Err(format!(
                "case {id} is neither the baseline, a grid case (1 to {}) nor a search's evaluation",
                campaign.case_count()
            ));
        }
        // A search's evaluation: the value is the bisection's, which only the run knows; it
        // must lie in the bracket.
        let search = &campaign.searches[s];
        let runs = campaign.runs_per_evaluation(s);
        let Some((name, value)) = record.columns.first() else {
            return Err(format!("case {id} is an evaluation of search {} and sets no value", search.name));
        };
        let x = value.parse::<f64>().ok().filter(|x| x.is_finite() && search.low <= *x && *x <= search.high);
        if *name != search.parameter.to_string() || x.is_none() {
            return Err(format!(
                "case {id} is an evaluation of search {}: {name} = {value} is not {} in [{}, {}]",
                search.name, search.parameter, search.low, search.high
            ));
        }
        // The evaluation the plan gives at that value, checked like any other case below.
        campaign.search_case(s, run / runs, run % runs, x.unwrap_or_default())
    };
    if record.kind != expected.kind {
        return Err(format!("case {id} is a {}, not a {}", expected.kind, record.kind));
    }
    if record.baseline != expected.baseline {
        return Err(format!("case {id} is compared with baseline {:?}, not {:?}", expected.baseline, record.baseline));
    }
    if record.label != expected.label || record.columns != expected.columns {
        return Err(format!(
            "case {id} is {:?} with {:?}; the record says {:?} with {:?}",
            expected.label, expected.columns, record.label, record.columns
        ));
    }
    check_results(campaign, record)
}

fn check_results(campaign: &Campaign, record: &CaseRecord) -> Result<(), String> {
    let id = record.id;
    if !(record.wall_seconds.is_finite() && record.wall_seconds >= 0.0) {
        return Err(format!("case {id}: a wall time of {} s", record.wall_seconds));
    }
    let Ok(results) = &record.outcome else { return Ok(()) };
    let metrics: Vec<&str> = campaign.metrics.iter().map(|m| m.name.as_str()).collect();
    let given: Vec<&str> = results.metrics.keys().map(String::as_str).collect();
    let mut wanted = metrics.clone();
    wanted.sort_unstable();
    if given != wanted {
        return Err(format!("case {id} gives the metrics {given:?}; the campaign's are {wanted:?}"));
    }
    if let Some((name, (raw, value))) = results.metrics.iter().find(|(_, (r, v))| !(r.is_finite() && v.is_finite())) {
        return Err(format!("case {id}: metric {name} = {raw} ({value}) is not finite"));
    }
    let mut requirements: Vec<&str> = campaign.requirements.iter().map(|r| r.name.as_str()).collect();
    requirements.sort_unstable();
    let verdicts: Vec<&str> = results.verdicts.keys().map(String::as_str).collect();
    if verdicts != requirements {
        return Err(format!(
            "case {id} gives the verdicts {verdicts:?}; the campaign's requirements are {requirements:?}"
        ));
    }
    if let Some((name, v)) = results.verdicts.iter().find(|(_, v)| !v.margin.is_finite()) {
        return Err(format!("case {id}: requirement {name} has a margin of {}", v.margin));
    }
    for (name, curve) in &results.curves {
        let transmissibility = campaign
            .metrics
            .iter()
            .any(|m| &m.name == name && matches!(m.kind, super::file::MetricKind::Transmissibility { .. }));
        if !transmissibility {
            return Err(format!("case {id}: a curve of {name}, which is no transmissibility of the campaign"));
        }
        if curve.frequency.len() != curve.magnitude_db.len() {
            return Err(format!(
                "case {id}: the curve of {name} has {} frequencies and {} magnitudes",
                curve.frequency.len(),
                curve.magnitude_db.len()
            ));
        }
        if let Some(f) = curve.frequency.iter().find(|f| !f.is_finite()) {
            return Err(format!("case {id}: the curve of {name} has a frequency of {f} Hz"));
        }
    }
    for (name, envelope) in &results.envelopes {
        if !campaign.metrics.iter().any(|m| &m.name == name && m.envelope) {
            return Err(format!("case {id}: an envelope of {name}, which is no metric of the campaign that keeps one"));
        }
        let n = envelope.time.len();
        if envelope.low.len() != n || envelope.high.len() != n || n > super::metrics::ENVELOPE_BINS {
            return Err(format!(
                "case {id}: the envelope of {name} has {n} times, {} least and {} largest values (at most {})",
                envelope.low.len(),
                envelope.high.len(),
                super::metrics::ENVELOPE_BINS
            ));
        }
        if envelope
            .time
            .iter()
            .chain(&envelope.low)
            .chain(&envelope.high)
            .chain(&envelope.limit)
            .any(|x| !x.is_finite())
        {
            return Err(format!("case {id}: the envelope of {name} holds a number that is not finite"));
        }
    }
    Ok(())
}
