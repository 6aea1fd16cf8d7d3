//! `adcs-hil identify` on the synthetic PicSat record (tests/common/identify.rs, the paper's 10
//! open-loop stretches and 3 detumbling ones): the time of one identification (target: under a
//! minute here), then the standard-error coverage with the star tracker's and the gyro's noise
//! doubled: on `ADCS_HIL_IDENTIFY_SEEDS` seeds (default 20), how many of the identified values
//! (inertia moments, biases, m_mag, K_dst) lie within 3 σ of the truth. Prints the figures; not
//! a criterion benchmark (one run takes seconds to a minute, so it is timed once).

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
    let (mut covered, mut total) = (0usize, 0usize);
    for seed in 1..=seeds {
        let mut l = synth::Layout::paper(100 + seed);
        l.noise_factor = 2.0;
        l.detumble_s.clear();
        let (r, t) = identify_layout(&l);
        let mut checks: Vec<(String, f64, f64, f64)> = Vec::new();
        for a in 0..3 {
            let m = r.torque_free.moments[a];
            checks.push((format!("I_{a}{a}"), m.value, m.se, t.inertia_s_kgm2[(a, a)]));
            let b = r.torque_free.bias_s_radps[a];
            checks.push((format!("b_{a}"), b.value, b.se, t.bias_s_radps[a]));
        }
        if let Some(d) = &r.disturbance {
            for a in 0..3 {
                let m = d.m_mag_s_am2[a];
                checks.push((format!("m_{a}"), m.value, m.se, t.m_mag_s_am2[a]));
                let k = d.k_dst[a];
                checks.push((format!("K_{a}"), k.value, k.se, t.k_dst[a]));
            }
        }
        let mut line = format!("seed {seed}:");
        for (name, v, se, truth) in &checks {
            let z = (v - truth) / se;
            let ok = z.abs() <= 3.0;
            total += 1;
            covered += usize::from(ok);
            if !ok {
                line.push_str(&format!(" {name} off {z:+.1}σ"));
            }
        }
        println!("{line}");
    }
    println!("3σ coverage, noise x2, {seeds} seeds: {covered} of {total} values");
}
