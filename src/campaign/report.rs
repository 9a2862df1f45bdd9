//! `mvms campaign report DIR`: a static HTML page (DIR/report/index.html) with SVG plots drawn
//! by `plotters`, built from the results database alone.
//!
//! The page holds the requirements' verdicts, the searches, one table per swept factor (each
//! metric and margin per level, as the study tabulates its sweeps), every metric against each
//! numeric swept factor, the transmissibility curves of a sweep overlaid, and every case.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::store::{table_of, SearchRecord, Store, StoredCase};
use super::CampaignError;

/// A factor column that takes more than one value over the grid's cases.
struct Swept {
    name: String,
    /// The levels in the order the cases first reach them.
    levels: Vec<String>,
    /// Every level is a number.
    numeric: bool,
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

fn swept_factors(grid: &[&StoredCase]) -> Vec<Swept> {
    let mut names: Vec<String> = Vec::new();
    for case in grid {
        for (name, _) in &case.columns {
            if !names.contains(name) {
                names.push(name.clone());
            }
        }
    }
    names
        .into_iter()
        .filter_map(|name| {
            let mut levels: Vec<String> = Vec::new();
            for case in grid {
                if let Some((_, v)) = case.columns.iter().find(|(n, _)| *n == name) {
                    if !levels.contains(v) {
                        levels.push(v.clone());
                    }
                }
            }
            let numeric = levels.iter().all(|l| l.parse::<f64>().is_ok_and(f64::is_finite));
            (levels.len() > 1).then_some(Swept { name, levels, numeric })
        })
        .collect()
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
    crate::io::write_atomically(path, bytes)
        .map_err(|e| CampaignError::Output { path: path.to_path_buf(), reason: e.to_string() })
}

fn plot_error<E: std::error::Error>(path: &Path) -> impl Fn(E) -> CampaignError + '_ {
    move |e| CampaignError::Output { path: path.to_path_buf(), reason: format!("cannot draw the plot: {e}") }
}

/// A metric of every case against a numeric factor, with the mean per level.
fn metric_plot(path: &Path, factor: &Swept, metric: &str, grid: &[&StoredCase]) -> Result<(), CampaignError> {
    let mut points = Vec::new();
    for case in grid {
        let (Some(level), Some(results)) = (level_of(case, &factor.name), &case.results) else { continue };
        if let (Ok(x), Some((_, y))) = (level.parse::<f64>(), results.metrics.get(metric)) {
            if drawable((x, *y)) {
                points.push((x, *y));
            }
        }
    }
    let mut means: Vec<(f64, f64)> = factor
        .levels
        .iter()
        .filter_map(|level| {
            let x = level.parse::<f64>().ok()?;
            let ys: Vec<f64> = points.iter().filter(|(px, _)| *px == x).map(|(_, y)| *y).collect();
            Some((x, mean(&ys)?))
        })
        .collect();
    means.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut svg = String::new();
    {
        let fail = plot_error(path);
        let root = SVGBackend::with_string(&mut svg, (640, 400)).into_drawing_area();
        root.fill(&WHITE).map_err(&fail)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{metric} against {}", factor.name), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(axis(points.iter().map(|p| p.0)), axis(points.iter().map(|p| p.1)))
            .map_err(&fail)?;
        chart.configure_mesh().x_desc(factor.name.as_str()).y_desc(metric).draw().map_err(&fail)?;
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

/// The transmissibility curves of a metric, one line per level of a factor (the mean in dB of
/// the cases at that level), on a logarithmic frequency axis.
fn curve_plot(path: &Path, factor: &Swept, metric: &str, grid: &[&StoredCase]) -> Result<bool, CampaignError> {
    let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for level in &factor.levels {
        let curves: Vec<_> = grid
            .iter()
            .filter(|c| level_of(c, &factor.name) == Some(level.as_str()))
            .filter_map(|c| c.results.as_ref()?.curves.get(metric))
            .collect();
        let Some(first) = curves.first() else { continue };
        if curves.iter().any(|c| c.frequency != first.frequency) {
            continue;
        }
        let line = first
            .frequency
            .iter()
            .enumerate()
            .filter(|(_, &f)| f > 0.0)
            .map(|(k, &f)| (f, curves.iter().map(|c| c.magnitude_db[k]).sum::<f64>() / curves.len() as f64))
            .filter(|&point| drawable(point))
            .collect();
        lines.push((level.clone(), line));
    }
    if lines.is_empty() {
        return Ok(false);
    }
    let all = || lines.iter().flat_map(|(_, l)| l.iter());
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
            .caption(format!("{metric}: transmissibility by {}", factor.name), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((f_low..f_high).log_scale(), axis(all().map(|p| p.1)))
            .map_err(&fail)?;
        chart.configure_mesh().x_desc("frequency [Hz]").y_desc("magnitude [dB]").draw().map_err(&fail)?;
        for (k, (level, line)) in lines.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(line.iter().copied(), colour.stroke_width(2)))
                .map_err(&fail)?
                .label(format!("{} = {level}", factor.name))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        }
        chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(&fail)?;
        root.present().map_err(&fail)?;
    }
    write(path, svg.as_bytes())?;
    Ok(true)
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

fn searches_table(html: &mut String, searches: &[SearchRecord]) {
    if searches.is_empty() {
        return;
    }
    html.push_str("<h2>Searches</h2>\n");
    let rows: Vec<Vec<String>> = searches
        .iter()
        .map(|s| match &s.outcome {
            Ok((boundary, failing)) => vec![
                s.name.clone(),
                s.parameter.clone(),
                "done".into(),
                number(*boundary),
                number(*failing),
                s.evaluations.to_string(),
                String::new(),
            ],
            Err(message) => {
                vec![
                    s.name.clone(),
                    s.parameter.clone(),
                    "failed".into(),
                    String::new(),
                    String::new(),
                    s.evaluations.to_string(),
                    message.clone(),
                ]
            }
        })
        .collect();
    let header = ["search", "parameter", "status", "boundary (passes)", "failing end", "evaluations", "message"];
    table(html, &header.map(String::from), &rows);
}

/// Writes DIR/report/index.html and its plots; returns the page's path.
pub fn write_report(folder: &Path) -> Result<PathBuf, CampaignError> {
    let store = Store::open_existing(folder)?;
    crate::plot::register_fonts()
        .map_err(|e| CampaignError::Output { path: folder.join("report"), reason: e.to_string() })?;
    let cases = store.cases()?;
    let searches = store.searches()?;
    let (header, rows) = table_of(&cases);
    let digest = store.campaign_value("digest")?.unwrap_or_default();
    let out = folder.join("report");
    std::fs::create_dir_all(&out).map_err(|e| CampaignError::Output { path: out.clone(), reason: e.to_string() })?;

    let grid: Vec<&StoredCase> = cases.iter().filter(|c| c.kind == "case").collect();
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
    let curve_metrics: Vec<&String> = metrics
        .iter()
        .filter(|m| grid.iter().any(|c| c.results.as_ref().is_some_and(|r| r.curves.contains_key(*m))))
        .collect();

    let mut html = String::new();
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<link rel=\"icon\" href=\"data:,\">\n<title>Campaign report</title>\n<style>\n\
         body {{ font-family: sans-serif; margin: 2em; }} table {{ border-collapse: collapse; margin: 1em 0; }}\n\
         th, td {{ border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: right; }} th {{ background: #eee; }}\n\
         td.pass {{ color: #060; }} td.fail {{ color: #b00; font-weight: bold; }} img {{ display: block; margin: 1em 0; }}\n\
         </style>\n</head>\n<body>\n<h1>Campaign report</h1>\n<p>Campaign file digest {}. {} cases: {} done, {} failed.</p>\n",
        escape(&digest),
        cases.len(),
        cases.iter().filter(|c| c.done).count(),
        cases.iter().filter(|c| !c.done).count()
    );

    if !requirements.is_empty() {
        html.push_str("<h2>Requirements</h2>\n");
        let rows: Vec<Vec<String>> = requirements
            .iter()
            .map(|r| {
                let verdicts: Vec<_> = grid.iter().filter_map(|c| c.results.as_ref()?.verdicts.get(r)).collect();
                let passed = verdicts.iter().filter(|v| v.pass).count();
                let worst = verdicts.iter().map(|v| v.margin).fold(f64::INFINITY, f64::min);
                vec![
                    r.clone(),
                    format!("{passed} of {}", verdicts.len()),
                    if verdicts.is_empty() { String::new() } else { number(worst) },
                ]
            })
            .collect();
        table(&mut html, &["requirement", "grid cases that pass", "smallest margin"].map(String::from), &rows);
    }
    searches_table(&mut html, &searches);

    for factor in swept_factors(&grid) {
        let _ = writeln!(html, "<h2>By {}</h2>", escape(&factor.name));
        // The study's tables: each metric (mean over the other factors) and each margin per level.
        let mut header = vec![factor.name.clone(), "cases".into()];
        header.extend(metrics.iter().map(|m| format!("{m} (mean)")));
        header.extend(requirements.iter().map(|r| format!("{r}: passes")));
        let mut rows = Vec::new();
        for level in &factor.levels {
            let at: Vec<&&StoredCase> =
                grid.iter().filter(|c| level_of(c, &factor.name) == Some(level.as_str())).collect();
            let mut row = vec![level.clone(), at.len().to_string()];
            for m in &metrics {
                let values: Vec<f64> =
                    at.iter().filter_map(|c| c.results.as_ref()?.metrics.get(m).map(|v| v.1)).collect();
                row.push(mean(&values).map(number).unwrap_or_default());
            }
            for r in &requirements {
                let verdicts: Vec<bool> =
                    at.iter().filter_map(|c| c.results.as_ref()?.verdicts.get(r).map(|v| v.pass)).collect();
                row.push(format!("{} of {}", verdicts.iter().filter(|&&p| p).count(), verdicts.len()));
            }
            rows.push(row);
        }
        table(&mut html, &header, &rows);
        if factor.numeric {
            for m in &metrics {
                let file = format!("{}-vs-{}.svg", slug(m), slug(&factor.name));
                metric_plot(&out.join(&file), &factor, m, &grid)?;
                let _ = writeln!(html, "<img src=\"{file}\" alt=\"{} against {}\">", escape(m), escape(&factor.name));
            }
        }
        for m in &curve_metrics {
            let file = format!("curves-{}-by-{}.svg", slug(m), slug(&factor.name));
            if curve_plot(&out.join(&file), &factor, m, &grid)? {
                let _ = writeln!(
                    html,
                    "<img src=\"{file}\" alt=\"transmissibility of {} by {}\">",
                    escape(m),
                    escape(&factor.name)
                );
            }
        }
    }

    html.push_str("<h2>Every case</h2>\n");
    table(&mut html, &header, &rows);
    let failed: BTreeMap<i64, &str> = cases.iter().filter_map(|c| Some((c.id, c.message.as_deref()?))).collect();
    if !failed.is_empty() {
        let _ = writeln!(html, "<p>{} cases failed; their messages are in the last column.</p>", failed.len());
    }
    html.push_str("</body>\n</html>\n");
    let page = out.join("index.html");
    write(&page, html.as_bytes())?;
    Ok(page)
}
