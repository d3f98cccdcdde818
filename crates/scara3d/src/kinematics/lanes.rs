//! The IK and the joint-state kernel written once over a number type [`Real`]: `f64`
//! for one point, [`F4`] for four at a time, and on x86-64 CPUs with AVX2 (pulp's V3)
//! `lanes_avx2::Y4`, the same four lanes in one 256-bit register (chosen at run
//! time: [`Lanes`] says which, and the batch callers, `Sampler::fill`,
//! `Trajectory::fill_split`, `Arm::inverse_many` and the cubic spline's
//! `Curve::eval4`, go through [`run_in_best_lanes`], which picks `Avx2` where the
//! CPU has it). The arc-length inversion's warm step, the Cartesian state and the
//! reference angles of `fill_split` are written over [`Real`] too, next to their
//! scalar uses (path/arclength.rs, plan/trajectory.rs).
//!
//! [`F4`] is `wide::f64x4`: four `f64` lanes in explicit SIMD registers (two SSE2
//! registers on baseline x86-64, one AVX register when built with
//! `-C target-cpu=native`, NEON on aarch64), whose add, sub, mul, div, sqrt, abs,
//! copysign, comparisons and blends are the IEEE operations lane by lane (max/min
//! with `f64::max`'s NaN rule). The kernels call them in the `f64` instance's order,
//! so lane `i` of a result depends only on lane `i` of the inputs and equals, bit
//! for bit, what the `f64` instance computes for that input: batching changes the
//! speed, never a number (tested). `Y4` performs the same operations with the same
//! result bits (tested op by op against [`F4`], NaN, zeros and infinities
//! included), so which lanes a CPU has changes no number either.
//!
//! The kernels have no error paths: a point or state needing one (on the yaw axis,
//! unreachable, near a singularity, coordinates beyond ~1e145, a rate that
//! overflows) makes them return `None`, and the caller takes the scalar path of
//! [`super::Arm::inverse_state`], which names the error or handles the special case.

use super::arm::{Arm, Branch, Elbow, Reach, SingularityGuard};
use super::trig::{atan2, atan2_select};
use crate::math::Vec3;
use std::f64::consts::{PI, TAU};
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// A number type the kernels run on: `f64`, or four lanes of it ([`F4`]). Every
/// operation is IEEE 754's, lane by lane.
pub(crate) trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A comparison's result: `bool`, or a lane mask.
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// Every lane `v`, as a value of `self`'s type (`self` only carries the type's
    /// context, such as a SIMD token: its lanes are not read).
    fn lit(self, v: f64) -> Self;
    /// √x (IEEE, correctly rounded).
    fn sqrt(self) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// `f64::max` lane by lane (a NaN operand gives the other).
    fn max(self, other: Self) -> Self;
    /// `f64::min` lane by lane (a NaN operand gives the other).
    fn min(self, other: Self) -> Self;
    /// |self| with the sign bit of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// self > other.
    fn gt(self, other: Self) -> Self::Mask;
    /// self ≥ other.
    fn ge(self, other: Self) -> Self::Mask;
    /// self < other.
    fn lt(self, other: Self) -> Self::Mask;
    /// self ≤ other.
    fn le(self, other: Self) -> Self::Mask;
    /// self ≠ other (true for NaN).
    fn ne(self, other: Self) -> Self::Mask;
    /// `a` where `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// Whether `m` holds in every lane.
    fn all(m: Self::Mask) -> bool;
    /// atan2(self, x), rad: the same bits for `f64` ([`atan2`], branchy, faster
    /// alone) and [`F4`] ([`atan2_select`], branch-free).
    fn atan2(self, x: Self) -> Self;
    /// `f` lane by lane over two operands (for rare fix-ups: not vectorised).
    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self;
}

/// The [`Real`] methods that are the type's own methods of the same name (IEEE
/// for `f64`; lane by lane, with `f64::max`'s NaN rule, for [`F4`]).
macro_rules! forward_inherent {
    ($t:ty) => {
        #[inline(always)]
        fn sqrt(self) -> $t {
            <$t>::sqrt(self)
        }
        #[inline(always)]
        fn abs(self) -> $t {
            <$t>::abs(self)
        }
        #[inline(always)]
        fn max(self, other: $t) -> $t {
            <$t>::max(self, other)
        }
        #[inline(always)]
        fn min(self, other: $t) -> $t {
            <$t>::min(self, other)
        }
        #[inline(always)]
        fn copysign(self, sign: $t) -> $t {
            <$t>::copysign(self, sign)
        }
    };
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn lit(self, v: f64) -> f64 {
        v
    }
    forward_inherent!(f64);
    #[inline(always)]
    fn gt(self, other: f64) -> bool {
        self > other
    }
    #[inline(always)]
    fn ge(self, other: f64) -> bool {
        self >= other
    }
    #[inline(always)]
    fn lt(self, other: f64) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: f64) -> bool {
        self <= other
    }
    #[inline(always)]
    fn ne(self, other: f64) -> bool {
        self != other
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m { a } else { b }
    }
    #[inline(always)]
    fn all(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn atan2(self, x: f64) -> f64 {
        atan2(self, x)
    }
    #[inline(always)]
    fn zip(self, other: f64, f: impl Fn(f64, f64) -> f64) -> f64 {
        f(self, other)
    }
}

/// Number of lanes of [`F4`].
pub(crate) const LANES: usize = 4;

/// Four `f64` lanes (`wide`'s portable SIMD type: two SSE2 registers on baseline
/// x86-64, one AVX register with `-C target-cpu=native`, NEON on aarch64).
pub(crate) type F4 = wide::f64x4;

/// The comparisons of [`F4`]: `wide`'s lane masks (all ones where true).
macro_rules! lane_comparisons {
    ($($name:ident $simd:ident),*) => {
        $(
            #[inline(always)]
            fn $name(self, other: F4) -> F4 {
                self.$simd(other)
            }
        )*
    };
}

impl Real for F4 {
    type Mask = F4;
    #[inline(always)]
    fn lit(self, v: f64) -> F4 {
        F4::splat(v)
    }
    forward_inherent!(F4);
    lane_comparisons!(gt simd_gt, ge simd_ge, lt simd_lt, le simd_le, ne simd_ne);
    #[inline(always)]
    fn select(m: F4, a: F4, b: F4) -> F4 {
        wide::Select::select(m, a, b)
    }
    #[inline(always)]
    fn all(m: F4) -> bool {
        F4::all(m)
    }
    #[inline(always)]
    fn atan2(self, x: F4) -> F4 {
        atan2_select(self, x)
    }
    #[inline]
    fn zip(self, other: F4, f: impl Fn(f64, f64) -> f64) -> F4 {
        let (a, b) = (self.to_array(), other.to_array());
        F4::new(std::array::from_fn(|i| f(a[i], b[i])))
    }
}

/// A lane type and how four `f64`s go in and out of it: [`Portable`] ([`F4`]), or
/// `Avx2` (`lanes_avx2::Y4`, on CPUs that have AVX2, FMA, BMI1/2 and LZCNT).
pub(crate) trait Lanes: Copy {
    /// The lane type.
    type L: Real;
    /// The lanes `a`.
    fn load(self, a: [f64; LANES]) -> Self::L;
    /// The lanes of `x`.
    fn store(x: Self::L) -> [f64; LANES];
    /// The 4×4 transpose of `rows`: lane j of result i is lane i of `rows[j]`.
    fn transpose(self, rows: [Self::L; LANES]) -> [Self::L; LANES];
}

/// [`F4`]: `wide`'s lanes as the crate was compiled (two SSE2 registers on
/// baseline x86-64).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Portable;

impl Lanes for Portable {
    type L = F4;
    #[inline(always)]
    fn load(self, a: [f64; LANES]) -> F4 {
        F4::new(a)
    }
    #[inline(always)]
    fn store(x: F4) -> [f64; LANES] {
        x.to_array()
    }
    #[inline(always)]
    fn transpose(self, rows: [F4; LANES]) -> [F4; LANES] {
        let [a, b, c, d] = rows.map(F4::to_array);
        [
            F4::new([a[0], b[0], c[0], d[0]]),
            F4::new([a[1], b[1], c[1], d[1]]),
            F4::new([a[2], b[2], c[2], d[2]]),
            F4::new([a[3], b[3], c[3], d[3]]),
        ]
    }
}

/// A batch computation written once for any [`Lanes`]: what
/// [`run_in_best_lanes`] runs.
pub(crate) trait LanesOp {
    /// The result.
    type Output;
    /// The computation in the lanes of `kind` (`#[inline(always)]` in every impl,
    /// so that inside `V3::vectorize` it is compiled for AVX2).
    fn run<K: Lanes>(self, kind: K) -> Self::Output;
}

/// Runs `op` in the lanes of this CPU: AVX2's inside `pulp::x86::V3::vectorize`
/// (so that `op`'s inline code is compiled for those features) where
/// `lanes_avx2::Avx2::detect` finds them, else [`Portable`]. The same results
/// either way, to the bit.
#[inline]
pub(crate) fn run_in_best_lanes<Op: LanesOp>(op: Op) -> Op::Output {
    #[cfg(target_arch = "x86_64")]
    if let Some(avx2) = super::lanes_avx2::Avx2::detect() {
        return avx2.0.vectorize(InAvx2 { op, avx2 });
    }
    op.run(Portable)
}

/// Runs the scalar code `f` compiled for the V3 level (AVX2, FMA, …) where
/// `lanes_avx2::Avx2::detect` finds it (and `SCARA3D_DISABLE_AVX2` does not turn it
/// off), else as compiled for the crate's target, out of line ([`out_of_line`]):
/// one call either way, for a function inlined into its callers.
///
/// The one-point entry points `Arm::inverse` and `Arm::inverse_state` go through it:
/// the VEX encoding's three-operand instructions save the register copies of SSE2's
/// two-operand ones (sixteenth session: `ik_one_branch` 39.5 → 35.4 ns by `ops`,
/// 452 → 339 instructions; `inverse_state` 83.4 → 65.3 ns by `ops`, 84 → 68–72 ns
/// by criterion). The results are the same to the bit either way: Rust never
/// contracts `a * b + c` into a fused multiply-add (an explicit `mul_add` is
/// correctly rounded by either build), and a test compares the two builds. Not
/// `Arm::pose_jacobian` nor `Arm::solutions`: their results (176 and 136 bytes),
/// returned through memory from a call they are no longer inlined into, cost more
/// than the encoding saved (`pose_jacobian` 31.0 → 36.6 ns by criterion).
#[inline(always)]
pub(crate) fn run_scalar_in_best<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if let Some(avx2) = super::lanes_avx2::Avx2::detect() {
        return avx2.0.vectorize(f);
    }
    out_of_line(f)
}

/// `f()` in a function of its own, compiled for the crate's target: the portable
/// side of [`run_scalar_in_best`].
#[inline(never)]
pub(crate) fn out_of_line<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// `op` in the AVX2 lanes, as the function `V3::vectorize` compiles for them.
#[cfg(target_arch = "x86_64")]
struct InAvx2<Op> {
    op: Op,
    avx2: super::lanes_avx2::Avx2,
}

#[cfg(target_arch = "x86_64")]
impl<Op: LanesOp> pulp::NullaryFnOnce for InAvx2<Op> {
    type Output = Op::Output;
    #[inline(always)]
    fn call(self) -> Op::Output {
        self.op.run(self.avx2)
    }
}

/// A vector of three [`Real`]s (x, y, z, or the arm-frame u, e, z).
pub(crate) type V<T> = [T; 3];

/// The x, y and z of four vectors as three lane values of `kind`.
#[inline(always)]
pub(crate) fn load3<K: Lanes>(kind: K, v: [&Vec3; LANES]) -> [K::L; 3] {
    [
        kind.load([v[0].x, v[1].x, v[2].x, v[3].x]),
        kind.load([v[0].y, v[1].y, v[2].y, v[3].y]),
        kind.load([v[0].z, v[1].z, v[2].z, v[3].z]),
    ]
}

/// The lanes of three lane values.
#[inline(always)]
pub(crate) fn store3<K: Lanes>(v: &[K::L; 3]) -> [[f64; LANES]; 3] {
    [K::store(v[0]), K::store(v[1]), K::store(v[2])]
}

/// Sines, cosines and the two singular factors of one configuration (per lane),
/// computed once and shared by J, J⁻¹, J̇ and the differential maps; `Trig` in
/// arm.rs is the `f64` instance.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TrigL<T> {
    /// sin θ1, cos θ1.
    pub(crate) s1: T,
    pub(crate) c1: T,
    /// sin θ2, cos θ2.
    pub(crate) s2: T,
    pub(crate) c2: T,
    /// sin θ3, cos θ3.
    pub(crate) s3: T,
    pub(crate) c3: T,
    /// Signed radius r = L1 C1 + L2 C2 + d_r (from the IK: ±ρ), m.
    pub(crate) r: T,
    /// D = sin(θ2 − θ1) = S2 C1 − C2 S1.
    pub(crate) d: T,
    /// cos(θ2 − θ1) = C2 C1 + S2 S1.
    pub(crate) cd: T,
}

impl<T: Real> TrigL<T> {
    /// From the sines and cosines `[S1, C1, S2, C2, S3, C3]` of the joint angles:
    /// r = L1 C1 + L2 C2 + d_r, D = S2 C1 − C2 S1, cos(θ2 − θ1) = C2 C1 + S2 S1.
    #[inline(always)]
    pub(crate) fn from_parts(arm: &Arm, [s1, c1, s2, c2, s3, c3]: [T; 6]) -> TrigL<T> {
        let k = |v| s1.lit(v);
        TrigL {
            s1,
            c1,
            s2,
            c2,
            s3,
            c3,
            r: k(arm.l1) * c1 + k(arm.l2) * c2 + k(arm.tool.d_r),
            d: s2 * c1 - c2 * s1,
            cd: c2 * c1 + s2 * s1,
        }
    }
}

/// The tool point FK(q) from shared trig, world frame, m.
#[inline(always)]
pub(crate) fn point_from<T: Real>(arm: &Arm, t: &TrigL<T>) -> V<T> {
    let k = |v| t.r.lit(v);
    [
        k(arm.base.x) + t.r * t.s3,
        k(arm.base.y) + t.r * t.c3,
        k(arm.base.z) + k(arm.l1) * t.s1 + k(arm.l2) * t.s2 + k(arm.tool.d_z),
    ]
}

/// The entries of J (m/rad), row by row, from shared trig (module doc of
/// jacobian.rs).
#[inline(always)]
pub(crate) fn j_entries<T: Real>(arm: &Arm, t: &TrigL<T>) -> [T; 9] {
    let (l1, l2) = (t.r.lit(arm.l1), t.r.lit(arm.l2));
    [
        -l1 * t.s3 * t.s1,
        -l2 * t.s3 * t.s2,
        t.c3 * t.r,
        -l1 * t.c3 * t.s1,
        -l2 * t.c3 * t.s2,
        -t.s3 * t.r,
        l1 * t.c1,
        l2 * t.c2,
        t.r.lit(0.0),
    ]
}

/// The entries of J⁻¹ (rad/m), row by row, from shared trig; the caller has checked
/// r ≠ 0 and D ≠ 0.
#[inline(always)]
pub(crate) fn jinv_entries<T: Real>(arm: &Arm, t: &TrigL<T>) -> [T; 9] {
    let one = t.d.lit(1.0);
    let a = one / (t.d.lit(arm.l1) * t.d);
    let b = one / (t.d.lit(arm.l2) * t.d);
    let ir = one / t.r;
    [
        t.s3 * t.c2 * a,
        t.c3 * t.c2 * a,
        t.s2 * a,
        -t.s3 * t.c1 * b,
        -t.c3 * t.c1 * b,
        -t.s1 * b,
        t.c3 * ir,
        -t.s3 * ir,
        t.r.lit(0.0),
    ]
}

/// The IK of the kernel: the angles and the sines and cosines from the geometry
/// (not from the angles) that the derivative maps use.
#[derive(Clone, Copy, Debug)]
pub(crate) struct IkLanes<T> {
    /// θ1, θ2, θ3, rad, in (−π, π].
    pub(crate) q: V<T>,
    /// The sines and cosines.
    pub(crate) t: TrigL<T>,
}

/// atan2's −π (the cut approached from below) as π, so angles lie in (−π, π].
#[inline(always)]
fn fold_pi<T: Real>(a: T) -> T {
    T::select(a.le(a.lit(-PI)), a.lit(PI), a)
}

/// Whether every lane of the squared norm `q` lies where its plain square root is
/// exact to rounding (elsewhere the scalar path uses `hypot`).
#[inline(always)]
fn plain_norm_range<T: Real>(q: T) -> bool {
    T::all(q.gt(q.lit(1e-290)) & q.lt(q.lit(1e290)))
}

/// The closed-form IK of `p` (world frame, m) on `branch`, lane by lane, or `None`
/// when some lane needs the scalar path (on the yaw axis, unreachable by more than
/// the tolerance, coordinates beyond ~1e145 or NaN). The heading part is that of
/// the scalar IK in inverse.rs, operation for operation; the rest is [`planar`],
/// which both share.
#[inline(always)]
pub(crate) fn ik_kernel<T: Real>(arm: &Arm, branch: Branch, p: &V<T>) -> Option<IkLanes<T>> {
    let k = |v| p[0].lit(v);
    let (l1, l2) = (arm.l1, arm.l2);
    let dx = p[0] - k(arm.base.x);
    let dy = p[1] - k(arm.base.y);
    let dz = p[2] - k(arm.base.z) - k(arm.tool.d_z);
    let q = dx * dx + dy * dy;
    if !plain_norm_range(q) {
        return None;
    }
    let rho = q.sqrt();
    let t = dx.atan2(dy);
    let (s, c) = (dx / rho, dy / rho);
    let (theta3, s3, c3, r) = match branch.reach {
        Reach::Front => (fold_pi(t), s, c, rho),
        // t − π rounds to −π for 0 < t < 2.2e-16: folded to +π as well.
        Reach::Back => (
            fold_pi(T::select(t.le(k(0.0)), t + k(PI), t - k(PI))),
            -s,
            -c,
            -rho,
        ),
    };
    let w = r - k(arm.tool.d_r);
    let dist2 = w * w + dz * dz;
    if !plain_norm_range(dist2) {
        return None;
    }
    let [near, far] = super::inverse::reach_squared(l1, l2);
    if !T::all(dist2.le(k(far)) & dist2.ge(k(near))) {
        return None;
    }
    let ik = planar(arm, branch, [theta3, s3, c3, r], w, dz, dist2);
    // A defence: with the lengths validated nothing here overflows, but a NaN angle
    // must never leave the kernel as a solution (the scalar path names it).
    let zero = k(0.0);
    if !T::all(!(ik.q[0] * zero).ne(zero) & !(ik.q[1] * zero).ne(zero)) {
        return None;
    }
    Some(ik)
}

/// The planar two-link problem in the arm plane, L1 (C1, S1) + L2 (C2, S2) = (w, dz),
/// for a point at squared distance `dist2` = w² + dz² (m²) inside the reachable annulus (the
/// caller has checked it), given the heading part [θ3 (rad), S3, C3, r = ±ρ (m)]:
/// the IK of the kernel and of the scalar `Arm::ik_raw`, written once.
///
/// cos and |sin| of the relative angle θ2a = θ2 − θ1; the sine from the factored
/// form sin² = (outer² − d²)(d² − inner²) / (2 L1 L2)² (1/(2 L1 L2) does not depend
/// on the point: off the critical path), with d² = w² + dz² as rounded: no square
/// root waits in the chain, and (outer − d)(outer + d) with d = √(d²), the form
/// before, rounds no better near the boundary, its d carrying d²'s rounding (both
/// within 4e-8 of |sin| computed exactly from w and dz, at 1e-16 to 1e-2 of the
/// reach from stretched or folded: 100,000 points, tenth session). θ1 =
/// atan2(dz, w) − atan2(L2 s, L1 + L2 c) as one angle difference: atan2(y1, x1) −
/// atan2(y2, x2) = atan2(y1 x2 − x1 y2, x1 x2 + y1 y2), whose arguments over their
/// norm are cos θ1 and sin θ1. Link 2's absolute direction is link 1's turned by
/// θ2 − θ1: C2 = C1 c − S1 s, S2 = S1 c + C1 s; θ2 takes the same rotation of the
/// unnormalised (x, y) (atan2 ignores the scale), so neither angle waits for the
/// norm. (x, y) = (0, 0) only with the wrist on the shoulder: θ1 = 0 there. The norm
/// needs no square root: (x, y) is (w, dz) times the conjugate of (x2, y2) as complex
/// numbers, and |(x2, y2)|² = L1² + 2 L1 L2 c + L2² (c² + s²) = d² by the law of
/// cosines, so |(x, y)| = d · d = w² + dz² (to rounding). `clamp(−1, 1)` is written
/// as max/min (the same for the finite values here).
#[inline(always)]
pub(crate) fn planar<T: Real>(
    arm: &Arm,
    branch: Branch,
    [theta3, s3, c3, r]: [T; 4],
    w: T,
    dz: T,
    dist2: T,
) -> IkLanes<T> {
    let k = |v| w.lit(v);
    let (l1, l2) = (arm.l1, arm.l2);
    let outer = l1 + l2;
    let inner = (l1 - l2).abs();
    let inv_denom = 1.0 / (2.0 * l1 * l2);
    let c = ((dist2 - k(l1 * l1) - k(l2 * l2)) * k(inv_denom))
        .max(k(-1.0))
        .min(k(1.0));
    let a = (k(outer * outer) - dist2).max(k(0.0));
    let b = (dist2 - k(inner * inner)).max(k(0.0));
    let root = (a * b).sqrt();
    let s_abs = root * k(inv_denom);
    // L2 s as one product of the root (L2/(2 L1 L2) does not depend on the point):
    // a multiplication fewer between the square root and the atan2s.
    let y2_abs = root * k(inv_denom * l2);
    let (s, y2) = match branch.elbow {
        Elbow::Down => (s_abs, y2_abs),
        Elbow::Up => (-s_abs, -y2_abs),
    };
    let x2 = k(l1) + k(l2) * c;
    let (x, y) = (w * x2 + dz * y2, dz * x2 - w * y2);
    let zero = k(0.0);
    let nonzero = x.ne(zero) | y.ne(zero);
    let (x, y) = (T::select(nonzero, x, k(1.0)), T::select(nonzero, y, zero));
    let theta1 = fold_pi(y.atan2(x));
    let theta2 = fold_pi((y * c + x * s).atan2(x * c - y * s));
    let inv_n = T::select(nonzero, k(1.0) / (w * w + dz * dz), k(1.0));
    let (c1, s1) = (x * inv_n, y * inv_n);
    let (c2, s2) = (c1 * c - s1 * s, s1 * c + c1 * s);
    IkLanes {
        q: [theta1, theta2, theta3],
        t: TrigL {
            s1,
            c1,
            s2,
            c2,
            s3,
            c3,
            r,
            d: s,
            cd: c,
        },
    }
}

/// The joint state (rad, rad/s, rad/s², rad/s³) of the kernel.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StateLanes<T> {
    pub(crate) q: V<T>,
    pub(crate) qd: V<T>,
    pub(crate) qdd: V<T>,
    pub(crate) qddd: V<T>,
}

/// Components of a world-frame vector in the arm frame: radial u = (S3, C3, 0),
/// tangential e = (C3, −S3, 0), vertical z (same unit as `v`).
#[inline(always)]
fn to_arm_frame<T: Real>(t: &TrigL<T>, v: &V<T>) -> V<T> {
    [t.s3 * v[0] + t.c3 * v[1], t.c3 * v[0] - t.s3 * v[1], v[2]]
}

/// J⁻¹ (rad/m) for vectors in the arm frame: J⁻¹ w = ((w_u C2 + w_z S2)/(L1 D),
/// −(w_u C1 + w_z S1)/(L2 D), w_e/r), with the reciprocals taken once.
#[derive(Clone, Copy)]
struct JinvArm<T> {
    a: T,
    b: T,
    ir: T,
}

impl<T: Real> JinvArm<T> {
    #[inline(always)]
    fn new(arm: &Arm, t: &TrigL<T>) -> JinvArm<T> {
        let one = t.d.lit(1.0);
        JinvArm {
            a: one / (t.d.lit(arm.l1) * t.d),
            b: one / (t.d.lit(arm.l2) * t.d),
            ir: one / t.r,
        }
    }

    #[inline(always)]
    fn apply(&self, t: &TrigL<T>, w: &V<T>) -> V<T> {
        [
            (w[0] * t.c2 + w[2] * t.s2) * self.a,
            -(w[0] * t.c1 + w[2] * t.s1) * self.b,
            w[1] * self.ir,
        ]
    }
}

/// J̇ q̇ (m/s²) in the arm frame for q̇ = `qd` (rad/s): with m_i = C_i u + S_i z and
/// ṙ = −L1 S1 θ̇1 − L2 S2 θ̇2, J̇ q̇ = −L1 θ̇1² m1 − L2 θ̇2² m2 + 2 ṙ θ̇3 e − r θ̇3² u.
#[inline(always)]
fn jdot_qd_arm<T: Real>(arm: &Arm, t: &TrigL<T>, qd: &V<T>) -> V<T> {
    let (k1, k2) = (qd[0].lit(arm.l1) * qd[0], qd[0].lit(arm.l2) * qd[1]);
    let (k1w, k2w) = (k1 * qd[0], k2 * qd[1]);
    let rd = -(k1 * t.s1) - k2 * t.s2;
    [
        -(k1w * t.c1) - k2w * t.c2 - t.r * qd[2] * qd[2],
        qd[0].lit(2.0) * rd * qd[2],
        -(k1w * t.s1) - k2w * t.s2,
    ]
}

/// c = 2 J̇ q̈ + J̈ q̇ (m/s³) in the arm frame (u, e, z), so that p⃛ = J q⃛ + c; the
/// derivation is in [`Arm::inverse_state`]'s documentation.
#[inline(always)]
pub(crate) fn third_order_arm<T: Real>(arm: &Arm, t: &TrigL<T>, qd: &V<T>, qdd: &V<T>) -> V<T> {
    let (l1, l2) = (qd[0].lit(arm.l1), qd[0].lit(arm.l2));
    let three = qd[0].lit(3.0);
    let [w1, w2, w3] = *qd;
    let [a1, a2, a3] = *qdd;
    let (s1, c1, s2, c2, r) = (t.s1, t.c1, t.s2, t.c2, t.r);
    let rd = -l1 * s1 * w1 - l2 * s2 * w2;
    let rdd = -l1 * (c1 * w1 * w1 + s1 * a1) - l2 * (c2 * w2 * w2 + s2 * a2);
    let cu = l1 * s1 * w1 * w1 * w1 + l2 * s2 * w2 * w2 * w2
        - three * (l1 * c1 * w1 * a1 + l2 * c2 * w2 * a2)
        - three * rd * w3 * w3
        - three * r * w3 * a3;
    let ce = three * rdd * w3 + three * rd * a3 - r * w3 * w3 * w3;
    let cz = -l1 * c1 * w1 * w1 * w1
        - l2 * c2 * w2 * w2 * w2
        - three * (l1 * s1 * w1 * a1 + l2 * s2 * w2 * a2);
    [cu, ce, cz]
}

#[inline(always)]
fn sub3<T: Real>(a: &V<T>, b: &V<T>) -> V<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Whether every lane of every component is finite.
#[inline(always)]
fn finite3<T: Real>(v: &V<T>) -> bool {
    let zero = v[0].lit(0.0);
    let z = v[0] * zero + v[1] * zero + v[2] * zero;
    // z is ±0 where finite, NaN elsewhere (NaN ≠ 0 fails the test).
    T::all(!z.ne(zero))
}

/// The rates of the joint state (rad/s, rad/s², rad/s³) from the sines and cosines
/// `t` and the Cartesian rates ṗ, p̈, p⃛ (m/s, m/s², m/s³): q̇ = J⁻¹ ṗ,
/// q̈ = J⁻¹ (p̈ − J̇ q̇), q⃛ = J⁻¹ (p⃛ − c), all in the arm frame (derivation in
/// [`Arm::inverse_state`]). The caller has checked the singularity guard; no test
/// here.
#[inline(always)]
pub(crate) fn rates<T: Real>(arm: &Arm, t: &TrigL<T>, [v, a, j]: [&V<T>; 3]) -> [V<T>; 3] {
    let ji = JinvArm::new(arm, t);
    let qd = ji.apply(t, &to_arm_frame(t, v));
    let qdd = ji.apply(t, &sub3(&to_arm_frame(t, a), &jdot_qd_arm(arm, t, &qd)));
    let c = third_order_arm(arm, t, &qd, &qdd);
    let qddd = ji.apply(t, &sub3(&to_arm_frame(t, j), &c));
    [qd, qdd, qddd]
}

/// θ3 moved by the 2π turns nearest to `near` (rad): `round` is a library call on
/// baseline x86-64, so it is skipped when the quotient rounds to 0 anyway.
#[inline(always)]
pub(crate) fn unwrap_theta3(z: f64, near: f64) -> f64 {
    let turns = (near - z) * (1.0 / TAU);
    if turns.abs() >= 0.5 {
        z + TAU * turns.round()
    } else {
        z
    }
}

/// The whole joint state of the kernel: IK, θ3 unwrapped to the 2π turn nearest
/// `near`, the singularity guard (that of `SingularityGuard::check_raw`), the rates.
/// Inputs must be finite and |`near`| ≤ [`super::MAX_UNWRAPPED_ANGLE`] (the caller
/// checks); `None` (a lane needing the scalar path's special case or error) sends the
/// caller to the scalar path.
#[inline(always)]
pub(crate) fn state_kernel<T: Real>(
    arm: &Arm,
    branch: Branch,
    guard: &SingularityGuard,
    [p, v, a, j]: [&V<T>; 4],
    near: T,
) -> Option<StateLanes<T>> {
    let IkLanes { mut q, t } = ik_kernel(arm, branch, p)?;
    // The 2π turns: only where some lane is half a turn or more from `near` (rare:
    // the reference wraps), lane by lane with `round`.
    let turns = (near - q[2]) * near.lit(1.0 / TAU);
    if !T::all(turns.abs().lt(near.lit(0.5))) {
        q[2] = q[2].zip(near, unwrap_theta3);
    }
    let (min_r, min_e) = (near.lit(guard.min_radius), near.lit(guard.min_elbow));
    // |r| and |D| at least the minimum and not zero (NaN fails).
    let zero = near.lit(0.0);
    let radius_ok = t.r.abs().ge(min_r) & t.r.ne(zero);
    let elbow_ok = t.d.abs().ge(min_e) & t.d.ne(zero);
    if !T::all(radius_ok & elbow_ok) {
        return None;
    }
    let [qd, qdd, qddd] = rates(arm, &t, [v, a, j]);
    if !(finite3(&qd) & finite3(&qdd) & finite3(&qddd)) {
        return None;
    }
    Some(StateLanes { q, qd, qdd, qddd })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::ToolOffset;
    use crate::math::{CartesianState, JointState, Joints, Vec3};

    /// A fixed-seed LCG in [lo, hi).
    fn lcg(seed: u64) -> impl FnMut(f64, f64) -> f64 {
        let mut x = seed;
        move |lo, hi| {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            lo + (hi - lo) * ((x >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    fn arm() -> Arm {
        Arm {
            l1: 0.32,
            l2: 0.27,
            base: Vec3::new(0.01, -0.02, 0.05),
            tool: ToolOffset {
                d_r: 0.03,
                d_z: -0.04,
            },
            ..Arm::default()
        }
    }

    /// Cartesian states from random joint states (FK and the forward differential
    /// map: an independent route to valid inputs) on every branch, some far from the
    /// reference so that θ3 needs a 2π turn.
    fn states(n: usize) -> Vec<(CartesianState, f64)> {
        let arm = arm();
        let mut rng = lcg(0x5eed_1234_abcd_0001);
        let mut out = Vec::new();
        while out.len() < n {
            let q = Joints::new(rng(-3.0, 3.0), rng(-3.0, 3.0), rng(-3.1, 3.1));
            let v = |rng: &mut dyn FnMut(f64, f64) -> f64, k: f64| {
                Vec3::new(rng(-k, k), rng(-k, k), rng(-k, k))
            };
            let js = JointState {
                q,
                qd: v(&mut rng, 2.0),
                qdd: v(&mut rng, 20.0),
                qddd: v(&mut rng, 200.0),
            };
            let near = q.z
                + if out.len() % 3 == 0 {
                    rng(-40.0, 40.0)
                } else {
                    0.0
                };
            out.push((arm.forward_state(&js), near));
        }
        out
    }

    /// Four lanes give, bit for bit, what four scalar calls of the public
    /// `inverse_state` give (whose fast path is the f64 instance of this kernel), on
    /// every branch; and the kernel agrees to the bit with the scalar path that names
    /// errors (`inverse_state_slow`: its own heading, norms with `hypot` and reach
    /// test, the shared `planar` and `rates`) wherever both solve, and declines
    /// exactly where that path errs. (The formulas themselves are checked against
    /// independent references elsewhere: FK round trips, the sines against std
    /// sin/cos of the angles, finite differences of the rates.)
    #[test]
    fn lanes_scalar_kernel_and_slow_path_agree_to_the_bit() {
        let arm = arm();
        let guard = SingularityGuard::default();
        let st = states(4000);
        let (mut batched, mut declined) = (0, 0);
        #[cfg(target_arch = "x86_64")]
        let mut avx2_compared = 0;
        for branch in Branch::ALL {
            for four in st.chunks_exact(LANES) {
                let carts: [CartesianState; LANES] = std::array::from_fn(|i| four[i].0);
                let nears: [f64; LANES] = std::array::from_fn(|i| four[i].1);
                let single: Vec<_> = four
                    .iter()
                    .map(|(c, n)| arm.inverse_state(c, branch, *n, &guard))
                    .collect();
                for ((c, n), one) in four.iter().zip(&single) {
                    let slow = arm.inverse_state_slow(c, branch, *n, &guard);
                    match (one, &slow) {
                        (Ok(a), Ok(b)) => assert_eq!(bits(a), bits(b), "{c:?} on {branch:?}"),
                        (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                        _ => panic!("{c:?} on {branch:?}: {one:?} vs {slow:?}"),
                    }
                }
                let portable = arm.inverse_state_x4(&carts, branch, nears, &guard);
                // The AVX2 lanes, where the CPU has them: the same bits, the same
                // declines.
                #[cfg(target_arch = "x86_64")]
                if let Some(avx2) = super::super::lanes_avx2::Avx2::detect() {
                    let wide = arm.inverse_state_lanes(avx2, &carts, branch, nears, &guard);
                    match (&wide, &portable) {
                        (Some(w), Some(p)) => {
                            for (w, p) in w.iter().zip(p) {
                                assert_eq!(bits(w), bits(p), "AVX2 on {branch:?}");
                            }
                        }
                        (None, None) => {}
                        _ => panic!("AVX2 and portable lanes disagree on {carts:?}"),
                    }
                    avx2_compared += 1;
                }
                match portable {
                    Some(lanes) => {
                        batched += 1;
                        for (l, one) in lanes.iter().zip(&single) {
                            let one = one.as_ref().expect("the lanes solved it");
                            assert_eq!(bits(l), bits(one), "on {branch:?}");
                        }
                    }
                    None => {
                        declined += 1;
                        assert!(single.iter().any(Result::is_err), "declined, all solve");
                    }
                }
            }
        }
        // Random states on a random branch: most are off the branch the state came
        // from, so both outcomes occur often.
        assert!(batched > 200 && declined > 200, "{batched} / {declined}");
        // Every group, on a CPU with AVX2 (the machines CI runs on have it).
        #[cfg(target_arch = "x86_64")]
        if super::super::lanes_avx2::Avx2::detect().is_some() {
            assert_eq!(avx2_compared, batched + declined);
        }
    }

    fn bits(js: &JointState) -> [u64; 12] {
        let v = [js.q, js.qd, js.qdd, js.qddd];
        std::array::from_fn(|i| v[i / 3][i % 3].to_bits())
    }

    /// The lanes decline (for the scalar path to handle) a lane on the yaw axis, a
    /// non-finite input and a far reference angle, while the other lanes are fine.
    #[test]
    fn one_special_lane_sends_all_four_to_the_scalar_path() {
        let arm = arm();
        let guard = SingularityGuard::default();
        let st = states(64);
        let branch = Branch::default();
        let four: Vec<_> = st
            .iter()
            .filter(|(c, n)| arm.inverse_state(c, branch, *n, &guard).is_ok())
            .take(LANES)
            .copied()
            .collect();
        let carts: [CartesianState; LANES] = std::array::from_fn(|i| four[i].0);
        let nears: [f64; LANES] = std::array::from_fn(|i| four[i].1);
        assert!(
            arm.inverse_state_x4(&carts, branch, nears, &guard)
                .is_some()
        );
        let mut on_axis = carts;
        on_axis[2].p = Vec3::new(arm.base.x, arm.base.y, 0.3);
        assert!(
            arm.inverse_state_x4(&on_axis, branch, nears, &guard)
                .is_none()
        );
        let mut nan = carts;
        nan[1].j.y = f64::NAN;
        assert!(arm.inverse_state_x4(&nan, branch, nears, &guard).is_none());
        let mut far = nears;
        far[3] = 2e6;
        assert!(arm.inverse_state_x4(&carts, branch, far, &guard).is_none());
    }

    /// `inverse_many` returns each point's `inverse` to the bit (in lanes of four and
    /// in the remainder, with the position limits' 2π shifts), and stops at the
    /// first point `inverse` refuses, with its index and error.
    #[test]
    fn batch_ik_is_pointwise_ik_to_the_bit_and_names_the_failing_point() {
        let mut arm = arm();
        arm.limits.position[2] = Some([0.0, 6.0]);
        let mut rng = lcg(0x0dd_ba11);
        let points: Vec<Vec3> = (0..1003)
            .map(|_| {
                let q = Joints::new(rng(-1.5, 1.5), rng(-3.0, 3.0), rng(-3.1, 3.1));
                arm.forward(&q)
            })
            .collect();
        let mut out = Vec::new();
        for branch in Branch::ALL {
            let want: Vec<_> = points.iter().map(|p| arm.inverse(p, branch)).collect();
            match want.iter().position(Result::is_err) {
                None => {
                    arm.inverse_many(&points, branch, &mut out)
                        .expect("all solve");
                    assert_eq!(out.len(), points.len());
                }
                Some(first) => {
                    let e = arm.inverse_many(&points, branch, &mut out).unwrap_err();
                    assert_eq!(e.index, first);
                    assert_eq!(Err(&e.error), want[first].as_ref());
                    assert_eq!(out.len(), first);
                }
            }
            for (got, want) in out.iter().zip(&want) {
                let want = want.as_ref().expect("solved before the first error");
                assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits));
            }
            // The portable lanes, which `inverse_many` leaves on a CPU with AVX2:
            // the same solutions and the same error.
            let mut portable = Vec::new();
            let r = arm.inverse_many_in(Portable, &points, branch, &mut portable);
            assert_eq!(
                r.map_err(|e| e.index).err(),
                want.iter().position(Result::is_err)
            );
            assert_eq!(portable.len(), out.len());
            for (a, b) in portable.iter().zip(&out) {
                assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
            }
        }
        // An unreachable point at index 6 (inside a lane group), a NaN at 9.
        let mut bad = points[..12].to_vec();
        bad[6] = Vec3::new(5.0, 0.0, 0.0);
        bad[9].y = f64::NAN;
        let e = arm
            .inverse_many(&bad, Branch::default(), &mut out)
            .unwrap_err();
        assert_eq!(e.index, 6, "{e}");
        assert!(e.to_string().starts_with("item 6 of the batch: "), "{e}");
        assert_eq!(out.len(), 6);
        bad[6] = points[6];
        let e = arm
            .inverse_many(&bad, Branch::default(), &mut out)
            .unwrap_err();
        assert_eq!((e.index, out.len()), (9, 9), "{e}");
    }

    /// On the back reach, atan2(dx, dy) − π rounds to −π for 0 < atan2 < 2.2e-16: θ3
    /// must still be in (−π, π] (here +π), in the scalar IK, the batch and the
    /// joint state alike.
    #[test]
    fn back_reach_theta3_is_never_minus_pi() {
        let arm = Arm::default();
        let back = Branch {
            reach: Reach::Back,
            ..Branch::default()
        };
        let p = Vec3::new(1e-20, 0.4, 0.1);
        let q = arm.inverse(&p, back).expect("reachable");
        assert_eq!(q.z, PI);
        let mut out = Vec::new();
        arm.inverse_many(&[p; 5], back, &mut out)
            .expect("reachable");
        assert!(out.iter().all(|b| b.z.to_bits() == PI.to_bits()), "{out:?}");
        let cart = CartesianState {
            p,
            v: Vec3::new(0.01, 0.02, 0.0),
            ..CartesianState::default()
        };
        let guard = SingularityGuard::default();
        let js = arm
            .inverse_state(&cart, back, 3.0, &guard)
            .expect("regular");
        assert_eq!(js.q.z, PI);
        let four = arm
            .inverse_state_x4(&[cart; LANES], back, [3.0; LANES], &guard)
            .expect("regular");
        assert!(four.iter().all(|j| j.q.z.to_bits() == PI.to_bits()));
    }
}
