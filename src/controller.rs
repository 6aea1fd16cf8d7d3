//! In-process closed loop: flight software run inside the simulation step on the device
//! outputs, for batch runs and tests without a link (OILS with the OBC in the same process).
//!
//! The one controller so far is the detumble of paper §6: `adcs_fsw::bdot` (eq. 14, in the
//! proportional or maximum-gain configuration of the iADCS-100 ICD) on the magnetometer,
//! commanding the magnetorquers with the unit's **MTQ relax-time duty cycle**. Each control
//! cycle of `control_period_s` starts with the torquers commanded off for `mtq_relax_time_s`
//! (the coils' field decays, paper A.6.1, so it does not corrupt the magnetometer through the
//! coupling of [`crate::devices::magnetometer`]); the first fresh, valid magnetometer frame
//! measured after the relax window feeds the B-dot law, and its dipole is commanded for the
//! rest of the cycle. dB/dt is the first difference of consecutive cycles' samples.
//!
//! Frames: the reading is rotated from the magnetometer frame into S, the law gives a dipole in
//! S, and each rod is commanded the component along its axis (the rods are orthonormal along S
//! for PicSat). Allocation-free.

use adcs_fsw::bdot::{Bdot, BdotMode};
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;

use crate::devices::magnetometer::MagOutput;
use crate::devices::{unit_quaternion_wxyz, DevicesConfig, SimTime};
use crate::time::ns_from_s;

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
    /// (ESA OPS-SAT `IFineADCS.java`, anchors §5).
    MaximumGain,
}

/// `[controller]`: the in-process closed loop.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// `none` (actuators idle) or `bdot` (`adcs-hil simulate --controller` overrides it).
    pub mode: ControllerMode,
    /// `proportional` (paper eq. 14 with its gain k_det, the form the paper identifies PicSat's
    /// detumbling with, §6.1) or `maximum_gain` (bang-bang, the unit's Detumble mode).
    pub bdot_law: BdotLaw,
    /// Proportional gain k_det per S axis, A·m²·s/T (paper eq. 14, which is written in the
    /// principal frame A: a gain diagonal in A must be permuted onto S, A being a permutation
    /// of S for PicSat; PicSat's identified value is not published). Default: 0.2 A·m² at dB/dt = 1e-6 T/s (a 30 µT field turning at
    /// 2 deg/s), so the law saturates only above the tip-off rate.
    pub bdot_gain_am2s_per_t: [f64; 3],
    /// Control cycle, s (assumed 1 s; the unit's control update interval is configurable,
    /// OPS-SAT ran its pointing loop at 0.2 s, anchors §5).
    pub control_period_s: f64,
    /// Torquers off at the start of each cycle before the magnetometer is read, s (the
    /// iADCS "MTQ relax time", anchors §5; assumed 0.1 s = 5 coil time constants).
    pub mtq_relax_time_s: f64,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            mode: ControllerMode::None,
            bdot_law: BdotLaw::Proportional,
            bdot_gain_am2s_per_t: [2.0e5; 3],
            control_period_s: 1.0,
            mtq_relax_time_s: 0.1,
        }
    }
}

impl ControllerConfig {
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
        if v.is_empty() {
            Ok(())
        } else {
            Err(v)
        }
    }
}

/// Where the detumble cycle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DetumblePhase {
    /// Torquers off, waiting for the field to decay.
    Relax,
    /// Waiting for a magnetometer frame measured after the relax window.
    Sample,
    /// Dipole commanded until the end of the cycle.
    Actuate,
}

/// The B-dot detumble with the relax-time duty cycle (see the module docs).
#[derive(Debug, Clone)]
pub struct Detumble {
    bdot: Bdot,
    period_ns: i64,
    relax_ns: i64,
    cycle_start_ns: i64,
    phase: DetumblePhase,
    /// Magnetometer frame → S.
    r_s_m: Matrix3<f64>,
    rod_axes_s: [Vector3<f64>; 3],
    cmd_am2: [f64; 3],
    /// Control cycles whose magnetometer frame never came (dropout, power-off).
    pub missed_samples: u64,
}

impl Detumble {
    pub fn new(c: &ControllerConfig, devices: &DevicesConfig) -> Self {
        let mode = match c.bdot_law {
            BdotLaw::Proportional => BdotMode::Proportional,
            BdotLaw::MaximumGain => BdotMode::MaximumGain,
        };
        let rods = devices.magnetorquers();
        let axis = |i: usize| {
            let a = Vector3::from(rods[i].1.axis_s);
            a / a.norm()
        };
        Self {
            bdot: Bdot::new(
                mode,
                c.bdot_gain_am2s_per_t,
                [
                    rods[0].1.max_dipole_am2,
                    rods[1].1.max_dipole_am2,
                    rods[2].1.max_dipole_am2,
                ],
            ),
            period_ns: ns_from_s(c.control_period_s).max(1),
            relax_ns: ns_from_s(c.mtq_relax_time_s),
            cycle_start_ns: 0,
            phase: DetumblePhase::Relax,
            r_s_m: unit_quaternion_wxyz(&devices.magnetometer.mount_q_sensor_s)
                .inverse()
                .to_rotation_matrix()
                .into_inner(),
            rod_axes_s: [axis(0), axis(1), axis(2)],
            cmd_am2: [0.0; 3],
            missed_samples: 0,
        }
    }

    pub fn phase(&self) -> DetumblePhase {
        self.phase
    }

    /// The rod commands (X, Y, Z, A·m²) for the step starting at `t`, given the magnetometer
    /// output at `t`. Call once per step, after the sensors sampled.
    pub fn update(&mut self, t: SimTime, mag: &MagOutput) -> [f64; 3] {
        let t = t.as_ns();
        if t >= self.cycle_start_ns + self.period_ns {
            // A new cycle (a long gap skips whole cycles).
            if self.phase == DetumblePhase::Sample {
                self.missed_samples += 1;
            }
            let cycles = (t - self.cycle_start_ns) / self.period_ns;
            self.cycle_start_ns += cycles * self.period_ns;
            self.phase = DetumblePhase::Relax;
            self.cmd_am2 = [0.0; 3];
        }
        let sample_after = self.cycle_start_ns + self.relax_ns;
        if self.phase == DetumblePhase::Relax && t >= sample_after {
            self.phase = DetumblePhase::Sample;
        }
        if self.phase == DetumblePhase::Sample
            && mag.fresh
            && mag.valid
            && mag.t_meas.as_ns() >= sample_after
        {
            let b_s = self.r_s_m * mag.value.b_m_t;
            let m = self
                .bdot
                .update([b_s.x, b_s.y, b_s.z], mag.t_meas.as_seconds());
            let m_s = Vector3::from(m);
            for (c, a) in self.cmd_am2.iter_mut().zip(self.rod_axes_s.iter()) {
                *c = a.dot(&m_s);
            }
            self.phase = DetumblePhase::Actuate;
        }
        self.cmd_am2
    }
}
