//! Live fault injection through the simulator-control channel, end to end in bytes: every
//! `InjectFault` / `ClearFault` is encoded as a UDP datagram with `iadcs-protocol`, decoded,
//! handed to `FaultControl::handle`, and the reply is encoded and decoded back. Each wire fault
//! kind (SPEC §7) is then observed in the device outputs against a twin device set with the
//! same seed (identical noise), and again after the clear. Refusals come back as the error
//! replies the channel sends (code and field offset).

mod common;

use adcs_hil::devices::config::DevicesConfig;
use adcs_hil::devices::faults::{BitFlipper, FaultKind, FaultTag, ScheduledFault};
use adcs_hil::devices::gyro::{GyroOutput, GyroTruth};
use adcs_hil::devices::magnetometer::{MagOutput, MagTruth};
use adcs_hil::devices::magnetorquer::MtqSetOutput;
use adcs_hil::devices::reaction_wheel::{WheelCommand, WheelMode, WheelOutput};
use adcs_hil::devices::star_tracker::{StMode, StOutput, StTruth};
use adcs_hil::devices::{DeviceId, Devices};
use adcs_hil::link::control::{ControlError, FaultControl, MAX_LIVE_FAULTS};
use adcs_hil::time::ns_from_s;
use adcs_hil::time::SimTime;
use common::check::amax;
use common::gyro::{assert_gyro_matches_twin, assert_gyro_tracks_truth, one_count_radps};
use iadcs_protocol::sim::{
    self, Command, DeviceKind, FaultHandle, FaultKind as Wire, FaultSpec, Response, ALL_FAULTS,
};
use iadcs_protocol::{udp, ErrorCode, ErrorReply};
use nalgebra::{UnitQuaternion, Vector3};

const SEED: u64 = 7;
const STEP: i64 = 10_000_000; // 10 ms

fn truth_gyro(t: i64) -> GyroTruth {
    let s = t as f64 * 1e-9;
    GyroTruth {
        omega_a_radps: Vector3::new(0.01 * (0.1 * s).sin(), 0.02 * (0.07 * s).cos(), -0.015),
    }
}

fn truth_mag(t: i64, m: Vector3<f64>) -> MagTruth {
    let s = t as f64 * 1e-9;
    MagTruth {
        b_a_t: Vector3::new(20e-6 * (0.01 * s).cos(), 15e-6 * (0.01 * s).sin(), -30e-6),
        m_mtq_s_am2: m,
    }
}

fn truth_st() -> StTruth {
    StTruth {
        q_a_i: UnitQuaternion::identity(),
        omega_a_radps: Vector3::zeros(),
        r_sc_gcrf_m: Vector3::new(6_878_000.0, 0.0, 0.0),
        sun_gcrf_m: Vector3::new(0.0, 1.496e11, 0.0),
        moon_gcrf_m: Vector3::new(0.0, -3.844e8, 0.0),
    }
}

/// What every device produced at one step.
#[derive(Clone, Copy)]
struct Out {
    t: i64,
    g1: GyroOutput,
    g2: GyroOutput,
    mag: MagOutput,
    st: StOutput,
    mtq: MtqSetOutput,
    rw: [WheelOutput; 3],
}

/// A device set under test, its twin (same seed, no faults), their wheel momenta and the
/// control table; both sets get the same commands.
struct Rig {
    d: Devices,
    twin: Devices,
    ctl: FaultControl,
    h: [f64; 3],
    h_twin: [f64; 3],
    t: i64,
    mtq_cmd: [f64; 3],
    seq: u16,
}

impl Rig {
    fn new() -> Self {
        let cfg = DevicesConfig::default();
        let q = UnitQuaternion::identity();
        Self {
            d: Devices::new(&cfg, &q, SEED).unwrap(),
            twin: Devices::new(&cfg, &q, SEED).unwrap(),
            ctl: FaultControl::new(),
            h: [0.0; 3],
            h_twin: [0.0; 3],
            t: 0,
            mtq_cmd: [0.0; 3],
            seq: 0,
        }
    }

    fn command_wheels(&mut self, cmd: WheelCommand) {
        for d in [&mut self.d, &mut self.twin] {
            for w in d.wheels.iter_mut() {
                w.command(cmd);
            }
        }
    }

    fn step_one(d: &mut Devices, h: &mut [f64; 3], t: i64, mtq_cmd: &[f64; 3]) -> Out {
        let st = SimTime::from_ns(t);
        let g = truth_gyro(t);
        let g1 = d.gyro1.sample(&g, st);
        let g2 = d.gyro2.sample(&g, st);
        let mag = d
            .magnetometer
            .sample(&truth_mag(t, d.mtq.dipole_s_am2()), st);
        let st_out = d.star_tracker.sample(&truth_st(), st);
        let b = truth_mag(t, Vector3::zeros()).b_a_t;
        let mtq = d.mtq.step(mtq_cmd, &b, STEP);
        let mut rw = [d.wheels[0].step(h[0], STEP); 3];
        for i in 1..3 {
            rw[i] = d.wheels[i].step(h[i], STEP);
        }
        for i in 0..3 {
            h[i] += rw[i].tau_nm * STEP as f64 * 1e-9;
        }
        Out {
            t,
            g1,
            g2,
            mag,
            st: st_out,
            mtq,
            rw,
        }
    }

    /// Runs `secs`; returns (faulted, twin) outputs of every step.
    fn run(&mut self, secs: f64) -> Vec<(Out, Out)> {
        let mut v = Vec::new();
        let end = self.t + ns_from_s(secs);
        while self.t < end {
            let now = SimTime::from_ns(self.t);
            self.ctl.tick(&mut self.d, now);
            let a = Self::step_one(&mut self.d, &mut self.h, self.t, &self.mtq_cmd);
            let b = Self::step_one(&mut self.twin, &mut self.h_twin, self.t, &self.mtq_cmd);
            v.push((a, b));
            self.t += STEP;
        }
        v
    }

    /// Sends a request through the wire and returns the decoded reply.
    fn send(&mut self, msg: sim::Message) -> sim::Message {
        let mut buf = [0u8; 300];
        self.seq = self.seq.wrapping_add(1);
        let n = udp::encode(&msg, self.seq, self.t as u64, &mut buf).expect("encode request");
        let (hdr, decoded) = udp::decode::<sim::Message>(&buf[..n]).expect("decode request");
        assert!(hdr.sim && hdr.seq == self.seq);
        assert_eq!(decoded, msg);
        let reply = self
            .ctl
            .handle(&decoded, &mut self.d, SimTime::from_ns(self.t))
            .expect("a fault message gets a reply");
        let n = udp::encode(&reply, self.seq, self.t as u64, &mut buf).expect("encode reply");
        udp::decode::<sim::Message>(&buf[..n])
            .expect("decode reply")
            .1
    }

    fn try_inject(&mut self, spec: FaultSpec) -> Result<u16, ErrorReply> {
        match self.send(sim::Message::Request(Command::InjectFault(spec))) {
            sim::Message::Response(Response::InjectFault(h)) => Ok(h.id),
            sim::Message::Error(id, e) => {
                assert_eq!(id, sim::Op::InjectFault.id());
                Err(e)
            }
            other => panic!("unexpected reply {other:?}"),
        }
    }

    fn inject(&mut self, spec: FaultSpec) -> u16 {
        self.try_inject(spec)
            .unwrap_or_else(|e| panic!("{spec:?} refused: {e:?}"))
    }

    fn clear(&mut self, handle: u16) {
        let r = self.send(sim::Message::Request(Command::ClearFault(FaultHandle {
            id: handle,
        })));
        assert_eq!(
            r,
            sim::Message::Response(Response::Ack(sim::Op::ClearFault.id()))
        );
    }
}

fn spec(device: DeviceKind, index: u8, kind: Wire, params: [f32; 4]) -> FaultSpec {
    FaultSpec {
        device,
        index,
        kind,
        start_ns: 0,
        duration_ns: 0,
        params,
    }
}

fn fresh<T: Copy>(
    v: &[(Out, Out)],
    f: impl Fn(&Out) -> adcs_hil::devices::sampling::SensorOutput<T>,
) -> Vec<adcs_hil::devices::sampling::SensorOutput<T>> {
    v.iter().map(|(a, _)| f(a)).filter(|o| o.fresh).collect()
}

/// The twin's fresh frames.
fn twin_fresh<T: Copy>(
    v: &[(Out, Out)],
    f: impl Fn(&Out) -> adcs_hil::devices::sampling::SensorOutput<T>,
) -> Vec<adcs_hil::devices::sampling::SensorOutput<T>> {
    v.iter().map(|(_, b)| f(b)).filter(|o| o.fresh).collect()
}

#[test]
fn stuck_output_at_the_last_value_and_at_a_given_value() {
    let mut r = Rig::new();
    let last = *fresh(&r.run(1.0), |o| o.g1).last().unwrap();
    // p3 = 1: stuck at the last output
    let h = r.inject(spec(
        DeviceKind::Gyro,
        0,
        Wire::StuckOutput,
        [0.0, 0.0, 0.0, 1.0],
    ));
    let during = fresh(&r.run(2.0), |o| o.g1);
    assert!(during.len() >= 19);
    assert!(during
        .iter()
        .all(|o| o.value == last.value && o.faults.contains(FaultTag::Stuck)));
    r.clear(h);
    let v = r.run(1.0);
    let after = fresh(&v, |o| o.g1);
    // 1 s at 10 Hz.
    assert!(after.len() >= 9, "{} frames after the clear", after.len());
    assert!(after
        .iter()
        .all(|o| o.value != during[0].value && o.faults.is_empty()));
    // The gyro kept measuring under the fault: identical to the twin after the clear.
    assert_gyro_matches_twin(&after, &twin_fresh(&v, |o| o.g1), 0.0);
    for o in &after {
        assert_gyro_tracks_truth(o, &truth_gyro(o.t_meas.as_ns()).omega_a_radps);
    }

    // p3 = 0: gyro at 100 mdeg/s on X (wire units)
    let h = r.inject(spec(
        DeviceKind::Gyro,
        1,
        Wire::StuckOutput,
        [100.0, 0.0, -50.0, 0.0],
    ));
    let during = fresh(&r.run(1.0), |o| o.g2);
    assert!(during.len() >= 9, "{} frames", during.len());
    for o in &during {
        let want = Vector3::new(100.0, 0.0, -50.0) * 1e-3 * std::f64::consts::PI / 180.0;
        assert!(
            (o.value.omega_g_radps - want).norm() < 1e-15,
            "{:?}",
            o.value
        );
        assert!(o.faults.contains(FaultTag::StuckAt));
    }
    r.clear(h);
    // magnetometer at (10, 20, -30) µT
    let h = r.inject(spec(
        DeviceKind::Magnetometer,
        0,
        Wire::StuckOutput,
        [10.0, 20.0, -30.0, 0.0],
    ));
    let v = r.run(1.0);
    // gyro 2, cleared just before: identical to the twin's
    let g2 = fresh(&v, |o| o.g2);
    assert!(g2.len() >= 9, "{} gyro-2 frames after the clear", g2.len());
    assert!(g2.iter().all(|o| o.faults.is_empty()));
    assert_gyro_matches_twin(&g2, &twin_fresh(&v, |o| o.g2), 0.0);
    let during = fresh(&v, |o| o.mag);
    assert!(during.len() >= 9, "{} frames", during.len());
    assert!(during
        .iter()
        .all(|o| (o.value.b_m_t - Vector3::new(10e-6, 20e-6, -30e-6)).norm() < 1e-18));
    r.clear(h);
    let after = r.run(1.0);
    let o = fresh(&after, |o| o.mag);
    let twin = twin_fresh(&after, |o| o.mag);
    assert!(o.len() >= 9, "{} frames after the clear", o.len());
    assert_eq!(
        o.last().unwrap().value,
        twin.last().unwrap().value,
        "recovered"
    );
    assert_eq!(o, twin, "every frame after the clear is the twin's");
    // star tracker: vector part (0.6, 0, 0) → q0 = 0.8
    let h = r.inject(spec(
        DeviceKind::StarTracker,
        0,
        Wire::StuckOutput,
        [0.6, 0.0, 0.0, 0.0],
    ));
    let during = fresh(&r.run(1.0), |o| o.st);
    let o = during.last().unwrap();
    assert!(
        o.valid && (o.value.q_st_i.w - 0.8).abs() < 1e-7,
        "{:?}",
        o.value.q_st_i
    );
    r.clear(h);
}

#[test]
fn frozen_frame_repeats_sequence_and_timestamp() {
    let mut r = Rig::new();
    let last = *fresh(&r.run(1.0), |o| o.g2).last().unwrap();
    let h = r.inject(spec(DeviceKind::Gyro, 1, Wire::FrozenFrame, [0.0; 4]));
    let during = fresh(&r.run(1.0), |o| o.g2);
    assert!(during.len() >= 9);
    // Every frozen frame is the whole last frame before the fault: value, sequence number
    // and measurement time.
    for o in &during {
        assert_eq!(
            (o.value, o.seq, o.t_meas),
            (last.value, last.seq, last.t_meas)
        );
        assert!(o.faults.contains(FaultTag::Frozen));
    }
    assert!(during
        .iter()
        .all(|o| o.seq == during[0].seq && o.t_meas == during[0].t_meas));
    r.clear(h);
    let after = fresh(&r.run(1.0), |o| o.g2);
    assert!(after.len() >= 9, "{} frames after the clear", after.len());
    assert!(after.last().unwrap().seq > during[0].seq);
    assert!(after[0].t_meas > last.t_meas && after.iter().all(|o| o.faults.is_empty()));
}

#[test]
fn bias_step_shifts_the_magnetometer_by_the_step() {
    let mut r = Rig::new();
    r.run(0.5);
    let h = r.inject(spec(
        DeviceKind::Magnetometer,
        0,
        Wire::BiasStep,
        [1e-6, 0.0, -2e-6, 0.0],
    ));
    let v = r.run(2.0);
    let q = DevicesConfig::default().magnetometer.quantization_t;
    let mut n = 0;
    for (a, b) in &v {
        if a.mag.fresh {
            let d = a.mag.value.b_m_t - b.mag.value.b_m_t;
            let want = Vector3::new(1e-6f32 as f64, 0.0, -2e-6f32 as f64);
            assert!(
                amax("magnetometer bias step (T)", &(d - want)) <= q * 1.01,
                "{d:?}"
            );
            n += 1;
        }
    }
    assert!(n >= 19);
    r.clear(h);
    let v = r.run(1.0);
    // 1 s at 10 Hz.
    let n = v.iter().filter(|(a, _)| a.mag.fresh).count();
    assert!(n >= 9, "{n} frames after the clear");
    assert!(v
        .iter()
        .filter(|(a, _)| a.mag.fresh)
        .all(|(a, b)| a.mag.value == b.mag.value));
}

#[test]
fn noise_scale_multiplies_the_noise() {
    let mut r = Rig::new();
    let v = r.run(1.0);
    assert!(fresh(&v, |o| o.mag).len() >= 9);
    assert!(
        v.iter().all(|(a, b)| a.mag.value == b.mag.value),
        "twins agree"
    );
    let h = r.inject(spec(
        DeviceKind::Magnetometer,
        0,
        Wire::NoiseScale,
        [10.0, 0.0, 0.0, 0.0],
    ));
    let v = r.run(20.0);
    let d: Vec<f64> = v
        .iter()
        .filter(|(a, _)| a.mag.fresh)
        .map(|(a, b)| a.mag.value.b_m_t.x - b.mag.value.b_m_t.x)
        .collect();
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    // faulted − twin = (10 − 1) σ n with σ = 1e-7 T (plus quantisation)
    assert!((rms / 9e-7 - 1.0).abs() < 0.15, "rms {rms}");
    r.clear(h);
    let v = r.run(1.0);
    assert!(fresh(&v, |o| o.mag).len() >= 9);
    assert!(v.iter().all(|(a, b)| a.mag.value == b.mag.value));
}

#[test]
fn dropout_and_intermittent_dropout() {
    let mut r = Rig::new();
    r.run(12.0);
    let h = r.inject(spec(DeviceKind::StarTracker, 0, Wire::Dropout, [0.0; 4]));
    let v = r.run(3.0);
    // frames already in the 0.2 s latency line may still arrive
    assert!(v
        .iter()
        .filter(|(a, _)| a.t >= v[0].0.t + ns_from_s(0.25))
        .all(|(a, _)| !a.st.fresh));
    assert!(v
        .iter()
        .all(|(a, _)| a.st.faults.contains(FaultTag::Dropout)));
    r.clear(h);
    assert!(fresh(&r.run(1.0), |o| o.st).len() >= 4);

    let h = r.inject(spec(
        DeviceKind::Magnetometer,
        0,
        Wire::IntermittentDropout,
        [0.5, 0.0, 0.0, 0.0],
    ));
    let v = r.run(100.0);
    let (got, twin) = (
        v.iter().filter(|(a, _)| a.mag.fresh).count(),
        v.iter().filter(|(_, b)| b.mag.fresh).count(),
    );
    let frac = got as f64 / twin as f64;
    assert!((frac - 0.5).abs() < 0.05, "kept {frac}");
    r.clear(h);
    let v = r.run(1.0);
    let n = v.iter().filter(|(a, _)| a.mag.fresh).count();
    assert!(n >= 9, "{n} frames after the clear");
    assert_eq!(n, v.iter().filter(|(_, b)| b.mag.fresh).count());
}

#[test]
fn bit_flips_per_byte_on_the_unit_and_on_one_device() {
    let mut r = Rig::new();
    let h = r.inject(spec(
        DeviceKind::Unit,
        0,
        Wire::BitFlips,
        [0.1, 0.0, 0.0, 0.0],
    ));
    let v = r.run(0.5);
    let ber = 1.0 - 0.9f64.powf(0.125);
    let (a, _) = v.last().unwrap();
    let rel = |x: f64| (x / ber - 1.0).abs() < 1e-6;
    assert!(rel(a.g1.bit_error_rate) && rel(a.g2.bit_error_rate) && rel(a.mag.bit_error_rate));
    assert!(
        rel(a.st.bit_error_rate) && rel(a.mtq.bit_error_rate[2]) && rel(a.rw[1].bit_error_rate)
    );
    // The per-byte probability holds on the wire: 10 % of 74-byte frames' bytes corrupted.
    let mut f = BitFlipper::new(SEED, DeviceId::Magnetometer);
    let (mut hit, mut bytes) = (0u32, 0u32);
    for _ in 0..2000 {
        let mut frame = [0u8; 74];
        f.apply(&mut frame, a.mag.bit_error_rate);
        hit += frame.iter().filter(|b| **b != 0).count() as u32;
        bytes += 74;
    }
    let p = hit as f64 / bytes as f64;
    assert!((p - 0.1).abs() < 0.01, "per-byte {p}");
    r.clear(h);
    let (a, _) = *r.run(0.1).last().unwrap();
    assert_eq!(a.mag.bit_error_rate, 0.0);
    assert_eq!(a.rw[1].bit_error_rate, 0.0);
    let h = r.inject(spec(
        DeviceKind::ReactionWheel,
        1,
        Wire::BitFlips,
        [1.0, 0.0, 0.0, 0.0],
    ));
    let (a, _) = *r.run(0.1).last().unwrap();
    assert!(a.rw[1].bit_error_rate == 1.0 && a.rw[0].bit_error_rate == 0.0);
    r.clear(h);
}

#[test]
fn extra_latency_delays_frames() {
    let mut r = Rig::new();
    r.run(1.0);
    let h = r.inject(spec(
        DeviceKind::Gyro,
        0,
        Wire::ExtraLatency,
        [0.5, 0.0, 0.0, 0.0],
    ));
    let v = r.run(3.0);
    let lat: Vec<i64> = v
        .iter()
        .filter(|(a, _)| a.g1.fresh && a.t > v[0].0.t + ns_from_s(0.6))
        .map(|(a, _)| a.t - a.g1.t_meas.as_ns())
        .collect();
    // 2.4 s at 10 Hz after the first 0.6 s.
    assert!(
        lat.len() >= 23 && lat.iter().all(|l| *l == ns_from_s(0.5)),
        "{lat:?}"
    );
    r.clear(h);
    let v = r.run(2.0);
    let lat: Vec<i64> = v
        .iter()
        .filter(|(a, _)| a.g1.fresh && a.t > v[0].0.t + ns_from_s(0.6))
        .map(|(a, _)| a.t - a.g1.t_meas.as_ns())
        .collect();
    // 1.4 s at 10 Hz once the delayed frames have drained.
    assert!(lat.len() >= 13 && lat.iter().all(|l| *l == 0), "{lat:?}");
}

#[test]
fn gyro_saturation_railed_and_at_a_new_limit() {
    let mut r = Rig::new();
    r.run(1.0);
    let range = DevicesConfig::default().gyro1.range_radps;
    let h = r.inject(spec(DeviceKind::Gyro, 0, Wire::GyroSaturation, [0.0; 4]));
    let during = fresh(&r.run(2.0), |o| o.g1);
    // 2 s at 10 Hz.
    assert!(during.len() >= 19, "{} frames", during.len());
    assert!(during[1..].iter().all(|o| o
        .value
        .omega_g_radps
        .iter()
        .all(|x| (x.abs() - range).abs() < 2e-3)));
    r.clear(h);
    r.run(1.0);
    let h = r.inject(spec(
        DeviceKind::Gyro,
        0,
        Wire::GyroSaturation,
        [0.005, 0.0, 0.0, 0.0],
    ));
    let during = fresh(&r.run(2.0), |o| o.g1);
    assert!(during.len() >= 19, "{} frames", during.len());
    assert!(during[1..].iter().all(|o| {
        o.value
            .omega_g_radps
            .iter()
            .all(|x| x.abs() <= 0.005 + 2e-4)
            && o.faults.contains(FaultTag::GyroRangeLimit)
    }));
    r.clear(h);
    let v = r.run(2.0);
    let after = fresh(&v, |o| o.g1);
    assert!(after.len() >= 19, "{} frames after the clear", after.len());
    assert!(after.last().unwrap().value.omega_g_radps.z < -0.01);
    // Same noise draws as the twin; the clipped intervals leave only a different residue (less
    // than one quantum) in the angle register: within one quantum per period of the twin, and
    // tracking the truth within the configured noise.
    assert!(after.iter().all(|o| o.faults.is_empty()));
    assert_gyro_matches_twin(&after, &twin_fresh(&v, |o| o.g1), one_count_radps() * 1.01);
    for o in &after {
        assert_gyro_tracks_truth(o, &truth_gyro(o.t_meas.as_ns()).omega_a_radps);
    }
}

#[test]
fn wheel_stuck_held_or_seized() {
    let mut r = Rig::new();
    r.command_wheels(WheelCommand::Speed { radps: 200.0 });
    r.run(30.0);
    let h0 = r.h[0];
    assert!(h0 > 1e-3);
    // p0 = 0 (SPEC: speed held): the wheel keeps its speed though the command changes
    let h = r.inject(spec(
        DeviceKind::ReactionWheel,
        0,
        Wire::WheelStuck,
        [0.0; 4],
    ));
    r.command_wheels(WheelCommand::Speed { radps: -200.0 });
    let v = r.run(5.0);
    assert!((r.h[0] - h0).abs() < 1e-15, "held");
    assert!(v.iter().all(|(a, _)| a.rw[0].mode == WheelMode::Held));
    assert!(r.h_twin[0] < h0, "the twin follows the new command");
    r.clear(h);
    r.run(60.0);
    assert!(r.h[0] < 0.0, "follows the command after the clear");
    // p0 = 1 (seized bearing): the rotor stops relative to the body
    let h = r.inject(spec(
        DeviceKind::ReactionWheel,
        2,
        Wire::WheelStuck,
        [1.0, 0.0, 0.0, 0.0],
    ));
    let v = r.run(0.1);
    assert!(r.h[2].abs() < 1e-18 && v.last().unwrap().0.rw[2].mode == WheelMode::Stuck);
    r.clear(h);
}

#[test]
fn wheel_torque_loss_friction_scale_and_reset() {
    let mut r = Rig::new();
    r.command_wheels(WheelCommand::Torque { nm: 5e-5 });
    r.run(1.0);
    let h = r.inject(spec(
        DeviceKind::ReactionWheel,
        1,
        Wire::WheelTorqueLoss,
        [0.75, 0.0, 0.0, 0.0],
    ));
    let (a, b) = *r.run(0.5).last().unwrap();
    assert!((a.rw[1].tau_motor_nm - 0.25 * b.rw[1].tau_motor_nm).abs() < 1e-12);
    r.clear(h);
    let (a, b) = *r.run(0.5).last().unwrap();
    assert_eq!(a.rw[1].tau_motor_nm, b.rw[1].tau_motor_nm);

    r.command_wheels(WheelCommand::Idle);
    r.h = r.h_twin;
    let h = r.inject(spec(
        DeviceKind::ReactionWheel,
        0,
        Wire::WheelFrictionScale,
        [10.0, 0.0, 0.0, 0.0],
    ));
    let (a, b) = r.run(0.01)[0];
    assert!(b.rw[0].tau_friction_nm < 0.0);
    assert!((a.rw[0].tau_friction_nm / b.rw[0].tau_friction_nm - 10.0).abs() < 1e-9);
    r.clear(h);
    r.h = r.h_twin;
    let (a, b) = r.run(0.01)[0];
    assert_eq!(a.rw[0].tau_friction_nm, b.rw[0].tau_friction_nm);

    r.command_wheels(WheelCommand::Speed { radps: 100.0 });
    r.run(1.0);
    let h = r.inject(spec(
        DeviceKind::ReactionWheel,
        2,
        Wire::WheelReset,
        [0.0; 4],
    ));
    let v = r.run(1.0);
    assert!(v
        .iter()
        .all(|(a, _)| a.rw[2].mode == WheelMode::Off && a.rw[2].tau_motor_nm == 0.0));
    r.clear(h);
    let (a, b) = *r.run(0.5).last().unwrap();
    assert_eq!(a.rw[2].mode, WheelMode::Idle, "idle until commanded again");
    assert_eq!(b.rw[2].mode, WheelMode::Speed);
}

#[test]
fn mtq_stuck_on_and_open() {
    let mut r = Rig::new();
    r.mtq_cmd = [0.15, 0.0, 0.05];
    r.run(0.5);
    let h = r.inject(spec(
        DeviceKind::Magnetorquer,
        1,
        Wire::MtqStuckOn,
        [0.1, 0.0, 0.0, 0.0],
    ));
    let (a, b) = *r.run(0.5).last().unwrap();
    assert!(
        (a.mtq.rods[1].end_am2 - 0.1).abs() < 1e-7,
        "{:?}",
        a.mtq.rods[1]
    );
    assert!(b.mtq.rods[1].end_am2.abs() < 1e-3);
    // the torque follows the actual dipole (eq. A13)
    assert!((a.mtq.torque_a_nm - b.mtq.torque_a_nm).norm() > 1e-7);
    r.clear(h);
    let h = r.inject(spec(DeviceKind::Magnetorquer, 0, Wire::MtqOpen, [0.0; 4]));
    let (a, b) = *r.run(0.5).last().unwrap();
    let res = DevicesConfig::default().mtq_x.residual_dipole_am2;
    assert!(
        (a.mtq.rods[0].end_am2 - res).abs() < 1e-12 && (b.mtq.rods[0].end_am2 - 0.15).abs() < 1e-9
    );
    r.clear(h);
    let (a, _) = *r.run(0.5).last().unwrap();
    assert!((a.mtq.rods[0].end_am2 - 0.15).abs() < 1e-9);
    assert!(a.mtq.faults.iter().all(|f| f.is_empty()));
}

#[test]
fn star_tracker_never_acquires_loses_track_and_wrong_solution() {
    let mut r = Rig::new();
    let h = r.inject(spec(
        DeviceKind::StarTracker,
        0,
        Wire::StNeverAcquires,
        [0.0; 4],
    ));
    let v = r.run(20.0);
    assert!(v
        .iter()
        .all(|(a, _)| !a.st.valid && a.st.value.mode == StMode::Acquiring));
    assert!(v.last().unwrap().1.st.valid, "the twin acquired");
    r.clear(h);
    let t0 = r.t;
    let v = r.run(11.0);
    let first = v
        .iter()
        .find(|(a, _)| a.st.valid)
        .expect("acquires after the clear")
        .0;
    assert!(first.st.t_meas.as_ns() - t0 >= ns_from_s(10.0));

    // loses track for 3 s (duration), then re-acquires in p0 = 2 s
    let s = FaultSpec {
        duration_ns: 3_000_000_000,
        ..spec(
            DeviceKind::StarTracker,
            0,
            Wire::StLosesTrack,
            [2.0, 0.0, 0.0, 0.0],
        )
    };
    let t0 = r.t;
    r.inject(s);
    let v = r.run(8.0);
    let lost = v.iter().filter(|(a, _)| a.st.fresh && !a.st.valid).count();
    assert!(lost >= 14, "{lost}");
    let back = v
        .iter()
        .find(|(a, _)| a.t > t0 + ns_from_s(1.0) && a.st.valid)
        .unwrap()
        .0;
    let dt = back.st.t_meas.as_ns() - t0;
    assert!(
        dt >= ns_from_s(5.0) && dt <= ns_from_s(5.5),
        "re-acquired {dt} ns after the loss (3 s lost + 2 s)"
    );
    assert!(r.ctl.is_empty(), "the timed fault ended itself");

    let h = r.inject(spec(
        DeviceKind::StarTracker,
        0,
        Wire::StWrongSolution,
        [0.1, 0.0, 0.0, 2.0],
    ));
    let v = r.run(2.0);
    // (the twin's noise stream has diverged: it drew noise while this one was lost; compare
    // with the truth, within the 30"/200" noise)
    let q_true = r.d.star_tracker.true_q_st_i(&truth_st().q_a_i);
    let (a, _) = v.iter().rev().find(|(a, _)| a.st.fresh).copied().unwrap();
    let err = (a.st.value.q_st_i * q_true.inverse()).scaled_axis();
    assert!(
        a.st.valid && (err - Vector3::new(0.0, 0.0, 0.1)).norm() < 5e-3,
        "{err:?}"
    );
    r.clear(h);
    let v = r.run(2.0);
    let (a, _) = v.iter().rev().find(|(a, _)| a.st.fresh).copied().unwrap();
    assert!(a.st.valid && (a.st.value.q_st_i * q_true.inverse()).angle() < 5e-3);
}

#[test]
fn unit_reset_and_power_cycle() {
    let mut r = Rig::new();
    r.command_wheels(WheelCommand::Speed { radps: 100.0 });
    r.run(12.0);
    let h = r.inject(spec(DeviceKind::Unit, 0, Wire::UnitReset, [0.0; 4]));
    let v = r.run(0.5);
    assert!(v
        .iter()
        .all(|(a, _)| a.rw.iter().all(|w| w.mode == WheelMode::Off)));
    assert!(v.iter().any(|(a, _)| a.g1.fresh), "sensors keep running");
    r.clear(h);
    let (a, _) = *r.run(0.1).last().unwrap();
    assert!(a.rw.iter().all(|w| w.mode == WheelMode::Idle));

    // power cycle: 1 s off (p0), then every sensor boots; the fault ends by itself
    let t0 = r.t;
    r.inject(spec(
        DeviceKind::Unit,
        0,
        Wire::UnitPowerCycle,
        [1.0, 0.0, 0.0, 0.0],
    ));
    let v = r.run(3.0);
    let off = |a: &Out| a.t > t0 + ns_from_s(0.25) && a.t < t0 + ns_from_s(1.0);
    assert!(v
        .iter()
        .filter(|(a, _)| off(a))
        .all(|(a, _)| !a.g1.fresh && !a.g2.fresh && !a.mag.fresh && !a.st.fresh));
    assert!(v
        .iter()
        .filter(|(a, _)| a.t > t0 + ns_from_s(1.5))
        .any(|(a, _)| a.g1.fresh && a.mag.fresh));
    assert!(v.last().unwrap().0.g1.faults.is_empty() && r.ctl.is_empty());
    // a single device can be power-cycled too
    let h = r.inject(spec(DeviceKind::Gyro, 1, Wire::UnitPowerCycle, [0.0; 4]));
    let v = r.run(1.0);
    assert!(v[20..].iter().all(|(a, _)| !a.g2.fresh) && v.iter().any(|(a, _)| a.g1.fresh));
    r.clear(h);
}

#[test]
fn scheduled_start_and_duration() {
    let mut r = Rig::new();
    let s = FaultSpec {
        start_ns: 2_000_000_000,
        duration_ns: 1_000_000_000,
        ..spec(DeviceKind::Gyro, 0, Wire::Dropout, [0.0; 4])
    };
    r.inject(s);
    assert_eq!(r.ctl.len(), 1);
    let v = r.run(4.0);
    for (a, _) in &v {
        let active = a.g1.faults.contains(FaultTag::Dropout);
        assert_eq!(
            active,
            a.t >= 2_000_000_000 && a.t < 3_000_000_000,
            "t = {}",
            a.t
        );
    }
    assert!(r.ctl.is_empty());
}

#[test]
fn clear_all_clears_every_fault_whatever_injected_it() {
    let cfg = DevicesConfig {
        faults: vec![ScheduledFault {
            device: DeviceId::Magnetometer,
            at_s: 0.0,
            duration_s: None,
            fault: FaultKind::NoiseScale { factor: 5.0 },
        }],
        ..DevicesConfig::default()
    };
    let mut r = Rig::new();
    r.d = Devices::new(&cfg, &UnitQuaternion::identity(), SEED).unwrap();
    r.d.apply_schedule(SimTime::ZERO);
    r.inject(spec(DeviceKind::Gyro, 0, Wire::FrozenFrame, [0.0; 4]));
    r.inject(spec(
        DeviceKind::ReactionWheel,
        2,
        Wire::WheelReset,
        [0.0; 4],
    ));
    assert!(!r.d.active_faults(DeviceId::Unit).is_empty());
    r.clear(ALL_FAULTS);
    assert!(r.d.active_faults(DeviceId::Unit).is_empty() && r.ctl.is_empty());
}

#[test]
fn refusals_are_typed_and_become_error_replies() {
    let mut r = Rig::new();
    let oor = |d| ErrorReply::new(ErrorCode::OutOfRange, d);
    let cases: [(FaultSpec, u16); 14] = [
        // unknown device, index
        (
            spec(DeviceKind::Accelerometer, 0, Wire::Dropout, [0.0; 4]),
            0,
        ),
        (spec(DeviceKind::SunSensor, 3, Wire::Dropout, [0.0; 4]), 0),
        (spec(DeviceKind::Gyro, 2, Wire::Dropout, [0.0; 4]), 1),
        (
            spec(DeviceKind::Magnetorquer, 3, Wire::MtqOpen, [0.0; 4]),
            1,
        ),
        // kind not applicable to the device
        (spec(DeviceKind::Gyro, 0, Wire::WheelStuck, [0.0; 4]), 2),
        (
            spec(DeviceKind::ReactionWheel, 0, Wire::Dropout, [0.0; 4]),
            2,
        ),
        (spec(DeviceKind::Unit, 0, Wire::BiasStep, [0.0; 4]), 2),
        (
            spec(DeviceKind::Magnetometer, 0, Wire::UnitReset, [0.0; 4]),
            2,
        ),
        // bad parameters: field offset of p_i = 19 + 4 i
        (
            spec(
                DeviceKind::Magnetometer,
                0,
                Wire::NoiseScale,
                [-1.0, 0.0, 0.0, 0.0],
            ),
            19,
        ),
        (
            spec(
                DeviceKind::Magnetorquer,
                2,
                Wire::MtqStuckOn,
                [0.15, 0.0, 0.0, 0.0],
            ),
            19,
        ),
        (
            spec(DeviceKind::Gyro, 0, Wire::StuckOutput, [0.0, 0.0, 0.0, 0.5]),
            31,
        ),
        (
            spec(
                DeviceKind::StarTracker,
                0,
                Wire::StWrongSolution,
                [0.1, 0.0, 0.0, 0.0],
            ),
            23,
        ),
        (
            spec(
                DeviceKind::Gyro,
                0,
                Wire::ExtraLatency,
                [5.0, 0.0, 0.0, 0.0],
            ),
            19,
        ),
        (
            FaultSpec {
                start_ns: u64::MAX,
                ..spec(DeviceKind::Gyro, 0, Wire::Dropout, [0.0; 4])
            },
            3,
        ),
    ];
    for (s, detail) in cases {
        assert_eq!(r.try_inject(s), Err(oor(detail)), "{s:?}");
    }
    let s = FaultSpec {
        duration_ns: 2_000_000_000,
        ..spec(
            DeviceKind::Unit,
            0,
            Wire::UnitPowerCycle,
            [1.0, 0.0, 0.0, 0.0],
        )
    };
    assert_eq!(
        r.try_inject(s),
        Err(oor(19)),
        "time off and duration disagree"
    );
    assert!(r.ctl.is_empty() && r.d.active_faults(DeviceId::Unit).is_empty());

    // the typed errors themselves
    let d = Devices::new(&DevicesConfig::default(), &UnitQuaternion::identity(), 0).unwrap();
    let e =
        adcs_hil::link::control::map_fault(&spec(DeviceKind::Gyro, 5, Wire::Dropout, [0.0; 4]), &d);
    assert_eq!(
        e,
        Err(ControlError::UnknownIndex {
            device: DeviceKind::Gyro,
            index: 5
        })
    );

    // unknown handle
    let reply = r.send(sim::Message::Request(Command::ClearFault(FaultHandle {
        id: 999,
    })));
    assert_eq!(reply, sim::Message::Error(sim::Op::ClearFault.id(), oor(0)));
    // a full table answers Busy
    for _ in 0..MAX_LIVE_FAULTS {
        r.inject(FaultSpec {
            start_ns: 1_000_000_000_000,
            ..spec(DeviceKind::Gyro, 0, Wire::Dropout, [0.0; 4])
        });
    }
    assert_eq!(
        r.try_inject(spec(DeviceKind::Gyro, 0, Wire::Dropout, [0.0; 4])),
        Err(ErrorReply::new(ErrorCode::Busy, 0))
    );
    // messages that are not about faults are not answered here
    assert!(r
        .ctl
        .handle(
            &sim::Message::Request(Command::Pause),
            &mut r.d,
            SimTime::ZERO
        )
        .is_none());
}
