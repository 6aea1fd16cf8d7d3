//! Device configuration (`[devices.*]` sections of the scenario TOML).
//!
//! Keys carry their SI unit as a suffix (`_s`, `_radps`, `_t`, `_am2`, `_nm`, `_nms` …).
//! `Default` is the PicSat / Hyperion iADCS-100 set; each default names its source: the paper
//! (Tables 1-5, sections 5-6), a datasheet figure (ST200: SSC11-IX-4; MM200: AAC Clyde Space datasheet), the unit's
//! public command model (ESA NanoSat MO Framework `IFineADCS.java`), an
//! anchor simulator's default (42, NOS3, OPS-SAT NMF), or "assumed" with the reasoning where no
//! public figure exists. The `[devices]` sections of `hil-config/picsat.toml` hold the same
//! values as TOML (a test checks they equal `Default`).
//!
//! **Ownership.** Each device section is the whole description of that device: where it is
//! mounted (sensor `mount_q_sensor_s`, magnetorquer dipole `axis_s`, wheel spin `axis_s`, all in
//! S) and how it performs (datasheet limits, noise, lags). The plant takes the wheel spin axes
//! from `rw_x/y/z.axis_s`; `[spacecraft]` holds only the rigid body (mass, inertia, CoM).
//!
//! **Partial sections.** A section that gives only some keys takes the rest from *its own*
//! default (`[devices.mtq_z]` from the MTQ200.10S on Z, `[devices.rw_y]` from the RW210.60 on
//! Y), not from a generic one: the rod and wheel sections are read as patches over
//! `DevicesConfig::default()`'s value for that slot.
//!
//! **Validation** ([`DevicesConfig::validate`]) returns dotted key paths relative to
//! `[devices]` (`rw_y.coulomb_friction_nm`, `faults[1].at_s`), as every config section does.
//!
//! Quaternions in the configuration are scalar first `[w, x, y, z]` (paper eq. A6).
//! `mount_q_sensor_s` maps S (spacecraft frame) coordinates into the sensor frame:
//! `v_sensor = q_sensor_s * v_s`.

use serde::{Deserialize, Serialize};

use super::faults::ScheduledFault;

/// One arcsecond in radians.
pub const ARCSEC_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);
/// One degree in radians.
pub const DEG_RAD: f64 = std::f64::consts::PI / 180.0;
/// One revolution per minute in rad/s.
pub const RPM_RADPS: f64 = 2.0 * std::f64::consts::PI / 60.0;

/// A (dotted key path, message) pair naming one bad configuration value.
pub type ConfigIssue = (String, String);

/// All device sections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DevicesConfig {
    /// Largest extra latency a fault may add, s; sizes each sensor's latency line (assumed:
    /// 10 ST frames).
    pub max_extra_latency_s: f64,
    /// First gyro of the iADCS-100 (Table 2; its gyro module carries gyro 1 and gyro 2,
    /// `IFineADCS.java` GetSensorTelemetry).
    pub gyro1: GyroConfig,
    /// Second gyro: same part, independent noise (own RNG stream).
    pub gyro2: GyroConfig,
    pub magnetometer: MagnetometerConfig,
    pub star_tracker: StarTrackerConfig,
    /// MTQ200.20 on X (Table 1, Table 3).
    #[serde(deserialize_with = "slot::mtq_x")]
    pub mtq_x: MagnetorquerConfig,
    /// MTQ200.20 on Y (Table 1, Table 3).
    #[serde(deserialize_with = "slot::mtq_y")]
    pub mtq_y: MagnetorquerConfig,
    /// MTQ200.10S on Z (Table 1, Table 4).
    #[serde(deserialize_with = "slot::mtq_z")]
    pub mtq_z: MagnetorquerConfig,
    /// RW210.60 wheels on X, Y, Z (Table 1, Table 5); their spin axes are the plant's wheel
    /// axes (eq. A15).
    #[serde(deserialize_with = "slot::rw_x")]
    pub rw_x: ReactionWheelConfig,
    #[serde(deserialize_with = "slot::rw_y")]
    pub rw_y: ReactionWheelConfig,
    #[serde(deserialize_with = "slot::rw_z")]
    pub rw_z: ReactionWheelConfig,
    /// Scheduled faults (`[[devices.faults]]`).
    pub faults: Vec<ScheduledFault>,
}

impl DevicesConfig {
    /// The wheel sections with their names, X, Y, Z (the plant's wheels 0, 1, 2).
    pub fn wheels(&self) -> [(&'static str, &ReactionWheelConfig); 3] {
        [
            ("rw_x", &self.rw_x),
            ("rw_y", &self.rw_y),
            ("rw_z", &self.rw_z),
        ]
    }

    /// The magnetorquer sections with their names, X, Y, Z.
    pub fn magnetorquers(&self) -> [(&'static str, &MagnetorquerConfig); 3] {
        [
            ("mtq_x", &self.mtq_x),
            ("mtq_y", &self.mtq_y),
            ("mtq_z", &self.mtq_z),
        ]
    }
}

impl Default for DevicesConfig {
    fn default() -> Self {
        Self {
            max_extra_latency_s: 2.0,
            gyro1: GyroConfig::default(),
            gyro2: GyroConfig::default(),
            magnetometer: MagnetometerConfig::default(),
            star_tracker: StarTrackerConfig::default(),
            mtq_x: MagnetorquerConfig::mtq200_20([1.0, 0.0, 0.0]),
            mtq_y: MagnetorquerConfig::mtq200_20([0.0, 1.0, 0.0]),
            mtq_z: MagnetorquerConfig::mtq200_10s([0.0, 0.0, 1.0]),
            rw_x: ReactionWheelConfig::rw210_60([1.0, 0.0, 0.0]),
            rw_y: ReactionWheelConfig::rw210_60([0.0, 1.0, 0.0]),
            rw_z: ReactionWheelConfig::rw210_60([0.0, 0.0, 1.0]),
            faults: Vec::new(),
        }
    }
}

/// Rate gyro (per axis: bias, bias instability, rate random walk, ARW, angle noise,
/// quantization, saturation, scale factor, misalignment; integrating output).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GyroConfig {
    /// Output period, s. Assumed 10 Hz: the iADCS update interval is configurable in ms
    /// (SetMemberUpdateInterval, `IFineADCS.java`); OPS-SAT polled its sensors at 500 ms.
    pub sample_period_s: f64,
    /// Output latency, s (assumed 0: the unit timestamps and serves the latest sample).
    pub latency_s: f64,
    /// Mounting, scalar first, S → sensor (assumed aligned with S).
    pub mount_q_sensor_s: [f64; 4],
    /// Turn-on bias per sensor axis, rad/s. Paper §5.1.1: identified biases "in the order of
    /// 1e-3 rad/s" (values unpublished; signs here arbitrary). The raw Z offset before the
    /// pre-launch calibration was 0.1694 rad/s (§5): inject it with a bias_step fault.
    pub initial_bias_radps: [f64; 3],
    /// Random part of the turn-on bias (drawn at construction and at each power cycle), 1σ,
    /// rad/s (default 0: the bias is the fixed value above).
    pub initial_bias_sigma_radps: [f64; 3],
    /// Bias instability: the peak Allan deviation of the first-order Gauss-Markov bias, rad/s.
    /// Assumed MEMS class, 10 deg/h (no published figure for the iADCS-100 gyro).
    pub bias_instability_radps: [f64; 3],
    /// Correlation time of the Gauss-Markov bias, s (assumed; puts the bias-instability
    /// plateau of the Allan deviation near 190 s).
    pub bias_correlation_time_s: f64,
    /// Rate random walk K, rad/s/√s (assumed 0; the Gauss-Markov term carries the drift).
    pub rate_random_walk_radps_per_sqrt_s: [f64; 3],
    /// Angle random walk N, rad/√s. X, Y assumed 0.3 deg/√h (MEMS class); Z three times
    /// noisier, the ratio of the paper's Z to X/Y identification residuals (§5.1.1: 2e-2 vs
    /// 7e-3 rad/s per 100 s, "due to the gyrometer noise").
    pub arw_rad_per_sqrt_s: [f64; 3],
    /// White angle noise at readout (42's "angle noise"), rad RMS (assumed 0).
    pub angle_white_noise_rad: [f64; 3],
    /// Angle quantum of the integrating output, rad: rate LSB × period; assumed 16 bit over
    /// ±300 deg/s (1.6e-4 rad/s) at 10 Hz.
    pub angle_quantization_rad: f64,
    /// Measurement range (saturation), rad/s (assumed ±300 deg/s, MEMS class).
    pub range_radps: f64,
    /// Scale-factor error per axis, ppm (0: not characterised for PicSat; the paper's eq. 5
    /// has bias and white noise only).
    pub scale_factor_error_ppm: [f64; 3],
    /// Cross-axis misalignment/non-orthogonality, rad: row i, column j (i ≠ j) couples true
    /// axis j into measured axis i; the diagonal must be 0 (0: not characterised).
    pub misalignment_rad: [[f64; 3]; 3],
}

impl Default for GyroConfig {
    fn default() -> Self {
        let arw_xy = 0.3 * DEG_RAD / 60.0; // 0.3 deg/√h → rad/√s
        let bi = 10.0 * DEG_RAD / 3600.0; // 10 deg/h → rad/s
        Self {
            sample_period_s: 0.1,
            latency_s: 0.0,
            mount_q_sensor_s: [1.0, 0.0, 0.0, 0.0],
            initial_bias_radps: [1.0e-3, -1.0e-3, 1.0e-3],
            initial_bias_sigma_radps: [0.0; 3],
            bias_instability_radps: [bi; 3],
            bias_correlation_time_s: 100.0,
            rate_random_walk_radps_per_sqrt_s: [0.0; 3],
            arw_rad_per_sqrt_s: [arw_xy, arw_xy, 3.0 * arw_xy],
            angle_white_noise_rad: [0.0; 3],
            angle_quantization_rad: 1.6e-5,
            range_radps: 300.0 * DEG_RAD,
            scale_factor_error_ppm: [0.0; 3],
            misalignment_rad: [[0.0; 3]; 3],
        }
    }
}

/// Three-axis magnetometer (paper eq. 6) with magnetorquer interference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MagnetometerConfig {
    /// Output period, s (assumed 10 Hz; configurable on the unit, `IFineADCS.java`
    /// SetMemberUpdateInterval).
    pub sample_period_s: f64,
    /// Output latency, s (assumed 0).
    pub latency_s: f64,
    /// Mounting, scalar first, S → sensor (assumed aligned with S).
    pub mount_q_sensor_s: [f64; 4],
    /// Hard-iron bias per sensor axis, T (eq. 6's b_B; 0: no published value).
    pub bias_t: [f64; 3],
    /// Random part of the bias drawn at construction, 1σ, T (default 0).
    pub bias_sigma_t: [f64; 3],
    /// White noise, 1σ per sample per axis, T. OPS-SAT's iADCS-100 pointing config uses
    /// σ = 1e-7 T (ESA `nmf-mission-ops-sat` `iadcs/BasePointingConfig.java`).
    pub noise_sigma_t: [f64; 3],
    /// Range (saturation), T: ±800 µT (Hyperion MM200, AAC Clyde Space datasheet).
    pub range_t: f64,
    /// Quantum, T: assumed 16 bit over ±800 µT.
    pub quantization_t: f64,
    /// Scale-factor error per axis, ppm (0: not characterised).
    pub scale_factor_error_ppm: [f64; 3],
    /// Cross-axis misalignment, rad, as for the gyro (diagonal 0).
    pub misalignment_rad: [[f64; 3]; 3],
    /// Field at the sensor (sensor axes) per unit of magnetorquer dipole (S axes), T/(A·m²):
    /// row = sensor axis, column = S axis of the dipole. Assumed axial dipole coupling
    /// μ0/(4π)·2/r³ at r = 10 cm for each rod (2e-4 T per A·m², so 0.2 A·m² gives 40 µT,
    /// comparable to the Earth's field: the reason for the iADCS "MTQ relax time").
    pub mtq_coupling_t_per_am2: [[f64; 3]; 3],
}

impl Default for MagnetometerConfig {
    fn default() -> Self {
        Self {
            sample_period_s: 0.1,
            latency_s: 0.0,
            mount_q_sensor_s: [1.0, 0.0, 0.0, 0.0],
            bias_t: [0.0; 3],
            bias_sigma_t: [0.0; 3],
            noise_sigma_t: [1.0e-7; 3],
            range_t: 800.0e-6,
            quantization_t: 1600.0e-6 / 65536.0,
            scale_factor_error_ppm: [0.0; 3],
            misalignment_rad: [[0.0; 3]; 3],
            mtq_coupling_t_per_am2: [[2.0e-4, 0.0, 0.0], [0.0, 2.0e-4, 0.0], [0.0, 0.0, 2.0e-4]],
        }
    }
}

/// Hyperion ST200 star tracker. Sensor frame: +Z is the boresight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StarTrackerConfig {
    /// Output period, s: 5 Hz in tracking mode (ST200: SSC11-IX-4; OPS-SAT `platform-service-impl/README.md`).
    pub sample_period_s: f64,
    /// Output latency (exposure to availability), s. Assumed one frame period; the frame
    /// carries the exposure time so flight software can compensate.
    pub latency_s: f64,
    /// Mounting, scalar first, S → ST frame (assumed boresight along S +Z).
    pub mount_q_sensor_s: [f64; 4],
    /// Noise about each cross-boresight axis (ST X, Y), 1σ, rad: 30 arcsec, the ST200
    /// accuracy (SSC11-IX-4) and the paper's ADCS pointing figure (§3.2).
    pub cross_boresight_sigma_rad: f64,
    /// Noise about the boresight (roll, ST Z), 1σ, rad: 200 arcsec, assumed from the ST200
    /// trade-study sweep/cross error ratio 5.9/0.9 ≈ 6.6 (UTAT star-tracker selection study); 42's default ratio is 10.
    pub about_boresight_sigma_rad: f64,
    /// Fixed mounting error (rotation vector, ST axes), rad (0: not characterised).
    pub misalignment_rad: [f64; 3],
    /// Sun exclusion half-angle from the boresight, rad (42 default 30°, `InOut/SC_Simple.txt`).
    pub sun_exclusion_rad: f64,
    /// Earth-limb exclusion beyond the limb, rad (42 default 10°).
    pub earth_limb_exclusion_rad: f64,
    /// Moon-limb exclusion beyond the limb, rad (42 default 10°).
    pub moon_exclusion_rad: f64,
    /// Largest angular rate with a valid solution, rad/s: 0.2 deg/s, the paper's "standard
    /// limit for proper working of the star tracker" (§6).
    pub max_rate_radps: f64,
    /// Lost-in-space acquisition time before the first valid solution, s (assumed: no public
    /// ST200 figure).
    pub acquisition_time_s: f64,
    /// Mean number of detected stars in the field of view (Poisson), assumed for a magnitude-6
    /// limit (SSC11-IX-4).
    pub mean_star_count: f64,
    /// Fewest stars for a solution (assumed 3, the minimum for a triangle match).
    pub min_stars: u32,
}

impl Default for StarTrackerConfig {
    fn default() -> Self {
        Self {
            sample_period_s: 0.2,
            latency_s: 0.2,
            mount_q_sensor_s: [1.0, 0.0, 0.0, 0.0],
            cross_boresight_sigma_rad: 30.0 * ARCSEC_RAD,
            about_boresight_sigma_rad: 200.0 * ARCSEC_RAD,
            misalignment_rad: [0.0; 3],
            sun_exclusion_rad: 30.0 * DEG_RAD,
            earth_limb_exclusion_rad: 10.0 * DEG_RAD,
            moon_exclusion_rad: 10.0 * DEG_RAD,
            max_rate_radps: 0.2 * DEG_RAD,
            acquisition_time_s: 10.0,
            mean_star_count: 15.0,
            min_stars: 3,
        }
    }
}

/// One magnetorquer rod (Hyperion MTQ200).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MagnetorquerConfig {
    /// Dipole axis in S (unit vector).
    pub axis_s: [f64; 3],
    /// Largest dipole, A·m²: MTQ200.20 0.2 (Table 3), MTQ200.10S 0.1 (Table 4).
    pub max_dipole_am2: f64,
    /// Command quantum, A·m²: 1 mA·m² (the iADCS dipole command is I16 mA·m², `IFineADCS.java`).
    pub command_quantization_am2: f64,
    /// RL time constant L/R of the coil current, s (assumed; the iADCS "MTQ relax time",
    /// `IFineADCS.java`, is the time to build up or destroy the field).
    pub time_constant_s: f64,
    /// Core remanence when the coil is off, A·m², signed by the last drive polarity (assumed
    /// 0.5 % of the maximum dipole).
    pub residual_dipole_am2: f64,
}

impl MagnetorquerConfig {
    /// MTQ200.20 (Table 3) along `axis_s`.
    pub fn mtq200_20(axis_s: [f64; 3]) -> Self {
        Self {
            axis_s,
            max_dipole_am2: 0.2,
            command_quantization_am2: 1.0e-3,
            time_constant_s: 0.02,
            residual_dipole_am2: 1.0e-3,
        }
    }
    /// MTQ200.10S (Table 4) along `axis_s`.
    pub fn mtq200_10s(axis_s: [f64; 3]) -> Self {
        Self {
            axis_s,
            max_dipole_am2: 0.1,
            command_quantization_am2: 1.0e-3,
            time_constant_s: 0.02,
            residual_dipole_am2: 0.5e-3,
        }
    }
}

impl Default for MagnetorquerConfig {
    fn default() -> Self {
        Self::mtq200_20([1.0, 0.0, 0.0])
    }
}

/// One reaction wheel (Hyperion RW210.60): a scalar model about its spin axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReactionWheelConfig {
    /// Spin axis in S (unit vector); the plant's wheel axis (eq. A15). PicSat: the three
    /// wheels along the S axes (assumed; paper Table 1 gives no mounting).
    pub axis_s: [f64; 3],
    /// Largest motor torque, N·m: 0.1 mN·m (Table 5).
    pub max_torque_nm: f64,
    /// Largest angular momentum, N·m·s: 6 mN·m·s (Table 5).
    pub max_momentum_nms: f64,
    /// Rotor inertia about the spin axis, kg·m²: derived, max momentum / max speed with the
    /// 10 000 rpm limit of OPS-SAT's iADCS-100 adapter (`AutonomousADCSOPSSATAdapter.java`).
    pub rotor_inertia_kgm2: f64,
    /// First-order motor (current loop) lag, s (assumed).
    pub motor_time_constant_s: f64,
    /// Viscous friction, N·m per rad/s (assumed: 1 % of the torque limit at top speed).
    pub viscous_friction_nm_per_radps: f64,
    /// Coulomb friction, N·m (assumed 1 % of the torque limit).
    pub coulomb_friction_nm: f64,
    /// Speed band over which Coulomb friction ramps linearly through zero, rad/s (numerical
    /// regularisation, ≈ 5 rpm).
    pub coulomb_band_radps: f64,
    /// Speed-measurement quantum, rad/s: 1 rpm (speed telemetry is I16 rpm, `IFineADCS.java` GetActuatorTelemetry).
    pub speed_quantization_radps: f64,
    /// Speed loop proportional gain, 1/s (assumed; with the integral gain below the loop is
    /// critically damped at 2.5 rad/s).
    pub speed_loop_kp_per_s: f64,
    /// Speed loop integral gain, 1/s².
    pub speed_loop_ki_per_s2: f64,
}

impl ReactionWheelConfig {
    /// RW210.60 (Table 5) spinning about `axis_s`.
    pub fn rw210_60(axis_s: [f64; 3]) -> Self {
        let h_max = 6.0e-3;
        let w_max = 10_000.0 * RPM_RADPS;
        Self {
            axis_s,
            max_torque_nm: 1.0e-4,
            max_momentum_nms: h_max,
            rotor_inertia_kgm2: h_max / w_max,
            motor_time_constant_s: 0.05,
            viscous_friction_nm_per_radps: 1.0e-6 / w_max,
            coulomb_friction_nm: 1.0e-6,
            coulomb_band_radps: 0.5,
            speed_quantization_radps: RPM_RADPS,
            speed_loop_kp_per_s: 5.0,
            speed_loop_ki_per_s2: 6.25,
        }
    }
}

impl Default for ReactionWheelConfig {
    fn default() -> Self {
        Self::rw210_60([1.0, 0.0, 0.0])
    }
}

/// Per-slot deserialisation of the rod and wheel sections: a section is a patch over that
/// slot's default (see the module docs, "Partial sections").
mod slot {
    use super::{DevicesConfig, MagnetorquerConfig, ReactionWheelConfig};
    use serde::{Deserialize, Deserializer};

    /// A patch type with every field of `$ty` optional (unknown keys rejected, so the error
    /// lists the section's keys) and `apply` onto a base value.
    macro_rules! patch {
        ($patch:ident for $ty:ident { $($f:ident : $t:ty),* $(,)? }) => {
            #[derive(Deserialize)]
            #[serde(deny_unknown_fields)]
            pub(super) struct $patch {
                $( #[serde(default)] $f: Option<$t>, )*
            }
            impl $patch {
                pub(super) fn apply(self, mut base: $ty) -> $ty {
                    $( if let Some(v) = self.$f { base.$f = v; } )*
                    base
                }
            }
        };
    }

    patch!(MtqPatch for MagnetorquerConfig {
        axis_s: [f64; 3],
        max_dipole_am2: f64,
        command_quantization_am2: f64,
        time_constant_s: f64,
        residual_dipole_am2: f64,
    });

    patch!(RwPatch for ReactionWheelConfig {
        axis_s: [f64; 3],
        max_torque_nm: f64,
        max_momentum_nms: f64,
        rotor_inertia_kgm2: f64,
        motor_time_constant_s: f64,
        viscous_friction_nm_per_radps: f64,
        coulomb_friction_nm: f64,
        coulomb_band_radps: f64,
        speed_quantization_radps: f64,
        speed_loop_kp_per_s: f64,
        speed_loop_ki_per_s2: f64,
    });

    macro_rules! slots {
        ($($name:ident: $patch:ident -> $ty:ident),* $(,)?) => {$(
            pub(super) fn $name<'de, D: Deserializer<'de>>(d: D) -> Result<$ty, D::Error> {
                $patch::deserialize(d).map(|p| p.apply(DevicesConfig::default().$name))
            }
        )*};
    }

    slots! {
        mtq_x: MtqPatch -> MagnetorquerConfig,
        mtq_y: MtqPatch -> MagnetorquerConfig,
        mtq_z: MtqPatch -> MagnetorquerConfig,
        rw_x: RwPatch -> ReactionWheelConfig,
        rw_y: RwPatch -> ReactionWheelConfig,
        rw_z: RwPatch -> ReactionWheelConfig,
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        /// Every field of the section types is in its patch (a missing one would be refused
        /// as an unknown key when the full section is written).
        #[test]
        fn patches_cover_every_field() {
            let m = toml::to_string(&MagnetorquerConfig::mtq200_10s([0.0, 0.0, 1.0])).unwrap();
            let p: MtqPatch = toml::from_str(&m).unwrap();
            assert_eq!(
                p.apply(MagnetorquerConfig::default()),
                MagnetorquerConfig::mtq200_10s([0.0, 0.0, 1.0])
            );
            let w = ReactionWheelConfig {
                coulomb_band_radps: 0.25,
                ..ReactionWheelConfig::rw210_60([0.0, 0.6, 0.8])
            };
            let p: RwPatch = toml::from_str(&toml::to_string(&w).unwrap()).unwrap();
            assert_eq!(p.apply(ReactionWheelConfig::default()), w);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Validation

struct Check<'a> {
    prefix: &'a str,
    issues: &'a mut Vec<ConfigIssue>,
}

impl Check<'_> {
    fn bad(&mut self, key: &str, msg: String) {
        let path = if self.prefix.is_empty() {
            key.to_string()
        } else {
            format!("{}.{}", self.prefix, key)
        };
        self.issues.push((path, msg));
    }
    fn positive(&mut self, key: &str, v: f64) {
        if !(v.is_finite() && v > 0.0) {
            self.bad(key, format!("must be finite and > 0, got {v}"));
        }
    }
    fn non_negative(&mut self, key: &str, v: f64) {
        if !(v.is_finite() && v >= 0.0) {
            self.bad(key, format!("must be finite and >= 0, got {v}"));
        }
    }
    fn non_negative3(&mut self, key: &str, v: &[f64; 3]) {
        for (i, x) in v.iter().enumerate() {
            if !(x.is_finite() && *x >= 0.0) {
                self.bad(
                    &format!("{key}[{i}]"),
                    format!("must be finite and >= 0, got {x}"),
                );
            }
        }
    }
    fn finite3(&mut self, key: &str, v: &[f64; 3]) {
        for (i, x) in v.iter().enumerate() {
            if !x.is_finite() {
                self.bad(&format!("{key}[{i}]"), format!("must be finite, got {x}"));
            }
        }
    }
    /// A sensor's output latency: at most [`MAX_LATENCY_S`], and at most
    /// [`MAX_FRAMES_IN_FLIGHT`] sample periods (the latency line is allocated at build time).
    fn latency(&mut self, latency_s: f64, period_s: f64) {
        if !(latency_s.is_finite() && (0.0..=MAX_LATENCY_S).contains(&latency_s)) {
            self.bad(
                "latency_s",
                format!("must be in [0, {MAX_LATENCY_S}] s, got {latency_s}"),
            );
        } else if period_s.is_finite()
            && period_s > 0.0
            && latency_s / period_s > MAX_FRAMES_IN_FLIGHT as f64
        {
            self.bad(
                "latency_s",
                format!(
                    "{latency_s} s is more than {MAX_FRAMES_IN_FLIGHT} sample periods of \
                     {period_s} s (frames in flight)"
                ),
            );
        }
    }
    fn period(&mut self, key: &str, v: f64) {
        if !(v.is_finite() && (1e-6..=3600.0).contains(&v)) {
            self.bad(key, format!("must be in [1e-6, 3600] s, got {v}"));
        }
    }
    fn quaternion(&mut self, key: &str, q: &[f64; 4]) {
        let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(n.is_finite() && (n - 1.0).abs() < 1e-6) {
            self.bad(
                key,
                format!("must be a unit quaternion [w, x, y, z] (norm 1 ± 1e-6), norm is {n}"),
            );
        }
    }
    fn unit_vector(&mut self, key: &str, v: &[f64; 3]) {
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(n.is_finite() && (n - 1.0).abs() < 1e-6) {
            self.bad(
                key,
                format!("must be a unit vector (norm 1 ± 1e-6), norm is {n}"),
            );
        }
    }
    fn misalignment(&mut self, key: &str, m: &[[f64; 3]; 3]) {
        for (i, row) in m.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                if !x.is_finite() || (i == j && *x != 0.0) || x.abs() > 0.1 {
                    self.bad(
                        &format!("{key}[{i}][{j}]"),
                        format!("must be finite, |x| <= 0.1 rad, and 0 on the diagonal, got {x}"),
                    );
                }
            }
        }
    }
    fn ppm(&mut self, key: &str, v: &[f64; 3]) {
        for (i, x) in v.iter().enumerate() {
            if !(x.is_finite() && x.abs() < 1e5) {
                self.bad(
                    &format!("{key}[{i}]"),
                    format!("must be finite and |x| < 1e5 ppm, got {x}"),
                );
            }
        }
    }
}

/// Longest sensor output latency, and longest extra-latency fault, s.
pub const MAX_LATENCY_S: f64 = 60.0;
/// Most frames a sensor's latency line may hold for each of its latency and the
/// extra-latency fault (the line is allocated when the devices are built).
pub const MAX_FRAMES_IN_FLIGHT: usize = 100_000;

impl DevicesConfig {
    /// Every bad value, as (dotted key path, message); empty when the configuration is usable.
    pub fn validate(&self) -> Result<(), Vec<ConfigIssue>> {
        let mut issues = Vec::new();
        {
            let mut c = Check {
                prefix: "",
                issues: &mut issues,
            };
            c.non_negative("max_extra_latency_s", self.max_extra_latency_s);
            if self.max_extra_latency_s > MAX_LATENCY_S {
                c.bad(
                    "max_extra_latency_s",
                    format!("must be <= {MAX_LATENCY_S} s"),
                );
            }
            // The extra-latency fault's share of each sensor's latency line.
            for (name, period_s) in [
                ("gyro1", self.gyro1.sample_period_s),
                ("gyro2", self.gyro2.sample_period_s),
                ("magnetometer", self.magnetometer.sample_period_s),
                ("star_tracker", self.star_tracker.sample_period_s),
            ] {
                if period_s.is_finite()
                    && period_s > 0.0
                    && self.max_extra_latency_s / period_s > MAX_FRAMES_IN_FLIGHT as f64
                {
                    c.bad(
                        "max_extra_latency_s",
                        format!(
                            "more than {MAX_FRAMES_IN_FLIGHT} sample periods of {name} \
                             ({period_s} s)"
                        ),
                    );
                }
            }
        }
        self.gyro1.check("gyro1", &mut issues);
        self.gyro2.check("gyro2", &mut issues);
        self.magnetometer.check("magnetometer", &mut issues);
        self.star_tracker.check("star_tracker", &mut issues);
        self.mtq_x.check("mtq_x", &mut issues);
        self.mtq_y.check("mtq_y", &mut issues);
        self.mtq_z.check("mtq_z", &mut issues);
        self.rw_x.check("rw_x", &mut issues);
        self.rw_y.check("rw_y", &mut issues);
        self.rw_z.check("rw_z", &mut issues);
        for (i, f) in self.faults.iter().enumerate() {
            let prefix = format!("faults[{i}]");
            let mut c = Check {
                prefix: &prefix,
                issues: &mut issues,
            };
            if !(f.at_s.is_finite() && f.at_s >= 0.0) {
                c.bad("at_s", format!("must be finite and >= 0, got {}", f.at_s));
            }
            if let Some(d) = f.duration_s {
                // A zero-length fault would be cleared before it is injected (clears sort
                // first at equal times): refuse it.
                if !(d.is_finite() && d > 0.0) {
                    c.bad("duration_s", format!("must be finite and > 0, got {d}"));
                }
            }
            if let Err((key, msg)) = f.fault.check(self.max_extra_latency_s) {
                c.bad(&format!("fault.{key}"), msg);
            }
            if let Some(dev) = f.device.supported_faults() {
                if !dev.contains(f.fault.tag()) {
                    c.bad(
                        "fault.kind",
                        format!(
                            "{} does not support fault {}",
                            f.device.name(),
                            f.fault.tag().name()
                        ),
                    );
                }
            }
        }
        if issues.is_empty() {
            Ok(())
        } else {
            Err(issues)
        }
    }
}

impl GyroConfig {
    fn check(&self, prefix: &str, issues: &mut Vec<ConfigIssue>) {
        let mut c = Check { prefix, issues };
        c.period("sample_period_s", self.sample_period_s);
        c.latency(self.latency_s, self.sample_period_s);
        c.quaternion("mount_q_sensor_s", &self.mount_q_sensor_s);
        c.finite3("initial_bias_radps", &self.initial_bias_radps);
        c.non_negative3("initial_bias_sigma_radps", &self.initial_bias_sigma_radps);
        c.non_negative3("bias_instability_radps", &self.bias_instability_radps);
        c.positive("bias_correlation_time_s", self.bias_correlation_time_s);
        c.non_negative3(
            "rate_random_walk_radps_per_sqrt_s",
            &self.rate_random_walk_radps_per_sqrt_s,
        );
        c.non_negative3("arw_rad_per_sqrt_s", &self.arw_rad_per_sqrt_s);
        c.non_negative3("angle_white_noise_rad", &self.angle_white_noise_rad);
        c.non_negative("angle_quantization_rad", self.angle_quantization_rad);
        c.positive("range_radps", self.range_radps);
        c.ppm("scale_factor_error_ppm", &self.scale_factor_error_ppm);
        c.misalignment("misalignment_rad", &self.misalignment_rad);
    }
}

impl MagnetometerConfig {
    fn check(&self, prefix: &str, issues: &mut Vec<ConfigIssue>) {
        let mut c = Check { prefix, issues };
        c.period("sample_period_s", self.sample_period_s);
        c.latency(self.latency_s, self.sample_period_s);
        c.quaternion("mount_q_sensor_s", &self.mount_q_sensor_s);
        c.finite3("bias_t", &self.bias_t);
        c.non_negative3("bias_sigma_t", &self.bias_sigma_t);
        c.non_negative3("noise_sigma_t", &self.noise_sigma_t);
        c.positive("range_t", self.range_t);
        c.non_negative("quantization_t", self.quantization_t);
        c.ppm("scale_factor_error_ppm", &self.scale_factor_error_ppm);
        c.misalignment("misalignment_rad", &self.misalignment_rad);
        for (i, row) in self.mtq_coupling_t_per_am2.iter().enumerate() {
            c.finite3(&format!("mtq_coupling_t_per_am2[{i}]"), row);
        }
    }
}

impl StarTrackerConfig {
    fn check(&self, prefix: &str, issues: &mut Vec<ConfigIssue>) {
        let mut c = Check { prefix, issues };
        c.period("sample_period_s", self.sample_period_s);
        c.latency(self.latency_s, self.sample_period_s);
        c.quaternion("mount_q_sensor_s", &self.mount_q_sensor_s);
        c.non_negative("cross_boresight_sigma_rad", self.cross_boresight_sigma_rad);
        c.non_negative("about_boresight_sigma_rad", self.about_boresight_sigma_rad);
        c.finite3("misalignment_rad", &self.misalignment_rad);
        for (key, v) in [
            ("sun_exclusion_rad", self.sun_exclusion_rad),
            ("earth_limb_exclusion_rad", self.earth_limb_exclusion_rad),
            ("moon_exclusion_rad", self.moon_exclusion_rad),
        ] {
            if !(v.is_finite() && (0.0..=std::f64::consts::PI).contains(&v)) {
                c.bad(key, format!("must be in [0, π] rad, got {v}"));
            }
        }
        c.positive("max_rate_radps", self.max_rate_radps);
        c.non_negative("acquisition_time_s", self.acquisition_time_s);
        c.non_negative("mean_star_count", self.mean_star_count);
    }
}

impl MagnetorquerConfig {
    fn check(&self, prefix: &str, issues: &mut Vec<ConfigIssue>) {
        let mut c = Check { prefix, issues };
        c.unit_vector("axis_s", &self.axis_s);
        c.positive("max_dipole_am2", self.max_dipole_am2);
        c.non_negative("command_quantization_am2", self.command_quantization_am2);
        c.non_negative("time_constant_s", self.time_constant_s);
        c.non_negative("residual_dipole_am2", self.residual_dipole_am2);
        if self.residual_dipole_am2 > self.max_dipole_am2 {
            c.bad(
                "residual_dipole_am2",
                "must not exceed max_dipole_am2".into(),
            );
        }
    }
}

impl ReactionWheelConfig {
    fn check(&self, prefix: &str, issues: &mut Vec<ConfigIssue>) {
        let mut c = Check { prefix, issues };
        c.unit_vector("axis_s", &self.axis_s);
        c.positive("max_torque_nm", self.max_torque_nm);
        c.positive("max_momentum_nms", self.max_momentum_nms);
        c.positive("rotor_inertia_kgm2", self.rotor_inertia_kgm2);
        c.non_negative("motor_time_constant_s", self.motor_time_constant_s);
        c.non_negative(
            "viscous_friction_nm_per_radps",
            self.viscous_friction_nm_per_radps,
        );
        c.non_negative("coulomb_friction_nm", self.coulomb_friction_nm);
        if self.coulomb_friction_nm >= self.max_torque_nm {
            c.bad(
                "coulomb_friction_nm",
                "must be below max_torque_nm (the motor could not start the wheel)".into(),
            );
        }
        c.positive("coulomb_band_radps", self.coulomb_band_radps);
        c.non_negative("speed_quantization_radps", self.speed_quantization_radps);
        c.non_negative("speed_loop_kp_per_s", self.speed_loop_kp_per_s);
        c.non_negative("speed_loop_ki_per_s2", self.speed_loop_ki_per_s2);
    }
}
