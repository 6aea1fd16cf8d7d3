//! Three-axis magnetometer (paper eq. 6: B = B_actual + b_B + σ_B) with scale-factor error,
//! misalignment, saturation and quantization (the model of NASA's 42, `Source/42sensors.c`), plus the field of the
//! magnetorquer dipoles at the sensor through a configurable coupling matrix (S2E's MTQ →
//! magnetometer interference, `mtq_magnetometer_interference`). The interference uses the magnetorquers' actual
//! (lagged) dipole, so sampling before the coils have decayed (the iADCS "MTQ relax time")
//! corrupts the reading.
//!
//! B_meas = q( sat( (I + S + M) (R_m_a B_a + C m_s) + b + σ n ) ), per sensor axis.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::config::MagnetometerConfig;
use super::faults::{FaultError, FaultFlags, FaultKind, FaultState, FaultTag, SENSOR_FAULTS};
use super::rng::{DeviceRng, Stream};
use super::sampling::{PowerStep, SampleClock, SensorFrontEnd, SensorOutput};
use super::{error_matrix, r_sensor_a, DeviceId, SimTime};
use crate::time::ns_from_s;

/// Faults the magnetometer accepts.
pub const SUPPORTED_FAULTS: FaultFlags = SENSOR_FAULTS;

/// Magnetometer truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagTruth {
    /// Geomagnetic field at the spacecraft, in A, T.
    pub b_a_t: Vector3<f64>,
    /// Total actual magnetorquer dipole now, in S, A·m² ([`super::magnetorquer::MagnetorquerSet::dipole_s_am2`]).
    pub m_mtq_s_am2: Vector3<f64>,
}

/// What the magnetometer reports: the field in its sensor frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagReading {
    pub b_m_t: Vector3<f64>,
}

pub type MagOutput = SensorOutput<MagReading>;

#[derive(Debug, Clone)]
pub struct Magnetometer {
    r_m_a: Matrix3<f64>,
    m_err: Matrix3<f64>,
    coupling: Matrix3<f64>,
    bias_t: Vector3<f64>,
    noise_t: Vector3<f64>,
    range_t: f64,
    quant_t: f64,
    max_extra_latency_s: f64,
    rng: DeviceRng,
    faults: FaultState,
    fe: SensorFrontEnd<MagReading>,
}

impl Magnetometer {
    pub fn new(
        cfg: &MagnetometerConfig,
        q_a_s: &UnitQuaternion<f64>,
        scenario_seed: u64,
        max_extra_latency_s: f64,
    ) -> Self {
        let name = DeviceId::Magnetometer.name();
        let mut rng = DeviceRng::for_device(scenario_seed, name, Stream::Noise);
        let bias =
            Vector3::from(cfg.bias_t) + Vector3::from(cfg.bias_sigma_t).map(|s| s * rng.normal());
        let c = &cfg.mtq_coupling_t_per_am2;
        let period_ns = ns_from_s(cfg.sample_period_s).max(1);
        Self {
            r_m_a: r_sensor_a(&cfg.mount_q_sensor_s, q_a_s),
            m_err: error_matrix(&cfg.scale_factor_error_ppm, &cfg.misalignment_rad),
            coupling: Matrix3::new(
                c[0][0], c[0][1], c[0][2], c[1][0], c[1][1], c[1][2], c[2][0], c[2][1], c[2][2],
            ),
            bias_t: bias,
            noise_t: Vector3::from(cfg.noise_sigma_t),
            range_t: cfg.range_t,
            quant_t: cfg.quantization_t,
            max_extra_latency_s,
            rng,
            faults: FaultState::new(SUPPORTED_FAULTS),
            fe: SensorFrontEnd::new(
                SampleClock::new(period_ns, 0),
                ns_from_s(cfg.latency_s),
                ns_from_s(max_extra_latency_s),
                MagReading {
                    b_m_t: Vector3::zeros(),
                },
                DeviceRng::for_device(scenario_seed, name, Stream::Fault),
            ),
        }
    }

    /// Rotation taking A coordinates into the magnetometer frame.
    pub fn r_m_a(&self) -> &Matrix3<f64> {
        &self.r_m_a
    }

    pub fn faults(&self) -> FaultFlags {
        self.faults.flags()
    }

    /// Call every simulation step with the truth at `t`; returns the newest available output.
    pub fn sample(&mut self, truth: &MagTruth, t: SimTime) -> MagOutput {
        let t = t.as_ns();
        if self.fe.power_step(t) != PowerStep::Off && self.fe.clock.due(t) {
            let mut reading = self.measure(truth);
            if self.faults.active(FaultTag::StuckAt) {
                reading.b_m_t = self.faults.stuck_value;
            }
            self.fe.emit(t, true, reading, &self.faults);
        }
        self.fe.output(t, &self.faults)
    }

    fn measure(&mut self, truth: &MagTruth) -> MagReading {
        let k = self.faults.noise_factor;
        let field = self.r_m_a * truth.b_a_t + self.coupling * truth.m_mtq_s_am2;
        let mut b = self.m_err * field + self.bias_t + self.faults.bias_step;
        for i in 0..3 {
            b[i] += k * self.noise_t[i] * self.rng.normal();
            b[i] = b[i].clamp(-self.range_t, self.range_t);
            if self.quant_t > 0.0 {
                b[i] = (b[i] / self.quant_t).round() * self.quant_t;
            }
        }
        MagReading { b_m_t: b }
    }

    pub fn inject(&mut self, kind: FaultKind) -> Result<(), FaultError> {
        let rising = self
            .faults
            .inject(DeviceId::Magnetometer, kind, self.max_extra_latency_s)?;
        self.fe.on_injected(rising, kind.tag());
        Ok(())
    }

    pub fn clear(&mut self, tag: FaultTag) {
        let cleared = self.faults.clear(tag);
        self.fe.on_cleared(cleared, tag);
    }
}
