//! Links: the transports between the emulated iADCS-100 and the flight software (UART in
//! [`serial`], CAN in [`can`]; UDP follows), and the simulator-control channel ([`control`]:
//! live faults). A link only moves bytes — and frames them with `iadcs-protocol` — and
//! never knows physics. Each runs its blocking I/O on its own threads with short timeouts,
//! talks to the rest of the daemon through bounded queues, and treats a vanished peer as a
//! clear, counted event (never a panic).

pub mod can;
pub mod control;
pub mod serial;

/// The wire bit-error fault as a link sees it: something that flips bits of an encoded frame.
/// The fault model (`devices::faults::BitFlipper`, one seeded stream per device) implements it,
/// so a link applies the fault without knowing the devices.
pub trait BitErrors {
    /// Flips each bit of `buf` independently with probability `bit_error_rate`; returns the
    /// number of bits flipped.
    fn flip_bits(&mut self, buf: &mut [u8], bit_error_rate: f64) -> u32;
}
