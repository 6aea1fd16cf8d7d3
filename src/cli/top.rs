//! `adcs-hil top`: a live view of a running daemon over its control port (protocol SPEC §7),
//! refreshed about four times a second: sim time, real-time factor, clock and run state, the
//! unit's mode, |ω| and pointing error, lateness, each link's counters and the active faults.
//! Keys pause and resume, step, inject a fault from a menu and clear every fault.
//!
//! It reads the daemon with `ctl`'s client ([`super::ctl::Client`], [`super::ctl::Snapshot`]):
//! the same requests `adcs-hil ctl status` makes. When the daemon stops answering it restores
//! the terminal and says so.

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use iadcs_protocol::sim::{self, Command as C, Response as R};
use ratatui::crossterm::event::{self, Event, KeyCode, KeyEventKind, KeyModifiers};
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::{Block, Borders, Cell, Clear, Paragraph, Row, Table};
use ratatui::Frame;

use super::ctl::{device_kind, fault_kind, Client, Refused, Snapshot, LINK_NAMES};

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Keys:\n  p  pause / resume        s  step (--step N steps)\n  f  inject a fault (menu: its number injects, Esc closes)\n  c  clear every fault     q  quit (also Esc, Ctrl-C)\n\nExample:\n  adcs-hil run hil-config/picsat.toml --clock realtime --control-udp 127.0.0.1:47001 &\n  adcs-hil top --control 127.0.0.1:47001"
)]
pub struct Args {
    /// The daemon's control port (as `adcs-hil ctl --control`).
    #[arg(long, default_value = "127.0.0.1:47001", value_name = "ADDR:PORT")]
    pub control: SocketAddr,
    /// Seconds between refreshes.
    #[arg(long, default_value_t = 0.25)]
    pub refresh: f64,
    /// Seconds to wait for a reply before deciding the daemon is gone.
    #[arg(long, default_value_t = 2.0)]
    pub timeout: f64,
    /// Steps one `s` takes (the view waits for them: in a paced mode, N steps of wall time).
    #[arg(long, default_value_t = 1)]
    pub step: u32,
}

/// One entry of the fault menu: what `adcs-hil ctl fault inject` would be given.
struct MenuFault {
    label: &'static str,
    device: &'static str,
    index: u8,
    kind: &'static str,
    params: [f32; 4],
}

/// The fault menu (SPEC §7 fault table; parameters in its units).
const MENU: &[MenuFault] = &[
    MenuFault {
        label: "gyro 1: bias step 0.001 rad/s on x",
        device: "gyro",
        index: 0,
        kind: "BiasStep",
        params: [0.001, 0.0, 0.0, 0.0],
    },
    MenuFault {
        label: "gyro 2: dropout",
        device: "gyro",
        index: 1,
        kind: "Dropout",
        params: [0.0; 4],
    },
    MenuFault {
        label: "magnetometer: noise x 10",
        device: "magnetometer",
        index: 0,
        kind: "NoiseScale",
        params: [10.0, 0.0, 0.0, 0.0],
    },
    MenuFault {
        label: "star tracker: loses track",
        device: "star-tracker",
        index: 0,
        kind: "StLosesTrack",
        params: [0.0; 4],
    },
    MenuFault {
        label: "wheel X: stuck (speed held)",
        device: "reaction-wheel",
        index: 0,
        kind: "WheelStuck",
        params: [0.0; 4],
    },
    MenuFault {
        label: "wheel Z: half its torque lost",
        device: "reaction-wheel",
        index: 2,
        kind: "WheelTorqueLoss",
        params: [0.5, 0.0, 0.0, 0.0],
    },
    MenuFault {
        label: "magnetorquer X: open circuit",
        device: "magnetorquer",
        index: 0,
        kind: "MtqOpen",
        params: [0.0; 4],
    },
];

struct App {
    client: Client,
    control: SocketAddr,
    step: u32,
    snap: Option<Snapshot>,
    menu: bool,
    /// The last action's outcome.
    message: String,
}

impl App {
    fn refresh(&mut self) -> Result<()> {
        self.snap = Some(Snapshot::read(&mut self.client)?);
        Ok(())
    }

    /// A request whose refusal is shown, not fatal (the daemon answered: it is there).
    fn act(&mut self, what: &str, cmd: C) -> Result<()> {
        let wait = self.client.timeout();
        self.act_within(what, cmd, wait)
    }

    fn act_within(&mut self, what: &str, cmd: C, wait: Duration) -> Result<()> {
        self.message = match self.client.call_within(cmd, wait) {
            Ok((r, t)) => match r {
                R::InjectFault(h) => {
                    format!("{what}: handle {} at sim time {:.3} s", h.id, ns_s(t))
                }
                _ => format!("{what}: ok at sim time {:.3} s", ns_s(t)),
            },
            Err(e) if e.downcast_ref::<Refused>().is_some() => format!("{what}: {e}"),
            Err(e) => return Err(e),
        };
        Ok(())
    }

    fn inject(&mut self, f: &MenuFault) -> Result<()> {
        let spec = sim::FaultSpec {
            device: device_kind(f.device)?,
            index: f.index,
            kind: fault_kind(f.kind)?,
            start_ns: 0,
            duration_ns: 0,
            params: f.params,
        };
        self.act(&format!("inject {}", f.label), C::InjectFault(spec))
    }

    /// Handles a key; `false` to quit.
    fn key(&mut self, code: KeyCode, mods: KeyModifiers) -> Result<bool> {
        if code == KeyCode::Char('c') && mods.contains(KeyModifiers::CONTROL) {
            return Ok(false);
        }
        if self.menu {
            self.menu = false;
            if let KeyCode::Char(d) = code {
                if let Some(f) = d
                    .to_digit(10)
                    .and_then(|n| usize::try_from(n).ok()?.checked_sub(1))
                    .and_then(|i| MENU.get(i))
                {
                    self.inject(f)?;
                }
            }
            return Ok(true);
        }
        match code {
            KeyCode::Char('q') | KeyCode::Esc => return Ok(false),
            KeyCode::Char('p') => {
                let paused = self
                    .snap
                    .as_ref()
                    .is_some_and(|s| s.st.state == sim::RunState::Paused);
                if paused {
                    self.act("resume", C::Resume)?;
                } else {
                    self.act("pause", C::Pause)?;
                }
            }
            KeyCode::Char('s') => {
                // Answered when the steps are done: in a paced mode that takes n·dt/K of wall
                // time (dt from the steps so far), on top of the usual wait.
                let n = self.step;
                let mut wait = self.client.timeout();
                if let Some(s) = self
                    .snap
                    .as_ref()
                    .filter(|s| s.st.steps > 0 && s.st.speed > 0.0)
                {
                    let dt_s = s.sim_s() / s.st.steps as f64;
                    let paced_s = f64::from(n) * dt_s / f64::from(s.st.speed);
                    if paced_s.is_finite() && paced_s < 1e6 {
                        wait += Duration::from_secs_f64(paced_s);
                    }
                }
                let cmd = C::Step(sim::StepCount { steps: n });
                self.act_within(&format!("step {n}"), cmd, wait)?;
            }
            KeyCode::Char('f') => self.menu = true,
            KeyCode::Char('c') => self.act(
                "clear every fault",
                C::ClearFault(sim::FaultHandle {
                    id: sim::ALL_FAULTS,
                }),
            )?,
            _ => {}
        }
        Ok(true)
    }
}

fn ns_s(ns: u64) -> f64 {
    ns as f64 * 1e-9
}

fn us(ns: u64) -> f64 {
    ns as f64 * 1e-3
}

/// The summary block's lines.
fn summary_lines(s: &Snapshot) -> Vec<Line<'static>> {
    let (st, tm, a) = (&s.st, &s.tm, &s.adcs);
    let clock = match st.clock {
        sim::ClockMode::Scaled => format!("Scaled x{}", st.speed),
        c => format!("{c:?}"),
    };
    vec![
        Line::from(format!(
            "sim time {:.3} s   steps {}   wall {:.1} s   real-time factor {:.3}",
            s.sim_s(),
            st.steps,
            s.wall_s(),
            s.real_time_factor()
        )),
        Line::from(format!("state {:?}   clock {clock}", st.state)),
        Line::from(format!(
            "mode {}   |ω| {:.3e} rad/s   pointing error {:.3}°",
            s.mode_name(),
            a.omega_radps,
            f64::from(a.pointing_error_rad).to_degrees()
        )),
        Line::from(format!(
            "lateness p50 {:.1} µs   p99 {:.1} µs   max {:.1} µs ({} paced steps)   overruns {}   resyncs {}",
            us(tm.p50_ns),
            us(tm.p99_ns),
            us(tm.max_ns),
            tm.samples,
            st.overruns,
            tm.resyncs
        )),
    ]
}

fn links_table(s: &Snapshot) -> Table<'static> {
    let header = Row::new(
        [
            "link",
            "frames in",
            "frames out",
            "errors",
            "queue drops",
            "send errors",
            "peers",
        ]
        .map(Cell::from),
    )
    .style(Style::default().add_modifier(Modifier::BOLD));
    let rows = s.links.iter().map(|l| {
        let errors =
            l.crc_errors + l.unknown_ids + l.malformed + l.bad_payload + l.wrong_kind + l.wrong_set;
        Row::new([
            Cell::from(LINK_NAMES.get(usize::from(l.link)).copied().unwrap_or("?")),
            Cell::from(l.frames_in.to_string()),
            Cell::from(l.frames_out.to_string()),
            Cell::from(errors.to_string()),
            Cell::from(l.queue_drops.to_string()),
            Cell::from(l.send_errors.to_string()),
            Cell::from(l.peers_seen.to_string()),
        ])
    });
    Table::new(rows, [Constraint::Length(13); 7])
        .header(header)
        .block(Block::default().borders(Borders::ALL).title(" links "))
}

fn fault_lines(s: &Snapshot) -> Vec<Line<'static>> {
    let list = s.fault_list();
    let mut lines: Vec<Line> = if list.is_empty() {
        vec![Line::from("none")]
    } else {
        list.iter()
            .map(|(d, n)| Line::from(format!("{}: {}", d.name(), n.join(", "))))
            .collect()
    };
    lines.push(Line::from(format!(
        "live injected faults: {}",
        s.faults.live
    )));
    lines
}

fn draw(f: &mut Frame, app: &App) {
    let [top, links, faults, foot] = Layout::vertical([
        Constraint::Length(6),
        // Header, the four links, borders.
        Constraint::Length(7),
        Constraint::Min(4),
        Constraint::Length(3),
    ])
    .areas(f.area());
    let title = format!(" adcs-hil top — {} ", app.control);
    let block = |t: &str| Block::default().borders(Borders::ALL).title(t.to_string());
    match &app.snap {
        Some(s) => {
            f.render_widget(Paragraph::new(summary_lines(s)).block(block(&title)), top);
            f.render_widget(links_table(s), links);
            f.render_widget(
                Paragraph::new(fault_lines(s)).block(block(" active faults ")),
                faults,
            );
        }
        None => f.render_widget(
            Paragraph::new("waiting for the daemon").block(block(&title)),
            top,
        ),
    }
    let help = "p pause/resume  s step  f inject a fault  c clear faults  q quit";
    f.render_widget(
        Paragraph::new(vec![Line::from(help), Line::from(app.message.clone())])
            .block(Block::default().borders(Borders::TOP)),
        foot,
    );
    if app.menu {
        let mut lines: Vec<Line> = MENU
            .iter()
            .enumerate()
            .map(|(i, m)| Line::from(format!("{}  {}", i + 1, m.label)))
            .collect();
        lines.push(Line::from("Esc  close"));
        let area = centred(f.area(), 50, lines.len() as u16 + 2);
        f.render_widget(Clear, area);
        f.render_widget(Paragraph::new(lines).block(block(" inject a fault ")), area);
    }
}

fn centred(r: Rect, w: u16, h: u16) -> Rect {
    let (w, h) = (w.min(r.width), h.min(r.height));
    Rect::new(r.x + (r.width - w) / 2, r.y + (r.height - h) / 2, w, h)
}

pub fn run(a: Args) -> Result<()> {
    use std::io::IsTerminal;
    if !(std::io::stdout().is_terminal() && std::io::stdin().is_terminal()) {
        bail!("`adcs-hil top` needs a terminal; for one status report use `adcs-hil ctl --control {} status`", a.control);
    }
    if !(a.refresh.is_finite() && a.refresh > 0.0) {
        bail!("--refresh must be > 0 s, got {}", a.refresh);
    }
    let mut app = App {
        client: Client::new(a.control, a.timeout)?,
        control: a.control,
        step: a.step,
        snap: None,
        menu: false,
        message: String::new(),
    };
    // First contact before the screen changes: a wrong port is a plain error.
    app.refresh()?;
    let mut term = ratatui::try_init().context("set up the terminal")?;
    let r = event_loop(&mut term, &mut app, Duration::from_secs_f64(a.refresh));
    ratatui::restore();
    match r {
        Ok(()) => Ok(()),
        Err(e) => {
            // Short lines: the cause (which can be long) on its own.
            eprintln!(
                "adcs-hil top: the daemon at {} stopped answering: it has ended or is unreachable.\n  {e:#}",
                a.control
            );
            Ok(())
        }
    }
}

/// Draws and handles keys until `q`; an error when the daemon stops answering.
fn event_loop(term: &mut ratatui::DefaultTerminal, app: &mut App, period: Duration) -> Result<()> {
    let mut next = Instant::now();
    loop {
        if Instant::now() >= next {
            app.refresh()?;
            term.draw(|f| draw(f, app))?;
            next = Instant::now() + period;
        }
        let wait = next.saturating_duration_since(Instant::now());
        if event::poll(wait)? {
            if let Event::Key(k) = event::read()? {
                if k.kind == KeyEventKind::Press {
                    if !app.key(k.code, k.modifiers)? {
                        return Ok(());
                    }
                    // Show the outcome at once.
                    app.refresh()?;
                    term.draw(|f| draw(f, app))?;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use adcs_hil::devices::config::DevicesConfig;
    use adcs_hil::devices::Devices;
    use adcs_hil::link::control::map_fault;

    /// Every menu entry names a device and a kind the simulator accepts, with parameters in
    /// range (what the daemon checks before injecting).
    #[test]
    fn every_menu_fault_maps_to_a_device_fault() {
        let d = Devices::new(
            &DevicesConfig::default(),
            &nalgebra::UnitQuaternion::identity(),
            0,
        )
        .unwrap();
        for f in MENU {
            let spec = sim::FaultSpec {
                device: device_kind(f.device).unwrap(),
                index: f.index,
                kind: fault_kind(f.kind).unwrap(),
                start_ns: 0,
                duration_ns: 0,
                params: f.params,
            };
            if let Err(e) = map_fault(&spec, &d) {
                panic!("{}: {e}", f.label);
            }
        }
        assert!(MENU.len() <= 9, "one digit per entry");
    }
}
