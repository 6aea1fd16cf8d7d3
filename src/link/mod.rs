//! Links: the transports between the emulated iADCS-100 and the flight software (UART in
//! [`serial`], CAN in [`can`]; UDP follows), and the simulator-control channel ([`control`]:
//! live faults). A link only moves bytes — and frames them with `iadcs-protocol` — and
//! never knows physics. Each runs its blocking I/O on its own threads with short timeouts,
//! talks to the rest of the daemon through bounded queues, and treats a vanished peer as a
//! clear, counted event (never a panic).

pub mod can;
pub mod control;
pub mod serial;
pub mod udp;

/// The wire bit-error fault as a link sees it: something that flips bits of an encoded frame.
/// The fault model (`devices::faults::BitFlipper`, one seeded stream per device) implements it,
/// so a link applies the fault without knowing the devices.
pub trait BitErrors {
    /// Flips each bit of `buf` independently with probability `bit_error_rate`; returns the
    /// number of bits flipped.
    fn flip_bits(&mut self, buf: &mut [u8], bit_error_rate: f64) -> u32;
}

/// Which link a frame came in on (and its reply goes out on).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LinkKind {
    Udp,
    Serial,
    Can,
}

impl LinkKind {
    pub const ALL: [LinkKind; 3] = [LinkKind::Udp, LinkKind::Serial, LinkKind::Can];

    pub fn name(self) -> &'static str {
        match self {
            LinkKind::Udp => "unit-udp",
            LinkKind::Serial => "serial",
            LinkKind::Can => "can",
        }
    }

    /// Index into per-link tables.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// Where a request came from, so that its reply (and a subscription's pushes) go back there.
/// Plain data (`Copy`, no allocation): it rides the step thread's queues.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Peer {
    /// A UDP source address.
    Udp(std::net::SocketAddr),
    /// The serial line (one peer: the other end of the UART).
    Serial,
    /// A CAN node address (the ISO-TP / single-frame source address).
    Can(u8),
}

impl Peer {
    pub fn link(&self) -> LinkKind {
        match self {
            Peer::Udp(_) => LinkKind::Udp,
            Peer::Serial => LinkKind::Serial,
            Peer::Can(_) => LinkKind::Can,
        }
    }
}

impl std::fmt::Display for Peer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Peer::Udp(a) => write!(f, "udp:{a}"),
            Peer::Serial => f.write_str("serial"),
            Peer::Can(a) => write!(f, "can:{a:#04x}"),
        }
    }
}
