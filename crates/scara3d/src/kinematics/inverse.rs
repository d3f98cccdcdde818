//! Closed-form inverse kinematics on all four branches, and the planner's hot path
//! [`Arm::inverse_state`].

use super::arm::{Arm, Branch, Elbow, Reach, SingularityGuard, Trig};
use super::error::{KinematicsError, Side};
use super::jacobian::{jdot_from, jinv_from, third_order_term};
use crate::math::{CartesianState, JointState, Joints, Vec3};
use std::f64::consts::{PI, TAU};

/// How far (m) a wrist point may lie outside the reachable annulus and still be solved
/// (as the nearest boundary pose): it absorbs rounding in FK(IK(p)) round trips.
pub const REACH_TOLERANCE: f64 = 1e-12;

/// One inverse-kinematics solution: the branch and the joint angles (rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IkSolution {
    /// The branch this solution lies on.
    pub branch: Branch,
    /// Joint angles [θ1, θ2, θ3], rad, each in (−π, π].
    pub q: Joints,
}

/// Up to four IK solutions, in the order of [`Branch::ALL`] (branches on which the
/// point is unreachable are left out). A fixed array: no heap.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IkSolutions {
    items: [IkSolution; 4],
    len: usize,
}

impl IkSolutions {
    /// Number of solutions, 0..=4.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when the point is reachable on no branch.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The solutions as a slice.
    #[must_use]
    pub fn as_slice(&self) -> &[IkSolution] {
        &self.items[..self.len]
    }

    /// Iterates over the solutions.
    pub fn iter(&self) -> std::slice::Iter<'_, IkSolution> {
        self.as_slice().iter()
    }

    /// The solution on `branch`, if the point is reachable there.
    #[must_use]
    pub fn get(&self, branch: Branch) -> Option<&IkSolution> {
        self.iter().find(|s| s.branch == branch)
    }
}

impl IntoIterator for IkSolutions {
    type Item = IkSolution;
    type IntoIter = std::iter::Take<std::array::IntoIter<IkSolution, 4>>;
    fn into_iter(self) -> Self::IntoIter {
        self.items.into_iter().take(self.len)
    }
}

impl<'a> IntoIterator for &'a IkSolutions {
    type Item = &'a IkSolution;
    type IntoIter = std::slice::Iter<'a, IkSolution>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// Wraps an angle in (−3π, 3π] into (−π, π].
#[inline]
fn wrap_pi(a: f64) -> f64 {
    if a > PI {
        a - TAU
    } else if a <= -PI {
        a + TAU
    } else {
        a
    }
}

/// The raw IK result, with the heading's sine and cosine.
struct RawIk {
    q: Joints,
    s3: f64,
    c3: f64,
    /// Signed radius of the tool from the yaw axis, ±ρ (exactly 0 on the axis), m.
    r: f64,
}

fn check_point(p: &Vec3) -> Result<(), KinematicsError> {
    for (field, v) in [("point.x", p.x), ("point.y", p.y), ("point.z", p.z)] {
        if !v.is_finite() {
            return Err(KinematicsError::NonFinite { field, value: v });
        }
    }
    Ok(())
}

impl Arm {
    /// IK on `branch`; θ1, θ2 in (−π, π], θ3 = the branch's heading in (−π, π]
    /// (`on_axis` when the point is on the yaw axis, where any heading works).
    fn ik_raw(&self, p: &Vec3, branch: Branch, on_axis: f64) -> Result<RawIk, KinematicsError> {
        let (l1, l2) = (self.l1, self.l2);
        let dx = p.x - self.base.x;
        let dy = p.y - self.base.y;
        let dz = p.z - self.base.z - self.tool.d_z;
        let rho = dx.hypot(dy);
        let (theta3, s3, c3, r) = if rho > 0.0 {
            let t = dx.atan2(dy);
            match branch.reach {
                Reach::Front => (t, dx / rho, dy / rho, rho),
                Reach::Back => (
                    if t <= 0.0 { t + PI } else { t - PI },
                    -dx / rho,
                    -dy / rho,
                    -rho,
                ),
            }
        } else {
            let (s, c) = on_axis.sin_cos();
            (on_axis, s, c, 0.0)
        };
        let w = r - self.tool.d_r;
        // Planar two-link problem in the arm plane: L1 (C1, S1) + L2 (C2, S2) = (w, dz).
        let dist = w.hypot(dz);
        let outer = l1 + l2;
        let inner = (l1 - l2).abs();
        if !(dist <= outer + REACH_TOLERANCE && dist >= inner - REACH_TOLERANCE) {
            let (side, by) = if dist > outer {
                (Side::Beyond, dist - outer)
            } else {
                (Side::Inside, inner - dist)
            };
            return Err(KinematicsError::Unreachable {
                point: [p.x, p.y, p.z],
                reach: branch.reach,
                side,
                distance_outside: by,
                distance: dist,
                inner,
                outer,
            });
        }
        // cos and |sin| of the relative angle θ2a = θ2 − θ1; the sine from the factored
        // form sin² = (outer² − d²)(d² − inner²) / (2 L1 L2)², accurate near the boundary.
        let denom = 2.0 * l1 * l2;
        let c = ((w * w + dz * dz - l1 * l1 - l2 * l2) / denom).clamp(-1.0, 1.0);
        let a = ((outer - dist) * (outer + dist)).max(0.0);
        let b = ((dist - inner) * (dist + inner)).max(0.0);
        let s_abs = (a * b).sqrt() / denom;
        let s = match branch.elbow {
            Elbow::Down => s_abs,
            Elbow::Up => -s_abs,
        };
        let rel = s.atan2(c);
        let theta1 = wrap_pi(dz.atan2(w) - (l2 * s).atan2(l1 + l2 * c));
        let theta2 = wrap_pi(theta1 + rel);
        Ok(RawIk {
            q: Joints::new(theta1, theta2, theta3),
            s3,
            c3,
            r,
        })
    }

    /// Joint angles (rad) that put the tool at `p` (world frame, m) on `branch`.
    ///
    /// Closed form (DESIGN.md): with dx = x − x0, dy = y − y0, dz = z − z0 − d_z,
    /// ρ = √(dx² + dy²): reach front θ3 = atan2(dx, dy), w = ρ − d_r; reach back
    /// θ3 = atan2(dx, dy) + π, w = −ρ − d_r; c = (w² + dz² − L1² − L2²) / (2 L1 L2),
    /// θ2 − θ1 = ±acos c (+ elbow down, − elbow up),
    /// θ1 = atan2(dz, w) − atan2(L2 sin(θ2 − θ1), L1 + L2 cos(θ2 − θ1)).
    ///
    /// Every angle is returned in (−π, π], unless a position limit needs a 2π shift
    /// (then the smallest shift that fits). On the yaw axis (ρ = 0) θ3 = 0.
    ///
    /// Errors: [`KinematicsError::NonFinite`] for a NaN/∞ coordinate,
    /// [`KinematicsError::Unreachable`] (with the distance outside the annulus
    /// |L1 − L2| ≤ |w, dz| ≤ L1 + L2, tolerance [`REACH_TOLERANCE`]),
    /// [`KinematicsError::JointLimit`] naming the joint.
    pub fn inverse(&self, p: &Vec3, branch: Branch) -> Result<Joints, KinematicsError> {
        check_point(p)?;
        let raw = self.ik_raw(p, branch, 0.0)?;
        self.limits.fit_position(&raw.q)
    }

    /// Every IK solution for `p` (world frame, m), up to four, each with its branch, in
    /// the order of [`Branch::ALL`]; angles in (−π, π]. Position limits are NOT applied
    /// (use [`super::JointLimits::fit_position`] on each). Empty for an unreachable or
    /// non-finite point. No heap.
    #[must_use]
    pub fn solutions(&self, p: &Vec3) -> IkSolutions {
        let mut out = IkSolutions::default();
        if check_point(p).is_err() {
            return out;
        }
        for branch in Branch::ALL {
            if let Ok(raw) = self.ik_raw(p, branch, 0.0) {
                out.items[out.len] = IkSolution { branch, q: raw.q };
                out.len += 1;
            }
        }
        out
    }

    /// The planner's hot path: the joint state for a Cartesian state `cart` (p m,
    /// ṗ m/s, p̈ m/s², p⃛ m/s³) on `branch`, with θ3 unwrapped to the 2π shift nearest
    /// `theta3_near` (rad; on the yaw axis θ3 = `theta3_near`). Position limits are not
    /// checked here (the planner checks them); the rates are refused near a
    /// singularity per `guard`. No allocation; the sines and cosines of the IK are
    /// shared with the derivative maps.
    ///
    /// Derivation. With p = f(q) and J = ∂f/∂q:
    ///
    /// ```text
    /// ṗ = J q̇                          ⇒  q̇ = J⁻¹ ṗ
    /// p̈ = J q̈ + J̇ q̇                    ⇒  q̈ = J⁻¹ (p̈ − J̇ q̇)
    /// p⃛ = J q⃛ + 2 J̇ q̈ + J̈ q̇            ⇒  q⃛ = J⁻¹ (p⃛ − 2 J̇ q̈ − J̈ q̇)
    /// ```
    ///
    /// J⁻¹ and J̇ are the closed forms of [`Arm::jacobian_inverse`] and
    /// [`Arm::jacobian_dot`]. The term c = 2 J̇ q̈ + J̈ q̇ is evaluated in the frame of
    /// the arm plane, u = (S3, C3, 0) (radial), e = (C3, −S3, 0) (tangential), z: the
    /// columns of J are L1 n1, L2 n2, r e with n_i = −S_i u + C_i z, m_i = C_i u + S_i z,
    /// u̇ = θ̇3 e, ė = −θ̇3 u, ṅ_i = −θ̇i m_i − S_i θ̇3 e, ṁ_i = θ̇i n_i + C_i θ̇3 e.
    /// Differentiating J̇ q̇ = −L1 θ̇1² m1 − L2 θ̇2² m2 + 2 ṙ θ̇3 e − r θ̇3² u once more and
    /// adding J̇ q̈ gives, with ṙ = −L1 S1 θ̇1 − L2 S2 θ̇2 and
    /// r̈ = −L1 (C1 θ̇1² + S1 θ̈1) − L2 (C2 θ̇2² + S2 θ̈2):
    ///
    /// ```text
    /// c·u = L1 S1 θ̇1³ + L2 S2 θ̇2³ − 3 (L1 C1 θ̇1 θ̈1 + L2 C2 θ̇2 θ̈2) − 3 ṙ θ̇3² − 3 r θ̇3 θ̈3
    /// c·e = 3 r̈ θ̇3 + 3 ṙ θ̈3 − r θ̇3³
    /// c·z = −L1 C1 θ̇1³ − L2 C2 θ̇2³ − 3 (L1 S1 θ̇1 θ̈1 + L2 S2 θ̇2 θ̈2)
    /// ```
    ///
    /// (the same as the polar-coordinate jerk r⃛ − 3ṙθ̇3² − 3rθ̇3θ̈3 along u and
    /// 3r̈θ̇3 + 3ṙθ̈3 + rθ⃛3 − rθ̇3³ along e, minus J q⃛).
    ///
    /// Errors: NaN/∞ input ([`KinematicsError::NonFinite`]), unreachable point,
    /// [`KinematicsError::Singular`] when |r| < `guard.min_radius` or
    /// |sin(θ2 − θ1)| < `guard.min_elbow`, and `NonFinite` should a rate overflow.
    pub fn inverse_state(
        &self,
        cart: &CartesianState,
        branch: Branch,
        theta3_near: f64,
        guard: &SingularityGuard,
    ) -> Result<JointState, KinematicsError> {
        check_point(&cart.p)?;
        for (names, v) in [
            (["velocity.x", "velocity.y", "velocity.z"], &cart.v),
            (
                ["acceleration.x", "acceleration.y", "acceleration.z"],
                &cart.a,
            ),
            (["jerk.x", "jerk.y", "jerk.z"], &cart.j),
        ] {
            for i in 0..3 {
                if !v[i].is_finite() {
                    return Err(KinematicsError::NonFinite {
                        field: names[i],
                        value: v[i],
                    });
                }
            }
        }
        if !theta3_near.is_finite() {
            return Err(KinematicsError::NonFinite {
                field: "theta3_near",
                value: theta3_near,
            });
        }
        let raw = self.ik_raw(&cart.p, branch, theta3_near)?;
        let mut q = raw.q;
        q.z += TAU * ((theta3_near - q.z) / TAU).round();
        let (s1, c1) = q.x.sin_cos();
        let (s2, c2) = q.y.sin_cos();
        let mut t = Trig::from_parts(self, s1, c1, s2, c2, raw.s3, raw.c3);
        // The radius from the input (±ρ) rather than from the angles: exactly 0 on the
        // axis, and J⁻¹'s third row is then (C3, −S3, 0)/(±ρ) with ρ as measured.
        t.r = raw.r;
        guard.check_raw(t.r.abs(), t.d.abs(), t.cd)?;
        let ji = jinv_from(self, &t);
        let qd = ji * cart.v;
        let jd = jdot_from(self, &t, &qd);
        let qdd = ji * (cart.a - jd * qd);
        let c = third_order_term(self, &t, &qd, &qdd);
        let qddd = ji * (cart.j - c);
        for (field, v) in [
            ("joint velocity", &qd),
            ("joint acceleration", &qdd),
            ("joint jerk", &qddd),
        ] {
            for i in 0..3 {
                if !v[i].is_finite() {
                    return Err(KinematicsError::NonFinite { field, value: v[i] });
                }
            }
        }
        Ok(JointState { q, qd, qdd, qddd })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_ik() {
        let arm = Arm::default(); // 0.30, 0.25
        // Stretched along +x: θ1 = θ2 = 0, θ3 = π/2; both elbows coincide.
        for elbow in [Elbow::Up, Elbow::Down] {
            let q = arm
                .inverse(
                    &Vec3::new(0.55, 0.0, 0.0),
                    Branch {
                        elbow,
                        reach: Reach::Front,
                    },
                )
                .unwrap();
            assert!(q.x.abs() < 1e-7 && q.y.abs() < 1e-7, "{q:?}");
            assert!((q.z - PI / 2.0).abs() < 1e-15);
        }
        // Back reach over the axis: the point (0, -0.55, 0) has heading π on front and
        // 0 on back; on back the arm points along −(heading) so θ1 = θ2 = π.
        let q = arm
            .inverse(
                &Vec3::new(0.0, -0.55, 0.0),
                Branch {
                    elbow: Elbow::Up,
                    reach: Reach::Back,
                },
            )
            .unwrap();
        assert!(q.z.abs() < 1e-15, "{q:?}");
        assert!((q.x.abs() - PI).abs() < 1e-7 && (q.y.abs() - PI).abs() < 1e-7);
        // 3-4-5 triangle: L1 = 0.3 up, L2 = 0.4 across: p = (0, 0.4, 0.3) elbow up:
        let arm = Arm::new(0.3, 0.4).unwrap();
        let q = arm
            .inverse(&Vec3::new(0.0, 0.4, 0.3), Branch::default())
            .unwrap();
        // Elbow up means θ2 − θ1 < 0: link 1 vertical (π/2), link 2 horizontal (0).
        assert!((q.x - PI / 2.0).abs() < 1e-14 && q.y.abs() < 1e-14, "{q:?}");
        let q = arm
            .inverse(
                &Vec3::new(0.0, 0.4, 0.3),
                Branch {
                    elbow: Elbow::Down,
                    reach: Reach::Front,
                },
            )
            .unwrap();
        // Elbow down mirrors it about the line to the point: link 1 along
        // atan2(0.3, 0.4) − (π/2 − atan2(0.3,0.4)) …; check by the mirror property.
        let phi = 0.3f64.atan2(0.4);
        assert!((q.x - (2.0 * phi - PI / 2.0)).abs() < 1e-14, "{q:?}");
        assert!((q.y - 2.0 * phi).abs() < 1e-14, "{q:?}");
    }

    #[test]
    fn on_the_axis_heading_is_chosen_not_nan() {
        let arm = Arm::default();
        let p = Vec3::new(0.0, 0.0, 0.4);
        let s = arm.solutions(&p);
        assert_eq!(s.len(), 4);
        for sol in &s {
            assert!(sol.q.iter().all(|v| v.is_finite()));
            assert_eq!(sol.q.z, 0.0);
            assert!((arm.forward(&sol.q) - p).norm() < 1e-12);
        }
    }
}
