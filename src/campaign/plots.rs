//! The report's plots (PNG, plotters' bitmap backend): a histogram and an empirical CDF of a
//! metric, and a scatter of a metric against a dispersed parameter.

use super::CampaignError;
use plotters::prelude::*;
use std::path::Path;

fn err(path: &Path, e: impl std::fmt::Display) -> CampaignError {
    CampaignError::Invalid(format!("plot {}: {e}", path.display()))
}

/// An axis range holding every finite value, padded 5 % (`adcs-hil plot`'s axis helpers).
fn span(v: &[f64]) -> (f64, f64) {
    let r = crate::plot::finite_range(v.iter().copied()).unwrap_or((0.0, 0.0));
    crate::plot::padded(r, 0.05)
}

/// Histogram of `values` (finite ones; the count of the others in the caption) in `bins` bins.
pub fn histogram(
    path: &Path,
    title: &str,
    x_label: &str,
    values: &[f64],
    not_reached: usize,
    bins: usize,
) -> Result<(), CampaignError> {
    crate::plot::register_font();
    let (lo, hi) = span(values);
    let w = (hi - lo) / bins as f64;
    let mut counts = vec![0u32; bins];
    for v in values {
        let b = (((v - lo) / w) as usize).min(bins - 1);
        counts[b] += 1;
    }
    let top = counts.iter().copied().fold(0, u32::max) as f64 * 1.1 + 1.0;
    let root = BitMapBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let caption = if not_reached > 0 {
        format!("{title} ({} runs; {not_reached} not reached)", values.len())
    } else {
        format!("{title} ({} runs)", values.len())
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(lo..hi, 0.0..top)
        .map_err(|e| err(path, e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc("runs")
        .draw()
        .map_err(|e| err(path, e))?;
    chart
        .draw_series(counts.iter().enumerate().map(|(k, c)| {
            let x0 = lo + k as f64 * w;
            Rectangle::new([(x0, 0.0), (x0 + w, *c as f64)], BLUE.mix(0.6).filled())
        }))
        .map_err(|e| err(path, e))?;
    root.present().map_err(|e| err(path, e))
}

/// Empirical CDF of `values` over `n_all` runs (runs without a value keep the curve below 1).
pub fn cdf(
    path: &Path,
    title: &str,
    x_label: &str,
    values: &[f64],
    n_all: usize,
) -> Result<(), CampaignError> {
    crate::plot::register_font();
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let (lo, hi) = span(&v);
    let n = n_all.max(1) as f64;
    let mut pts = vec![(lo, 0.0)];
    for (k, x) in v.iter().enumerate() {
        pts.push((*x, k as f64 / n));
        pts.push((*x, (k + 1) as f64 / n));
    }
    pts.push((hi, v.len() as f64 / n));
    let root = BitMapBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("{title}: empirical CDF ({n_all} runs)"),
            ("sans-serif", 22),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(lo..hi, 0.0..1.0)
        .map_err(|e| err(path, e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc("fraction of runs")
        .draw()
        .map_err(|e| err(path, e))?;
    chart
        .draw_series(LineSeries::new(pts, BLUE.stroke_width(2)))
        .map_err(|e| err(path, e))?;
    root.present().map_err(|e| err(path, e))
}

/// Scatter of (x, y) points.
pub fn scatter(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    pts: &[(f64, f64)],
) -> Result<(), CampaignError> {
    crate::plot::register_font();
    let xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let ((x0, x1), (y0, y1)) = (span(&xs), span(&ys));
    let root = BitMapBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(path, e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(|e| err(path, e))?;
    chart
        .draw_series(
            pts.iter()
                .map(|p| Circle::new(*p, 3, BLUE.mix(0.7).filled())),
        )
        .map_err(|e| err(path, e))?;
    root.present().map_err(|e| err(path, e))
}
