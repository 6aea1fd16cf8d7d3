//! The unit's UART link: `iadcs-protocol` UART frames (COBS + CRC-16, SPEC §4) over a serial
//! port or a pseudo-terminal, in raw mode, 8N1, at the unit's baud rate (115200 by default).
//!
//! Two blocking I/O threads per link:
//! - the **reader** reads with a short timeout, feeds every byte to a [`Deframer`], and queues
//!   each intact frame on a bounded queue; damaged frames (bad stuffing, CRC, flags,
//!   truncation, oversize) are dropped and counted by kind, and so are frames that find the
//!   queue full;
//! - the **writer** takes frames from a bounded queue and writes them **paced as a real UART
//!   would put them on the wire**: 10 bit times per byte (start, 8 data, stop), i.e. 11 520
//!   bytes/s at 115200 baud. A pseudo-terminal moves bytes as fast as the kernel can, so
//!   without pacing the flight software would see an impossibly fast line. The [`Pacer`]
//!   schedules writes against absolute wire time: while frames are queued back to back the
//!   line stays busy (a late wake-up is caught up, never run ahead of the wire), and after the
//!   line has gone idle the clock restarts.
//!
//! A closed or vanished peer (EOF, `EIO`, hang-up) ends the link: [`SerialLink::closed`] says
//! why, [`SerialLink::send`] returns [`SerialError::Closed`], and nothing panics.

use std::io::{self, Read, Write};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, SyncSender, TryRecvError, TrySendError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::BitErrors;
use iadcs_protocol::uart::{self, Deframer};
use iadcs_protocol::unit::Message;
use iadcs_protocol::{CommandId, Kind, MAX_PAYLOAD};
use serialport::{DataBits, FlowControl, Parity, SerialPort, StopBits, TTYPort};

/// The iADCS-100's UART baud rate.
pub const DEFAULT_BAUD: u32 = 115_200;
/// Bit times per byte on the wire with 8N1: start bit, 8 data bits, stop bit.
pub const BITS_PER_BYTE: u64 = 10;

/// How a serial link is set up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SerialConfig {
    /// Line rate, bit/s.
    pub baud: u32,
    /// How long a blocking read or queue wait lasts before the thread looks at its stop flag.
    pub io_timeout: Duration,
    /// Frames waiting to be written (a full queue refuses [`SerialLink::send`]).
    pub tx_queue: usize,
    /// Frames received and not yet taken (a full queue drops and counts).
    pub rx_queue: usize,
    /// Bytes per paced write (one write every `chunk` byte times: 16 bytes = 1.39 ms).
    pub chunk: usize,
}

impl Default for SerialConfig {
    fn default() -> Self {
        SerialConfig {
            baud: DEFAULT_BAUD,
            io_timeout: Duration::from_millis(10),
            tx_queue: 32,
            rx_queue: 64,
            chunk: 16,
        }
    }
}

/// What can go wrong with a serial link.
#[derive(Debug, thiserror::Error)]
pub enum SerialError {
    #[error("open serial port {path}: {source}")]
    Open {
        path: String,
        #[source]
        source: serialport::Error,
    },
    #[error("configure serial port: {0}")]
    Configure(#[source] serialport::Error),
    #[error("bad serial configuration: {0}")]
    BadConfig(&'static str),
    #[error("start the serial I/O threads: {0}")]
    Spawn(#[source] io::Error),
    #[error("encode a UART frame: {0}")]
    Encode(iadcs_protocol::Error),
    #[error("the transmit queue is full ({0} frames waiting)")]
    QueueFull(usize),
    #[error("the serial link is closed: {0}")]
    Closed(String),
}

/// A frame that arrived intact (COBS and CRC good), copied out of the deframer.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct RxFrame {
    /// Message kind.
    pub kind: Kind,
    /// Command ID.
    pub id: CommandId,
    len: u16,
    payload: [u8; MAX_PAYLOAD],
}

impl RxFrame {
    /// The payload bytes.
    pub fn payload(&self) -> &[u8] {
        &self.payload[..usize::from(self.len)]
    }

    /// Decodes the frame as a message of the unit's set.
    pub fn message(&self) -> Result<Message, iadcs_protocol::Error> {
        Message::decode(self.kind, self.id, self.payload())
    }
}

impl std::fmt::Debug for RxFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "RxFrame({:?} {} {:02X?})",
            self.kind,
            self.id,
            self.payload()
        )
    }
}

/// Counters of a link (cumulative).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct SerialStats {
    /// Bytes read from the port.
    pub rx_bytes: u64,
    /// Intact frames received (queued or, if the queue was full, dropped).
    pub rx_frames: u64,
    /// Damaged frames dropped, by why: COBS stuffing, CRC, reserved flag bits, shorter than a
    /// frame, longer than the receive buffer (no delimiter in time).
    pub rx_framing: u64,
    pub rx_bad_crc: u64,
    pub rx_bad_flags: u64,
    pub rx_truncated: u64,
    pub rx_oversize: u64,
    /// Intact frames dropped because the receive queue was full.
    pub rx_queue_full: u64,
    /// Bytes and frames written.
    pub tx_bytes: u64,
    pub tx_frames: u64,
    /// Sends refused because the transmit queue was full.
    pub tx_queue_full: u64,
    /// Bits flipped on purpose by [`SerialLink::send_with_bit_errors`] (the wire bit-flip
    /// fault).
    pub tx_bits_flipped: u64,
}

impl SerialStats {
    /// Every damaged frame the receiver dropped.
    pub fn rx_damaged(&self) -> u64 {
        self.rx_framing + self.rx_bad_crc + self.rx_bad_flags + self.rx_truncated + self.rx_oversize
    }
}

#[derive(Default)]
struct Counters {
    rx_bytes: AtomicU64,
    rx_frames: AtomicU64,
    rx_framing: AtomicU64,
    rx_bad_crc: AtomicU64,
    rx_bad_flags: AtomicU64,
    rx_truncated: AtomicU64,
    rx_oversize: AtomicU64,
    rx_queue_full: AtomicU64,
    tx_bytes: AtomicU64,
    tx_frames: AtomicU64,
    tx_queue_full: AtomicU64,
    tx_bits_flipped: AtomicU64,
}

fn bump(c: &AtomicU64, n: u64) {
    c.fetch_add(n, Ordering::Relaxed);
}

impl Counters {
    fn snapshot(&self) -> SerialStats {
        let g = |c: &AtomicU64| c.load(Ordering::Relaxed);
        SerialStats {
            rx_bytes: g(&self.rx_bytes),
            rx_frames: g(&self.rx_frames),
            rx_framing: g(&self.rx_framing),
            rx_bad_crc: g(&self.rx_bad_crc),
            rx_bad_flags: g(&self.rx_bad_flags),
            rx_truncated: g(&self.rx_truncated),
            rx_oversize: g(&self.rx_oversize),
            rx_queue_full: g(&self.rx_queue_full),
            tx_bytes: g(&self.tx_bytes),
            tx_frames: g(&self.tx_frames),
            tx_queue_full: g(&self.tx_queue_full),
            tx_bits_flipped: g(&self.tx_bits_flipped),
        }
    }

    fn count_damage(&self, e: &iadcs_protocol::Error) {
        use iadcs_protocol::Error as E;
        let c = match e {
            E::BadCrc { .. } => &self.rx_bad_crc,
            E::BadFlags(_) => &self.rx_bad_flags,
            E::Truncated { .. } => &self.rx_truncated,
            E::Oversize { .. } => &self.rx_oversize,
            _ => &self.rx_framing,
        };
        bump(c, 1);
    }
}

/// State shared by the link and its threads.
struct Shared {
    counters: Counters,
    stop: AtomicBool,
    closed: Mutex<Option<String>>,
}

impl Shared {
    fn close(&self, why: String) {
        if let Ok(mut c) = self.closed.lock() {
            if c.is_none() {
                tracing::warn!("serial link closed: {why}");
                *c = Some(why);
            }
        }
        self.stop.store(true, Ordering::SeqCst);
    }
    fn closed(&self) -> Option<String> {
        self.closed.lock().ok().and_then(|c| c.clone())
    }
}

/// Schedules writes at the pace of a UART: `BITS_PER_BYTE` bit times per byte at `baud`.
///
/// Times are computed from an anchor and a byte count (no accumulated rounding). While the
/// line is busy the schedule continues; a write that starts late (a late wake-up) is caught
/// up but never gets ahead of the wire: bytes reserved by time `t` never exceed
/// `rate × (t − anchor)` plus the piece being written. When the line has gone idle (nothing
/// queued when it fell free) the anchor restarts at the next write.
#[derive(Debug, Clone)]
pub struct Pacer {
    baud: u64,
    anchor: Option<Instant>,
    bytes: u64,
}

impl Pacer {
    /// A pacer for `baud` bit/s (at least 1).
    pub fn new(baud: u32) -> Self {
        Pacer {
            baud: u64::from(baud.max(1)),
            anchor: None,
            bytes: 0,
        }
    }

    /// Wire time of `bytes` bytes.
    pub fn wire_time(&self, bytes: u64) -> Duration {
        let ns =
            u128::from(bytes) * u128::from(BITS_PER_BYTE) * 1_000_000_000 / u128::from(self.baud);
        Duration::from_nanos(u64::try_from(ns).unwrap_or(u64::MAX))
    }

    /// When the line is free after everything reserved so far (`None` before the first write).
    pub fn free_at(&self) -> Option<Instant> {
        self.anchor.map(|a| a + self.wire_time(self.bytes))
    }

    /// Reserves the wire for `n` bytes and returns when their write may start. `continuing`:
    /// these bytes were already waiting when the line fell free (back to back with the
    /// previous ones); otherwise a line that is free by `now` restarts its clock at `now`.
    pub fn reserve(&mut self, now: Instant, n: usize, continuing: bool) -> Instant {
        match self.free_at() {
            Some(free) if continuing || free > now => {}
            _ => {
                self.anchor = Some(now);
                self.bytes = 0;
            }
        }
        let start = self.free_at().unwrap_or(now);
        self.bytes += n as u64;
        start
    }
}

/// One frame (or raw bytes) waiting to be written.
struct TxItem {
    len: usize,
    buf: [u8; uart::MAX_WIRE],
    frame: bool,
}

/// A running serial link. Dropping it stops and joins its threads.
pub struct SerialLink {
    shared: Arc<Shared>,
    tx: Option<SyncSender<TxItem>>,
    /// (behind a mutex so that one thread may send while another receives)
    rx: Mutex<Receiver<RxFrame>>,
    cfg: SerialConfig,
    threads: Vec<JoinHandle<()>>,
}

impl SerialLink {
    /// Opens the serial port (or pty) at `path`: raw, 8N1, no flow control, `cfg.baud`.
    pub fn open(path: &str, cfg: SerialConfig) -> Result<Self, SerialError> {
        let port = serialport::new(path, cfg.baud)
            .data_bits(DataBits::Eight)
            .parity(Parity::None)
            .stop_bits(StopBits::One)
            .flow_control(FlowControl::None)
            .timeout(cfg.io_timeout)
            .open_native()
            .map_err(|source| SerialError::Open {
                path: path.to_owned(),
                source,
            })?;
        Self::from_port(port, cfg)
    }

    /// Runs a link on an open port (e.g. one end of [`TTYPort::pair`], which opens the slave
    /// end raw). The baud rate is set where the port supports it; the pacing applies anyway.
    pub fn from_port(mut port: TTYPort, cfg: SerialConfig) -> Result<Self, SerialError> {
        if cfg.baud == 0 || cfg.chunk == 0 || cfg.tx_queue == 0 || cfg.rx_queue == 0 {
            return Err(SerialError::BadConfig(
                "baud, chunk and queue sizes must be positive",
            ));
        }
        if cfg.io_timeout.is_zero() {
            return Err(SerialError::BadConfig("the I/O timeout must be positive"));
        }
        port.set_timeout(cfg.io_timeout)
            .map_err(SerialError::Configure)?;
        // A pty master has no line settings of its own on some systems: not an error here.
        if let Err(e) = port.set_baud_rate(cfg.baud) {
            tracing::debug!(
                "serial: baud rate not set ({e}); pacing at {} baud anyway",
                cfg.baud
            );
        }
        let writer_port = port.try_clone_native().map_err(SerialError::Configure)?;
        let shared = Arc::new(Shared {
            counters: Counters::default(),
            stop: AtomicBool::new(false),
            closed: Mutex::new(None),
        });
        let (tx, tx_rx) = mpsc::sync_channel::<TxItem>(cfg.tx_queue);
        let (rx_tx, rx) = mpsc::sync_channel::<RxFrame>(cfg.rx_queue);
        let mut threads = Vec::new();
        let s = Arc::clone(&shared);
        threads.push(
            std::thread::Builder::new()
                .name("serial-rx".into())
                .spawn(move || reader(port, rx_tx, &s))
                .map_err(SerialError::Spawn)?,
        );
        let s = Arc::clone(&shared);
        let spawned = std::thread::Builder::new()
            .name("serial-tx".into())
            .spawn(move || writer(writer_port, tx_rx, &s, cfg));
        match spawned {
            Ok(h) => threads.push(h),
            Err(e) => {
                shared.stop.store(true, Ordering::SeqCst);
                for t in threads {
                    let _ = t.join();
                }
                return Err(SerialError::Spawn(e));
            }
        }
        Ok(SerialLink {
            shared,
            tx: Some(tx),
            rx: Mutex::new(rx),
            cfg,
            threads,
        })
    }

    fn queue(&self, item: TxItem) -> Result<(), SerialError> {
        if let Some(why) = self.shared.closed() {
            return Err(SerialError::Closed(why));
        }
        let Some(tx) = &self.tx else {
            return Err(SerialError::Closed("stopped".into()));
        };
        match tx.try_send(item) {
            Ok(()) => Ok(()),
            Err(TrySendError::Full(_)) => {
                bump(&self.shared.counters.tx_queue_full, 1);
                Err(SerialError::QueueFull(self.cfg.tx_queue))
            }
            Err(TrySendError::Disconnected(_)) => Err(SerialError::Closed(
                self.shared
                    .closed()
                    .unwrap_or_else(|| "writer stopped".into()),
            )),
        }
    }

    /// `msg` encoded as one UART frame, ready to queue.
    fn frame_item(msg: &Message) -> Result<TxItem, SerialError> {
        let mut item = TxItem {
            len: 0,
            buf: [0; uart::MAX_WIRE],
            frame: true,
        };
        item.len = uart::encode(msg, &mut item.buf).map_err(SerialError::Encode)?;
        Ok(item)
    }

    /// Queues `msg` as one UART frame.
    pub fn send(&self, msg: &Message) -> Result<(), SerialError> {
        self.queue(Self::frame_item(msg)?)
    }

    /// Queues `msg` as one UART frame whose wire bytes (COBS-stuffed, delimiter included) then
    /// suffer independent bit errors at `bit_error_rate` per bit: the wire bit-flip fault of a
    /// device whose output carries that rate (drawn by a [`BitErrors`]). Returns
    /// the number of bits flipped; a rate of 0 (no fault) sends the frame unchanged. A send
    /// refused with [`SerialError::QueueFull`] has still drawn its flips from `flipper`.
    pub fn send_with_bit_errors(
        &self,
        msg: &Message,
        flipper: &mut impl BitErrors,
        bit_error_rate: f64,
    ) -> Result<u32, SerialError> {
        let mut item = Self::frame_item(msg)?;
        let flips = flipper.flip_bits(&mut item.buf[..item.len], bit_error_rate);
        self.queue(item)?;
        bump(&self.shared.counters.tx_bits_flipped, u64::from(flips));
        Ok(flips)
    }

    /// Queues raw bytes (no framing), up to [`uart::MAX_WIRE`] per call.
    pub fn send_raw(&self, bytes: &[u8]) -> Result<(), SerialError> {
        if bytes.len() > uart::MAX_WIRE {
            return Err(SerialError::BadConfig("raw write longer than a UART frame"));
        }
        let mut item = TxItem {
            len: bytes.len(),
            buf: [0; uart::MAX_WIRE],
            frame: false,
        };
        item.buf[..bytes.len()].copy_from_slice(bytes);
        self.queue(item)
    }

    /// The next intact frame, waiting at most `timeout`.
    pub fn recv_timeout(&self, timeout: Duration) -> Option<RxFrame> {
        self.rx.lock().ok()?.recv_timeout(timeout).ok()
    }

    /// The next intact frame if one is waiting.
    pub fn try_recv(&self) -> Option<RxFrame> {
        self.rx.lock().ok()?.try_recv().ok()
    }

    /// Counters.
    pub fn stats(&self) -> SerialStats {
        self.shared.counters.snapshot()
    }

    /// Why the link closed, if it did (peer gone, I/O error).
    pub fn closed(&self) -> Option<String> {
        self.shared.closed()
    }

    /// The link's configuration.
    pub fn config(&self) -> &SerialConfig {
        &self.cfg
    }
}

impl Drop for SerialLink {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        self.tx = None;
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// Whether an I/O error means the other end is gone (hang-up, EIO on a pty, EOF).
fn peer_gone(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::BrokenPipe | io::ErrorKind::UnexpectedEof | io::ErrorKind::NotConnected
    ) || e.raw_os_error() == Some(5) // EIO
        || e.to_string().contains("I/O error") // serialport maps EIO to Other with this text
}

fn reader(mut port: TTYPort, queue: SyncSender<RxFrame>, s: &Shared) {
    let mut deframer: Deframer = Deframer::new();
    let mut buf = [0u8; 512];
    while !s.stop.load(Ordering::SeqCst) {
        let n = match port.read(&mut buf) {
            Ok(0) => {
                s.close("the peer closed the line (end of file)".into());
                return;
            }
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::TimedOut => continue,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) if peer_gone(&e) => {
                s.close(format!("the peer is gone: read: {e}"));
                return;
            }
            Err(e) => {
                s.close(format!("read error: {e}"));
                return;
            }
        };
        bump(&s.counters.rx_bytes, n as u64);
        for &b in &buf[..n] {
            match deframer.push(b) {
                None => {}
                Some(Ok(raw)) => {
                    let mut f = RxFrame {
                        kind: raw.kind,
                        id: raw.id,
                        len: 0,
                        payload: [0; MAX_PAYLOAD],
                    };
                    let p = raw.payload;
                    let len = p.len().min(MAX_PAYLOAD);
                    f.payload[..len].copy_from_slice(&p[..len]);
                    f.len = len as u16;
                    bump(&s.counters.rx_frames, 1);
                    match queue.try_send(f) {
                        Ok(()) => {}
                        Err(TrySendError::Full(_)) => bump(&s.counters.rx_queue_full, 1),
                        // The link was dropped: nobody takes frames any more.
                        Err(TrySendError::Disconnected(_)) => return,
                    }
                }
                Some(Err(e)) => {
                    tracing::debug!("serial: dropped a damaged frame: {e}");
                    s.counters.count_damage(&e);
                }
            }
        }
    }
}

fn writer(mut port: TTYPort, queue: Receiver<TxItem>, s: &Shared, cfg: SerialConfig) {
    let mut pacer = Pacer::new(cfg.baud);
    while !s.stop.load(Ordering::SeqCst) {
        // Back to back if the item was already waiting; otherwise the line may have idled.
        let (item, continuing) = match queue.try_recv() {
            Ok(item) => (item, true),
            Err(TryRecvError::Disconnected) => return,
            Err(TryRecvError::Empty) => match queue.recv_timeout(cfg.io_timeout) {
                Ok(item) => (item, false),
                Err(RecvTimeoutError::Timeout) => continue,
                Err(RecvTimeoutError::Disconnected) => return,
            },
        };
        for (k, piece) in item.buf[..item.len].chunks(cfg.chunk).enumerate() {
            let start = pacer.reserve(Instant::now(), piece.len(), continuing || k > 0);
            let now = Instant::now();
            if start > now {
                std::thread::sleep(start - now);
            }
            if let Err(why) = write_all(&mut port, piece, s) {
                s.close(why);
                return;
            }
            bump(&s.counters.tx_bytes, piece.len() as u64);
        }
        if item.frame {
            bump(&s.counters.tx_frames, 1);
        }
    }
}

/// Writes all of `piece`, retrying while the peer is slow to read; an error text if the peer
/// is gone or the write failed.
fn write_all(port: &mut TTYPort, mut piece: &[u8], s: &Shared) -> Result<(), String> {
    while !piece.is_empty() {
        match port.write(piece) {
            Ok(0) => return Err("the peer closed the line (write returned 0)".into()),
            Ok(n) => piece = &piece[n..],
            Err(e) if e.kind() == io::ErrorKind::TimedOut => {
                // The peer is not reading (its buffer is full): keep trying until stopped.
                if s.stop.load(Ordering::SeqCst) {
                    return Ok(());
                }
            }
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) if peer_gone(&e) => return Err(format!("the peer is gone: write: {e}")),
            Err(e) => return Err(format!("write error: {e}")),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wire_time_is_ten_bit_times_per_byte() {
        let p = Pacer::new(115_200);
        assert_eq!(p.wire_time(11_520), Duration::from_secs(1));
        assert_eq!(p.wire_time(1), Duration::from_nanos(86_805));
        assert_eq!(p.wire_time(82), Duration::from_nanos(7_118_055)); // SPEC §4: 7.12 ms
    }

    #[test]
    fn back_to_back_writes_follow_the_wire_and_catch_up_when_late() {
        let t0 = Instant::now();
        let mut p = Pacer::new(115_200);
        assert_eq!(p.reserve(t0, 16, false), t0);
        // Already waiting: starts when the previous 16 bytes are on the wire.
        assert_eq!(p.reserve(t0, 16, true), t0 + p.wire_time(16));
        // Woken 50 ms late: the schedule does not slip (caught up at once) ...
        let late = t0 + Duration::from_millis(50);
        assert_eq!(p.reserve(late, 16, true), t0 + p.wire_time(32));
        // ... and after 11 520 bytes in all, the line is free exactly 1 s after the start.
        p.reserve(late, 11_520 - 48, true);
        assert_eq!(p.free_at(), Some(t0 + Duration::from_secs(1)));
    }

    #[test]
    fn an_idle_line_restarts_its_clock_and_a_busy_one_does_not() {
        let t0 = Instant::now();
        let mut p = Pacer::new(115_200);
        p.reserve(t0, 1152, false); // busy until t0 + 100 ms
                                    // A new frame at t0 + 40 ms waits for the line, even if it was not queued.
        let t1 = t0 + Duration::from_millis(40);
        assert_eq!(p.reserve(t1, 10, false), t0 + Duration::from_millis(100));
        // One second later the line has idled: the frame goes at once.
        let t2 = t0 + Duration::from_secs(1);
        assert_eq!(p.reserve(t2, 10, false), t2);
        assert_eq!(p.free_at(), Some(t2 + p.wire_time(10)));
    }
}
