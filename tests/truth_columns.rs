//! `truth.csv`'s structural-frame columns, from both writers (`simulate` and the daemon's
//! recorder): `qs0…qs3` is `q_s_i = q_a_s⁻¹ ⊗ q_a_i` (unit, scalar first) and
//! `bore_x,bore_y,bore_z` is `[payload] boresight_s` carried into GCRF by the recorded `q_a_i`
//! and the spacecraft's `q_a_s` (a unit vector), so the pointing error can be computed from the
//! truth alone.

mod common;
use adcs_hil::config;
use adcs_hil::dynamics::spacecraft::Spacecraft;
use adcs_hil::record::TRUTH_HEADER;
use common::check::Worst;
use common::csv::Table;
use common::exe::{run, stderr};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use std::path::{Path, PathBuf};

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");
/// A boresight off every axis (unit norm exactly: 0.48² + 0.6² + 0.64² = 1).
const BORESIGHT_S: [f64; 3] = [0.48, -0.6, 0.64];

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-truth-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Checks every row of `dir/truth.csv`; returns the number of rows.
fn check_truth(dir: &Path, q_a_s: &UnitQuaternion<f64>) -> usize {
    let text = std::fs::read_to_string(dir.join("truth.csv")).unwrap();
    assert_eq!(text.lines().next(), Some(TRUTH_HEADER));
    let t = Table::read_path_unchecked(&dir.join("truth.csv"));
    assert!(t.len() > 10, "{} rows", t.len());
    let b_s = Vector3::from(BORESIGHT_S);
    // the rotation matrices, a second route to the same vector
    let r_a_s = q_a_s.to_rotation_matrix().into_inner();
    const NAMES: [&str; 5] = [
        "| |q_s_i| - 1 |",
        "| |bore| - 1 |",
        "q_s_i vs q_a_s^-1 q_a_i",
        "bore vs R_a_i^T R_a_s boresight_s",
        "q_s_i * bore vs boresight_s",
    ];
    let [mut q_norm, mut bore_norm, mut qs_err, mut bore_err, mut back_err] = NAMES.map(Worst::new);
    for r in t.rows() {
        let q = |p: &str| {
            Quaternion::new(
                r.get(&format!("{p}0")),
                r.get(&format!("{p}1")),
                r.get(&format!("{p}2")),
                r.get(&format!("{p}3")),
            )
        };
        let (q_a_i, qs) = (q("q"), q("qs"));
        let bore = Vector3::new(r.get("bore_x"), r.get("bore_y"), r.get("bore_z"));
        q_norm.push((qs.norm() - 1.0).abs());
        bore_norm.push((bore.norm() - 1.0).abs());
        // q_s_i = q_a_s⁻¹ ⊗ q_a_i, as written (the same sign)
        let want = q_a_s.inverse().into_inner() * q_a_i;
        qs_err.push((qs - want).norm());
        // v_i = R_a_iᵀ (R_a_s b_s)
        let r_a_i = UnitQuaternion::from_quaternion(q_a_i)
            .to_rotation_matrix()
            .into_inner();
        let want: Vector3<f64> = r_a_i.transpose() * (r_a_s * b_s);
        bore_err.push((bore - want).norm());
        let q_s_i = UnitQuaternion::from_quaternion(qs);
        back_err.push((q_s_i * bore - b_s).norm());
    }
    for (name, w) in NAMES
        .iter()
        .zip([&q_norm, &bore_norm, &qs_err, &bore_err, &back_err])
    {
        println!(
            "{}: {name}: max {:e} over {} rows",
            dir.display(),
            w.finite_max(),
            w.count()
        );
        assert!(w.finite_max() < 1e-14, "{name}: {w:?}");
    }
    t.len()
}

#[test]
fn simulate_and_daemon_record_the_body_attitude_and_boresight() {
    let dir = scratch("both");
    let cfg = dir.join("config.toml");
    std::fs::write(
        &cfg,
        format!("base = {PICSAT:?}\n[payload]\nboresight_s = {BORESIGHT_S:?}\n"),
    )
    .unwrap();
    let c = config::load(&cfg).unwrap().config;
    assert_eq!(c.payload.boresight_s, BORESIGHT_S);
    let q_a_s = Spacecraft::from_config(&c.spacecraft, &c.devices)
        .unwrap()
        .q_a_s;
    // PicSat's A is not S (Z_S is its smallest moment, and the products of inertia tilt it), so
    // a mix-up of the frames shows: q_a_s diagonalises the inertia and is far from identity
    let i_a: Matrix3<f64> = {
        let r = q_a_s.to_rotation_matrix().into_inner();
        r * c.spacecraft.inertia_s() * r.transpose()
    };
    let off = (i_a - Matrix3::from_diagonal(&i_a.diagonal())).norm();
    assert!(off < 1e-12 * i_a.norm(), "{i_a}");
    assert!(q_a_s.angle() > 1.0, "{}", q_a_s.angle());

    let sim_out = dir.join("simulate");
    let o = run(&[
        "simulate",
        cfg.to_str().unwrap(),
        "--out",
        sim_out.to_str().unwrap(),
        "--duration",
        "30",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(check_truth(&sim_out, &q_a_s), 31);

    let run_out = dir.join("daemon");
    let o = run(&[
        "run",
        cfg.to_str().unwrap(),
        "--out",
        run_out.to_str().unwrap(),
        "--clock",
        "fast",
        "--duration",
        "30",
        "--unit-udp",
        "127.0.0.1:0",
        "--control-udp",
        "127.0.0.1:0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(check_truth(&run_out, &q_a_s) >= 30);
}
