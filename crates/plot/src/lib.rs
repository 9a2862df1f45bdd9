//! PNG plots of frequency responses (`mvms hinf`): logarithmic frequency axis, linear dB axis,
//! grid, labels and a legend, drawn by `plotters` into an RGB buffer and encoded by `png`.
//! The text is set in DejaVu Sans, which the `dejavu` crate carries, so that plotting needs no
//! system fonts and gives the same bytes on every machine.

use std::path::Path;
use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::FontStyle;

const WIDTH: u32 = 960;
const HEIGHT: u32 = 600;

/// One curve: points (frequency in Hz, value in dB).
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: [u8; 3],
    pub dashed: bool,
}

/// A frequency-response plot: its series over a logarithmic frequency axis.
///
/// ```
/// use mvms_plot::{FrequencyPlot, Series};
/// let plot = FrequencyPlot {
///     title: "first order".into(),
///     y_label: "|H| (dB)".into(),
///     series: vec![Series {
///         label: "1/(1+s)".into(),
///         points: (0..50).map(|k| { let f = 10f64.powf(k as f64 / 10.0 - 2.0); (f, -10.0 * (1.0 + f * f).log10()) }).collect(),
///         color: [0, 0, 255],
///         dashed: false,
///     }],
/// };
/// let path = std::env::temp_dir().join(format!("mvms-plot-doctest-{}.png", std::process::id()));
/// plot.write_png(&path).unwrap();
/// let bytes = std::fs::read(&path).unwrap();
/// assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
/// // 960 x 600 pixels, in the header chunk.
/// assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 960);
/// assert_eq!(u32::from_be_bytes(bytes[20..24].try_into().unwrap()), 600);
/// let empty = FrequencyPlot { series: Vec::new(), ..plot };
/// assert!(empty.write_png(&path).is_err());
/// # std::fs::remove_file(&path).ok();
/// ```
#[derive(Debug, Clone)]
pub struct FrequencyPlot {
    pub title: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("{title}: nothing to plot (no finite point at a positive frequency)")]
    NothingToPlot { title: String },
    #[error("{}: {reason}", path.display())]
    Write { path: std::path::PathBuf, reason: String },
    #[error("the embedded font cannot be read: {0}")]
    Font(String),
}

/// Makes DejaVu Sans plotters' "sans-serif", once per process (plotters keeps its fonts in one
/// table for the process). Every plot of the crate calls it before it draws text.
///
/// # Errors
/// [`PlotError::Font`] if plotters refuses the embedded font (the same answer on every call).
pub fn register_fonts() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "DejaVu Sans".to_string())
        })
        .clone()
        .map_err(PlotError::Font)
}

impl FrequencyPlot {
    /// Writes the plot as an RGB PNG of 960 x 600 pixels.
    ///
    /// # Errors
    /// [`PlotError`] if the font cannot be registered, the drawing fails, or the file cannot
    /// be written (it is written atomically: a failure leaves what was there).
    pub fn write_png(&self, path: &Path) -> Result<(), PlotError> {
        let finite = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter().copied())
                .filter(|(f, v)| *f > 0.0 && f.is_finite() && v.is_finite())
        };
        let (mut f_min, mut f_max, mut v_min, mut v_max) = (f64::INFINITY, 0.0f64, f64::INFINITY, f64::NEG_INFINITY);
        for (f, v) in finite() {
            f_min = f_min.min(f);
            f_max = f_max.max(f);
            v_min = v_min.min(v);
            v_max = v_max.max(v);
        }
        if !(f_min < f_max && v_min <= v_max) {
            return Err(PlotError::NothingToPlot { title: self.title.clone() });
        }
        register_fonts()?;
        // Whole decades across, and 5 % above and below the curves.
        let (f_low, f_high) = (10f64.powf(f_min.log10().floor()), 10f64.powf(f_max.log10().ceil()));
        let pad = if v_max > v_min { 0.05 * (v_max - v_min) } else { 1.0 };
        let drawing = |e: String| PlotError::Write { path: path.into(), reason: format!("cannot draw the plot: {e}") };
        let mut pixels = vec![255u8; (WIDTH * HEIGHT * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut pixels, (WIDTH, HEIGHT)).into_drawing_area();
            let fail = |e: DrawingAreaErrorKind<_>| drawing(e.to_string());
            root.fill(&WHITE).map_err(fail)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 20))
                .margin(16)
                .margin_right(40)
                .x_label_area_size(50)
                .y_label_area_size(70)
                .build_cartesian_2d((f_low..f_high).log_scale(), (v_min - pad)..(v_max + pad))
                .map_err(fail)?;
            chart
                .configure_mesh()
                .x_desc("frequency [Hz]")
                .y_desc(self.y_label.as_str())
                .label_style(("sans-serif", 14))
                .draw()
                .map_err(fail)?;
            for series in &self.series {
                let colour = RGBColor(series.color[0], series.color[1], series.color[2]);
                let style = colour.stroke_width(2);
                // A curve is drawn in pieces between points that cannot be plotted.
                let mut pieces: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
                for &(f, v) in &series.points {
                    if f > 0.0 && f.is_finite() && v.is_finite() {
                        if let Some(piece) = pieces.last_mut() {
                            piece.push((f, v));
                        }
                    } else if pieces.last().is_some_and(|p| !p.is_empty()) {
                        pieces.push(Vec::new());
                    }
                }
                let mut labelled = false;
                for piece in pieces.into_iter().filter(|p| !p.is_empty()) {
                    let drawn = if series.dashed {
                        chart.draw_series(DashedLineSeries::new(piece, 8, 6, style)).map_err(fail)?
                    } else {
                        chart.draw_series(LineSeries::new(piece, style)).map_err(fail)?
                    };
                    if !labelled {
                        drawn
                            .label(series.label.as_str())
                            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], style));
                        labelled = true;
                    }
                }
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font(("sans-serif", 14))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(fail)?;
            root.present().map_err(fail)?;
        }
        let mut bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut bytes, WIDTH, HEIGHT);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let encoding = |e: png::EncodingError| PlotError::Write { path: path.into(), reason: e.to_string() };
            let mut writer = encoder.write_header().map_err(encoding)?;
            writer.write_image_data(&pixels).map_err(encoding)?;
        }
        mvms_files::write_atomically(path, &bytes)
            .map_err(|e| PlotError::Write { path: path.into(), reason: e.to_string() })
    }
}
