//! The emulated iADCS-100 as the on-board computer sees it: its command handling, operation
//! modes and internal controllers (the unit's Detumble mode: "B-dot Max Control Loop based on
//! magnetometer and magnetorquers", ESA OPS-SAT `IFineADCS.java`, operation mode 0x36 04).
//!
//! So far the unit runs one internal controller, in-process, for batch runs and tests without
//! a link: the detumble of paper §6 ([`detumble`]). `[controller]` selects it
//! ([`ControllerConfig`]; `simulate --controller bdot`). The unit's command table and
//! registers come with the daemon's links.

use serde::Deserialize;

pub mod config;
pub mod detumble;
pub mod estimator;
pub mod firmware;
pub mod handler;
pub mod pointing;
pub mod tm;
pub mod view;

pub use detumble::{Detumble, DetumblePhase};

/// Which in-process controller runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ControllerMode {
    /// No controller: the actuators stay idle (wheels idle, torquers off).
    #[default]
    None,
    /// B-dot detumble on the magnetometer and the magnetorquers (paper eq. 14, §6).
    Bdot,
}

impl std::str::FromStr for ControllerMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "none" => Ok(ControllerMode::None),
            "bdot" => Ok(ControllerMode::Bdot),
            _ => Err(format!("`{s}` is not a controller (none, bdot)")),
        }
    }
}

/// The two B-dot configurations of the iADCS-100 ICD (paper §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BdotLaw {
    /// m_i = −k_i dB_i/dt, clipped at the rod's limit.
    Proportional,
    /// m_i = −m_max,i sign(dB_i/dt): "B-dot Max Control Loop", the unit's Detumble mode
    /// (ESA OPS-SAT `IFineADCS.java`, operation mode 0x36 04).
    MaximumGain,
}

/// `[controller]`: which of the unit's modes an in-process run (`adcs-hil simulate`, no link)
/// starts in. The controllers themselves, and their parameters, are the unit's (`[unit]`).
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// `none` (the unit idles: actuators off) or `bdot` (the unit's Detumbling mode from t = 0;
    /// `adcs-hil simulate --controller` overrides it).
    pub mode: ControllerMode,
}

impl ControllerConfig {
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        Ok(())
    }
}

/// `[unit.detumble]`: the unit's Detumbling mode (B-dot, paper eq. 14, §6).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DetumbleConfig {
    /// `proportional` (paper eq. 14 with its gain k_det, the form the paper identifies PicSat's
    /// detumbling with, §6.1) or `maximum_gain` (bang-bang, the unit's Detumble mode).
    pub bdot_law: BdotLaw,
    /// Proportional gain k_det per S axis, A·m²·s/T (paper eq. 14, which is written in the
    /// principal frame A: a gain diagonal in A must be permuted onto S, A being a permutation
    /// of S for PicSat; PicSat's identified value is not published). Default: 0.2 A·m² at dB/dt = 1e-6 T/s (a 30 µT field turning at
    /// 2 deg/s), so the law saturates only above the tip-off rate. `SetBdotGain` sets all three.
    pub bdot_gain_am2s_per_t: [f64; 3],
    /// Control cycle, s (assumed 1 s; the unit's control update interval is configurable,
    /// OPS-SAT ran its pointing loop at 0.2 s, `iadcs/BasePointingConfig.java`).
    pub control_period_s: f64,
    /// Torquers off at the start of each cycle before the magnetometer is read, s (the
    /// iADCS "MTQ relax time", `IFineADCS.java`; assumed 0.1 s = 5 coil time constants).
    /// `SetMtqRelaxTime` overrides it.
    pub mtq_relax_time_s: f64,
    /// The spacecraft's residual magnetic dipole as identified on the ground or in orbit
    /// (paper §5, eq. 13: m_mag), in S, A·m², subtracted from every B-dot command so that the
    /// rods cancel it while they actuate. Default 0 (no compensation).
    pub residual_dipole_compensation_s_am2: [f64; 3],
}

impl Default for DetumbleConfig {
    fn default() -> Self {
        Self {
            bdot_law: BdotLaw::Proportional,
            bdot_gain_am2s_per_t: [2.0e5; 3],
            control_period_s: 1.0,
            mtq_relax_time_s: 0.1,
            residual_dipole_compensation_s_am2: [0.0; 3],
        }
    }
}

impl DetumbleConfig {
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        let mut v = Vec::new();
        for (i, k) in self.bdot_gain_am2s_per_t.iter().enumerate() {
            if !(k.is_finite() && *k >= 0.0) {
                v.push((
                    format!("bdot_gain_am2s_per_t[{i}]"),
                    format!("must be finite and >= 0, got {k}"),
                ));
            }
        }
        if !(self.control_period_s.is_finite() && (1e-3..=3600.0).contains(&self.control_period_s))
        {
            v.push((
                "control_period_s".into(),
                format!("must be in [1e-3, 3600] s, got {}", self.control_period_s),
            ));
        }
        if !(self.mtq_relax_time_s.is_finite()
            && self.mtq_relax_time_s >= 0.0
            && self.mtq_relax_time_s < self.control_period_s)
        {
            v.push((
                "mtq_relax_time_s".into(),
                format!(
                    "must be >= 0 and shorter than control_period_s = {} s, got {}",
                    self.control_period_s, self.mtq_relax_time_s
                ),
            ));
        }
        for (i, m) in self.residual_dipole_compensation_s_am2.iter().enumerate() {
            if !(m.is_finite() && m.abs() <= 10.0) {
                v.push((
                    format!("residual_dipole_compensation_s_am2[{i}]"),
                    format!("must be finite and within ±10 A·m², got {m}"),
                ));
            }
        }
        if v.is_empty() {
            Ok(())
        } else {
            Err(v)
        }
    }
}
