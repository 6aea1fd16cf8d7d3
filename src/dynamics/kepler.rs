//! Two-body helpers: osculating Keplerian elements ↔ Cartesian state, and exact Kepler
//! propagation by universal variables (the sharp reference for the two-body integrator test).

use nalgebra::{Rotation3, Vector3};
use std::f64::consts::TAU;

/// Classical osculating elements (angles in radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerElements {
    pub a_m: f64,
    pub e: f64,
    pub i_rad: f64,
    pub raan_rad: f64,
    pub argp_rad: f64,
    pub nu_rad: f64,
}

/// Cartesian state from elements (Vallado 4th ed. Algorithm 10, COE2RV): perifocal state rotated
/// by R3(−Ω) R1(−i) R3(−ω).
pub fn state_from_elements(el: &KeplerElements, mu_m3s2: f64) -> (Vector3<f64>, Vector3<f64>) {
    let p = el.a_m * (1.0 - el.e * el.e);
    let (sn, cn) = el.nu_rad.sin_cos();
    let r_pqw = Vector3::new(p * cn / (1.0 + el.e * cn), p * sn / (1.0 + el.e * cn), 0.0);
    let k = (mu_m3s2 / p).sqrt();
    let v_pqw = Vector3::new(-k * sn, k * (el.e + cn), 0.0);
    let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), el.raan_rad)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), el.i_rad)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), el.argp_rad);
    (rot * r_pqw, rot * v_pqw)
}

/// Osculating elements from a state (Vallado Algorithm 9, RV2COE). For a circular or equatorial
/// orbit the undefined angles are folded into `nu` (argument of latitude / true longitude).
pub fn elements_from_state(r: &Vector3<f64>, v: &Vector3<f64>, mu_m3s2: f64) -> KeplerElements {
    let h = r.cross(v);
    let rn = r.norm();
    let n = Vector3::z().cross(&h);
    let e_vec = (v.cross(&h)) / mu_m3s2 - r / rn;
    let e = e_vec.norm();
    let energy = v.norm_squared() / 2.0 - mu_m3s2 / rn;
    let a = -mu_m3s2 / (2.0 * energy);
    let i = (h.z / h.norm()).clamp(-1.0, 1.0).acos();
    let raan = if n.norm() > 1e-12 * h.norm() {
        n.y.atan2(n.x).rem_euclid(TAU)
    } else {
        0.0
    };
    let (argp, nu) = if e > 1e-11 {
        let nn = if n.norm() > 1e-12 * h.norm() {
            n.normalize()
        } else {
            Vector3::x()
        };
        let argp = angle_in_plane(&nn, &e_vec, &h);
        let nu = angle_in_plane(&e_vec, r, &h);
        (argp, nu)
    } else {
        let nn = if n.norm() > 1e-12 * h.norm() {
            n.normalize()
        } else {
            Vector3::x()
        };
        (0.0, angle_in_plane(&nn, r, &h))
    };
    KeplerElements {
        a_m: a,
        e,
        i_rad: i,
        raan_rad: raan,
        argp_rad: argp,
        nu_rad: nu,
    }
}

/// Angle from `from` to `to` about the normal `h` (0 … 2π).
fn angle_in_plane(from: &Vector3<f64>, to: &Vector3<f64>, h: &Vector3<f64>) -> f64 {
    let c = from.dot(to);
    let s = from.cross(to).dot(&h.normalize());
    s.atan2(c).rem_euclid(TAU)
}

/// Stumpff functions C(z), S(z).
fn stumpff(z: f64) -> (f64, f64) {
    if z > 1e-6 {
        let sz = z.sqrt();
        ((1.0 - sz.cos()) / z, (sz - sz.sin()) / (sz * z))
    } else if z < -1e-6 {
        let sz = (-z).sqrt();
        ((sz.cosh() - 1.0) / (-z), (sz.sinh() - sz) / (sz * -z))
    } else {
        (
            0.5 - z / 24.0 + z * z / 720.0,
            1.0 / 6.0 - z / 120.0 + z * z / 5040.0,
        )
    }
}

/// Exact two-body propagation over `dt_s` by universal variables (Curtis 3rd ed. Algorithms
/// 3.3-3.4; Vallado Algorithm 8). Elliptic orbits are first reduced modulo the period.
pub fn propagate_two_body(
    r0: &Vector3<f64>,
    v0: &Vector3<f64>,
    dt_s: f64,
    mu_m3s2: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let r0n = r0.norm();
    let vr0 = r0.dot(v0) / r0n;
    let alpha = 2.0 / r0n - v0.norm_squared() / mu_m3s2;
    let sqmu = mu_m3s2.sqrt();
    let mut dt = dt_s;
    if alpha > 0.0 {
        let period = TAU / (alpha.powi(3) * mu_m3s2).sqrt();
        dt = dt.rem_euclid(period);
    }
    let mut chi = sqmu * alpha.abs() * dt;
    for _ in 0..100 {
        let z = alpha * chi * chi;
        let (c, s) = stumpff(z);
        let f =
            r0n * vr0 / sqmu * chi * chi * c + (1.0 - alpha * r0n) * chi.powi(3) * s + r0n * chi
                - sqmu * dt;
        let fp = r0n * vr0 / sqmu * chi * (1.0 - z * s) + (1.0 - alpha * r0n) * chi * chi * c + r0n;
        let d = f / fp;
        chi -= d;
        if d.abs() < 1e-13 * chi.abs().max(1.0) {
            break;
        }
    }
    let z = alpha * chi * chi;
    let (c, s) = stumpff(z);
    let f = 1.0 - chi * chi / r0n * c;
    let g = dt - chi.powi(3) * s / sqmu;
    let r = r0 * f + v0 * g;
    let rn = r.norm();
    let fdot = sqmu / (rn * r0n) * (z * s - 1.0) * chi;
    let gdot = 1.0 - chi * chi / rn * c;
    (r, r0 * fdot + v0 * gdot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::{GM_EARTH_EGM2008_M3S2 as MU, WGS84_A_M};

    #[test]
    fn elements_roundtrip_and_reference_state() {
        // The Orekit reference's initial state (`tests/data/README.md`, the Orekit cases).
        let el = KeplerElements {
            a_m: WGS84_A_M + 505000.0,
            e: 0.0,
            i_rad: 97.45f64.to_radians(),
            raan_rad: 100f64.to_radians(),
            argp_rad: 0.0,
            nu_rad: 0.0,
        };
        let (r, v) = state_from_elements(&el, MU);
        let r_ref = Vector3::new(-1195244.1966818217, 6778566.6826451905, 0.0);
        let v_ref = Vector3::new(971.7092081185328, 171.3385507941543, 7545.603390701487);
        assert!((r - r_ref).norm() < 1e-6, "{r:?}");
        assert!((v - v_ref).norm() < 1e-9, "{v:?}");
        let back = elements_from_state(&r, &v, MU);
        assert!((back.a_m - el.a_m).abs() < 1e-6);
        assert!((back.raan_rad - el.raan_rad).abs() < 1e-12);
        assert!((back.i_rad - el.i_rad).abs() < 1e-12);
    }

    #[test]
    fn full_period_returns_home_and_energy_is_kept() {
        let el = KeplerElements {
            a_m: 7.0e6,
            e: 0.1,
            i_rad: 0.5,
            raan_rad: 1.0,
            argp_rad: 2.0,
            nu_rad: 0.3,
        };
        let (r0, v0) = state_from_elements(&el, MU);
        let t = TAU * (el.a_m.powi(3) / MU).sqrt();
        for dt in [t, 0.37 * t, 3.5 * t] {
            let (r, v) = propagate_two_body(&r0, &v0, dt, MU);
            let e0 = v0.norm_squared() / 2.0 - MU / r0.norm();
            let e1 = v.norm_squared() / 2.0 - MU / r.norm();
            assert!(((e1 - e0) / e0).abs() < 1e-12);
            assert!(((r.cross(&v) - r0.cross(&v0)).norm()) / r0.cross(&v0).norm() < 1e-12);
        }
        let (r, _) = propagate_two_body(&r0, &v0, t, MU);
        assert!((r - r0).norm() < 1e-5);
        // elements say where we should be after a fraction of the orbit
        let (r, _) = propagate_two_body(&r0, &v0, 0.25 * t, MU);
        let el1 = elements_from_state(&r, &propagate_two_body(&r0, &v0, 0.25 * t, MU).1, MU);
        assert!((el1.a_m - el.a_m).abs() < 1e-4);
    }
}
