//! Plausible ranges: the magnitudes a CubeSat-to-small-satellite simulator (a 0.1 kg PocketQube
//! to a ~1000 kg small satellite) can meaningfully be given. A value outside its range is not
//! "invalid maths" (the section validators catch that: NaN, sign, unit norm …) but physically
//! absurd for this class of spacecraft (an inertia of 1e-20 kg·m² spins a model at 1e14 deg/s,
//! a gyro angle noise of 1e308 rad turns every reading into NaN). Each is refused at validation
//! with its range and unit named, so `check-config` stops it before a run.
//!
//! The ranges, and why (SI, the key's unit):
//!
//! | key | range | reasoning |
//! |---|---|---|
//! | `spacecraft.mass_kg` | 0.05 … 1000 kg | PocketQube (~0.2 kg) to a small satellite |
//! | `spacecraft.inertia_s_kgm2` | elements ≤ 1e4, principal moments ≥ 1e-5 kg·m² | 0.25 kg 5 cm cube ≈ 1e-4; 1000 kg, 2 m ≈ 7e2 |
//! | panel `area_m2`, cannonball areas | ≤ 100 m² | deployed arrays of a small satellite |
//! | `cd`, `cannonball_cd` | ≤ 10 | free-molecular flat plate ≈ 2-3 |
//! | `cannonball_cr` | ≤ 3 | 1 + reflectivity ∈ [1, 2] |
//! | `environment.solar_pressure.p_ref_npm2` | ≤ 1e-4 N/m² | 4.56e-6 at 1 au |
//! | `environment.solar_pressure.reference_distance_m` | 1e10 … 1e13 m | about 1 au (1.496e11 m) |
//! | `disturbances.m_mag_s_am2` | ≤ 10 A·m² | residual dipoles are mA·m² to 1 A·m² |
//! | `disturbances.k_dst` | ≤ 10 | a gain near 1 (paper eq. 13) |
//! | gyro biases, bias σ | ≤ 1 rad/s | raw MEMS offset 0.17 rad/s (paper §5) |
//! | gyro bias instability, RRW | ≤ 0.1 rad/s, ≤ 0.1 rad/s/√s | MEMS: 1e-5 … 1e-3 |
//! | gyro ARW | ≤ 0.1 rad/√s | MEMS: 1e-4 |
//! | gyro angle noise, angle quantum | ≤ 0.1 rad | readout: µrad |
//! | gyro `range_radps`, fault `range_radps` | ≤ 100 rad/s | MEMS ±300 … ±2000 deg/s |
//! | gyro `bias_correlation_time_s` | ≤ 1e7 s | a Gauss-Markov τ of minutes to days |
//! | magnetometer bias, bias σ, noise, quantum | ≤ 1e-3 T | the Earth's field is ≤ 6.5e-5 T |
//! | magnetometer `range_t` | ≤ 1e-2 T | ±800 µT (MM200) |
//! | magnetometer `mtq_coupling_t_per_am2` | ≤ 0.1 T/(A·m²) | 2e-4 at 10 cm |
//! | star tracker σ | ≤ 0.1 rad | arcseconds |
//! | star tracker `max_rate_radps` | ≤ 1 rad/s | 0.2 … 3 deg/s |
//! | star tracker `acquisition_time_s` | ≤ 86400 s | seconds to minutes |
//! | star tracker `mean_star_count` | ≤ 1e4 | tens |
//! | MTQ `max_dipole_am2` | ≤ 100 A·m² | 0.1 … 30 |
//! | MTQ `time_constant_s` | ≤ 10 s | ms |
//! | wheel `max_torque_nm` | ≤ 10 N·m | 1e-4 … 0.2 |
//! | wheel `max_momentum_nms` | ≤ 100 N·m·s | 1e-3 … 10 |
//! | wheel `rotor_inertia_kgm2` | 1e-9 … 1 kg·m² | 1e-6 … 1e-2 |
//! | wheel `motor_time_constant_s` | ≤ 100 s | ms |
//! | wheel `coulomb_band_radps`, `speed_quantization_radps` | ≤ 1e3 rad/s | |
//! | wheel friction | ≤ `max_torque_nm` (viscous: at 1e3 rad/s) | |
//! | wheel `speed_loop_kp_per_s`, `speed_loop_ki_per_s2` | ≤ 1e4, ≤ 1e6 | |
//! | `unit.detumble.bdot_gain_am2s_per_t` | ≤ 1e9 A·m²·s/T | 2e5 (0.2 A·m² at 1 µT/s) |
//! | fault `noise_scale`/`friction_scale` `factor` | ≤ 1e6 | |
//! | fault `bias_si`, `value_si` | ≤ 1e3 (SI of the device) | |
//!
//! Every message prints numbers with [`fmt_num`] (no 300-digit decimals).

use super::{Config, Issues};
use crate::devices::faults::FaultKind;

/// A number for a message: plain for ordinary magnitudes, exponent notation for huge or tiny
/// ones (`1e308`, not 309 digits; `1e-300`, not 300 zeros).
pub fn fmt_num(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-4..1e7).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// [`fmt_num`] over a slice: `[1, 2e300, NaN]`.
pub fn fmt_nums(xs: &[f64]) -> String {
    let parts: Vec<String> = xs.iter().map(|x| fmt_num(*x)).collect();
    format!("[{}]", parts.join(", "))
}

struct Ranges<'a> {
    v: &'a mut Issues,
}

impl Ranges<'_> {
    /// `lo ≤ x ≤ hi` (NaN fails).
    fn range(&mut self, key: &str, x: f64, lo: f64, hi: f64, unit: &str) {
        if !(x >= lo && x <= hi) {
            self.v.push((
                key.to_string(),
                format!(
                    "{} is outside the plausible range {} … {} {unit} (a CubeSat-to-small-satellite simulator)",
                    fmt_num(x),
                    fmt_num(lo),
                    fmt_num(hi)
                ),
            ));
        }
    }

    /// `|x| ≤ hi`.
    fn abs(&mut self, key: &str, x: f64, hi: f64, unit: &str) {
        if x.is_nan() || x.abs() > hi {
            self.v.push((
                key.to_string(),
                format!(
                    "{} is outside the plausible range |x| ≤ {} {unit} (a CubeSat-to-small-satellite simulator)",
                    fmt_num(x),
                    fmt_num(hi)
                ),
            ));
        }
    }

    fn abs3(&mut self, key: &str, x: &[f64; 3], hi: f64, unit: &str) {
        for (i, xi) in x.iter().enumerate() {
            self.abs(&format!("{key}[{i}]"), *xi, hi, unit);
        }
    }

    fn abs33(&mut self, key: &str, x: &[[f64; 3]; 3], hi: f64, unit: &str) {
        for (i, row) in x.iter().enumerate() {
            self.abs3(&format!("{key}[{i}]"), row, hi, unit);
        }
    }
}

/// Smallest principal moment of inertia, kg·m².
pub const MIN_PRINCIPAL_MOMENT_KGM2: f64 = 1e-5;
/// Largest inertia element, kg·m².
pub const MAX_INERTIA_KGM2: f64 = 1e4;
/// Spacecraft mass range, kg.
pub const MASS_RANGE_KG: (f64, f64) = (0.05, 1000.0);

/// Every value of `c` outside its plausible range (dotted key paths from the document root).
pub fn issues(c: &Config) -> Issues {
    let mut v = Issues::new();
    let mut r = Ranges { v: &mut v };
    let sc = &c.spacecraft;
    r.range(
        "spacecraft.mass_kg",
        sc.mass_kg,
        MASS_RANGE_KG.0,
        MASS_RANGE_KG.1,
        "kg",
    );
    // (elements beyond MAX_INERTIA_KGM2: `config::check_inertia`) principal moments only
    // once every element is in range (else the eigen-solve overflows)
    if sc
        .inertia_s_kgm2
        .iter()
        .flatten()
        .all(|x| x.abs() <= MAX_INERTIA_KGM2)
    {
        if let Ok(p) = crate::frames::principal_axes(&sc.inertia_s()) {
            let min = p.i_a_kgm2.min();
            if min.is_nan() || min < MIN_PRINCIPAL_MOMENT_KGM2 {
                r.v.push((
                    "spacecraft.inertia_s_kgm2".into(),
                    format!(
                        "principal moments {} kg·m²: the smallest is below the plausible {} kg·m² (a 0.25 kg, 5 cm PocketQube has ~1e-4)",
                        fmt_nums(p.i_a_kgm2.as_slice()),
                        fmt_num(MIN_PRINCIPAL_MOMENT_KGM2)
                    ),
                ));
            }
        }
    }
    for (i, p) in c.surfaces.panels.iter().enumerate() {
        r.range(
            &format!("surfaces.panels[{i}].area_m2"),
            p.area_m2,
            0.0,
            100.0,
            "m²",
        );
        r.range(&format!("surfaces.panels[{i}].cd"), p.cd, 0.0, 10.0, "");
        r.abs3(
            &format!("surfaces.panels[{i}].cop_s_m"),
            &p.cop_s_m,
            10.0,
            "m",
        );
    }
    let sf = &c.surface_forces;
    r.range(
        "surface_forces.cannonball_cd",
        sf.cannonball_cd,
        0.0,
        10.0,
        "",
    );
    r.range(
        "surface_forces.cannonball_cr",
        sf.cannonball_cr,
        0.0,
        3.0,
        "",
    );
    r.range(
        "surface_forces.cannonball_drag_area_m2",
        sf.cannonball_drag_area_m2,
        0.0,
        100.0,
        "m²",
    );
    r.range(
        "surface_forces.cannonball_srp_area_m2",
        sf.cannonball_srp_area_m2,
        0.0,
        100.0,
        "m²",
    );
    let sp = &c.environment.solar_pressure;
    r.range(
        "environment.solar_pressure.p_ref_npm2",
        sp.p_ref_npm2,
        0.0,
        1e-4,
        "N/m²",
    );
    r.range(
        "environment.solar_pressure.reference_distance_m",
        sp.reference_distance_m,
        1e10,
        1e13,
        "m",
    );
    let d = &c.disturbances;
    r.abs3("disturbances.m_mag_s_am2", &d.m_mag_s_am2, 10.0, "A·m²");
    r.abs3("disturbances.k_dst", &d.k_dst, 10.0, "");
    for (i, k) in c.unit.detumble.bdot_gain_am2s_per_t.iter().enumerate() {
        r.abs(
            &format!("unit.detumble.bdot_gain_am2s_per_t[{i}]"),
            *k,
            1e9,
            "A·m²·s/T",
        );
    }
    let dv = &c.devices;
    for (name, g) in [("gyro1", &dv.gyro1), ("gyro2", &dv.gyro2)] {
        let k = |s: &str| format!("devices.{name}.{s}");
        r.abs3(
            &k("initial_bias_radps"),
            &g.initial_bias_radps,
            1.0,
            "rad/s",
        );
        r.abs3(
            &k("initial_bias_sigma_radps"),
            &g.initial_bias_sigma_radps,
            1.0,
            "rad/s",
        );
        r.abs3(
            &k("bias_instability_radps"),
            &g.bias_instability_radps,
            0.1,
            "rad/s",
        );
        r.abs3(
            &k("rate_random_walk_radps_per_sqrt_s"),
            &g.rate_random_walk_radps_per_sqrt_s,
            0.1,
            "rad/s/√s",
        );
        r.abs3(
            &k("arw_rad_per_sqrt_s"),
            &g.arw_rad_per_sqrt_s,
            0.1,
            "rad/√s",
        );
        r.abs3(
            &k("angle_white_noise_rad"),
            &g.angle_white_noise_rad,
            0.1,
            "rad",
        );
        r.abs(
            &k("angle_quantization_rad"),
            g.angle_quantization_rad,
            0.1,
            "rad",
        );
        r.abs(&k("range_radps"), g.range_radps, 100.0, "rad/s");
        r.abs(
            &k("bias_correlation_time_s"),
            g.bias_correlation_time_s,
            1e7,
            "s",
        );
    }
    let m = &dv.magnetometer;
    r.abs3("devices.magnetometer.bias_t", &m.bias_t, 1e-3, "T");
    r.abs3(
        "devices.magnetometer.bias_sigma_t",
        &m.bias_sigma_t,
        1e-3,
        "T",
    );
    r.abs3(
        "devices.magnetometer.noise_sigma_t",
        &m.noise_sigma_t,
        1e-3,
        "T",
    );
    r.abs("devices.magnetometer.range_t", m.range_t, 1e-2, "T");
    r.abs(
        "devices.magnetometer.quantization_t",
        m.quantization_t,
        1e-3,
        "T",
    );
    r.abs33(
        "devices.magnetometer.mtq_coupling_t_per_am2",
        &m.mtq_coupling_t_per_am2,
        0.1,
        "T/(A·m²)",
    );
    let st = &dv.star_tracker;
    r.abs(
        "devices.star_tracker.cross_boresight_sigma_rad",
        st.cross_boresight_sigma_rad,
        0.1,
        "rad",
    );
    r.abs(
        "devices.star_tracker.about_boresight_sigma_rad",
        st.about_boresight_sigma_rad,
        0.1,
        "rad",
    );
    r.abs3(
        "devices.star_tracker.misalignment_rad",
        &st.misalignment_rad,
        0.1,
        "rad",
    );
    r.abs(
        "devices.star_tracker.max_rate_radps",
        st.max_rate_radps,
        1.0,
        "rad/s",
    );
    r.abs(
        "devices.star_tracker.acquisition_time_s",
        st.acquisition_time_s,
        86_400.0,
        "s",
    );
    r.abs(
        "devices.star_tracker.mean_star_count",
        st.mean_star_count,
        1e4,
        "",
    );
    r.range(
        "devices.star_tracker.min_stars",
        f64::from(st.min_stars),
        0.0,
        1e4,
        "",
    );
    for (name, q) in dv.magnetorquers() {
        let k = |s: &str| format!("devices.{name}.{s}");
        r.abs(&k("max_dipole_am2"), q.max_dipole_am2, 100.0, "A·m²");
        r.abs(
            &k("command_quantization_am2"),
            q.command_quantization_am2,
            100.0,
            "A·m²",
        );
        r.abs(&k("time_constant_s"), q.time_constant_s, 10.0, "s");
    }
    for (name, w) in dv.wheels() {
        let k = |s: &str| format!("devices.{name}.{s}");
        r.abs(&k("max_torque_nm"), w.max_torque_nm, 10.0, "N·m");
        r.abs(&k("max_momentum_nms"), w.max_momentum_nms, 100.0, "N·m·s");
        r.range(
            &k("rotor_inertia_kgm2"),
            w.rotor_inertia_kgm2,
            1e-9,
            1.0,
            "kg·m²",
        );
        r.abs(
            &k("motor_time_constant_s"),
            w.motor_time_constant_s,
            100.0,
            "s",
        );
        r.abs(
            &k("viscous_friction_nm_per_radps"),
            w.viscous_friction_nm_per_radps,
            10.0 / 1e3,
            "N·m per rad/s",
        );
        r.abs(&k("coulomb_band_radps"), w.coulomb_band_radps, 1e3, "rad/s");
        r.abs(
            &k("speed_quantization_radps"),
            w.speed_quantization_radps,
            1e3,
            "rad/s",
        );
        r.abs(&k("speed_loop_kp_per_s"), w.speed_loop_kp_per_s, 1e4, "1/s");
        r.abs(
            &k("speed_loop_ki_per_s2"),
            w.speed_loop_ki_per_s2,
            1e6,
            "1/s²",
        );
    }
    for (i, f) in dv.faults.iter().enumerate() {
        let k = |s: &str| format!("devices.faults[{i}].fault.{s}");
        match f.fault {
            FaultKind::NoiseScale { factor } | FaultKind::FrictionScale { factor } => {
                r.abs(&k("factor"), factor, 1e6, "")
            }
            FaultKind::BiasStep { bias_si } => r.abs3(&k("bias_si"), &bias_si, 1e3, "(SI)"),
            FaultKind::StuckAt { value_si } => r.abs3(&k("value_si"), &value_si, 1e3, "(SI)"),
            FaultKind::GyroRangeLimit { range_radps } => {
                r.abs(&k("range_radps"), range_radps, 100.0, "rad/s")
            }
            _ => {}
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_compact() {
        assert_eq!(fmt_num(1e308), "1e308");
        assert_eq!(fmt_num(1e-300), "1e-300");
        assert_eq!(fmt_num(3.5), "3.5");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(f64::NAN), "NaN");
        assert_eq!(fmt_num(505000.0), "505000");
    }

    #[test]
    fn defaults_are_plausible() {
        assert_eq!(issues(&Config::default()), Issues::new());
    }
}
