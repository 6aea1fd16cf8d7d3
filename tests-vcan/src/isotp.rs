//! The kernel's ISO-TP (ISO 15765-2) socket (`can-isotp` module): the reference implementation
//! our own ISO-TP is checked against. The socketcan crate opens raw sockets only; an ISO-TP
//! socket is a `SOCK_DGRAM` of protocol `CAN_ISOTP` bound to a (rx id, tx id) pair, and it reads
//! and writes whole reassembled payloads. Its options (`linux/can/isotp.h`) are set with
//! [`KernelIsoTpOpts`] before `bind`, as the kernel requires.

use crate::{io_ctx, Result};
use socket2::{Domain, Protocol, Socket as RawSocket, Type};
use socketcan::{CanAddr, Id, SocketOptions};
use std::io::{Read, Write};
use std::os::fd::{AsRawFd, RawFd};
use std::time::Duration;

/// `SOL_CAN_ISOTP` (`SOL_CAN_BASE` 100 + `CAN_ISOTP` 6) and its option names.
const SOL_CAN_ISOTP: i32 = 106;
const CAN_ISOTP_OPTS: i32 = 1;
const CAN_ISOTP_RECV_FC: i32 = 2;
const CAN_ISOTP_LL_OPTS: i32 = 5;
/// `can_isotp_options.flags` bits.
pub const CAN_ISOTP_TX_PADDING: u32 = 0x0004;
pub const CAN_ISOTP_RX_PADDING: u32 = 0x0008;
pub const CAN_ISOTP_CHK_PAD_LEN: u32 = 0x0010;
pub const CAN_ISOTP_CHK_PAD_DATA: u32 = 0x0020;
/// `CANFD_BRS`, `CANFD_MTU`.
const CANFD_BRS: u8 = 0x01;
const CANFD_MTU: u8 = 72;

/// What a kernel ISO-TP socket is set to before it is bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KernelIsoTpOpts {
    /// `can_isotp_options.flags`.
    pub flags: u32,
    /// TX and RX pad bytes.
    pub txpad: u8,
    pub rxpad: u8,
    /// Flow control this socket asks of a peer sending to it (`can_isotp_fc_options`):
    /// block size, STmin (raw FC byte), WFTmax.
    pub bs: u8,
    pub stmin: u8,
    pub wftmax: u8,
    /// CAN FD link layer: mtu 72, tx_dl 64, BRS (`can_isotp_ll_options`).
    pub fd: bool,
}

impl KernelIsoTpOpts {
    /// As `protocol/SPEC.md` §5.2 tells a Linux peer to talk to the crate: TX padding with
    /// 0xCC, and the strict receive checks (padding length and content 0xCC).
    pub const SPEC: KernelIsoTpOpts = KernelIsoTpOpts {
        flags: CAN_ISOTP_TX_PADDING
            | CAN_ISOTP_RX_PADDING
            | CAN_ISOTP_CHK_PAD_LEN
            | CAN_ISOTP_CHK_PAD_DATA,
        txpad: 0xCC,
        rxpad: 0xCC,
        bs: 0,
        stmin: 0,
        wftmax: 0,
        fd: false,
    };

    /// The same with the flow control `(bs, stmin)` this socket asks for.
    pub const fn with_fc(self, bs: u8, stmin: u8) -> Self {
        KernelIsoTpOpts { bs, stmin, ..self }
    }

    /// The same on the CAN FD link layer (or not).
    pub const fn with_fd(self, fd: bool) -> Self {
        KernelIsoTpOpts { fd, ..self }
    }
}

impl Default for KernelIsoTpOpts {
    /// The kernel's defaults (no padding, BS 0, STmin 0, classic CAN).
    fn default() -> Self {
        KernelIsoTpOpts {
            flags: 0,
            txpad: 0xCC,
            rxpad: 0xCC,
            bs: 0,
            stmin: 0,
            wftmax: 0,
            fd: false,
        }
    }
}

/// Largest payload read back (the kernel's default `max_pdu_size` is 8300).
pub const MAX_PDU: usize = 8300;

/// A bound kernel ISO-TP socket.
pub struct KernelIsoTp {
    sock: RawSocket,
}

impl AsRawFd for KernelIsoTp {
    fn as_raw_fd(&self) -> RawFd {
        self.sock.as_raw_fd()
    }
}

/// `setsockopt` through socketcan's safe byte-buffer setter.
impl SocketOptions for KernelIsoTp {}

impl KernelIsoTp {
    /// Opens an ISO-TP socket on `iface` that receives the peer's segments on `rx_id`, and
    /// sends its own segments and flow-control frames on `tx_id` (kernel default options).
    pub fn open(iface: &str, rx_id: impl Into<Id>, tx_id: impl Into<Id>) -> Result<Self> {
        Self::open_with(iface, rx_id, tx_id, &KernelIsoTpOpts::default())
    }

    /// As [`KernelIsoTp::open`], with options.
    pub fn open_with(
        iface: &str,
        rx_id: impl Into<Id>,
        tx_id: impl Into<Id>,
        opts: &KernelIsoTpOpts,
    ) -> Result<Self> {
        let sock = io_ctx(
            "socket(AF_CAN, SOCK_DGRAM, CAN_ISOTP)",
            RawSocket::new(
                Domain::from(libc::AF_CAN),
                Type::DGRAM,
                Some(Protocol::from(socketcan::socket::CAN_ISOTP)),
            ),
        )?;
        let this = Self { sock };
        // struct can_isotp_options { u32 flags; u32 frame_txtime; u8 ext_address;
        //                             u8 txpad_content; u8 rxpad_content; u8 rx_ext_address; }
        let mut o = Vec::with_capacity(12);
        o.extend_from_slice(&opts.flags.to_ne_bytes());
        o.extend_from_slice(&0u32.to_ne_bytes());
        o.extend_from_slice(&[0, opts.txpad, opts.rxpad, 0]);
        io_ctx(
            "CAN_ISOTP_OPTS",
            this.set_socket_option_bytes(SOL_CAN_ISOTP, CAN_ISOTP_OPTS, &o),
        )?;
        // struct can_isotp_fc_options { u8 bs; u8 stmin; u8 wftmax; }
        io_ctx(
            "CAN_ISOTP_RECV_FC",
            this.set_socket_option_bytes(
                SOL_CAN_ISOTP,
                CAN_ISOTP_RECV_FC,
                &[opts.bs, opts.stmin, opts.wftmax],
            ),
        )?;
        if opts.fd {
            // struct can_isotp_ll_options { u8 mtu; u8 tx_dl; u8 tx_flags; }
            io_ctx(
                "CAN_ISOTP_LL_OPTS",
                this.set_socket_option_bytes(
                    SOL_CAN_ISOTP,
                    CAN_ISOTP_LL_OPTS,
                    &[CANFD_MTU, 64, CANFD_BRS],
                ),
            )?;
        }
        let sock = this.sock;
        let addr = io_ctx(
            format!("ISO-TP address on {iface}"),
            CanAddr::from_iface_isotp(iface, rx_id, tx_id),
        )?;
        io_ctx(
            format!("bind ISO-TP on {iface}"),
            sock.bind(&addr.into_sock_addr()),
        )?;
        Ok(Self { sock })
    }

    /// Sends one payload (the kernel segments it: single frame, or first + consecutive frames
    /// paced by the peer's flow control).
    pub fn send(&self, payload: &[u8]) -> Result<()> {
        let n = io_ctx("ISO-TP write", (&self.sock).write(payload))?;
        if n != payload.len() {
            return Err(crate::Error::Protocol(format!(
                "ISO-TP write took {n} of {} bytes",
                payload.len()
            )));
        }
        Ok(())
    }

    /// Sends one payload without blocking on a transfer in progress: retries while the
    /// socket is busy (`EAGAIN`) for at most `timeout`.
    pub fn send_within(&self, payload: &[u8], timeout: Duration) -> Result<()> {
        io_ctx("ISO-TP nonblocking", self.sock.set_nonblocking(true))?;
        let start = std::time::Instant::now();
        loop {
            match (&self.sock).write(payload) {
                Ok(n) if n == payload.len() => return Ok(()),
                Ok(n) => {
                    return Err(crate::Error::Protocol(format!(
                        "ISO-TP write took {n} of {} bytes",
                        payload.len()
                    )))
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                    if start.elapsed() > timeout {
                        return Err(crate::Error::Timeout(timeout, "ISO-TP socket idle".into()));
                    }
                    std::thread::sleep(Duration::from_millis(1));
                }
                Err(e) => return io_ctx("ISO-TP write", Err(e)),
            }
        }
    }

    /// Receives one reassembled payload, waiting at most `timeout`.
    pub fn recv(&self, timeout: Duration) -> Result<Vec<u8>> {
        io_ctx(
            "ISO-TP read timeout",
            self.sock.set_read_timeout(Some(timeout)),
        )?;
        let mut buf = vec![0u8; MAX_PDU];
        let n = io_ctx("ISO-TP read", (&self.sock).read(&mut buf))?;
        buf.truncate(n);
        Ok(buf)
    }
}
