//! The cycloidal cam law.

use super::cam::{Cam, CamLimits, Law};
use super::error::ProfileError;

/// Cycloidal rest-to-rest law s(t) = L (x − sin(2πx)/(2π)), x = t/T, over the length
/// L (m) and duration T (s).
///
/// ṡ = L (1 − cos 2πx)/T peaks at x = 1/2 with 2 L/T; s̈ = 2π L sin(2πx)/T² peaks at
/// x = 1/4 with 2π L/T² ≈ 6.2832 L/T²; s⃛ = 4π² L cos(2πx)/T³ peaks at the ends with
/// 4π² L/T³ (it jumps from 0 there). Duration and limits as for
/// [`Polynomial`](super::Polynomial): T = max(2 L/v_max, √(2π L/a_max), √(2π L/d_max),
/// ∛(4π² L/j_max)) over the limits given when no duration is given.
#[derive(Clone, Debug)]
pub struct Cycloidal {
    cam: Cam,
}

impl Cycloidal {
    /// The law over `length` (m, finite, ≥ 0; 0 gives a zero-length motion of
    /// duration 0). `duration` (s, finite, > 0) is used when given; otherwise
    /// `limits.v_max` and `limits.a_max` are required and T is the shortest duration
    /// that respects every limit given (m/s, m/s², m/s², m/s³, each finite and > 0).
    ///
    /// # Errors
    /// As [`Polynomial::new`](super::Polynomial::new).
    pub fn new(
        length: f64,
        duration: Option<f64>,
        limits: &CamLimits,
    ) -> Result<Self, ProfileError> {
        Ok(Self {
            cam: Cam::new(Law::Cycloidal, length, duration, limits)?,
        })
    }
}

super::impl_profile_via_cam!(Cycloidal);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::Profile;
    use std::f64::consts::PI;

    #[test]
    fn hand_worked_durations() {
        // jerk-bound: L = 1, j_max = 4π²: T = 1 s; s(1/4) = 1/4 − 1/(2π).
        let limits = CamLimits {
            v_max: Some(1e3),
            a_max: Some(1e3),
            j_max: Some(4.0 * PI * PI),
            ..CamLimits::default()
        };
        let p = Cycloidal::new(1.0, None, &limits).unwrap();
        assert!((p.duration() - 1.0).abs() < 1e-15);
        assert!((p.eval(0.25).s - (0.25 - 1.0 / (2.0 * PI))).abs() < 1e-15);
        assert!((p.eval(0.0).j - 4.0 * PI * PI).abs() < 1e-12);
        assert_eq!(p.eval(1.0).j, 0.0);
        // speed-bound: T = 2 L / v.
        let limits = CamLimits {
            v_max: Some(0.5),
            a_max: Some(1e3),
            ..CamLimits::default()
        };
        let p = Cycloidal::new(2.0, None, &limits).unwrap();
        assert!((p.duration() - 8.0).abs() < 1e-14);
        let p = Cycloidal::new(0.0, Some(2.0), &CamLimits::default()).unwrap();
        assert_eq!(p.duration(), 0.0);
    }
}
