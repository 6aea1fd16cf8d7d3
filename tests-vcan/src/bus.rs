//! `iadcs-protocol` on a real SocketCAN interface: frame conversions between the crate's
//! `CanFrame` and socketcan's, a driver that runs a protocol engine (a [`can::Endpoint`] or a
//! bare ISO-TP [`isotp::Sender`]/[`isotp::Receiver`] pair) on a raw socket with the wall clock,
//! and a wire monitor with kernel timestamps.

use crate::{io_ctx, Error, Result};
use iadcs_protocol::can::{self, CanFrame};
use iadcs_protocol::isotp::{self, Pci, RxEvent};
use iadcs_protocol::unit::Message;
use socketcan::id::FdFlags;
use socketcan::{
    CanAnyFrame, CanDataFrame, CanFdFrame, CanFdSocket, EmbeddedFrame, ExtendedId, Frame, Id,
    Socket, SocketOptions, StandardId,
};
use std::time::{Duration, Instant, SystemTime};

/// The crate's frame for a data frame read from the bus; `None` for remote and error frames
/// (the protocol has neither).
pub fn to_proto(f: &CanAnyFrame) -> Option<CanFrame> {
    match f {
        CanAnyFrame::Normal(d) => CanFrame::new(d.raw_id(), d.is_extended(), d.data()).ok(),
        CanAnyFrame::Fd(d) => {
            CanFrame::new_fd(d.raw_id(), d.is_extended(), d.is_brs(), d.data()).ok()
        }
        CanAnyFrame::Remote(_) | CanAnyFrame::Error(_) => None,
    }
}

fn id_of(f: &CanFrame) -> Result<Id> {
    let bad = || Error::Protocol(format!("bad id {:X}", f.id()));
    Ok(if f.is_extended() {
        Id::Extended(ExtendedId::new(f.id()).ok_or_else(bad)?)
    } else {
        Id::Standard(StandardId::new(u16::try_from(f.id()).map_err(|_| bad())?).ok_or_else(bad)?)
    })
}

/// socketcan's frame for one of the crate's.
pub fn from_proto(f: &CanFrame) -> Result<CanAnyFrame> {
    let id = id_of(f)?;
    let bad = || Error::Protocol(format!("frame not representable: {f:?}"));
    Ok(if f.is_fd() {
        let flags = if f.is_brs() {
            FdFlags::BRS
        } else {
            FdFlags::empty()
        };
        CanAnyFrame::Fd(CanFdFrame::with_flags(id, f.data(), flags).ok_or_else(bad)?)
    } else {
        CanAnyFrame::Normal(CanDataFrame::new(id, f.data()).ok_or_else(bad)?)
    })
}

/// Writes a frame, retrying while the interface queue is full (`ENOBUFS`).
pub fn write_any(sock: &CanFdSocket, f: &CanAnyFrame) -> Result<()> {
    let start = Instant::now();
    loop {
        let r = match f {
            CanAnyFrame::Normal(d) => sock.write_frame(d),
            CanAnyFrame::Fd(d) => sock.write_frame(d),
            CanAnyFrame::Remote(r) => sock.write_frame(r),
            CanAnyFrame::Error(_) => {
                return Err(Error::Protocol("cannot send error frames".into()))
            }
        };
        match r {
            Ok(()) => return Ok(()),
            Err(e) if e.raw_os_error() == Some(libc::ENOBUFS) && start.elapsed().as_secs() < 5 => {
                std::thread::sleep(Duration::from_micros(200))
            }
            Err(e) => return io_ctx("write frame", Err(e)),
        }
    }
}

/// A protocol engine the [`Driver`] runs: produces frames to send, consumes frames read.
pub trait Engine {
    /// What a completed reception yields.
    type Out;
    /// The next frame to send now, if any.
    fn poll(&mut self, now_us: u64) -> iadcs_protocol::Result<Option<CanFrame>>;
    /// A frame from the bus.
    fn receive(&mut self, f: &CanFrame, now_us: u64) -> iadcs_protocol::Result<Option<Self::Out>>;
    /// Whether a transmission is still in progress.
    fn sending(&self) -> bool;
}

impl Engine for can::Endpoint {
    type Out = Message;
    fn poll(&mut self, now_us: u64) -> iadcs_protocol::Result<Option<CanFrame>> {
        can::Endpoint::poll(self, now_us)
    }
    fn receive(&mut self, f: &CanFrame, now_us: u64) -> iadcs_protocol::Result<Option<Message>> {
        can::Endpoint::receive(self, f, now_us)
    }
    fn sending(&self) -> bool {
        self.is_sending()
    }
}

/// A bare ISO-TP channel of the crate (no messages: any bytes, any length up to `N`), on a
/// pair of 29-bit ids.
pub struct RawChannel<const N: usize> {
    pub tx: isotp::Sender<N>,
    pub rx: isotp::Receiver<N>,
    pub tx_id: u32,
    pub rx_id: u32,
    pub fd: bool,
}

impl<const N: usize> RawChannel<N> {
    /// A channel sending on `tx_id` and receiving on `rx_id`.
    pub fn new(cfg: isotp::Config, tx_id: u32, rx_id: u32, fd: bool) -> Self {
        RawChannel {
            tx: isotp::Sender::new(cfg),
            rx: isotp::Receiver::new(cfg),
            tx_id,
            rx_id,
            fd,
        }
    }

    fn wrap(&self, f: &isotp::Frame) -> iadcs_protocol::Result<CanFrame> {
        if self.fd {
            CanFrame::new_fd(self.tx_id, true, true, f.data())
        } else {
            CanFrame::new(self.tx_id, true, f.data())
        }
    }
}

impl<const N: usize> Engine for RawChannel<N> {
    type Out = Vec<u8>;
    fn poll(&mut self, now_us: u64) -> iadcs_protocol::Result<Option<CanFrame>> {
        if let Some(f) = self.rx.poll(now_us)? {
            return self.wrap(&f).map(Some);
        }
        match self.tx.poll(now_us)? {
            Some(f) => self.wrap(&f).map(Some),
            None => Ok(None),
        }
    }
    fn receive(&mut self, f: &CanFrame, now_us: u64) -> iadcs_protocol::Result<Option<Vec<u8>>> {
        if !f.is_extended() || f.id() != self.rx_id || f.is_fd() != self.fd {
            return Ok(None);
        }
        if let Ok(Pci::FlowControl {
            status,
            block_size,
            st_min,
        }) = isotp::parse(f.data())
        {
            self.tx
                .on_flow_control(status, block_size, st_min, now_us)?;
            return Ok(None);
        }
        match self.rx.on_frame(f.data(), now_us)? {
            RxEvent::InProgress => Ok(None),
            RxEvent::Complete(n) => Ok(Some(self.rx.message(n).to_vec())),
        }
    }
    fn sending(&self) -> bool {
        self.tx.is_busy()
    }
}

/// Runs an [`Engine`] on a raw socket: every frame the engine emits is written, every frame
/// read is fed to it, with the time in µs since the driver was made.
pub struct Driver<E: Engine> {
    pub engine: E,
    sock: CanFdSocket,
    t0: Instant,
    /// Frames written.
    pub sent: u64,
    /// Frames read (data frames fed to the engine).
    pub read: u64,
}

impl<E: Engine> Driver<E> {
    /// Opens `iface` for `engine`.
    pub fn open(iface: &str, engine: E) -> Result<Self> {
        let sock = io_ctx(format!("open {iface}"), CanFdSocket::open(iface))?;
        io_ctx(
            "SO_RCVBUFFORCE",
            sock.set_socket_option_int(libc::SOL_SOCKET, libc::SO_RCVBUFFORCE, 8 << 20),
        )?;
        Ok(Driver {
            engine,
            sock,
            t0: Instant::now(),
            sent: 0,
            read: 0,
        })
    }

    /// Keeps only 29-bit data frames whose low id byte is `addr` (kernel filter): for an OBC
    /// the unit's single frames and its ISO-TP channel (SPEC §5: both end in the unit's node
    /// address), so that a flood of other traffic never fills this socket's queue.
    pub fn only_node(&self, addr: u8) -> Result<()> {
        let f = socketcan::CanFilter::new(
            u32::from(addr) | libc::CAN_EFF_FLAG,
            0xFF | libc::CAN_EFF_FLAG | libc::CAN_RTR_FLAG,
        );
        io_ctx("CAN_RAW_FILTER", self.sock.set_filters(&[f]))
    }

    /// µs since the driver was made.
    pub fn now_us(&self) -> u64 {
        u64::try_from(self.t0.elapsed().as_micros()).unwrap_or(u64::MAX)
    }

    /// Writes every frame the engine has due now.
    pub fn flush(&mut self) -> Result<()> {
        loop {
            let now = self.now_us();
            let f = self
                .engine
                .poll(now)
                .map_err(|e| Error::Protocol(format!("engine poll: {e}")))?;
            let Some(f) = f else { return Ok(()) };
            write_any(&self.sock, &from_proto(&f)?)?;
            self.sent += 1;
        }
    }

    /// Pumps frames both ways until the engine has delivered one reception and is not
    /// sending (`want_rx`), or just until it is not sending; at most `timeout`. Returns
    /// what was received.
    pub fn pump(&mut self, want_rx: bool, timeout: Duration) -> Result<Option<E::Out>> {
        let start = Instant::now();
        let mut got = None;
        loop {
            self.flush()?;
            if (!want_rx || got.is_some()) && !self.engine.sending() {
                return Ok(got);
            }
            if start.elapsed() > timeout {
                return Err(Error::Timeout(
                    timeout,
                    format!(
                        "engine: received {}, sending {}",
                        got.is_some(),
                        self.engine.sending()
                    ),
                ));
            }
            match self.sock.read_frame_timeout(Duration::from_millis(1)) {
                Ok(any) => {
                    if let Some(f) = to_proto(&any) {
                        self.read += 1;
                        let now = self.now_us();
                        match self.engine.receive(&f, now) {
                            Ok(Some(out)) => {
                                if got.is_some() {
                                    return Err(Error::Protocol("two receptions".into()));
                                }
                                got = Some(out);
                            }
                            Ok(None) => {}
                            Err(e) => {
                                return Err(Error::Protocol(format!("engine receive {f:?}: {e}")))
                            }
                        }
                    }
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::TimedOut | std::io::ErrorKind::WouldBlock
                    ) => {}
                Err(e) => return io_ctx("read frame", Err(e)),
            }
        }
    }
}

/// A frame seen on the wire, with the kernel's receive time stamp.
#[derive(Debug, Clone)]
pub struct Seen {
    pub t: SystemTime,
    pub frame: CanFrame,
}

/// A raw socket that records what goes over the wire (every other socket's frames).
pub struct Monitor {
    sock: CanFdSocket,
}

impl Monitor {
    /// Opens `iface` with kernel time stamps and a large receive queue.
    pub fn open(iface: &str) -> Result<Self> {
        let sock = io_ctx(format!("open {iface}"), CanFdSocket::open(iface))?;
        io_ctx(
            "SO_RCVBUFFORCE",
            sock.set_socket_option_int(libc::SOL_SOCKET, libc::SO_RCVBUFFORCE, 16 << 20),
        )?;
        io_ctx("SO_TIMESTAMPNS", sock.set_recv_timestamp(true))?;
        io_ctx(
            "SO_RCVTIMEO",
            sock.set_read_timeout(Duration::from_millis(200)),
        )?;
        Ok(Monitor { sock })
    }

    /// Everything queued until the wire has been quiet for 200 ms.
    pub fn drain(&self) -> Result<Vec<Seen>> {
        let mut v = Vec::new();
        loop {
            match self.sock.read_frame_with_timestamp() {
                Ok((any, t)) => {
                    if let Some(frame) = to_proto(&any) {
                        v.push(Seen { t, frame });
                    }
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::TimedOut | std::io::ErrorKind::WouldBlock
                    ) =>
                {
                    return Ok(v)
                }
                Err(e) => return io_ctx("monitor read", Err(e)),
            }
        }
    }
}
