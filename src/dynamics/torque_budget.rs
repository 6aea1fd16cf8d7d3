//! Disturbance-torque budget of a run (the paper's Figure 13, "validated attitude disturbances
//! (absolute torques)"): the RMS and maximum of each term's magnitude over the run, and the
//! worst-case angular acceleration ‖I⁻¹ T_dst‖ of section 5.1 (compared there with
//! 4.15e-5 s⁻² to size the disturbance-free identification window, eq. 11).
//!
//! Each term is taken as it enters eq. 13, i.e. with the per-axis gain: `K_dst ⊙ T_i` (in S),
//! so the four terms add up to the total `T_dst`. The acceleration is `I_a⁻¹ T_dst,a` in the
//! principal axes. Two worst cases are given: the largest instantaneous value over the run,
//! and the conservative bound Σ_i max_t ‖I⁻¹ K ⊙ T_i‖ (every term at its own worst at once),
//! which is the kind of "very conservative estimation" the paper made.

use std::fmt;

use nalgebra::{UnitQuaternion, Vector3};

use super::ambient::AmbientSample;
use super::attitude::AttitudeInputs;
use super::orbit::{ForceContextSource, OrbitFault};
use super::plant::Plant;
use crate::time::{ns_from_s, s_from_ns};

/// Names of the four terms, in [`TorqueBudget::terms`] order (paper eq. 13 / Figure 13).
pub const TERM_NAMES: [&str; 4] = [
    "residual dipole (A23)",
    "gravity gradient (A22)",
    "aerodynamic drag (A16-A17)",
    "solar radiation pressure (A18-A21)",
];

/// Statistics of one term's magnitude.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TermStats {
    /// RMS of ‖K ⊙ T‖ over the samples, N·m.
    pub rms_nm: f64,
    /// Maximum of ‖K ⊙ T‖, N·m.
    pub max_nm: f64,
    /// RMS of each S component of K ⊙ T, N·m.
    pub rms_s_nm: Vector3<f64>,
    /// Maximum of ‖I⁻¹ q_a_s (K ⊙ T)‖, s⁻².
    pub max_accel_radps2: f64,
}

/// The budget of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TorqueBudget {
    /// Residual dipole, gravity gradient, drag, SRP (the [`TERM_NAMES`] order).
    pub terms: [TermStats; 4],
    /// The total T_dst of eq. 13.
    pub total: TermStats,
    /// Σ of the terms' `max_accel_radps2`: every term at its own worst at once, s⁻².
    pub bound_accel_radps2: f64,
    pub samples: u64,
    pub duration_s: f64,
    /// Fraction of the samples in full or partial shadow.
    pub shadow_fraction: f64,
    pub min_altitude_m: f64,
    pub max_altitude_m: f64,
    pub mean_density_kgm3: f64,
}

/// Accumulates [`AmbientSample`]s into a [`TorqueBudget`].
#[derive(Debug, Clone)]
pub struct BudgetAccumulator {
    k_dst: Vector3<f64>,
    i_a_kgm2: Vector3<f64>,
    q_a_s: UnitQuaternion<f64>,
    sum2: [f64; 5],
    sum2_s: [Vector3<f64>; 5],
    max: [f64; 5],
    max_acc: [f64; 5],
    n: u64,
    shadow: u64,
    h_min: f64,
    h_max: f64,
    rho_sum: f64,
    t0_ns: Option<i64>,
    t1_ns: i64,
}

impl BudgetAccumulator {
    /// `k_dst`: the gain of eq. 13 (S); `i_a_kgm2`: principal moments; `q_a_s`: S → A.
    pub fn new(k_dst: Vector3<f64>, i_a_kgm2: Vector3<f64>, q_a_s: UnitQuaternion<f64>) -> Self {
        Self {
            k_dst,
            i_a_kgm2,
            q_a_s,
            sum2: [0.0; 5],
            sum2_s: [Vector3::zeros(); 5],
            max: [0.0; 5],
            max_acc: [0.0; 5],
            n: 0,
            shadow: 0,
            h_min: f64::INFINITY,
            h_max: f64::NEG_INFINITY,
            rho_sum: 0.0,
            t0_ns: None,
            t1_ns: 0,
        }
    }

    /// The four terms `K ⊙ T_i` of a sample, in [`TERM_NAMES`] order, then the total `T_dst`
    /// (S, N·m): what [`BudgetAccumulator::push`] accumulates.
    pub fn terms(&self, e: &AmbientSample) -> [Vector3<f64>; 5] {
        let t = &e.torques;
        let k = self.k_dst;
        [
            k.component_mul(&t.residual_dipole_s_nm),
            k.component_mul(&t.gravity_gradient_s_nm),
            k.component_mul(&t.drag_s_nm),
            k.component_mul(&t.srp_s_nm),
            t.total_s_nm,
        ]
    }

    pub fn push(&mut self, e: &AmbientSample) {
        let terms = self.terms(e);
        for (i, v) in terms.iter().enumerate() {
            let m = v.norm();
            self.sum2[i] += m * m;
            self.sum2_s[i] += v.component_mul(v);
            self.max[i] = self.max[i].max(m);
            // eq. 8: the angular acceleration the torque alone produces, I⁻¹ T in A
            let acc = (self.q_a_s * v).component_div(&self.i_a_kgm2).norm();
            self.max_acc[i] = self.max_acc[i].max(acc);
        }
        self.n += 1;
        if e.sunlit_fraction < 1.0 {
            self.shadow += 1;
        }
        self.h_min = self.h_min.min(e.h_m);
        self.h_max = self.h_max.max(e.h_m);
        self.rho_sum += e.rho_kgm3;
        self.t0_ns.get_or_insert(e.t_ns);
        self.t1_ns = e.t_ns;
    }

    pub fn finish(&self) -> TorqueBudget {
        let n = self.n.max(1) as f64;
        let stats = |i: usize| TermStats {
            rms_nm: (self.sum2[i] / n).sqrt(),
            max_nm: self.max[i],
            rms_s_nm: (self.sum2_s[i] / n).map(f64::sqrt),
            max_accel_radps2: self.max_acc[i],
        };
        let terms = [stats(0), stats(1), stats(2), stats(3)];
        TorqueBudget {
            bound_accel_radps2: terms.iter().map(|t| t.max_accel_radps2).sum(),
            terms,
            total: stats(4),
            samples: self.n,
            duration_s: s_from_ns(self.t1_ns - self.t0_ns.unwrap_or(0)),
            shadow_fraction: self.shadow as f64 / n,
            min_altitude_m: self.h_min,
            max_altitude_m: self.h_max,
            mean_density_kgm3: self.rho_sum / n,
        }
    }
}

/// Runs `plant` for `duration_s` with actuators idle (open loop: torquers off, wheels stopped,
/// as the paper's identification data), sampling the environment after every attitude step.
/// `None` if the plant has no environment attached; the plant's fault if it stops.
pub fn run<E: ForceContextSource>(
    plant: &mut Plant<E>,
    duration_s: f64,
) -> Option<Result<TorqueBudget, OrbitFault>> {
    run_observed(plant, duration_s, |_, _| {})
}

/// [`run`], handing `observe` each sample's time (ns) and its terms
/// ([`BudgetAccumulator::terms`]) as they are accumulated (`adcs-hil plot` draws them).
pub fn run_observed<E: ForceContextSource>(
    plant: &mut Plant<E>,
    duration_s: f64,
    mut observe: impl FnMut(i64, &[Vector3<f64>; 5]),
) -> Option<Result<TorqueBudget, OrbitFault>> {
    let models = plant.ambient_model()?;
    let d = models.disturbances();
    let mut acc = BudgetAccumulator::new(d.k_dst(), d.i_a_kgm2(), d.q_a_s());
    let mut push = |acc: &mut BudgetAccumulator, e: &AmbientSample| {
        observe(e.t_ns, &acc.terms(e));
        acc.push(e);
    };
    push(&mut acc, plant.ambient()?);
    let dt_ns = plant.attitude_step_ns();
    let n = (ns_from_s(duration_s) + dt_ns - 1) / dt_ns;
    let inputs = AttitudeInputs::default();
    for _ in 0..n {
        plant.step(&inputs);
        if let Some(f) = plant.fault() {
            return Some(Err(f.clone()));
        }
        push(&mut acc, plant.ambient()?);
    }
    Some(Ok(acc.finish()))
}

impl TorqueBudget {
    /// Index of the term with the largest RMS and of the one with the smallest.
    pub fn largest_and_smallest(&self) -> (usize, usize) {
        let mut idx = [0usize, 1, 2, 3];
        idx.sort_by(|a, b| self.terms[*a].rms_nm.total_cmp(&self.terms[*b].rms_nm));
        (idx[3], idx[0])
    }
}

impl fmt::Display for TorqueBudget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Disturbance torques (K_dst ⊙ T, eq. 13) over {:.0} s ({} samples; altitude {:.1}…{:.1} km; \
             {:.0} % in shadow; mean density {:.3e} kg/m³)",
            self.duration_s,
            self.samples,
            self.min_altitude_m / 1e3,
            self.max_altitude_m / 1e3,
            self.shadow_fraction * 100.0,
            self.mean_density_kgm3
        )?;
        writeln!(
            f,
            "  {:<36} {:>11} {:>11}   {:>10} {:>10} {:>10}   {:>12}",
            "term", "RMS N·m", "max N·m", "RMS x_S", "RMS y_S", "RMS z_S", "max |I⁻¹T| s⁻²"
        )?;
        let row = |f: &mut fmt::Formatter<'_>, name: &str, t: &TermStats| {
            writeln!(
                f,
                "  {:<36} {:>11.3e} {:>11.3e}   {:>10.2e} {:>10.2e} {:>10.2e}   {:>12.3e}",
                name,
                t.rms_nm,
                t.max_nm,
                t.rms_s_nm.x,
                t.rms_s_nm.y,
                t.rms_s_nm.z,
                t.max_accel_radps2
            )
        };
        let mut order = [0usize, 1, 2, 3];
        order.sort_by(|a, b| self.terms[*b].rms_nm.total_cmp(&self.terms[*a].rms_nm));
        for i in order {
            row(f, TERM_NAMES[i], &self.terms[i])?;
        }
        row(f, "total T_dst", &self.total)?;
        writeln!(
            f,
            "  worst-case ‖I⁻¹ T_dst‖: {:.3e} s⁻² (largest instantaneous), {:.3e} s⁻² (every term at its worst at once); paper §5.1: 4.15e-5 s⁻²",
            self.total.max_accel_radps2, self.bound_accel_radps2
        )
    }
}
