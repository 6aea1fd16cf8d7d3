//! The magnetorquer dipoles (`devices.csv` `mtq_*_dipole_am2`, the rods' actual dipole, and
//! `mtq_*_cmd_am2`, what was commanded) against the rods' `max_dipole_am2`.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    decimated, draw_legend, draw_marks, finite_range, finite_runs, legend_line, padded, time_axis,
    titled, DrawError, Figure, Mark, PlotError, AXIS_COLOURS, FONT, LABEL_PX, LIMIT_COLOUR,
    TICK_PX,
};
use crate::config::Config;
use crate::record::table::Table;

const MAX_POINTS: usize = 4000;
const RODS: [&str; 3] = ["mtq_x", "mtq_y", "mtq_z"];

pub struct Torquers {
    pub t_s: Vec<f64>,
    /// Actual dipole per rod, A·m².
    pub dipole_am2: [Vec<f64>; 3],
    /// Each rod's `max_dipole_am2`.
    pub limit_am2: Option<[f64; 3]>,
    pub marks: Vec<Mark>,
}

impl Torquers {
    pub fn from_devices(
        d: &Table,
        config: Option<&Config>,
        marks: Vec<Mark>,
    ) -> Result<Torquers, PlotError> {
        let t = d.numbers("t_s")?;
        let idx = decimated(t.len(), MAX_POINTS);
        let mut dipole_am2: [Vec<f64>; 3] = Default::default();
        for (k, r) in RODS.iter().enumerate() {
            let v = d.numbers(&format!("{r}_dipole_am2"))?;
            dipole_am2[k] = idx.iter().map(|&i| v[i]).collect();
        }
        let limit_am2 = config.map(|c| c.devices.magnetorquers().map(|(_, m)| m.max_dipole_am2));
        Ok(Torquers {
            t_s: idx.iter().map(|&i| t[i]).collect(),
            dipole_am2,
            limit_am2,
            marks,
        })
    }
}

impl Figure for Torquers {
    fn name(&self) -> &'static str {
        "torquers"
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>
    where
        DB::ErrorType: 'static,
    {
        let t_end = self.t_s.last().copied().unwrap_or(1.0);
        let (scale, xlabel) = time_axis(t_end);
        let t: Vec<f64> = self.t_s.iter().map(|t| t / scale).collect();
        let lim = self.limit_am2.into_iter().flatten().flat_map(|l| [l, -l]);
        let y = padded(
            finite_range(self.dipole_am2.iter().flatten().copied().chain(lim))
                .unwrap_or((-1.0, 1.0)),
            0.08,
        );
        let area = titled(root, "Magnetorquer dipoles (actual, per rod)")?;
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .margin_right(30)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end / scale, y.0..y.1)?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(236, 236, 236))
            .x_desc(xlabel)
            .y_desc("dipole (A·m²)")
            .axis_desc_style((FONT, LABEL_PX))
            .label_style((FONT, TICK_PX))
            .x_label_formatter(&super::tick)
            .y_label_formatter(&super::tick)
            .draw()?;
        draw_marks(&mut chart, &self.marks, scale, y)?;
        for k in 0..3 {
            let colour = AXIS_COLOURS[k];
            for (j, run) in finite_runs(&t, &self.dipole_am2[k]).into_iter().enumerate() {
                let s = chart.draw_series(LineSeries::new(run, colour.stroke_width(1)))?;
                if j == 0 {
                    s.label(RODS[k]).legend(legend_line(colour));
                }
            }
        }
        if let Some(l) = self.limit_am2 {
            // one line per distinct limit, naming the rods it bounds
            let mut done: Vec<f64> = Vec::new();
            for (k, v) in l.iter().enumerate() {
                if done.contains(v) {
                    continue;
                }
                done.push(*v);
                let rods: Vec<usize> = (0..3).filter(|j| l[*j] == *v).collect();
                let colour = if rods.len() == 1 {
                    AXIS_COLOURS[k]
                } else {
                    LIMIT_COLOUR
                };
                let names: Vec<&str> = rods.iter().map(|j| RODS[*j]).collect();
                for sign in [1.0, -1.0] {
                    let s = chart.draw_series(DashedLineSeries::new(
                        [(0.0, sign * v), (t_end / scale, sign * v)],
                        8,
                        5,
                        colour.stroke_width(2),
                    ))?;
                    if sign > 0.0 {
                        s.label(format!("limit ±{v} A·m² ({})", names.join(", ")))
                            .legend(legend_line(colour));
                    }
                }
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    }
}
