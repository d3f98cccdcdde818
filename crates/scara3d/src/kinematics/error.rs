//! The errors of the kinematics domain.

use super::arm::Reach;
use std::fmt;

pub use crate::math::Num;

/// Which singularity a configuration is at or near.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SingularityKind {
    /// The tool point is on the yaw axis (r = 0): the heading θ3 is undefined.
    YawAxis,
    /// The arm is stretched (θ2 − θ1 = 0): the outer boundary of the workspace.
    Stretched,
    /// The arm is folded (θ2 − θ1 = π): the inner boundary of the workspace.
    Folded,
}

impl fmt::Display for SingularityKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SingularityKind::YawAxis => {
                "tool on the yaw axis (|r| is the tool's distance from the axis, in m)"
            }
            SingularityKind::Stretched => "arm stretched (|sin(theta2 - theta1)|, 0 = stretched)",
            SingularityKind::Folded => "arm folded (|sin(theta2 - theta1)|, 0 = folded)",
        })
    }
}

/// A joint-space derivative that a rate limit applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Rate {
    /// Joint velocity, rad/s (`omega`).
    Velocity,
    /// Joint acceleration, rad/s² (`alpha`).
    Acceleration,
    /// Joint jerk, rad/s³ (`jerk`).
    Jerk,
}

impl Rate {
    /// The name used in job files and CSV columns: `omega`, `alpha`, `jerk`.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Rate::Velocity => "omega",
            Rate::Acceleration => "alpha",
            Rate::Jerk => "jerk",
        }
    }

    /// The unit: `rad/s`, `rad/s^2`, `rad/s^3`.
    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            Rate::Velocity => "rad/s",
            Rate::Acceleration => "rad/s^2",
            Rate::Jerk => "rad/s^3",
        }
    }
}

/// Which side of the reachable annulus a point lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// Farther than L1 + L2 from the shoulder (in the arm plane).
    Beyond,
    /// Closer than |L1 − L2| to the shoulder (in the arm plane).
    Inside,
}

/// A reach or a distance beyond this (m) beside one below it reads as millimetres
/// given as metres ([`KinematicsError::Unreachable`]'s hint).
const MM_HINT: f64 = 20.0;

/// Everything the kinematics can refuse. Each message names the field or joint, the
/// value and what would be valid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// An arm parameter is out of its domain (a non-positive or non-finite length, a
    /// non-finite base or tool coordinate, a non-positive rate limit, …).
    #[error("arm.{field} = {value} is invalid: {reason}", value = Num(*value))]
    InvalidArm {
        /// The field, as named in the `[arm]` table (e.g. `l1`, `limits.omega[2]`).
        field: &'static str,
        /// The value given (SI units: m, rad, rad/s, …).
        value: f64,
        /// What would be valid.
        reason: &'static str,
    },
    /// A position-limit range with min > max (or a non-finite bound).
    #[error(
        "arm.{field} = [{min}, {max}] {unit} is invalid: need finite min <= max",
        min = Num(*min),
        max = Num(*max),
        unit = if field.ends_with("_deg") { "deg" } else { "rad" }
    )]
    InvalidRange {
        /// The field, e.g. `limits.theta2` (rad) or `limits.theta2_deg` (degrees).
        field: &'static str,
        /// Lower bound, rad (degrees for a `_deg` field).
        min: f64,
        /// Upper bound, rad (degrees for a `_deg` field).
        max: f64,
    },
    /// A position limit of an elevation (θ1 or θ2) beyond one turn: no such arm
    /// turns a link by more than 2π, so the bounds were most likely degrees given
    /// under a radian key.
    #[error(
        "arm.{field} = [{min}, {max}] {unit} is invalid: theta1 and theta2 are elevations, whose bounds lie within one turn (|bound| <= {turn} {unit}){hint}",
        min = Num(*min),
        max = Num(*max),
        unit = if field.ends_with("_deg") { "deg" } else { "rad" },
        turn = if field.ends_with("_deg") { "360" } else { "6.283185" },
        hint = if field.ends_with("_deg") { "" } else { "; degrees go under the key ending in _deg" }
    )]
    ElevationRange {
        /// The field, e.g. `limits.theta1` (rad) or `limits.theta1_deg` (degrees).
        field: &'static str,
        /// Lower bound, as given.
        min: f64,
        /// Upper bound, as given.
        max: f64,
    },
    /// A position limit of the base (θ3) beyond [`super::YAW_TURNS`] turns either
    /// way: bases with stops turn a few turns at most (a cable's wrap), so the bounds
    /// were most likely degrees given under the radian key (`theta3 = [-170, 170]`
    /// planned a motion of many turns as within its limits; found by review).
    #[error(
        "arm.{field} = [{min}, {max}] {unit} is invalid: the base's bounds lie within {turns} turns either way (|bound| <= {max_bound} {unit}){hint}; a base without stops needs no theta3 limit",
        min = Num(*min),
        max = Num(*max),
        unit = if field.ends_with("_deg") { "deg" } else { "rad" },
        turns = super::YAW_TURNS,
        max_bound = Num(f64::from(super::YAW_TURNS) * if field.ends_with("_deg") { 360.0 } else { std::f64::consts::TAU }),
        hint = if field.ends_with("_deg") { "" } else { "; degrees go under limits.theta3_deg" }
    )]
    YawRange {
        /// The field, `limits.theta3` (rad) or `limits.theta3_deg` (degrees).
        field: &'static str,
        /// Lower bound, as given.
        min: f64,
        /// Upper bound, as given.
        max: f64,
    },
    /// A [`super::SingularityGuard`] threshold that is negative or not finite, or a
    /// `min_elbow` of 1 or more (|sin(θ2 − θ1)| ≤ 1: every pose would be refused).
    #[error("singularity guard {field} = {value} is invalid: need {valid}", value = Num(*value))]
    InvalidGuard {
        /// `min_radius` (m) or `min_elbow`.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What would be valid.
        valid: &'static str,
    },
    /// An input value is NaN or infinite.
    #[error("{field} = {value} is not a finite number; give a finite value")]
    NonFinite {
        /// The input, e.g. `point.x`, `theta2`, `velocity.z`.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// An angle too large to be resolved to the precision the planner needs (its
    /// 2π turns would eat the digits of the angle itself).
    #[error(
        "{field} = {value} rad is too large: |{field}| must be at most {max} rad (about {turns} turns)",
        value = Num(*value),
        max = Num(*max),
        turns = Num((*max / std::f64::consts::TAU).round())
    )]
    AngleTooLarge {
        /// The input, e.g. `theta3_near`.
        field: &'static str,
        /// The value given, rad.
        value: f64,
        /// The largest magnitude accepted, rad.
        max: f64,
    },
    /// A point outside the reachable annulus of the arm on the requested reach.
    #[error(
        "point ({x}, {y}, {z}) is {d} m {where_} of the arm on reach {reach} \
         (|w,dz| must lie in [|L1-L2|, L1+L2] = [{lo}, {hi}] m, it is {dist} m){mm}",
        x = Num(point[0]), y = Num(point[1]), z = Num(point[2]),
        d = Num(*distance_outside),
        where_ = match side { Side::Beyond => "beyond the reach", Side::Inside => "inside the inner limit of the reach" },
        lo = Num(*inner), hi = Num(*outer), dist = Num(*distance),
        // Tens of metres on one side only: millimetres given as metres, most likely
        // (`ik --l1 300 --l2 250` said "49.6 m inside the inner limit"; found by review).
        mm = if (*outer > MM_HINT) != (*distance > MM_HINT) {
            "; lengths and points are in metres (millimetres are 1000 times too large)"
        } else {
            ""
        }
    )]
    Unreachable {
        /// The requested tool point, world frame, m.
        point: [f64; 3],
        /// The reach that was tried.
        reach: Reach,
        /// Which boundary the point lies outside.
        side: Side,
        /// How far outside the annulus the wrist point is, m (> 0).
        distance_outside: f64,
        /// Distance of the wrist point from the shoulder in the arm plane, |w, dz|, m.
        distance: f64,
        /// Inner radius |L1 − L2|, m.
        inner: f64,
        /// Outer radius L1 + L2, m.
        outer: f64,
    },
    /// The configuration is at or too near a singularity for J⁻¹ to be used.
    #[error(
        "configuration is singular: {kind}; {}",
        if *measure == 0.0 {
            "its measure is exactly 0".to_string()
        } else {
            format!("measure {} is below the threshold {}", Num(*measure), Num(*threshold))
        }
    )]
    Singular {
        /// Which singularity.
        kind: SingularityKind,
        /// The measure (|r| in m for the yaw axis, |sin(θ2 − θ1)| for the elbow).
        measure: f64,
        /// The threshold it fell below (same unit as `measure`).
        threshold: f64,
    },
    /// A joint angle outside its position limits (also after any 2π shift).
    #[error(
        "theta{joint} = {v} rad is outside its limits [{lo}, {hi}] rad",
        v = crate::math::apart(*value, if *value < *min { *min } else { *max }),
        lo = Num(*min),
        hi = Num(*max)
    )]
    JointLimit {
        /// The joint, 1..=3.
        joint: u8,
        /// Its angle, rad.
        value: f64,
        /// Lower limit, rad.
        min: f64,
        /// Upper limit, rad.
        max: f64,
    },
    /// A joint rate (velocity, acceleration or jerk) above its limit in magnitude.
    #[error(
        "{key}{joint} = {v} {unit} exceeds its limit |{key}{joint}| <= {m} {unit}",
        key = rate.key(),
        unit = rate.unit(),
        v = Num(*value),
        m = Num(*max)
    )]
    RateLimit {
        /// The joint, 1..=3.
        joint: u8,
        /// Which derivative.
        rate: Rate,
        /// Its value, rad/s^k.
        value: f64,
        /// The limit on its magnitude, rad/s^k.
        max: f64,
    },
    /// A name that is not one of the accepted words (e.g. `elbow = "sideways"`).
    #[error("{field} = {value:?} is not valid; expected {expected}")]
    InvalidName {
        /// The field, e.g. `elbow`.
        field: &'static str,
        /// The text given.
        value: String,
        /// The accepted words.
        expected: &'static str,
    },
    /// Both the radian key and its `_deg` twin were given.
    #[error("arm.limits: give either {key} (rad) or {key}_deg (degrees), not both")]
    ConflictingKeys {
        /// The radian key, e.g. `theta1`.
        key: &'static str,
    },
    /// The arm description could not be parsed (TOML syntax, unknown key, wrong type).
    #[error("{0}")]
    Spec(String),
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A measure of exactly 0 is said to be singular exactly, not "below the
    /// threshold 0" (found by review, with a guard of 0).
    #[test]
    fn a_singular_measure_of_zero_reads_exactly() {
        let e = |measure, threshold| {
            KinematicsError::Singular {
                kind: SingularityKind::YawAxis,
                measure,
                threshold,
            }
            .to_string()
        };
        assert!(
            e(0.0, 0.0).ends_with("; its measure is exactly 0"),
            "{}",
            e(0.0, 0.0)
        );
        assert!(e(0.001, 0.005).ends_with("measure 0.001 is below the threshold 0.005"));
    }

    /// Millimetres given as metres get a hint (the arm or the point tens of metres
    /// across, the other not); a point merely out of reach does not.
    #[test]
    fn millimetres_as_metres_get_a_hint() {
        let e = |distance: f64, inner: f64, outer: f64| {
            KinematicsError::Unreachable {
                point: [distance, 0.0, 0.0],
                reach: Reach::Front,
                side: if distance > outer {
                    Side::Beyond
                } else {
                    Side::Inside
                },
                distance_outside: (distance - outer).max(inner - distance),
                distance,
                inner,
                outer,
            }
            .to_string()
        };
        let hint = "lengths and points are in metres";
        assert!(
            e(0.37, 50.0, 550.0).contains(hint),
            "{}",
            e(0.37, 50.0, 550.0)
        );
        assert!(e(229.0, 0.05, 0.55).contains(hint));
        assert!(!e(2.3, 0.05, 0.55).contains(hint));
        assert!(
            !e(300.0, 50.0, 250.0).contains(hint),
            "a large arm, a point beyond it"
        );
    }
}
