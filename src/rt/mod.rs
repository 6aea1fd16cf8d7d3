//! The step thread's room: how it is paced and how late it runs.
//!
//! - [`clock`]: the four clock modes (`realtime`, `scaled:K`, `fast`, `lockstep`) and the
//!   [`clock::Pacer`], which paces [`crate::simulation::Simulation::step`] by absolute deadlines
//!   on `CLOCK_MONOTONIC`.
//! - [`lateness`]: the allocation-free lateness histogram (p50/p99/p99.9/max).
//! - [`sched`]: SCHED_FIFO, `mlockall` and CPU pinning, each a warning where refused.
//!
//! Not here yet: the step thread itself, its lock-free queues to the I/O side and the daemon
//! (`adcs-hil run`), which build on these.

pub mod clock;
pub mod lateness;
pub mod sched;
pub mod step_loop;
