//! Per-joint limits: position range, and maximum |velocity|, |acceleration|, |jerk|.

use super::error::{KinematicsError, Rate};
use crate::math::{Joints, Vec3};
use std::f64::consts::TAU;

/// Joint limits, each optional (`None` = unlimited). Index 0, 1, 2 is joint θ1, θ2, θ3.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointLimits {
    /// Position range `[min, max]` per joint, rad.
    pub position: [Option<[f64; 2]>; 3],
    /// Maximum |q̇| per joint, rad/s.
    pub velocity: [Option<f64>; 3],
    /// Maximum |q̈| per joint, rad/s².
    pub acceleration: [Option<f64>; 3],
    /// Maximum |q⃛| per joint, rad/s³.
    pub jerk: [Option<f64>; 3],
}

const POSITION_FIELDS: [&str; 3] = ["limits.theta1", "limits.theta2", "limits.theta3"];
const RATE_FIELDS: [[&str; 3]; 3] = [
    ["limits.omega[0]", "limits.omega[1]", "limits.omega[2]"],
    ["limits.alpha[0]", "limits.alpha[1]", "limits.alpha[2]"],
    ["limits.jerk[0]", "limits.jerk[1]", "limits.jerk[2]"],
];

impl JointLimits {
    /// Checks that every position range is finite with min ≤ max and every rate limit
    /// is finite and > 0; the error names the key (e.g. `limits.alpha[1]`).
    pub fn validate(&self) -> Result<(), KinematicsError> {
        for (i, range) in self.position.iter().enumerate() {
            if let Some([lo, hi]) = *range
                && !(lo.is_finite() && hi.is_finite() && lo <= hi)
            {
                return Err(KinematicsError::InvalidRange {
                    field: POSITION_FIELDS[i],
                    min: lo,
                    max: hi,
                });
            }
        }
        for (k, rates) in [&self.velocity, &self.acceleration, &self.jerk]
            .into_iter()
            .enumerate()
        {
            for (i, lim) in rates.iter().enumerate() {
                if let Some(v) = *lim
                    && !(v.is_finite() && v > 0.0)
                {
                    return Err(KinematicsError::InvalidArm {
                        field: RATE_FIELDS[k][i],
                        value: v,
                        reason: "need a finite limit > 0 (rad/s, rad/s^2 or rad/s^3)",
                    });
                }
            }
        }
        Ok(())
    }

    /// `q` (rad) with each angle moved by the multiple of 2π (possibly 0) that brings it
    /// into its position range, the smallest such move; the angle is unchanged when it
    /// already fits or the joint has no range. Errors with [`KinematicsError::JointLimit`]
    /// (naming the joint) when no shift fits, [`KinematicsError::AngleTooLarge`] for
    /// an angle that needs one and is beyond [`super::MAX_UNWRAPPED_ANGLE`] (NaN too).
    #[inline]
    pub fn fit_position(&self, q: &Joints) -> Result<Joints, KinematicsError> {
        let mut out = *q;
        for i in 0..3 {
            out[i] = fit_angle(i, q[i], self.position[i])?;
        }
        Ok(out)
    }

    /// Errors when any angle of `q` (rad) lies outside its range, as given (no 2π shift).
    pub fn check_position(&self, q: &Joints) -> Result<(), KinematicsError> {
        for i in 0..3 {
            if let Some([lo, hi]) = self.position[i]
                && !(q[i] >= lo && q[i] <= hi)
            {
                return Err(KinematicsError::JointLimit {
                    joint: i as u8 + 1,
                    value: q[i],
                    min: lo,
                    max: hi,
                });
            }
        }
        Ok(())
    }

    /// Errors with [`KinematicsError::RateLimit`] when |value| of a joint exceeds its
    /// limit for `rate` (`values` in rad/s, rad/s² or rad/s³ to match `rate`).
    pub fn check_rate(&self, rate: Rate, values: &Vec3) -> Result<(), KinematicsError> {
        let lims = match rate {
            Rate::Velocity => &self.velocity,
            Rate::Acceleration => &self.acceleration,
            Rate::Jerk => &self.jerk,
        };
        for i in 0..3 {
            if let Some(m) = lims[i]
                && (values[i].is_nan() || values[i].abs() > m)
            {
                return Err(KinematicsError::RateLimit {
                    joint: i as u8 + 1,
                    rate,
                    value: values[i],
                    max: m,
                });
            }
        }
        Ok(())
    }
}

/// The angle `v + 2πk` in `range` with the smallest |k|.
fn fit_angle(i: usize, v: f64, range: Option<[f64; 2]>) -> Result<f64, KinematicsError> {
    let Some([lo, hi]) = range else {
        return Ok(v);
    };
    if v >= lo && v <= hi {
        return Ok(v);
    }
    // Beyond this the turns eat the angle's digits: 1e17 − 2π·k is rounding noise
    // (found by review: fit_position(1e17) returned 0 as if it fitted).
    if v.is_nan() || v.abs() > super::MAX_UNWRAPPED_ANGLE {
        return Err(KinematicsError::AngleTooLarge {
            field: super::THETA[i],
            value: v,
            max: super::MAX_UNWRAPPED_ANGLE,
        });
    }
    let shifted = if v < lo {
        v + TAU * ((lo - v) / TAU).ceil()
    } else {
        v - TAU * ((v - hi) / TAU).ceil()
    };
    if shifted >= lo && shifted <= hi {
        Ok(shifted)
    } else {
        Err(KinematicsError::JointLimit {
            joint: i as u8 + 1,
            value: v,
            min: lo,
            max: hi,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An angle too large to shift is refused, not folded into the range by
    /// rounding noise (found by review).
    #[test]
    fn fit_refuses_angles_too_large_to_shift() {
        let lim = JointLimits {
            position: [
                Some([-std::f64::consts::PI, std::f64::consts::PI]),
                None,
                None,
            ],
            ..JointLimits::default()
        };
        for v in [1e17, -1e300, 1.000_001e6, f64::NAN] {
            let e = lim.fit_position(&Joints::new(v, 0.0, 0.0)).unwrap_err();
            assert!(
                matches!(
                    e,
                    KinematicsError::AngleTooLarge {
                        field: "theta1",
                        ..
                    }
                ),
                "{v}: {e}"
            );
        }
        // Within the bound: a whole number of turns (to rounding) into the range.
        let q = lim.fit_position(&Joints::new(1e6, 0.0, 0.0)).unwrap();
        let turns = (1e6 - q.x) / std::f64::consts::TAU;
        assert!(
            (turns - turns.round()).abs() < 1e-9 && q.x.abs() <= std::f64::consts::PI,
            "{q:?}"
        );
    }

    #[test]
    fn fit_shifts_by_two_pi_only_when_needed() {
        let lim = JointLimits {
            position: [None, Some([-1.0, 1.0]), Some([3.0, 4.0])],
            ..JointLimits::default()
        };
        // θ3 = −3.0 is outside [3, 4]; −3 + 2π = 3.283… is inside.
        let q = Joints::new(5.0, 0.5, -3.0);
        let f = lim.fit_position(&q).unwrap();
        assert_eq!(f.x, 5.0);
        assert_eq!(f.y, 0.5);
        assert!((f.z - (-3.0 + TAU)).abs() < 1e-15);
        // θ2 = 2 fits no shift of [-1, 1].
        let e = lim.fit_position(&Joints::new(0.0, 2.0, 3.5)).unwrap_err();
        assert!(matches!(e, KinematicsError::JointLimit { joint: 2, .. }));
        assert!(e.to_string().contains("theta2"), "{e}");
    }

    #[test]
    fn validate_names_the_key() {
        let mut lim = JointLimits::default();
        lim.position[0] = Some([1.0, -1.0]);
        let e = lim.validate().unwrap_err();
        assert!(e.to_string().contains("limits.theta1"), "{e}");
        let mut lim = JointLimits::default();
        lim.acceleration[1] = Some(-2.0);
        let e = lim.validate().unwrap_err();
        assert!(e.to_string().contains("limits.alpha[1] = -2"), "{e}");
    }

    #[test]
    fn rate_check_names_joint_and_rate() {
        let lim = JointLimits {
            velocity: [None, None, Some(3.0)],
            ..JointLimits::default()
        };
        assert!(
            lim.check_rate(Rate::Velocity, &Vec3::new(9.0, 9.0, -3.0))
                .is_ok()
        );
        let e = lim
            .check_rate(Rate::Velocity, &Vec3::new(0.0, 0.0, -3.5))
            .unwrap_err();
        assert!(e.to_string().contains("omega3 = -3.5 rad/s"), "{e}");
        assert!(
            lim.check_rate(Rate::Velocity, &Vec3::new(0.0, 0.0, f64::NAN))
                .is_err()
        );
    }
}
