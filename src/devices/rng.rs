//! Per-device seeded random streams.
//!
//! Every random draw a device makes comes from its own [`DeviceRng`], derived from the one
//! scenario seed, the device's stable name ([`super::DeviceId::name`]) and a stream number
//! ([`Stream`]). Same scenario seed ⇒ bit-identical device output; the draws of one device never
//! depend on how many draws another device made, and fault randomness (intermittent dropouts,
//! bit flips) has its own stream so that injecting a fault does not shift the noise sequence.
//!
//! Generator: Xoshiro256++ (Blackman & Vigna 2018) from `rand_xoshiro`, the reference
//! implementation, seeded through its SplitMix64 expansion. We use only `rand_core` +
//! `rand_xoshiro` (no OS entropy, no `rand`/`rand_distr`): uniform, normal (Marsaglia polar
//! method, Marsaglia & Bray 1964) and Poisson draws are written here so that their exact
//! sequence is ours and cannot change under a dependency update.

use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Which stream of a device a generator draws from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    /// Measurement noise, bias processes, star counts.
    Noise = 1,
    /// Fault randomness: intermittent dropouts, wrong-solution choices.
    Fault = 2,
    /// Bit flips applied to the device's wire frames by the link layer.
    Wire = 3,
}

/// A seeded random stream owned by one device. Allocation-free; `Clone` copies the state.
#[derive(Debug, Clone)]
pub struct DeviceRng {
    gen: Xoshiro256PlusPlus,
    spare_normal: Option<f64>,
}

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// FNV-1a 64-bit hash of a name: stable across Rust versions (unlike `std::hash`).
fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl DeviceRng {
    /// The stream `stream` of the device named `device` in the scenario seeded `scenario_seed`.
    pub fn for_device(scenario_seed: u64, device: &str, stream: Stream) -> Self {
        let key = mix64(fnv1a64(device.as_bytes()) ^ mix64(stream as u64));
        let seed = mix64(scenario_seed.wrapping_add(key));
        Self {
            gen: Xoshiro256PlusPlus::seed_from_u64(seed),
            spare_normal: None,
        }
    }

    /// Raw 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.gen.next_u64()
    }

    /// Uniform on [0, 1) with 53 random bits.
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.gen.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform on (0, 1): never exactly 0 (safe for `ln`).
    #[inline]
    pub fn uniform_open(&mut self) -> f64 {
        ((self.gen.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal N(0, 1), Marsaglia polar method (pairs; the second value is kept).
    #[inline]
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.uniform() - 1.0;
            let v = 2.0 * self.uniform() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * s.ln() / s).sqrt();
                self.spare_normal = Some(v * f);
                return u * f;
            }
        }
    }

    /// Bernoulli draw: `true` with probability `p` (clamped to [0, 1]).
    #[inline]
    pub fn chance(&mut self, p: f64) -> bool {
        if p <= 0.0 {
            false
        } else if p >= 1.0 {
            true
        } else {
            self.uniform() < p
        }
    }

    /// Poisson draw with mean `lambda`. Knuth's product method for `lambda <= 30` (exact);
    /// above that the normal approximation N(λ, λ) rounded and clamped at 0 (relative error of
    /// the variance below 2 % there, ample for a star count).
    pub fn poisson(&mut self, lambda: f64) -> u32 {
        if lambda.is_nan() || lambda <= 0.0 {
            return 0;
        }
        if lambda <= 30.0 {
            let limit = (-lambda).exp();
            let mut k: u32 = 0;
            let mut p = self.uniform_open();
            while p > limit {
                k += 1;
                p *= self.uniform_open();
            }
            k
        } else {
            let x = (lambda + lambda.sqrt() * self.normal()).round();
            if x <= 0.0 {
                0
            } else if x >= f64::from(u32::MAX) {
                u32::MAX
            } else {
                x as u32
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_and_repeat() {
        let mut a = DeviceRng::for_device(7, "gyro1", Stream::Noise);
        let mut b = DeviceRng::for_device(7, "gyro1", Stream::Noise);
        let mut c = DeviceRng::for_device(7, "gyro2", Stream::Noise);
        let mut d = DeviceRng::for_device(7, "gyro1", Stream::Fault);
        let mut e = DeviceRng::for_device(8, "gyro1", Stream::Noise);
        let xa: Vec<u64> = (0..8).map(|_| a.next_u64()).collect();
        let xb: Vec<u64> = (0..8).map(|_| b.next_u64()).collect();
        assert_eq!(xa, xb);
        for other in [&mut c, &mut d, &mut e] {
            let xo: Vec<u64> = (0..8).map(|_| other.next_u64()).collect();
            assert_ne!(xa, xo);
        }
    }

    #[test]
    fn normal_moments() {
        let mut r = DeviceRng::for_device(1, "t", Stream::Noise);
        let n = 400_000;
        let (mut s1, mut s2, mut s4) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let z = r.normal();
            s1 += z;
            s2 += z * z;
            s4 += z * z * z * z;
        }
        let nf = n as f64;
        let mean = s1 / nf;
        let var = s2 / nf - mean * mean;
        // Sampling spread: sd(mean) = 1/sqrt(n) = 0.0016; sd(var) = sqrt(2/n) = 0.0022.
        assert!(mean.abs() < 0.008, "mean {mean}");
        assert!((var - 1.0).abs() < 0.011, "var {var}");
        // Kurtosis 3 (sd ≈ sqrt(96/n) = 0.015).
        assert!((s4 / nf - 3.0).abs() < 0.08, "kurtosis {}", s4 / nf);
    }

    #[test]
    fn poisson_mean_and_variance() {
        let mut r = DeviceRng::for_device(2, "st", Stream::Noise);
        for &lambda in &[0.5, 4.0, 15.0, 60.0] {
            let n = 100_000;
            let (mut s1, mut s2) = (0.0, 0.0);
            for _ in 0..n {
                let k = f64::from(r.poisson(lambda));
                s1 += k;
                s2 += k * k;
            }
            let mean = s1 / n as f64;
            let var = s2 / n as f64 - mean * mean;
            assert!((mean - lambda).abs() < 5.0 * (lambda / n as f64).sqrt() + 0.01);
            assert!(
                (var / lambda - 1.0).abs() < 0.03,
                "lambda {lambda} var {var}"
            );
        }
    }
}
