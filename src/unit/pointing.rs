//! TEMPORARY interface stub: the pointing controller lands from its own branch.
use nalgebra::{UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::devices::gyro::GyroOutput;
use crate::devices::magnetometer::MagOutput;
use crate::devices::star_tracker::StOutput;
use crate::devices::SimTime;

#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PointingConfig {
    pub control_period_s: f64,
}

impl PointingConfig {
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        Ok(())
    }
}

pub struct PointingInput<'a> {
    pub t: SimTime,
    pub gyro1: &'a GyroOutput,
    pub star_tracker: &'a StOutput,
    pub magnetometer: &'a MagOutput,
    pub wheel_speed_radps: [f64; 3],
    pub r_gcrf_m: Vector3<f64>,
    pub v_gcrf_mps: Vector3<f64>,
    pub sun_gcrf_m: Vector3<f64>,
}

pub enum Guidance {
    Inertial {
        q_s_i: UnitQuaternion<f64>,
    },
    AxisTo {
        axis_s: Vector3<f64>,
        dir_gcrf: Vector3<f64>,
    },
    Nadir {
        axis_s: Vector3<f64>,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointingState {
    WaitingForStarTracker,
    Converging,
    Holding,
}

pub struct PointingOutput {
    pub wheel_torque_nm: [f64; 3],
    pub mtq_am2: [f64; 3],
    pub state: PointingState,
    pub axis_error_rad: f64,
}

pub struct Pointing;

impl Pointing {
    pub fn new(_c: &PointingConfig, _cfg: &crate::config::Config) -> Self {
        Pointing
    }
    pub fn reset(&mut self) {}
    pub fn update(&mut self, _i: &PointingInput, _g: &Guidance) -> PointingOutput {
        PointingOutput {
            wheel_torque_nm: [0.0; 3],
            mtq_am2: [0.0; 3],
            state: PointingState::WaitingForStarTracker,
            axis_error_rad: 0.0,
        }
    }
}
impl Pointing {
    pub fn estimate_s(&self) -> Option<(UnitQuaternion<f64>, Vector3<f64>)> {
        None
    }
    pub fn target_s_i(&self) -> Option<UnitQuaternion<f64>> {
        None
    }
}
