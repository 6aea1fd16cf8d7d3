//! Hyperion MTQ200 magnetorquers: two MTQ200.20 (X, Y; 0.2 A·m², paper Table 3) and one
//! MTQ200.10S (Z; 0.1 A·m², Table 4), each a coil on a ferromagnetic core modelled as a series
//! RL circuit (paper A.6.1): the dipole follows its target with the time constant L/R.
//!
//! Per rod and step of length Δ:
//! - the command (A·m²) is quantized to the iADCS command quantum (1 mA·m²) and clipped to
//!   ±m_max (saturation);
//! - the coil dipole relaxes exactly: m(t+Δ) = m* + (m(t) − m*) e^{−Δ/τ}; the step returns the
//!   mean dipole over the step, m* + (m(t) − m*) τ/Δ (1 − e^{−Δ/τ}), for the plant's torque;
//! - core remanence: when the command is zero (or the driver is off) the dipole relaxes to the
//!   residual dipole `residual_dipole_am2` of the sign of the last drive polarity instead of to
//!   zero; a driven rod delivers its (quantized, clipped) command.
//!
//! Torque on the spacecraft (paper eq. A13): T_a = m_a × B_a, with m_a = R_a_s Σ m_i axis_i.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::config::MagnetorquerConfig;
use super::faults::{FaultError, FaultFlags, FaultKind, FaultState, FaultTag};
use super::DeviceId;
use crate::time::s_from_ns;

/// Faults a magnetorquer accepts.
pub const SUPPORTED_FAULTS: FaultFlags = FaultFlags::of(&[
    FaultTag::MtqStuckOn,
    FaultTag::MtqOpen,
    FaultTag::PowerCycle,
    FaultTag::BitFlips,
]);

const IDS: [DeviceId; 3] = [DeviceId::MtqX, DeviceId::MtqY, DeviceId::MtqZ];

/// One magnetorquer rod.
#[derive(Debug, Clone)]
pub struct Magnetorquer {
    id: DeviceId,
    axis_s: Vector3<f64>,
    m_max_am2: f64,
    quant_am2: f64,
    tau_s: f64,
    residual_am2: f64,
    m_am2: f64,
    polarity: f64,
    faults: FaultState,
}

/// What one rod did over a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MtqStep {
    /// The target the driver accepted (quantized, clipped), A·m² (what the unit reports back).
    pub target_am2: f64,
    /// Mean total dipole over the step, A·m².
    pub mean_am2: f64,
    /// Total dipole at the end of the step, A·m².
    pub end_am2: f64,
}

impl Magnetorquer {
    pub fn new(id: DeviceId, cfg: &MagnetorquerConfig) -> Self {
        let axis = Vector3::from(cfg.axis_s);
        let n = axis.norm();
        Self {
            id,
            axis_s: if n > 0.0 { axis / n } else { axis },
            m_max_am2: cfg.max_dipole_am2,
            quant_am2: cfg.command_quantization_am2,
            tau_s: cfg.time_constant_s,
            residual_am2: cfg.residual_dipole_am2,
            m_am2: 0.0,
            polarity: 0.0,
            faults: FaultState::new(SUPPORTED_FAULTS),
        }
    }

    pub fn axis_s(&self) -> &Vector3<f64> {
        &self.axis_s
    }
    pub fn max_dipole_am2(&self) -> f64 {
        self.m_max_am2
    }
    pub fn faults(&self) -> FaultFlags {
        self.faults.flags()
    }

    /// The total dipole now (coil current + core remanence), A·m².
    pub fn dipole_am2(&self) -> f64 {
        self.m_am2
    }

    /// The driver's target for a commanded dipole (quantized, clipped), before faults.
    pub fn accept(&self, cmd_am2: f64) -> f64 {
        let c = if cmd_am2.is_finite() { cmd_am2 } else { 0.0 };
        let q = if self.quant_am2 > 0.0 {
            (c / self.quant_am2).round() * self.quant_am2
        } else {
            c
        };
        q.clamp(-self.m_max_am2, self.m_max_am2)
    }

    /// Advances the rod by `dt_ns` under the command `cmd_am2` (SI).
    pub fn step(&mut self, cmd_am2: f64, dt_ns: i64) -> MtqStep {
        let accepted = self.accept(cmd_am2);
        let open = self.faults.active(FaultTag::MtqOpen);
        let target = if open {
            0.0
        } else if self.faults.active(FaultTag::MtqStuckOn) {
            self.faults.mtq_level * self.m_max_am2
        } else if self.faults.active(FaultTag::PowerCycle) {
            0.0
        } else {
            accepted
        };
        if target != 0.0 {
            self.polarity = target.signum();
        }
        // Undriven, the core keeps its remanence.
        let target = if target == 0.0 {
            self.polarity * self.residual_am2
        } else {
            target
        };
        if open {
            // Open coil: the current is interrupted at once; only the remanence remains.
            self.m_am2 = target;
        }
        let dt = s_from_ns(dt_ns).max(0.0);
        let m0 = self.m_am2;
        let (mean_coil, end_coil) = if self.tau_s > 0.0 && dt > 0.0 {
            let decay = (-dt / self.tau_s).exp();
            let mean = target + (m0 - target) * self.tau_s / dt * (1.0 - decay);
            (mean, target + (m0 - target) * decay)
        } else {
            (target, target)
        };
        self.m_am2 = end_coil;
        MtqStep {
            target_am2: accepted,
            mean_am2: mean_coil,
            end_am2: end_coil,
        }
    }
}

/// The three rods of the iADCS-100 and the torque they exert.
#[derive(Debug, Clone)]
pub struct MagnetorquerSet {
    rods: [Magnetorquer; 3],
    r_a_s: Matrix3<f64>,
}

/// What the magnetorquers did over a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MtqSetOutput {
    /// Per rod (X, Y, Z) results.
    pub rods: [MtqStep; 3],
    /// Mean total dipole over the step in S, A·m².
    pub m_s_am2: Vector3<f64>,
    /// The same in A, A·m².
    pub m_a_am2: Vector3<f64>,
    /// Magnetic torque in A (eq. A13: m_a × B_a), N·m.
    pub torque_a_nm: Vector3<f64>,
    /// Active faults per rod.
    pub faults: [FaultFlags; 3],
    /// Bit error rate for each rod's telemetry on the wire.
    pub bit_error_rate: [f64; 3],
}

impl MagnetorquerSet {
    pub fn new(cfgs: [&MagnetorquerConfig; 3], q_a_s: &UnitQuaternion<f64>) -> Self {
        Self {
            rods: [
                Magnetorquer::new(IDS[0], cfgs[0]),
                Magnetorquer::new(IDS[1], cfgs[1]),
                Magnetorquer::new(IDS[2], cfgs[2]),
            ],
            r_a_s: q_a_s.to_rotation_matrix().into_inner(),
        }
    }

    pub fn rods(&self) -> &[Magnetorquer; 3] {
        &self.rods
    }

    /// The total dipole now in S, A·m² (for the magnetometer interference).
    pub fn dipole_s_am2(&self) -> Vector3<f64> {
        self.rods
            .iter()
            .fold(Vector3::zeros(), |acc, r| acc + r.axis_s * r.dipole_am2())
    }

    /// Advances all rods by `dt_ns` under commands `cmd_am2` (X, Y, Z rods, SI) in the field
    /// `b_a_t` (A, T), and returns the dipoles and the torque over the step.
    pub fn step(&mut self, cmd_am2: &[f64; 3], b_a_t: &Vector3<f64>, dt_ns: i64) -> MtqSetOutput {
        let mut steps = [MtqStep {
            target_am2: 0.0,
            mean_am2: 0.0,
            end_am2: 0.0,
        }; 3];
        let mut m_s = Vector3::zeros();
        for i in 0..3 {
            steps[i] = self.rods[i].step(cmd_am2[i], dt_ns);
            m_s += self.rods[i].axis_s * steps[i].mean_am2;
        }
        let m_a = self.r_a_s * m_s;
        MtqSetOutput {
            rods: steps,
            m_s_am2: m_s,
            m_a_am2: m_a,
            // Paper eq. A13.
            torque_a_nm: m_a.cross(b_a_t),
            faults: [self.faults(0), self.faults(1), self.faults(2)],
            bit_error_rate: [
                self.rods[0].faults.bit_error_rate,
                self.rods[1].faults.bit_error_rate,
                self.rods[2].faults.bit_error_rate,
            ],
        }
    }

    pub fn faults(&self, rod: usize) -> FaultFlags {
        self.rods[rod].faults.flags()
    }

    pub fn inject(&mut self, rod: usize, kind: FaultKind) -> Result<(), FaultError> {
        let r = &mut self.rods[rod];
        r.faults.inject(r.id, kind, 0.0).map(|_| ())
    }

    pub fn clear(&mut self, rod: usize, tag: FaultTag) {
        self.rods[rod].faults.clear(tag);
    }
}
