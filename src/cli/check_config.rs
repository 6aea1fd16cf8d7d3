//! `adcs-hil check-config FILE`

use adcs_hil::record::Escaped;
use anyhow::Result;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  adcs-hil check-config hil-config/picsat.toml\n  adcs-hil check-config builtin:oils-udp      # a config compiled into the binary\n\nEvery key: docs/config.md."
)]
pub struct Args {
    /// Scenario TOML file, or `builtin:NAME` (picsat, oils-udp, bench-uart, bench-can, ci-vcan).
    pub file: PathBuf,
}

pub fn run(a: Args) -> Result<()> {
    let loaded = adcs_hil::config::load(&a.file)?;
    let c = &loaded.config;
    // "ok" means `simulate` starts: build everything it builds (domains, files, plant,
    // environment, devices), without stepping.
    let built = adcs_hil::scenario::build_for_run(&loaded, c.scenario.duration_s)?;
    let warnings = built.warnings.clone();
    adcs_hil::simulation::Simulation::from_parts(c, built.spacecraft, built.plant, None)?;
    // User strings are printed escaped: a name holding a newline cannot fake a line.
    println!("{}: ok", Escaped(&loaded.file));
    for b in loaded.bases() {
        println!("  base         {}", Escaped(b));
    }
    if let Some(n) = loaded.defaults_note() {
        println!("  note         {n}");
    }
    for w in &warnings {
        println!("  warning      {w}");
    }
    println!(
        "  scenario     {} from {} for {} s",
        Escaped(&c.scenario.name),
        Escaped(&c.scenario.epoch_utc),
        c.scenario.duration_s
    );
    let orbit = if let Some(k) = &c.orbit.keplerian {
        format!(
            "keplerian: altitude {} m, e {}, i {}°, RAAN {}°",
            k.altitude_m, k.eccentricity, k.inclination_deg, k.raan_deg
        )
    } else if c.orbit.state.is_some() {
        "state vector (GCRF)".to_string()
    } else {
        "TLE".to_string()
    };
    println!("  orbit        {orbit}");
    let f = &c.forces;
    println!(
        "  forces       gravity {:?} {}x{}, sun {}, moon {}, drag {}, srp {}",
        f.gravity, f.gravity_degree, f.gravity_order, f.sun, f.moon, f.drag, f.srp
    );
    println!(
        "  integration  orbit {} s (DOP853), attitude {} s (RK4)",
        c.integration.orbit_step_s, c.integration.attitude_step_s
    );
    println!(
        "  spacecraft   {} kg, {} wheels, {} magnetorquers, tip-off {} deg/s",
        c.spacecraft.mass_kg,
        c.devices.wheels().len(),
        c.devices.magnetorquers().len(),
        c.attitude.tipoff_rate_degps
    );
    println!(
        "  devices      2 gyros, magnetometer, star tracker; {} scheduled faults",
        c.devices.faults.len()
    );
    let a = &c.atmosphere;
    let sw = &a.space_weather;
    println!(
        "  atmosphere   {:?}, local time {:?}, day/seconds in {:?}, space weather {:?} (F10.7 {} / {} sfu, Ap {})",
        a.model, a.local_solar_time, a.time_scale, sw.source, sw.f107_sfu, sw.f107a_sfu, sw.ap_daily
    );
    let d = &c.disturbances;
    println!(
        "  torques      drag {}, srp {}, gravity gradient {}, residual dipole {} ({:?} A·m²), K_dst {:?}; IGRF degree {}",
        d.drag,
        d.srp,
        d.gravity_gradient,
        d.residual_dipole,
        d.m_mag_s_am2,
        d.k_dst,
        c.environment.magnetic.degree
    );
    println!(
        "  surfaces     {} panels, orbit surface forces {:?}, eclipse {:?}",
        c.surfaces.panels.len(),
        c.surface_forces.geometry,
        c.environment.eclipse.earth_shape
    );
    Ok(())
}
