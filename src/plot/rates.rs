//! The body rate from the truth (`wx_radps…`, ω of A in A): its norm on a log axis with the
//! mode changes marked (as the paper's Figures 19-20 show PicSat's), and each axis.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    decimated, draw_legend, draw_marks, finite_runs, legend_line, log_range, padded, time_axis,
    titled, DrawError, Figure, Mark, PlotError, AXIS_COLOURS, FONT, LABEL_PX, TICK_PX,
};
use crate::record::table::Table;

const DEG: f64 = std::f64::consts::PI / 180.0;
const MAX_POINTS: usize = 4000;

/// ω in deg/s, per axis, at the truth rows (decimated).
pub struct Rates {
    pub t_s: Vec<f64>,
    pub w_degps: [Vec<f64>; 3],
    pub marks: Vec<Mark>,
}

impl Rates {
    pub fn from_truth(truth: &Table, marks: Vec<Mark>) -> Result<Rates, PlotError> {
        let t = truth.numbers("t_s")?;
        let w = [
            truth.numbers("wx_radps")?,
            truth.numbers("wy_radps")?,
            truth.numbers("wz_radps")?,
        ];
        let idx = decimated(t.len(), MAX_POINTS);
        Ok(Rates {
            t_s: idx.iter().map(|&i| t[i]).collect(),
            w_degps: [0, 1, 2].map(|k| idx.iter().map(|&i| w[k][i] / DEG).collect()),
            marks,
        })
    }

    pub fn norm_degps(&self) -> Vec<f64> {
        (0..self.t_s.len())
            .map(|i| {
                let [x, y, z] = [0, 1, 2].map(|k| self.w_degps[k][i]);
                (x * x + y * y + z * z).sqrt()
            })
            .collect()
    }

    fn t_end(&self) -> f64 {
        self.t_s.last().copied().unwrap_or(1.0)
    }
}

/// `rate_norm`: |ω| (deg/s, log axis) with the mode changes.
pub struct RateNorm<'a>(pub &'a Rates);

impl Figure for RateNorm<'_> {
    fn name(&self) -> &'static str {
        "rate_norm"
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>
    where
        DB::ErrorType: 'static,
    {
        let r = self.0;
        let norm = r.norm_degps();
        let (scale, xlabel) = time_axis(r.t_end());
        let t: Vec<f64> = r.t_s.iter().map(|t| t / scale).collect();
        let y = log_range(norm.iter().copied(), 1e-5);
        let area = titled(root, "Body rate norm |ω| (truth), mode changes marked")?;
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .margin_right(30)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..r.t_end() / scale, (y.0..y.1).log_scale())?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(236, 236, 236))
            .x_desc(xlabel)
            .y_desc("|ω| (deg/s)")
            .axis_desc_style((FONT, LABEL_PX))
            .label_style((FONT, TICK_PX))
            .x_label_formatter(&super::tick)
            .y_label_formatter(&super::tick)
            .draw()?;
        draw_marks(&mut chart, &r.marks, scale, y)?;
        let colour = AXIS_COLOURS[2];
        for (k, run) in finite_runs(&t, &norm).into_iter().enumerate() {
            let s = chart.draw_series(LineSeries::new(run, colour.stroke_width(1)))?;
            if k == 0 {
                s.label("|ω|").legend(legend_line(colour));
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        Ok(())
    }
}

/// `rates_axes`: ω_x, ω_y, ω_z (deg/s) in the principal axes A.
pub struct RateAxes<'a>(pub &'a Rates);

impl Figure for RateAxes<'_> {
    fn name(&self) -> &'static str {
        "rates_axes"
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>
    where
        DB::ErrorType: 'static,
    {
        let r = self.0;
        let (scale, xlabel) = time_axis(r.t_end());
        let t: Vec<f64> = r.t_s.iter().map(|t| t / scale).collect();
        let y = padded(
            super::finite_range(r.w_degps.iter().flatten().copied()).unwrap_or((-1.0, 1.0)),
            0.05,
        );
        let area = titled(root, "Body rate per axis (truth, principal axes A)")?;
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .margin_right(30)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..r.t_end() / scale, y.0..y.1)?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(236, 236, 236))
            .x_desc(xlabel)
            .y_desc("ω (deg/s)")
            .axis_desc_style((FONT, LABEL_PX))
            .label_style((FONT, TICK_PX))
            .x_label_formatter(&super::tick)
            .y_label_formatter(&super::tick)
            .draw()?;
        draw_marks(&mut chart, &r.marks, scale, y)?;
        for (k, name) in ["ω_x", "ω_y", "ω_z"].iter().enumerate() {
            let colour = AXIS_COLOURS[k];
            for (j, run) in finite_runs(&t, &r.w_degps[k]).into_iter().enumerate() {
                let s = chart.draw_series(LineSeries::new(run, colour.stroke_width(1)))?;
                if j == 0 {
                    s.label(*name).legend(legend_line(colour));
                }
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    }
}
