//! The jerk-limited 7-phase S-curve.

use super::acd::{Acd, Ramp};
use super::error::{ProfileError, check_length, check_positive};

/// Jerk-limited 7-phase S-curve over the length L (m), time-optimal rest to rest for
/// the limits v_max (m/s), a_max (acceleration), d_max (deceleration, m/s²) and
/// j_max (m/s³).
///
/// Phases: jerk +j, 0, −j (acceleration half), cruise, −j, 0, +j (deceleration half);
/// empty phases are dropped. The acceleration half that reaches the peak speed v_p:
/// - if v_p ≥ a_max²/j_max, a_max is reached: ramps of t_j = a_max/j_max, a hold of
///   v_p/a_max − t_j, duration v_p/a_max + a_max/j_max, distance
///   D = v_p/2 · (v_p/a_max + a_max/j_max);
/// - otherwise the peak acceleration is √(v_p j_max) < a_max: ramps of √(v_p/j_max),
///   no hold, distance D = v_p^{3/2} / √j_max.
///
/// The deceleration half is the same with d_max (asymmetric limits are supported
/// exactly). If D_acc(v_max) + D_dec(v_max) ≤ L the law cruises at v_max for the rest;
/// otherwise v_max is not reached and v_p solves D_acc(v_p) + D_dec(v_p) = L:
/// - neither acceleration limit reached: 2 v_p^{3/2}/√j = L, v_p = (L √j / 2)^{2/3};
/// - both reached: the quadratic v_p² (1/a + 1/d)/2 + v_p (a + d)/(2j) − L = 0;
/// - only one of a ≠ d reached (a quartic in √v_p): Newton's method on the convex,
///   increasing D_acc + D_dec from the right end of the bracket, to 4 ulp.
///
/// Example: L = 10 m, v_max = 10 m/s, a_max = 1 m/s², j_max = 1 m/s³: v_p solves
/// v_p² + v_p = 10, v_p = (√41 − 1)/2, T = 2 (v_p + 1) s.
#[derive(Clone, Debug)]
pub struct SCurve {
    acd: Acd,
}

impl SCurve {
    /// The law over `length` (m, finite, ≥ 0; 0 gives a zero-length motion of
    /// duration 0) with `v_max` (m/s), `a_max`, `d_max` (m/s²) and `j_max` (m/s³),
    /// each finite and > 0.
    ///
    /// # Errors
    /// [`ProfileError::InvalidLength`] or [`ProfileError::InvalidLimit`] naming the field;
    /// [`ProfileError::NotRepresentable`] for limits so extreme that the duration or a
    /// peak would overflow `f64`.
    pub fn new(
        length: f64,
        v_max: f64,
        a_max: f64,
        d_max: f64,
        j_max: f64,
    ) -> Result<Self, ProfileError> {
        let length = check_length(length)?;
        let v_max = check_positive("v_max", v_max, "m/s")?;
        let a_max = check_positive("a_max", a_max, "m/s²")?;
        let d_max = check_positive("d_max", d_max, "m/s²")?;
        let j_max = check_positive("j_max", j_max, "m/s³")?;
        Ok(Self {
            acd: Acd::new(length, v_max, Ramp::Linear { j: j_max }, a_max, d_max).checked()?,
        })
    }
}

super::impl_profile_via_acd!(SCurve, "s-curve");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::Profile;

    #[test]
    fn hand_worked_all_limits_reached() {
        // L = 10, v = 2, a = 1, j = 1: t_j = 1, half lasts v/a + a/j = 3 s and covers
        // 2/2·3 = 3 m; cruise (10 − 6)/2 = 2 s; T = 8 s.
        let p = SCurve::new(10.0, 2.0, 1.0, 1.0, 1.0).unwrap();
        assert!((p.duration() - 8.0).abs() < 1e-14);
        let expect = [0.0, 1.0, 2.0, 3.0, 5.0, 6.0, 7.0, 8.0];
        assert_eq!(p.switch_times().len(), 8);
        for (a, b) in p.switch_times().iter().zip(expect) {
            assert!((a - b).abs() < 1e-14);
        }
        // s(1) = j/6 = 1/6; s(4) = 3 + 2 = 5 (midpoint of the cruise).
        assert!((p.eval(1.0).s - 1.0 / 6.0).abs() < 1e-15);
        assert!((p.eval(4.0).s - 5.0).abs() < 1e-14);
        assert_eq!(p.peaks().a, 1.0);
        assert_eq!(p.peaks().j, 1.0);
    }

    #[test]
    fn hand_worked_a_max_not_reached() {
        // a²/j = 4 > v = 1: a_max = 2 never reached; t_j = √(v/j) = 1, peak a = 1,
        // half lasts 2 s and covers 1 m; L = 4: cruise 2 s; T = 6 s.
        let p = SCurve::new(4.0, 1.0, 2.0, 2.0, 1.0).unwrap();
        assert!((p.duration() - 6.0).abs() < 1e-14);
        assert!((p.peaks().a - 1.0).abs() < 1e-15);
        assert_eq!(p.switch_times().len(), 6);
    }

    #[test]
    fn hand_worked_v_max_not_reached() {
        // Both a reached: v_p² + v_p − 10 = 0 (L = 10, a = j = 1, v = 10 not reached),
        // v_p = (√41 − 1)/2 ≈ 2.70 ≥ a²/j = 1, T = 2 (v_p/a + a/j).
        let p = SCurve::new(10.0, 10.0, 1.0, 1.0, 1.0).unwrap();
        let vp = (41f64.sqrt() - 1.0) / 2.0;
        assert!((p.peaks().v - vp).abs() < 1e-15);
        assert!((p.duration() - 2.0 * (vp + 1.0)).abs() < 1e-14);
        // Neither a reached: L = 2, j = 1, a = 10: v_p = (L √j / 2)^{2/3} = 1,
        // T = 4 √(v_p / j) = 4, peak a = 1.
        let p = SCurve::new(2.0, 5.0, 10.0, 10.0, 1.0).unwrap();
        assert!((p.peaks().v - 1.0).abs() < 1e-15);
        assert!((p.duration() - 4.0).abs() < 1e-14);
        assert!((p.peaks().a - 1.0).abs() < 1e-15);
        assert_eq!(p.switch_times(), &[0.0, 1.0, 2.0, 3.0, 4.0]);
    }

    #[test]
    fn asymmetric_deceleration() {
        // a = 1, d = 2, j = 4, v = 1 reached, L large: halves 1/1 + 1/4 = 1.25 s and
        // 1/2 + 2/4 = 1 s, distances 0.625 and 0.5 m.
        let p = SCurve::new(3.0, 1.0, 1.0, 2.0, 4.0).unwrap();
        let cruise = 3.0 - 0.625 - 0.5;
        assert!((p.duration() - (2.25 + cruise)).abs() < 1e-14);
        assert_eq!(p.peaks().d, 2.0);
        assert!((p.eval(p.duration() - 0.5).a + 2.0).abs() < 1e-14);
    }
}
