//! SIGINT and SIGTERM as a request to stop: the handler only stores the signal number (an
//! atomic store is async-signal-safe); the long loops (simulate's steps, env's and propagate's
//! rows) check [`pending`] at each step boundary, stop there with whole rows flushed, and the
//! process exits with 128 + the signal number (130, 143), as a shell reports a killed child.
//! The handler is installed with `SA_RESETHAND`: a second Ctrl-C kills the process at once.
//!
//! SIGPIPE is reset to its default action ([`default_sigpipe`]): a process whose reader went
//! away (`adcs-hil … | head`) ends quietly, as Unix tools do, instead of failing its next
//! `println!` with a panic (Rust ignores SIGPIPE by default).

use std::sync::atomic::{AtomicI32, Ordering};

static CAUGHT: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    CAUGHT.store(sig, Ordering::SeqCst);
}

/// Installs the stop handler for SIGINT and SIGTERM.
pub fn install() {
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: a zeroed sigaction is valid (empty mask, no flags); the handler only does an
        // atomic store, which is async-signal-safe.
        unsafe {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            sa.sa_flags = libc::SA_RESTART | libc::SA_RESETHAND;
            libc::sigemptyset(&mut sa.sa_mask);
            if libc::sigaction(sig, &sa, std::ptr::null_mut()) != 0 {
                tracing::warn!(
                    "cannot install the signal handler: {}",
                    std::io::Error::last_os_error()
                );
            }
        }
    }
}

/// The stop signal received so far, if any.
pub fn pending() -> Option<i32> {
    match CAUGHT.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// `SIGINT`, `SIGTERM` or the number.
pub fn name(sig: i32) -> String {
    match sig {
        libc::SIGINT => "SIGINT".into(),
        libc::SIGTERM => "SIGTERM".into(),
        s => format!("signal {s}"),
    }
}

/// The conventional exit status of a run stopped by `sig`: 128 + its number.
pub fn exit_status(sig: i32) -> u8 {
    u8::try_from(128 + sig).unwrap_or(1)
}

/// Restores SIGPIPE's default action (end the process quietly).
pub fn default_sigpipe() {
    // SAFETY: setting a signal's disposition to SIG_DFL has no preconditions.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
