//! `iadcs.dbc` is generated from the crate's layouts (and checked to be current), and
//! cantools, an independent implementation, decodes frames this crate encodes into exactly
//! the values of every signal. cantools runs in the project's Python virtual environment
//! (`$ADCS_HIL_PYTHON`, made by scripts/setup), which scripts/setup must be able to make on a
//! machine whose python3 refuses `pip install` (PEP 668, Debian 12).
mod common;

use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::gen::{dbc, dbc_messages, dbc_scale, signal_name};
use common::{check_generated, leaves_full, read_leaf, require_tool};
use iadcs_protocol::can;
use iadcs_protocol::layout::{sample, Prim};
use iadcs_protocol::unit::Message;

#[test]
fn dbc_is_current() {
    check_generated("iadcs.dbc", &dbc());
}

/// The interpreter of the Python tools' venv: `$ADCS_HIL_PYTHON`, which scripts/test exports
/// (scripts/python-env names it, scripts/setup fills it).
fn adcs_hil_python() -> PathBuf {
    let python = std::env::var_os("ADCS_HIL_PYTHON").unwrap_or_else(|| {
        panic!(
            "ADCS_HIL_PYTHON is not set: it names the interpreter of the venv that scripts/setup \
             makes; run the tests with scripts/test, or run scripts/setup and then \
             `ADCS_HIL_PYTHON=$(scripts/python-env) cargo test`"
        )
    });
    let python = PathBuf::from(python);
    assert!(
        python.is_file(),
        "ADCS_HIL_PYTHON={} does not exist; run scripts/setup",
        python.display()
    );
    python
}

#[test]
fn cantools_decodes_every_signal_of_every_single_frame_message() {
    check_cantools_decodes_every_frame(&adcs_hil_python(), "venv");
}

/// Encodes 3 samples of every single-frame message and has `python` (with cantools) decode
/// them with `iadcs.dbc`: every signal must have the value the crate's layout gives.
fn check_cantools_decodes_every_frame(python: &Path, tag: &str) {
    let python_str = python.to_str().expect("interpreter path is UTF-8");
    require_tool(
        python_str,
        &["-c", "import cantools"],
        "PyPI package cantools in the project's venv",
    );
    let mut lines = String::new();
    let mut expected_signals = 0;
    let msgs = dbc_messages();
    assert!(msgs.len() > 150, "{} single-frame messages", msgs.len());
    for (i, (kind, op, id, ty)) in msgs.iter().enumerate() {
        for seed in 0..3u32 {
            let mut p = [0u8; 8];
            let n = sample(ty, seed * 1000 + i as u32, &mut p);
            let m = Message::decode(*kind, op.id(), &p[..n]).unwrap();
            let f = can::encode_single(&m, can::UNIT_ADDRESS, false, false).unwrap();
            assert_eq!(f.id(), *id);
            let data = f.data();
            let hexdata: String = data.iter().map(|b| format!("{b:02X}")).collect();
            write!(
                lines,
                "{:08X} {}",
                f.id(),
                if data.is_empty() { "-" } else { &hexdata }
            )
            .unwrap();
            leaves_full(ty, &mut |path, off, prim, _values, unit| {
                let (factor, _) = dbc_scale(unit);
                let raw = &data[off..off + prim.size()];
                let v = match prim {
                    Prim::U64 => u64::from_be_bytes(raw.try_into().unwrap()).to_string(),
                    Prim::F32 => format!("{:e}", read_leaf(prim, raw) * factor),
                    _ if factor == 1.0 => (read_leaf(prim, raw) as i64).to_string(),
                    _ => format!("{:e}", read_leaf(prim, raw) * factor),
                };
                write!(lines, " {}={v}", signal_name(path)).unwrap();
                expected_signals += 1;
            });
            lines.push('\n');
        }
    }
    let dir = std::env::temp_dir().join(format!("iadcs-dbc-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let frames = dir.join("frames.txt");
    std::fs::write(&frames, &lines).unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new(python)
        .arg(format!("{root}/tests/cantools_check.py"))
        .arg(format!("{root}/iadcs.dbc"))
        .arg(&frames)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "cantools disagrees:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        stdout.trim(),
        format!("cantools-ok {} {expected_signals}", msgs.len() * 3)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `python3` as on Debian 12 / Ubuntu 23.04+ (PEP 668): it forwards to the real interpreter
/// `{real}` but, like pip on an EXTERNALLY-MANAGED interpreter, refuses `-m pip install`
/// outside a virtual environment. Every call is logged to `{log}`.
const PEP668_PYTHON3: &str = r#"#!/bin/bash
echo "python3 $*" >>'{log}'
real='{real}'
prev='' pip=0
for a in "$@"; do
  if [ "$a" = -mpip ] || { [ "$prev" = -m ] && [ "$a" = pip ]; }; then pip=1; fi
  if [ "$pip" = 1 ] && [ "$a" = install ] &&
    "$real" -c 'import sys; sys.exit(sys.prefix != sys.base_prefix)'; then
    echo "REFUSED python3 $*" >>'{log}'
    echo "error: externally-managed-environment" >&2
    echo "This environment is externally managed (stub of PEP 668, see protocol/tests/dbc.rs)" >&2
    exit 1
  fi
  prev=$a
done
exec "$real" "$@"
"#;

/// A program that must not run in the test (`{name}`): logs and fails.
const REFUSING_TOOL: &str = r#"#!/bin/bash
echo "REFUSED {name} $*" >>'{log}'
echo "{name} is not available in this test: {why}" >&2
exit 1
"#;

fn write_executable(path: &Path, text: &str) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::write(path, text).unwrap();
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

fn run_setup(root: &Path, path_env: &std::ffi::OsStr, venv: &Path) -> (bool, String) {
    let out = Command::new("bash")
        .arg(root.join("scripts/setup"))
        .current_dir(root)
        .env("PATH", path_env)
        .env("ADCS_HIL_VENV", venv)
        .env_remove("ADCS_HIL_PYTHON")
        .output()
        .expect("bash runs scripts/setup");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

/// scripts/setup with `python3` refusing pip outside a venv (the PEP 668 stub above) and a
/// fresh `ADCS_HIL_VENV`: it makes the venv from PATH's python3 (no system site-packages, so a
/// cantools of the system interpreter cannot stand in), installs the pinned tools there, the
/// cantools check passes with the venv's interpreter, and a second run does nothing. apt-get
/// and pip are stubbed to fail: the Debian packages are in place (scripts/test ran setup).
#[test]
fn scripts_setup_makes_the_python_venv_where_system_pip_is_refused() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let tmp = std::env::temp_dir().join(format!("iadcs-setup-pep668-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let bin = tmp.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let log = tmp.join("calls.log");
    std::fs::write(&log, "").unwrap();

    let real = Command::new("python3")
        .args(["-c", "import sys; print(sys.executable)"])
        .output()
        .expect("python3 on PATH (scripts/setup installs Debian's python3)");
    assert!(real.status.success(), "python3 -c failed");
    let real = String::from_utf8(real.stdout).unwrap().trim().to_string();
    assert!(
        Path::new(&real).is_file(),
        "python3's sys.executable {real:?}"
    );
    let fill = |t: &str, name: &str, why: &str| {
        t.replace("{real}", &real)
            .replace("{log}", log.to_str().unwrap())
            .replace("{name}", name)
            .replace("{why}", why)
    };
    write_executable(&bin.join("python3"), &fill(PEP668_PYTHON3, "", ""));
    for tool in ["pip", "pip3"] {
        let why = "an externally managed system has no pip for the system interpreter";
        write_executable(&bin.join(tool), &fill(REFUSING_TOOL, tool, why));
    }
    for tool in ["apt-get", "sudo"] {
        let why = "run scripts/setup first; this test expects its Debian packages installed";
        write_executable(&bin.join(tool), &fill(REFUSING_TOOL, tool, why));
    }
    let mut path_env = bin.clone().into_os_string();
    path_env.push(":");
    path_env.push(std::env::var_os("PATH").unwrap_or_default());

    // The stub refuses like PEP 668 does (else this test could not fail on a system pip).
    let refused = Command::new(bin.join("python3"))
        .args(["-m", "pip", "install", "--dry-run", "cantools"])
        .output()
        .unwrap();
    assert!(!refused.status.success(), "the stub let pip install run");
    assert!(String::from_utf8_lossy(&refused.stderr).contains("externally-managed-environment"));
    std::fs::write(&log, "").unwrap();

    let venv = tmp.join("venv");
    let (ok, text) = run_setup(root, &path_env, &venv);
    let calls = std::fs::read_to_string(&log).unwrap();
    assert!(ok, "scripts/setup failed:\n{text}\nstub calls:\n{calls}");
    assert!(
        !calls.contains("REFUSED"),
        "refused calls:\n{calls}\nsetup:\n{text}"
    );
    assert!(
        calls.lines().any(|l| l.starts_with("python3 -m venv")),
        "setup did not make the venv with PATH's python3:\n{calls}"
    );
    let cfg = std::fs::read_to_string(venv.join("pyvenv.cfg")).expect("venv/pyvenv.cfg");
    assert!(
        cfg.contains("include-system-site-packages = false"),
        "venv sees the system's packages:\n{cfg}"
    );
    let python = venv.join("bin/python");
    let found = Command::new(&python)
        .args([
            "-c",
            "import sys, can, cantools; print(sys.prefix); print(can.__file__); print(cantools.__file__)",
        ])
        .output()
        .unwrap();
    assert!(
        found.status.success(),
        "{}",
        String::from_utf8_lossy(&found.stderr)
    );
    let venv_real = venv.canonicalize().unwrap();
    for line in String::from_utf8(found.stdout).unwrap().lines() {
        let p = Path::new(line).canonicalize().unwrap();
        assert!(
            p.starts_with(&venv_real),
            "{line} is not inside the venv {venv_real:?}"
        );
    }

    check_cantools_decodes_every_frame(&python, "pep668");

    // Idempotent: all present, so nothing is made, installed or printed.
    std::fs::write(&log, "").unwrap();
    let (ok, text) = run_setup(root, &path_env, &venv);
    let calls = std::fs::read_to_string(&log).unwrap();
    assert!(ok, "second scripts/setup failed:\n{text}");
    assert_eq!(text, "", "second scripts/setup did something");
    assert!(
        !calls.contains("-m venv") && !calls.contains("REFUSED"),
        "second setup:\n{calls}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}
