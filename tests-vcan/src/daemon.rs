//! The daemon (`adcs-hil run`, the binary the VM carries at `$ADCS_HIL_BIN`) started by a VM
//! test, its control through `adcs-hil ctl`, a unit request over its UDP link, and its run
//! folder kept in `$VCAN_ARTIFACTS`. Nothing here reads a repository file at run time: the
//! configuration is embedded.

use crate::artifacts_dir;
use iadcs_protocol::udp;
use iadcs_protocol::unit::{Command as C, Message, Response as R};
use serde_json::Value;
use std::io::{BufRead, BufReader};
use std::net::{SocketAddr, UdpSocket};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const PICSAT: &str = include_str!("../../hil-config/picsat.toml");

pub fn env_path(var: &str, default: &str) -> PathBuf {
    std::env::var_os(var).map_or_else(|| PathBuf::from(default), PathBuf::from)
}

pub fn daemon_bin() -> PathBuf {
    env_path("ADCS_HIL_BIN", "/bin/adcs-hil")
}

/// A scratch folder with picsat.toml and a config over it (`extra` appended).
pub fn scratch(name: &str, extra: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("vcan-daemon-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("picsat.toml"), PICSAT).unwrap();
    let cfg = dir.join("config.toml");
    std::fs::write(&cfg, format!("base = \"picsat.toml\"\n{extra}")).unwrap();
    (dir, cfg)
}

/// A running `adcs-hil run`; killed if dropped while running.
pub struct Daemon {
    pub child: Child,
    pub control: SocketAddr,
    pub unit: SocketAddr,
    pub ready: String,
    pub out: PathBuf,
}

impl Daemon {
    pub fn start(cfg: &Path, out: &Path, args: &[&str]) -> Daemon {
        let mut child = Command::new(daemon_bin())
            .arg("run")
            .arg(cfg)
            .arg("--out")
            .arg(out)
            .args(["--unit-udp", "127.0.0.1:0", "--control-udp", "127.0.0.1:0"])
            .args(args)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start adcs-hil run");
        let mut line = String::new();
        BufReader::new(child.stdout.as_mut().unwrap())
            .read_line(&mut line)
            .expect("read the ready line");
        assert!(line.starts_with("ready "), "no ready line: {line:?}");
        let field = |k: &str| -> SocketAddr {
            line.split_whitespace()
                .find_map(|w| w.strip_prefix(k))
                .unwrap_or_else(|| panic!("{k} in {line:?}"))
                .parse()
                .unwrap()
        };
        Daemon {
            control: field("control-udp="),
            unit: field("unit-udp="),
            ready: line.trim().to_string(),
            out: out.to_path_buf(),
            child,
        }
    }

    pub fn ctl(&self) -> Vec<String> {
        vec![
            daemon_bin().display().to_string(),
            "ctl".into(),
            "--control".into(),
            self.control.to_string(),
        ]
    }

    pub fn ctl_json(&self, args: &[&str]) -> Value {
        let ctl = self.ctl();
        let o = Command::new(&ctl[0])
            .args(&ctl[1..])
            .arg("--json")
            .args(args)
            .output()
            .expect("adcs-hil ctl");
        assert!(
            o.status.success(),
            "ctl {args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        serde_json::from_slice(&o.stdout).expect("ctl --json prints JSON")
    }

    /// `ctl stop`, then the daemon's exit and its summary.
    pub fn stop(mut self) -> String {
        self.ctl_json(&["stop"]);
        let t0 = Instant::now();
        loop {
            if let Some(st) = self.child.try_wait().unwrap() {
                let mut rest = String::new();
                let _ =
                    std::io::Read::read_to_string(self.child.stdout.as_mut().unwrap(), &mut rest);
                assert!(st.success(), "daemon exit {st}: {rest}");
                return rest;
            }
            assert!(
                t0.elapsed() < Duration::from_secs(60),
                "daemon did not stop"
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

/// A unit request over the daemon's UDP link (iadcs-protocol's UDP framing).
pub fn udp_call(unit: SocketAddr, cmd: C) -> R {
    let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
    sock.set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    let mut b = [0u8; udp::MAX_FRAME];
    let n = udp::encode(&Message::Request(cmd), 7, 0, &mut b).unwrap();
    sock.send_to(&b[..n], unit).unwrap();
    loop {
        let (n, _) = sock.recv_from(&mut b).expect("a UDP reply");
        let (repr, msg) = udp::decode::<Message>(&b[..n]).expect("a UDP frame");
        if repr.seq == 7 {
            match msg {
                Message::Response(r) => return r,
                m => panic!("{cmd:?} over UDP: {m:?}"),
            }
        }
    }
}

pub fn hex(b: &[u8]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

/// Copies the run folder's files into `$VCAN_ARTIFACTS/<name>/`.
pub fn keep_run(out: &Path, name: &str) -> PathBuf {
    let dest = artifacts_dir().unwrap().join(name);
    let _ = std::fs::remove_dir_all(&dest);
    std::fs::create_dir_all(&dest).unwrap();
    for e in std::fs::read_dir(out).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), dest.join(e.file_name())).unwrap();
        }
    }
    dest
}
