//! Open-loop and detumbling stretches, and the paper's 100 s subsets (§5.1).
//!
//! A stretch is a run of consecutive valid gyro samples, without a time gap (a step above
//! [`StretchOptions::gap_factor`] times the median sample step), with the torquers off and the
//! wheels stopped (open loop, eq. 8), or with the torquers on (detumbling, eq. 14), of at least
//! [`StretchOptions::min_samples`] samples. A mode column, when given, decides instead.
//!
//! Subsets (§5.1, "divided into subsets of 100 s. When necessary to complete the last subset,
//! data from the previous one was used"): each stretch is cut into subsets of `subset_s`; a
//! short last one is replaced by the last `subset_s` of the stretch (overlapping the one before).
//! The paper's rule: odd subsets (1st, 3rd, …, counted over all stretches) identify, even ones
//! validate; the same alternation over whole stretches for steps 3-4.

use super::telemetry::Telemetry;

/// A half-open index range `[start, end)` into the telemetry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn len(&self) -> usize {
        self.end - self.start
    }

    pub fn is_empty(&self) -> bool {
        self.end <= self.start
    }
}

/// Which subsets identify (the others validate).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Default)]
pub enum SplitRule {
    /// The paper's: 1st, 3rd, 5th, … identify.
    #[default]
    Odd,
    /// 2nd, 4th, … identify.
    Even,
}

impl SplitRule {
    /// Whether the `k`-th (0-based) subset identifies.
    pub fn identifies(self, k: usize) -> bool {
        match self {
            SplitRule::Odd => k.is_multiple_of(2),
            SplitRule::Even => !k.is_multiple_of(2),
        }
    }
}

/// Stretch detection settings.
#[derive(Debug, Clone, PartialEq)]
pub struct StretchOptions {
    /// Fewest samples in a stretch (the paper: 10).
    pub min_samples: usize,
    /// A step longer than this times the median step is a gap.
    pub gap_factor: f64,
    /// |dipole| at or below this is a torquer off, A·m².
    pub mtq_off_am2: f64,
    /// |speed| at or below this is a wheel stopped, rad/s.
    pub wheel_stopped_radps: f64,
    /// With a mode column: the values that mean open loop …
    pub open_loop_modes: Vec<String>,
    /// … and detumbling.
    pub detumble_modes: Vec<String>,
}

impl Default for StretchOptions {
    fn default() -> Self {
        StretchOptions {
            min_samples: 10,
            gap_factor: 1.5,
            mtq_off_am2: 1e-9,
            wheel_stopped_radps: 0.2,
            open_loop_modes: vec!["idle".into(), "open_loop".into()],
            detumble_modes: vec!["detumbling".into(), "bdot".into()],
        }
    }
}

/// The median step between consecutive samples, s (`None` with fewer than 2 samples).
pub fn median_step_s(t: &[f64]) -> Option<f64> {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    if d.is_empty() {
        return None;
    }
    d.sort_by(f64::total_cmp);
    Some(d[d.len() / 2])
}

/// What a sample is, for the stretch search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    OpenLoop,
    Detumble,
    Other,
}

fn kind(tm: &Telemetry, k: usize, o: &StretchOptions) -> Kind {
    if !tm.gyro_valid[k] {
        return Kind::Other;
    }
    if let Some(m) = &tm.mode {
        let v = m[k].as_str();
        if o.open_loop_modes.iter().any(|x| x == v) {
            return Kind::OpenLoop;
        }
        if o.detumble_modes.iter().any(|x| x == v) {
            return Kind::Detumble;
        }
        return Kind::Other;
    }
    let mtq_on = tm
        .mtq_am2
        .as_ref()
        .is_some_and(|m| m[k].iter().any(|d| d.abs() > o.mtq_off_am2 || d.is_nan()));
    let wheels_on = tm.wheel_radps.as_ref().is_some_and(|w| {
        w[k].iter()
            .any(|s| s.abs() > o.wheel_stopped_radps || s.is_nan())
    });
    match (mtq_on, wheels_on) {
        (false, false) => Kind::OpenLoop,
        (true, false) => Kind::Detumble,
        _ => Kind::Other,
    }
}

/// Stretches of one kind.
fn stretches(tm: &Telemetry, o: &StretchOptions, want: Kind) -> Vec<Span> {
    let Some(dt) = median_step_s(&tm.t_s) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    let close = |out: &mut Vec<Span>, s: usize, e: usize| {
        if e - s >= o.min_samples {
            out.push(Span { start: s, end: e });
        }
    };
    for k in 0..tm.len() {
        let gap = k > 0 && tm.t_s[k] - tm.t_s[k - 1] > o.gap_factor * dt;
        let ok = kind(tm, k, o) == want;
        match (start, ok) {
            (Some(s), true) if gap => {
                close(&mut out, s, k);
                start = Some(k);
            }
            (Some(_), true) => {}
            (Some(s), false) => {
                close(&mut out, s, k);
                start = None;
            }
            (None, true) => start = Some(k),
            (None, false) => {}
        }
    }
    if let Some(s) = start {
        close(&mut out, s, tm.len());
    }
    out
}

/// Open-loop stretches (torquers off, wheels stopped; eq. 8).
pub fn open_loop_stretches(tm: &Telemetry, o: &StretchOptions) -> Vec<Span> {
    stretches(tm, o, Kind::OpenLoop)
}

/// Detumbling stretches (torquers on, wheels stopped; eq. 14).
pub fn detumble_stretches(tm: &Telemetry, o: &StretchOptions) -> Vec<Span> {
    stretches(tm, o, Kind::Detumble)
}

/// The subsets of `subset_samples` samples of each stretch (§5.1, see the module docs); a
/// stretch shorter than one subset is one subset.
pub fn subsets(stretches: &[Span], subset_samples: usize) -> Vec<Span> {
    let m = subset_samples.max(2);
    let mut out = Vec::new();
    for s in stretches {
        if s.len() <= m {
            out.push(*s);
            continue;
        }
        let mut a = s.start;
        while a + m <= s.end {
            out.push(Span {
                start: a,
                end: a + m,
            });
            a += m;
        }
        if a < s.end {
            // The paper's padding: the last subset borrows from the one before.
            out.push(Span {
                start: s.end - m,
                end: s.end,
            });
        }
    }
    out
}

/// Items with their indices.
pub type Indexed<T> = Vec<(usize, T)>;

/// Splits `items` by `rule` into (identification, validation), keeping their indices.
pub fn split<T: Copy>(items: &[T], rule: SplitRule) -> (Indexed<T>, Indexed<T>) {
    let (mut id, mut val) = (Vec::new(), Vec::new());
    for (k, x) in items.iter().enumerate() {
        if rule.identifies(k) {
            id.push((k, *x));
        } else {
            val.push((k, *x));
        }
    }
    (id, val)
}

/// Each span of `items` cut into its maximal runs of samples `keep` accepts, of at least `min`
/// samples, each with its span's index; and the number of samples left out.
pub fn cut_where(
    items: &Indexed<Span>,
    keep: impl Fn(usize) -> bool,
    min: usize,
) -> (Indexed<Span>, usize) {
    let mut out = Vec::new();
    let mut dropped = 0;
    for (i, s) in items {
        let mut k = s.start;
        while k < s.end {
            if !keep(k) {
                dropped += 1;
                k += 1;
                continue;
            }
            let start = k;
            while k < s.end && keep(k) {
                k += 1;
            }
            if k - start >= min.max(1) {
                out.push((*i, Span { start, end: k }));
            } else {
                dropped += k - start;
            }
        }
    }
    (out, dropped)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cut_where_keeps_the_runs_of_accepted_samples_with_their_stretch() {
        let items = vec![
            (0, Span { start: 0, end: 10 }),
            (1, Span { start: 20, end: 30 }),
        ];
        // Drop samples 3 and 4, 21 and 25; runs shorter than 3 go too.
        let keep = |k: usize| ![3, 4, 21, 25].contains(&k);
        let (cut, dropped) = cut_where(&items, keep, 3);
        assert_eq!(
            cut,
            vec![
                (0, Span { start: 0, end: 3 }),
                (0, Span { start: 5, end: 10 }),
                (1, Span { start: 22, end: 25 }),
                (1, Span { start: 26, end: 30 }),
            ]
        );
        // 3, 4, 21, 25, and the run 20..21.
        assert_eq!(dropped, 5);
    }

    #[test]
    fn the_papers_stretches_give_63_subsets() {
        // §5.1: 290, 680, 570, 300, 770, 600, 690, 750, 720 and 620 s at 1 Hz, 63 subsets.
        let mut start = 0;
        let mut st = Vec::new();
        for len in [290, 680, 570, 300, 770, 600, 690, 750, 720, 620] {
            st.push(Span {
                start,
                end: start + len,
            });
            start += len + 50;
        }
        let sub = subsets(&st, 100);
        assert_eq!(sub.len(), 63);
        assert!(sub.iter().all(|s| s.len() == 100));
        // 290 s: 0-100, 100-200, 190-290.
        assert_eq!(
            sub[2],
            Span {
                start: 190,
                end: 290
            }
        );
        let (id, val) = split(&sub, SplitRule::Odd);
        assert_eq!((id.len(), val.len()), (32, 31));
    }
}
