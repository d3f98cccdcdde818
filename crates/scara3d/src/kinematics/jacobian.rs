//! The Jacobian J = ∂p/∂q, det J, J⁻¹ in closed form, J̇, and the forward
//! differential map (joint state → Cartesian state).
//!
//! With S_i = sin θ_i, C_i = cos θ_i, r = L1 C1 + L2 C2 + d_r and D = sin(θ2 − θ1):
//!
//! ```text
//! J = [ -L1 S3 S1   -L2 S3 S2    C3 r ]      det J = r L1 L2 D
//!     [ -L1 C3 S1   -L2 C3 S2   -S3 r ]
//!     [  L1 C1       L2 C2       0    ]
//!
//! J⁻¹ = [  S3 C2 / (L1 D)    C3 C2 / (L1 D)    S2 / (L1 D) ]
//!       [ -S3 C1 / (L2 D)   -C3 C1 / (L2 D)   -S1 / (L2 D) ]
//!       [  C3 / r           -S3 / r            0           ]
//!
//! J̇ = [ -L1 C3 S1 θ̇3 - L1 S3 C1 θ̇1   -L2 C3 S2 θ̇3 - L2 S3 C2 θ̇2   -L1 C3 S1 θ̇1 - L2 C3 S2 θ̇2 - S3 r θ̇3 ]
//!     [  L1 S3 S1 θ̇3 - L1 C3 C1 θ̇1    L2 S3 S2 θ̇3 - L2 C3 C2 θ̇2    L1 S3 S1 θ̇1 + L2 S3 S2 θ̇2 - C3 r θ̇3 ]
//!     [ -L1 S1 θ̇1                     -L2 S2 θ̇2                     0                                   ]
//! ```
//!
//! Row 2, column 2 of J̇ is `L2 S3 S2 θ̇3 − L2 C3 C2 θ̇2`: the paper's eq. 23 prints L1
//! in the second term, a misprint (d/dt of −L2 C3 S2 has only L2 in it).

use super::arm::{Arm, SingularityGuard, Trig};
use super::error::KinematicsError;
use super::lanes::{j_entries, jinv_entries, point_from, third_order_arm};
use crate::math::{CartesianState, JointState, Joints, Mat3, Vec3};

/// J from shared trig, m/rad.
#[inline]
pub(super) fn j_from(arm: &Arm, t: &Trig) -> Mat3 {
    Mat3::from_row_slice(&j_entries(arm, t))
}

/// J⁻¹ from shared trig (caller has checked r ≠ 0, D ≠ 0), rad/m.
#[inline]
pub(super) fn jinv_from(arm: &Arm, t: &Trig) -> Mat3 {
    Mat3::from_row_slice(&jinv_entries(arm, t))
}

/// J̇ from shared trig and q̇ (rad/s), m/(rad·s).
#[inline]
pub(super) fn jdot_from(arm: &Arm, t: &Trig, qd: &Vec3) -> Mat3 {
    let (l1, l2) = (arm.l1, arm.l2);
    let (w1, w2, w3) = (qd.x, qd.y, qd.z);
    let (s1, c1, s2, c2, s3, c3, r) = (t.s1, t.c1, t.s2, t.c2, t.s3, t.c3, t.r);
    Mat3::new(
        -l1 * c3 * s1 * w3 - l1 * s3 * c1 * w1,
        -l2 * c3 * s2 * w3 - l2 * s3 * c2 * w2,
        -l1 * c3 * s1 * w1 - l2 * c3 * s2 * w2 - s3 * r * w3,
        l1 * s3 * s1 * w3 - l1 * c3 * c1 * w1,
        l2 * s3 * s2 * w3 - l2 * c3 * c2 * w2,
        l1 * s3 * s1 * w1 + l2 * s3 * s2 * w2 - c3 * r * w3,
        -l1 * s1 * w1,
        -l2 * s2 * w2,
        0.0,
    )
}

/// c = 2 J̇ q̈ + J̈ q̇ (m/s³) in the world frame, so that p⃛ = J q⃛ + c; derivation in
/// [`Arm::inverse_state`].
#[inline]
pub(super) fn third_order_term(arm: &Arm, t: &Trig, qd: &Vec3, qdd: &Vec3) -> Vec3 {
    let [cu, ce, cz] = third_order_arm(arm, t, &[qd.x, qd.y, qd.z], &[qdd.x, qdd.y, qdd.z]);
    Vec3::new(cu * t.s3 + ce * t.c3, cu * t.c3 - ce * t.s3, cz)
}

/// The tool point, J and J⁻¹ of one configuration, from one set of sines and
/// cosines (see [`Arm::pose_jacobian`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoseJacobian {
    /// The tool point FK(q), world frame, m.
    pub p: Vec3,
    /// J = ∂p/∂q, m/rad.
    pub j: Mat3,
    /// J⁻¹, rad/m.
    pub j_inv: Mat3,
}

impl Arm {
    /// FK, J and J⁻¹ at `q` (rad) together: the same values as [`Arm::forward`],
    /// [`Arm::jacobian`] and [`Arm::jacobian_inverse_guarded`], for the price of one
    /// sine and cosine per joint instead of three. No allocation.
    ///
    /// Errors: [`KinematicsError::NonFinite`] for a NaN/∞ angle,
    /// [`KinematicsError::Singular`] when `guard` refuses J⁻¹.
    #[inline]
    pub fn pose_jacobian(
        &self,
        q: &Joints,
        guard: &SingularityGuard,
    ) -> Result<PoseJacobian, KinematicsError> {
        check_joints(q)?;
        let t = Trig::new(self, q);
        guard.check_raw(t.r.abs(), t.d.abs(), t.cd)?;
        Ok(PoseJacobian {
            p: Vec3::from(point_from(self, &t)),
            j: j_from(self, &t),
            j_inv: jinv_from(self, &t),
        })
    }

    /// The Jacobian J = ∂p/∂q at `q` (rad), m/rad, so that ṗ = J q̇ (module doc).
    #[inline]
    #[must_use]
    pub fn jacobian(&self, q: &Joints) -> Mat3 {
        j_from(self, &Trig::new(self, q))
    }

    /// det J = r · L1 · L2 · sin(θ2 − θ1), m³/rad³; zero on the yaw axis (r = 0) and
    /// with the arm stretched or folded.
    #[inline]
    #[must_use]
    pub fn jacobian_det(&self, q: &Joints) -> f64 {
        let t = Trig::new(self, q);
        t.r * self.l1 * self.l2 * t.d
    }

    /// J⁻¹ in closed form (module doc), rad/m, refused with
    /// [`KinematicsError::Singular`] when the default [`SingularityGuard`] fails.
    #[inline]
    pub fn jacobian_inverse(&self, q: &Joints) -> Result<Mat3, KinematicsError> {
        self.jacobian_inverse_guarded(q, &SingularityGuard::default())
    }

    /// J⁻¹ (rad/m) with explicit singularity thresholds.
    #[inline]
    pub fn jacobian_inverse_guarded(
        &self,
        q: &Joints,
        guard: &SingularityGuard,
    ) -> Result<Mat3, KinematicsError> {
        check_joints(q)?;
        let t = Trig::new(self, q);
        guard.check_raw(t.r.abs(), t.d.abs(), t.cd)?;
        Ok(jinv_from(self, &t))
    }

    /// J̇ = dJ/dt at `q` (rad) moving with `qd` = q̇ (rad/s), m/(rad·s) (module doc; row
    /// 2, column 2 corrected from the paper).
    #[inline]
    #[must_use]
    pub fn jacobian_dot(&self, q: &Joints, qd: &Vec3) -> Mat3 {
        jdot_from(self, &Trig::new(self, q), qd)
    }

    /// The Cartesian state of the tool for a joint state: p = FK(q), ṗ = J q̇,
    /// p̈ = J q̈ + J̇ q̇, p⃛ = J q⃛ + 2 J̇ q̈ + J̈ q̇ (m, m/s, m/s², m/s³). The inverse of
    /// [`Arm::inverse_state`] away from singularities. No allocation.
    #[must_use]
    pub fn forward_state(&self, js: &JointState) -> CartesianState {
        let t = Trig::new(self, &js.q);
        let j = j_from(self, &t);
        let jd = jdot_from(self, &t, &js.qd);
        CartesianState {
            p: self.forward(&js.q),
            v: j * js.qd,
            a: j * js.qdd + jd * js.qd,
            j: j * js.qddd + third_order_term(self, &t, &js.qd, &js.qdd),
        }
    }
}

/// Errors naming the first non-finite angle of `q` (one test on the fast path:
/// x·0 is ±0 for finite x and NaN otherwise).
#[inline]
fn check_joints(q: &Joints) -> Result<(), KinematicsError> {
    if q.x * 0.0 + q.y * 0.0 + q.z * 0.0 == 0.0 {
        Ok(())
    } else {
        Err(non_finite_joint(q))
    }
}

/// The error for the first non-finite angle of `q` (the slow path).
#[cold]
#[inline(never)]
fn non_finite_joint(q: &Joints) -> KinematicsError {
    for (field, v) in [("theta1", q.x), ("theta2", q.y), ("theta3", q.z)] {
        if !v.is_finite() {
            return KinematicsError::NonFinite { field, value: v };
        }
    }
    KinematicsError::NonFinite {
        field: "theta",
        value: f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent reference: J by central differences of FK.
    fn fd_jacobian(arm: &Arm, q: &Joints) -> Mat3 {
        let h = 1e-6;
        let mut m = Mat3::zeros();
        for k in 0..3 {
            let mut qp = *q;
            let mut qm = *q;
            qp[k] += h;
            qm[k] -= h;
            let col = (arm.forward(&qp) - arm.forward(&qm)) / (2.0 * h);
            m.set_column(k, &col);
        }
        m
    }

    #[test]
    fn jacobian_matches_finite_differences_with_tool_offset() {
        let arm = Arm {
            tool: super::super::ToolOffset {
                d_r: 0.07,
                d_z: -0.02,
            },
            base: Vec3::new(0.1, -0.2, 0.3),
            ..Arm::default()
        };
        let q = Joints::new(0.4, -0.7, 2.1);
        let err = (arm.jacobian(&q) - fd_jacobian(&arm, &q)).abs().max();
        assert!(err < 1e-9, "{err}");
    }

    /// Regression for the paper's eq. 23 misprint (L1 in row 2, column 2 of J̇): with
    /// L1 ≠ L2 the paper's entry differs from the finite difference of J.
    #[test]
    fn jdot_row2_col2_uses_l2_not_paper_misprint() {
        let arm = Arm::new(0.30, 0.25).unwrap();
        let q = Joints::new(0.3, 1.1, -0.8);
        let qd = Vec3::new(0.7, -1.3, 0.9);
        let h = 1e-6;
        let fd = (arm.jacobian(&(q + qd * h)) - arm.jacobian(&(q - qd * h))) / (2.0 * h);
        let jd = arm.jacobian_dot(&q, &qd);
        assert!((jd[(1, 1)] - fd[(1, 1)]).abs() < 1e-8);
        let (s2, c2) = q.y.sin_cos();
        let (s3, c3) = q.z.sin_cos();
        let paper = arm.l2 * s3 * s2 * qd.z - arm.l1 * c3 * c2 * qd.y;
        assert!(
            (paper - fd[(1, 1)]).abs() > 1e-3,
            "the paper's entry should be visibly wrong: {paper} vs {}",
            fd[(1, 1)]
        );
    }

    /// `pose_jacobian` against independent references: FK written out here, J by
    /// central differences of FK, J·J⁻¹ = I; and the same refusal as J⁻¹ alone.
    #[test]
    fn pose_jacobian_matches_references() {
        let arm = Arm {
            tool: super::super::ToolOffset {
                d_r: 0.05,
                d_z: 0.03,
            },
            base: Vec3::new(-0.2, 0.1, 0.4),
            ..Arm::default()
        };
        let guard = SingularityGuard::default();
        for q in [
            Joints::new(0.4, -0.7, 2.1),
            Joints::new(1.2, 0.1, -2.9),
            Joints::new(-0.3, -1.9, 0.5),
        ] {
            let pj = arm.pose_jacobian(&q, &guard).unwrap();
            let r = arm.l1 * q.x.cos() + arm.l2 * q.y.cos() + arm.tool.d_r;
            let p = Vec3::new(
                arm.base.x + r * q.z.sin(),
                arm.base.y + r * q.z.cos(),
                arm.base.z + arm.l1 * q.x.sin() + arm.l2 * q.y.sin() + arm.tool.d_z,
            );
            assert!((pj.p - p).norm() < 1e-15, "{q:?}");
            assert!((pj.j - fd_jacobian(&arm, &q)).abs().max() < 1e-9, "{q:?}");
            assert!(
                (pj.j * pj.j_inv - Mat3::identity()).abs().max() < 1e-12,
                "{q:?}"
            );
        }
        let stretched = Joints::new(0.3, 0.3, 0.0);
        assert_eq!(
            arm.pose_jacobian(&stretched, &guard)
                .unwrap_err()
                .to_string(),
            arm.jacobian_inverse(&stretched).unwrap_err().to_string()
        );
        assert!(
            arm.pose_jacobian(&Joints::new(0.0, f64::INFINITY, 0.0), &guard)
                .is_err()
        );
    }

    #[test]
    fn guard_validate_names_the_field() {
        assert!(SingularityGuard::default().validate().is_ok());
        let g = SingularityGuard {
            min_radius: 1e-6,
            min_elbow: -1.0,
        };
        let e = g.validate().unwrap_err();
        assert!(e.to_string().contains("min_elbow = -1"), "{e}");
        // |sin(θ2 − θ1)| ≤ 1: a threshold of 1 or more would refuse every pose.
        for min_elbow in [1.0, 5.0, f64::NAN] {
            let g = SingularityGuard {
                min_radius: 1e-6,
                min_elbow,
            };
            let e = g.validate().unwrap_err().to_string();
            assert!(e.contains("min_elbow") && e.contains("in [0, 1)"), "{e}");
        }
        let g = SingularityGuard {
            min_radius: f64::INFINITY,
            min_elbow: 0.5,
        };
        assert!(
            g.validate()
                .unwrap_err()
                .to_string()
                .contains("min_radius = inf")
        );
        let g = SingularityGuard {
            min_radius: 0.0,
            min_elbow: 0.999,
        };
        g.validate().unwrap();
    }

    #[test]
    fn singular_configurations_are_refused_not_infinite() {
        let arm = Arm::default();
        // Stretched: θ1 = θ2.
        let e = arm
            .jacobian_inverse(&Joints::new(0.3, 0.3, 0.0))
            .unwrap_err();
        assert!(
            matches!(
                e,
                KinematicsError::Singular {
                    kind: super::super::SingularityKind::Stretched,
                    ..
                }
            ),
            "{e}"
        );
        // On the yaw axis: r = 0 with θ1 = π/2 and L2 cos θ2 = 0.
        // L1 cos θ1 = 0.15 = −L2 cos θ2; the elbow is well bent (sin(θ2 − θ1) ≈ 0.92).
        let q = Joints::new((0.5f64).acos(), (-0.6f64).acos(), 0.0);
        let s = arm.singularity(&q);
        assert!(s.radius < 1e-15 && s.elbow > 0.9, "{s:?}");
        let e = arm.jacobian_inverse(&q).unwrap_err();
        assert!(
            matches!(
                e,
                KinematicsError::Singular {
                    kind: super::super::SingularityKind::YawAxis,
                    ..
                }
            ),
            "{e}"
        );
        assert!(
            arm.jacobian_inverse(&Joints::new(f64::NAN, 0.0, 0.0))
                .is_err()
        );
    }
}
