//! The trapezoidal law: constant acceleration, cruise, constant deceleration.

use super::acd::{Acd, Ramp};
use super::error::{ProfileError, check_length, check_positive};

/// Trapezoidal speed law over the length L (m), time-optimal for the speed limit
/// v_max (m/s), the acceleration limit a_max and the deceleration limit d_max (m/s²).
///
/// s̈ = +a_max on [0, t_a], 0 on the cruise, −d_max on [T − t_d, T], with
/// t_a = v_p / a_max, t_d = v_p / d_max. When L ≥ v_max²/(2 a_max) + v_max²/(2 d_max)
/// the peak speed is v_p = v_max and the cruise lasts
/// (L − v_max²/(2 a_max) − v_max²/(2 d_max)) / v_max; otherwise the law is triangular
/// with v_p = √(2 L a_max d_max / (a_max + d_max)) and no cruise. Example: L = 1 m,
/// v_max = 0.5 m/s, a_max = d_max = 1 m/s² gives T = 0.5 + 1.5 + 0.5 = 2.5 s.
///
/// The acceleration jumps at the switch times, so the jerk is infinite there
/// ([`Profile::peaks`](super::Profile::peaks) reports `j = ∞`); within every phase
/// s⃛ = 0 and `eval` returns 0.
#[derive(Clone, Debug)]
pub struct Trapezoidal {
    acd: Acd,
}

impl Trapezoidal {
    /// The law over `length` (m, finite, ≥ 0; 0 gives a zero-length motion of
    /// duration 0) with the limits `v_max` (m/s), `a_max` and `d_max` (m/s²), each
    /// finite and > 0.
    ///
    /// # Errors
    /// [`ProfileError::InvalidLength`] or [`ProfileError::InvalidLimit`] naming the field;
    /// [`ProfileError::NotRepresentable`] for limits so extreme that the duration or a
    /// peak would overflow `f64`.
    pub fn new(length: f64, v_max: f64, a_max: f64, d_max: f64) -> Result<Self, ProfileError> {
        let length = check_length(length)?;
        let v_max = check_positive("v_max", v_max, "m/s")?;
        let a_max = check_positive("a_max", a_max, "m/s²")?;
        let d_max = check_positive("d_max", d_max, "m/s²")?;
        Ok(Self {
            acd: Acd::new(length, v_max, Ramp::Step, a_max, d_max).checked()?,
        })
    }
}

super::impl_profile_via_acd!(Trapezoidal, "trapezoidal");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::Profile;

    #[test]
    fn hand_worked_cruise_case() {
        // L = 1, v = 0.5, a = 1: t_a = 0.5 s (0.125 m), cruise 0.75 m / 0.5 = 1.5 s.
        let p = Trapezoidal::new(1.0, 0.5, 1.0, 1.0).unwrap();
        assert!((p.duration() - 2.5).abs() < 1e-15);
        let sw = p.switch_times();
        assert_eq!(sw.len(), 4);
        assert!((sw[1] - 0.5).abs() < 1e-15 && (sw[2] - 2.0).abs() < 1e-15);
        assert!((p.eval(0.25).s - 0.03125).abs() < 1e-15);
        assert!((p.eval(1.0).s - 0.375).abs() < 1e-15);
        // right-continuous: at t = 0 the acceleration is already a_max.
        assert_eq!(p.eval(0.0).a, 1.0);
        assert_eq!(p.eval(0.5).a, 0.0);
        assert_eq!(p.eval(2.0).a, -1.0);
        assert_eq!(p.peaks().j, f64::INFINITY);
    }

    #[test]
    fn hand_worked_triangular_and_asymmetric_cases() {
        // L = 1, v = 10 (not reached), a = d = 1: v_p = 1, T = 2.
        let p = Trapezoidal::new(1.0, 10.0, 1.0, 1.0).unwrap();
        assert!((p.duration() - 2.0).abs() < 1e-15);
        assert!((p.peaks().v - 1.0).abs() < 1e-15);
        // a = 1, d = 3: v_p² = 2·1·3/4 = 1.5, T = v_p (1 + 1/3).
        let p = Trapezoidal::new(1.0, 10.0, 1.0, 3.0).unwrap();
        let vp = 1.5f64.sqrt();
        assert!((p.duration() - vp * 4.0 / 3.0).abs() < 1e-14);
        assert_eq!(p.peaks().d, 3.0);
        assert!((p.eval(p.duration() * 0.999).a + 3.0).abs() < 1e-15);
    }

    #[test]
    fn zero_length_and_bad_inputs() {
        let p = Trapezoidal::new(0.0, 1.0, 1.0, 1.0).unwrap();
        assert_eq!(p.duration(), 0.0);
        assert_eq!(p.eval(0.0), crate::profile::ProfileSample::default());
        assert_eq!(p.switch_times(), &[0.0]);
        assert_eq!(p.peaks().j, 0.0);
        let e = Trapezoidal::new(1.0, 1.0, -2.0, 1.0).unwrap_err();
        assert!(e.to_string().contains("profile.a_max = -2"), "{e}");
        assert!(matches!(
            Trapezoidal::new(f64::NAN, 1.0, 1.0, 1.0),
            Err(ProfileError::InvalidLength { .. })
        ));
        assert!(Trapezoidal::new(1.0, f64::INFINITY, 1.0, 1.0).is_err());
        assert!(Trapezoidal::new(1.0, 1.0, 1.0, 0.0).is_err());
    }
}
