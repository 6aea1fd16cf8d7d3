//! The reaction wheels against their limits: the true rotor speeds (`devices.csv`
//! `rw_*_speed_true_radps`, rpm) and the stored momenta (`truth.csv` `h1_nms…`, mN·m·s), with
//! the capacity `max_momentum_nms` and the speed it means, `h_max / J_rotor` (the scenario's).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    decimated, draw_legend, draw_marks, finite_range, finite_runs, legend_line, padded, time_axis,
    DrawError, Figure, Mark, PlotError, AXIS_COLOURS, FONT, LABEL_PX, LIMIT_COLOUR, TICK_PX,
};
use crate::config::Config;
use crate::record::table::Table;

const RPM: f64 = std::f64::consts::PI / 30.0;
const MAX_POINTS: usize = 3000;
const WHEELS: [&str; 3] = ["rw_x", "rw_y", "rw_z"];

/// One panel: a time series per wheel and a symmetric limit.
pub struct Panel {
    pub t_s: Vec<f64>,
    pub values: [Vec<f64>; 3],
    /// ± this, per wheel (the same for identical wheels: drawn once then).
    pub limit: Option<[f64; 3]>,
    pub y_desc: &'static str,
    /// Unit of the values (the limit's label).
    pub unit: &'static str,
    pub title: &'static str,
}

pub struct Wheels {
    pub speed: Option<Panel>,
    pub momentum: Option<Panel>,
    pub marks: Vec<Mark>,
}

impl Wheels {
    /// From whichever of the two files there is; `None` with neither.
    pub fn from_run(
        truth: Option<&Table>,
        devices: Option<&Table>,
        config: Option<&Config>,
        marks: Vec<Mark>,
    ) -> Result<Option<Wheels>, PlotError> {
        let wheels = config.map(|c| c.devices.wheels());
        let speed = match devices {
            Some(d) => {
                let t = d.numbers("t_s")?;
                let idx = decimated(t.len(), MAX_POINTS);
                let mut values: [Vec<f64>; 3] = Default::default();
                for (k, w) in WHEELS.iter().enumerate() {
                    let v = d.numbers(&format!("{w}_speed_true_radps"))?;
                    values[k] = idx.iter().map(|&i| v[i] / RPM).collect();
                }
                Some(Panel {
                    t_s: idx.iter().map(|&i| t[i]).collect(),
                    values,
                    limit: wheels.map(|w| {
                        [0, 1, 2].map(|k| w[k].1.max_momentum_nms / w[k].1.rotor_inertia_kgm2 / RPM)
                    }),
                    y_desc: "rotor speed (rpm)",
                    unit: "rpm",
                    title: "Wheel speeds (true), limit h_max / J_rotor",
                })
            }
            None => None,
        };
        let momentum = match truth {
            Some(tr) => {
                let t = tr.numbers("t_s")?;
                let idx = decimated(t.len(), MAX_POINTS);
                let mut values: [Vec<f64>; 3] = Default::default();
                for (k, values) in values.iter_mut().enumerate() {
                    let v = tr.numbers(&format!("h{}_nms", k + 1))?;
                    *values = idx.iter().map(|&i| v[i] * 1e3).collect();
                }
                Some(Panel {
                    t_s: idx.iter().map(|&i| t[i]).collect(),
                    values,
                    limit: wheels.map(|w| [0, 1, 2].map(|k| w[k].1.max_momentum_nms * 1e3)),
                    y_desc: "momentum (mN·m·s)",
                    unit: "mN·m·s",
                    title: "Wheel momenta (truth), capacity h_max",
                })
            }
            None => None,
        };
        Ok((speed.is_some() || momentum.is_some()).then_some(Wheels {
            speed,
            momentum,
            marks,
        }))
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    marks: &[Mark],
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    let t_end = p.t_s.last().copied().unwrap_or(1.0);
    let (scale, xlabel) = time_axis(t_end);
    let t: Vec<f64> = p.t_s.iter().map(|t| t / scale).collect();
    let lim = p.limit.iter().flatten().copied().flat_map(|l| [l, -l]);
    let y = padded(
        finite_range(p.values.iter().flatten().copied().chain(lim)).unwrap_or((-1.0, 1.0)),
        0.08,
    );
    let mut chart = ChartBuilder::on(area)
        .caption(p.title, (FONT, LABEL_PX + 2))
        .margin(10)
        .margin_right(30)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..t_end / scale, y.0..y.1)?;
    chart
        .configure_mesh()
        .light_line_style(RGBColor(236, 236, 236))
        .x_desc(xlabel)
        .y_desc(p.y_desc)
        .axis_desc_style((FONT, LABEL_PX))
        .label_style((FONT, TICK_PX))
        .x_label_formatter(&super::tick)
        .y_label_formatter(&super::tick)
        .draw()?;
    draw_marks(&mut chart, marks, scale, y)?;
    for k in 0..3 {
        let colour = AXIS_COLOURS[k];
        for (j, run) in finite_runs(&t, &p.values[k]).into_iter().enumerate() {
            let s = chart.draw_series(LineSeries::new(run, colour.stroke_width(1)))?;
            if j == 0 {
                s.label(WHEELS[k]).legend(legend_line(colour));
            }
        }
    }
    if let Some(l) = p.limit {
        let same = l.iter().all(|v| *v == l[0]);
        for (k, v) in l.iter().enumerate() {
            if same && k > 0 {
                break;
            }
            let style = if same { LIMIT_COLOUR } else { AXIS_COLOURS[k] };
            for sign in [1.0, -1.0] {
                let s = chart.draw_series(DashedLineSeries::new(
                    [(0.0, sign * v), (t_end / scale, sign * v)],
                    8,
                    5,
                    style.stroke_width(2),
                ))?;
                if sign > 0.0 {
                    s.label(format!("limit ±{v:.0} {}", p.unit))
                        .legend(legend_line(style));
                }
            }
        }
    }
    draw_legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
    Ok(())
}

impl Figure for Wheels {
    fn name(&self) -> &'static str {
        "wheels"
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>
    where
        DB::ErrorType: 'static,
    {
        let panels: Vec<&Panel> = [&self.speed, &self.momentum]
            .into_iter()
            .flatten()
            .collect();
        let areas = root.split_evenly((panels.len(), 1));
        for (a, p) in areas.iter().zip(panels) {
            draw_panel(a, p, &self.marks)?;
        }
        Ok(())
    }
}
