//! The step loop (`adcs_hil::rt::step_loop`) driving the real PicSat simulation in lockstep does
//! not allocate on the step thread over 10,000 steps while an I/O thread sends a wheel or torquer
//! command before every `Step(1)` and reads back a telemetry value after it (the step-thread
//! rule of the design: bounded lock-free queues, no allocation after start-up). It also shows
//! the lockstep order end to end: the command sent before `Step(1)` is in the sample of that
//! step.

mod common;

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

use adcs_hil::config;
use adcs_hil::devices::reaction_wheel::WheelCommand;
use adcs_hil::rt::clock::{ClockMode, MonotonicClock, Pacer};
use adcs_hil::rt::step_loop::{
    Control, Event, Outbox, StepFailed, StepLoop, Stepper, StopReason, Wake,
};
use adcs_hil::simulation::Simulation;
use adcs_hil::unit::ControllerMode;
use common::alloc::allocations;

#[global_allocator]
static GLOBAL: common::alloc::Counting = common::alloc::Counting;

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

/// A request as the daemon's unit handler will get it, reduced to two actuator commands.
#[derive(Clone, Copy, Debug)]
enum Req {
    Mtq([f64; 3]),
    WheelTorque(usize, f64),
}

/// What the stepper reports after each step: the commanded MTQ dipole of the sample.
#[derive(Clone, Copy, Debug)]
struct Tm {
    sim_ns: i64,
    mtq_cmd_x_am2: f64,
}

struct SimStepper {
    sim: Simulation,
    dt_ns: i64,
}

impl Stepper for SimStepper {
    type Request = Req;
    type Output = Tm;
    fn sim_ns(&self) -> i64 {
        self.sim.time().as_ns()
    }
    fn step_ns(&self) -> i64 {
        self.dt_ns
    }
    fn handle(&mut self, req: Req, _out: &mut Outbox<Tm>) {
        match req {
            Req::Mtq(m) => {
                self.sim.set_mtq_command(m);
            }
            Req::WheelTorque(i, t) => {
                self.sim
                    .set_wheel_command(i, WheelCommand::Torque { nm: t });
            }
        }
    }
    fn step(&mut self, out: &mut Outbox<Tm>) -> Result<(), StepFailed> {
        let s = self
            .sim
            .step()
            .map_err(|_| StepFailed("simulation step failed"))?;
        let mtq_cmd_x_am2 = s.mtq_cmd_am2[0];
        out.push(Tm {
            sim_ns: self.sim.time().as_ns(),
            mtq_cmd_x_am2,
        });
        Ok(())
    }
}

#[test]
fn lockstep_over_the_real_simulation_is_allocation_free_and_ordered() {
    const STEPS: u32 = 10_000;
    let c = config::load(Path::new(PICSAT)).unwrap().config;
    let sim = Simulation::new(
        &c,
        Path::new(PICSAT).parent().unwrap(),
        1100.0, // s: the 10,000 steps at 0.1 s and a margin
        Some(ControllerMode::None),
    )
    .unwrap();
    let dt_ns = sim.plant().attitude_step_ns();
    let (mut req_tx, req_rx) = rtrb::RingBuffer::new(64);
    let (mut ctl_tx, ctl_rx) = rtrb::RingBuffer::new(64);
    let (out_tx, mut out_rx) = rtrb::RingBuffer::new(64);
    let (ev_tx, mut ev_rx) = rtrb::RingBuffer::new(64);
    let stop = Arc::new(AtomicBool::new(false));
    let pacer = Pacer::new(MonotonicClock, ClockMode::Lockstep, 0, 1_000_000_000);
    let mut lp = StepLoop::new(
        SimStepper { sim, dt_ns },
        pacer,
        vec![req_rx],
        ctl_rx,
        out_tx,
        ev_tx,
        stop,
        None,
    );
    let wake = Wake::current();

    // The I/O side: a command, Step(1), wait for the answer, read the step's telemetry.
    let io = std::thread::spawn(move || {
        let mut mismatches = 0u32;
        let wait = |rx: &mut rtrb::Consumer<Event>| -> Event {
            for _ in 0..1_000_000 {
                if let Ok(e) = rx.pop() {
                    return e;
                }
                std::thread::sleep(Duration::from_micros(20));
            }
            panic!("no event");
        };
        for k in 0..STEPS {
            let m = [0.01 * f64::from(k % 7) - 0.03, 0.0, 0.0];
            req_tx.push(Req::Mtq(m)).unwrap();
            req_tx
                .push(Req::WheelTorque((k % 3) as usize, 1e-6))
                .unwrap();
            ctl_tx
                .push(Control::Step {
                    n: 1,
                    token: u64::from(k),
                })
                .unwrap();
            wake.wake();
            match wait(&mut ev_rx) {
                Event::StepsDone { token, sim_ns } => {
                    assert_eq!(token, u64::from(k));
                    assert_eq!(sim_ns, i64::from(k + 1) * dt_ns);
                }
                e => panic!("{e:?}"),
            }
            let tm = out_rx.pop().expect("one telemetry value per step");
            assert_eq!(tm.sim_ns, i64::from(k + 1) * dt_ns);
            if tm.mtq_cmd_x_am2 != m[0] {
                mismatches += 1;
            }
        }
        ctl_tx.push(Control::Stop).unwrap();
        wake.wake();
        mismatches
    });

    let mut reason = None;
    let n = allocations(|| reason = Some(lp.run()));
    let mismatches = io.join().expect("I/O thread");
    assert_eq!(reason, Some(StopReason::Requested));
    assert_eq!(lp.status().steps, u64::from(STEPS));
    assert_eq!(
        mismatches, 0,
        "a command sent before Step(1) missed that step"
    );
    assert_eq!(
        n, 0,
        "the step thread allocated {n} times over {STEPS} steps"
    );
}
