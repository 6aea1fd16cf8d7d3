//! Hyperion ST200 star tracker: attitude quaternion at 5 Hz with cross-boresight and (worse)
//! about-boresight noise, output latency, Sun / Earth-limb / Moon-limb exclusion (42's
//! geometry, `Source/42sensors.c`), a rate limit for a valid solution (paper §6: 0.2 deg/s), a
//! lost-in-space acquisition time before the first solution, valid flag and star count.
//!
//! ST frame: +Z is the boresight. The reported `q_st_i` maps ECI (GCRF) into the ST frame
//! (`v_st = q_st_i * v_i`). Noise and mounting error are small rotations applied in the ST frame:
//! `q_meas = exp(δ) ⊗ exp(μ) ⊗ q_st_i`, δ ~ N(0, diag(σ_x², σ_y², σ_z²)), μ the fixed
//! misalignment (rotation vectors, ST axes).
//!
//! Modes: `Acquiring` (lost in space) → `Tracking` once conditions (not blinded, rate below the
//! limit, at least `min_stars` stars) have held for `acquisition_time_s`. Tracking is lost when
//! the tracker is blinded or the rate exceeds the limit, and the acquisition starts again. A
//! frame with too few stars while tracking is invalid but keeps the track.

use nalgebra::{UnitQuaternion, Vector3};

use super::config::StarTrackerConfig;
use super::faults::{FaultError, FaultFlags, FaultKind, FaultState, FaultTag, SENSOR_FAULTS};
use super::rng::{DeviceRng, Stream};
use super::sampling::{PowerStep, SampleClock, SensorFrontEnd, SensorOutput};
use super::{unit_quaternion_wxyz, DeviceId, SimTime};
use crate::constants::{MOON_RADIUS_M, WGS84_A_M};
use crate::time::ns_from_s;

/// Faults the star tracker accepts.
pub const SUPPORTED_FAULTS: FaultFlags = FaultFlags(
    SENSOR_FAULTS.0
        | FaultTag::StNeverAcquires.bit()
        | FaultTag::StLosesTrack.bit()
        | FaultTag::StWrongSolution.bit(),
);

/// Why a frame has no solution (bits of [`StReading::blocked`]).
pub mod blocked {
    pub const SUN: u8 = 1;
    pub const EARTH: u8 = 2;
    pub const MOON: u8 = 4;
    pub const RATE: u8 = 8;
    pub const FEW_STARS: u8 = 16;
}

/// Star-tracker truth at the sample time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StTruth {
    /// Attitude: ECI → A.
    pub q_a_i: UnitQuaternion<f64>,
    /// Body rate in A, rad/s.
    pub omega_a_radps: Vector3<f64>,
    /// Spacecraft position, GCRF, m.
    pub r_sc_gcrf_m: Vector3<f64>,
    /// Sun position (geocentric), GCRF, m.
    pub sun_gcrf_m: Vector3<f64>,
    /// Moon position (geocentric), GCRF, m.
    pub moon_gcrf_m: Vector3<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StMode {
    /// Lost in space: searching for a first solution.
    Acquiring,
    /// Tracking: solutions at the frame rate.
    Tracking,
}

/// What the star tracker reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StReading {
    /// Measured ECI → ST quaternion (the last solution when the frame is invalid).
    pub q_st_i: UnitQuaternion<f64>,
    /// Stars detected in this frame.
    pub star_count: u16,
    pub mode: StMode,
    /// [`blocked`] bits: why there is no solution (0 when valid or only acquiring).
    pub blocked: u8,
}

pub type StOutput = SensorOutput<StReading>;

#[derive(Debug, Clone)]
pub struct StarTracker {
    q_st_a: UnitQuaternion<f64>,
    q_mis: UnitQuaternion<f64>,
    sigma_rad: Vector3<f64>,
    cos_sun: f64,
    earth_excl_rad: f64,
    moon_excl_rad: f64,
    max_rate_radps: f64,
    acq_ns: i64,
    mean_stars: f64,
    min_stars: u32,
    // state
    mode: StMode,
    acq_since: Option<i64>,
    /// Acquisition time of the next acquisition after an `st_loses_track` with its own
    /// re-acquisition time, ns (consumed when tracking resumes).
    acq_override_ns: Option<i64>,
    last_solution: UnitQuaternion<f64>,
    max_extra_latency_s: f64,
    rng: DeviceRng,
    faults: FaultState,
    fe: SensorFrontEnd<StReading>,
}

impl StarTracker {
    pub fn new(
        cfg: &StarTrackerConfig,
        q_a_s: &UnitQuaternion<f64>,
        scenario_seed: u64,
        max_extra_latency_s: f64,
    ) -> Self {
        let name = DeviceId::StarTracker.name();
        let period_ns = ns_from_s(cfg.sample_period_s).max(1);
        let initial = StReading {
            q_st_i: UnitQuaternion::identity(),
            star_count: 0,
            mode: StMode::Acquiring,
            blocked: 0,
        };
        Self {
            q_st_a: unit_quaternion_wxyz(&cfg.mount_q_sensor_s) * q_a_s.inverse(),
            q_mis: UnitQuaternion::from_scaled_axis(Vector3::from(cfg.misalignment_rad)),
            sigma_rad: Vector3::new(
                cfg.cross_boresight_sigma_rad,
                cfg.cross_boresight_sigma_rad,
                cfg.about_boresight_sigma_rad,
            ),
            cos_sun: cfg.sun_exclusion_rad.cos(),
            earth_excl_rad: cfg.earth_limb_exclusion_rad,
            moon_excl_rad: cfg.moon_exclusion_rad,
            max_rate_radps: cfg.max_rate_radps,
            acq_ns: ns_from_s(cfg.acquisition_time_s),
            mean_stars: cfg.mean_star_count,
            min_stars: cfg.min_stars,
            mode: StMode::Acquiring,
            acq_since: None,
            acq_override_ns: None,
            last_solution: UnitQuaternion::identity(),
            max_extra_latency_s,
            rng: DeviceRng::for_device(scenario_seed, name, Stream::Noise),
            faults: FaultState::new(SUPPORTED_FAULTS),
            fe: SensorFrontEnd::new(
                SampleClock::new(period_ns, 0),
                ns_from_s(cfg.latency_s),
                ns_from_s(max_extra_latency_s),
                initial,
                DeviceRng::for_device(scenario_seed, name, Stream::Fault),
            ),
        }
    }

    /// ECI → ST truth quaternion for an attitude `q_a_i` (no noise).
    pub fn true_q_st_i(&self, q_a_i: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
        self.q_st_a * q_a_i
    }

    /// The A → ST rotation of the mounting (`v_st = q_st_a * v_a`).
    pub fn q_st_a(&self) -> &UnitQuaternion<f64> {
        &self.q_st_a
    }

    pub fn mode(&self) -> StMode {
        self.mode
    }

    pub fn faults(&self) -> FaultFlags {
        self.faults.flags()
    }

    /// Which exclusions and limits block a solution for this truth ([`blocked`] bits, without
    /// `FEW_STARS`).
    pub fn blocking(&self, truth: &StTruth) -> u8 {
        let mut b = 0;
        // Boresight (ST +Z) in ECI.
        let bs_i = (self.q_st_a * truth.q_a_i).inverse() * Vector3::z();
        let r = truth.r_sc_gcrf_m;
        let sun = truth.sun_gcrf_m - r;
        if sun.norm() > 0.0 && bs_i.dot(&sun) / sun.norm() > self.cos_sun {
            b |= blocked::SUN;
        }
        let rn = r.norm();
        if rn > WGS84_A_M {
            let limb = (WGS84_A_M / rn).asin();
            let nadir_cos = -bs_i.dot(&r) / rn;
            if nadir_cos > (limb + self.earth_excl_rad).min(std::f64::consts::PI).cos() {
                b |= blocked::EARTH;
            }
        } else {
            b |= blocked::EARTH;
        }
        let moon = truth.moon_gcrf_m - r;
        let mn = moon.norm();
        if mn > MOON_RADIUS_M {
            let limb = (MOON_RADIUS_M / mn).asin();
            if bs_i.dot(&moon) / mn > (limb + self.moon_excl_rad).min(std::f64::consts::PI).cos() {
                b |= blocked::MOON;
            }
        }
        if truth.omega_a_radps.norm() > self.max_rate_radps {
            b |= blocked::RATE;
        }
        b
    }

    /// Call every simulation step with the truth at `t`; returns the newest available output.
    pub fn sample(&mut self, truth: &StTruth, t: SimTime) -> StOutput {
        let t = t.as_ns();
        if self.fe.power_step(t) != PowerStep::Off && self.fe.clock.due(t) {
            let (mut valid, mut reading) = self.measure(truth, t);
            if self.faults.active(FaultTag::StuckAt) {
                reading.q_st_i = stuck_quaternion(&self.faults.stuck_value);
                valid = true;
            }
            self.fe.emit(t, valid, reading, &self.faults);
        }
        self.fe.output(t, &self.faults)
    }

    fn measure(&mut self, truth: &StTruth, t: i64) -> (bool, StReading) {
        let mut blocked_bits = self.blocking(truth);
        let star_count = if blocked_bits == 0 {
            self.rng.poisson(self.mean_stars).min(u32::from(u16::MAX))
        } else {
            0
        };
        if blocked_bits == 0 && star_count < self.min_stars {
            blocked_bits |= blocked::FEW_STARS;
        }
        let conditions_ok = blocked_bits == 0;
        let hard_block = blocked_bits & !blocked::FEW_STARS != 0;

        if self.faults.active(FaultTag::StLosesTrack) {
            self.mode = StMode::Acquiring;
            self.acq_since = None;
        }
        match self.mode {
            StMode::Tracking if hard_block => {
                self.mode = StMode::Acquiring;
                self.acq_since = None;
            }
            StMode::Tracking => {}
            StMode::Acquiring => {
                let can_acquire = conditions_ok
                    && !self.faults.active(FaultTag::StLosesTrack)
                    && !self.faults.active(FaultTag::StNeverAcquires);
                if can_acquire {
                    let since = *self.acq_since.get_or_insert(t);
                    if t - since >= self.acq_override_ns.unwrap_or(self.acq_ns) {
                        self.mode = StMode::Tracking;
                        self.acq_override_ns = None;
                    }
                } else {
                    self.acq_since = None;
                }
            }
        }

        let valid = self.mode == StMode::Tracking && conditions_ok;
        if valid {
            let k = self.faults.noise_factor;
            let mut delta = Vector3::zeros();
            for i in 0..3 {
                delta[i] = k * self.sigma_rad[i] * self.rng.normal();
            }
            delta += self.faults.bias_step;
            let mut q = UnitQuaternion::from_scaled_axis(delta)
                * self.q_mis
                * self.true_q_st_i(&truth.q_a_i);
            if self.faults.active(FaultTag::StWrongSolution) {
                q = UnitQuaternion::from_scaled_axis(self.faults.st_rotation_rad) * q;
            }
            self.last_solution = q;
        }
        (
            valid,
            StReading {
                q_st_i: self.last_solution,
                star_count: star_count as u16,
                mode: self.mode,
                blocked: blocked_bits,
            },
        )
    }

    pub fn inject(&mut self, kind: FaultKind) -> Result<(), FaultError> {
        let rising = self
            .faults
            .inject(DeviceId::StarTracker, kind, self.max_extra_latency_s)?;
        if self.fe.on_injected(rising, kind.tag()) {
            self.mode = StMode::Acquiring;
            self.acq_since = None;
        }
        Ok(())
    }

    /// Clears a fault. After `st_loses_track` or `power_cycle` the tracker starts a new
    /// lost-in-space acquisition.
    pub fn clear(&mut self, tag: FaultTag) {
        if tag == FaultTag::StLosesTrack && self.faults.active(tag) {
            self.acq_override_ns = self.faults.st_reacquire_ns.take();
        }
        let cleared = self.faults.clear(tag);
        self.fe.on_cleared(cleared, tag);
    }
}

/// The ECI → ST quaternion of a `stuck_at` fault from its vector part `v` (scalar part
/// `+√(1 − |v|²)`; a |v| > 1 is scaled back to the unit sphere).
pub fn stuck_quaternion(v: &Vector3<f64>) -> UnitQuaternion<f64> {
    let n2 = v.norm_squared();
    let w = (1.0 - n2).max(0.0).sqrt();
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, v.x, v.y, v.z))
}
