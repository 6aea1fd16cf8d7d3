//! The ambient of the attitude step (what the spacecraft sees: field, Sun, Moon, density,
//! eclipse), and the disturbance torques it
//! produces (paper eq. 2 / 13 in eq. 1 / A15).
//!
//! Once per attitude step the plant evaluates, at the orbit state interpolated to the step
//! time ([`AmbientModel::sample`]):
//! * the Earth orientation (`frames::EarthOrientation`, interpolated precession-nutation);
//! * Sun and Moon (the interpolating `env::ephemeris::Ephemeris` cache);
//! * the geomagnetic field, IGRF in ITRF rotated to GCRF and A (`env::magnetic`, eq. A23);
//! * the visible solar fraction (`env::eclipse`, conical; sphere or WGS84 ellipsoid);
//! * the density, **interpolated** by the log-linear [`DensityCache`] between knots evaluated
//!   at the orbit-step ends ([`AmbientModel::push_density_knot`], NRLMSISE-00 with the
//!   same inputs as the orbit's drag: geodetic WGS84, UT1 day/seconds, apparent local time);
//! * the velocity relative to the atmosphere co-rotating with ITRF.
//!
//! These are held over the step; inside RK4 the attitude-dependent terms (every quantity
//! rotated into S with the stage attitude, and the gravity gradient's r̂ in A) are re-evaluated
//! in every stage ([`AmbientModel::stage_torque_a`]). The result of each evaluation is
//! an [`AmbientSample`]: the typed per-step sample the devices read their truth from (magnetometer:
//! `b_a_t`; star tracker: `sun_gcrf_m`, `moon_gcrf_m`).
//!
//! Frames: `q_a_i` GCRF → A (the attitude), `q_a_s` S → A (eq. A5), so GCRF → S is
//! `q_s_i = q_a_s⁻¹ ⊗ q_a_i`. Everything here allocates nothing after construction.

use hifitime::Epoch;
use nalgebra::{UnitQuaternion, Vector3};

use super::disturbances::{DisturbanceModel, DisturbanceTorques, TorqueInputs};
use super::orbit::OrbitFault;
use crate::env::atmosphere::{Atmosphere, AtmospherePoint, DensityCache};
use crate::env::eclipse::{sunlit_fraction, EclipseConfig};
use crate::env::ephemeris::Ephemeris;
use crate::env::magnetic::{decimal_year, Igrf};
use crate::frames::{geodetic_from_itrf, EarthOrientation};
use crate::time::s_from_ns;

/// The ambient at the spacecraft at one instant (the plant's time after a step), SI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AmbientSample {
    /// Nanoseconds since the scenario epoch.
    pub t_ns: i64,
    /// Geodetic WGS84 latitude, longitude (rad) and height (m) of the spacecraft.
    pub lat_rad: f64,
    pub lon_rad: f64,
    pub h_m: f64,
    /// Geomagnetic field (IGRF) at the spacecraft, GCRF, T.
    pub b_gcrf_t: Vector3<f64>,
    /// The same in A, T (magnetometer truth; magnetorquer torque m × B, eq. A13).
    pub b_a_t: Vector3<f64>,
    /// Geocentric Sun and Moon, GCRF, m (star-tracker exclusion truth).
    pub sun_gcrf_m: Vector3<f64>,
    pub moon_gcrf_m: Vector3<f64>,
    /// Unit vector from the spacecraft to the Sun, in A.
    pub sun_a_unit: Vector3<f64>,
    /// Visible fraction of the solar disk, 0 (umbra) … 1 (sunlit).
    pub sunlit_fraction: f64,
    /// Atmospheric mass density, kg m⁻³.
    pub rho_kgm3: f64,
    /// Velocity relative to the atmosphere co-rotating with ITRF, in GCRF and in A, m/s.
    pub v_rel_gcrf_mps: Vector3<f64>,
    pub v_rel_a_mps: Vector3<f64>,
    /// Every disturbance-torque term (in S, without K_dst) and the gained sum (eq. 13) in S
    /// and A, at this instant's attitude.
    pub torques: DisturbanceTorques,
}

/// Ambient quantities held over one attitude step (GCRF).
#[derive(Debug, Clone, Copy, Default)]
struct Held {
    r_gcrf_m: Vector3<f64>,
    b_gcrf_t: Vector3<f64>,
    /// Sun relative to the spacecraft.
    sun_rel_gcrf_m: Vector3<f64>,
    sunlit: f64,
    rho_kgm3: f64,
    v_rel_gcrf_mps: Vector3<f64>,
}

/// The models evaluated at the attitude rate (see the module docs).
#[derive(Debug, Clone)]
pub struct AmbientModel {
    earth: EarthOrientation,
    ephemeris: Ephemeris,
    igrf: Igrf,
    eclipse: EclipseConfig,
    atmosphere: Atmosphere,
    cache: DensityCache,
    disturbances: DisturbanceModel,
    any_torque: bool,
    q_s_a: UnitQuaternion<f64>,
    held: Held,
    sample: AmbientSample,
    fault: Option<OrbitFault>,
}

/// The smallest density kept by the cache (an exponential tail far above 1000 km underflows).
const RHO_FLOOR_KGM3: f64 = 1e-300;

impl AmbientModel {
    /// `q_a_s`: S → A (eq. A5); `disturbances` already built with the same `q_a_s`.
    pub fn new(
        earth: EarthOrientation,
        igrf: Igrf,
        eclipse: EclipseConfig,
        atmosphere: Atmosphere,
        disturbances: DisturbanceModel,
        q_a_s: UnitQuaternion<f64>,
    ) -> Self {
        let any_torque = disturbances.any_term();
        Self {
            earth,
            ephemeris: Ephemeris::new(),
            igrf,
            eclipse,
            atmosphere,
            cache: DensityCache::new(),
            disturbances,
            any_torque,
            q_s_a: q_a_s.inverse(),
            held: Held::default(),
            sample: AmbientSample::default(),
            fault: None,
        }
    }

    /// The disturbance model.
    pub fn disturbances(&self) -> &DisturbanceModel {
        &self.disturbances
    }

    /// True if at least one torque term is on (otherwise the plant skips the stage torques).
    pub fn has_torques(&self) -> bool {
        self.any_torque
    }

    /// The latest sample.
    pub fn latest(&self) -> &AmbientSample {
        &self.sample
    }

    /// A failure since the last call (the atmosphere at a density knot), then cleared.
    pub fn take_fault(&mut self) -> Option<OrbitFault> {
        self.fault.take()
    }

    /// Density at the spacecraft for a knot: the orbit-step end `t_ns` (strictly after the
    /// previous knot), with the same inputs as the orbit's drag. On an atmosphere error the
    /// previous knot's density is kept and the fault is reported by `take_fault`.
    pub fn push_density_knot(&mut self, t_ns: i64, epoch: Epoch, r_gcrf_m: &Vector3<f64>) {
        let f = self.earth.frame(epoch);
        let sun = self.ephemeris.sun_gcrf_m(epoch);
        let g = geodetic_from_itrf(f.r_itrf_gcrf * r_gcrf_m);
        let sun_itrf = f.r_itrf_gcrf * sun;
        let p = AtmospherePoint {
            epoch,
            lat_rad: g.lat_rad,
            lon_rad: g.lon_rad,
            h_m: g.h_m,
            lon_sun_rad: sun_itrf.y.atan2(sun_itrf.x),
            ut1_minus_utc_s: self.earth.eop().at(epoch).dut1_s,
        };
        let rho = match self.atmosphere.density_extended_kgm3(&p) {
            Ok(rho) => rho.max(RHO_FLOOR_KGM3),
            Err(error) => {
                if self.fault.is_none() {
                    self.fault = Some(OrbitFault::Atmosphere {
                        t_s: s_from_ns(t_ns),
                        error,
                    });
                }
                match self.cache.density_at(t_ns) {
                    Ok(rho) => rho,
                    Err(_) => RHO_FLOOR_KGM3,
                }
            }
        };
        // Only a non-increasing time can fail here (the density is finite and positive); the
        // plant pushes each orbit-step end once, in order.
        let _ = self.cache.push(t_ns, rho);
    }

    /// Evaluates the ambient at `t_ns` (`epoch`) for the orbit state `(r, v)` and the
    /// attitude `q_a_i`, holds it for the next attitude step and returns the sample.
    pub fn sample(
        &mut self,
        t_ns: i64,
        epoch: Epoch,
        r_gcrf_m: &Vector3<f64>,
        v_gcrf_mps: &Vector3<f64>,
        q_a_i: &UnitQuaternion<f64>,
    ) -> &AmbientSample {
        let f = self.earth.frame(epoch);
        let (sun, moon) = self.ephemeris.sun_moon_gcrf_m(epoch);
        let r_itrf = f.r_itrf_gcrf * r_gcrf_m;
        let g = geodetic_from_itrf(r_itrf);
        // eq. A23's B: IGRF in ITRF, rotated to GCRF.
        let b_gcrf = f
            .r_itrf_gcrf
            .inverse_transform_vector(&self.igrf.b_itrf_t(decimal_year(epoch), &r_itrf));
        let pole = f.r_itrf_gcrf.matrix().row(2).transpose();
        let sunlit = sunlit_fraction(r_gcrf_m, &sun, &self.eclipse.occulter(pole));
        let rho = self.cache.density_at(t_ns).unwrap_or(0.0);
        let omega_gcrf = f.omega_gcrf_radps();
        let v_rel = v_gcrf_mps - omega_gcrf.cross(r_gcrf_m);
        self.held = Held {
            r_gcrf_m: *r_gcrf_m,
            b_gcrf_t: b_gcrf,
            sun_rel_gcrf_m: sun - r_gcrf_m,
            sunlit,
            rho_kgm3: rho,
            v_rel_gcrf_mps: v_rel,
        };
        let torques = self.disturbances.torques(&self.torque_inputs(q_a_i));
        let sun_rel = sun - r_gcrf_m;
        let sun_n = sun_rel.norm();
        self.sample = AmbientSample {
            t_ns,
            lat_rad: g.lat_rad,
            lon_rad: g.lon_rad,
            h_m: g.h_m,
            b_gcrf_t: b_gcrf,
            b_a_t: q_a_i * b_gcrf,
            sun_gcrf_m: sun,
            moon_gcrf_m: moon,
            sun_a_unit: if sun_n > 0.0 {
                q_a_i * (sun_rel / sun_n)
            } else {
                Vector3::zeros()
            },
            sunlit_fraction: sunlit,
            rho_kgm3: rho,
            v_rel_gcrf_mps: v_rel,
            v_rel_a_mps: q_a_i * v_rel,
            torques,
        };
        &self.sample
    }

    /// The torque model's inputs for an attitude, from the held quantities.
    #[inline]
    fn torque_inputs(&self, q_a_i: &UnitQuaternion<f64>) -> TorqueInputs {
        let h = &self.held;
        let q_s_i = self.q_s_a * q_a_i;
        TorqueInputs {
            rho_kgm3: h.rho_kgm3,
            v_rel_s_mps: q_s_i * h.v_rel_gcrf_mps,
            sun_s_m: q_s_i * h.sun_rel_gcrf_m,
            sunlit_fraction: h.sunlit,
            b_s_t: q_s_i * h.b_gcrf_t,
            r_a_m: q_a_i * h.r_gcrf_m,
        }
    }

    /// Gained disturbance torque in A (eq. 13) for a stage attitude, with the ambient held
    /// from the last [`AmbientModel::sample`].
    #[inline]
    pub fn stage_torque_a(&self, q_a_i: &UnitQuaternion<f64>) -> Vector3<f64> {
        self.disturbances
            .torques(&self.torque_inputs(q_a_i))
            .total_a_nm
    }
}
