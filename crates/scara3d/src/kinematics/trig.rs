//! Fast arctangents for the kinematics hot paths (fdlibm's kernel, Sun
//! Microsystems, 1993; freely distributable): [`atan2`] with branches for one point,
//! [`atan2_select`] without, for SIMD lanes (`kinematics::lanes`), the same bits.
//!
//! For one point the branchy version stays: a branch-free one (every range's
//! reduction computed, one kept) was slower there, on random and on smooth inputs
//! (second session: ik_one_branch min 85 vs 76 ns, ik_sweep 88 vs 80 ns; third:
//! inverse_state 115 → 160 ns), its selects waiting for the comparisons where the
//! branches are predicted; so was a two-lane version for θ1 and θ2 of one point
//! (467 → 511 instructions). Across four points in lanes the branch-free one is the
//! one that vectorises.
//!
//! A fast sin_cos was tried for the FK side too (fdlibm's kernels with a Cody–Waite
//! reduction, scalar and two lanes per SSE2 register, within 1 ulp of the library):
//! glibc 2.36 picks its FMA `sincos` on this CPU, and at min-of-9 that was as fast
//! or faster (Arm::forward 26.9 ns with glibc vs 28.6 ns paired, 30 ns scalar), so
//! the library is kept there.
//!
//! Accuracy (tested against the standard library on 400 000 pseudo-random inputs, at
//! the reduction boundaries and on the special values, see the tests): within 1 ulp
//! of `f64::atan2`.

use super::lanes::Real;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// atan2(y, x) in [−π, π], within 1 ulp of the platform's atan2 for max(|x|, |y|)
/// up to 1e300 (checked in the tests; beyond ~1e307 the reduction's sums overflow)
/// at about half its cost: the fdlibm arctangent (Sun Microsystems, 1993;
/// freely distributable) with its coefficients, reduced to t = min(|x|, |y|) /
/// max(|x|, |y|) ≤ 1 so only three of fdlibm's ranges occur, with the range's
/// reduction (2t − 1)/(2 + t) or (t − 1)/(t + 1) folded into the one division (its
/// numerator is then exact by Sterbenz's lemma). Zero, infinite or NaN input goes to
/// `f64::atan2`.
#[inline]
#[allow(
    clippy::excessive_precision,
    reason = "fdlibm's published digits, kept for traceability"
)]
pub(super) fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    if !(num > 0.0 && den < f64::INFINITY) {
        return y.atan2(x);
    }
    // t = num/den ∈ (0, 1]: t < 7/16 direct; t < 11/16 about 1/2; else about 1.
    let (xr, hi, lo) = if 16.0 * num < 7.0 * den {
        (num / den, 0.0, 0.0)
    } else if 16.0 * num < 11.0 * den {
        ((2.0 * num - den) / (2.0 * den + num), HI[0], LO[0])
    } else {
        ((num - den) / (num + den), HI[1], LO[1])
    };
    let z = xr * xr;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    let mut r = hi - ((xr * (s1 + s2) - lo) - xr);
    if swap {
        r = FRAC_PI_2 + (PIO2_LO - r);
    }
    if x.is_sign_negative() {
        r = PI + (PI_LO - r);
    }
    if y.is_sign_negative() { -r } else { r }
}

/// fdlibm's atan coefficients aT[0..10] (|t| < 7/16).
#[allow(clippy::excessive_precision, reason = "fdlibm's published digits")]
const AT: [f64; 11] = [
    3.333_333_333_333_293_180_27e-1,
    -1.999_999_999_987_648_324_76e-1,
    1.428_571_427_250_346_637_11e-1,
    -1.111_111_040_546_235_578_80e-1,
    9.090_887_133_436_506_561_96e-2,
    -7.691_876_205_044_829_994_95e-2,
    6.661_073_137_387_531_206_69e-2,
    -5.833_570_133_790_573_486_45e-2,
    4.976_877_994_615_932_360_17e-2,
    -3.653_157_274_421_691_552_70e-2,
    1.628_582_011_536_578_236_23e-2,
];
/// atan(1/2) and atan(1): high parts.
#[allow(clippy::excessive_precision, reason = "fdlibm's published digits")]
const HI: [f64; 2] = [4.636_476_090_008_060_935_15e-1, FRAC_PI_4];
/// atan(1/2) and atan(1): low parts.
#[allow(clippy::excessive_precision, reason = "fdlibm's published digits")]
const LO: [f64; 2] = [
    2.269_877_745_296_168_709_24e-17,
    3.061_616_997_868_383_017_93e-17,
];
/// π/2 − fl(π/2).
#[allow(clippy::excessive_precision, reason = "fdlibm's published digits")]
const PIO2_LO: f64 = 6.123_233_995_736_766_035_87e-17;
/// π − fl(π).
#[allow(clippy::excessive_precision, reason = "fdlibm's published digits")]
const PI_LO: f64 = 1.224_646_799_147_353_207_17e-16;

/// atan2(y, x) in [−π, π] without a branch, generic over [`Real`] so that four of
/// it run in SIMD lanes (`kinematics::lanes`): the fdlibm arctangent (Sun
/// Microsystems, 1993; freely distributable) with its coefficients, on
/// t = min(|x|, |y|) / max(|x|, |y|) ≤ 1 reduced by fdlibm's ranges (t < 7/16 as is;
/// below 11/16 about 1/2 by (2t − 1)/(2 + t); else about 1 by (t − 1)/(t + 1)), each
/// range's numerator and denominator picked by selects before the one division (the
/// numerators are exact by Sterbenz's lemma), then fdlibm's octant steps as selects.
///
/// For finite input with |x|, |y| up to 1e300 it returns [`atan2`]'s result to the
/// bit (tested), so one point computed alone and in a batch agree exactly; that
/// includes zeros of either sign (atan2(±0, −0) = ±π, atan2(±0, +0) = ±0, as IEEE
/// 754 has it). Infinite or NaN input gives NaN or an unspecified angle (callers
/// check finiteness first). Scalar it is slower than [`atan2`] in the IK (its
/// selects wait for the comparisons where the branches are predicted:
/// inverse_state 115 → 160 ns), so the `f64` instance of the kernels uses [`atan2`].
#[inline(always)]
#[allow(
    clippy::excessive_precision,
    reason = "fdlibm's published digits, kept for traceability"
)]
pub(crate) fn atan2_select<T: Real>(y: T, x: T) -> T {
    // atan(1/2) and atan(1), high and low parts.
    const ATAN_HALF: [f64; 2] = [HI[0], LO[0]];
    const ATAN_ONE: [f64; 2] = [HI[1], LO[1]];
    let c = T::splat;
    let zero = c(0.0);
    // Every candidate is computed and then picked by a select.
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay.gt(ax);
    let num = T::select(swap, ax, ay);
    let den = T::select(swap, ay, ax);
    // (Both zero stays in the first range: t = 0, and only the signs decide.)
    let nonzero = den.gt(zero);
    let about_half = nonzero & (c(16.0) * num).ge(c(7.0) * den);
    let about_one = nonzero & (c(16.0) * num).ge(c(11.0) * den);
    let (a_one, b_one) = (num - den, num + den);
    let (a_half, b_half) = (c(2.0) * num - den, c(2.0) * den + num);
    let b_direct = T::select(nonzero, den, c(1.0));
    let pick =
        |one: T, half: T, direct: T| T::select(about_one, one, T::select(about_half, half, direct));
    let a = pick(a_one, a_half, num);
    let b = pick(b_one, b_half, b_direct);
    let hi = pick(c(ATAN_ONE[0]), c(ATAN_HALF[0]), zero);
    let lo = pick(c(ATAN_ONE[1]), c(ATAN_HALF[1]), zero);
    let xr = a / b;
    let z = xr * xr;
    let w = z * z;
    let k = |i: usize| c(AT[i]);
    let s1 = z * (k(0) + w * (k(2) + w * (k(4) + w * (k(6) + w * (k(8) + w * k(10))))));
    let s2 = w * (k(1) + w * (k(3) + w * (k(5) + w * (k(7) + w * k(9)))));
    // atan(num/den) ∈ [0, π/4].
    let alpha = hi - ((xr * (s1 + s2) - lo) - xr);
    // The octant, as fdlibm's two steps (so the result is [`atan2`]'s to the bit):
    // swapped, π/2 − α; then for x < 0, π − that.
    let r = T::select(swap, c(FRAC_PI_2) + (c(PIO2_LO) - alpha), alpha);
    // x = −0 counts as negative only with y = ±0 too (atan2(±0, −0) = ±π); with
    // y ≠ 0 the angle is ±π/2 exactly, which the second step would round away. The
    // sign test by copysign (an and of the sign bit).
    let x_neg = c(1.0).copysign(x).lt(zero) & (x.ne(zero) | !swap);
    let r = T::select(x_neg, c(PI) + (c(PI_LO) - r), r);
    // r ≥ +0: the sign is y's.
    r.copysign(y)
}

#[cfg(test)]
mod tests {
    use super::super::lanes::F4;
    use super::super::test_util::{lcg, ulps};
    use super::*;

    /// The fast atan2 against the platform's (independent implementation) on 400 000
    /// pseudo-random pairs over every octant and many magnitudes, at every range
    /// boundary of its reduction, and on zeros, infinities and NaN.
    #[test]
    fn fast_atan2_matches_the_platform_to_one_ulp() {
        let mut next = lcg(0x9e37_79b9_7f4a_7c15);
        let mut worst = 0;
        for i in 0..400_000i32 {
            let scale = 10f64.powi(i % 13 - 6);
            let y = (2.0 * next() - 1.0) * scale;
            let x = (2.0 * next() - 1.0) * scale * if i % 3 == 0 { 1e-3 } else { 1.0 };
            let d = ulps(atan2(y, x), y.atan2(x));
            worst = worst.max(d);
            assert!(
                d <= 1,
                "atan2({y:e}, {x:e}): {} vs {} ({d} ulp)",
                atan2(y, x),
                y.atan2(x)
            );
        }
        // Ratios at and next to the range boundaries 7/16 and 11/16 and 1, in every
        // octant (both orders, all four sign combinations).
        for r in [7.0f64 / 16.0, 11.0 / 16.0, 1.0] {
            for k in -3i64..=3 {
                let t = f64::from_bits(r.to_bits().wrapping_add_signed(k));
                for (a, b) in [(t, 1.0), (1.0, t)] {
                    for (sy, sx) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                        let (y, x) = (sy * a, sx * b);
                        assert!(ulps(atan2(y, x), y.atan2(x)) <= 1, "atan2({y}, {x})");
                        // The branch-free one, to the bit (its own test is below).
                        assert_eq!(atan2_select(y, x).to_bits(), atan2(y, x).to_bits());
                    }
                }
            }
        }
        // Extreme ratios: tiny over huge, subnormal numerators.
        for (y, x) in [
            (1e-300, 1e300),
            (-5e-324, 1.0),
            (1.0, -1e-310),
            (1e308, 1e-308),
        ] {
            assert!(ulps(atan2(y, x), y.atan2(x)) <= 1, "atan2({y}, {x})");
        }
        for (y, x) in [
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (1.0, -0.0),
            (-1.0, 0.0),
            (0.0, 0.0),
            (-0.0, -0.0),
            (0.0, -0.0),
            (f64::INFINITY, 1.0),
            (1.0, f64::NEG_INFINITY),
            (-1.0, f64::INFINITY),
            (f64::INFINITY, f64::NEG_INFINITY),
            (f64::NEG_INFINITY, f64::INFINITY),
        ] {
            assert_eq!(
                atan2(y, x).to_bits(),
                y.atan2(x).to_bits(),
                "atan2({y}, {x})"
            );
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
        assert!(atan2(f64::NAN, f64::INFINITY).is_nan());
        assert!(worst <= 1);
    }

    /// The branch-free atan2 against the branchy one, to the bit, on 1 000 000
    /// pseudo-random finite pairs over every octant and many magnitudes, in four
    /// lanes, and on signed zeros (the range boundaries are in the test above); and
    /// against the platform's within 1 ulp (an independent implementation).
    #[test]
    fn select_atan2_is_the_branchy_one_to_the_bit() {
        let mut next = lcg(0x2545_f491_4f6c_dd1d);
        for i in 0..1_000_000i32 {
            let scale = 10f64.powi(i % 17 - 8);
            let y = (2.0 * next() - 1.0) * scale;
            let x = (2.0 * next() - 1.0) * scale * if i % 5 == 0 { 1e-4 } else { 1.0 };
            let (a, b) = (atan2_select(y, x), atan2(y, x));
            let lanes = atan2_select(F4::new([y, -y, x, 0.5 * y]), F4::new([x, x, -y, -x]));
            let single = [atan2(y, x), atan2(-y, x), atan2(x, -y), atan2(0.5 * y, -x)];
            assert_eq!(lanes.to_array().map(f64::to_bits), single.map(f64::to_bits));
            assert_eq!(a.to_bits(), b.to_bits(), "atan2({y:e}, {x:e}): {a} vs {b}");
            assert!(ulps(a, y.atan2(x)) <= 1, "atan2({y:e}, {x:e})");
        }
        for y in [0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324] {
            for x in [0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324] {
                // (The branchy one hands zeros to the platform's atan2.)
                assert_eq!(
                    atan2_select(y, x).to_bits(),
                    atan2(y, x).to_bits(),
                    "atan2({y}, {x})"
                );
            }
        }
    }
}
