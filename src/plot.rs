//! PNG plots of frequency responses: logarithmic frequency axis, linear dB axis, grid, labels
//! and a legend. Drawn pixel by pixel with an 8x8 bitmap font so that it needs no system fonts
//! and gives the same bytes on every machine.

use std::path::Path;

use font8x8::UnicodeFonts;

const WIDTH: usize = 960;
const HEIGHT: usize = 600;
const LEFT: usize = 90;
const RIGHT: usize = 30;
const TOP: usize = 50;
const BOTTOM: usize = 70;

/// One curve: points (frequency in Hz, value in dB).
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: [u8; 3],
    pub dashed: bool,
}

#[derive(Debug, Clone)]
pub struct FrequencyPlot {
    pub title: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

struct Canvas {
    pixels: Vec<u8>,
}

impl Canvas {
    fn new() -> Self {
        Canvas { pixels: vec![255; WIDTH * HEIGHT * 3] }
    }

    fn put(&mut self, x: i64, y: i64, color: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < WIDTH && (y as usize) < HEIGHT {
            let at = 3 * (y as usize * WIDTH + x as usize);
            self.pixels[at..at + 3].copy_from_slice(&color);
        }
    }

    /// A line of width 2, optionally dashed (8 pixels on, 6 off along its length).
    fn line(&mut self, from: (f64, f64), to: (f64, f64), color: [u8; 3], dashed: bool, walked: &mut f64) {
        let (dx, dy) = (to.0 - from.0, to.1 - from.1);
        let steps = dx.abs().max(dy.abs()).ceil().max(1.0) as usize;
        let length = (dx * dx + dy * dy).sqrt() / steps as f64;
        for i in 0..=steps {
            let t = i as f64 / steps as f64;
            *walked += length;
            if dashed && (*walked % 14.0) > 8.0 {
                continue;
            }
            let (x, y) = ((from.0 + t * dx).round() as i64, (from.1 + t * dy).round() as i64);
            for (ox, oy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                self.put(x + ox, y + oy, color);
            }
        }
    }

    /// Calls `pixel(k, row, column)` for every lit pixel of the k-th character's 8x8 glyph.
    fn glyph_pixels(text: &str, mut pixel: impl FnMut(i64, i64, i64)) {
        for (k, c) in text.chars().enumerate() {
            let glyph = font8x8::BASIC_FONTS.get(c).unwrap_or([0; 8]);
            for (row, bits) in glyph.iter().enumerate() {
                for column in 0..8 {
                    if bits & (1 << column) != 0 {
                        pixel(k as i64, row as i64, column);
                    }
                }
            }
        }
    }

    fn text(&mut self, x: i64, y: i64, text: &str, color: [u8; 3]) {
        Self::glyph_pixels(text, |k, row, column| self.put(x + 8 * k + column, y + row, color));
    }

    fn text_vertical(&mut self, x: i64, y: i64, text: &str, color: [u8; 3]) {
        // Rotated a quarter turn anticlockwise, reading upwards.
        Self::glyph_pixels(text, |k, row, column| self.put(x + row, y - 8 * k - column, color));
    }
}

fn nice_step(span: f64) -> f64 {
    for step in [5.0, 10.0, 20.0, 40.0, 50.0, 100.0] {
        if span / step <= 10.0 {
            return step;
        }
    }
    200.0
}

/// Why a plot was not written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("{title}: nothing to plot (no finite point at a positive frequency)")]
    NothingToPlot { title: String },
    #[error("{}: {reason}", path.display())]
    Write { path: std::path::PathBuf, reason: String },
}

impl FrequencyPlot {
    /// Writes the plot as an RGB PNG of 960 x 600 pixels.
    pub fn write_png(&self, path: &Path) -> Result<(), PlotError> {
        let finite = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|(f, v)| *f > 0.0 && f.is_finite() && v.is_finite());
        let (mut f_min, mut f_max, mut v_min, mut v_max) = (f64::INFINITY, 0.0f64, f64::INFINITY, f64::NEG_INFINITY);
        for &(f, v) in finite {
            f_min = f_min.min(f);
            f_max = f_max.max(f);
            v_min = v_min.min(v);
            v_max = v_max.max(v);
        }
        if !(f_min < f_max && v_min <= v_max) {
            return Err(PlotError::NothingToPlot { title: self.title.clone() });
        }
        let (decade_low, decade_high) = (f_min.log10().floor(), f_max.log10().ceil());
        let step = nice_step(v_max - v_min);
        let (y_low, y_high) =
            ((v_min / step).floor() * step, ((v_max / step).ceil() * step).max((v_min / step).floor() * step + step));
        let (plot_w, plot_h) = ((WIDTH - LEFT - RIGHT) as f64, (HEIGHT - TOP - BOTTOM) as f64);
        let x_of = |f: f64| LEFT as f64 + (f.log10() - decade_low) / (decade_high - decade_low) * plot_w;
        let y_of = |v: f64| TOP as f64 + (y_high - v) / (y_high - y_low) * plot_h;
        let mut canvas = Canvas::new();
        let (grid, minor, ink) = ([205, 205, 205], [235, 235, 235], [0, 0, 0]);
        let mut decade = decade_low;
        while decade <= decade_high {
            for k in 1..10 {
                let f = 10f64.powf(decade) * k as f64;
                if f.log10() > decade_high + 1e-9 {
                    break;
                }
                let x = x_of(f).round() as i64;
                for y in TOP..=HEIGHT - BOTTOM {
                    canvas.put(x, y as i64, if k == 1 { grid } else { minor });
                }
            }
            let label = format!("1e{}", decade as i64);
            canvas.text(
                x_of(10f64.powf(decade)) as i64 - 4 * label.len() as i64,
                (HEIGHT - BOTTOM + 10) as i64,
                &label,
                ink,
            );
            decade += 1.0;
        }
        let mut level = y_low;
        while level <= y_high + 1e-9 {
            let y = y_of(level).round() as i64;
            for x in LEFT..=WIDTH - RIGHT {
                canvas.put(x as i64, y, grid);
            }
            let label = format!("{level:.0}");
            canvas.text(LEFT as i64 - 10 - 8 * label.len() as i64, y - 4, &label, ink);
            level += step;
        }
        for x in LEFT..=WIDTH - RIGHT {
            canvas.put(x as i64, (HEIGHT - BOTTOM) as i64, ink);
            canvas.put(x as i64, TOP as i64, ink);
        }
        for y in TOP..=HEIGHT - BOTTOM {
            canvas.put(LEFT as i64, y as i64, ink);
            canvas.put((WIDTH - RIGHT) as i64, y as i64, ink);
        }
        canvas.text(LEFT as i64, 18, &self.title, ink);
        canvas.text((WIDTH / 2 - 60) as i64, (HEIGHT - 30) as i64, "frequency [Hz]", ink);
        canvas.text_vertical(20, (HEIGHT / 2 + 8 * self.y_label.len() / 2) as i64, &self.y_label, ink);
        for (k, series) in self.series.iter().enumerate() {
            let mut walked = 0.0;
            let mut previous: Option<(f64, f64)> = None;
            for &(f, v) in &series.points {
                if !(f > 0.0 && v.is_finite()) {
                    previous = None;
                    continue;
                }
                let point = (x_of(f), y_of(v));
                if let Some(p) = previous {
                    canvas.line(p, point, series.color, series.dashed, &mut walked);
                }
                previous = Some(point);
            }
            // Legend, top right.
            let (lx, ly) = ((WIDTH - RIGHT - 330) as f64, (TOP + 14 + 16 * k) as f64);
            canvas.line((lx, ly + 3.0), (lx + 30.0, ly + 3.0), series.color, series.dashed, &mut 0.0);
            canvas.text(lx as i64 + 38, ly as i64, &series.label, ink);
        }
        let mut bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut bytes, WIDTH as u32, HEIGHT as u32);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let encoding = |e: png::EncodingError| PlotError::Write { path: path.into(), reason: e.to_string() };
            let mut writer = encoder.write_header().map_err(encoding)?;
            writer.write_image_data(&canvas.pixels).map_err(encoding)?;
        }
        crate::io::write_atomically(path, &bytes)
            .map_err(|e| PlotError::Write { path: path.into(), reason: e.to_string() })
    }
}
