//! The pointing error from the truth: the angle between the payload boresight (`bore_x…`,
//! GCRF) and the target's apparent direction seen from the row's position and velocity
//! ([`crate::payload::boresight_error_rad`], [`crate::env::aberration::apparent_star_gcrf`]),
//! in arcseconds on a log axis, with the 30″ requirement (paper §3.2) and the rms from the
//! flight software's convergence (its `modes.csv`) to the end while the star tracker is valid.

use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::run::RunFolder;
use super::{
    decimated, draw_legend, draw_marks, finite_runs, legend_line, log_range, time_axis, titled,
    DrawError, Figure, Mark, PlotError, AXIS_COLOURS, FONT, LABEL_PX, LIMIT_COLOUR, TICK_PX,
};
use crate::record::table::Table;

/// The ADCS pointing requirement, arcsec (paper §3.2: the ADCS brings the target within 30″).
pub const REQUIREMENT_ARCSEC: f64 = 30.0;
const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const MAX_POINTS: usize = 4000;

/// Which rows the rms is taken over.
#[derive(Debug, Clone, PartialEq)]
pub struct RmsWindow {
    /// From this simulation time to the end, s.
    pub from_s: f64,
    /// Why from there ([`RunFolder::pointing_from`], or `"whole run"`).
    pub why: &'static str,
    /// Only rows where the star tracker is valid (`devices.csv` `st_valid` of the latest
    /// devices row at or before the truth row).
    pub tracker_valid_only: bool,
}

/// The error at every truth row and its rms.
pub struct PointingError {
    pub t_s: Vec<f64>,
    pub err_arcsec: Vec<f64>,
    pub window: RmsWindow,
    /// rms over the window, arcsec, and how many rows it holds.
    pub rms_arcsec: f64,
    pub rms_rows: usize,
    /// The largest error in the window, arcsec (NaN when the window is empty or holds a NaN).
    pub max_arcsec: f64,
    pub marks: Vec<Mark>,
}

/// `st_valid` at each time of `t`: that of the latest devices row at or before it (false
/// before the first).
fn tracker_valid_at(devices: &Table, t: &[f64]) -> Result<Vec<bool>, PlotError> {
    let dt = devices.numbers("t_s")?;
    let valid = devices.numbers("st_valid")?;
    let mut k = 0usize;
    let mut out = Vec::with_capacity(t.len());
    for &ti in t {
        while k < dt.len() && dt[k] <= ti + 1e-9 {
            k += 1;
        }
        out.push(k > 0 && valid[k - 1] > 0.5);
    }
    Ok(out)
}

impl PointingError {
    /// `None` without the scenario (the target and the epoch come from it).
    pub fn from_run(run: &RunFolder, truth: &Table) -> Result<Option<PointingError>, PlotError> {
        let Some(loaded) = &run.config else {
            return Ok(None);
        };
        let c = &loaded.config;
        let epoch0 = c.scenario.epoch().map_err(PlotError::Input)?;
        let star = c.payload.target();
        let col = |k: &str| truth.numbers(k);
        let t = col("t_s")?;
        let (x, y, z) = (col("x_m")?, col("y_m")?, col("z_m")?);
        let (vx, vy, vz) = (col("vx_mps")?, col("vy_mps")?, col("vz_mps")?);
        let (bx, by, bz) = (col("bore_x")?, col("bore_y")?, col("bore_z")?);
        let err: Vec<f64> = (0..t.len())
            .map(|i| {
                let epoch = epoch0 + hifitime::Duration::from_seconds(t[i]);
                let dir = crate::env::aberration::apparent_star_gcrf(
                    &star,
                    epoch,
                    Vector3::new(x[i], y[i], z[i]),
                    Vector3::new(vx[i], vy[i], vz[i]),
                );
                let b = Vector3::new(bx[i], by[i], bz[i]);
                // the boresight is already in GCRF: the identity attitude carries it as is
                crate::payload::boresight_error_rad(&nalgebra::UnitQuaternion::identity(), &b, &dir)
                    / ARCSEC
            })
            .collect();
        let window = match run.pointing_from()? {
            Some((from_s, why)) => RmsWindow {
                from_s,
                why,
                tracker_valid_only: run.devices.is_some(),
            },
            None => RmsWindow {
                from_s: t.first().copied().unwrap_or(0.0),
                why: "whole run",
                tracker_valid_only: run.devices.is_some(),
            },
        };
        let valid = match (&run.devices, window.tracker_valid_only) {
            (Some(d), true) => tracker_valid_at(d, &t)?,
            _ => vec![true; t.len()],
        };
        let (mut sum2, mut n) = (0.0, 0usize);
        let mut max = f64::NAN;
        for i in 0..t.len() {
            if t[i] >= window.from_s && valid[i] {
                sum2 += err[i] * err[i];
                n += 1;
                // (not `f64::max`: a NaN error must not vanish from the maximum)
                if n == 1 || err[i] > max || err[i].is_nan() {
                    max = err[i];
                }
                if max.is_nan() {
                    break;
                }
            }
        }
        let idx = decimated(t.len(), MAX_POINTS);
        Ok(Some(PointingError {
            t_s: idx.iter().map(|&i| t[i]).collect(),
            err_arcsec: idx.iter().map(|&i| err[i]).collect(),
            rms_arcsec: if n > 0 {
                (sum2 / n as f64).sqrt()
            } else {
                f64::NAN
            },
            rms_rows: n,
            max_arcsec: max,
            window,
            marks: run.marks()?,
        }))
    }

    /// The one-line summary `adcs-hil plot` prints (the test reads the rms from it).
    pub fn summary(&self) -> String {
        if self.rms_rows == 0 {
            return format!(
                "pointing error: no truth row in the rms window (from t = {:.1} s, {}{})",
                self.window.from_s,
                self.window.why,
                if self.window.tracker_valid_only {
                    ", star tracker valid"
                } else {
                    ""
                }
            );
        }
        format!(
            "pointing error rms {:.3} arcsec over {} truth rows from t = {:.1} s ({}{})",
            self.rms_arcsec,
            self.rms_rows,
            self.window.from_s,
            self.window.why,
            if self.window.tracker_valid_only {
                ", star tracker valid"
            } else {
                ""
            }
        )
    }
}

impl Figure for PointingError {
    fn name(&self) -> &'static str {
        "pointing_error"
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>
    where
        DB::ErrorType: 'static,
    {
        let t_end = self.t_s.last().copied().unwrap_or(1.0);
        let (scale, xlabel) = time_axis(t_end);
        let t: Vec<f64> = self.t_s.iter().map(|t| t / scale).collect();
        let y = log_range(
            self.err_arcsec
                .iter()
                .copied()
                .chain([REQUIREMENT_ARCSEC, self.rms_arcsec]),
            1e-2,
        );
        let area = titled(
            root,
            "Pointing error: payload boresight to the target (truth)",
        )?;
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .margin_right(30)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end / scale, (y.0..y.1).log_scale())?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(236, 236, 236))
            .x_desc(xlabel)
            .y_desc("boresight error (arcsec)")
            .axis_desc_style((FONT, LABEL_PX))
            .label_style((FONT, TICK_PX))
            .x_label_formatter(&super::tick)
            .y_label_formatter(&super::tick)
            .draw()?;
        draw_marks(&mut chart, &self.marks, scale, y)?;
        let colour = AXIS_COLOURS[2];
        for (k, run) in finite_runs(&t, &self.err_arcsec).into_iter().enumerate() {
            let s = chart.draw_series(LineSeries::new(run, colour.stroke_width(1)))?;
            if k == 0 {
                s.label("error").legend(legend_line(colour));
            }
        }
        let x0 = 0.0;
        let x1 = t_end / scale;
        chart
            .draw_series(LineSeries::new(
                [(x0, REQUIREMENT_ARCSEC), (x1, REQUIREMENT_ARCSEC)],
                LIMIT_COLOUR.stroke_width(2),
            ))?
            .label("requirement 30″")
            .legend(legend_line(LIMIT_COLOUR));
        if self.rms_arcsec.is_finite() {
            let c = AXIS_COLOURS[0];
            let from = self.window.from_s / scale;
            chart
                .draw_series(LineSeries::new(
                    [(from, self.rms_arcsec), (x1, self.rms_arcsec)],
                    c.stroke_width(2),
                ))?
                .label(format!(
                    "rms {:.2}″ (t ≥ {:.0} s{})",
                    self.rms_arcsec,
                    self.window.from_s,
                    if self.window.tracker_valid_only {
                        ", tracker valid"
                    } else {
                        ""
                    }
                ))
                .legend(legend_line(c));
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        Ok(())
    }
}
