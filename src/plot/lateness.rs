//! The step-lateness histogram of a daemon run (`lateness.csv`, the buckets of
//! [`crate::rt::lateness::LatenessHistogram`]: `lower_ns,upper_ns,count`), on log axes, with
//! its p50, p99 and p99.9 (the bucket holding the value of rank ⌈q·n⌉, as the histogram's
//! own `quantile_ns`).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{draw_legend, legend_line, titled, DrawError, Figure, PlotError, AXIS_COLOURS, FONT};
use super::{LABEL_PX, LIMIT_COLOUR, MARK_COLOUR, TICK_PX};
use crate::record::table::Table;

pub struct Lateness {
    /// `(lower µs, upper µs, count)` per non-empty bucket, the upper bound exclusive (the
    /// file's inclusive one + 1 ns; an overflow bucket's is drawn at twice its lower one).
    pub buckets: Vec<(f64, f64, u64)>,
    pub count: u64,
    /// p50, p99, p99.9 in µs (bucket upper bounds).
    pub quantiles_us: [f64; 3],
}

impl Lateness {
    /// `None` for a histogram with no sample.
    pub fn from_table(t: &Table) -> Result<Option<Lateness>, PlotError> {
        let lo = t.numbers("lower_ns")?;
        let hi = t.numbers("upper_ns")?;
        let n = t.numbers("count")?;
        let mut buckets = Vec::with_capacity(lo.len());
        for i in 0..lo.len() {
            if !(n[i] >= 0.0 && n[i].fract() == 0.0 && lo[i] >= 0.0 && hi[i] >= lo[i]) {
                return Err(PlotError::Input(format!(
                    "{}:{}: not a histogram bucket ({}, {}, {})",
                    crate::record::shown(t.path()),
                    i + 2,
                    lo[i],
                    hi[i],
                    n[i]
                )));
            }
            let upper = if hi[i] >= u64::MAX as f64 {
                2.0 * lo[i]
            } else {
                hi[i]
            };
            buckets.push((lo[i] * 1e-3, (upper + 1.0) * 1e-3, n[i] as u64));
        }
        let count: u64 = buckets.iter().map(|b| b.2).sum();
        if count == 0 {
            return Ok(None);
        }
        let quantile = |q: f64| {
            let rank = ((q * count as f64).ceil() as u64).clamp(1, count);
            let mut seen = 0;
            for &(_, hi, c) in &buckets {
                seen += c;
                if seen >= rank {
                    // the bucket's inclusive upper bound, as `quantile_ns` gives it
                    return hi - 1e-3;
                }
            }
            f64::NAN
        };
        Ok(Some(Lateness {
            quantiles_us: [quantile(0.5), quantile(0.99), quantile(0.999)],
            buckets,
            count,
        }))
    }
}

impl Figure for Lateness {
    fn name(&self) -> &'static str {
        "lateness"
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>
    where
        DB::ErrorType: 'static,
    {
        let x0 = self.buckets.first().map_or(1.0, |b| b.0).max(0.01) / 2.0;
        let x1 = self.buckets.last().map_or(10.0, |b| b.1) * 2.0;
        let ymax = self.buckets.iter().map(|b| b.2).fold(1, u64::max) as f64 * 3.0;
        let area = titled(
            root,
            &format!(
                "Step lateness (wake-up after the step's deadline), {} steps",
                self.count
            ),
        )?;
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .margin_right(30)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d((x0..x1).log_scale(), (0.5..ymax).log_scale())?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(236, 236, 236))
            .x_desc("lateness (µs)")
            .y_desc("steps per bucket")
            .axis_desc_style((FONT, LABEL_PX))
            .label_style((FONT, TICK_PX))
            .x_label_formatter(&super::tick)
            .y_label_formatter(&super::tick)
            .draw()?;
        let fill = AXIS_COLOURS[2];
        chart
            .draw_series(self.buckets.iter().map(|&(lo, hi, c)| {
                Rectangle::new([(lo.max(x0), 0.5), (hi, c as f64)], fill.mix(0.8).filled())
            }))?
            .label("histogram bucket")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], fill.filled()));
        let colours = [MARK_COLOUR, AXIS_COLOURS[0], LIMIT_COLOUR];
        for (k, name) in ["p50", "p99", "p99.9"].iter().enumerate() {
            let v = self.quantiles_us[k];
            chart
                .draw_series(DashedLineSeries::new(
                    [(v, 0.5), (v, ymax)],
                    6,
                    4,
                    colours[k].stroke_width(2),
                ))?
                .label(format!("{name} {v:.1} µs"))
                .legend(legend_line(colours[k]));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    }
}
