//! The CAN link's socket side: the raw SocketCAN socket, the `eventfd` that wakes the I/O
//! thread, and the thread's loop (read, feed the core, pace and write, reopen when down).

use std::io;
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd, RawFd};
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, TrySendError};
use std::sync::Arc;
use std::time::{Duration, Instant};

use iadcs_protocol::can::CanFrame;
use socketcan::id::FdFlags;
use socketcan::{
    CanAnyFrame, CanDataFrame, CanFdFrame, CanFdSocket, EmbeddedFrame, ExtendedId, Frame, Id,
    Socket, SocketOptions, StandardId,
};

use super::core::{CanCore, RxMessage};
use super::wire::{frame_bits, Pacer};
use super::{CanConfig, Shared, TxItem};

/// Bytes of a `struct canfd_frame`: the mtu of an FD-capable interface (linux/can.h).
pub const CANFD_MTU: u32 = 72;
/// Frames read per wake-up at most, so that a flood cannot hold off the writes.
const READ_BATCH: usize = 256;
/// Receive buffer asked of the kernel (junk floods fill the default one in milliseconds). A
/// full queue drops frames, valid requests among them: with 1 MB, `cangen -g 0` (13 000-15 000
/// frames/s in the test VM) overflowed it while the reader was descheduled (1.5 % of the
/// flood lost in one 30 s run, a request with it); 8 MB (the kernel doubles it) holds about a
/// second of such a flood, and costs memory only while the reader is behind.
const RCVBUF: i32 = 8 << 20;
/// First wait before reopening an interface that went down (doubling up to the maximum).
const BACKOFF_MIN: Duration = Duration::from_millis(10);
/// A frame the interface keeps refusing (`ENOBUFS`) is retried this often ...
const BUSY_RETRY: Duration = Duration::from_micros(200);
/// ... for this long, then dropped and counted.
const BUSY_LIMIT: Duration = Duration::from_millis(100);
/// `IFF_UP` of `/sys/class/net/<iface>/flags` (linux/if.h).
const IFF_UP: u32 = 0x1;

/// A raw CAN socket on `iface` that takes classic and FD frames and error frames, without
/// blocking.
pub fn open_socket(iface: &str) -> io::Result<CanFdSocket> {
    let s = CanFdSocket::open(iface)?;
    s.set_nonblocking(true)?;
    s.set_error_filter_accept_all()?;
    // SO_RCVBUFFORCE needs CAP_NET_ADMIN; SO_RCVBUF is capped by rmem_max. Either helps.
    if s.set_socket_option_int(libc::SOL_SOCKET, libc::SO_RCVBUFFORCE, RCVBUF)
        .is_err()
    {
        let _ = s.set_socket_option_int(libc::SOL_SOCKET, libc::SO_RCVBUF, RCVBUF);
    }
    Ok(s)
}

fn sysfs(iface: &str, what: &str) -> Option<String> {
    std::fs::read_to_string(format!("/sys/class/net/{iface}/{what}")).ok()
}

/// The interface's mtu (16 classic, 72 FD), if sysfs tells.
pub fn iface_mtu(iface: &str) -> Option<u32> {
    sysfs(iface, "mtu")?.trim().parse().ok()
}

/// Whether the interface is administratively up (`false` if it is gone).
pub fn iface_up(iface: &str) -> bool {
    sysfs(iface, "flags")
        .and_then(|s| u32::from_str_radix(s.trim().trim_start_matches("0x"), 16).ok())
        .is_some_and(|f| f & IFF_UP != 0)
}

/// An `eventfd` that [`super::CanLink::send`] signals so that the I/O thread wakes at once.
pub struct Waker(OwnedFd);

impl Waker {
    pub fn new() -> io::Result<Waker> {
        // SAFETY: eventfd has no pointer arguments; a non-negative result is a new fd we own.
        let fd = unsafe { libc::eventfd(0, libc::EFD_NONBLOCK | libc::EFD_CLOEXEC) };
        if fd < 0 {
            return Err(io::Error::last_os_error());
        }
        // SAFETY: `fd` is a fresh descriptor owned by nobody else.
        Ok(Waker(unsafe { OwnedFd::from_raw_fd(fd) }))
    }

    /// Signals the I/O thread (a full counter is already a pending wake-up: ignored).
    pub fn wake(&self) {
        let one = 1u64.to_ne_bytes();
        // SAFETY: writes 8 bytes from a live buffer to our eventfd.
        let _ = unsafe { libc::write(self.0.as_raw_fd(), one.as_ptr().cast(), one.len()) };
    }

    fn drain(&self) {
        let mut buf = [0u8; 8];
        // SAFETY: reads at most 8 bytes into a live buffer from our eventfd.
        let _ = unsafe { libc::read(self.0.as_raw_fd(), buf.as_mut_ptr().cast(), buf.len()) };
    }
}

/// What `ppoll` found.
#[derive(Default)]
struct Ready {
    socket: bool,
    waker: bool,
}

/// Waits at most `timeout` for the socket (if any) or the waker.
fn wait(sock: Option<RawFd>, waker: &Waker, timeout: Duration) -> Ready {
    let ev = libc::POLLIN;
    let mut fds = [
        libc::pollfd {
            fd: waker.0.as_raw_fd(),
            events: ev,
            revents: 0,
        },
        libc::pollfd {
            fd: sock.unwrap_or(-1), // a negative fd is ignored by poll(2)
            events: ev,
            revents: 0,
        },
    ];
    let ts = libc::timespec {
        tv_sec: libc::time_t::try_from(timeout.as_secs()).unwrap_or(libc::time_t::MAX),
        tv_nsec: libc::c_long::from(timeout.subsec_nanos() as i32),
    };
    // SAFETY: `fds` and `ts` outlive the call; no signal mask is passed.
    let n = unsafe {
        libc::ppoll(
            fds.as_mut_ptr(),
            fds.len() as libc::nfds_t,
            &ts,
            std::ptr::null(),
        )
    };
    if n <= 0 {
        return Ready::default();
    }
    Ready {
        waker: fds[0].revents != 0,
        socket: fds[1].revents != 0,
    }
}

/// socketcan's frame for one of the protocol crate's.
fn to_socketcan(f: &CanFrame) -> Option<CanAnyFrame> {
    let id = if f.is_extended() {
        Id::Extended(ExtendedId::new(f.id())?)
    } else {
        Id::Standard(StandardId::new(u16::try_from(f.id()).ok()?)?)
    };
    Some(if f.is_fd() {
        let flags = if f.is_brs() {
            FdFlags::BRS
        } else {
            FdFlags::empty()
        };
        CanAnyFrame::Fd(CanFdFrame::with_flags(id, f.data(), flags)?)
    } else {
        CanAnyFrame::Normal(CanDataFrame::new(id, f.data())?)
    })
}

/// Why a write did not happen.
enum WriteError {
    /// The interface queue is full: retry.
    Busy,
    /// The socket or interface failed.
    Down(io::Error),
}

fn write(sock: &CanFdSocket, f: &CanAnyFrame) -> Result<(), WriteError> {
    let r = match f {
        CanAnyFrame::Normal(d) => sock.write_frame(d),
        CanAnyFrame::Fd(d) => sock.write_frame(d),
        _ => return Ok(()),
    };
    match r {
        Ok(()) => Ok(()),
        Err(e)
            if e.raw_os_error() == Some(libc::ENOBUFS)
                || matches!(
                    e.kind(),
                    io::ErrorKind::WouldBlock | io::ErrorKind::Interrupted
                ) =>
        {
            Err(WriteError::Busy)
        }
        Err(e) => Err(WriteError::Down(e)),
    }
}

/// A frame waiting for its time on the wire.
struct Pending {
    frame: CanAnyFrame,
    len: usize,
    due: Instant,
    since: Instant,
    busy: bool,
}

/// The I/O thread's state.
pub struct Io {
    cfg: CanConfig,
    shared: Arc<Shared>,
    core: CanCore,
    pacer: Pacer,
    sock: Option<CanFdSocket>,
    tx: Receiver<TxItem>,
    rx: SyncSender<RxMessage>,
    waker: Arc<Waker>,
    t0: Instant,
    backoff: Duration,
    retry_at: Instant,
    /// The next frame, waiting for its time on the wire.
    pending: Option<Pending>,
}

impl Io {
    pub(super) fn new(
        cfg: CanConfig,
        shared: Arc<Shared>,
        core: CanCore,
        sock: CanFdSocket,
        tx: Receiver<TxItem>,
        rx: SyncSender<RxMessage>,
        waker: Arc<Waker>,
    ) -> Io {
        let now = Instant::now();
        let up = iface_up(&cfg.iface);
        if !up {
            // Counted as a down event, so that every `link_up` follows a `link_down`.
            tracing::warn!("CAN link: {} is down; waiting for it", cfg.iface);
            shared.counters.down();
            shared.set_down(Some(format!("{} is down", cfg.iface)));
        }
        Io {
            pacer: Pacer::new(cfg.bitrate, cfg.data_bitrate),
            sock: up.then_some(sock),
            cfg,
            shared,
            core,
            tx,
            rx,
            waker,
            t0: now,
            backoff: BACKOFF_MIN,
            retry_at: now,
            pending: None,
        }
    }

    fn now_us(&self, now: Instant) -> u64 {
        u64::try_from(now.saturating_duration_since(self.t0).as_micros()).unwrap_or(u64::MAX)
    }

    /// The thread's body: runs until the link is dropped.
    pub fn run(mut self) {
        let why = self.serve();
        self.shared.close(why);
    }

    fn serve(&mut self) -> String {
        let mut just_wrote = false;
        while !self.shared.stop.load(Ordering::SeqCst) {
            let now = Instant::now();
            if self.sock.is_none() {
                if let Some(why) = self.while_down(now) {
                    return why;
                }
                continue;
            }
            let now_us = self.now_us(now);
            if self.pending.is_none() && !self.core.is_sending() {
                match self.tx.try_recv() {
                    Ok(item) => {
                        if let Err(e) = self.core.start(&item.msg, item.mask, now_us) {
                            tracing::debug!("CAN link: message not sent: {e}");
                        }
                    }
                    Err(TryRecvError::Empty) => {}
                    Err(TryRecvError::Disconnected) => return "the link was dropped".into(),
                }
            }
            if self.pending.is_none() {
                if let Some(f) = self.core.poll(now_us) {
                    let due = self.pacer.reserve(now, frame_bits(&f), just_wrote);
                    match to_socketcan(&f) {
                        Some(frame) => {
                            self.pending = Some(Pending {
                                frame,
                                len: f.data().len(),
                                due,
                                since: now,
                                busy: false,
                            })
                        }
                        None => self.shared.counters.dropped_busy(),
                    }
                }
            }
            just_wrote = false;
            if let Some(p) = self.pending.as_mut() {
                if p.due <= now {
                    if let Some(sock) = &self.sock {
                        match write(sock, &p.frame) {
                            Ok(()) => {
                                if let Some(t) = &self.cfg.tap {
                                    match &p.frame {
                                        CanAnyFrame::Normal(d) => {
                                            (t.0)(false, d.raw_id(), false, d.data())
                                        }
                                        CanAnyFrame::Fd(d) => {
                                            (t.0)(false, d.raw_id(), true, d.data())
                                        }
                                        _ => {}
                                    }
                                }
                                self.shared.counters.written(p.len);
                                self.pending = None;
                                just_wrote = true;
                                continue;
                            }
                            Err(WriteError::Busy) if now - p.since < BUSY_LIMIT => p.busy = true,
                            Err(WriteError::Busy) => {
                                self.shared.counters.dropped_busy();
                                self.pending = None;
                                continue;
                            }
                            Err(WriteError::Down(e)) => {
                                self.go_down(now, format!("write: {e}"));
                                continue;
                            }
                        }
                    }
                }
            }
            // Wait for the socket, a send, the pending frame's time or an ISO-TP deadline.
            let mut until = now + self.cfg.io_timeout;
            match &self.pending {
                Some(p) if p.busy => until = until.min(now + BUSY_RETRY),
                Some(p) => until = until.min(p.due),
                None => {
                    if let Some(us) = self.core.next_deadline() {
                        until = until.min(self.t0 + Duration::from_micros(us));
                    }
                }
            }
            let fd = self.sock.as_ref().map(|s| s.as_raw_fd());
            let ready = wait(fd, &self.waker, until.saturating_duration_since(now));
            if ready.waker {
                self.waker.drain();
            }
            if ready.socket {
                if let Some(why) = self.read_batch() {
                    return why;
                }
            }
        }
        "stopped".into()
    }

    /// Reads up to [`READ_BATCH`] frames; `Some` if the link was dropped.
    fn read_batch(&mut self) -> Option<String> {
        for _ in 0..READ_BATCH {
            let Some(sock) = &self.sock else { return None };
            let c = &self.shared.counters;
            let f = match sock.read_frame() {
                Ok(CanAnyFrame::Normal(d)) => CanFrame::new(d.raw_id(), d.is_extended(), d.data()),
                Ok(CanAnyFrame::Fd(d)) => {
                    CanFrame::new_fd(d.raw_id(), d.is_extended(), d.is_brs(), d.data())
                }
                Ok(CanAnyFrame::Remote(_)) => {
                    c.rx_frames(0);
                    c.remote();
                    continue;
                }
                Ok(CanAnyFrame::Error(_)) => {
                    c.rx_frames(0);
                    c.bus_error();
                    continue;
                }
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => return None,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) if e.kind() == io::ErrorKind::InvalidData => {
                    c.unreadable();
                    continue;
                }
                Err(e) => {
                    self.go_down(Instant::now(), format!("read: {e}"));
                    return None;
                }
            };
            let Ok(f) = f else {
                c.unreadable();
                continue;
            };
            if let Some(t) = &self.cfg.tap {
                (t.0)(true, f.id(), f.is_fd(), f.data());
            }
            let now_us = self.now_us(Instant::now());
            if let Some(m) = self.core.on_frame(&f, now_us) {
                match self.rx.try_send(m) {
                    Ok(()) => {}
                    Err(TrySendError::Full(_)) => self.shared.counters.queue_full(),
                    Err(TrySendError::Disconnected(_)) => {
                        return Some("the link was dropped".into())
                    }
                }
            }
        }
        None
    }

    /// The interface went down or the socket failed: count it, drop the socket and the
    /// transfers in flight, and schedule a reopen.
    fn go_down(&mut self, now: Instant, why: String) {
        tracing::warn!("CAN link {}: down ({why}); reopening", self.cfg.iface);
        self.shared.counters.down();
        self.shared.set_down(Some(why));
        self.sock = None;
        // A frame taken from the core but not written: its message is lost (counted once).
        if self.pending.take().is_some() && !self.core.is_sending() {
            self.shared.counters.dropped_down();
        }
        self.core.reset();
        self.pacer.reset();
        self.backoff = BACKOFF_MIN;
        self.retry_at = now + BACKOFF_MIN;
    }

    /// While down: drops the messages queued meanwhile, and reopens when the interface is up
    /// again (backoff doubling up to the configured maximum). `Some` if the link was dropped.
    fn while_down(&mut self, now: Instant) -> Option<String> {
        loop {
            match self.tx.try_recv() {
                Ok(_) => self.shared.counters.dropped_down(),
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return Some("the link was dropped".into()),
            }
        }
        if now >= self.retry_at {
            let opened = if iface_up(&self.cfg.iface) {
                open_socket(&self.cfg.iface).map_err(|e| e.to_string())
            } else {
                Err(format!("{} is down", self.cfg.iface))
            };
            match opened {
                Ok(s) => {
                    tracing::info!("CAN link {}: up again", self.cfg.iface);
                    self.sock = Some(s);
                    self.shared.counters.up();
                    self.shared.set_down(None);
                    return None;
                }
                Err(why) => {
                    self.shared.set_down(Some(why));
                    self.retry_at = now + self.backoff;
                    self.backoff = (self.backoff * 2).min(self.cfg.reopen_backoff_max);
                }
            }
        }
        let until = self.retry_at.min(now + self.cfg.io_timeout);
        if wait(None, &self.waker, until.saturating_duration_since(now)).waker {
            self.waker.drain();
        }
        None
    }
}
