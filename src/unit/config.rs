//! `[unit]`: the emulated iADCS-100's own settings: its internal controllers (`[unit.detumble]`,
//! `[unit.pointing]`), its power switching (`[unit.power]`) and its mode guidance.
//!
//! The vendor's controller parameters are not public: every default here is an estimate for
//! PicSat, documented where it is set.

use serde::Deserialize;

use super::DetumbleConfig;

/// `[unit.power]`: boot times of the switchable devices (`PowerCycle`, SPEC `PowerCycle`) and
/// the rails' consumption (`PowerStatus`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PowerConfig {
    /// Wheel drive electronics from power-on to accepting commands, s (ESTIMATE: 1 s; the
    /// RW210 datasheet gives no figure).
    pub wheel_boot_s: f64,
    /// Star tracker from power-on to its first frame, s; its lost-in-space acquisition
    /// (`[devices.star_tracker] acquisition_time_s`) follows (ESTIMATE: 3 s, ST200 class).
    pub st_boot_s: f64,
    /// The unit itself after `PowerCycle` of the iADCS bit or a software reset, s: commands
    /// are answered `Busy` meanwhile (ESTIMATE: 0.5 s).
    pub unit_boot_s: f64,
    /// Rail voltages, V: magnetorquers, star tracker, 3.3 V logic, wheels (ESTIMATE: the
    /// iADCS-100's 5 V / 3.3 V supplies).
    pub rail_voltage_v: [f64; 4],
    /// Quiescent power of the logic (3.3 V rail), W (ESTIMATE: iADCS-100 datasheet "< 1 W
    /// typical" for the whole unit without actuators; 0.3 W for the processor and sensors).
    pub logic_power_w: f64,
    /// Star tracker power while on, W (ESTIMATE: ST200 class, 0.65 W).
    pub st_power_w: f64,
    /// Electrical power of one rod at its maximum dipole, W (ESTIMATE: 0.2 W, MTQ200 class).
    pub mtq_power_at_max_w: f64,
    /// Wheel drive idle power while on, W (ESTIMATE: 0.1 W per wheel, RW210 class); the
    /// mechanical power |τ·ω| over `wheel_efficiency` adds to it.
    pub wheel_idle_power_w: f64,
    /// Wheel motor efficiency, 0…1 (ESTIMATE: 0.5).
    pub wheel_efficiency: f64,
}

impl Default for PowerConfig {
    fn default() -> Self {
        Self {
            wheel_boot_s: 1.0,
            st_boot_s: 3.0,
            unit_boot_s: 0.5,
            rail_voltage_v: [5.0, 5.0, 3.3, 5.0],
            logic_power_w: 0.3,
            st_power_w: 0.65,
            mtq_power_at_max_w: 0.2,
            wheel_idle_power_w: 0.1,
            wheel_efficiency: 0.5,
        }
    }
}

impl PowerConfig {
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        let mut v = Vec::new();
        let mut range = |key: &str, x: f64, lo: f64, hi: f64| {
            if !(x.is_finite() && (lo..=hi).contains(&x)) {
                v.push((key.to_string(), format!("must be in [{lo}, {hi}], got {x}")));
            }
        };
        range("wheel_boot_s", self.wheel_boot_s, 0.0, 600.0);
        range("st_boot_s", self.st_boot_s, 0.0, 600.0);
        range("unit_boot_s", self.unit_boot_s, 0.0, 600.0);
        for (i, x) in self.rail_voltage_v.iter().enumerate() {
            range(&format!("rail_voltage_v[{i}]"), *x, 0.0, 60.0);
        }
        range("logic_power_w", self.logic_power_w, 0.0, 100.0);
        range("st_power_w", self.st_power_w, 0.0, 100.0);
        range("mtq_power_at_max_w", self.mtq_power_at_max_w, 0.0, 100.0);
        range("wheel_idle_power_w", self.wheel_idle_power_w, 0.0, 100.0);
        range("wheel_efficiency", self.wheel_efficiency, 0.01, 1.0);
        if v.is_empty() {
            Ok(())
        } else {
            Err(v)
        }
    }
}

/// `[unit]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UnitConfig {
    /// The Detumbling mode's B-dot.
    pub detumble: DetumbleConfig,
    /// The pointing modes' estimator and controller.
    pub pointing: super::pointing::PointingConfig,
    /// Power switching and consumption.
    pub power: PowerConfig,
    /// The body axis (S, unit vector) Nadir pointing turns toward the Earth's centre; the
    /// rotation about it puts the axis nearest the velocity along the velocity (ESTIMATE: −Z_S,
    /// so that the star tracker, which looks along +Z_S, sees the sky and not the Earth; PicSat
    /// flew no nadir mode).
    pub nadir_axis_s: [f64; 3],
}

impl Default for UnitConfig {
    fn default() -> Self {
        Self {
            detumble: DetumbleConfig::default(),
            pointing: Default::default(),
            power: PowerConfig::default(),
            nadir_axis_s: [0.0, 0.0, -1.0],
        }
    }
}

impl UnitConfig {
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        let mut v = Vec::new();
        let mut sub = |name: &str, r: Result<(), Vec<(String, String)>>| {
            if let Err(e) = r {
                v.extend(e.into_iter().map(|(k, m)| (format!("{name}.{k}"), m)));
            }
        };
        sub("detumble", self.detumble.validate());
        sub("pointing", self.pointing.validate());
        sub("power", self.power.validate());
        let n = self.nadir_axis_s;
        let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if !(norm.is_finite() && (norm - 1.0).abs() < 1e-6) {
            v.push((
                "nadir_axis_s".into(),
                format!("must be a unit vector, got |v| = {norm}"),
            ));
        }
        if v.is_empty() {
            Ok(())
        } else {
            Err(v)
        }
    }
}
