//! The spacecraft's outer surface as flat panels, and the aerodynamic and radiation-pressure
//! loads on them (paper A16–A21; forces reused by A24–A25).
//!
//! Each panel has an area, an outward unit normal in S, a centre of pressure in S (S: geometric
//! centre of the spacecraft, paper A.1.3), a drag coefficient and the fractions of incident
//! sunlight absorbed, reflected specularly and reflected diffusely (0 ≤ sum ≤ 1; the rest is
//! transmitted and exerts no force). Torques are about the centre of mass: the lever arm of a
//! panel is its centre of pressure minus the centre of mass, both in S.
//!
//! No self-shadowing is modelled: exact for a convex body such as the default 3U box (every
//! panel facing the flow or the Sun is then unobstructed), approximate for deployables.
//!
//! Evaluation allocates nothing: the panel list is built once from the configuration.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// PicSat's centre of mass in S (m), the default of `spacecraft.com_s_m` (config.rs documents
/// the estimate).
pub const PICSAT_COM_S_M: [f64; 3] = [0.002, -0.001, -0.015];

use crate::constants::{SRP_D_REF_M, SRP_P_REF_NPM2};

/// Solar radiation pressure scaling (`[environment.solar_pressure]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolarPressure {
    /// Pressure at `reference_distance_m` (N m⁻²).
    pub p_ref_npm2: f64,
    /// Reference distance (m).
    pub reference_distance_m: f64,
}

impl Default for SolarPressure {
    fn default() -> Self {
        SolarPressure {
            p_ref_npm2: SRP_P_REF_NPM2,
            reference_distance_m: SRP_D_REF_M,
        }
    }
}

impl SolarPressure {
    /// Local pressure ν · P_ref · (D_ref / d)² (N m⁻²) at Sun distance `d_sun_m`, with `sunlit`
    /// the visible fraction of the solar disk (`env::eclipse`). Zero for a non-positive or
    /// non-finite distance.
    pub fn at(&self, d_sun_m: f64, sunlit: f64) -> f64 {
        if !(d_sun_m.is_finite() && d_sun_m > 0.0) {
            return 0.0;
        }
        let ratio = self.reference_distance_m / d_sun_m;
        sunlit.clamp(0.0, 1.0) * self.p_ref_npm2 * ratio * ratio
    }

    /// Errors as (key relative to this section, message).
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        let mut errs = Vec::new();
        if !(self.p_ref_npm2.is_finite() && self.p_ref_npm2 >= 0.0) {
            errs.push((
                "p_ref_npm2".into(),
                format!("must be ≥ 0, got {}", self.p_ref_npm2),
            ));
        }
        if !(self.reference_distance_m.is_finite() && self.reference_distance_m > 0.0) {
            errs.push((
                "reference_distance_m".into(),
                format!("must be > 0, got {}", self.reference_distance_m),
            ));
        }
        if errs.is_empty() {
            Ok(())
        } else {
            Err(errs)
        }
    }
}

/// One panel as written in the configuration (`[[spacecraft.surfaces.panels]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelConfig {
    /// Free-form name, unique within the spacecraft (used in messages).
    pub name: String,
    /// Panel area (m²).
    pub area_m2: f64,
    /// Outward normal in S (normalised on load; must not be zero).
    pub normal_s: [f64; 3],
    /// Centre of pressure in S (m), from the geometric centre.
    pub cop_s_m: [f64; 3],
    /// Drag coefficient of the panel (paper A16).
    pub cd: f64,
    /// Fraction of incident sunlight absorbed (paper A18, c_ra).
    pub c_absorbed: f64,
    /// Fraction reflected specularly (paper A19, c_rr).
    pub c_specular: f64,
    /// Fraction reflected diffusely, Lambertian (paper A20, c_rd).
    pub c_diffuse: f64,
}

/// `[surfaces]`: the panel list. The centre of mass the torques are taken about is the
/// spacecraft's (`spacecraft.com_s_m`, the one CAD-like value of the scenario), passed to
/// [`SurfaceModel::from_config`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurfacesConfig {
    /// The outer surface.
    pub panels: Vec<PanelConfig>,
}

/// PicSat 3U envelope 0.1 × 0.1 × 0.34 m, long axis along Z_S (CubeSat Design Specification
/// rev. 14, 3U: 100 × 100 × 340.5 mm; paper §3, Fig. 4: three units stacked along the axis normal
/// to the antenna side, Z_S by A.1.3). Half-widths (m) and face areas (m²):
const PICSAT_HALF_X_M: f64 = 0.05;
const PICSAT_HALF_Y_M: f64 = 0.05;
const PICSAT_HALF_Z_M: f64 = 0.17;
/// ±X and ±Y faces: 0.1 × 0.34 m.
const PICSAT_SIDE_AREA_M2: f64 = 0.034;
/// ±Z faces: 0.1 × 0.1 m.
const PICSAT_END_AREA_M2: f64 = 0.01;
/// Free-molecular flat-plate drag coefficient: the customary 2.2 (Vallado 4th ed. §8.6.2;
/// Cook 1965), also the Orekit reference's Cd.
const PICSAT_CD: f64 = 2.2;
/// Long faces, covered by body-mounted triple-junction GaAs cells with cover glass: solar
/// absorptance ≈ 0.91 (Azur Space 3G30C datasheet), lowered for the anodised frame rails to 0.88;
/// the rest mostly specular (cover-glass Fresnel reflection), a little diffuse (engineering
/// estimate).
const PICSAT_SIDE_OPTICS: (f64, f64, f64) = (0.88, 0.08, 0.04);
/// End faces: anodised aluminium structure and PCB, matte: absorptance ≈ 0.4 (clear anodise,
/// Gilmore, *Spacecraft Thermal Control Handbook* vol. 1, App. A), the rest mostly diffuse.
const PICSAT_END_OPTICS: (f64, f64, f64) = (0.40, 0.10, 0.50);

impl SurfacesConfig {
    /// The PicSat 3U box: six faces at the envelope's face centres.
    pub fn picsat() -> Self {
        let face =
            |name: &str, n: [f64; 3], half: f64, area: f64, optics: (f64, f64, f64)| PanelConfig {
                name: name.to_string(),
                area_m2: area,
                normal_s: n,
                cop_s_m: [n[0] * half, n[1] * half, n[2] * half],
                cd: PICSAT_CD,
                c_absorbed: optics.0,
                c_specular: optics.1,
                c_diffuse: optics.2,
            };
        let (hx, hy, hz) = (PICSAT_HALF_X_M, PICSAT_HALF_Y_M, PICSAT_HALF_Z_M);
        let (sa, ea) = (PICSAT_SIDE_AREA_M2, PICSAT_END_AREA_M2);
        let side = PICSAT_SIDE_OPTICS;
        let end = PICSAT_END_OPTICS;
        SurfacesConfig {
            panels: vec![
                face("+X", [1.0, 0.0, 0.0], hx, sa, side),
                face("-X", [-1.0, 0.0, 0.0], hx, sa, side),
                face("+Y", [0.0, 1.0, 0.0], hy, sa, side),
                face("-Y", [0.0, -1.0, 0.0], hy, sa, side),
                face("+Z", [0.0, 0.0, 1.0], hz, ea, end),
                face("-Z", [0.0, 0.0, -1.0], hz, ea, end),
            ],
        }
    }

    /// Check every value; errors are (key path relative to this section, message), e.g.
    /// `("panels[2].c_specular", "must be in [0, 1], got 1.3")`.
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        let mut errs: Vec<(String, String)> = Vec::new();
        let finite3 = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
        if self.panels.is_empty() {
            errs.push((
                "panels".into(),
                "at least one panel is required (switch drag and SRP off instead)".into(),
            ));
        }
        for (i, p) in self.panels.iter().enumerate() {
            let key = |k: &str| format!("panels[{i}].{k}");
            if p.name.trim().is_empty() {
                errs.push((key("name"), "must not be empty".into()));
            } else if self.panels[..i].iter().any(|q| q.name == p.name) {
                errs.push((
                    key("name"),
                    format!("`{}` is used by another panel", p.name),
                ));
            }
            if !(p.area_m2.is_finite() && p.area_m2 > 0.0) {
                errs.push((key("area_m2"), format!("must be > 0, got {}", p.area_m2)));
            }
            let n = Vector3::from(p.normal_s);
            if !finite3(&p.normal_s) || n.norm() < 1e-9 {
                errs.push((
                    key("normal_s"),
                    format!("must be a finite non-zero vector, got {:?}", p.normal_s),
                ));
            }
            if !finite3(&p.cop_s_m) {
                errs.push((key("cop_s_m"), "must be finite".into()));
            }
            if !(p.cd.is_finite() && p.cd >= 0.0) {
                errs.push((key("cd"), format!("must be ≥ 0, got {}", p.cd)));
            }
            let mut coeffs_ok = true;
            for (k, v) in [
                ("c_absorbed", p.c_absorbed),
                ("c_specular", p.c_specular),
                ("c_diffuse", p.c_diffuse),
            ] {
                if !(0.0..=1.0).contains(&v) {
                    errs.push((key(k), format!("must be in [0, 1], got {v}")));
                    coeffs_ok = false;
                }
            }
            let sum = p.c_absorbed + p.c_specular + p.c_diffuse;
            if coeffs_ok && sum > 1.0 + 1e-9 {
                errs.push((
                    format!("panels[{i}]"),
                    format!("c_absorbed + c_specular + c_diffuse = {sum} must be ≤ 1"),
                ));
            }
        }
        if errs.is_empty() {
            Ok(())
        } else {
            Err(errs)
        }
    }
}

impl Default for SurfacesConfig {
    fn default() -> Self {
        SurfacesConfig::picsat()
    }
}

/// A panel ready for evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Panel {
    pub area_m2: f64,
    /// Outward unit normal in S.
    pub normal_s: Vector3<f64>,
    /// Lever arm in S: centre of pressure minus centre of mass (m).
    pub arm_s_m: Vector3<f64>,
    pub cd: f64,
    pub c_absorbed: f64,
    pub c_specular: f64,
    pub c_diffuse: f64,
}

/// Force (N) and torque about the centre of mass (N·m), both in S.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfaceLoads {
    pub force_s_n: Vector3<f64>,
    pub torque_s_nm: Vector3<f64>,
}

/// The validated panel model.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceModel {
    panels: Vec<Panel>,
    com_s_m: Vector3<f64>,
}

impl SurfaceModel {
    /// Validate and build, with the centre of mass `com_s_m` (in S, from the geometric centre:
    /// `spacecraft.com_s_m`; a non-zero offset is what makes drag and SRP torques appear on a
    /// symmetric box, paper Fig. 13). Errors as [`SurfacesConfig::validate`], plus
    /// `com_s_m` if it is not finite.
    pub fn from_config(
        cfg: &SurfacesConfig,
        com_s_m: Vector3<f64>,
    ) -> Result<Self, Vec<(String, String)>> {
        cfg.validate()?;
        if !com_s_m.iter().all(|x| x.is_finite()) {
            return Err(vec![("com_s_m".into(), "must be finite".into())]);
        }
        let com = com_s_m;
        let panels = cfg
            .panels
            .iter()
            .map(|p| Panel {
                area_m2: p.area_m2,
                normal_s: Vector3::from(p.normal_s).normalize(),
                arm_s_m: Vector3::from(p.cop_s_m) - com,
                cd: p.cd,
                c_absorbed: p.c_absorbed,
                c_specular: p.c_specular,
                c_diffuse: p.c_diffuse,
            })
            .collect();
        Ok(SurfaceModel {
            panels,
            com_s_m: com,
        })
    }

    /// The PicSat default panels about the PicSat default centre of mass
    /// ([`PICSAT_COM_S_M`], = `SpacecraftConfig::default().com_s_m`).
    pub fn picsat() -> Self {
        match SurfaceModel::from_config(&SurfacesConfig::picsat(), Vector3::from(PICSAT_COM_S_M)) {
            Ok(m) => m,
            Err(e) => unreachable!("PicSat default surfaces are invalid: {e:?}"),
        }
    }

    pub fn panels(&self) -> &[Panel] {
        &self.panels
    }

    /// Centre of mass in S (m).
    pub fn com_s_m(&self) -> Vector3<f64> {
        self.com_s_m
    }

    /// Aerodynamic loads (paper A16, corrected: dF = −½ C_D ρ |v_rel|² (n̂·v̂) v̂ dA on panels
    /// facing the flow, n̂·v̂ > 0; the paper prints ρ_rel² for ρ v_rel²) and their torque about the
    /// centre of mass (A17). `v_rel_s_mps`: velocity of the spacecraft relative to the
    /// atmosphere, in S.
    pub fn drag(&self, rho_kgm3: f64, v_rel_s_mps: &Vector3<f64>) -> SurfaceLoads {
        let v2 = v_rel_s_mps.norm_squared();
        if v2 == 0.0 || rho_kgm3 <= 0.0 || !v2.is_finite() {
            return SurfaceLoads::default();
        }
        let v_hat = v_rel_s_mps / v2.sqrt();
        let q = 0.5 * rho_kgm3 * v2; // dynamic pressure
        let mut out = SurfaceLoads::default();
        for p in &self.panels {
            let cos_a = p.normal_s.dot(&v_hat);
            if cos_a > 0.0 {
                let f = v_hat * (-q * p.cd * p.area_m2 * cos_a);
                out.force_s_n += f;
                out.torque_s_nm += p.arm_s_m.cross(&f);
            }
        }
        out
    }

    /// Solar-radiation-pressure loads for a local pressure `pressure_npm2` (already scaled by
    /// the Sun distance and the eclipse fraction) and the unit vector `sun_hat_s` from the
    /// spacecraft to the Sun, in S. Per illuminated panel (cos θ = n̂·ŝ > 0), with the absorbed,
    /// specular and Lambertian-diffuse parts of Wertz 1978 §17.2.2 (absorbed + specular as in
    /// Montenbruck & Gill §3.4.1):
    ///
    /// `dF = −P A cos θ [ (c_a + c_d) ŝ + 2 (c_s cos θ + c_d/3) n̂ ]`
    ///
    /// i.e. absorbed −P c_a cos θ ŝ (A18), specular −2P c_s cos²θ n̂ (A19 as it should read),
    /// diffuse −P c_d cos θ (ŝ + ⅔ n̂) (A20 as it should read). The paper's printed A19 has
    /// (1 − c_rr) multiplying the incident direction and no 2 c_rr cos θ n̂ term, and its A20
    /// puts c_rd on the ⅔ alone; both contradict the derivation (force = incident momentum minus
    /// reflected momentum) and the paper's own constraint 0 ≤ c_ra + c_rr + c_rd ≤ 1.
    /// Torque about the centre of mass (A21).
    pub fn srp(&self, pressure_npm2: f64, sun_hat_s: &Vector3<f64>) -> SurfaceLoads {
        let mut out = SurfaceLoads::default();
        if pressure_npm2 <= 0.0 || !pressure_npm2.is_finite() {
            return out;
        }
        for p in &self.panels {
            let cos_t = p.normal_s.dot(sun_hat_s);
            if cos_t > 0.0 {
                let k = -pressure_npm2 * p.area_m2 * cos_t;
                let f = sun_hat_s * (k * (p.c_absorbed + p.c_diffuse))
                    + p.normal_s * (k * 2.0 * (p.c_specular * cos_t + p.c_diffuse / 3.0));
                out.force_s_n += f;
                out.torque_s_nm += p.arm_s_m.cross(&f);
            }
        }
        out
    }
}

impl Default for SurfaceModel {
    fn default() -> Self {
        SurfaceModel::picsat()
    }
}
