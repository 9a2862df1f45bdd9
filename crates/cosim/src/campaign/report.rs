//! `mvms campaign report DIR`: a static HTML page (DIR/report/index.html) with SVG plots drawn
//! by `plotters`, built from the results database alone (docs/campaigns.md, "The report").
//!
//! The page holds the requirements' verdicts, the searches, the design points' table (each
//! metric's mean and spread over the realisations, and the reference realisation's value),
//! each selected scenario as the study draws a design (open and closed loop against the target,
//! the force against its limits), and a section per sweep: a factor's levels, or a column of a
//! scenario table over the rows in which it alone varies, with its table, its metrics against
//! the level, and its transmissibility curves, never more than [`MOST_CURVES`] to a plot.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::expand::CaseKind;
use super::store::{table_of, SearchRecord, Store, StoredCase};
use super::summary::{design_points, spread_text, DesignPoint, Layout, Spread};
use super::CampaignError;

/// The cases of one column's levels, all other factors (and realisations) pooled at each.
struct Sweep<'a> {
    /// `skyhook.g`, or for a column of a scenario table `skyhook.g (plant.damping = 2, ...)`.
    title: String,
    column: String,
    /// Every level is a number.
    numeric: bool,
    /// The levels in the order the cases first reach them, each with its cases.
    levels: Vec<(String, Vec<&'a StoredCase>)>,
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A name usable in a file name.
fn slug(text: &str) -> String {
    text.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' }).collect()
}

fn number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x:.4}").trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{x:.4e}")
    }
}

fn sweep_of<'a>(title: String, column: &str, cases: impl Iterator<Item = &'a StoredCase>) -> Sweep<'a> {
    let mut levels: Vec<(String, Vec<&StoredCase>)> = Vec::new();
    for case in cases {
        let Some(value) = level_of(case, column) else { continue };
        match levels.iter_mut().find(|(l, _)| l == value) {
            Some((_, at)) => at.push(case),
            None => levels.push((value.to_string(), vec![case])),
        }
    }
    let numeric = levels.iter().all(|(l, _)| l.parse::<f64>().is_ok_and(f64::is_finite));
    Sweep { title, column: column.to_string(), numeric, levels }
}

/// The sweeps of the grid: each factor of one column over its levels (the other factors
/// pooled), and each column of a factor of several (a scenario table) over each group of its
/// levels in which the factor's other columns are fixed. The realisations factor is no sweep:
/// its spread is in every table.
fn sweeps<'a>(grid: &[&'a StoredCase], layout: &Layout) -> Vec<Sweep<'a>> {
    let is_realisation = |column: &str| layout.realisations.as_ref().is_some_and(|r| r.sets(column));
    let mut factors: Vec<(Vec<String>, Option<String>)> =
        layout.factors.iter().map(|f| (f.columns.clone(), f.label.clone())).collect();
    if factors.is_empty() {
        // A store without a layout: every column a factor of its own.
        let mut columns: Vec<String> = Vec::new();
        for case in grid {
            for (name, _) in &case.columns {
                if !columns.contains(name) {
                    columns.push(name.clone());
                }
            }
        }
        factors = columns.into_iter().map(|c| (vec![c], None)).collect();
    }
    let mut out = Vec::new();
    for (columns, label) in &factors {
        let values: Vec<&String> =
            columns.iter().filter(|c| !is_realisation(c) && Some(*c) != label.as_ref()).collect();
        if values.is_empty() || columns.iter().any(|c| is_realisation(c)) {
            continue;
        }
        if let [column] = values[..] {
            out.push(sweep_of(column.clone(), column, grid.iter().copied()));
            continue;
        }
        // The factor's distinct rows of values, in order.
        let mut rows: Vec<Vec<&str>> = Vec::new();
        for case in grid {
            let row: Vec<&str> = values.iter().map(|c| level_of(case, c).unwrap_or_default()).collect();
            if !rows.contains(&row) {
                rows.push(row);
            }
        }
        for (k, column) in values.iter().enumerate() {
            let mut groups: Vec<Vec<&str>> = Vec::new();
            for row in &rows {
                let others: Vec<&str> = row.iter().enumerate().filter(|(j, _)| *j != k).map(|(_, v)| *v).collect();
                if !groups.contains(&others) {
                    groups.push(others);
                }
            }
            for others in groups {
                let fixed: Vec<(&String, &str)> = values
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != k)
                    .map(|(_, c)| *c)
                    .zip(others.iter().copied())
                    .collect();
                let members =
                    grid.iter().copied().filter(|case| fixed.iter().all(|(c, v)| level_of(case, c) == Some(*v)));
                let description: Vec<String> = fixed.iter().map(|(c, v)| format!("{c} = {v}")).collect();
                let sweep = sweep_of(format!("{column} ({})", description.join(", ")), column, members);
                if sweep.levels.len() > 1 {
                    out.push(sweep);
                }
            }
        }
    }
    out.retain(|s| s.levels.len() > 1);
    out
}

fn level_of<'a>(case: &'a StoredCase, factor: &str) -> Option<&'a str> {
    case.columns.iter().find(|(n, _)| n == factor).map(|(_, v)| v.as_str())
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// The largest magnitude an axis reaches: beyond it, an axis's width (and the arithmetic of
/// its ticks) would overflow, and a plot of such numbers says nothing more.
const AXIS_LIMIT: f64 = 1e300;

/// The range of the finite `values`, widened a little (and made non-empty) for an axis, within
/// +-[`AXIS_LIMIT`] so that its width is a finite number whatever the store holds.
fn axis(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (low, high) = values
        .filter(|v| v.is_finite())
        .map(|v| v.clamp(-AXIS_LIMIT, AXIS_LIMIT))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    if !low.is_finite() {
        return 0.0..1.0;
    }
    let pad = if high > low { 0.05 * (high - low) } else { 0.5 * low.abs().max(1.0) };
    (low - pad)..(high + pad)
}

/// A point that can be drawn: both coordinates finite, within the axes' limit.
fn drawable((x, y): (f64, f64)) -> bool {
    x.is_finite() && y.is_finite() && x.abs() <= AXIS_LIMIT && y.abs() <= AXIS_LIMIT
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), CampaignError> {
    mvms_files::write_atomically(path, bytes)
        .map_err(|e| CampaignError::Output { path: path.to_path_buf(), reason: e.to_string() })
}

fn plot_error<E: std::error::Error>(path: &Path) -> impl Fn(E) -> CampaignError + '_ {
    move |e| CampaignError::Output { path: path.to_path_buf(), reason: format!("cannot draw the plot: {e}") }
}

/// A metric of every case against a numeric sweep's levels, with the mean per level.
fn metric_plot(path: &Path, sweep: &Sweep, metric: &str) -> Result<(), CampaignError> {
    let mut points = Vec::new();
    let mut means: Vec<(f64, f64)> = Vec::new();
    for (level, cases) in &sweep.levels {
        let Ok(x) = level.parse::<f64>() else { continue };
        let ys: Vec<f64> = cases
            .iter()
            .filter_map(|c| c.results.as_ref()?.metrics.get(metric).map(|v| v.1))
            .filter(|y| drawable((x, *y)))
            .collect();
        points.extend(ys.iter().map(|&y| (x, y)));
        if let Some(m) = mean(&ys) {
            means.push((x, m));
        }
    }
    means.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut svg = String::new();
    {
        let fail = plot_error(path);
        let root = SVGBackend::with_string(&mut svg, (640, 400)).into_drawing_area();
        root.fill(&WHITE).map_err(&fail)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{metric} against {}", sweep.title), ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(axis(points.iter().map(|p| p.0)), axis(points.iter().map(|p| p.1)))
            .map_err(&fail)?;
        chart.configure_mesh().x_desc(sweep.column.as_str()).y_desc(metric).draw().map_err(&fail)?;
        chart
            .draw_series(points.iter().map(|&p| Circle::new(p, 3, BLUE.mix(0.6).filled())))
            .map_err(&fail)?
            .label("cases")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, BLUE.filled()));
        chart
            .draw_series(LineSeries::new(means, RED.stroke_width(2)))
            .map_err(&fail)?
            .label("mean per level")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
        chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(&fail)?;
        root.present().map_err(&fail)?;
    }
    write(path, svg.as_bytes())
}

/// The most curves one plot draws: beyond a dozen, lines cannot be told apart, so a factor of
/// more levels is drawn as several plots of at most this many (small multiples).
pub const MOST_CURVES: usize = 12;

/// The mean in dB of the curves of `metric` over `cases` (those whose frequencies agree with
/// the first's), positive frequencies only.
fn mean_curve(cases: &[&StoredCase], metric: &str) -> Option<Vec<(f64, f64)>> {
    let curves: Vec<_> = cases.iter().filter_map(|c| c.results.as_ref()?.curves.get(metric)).collect();
    let first = curves.first()?;
    let same: Vec<_> = curves.iter().filter(|c| c.frequency == first.frequency).collect();
    let line = first
        .frequency
        .iter()
        .enumerate()
        .filter(|(_, &f)| f > 0.0)
        .map(|(k, &f)| (f, same.iter().map(|c| c.magnitude_db[k]).sum::<f64>() / same.len() as f64))
        .filter(|&point| drawable(point))
        .collect();
    Some(line)
}

/// A line of a plot: its legend, points, colour and whether it is a reference line (a target,
/// a limit, a marked frequency), drawn thin.
struct Line {
    legend: String,
    points: Vec<(f64, f64)>,
    colour: RGBAColor,
    reference: bool,
}

/// Lines on a logarithmic frequency axis, in dB; false when there is nothing to draw.
fn frequency_plot(path: &Path, title: &str, lines: &[Line]) -> Result<bool, CampaignError> {
    let all = || lines.iter().flat_map(|l| l.points.iter());
    let (f_low, f_high) = all().fold((f64::INFINITY, 0.0f64), |(l, h), p| (l.min(p.0), h.max(p.0)));
    if !(f_low.is_finite() && f_low > 0.0) {
        return Ok(false);
    }
    // A logarithmic axis of one frequency would have no width: a decade around it.
    let (f_low, f_high) = if f_high > f_low { (f_low, f_high) } else { (f_low / 10.0, f_low * 10.0) };
    let mut svg = String::new();
    {
        let fail = plot_error(path);
        let root = SVGBackend::with_string(&mut svg, (720, 440)).into_drawing_area();
        root.fill(&WHITE).map_err(&fail)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((f_low..f_high).log_scale(), axis(all().map(|p| p.1)))
            .map_err(&fail)?;
        chart.configure_mesh().x_desc("frequency [Hz]").y_desc("magnitude [dB]").draw().map_err(&fail)?;
        draw_lines(&mut chart, lines, &fail)?;
        root.present().map_err(&fail)?;
    }
    write(path, svg.as_bytes())?;
    Ok(true)
}

fn draw_lines<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    lines: &[Line],
    fail: &dyn Fn(DrawingAreaErrorKind<std::io::Error>) -> CampaignError,
) -> Result<(), CampaignError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for line in lines {
        // A reference line (a target, a limit, a marked frequency) thin, a curve thick: each
        // one polyline, so that what a plot draws can be counted.
        let style = line.colour.stroke_width(if line.reference { 1 } else { 2 });
        chart
            .draw_series(LineSeries::new(line.points.iter().copied(), style))
            .map_err(fail)?
            .label(line.legend.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(fail)?;
    Ok(())
}

/// The transmissibility curves of a metric, one line per level of a sweep (the mean in dB of
/// the cases at that level), at most [`MOST_CURVES`] to a plot: returns the plots written.
fn curve_plots(folder: &Path, stem: &str, sweep: &Sweep, metric: &str) -> Result<Vec<PathBuf>, CampaignError> {
    let lines: Vec<Line> = sweep
        .levels
        .iter()
        .filter_map(|(level, cases)| Some((format!("{} = {level}", sweep.column), mean_curve(cases, metric)?)))
        .enumerate()
        .map(|(k, (legend, points))| Line { legend, points, colour: Palette99::pick(k).to_rgba(), reference: false })
        .collect();
    let parts = lines.len().div_ceil(MOST_CURVES);
    let mut written = Vec::new();
    for (part, chunk) in lines.chunks(MOST_CURVES).enumerate() {
        let (file, title) = if parts > 1 {
            let n = part + 1;
            (format!("{stem}-{n}.svg"), format!("{metric}: transmissibility by {} ({n} of {parts})", sweep.title))
        } else {
            (format!("{stem}.svg"), format!("{metric}: transmissibility by {}", sweep.title))
        };
        let path = folder.join(file);
        if frequency_plot(&path, &title, chunk)? {
            written.push(path);
        }
    }
    Ok(written)
}

fn table(html: &mut String, header: &[String], rows: &[Vec<String>]) {
    html.push_str("<table>\n<thead><tr>");
    for h in header {
        let _ = write!(html, "<th>{}</th>", escape(h));
    }
    html.push_str("</tr></thead>\n<tbody>\n");
    for row in rows {
        html.push_str("<tr>");
        for cell in row {
            let class = match cell.as_str() {
                "false" | "failed" => " class=\"fail\"",
                "true" | "done" => " class=\"pass\"",
                _ => "",
            };
            let _ = write!(html, "<td{class}>{}</td>", escape(cell));
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</tbody>\n</table>\n");
}

/// A search's result in one sentence, as `run` prints it: the boundary, and for a search over
/// realisations how many passed at each end of the final bracket, with each fraction's
/// sampling error.
pub fn search_text(search: &SearchRecord) -> String {
    match (&search.outcome, &search.over) {
        (Ok((boundary, failing)), None) => format!(
            "search {}: {} = {boundary} passes, {failing} fails ({} runs)",
            search.name, search.parameter, search.evaluations
        ),
        (Ok((boundary, failing)), Some(over)) => {
            let n = over.realisations;
            let share = |count: usize| {
                format!(
                    "{count} of {n} realisations ({:.0} % ± {:.0} %)",
                    100.0 * count as f64 / n as f64,
                    100.0 * super::store::OverRealisations::standard_error(count, n)
                )
            };
            format!(
                "search {}: {} = {boundary} passes in {}, {failing} in {}; a value passes in at least {:.0} % of them ({} runs)",
                search.name,
                search.parameter,
                share(over.passing_count),
                share(over.failing_count),
                100.0 * over.fraction,
                search.evaluations
            )
        }
        (Err(message), _) => format!("search {} failed: {message}", search.name),
    }
}

fn searches_table(html: &mut String, searches: &[SearchRecord]) {
    if searches.is_empty() {
        return;
    }
    html.push_str("<h2>Searches</h2>\n");
    let rows: Vec<Vec<String>> = searches
        .iter()
        .map(|s| {
            let (status, boundary, failing) = match &s.outcome {
                Ok((boundary, failing)) => ("done", number(*boundary), number(*failing)),
                Err(_) => ("failed", String::new(), String::new()),
            };
            let counts = s
                .over
                .map(|o| {
                    (
                        format!("{} of {}", o.passing_count, o.realisations),
                        format!("{} of {}", o.failing_count, o.realisations),
                    )
                })
                .unwrap_or_default();
            vec![
                s.name.clone(),
                s.parameter.clone(),
                status.into(),
                boundary,
                counts.0,
                failing,
                counts.1,
                s.evaluations.to_string(),
                search_text(s),
            ]
        })
        .collect();
    let header = [
        "search",
        "parameter",
        "status",
        "boundary (passes)",
        "passing there",
        "failing end",
        "passing there",
        "runs",
        "result",
    ];
    table(html, &header.map(String::from), &rows);
    if searches.iter().any(|s| s.over.is_some()) {
        html.push_str(
            "<p>A search over realisations runs every realisation at each value; a value passes when the requirement \
             passes in at least the fraction asked. Each count's sampling error is the binomial standard error \
             sqrt(p (1 - p) / n).</p>\n",
        );
    }
}

/// The design points of the grid: each metric's spread over the realisations.
fn design_table(html: &mut String, points: &[&DesignPoint], layout: &Layout) {
    html.push_str("<h2>Design points</h2>\n");
    match &layout.realisations {
        Some(r) => {
            let _ = writeln!(
                html,
                "<p>Each entry: the mean ± the sample standard deviation over the {} realisations of {}, and in brackets \
                 the reference realisation's value ({} = {}).</p>",
                r.count,
                escape(&r.factor),
                escape(&r.column),
                escape(&r.reference)
            );
        }
        None => html.push_str("<p>Each entry: the case's value (the campaign has no realisations factor).</p>\n"),
    }
    let metrics: Vec<&String> = layout.metrics.iter().map(|m| &m.name).collect();
    let mut requirements: Vec<&String> = points.iter().flat_map(|p| p.verdicts.keys()).collect();
    requirements.sort_unstable();
    requirements.dedup();
    let mut header = vec!["scenario".to_string(), "realisations".into()];
    header.extend(metrics.iter().map(|m| m.to_string()));
    header.extend(requirements.iter().map(|r| format!("{r}: passes")));
    let rows: Vec<Vec<String>> = points
        .iter()
        .map(|p| {
            let mut row = vec![p.label.clone(), p.cases.len().to_string()];
            row.extend(metrics.iter().map(|m| p.metrics.get(*m).map(spread_text).unwrap_or_default()));
            row.extend(
                requirements.iter().map(|r| p.verdicts.get(*r).map(|(k, n)| format!("{k} of {n}")).unwrap_or_default()),
            );
            row
        })
        .collect();
    table(html, &header, &rows);
}

/// The transmissibility input -> output of a design point against its open loop: the closed
/// loop's mean over the realisations, the open loop's (the baselines of its cases), the target
/// (the open loop less each relative metric's offset) and the frequencies its metrics read.
fn design_plot(
    path: &Path,
    point: &DesignPoint,
    open: &[&StoredCase],
    pair: &(String, String),
    metrics: &[&super::summary::MetricLayout],
) -> Result<bool, CampaignError> {
    let Some(name) = metrics.first().map(|m| m.name.as_str()) else { return Ok(false) };
    let done: Vec<&StoredCase> = point.cases.iter().copied().filter(|c| c.done).collect();
    let mut lines = Vec::new();
    let n = done.len();
    if let Some(points) = mean_curve(&done, name) {
        let legend = if n > 1 { format!("closed loop (mean of {n} realisations)") } else { "closed loop".into() };
        lines.push(Line { legend, points, colour: BLUE.to_rgba(), reference: false });
    }
    if let Some(points) = mean_curve(open, name) {
        let offsets: BTreeSet<u64> = metrics.iter().filter(|m| m.relative).map(|m| m.offset.to_bits()).collect();
        for bits in offsets {
            let offset = f64::from_bits(bits);
            let target = points.iter().map(|&(f, db)| (f, db - offset)).collect();
            lines.push(Line {
                legend: format!("target: open loop - {} dB", number(offset)),
                points: target,
                colour: RED.to_rgba(),
                reference: true,
            });
        }
        lines.insert(
            usize::from(!lines.is_empty()),
            Line { legend: "open loop".into(), points, colour: BLACK.to_rgba(), reference: false },
        );
    }
    if lines.is_empty() {
        return Ok(false);
    }
    let (low, high) = lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.1))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), y| (l.min(y), h.max(y)));
    let mut marked: Vec<u64> = Vec::new();
    for m in metrics {
        for &f in &m.frequencies {
            if f > 0.0 && !marked.contains(&f.to_bits()) && lines.len() < MOST_CURVES {
                marked.push(f.to_bits());
                lines.push(Line {
                    legend: format!("{} Hz ({})", number(f), m.name),
                    points: vec![(f, low), (f, high)],
                    colour: RGBColor(120, 120, 120).to_rgba(),
                    reference: true,
                });
            }
        }
    }
    frequency_plot(path, &format!("{}: {} -> {}", point.label, pair.0, pair.1), &lines)
}

/// A signal's envelope in the reference realisation, with +-its limit where the case sets one
/// above zero.
fn history_plot(
    path: &Path,
    point: &DesignPoint,
    metric: &super::summary::MetricLayout,
) -> Result<bool, CampaignError> {
    let Some(signal) = &metric.envelope else { return Ok(false) };
    let Some(case) = point.reference.filter(|c| c.done).or_else(|| point.cases.iter().copied().find(|c| c.done)) else {
        return Ok(false);
    };
    let Some(envelope) = case.results.as_ref().and_then(|r| r.envelopes.get(&metric.name)) else { return Ok(false) };
    let high: Vec<(f64, f64)> =
        envelope.time.iter().copied().zip(envelope.high.iter().copied()).filter(|&p| drawable(p)).collect();
    let low: Vec<(f64, f64)> =
        envelope.time.iter().copied().zip(envelope.low.iter().copied()).filter(|&p| drawable(p)).collect();
    if high.is_empty() {
        return Ok(false);
    }
    let (t0, t1) = (high[0].0, high[high.len() - 1].0.max(high[0].0 + 1e-9));
    let mut lines = vec![
        Line {
            legend: format!("{signal}: largest in each span"),
            points: high,
            colour: BLUE.to_rgba(),
            reference: false,
        },
        Line { legend: format!("{signal}: least in each span"), points: low, colour: BLUE.mix(0.5), reference: false },
    ];
    if let Some(limit) = envelope.limit.filter(|l| *l > 0.0 && l.is_finite()) {
        let name = metric.limit.as_deref().unwrap_or("limit");
        for (sign, legend) in [(1.0, format!("+{name} = {}", number(limit))), (-1.0, format!("-{name}"))] {
            lines.push(Line {
                legend,
                points: vec![(t0, sign * limit), (t1, sign * limit)],
                colour: RED.to_rgba(),
                reference: true,
            });
        }
    }
    // The realisation: what the case's label adds to the design point's.
    let realisation = case.label.strip_prefix(point.label.as_str()).unwrap_or(&case.label).trim_start_matches(", ");
    let title = if realisation.is_empty() {
        format!("{}: {signal}", point.label)
    } else {
        format!("{}: {signal}, {realisation}", point.label)
    };
    let mut svg = String::new();
    {
        let fail = plot_error(path);
        let root = SVGBackend::with_string(&mut svg, (720, 400)).into_drawing_area();
        root.fill(&WHITE).map_err(&fail)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 14))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(
                axis([t0, t1].into_iter()),
                axis(lines.iter().flat_map(|l| l.points.iter().map(|p| p.1))),
            )
            .map_err(&fail)?;
        chart.configure_mesh().x_desc("time [s]").y_desc(signal.as_str()).draw().map_err(&fail)?;
        draw_lines(&mut chart, &lines, &fail)?;
        root.present().map_err(&fail)?;
    }
    write(path, svg.as_bytes())?;
    Ok(true)
}

/// The scenarios the report draws one by one: the design points whose label column holds one
/// of `[report] scenarios`, in the order the file lists them.
fn selected<'p, 'a>(points: &'p [&'p DesignPoint<'a>], layout: &Layout) -> Vec<&'p DesignPoint<'a>> {
    let labels: Vec<&String> = layout.factors.iter().filter_map(|f| f.label.as_ref()).collect();
    layout
        .scenarios
        .iter()
        .flat_map(|wanted| {
            let labels = &labels;
            points.iter().copied().filter(move |p| labels.iter().any(|l| p.value_of(l) == Some(wanted.as_str())))
        })
        .collect()
}

fn image(html: &mut String, file: &Path, alt: &str) {
    let name = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let _ = writeln!(html, "<img src=\"{}\" alt=\"{}\">", escape(&name), escape(alt));
}

/// Removes the plots of an earlier report that this page does not show (a rerun after the
/// campaign changed), so that the folder holds one report.
fn remove_stale_plots(out: &Path, html: &str) {
    let Ok(entries) = std::fs::read_dir(out) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.ends_with(".svg") && !html.contains(&format!("src=\"{}\"", escape(&name))) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Writes DIR/report/index.html and its plots; returns the page's path.
///
/// # Errors
/// The folder holds no results database of this layout, or the page or a plot cannot be
/// written.
pub fn write_report(folder: &Path) -> Result<PathBuf, CampaignError> {
    let store = Store::open_existing(folder)?;
    mvms_plot::register_fonts()
        .map_err(|e| CampaignError::Output { path: folder.join("report"), reason: e.to_string() })?;
    let cases = store.cases()?;
    let searches = store.searches()?;
    let layout = Layout::from_store(&store)?;
    let digest = store.campaign_value("digest")?.unwrap_or_default();
    let out = folder.join("report");
    std::fs::create_dir_all(&out).map_err(|e| CampaignError::Output { path: out.clone(), reason: e.to_string() })?;

    let grid: Vec<&StoredCase> = cases.iter().filter(|c| c.kind == CaseKind::Grid).collect();
    let points = design_points(&cases, &layout);
    let grid_points: Vec<&DesignPoint> = points.iter().filter(|p| p.kind == CaseKind::Grid).collect();
    let (metrics, requirements) = names_of_results(&cases);
    let page =
        Page { out: &out, cases: &cases, grid: &grid, layout: &layout, metrics: &metrics, requirements: &requirements };

    let mut html = String::new();
    page.head(&mut html, &digest);
    page.requirements_table(&mut html);
    searches_table(&mut html, &searches);
    if !grid_points.is_empty() && !layout.metrics.is_empty() {
        design_table(&mut html, &grid_points, &layout);
    }
    page.scenarios(&mut html, &grid_points)?;
    let curve_metrics = page.curve_metrics();
    for (k, sweep) in sweeps(&grid, &layout).iter().enumerate() {
        page.sweep(&mut html, k, sweep, &curve_metrics)?;
    }
    html.push_str("<h2>Every case</h2>\n");
    let (header, rows) = table_of(&cases);
    table(&mut html, &header, &rows);
    let failed: BTreeMap<i64, &str> = cases.iter().filter_map(|c| Some((c.id, c.message.as_deref()?))).collect();
    if !failed.is_empty() {
        let _ = writeln!(html, "<p>{} cases failed; their messages are in the last column.</p>", failed.len());
    }
    html.push_str("</body>\n</html>\n");
    let index = out.join("index.html");
    write(&index, html.as_bytes())?;
    remove_stale_plots(&out, &html);
    Ok(index)
}

/// The names of the metrics and of the requirements the cases' results hold, in the order
/// they first come.
fn names_of_results(cases: &[StoredCase]) -> (Vec<String>, Vec<String>) {
    let mut metrics: Vec<String> = Vec::new();
    let mut requirements: Vec<String> = Vec::new();
    for results in cases.iter().filter_map(|c| c.results.as_ref()) {
        for name in results.metrics.keys() {
            if !metrics.contains(name) {
                metrics.push(name.clone());
            }
        }
        for name in results.verdicts.keys() {
            if !requirements.contains(name) {
                requirements.push(name.clone());
            }
        }
    }
    (metrics, requirements)
}

/// What every section of the page draws on.
struct Page<'a> {
    /// The report's folder, where the plots go.
    out: &'a Path,
    cases: &'a [StoredCase],
    grid: &'a [&'a StoredCase],
    layout: &'a Layout,
    metrics: &'a [String],
    requirements: &'a [String],
}

impl Page<'_> {
    fn head(&self, html: &mut String, digest: &str) {
        let cases = self.cases;
        let _ = write!(
            html,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<link rel=\"icon\" href=\"data:,\">\n<title>Campaign report</title>\n<style>\n\
             body {{ font-family: sans-serif; margin: 2em; }} table {{ border-collapse: collapse; margin: 1em 0; }}\n\
             th, td {{ border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: right; }} th {{ background: #eee; }}\n\
             td.pass {{ color: #060; }} td.fail {{ color: #b00; font-weight: bold; }} img {{ display: block; margin: 1em 0; }}\n\
             </style>\n</head>\n<body>\n<h1>Campaign report</h1>\n<p>Campaign file digest {}. {} cases: {} done, {} failed.</p>\n",
            escape(digest),
            cases.len(),
            cases.iter().filter(|c| c.done).count(),
            cases.iter().filter(|c| !c.done).count()
        );
    }

    /// Each requirement: how many grid cases pass it, and the smallest margin.
    fn requirements_table(&self, html: &mut String) {
        if self.requirements.is_empty() {
            return;
        }
        html.push_str("<h2>Requirements</h2>\n");
        let rows: Vec<Vec<String>> = self
            .requirements
            .iter()
            .map(|r| {
                let verdicts: Vec<_> = self.grid.iter().filter_map(|c| c.results.as_ref()?.verdicts.get(r)).collect();
                let passed = verdicts.iter().filter(|v| v.pass).count();
                let worst = verdicts.iter().map(|v| v.margin).fold(f64::INFINITY, f64::min);
                vec![
                    r.clone(),
                    format!("{passed} of {}", verdicts.len()),
                    if verdicts.is_empty() { String::new() } else { number(worst) },
                ]
            })
            .collect();
        table(html, &["requirement", "grid cases that pass", "smallest margin"].map(String::from), &rows);
    }

    /// One curve plot per transmissibility (input, output), whichever of its metrics keeps it.
    fn curve_metrics(&self) -> Vec<&String> {
        let mut curve_metrics: Vec<&String> = Vec::new();
        let mut seen_pairs: Vec<&(String, String)> = Vec::new();
        for m in self.metrics {
            if !self.grid.iter().any(|c| c.results.as_ref().is_some_and(|r| r.curves.contains_key(m))) {
                continue;
            }
            match self.layout.metrics.iter().find(|l| &l.name == m).and_then(|l| l.transmissibility.as_ref()) {
                Some(pair) if seen_pairs.contains(&pair) => {}
                Some(pair) => {
                    seen_pairs.push(pair);
                    curve_metrics.push(m);
                }
                None => curve_metrics.push(m),
            }
        }
        curve_metrics
    }

    /// Each selected scenario as the study draws a design: its transmissibilities against the
    /// open loop and the target, and the histories of its enveloped metrics.
    fn scenarios(&self, html: &mut String, grid_points: &[&DesignPoint]) -> Result<(), CampaignError> {
        let layout = self.layout;
        let chosen = selected(grid_points, layout);
        if chosen.is_empty() {
            if layout.factors.iter().any(|f| f.label.is_some()) {
                html.push_str("<p>Name scenarios in the campaign file's <code>[report] scenarios = [...]</code> to draw each one against its open loop.</p>\n");
            }
            return Ok(());
        }
        html.push_str("<h2>Scenarios</h2>\n");
        let mut pairs: Vec<((String, String), Vec<&super::summary::MetricLayout>)> = Vec::new();
        for m in &layout.metrics {
            if let Some(pair) = &m.transmissibility {
                match pairs.iter_mut().find(|(p, _)| p == pair) {
                    Some((_, list)) => list.push(m),
                    None => pairs.push((pair.clone(), vec![m])),
                }
            }
        }
        for (k, point) in chosen.iter().enumerate() {
            let _ = writeln!(html, "<h3>{}</h3>", escape(&point.label));
            let baselines: BTreeSet<i64> = point.cases.iter().filter_map(|c| c.baseline).collect();
            let open: Vec<&StoredCase> = self.cases.iter().filter(|c| baselines.contains(&c.id) && c.done).collect();
            for (j, (pair, list)) in pairs.iter().enumerate() {
                let file = self.out.join(format!("scenario{}-{}-{}.svg", k + 1, j + 1, slug(&pair.1)));
                if design_plot(&file, point, &open, pair, list)? {
                    let alt = format!("{}: {} -> {}, open and closed loop, target", point.label, pair.0, pair.1);
                    image(html, &file, &alt);
                }
            }
            for (j, m) in layout.metrics.iter().filter(|m| m.envelope.is_some()).enumerate() {
                let file = self.out.join(format!("scenario{}-history{}-{}.svg", k + 1, j + 1, slug(&m.name)));
                if history_plot(&file, point, m)? {
                    image(html, &file, &format!("{}: history of {}", point.label, m.name));
                }
            }
        }
        Ok(())
    }

    /// One factor's sweep: the study's table (each metric's mean and deviation over the other
    /// factors, each requirement's passes, per level) and its plots.
    fn sweep(
        &self,
        html: &mut String,
        k: usize,
        sweep: &Sweep,
        curve_metrics: &[&String],
    ) -> Result<(), CampaignError> {
        let _ = writeln!(html, "<h2>By {}</h2>", escape(&sweep.title));
        let mut header = vec![sweep.column.clone(), "cases".into()];
        for m in self.metrics {
            header.push(format!("{m} (mean)"));
            header.push(format!("{m} (std)"));
        }
        header.extend(self.requirements.iter().map(|r| format!("{r}: passes")));
        let mut rows = Vec::new();
        for (level, at) in &sweep.levels {
            let mut row = vec![level.clone(), at.len().to_string()];
            for m in self.metrics {
                let values: Vec<f64> =
                    at.iter().filter_map(|c| c.results.as_ref()?.metrics.get(m).map(|v| v.1)).collect();
                let spread = Spread::of(&values, None);
                row.push(spread.map(|s| number(s.mean)).unwrap_or_default());
                row.push(spread.and_then(|s| s.deviation).map(number).unwrap_or_default());
            }
            for r in self.requirements {
                let verdicts: Vec<bool> =
                    at.iter().filter_map(|c| c.results.as_ref()?.verdicts.get(r).map(|v| v.pass)).collect();
                row.push(format!("{} of {}", verdicts.iter().filter(|&&p| p).count(), verdicts.len()));
            }
            rows.push(row);
        }
        table(html, &header, &rows);
        let stem = format!("s{}-{}", k + 1, slug(&sweep.column));
        if sweep.numeric {
            for m in self.metrics {
                let file = self.out.join(format!("{stem}-{}.svg", slug(m)));
                metric_plot(&file, sweep, m)?;
                image(html, &file, &format!("{m} against {}", sweep.title));
            }
        }
        for m in curve_metrics {
            for file in curve_plots(self.out, &format!("{stem}-curves-{}", slug(m)), sweep, m)? {
                image(html, &file, &format!("transmissibility of {m} by {}", sweep.title));
            }
        }
        Ok(())
    }
}
