//! The unit's CAN link: `iadcs-protocol`'s CAN mapping (SPEC §5) on a SocketCAN interface,
//! classic CAN 2.0B or CAN FD, 29-bit identifiers: single frames under the unit's node address
//! and ISO-TP (ISO 15765-2 normal fixed addressing) for longer messages, with the on-board
//! computer at its node address.
//!
//! One blocking I/O thread per link owns a raw `CAN_RAW` socket (FD frames enabled, error
//! frames on) and the protocol state ([`CanCore`]: single frames, the ISO-TP sender and
//! receiver, which share the flow control, so one thread and no locks). It waits with `ppoll`
//! on the socket and an `eventfd` that [`CanLink::send`] signals, never longer than the I/O
//! timeout or the next ISO-TP deadline, and:
//! - reads every frame the bus carries (in batches, so junk cannot starve the writes), feeds
//!   data frames to the core and queues each request addressed to the unit on a bounded queue
//!   (a full queue drops and counts); everything else is counted by kind ([`CanStats`]);
//! - writes the frames the core emits **paced as a real bus would carry them**: a frame is
//!   handed to the socket when its last bit would be on the wire at the configured bitrate
//!   (FD: arbitration at `bitrate`, data phase at `data_bitrate`), with worst-case bit
//!   stuffing ([`wire`] has the formula and its sources). vcan moves frames as fast as the
//!   kernel can, so without this the flight software would see an impossibly fast bus.
//!
//! A CAN interface that goes down (`ip link set can0 down`: `ENETDOWN`), or a socket that
//! fails, is counted ([`CanStats::link_down`]), closed, and reopened with exponential backoff
//! (10 ms to [`CanConfig::reopen_backoff_max`]) once the interface is up again
//! ([`CanStats::link_up`]); transfers in flight are dropped and counted, and the link serves
//! again without a restart. [`CanLink::closed`] is only for a link that has stopped for good.
//! Nothing here panics on any input.

mod core;
mod io;
pub mod wire;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use super::BitErrors;
use iadcs_protocol::isotp;
use iadcs_protocol::unit::Message;
use iadcs_protocol::Kind;

use self::core::Counters;
pub use self::core::{
    wire_data_len, CanCore, CanStats, CoreConfig, Mask, RxMessage, MAX_WIRE_DATA,
};

/// The iADCS-100's default nominal bitrate, bit/s.
pub const DEFAULT_BITRATE: u32 = 500_000;
/// Default CAN FD data-phase bitrate, bit/s.
pub const DEFAULT_DATA_BITRATE: u32 = 2_000_000;

/// How a CAN link is set up.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CanConfig {
    /// SocketCAN interface (`can0`, `vcan0`).
    pub iface: String,
    /// Nominal (arbitration) bitrate, bit/s: the pace of classic frames.
    pub bitrate: u32,
    /// CAN FD: single frames up to 64 bytes and ISO-TP over 64-byte FD frames, sent with the
    /// bit-rate switch; the interface needs mtu 72.
    pub fd: bool,
    /// FD data-phase bitrate, bit/s.
    pub data_bitrate: u32,
    /// The unit's node address (SPEC §5: 0x30).
    pub unit_address: u8,
    /// The on-board computer's node address (SPEC §5: 0xF1).
    pub obc_address: u8,
    /// Longest wait before the I/O thread looks at its stop flag.
    pub io_timeout: Duration,
    /// Messages waiting to be sent (a full queue refuses [`CanLink::send`]).
    pub tx_queue: usize,
    /// Requests received and not yet taken (a full queue drops and counts).
    pub rx_queue: usize,
    /// ISO-TP N_Bs: how long a transmission waits for the peer's flow control.
    pub isotp_n_bs: Duration,
    /// ISO-TP N_Cr: how long a reception waits for the next consecutive frame.
    pub isotp_n_cr: Duration,
    /// ISO-TP block size asked of a peer sending to the unit (0: no further FC).
    pub isotp_block_size: u8,
    /// ISO-TP STmin asked of the peer (raw FC byte: 0x00–0x7F ms, 0xF1–0xF9 100–900 µs).
    pub isotp_st_min: u8,
    /// Longest wait between two attempts to reopen an interface that went down.
    pub reopen_backoff_max: Duration,
    /// Called with every frame read from or written to the bus (the recorder's capture).
    pub tap: Option<FrameTap>,
}

/// A frame observer: `(incoming, id, fd, data)` for every frame on the socket, called on the
/// link's I/O thread (it must not block: the recorder's capture queues and drops when full).
#[derive(Clone)]
pub struct FrameTap(pub Arc<TapFn>);

/// `(incoming, id, fd, data)`.
pub type TapFn = dyn Fn(bool, u32, bool, &[u8]) + Send + Sync;

impl std::fmt::Debug for FrameTap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("FrameTap")
    }
}

impl PartialEq for FrameTap {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

impl Eq for FrameTap {}

impl Default for CanConfig {
    fn default() -> Self {
        let iso = isotp::Config::CLASSIC;
        CanConfig {
            iface: "can0".into(),
            bitrate: DEFAULT_BITRATE,
            fd: false,
            data_bitrate: DEFAULT_DATA_BITRATE,
            unit_address: iadcs_protocol::can::UNIT_ADDRESS,
            obc_address: iadcs_protocol::can::OBC_ADDRESS,
            io_timeout: Duration::from_millis(10),
            tx_queue: 32,
            rx_queue: 64,
            isotp_n_bs: Duration::from_micros(iso.n_bs_us),
            isotp_n_cr: Duration::from_micros(iso.n_cr_us),
            isotp_block_size: iso.block_size,
            isotp_st_min: iso.st_min,
            reopen_backoff_max: Duration::from_secs(1),
            tap: None,
        }
    }
}

impl CanConfig {
    /// The frame-handling part of the configuration.
    pub fn core(&self) -> CoreConfig {
        let us = |d: Duration| u64::try_from(d.as_micros()).unwrap_or(u64::MAX);
        CoreConfig {
            unit: self.unit_address,
            obc: self.obc_address,
            fd: self.fd,
            isotp: isotp::Config {
                block_size: self.isotp_block_size,
                st_min: self.isotp_st_min,
                n_bs_us: us(self.isotp_n_bs),
                n_cr_us: us(self.isotp_n_cr),
                ..if self.fd {
                    isotp::Config::FD
                } else {
                    isotp::Config::CLASSIC
                }
            },
        }
    }

    fn check(&self) -> Result<(), CanError> {
        if self.iface.is_empty() || self.iface.len() >= libc::IFNAMSIZ {
            return Err(CanError::BadConfig("the interface name must be 1-15 bytes"));
        }
        if self.bitrate == 0 || self.data_bitrate == 0 {
            return Err(CanError::BadConfig("bitrates must be positive"));
        }
        if self.tx_queue == 0 || self.rx_queue == 0 {
            return Err(CanError::BadConfig("queue sizes must be positive"));
        }
        if self.io_timeout.is_zero() || self.reopen_backoff_max.is_zero() {
            return Err(CanError::BadConfig(
                "the I/O timeout and backoff must be positive",
            ));
        }
        if self.unit_address == self.obc_address {
            return Err(CanError::BadConfig(
                "the unit and the OBC need different addresses",
            ));
        }
        Ok(())
    }
}

/// What can go wrong with a CAN link.
#[derive(Debug, thiserror::Error)]
pub enum CanError {
    #[error("open CAN interface {iface}: {source}")]
    Open {
        iface: String,
        #[source]
        source: std::io::Error,
    },
    #[error("CAN interface {iface} has mtu {mtu}: CAN FD needs 72 (ip link set {iface} mtu 72)")]
    NotFd { iface: String, mtu: u32 },
    #[error("bad CAN configuration: {0}")]
    BadConfig(&'static str),
    #[error("start the CAN I/O thread: {0}")]
    Spawn(#[source] std::io::Error),
    #[error("encode a CAN message: {0}")]
    Encode(iadcs_protocol::Error),
    #[error("the transmit queue is full ({0} messages waiting)")]
    QueueFull(usize),
    #[error("the CAN link is closed: {0}")]
    Closed(String),
}

/// State shared by the link and its thread.
struct Shared {
    counters: Arc<Counters>,
    stop: AtomicBool,
    closed: Mutex<Option<String>>,
    down: Mutex<Option<String>>,
}

impl Shared {
    fn close(&self, why: String) {
        if let Ok(mut c) = self.closed.lock() {
            if c.is_none() {
                *c = Some(why);
            }
        }
        self.stop.store(true, Ordering::SeqCst);
    }
    fn closed(&self) -> Option<String> {
        self.closed.lock().ok().and_then(|c| c.clone())
    }
    fn set_down(&self, why: Option<String>) {
        if let Ok(mut d) = self.down.lock() {
            *d = why;
        }
    }
    fn down(&self) -> Option<String> {
        self.down.lock().ok().and_then(|d| d.clone())
    }
}

/// One message waiting to be sent, with its bit-error mask.
struct TxItem {
    msg: Message,
    mask: Option<Mask>,
}

/// A running CAN link. Dropping it stops and joins its thread.
pub struct CanLink {
    shared: Arc<Shared>,
    tx: Option<SyncSender<TxItem>>,
    /// (behind a mutex so that one thread may send while another receives)
    rx: Mutex<Receiver<RxMessage>>,
    waker: Arc<io::Waker>,
    cfg: CanConfig,
    core: CoreConfig,
    thread: Option<JoinHandle<()>>,
}

impl CanLink {
    /// Opens `cfg.iface` and starts the link. Fails if the interface does not exist or is
    /// not a CAN interface, or (FD) has a classic mtu; an interface that exists but is down is
    /// waited for (the link starts down and comes up with it).
    pub fn open(cfg: CanConfig) -> Result<CanLink, CanError> {
        cfg.check()?;
        let open_err = |source| CanError::Open {
            iface: cfg.iface.clone(),
            source,
        };
        if cfg.fd {
            if let Some(mtu) = io::iface_mtu(&cfg.iface).filter(|&m| m < io::CANFD_MTU) {
                return Err(CanError::NotFd {
                    iface: cfg.iface.clone(),
                    mtu,
                });
            }
        }
        let sock = io::open_socket(&cfg.iface).map_err(open_err)?;
        let waker = Arc::new(io::Waker::new().map_err(open_err)?);
        let shared = Arc::new(Shared {
            counters: Arc::new(Counters::default()),
            stop: AtomicBool::new(false),
            closed: Mutex::new(None),
            down: Mutex::new(None),
        });
        let core = cfg.core();
        let (tx, tx_rx) = mpsc::sync_channel::<TxItem>(cfg.tx_queue);
        let (rx_tx, rx) = mpsc::sync_channel::<RxMessage>(cfg.rx_queue);
        let io = io::Io::new(
            cfg.clone(),
            Arc::clone(&shared),
            CanCore::new(core, Arc::clone(&shared.counters)),
            sock,
            tx_rx,
            rx_tx,
            Arc::clone(&waker),
        );
        let thread = std::thread::Builder::new()
            .name("can-io".into())
            .spawn(move || io.run())
            .map_err(CanError::Spawn)?;
        Ok(CanLink {
            shared,
            tx: Some(tx),
            rx: Mutex::new(rx),
            waker,
            cfg,
            core,
            thread: Some(thread),
        })
    }

    fn item(&self, msg: &Message) -> Result<(TxItem, usize), CanError> {
        if msg.kind() == Kind::Request {
            return Err(CanError::Encode(iadcs_protocol::Error::BadFlags(
                Kind::Request as u8,
            )));
        }
        let n = wire_data_len(msg, &self.core).map_err(CanError::Encode)?;
        Ok((
            TxItem {
                msg: *msg,
                mask: None,
            },
            n,
        ))
    }

    fn queue(&self, item: TxItem) -> Result<(), CanError> {
        if let Some(why) = self.shared.closed() {
            return Err(CanError::Closed(why));
        }
        let Some(tx) = &self.tx else {
            return Err(CanError::Closed("stopped".into()));
        };
        match tx.try_send(item) {
            Ok(()) => {
                self.waker.wake();
                Ok(())
            }
            Err(TrySendError::Full(_)) => {
                self.shared.counters.tx_queue_full();
                Err(CanError::QueueFull(self.cfg.tx_queue))
            }
            Err(TrySendError::Disconnected(_)) => Err(CanError::Closed(
                self.shared
                    .closed()
                    .unwrap_or_else(|| "the I/O thread stopped".into()),
            )),
        }
    }

    /// Queues `msg` (a response, error or telemetry message): one single frame when its
    /// payload fits (8 bytes classic, 64 FD), else ISO-TP, paced at the bus's bitrate, the
    /// peer's flow control honoured.
    pub fn send(&self, msg: &Message) -> Result<(), CanError> {
        let (item, _) = self.item(msg)?;
        self.queue(item)
    }

    /// Queues `msg` as [`CanLink::send`] does, its frames' data bytes (every frame of the
    /// message, padding included; not the ids, not our flow control) then suffering
    /// independent bit errors at `bit_error_rate` per bit: the wire bit-flip fault of a device
    /// whose output carries that rate (drawn by a [`BitErrors`]). Returns the number of bits
    /// flipped; a rate of 0 sends the message unchanged. A send refused with
    /// [`CanError::QueueFull`] has still drawn its flips from `flipper`.
    pub fn send_with_bit_errors(
        &self,
        msg: &Message,
        flipper: &mut impl BitErrors,
        bit_error_rate: f64,
    ) -> Result<u32, CanError> {
        let (mut item, n) = self.item(msg)?;
        let mut mask = Mask::zero(n);
        let flips = flipper.flip_bits(mask.bytes_mut(), bit_error_rate);
        item.mask = Some(mask);
        self.queue(item)?;
        self.shared.counters.flipped(flips);
        Ok(flips)
    }

    /// The next request, waiting at most `timeout`.
    pub fn recv_timeout(&self, timeout: Duration) -> Option<RxMessage> {
        self.rx.lock().ok()?.recv_timeout(timeout).ok()
    }

    /// The next request if one is waiting.
    pub fn try_recv(&self) -> Option<RxMessage> {
        self.rx.lock().ok()?.try_recv().ok()
    }

    /// Counters.
    pub fn stats(&self) -> CanStats {
        self.shared.counters.snapshot()
    }

    /// Why the link stopped for good, if it did (its thread ended). An interface that is
    /// down is not that: see [`CanLink::down`].
    pub fn closed(&self) -> Option<String> {
        self.shared.closed()
    }

    /// Why the link is not on the bus right now (interface down, socket failed), while it
    /// waits to reopen; `None` while it is serving.
    pub fn down(&self) -> Option<String> {
        self.shared.down()
    }

    /// The link's configuration.
    pub fn config(&self) -> &CanConfig {
        &self.cfg
    }
}

impl Drop for CanLink {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        self.tx = None;
        self.waker.wake();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
