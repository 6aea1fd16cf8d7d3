//! Reading the Orekit summary's vectors, matrices and dates, and comparing rotations.

use adcs_hil::time::Epoch;
use nalgebra::{Matrix3, Rotation3, Vector3};

pub fn vec3(v: &serde_json::Value) -> Vector3<f64> {
    Vector3::new(
        v[0].as_f64().expect("number"),
        v[1].as_f64().expect("number"),
        v[2].as_f64().expect("number"),
    )
}

pub fn mat3(v: &serde_json::Value) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| v[i][j].as_f64().expect("number"))
}

/// Angle between two rotations from the skew part (accurate near zero, unlike acos).
pub fn angle_between(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    let m = (a.inverse() * b).into_inner();
    let k = m - m.transpose();
    (Vector3::new(k[(2, 1)], k[(0, 2)], k[(1, 0)]).norm() / 2.0).asin()
}

/// Rotation from a matrix that is orthonormal to ~1e-16 (Orekit output).
pub fn rot(m: Matrix3<f64>) -> Rotation3<f64> {
    Rotation3::from_matrix_unchecked(m)
}

pub fn utc(s: &str) -> Epoch {
    let t = s.trim_end_matches('Z');
    Epoch::from_gregorian_str(&format!("{t} UTC")).expect("valid UTC date")
}

/// Check epochs in the Orekit summary's `aux_frames_eop_ephemerides` (t = 0, 6, 12, 24 h).
pub const OREKIT_AUX_EPOCHS: usize = 4;

/// The summary's `aux_frames_eop_ephemerides`; panics unless it has its
/// [`OREKIT_AUX_EPOCHS`] entries (a loop over fewer would check less, over none nothing).
pub fn orekit_aux(summary: &serde_json::Value) -> &[serde_json::Value] {
    let aux = summary["aux_frames_eop_ephemerides"]
        .as_array()
        .expect("aux_frames_eop_ephemerides array");
    assert_eq!(aux.len(), OREKIT_AUX_EPOCHS, "Orekit check epochs");
    aux
}
