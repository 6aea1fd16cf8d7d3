//! Space weather: CelesTrak SW-All.csv parsing, the NRLMSISE-00 ap array built from the 3-hourly
//! values (against rows of tests/data/space_weather/SW-All_2017-2019.csv worked by hand), gaps,
//! epochs outside the file, and the configuration.

use std::path::Path;

use adcs_hil::env::space_weather::{
    SpaceWeather, SpaceWeatherConfig, SpaceWeatherError, SpaceWeatherSource, SpaceWeatherTable,
};
use hifitime::Epoch;

const SW_CSV: &str = include_str!("data/space_weather/SW-All_2017-2019.csv");

fn table() -> SpaceWeatherTable {
    SpaceWeatherTable::from_celestrak_csv(SW_CSV).expect("vendored file parses")
}

fn utc(y: i32, mo: u8, d: u8, h: u8, mi: u8, s: u8) -> Epoch {
    Epoch::from_gregorian_utc(y, mo, d, h, mi, s, 0)
}

#[test]
fn vendored_file_parses() {
    let t = table();
    assert_eq!(t.first_date(), "2017-01-01");
    assert_eq!(t.last_date(), "2019-12-31");
}

// The rows used below (DATE, AP1..AP8, AP_AVG, F10.7_OBS, F10.7_OBS_CENTER81):
// 2017-12-29  3  4  2  2  3  4  9  3 | 4 | 71.5 71.3
// 2017-12-30  2  5  2  0  3  4  2  6 | 3 | 70.4 71.3
// 2017-12-31  2  0  0  2  2  3  5  7 | 3 | 70.7 71.4
// 2018-01-01 18 22  9  9 12  4  4  5 | 10 | 69.1 71.4
// 2018-01-19  5 12  9  6  3  3  9 12 | 7 | 70.8 71.5
// 2018-01-20 12 15 12  4  3  4  5  4 | 7 | 69.6 71.5
// 2018-01-21  4  3  6  9 15  7 15 12 | 9 | 68.3 71.4
// 2018-01-22 15 15  7  6  4 12 18 12 | 11 | 70.1 71.4

#[test]
fn ap_array_first_interval_of_the_day() {
    // 01:30 UTC is in interval 0 (00-03 h) of 2018-01-22.
    let i = table().indices_at(utc(2018, 1, 22, 1, 30, 0)).unwrap();
    assert_eq!(i.f107_sfu, 68.3); // F10.7_OBS of 2018-01-21
    assert_eq!(i.f107a_sfu, 71.4); // F10.7_OBS_CENTER81 of 2018-01-22
                                   // daily Ap; 3-h ap now (01-22 AP1); −3, −6, −9 h (01-21 AP8, AP7, AP6);
                                   // mean of 01-21 AP5..AP1 and 01-20 AP8..AP6 = (15+9+6+3+4+4+5+4)/8;
                                   // mean of 01-20 AP5..AP1 and 01-19 AP8..AP6 = (3+4+12+15+12+12+9+3)/8.
    assert_eq!(i.ap, [11.0, 15.0, 12.0, 15.0, 7.0, 50.0 / 8.0, 70.0 / 8.0]);
}

#[test]
fn ap_array_last_interval_of_the_day() {
    // 22:00 UTC is in interval 7 (21-24 h).
    let i = table().indices_at(utc(2018, 1, 22, 22, 0, 0)).unwrap();
    // now, −3, −6, −9 h: 01-22 AP8, AP7, AP6, AP5;
    // (01-22 AP4..AP1 + 01-21 AP8..AP5)/8 = (6+7+15+15+12+15+7+15)/8;
    // (01-21 AP4..AP1 + 01-20 AP8..AP5)/8 = (9+6+3+4+4+5+4+3)/8.
    assert_eq!(i.ap, [11.0, 12.0, 18.0, 12.0, 4.0, 92.0 / 8.0, 38.0 / 8.0]);
    assert_eq!(i.f107_sfu, 68.3);
}

#[test]
fn ap_array_across_the_year_boundary() {
    let i = table().indices_at(utc(2018, 1, 1, 0, 0, 0)).unwrap();
    assert_eq!(i.f107_sfu, 70.7); // 2017-12-31
    assert_eq!(i.f107a_sfu, 71.4);
    // (12-31 AP5..AP1 + 12-30 AP8..AP6)/8 = (2+2+0+0+2+6+2+4)/8;
    // (12-30 AP5..AP1 + 12-29 AP8..AP6)/8 = (3+0+2+5+2+3+9+4)/8.
    assert_eq!(i.ap, [10.0, 18.0, 7.0, 5.0, 3.0, 18.0 / 8.0, 28.0 / 8.0]);
}

#[test]
fn interval_boundaries() {
    let t = table();
    let before = t
        .indices_at(Epoch::from_gregorian_utc(
            2018,
            1,
            22,
            2,
            59,
            59,
            999_000_000,
        ))
        .unwrap();
    let at = t.indices_at(utc(2018, 1, 22, 3, 0, 0)).unwrap();
    assert_eq!(before.ap[1], 15.0); // AP1
    assert_eq!(at.ap[1], 15.0); // AP2
    assert_eq!(at.ap[2], 15.0); // AP1
    assert_eq!(at.ap[3], 12.0); // 01-21 AP8
    let late = t.indices_at(utc(2018, 1, 22, 23, 59, 59)).unwrap();
    assert_eq!(late.ap[1], 12.0); // AP8
    let next = t.indices_at(utc(2018, 1, 23, 0, 0, 0)).unwrap();
    assert_eq!(next.f107_sfu, 70.1); // F10.7_OBS of 01-22
    assert_eq!(next.ap[2], 12.0); // 01-22 AP8 is now 3 h ago
}

#[test]
fn centred_81_day_column_is_the_centred_mean() {
    // F10.7_OBS_CENTER81 of 2018-06-30 against our own mean of F10.7_OBS over 2018-05-11..08-19
    // (the 81 days centred on it), from the vendored rows; CelesTrak rounds to 0.1.
    let rows: Vec<(&str, f64)> = SW_CSV
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[0], f[24].parse().unwrap())
        })
        .collect();
    let k = rows.iter().position(|r| r.0 == "2018-06-30").unwrap();
    let mean: f64 = rows[k - 40..=k + 40].iter().map(|r| r.1).sum::<f64>() / 81.0;
    let i = table().indices_at(utc(2018, 6, 30, 12, 0, 0)).unwrap();
    assert!(
        (i.f107a_sfu - mean).abs() <= 0.05 + 1e-9,
        "{} vs {mean}",
        i.f107a_sfu
    );
}

/// The vendored text without the row of `date`.
fn without(date: &str) -> String {
    SW_CSV
        .lines()
        .filter(|l| !l.starts_with(date))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_gap_is_a_typed_error_naming_the_missing_day() {
    let t = SpaceWeatherTable::from_celestrak_csv(&without("2018-06-15")).unwrap();
    let missing = |e| matches!(e, Err(SpaceWeatherError::MissingDay { ref needed }) if needed == "2018-06-15");
    // the day itself, the next day (needs its F10.7 and ap), and 2018-06-18 00-03 h (needs
    // ap back to 2018-06-15 21 h)
    assert!(missing(t.indices_at(utc(2018, 6, 15, 12, 0, 0))));
    assert!(missing(t.indices_at(utc(2018, 6, 16, 12, 0, 0))));
    assert!(missing(t.indices_at(utc(2018, 6, 18, 1, 0, 0))));
    // 2018-06-19 12 h needs 06-17 onwards: fine
    assert!(t.indices_at(utc(2018, 6, 19, 12, 0, 0)).is_ok());
    assert!(t.indices_at(utc(2018, 6, 14, 12, 0, 0)).is_ok());
}

#[test]
fn epochs_outside_the_file_are_typed_errors() {
    let t = table();
    match t.indices_at(utc(2017, 1, 2, 12, 0, 0)) {
        Err(SpaceWeatherError::BeforeFile { needed, first }) => {
            assert_eq!(first, "2017-01-01");
            assert_eq!(needed, "2016-12-31");
        }
        other => panic!("{other:?}"),
    }
    // 12 h on 2017-01-03 needs ap back to 01-01 13 h: inside
    assert!(t.indices_at(utc(2017, 1, 3, 12, 0, 0)).is_ok());
    match t.indices_at(utc(2020, 1, 1, 0, 0, 0)) {
        Err(SpaceWeatherError::AfterFile { needed, last }) => {
            assert_eq!(last, "2019-12-31");
            assert_eq!(needed, "2020-01-01");
        }
        other => panic!("{other:?}"),
    }
    assert!(t.indices_at(utc(2019, 12, 31, 23, 0, 0)).is_ok());
    // every answer inside the file is finite
    let mut e = utc(2017, 1, 4, 0, 0, 0);
    while e < utc(2019, 12, 31, 0, 0, 0) {
        let i = t.indices_at(e).unwrap();
        assert!(i.f107_sfu.is_finite() && i.f107a_sfu.is_finite());
        assert!(i.ap.iter().all(|a| a.is_finite() && *a >= 0.0));
        e += hifitime::Unit::Hour * 7;
    }
}

#[test]
fn monthly_prediction_rows_are_skipped() {
    let text = format!(
        "{}\n2020-02-01,2543,1,,,,,,,,,,,,,,,,,,,,,11,68.4,70.5,PRM,68.7,69.0,70.6,71.1\n",
        SW_CSV.trim_end()
    );
    let t = SpaceWeatherTable::from_celestrak_csv(&text).unwrap();
    assert_eq!(t.last_date(), "2019-12-31");
}

#[test]
fn malformed_files_name_line_and_column() {
    let header = SW_CSV.lines().next().unwrap();
    let row1 = SW_CSV.lines().nth(1).unwrap();
    let row2 = SW_CSV.lines().nth(2).unwrap();
    // a bad number
    let bad = row2.replacen(",OBS,", ",OBS,x", 1);
    match SpaceWeatherTable::from_celestrak_csv(&format!("{header}\n{row1}\n{bad}\n")) {
        Err(SpaceWeatherError::Parse { line, column, .. }) => {
            assert_eq!(line, 3);
            assert_eq!(column, "F10.7_OBS_CENTER81");
        }
        other => panic!("{other:?}"),
    }
    // a negative ap
    let mut f: Vec<String> = row1.split(',').map(String::from).collect();
    f[12] = "-3".into(); // AP1
    match SpaceWeatherTable::from_celestrak_csv(&format!("{header}\n{}\n", f.join(","))) {
        Err(SpaceWeatherError::Parse {
            line: 2,
            column: "AP1",
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    // a truncated row
    match SpaceWeatherTable::from_celestrak_csv(&format!("{header}\n{row1}\n2017-01-03,2502,9\n")) {
        Err(SpaceWeatherError::Parse { line: 3, .. }) => {}
        other => panic!("{other:?}"),
    }
    // dates out of order / duplicated
    match SpaceWeatherTable::from_celestrak_csv(&format!("{header}\n{row2}\n{row1}\n")) {
        Err(SpaceWeatherError::NotIncreasing { line: 3, .. }) => {}
        other => panic!("{other:?}"),
    }
    match SpaceWeatherTable::from_celestrak_csv(&format!("{header}\n{row1}\n{row1}\n")) {
        Err(SpaceWeatherError::NotIncreasing { line: 3, .. }) => {}
        other => panic!("{other:?}"),
    }
    // a bad date
    let baddate = row1.replacen("2017-01-01", "2017-02-30", 1);
    assert!(matches!(
        SpaceWeatherTable::from_celestrak_csv(&format!("{header}\n{baddate}\n")),
        Err(SpaceWeatherError::Parse {
            line: 2,
            column: "DATE",
            ..
        })
    ));
    // a typo'd year: outside 1900..=2200, or a run of missing dates no real file has (either
    // would otherwise allocate a day slot per missing day)
    for (typo, line) in [
        (row2.replacen("2017-01-02", "201701-01-02", 1), 3),
        (
            row2.replacen("2017-01-02", "9223372036854775807-12-31", 1),
            3,
        ),
        (row2.replacen("2017-01-02", "2199-01-02", 1), 3),
    ] {
        match SpaceWeatherTable::from_celestrak_csv(&format!("{header}\n{row1}\n{typo}\n")) {
            Err(SpaceWeatherError::Parse {
                line: l,
                column: "DATE",
                message,
            }) => assert_eq!(l, line, "{message}"),
            other => panic!("{typo}: {other:?}"),
        }
    }
    // a gap within the limit is still read (and refused only where it is looked up)
    let later = row2.replacen("2017-01-02", "2017-06-30", 1);
    SpaceWeatherTable::from_celestrak_csv(&format!("{header}\n{row1}\n{later}\n"))
        .expect("a 180-day gap is a gap, not a typo");
    // values outside the plausible ranges of F10.7 (0-1000 sfu) and ap (0-400)
    let mut f: Vec<String> = row1.split(',').map(String::from).collect();
    f[12] = "1e300".into(); // AP1
    match SpaceWeatherTable::from_celestrak_csv(&format!("{header}\n{}\n", f.join(","))) {
        Err(SpaceWeatherError::Parse {
            line: 2,
            column: "AP1",
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    let huge = row2.replacen(",OBS,", ",OBS,5000", 1);
    match SpaceWeatherTable::from_celestrak_csv(&format!("{header}\n{row1}\n{huge}\n")) {
        Err(SpaceWeatherError::Parse {
            line: 3,
            column: "F10.7_OBS_CENTER81",
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    // a header without a needed column, an empty file, a header only
    let no_obs = SW_CSV.replacen("F10.7_OBS,", "F10.7_XXX,", 1);
    assert_eq!(
        SpaceWeatherTable::from_celestrak_csv(&no_obs),
        Err(SpaceWeatherError::MissingColumn("F10.7_OBS"))
    );
    assert!(matches!(
        SpaceWeatherTable::from_celestrak_csv(""),
        Err(SpaceWeatherError::Empty(_))
    ));
    assert!(matches!(
        SpaceWeatherTable::from_celestrak_csv(header),
        Err(SpaceWeatherError::Empty(_))
    ));
    // a missing file is an I/O error naming it
    assert!(matches!(
        SpaceWeatherTable::from_file(Path::new("/nonexistent/SW-All.csv")),
        Err(SpaceWeatherError::Io { .. })
    ));
}

#[test]
fn constant_configuration() {
    let cfg = SpaceWeatherConfig::default();
    assert!(cfg.validate().is_ok());
    let sw = SpaceWeather::from_config(&cfg, Path::new(".")).unwrap();
    let i = sw.indices_at(utc(2018, 1, 22, 0, 0, 0)).unwrap();
    assert_eq!((i.f107_sfu, i.f107a_sfu), (70.5, 70.5));
    assert_eq!(i.ap, [7.0; 7]);
    // with a 3-h history the array is [ap_daily, history...]
    let cfg = SpaceWeatherConfig {
        ap_history: Some([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),
        ..SpaceWeatherConfig::default()
    };
    assert_eq!(
        cfg.constant_indices().ap,
        [7.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    );
}

#[test]
fn file_configuration() {
    let cfg: SpaceWeatherConfig = toml::from_str(
        r#"
        source = "celestrak_csv"
        file = "tests/data/space_weather/SW-All_2017-2019.csv"
        "#,
    )
    .unwrap();
    assert_eq!(cfg.source, SpaceWeatherSource::CelestrakCsv);
    let sw = SpaceWeather::from_config(&cfg, Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let i = sw.indices_at(utc(2018, 1, 22, 1, 30, 0)).unwrap();
    assert_eq!(i.ap[1], 15.0);
    // a missing file, a file source without a file
    let cfg = SpaceWeatherConfig {
        file: Some("does/not/exist.csv".into()),
        ..cfg
    };
    assert!(matches!(
        SpaceWeather::from_config(&cfg, Path::new("/")),
        Err(SpaceWeatherError::Io { .. })
    ));
    let cfg = SpaceWeatherConfig { file: None, ..cfg };
    let errs = cfg.validate().unwrap_err();
    assert_eq!(errs[0].0, "atmosphere.space_weather.file");
    assert!(matches!(
        SpaceWeather::from_config(&cfg, Path::new("/")),
        Err(SpaceWeatherError::Config(_))
    ));
}

#[test]
fn configuration_validation_names_keys() {
    let cfg = SpaceWeatherConfig {
        f107_sfu: -1.0,
        f107a_sfu: f64::NAN,
        ap_daily: 500.0,
        ap_history: Some([0.0, 0.0, 401.0, 0.0, 0.0, 0.0]),
        ..SpaceWeatherConfig::default()
    };
    let keys: Vec<String> = cfg
        .validate()
        .unwrap_err()
        .into_iter()
        .map(|e| e.0)
        .collect();
    assert_eq!(
        keys,
        [
            "atmosphere.space_weather.f107_sfu",
            "atmosphere.space_weather.f107a_sfu",
            "atmosphere.space_weather.ap_daily",
            "atmosphere.space_weather.ap_history[2]",
        ]
    );
    // unknown keys are refused
    assert!(toml::from_str::<SpaceWeatherConfig>("f107 = 70.0").is_err());
    assert!(toml::from_str::<SpaceWeatherConfig>("source = \"cssi\"").is_err());
}
