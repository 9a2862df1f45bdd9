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
    /// The metrics see the means over each record interval rather than every record_every-th
    /// point (`record_mean = true`): a signal with noise above the recorded band, such as the
    /// six-DoF wrench estimate, is not folded into it (docs/simulate.md, `--record-mean`).
    pub record_mean: bool,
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
    /// `count` seeds for one or several Integer parameters, derived from the campaign seed, the
    /// factor's name and the level; each parameter of a level gets a seed of its own (the six
    /// components of the IUT wrench, say).
    Seeds { name: String, parameters: Vec<VariablePath>, count: usize },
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

/// How the random factors draw their samples (`[random] method`: "monte-carlo", the default,
/// or "latin-hypercube").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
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
    record_mean: Option<Spanned<bool>>,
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
    distribution: Option<Spanned<DistributionKind>>,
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
    method: Option<Sampling>,
}

/// The `distribution` of a random factor, as the file spells it.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum DistributionKind {
    Uniform,
    Normal,
    Relative,
}

impl DistributionKind {
    fn as_str(self) -> &'static str {
        match self {
            DistributionKind::Uniform => "uniform",
            DistributionKind::Normal => "normal",
            DistributionKind::Relative => "relative",
        }
    }
}

/// The `kind` of a metric, as the file spells it.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
enum MetricName {
    Transmissibility,
    Rms,
    MaxAbs,
    FractionTrue,
}

impl MetricName {
    fn as_str(self) -> &'static str {
        match self {
            MetricName::Transmissibility => "transmissibility",
            MetricName::Rms => "rms",
            MetricName::MaxAbs => "max_abs",
            MetricName::FractionTrue => "fraction_true",
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMetric {
    name: String,
    kind: Spanned<MetricName>,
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
    /// Reads and checks a campaign file against its system (docs/campaigns.md).
    ///
    /// # Errors
    /// [`CampaignError::File`] naming the file, the line and the problem for every refusal of
    /// docs/campaigns.md; [`CampaignError::System`] when the system it names cannot be read.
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
    ///
    /// # Errors
    /// [`CampaignError::File`] with the line and the reason for the first thing refused: TOML
    /// syntax, an unknown key, a name the system does not have, a value its variable does not
    /// take, an inconsistent factor, metric, requirement or search (docs/campaigns.md).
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

        let [start, stop, step] = checker.times(&raw)?;
        let record_every = checker.record_every(raw.record_interval.as_ref(), step)?;
        let record_mean = checker.record_mean(raw.record_mean.as_ref(), raw.record_interval.as_ref())?;
        let record = checker.record(&raw.record)?;
        let base = checker.overrides(&raw.set, &raw.replace)?;
        let raw_baselines = checker.raw_baselines(raw.baseline.as_ref())?;
        let mut baselines = checker.baselines(&raw_baselines)?;
        let (factors, baseline_factor) = checker.factors(&raw.factor, &baselines)?;
        if baselines.len() > 1 && baseline_factor.is_none() {
            return Err(lines.fail(
                raw.baseline.as_ref().map_or(0..0, |b| b.span()),
                "with several baselines, one factor names the baseline of each of its levels (baselines = [...])",
            ));
        }
        checker.resolve_per(&mut baselines, &raw_baselines, &factors, baseline_factor.as_ref())?;
        let realisations = realisations_factor(&lines, &raw.factor, &factors, baseline_factor.as_ref())?;
        let (samples, sampling) = checker.random(raw.random.as_ref(), &factors)?;
        checker.case_count(&factors, samples, &raw.factor)?;
        let recorded_samples = checker.recorded_samples(&raw, [start, stop, step], record_every)?;
        let metrics = checker.metrics(&raw.metric, &record, recorded_samples, !baselines.is_empty())?;
        let requirements = checker.requirements(&raw.requirement, &metrics, !baselines.is_empty())?;
        let searches = checker.searches(&raw.search, &requirements, &baselines, &factors, realisations)?;
        let report_scenarios = checker.report_scenarios(raw.report.as_ref(), &factors)?;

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
            record_mean,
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

/// A baseline as the file gives it, and where: its `per` factors are resolved once the factors
/// are known.
type RawBaselineAt<'a> = (&'a RawBaseline, std::ops::Range<usize>);

/// The position of the baseline `name`, or why there is none.
fn baseline_named(
    lines: &Lines,
    baselines: &[NamedBaseline],
    name: &str,
    at: std::ops::Range<usize>,
) -> Result<usize, CampaignError> {
    baselines.iter().position(|b| b.name == name).ok_or_else(|| {
        let known: Vec<&str> = baselines.iter().map(|b| b.name.as_str()).collect();
        lines.fail(at, format!("no baseline is named {name} (the baselines: {})", known.join(", ")))
    })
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
    /// start, stop and step, each finite (stop and step positive) where given.
    fn times(&self, raw: &RawCampaign) -> Result<[Option<f64>; 3], CampaignError> {
        for (name, value, positive) in
            [("start", &raw.start, false), ("stop", &raw.stop, true), ("step", &raw.step, true)]
        {
            if let Some(value) = value {
                let v = *value.get_ref();
                if !v.is_finite() || (positive && v <= 0.0) {
                    let what = if positive { "a positive, finite" } else { "a finite" };
                    return Err(self
                        .lines
                        .fail(value.span(), format!("{name} = {v} must be {what} number of seconds")));
                }
            }
        }
        Ok([&raw.start, &raw.stop, &raw.step].map(|v| v.as_ref().map(|v| *v.get_ref())))
    }

    /// Every how many steps a case records: `record_interval` must be a whole number of steps.
    fn record_every(&self, interval: Option<&Spanned<f64>>, step: Option<f64>) -> Result<usize, CampaignError> {
        let Some(interval) = interval else { return Ok(1) };
        let step = step.ok_or_else(|| self.lines.fail(interval.span(), "record_interval needs step"))?;
        let every = interval.get_ref() / step;
        if !(every >= 0.5 && (every - every.round()).abs() < 1e-9 * every.max(1.0)) {
            return Err(self.lines.fail(
                interval.span(),
                format!("record_interval {} s is not a whole number of steps of {step} s", interval.get_ref()),
            ));
        }
        Ok(every.round() as usize)
    }

    /// Whether the metrics see interval means: only with a record interval to average over.
    fn record_mean(
        &self,
        mean: Option<&Spanned<bool>>,
        interval: Option<&Spanned<f64>>,
    ) -> Result<bool, CampaignError> {
        match (mean, interval) {
            (Some(mean), None) if *mean.get_ref() => {
                Err(self.lines.fail(mean.span(), "record_mean needs the record_interval it averages over"))
            }
            (mean, _) => Ok(mean.is_some_and(|m| *m.get_ref())),
        }
    }

    /// The recorded signals: at least one, each a variable of the system, none twice.
    fn record(&self, signals: &Spanned<Vec<Spanned<String>>>) -> Result<Vec<VariablePath>, CampaignError> {
        if signals.get_ref().is_empty() {
            return Err(self.lines.fail(signals.span(), "record names no signal"));
        }
        let mut record = Vec::new();
        for signal in signals.get_ref() {
            let path = self.path(signal)?;
            self.known(signal.span(), self.catalogue.recordable(&path.component, &path.variable), &path)?;
            if record.contains(&path) {
                return Err(self.lines.fail(signal.span(), format!("{path} is recorded twice")));
            }
            record.push(path);
        }
        Ok(record)
    }

    /// The baseline tables as the file gives them; several need a name each.
    fn raw_baselines<'r>(
        &self,
        raw: Option<&'r Spanned<RawBaselines>>,
    ) -> Result<Vec<RawBaselineAt<'r>>, CampaignError> {
        let Some(spanned) = raw else { return Ok(Vec::new()) };
        let RawBaselines(all, several) = spanned.get_ref();
        if *several && all.iter().any(|b| b.name.is_none()) {
            return Err(self.lines.fail(spanned.span(), "each of several [[baseline]] tables needs a name"));
        }
        Ok(all.iter().map(|b| (b, spanned.span())).collect())
    }

    fn baselines(&self, raw: &[RawBaselineAt]) -> Result<Vec<NamedBaseline>, CampaignError> {
        let mut baselines: Vec<NamedBaseline> = Vec::new();
        for (b, at) in raw {
            let name = b.name.clone().unwrap_or_else(|| "baseline".into());
            if baselines.iter().any(|other| other.name == name) {
                return Err(self.lines.fail(at.clone(), format!("a second baseline is named {name}")));
            }
            baselines.push(NamedBaseline { name, overrides: self.overrides(&b.set, &b.replace)?, per: Vec::new() });
        }
        Ok(baselines)
    }

    /// The factors, each named once and setting columns no other factor sets, and the factor
    /// that names its levels' baselines with the baseline of each level.
    #[allow(clippy::type_complexity)]
    fn factors(
        &self,
        raw: &[Spanned<RawFactor>],
        baselines: &[NamedBaseline],
    ) -> Result<(Vec<Factor>, Option<(usize, Vec<usize>)>), CampaignError> {
        let mut factors = Vec::new();
        let mut baseline_factor: Option<(usize, Vec<usize>)> = None;
        // Each column a factor sets (a parameter, a swapped component, a table's label), and the
        // factor that sets it: two factors on one column would set it twice in every case.
        let mut columns: BTreeMap<String, String> = BTreeMap::new();
        for (k, spanned) in raw.iter().enumerate() {
            let factor = self.factor(spanned, k)?;
            if factors.iter().any(|f: &Factor| f.name() == factor.name()) {
                return Err(self.lines.fail(spanned.span(), format!("a second factor is named {}", factor.name())));
            }
            for column in factor.columns() {
                if let Some(first) = columns.insert(column.clone(), factor.name().to_string()) {
                    let what = if first == factor.name() {
                        "sets it twice".to_string()
                    } else {
                        format!("sets it, and so does factor {first}")
                    };
                    return Err(self.lines.fail(
                        spanned.span(),
                        format!(
                            "factor {} {what}: {column} (each parameter, component or label is one factor's)",
                            factor.name()
                        ),
                    ));
                }
            }
            if let Some(names) = &spanned.get_ref().baselines {
                if baseline_factor.is_some() {
                    return Err(self.lines.fail(names.span(), "only one factor may name its levels' baselines"));
                }
                baseline_factor = Some((k, self.level_baselines(names, &factor, baselines)?));
            }
            factors.push(factor);
        }
        Ok((factors, baseline_factor))
    }

    /// The baseline of each level of `factor`, by name.
    fn level_baselines(
        &self,
        names: &Spanned<Vec<String>>,
        factor: &Factor,
        baselines: &[NamedBaseline],
    ) -> Result<Vec<usize>, CampaignError> {
        let at = names.span();
        let levels = match factor {
            Factor::Levels { levels, .. } => levels.len(),
            _ => return Err(self.lines.fail(at, "baselines belong to a factor of listed levels (values)")),
        };
        if names.get_ref().len() != levels {
            return Err(self.lines.fail(at, format!("{} baselines for {levels} levels", names.get_ref().len())));
        }
        names.get_ref().iter().map(|n| baseline_named(self.lines, baselines, n, at.clone())).collect()
    }

    /// Each baseline's `per` factors: factors of levels, seeds or swaps, none twice, not the one
    /// that chooses the baselines.
    fn resolve_per(
        &self,
        baselines: &mut [NamedBaseline],
        raw: &[RawBaselineAt],
        factors: &[Factor],
        baseline_factor: Option<&(usize, Vec<usize>)>,
    ) -> Result<(), CampaignError> {
        for (b, (raw_b, at)) in baselines.iter_mut().zip(raw) {
            for name in &raw_b.per {
                let k = factors.iter().position(|f| f.name() == name).ok_or_else(|| {
                    self.lines.fail(at.clone(), format!("baseline {}: per names no factor {name}", b.name))
                })?;
                if matches!(factors[k], Factor::Random { .. }) || baseline_factor.is_some_and(|(f, _)| *f == k) {
                    return Err(self.lines.fail(
                        at.clone(),
                        format!("baseline {}: per {name}: a baseline follows a factor of levels, seeds or swaps that does not choose the baseline", b.name),
                    ));
                }
                if b.per.contains(&k) {
                    return Err(self.lines.fail(at.clone(), format!("baseline {}: per names {name} twice", b.name)));
                }
                b.per.push(k);
            }
        }
        Ok(())
    }

    /// How many samples the random factors draw, and how: a `[random]` table exactly when there
    /// are random factors.
    fn random(&self, raw: Option<&Spanned<RawRandom>>, factors: &[Factor]) -> Result<(usize, Sampling), CampaignError> {
        let random_factors = factors.iter().filter(|f| matches!(f, Factor::Random { .. })).count();
        match raw {
            None if random_factors > 0 => {
                Err(self.lines.fail(0..0, "random factors need a [random] table with samples"))
            }
            None => Ok((1, Sampling::MonteCarlo)),
            Some(random) => {
                let r = random.get_ref();
                if r.samples == 0 || random_factors == 0 {
                    return Err(self
                        .lines
                        .fail(random.span(), "[random] needs samples >= 1 and at least one random factor"));
                }
                Ok((r.samples, r.method.unwrap_or_default()))
            }
        }
    }

    /// At most [`MAX_CASES`] cases, counted without overflow before anything is created.
    fn case_count(&self, factors: &[Factor], samples: usize, raw: &[Spanned<RawFactor>]) -> Result<(), CampaignError> {
        // The count in u128, which the product of any factors of usize levels fits unless it
        // exceeds 3.4e38; either way it is checked before anything is created.
        let count =
            factors.iter().try_fold(samples as u128, |count, factor| count.checked_mul(factor.level_count() as u128));
        if count.is_some_and(|c| c <= u128::from(MAX_CASES)) {
            return Ok(());
        }
        let levels: Vec<String> = factors.iter().map(|f| f.level_count().to_string()).collect();
        let count = count.map_or("more than 3.4e38".to_string(), |c| c.to_string());
        let at = raw.last().map_or(0..0, |f| f.span());
        Err(self.lines.fail(
            at,
            format!(
                "the campaign has {count} cases ({} levels, {samples} samples), more than the {MAX_CASES} a campaign may have",
                if levels.is_empty() { "no".to_string() } else { levels.join(" x ") }
            ),
        ))
    }

    /// The samples every case records, where the campaign or the system gives the experiment:
    /// the experiment as the master will take it (the campaign's values, else the system's);
    /// what the master would refuse in every case is refused here.
    fn recorded_samples(
        &self,
        raw: &RawCampaign,
        [start, stop, step]: [Option<f64>; 3],
        record_every: usize,
    ) -> Result<Option<f64>, CampaignError> {
        let known = self.catalogue.experiment();
        let [own_start, own_stop, own_step] = known.unwrap_or([None; 3]);
        let run_start = start.or(own_start).unwrap_or(0.0);
        let at = raw.stop.as_ref().or(raw.step.as_ref()).map_or(0..0, |v| v.span());
        let steps = match (stop.or(own_stop), step.or(own_step)) {
            (Some(stop), Some(step)) => {
                crate::Experiment::count(run_start, stop, step)
                    .map_err(|e| self.lines.fail(at.clone(), e.to_string()))?
                    .2
            }
            _ if known.is_none() => return Ok(None),
            (None, _) => {
                return Err(self.lines.fail(at, "no stop time: give stop (the system's DefaultExperiment gives none)"))
            }
            (_, None) => {
                return Err(self.lines.fail(at, "no step: give step (the system has no FixedStepAlgorithm annotation)"))
            }
        };
        Ok(Some((steps / record_every as u64) as f64 + 1.0))
    }

    fn metrics(
        &self,
        raw: &[Spanned<RawMetric>],
        record: &[VariablePath],
        recorded_samples: Option<f64>,
        has_baseline: bool,
    ) -> Result<Vec<Metric>, CampaignError> {
        let mut metrics: Vec<Metric> = Vec::new();
        for m in raw {
            let metric = self.metric(m, record, recorded_samples)?;
            if metric.relative && !has_baseline {
                return Err(self
                    .lines
                    .fail(m.span(), format!("metric {} is relative, but there is no [baseline]", metric.name)));
            }
            if metrics.iter().any(|other| other.name == metric.name) {
                return Err(self.lines.fail(m.span(), format!("a second metric is named {}", metric.name)));
            }
            metrics.push(metric);
        }
        Ok(metrics)
    }

    fn requirements(
        &self,
        raw: &[Spanned<RawRequirement>],
        metrics: &[Metric],
        has_baseline: bool,
    ) -> Result<Vec<Requirement>, CampaignError> {
        let mut requirements: Vec<Requirement> = Vec::new();
        for r in raw {
            let requirement = self.requirement(r, metrics, has_baseline)?;
            if requirements.iter().any(|other| other.name == requirement.name) {
                return Err(self.lines.fail(r.span(), format!("a second requirement is named {}", requirement.name)));
            }
            requirements.push(requirement);
        }
        Ok(requirements)
    }

    fn searches(
        &self,
        raw: &[Spanned<RawSearch>],
        requirements: &[Requirement],
        baselines: &[NamedBaseline],
        factors: &[Factor],
        realisations: Option<usize>,
    ) -> Result<Vec<Search>, CampaignError> {
        let mut searches: Vec<Search> = Vec::new();
        for s in raw {
            let mut search = self.search(s, requirements)?;
            search.baseline = match &s.get_ref().baseline {
                Some(name) => Some(baseline_named(self.lines, baselines, name.get_ref(), name.span())?),
                None if baselines.len() > 1 => {
                    return Err(self
                        .lines
                        .fail(s.span(), format!("search {}: name its baseline (baseline = \"...\")", search.name)))
                }
                None => (!baselines.is_empty()).then_some(0),
            };
            if let Some(fraction) = &s.get_ref().fraction {
                search.fraction = Some(self.search_fraction(fraction, &search, factors, realisations)?);
            }
            if searches.iter().any(|other| other.name == search.name) {
                return Err(self.lines.fail(s.span(), format!("a second search is named {}", search.name)));
            }
            searches.push(search);
        }
        Ok(searches)
    }

    /// A search's fraction of realisations: in (0, 1], with a realisations factor whose
    /// parameters the search does not set.
    fn search_fraction(
        &self,
        fraction: &Spanned<f64>,
        search: &Search,
        factors: &[Factor],
        realisations: Option<usize>,
    ) -> Result<f64, CampaignError> {
        let f = *fraction.get_ref();
        let Some(k) = realisations else {
            return Err(self.lines.fail(
                fraction.span(),
                format!("search {}: fraction needs a factor of realisations (realisations = true)", search.name),
            ));
        };
        if !(f > 0.0 && f <= 1.0) {
            return Err(self
                .lines
                .fail(fraction.span(), format!("search {}: fraction {f} must lie in (0, 1]", search.name)));
        }
        let varied = factors[k].columns();
        if let Some(column) = varied.iter().find(|c| search.overrides.values.iter().any(|(p, _)| p.to_string() == **c))
        {
            return Err(self.lines.fail(
                fraction.span(),
                format!(
                    "search {}: it sets {column}, which the realisations factor {} varies",
                    search.name,
                    factors[k].name()
                ),
            ));
        }
        Ok(f)
    }

    /// The scenarios `[report]` draws one by one: each the label of a level.
    fn report_scenarios(
        &self,
        raw: Option<&Spanned<RawReport>>,
        factors: &[Factor],
    ) -> Result<Vec<String>, CampaignError> {
        let Some(report) = raw else { return Ok(Vec::new()) };
        let known: Vec<&String> = factors
            .iter()
            .filter_map(|f| match f {
                Factor::Levels { labels: Some(labels), .. } => Some(labels.iter()),
                _ => None,
            })
            .flatten()
            .collect();
        if let Some(scenario) = report.get_ref().scenarios.iter().find(|s| !known.contains(s)) {
            return Err(self.lines.fail(
                report.span(),
                format!("[report] scenarios: {scenario} is not the label of a level (labels = [...])"),
            ));
        }
        Ok(report.get_ref().scenarios.clone())
    }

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
        // `parameters` goes with `values` (paired) or with `seeds` (a seed for each).
        let paired = f.parameters.is_some() && f.seeds.is_none();
        let kinds = [f.replace.is_some(), f.seeds.is_some(), f.distribution.is_some(), paired];
        if kinds.iter().filter(|&&k| k).count() > 1
            || (f.parameter.is_some() && (f.replace.is_some() || f.parameters.is_some()))
        {
            return Err(fail(format!(
                "factor {} mixes kinds: give parameter and values, parameters and values (paired), replace and fmus, parameter and seeds, or parameter and distribution",
                index + 1
            )));
        }
        if let Some(component) = &f.replace {
            return self.swap_factor(f, component, &fail);
        }
        if f.fmus.is_some() {
            return Err(fail("fmus belongs to a swap factor (replace = \"component\")".into()));
        }
        if let Some(count) = f.seeds {
            return self.seeds_factor(f, count, &fail);
        }
        if let Some(kind) = &f.distribution {
            let parameter =
                f.parameter.as_ref().ok_or_else(|| fail("a random factor needs the parameter it sets".into()))?;
            let parameter_path = self.parameter_of_kind(parameter, None, ValueKind::Real, "a random factor")?;
            let name = f.name.clone().unwrap_or_else(|| parameter.get_ref().clone());
            return Ok(Factor::Random { name, parameter: parameter_path, distribution: self.distribution(kind, f)? });
        }
        if f.parameter.is_none() && f.parameters.is_none() {
            return Err(fail(format!(
                "factor {}: give parameter and values, parameters and values (paired), replace and fmus, parameter and seeds, or parameter and distribution",
                index + 1
            )));
        }
        self.levels_factor(f, &fail)
    }

    /// `parameter` or `parameters` with `seeds = N`. Several parameters need a `name`: the
    /// seeds are keyed by it, and no parameter's name stands for the others.
    fn seeds_factor(
        &self,
        f: &RawFactor,
        count: usize,
        fail: &dyn Fn(String) -> CampaignError,
    ) -> Result<Factor, CampaignError> {
        let listed: Vec<&Spanned<String>> = match (&f.parameter, &f.parameters) {
            (Some(one), None) => vec![one],
            (None, Some(several)) if !several.is_empty() => several.iter().collect(),
            _ => {
                return Err(fail(
                    "a seeds factor needs the parameter it sets (parameter, or parameters = [...])".into(),
                ))
            }
        };
        if count == 0 || f.values.is_some() || f.distribution.is_some() {
            return Err(fail("a seeds factor has seeds >= 1 and neither values nor a distribution".into()));
        }
        let mut parameters = Vec::with_capacity(listed.len());
        for parameter in &listed {
            let path = self.parameter_of_kind(parameter, None, ValueKind::Integer, "a seeds factor")?;
            if parameters.contains(&path) {
                return Err(fail(format!("a seeds factor sets {path} twice")));
            }
            parameters.push(path);
        }
        let name = match (&f.name, listed.as_slice()) {
            (Some(name), _) => name.clone(),
            (None, [one]) => one.get_ref().clone(),
            (None, _) => {
                return Err(fail("a seeds factor of several parameters needs a name: its seeds are keyed by it".into()))
            }
        };
        Ok(Factor::Seeds { name, parameters, count })
    }

    fn swap_factor(
        &self,
        f: &RawFactor,
        component: &Spanned<String>,
        fail: &dyn Fn(String) -> CampaignError,
    ) -> Result<Factor, CampaignError> {
        let files =
            f.fmus.as_ref().filter(|l| !l.is_empty()).ok_or_else(|| fail("a swap factor needs fmus = [...]".into()))?;
        let fmus = files.iter().map(|file| self.fmu(component, file)).collect::<Result<Vec<_>, _>>()?;
        Ok(Factor::Swap {
            name: f.name.clone().unwrap_or_else(|| format!("{}.fmu", component.get_ref())),
            component: component.get_ref().clone(),
            fmus,
        })
    }

    /// A random factor's distribution, with the parameters its kind needs, each finite, and
    /// every value it can draw a finite number.
    fn distribution(&self, kind: &Spanned<DistributionKind>, f: &RawFactor) -> Result<Distribution, CampaignError> {
        let fail = |reason: String| self.lines.fail(kind.span(), reason);
        let need = |value: Option<f64>, what: &str| {
            value
                .filter(|v| v.is_finite())
                .ok_or_else(|| fail(format!("distribution {} needs a finite {what}", kind.get_ref().as_str())))
        };
        match kind.get_ref() {
            DistributionKind::Uniform => {
                let (low, high) = (need(f.low, "low")?, need(f.high, "high")?);
                if low >= high {
                    return Err(fail(format!("uniform from {low} to {high}: low must be below high")));
                }
                if !(high - low).is_finite() {
                    return Err(fail(format!("uniform from {low} to {high}: its width is beyond the largest number")));
                }
                Ok(Distribution::Uniform { low, high })
            }
            DistributionKind::Normal => {
                let (mean, deviation) = (need(f.mean, "mean")?, need(f.deviation, "deviation")?);
                if deviation <= 0.0 {
                    return Err(fail(format!("normal deviation {deviation} must be positive")));
                }
                // The quantile reaches 8.2 deviations at the smallest sample.
                if !(mean.abs() + 9.0 * deviation).is_finite() {
                    return Err(fail(format!(
                        "normal of mean {mean} and deviation {deviation}: its tails are beyond the largest number"
                    )));
                }
                Ok(Distribution::Normal { mean, deviation })
            }
            DistributionKind::Relative => {
                let (nominal, percent) = (need(f.nominal, "nominal")?, need(f.percent, "percent")?);
                if !(percent > 0.0 && percent < 100.0) {
                    return Err(fail(format!("percent {percent} must lie in (0, 100)")));
                }
                if !(nominal.abs() * 2.0).is_finite() {
                    return Err(fail(format!("relative to {nominal}: its upper end is beyond the largest number")));
                }
                Ok(Distribution::Relative { nominal, percent })
            }
        }
    }

    /// Listed levels: of one parameter, or rows of paired values of several, with optional
    /// labels (one per level, each once).
    fn levels_factor(&self, f: &RawFactor, fail: &dyn Fn(String) -> CampaignError) -> Result<Factor, CampaignError> {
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
        if let (Some(_), Some(parameter), None) = (&labels, &f.parameter, &f.name) {
            // The labels go into a column of the factor's name, which is by default its
            // parameter's: the two columns would be one.
            return Err(fail(format!(
                "factor {}: its labels go into a column of the factor's name, which is its parameter's without a name: give it a name",
                parameter.get_ref()
            )));
        }
        if let Some(parameter) = &f.parameter {
            let path = self.parameter(parameter, None)?;
            let levels = values
                .iter()
                .map(|v| Ok(vec![self.value_for(&path, None, v)?]))
                .collect::<Result<Vec<_>, CampaignError>>()?;
            let name = f.name.clone().unwrap_or_else(|| parameter.get_ref().clone());
            return Ok(Factor::Levels { name, parameters: vec![path], levels, labels });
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
        Ok(Factor::Levels { name: f.name.clone().unwrap_or(joined), parameters, levels, labels })
    }

    fn metric(
        &self,
        spanned: &Spanned<RawMetric>,
        record: &[VariablePath],
        recorded_samples: Option<f64>,
    ) -> Result<Metric, CampaignError> {
        let m = spanned.get_ref();
        let kind = self.metric_kind(spanned, record, recorded_samples)?;
        let fail = |reason: String| self.lines.fail(spanned.span(), format!("metric {}: {reason}", m.name));
        for (name, bound) in [("from", m.from), ("to", m.to)] {
            if bound.is_some_and(|t| !t.is_finite()) {
                return Err(fail(format!("{name} = {} s is not a finite time", bound.unwrap_or_default())));
            }
        }
        if let (Some(from), Some(to)) = (m.from, m.to) {
            if from >= to || from.is_nan() || to.is_nan() {
                return Err(fail(format!("from {from} s is not before to {to} s")));
            }
        }
        if !m.offset.is_finite() {
            return Err(fail("offset must be finite".into()));
        }
        if m.decibels && !matches!(kind, MetricKind::Rms(_) | MetricKind::MaxAbs(_)) {
            return Err(fail("decibels applies to rms and max_abs (a transmissibility is in dB already)".into()));
        }
        if m.envelope && matches!(kind, MetricKind::Transmissibility { .. }) {
            return Err(fail("envelope keeps a signal's history (rms, max_abs, fraction_true)".into()));
        }
        let limit = match &m.limit {
            None => None,
            Some(_) if !m.envelope => return Err(fail("limit is drawn beside the envelope (envelope = true)".into())),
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

    /// What a metric computes, on signals the campaign records.
    fn metric_kind(
        &self,
        spanned: &Spanned<RawMetric>,
        record: &[VariablePath],
        recorded_samples: Option<f64>,
    ) -> Result<MetricKind, CampaignError> {
        let m = spanned.get_ref();
        let fail = |reason: String| self.lines.fail(spanned.span(), format!("metric {}: {reason}", m.name));
        let signal = |text: &Option<Spanned<String>>, what: &str| -> Result<VariablePath, CampaignError> {
            let text =
                text.as_ref().ok_or_else(|| fail(format!("a {} metric needs {what}", m.kind.get_ref().as_str())))?;
            let path = self.path(text)?;
            if !record.contains(&path) {
                return Err(self.lines.fail(text.span(), format!("{path} is not recorded (add it to record)")));
            }
            Ok(path)
        };
        Ok(match m.kind.get_ref() {
            MetricName::Transmissibility => {
                let at = match (m.at, m.band) {
                    (Some(f), None) if f.is_finite() && f >= 0.0 => Frequencies::At(f),
                    (None, Some([low, high])) if low.is_finite() && high.is_finite() && 0.0 <= low && low < high => {
                        Frequencies::PeakIn(low, high)
                    }
                    _ => return Err(fail("give at = frequency or band = [low, high] (Hz, low < high)".into())),
                };
                let segment = m.segment.unwrap_or(mvms_signal::estimate::STUDY_SEGMENT);
                if segment < 16 {
                    return Err(fail(format!("segment {segment} is too short")));
                }
                // A segment longer than the record would fail every case (and is allocated first).
                let most = recorded_samples.unwrap_or(MAX_SEGMENT as f64).min(MAX_SEGMENT as f64);
                if segment as f64 > most {
                    return Err(fail(format!(
                        "segment {segment} is longer than the {most} samples a case records{}",
                        if recorded_samples.is_some() { "" } else { " at the most" }
                    )));
                }
                MetricKind::Transmissibility {
                    input: signal(&m.input, "input")?,
                    output: signal(&m.output, "output")?,
                    segment,
                    at,
                }
            }
            MetricName::Rms => MetricKind::Rms(signal(&m.signal, "signal")?),
            MetricName::MaxAbs => MetricKind::MaxAbs(signal(&m.signal, "signal")?),
            MetricName::FractionTrue => MetricKind::FractionTrue(signal(&m.signal, "signal")?),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A system of one component `c`: Real parameters p and q, Integers seed and seed2, a Boolean flag,
    /// recordable outputs y and u; and the default experiment `experiment` gives.
    struct Bench {
        experiment: Option<[Option<f64>; 3]>,
    }

    impl Catalogue for Bench {
        fn settable(&self, component: &str, _fmu: Option<&Path>, variable: &str) -> Option<Result<(), String>> {
            let known = ["p", "q", "seed", "seed2", "flag"].contains(&variable);
            (component == "c").then(|| if known { Ok(()) } else { Err(format!("has no variable {variable}")) })
        }
        fn recordable(&self, component: &str, variable: &str) -> Option<Result<(), String>> {
            let known = ["y", "u", "flag"].contains(&variable);
            (component == "c").then(|| if known { Ok(()) } else { Err(format!("has no variable {variable}")) })
        }
        fn swappable(&self, component: &str, fmu: &Path) -> Option<Result<(), String>> {
            let fits = fmu.file_name().is_some_and(|n| n != "wrong.fmu");
            (component == "c").then(|| if fits { Ok(()) } else { Err("another model".into()) })
        }
        fn kind(&self, _component: &str, _fmu: Option<&Path>, variable: &str) -> Option<ValueKind> {
            Some(match variable {
                "seed" | "seed2" => ValueKind::Integer,
                "flag" => ValueKind::Boolean,
                _ => ValueKind::Real,
            })
        }
        fn experiment(&self) -> Option<[Option<f64>; 3]> {
            self.experiment
        }
        fn accepts(&self, _component: &str, _fmu: Option<&Path>, variable: &str, value: &str) -> Result<(), String> {
            match variable {
                "flag" if !["true", "false"].contains(&value) => Err(format!("{value} is not a Boolean")),
                _ => Ok(()),
            }
        }
    }

    const HEAD: &str = "system = \"system.ssd\"\nrecord = [\"c.y\", \"c.u\", \"c.flag\"]\nseed = 7\n";

    fn parse_with(text: &str, experiment: Option<[Option<f64>; 3]>) -> Result<Campaign, CampaignError> {
        let folder = std::env::temp_dir().join(format!("mvms-campaign-file-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        std::fs::write(folder.join("system.ssd"), "").unwrap();
        Campaign::parse(&folder.join("campaign.toml"), text.to_string(), &|_: &Path| Ok(Bench { experiment }))
    }

    /// Refuses `text` with a message containing `reason`, at the line where the last line of
    /// `at` is, where `at` first occurs (a table is refused at its header, a key at its line).
    fn assert_refused_with(text: &str, experiment: Option<[Option<f64>; 3]>, at: &str, reason: &str) {
        let start = text.find(at).unwrap_or_else(|| panic!("{at:?} is not in the text"));
        let line = text[..start].matches('\n').count() + at.trim_end().matches('\n').count() + 1;
        match parse_with(text, experiment) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(CampaignError::File { line: got, reason: message, .. }) => {
                assert!(message.contains(reason), "{text}\n=> {message}\n(expected {reason:?})");
                assert_eq!(got, line, "{text}\n=> {message}");
            }
            Err(other) => panic!("{text}\n=> not a file error: {other}"),
        }
    }

    /// HEAD and `body`, refused at the first line of `at`.
    fn assert_refused(body: &str, at: &str, reason: &str) {
        assert_refused_with(&format!("{HEAD}{body}"), None, at, reason);
    }

    #[test]
    fn a_whole_campaign_reads_into_its_parts() {
        let c = parse_with(
            &format!(
                "{HEAD}stop = 1.0\nstep = 1e-3\nrecord_interval = 2e-3\nrecord_mean = true\n[set]\n\"c.q\" = 2.0\n\
                 [baseline]\nset = {{ \"c.flag\" = false }}\nper = [\"seed\"]\n\
                 [[factor]]\nname = \"seed\"\nparameter = \"c.seed\"\nseeds = 3\nrealisations = true\n\
                 [[factor]]\nparameter = \"c.p\"\ndistribution = \"normal\"\nmean = 1.0\ndeviation = 0.1\n\
                 [random]\nsamples = 4\nmethod = \"latin-hypercube\"\n\
                 [[metric]]\nname = \"level\"\nkind = \"rms\"\nsignal = \"c.y\"\ndecibels = true\nrelative = true\n\
                 [[requirement]]\nname = \"quiet\"\nmetric = \"level\"\nmax = -20.0\nrelative = true\n\
                 [[search]]\nname = \"edge\"\nparameter = \"c.q\"\nbracket = [0.0, 4.0]\ntolerance = 0.01\n\
                 requirement = \"quiet\"\nfraction = 0.5\n"
            ),
            None,
        )
        .unwrap();
        assert_eq!((c.start, c.stop, c.step, c.record_every, c.record_mean), (None, Some(1.0), Some(1e-3), 2, true));
        assert_eq!(c.record.len(), 3);
        assert_eq!(c.base.values.len(), 1);
        assert_eq!(c.baselines.len(), 1);
        assert_eq!(c.baselines[0].per, vec![0]);
        assert_eq!(c.realisations, Some(0));
        assert_eq!((c.samples, c.sampling), (4, Sampling::LatinHypercube));
        assert!(
            matches!(c.factors[1], Factor::Random { distribution: Distribution::Normal { mean, deviation }, .. } if mean == 1.0 && deviation == 0.1)
        );
        assert_eq!(c.strata["c.p"].len(), 4);
        assert_eq!(c.metrics[0].kind, MetricKind::Rms(VariablePath::parse("c.y").unwrap()));
        assert_eq!((c.requirements[0].bound, c.requirements[0].limit), (Bound::AtMost, -20.0));
        assert_eq!((c.searches[0].baseline, c.searches[0].fraction), (Some(0), Some(0.5)));
    }

    #[test]
    fn the_experiment_and_the_record_are_refused_where_they_are_wrong() {
        assert_refused("start = inf\n", "start", "start = inf must be a finite number of seconds");
        assert_refused("stop = 0.0\n", "stop", "stop = 0 must be a positive, finite number of seconds");
        assert_refused("record_interval = 0.01\n", "record_interval", "record_interval needs step");
        assert_refused("record_mean = true\n", "record_mean", "record_mean needs the record_interval it averages over");
        assert_refused("step = 1e-3\nrecord_interval = 0.0015\n", "record_interval", "is not a whole number of steps");
        let record = |list: &str| format!("system = \"system.ssd\"\nseed = 1\nrecord = {list}\n");
        assert_refused_with(&record("[]"), None, "record", "record names no signal");
        assert_refused_with(&record("[\"c.y\", \"c.y\"]"), None, "record", "c.y is recorded twice");
        assert_refused_with(&record("[\"c.v\"]"), None, "record", "c.v: has no variable v");
        assert_refused_with(&record("[\"d.y\"]"), None, "record", "the system has no component d");
        assert_refused_with(&record("[\"cy\"]"), None, "record", "cy");
        let missing = "system = \"elsewhere.ssd\"\nseed = 1\nrecord = [\"c.y\"]\n";
        assert_refused_with(missing, None, "system", "does not exist");
        assert_refused("colour = 1\n", "colour", "unknown field `colour`");
    }

    #[test]
    fn the_system_s_own_experiment_must_give_what_the_campaign_does_not() {
        let stop_only = Some([None, Some(1.0), None]);
        assert_refused_with(&format!("{HEAD}stop = 1.0\n"), stop_only, "stop", "no step: give step");
        let step_only = Some([None, None, Some(1e-3)]);
        assert_refused_with(&format!("{HEAD}step = 1e-3\n"), step_only, "step", "no stop time: give stop");
        // With both known, a campaign without them reads, and its segment is checked against the
        // samples a case records: 1 s at 1 ms is 1001.
        let both = Some([None, Some(1.0), Some(1e-3)]);
        let metric = "[[metric]]\nname = \"t\"\nkind = \"transmissibility\"\ninput = \"c.u\"\noutput = \"c.y\"\nat = 1.0\nsegment = 2048\n";
        assert_refused_with(
            &format!("{HEAD}{metric}"),
            both,
            "[[metric]]",
            "longer than the 1001 samples a case records",
        );
        assert!(parse_with(&format!("{HEAD}{}", metric.replace("2048", "1000")), both).is_ok());
    }

    #[test]
    fn values_and_swaps_are_refused_at_their_key() {
        assert_refused("[set]\n\"c.r\" = 1.0\n", "\"c.r\"", "c.r: has no variable r");
        assert_refused("[set]\n\"c.p\" = [1.0]\n", "[1.0]", "a value must be a number, a Boolean or an item name");
        assert_refused("[set]\n\"c.p\" = nan\n", "nan", "NaN is not a finite value");
        assert_refused("[replace]\nc = \"wrong.fmu\"\n", "\nc = ", "cannot replace c: another model");
        assert_refused("[replace]\nd = \"other.fmu\"\n", "\nd = ", "the system has no component d");
    }

    #[test]
    fn baselines_are_refused_where_they_are_inconsistent() {
        let two = "[[baseline]]\nname = \"a\"\n[[baseline]]\nname = \"b\"\n";
        assert_refused(
            "[[baseline]]\nname = \"a\"\n[[baseline]]\n",
            "[[baseline]]",
            "each of several [[baseline]] tables needs a name",
        );
        assert_refused(
            "[[baseline]]\nname = \"a\"\n[[baseline]]\nname = \"a\"\n",
            "[[baseline]]",
            "a second baseline is named a",
        );
        assert_refused(
            two,
            "[[baseline]]",
            "with several baselines, one factor names the baseline of each of its levels",
        );
        let factor = |rest: &str| format!("{two}[[factor]]\nparameter = \"c.p\"\nvalues = [1.0, 2.0]\n{rest}");
        assert_refused(&factor("baselines = [\"a\"]\n"), "baselines = ", "1 baselines for 2 levels");
        assert_refused(
            &factor("baselines = [\"a\", \"c\"]\n"),
            "baselines = ",
            "no baseline is named c (the baselines: a, b)",
        );
        let seeds = format!("{two}[[factor]]\nparameter = \"c.seed\"\nseeds = 2\nbaselines = [\"a\", \"b\"]\n");
        assert_refused(&seeds, "baselines = ", "baselines belong to a factor of listed levels (values)");
        let both = factor("baselines = [\"a\", \"b\"]\n[[factor]]\nparameter = \"c.q\"\nvalues = [1.0, 2.0]\nbaselines = [\"a\", \"b\"]\n");
        assert_refused(
            &both,
            "\"c.q\"\nvalues = [1.0, 2.0]\nbaselines",
            "only one factor may name its levels' baselines",
        );
        let per = |per: &str, factor: &str| format!("[baseline]\nper = [{per}]\n{factor}");
        let seeds = "[[factor]]\nname = \"s\"\nparameter = \"c.seed\"\nseeds = 2\n";
        assert_refused(&per("\"t\"", seeds), "[baseline]", "baseline baseline: per names no factor t");
        assert_refused(&per("\"s\", \"s\"", seeds), "[baseline]", "baseline baseline: per names s twice");
        let random = "[[factor]]\nname = \"r\"\nparameter = \"c.p\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 1.0\n[random]\nsamples = 2\n";
        assert_refused(
            &per("\"r\"", random),
            "[baseline]",
            "per r: a baseline follows a factor of levels, seeds or swaps",
        );
    }

    /// The seeds a campaign's case sets, by parameter.
    fn seeds_of(campaign: &Campaign, id: i64) -> Vec<(String, i64)> {
        let case = campaign.case(id).unwrap();
        case.columns.iter().map(|(column, value)| (column.clone(), value.parse().unwrap())).collect()
    }

    #[test]
    fn a_seeds_factor_of_several_parameters_gives_each_its_own_seed() {
        let factor =
            |parameters: &str| format!("[[factor]]\nname = \"noise\"\n{parameters}\nseeds = 3\nrealisations = true\n");
        let both = parse_with(&format!("{HEAD}{}", factor("parameters = [\"c.seed\", \"c.seed2\"]")), None).unwrap();
        let one = parse_with(&format!("{HEAD}{}", factor("parameter = \"c.seed\"")), None).unwrap();
        assert_eq!(both.case_count(), 3);
        let mut seen = Vec::new();
        for id in 1..=3 {
            let seeds = seeds_of(&both, id);
            let columns: Vec<&str> = seeds.iter().map(|(c, _)| c.as_str()).collect();
            assert_eq!(columns, ["c.seed", "c.seed2"]);
            for (_, seed) in &seeds {
                assert!((0..=i64::from(i32::MAX)).contains(seed), "{seed} is not a non-negative Integer");
                assert!(!seen.contains(seed), "seed {seed} drawn twice");
                seen.push(*seed);
            }
        }
        // Parameter j of level k is draw k P + j of the factor's stream: with one parameter,
        // draw k is level k, so a factor of one parameter keeps the seeds it always had.
        let mut one_parameter = Vec::new();
        for id in 1..=3 {
            one_parameter.extend(seeds_of(&one, id).into_iter().map(|(_, seed)| seed));
        }
        assert_eq!(one_parameter, seen[..3]);
    }

    #[test]
    fn a_seeds_factor_of_several_parameters_is_refused_where_it_is_wrong() {
        let seeds = |keys: &str| format!("[[factor]]\n{keys}\nseeds = 2\n");
        assert_refused(
            &seeds("parameters = [\"c.seed\", \"c.seed2\"]"),
            "[[factor]]",
            "a seeds factor of several parameters needs a name",
        );
        assert_refused(
            &seeds("name = \"n\"\nparameters = [\"c.seed\", \"c.seed\"]"),
            "[[factor]]",
            "a seeds factor sets c.seed twice",
        );
        assert_refused(
            &seeds("name = \"n\"\nparameters = [\"c.seed\", \"c.q\"]"),
            "\"c.q\"",
            "a seeds factor sets c.q, which is Real; it needs an Integer parameter",
        );
        assert_refused(
            &seeds("name = \"n\"\nparameters = []"),
            "[[factor]]",
            "a seeds factor needs the parameter it sets",
        );
        assert_refused(
            &seeds("parameter = \"c.seed\"\nparameters = [\"c.seed2\"]"),
            "[[factor]]",
            "factor 1 mixes kinds",
        );
    }

    #[test]
    fn factors_are_refused_at_their_table_or_key() {
        let mixed = "[[factor]]\nparameter = \"c.seed\"\nseeds = 2\ndistribution = \"normal\"\n";
        assert_refused(mixed, "[[factor]]", "factor 1 mixes kinds");
        assert_refused("[[factor]]\nfmus = [\"a.fmu\"]\n", "[[factor]]", "fmus belongs to a swap factor");
        assert_refused("[[factor]]\nreplace = \"c\"\nfmus = []\n", "[[factor]]", "a swap factor needs fmus = [...]");
        assert_refused(
            "[[factor]]\nreplace = \"c\"\nfmus = [\"wrong.fmu\"]\n",
            "replace",
            "cannot replace c: another model",
        );
        assert_refused("[[factor]]\nseeds = 2\n", "[[factor]]", "a seeds factor needs the parameter it sets");
        assert_refused(
            "[[factor]]\nparameter = \"c.seed\"\nseeds = 0\n",
            "[[factor]]",
            "a seeds factor has seeds >= 1",
        );
        assert_refused(
            "[[factor]]\nparameter = \"c.p\"\nseeds = 2\n",
            "parameter",
            "a seeds factor sets c.p, which is Real; it needs an Integer parameter",
        );
        assert_refused(
            "[[factor]]\ndistribution = \"uniform\"\n",
            "[[factor]]",
            "a random factor needs the parameter it sets",
        );
        assert_refused("[[factor]]\nname = \"n\"\n", "[[factor]]", "factor 1: give parameter and values");
        assert_refused(
            "[[factor]]\nparameter = \"c.p\"\nvalues = []\n",
            "[[factor]]",
            "values must list at least one level",
        );
        assert_refused(
            "[[factor]]\nparameter = \"c.p\"\nvalues = [1.0]\nlabels = [\"a\", \"b\"]\n",
            "labels",
            "2 labels for 1 levels",
        );
        assert_refused(
            "[[factor]]\nparameter = \"c.p\"\nvalues = [1.0, 2.0]\nlabels = [\"a\", \"a\"]\n",
            "labels",
            "the label a names two levels",
        );
        let unnamed = "[[factor]]\nparameter = \"c.p\"\nvalues = [1.0]\nlabels = [\"a\"]\n";
        assert_refused(unnamed, "[[factor]]", "factor c.p: its labels go into a column of the factor's name");
        assert!(parse_with(&format!("{HEAD}{}", unnamed.replace("[[factor]]\n", "[[factor]]\nname = \"n\"\n")), None)
            .is_ok());
        assert_refused("[[factor]]\nparameter = \"c.flag\"\nvalues = [true, \"x\"]\n", "values", "x is not a Boolean");
        assert_refused("[[factor]]\nparameters = []\nvalues = [1.0]\n", "[[factor]]", "parameters is empty");
        assert_refused(
            "[[factor]]\nparameters = [\"c.p\", \"c.q\"]\nvalues = [1.0]\n",
            "1.0]",
            "each level of paired parameters is a list of 2 values",
        );
        assert_refused(
            "[[factor]]\nparameters = [\"c.p\", \"c.p\"]\nvalues = [[1.0, 2.0]]\n",
            "[[factor]]",
            "factor c.p+c.p sets it twice: c.p",
        );
        let two = "[[factor]]\nparameter = \"c.p\"\nvalues = [1.0]\n[[factor]]\nname = \"other\"\nparameter = \"c.p\"\nvalues = [2.0]\n";
        assert_refused(two, "[1.0]\n[[factor]]", "factor other sets it, and so does factor c.p: c.p");
        let same = "[[factor]]\nparameter = \"c.p\"\nvalues = [1.0]\n[[factor]]\nname = \"c.p\"\nparameter = \"c.q\"\nvalues = [2.0]\n";
        assert_refused(same, "[1.0]\n[[factor]]", "a second factor is named c.p");
    }

    #[test]
    fn distributions_are_refused_at_their_name() {
        let random = |rest: &str| format!("[[factor]]\nparameter = \"c.p\"\n{rest}\n[random]\nsamples = 2\n");
        let refused = |rest: &str, reason: &str| assert_refused(&random(rest), "distribution", reason);
        refused("distribution = \"uniform\"\nlow = 1.0\nhigh = 1.0", "uniform from 1 to 1: low must be below high");
        refused("distribution = \"uniform\"\nlow = -1e308\nhigh = 1e308", "its width is beyond the largest number");
        refused("distribution = \"uniform\"\nlow = 0.0", "distribution uniform needs a finite high");
        refused("distribution = \"normal\"\nmean = 0.0\ndeviation = 0.0", "normal deviation 0 must be positive");
        refused(
            "distribution = \"normal\"\nmean = 1e308\ndeviation = 1e307",
            "its tails are beyond the largest number",
        );
        refused("distribution = \"normal\"\nmean = inf\ndeviation = 1.0", "distribution normal needs a finite mean");
        refused("distribution = \"relative\"\nnominal = 1.0\npercent = 100.0", "percent 100 must lie in (0, 100)");
        refused(
            "distribution = \"relative\"\nnominal = 1e308\npercent = 10.0",
            "its upper end is beyond the largest number",
        );
        refused("distribution = \"gamma\"", "unknown variant `gamma`, expected one of `uniform`, `normal`, `relative`");
    }

    #[test]
    fn realisations_and_samples_are_refused_where_they_are_inconsistent() {
        let seeds = |name: &str| {
            format!("[[factor]]\nname = \"{name}\"\nparameter = \"c.seed\"\nseeds = 2\nrealisations = true\n")
        };
        let twice = format!("{}[[factor]]\nparameter = \"c.p\"\nvalues = [1.0]\nrealisations = true\n", seeds("s"));
        assert_refused(&twice, "realisations = true\n[[factor]]", "only one factor may hold the realisations");
        let swap = "[[factor]]\nreplace = \"c\"\nfmus = [\"a.fmu\"]\nrealisations = true\n";
        assert_refused(swap, "[[factor]]", "factor c.fmu: realisations are the seeds or the levels of one parameter");
        let labelled =
            "[[factor]]\nname = \"l\"\nparameter = \"c.p\"\nvalues = [1.0]\nlabels = [\"a\"]\nrealisations = true\n";
        assert_refused(
            labelled,
            "[[factor]]",
            "realisations are the seeds or the levels of one parameter, without labels",
        );
        let choosing = "[[baseline]]\nname = \"a\"\n[[baseline]]\nname = \"b\"\n[[factor]]\nparameter = \"c.p\"\nvalues = [1.0, 2.0]\nbaselines = [\"a\", \"b\"]\nrealisations = true\n";
        assert_refused(choosing, "[[factor]]", "factor c.p: the realisations cannot choose the baselines");
        let random = "[[factor]]\nparameter = \"c.p\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 1.0\n";
        assert_refused_with(
            &format!("{HEAD}{random}"),
            None,
            "system",
            "random factors need a [random] table with samples",
        );
        assert_refused(&format!("{random}[random]\nsamples = 0\n"), "[random]", "[random] needs samples >= 1");
        assert_refused("[random]\nsamples = 2\n", "[random]", "at least one random factor");
        assert_refused(
            &format!("{random}[random]\nsamples = 2\nmethod = \"sobol\"\n"),
            "\"sobol\"",
            "unknown variant `sobol`, expected `monte-carlo` or `latin-hypercube`",
        );
        assert_refused(
            "[[factor]]\nparameter = \"c.seed\"\nseeds = 1000001\n",
            "[[factor]]",
            "the campaign has 1000001 cases (1000001 levels, 1 samples)",
        );
    }

    #[test]
    fn metrics_are_refused_at_their_table_or_signal() {
        let metric = |kind: &str, rest: &str| format!("[[metric]]\nname = \"m\"\nkind = \"{kind}\"\n{rest}\n");
        let refused = |kind: &str, rest: &str, reason: &str| assert_refused(&metric(kind, rest), "[[metric]]", reason);
        refused("rms", "", "metric m: a rms metric needs signal");
        refused("rms", "signal = \"c.y\"\nrelative = true", "metric m is relative, but there is no [baseline]");
        refused(
            "transmissibility",
            "input = \"c.u\"\noutput = \"c.y\"",
            "metric m: give at = frequency or band = [low, high]",
        );
        refused(
            "transmissibility",
            "input = \"c.u\"\noutput = \"c.y\"\nband = [2.0, 1.0]",
            "give at = frequency or band",
        );
        refused(
            "transmissibility",
            "input = \"c.u\"\noutput = \"c.y\"\nat = 1.0\nsegment = 8",
            "metric m: segment 8 is too short",
        );
        let long = format!("input = \"c.u\"\noutput = \"c.y\"\nat = 1.0\nsegment = {}", MAX_SEGMENT + 1);
        refused("transmissibility", &long, "samples a case records at the most");
        refused("transmissibility", "output = \"c.y\"\nat = 1.0", "a transmissibility metric needs input");
        refused("max_abs", "signal = \"c.y\"\nfrom = inf", "metric m: from = inf s is not a finite time");
        refused("max_abs", "signal = \"c.y\"\nfrom = 2.0\nto = 1.0", "metric m: from 2 s is not before to 1 s");
        refused("max_abs", "signal = \"c.y\"\noffset = nan", "metric m: offset must be finite");
        refused("fraction_true", "signal = \"c.flag\"\ndecibels = true", "decibels applies to rms and max_abs");
        refused(
            "transmissibility",
            "input = \"c.u\"\noutput = \"c.y\"\nat = 1.0\nenvelope = true",
            "envelope keeps a signal's history",
        );
        refused("rms", "signal = \"c.y\"\nlimit = \"c.p\"", "limit is drawn beside the envelope (envelope = true)");
        assert_refused(
            &metric("rms", "signal = \"c.y\"\nenvelope = true\nlimit = \"c.seed\""),
            "limit",
            "a metric's limit sets c.seed, which is Integer",
        );
        assert_refused(&metric("rms", "signal = \"c.p\""), "signal", "c.p is not recorded (add it to record)");
        assert_refused(&metric("peak", ""), "\"peak\"", "unknown variant `peak`");
        let twice = format!("{}{}", metric("rms", "signal = \"c.y\""), metric("max_abs", "signal = \"c.y\""));
        assert_refused(&twice, "signal = \"c.y\"\n[[metric]]", "a second metric is named m");
    }

    #[test]
    fn requirements_and_searches_are_refused_at_their_table_or_key() {
        let metric = "[[metric]]\nname = \"m\"\nkind = \"rms\"\nsignal = \"c.y\"\n";
        let requirement = |rest: &str| format!("{metric}[[requirement]]\nname = \"r\"\n{rest}\n");
        assert_refused(&requirement("metric = \"n\"\nmax = 1.0"), "metric = \"n\"", "requirement r: no metric named n");
        assert_refused(&requirement("metric = \"m\""), "[[requirement]]", "requirement r: give one finite max or min");
        assert_refused(
            &requirement("metric = \"m\"\nmax = 1.0\nmin = 0.0"),
            "[[requirement]]",
            "give one finite max or min",
        );
        assert_refused(
            &requirement("metric = \"m\"\nmin = 1.0\nrelative = true"),
            "[[requirement]]",
            "requirement r is relative, but there is no [baseline]",
        );
        let twice = format!(
            "{}[[requirement]]\nname = \"r\"\nmetric = \"m\"\nmax = 2.0\n",
            requirement("metric = \"m\"\nmax = 1.0")
        );
        assert_refused(&twice, "max = 1.0\n[[requirement]]", "a second requirement is named r");
        let base = requirement("metric = \"m\"\nmax = 1.0");
        let search = |rest: &str| format!("{base}[[search]]\nname = \"s\"\nparameter = \"c.q\"\n{rest}\n");
        let interval = "bracket = [0.0, 1.0]\ntolerance = 0.01\nrequirement = \"r\"";
        assert_refused(
            &search("bracket = [1.0, 1.0]\ntolerance = 0.01\nrequirement = \"r\""),
            "bracket",
            "search s: bracket [1, 1] is not an interval",
        );
        assert_refused(
            &search("bracket = [0.0, 1.0]\ntolerance = 2.0\nrequirement = \"r\""),
            "[[search]]",
            "tolerance 2 must be positive and below the bracket's width 1",
        );
        assert_refused(
            &search("bracket = [0.0, 1.0]\ntolerance = 1e-16\nrequirement = \"r\""),
            "[[search]]",
            "is finer than the numbers resolve",
        );
        assert_refused(
            &search("bracket = [0.0, 1.0]\ntolerance = 0.01\nrequirement = \"x\""),
            "requirement = \"x\"",
            "search s: no requirement named x",
        );
        assert_refused(
            &search(&format!("{interval}\nfraction = 0.5")),
            "fraction",
            "search s: fraction needs a factor of realisations",
        );
        let seeds = "[[factor]]\nparameter = \"c.seed\"\nseeds = 2\nrealisations = true\n";
        assert_refused(
            &format!("{seeds}{}", search(&format!("{interval}\nfraction = 1.5"))),
            "fraction",
            "search s: fraction 1.5 must lie in (0, 1]",
        );
        let sets_seed =
            format!("{seeds}{}", search(&format!("{interval}\nfraction = 0.5\nset = {{ \"c.seed\" = 3 }}")));
        assert_refused(&sets_seed, "fraction", "search s: it sets c.seed, which the realisations factor c.seed varies");
        let two_baselines = "[[baseline]]\nname = \"a\"\n[[baseline]]\nname = \"b\"\n[[factor]]\nparameter = \"c.p\"\nvalues = [1.0, 2.0]\nbaselines = [\"a\", \"b\"]\n";
        assert_refused(
            &format!("{two_baselines}{}", search(interval)),
            "[[search]]",
            "search s: name its baseline (baseline = \"...\")",
        );
        assert_refused(
            &format!("{two_baselines}{}", search(&format!("{interval}\nbaseline = \"z\""))),
            "baseline = \"z\"",
            "no baseline is named z",
        );
        let twice = format!("{}[[search]]\nname = \"s\"\nparameter = \"c.p\"\n{interval}\n", search(interval));
        assert_refused(&twice, "requirement = \"r\"\n[[search]]", "a second search is named s");
        assert_refused(
            &search("bracket = [0.0, 1.0]\ntolerance = 0.01\nrequirement = \"r\"").replace("c.q", "c.seed"),
            "parameter = \"c.seed\"",
            "a search sets c.seed, which is Integer; it needs a Real parameter",
        );
    }

    #[test]
    fn the_report_draws_only_labelled_scenarios() {
        let table =
            "[[factor]]\nname = \"load\"\nparameter = \"c.p\"\nvalues = [1.0, 2.0]\nlabels = [\"low\", \"high\"]\n";
        assert!(parse_with(&format!("{HEAD}{table}[report]\nscenarios = [\"high\"]\n"), None).is_ok());
        assert_refused(
            &format!("{table}[report]\nscenarios = [\"mid\"]\n"),
            "[report]",
            "[report] scenarios: mid is not the label of a level",
        );
    }
}
