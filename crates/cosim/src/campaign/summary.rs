//! Summaries over realisations (docs/campaigns.md, "Realisations"): the cases that differ only
//! in the realisations factor (noise seeds, say) are one design point, and each metric of a
//! design point is given as its mean and sample standard deviation over the realisations,
//! beside its value in the reference realisation (the factor's first level: the default seed).
//!
//! What this needs to know of the campaign file (its factors' columns, which of them holds the
//! realisations, what each metric measures) is kept in the store beside the file's text, as a
//! [`Layout`], so that `export` and `report` need the database alone.

use std::collections::BTreeMap;

use super::file::{Campaign, Factor, Frequencies, MetricKind};
use super::store::{Store, StoredCase};
use super::CampaignError;

/// The key of the layout in the store's campaign table.
pub const LAYOUT_KEY: &str = "layout";

#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Layout {
    pub factors: Vec<FactorLayout>,
    pub realisations: Option<RealisationsLayout>,
    pub metrics: Vec<MetricLayout>,
    /// The scenarios the report draws one by one (level labels).
    pub scenarios: Vec<String>,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FactorLayout {
    pub name: String,
    /// The columns it sets (its label column first, when it has labels).
    pub columns: Vec<String>,
    /// Its label column (a scenario table's), which names a level rather than setting a value.
    pub label: Option<String>,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RealisationsLayout {
    pub factor: String,
    pub column: String,
    /// The first level's value in `column`: the reference realisation.
    pub reference: String,
    pub count: usize,
    /// The factor's other columns (a seeds factor of several parameters: the six components
    /// of the IUT wrench): they change with `column`, so they are no part of a design point.
    /// Absent in a store written before they were kept.
    #[serde(default)]
    pub others: Vec<String>,
}

impl RealisationsLayout {
    /// Whether the realisations factor sets `name`.
    pub fn sets(&self, name: &str) -> bool {
        self.column == name || self.others.iter().any(|other| other == name)
    }
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MetricLayout {
    pub name: String,
    /// A transmissibility's input and output.
    pub transmissibility: Option<(String, String)>,
    /// The frequencies it is read at (one, or a band's two ends), Hz.
    pub frequencies: Vec<f64>,
    pub relative: bool,
    pub offset: f64,
    /// The signal whose envelope it keeps.
    pub envelope: Option<String>,
    /// The parameter whose value is that signal's limit.
    pub limit: Option<String>,
}

impl Layout {
    pub fn of(campaign: &Campaign) -> Layout {
        let factors = campaign
            .factors
            .iter()
            .map(|f| FactorLayout {
                name: f.name().to_string(),
                columns: f.columns(),
                label: matches!(f, Factor::Levels { labels: Some(_), .. }).then(|| f.name().to_string()),
            })
            .collect();
        let realisations = campaign.realisations.and_then(|k| {
            let (column, reference) = campaign.reference_realisation()?;
            let factor = &campaign.factors[k];
            let others = factor.columns().into_iter().filter(|other| *other != column).collect();
            Some(RealisationsLayout {
                factor: factor.name().to_string(),
                column,
                reference,
                count: factor.level_count(),
                others,
            })
        });
        let metrics = campaign
            .metrics
            .iter()
            .map(|m| {
                let (transmissibility, frequencies, signal) = match &m.kind {
                    MetricKind::Transmissibility { input, output, at, .. } => (
                        Some((input.to_string(), output.to_string())),
                        match *at {
                            Frequencies::At(f) => vec![f],
                            Frequencies::PeakIn(low, high) => vec![low, high],
                        },
                        None,
                    ),
                    MetricKind::Rms(p) | MetricKind::MaxAbs(p) | MetricKind::FractionTrue(p) => {
                        (None, Vec::new(), Some(p.to_string()))
                    }
                };
                MetricLayout {
                    name: m.name.clone(),
                    transmissibility,
                    frequencies,
                    relative: m.relative,
                    offset: m.offset,
                    envelope: signal.filter(|_| m.envelope),
                    limit: m.limit.as_ref().map(|p| p.to_string()),
                }
            })
            .collect();
        Layout { factors, realisations, metrics, scenarios: campaign.report_scenarios.clone() }
    }

    /// The layout a store keeps (an empty one for a store written without it).
    pub fn from_store(store: &Store) -> Result<Layout, CampaignError> {
        match store.campaign_value(LAYOUT_KEY)? {
            None => Ok(Layout::default()),
            Some(text) => serde_json::from_str(&text).map_err(|e| CampaignError::Store {
                path: store.path().to_path_buf(),
                reason: format!("its campaign layout is not readable: {e}"),
            }),
        }
    }

    pub fn to_json(&self) -> String {
        // A structure of strings, numbers and lists: serialising it cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// A metric over the realisations of one design point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Realisations with a value.
    pub count: usize,
    pub mean: f64,
    /// The sample standard deviation (n - 1 in the denominator); none for fewer than two.
    pub deviation: Option<f64>,
    /// The value in the reference realisation, when it is among them.
    pub reference: Option<f64>,
}

impl Spread {
    /// The spread of `values`, the reference realisation's at `reference` (an index).
    pub fn of(values: &[f64], reference: Option<usize>) -> Option<Spread> {
        let n = values.len();
        if n == 0 {
            return None;
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let deviation = (n > 1).then(|| {
            let sum: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
            (sum / (n - 1) as f64).sqrt()
        });
        Some(Spread { count: n, mean, deviation, reference: reference.and_then(|k| values.get(k).copied()) })
    }
}

/// The cases of one design: every realisation of it.
#[derive(Debug, Clone)]
pub struct DesignPoint<'a> {
    /// baseline, case or search.
    pub kind: super::expand::CaseKind,
    /// The cases' label without the realisation.
    pub label: String,
    /// The factor values, without the realisations' column.
    pub columns: Vec<(String, String)>,
    /// Its cases, in the order of their ids.
    pub cases: Vec<&'a StoredCase>,
    /// The reference realisation's case, when it is among them.
    pub reference: Option<&'a StoredCase>,
    pub metrics: BTreeMap<String, Spread>,
    /// Per requirement: how many realisations pass, of how many judged.
    pub verdicts: BTreeMap<String, (usize, usize)>,
}

impl DesignPoint<'_> {
    pub fn failed(&self) -> usize {
        self.cases.iter().filter(|c| !c.done).count()
    }

    pub fn value_of(&self, column: &str) -> Option<&str> {
        self.columns.iter().find(|(n, _)| n == column).map(|(_, v)| v.as_str())
    }
}

/// The cases grouped into design points, in the order their first cases come.
pub fn design_points<'a>(cases: &'a [StoredCase], layout: &Layout) -> Vec<DesignPoint<'a>> {
    let realisation = layout.realisations.as_ref();
    let mut points: Vec<DesignPoint<'a>> = Vec::new();
    // (kind, label or id, columns) -> the point's index.
    type Key = (super::expand::CaseKind, String, Vec<(String, String)>);
    let mut index: std::collections::HashMap<Key, usize> = Default::default();
    for case in cases {
        let is_realisation = |name: &String| realisation.is_some_and(|r| r.sets(name));
        let own = realisation
            .and_then(|r| case.columns.iter().find(|(name, _)| *name == r.column))
            .map(|(_, value)| value.clone());
        let columns: Vec<(String, String)> =
            case.columns.iter().filter(|(name, _)| !is_realisation(name)).cloned().collect();
        let label = if own.is_some() {
            // The label less the realisation's pieces, each `column=value` as expand.rs writes it.
            let pieces: Vec<String> = case
                .columns
                .iter()
                .filter(|(name, _)| is_realisation(name))
                .map(|(name, value)| format!("{name}={value}"))
                .collect();
            case.label.split(", ").filter(|p| !pieces.iter().any(|piece| piece == p)).collect::<Vec<_>>().join(", ")
        } else {
            case.label.clone()
        };
        // Without a realisation, a case is its own design point.
        let key = (case.kind, if own.is_some() { label.clone() } else { case.id.to_string() }, columns.clone());
        let at = *index.entry(key).or_insert_with(|| {
            points.push(DesignPoint {
                kind: case.kind,
                label,
                columns,
                cases: Vec::new(),
                reference: None,
                metrics: BTreeMap::new(),
                verdicts: BTreeMap::new(),
            });
            points.len() - 1
        });
        let point = &mut points[at];
        if own.is_none() || realisation.zip(own.as_ref()).is_some_and(|(r, v)| &r.reference == v) {
            point.reference = Some(case);
        }
        point.cases.push(case);
    }
    for point in &mut points {
        let done: Vec<&StoredCase> = point.cases.iter().copied().filter(|c| c.done).collect();
        let mut names: Vec<&String> =
            done.iter().filter_map(|c| c.results.as_ref()).flat_map(|r| r.metrics.keys()).collect();
        names.sort_unstable();
        names.dedup();
        for name in names {
            let mut values = Vec::new();
            let mut reference = None;
            for case in &done {
                if let Some((_, v)) = case.results.as_ref().and_then(|r| r.metrics.get(name)) {
                    if point.reference.is_some_and(|r| r.id == case.id) {
                        reference = Some(values.len());
                    }
                    values.push(*v);
                }
            }
            if let Some(spread) = Spread::of(&values, reference) {
                point.metrics.insert(name.clone(), spread);
            }
        }
        for case in &done {
            for (name, verdict) in case.results.iter().flat_map(|r| r.verdicts.iter()) {
                let entry = point.verdicts.entry(name.clone()).or_default();
                entry.0 += usize::from(verdict.pass);
                entry.1 += 1;
            }
        }
    }
    points
}

/// The design points as one table, one row each: kind, scenario (the label without the
/// realisation), its factor values, realisations run and failed, and per metric its mean,
/// standard deviation and reference realisation's value (`a1_first.mean`, `a1_first.std`,
/// `a1_first.reference`), per requirement the realisations that pass (`r.passes`).
pub fn statistics_table(points: &[DesignPoint]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut columns: Vec<&str> = Vec::new();
    let mut metrics: Vec<&str> = Vec::new();
    let mut requirements: Vec<&str> = Vec::new();
    for point in points {
        for (name, _) in &point.columns {
            if !columns.contains(&name.as_str()) {
                columns.push(name);
            }
        }
        metrics.extend(point.metrics.keys().map(String::as_str));
        requirements.extend(point.verdicts.keys().map(String::as_str));
    }
    metrics.sort_unstable();
    metrics.dedup();
    requirements.sort_unstable();
    requirements.dedup();
    let mut header: Vec<String> = ["kind", "scenario"].map(String::from).to_vec();
    header.extend(columns.iter().map(|c| c.to_string()));
    header.extend(["realisations", "failed"].map(String::from));
    for m in &metrics {
        header.extend([format!("{m}.mean"), format!("{m}.std"), format!("{m}.reference")]);
    }
    header.extend(requirements.iter().map(|r| format!("{r}.passes")));
    let number = |x: Option<f64>| x.map(|x| format!("{x:?}")).unwrap_or_default();
    let rows = points
        .iter()
        .map(|point| {
            let mut row = vec![point.kind.name().to_string(), point.label.clone()];
            row.extend(columns.iter().map(|c| point.value_of(c).unwrap_or_default().to_string()));
            row.extend([point.cases.len().to_string(), point.failed().to_string()]);
            for m in &metrics {
                let spread = point.metrics.get(*m);
                row.push(number(spread.map(|s| s.mean)));
                row.push(number(spread.and_then(|s| s.deviation)));
                row.push(number(spread.and_then(|s| s.reference)));
            }
            row.extend(
                requirements
                    .iter()
                    .map(|r| point.verdicts.get(*r).map(|(p, n)| format!("{p} of {n}")).unwrap_or_default()),
            );
            row
        })
        .collect();
    (header, rows)
}

/// `mean ± std (reference)` with two decimals, as `run` prints and the report shows a metric.
pub fn spread_text(spread: &Spread) -> String {
    match (spread.deviation, spread.reference) {
        (Some(d), Some(r)) => format!("{:.2} ± {d:.2} ({r:.2})", spread.mean),
        (Some(d), None) => format!("{:.2} ± {d:.2}", spread.mean),
        (None, _) => format!("{:.2}", spread.mean),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::store::CaseResults;

    fn case(id: i64, seed: &str, value: f64) -> StoredCase {
        let mut results = CaseResults::default();
        results.metrics.insert("m".into(), (value, value));
        StoredCase {
            id,
            kind: crate::campaign::expand::CaseKind::Grid,
            label: format!("g=1, ground.seed={seed}"),
            done: true,
            message: None,
            wall_seconds: 0.0,
            columns: vec![("g".into(), "1".into()), ("ground.seed".into(), seed.into())],
            results: Some(results),
            baseline: None,
        }
    }

    #[test]
    fn realisations_of_one_design_are_one_point_with_the_sample_deviation() {
        let layout = Layout {
            realisations: Some(RealisationsLayout {
                factor: "seed".into(),
                column: "ground.seed".into(),
                reference: "7".into(),
                count: 3,
                others: Vec::new(),
            }),
            ..Layout::default()
        };
        let cases = [case(1, "5", 1.0), case(2, "7", 2.0), case(3, "9", 6.0)];
        let points = design_points(&cases, &layout);
        assert_eq!(points.len(), 1);
        assert_eq!(points[0].label, "g=1");
        assert_eq!(points[0].columns, vec![("g".to_string(), "1".to_string())]);
        let spread = points[0].metrics["m"];
        // Mean 3; squared deviations 4 + 1 + 9 = 14 over n - 1 = 2.
        assert_eq!((spread.count, spread.mean, spread.reference), (3, 3.0, Some(2.0)));
        assert_eq!(spread.deviation, Some(7.0f64.sqrt()));
        // Without a realisations factor, each case is its own point.
        assert_eq!(design_points(&cases, &Layout::default()).len(), 3);
    }

    #[test]
    fn a_realisations_factor_of_several_columns_leaves_none_of_them_in_a_design_point() {
        // Two seeds a realisation (a seeds factor of two parameters), at two gains.
        let case = |id: i64, g: &str, seeds: [&str; 2], value: f64| {
            let mut c = case(id, seeds[0], value);
            c.label = format!("g={g}, a.seed={}, b.seed={}", seeds[0], seeds[1]);
            c.columns =
                vec![("g".into(), g.into()), ("a.seed".into(), seeds[0].into()), ("b.seed".into(), seeds[1].into())];
            c
        };
        let cases = [
            case(1, "1", ["5", "6"], 1.0),
            case(2, "1", ["7", "8"], 3.0),
            case(3, "2", ["5", "6"], 10.0),
            case(4, "2", ["7", "8"], 20.0),
        ];
        let layout = Layout {
            realisations: Some(RealisationsLayout {
                factor: "noise".into(),
                column: "a.seed".into(),
                reference: "5".into(),
                count: 2,
                others: vec!["b.seed".into()],
            }),
            ..Layout::default()
        };
        let points = design_points(&cases, &layout);
        let labels: Vec<&str> = points.iter().map(|p| p.label.as_str()).collect();
        assert_eq!(labels, ["g=1", "g=2"]);
        assert_eq!(points[1].columns, vec![("g".to_string(), "2".to_string())]);
        let spread = points[1].metrics["m"];
        assert_eq!((spread.count, spread.mean, spread.reference), (2, 15.0, Some(10.0)));
        // A layout from before `others` was kept reads with none.
        let old: RealisationsLayout =
            serde_json::from_str(r#"{"factor": "seed", "column": "a.seed", "reference": "5", "count": 2}"#).unwrap();
        assert!(old.others.is_empty() && old.sets("a.seed") && !old.sets("b.seed"));
    }
}
