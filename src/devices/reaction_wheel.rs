//! Hyperion RW210.60 reaction wheel (paper Table 5: 0.1 mN·m, 6 mN·m·s), a scalar model about
//! its own spin axis (the axis is in the spacecraft configuration; the plant applies eq. A15).
//!
//! The plant owns the wheel's momentum `h` (CONTRACTS.md: dh/dt = τ, the body feels −τ·axis).
//! Each step the wheel reads that `h`, and returns the torque τ on its rotor, held over the
//! step: τ = τ_motor + τ_friction, both internal torques between rotor and body.
//!
//! - Modes: idle (motor off, coasting), speed (set-point with the wheel's own PI speed loop,
//!   anti-windup by conditional integration), acceleration (a speed ramp tracked by the same
//!   loop; the iADCS commands rpm/s) and torque (open-loop motor torque, as 42's `Tcmd`).
//! - First-order motor lag on the commanded torque, torque clipped to ±τ_max.
//! - Momentum/speed saturation: the motor torque is clipped so that h + τΔ stays within
//!   ±h_max for the plant's constant-torque step (42 zeroes the torque at |H| ≥ Hmax).
//! - Friction: viscous c_v ω plus Coulomb c_c, the Coulomb term ramped linearly through zero
//!   over ±`coulomb_band_radps` (regularised; it never reverses the wheel within a step).
//! - Speed telemetry quantized to 1 rpm.

use super::config::ReactionWheelConfig;
use super::faults::{FaultError, FaultFlags, FaultKind, FaultState, FaultTag};
use super::DeviceId;
use crate::time::s_from_ns;

/// Faults a wheel accepts.
pub const SUPPORTED_FAULTS: FaultFlags = FaultFlags::of(&[
    FaultTag::WheelStuck,
    FaultTag::WheelHeld,
    FaultTag::TorqueLoss,
    FaultTag::FrictionScale,
    FaultTag::WheelReset,
    FaultTag::PowerCycle,
    FaultTag::BitFlips,
]);

/// A wheel command, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WheelCommand {
    /// Motor off; the wheel coasts under friction.
    Idle,
    /// Hold this speed (rad/s) with the wheel's speed loop.
    Speed { radps: f64 },
    /// Ramp the speed at this rate (rad/s²) from the current speed.
    Acceleration { radps2: f64 },
    /// Open-loop motor torque, N·m.
    Torque { nm: f64 },
    /// Passive brake (the unit's sleep mode `PassiveBrake`): the windings shorted, a braking
    /// torque proportional to the speed, −J ω / [`PASSIVE_BRAKE_TIME_S`], within the motor's
    /// limit.
    Brake,
}

/// Time constant of the passive brake, s (ESTIMATE: the RW210's winding constants are not
/// published; 5 s, an order of magnitude faster than coasting on friction).
pub const PASSIVE_BRAKE_TIME_S: f64 = 5.0;

impl WheelCommand {
    /// Whether its value (if any) is finite.
    pub fn is_finite(&self) -> bool {
        match *self {
            WheelCommand::Idle | WheelCommand::Brake => true,
            WheelCommand::Speed { radps } => radps.is_finite(),
            WheelCommand::Acceleration { radps2 } => radps2.is_finite(),
            WheelCommand::Torque { nm } => nm.is_finite(),
        }
    }
}

/// What the wheel is doing (telemetry).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelMode {
    Idle,
    Speed,
    Acceleration,
    Torque,
    /// Powered off or in reset.
    Off,
    /// Seized bearing.
    Stuck,
    /// Speed held by a stuck drive (`wheel_held` fault).
    Held,
}

/// What the wheel did over a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelOutput {
    /// Net torque on the rotor over the step, N·m: what the plant integrates (dh/dt = τ).
    pub tau_nm: f64,
    /// Motor part of `tau_nm`, N·m (|τ_motor| ≤ τ_max).
    pub tau_motor_nm: f64,
    /// Friction (or seizure) part of `tau_nm`, N·m.
    pub tau_friction_nm: f64,
    /// Measured speed (telemetry, quantized), rad/s.
    pub speed_meas_radps: f64,
    /// True speed h/J at the start of the step, rad/s.
    pub speed_true_radps: f64,
    pub mode: WheelMode,
    pub faults: FaultFlags,
    /// Bit error rate for this wheel's telemetry on the wire.
    pub bit_error_rate: f64,
}

#[derive(Debug, Clone)]
pub struct ReactionWheel {
    id: DeviceId,
    j_kgm2: f64,
    t_max_nm: f64,
    h_max_nms: f64,
    w_max_radps: f64,
    tau_m_s: f64,
    c_visc_nm_per_radps: f64,
    c_coul_nm: f64,
    band_radps: f64,
    quant_radps: f64,
    kp_per_s: f64,
    ki_per_s2: f64,
    // state
    cmd: WheelCommand,
    ramp_ref: f64,
    ramp_started: bool,
    integ: f64,
    tau_motor_nm: f64,
    faults: FaultState,
}

impl ReactionWheel {
    pub fn new(id: DeviceId, cfg: &ReactionWheelConfig) -> Self {
        Self {
            id,
            j_kgm2: cfg.rotor_inertia_kgm2,
            t_max_nm: cfg.max_torque_nm,
            h_max_nms: cfg.max_momentum_nms,
            w_max_radps: cfg.max_momentum_nms / cfg.rotor_inertia_kgm2,
            tau_m_s: cfg.motor_time_constant_s,
            c_visc_nm_per_radps: cfg.viscous_friction_nm_per_radps,
            c_coul_nm: cfg.coulomb_friction_nm,
            band_radps: cfg.coulomb_band_radps,
            quant_radps: cfg.speed_quantization_radps,
            kp_per_s: cfg.speed_loop_kp_per_s,
            ki_per_s2: cfg.speed_loop_ki_per_s2,
            cmd: WheelCommand::Idle,
            ramp_ref: 0.0,
            ramp_started: false,
            integ: 0.0,
            tau_motor_nm: 0.0,
            faults: FaultState::new(SUPPORTED_FAULTS),
        }
    }

    pub fn id(&self) -> DeviceId {
        self.id
    }
    pub fn rotor_inertia_kgm2(&self) -> f64 {
        self.j_kgm2
    }
    pub fn max_torque_nm(&self) -> f64 {
        self.t_max_nm
    }
    pub fn max_momentum_nms(&self) -> f64 {
        self.h_max_nms
    }
    pub fn faults(&self) -> FaultFlags {
        self.faults.flags()
    }
    pub fn command_in_effect(&self) -> WheelCommand {
        self.cmd
    }

    fn electronics_off(&self) -> bool {
        self.faults.active(FaultTag::PowerCycle) || self.faults.active(FaultTag::WheelReset)
    }

    /// Sets the command. Ignored (returns false) while the drive is off, in reset, or the
    /// command is not finite.
    pub fn command(&mut self, cmd: WheelCommand) -> bool {
        if !cmd.is_finite() || self.electronics_off() {
            return false;
        }
        let same_kind = std::mem::discriminant(&cmd) == std::mem::discriminant(&self.cmd);
        if !same_kind {
            self.integ = 0.0;
            self.ramp_started = false;
        }
        self.cmd = cmd;
        true
    }

    fn friction(&self, w: f64) -> f64 {
        let k = self.faults.friction_factor;
        let coul = self.c_coul_nm * (w / self.band_radps).clamp(-1.0, 1.0);
        -k * (coul + self.c_visc_nm_per_radps * w)
    }

    /// PI speed loop: motor torque demand to reach `w_ref` from `w`.
    fn speed_loop(&mut self, w_ref: f64, w: f64, dt: f64) -> f64 {
        let e = w_ref - w;
        let trial = self.j_kgm2 * (self.kp_per_s * e + self.ki_per_s2 * (self.integ + e * dt));
        if trial.abs() <= self.t_max_nm {
            self.integ += e * dt;
        }
        self.j_kgm2 * (self.kp_per_s * e + self.ki_per_s2 * self.integ)
    }

    /// Advances the wheel by `dt_ns` given the plant's current wheel momentum `h_nms`.
    pub fn step(&mut self, h_nms: f64, dt_ns: i64) -> WheelOutput {
        let dt = s_from_ns(dt_ns);
        let h = if h_nms.is_finite() { h_nms } else { 0.0 };
        let w = h / self.j_kgm2;
        let mut out = WheelOutput {
            tau_nm: 0.0,
            tau_motor_nm: 0.0,
            tau_friction_nm: 0.0,
            speed_meas_radps: self.quantize(w),
            speed_true_radps: w,
            mode: WheelMode::Idle,
            faults: self.faults.flags(),
            bit_error_rate: self.faults.bit_error_rate,
        };
        if dt <= 0.0 {
            return out;
        }
        if self.faults.active(FaultTag::WheelStuck) {
            // Seized bearing: the rotor is brought to rest relative to the body in this step.
            self.tau_motor_nm = 0.0;
            self.integ = 0.0;
            out.tau_friction_nm = -h / dt;
            out.tau_nm = out.tau_friction_nm;
            out.mode = WheelMode::Stuck;
            return out;
        }

        if self.faults.active(FaultTag::WheelHeld) {
            // The drive holds the speed: the motor cancels friction exactly, whatever the
            // command (the command is kept for when the fault clears).
            let tau_f = self.friction(w);
            self.integ = 0.0;
            self.tau_motor_nm = -tau_f;
            out.tau_motor_nm = -tau_f;
            out.tau_friction_nm = tau_f;
            out.mode = WheelMode::Held;
            return out;
        }

        // Friction, never reversing the wheel within the step.
        let mut tau_f = self.friction(w);
        if (tau_f * dt).abs() > h.abs() {
            tau_f = -h / dt;
        }

        // Drive electronics.
        let (tau_cmd, mode) = if self.electronics_off() {
            self.cmd = WheelCommand::Idle;
            self.integ = 0.0;
            self.tau_motor_nm = 0.0;
            (0.0, WheelMode::Off)
        } else {
            match self.cmd {
                WheelCommand::Idle => (0.0, WheelMode::Idle),
                WheelCommand::Brake => (-self.j_kgm2 * w / PASSIVE_BRAKE_TIME_S, WheelMode::Idle),
                WheelCommand::Torque { nm } => (nm, WheelMode::Torque),
                WheelCommand::Speed { radps } => {
                    let w_ref = radps.clamp(-self.w_max_radps, self.w_max_radps);
                    (self.speed_loop(w_ref, w, dt), WheelMode::Speed)
                }
                WheelCommand::Acceleration { radps2 } => {
                    if !self.ramp_started {
                        self.ramp_started = true;
                        self.ramp_ref = w;
                    }
                    self.ramp_ref =
                        (self.ramp_ref + radps2 * dt).clamp(-self.w_max_radps, self.w_max_radps);
                    let w_ref = self.ramp_ref;
                    (self.speed_loop(w_ref, w, dt), WheelMode::Acceleration)
                }
            }
        };
        let tau_cmd = tau_cmd.clamp(-self.t_max_nm, self.t_max_nm);
        let braking = mode == WheelMode::Idle && self.cmd == WheelCommand::Brake;
        if (mode == WheelMode::Idle && !braking) || mode == WheelMode::Off {
            self.tau_motor_nm = 0.0;
        } else if self.tau_m_s > 0.0 {
            // First-order motor lag, exact for a command held over the step.
            self.tau_motor_nm += (tau_cmd - self.tau_motor_nm) * (1.0 - (-dt / self.tau_m_s).exp());
        } else {
            self.tau_motor_nm = tau_cmd;
        }
        let mut tau_m = self.tau_motor_nm * self.faults.torque_fraction;
        // Momentum limit: keep h + (τ_m + τ_f) Δ within ±h_max.
        let hi = (self.h_max_nms - h) / dt - tau_f;
        let lo = (-self.h_max_nms - h) / dt - tau_f;
        tau_m = tau_m.clamp(lo, hi).clamp(-self.t_max_nm, self.t_max_nm);

        out.tau_motor_nm = tau_m;
        out.tau_friction_nm = tau_f;
        out.tau_nm = tau_m + tau_f;
        out.mode = mode;
        out
    }

    fn quantize(&self, w: f64) -> f64 {
        if self.quant_radps > 0.0 {
            (w / self.quant_radps).round() * self.quant_radps
        } else {
            w
        }
    }

    pub fn inject(&mut self, kind: FaultKind) -> Result<(), FaultError> {
        self.faults.inject(self.id, kind, 0.0).map(|_| ())
    }

    /// Clears a fault. After a reset or power cycle the wheel stays idle until commanded.
    pub fn clear(&mut self, tag: FaultTag) {
        self.faults.clear(tag);
    }
}
