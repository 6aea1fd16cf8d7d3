//! The unit's internal detumble, run inside the simulation step on the device outputs (OILS
//! with the OBC in the same process).
//!
//! It is the detumble of paper §6: `adcs_fsw::bdot` (eq. 14, in the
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

use super::{BdotLaw, DetumbleConfig};
use crate::devices::magnetometer::MagOutput;
use crate::devices::{unit_quaternion_wxyz, DevicesConfig, SimTime};
use crate::time::ns_from_s;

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
    /// The next update starts a cycle at its own time (a mode entry).
    restart_pending: bool,
    /// Residual dipole subtracted from the law's command, S, A·m².
    residual_comp_s_am2: Vector3<f64>,
    rod_max_am2: [f64; 3],
    phase: DetumblePhase,
    /// Magnetometer frame → S.
    r_s_m: Matrix3<f64>,
    rod_axes_s: [Vector3<f64>; 3],
    cmd_am2: [f64; 3],
    /// Control cycles whose magnetometer frame never came (dropout, power-off).
    pub missed_samples: u64,
}

impl Detumble {
    pub fn new(c: &DetumbleConfig, devices: &DevicesConfig) -> Self {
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
            restart_pending: false,
            residual_comp_s_am2: Vector3::from(c.residual_dipole_compensation_s_am2),
            rod_max_am2: [0, 1, 2].map(|i| rods[i].1.max_dipole_am2),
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

    /// Starts afresh at the next step (a mode entry): a new cycle, no previous field sample.
    pub fn restart(&mut self) {
        self.bdot.reset();
        self.phase = DetumblePhase::Relax;
        self.restart_pending = true;
        self.cmd_am2 = self.compensation_am2();
    }

    /// The rod commands of the residual-dipole compensation alone (each rod clipped).
    fn compensation_am2(&self) -> [f64; 3] {
        let m_s = -self.residual_comp_s_am2;
        [0, 1, 2].map(|i| {
            self.rod_axes_s[i]
                .dot(&m_s)
                .clamp(-self.rod_max_am2[i], self.rod_max_am2[i])
        })
    }

    /// The proportional gain per S axis, A·m²·s/T (`SetBdotGain`).
    pub fn set_gain(&mut self, k: [f64; 3]) {
        self.bdot.set_gain(k);
    }

    pub fn gain(&self) -> [f64; 3] {
        self.bdot.gain()
    }

    /// The relax time, s (`SetMtqRelaxTime`); clamped below the control period.
    pub fn set_relax_time(&mut self, s: f64) {
        self.relax_ns = ns_from_s(s).clamp(0, self.period_ns - 1);
    }

    pub fn relax_time_s(&self) -> f64 {
        crate::time::s_from_ns(self.relax_ns)
    }

    /// The law's dipole command, S axes per rod, A·m² (what it commands now).
    pub fn command_am2(&self) -> [f64; 3] {
        self.cmd_am2
    }

    pub fn phase(&self) -> DetumblePhase {
        self.phase
    }

    /// The rod commands (X, Y, Z, A·m²) for the step starting at `t`, given the magnetometer
    /// output at `t`. Call once per step, after the sensors sampled.
    pub fn update(&mut self, t: SimTime, mag: &MagOutput) -> [f64; 3] {
        let t = t.as_ns();
        if self.restart_pending {
            self.restart_pending = false;
            self.cycle_start_ns = t;
            self.phase = DetumblePhase::Relax;
        }
        if t >= self.cycle_start_ns + self.period_ns {
            // A new cycle (a long gap skips whole cycles).
            if self.phase == DetumblePhase::Sample {
                self.missed_samples += 1;
            }
            let cycles = (t - self.cycle_start_ns) / self.period_ns;
            self.cycle_start_ns += cycles * self.period_ns;
            self.phase = DetumblePhase::Relax;
            // The law's dipole off; the residual-dipole compensation stays on: constant, its
            // field at the magnetometer is a constant offset that the first difference cancels.
            self.cmd_am2 = self.compensation_am2();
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
            // The law's dipole less the spacecraft's own residual dipole (compensation).
            let m_s = Vector3::from(m) - self.residual_comp_s_am2;
            for ((c, a), max) in self
                .cmd_am2
                .iter_mut()
                .zip(self.rod_axes_s.iter())
                .zip(self.rod_max_am2)
            {
                *c = a.dot(&m_s).clamp(-max, max);
            }
            self.phase = DetumblePhase::Actuate;
        }
        self.cmd_am2
    }
}
