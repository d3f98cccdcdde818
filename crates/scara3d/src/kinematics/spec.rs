//! The `[arm]` table of a job file (serde), and its conversion to an [`Arm`].
//!
//! ```toml
//! [arm]
//! l1 = 0.30                 # m
//! l2 = 0.25                 # m
//! base = [0.0, 0.0, 0.0]    # optional, shoulder point, m
//! tool = [0.0, 0.0]         # optional, [d_r, d_z], m
//! elbow = "up"              # optional, "up" (θ2 − θ1 < 0) | "down"
//! reach = "front"           # optional, "front" | "back"
//! [arm.limits]              # optional, every key optional
//! theta1 = [-1.5, 1.5]      # rad; or theta1_deg = [-85, 85]; likewise theta2, theta3
//! omega = [2.0, 2.0, 3.0]   # max |joint velocity|, rad/s (or omega_deg, deg/s)
//! alpha = [10.0, 10.0, 15.0]# max |joint acceleration|, rad/s² (or alpha_deg)
//! jerk = [200.0, 200.0, 300.0] # max |joint jerk|, rad/s³ (or jerk_deg)
//! ```

use super::arm::{Arm, Branch, Elbow, Reach, ToolOffset};
use super::error::KinematicsError;
use super::limits::JointLimits;
use crate::math::Vec3;

/// The `[arm]` table: link lengths (m), optional base point and tool offset (m),
/// optional branch and limits. Unknown keys are rejected.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the [arm] table (l1, l2; optional base, tool, elbow, reach, limits)"
)]
pub struct ArmSpec {
    /// Link 1 length, m.
    pub l1: f64,
    /// Link 2 length, m.
    pub l2: f64,
    /// Shoulder point `[x0, y0, z0]`, m (default origin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub base: Option<[f64; 3]>,
    /// Tool offset `[d_r, d_z]`, m (default `[0, 0]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub tool: Option<[f64; 2]>,
    /// Elbow branch (default up).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elbow: Option<Elbow>,
    /// Reach branch (default front).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reach: Option<Reach>,
    /// Joint limits (default none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsSpec>,
}

impl Default for ArmSpec {
    /// The default arm: l1 = 0.30 m, l2 = 0.25 m, nothing else given.
    fn default() -> Self {
        ArmSpec {
            l1: 0.30,
            l2: 0.25,
            base: None,
            tool: None,
            elbow: None,
            reach: None,
            limits: None,
        }
    }
}

/// The `[arm.limits]` table. Position ranges `[min, max]` in rad (`thetaN`) or degrees
/// (`thetaN_deg`); rate limits as 3-element arrays of max |rate| per joint, in rad/s^k
/// (`omega`, `alpha`, `jerk`) or deg/s^k (`…_deg`). Giving a key and its `_deg` twin
/// is an error. Unknown keys are rejected.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a table of joint limits ([arm.limits]: theta1..theta3, omega, alpha, jerk)"
)]
pub struct LimitsSpec {
    /// θ1 range, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub theta1: Option<[f64; 2]>,
    /// θ2 range, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub theta2: Option<[f64; 2]>,
    /// θ3 range, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub theta3: Option<[f64; 2]>,
    /// θ1 range, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub theta1_deg: Option<[f64; 2]>,
    /// θ2 range, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub theta2_deg: Option<[f64; 2]>,
    /// θ3 range, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub theta3_deg: Option<[f64; 2]>,
    /// Max |joint velocity| per joint, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub omega: Option<[f64; 3]>,
    /// Max |joint acceleration| per joint, rad/s².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub alpha: Option<[f64; 3]>,
    /// Max |joint jerk| per joint, rad/s³.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub jerk: Option<[f64; 3]>,
    /// Max |joint velocity| per joint, deg/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub omega_deg: Option<[f64; 3]>,
    /// Max |joint acceleration| per joint, deg/s².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub alpha_deg: Option<[f64; 3]>,
    /// Max |joint jerk| per joint, deg/s³.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::serde_arrays::option")]
    pub jerk_deg: Option<[f64; 3]>,
}

/// The `_deg` rate keys per rate (omega, alpha, jerk) and joint, for messages.
const DEG_RATE_FIELDS: [[&str; 3]; 3] = [
    [
        "limits.omega_deg[0]",
        "limits.omega_deg[1]",
        "limits.omega_deg[2]",
    ],
    [
        "limits.alpha_deg[0]",
        "limits.alpha_deg[1]",
        "limits.alpha_deg[2]",
    ],
    [
        "limits.jerk_deg[0]",
        "limits.jerk_deg[1]",
        "limits.jerk_deg[2]",
    ],
];

fn pick<const N: usize>(
    key: &'static str,
    rad: Option<[f64; N]>,
    deg: Option<[f64; N]>,
) -> Result<Option<[f64; N]>, KinematicsError> {
    match (rad, deg) {
        (Some(_), Some(_)) => Err(KinematicsError::ConflictingKeys { key }),
        (Some(r), None) => Ok(Some(r)),
        (None, Some(d)) => Ok(Some(d.map(f64::to_radians))),
        (None, None) => Ok(None),
    }
}

/// The most turns either way a job's base (θ3) limits may reach: `theta3` within
/// ±4·2π rad (±25.13 rad), `theta3_deg` within ±1440°. A base with stops turns a
/// few turns at most; beyond, the bounds were most likely degrees under the radian
/// key. (Limits built in code, [`JointLimits`], take any range.)
pub const YAW_TURNS: u32 = 4;

impl LimitsSpec {
    /// The limits in SI units (degrees converted to radians), validated.
    pub fn build(&self) -> Result<JointLimits, KinematicsError> {
        // Values given in degrees are checked as written, so that a message names the
        // key the user wrote and shows the degrees, not their conversion to radians.
        for (field, deg) in [
            ("limits.theta1_deg", self.theta1_deg),
            ("limits.theta2_deg", self.theta2_deg),
            ("limits.theta3_deg", self.theta3_deg),
        ] {
            if let Some([lo, hi]) = deg
                && !(lo.is_finite() && hi.is_finite() && lo <= hi)
            {
                return Err(KinematicsError::InvalidRange {
                    field,
                    min: lo,
                    max: hi,
                });
            }
        }
        // An elevation's range beyond one turn: degrees under a radian key
        // (`theta1 = [-10, 120]`), found by review.
        for (field, range, turn) in [
            ("limits.theta1", self.theta1, std::f64::consts::TAU),
            ("limits.theta2", self.theta2, std::f64::consts::TAU),
            ("limits.theta1_deg", self.theta1_deg, 360.0),
            ("limits.theta2_deg", self.theta2_deg, 360.0),
        ] {
            if let Some([lo, hi]) = range
                && lo.is_finite()
                && hi.is_finite()
                && lo.abs().max(hi.abs()) > turn
            {
                return Err(KinematicsError::ElevationRange {
                    field,
                    min: lo,
                    max: hi,
                });
            }
        }
        // The base's beyond YAW_TURNS turns: degrees under the radian key
        // (`theta3 = [-170, 170]`, 27 turns), found by review.
        let yaw_turns = f64::from(YAW_TURNS);
        // (Both keys given: the conflict is the error, below.)
        let both = self.theta3.is_some() && self.theta3_deg.is_some();
        for (field, range, turn) in [
            (
                "limits.theta3",
                self.theta3.filter(|_| !both),
                std::f64::consts::TAU,
            ),
            (
                "limits.theta3_deg",
                self.theta3_deg.filter(|_| !both),
                360.0,
            ),
        ] {
            if let Some([lo, hi]) = range
                && lo.is_finite()
                && hi.is_finite()
                && lo.abs().max(hi.abs()) > yaw_turns * turn
            {
                return Err(KinematicsError::YawRange {
                    field,
                    min: lo,
                    max: hi,
                });
            }
        }
        for (k, deg) in [self.omega_deg, self.alpha_deg, self.jerk_deg]
            .into_iter()
            .enumerate()
        {
            for (i, v) in deg.into_iter().flatten().enumerate() {
                if !(v.is_finite() && v > 0.0) {
                    return Err(KinematicsError::InvalidArm {
                        field: DEG_RATE_FIELDS[k][i],
                        value: v,
                        reason: "need a finite limit > 0 (deg/s, deg/s^2 or deg/s^3)",
                    });
                }
            }
        }
        let pos = [
            pick("theta1", self.theta1, self.theta1_deg)?,
            pick("theta2", self.theta2, self.theta2_deg)?,
            pick("theta3", self.theta3, self.theta3_deg)?,
        ];
        let split = |v: Option<[f64; 3]>| match v {
            Some(a) => a.map(Some),
            None => [None; 3],
        };
        let limits = JointLimits {
            position: pos,
            velocity: split(pick("omega", self.omega, self.omega_deg)?),
            acceleration: split(pick("alpha", self.alpha, self.alpha_deg)?),
            jerk: split(pick("jerk", self.jerk, self.jerk_deg)?),
        };
        limits.validate()?;
        Ok(limits)
    }
}

impl ArmSpec {
    /// The validated arm and the branch (defaults: elbow up, reach front).
    pub fn build(&self) -> Result<(Arm, Branch), KinematicsError> {
        let base = self.base.unwrap_or([0.0; 3]);
        let [d_r, d_z] = self.tool.unwrap_or([0.0; 2]);
        let arm = Arm {
            l1: self.l1,
            l2: self.l2,
            base: Vec3::new(base[0], base[1], base[2]),
            tool: ToolOffset { d_r, d_z },
            limits: match &self.limits {
                Some(l) => l.build()?,
                None => JointLimits::default(),
            },
        };
        arm.validate()?;
        Ok((
            arm,
            Branch {
                elbow: self.elbow.unwrap_or_default(),
                reach: self.reach.unwrap_or_default(),
            },
        ))
    }
}

/// A TOML document with an `[arm]` table; every other table is ignored (so a whole
/// job file works).
#[derive(serde::Deserialize)]
struct ArmFile {
    arm: ArmSpec,
}

/// The arm and branch from the `[arm]` table of a TOML document (a job file or a file
/// with only `[arm]`). Errors are one line: [`KinematicsError::Spec`] for TOML syntax,
/// unknown keys, missing or mistyped values (with the line number), else the
/// validation error of [`ArmSpec::build`].
pub fn arm_from_toml(text: &str) -> Result<(Arm, Branch), KinematicsError> {
    let file: ArmFile = toml::from_str(text).map_err(|e| {
        KinematicsError::Spec(format!(
            "[arm]: {}",
            crate::error::toml_error_line(text, &e)
        ))
    })?;
    file.arm.build()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deg_keys_convert_to_radians() {
        let (arm, branch) = arm_from_toml(
            "[arm]\nl1 = 0.4\nl2 = 0.3\nelbow = \"down\"\nreach = \"back\"\n\
             [arm.limits]\ntheta1_deg = [-90, 45]\nomega_deg = [180, 90, 360]\n\
             theta3 = [-3, 3]\n[path]\ntype = \"line\"\n",
        )
        .unwrap();
        assert_eq!(branch.elbow, Elbow::Down);
        assert_eq!(branch.reach, Reach::Back);
        let p = arm.limits.position[0].unwrap();
        assert!((p[0] + std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((p[1] - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert_eq!(arm.limits.position[2], Some([-3.0, 3.0]));
        assert!((arm.limits.velocity[0].unwrap() - std::f64::consts::PI).abs() < 1e-15);
        assert!((arm.limits.velocity[2].unwrap() - 2.0 * std::f64::consts::PI).abs() < 1e-15);
    }

    /// Degrees under a radian key (`theta1 = [-10, 120]`) were accepted as limits
    /// that no elevation reaches (found by review): θ1 and θ2 bounds beyond one turn
    /// are refused naming the key, the values and the `_deg` key; one turn itself,
    /// θ3 (a base may turn many times) and the same numbers as degrees are kept.
    #[test]
    fn elevation_limits_beyond_one_turn_are_refused() {
        let arm = |limits: &str| {
            arm_from_toml(&format!(
                "[arm]\nl1 = 0.3\nl2 = 0.2\n[arm.limits]\n{limits}\n"
            ))
        };
        for (limits, field, unit) in [
            (
                "theta1 = [-10, 120]",
                "limits.theta1 = [-10, 120] rad",
                "6.283185 rad",
            ),
            (
                "theta2 = [-7, 1]",
                "limits.theta2 = [-7, 1] rad",
                "6.283185 rad",
            ),
            (
                "theta2_deg = [-30, 400]",
                "limits.theta2_deg = [-30, 400] deg",
                "360 deg",
            ),
        ] {
            let e = arm(limits).unwrap_err().to_string();
            assert!(e.contains(field) && e.contains(unit), "{e}");
            assert!(e.contains("_deg"), "{e}");
        }
        let tau = std::f64::consts::TAU;
        for limits in [
            format!("theta1 = [{}, {tau}]", -tau),
            "theta3 = [-10, 25]".into(),
            format!("theta3 = [{}, {}]", -4.0 * tau, 4.0 * tau),
            "theta3_deg = [-1440, 1440]".into(),
            "theta1_deg = [-10, 120]".into(),
        ] {
            assert!(arm(&limits).is_ok(), "{limits}");
        }
        // The base's bounds beyond four turns: degrees under the radian key.
        for (limits, field, bound) in [
            (
                "theta3 = [-170, 170]",
                "limits.theta3 = [-170, 170] rad",
                "25.1327412 rad",
            ),
            (
                "theta3 = [-10, 120]",
                "limits.theta3 = [-10, 120] rad",
                "25.1327412 rad",
            ),
            (
                "theta3 = [-25.2, 0]",
                "limits.theta3 = [-25.2, 0] rad",
                "25.1327412 rad",
            ),
            (
                "theta3_deg = [0, 1441]",
                "limits.theta3_deg = [0, 1441] deg",
                "1440 deg",
            ),
        ] {
            let e = arm(limits).unwrap_err().to_string();
            assert!(e.contains(field) && e.contains(bound), "{e}");
            assert!(e.contains("4 turns") && e.contains("without stops"), "{e}");
            assert_eq!(
                e.contains("degrees go under limits.theta3_deg"),
                !field.contains("_deg"),
                "{e}"
            );
        }
        // Both keys given: the conflict is the error.
        let e = arm("theta3 = [-170, 170]\ntheta3_deg = [-170, 170]")
            .unwrap_err()
            .to_string();
        assert!(e.contains("either theta3 (rad) or theta3_deg"), "{e}");
    }

    #[test]
    fn errors_name_the_key() {
        let e = arm_from_toml("[arm]\nl1 = 0.3\nl2 = 0.2\nlength = 3\n").unwrap_err();
        assert!(e.to_string().contains("length"), "{e}");
        assert!(
            e.to_string()
                .contains("line 4, column 1: unknown field `length`")
                && e.to_string().ends_with("(in `length = 3`)"),
            "{e}"
        );
        assert!(!e.to_string().contains('\n'), "{e}");
        let e = arm_from_toml(
            "[arm]\nl1 = 0.3\nl2 = 0.2\n[arm.limits]\ntheta2 = [0, 1]\ntheta2_deg = [0, 1]\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("theta2_deg"), "{e}");
        let e = arm_from_toml("[arm]\nl1 = 0.0\nl2 = 0.2\n").unwrap_err();
        assert!(e.to_string().contains("arm.l1 = 0"), "{e}");
        let e = arm_from_toml("[arm]\nl1 = 0.3\nl2 = 0.2\nelbow = \"left\"\n").unwrap_err();
        assert!(e.to_string().contains("left"), "{e}");
        let e = arm_from_toml("[path]\ntype = \"line\"\n").unwrap_err();
        assert!(e.to_string().contains("arm"), "{e}");
    }
}
