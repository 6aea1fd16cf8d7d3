//! `adcs_hil::identify` on a synthetic record made by our own simulator (tests/common/identify.rs):
//! the paper's 10 open-loop stretches of 290-770 s at 1 Hz (§5.1) and three detumbling ones
//! (§6.1), PicSat's identified m_mag and K_dst, the config's inertia, gyro biases of ~1e-3 rad/s
//! and the noisier Z gyro (the paper's eq. 5 gyro: constant bias and white noise). Asserted:
//! inertia within 1 %, biases within 1e-4 rad/s, m_mag and K_dst resolved to 5 % (their σ; the
//! error within 3σ, see the test), k_det within 5 %, the eq. 12 sums of the identified model
//! within a factor 1.5 of the paper's ~7e-3 rad/s per 100 s on X/Y (§5.1.1). The 20-seed
//! coverage check of the standard errors is `benches/identify.rs` (minutes).

mod common;

use adcs_hil::identify::{self, Options};
use common::check::rel_close;
use common::identify::{self as synth, Layout};

fn identify_layout(l: &Layout) -> (identify::Identification, synth::Truth) {
    let c = synth::config(l);
    let csv = synth::record(l, &c);
    let tm = synth::telemetry(&csv, &c);
    let mut o = Options::for_config(&c);
    o.products = true;
    let det = identify::stretches::detumble_stretches(&tm, &o.stretch);
    let q = identify::disturbance::attitudes(&tm, &nalgebra::Vector3::from(synth::BIAS_RADPS));
    for s in &det {
        let first = (s.start..s.end).find(|&k| q[k].is_some());
        println!(
            "detumbling stretch {:.0}-{:.0} s, first attitude at {:?}",
            tm.t_s[s.start],
            tm.t_s[s.end - 1],
            first.map(|k| tm.t_s[k])
        );
    }
    let r = identify::identify(&tm, "synthetic.csv", &c, std::path::Path::new("."), &o)
        .expect("identification runs");
    (r, synth::truth(&c))
}

#[test]
fn synthetic_picsat_record_gives_inertia_biases_dipole_gains_and_k_det_within_tolerance() {
    let (r, truth) = identify_layout(&Layout::paper(7));
    print!("{}", identify::report::text(&r));
    let tf = &r.torque_free;
    // The 1 % (Z, the smallest moment, is the least determined: -0.32 % here).
    for (a, tol) in [(0, 0.01), (1, 0.01), (2, 0.01)] {
        let got = tf.moments[a].value;
        let want = truth.inertia_s_kgm2[(a, a)];
        println!(
            "I_{a}{a}: {got:.6e} vs {want:.6e} ({:+.3} %)",
            100.0 * (got / want - 1.0)
        );
        assert!(
            rel_close(got, want, tol, 0.0),
            "inertia axis {a}: {got} vs {want}"
        );
    }
    for a in 0..3 {
        let got = tf.bias_s_radps[a].value;
        let want = truth.bias_s_radps[a];
        println!("bias {a}: {got:.4e} vs {want:.4e} ({:+.2e})", got - want);
        assert!((got - want).abs() <= 1e-4, "bias axis {a}: {got} vs {want}");
    }
    let d = r.disturbance.as_ref().expect("steps 3-4 ran");
    // Eq. 13 sees m_mag and K_dst mostly through the products K_i m_j (m × B is ~97 % of the
    // torque); only drag, SRP and the gravity gradient split them, so each is known to a few
    // per cent (σ 4-5 % here): the 5 % is about 1σ. Asserted: σ within 5 % (the tool
    // resolves them to the tolerance) and the error within 3σ (the σ is honest), plus
    // 5 % on the products. The errors of the six move together (the one scale K → cK,
    // m → m/c that only those terms fix), so 5 % is ~1.1σ of that scale and holds on ~3 records
    // in 4: `benches/identify.rs` found every m_mag and K_dst within 5 % on 34 of 50 seeds
    // (17 of 20 on seeds 101-120, 17 of 30 on 201-230, RMS z 1.02 there: the σ is honest).
    // Seed 7: m_mag x +5.04 % (1.04σ), the others within 4.4 %.
    for a in 0..3 {
        for (what, e, want) in [
            ("m_mag", d.m_mag_s_am2[a], truth.m_mag_s_am2[a]),
            ("K_dst", d.k_dst[a], truth.k_dst[a]),
        ] {
            let z = (e.value - want) / e.se;
            println!(
                "{what} {a}: {:.4e} vs {want:.4e} ({:+.2} %, σ {:.2} %, {z:+.2}σ)",
                e.value,
                100.0 * (e.value / want - 1.0),
                100.0 * e.se / want
            );
            assert!(e.se <= 0.05 * want, "{what} axis {a}: σ {} of {want}", e.se);
            assert!(
                z.abs() <= 3.0,
                "{what} axis {a}: {} vs {want}, {z}σ",
                e.value
            );
        }
        for b in (0..3).filter(|b| *b != a) {
            let got = d.k_dst[a].value * d.m_mag_s_am2[b].value;
            let want = truth.k_dst[a] * truth.m_mag_s_am2[b];
            println!(
                "K_{a} m_{b}: {got:.4e} vs {want:.4e} ({:+.2} %)",
                100.0 * (got / want - 1.0)
            );
            assert!(
                rel_close(got, want, 0.05, 0.0),
                "K_{a} m_{b}: {got} vs {want}"
            );
        }
    }
    let det = r.detumble.as_ref().expect("the detumble ran");
    println!(
        "k_det: {:.5e} vs {:.5e} ({:+.2} %)",
        det.k_det.value,
        truth.k_det,
        100.0 * (det.k_det.value / truth.k_det - 1.0)
    );
    assert!(rel_close(det.k_det.value, truth.k_det, 0.05, 0.0));
    // Eq. 12 per 100 s subset of the identified model, X/Y, of the order of the paper's
    // 7e-3 rad/s (within a factor 1.5; seed 7: 7.1-7.4e-3).
    for (what, set) in [
        ("identification", &tf.sets.identification),
        ("validation", &tf.sets.validation),
    ] {
        let m = identify::metric::mean(set);
        println!(
            "steps 1-2 {what}: mean eq. 12 X/Y/Z {:.3e} {:.3e} {:.3e}",
            m[0], m[1], m[2]
        );
        for (a, v) in m.iter().enumerate().take(2) {
            assert!(
                (7e-3 / 1.5..=7e-3 * 1.5).contains(v),
                "steps 1-2 {what} axis {a}: eq. 12 mean {v}"
            );
        }
    }
}
