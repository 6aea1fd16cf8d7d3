//! Step lateness histogram: log-linear buckets over nanoseconds, fixed size, no allocation
//! after construction (the step thread records into it every step).
//!
//! Layout (as HdrHistogram's, Tene 2012): values below `2^SUB_BITS` ns have one bucket per
//! nanosecond; above, each power-of-two range `[2^k, 2^(k+1))` is split into `2^(SUB_BITS-1)`
//! equal sub-buckets, so a bucket's width is at most `2^-(SUB_BITS-1)` of its lower bound.
//! With `SUB_BITS = 7` the relative quantisation error of any percentile is ≤ 1/64 (1.6 %).
//! Values at or above `2^MAX_EXP` ns (≈ 18 min) go to an overflow count; `max` stays exact.

/// log2 of the number of linear one-nanosecond buckets at the bottom of the range.
const SUB_BITS: u32 = 7;
/// Sub-buckets per power of two above the linear range.
const SUB_COUNT: usize = 1 << (SUB_BITS - 1);
/// Values at or above `2^MAX_EXP` ns overflow.
const MAX_EXP: u32 = 40;
/// Linear buckets `[0, 2^SUB_BITS)` + `SUB_COUNT` per octave from `2^SUB_BITS` to `2^MAX_EXP`.
const BUCKETS: usize = (1 << SUB_BITS) + (MAX_EXP - SUB_BITS) as usize * SUB_COUNT;

/// A histogram of non-negative durations in nanoseconds.
#[derive(Clone)]
pub struct LatenessHistogram {
    counts: Box<[u64; BUCKETS]>,
    overflow: u64,
    total: u64,
    max_ns: u64,
    sum_ns: u128,
}

impl Default for LatenessHistogram {
    fn default() -> Self {
        Self::new()
    }
}

impl std::fmt::Debug for LatenessHistogram {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LatenessHistogram")
            .field("count", &self.total)
            .field("max_ns", &self.max_ns)
            .finish_non_exhaustive()
    }
}

/// Index of the bucket that holds `v` (v < 2^MAX_EXP).
fn bucket_of(v: u64) -> usize {
    if v < (1 << SUB_BITS) {
        return v as usize;
    }
    let exp = 63 - v.leading_zeros(); // 2^exp <= v < 2^(exp+1), exp >= SUB_BITS
    let shift = exp - (SUB_BITS - 1); // sub-bucket width 2^shift
    let sub = ((v >> shift) as usize) - SUB_COUNT; // 0..SUB_COUNT
    (1 << SUB_BITS) + (exp - SUB_BITS) as usize * SUB_COUNT + sub
}

/// The largest value that falls in bucket `i` (its inclusive upper bound).
fn bucket_upper(i: usize) -> u64 {
    if i < (1 << SUB_BITS) {
        return i as u64;
    }
    let j = i - (1 << SUB_BITS);
    let exp = SUB_BITS + (j / SUB_COUNT) as u32;
    let sub = (j % SUB_COUNT) as u64;
    let shift = exp - (SUB_BITS - 1);
    ((SUB_COUNT as u64 + sub + 1) << shift) - 1
}

impl LatenessHistogram {
    /// An empty histogram (the one allocation: its bucket array).
    pub fn new() -> Self {
        LatenessHistogram {
            counts: Box::new([0; BUCKETS]),
            overflow: 0,
            total: 0,
            max_ns: 0,
            sum_ns: 0,
        }
    }

    /// Records one duration. Never allocates.
    pub fn record(&mut self, ns: u64) {
        if ns >= (1u64 << MAX_EXP) {
            self.overflow += 1;
        } else {
            self.counts[bucket_of(ns)] += 1;
        }
        self.total += 1;
        self.max_ns = self.max_ns.max(ns);
        self.sum_ns += u128::from(ns);
    }

    /// Number of recorded values.
    pub fn count(&self) -> u64 {
        self.total
    }

    /// The largest recorded value (exact), 0 when empty.
    pub fn max_ns(&self) -> u64 {
        self.max_ns
    }

    /// Mean of the recorded values, `None` when empty.
    pub fn mean_ns(&self) -> Option<f64> {
        (self.total > 0).then(|| self.sum_ns as f64 / self.total as f64)
    }

    /// The `q`-quantile (`0 ≤ q ≤ 1`): the upper bound of the bucket holding the value of rank
    /// ⌈q·n⌉, capped at the exact maximum; `None` when empty or when `q` is not in [0, 1].
    pub fn quantile_ns(&self, q: f64) -> Option<u64> {
        if self.total == 0 || !(0.0..=1.0).contains(&q) {
            return None;
        }
        let rank = ((q * self.total as f64).ceil() as u64).clamp(1, self.total);
        let mut seen = 0u64;
        for (i, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen >= rank {
                return Some(bucket_upper(i).min(self.max_ns));
            }
        }
        Some(self.max_ns) // in the overflow count
    }

    /// The non-empty buckets as `(lowest ns, highest ns, count)`, in order; values beyond the
    /// last bucket come last as `(2^40 ns, u64::MAX, count)`.
    pub fn buckets(&self) -> Vec<(u64, u64, u64)> {
        let mut v: Vec<(u64, u64, u64)> = self
            .counts
            .iter()
            .enumerate()
            .filter(|(_, &c)| c > 0)
            .map(|(i, &c)| {
                let lo = if i == 0 { 0 } else { bucket_upper(i - 1) + 1 };
                (lo, bucket_upper(i), c)
            })
            .collect();
        if self.overflow > 0 {
            v.push((1 << MAX_EXP, u64::MAX, self.overflow));
        }
        v
    }

    /// Adds every value of `other` into `self`.
    pub fn merge(&mut self, other: &LatenessHistogram) {
        for (a, b) in self.counts.iter_mut().zip(other.counts.iter()) {
            *a += *b;
        }
        self.overflow += other.overflow;
        self.total += other.total;
        self.max_ns = self.max_ns.max(other.max_ns);
        self.sum_ns += other.sum_ns;
    }

    /// Empties the histogram without freeing it.
    pub fn reset(&mut self) {
        self.counts.fill(0);
        self.overflow = 0;
        self.total = 0;
        self.max_ns = 0;
        self.sum_ns = 0;
    }

    /// p50, p99, p99.9 and max, the summary the daemon prints.
    pub fn summary(&self) -> Option<LatenessSummary> {
        Some(LatenessSummary {
            count: self.total,
            p50_ns: self.quantile_ns(0.5)?,
            p99_ns: self.quantile_ns(0.99)?,
            p999_ns: self.quantile_ns(0.999)?,
            max_ns: self.max_ns,
        })
    }
}

/// Percentiles of a [`LatenessHistogram`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LatenessSummary {
    pub count: u64,
    pub p50_ns: u64,
    pub p99_ns: u64,
    pub p999_ns: u64,
    pub max_ns: u64,
}

impl std::fmt::Display for LatenessSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let us = |ns: u64| ns as f64 * 1e-3;
        write!(
            f,
            "p50 {:.1} µs, p99 {:.1} µs, p99.9 {:.1} µs, max {:.1} µs ({} samples)",
            us(self.p50_ns),
            us(self.p99_ns),
            us(self.p999_ns),
            us(self.max_ns),
            self.count
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact q-quantile of a sorted slice with the same rank rule.
    fn exact(sorted: &[u64], q: f64) -> u64 {
        let n = sorted.len() as u64;
        let rank = ((q * n as f64).ceil() as u64).clamp(1, n);
        sorted[(rank - 1) as usize]
    }

    #[test]
    fn buckets_tile_the_range() {
        // Every value maps to a bucket whose upper bound is >= it and whose predecessor's
        // upper bound is < it: the buckets are contiguous and ordered.
        let mut prev_upper: Option<u64> = None;
        for i in 0..BUCKETS {
            let up = bucket_upper(i);
            if let Some(p) = prev_upper {
                assert!(up > p, "bucket {i} upper {up} not above {p}");
                assert_eq!(bucket_of(p + 1), i, "first value of bucket {i}");
            }
            assert_eq!(bucket_of(up), i, "last value of bucket {i}");
            prev_upper = Some(up);
        }
        assert_eq!(prev_upper, Some((1u64 << MAX_EXP) - 1));
    }

    #[test]
    fn quantiles_within_relative_bound_of_exact() {
        // A deterministic spread over 9 decades (xorshift), compared with the sorted values.
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut values = Vec::new();
        let mut h = LatenessHistogram::new();
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = (x % (1 << 30)) >> (x % 29);
            values.push(v);
            h.record(v);
        }
        values.sort_unstable();
        for q in [0.0, 0.1, 0.5, 0.9, 0.99, 0.999, 1.0] {
            let want = exact(&values, q);
            let got = h.quantile_ns(q).expect("non-empty");
            assert!(got >= want, "q {q}: {got} below exact {want}");
            assert!(
                (got - want) as f64 <= want as f64 / SUB_COUNT as f64,
                "q {q}: {got} vs exact {want} beyond 1/{SUB_COUNT}"
            );
        }
        assert_eq!(h.max_ns(), *values.last().unwrap());
        assert_eq!(h.count(), values.len() as u64);
    }

    #[test]
    fn empty_overflow_merge_reset() {
        let mut h = LatenessHistogram::new();
        assert_eq!(h.quantile_ns(0.5), None);
        assert_eq!(h.summary(), None);
        assert_eq!(h.mean_ns(), None);
        h.record(u64::MAX);
        h.record(5);
        assert_eq!(h.quantile_ns(0.5), Some(5));
        assert_eq!(h.quantile_ns(1.0), Some(u64::MAX));
        assert_eq!(h.quantile_ns(f64::NAN), None);
        assert_eq!(h.quantile_ns(1.5), None);
        let mut g = LatenessHistogram::new();
        g.record(1000);
        g.merge(&h);
        assert_eq!(g.count(), 3);
        assert_eq!(g.max_ns(), u64::MAX);
        g.reset();
        assert_eq!(g.count(), 0);
        assert_eq!(g.quantile_ns(0.5), None);
    }
}
