//! Sun and Moon against JPL DE-440 (through Orekit 13.1.9) at the four check epochs of
//! `orekit_egm2008_summary.json`, and what the differences imply for the third-body
//! acceleration on the PicSat-like 505 km orbit over one day.

mod common;

use adcs_hil::constants::{GM_MOON_M3S2, GM_SUN_M3S2};
use adcs_hil::env::ephemeris::{self, Ephemeris};
use adcs_hil::time::{Duration, Epoch};
use common::check::Worst;
use common::data::json;
use common::frames::{orekit_aux, utc, vec3};
use nalgebra::Vector3;

type V3 = Vector3<f64>;

/// Angle between two vectors, accurate for tiny angles.
fn angle(a: &V3, b: &V3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// Third-body acceleration with the indirect term (Montenbruck & Gill eq. 3.37; paper A26).
fn third_body(r: &V3, s: &V3, gm: f64) -> V3 {
    let d = s - r;
    gm * (d / d.norm().powi(3) - s / s.norm().powi(3))
}

struct Check {
    t_s: f64,
    epoch: Epoch,
    sun_ref: V3,
    moon_ref: V3,
}

fn checks() -> (Epoch, Vec<Check>) {
    let summary = json("orekit/orekit_egm2008_summary.json");
    let epoch0 = utc(summary["epoch_utc"].as_str().expect("epoch"));
    let aux = orekit_aux(&summary);
    let v = aux
        .iter()
        .map(|a| Check {
            t_s: a["t_s"].as_f64().expect("t"),
            epoch: utc(a["utc"].as_str().expect("utc")),
            sun_ref: vec3(&a["sun_gcrf_m"]),
            moon_ref: vec3(&a["moon_gcrf_m"]),
        })
        .collect();
    (epoch0, v)
}

#[test]
fn sun_and_moon_match_de440() {
    let (_, checks) = checks();
    let mut cache = Ephemeris::new();
    for c in &checks {
        let sun = ephemeris::sun_gcrf_m(c.epoch);
        let moon = ephemeris::moon_gcrf_m(c.epoch);
        let (sun_c, moon_c) = cache.sun_moon_gcrf_m(c.epoch);
        let ds = (sun - c.sun_ref).norm();
        let dm = (moon - c.moon_ref).norm();
        println!(
            "t = {:>6} s: Sun {:.2} km ({:.2e} rad), Moon {:.3} km ({:.2e} rad, range {:+.3} km); \
             cache vs direct {:.1} mm / {:.1} mm",
            c.t_s,
            ds / 1e3,
            angle(&sun, &c.sun_ref),
            dm / 1e3,
            angle(&moon, &c.moon_ref),
            (moon.norm() - c.moon_ref.norm()) / 1e3,
            (sun_c - sun).norm() * 1e3,
            (moon_c - moon).norm() * 1e3,
        );
        // epv00: 3.7 km RMS / 11 km max over 1900-2100 (vs DE405); 0.26 km here.
        assert!(ds < 1e3, "Sun {ds} m");
        // moon98 (Meeus truncation of ELP-2000/82): ~4 km (1.5") here.
        assert!(dm < 6e3, "Moon {dm} m");
        // The cache adds millimetres.
        assert!((sun_c - sun).norm() < 0.02 && (moon_c - moon).norm() < 0.2);
    }
}

#[test]
fn third_body_error_over_one_day_is_small() {
    // The error of the series against DE-440, interpolated between the four check epochs
    // (cubic through t = 0, 6, 12, 24 h), is added back to make a "DE-440-like" Sun and Moon.
    // Both are used to integrate the 505 km orbit (two-body + Sun + Moon, RK4 10 s) for one day;
    // the final difference is what the analytic series cost in position.
    let (_, checks) = checks();
    let ts: Vec<f64> = checks.iter().map(|c| c.t_s).collect();
    let err_sun: Vec<V3> = checks
        .iter()
        .map(|c| c.sun_ref - ephemeris::sun_gcrf_m(c.epoch))
        .collect();
    let err_moon: Vec<V3> = checks
        .iter()
        .map(|c| c.moon_ref - ephemeris::moon_gcrf_m(c.epoch))
        .collect();
    let lagrange = |vals: &[V3], t: f64| -> V3 {
        let mut out = V3::zeros();
        for j in 0..4 {
            let mut w = 1.0;
            for m in 0..4 {
                if m != j {
                    w *= (t - ts[m]) / (ts[j] - ts[m]);
                }
            }
            out += vals[j] * w;
        }
        out
    };
    let summary = json("orekit/orekit_egm2008_summary.json");
    let epoch0 = utc(summary["epoch_utc"].as_str().expect("epoch"));
    let r0 = vec3(&summary["initial_state_gcrf"]["r_m"]);
    let v0 = vec3(&summary["initial_state_gcrf"]["v_mps"]);
    let mu = summary["mu_m3s2"].as_f64().expect("mu");

    let mut max_da = Worst::new("third-body acceleration change (m/s^2)");
    let mut run = |corrected: bool| -> V3 {
        let mut eph = Ephemeris::new();
        let mut accel = |t: f64, r: &V3| -> V3 {
            let e = epoch0 + Duration::from_seconds(t);
            let (mut s, mut m) = eph.sun_moon_gcrf_m(e);
            let a_series = third_body(r, &s, GM_SUN_M3S2) + third_body(r, &m, GM_MOON_M3S2);
            if corrected {
                s += lagrange(&err_sun, t);
                m += lagrange(&err_moon, t);
            }
            let a3 = third_body(r, &s, GM_SUN_M3S2) + third_body(r, &m, GM_MOON_M3S2);
            if corrected {
                max_da.push((a3 - a_series).norm());
            }
            -mu * r / r.norm().powi(3) + a3
        };
        let (mut r, mut v) = (r0, v0);
        let h = 10.0;
        for i in 0..8640 {
            let t = i as f64 * h;
            let k1v = accel(t, &r);
            let k1r = v;
            let k2v = accel(t + h / 2.0, &(r + k1r * h / 2.0));
            let k2r = v + k1v * h / 2.0;
            let k3v = accel(t + h / 2.0, &(r + k2r * h / 2.0));
            let k3r = v + k2v * h / 2.0;
            let k4v = accel(t + h, &(r + k3r * h));
            let k4r = v + k3v * h;
            r += (k1r + 2.0 * k2r + 2.0 * k3r + k4r) * h / 6.0;
            v += (k1v + 2.0 * k2v + 2.0 * k3v + k4v) * h / 6.0;
        }
        r
    };
    let r_series = run(false);
    let r_de440 = run(true);
    let d = (r_series - r_de440).norm();
    let max_da = max_da.finite_max();
    println!(
        "third-body acceleration error (series - DE-440-like): max {max_da:.2e} m/s^2; \
         position difference after 1 day: {:.3} m",
        d
    );
    // Far below the 5 m budget of the 1-day Orekit comparison (measured: ~2 mm).
    assert!(d < 0.02, "{d} m");
}
