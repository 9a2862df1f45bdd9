//! The campaign file (TOML; docs/campaigns.md): what it may hold, and the checks that refuse a
//! malformed one with its line and the reason before any case runs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use super::CampaignError;
use crate::VariablePath;

/// The longest transmissibility segment: 2^24 samples (a Hann window and FFT of 256 MiB each).
pub const MAX_SEGMENT: usize = 1 << 24;

/// The largest campaign file read: a scenario table of thousands of rows is below 1 MB.
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// A campaign as read from its file, every name checked against the system's FMUs.
#[derive(Debug, Clone)]
pub struct Campaign {
    pub path: PathBuf,
    /// The file's text, and its FNV-1a digest (what a resumed run must find unchanged).
    pub text: String,
    pub digest: String,
    pub system: PathBuf,
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    /// Record every this many steps (from `record_interval`; 1 without it).
    pub record_every: usize,
    pub record: Vec<VariablePath>,
    pub seed: u64,
    /// Write each case's recorded histories to DIR/histories/.
    pub histories: bool,
    /// Values and FMU swaps every case starts from.
    pub base: Overrides,
    /// The baselines: the cases relative metrics and requirements are taken against (the open
    /// loop of the same plant), each case against its own ([`Campaign::baseline_of`]).
    pub baselines: Vec<NamedBaseline>,
    /// The factor whose levels name their cases' baseline, and the baseline of each level.
    pub baseline_factor: Option<(usize, Vec<usize>)>,
    pub factors: Vec<Factor>,
    /// The factor whose levels are realisations of the same design (noise seeds): an index of
    /// `factors`. Its cases are summarised over its levels (docs/campaigns.md, "Realisations"),
    /// its first level is the reference realisation, and a search with a `fraction` evaluates
    /// every one of its levels.
    pub realisations: Option<usize>,
    /// The scenarios (level labels) the report draws one by one (`[report] scenarios`).
    pub report_scenarios: Vec<String>,
    /// How many samples the random factors draw, and how.
    pub samples: usize,
    pub sampling: Sampling,
    pub metrics: Vec<Metric>,
    pub requirements: Vec<Requirement>,
    pub searches: Vec<Search>,
    /// The Latin-hypercube strata of each random factor (by name), drawn once: a case then
    /// costs nothing more than its own sample.
    pub strata: BTreeMap<String, Vec<usize>>,
}

/// A baseline: its values and swaps over the campaign's base, and the factors whose levels it
/// takes from the case it serves (`per`: one baseline case per level of each, so that a case
/// with seed k is compared with the open loop of seed k).
#[derive(Debug, Clone, PartialEq)]
pub struct NamedBaseline {
    pub name: String,
    pub overrides: Overrides,
    /// Indices of `Campaign::factors`.
    pub per: Vec<usize>,
}

/// Parameter values (as text, parsed by the variable's type when the FMU is known, as
/// `mvms simulate --set` does) and component swaps.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    pub values: Vec<(VariablePath, String)>,
    pub replacements: Vec<(String, PathBuf)>,
}

/// One dimension of the campaign: the cases are the cartesian product of the factors' levels
/// (the last factor varying fastest), times the samples of the random factors.
#[derive(Debug, Clone, PartialEq)]
pub enum Factor {
    /// Levels of one or several parameters that move together (`parameter` or `parameters`
    /// with `values`).
    /// `labels` name the levels (a scenario table: each level a row of paired values).
    Levels { name: String, parameters: Vec<VariablePath>, levels: Vec<Vec<String>>, labels: Option<Vec<String>> },
    /// Another FMU in a component's place.
    Swap { name: String, component: String, fmus: Vec<PathBuf> },
    /// `count` seeds for an Integer parameter, derived from the campaign seed and the level.
    Seeds { name: String, parameter: VariablePath, count: usize },
    /// One value per sample of the random factors.
    Random { name: String, parameter: VariablePath, distribution: Distribution },
}

impl Factor {
    pub fn name(&self) -> &str {
        match self {
            Factor::Levels { name, .. }
            | Factor::Swap { name, .. }
            | Factor::Seeds { name, .. }
            | Factor::Random { name, .. } => name,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    Uniform {
        low: f64,
        high: f64,
    },
    Normal {
        mean: f64,
        deviation: f64,
    },
    /// Uniform within +-percent of a nominal value.
    Relative {
        nominal: f64,
        percent: f64,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Sampling {
    #[default]
    MonteCarlo,
    LatinHypercube,
}

/// A number computed from one case's recorded histories.
#[derive(Debug, Clone, PartialEq)]
pub struct Metric {
    pub name: String,
    pub kind: MetricKind,
    /// The time window the metric looks at, s (the whole run without it).
    pub from: Option<f64>,
    pub to: Option<f64>,
    /// 20 log10 of an RMS or a largest absolute value (so that a relative one is a ratio in dB).
    pub decibels: bool,
    /// The value minus the baseline case's value of the same metric.
    pub relative: bool,
    /// Added last (the study's "distance from 20 dB below the open loop" is relative + 20).
    pub offset: f64,
    /// Keep the signal's envelope (its least and largest value in each of
    /// [`super::metrics::ENVELOPE_BINS`] spans of time) for the report's history plot.
    pub envelope: bool,
    /// A parameter whose value, in each case, is the signal's limit (+-value), drawn beside the
    /// envelope: a saturation level, say.
    pub limit: Option<VariablePath>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum MetricKind {
    /// |H| in dB of the H1 estimate from input to output (Hann-windowed segments of `segment`
    /// samples, half overlapping), at a frequency or as the peak in a band, Hz.
    Transmissibility {
        input: VariablePath,
        output: VariablePath,
        segment: usize,
        at: Frequencies,
    },
    Rms(VariablePath),
    MaxAbs(VariablePath),
    /// The fraction of recorded samples where the (Boolean) signal is non-zero.
    FractionTrue(VariablePath),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Frequencies {
    At(f64),
    PeakIn(f64, f64),
}

/// A metric against a limit (or against the baseline's value plus a limit).
#[derive(Debug, Clone, PartialEq)]
pub struct Requirement {
    pub name: String,
    pub metric: String,
    pub bound: Bound,
    pub limit: f64,
    pub relative: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    AtMost,
    AtLeast,
}

/// The boundary of a requirement along one parameter, by bisection.
#[derive(Debug, Clone, PartialEq)]
pub struct Search {
    pub name: String,
    pub parameter: VariablePath,
    pub low: f64,
    pub high: f64,
    pub tolerance: f64,
    pub requirement: String,
    /// Values and swaps of this search, over the campaign's base.
    pub overrides: Overrides,
    /// The baseline its relative metrics use (an index of `Campaign::baselines`).
    pub baseline: Option<usize>,
    /// Over realisations: a value passes when the requirement passes in at least this fraction
    /// of the realisations factor's levels (each evaluation runs all of them).
    pub fraction: Option<f64>,
}

// ---- the file as TOML gives it ----

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCampaign {
    system: Spanned<String>,
    start: Option<Spanned<f64>>,
    stop: Option<Spanned<f64>>,
    step: Option<Spanned<f64>>,
    record: Spanned<Vec<Spanned<String>>>,
    record_interval: Option<Spanned<f64>>,
    seed: u64,
    #[serde(default)]
    histories: bool,
    #[serde(default)]
    set: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
    #[serde(default)]
    replace: BTreeMap<Spanned<String>, Spanned<String>>,
    /// One `[baseline]` table, or `[[baseline]]` tables each with a name.
    baseline: Option<Spanned<RawBaselines>>,
    #[serde(default)]
    factor: Vec<Spanned<RawFactor>>,
    random: Option<Spanned<RawRandom>>,
    #[serde(default)]
    metric: Vec<Spanned<RawMetric>>,
    #[serde(default)]
    requirement: Vec<Spanned<RawRequirement>>,
    #[serde(default)]
    search: Vec<Spanned<RawSearch>>,
    report: Option<Spanned<RawReport>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawReport {
    #[serde(default)]
    scenarios: Vec<String>,
}

/// The baselines as the file gives them: one `[baseline]` table or several `[[baseline]]`
/// tables (true). Read straight from the document, so that their keys keep their places.
struct RawBaselines(Vec<RawBaseline>, bool);

impl<'de> Deserialize<'de> for RawBaselines {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::value::{MapAccessDeserializer, SeqAccessDeserializer};
        struct Tables;
        impl<'de> serde::de::Visitor<'de> for Tables {
            type Value = RawBaselines;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a [baseline] table or [[baseline]] tables")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<RawBaselines, A::Error> {
                RawBaseline::deserialize(MapAccessDeserializer::new(map)).map(|b| RawBaselines(vec![b], false))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, seq: A) -> Result<RawBaselines, A::Error> {
                Vec::<RawBaseline>::deserialize(SeqAccessDeserializer::new(seq)).map(|all| RawBaselines(all, true))
            }
        }
        deserializer.deserialize_any(Tables)
    }
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawBaseline {
    name: Option<String>,
    #[serde(default)]
    set: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
    #[serde(default)]
    replace: BTreeMap<Spanned<String>, Spanned<String>>,
    #[serde(default)]
    per: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFactor {
    name: Option<String>,
    parameter: Option<Spanned<String>>,
    parameters: Option<Vec<Spanned<String>>>,
    values: Option<Vec<Spanned<toml::Value>>>,
    labels: Option<Spanned<Vec<String>>>,
    /// The baseline of each level, by name.
    baselines: Option<Spanned<Vec<String>>>,
    replace: Option<Spanned<String>>,
    fmus: Option<Vec<String>>,
    seeds: Option<usize>,
    distribution: Option<Spanned<String>>,
    low: Option<f64>,
    high: Option<f64>,
    mean: Option<f64>,
    deviation: Option<f64>,
    nominal: Option<f64>,
    percent: Option<f64>,
    /// The levels are realisations of one design (noise seeds), summarised over.
    #[serde(default)]
    realisations: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRandom {
    samples: usize,
    #[serde(default)]
    method: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMetric {
    name: String,
    kind: Spanned<String>,
    input: Option<Spanned<String>>,
    output: Option<Spanned<String>>,
    signal: Option<Spanned<String>>,
    segment: Option<usize>,
    at: Option<f64>,
    band: Option<[f64; 2]>,
    from: Option<f64>,
    to: Option<f64>,
    #[serde(default)]
    decibels: bool,
    #[serde(default)]
    relative: bool,
    #[serde(default)]
    offset: f64,
    #[serde(default)]
    envelope: bool,
    limit: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRequirement {
    name: String,
    metric: Spanned<String>,
    max: Option<f64>,
    min: Option<f64>,
    #[serde(default)]
    relative: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSearch {
    name: String,
    parameter: Spanned<String>,
    bracket: Spanned<[f64; 2]>,
    tolerance: f64,
    requirement: Spanned<String>,
    baseline: Option<Spanned<String>>,
    #[serde(default)]
    set: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
    #[serde(default)]
    replace: BTreeMap<Spanned<String>, Spanned<String>>,
    fraction: Option<Spanned<f64>>,
}

/// What the checks need to know of the system: its components, and for each the variables a
/// campaign may set (parameters and inputs) and record (any), from the FMUs' descriptions.
pub trait Catalogue {
    /// None: no such component.
    fn settable(&self, component: &str, fmu: Option<&Path>, variable: &str) -> Option<Result<(), String>>;
    fn recordable(&self, component: &str, variable: &str) -> Option<Result<(), String>>;
    /// Can `fmu` stand in for the component? Err: why not.
    fn swappable(&self, component: &str, fmu: &Path) -> Option<Result<(), String>>;
    /// The type of a settable variable, where the catalogue knows it.
    fn kind(&self, _component: &str, _fmu: Option<&Path>, _variable: &str) -> Option<ValueKind> {
        None
    }
    /// Whether `value` can be set on the variable as a run sets it (Err: why not); a catalogue
    /// that does not know the types accepts every value.
    fn accepts(&self, _component: &str, _fmu: Option<&Path>, _variable: &str, _value: &str) -> Result<(), String> {
        Ok(())
    }
    /// The system's own default experiment: start, stop and step, s, where it gives them;
    /// `None` where the catalogue does not know the system's (then the checks that need them
    /// are left to the run).
    fn experiment(&self) -> Option<[Option<f64>; 3]> {
        None
    }
}

/// The type of a settable variable, as far as the checks of factors need it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    Real,
    /// An Integer or an Enumeration.
    Integer,
    Boolean,
    Other,
}

/// The most cases a campaign may have (grid cases, each random sample counted): a million
/// cases is weeks of the six-DoF loops on one machine, and the plan of a distributed run lists
/// every case id. Counted with overflow checks before anything is created.
pub const MAX_CASES: u64 = 1_000_000;

/// Turns byte offsets into `file: line N`.
struct Lines<'a> {
    path: &'a Path,
    text: &'a str,
}

impl Lines<'_> {
    fn fail(&self, at: std::ops::Range<usize>, reason: impl Into<String>) -> CampaignError {
        let line = self.text[..at.start.min(self.text.len())].matches('\n').count() + 1;
        CampaignError::File { path: self.path.to_path_buf(), line, reason: reason.into() }
    }
}

fn value_text(value: &toml::Value) -> Option<String> {
    match value {
        toml::Value::Float(x) => Some(format!("{x:?}")),
        toml::Value::Integer(i) => Some(i.to_string()),
        toml::Value::Boolean(b) => Some(b.to_string()),
        toml::Value::String(s) => Some(s.clone()),
        _ => None,
    }
}

impl Campaign {
    pub fn read(path: &Path) -> Result<Campaign, CampaignError> {
        let text = mvms_files::bounded::read_text(path, MAX_FILE_BYTES).map_err(|e| CampaignError::File {
            path: path.to_path_buf(),
            line: 0,
            reason: e.to_string(),
        })?;
        Campaign::parse(path, text, &|system: &Path| super::SystemCatalogue::load(system))
    }

    /// Parses `text` (the contents of `path`), with the system's catalogue from `catalogue`
    /// (given the system's path, relative names resolved against the campaign file's folder).
    pub fn parse<C: Catalogue>(
        path: &Path,
        text: String,
        catalogue: &dyn Fn(&Path) -> Result<C, CampaignError>,
    ) -> Result<Campaign, CampaignError> {
        let lines = Lines { path, text: &text };
        let raw: RawCampaign = toml::from_str(&text).map_err(|e| {
            let at = e.span().unwrap_or(0..0);
            lines.fail(at, e.message().to_string())
        })?;
        let folder = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let system = folder.join(raw.system.get_ref());
        if !system.is_file() {
            return Err(lines.fail(raw.system.span(), format!("system {} does not exist", system.display())));
        }
        let catalogue = catalogue(&system)?;
        let checker = Checker { lines: &lines, catalogue: &catalogue, folder: &folder };

        for (name, value, positive) in
            [("start", &raw.start, false), ("stop", &raw.stop, true), ("step", &raw.step, true)]
        {
            if let Some(value) = value {
                let v = *value.get_ref();
                if !v.is_finite() || (positive && v <= 0.0) {
                    let what = if positive { "a positive, finite" } else { "a finite" };
                    return Err(lines.fail(value.span(), format!("{name} = {v} must be {what} number of seconds")));
                }
            }
        }
        let (start, stop, step) = (
            raw.start.as_ref().map(|v| *v.get_ref()),
            raw.stop.as_ref().map(|v| *v.get_ref()),
            raw.step.as_ref().map(|v| *v.get_ref()),
        );
        let record_every = match &raw.record_interval {
            None => 1,
            Some(interval) => {
                let step = step.ok_or_else(|| lines.fail(interval.span(), "record_interval needs step"))?;
                let every = interval.get_ref() / step;
                if !(every >= 0.5 && (every - every.round()).abs() < 1e-9 * every.max(1.0)) {
                    return Err(lines.fail(
                        interval.span(),
                        format!("record_interval {} s is not a whole number of steps of {step} s", interval.get_ref()),
                    ));
                }
                every.round() as usize
            }
        };
        if raw.record.get_ref().is_empty() {
            return Err(lines.fail(raw.record.span(), "record names no signal"));
        }
        let mut record = Vec::new();
        for signal in raw.record.get_ref() {
            let path = checker.path(signal)?;
            checker.known(signal.span(), catalogue.recordable(&path.component, &path.variable), &path)?;
            if record.contains(&path) {
                return Err(lines.fail(signal.span(), format!("{path} is recorded twice")));
            }
            record.push(path);
        }

        let base = checker.overrides(&raw.set, &raw.replace)?;
        // The baselines as the file gives them; their `per` factors are resolved below.
        let raw_baselines: Vec<(&RawBaseline, std::ops::Range<usize>)> = match &raw.baseline {
            None => Vec::new(),
            Some(spanned) => {
                let RawBaselines(all, several) = spanned.get_ref();
                if *several && all.iter().any(|b| b.name.is_none()) {
                    return Err(lines.fail(spanned.span(), "each of several [[baseline]] tables needs a name"));
                }
                all.iter().map(|b| (b, spanned.span())).collect()
            }
        };
        let mut baselines: Vec<NamedBaseline> = Vec::new();
        for (b, at) in &raw_baselines {
            let name = b.name.clone().unwrap_or_else(|| "baseline".into());
            if baselines.iter().any(|other| other.name == name) {
                return Err(lines.fail(at.clone(), format!("a second baseline is named {name}")));
            }
            baselines.push(NamedBaseline { name, overrides: checker.overrides(&b.set, &b.replace)?, per: Vec::new() });
        }
        let baseline_named = |baselines: &[NamedBaseline], name: &str, at: std::ops::Range<usize>| {
            baselines.iter().position(|b| b.name == name).ok_or_else(|| {
                let known: Vec<&str> = baselines.iter().map(|b| b.name.as_str()).collect();
                lines.fail(at, format!("no baseline is named {name} (the baselines: {})", known.join(", ")))
            })
        };

        let mut factors = Vec::new();
        let mut baseline_factor: Option<(usize, Vec<usize>)> = None;
        // Each column a factor sets (a parameter, a swapped component, a table's label), and the
        // factor that sets it: two factors on one column would set it twice in every case.
        let mut columns: BTreeMap<String, String> = BTreeMap::new();
        for (k, factor) in raw.factor.iter().enumerate() {
            let factor = checker.factor(factor, k)?;
            if factors.iter().any(|f: &Factor| f.name() == factor.name()) {
                return Err(lines.fail(raw.factor[k].span(), format!("a second factor is named {}", factor.name())));
            }
            for column in factor.columns() {
                if let Some(first) = columns.insert(column.clone(), factor.name().to_string()) {
                    let what = if first == factor.name() {
                        "sets it twice".to_string()
                    } else {
                        format!("sets it, and so does factor {first}")
                    };
                    return Err(lines.fail(
                        raw.factor[k].span(),
                        format!(
                            "factor {} {what}: {column} (each parameter, component or label is one factor's)",
                            factor.name()
                        ),
                    ));
                }
            }
            if let Some(names) = &raw.factor[k].get_ref().baselines {
                let at = names.span();
                let levels = match &factor {
                    Factor::Levels { levels, .. } => levels.len(),
                    _ => return Err(lines.fail(at, "baselines belong to a factor of listed levels (values)")),
                };
                if baseline_factor.is_some() {
                    return Err(lines.fail(at, "only one factor may name its levels' baselines"));
                }
                if names.get_ref().len() != levels {
                    return Err(lines.fail(at, format!("{} baselines for {levels} levels", names.get_ref().len())));
                }
                let picks = names
                    .get_ref()
                    .iter()
                    .map(|n| baseline_named(&baselines, n, at.clone()))
                    .collect::<Result<Vec<_>, _>>()?;
                baseline_factor = Some((k, picks));
            }
            factors.push(factor);
        }
        if baselines.len() > 1 && baseline_factor.is_none() {
            return Err(lines.fail(
                raw.baseline.as_ref().map_or(0..0, |b| b.span()),
                "with several baselines, one factor names the baseline of each of its levels (baselines = [...])",
            ));
        }
        for (b, (raw_b, at)) in baselines.iter_mut().zip(&raw_baselines) {
            for name in &raw_b.per {
                let k = factors.iter().position(|f| f.name() == name).ok_or_else(|| {
                    lines.fail(at.clone(), format!("baseline {}: per names no factor {name}", b.name))
                })?;
                if matches!(factors[k], Factor::Random { .. }) || baseline_factor.as_ref().is_some_and(|(f, _)| *f == k)
                {
                    return Err(lines.fail(
                        at.clone(),
                        format!("baseline {}: per {name}: a baseline follows a factor of levels, seeds or swaps that does not choose the baseline", b.name),
                    ));
                }
                if b.per.contains(&k) {
                    return Err(lines.fail(at.clone(), format!("baseline {}: per names {name} twice", b.name)));
                }
                b.per.push(k);
            }
        }
        let realisations = realisations_factor(&lines, &raw.factor, &factors, baseline_factor.as_ref())?;
        let random_factors = factors.iter().filter(|f| matches!(f, Factor::Random { .. })).count();
        let (samples, sampling) = match &raw.random {
            None if random_factors > 0 => {
                return Err(lines.fail(0..0, "random factors need a [random] table with samples"));
            }
            None => (1, Sampling::MonteCarlo),
            Some(random) => {
                let r = random.get_ref();
                if r.samples == 0 || random_factors == 0 {
                    return Err(lines.fail(random.span(), "[random] needs samples >= 1 and at least one random factor"));
                }
                let sampling = match r.method.as_deref() {
                    None | Some("monte-carlo") => Sampling::MonteCarlo,
                    Some("latin-hypercube") => Sampling::LatinHypercube,
                    Some(other) => {
                        return Err(lines.fail(
                            random.span(),
                            format!("method \"{other}\": expected monte-carlo or latin-hypercube"),
                        ))
                    }
                };
                (r.samples, sampling)
            }
        };

        // The count in u128, which the product of any factors of usize levels fits unless it
        // exceeds 3.4e38; either way it is checked before anything is created.
        let count =
            factors.iter().try_fold(samples as u128, |count, factor| count.checked_mul(factor.level_count() as u128));
        if count.is_none_or(|c| c > u128::from(MAX_CASES)) {
            let levels: Vec<String> = factors.iter().map(|f| f.level_count().to_string()).collect();
            let count = count.map_or("more than 3.4e38".to_string(), |c| c.to_string());
            let at = raw.factor.last().map_or(0..0, |f| f.span());
            return Err(lines.fail(
                at,
                format!(
                    "the campaign has {count} cases ({} levels, {samples} samples), more than the {MAX_CASES} a campaign may have",
                    if levels.is_empty() { "no".to_string() } else { levels.join(" x ") }
                ),
            ));
        }

        // The experiment every case runs, as the master will take it: the campaign's values,
        // else the system's. What the master would refuse in every case is refused here.
        let known = catalogue.experiment();
        let [own_start, own_stop, own_step] = known.unwrap_or([None; 3]);
        let run_start = start.or(own_start).unwrap_or(0.0);
        let at = raw.stop.as_ref().or(raw.step.as_ref()).map_or(0..0, |v| v.span());
        let steps = match (stop.or(own_stop), step.or(own_step)) {
            (Some(stop), Some(step)) => Some(
                crate::Experiment::count(run_start, stop, step).map_err(|e| lines.fail(at.clone(), e.to_string()))?.2,
            ),
            _ if known.is_none() => None,
            (None, _) => {
                return Err(lines.fail(at, "no stop time: give stop (the system's DefaultExperiment gives none)"))
            }
            (_, None) => {
                return Err(lines.fail(at, "no step: give step (the system has no FixedStepAlgorithm annotation)"))
            }
        };
        let recorded_samples = steps.map(|steps| (steps / record_every as u64) as f64 + 1.0);
        let mut metrics: Vec<Metric> = Vec::new();
        for m in &raw.metric {
            let metric = checker.metric(m, &record, recorded_samples)?;
            if metric.relative && baselines.is_empty() {
                return Err(
                    lines.fail(m.span(), format!("metric {} is relative, but there is no [baseline]", metric.name))
                );
            }
            if metrics.iter().any(|other| other.name == metric.name) {
                return Err(lines.fail(m.span(), format!("a second metric is named {}", metric.name)));
            }
            metrics.push(metric);
        }
        let mut requirements: Vec<Requirement> = Vec::new();
        for r in &raw.requirement {
            let requirement = checker.requirement(r, &metrics, !baselines.is_empty())?;
            if requirements.iter().any(|other| other.name == requirement.name) {
                return Err(lines.fail(r.span(), format!("a second requirement is named {}", requirement.name)));
            }
            requirements.push(requirement);
        }
        let mut searches: Vec<Search> = Vec::new();
        for s in &raw.search {
            let mut search = checker.search(s, &requirements)?;
            search.baseline = match &s.get_ref().baseline {
                Some(name) => Some(baseline_named(&baselines, name.get_ref(), name.span())?),
                None if baselines.len() > 1 => {
                    return Err(
                        lines.fail(s.span(), format!("search {}: name its baseline (baseline = \"...\")", search.name))
                    )
                }
                None => (!baselines.is_empty()).then_some(0),
            };
            if let Some(fraction) = &s.get_ref().fraction {
                let f = *fraction.get_ref();
                let Some(k) = realisations else {
                    return Err(lines.fail(
                        fraction.span(),
                        format!(
                            "search {}: fraction needs a factor of realisations (realisations = true)",
                            search.name
                        ),
                    ));
                };
                if !(f > 0.0 && f <= 1.0) {
                    return Err(
                        lines.fail(fraction.span(), format!("search {}: fraction {f} must lie in (0, 1]", search.name))
                    );
                }
                if let Some(column) = factors[k]
                    .columns()
                    .iter()
                    .find(|c| search.overrides.values.iter().any(|(p, _)| p.to_string() == **c))
                {
                    return Err(lines.fail(
                        fraction.span(),
                        format!(
                            "search {}: it sets {column}, which the realisations factor {} varies",
                            search.name,
                            factors[k].name()
                        ),
                    ));
                }
                search.fraction = Some(f);
            }
            if searches.iter().any(|other| other.name == search.name) {
                return Err(lines.fail(s.span(), format!("a second search is named {}", search.name)));
            }
            searches.push(search);
        }
        let report_scenarios = match &raw.report {
            None => Vec::new(),
            Some(report) => {
                let known: Vec<&String> = factors
                    .iter()
                    .filter_map(|f| match f {
                        Factor::Levels { labels: Some(labels), .. } => Some(labels.iter()),
                        _ => None,
                    })
                    .flatten()
                    .collect();
                for scenario in &report.get_ref().scenarios {
                    if !known.contains(&scenario) {
                        return Err(lines.fail(
                            report.span(),
                            format!("[report] scenarios: {scenario} is not the label of a level (labels = [...])"),
                        ));
                    }
                }
                report.get_ref().scenarios.clone()
            }
        };

        let mut strata = BTreeMap::new();
        if sampling == Sampling::LatinHypercube {
            for factor in &factors {
                if let Factor::Random { name, .. } = factor {
                    strata.insert(name.clone(), super::expand::latin_strata(raw.seed, name, samples));
                }
            }
        }
        let digest = format!("{:016x}", mvms_files::digest::fnv1a(text.as_bytes()));
        Ok(Campaign {
            path: path.to_path_buf(),
            digest,
            system,
            start,
            stop,
            step,
            record_every,
            record,
            seed: raw.seed,
            histories: raw.histories,
            base,
            baselines,
            baseline_factor,
            factors,
            realisations,
            report_scenarios,
            samples,
            sampling,
            metrics,
            requirements,
            searches,
            strata,
            text,
        })
    }
}

/// The factor marked `realisations = true`, if any: at most one, of seeds or of the levels of
/// one parameter, and not the factor that chooses the baselines (a realisation is the same
/// design again, and a design's open loop is the same plant on the same noise).
fn realisations_factor(
    lines: &Lines,
    raw: &[Spanned<RawFactor>],
    factors: &[Factor],
    baseline_factor: Option<&(usize, Vec<usize>)>,
) -> Result<Option<usize>, CampaignError> {
    let mut found = None;
    for (k, factor) in factors.iter().enumerate() {
        if !raw[k].get_ref().realisations {
            continue;
        }
        let at = raw[k].span();
        if found.is_some() {
            return Err(lines.fail(at, "only one factor may hold the realisations"));
        }
        let fits = match factor {
            Factor::Seeds { .. } => true,
            Factor::Levels { parameters, labels, .. } => parameters.len() == 1 && labels.is_none(),
            Factor::Swap { .. } | Factor::Random { .. } => false,
        };
        if !fits {
            return Err(lines.fail(
                at,
                format!(
                    "factor {}: realisations are the seeds or the levels of one parameter, without labels",
                    factor.name()
                ),
            ));
        }
        if baseline_factor.is_some_and(|(b, _)| *b == k) {
            return Err(
                lines.fail(at, format!("factor {}: the realisations cannot choose the baselines", factor.name()))
            );
        }
        found = Some(k);
    }
    Ok(found)
}

struct Checker<'a, C: Catalogue> {
    lines: &'a Lines<'a>,
    catalogue: &'a C,
    folder: &'a Path,
}

impl<C: Catalogue> Checker<'_, C> {
    fn path(&self, text: &Spanned<String>) -> Result<VariablePath, CampaignError> {
        VariablePath::parse(text.get_ref()).map_err(|e| self.lines.fail(text.span(), e.to_string()))
    }

    fn known(
        &self,
        at: std::ops::Range<usize>,
        answer: Option<Result<(), String>>,
        path: &VariablePath,
    ) -> Result<(), CampaignError> {
        match answer {
            None => Err(self.lines.fail(at, format!("the system has no component {}", path.component))),
            Some(Err(reason)) => Err(self.lines.fail(at, format!("{path}: {reason}"))),
            Some(Ok(())) => Ok(()),
        }
    }

    fn parameter(&self, text: &Spanned<String>, swapped: Option<&Path>) -> Result<VariablePath, CampaignError> {
        let path = self.path(text)?;
        self.known(text.span(), self.catalogue.settable(&path.component, swapped, &path.variable), &path)?;
        Ok(path)
    }

    /// A parameter whose values a factor draws or a search bisects: it must take them.
    fn parameter_of_kind(
        &self,
        text: &Spanned<String>,
        swapped: Option<&Path>,
        wanted: ValueKind,
        what: &str,
    ) -> Result<VariablePath, CampaignError> {
        let path = self.parameter(text, swapped)?;
        match self.catalogue.kind(&path.component, swapped, &path.variable) {
            Some(kind) if kind != wanted => Err(self.lines.fail(
                text.span(),
                format!(
                    "{what} sets {path}, which is {kind:?}; it needs a{} {wanted:?} parameter",
                    if wanted == ValueKind::Integer { "n" } else { "" }
                ),
            )),
            _ => Ok(path),
        }
    }

    /// A value for `path`, checked as a run will set it.
    fn value_for(
        &self,
        path: &VariablePath,
        swapped: Option<&Path>,
        value: &Spanned<toml::Value>,
    ) -> Result<String, CampaignError> {
        let text = self.value(value)?;
        self.catalogue
            .accepts(&path.component, swapped, &path.variable, &text)
            .map_err(|reason| self.lines.fail(value.span(), reason))?;
        Ok(text)
    }

    fn value(&self, value: &Spanned<toml::Value>) -> Result<String, CampaignError> {
        let text = value_text(value.get_ref())
            .ok_or_else(|| self.lines.fail(value.span(), "a value must be a number, a Boolean or an item name"))?;
        if matches!(value.get_ref(), toml::Value::Float(x) if !x.is_finite()) {
            return Err(self.lines.fail(value.span(), format!("{text} is not a finite value")));
        }
        Ok(text)
    }

    fn fmu(&self, component: &Spanned<String>, file: &str) -> Result<PathBuf, CampaignError> {
        let fmu = self.folder.join(file);
        match self.catalogue.swappable(component.get_ref(), &fmu) {
            None => {
                Err(self.lines.fail(component.span(), format!("the system has no component {}", component.get_ref())))
            }
            Some(Err(reason)) => Err(self
                .lines
                .fail(component.span(), format!("{} cannot replace {}: {reason}", fmu.display(), component.get_ref()))),
            Some(Ok(())) => Ok(fmu),
        }
    }

    fn overrides(
        &self,
        set: &BTreeMap<Spanned<String>, Spanned<toml::Value>>,
        replace: &BTreeMap<Spanned<String>, Spanned<String>>,
    ) -> Result<Overrides, CampaignError> {
        let mut overrides = Overrides::default();
        for (component, file) in replace {
            overrides.replacements.push((component.get_ref().clone(), self.fmu(component, file.get_ref())?));
        }
        for (target, value) in set {
            let swapped = self.swapped_fmu(&overrides, target);
            let path = self.parameter(target, swapped.as_deref())?;
            let text = self.value_for(&path, swapped.as_deref(), value)?;
            overrides.values.push((path, text));
        }
        Ok(overrides)
    }

    fn swapped_fmu(&self, overrides: &Overrides, target: &Spanned<String>) -> Option<PathBuf> {
        let component = target.get_ref().split('.').next()?;
        overrides.replacements.iter().find(|(c, _)| c == component).map(|(_, f)| f.clone())
    }

    fn factor(&self, spanned: &Spanned<RawFactor>, index: usize) -> Result<Factor, CampaignError> {
        let at = spanned.span();
        let f = spanned.get_ref();
        let fail = |reason: String| self.lines.fail(at.clone(), reason);
        let name_of = |fallback: String| f.name.clone().unwrap_or(fallback);
        let kinds = [f.replace.is_some(), f.seeds.is_some(), f.distribution.is_some(), f.parameters.is_some()];
        if kinds.iter().filter(|&&k| k).count() > 1
            || (f.parameter.is_some() && (f.replace.is_some() || f.parameters.is_some()))
        {
            return Err(fail(format!(
                "factor {} mixes kinds: give parameter and values, parameters and values (paired), replace and fmus, parameter and seeds, or parameter and distribution",
                index + 1
            )));
        }
        if let Some(component) = &f.replace {
            let files = f
                .fmus
                .as_ref()
                .filter(|l| !l.is_empty())
                .ok_or_else(|| fail("a swap factor needs fmus = [...]".into()))?;
            let fmus = files.iter().map(|file| self.fmu(component, file)).collect::<Result<Vec<_>, _>>()?;
            return Ok(Factor::Swap {
                name: name_of(format!("{}.fmu", component.get_ref())),
                component: component.get_ref().clone(),
                fmus,
            });
        }
        if f.fmus.is_some() {
            return Err(fail("fmus belongs to a swap factor (replace = \"component\")".into()));
        }
        if let Some(count) = f.seeds {
            let parameter =
                f.parameter.as_ref().ok_or_else(|| fail("a seeds factor needs the parameter it sets".into()))?;
            if count == 0 || f.values.is_some() || f.distribution.is_some() {
                return Err(fail("a seeds factor has seeds >= 1 and neither values nor a distribution".into()));
            }
            let parameter_path = self.parameter_of_kind(parameter, None, ValueKind::Integer, "a seeds factor")?;
            return Ok(Factor::Seeds { name: name_of(parameter.get_ref().clone()), parameter: parameter_path, count });
        }
        if let Some(kind) = &f.distribution {
            let parameter =
                f.parameter.as_ref().ok_or_else(|| fail("a random factor needs the parameter it sets".into()))?;
            let parameter_path = self.parameter_of_kind(parameter, None, ValueKind::Real, "a random factor")?;
            let need = |value: Option<f64>, what: &str| {
                value.filter(|v| v.is_finite()).ok_or_else(|| {
                    self.lines.fail(kind.span(), format!("distribution {} needs a finite {what}", kind.get_ref()))
                })
            };
            let distribution = match kind.get_ref().as_str() {
                "uniform" => {
                    let (low, high) = (need(f.low, "low")?, need(f.high, "high")?);
                    if low >= high {
                        return Err(self
                            .lines
                            .fail(kind.span(), format!("uniform from {low} to {high}: low must be below high")));
                    }
                    if !(high - low).is_finite() {
                        return Err(self.lines.fail(
                            kind.span(),
                            format!("uniform from {low} to {high}: its width is beyond the largest number"),
                        ));
                    }
                    Distribution::Uniform { low, high }
                }
                "normal" => {
                    let (mean, deviation) = (need(f.mean, "mean")?, need(f.deviation, "deviation")?);
                    if deviation <= 0.0 {
                        return Err(self
                            .lines
                            .fail(kind.span(), format!("normal deviation {deviation} must be positive")));
                    }
                    // The quantile reaches 8.2 deviations at the smallest sample.
                    if !(mean.abs() + 9.0 * deviation).is_finite() {
                        return Err(self.lines.fail(
                            kind.span(),
                            format!("normal of mean {mean} and deviation {deviation}: its tails are beyond the largest number"),
                        ));
                    }
                    Distribution::Normal { mean, deviation }
                }
                "relative" => {
                    let (nominal, percent) = (need(f.nominal, "nominal")?, need(f.percent, "percent")?);
                    if !(percent > 0.0 && percent < 100.0) {
                        return Err(self.lines.fail(kind.span(), format!("percent {percent} must lie in (0, 100)")));
                    }
                    if !(nominal.abs() * 2.0).is_finite() {
                        return Err(self.lines.fail(
                            kind.span(),
                            format!("relative to {nominal}: its upper end is beyond the largest number"),
                        ));
                    }
                    Distribution::Relative { nominal, percent }
                }
                other => {
                    return Err(self
                        .lines
                        .fail(kind.span(), format!("distribution \"{other}\": expected uniform, normal or relative")))
                }
            };
            return Ok(Factor::Random {
                name: name_of(parameter.get_ref().clone()),
                parameter: parameter_path,
                distribution,
            });
        }
        if f.parameter.is_none() && f.parameters.is_none() {
            return Err(fail(format!(
                "factor {}: give parameter and values, parameters and values (paired), replace and fmus, parameter and seeds, or parameter and distribution",
                index + 1
            )));
        }
        let values = f
            .values
            .as_ref()
            .filter(|v| !v.is_empty())
            .ok_or_else(|| fail("values must list at least one level".into()))?;
        let labels = match &f.labels {
            None => None,
            Some(labels) if labels.get_ref().len() == values.len() => {
                let mut seen = std::collections::HashSet::new();
                if let Some(twice) = labels.get_ref().iter().find(|l| !seen.insert(l.as_str())) {
                    return Err(self.lines.fail(labels.span(), format!("the label {twice} names two levels")));
                }
                Some(labels.get_ref().clone())
            }
            Some(labels) => {
                return Err(self
                    .lines
                    .fail(labels.span(), format!("{} labels for {} levels", labels.get_ref().len(), values.len())))
            }
        };
        if let Some(parameter) = &f.parameter {
            let path = self.parameter(parameter, None)?;
            let levels = values
                .iter()
                .map(|v| Ok(vec![self.value_for(&path, None, v)?]))
                .collect::<Result<Vec<_>, CampaignError>>()?;
            return Ok(Factor::Levels {
                name: name_of(parameter.get_ref().clone()),
                parameters: vec![path],
                levels,
                labels,
            });
        }
        let names =
            f.parameters.as_ref().filter(|p| !p.is_empty()).ok_or_else(|| fail("parameters is empty".into()))?;
        let parameters = names.iter().map(|p| self.parameter(p, None)).collect::<Result<Vec<_>, _>>()?;
        let mut levels = Vec::new();
        for level in values {
            let items = match level.get_ref() {
                toml::Value::Array(items) if items.len() == parameters.len() => items,
                _ => {
                    return Err(self.lines.fail(
                        level.span(),
                        format!("each level of paired parameters is a list of {} values", parameters.len()),
                    ))
                }
            };
            let texts = items
                .iter()
                .zip(&parameters)
                .map(|(v, path)| self.value_for(path, None, &Spanned::new(level.span(), v.clone())))
                .collect::<Result<Vec<_>, _>>()?;
            levels.push(texts);
        }
        let joined = names.iter().map(|n| n.get_ref().as_str()).collect::<Vec<_>>().join("+");
        Ok(Factor::Levels { name: name_of(joined), parameters, levels, labels })
    }

    fn metric(
        &self,
        spanned: &Spanned<RawMetric>,
        record: &[VariablePath],
        recorded_samples: Option<f64>,
    ) -> Result<Metric, CampaignError> {
        let m = spanned.get_ref();
        let signal = |text: &Option<Spanned<String>>, what: &str| -> Result<VariablePath, CampaignError> {
            let text = text.as_ref().ok_or_else(|| {
                self.lines
                    .fail(spanned.span(), format!("metric {}: a {} metric needs {what}", m.name, m.kind.get_ref()))
            })?;
            let path = self.path(text)?;
            if !record.contains(&path) {
                return Err(self.lines.fail(text.span(), format!("{path} is not recorded (add it to record)")));
            }
            Ok(path)
        };
        let kind = match m.kind.get_ref().as_str() {
            "transmissibility" => {
                let at = match (m.at, m.band) {
                    (Some(f), None) if f.is_finite() && f >= 0.0 => Frequencies::At(f),
                    (None, Some([low, high])) if low.is_finite() && high.is_finite() && 0.0 <= low && low < high => {
                        Frequencies::PeakIn(low, high)
                    }
                    _ => {
                        return Err(self.lines.fail(
                            spanned.span(),
                            format!("metric {}: give at = frequency or band = [low, high] (Hz, low < high)", m.name),
                        ))
                    }
                };
                let segment = m.segment.unwrap_or(mvms_signal::estimate::STUDY_SEGMENT);
                if segment < 16 {
                    return Err(self
                        .lines
                        .fail(spanned.span(), format!("metric {}: segment {segment} is too short", m.name)));
                }
                // A segment longer than the record would fail every case (and is allocated first).
                let most = recorded_samples.unwrap_or(MAX_SEGMENT as f64).min(MAX_SEGMENT as f64);
                if segment as f64 > most {
                    return Err(self.lines.fail(
                        spanned.span(),
                        format!(
                            "metric {}: segment {segment} is longer than the {most} samples a case records{}",
                            m.name,
                            if recorded_samples.is_some() { "" } else { " at the most" }
                        ),
                    ));
                }
                MetricKind::Transmissibility {
                    input: signal(&m.input, "input")?,
                    output: signal(&m.output, "output")?,
                    segment,
                    at,
                }
            }
            "rms" => MetricKind::Rms(signal(&m.signal, "signal")?),
            "max_abs" => MetricKind::MaxAbs(signal(&m.signal, "signal")?),
            "fraction_true" => MetricKind::FractionTrue(signal(&m.signal, "signal")?),
            other => {
                return Err(self.lines.fail(
                    m.kind.span(),
                    format!("metric kind \"{other}\": expected transmissibility, rms, max_abs or fraction_true"),
                ))
            }
        };
        for (name, bound) in [("from", m.from), ("to", m.to)] {
            if bound.is_some_and(|t| !t.is_finite()) {
                return Err(self.lines.fail(
                    spanned.span(),
                    format!("metric {}: {name} = {} s is not a finite time", m.name, bound.unwrap_or_default()),
                ));
            }
        }
        if let (Some(from), Some(to)) = (m.from, m.to) {
            if from >= to || from.is_nan() || to.is_nan() {
                return Err(self
                    .lines
                    .fail(spanned.span(), format!("metric {}: from {from} s is not before to {to} s", m.name)));
            }
        }
        if !m.offset.is_finite() {
            return Err(self.lines.fail(spanned.span(), format!("metric {}: offset must be finite", m.name)));
        }
        if m.decibels && !matches!(kind, MetricKind::Rms(_) | MetricKind::MaxAbs(_)) {
            return Err(self.lines.fail(
                spanned.span(),
                format!("metric {}: decibels applies to rms and max_abs (a transmissibility is in dB already)", m.name),
            ));
        }
        if m.envelope && matches!(kind, MetricKind::Transmissibility { .. }) {
            return Err(self.lines.fail(
                spanned.span(),
                format!("metric {}: envelope keeps a signal's history (rms, max_abs, fraction_true)", m.name),
            ));
        }
        let limit = match &m.limit {
            None => None,
            Some(_) if !m.envelope => {
                return Err(self.lines.fail(
                    spanned.span(),
                    format!("metric {}: limit is drawn beside the envelope (envelope = true)", m.name),
                ))
            }
            Some(text) => Some(self.parameter_of_kind(text, None, ValueKind::Real, "a metric's limit")?),
        };
        Ok(Metric {
            name: m.name.clone(),
            kind,
            from: m.from,
            to: m.to,
            decibels: m.decibels,
            relative: m.relative,
            offset: m.offset,
            envelope: m.envelope,
            limit,
        })
    }

    fn requirement(
        &self,
        spanned: &Spanned<RawRequirement>,
        metrics: &[Metric],
        has_baseline: bool,
    ) -> Result<Requirement, CampaignError> {
        let r = spanned.get_ref();
        if !metrics.iter().any(|m| &m.name == r.metric.get_ref()) {
            return Err(self
                .lines
                .fail(r.metric.span(), format!("requirement {}: no metric named {}", r.name, r.metric.get_ref())));
        }
        let (bound, limit) = match (r.max, r.min) {
            (Some(max), None) if max.is_finite() => (Bound::AtMost, max),
            (None, Some(min)) if min.is_finite() => (Bound::AtLeast, min),
            _ => {
                return Err(self
                    .lines
                    .fail(spanned.span(), format!("requirement {}: give one finite max or min", r.name)))
            }
        };
        if r.relative && !has_baseline {
            return Err(self
                .lines
                .fail(spanned.span(), format!("requirement {} is relative, but there is no [baseline]", r.name)));
        }
        Ok(Requirement { name: r.name.clone(), metric: r.metric.get_ref().clone(), bound, limit, relative: r.relative })
    }

    fn search(&self, spanned: &Spanned<RawSearch>, requirements: &[Requirement]) -> Result<Search, CampaignError> {
        let s = spanned.get_ref();
        let overrides = self.overrides(&s.set, &s.replace)?;
        let swapped = self.swapped_fmu(&overrides, &s.parameter);
        let parameter = self.parameter_of_kind(&s.parameter, swapped.as_deref(), ValueKind::Real, "a search")?;
        let [low, high] = *s.bracket.get_ref();
        if !(low.is_finite() && high.is_finite() && low < high) {
            return Err(self.lines.fail(
                s.bracket.span(),
                format!("search {}: bracket [{low}, {high}] is not an interval (low < high, both finite)", s.name),
            ));
        }
        if !(s.tolerance > 0.0 && s.tolerance < high - low) {
            return Err(self.lines.fail(
                spanned.span(),
                format!(
                    "search {}: tolerance {} must be positive and below the bracket's width {}",
                    s.name,
                    s.tolerance,
                    high - low
                ),
            ));
        }
        if (high - low) / s.tolerance > 1e15 {
            return Err(self.lines.fail(
                spanned.span(),
                format!("search {}: tolerance {} is finer than the numbers resolve", s.name, s.tolerance),
            ));
        }
        if !requirements.iter().any(|r| &r.name == s.requirement.get_ref()) {
            return Err(self.lines.fail(
                s.requirement.span(),
                format!("search {}: no requirement named {}", s.name, s.requirement.get_ref()),
            ));
        }
        Ok(Search {
            name: s.name.clone(),
            parameter,
            low,
            high,
            tolerance: s.tolerance,
            requirement: s.requirement.get_ref().clone(),
            overrides,
            baseline: None,
            fraction: None,
        })
    }
}
