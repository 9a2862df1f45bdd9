//! From factors to cases: the cartesian product of the levels, the samples of the random
//! factors, and the seeds, each a pure function of the campaign seed and the case (so a case
//! gives the same bits alone, in any order, on any worker).

use std::path::PathBuf;

use super::file::{Campaign, Distribution, Factor, Overrides, Sampling};
use crate::VariablePath;
use mvms_files::digest::fnv1a;
use mvms_signal::noise::SampleStream;

/// The id of the first baseline case (the others are -1, -2, ...: [`Campaign::baseline_ids`]);
/// the grid's cases are 1..=n, a search's evaluations [`search_case_id`].
pub const BASELINE_ID: i64 = 0;

/// Where the ids of search `s`'s runs begin: (s + 1) 2^32, above every grid case's id (at most
/// [`super::file::MAX_CASES`]), each search with room for 2^32 runs.
const SEARCH_ID_BLOCK: i64 = 1 << 32;

/// The id of run `run` of search `s`: evaluation `k` of a search over `R` realisations runs
/// `k R` to `k R + R - 1` (k = 0 and 1: the bracket's ends).
pub fn search_case_id(search: usize, run: usize) -> i64 {
    SEARCH_ID_BLOCK * (search as i64 + 1) + run as i64
}

/// The search and run of a search case's id (the inverse of [`search_case_id`]).
pub fn search_of_id(id: i64) -> Option<(usize, usize)> {
    (id >= SEARCH_ID_BLOCK).then(|| ((id / SEARCH_ID_BLOCK - 1) as usize, (id % SEARCH_ID_BLOCK) as usize))
}

/// What a case is for: a baseline, a case of the grid (its factors' levels and samples), or a
/// run of a search. Stored and exchanged by its name ("baseline", "case", "search").
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize)]
pub enum CaseKind {
    #[serde(rename = "baseline")]
    Baseline,
    #[serde(rename = "case")]
    Grid,
    #[serde(rename = "search")]
    Search,
}

impl CaseKind {
    pub const ALL: [CaseKind; 3] = [CaseKind::Baseline, CaseKind::Grid, CaseKind::Search];

    pub fn name(self) -> &'static str {
        match self {
            CaseKind::Baseline => "baseline",
            CaseKind::Grid => "case",
            CaseKind::Search => "search",
        }
    }
}

impl std::str::FromStr for CaseKind {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        CaseKind::ALL.into_iter().find(|k| k.name() == text).ok_or_else(|| format!("\"{text}\" is no kind of case"))
    }
}

impl std::fmt::Display for CaseKind {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One run of the system.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub id: i64,
    pub kind: CaseKind,
    /// The factors' levels, for people: `controller.g=111.1, sample=3`.
    pub label: String,
    /// What the factors set, by column (`Component.variable`, or `Component.fmu` for a swap).
    pub columns: Vec<(String, String)>,
    /// Everything the case sets and swaps, the campaign's base first.
    pub overrides: Overrides,
    /// The id of the baseline case its relative metrics are taken against (none for a
    /// baseline case, or in a campaign without baselines).
    pub baseline: Option<i64>,
}

/// What the levels of some factors set, swap and show.
#[derive(Default)]
struct Level {
    values: Vec<(VariablePath, String)>,
    replacements: Vec<(String, PathBuf)>,
    columns: Vec<(String, String)>,
    label: Vec<String>,
}

/// Seed `level` of a seeds factor: a non-negative Integer.
pub fn derived_seed(campaign_seed: u64, factor: &str, level: usize) -> i32 {
    let stream = SampleStream::new((campaign_seed ^ fnv1a(factor.as_bytes())) as i64);
    (stream.uniform(level as i64) * f64::from(i32::MAX)) as i32
}

/// The value of a random factor in sample `sample` of `samples`.
pub fn random_value(
    campaign_seed: u64,
    factor: &str,
    distribution: Distribution,
    sampling: Sampling,
    sample: usize,
    samples: usize,
) -> f64 {
    let strata = match sampling {
        Sampling::MonteCarlo => Vec::new(),
        Sampling::LatinHypercube => latin_strata(campaign_seed, factor, samples),
    };
    random_value_in(campaign_seed, factor, distribution, &strata, sample)
}

fn stream_of(campaign_seed: u64, factor: &str) -> SampleStream {
    SampleStream::new((campaign_seed ^ fnv1a(factor.as_bytes()) ^ 0x5eed) as i64)
}

/// The stratum of each of the `samples` samples of a Latin-hypercube factor: each of the
/// `samples` strata of [0, 1) holds one sample, assigned by a Fisher-Yates permutation drawn
/// from the factor's stream after the samples' own offsets. Drawn once per campaign.
pub fn latin_strata(campaign_seed: u64, factor: &str, samples: usize) -> Vec<usize> {
    let stream = stream_of(campaign_seed, factor);
    let mut strata: Vec<usize> = (0..samples).collect();
    for j in (1..samples).rev() {
        let pick = (stream.uniform((samples + j) as i64) * (j + 1) as f64) as usize;
        strata.swap(j, pick.min(j));
    }
    strata
}

/// The value of a random factor in `sample`: Monte Carlo when `strata` is empty, else within
/// the sample's stratum of [`latin_strata`].
pub fn random_value_in(
    campaign_seed: u64,
    factor: &str,
    distribution: Distribution,
    strata: &[usize],
    sample: usize,
) -> f64 {
    let stream = stream_of(campaign_seed, factor);
    let u = if strata.is_empty() {
        stream.uniform(sample as i64)
    } else {
        (strata[sample] as f64 + stream.uniform(sample as i64)) / strata.len() as f64
    };
    quantile(distribution, u)
}

/// The inverse distribution function at u in [0, 1).
pub fn quantile(distribution: Distribution, u: f64) -> f64 {
    match distribution {
        Distribution::Uniform { low, high } => low + (high - low) * u,
        Distribution::Relative { nominal, percent } => nominal * (1.0 + percent / 100.0 * (2.0 * u - 1.0)),
        Distribution::Normal { mean, deviation } => {
            use statrs::distribution::{ContinuousCDF, Normal};
            // u = 0 would be minus infinity: the smallest u a 53-bit sample can be instead.
            let u = u.clamp(f64::EPSILON / 2.0, 1.0 - f64::EPSILON / 2.0);
            match Normal::new(mean, deviation) {
                Ok(normal) => normal.inverse_cdf(u),
                Err(_) => f64::NAN,
            }
        }
    }
}

/// Adds `values` and `replacements` over `base`: a later value of the same variable, or a later
/// swap of the same component, takes the place of the earlier one.
pub fn layered(base: &Overrides, values: &[(VariablePath, String)], replacements: &[(String, PathBuf)]) -> Overrides {
    let mut out = base.clone();
    for (target, value) in values {
        out.values.retain(|(t, _)| t != target);
        out.values.push((target.clone(), value.clone()));
    }
    for (component, fmu) in replacements {
        out.replacements.retain(|(c, _)| c != component);
        out.replacements.push((component.clone(), fmu.clone()));
    }
    out
}

fn file_name(path: &std::path::Path) -> String {
    path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

impl Factor {
    /// The columns the factor sets in each case: its parameters, the swapped component's
    /// `Component.fmu`, and a table's label column.
    pub fn columns(&self) -> Vec<String> {
        match self {
            Factor::Levels { name, parameters, labels, .. } => {
                labels.iter().map(|_| name.clone()).chain(parameters.iter().map(|p| p.to_string())).collect()
            }
            Factor::Swap { component, .. } => vec![format!("{component}.fmu")],
            Factor::Seeds { parameters, .. } => parameters.iter().map(|p| p.to_string()).collect(),
            Factor::Random { parameter, .. } => vec![parameter.to_string()],
        }
    }

    /// How many levels the factor contributes to the grid (a random factor varies with the
    /// sample instead: one).
    pub fn level_count(&self) -> usize {
        match self {
            Factor::Levels { levels, .. } => levels.len(),
            Factor::Swap { fmus, .. } => fmus.len(),
            Factor::Seeds { count, .. } => *count,
            Factor::Random { .. } => 1,
        }
    }
}

impl Campaign {
    /// How many grid cases the factors give.
    pub fn case_count(&self) -> usize {
        self.factors.iter().map(Factor::level_count).product::<usize>() * self.samples
    }

    /// The picks of grid case `id` (1-based): each factor's level, and the random sample.
    fn picks(&self, id: i64) -> Option<(Vec<usize>, usize)> {
        let count = self.case_count();
        if id < 1 || id as usize > count {
            return None;
        }
        let mut rest = id as usize - 1;
        // The random factors' sample varies fastest, then the last factor, and so on.
        let sample = rest % self.samples;
        rest /= self.samples;
        let mut picks = vec![0; self.factors.len()];
        for (k, factor) in self.factors.iter().enumerate().rev() {
            picks[k] = rest % factor.level_count();
            rest /= factor.level_count();
        }
        Some((picks, sample))
    }

    /// What level `pick` of factor `factor` (sample `sample` for a random one) sets, swaps and
    /// shows, added to `level`.
    fn add_level(&self, factor: &Factor, pick: usize, sample: usize, level: &mut Level) {
        match factor {
            Factor::Levels { name, parameters, levels, labels } => {
                if let Some(labels) = labels {
                    level.columns.push((name.clone(), labels[pick].clone()));
                    level.label.push(format!("{name}={}", labels[pick]));
                }
                for (parameter, value) in parameters.iter().zip(&levels[pick]) {
                    level.values.push((parameter.clone(), value.clone()));
                    level.columns.push((parameter.to_string(), value.clone()));
                    if labels.is_none() {
                        level.label.push(format!("{parameter}={value}"));
                    }
                }
            }
            Factor::Swap { component, fmus, .. } => {
                level.replacements.push((component.clone(), fmus[pick].clone()));
                level.columns.push((format!("{component}.fmu"), file_name(&fmus[pick])));
                level.label.push(format!("{component}={}", file_name(&fmus[pick])));
            }
            Factor::Seeds { name, parameters, .. } => {
                // Parameter j of level k takes sample k P + j of the factor's stream: one
                // parameter keeps the seeds it always had, and no two draws are shared.
                for (j, parameter) in parameters.iter().enumerate() {
                    let seed = derived_seed(self.seed, name, pick * parameters.len() + j).to_string();
                    level.values.push((parameter.clone(), seed.clone()));
                    level.columns.push((parameter.to_string(), seed.clone()));
                    level.label.push(format!("{parameter}={seed}"));
                }
            }
            Factor::Random { name, parameter, distribution } => {
                let strata = self.strata.get(name).map(Vec::as_slice).unwrap_or(&[]);
                let x = random_value_in(self.seed, name, *distribution, strata, sample);
                let text = format!("{x:?}");
                level.values.push((parameter.clone(), text.clone()));
                level.columns.push((parameter.to_string(), text.clone()));
                level.label.push(format!("{parameter}={text}"));
            }
        }
    }

    /// Grid case `id` (1-based), without building the others.
    pub fn case(&self, id: i64) -> Option<Case> {
        let (picks, sample) = self.picks(id)?;
        let mut level = Level::default();
        for (factor, &pick) in self.factors.iter().zip(&picks) {
            self.add_level(factor, pick, sample, &mut level);
        }
        if self.samples > 1 {
            level.label.push(format!("sample={sample}"));
        }
        let baseline = self.baseline_for(&picks);
        Some(Case {
            id,
            kind: CaseKind::Grid,
            label: level.label.join(", "),
            columns: level.columns,
            overrides: layered(&self.base, &level.values, &level.replacements),
            baseline,
        })
    }

    pub fn cases(&self) -> Vec<Case> {
        (1..=self.case_count() as i64).filter_map(|id| self.case(id)).collect()
    }

    /// How many baseline cases baseline `b` has: one per combination of its `per` factors'
    /// levels.
    fn baseline_combinations(&self, b: usize) -> usize {
        self.baselines[b].per.iter().map(|&k| self.factors[k].level_count()).product()
    }

    /// The id of baseline `b`'s case for the levels `picks` of every factor: 0, -1, -2, ... over
    /// the baselines in order, and within one over its `per` factors' levels (the last fastest).
    fn baseline_id(&self, b: usize, picks: &[usize]) -> i64 {
        let offset: usize = (0..b).map(|earlier| self.baseline_combinations(earlier)).sum();
        let combination = self.baselines[b].per.iter().fold(0, |at, &k| at * self.factors[k].level_count() + picks[k]);
        -((offset + combination) as i64)
    }

    /// The baseline case that the grid case of `picks` is compared with.
    fn baseline_for(&self, picks: &[usize]) -> Option<i64> {
        if self.baselines.is_empty() {
            return None;
        }
        let b = match &self.baseline_factor {
            Some((k, of_level)) => of_level[picks[*k]],
            None => 0,
        };
        Some(self.baseline_id(b, picks))
    }

    /// The id of the baseline that grid case `id` is compared with (none for a campaign
    /// without baselines).
    pub fn baseline_of(&self, id: i64) -> Option<i64> {
        let (picks, _) = self.picks(id)?;
        self.baseline_for(&picks)
    }

    /// Every baseline case's id, in order (0, -1, ...).
    pub fn baseline_ids(&self) -> Vec<i64> {
        let count: usize = (0..self.baselines.len()).map(|b| self.baseline_combinations(b)).sum();
        (0..count as i64).map(|k| -k).collect()
    }

    /// The baseline case of id `id` (0, -1, ...): its baseline's values over the campaign's
    /// base, and the levels of its `per` factors.
    pub fn baseline_case(&self, id: i64) -> Option<Case> {
        let mut rest = usize::try_from(-id).ok()?;
        let b = (0..self.baselines.len()).find(|&b| {
            let combinations = self.baseline_combinations(b);
            if rest < combinations {
                true
            } else {
                rest -= combinations;
                false
            }
        })?;
        let baseline = &self.baselines[b];
        let mut picks = vec![0; self.factors.len()];
        for &k in baseline.per.iter().rev() {
            picks[k] = rest % self.factors[k].level_count();
            rest /= self.factors[k].level_count();
        }
        let own = layered(&self.base, &baseline.overrides.values, &baseline.overrides.replacements);
        let mut level = Level::default();
        for &k in &baseline.per {
            self.add_level(&self.factors[k], picks[k], 0, &mut level);
        }
        let mut label = if self.baselines.len() > 1 || baseline.name != "baseline" {
            vec![format!("baseline {}", baseline.name)]
        } else {
            vec!["baseline".to_string()]
        };
        label.extend(level.label);
        Some(Case {
            id,
            kind: CaseKind::Baseline,
            label: label.join(", "),
            columns: level.columns,
            overrides: layered(&own, &level.values, &level.replacements),
            baseline: None,
        })
    }

    /// Every baseline case.
    pub fn baseline_cases(&self) -> Vec<Case> {
        self.baseline_ids().into_iter().filter_map(|id| self.baseline_case(id)).collect()
    }

    /// How many runs each evaluation of search `s` makes: one per realisation for a search
    /// over them, else one.
    pub fn runs_per_evaluation(&self, s: usize) -> usize {
        match (self.searches[s].fraction, self.realisations) {
            (Some(_), Some(k)) => self.factors[k].level_count(),
            _ => 1,
        }
    }

    /// Evaluation `k` of search `s`, with the parameter at `value`, in realisation `r` (a
    /// level of the realisations factor; 0 for a search that is not over them).
    pub fn search_case(&self, s: usize, k: usize, r: usize, value: f64) -> Case {
        let search = &self.searches[s];
        let text = format!("{value:?}");
        let base = layered(&self.base, &search.overrides.values, &search.overrides.replacements);
        let mut level = Level::default();
        // A search runs at the first level of each factor its baseline follows (`per`) and of
        // the realisations factor, or over realisations in realisation `r`, so that it is
        // compared with the open loop of the same level; a factor whose parameter the search
        // sets itself is left to the search.
        let mut picks = vec![0; self.factors.len()];
        let runs = self.runs_per_evaluation(s);
        let mut followed: Vec<usize> = search.baseline.map(|b| self.baselines[b].per.clone()).unwrap_or_default();
        followed.extend(self.realisations.filter(|f| !followed.contains(f)));
        for f in followed {
            let factor = &self.factors[f];
            let sets_it =
                factor.columns().iter().any(|c| search.overrides.values.iter().any(|(p, _)| p.to_string() == *c));
            let swaps_it = matches!(factor, Factor::Swap { component, .. }
                if search.overrides.replacements.iter().any(|(c, _)| c == component));
            if sets_it || swaps_it {
                continue;
            }
            let pick = if runs > 1 && Some(f) == self.realisations { r } else { 0 };
            self.add_level(factor, pick, 0, &mut level);
            picks[f] = pick;
        }
        let mut label = vec![format!("{} #{k}: {}={text}", search.name, search.parameter)];
        label.extend(level.label);
        let mut columns = vec![(search.parameter.to_string(), text.clone())];
        columns.extend(level.columns);
        let replacements = level.replacements;
        let mut values = level.values;
        values.push((search.parameter.clone(), text));
        Case {
            id: search_case_id(s, k * runs + r),
            kind: CaseKind::Search,
            label: label.join(", "),
            columns,
            overrides: layered(&base, &values, &replacements),
            baseline: search.baseline.map(|b| self.baseline_id(b, &picks)),
        }
    }

    /// The value the realisations factor gives its first level (the reference realisation:
    /// the default seed), as its column shows it.
    pub fn reference_realisation(&self) -> Option<(String, String)> {
        let factor = &self.factors[self.realisations?];
        let mut level = Level::default();
        self.add_level(factor, 0, 0, &mut level);
        level.columns.into_iter().next()
    }
}
