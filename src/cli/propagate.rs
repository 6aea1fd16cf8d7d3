//! `adcs-hil propagate`: orbit propagation without the daemon (mission analysis, validation).
//!
//! ```text
//! adcs-hil propagate --epoch 2018-01-22T00:00:00Z --r-gcrf X,Y,Z --v-gcrf VX,VY,VZ \
//!     --duration 86400 --output-step 60 --forces grav:70x70,sun,moon --out eph.csv
//! ```
//! The source is a state vector (`--r-gcrf/--v-gcrf` with `--epoch`), a TLE (`--tle1/--tle2`,
//! SGP4 → GCRF at `--epoch` or the TLE epoch), or a scenario (`--config`, its orbit, epoch,
//! forces and orbit step). Output: CSV `t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps` in GCRF.
//!
//! The flags are applied onto a [`Config`] (the file's, or the defaults), which is validated
//! once like any scenario (its bounds are `simulate`'s: duration ≤ 10 years, orbit step
//! 1 ms … 60 s, the plausible ranges, the initial orbit's domain) and built by
//! `scenario::build_orbit`, as `simulate` builds its orbit. An error names the flag that set the
//! value (or the file, line and key of the config).
//!
//! `drag` and `srp` act on a cannonball (there is no attitude here): `--mass --area --cd --cr`
//! override the config's `spacecraft.mass_kg` and `[surface_forces]` cannonball values (the
//! PicSat defaults without a config); the NRLMSISE-00 space weather is constant from
//! `--f107 --f107a --ap` (each missing one from the config's constant values), else the
//! config's `[atmosphere]` (constant or a CelesTrak file, checked to cover the span). The
//! eclipse shape and solar pressure come from the config's `[environment]`.
//!
//! ```text
//! adcs-hil propagate --epoch 2018-01-22T00:00:00Z --r-gcrf X,Y,Z --v-gcrf VX,VY,VZ \
//!     --forces grav:70x70,sun,moon,drag,srp --mass 3.5 --area 0.03 --cd 2.2 --cr 1.5 \
//!     --f107 70 --f107a 70 --ap 4 --out eph.csv
//! ```

use super::output::CsvOut;
use super::signal;
use adcs_hil::config::{
    fmt_num, Config, ForcesConfig, GravityModelConfig, LoadedConfig, OrbitConfig,
    StateVectorConfig, TleConfig,
};
use adcs_hil::dynamics::forces::SurfaceForceGeometry;
use adcs_hil::env::space_weather::SpaceWeatherSource;
use adcs_hil::scenario::{self, ScenarioError};
use adcs_hil::tle::Tle;
use anyhow::{anyhow, bail, Result};
use std::io::Write;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
#[command(
    after_help = "Examples:\n  adcs-hil propagate --config hil-config/picsat.toml --duration 86400 --out eph.csv\n  adcs-hil propagate --epoch 2018-01-22T00:00:00Z --r-gcrf 6883137,0,0 --v-gcrf 0,-986.7,7545.7 \\\n      --duration 86400 --output-step 60 --forces grav:70x70,sun,moon --out eph.csv"
)]
#[command(group(clap::ArgGroup::new("source").required(true).args(["r_gcrf", "tle1", "config"])))]
pub struct Args {
    /// Start epoch, ISO 8601 UTC (required with --r-gcrf; optional with a TLE).
    #[arg(long)]
    pub epoch: Option<String>,
    /// Initial GCRF position X,Y,Z in m.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, requires = "v_gcrf", conflicts_with_all = ["tle1", "config"])]
    pub r_gcrf: Option<[f64; 3]>,
    /// Initial GCRF velocity VX,VY,VZ in m/s.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, requires = "r_gcrf")]
    pub v_gcrf: Option<[f64; 3]>,
    /// TLE line 1.
    #[arg(long, requires = "tle2", conflicts_with = "config")]
    pub tle1: Option<String>,
    /// TLE line 2.
    #[arg(long, requires = "tle1")]
    pub tle2: Option<String>,
    /// Scenario file: its orbit, epoch, forces and orbit step (flags given here override them).
    #[arg(long, conflicts_with = "epoch")]
    pub config: Option<PathBuf>,
    /// Length of the propagation, s.
    #[arg(long, default_value_t = 86400.0)]
    pub duration: f64,
    /// Output interval, s.
    #[arg(long, default_value_t = 60.0)]
    pub output_step: f64,
    /// Fixed DOP853 step, s (0.001 … 60, as `integration.orbit_step_s`; default 10, or the config's).
    #[arg(long)]
    pub step: Option<f64>,
    /// Force model: `two-body`, or a comma list of `grav:NxM` | `grav:j2` | `grav:point-mass`,
    /// `sun`, `moon`, `drag`, `srp` (default grav:70x70,sun,moon, or the config's).
    #[arg(long)]
    pub forces: Option<String>,
    /// Spacecraft mass for drag/SRP, kg.
    #[arg(long)]
    pub mass: Option<f64>,
    /// Drag/SRP cross-section, m².
    #[arg(long)]
    pub area: Option<f64>,
    /// Drag coefficient.
    #[arg(long)]
    pub cd: Option<f64>,
    /// SRP reflectivity coefficient.
    #[arg(long)]
    pub cr: Option<f64>,
    /// F10.7 of the previous day, sfu (NRLMSISE-00).
    #[arg(long)]
    pub f107: Option<f64>,
    /// 81-day mean F10.7, sfu.
    #[arg(long)]
    pub f107a: Option<f64>,
    /// Daily Ap.
    #[arg(long)]
    pub ap: Option<f64>,
    /// Output CSV (default: standard output).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run a sub-orbital (perigee below 100 km) or escaping (e ≥ 1) start instead of refusing
    /// it (`orbit.allow_reentry_or_escape`). A start below the ground is refused regardless.
    #[arg(long)]
    pub allow_reentry_or_escape: bool,
}

fn parse_vec3(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected three comma-separated numbers X,Y,Z, got `{s}`"
        ));
    }
    let mut v = [0.0; 3];
    for (i, p) in parts.iter().enumerate() {
        v[i] = p
            .parse::<f64>()
            .map_err(|_| format!("`{p}` is not a number"))?;
        if !v[i].is_finite() {
            return Err(format!("`{p}` is not finite"));
        }
    }
    Ok(v)
}

/// Parses `--forces` into a forces section (the same one the config uses).
pub fn parse_forces(s: &str) -> Result<ForcesConfig, String> {
    let mut f = ForcesConfig {
        sun: false,
        moon: false,
        drag: false,
        srp: false,
        ..ForcesConfig::default()
    };
    let mut gravity_given = false;
    let mut seen: Vec<&str> = Vec::new();
    let tokens: Vec<&str> = s.split(',').map(str::trim).collect();
    if tokens.iter().any(|t| t.is_empty()) {
        return Err(format!("empty entry in `{s}`"));
    }
    for t in &tokens {
        let key = t.split(':').next().unwrap_or(t);
        if seen.contains(&key) {
            return Err(format!("`{key}` given twice in `{s}`"));
        }
        seen.push(key);
        match *t {
            "two-body" => {
                if tokens.len() > 1 {
                    return Err("`two-body` is the point-mass Earth alone; it cannot be combined with other forces".into());
                }
                f.gravity = GravityModelConfig::PointMass;
                gravity_given = true;
            }
            "sun" => f.sun = true,
            "moon" => f.moon = true,
            "drag" => f.drag = true,
            "srp" => f.srp = true,
            "grav:j2" => {
                f.gravity = GravityModelConfig::J2;
                gravity_given = true;
            }
            "grav:point-mass" => {
                f.gravity = GravityModelConfig::PointMass;
                gravity_given = true;
            }
            _ if t.starts_with("grav:") => {
                let spec = &t[5..];
                let (n, m) = spec
                    .split_once('x')
                    .ok_or_else(|| format!("`{t}`: expected grav:NxM (e.g. grav:70x70), grav:j2 or grav:point-mass"))?;
                let n: usize = n.parse().map_err(|_| format!("`{t}`: degree `{n}` is not an integer"))?;
                let m: usize = m.parse().map_err(|_| format!("`{t}`: order `{m}` is not an integer"))?;
                if n < 2 || m > n {
                    return Err(format!("`{t}`: need degree ≥ 2 and order ≤ degree"));
                }
                f.gravity = GravityModelConfig::Harmonics;
                f.gravity_degree = n;
                f.gravity_order = m;
                gravity_given = true;
            }
            other => {
                return Err(format!(
                    "unknown force `{other}` (known: two-body, grav:NxM, grav:j2, grav:point-mass, sun, moon, drag, srp)"
                ))
            }
        }
    }
    if !gravity_given {
        return Err(format!(
            "`{s}` has no Earth gravity: add grav:NxM, grav:j2, grav:point-mass, or use two-body"
        ));
    }
    Ok(f)
}

fn positive(name: &str, v: Option<f64>, allow_zero: bool) -> Result<()> {
    if let Some(x) = v {
        if !x.is_finite() || x < 0.0 || (!allow_zero && x == 0.0) {
            bail!(
                "--{name} must be {} and finite, got {x}",
                if allow_zero { "≥ 0" } else { "> 0" }
            );
        }
    }
    Ok(())
}

/// Most output rows of one run (about 10 GB of CSV): a longer or finer request is refused.
pub const MAX_ROWS: f64 = 1e8;
/// Finest output interval, s (the finest orbit step, `integration.orbit_step_s`).
pub const MIN_OUTPUT_STEP_S: f64 = 1e-3;
/// The attitude step set on the config: propagate has no attitude, and the finest allowed
/// one lets any orbit step and duration of whole 0.1 ms pass the config's nesting rules.
const NO_ATTITUDE_STEP_S: f64 = 1e-4;

/// The command-line flag that set a config key, if it was given.
fn flag_for(a: &Args, key: &str) -> Option<&'static str> {
    let given = |o: bool, f: &'static str| o.then_some(f);
    match key {
        "scenario.duration_s" => Some("--duration"),
        "scenario.epoch_utc" => given(a.epoch.is_some() || a.tle1.is_some(), "--epoch"),
        "integration.orbit_step_s" => given(a.step.is_some(), "--step"),
        "spacecraft.mass_kg" => given(a.mass.is_some(), "--mass"),
        "surface_forces.cannonball_drag_area_m2" | "surface_forces.cannonball_srp_area_m2" => {
            given(a.area.is_some(), "--area")
        }
        "surface_forces.cannonball_cd" => given(a.cd.is_some(), "--cd"),
        "surface_forces.cannonball_cr" => given(a.cr.is_some(), "--cr"),
        "atmosphere.space_weather.f107_sfu" => given(a.f107.is_some(), "--f107"),
        "atmosphere.space_weather.f107a_sfu" => given(a.f107a.is_some(), "--f107a"),
        "atmosphere.space_weather.ap_daily" => given(a.ap.is_some(), "--ap"),
        "orbit.state.r_gcrf_m" => given(a.r_gcrf.is_some(), "--r-gcrf"),
        "orbit.state.v_gcrf_mps" => given(a.v_gcrf.is_some(), "--v-gcrf"),
        "orbit.tle.line1" => given(a.tle1.is_some(), "--tle1"),
        "orbit.tle.line2" => given(a.tle2.is_some(), "--tle2"),
        k if k.starts_with("forces.") => given(a.forces.is_some(), "--forces"),
        _ => None,
    }
}

/// One problem with a key: named by its flag when a flag set it, else located in the config
/// file (file:line:key), else by the key.
fn explain(a: &Args, loaded: Option<&LoadedConfig>, key: &str, message: &str) -> String {
    match (flag_for(a, key), loaded) {
        (Some(flag), _) => format!("{flag} ({key}): {message}"),
        (None, Some(l)) => l.issue(key, message).to_string(),
        (None, None) => format!("{key}: {message}"),
    }
}

/// The scenario `propagate` runs: the config (or the defaults) with the command-line flags
/// applied onto it: source (state vector, TLE), epoch, duration, forces, step, mass, cannonball
/// and space-weather values. Validated afterwards like any config.
fn config_from_args(a: &Args, loaded: Option<&LoadedConfig>) -> Result<Config> {
    let mut c = loaded.map(|l| l.config.clone()).unwrap_or_default();
    if let (Some(r), Some(v)) = (a.r_gcrf, a.v_gcrf) {
        let e = a
            .epoch
            .as_deref()
            .ok_or_else(|| anyhow!("--r-gcrf/--v-gcrf need --epoch"))?;
        scenario::parse_epoch(e)?;
        c.scenario.epoch_utc = e.to_string();
        c.orbit = OrbitConfig {
            keplerian: None,
            state: Some(StateVectorConfig {
                r_gcrf_m: r,
                v_gcrf_mps: v,
            }),
            tle: None,
            allow_reentry_or_escape: false,
        };
    } else if let (Some(l1), Some(l2)) = (&a.tle1, &a.tle2) {
        let tle = Tle::parse(l1, l2).map_err(|e| anyhow!("TLE: {e}"))?;
        c.scenario.epoch_utc = match a.epoch.as_deref() {
            Some(e) => {
                scenario::parse_epoch(e)?;
                e.to_string()
            }
            None => format!("{}", tle.epoch()),
        };
        c.orbit = OrbitConfig {
            keplerian: None,
            state: None,
            tle: Some(TleConfig {
                line1: l1.clone(),
                line2: l2.clone(),
            }),
            allow_reentry_or_escape: false,
        };
    } else if loaded.is_none() {
        bail!("give --r-gcrf/--v-gcrf, --tle1/--tle2 or --config");
    }
    c.orbit.allow_reentry_or_escape |= a.allow_reentry_or_escape;
    c.scenario.duration_s = a.duration;
    if let Some(s) = &a.forces {
        let gravity_file = c.forces.gravity_file.clone();
        c.forces = parse_forces(s).map_err(|e| anyhow!("--forces: {e}"))?;
        c.forces.gravity_file = gravity_file;
    } else if loaded.is_none() {
        c.forces = ForcesConfig {
            drag: false,
            srp: false,
            ..ForcesConfig::default()
        };
    }
    if let Some(s) = a.step {
        c.integration.orbit_step_s = s;
    }
    c.integration.attitude_step_s = NO_ATTITUDE_STEP_S;
    if let Some(m) = a.mass {
        c.spacecraft.mass_kg = m;
    }
    // drag and SRP act on the cannonball (no attitude here)
    let sf = &mut c.surface_forces;
    sf.geometry = SurfaceForceGeometry::Cannonball;
    if let Some(x) = a.area {
        sf.cannonball_drag_area_m2 = x;
        sf.cannonball_srp_area_m2 = x;
    }
    if let Some(x) = a.cd {
        sf.cannonball_cd = x;
    }
    if let Some(x) = a.cr {
        sf.cannonball_cr = x;
    }
    let sw = &mut c.atmosphere.space_weather;
    if a.f107.is_some() || a.f107a.is_some() || a.ap.is_some() {
        sw.source = SpaceWeatherSource::Constant;
        sw.f107_sfu = a.f107.unwrap_or(sw.f107_sfu);
        sw.f107a_sfu = a.f107a.unwrap_or(sw.f107a_sfu);
        sw.ap_daily = a.ap.unwrap_or(sw.ap_daily);
        sw.ap_history = None;
    }
    Ok(c)
}

pub fn run(a: Args) -> Result<()> {
    if !(a.duration.is_finite() && a.duration > 0.0) {
        bail!("--duration must be > 0 s, got {}", fmt_num(a.duration));
    }
    if !(a.output_step.is_finite() && a.output_step > 0.0) {
        bail!(
            "--output-step must be > 0 s, got {}",
            fmt_num(a.output_step)
        );
    }
    for (n, v, z) in [
        ("mass", a.mass, false),
        ("area", a.area, false),
        ("cd", a.cd, true),
        ("cr", a.cr, true),
        ("f107", a.f107, false),
        ("f107a", a.f107a, false),
        ("ap", a.ap, true),
    ] {
        positive(n, v, z)?;
    }
    let loaded = match &a.config {
        Some(p) => Some(adcs_hil::config::load(p)?),
        None => None,
    };
    let c = config_from_args(&a, loaded.as_ref())?;
    // One validation, the config's: its bounds (duration ≤ 10 years, orbit step 1 ms … 60 s,
    // the plausible ranges, the orbit's domain) are simulate's.
    if let Err(issues) = c.validate() {
        let lines: Vec<String> = issues
            .iter()
            .map(|(k, m)| explain(&a, loaded.as_ref(), k, m))
            .collect();
        bail!("{}", lines.join("\n"));
    }
    if a.output_step < MIN_OUTPUT_STEP_S {
        bail!(
            "--output-step {} s is below the finest output interval {MIN_OUTPUT_STEP_S} s",
            fmt_num(a.output_step)
        );
    }
    let rows = a.duration / a.output_step;
    if rows > MAX_ROWS {
        bail!(
            "--duration {} s every --output-step {} s is {} rows, more than the {} a run may write; use a coarser --output-step",
            fmt_num(a.duration),
            fmt_num(a.output_step),
            fmt_num(rows.floor()),
            fmt_num(MAX_ROWS)
        );
    }
    let forces = &c.forces;
    if !(forces.drag || forces.srp)
        && [a.area, a.cd, a.cr, a.f107, a.f107a, a.ap]
            .iter()
            .any(Option::is_some)
    {
        tracing::warn!(
            "--area/--cd/--cr/--f107/--f107a/--ap only affect drag and SRP, which are not selected"
        );
    }
    let step = c.integration.orbit_step_s;
    let base_dir = loaded
        .as_ref()
        .map(|l| l.base_dir.clone())
        .unwrap_or_default();
    // The same build as simulate's orbit (scenario.rs), with the domain checks.
    let (mut prop, warnings) =
        scenario::build_orbit(&c, &base_dir, a.duration).map_err(|e| match e {
            ScenarioError::Key { key, message } => {
                anyhow!("{}", explain(&a, loaded.as_ref(), &key, &message))
            }
            e => anyhow::Error::new(e),
        })?;
    for w in &warnings {
        tracing::warn!("{w}");
    }
    tracing::info!(
        "propagating {} s at {step} s steps ({}), output every {} s",
        a.duration,
        a.forces.as_deref().unwrap_or("config/default forces"),
        a.output_step
    );

    signal::install();
    let mut inputs: Vec<&std::path::Path> = Vec::new();
    inputs.extend(a.config.as_deref());
    let mut w = CsvOut::create(
        a.out.as_deref(),
        &inputs,
        "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps",
    )?;
    let row = |w: &mut CsvOut, t: f64, r: &nalgebra::Vector3<f64>, v: &nalgebra::Vector3<f64>| {
        w.row(|w| write!(w, "{t},{},{},{},{},{},{}", r.x, r.y, r.z, v.x, v.y, v.z))
    };
    let s0 = prop.state();
    row(&mut w, 0.0, &s0.r_gcrf_m, &s0.v_gcrf_mps)?;
    // Rows every --output-step, and the end state when the duration is not a multiple of it.
    let n_out = (a.duration / a.output_step + 1e-9).floor() as u64;
    let end_row = a.duration - n_out as f64 * a.output_step > 1e-9;
    let t_row = |k: u64| {
        if k > n_out {
            a.duration
        } else {
            k as f64 * a.output_step
        }
    };
    let last = n_out + u64::from(end_row);
    // Not over the CSV when it goes to stdout.
    let mut bar = super::progress::Progress::shown_if(a.out.is_some(), "propagate", a.duration);
    let mut k = 1u64;
    while k <= last {
        if let Some(sig) = signal::pending() {
            bail!(
                "stopped by {} at t = {} s; {}",
                signal::name(sig),
                prop.time_ns() as f64 * 1e-9,
                w.left()
            );
        }
        let seg = match prop.try_step() {
            // a step that dipped below the ground or blew up (plant.rs)
            Ok(seg) => match adcs_hil::dynamics::plant::diverged(&seg) {
                Some(f) => bail!("propagation stopped: {f}; {}", w.left()),
                None => seg,
            },
            Err(f) => bail!("propagation stopped: {f}; {}", w.left()),
        };
        let t_end = seg.t0_s + seg.h_s;
        bar.set(t_end);
        while k <= last {
            let t = t_row(k);
            if t > t_end + 1e-9 {
                break;
            }
            let (r, v) = if (t - t_end).abs() <= 1e-9 {
                (seg.r1, seg.v1)
            } else {
                seg.sample(t)
            };
            row(&mut w, t, &r, &v)?;
            k += 1;
        }
    }
    bar.finish();
    let rows = w.commit()?;
    if let Some(p) = &a.out {
        tracing::info!("wrote {rows} rows to {}", adcs_hil::record::shown(p));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forces_parse() {
        let f = parse_forces("grav:70x70,sun,moon").unwrap();
        assert_eq!(
            (f.gravity, f.gravity_degree, f.gravity_order, f.sun, f.moon),
            (GravityModelConfig::Harmonics, 70, 70, true, true)
        );
        assert_eq!(
            parse_forces("two-body").unwrap().gravity,
            GravityModelConfig::PointMass
        );
        let f = parse_forces("grav:70x70,drag,srp").unwrap();
        assert!(f.drag && f.srp);
        let f = parse_forces("grav:70x70,sun").unwrap();
        assert!(!f.drag && !f.srp && !f.moon);
        for bad in [
            "",
            "grav:70",
            "grav:ax3",
            "grav:10x20",
            "two-body,sun",
            "sun,moon",
            "grav:4x4,sun,sun",
            "grav:4x4,jupiter",
            "grav:4x4,",
        ] {
            assert!(parse_forces(bad).is_err(), "{bad}");
        }
    }
}
