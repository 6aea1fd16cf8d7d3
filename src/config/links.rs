//! `[links]` and `[rt]`: how the daemon (`adcs-hil run`) serves the emulated unit and paces
//! its step thread. `adcs-hil simulate` ignores both.
//!
//! ```toml
//! [rt]
//! clock = "realtime"          # realtime | scaled:K | fast | lockstep (`--clock` overrides)
//! fifo_priority = 80          # SCHED_FIFO 1..99; absent = normal scheduling
//! mlockall = true
//! cpu = 1                     # pin the step thread; absent = not pinned
//!
//! [links.udp]                 # OILS: flight software in a process (SPEC §3)
//! unit = "127.0.0.1:47000"
//! control = "127.0.0.1:47001"
//!
//! [links.serial]              # bench HIL over a USB-UART adapter (SPEC §4)
//! path = "/dev/ttyUSB0"
//! baud = 115200
//!
//! [links.can]                 # bench HIL over SocketCAN (SPEC §5)
//! iface = "can0"
//! bitrate = 500000
//! fd = false
//! ```
//! Without a `[links]` section the daemon serves UDP on the default ports only. The control
//! port (simulator control, SPEC §7) is always UDP.

use serde::Deserialize;

use super::{check, done, Issues};
use crate::rt::clock::ClockMode;

/// Default unit and control ports (SPEC §3).
pub const DEFAULT_UNIT_UDP: &str = "127.0.0.1:47000";
pub const DEFAULT_CONTROL_UDP: &str = "127.0.0.1:47001";

/// `[links]`: any combination of the three transports at once.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinksConfig {
    pub udp: UdpLinkConfig,
    /// UART; absent = no serial link.
    pub serial: Option<SerialLinkConfig>,
    /// CAN; absent = no CAN link.
    pub can: Option<CanLinkConfig>,
}

/// `[links.udp]`
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UdpLinkConfig {
    /// Serve the unit's set on UDP (`false`: serial/CAN only; the control port stays).
    pub enabled: bool,
    /// The unit's port, `ADDR:PORT` (port 0 picks a free one).
    pub unit: String,
    /// The simulator-control port, `ADDR:PORT`.
    pub control: String,
}

impl Default for UdpLinkConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            unit: DEFAULT_UNIT_UDP.into(),
            control: DEFAULT_CONTROL_UDP.into(),
        }
    }
}

/// `[links.serial]`
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SerialLinkConfig {
    /// The serial device (or a pseudo-terminal).
    pub path: String,
    /// Line rate, bit/s (the iADCS-100's UART: 115200).
    #[serde(default = "default_baud")]
    pub baud: u32,
}

fn default_baud() -> u32 {
    crate::link::serial::DEFAULT_BAUD
}

/// `[links.can]`
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CanLinkConfig {
    /// SocketCAN interface (`can0`, `vcan0`).
    pub iface: String,
    /// Nominal (arbitration) bit rate, bit/s.
    #[serde(default = "default_bitrate")]
    pub bitrate: u32,
    /// CAN FD frames (up to 64 data bytes).
    #[serde(default)]
    pub fd: bool,
    /// FD data-phase bit rate, bit/s.
    #[serde(default = "default_data_bitrate")]
    pub data_bitrate: u32,
}

fn default_bitrate() -> u32 {
    500_000
}

fn default_data_bitrate() -> u32 {
    2_000_000
}

/// Parses `ADDR:PORT` (an IP address, not a host name: the daemon resolves nothing).
pub fn parse_socket_addr(s: &str) -> Result<std::net::SocketAddr, String> {
    s.parse()
        .map_err(|_| format!("`{s}` is not ADDR:PORT (e.g. 127.0.0.1:47000)"))
}

impl LinksConfig {
    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        for (key, s) in [
            ("udp.unit", &self.udp.unit),
            ("udp.control", &self.udp.control),
        ] {
            if let Err(m) = parse_socket_addr(s) {
                v.push((key.into(), m));
            }
        }
        if let Some(s) = &self.serial {
            check(&mut v, !s.path.is_empty(), "serial.path", || {
                "must name a serial device, e.g. /dev/ttyUSB0".into()
            });
            check(
                &mut v,
                (1200..=4_000_000).contains(&s.baud),
                "serial.baud",
                || format!("must be in 1200..=4000000 bit/s, got {}", s.baud),
            );
        }
        if let Some(c) = &self.can {
            check(&mut v, !c.iface.is_empty(), "can.iface", || {
                "must name a SocketCAN interface, e.g. can0".into()
            });
            check(
                &mut v,
                (10_000..=1_000_000).contains(&c.bitrate),
                "can.bitrate",
                || format!("must be in 10000..=1000000 bit/s, got {}", c.bitrate),
            );
            check(
                &mut v,
                (c.bitrate..=8_000_000).contains(&c.data_bitrate),
                "can.data_bitrate",
                || {
                    format!(
                        "must be in bitrate ({})..=8000000 bit/s, got {}",
                        c.bitrate, c.data_bitrate
                    )
                },
            );
        }
        done(v)
    }
}

/// `[rt]`: the step thread's clock and scheduling.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RtConfig {
    /// `realtime`, `scaled:K` (0.01 ≤ K ≤ 1000), `fast` or `lockstep`.
    pub clock: String,
    /// SCHED_FIFO priority 1..=99 for the step thread; absent = normal scheduling.
    pub fifo_priority: Option<i32>,
    /// Lock the daemon's memory (`mlockall`), so a page fault never stalls a step.
    pub mlockall: bool,
    /// Pin the step thread to this CPU; absent = not pinned.
    pub cpu: Option<usize>,
    /// Requests (commands from every link) queued for the step thread before a drop.
    pub request_queue: usize,
    /// Outputs (replies, telemetry, recorder rows) queued by the step thread before a drop.
    pub output_queue: usize,
    /// Hold a PM QoS request of 0 µs on `/dev/cpu_dma_latency` while running, keeping the CPUs
    /// out of deep idle states (as `cyclictest` does by default); a warning where refused.
    pub cpu_dma_latency_zero: bool,
    /// Lockstep: µs the idle step thread spins on its queues before it sleeps (faster
    /// Step round trips for one CPU's worth of busy-waiting; 0 = sleep at once).
    pub lockstep_spin_us: u32,
}

impl Default for RtConfig {
    fn default() -> Self {
        Self {
            clock: "realtime".into(),
            fifo_priority: None,
            mlockall: false,
            cpu: None,
            request_queue: 1024,
            output_queue: 2048,
            cpu_dma_latency_zero: false,
            lockstep_spin_us: 50,
        }
    }
}

impl RtConfig {
    /// The configured clock mode.
    pub fn clock_mode(&self) -> Result<ClockMode, String> {
        self.clock.parse().map_err(|e| format!("{e}"))
    }

    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        if let Err(m) = self.clock_mode() {
            v.push(("clock".into(), m));
        }
        if let Some(p) = self.fifo_priority {
            check(&mut v, (1..=99).contains(&p), "fifo_priority", || {
                format!("must be in 1..=99, got {p}")
            });
        }
        check(
            &mut v,
            self.lockstep_spin_us <= 10_000,
            "lockstep_spin_us",
            || format!("must be ≤ 10000 µs, got {}", self.lockstep_spin_us),
        );
        for (key, n) in [
            ("request_queue", self.request_queue),
            ("output_queue", self.output_queue),
        ] {
            check(&mut v, (16..=1 << 20).contains(&n), key, || {
                format!("must be in 16..=1048576 entries, got {n}")
            });
        }
        done(v)
    }
}
