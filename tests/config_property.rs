//! Property test of validation (issue 11): random configs (the PicSat file with 1-3 numeric keys
//! set to arbitrary values: 0, negative, 1e-300, 1e308, NaN, ±inf, huge, tiny, or a plausible
//! rescaling) go through `check-config`'s path (`config::from_str` → `scenario::build_for_run` →
//! `Simulation::from_parts`, in process) and a 10 s `simulate` loop recording its CSVs:
//! * check-config ok ⇒ the simulation starts (its first step runs);
//! * a run that ends without error ⇒ every recorded number is finite and the altitude > 0.
//!
//! A seeded Xoshiro256++ stream (the crate's own RNG dependency) picks the cases: the same 60
//! cases every run; the seed and the case are printed on failure.

use adcs_hil::config::{self, LoadedConfig};
use adcs_hil::record::{Recorder, TruthGeometry};
use adcs_hil::scenario;
use adcs_hil::simulation::Simulation;
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::path::{Path, PathBuf};

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");
const CASES: usize = 60;
const SEED: u64 = 0x11_2026;

/// Numeric keys (dotted paths with indices) the cases perturb.
const KEYS: &[&str] = &[
    "scenario.duration_s",
    "orbit.keplerian.altitude_m",
    "orbit.keplerian.eccentricity",
    "orbit.keplerian.inclination_deg",
    "orbit.keplerian.true_anomaly_deg",
    "integration.orbit_step_s",
    "integration.attitude_step_s",
    "spacecraft.mass_kg",
    "spacecraft.inertia_s_kgm2[0][0]",
    "spacecraft.inertia_s_kgm2[2][2]",
    "spacecraft.inertia_s_kgm2[0][1]",
    "spacecraft.com_s_m[2]",
    "attitude.tipoff_rate_degps",
    "attitude.q_a_i[0]",
    "attitude.wheel_momentum_nms[1]",
    "output.truth_step_s",
    "output.devices_step_s",
    "atmosphere.space_weather.f107_sfu",
    "atmosphere.space_weather.ap_daily",
    "environment.solar_pressure.p_ref_npm2",
    "environment.solar_pressure.reference_distance_m",
    "environment.magnetic.degree",
    "disturbances.m_mag_s_am2[2]",
    "disturbances.k_dst[0]",
    "surface_forces.cannonball_cd",
    "surfaces.panels[0].area_m2",
    "surfaces.panels[1].cd",
    "devices.max_extra_latency_s",
    "devices.gyro1.angle_white_noise_rad[0]",
    "devices.gyro1.arw_rad_per_sqrt_s[2]",
    "devices.gyro1.initial_bias_radps[0]",
    "devices.gyro1.range_radps",
    "devices.gyro2.bias_correlation_time_s",
    "devices.gyro2.sample_period_s",
    "devices.magnetometer.noise_sigma_t[1]",
    "devices.magnetometer.range_t",
    "devices.magnetometer.bias_t[0]",
    "devices.star_tracker.cross_boresight_sigma_rad",
    "devices.star_tracker.max_rate_radps",
    "devices.mtq_x.max_dipole_am2",
    "devices.mtq_z.time_constant_s",
    "devices.rw_x.max_torque_nm",
    "devices.rw_y.rotor_inertia_kgm2",
    "devices.rw_z.speed_loop_kp_per_s",
    "unit.detumble.bdot_gain_am2s_per_t[0]",
    "unit.detumble.control_period_s",
    "payload.boresight_s[1]",
];

struct Rng(Xoshiro256PlusPlus);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        (self.0.next_u64() % n as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// An arbitrary value for a key whose current value is `x`.
    fn value(&mut self, x: f64) -> f64 {
        const EXTREMES: [f64; 14] = [
            0.0,
            -1.0,
            1e-300,
            -1e-300,
            1e308,
            -1e308,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e-9,
            1e9,
            f64::MIN_POSITIVE,
            f64::MAX,
            -0.0,
        ];
        match self.below(4) {
            0 => EXTREMES[self.below(EXTREMES.len())],
            // huge or tiny, either sign
            1 => {
                let s = if self.below(2) == 0 { 1.0 } else { -1.0 };
                s * 10f64.powf(self.unit() * 80.0 - 40.0)
            }
            // a plausible rescaling of the value (often valid: the run must then be sane)
            _ => {
                let base = if x == 0.0 { 1e-3 } else { x };
                base * 10f64.powf(self.unit() * 0.6 - 0.3)
            }
        }
    }
}

/// The value at a dotted path with `[i]` indices.
fn slot<'a>(t: &'a mut toml::Value, path: &str) -> Option<&'a mut toml::Value> {
    let mut v = t;
    for part in path.split('.') {
        let (name, idx) = match part.find('[') {
            Some(p) => (&part[..p], &part[p..]),
            None => (part, ""),
        };
        v = v.get_mut(name)?;
        for i in idx.split(['[', ']']).filter(|s| !s.is_empty()) {
            v = v.get_mut(i.parse::<usize>().ok()?)?;
        }
    }
    Some(v)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-prop-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every number in every CSV of `dir` is finite; returns the rows of truth.csv.
fn check_csvs(dir: &Path) -> Vec<Vec<f64>> {
    let mut truth = Vec::new();
    for name in ["truth.csv", "devices.csv", "fault_events.csv"] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        for (n, l) in lines.enumerate() {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), header.len(), "{name}:{}: whole rows", n + 2);
            for (h, x) in header.iter().zip(&f) {
                if let Ok(v) = x.parse::<f64>() {
                    assert!(v.is_finite(), "{name}:{}: {h} = {x}", n + 2);
                }
            }
            if name == "truth.csv" {
                truth.push(f.iter().map(|x| x.parse::<f64>().unwrap()).collect());
            }
        }
    }
    truth
}

#[test]
fn random_configs_check_config_ok_means_simulate_runs_sanely() {
    let base: toml::Value = toml::from_str(&std::fs::read_to_string(PICSAT).unwrap()).unwrap();
    let mut rng = Rng(Xoshiro256PlusPlus::seed_from_u64(SEED));
    let (mut ok, mut refused, mut ran, mut ended) = (0, 0, 0, 0);
    let dir = tmp("cases");
    for case in 0..CASES {
        let mut v = base.clone();
        let mut changes = Vec::new();
        for _ in 0..1 + rng.below(3) {
            let key = KEYS[rng.below(KEYS.len())];
            let s = slot(&mut v, key).unwrap_or_else(|| panic!("no key {key}"));
            let x = match s {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                _ => panic!("{key} is not a number"),
            };
            let nx = rng.value(x);
            *s = match s {
                // integers stay integers where TOML needs it (e.g. the IGRF degree)
                toml::Value::Integer(_) if nx.is_finite() && nx.abs() < 9e18 => {
                    toml::Value::Integer(nx.round() as i64)
                }
                toml::Value::Integer(_) => {
                    toml::Value::Integer(if nx > 0.0 { i64::MAX } else { -1 })
                }
                _ => toml::Value::Float(nx),
            };
            changes.push(format!("{key} = {nx:e}"));
        }
        let text = toml::to_string(&v).unwrap();
        let file = dir.join(format!("case{case}.toml"));
        std::fs::write(&file, &text).unwrap();
        let what = format!("seed {SEED:#x} case {case}: {}", changes.join(", "));
        // check-config's path
        let loaded = match config::load(&file) {
            Ok(l) => l,
            Err(e) => {
                refused += 1;
                assert!(!e.to_string().is_empty(), "{what}");
                continue;
            }
        };
        let started = check_config(&loaded);
        let (mut sim, _warnings) = match started {
            Ok(s) => s,
            Err(e) => {
                refused += 1;
                println!("{what}: refused at build: {e}");
                continue;
            }
        };
        ok += 1;
        // simulate: 10 s (or the whole attitude steps of it), recording
        let out = dir.join(format!("out{case}"));
        let mut rec =
            Recorder::create(&out, TruthGeometry::from_config(&loaded.config).unwrap()).unwrap();
        let dt_ns = sim.plant().attitude_step_ns();
        let n = (10_000_000_000 + dt_ns - 1) / dt_ns;
        rec.truth(&sim.truth()).unwrap();
        let mut failed = None;
        for k in 0..n {
            match sim.step() {
                Ok(s) => {
                    let s = *s;
                    rec.fault_edges(&s).unwrap();
                    rec.devices(&s).unwrap();
                    rec.truth(&sim.truth()).unwrap();
                }
                Err(e) => {
                    assert!(
                        k > 0,
                        "{what}: check-config ok but the first step fails: {e}"
                    );
                    failed = Some(e);
                    break;
                }
            }
        }
        rec.finish().unwrap();
        match failed {
            Some(e) => {
                ended += 1;
                println!("{what}: the run ended: {e}");
            }
            None => {
                ran += 1;
                let truth = check_csvs(&out);
                for row in &truth {
                    let r = (row[1] * row[1] + row[2] * row[2] + row[3] * row[3]).sqrt();
                    assert!(r > 6_356_752.0, "{what}: |r| = {r} m: below the ground");
                }
                assert_eq!(sim.non_finite_readings(), 0, "{what}");
            }
        }
    }
    println!(
        "{CASES} random configs: {ok} passed check-config ({ran} ran 10 s cleanly, {ended} ended with an error), {refused} refused"
    );
    assert_eq!(ok + refused, CASES);
    assert!(
        ok >= 5 && refused >= 5,
        "the cases must exercise both sides"
    );
}

/// What `check-config` builds (and `simulate` then runs): `scenario::build_for_run` and the
/// devices.
fn check_config(l: &LoadedConfig) -> Result<(Simulation, Vec<String>), String> {
    let b = scenario::build_for_run(l, 10.0).map_err(|e| e.to_string())?;
    let w = b.warnings.clone();
    let sim = Simulation::from_parts(&l.config, b.spacecraft, b.plant, None)
        .map_err(|e| e.to_string())?;
    Ok((sim, w))
}
