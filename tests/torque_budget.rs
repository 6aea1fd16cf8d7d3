//! The disturbance-torque budget of the PicSat scenario over one orbit at 505 km (the paper's
//! Figure 13): the residual dipole dominates and SRP is the smallest, as the paper found; the
//! worst-case ‖I⁻¹ T_dst‖ is of the order of the paper's 4.15e-5 s⁻²; and the CLI prints it.

use adcs_hil::config::Config;
use adcs_hil::dynamics::torque_budget::{self, TERM_NAMES};
use adcs_hil::scenario;
use std::path::Path;
use std::process::Command;

#[test]
fn picsat_one_orbit_budget_ranks_the_terms_as_the_paper() {
    let c = Config::default();
    let (_, mut plant) = scenario::build_plant(&c, Path::new(".")).unwrap();
    let b = torque_budget::run(&mut plant, c.scenario.duration_s)
        .expect("environment attached")
        .expect("no fault");
    print!("{b}");
    assert_eq!(b.samples, 56_831); // one orbit at 0.1 s, both ends
    assert!((b.min_altitude_m - 505e3).abs() < 25e3 && (b.max_altitude_m - 505e3).abs() < 25e3);
    let (hi, lo) = b.largest_and_smallest();
    assert_eq!(TERM_NAMES[hi], "residual dipole (A23)");
    assert_eq!(TERM_NAMES[lo], "solar radiation pressure (A18-A21)");
    // every term is present (the CoM offset gives drag and SRP torques)
    assert!(b
        .terms
        .iter()
        .all(|t| t.rms_nm > 0.0 && t.max_nm >= t.rms_nm));
    // the sum of the terms is the total
    assert!(b.total.rms_nm <= b.terms.iter().map(|t| t.rms_nm).sum::<f64>() * (1.0 + 1e-12));
    // some shadow in a 97° orbit in January (RAAN 100°)
    assert!(b.shadow_fraction > 0.2 && b.shadow_fraction < 0.5);
    // the worst case: within a factor 3 of the paper's datasheet-based 4.15e-5 s⁻²
    let w = b.total.max_accel_s2;
    assert!(w > 4.15e-5 / 3.0 && w < 4.15e-5 * 3.0, "{w}");
    assert!(b.bound_accel_s2 >= w);
}

#[test]
fn simulate_prints_the_budget_table() {
    let o = Command::new(env!("CARGO_BIN_EXE_adcs-hil"))
        .args([
            "simulate",
            concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml"),
            "--torque-budget",
            "--duration",
            "300",
        ])
        .env("RUST_LOG", "warn")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    for t in TERM_NAMES {
        assert!(out.contains(t), "{out}");
    }
    assert!(
        out.contains("total T_dst") && out.contains("4.15e-5"),
        "{out}"
    );
}
