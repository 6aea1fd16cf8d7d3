//! Analytic checks of the panel loads, the disturbance torques (eq. 13, A16–A23) and the orbital
//! surface accelerations (A24–A25, cannonball).

mod common;

use adcs_hil::constants::{GM_EARTH_EGM2008_M3S2 as MU_EARTH_M3S2, SRP_D_REF_M, SRP_P_REF_NPM2};
use adcs_hil::dynamics::disturbances::{
    gravity_gradient_torque, gravity_gradient_torque_a, residual_dipole_torque, DisturbanceModel,
    DisturbancesConfig, TorqueInputs,
};
use adcs_hil::dynamics::forces::{
    cannonball_drag_accel, cannonball_srp_accel, panel_drag_accel, panel_srp_accel,
    v_rel_corotating, SurfaceForceGeometry, SurfaceForceInputs, SurfaceForces, SurfaceForcesConfig,
};
use adcs_hil::dynamics::surfaces::{PanelConfig, SolarPressure, SurfaceModel, SurfacesConfig};
use common::check::{finite, Worst};
use nalgebra::{UnitQuaternion, Vector3};

/// Deterministic pseudo-random unit vectors (no RNG dependency).
fn directions(n: usize) -> Vec<Vector3<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as f64;
            Vector3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

/// A box with the same coefficients on every face, centre of mass at `com`.
fn uniform_box(com: [f64; 3], optics: (f64, f64, f64)) -> SurfaceModel {
    let mut cfg = SurfacesConfig::picsat();
    for p in &mut cfg.panels {
        p.cd = 2.2;
        (p.c_absorbed, p.c_specular, p.c_diffuse) = optics;
    }
    SurfaceModel::from_config(&cfg, Vector3::from(com)).expect("valid box")
}

fn plate(optics: (f64, f64, f64)) -> SurfaceModel {
    let cfg = SurfacesConfig {
        panels: vec![PanelConfig {
            name: "plate".into(),
            area_m2: 1.0,
            normal_s: [0.0, 0.0, 1.0],
            cop_s_m: [0.0; 3],
            cd: 2.0,
            c_absorbed: optics.0,
            c_specular: optics.1,
            c_diffuse: optics.2,
        }],
    };
    SurfaceModel::from_config(&cfg, Vector3::zeros()).expect("valid plate")
}

#[test]
fn gravity_gradient_vanishes_on_principal_axes_and_peaks_at_45_degrees() {
    let i_a = Vector3::new(0.011, 0.043, 0.047);
    let r = 6_883_137.0;
    for axis in [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        -Vector3::x(),
        -Vector3::z(),
    ] {
        let t = gravity_gradient_torque_a(MU_EARTH_M3S2, &(axis * r), &i_a);
        assert_eq!(t, Vector3::zeros(), "axis {axis:?}");
    }
    // r̂ at 45° between X_A and Z_A: |T| = 3μ/(2r³)(I_z − I_x), about −Y_A.
    let u = Vector3::new(1.0, 0.0, 1.0).normalize();
    let t = gravity_gradient_torque_a(MU_EARTH_M3S2, &(u * r), &i_a);
    let expected = 3.0 * MU_EARTH_M3S2 / (2.0 * r.powi(3)) * (i_a.z - i_a.x);
    assert!(t.x.abs() < 1e-25 && t.z.abs() < 1e-25, "{t:?}");
    assert!(
        (t.y + expected).abs() <= 1e-14 * expected,
        "{} vs {}",
        t.y,
        -expected
    );
    // Axisymmetric body about the radius: no torque at any angle.
    let sym = Vector3::new(0.02, 0.02, 0.02);
    for d in directions(50) {
        assert!(gravity_gradient_torque_a(MU_EARTH_M3S2, &(d * r), &sym).norm() < 1e-22);
    }
}

/// The full-matrix form (what `identify` fits with a trial inertia in S) is the principal-axes
/// form (A22) rotated: for PicSat's inertia in S with its products, T_S = q_a_s⁻¹ T_A(q_a_s r_S).
#[test]
fn gravity_gradient_of_a_full_inertia_matrix_is_the_principal_axes_torque_rotated() {
    let i_s = nalgebra::Matrix3::new(
        0.03610, -0.00002, 0.00004, -0.00002, 0.03715, -0.00008, 0.00004, -0.00008, 0.00610,
    );
    let pa = adcs_hil::frames::principal_axes(&i_s).expect("symmetric");
    let r = 6_883_137.0;
    let mut worst = Worst::new("full-matrix vs principal-axes gravity gradient");
    for d in directions(50) {
        let t_s = gravity_gradient_torque(MU_EARTH_M3S2, &(d * r), &i_s);
        let t_a = gravity_gradient_torque_a(MU_EARTH_M3S2, &(pa.q_a_s * (d * r)), &pa.i_a_kgm2);
        let want = pa.q_a_s.inverse_transform_vector(&t_a);
        let scale = finite("principal-axes gravity gradient", want.norm()).max(1e-12);
        worst.push((t_s - want).norm() / scale);
    }
    assert!(worst.finite_max() <= 1e-9, "relative difference {worst:?}");
    assert_eq!(
        gravity_gradient_torque(MU_EARTH_M3S2, &Vector3::zeros(), &i_s),
        Vector3::zeros()
    );
}

#[test]
fn drag_and_srp_torques_vanish_for_a_symmetric_box_about_its_centre() {
    let model = uniform_box([0.0; 3], (0.6, 0.25, 0.15));
    let mut worst = Worst::new("|T| / (|F| half-length)");
    for d in directions(500) {
        let drag = model.drag(3e-13, &(d * 7600.0));
        let srp = model.srp(SRP_P_REF_NPM2, &d);
        assert!(drag.force_s_n.norm() > 0.0 && srp.force_s_n.norm() > 0.0);
        worst.push(drag.torque_s_nm.norm() / (drag.force_s_n.norm() * 0.17));
        worst.push(srp.torque_s_nm.norm() / (srp.force_s_n.norm() * 0.17));
    }
    let worst = worst.finite_max();
    println!("symmetric box: max |T| / (|F| · half-length) = {worst:.2e}");
    assert!(worst < 1e-14, "{worst}");
}

#[test]
fn with_a_com_offset_the_torque_is_the_arm_cross_the_force() {
    let com = [0.004, -0.007, 0.02];
    let offset = uniform_box(com, (0.6, 0.25, 0.15));
    let centred = uniform_box([0.0; 3], (0.6, 0.25, 0.15));
    let arm = -Vector3::from(com); // from the centre of mass to the box centre
    for d in directions(200) {
        for (l, f) in [
            (
                offset.drag(3e-13, &(d * 7600.0)),
                centred.drag(3e-13, &(d * 7600.0)),
            ),
            (
                offset.srp(SRP_P_REF_NPM2, &d),
                centred.srp(SRP_P_REF_NPM2, &d),
            ),
        ] {
            assert_eq!(l.force_s_n, f.force_s_n, "forces do not depend on the CoM");
            let expected = arm.cross(&l.force_s_n);
            // Rounding scales with the per-face torques (arm ≈ 0.17 m), not with the 2 cm offset.
            assert!(
                (l.torque_s_nm - expected).norm() <= 1e-14 * l.force_s_n.norm() * 0.17,
                "{:?} vs {expected:?}",
                l.torque_s_nm
            );
        }
    }
}

#[test]
fn flat_plate_normal_to_the_sun_gets_the_textbook_force() {
    let s = Vector3::z();
    let p = 1.0; // N m⁻², so forces read in units of P·A
                 // Pure absorption: P A away from the Sun.
    let f = plate((1.0, 0.0, 0.0)).srp(p, &s).force_s_n;
    assert!((f - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15, "{f:?}");
    // Pure specular: 2 P A.
    let f = plate((0.0, 1.0, 0.0)).srp(p, &s).force_s_n;
    assert!((f - Vector3::new(0.0, 0.0, -2.0)).norm() < 1e-15, "{f:?}");
    // Pure Lambertian diffuse: (1 + 2/3) P A.
    let f = plate((0.0, 0.0, 1.0)).srp(p, &s).force_s_n;
    assert!(
        (f - Vector3::new(0.0, 0.0, -5.0 / 3.0)).norm() < 1e-15,
        "{f:?}"
    );
    // Transparent plate: nothing.
    assert_eq!(
        plate((0.0, 0.0, 0.0)).srp(p, &s).force_s_n,
        Vector3::zeros()
    );
    // Lit from behind: nothing (one-sided panel).
    assert_eq!(
        plate((1.0, 0.0, 0.0)).srp(p, &-s).force_s_n,
        Vector3::zeros()
    );
}

#[test]
fn flat_plate_at_oblique_incidence() {
    let th = 60f64.to_radians();
    let s = Vector3::new(th.sin(), 0.0, th.cos());
    // Absorbed: P A cos θ along −ŝ.
    let f = plate((1.0, 0.0, 0.0)).srp(1.0, &s).force_s_n;
    assert!((f + s * th.cos()).norm() < 1e-15);
    // Specular: 2 P A cos²θ along −n̂ only.
    let f = plate((0.0, 1.0, 0.0)).srp(1.0, &s).force_s_n;
    assert!((f - Vector3::new(0.0, 0.0, -2.0 * th.cos().powi(2))).norm() < 1e-15);
    // Diffuse: P A cos θ (ŝ + ⅔ n̂) against the light.
    let f = plate((0.0, 0.0, 1.0)).srp(1.0, &s).force_s_n;
    let expected = -(s + Vector3::z() * (2.0 / 3.0)) * th.cos();
    assert!((f - expected).norm() < 1e-15);
}

#[test]
fn flat_plate_drag_is_half_rho_cd_a_v_squared_on_the_windward_side_only() {
    let (rho, v) = (2e-13, 7600.0);
    let f = plate((0.0, 0.0, 0.0))
        .drag(rho, &Vector3::new(0.0, 0.0, v))
        .force_s_n;
    let q = 0.5 * rho * 2.0 * v * v;
    assert!((f - Vector3::new(0.0, 0.0, -q)).norm() < 1e-15 * q, "{f:?}");
    // At 60°: projected area cos 60°, force along −v̂.
    let th = 60f64.to_radians();
    let vv = Vector3::new(th.sin(), 0.0, th.cos()) * v;
    let f = plate((0.0, 0.0, 0.0)).drag(rho, &vv).force_s_n;
    assert!((f + vv.normalize() * (q * th.cos())).norm() < 1e-12 * q);
    // Leeward: nothing.
    let f = plate((0.0, 0.0, 0.0))
        .drag(rho, &Vector3::new(0.0, 0.0, -v))
        .force_s_n;
    assert_eq!(f, Vector3::zeros());
}

#[test]
fn residual_dipole_torque_is_m_cross_b() {
    let m = Vector3::new(1.86e-3, 8.47e-3, 33.02e-3);
    let b = Vector3::new(2.1e-5, -1.3e-5, 3.7e-5);
    let t = residual_dipole_torque(&m, &b);
    let expected = Vector3::new(
        m.y * b.z - m.z * b.y,
        m.z * b.x - m.x * b.z,
        m.x * b.y - m.y * b.x,
    );
    assert_eq!(t, expected);
}

fn inputs() -> TorqueInputs {
    TorqueInputs {
        rho_kgm3: 3e-13,
        v_rel_s_mps: Vector3::new(5200.0, -4100.0, 3300.0),
        sun_s_m: Vector3::new(0.7, 0.2, -0.5).normalize() * 1.47e11,
        sunlit_fraction: 0.8,
        b_s_t: Vector3::new(1.7e-5, -2.2e-5, 3.1e-5),
        r_a_m: Vector3::new(2.0e6, -5.1e6, 4.0e6),
    }
}

fn model(cfg: &DisturbancesConfig) -> DisturbanceModel {
    DisturbanceModel::new(
        cfg,
        SurfaceModel::picsat(),
        SolarPressure::default(),
        Vector3::new(0.011, 0.043, 0.047),
        UnitQuaternion::from_euler_angles(0.2, -0.4, 1.1),
    )
    .expect("valid model")
}

#[test]
fn total_is_the_per_axis_gain_times_the_sum_of_the_enabled_terms() {
    let cfg = DisturbancesConfig::default();
    let m = model(&cfg);
    let t = m.torques(&inputs());
    for term in [
        t.drag_s_nm,
        t.srp_s_nm,
        t.gravity_gradient_s_nm,
        t.residual_dipole_s_nm,
    ] {
        assert!(term.norm() > 0.0);
    }
    let sum = t.drag_s_nm + t.srp_s_nm + t.gravity_gradient_s_nm + t.residual_dipole_s_nm;
    let k = Vector3::new(1.08, 0.95, 1.06);
    assert_eq!(t.total_s_nm, k.component_mul(&sum));
    let q_a_s = UnitQuaternion::from_euler_angles(0.2, -0.4, 1.1);
    assert!((t.total_a_nm - q_a_s * t.total_s_nm).norm() < 1e-22);
    // The gravity-gradient term is A22 in A, expressed in S.
    let gg_a = gravity_gradient_torque_a(
        MU_EARTH_M3S2,
        &inputs().r_a_m,
        &Vector3::new(0.011, 0.043, 0.047),
    );
    assert!((q_a_s * t.gravity_gradient_s_nm - gg_a).norm() < 1e-22);
    // The dipole term uses the identified PicSat dipole.
    let mb = residual_dipole_torque(&Vector3::new(1.86e-3, 8.47e-3, 33.02e-3), &inputs().b_s_t);
    assert_eq!(t.residual_dipole_s_nm, mb);
    println!(
        "PicSat example |T|: drag {:.2e}, srp {:.2e}, gg {:.2e}, dipole {:.2e} N m",
        t.drag_s_nm.norm(),
        t.srp_s_nm.norm(),
        t.gravity_gradient_s_nm.norm(),
        t.residual_dipole_s_nm.norm()
    );
}

#[test]
fn each_term_can_be_switched_off() {
    let all = model(&DisturbancesConfig::default()).torques(&inputs());
    let off = DisturbancesConfig {
        drag: false,
        srp: false,
        gravity_gradient: false,
        residual_dipole: true,
        ..DisturbancesConfig::default()
    };
    let t = model(&off).torques(&inputs());
    assert_eq!(t.drag_s_nm, Vector3::zeros());
    assert_eq!(t.srp_s_nm, Vector3::zeros());
    assert_eq!(t.gravity_gradient_s_nm, Vector3::zeros());
    assert_eq!(t.residual_dipole_s_nm, all.residual_dipole_s_nm);
    let k = Vector3::new(1.08, 0.95, 1.06);
    assert_eq!(t.total_s_nm, k.component_mul(&all.residual_dipole_s_nm));
    let none = DisturbancesConfig {
        residual_dipole: false,
        ..off
    };
    assert_eq!(model(&none).torques(&inputs()).total_a_nm, Vector3::zeros());
}

#[test]
fn srp_scales_with_eclipse_fraction_and_inverse_square_distance() {
    let cfg = DisturbancesConfig {
        drag: false,
        gravity_gradient: false,
        residual_dipole: false,
        ..DisturbancesConfig::default()
    };
    let m = model(&cfg);
    let base = TorqueInputs {
        sunlit_fraction: 1.0,
        sun_s_m: inputs().sun_s_m.normalize() * SRP_D_REF_M,
        ..inputs()
    };
    let t1 = m.torques(&base).srp_s_nm;
    let half = m.torques(&TorqueInputs {
        sunlit_fraction: 0.5,
        ..base
    });
    assert!((half.srp_s_nm - t1 * 0.5).norm() < 1e-15 * t1.norm());
    let far = m.torques(&TorqueInputs {
        sun_s_m: base.sun_s_m * 2.0,
        ..base
    });
    assert!((far.srp_s_nm - t1 * 0.25).norm() < 1e-15 * t1.norm());
    let dark = m.torques(&TorqueInputs {
        sunlit_fraction: 0.0,
        ..base
    });
    assert_eq!(dark.srp_s_nm, Vector3::zeros());
    assert_eq!(
        SolarPressure::default().at(SRP_D_REF_M, 1.0),
        SRP_P_REF_NPM2
    );
}

#[test]
fn cannonball_accelerations_match_the_orekit_forms() {
    let (rho, cd, a, m) = (4.0e-14, 2.2, 0.03, 3.5);
    let v = Vector3::new(7000.0, -2000.0, 1000.0);
    let acc = cannonball_drag_accel(rho, cd, a, m, &v);
    let expected = -v * (0.5 * rho * cd * a / m * v.norm());
    assert!((acc - expected).norm() < 1e-15 * expected.norm());
    assert!(acc.dot(&v) < 0.0);
    // SRP at exactly the reference distance, away from the Sun.
    let r_sun = Vector3::new(SRP_D_REF_M, 0.0, 0.0);
    let r_sat = Vector3::new(0.0, 6.9e6, 0.0);
    let solar = SolarPressure::default();
    let acc = cannonball_srp_accel(&r_sat, &r_sun, 1.0, 1.5, a, m, &solar);
    let d = (r_sat - r_sun).norm();
    let expected_mag = SRP_P_REF_NPM2 * (SRP_D_REF_M / d).powi(2) * 1.5 * a / m;
    assert!((acc.norm() - expected_mag).abs() < 1e-15 * expected_mag);
    assert!((acc.normalize() - (r_sat - r_sun).normalize()).norm() < 1e-15);
    assert_eq!(
        cannonball_srp_accel(&r_sat, &r_sun, 0.0, 1.5, a, m, &solar),
        Vector3::zeros()
    );
}

#[test]
fn panel_accelerations_depend_on_attitude_and_match_the_panel_forces() {
    let box_ = SurfaceModel::picsat();
    let (rho, mass, v) = (3e-13, 3.5, 7600.0);
    let v_i = Vector3::new(v, 0.0, 0.0);
    // Flying +X_S first (S = GCRF): one long face, 0.034 m², in the flow.
    let a0 = panel_drag_accel(&box_, rho, &v_i, &UnitQuaternion::identity(), mass);
    let expected = -0.5 * rho * 2.2 * 0.034 * v * v / mass;
    assert!((a0 - Vector3::new(expected, 0.0, 0.0)).norm() < 1e-14 * expected.abs());
    // Yawed 45° about Z_S: two long faces at 45°, projected area √2 times larger.
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 45f64.to_radians());
    let a45 = panel_drag_accel(&box_, rho, &v_i, &q, mass);
    assert!((a45.norm() / a0.norm() - 2f64.sqrt()).abs() < 1e-12);
    assert!(
        (a45.normalize() + Vector3::x()).norm() < 1e-12,
        "still along −v"
    );
    // SRP: rotated S-frame force over mass.
    let r_sat = Vector3::new(0.0, 6.9e6, 0.0);
    let r_sun = Vector3::new(1.2e11, 0.5e11, 0.6e11);
    let q = UnitQuaternion::from_euler_angles(0.3, 0.9, -1.7);
    let solar = SolarPressure::default();
    let acc = panel_srp_accel(&box_, &r_sat, &r_sun, 1.0, &q, mass, &solar);
    let to_sun = r_sun - r_sat;
    let p = solar.at(to_sun.norm(), 1.0);
    let f_s = box_.srp(p, &(q * to_sun.normalize())).force_s_n;
    assert!((acc - q.inverse() * f_s / mass).norm() < 1e-20);
    assert!(acc.dot(&to_sun) < 0.0, "pushed away from the Sun");
}

#[test]
fn surface_forces_model_switches_geometry() {
    let r = Vector3::new(-1_195_244.2, 6_778_566.7, 0.0);
    let v = Vector3::new(971.7, 171.3, 7545.6);
    let omega = Vector3::new(0.0, 0.0, 7.292_115e-5);
    let inp = SurfaceForceInputs {
        rho_kgm3: 4e-14,
        v_rel_gcrf_mps: v_rel_corotating(&r, &v, &omega),
        r_sat_gcrf_m: r,
        r_sun_gcrf_m: Vector3::new(1.2e11, -0.8e11, -0.3e11),
        sunlit_fraction: 1.0,
        q_s_i: UnitQuaternion::identity(),
        mass_kg: 3.5,
    };
    let solar = SolarPressure::default();
    let cb_cfg = SurfaceForcesConfig {
        geometry: SurfaceForceGeometry::Cannonball,
        ..SurfaceForcesConfig::default()
    };
    let cb = SurfaceForces::new(&cb_cfg, SurfaceModel::picsat(), solar)
        .expect("valid")
        .accelerations(&inp);
    let expected = cannonball_drag_accel(4e-14, 2.2, 0.03, 3.5, &inp.v_rel_gcrf_mps);
    assert_eq!(cb.drag_gcrf_mps2, expected);
    let panels = SurfaceForces::new(
        &SurfaceForcesConfig::default(),
        SurfaceModel::picsat(),
        solar,
    )
    .expect("valid")
    .accelerations(&inp);
    assert_ne!(panels.drag_gcrf_mps2, cb.drag_gcrf_mps2);
    assert!(panels.srp_gcrf_mps2.norm() > 0.0);
    let none = SurfaceForces::new(
        &SurfaceForcesConfig::default(),
        SurfaceModel::picsat(),
        solar,
    )
    .expect("valid")
    .with_terms(false, false)
    .accelerations(&inp);
    assert_eq!(none.drag_gcrf_mps2 + none.srp_gcrf_mps2, Vector3::zeros());
}
