//! Error of the precession-nutation knot interpolation (module docs of `frames`): the
//! interpolated GCRF→ITRF rotation against the full series, sampled over a year, for several
//! knot steps. The default (1 h) must stay far below the 1e-8 rad budget.

mod common;

use adcs_hil::frames::{EarthOrientation, EarthRotationModel, DEFAULT_CIP_KNOT_STEP_S};
use adcs_hil::time::{Duration, Eop, Epoch};
use common::check::Worst;
use common::frames::angle_between;

fn max_error(step_s: f64) -> f64 {
    let mut eo =
        EarthOrientation::with_knot_step(Eop::vendored(), EarthRotationModel::Iau2006Cio, step_s)
            .expect("valid step");
    let e0 = Epoch::from_gregorian_utc_at_midnight(2018, 1, 1);
    let mut worst = Worst::new(format!("CIP interpolation error (rad), {step_s} s knots"));
    // 1500 samples over 365 days at an irrational-ish spacing (hits all knot phases).
    for i in 0..1500 {
        let e = e0 + Duration::from_seconds(i as f64 * 21_023.7);
        worst.push(angle_between(&eo.r_itrf_gcrf(e), &eo.r_itrf_gcrf_direct(e)));
    }
    worst.finite_max()
}

#[test]
fn cip_interpolation_error() {
    let mut default_err = f64::NAN;
    for step in [3_600.0, DEFAULT_CIP_KNOT_STEP_S, 86_400.0] {
        let err = max_error(step);
        println!(
            "knot step {:>6} s: max interpolation error over 2018 {:.2e} rad",
            step, err
        );
        if step == DEFAULT_CIP_KNOT_STEP_S {
            default_err = err;
        }
    }
    assert!(default_err < 5e-12, "{default_err}");
}
