//! Time on the wire of a CAN frame, and the [`Pacer`] that holds frames back until a real bus
//! would have carried them.
//!
//! Bit counts, worst case (every stuff bit the frame could need):
//!
//! ```text
//! classic:  S = A + 8n + 15            bits under bit stuffing (SOF .. CRC sequence)
//!           bits = S + 13 + ⌊(S − 1)/4⌋    (13: CRC delimiter, ACK slot + delimiter, EOF 7, IFS 3)
//!           A = 39 extended (SOF, 11-bit id, SRR, IDE, 18-bit id, RTR, r1, r0, DLC 4)
//!           A = 19 standard (SOF, 11-bit id, RTR, IDE, r0, DLC 4)
//!           → extended 80 + 8n + ⌊(53 + 8n)/4⌋: 80 bits empty, 160 bits at n = 8;
//!             the "67 + 8n" of the brief is S + 13 with no stuff bits.
//! CAN FD:   nominal rate: arbitration P (SOF .. BRS: 36 extended, 17 standard), its stuff
//!           bits ⌊(P − 1)/4⌋, and 12 (ACK slot + delimiter, EOF 7, IFS 3);
//!           data rate: ESI + DLC (5) + 8n, the rest of the dynamic stuff bits
//!           ⌊(P + 5 + 8n − 1)/4⌋ − ⌊(P − 1)/4⌋, stuff count 4, CRC 17 (n ≤ 16) or 21,
//!           fixed stuff bits 6 or 7 (one before the stuff count, one after every 4 bits),
//!           CRC delimiter 1.
//! ```
//!
//! Sources: the frame layouts of ISO 11898-1:2015 §10.4 (Bosch CAN 2.0B for classic frames;
//! Bosch "CAN with Flexible Data-Rate" v1.0 §3.1 for FD); the worst-case stuffing bound
//! ⌊(S − 1)/4⌋ of Davis, Burns, Bril and Lukkien, "Controller Area Network (CAN) schedulability
//! analysis: refuted, revisited and revised", Real-Time Systems 35 (2007), eq. 2 (160 bits for
//! an 8-byte extended frame). An FD frame without the bit-rate switch runs at the nominal rate
//! throughout.

use std::time::{Duration, Instant};

use iadcs_protocol::can::CanFrame;

/// Bits of one frame at each rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FrameBits {
    /// Bits at the nominal (arbitration) rate.
    pub nominal: u64,
    /// Bits at the FD data rate (0 for classic frames and FD frames without BRS).
    pub data: u64,
}

/// Worst-case bits of a classic data frame with `n` data bytes (module docs).
pub const fn classic_bits(n: u64, extended: bool) -> u64 {
    // SOF..DLC: ISO 11898-1:2015 §10.4.2 (extended: SRR, IDE, 18-bit extension, RTR, r1, r0).
    let a = if extended { 39 } else { 19 };
    let stuffed = a + 8 * n + 15; // + CRC sequence (15 bits, §10.4.2.6)
    stuffed + 13 + (stuffed - 1) / 4 // worst-case stuffing: Davis et al. 2007, eq. 2
}

/// Worst-case bits of a CAN FD data frame with `n` data bytes, split by rate (module docs).
pub const fn fd_bits(n: u64, extended: bool, brs: bool) -> FrameBits {
    // SOF..BRS: ISO 11898-1:2015 §10.4.2 (extended adds SRR, IDE and the 18-bit extension).
    let p = if extended { 36 } else { 17 };
    let arb_stuff = (p - 1) / 4;
    let dynamic = 5 + 8 * n; // ESI, DLC, data
    let data_stuff = (p + dynamic - 1) / 4 - arb_stuff;
    // Stuff count (3 + parity), CRC-17/21 and their fixed stuff bits: Bosch CAN FD v1.0 §3.1.1.
    let crc = if n <= 16 { 4 + 17 + 6 } else { 4 + 21 + 7 };
    let nominal = p + arb_stuff + 12; // ACK slot + delimiter, EOF, IFS
    let data = dynamic + data_stuff + crc + 1; // + CRC delimiter (the switch back)
    if brs {
        FrameBits { nominal, data }
    } else {
        FrameBits {
            nominal: nominal + data,
            data: 0,
        }
    }
}

/// Worst-case bits of `f` on the wire.
pub fn frame_bits(f: &CanFrame) -> FrameBits {
    let n = f.data().len() as u64;
    if f.is_fd() {
        fd_bits(n, f.is_extended(), f.is_brs())
    } else {
        FrameBits {
            nominal: classic_bits(n, f.is_extended()),
            data: 0,
        }
    }
}

/// Schedules frames at the pace of a CAN bus: each frame's bits at the nominal and data rates.
///
/// As the UART's pacer (`link::serial::Pacer`): times come from an anchor and bit counts (no
/// accumulated rounding); while the bus is busy the schedule continues, a late wake-up is
/// caught up but never gets ahead of the wire, and after the bus has gone idle the clock
/// restarts. Unlike a UART, a CAN frame reaches its receivers only once its last bit is on the
/// wire, so [`Pacer::reserve`] returns the time the frame is *complete*: the earliest time to
/// hand it to the socket.
#[derive(Debug, Clone)]
pub struct Pacer {
    bitrate: u64,
    data_bitrate: u64,
    anchor: Option<Instant>,
    bits: FrameBits,
}

impl Pacer {
    /// A pacer for a bus at `bitrate` bit/s nominal and `data_bitrate` bit/s in the FD data
    /// phase (each at least 1).
    pub fn new(bitrate: u32, data_bitrate: u32) -> Self {
        Pacer {
            bitrate: u64::from(bitrate.max(1)),
            data_bitrate: u64::from(data_bitrate.max(1)),
            anchor: None,
            bits: FrameBits::default(),
        }
    }

    /// Wire time of `bits`.
    pub fn wire_time(&self, bits: FrameBits) -> Duration {
        let ns = u128::from(bits.nominal) * 1_000_000_000 / u128::from(self.bitrate)
            + u128::from(bits.data) * 1_000_000_000 / u128::from(self.data_bitrate);
        Duration::from_nanos(u64::try_from(ns).unwrap_or(u64::MAX))
    }

    /// When the bus is free after everything reserved so far (`None` before the first frame).
    pub fn free_at(&self) -> Option<Instant> {
        self.anchor.map(|a| a + self.wire_time(self.bits))
    }

    /// Reserves the bus for a frame of `bits` and returns when it is complete on the wire.
    /// `continuing`: the frame was ready when the bus fell free (back to back with the
    /// previous one); otherwise a bus that is free by `now` restarts its clock at `now`.
    pub fn reserve(&mut self, now: Instant, bits: FrameBits, continuing: bool) -> Instant {
        match self.free_at() {
            Some(free) if continuing || free > now => {}
            _ => self.restart(now),
        }
        self.bits.nominal += bits.nominal;
        self.bits.data += bits.data;
        self.free_at().unwrap_or(now)
    }

    /// Forgets the schedule (the bus went down); the next frame starts a new one.
    pub fn reset(&mut self) {
        self.anchor = None;
        self.bits = FrameBits::default();
    }

    fn restart(&mut self, now: Instant) {
        self.anchor = Some(now);
        self.bits = FrameBits::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classic_bit_counts_are_the_published_worst_cases() {
        // Davis et al. 2007: 135 bits (11-bit id) and 160 bits (29-bit id) for 8 data bytes.
        assert_eq!(classic_bits(8, false), 135);
        assert_eq!(classic_bits(8, true), 160);
        // 67 + 8n without stuffing, plus ⌊(53 + 8n)/4⌋ stuff bits.
        for n in 0..=8 {
            assert_eq!(classic_bits(n, true), 67 + 8 * n + (53 + 8 * n) / 4);
        }
        assert_eq!(classic_bits(0, true), 80);
    }

    #[test]
    fn fd_bits_split_between_the_rates() {
        let b = fd_bits(64, true, true);
        // nominal: 36 + 8 stuff + 12; data: 517 + 130 stuff + 4 + 21 + 7 + 1.
        assert_eq!(
            b,
            FrameBits {
                nominal: 56,
                data: 680
            }
        );
        let small = fd_bits(8, true, true);
        assert_eq!(small.nominal, 56);
        assert_eq!(small.data, 69 + (35 + 69) / 4 - 8 + 27 + 1);
        // CRC-21 from 20 bytes on.
        assert_eq!(
            fd_bits(20, true, true).data - fd_bits(16, true, true).data,
            32 + 8 + 5
        );
        // Without BRS everything is nominal.
        let slow = fd_bits(64, true, false);
        assert_eq!(slow.nominal, 736);
        assert_eq!(slow.data, 0);
    }

    #[test]
    fn wire_time_at_500k_and_2m() {
        let p = Pacer::new(500_000, 2_000_000);
        // 160 bits at 500 kbit/s = 320 µs.
        let f = CanFrame::new(0x18DA_F130, true, &[0; 8]).unwrap();
        assert_eq!(p.wire_time(frame_bits(&f)), Duration::from_micros(320));
        // 56 bits at 500 k (112 µs) + 680 bits at 2 M (340 µs).
        let fd = CanFrame::new_fd(0x18DA_F130, true, true, &[0; 64]).unwrap();
        assert_eq!(p.wire_time(frame_bits(&fd)), Duration::from_micros(452));
    }

    #[test]
    fn frames_are_released_when_complete_back_to_back_and_caught_up_when_late() {
        let t0 = Instant::now();
        let mut p = Pacer::new(500_000, 2_000_000);
        let b = FrameBits {
            nominal: 160,
            data: 0,
        };
        let one = Duration::from_micros(320);
        assert_eq!(p.reserve(t0, b, false), t0 + one);
        // Queued behind it: complete one frame time later.
        assert_eq!(p.reserve(t0, b, true), t0 + 2 * one);
        // A late wake-up (10 ms) while continuing: caught up, the schedule does not slip.
        let late = t0 + Duration::from_millis(10);
        assert_eq!(p.reserve(late, b, true), t0 + 3 * one);
        // Not continuing and the bus idle since: the clock restarts at now.
        let t1 = t0 + Duration::from_secs(1);
        assert_eq!(p.reserve(t1, b, false), t1 + one);
        // Not continuing but the bus still busy: waits for it.
        assert_eq!(p.reserve(t1, b, false), t1 + 2 * one);
        p.reset();
        assert_eq!(p.free_at(), None);
    }
}
