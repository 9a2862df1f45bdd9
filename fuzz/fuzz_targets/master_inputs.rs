//! The properties the fuzz targets of the master's and the campaign's readers check, shared with
//! the regression test of every input that ever crashed one (tests/hostile_files.rs includes
//! this file): each reader returns Ok or an error on any text, never panics, and what it
//! accepts holds the invariants the rest of the code relies on.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use mvms_cosim::campaign::distributed::{check_record, Message};
use mvms_cosim::campaign::file::{Catalogue, ValueKind};
use mvms_cosim::campaign::Campaign;
use mvms_cosim::fmu::ModelDescription;
use mvms_cosim::ssd::{parse_parameter_set, SystemStructure};

/// An SSD: a parsed system has components of distinct names and sources that stay inside.
pub fn ssd(text: &str) {
    let read = |p: &Path| {
        if p.ends_with("p.ssv") {
            Ok(r#"<ssv:ParameterSet xmlns:ssv="x" version="1.0" name="p"><ssv:Parameters/></ssv:ParameterSet>"#.into())
        } else {
            Err("no such file".to_string())
        }
    };
    if let Ok(system) = SystemStructure::parse(text, Path::new("f.ssd"), Path::new("."), &read) {
        let mut names: Vec<&str> = system.components.iter().map(|c| c.name.as_str()).collect();
        names.sort_unstable();
        let count = names.len();
        names.dedup();
        assert_eq!(names.len(), count, "two components of one name were accepted");
        for c in &system.components {
            assert!(mvms_cosim::archive::stays_inside(&c.source), "source {:?} leaves the folder", c.source);
        }
    }
}

/// An SSV: a parsed set gives each parameter once.
pub fn ssv(text: &str) {
    if let Ok(values) = parse_parameter_set(text, Path::new("f.ssv")) {
        let mut names: Vec<&str> = values.iter().map(|(n, _)| n.as_str()).collect();
        names.sort_unstable();
        let count = names.len();
        names.dedup();
        assert_eq!(names.len(), count, "a parameter given twice was accepted");
    }
}

/// The master's modelDescription.xml reader: an accepted description names a plain binary and
/// distinct variables, and every dependency is a variable's position.
pub fn model_description(text: &str) {
    if let Ok(d) = ModelDescription::parse(text) {
        assert!(mvms_cosim::archive::is_plain_file_name(&d.model_identifier), "{:?}", d.model_identifier);
        for (k, v) in d.variables.iter().enumerate() {
            assert_eq!(d.position(&v.name), Some(k), "variable {:?} is not found at its place", v.name);
            assert!(d.unsupported(&v.name).is_none(), "variable {:?} is also one the master cannot move", v.name);
            for &input in v.depends_on.iter().flatten() {
                assert!(input < d.variables.len());
            }
        }
    }
}

/// A system of one component `c` whose every variable is a settable Real or Integer, for the
/// campaign reader; `i*` names are Integers.
struct AnyComponent;

impl Catalogue for AnyComponent {
    fn settable(&self, component: &str, _fmu: Option<&Path>, _variable: &str) -> Option<Result<(), String>> {
        (component == "c").then_some(Ok(()))
    }
    fn recordable(&self, component: &str, _variable: &str) -> Option<Result<(), String>> {
        (component == "c").then_some(Ok(()))
    }
    fn swappable(&self, component: &str, _fmu: &Path) -> Option<Result<(), String>> {
        (component == "c").then_some(Ok(()))
    }
    fn kind(&self, _component: &str, _fmu: Option<&Path>, variable: &str) -> Option<ValueKind> {
        Some(if variable.starts_with('i') { ValueKind::Integer } else { ValueKind::Real })
    }
}

/// A folder with an (empty) system file the campaign files name.
fn folder() -> &'static PathBuf {
    static FOLDER: OnceLock<PathBuf> = OnceLock::new();
    FOLDER.get_or_init(|| {
        let folder = std::env::temp_dir().join(format!("mvms-fuzz-campaign-{}", std::process::id()));
        std::fs::create_dir_all(&folder).expect("a temporary folder");
        std::fs::write(folder.join("system.ssd"), "").expect("the system file");
        folder
    })
}

fn parse_campaign(text: &str) -> Option<Campaign> {
    Campaign::parse(&folder().join("c.toml"), text.to_string(), &|_: &Path| Ok(AnyComponent)).ok()
}

/// A campaign file: an accepted campaign has at most MAX_CASES cases, and its first and last
/// cases (and the baseline) can be built.
pub fn campaign(text: &str) {
    if let Some(c) = parse_campaign(text) {
        let count = c.case_count();
        assert!(count as u64 <= mvms_cosim::campaign::file::MAX_CASES);
        for id in [1, count as i64] {
            if count > 0 {
                assert!(c.case(id).is_some(), "case {id} of {count}");
            }
        }
        for case in c.baseline_cases() {
            assert!(case.id <= 0);
        }
    }
}

/// The campaign the ingest target checks records against: a grid of two levels and three
/// seeds, a baseline, two metrics, a requirement and a search.
const INGEST_CAMPAIGN: &str = r#"
system = "system.ssd"
stop = 10.0
step = 0.01
record = ["c.x", "c.y"]
seed = 5
[baseline]
set = { "c.g" = 0.0 }
[[factor]]
parameter = "c.g"
values = [1.0, 2.0]
[[factor]]
parameter = "c.iseed"
seeds = 3
[[metric]]
name = "t"
kind = "transmissibility"
input = "c.x"
output = "c.y"
segment = 64
at = 1.0
[[metric]]
name = "r"
kind = "rms"
signal = "c.y"
[[requirement]]
name = "low"
metric = "r"
max = 1.0
[[search]]
name = "s"
parameter = "c.g"
bracket = [0.0, 10.0]
tolerance = 0.5
requirement = "low"
"#;

/// One line of a worker's output, as `ingest` reads it: a record the checks accept is one the
/// plan gives, with finite numbers and curves of matching lengths.
pub fn ingest(text: &str) {
    static CAMPAIGN: OnceLock<Campaign> = OnceLock::new();
    let campaign = CAMPAIGN.get_or_init(|| parse_campaign(INGEST_CAMPAIGN).expect("the ingest target's campaign"));
    for line in text.lines() {
        let Ok(message) = serde_json::from_str::<Message>(line) else { continue };
        if check_record(campaign, &message).is_ok() {
            if let Message::Case(record) = &message {
                if let Ok(results) = &record.outcome {
                    for curve in results.curves.values() {
                        assert_eq!(curve.frequency.len(), curve.magnitude_db.len());
                    }
                    assert!(results.metrics.values().all(|(a, b)| a.is_finite() && b.is_finite()));
                }
            }
        }
    }
}
