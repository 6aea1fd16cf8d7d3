//! The paper's eq. 12 figures as PNG: one dot per subset and axis (Figures 8 and 10 for steps
//! 1-2, 11 and 16 for steps 3-4), and the same for the detumble stretches.

use super::metric::SubsetMetric;
use super::Identification;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct PlotError {
    pub path: String,
    pub message: String,
}

const AXES: [(&str, RGBColor); 3] = [("X", RED), ("Y", GREEN), ("Z", BLUE)];

/// Draws eq. 12 of `ms` (index on x, Σ|Δω| per axis on y) into `path`.
pub fn eq12_png(path: &Path, title: &str, ms: &[SubsetMetric]) -> Result<(), PlotError> {
    crate::plot::register_font();
    let err = |e: String| PlotError {
        path: crate::record::shown(path),
        message: e,
    };
    let y_max = ms
        .iter()
        .flat_map(|m| m.sum_abs_radps)
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max);
    let y_max = if y_max > 0.0 { y_max * 1.15 } else { 1.0 };
    let x_max = ms.iter().map(|m| m.index + 1).max().unwrap_or(1) as f64 + 1.0;
    let root = BitMapBackend::new(path, (900, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..x_max, 0.0..y_max)
        .map_err(|e| err(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc("subset")
        .y_desc("eq. 12: sum |omega_data - omega_model| (rad/s)")
        .y_label_formatter(&|v| format!("{v:.1e}"))
        .draw()
        .map_err(|e| err(e.to_string()))?;
    for (a, (name, color)) in AXES.iter().enumerate() {
        chart
            .draw_series(ms.iter().map(|m| {
                Circle::new(
                    ((m.index + 1) as f64, m.sum_abs_radps[a]),
                    4,
                    color.filled(),
                )
            }))
            .map_err(|e| err(e.to_string()))?
            .label(*name)
            .legend(move |(x, y)| Circle::new((x, y), 4, color.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(e.to_string()))?;
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}

/// Every figure of `r` into `dir`; returns the files written.
pub fn all(r: &Identification, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let mut figs: Vec<(&str, String, &[SubsetMetric])> = vec![
        (
            "eq12_step1_identification.png",
            "Step 1 (cf. paper Fig. 8): torque-free identification".into(),
            &r.torque_free.sets.identification,
        ),
        (
            "eq12_step2_validation.png",
            "Step 2 (cf. paper Fig. 10): torque-free validation".into(),
            &r.torque_free.sets.validation,
        ),
    ];
    if let Some(d) = &r.disturbance {
        figs.push((
            "eq12_step3_identification.png",
            "Step 3 (cf. paper Fig. 11): disturbance identification".into(),
            &d.sets.identification,
        ));
        figs.push((
            "eq12_step4_validation.png",
            "Step 4 (cf. paper Fig. 16): disturbance validation".into(),
            &d.sets.validation,
        ));
    }
    let det: Vec<SubsetMetric>;
    if let Some(d) = &r.detumble {
        det = d
            .sets
            .identification
            .iter()
            .chain(d.sets.validation.iter())
            .copied()
            .collect();
        figs.push((
            "eq12_detumble.png",
            "Detumble (§6.1): identification and validation stretches".into(),
            &det,
        ));
    }
    let mut out = Vec::new();
    for (name, title, ms) in figs {
        if ms.is_empty() {
            continue;
        }
        let p = dir.join(name);
        eq12_png(&p, &title, ms)?;
        out.push(p);
    }
    Ok(out)
}
