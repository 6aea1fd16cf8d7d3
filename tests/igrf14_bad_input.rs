//! Defective coefficient files give typed errors, never panics.

use std::path::Path;

use adcs_hil::env::magnetic::{Igrf, IgrfError, MagneticFieldConfig, IGRF14_SHC};

fn lines() -> Vec<&'static str> {
    IGRF14_SHC.lines().collect()
}

#[test]
fn embedded_file_loads_at_degree_13_with_27_epochs() {
    let m = Igrf::from_shc_str(IGRF14_SHC).expect("embedded file");
    assert_eq!(m.file_degree(), 13);
    assert_eq!(m.epoch_range(), (1900.0, 2030.0));
}

#[test]
fn truncated_file_is_reported_with_counts() {
    let l = lines();
    let text = l[..l.len() - 5].join("\n");
    match Igrf::from_shc_str(&text) {
        Err(IgrfError::Truncated {
            expected,
            found,
            first_missing_n,
            first_missing_m,
        }) => {
            assert_eq!((expected, found), (195, 190));
            // The last five lines are g/h 13,11..13: first missing is h_13^11.
            assert_eq!((first_missing_n, first_missing_m), (13, -11));
        }
        other => panic!("expected Truncated, got {other:?}"),
    }
}

#[test]
fn file_cut_inside_a_line_is_a_value_count_error() {
    let text = &IGRF14_SHC[..IGRF14_SHC.len() - 40];
    assert!(matches!(
        Igrf::from_shc_str(text),
        Err(IgrfError::WrongValueCount { expected: 27, .. })
    ));
}

#[test]
fn only_the_header_and_epochs_is_truncated() {
    let text = lines()[..5].join("\n");
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::Truncated {
            found: 0,
            first_missing_n: 1,
            first_missing_m: 0,
            ..
        })
    ));
}

#[test]
fn header_degree_lower_than_the_data_is_a_degree_mismatch() {
    let text = IGRF14_SHC.replacen("1  13 27 2 1", "1  12 27 2 1", 1);
    match Igrf::from_shc_str(&text) {
        Err(IgrfError::DegreeMismatch {
            n: 13,
            n_max: 12,
            line,
            ..
        }) => {
            assert_eq!(line, 4 + 1 + 168 + 1, "first degree-13 line");
        }
        other => panic!("expected DegreeMismatch, got {other:?}"),
    }
}

#[test]
fn header_degree_higher_than_the_data_is_truncated() {
    // Declares 13 but the degree-13 block is missing.
    let l = lines();
    let text = l[..l.len() - 27].join("\n");
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::Truncated {
            first_missing_n: 13,
            first_missing_m: 0,
            ..
        })
    ));
}

#[test]
fn unsupported_degrees_are_refused() {
    let text = IGRF14_SHC.replacen("1  13 27 2 1", "1  14 27 2 1", 1);
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::UnsupportedDegree { n_max: 14 })
    ));
    let text = IGRF14_SHC.replacen("1  13 27 2 1", "1  0 27 2 1", 1);
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::UnsupportedDegree { n_max: 0 })
    ));
    let text = IGRF14_SHC.replacen("1  13 27 2 1", "2  13 27 2 1", 1);
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::UnsupportedMinDegree { n_min: 2 })
    ));
}

#[test]
fn coefficient_with_order_above_degree_is_refused() {
    let text = IGRF14_SHC.replacen("\n 1  -1 ", "\n 1  -2 ", 1);
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::DegreeMismatch { n: 1, m: -2, .. })
    ));
}

#[test]
fn other_defects() {
    assert!(matches!(
        Igrf::from_shc_str(""),
        Err(IgrfError::MissingHeader)
    ));
    assert!(matches!(
        Igrf::from_shc_str("# only a comment\n"),
        Err(IgrfError::MissingHeader)
    ));
    let text = IGRF14_SHC.replacen("-29619.4", "-29619.4x", 1);
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::BadNumber { text, .. }) if text == "-29619.4x"
    ));
    let text = IGRF14_SHC.replacen(" 1  -1 ", " 1   1 ", 1);
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::Duplicate { n: 1, m: 1, .. })
    ));
    let text = IGRF14_SHC.replacen("1900.0 1905.0", "1905.0 1900.0", 1);
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::EpochsNotIncreasing { .. })
    ));
    let text = IGRF14_SHC.replacen("1900.0 1905.0", "1905.0", 1);
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::BadEpochLine {
            expected: 27,
            found: 26,
            ..
        })
    ));
    let text = IGRF14_SHC.replacen("1  13 27 2 1", "1  13 27 3 1", 1);
    assert!(matches!(
        Igrf::from_shc_str(&text),
        Err(IgrfError::UnsupportedSplineOrder { order: 3 })
    ));
    assert!(matches!(
        Igrf::from_shc_file(Path::new("/nonexistent/IGRF99.shc")),
        Err(IgrfError::Io { .. })
    ));
}

#[test]
fn magnetic_config_validation_names_the_key() {
    assert!(MagneticFieldConfig::default().validate().is_ok());
    let bad = MagneticFieldConfig {
        degree: 0,
        coefficients_file: Some(" ".into()),
    };
    let errs = bad.validate().expect_err("invalid");
    let keys: Vec<&str> = errs.iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(keys, ["degree", "coefficients_file"]);
    let cfg: MagneticFieldConfig = toml::from_str("degree = 10").expect("toml");
    assert_eq!(cfg.build().expect("model").degree(), 10);
    assert!(toml::from_str::<MagneticFieldConfig>("degre = 10").is_err());
}

/// A coefficient that parses but cannot be geomagnetic (a corrupted exponent: 1e308 nT passes
/// the finite check and would make every field value infinite) is refused naming its line and
/// field.
#[test]
fn an_implausible_coefficient_names_its_line_and_field() {
    let l = lines();
    let (i, row) = l
        .iter()
        .enumerate()
        .find(|(_, r)| {
            let f: Vec<&str> = r.split_whitespace().collect();
            f.len() > 3 && f[0] == "1" && f[1] == "0"
        })
        .expect("the g_1^0 row");
    let mut f: Vec<String> = row.split_whitespace().map(String::from).collect();
    f[4] = "1e308".into(); // third epoch
    let mut bad = l.clone();
    let joined = f.join(" ");
    bad[i] = &joined;
    match Igrf::from_shc_str(&bad.join("\n")) {
        Err(IgrfError::Implausible { line, field, value }) => {
            assert_eq!((line, field, value), (i + 1, 5, 1e308));
        }
        other => panic!("expected Implausible, got {other:?}"),
    }
}
