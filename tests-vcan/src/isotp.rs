//! The kernel's ISO-TP (ISO 15765-2) socket (`can-isotp` module): the reference implementation
//! our own ISO-TP is checked against. The socketcan crate opens raw sockets only; an ISO-TP
//! socket is a `SOCK_DGRAM` of protocol `CAN_ISOTP` bound to a (rx id, tx id) pair, and it reads
//! and writes whole reassembled payloads.

use crate::{io_ctx, Result};
use socket2::{Domain, Protocol, Socket as RawSocket, Type};
use socketcan::{CanAddr, Id};
use std::io::{Read, Write};
use std::time::Duration;

/// A bound kernel ISO-TP socket.
pub struct KernelIsoTp {
    sock: RawSocket,
}

impl KernelIsoTp {
    /// Opens an ISO-TP socket on `iface` that receives the peer's segments on `rx_id`, and
    /// sends its own segments and flow-control frames on `tx_id`.
    pub fn open(iface: &str, rx_id: impl Into<Id>, tx_id: impl Into<Id>) -> Result<Self> {
        let sock = io_ctx(
            "socket(AF_CAN, SOCK_DGRAM, CAN_ISOTP)",
            RawSocket::new(
                Domain::from(libc::AF_CAN),
                Type::DGRAM,
                Some(Protocol::from(socketcan::socket::CAN_ISOTP)),
            ),
        )?;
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

    /// Receives one reassembled payload, waiting at most `timeout`.
    pub fn recv(&self, timeout: Duration) -> Result<Vec<u8>> {
        io_ctx(
            "ISO-TP read timeout",
            self.sock.set_read_timeout(Some(timeout)),
        )?;
        let mut buf = vec![0u8; 4096];
        let n = io_ctx("ISO-TP read", (&self.sock).read(&mut buf))?;
        buf.truncate(n);
        Ok(buf)
    }
}
