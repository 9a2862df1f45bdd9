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

use super::expand::BASELINE_ID;
use super::file::Campaign;
use super::run::{bisect, open_store, Baseline, Runner};
use super::store::{CaseRecord, SearchRecord, Store};
use super::CampaignError;
use crate::cosim::{FmuCache, System};

/// What is left to run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Plan {
    /// The campaign file's digest, which `ingest` checks.
    pub digest: String,
    /// The campaign has a baseline case.
    pub has_baseline: bool,
    /// The baseline case has to run first.
    pub baseline: bool,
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
        has_baseline: campaign.baseline.is_some(),
        baseline: campaign.baseline.is_some() && !finished.contains_key(&BASELINE_ID),
        cases: (1..=campaign.case_count() as i64).filter(|id| !finished.contains_key(id)).collect(),
        searches,
    })
}

fn needs_baseline(campaign: &Campaign, baseline: Option<&Baseline>) -> Result<(), CampaignError> {
    if campaign.baseline.is_some() && baseline.is_none() {
        return Err(CampaignError::Baseline("this campaign has a baseline: pass its results (--baseline)".into()));
    }
    Ok(())
}

/// Runs case `id` (0: the baseline) where this process is.
pub fn run_case(campaign: &Campaign, id: i64, baseline: Option<&Baseline>) -> Result<CaseRecord, CampaignError> {
    let case = if id == BASELINE_ID { campaign.baseline_case() } else { campaign.case(id) };
    let case = case.ok_or_else(|| CampaignError::File {
        path: campaign.path.clone(),
        line: 0,
        reason: format!("the campaign has no case {id} (its cases are 1 to {})", campaign.case_count()),
    })?;
    if id != BASELINE_ID {
        needs_baseline(campaign, baseline)?;
    }
    let system = System::read(&campaign.system)?;
    let cache = FmuCache::default();
    Ok(Runner::new(campaign, &system, &cache, None).run(&case, if id == BASELINE_ID { None } else { baseline }))
}

/// Runs search `s` from its start where this process is: its evaluations, then its result.
pub fn run_search(campaign: &Campaign, s: usize, baseline: Option<&Baseline>) -> Result<Vec<Message>, CampaignError> {
    if s >= campaign.searches.len() {
        return Err(CampaignError::File {
            path: campaign.path.clone(),
            line: 0,
            reason: format!("the campaign has {} searches; there is no search {s}", campaign.searches.len()),
        });
    }
    needs_baseline(campaign, baseline)?;
    let system = System::read(&campaign.system)?;
    let cache = FmuCache::default();
    let runner = Runner::new(campaign, &system, &cache, None);
    let mut messages = Vec::new();
    let own = Baseline::default();
    let record = bisect(&runner, s, baseline.unwrap_or(&own), &HashMap::new(), &mut |case| {
        messages.push(Message::Case(case));
        true
    });
    messages.push(Message::Search(record));
    Ok(messages)
}

/// Writes what workers sent into the store of `folder`, which must hold the campaign of
/// `digest`. A case or search already there (a task that ran twice after a worker was lost)
/// is skipped. Returns how many were written.
pub fn ingest(folder: &Path, digest: &str, messages: &[Message]) -> Result<usize, CampaignError> {
    let store = Store::open_existing(folder)?;
    let held = store.campaign_value("digest")?.unwrap_or_default();
    if held != digest {
        return Err(CampaignError::Store {
            path: store.path().to_path_buf(),
            reason: format!("holds the campaign of digest {held}, not {digest}"),
        });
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
