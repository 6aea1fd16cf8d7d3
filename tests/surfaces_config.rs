//! Configuration of the surface model, disturbances and environment sections: the shipped
//! `hil-config/picsat.toml` equals the PicSat defaults, unknown keys are refused, and validation
//! names the bad key.

use adcs_hil::dynamics::disturbances::{DisturbanceModel, DisturbancesConfig};
use adcs_hil::dynamics::forces::SurfaceForcesConfig;
use adcs_hil::dynamics::surfaces::{PanelConfig, SolarPressure, SurfaceModel, SurfacesConfig};
use adcs_hil::env::eclipse::EclipseConfig;
use adcs_hil::env::magnetic::MagneticFieldConfig;
use nalgebra::{UnitQuaternion, Vector3};
use serde::Deserialize;

const TOML_TEXT: &str = include_str!("../hil-config/picsat.toml");

/// The sections of picsat.toml this file is about (the rest is ignored here; tests/config.rs
/// checks the whole file).
#[derive(Deserialize)]
struct File {
    environment: Environment,
    disturbances: DisturbancesConfig,
    surface_forces: SurfaceForcesConfig,
    surfaces: SurfacesConfig,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Environment {
    magnetic: MagneticFieldConfig,
    eclipse: EclipseConfig,
    solar_pressure: SolarPressure,
}

#[test]
fn shipped_toml_equals_the_defaults() {
    let f: File = toml::from_str(TOML_TEXT).expect("picsat.toml parses");
    assert_eq!(f.environment.magnetic, MagneticFieldConfig::default());
    assert_eq!(f.environment.eclipse, EclipseConfig::default());
    assert_eq!(f.environment.solar_pressure, SolarPressure::default());
    assert_eq!(f.disturbances, DisturbancesConfig::default());
    assert_eq!(f.surface_forces, SurfaceForcesConfig::default());
    assert_eq!(f.surfaces, SurfacesConfig::default());
    assert!(f.surfaces.validate().is_ok());
}

#[test]
fn picsat_defaults_are_the_papers_values() {
    let d = DisturbancesConfig::default();
    assert_eq!(d.m_mag_s_am2, [1.86e-3, 8.47e-3, 33.02e-3]);
    assert_eq!(d.k_dst, [1.08, 0.95, 1.06]);
    let s = SurfacesConfig::default();
    assert_eq!(s.panels.len(), 6);
    let area: f64 = s.panels.iter().map(|p| p.area_m2).sum();
    assert!((area - 2.0 * (0.1 * 0.1 + 2.0 * 0.1 * 0.34)).abs() < 1e-12);
}

#[test]
fn unknown_keys_are_refused() {
    let bad = TOML_TEXT.replacen("cd = 2.2\n", "cd = 2.2\ncdd = 1.0\n", 1);
    assert!(toml::from_str::<File>(&bad).is_err());
    assert!(toml::from_str::<DisturbancesConfig>("k_dst_s = [1.0, 1.0, 1.0]").is_err());
    // Omitted keys take the PicSat defaults.
    let partial: DisturbancesConfig = toml::from_str("srp = false").expect("partial");
    assert!(!partial.srp);
    assert_eq!(partial.k_dst, DisturbancesConfig::default().k_dst);
}

fn panel() -> PanelConfig {
    SurfacesConfig::picsat().panels[0].clone()
}

fn keys(cfg: &SurfacesConfig) -> Vec<String> {
    cfg.validate()
        .expect_err("must be invalid")
        .into_iter()
        .map(|(k, _)| k)
        .collect()
}

#[test]
fn invalid_panel_coefficients_name_the_key() {
    let mut cfg = SurfacesConfig::picsat();
    cfg.panels[2].c_specular = 1.3;
    assert_eq!(keys(&cfg), ["panels[2].c_specular"]);

    let mut cfg = SurfacesConfig::picsat();
    cfg.panels[4].c_absorbed = -0.1;
    assert_eq!(keys(&cfg), ["panels[4].c_absorbed"]);

    // Each within [0, 1] but the sum above 1: the panel is named.
    let mut cfg = SurfacesConfig::picsat();
    (
        cfg.panels[0].c_absorbed,
        cfg.panels[0].c_specular,
        cfg.panels[0].c_diffuse,
    ) = (0.5, 0.4, 0.3);
    let errs = cfg.validate().expect_err("sum > 1");
    assert_eq!(errs.len(), 1);
    assert_eq!(errs[0].0, "panels[0]");
    assert!(errs[0].1.contains("≤ 1"), "{}", errs[0].1);

    let mut cfg = SurfacesConfig::picsat();
    cfg.panels[5].c_diffuse = f64::NAN;
    assert_eq!(keys(&cfg), ["panels[5].c_diffuse"]);
}

#[test]
fn other_invalid_panel_values_name_the_key() {
    let mut cfg = SurfacesConfig::picsat();
    cfg.panels[1].area_m2 = 0.0;
    cfg.panels[3].normal_s = [0.0; 3];
    cfg.panels[3].cd = -2.2;
    cfg.panels[0].cop_s_m = [f64::INFINITY, 0.0, 0.0];
    assert_eq!(
        keys(&cfg),
        [
            "panels[0].cop_s_m",
            "panels[1].area_m2",
            "panels[3].normal_s",
            "panels[3].cd"
        ]
    );

    let mut cfg = SurfacesConfig::picsat();
    cfg.panels.push(panel()); // duplicate "+X"
    assert_eq!(keys(&cfg), ["panels[6].name"]);
    // a non-finite centre of mass is refused by the model
    let err =
        SurfaceModel::from_config(&SurfacesConfig::picsat(), Vector3::new(0.0, f64::NAN, 0.0))
            .expect_err("NaN CoM");
    assert_eq!(err[0].0, "com_s_m");

    let cfg = SurfacesConfig { panels: vec![] };
    assert_eq!(keys(&cfg), ["panels"]);
    assert!(SurfaceModel::from_config(&cfg, Vector3::zeros()).is_err());
}

#[test]
fn other_sections_validate() {
    let d = DisturbancesConfig {
        k_dst: [1.0, -0.5, f64::NAN],
        m_mag_s_am2: [0.0, f64::INFINITY, 0.0],
        ..DisturbancesConfig::default()
    };
    let errs: Vec<String> = d
        .validate()
        .expect_err("invalid")
        .into_iter()
        .map(|(k, _)| k)
        .collect();
    assert_eq!(errs, ["m_mag_s_am2", "k_dst[1]", "k_dst[2]"]);
    assert!(DisturbanceModel::new(
        &d,
        SurfaceModel::picsat(),
        SolarPressure::default(),
        Vector3::new(0.01, 0.04, 0.05),
        UnitQuaternion::identity()
    )
    .is_err());

    let f = SurfaceForcesConfig {
        cannonball_cr: -1.0,
        ..SurfaceForcesConfig::default()
    };
    let errs = f.validate().expect_err("invalid");
    assert_eq!(errs[0].0, "cannonball_cr");

    let s = SolarPressure {
        reference_distance_m: 0.0,
        ..SolarPressure::default()
    };
    assert_eq!(
        s.validate().expect_err("invalid")[0].0,
        "reference_distance_m"
    );
}

#[test]
fn normals_are_normalised_on_load() {
    let mut cfg = SurfacesConfig::picsat();
    cfg.panels[0].normal_s = [2.0, 0.0, 0.0];
    let m = SurfaceModel::from_config(&cfg, Vector3::new(0.0, 0.0, 0.02)).expect("valid");
    assert_eq!(m.panels()[0].normal_s, Vector3::x());
    // Lever arms are about the centre of mass.
    assert_eq!(m.panels()[4].arm_s_m, Vector3::new(0.0, 0.0, 0.17 - 0.02));
}
