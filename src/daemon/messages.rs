//! What crosses the step thread's queues: plain `Copy` data, no heap, so that pushing and
//! popping never allocates.
//!
//! - [`Request`]: a decoded unit command (from any link) or a simulator-control command that
//!   needs the plant (fault injection, snapshots), with where to send the answer.
//! - [`Output`]: a unit-set message (reply or pushed telemetry) for a link, or a control reply.
//! - [`RecordMsg`]: what the recorder thread writes: truth rows, device rows, fault edges and
//!   every accepted command (what `adcs-hil replay` re-runs).

use std::net::SocketAddr;

use iadcs_protocol::{sim, unit, CommandId, MessageSet, MAX_PAYLOAD};

use crate::dynamics::plant::Truth;
use crate::link::Peer;
use crate::simulation::DeviceSample;

/// A request for the step thread.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Request {
    pub peer: Peer,
    /// The request's sequence number (UDP; 0 on the UART and CAN), echoed in the reply.
    pub seq: u16,
    pub body: Body,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Body {
    Unit(unit::Command),
    /// A simulator-control command the step thread handles (`InjectFault`, `ClearFault`,
    /// `Snapshot`); the loop-level ones (pause, step, clock) go on the control queue.
    Sim(sim::Command),
}

/// A message for a link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Output {
    /// A unit-set reply or pushed telemetry for `peer` (its link).
    Unit {
        peer: Peer,
        seq: u16,
        /// Simulation time when it was produced (the UDP header's time).
        sim_ns: i64,
        msg: unit::Message,
        /// `CLOCK_MONOTONIC` ns when the step thread produced it (the dispatcher measures the
        /// time to the wire from it).
        made_ns: u64,
        /// The wire bit-flip fault's bit error rate in force (0 = none): the serial and CAN
        /// links flip bits of this message's frames (SPEC §7 `BitFlips`).
        ber: f32,
    },
    /// A simulator-control reply on the control port.
    Sim {
        peer: SocketAddr,
        seq: u16,
        sim_ns: i64,
        msg: sim::Message,
    },
}

/// Which message set a recorded command belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CommandSet {
    Unit,
    Sim,
}

impl CommandSet {
    pub fn name(self) -> &'static str {
        match self {
            CommandSet::Unit => "unit",
            CommandSet::Sim => "sim",
        }
    }
}

/// An accepted command, as `commands.csv` keeps it: enough to apply it again at the same step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandRecord {
    /// Steps completed when it was handled (it applies from step `step` on).
    pub step: u64,
    pub sim_ns: i64,
    pub set: CommandSet,
    pub peer: Peer,
    pub id: CommandId,
    len: u16,
    payload: [u8; MAX_PAYLOAD],
}

impl CommandRecord {
    /// The record of `cmd` (encoded as on the wire).
    pub fn new<M: MessageSet>(step: u64, sim_ns: i64, peer: Peer, cmd: &M) -> Self {
        let mut payload = [0u8; MAX_PAYLOAD];
        let len = cmd.encode_payload(&mut payload).unwrap_or(0) as u16;
        CommandRecord {
            step,
            sim_ns,
            set: if M::SIM {
                CommandSet::Sim
            } else {
                CommandSet::Unit
            },
            peer,
            id: cmd.id(),
            len,
            payload,
        }
    }

    pub fn payload(&self) -> &[u8] {
        &self.payload[..usize::from(self.len)]
    }

    /// From its recorded fields (replay).
    pub fn from_parts(
        step: u64,
        sim_ns: i64,
        set: CommandSet,
        id: CommandId,
        bytes: &[u8],
    ) -> Option<Self> {
        if bytes.len() > MAX_PAYLOAD {
            return None;
        }
        let mut payload = [0u8; MAX_PAYLOAD];
        payload[..bytes.len()].copy_from_slice(bytes);
        Some(CommandRecord {
            step,
            sim_ns,
            set,
            peer: Peer::Serial,
            id,
            len: bytes.len() as u16,
            payload,
        })
    }
}

/// What the recorder thread writes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum RecordMsg {
    /// A `truth.csv` row.
    Truth(Truth),
    /// A `devices.csv` row.
    Devices(DeviceSample),
    /// A sample whose fault flags differ from the previous step's (`fault_events.csv`).
    FaultEdges(DeviceSample),
    /// A `commands.csv` row.
    Command(CommandRecord),
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The queues are preallocated: their element sizes set the daemon's memory.
    #[test]
    fn queue_elements_stay_small() {
        let (r, o, m) = (
            std::mem::size_of::<Request>(),
            std::mem::size_of::<Output>(),
            std::mem::size_of::<RecordMsg>(),
        );
        println!("Request {r} B, Output {o} B, RecordMsg {m} B");
        assert!(r <= 320 && o <= 320 && m <= 1024, "{r} {o} {m}");
    }
}
