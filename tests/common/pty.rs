//! A pseudo-terminal pair made by socat (installed by `scripts/setup`): a serial line between
//! the daemon and a test's OBC.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// socat joining two ptys linked at `a` and `b` (raw, no echo); waits (≤ 10 s) for both links.
///
/// It holds none of the test's standard streams and dies with the thread that started it
/// (`PR_SET_PDEATHSIG`): a test that panics before it kills socat must not leave it running
/// with the test harness's stdout, which kept `scripts/test`'s `| tee` (and CI) waiting.
pub fn socat(a: &Path, b: &Path) -> Child {
    use std::os::unix::process::CommandExt;
    let _ = std::fs::remove_file(a);
    let _ = std::fs::remove_file(b);
    let mut cmd = Command::new("socat");
    cmd.arg(format!("pty,raw,echo=0,link={}", a.display()))
        .arg(format!("pty,raw,echo=0,link={}", b.display()))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    // SAFETY: prctl(2) is async-signal-safe; nothing else runs between fork and exec.
    unsafe {
        cmd.pre_exec(|| {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let c = cmd.spawn().expect("socat (installed by scripts/setup)");
    let t0 = Instant::now();
    while !(a.exists() && b.exists()) {
        assert!(t0.elapsed() < Duration::from_secs(10), "socat made no ptys");
        std::thread::sleep(Duration::from_millis(20));
    }
    c
}
