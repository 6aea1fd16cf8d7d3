//! A program in a real terminal: a detached `tmux` session of its own server (`-L`, so
//! nothing touches a user's sessions), its screen read with `capture-pane`, keys sent with
//! `send-keys`; the server is killed when the guard drops. tmux comes from `scripts/setup`.

use std::process::Command;
use std::time::{Duration, Instant};

/// A tmux server of its own with one detached session running `cmd`; killed when dropped.
pub struct Tmux {
    socket: String,
    conf: std::path::PathBuf,
}

impl Tmux {
    /// `cmd` in a 120 × 40 terminal.
    pub fn start(name: &str, cmd: &str) -> Tmux {
        Self::start_sized(name, cmd, 120, 40)
    }

    /// `cmd` in a `cols` × `rows` terminal. The pane stays (with what the program printed
    /// last) after the program exits: the server's configuration says so before it runs.
    pub fn start_sized(name: &str, cmd: &str, cols: u16, rows: u16) -> Tmux {
        let t = Self::server(name);
        t.session(cmd, cols, rows);
        t
    }

    /// As [`Tmux::start_sized`], and every byte the program writes to the terminal is kept
    /// ([`Tmux::written`]): the program starts only once `pipe-pane` records the pane (it
    /// waits on a tmux channel the test signals), so nothing it draws, however briefly, is
    /// missed.
    pub fn start_recorded(name: &str, cmd: &str, cols: u16, rows: u16) -> Tmux {
        let t = Self::server(name);
        let gated = format!("tmux -L {} wait-for go && exec {cmd}", t.socket);
        t.session(&gated, cols, rows);
        let log = t.log();
        t.ok(&["pipe-pane", "-t", "t", &format!("cat > {}", log.display())]);
        t.ok(&["wait-for", "-S", "go"]);
        t
    }

    fn server(name: &str) -> Tmux {
        let socket = format!("adcs-hil-test-{}-{name}", std::process::id());
        let conf = std::env::temp_dir().join(format!("{socket}.conf"));
        std::fs::write(&conf, "set-option -g remain-on-exit on\n").unwrap();
        Tmux { socket, conf }
    }

    fn session(&self, cmd: &str, cols: u16, rows: u16) {
        let (c, r) = (cols.to_string(), rows.to_string());
        let o = self
            .tmux(&["new-session", "-d", "-x", &c, "-y", &r, "-s", "t", cmd])
            .unwrap_or_else(|e| panic!("tmux not found ({e}); scripts/setup installs it"));
        assert!(
            o.status.success(),
            "tmux new-session: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }

    fn log(&self) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("{}.log", self.socket))
    }

    /// Everything the program wrote to the terminal so far (escape sequences included) of a
    /// [`Tmux::start_recorded`] session.
    pub fn written(&self) -> String {
        String::from_utf8_lossy(&std::fs::read(self.log()).unwrap_or_default()).into_owned()
    }

    pub fn tmux(&self, args: &[&str]) -> std::io::Result<std::process::Output> {
        Command::new("tmux")
            .args(["-L", &self.socket, "-f"])
            .arg(&self.conf)
            .args(args)
            .env_remove("TMUX")
            .output()
    }

    pub fn ok(&self, args: &[&str]) -> String {
        let o = self.tmux(args).expect("run tmux");
        assert!(
            o.status.success(),
            "tmux {args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8_lossy(&o.stdout).into_owned()
    }

    /// The pane's screen as text.
    pub fn capture(&self) -> String {
        self.ok(&["capture-pane", "-p", "-t", "t"])
    }

    /// The screen with the lines scrolled off it.
    pub fn capture_with_history(&self) -> String {
        self.ok(&["capture-pane", "-p", "-t", "t", "-S", "-100"])
    }

    pub fn keys(&self, keys: &str) {
        self.ok(&["send-keys", "-t", "t", keys]);
    }

    /// Whether the pane's process has exited.
    pub fn dead(&self) -> bool {
        self.ok(&["display-message", "-p", "-t", "t", "#{pane_dead}"])
            .trim()
            == "1"
    }

    /// The first capture (within 20 s) for which `f` gives `Some`.
    pub fn wait_for<T>(&self, what: &str, f: impl Fn(&str) -> Option<T>) -> T {
        let t0 = Instant::now();
        loop {
            let screen = self.capture();
            if let Some(v) = f(&screen) {
                return v;
            }
            assert!(
                t0.elapsed() < Duration::from_secs(20),
                "no {what} on the screen within 20 s:\n{screen}"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }
}

/// `s` without its ANSI escape sequences (CSI `ESC [ … final`, and two-byte `ESC x`).
pub fn plain(s: &str) -> String {
    let mut out = String::new();
    let mut it = s.chars().peekable();
    while let Some(c) = it.next() {
        if c != '\x1b' {
            out.push(c);
            continue;
        }
        if it.next() == Some('[') {
            // Parameters and intermediates, then one final byte in @..~.
            for d in it.by_ref() {
                if ('@'..='~').contains(&d) {
                    break;
                }
            }
        }
    }
    out
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = self.tmux(&["kill-server"]);
        let _ = std::fs::remove_file(&self.conf);
        let _ = std::fs::remove_file(self.log());
    }
}
