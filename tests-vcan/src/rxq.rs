//! Receiving raw CAN frames together with the kernel's drop counter (`SO_RXQ_OVFL`), so a flood
//! test can account for every frame: received + dropped on a full queue = sent.

use crate::{io_ctx, Error, Result};
use nix::sys::socket::{recvmsg, setsockopt, sockopt, ControlMessageOwned, MsgFlags};
use socketcan::{CanFdSocket, Socket, SocketOptions};
use std::io::IoSliceMut;
use std::os::fd::{AsFd, AsRawFd};
use std::time::Duration;

/// `CAN_EFF_FLAG`, `CAN_RTR_FLAG`, `CAN_ERR_FLAG` of `linux/can.h`.
pub const EFF_FLAG: u32 = 0x8000_0000;
pub const RTR_FLAG: u32 = 0x4000_0000;
pub const ERR_FLAG: u32 = 0x2000_0000;
/// `CANFD_BRS`, `CANFD_ESI` of `linux/can.h`.
pub const FD_BRS: u8 = 0x01;
pub const FD_ESI: u8 = 0x02;

/// One frame as read from the socket, in the kernel's layout (`struct can_frame` /
/// `struct canfd_frame`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RawFrame {
    /// The id word with its EFF/RTR/ERR flags.
    pub id_word: u32,
    /// Payload length (classic: 0..=8 (the DLC of a remote frame), FD: 0..=64).
    pub len: u8,
    /// FD frame (read as 72 bytes) rather than classic (16 bytes).
    pub fd: bool,
    /// FD flags (BRS, ESI); 0 for classic frames.
    pub flags: u8,
    pub data: [u8; 64],
}

impl RawFrame {
    fn parse(buf: &[u8]) -> Result<Self> {
        let fd = match buf.len() {
            16 => false,
            72 => true,
            n => return Err(Error::Protocol(format!("read {n} bytes: not a CAN frame"))),
        };
        let id_word = u32::from_ne_bytes([buf[0], buf[1], buf[2], buf[3]]);
        let len = buf[4];
        let max = if fd { 64 } else { 8 };
        if usize::from(len) > max {
            return Err(Error::Protocol(format!("frame length {len} > {max}")));
        }
        let mut data = [0u8; 64];
        data[..max].copy_from_slice(&buf[8..8 + max]);
        Ok(Self {
            id_word,
            len,
            fd,
            flags: if fd { buf[5] } else { 0 },
            data,
        })
    }

    pub fn is_extended(&self) -> bool {
        self.id_word & EFF_FLAG != 0
    }
    pub fn is_remote(&self) -> bool {
        self.id_word & RTR_FLAG != 0
    }
    pub fn is_error(&self) -> bool {
        self.id_word & ERR_FLAG != 0
    }
    /// The identifier without flags.
    pub fn raw_id(&self) -> u32 {
        if self.is_extended() {
            self.id_word & 0x1FFF_FFFF
        } else {
            self.id_word & 0x7FF
        }
    }
    /// The protocol crate's frame for a data frame; `None` for remote and error frames.
    pub fn to_proto(&self) -> Option<iadcs_protocol::can::CanFrame> {
        use iadcs_protocol::can::CanFrame;
        if self.is_remote() || self.is_error() {
            return None;
        }
        if self.fd {
            CanFrame::new_fd(
                self.raw_id(),
                self.is_extended(),
                self.flags & FD_BRS != 0,
                self.payload(),
            )
            .ok()
        } else {
            CanFrame::new(self.raw_id(), self.is_extended(), self.payload()).ok()
        }
    }

    /// The payload (empty for a remote frame).
    pub fn payload(&self) -> &[u8] {
        if self.is_remote() {
            &[]
        } else {
            &self.data[..usize::from(self.len)]
        }
    }
}

/// A raw socket (FD-capable, so it reads classic and FD frames) that reports the kernel's
/// cumulative count of frames dropped because its receive queue was full.
pub struct CountingReceiver {
    sock: CanFdSocket,
    dropped: u32,
}

impl CountingReceiver {
    /// Opens `iface`, with a receive buffer of `rcvbuf` bytes (`SO_RCVBUFFORCE`: root in the VM)
    /// and reads that give up after `timeout`.
    pub fn open(iface: &str, rcvbuf: usize, timeout: Duration) -> Result<Self> {
        let sock = io_ctx(format!("open {iface}"), CanFdSocket::open(iface))?;
        io_ctx(
            "SO_RCVBUFFORCE",
            sock.set_socket_option_int(
                libc::SOL_SOCKET,
                libc::SO_RCVBUFFORCE,
                i32::try_from(rcvbuf).unwrap_or(i32::MAX),
            ),
        )?;
        io_ctx("SO_RCVTIMEO", sock.set_read_timeout(timeout))?;
        setsockopt(&sock.as_fd(), sockopt::RxqOvfl, &1).map_err(|e| Error::Io {
            what: "SO_RXQ_OVFL".into(),
            source: e.into(),
        })?;
        Ok(Self { sock, dropped: 0 })
    }

    /// Changes how long a read waits before giving up.
    pub fn set_timeout(&self, timeout: Duration) -> Result<()> {
        io_ctx("SO_RCVTIMEO", self.sock.set_read_timeout(timeout))
    }

    /// The next frame, or `None` when nothing came within the timeout.
    pub fn recv(&mut self) -> Result<Option<RawFrame>> {
        self.recv_flags(MsgFlags::empty())
    }

    /// The next frame if one is queued (never waits).
    pub fn recv_nowait(&mut self) -> Result<Option<RawFrame>> {
        self.recv_flags(MsgFlags::MSG_DONTWAIT)
    }

    fn recv_flags(&mut self, flags: MsgFlags) -> Result<Option<RawFrame>> {
        let mut buf = [0u8; 72];
        let mut cmsg = nix::cmsg_space!(u32);
        let (n, dropped) = {
            let mut iov = [IoSliceMut::new(&mut buf)];
            match recvmsg::<()>(self.sock.as_raw_fd(), &mut iov, Some(&mut cmsg), flags) {
                Ok(msg) => {
                    let mut dropped = None;
                    if let Ok(cmsgs) = msg.cmsgs() {
                        for c in cmsgs {
                            if let ControlMessageOwned::RxqOvfl(d) = c {
                                dropped = Some(d);
                            }
                        }
                    }
                    (msg.bytes, dropped)
                }
                Err(nix::errno::Errno::EAGAIN) => return Ok(None),
                Err(e) => {
                    return Err(Error::Io {
                        what: "recvmsg".into(),
                        source: e.into(),
                    })
                }
            }
        };
        if let Some(d) = dropped {
            self.dropped = d;
        }
        RawFrame::parse(&buf[..n]).map(Some)
    }

    /// Frames the kernel dropped on this socket's full queue, as of the last frame received.
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    /// Sends a frame on the same socket (it does not come back to this socket).
    pub fn send(&self, f: &socketcan::CanAnyFrame) -> Result<()> {
        crate::bus::write_any(&self.sock, f)
    }
}
