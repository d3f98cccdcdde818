//! The shared core of the cam laws (polynomial 3-4-5, 4-5-6-7 and cycloidal):
//! s(t) = L p(t/T) for a normalised rise p on [0, 1].

use super::acd::x_minus_sin;
use super::error::{ProfileError, check_length, check_positive};
use super::traits::{ProfilePeaks, ProfileSample};
use std::f64::consts::PI;

/// Optional limits for a cam law: with no duration, the law takes the shortest
/// duration that respects them; with a duration, they are checked against it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CamLimits {
    /// Speed limit, m/s.
    pub v_max: Option<f64>,
    /// Acceleration limit, m/s².
    pub a_max: Option<f64>,
    /// Deceleration limit, m/s² (the laws are antisymmetric: peak deceleration equals
    /// peak acceleration).
    pub d_max: Option<f64>,
    /// Jerk limit, m/s³.
    pub j_max: Option<f64>,
}

/// The normalised rise p(x), x ∈ [0, 1], of a cam law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Law {
    P345,
    P4567,
    Cycloidal,
}

impl Law {
    pub(crate) fn kind(self) -> &'static str {
        match self {
            Law::P345 => "polynomial-345",
            Law::P4567 => "polynomial-4567",
            Law::Cycloidal => "cycloidal",
        }
    }

    /// Peak |p'|, |p''|, |p'''| over [0, 1] (see the public types for the derivation).
    pub(crate) fn coefficients(self) -> [f64; 3] {
        match self {
            Law::P345 => [15.0 / 8.0, 10.0 / 3.0 * 3f64.sqrt(), 60.0],
            Law::P4567 => [35.0 / 16.0, 84.0 / (5.0 * 5f64.sqrt()), 52.5],
            Law::Cycloidal => [2.0, 2.0 * PI, 4.0 * PI * PI],
        }
    }

    /// [p, p', p'', p'''] at x ∈ [0, 1/2] (the rise is antisymmetric about 1/2).
    fn eval_first_half(self, x: f64) -> [f64; 4] {
        let y = 1.0 - x;
        match self {
            Law::P345 => [
                x * x * x * (10.0 + x * (-15.0 + 6.0 * x)),
                30.0 * x * x * y * y,
                60.0 * x * y * (1.0 - 2.0 * x),
                60.0 * (1.0 - 6.0 * x * y),
            ],
            Law::P4567 => {
                let g = x * y;
                [
                    x * x * x * x * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x))),
                    140.0 * g * g * g,
                    420.0 * g * g * (1.0 - 2.0 * x),
                    840.0 * g * (1.0 - 5.0 * g),
                ]
            }
            Law::Cycloidal => {
                let th = 2.0 * PI * x;
                let hs = (0.5 * th).sin();
                [
                    x_minus_sin(th) / (2.0 * PI),
                    2.0 * hs * hs,
                    2.0 * PI * th.sin(),
                    4.0 * PI * PI * th.cos(),
                ]
            }
        }
    }

    /// [p, p', p'', p'''] at x ∈ [0, 1], by antisymmetry for x > 1/2 so p(1) = 1.
    pub(crate) fn eval(self, x: f64) -> [f64; 4] {
        if x <= 0.5 {
            self.eval_first_half(x)
        } else {
            let [p, v, a, j] = self.eval_first_half(1.0 - x);
            [1.0 - p, v, -a, j]
        }
    }
}

/// A cam law scaled to a length and a duration.
#[derive(Clone, Debug)]
pub(crate) struct Cam {
    law: Law,
    length: f64,
    duration: f64,
    switches: [f64; 2],
}

impl Cam {
    pub(crate) fn new(
        law: Law,
        length: f64,
        duration: Option<f64>,
        limits: &CamLimits,
    ) -> Result<Cam, ProfileError> {
        let length = check_length(length)?;
        let duration = duration
            .map(|d| check_positive("duration", d, "s"))
            .transpose()?;
        let v = limits
            .v_max
            .map(|x| check_positive("v_max", x, "m/s"))
            .transpose()?;
        let a = limits
            .a_max
            .map(|x| check_positive("a_max", x, "m/s²"))
            .transpose()?;
        let d = limits
            .d_max
            .map(|x| check_positive("d_max", x, "m/s²"))
            .transpose()?;
        let j = limits
            .j_max
            .map(|x| check_positive("j_max", x, "m/s³"))
            .transpose()?;
        if duration.is_none() {
            let when = " when profile.duration is not given";
            if v.is_none() {
                return Err(ProfileError::MissingKey {
                    field: "v_max",
                    kind: law.kind(),
                    when,
                });
            }
            if a.is_none() {
                return Err(ProfileError::MissingKey {
                    field: "a_max",
                    kind: law.kind(),
                    when,
                });
            }
        }
        // Shortest duration each limit allows: peak = C L / T^k ≤ limit.
        let [cv, ca, cj] = law.coefficients();
        // Factored roots: no intermediate under/overflow at extreme magnitudes.
        let candidates: [(&'static str, Option<f64>, &'static str, f64); 4] = [
            ("v_max", v, "m/s", v.map_or(0.0, |v| cv * length / v)),
            (
                "a_max",
                a,
                "m/s²",
                a.map_or(0.0, |a| ca.sqrt() * length.sqrt() / a.sqrt()),
            ),
            (
                "d_max",
                d,
                "m/s²",
                d.map_or(0.0, |d| ca.sqrt() * length.sqrt() / d.sqrt()),
            ),
            (
                "j_max",
                j,
                "m/s³",
                j.map_or(0.0, |j| cj.cbrt() * length.cbrt() / j.cbrt()),
            ),
        ];
        let mut shortest = 0.0;
        let mut binding = candidates[0];
        for c in candidates {
            if c.1.is_some() && c.3 > shortest {
                shortest = c.3;
                binding = c;
            }
        }
        let duration = if length <= 0.0 {
            0.0
        } else if let Some(t) = duration {
            if t < shortest * (1.0 - 1e-12) {
                return Err(ProfileError::DurationTooShort {
                    kind: law.kind(),
                    duration: t,
                    limit: binding.0,
                    value: binding.1.unwrap_or(f64::NAN),
                    unit: binding.2,
                    shortest,
                });
            }
            t
        } else {
            shortest
        };
        let cam = Cam {
            law,
            length,
            duration,
            switches: [0.0, duration],
        };
        let pk = cam.peaks();
        let fail = |quantity, value| ProfileError::NotRepresentable {
            length,
            quantity,
            value,
        };
        if !duration.is_finite() || (length > 0.0 && duration <= 0.0) {
            return Err(fail("duration (s)", duration));
        }
        for (quantity, value) in [
            ("peak speed (m/s)", pk.v),
            ("peak acceleration (m/s²)", pk.a),
            ("peak jerk (m/s³)", pk.j),
        ] {
            if !value.is_finite() {
                return Err(fail(quantity, value));
            }
        }
        // Rounding at extreme magnitudes must not let a peak exceed its limit.
        for (quantity, peak, limit) in [
            ("peak speed (m/s)", pk.v, v),
            ("peak acceleration (m/s²)", pk.a, a),
            ("peak deceleration (m/s²)", pk.d, d),
            ("peak jerk (m/s³)", pk.j, j),
        ] {
            if limit.is_some_and(|limit| peak > limit * (1.0 + 1e-10)) {
                return Err(fail(quantity, peak));
            }
        }
        Ok(cam)
    }

    pub(crate) fn length(&self) -> f64 {
        self.length
    }

    pub(crate) fn kind(&self) -> &'static str {
        self.law.kind()
    }

    pub(crate) fn duration(&self) -> f64 {
        self.duration
    }

    pub(crate) fn switch_times(&self) -> &[f64] {
        if self.duration > 0.0 {
            &self.switches
        } else {
            &self.switches[..1]
        }
    }

    pub(crate) fn eval(&self, t: f64) -> ProfileSample {
        if t.is_nan() || t < 0.0 || self.duration <= 0.0 {
            return ProfileSample::default();
        }
        if t >= self.duration {
            return ProfileSample {
                s: self.length,
                ..ProfileSample::default()
            };
        }
        let big_t = self.duration;
        let [p, v, a, j] = self.law.eval(t / big_t);
        let l = self.length;
        ProfileSample {
            s: (l * p).clamp(0.0, l),
            v: l * v / big_t,
            a: l * a / (big_t * big_t),
            j: l * j / (big_t * big_t * big_t),
        }
    }

    pub(crate) fn peaks(&self) -> ProfilePeaks {
        if self.duration <= 0.0 {
            return ProfilePeaks::default();
        }
        let [cv, ca, cj] = self.law.coefficients();
        let (l, t) = (self.length, self.duration);
        ProfilePeaks {
            v: cv * l / t,
            a: ca * l / (t * t),
            d: ca * l / (t * t),
            j: cj * l / (t * t * t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Peak coefficients against a dense scan of p', p'', p''' (an independent maximum).
    #[test]
    fn coefficients_are_the_maxima_of_the_derivatives() {
        for law in [Law::P345, Law::P4567, Law::Cycloidal] {
            let n = 200_000;
            let mut m = [0.0f64; 3];
            for i in 0..=n {
                let x = i as f64 / n as f64;
                let e = law.eval(x);
                for k in 0..3 {
                    m[k] = m[k].max(e[k + 1].abs());
                }
            }
            let c = law.coefficients();
            for k in 0..3 {
                assert!(
                    m[k] <= c[k] * (1.0 + 1e-14),
                    "{law:?} {k}: {} > {}",
                    m[k],
                    c[k]
                );
                assert!(
                    m[k] >= c[k] * (1.0 - 1e-9),
                    "{law:?} {k}: {} < {}",
                    m[k],
                    c[k]
                );
            }
        }
    }

    /// p', p'', p''' against central differences of p, p', p'' (and p(0)=0, p(1)=1).
    #[test]
    fn derivatives_match_finite_differences() {
        for law in [Law::P345, Law::P4567, Law::Cycloidal] {
            assert_eq!(law.eval(0.0)[0], 0.0);
            assert_eq!(law.eval(1.0)[0], 1.0);
            let h = 1e-5;
            for i in 1..100 {
                let x = i as f64 / 100.0 + 0.003;
                let (lo, hi) = (law.eval(x - h), law.eval(x + h));
                let e = law.eval(x);
                for k in 0..3 {
                    let fd = (hi[k] - lo[k]) / (2.0 * h);
                    assert!(
                        (fd - e[k + 1]).abs() < 1e-6 * (1.0 + e[k + 1].abs()),
                        "{law:?} {k} at {x}"
                    );
                }
            }
        }
    }
}
