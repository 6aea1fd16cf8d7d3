//! EGM2008 70×70 gravity against satkit 0.24.2, the coefficient loader's error paths, and the
//! acceleration as the gradient of the potential.

mod common;

use adcs_hil::env::gravity::{GravityCoefficients, GravityError, GravityField, GravityKind};
use common::check::amax;
use nalgebra::Vector3;

fn egm() -> GravityCoefficients {
    GravityCoefficients::egm2008_70().expect("embedded EGM2008")
}

/// satkit 0.24.2 `earthgravity::accel(&r_itrf, 70, 70, EGM2008)` at 45° N, 10° E, 500 km
/// (brahe 1.8.1 agrees to 1e-14).
#[test]
fn egm2008_70x70_matches_satkit() {
    let g = GravityField::from_coefficients(
        &egm(),
        GravityKind::Harmonics {
            degree: 70,
            order: 70,
        },
    )
    .unwrap();
    // The reference point was given rounded to mm; this is the exact WGS84 conversion of
    // (45° N, 10° E, 500 km) that it rounds from (a 0.5 mm shift changes a by ~1e-9 m/s²).
    let (a_wgs, f) = (6378137.0f64, 1.0 / 298.257223563);
    let e2 = f * (2.0 - f);
    let (lat, lon, h) = (45f64.to_radians(), 10f64.to_radians(), 500e3);
    let nrad = a_wgs / (1.0 - e2 * lat.sin().powi(2)).sqrt();
    let r = Vector3::new(
        (nrad + h) * lat.cos() * lon.cos(),
        (nrad + h) * lat.cos() * lon.sin(),
        (nrad * (1.0 - e2) + h) * lat.sin(),
    );
    assert!(
        amax(
            "geodetic -> ITRF (m)",
            &(r - Vector3::new(4797140.643, 845865.326, 4840901.799))
        ) < 5e-4
    );
    let a = g.accel_itrf_mps2(&r);
    let want = Vector3::new(-5.891576253679628, -1.0388951264474915, -5.96199332417921);
    let err = (a - want).norm();
    println!(
        "EGM2008 70x70 vs satkit: |Δa| = {err:.3e} m/s² (|a| = {:.6})",
        a.norm()
    );
    assert!(err < 1e-12, "a = {a:?}, satkit = {want:?}");
    // The harmonic part is far from zero: point mass alone is ~1e-2 m/s² off.
    let pm = GravityField::from_coefficients(&egm(), GravityKind::PointMass).unwrap();
    assert!((pm.accel_itrf_mps2(&r) - want).norm() > 1e-3);
}

/// Brute-force potential U = GM/r Σ (R/r)^n P̄_nm(sin φ)(C̄ cos mλ + S̄ sin mλ) with the fully
/// normalised Legendre functions by the standard column recursion; its central-difference gradient
/// must equal the Cunningham acceleration (an independent formulation).
#[allow(clippy::needless_range_loop)] // triangular (n, m) indexing reads best as indices
fn potential(c: &GravityCoefficients, nmax: usize, r: &Vector3<f64>) -> f64 {
    let rn = r.norm();
    let sphi = r.z / rn;
    let cphi = (1.0 - sphi * sphi).sqrt();
    let lam = r.y.atan2(r.x);
    let mut p = vec![vec![0.0f64; nmax + 1]; nmax + 1];
    p[0][0] = 1.0;
    for m in 1..=nmax {
        let k = if m == 1 {
            3f64.sqrt()
        } else {
            ((2 * m + 1) as f64 / (2 * m) as f64).sqrt()
        };
        p[m][m] = k * cphi * p[m - 1][m - 1];
    }
    for m in 0..=nmax {
        for n in (m + 1)..=nmax {
            let (nf, mf) = (n as f64, m as f64);
            let a = ((2.0 * nf - 1.0) * (2.0 * nf + 1.0) / ((nf - mf) * (nf + mf))).sqrt();
            let b = if n >= m + 2 {
                ((2.0 * nf + 1.0) * (nf + mf - 1.0) * (nf - mf - 1.0)
                    / ((2.0 * nf - 3.0) * (nf + mf) * (nf - mf)))
                    .sqrt()
            } else {
                0.0
            };
            p[n][m] = a * sphi * p[n - 1][m] - if n >= m + 2 { b * p[n - 2][m] } else { 0.0 };
        }
    }
    let mut u = 0.0;
    for n in 2..=nmax {
        let f = (c.radius_m / rn).powi(n as i32);
        for m in 0..=n {
            let ml = m as f64 * lam;
            u += f * p[n][m] * (c.c(n, m) * ml.cos() + c.s(n, m) * ml.sin());
        }
    }
    c.gm_m3s2 / rn * u
}

#[test]
fn acceleration_is_gradient_of_potential() {
    let c = egm();
    let n = 20;
    let g = GravityField::from_coefficients(
        &c,
        GravityKind::Harmonics {
            degree: n,
            order: n,
        },
    )
    .unwrap();
    let pm = GravityField::point_mass(c.gm_m3s2);
    for r in [
        Vector3::new(-1195244.2, 6778566.7, 10.0),
        Vector3::new(3.0e6, -2.0e6, 5.9e6),
        Vector3::new(-4.1e6, -4.0e6, -3.5e6),
    ] {
        let a = g.accel_itrf_mps2(&r) - pm.accel_itrf_mps2(&r);
        let h = 1.0;
        let mut grad = Vector3::zeros();
        for k in 0..3 {
            let mut dp = r;
            let mut dm = r;
            dp[k] += h;
            dm[k] -= h;
            grad[k] = (potential(&c, n, &dp) - potential(&c, n, &dm)) / (2.0 * h);
        }
        let err = (a - grad).norm();
        assert!(err < 1e-8 * a.norm(), "r={r:?} a={a:?} grad={grad:?}");
    }
}

#[test]
fn pole_is_not_singular() {
    let g = GravityField::from_coefficients(
        &egm(),
        GravityKind::Harmonics {
            degree: 70,
            order: 70,
        },
    )
    .unwrap();
    let a = g.accel_itrf_mps2(&Vector3::new(0.0, 0.0, 6.9e6));
    assert!(a.iter().all(|x| x.is_finite()));
    assert!((a.norm() - 3.986004415e14 / 6.9e6f64.powi(2)).abs() < 0.1);
}

#[test]
fn degree_beyond_file_is_an_error() {
    let e = GravityField::from_coefficients(
        &egm(),
        GravityKind::Harmonics {
            degree: 71,
            order: 71,
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            GravityError::BeyondFile {
                file_degree: 70,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("only goes to degree 70"), "{e}");
    let e = GravityField::from_coefficients(
        &egm(),
        GravityKind::Harmonics {
            degree: 10,
            order: 11,
        },
    )
    .unwrap_err();
    assert!(matches!(e, GravityError::OrderAboveDegree { .. }), "{e}");
}

fn embedded_text() -> String {
    use std::io::Read;
    let gz = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/gravity/EGM2008_70x70.gfc.gz"
    ))
    .unwrap();
    let mut s = String::new();
    flate2::read::GzDecoder::new(&gz[..])
        .read_to_string(&mut s)
        .unwrap();
    s
}

#[test]
fn truncated_files_are_clear_errors() {
    let text = embedded_text();
    // A missing row in the middle (a hole): "truncated or incomplete".
    let holed: String = text
        .lines()
        .filter(|l| !l.starts_with("gfc    40   17"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = GravityCoefficients::from_gfc_str(&holed, "holed.gfc").unwrap_err();
    assert!(
        matches!(e, GravityError::Missing { n: 40, m: 17, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("truncated"), "{e}");

    // A file cut mid-row: the broken line is named.
    let lines = text.lines().count();
    for cut_chars in [30, 60, 95] {
        let cut = &text[..text.trim_end().len() - cut_chars];
        let e = GravityCoefficients::from_gfc_str(cut, "cut.gfc").unwrap_err();
        let msg = e.to_string();
        match e {
            GravityError::Parse { line, .. } => assert_eq!(line, lines, "{msg}"),
            GravityError::Missing { n: 70, m: 70, .. } => {}
            _ => panic!("{msg}"),
        }
        assert!(msg.contains("cut.gfc"), "{msg}");
    }

    // A file cut in the header.
    let e = GravityCoefficients::from_gfc_str(&text[..400], "head.gfc").unwrap_err();
    assert!(e.to_string().contains("end_of_head"), "{e}");

    // A truncated gzip stream.
    let gz = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/gravity/EGM2008_70x70.gfc.gz"
    ))
    .unwrap();
    let e = GravityCoefficients::from_gfc_gz_bytes(&gz[..gz.len() / 2], "half.gfc.gz").unwrap_err();
    assert!(e.to_string().contains("truncated or corrupt"), "{e}");

    // A file whose rows stop at degree 30 loads, and asking it for 70 names the file's degree.
    let short: String = text
        .lines()
        .filter(|l| {
            !l.starts_with("gfc")
                || l.split_whitespace()
                    .nth(1)
                    .and_then(|n| n.parse::<usize>().ok())
                    .is_some_and(|n| n <= 30)
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let c = GravityCoefficients::from_gfc_str(&short, "deg30.gfc").unwrap();
    assert_eq!(c.max_degree, 30);
    let e = GravityField::from_coefficients(
        &c,
        GravityKind::Harmonics {
            degree: 70,
            order: 70,
        },
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("deg30.gfc") && e.to_string().contains("degree 30"),
        "{e}"
    );
}

/// Header values and rows that parse as numbers but cannot be a gravity field: a non-finite or
/// non-positive GM or radius, a coefficient above 1 (fully normalised), a duplicated row —
/// each an error naming the file (and the line where there is one), never a silently wrong
/// field or a NaN at the first orbit step.
#[test]
fn implausible_headers_and_rows_are_clear_errors() {
    let text = embedded_text();
    let replace_header = |key: &str, value: &str| -> String {
        text.lines()
            .map(|l| {
                if l.split_whitespace().next() == Some(key) {
                    format!("{key} {value}\n")
                } else {
                    format!("{l}\n")
                }
            })
            .collect()
    };
    for (key, value) in [
        ("earth_gravity_constant", "nan"),
        ("earth_gravity_constant", "inf"),
        ("earth_gravity_constant", "-3.986004415E+14"),
        ("radius", "0"),
        ("radius", "-6378136.3"),
    ] {
        let bad = replace_header(key, value);
        assert_ne!(bad, text, "{key} replaced");
        let e = GravityCoefficients::from_gfc_str(&bad, "hdr.gfc").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("hdr.gfc") && msg.contains(key),
            "{key} {value}: {msg}"
        );
    }
    // a coefficient blown up (a corrupted exponent)
    let (line_no, row) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.starts_with("gfc    40   17"))
        .expect("row 40 17");
    let f: Vec<&str> = row.split_whitespace().collect();
    let blown = text.replacen(
        row,
        &format!("gfc 40 17 1.0e+300 {} {} {}", f[4], f[5], f[6]),
        1,
    );
    match GravityCoefficients::from_gfc_str(&blown, "big.gfc").unwrap_err() {
        GravityError::Parse { line, message, .. } => {
            assert_eq!(line, line_no + 1, "{message}");
            assert!(message.contains("degree 40 order 17"), "{message}");
        }
        e => panic!("{e}"),
    }
    // the same row twice: the second is named, with the first's line
    let twice = text.replacen(row, &format!("{row}\n{row}"), 1);
    match GravityCoefficients::from_gfc_str(&twice, "dup.gfc").unwrap_err() {
        GravityError::Parse { line, message, .. } => {
            assert_eq!(line, line_no + 2, "{message}");
            assert!(
                message.contains(&format!("line {}", line_no + 1)),
                "{message}"
            );
        }
        e => panic!("{e}"),
    }
}
