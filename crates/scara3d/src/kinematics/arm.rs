//! The arm model: link lengths, base point, tool offset, joint limits; the branch
//! names; singularity measures and the guard that refuses J⁻¹ near them.

use super::error::{KinematicsError, SingularityKind};
use super::limits::JointLimits;
use crate::math::{Joints, Vec3};
use std::fmt;
use std::str::FromStr;

/// The tool point relative to the wrist, fixed in the arm plane (a level effector):
/// `d_r` m further out radially, `d_z` m higher. Default `(0, 0)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ToolOffset {
    /// Radial offset, m (positive: away from the yaw axis along the arm's heading).
    pub d_r: f64,
    /// Vertical offset, m (positive: up).
    pub d_z: f64,
}

/// A 3D SCARA arm: link 1 (length `l1`) from the shoulder `base`, link 2 (length `l2`)
/// from the elbow, both in a vertical plane that yaws about the vertical axis through
/// `base`; the tool sits at `tool` from the wrist.
///
/// Forward kinematics (angles in rad, lengths in m):
/// `r = l1 cos θ1 + l2 cos θ2 + d_r`, `x = x0 + r sin θ3`, `y = y0 + r cos θ3`,
/// `z = z0 + l1 sin θ1 + l2 sin θ2 + d_z`.
///
/// The kinematics methods take the arm as valid ([`Arm::new`], a job file, or
/// [`Arm::validate`] on one built by hand): they do not re-check it on every call
/// (the IK is a hot path). On an arm that fails `validate` their results are
/// unspecified, except that IK refuses an arm whose reach overflows rather than
/// return NaN, and [`crate::plan::Trajectory::new`] validates its arm.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm {
    /// Length of link 1 (shoulder to elbow), m, > 0.
    pub l1: f64,
    /// Length of link 2 (elbow to wrist), m, > 0.
    pub l2: f64,
    /// Shoulder point `(x0, y0, z0)` in the world frame, m; the yaw axis is vertical
    /// through it.
    pub base: Vec3,
    /// Tool offset from the wrist, m.
    pub tool: ToolOffset,
    /// Per-joint limits (each optional).
    pub limits: JointLimits,
}

impl Default for Arm {
    /// L1 = 0.30 m, L2 = 0.25 m, base at the origin, no tool offset, no limits.
    fn default() -> Self {
        Arm {
            l1: 0.30,
            l2: 0.25,
            base: Vec3::zeros(),
            tool: ToolOffset::default(),
            limits: JointLimits::default(),
        }
    }
}

/// The shortest link length [`Arm::validate`] accepts, m.
pub const MIN_LINK: f64 = 1e-6;
/// The longest link length [`Arm::validate`] accepts, m.
pub const MAX_LINK: f64 = 1e6;

impl Arm {
    /// An arm with links `l1`, `l2` (m), base at the origin, no tool offset and no
    /// limits; errors if a length is not in [[`MIN_LINK`], [`MAX_LINK`]].
    pub fn new(l1: f64, l2: f64) -> Result<Arm, KinematicsError> {
        let arm = Arm {
            l1,
            l2,
            ..Arm::default()
        };
        arm.validate()?;
        Ok(arm)
    }

    /// Checks every field: lengths finite and > 0, base and tool finite, limits valid
    /// (see [`JointLimits::validate`]). The error names the field and its value.
    pub fn validate(&self) -> Result<(), KinematicsError> {
        // Beyond these the IK's fourth powers of the lengths (the factored sine of
        // the elbow) leave the double range; no arm is near them.
        let positive = "need a length in [1e-6, 1e6] m";
        for (field, v) in [("l1", self.l1), ("l2", self.l2)] {
            if !(v.is_finite() && (MIN_LINK..=MAX_LINK).contains(&v)) {
                return Err(KinematicsError::InvalidArm {
                    field,
                    value: v,
                    reason: positive,
                });
            }
        }
        let finite = "need a finite coordinate in m";
        for (field, v) in [
            ("base[0]", self.base.x),
            ("base[1]", self.base.y),
            ("base[2]", self.base.z),
            ("tool[0]", self.tool.d_r),
            ("tool[1]", self.tool.d_z),
        ] {
            if !v.is_finite() {
                return Err(KinematicsError::InvalidArm {
                    field,
                    value: v,
                    reason: finite,
                });
            }
        }
        self.limits.validate()
    }

    /// The branch a configuration `q` (rad) lies on: reach front when the signed radius
    /// r = L1 cos θ1 + L2 cos θ2 + d_r ≥ 0 (the tool is on the heading side of the yaw
    /// axis), else back; elbow down when sin(θ2 − θ1) > 0, else up.
    #[must_use]
    pub fn branch_of(&self, q: &Joints) -> Branch {
        let r = self.l1 * q.x.cos() + self.l2 * q.y.cos() + self.tool.d_r;
        Branch {
            elbow: if (q.y - q.x).sin() > 0.0 {
                Elbow::Down
            } else {
                Elbow::Up
            },
            reach: if r >= 0.0 { Reach::Front } else { Reach::Back },
        }
    }

    /// The singularity measures at `q` (rad): `radius` = |r| (m), `elbow` =
    /// |sin(θ2 − θ1)|. det J = r · L1 · L2 · sin(θ2 − θ1) vanishes when either is 0.
    #[must_use]
    #[inline]
    pub fn singularity(&self, q: &Joints) -> Singularity {
        let t = Trig::new(self, q);
        Singularity {
            radius: t.r.abs(),
            elbow: t.d.abs(),
        }
    }
}

/// Elbow branch: the sign of θ2 − θ1 (the angle of link 2 relative to link 1).
///
/// The name follows the front reach, where "up" puts the elbow above the line from
/// the shoulder to the wrist. On the back reach the arm plane faces the other way, so
/// the same sign (`Up`, θ2 − θ1 < 0) puts the elbow below that line in the world.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Elbow {
    /// θ2 − θ1 < 0 (`"up"`).
    #[default]
    Up,
    /// θ2 − θ1 > 0 (`"down"`).
    Down,
}

/// Reach branch: on which side of the yaw axis the arm works.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Reach {
    /// θ3 = atan2(dx, dy): the arm plane's heading points at the tool (`"front"`).
    #[default]
    Front,
    /// θ3 = atan2(dx, dy) + π: the arm leans back over the yaw axis (`"back"`).
    Back,
}

/// One of the (up to four) inverse-kinematics branches. Default: elbow up, reach front.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Branch {
    /// Elbow up or down.
    pub elbow: Elbow,
    /// Reach front or back.
    pub reach: Reach,
}

impl Branch {
    /// All four branches in the order `solutions()` lists them: (up, front),
    /// (down, front), (up, back), (down, back).
    pub const ALL: [Branch; 4] = [
        Branch {
            elbow: Elbow::Up,
            reach: Reach::Front,
        },
        Branch {
            elbow: Elbow::Down,
            reach: Reach::Front,
        },
        Branch {
            elbow: Elbow::Up,
            reach: Reach::Back,
        },
        Branch {
            elbow: Elbow::Down,
            reach: Reach::Back,
        },
    ];
}

impl fmt::Display for Elbow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Elbow::Up => "up",
            Elbow::Down => "down",
        })
    }
}

impl fmt::Display for Reach {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Reach::Front => "front",
            Reach::Back => "back",
        })
    }
}

impl fmt::Display for Branch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "elbow {}, reach {}", self.elbow, self.reach)
    }
}

impl FromStr for Elbow {
    type Err = KinematicsError;
    /// `"up"` or `"down"` (ASCII case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "up" => Ok(Elbow::Up),
            "down" => Ok(Elbow::Down),
            _ => Err(KinematicsError::InvalidName {
                field: "elbow",
                value: s.to_owned(),
                expected: "\"up\" or \"down\"",
            }),
        }
    }
}

impl FromStr for Reach {
    type Err = KinematicsError;
    /// `"front"` or `"back"` (ASCII case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "front" => Ok(Reach::Front),
            "back" => Ok(Reach::Back),
            _ => Err(KinematicsError::InvalidName {
                field: "reach",
                value: s.to_owned(),
                expected: "\"front\" or \"back\"",
            }),
        }
    }
}

/// How near a configuration is to the two singularities of the arm.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Singularity {
    /// |r|: the tool's distance from the yaw axis, m (0 = on the axis, heading undefined).
    pub radius: f64,
    /// |sin(θ2 − θ1)|, dimensionless (0 = arm stretched or folded).
    pub elbow: f64,
}

/// Thresholds below which J⁻¹ (and so every joint-rate map) is refused with
/// [`KinematicsError::Singular`]. Default: 1e-6 m and 1e-6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularityGuard {
    /// Smallest allowed |r|, m.
    pub min_radius: f64,
    /// Smallest allowed |sin(θ2 − θ1)|.
    pub min_elbow: f64,
}

impl Default for SingularityGuard {
    fn default() -> Self {
        SingularityGuard {
            min_radius: 1e-6,
            min_elbow: 1e-6,
        }
    }
}

impl SingularityGuard {
    /// Checks that both thresholds are finite and ≥ 0, and `min_elbow` < 1 (a
    /// threshold on |sin(θ2 − θ1)| ≤ 1 of 1 or more refuses every pose; found by
    /// review: 5 was accepted, and every sample then broke it).
    pub fn validate(&self) -> Result<(), KinematicsError> {
        if !(self.min_radius.is_finite() && self.min_radius >= 0.0) {
            return Err(KinematicsError::InvalidGuard {
                field: "min_radius",
                value: self.min_radius,
                valid: "a finite distance >= 0 (m)",
            });
        }
        if !(self.min_elbow >= 0.0 && self.min_elbow < 1.0) {
            return Err(KinematicsError::InvalidGuard {
                field: "min_elbow",
                value: self.min_elbow,
                valid: "a threshold on |sin(theta2 - theta1)| in [0, 1)",
            });
        }
        Ok(())
    }

    /// Errors with the nearer-than-allowed singularity (radius checked first); the
    /// comparison is `measure < threshold`, so NaN measures are refused too.
    #[inline]
    pub fn check(&self, s: &Singularity) -> Result<(), KinematicsError> {
        self.check_raw(s.radius, s.elbow, 1.0)
    }

    /// `radius` = |r| m, `elbow` = |D|, `cos_rel` = cos(θ2 − θ1) (its sign tells
    /// stretched from folded).
    #[inline]
    pub(super) fn check_raw(
        &self,
        radius: f64,
        elbow: f64,
        cos_rel: f64,
    ) -> Result<(), KinematicsError> {
        if radius.is_nan() || radius < self.min_radius || radius == 0.0 {
            return Err(KinematicsError::Singular {
                kind: SingularityKind::YawAxis,
                measure: radius,
                threshold: self.min_radius,
            });
        }
        if elbow.is_nan() || elbow < self.min_elbow || elbow == 0.0 {
            return Err(KinematicsError::Singular {
                kind: if cos_rel >= 0.0 {
                    SingularityKind::Stretched
                } else {
                    SingularityKind::Folded
                },
                measure: elbow,
                threshold: self.min_elbow,
            });
        }
        Ok(())
    }
}

/// Sines, cosines and the two singular factors of one configuration, computed once and
/// shared by J, J⁻¹, J̇ and the differential maps (the `f64` instance of the kernels'
/// [`super::lanes::TrigL`]).
pub(super) type Trig = super::lanes::TrigL<f64>;

impl Trig {
    #[inline(always)]
    pub(super) fn new(arm: &Arm, q: &Joints) -> Trig {
        Trig::from_parts(arm, super::trig::sin_cos3(q.x, q.y, q.z))
    }
}

impl<'de> serde::Deserialize<'de> for Elbow {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        crate::serde_names::one_of(d, &["up", "down"], &[Elbow::Up, Elbow::Down])
    }
}

impl<'de> serde::Deserialize<'de> for Reach {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        crate::serde_names::one_of(d, &["front", "back"], &[Reach::Front, Reach::Back])
    }
}
