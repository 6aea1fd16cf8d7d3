//! Cross-check against Orekit's own NRLMSISE-00 (a Java port): the density at the start of the
//! shared Orekit drag reference (tests/data/nrlmsise00/orekit_t0_density.csv), both with Orekit's
//! default APPARENT local solar time (from the DE-440 Sun in ITRF) and with the MEAN one.
//! Orekit takes day of year and seconds of day in UT1.

mod common;

use adcs_hil::env::atmosphere::{
    apparent_local_solar_time_h, gtd7d, mean_local_solar_time_h, MsisInput, Switches,
};
use common::csv::Table;

#[test]
fn density_at_the_orekit_reference_epoch() {
    let table = Table::read("nrlmsise00/orekit_t0_density.csv", 1);
    let row = table.row(0);
    let f = |name: &str| row.get(name);
    assert!(row.s("utc").starts_with("2018-01-22T00:00:00")); // day 22
    let ut1_s = f("ut1_minus_utc_s"); // seconds of the UT1 day at 00:00:00 UTC
    let lon_deg = f("lon_deg");
    let base = MsisInput {
        doy: 22,
        ut_s: ut1_s,
        alt_km: f("h_m") / 1000.0,
        lat_deg: f("lat_gd_deg"),
        lon_deg,
        lst_h: 0.0,
        f107a_sfu: f("f107a_sfu"),
        f107_sfu: f("f107_sfu"),
        ap: [f("ap"); 7],
    };
    let lon_sat = f("y_itrf_m").atan2(f("x_itrf_m"));
    let lon_sun = f("sun_y_itrf_m").atan2(f("sun_x_itrf_m"));
    assert!((lon_sat.to_degrees() - lon_deg).abs() < 1e-9);
    let apparent = MsisInput {
        lst_h: apparent_local_solar_time_h(lon_sat, lon_sun),
        ..base
    };
    // Orekit's MEAN mode wraps UT/3600 + lon/15 into [0, 24) h (here −1.40 h → 22.60 h). The
    // model is 24-h periodic only up to its rounded HR = 0.2618 (1.5e-5 rad per 24 h), which
    // here moves the density by 3.7e-6: wrap as Orekit does to compare.
    let mean = MsisInput {
        lst_h: mean_local_solar_time_h(ut1_s, lon_deg).rem_euclid(24.0),
        ..base
    };
    let sw = Switches::all_on();
    let rho_app = gtd7d(&apparent, &sw).unwrap().rho_kgm3;
    let rho_mean = gtd7d(&mean, &sw).unwrap().rho_kgm3;
    let e_app = (rho_app / f("rho_apparent_kgm3") - 1.0).abs();
    let e_mean = (rho_mean / f("rho_mean_kgm3") - 1.0).abs();
    println!(
        "Orekit NRLMSISE-00 at t0: APPARENT lst {:.6} h rho {rho_app:.10e} (rel err {e_app:.2e}); \
         MEAN lst {:.6} h rho {rho_mean:.10e} (rel err {e_mean:.2e})",
        apparent.lst_h, mean.lst_h
    );
    assert!(e_app < 1e-6, "{e_app}");
    assert!(e_mean < 1e-6, "{e_mean}");
}
