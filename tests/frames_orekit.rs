//! GCRF → ITRF against Orekit 13.1.9 (IERS 2010, full EOP incl. tidal corrections):
//! the four check matrices of `orekit_egm2008_summary.json` and the 1441 GCRF/ITRF position
//! pairs of `orekit_c_egm2008_70_sun_moon.csv`. Data: tests/data/orekit/ (see README there).

mod common;

use adcs_hil::frames::{EarthOrientation, EarthRotationModel};
use adcs_hil::time::{Duration, Eop};
use common::check::Worst;
use common::csv::Table;
use common::data::json;
use common::frames::{angle_between, mat3, orekit_aux, rot, utc};
use common::orekit::OREKIT_ROWS;
use nalgebra::Vector3;

/// Target of the issue: ≲ 1e-8 rad. What remains is Orekit's IERS-2010 diurnal tidal and
/// libration corrections to UT1 and the pole (≲ 30 µs, ≲ 0.5 mas), which we do not apply.
const ROTATION_TOL_RAD: f64 = 1e-8;

#[test]
fn check_matrices_and_eop_match_orekit() {
    let summary = json("orekit/orekit_egm2008_summary.json");
    let aux = orekit_aux(&summary);
    let mut eo = EarthOrientation::new(Eop::vendored(), EarthRotationModel::Iau2006Cio);
    let eop = Eop::vendored();
    for a in aux {
        let e = utc(a["utc"].as_str().expect("utc"));
        let r_ref = rot(mat3(&a["R_gcrf_to_itrf"]));
        let ang_interp = angle_between(&eo.r_itrf_gcrf(e), &r_ref);
        let ang_direct = angle_between(&eo.r_itrf_gcrf_direct(e), &r_ref);
        let v = eop.at(e);
        let f = |k: &str| a[k].as_f64().expect("number");
        println!(
            "{}: rotation error interpolated {:.3e} rad, direct {:.3e} rad; \
             UT1-UTC {:+.2} us, xp {:+.3} mas, yp {:+.3} mas, dX {:+.3} mas, dY {:+.3} mas, \
             LOD {:+.3} ms (ours - Orekit)",
            a["utc"].as_str().unwrap_or(""),
            ang_interp,
            ang_direct,
            (v.dut1_s - f("ut1_minus_utc_s")) * 1e6,
            (v.xp_rad - f("xp_rad")) / 4.848_136_811e-9,
            (v.yp_rad - f("yp_rad")) / 4.848_136_811e-9,
            (v.dx_rad - f("dX_rad")) / 4.848_136_811e-9,
            (v.dy_rad - f("dY_rad")) / 4.848_136_811e-9,
            (v.lod_s - f("lod_s")) * 1e3,
        );
        assert!(ang_interp < ROTATION_TOL_RAD && ang_direct < ROTATION_TOL_RAD);
        // UT1-UTC: Orekit adds the tidal terms (tens of µs).
        assert!((v.dut1_s - f("ut1_minus_utc_s")).abs() < 5e-5);
        // Pole: tidal terms ≲ 0.5 mas.
        assert!((v.xp_rad - f("xp_rad")).abs() < 0.6 * 4.85e-9);
        assert!((v.yp_rad - f("yp_rad")).abs() < 0.6 * 4.85e-9);
        // Celestial pole offsets: same Bulletin B values, interpolation only.
        assert!((v.dx_rad - f("dX_rad")).abs() < 0.02 * 4.85e-9);
        assert!((v.dy_rad - f("dY_rad")).abs() < 0.02 * 4.85e-9);
    }
}

#[test]
fn dense_positions_match_orekit_itrf() {
    let summary = json("orekit/orekit_egm2008_summary.json");
    let epoch0 = utc(summary["epoch_utc"].as_str().expect("epoch"));
    let rows = Table::read("orekit/orekit_c_egm2008_70_sun_moon.csv", OREKIT_ROWS);
    let [it, ix, iy, iz, jx, jy, jz] = [
        "t_s", "x_gcrf_m", "y_gcrf_m", "z_gcrf_m", "x_itrf_m", "y_itrf_m", "z_itrf_m",
    ]
    .map(|c| rows.col(c));
    let mut eo = EarthOrientation::new(Eop::vendored(), EarthRotationModel::Iau2006Cio);
    let mut worst = Worst::new("GCRF->ITRF rotation error (rad)");
    let mut worst_m = Worst::new("GCRF->ITRF position error (m)");
    let mut worst_back_m = Worst::new("ITRF->GCRF position error (m)");
    let mut sum = 0.0;
    for r in rows.rows() {
        let e = epoch0 + Duration::from_seconds(r.f(it));
        let r_gcrf = Vector3::new(r.f(ix), r.f(iy), r.f(iz));
        let r_itrf_ref = Vector3::new(r.f(jx), r.f(jy), r.f(jz));
        let r_itrf = eo.itrf_from_gcrf(e, &r_gcrf);
        let d = (r_itrf - r_itrf_ref).norm();
        let ang = d / r_gcrf.norm();
        worst.push(ang);
        worst_m.push(d);
        sum += ang;
        let back = eo.gcrf_from_itrf(e, &r_itrf_ref);
        worst_back_m.push((back - r_gcrf).norm());
    }
    let (worst, worst_m, worst_back_m) = (
        worst.finite_max(),
        worst_m.finite_max(),
        worst_back_m.finite_max(),
    );
    println!(
        "1441 points over 1 day: max rotation error {:.3e} rad ({:.2} mm at {:.0} km), mean {:.3e} rad; \
         ITRF->GCRF max {:.2} mm",
        worst,
        worst_m * 1e3,
        6883.0,
        sum / rows.len() as f64,
        worst_back_m * 1e3
    );
    assert!(worst < ROTATION_TOL_RAD, "{worst}");
}

#[test]
fn simple_models_are_what_they_claim() {
    // ERA-only and eq. A1/A3-A4 against Orekit at t0: error dominated by precession-nutation.
    let summary = json("orekit/orekit_egm2008_summary.json");
    let a = &summary["aux_frames_eop_ephemerides"][0];
    let e = utc(a["utc"].as_str().expect("utc"));
    let r_ref = rot(mat3(&a["R_gcrf_to_itrf"]));
    for model in [EarthRotationModel::EraOnly, EarthRotationModel::GmstA3A4] {
        let mut eo = EarthOrientation::new(Eop::vendored(), model);
        let ang = angle_between(&eo.r_itrf_gcrf(e), &r_ref);
        println!(
            "{model:?}: {:.4} deg from Orekit's ITRF at 2018-01-22",
            ang.to_degrees()
        );
        assert!(ang.to_degrees() < 0.3);
    }
}
