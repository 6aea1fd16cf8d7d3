//! Actuator commands into the simulation: a non-finite magnetorquer or wheel command is
//! refused and counted, the previous command stays in force and reaches the recorded sample;
//! a finite one is taken; while the in-process controller runs it owns the torquers.

use adcs_hil::config;
use adcs_hil::devices::reaction_wheel::WheelCommand;
use adcs_hil::simulation::Simulation;
use adcs_hil::unit::ControllerMode;
use std::path::Path;

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

fn sim(mode: ControllerMode) -> Simulation {
    let c = config::load(Path::new(PICSAT)).unwrap().config;
    Simulation::new(&c, Path::new(PICSAT).parent().unwrap(), 10.0, Some(mode)).unwrap()
}

#[test]
fn non_finite_commands_are_refused_counted_and_never_reach_the_plant() {
    let mut s = sim(ControllerMode::None);
    assert!(s.set_mtq_command([0.05, -0.02, 0.01]));
    assert!(!s.set_mtq_command([f64::NAN, 0.0, 0.0]));
    assert!(!s.set_mtq_command([0.0, f64::INFINITY, 0.0]));
    assert_eq!(s.rejected_commands(), 2);
    assert!(!s.set_wheel_command(0, WheelCommand::Torque { nm: f64::NAN }));
    assert!(!s.set_wheel_command(
        2,
        WheelCommand::Speed {
            radps: f64::NEG_INFINITY
        }
    ));
    assert_eq!(s.rejected_commands(), 4);
    // out of range index: refused, but not a non-finite value
    assert!(!s.set_wheel_command(7, WheelCommand::Speed { radps: 10.0 }));
    assert_eq!(s.rejected_commands(), 4);
    assert!(s.set_wheel_command(1, WheelCommand::Speed { radps: 20.0 }));
    for _ in 0..50 {
        let d = *s.step().expect("step");
        assert_eq!(
            d.mtq_cmd_am2,
            [0.05, -0.02, 0.01],
            "the last accepted command"
        );
        assert!(d.mtq.torque_a_nm.iter().all(|x| x.is_finite()));
        assert!(d.wheels.iter().all(|w| w.tau_nm.is_finite()));
    }
    let a = s.plant().attitude();
    assert!(a.omega_a_radps.iter().all(|x| x.is_finite()));
    assert!(s.truth().h_wheels_nms.iter().all(|x| x.is_finite()));
}

#[test]
fn the_in_process_controller_owns_the_torquers() {
    let mut s = sim(ControllerMode::Bdot);
    assert!(
        !s.set_mtq_command([0.1, 0.0, 0.0]),
        "refused: B-dot commands them"
    );
    assert_eq!(s.rejected_commands(), 0, "not a bad value");
    assert!(!s.set_mtq_command([f64::NAN, 0.0, 0.0]));
    assert_eq!(s.rejected_commands(), 1);
}
