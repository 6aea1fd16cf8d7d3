//! The disturbance-torque budget of the PicSat scenario over one orbit at 505 km (the paper's
//! Figure 13): the residual dipole dominates and SRP is the smallest, as the paper found; the
//! worst-case ‖I⁻¹ T_dst‖ is of the order of the paper's 4.15e-5 s⁻²; the total is the sum of
//! the terms sample by sample; and the CLI prints the numbers of the same library run.

mod common;

use adcs_hil::config::{self, Config};
use adcs_hil::dynamics::attitude::AttitudeInputs;
use adcs_hil::dynamics::torque_budget::{self, TorqueBudget, TERM_NAMES};
use adcs_hil::scenario;
use common::check::amax;
use std::path::Path;
use std::process::Command;

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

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
    check_total_is_the_sum_per_sample(&c, &b);
    // some shadow in a 97° orbit in January (RAAN 100°)
    assert!(b.shadow_fraction > 0.2 && b.shadow_fraction < 0.5);
    // the worst case: within a factor 3 of the paper's datasheet-based 4.15e-5 s⁻²
    let w = b.total.max_accel_radps2;
    assert!(w > 4.15e-5 / 3.0 && w < 4.15e-5 * 3.0, "{w}");
    assert!(b.bound_accel_radps2 >= w);
}

/// Steps a second plant of the same configuration as [`torque_budget::run`] does (actuators
/// idle, one environment sample per attitude step, both ends) and checks at every sample that
/// the total `T_dst` is `K_dst ⊙ Σ T_i`, i.e. the sum of the four gained terms the budget
/// reports, to 1e-12 of Σ ‖K_dst ⊙ T_i‖ (rounding); then that the budget's RMS values are the
/// RMS of exactly these per-sample vectors (relative 1e-12) and its sample count is theirs.
fn check_total_is_the_sum_per_sample(c: &Config, b: &TorqueBudget) {
    let (_, mut plant) = scenario::build_plant(c, Path::new(".")).unwrap();
    let k = plant.ambient_model().unwrap().disturbances().k_dst();
    let (mut sum2, mut n) = ([0.0f64; 5], 0u64);
    let mut check = |e: &adcs_hil::dynamics::ambient::AmbientSample| {
        let t = &e.torques;
        let terms = [
            k.component_mul(&t.residual_dipole_s_nm),
            k.component_mul(&t.gravity_gradient_s_nm),
            k.component_mul(&t.drag_s_nm),
            k.component_mul(&t.srp_s_nm),
        ];
        let sum = terms.iter().sum::<nalgebra::Vector3<f64>>();
        let scale: f64 = terms.iter().map(|v| v.norm()).sum();
        let d = amax("total - sum of terms (N m)", &(t.total_s_nm - sum));
        assert!(
            d <= 1e-12 * scale,
            "t = {} ns: total {:?} vs Σ terms {sum:?} (diff {d})",
            e.t_ns,
            t.total_s_nm
        );
        for (s2, v) in sum2.iter_mut().zip(terms.iter().chain([&t.total_s_nm])) {
            *s2 += v.norm_squared();
        }
        n += 1;
    };
    check(plant.ambient().unwrap());
    let dt_ns = plant.attitude_step_ns();
    let steps = ((c.scenario.duration_s * 1e9).round() as i64 + dt_ns - 1) / dt_ns;
    for _ in 0..steps {
        plant.step(&AttitudeInputs::default());
        assert!(plant.fault().is_none());
        check(plant.ambient().unwrap());
    }
    assert_eq!(n, b.samples);
    let rms = |s2: f64| (s2 / n as f64).sqrt();
    let stats = b.terms.iter().chain([&b.total]);
    for (i, (s2, t)) in sum2.iter().zip(stats).enumerate() {
        assert!(
            (rms(*s2) / t.rms_nm - 1.0).abs() < 1e-12,
            "term {i}: RMS {} per sample vs {} in the budget",
            rms(*s2),
            t.rms_nm
        );
    }
}

/// The numbers after `label` on the output line that starts with it (the budget table:
/// RMS, max, RMS x/y/z in S, max ‖I⁻¹T‖).
fn table_row(out: &str, label: &str) -> Vec<f64> {
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with(label))
        .unwrap_or_else(|| panic!("no row {label:?} in\n{out}"));
    line.trim_start()[label.len()..]
        .split_whitespace()
        .map(|x| {
            x.parse()
                .unwrap_or_else(|e| panic!("{x:?} in {line:?}: {e}"))
        })
        .collect()
}

/// The first number after `marker` in `out`.
fn number_after(out: &str, marker: &str) -> f64 {
    let i = out
        .find(marker)
        .unwrap_or_else(|| panic!("no {marker:?} in\n{out}"))
        + marker.len();
    let x = out[i..].split_whitespace().next().unwrap();
    x.parse()
        .unwrap_or_else(|e| panic!("{x:?} after {marker:?}: {e}"))
}

fn assert_printed(printed: f64, want: f64, what: &str) {
    // printed with 3 decimals in the mantissa: relative rounding ≤ 5e-4 (a zero prints as
    // 0.000e0: the first 300 s are in shadow, no SRP)
    assert!(
        if want == 0.0 {
            printed == 0.0
        } else {
            (printed / want - 1.0).abs() < 1e-3
        },
        "{what}: printed {printed:e}, library {want:e}"
    );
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
    // The printed numbers are those of the library run of the same file and duration.
    let loaded = config::load(Path::new(PICSAT)).unwrap();
    let (_, mut plant) = scenario::build_loaded(&loaded, 300.0).unwrap();
    let b = torque_budget::run(&mut plant, 300.0).unwrap().unwrap();
    let rows = TERM_NAMES
        .into_iter()
        .zip(&b.terms)
        .chain([("total T_dst", &b.total)]);
    for (name, t) in rows {
        let row = table_row(&out, name);
        assert_eq!(row.len(), 6, "{name}: {row:?}");
        assert_printed(row[0], t.rms_nm, &format!("{name} RMS"));
        assert_printed(row[1], t.max_nm, &format!("{name} max"));
        assert_printed(row[5], t.max_accel_radps2, &format!("{name} max |I⁻¹T|"));
    }
    assert_printed(
        number_after(&out, "worst-case ‖I⁻¹ T_dst‖:"),
        b.total.max_accel_radps2,
        "worst case (instantaneous)",
    );
    assert_printed(
        number_after(&out, "(largest instantaneous),"),
        b.bound_accel_radps2,
        "worst case (bound)",
    );
}
