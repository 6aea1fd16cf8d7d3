//! The density cache: log-linear interpolation between orbit-rate knots, holding outside them,
//! refusing bad knots without changing state.

mod common;

use adcs_hil::env::atmosphere::{gtd7d, DensityCache, DensityCacheError, MsisInput, Switches};
use common::check::Worst;

const S: i64 = 1_000_000_000; // ns per second

#[test]
fn empty_and_single_knot() {
    let mut c = DensityCache::new();
    assert!(c.is_empty());
    assert_eq!(c.density_at(0), Err(DensityCacheError::Empty));
    c.push(10 * S, 2.5e-13).unwrap();
    assert_eq!(c.len(), 1);
    for t in [0, 10 * S, 99 * S] {
        assert!((c.density_at(t).unwrap() - 2.5e-13).abs() < 1e-27);
    }
}

#[test]
fn interpolates_exponentials_exactly_and_holds_outside() {
    let mut c = DensityCache::new();
    // ρ(t) = ρ0 exp(−t/τ): log-linear interpolation is exact
    let (rho0, tau_s) = (4.0e-13, 300.0);
    let rho = |t_ns: i64| rho0 * (-(t_ns as f64 * 1e-9) / tau_s).exp();
    c.push(0, rho(0)).unwrap();
    c.push(10 * S, rho(10 * S)).unwrap();
    let mut t = 0;
    while t <= 10 * S {
        let got = c.density_at(t).unwrap();
        assert!((got / rho(t) - 1.0).abs() < 1e-14, "t {t}");
        t += S / 100; // a 10 ms attitude step
    }
    // hold before the older and after the newer knot
    assert_eq!(c.density_at(-5 * S).unwrap(), c.density_at(0).unwrap());
    assert_eq!(c.density_at(25 * S).unwrap(), c.density_at(10 * S).unwrap());
    // the knots roll: after a third push the interval is [10 s, 20 s]
    c.push(20 * S, rho(20 * S)).unwrap();
    assert_eq!(c.len(), 2);
    assert!((c.density_at(15 * S).unwrap() / rho(15 * S) - 1.0).abs() < 1e-14);
    assert_eq!(c.density_at(0).unwrap(), c.density_at(10 * S).unwrap());
    assert_eq!(c.newest_ns(), Some(20 * S));
    // midpoint of two different densities is their geometric mean
    let mut c = DensityCache::new();
    c.push(0, 1e-12).unwrap();
    c.push(2 * S, 4e-12).unwrap();
    assert!((c.density_at(S).unwrap() / 2e-12 - 1.0).abs() < 1e-14);
}

#[test]
fn bad_knots_are_refused_and_leave_the_cache_unchanged() {
    let mut c = DensityCache::new();
    c.push(0, 1e-12).unwrap();
    c.push(S, 2e-12).unwrap();
    let before = c;
    for rho in [0.0, -1e-12, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            c.push(2 * S, rho),
            Err(DensityCacheError::BadDensity { .. })
        ));
    }
    assert_eq!(
        c.push(S, 3e-12),
        Err(DensityCacheError::NotIncreasing {
            t_ns: S,
            newest_ns: S
        })
    );
    assert!(c.push(0, 3e-12).is_err());
    assert_eq!(c, before);
    c.clear();
    assert!(c.is_empty());
}

#[test]
fn along_an_orbit_the_interpolation_error_is_small() {
    // NRLMSISE-00 along a descending arc sampled every 10 s (the orbit rate), queried every
    // 10 ms: at 505 km the cache stays within 1e-4 relative of the direct evaluation.
    let at = |t_s: f64| {
        let input = MsisInput {
            doy: 22,
            ut_s: 3600.0 + t_s,
            alt_km: 505.0 - 0.01 * t_s,
            lat_deg: -60.0 + 0.0633 * t_s, // ~ 7.6 km/s along-track
            lon_deg: 100.0,
            lst_h: 10.0 + t_s / 3600.0,
            f107a_sfu: 70.0,
            f107_sfu: 70.0,
            ap: [4.0; 7],
        };
        gtd7d(&input, &Switches::all_on()).unwrap().rho_kgm3
    };
    let mut c = DensityCache::new();
    let mut worst = Worst::new("density cache rel err");
    for k in 0..60 {
        let t0 = 10 * k;
        c.push(i64::from(t0) * S, at(f64::from(t0))).unwrap();
        if k == 0 {
            continue;
        }
        let start = i64::from(t0 - 10) * 100;
        for j in start..=i64::from(t0) * 100 {
            let t_ns = j * 10_000_000;
            let got = c.density_at(t_ns).unwrap();
            let want = at(t_ns as f64 * 1e-9);
            worst.push((got / want - 1.0).abs());
        }
    }
    let worst = worst.finite_max();
    println!("density cache, 10 s knots along an arc: max rel err {worst:.3e}");
    assert!(worst < 1e-4, "{worst}");
}
