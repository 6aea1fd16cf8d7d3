//! Links: the transports between the emulated iADCS-100 and the flight software (UART here;
//! UDP and CAN follow). A link only moves bytes — and frames them with `iadcs-protocol` — and
//! never knows physics. Each runs its blocking I/O on its own threads with short timeouts,
//! talks to the rest of the daemon through bounded queues, and treats a vanished peer as a
//! clear, counted event (never a panic).

pub mod serial;
