//! The accelerate–cruise–decelerate engine shared by the trapezoidal, modified
//! trapezoidal and S-curve laws.
//!
//! A rest-to-rest motion over L is an *acceleration half* from rest to the peak speed
//! v_p, an optional cruise at v_p, and a *deceleration half* that is the time mirror of
//! an acceleration half built with the deceleration limit. Each half has three phases:
//! a ramp of the acceleration from 0 up to its peak A (duration t_r), a hold at A
//! (duration t_h) and the mirrored ramp back to 0 (duration t_r):
//!
//! - `Step`: no ramp (t_r = 0), the acceleration jumps (trapezoidal law);
//! - `Linear`: a(τ) = A τ / t_r (constant jerk A/t_r, the 7-phase S-curve);
//! - `Sine`: a(τ) = A sin(π τ / (2 t_r)) (quarter sine, the modified trapezoidal law;
//!   peak jerk A π / (2 t_r) at the start of the ramp).
//!
//! A ramp up of duration t_r to the peak A gains the speed κ A t_r (κ = 1/2 for the
//! linear ramp, κ = 2/π for the sine ramp, since ∫₀^{t_r} sin(πτ/(2t_r)) dτ = 2t_r/π)
//! and has the peak jerk μ A / t_r (μ = 1 linear, μ = π/2 sine). So a half reaching v_p
//! lasts t_acc = 2 t_r + t_h with v_p = A (2κ t_r + t_h). The acceleration is symmetric
//! about the middle of the half, so the speed is point-symmetric about (t_acc/2, v_p/2)
//! and the distance covered is exactly D = v_p t_acc / 2.
//!
//! With a jerk limit j the ramp lasts t_r = μ A / j. The peak A = a_max is reached iff
//! v_p ≥ v* = 2κμ a_max²/j; then t_h = v_p/a_max − 2κ t_r and
//! D = v_p²/(2 a_max) + (1−κ) μ a_max v_p / j. Otherwise t_h = 0,
//! A = √(v_p j / (2κμ)) and D = c v_p^{3/2} with c = √(μ / (2κ j)).
//!
//! The time-optimal law reaches the highest peak speed v_p ≤ v_max whose two halves
//! fit: D_acc(v_p) + D_dec(v_p) ≤ L. When D_acc(v_max) + D_dec(v_max) ≤ L the rest is
//! a cruise at v_max; otherwise v_p solves D_acc(v_p) + D_dec(v_p) = L in closed form
//! (both peaks missed: v_p = (L / 2c)^{2/3}; both reached: the quadratic
//! v_p² (1/a + 1/d)/2 + v_p (1−κ) μ (a + d)/j − L = 0), or, when exactly one of two
//! different limits a ≠ d is reached, by Newton's method on that convex, increasing
//! function started from the right end of its bracket (monotone convergence).

use super::traits::{ProfilePeaks, ProfileSample};
use std::f64::consts::PI;

/// How the acceleration ramps between 0 and its peak.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Ramp {
    /// No ramp: the acceleration jumps (trapezoidal law, infinite jerk).
    Step,
    /// Linear ramp with the jerk `j`, m/s³ (S-curve).
    Linear {
        /// Jerk limit, m/s³.
        j: f64,
    },
    /// Quarter-sine ramp whose peak jerk is `j`, m/s³ (modified trapezoidal with j_max).
    Sine {
        /// Jerk limit, m/s³.
        j: f64,
    },
    /// Quarter-sine ramps each lasting `fraction` of the half (classic law: 1/4).
    SineFraction {
        /// Ramp duration as a fraction of the acceleration half, in (0, 1/2].
        fraction: f64,
    },
}

impl Ramp {
    /// (κ, μ): speed gained by a ramp = κ A t_r; peak jerk = μ A / t_r.
    fn kappa_mu(self) -> (f64, f64) {
        match self {
            Ramp::Step => (0.0, 0.0),
            Ramp::Linear { .. } => (0.5, 1.0),
            Ramp::Sine { .. } | Ramp::SineFraction { .. } => (2.0 / PI, PI / 2.0),
        }
    }

    fn is_sine(self) -> bool {
        matches!(self, Ramp::Sine { .. } | Ramp::SineFraction { .. })
    }
}

/// One acceleration half: ramp up, hold, ramp down, from rest to v_p.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Half {
    sine: bool,
    step: bool,
    /// Peak acceleration A, m/s².
    peak_a: f64,
    /// Ramp duration, s.
    t_r: f64,
    /// Hold duration, s.
    t_h: f64,
    /// Peak speed, m/s.
    vp: f64,
    /// Duration 2 t_r + t_h, s.
    dur: f64,
    /// Distance v_p dur / 2, m.
    dist: f64,
    /// Distance at the end of the ramp up, m.
    s_r: f64,
    /// Speed at the end of the ramp up, m/s.
    v_r: f64,
}

/// x − sin x without cancellation for small x.
pub(crate) fn x_minus_sin(x: f64) -> f64 {
    if x.abs() < 0.25 {
        let x2 = x * x;
        x * x2
            * (1.0 / 6.0
                - x2 * (1.0 / 120.0
                    - x2 * (1.0 / 5040.0 - x2 * (1.0 / 362_880.0 - x2 / 39_916_800.0))))
    } else {
        x - x.sin()
    }
}

impl Half {
    /// The half from rest to `vp` (m/s) with acceleration limit `a` (m/s²).
    pub(crate) fn new(ramp: Ramp, a: f64, vp: f64) -> Half {
        if vp.is_nan() || vp <= 0.0 {
            return Half::default();
        }
        let (kappa, mu) = ramp.kappa_mu();
        let (peak_a, t_r, t_h) = match ramp {
            Ramp::Step => (a, 0.0, vp / a),
            Ramp::Linear { j } | Ramp::Sine { j } => {
                let v_star = 2.0 * kappa * mu * a * a / j;
                if vp >= v_star {
                    let t_r = mu * a / j;
                    (a, t_r, (vp / a - 2.0 * kappa * t_r).max(0.0))
                } else {
                    let peak = (vp * j / (2.0 * kappa * mu)).sqrt().min(a);
                    (peak, mu * peak / j, 0.0)
                }
            }
            Ramp::SineFraction { fraction } => {
                let t_acc = vp / (a * (2.0 * kappa * fraction + 1.0 - 2.0 * fraction));
                (a, fraction * t_acc, (1.0 - 2.0 * fraction) * t_acc)
            }
        };
        let dur = 2.0 * t_r + t_h;
        let mut half = Half {
            sine: ramp.is_sine(),
            step: ramp == Ramp::Step,
            peak_a,
            t_r,
            t_h,
            vp,
            dur,
            dist: 0.5 * vp * dur,
            s_r: 0.0,
            v_r: 0.0,
        };
        let end = half.ramp(t_r);
        half.s_r = end[0];
        half.v_r = end[1];
        half
    }

    /// Distance (m) and its derivative with respect to v_p (s) of the half reaching
    /// `vp` with a jerk-limited ramp, in closed form (for the Newton solve).
    fn dist_slope(ramp: Ramp, a: f64, vp: f64) -> (f64, f64) {
        let (kappa, mu) = ramp.kappa_mu();
        let j = match ramp {
            Ramp::Linear { j } | Ramp::Sine { j } => j,
            _ => f64::INFINITY,
        };
        if vp >= 2.0 * kappa * mu * a * a / j {
            let k = (1.0 - kappa) * mu * a / j;
            (0.5 * vp * vp / a + k * vp, vp / a + k)
        } else {
            let c = (mu / (2.0 * kappa * j)).sqrt();
            let d = c * vp * vp.sqrt();
            (d, 1.5 * c * vp.sqrt())
        }
    }

    /// [s, v, a, j] of the ramp up from rest at `x` ∈ [0, t_r] (clamped).
    fn ramp(&self, x: f64) -> [f64; 4] {
        if self.step || self.t_r.is_nan() || self.t_r <= 0.0 {
            return [0.0; 4];
        }
        let x = x.clamp(0.0, self.t_r);
        let a = self.peak_a;
        if self.sine {
            let w = PI / (2.0 * self.t_r);
            let th = w * x;
            let half_sin = (0.5 * th).sin();
            [
                a / (w * w) * x_minus_sin(th),
                2.0 * a * half_sin * half_sin / w,
                a * th.sin(),
                a * w * th.cos(),
            ]
        } else {
            let j = a / self.t_r;
            [j * x * x * x / 6.0, 0.5 * j * x * x, j * x, j]
        }
    }

    /// [s, v, a, j] in `phase` (0 ramp up, 1 hold, 2 ramp down) at `tau` ∈ [0, dur].
    fn eval(&self, phase: u8, tau: f64) -> [f64; 4] {
        match phase {
            0 => self.ramp(tau),
            1 => {
                let dt = (tau - self.t_r).clamp(0.0, self.t_h);
                let a = self.peak_a;
                [
                    self.s_r + self.v_r * dt + 0.5 * a * dt * dt,
                    (self.v_r + a * dt).min(self.vp),
                    a,
                    0.0,
                ]
            }
            _ => {
                let sigma = (self.dur - tau).clamp(0.0, self.t_r);
                let r = self.ramp(sigma);
                [
                    self.dist - self.vp * sigma + r[0],
                    self.vp - r[1],
                    r[2],
                    -r[3],
                ]
            }
        }
    }

    /// Largest |jerk| of the half, m/s³.
    fn peak_jerk(&self) -> f64 {
        if self.vp.is_nan() || self.vp <= 0.0 {
            0.0
        } else if self.step {
            f64::INFINITY
        } else if self.sine {
            self.peak_a * PI / (2.0 * self.t_r)
        } else {
            self.peak_a / self.t_r
        }
    }
}

/// An accelerate–cruise–decelerate profile stored as up to 7 phases.
#[derive(Clone, Debug)]
pub(crate) struct Acd {
    length: f64,
    acc: Half,
    dec: Half,
    /// Cruise duration, s.
    t_c: f64,
    duration: f64,
    /// Start times (s) of the non-empty phases, increasing.
    starts: [f64; 7],
    /// Phase ids of the non-empty phases: 0–2 acceleration half, 3 cruise, 4–6 the
    /// deceleration half in time order.
    ids: [u8; 7],
    n: usize,
    switches: [f64; 8],
    n_switches: usize,
}

impl Acd {
    /// The time-optimal law over `length` (m, finite, ≥ 0) for the limits
    /// `v_max` (m/s), `a_max`, `d_max` (m/s²) and the ramp, all validated by the caller.
    pub(crate) fn new(length: f64, v_max: f64, ramp: Ramp, a_max: f64, d_max: f64) -> Acd {
        let mut acd = Acd {
            length,
            acc: Half::default(),
            dec: Half::default(),
            t_c: 0.0,
            duration: 0.0,
            starts: [0.0; 7],
            ids: [0; 7],
            n: 0,
            switches: [0.0; 8],
            n_switches: 1,
        };
        if length <= 0.0 {
            return acd;
        }
        let acc = Half::new(ramp, a_max, v_max);
        let dec = Half::new(ramp, d_max, v_max);
        let (acc, dec, t_c) = if acc.dist + dec.dist <= length {
            (acc, dec, (length - acc.dist - dec.dist) / v_max)
        } else {
            let vp = peak_speed(length, ramp, a_max, d_max).min(v_max);
            (Half::new(ramp, a_max, vp), Half::new(ramp, d_max, vp), 0.0)
        };
        let duration = acc.dur + t_c + dec.dur;
        let mut starts = [
            0.0,
            acc.t_r,
            acc.t_r + acc.t_h,
            acc.dur,
            duration - dec.dur,
            duration - dec.t_r - dec.t_h,
            duration - dec.t_r,
        ];
        let lengths = [acc.t_r, acc.t_h, acc.t_r, t_c, dec.t_r, dec.t_h, dec.t_r];
        for i in 1..7 {
            starts[i] = starts[i].max(starts[i - 1]).min(duration);
        }
        for (i, (&start, &len)) in starts.iter().zip(lengths.iter()).enumerate() {
            if len > 0.0 {
                acd.starts[acd.n] = start;
                acd.ids[acd.n] = i as u8;
                acd.n += 1;
                if start > acd.switches[acd.n_switches - 1] {
                    acd.switches[acd.n_switches] = start;
                    acd.n_switches += 1;
                }
            }
        }
        if duration > acd.switches[acd.n_switches - 1] {
            acd.switches[acd.n_switches] = duration;
            acd.n_switches += 1;
        }
        acd.acc = acc;
        acd.dec = dec;
        acd.t_c = t_c;
        acd.duration = duration;
        acd
    }

    pub(crate) fn length(&self) -> f64 {
        self.length
    }

    pub(crate) fn duration(&self) -> f64 {
        self.duration
    }

    pub(crate) fn switch_times(&self) -> &[f64] {
        &self.switches[..self.n_switches]
    }

    pub(crate) fn eval(&self, t: f64) -> ProfileSample {
        if t.is_nan() || t < 0.0 || self.n == 0 {
            return ProfileSample::default();
        }
        if t >= self.duration {
            return ProfileSample {
                s: self.length,
                ..ProfileSample::default()
            };
        }
        let mut k = 0;
        for i in (0..self.n).rev() {
            if self.starts[i] <= t {
                k = i;
                break;
            }
        }
        let id = self.ids[k];
        let [s, v, a, j] = match id {
            0..=2 => self.acc.eval(id, t),
            3 => {
                let dt = (t - self.acc.dur).clamp(0.0, self.t_c);
                [self.acc.dist + self.acc.vp * dt, self.acc.vp, 0.0, 0.0]
            }
            _ => {
                let sigma = (self.duration - t).clamp(0.0, self.dec.dur);
                let r = self.dec.eval(6 - id, sigma);
                [self.length - r[0], r[1], -r[2], r[3]]
            }
        };
        ProfileSample {
            s: s.clamp(0.0, self.length),
            v,
            a,
            j,
        }
    }

    pub(crate) fn peaks(&self) -> ProfilePeaks {
        ProfilePeaks {
            v: self.acc.vp,
            a: self.acc.peak_a,
            d: self.dec.peak_a,
            j: self.acc.peak_jerk().max(self.dec.peak_jerk()),
        }
    }
}

/// The peak speed v_p (m/s) at which the two halves cover exactly `length` (m), in
/// closed form where it exists (see the module documentation).
fn peak_speed(length: f64, ramp: Ramp, a: f64, d: f64) -> f64 {
    let (kappa, mu) = ramp.kappa_mu();
    match ramp {
        Ramp::Step => (2.0 * length * a * d / (a + d)).sqrt(),
        Ramp::SineFraction { fraction } => {
            let g = 2.0 * kappa * fraction + 1.0 - 2.0 * fraction;
            let (ae, de) = (a * g, d * g);
            (2.0 * length * ae * de / (ae + de)).sqrt()
        }
        Ramp::Linear { j } | Ramp::Sine { j } => {
            let c = (mu / (2.0 * kappa * j)).sqrt();
            let va = 2.0 * kappa * mu * a * a / j;
            let vd = 2.0 * kappa * mu * d * d / j;
            let (lo, hi) = (va.min(vd), va.max(vd));
            // Neither peak reached: 2 c v^{3/2} = L.
            let v1 = (length / (2.0 * c)).powf(2.0 / 3.0);
            if v1 <= lo {
                return v1;
            }
            // Both reached: A v² + B v − L = 0, stable root.
            let qa = 0.5 * (1.0 / a + 1.0 / d);
            let qb = (1.0 - kappa) * mu * (a + d) / j;
            let v3 = 2.0 * length / (qb + (qb * qb + 4.0 * qa * length).sqrt());
            if v3 >= hi {
                return v3;
            }
            // Exactly one reached: Newton from the right end of [lo, hi].
            let mut v = hi;
            for _ in 0..100 {
                let (da, sa) = Half::dist_slope(ramp, a, v);
                let (dd, sd) = Half::dist_slope(ramp, d, v);
                let step = (da + dd - length) / (sa + sd);
                let next = (v - step).clamp(lo, hi);
                if (next - v).abs() <= 4.0 * f64::EPSILON * v {
                    v = next;
                    break;
                }
                v = next;
            }
            v
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn x_minus_sin_series_matches_direct_evaluation() {
        // Direct x − sin x loses only ~1e-17 absolute at these x: an independent value.
        for x in [0.2499f64, 0.1, 0.01] {
            assert!((x_minus_sin(x) - (x - x.sin())).abs() < 1e-16, "{x}");
        }
        assert!((x_minus_sin(1.0) - (1.0 - 1.0f64.sin())).abs() == 0.0);
    }

    #[test]
    fn half_distance_is_the_integral_of_its_speed() {
        // Independent check of D = v_p t_acc / 2: midpoint quadrature of v over the half.
        for ramp in [
            Ramp::Step,
            Ramp::Linear { j: 3.0 },
            Ramp::Sine { j: 3.0 },
            Ramp::SineFraction { fraction: 0.25 },
        ] {
            for vp in [0.1, 0.5, 4.0] {
                let h = Half::new(ramp, 1.3, vp);
                let n = 20_000;
                let dt = h.dur / n as f64;
                let mut integral = 0.0;
                for i in 0..n {
                    let tau = (i as f64 + 0.5) * dt;
                    let phase = if tau < h.t_r {
                        0
                    } else if tau < h.t_r + h.t_h {
                        1
                    } else {
                        2
                    };
                    integral += h.eval(phase, tau)[1] * dt;
                }
                assert!(
                    (integral - h.dist).abs() < 1e-8 * h.dist,
                    "{ramp:?} vp={vp}: {integral} vs {}",
                    h.dist
                );
                let (d, _) = if matches!(ramp, Ramp::Linear { .. } | Ramp::Sine { .. }) {
                    Half::dist_slope(ramp, 1.3, vp)
                } else {
                    (h.dist, 0.0)
                };
                assert!((d - h.dist).abs() < 1e-12 * h.dist);
            }
        }
    }

    #[test]
    fn newton_branch_of_the_peak_speed_covers_the_length() {
        // a ≠ d with exactly one reached: check D_acc + D_dec = L by evaluation.
        let ramp = Ramp::Linear { j: 10.0 };
        let (a, d) = (0.5, 3.0);
        // thresholds: a²/j = 0.025, d²/j = 0.9; pick L so that v_p lies between.
        let length = 0.3;
        let vp = peak_speed(length, ramp, a, d);
        assert!(vp > 0.025 && vp < 0.9, "vp = {vp}");
        let total = Half::new(ramp, a, vp).dist + Half::new(ramp, d, vp).dist;
        assert!((total - length).abs() < 1e-13, "{total}");
    }
}
