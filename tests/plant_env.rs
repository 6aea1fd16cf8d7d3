//! The environment at the spacecraft as the plant samples it (`Plant::ambient`), checked against
//! the library models evaluated directly at the truth state; the disturbance torques change the
//! angular momentum exactly as ∫T dt; and the out-of-range physics (re-entry, high orbits,
//! space weather that does not cover the run, bad IGRF coefficient files) end in a clear error
//! or a documented clamp, never a panic or a NaN in the state.

mod common;
use adcs_hil::config::{self, Config, StateVectorConfig};
use adcs_hil::dynamics::attitude::AttitudeInputs;
use adcs_hil::dynamics::orbit::OrbitFault;
use adcs_hil::env::atmosphere::{gtd7d, AtmospherePoint, Switches};
use adcs_hil::env::eclipse::{sunlit_fraction, Occulter};
use adcs_hil::env::ephemeris::{moon_gcrf_m, sun_gcrf_m};
use adcs_hil::env::magnetic::{decimal_year, Igrf};
use adcs_hil::env::space_weather::SpaceWeatherSource;
use adcs_hil::frames::geodetic_from_itrf;
use adcs_hil::scenario::{self, ScenarioError};
use common::check::Worst;
use common::data::{data_path, repo_path};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-plant-env-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn sample_matches_the_models_evaluated_at_the_truth_state() {
    let c = Config::default();
    let (sc, mut plant) = scenario::build_plant(&c, Path::new(".")).unwrap();
    let earth = scenario::earth_orientation(None).unwrap();
    let igrf = Igrf::igrf14();
    let atm = scenario::atmosphere(&c.atmosphere, Path::new(".")).unwrap();
    let inputs = AttitudeInputs::default();
    let mut max_db = Worst::new("|dB| (T)");
    let mut max_drho = Worst::new("drho/rho");
    let mut max_dsun = Worst::new("dsun/sun");
    let mut max_dnu = Worst::new("d sunlit fraction");
    let (mut eclipsed, mut sunlit) = (0, 0);
    for k in 0..60_000 {
        // 6000 s: one orbit, 600 orbit steps and their density knots, eclipse and sunlight
        if k % 250 == 0 {
            let t = plant.truth();
            let e = *plant.ambient().expect("environment attached");
            assert_eq!(e.t_ns, t.t_ns);
            let epoch = plant.epoch();
            // full-series Earth orientation, direct ephemerides: independent of the caches
            let f = earth.frame_direct(epoch);
            let r_itrf = f.r_itrf_gcrf * t.r_gcrf_m;
            let b_gcrf = f
                .r_itrf_gcrf
                .inverse_transform_vector(&igrf.b_itrf_t(decimal_year(epoch), &r_itrf));
            max_db.push((e.b_gcrf_t - b_gcrf).norm());
            assert!((e.b_a_t - t.q_a_i * e.b_gcrf_t).norm() < 1e-15);
            let sun = sun_gcrf_m(epoch);
            max_dsun.push((e.sun_gcrf_m - sun).norm() / sun.norm());
            assert!((e.moon_gcrf_m - moon_gcrf_m(epoch)).norm() < 10.0);
            let s_a = t.q_a_i * (sun - t.r_gcrf_m).normalize();
            assert!((e.sun_a_unit - s_a).norm() < 1e-9);
            let pole = f.r_itrf_gcrf.matrix().row(2).transpose();
            let nu = sunlit_fraction(&t.r_gcrf_m, &sun, &Occulter::wgs84_ellipsoid(pole));
            max_dnu.push((e.sunlit_fraction - nu).abs());
            if e.sunlit_fraction == 0.0 {
                eclipsed += 1;
            } else if e.sunlit_fraction == 1.0 {
                sunlit += 1;
            }
            // density: NRLMSISE-00 evaluated directly here vs the log-linear interpolation
            // between the orbit-step knots
            let g = geodetic_from_itrf(r_itrf);
            let sun_itrf = f.r_itrf_gcrf * sun;
            let p = AtmospherePoint {
                epoch,
                lat_rad: g.lat_rad,
                lon_rad: g.lon_rad,
                h_m: g.h_m,
                lon_sun_rad: sun_itrf.y.atan2(sun_itrf.x),
                ut1_minus_utc_s: earth.eop().at(epoch).dut1_s,
            };
            let rho = atm.density_kgm3(&p).unwrap();
            max_drho.push((e.rho_kgm3 / rho - 1.0).abs());
            assert!((e.h_m - g.h_m).abs() < 1e-3);
            // co-rotating relative velocity
            let v_rel = t.v_gcrf_mps - f.omega_gcrf_radps().cross(&t.r_gcrf_m);
            assert!((e.v_rel_gcrf_mps - v_rel).norm() < 1e-6);
            assert!((e.v_rel_a_mps - t.q_a_i * e.v_rel_gcrf_mps).norm() < 1e-9);
            // the torque terms: the model at this attitude
            let q_s_i = sc.q_a_s.inverse() * t.q_a_i;
            let tq = plant.ambient_model().unwrap().disturbances().torques(
                &adcs_hil::dynamics::disturbances::TorqueInputs {
                    rho_kgm3: e.rho_kgm3,
                    v_rel_s_mps: q_s_i * e.v_rel_gcrf_mps,
                    sun_s_m: q_s_i * (e.sun_gcrf_m - t.r_gcrf_m),
                    sunlit_fraction: e.sunlit_fraction,
                    b_s_t: q_s_i * e.b_gcrf_t,
                    r_a_m: t.q_a_i * t.r_gcrf_m,
                },
            );
            assert!((tq.total_a_nm - e.torques.total_a_nm).norm() < 1e-15);
            assert!(e.torques.residual_dipole_s_nm.norm() > 0.0);
        }
        plant.step(&inputs);
    }
    assert!(eclipsed > 10 && sunlit > 10);
    let (max_db, max_drho, max_dsun, max_dnu) = (
        max_db.finite_max(),
        max_drho.finite_max(),
        max_dsun.finite_max(),
        max_dnu.finite_max(),
    );
    println!(
        "plant env sample vs direct models over one orbit: |ΔB| {max_db:.2e} T, Δρ/ρ {max_drho:.2e}, \
         Δsun/sun {max_dsun:.2e}, Δν {max_dnu:.2e} ({eclipsed} umbra / {sunlit} sunlit samples)"
    );
    // IGRF at the interpolated vs full-series frames: 1e-12 rad × 30 µT
    assert!(max_db < 1e-12, "{max_db}");
    // the 1 h Sun/Moon cache
    assert!(max_dsun < 1e-9, "{max_dsun}");
    assert!(max_dnu < 1e-6, "{max_dnu}");
    // log-linear interpolation over 10 s at 505 km (scale height ~60 km)
    assert!(max_drho < 1e-4, "{max_drho}");
}

#[test]
fn disturbance_torques_change_the_angular_momentum_by_their_integral() {
    // Wheels idle, no torquers: dH_i/dt = q_i_a T_dst,a (eq. 1 / A15 in ECI).
    let c = Config::default();
    let (_, mut plant) = scenario::build_plant(&c, Path::new(".")).unwrap();
    let body = plant.body().clone();
    let dt = plant.attitude_step_ns() as f64 * 1e-9;
    let h0 = body.angular_momentum_i_nms(plant.attitude());
    let mut integral = Vector3::zeros();
    let inputs = AttitudeInputs::default();
    let torque_i = |p: &adcs_hil::dynamics::plant::Plant<_>| {
        p.attitude()
            .q_a_i
            .inverse_transform_vector(&p.ambient().unwrap().torques.total_a_nm)
    };
    let mut t_prev = torque_i(&plant);
    for _ in 0..20_000 {
        plant.step(&inputs);
        let t_now = torque_i(&plant);
        integral += (t_prev + t_now) * (0.5 * dt);
        t_prev = t_now;
    }
    let dh = body.angular_momentum_i_nms(plant.attitude()) - h0;
    let rel = (dh - integral).norm() / integral.norm();
    println!(
        "2000 s: |ΔH_i| {:.3e} N·m·s, |∫T dt| {:.3e}, relative difference {rel:.2e}",
        dh.norm(),
        integral.norm()
    );
    assert!(
        integral.norm() > 1e-4 * h0.norm(),
        "torques too small to test"
    );
    assert!(rel < 1e-3, "{rel}");
}

#[test]
fn switching_every_torque_off_gives_torque_free_motion() {
    let mut c = Config::default();
    c.disturbances.drag = false;
    c.disturbances.srp = false;
    c.disturbances.gravity_gradient = false;
    c.disturbances.residual_dipole = false;
    let (_, mut plant) = scenario::build_plant(&c, Path::new(".")).unwrap();
    let body = plant.body().clone();
    let h0 = body.angular_momentum_i_nms(plant.attitude());
    for _ in 0..5000 {
        plant.step(&AttitudeInputs::default());
    }
    let h1 = body.angular_momentum_i_nms(plant.attitude());
    assert!((h1 - h0).norm() / h0.norm() < 1e-9);
    // the sample is still there (devices need B) with zero torques
    let e = plant.ambient().unwrap();
    assert!(e.b_a_t.norm() > 1e-5);
    assert_eq!(e.torques.total_a_nm, Vector3::zeros());
}

/// A config whose initial state is a circular orbit at `alt_m` above the equator.
fn circular(alt_m: f64) -> Config {
    let mut c = Config::default();
    c.orbit.keplerian = None;
    let r = 6_378_137.0 + alt_m;
    let v = (3.986004415e14 / r).sqrt();
    c.orbit.state = Some(StateVectorConfig {
        r_gcrf_m: [r, 0.0, 0.0],
        v_gcrf_mps: [0.0, v * 0.6, v * 0.8],
    });
    c
}

#[test]
fn reentry_stops_the_plant_with_a_clear_fault_and_a_finite_state() {
    // 60 km: the drag decelerates the spacecraft into the ground within minutes.
    let c = circular(60e3);
    let (_, mut plant) = scenario::build_plant(&c, Path::new(".")).unwrap();
    let mut steps = 0;
    while plant.fault().is_none() && steps < 200_000 {
        plant.step(&AttitudeInputs::default());
        steps += 1;
    }
    let f = plant.fault().cloned().expect("re-entry detected");
    println!("60 km: {f} (after {steps} attitude steps)");
    assert!(
        matches!(f, OrbitFault::Reentry { .. } | OrbitFault::NonFinite { .. }),
        "{f:?}"
    );
    assert!(f.to_string().contains("re-entered") || f.to_string().contains("non-finite"));
    let t = plant.truth();
    let finite = t
        .r_gcrf_m
        .iter()
        .chain(t.v_gcrf_mps.iter())
        .chain(t.omega_a_radps.iter())
        .chain(t.q_a_i.coords.iter())
        .all(|x| x.is_finite());
    assert!(finite, "{t:?}");
    // a faulted plant no longer moves
    let t0 = plant.time_ns();
    plant.step(&AttitudeInputs::default());
    assert_eq!(plant.time_ns(), t0);
    assert!(plant.ambient().unwrap().rho_kgm3.is_finite());
}

#[test]
fn above_1000_km_the_density_is_continued_exponentially() {
    let c = circular(1500e3);
    let (_, mut plant) = scenario::build_plant(&c, Path::new(".")).unwrap();
    for _ in 0..2000 {
        plant.step(&AttitudeInputs::default());
    }
    assert!(plant.fault().is_none());
    let e = *plant.ambient().unwrap();
    assert!(e.h_m > 1.0e6);
    // the continuation: ρ(1000 km, same place) · exp(−(h − 1000 km)/268 km)
    let atm = scenario::atmosphere(&c.atmosphere, Path::new(".")).unwrap();
    let p = AtmospherePoint {
        epoch: plant.epoch(),
        lat_rad: e.lat_rad,
        lon_rad: e.lon_rad,
        h_m: e.h_m,
        lon_sun_rad: 0.0,
        ut1_minus_utc_s: 0.0,
    };
    let ext = atm.density_extended_kgm3(&p).unwrap();
    assert!(ext > 0.0 && ext < 1e-15, "{ext}");
    assert!(e.rho_kgm3 > 0.0 && e.rho_kgm3 < 1e-15, "{}", e.rho_kgm3);
    // the library model itself refuses the altitude
    assert!(atm.density_kgm3(&p).is_err());
    // continuity at 1000 km
    let at = |h: f64| {
        atm.density_extended_kgm3(&AtmospherePoint { h_m: h, ..p })
            .unwrap()
    };
    assert!((at(1000.0e3 + 1.0) / at(1000.0e3) - 1.0).abs() < 1e-5);
    // and below the ground the 0 km density (the plant stops on its altitude check)
    assert_eq!(at(-5e3), at(0.0));
    let direct0 = gtd7d(
        &atm.msis_input(&AtmospherePoint { h_m: 0.0, ..p }).unwrap(),
        &Switches::all_on(),
    )
    .unwrap()
    .rho_kgm3;
    assert_eq!(at(0.0), direct0);
}

/// Writes `text` as `name` in a fresh directory with a picsat.toml that points at it.
fn scenario_with_file(dir: &str, name: &str, text: &str, toml_tail: &str) -> config::LoadedConfig {
    let d = tmp_dir(dir);
    std::fs::write(d.join(name), text).unwrap();
    let base = std::fs::read_to_string(repo_path("hil-config/picsat.toml")).unwrap();
    let cfg = d.join("scenario.toml");
    std::fs::write(&cfg, format!("{base}\n{toml_tail}")).unwrap();
    config::load(&cfg).unwrap()
}

fn build_err(l: &config::LoadedConfig, duration_s: f64) -> ScenarioError {
    match scenario::build_loaded(l, duration_s) {
        Ok(_) => panic!("the scenario built"),
        Err(e) => e,
    }
}

fn located(e: ScenarioError) -> config::ConfigIssue {
    match e {
        ScenarioError::Located(i) => i,
        e => panic!("not located: {e}"),
    }
}

#[test]
fn space_weather_that_does_not_cover_the_run_is_refused_at_build_time() {
    let sw = std::fs::read_to_string(data_path("space_weather/SW-All_2017-2019.csv")).unwrap();
    let with_file = |text: &str, dir: &str| {
        let tail = "";
        let mut l = scenario_with_file(dir, "sw.csv", text, tail);
        let s = &mut l.config.atmosphere.space_weather;
        s.source = SpaceWeatherSource::CelestrakCsv;
        s.file = Some("sw.csv".into());
        l
    };
    // the whole file: fine for one orbit from 2018-01-22
    let l = with_file(&sw, "sw-ok");
    let (_, mut plant) = scenario::build_loaded(&l, 5683.0).unwrap();
    plant.step(&AttitudeInputs::default());
    // a gap: 2018-01-21 removed (needed for the ap history and F10.7 of the previous day)
    let gap: String = sw
        .lines()
        .filter(|l| !l.starts_with("2018-01-21"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = build_err(&with_file(&gap, "sw-gap"), 5683.0);
    let msg = e.to_string();
    println!("{msg}");
    assert!(msg.contains("2018-01-21") && msg.contains("atmosphere.space_weather.file"));
    // ending before the run does: 2018-01-23 is needed for a 2-day run
    let short: String = sw
        .lines()
        .take_while(|l| !l.starts_with("2018-01-23"))
        .map(|l| format!("{l}\n"))
        .collect();
    let l = with_file(&short, "sw-short");
    assert!(scenario::build_loaded(&l, 3600.0).is_ok());
    let e = build_err(&l, 2.0 * 86400.0);
    let msg = e.to_string();
    println!("{msg}");
    assert!(
        msg.contains("2018-01-23") && msg.contains("does not cover"),
        "{msg}"
    );
}

#[test]
fn bad_igrf_coefficient_files_are_refused_naming_the_key_and_line() {
    let shc = adcs_hil::env::magnetic::IGRF14_SHC;
    // truncated: the last 20 coefficient lines missing
    let lines: Vec<&str> = shc.lines().collect();
    let truncated = lines[..lines.len() - 20].join("\n");
    let tail = "";
    let mut l = scenario_with_file("shc-trunc", "igrf.shc", &truncated, tail);
    l.config.environment.magnetic.coefficients_file = Some("igrf.shc".into());
    let issue = located(build_err(&l, 60.0));
    println!("{issue}");
    assert_eq!(issue.key, "environment.magnetic.coefficients_file");
    assert!(issue.message.contains("truncated"), "{issue}");
    // a degree-10 file, with the config asking for 13: the key is `degree`, on its line
    let deg10 = degree_10_file(shc);
    let text = std::fs::read_to_string(repo_path("hil-config/picsat.toml"))
        .unwrap()
        .replacen(
            "# coefficients_file = \"my-model.shc\"",
            "coefficients_file = \"deg10.shc\"",
            1,
        );
    let d = tmp_dir("shc-deg");
    std::fs::write(d.join("deg10.shc"), deg10).unwrap();
    std::fs::write(d.join("scenario.toml"), &text).unwrap();
    let l = config::load(&d.join("scenario.toml")).unwrap();
    let issue = located(build_err(&l, 60.0));
    println!("{issue}");
    assert_eq!(issue.key, "environment.magnetic.degree");
    let line = text
        .lines()
        .position(|l| l.starts_with("degree = 13"))
        .unwrap()
        + 1;
    assert_eq!(issue.line, line);
    assert!(issue.message.contains("1..=10"), "{issue}");
    // and with degree = 10 the same file builds
    let mut l = l;
    l.config.environment.magnetic.degree = 10;
    assert!(scenario::build_loaded(&l, 60.0).is_ok());
}

/// The IGRF-14 file cut to degree 10 (header N_max = 10, coefficient lines n ≤ 10 only).
fn degree_10_file(shc: &str) -> String {
    let mut out = String::new();
    let mut header_done = false;
    let mut epochs_done = false;
    for l in shc.lines() {
        if l.starts_with('#') {
            out += l;
            out += "\n";
            continue;
        }
        let f: Vec<&str> = l.split_whitespace().collect();
        if !header_done {
            // N_min N_max N_times spline_order N_step [t_start t_end]
            let mut f = f.clone();
            f[1] = "10";
            out += &f.join(" ");
            out += "\n";
            header_done = true;
        } else if !epochs_done {
            out += l;
            out += "\n";
            epochs_done = true;
        } else if f[0].parse::<usize>().unwrap() <= 10 {
            out += l;
            out += "\n";
        }
    }
    out
}
