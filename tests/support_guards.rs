//! The shared test support (tests/common/) fails where the checks it replaced passed: a NaN or
//! infinite value, no value, two sequences of different lengths, a reference with a missing
//! row or a cell that is not a number, and an allocation counter that does not count.

mod common;

use common::alloc::allocations;
use common::check::{amax, finite, max_abs, max_abs_err, max_of, max_rel_err, zip_exact, Worst};
use common::csv::Table;
use common::data;
use common::orekit::{read_orekit, OREKIT_ROWS};
use common::series::{slope, AngleUnwrap};
use nalgebra::Vector3;
use std::sync::atomic::{AtomicBool, Ordering};

#[global_allocator]
static GLOBAL: common::alloc::Counting = common::alloc::Counting;

const OREKIT_C: &str = "orekit/orekit_c_egm2008_70_sun_moon.csv";

/// What the old accumulators did: `f64::max` and nalgebra's `amax` keep the other operand when
/// one is NaN, so `worst = worst.max(err)` passed a NaN row.
#[test]
fn f64_max_and_amax_drop_nan() {
    assert_eq!(0.5f64.max(f64::NAN), 0.5);
    assert_eq!(f64::NAN.max(0.5), 0.5);
    assert_eq!(Vector3::new(f64::NAN, 1.0, 0.0).amax(), 1.0);
    assert_eq!(Vector3::new(0.0, f64::NAN, 1.0).abs().max(), 1.0);
}

#[test]
fn worst_is_the_maximum_and_where_it_is() {
    let mut w = Worst::new("err");
    for x in [0.1, 0.4, -1.0, 0.4, 0.2] {
        w.push(x);
    }
    assert_eq!((w.finite_max(), w.at(), w.count()), (0.4, 1, 5));
    assert_eq!(max_of("x", [-3.0, -2.0]), -2.0);
    assert_eq!(max_abs("x", [-3.0, 2.0]), 3.0);
    assert_eq!(amax("x", &Vector3::new(1.0, -4.0, 2.0)), 4.0);
    assert_eq!(max_abs_err("x", &[1.0, 2.0], &[1.5, 2.25]), 0.5);
    assert_eq!(max_rel_err("x", &[2.0, 3.0], &[4.0, 3.0]), 0.5);
    let mut l = Worst::new("err");
    l.push_labelled(0.1, || "a");
    l.push_labelled(0.3, || "b");
    l.push_labelled(0.2, || "c");
    assert_eq!(l.label(), "b");
}

#[test]
#[should_panic(expected = "|dr| (m): non-finite value NaN at index 2")]
fn worst_fails_on_a_nan_row() {
    let mut w = Worst::new("|dr| (m)");
    for x in [0.1, 0.3, f64::NAN, 0.2] {
        w.push(x);
    }
}

#[test]
#[should_panic(expected = "err: non-finite value inf at index 1")]
fn worst_fails_on_an_infinite_value() {
    let mut w = Worst::new("err");
    w.push(0.0);
    w.push(f64::INFINITY);
}

#[test]
#[should_panic(expected = "err: non-finite value NaN at index 0 (case 7 He)")]
fn a_labelled_nan_names_its_label() {
    Worst::new("err").push_labelled(f64::NAN, || "case 7 He");
}

#[test]
#[should_panic(expected = "err: no values (empty input)")]
fn worst_fails_on_no_values() {
    Worst::new("err").finite_max();
}

#[test]
#[should_panic(expected = "x: no values (empty input)")]
fn max_of_fails_on_empty_input() {
    max_of("x", std::iter::empty());
}

#[test]
#[should_panic(expected = "dB: non-finite value NaN at index 0")]
fn checked_amax_fails_where_amax_drops_the_nan() {
    amax("dB", &Vector3::new(f64::NAN, 1.0, 0.0));
}

#[test]
#[should_panic(expected = "x: non-finite value NaN at index 1")]
fn max_abs_err_fails_on_a_nan_reference() {
    max_abs_err("x", &[1.0, 2.0], &[1.0, f64::NAN]);
}

#[test]
#[should_panic(expected = "x: 2 values against 3 reference values")]
fn max_abs_err_fails_on_a_missing_row() {
    max_abs_err("x", &[1.0, 2.0], &[1.0, 2.0, 3.0]);
}

#[test]
#[should_panic(expected = "x: non-finite value inf at index 0")]
fn max_rel_err_fails_on_a_zero_reference() {
    max_rel_err("x", &[1.0], &[0.0]);
}

#[test]
#[should_panic(expected = "rows: 3 values against 2 reference values")]
fn zip_exact_fails_where_zip_stops_at_the_shorter() {
    let _ = zip_exact("rows", &[1, 2, 3], &[1, 2]).count();
}

#[test]
#[should_panic(expected = "rest: non-finite value NaN")]
fn finite_fails_before_a_clamp_hides_the_nan() {
    let _ = finite("rest", f64::NAN).max(0.0);
}

#[test]
#[should_panic(expected = "slope samples: 3 values against 2 reference values")]
fn slope_fails_on_series_of_different_length() {
    slope(&[0.0, 1.0, 2.0], &[0.0, 1.0]);
}

#[test]
fn angle_unwrap_continues_through_the_wrap() {
    let mut u = AngleUnwrap::default();
    let tau = std::f64::consts::TAU;
    let got: Vec<f64> = [tau - 0.2, tau - 0.1, 0.0, 0.1].map(|a| u.next(a)).to_vec();
    assert!(max_abs_err("unwrapped", &got, &[tau - 0.2, tau - 0.1, tau, tau + 0.1]) < 1e-12);
    assert!((slope(&[0.0, 1.0, 2.0, 3.0], &got) - 0.1).abs() < 1e-12);
}

/// The reference as shipped reads, with its row count.
#[test]
fn the_orekit_reference_has_its_rows() {
    let rows = read_orekit(OREKIT_C);
    assert_eq!(rows.len(), OREKIT_ROWS);
    assert_eq!((rows[0].t_s, rows[OREKIT_ROWS - 1].t_s), (0.0, 86400.0));
}

/// The same text with its last row cut off: the reader refuses it.
#[test]
#[should_panic(expected = "1440 data rows, expected 1441")]
fn a_truncated_reference_fails() {
    let text = data::read(OREKIT_C);
    let cut = text.trim_end().rsplit_once('\n').expect("several lines").0;
    Table::parse(OREKIT_C, cut, OREKIT_ROWS);
}

/// A row missing in the middle fails the same way.
#[test]
#[should_panic(expected = "1440 data rows, expected 1441")]
fn a_reference_with_a_row_dropped_fails() {
    let text = data::read(OREKIT_C);
    let kept: Vec<&str> = text
        .lines()
        .enumerate()
        .filter(|(i, _)| *i != 700)
        .map(|(_, l)| l)
        .collect();
    Table::parse(OREKIT_C, &kept.join("\n"), OREKIT_ROWS);
}

/// A NaN (or any non-number) in a reference cell is an error naming the file, line and column,
/// not a NaN that a maximum could drop.
#[test]
#[should_panic(expected = "orekit/orekit_c_egm2008_70_sun_moon.csv:3: column x_gcrf_m is \"NaN\"")]
fn a_nan_reference_cell_fails() {
    let text = data::read(OREKIT_C);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut cells: Vec<&str> = lines[2].split(',').collect();
    cells[1] = "NaN";
    lines[2] = cells.join(",");
    let t = Table::parse(OREKIT_C, &lines.join("\n"), OREKIT_ROWS);
    let c = t.col("x_gcrf_m");
    t.rows().for_each(|r| {
        r.f(c);
    });
}

#[test]
#[should_panic(expected = "out.csv:3: 2 cells, the header has 3")]
fn a_short_row_fails_naming_its_line() {
    Table::parse("out.csv", "a,b,c\n1,2,3\n4,5\n", 2);
}

#[test]
#[should_panic(expected = "out.csv:2: column b is \"\", not a finite number")]
fn an_empty_cell_read_as_a_number_fails() {
    Table::parse("out.csv", "a,b\n1,\n", 1).row(0).get("b");
}

#[test]
#[should_panic(expected = "out.csv: no column d")]
fn a_missing_column_fails() {
    Table::parse("out.csv", "a,b\n1,2\n", 1).col("d");
}

#[test]
fn the_counter_counts_alloc_zeroed_and_realloc_on_this_thread() {
    assert_eq!(
        allocations(|| drop(std::hint::black_box(Box::new(1u32)))),
        1
    );
    assert_eq!(
        allocations(|| drop(std::hint::black_box(vec![0u8; 4096]))),
        1
    );
    let n = allocations(|| {
        let mut v: Vec<u8> = Vec::with_capacity(1);
        v.push(1);
        v.reserve(1 << 16); // grows: a realloc
        std::hint::black_box(&v);
    });
    assert_eq!(n, 2);
    assert_eq!(allocations(|| ()), 0);
}

#[test]
fn other_threads_do_not_count() {
    static GO: AtomicBool = AtomicBool::new(false);
    static DONE: AtomicBool = AtomicBool::new(false);
    let worker = std::thread::spawn(|| {
        while !GO.load(Ordering::Acquire) {
            std::hint::spin_loop();
        }
        for _ in 0..1000 {
            drop(std::hint::black_box(vec![1u8; 64]));
        }
        DONE.store(true, Ordering::Release);
    });
    let n = allocations(|| {
        GO.store(true, Ordering::Release);
        while !DONE.load(Ordering::Acquire) {
            std::hint::spin_loop();
        }
    });
    worker.join().unwrap();
    assert_eq!(n, 0);
}

#[test]
#[should_panic(expected = "allocations() does not nest")]
fn the_counter_does_not_nest() {
    allocations(|| {
        allocations(|| ());
    });
}
