//! B-dot detumbling law (paper eq. 14: `m = -k_det · dB/dt`, Stickler & Alfriend 1976).
//!
//! The iADCS-100 ICD describes two working configurations, quoted in the paper's section 6:
//! proportional gain and maximum gain. Both are here. `dB/dt` is estimated by a first difference
//! of consecutive magnetometer samples taken in the body frame, which is what flight code without
//! a rate gyro does; the field rotates in the body frame at the body rate, so `dB/dt ≈ -ω × B`.

/// Which of the two configurations of the unit's B-dot controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BdotMode {
    /// `m_i = -k_i · dB_i/dt`, clipped at the torquer limit.
    Proportional,
    /// `m_i = -m_max_i · sign(dB_i/dt)` (bang-bang at full dipole).
    MaximumGain,
}

/// B-dot controller state: the previous field sample and its time.
#[derive(Clone, Debug)]
pub struct Bdot {
    mode: BdotMode,
    /// Per-axis gain, A·m²·s/T.
    k_det_am2_s_per_t: [f64; 3],
    /// Per-axis dipole limit, A·m² (PicSat: 0.2, 0.2, 0.1 — paper Tables 3-4).
    m_max_am2: [f64; 3],
    last: Option<([f64; 3], f64)>,
}

impl Bdot {
    pub fn new(mode: BdotMode, k_det_am2_s_per_t: [f64; 3], m_max_am2: [f64; 3]) -> Self {
        Self {
            mode,
            k_det_am2_s_per_t,
            m_max_am2,
            last: None,
        }
    }

    /// The per-axis gain, A·m²·s/T (the unit's `SetBdotGain`).
    pub fn set_gain(&mut self, k_det_am2_s_per_t: [f64; 3]) {
        self.k_det_am2_s_per_t = k_det_am2_s_per_t;
    }

    pub fn gain(&self) -> [f64; 3] {
        self.k_det_am2_s_per_t
    }

    /// Forget the previous sample (e.g. after a mode change or a magnetometer dropout).
    pub fn reset(&mut self) {
        self.last = None;
    }

    /// Feed one magnetometer sample (in S, the structural body frame the torquer axes are given
    /// in, T) taken at `t_s`; returns the commanded dipole (A·m², S). The gains are per S axis:
    /// the paper writes eq. 14 in its principal frame A, so a gain diagonal in A must be
    /// permuted onto S first (for PicSat A is a permutation of S). The first sample, a non-increasing time or a non-finite input yields a
    /// zero command: there is no derivative to act on.
    pub fn update(&mut self, b_s_t: [f64; 3], t_s: f64) -> [f64; 3] {
        let finite = b_s_t.iter().all(|v| v.is_finite()) && t_s.is_finite();
        if !finite {
            self.last = None;
            return [0.0; 3];
        }
        let cmd = match self.last {
            Some((b_prev, t_prev)) if t_s > t_prev => {
                let dt = t_s - t_prev;
                let mut m = [0.0; 3];
                for i in 0..3 {
                    let b_dot = (b_s_t[i] - b_prev[i]) / dt; // eq. 14, first difference
                    m[i] = match self.mode {
                        BdotMode::Proportional => {
                            clamp(-self.k_det_am2_s_per_t[i] * b_dot, self.m_max_am2[i])
                        }
                        BdotMode::MaximumGain => {
                            if b_dot > 0.0 {
                                -self.m_max_am2[i]
                            } else if b_dot < 0.0 {
                                self.m_max_am2[i]
                            } else {
                                0.0
                            }
                        }
                    };
                }
                m
            }
            _ => [0.0; 3],
        };
        self.last = Some((b_s_t, t_s));
        cmd
    }
}

fn clamp(v: f64, limit: f64) -> f64 {
    if v > limit {
        limit
    } else if v < -limit {
        -limit
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    #[test]
    fn first_sample_commands_nothing() {
        let mut c = Bdot::new(BdotMode::Proportional, [1e4; 3], [0.2, 0.2, 0.1]);
        assert_eq!(c.update([2e-5, 0.0, 3e-5], 0.0), [0.0; 3]);
    }

    #[test]
    fn proportional_opposes_field_change_and_clips() {
        let mut c = Bdot::new(BdotMode::Proportional, [1e3, 1e3, 1e6], [0.2, 0.2, 0.1]);
        c.update([0.0, 0.0, 0.0], 0.0);
        // dB/dt = (1e-6, -2e-6, 1e-6) T/s
        let m = c.update([1e-7, -2e-7, 1e-7], 0.1);
        assert!((m[0] - (-1e-3)).abs() < 1e-15);
        assert!((m[1] - 2e-3).abs() < 1e-15);
        assert_eq!(m[2], -0.1, "z clipped at the MTQ200.10S limit");
    }

    #[test]
    fn maximum_gain_is_bang_bang() {
        let mut c = Bdot::new(BdotMode::MaximumGain, [0.0; 3], [0.2, 0.2, 0.1]);
        c.update([1e-5, 1e-5, 1e-5], 1.0);
        let m = c.update([2e-5, 0.0, 1e-5], 2.0);
        assert_eq!(m, [-0.2, 0.2, 0.0]);
    }

    #[test]
    fn bad_samples_reset_instead_of_propagating_nan() {
        let mut c = Bdot::new(BdotMode::Proportional, [1e4; 3], [0.2; 3]);
        c.update([1e-5; 3], 0.0);
        assert_eq!(c.update([f64::NAN, 0.0, 0.0], 0.1), [0.0; 3]);
        assert_eq!(
            c.update([1e-5; 3], 0.2),
            [0.0; 3],
            "restarts after the bad sample"
        );
        assert_eq!(
            c.update([1e-5; 3], 0.2),
            [0.0; 3],
            "no derivative at equal times"
        );
    }

    /// Torque from the commanded dipole removes rotational energy: for a field fixed in inertial
    /// space the body sees dB/dt = -ω × B, and T·ω = (m × B)·ω < 0 for m = -k dB/dt.
    #[test]
    fn commanded_torque_dissipates_energy() {
        let omega = [0.02, -0.015, 0.01];
        let b0 = [2.1e-5, -0.7e-5, 3.3e-5];
        let dt = 0.1;
        let db = cross(omega, b0);
        let b1 = [b0[0] - db[0] * dt, b0[1] - db[1] * dt, b0[2] - db[2] * dt];
        let mut c = Bdot::new(BdotMode::Proportional, [2e4; 3], [0.2, 0.2, 0.1]);
        c.update(b0, 0.0);
        let m = c.update(b1, dt);
        let t = cross(m, b1);
        let power = t[0] * omega[0] + t[1] * omega[1] + t[2] * omega[2];
        assert!(power < 0.0, "B-dot must remove kinetic energy, got {power}");
    }
}
