//! The results database of a campaign: SQLite (rusqlite, its bundled SQLite), in DIR/results.db.
//!
//! Each finished case is written in one transaction (the case, its values, metrics, verdicts
//! and curves), with the write-ahead log and `synchronous = FULL`: a process killed at any
//! moment, SIGKILL included, leaves either the whole case or none of it. A resumed run skips the
//! cases the database holds.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use rusqlite::{params, Connection, OptionalExtension};

use super::expand::CaseKind;
use super::metrics::{Curve, Envelope, Verdict};
use super::CampaignError;

/// The layout version of the database; another is refused.
pub const FORMAT: &str = "2";

const SCHEMA: &str = "
CREATE TABLE IF NOT EXISTS campaign (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS components (
    fmu TEXT PRIMARY KEY, guid TEXT NOT NULL, model_name TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS cases (
    id INTEGER PRIMARY KEY,
    kind TEXT NOT NULL CHECK (kind IN ('baseline', 'case', 'search')),
    label TEXT NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('done', 'failed')),
    message TEXT,
    wall_seconds REAL NOT NULL,
    baseline INTEGER);
CREATE TABLE IF NOT EXISTS case_values (
    case_id INTEGER NOT NULL REFERENCES cases(id), position INTEGER NOT NULL,
    name TEXT NOT NULL, value TEXT NOT NULL, PRIMARY KEY (case_id, name));
CREATE TABLE IF NOT EXISTS metrics (
    case_id INTEGER NOT NULL REFERENCES cases(id), name TEXT NOT NULL,
    raw REAL NOT NULL, value REAL NOT NULL, PRIMARY KEY (case_id, name));
CREATE TABLE IF NOT EXISTS verdicts (
    case_id INTEGER NOT NULL REFERENCES cases(id), requirement TEXT NOT NULL,
    pass INTEGER NOT NULL, margin REAL NOT NULL, PRIMARY KEY (case_id, requirement));
CREATE TABLE IF NOT EXISTS curves (
    case_id INTEGER NOT NULL REFERENCES cases(id), metric TEXT NOT NULL,
    frequency BLOB NOT NULL, magnitude_db BLOB NOT NULL, PRIMARY KEY (case_id, metric));
CREATE TABLE IF NOT EXISTS envelopes (
    case_id INTEGER NOT NULL REFERENCES cases(id), metric TEXT NOT NULL,
    time BLOB NOT NULL, low BLOB NOT NULL, high BLOB NOT NULL, limit_value REAL,
    PRIMARY KEY (case_id, metric));
CREATE TABLE IF NOT EXISTS searches (
    name TEXT PRIMARY KEY, parameter TEXT NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('done', 'failed')), message TEXT,
    boundary REAL, passing_end REAL, failing_end REAL, evaluations INTEGER NOT NULL,
    realisations INTEGER, passing_count INTEGER, failing_count INTEGER, fraction REAL);
";

/// One finished case, as it is written.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CaseRecord {
    pub id: i64,
    pub kind: CaseKind,
    pub label: String,
    pub columns: Vec<(String, String)>,
    /// Err: why the case failed (stored as its text).
    pub outcome: Result<CaseResults, CaseError>,
    pub wall_seconds: f64,
    /// The id of the baseline case it was compared with.
    #[serde(default)]
    pub baseline: Option<i64>,
}

#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct CaseResults {
    /// name -> (measured, value).
    pub metrics: BTreeMap<String, (f64, f64)>,
    pub verdicts: BTreeMap<String, Verdict>,
    pub curves: BTreeMap<String, Curve>,
    /// The envelopes of the metrics that keep one (`envelope = true`).
    #[serde(default)]
    pub envelopes: BTreeMap<String, Envelope>,
}

/// Why a case failed. The store keeps its text, which is all a case read back from it has.
#[derive(Debug, Clone, PartialEq, thiserror::Error, serde::Serialize, serde::Deserialize)]
pub enum CaseError {
    /// The master refused the case or failed running it: a value an FMU refuses, a failed step.
    #[error("{0}")]
    Simulation(String),
    /// Its recorded histories could not be written (`histories = true`).
    #[error("{0}")]
    History(String),
    /// A metric or a requirement cannot be evaluated on what the case recorded.
    #[error("{0}")]
    Evaluation(String),
    /// The baseline case it is compared with has no results.
    #[error("the results of baseline case {0} are missing")]
    MissingBaseline(i64),
    /// A panic in the master or a model, caught: a bug.
    #[error("internal error (a bug; please report it): {0}")]
    Internal(String),
}

/// A case as the database holds it.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredCase {
    pub id: i64,
    pub kind: CaseKind,
    pub label: String,
    pub done: bool,
    pub message: Option<String>,
    pub wall_seconds: f64,
    /// The factor values, in the order of the factors.
    pub columns: Vec<(String, String)>,
    pub results: Option<CaseResults>,
    /// The id of the baseline case it was compared with.
    pub baseline: Option<i64>,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SearchRecord {
    pub name: String,
    pub parameter: String,
    /// Ok((boundary = the passing end, the failing end)) or why the search failed.
    pub outcome: Result<(f64, f64), String>,
    /// Runs made (each evaluation of a search over realisations runs every realisation).
    pub evaluations: usize,
    /// A search over realisations: how many passed at each end.
    #[serde(default)]
    pub over: Option<OverRealisations>,
}

/// What a search over realisations found at the ends of its final bracket: of `realisations`
/// runs, how many passed at the passing end and at the failing end, against the fraction asked.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OverRealisations {
    pub realisations: usize,
    pub passing_count: usize,
    pub failing_count: usize,
    pub fraction: f64,
}

impl OverRealisations {
    /// The sampling error of a fraction p of n, sqrt(p (1 - p) / n): the standard error of the
    /// binomial proportion (docs/campaigns.md, "Searches over realisations").
    pub fn standard_error(count: usize, n: usize) -> f64 {
        let p = count as f64 / n as f64;
        (p * (1.0 - p) / n as f64).sqrt()
    }
}

pub struct Store {
    path: PathBuf,
    connection: Connection,
    /// Held by a store that writes: the folder is this process's until the store is dropped.
    _lock: Option<FolderLock>,
}

/// The exclusive lock of a results folder (DIR/results.lock, holding the owner's process id):
/// one process at a time writes a folder's database, so that a second run, a restart of another
/// campaign file or an ingest cannot mix two campaigns in one store. The operating system
/// releases it when the process ends, however it ends.
#[derive(Debug)]
pub struct FolderLock {
    _file: std::fs::File,
}

impl FolderLock {
    pub fn take(folder: &Path) -> Result<FolderLock, CampaignError> {
        use std::io::{Read, Seek, Write};
        let path = folder.join("results.lock");
        let fail = |reason: String| CampaignError::Store { path: folder.to_path_buf(), reason };
        std::fs::create_dir_all(folder).map_err(|e| fail(format!("cannot make the folder: {e}")))?;
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| fail(format!("cannot open its lock {}: {e}", path.display())))?;
        match file.try_lock() {
            Ok(()) => {
                let _ = file.set_len(0);
                let _ = file.rewind();
                let _ = write!(file, "{}", std::process::id());
                let _ = file.flush();
                Ok(FolderLock { _file: file })
            }
            Err(std::fs::TryLockError::WouldBlock) => {
                let mut owner = String::new();
                let _ = file.read_to_string(&mut owner);
                let owner = owner.trim();
                let owner = if owner.is_empty() { "another process".to_string() } else { format!("process {owner}") };
                Err(fail(format!(
                    "is in use by {owner} (a campaign run, plan or ingest writing its results); wait for it to end, or use another folder"
                )))
            }
            Err(std::fs::TryLockError::Error(e)) => Err(fail(format!("cannot lock {}: {e}", path.display()))),
        }
    }
}

fn blob(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// The doubles of a stored array; a blob that is not a whole number of them is refused.
fn floats(bytes: &[u8]) -> Result<Vec<f64>, String> {
    if !bytes.len().is_multiple_of(8) {
        return Err(format!("holds {} bytes, not a whole number of 8-byte numbers", bytes.len()));
    }
    Ok(bytes.chunks_exact(8).map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]])).collect())
}

/// A stored curve, checked: as many magnitudes as frequencies, every frequency finite.
fn envelope_of(time: &[u8], low: &[u8], high: &[u8], limit: Option<f64>) -> Result<Envelope, String> {
    let (time, low, high) = (floats(time)?, floats(low)?, floats(high)?);
    if time.len() != low.len() || time.len() != high.len() {
        return Err(format!("{} times for {} least and {} largest values", time.len(), low.len(), high.len()));
    }
    if time.windows(2).any(|w| w[0].partial_cmp(&w[1]).is_none_or(|o| o.is_gt())) {
        return Err("its times do not increase".into());
    }
    Ok(Envelope { time, low, high, limit })
}

fn curve_of(frequency: &[u8], magnitude: &[u8]) -> Result<Curve, String> {
    let frequency = floats(frequency).map_err(|e| format!("its frequencies: {e}"))?;
    let magnitude_db = floats(magnitude).map_err(|e| format!("its magnitudes: {e}"))?;
    if frequency.len() != magnitude_db.len() {
        return Err(format!("{} frequencies but {} magnitudes", frequency.len(), magnitude_db.len()));
    }
    if let Some(f) = frequency.iter().find(|f| !f.is_finite()) {
        return Err(format!("a frequency of {f} Hz"));
    }
    Ok(Curve { frequency, magnitude_db })
}

impl Store {
    fn fail(&self, e: rusqlite::Error) -> CampaignError {
        CampaignError::Store { path: self.path.clone(), reason: e.to_string() }
    }

    /// Opens (or creates) DIR/results.db for the campaign whose file has `digest`. A database
    /// of another campaign file is refused unless `restart`, which empties it.
    ///
    /// # Errors
    /// [`CampaignError::Store`] for a database of another campaign file (without `restart`),
    /// of another layout version, held by another run, or that SQLite cannot open or create.
    pub fn open(folder: &Path, digest: &str, text: &str, restart: bool) -> Result<Store, CampaignError> {
        let path = folder.join("results.db");
        let fail = |reason: String| CampaignError::Store { path: path.clone(), reason };
        let lock = FolderLock::take(folder)?;
        let connection = Connection::open(&path).map_err(|e| fail(e.to_string()))?;
        let store = Store { path: path.clone(), connection, _lock: Some(lock) };
        store
            .connection
            .execute_batch("PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON;")
            .map_err(|e| store.fail(e))?;
        if restart {
            store
                .connection
                .execute_batch(
                    "DROP TABLE IF EXISTS curves; DROP TABLE IF EXISTS envelopes; DROP TABLE IF EXISTS verdicts; DROP TABLE IF EXISTS metrics;
                     DROP TABLE IF EXISTS case_values; DROP TABLE IF EXISTS cases; DROP TABLE IF EXISTS searches;
                     DROP TABLE IF EXISTS components; DROP TABLE IF EXISTS campaign;",
                )
                .map_err(|e| store.fail(e))?;
        }
        store.connection.execute_batch(SCHEMA).map_err(|e| store.fail(e))?;
        let known = |key: &str| -> Result<Option<String>, CampaignError> {
            store
                .connection
                .query_row("SELECT value FROM campaign WHERE key = ?1", [key], |r| r.get(0))
                .optional()
                .map_err(|e| store.fail(e))
        };
        match (known("format")?, known("digest")?) {
            (None, _) => {
                let tx = store.connection.unchecked_transaction().map_err(|e| store.fail(e))?;
                for (key, value) in [("format", FORMAT), ("digest", digest), ("file", text)] {
                    tx.execute("INSERT INTO campaign (key, value) VALUES (?1, ?2)", [key, value])
                        .map_err(|e| store.fail(e))?;
                }
                tx.commit().map_err(|e| store.fail(e))?;
            }
            (Some(format), _) if format != FORMAT => {
                return Err(fail(format!(
                    "holds results in layout {format}; this build reads layout {FORMAT} (rerun with --restart)"
                )));
            }
            (Some(_), Some(old)) if old != digest => {
                return Err(fail(format!(
                    "holds results of another version of the campaign file (digest {old}, the file now {digest}); \
                     rerun with --restart to discard them, or use another --output"
                )));
            }
            _ => {}
        }
        Ok(store)
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Keeps what the report and the summaries need to know of the campaign file
    /// (super::summary::Layout, as JSON) beside its text.
    pub fn set_campaign_value(&self, key: &str, value: &str) -> Result<(), CampaignError> {
        self.connection
            .execute("INSERT OR REPLACE INTO campaign (key, value) VALUES (?1, ?2)", [key, value])
            .map(drop)
            .map_err(|e| self.fail(e))
    }

    /// Records the GUID of every FMU the campaign uses; a rebuilt FMU (another GUID) under a
    /// name the database knows is refused: its results would not be comparable.
    pub fn record_fmus(&self, fmus: &[(String, String, String)]) -> Result<(), CampaignError> {
        for (fmu, guid, model_name) in fmus {
            let known: Option<String> = self
                .connection
                .query_row("SELECT guid FROM components WHERE fmu = ?1", [fmu], |r| r.get(0))
                .optional()
                .map_err(|e| self.fail(e))?;
            match known {
                Some(old) if &old != guid => {
                    return Err(CampaignError::Store {
                        path: self.path.clone(),
                        reason: format!(
                            "holds results of {fmu} with GUID {old}, which is now {guid}; rerun with --restart"
                        ),
                    })
                }
                Some(_) => {}
                None => {
                    self.connection
                        .execute(
                            "INSERT INTO components (fmu, guid, model_name) VALUES (?1, ?2, ?3)",
                            params![fmu, guid, model_name],
                        )
                        .map_err(|e| self.fail(e))?;
                }
            }
        }
        Ok(())
    }

    /// The ids of the finished cases (done or failed).
    pub fn finished(&self) -> Result<HashMap<i64, bool>, CampaignError> {
        let mut statement = self.connection.prepare("SELECT id, status FROM cases").map_err(|e| self.fail(e))?;
        let rows = statement
            .query_map([], |r| Ok((r.get::<_, i64>(0)?, r.get::<_, String>(1)? == "done")))
            .map_err(|e| self.fail(e))?;
        rows.collect::<Result<_, _>>().map_err(|e| self.fail(e))
    }

    /// A finished case's metric values and verdicts (for the baseline and for searches).
    pub fn results(&self, id: i64) -> Result<Option<Result<CaseResults, String>>, CampaignError> {
        let status: Option<(String, Option<String>)> = self
            .connection
            .query_row("SELECT status, message FROM cases WHERE id = ?1", [id], |r| Ok((r.get(0)?, r.get(1)?)))
            .optional()
            .map_err(|e| self.fail(e))?;
        let Some((status, message)) = status else { return Ok(None) };
        if status != "done" {
            return Ok(Some(Err(message.unwrap_or_default())));
        }
        self.done_results(id).map(|r| Some(Ok(r)))
    }

    /// The metrics, verdicts and curves of a case that is done.
    fn done_results(&self, id: i64) -> Result<CaseResults, CampaignError> {
        let mut results = CaseResults::default();
        let mut metrics = self
            .connection
            .prepare("SELECT name, raw, value FROM metrics WHERE case_id = ?1")
            .map_err(|e| self.fail(e))?;
        for row in metrics
            .query_map([id], |r| Ok((r.get::<_, String>(0)?, (r.get::<_, f64>(1)?, r.get::<_, f64>(2)?))))
            .map_err(|e| self.fail(e))?
        {
            let (name, value) = row.map_err(|e| self.fail(e))?;
            results.metrics.insert(name, value);
        }
        let mut verdicts = self
            .connection
            .prepare("SELECT requirement, pass, margin FROM verdicts WHERE case_id = ?1")
            .map_err(|e| self.fail(e))?;
        for row in verdicts
            .query_map([id], |r| {
                Ok((r.get::<_, String>(0)?, Verdict { pass: r.get::<_, i64>(1)? != 0, margin: r.get(2)? }))
            })
            .map_err(|e| self.fail(e))?
        {
            let (name, verdict) = row.map_err(|e| self.fail(e))?;
            results.verdicts.insert(name, verdict);
        }
        let mut curves = self
            .connection
            .prepare("SELECT metric, frequency, magnitude_db FROM curves WHERE case_id = ?1")
            .map_err(|e| self.fail(e))?;
        for row in curves
            .query_map([id], |r| Ok((r.get::<_, String>(0)?, r.get::<_, Vec<u8>>(1)?, r.get::<_, Vec<u8>>(2)?)))
            .map_err(|e| self.fail(e))?
        {
            let (name, frequency, magnitude) = row.map_err(|e| self.fail(e))?;
            let curve = curve_of(&frequency, &magnitude).map_err(|reason| CampaignError::Store {
                path: self.path.clone(),
                reason: format!("case {id}: the curve of metric {name}: {reason}"),
            })?;
            results.curves.insert(name, curve);
        }
        let mut envelopes = self
            .connection
            .prepare("SELECT metric, time, low, high, limit_value FROM envelopes WHERE case_id = ?1")
            .map_err(|e| self.fail(e))?;
        for row in envelopes
            .query_map([id], |r| {
                Ok((
                    r.get::<_, String>(0)?,
                    [r.get::<_, Vec<u8>>(1)?, r.get::<_, Vec<u8>>(2)?, r.get::<_, Vec<u8>>(3)?],
                    r.get::<_, Option<f64>>(4)?,
                ))
            })
            .map_err(|e| self.fail(e))?
        {
            let (name, [time, low, high], limit) = row.map_err(|e| self.fail(e))?;
            let envelope = envelope_of(&time, &low, &high, limit).map_err(|reason| CampaignError::Store {
                path: self.path.clone(),
                reason: format!("case {id}: the envelope of metric {name}: {reason}"),
            })?;
            results.envelopes.insert(name, envelope);
        }
        Ok(results)
    }

    /// Writes a finished case, all of it or none.
    pub fn insert_case(&self, case: &CaseRecord) -> Result<(), CampaignError> {
        let tx = self.connection.unchecked_transaction().map_err(|e| self.fail(e))?;
        let (status, message) = match &case.outcome {
            Ok(_) => ("done", None),
            Err(error) => ("failed", Some(error.to_string())),
        };
        tx.execute(
            "INSERT INTO cases (id, kind, label, status, message, wall_seconds, baseline) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
            params![case.id, case.kind.name(), case.label, status, message, case.wall_seconds, case.baseline],
        )
        .map_err(|e| self.fail(e))?;
        for (position, (name, value)) in case.columns.iter().enumerate() {
            tx.execute(
                "INSERT INTO case_values (case_id, position, name, value) VALUES (?1, ?2, ?3, ?4)",
                params![case.id, position as i64, name, value],
            )
            .map_err(|e| self.fail(e))?;
        }
        if let Ok(results) = &case.outcome {
            for (name, (raw, value)) in &results.metrics {
                tx.execute(
                    "INSERT INTO metrics (case_id, name, raw, value) VALUES (?1, ?2, ?3, ?4)",
                    params![case.id, name, raw, value],
                )
                .map_err(|e| self.fail(e))?;
            }
            for (name, verdict) in &results.verdicts {
                tx.execute(
                    "INSERT INTO verdicts (case_id, requirement, pass, margin) VALUES (?1, ?2, ?3, ?4)",
                    params![case.id, name, verdict.pass as i64, verdict.margin],
                )
                .map_err(|e| self.fail(e))?;
            }
            for (name, curve) in &results.curves {
                tx.execute(
                    "INSERT INTO curves (case_id, metric, frequency, magnitude_db) VALUES (?1, ?2, ?3, ?4)",
                    params![case.id, name, blob(&curve.frequency), blob(&curve.magnitude_db)],
                )
                .map_err(|e| self.fail(e))?;
            }
            for (name, e) in &results.envelopes {
                tx.execute(
                    "INSERT INTO envelopes (case_id, metric, time, low, high, limit_value) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
                    params![case.id, name, blob(&e.time), blob(&e.low), blob(&e.high), e.limit],
                )
                .map_err(|e| self.fail(e))?;
            }
        }
        tx.commit().map_err(|e| self.fail(e))
    }

    pub fn search_finished(&self, name: &str) -> Result<bool, CampaignError> {
        let found: Option<i64> = self
            .connection
            .query_row("SELECT 1 FROM searches WHERE name = ?1", [name], |r| r.get(0))
            .optional()
            .map_err(|e| self.fail(e))?;
        Ok(found.is_some())
    }

    pub fn insert_search(&self, search: &SearchRecord) -> Result<(), CampaignError> {
        let (status, message, boundary, failing) = match &search.outcome {
            Ok((boundary, failing)) => ("done", None, Some(*boundary), Some(*failing)),
            Err(message) => ("failed", Some(message.as_str()), None, None),
        };
        let over = search.over.as_ref();
        self.connection
            .execute(
                "INSERT INTO searches (name, parameter, status, message, boundary, passing_end, failing_end, evaluations,
                                       realisations, passing_count, failing_count, fraction)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?5, ?6, ?7, ?8, ?9, ?10, ?11)",
                params![
                    search.name,
                    search.parameter,
                    status,
                    message,
                    boundary,
                    failing,
                    search.evaluations as i64,
                    over.map(|o| o.realisations as i64),
                    over.map(|o| o.passing_count as i64),
                    over.map(|o| o.failing_count as i64),
                    over.map(|o| o.fraction),
                ],
            )
            .map(drop)
            .map_err(|e| self.fail(e))
    }

    /// Every case as one table ([`table_of`] of [`Store::cases`]).
    pub fn table(&self) -> Result<(Vec<String>, Vec<Vec<String>>), CampaignError> {
        Ok(table_of(&self.cases()?))
    }

    /// The searches: name, parameter, status, boundary, failing end, evaluations, message.
    pub fn searches(&self) -> Result<Vec<SearchRecord>, CampaignError> {
        let mut statement = self
            .connection
            .prepare(
                "SELECT name, parameter, status, message, boundary, failing_end, evaluations,
                        realisations, passing_count, failing_count, fraction FROM searches ORDER BY name",
            )
            .map_err(|e| self.fail(e))?;
        let rows = statement
            .query_map([], |r| {
                let outcome = if r.get::<_, String>(2)? == "done" {
                    Ok((r.get::<_, f64>(4)?, r.get::<_, f64>(5)?))
                } else {
                    Err(r.get::<_, Option<String>>(3)?.unwrap_or_default())
                };
                Ok(SearchRecord {
                    name: r.get(0)?,
                    parameter: r.get(1)?,
                    outcome,
                    evaluations: r.get::<_, i64>(6)? as usize,
                    over: match (
                        r.get::<_, Option<i64>>(7)?,
                        r.get::<_, Option<i64>>(8)?,
                        r.get::<_, Option<i64>>(9)?,
                        r.get::<_, Option<f64>>(10)?,
                    ) {
                        (Some(n), Some(passing), Some(failing), Some(fraction)) => Some(OverRealisations {
                            realisations: n.max(0) as usize,
                            passing_count: passing.max(0) as usize,
                            failing_count: failing.max(0) as usize,
                            fraction,
                        }),
                        _ => None,
                    },
                })
            })
            .map_err(|e| self.fail(e))?;
        rows.collect::<Result<_, _>>().map_err(|e| self.fail(e))
    }

    /// Every case with its factor values and (when done) its results, by id.
    pub fn cases(&self) -> Result<Vec<StoredCase>, CampaignError> {
        let mut statement = self
            .connection
            .prepare("SELECT id, kind, label, status, message, wall_seconds, baseline FROM cases ORDER BY id")
            .map_err(|e| self.fail(e))?;
        let heads = statement
            .query_map([], |r| {
                Ok((
                    r.get::<_, i64>(0)?,
                    r.get::<_, String>(1)?,
                    r.get::<_, String>(2)?,
                    r.get::<_, String>(3)?,
                    r.get::<_, Option<String>>(4)?,
                    r.get::<_, f64>(5)?,
                    r.get::<_, Option<i64>>(6)?,
                ))
            })
            .map_err(|e| self.fail(e))?
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| self.fail(e))?;
        let mut values = self
            .connection
            .prepare("SELECT name, value FROM case_values WHERE case_id = ?1 ORDER BY position")
            .map_err(|e| self.fail(e))?;
        let mut cases = Vec::with_capacity(heads.len());
        for (id, kind, label, status, message, wall_seconds, baseline) in heads {
            let kind = kind.parse::<CaseKind>().map_err(|reason| CampaignError::Store {
                path: self.path.clone(),
                reason: format!("case {id}: {reason}"),
            })?;
            let columns = values
                .query_map([id], |r| Ok((r.get::<_, String>(0)?, r.get::<_, String>(1)?)))
                .map_err(|e| self.fail(e))?
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| self.fail(e))?;
            let done = status == "done";
            let results = if done { Some(self.done_results(id)?) } else { None };
            cases.push(StoredCase { id, kind, label, done, message, wall_seconds, columns, results, baseline });
        }
        Ok(cases)
    }

    /// A value of the campaign table: `digest`, `file` (the campaign file's text), `format`.
    pub fn campaign_value(&self, key: &str) -> Result<Option<String>, CampaignError> {
        self.connection
            .query_row("SELECT value FROM campaign WHERE key = ?1", [key], |r| r.get(0))
            .optional()
            .map_err(|e| self.fail(e))
    }

    /// Opens an existing results database for reading (`export`, `report`).
    ///
    /// # Errors
    /// [`CampaignError::Store`] for a folder without a results database or with one that is not
    /// a campaign's (no layout version) or of another layout.
    pub fn open_existing(folder: &Path) -> Result<Store, CampaignError> {
        let path = folder.join("results.db");
        if !path.is_file() {
            return Err(CampaignError::Store { path, reason: "does not exist (run the campaign first)".into() });
        }
        // Read-write: a reader of a write-ahead-logged database may have to make its index file.
        let connection = Connection::open_with_flags(&path, rusqlite::OpenFlags::SQLITE_OPEN_READ_WRITE)
            .map_err(|e| CampaignError::Store { path: path.clone(), reason: e.to_string() })?;
        let store = Store { path, connection, _lock: None };
        match store.campaign_value("format") {
            Ok(Some(format)) if format == FORMAT => Ok(store),
            Ok(Some(format)) => Err(CampaignError::Store {
                path: store.path.clone(),
                reason: format!(
                    "holds results in layout {format}; this build reads layout {FORMAT} (rerun the campaign with --restart)"
                ),
            }),
            Ok(None) => Err(CampaignError::Store {
                path: store.path.clone(),
                reason: "is not the results database of a campaign (it has no layout version)".into(),
            }),
            Err(e) => Err(e),
        }
    }

    /// Opens an existing results database for writing (`ingest`), holding the folder's lock.
    ///
    /// # Errors
    /// As [`Store::open_existing`], and when another run holds the folder.
    pub fn open_existing_locked(folder: &Path) -> Result<Store, CampaignError> {
        if !folder.join("results.db").is_file() {
            return Store::open_existing(folder);
        }
        let lock = FolderLock::take(folder)?;
        let mut store = Store::open_existing(folder)?;
        store._lock = Some(lock);
        Ok(store)
    }

    /// The files of the store, which no output may overwrite: the database, its write-ahead log
    /// and index, and the lock.
    pub fn files(folder: &Path) -> Vec<PathBuf> {
        ["results.db", "results.db-wal", "results.db-shm", "results.lock"].iter().map(|n| folder.join(n)).collect()
    }
}

/// Cases as one table: case, kind, label, status, the factor columns (in the order the factors
/// give them), the metric values, each requirement's pass and margin, wall time and message;
/// metrics and requirements by name.
pub fn table_of(cases: &[StoredCase]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut first_position: HashMap<&str, usize> = HashMap::new();
    let mut metric_names = std::collections::BTreeSet::new();
    let mut requirement_names = std::collections::BTreeSet::new();
    for case in cases {
        for (position, (name, _)) in case.columns.iter().enumerate() {
            let at = first_position.entry(name.as_str()).or_insert(position);
            *at = (*at).min(position);
        }
        if let Some(results) = &case.results {
            metric_names.extend(results.metrics.keys().map(String::as_str));
            requirement_names.extend(results.verdicts.keys().map(String::as_str));
        }
    }
    let mut value_names: Vec<(usize, &str)> = first_position.into_iter().map(|(name, at)| (at, name)).collect();
    value_names.sort_unstable();
    let mut header: Vec<String> = ["case", "kind", "label", "status"].map(String::from).to_vec();
    header.extend(value_names.iter().map(|(_, n)| n.to_string()));
    header.extend(metric_names.iter().map(|n| n.to_string()));
    for r in &requirement_names {
        header.push(format!("{r}.pass"));
        header.push(format!("{r}.margin"));
    }
    header.extend(["wall_seconds", "message"].map(String::from));

    let empty = CaseResults::default();
    let rows = cases
        .iter()
        .map(|case| {
            let results = case.results.as_ref().unwrap_or(&empty);
            let status = if case.done { "done" } else { "failed" };
            let mut row =
                vec![case.id.to_string(), case.kind.name().to_string(), case.label.clone(), status.to_string()];
            row.extend(value_names.iter().map(|(_, n)| {
                case.columns.iter().find(|(name, _)| name == n).map(|(_, v)| v.clone()).unwrap_or_default()
            }));
            row.extend(
                metric_names.iter().map(|n| results.metrics.get(*n).map(|(_, v)| format!("{v:?}")).unwrap_or_default()),
            );
            for r in &requirement_names {
                match results.verdicts.get(*r) {
                    Some(v) => row.extend([v.pass.to_string(), format!("{:?}", v.margin)]),
                    None => row.extend([String::new(), String::new()]),
                }
            }
            row.push(format!("{:?}", case.wall_seconds));
            row.push(case.message.clone().unwrap_or_default());
            row
        })
        .collect();
    (header, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder for one test.
    fn folder(name: &str) -> PathBuf {
        let folder = std::env::temp_dir().join(format!("mvms-store-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&folder);
        folder
    }

    fn done_case(id: i64) -> CaseRecord {
        let mut results = CaseResults::default();
        results.metrics.insert("level".into(), (0.5, -6.02));
        results.verdicts.insert("quiet".into(), Verdict { pass: true, margin: 1.25 });
        results.curves.insert("t".into(), Curve { frequency: vec![0.5, 1.0], magnitude_db: vec![-3.0, -9.5] });
        let envelope = Envelope { time: vec![0.0, 0.5], low: vec![-1.0, -2.0], high: vec![1.0, 2.0], limit: Some(3.0) };
        results.envelopes.insert("level".into(), envelope);
        CaseRecord {
            id,
            kind: CaseKind::Grid,
            label: format!("c.p={id}"),
            // Not in alphabetical order: the store keeps the factors' order.
            columns: vec![("c.p".into(), id.to_string()), ("b.q".into(), "x".into())],
            outcome: Ok(results),
            wall_seconds: 0.25,
            baseline: Some(0),
        }
    }

    #[test]
    fn a_case_reads_back_as_it_was_written_and_a_failed_one_keeps_its_reason() {
        let dir = folder("round-trip");
        let store = Store::open(&dir, "d1", "text", false).unwrap();
        let baseline = CaseRecord {
            id: 0,
            kind: CaseKind::Baseline,
            label: "baseline".into(),
            columns: Vec::new(),
            outcome: Err(CaseError::MissingBaseline(7)),
            wall_seconds: 0.0,
            baseline: None,
        };
        store.insert_case(&baseline).unwrap();
        let case = done_case(3);
        store.insert_case(&case).unwrap();
        let finished = store.finished().unwrap();
        assert_eq!(finished, HashMap::from([(0, false), (3, true)]));
        assert_eq!(store.results(0).unwrap(), Some(Err("the results of baseline case 7 are missing".into())));
        assert_eq!(store.results(3).unwrap(), Some(Ok(case.outcome.clone().unwrap())));
        assert_eq!(store.results(4).unwrap(), None);
        let cases = store.cases().unwrap();
        assert_eq!(cases.len(), 2);
        let stored = &cases[1];
        assert_eq!((stored.id, stored.kind, stored.label.as_str(), stored.done), (3, CaseKind::Grid, "c.p=3", true));
        assert_eq!(stored.columns, case.columns);
        assert_eq!(stored.results.as_ref(), case.outcome.as_ref().ok());
        assert_eq!((stored.wall_seconds, stored.baseline), (0.25, Some(0)));
        assert_eq!(cases[0].message.as_deref(), Some("the results of baseline case 7 are missing"));
        // A case is written once: a second write of the same id is refused, and changes nothing.
        assert!(store.insert_case(&case).is_err());
        assert_eq!(store.cases().unwrap(), cases);
        drop(store);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_table_has_the_factors_in_their_order_then_metrics_and_verdicts() {
        let dir = folder("table");
        let store = Store::open(&dir, "d1", "text", false).unwrap();
        store.insert_case(&done_case(1)).unwrap();
        let (header, rows) = store.table().unwrap();
        assert_eq!(
            header,
            [
                "case",
                "kind",
                "label",
                "status",
                "c.p",
                "b.q",
                "level",
                "quiet.pass",
                "quiet.margin",
                "wall_seconds",
                "message"
            ]
        );
        assert_eq!(rows, vec![vec!["1", "case", "c.p=1", "done", "1", "x", "-6.02", "true", "1.25", "0.25", ""]]);
        drop(store);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn another_campaign_file_another_layout_and_a_rebuilt_fmu_are_refused() {
        let dir = folder("refusals");
        let store = Store::open(&dir, "d1", "text", false).unwrap();
        store.record_fmus(&[("a.fmu".into(), "{1}".into(), "A".into())]).unwrap();
        store.record_fmus(&[("a.fmu".into(), "{1}".into(), "A".into())]).unwrap();
        let refused = store.record_fmus(&[("a.fmu".into(), "{2}".into(), "A".into())]).err().unwrap().to_string();
        assert!(refused.contains("holds results of a.fmu with GUID {1}, which is now {2}"), "{refused}");
        store.insert_case(&done_case(1)).unwrap();
        drop(store);
        let refused = Store::open(&dir, "d2", "text", false).err().unwrap().to_string();
        assert!(refused.contains("another version of the campaign file (digest d1, the file now d2)"), "{refused}");
        // --restart empties it for the new file.
        let store = Store::open(&dir, "d2", "text", true).unwrap();
        assert!(store.cases().unwrap().is_empty());
        store.set_campaign_value("format", "1").unwrap();
        drop(store);
        let refused = Store::open(&dir, "d2", "text", false).err().unwrap().to_string();
        assert!(refused.contains("holds results in layout 1; this build reads layout 2"), "{refused}");
        let refused = Store::open_existing(&dir).err().unwrap().to_string();
        assert!(refused.contains("layout 1"), "{refused}");
        std::fs::remove_dir_all(&dir).unwrap();
        let refused = Store::open_existing(&dir).err().unwrap().to_string();
        assert!(refused.contains("does not exist (run the campaign first)"), "{refused}");
    }

    #[test]
    fn one_writer_at_a_time_holds_the_folder() {
        let dir = folder("lock");
        let store = Store::open(&dir, "d1", "text", false).unwrap();
        let refused = Store::open(&dir, "d1", "text", false).err().unwrap().to_string();
        assert!(refused.contains(&format!("is in use by process {}", std::process::id())), "{refused}");
        // A reader does not need the lock.
        assert!(Store::open_existing(&dir).is_ok());
        drop(store);
        assert!(Store::open(&dir, "d1", "text", false).is_ok());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_damaged_curve_or_envelope_is_refused_naming_the_case_and_the_metric() {
        let dir = folder("damage");
        let store = Store::open(&dir, "d1", "text", false).unwrap();
        store.insert_case(&done_case(5)).unwrap();
        store.connection.execute("UPDATE curves SET magnitude_db = x'0102030405' WHERE case_id = 5", []).unwrap();
        let refused = store.cases().err().unwrap().to_string();
        assert!(refused.contains("case 5: the curve of metric t: its magnitudes: holds 5 bytes"), "{refused}");
        store.connection.execute("DELETE FROM curves", []).unwrap();
        let backwards = blob(&[1.0, 0.0]);
        store.connection.execute("UPDATE envelopes SET time = ?1 WHERE case_id = 5", [backwards]).unwrap();
        let refused = store.cases().err().unwrap().to_string();
        assert!(refused.contains("case 5: the envelope of metric level: its times do not increase"), "{refused}");
        drop(store);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn searches_read_back_with_their_counts_over_realisations() {
        let dir = folder("searches");
        let store = Store::open(&dir, "d1", "text", false).unwrap();
        let over = OverRealisations { realisations: 10, passing_count: 6, failing_count: 4, fraction: 0.5 };
        let found = SearchRecord {
            name: "b".into(),
            parameter: "c.p".into(),
            outcome: Ok((0.25, 0.26)),
            evaluations: 40,
            over: Some(over),
        };
        let failed = SearchRecord {
            name: "a".into(),
            parameter: "c.q".into(),
            outcome: Err("why".into()),
            evaluations: 2,
            over: None,
        };
        store.insert_search(&found).unwrap();
        store.insert_search(&failed).unwrap();
        assert!(store.search_finished("a").unwrap() && !store.search_finished("c").unwrap());
        // By name.
        assert_eq!(store.searches().unwrap(), vec![failed, found]);
        drop(store);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_binomial_standard_error_is_sqrt_p_q_over_n() {
        assert_eq!(OverRealisations::standard_error(5, 20), (0.25f64 * 0.75 / 20.0).sqrt());
        assert_eq!(OverRealisations::standard_error(0, 20), 0.0);
    }
}
