//! What a long command shows while it runs, on stdout and only when stdout is a terminal:
//! piped or redirected output (every test's) gets none of it, byte for byte.
//!
//! - [`Progress`]: an `indicatif` bar of simulation time with the real-time factor and the
//!   ETA (`simulate`, `propagate --out`, and `run` with a duration in a non-realtime clock);
//! - [`StatusLine`]: one line redrawn in place (`run` otherwise), the caller's text.
//!
//! Both redraw at most [`REDRAW`] apart (a clock read per call otherwise) and are erased when
//! finished or dropped, so the summary that follows starts on a clean line.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Shortest interval between two redraws.
pub const REDRAW: Duration = Duration::from_millis(250);

/// The bar's template: what, bar, percentage, the caller's message (sim time, real-time
/// factor), ETA.
const BAR: &str = "{prefix} [{bar:30}] {percent:>3}%  {msg}  ETA {eta}";

fn on_terminal() -> bool {
    std::io::stdout().is_terminal()
}

/// A throttle: `true` at most once per [`REDRAW`].
#[derive(Debug, Default)]
struct Throttle(Option<Instant>);

impl Throttle {
    fn due(&mut self) -> bool {
        let now = Instant::now();
        if self.0.is_some_and(|t| now.duration_since(t) < REDRAW) {
            return false;
        }
        self.0 = Some(now);
        true
    }
}

/// A bar of simulation time.
pub struct Progress {
    bar: Option<ProgressBar>,
    total_s: f64,
    started: Instant,
    throttle: Throttle,
}

impl Progress {
    /// A bar for `total_s` simulated seconds, labelled `what`; hidden unless stdout is a
    /// terminal.
    pub fn new(what: &str, total_s: f64) -> Self {
        Self::shown_if(on_terminal(), what, total_s)
    }

    /// A bar shown only if `show` (and stdout is a terminal).
    pub fn shown_if(show: bool, what: &str, total_s: f64) -> Self {
        let bar = (show && on_terminal()).then(|| {
            // Milliseconds of simulation time: the bar's units.
            let b = ProgressBar::with_draw_target(
                Some((total_s * 1e3).ceil() as u64),
                ProgressDrawTarget::stdout(),
            );
            let style = ProgressStyle::with_template(BAR)
                .map(|s| s.progress_chars("=> "))
                .unwrap_or_else(|_| ProgressStyle::default_bar());
            b.set_style(style);
            b.set_prefix(what.to_string());
            b.set_message(format!("sim 0.0 / {total_s:.1} s"));
            b
        });
        Progress {
            bar,
            total_s,
            started: Instant::now(),
            throttle: Throttle::default(),
        }
    }

    /// Simulation time reached, s.
    pub fn set(&mut self, sim_s: f64) {
        let Some(b) = &self.bar else { return };
        if !self.throttle.due() {
            return;
        }
        let wall = self.started.elapsed().as_secs_f64();
        let rtf = if wall > 0.0 { sim_s / wall } else { 0.0 };
        // The message first: a position change draws (with the message as it is then).
        b.set_message(format!(
            "sim {sim_s:.1} / {:.1} s  x{rtf:.1} real time",
            self.total_s
        ));
        b.set_position((sim_s * 1e3).max(0.0) as u64);
    }

    /// Erases the bar.
    pub fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
    }
}

/// One status line, redrawn in place.
pub struct StatusLine {
    line: Option<ProgressBar>,
    throttle: Throttle,
}

impl StatusLine {
    /// Hidden unless stdout is a terminal.
    pub fn new() -> Self {
        let line = on_terminal().then(|| {
            let b = ProgressBar::with_draw_target(None, ProgressDrawTarget::stdout());
            let style = ProgressStyle::with_template("{msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner());
            b.set_style(style);
            b
        });
        StatusLine {
            line,
            throttle: Throttle::default(),
        }
    }

    /// Whether a redraw is due (the caller builds its text only then).
    pub fn due(&mut self) -> bool {
        self.line.is_some() && self.throttle.due()
    }

    pub fn show(&self, text: String) {
        if let Some(b) = &self.line {
            b.set_message(text);
        }
    }

    /// Erases the line.
    pub fn finish(&mut self) {
        if let Some(b) = self.line.take() {
            b.finish_and_clear();
        }
    }
}

impl Drop for StatusLine {
    fn drop(&mut self) {
        self.finish();
    }
}
