//! Closed-form inverse kinematics on all four branches, and the planner's hot path
//! [`Arm::inverse_state`].

use super::arm::{Arm, Branch, Reach, SingularityGuard};
use super::error::{KinematicsError, Side};
use super::lanes::{self, IkLanes, LANES, Lanes, LanesOp, Real, StateLanes, V, load3, store3};
use super::trig::{atan2, sin_cos};
use crate::math::{CartesianState, JointState, Joints, Vec3};
use std::f64::consts::PI;

/// How far a wrist point may lie outside the reachable annulus and still be solved
/// (as the nearest boundary pose): it absorbs rounding in FK(IK(p)) round trips.
/// In metres for arms with L1 + L2 ≤ 1 m; relative to L1 + L2 beyond (the tolerance
/// is `REACH_TOLERANCE · max(1, L1 + L2)`), since rounding grows with the size.
pub const REACH_TOLERANCE: f64 = 1e-12;

/// The largest |`theta3_near`| (rad) [`Arm::inverse_state`] accepts: beyond it the
/// 2π turns added to θ3 would lose more than about 1e-10 rad of the angle itself
/// (the ulp of 1e6 is 1.2e-10), so the sampled θ3 would no longer match the point.
pub const MAX_UNWRAPPED_ANGLE: f64 = 1e6;

/// The first item of a batch call ([`Arm::inverse_many`]) that the one-item call
/// refuses: its index in the batch and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("item {index} of the batch: {error}")]
pub struct BatchError {
    /// Index of the item in the slice given.
    pub index: usize,
    /// Why the one-item call refuses it.
    pub error: KinematicsError,
}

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

/// [`Arm::inverse_many`]'s loop, for [`lanes::run_in_best_lanes`].
struct Many<'a, 'p, 'o> {
    arm: &'a Arm,
    points: &'p [Vec3],
    branch: Branch,
    out: &'o mut Vec<Joints>,
}

impl LanesOp for Many<'_, '_, '_> {
    type Output = Result<(), BatchError>;
    #[inline(always)]
    fn run<K: Lanes>(self, kind: K) -> Self::Output {
        self.arm
            .inverse_many_in(kind, self.points, self.branch, self.out)
    }
}

/// x·0 + y·0 + z·0: ±0 when every component is finite, NaN otherwise.
#[inline]
fn zeroed(v: &Vec3) -> f64 {
    v.x * 0.0 + v.y * 0.0 + v.z * 0.0
}

/// The error for the first non-finite input of [`Arm::inverse_state`], in the order
/// point, velocity, acceleration, jerk, `theta3_near` (the slow path).
#[cold]
#[inline(never)]
fn non_finite_input(cart: &CartesianState, theta3_near: f64) -> KinematicsError {
    if let Err(e) = check_point(&cart.p) {
        return e;
    }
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
                return KinematicsError::NonFinite {
                    field: names[i],
                    value: v[i],
                };
            }
        }
    }
    KinematicsError::NonFinite {
        field: "theta3_near",
        value: theta3_near,
    }
}

/// The error for a `theta3_near` beyond [`MAX_UNWRAPPED_ANGLE`] (the slow path).
#[cold]
#[inline(never)]
fn angle_too_large(theta3_near: f64) -> KinematicsError {
    KinematicsError::AngleTooLarge {
        field: "theta3_near",
        value: theta3_near,
        max: MAX_UNWRAPPED_ANGLE,
    }
}

/// The error for the first non-finite joint rate (the slow path).
#[cold]
#[inline(never)]
fn non_finite_rates(qd: &Vec3, qdd: &Vec3, qddd: &Vec3) -> KinematicsError {
    for (field, v) in [
        ("joint velocity", qd),
        ("joint acceleration", qdd),
        ("joint jerk", qddd),
    ] {
        for i in 0..3 {
            if !v[i].is_finite() {
                return KinematicsError::NonFinite { field, value: v[i] };
            }
        }
    }
    KinematicsError::NonFinite {
        field: "joint jerk",
        value: f64::NAN,
    }
}

/// atan2's −π (the cut approached from below) as π, so angles lie in (−π, π].
#[inline]
fn not_minus_pi(a: f64) -> f64 {
    if a <= -PI { PI } else { a }
}

/// The squared distances (m²) from the shoulder in the arm plane between which a
/// point is reachable: (|L1 − L2| − tol)² (0 when that is negative) and
/// (L1 + L2 + tol)², with tol = [`REACH_TOLERANCE`] · max(1, L1 + L2).
#[inline]
pub(super) fn reach_squared(l1: f64, l2: f64) -> [f64; 2] {
    let outer = l1 + l2;
    let tol = REACH_TOLERANCE * outer.max(1.0);
    let near = ((l1 - l2).abs() - tol).max(0.0);
    [near * near, (outer + tol) * (outer + tol)]
}

/// √(a² + b²): the plain formula where its squares neither overflow nor lose
/// precision to underflow (|a|, |b| within about 1e±150), else `hypot`.
#[inline]
fn norm2(a: f64, b: f64) -> f64 {
    let q = a * a + b * b;
    if q > 1e-290 && q < 1e290 {
        q.sqrt()
    } else {
        a.hypot(b)
    }
}

/// The error for a point `dist` m from the shoulder in the arm plane, outside the
/// annulus `inner..=outer` (the slow path).
#[cold]
#[inline(never)]
fn unreachable(p: &Vec3, branch: Branch, dist: f64, inner: f64, outer: f64) -> KinematicsError {
    let (side, by) = if dist > outer {
        (Side::Beyond, dist - outer)
    } else {
        (Side::Inside, inner - dist)
    };
    KinematicsError::Unreachable {
        point: [p.x, p.y, p.z],
        reach: branch.reach,
        side,
        distance_outside: by,
        distance: dist,
        inner,
        outer,
    }
}

/// The error naming the first non-finite coordinate of `p` (the slow path).
#[cold]
#[inline(never)]
fn non_finite_point(p: &Vec3) -> KinematicsError {
    match check_point(p) {
        Err(e) => e,
        Ok(()) => KinematicsError::NonFinite {
            field: "point",
            value: f64::NAN,
        },
    }
}

/// The joint state of one lane of the kernel.
#[inline(always)]
fn joint_state(s: &StateLanes<f64>) -> JointState {
    JointState {
        q: Vec3::from(s.q),
        qd: Vec3::from(s.qd),
        qdd: Vec3::from(s.qdd),
        qddd: Vec3::from(s.qddd),
    }
}

/// The error of point `index` of a batch (the cold path).
#[cold]
#[inline(never)]
fn batch_error(index: usize, error: KinematicsError) -> BatchError {
    BatchError { index, error }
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
    #[inline(always)]
    fn ik_raw(
        &self,
        p: &Vec3,
        branch: Branch,
        on_axis: f64,
    ) -> Result<IkLanes<f64>, KinematicsError> {
        let (l1, l2) = (self.l1, self.l2);
        let dx = p.x - self.base.x;
        let dy = p.y - self.base.y;
        let dz = p.z - self.base.z - self.tool.d_z;
        let rho = norm2(dx, dy);
        let (theta3, s3, c3, r) = if rho > 0.0 {
            let t = atan2(dx, dy);
            let (s, c) = (dx / rho, dy / rho);
            match branch.reach {
                // atan2(−0, y < 0) is −π: the cut is taken as +π, like θ1 and θ2.
                Reach::Front => (not_minus_pi(t), s, c, rho),
                // t − π rounds to −π for 0 < t < 2.2e-16: folded to +π as well.
                Reach::Back => (
                    not_minus_pi(if t <= 0.0 { t + PI } else { t - PI }),
                    -s,
                    -c,
                    -rho,
                ),
            }
        } else {
            let (s, c) = sin_cos(on_axis);
            (on_axis, s, c, 0.0)
        };
        let w = r - self.tool.d_r;
        // Planar two-link problem in the arm plane: L1 (C1, S1) + L2 (C2, S2) = (w, dz).
        // Squared: no square root in the chain (the link lengths are at most 1e6 m,
        // so a reachable point's d² is far from overflow).
        let dist2 = w * w + dz * dz;
        let [near, far] = reach_squared(l1, l2);
        if !(dist2 <= far && dist2 >= near && far < f64::INFINITY) {
            if !far.is_finite() {
                return Err(self.unbounded_reach());
            }
            let (outer, inner) = (l1 + l2, (l1 - l2).abs());
            return Err(unreachable(p, branch, norm2(w, dz), inner, outer));
        }
        // The rest is the kernel's (written once, generic over the number type).
        Ok(lanes::planar(
            self,
            branch,
            [theta3, s3, c3, r],
            w,
            dz,
            dist2,
        ))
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
    /// |L1 − L2| ≤ |w, dz| ≤ L1 + L2, tolerance [`REACH_TOLERANCE`] · max(1, L1 + L2)),
    /// [`KinematicsError::JointLimit`] naming the joint.
    ///
    /// On x86-64 CPUs with AVX2 and FMA this runs a copy of the code compiled for
    /// them (about 10% faster; not with `SCARA3D_DISABLE_AVX2=1`), with the same
    /// results to the bit.
    #[inline]
    pub fn inverse(&self, p: &Vec3, branch: Branch) -> Result<Joints, KinematicsError> {
        lanes::run_scalar_in_best(
            #[inline(always)]
            move || self.inverse_here(p, branch),
        )
    }

    /// [`Arm::inverse`] as compiled for the caller's target features.
    #[inline(always)]
    fn inverse_here(&self, p: &Vec3, branch: Branch) -> Result<Joints, KinematicsError> {
        if zeroed(p) != 0.0 {
            return Err(non_finite_point(p));
        }
        let raw = self.ik_raw(p, branch, 0.0)?;
        self.limits.fit_position(&Vec3::from(raw.q))
    }

    /// Why IK cannot solve for a finite point on an arm whose reach is not finite:
    /// an arm that fails [`Arm::validate`] (built by hand, e.g. links of 1e300 m,
    /// whose squares overflow: found by review, the angles came back NaN inside an
    /// `Ok`), else the reach itself (the slow path).
    #[cold]
    #[inline(never)]
    fn unbounded_reach(&self) -> KinematicsError {
        match self.validate() {
            Err(e) => e,
            Ok(()) => KinematicsError::NonFinite {
                field: "the arm's reach (L1 + L2)^2",
                value: f64::NAN,
            },
        }
    }

    /// [`Arm::inverse`] of every point of `points` (world frame, m) on `branch`, into
    /// `out` (cleared first; it grows only when its capacity is short, so a reused
    /// `Vec` costs no allocation), four points at a time in SIMD lanes (one AVX
    /// register on x86-64 CPUs with AVX2, FMA, BMI1/2 and LZCNT, detected at run
    /// time; two SSE2 registers otherwise). Each angle (rad) is the one
    /// [`Arm::inverse`] returns for that point, to the bit, whichever lanes compute
    /// it.
    ///
    /// Errors: the first point that [`Arm::inverse`] refuses, with its index
    /// ([`BatchError`]); `out` then holds the solutions of the points before it.
    pub fn inverse_many(
        &self,
        points: &[Vec3],
        branch: Branch,
        out: &mut Vec<Joints>,
    ) -> Result<(), BatchError> {
        out.clear();
        out.reserve(points.len());
        lanes::run_in_best_lanes(Many {
            arm: self,
            points,
            branch,
            out,
        })
    }

    /// [`Arm::inverse_many`] after `out` is cleared, in the lanes of `kind`.
    #[inline(always)]
    pub(super) fn inverse_many_in<K: Lanes>(
        &self,
        kind: K,
        points: &[Vec3],
        branch: Branch,
        out: &mut Vec<Joints>,
    ) -> Result<(), BatchError> {
        let mut fours = points.chunks_exact(LANES);
        for four in fours.by_ref() {
            let p = load3(kind, [&four[0], &four[1], &four[2], &four[3]]);
            // The kernel declines NaN too (its range tests fail); its angles are
            // `ik_raw`'s to the bit, so the limits' verdict is `inverse`'s.
            if let Some(ik) = lanes::ik_kernel(self, branch, &p) {
                let [t1, t2, t3] = store3::<K>(&ik.q);
                for i in 0..LANES {
                    let q = Joints::new(t1[i], t2[i], t3[i]);
                    let q = self
                        .limits
                        .fit_position(&q)
                        .map_err(|error| batch_error(out.len(), error))?;
                    out.push(q);
                }
                continue;
            }
            for p in four {
                let q = self
                    .inverse(p, branch)
                    .map_err(|error| batch_error(out.len(), error))?;
                out.push(q);
            }
        }
        for p in fours.remainder() {
            let q = self
                .inverse(p, branch)
                .map_err(|error| batch_error(out.len(), error))?;
            out.push(q);
        }
        Ok(())
    }

    /// Every IK solution for `p` (world frame, m), up to four, each with its branch, in
    /// the order of [`Branch::ALL`]; angles in (−π, π]. Position limits are NOT applied
    /// (use [`super::JointLimits::fit_position`] on each). Empty for an unreachable or
    /// non-finite point, and without the branches whose angles are not finite (an arm
    /// that fails [`Arm::validate`]). No heap.
    #[must_use]
    pub fn solutions(&self, p: &Vec3) -> IkSolutions {
        let mut out = IkSolutions::default();
        if check_point(p).is_err() {
            return out;
        }
        for branch in Branch::ALL {
            if let Ok(raw) = self.ik_raw(p, branch, 0.0)
                && zeroed(&Vec3::from(raw.q)) == 0.0
            {
                out.items[out.len] = IkSolution {
                    branch,
                    q: Vec3::from(raw.q),
                };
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
    /// Errors: NaN/∞ input ([`KinematicsError::NonFinite`]), |`theta3_near`| beyond
    /// [`MAX_UNWRAPPED_ANGLE`] ([`KinematicsError::AngleTooLarge`]), unreachable point,
    /// [`KinematicsError::Singular`] when |r| < `guard.min_radius` or
    /// |sin(θ2 − θ1)| < `guard.min_elbow`, and `NonFinite` should a rate overflow.
    ///
    /// On x86-64 CPUs with AVX2 and FMA this runs a copy of the code compiled for
    /// them (about 20% faster; not with `SCARA3D_DISABLE_AVX2=1`), with the same
    /// results to the bit.
    #[inline]
    pub fn inverse_state(
        &self,
        cart: &CartesianState,
        branch: Branch,
        theta3_near: f64,
        guard: &SingularityGuard,
    ) -> Result<JointState, KinematicsError> {
        lanes::run_scalar_in_best(
            #[inline(always)]
            move || self.inverse_state_here(cart, branch, theta3_near, guard),
        )
    }

    /// [`Arm::inverse_state`] as compiled for the caller's target features.
    #[inline(always)]
    fn inverse_state_here(
        &self,
        cart: &CartesianState,
        branch: Branch,
        theta3_near: f64,
        guard: &SingularityGuard,
    ) -> Result<JointState, KinematicsError> {
        // One test for all 13 inputs (x·0 is ±0 for finite x, NaN otherwise); the cold
        // path names the first offending field.
        if zeroed(&cart.p) + zeroed(&cart.v) + zeroed(&cart.a) + zeroed(&cart.j) + theta3_near * 0.0
            != 0.0
        {
            return Err(non_finite_input(cart, theta3_near));
        }
        if theta3_near.abs() > MAX_UNWRAPPED_ANGLE {
            return Err(angle_too_large(theta3_near));
        }
        let v3 = |v: &Vec3| [v.x, v.y, v.z];
        let (p, v, a, j) = (v3(&cart.p), v3(&cart.v), v3(&cart.a), v3(&cart.j));
        match lanes::state_kernel(self, branch, guard, [&p, &v, &a, &j], theta3_near) {
            Some(state) => Ok(joint_state(&state)),
            None => self.inverse_state_slow(cart, branch, theta3_near, guard),
        }
    }

    /// [`Arm::inverse_state`] of four states at once (SIMD lanes), with the same
    /// result for each, to the bit, as four calls; `None` when any of them needs the
    /// scalar path (an error, the yaw axis, non-finite input): the caller then makes
    /// the four calls, which name the error. For the planner's batches.
    #[cfg(test)]
    pub(crate) fn inverse_state_x4(
        &self,
        carts: &[CartesianState; LANES],
        branch: Branch,
        theta3_near: [f64; LANES],
        guard: &SingularityGuard,
    ) -> Option<[JointState; LANES]> {
        self.inverse_state_lanes(lanes::Portable, carts, branch, theta3_near, guard)
    }

    /// [`Arm::inverse_state`] of four states in the lanes of `kind`: the same results,
    /// to the bit, as four calls, whichever lanes compute them; `None` as the portable
    /// lanes decline (an error, the yaw axis, non-finite input).
    #[inline(always)]
    pub(crate) fn inverse_state_lanes<K: Lanes>(
        &self,
        kind: K,
        carts: &[CartesianState; LANES],
        branch: Branch,
        theta3_near: [f64; LANES],
        guard: &SingularityGuard,
    ) -> Option<[JointState; LANES]> {
        // Written out, without closures over function pointers: inside a function
        // compiled for other target features (`V3::vectorize`), LLVM left such
        // closures out of line, and called the field accessors through pointers.
        let [c0, c1, c2, c3] = carts;
        let p = load3(kind, [&c0.p, &c1.p, &c2.p, &c3.p]);
        let v = load3(kind, [&c0.v, &c1.v, &c2.v, &c3.v]);
        let a = load3(kind, [&c0.a, &c1.a, &c2.a, &c3.a]);
        let j = load3(kind, [&c0.j, &c1.j, &c2.j, &c3.j]);
        let near = kind.load(theta3_near);
        let out = self.inverse_state_of_lanes([&p, &v, &a, &j], branch, near, guard)?;
        let (q, qd, qdd, qddd) = (
            store3::<K>(&out.q),
            store3::<K>(&out.qd),
            store3::<K>(&out.qdd),
            store3::<K>(&out.qddd),
        );
        let state = |i: usize| JointState {
            q: Vec3::new(q[0][i], q[1][i], q[2][i]),
            qd: Vec3::new(qd[0][i], qd[1][i], qd[2][i]),
            qdd: Vec3::new(qdd[0][i], qdd[1][i], qdd[2][i]),
            qddd: Vec3::new(qddd[0][i], qddd[1][i], qddd[2][i]),
        };
        Some([state(0), state(1), state(2), state(3)])
    }

    /// [`Arm::inverse_state_lanes`] of four states already in lanes: the point,
    /// velocity, acceleration and jerk `[p, v, a, j]` and `theta3_near`.
    #[inline(always)]
    pub(crate) fn inverse_state_of_lanes<T: Real>(
        &self,
        [p, v, a, j]: [&V<T>; 4],
        branch: Branch,
        theta3_near: T,
        guard: &SingularityGuard,
    ) -> Option<StateLanes<T>> {
        // Every coordinate finite (x·0 is ±0 for a finite x, NaN otherwise), and
        // the reference within the unwrapping's range.
        let zero = theta3_near.lit(0.0);
        let z3 = |x: &V<T>| x[0] * zero + x[1] * zero + x[2] * zero;
        let z = z3(p) + z3(v) + z3(a) + z3(j) + theta3_near * zero;
        let max = theta3_near.lit(MAX_UNWRAPPED_ANGLE);
        if !T::all(!z.ne(zero) & theta3_near.abs().le(max)) {
            return None;
        }
        lanes::state_kernel(self, branch, guard, [p, v, a, j], theta3_near)
    }

    /// [`Arm::inverse_state`] where the kernel declines: on the yaw axis, or to name
    /// the error. For any state the kernel solves, this gives its result to the bit
    /// (the same operations; tested).
    #[cold]
    #[inline(never)]
    pub(super) fn inverse_state_slow(
        &self,
        cart: &CartesianState,
        branch: Branch,
        theta3_near: f64,
        guard: &SingularityGuard,
    ) -> Result<JointState, KinematicsError> {
        let IkLanes { q, t } = self.ik_raw(&cart.p, branch, theta3_near)?;
        let mut q = Vec3::from(q);
        q.z = lanes::unwrap_theta3(q.z, theta3_near);
        // The radius from the input (±ρ) rather than from the angles: exactly 0 on the
        // axis, and J⁻¹'s third row is then (C3, −S3, 0)/(±ρ) with ρ as measured. The
        // elbow's sine and cosine straight from the triangle (D = S2 C1 − C2 S1 = s).
        guard.check_raw(t.r.abs(), t.d.abs(), t.cd)?;
        let v3 = |v: &Vec3| [v.x, v.y, v.z];
        let [qd, qdd, qddd] =
            lanes::rates(self, &t, [&v3(&cart.v), &v3(&cart.a), &v3(&cart.j)]).map(Vec3::from);
        if zeroed(&qd) + zeroed(&qdd) + zeroed(&qddd) != 0.0 {
            return Err(non_finite_rates(&qd, &qdd, &qddd));
        }
        Ok(JointState { q, qd, qdd, qddd })
    }
}

#[cfg(test)]
mod tests {
    use super::super::Elbow;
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

    /// The sines and cosines ik_raw hands to the derivative maps (C1, S1 from the
    /// law-of-cosines norm, C2, S2 by rotation, D and cos D from the triangle, ±ρ)
    /// against the library's sin/cos of the angles it returns, on pseudo-random
    /// reachable points of every branch, with a base and tool offset.
    #[test]
    fn raw_sines_match_the_angles() {
        let arm = Arm {
            base: Vec3::new(0.1, -0.2, 0.05),
            tool: super::super::ToolOffset {
                d_r: 0.04,
                d_z: -0.03,
            },
            ..Arm::new(0.30, 0.25).unwrap()
        };
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut checked = 0;
        for _ in 0..20_000 {
            let p = Vec3::new(
                arm.base.x + (2.0 * next() - 1.0) * 0.6,
                arm.base.y + (2.0 * next() - 1.0) * 0.6,
                arm.base.z + (2.0 * next() - 1.0) * 0.6,
            );
            for branch in Branch::ALL {
                let Ok(IkLanes { q, t: raw }) = arm.ik_raw(&p, branch, 0.0) else {
                    continue;
                };
                let q = Vec3::from(q);
                let tol = 1e-14;
                assert!((raw.c1 - q.x.cos()).abs() < tol, "{p:?} {branch}");
                assert!((raw.s1 - q.x.sin()).abs() < tol, "{p:?} {branch}");
                assert!((raw.c2 - q.y.cos()).abs() < tol, "{p:?} {branch}");
                assert!((raw.s2 - q.y.sin()).abs() < tol, "{p:?} {branch}");
                assert!((raw.c3 - q.z.cos()).abs() < tol, "{p:?} {branch}");
                assert!((raw.s3 - q.z.sin()).abs() < tol, "{p:?} {branch}");
                assert!((raw.d - (q.y - q.x).sin()).abs() < tol, "{p:?} {branch}");
                assert!((raw.cd - (q.y - q.x).cos()).abs() < tol, "{p:?} {branch}");
                let r = arm.l1 * q.x.cos() + arm.l2 * q.y.cos() + arm.tool.d_r;
                assert!((raw.r - r).abs() < 1e-14, "{p:?} {branch}");
                checked += 1;
            }
        }
        assert!(checked > 10_000, "{checked}");
    }

    /// The reach tolerance grows with the arm: the stretched poses of an 80 km arm
    /// (FK of θ1 = θ2) were refused as 1.5e-11 m beyond reach by an absolute 1e-12 m.
    #[test]
    fn stretched_poses_of_a_huge_arm_round_trip() {
        let arm = Arm::new(50_000.0, 30_000.0).unwrap();
        for i in 0..200 {
            let t = -1.5 + 3.0 * f64::from(i) / 199.0;
            let q = Joints::new(t, t, 0.7);
            let p = arm.forward(&q);
            let back = arm
                .inverse(&p, Branch::default())
                .unwrap_or_else(|e| panic!("θ1 = θ2 = {t}: {e}"));
            let e = (arm.forward(&back) - p).norm();
            assert!(e <= 1e-10 * 80_000.0, "θ1 = θ2 = {t}: {e:e} m");
        }
    }

    /// Found by review: a far `theta3_near` was accepted and its 2π turns ate the
    /// digits of θ3 (FK(q) off by 0.72 m at 1e17); and x = −0 gave θ3 = −π.
    #[test]
    fn far_theta3_near_is_refused_and_the_cut_is_plus_pi() {
        let arm = Arm::default();
        let guard = SingularityGuard::default();
        let cart = CartesianState {
            p: Vec3::new(0.2, 0.3, 0.1),
            ..CartesianState::default()
        };
        let branch = Branch::default();
        for near in [1e5, -9.9e5, MAX_UNWRAPPED_ANGLE] {
            let js = arm.inverse_state(&cart, branch, near, &guard).unwrap();
            assert!((js.q.z - near).abs() <= PI, "{near}: {}", js.q.z);
            let e = (arm.forward(&js.q) - cart.p).norm();
            assert!(e < 1e-9, "theta3_near = {near}: FK error {e:e} m");
        }
        for near in [1.0000001e6, -1e9, 1e300] {
            let e = arm.inverse_state(&cart, branch, near, &guard).unwrap_err();
            assert!(
                matches!(
                    e,
                    KinematicsError::AngleTooLarge {
                        field: "theta3_near",
                        ..
                    }
                ),
                "{e}"
            );
            assert!(e.to_string().contains("must be at most 1000000 rad"), "{e}");
        }
        let q = arm.inverse(&Vec3::new(-0.0, -0.4, 0.1), branch).unwrap();
        assert_eq!(q.z, PI);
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

    /// `inverse` and `inverse_state` run compiled for AVX2 where the CPU has it
    /// (`lanes::run_scalar_in_best`); their results must be, to the bit, those of the
    /// same code compiled for the crate's target (`lanes::out_of_line`, which the
    /// CPUs without AVX2 run), errors included: on random points inside, outside and
    /// at the edge of the reach, on the yaw axis, NaN, on every branch, and on
    /// reachable states (from FK of random joint states) and random ones, with far
    /// reference angles too. The two builds are made here directly (whatever
    /// `SCARA3D_DISABLE_AVX2` says), so the comparison runs wherever the CPU has
    /// AVX2. It guards against the compiler building the two differently (a
    /// contraction into a fused multiply-add, another libm routine); an explicit
    /// `mul_add` is correctly rounded by both and would not show.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_build_of_the_one_point_calls_is_the_portable_one_to_the_bit() {
        // (Without AVX2 there is one build only, and nothing to compare.)
        let Some(v3) = pulp::x86::V3::try_new() else {
            return;
        };
        let arm = Arm {
            l1: 0.32,
            l2: 0.27,
            base: Vec3::new(0.01, -0.02, 0.05),
            tool: super::super::ToolOffset {
                d_r: 0.03,
                d_z: -0.04,
            },
            ..Arm::default()
        };
        let guard = SingularityGuard::default();
        let mut next = super::super::test_util::lcg(0x0123_4567_89ab_cdef);
        let mut rng = |lo: f64, hi: f64| lo + (hi - lo) * next();
        let (mut solved, mut refused, mut states) = (0, 0, 0);
        for i in 0..6000 {
            let mut p = Vec3::new(rng(-0.7, 0.7), rng(-0.7, 0.7), rng(-0.6, 0.7));
            match i % 50 {
                0 => p.y = f64::NAN,
                1 => p = Vec3::new(arm.base.x, arm.base.y, p.z),
                _ => {}
            }
            let branch = Branch::ALL[i % 4];
            let a = v3.vectorize(|| arm.inverse_here(&p, branch));
            let b = lanes::out_of_line(|| arm.inverse_here(&p, branch));
            // (Debug: NaN is not equal to itself; the digits round-trip.)
            assert_eq!(format!("{:?}", arm.inverse(&p, branch)), format!("{b:?}"));
            match (&a, &b) {
                (Ok(a), Ok(b)) => {
                    solved += 1;
                    assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{p:?}");
                }
                (Err(a), Err(b)) => {
                    refused += 1;
                    assert_eq!(a.to_string(), b.to_string());
                }
                _ => panic!("{p:?} on {branch:?}: {a:?} vs {b:?}"),
            }
            let v = |k: f64, rng: &mut dyn FnMut(f64, f64) -> f64| {
                Vec3::new(rng(-k, k), rng(-k, k), rng(-k, k))
            };
            // Every other state from a joint state (mostly reachable on its branch).
            let cart = if i % 2 == 0 {
                let js = JointState {
                    q: Vec3::new(rng(-3.0, 3.0), rng(-3.0, 3.0), rng(-3.1, 3.1)),
                    qd: v(2.0, &mut rng),
                    qdd: v(20.0, &mut rng),
                    qddd: v(200.0, &mut rng),
                };
                arm.forward_state(&js)
            } else {
                CartesianState {
                    p,
                    v: v(1.0, &mut rng),
                    a: v(10.0, &mut rng),
                    j: v(100.0, &mut rng),
                }
            };
            let near = if i % 3 == 0 { rng(-40.0, 40.0) } else { 0.0 };
            let a = v3.vectorize(|| arm.inverse_state_here(&cart, branch, near, &guard));
            let b = lanes::out_of_line(|| arm.inverse_state_here(&cart, branch, near, &guard));
            match (&a, &b) {
                (Ok(a), Ok(b)) => {
                    states += 1;
                    for (x, y) in [(a.q, b.q), (a.qd, b.qd), (a.qdd, b.qdd), (a.qddd, b.qddd)] {
                        assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "{cart:?}");
                    }
                }
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                _ => panic!("{cart:?} on {branch:?}: {a:?} vs {b:?}"),
            }
        }
        assert!(solved > 1500 && refused > 1500, "{solved} / {refused}");
        assert!(states > 1000, "{states} joint states compared");
    }
}
