//! IERS finals2000A reading: user file path, and clear errors (line, columns, field) for
//! truncated, garbled and inconsistent files.

use adcs_hil::time::{Eop, EopError, EopValues, Epoch};

fn vendored_text() -> String {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/eop/finals2000A_2015_2027.txt");
    std::fs::read_to_string(p).expect("vendored EOP file")
}

fn first_lines(n: usize) -> Vec<String> {
    vendored_text()
        .lines()
        .take(n)
        .map(str::to_string)
        .collect()
}

fn field_error(e: EopError) -> (usize, usize, usize, &'static str) {
    match e {
        EopError::Field {
            line,
            first_col,
            last_col,
            field,
            ..
        } => (line, first_col, last_col, field),
        other => panic!("expected a field error, got {other:?}"),
    }
}

#[test]
fn user_file_gives_the_same_values_as_the_vendored_table() {
    let dir = std::env::temp_dir().join(format!("adcs-hil-eop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("finals2000A.test");
    std::fs::write(&path, first_lines(2000).join("\n")).expect("write");
    let user = Eop::from_finals2000a_file(&path).expect("parses");
    let _ = std::fs::remove_file(&path);
    let vend = Eop::vendored();
    let e = Epoch::from_gregorian_utc(2018, 1, 22, 6, 0, 0, 0);
    assert_eq!(user.at(e), vend.at(e));
    let (a, b) = user.span().expect("table");
    assert_eq!(a, Epoch::from_gregorian_utc_at_midnight(2015, 1, 1));
    // Row 2000 is MJD 57023 + 1999 = 59022.
    assert_eq!(b, Epoch::from_gregorian_utc_at_midnight(2020, 6, 22));
    // Missing file: an I/O error naming the path.
    let err = Eop::from_finals2000a_file(dir.join("nope")).expect_err("missing");
    assert!(matches!(err, EopError::Io { .. }) && err.to_string().contains("nope"));
}

#[test]
fn truncated_line_is_reported_with_its_columns() {
    let mut lines = first_lines(10);
    lines[9].truncate(63); // cuts the Bull. A UT1-UTC field (columns 59-68)
    let err = Eop::from_finals2000a_str(&lines.join("\n")).expect_err("truncated");
    assert_eq!(field_error(err.clone()), (10, 59, 68, "UT1-UTC (Bull. A)"));
    assert!(err.to_string().contains("line 10, columns 59-68"), "{err}");
    // Cut inside the Bull. B pole (columns 145-154).
    let mut lines = first_lines(10);
    lines[4].truncate(150);
    let err = Eop::from_finals2000a_str(&lines.join("\n")).expect_err("truncated");
    assert_eq!(field_error(err), (5, 145, 154, "PM-y (Bull. B)"));
}

#[test]
fn garbled_fields_are_reported() {
    let garble = |line: usize, col: usize, c: char| {
        let mut lines = first_lines(10);
        let mut chars: Vec<char> = lines[line - 1].chars().collect();
        chars[col - 1] = c;
        lines[line - 1] = chars.into_iter().collect();
        Eop::from_finals2000a_str(&lines.join("\n")).expect_err("garbled")
    };
    assert_eq!(
        field_error(garble(3, 140, 'x')),
        (3, 135, 144, "PM-x (Bull. B)")
    );
    assert_eq!(field_error(garble(4, 13, '7')), (4, 8, 15, "MJD"));
    assert_eq!(field_error(garble(6, 58, 'Q')), (6, 58, 58, "UT1-UTC flag"));
    assert_eq!(field_error(garble(2, 4, 'x')), (2, 3, 4, "month"));
    assert!(matches!(
        Eop::from_finals2000a_str("garbage\n"),
        Err(EopError::Field { line: 1, .. })
    ));
    assert_eq!(
        Eop::from_finals2000a_str("").expect_err("empty"),
        EopError::Empty
    );
}

#[test]
fn gaps_and_data_after_the_end_are_rejected() {
    let mut lines = first_lines(10);
    lines.remove(5);
    let err = Eop::from_finals2000a_str(&lines.join("\n")).expect_err("gap");
    assert!(
        matches!(err, EopError::NotConsecutive { line: 6, .. }),
        "{err:?}"
    );
    // A date-only row (end of the UT1 series) followed by data.
    let mut lines = first_lines(10);
    lines[4].truncate(15);
    let err = Eop::from_finals2000a_str(&lines.join("\n")).expect_err("after end");
    assert_eq!(
        err,
        EopError::DataAfterEnd {
            line: 6,
            end_line: 5
        }
    );
}

#[test]
fn constant_and_zero_parameters() {
    let v = EopValues {
        dut1_s: 0.2,
        lod_s: 1e-3,
        xp_rad: 1e-6,
        yp_rad: 2e-6,
        dx_rad: 1e-9,
        dy_rad: -1e-9,
    };
    let e = Epoch::from_gregorian_utc_at_midnight(2040, 1, 1);
    assert_eq!(Eop::constant(v).at(e), v);
    assert_eq!(Eop::zero().at(e), EopValues::default());
    assert!(Eop::constant(v).covers(e) && Eop::constant(v).span().is_none());
    // UT1 = UTC + dUT1: ERA differs from the dUT1 = 0 case by ω·0.2 s.
    let d = Eop::constant(v).era_rad(e) - Eop::zero().era_rad(e);
    assert!((d - 7.292_115e-5 * 0.2).abs() < 1e-10, "{d}");
}
