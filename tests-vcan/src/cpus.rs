//! Running a test on one online CPU (CPU hotplug, root in the VM).
//!
//! Why: Linux `can-isotp` (6.1, and mainline as of 2026) sends a consecutive frame and only
//! switches to "wait for flow control" when it processes the *echo* of that frame; an FC
//! that arrives before the echo is handled is silently dropped (`isotp_rcv_fc` returns while
//! the state is still `ISOTP_SENDING`), and the transfer dies 1 s later. On a real bus an FC
//! cannot beat the echo (it needs bus time after the CF's TX-complete), but on vcan with two
//! CPUs a userspace peer that answers at once can: the frame reaches our raw socket before the
//! kernel's own echo receiver on the other CPU. With one CPU online, the echo is always
//! handled in the same softirq before userspace runs, so the kernel behaves as on a bus.

use crate::{io_ctx, Result};

/// Takes every CPU but CPU 0 offline while it lives; puts them back on drop.
pub struct OneCpu {
    offlined: Vec<String>,
}

impl OneCpu {
    /// Offlines CPUs 1.. (those that can be hotplugged and are online).
    pub fn take() -> Result<Self> {
        let mut offlined = Vec::new();
        for cpu in 1..64 {
            let path = format!("/sys/devices/system/cpu/cpu{cpu}/online");
            let Ok(state) = std::fs::read_to_string(&path) else {
                continue;
            };
            if state.trim() == "1" {
                io_ctx(format!("write 0 to {path}"), std::fs::write(&path, "0"))?;
                offlined.push(path);
            }
        }
        Ok(OneCpu { offlined })
    }

    /// How many CPUs were taken offline.
    pub fn offlined(&self) -> usize {
        self.offlined.len()
    }
}

impl Drop for OneCpu {
    fn drop(&mut self) {
        for path in &self.offlined {
            if let Err(e) = std::fs::write(path, "1") {
                eprintln!("could not bring {path} back online: {e}");
            }
        }
    }
}

/// Pins the calling thread to `cpu` (sched_setaffinity(2) on thread id 0, the caller).
///
/// Why: vcan hands every frame to `netif_rx`, which queues it on the backlog of the CPU the
/// writer runs on, and each CPU's softirq drains its own backlog. A sender thread that migrates
/// between CPUs can therefore have a later frame delivered before an earlier one still queued
/// on a busy CPU (seen under a cangen flood on two TCG vCPUs: one swap in 6382 frames). A node on
/// a real bus cannot be overtaken by itself; a pinned sender on vcan cannot either.
pub fn pin_current_thread(cpu: usize) -> Result<()> {
    // SAFETY: cpu_set_t is plain data, zero is a valid (empty) set, and the pointer and size
    // passed are those of a live local.
    let rc = unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        libc::CPU_SET(cpu, &mut set);
        libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set)
    };
    io_ctx(
        format!("pin this thread to CPU {cpu}"),
        if rc == 0 {
            Ok(())
        } else {
            Err(std::io::Error::last_os_error())
        },
    )
}
