//! The arm's geometry as the plot needs it: the points of its links at given joint
//! angles.

use super::{PlotError, option_error};

/// Link lengths and offsets of the arm, enough to draw it.
///
/// The frame is DESIGN.md's: z up, θ1 and θ2 elevations above the horizontal (θ2
/// absolute), θ3 the heading of the arm plane measured from +y toward +x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmGeometry {
    /// Length of link 1 (shoulder to elbow), m; > 0.
    pub l1: f64,
    /// Length of link 2 (elbow to wrist), m; > 0.
    pub l2: f64,
    /// The shoulder point `(x0, y0, z0)` on the yaw axis, m.
    pub base: [f64; 3],
    /// Tool offset `[d_r, d_z]`, m: the tool sits `d_r` further out radially and
    /// `d_z` higher than the wrist.
    pub tool: [f64; 2],
}

impl Default for ArmGeometry {
    /// The paper's kind of arm: L1 = 0.30 m, L2 = 0.25 m, base at the origin, no tool
    /// offset.
    fn default() -> Self {
        ArmGeometry {
            l1: 0.30,
            l2: 0.25,
            base: [0.0; 3],
            tool: [0.0; 2],
        }
    }
}

impl From<&crate::kinematics::Arm> for ArmGeometry {
    /// The link lengths, base and tool offset of an arm (its limits go to
    /// [`PlotLimits`](super::PlotLimits)).
    fn from(arm: &crate::kinematics::Arm) -> Self {
        ArmGeometry {
            l1: arm.l1,
            l2: arm.l2,
            base: [arm.base.x, arm.base.y, arm.base.z],
            tool: [arm.tool.d_r, arm.tool.d_z],
        }
    }
}

/// The points of the arm at one set of joint angles, m, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmPose {
    /// The shoulder point (the base), m.
    pub base: [f64; 3],
    /// The elbow (end of link 1), m.
    pub elbow: [f64; 3],
    /// The wrist (end of link 2), m.
    pub wrist: [f64; 3],
    /// The tool point (wrist plus the tool offset), m.
    pub tool: [f64; 3],
}

impl ArmGeometry {
    /// Checks that the lengths are finite and > 0 and the offsets finite.
    pub fn validate(&self) -> Result<(), PlotError> {
        for (field, v) in [("arm.l1", self.l1), ("arm.l2", self.l2)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(option_error(
                    field.to_string(),
                    v.to_string(),
                    "must be a finite length > 0 (m)",
                ));
            }
        }
        let offsets = [
            ("arm.base[0]", self.base[0]),
            ("arm.base[1]", self.base[1]),
            ("arm.base[2]", self.base[2]),
            ("arm.tool[0] (d_r)", self.tool[0]),
            ("arm.tool[1] (d_z)", self.tool[1]),
        ];
        for (field, v) in offsets {
            if !v.is_finite() {
                return Err(option_error(
                    field.to_string(),
                    v.to_string(),
                    "must be finite (m)",
                ));
            }
        }
        Ok(())
    }

    /// The arm's points at joint angles `theta = [θ1, θ2, θ3]` (rad):
    /// elbow = base + L1 (cos θ1 sin θ3, cos θ1 cos θ3, sin θ1),
    /// wrist = elbow + L2 (cos θ2 sin θ3, cos θ2 cos θ3, sin θ2),
    /// tool = wrist + (d_r sin θ3, d_r cos θ3, d_z).
    #[must_use]
    pub fn pose(&self, theta: [f64; 3]) -> ArmPose {
        let (s1, c1) = theta[0].sin_cos();
        let (s2, c2) = theta[1].sin_cos();
        let (s3, c3) = theta[2].sin_cos();
        let b = self.base;
        let elbow = [
            b[0] + self.l1 * c1 * s3,
            b[1] + self.l1 * c1 * c3,
            b[2] + self.l1 * s1,
        ];
        let wrist = [
            elbow[0] + self.l2 * c2 * s3,
            elbow[1] + self.l2 * c2 * c3,
            elbow[2] + self.l2 * s2,
        ];
        let [d_r, d_z] = self.tool;
        let tool = [wrist[0] + d_r * s3, wrist[1] + d_r * c3, wrist[2] + d_z];
        ArmPose {
            base: b,
            elbow,
            wrist,
            tool,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }
    fn norm(a: [f64; 3]) -> f64 {
        (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
    }
    /// Elevation above the horizontal and heading from +y toward +x of a segment.
    fn elevation_heading(d: [f64; 3]) -> (f64, f64) {
        (d[2].atan2(d[0].hypot(d[1])), d[0].atan2(d[1]))
    }

    /// Invariants, independent of the formula: link lengths, each link's elevation
    /// equals its (absolute) joint angle, the heading equals θ3, and the tool offset is
    /// radial and vertical.
    #[test]
    fn pose_has_link_lengths_elevations_and_heading() {
        let arm = ArmGeometry {
            l1: 0.3,
            l2: 0.25,
            base: [0.1, -0.2, 0.05],
            tool: [0.04, -0.03],
        };
        for &theta in &[
            [0.3, -0.4, 0.7],
            [1.2, 0.1, -2.5],
            [-0.5, -1.0, 3.0],
            [0.0, 0.0, 0.0],
        ] {
            let p = arm.pose(theta);
            let d1 = sub(p.elbow, p.base);
            let d2 = sub(p.wrist, p.elbow);
            assert!((norm(d1) - arm.l1).abs() < 1e-15);
            assert!((norm(d2) - arm.l2).abs() < 1e-15);
            let (e1, h1) = elevation_heading(d1);
            let (e2, h2) = elevation_heading(d2);
            assert!((e1 - theta[0]).abs() < 1e-12, "{e1} vs {}", theta[0]);
            assert!((e2 - theta[1]).abs() < 1e-12);
            let wrap = |a: f64| (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU);
            assert!((wrap(h1) - wrap(theta[2])).abs() < 1e-12);
            assert!((wrap(h2) - wrap(theta[2])).abs() < 1e-12);
            let dt = sub(p.tool, p.wrist);
            assert!((dt[2] - arm.tool[1]).abs() < 1e-15);
            assert!((dt[0].hypot(dt[1]) - arm.tool[0].abs()).abs() < 1e-15);
        }
    }

    /// The tool point matches DESIGN.md's forward kinematics written as r, x, y, z.
    #[test]
    fn tool_matches_design_fk() {
        let arm = ArmGeometry {
            l1: 0.3,
            l2: 0.25,
            base: [0.0, 0.1, 0.2],
            tool: [0.02, 0.01],
        };
        let q = [0.4_f64, -0.3_f64, 1.1_f64];
        let r = arm.l1 * q[0].cos() + arm.l2 * q[1].cos() + arm.tool[0];
        let expect = [
            arm.base[0] + r * q[2].sin(),
            arm.base[1] + r * q[2].cos(),
            arm.base[2] + arm.l1 * q[0].sin() + arm.l2 * q[1].sin() + arm.tool[1],
        ];
        let got = arm.pose(q).tool;
        assert!(norm(sub(got, expect)) < 1e-15);
    }

    /// The tool point equals the kinematics module's forward kinematics (written
    /// separately) for an arm converted with `From<&Arm>`.
    #[test]
    fn tool_matches_kinematics_forward() {
        let arm = crate::kinematics::Arm {
            l1: 0.32,
            l2: 0.21,
            base: crate::Vec3::new(0.05, -0.1, 0.2),
            tool: crate::kinematics::ToolOffset {
                d_r: 0.03,
                d_z: -0.04,
            },
            ..crate::kinematics::Arm::default()
        };
        let g = ArmGeometry::from(&arm);
        for q in [[0.4, -0.3, 1.1], [1.3, 0.9, -2.9], [-0.7, -1.4, 0.0]] {
            let want = arm.forward(&crate::Vec3::new(q[0], q[1], q[2]));
            let got = g.pose(q).tool;
            assert!(norm(sub(got, [want.x, want.y, want.z])) < 1e-15, "{q:?}");
        }
    }

    #[test]
    fn validate_rejects_bad_lengths() {
        let bad = ArmGeometry {
            l1: 0.0,
            ..ArmGeometry::default()
        };
        let msg = bad.validate().unwrap_err().to_string();
        assert!(msg.contains("arm.l1"), "{msg}");
        let nan = ArmGeometry {
            tool: [f64::NAN, 0.0],
            ..ArmGeometry::default()
        };
        assert!(nan.validate().is_err());
        assert!(ArmGeometry::default().validate().is_ok());
    }
}
