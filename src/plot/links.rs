//! Per-link traffic of a daemon run from its wire capture (`wire.pcapng`, read with
//! [`crate::pcapng::reader`]): frames per simulated second in and out on every link that
//! carried any, and the errors: frames in whose header does not parse (length, CRC, version,
//! flags: the protocol's `Repr::parse`) and error replies out (`Kind::Error`). Binned on the
//! simulation time of each packet's comment. CAN frames are counted, not classified (ISO-TP
//! segments carry no header of their own).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    draw_legend, legend_line, time_axis, DrawError, Figure, PlotError, AXIS_COLOURS, FONT,
    LABEL_PX, TICK_PX,
};
use crate::pcapng::{reader, Direction};
use iadcs_protocol::Kind;

/// One link's counts per bin.
pub struct LinkSeries {
    pub name: String,
    pub frames_in: Vec<u64>,
    pub frames_out: Vec<u64>,
    /// Frames in that did not parse.
    pub bad_in: Vec<u64>,
    /// Error replies out.
    pub errors_out: Vec<u64>,
}

pub struct Links {
    /// Bin width, simulated seconds; bin `k` covers `[k·w, (k+1)·w)`.
    pub bin_s: f64,
    /// The last packet's simulation time, s (the last bin ends there).
    pub t_end_s: f64,
    pub links: Vec<LinkSeries>,
    /// Totals over the run (every link), for the summary line.
    pub frames: u64,
    pub bad_in: u64,
    pub errors_out: u64,
}

/// What a frame is, from its bytes on interface `name`: `(parsed, kind)`.
fn classify(name: &str, data: &[u8]) -> (bool, Option<Kind>) {
    match name {
        "unit-udp" | "control-udp" => {
            // the synthetic IPv4 (20 bytes) and UDP (8) headers of `pcapng::ipv4_udp`
            let Some(d) = data.get(28..) else {
                return (false, None);
            };
            match iadcs_protocol::udp::Repr::parse(&iadcs_protocol::udp::Packet::new_unchecked(d)) {
                Ok(r) => (true, Some(r.kind)),
                Err(_) => (false, None),
            }
        }
        "serial" => {
            match iadcs_protocol::uart::Repr::parse(&iadcs_protocol::uart::Frame::new_unchecked(
                data,
            )) {
                Ok(r) => (true, Some(r.kind)),
                Err(_) => (false, None),
            }
        }
        _ => (true, None),
    }
}

/// A bin width of 1, 2 or 5 × 10^k s giving at most ~200 bins over `span_s`.
fn bin_width(span_s: f64) -> f64 {
    let raw = (span_s / 200.0).max(0.1);
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|w| *w >= raw)
        .unwrap_or(10.0 * p)
}

impl Links {
    /// `path` names the capture in errors. `None` when it holds no packet with a time.
    pub fn from_capture(path: &str, bytes: &[u8]) -> Result<Option<Links>, PlotError> {
        let cap = reader::read(bytes).map_err(|error| PlotError::Capture {
            path: path.to_string(),
            error,
        })?;
        let t_end = cap
            .packets
            .iter()
            .filter_map(|p| p.sim_ns)
            .fold(None, |m: Option<i64>, t| Some(m.map_or(t, |m| m.max(t))));
        let Some(t_end) = t_end else {
            return Ok(None);
        };
        let bin_s = bin_width(t_end as f64 * 1e-9);
        let nbins = (t_end as f64 * 1e-9 / bin_s) as usize + 1;
        let mut links: Vec<LinkSeries> = cap
            .interfaces
            .iter()
            .map(|n| LinkSeries {
                name: n.clone(),
                frames_in: vec![0; nbins],
                frames_out: vec![0; nbins],
                bad_in: vec![0; nbins],
                errors_out: vec![0; nbins],
            })
            .collect();
        let (mut frames, mut bad, mut errs) = (0, 0, 0);
        for p in &cap.packets {
            let Some(t) = p.sim_ns else { continue };
            let k = ((t.max(0) as f64 * 1e-9 / bin_s) as usize).min(nbins - 1);
            let l = &mut links[p.iface as usize];
            let (parsed, kind) = classify(&l.name, p.data);
            frames += 1;
            match p.dir {
                Some(Direction::In) => {
                    l.frames_in[k] += 1;
                    if !parsed {
                        l.bad_in[k] += 1;
                        bad += 1;
                    }
                }
                Some(Direction::Out) => {
                    l.frames_out[k] += 1;
                    if kind == Some(Kind::Error) {
                        l.errors_out[k] += 1;
                        errs += 1;
                    }
                }
                None => {}
            }
        }
        links.retain(|l| l.frames_in.iter().chain(&l.frames_out).any(|c| *c > 0));
        Ok(Some(Links {
            bin_s,
            t_end_s: t_end as f64 * 1e-9,
            links,
            frames,
            bad_in: bad,
            errors_out: errs,
        }))
    }

    pub fn summary(&self) -> String {
        let per: Vec<String> = self
            .links
            .iter()
            .map(|l| {
                format!(
                    "{} {} in / {} out",
                    l.name,
                    l.frames_in.iter().sum::<u64>(),
                    l.frames_out.iter().sum::<u64>()
                )
            })
            .collect();
        format!(
            "links: {} frames ({}); {} bad frames in, {} error replies out",
            self.frames,
            per.join(", "),
            self.bad_in,
            self.errors_out
        )
    }
}

impl Figure for Links {
    fn name(&self) -> &'static str {
        "links"
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>
    where
        DB::ErrorType: 'static,
    {
        let nbins = self.links.first().map_or(1, |l| l.frames_in.len());
        let t_end = self.t_end_s;
        let (scale, xlabel) = time_axis(t_end);
        let (top, bottom) = root.split_vertically(SIZE_TOP);
        // rates
        // the last bin may be cut short by the run's end
        let width = |k: usize| (self.t_end_s - k as f64 * self.bin_s).clamp(1e-9, self.bin_s);
        let rate = |k: usize, c: u64| c as f64 / width(k);
        let x = |k: usize| (k as f64 * self.bin_s + width(k) / 2.0) / scale;
        // a last bin under half a bin wide is left out of the rates (too few frames to say)
        let shown = if nbins > 1 && width(nbins - 1) < self.bin_s / 2.0 {
            nbins - 1
        } else {
            nbins
        };
        let ymax = self
            .links
            .iter()
            .flat_map(|l| [&l.frames_in, &l.frames_out])
            .flat_map(|v| v.iter().take(shown).enumerate())
            .map(|(k, c)| rate(k, *c))
            .fold(1.0, f64::max)
            * 1.25;
        let mut chart = ChartBuilder::on(&top)
            .caption(
                format!(
                    "Frames per simulated second, per link ({:.0} s bins)",
                    self.bin_s
                ),
                (FONT, LABEL_PX + 4),
            )
            .margin(10)
            .margin_right(30)
            .margin_right(30)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end / scale, 0.0..ymax)?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(236, 236, 236))
            .x_desc(xlabel)
            .y_desc("frames/s")
            .axis_desc_style((FONT, LABEL_PX))
            .label_style((FONT, TICK_PX))
            .x_label_formatter(&super::tick)
            .y_label_formatter(&super::tick)
            .draw()?;
        for (i, l) in self.links.iter().enumerate() {
            let colour = AXIS_COLOURS[i % 3];
            for (dir, counts, dashed) in [("in", &l.frames_in, false), ("out", &l.frames_out, true)]
            {
                let pts: Vec<(f64, f64)> = counts
                    .iter()
                    .take(shown)
                    .enumerate()
                    .map(|(k, c)| (x(k), rate(k, *c)))
                    .collect();
                let label = format!("{} {dir}", l.name);
                if dashed {
                    chart
                        .draw_series(DashedLineSeries::new(pts, 6, 4, colour.stroke_width(2)))?
                        .label(label)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(1))
                        });
                } else {
                    chart
                        .draw_series(LineSeries::new(pts, colour.mix(0.6).stroke_width(4)))?
                        .label(label)
                        .legend(move |(x, y)| {
                            PathElement::new(
                                vec![(x, y), (x + 20, y)],
                                colour.mix(0.6).stroke_width(5),
                            )
                        });
                }
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
        // errors
        let emax = self
            .links
            .iter()
            .flat_map(|l| l.bad_in.iter().chain(&l.errors_out))
            .copied()
            .fold(0, u64::max)
            .max(1) as f64
            * 1.25;
        let mut chart = ChartBuilder::on(&bottom)
            .caption(
                format!(
                    "Errors: {} bad frames in, {} error replies out",
                    self.bad_in, self.errors_out
                ),
                (FONT, LABEL_PX + 2),
            )
            .margin(10)
            .margin_right(30)
            .margin_right(30)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end / scale, 0.0..emax)?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(236, 236, 236))
            .x_desc(xlabel)
            .y_desc("per bin")
            .axis_desc_style((FONT, LABEL_PX))
            .label_style((FONT, TICK_PX))
            .x_label_formatter(&super::tick)
            .y_label_formatter(&super::tick)
            .draw()?;
        for (i, l) in self.links.iter().enumerate() {
            let colour = AXIS_COLOURS[i % 3];
            for (what, counts) in [("bad in", &l.bad_in), ("error replies", &l.errors_out)] {
                let pts: Vec<(f64, f64)> = counts
                    .iter()
                    .enumerate()
                    .map(|(k, c)| (x(k), *c as f64))
                    .collect();
                let style = if what == "bad in" {
                    colour.stroke_width(2)
                } else {
                    colour.mix(0.5).stroke_width(4)
                };
                chart
                    .draw_series(LineSeries::new(pts, style))?
                    .label(format!("{} {what}", l.name))
                    .legend(legend_line(colour));
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    }
}

/// Height of the rates panel, px (the errors panel takes the rest).
const SIZE_TOP: u32 = 380;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pcapng::{ipv4_udp, PcapngWriter, LINKTYPE_IPV4};
    use iadcs_protocol::udp::Repr;
    use iadcs_protocol::CommandId;

    /// A unit-UDP frame of `kind` at `t_s`, inside its IPv4/UDP header.
    fn frame(kind: Kind, payload: &[u8]) -> Vec<u8> {
        let repr = Repr {
            kind,
            sim: false,
            seq: 7,
            sim_time_ns: 0,
            id: CommandId {
                group: 0xAA,
                cmd: 0x31,
            },
        };
        let mut f = vec![0u8; 256];
        let n = repr.emit(payload, &mut f).unwrap();
        f.truncate(n);
        let a = "127.0.0.1:5000".parse().unwrap();
        let mut out = Vec::new();
        ipv4_udp(a, a, &f, &mut out);
        out
    }

    #[test]
    fn counts_frames_per_bin_bad_frames_in_and_error_replies_out() {
        let mut w = PcapngWriter::new(Vec::new(), "test").unwrap();
        w.interface(LINKTYPE_IPV4, "unit-udp").unwrap();
        w.interface(LINKTYPE_IPV4, "control-udp").unwrap();
        let s = 1_000_000_000i64;
        let ok = frame(Kind::Request, &[]);
        let mut bad = ok.clone();
        let last = bad.len() - 1;
        bad[last] ^= 0xFF; // CRC
        let err = frame(Kind::Error, &[1, 0, 0]);
        for k in 0..300 {
            w.packet(0, 0, k * s, Direction::In, &ok).unwrap();
            w.packet(0, 0, k * s, Direction::Out, &frame(Kind::Response, &[]))
                .unwrap();
        }
        w.packet(0, 0, 10 * s, Direction::In, &bad).unwrap();
        w.packet(0, 0, 250 * s, Direction::Out, &err).unwrap();
        let file = w.into_inner();
        let l = Links::from_capture("wire.pcapng", &file).unwrap().unwrap();
        assert_eq!(l.bin_s, 2.0); // 299 s / 200 bins → 1.5 s, rounded up to 2
        assert_eq!(l.links.len(), 1, "the control link carried nothing");
        let u = &l.links[0];
        assert_eq!(u.frames_in.iter().sum::<u64>(), 301);
        assert_eq!(u.frames_out.iter().sum::<u64>(), 301);
        assert_eq!(u.frames_in[0], 2);
        assert_eq!(u.frames_in[5], 3, "two good, one bad at 10 s");
        assert_eq!(u.bad_in[5], 1);
        assert_eq!(u.errors_out[125], 1);
        assert_eq!((l.bad_in, l.errors_out, l.frames), (1, 1, 602));
        assert!(l.summary().contains("1 bad frames in, 1 error replies out"));
    }
}
