//! Conical shadow: limits, the penumbra duration of a 505 km orbit against the analytic value,
//! and the visible fraction against brute-force ray tracing of the solar disk.

mod common;

use adcs_hil::constants::{SUN_RADIUS_M, WGS84_A_M, WGS84_B_M};
use adcs_hil::env::eclipse::{
    disk_visible_fraction, sunlit_fraction, EarthShape, EclipseConfig, Occulter,
};
use common::check::Worst;
use nalgebra::Vector3;

const AU_M: f64 = 1.495_978_707e11;
const MU_EARTH: f64 = 3.986_004_415e14;
const R_ORBIT_M: f64 = WGS84_A_M + 505e3;

fn sun_x() -> Vector3<f64> {
    Vector3::new(AU_M, 0.0, 0.0)
}

/// Ground truth: the fraction of a uniform solar disk (perpendicular to the line of sight)
/// whose rays to the spacecraft miss the occulting ellipsoid (semi-axes a, a, b along Z).
fn ray_traced_fraction(r_sat: &Vector3<f64>, r_sun: &Vector3<f64>, a: f64, b: f64) -> f64 {
    let los = (r_sun - r_sat).normalize();
    let e1 = los.cross(&Vector3::new(0.3, 0.5, 0.8)).normalize();
    let e2 = los.cross(&e1);
    let scale = |v: &Vector3<f64>| Vector3::new(v.x / a, v.y / a, v.z / b);
    let o = scale(r_sat);
    let (nr, nphi) = (300usize, 600usize);
    let mut visible = 0usize;
    for i in 0..nr {
        // equal-area rings: ρ² uniform
        let rho = SUN_RADIUS_M * ((i as f64 + 0.5) / nr as f64).sqrt();
        for j in 0..nphi {
            let phi = (j as f64 + 0.5) / nphi as f64 * std::f64::consts::TAU;
            let p = r_sun + (e1 * phi.cos() + e2 * phi.sin()) * rho;
            let d = scale(&(p - r_sat));
            let t = -o.dot(&d) / d.norm_squared();
            let blocked = t > 0.0 && (o + d * t).norm_squared() < 1.0;
            if !blocked {
                visible += 1;
            }
        }
    }
    visible as f64 / (nr * nphi) as f64
}

fn circular(u: f64, polar: bool) -> Vector3<f64> {
    if polar {
        Vector3::new(u.cos(), 0.0, u.sin()) * R_ORBIT_M
    } else {
        Vector3::new(u.cos(), u.sin(), 0.0) * R_ORBIT_M
    }
}

#[test]
fn full_sun_and_deep_umbra() {
    for occ in [
        Occulter::WGS84_SPHERE,
        Occulter::wgs84_ellipsoid(Vector3::z()),
    ] {
        // Sub-solar side.
        assert_eq!(sunlit_fraction(&circular(0.0, false), &sun_x(), &occ), 1.0);
        // Terminator crossing above the limb, still lit.
        assert_eq!(sunlit_fraction(&circular(1.5, false), &sun_x(), &occ), 1.0);
        // Anti-solar point: deep umbra.
        assert_eq!(
            sunlit_fraction(&circular(std::f64::consts::PI, false), &sun_x(), &occ),
            0.0
        );
        assert_eq!(sunlit_fraction(&circular(2.9, true), &sun_x(), &occ), 0.0);
        // Inside the Earth: documented clamp to 0.
        assert_eq!(
            sunlit_fraction(&Vector3::new(-1e6, 0.0, 0.0), &sun_x(), &occ),
            0.0
        );
    }
}

#[test]
fn penumbra_of_a_505_km_orbit_is_monotone_and_lasts_2a_over_omega() {
    // β = 0: the Sun in the orbit plane. The Sun–Earth separation seen from the spacecraft
    // changes at the orbital rate ω, so the penumbra lasts 2a/ω ≈ 8.4 s (a: Sun apparent radius).
    let omega = (MU_EARTH / R_ORBIT_M.powi(3)).sqrt();
    let period = std::f64::consts::TAU / omega;
    let dt = 0.005;
    let n = (period / dt) as usize;
    let occ = Occulter::WGS84_SPHERE;
    let nu: Vec<f64> = (0..n)
        .map(|i| sunlit_fraction(&circular(omega * i as f64 * dt, false), &sun_x(), &occ))
        .collect();
    let first_partial = nu.iter().position(|&v| v < 1.0).expect("entry");
    let first_umbra = nu.iter().position(|&v| v == 0.0).expect("umbra");
    let last_umbra = nu.iter().rposition(|&v| v == 0.0).expect("umbra end");
    let last_partial = nu.iter().rposition(|&v| v < 1.0).expect("exit");
    for w in nu[first_partial..=first_umbra].windows(2) {
        assert!(w[1] <= w[0], "not monotone on entry");
    }
    for w in nu[last_umbra..=last_partial].windows(2) {
        assert!(w[1] >= w[0], "not monotone on exit");
    }
    let entry_s = (first_umbra - first_partial) as f64 * dt;
    let exit_s = (last_partial - last_umbra) as f64 * dt;
    let a = (SUN_RADIUS_M / AU_M).asin();
    let expected = 2.0 * a / omega;
    let umbra_s = (last_umbra - first_umbra) as f64 * dt;
    println!("penumbra entry {entry_s:.3} s, exit {exit_s:.3} s (analytic {expected:.3} s); umbra {umbra_s:.1} s of {period:.1} s");
    assert!((entry_s - expected).abs() < 0.05, "{entry_s} vs {expected}");
    assert!((exit_s - expected).abs() < 0.05, "{exit_s} vs {expected}");
    // Umbra: 2(b − a)/ω, about 35.6 min at 505 km. The Sun's parallax (r/AU ≈ 4.6e-5 rad at each
    // boundary, 0.04 s) lengthens it slightly; the penumbra durations are unaffected.
    let b = (WGS84_A_M / R_ORBIT_M).asin();
    let umbra_expected = 2.0 * (b - a) / omega;
    assert!(
        (umbra_s - umbra_expected).abs() < 0.15,
        "{umbra_s} vs {umbra_expected}"
    );
}

#[test]
fn sphere_fraction_matches_ray_tracing_through_the_penumbra() {
    let omega = (MU_EARTH / R_ORBIT_M.powi(3)).sqrt();
    let occ = Occulter::WGS84_SPHERE;
    let b = (WGS84_A_M / R_ORBIT_M).asin();
    // Satellite angle u where the separation c = π − u equals b + a … b − a.
    let a = (SUN_RADIUS_M / AU_M).asin();
    let mut worst = Worst::new("|nu - ray traced|, sphere");
    for k in 0..=10 {
        let c = b + a - 2.0 * a * (k as f64 / 10.0);
        let r = circular(std::f64::consts::PI - c, false);
        let f = sunlit_fraction(&r, &sun_x(), &occ);
        let truth = ray_traced_fraction(&r, &sun_x(), WGS84_A_M, WGS84_A_M);
        worst.push((f - truth).abs());
    }
    let worst = worst.finite_max();
    println!("sphere: max |ν − ray traced| = {worst:.2e} (ω = {omega:.3e} rad/s)");
    assert!(worst < 2e-3, "{worst}");
}

#[test]
fn ellipsoid_fraction_matches_ray_tracing_over_the_pole() {
    // Polar orbit with the Sun in its plane: the shadow boundary is seen over the poles, where the
    // ellipsoid is 21 km lower than the sphere.
    let occ = Occulter::wgs84_ellipsoid(Vector3::z());
    let sph = Occulter::WGS84_SPHERE;
    let n = 200_000;
    let mut entry_ell = None;
    let mut entry_sph = None;
    let mut penumbra = Vec::new();
    for i in 0..n {
        let u = std::f64::consts::FRAC_PI_2 + (i as f64 / n as f64) * 0.5;
        let r = circular(u, true);
        let f = sunlit_fraction(&r, &sun_x(), &occ);
        if f < 1.0 && entry_ell.is_none() {
            entry_ell = Some(u);
        }
        if sunlit_fraction(&r, &sun_x(), &sph) < 1.0 && entry_sph.is_none() {
            entry_sph = Some(u);
        }
        if f > 0.0 && f < 1.0 {
            penumbra.push((r, f));
        }
    }
    // Twelve points spread evenly through the entry penumbra.
    let checked = 12;
    let mut worst = Worst::new("|nu - ray traced|, ellipsoid");
    for k in 0..checked {
        let (r, f) = penumbra[k * (penumbra.len() - 1) / (checked - 1)];
        let truth = ray_traced_fraction(&r, &sun_x(), WGS84_A_M, WGS84_B_M);
        worst.push((f - truth).abs());
    }
    let worst = worst.finite_max();
    let (ue, us) = (entry_ell.expect("entry"), entry_sph.expect("entry"));
    let omega = (MU_EARTH / R_ORBIT_M.powi(3)).sqrt();
    println!(
        "ellipsoid: {checked} penumbra points, max |ν − ray traced| = {worst:.2e}; shadow entry {:.2} s later than the sphere's",
        (ue - us) / omega
    );
    assert!(penumbra.len() > 1000, "penumbra sampled too coarsely");
    assert!(worst < 3e-3, "{worst}");
    assert!(
        ue > us,
        "the flattened Earth must cast its polar shadow later"
    );
}

#[test]
fn ellipsoid_equals_sphere_in_the_equatorial_plane() {
    let occ = Occulter::wgs84_ellipsoid(Vector3::z());
    let sph = Occulter::WGS84_SPHERE;
    let a = (SUN_RADIUS_M / AU_M).asin();
    let b = (WGS84_A_M / R_ORBIT_M).asin();
    for k in 0..=20 {
        let c = b + 1.2 * a - 2.4 * a * (k as f64 / 20.0);
        let r = circular(std::f64::consts::PI - c, false);
        let d = sunlit_fraction(&r, &sun_x(), &occ) - sunlit_fraction(&r, &sun_x(), &sph);
        // Only rounding: limb angle from vectors vs asin(R/r), times dν/db ≈ 1/a.
        assert!(d.abs() < 1e-8, "{d}");
    }
}

#[test]
fn disk_overlap_geometry() {
    let (a, b) = (4.65e-3, 1.18);
    // Sun centre on the limb: a little more than half visible (the limb is convex).
    let half = disk_visible_fraction(a, b, b);
    assert!(half > 0.5 && half < 0.5 + 0.01, "{half}");
    // Equal disks centred: all hidden; annular transit: 1 − (b/a)².
    assert_eq!(disk_visible_fraction(1.0, 1.0, 0.0), 0.0);
    assert!((disk_visible_fraction(1.0, 0.5, 0.1) - 0.75).abs() < 1e-15);
    // Symmetry of two equal disks half overlapping: the lens area formula.
    let lens = 2.0 * (0.5f64).acos() - 0.5 * (3.0f64).sqrt();
    let f = disk_visible_fraction(1.0, 1.0, 1.0);
    assert!(
        (f - (1.0 - lens / std::f64::consts::PI)).abs() < 1e-12,
        "{f}"
    );
}

#[test]
fn eclipse_config_default_and_parsing() {
    let d = EclipseConfig::default();
    assert_eq!(d.earth_shape, EarthShape::Wgs84Ellipsoid);
    let c: EclipseConfig = toml::from_str("earth_shape = \"sphere\"").expect("toml");
    assert_eq!(c.occulter(Vector3::z()), Occulter::WGS84_SPHERE);
    assert!(toml::from_str::<EclipseConfig>("earth_shape = \"cube\"").is_err());
    assert!(toml::from_str::<EclipseConfig>("shape = \"sphere\"").is_err());
}
