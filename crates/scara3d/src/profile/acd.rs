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
//! `SineFraction` (the classic modified trapezoid, ramps of a fixed fraction of the
//! half) behaves like a constant acceleration a_eff = a_max (2κρ + 1 − 2ρ) for the
//! ramp fraction ρ, so v_p = √(2L a_eff d_eff / (a_eff + d_eff)) without cruise.
//!
//! Storage and evaluation: up to 7 non-empty phases in time order, each with its start
//! time and its start state (s₀, ṡ₀) accumulated from the previous phase's closed form
//! at its end. A sample is s₀ + an increment that is exactly 0 at the phase start, so
//! s, ṡ (and s̈ for the ramped laws) are continuous at the switches in floating point
//! and s never steps back there. The local time is clamped to the phase, and s to
//! [0, L], ṡ to [0, v_p], so rounding can never push a sample past a limit.

use super::error::ProfileError;
use super::traits::{ProfilePeaks, ProfileSample};
use crate::math::clamp;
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
    /// Distance v_p (2 t_r + t_h) / 2, m.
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
        let x = clamp(x, 0.0, self.t_r);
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

/// The shape of one phase, in time order.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Shape {
    /// |s̈| rises from 0 to A along the ramp.
    #[default]
    Rise,
    /// |s̈| held at A.
    Hold,
    /// |s̈| falls from A to 0 along the mirrored ramp.
    Fall,
    /// s̈ = 0 at the peak speed.
    Cruise,
}

/// One phase: its start time and start state, so that every phase is its start
/// value plus an increment that is exactly 0 at the start (continuity at switches
/// holds exactly in floating point, and s never steps back there).
#[derive(Clone, Copy, Debug, Default)]
struct Phase {
    /// Start time, s.
    start: f64,
    /// Duration, s.
    len: f64,
    /// s at the start, m.
    s0: f64,
    /// ṡ at the start, m/s.
    v0: f64,
    shape: Shape,
    /// false: acceleration half (s̈ ≥ 0); true: deceleration half (s̈ ≤ 0).
    dec: bool,
}

/// An accelerate–cruise–decelerate profile stored as up to 7 phases.
#[derive(Clone, Debug)]
pub(crate) struct Acd {
    length: f64,
    acc: Half,
    dec: Half,
    duration: f64,
    /// The non-empty phases in time order.
    phases: [Phase; 7],
    n: usize,
    switches: [f64; 8],
    n_switches: usize,
    /// s at T by the last phase's formula, m (≈ L; checked by [`Acd::checked`]).
    s_end: f64,
    /// The limits asked for: v_max (m/s), a_max, d_max (m/s²), j_max (m/s³, ∞ if none).
    limits: [f64; 4],
}

impl Acd {
    /// The time-optimal law over `length` (m, finite, ≥ 0) for the limits
    /// `v_max` (m/s), `a_max`, `d_max` (m/s²) and the ramp, all validated by the caller.
    pub(crate) fn new(length: f64, v_max: f64, ramp: Ramp, a_max: f64, d_max: f64) -> Acd {
        let mut acd = Acd {
            length,
            acc: Half::default(),
            dec: Half::default(),
            duration: 0.0,
            phases: [Phase::default(); 7],
            n: 0,
            switches: [0.0; 8],
            n_switches: 1,
            s_end: 0.0,
            limits: [
                v_max,
                a_max,
                d_max,
                match ramp {
                    Ramp::Linear { j } | Ramp::Sine { j } => j,
                    Ramp::Step | Ramp::SineFraction { .. } => f64::INFINITY,
                },
            ],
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
        acd.acc = acc;
        acd.dec = dec;
        let plan = [
            (acc.t_r, Shape::Rise, false),
            (acc.t_h, Shape::Hold, false),
            (acc.t_r, Shape::Fall, false),
            (t_c, Shape::Cruise, false),
            (dec.t_r, Shape::Rise, true),
            (dec.t_h, Shape::Hold, true),
            (dec.t_r, Shape::Fall, true),
        ];
        let (mut t, mut s0, mut v0) = (0.0, 0.0, 0.0);
        for (len, shape, dec) in plan {
            if len > 0.0 {
                let phase = Phase {
                    start: t,
                    len,
                    s0,
                    v0,
                    shape,
                    dec,
                };
                let end = acd.eval_phase(&phase, len);
                acd.phases[acd.n] = phase;
                acd.n += 1;
                if t > acd.switches[acd.n_switches - 1] {
                    acd.switches[acd.n_switches] = t;
                    acd.n_switches += 1;
                }
                t += len;
                s0 = end[0];
                v0 = end[1];
            }
        }
        acd.duration = t;
        acd.s_end = s0;
        if t > acd.switches[acd.n_switches - 1] {
            acd.switches[acd.n_switches] = t;
            acd.n_switches += 1;
        }
        acd
    }

    /// [s, v, a, j] in `phase` at the local time `u` ∈ [0, len] (clamped).
    #[inline(always)]
    fn eval_phase(&self, phase: &Phase, u: f64) -> [f64; 4] {
        let u = clamp(u, 0.0, phase.len);
        let (half, g) = if phase.dec {
            (&self.dec, -1.0)
        } else {
            (&self.acc, 1.0)
        };
        let (s0, v0) = (phase.s0, phase.v0);
        match phase.shape {
            Shape::Rise => {
                let r = half.ramp(u);
                [s0 + v0 * u + g * r[0], v0 + g * r[1], g * r[2], g * r[3]]
            }
            Shape::Hold => {
                let a = g * half.peak_a;
                [s0 + v0 * u + 0.5 * a * u * u, v0 + a * u, a, 0.0]
            }
            Shape::Fall => {
                // a(u) = g R_a(t_r − u): ṡ = v0 + g (R_v(t_r) − R_v(t_r − u)),
                // s = s0 + v0 u + g (R_v(t_r) u − (R_s(t_r) − R_s(t_r − u))).
                let r = half.ramp(phase.len - u);
                [
                    s0 + v0 * u + g * (half.v_r * u - (half.s_r - r[0])),
                    v0 + g * (half.v_r - r[1]),
                    g * r[2],
                    -g * r[3],
                ]
            }
            Shape::Cruise => [s0 + v0 * u, v0, 0.0, 0.0],
        }
    }

    /// `self` when its duration, phase states and peaks are finite (the jerk of a
    /// step ramp is ∞ by definition); otherwise the error naming what overflows.
    pub(crate) fn checked(self) -> Result<Acd, ProfileError> {
        let fail = |quantity, value| ProfileError::NotRepresentable {
            length: self.length,
            quantity,
            value,
        };
        if !self.duration.is_finite() || (self.length > 0.0 && self.duration <= 0.0) {
            return Err(fail("duration (s)", self.duration));
        }
        let end_error = (self.s_end - self.length).abs();
        if self.length > 0.0 && (end_error.is_nan() || end_error > 1e-10 * self.length) {
            return Err(fail("end position by its phases (m)", self.s_end));
        }
        let pk = self.peaks();
        if !pk.v.is_finite() {
            return Err(fail("peak speed (m/s)", pk.v));
        }
        if !(pk.a.is_finite() && pk.d.is_finite()) {
            return Err(fail("peak acceleration (m/s²)", pk.a.max(pk.d)));
        }
        if pk.j.is_nan() || (pk.j.is_infinite() && !self.acc.step) {
            return Err(fail("peak jerk (m/s³)", pk.j));
        }
        // Rounding at extreme magnitudes (e.g. a ramp time in subnormal range) must
        // not let a peak exceed its limit.
        let [v, a, d, j] = self.limits;
        let over = |peak: f64, limit: f64| peak > limit * (1.0 + 1e-12);
        if over(pk.v, v) {
            return Err(fail("peak speed (m/s)", pk.v));
        }
        if over(pk.a, a) || over(pk.d, d) {
            return Err(fail("peak acceleration (m/s²)", pk.a.max(pk.d)));
        }
        if !self.acc.step && over(pk.j, j) {
            return Err(fail("peak jerk (m/s³)", pk.j));
        }
        for ph in &self.phases[..self.n] {
            if !(ph.s0.is_finite() && ph.v0.is_finite() && ph.start.is_finite()) {
                return Err(fail("phase state", f64::NAN));
            }
        }
        Ok(self)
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

    #[inline(always)]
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
        // The last phase that has started.
        let mut k = 0;
        for i in (0..self.n).rev() {
            if self.phases[i].start <= t {
                k = i;
                break;
            }
        }
        let phase = &self.phases[k];
        let [s, v, a, j] = self.eval_phase(phase, t - phase.start);
        ProfileSample {
            s: clamp(s, 0.0, self.length),
            v: clamp(v, 0.0, self.acc.vp),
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
        // √(2L) √(a d/(a + d)), factored so that extreme magnitudes do not underflow.
        Ramp::Step => (2.0 * length).sqrt() * (d / (1.0 + d / a)).sqrt(),
        Ramp::SineFraction { fraction } => {
            let g = 2.0 * kappa * fraction + 1.0 - 2.0 * fraction;
            let (ae, de) = (a * g, d * g);
            (2.0 * length).sqrt() * (de / (1.0 + de / ae)).sqrt()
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
    }

    #[test]
    fn half_distance_matches_the_integrated_phases() {
        // D = v_p t_acc / 2 (closed form) against s at the end of the acceleration half,
        // which the phases accumulate from their own ramp/hold formulas.
        for ramp in [
            Ramp::Step,
            Ramp::Linear { j: 3.0 },
            Ramp::Sine { j: 3.0 },
            Ramp::SineFraction { fraction: 0.25 },
        ] {
            for vp in [0.1, 0.5, 4.0] {
                let h = Half::new(ramp, 1.3, vp);
                let acd = Acd::new(3.0 * h.dist, vp, ramp, 1.3, 1.3);
                let e = acd.eval(2.0 * h.t_r + h.t_h);
                assert!((e.s - h.dist).abs() < 1e-14 * h.dist, "{ramp:?} vp={vp}");
                assert!((e.v - vp).abs() < 1e-14 * vp, "{ramp:?} vp={vp}");
                if matches!(ramp, Ramp::Linear { .. } | Ramp::Sine { .. }) {
                    let (d, slope) = Half::dist_slope(ramp, 1.3, vp);
                    assert!((d - h.dist).abs() < 1e-12 * h.dist);
                    // slope against a central difference of the closed form.
                    let dv = 1e-6 * vp;
                    let fd = (Half::dist_slope(ramp, 1.3, vp + dv).0
                        - Half::dist_slope(ramp, 1.3, vp - dv).0)
                        / (2.0 * dv);
                    assert!((fd - slope).abs() < 1e-6 * slope);
                }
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
