//! Torque-free rigid body (paper eq. 1 / A15 with no torque, eq. A9): kinetic energy and |H|
//! conserved to 1e-9 relative over one orbit at 0.1 s RK4 steps; with spinning wheels the total
//! angular momentum in ECI is conserved likewise.

mod common;

use adcs_hil::dynamics::attitude::{AttitudeInputs, AttitudeState, RigidBody, MAX_WHEELS};
use common::check::Worst;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// One orbit of the 505 km PicSat orbit (2π √(a³/μ)).
const ORBIT_S: f64 = 5683.0;
const DT: f64 = 0.1;

/// PicSat principal inertia (hil-config/picsat.toml estimate, A frame: X smallest, Z largest).
fn body(axes: &[Vector3<f64>]) -> RigidBody {
    RigidBody::new(
        Matrix3::from_diagonal(&Vector3::new(0.00607, 0.03612, 0.03716)),
        axes,
    )
    .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn torque_free_energy_and_momentum_conserved_over_one_orbit() {
    let b = body(&[]);
    // PicSat tip-off 1.78 deg/s (paper §6) about a generic axis: a tumbling, nutating motion.
    let w0 = Vector3::new(0.6, -0.48, 0.64).normalize() * 1.78f64.to_radians();
    let mut s = AttitudeState {
        q_a_i: UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
        omega_a_radps: w0,
        h_wheels_nms: [0.0; MAX_WHEELS],
    };
    let (e0, h0) = (b.kinetic_energy_j(&s), b.angular_momentum_i_nms(&s));
    let n = (ORBIT_S / DT).round() as usize;
    let mut de = Worst::new("energy rel err");
    let mut dh = Worst::new("|H| rel err");
    let mut dhv = Worst::new("H_eci rel err");
    for _ in 0..n {
        b.step(&mut s, &AttitudeInputs::default(), DT);
        let h = b.angular_momentum_i_nms(&s);
        de.push(rel(b.kinetic_energy_j(&s), e0));
        dh.push(rel(h.norm(), h0.norm()));
        dhv.push((h - h0).norm() / h0.norm());
    }
    let (de, dh, dhv) = (de.finite_max(), dh.finite_max(), dhv.finite_max());
    println!("torque-free, RK4 dt = {DT} s, {n} steps: max rel. error energy {de:.3e}, |H| {dh:.3e}, H_eci vector {dhv:.3e}");
    assert!(de < 1e-9 && dh < 1e-9 && dhv < 1e-9);
    // It really tumbled: ω moved in the body frame.
    assert!((s.omega_a_radps - w0).norm() > 0.1 * w0.norm());
}

#[test]
fn spinning_wheels_keep_total_eci_momentum() {
    // PicSat's three orthogonal wheels, spinning at ~1/6 of the RW 210.60's 6 mN·m·s, axes
    // deliberately not aligned with the principal axes.
    let rot = UnitQuaternion::from_euler_angles(0.2, 0.1, -0.3);
    let axes = [rot * Vector3::x(), rot * Vector3::y(), rot * Vector3::z()];
    let b = body(&axes);
    let mut s = AttitudeState {
        q_a_i: UnitQuaternion::from_euler_angles(-0.7, 0.4, 0.2),
        omega_a_radps: Vector3::new(0.6, -0.48, 0.64).normalize() * 1.78f64.to_radians(),
        h_wheels_nms: [1.0e-3, -0.6e-3, 0.8e-3, 0.0],
    };
    let (e0, h0) = (b.kinetic_energy_j(&s), b.angular_momentum_i_nms(&s));
    let n = (ORBIT_S / DT).round() as usize;
    let mut de = Worst::new("energy rel err");
    let mut dhv = Worst::new("H_eci rel err");
    for _ in 0..n {
        b.step(&mut s, &AttitudeInputs::default(), DT);
        de.push(rel(b.kinetic_energy_j(&s), e0));
        dhv.push((b.angular_momentum_i_nms(&s) - h0).norm() / h0.norm());
    }
    let (de, dhv) = (de.finite_max(), dhv.finite_max());
    println!(
        "wheels spinning, torque-free: max rel. error H_eci vector {dhv:.3e}, body energy {de:.3e}"
    );
    assert!(dhv < 1e-9 && de < 1e-9);
    assert_eq!(s.h_wheels_nms, [1.0e-3, -0.6e-3, 0.8e-3, 0.0]);
}

#[test]
fn wheel_torque_moves_momentum_between_wheels_and_body() {
    // Motor torques are internal: total H_eci stays, wheel momenta integrate τ exactly.
    let b = body(&[Vector3::x(), Vector3::y(), Vector3::z()]);
    let mut s = AttitudeState {
        q_a_i: UnitQuaternion::identity(),
        omega_a_radps: Vector3::new(0.01, 0.02, -0.01),
        h_wheels_nms: [0.0; MAX_WHEELS],
    };
    let h0 = b.angular_momentum_i_nms(&s);
    let inputs = AttitudeInputs {
        torque_ext_a_nm: Vector3::zeros(),
        tau_wheels_nm: [1e-5, -5e-6, 2e-6, 3.0], // the unused 4th slot must stay at zero
    };
    for _ in 0..100 {
        b.step(&mut s, &inputs, DT);
    }
    let dh = (b.angular_momentum_i_nms(&s) - h0).norm() / h0.norm();
    assert!(dh < 1e-9, "{dh}");
    assert!((s.h_wheels_nms[0] - 1e-4).abs() < 1e-15 && s.h_wheels_nms[3] == 0.0);
    assert!(
        s.omega_a_radps.x < 0.01 - 1e-3,
        "the body felt the reaction"
    );
    // An external torque about inertial x changes H_eci by T·t.
    let mut s2 = AttitudeState {
        q_a_i: UnitQuaternion::identity(),
        omega_a_radps: Vector3::zeros(),
        h_wheels_nms: [0.0; MAX_WHEELS],
    };
    let t_ext = AttitudeInputs {
        torque_ext_a_nm: Vector3::new(1e-6, 0.0, 0.0),
        ..Default::default()
    };
    for _ in 0..100 {
        b.step(&mut s2, &t_ext, DT);
    }
    // still nearly aligned: H_eci ≈ (1e-5, 0, 0)
    assert!((b.angular_momentum_i_nms(&s2) - Vector3::new(1e-5, 0.0, 0.0)).norm() < 1e-9);
}

#[test]
fn kinematics_follow_the_contract_convention() {
    // Spin about A's z at 0.1 rad/s for 1 s from q_a_i = identity: A is rotated +0.1 rad about
    // I's z, so an inertial x vector seen in A is rotated by −0.1 rad.
    let b = body(&[]);
    let mut s = AttitudeState {
        q_a_i: UnitQuaternion::identity(),
        omega_a_radps: Vector3::new(0.0, 0.0, 0.1),
        h_wheels_nms: [0.0; MAX_WHEELS],
    };
    for _ in 0..10 {
        b.step(&mut s, &AttitudeInputs::default(), DT);
    }
    let x_a = s.q_a_i * Vector3::x();
    assert!(
        (x_a - Vector3::new(0.1f64.cos(), -0.1f64.sin(), 0.0)).norm() < 1e-10,
        "{x_a:?}"
    );
}
