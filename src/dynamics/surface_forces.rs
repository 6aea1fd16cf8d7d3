//! Orbital accelerations from surface forces: drag (paper A24) and solar radiation pressure
//! (A25), either from the attitude-dependent panel model (the same panels as the torques) or
//! from a cannonball.
//!
//! Cannonball forms, as in the Orekit reference (shared oracles README §4 (d)):
//! * drag `a = −½ ρ (C_d A / m) |v_rel| v_rel`, v_rel relative to the co-rotating atmosphere;
//! * SRP `a = ν · P_ref (D_ref/d)² · C_r A/m · û`, û the unit vector from the Sun to the
//!   spacecraft and d their distance (Orekit `IsotropicRadiationSingleCoefficient`).
//!
//! Frames: inputs and outputs in GCRF; the panel forms need `q_s_i`, the rotation from GCRF to S
//! (`v_s = q_s_i * v_i`; with the plant's `q_a_i` and `q_a_s`, `q_s_i = q_a_s⁻¹ ⊗ q_a_i`).
//! Allocation-free.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::dynamics::surfaces::{SolarPressure, SurfaceModel};

/// Which geometry the orbital surface forces use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceForceGeometry {
    /// The panel model, attitude dependent (A24–A25 with A16–A20).
    Panels,
    /// A sphere with constant coefficients.
    Cannonball,
}

/// `[orbit.surface_forces]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurfaceForcesConfig {
    /// Drag acceleration on/off (A24).
    pub drag: bool,
    /// SRP acceleration on/off (A25).
    pub srp: bool,
    /// "panels" or "cannonball".
    pub geometry: SurfaceForceGeometry,
    /// Cannonball drag coefficient.
    pub cannonball_cd: f64,
    /// Cannonball drag area (m²).
    pub cannonball_drag_area_m2: f64,
    /// Cannonball radiation-pressure coefficient C_r (1 + reflectivity).
    pub cannonball_cr: f64,
    /// Cannonball SRP area (m²).
    pub cannonball_srp_area_m2: f64,
}

impl Default for SurfaceForcesConfig {
    fn default() -> Self {
        SurfaceForcesConfig {
            drag: true,
            srp: true,
            // PicSat: the same panels as the torques (paper A24-A25 use the A16-A20 forces).
            geometry: SurfaceForceGeometry::Panels,
            // Cannonball values of the Orekit reference run (oracles README §4 (d)):
            // Cd = 2.2, A = 0.03 m², Cr = 1.5; 0.03 m² is a 3U's long side (0.1 × 0.3 m).
            cannonball_cd: 2.2,
            cannonball_drag_area_m2: 0.03,
            cannonball_cr: 1.5,
            cannonball_srp_area_m2: 0.03,
        }
    }
}

impl SurfaceForcesConfig {
    /// Errors as (key relative to this section, message).
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        let mut errs = Vec::new();
        for (k, v) in [
            ("cannonball_cd", self.cannonball_cd),
            ("cannonball_drag_area_m2", self.cannonball_drag_area_m2),
            ("cannonball_cr", self.cannonball_cr),
            ("cannonball_srp_area_m2", self.cannonball_srp_area_m2),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                errs.push((k.to_string(), format!("must be ≥ 0, got {v}")));
            }
        }
        if errs.is_empty() {
            Ok(())
        } else {
            Err(errs)
        }
    }
}

/// Velocity relative to an atmosphere co-rotating with the Earth: `v − ω_E × r` (GCRF).
pub fn v_rel_corotating(
    r_gcrf_m: &Vector3<f64>,
    v_gcrf_mps: &Vector3<f64>,
    omega_earth_gcrf_radps: &Vector3<f64>,
) -> Vector3<f64> {
    v_gcrf_mps - omega_earth_gcrf_radps.cross(r_gcrf_m)
}

/// Cannonball drag: `−½ ρ (C_d A / m) |v_rel| v_rel` (m s⁻²). Zero for a non-positive mass.
pub fn cannonball_drag_accel(
    rho_kgm3: f64,
    cd: f64,
    area_m2: f64,
    mass_kg: f64,
    v_rel_mps: &Vector3<f64>,
) -> Vector3<f64> {
    if mass_kg <= 0.0 || rho_kgm3 <= 0.0 {
        return Vector3::zeros();
    }
    v_rel_mps * (-0.5 * rho_kgm3 * cd * area_m2 / mass_kg * v_rel_mps.norm())
}

/// Cannonball SRP: `ν P_ref (D_ref/d)² C_r A/m` along Sun → spacecraft (m s⁻²).
pub fn cannonball_srp_accel(
    r_sat_gcrf_m: &Vector3<f64>,
    r_sun_gcrf_m: &Vector3<f64>,
    sunlit_fraction: f64,
    cr: f64,
    area_m2: f64,
    mass_kg: f64,
    solar: &SolarPressure,
) -> Vector3<f64> {
    let from_sun = r_sat_gcrf_m - r_sun_gcrf_m;
    let d = from_sun.norm();
    let p = solar.at(d, sunlit_fraction);
    if mass_kg <= 0.0 || p == 0.0 {
        return Vector3::zeros();
    }
    from_sun * (p * cr * area_m2 / (mass_kg * d))
}

/// Panel drag acceleration in GCRF (A24 with A16): the panel forces in S, rotated to GCRF.
pub fn panel_drag_accel(
    surfaces: &SurfaceModel,
    rho_kgm3: f64,
    v_rel_gcrf_mps: &Vector3<f64>,
    q_s_i: &UnitQuaternion<f64>,
    mass_kg: f64,
) -> Vector3<f64> {
    if mass_kg <= 0.0 {
        return Vector3::zeros();
    }
    let f_s = surfaces.drag(rho_kgm3, &(q_s_i * v_rel_gcrf_mps)).force_s_n;
    q_s_i.inverse_transform_vector(&f_s) / mass_kg
}

/// Panel SRP acceleration in GCRF (A25 with A18–A20).
pub fn panel_srp_accel(
    surfaces: &SurfaceModel,
    r_sat_gcrf_m: &Vector3<f64>,
    r_sun_gcrf_m: &Vector3<f64>,
    sunlit_fraction: f64,
    q_s_i: &UnitQuaternion<f64>,
    mass_kg: f64,
    solar: &SolarPressure,
) -> Vector3<f64> {
    let to_sun = r_sun_gcrf_m - r_sat_gcrf_m;
    let d = to_sun.norm();
    let p = solar.at(d, sunlit_fraction);
    if mass_kg <= 0.0 || p == 0.0 {
        return Vector3::zeros();
    }
    let f_s = surfaces.srp(p, &(q_s_i * (to_sun / d))).force_s_n;
    q_s_i.inverse_transform_vector(&f_s) / mass_kg
}

/// Instantaneous inputs of the orbital surface forces (GCRF, SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceForceInputs {
    pub rho_kgm3: f64,
    /// Velocity relative to the co-rotating atmosphere ([`v_rel_corotating`]).
    pub v_rel_gcrf_mps: Vector3<f64>,
    pub r_sat_gcrf_m: Vector3<f64>,
    pub r_sun_gcrf_m: Vector3<f64>,
    pub sunlit_fraction: f64,
    /// GCRF → S.
    pub q_s_i: UnitQuaternion<f64>,
    pub mass_kg: f64,
}

/// Drag and SRP accelerations (GCRF, m s⁻²), each zero when switched off.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfaceAccelerations {
    pub drag_gcrf_mps2: Vector3<f64>,
    pub srp_gcrf_mps2: Vector3<f64>,
}

/// The configured orbital surface-force model.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceForces {
    cfg: SurfaceForcesConfig,
    surfaces: SurfaceModel,
    solar: SolarPressure,
}

impl SurfaceForces {
    pub fn new(
        cfg: &SurfaceForcesConfig,
        surfaces: SurfaceModel,
        solar: SolarPressure,
    ) -> Result<Self, Vec<(String, String)>> {
        cfg.validate()?;
        solar.validate()?;
        Ok(SurfaceForces {
            cfg: cfg.clone(),
            surfaces,
            solar,
        })
    }

    pub fn accelerations(&self, inp: &SurfaceForceInputs) -> SurfaceAccelerations {
        let mut out = SurfaceAccelerations::default();
        let c = &self.cfg;
        match c.geometry {
            SurfaceForceGeometry::Panels => {
                if c.drag {
                    out.drag_gcrf_mps2 = panel_drag_accel(
                        &self.surfaces,
                        inp.rho_kgm3,
                        &inp.v_rel_gcrf_mps,
                        &inp.q_s_i,
                        inp.mass_kg,
                    );
                }
                if c.srp {
                    out.srp_gcrf_mps2 = panel_srp_accel(
                        &self.surfaces,
                        &inp.r_sat_gcrf_m,
                        &inp.r_sun_gcrf_m,
                        inp.sunlit_fraction,
                        &inp.q_s_i,
                        inp.mass_kg,
                        &self.solar,
                    );
                }
            }
            SurfaceForceGeometry::Cannonball => {
                if c.drag {
                    out.drag_gcrf_mps2 = cannonball_drag_accel(
                        inp.rho_kgm3,
                        c.cannonball_cd,
                        c.cannonball_drag_area_m2,
                        inp.mass_kg,
                        &inp.v_rel_gcrf_mps,
                    );
                }
                if c.srp {
                    out.srp_gcrf_mps2 = cannonball_srp_accel(
                        &inp.r_sat_gcrf_m,
                        &inp.r_sun_gcrf_m,
                        inp.sunlit_fraction,
                        c.cannonball_cr,
                        c.cannonball_srp_area_m2,
                        inp.mass_kg,
                        &self.solar,
                    );
                }
            }
        }
        out
    }
}
