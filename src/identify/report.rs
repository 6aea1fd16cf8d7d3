//! The text report of `adcs-hil identify` and the TOML snippet to paste into `hil-config/`
//! (`[spacecraft] inertia_s_kgm2`, `[devices.gyro1] initial_bias_radps`, `[disturbances]
//! m_mag_s_am2` / `k_dst`, `[unit.detumble] bdot_gain_am2s_per_t`).

use super::metric::{self, SubsetMetric};
use super::{Estimate, Identification, Sets};
use std::fmt::Write;

fn e(x: &Estimate) -> String {
    format!("{:.6e} ± {:.2e}", x.value, x.se)
}

fn sets(out: &mut String, name: &str, s: &Sets) {
    let line = |out: &mut String, what: &str, v: &[SubsetMetric]| {
        if v.is_empty() {
            let _ = writeln!(out, "  eq. 12 {what}: none");
            return;
        }
        let m = metric::mean(v);
        let _ = writeln!(
            out,
            "  eq. 12 {what} ({} subsets), mean Σ|Δω| per subset X/Y/Z: {:.3e} {:.3e} {:.3e} rad/s",
            v.len(),
            m[0],
            m[1],
            m[2]
        );
    };
    let _ = writeln!(out, "{name}");
    line(out, "identification", &s.identification);
    line(out, "validation", &s.validation);
}

fn corr(out: &mut String, names: &[String], c: &Option<nalgebra::DMatrix<f64>>) {
    let Some(c) = c else {
        let _ = writeln!(out, "  correlation: JᵀJ singular");
        return;
    };
    let _ = writeln!(out, "  correlation:");
    for (i, n) in names.iter().enumerate() {
        let _ = write!(out, "    {n:>10}");
        for j in 0..names.len() {
            let _ = write!(out, " {:+.2}", c[(i, j)]);
        }
        let _ = writeln!(out);
    }
}

/// The human-readable report.
pub fn text(r: &Identification) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} gyro samples, {} open-loop stretches ({} s), {} subsets",
        r.file,
        r.samples,
        r.open_loop_stretches.len(),
        r.open_loop_stretches
            .iter()
            .map(|(a, b)| format!("{:.0}", b - a))
            .collect::<Vec<_>>()
            .join(", "),
        r.subsets
    );
    let _ = match &r.noise {
        Some(n) => writeln!(
            out,
            "gyro residuals whitened for the config's noise: white {:.2e}/{:.2e}/{:.2e} rad/s per reading plus a Gauss-Markov bias of σ {:.2e}/{:.2e}/{:.2e} rad/s, {} s (--white-noise: take them as white)",
            n.white_radps.x,
            n.white_radps.y,
            n.white_radps.z,
            n.gm_sigma_radps.x,
            n.gm_sigma_radps.y,
            n.gm_sigma_radps.z,
            n.gm_tau_s
        ),
        None => writeln!(
            out,
            "gyro residuals taken as white, weighted per axis by their RMS"
        ),
    };
    let tf = &r.torque_free;
    let _ = writeln!(
        out,
        "steps 1-2 (torque-free, eq. 8-10): {}",
        tf.fit.termination
    );
    let names = ["I_xx", "I_yy", "I_zz", "I_xy", "I_xz", "I_yz"];
    for (n, m) in names.iter().zip(tf.moments.iter()) {
        let _ = writeln!(out, "  {n} = {} kg m^2", e(m));
    }
    for (a, b) in ["x", "y", "z"].iter().zip(tf.bias_s_radps.iter()) {
        let _ = writeln!(out, "  gyro bias {a} = {} rad/s (S)", e(b));
    }
    let _ = writeln!(
        out,
        "  (the trace is held at the config's: torque-free motion does not see the inertia's scale)"
    );
    corr(&mut out, &tf.parameter_names, &tf.correlation);
    let _ = writeln!(
        out,
        "  eq. 11: min ||omega(t_i)|| = {:.4e} rad/s, max ||I^-1 T_dst|| = {:.3e} s^-2 (config's disturbance values), Δt <= ||omega|| / (10 ||I^-1 T_max||) = {:.1} s",
        tf.omega_min_radps, tf.alpha_dst_max_ps2, tf.window_s
    );
    sets(
        &mut out,
        "  the identified model (inertia, biases and, with steps 3-4, eq. 13's torque) on the 100 s subsets",
        &tf.sets,
    );
    if let Some(d) = &r.disturbance {
        let _ = writeln!(out, "steps 3-4 (eq. 13): {}", d.fit.termination);
        for (a, m) in ["x", "y", "z"].iter().zip(d.m_mag_s_am2.iter()) {
            let _ = writeln!(out, "  m_mag {a} = {} A m^2 (S)", e(m));
        }
        for (a, k) in ["x", "y", "z"].iter().zip(d.k_dst.iter()) {
            let _ = writeln!(out, "  K_dst {a} = {}", e(k));
        }
        if d.samples_without_attitude > 0 {
            let _ = writeln!(
                out,
                "  {} samples without a star-tracker attitude left out (drag, SRP and gravity gradient need it)",
                d.samples_without_attitude
            );
        }
        let n: Vec<String> = ["m_x", "m_y", "m_z", "K_x", "K_y", "K_z"]
            .map(String::from)
            .to_vec();
        corr(&mut out, &n, &d.correlation);
        sets(&mut out, "  steps 3-4", &d.sets);
    }
    if let Some(d) = &r.detumble {
        let _ = writeln!(out, "detumble (§6.1, eq. 14): {}", d.fit.termination);
        let _ = writeln!(out, "  k_det = {} A m^2 s / T", e(&d.k_det));
        sets(&mut out, "  detumble", &d.sets);
        for (k, (id, s)) in d.norm_sums_radps.iter().enumerate() {
            let _ = writeln!(
                out,
                "  stretch {} ({}): Σ| ||omega_meas|| - ||omega_model|| | = {:.3e} rad/s",
                k + 1,
                if *id { "identification" } else { "validation" },
                s
            );
        }
    }
    for n in &r.notes {
        let _ = writeln!(out, "note: {n}");
    }
    out
}

fn arr(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter()
            .map(|x| format!("{x:.6e}"))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The TOML snippet for `hil-config/` (keys of `crate::config`).
pub fn toml_snippet(r: &Identification) -> String {
    let mut out = String::new();
    let i = &r.torque_free.inertia_s_kgm2;
    let _ = writeln!(out, "# adcs-hil identify {} (paper §5-6)", r.file);
    let _ = writeln!(out, "[spacecraft]");
    let _ = writeln!(out, "inertia_s_kgm2 = [");
    for row in 0..3 {
        let _ = writeln!(out, "  {},", arr(&[i[(row, 0)], i[(row, 1)], i[(row, 2)]]));
    }
    let _ = writeln!(out, "]");
    let b = nalgebra::Vector3::from(r.torque_free.bias_s_radps.map(|e| e.value));
    let b_g = r.gyro_mount * b;
    let _ = writeln!(out, "\n[devices.gyro1]");
    let _ = writeln!(out, "initial_bias_radps = {}", arr(b_g.as_slice()));
    if let Some(d) = &r.disturbance {
        let _ = writeln!(out, "\n[disturbances]");
        let _ = writeln!(
            out,
            "m_mag_s_am2 = {}",
            arr(&d.m_mag_s_am2.map(|e| e.value))
        );
        let _ = writeln!(out, "k_dst = {}", arr(&d.k_dst.map(|e| e.value)));
    }
    if let Some(d) = &r.detumble {
        let _ = writeln!(out, "\n[unit.detumble]");
        let k = d.k_det.value;
        let _ = writeln!(out, "bdot_gain_am2s_per_t = {}", arr(&[k, k, k]));
    }
    out
}
