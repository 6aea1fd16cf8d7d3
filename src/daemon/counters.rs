//! Per-link counters: written by the link's I/O threads (relaxed atomics), read by the status
//! reply and the run summary.

use std::sync::atomic::{AtomicU64, Ordering};

use iadcs_protocol::Error as WireError;

macro_rules! counters {
    ($( $(#[$doc:meta])* $name:ident ),* $(,)?) => {
        /// A link's counters (cumulative).
        #[derive(Debug, Default)]
        pub struct LinkCounters {
            $( $(#[$doc])* pub $name: AtomicU64, )*
        }

        /// A snapshot of [`LinkCounters`].
        #[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
        pub struct LinkStats {
            $( $(#[$doc])* pub $name: u64, )*
        }

        impl LinkCounters {
            pub fn snapshot(&self) -> LinkStats {
                LinkStats { $( $name: self.$name.load(Ordering::Relaxed), )* }
            }
        }

        impl LinkStats {
            /// `(name, value)` of every counter, in declaration order.
            pub fn fields(&self) -> [(&'static str, u64); counters!(@count $($name)*)] {
                [$( (stringify!($name), self.$name), )*]
            }
        }
    };
    (@count $($x:ident)*) => { 0 $(+ counters!(@one $x))* };
    (@one $x:ident) => { 1 };
}

counters! {
    /// Frames received (intact or not).
    frames_in,
    bytes_in,
    /// Frames sent.
    frames_out,
    bytes_out,
    /// Frames dropped for a bad CRC.
    crc_errors,
    /// Well-framed messages with a command ID the set does not have (answered `UnknownCommand`).
    unknown_ids,
    /// Frames dropped as malformed (truncated, wrong length, bad version or flags, framing).
    malformed,
    /// Well-framed requests whose payload was refused (wrong length, value out of range).
    bad_payload,
    /// Messages of a kind the daemon does not take (a response or telemetry sent to it).
    wrong_kind,
    /// Messages of the other set (a control message on the unit port or the reverse).
    wrong_set,
    /// Requests dropped because the step thread's queue was full.
    queue_drops,
    /// Frames that could not be sent (socket error, full transmit queue, link down).
    send_errors,
    /// ISO-TP receptions abandoned (timeout, sequence error).
    isotp_timeouts,
    /// Distinct peers seen (source addresses).
    peers_seen,
    /// The link went down (peer vanished, device unplugged, interface down).
    link_down,
    /// Frames the recorder's capture queue refused (full).
    capture_drops,
}

impl LinkCounters {
    pub fn add(c: &AtomicU64, n: u64) {
        c.fetch_add(n, Ordering::Relaxed);
    }

    pub fn inc(c: &AtomicU64) {
        c.fetch_add(1, Ordering::Relaxed);
    }

    /// Counts a frame the framing layer refused, by kind.
    pub fn framing_error(&self, e: &WireError) {
        match e {
            WireError::BadCrc { .. } => Self::inc(&self.crc_errors),
            _ => Self::inc(&self.malformed),
        }
    }
}

impl LinkStats {
    /// Frames refused for any reason.
    pub fn errors(&self) -> u64 {
        self.crc_errors
            + self.unknown_ids
            + self.malformed
            + self.bad_payload
            + self.wrong_kind
            + self.wrong_set
    }
}
