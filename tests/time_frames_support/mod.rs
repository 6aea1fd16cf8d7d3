//! Helpers shared by the integration tests: reading the reference files in `tests/data/`.
#![allow(dead_code)]

use std::path::PathBuf;

use adcs_hil::time::Epoch;
use nalgebra::{Matrix3, Rotation3, Vector3};

pub fn data_path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

pub fn read(rel: &str) -> String {
    let p = data_path(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()))
}

/// A CSV with one header row, as (header, rows of f64 with non-numeric cells as NaN).
pub fn csv(rel: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = read(rel);
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

pub fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("column {name} missing"))
}

pub fn json(rel: &str) -> serde_json::Value {
    serde_json::from_str(&read(rel)).expect("valid JSON")
}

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
