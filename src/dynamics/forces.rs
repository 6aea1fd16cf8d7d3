//! The orbital accelerations of eq. 3, each an [`Acceleration`] for the Cowell propagator
//! (`orbit.rs`): Earth gravity (EGM2008 field, [`EarthGravity`]), third bodies (paper A26,
//! [`ThirdBody`]), and the surface forces drag (A24) and solar radiation pressure (A25), either
//! from the attitude-dependent panel model (the same panels as the torques) or from a
//! cannonball ([`SurfaceForceAcceleration`]).
//!
//! Cannonball forms, as in Orekit's `IsotropicDrag` and `IsotropicRadiationSingleCoefficient`
//! (Montenbruck & Gill, *Satellite Orbits*, 2000, §3.5 drag and §3.4 SRP):
//! * drag `a = −½ ρ (C_d A / m) |v_rel| v_rel`, v_rel relative to the co-rotating atmosphere;
//! * SRP `a = ν · P_ref (D_ref/d)² · C_r A/m · û`, û the unit vector from the Sun to the
//!   spacecraft and d their distance.
//!
//! Frames: inputs and outputs in GCRF; the panel forms need `q_s_i`, the rotation from GCRF to S
//! (`v_s = q_s_i * v_i`; with the plant's `q_a_i` and `q_a_s`, `q_s_i = q_a_s⁻¹ ⊗ q_a_i`).
//! Allocation-free.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::dynamics::orbit::{Acceleration, ForceContext, Needs};
use crate::dynamics::surfaces::{SolarPressure, SurfaceModel};
use crate::env::gravity::{GravityField, GravityKind};

/// Earth gravity (central term + harmonics) evaluated in ITRF and rotated back to GCRF.
pub struct EarthGravity {
    field: GravityField,
}

impl EarthGravity {
    pub fn new(field: GravityField) -> Self {
        Self { field }
    }
    pub fn field(&self) -> &GravityField {
        &self.field
    }
}

impl Acceleration for EarthGravity {
    fn name(&self) -> &'static str {
        "earth-gravity"
    }
    fn needs(&self) -> Needs {
        Needs {
            earth_rotation: self.field.kind() != GravityKind::PointMass,
            ..Needs::default()
        }
    }
    #[inline]
    fn accel_gcrf_mps2(
        &mut self,
        ctx: &ForceContext,
        r: &Vector3<f64>,
        _v: &Vector3<f64>,
    ) -> Vector3<f64> {
        if self.field.kind() == GravityKind::PointMass {
            return self.field.accel_itrf_mps2(r);
        }
        let r_itrf = ctx.r_itrf_gcrf * r;
        ctx.r_itrf_gcrf
            .inverse_transform_vector(&self.field.accel_itrf_mps2(&r_itrf))
    }
}

/// Which third body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    Sun,
    Moon,
}

/// Third-body point-mass perturbation with the indirect term (paper eq. A26; Montenbruck & Gill
/// eq. 3.37).
pub struct ThirdBody {
    pub body: Body,
    pub gm_m3s2: f64,
}

impl Acceleration for ThirdBody {
    fn name(&self) -> &'static str {
        match self.body {
            Body::Sun => "sun",
            Body::Moon => "moon",
        }
    }
    fn needs(&self) -> Needs {
        Needs {
            sun: self.body == Body::Sun,
            moon: self.body == Body::Moon,
            ..Needs::default()
        }
    }
    #[inline]
    fn accel_gcrf_mps2(
        &mut self,
        ctx: &ForceContext,
        r: &Vector3<f64>,
        _v: &Vector3<f64>,
    ) -> Vector3<f64> {
        let rb = match self.body {
            Body::Sun => ctx.sun_gcrf_m,
            Body::Moon => ctx.moon_gcrf_m,
        };
        let d = rb - r; // body relative to spacecraft
        let dn = d.norm();
        let rbn = rb.norm();
        self.gm_m3s2 * (d / (dn * dn * dn) - rb / (rbn * rbn * rbn))
    }
}

/// Which geometry the orbital surface forces use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceForceGeometry {
    /// The panel model, attitude dependent (A24–A25 with A16–A20).
    Panels,
    /// A sphere with constant coefficients.
    Cannonball,
}

/// `[surface_forces]`: the geometry of the orbital drag and SRP accelerations. Whether they
/// act at all is `forces.drag` / `forces.srp` (the one list of orbit forces, eq. 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurfaceForcesConfig {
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
            // PicSat: the same panels as the torques (paper A24-A25 use the A16-A20 forces).
            geometry: SurfaceForceGeometry::Panels,
            // Cannonball values of the Orekit reference run (`tests/data/README.md`, case (d)):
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
    drag: bool,
    srp: bool,
}

impl SurfaceForces {
    /// Both terms on; see [`SurfaceForces::with_terms`].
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
            drag: true,
            srp: true,
        })
    }

    /// The same model with drag (A24) and SRP (A25) switched on or off.
    pub fn with_terms(mut self, drag: bool, srp: bool) -> Self {
        self.drag = drag;
        self.srp = srp;
        self
    }

    /// Whether drag / SRP are on.
    pub fn terms(&self) -> (bool, bool) {
        (self.drag, self.srp)
    }

    /// The geometry in use.
    pub fn geometry(&self) -> SurfaceForceGeometry {
        self.cfg.geometry
    }

    pub fn accelerations(&self, inp: &SurfaceForceInputs) -> SurfaceAccelerations {
        let mut out = SurfaceAccelerations::default();
        let c = &self.cfg;
        match c.geometry {
            SurfaceForceGeometry::Panels => {
                if self.drag {
                    out.drag_gcrf_mps2 = panel_drag_accel(
                        &self.surfaces,
                        inp.rho_kgm3,
                        &inp.v_rel_gcrf_mps,
                        &inp.q_s_i,
                        inp.mass_kg,
                    );
                }
                if self.srp {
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
                if self.drag {
                    out.drag_gcrf_mps2 = cannonball_drag_accel(
                        inp.rho_kgm3,
                        c.cannonball_cd,
                        c.cannonball_drag_area_m2,
                        inp.mass_kg,
                        &inp.v_rel_gcrf_mps,
                    );
                }
                if self.srp {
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

/// The surface forces as a term of eq. 4 in the orbit integrator: evaluated in every stage with
/// the stage's density, co-rotating relative velocity, Sun and visible solar fraction from the
/// [`ForceContext`] (filled by the environment), and the attitude held over the orbit step
/// (`q_s_i = q_a_s⁻¹ ⊗ q_a_i`) for the panel geometry.
pub struct SurfaceForceAcceleration {
    forces: SurfaceForces,
    /// S → A (`v_a = q_a_s * v_s`, eq. A5).
    q_a_s: UnitQuaternion<f64>,
}

impl SurfaceForceAcceleration {
    pub fn new(forces: SurfaceForces, q_a_s: UnitQuaternion<f64>) -> Self {
        Self { forces, q_a_s }
    }

    pub fn forces(&self) -> &SurfaceForces {
        &self.forces
    }
}

impl Acceleration for SurfaceForceAcceleration {
    fn name(&self) -> &'static str {
        match self.forces.terms() {
            (true, true) => "drag+srp",
            (true, false) => "drag",
            (false, true) => "srp",
            (false, false) => "surface-forces(off)",
        }
    }

    fn needs(&self) -> Needs {
        let (drag, srp) = self.forces.terms();
        Needs {
            atmosphere: drag,
            sun: srp,
            eclipse: srp,
            ..Needs::default()
        }
    }

    #[inline]
    fn accel_gcrf_mps2(
        &mut self,
        ctx: &ForceContext,
        r_gcrf_m: &Vector3<f64>,
        _v_gcrf_mps: &Vector3<f64>,
    ) -> Vector3<f64> {
        let a = self.forces.accelerations(&SurfaceForceInputs {
            rho_kgm3: ctx.rho_kgm3,
            v_rel_gcrf_mps: ctx.v_rel_gcrf_mps,
            r_sat_gcrf_m: *r_gcrf_m,
            r_sun_gcrf_m: ctx.sun_gcrf_m,
            sunlit_fraction: ctx.sunlit_fraction,
            q_s_i: self.q_a_s.inverse() * ctx.q_a_i,
            mass_kg: ctx.mass_kg,
        });
        a.drag_gcrf_mps2 + a.srp_gcrf_mps2
    }
}
