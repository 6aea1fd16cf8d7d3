//! The crate pulls in no `std`: `cargo check` of the `#![no_std] #![no_main]` binary in
//! `protocol/nostd-check/` (its own workspace, `panic = "abort"`) fails with E0152 (duplicate
//! lang item `panic_impl`) if any dependency links `std`.
use std::process::Command;

#[test]
fn a_no_std_no_main_binary_using_the_crate_checks() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new(env!("CARGO"))
        .args([
            "check",
            "--quiet",
            "--locked",
            "--target",
            "x86_64-unknown-linux-gnu",
            "--manifest-path",
        ])
        .arg(format!("{root}/nostd-check/Cargo.toml"))
        // the check's own target dir; nothing from this test's build may leak into it
        .env("CARGO_TARGET_DIR", format!("{root}/nostd-check/target"))
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("CARGO_BUILD_TARGET")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "the no_std check binary does not build (std pulled in?):\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
