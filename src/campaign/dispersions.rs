//! The dispersions file: which config keys a campaign disperses, how, and which loop flies.
//!
//! ```toml
//! seed = 2026                   # campaign seed: run i's draws come from (seed, i, key)
//! loop = "unit_detumble"        # the closed loop: "unit_detumble" or "daemon_fsw" (`LoopKind`)
//! duration_s = 5683.0           # optional: overrides scenario.duration_s
//! detumble_rate_degps = 0.5     # optional: detumbled = |ω| below it to the end (default: the
//!                               # star tracker's rate limit, devices.star_tracker.max_rate_radps)
//! noise_seed = "per_run"        # "per_run" (default): scenario.seed drawn per run; "fixed"
//!
//! [requirements]                # optional, each run judged against them (`Requirements`)
//! detumble_time_max_s = 10800.0
//!
//! [[disperse]]
//! key = "spacecraft.inertia_s_kgm2"
//! apply = "scale"               # set (default) | scale | offset | rotate
//! dist = "uniform"              # uniform {min, max} | normal {mean, sigma, truncate = [lo, hi]}
//! min = 0.9
//! max = 1.1
//! per_axis = true               # one draw per element (a 3×3 matrix: per axis, I_ij √(s_i s_j))
//!
//! [[fault]]                     # with this probability per run, appended to devices.faults
//! probability = 0.05
//! device = "star_tracker"
//! at_s = 0.0
//! fault = { kind = "st_never_acquires" }
//! ```
//!
//! `apply`: `set` writes the draw, `scale` multiplies the config's value by it, `offset` adds
//! it, `rotate` turns a 3-vector (an actuator axis) by the rotation vector of the three draws
//! (rad, `per_axis = true`): v' = exp([θ]×) v (Rodrigues' formula, Shuster 1993 eq. 96).
//!
//! Checked before any run (every error names this file, its line and the key): the key is a
//! key of the config schema ([`crate::config::Config`], unknown keys get the loader's
//! suggestion); `scale`, `offset` and `rotate` need the key written in the config (its value is
//! the nominal); and the config must stay valid at **every corner of the distribution's
//! support** (each draw at its lowest and at its highest value, the other dispersions at
//! nominal). A `normal` without `truncate` is checked at mean ± [`NORMAL_REACH_SIGMA`] σ, the
//! furthest the generator can draw. Corners suffice where validity is convex in the draws
//! (bounds of a scalar; a scaled inertia is positive definite at every corner ⇒ everywhere);
//! the drawn configs of all runs are validated too, before the first run.

use super::{CampaignError, LoopKind, Requirements};
use crate::config::{self, ConfigError, ConfigIssue};
use crate::devices::rng::{DeviceRng, Stream};
use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;
use toml::{Spanned, Table, Value};

/// The furthest an untruncated normal draw reaches, σ: the Marsaglia polar method on 53-bit
/// uniforms returns |z| ≤ √(−2 ln s) with s ≥ 2⁻¹⁰⁴ (u = 2⁻⁵², v = 0), i.e. ≤ 12.007.
pub const NORMAL_REACH_SIGMA: f64 = 12.01;

/// Most draws one dispersion may make (its corners are 2^n configs to validate).
pub const MAX_DRAWS: usize = 9;

/// How many times a truncated normal is redrawn before the draw is refused (a truncation far
/// in the tail: the campaign fails loudly rather than loop).
const MAX_REDRAWS: usize = 10_000;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDe {
    seed: u64,
    #[serde(rename = "loop")]
    loop_kind: Spanned<String>,
    duration_s: Option<Spanned<f64>>,
    detumble_rate_degps: Option<Spanned<f64>>,
    noise_seed: Option<Spanned<String>>,
    #[serde(default)]
    requirements: Requirements,
    #[serde(default)]
    disperse: Vec<DisperseDe>,
    #[serde(default)]
    fault: Vec<FaultDe>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DisperseDe {
    key: Spanned<String>,
    apply: Option<Spanned<String>>,
    dist: Spanned<String>,
    min: Option<f64>,
    max: Option<f64>,
    mean: Option<f64>,
    sigma: Option<f64>,
    truncate: Option<[f64; 2]>,
    #[serde(default)]
    per_axis: bool,
    /// Free text: where the range comes from (for the reader; not used).
    #[allow(dead_code)]
    note: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FaultDe {
    probability: Spanned<f64>,
    device: String,
    at_s: f64,
    duration_s: Option<f64>,
    fault: Table,
}

/// How a draw changes the config's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Apply {
    Set,
    Scale,
    Offset,
    Rotate,
}

impl Apply {
    pub fn name(self) -> &'static str {
        match self {
            Apply::Set => "set",
            Apply::Scale => "scale",
            Apply::Offset => "offset",
            Apply::Rotate => "rotate",
        }
    }
}

/// A distribution of one draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dist {
    Uniform {
        min: f64,
        max: f64,
    },
    Normal {
        mean: f64,
        sigma: f64,
        truncate: Option<(f64, f64)>,
    },
}

impl Dist {
    /// The lowest and highest value a draw can take.
    pub fn support(&self) -> (f64, f64) {
        match *self {
            Dist::Uniform { min, max } => (min, max),
            Dist::Normal {
                truncate: Some((lo, hi)),
                ..
            } => (lo, hi),
            Dist::Normal { mean, sigma, .. } => (
                mean - NORMAL_REACH_SIGMA * sigma,
                mean + NORMAL_REACH_SIGMA * sigma,
            ),
        }
    }

    fn draw(&self, rng: &mut DeviceRng) -> Option<f64> {
        match *self {
            Dist::Uniform { min, max } => Some(min + (max - min) * rng.uniform()),
            Dist::Normal {
                mean,
                sigma,
                truncate,
            } => {
                for _ in 0..MAX_REDRAWS {
                    let x = mean + sigma * rng.normal();
                    match truncate {
                        Some((lo, hi)) if !(lo..=hi).contains(&x) => continue,
                        _ => return Some(x),
                    }
                }
                None
            }
        }
    }
}

/// The shape of a config value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Shape {
    Scalar,
    Vector(usize),
    /// Square n × n.
    Matrix(usize),
}

/// One `[[disperse]]` entry, checked.
#[derive(Debug, Clone)]
pub struct Dispersion {
    pub key: String,
    pub apply: Apply,
    pub dist: Dist,
    pub per_axis: bool,
    /// The config's value (`None` for `set` on a key the config leaves to its default).
    nominal: Option<Value>,
    shape: Shape,
    /// The `key = …` span in the dispersions file.
    span: Range<usize>,
}

/// One `[[fault]]` entry.
#[derive(Debug, Clone)]
pub struct FaultDraw {
    pub probability: f64,
    /// The `devices.faults` element it appends.
    entry: Table,
    pub label: String,
    span: Range<usize>,
}

/// A checked dispersions file against its config.
#[derive(Debug, Clone)]
pub struct Dispersions {
    pub file: String,
    text: String,
    pub seed: u64,
    pub loop_kind: LoopKind,
    pub duration_s: Option<f64>,
    /// The detumble threshold, deg/s (`None`: the star tracker's rate limit).
    pub detumble_rate_degps: Option<f64>,
    /// scenario.seed drawn per run (else the config's).
    pub noise_seed_per_run: bool,
    pub requirements: Requirements,
    pub dispersions: Vec<Dispersion>,
    pub faults: Vec<FaultDraw>,
    /// The resolved config (bases merged, paths absolute).
    base: Table,
}

/// One run's drawn values: a name ([`Dispersion::draw_names`]) → the draw (a factor for `scale`, an offset, a
/// value, a rotation-vector component in rad), and the faults drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Draws {
    pub index: usize,
    pub scenario_seed: u64,
    pub values: BTreeMap<String, f64>,
    pub faults: Vec<String>,
}

fn issue(file: &str, text: &str, at: usize, key: &str, message: String) -> ConfigIssue {
    let (line, column) = config::line_col(text, at);
    ConfigIssue {
        file: file.to_string(),
        line,
        column,
        key: key.to_string(),
        message,
    }
}

/// The value at a dotted path in a table (tables only on the way).
fn get<'a>(t: &'a Table, key: &str) -> Option<&'a Value> {
    let mut segs = key.split('.');
    let first = segs.next()?;
    let mut v = t.get(first)?;
    for s in segs {
        v = v.as_table()?.get(s)?;
    }
    Some(v)
}

/// Sets the value at a dotted path, creating tables on the way.
fn set(t: &mut Table, key: &str, value: Value) {
    let segs: Vec<&str> = key.split('.').collect();
    let mut table = t;
    for s in &segs[..segs.len() - 1] {
        let entry = table
            .entry(s.to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        if !entry.is_table() {
            *entry = Value::Table(Table::new());
        }
        table = entry.as_table_mut().expect("a table");
    }
    table.insert(segs[segs.len() - 1].to_string(), value);
}

fn num(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn shape_of(v: &Value) -> Option<Shape> {
    match v {
        Value::Float(_) | Value::Integer(_) => Some(Shape::Scalar),
        Value::Array(a) if !a.is_empty() && a.iter().all(|x| num(x).is_some()) => {
            Some(Shape::Vector(a.len()))
        }
        Value::Array(a)
            if !a.is_empty()
                && a.iter().all(|r| {
                    r.as_array()
                        .is_some_and(|r| r.len() == a.len() && r.iter().all(|x| num(x).is_some()))
                }) =>
        {
            Some(Shape::Matrix(a.len()))
        }
        _ => None,
    }
}

impl Dispersion {
    /// How many draws one run makes.
    fn n_draws(&self) -> usize {
        match (self.per_axis, self.shape) {
            (false, _) | (_, Shape::Scalar) => 1,
            (true, Shape::Vector(n)) | (true, Shape::Matrix(n)) => n,
        }
    }

    /// The names of the draws in [`Draws::values`].
    /// `key` (or `key[k]` per axis) for `set`; `key scale`, `key offset`, `key rotation_rad`
    /// (with `[k]` per axis) for the others: the draw is a factor, an offset, an angle.
    fn draw_names(&self) -> Vec<String> {
        let base = match self.apply {
            Apply::Set => self.key.clone(),
            a => format!(
                "{} {}",
                self.key,
                if a == Apply::Rotate {
                    "rotation_rad"
                } else {
                    a.name()
                }
            ),
        };
        if self.n_draws() == 1 {
            vec![base]
        } else {
            (0..self.n_draws())
                .map(|k| format!("{base}[{k}]"))
                .collect()
        }
    }

    /// The config value for the draws `x` (one per [`Self::n_draws`]).
    fn value(&self, x: &[f64]) -> Value {
        let xk = |k: usize| if x.len() == 1 { x[0] } else { x[k] };
        let nominal = self.nominal.as_ref();
        let el = |i: usize| {
            nominal
                .and_then(|v| v.as_array())
                .and_then(|a| num(&a[i]))
                .unwrap_or(0.0)
        };
        let combine = |v0: f64, d: f64| match self.apply {
            Apply::Set => d,
            Apply::Scale => v0 * d,
            Apply::Offset => v0 + d,
            Apply::Rotate => unreachable!("rotate is handled per vector"),
        };
        match self.shape {
            Shape::Scalar => Value::Float(combine(nominal.and_then(num).unwrap_or(0.0), x[0])),
            Shape::Vector(n) if self.apply == Apply::Rotate => {
                let v0 = Vector3::new(el(0), el(1), el(2));
                let r = Rotation3::new(Vector3::new(x[0], x[1], x[2]));
                let v = r * v0;
                let _ = n;
                Value::Array(v.iter().map(|c| Value::Float(*c)).collect())
            }
            Shape::Vector(n) => Value::Array(
                (0..n)
                    .map(|i| Value::Float(combine(el(i), xk(i))))
                    .collect(),
            ),
            Shape::Matrix(n) => {
                // Scale only: per axis, I'_ij = I_ij √(s_i s_j) (a congruence D I D with
                // D = diag √s keeps the matrix symmetric and positive definite); else I s.
                let m = |i: usize, j: usize| {
                    nominal
                        .and_then(|v| v.as_array())
                        .and_then(|a| a[i].as_array())
                        .and_then(|r| num(&r[j]))
                        .unwrap_or(0.0)
                };
                Value::Array(
                    (0..n)
                        .map(|i| {
                            Value::Array(
                                (0..n)
                                    .map(|j| Value::Float(m(i, j) * (xk(i) * xk(j)).sqrt()))
                                    .collect(),
                            )
                        })
                        .collect(),
                )
            }
        }
    }
}

/// The schema's complaint about `key` set to `probe` (unknown key, wrong type or length), if any.
fn schema_message(base: &Table, key: &str, probe: Value) -> Option<String> {
    let mut t = base.clone();
    set(&mut t, key, probe);
    match config::from_table(&t, "") {
        Err(ConfigError::Invalid { issues }) => issues
            .into_iter()
            .find(|i| {
                i.message.starts_with("unknown field")
                    || i.message.contains("invalid type")
                    || i.message.contains("invalid length")
            })
            .map(|i| i.message),
        _ => None,
    }
}

impl Dispersions {
    /// Reads and checks the dispersions file at `path` against the loaded config.
    pub fn load(path: &Path, cfg: &config::LoadedConfig) -> Result<Dispersions, CampaignError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let base = cfg.resolved_table()?;
        Self::parse(&file, text, base)
    }

    fn parse(file: &str, text: String, base: Table) -> Result<Dispersions, CampaignError> {
        let bad = |at: usize, key: &str, message: String| -> CampaignError {
            ConfigError::Invalid {
                issues: vec![issue(file, &text, at, key, message)],
            }
            .into()
        };
        let de: FileDe = toml::from_str(&text).map_err(|e| {
            let at = e.span().map_or(0, |s| s.start);
            bad(at, "(document)", e.message().trim().to_string())
        })?;
        let loop_kind = LoopKind::parse(de.loop_kind.get_ref())
            .map_err(|m| bad(de.loop_kind.span().start, "loop", m))?;
        let duration_s = match de.duration_s {
            Some(d) => {
                let v = *d.get_ref();
                if !(v.is_finite() && v > 0.0 && v <= config::MAX_DURATION_S) {
                    return Err(bad(
                        d.span().start,
                        "duration_s",
                        format!(
                            "must be in (0, {}] s, got {v}",
                            config::fmt_num(config::MAX_DURATION_S)
                        ),
                    ));
                }
                Some(v)
            }
            None => None,
        };
        let detumble_rate_degps = match de.detumble_rate_degps {
            Some(d) => {
                let v = *d.get_ref();
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(
                        d.span().start,
                        "detumble_rate_degps",
                        format!("must be finite and > 0, got {v}"),
                    ));
                }
                Some(v)
            }
            None => None,
        };
        let noise_seed_per_run = match de.noise_seed.as_ref().map(|s| s.get_ref().as_str()) {
            None | Some("per_run") => true,
            Some("fixed") => false,
            Some(other) => {
                return Err(bad(
                    de.noise_seed.as_ref().map_or(0, |s| s.span().start),
                    "noise_seed",
                    format!("`{other}` is not a choice: \"per_run\" or \"fixed\""),
                ))
            }
        };
        for (name, v) in [
            ("detumble_time_max_s", de.requirements.detumble_time_max_s),
            (
                "acquisition_time_max_s",
                de.requirements.acquisition_time_max_s,
            ),
            (
                "peak_wheel_momentum_max_nms",
                de.requirements.peak_wheel_momentum_max_nms,
            ),
            ("final_rate_max_degps", de.requirements.final_rate_max_degps),
        ] {
            if let Some(v) = v.filter(|v| !(v.is_finite() && *v >= 0.0)) {
                let at =
                    config::locate(&text, &format!("requirements.{name}")).map_or(0, |s| s.start);
                return Err(bad(
                    at,
                    &format!("requirements.{name}"),
                    format!("must be finite and ≥ 0, got {v}"),
                ));
            }
        }

        let mut dispersions: Vec<Dispersion> = Vec::new();
        for (k, d) in de.disperse.into_iter().enumerate() {
            let (at, key) = (d.key.span().start, d.key.get_ref().clone());
            if dispersions.iter().any(|o| o.key == key) {
                return Err(bad(
                    at,
                    &key,
                    format!("disperse[{k}] `{key}`: dispersed twice"),
                ));
            }
            dispersions.push(dispersion(k, d, &base).map_err(|(at, m)| bad(at, &key, m))?);
        }

        let mut faults = Vec::new();
        for f in de.fault {
            let p = *f.probability.get_ref();
            let at = f.probability.span().start;
            if !(0.0..=1.0).contains(&p) {
                return Err(bad(
                    at,
                    "fault.probability",
                    format!("must be in [0, 1], got {p}"),
                ));
            }
            let mut entry = Table::new();
            entry.insert("device".into(), Value::String(f.device.clone()));
            entry.insert("at_s".into(), Value::Float(f.at_s));
            if let Some(d) = f.duration_s {
                entry.insert("duration_s".into(), Value::Float(d));
            }
            let kind = f
                .fault
                .get("kind")
                .and_then(|k| k.as_str())
                .unwrap_or("?")
                .to_string();
            entry.insert("fault".into(), Value::Table(f.fault));
            faults.push(FaultDraw {
                probability: p,
                label: format!("{} {kind} at {} s", f.device, f.at_s),
                entry,
                span: f.probability.span(),
            });
        }

        let d = Dispersions {
            file: file.to_string(),
            text,
            seed: de.seed,
            loop_kind,
            duration_s,
            detumble_rate_degps,
            noise_seed_per_run,
            requirements: de.requirements,
            dispersions,
            faults,
            base,
        };
        d.check_supports()?;
        Ok(d)
    }

    /// The config must stay valid at every corner of each dispersion's support (the others at
    /// nominal), and with each fault appended.
    fn check_supports(&self) -> Result<(), CampaignError> {
        for d in &self.dispersions {
            let (lo, hi) = d.dist.support();
            let n = d.n_draws();
            for corner in 0..(1usize << n) {
                let x: Vec<f64> = (0..n)
                    .map(|k| if corner >> k & 1 == 0 { lo } else { hi })
                    .collect();
                let mut t = self.base.clone();
                set(&mut t, &d.key, d.value(&x));
                if let Err(e) = config::from_table(&t, &self.file) {
                    let why = e
                        .issues()
                        .iter()
                        .map(|i| format!("`{}` {}", i.key, i.message))
                        .collect::<Vec<_>>()
                        .join("; ");
                    let at = x
                        .iter()
                        .map(|v| config::fmt_num(*v))
                        .collect::<Vec<_>>()
                        .join(", ");
                    return Err(ConfigError::Invalid {
                        issues: vec![issue(
                            &self.file,
                            &self.text,
                            d.span.start,
                            &d.key,
                            format!(
                                "the distribution can produce a non-physical value: at the draw{} [{at}] (its support is [{}, {}]{}) the config is invalid: {why}",
                                if n > 1 { "s" } else { "" },
                                config::fmt_num(lo),
                                config::fmt_num(hi),
                                if matches!(d.dist, Dist::Normal { truncate: None, .. }) {
                                    format!(", mean ± {NORMAL_REACH_SIGMA} σ: truncate it")
                                } else {
                                    String::new()
                                }
                            ),
                        )],
                    }
                    .into());
                }
            }
        }
        for f in &self.faults {
            let mut t = self.base.clone();
            push_fault(&mut t, f.entry.clone());
            if let Err(e) = config::from_table(&t, &self.file) {
                let why = e
                    .issues()
                    .iter()
                    .map(|i| format!("`{}` {}", i.key, i.message))
                    .collect::<Vec<_>>()
                    .join("; ");
                return Err(ConfigError::Invalid {
                    issues: vec![issue(
                        &self.file,
                        &self.text,
                        f.span.start,
                        "fault",
                        format!("the fault makes the config invalid: {why}"),
                    )],
                }
                .into());
            }
        }
        Ok(())
    }

    /// Run `index`'s draws and its resolved config (validated).
    pub fn draw(&self, index: usize) -> Result<(Draws, Table), CampaignError> {
        let mut t = self.base.clone();
        let stream = |name: &str| {
            DeviceRng::for_device(
                self.seed,
                &format!("campaign run {index} {name}"),
                Stream::Noise,
            )
        };
        let mut values = BTreeMap::new();
        for d in &self.dispersions {
            let mut rng = stream(&d.key);
            let mut x = Vec::with_capacity(d.n_draws());
            for _ in 0..d.n_draws() {
                x.push(d.dist.draw(&mut rng).ok_or_else(|| {
                    CampaignError::Invalid(format!(
                        "run {index}: `{}`: no draw fell inside its truncation in {MAX_REDRAWS} tries",
                        d.key
                    ))
                })?);
            }
            for (name, v) in d.draw_names().into_iter().zip(&x) {
                values.insert(name, *v);
            }
            if d.apply == Apply::Set && d.n_draws() == 3 {
                // A vector set per axis (the tip-off rate): its norm is a parameter too.
                let n = x.iter().map(|v| v * v).sum::<f64>().sqrt();
                values.insert(format!("|{}|", d.key), n);
            }
            set(&mut t, &d.key, d.value(&x));
        }
        let mut faults = Vec::new();
        for (k, f) in self.faults.iter().enumerate() {
            if stream(&format!("fault[{k}]")).chance(f.probability) {
                push_fault(&mut t, f.entry.clone());
                faults.push(f.label.clone());
            }
        }
        let scenario_seed = if self.noise_seed_per_run {
            // Below 2^63: the TOML integer of the run's config.
            stream("scenario.seed").next_u64() >> 1
        } else {
            get(&self.base, "scenario.seed")
                .and_then(|v| v.as_integer())
                .map_or(config::ScenarioConfig::default().seed, |s| s as u64)
        };
        set(
            &mut t,
            "scenario.seed",
            Value::Integer(scenario_seed as i64),
        );
        if let Some(d) = self.duration_s {
            set(&mut t, "scenario.duration_s", Value::Float(d));
        }
        // The loop in the file too: `simulate` on it flies what the campaign flew.
        match self.loop_kind {
            LoopKind::UnitDetumble => set(&mut t, "controller.mode", Value::String("bdot".into())),
            // the daemon's unit starts idle; the flight software commands its modes
            LoopKind::DaemonFsw => set(&mut t, "controller.mode", Value::String("none".into())),
        }
        config::from_table(&t, &self.file).map_err(|e| {
            CampaignError::Invalid(format!(
                "{}: run {index}'s drawn config is invalid: {}",
                self.file,
                e.issues()
                    .iter()
                    .map(|i| format!("`{}` {}", i.key, i.message))
                    .collect::<Vec<_>>()
                    .join("; ")
            ))
        })?;
        Ok((
            Draws {
                index,
                scenario_seed,
                values,
                faults,
            },
            t,
        ))
    }

    /// The file's text (kept in the manifest).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The run duration: the file's `duration_s`, else the config's.
    pub fn duration_or(&self, config_s: f64) -> f64 {
        self.duration_s.unwrap_or(config_s)
    }
}

/// One `[[disperse]]` entry (the `k`-th) checked against the config's resolved table: the
/// dispersion, or the offset in the file and the message.
fn dispersion(k: usize, d: DisperseDe, base: &Table) -> Result<Dispersion, (usize, String)> {
    let at = d.key.span().start;
    let key = d.key.get_ref().clone();
    let here = format!("disperse[{k}] `{key}`");
    let fail = |m: String| (at, m);
    if key.is_empty() || key.split('.').any(|s| s.is_empty() || s.contains('[')) {
        return Err(fail(format!(
                "{here}: a key is a dotted path of tables to a value (`spacecraft.mass_kg`); array elements (`a[1]`) are dispersed with `per_axis`"
            )));
    }
    if key == "scenario.seed" {
        return Err(fail(format!(
            "{here}: the noise seed is set by `noise_seed = \"per_run\"`, not dispersed"
        )));
    }
    let apply = match d.apply.as_ref().map(|a| a.get_ref().as_str()) {
        None | Some("set") => Apply::Set,
        Some("scale") => Apply::Scale,
        Some("offset") => Apply::Offset,
        Some("rotate") => Apply::Rotate,
        Some(o) => {
            return Err(fail(format!(
                "{here}: apply `{o}` is not known: set, scale, offset, rotate"
            )))
        }
    };
    let dist = match d.dist.get_ref().as_str() {
        "uniform" => {
            let (Some(min), Some(max)) = (d.min, d.max) else {
                return Err(fail(format!(
                    "{here}: a uniform distribution needs `min` and `max`"
                )));
            };
            if d.mean.is_some() || d.sigma.is_some() || d.truncate.is_some() {
                return Err(fail(format!(
                    "{here}: a uniform distribution takes `min` and `max` only"
                )));
            }
            if !(min.is_finite() && max.is_finite() && min < max) {
                return Err(fail(format!(
                    "{here}: needs finite min < max, got [{min}, {max}]"
                )));
            }
            Dist::Uniform { min, max }
        }
        "normal" => {
            let (Some(mean), Some(sigma)) = (d.mean, d.sigma) else {
                return Err(fail(format!(
                    "{here}: a normal distribution needs `mean` and `sigma`"
                )));
            };
            if d.min.is_some() || d.max.is_some() {
                return Err(fail(format!("{here}: a normal distribution is bounded by `truncate = [lo, hi]`, not min/max")));
            }
            if !(mean.is_finite() && sigma.is_finite() && sigma > 0.0) {
                return Err(fail(format!("{here}: needs a finite mean and sigma > 0")));
            }
            let truncate = match d.truncate {
                Some([lo, hi]) => {
                    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                        return Err(fail(format!("{here}: truncate needs finite lo < hi")));
                    }
                    // The redraw loop must end: the window holds ≥ ~1e-4 of the mass.
                    if hi < mean - 3.7 * sigma || lo > mean + 3.7 * sigma {
                        return Err(fail(format!("{here}: truncate [{lo}, {hi}] lies beyond 3.7 σ of the mean: almost no draw falls in it")));
                    }
                    Some((lo, hi))
                }
                None => None,
            };
            Dist::Normal {
                mean,
                sigma,
                truncate,
            }
        }
        o => {
            return Err((
                d.dist.span().start,
                format!("{here}: dist `{o}` is not known: uniform, normal"),
            ))
        }
    };

    // The key against the schema and the config's value.
    let nominal = get(base, &key).cloned();
    let (lo, _) = dist.support();
    let shape = match &nominal {
            Some(v) => shape_of(v).ok_or_else(|| {
                fail(format!("{here}: the config's value is not a number, a vector or a square matrix of numbers"))
            })?,
            None => {
                // A key the config leaves to its default: its shape from the schema (the
                // first of scalar, 3-, 4-vector, 3×3 that deserialises).
                let probes = [
                    (Shape::Scalar, Value::Float(lo)),
                    (Shape::Vector(3), Value::Array(vec![Value::Float(lo); 3])),
                    (Shape::Vector(4), Value::Array(vec![Value::Float(lo); 4])),
                    (
                        Shape::Matrix(3),
                        Value::Array(vec![Value::Array(vec![Value::Float(lo); 3]); 3]),
                    ),
                ];
                let mut found = None;
                let mut first_msg = None;
                for (shape, probe) in probes {
                    match schema_message(base, &key, probe) {
                        None => {
                            found = Some(shape);
                            break;
                        }
                        Some(m) => {
                            first_msg.get_or_insert(m);
                        }
                    }
                }
                let Some(shape) = found else {
                    let m = first_msg.unwrap_or_default();
                    let leaf = key.rsplit('.').next().unwrap_or(&key);
                    let suggestion = m
                        .strip_prefix("unknown field `")
                        .and_then(|r| {
                            let expected: Vec<&str> = r.split('`').skip(2).step_by(2).collect();
                            config::suggest(leaf, &expected)
                        })
                        .map(|s| format!("; did you mean `{s}`?"))
                        .unwrap_or_default();
                    return Err(fail(format!(
                        "{here}: not a key of the config schema, or not a number, vector or matrix ({m}){suggestion}"
                    )));
                };
                if apply != Apply::Set {
                    return Err(fail(format!(
                        "{here}: apply = \"{}\" needs the config's value, but the config does not write this key (it is the built-in default): write it in the config, or use apply = \"set\"",
                        apply.name()
                    )));
                }
                shape
            }
        };
    match (apply, shape) {
            (Apply::Rotate, Shape::Vector(3)) if d.per_axis => {}
            (Apply::Rotate, _) => {
                return Err(fail(format!("{here}: rotate turns a 3-vector by three draws (a rotation vector, rad): needs a vector of 3 and per_axis = true")))
            }
            (Apply::Set | Apply::Offset, Shape::Matrix(_)) => {
                return Err(fail(format!("{here}: a matrix is dispersed with apply = \"scale\" (per axis: I_ij √(s_i s_j))")))
            }
            (Apply::Scale, Shape::Matrix(_)) if lo <= 0.0 => {
                return Err(fail(format!("{here}: a matrix scale factor must stay > 0; the distribution reaches {lo}")))
            }
            _ => {}
        }
    if d.per_axis && shape == Shape::Scalar {
        return Err(fail(format!(
            "{here}: per_axis needs a vector or matrix value"
        )));
    }
    let disp = Dispersion {
        key: key.clone(),
        apply,
        dist,
        per_axis: d.per_axis,
        nominal,
        shape,
        span: d.key.span(),
    };
    if disp.n_draws() > MAX_DRAWS {
        return Err(fail(format!(
            "{here}: {} draws per run; at most {MAX_DRAWS}",
            disp.n_draws()
        )));
    }
    Ok(disp)
}

fn push_fault(t: &mut Table, entry: Table) {
    let mut faults = get(t, "devices.faults")
        .and_then(|v| v.as_array())
        .cloned()
        .unwrap_or_default();
    faults.push(Value::Table(entry));
    set(t, "devices.faults", Value::Array(faults));
}

/// A run's config file: a header naming the run and its draws, then the resolved TOML.
pub fn config_text(t: &Table, draws: &Draws, campaign: &Path) -> String {
    let mut s = format!(
        "# Run {} of the campaign {} (written by `adcs-hil campaign`): fully resolved, replay it\n# alone with `adcs-hil simulate` on this file. scenario.seed = {}; dispersed:\n",
        draws.index,
        campaign.display(),
        draws.scenario_seed
    );
    for (k, v) in &draws.values {
        s.push_str(&format!("#   {k} = {v}\n"));
    }
    for f in &draws.faults {
        s.push_str(&format!("#   fault: {f}\n"));
    }
    s.push('\n');
    s.push_str(&toml::to_string(t).expect("a TOML table serialises"));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> Table {
        let l = config::load(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/hil-config/picsat.toml"
        )))
        .unwrap();
        l.resolved_table().unwrap()
    }

    fn parse(text: &str) -> Result<Dispersions, CampaignError> {
        Dispersions::parse("d.toml", text.to_string(), base())
    }

    #[test]
    fn scaled_inertia_stays_symmetric_and_draws_repeat() {
        let d = parse("seed = 3\nloop = \"unit_detumble\"\n[[disperse]]\nkey = \"spacecraft.inertia_s_kgm2\"\napply = \"scale\"\ndist = \"uniform\"\nmin = 0.97\nmax = 1.03\nper_axis = true\n").unwrap();
        let (a, ta) = d.draw(5).unwrap();
        let (b, tb) = d.draw(5).unwrap();
        assert_eq!(a, b);
        assert_eq!(ta, tb);
        let (c, _) = d.draw(6).unwrap();
        assert_ne!(a.values, c.values);
        let c = config::from_table(&ta, "x").unwrap();
        let i = c.spacecraft.inertia_s();
        assert_eq!(i, i.transpose());
        let s0 = a.values["spacecraft.inertia_s_kgm2 scale[0]"];
        assert!((i[(0, 0)] / 0.03610 - s0).abs() < 1e-12);
    }

    #[test]
    fn rotate_keeps_the_axis_unit() {
        let d = parse("seed = 1\nloop = \"unit_detumble\"\n[[disperse]]\nkey = \"devices.mtq_x.axis_s\"\napply = \"rotate\"\ndist = \"normal\"\nmean = 0.0\nsigma = 0.01\ntruncate = [-0.03, 0.03]\nper_axis = true\n").unwrap();
        let (_, t) = d.draw(0).unwrap();
        let a = get(&t, "devices.mtq_x.axis_s").unwrap().as_array().unwrap();
        let n: f64 = a
            .iter()
            .map(|x| num(x).unwrap().powi(2))
            .sum::<f64>()
            .sqrt();
        assert!((n - 1.0).abs() < 1e-12);
        assert!(num(&a[1]).unwrap() != 0.0 || num(&a[2]).unwrap() != 0.0);
    }
}
