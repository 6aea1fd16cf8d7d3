//! `adcs-hil identify`: the paper's model identification and validation from telemetry
//! (§5.1 steps 1-4, §6.1), on a recorded `devices.csv` or any CSV of gyro time series.
//!
//! 1. Open-loop stretches (torquers off, wheels stopped) of at least N samples, cut into
//!    100 s subsets; odd subsets identify, even ones validate ([`stretches`]).
//! 2. Steps 1-2 ([`torque_free`]): inertia shape, gyro biases and each subset's initial rate by
//!    Levenberg-Marquardt ([`lsq`]) on the torque-free eq. 8; the eq. 11 window
//!    Δt ≤ ‖ω(t_i)‖ / (10 ‖I⁻¹T_dst,max‖) for the data given.
//! 3. Steps 3-4 ([`disturbance`]): m_mag and K_dst of eq. 13 on whole stretches, alternately
//!    identifying and validating, with the environment rebuilt along the config's orbit
//!    ([`environment`]).
//! 4. §6.1 ([`detumble`]): k_det of eq. 14 and the initial rate on one detumbling stretch,
//!    validated on the others.
//!
//! Every fit reports standard errors and correlations from the Jacobian at the optimum, and
//! eq. 12 per subset and axis ([`metric`]) for its identification and validation sets.
//! [`report`] prints it and writes the `hil-config` TOML snippet; [`plot`] the figures.

pub mod detumble;
pub mod disturbance;
pub mod environment;
pub mod lsq;
pub mod metric;
pub mod model;
pub mod plot;
pub mod report;
pub mod stretches;
pub mod telemetry;
pub mod torque_free;

use crate::config::Config;
use environment::EnvTable;
use lsq::Fit;
use metric::SubsetMetric;
use model::Sampling;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::path::Path;
use stretches::{Span, SplitRule, StretchOptions};
use telemetry::Telemetry;
use torque_free::{InertiaShape, SubsetData, TorqueFreeModel};

/// Why an identification could not run.
#[derive(Debug, thiserror::Error)]
pub enum IdentifyError {
    #[error(transparent)]
    Telemetry(#[from] telemetry::TelemetryError),
    #[error("{file}: no usable open-loop stretch (torquers off, wheels stopped, at least {min} consecutive valid gyro samples without a gap): {detail}; nothing identified")]
    NoOpenLoop {
        file: String,
        min: usize,
        detail: String,
    },
    #[error("the environment along the orbit: {0}")]
    Environment(#[from] crate::scenario::ScenarioError),
    #[error("{0}")]
    Invalid(String),
}

/// Identification settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    pub stretch: StretchOptions,
    /// Subset length of steps 1-2, s (the paper: 100).
    pub subset_s: f64,
    pub rule: SplitRule,
    /// Free products of inertia in steps 1-2.
    pub products: bool,
    pub sampling: Sampling,
    /// Step of the rebuilt environment, s (a divisor of the config's orbit step).
    pub env_step_s: f64,
    /// Run steps 3-4.
    pub disturbances: bool,
    /// Run the detumble identification when detumbling stretches exist.
    pub detumble: bool,
    /// Time of a B-dot control-cycle start, s since the epoch.
    pub bdot_phase_s: f64,
    /// Passes of steps 3-4; after each but the last, steps 1-2 are fitted again with the
    /// identified eq. 13 torque in the model (the paper's "iterating modeling results against
    /// in-orbit data", §5.1), since 100 s subsets exceed the eq. 11 window. 1: the paper's
    /// single pass.
    pub refine_rounds: usize,
}

impl Options {
    /// The defaults for a scenario config: the gyro's output period as its averaging interval.
    pub fn for_config(c: &Config) -> Self {
        Options {
            stretch: StretchOptions::default(),
            subset_s: 100.0,
            rule: SplitRule::Odd,
            products: false,
            sampling: Sampling {
                gyro_interval_s: c.devices.gyro1.sample_period_s,
                // RK4 at 0.25 s: on a noise-free record the residual at the truth is 2.74e-7
                // rad/s (2.73e-7 at 0.1 s), against 8.7e-5 of gyro noise.
                max_step_s: 0.25,
                noise: gyro_noise(&c.devices.gyro1),
            },
            env_step_s: 1.0,
            disturbances: true,
            detumble: true,
            bdot_phase_s: 0.0,
            refine_rounds: 3,
        }
    }
}

/// The gyro noise of a config's gyro, if it has a Gauss-Markov bias to whiten (white noise
/// alone needs no whitening: the per-axis reweighting of steps 1-2 covers it): the angle random
/// walk over the output period (`devices::gyro`) and the bias instability's stationary σ.
pub fn gyro_noise(g: &crate::devices::config::GyroConfig) -> Option<model::GyroNoise> {
    let gm = Vector3::from(g.bias_instability_radps) / crate::devices::gyro::GM_ADEV_PEAK_FACTOR;
    let t = g.sample_period_s;
    let white = Vector3::from(g.arw_rad_per_sqrt_s) / t.sqrt();
    let usable = gm.iter().all(|s| *s > 0.0)
        && g.bias_correlation_time_s > 0.0
        && t > 0.0
        && white.iter().all(|s| *s > 0.0 && s.is_finite());
    usable.then_some(model::GyroNoise {
        white_radps: white,
        gm_sigma_radps: gm,
        gm_tau_s: g.bias_correlation_time_s,
    })
}

/// One identified value with its standard error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    pub value: f64,
    pub se: f64,
}

/// A fit's identification and validation sets.
#[derive(Debug, Clone)]
pub struct Sets {
    pub identification: Vec<SubsetMetric>,
    pub validation: Vec<SubsetMetric>,
}

/// Steps 1-2.
#[derive(Debug, Clone)]
pub struct TorqueFreeResult {
    pub inertia_s_kgm2: Matrix3<f64>,
    /// [I_xx, I_yy, I_zz, I_xy, I_xz, I_yz] with standard errors (the products NaN-free only
    /// when free).
    pub moments: [Estimate; 6],
    pub bias_s_radps: [Estimate; 3],
    /// Correlation of the shared parameters (inertia shape, then the biases).
    pub correlation: Option<nalgebra::DMatrix<f64>>,
    pub parameter_names: Vec<String>,
    pub fit: Fit,
    pub weights: Vector3<f64>,
    pub sets: Sets,
    /// Eq. 11: min over the identification subsets of ‖ω(t_i)‖, rad/s …
    pub omega_min_radps: f64,
    /// … the largest ‖I⁻¹ T_dst‖ along the data with the config's disturbance values, s⁻² …
    pub alpha_dst_max_ps2: f64,
    /// … and the window Δt ≤ ‖ω(t_i)‖ / (10 ‖I⁻¹T_dst,max‖), s.
    pub window_s: f64,
    /// Passes of steps 1-2 repeated with the step-3 torque in the model.
    pub refinement_rounds: usize,
}

/// Steps 3-4.
#[derive(Debug, Clone)]
pub struct DisturbanceResult {
    pub m_mag_s_am2: [Estimate; 3],
    pub k_dst: [Estimate; 3],
    pub correlation: Option<nalgebra::DMatrix<f64>>,
    pub fit: Fit,
    pub sets: Sets,
    /// Samples of the stretches left out for want of an attitude.
    pub samples_without_attitude: usize,
}

/// §6.1.
#[derive(Debug, Clone)]
pub struct DetumbleResult {
    pub k_det: Estimate,
    pub fit: Fit,
    pub sets: Sets,
    /// Per stretch: Σ_k | ‖ω_meas − b‖ − ‖ω_model‖ | (the paper's Figure 20 compares norms).
    pub norm_sums_radps: Vec<(bool, f64)>,
}

/// Everything `identify` found.
#[derive(Debug, Clone)]
pub struct Identification {
    pub file: String,
    pub samples: usize,
    pub open_loop_stretches: Vec<(f64, f64)>,
    pub subsets: usize,
    pub torque_free: TorqueFreeResult,
    pub disturbance: Option<DisturbanceResult>,
    pub detumble: Option<DetumbleResult>,
    /// Why a step was skipped.
    pub notes: Vec<String>,
    /// The gyro's mount (S → sensor), for the config snippet.
    pub gyro_mount: UnitQuaternion<f64>,
    /// The correlated gyro noise whitened out of the residuals (`None`: taken as white).
    pub noise: Option<model::GyroNoise>,
}

fn est(fit: &Fit, i: usize) -> Estimate {
    Estimate {
        value: fit.x[i],
        se: fit.se(i),
    }
}

/// The samples of a span.
fn span_len_s(tm: &Telemetry, s: &Span) -> (f64, f64) {
    (tm.t_s[s.start], tm.t_s[s.end - 1])
}

/// Fits each validation block's own parameters with the shared ones fixed, and returns the
/// model's eq. 12 per block.
fn eq12_of<M: lsq::BlockModel>(
    model: &M,
    x: &[f64],
    data: &SubsetData,
    bias: &Vector3<f64>,
    index: &[usize],
    rates: impl Fn(usize, &[f64]) -> Vec<Vector3<f64>>,
) -> Vec<SubsetMetric> {
    let ng = model.n_global();
    let nl = model.n_local();
    (0..model.n_blocks())
        .map(|j| {
            let l = &x[ng + j * nl..ng + (j + 1) * nl];
            let w = rates(j, l);
            metric::eq12(index[j], &data.times[j], &data.meas[j], bias, &w)
        })
        .collect()
}

/// Runs the identification on `tm` (read from `file`) with the scenario config `c`.
pub fn identify(
    tm: &Telemetry,
    file: &str,
    c: &Config,
    base_dir: &Path,
    o: &Options,
) -> Result<Identification, IdentifyError> {
    let mut notes = Vec::new();
    let open = stretches::open_loop_stretches(tm, &o.stretch);
    if open.is_empty() {
        let why = if tm.mtq_am2.is_none() && tm.wheel_radps.is_none() && tm.mode.is_none() {
            format!(
                "{} samples, none in a run of {} without a gap",
                tm.len(),
                o.stretch.min_samples
            )
        } else {
            format!(
                "{} samples; in none of the runs of {} were the torquers off and the wheels stopped throughout",
                tm.len(),
                o.stretch.min_samples
            )
        };
        return Err(IdentifyError::NoOpenLoop {
            file: file.into(),
            min: o.stretch.min_samples,
            detail: why,
        });
    }
    let dt = stretches::median_step_s(&tm.t_s).unwrap_or(1.0);
    let m = (o.subset_s / dt).round().max(2.0) as usize;
    let subsets = stretches::subsets(&open, m);
    let (id, val) = stretches::split(&subsets, o.rule);
    if id.is_empty() {
        return Err(IdentifyError::NoOpenLoop {
            file: file.into(),
            min: o.stretch.min_samples,
            detail: "no identification subset".into(),
        });
    }
    let t_end = tm.t_s[tm.len() - 1] + 2.0 * o.sampling.gyro_interval_s + 1.0;
    let env = EnvTable::build(c, base_dir, t_end, o.env_step_s)?;

    // ---- Steps 1-2, then 3-4, alternately (see `Options::refine_rounds`) ----
    let prior = c.spacecraft.inertia_s();
    let shape = InertiaShape {
        trace_kgm2: prior.trace(),
        products: o.products,
    };
    let spans = |v: &[(usize, Span)]| v.iter().map(|(_, s)| *s).collect::<Vec<_>>();
    let idx = |v: &[(usize, Span)]| v.iter().map(|(k, _)| *k).collect::<Vec<_>>();
    let (id_spans, val_spans) = (spans(&id), spans(&val));
    let sets12 = Sets12 {
        shape,
        id: SubsetData::new(tm, &id_spans),
        val: SubsetData::new(tm, &val_spans),
        id_index: idx(&id),
        val_index: idx(&val),
        sampling: o.sampling,
    };
    let mut x0 = shape.params_of(&prior);
    x0.extend([0.0; 3]);
    x0.extend(sets12.id.omega0_guess(&Vector3::zeros()));
    let mut s12 = sets12.run(&x0, None);
    let mut q_s_i = disturbance::attitudes(tm, &s12.bias);
    // Eq. 13's terms other than the dipole (drag, SRP, gravity gradient), unit gain.
    let other =
        disturbance::other_terms_model(&c.disturbances, c).map_err(IdentifyError::Invalid)?;
    let mut disturbance = None;
    let mut rounds = 0;
    if o.disturbances {
        for round in 0..o.refine_rounds.max(1) {
            match steps_3_4(
                tm,
                &open,
                &q_s_i,
                &env,
                &other,
                c,
                &s12.i_s,
                &s12.bias,
                s12.weights,
                o,
            ) {
                Ok(d) => disturbance = Some(d),
                Err(why) => {
                    notes.push(format!("steps 3-4 skipped: {why}"));
                    break;
                }
            }
            rounds = round + 1;
            if round + 1 == o.refine_rounds.max(1) {
                break;
            }
            // Steps 1-2 again with the identified eq. 13 torque in the model.
            let d = disturbance.as_ref().expect("just set");
            let m = Vector3::from(d.m_mag_s_am2.map(|e| e.value));
            let k = Vector3::from(d.k_dst.map(|e| e.value));
            let b_id = disturbance::Basis::along(tm, &id_spans, &q_s_i, &env, &other);
            let b_val = disturbance::Basis::along(tm, &val_spans, &q_s_i, &env, &other);
            s12 = sets12.run(&s12.fit.x, Some((&b_id, &b_val, m, k)));
            q_s_i = disturbance::attitudes(tm, &s12.bias);
        }
        if rounds > 1 {
            notes.push(format!(
                "steps 1-2 refined {} time(s) with the eq. 13 torque of steps 3-4 in the model (their 100 s subsets exceed the eq. 11 window)",
                rounds - 1
            ));
        }
    }
    // The joint refinement on the step-3 stretches (`disturbance::JointFit`).
    let n = shape.n();
    let mut joint: Option<Fit> = None;
    if let Some(d) = disturbance.as_mut() {
        let (jid, _) = stretches::split(&open, o.rule);
        let (jid, _) = attitude_spans(jid, &q_s_i, &other, o.stretch.min_samples);
        let jspans = spans(&jid);
        let jdata = SubsetData::new(tm, &jspans);
        let jb = disturbance::Basis::along(tm, &jspans, &q_s_i, &env, &other);
        let mut x0 = s12.fit.x[..n + 3].to_vec();
        let (mut m0, mut k0) = (
            Vector3::from(d.m_mag_s_am2.map(|e| e.value)),
            Vector3::from(d.k_dst.map(|e| e.value)),
        );
        if k0.iter().any(|k| !(*k > 0.0 && k.is_finite())) {
            // Eq. 13's gains are positive: start from the config's, with the dipole whose
            // products K_i m_j steps 3-4 found (their well-determined part).
            notes.push(format!(
                "steps 3-4 gave K_dst = [{:.3}, {:.3}, {:.3}] (not all positive); the joint fit starts from the config's",
                k0.x, k0.y, k0.z
            ));
            let kc = Vector3::from(c.disturbances.k_dst);
            m0 *= (k0.abs().iter().product::<f64>() / kc.iter().product::<f64>()).cbrt();
            k0 = kc;
        }
        x0.extend(disturbance::gains::to_fit(&m0, &k0));
        let jm = disturbance::JointFit {
            shape,
            data: &jdata,
            bases: &jb,
            sampling: o.sampling,
            weights: s12.weights,
        };
        x0.extend(jdata.omega0_guess(&s12.bias));
        let jf = lsq::fit(&jm, &x0);
        // Reweighted with the joint model's own per-axis residual RMS: steps 1-2's weights
        // came from a torque-free fit whose residuals hold the disturbance torque's effect too.
        let w = torque_free::axis_rms(&jm, &jf.x, &jm.weights).map(|s| {
            if s > 0.0 && s.is_finite() {
                1.0 / s
            } else {
                1.0
            }
        });
        let jm = disturbance::JointFit { weights: w, ..jm };
        let jf = lsq::fit(&jm, &jf.x);
        let jf = jm.to_mk(&jf);
        d.m_mag_s_am2 = [est(&jf, n + 3), est(&jf, n + 4), est(&jf, n + 5)];
        d.k_dst = [est(&jf, n + 6), est(&jf, n + 7), est(&jf, n + 8)];
        d.correlation = jf
            .correlation(n + 9)
            .map(|c| c.view((n + 3, n + 3), (6, 6)).into_owned());
        notes.push(format!(
            "final inertia, biases, m_mag and K_dst: one joint fit of all of them on the {} step-3 stretches, from the steps' values ({})",
            jspans.len(),
            jf.termination
        ));
        joint = Some(jf);
    }
    let (i_s, bias, mom, mom_se, bias_est) = match &joint {
        Some(jf) => {
            let (mom, se) = shape.moments(&jf.x[..n], jf.cov.as_ref());
            (
                shape.matrix(&jf.x[..n]),
                Vector3::new(jf.x[n], jf.x[n + 1], jf.x[n + 2]),
                mom,
                se,
                [est(jf, n), est(jf, n + 1), est(jf, n + 2)],
            )
        }
        None => {
            let (mom, se) = shape.moments(&s12.fit.x[..n], s12.fit.cov.as_ref());
            (
                s12.i_s,
                s12.bias,
                mom,
                se,
                [est(&s12.fit, n), est(&s12.fit, n + 1), est(&s12.fit, n + 2)],
            )
        }
    };
    // Eq. 12 on the 100 s subsets for the identified model: after the joint fit, its inertia,
    // biases and eq. 13 torque (each subset's initial rate fitted), not the intermediate steps
    // 1-2 pass's.
    let (id_metric, val_metric) = match (&joint, &disturbance) {
        (Some(_), Some(d)) => {
            let q_final = disturbance::attitudes(tm, &bias);
            let b_id = disturbance::Basis::along(tm, &id_spans, &q_final, &env, &other);
            let b_val = disturbance::Basis::along(tm, &val_spans, &q_final, &env, &other);
            let m = Vector3::from(d.m_mag_s_am2.map(|e| e.value));
            let k = Vector3::from(d.k_dst.map(|e| e.value));
            let mut shared = shape.params_of(&i_s);
            shared.extend(bias.iter());
            sets12.evaluate(&shared, s12.weights, (&b_id, &b_val, m, k))
        }
        _ => (s12.id_metric, s12.val_metric),
    };
    let fit = s12.fit;

    // Eq. 11 with the config's disturbance values along the data.
    let i_inv = i_s.try_inverse().unwrap_or_else(Matrix3::zeros);
    let mut alpha_max: f64 = 0.0;
    let mut alpha_seen = false;
    for s in &id_spans {
        for k in s.start..s.end {
            let mag = tm.b_s_t.as_ref().and_then(|m| m[k]);
            let k_dst = Vector3::from(c.disturbances.k_dst);
            let m_mag = Vector3::from(c.disturbances.m_mag_s_am2);
            let t_dst = match q_s_i[k] {
                Some(q) => {
                    let (other, b_s) = other.torque_s(&env.at(tm.t_s[k]), &q, mag, &i_s);
                    // eq. 13
                    Some(k_dst.component_mul(&(other + m_mag.cross(&b_s))))
                }
                None => mag.map(|b| k_dst.component_mul(&m_mag.cross(&b))),
            };
            if let Some(t) = t_dst {
                let a = (i_inv * t).norm();
                if a.is_finite() {
                    alpha_seen = true;
                    if a > alpha_max {
                        alpha_max = a;
                    }
                }
            }
        }
    }
    let omega_min = (0..id_spans.len())
        .map(|j| {
            let l = &fit.x[n + 3 + 3 * j..n + 6 + 3 * j];
            Vector3::new(l[0], l[1], l[2]).norm()
        })
        .fold(f64::INFINITY, f64::min);
    let window_s = if alpha_seen {
        // eq. 11 and the criterion below it: Δt ≤ ‖ω(t_i)‖ / (10 ‖I⁻¹ T_dst,max‖)
        omega_min / (10.0 * alpha_max)
    } else {
        notes.push(
            "eq. 11: no magnetometer or star tracker columns, so no T_dst along the data".into(),
        );
        f64::NAN
    };
    let mut names: Vec<String> = vec!["I_yy/I_xx".into(), "I_zz/I_xx".into()];
    if o.products {
        names.extend(["I_xy/I_xx", "I_xz/I_xx", "I_yz/I_xx"].map(String::from));
    }
    names.extend(["b_x", "b_y", "b_z"].map(String::from));
    let moments = std::array::from_fn(|i| Estimate {
        value: mom[i],
        se: if i < 3 || o.products { mom_se[i] } else { 0.0 },
    });
    let torque_free = TorqueFreeResult {
        inertia_s_kgm2: i_s,
        moments,
        bias_s_radps: bias_est,
        correlation: joint.as_ref().unwrap_or(&fit).correlation(n + 3),
        parameter_names: names,
        fit,
        weights: s12.weights,
        sets: Sets {
            identification: id_metric,
            validation: val_metric,
        },
        omega_min_radps: omega_min,
        alpha_dst_max_ps2: alpha_max,
        window_s,
        refinement_rounds: rounds.saturating_sub(1),
    };

    // ---- §6.1 ----
    let detumble = if o.detumble {
        let det = stretches::detumble_stretches(tm, &o.stretch);
        if det.is_empty() {
            notes.push("detumble: no detumbling stretch (torquers on, wheels stopped)".into());
            None
        } else {
            let (m_mag, k_dst) = match &disturbance {
                Some(d) => (d.m_mag_s_am2.map(|e| e.value), d.k_dst.map(|e| e.value)),
                None => (c.disturbances.m_mag_s_am2, c.disturbances.k_dst),
            };
            match detumble_fit(tm, &det, &q_s_i, &env, c, &i_s, &bias, m_mag, k_dst, o) {
                Ok(r) => Some(r),
                Err(why) => {
                    notes.push(format!("detumble skipped: {why}"));
                    None
                }
            }
        }
    } else {
        None
    };

    Ok(Identification {
        file: file.into(),
        samples: tm.len(),
        open_loop_stretches: open.iter().map(|s| span_len_s(tm, s)).collect(),
        subsets: subsets.len(),
        torque_free,
        disturbance,
        detumble,
        notes,
        gyro_mount: telemetry::Mounts::from_config(c).gyro,
        noise: o.sampling.noise,
    })
}

/// The stretches `v` cut to their samples with an attitude when eq. 13's other terms need one
/// (see `disturbance`), and the samples left out.
fn attitude_spans(
    v: stretches::Indexed<Span>,
    q_s_i: &[Option<UnitQuaternion<f64>>],
    other: &disturbance::OtherTerms,
    min: usize,
) -> (stretches::Indexed<Span>, usize) {
    if other.needs_attitude() {
        stretches::cut_where(&v, |k| q_s_i[k].is_some(), min)
    } else {
        (v, 0)
    }
}

/// The subsets of steps 1-2.
struct Sets12 {
    shape: InertiaShape,
    id: SubsetData,
    val: SubsetData,
    id_index: Vec<usize>,
    val_index: Vec<usize>,
    sampling: Sampling,
}

/// One pass of steps 1-2.
struct Step12 {
    fit: Fit,
    weights: Vector3<f64>,
    i_s: Matrix3<f64>,
    bias: Vector3<f64>,
    id_metric: Vec<SubsetMetric>,
    val_metric: Vec<SubsetMetric>,
}

/// Each subset's eq. 13 inputs (identification, validation), m_mag and K_dst.
type Refinement<'a> = (
    &'a [disturbance::Basis],
    &'a [disturbance::Basis],
    Vector3<f64>,
    Vector3<f64>,
);

impl Sets12 {
    /// Eq. 12 of both sets for fixed shared parameters and eq. 13 torque (each subset's
    /// initial rate fitted).
    fn evaluate(
        &self,
        shared: &[f64],
        weights: Vector3<f64>,
        dist: Refinement<'_>,
    ) -> (Vec<SubsetMetric>, Vec<SubsetMetric>) {
        let n = self.shape.n();
        let bias = Vector3::new(shared[n], shared[n + 1], shared[n + 2]);
        let one = |data: &SubsetData, bases: &[disturbance::Basis], index: &[usize]| {
            if data.times.is_empty() {
                return Vec::new();
            }
            let m = TorqueFreeModel {
                shape: self.shape,
                data,
                sampling: self.sampling,
                weights,
                fixed: Some(shared.to_vec()),
                disturbance: Some((bases, dist.2, dist.3)),
            };
            let f = lsq::fit(&m, &data.omega0_guess(&bias));
            eq12_of(&m, &f.x, data, &bias, index, |j, l| m.rates(j, &[], l))
        };
        (
            one(&self.id, dist.0, &self.id_index),
            one(&self.val, dist.1, &self.val_index),
        )
    }

    /// Steps 1 (fit, reweighted) and 2 (validation) from `x0`, with the eq. 13 torque of a
    /// refinement round or none.
    fn run(&self, x0: &[f64], dist: Option<Refinement<'_>>) -> Step12 {
        let (fit, weights) = torque_free::fit_reweighted(
            |w| TorqueFreeModel {
                shape: self.shape,
                data: &self.id,
                sampling: self.sampling,
                weights: w,
                fixed: None,
                disturbance: dist.map(|(b, _, m, k)| (b, m, k)),
            },
            x0,
        );
        let n = self.shape.n();
        let i_s = self.shape.matrix(&fit.x[..n]);
        let bias = Vector3::new(fit.x[n], fit.x[n + 1], fit.x[n + 2]);
        let shared = fit.x[..n + 3].to_vec();
        let m = TorqueFreeModel {
            shape: self.shape,
            data: &self.id,
            sampling: self.sampling,
            weights,
            fixed: None,
            disturbance: dist.map(|(b, _, m, k)| (b, m, k)),
        };
        let id_metric = eq12_of(&m, &fit.x, &self.id, &bias, &self.id_index, |j, l| {
            m.rates(j, &shared, l)
        });
        let val_metric = if self.val.times.is_empty() {
            Vec::new()
        } else {
            let vm = TorqueFreeModel {
                shape: self.shape,
                data: &self.val,
                sampling: self.sampling,
                weights,
                fixed: Some(shared.clone()),
                disturbance: dist.map(|(_, b, m, k)| (b, m, k)),
            };
            let vf = lsq::fit(&vm, &self.val.omega0_guess(&bias));
            eq12_of(&vm, &vf.x, &self.val, &bias, &self.val_index, |j, l| {
                vm.rates(j, &[], l)
            })
        };
        Step12 {
            fit,
            weights,
            i_s,
            bias,
            id_metric,
            val_metric,
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn steps_3_4(
    tm: &Telemetry,
    open: &[Span],
    q_s_i: &[Option<UnitQuaternion<f64>>],
    env: &EnvTable,
    other: &disturbance::OtherTerms,
    c: &Config,
    i_s: &Matrix3<f64>,
    bias: &Vector3<f64>,
    weights: Vector3<f64>,
    o: &Options,
) -> Result<DisturbanceResult, String> {
    use disturbance::{Basis, DisturbanceModelFit};
    let (id, val) = stretches::split(open, o.rule);
    let (id, d_id) = attitude_spans(id, q_s_i, other, o.stretch.min_samples);
    let (val, d_val) = attitude_spans(val, q_s_i, other, o.stretch.min_samples);
    if id.is_empty() {
        return Err("no identification stretch (with a star-tracker attitude throughout)".into());
    }
    let bases = |v: &[(usize, Span)]| Basis::along(tm, v.iter().map(|(_, s)| s), q_s_i, env, other);
    let (id_b, val_b) = (bases(&id), bases(&val));
    if let Some(b) = id_b.iter().chain(val_b.iter()).find(|b| b.no_field > 0) {
        return Err(format!(
            "{} samples have neither a magnetometer reading nor a star-tracker attitude (the field in S is unknown there)",
            b.no_field
        ));
    }
    let no_att = d_id + d_val;
    let spans = |v: &[(usize, Span)]| v.iter().map(|(_, s)| *s).collect::<Vec<_>>();
    let idx = |v: &[(usize, Span)]| v.iter().map(|(k, _)| *k).collect::<Vec<_>>();
    let id_data = SubsetData::new(tm, &spans(&id));
    let val_data = SubsetData::new(tm, &spans(&val));
    // m_mag and K_dst enter eq. 13 mostly as the products K_i m_j (m × B dominates), which
    // (K, m) → (cK, m/c) leaves unchanged: only the drag, SRP and gravity-gradient terms tell
    // them apart. Stage A fits m_mag with K_dst = 1 (well posed) from the config's m_mag;
    // stage B frees K_dst from there, inside the right valley.
    let mut xa = c.disturbances.m_mag_s_am2.to_vec();
    xa.extend(id_data.omega0_guess(bias));
    let ma = DisturbanceModelFit {
        i_s_kgm2: *i_s,
        bias_s: *bias,
        data: &id_data,
        bases: &id_b,
        sampling: o.sampling,
        weights,
        fixed: None,
        unit_gain: true,
    };
    let fa = lsq::fit(&ma, &xa);
    let mut x0 = fa.x[..3].to_vec();
    x0.extend([1.0, 1.0, 1.0]);
    x0.extend_from_slice(&fa.x[3..]);
    let m = DisturbanceModelFit {
        unit_gain: false,
        ..ma
    };
    let fit = lsq::fit(&m, &x0);
    let g = fit.x[..6].to_vec();
    let id_metric = eq12_of(&m, &fit.x, &id_data, bias, &idx(&id), |j, l| {
        m.rates(j, &g, l)
    });
    let val_metric = if val_data.times.is_empty() {
        Vec::new()
    } else {
        let vm = DisturbanceModelFit {
            i_s_kgm2: *i_s,
            bias_s: *bias,
            data: &val_data,
            bases: &val_b,
            sampling: o.sampling,
            weights,
            fixed: Some(g.clone()),
            unit_gain: false,
        };
        let vf = lsq::fit(&vm, &val_data.omega0_guess(bias));
        eq12_of(&vm, &vf.x, &val_data, bias, &idx(&val), |j, l| {
            vm.rates(j, &[], l)
        })
    };
    Ok(DisturbanceResult {
        m_mag_s_am2: [est(&fit, 0), est(&fit, 1), est(&fit, 2)],
        k_dst: [est(&fit, 3), est(&fit, 4), est(&fit, 5)],
        correlation: fit.correlation(6),
        fit,
        sets: Sets {
            identification: id_metric,
            validation: val_metric,
        },
        samples_without_attitude: no_att,
    })
}

#[allow(clippy::too_many_arguments)]
fn detumble_fit(
    tm: &Telemetry,
    det: &[Span],
    q_s_i: &[Option<UnitQuaternion<f64>>],
    env: &EnvTable,
    c: &Config,
    i_s: &Matrix3<f64>,
    bias: &Vector3<f64>,
    m_mag: [f64; 3],
    k_dst: [f64; 3],
    o: &Options,
) -> Result<DetumbleResult, String> {
    use detumble::{BdotTiming, DetumbleFit};
    let pa = crate::frames::principal_axes(i_s).map_err(|e| e.to_string())?;
    let mut dcfg = c.disturbances.clone();
    dcfg.m_mag_s_am2 = m_mag;
    dcfg.k_dst = k_dst;
    let surfaces = crate::scenario::surface_model(c).map_err(|e| e.to_string())?;
    let dist = crate::dynamics::disturbances::DisturbanceModel::new(
        &dcfg,
        surfaces,
        c.environment.solar_pressure,
        pa.i_a_kgm2,
        pa.q_a_s,
    )
    .map_err(|e| format!("{e:?}"))?;
    // Each stretch from its first sample with an attitude (the model's initial attitude).
    let usable: Vec<Span> = det
        .iter()
        .filter_map(|s| {
            let k = (s.start..s.end).find(|&k| q_s_i[k].is_some())?;
            (s.end - k >= o.stretch.min_samples).then_some(Span {
                start: k,
                end: s.end,
            })
        })
        .collect();
    if usable.is_empty() {
        return Err("no detumbling stretch starts with a star-tracker attitude".into());
    }
    // The identifying stretch: the first that starts on a star-tracker fix (an attitude
    // carried on the gyro is a poorer initial condition), else the middle one (the paper's
    // stretch 2 of 3).
    let fixed_start = |s: &Span| tm.q_s_i.as_ref().is_some_and(|q| q[s.start].is_some());
    let k_id = usable
        .iter()
        .position(fixed_start)
        .unwrap_or(usable.len() / 2);
    let tg = o.sampling.gyro_interval_s;
    let q0 = |s: &Span| {
        // Back from the first reading's time to the model start t_0 − T_g with that reading
        // (eq. A9: q(t − T) = exp(+ω T) ⊗ q(t) in this convention).
        let w = tm.omega_s_radps[s.start] - bias;
        UnitQuaternion::from_scaled_axis(w * tg) * q_s_i[s.start].expect("usable")
    };
    let timing = BdotTiming {
        period_s: c.unit.detumble.control_period_s,
        relax_s: c.unit.detumble.mtq_relax_time_s,
        phase_s: o.bdot_phase_s,
        m_max_am2: [
            c.devices.mtq_x.max_dipole_am2,
            c.devices.mtq_y.max_dipole_am2,
            c.devices.mtq_z.max_dipole_am2,
        ],
    };
    // The B-dot cycle's events (starts, field samples after the relax time) fall on the grid
    // only with a step that divides them: 0.1 s for the unit's 1 s period and 0.1 s relax.
    let sampling = Sampling {
        max_step_s: o.sampling.max_step_s.min(0.1),
        ..o.sampling
    };
    let id_spans = vec![usable[k_id]];
    let val_spans: Vec<Span> = usable
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != k_id)
        .map(|(_, s)| *s)
        .collect();
    let id_data = SubsetData::new(tm, &id_spans);
    let val_data = SubsetData::new(tm, &val_spans);
    let k0 = c.unit.detumble.bdot_gain_am2s_per_t[0];
    let q0s = |spans: &[Span]| spans.iter().map(q0).collect::<Vec<_>>();
    #[allow(clippy::too_many_arguments)]
    fn mk<'a>(
        i_s: &Matrix3<f64>,
        bias: &Vector3<f64>,
        data: &'a SubsetData,
        q0_s_i: Vec<UnitQuaternion<f64>>,
        env: &'a EnvTable,
        dist: &'a crate::dynamics::disturbances::DisturbanceModel,
        timing: BdotTiming,
        sampling: Sampling,
        fixed: Option<Vec<f64>>,
    ) -> DetumbleFit<'a> {
        DetumbleFit {
            i_s_kgm2: *i_s,
            bias_s: *bias,
            data,
            q0_s_i,
            env,
            disturbances: dist,
            timing,
            sampling,
            weights: Vector3::repeat(1.0),
            fixed,
        }
    }
    // Each stretch's own parameters: ω0 (from its first reading), δθ0 = 0.
    let locals = |data: &SubsetData| -> Vec<f64> {
        data.omega0_guess(bias)
            .chunks(3)
            .flat_map(|w| [w[0], w[1], w[2], 0.0, 0.0, 0.0])
            .collect()
    };
    let mut x0 = vec![k0];
    x0.extend(locals(&id_data));
    let m = mk(
        i_s,
        bias,
        &id_data,
        q0s(&id_spans),
        env,
        &dist,
        timing,
        sampling,
        None,
    );
    let fit = lsq::fit(&m, &x0);
    let k_det = fit.x[0];
    let id_metric = eq12_of(&m, &fit.x, &id_data, bias, &[k_id], |j, l| {
        m.rates(j, k_det, l)
    });
    let norm_sum = |data: &SubsetData, j: usize, w: &[Vector3<f64>]| {
        data.meas[j]
            .iter()
            .zip(w)
            .map(|(a, b)| ((a - bias).norm() - b.norm()).abs())
            .sum::<f64>()
    };
    let mut norms = vec![(
        true,
        norm_sum(&id_data, 0, &m.rates(0, k_det, &fit.x[1..7])),
    )];
    let val_metric = if val_data.times.is_empty() {
        Vec::new()
    } else {
        let vm = mk(
            i_s,
            bias,
            &val_data,
            q0s(&val_spans),
            env,
            &dist,
            timing,
            sampling,
            Some(vec![k_det]),
        );
        let vf = lsq::fit(&vm, &locals(&val_data));
        let val_index: Vec<usize> = (0..usable.len()).filter(|k| *k != k_id).collect();
        let out = eq12_of(&vm, &vf.x, &val_data, bias, &val_index, |j, l| {
            vm.rates(j, k_det, l)
        });
        for j in 0..val_spans.len() {
            let l = &vf.x[6 * j..6 * j + 6];
            norms.push((false, norm_sum(&val_data, j, &vm.rates(j, k_det, l))));
        }
        out
    };
    Ok(DetumbleResult {
        k_det: est(&fit, 0),
        fit,
        sets: Sets {
            identification: id_metric,
            validation: val_metric,
        },
        norm_sums_radps: norms,
    })
}
