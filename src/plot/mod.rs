//! Figures of a recorded run (`adcs-hil plot`), drawn with `plotters` into PNG and SVG.
//!
//! This module holds what every figure shares: the [`Figure`] trait (one drawing, rendered on
//! both backends), [`save`], the text sizes and colours, the time axis and the mode marks.
//! Each kind of figure has its own file; [`run`] reads the run folder.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

pub mod budget;
pub mod kinds;
pub mod lateness;
pub mod links;
pub mod pointing;
pub mod rates;
pub mod run;
pub mod torquers;
pub mod wheels;

/// Pixel size of every figure (the SVG's too).
pub const SIZE: (u32, u32) = (1000, 600);
/// The font family every text is drawn in (plotters' default family, so axis labels too).
pub const FONT: &str = "sans-serif";
/// The figures' font, compiled in (`data/fonts/DejaVuSans.ttf`, see `data/README.md`):
/// plotters' `ab_glyph` text backend draws with it, so no font is looked up at run time.
const FONT_TTF: &[u8] = include_bytes!("../../data/fonts/DejaVuSans.ttf");

/// Registers [`FONT_TTF`] as [`FONT`] (bold and italic fall back to it), once; every entry
/// point that draws calls it first. Without it `ab_glyph` has no font and text fails to draw.
pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // A parse error cannot happen for the embedded file; if it did, every text draw
        // would return "no font data" and the figure's error would say so.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_TTF);
    });
}
pub const TITLE_PX: u32 = 24;
pub const LABEL_PX: u32 = 17;
pub const TICK_PX: u32 = 14;
/// Three axes, in x, y, z order (colour-blind safe: Okabe & Ito 2008).
pub const AXIS_COLOURS: [RGBColor; 3] = [
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(0, 114, 178),
];
/// Limits and requirements.
pub const LIMIT_COLOUR: RGBColor = RGBColor(200, 0, 0);
/// Mode-change marks.
pub const MARK_COLOUR: RGBColor = RGBColor(90, 90, 90);

/// The error every drawing call returns (either backend's, boxed).
pub type DrawError = Box<dyn std::error::Error + Send + Sync>;

/// Why a figure could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error(transparent)]
    Table(#[from] crate::record::table::TableError),
    #[error("{path}: {error}")]
    Capture {
        path: String,
        error: crate::pcapng::reader::ReadError,
    },
    #[error("reading {path}: {error}")]
    Io { path: String, error: std::io::Error },
    #[error("{0}")]
    Input(String),
    #[error("drawing {path}: {error}")]
    Draw { path: String, error: String },
}

/// One figure: its file stem and how it draws on any backend.
pub trait Figure {
    /// File stem in the output folder (`rate_norm` → `rate_norm.png`, `rate_norm.svg`).
    fn name(&self) -> &'static str;
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>
    where
        DB::ErrorType: 'static;
}

/// Renders `fig` into `dir` as PNG and SVG, [`SIZE`] pixels; returns both paths.
pub fn save(dir: &Path, fig: &impl Figure) -> Result<[PathBuf; 2], PlotError> {
    register_font();
    let png = dir.join(format!("{}.png", fig.name()));
    let svg = dir.join(format!("{}.svg", fig.name()));
    let err = |p: &Path, e: DrawError| PlotError::Draw {
        path: crate::record::shown(p),
        error: e.to_string(),
    };
    {
        let root = BitMapBackend::new(&png, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&png, e.into()))?;
        fig.draw(&root).map_err(|e| err(&png, e))?;
        root.present().map_err(|e| err(&png, e.into()))?;
    }
    {
        let root = SVGBackend::new(&svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&svg, e.into()))?;
        fig.draw(&root).map_err(|e| err(&svg, e))?;
        root.present().map_err(|e| err(&svg, e.into()))?;
    }
    Ok([png, svg])
}

/// A mode change to mark on time plots: the time (simulation s) and the mode entered.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    pub t_s: f64,
    pub label: String,
}

/// The finite minimum and maximum of `values` (`None` if none is finite). Non-finite values
/// are skipped here only to size the axes; the figures draw them as gaps.
pub fn finite_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let mut r: Option<(f64, f64)> = None;
    for v in values.into_iter().filter(|v| v.is_finite()) {
        r = Some(match r {
            None => (v, v),
            Some((lo, hi)) => (if v < lo { v } else { lo }, if v > hi { v } else { hi }),
        });
    }
    r
}

/// `(lo, hi)` widened by `frac` of its span on each side (a flat range by ±1, or ±|v|/10).
pub fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let span = hi - lo;
    if span > 0.0 {
        (lo - frac * span, hi + frac * span)
    } else {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() / 10.0 };
        (lo - d, hi + d)
    }
}

/// A log axis' range over the positive finite values, floored at `floor` (padded ×1.5 above).
pub fn log_range(values: impl IntoIterator<Item = f64>, floor: f64) -> (f64, f64) {
    let (lo, hi) = finite_range(values.into_iter().filter(|v| *v > 0.0)).unwrap_or((1.0, 10.0));
    let lo = if lo < floor { floor } else { lo };
    let hi = if hi <= lo { lo * 10.0 } else { hi };
    (lo / 1.5, hi * 1.5)
}

/// Splits `(t, v)` points into runs of finite values (a NaN or ∞ leaves a gap in the line).
pub fn finite_runs(t: &[f64], v: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for (&a, &b) in t.iter().zip(v) {
        if a.is_finite() && b.is_finite() {
            if let Some(r) = out.last_mut() {
                r.push((a, b));
            }
        } else if out.last().is_some_and(|r| !r.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// Every `k`-th index so that about `max_points` remain (the last one kept): a figure need
/// not draw 40 000 points per line.
pub fn decimated(n: usize, max_points: usize) -> Vec<usize> {
    let k = n.div_ceil(max_points.max(1)).max(1);
    let mut idx: Vec<usize> = (0..n).step_by(k).collect();
    if n > 0 && idx.last() != Some(&(n - 1)) {
        idx.push(n - 1);
    }
    idx
}

/// The time axis: simulation seconds, or hours for runs over 3 h (`(scale, label)`: divide
/// seconds by `scale`).
pub fn time_axis(t_end_s: f64) -> (f64, &'static str) {
    if t_end_s > 3.0 * 3600.0 {
        (3600.0, "simulation time (h)")
    } else {
        (1.0, "simulation time (s)")
    }
}

/// Draws the mode marks as dashed vertical lines over `y` (in chart coordinates), each
/// labelled with the mode entered, labels staggered over four rows so neighbours do not
/// overlap; `t_scale` as [`time_axis`]. `y` is the chart's y range (its top holds the labels).
pub fn draw_marks<DB: DrawingBackend, Y: plotters::coord::ranged1d::Ranged<ValueType = f64>>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    marks: &[Mark],
    t_scale: f64,
    (y0, y1): (f64, f64),
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    let style = ShapeStyle::from(&MARK_COLOUR).stroke_width(1);
    for (k, m) in marks.iter().enumerate() {
        let x = m.t_s / t_scale;
        chart.draw_series(DashedLineSeries::new(vec![(x, y0), (x, y1)], 6, 4, style))?;
        let font = (FONT, TICK_PX).into_font().color(&MARK_COLOUR);
        let label = EmptyElement::at((x, y1))
            + Text::new(m.label.clone(), (4, 4 + 16 * (k as i32 % 4)), font);
        chart.draw_series(std::iter::once(label))?;
    }
    Ok(())
}

/// A tick label: plain decimals without trailing zeros from 10⁻³ to 10⁶, else `1e-5` style.
pub fn tick(v: &f64) -> String {
    let a = v.abs();
    if *v == 0.0 {
        "0".to_string()
    } else if (1e-3..1e6).contains(&a) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".to_string()
        } else {
            s.to_string()
        }
    } else {
        format!("{v:.0e}")
    }
}

/// A legend entry's sample line in `colour`.
pub fn legend_line(colour: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
}

/// The legend, upper right, on a translucent white box.
pub fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .label_font((FONT, TICK_PX))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.5))
        .draw()?;
    Ok(())
}

/// A title on top of `root` and the area below it.
pub fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, DrawError>
where
    DB::ErrorType: 'static,
{
    Ok(root.titled(title, (FONT, TITLE_PX))?)
}
