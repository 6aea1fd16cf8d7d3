//! The full orbit force model against Orekit 13.1.9 run (d) (oracle README §4): EGM2008 70×70 +
//! Sun/Moon (DE-440) + NRLMSISE-00 drag (gtd7d; constant F10.7 = F10.7a = 70, Ap = 4; geodetic
//! WGS84 inputs in ITRF, UT1 day/seconds, apparent local solar time; co-rotating atmosphere) +
//! cannonball SRP (Cd 2.2, Cr 1.5, A 0.03 m², m 3.5 kg; conical shadow of the WGS84 ellipsoid).
//! Target: ≤ 50 m after one day. A second test switches our model terms one at a time to see
//! which difference dominates what remains, and checks our local-solar-time sensitivity against
//! the one Orekit itself measured (4.67 m, oracle README §4 "Convention sensitivities").

mod common;
use adcs_hil::config::{Config, StateVectorConfig};
use adcs_hil::dynamics::forces::SurfaceForceGeometry;
use adcs_hil::dynamics::orbit::{OrbitPropagator, OrbitState};
use adcs_hil::dynamics::spacecraft::Spacecraft;
use adcs_hil::env::atmosphere::{LocalSolarTimeMode, MsisTimeScale};
use adcs_hil::env::eclipse::EarthShape;
use adcs_hil::env::space_weather::SpaceWeatherSource;
use adcs_hil::scenario;
use common::check::{max_of, zip_exact};
use common::orekit::*;
use nalgebra::Vector3;
use std::path::Path;

/// The Orekit (d) scenario as our config.
fn orekit_d_config() -> Config {
    let mut c = Config::default();
    c.orbit.keplerian = None;
    c.orbit.state = Some(StateVectorConfig {
        r_gcrf_m: orekit_r0().into(),
        v_gcrf_mps: orekit_v0().into(),
    });
    c.spacecraft.mass_kg = 3.5;
    let sf = &mut c.surface_forces;
    sf.geometry = SurfaceForceGeometry::Cannonball;
    sf.cannonball_cd = 2.2;
    sf.cannonball_drag_area_m2 = 0.03;
    sf.cannonball_cr = 1.5;
    sf.cannonball_srp_area_m2 = 0.03;
    let a = &mut c.atmosphere;
    a.local_solar_time = LocalSolarTimeMode::Apparent;
    a.time_scale = MsisTimeScale::Ut1;
    a.space_weather.source = SpaceWeatherSource::Constant;
    a.space_weather.f107_sfu = 70.0;
    a.space_weather.f107a_sfu = 70.0;
    a.space_weather.ap_daily = 4.0;
    a.space_weather.ap_history = None;
    c.environment.eclipse.earth_shape = EarthShape::Wgs84Ellipsoid;
    c.validate().expect("valid config");
    c
}

/// Our states at the reference rows (every 60 s) for a config and an orbit step.
fn run(c: &Config, step_s: f64, reference: &[EphRow]) -> Vec<OrbitState> {
    let epoch = orekit_epoch();
    let earth = scenario::earth_orientation(Some(&c.frames)).unwrap();
    let sc = Spacecraft::from_config(&c.spacecraft, &c.devices).unwrap();
    let atm = scenario::atmosphere(&c.atmosphere, Path::new(".")).unwrap();
    let (accels, env) = scenario::orbit_model(c, Path::new("."), &sc, earth, &atm).unwrap();
    let state = OrbitState {
        r_gcrf_m: orekit_r0(),
        v_gcrf_mps: orekit_v0(),
    };
    let mut p = OrbitPropagator::new(epoch, state, step_s, accels, env, 3.5).unwrap();
    let mut out = Vec::with_capacity(reference.len());
    for row in reference {
        while (p.time_ns() as f64) * 1e-9 < row.t_s - 1e-6 {
            p.try_step().expect("no fault");
        }
        out.push(p.state());
    }
    out
}

/// (radial, in-track, cross-track) of `d` in the frame of the state `(r, v)`.
fn ric(r: &Vector3<f64>, v: &Vector3<f64>, d: &Vector3<f64>) -> Vector3<f64> {
    let rh = r.normalize();
    let ch = r.cross(v).normalize();
    let ih = ch.cross(&rh);
    Vector3::new(d.dot(&rh), d.dot(&ih), d.dot(&ch))
}

fn errors(ours: &[OrbitState], reference: &[EphRow]) -> (Vector3<f64>, f64) {
    let last = reference.last().unwrap();
    let o = ours.last().unwrap();
    let d = o.r_gcrf_m - last.r_gcrf_m;
    let max = max_of(
        "|r - Orekit| (m)",
        zip_exact("states at the reference rows", ours, reference)
            .map(|(o, r)| (o.r_gcrf_m - r.r_gcrf_m).norm()),
    );
    (ric(&last.r_gcrf_m, &last.v_gcrf_mps, &d), max)
}

#[test]
fn full_force_model_one_day_within_50m_of_orekit_d() {
    let reference = read_orekit("orekit/orekit_d_egm2008_70_sun_moon_drag_srp.csv");
    let ours = run(&orekit_d_config(), 10.0, &reference);
    let (e, max) = errors(&ours, &reference);
    println!(
        "Orekit (d) full force, h = 10 s: {:.5} m after 1 day (R {:+.5}, I {:+.5}, C {:+.5} m), max over the day {:.5} m",
        e.norm(),
        e.x,
        e.y,
        e.z,
        max
    );
    assert!(e.norm() <= 50.0 && max <= 50.0, "{e} / {max}");
}

#[test]
fn which_model_difference_dominates_the_residual() {
    let reference = read_orekit("orekit/orekit_d_egm2008_70_sun_moon_drag_srp.csv");
    let ref_c = read_orekit("orekit/orekit_c_egm2008_70_sun_moon.csv");
    let base_cfg = orekit_d_config();
    let base = run(&base_cfg, 10.0, &reference);
    let (e_base, _) = errors(&base, &reference);

    // (c) with the same code: the residual of gravity, third bodies and frames alone.
    let mut c_cfg = base_cfg.clone();
    c_cfg.forces.drag = false;
    c_cfg.forces.srp = false;
    let (e_c, _) = errors(&run(&c_cfg, 10.0, &ref_c), &ref_c);
    let (e_c2, _) = errors(&run(&c_cfg, 2.0, &ref_c), &ref_c);
    // (b): gravity alone; Orekit measured 0.38 mm (max 0.64 mm) for dropping the EOP tidal
    // corrections that we do not apply.
    let ref_b = read_orekit("orekit/orekit_b_egm2008_70.csv");
    let mut b_cfg = c_cfg.clone();
    b_cfg.forces.sun = false;
    b_cfg.forces.moon = false;
    let (e_b, _) = errors(&run(&b_cfg, 10.0, &ref_b), &ref_b);

    let variant = |name: &str, cfg: &Config, step: f64| {
        let s = run(cfg, step, &reference);
        let (e, _) = errors(&s, &reference);
        let last = reference.last().unwrap();
        let shift = ric(
            &last.r_gcrf_m,
            &last.v_gcrf_mps,
            &(s.last().unwrap().r_gcrf_m - base.last().unwrap().r_gcrf_m),
        );
        println!(
            "  {name:<44} vs Orekit {:9.5} m (R {:+9.5} I {:+9.5} C {:+9.5}); shift from ours {:9.5} m (I {:+9.5})",
            e.norm(),
            e.x,
            e.y,
            e.z,
            shift.norm(),
            shift.y
        );
        shift
    };
    println!(
        "Orekit (d), after 1 day: ours (h 10 s, ellipsoid, apparent LST, UT1) {:.5} m (R {:+.5} I {:+.5} C {:+.5})",
        e_base.norm(),
        e_base.x,
        e_base.y,
        e_base.z
    );
    println!(
        "  same code without drag/SRP vs Orekit (c):     {:9.5} m (R {:+9.5} I {:+9.5} C {:+9.5})",
        e_c.norm(),
        e_c.x,
        e_c.y,
        e_c.z
    );
    println!(
        "  gravity only vs Orekit (b) (EOP tidal terms): {:9.5} m (R {:+9.5} I {:+9.5} C {:+9.5})",
        e_b.norm(),
        e_b.x,
        e_b.y,
        e_b.z
    );
    println!(
        "  same, orbit step 2 s, vs Orekit (c):           {:9.5} m (R {:+9.5} I {:+9.5} C {:+9.5})",
        e_c2.norm(),
        e_c2.x,
        e_c2.y,
        e_c2.z
    );
    // Eclipse entry/exit: Orekit locates them as events; we sample the shadow function at the
    // integrator stages. A smaller step samples it finer.
    variant("orbit step 5 s", &base_cfg, 5.0);
    variant("orbit step 2 s", &base_cfg, 2.0);
    let mut v = base_cfg.clone();
    v.environment.eclipse.earth_shape = EarthShape::Sphere;
    variant("eclipse: sphere instead of WGS84 ellipsoid", &v, 10.0);
    let mut v = base_cfg.clone();
    v.atmosphere.local_solar_time = LocalSolarTimeMode::Mean;
    let lst = variant("MSIS local time: mean instead of apparent", &v, 10.0);
    let mut v = base_cfg.clone();
    v.atmosphere.time_scale = MsisTimeScale::Utc;
    variant("MSIS day/seconds: UTC instead of UT1", &v, 10.0);
    let mut v = base_cfg.clone();
    v.forces.srp = false;
    variant("no SRP (size of the SRP term)", &v, 10.0);
    let mut v = base_cfg.clone();
    v.forces.drag = false;
    variant("no drag (size of the drag term)", &v, 10.0);

    // Orekit measured 4.67 m (R −0.078, I +4.670, C −0.002) for MEAN instead of APPARENT.
    assert!(
        (lst.norm() - 4.67).abs() < 0.5 && lst.y.abs() > 0.98 * lst.norm(),
        "mean-vs-apparent local time moves us by {lst}, Orekit 4.67 m in-track"
    );
    assert!(e_base.norm() <= 50.0);
}
