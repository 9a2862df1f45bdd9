//! A case's metrics from its recorded histories, and the requirements' verdicts.

use std::collections::BTreeMap;

use super::file::{Bound, Frequencies, Metric, MetricKind, Requirement};
use crate::{History, VariablePath};
use mvms_signal::estimate::tfestimate;

/// A transmissibility curve: frequency (Hz) and magnitude (dB).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Curve {
    pub frequency: Vec<f64>,
    pub magnitude_db: Vec<f64>,
}

/// How many spans of time an envelope has: enough for a page-wide plot to show every burst,
/// few enough that a campaign of a thousand cases keeps its envelopes in tens of megabytes.
pub const ENVELOPE_BINS: usize = 1000;

/// A signal's history shrunk for a plot: in each span, the least and the largest value, so
/// that no peak is lost as a decimated history would lose it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Envelope {
    /// The time of each span's first sample, s.
    pub time: Vec<f64>,
    pub low: Vec<f64>,
    pub high: Vec<f64>,
    /// The case's value of the metric's `limit` parameter, when the case sets it.
    pub limit: Option<f64>,
}

impl Envelope {
    /// The envelope of `values` sampled at `time`, in at most [`ENVELOPE_BINS`] spans of
    /// (nearly) equal counts of samples.
    pub fn of(time: &[f64], values: &[f64]) -> Envelope {
        let n = values.len().min(time.len());
        let bins = n.min(ENVELOPE_BINS);
        let mut envelope = Envelope { time: Vec::new(), low: Vec::new(), high: Vec::new(), limit: None };
        for b in 0..bins {
            let span = &values[b * n / bins..(b + 1) * n / bins];
            envelope.time.push(time[b * n / bins]);
            envelope.low.push(span.iter().copied().fold(f64::INFINITY, f64::min));
            envelope.high.push(span.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        }
        envelope
    }
}

/// What one metric gives before the baseline is taken off.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    pub raw: f64,
    pub curve: Option<Curve>,
    pub envelope: Option<Envelope>,
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Verdict {
    pub pass: bool,
    /// How far inside the limit the metric is (negative: how far outside), in its unit.
    pub margin: f64,
}

fn column<'a>(history: &'a History, path: &VariablePath) -> Result<&'a [f64], String> {
    history
        .names
        .iter()
        .position(|n| n == path)
        .map(|k| history.columns[k].as_slice())
        .ok_or_else(|| format!("{path} was not recorded"))
}

/// The samples from `from` to `to` (inclusive), s.
fn window(history: &History, from: Option<f64>, to: Option<f64>) -> std::ops::Range<usize> {
    let first = from.map_or(0, |t| history.time.partition_point(|&x| x < t - 1e-9 * t.abs().max(1.0)));
    let end = to.map_or(history.time.len(), |t| history.time.partition_point(|&x| x <= t + 1e-9 * t.abs().max(1.0)));
    first..end.max(first)
}

/// Measures `metric` on a history sampled at `sampling_frequency` Hz.
pub fn measure(metric: &Metric, history: &History, sampling_frequency: f64) -> Result<Measured, String> {
    let range = window(history, metric.from, metric.to);
    let samples = range.len();
    let fail = |reason: String| format!("metric {}: {reason}", metric.name);
    if samples == 0 {
        return Err(fail("its time window holds no recorded sample".into()));
    }
    let signal = |path: &VariablePath| column(history, path).map(|c| &c[range.clone()]).map_err(fail);
    let raw = match &metric.kind {
        MetricKind::Rms(path) => (signal(path)?.iter().map(|x| x * x).sum::<f64>() / samples as f64).sqrt(),
        MetricKind::MaxAbs(path) => signal(path)?.iter().fold(0.0, |m: f64, x| m.max(x.abs())),
        MetricKind::FractionTrue(path) => signal(path)?.iter().filter(|&&x| x != 0.0).count() as f64 / samples as f64,
        MetricKind::Transmissibility { input, output, segment, at } => {
            let estimate = tfestimate(signal(input)?, signal(output)?, sampling_frequency, *segment)
                .map_err(|e| fail(e.to_string()))?;
            let magnitude_db: Vec<f64> = estimate.response.iter().map(|h| 20.0 * h.norm().log10()).collect();
            let frequency = estimate.frequency;
            let value = match *at {
                Frequencies::At(f) => at_frequency(&frequency, &magnitude_db, f).map_err(fail)?,
                Frequencies::PeakIn(low, high) => frequency
                    .iter()
                    .zip(&magnitude_db)
                    .filter(|(&x, _)| low <= x && x <= high)
                    .map(|(_, &db)| db)
                    .reduce(f64::max)
                    .ok_or_else(|| fail(format!("no frequency of the estimate lies in [{low}, {high}] Hz")))?,
            };
            let curve = Some(Curve { frequency, magnitude_db });
            return finite(metric, value).map(|raw| Measured { raw, curve, envelope: None });
        }
    };
    let raw = if metric.decibels { 20.0 * raw.log10() } else { raw };
    let envelope = match &metric.kind {
        MetricKind::Rms(path) | MetricKind::MaxAbs(path) | MetricKind::FractionTrue(path) if metric.envelope => {
            Some(Envelope::of(&history.time[range.clone()], signal(path)?))
        }
        _ => None,
    };
    finite(metric, raw).map(|raw| Measured { raw, curve: None, envelope })
}

fn finite(metric: &Metric, value: f64) -> Result<f64, String> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("metric {} is {value} (an input without power, or a signal that is not finite)", metric.name))
    }
}

/// The magnitude at `f`, linear in dB between the two nearest frequencies of the estimate.
fn at_frequency(frequency: &[f64], magnitude_db: &[f64], f: f64) -> Result<f64, String> {
    let last = *frequency.last().ok_or("the estimate is empty")?;
    if f > last {
        return Err(format!("{f} Hz is above the estimate's last frequency {last} Hz"));
    }
    let above = frequency.partition_point(|&x| x < f);
    if above == 0 || frequency[above] == f {
        return Ok(magnitude_db[above]);
    }
    let (f0, f1) = (frequency[above - 1], frequency[above]);
    let w = (f - f0) / (f1 - f0);
    Ok(magnitude_db[above - 1] * (1.0 - w) + magnitude_db[above] * w)
}

/// A metric's value: measured, minus the baseline's measurement when relative, plus its offset.
pub fn value(metric: &Metric, raw: f64, baseline: &BTreeMap<String, f64>) -> Result<f64, String> {
    let reference = if metric.relative {
        *baseline.get(&metric.name).ok_or_else(|| format!("metric {} has no baseline value", metric.name))?
    } else {
        0.0
    };
    let value = raw - reference + metric.offset;
    if !value.is_finite() {
        return Err(format!(
            "metric {}: {raw} less the baseline's {reference} plus {} is not finite",
            metric.name, metric.offset
        ));
    }
    Ok(value)
}

/// The requirement's verdict on a case's metric values; `baseline_values`: the baseline case's.
pub fn judge(
    requirement: &Requirement,
    values: &BTreeMap<String, f64>,
    baseline_values: &BTreeMap<String, f64>,
) -> Result<Verdict, String> {
    let get = |map: &BTreeMap<String, f64>, whose: &str| {
        map.get(&requirement.metric)
            .copied()
            .ok_or_else(|| format!("requirement {}: {whose} has no value of {}", requirement.name, requirement.metric))
    };
    let value = get(values, "the case")?;
    let limit = requirement.limit + if requirement.relative { get(baseline_values, "the baseline")? } else { 0.0 };
    let margin = match requirement.bound {
        Bound::AtMost => limit - value,
        Bound::AtLeast => value - limit,
    };
    if !margin.is_finite() {
        return Err(format!("requirement {}: the margin of {value} against {limit} is not finite", requirement.name));
    }
    Ok(Verdict { pass: margin >= 0.0, margin })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn history(values: Vec<f64>) -> History {
        History {
            names: vec![VariablePath::parse("a.x").unwrap()],
            time: (0..values.len()).map(|k| k as f64 * 0.5).collect(),
            columns: vec![values],
        }
    }

    fn metric(kind: MetricKind, from: Option<f64>, to: Option<f64>) -> Metric {
        Metric {
            name: "m".into(),
            kind,
            from,
            to,
            decibels: false,
            relative: false,
            offset: 0.0,
            envelope: false,
            limit: None,
        }
    }

    #[test]
    fn rms_max_and_fraction_over_a_window_match_hand_sums() {
        let h = history(vec![3.0, -4.0, 0.0, 1.0, 0.0]);
        let x = VariablePath::parse("a.x").unwrap();
        // The whole run: sqrt((9 + 16 + 1) / 5).
        let rms = measure(&metric(MetricKind::Rms(x.clone()), None, None), &h, 2.0).unwrap().raw;
        assert_eq!(rms, (26.0f64 / 5.0).sqrt());
        // t in [0.5, 1.5]: -4, 0, 1.
        let max = measure(&metric(MetricKind::MaxAbs(x.clone()), Some(0.5), Some(1.5)), &h, 2.0).unwrap().raw;
        assert_eq!(max, 4.0);
        let fraction =
            measure(&metric(MetricKind::FractionTrue(x.clone()), Some(0.5), Some(1.5)), &h, 2.0).unwrap().raw;
        assert_eq!(fraction, 2.0 / 3.0);
        assert!(measure(&metric(MetricKind::Rms(x.clone()), Some(10.0), None), &h, 2.0).is_err());
        // In dB: 20 log10 of the same RMS; of an all-zero window, refused (minus infinity).
        let db = Metric { decibels: true, ..metric(MetricKind::Rms(x.clone()), None, None) };
        assert_eq!(measure(&db, &h, 2.0).unwrap().raw, 20.0 * (26.0f64 / 5.0).sqrt().log10());
        let silent = Metric { decibels: true, ..metric(MetricKind::Rms(x), Some(1.0), Some(1.0)) };
        assert!(measure(&silent, &h, 2.0).is_err());
    }

    #[test]
    fn an_envelope_keeps_every_extreme_of_each_span() {
        let time: Vec<f64> = (0..2500).map(|k| k as f64 * 0.01).collect();
        let values: Vec<f64> = (0..2500).map(|k| ((k * 7919) % 1000) as f64 - 500.0).collect();
        let envelope = Envelope::of(&time, &values);
        assert_eq!(envelope.time.len(), ENVELOPE_BINS);
        // The spans tile the history: the extremes over all spans are the history's.
        let most = envelope.high.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let least = envelope.low.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(
            (least, most),
            (
                values.iter().copied().fold(f64::INFINITY, f64::min),
                values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            )
        );
        for b in 0..ENVELOPE_BINS {
            let span = &values[b * 2500 / ENVELOPE_BINS..(b + 1) * 2500 / ENVELOPE_BINS];
            assert!(span.iter().all(|&v| envelope.low[b] <= v && v <= envelope.high[b]));
            assert!(span.contains(&envelope.low[b]) && span.contains(&envelope.high[b]));
        }
        // Fewer samples than spans: one span a sample.
        let short = Envelope::of(&time[..3], &values[..3]);
        assert_eq!((short.low, short.high), (values[..3].to_vec(), values[..3].to_vec()));
    }

    #[test]
    fn interpolation_in_db_between_bins() {
        let f = [0.0, 1.0, 2.0];
        let db = [0.0, 10.0, -10.0];
        assert_eq!(at_frequency(&f, &db, 1.5).unwrap(), 0.0);
        assert_eq!(at_frequency(&f, &db, 1.0).unwrap(), 10.0);
        assert!(at_frequency(&f, &db, 2.5).is_err());
    }

    #[test]
    fn verdicts_and_margins_relative_to_the_baseline() {
        let requirement =
            Requirement { name: "r".into(), metric: "m".into(), bound: Bound::AtMost, limit: -20.0, relative: true };
        let baseline = BTreeMap::from([("m".to_string(), 30.0)]);
        let case = BTreeMap::from([("m".to_string(), 12.0)]);
        // The limit is 30 - 20 = 10 dB; 12 dB is 2 dB above it.
        assert_eq!(judge(&requirement, &case, &baseline).unwrap(), Verdict { pass: false, margin: -2.0 });
        let at_least = Requirement { bound: Bound::AtLeast, relative: false, limit: 5.0, ..requirement };
        assert_eq!(judge(&at_least, &case, &baseline).unwrap(), Verdict { pass: true, margin: 7.0 });
    }
}
