//! `adcs-hil identify` on the synthetic PicSat record (tests/common/identify.rs, the paper's 10
//! open-loop stretches and 3 detumbling ones): the time of one identification (target: under a
//! minute here); then on `ADCS_HIL_IDENTIFY_SEEDS` seeds (default 20), at nominal noise and with
//! the star tracker's and the gyro's noise doubled, how many of the identified values (inertia
//! moments, biases, m_mag, K_dst) lie within the tolerance and within 3 σ of the truth;
//! and the same with the config's Gauss-Markov gyro bias, which `identify` whitens
//! (`ADCS_HIL_IDENTIFY_GM_SEEDS`, default 10); seeds from `ADCS_HIL_IDENTIFY_SEED0` + 1 (default
//! 101). For m_mag and K_dst it also prints the RMS error against the mean reported σ and the
//! RMS of z = error/σ (1 if the σ is honest), and the RMS z of the inertia and the biases.
//! Prints the figures; not a criterion benchmark (one run takes seconds to a minute, so it is
//! timed once).

#[path = "../tests/common/identify.rs"]
mod synth;

use adcs_hil::identify::{self, Options};
use std::time::Instant;

fn identify_layout(l: &synth::Layout) -> (identify::Identification, synth::Truth) {
    let c = synth::config(l);
    let csv = synth::record(l, &c);
    let tm = synth::telemetry(&csv, &c);
    let mut o = Options::for_config(&c);
    o.products = true;
    o.detumble = !l.detumble_s.is_empty();
    let r = identify::identify(&tm, "synthetic.csv", &c, std::path::Path::new("."), &o)
        .expect("identification runs");
    (r, synth::truth(&c))
}

fn main() {
    let l = synth::Layout::paper(7);
    let c = synth::config(&l);
    let t0 = Instant::now();
    let csv = synth::record(&l, &c);
    let t_rec = t0.elapsed().as_secs_f64();
    let tm = synth::telemetry(&csv, &c);
    let mut o = Options::for_config(&c);
    o.products = true;
    let t1 = Instant::now();
    let r = identify::identify(&tm, "synthetic.csv", &c, std::path::Path::new("."), &o)
        .expect("identification runs");
    let t_id = t1.elapsed().as_secs_f64();
    print!("{}", identify::report::text(&r));
    let t = synth::truth(&c);
    if let Some(d) = &r.detumble {
        println!(
            "k_det {:.5e} vs {:.5e} ({:+.2} %)",
            d.k_det.value,
            t.k_det,
            100.0 * (d.k_det.value / t.k_det - 1.0)
        );
    }
    println!(
        "identify (paper layout, {} samples): {t_id:.1} s (target 60 s: ratio {:.2}); recording it: {t_rec:.1} s",
        tm.len(),
        t_id / 60.0
    );

    let seeds: u64 = std::env::var("ADCS_HIL_IDENTIFY_SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    // Nominal noise: how often each value is within the tolerance (inertia 1 %, bias
    // 1e-4 rad/s, m_mag and K_dst 5 %), and the error in units of the reported σ.
    // Doubled noise: how many values the reported 3σ covers.
    // Then the config's Gauss-Markov gyro bias (whitened by `identify`) at nominal noise, on
    // `ADCS_HIL_IDENTIFY_GM_SEEDS` seeds (default 10).
    // The first seed less one (another set of records for a second look).
    let seed0: u64 = std::env::var("ADCS_HIL_IDENTIFY_SEED0")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100);
    let gm_seeds: u64 = std::env::var("ADCS_HIL_IDENTIFY_GM_SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    for (factor, gm, what, seeds) in [
        (1.0, false, "nominal", seeds),
        (2.0, false, "noise x2", seeds),
        (1.0, true, "Gauss-Markov gyro", gm_seeds),
    ] {
        let (mut covered, mut total, mut within) = (0usize, 0usize, 0usize);
        // m_mag and K_dst: squared relative error, relative σ and z, and seeds all within.
        let (mut split_e2, mut split_se, mut split_z2, mut split_n) = (0.0, 0.0, 0.0, 0usize);
        let mut seeds_all_within = 0usize;
        // RMS z of the inertia moments and of the biases: whether their σ is honest too.
        let (mut zi2, mut zb2, mut n_ib) = (0.0, 0.0, 0usize);
        for seed in 1..=seeds {
            let mut l = synth::Layout::paper(seed0 + seed);
            l.noise_factor = factor;
            l.gauss_markov = gm;
            l.detumble_s.clear();
            let (r, t) = identify_layout(&l);
            let mut checks: Vec<(String, f64, f64, f64, f64)> = Vec::new();
            for a in 0..3 {
                let m = r.torque_free.moments[a];
                let want = t.inertia_s_kgm2[(a, a)];
                checks.push((format!("I_{a}{a}"), m.value, m.se, want, 0.01 * want));
                let b = r.torque_free.bias_s_radps[a];
                checks.push((format!("b_{a}"), b.value, b.se, t.bias_s_radps[a], 1e-4));
            }
            if let Some(d) = &r.disturbance {
                for a in 0..3 {
                    let m = d.m_mag_s_am2[a];
                    let want = t.m_mag_s_am2[a];
                    checks.push((format!("m_{a}"), m.value, m.se, want, 0.05 * want));
                    let k = d.k_dst[a];
                    checks.push((
                        format!("K_{a}"),
                        k.value,
                        k.se,
                        t.k_dst[a],
                        0.05 * t.k_dst[a],
                    ));
                }
            }
            let mut line = format!("{what} seed {seed}:");
            let mut all = true;
            for (name, v, se, truth, tol) in &checks {
                let z = (v - truth) / se;
                total += 1;
                if name.starts_with("I_") {
                    zi2 += z * z;
                    n_ib += 1;
                } else if name.starts_with("b_") {
                    zb2 += z * z;
                }
                if name.starts_with("m_") || name.starts_with("K_") {
                    split_e2 += (v / truth - 1.0).powi(2);
                    split_se += se / truth.abs();
                    split_z2 += z * z;
                    split_n += 1;
                }
                // NaN (a missing standard error) counts as not covered.
                let (cov, ok) = (z.abs() <= 3.0, (v - truth).abs() <= *tol);
                covered += usize::from(cov);
                within += usize::from(ok);
                all &= ok;
                if !(cov && ok) {
                    line.push_str(&format!(" {name} {:+.2e} ({z:+.1}σ)", v - truth));
                }
            }
            seeds_all_within += usize::from(all);
            println!("{line}");
        }
        // NaN (a missing σ) propagates into the figures rather than vanishing.
        let n = split_n.max(1) as f64;
        println!(
            "{what}, m_mag and K_dst over {split_n} values: RMS error {:.2} %, mean reported σ {:.2} %, RMS z {:.2}; seeds with every value within tolerance: {seeds_all_within} of {seeds}",
            100.0 * (split_e2 / n).sqrt(),
            100.0 * split_se / n,
            (split_z2 / n).sqrt()
        );
        let n_ib = n_ib.max(1) as f64;
        println!(
            "{what}, RMS z of the inertia moments {:.2}, of the biases {:.2} ({n_ib} each)",
            (zi2 / n_ib).sqrt(),
            (zb2 / n_ib).sqrt()
        );
        println!(
            "{what}, {seeds} seeds: within the issue's tolerance {within} of {total} values; within 3σ {covered} of {total}"
        );
    }
}
