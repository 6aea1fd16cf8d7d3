//! Child processes (can-utils tools) and knowing when they are listening.

use crate::{io_ctx, wait_until, Error, Result};
use std::process::{Child, Command, ExitStatus, Output};
use std::time::{Duration, Instant};

/// A child process that is killed and reaped when dropped, so a failing test leaves no tool
/// running that would disturb the next one.
pub struct Tool {
    name: String,
    child: Option<Child>,
}

impl Tool {
    /// Spawns `cmd`; `name` is used in messages.
    pub fn spawn(name: &str, cmd: &mut Command) -> Result<Self> {
        let child = io_ctx(format!("spawn {name}"), cmd.spawn())?;
        Ok(Self {
            name: name.to_owned(),
            child: Some(child),
        })
    }

    /// The process id.
    pub fn id(&self) -> u32 {
        self.child.as_ref().map_or(0, Child::id)
    }

    /// Takes the child's stdin (to write to it, then drop it for EOF).
    pub fn stdin(&mut self) -> Option<std::process::ChildStdin> {
        self.child.as_mut().and_then(|c| c.stdin.take())
    }

    /// Waits for the process to end, at most `timeout`; collects stdout/stderr if piped.
    pub fn wait_output(mut self, timeout: Duration) -> Result<Output> {
        let start = Instant::now();
        let mut child = self
            .child
            .take()
            .ok_or_else(|| Error::Protocol(format!("{} already reaped", self.name)))?;
        loop {
            match io_ctx(format!("wait {}", self.name), child.try_wait())? {
                Some(_) => {
                    return io_ctx(format!("collect {}", self.name), child.wait_with_output())
                }
                None if start.elapsed() > timeout => {
                    let _ = child.kill();
                    let _ = child.wait();
                    return Err(Error::Timeout(timeout, format!("{} to exit", self.name)));
                }
                None => std::thread::sleep(Duration::from_millis(10)),
            }
        }
    }

    /// Stops the process with SIGINT (can-utils tools finish cleanly on it) and waits for it.
    pub fn interrupt(mut self, timeout: Duration) -> Result<ExitStatus> {
        let mut child = self
            .child
            .take()
            .ok_or_else(|| Error::Protocol(format!("{} already reaped", self.name)))?;
        let pid = nix::unistd::Pid::from_raw(child.id() as i32);
        let _ = nix::sys::signal::kill(pid, nix::sys::signal::Signal::SIGINT);
        let start = Instant::now();
        loop {
            if let Some(status) = io_ctx(format!("wait {}", self.name), child.try_wait())? {
                return Ok(status);
            }
            if start.elapsed() > timeout {
                let _ = child.kill();
                let _ = child.wait();
                return Err(Error::Timeout(timeout, format!("{} to stop", self.name)));
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

impl Drop for Tool {
    fn drop(&mut self) {
        if let Some(mut child) = self.child.take() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// The CAN core's receiver lists: accept-all, filtered, inverted, single 11-bit id, single 29-bit
/// id (an ISO-TP socket's exact id lands there), error frames.
const RCVLISTS: [&str; 6] = ["all", "fil", "inv", "sff", "eff", "err"];

/// The number of CAN receivers (bound sockets' filters) registered on `iface`, from the CAN
/// core's `/proc/net/can/rcvlist_*`. A tool has started listening once this has grown.
pub fn receivers_on(iface: &str) -> Result<usize> {
    let mut n = 0;
    for list in RCVLISTS {
        let path = format!("/proc/net/can/rcvlist_{list}");
        let text = io_ctx(format!("read {path}"), std::fs::read_to_string(&path))?;
        n += text
            .lines()
            .filter(|l| l.split_whitespace().next() == Some(iface))
            .count();
    }
    Ok(n)
}

/// Waits until `iface` has more than `before` receivers.
pub fn wait_for_receivers(iface: &str, before: usize, timeout: Duration) -> Result<()> {
    wait_until(timeout, &format!("a new receiver on {iface}"), || {
        Ok(receivers_on(iface)? > before)
    })
}
