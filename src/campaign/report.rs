//! `campaign report`: every run's `summary.json` and `dispersed.json` aggregated.
//!
//! * Per metric: the runs that have it, mean with its 95 % interval (normal approximation,
//!   x̄ ± 1.96 s/√n), percentiles (linear interpolation between order statistics, Hyndman &
//!   Fan 1996 type 7) each with a distribution-free 95 % interval from order statistics
//!   (ranks nq ∓ 1.96 √(nq(1−q)), Conover, *Practical Nonparametric Statistics*, 3rd ed.,
//!   §3.2). A run without the metric (never detumbled) counts as +∞ in the percentiles, so a
//!   p95 past the runs that reached it is reported as not reached, never hidden.
//! * The requirement pass rate k/n with its Wilson score interval (Wilson 1927):
//!   (k + z²/2)/(n + z²) ± z/(n + z²) √(k(n−k)/n + z²/4), z = 1.96.
//! * The worst runs by detumble time with their dispersed values; per metric the most
//!   influential dispersed parameter: the largest |Spearman ρ| (ranks, ties averaged) over at
//!   least [`MIN_RUNS_FOR_INFLUENCE`] runs.

use super::dispersions::Draws;
use super::fly::{Status, Summary};
use super::{run_dir, CampaignError, Manifest, DISPERSED, SUMMARY};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The normal quantile of a two-sided 95 % interval.
pub const Z95: f64 = 1.959963984540054;

/// The percentiles reported.
pub const PERCENTILES: [f64; 5] = [0.05, 0.25, 0.50, 0.95, 0.99];

/// How many worst runs are listed.
pub const WORST: usize = 5;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Percentile {
    pub q: f64,
    /// `None`: past the runs that have the metric (not reached).
    pub value: Option<f64>,
    /// 95 % interval; `None` where too few runs bound it (or past the reached ones).
    pub ci95: Option<(f64, f64)>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricStats {
    pub name: String,
    pub unit: String,
    /// Runs that completed.
    pub runs: usize,
    /// Of them, runs with a value.
    pub with_value: usize,
    pub mean: Option<f64>,
    pub mean_ci95: Option<(f64, f64)>,
    pub std: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub percentiles: Vec<Percentile>,
    /// The dispersed parameter with the largest |Spearman ρ| against the metric.
    pub most_influential: Option<(String, f64)>,
    /// How many parameters were ranked, and the |ρ| that one uncorrelated parameter exceeds
    /// with 5 % probability over these runs, 1.96/√(n−1) (under independence Spearman's ρ has
    /// variance 1/(n−1), normal for large n: Kendall & Gibbons, *Rank Correlation Methods*,
    /// 5th ed.): the largest of many parameters is often above it by chance.
    pub parameters_ranked: usize,
    pub rho_noise95: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassRate {
    pub name: String,
    pub passed: usize,
    pub judged: usize,
    pub rate: Option<f64>,
    pub wilson95: Option<(f64, f64)>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstRun {
    pub index: usize,
    pub status: Status,
    pub detumble_time_s: Option<f64>,
    pub error: Option<String>,
    pub dispersed: BTreeMap<String, f64>,
    pub faults: Vec<String>,
}

/// The report (`report.json`; `report.md` is its text).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub runs: usize,
    pub completed: usize,
    pub failed: usize,
    pub missing: Vec<usize>,
    pub metrics: Vec<MetricStats>,
    /// Every requirement, and `all` (a run passes when every requirement does).
    pub pass_rates: Vec<PassRate>,
    pub worst: Vec<WorstRun>,
    #[serde(skip)]
    pub summaries: Vec<Summary>,
    #[serde(skip)]
    pub draws: Vec<Option<Draws>>,
}

/// Percentile of sorted values (+∞ allowed) by linear interpolation (type 7).
fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let h = (sorted.len() - 1) as f64 * q;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    let v = if lo == hi {
        sorted[lo]
    } else {
        sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
    };
    v.is_finite().then_some(v)
}

/// The order-statistic 95 % interval of the q-quantile (1-based ranks l, u).
fn quantile_ci(sorted: &[f64], q: f64) -> Option<(f64, f64)> {
    let n = sorted.len() as f64;
    let half = Z95 * (n * q * (1.0 - q)).sqrt();
    let (l, u) = ((n * q - half).floor(), (n * q + half).ceil() + 1.0);
    if l < 1.0 || u > n {
        return None;
    }
    let (a, b) = (sorted[l as usize - 1], sorted[u as usize - 1]);
    (a.is_finite() && b.is_finite()).then_some((a, b))
}

/// Wilson score interval of k successes in n (z = 1.96).
pub fn wilson(k: usize, n: usize) -> Option<(f64, f64)> {
    if n == 0 {
        return None;
    }
    let (k, n, z2) = (k as f64, n as f64, Z95 * Z95);
    let centre = (k + z2 / 2.0) / (n + z2);
    let half = Z95 / (n + z2) * (k * (n - k) / n + z2 / 4.0).sqrt();
    Some((centre - half, centre + half))
}

/// Ranks 1..n, ties averaged.
fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|a, b| x[*a].total_cmp(&x[*b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]] == x[idx[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for k in &idx[i..=j] {
            r[*k] = avg;
        }
        i = j + 1;
    }
    r
}

/// Fewest runs for a most-influential parameter (below it a rank correlation is noise).
pub const MIN_RUNS_FOR_INFLUENCE: usize = 10;

/// Spearman's ρ (Pearson on the ranks); `None` if either is constant.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 3 {
        return None;
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let n = rx.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    let r = sxy / (sxx * syy).sqrt();
    r.is_finite().then_some(r)
}

/// The metrics reported: name, unit, accessor.
type Metric = (&'static str, &'static str, fn(&Summary) -> Option<f64>);
pub const METRICS: [Metric; 8] = [
    ("detumble_time_s", "s", |s| s.detumble_time_s),
    ("first_below_st_limit_s", "s", |s| s.first_below_st_limit_s),
    ("acquisition_time_s", "s", |s| s.acquisition_time_s),
    ("pointing_converged_s", "s", |s| s.pointing_converged_s),
    ("pointing_rms_arcsec", "arcsec", |s| s.pointing_rms_arcsec),
    ("pointing_max_arcsec", "arcsec", |s| s.pointing_max_arcsec),
    ("peak_wheel_momentum_nms", "N·m·s", |s| {
        Some(s.peak_wheel_momentum_nms)
    }),
    ("final_rate_degps", "deg/s", |s| Some(s.final_rate_degps)),
];

fn metric_stats(
    name: &str,
    unit: &str,
    get: fn(&Summary) -> Option<f64>,
    ok: &[(&Summary, Option<&Draws>)],
) -> MetricStats {
    let vals: Vec<f64> = ok.iter().filter_map(|(s, _)| get(s)).collect();
    let mut sorted: Vec<f64> = ok
        .iter()
        .map(|(s, _)| get(s).unwrap_or(f64::INFINITY))
        .collect();
    sorted.sort_by(f64::total_cmp);
    let n = vals.len();
    let mean = (n > 0).then(|| vals.iter().sum::<f64>() / n as f64);
    let std = mean
        .filter(|_| n > 1)
        .map(|m| (vals.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1) as f64).sqrt());
    let mean_ci95 = mean.zip(std).map(|(m, s)| {
        (
            m - Z95 * s / (n as f64).sqrt(),
            m + Z95 * s / (n as f64).sqrt(),
        )
    });
    let finite: Vec<f64> = sorted.iter().copied().filter(|v| v.is_finite()).collect();
    // The parameter most tied to the metric, over the runs that have it.
    let mut params: BTreeMap<&str, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    for (s, d) in ok {
        if let (Some(v), Some(d)) = (get(s), d) {
            for (k, x) in &d.values {
                let e = params.entry(k.as_str()).or_default();
                e.0.push(*x);
                e.1.push(v);
            }
        }
    }
    let mut best: Option<(String, f64)> = None;
    let mut ranked = 0;
    let mut n_ranked = 0;
    for (k, (x, y)) in params
        .iter()
        .filter(|(_, (x, _))| x.len() >= MIN_RUNS_FOR_INFLUENCE)
    {
        if let Some(r) = spearman(x, y) {
            ranked += 1;
            n_ranked = x.len();
            if best.as_ref().is_none_or(|(_, b)| r.abs() > b.abs()) {
                best = Some((k.to_string(), r));
            }
        }
    }
    MetricStats {
        name: name.to_string(),
        unit: unit.to_string(),
        runs: ok.len(),
        with_value: n,
        mean,
        mean_ci95,
        std,
        min: finite.first().copied(),
        max: finite.last().copied(),
        percentiles: PERCENTILES
            .iter()
            .map(|&q| Percentile {
                q,
                value: quantile(&sorted, q),
                ci95: quantile_ci(&sorted, q),
            })
            .collect(),
        most_influential: best,
        parameters_ranked: ranked,
        rho_noise95: (n_ranked > 1).then(|| Z95 / ((n_ranked - 1) as f64).sqrt()),
    }
}

/// Reads every run of the campaign in `dir` and aggregates them.
pub fn build(dir: &Path) -> Result<Report, CampaignError> {
    let m = Manifest::read(dir)?;
    let mut summaries = Vec::new();
    let mut draws = Vec::new();
    let mut missing = Vec::new();
    for i in 0..m.runs {
        let rd = run_dir(dir, i);
        let p = rd.join(SUMMARY);
        match std::fs::read_to_string(&p) {
            Ok(t) => {
                let s: Summary = serde_json::from_str(&t).map_err(|e| CampaignError::io(&p, e))?;
                if s.index != i {
                    return Err(CampaignError::Invalid(format!(
                        "{}: says index {}, in the folder of run {i}",
                        p.display(),
                        s.index
                    )));
                }
                summaries.push(s);
                let dp = rd.join(DISPERSED);
                let d = std::fs::read_to_string(&dp)
                    .map_err(|e| CampaignError::io(&dp, e))
                    .and_then(|t| {
                        serde_json::from_str::<Draws>(&t).map_err(|e| CampaignError::io(&dp, e))
                    })?;
                draws.push(Some(d));
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => missing.push(i),
            Err(e) => return Err(CampaignError::io(&p, e)),
        }
    }
    let ok: Vec<(&Summary, Option<&Draws>)> = summaries
        .iter()
        .zip(&draws)
        .filter(|(s, _)| s.status == Status::Ok)
        .map(|(s, d)| (s, d.as_ref()))
        .collect();
    let metrics: Vec<MetricStats> = METRICS
        .iter()
        .map(|(n, u, g)| metric_stats(n, u, *g, &ok))
        .filter(|s| s.with_value > 0)
        .collect();
    // Requirements: failed runs count as failed.
    let mut names: Vec<String> = Vec::new();
    for s in &summaries {
        for v in &s.requirements {
            if !names.contains(&v.name) {
                names.push(v.name.clone());
            }
        }
    }
    let mut pass_rates: Vec<PassRate> = names
        .iter()
        .map(|n| {
            let judged = summaries.len();
            let passed = summaries
                .iter()
                .filter(|s| s.requirements.iter().any(|v| &v.name == n && v.pass))
                .count();
            PassRate {
                name: n.clone(),
                passed,
                judged,
                rate: (judged > 0).then(|| passed as f64 / judged as f64),
                wilson95: wilson(passed, judged),
            }
        })
        .collect();
    let passed = summaries.iter().filter(|s| s.pass).count();
    pass_rates.push(PassRate {
        name: "all".into(),
        passed,
        judged: summaries.len(),
        rate: (!summaries.is_empty()).then(|| passed as f64 / summaries.len() as f64),
        wilson95: wilson(passed, summaries.len()),
    });
    // Worst: failed first, then never detumbled, then the longest detumble.
    let key = |s: &Summary| match (s.status, s.detumble_time_s) {
        (Status::Failed, _) => f64::INFINITY,
        (_, None) => f64::MAX,
        (_, Some(t)) => t,
    };
    let mut order: Vec<usize> = (0..summaries.len()).collect();
    order.sort_by(|a, b| {
        key(&summaries[*b])
            .total_cmp(&key(&summaries[*a]))
            .then(summaries[*a].index.cmp(&summaries[*b].index))
    });
    let worst = order
        .iter()
        .take(WORST)
        .map(|&k| {
            let s = &summaries[k];
            WorstRun {
                index: s.index,
                status: s.status,
                detumble_time_s: s.detumble_time_s,
                error: s.error.clone(),
                dispersed: draws[k]
                    .as_ref()
                    .map(|d| d.values.clone())
                    .unwrap_or_default(),
                faults: draws[k]
                    .as_ref()
                    .map(|d| d.faults.clone())
                    .unwrap_or_default(),
            }
        })
        .collect();
    Ok(Report {
        runs: m.runs,
        completed: ok.len(),
        failed: summaries.len() - ok.len(),
        missing,
        metrics,
        pass_rates,
        worst,
        summaries,
        draws,
    })
}

fn f(x: Option<f64>) -> String {
    x.map_or("not reached".into(), |v| format!("{v:.6}"))
}

fn fi(x: Option<(f64, f64)>) -> String {
    x.map_or("—".into(), |(a, b)| format!("[{a:.6}, {b:.6}]"))
}

impl Report {
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a report serialises");
        s.push('\n');
        s
    }

    /// The report as Markdown (no paths, no times: equal campaigns give equal text).
    pub fn to_markdown(&self, plots: &[String]) -> String {
        let mut s = String::new();
        s.push_str("# Campaign report\n\n");
        s.push_str(&format!(
            "{} runs: {} completed, {} failed, {} missing{}\n\n",
            self.runs,
            self.completed,
            self.failed,
            self.missing.len(),
            if self.missing.is_empty() {
                String::new()
            } else {
                format!(
                    " ({})",
                    self.missing
                        .iter()
                        .map(|i| i.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            }
        ));
        s.push_str(
            "## Requirements\n\n| requirement | passed | rate | Wilson 95 % |\n|---|---|---|---|\n",
        );
        for p in &self.pass_rates {
            s.push_str(&format!(
                "| {} | {}/{} | {} | {} |\n",
                p.name,
                p.passed,
                p.judged,
                p.rate.map_or("—".into(), |r| format!("{r:.4}")),
                fi(p.wilson95)
            ));
        }
        s.push_str("\n## Metrics\n\nPercentiles over the completed runs (a run without the value counts as +∞); intervals 95 %.\n\n");
        for m in &self.metrics {
            s.push_str(&format!(
                "### {} ({})\n\n{} of {} runs have it; mean {} {} (CI {}), std {}, min {}, max {}\n\n| q | value | 95 % CI |\n|---|---|---|\n",
                m.name,
                m.unit,
                m.with_value,
                m.runs,
                f(m.mean),
                m.unit,
                fi(m.mean_ci95),
                f(m.std),
                f(m.min),
                f(m.max)
            ));
            for p in &m.percentiles {
                s.push_str(&format!(
                    "| p{} | {} | {} |\n",
                    (p.q * 100.0).round(),
                    f(p.value),
                    fi(p.ci95)
                ));
            }
            if let Some((k, r)) = &m.most_influential {
                s.push_str(&format!(
                    "\nMost influential dispersed parameter: `{k}` (Spearman ρ = {r:+.3}; the largest |ρ| of {} parameters; one uncorrelated parameter exceeds |ρ| = {} with 5 % probability)\n",
                    m.parameters_ranked,
                    m.rho_noise95.map_or("—".into(), |v| format!("{v:.3}"))
                ));
            }
            s.push('\n');
        }
        s.push_str("## Worst runs (by detumble time)\n\n");
        for w in &self.worst {
            s.push_str(&format!(
                "- run {} ({:?}): detumble {}{}\n",
                w.index,
                w.status,
                w.detumble_time_s
                    .map_or("never".into(), |t| format!("{t:.1} s")),
                w.error
                    .as_ref()
                    .map_or(String::new(), |e| format!(", error: {e}"))
            ));
            for (k, v) in &w.dispersed {
                s.push_str(&format!("  - {k} = {v}\n"));
            }
            for f in &w.faults {
                s.push_str(&format!("  - fault: {f}\n"));
            }
        }
        if !plots.is_empty() {
            s.push_str("\n## Plots\n\n");
            for p in plots {
                s.push_str(&format!("![{p}]({p})\n"));
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_a_hand_value() {
        // 8 of 10: the formula by hand, (9.9207 ∓ 3.1363)/13.8415 = [0.4902, 0.9433].
        let (a, b) = wilson(8, 10).unwrap();
        assert!(
            (a - 0.4902).abs() < 1e-4 && (b - 0.9433).abs() < 1e-4,
            "{a} {b}"
        );
    }

    #[test]
    fn spearman_of_a_monotone_map_is_one() {
        let x = [1.0, 5.0, 2.0, 9.0];
        let y: Vec<f64> = x.iter().map(|v: &f64| v.powi(3)).collect();
        assert_eq!(spearman(&x, &y), Some(1.0));
        assert_eq!(spearman(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]), None);
    }

    #[test]
    fn quantiles_interpolate_and_unreached_is_none() {
        let v = [1.0, 2.0, 3.0, f64::INFINITY];
        assert_eq!(quantile(&v, 0.5), Some(2.5));
        assert_eq!(quantile(&v, 0.99), None);
    }
}
