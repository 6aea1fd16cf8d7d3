//! Real-time scheduling of the step thread: SCHED_FIFO priority, `mlockall`, CPU pinning
//! (POSIX.1-2008 `sched_setscheduler`, `mlockall`; Linux `sched_setaffinity`). Each is asked for
//! by the `[rt]` config section and each, where the system refuses it (no CAP_SYS_NICE, an
//! RLIMIT_MEMLOCK too small, a CPU that does not exist), is a warning, never a failure: a
//! bench without privileges still runs, it just says so.

/// What the step thread asks of the scheduler.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RtRequest {
    /// SCHED_FIFO priority 1…99 for the calling thread.
    pub fifo_priority: Option<i32>,
    /// Lock current and future pages in memory.
    pub mlockall: bool,
    /// Pin the calling thread to this CPU.
    pub cpu: Option<usize>,
}

/// One refused request and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RtWarning {
    pub what: &'static str,
    pub why: String,
}

impl std::fmt::Display for RtWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} not applied: {}", self.what, self.why)
    }
}

fn last_os_error() -> String {
    std::io::Error::last_os_error().to_string()
}

/// Applies `req` to the calling thread; returns a warning for every part the system refused.
pub fn apply(req: &RtRequest) -> Vec<RtWarning> {
    let mut warnings = Vec::new();
    if let Some(prio) = req.fifo_priority {
        // SAFETY: sched_param is plain data; pid 0 is the calling thread.
        let rc = unsafe {
            let min = libc::sched_get_priority_min(libc::SCHED_FIFO);
            let max = libc::sched_get_priority_max(libc::SCHED_FIFO);
            if prio < min || prio > max {
                warnings.push(RtWarning {
                    what: "SCHED_FIFO",
                    why: format!("priority {prio} outside {min}..={max}"),
                });
                0
            } else {
                let param = libc::sched_param {
                    sched_priority: prio,
                };
                libc::sched_setscheduler(0, libc::SCHED_FIFO, &param)
            }
        };
        if rc != 0 {
            warnings.push(RtWarning {
                what: "SCHED_FIFO",
                why: last_os_error(),
            });
        }
    }
    if req.mlockall {
        // SAFETY: no pointers; flags are valid.
        if unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } != 0 {
            warnings.push(RtWarning {
                what: "mlockall",
                why: last_os_error(),
            });
        }
    }
    if let Some(cpu) = req.cpu {
        let ncpu = std::thread::available_parallelism().map_or(1, |n| n.get());
        if cpu >= libc::CPU_SETSIZE as usize {
            warnings.push(RtWarning {
                what: "CPU pinning",
                why: format!("CPU {cpu} beyond CPU_SETSIZE"),
            });
        } else {
            // SAFETY: cpu_set_t is plain data, zeroed then filled by CPU_SET within its size.
            let rc = unsafe {
                let mut set: libc::cpu_set_t = std::mem::zeroed();
                libc::CPU_SET(cpu, &mut set);
                libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set)
            };
            if rc != 0 {
                warnings.push(RtWarning {
                    what: "CPU pinning",
                    why: format!("CPU {cpu} (of {ncpu} available): {}", last_os_error()),
                });
            }
        }
    }
    warnings
}

/// A held PM QoS CPU latency request (Linux `Documentation/power/pm_qos_interface.rst`): while
/// the file stays open the CPUs avoid idle states with an exit latency above the value.
pub struct DmaLatency(#[allow(dead_code)] std::fs::File);

/// Requests a CPU wake-up latency of 0 µs (what `cyclictest` asks for); a warning where the
/// system refuses (no such device, no permission).
pub fn hold_zero_dma_latency() -> Result<DmaLatency, RtWarning> {
    use std::io::Write;
    let warn = |e: std::io::Error| RtWarning {
        what: "cpu_dma_latency",
        why: e.to_string(),
    };
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/cpu_dma_latency")
        .map_err(warn)?;
    f.write_all(&0i32.to_ne_bytes()).map_err(warn)?;
    Ok(DmaLatency(f))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_asked_nothing_refused() {
        assert!(apply(&RtRequest::default()).is_empty());
    }

    #[test]
    fn impossible_requests_are_warnings_not_failures() {
        // Run in a thread of its own so a granted request does not change the test harness.
        let w = std::thread::spawn(|| {
            apply(&RtRequest {
                fifo_priority: Some(1000),
                mlockall: false,
                cpu: Some(100_000),
            })
        })
        .join()
        .expect("no panic");
        assert_eq!(w.len(), 2, "{w:?}");
        assert_eq!(w[0].what, "SCHED_FIFO");
        assert!(w[0].why.contains("outside"), "{}", w[0]);
        assert_eq!(w[1].what, "CPU pinning");
    }

    #[test]
    fn pinning_to_an_allowed_cpu_is_granted() {
        // The first CPU of this process's affinity mask (a cpuset may exclude CPU 0).
        // SAFETY: cpu_set_t is plain data filled by sched_getaffinity within its size.
        let cpu = unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            assert_eq!(
                libc::sched_getaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &mut set),
                0
            );
            (0..libc::CPU_SETSIZE as usize)
                .find(|&c| libc::CPU_ISSET(c, &set))
                .expect("some CPU allowed")
        };
        let w = std::thread::spawn(move || {
            apply(&RtRequest {
                cpu: Some(cpu),
                ..RtRequest::default()
            })
        })
        .join()
        .expect("no panic");
        assert!(w.is_empty(), "{w:?}");
    }
}
