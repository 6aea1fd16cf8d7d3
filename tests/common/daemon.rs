//! A daemon (`adcs-hil run`) started by a test, and a client built on `iadcs-protocol` only:
//! unit requests on the unit UDP port, simulator control on the control port.

use std::io::{BufRead, BufReader};
use std::net::{SocketAddr, UdpSocket};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdout, Command, Stdio};
use std::time::{Duration, Instant};

use iadcs_protocol::{sim, udp, unit, CommandId, ErrorReply, MessageSet};

use super::exe::EXE;

pub const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

/// A fresh scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-daemon-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A config over picsat.toml (`base`) with `extra` TOML appended, written into `dir`.
pub fn config(dir: &Path, extra: &str) -> PathBuf {
    let p = dir.join("config.toml");
    std::fs::write(&p, format!("base = {PICSAT:?}\n{extra}")).unwrap();
    p
}

/// A running daemon; killed when dropped.
pub struct Daemon {
    pub child: Child,
    pub unit: Option<SocketAddr>,
    pub control: SocketAddr,
    pub out: PathBuf,
    pub ready: String,
    stdout: Option<BufReader<ChildStdout>>,
}

impl Daemon {
    /// `adcs-hil run CONFIG --out OUT ARGS…` on free loopback ports; waits for `ready`.
    pub fn start(config: &Path, out: &Path, args: &[&str]) -> Daemon {
        let mut cmd = Command::new(EXE);
        cmd.arg("run")
            .arg(config)
            .arg("--out")
            .arg(out)
            .args(["--unit-udp", "127.0.0.1:0", "--control-udp", "127.0.0.1:0"])
            .args(args)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit());
        let mut child = cmd.spawn().expect("start adcs-hil run");
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        let mut line = String::new();
        stdout.read_line(&mut line).expect("read the ready line");
        assert!(line.starts_with("ready "), "no ready line: {line:?}");
        let field = |k: &str| -> Option<SocketAddr> {
            line.split_whitespace()
                .find_map(|w| w.strip_prefix(k))
                .map(|v| v.parse().unwrap())
        };
        Daemon {
            unit: field("unit-udp="),
            control: field("control-udp=").expect("control-udp in the ready line"),
            out: out.to_path_buf(),
            ready: line.trim().to_string(),
            stdout: Some(stdout),
            child,
        }
    }

    /// Waits (≤ 60 s) for the daemon to exit; its remaining stdout (the summary) and status.
    pub fn wait(mut self) -> (String, std::process::ExitStatus) {
        let mut rest = String::new();
        if let Some(mut s) = self.stdout.take() {
            let _ = std::io::Read::read_to_string(&mut s, &mut rest);
        }
        let t0 = Instant::now();
        loop {
            if let Some(st) = self.child.try_wait().unwrap() {
                return (rest, st);
            }
            assert!(
                t0.elapsed() < Duration::from_secs(60),
                "the daemon did not exit"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Daemon {
    fn drop(&mut self) {
        if self.child.try_wait().ok().flatten().is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// A UDP client of one port.
pub struct Client {
    pub sock: UdpSocket,
    pub to: SocketAddr,
    seq: u16,
}

/// A reply: the message and its header's simulation time.
pub struct Reply<M> {
    pub msg: M,
    pub sim_ns: u64,
    pub seq: u16,
}

impl Client {
    pub fn new(to: SocketAddr) -> Client {
        let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
        sock.set_read_timeout(Some(Duration::from_secs(30)))
            .unwrap();
        Client { sock, to, seq: 0 }
    }

    /// Sends raw bytes.
    pub fn raw(&self, bytes: &[u8]) {
        self.sock.send_to(bytes, self.to).unwrap();
    }

    /// Sends a request without waiting; returns its sequence number.
    pub fn send<M: MessageSet>(&mut self, msg: &M) -> u16 {
        self.seq = self.seq.wrapping_add(1);
        let mut b = [0u8; udp::MAX_FRAME];
        let n = udp::encode(msg, self.seq, 0, &mut b).unwrap();
        self.raw(&b[..n]);
        self.seq
    }

    /// The next datagram of set `M` (any sequence number).
    pub fn recv<M: MessageSet>(&self) -> Reply<M> {
        let mut b = [0u8; 2048];
        let (n, _) = self.sock.recv_from(&mut b).expect("a reply within 30 s");
        let (repr, msg) = udp::decode::<M>(&b[..n]).expect("a well-formed reply");
        Reply {
            msg,
            sim_ns: repr.sim_time_ns,
            seq: repr.seq,
        }
    }

    /// Sends `msg` and waits for the reply with its sequence number (pushed telemetry, which
    /// has its own sequence numbers, and other replies are skipped).
    pub fn call<M: MessageSet>(&mut self, msg: &M) -> Reply<M> {
        let seq = self.send(msg);
        loop {
            let r = self.recv::<M>();
            if r.seq == seq && r.msg.kind() != iadcs_protocol::Kind::Telemetry {
                return r;
            }
        }
    }
}

/// The unit and control clients of a daemon.
pub struct Obc {
    pub unit: Client,
    pub control: Client,
}

impl Obc {
    pub fn new(d: &Daemon) -> Obc {
        Obc {
            unit: Client::new(d.unit.expect("a unit UDP port")),
            control: Client::new(d.control),
        }
    }

    /// A unit request's response (panics on an error reply).
    pub fn unit(&mut self, cmd: unit::Command) -> unit::Response {
        match self.unit.call(&unit::Message::Request(cmd)).msg {
            unit::Message::Response(r) => r,
            m => panic!("{cmd:?}: {m:?}"),
        }
    }

    /// A unit request's error reply (panics on success).
    pub fn unit_err(&mut self, cmd: unit::Command) -> (CommandId, ErrorReply) {
        match self.unit.call(&unit::Message::Request(cmd)).msg {
            unit::Message::Error(id, e) => (id, e),
            m => panic!("{cmd:?} was accepted: {m:?}"),
        }
    }

    /// A control request's response; returns it and the header time.
    pub fn control(&mut self, cmd: sim::Command) -> (sim::Response, u64) {
        let r = self.control.call(&sim::Message::Request(cmd));
        match r.msg {
            sim::Message::Response(x) => (x, r.sim_ns),
            m => panic!("{cmd:?}: {m:?}"),
        }
    }

    /// Lockstep: `Step(n)`, answered when done; returns the new simulation time, ns.
    pub fn step(&mut self, n: u32) -> u64 {
        self.control(sim::Command::Step(sim::StepCount { steps: n }))
            .1
    }

    /// Paced modes: waits (≤ 10 s) for the first step, before which the unit has no sample
    /// and answers telemetry `Busy`.
    pub fn wait_first_step(&mut self) {
        let t0 = Instant::now();
        loop {
            if let sim::Response::GetStatus(s) = self.control(sim::Command::GetStatus).0 {
                if s.steps >= 1 {
                    return;
                }
            }
            assert!(
                t0.elapsed() < Duration::from_secs(10),
                "no step within 10 s"
            );
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    pub fn stop(&mut self) {
        self.control(sim::Command::Stop);
    }
}

/// sha256 of a file (the `sha256sum` tool: coreutils).
pub fn sha256(p: &Path) -> String {
    let o = Command::new("sha256sum")
        .arg(p)
        .output()
        .expect("sha256sum");
    assert!(o.status.success());
    String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .next()
        .unwrap()
        .to_string()
}

/// Frames of `path` that tshark's display filter `filter` keeps; fails if tshark cannot read
/// the whole file (a block cut short, a bad header).
pub fn tshark_count(path: &Path, filter: &str) -> u64 {
    let o = Command::new("tshark")
        .arg("-r")
        .arg(path)
        .args(["-Y", filter, "-T", "fields", "-e", "frame.number"])
        .env("HOME", std::env::temp_dir())
        .output()
        .expect("tshark (installed by scripts/setup)");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "tshark failed on {}: {err}",
        path.display()
    );
    assert!(
        !err.contains("cut short") && !err.contains("appears to be damaged"),
        "{err}"
    );
    String::from_utf8_lossy(&o.stdout).lines().count() as u64
}
