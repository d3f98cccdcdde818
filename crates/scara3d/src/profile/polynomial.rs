//! The polynomial cam laws 3-4-5 and 4-5-6-7.

use super::cam::{Cam, CamLimits, Law};
use super::error::ProfileError;

/// Which polynomial rise.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PolynomialOrder {
    /// p(x) = 10x³ − 15x⁴ + 6x⁵ (zero speed and acceleration at both ends).
    P345,
    /// p(x) = 35x⁴ − 84x⁵ + 70x⁶ − 20x⁷ (zero speed, acceleration and jerk at both ends).
    P4567,
}

/// Polynomial rest-to-rest law s(t) = L p(t/T) over the length L (m) and duration T (s).
///
/// Peaks, with x = t/T (derived by setting the next derivative to zero):
/// - 3-4-5: p' = 30x²(1−x)², peak 15/8 at x = 1/2, so v = 1.875 L/T;
///   p'' = 60x(1−x)(1−2x), peak 10√3/3 ≈ 5.7735 at x = 1/2 − √3/6, so
///   a = d = 5.7735 L/T²; p''' = 60(1 − 6x(1−x)), peak 60 at the ends (the jerk jumps
///   from 0 to 60 L/T³ at t = 0 and back at t = T).
/// - 4-5-6-7: p' = 140x³(1−x)³, peak 35/16 = 2.1875 at x = 1/2;
///   p'' = 420x²(1−x)²(1−2x), peak 84/(5√5) ≈ 7.5132 at x = 1/2 − 1/(2√5);
///   p''' = 840 g (1 − 5g) with g = x(1−x) ∈ [0, 1/4], peak |·| = 52.5 at x = 1/2.
///
/// With a given duration the law uses it; with limits instead it takes the shortest
/// T = max(C_v L/v_max, √(C_a L/a_max), √(C_a L/d_max), ∛(C_j L/j_max)) over the
/// limits given; with both, the duration is checked against the limits.
#[derive(Clone, Debug)]
pub struct Polynomial {
    cam: Cam,
}

impl Polynomial {
    /// The law of `order` over `length` (m, finite, ≥ 0; 0 gives a zero-length motion
    /// of duration 0). `duration` (s, finite, > 0) is used when given; otherwise
    /// `limits.v_max` and `limits.a_max` are required and T is the shortest duration
    /// that respects every limit given (m/s, m/s², m/s², m/s³, each finite and > 0).
    ///
    /// # Errors
    /// [`ProfileError::InvalidLength`], [`ProfileError::InvalidLimit`] naming the field,
    /// [`ProfileError::MissingKey`] without a duration and a needed limit, and
    /// [`ProfileError::DurationTooShort`] (saying the shortest duration allowed), and
    /// [`ProfileError::NotRepresentable`] when the duration or a peak would overflow.
    pub fn new(
        order: PolynomialOrder,
        length: f64,
        duration: Option<f64>,
        limits: &CamLimits,
    ) -> Result<Self, ProfileError> {
        let law = match order {
            PolynomialOrder::P345 => Law::P345,
            PolynomialOrder::P4567 => Law::P4567,
        };
        Ok(Self {
            cam: Cam::new(law, length, duration, limits)?,
        })
    }
}

super::impl_profile_via_cam!(Polynomial);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::Profile;

    /// The shortest duration a too-short one is told of is accepted when copied
    /// (found by review: "at least 3.50638258 s", and 3.50638258 was refused, as
    /// the message's nine digits rounded it down); the duration given is printed
    /// with the digits that tell it from that minimum.
    #[test]
    fn the_shortest_duration_said_is_accepted_when_copied() {
        let limits = CamLimits {
            v_max: Some(0.23),
            ..CamLimits::default()
        };
        for length in [0.430_116_263_352_131_8, 1.0, 0.017] {
            let e = Polynomial::new(PolynomialOrder::P345, length, Some(0.01), &limits)
                .unwrap_err()
                .to_string();
            let shortest: f64 = e
                .split("at least ")
                .nth(1)
                .and_then(|r| r.strip_suffix(" s"))
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| panic!("{e}"));
            assert!(
                Polynomial::new(PolynomialOrder::P345, length, Some(shortest), &limits).is_ok(),
                "{e}"
            );
            // Below the true minimum, which the printed one exceeds by at most 5e-9.
            let just_under = shortest * (1.0 - 1e-8);
            let e = Polynomial::new(PolynomialOrder::P345, length, Some(just_under), &limits)
                .unwrap_err()
                .to_string();
            let given = e
                .split("profile.duration = ")
                .nth(1)
                .unwrap()
                .split(" s")
                .next()
                .unwrap();
            assert_ne!(
                format!("{given} s"),
                format!("{} s", crate::math::up(shortest)),
                "{e}"
            );
        }
    }

    #[test]
    fn fastest_duration_for_a_speed_limit() {
        // 3-4-5 over 1.875 m at v_max = 1 m/s, a_max large: T = 1.875·1.875/1 s.
        let limits = CamLimits {
            v_max: Some(1.0),
            a_max: Some(1e6),
            ..CamLimits::default()
        };
        let p = Polynomial::new(PolynomialOrder::P345, 1.875, None, &limits).unwrap();
        assert!((p.duration() - 1.875 * 1.875).abs() < 1e-14);
        assert!((p.peaks().v - 1.0).abs() < 1e-15);
        // the sampled speed at the midpoint is the peak.
        assert!((p.eval(p.duration() / 2.0).v - 1.0).abs() < 1e-14);
        // acceleration-bound: L = 1, a_max = 5.7735…: T = 1.
        let c_a = 10.0 / 3.0 * 3f64.sqrt();
        let limits = CamLimits {
            v_max: Some(1e6),
            a_max: Some(c_a),
            ..CamLimits::default()
        };
        let p = Polynomial::new(PolynomialOrder::P345, 1.0, None, &limits).unwrap();
        assert!((p.duration() - 1.0).abs() < 1e-15);
        let x = 0.5 - 3f64.sqrt() / 6.0;
        assert!((p.eval(x).a - c_a).abs() < 1e-13);
    }

    #[test]
    fn given_duration_is_checked_against_limits() {
        let limits = CamLimits {
            v_max: Some(1.0),
            ..CamLimits::default()
        };
        let p = Polynomial::new(PolynomialOrder::P4567, 1.0, Some(3.0), &limits).unwrap();
        assert_eq!(p.duration(), 3.0);
        let e = Polynomial::new(PolynomialOrder::P4567, 1.0, Some(2.0), &limits).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("profile.duration = 2 s") && msg.contains("2.1875 s"),
            "{msg}"
        );
        let e = Polynomial::new(PolynomialOrder::P345, 1.0, None, &limits).unwrap_err();
        assert!(e.to_string().contains("profile.a_max is required"), "{e}");
    }
}
