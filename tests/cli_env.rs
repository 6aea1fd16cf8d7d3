//! `adcs-hil env igrf|msis|sun|moon`: run on inputs built from the reference files
//! (tests/data/igrf/igrf14_points.csv, tests/data/nrlmsise00/nrlmsise00_points.csv, the DE-440
//! Sun/Moon of the Orekit summary) and compare the output columns with the references; malformed
//! rows are errors naming the line.

mod common;

use common::check::{zip_exact, Worst};
use common::csv::{Row, Table};
use common::data::json;
use common::exe::EXE;
use common::frames::orekit_aux;
use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-cli-env-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn f(row: &Row, k: &str) -> f64 {
    row.get(k)
}

/// Runs `adcs-hil env MODEL --csv IN --out OUT [extra]` and returns the output rows, or the
/// error text.
fn env(model: &str, input: &str, extra: &[&str]) -> Result<Table, String> {
    let inp = tmp(&format!("{model}-{}-in.csv", input.len()));
    let out = tmp(&format!("{model}-{}-out.csv", input.len()));
    std::fs::write(&inp, input).unwrap();
    let o = Command::new(EXE)
        .args(["env", model, "--csv", inp.to_str().unwrap()])
        .args(["--out", out.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap();
    if !o.status.success() {
        return Err(String::from_utf8_lossy(&o.stderr).into_owned());
    }
    let text = std::fs::read_to_string(&out).unwrap();
    Ok(Table::parse_unchecked(&out.display().to_string(), &text))
}

#[test]
fn igrf_matches_the_official_program_at_200_points() {
    let refs = Table::read("igrf/igrf14_points.csv", 200);
    let mut input = String::from("utc,lat_deg,lon_deg,alt_km,id\n");
    for r in refs.rows() {
        input += &format!(
            "{},{},{},{},{}\n",
            r.s("utc"),
            r.s("lat_gd_deg"),
            r.s("lon_deg"),
            r.s("h_km"),
            r.s("id")
        );
    }
    for (ellipsoid, tol) in [("igrf-fortran", 0.01), ("wgs84", 0.02)] {
        let out = env("igrf", &input, &["--ellipsoid", ellipsoid]).unwrap();
        let (out, refs): (Vec<_>, Vec<_>) = (out.rows().collect(), refs.rows().collect());
        let mut max = Worst::new(format!("env igrf ({ellipsoid}) |dB| (nT)"));
        for (o, r) in zip_exact("env igrf rows", &out, &refs) {
            assert_eq!(o.s("utc"), r.s("utc"));
            for (ours, theirs) in [
                ("b_north_nt", "pyigrf14_gd_N_nT"),
                ("b_east_nt", "pyigrf14_gd_E_nT"),
                ("b_down_nt", "pyigrf14_gd_D_nT"),
                ("b_total_nt", "pyigrf14_F_nT"),
            ] {
                max.push((f(o, ours) - f(r, theirs)).abs());
            }
            assert!((f(o, "decimal_year") - f(r, "decimal_year")).abs() < 1e-12);
        }
        let max = max.finite_max();
        println!("env igrf ({ellipsoid}) vs pyIGRF14 (official program), 200 points: max |ΔB| {max:.2e} nT");
        assert!(max <= tol, "{ellipsoid}: {max} nT");
    }
}

#[test]
fn msis_matches_the_nrl_c_release_at_200_points() {
    let refs = Table::read("nrlmsise00/nrlmsise00_points.csv", 200);
    let (daily, storm): (Vec<_>, Vec<_>) = refs.rows().partition(|r| r.s("ap_mode") == "daily(1)");
    assert_eq!((daily.len(), storm.len()), (150, 50));
    let mut worst_rho = Worst::new("env msis rho rel err");
    let mut worst_t = Worst::new("env msis T rel err");
    for (rows, with_array) in [(&daily, false), (&storm, true)] {
        let mut input = String::from("utc,lat_deg,lon_deg,alt_km,f107,f107a,ap");
        input += if with_array { ",ap_array\n" } else { "\n" };
        for r in rows.iter() {
            input += &format!(
                "{},{},{},{},{},{},{}",
                r.s("utc"),
                r.s("lat_gd_deg"),
                r.s("lon_deg"),
                r.s("alt_km"),
                r.s("f107_prev_day"),
                r.s("f107a_81d"),
                r.s("ap_daily")
            );
            if with_array {
                input += &format!(",{}", r.s("ap_array"));
            }
            input += "\n";
        }
        let out = env("msis", &input, &[]).unwrap();
        let out: Vec<_> = out.rows().collect();
        for (o, r) in zip_exact("env msis rows", &out, rows) {
            assert_eq!(f(o, "doy"), f(r, "doy"));
            assert_eq!(f(o, "ut_s"), f(r, "ut_sec"));
            assert!((f(o, "lst_h") - f(r, "lst_h")).abs() < 1e-12);
            let drho = (f(o, "rho_kgm3") / f(r, "c_gtd7d_rho_kgm3") - 1.0).abs();
            let dt = (f(o, "t_k") / f(r, "c_Talt_K") - 1.0).abs();
            assert!((f(o, "t_exo_k") / f(r, "c_Tinf_K") - 1.0).abs() < 1e-9);
            worst_rho.push(drho);
            worst_t.push(dt);
        }
    }
    let worst = (worst_rho.finite_max(), worst_t.finite_max());
    println!(
        "env msis vs the C release (gtd7d), 150 daily + 50 storm points: max relative Δρ {:.2e}, ΔT {:.2e}",
        worst.0, worst.1
    );
    assert!(worst.0 <= 1e-6 && worst.1 <= 1e-6, "{worst:?}");
}

#[test]
fn sun_and_moon_match_de440_at_the_orekit_check_epochs() {
    let summary = json("orekit/orekit_egm2008_summary.json");
    let aux = orekit_aux(&summary);
    let mut input = String::from("utc\n");
    for a in aux {
        input += a["utc"].as_str().unwrap();
        input += "\n";
    }
    for (body, key, tol) in [("sun", "sun_gcrf_m", 1e3), ("moon", "moon_gcrf_m", 6e3)] {
        let out = env(body, &input, &[]).unwrap();
        let out: Vec<_> = out.rows().collect();
        let mut max = Worst::new(format!("env {body} |dr| (m)"));
        for (o, a) in zip_exact("env sun/moon rows", &out, aux) {
            let r: Vec<f64> = a[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let d = ((f(o, "x_m") - r[0]).powi(2)
                + (f(o, "y_m") - r[1]).powi(2)
                + (f(o, "z_m") - r[2]).powi(2))
            .sqrt();
            max.push(d);
        }
        let max = max.finite_max();
        println!(
            "env {body} vs DE-440 (Orekit), 4 epochs: max {:.3} km",
            max / 1e3
        );
        assert!(max < tol, "{body}: {max} m");
    }
}

#[test]
fn malformed_rows_are_errors_naming_the_line() {
    let head = "utc,lat_deg,lon_deg,alt_km\n";
    let good = "2018-01-22T00:00:00Z,10.0,20.0,505.0\n";
    // a missing field on line 3
    let e = env(
        "igrf",
        &format!("{head}{good}2018-01-22T00:00:00Z,10.0,20.0\n"),
        &[],
    )
    .unwrap_err();
    assert!(e.contains(":3:") && e.contains("expected 4 fields"), "{e}");
    // a bad number, after a comment and an empty line: line 5
    let e = env(
        "igrf",
        &format!("{head}{good}# comment\n\n2018-01-22T00:00:00Z,ten,20.0,505.0\n"),
        &[],
    )
    .unwrap_err();
    assert!(
        e.contains(":5:") && e.contains("lat_deg") && e.contains("`ten`"),
        "{e}"
    );
    // a bad epoch
    let e = env("sun", "utc\n2018-13-22T00:00:00Z\n", &[]).unwrap_err();
    assert!(e.contains(":2:") && e.contains("utc"), "{e}");
    // a missing column
    let e = env("msis", &format!("{head}{good}"), &[]).unwrap_err();
    assert!(e.contains("no column `f107`"), "{e}");
    // outside the model's domain: an altitude above 1000 km, named by line
    let e = env(
        "msis",
        "utc,lat_deg,lon_deg,alt_km,f107,f107a,ap\n2018-01-22T00:00:00Z,1,2,505,70,70,4\n2018-01-22T00:00:00Z,1,2,1200,70,70,4\n",
        &[],
    )
    .unwrap_err();
    assert!(e.contains(":3:") && e.contains("1200"), "{e}");
    // a latitude out of range
    let e = env(
        "igrf",
        &format!("{head}2018-01-22T00:00:00Z,95.0,20.0,505.0\n"),
        &[],
    )
    .unwrap_err();
    assert!(e.contains(":2:") && e.contains("lat_deg"), "{e}");
    // a bad ap_array
    let e = env(
        "msis",
        "utc,lat_deg,lon_deg,alt_km,f107,f107a,ap,ap_array\n2018-01-22T00:00:00Z,1,2,505,70,70,4,4;4;4\n",
        &[],
    )
    .unwrap_err();
    assert!(e.contains(":2:") && e.contains("ap_array"), "{e}");
    // a degree the model does not have
    let e = env("igrf", &format!("{head}{good}"), &["--degree", "14"]).unwrap_err();
    assert!(e.contains("--degree"), "{e}");
}
