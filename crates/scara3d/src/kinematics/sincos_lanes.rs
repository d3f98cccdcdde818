//! sin and cos of four angles at once, and forward kinematics with the singularity
//! factors of four joint vectors at once, for the per-sample checks.
//!
//! Every function here is written as the same scalar arithmetic repeated on the four
//! lanes of `[f64; 4]` arrays, with no branch on a lane's value (selects and sign
//! flips on the bits instead), so that LLVM vectorises it across the lanes: two lanes
//! per SSE2 register on baseline x86-64, four with AVX. Each lane's result depends on
//! that lane's input only, never on the other lanes (nor on whether they are padding),
//! so grouping samples differently never changes a result.
//!
//! sin/cos (in [`sin_cos_lanes`]): a Cody–Waite reduction by π/2 in three parts, the
//! quadrant k = round(|x|·2/π) by the 1.5·2⁵² addition (no libm `round`), the two
//! rounding errors of the reduction kept exactly (Fast2Sum) so the remainder
//! y0 + y1 is good to far beyond a double even next to a multiple of π/2; then the
//! minimax kernels of fdlibm (`__kernel_sin`, `__kernel_cos` with their coefficients,
//! in FreeBSD msun's branch-free form; Sun Microsystems, 1993: "Permission to use,
//! copy, modify, and distribute this software is freely granted, provided that this
//! notice is preserved"); the reduction constants are fdlibm's `__ieee754_rem_pio2`
//! ones. A lane with |x| > [`MAX_REDUCED`] (1.6e6 rad) or non-finite is recomputed by
//! `f64::sin_cos` on a cold path.
//!
//! Accuracy (tested against the platform's `f64::sin`/`f64::cos`, an independent
//! implementation, on 400 000 pseudo-random inputs over magnitudes up to 1.6e6 rad,
//! a few ulps either side of multiples of π/4 up to 1.6e6 rad, and at the doubles
//! nearest to k·π/2 with the smallest remainders for every k up to 1e6): within 1 ulp,
//! and equal to the library's in about 98% of cases.
//!
//! [`Arm::forward`] and the Jacobians take their sines and cosines from the table
//! method of `trig::sin_cos` instead (faster for one angle at a time). The checks
//! keep these kernels on purpose: the FK that verifies a plan is then a second
//! implementation, not the planner's own (their agreement is tested, below).

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops over several arrays are the vectorisable form here"
)]

use super::arm::Arm;
use super::trig::TOINT;

/// Largest |x| (rad) reduced by the lane arithmetic: the quadrant k ≤ 1.02e6 < 2²⁰, so
/// every product k · (part of π/2) below is exact (the parts have 31, 32 and 28
/// significant bits). Larger (or non-finite) inputs go to `f64::sin_cos`.
pub(crate) const MAX_REDUCED: f64 = 1.6e6;

/// 2/π (fdlibm `invpio2`, 0x3FE45F306DC9C883).
const INVPIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
/// First 31 bits of π/2 (fdlibm `pio2_1`, 1.57079632673412561417).
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// Next 32 bits (fdlibm `pio2_2`, 6.07710050630396597660e-11).
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
/// Next 28 bits (fdlibm `pio2_3`, 2.02226624871116645580e-21).
const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
/// π/2 − PIO2_1 − PIO2_2 − PIO2_3 (fdlibm `pio2_3t`, 8.47842766036889956997e-32).
const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);

/// fdlibm `__kernel_sin` coefficients S1…S6 (sin x ≈ x + S1 x³ + … + S6 x¹³ on
/// [−π/4, π/4]).
#[allow(
    clippy::excessive_precision,
    reason = "fdlibm's published digits, kept for traceability"
)]
const S: [f64; 6] = [
    -1.666_666_666_666_663_243_48e-1,
    8.333_333_333_322_489_461_24e-3,
    -1.984_126_982_985_794_931_34e-4,
    2.755_731_370_707_006_767_89e-6,
    -2.505_076_025_340_686_341_95e-8,
    1.589_690_995_211_550_102_21e-10,
];

/// fdlibm `__kernel_cos` coefficients C1…C6 (cos x ≈ 1 − x²/2 + C1 x⁴ + … + C6 x¹⁴
/// on [−π/4, π/4]).
#[allow(
    clippy::excessive_precision,
    reason = "fdlibm's published digits, kept for traceability"
)]
const C: [f64; 6] = [
    4.166_666_666_666_660_190_37e-2,
    -1.388_888_888_887_410_957_49e-3,
    2.480_158_728_947_672_941_78e-5,
    -2.755_731_435_139_066_330_35e-7,
    2.087_572_321_298_174_827_90e-9,
    -1.135_964_755_778_819_482_65e-11,
];

const SIGN: u64 = 1 << 63;

/// sin and cos of four angles, lane by lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SinCos4 {
    /// sin x per lane, dimensionless.
    pub(crate) sin: [f64; 4],
    /// cos x per lane, dimensionless.
    pub(crate) cos: [f64; 4],
}

/// sin and cos of the four angles `x` (rad), each within 1 ulp of `f64::sin` /
/// `f64::cos`; sin(−0) = −0; NaN or ±∞ give NaN (as `f64::sin_cos`). Lanes with
/// |x| ≤ [`MAX_REDUCED`] take the branch-free lane arithmetic; any other lane is
/// replaced by `f64::sin_cos` on a cold path, the in-range lanes keeping their value.
#[must_use]
#[inline]
pub(crate) fn sin_cos_lanes(x: [f64; 4]) -> SinCos4 {
    let mut out = SinCos4 {
        sin: [0.0; 4],
        cos: [0.0; 4],
    };
    let mut outside = false;
    for i in 0..4 {
        let (s, c) = lane(x[i]);
        out.sin[i] = s;
        out.cos[i] = c;
        outside |= !reduced(x[i]);
    }
    if outside {
        fix_outside(&x, &mut out);
    }
    out
}

/// sin and cos of one angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SinCos {
    /// sin x, dimensionless.
    pub(crate) sin: f64,
    /// cos x, dimensionless.
    pub(crate) cos: f64,
}

/// sin and cos of one angle `x` (rad) by the arithmetic of one lane of
/// [`sin_cos_lanes`]: bit for bit what a lane of it gives for `x` (tested), without
/// computing three padding lanes.
#[must_use]
#[inline]
pub(crate) fn sin_cos_one(x: f64) -> SinCos {
    let (sin, cos) = if reduced(x) { lane(x) } else { library(x) };
    SinCos { sin, cos }
}

/// `f64::sin_cos`, out of line (the cold path of [`sin_cos_one`]).
#[cold]
#[inline(never)]
fn library(x: f64) -> (f64, f64) {
    x.sin_cos()
}

/// Whether the lane arithmetic takes `x` (rad): |x| ≤ [`MAX_REDUCED`] (false for NaN).
#[inline(always)]
fn reduced(x: f64) -> bool {
    x.abs() <= MAX_REDUCED
}

/// Replaces the lanes whose |x| is beyond [`MAX_REDUCED`] (or NaN) by the library's.
#[cold]
#[inline(never)]
fn fix_outside(x: &[f64; 4], out: &mut SinCos4) {
    for i in 0..4 {
        if !reduced(x[i]) {
            (out.sin[i], out.cos[i]) = x[i].sin_cos();
        }
    }
}

/// `a − b = s + e` (Dekker's Fast2Sum on a and −b), exact when |a| ≥ |b| or when
/// a − b is itself exact (then e = 0); both steps of the reduction meet one of the
/// two, see [`lane`].
#[inline(always)]
fn fast_diff(a: f64, b: f64) -> (f64, f64) {
    let s = a - b;
    (s, (a - s) - b)
}

/// sin and cos of one angle |x| ≤ [`MAX_REDUCED`] (rad), branch-free (garbage but
/// no panic for other x, which the caller replaces).
#[inline(always)]
fn lane(x: f64) -> (f64, f64) {
    let ax = x.abs();
    // k = round(|x|·2/π) in the low bits of `big`; `k` as a double.
    let big = ax * INVPIO2 + TOINT;
    let n = big.to_bits();
    let k = big - TOINT;
    // |x| − k·π/2 as y0 + y1. The products k·PIO2_i are exact (k < 2²⁰). r1 is exact
    // (Sterbenz; r1 = |x| when k = 0). Each next step keeps its rounding error: for
    // |x| ≥ 1, r1 is a multiple of 2⁻⁵² and k·PIO2_2 one of 2⁻⁶⁵ below 2⁻¹³, so
    // either |r1| ≥ |k·PIO2_2| (Fast2Sum exact) or r1 − k·PIO2_2 (< 2⁻¹², a multiple
    // of 2⁻⁶⁵) is exact; likewise r2 against k·PIO2_3 (a multiple of 2⁻⁹⁶ below
    // 2⁻⁴⁸): r2 that small came from an exact step 2, so it is a multiple of 2⁻⁶⁵
    // and r2 − k·PIO2_3 is exact. For |x| < 1, k ≤ 1 and |r1| ≥ 0.5 or k = 0.
    let r1 = ax - k * PIO2_1;
    let (r2, c2) = fast_diff(r1, k * PIO2_2);
    let (r3, c3) = fast_diff(r2, k * PIO2_3);
    let lo = (c2 + c3) - k * PIO2_3T;
    let y0 = r3 + lo;
    let y1 = (r3 - y0) + lo;
    let ks = kernel_sin(y0, y1);
    let kc = kernel_cos(y0, y1);
    // Quadrant k mod 4: sin = ks, kc, −ks, −kc; cos = kc, −ks, −kc, ks; then
    // sin(x) = −sin(|x|) for negative x (also −0).
    let swap = 0u64.wrapping_sub(n & 1);
    let (sb, cb) = (ks.to_bits(), kc.to_bits());
    let sin_bits = (sb & !swap) | (cb & swap);
    let cos_bits = (cb & !swap) | (sb & swap);
    let sin_sign = ((n & 2) << 62) ^ (x.to_bits() & SIGN);
    let cos_sign = (n.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(sin_bits ^ sin_sign),
        f64::from_bits(cos_bits ^ cos_sign),
    )
}

/// sin(x + y) for |x| ≲ π/4, |y| ≤ ulp(x)/2 (fdlibm `__kernel_sin` with iy = 1, in
/// FreeBSD msun's form).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S[1] + z * (S[2] + z * S[3]) + z * w * (S[4] + z * S[5]);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S[0])
}

/// cos(x + y) for |x| ≲ π/4, |y| ≤ ulp(x)/2 (fdlibm `__kernel_cos`, in FreeBSD msun's
/// branch-free form).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C[0] + z * (C[1] + z * C[2])) + w * w * (C[3] + z * (C[4] + z * C[5]));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// Forward kinematics and the singular factors of four joint vectors, lane by lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PoseLanes {
    /// Tool point per lane, world frame, m: `p[0]` = x, `p[1]` = y, `p[2]` = z.
    pub(crate) p: [[f64; 4]; 3],
    /// Signed radius r = L1 cos θ1 + L2 cos θ2 + d_r per lane, m.
    pub(crate) r: [f64; 4],
    /// D = sin(θ2 − θ1) = sin θ2 cos θ1 − cos θ2 sin θ1 per lane, dimensionless.
    pub(crate) d: [f64; 4],
}

/// Forward kinematics and the singular factors of one joint vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pose {
    /// Tool point, world frame, m.
    pub(crate) p: [f64; 3],
    /// Signed radius r = L1 cos θ1 + L2 cos θ2 + d_r, m.
    pub(crate) r: f64,
    /// D = sin(θ2 − θ1) = sin θ2 cos θ1 − cos θ2 sin θ1, dimensionless.
    pub(crate) d: f64,
}

/// The arithmetic of [`Arm::forward`] and `Trig::from_parts`, in their order, from
/// the sines and cosines of θ1, θ2, θ3.
#[inline(always)]
fn pose_from(arm: &Arm, t1: SinCos, t2: SinCos, t3: SinCos) -> Pose {
    let (l1, l2, b, tool) = (arm.l1, arm.l2, arm.base, arm.tool);
    let (s1, c1, s2, c2) = (t1.sin, t1.cos, t2.sin, t2.cos);
    let r = l1 * c1 + l2 * c2 + tool.d_r;
    Pose {
        p: [
            b.x + r * t3.sin,
            b.y + r * t3.cos,
            b.z + l1 * s1 + l2 * s2 + tool.d_z,
        ],
        r,
        d: s2 * c1 - c2 * s1,
    }
}

/// [`pose_lanes`] for one joint vector `q` = [θ1, θ2, θ3] (rad), with
/// [`sin_cos_one`]: bit for bit a lane of [`pose_lanes`] (tested).
#[must_use]
#[inline]
pub(crate) fn pose_one(arm: &Arm, q: [f64; 3]) -> Pose {
    pose_from(arm, sin_cos_one(q[0]), sin_cos_one(q[1]), sin_cos_one(q[2]))
}

/// [`Arm::forward`] and the factors of [`Arm::singularity`] for four joint vectors,
/// `q[j][lane]` = θ(j+1) of that lane (rad): the same arithmetic, in the same order,
/// with the sines and cosines of [`sin_cos_lanes`] (within 1 ulp of the library's):
///
/// ```text
/// r = L1 cos θ1 + L2 cos θ2 + d_r,  D = sin θ2 cos θ1 − cos θ2 sin θ1
/// x = x0 + r sin θ3,  y = y0 + r cos θ3,  z = z0 + L1 sin θ1 + L2 sin θ2 + d_z
/// ```
#[must_use]
#[inline]
pub(crate) fn pose_lanes(arm: &Arm, q: &[[f64; 4]; 3]) -> PoseLanes {
    let t1 = sin_cos_lanes(q[0]);
    let t2 = sin_cos_lanes(q[1]);
    let t3 = sin_cos_lanes(q[2]);
    let mut out = PoseLanes {
        p: [[0.0; 4]; 3],
        r: [0.0; 4],
        d: [0.0; 4],
    };
    let at = |t: &SinCos4, i: usize| SinCos {
        sin: t.sin[i],
        cos: t.cos[i],
    };
    for i in 0..4 {
        let pose = pose_from(arm, at(&t1, i), at(&t2, i), at(&t3, i));
        for j in 0..3 {
            out.p[j][i] = pose.p[j];
        }
        out.r[i] = pose.r;
        out.d[i] = pose.d;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::test_util::{lcg, ulps};
    use super::*;
    use crate::math::{Joints, Vec3};
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

    /// Asserts every lane of `x` within 1 ulp of the library's sin and cos; returns
    /// how many of the eight values differ from the library's at all.
    fn check4(x: [f64; 4]) -> usize {
        let sc = sin_cos_lanes(x);
        let mut differ = 0;
        for i in 0..4 {
            let one = sin_cos_one(x[i]);
            assert_eq!(
                (one.sin.to_bits(), one.cos.to_bits()),
                (sc.sin[i].to_bits(), sc.cos[i].to_bits()),
                "x = {:e}: sin_cos_one is not lane {i}",
                x[i]
            );
            let (s, c) = (x[i].sin(), x[i].cos());
            let (ds, dc) = (ulps(sc.sin[i], s), ulps(sc.cos[i], c));
            assert!(
                ds <= 1 && dc <= 1,
                "x = {:e} ({:#x}): sin {:e} vs {s:e} ({ds} ulp), cos {:e} vs {c:e} ({dc} ulp)",
                x[i],
                x[i].to_bits(),
                sc.sin[i],
                sc.cos[i]
            );
            differ += usize::from(ds != 0) + usize::from(dc != 0);
        }
        differ
    }

    /// 400 000 pseudo-random angles over magnitudes 1e-9 … 1e6 rad, both signs, against
    /// the platform's sin and cos (glibc: an independent implementation, nearly always
    /// correctly rounded): every value within 1 ulp, and fewer than 2.5% differ at
    /// all (1.8% measured; a reduction that drops one of its rounding errors, still
    /// within 1 ulp, differs in about 8%).
    #[test]
    fn random_angles_within_one_ulp_of_the_library() {
        let mut next = lcg(0x2545_f491_4f6c_dd1d);
        let mut differ = 0;
        let mut lanes = [0.0; 4];
        for i in 0..400_000usize {
            let scale = 10f64.powi((i % 16) as i32 - 9).min(MAX_REDUCED);
            let x = (2.0 * next() - 1.0) * scale;
            lanes[i % 4] = x;
            if i % 4 == 3 {
                differ += check4(lanes);
            }
        }
        assert!(
            differ * 40 < 2 * 400_000,
            "{differ} of 800 000 values differ"
        );
        // The largest reduced magnitudes.
        for i in 0..20_000 {
            let x = MAX_REDUCED * (1.0 - 1e-3 * next());
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            check4([x, -x, sign * x * 0.75, MAX_REDUCED]);
        }
    }

    /// Next to every multiple of π/4 (the quadrant boundaries and the kernel's range
    /// ends), for k up to 2²⁰, a few ulps either side: the remainder is tiny there
    /// and a reduction without its error terms loses every digit.
    #[test]
    fn quadrant_boundaries_within_one_ulp() {
        let mut ks: Vec<i64> = (-64..=64).collect();
        let mut k = 65i64;
        while k < (1 << 21) {
            ks.extend([k, k + 1, -k, -k - 1]);
            k = k * 9 / 8 + 1;
        }
        for &k in &ks {
            let m = k as f64 * FRAC_PI_4;
            if m.abs() > MAX_REDUCED {
                continue;
            }
            let mut lanes = [0.0; 4];
            for (j, d) in (-6i64..=6).enumerate() {
                let x = f64::from_bits(m.to_bits().wrapping_add_signed(d));
                lanes[j % 4] = x;
                if j % 4 == 3 || d == 6 {
                    check4(lanes);
                }
            }
        }
    }

    /// The doubles nearest to k·π/2 for k < 2²⁰ with the smallest remainders relative
    /// to their size, searched over every k: the hardest cases of the reduction.
    #[test]
    fn nearest_doubles_to_multiples_of_half_pi() {
        let mut worst: Vec<(f64, f64)> = Vec::new();
        for k in 1..(1i64 << 20) {
            let x = k as f64 * FRAC_PI_2;
            if x > MAX_REDUCED {
                break;
            }
            // sin or cos of x is about the (tiny) remainder: small relative to x is hard.
            let rem = if k % 2 == 0 { x.sin() } else { x.cos() }.abs() / x;
            if worst.len() < 64 || rem < worst[63].1 {
                worst.push((x, rem));
                worst.sort_by(|a, b| a.1.total_cmp(&b.1));
                worst.truncate(64);
            }
        }
        for (x, _) in worst {
            for d in -2i64..=2 {
                let y = f64::from_bits(x.to_bits().wrapping_add_signed(d));
                check4([y, -y, y, -y]);
            }
        }
    }

    /// Signed zeros, tiny and subnormal angles, the fallback beyond the reduced range,
    /// and non-finite input; a lane's value never depends on the other lanes.
    #[test]
    fn special_values_and_the_fallback() {
        let sc = sin_cos_lanes([0.0, -0.0, 5e-324, -1e-300]);
        assert_eq!(sc.sin[0].to_bits(), 0.0f64.to_bits());
        assert_eq!(sc.sin[1].to_bits(), (-0.0f64).to_bits());
        assert_eq!(sc.cos[0], 1.0);
        assert_eq!(sc.cos[1], 1.0);
        assert_eq!(sc.sin[2], 5e-324);
        assert_eq!(sc.sin[3], -1e-300);
        assert_eq!(sc.cos[3], 1.0);
        // Beyond the reduced range: the library's value, bit for bit.
        let huge = [2e6, -1e17, 1e300, f64::MAX];
        let sc = sin_cos_lanes(huge);
        for i in 0..4 {
            let (s, c) = huge[i].sin_cos();
            let one = sin_cos_one(huge[i]);
            assert_eq!(
                (one.sin.to_bits(), one.cos.to_bits()),
                (s.to_bits(), c.to_bits())
            );
            assert_eq!(
                (sc.sin[i].to_bits(), sc.cos[i].to_bits()),
                (s.to_bits(), c.to_bits())
            );
        }
        // Non-finite: NaN out, the other lanes untouched.
        let x = [f64::NAN, 0.7, f64::INFINITY, f64::NEG_INFINITY];
        let sc = sin_cos_lanes(x);
        for i in [0, 2, 3] {
            assert!(sc.sin[i].is_nan() && sc.cos[i].is_nan(), "lane {i}");
            let one = sin_cos_one(x[i]);
            assert!(one.sin.is_nan() && one.cos.is_nan(), "lane {i}");
        }
        assert_eq!(sin_cos_one(-0.0).sin.to_bits(), (-0.0f64).to_bits());
        assert_eq!(sin_cos_one(-0.0).cos, 1.0);
        let alone = sin_cos_lanes([0.7, 0.0, 0.0, 0.0]);
        assert_eq!(sc.sin[1].to_bits(), alone.sin[0].to_bits());
        assert_eq!(sc.cos[1].to_bits(), alone.cos[0].to_bits());
        // Every lane position gives the same bits for the same input, whatever the
        // neighbours (in range, out of range, NaN).
        let mut next = lcg(7);
        for _ in 0..2000 {
            let v = (2.0 * next() - 1.0) * 1e4;
            let reference = sin_cos_lanes([v; 4]);
            for pos in 0..4 {
                let mut lanes = [f64::NAN, 3e9, -0.0, 1.0];
                lanes[pos] = v;
                let sc = sin_cos_lanes(lanes);
                assert_eq!(sc.sin[pos].to_bits(), reference.sin[0].to_bits());
                assert_eq!(sc.cos[pos].to_bits(), reference.cos[0].to_bits());
            }
        }
    }

    /// The decimal coefficients are fdlibm's hex words (two transcriptions agree).
    #[test]
    fn coefficients_are_fdlibms() {
        let s_words = [
            0xBFC5_5555_5555_5549u64,
            0x3F81_1111_1110_F8A6,
            0xBF2A_01A0_19C1_61D5,
            0x3EC7_1DE3_57B1_FE7D,
            0xBE5A_E5E6_8A2B_9CEB,
            0x3DE5_D93A_5ACF_D57C,
        ];
        let c_words = [
            0x3FA5_5555_5555_554Cu64,
            0xBF56_C16C_16C1_5177,
            0x3EFA_01A0_19CB_1590,
            0xBE92_7E4F_809C_52AD,
            0x3E21_EE9E_BDB4_B1C4,
            0xBDA8_FAE9_BE88_38D4,
        ];
        for i in 0..6 {
            assert_eq!(S[i].to_bits(), s_words[i], "S{}", i + 1);
            assert_eq!(C[i].to_bits(), c_words[i], "C{}", i + 1);
        }
        // The three parts and the tail of π/2 sum to π/2 (to a double).
        assert_eq!(PIO2_1 + (PIO2_2 + (PIO2_3 + PIO2_3T)), FRAC_PI_2);
        assert_eq!(INVPIO2, std::f64::consts::FRAC_2_PI);
    }

    fn arms() -> Vec<Arm> {
        let mut offset = Arm {
            l1: 0.42,
            l2: 0.17,
            base: Vec3::new(0.3, -1.2, 0.8),
            ..Arm::default()
        };
        offset.tool.d_r = 0.05;
        offset.tool.d_z = -0.02;
        vec![Arm::default(), offset]
    }

    /// |pose_lanes − Arm::forward| (library sin/cos) within 1e-15 of the arm's scale,
    /// and D, r against the library's too, on random joints including big unwrapped
    /// angles; each lane also equals the lane computed alone.
    #[test]
    fn lane_forward_matches_the_library_forward() {
        let mut next = lcg(0x51_7cc1_b727_220a);
        for arm in arms() {
            let scale = arm.l1 + arm.l2 + arm.tool.d_r.abs() + arm.base.norm();
            for n in 0..20_000 {
                let spread = [4.0, 40.0, 1e3, 1e6][n % 4];
                let mut q = [[0.0; 4]; 3];
                for lane in 0..4 {
                    for (j, row) in q.iter_mut().enumerate() {
                        let s = if j == 2 { spread } else { 4.0 };
                        row[lane] = (2.0 * next() - 1.0) * s;
                    }
                }
                let pl = pose_lanes(&arm, &q);
                for lane in 0..4 {
                    let joints = Joints::new(q[0][lane], q[1][lane], q[2][lane]);
                    let one = pose_one(&arm, [q[0][lane], q[1][lane], q[2][lane]]);
                    let bits = |v: [f64; 5]| v.map(f64::to_bits);
                    assert_eq!(
                        bits([one.p[0], one.p[1], one.p[2], one.r, one.d]),
                        bits([
                            pl.p[0][lane],
                            pl.p[1][lane],
                            pl.p[2][lane],
                            pl.r[lane],
                            pl.d[lane]
                        ]),
                        "pose_one is not lane {lane} at {joints:?}"
                    );
                    let want = arm.forward(&joints);
                    let got = Vec3::new(pl.p[0][lane], pl.p[1][lane], pl.p[2][lane]);
                    assert!(
                        (got - want).norm() <= 1e-15 * scale,
                        "q = {joints:?}: {got:?} vs {want:?}"
                    );
                    let (s1, c1) = joints.x.sin_cos();
                    let (s2, c2) = joints.y.sin_cos();
                    let r = arm.l1 * c1 + arm.l2 * c2 + arm.tool.d_r;
                    assert!((pl.r[lane] - r).abs() <= 1e-15 * scale);
                    assert!((pl.d[lane] - (s2 * c1 - c2 * s1)).abs() <= 1e-15);
                    let sing = arm.singularity(&joints);
                    assert!((pl.r[lane].abs() - sing.radius).abs() <= 1e-15 * scale);
                    assert!((pl.d[lane].abs() - sing.elbow).abs() <= 1e-15);
                }
            }
        }
    }

    /// Angles next to every multiple of π/2 (small and unwrapped by many turns): a
    /// wrong quadrant or sign in the lane sin/cos would move the tool by a link length.
    /// Also hand-computed poses (closed form).
    #[test]
    fn lane_forward_at_every_quadrant() {
        for arm in arms() {
            let scale = arm.l1 + arm.l2 + arm.tool.d_r.abs() + arm.base.norm();
            for turns in [0i64, 1, -3, 1000, -150_000] {
                for k in -8i64..=8 {
                    let m = (4 * turns + k) as f64 * FRAC_PI_2;
                    for d in [-1e-3, -1e-9, 0.0, 1e-9, 1e-3] {
                        let a = m + d;
                        let q = [[a, 0.3, -0.2, a], [-0.4, a, a, 0.1], [0.7, 1.9, a, a]];
                        let pl = pose_lanes(&arm, &q);
                        for lane in 0..4 {
                            let joints = Joints::new(q[0][lane], q[1][lane], q[2][lane]);
                            let want = arm.forward(&joints);
                            let got = Vec3::new(pl.p[0][lane], pl.p[1][lane], pl.p[2][lane]);
                            assert!(
                                (got - want).norm() <= 1e-15 * scale,
                                "q = {joints:?}: {got:?} vs {want:?}"
                            );
                        }
                    }
                }
            }
        }
        // Closed form: stretched along +y; link 1 up, link 2 out along +x; folded back.
        let arm = Arm::default();
        let q = [
            [0.0, FRAC_PI_2, 0.0, -FRAC_PI_2],
            [0.0, 0.0, std::f64::consts::PI, 0.0],
            [0.0, FRAC_PI_2, 0.0, std::f64::consts::PI],
        ];
        let pl = pose_lanes(&arm, &q);
        let want = [
            Vec3::new(0.0, 0.55, 0.0),
            Vec3::new(0.25, 0.0, 0.30),
            Vec3::new(0.0, 0.05, 0.0),
            Vec3::new(0.0, -0.25, -0.30),
        ];
        for (lane, w) in want.iter().enumerate() {
            let got = Vec3::new(pl.p[0][lane], pl.p[1][lane], pl.p[2][lane]);
            assert!((got - w).norm() < 1e-15, "lane {lane}: {got:?} vs {w:?}");
        }
        assert!(pl.d[0].abs() < 1e-16 && (pl.d[1] + 1.0).abs() < 1e-16);
    }
}
