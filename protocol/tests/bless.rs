//! The generated-file checks (`check_generated`, `check_region`) themselves: blessing is
//! refused under CI and, where allowed, is followed by the same comparison, so a bless run can
//! still fail. The modes are passed explicitly (no environment variables are changed).
mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use common::{check_generated_at, check_region_at, Mode};

fn tmp(name: &str, content: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("bless-{name}"));
    std::fs::write(&p, content).unwrap();
    p
}

fn panic_text(r: std::thread::Result<()>) -> String {
    let e = r.expect_err("expected a panic");
    e.downcast_ref::<String>()
        .cloned()
        .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}

#[test]
fn mode_from_flags() {
    assert_eq!(Mode::new(false, false), Mode::Check);
    assert_eq!(Mode::new(false, true), Mode::Check);
    assert_eq!(Mode::new(true, false), Mode::Bless);
    let msg = panic_text(catch_unwind(|| {
        Mode::new(true, true);
    }));
    assert!(msg.contains("CI"), "{msg}");
}

#[test]
fn blessing_under_ci_leaves_the_file_alone() {
    let p = tmp("ci.txt", "committed\n");
    let r = catch_unwind(AssertUnwindSafe(|| {
        check_generated_at(&p, "ci.txt", "regenerated\n", Mode::new(true, true))
    }));
    assert!(panic_text(r).contains("refusing"));
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "committed\n");
}

#[test]
fn check_fails_on_a_stale_file_and_bless_rewrites_it() {
    let p = tmp("gen.txt", "old\n");
    let r = catch_unwind(AssertUnwindSafe(|| {
        check_generated_at(&p, "gen.txt", "new\n", Mode::Check)
    }));
    assert!(panic_text(r).contains("out of date"));
    check_generated_at(&p, "gen.txt", "new\n", Mode::Bless);
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "new\n");
    check_generated_at(&p, "gen.txt", "new\n", Mode::Check);
}

#[test]
fn bless_compares_what_it_wrote() {
    // Writing to /dev/null succeeds and reading it back gives nothing: a bless that only
    // wrote and returned would pass here.
    let r = catch_unwind(|| {
        check_generated_at(
            std::path::Path::new("/dev/null"),
            "null",
            "x\n",
            Mode::Bless,
        )
    });
    assert!(panic_text(r).contains("read back"));
}

#[test]
fn region_bless_rewrites_only_the_region_and_compares_it() {
    let doc = "head\n<!-- BEGIN t -->\nold\n<!-- END t -->\ntail\n";
    let p = tmp("region.md", doc);
    let r = catch_unwind(AssertUnwindSafe(|| {
        check_region_at(&p, "region.md", "t", "new\n", Mode::Check)
    }));
    assert!(panic_text(r).contains("out of date"));
    check_region_at(&p, "region.md", "t", "new\n", Mode::Bless);
    assert_eq!(
        std::fs::read_to_string(&p).unwrap(),
        "head\n<!-- BEGIN t -->\nnew\n<!-- END t -->\ntail\n"
    );
    check_region_at(&p, "region.md", "t", "new\n", Mode::Check);
    // Content that holds the region's own END marker cannot be read back as written: the
    // bless must fail rather than report success.
    let bad = "a\n<!-- END t -->\nb\n";
    let r = catch_unwind(AssertUnwindSafe(|| {
        check_region_at(&p, "region.md", "t", bad, Mode::Bless)
    }));
    assert!(panic_text(r).contains("read back"));
}
