//! The disturbance-torque budget of the run's scenario, as the paper's Figure 13 shows
//! PicSat's: the magnitude of each term `K_dst ⊙ T_i` of eq. 13 over time (log axis), its rms
//! and maximum in the legend. Computed as `adcs-hil simulate --torque-budget` does
//! ([`crate::dynamics::torque_budget::run_observed`]: the scenario's plant flown open loop,
//! actuators idle, over the recorded run's duration), not from the recorded attitude.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    decimated, draw_legend, legend_line, log_range, time_axis, titled, DrawError, Figure,
    PlotError, AXIS_COLOURS, FONT, LABEL_PX, MARK_COLOUR, TICK_PX,
};
use crate::config::LoadedConfig;
use crate::dynamics::torque_budget::{self, TorqueBudget, TERM_NAMES};

const MAX_POINTS: usize = 3000;

pub struct Budget {
    pub t_s: Vec<f64>,
    /// ‖K ⊙ T_i‖ per term ([`TERM_NAMES`] order) then the total, N·m.
    pub norms_nm: [Vec<f64>; 5],
    pub budget: TorqueBudget,
}

impl Budget {
    /// Flies the scenario open loop for `duration_s`.
    pub fn compute(loaded: &LoadedConfig, duration_s: f64) -> Result<Budget, PlotError> {
        let (_, mut plant) = crate::scenario::build_loaded(loaded, duration_s)
            .map_err(|e| PlotError::Input(format!("the torque budget's plant: {e}")))?;
        let mut t_s = Vec::new();
        let mut norms: [Vec<f64>; 5] = Default::default();
        let budget = torque_budget::run_observed(&mut plant, duration_s, |t_ns, terms| {
            t_s.push(crate::time::s_from_ns(t_ns));
            for (k, v) in terms.iter().enumerate() {
                norms[k].push(v.norm());
            }
        })
        .ok_or_else(|| PlotError::Input("the scenario's plant has no environment model".into()))?
        .map_err(|f| PlotError::Input(format!("the torque budget's plant stopped: {f}")))?;
        let idx = decimated(t_s.len(), MAX_POINTS);
        Ok(Budget {
            t_s: idx.iter().map(|&i| t_s[i]).collect(),
            norms_nm: [0, 1, 2, 3, 4].map(|k| idx.iter().map(|&i| norms[k][i]).collect()),
            budget,
        })
    }

    pub fn summary(&self) -> String {
        let terms: Vec<String> = (0..4)
            .map(|k| {
                format!(
                    "{} rms {:.3e} N·m",
                    TERM_NAMES[k], self.budget.terms[k].rms_nm
                )
            })
            .collect();
        format!(
            "torque budget over {:.0} s ({} samples): {}; total rms {:.3e} N·m",
            self.budget.duration_s,
            self.budget.samples,
            terms.join(", "),
            self.budget.total.rms_nm
        )
    }
}

impl Figure for Budget {
    fn name(&self) -> &'static str {
        "torque_budget"
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>
    where
        DB::ErrorType: 'static,
    {
        let t_end = self.t_s.last().copied().unwrap_or(1.0);
        let (scale, xlabel) = time_axis(t_end);
        let t: Vec<f64> = self.t_s.iter().map(|t| t / scale).collect();
        let y = log_range(self.norms_nm.iter().flatten().copied(), 1e-12);
        let area = titled(
            root,
            "Disturbance torques |K_dst ⊙ T| (eq. 13), open loop, actuators idle",
        )?;
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .margin_right(30)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end / scale, (y.0..y.1 * 30.0).log_scale())?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(236, 236, 236))
            .x_desc(xlabel)
            .y_desc("torque (N·m)")
            .axis_desc_style((FONT, LABEL_PX))
            .label_style((FONT, TICK_PX))
            .x_label_formatter(&super::tick)
            .y_label_formatter(&super::tick)
            .draw()?;
        let colours = [
            AXIS_COLOURS[0],
            AXIS_COLOURS[1],
            AXIS_COLOURS[2],
            RGBColor(204, 121, 167),
            MARK_COLOUR,
        ];
        for k in 0..5 {
            let name = if k < 4 { TERM_NAMES[k] } else { "total T_dst" };
            let s = if k < 4 {
                &self.budget.terms[k]
            } else {
                &self.budget.total
            };
            let pts: Vec<(f64, f64)> = t
                .iter()
                .zip(&self.norms_nm[k])
                .filter(|(_, v)| **v > 0.0 && v.is_finite())
                .map(|(a, b)| (*a, *b))
                .collect();
            chart
                .draw_series(LineSeries::new(pts, colours[k].stroke_width(1)))?
                .label(format!(
                    "{name}: rms {:.2e}, max {:.2e}",
                    s.rms_nm, s.max_nm
                ))
                .legend(legend_line(colours[k]));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    }
}
