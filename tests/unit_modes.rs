//! The emulated iADCS-100's operation modes (SPEC `OperationMode`, src/unit/firmware.rs): the
//! whole mode-transition table, `Stop` of each loop mode, the status and control registers
//! each mode gives, the `ModeWindow` semantics (armed, running, stopped), and the Detumbling
//! mode's B-dot law checked number for number against the field the unit reports, with the
//! simulated magnetometer and with HIL fields.

mod common;

use adcs_hil::devices::reaction_wheel::WheelCommand;
use adcs_hil::unit::DetumblePhase;
use common::unit::*;
use iadcs_protocol::unit::{
    control_error, control_status, status, BdotGain, Command, Command as C, Dipoles, MagField,
    ModeWindow, OperationMode as M, Response, RwSpeeds, StartStop, SunActuator, SunPointing,
    TargetPointing,
};
use iadcs_protocol::{ErrorCode, ErrorReply};
use nalgebra::Vector3;

const MODES: [M; 7] = [
    M::Idle,
    M::Safe,
    M::Measurement,
    M::Detumbling,
    M::SunPointing,
    M::TargetPointing,
    M::NadirPointing,
];

/// Whether the unit accepts entering `to` (column) from `from` (row), MODES order: Safe is
/// left only for Idle (and re-entered); everything else is accepted (firmware `may_enter`).
const ACCEPT: [[bool; 7]; 7] = {
    const T: bool = true;
    const F: bool = false;
    [
        //      Idle Safe Meas Det  Sun  Tgt  Nadir      from
        [T, T, T, T, T, T, T], // Idle
        [T, T, F, F, F, F, F], // Safe
        [T, T, T, T, T, T, T], // Measurement
        [T, T, T, T, T, T, T], // Detumbling
        [T, T, T, T, T, T, T], // Sun pointing
        [T, T, T, T, T, T, T], // Target pointing
        [T, T, T, T, T, T, T], // Nadir pointing
    ]
};

fn has_loop(m: M) -> bool {
    matches!(
        m,
        M::Detumbling | M::SunPointing | M::TargetPointing | M::NadirPointing
    )
}

fn pointing(m: M) -> bool {
    matches!(m, M::SunPointing | M::TargetPointing | M::NadirPointing)
}

fn window(start: StartStop, start_ms: u64, stop_ms: u64) -> ModeWindow {
    ModeWindow {
        start,
        start_ms,
        stop_ms,
    }
}

const Q_HOLD: [f32; 4] = [0.5, 0.5, 0.5, 0.5];

/// The command that enters `m` now (a loop mode's `Start`, or its `Stop` with `start` =
/// `Stop`), in the window `start_ms`…`stop_ms`.
fn mode_cmd(m: M, start: StartStop, start_ms: u64, stop_ms: u64) -> Command {
    let w = window(start, start_ms, stop_ms);
    match m {
        M::Idle => C::ModeIdle,
        M::Safe => C::ModeSafe,
        M::Measurement => C::ModeMeasurement,
        M::Detumbling => C::ModeDetumbling(w),
        M::NadirPointing => C::ModeNadirPointing(w),
        M::SunPointing => C::ModeSunPointing(SunPointing {
            start,
            start_ms,
            stop_ms,
            actuator: SunActuator::Rw,
            target_sun_b: [0.0, 0.0, 1.0],
        }),
        M::TargetPointing => C::ModeTargetPointing(TargetPointing {
            start,
            start_ms,
            stop_ms,
            q_start_i: Q_HOLD,
            q_stop_i: Q_HOLD,
        }),
    }
}

fn enter(m: M) -> Command {
    mode_cmd(m, StartStop::Start, 0, 0)
}

fn not_in(m: M) -> ErrorReply {
    ErrorReply::new(ErrorCode::NotAllowedInMode, m as u16)
}

fn plant_mtq(u: &Unit) -> [f64; 3] {
    u.sim.last_sample().unwrap().mtq_cmd_am2
}

fn plant_wheels(u: &Unit) -> [WheelCommand; 3] {
    u.sim.last_sample().unwrap().wheel_cmd
}

const DIRECT_MTQ: [i16; 3] = [100, -100, 50];
const DIRECT_MTQ_AM2: [f64; 3] = [0.1, -0.1, 0.05];

/// A tumbling PicSat in mode `from`, entered from Idle after direct actuator commands there
/// (rods at [`DIRECT_MTQ`], wheels at 500 rpm), two steps in.
fn unit_in(from: M) -> Unit {
    let mut u = Unit::new();
    u.step();
    u.ack(C::SetDipoleAllMtqs(Dipoles { ma_m2: DIRECT_MTQ }));
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [500; 3] }));
    u.step();
    if from != M::Idle {
        u.ack(enter(from));
    }
    u.steps(2);
    assert_eq!(u.status() & status::MODE_MASK, from as u32);
    u
}

/// The registers a unit in `mode` shows after a step (tumbling: no star-tracker solution).
#[track_caller]
fn assert_registers(u: &mut Unit, mode: M, what: &str) {
    let s = u.standard();
    assert_eq!(
        s.status & status::MODE_MASK,
        mode as u32,
        "{what}: mode bits"
    );
    assert_eq!(
        s.status & status::CONTROL_ACTIVE != 0,
        has_loop(mode),
        "{what}: status bit 12 (status {:#x})",
        s.status
    );
    assert_eq!(
        s.control_status & control_status::DETUMBLE != 0,
        mode == M::Detumbling,
        "{what}: control status bit 0 ({:#x})",
        s.control_status
    );
    assert_eq!(
        s.control_status & control_status::ARMED,
        0,
        "{what}: not armed"
    );
    // a pointing mode cannot engage without a star-tracker solution (the tumble)
    assert_eq!(
        s.status & status::WAITING_FOR_ST != 0,
        pointing(mode),
        "{what}: status bit 13 (status {:#x})",
        s.status
    );
    assert_eq!(
        s.control_error & control_error::NO_ST_SOLUTION != 0,
        pointing(mode),
        "{what}: control error bit 0 ({:#x})",
        s.control_error
    );
    if !has_loop(mode) {
        assert_eq!(s.control_status, 0, "{what}: no loop, no control status");
        assert_eq!(s.control_error, 0, "{what}: no loop, no control error");
    }
}

#[test]
fn the_mode_transition_table() {
    let mut n = 0;
    for (i, &from) in MODES.iter().enumerate() {
        for (j, &to) in MODES.iter().enumerate() {
            let what = format!("{from:?} → {to:?}");
            let mut u = unit_in(from);
            let r = u.send(enter(to));
            let accepted = ACCEPT[i][j];
            if accepted {
                assert_eq!(r, Ok(Response::Ack(enter(to).id())), "{what}");
            } else {
                assert_eq!(r, Err(not_in(from)), "{what}: refused with the mode");
            }
            u.steps(2);
            let now = if accepted { to } else { from };
            assert_registers(&mut u, now, &what);
            if accepted && matches!(to, M::Idle | M::Safe) {
                // entering Idle or Safe switches the actuators off
                assert_eq!(plant_mtq(&u), [0.0; 3], "{what}: rods off");
                assert_eq!(
                    plant_wheels(&u),
                    [WheelCommand::Idle; 3],
                    "{what}: wheels off"
                );
                let rods = match u.send(C::GetDipoleAllMtqs) {
                    Ok(Response::GetDipoleAllMtqs(d)) => d.ma_m2,
                    r => panic!("{r:?}"),
                };
                assert_eq!(rods, [0; 3], "{what}: the reported targets");
            }
            if now == M::Measurement {
                if has_loop(from) {
                    assert_eq!(plant_mtq(&u), [0.0; 3], "{what}: the loop's rods off");
                } else {
                    assert_eq!(plant_mtq(&u), DIRECT_MTQ_AM2, "{what}: direct rods kept");
                }
            }
            if !accepted && from == M::Safe {
                assert_eq!(plant_mtq(&u), [0.0; 3], "{what}: Safe keeps them off");
            }
            n += 1;
        }
    }
    assert_eq!(n, 49);
}

#[test]
fn stop_is_accepted_only_for_the_running_mode() {
    for &lp in MODES.iter().filter(|m| has_loop(**m)) {
        for &from in &MODES {
            let what = format!("Stop {lp:?} in {from:?}");
            let mut u = unit_in(from);
            let stop = mode_cmd(lp, StartStop::Stop, 0, 0);
            let r = u.send(stop);
            u.steps(2);
            if from == lp {
                assert_eq!(r, Ok(Response::Ack(stop.id())), "{what}");
                assert_registers(&mut u, M::Idle, &what);
                assert_eq!(plant_mtq(&u), [0.0; 3], "{what}: rods off");
                assert_eq!(
                    plant_wheels(&u),
                    [WheelCommand::Idle; 3],
                    "{what}: wheels off"
                );
            } else {
                assert_eq!(r, Err(not_in(from)), "{what}");
                assert_registers(&mut u, from, &what);
            }
        }
    }
}

/// Re-entering the running loop mode restarts nothing it should not: the mode, its loop and
/// its registers stay.
#[test]
fn re_entering_a_loop_mode_keeps_it_running() {
    for &m in MODES.iter().filter(|m| has_loop(**m)) {
        let mut u = unit_in(m);
        u.ack(enter(m));
        u.steps(2);
        assert_registers(&mut u, m, &format!("{m:?} again"));
    }
}

/// Start time ahead: the mode is armed (control status bit 4, no loop, actuators off and
/// owned) until `start_ms`, its loop runs from the step at `start_ms`, and at `stop_ms` the
/// unit returns to Idle with its torquers at 0.
#[test]
fn a_mode_window_arms_runs_and_returns_to_idle() {
    let mut u = Unit::new();
    u.step();
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [500; 3] }));
    u.step();
    let now_ms = u.clock_ms();
    let (start_ms, stop_ms) = (now_ms + 2000, now_ms + 6000);
    let start_ns = u.now_ns() + 2_000_000_000;
    let stop_ns = u.now_ns() + 6_000_000_000;
    u.ack(C::ModeDetumbling(window(
        StartStop::Start,
        start_ms,
        stop_ms,
    )));
    let mut first_loop_step = None;
    let mut actuated = false;
    while u.now_ns() < stop_ns + 1_000_000_000 {
        u.step();
        let t = u.sim.last_sample().unwrap().t.as_ns(); // the step the unit's software ran in
        let now = u.now_ns();
        let s = u.standard();
        let what = format!("step at {} ms", (t - start_ns) / 1_000_000);
        if t < start_ns {
            assert_eq!(s.status & status::MODE_MASK, M::Detumbling as u32, "{what}");
            assert_eq!(s.control_status, control_status::ARMED, "{what}: armed");
            assert_eq!(plant_mtq(&u), [0.0; 3], "{what}: rods off while armed");
            if now < start_ns {
                assert_eq!(s.status & status::CONTROL_ACTIVE, 0, "{what}: no loop yet");
            }
            // owned while armed: direct torquer commands are refused
            assert_eq!(u.send(C::StopAllMtqs), Err(not_in(M::Detumbling)), "{what}");
        } else if t < stop_ns {
            first_loop_step.get_or_insert(t);
            assert_eq!(s.control_status & control_status::ARMED, 0, "{what}");
            assert_ne!(
                s.control_status & control_status::DETUMBLE,
                0,
                "{what}: B-dot runs"
            );
            if now < stop_ns {
                assert_ne!(
                    s.status & status::CONTROL_ACTIVE,
                    0,
                    "{what}: status bit 12"
                );
            }
            actuated |= plant_mtq(&u) != [0.0; 3];
            // Detumbling owns only the torquers: the wheels keep their direct command
            assert!(
                matches!(plant_wheels(&u)[0], WheelCommand::Speed { .. }),
                "{what}"
            );
        } else {
            assert_eq!(
                s.status & status::MODE_MASK,
                M::Idle as u32,
                "{what}: back to Idle"
            );
            assert_eq!(s.status & status::CONTROL_ACTIVE, 0, "{what}");
            assert_eq!(s.control_status, 0, "{what}");
            assert_eq!(plant_mtq(&u), [0.0; 3], "{what}: torquers at 0");
            assert_eq!(
                plant_wheels(&u),
                [WheelCommand::Idle; 3],
                "{what}: wheels off"
            );
            let rods = match u.send(C::GetDipoleAllMtqs) {
                Ok(Response::GetDipoleAllMtqs(d)) => d.ma_m2,
                r => panic!("{r:?}"),
            };
            assert_eq!(rods, [0; 3], "{what}");
        }
    }
    assert_eq!(
        first_loop_step,
        Some(start_ns),
        "the loop starts at start_ms"
    );
    assert!(actuated, "the B-dot commanded the rods within the window");
}

/// A pointing mode armed owns the wheels too: they are off until the start; the window's end
/// returns the unit to Idle with every actuator off.
#[test]
fn an_armed_pointing_mode_holds_the_wheels_off() {
    for m in [M::NadirPointing, M::SunPointing, M::TargetPointing] {
        let mut u = Unit::new();
        u.step();
        u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [500; 3] }));
        u.step();
        let now_ms = u.clock_ms();
        let start_ns = u.now_ns() + 1_000_000_000;
        let stop_ns = u.now_ns() + 3_000_000_000;
        u.ack(mode_cmd(m, StartStop::Start, now_ms + 1000, now_ms + 3000));
        u.step();
        let s = u.standard();
        assert_eq!(s.status & status::MODE_MASK, m as u32);
        assert_eq!(
            s.control_status & control_status::ARMED,
            control_status::ARMED
        );
        assert_eq!(s.status & status::CONTROL_ACTIVE, 0);
        assert_eq!(plant_wheels(&u), [WheelCommand::Idle; 3], "{m:?} armed");
        assert_eq!(
            u.send(C::SetSpeedAllRws(RwSpeeds { rpm: [1; 3] })),
            Err(not_in(m))
        );
        u.run_to_ns(start_ns + 200_000_000);
        let s = u.standard();
        assert_eq!(s.control_status & control_status::ARMED, 0, "{m:?} started");
        assert_ne!(s.status & status::CONTROL_ACTIVE, 0, "{m:?} started");
        u.run_to_ns(stop_ns + 200_000_000);
        let s = u.standard();
        assert_eq!(
            s.status & status::MODE_MASK,
            M::Idle as u32,
            "{m:?} stopped"
        );
        assert_eq!(
            s.status & (status::CONTROL_ACTIVE | status::WAITING_FOR_ST),
            0
        );
        assert_eq!(plant_mtq(&u), [0.0; 3]);
        assert_eq!(plant_wheels(&u), [WheelCommand::Idle; 3]);
    }
}

/// A start time already past starts the loop now.
#[test]
fn a_start_time_in_the_past_starts_now() {
    let mut u = Unit::new();
    u.steps(20);
    let past = u.clock_ms() - 1500;
    u.ack(C::ModeDetumbling(window(StartStop::Start, past, 0)));
    u.step();
    let s = u.standard();
    assert_eq!(s.control_status & control_status::ARMED, 0);
    assert_ne!(s.control_status & control_status::DETUMBLE, 0);
    assert_ne!(s.status & status::CONTROL_ACTIVE, 0);
}

/// The reported targets after a loop ends (`Stop` or the window's end) are the rods' real
/// targets: 0, as the plant has them.
#[test]
fn a_loop_that_ends_leaves_no_stale_rod_target() {
    let mut stale = Vec::new();
    for by_window in [false, true] {
        let mut u = Unit::new();
        u.step();
        u.ack(C::SetDipoleAllMtqs(Dipoles { ma_m2: DIRECT_MTQ }));
        u.step();
        let stop_ms = if by_window { u.clock_ms() + 3000 } else { 0 };
        u.ack(C::ModeDetumbling(window(StartStop::Start, 0, stop_ms)));
        u.run_s(2.5);
        if by_window {
            u.run_s(1.0);
        } else {
            u.ack(C::ModeDetumbling(window(StartStop::Stop, 0, 0)));
        }
        u.step();
        let what = if by_window { "window end" } else { "Stop" };
        assert_eq!(u.status() & status::MODE_MASK, M::Idle as u32, "{what}");
        assert_eq!(plant_mtq(&u), [0.0; 3], "{what}: the rods are off");
        let rods = match u.send(C::GetDipoleAllMtqs) {
            Ok(Response::GetDipoleAllMtqs(d)) => d.ma_m2,
            r => panic!("{r:?}"),
        };
        u.ack(C::SuspendAllMtqs);
        u.ack(C::ResumeAllMtqs);
        u.step();
        if (rods, plant_mtq(&u)) != ([0; 3], [0.0; 3]) {
            stale.push((what, rods, plant_mtq(&u)));
        }
    }
    assert!(
        stale.is_empty(),
        "(how it ended, reported targets, the rods after a resume): {stale:?}"
    );
}

// ------------------------------------------------------------------------------- B-dot

/// One B-dot sample as the unit's Detumbling took it: the reported magnetometer frame of the
/// step where the cycle left its sampling phase.
#[derive(Debug, Clone, Copy)]
struct BdotSample {
    b_t: [f64; 3],
    t_ns: i64,
    /// The loop's rod command from that step, A·m².
    m_am2: [f64; 3],
    /// `GetDipoleAllMtqs` right after the step, mA·m².
    reported_ma_m2: [i16; 3],
}

/// The proportional B-dot law (paper eq. 14) from two samples: m = −k (B₂ − B₁)/Δt, each
/// rod clipped at its maximum.
fn bdot(k: [f64; 3], m_max: [f64; 3], a: &BdotSample, b: &BdotSample) -> [f64; 3] {
    let dt = adcs_hil::time::SimTime::from_ns(b.t_ns).as_seconds()
        - adcs_hil::time::SimTime::from_ns(a.t_ns).as_seconds();
    [0, 1, 2].map(|i| {
        let m = -k[i] * ((b.b_t[i] - a.b_t[i]) / dt);
        if m > m_max[i] {
            m_max[i]
        } else if m < -m_max[i] {
            -m_max[i]
        } else {
            m
        }
    })
}

/// Runs Detumbling (already commanded) for `cycles` B-dot cycles and returns each cycle's
/// sample; `between(u, n)` runs after the n-th sample (n = 1, 2, …).
fn run_bdot(
    u: &mut Unit,
    cycles: usize,
    mut between: impl FnMut(&mut Unit, usize),
) -> Vec<BdotSample> {
    let mut out = Vec::new();
    let mut prev = u.sim.detumble().map_or(DetumblePhase::Relax, |d| d.phase());
    let period_ns = (u.config.unit.detumble.control_period_s * 1e9).round() as i64;
    let end = u.now_ns() + (cycles as i64 + 1) * period_ns;
    while out.len() < cycles && u.now_ns() < end {
        u.step();
        let phase = u.sim.detumble().expect("in Detumbling").phase();
        if phase == DetumblePhase::Actuate && prev != DetumblePhase::Actuate {
            let mag = u.sim.unit().view().unwrap().magnetometer;
            assert!(mag.valid && mag.fresh, "the sample is a fresh, valid frame");
            // the reported field is the one the loop used
            let tm = match u.send(C::GetMagneticTm) {
                Ok(Response::GetMagneticTm(m)) => m,
                r => panic!("{r:?}"),
            };
            let b = mag.value.b_m_t;
            assert_eq!(tm.measured_ut, [0, 1, 2].map(|i| (b[i] * 1e6) as f32));
            assert_eq!(tm.time_ms, u.clock_ms_at(mag.t_meas.as_ns()));
            let reported = match u.send(C::GetDipoleAllMtqs) {
                Ok(Response::GetDipoleAllMtqs(d)) => d.ma_m2,
                r => panic!("{r:?}"),
            };
            out.push(BdotSample {
                b_t: [b.x, b.y, b.z],
                t_ns: mag.t_meas.as_ns(),
                m_am2: u.sim.unit().loop_mtq_am2(),
                reported_ma_m2: reported,
            });
            let m = u.sim.unit().loop_mtq_am2();
            assert_eq!(plant_mtq(u), m, "the plant gets the loop's command");
            between(u, out.len());
        }
        prev = phase;
    }
    assert_eq!(out.len(), cycles, "one sample per cycle");
    out
}

fn rod_limits(u: &Unit) -> [f64; 3] {
    let d = &u.config.devices;
    [
        d.mtq_x.max_dipole_am2,
        d.mtq_y.max_dipole_am2,
        d.mtq_z.max_dipole_am2,
    ]
}

#[track_caller]
fn assert_law(k: [f64; 3], m_max: [f64; 3], s: &[BdotSample]) {
    assert_eq!(s[0].m_am2, [0.0; 3], "the first sample has no derivative");
    assert_eq!(s[0].reported_ma_m2, [0; 3]);
    for n in 1..s.len() {
        let m = bdot(k, m_max, &s[n - 1], &s[n]);
        for i in 0..3 {
            assert!(
                (s[n].m_am2[i] - m[i]).abs() <= 1e-12,
                "cycle {n} rod {i}: commanded {:?}, the law gives {m:?}",
                s[n].m_am2
            );
            assert_eq!(
                i32::from(s[n].reported_ma_m2[i]),
                (m[i] * 1e3).round() as i32,
                "cycle {n} rod {i}: GetDipoleAllMtqs in mA·m²"
            );
        }
    }
}

/// The Detumbling mode on the tumbling PicSat commands exactly the proportional B-dot of the
/// field it reports (PicSat's magnetometer and rods are along S, so the reported frame is
/// the law's), with PicSat's gain (which clips on some axes) and with a lower one.
#[test]
fn detumbling_commands_the_bdot_law_for_the_reported_field() {
    let mut u = Unit::new();
    assert_eq!(
        u.config.devices.magnetometer.mount_q_sensor_s,
        [1.0, 0.0, 0.0, 0.0],
        "the magnetometer frame is S"
    );
    let k = u.config.unit.detumble.bdot_gain_am2s_per_t;
    let m_max = rod_limits(&u);
    u.step();
    u.ack(C::ModeDetumbling(window(StartStop::Start, 0, 0)));
    let s = run_bdot(&mut u, 6, |_, _| {});
    assert_law(k, m_max, &s);
    let first = s[1].m_am2;
    assert!(
        first.iter().any(|m| *m != 0.0),
        "the first command acts: {first:?}"
    );
    // Δt is the control period
    for w in s.windows(2) {
        assert_eq!(w[1].t_ns - w[0].t_ns, 1_000_000_000);
    }
    let clipped = s[1..]
        .iter()
        .any(|x| (0..3).any(|i| x.m_am2[i].abs() == m_max[i]));
    assert!(
        clipped,
        "PicSat's gain saturates a rod on the tip-off: {s:?}"
    );

    // a gain that does not saturate: the law exactly, restarted from the next sample
    let mut u = Unit::new();
    u.step();
    u.ack(C::SetBdotGain(BdotGain { gain: 2e4 }));
    u.ack(C::ModeDetumbling(window(StartStop::Start, 0, 0)));
    let s = run_bdot(&mut u, 5, |_, _| {});
    assert_law([2e4; 3], m_max, &s);
    assert!(s[1..]
        .iter()
        .all(|x| (0..3).all(|i| x.m_am2[i].abs() < m_max[i])));
}

/// HIL fields in consecutive cycles: m = −k (B₂ − B₁)/Δt exactly (Δt the 1 s control period,
/// k the `SetBdotGain` value), clipped at the rods' limits, and `GetDipoleAllMtqs` reports it
/// in mA·m².
#[test]
fn hil_fields_in_consecutive_cycles_give_exactly_minus_k_delta_b_over_dt() {
    let mut u = Unit::new();
    let m_max = rod_limits(&u);
    assert_eq!(m_max, [0.2, 0.2, 0.1]);
    let k = 5e4_f32;
    let b: [[f32; 3]; 3] = [
        [20e-6, -10e-6, 30e-6],
        [21e-6, -12e-6, 30.4e-6], // ΔB = (1, −2, 0.4) µT: m = (−50, 100, −20) mA·m²
        [31e-6, -13e-6, 20.4e-6], // ΔB = (10, −1, −10) µT: (−500, 50, 500) clipped
    ];
    u.step();
    u.ack(C::SetBdotGain(BdotGain { gain: k }));
    u.ack(C::HilSetMagField(MagField { tesla: b[0] }));
    u.ack(C::ModeDetumbling(window(StartStop::Start, 0, 0)));
    let s = run_bdot(&mut u, 3, |u, n| {
        if n < 3 {
            u.ack(C::HilSetMagField(MagField { tesla: b[n] }));
        }
    });
    let hil_b = |i: usize| b[i].map(f64::from);
    for (n, x) in s.iter().enumerate() {
        assert_eq!(x.b_t, hil_b(n), "cycle {n} sampled the injected field");
    }
    assert_eq!(
        s[1].t_ns - s[0].t_ns,
        1_000_000_000,
        "Δt = the control period"
    );
    assert_eq!(s[2].t_ns - s[1].t_ns, 1_000_000_000);
    let k = [f64::from(k); 3];
    assert_law(k, m_max, &s);
    assert_eq!(s[1].reported_ma_m2, [-50, 100, -20]);
    assert_eq!(
        s[2].reported_ma_m2,
        [-200, 50, 100],
        "clipped at 200 / 100 mA·m²"
    );
    let m: [f64; 3] = [0, 1, 2].map(|i| -k[i] * (hil_b(1)[i] - hil_b(0)[i]));
    for (got, want) in s[1].m_am2.iter().zip(m) {
        assert!((got - want).abs() <= 1e-12, "{:?} vs {m:?}", s[1].m_am2);
    }
    // the same field again: no change, no dipole
    u.ack(C::HilSetMagField(MagField { tesla: b[2] }));
    let s2 = run_bdot(&mut u, 1, |_, _| {});
    assert_eq!(s2[0].m_am2, [0.0; 3]);
    assert_eq!(s2[0].reported_ma_m2, [0; 3]);
}

/// The angle of a body axis (S) from a GCRF direction on the truth attitude, arcsec.
fn truth_axis_error_arcsec(u: &Unit, axis_s: Vector3<f64>, dir_gcrf: Vector3<f64>) -> f64 {
    let t = u.sim.truth();
    let q_s_i = u.sim.spacecraft().q_a_s.inverse() * t.q_a_i;
    (q_s_i.inverse() * axis_s).angle(&dir_gcrf).to_degrees() * 3600.0
}

/// Runs `s` seconds and returns the rms and max of `err()` over its last `tail` seconds.
fn settle(u: &mut Unit, s: f64, tail: f64, mut err: impl FnMut(&Unit) -> f64) -> (f64, f64) {
    let steps = (s * 1e9 / u.dt_ns() as f64).round() as usize;
    let from = steps - (tail * 1e9 / u.dt_ns() as f64).round() as usize;
    let (mut sum2, mut worst) = (0.0, common::check::Worst::new("axis error, arcsec"));
    for k in 0..steps {
        u.step();
        if k >= from {
            let e = err(u);
            worst.push(e);
            sum2 += e * e;
        }
    }
    ((sum2 / worst.count() as f64).sqrt(), worst.finite_max())
}

/// Nadir pointing turns `[unit] nadir_axis_s` (−Z_S) to the Earth's centre from the star
/// tracker's attitude and the on-board orbit, measured on the truth.
#[test]
fn nadir_pointing_turns_its_axis_to_the_earth() {
    let mut u = Unit::at_rest();
    u.step();
    u.ack(C::ModeNadirPointing(ModeWindow {
        start: StartStop::Start,
        start_ms: 0,
        stop_ms: 0,
    }));
    let axis = Vector3::from(u.sim.unit().config().nadir_axis_s);
    let (rms, max) = settle(&mut u, 2400.0, 600.0, |u| {
        truth_axis_error_arcsec(u, axis, -u.sim.truth().r_gcrf_m)
    });
    println!("nadir pointing, last 600 s of 2400 s: rms {rms:.1}\", max {max:.1}\"");
    assert_eq!(
        u.sim.unit().pointing_state(),
        iadcs_protocol::unit::PointingState::Holding
    );
    assert!(rms < 60.0 && max < 300.0, "rms {rms}\", max {max}\"");
}

/// Sun pointing turns the commanded axis (+X_S: across the tracker's line of sight, which
/// the Sun would blind) to the Sun, from the star tracker's attitude and the Sun ephemeris
/// (PicSat has no sun sensors), measured on the truth.
#[test]
fn sun_pointing_turns_its_axis_to_the_sun() {
    let mut u = Unit::at_rest();
    u.step();
    u.ack(C::ModeSunPointing(SunPointing {
        start: StartStop::Start,
        start_ms: 0,
        stop_ms: 0,
        actuator: SunActuator::Rw,
        target_sun_b: [1.0, 0.0, 0.0],
    }));
    let (rms, max) = settle(&mut u, 2400.0, 600.0, |u| {
        let sun = adcs_hil::env::ephemeris::sun_gcrf_m(u.sim.epoch()) - u.sim.truth().r_gcrf_m;
        truth_axis_error_arcsec(u, Vector3::x(), sun)
    });
    println!("sun pointing, last 600 s of 2400 s: rms {rms:.1}\", max {max:.1}\"");
    let s = match u.send(C::GetSunPointingStatus) {
        Ok(Response::GetSunPointingStatus(s)) => s,
        r => panic!("{r:?}"),
    };
    assert_eq!(s.valid, 1);
    assert!(
        f64::from(s.sun_b[0]) > 0.999,
        "the Sun on +X_S: {:?}",
        s.sun_b
    );
    assert!(rms < 300.0 && max < 900.0, "rms {rms}\", max {max}\"");
}
