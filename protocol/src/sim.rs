//! The simulator-control set: not part of the unit. It travels only in UDP frames with the
//! `SIM` flag, on the simulator's own control port, never on the unit's UART or CAN ids.
//! Group `0xE0`.
//!
//! Its command table (`message_set!`, at the end of this file) generates [`Op`], [`Command`],
//! [`Response`] and [`Message`], the same API as [`crate::unit`]'s.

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
        /// k × real time.
        Scaled = 3,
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
    /// Fault kinds; `params` of [`FaultSpec`] per kind (unused ones 0):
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
        WheelStuck = 16,
        /// Wheel torque loss: p0 = fraction of torque lost (0–1).
        WheelTorqueLoss = 17,
        /// Wheel friction × k: p0 = k.
        WheelFrictionScale = 18,
        /// Wheel reset (speed loop restarts from rest).
        WheelReset = 19,
        /// Magnetorquer stuck on: p0 = dipole, A·m².
        MtqStuckOn = 32,
        /// Magnetorquer open circuit (no dipole).
        MtqOpen = 33,
        /// Star tracker never acquires (lost in space forever).
        StNeverAcquires = 48,
        /// Star tracker loses track (p0 = seconds to re-acquire; 0 = as configured).
        StLosesTrack = 49,
        /// Star tracker outputs a wrong solution: p0 = error angle, rad, about axis p1..p3.
        StWrongSolution = 50,
        /// Unit reset (software reset: registers to defaults).
        UnitReset = 64,
        /// Unit power cycle: p0 = seconds off.
        UnitPowerCycle = 65,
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
        /// Speed factor (× real time; 0 = as fast as possible).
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
        /// × real time; 0 = as fast as possible.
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
    /// Set the speed factor.
    (0xE0, 0x06) SetSpeed(SpeedFactor);
    /// Inject a fault.
    (0xE0, 0x10) InjectFault(FaultSpec) -> FaultHandle;
    /// Clear a fault (or all).
    (0xE0, 0x11) ClearFault(FaultHandle);
    /// Snapshot the state into the recording.
    (0xE0, 0x20) Snapshot(SnapshotRequest) -> SnapshotInfo;
}
