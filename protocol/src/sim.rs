//! The simulator-control set: not part of the unit. It travels only in UDP frames with the
//! `SIM` flag, on the simulator's own control port, never on the unit's UART or CAN ids.
//! Group `0xE0`.
//!
//! Its command table (`message_set!`, at the end of this file) generates [`Op`], [`Command`],
//! [`Response`] and [`Message`], the same API as [`crate::unit`]'s.

use crate::types::FieldError;

wire_enum! {
    /// Run state of the simulation.
    pub enum RunState {
        /// Running (paced by the clock mode).
        Running = 0,
        /// Paused.
        Paused = 1,
        /// Executing a Step or RunUntil.
        Stepping = 2,
        /// Finished or stopped.
        Stopped = 3,
    }
}

wire_enum! {
    /// Clock mode of the step thread.
    pub enum ClockMode {
        /// Real time (absolute deadlines).
        Realtime = 0,
        /// Lock-step: advance only on Step/RunUntil.
        Lockstep = 1,
        /// As fast as possible.
        Fast = 2,
        /// K × real time (0.01 ≤ K ≤ 1000).
        Scaled = 3,
    }
}

wire_struct! {
    /// Clock mode and speed (5 bytes): `SetClockMode`.
    pub struct ClockSetting {
        /// Clock mode.
        mode: ClockMode = "",
        /// K of `Scaled` (× real time, 0.01–1000); senders write 0 for the other modes, receivers ignore it.
        speed: f32 = "",
    }
}

/// Smallest speed factor K of [`ClockMode::Scaled`].
pub const MIN_SPEED: f32 = 0.01;
/// Largest speed factor K of [`ClockMode::Scaled`].
pub const MAX_SPEED: f32 = 1000.0;

impl ClockSetting {
    /// Real time.
    pub const REALTIME: ClockSetting = ClockSetting::new(ClockMode::Realtime, 0.0);
    /// Lock-step.
    pub const LOCKSTEP: ClockSetting = ClockSetting::new(ClockMode::Lockstep, 0.0);
    /// As fast as possible.
    pub const FAST: ClockSetting = ClockSetting::new(ClockMode::Fast, 0.0);

    /// A setting (not checked: see [`ClockSetting::check`]).
    pub const fn new(mode: ClockMode, speed: f32) -> Self {
        Self { mode, speed }
    }

    /// K × real time (not checked).
    pub const fn scaled(k: f32) -> Self {
        Self::new(ClockMode::Scaled, k)
    }

    /// `Scaled`: `speed` in [`MIN_SPEED`]–[`MAX_SPEED`] (offset 1); other modes: any
    /// (ignored).
    pub fn check(&self) -> core::result::Result<(), FieldError> {
        if self.mode == ClockMode::Scaled && !(MIN_SPEED..=MAX_SPEED).contains(&self.speed) {
            return Err(FieldError::at(1));
        }
        Ok(())
    }

    /// The speed factor [`SimStatus::speed`] reports: 1 in real time, K when scaled, 0 when
    /// fast or lock-step.
    pub fn factor(&self) -> f32 {
        match self.mode {
            ClockMode::Realtime => 1.0,
            ClockMode::Scaled => self.speed,
            ClockMode::Fast | ClockMode::Lockstep => 0.0,
        }
    }
}

impl SpeedFactor {
    /// What `SetSpeed(K)` means (SPEC §7): K = 0 is [`ClockSetting::FAST`], K = 1
    /// [`ClockSetting::REALTIME`], any other K in [`MIN_SPEED`]–[`MAX_SPEED`]
    /// `Scaled` K; anything else is out of range (offset 0).
    pub fn clock_setting(&self) -> core::result::Result<ClockSetting, FieldError> {
        let k = self.factor;
        if k == 0.0 {
            Ok(ClockSetting::FAST)
        } else if k == 1.0 {
            Ok(ClockSetting::REALTIME)
        } else if (MIN_SPEED..=MAX_SPEED).contains(&k) {
            Ok(ClockSetting::scaled(k))
        } else {
            Err(FieldError::at(0))
        }
    }

    /// `factor` 0 or 0.01–1000 (offset 0).
    pub fn check(&self) -> core::result::Result<(), FieldError> {
        self.clock_setting().map(|_| ())
    }
}

impl Command {
    /// The crate-checkable ranges of this request's parameters (SPEC §6.4): `SetClockMode`
    /// and `SetSpeed`; `Ok` for the others (the fault parameters of `InjectFault` are the
    /// simulator's to check, §7).
    pub fn check(&self) -> core::result::Result<(), FieldError> {
        match self {
            Command::SetClockMode(c) => c.check(),
            Command::SetSpeed(s) => s.check(),
            _ => Ok(()),
        }
    }
}

wire_enum! {
    /// Device classes a fault can name.
    pub enum DeviceKind {
        /// Gyro (index 0 = gyro 1, 1 = gyro 2).
        Gyro = 1,
        /// Magnetometer.
        Magnetometer = 2,
        /// Star tracker.
        StarTracker = 3,
        /// Reaction wheel (index 0/1/2 = X/Y/Z).
        ReactionWheel = 4,
        /// Magnetorquer (index 0/1/2 = X/Y/Z).
        Magnetorquer = 5,
        /// The iADCS unit itself (its host link).
        Unit = 6,
        /// Accelerometer.
        Accelerometer = 7,
        /// Sun sensor (index 0–5).
        SunSensor = 8,
    }
}

wire_enum! {
    /// Fault kinds, grouped by the high nibble of the value (0x0_ sensors and links, 0x1_
    /// wheels, 0x2_ magnetorquers, 0x3_ star tracker, 0x4_ the unit); `params` of
    /// [`FaultSpec`] per kind (unused ones 0):
    pub enum FaultKind {
        /// Output stuck: p0..p2 = the value (device units; p3 = 1: stuck at the last output instead).
        StuckOutput = 1,
        /// Frame frozen: the last frame repeats (time stamps too).
        FrozenFrame = 2,
        /// Bias step: p0..p2 added to the output (SI: rad/s, T, rad).
        BiasStep = 3,
        /// Noise × k: p0 = k.
        NoiseScale = 4,
        /// Dropout: no frames.
        Dropout = 5,
        /// Intermittent dropout: p0 = probability of dropping each frame (0–1).
        IntermittentDropout = 6,
        /// Bit flips on the wire: p0 = probability per byte (0–1).
        BitFlips = 7,
        /// Extra latency: p0 = seconds.
        ExtraLatency = 8,
        /// Gyro saturation: p0 = new limit, rad/s.
        GyroSaturation = 9,
        /// Wheel stuck (speed held at its current value).
        WheelStuck = 0x10,
        /// Wheel torque loss: p0 = fraction of torque lost (0–1).
        WheelTorqueLoss = 0x11,
        /// Wheel friction × k: p0 = k.
        WheelFrictionScale = 0x12,
        /// Wheel reset (speed loop restarts from rest).
        WheelReset = 0x13,
        /// Magnetorquer stuck on: p0 = dipole, A·m².
        MtqStuckOn = 0x20,
        /// Magnetorquer open circuit (no dipole).
        MtqOpen = 0x21,
        /// Star tracker never acquires (lost in space forever).
        StNeverAcquires = 0x30,
        /// Star tracker loses track (p0 = seconds to re-acquire; 0 = as configured).
        StLosesTrack = 0x31,
        /// Star tracker outputs a wrong solution: p0 = error angle, rad, about axis p1..p3.
        StWrongSolution = 0x32,
        /// Unit reset (software reset: registers to defaults).
        UnitReset = 0x40,
        /// Unit power cycle: p0 = seconds off.
        UnitPowerCycle = 0x41,
    }
}

wire_struct! {
    /// Simulation status (32 bytes).
    pub struct SimStatus {
        /// Run state.
        state: RunState = "",
        /// Clock mode.
        clock: ClockMode = "",
        /// Simulation time since the scenario epoch.
        t_ns: u64 = "ns",
        /// Steps taken.
        steps: u64 = "",
        /// Speed factor: 1 realtime, K scaled, 0 fast and lockstep.
        speed: f32 = "",
        /// Step-deadline overruns.
        overruns: u32 = "",
        /// Active faults.
        active_faults: u16 = "",
        /// Frames dropped as malformed on all links.
        link_errors: u32 = "",
    }
}

wire_struct! {
    /// Step N (4 bytes).
    pub struct StepCount {
        /// Steps to take.
        steps: u32 = "",
    }
}

wire_struct! {
    /// Run until a simulation time (8 bytes).
    pub struct SimTime {
        /// Simulation time since the scenario epoch.
        t_ns: u64 = "ns",
    }
}

wire_struct! {
    /// Speed factor (4 bytes).
    pub struct SpeedFactor {
        /// × real time: 0 = fast, 1 = realtime, else scaled (0.01–1000).
        factor: f32 = "",
    }
}

wire_struct! {
    /// A fault to inject (35 bytes).
    pub struct FaultSpec {
        /// Device class.
        device: DeviceKind = "",
        /// Device index within its class.
        index: u8 = "",
        /// Fault kind.
        kind: FaultKind = "",
        /// Start time (simulation time); 0 = now.
        start_ns: u64 = "ns",
        /// Duration; 0 = until cleared.
        duration_ns: u64 = "ns",
        /// Kind-specific parameters (see [`FaultKind`]).
        params: [f32; 4] = "",
    }
}

wire_struct! {
    /// Handle of an injected fault (2 bytes); 0xFFFF in ClearFault = all faults.
    pub struct FaultHandle {
        /// Fault id.
        id: u16 = "",
    }
}

wire_struct! {
    /// Take a snapshot (4 bytes).
    pub struct SnapshotRequest {
        /// Caller's tag, echoed back.
        tag: u32 = "",
    }
}

wire_struct! {
    /// Snapshot taken (20 bytes).
    pub struct SnapshotInfo {
        /// The caller's tag.
        tag: u32 = "",
        /// Simulation time of the snapshot.
        t_ns: u64 = "ns",
        /// Step count at the snapshot.
        steps: u64 = "",
    }
}

wire_struct! {
    /// The step thread's timing (56 bytes): wall time since the run started and the
    /// lateness of its paced steps (all 0 before the first paced step).
    pub struct Timing {
        /// Wall time since the first step was allowed.
        wall_ns: u64 = "ns",
        /// Paced steps measured.
        samples: u64 = "",
        /// Median lateness.
        p50_ns: u64 = "ns",
        /// 99th percentile lateness.
        p99_ns: u64 = "ns",
        /// 99.9th percentile lateness.
        p999_ns: u64 = "ns",
        /// Largest lateness.
        max_ns: u64 = "ns",
        /// Deadline resynchronisations (a step so late that pacing restarted from now).
        resyncs: u32 = "",
        /// Outputs and events the step thread dropped on a full queue.
        dropped: u32 = "",
    }
}

wire_struct! {
    /// Which link's counters to read (1 byte): 0 unit UDP, 1 control UDP, 2 UART, 3 CAN.
    pub struct LinkSelect {
        /// Link number.
        link: u8 = "",
    }
}

wire_struct! {
    /// A link's cumulative counters (130 bytes).
    pub struct LinkCounters {
        /// Link number (as requested).
        link: u8 = "",
        /// 1 when the daemon serves this link.
        present: u8 = "",
        /// Frames received (intact or not).
        frames_in: u64 = "",
        /// Bytes received.
        bytes_in: u64 = "B",
        /// Frames sent.
        frames_out: u64 = "",
        /// Bytes sent.
        bytes_out: u64 = "B",
        /// Frames dropped for a bad CRC.
        crc_errors: u64 = "",
        /// Requests with an unknown command ID (answered UnknownCommand).
        unknown_ids: u64 = "",
        /// Frames dropped as malformed (framing: length, version, flags, stuffing).
        malformed: u64 = "",
        /// Requests refused for their payload (wrong length, value out of range).
        bad_payload: u64 = "",
        /// Messages of a kind the daemon does not take.
        wrong_kind: u64 = "",
        /// Messages of the other set on this port.
        wrong_set: u64 = "",
        /// Requests dropped on a full step-thread queue.
        queue_drops: u64 = "",
        /// Frames that could not be sent.
        send_errors: u64 = "",
        /// ISO-TP receptions abandoned.
        isotp_timeouts: u64 = "",
        /// Distinct peers seen.
        peers_seen: u64 = "",
        /// Times the link went down (peer vanished, device unplugged, interface down).
        link_down: u64 = "",
        /// Frames the capture could not keep (its queue full).
        capture_drops: u64 = "",
    }
}

wire_struct! {
    /// Active faults of every device (44 bytes): one bit per fault kind the device holds.
    pub struct ActiveFaults {
        /// Gyro 1, gyro 2, magnetometer, star tracker, MTQ X, Y, Z, RW X, Y, Z: the
        /// simulator's fault-slot bits (its recorder names them).
        flags: [u32; 10] = "",
        /// Live faults injected through `InjectFault` and not yet ended.
        live: u32 = "",
    }
}

wire_struct! {
    /// The attitude at a glance (9 bytes): the unit's mode, the true body rate and the unit's
    /// pointing error, as the step thread last published them.
    pub struct AdcsSummary {
        /// The unit's operation mode (a unit-set `OperationMode` value, §6).
        mode: u8 = "",
        /// |ω|, the magnitude of the true body rate (the plant's, not the unit's estimate).
        omega_radps: f32 = "rad/s",
        /// The unit's own pointing error estimate (0 while no pointing mode is engaged).
        pointing_error_rad: f32 = "rad",
    }
}

/// Handle value of ClearFault that clears every fault.
pub const ALL_FAULTS: u16 = 0xFFFF;

message_set! {
    /// Simulation status.
    (0xE0, 0x01) GetStatus -> SimStatus;
    /// Pause.
    (0xE0, 0x02) Pause;
    /// Resume.
    (0xE0, 0x03) Resume;
    /// Take N steps, then pause.
    (0xE0, 0x04) Step(StepCount);
    /// Run until a simulation time, then pause.
    (0xE0, 0x05) RunUntil(SimTime);
    /// Set the speed factor (0 fast, 1 realtime, K scaled).
    (0xE0, 0x06) SetSpeed(SpeedFactor);
    /// Set the clock mode.
    (0xE0, 0x07) SetClockMode(ClockSetting);
    /// Stop the run (flush and exit, as at the end of its duration).
    (0xE0, 0x08) Stop;
    /// The step thread's timing and lateness.
    (0xE0, 0x09) GetTiming -> Timing;
    /// A link's counters.
    (0xE0, 0x0A) GetLinkCounters(LinkSelect) -> LinkCounters;
    /// Every device's active faults.
    (0xE0, 0x0B) GetActiveFaults -> ActiveFaults;
    /// The unit's mode, |ω| and pointing error.
    (0xE0, 0x0C) GetAdcs -> AdcsSummary;
    /// Inject a fault.
    (0xE0, 0x10) InjectFault(FaultSpec) -> FaultHandle;
    /// Clear a fault (or all).
    (0xE0, 0x11) ClearFault(FaultHandle);
    /// Snapshot the state into the recording.
    (0xE0, 0x20) Snapshot(SnapshotRequest) -> SnapshotInfo;
}
