//! Fast arctangent and sine/cosine for the kinematics hot paths:
//!
//! - [`atan2`] with branches for one point, [`atan2_select`] without, for SIMD
//!   lanes (`kinematics::lanes`), the same bits: fdlibm's reduction and
//!   coefficients (Sun Microsystems, 1993; freely distributable), with the
//!   polynomial evaluated by Estrin's scheme and the octant taken in one step, so
//!   that its dependency chain, which the IK waits for, is about half fdlibm's
//!   (thirteenth session: `ik_one_branch` 47.3 → 39.4 ns with as many
//!   instructions, 452).
//! - [`sin_cos`] by table, for |x| < 256 rad: x = k·2π/256 + r by a three-part
//!   Cody–Waite reduction (|r| ≤ π/256), then
//!   sin x = S + (S_lo + (C·sin r + S·(cos r − 1))) and
//!   cos x = C + (C_lo − (S·sin r − C·(cos r − 1))), with S, C the double-double
//!   sine and cosine of k·2π/256 from [`super::trig_tables::SIN_COS`] (written by
//!   `tools/gen_trig_tables.py`, checked entry by entry in the tests), and sin r,
//!   cos r − 1 by their Taylor polynomials to r⁷ and r⁶ (truncation below 2⁻⁶⁵
//!   relative). About 30 instructions where glibc's `sincos` takes 117
//!   (thirteenth session, BENCHMARKS.md: `Arm::forward` 30.5 → 16.4 ns).
//!
//! For one point the branchy atan2 stays: a branch-free one (every range's
//! reduction computed, one kept) was slower there, on random and on smooth inputs
//! (second session: ik_one_branch min 85 vs 76 ns, ik_sweep 88 vs 80 ns; third:
//! inverse_state 115 → 160 ns), its selects waiting for the comparisons where the
//! branches are predicted; so was a two-lane version for θ1 and θ2 of one point
//! (467 → 511 instructions). Across four points in lanes the branch-free one is the
//! one that vectorises. A table-driven atan2 (atan(k/64) from a table, then
//! atan r for |r| ≤ 1/128, within 1 ulp) was tried in the thirteenth session and
//! lost: its two divisions in a chain (the index needs t = num/den first) made
//! ik_one_branch 47 → 71 ns.
//!
//! Accuracy (tested against the platform's `f64::atan2`, `f64::sin` and `f64::cos`,
//! independent implementations, on pseudo-random inputs over many magnitudes, at
//! the reductions' boundaries and on the special values): atan2 within 2 ulp (1 ulp
//! for all but about 3 in 100 million random pairs, where t = num/den lies just
//! above a power of two and its own rounding is a whole ulp of the result, as in
//! fdlibm's; 1.54 ulp from the exact value at worst, where glibc's is 0.52, measured
//! with mpmath by a review); sin
//! and cos within 2 ulp (1 ulp for all but about 1 in 10 000 random angles; the
//! 2 ulp cases are results about half their table row's value, next to a zero of
//! either function; 2.3 ulp from the exact value at worst, where glibc's is 0.52,
//! measured with mpmath by a review). Unlike glibc's, the table's cos is not
//! monotone to the last bit across a row boundary (it can rise by 1 ulp where it
//! falls).

use super::lanes::Real;
use super::trig_tables::{INV_STEP, SIN_COS, STEP};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// atan2(y, x) in [−π, π], within 2 ulp of the platform's atan2 (1 ulp but for about
/// 3 in 100 million random pairs, see the module) for max(|x|, |y|) up to 1e300
/// (checked in the tests; beyond ~1e307 the reduction's sums overflow)
/// at about half its cost: the fdlibm arctangent (Sun Microsystems, 1993;
/// freely distributable) with its coefficients (the polynomial by Estrin's scheme,
/// [`atan_tail`]), reduced to t = min(|x|, |y|) /
/// max(|x|, |y|) ≤ 1 so only three of fdlibm's ranges occur, with the range's
/// reduction (2t − 1)/(2 + t) or (t − 1)/(t + 1) folded into the one division (its
/// numerator is then exact by Sterbenz's lemma). Zero, infinite or NaN input goes to
/// `f64::atan2`.
#[inline(always)]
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
    // α = atan t ∈ (0, π/4] = hi − ((xr·P(xr²) − lo) − xr), which is xr − xr·P for
    // the direct range (hi = lo = 0: the same bits, two additions sooner; the IK
    // 40.2 → 39.4 ns, alternating runs of the thirteenth session).
    let alpha = if 16.0 * num < 7.0 * den {
        let xr = num / den;
        xr - atan_tail(xr)
    } else if 16.0 * num < 11.0 * den {
        let xr = (2.0 * num - den) / (2.0 * den + num);
        HI[0] - ((atan_tail(xr) - LO[0]) - xr)
    } else {
        let xr = (num - den) / (num + den);
        HI[1] - ((atan_tail(xr) - LO[1]) - xr)
    };
    // The octant in one step (fdlibm takes two for x < 0 swapped: π − (π/2 − α)).
    let r = match (swap, x.is_sign_negative()) {
        (false, false) => alpha,
        (true, false) => FRAC_PI_2 + (PIO2_LO - alpha),
        (false, true) => PI + (PI_LO - alpha),
        (true, true) => FRAC_PI_2 + (PIO2_LO + alpha),
    };
    if y.is_sign_negative() { -r } else { r }
}

/// xr · Σ AT\[i\] xr^(2i+2), the part of atan xr beyond xr (fdlibm's polynomial, by
/// Estrin's scheme: about seven operations deep where fdlibm's two Horner chains
/// are about fourteen, which the IK waits for; thirteenth session, BENCHMARKS.md).
#[inline(always)]
fn atan_tail<T: Real>(xr: T) -> T {
    let k = |i: usize| xr.lit(AT[i]);
    let z = xr * xr;
    let z2 = z * z;
    let z4 = z2 * z2;
    let z8 = z4 * z4;
    let a = |i: usize| k(i) + k(i + 1) * z;
    let b0 = a(0) + a(2) * z2;
    let b1 = a(4) + a(6) * z2;
    let b2 = a(8) + k(10) * z2;
    let q = (b0 + b1 * z4) + b2 * z8;
    (xr * z) * q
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
/// numerators are exact by Sterbenz's lemma), then the octant as selects.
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
    let c = |v| y.lit(v);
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
    let alpha = hi - ((atan_tail(xr) - lo) - xr);
    // The octant in one step, as [`atan2`] takes it (so its result to the bit):
    // swapped, π/2 − α; x < 0, π − α; both, π/2 + α. x = −0 counts as negative only
    // with y = ±0 too (atan2(±0, −0) = ±π); with y ≠ 0 the angle is ±π/2. The sign
    // test by copysign (an and of the sign bit).
    let x_neg = c(1.0).copysign(x).lt(zero) & (x.ne(zero) | !swap);
    let pio2 = |a: T| c(FRAC_PI_2) + (c(PIO2_LO) + a);
    let r = T::select(
        swap,
        T::select(x_neg, pio2(alpha), pio2(-alpha)),
        T::select(x_neg, c(PI) + (c(PI_LO) - alpha), alpha),
    );
    // r ≥ +0: the sign is y's.
    r.copysign(y)
}

/// 1.5·2⁵²: adding it to a double of magnitude below 2⁵¹ rounds it to an integer k
/// (to nearest, ties to even), which then sits in the low bits of the sum's
/// mantissa (two's complement for negative k); subtracting it again gives k as a
/// double.
pub(super) const TOINT: f64 = 6_755_399_441_055_744.0;

/// Largest |x| (rad) that [`sin_cos`] reduces itself (about 40 turns); larger or
/// infinite x goes to `f64::sin_cos`. The products k times the first two parts of
/// 2π/256 are exact far beyond (k < 2²¹, 5e4 rad), but the reduction rounds r twice,
/// and from about 300 rad on the second rounding brings results near 0.0125 to
/// 3 ulp from the platform's (found by review: 2.59 ulp from the exact value at
/// 2.4e4 rad; keeping the two rounding errors cost 3.5 ns of `Arm::forward`'s 16.4).
pub(crate) const SIN_COS_MAX: f64 = 256.0;

/// (sin x, cos x), within 2 ulp of the platform's `f64::sin` and `f64::cos` (1 ulp
/// for all but about 1 in 10 000 random angles; tested), by the module's table
/// method; x with |x| ≥ [`SIN_COS_MAX`] (or infinite) goes to `f64::sin_cos`.
/// sin(−0) is +0 here (the platform gives −0).
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    // The table's result is computed before the range test, for every x (any x
    // reads a row of the table, none outside it): as arithmetic on x alone, LLVM
    // shares it between calls on the same angle (forward, J and J⁻¹ of one q),
    // which it could not do through a branch around it.
    let fast = table_sin_cos(x);
    // (A NaN x gives NaN by the table's arithmetic too.)
    if x.abs() >= SIN_COS_MAX {
        // The library's sin and cos, inline: a call LLVM knows to be pure, which
        // keeps the sharing (an out-of-line function would be taken to write
        // memory, and every later load of an angle redone).
        std::hint::cold_path();
        return x.sin_cos();
    }
    fast
}

/// `[sin x, cos x, sin y, cos y, sin z, cos z]`, each to the bit [`sin_cos`]'s (the
/// joint angles' sines and cosines for FK and the Jacobians), with one range test
/// for the three angles after the table's arithmetic instead of one per angle.
///
/// With no branch between them, LLVM packs the first two angles' table arithmetic
/// into SSE2 pairs, and it shares the whole of it between the calls on one q
/// (forward, J and J⁻¹). Seventeenth session, `ops` min: `forward` 16.4 → 14.3 ns,
/// `fk_j_jinv` 28.5 → 26.6, `pose_jacobian` 23.4 → 20.9, `jacobian_dot` 22.4 →
/// 19.9 (BENCHMARKS.md).
#[inline(always)]
pub(crate) fn sin_cos3(x: f64, y: f64, z: f64) -> [f64; 6] {
    let (s1, c1) = table_sin_cos(x);
    let (s2, c2) = table_sin_cos(y);
    let (s3, c3) = table_sin_cos(z);
    if (x.abs() >= SIN_COS_MAX) | (y.abs() >= SIN_COS_MAX) | (z.abs() >= SIN_COS_MAX) {
        std::hint::cold_path();
        return sin_cos3_slow(x, y, z);
    }
    [s1, c1, s2, c2, s3, c3]
}

/// [`sin_cos3`] when an angle is beyond the table's range: [`sin_cos`] of each.
///
/// `#[inline]`, not `#[inline(never)]`: LLVM then compiles a copy in the calling
/// crate, sees that it writes no memory but its result, and keeps the angles it
/// loaded before the call. Behind a declaration alone, every later load of an angle
/// was redone after the call's block and the table's arithmetic with it
/// (`fk_j_jinv` 28.5 → 51.5 ns, `ops` min). It stays out of line, being cold.
#[cold]
#[inline]
fn sin_cos3_slow(x: f64, y: f64, z: f64) -> [f64; 6] {
    let (s1, c1) = sin_cos(x);
    let (s2, c2) = sin_cos(y);
    let (s3, c3) = sin_cos(z);
    [s1, c1, s2, c2, s3, c3]
}

/// [`sin_cos`]'s table method, right for |x| < [`SIN_COS_MAX`].
#[inline(always)]
fn table_sin_cos(x: f64) -> (f64, f64) {
    let kb = x * INV_STEP + TOINT;
    let k = kb - TOINT;
    let [s, c, s_lo, c_lo] = SIN_COS[(kb.to_bits() & 255) as usize];
    // x − k·2π/256: the first product and difference are exact.
    let r = ((x - k * STEP[0]) - k * STEP[1]) - k * STEP[2];
    let r2 = r * r;
    let sin_r = r + r * r2 * (-1.0 / 6.0 + r2 * (1.0 / 120.0 - r2 * (1.0 / 5040.0)));
    let cos_r_1 = r2 * (-0.5 + r2 * (1.0 / 24.0 - r2 * (1.0 / 720.0)));
    (
        s + (s_lo + (c * sin_r + s * cos_r_1)),
        c + (c_lo - (s * sin_r - c * cos_r_1)),
    )
}

#[cfg(test)]
mod tests {
    use super::super::lanes::F4;
    use super::super::test_util::{lcg, ulps};
    use super::*;
    use std::cell::Cell;
    use std::f64::consts::FRAC_PI_2;

    /// `sin_cos3` is `sin_cos` of each angle to the bit, whichever angles are beyond
    /// the table's range (one range test for three), on random triples mixing small,
    /// boundary, large and non-finite angles.
    #[test]
    fn sin_cos3_is_sin_cos_of_each_angle_to_the_bit() {
        let mut next = lcg(0x0dd_ba11_cafe_f00d);
        let special = [
            0.0,
            -0.0,
            SIN_COS_MAX,
            -SIN_COS_MAX,
            f64::from_bits(SIN_COS_MAX.to_bits() - 1),
            -f64::from_bits(SIN_COS_MAX.to_bits() - 1),
            1e3,
            -4e4,
            1e300,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let mut pick = || -> f64 {
            let u = next();
            if u < 0.5 {
                (2.0 * next() - 1.0) * SIN_COS_MAX
            } else if u < 0.6 {
                (2.0 * next() - 1.0) * 8.0
            } else if u < 0.75 {
                (2.0 * next() - 1.0) * 1e6
            } else {
                special[(next() * special.len() as f64) as usize % special.len()]
            }
        };
        let bits = |v: (f64, f64)| [v.0.to_bits(), v.1.to_bits()];
        let (mut slow, mut fast) = (0, 0);
        for _ in 0..200_000 {
            let (x, y, z) = (pick(), pick(), pick());
            let got = sin_cos3(x, y, z).map(f64::to_bits);
            let want = [bits(sin_cos(x)), bits(sin_cos(y)), bits(sin_cos(z))].concat();
            assert_eq!(got[..], want[..], "sin_cos3({x:e}, {y:e}, {z:e})");
            if [x, y, z].iter().any(|v| v.abs() >= SIN_COS_MAX) {
                slow += 1;
            } else {
                fast += 1;
            }
        }
        // Both paths were taken often.
        assert!(slow > 50_000 && fast > 50_000, "{slow} slow, {fast} fast");
    }

    /// The fast atan2 against the platform's (independent implementation) on 400 000
    /// pseudo-random pairs over every octant and many magnitudes (within 1 ulp), at
    /// every range boundary of its reduction, on the rare pairs 2 ulp away, and on
    /// zeros, infinities and NaN.
    #[test]
    fn fast_atan2_matches_the_platform() {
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
        // 2 ulp from the platform's, 1.5 ulp from the exact value (found by review,
        // 7 of 240 million pairs; fdlibm's Horner form had them too): t just above
        // 1/4, 1/8 or 1/16 in the direct range.
        for (y, x) in [
            (0x20d0_2479_4784_6428u64, 0x20f0_0c24_67aa_246eu64),
            (0x3872_fd9b_f13f_4958, 0x3892_df15_25d9_b4b4),
            (0x50c7_cc3c_249e_2d9c, 0x50e7_9a11_f4d5_5892),
            (0x691f_aed5_000a_c98c, 0x693f_7202_ca38_9806),
            (0x790c_e391_d69f_c2b0, 0x793c_cad0_234b_b26a),
            (0x5a27_f84d_c966_0580, 0x5a67_f46f_7d36_430a),
            (0xa873_6a55_2e4f_bd60, 0x28b3_67b8_d683_9417),
        ] {
            let (y, x) = (f64::from_bits(y), f64::from_bits(x));
            let d = ulps(atan2(y, x), y.atan2(x));
            assert!(d <= 2, "atan2({y:e}, {x:e}): {d} ulp");
            assert_eq!(atan2_select(y, x).to_bits(), atan2(y, x).to_bits());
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

    /// Double-double arithmetic for the tables' reference: (hi, lo) with |lo| at most
    /// half an ulp of hi; products exact by `mul_add` (a correctly rounded fused
    /// multiply-add on every platform).
    #[derive(Clone, Copy)]
    struct Dd(f64, f64);

    fn two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let v = s - a;
        Dd(s, (a - (s - v)) + (b - v))
    }

    impl Dd {
        fn add(self, o: Dd) -> Dd {
            let Dd(s, e) = two_sum(self.0, o.0);
            let e = e + self.1 + o.1;
            two_sum(s, e)
        }
        fn mul(self, o: Dd) -> Dd {
            let p = self.0 * o.0;
            let e = self.0.mul_add(o.0, -p) + (self.0 * o.1 + self.1 * o.0);
            two_sum(p, e)
        }
        fn div_small(self, n: f64) -> Dd {
            // (hi + lo)/n with the quotient's remainder kept by mul_add.
            let q = self.0 / n;
            let rem = (-q).mul_add(n, self.0) + self.1;
            two_sum(q, rem / n)
        }
        fn neg(self) -> Dd {
            Dd(-self.0, -self.1)
        }
    }

    /// sin and cos of x (a double-double, |x| ≤ 2π) by their Taylor series in
    /// double-double arithmetic, to about 1e-30 absolute (the largest term is below
    /// 100): the tables' independent reference.
    fn dd_sin_cos(x: Dd) -> (Dd, Dd) {
        let (mut sin, mut cos) = (Dd(0.0, 0.0), Dd(0.0, 0.0));
        let mut term = Dd(1.0, 0.0); // x^n / n!
        for n in 0..80 {
            match n % 4 {
                0 => cos = cos.add(term),
                1 => sin = sin.add(term),
                2 => cos = cos.add(term.neg()),
                _ => sin = sin.add(term.neg()),
            }
            term = term.mul(x).div_small(f64::from(n + 1));
        }
        (sin, cos)
    }

    /// Every row of the sin/cos table against double-double Taylor series at
    /// k·2π/256 (2π/256 = π/128 from π's double-double PI + PI_LO): each hi is the
    /// double nearest the reference, each lo the rest to 1e-29.
    #[test]
    fn sin_cos_table_rows_are_the_double_doubles_of_their_angles() {
        let pi = Dd(PI, PI_LO);
        for (k, row) in SIN_COS.iter().enumerate() {
            let x = pi.mul(Dd(k as f64, 0.0)).div_small(128.0);
            let (s, c) = dd_sin_cos(x);
            for (name, hi, lo, exact) in [("sin", row[0], row[2], s), ("cos", row[1], row[3], c)] {
                // hi + lo within 1e-29 of the reference, and hi the nearest double:
                // |lo| at most half an ulp of hi (so hi = round(hi + lo)).
                let miss = Dd(hi, lo).add(exact.neg());
                assert!(
                    miss.0.abs() < 1e-29,
                    "{name}(2π·{k}/256): table {hi:e} + {lo:e}, series {:e} + {:e}",
                    exact.0,
                    exact.1
                );
                let half_ulp = if hi == 0.0 {
                    0.0
                } else {
                    hi.abs() * f64::EPSILON / 2.0
                };
                assert!(
                    lo.abs() <= half_ulp,
                    "{name}(2π·{k}/256): lo {lo:e} for hi {hi:e}"
                );
            }
        }
        // The step's three parts: their sum is π/128 to 1e-36 relative, and the
        // first two have at most 32 significant bits (their products by k < 2²¹ exact).
        let step = pi.div_small(128.0);
        let parts = Dd(STEP[0], 0.0).add(Dd(STEP[1], 0.0)).add(Dd(STEP[2], 0.0));
        assert!(parts.add(step.neg()).0.abs() < 1e-36 * step.0);
        for part in &STEP[..2] {
            assert_eq!(part.to_bits() & ((1 << 21) - 1), 0, "{part:e}");
        }
        assert!((INV_STEP - 128.0 / PI).abs() <= 128.0 / PI * f64::EPSILON);
    }

    /// The table sin/cos against the platform's (an independent implementation): on
    /// 3 000 000 pseudo-random angles up to its range (within 1 ulp for all but
    /// about 1 in 10 000), on 2 000 000 in the bands where the 2 ulp cases lie (sin
    /// or cos between 0.0122 and 0.0157, next to a zero: the result about half its
    /// table row's value), at both sides of every boundary between table rows
    /// (where k's rounding flips, |r| ≈ π/256), at the doubles next to multiples of
    /// π/2 (near a zero of either function, where only the reduction's accuracy
    /// keeps the digits), on the angles a review found 3 ulp off when the range
    /// went to 4e4 rad; the platform's bits beyond the range; NaN for non-finite
    /// angles.
    #[test]
    fn table_sin_cos_within_two_ulp_of_the_platform() {
        let mut next = lcg(0x5851_f42d_4c95_7f2d);
        let (one, total) = (Cell::new(0u64), Cell::new(0u64));
        let check = |x: f64| {
            let (s, c) = sin_cos(x);
            let d = ulps(s, x.sin()).max(ulps(c, x.cos()));
            assert!(
                d <= 2,
                "sin_cos({x:e}) = ({s:e}, {c:e}): {d} ulp from the platform's"
            );
            total.set(total.get() + 1);
            one.set(one.get() + u64::from(d <= 1));
        };
        let max = SIN_COS_MAX * (1.0 - f64::EPSILON);
        for i in 0..3_000_000u32 {
            let span = [1.0, 4.0, 10.0, 100.0, max][i as usize % 5];
            check((2.0 * next() - 1.0) * span);
        }
        let (one_random, random) = (one.get(), total.get());
        assert!(
            one_random as f64 >= 0.9998 * random as f64,
            "{one_random} of {random} within 1 ulp"
        );
        let quarter_turns = (SIN_COS_MAX / FRAC_PI_2) as u32;
        for i in 0..2_000_000u32 {
            let m = f64::from(i % (quarter_turns + 1));
            let x =
                m * FRAC_PI_2 + (0.0122 + 0.0035 * next()) * if i % 3 == 0 { -1.0 } else { 1.0 };
            if x.abs() < SIN_COS_MAX {
                check(if i % 2 == 0 { x } else { -x });
            }
        }
        let step = 2.0 * PI / 256.0;
        let rows = (SIN_COS_MAX / step) as i64 + 1;
        for k in -rows..=rows {
            let edge = (k as f64 + 0.5) * step;
            for d in -3i64..=3 {
                let x = f64::from_bits(edge.to_bits().wrapping_add_signed(d));
                if x.abs() < SIN_COS_MAX {
                    check(x);
                }
            }
        }
        for m in -i64::from(quarter_turns)..=i64::from(quarter_turns) {
            let x = m as f64 * FRAC_PI_2;
            for d in -4i64..=4 {
                check(f64::from_bits(x.to_bits().wrapping_add_signed(d)));
            }
        }
        // 3 ulp from the platform's with the range at 4e4 rad (found by review).
        for bits in [
            0x40e3_670d_82f6_cab0u64,
            0x40d6_ffbb_ed82_79b7,
            0x409d_9978_173e_ff20,
            0xc0e2_c251_a0e1_3ecc,
            0xc0d0_77a0_ba7d_9159,
            0x4083_af03_03bd_18cb,
            0xc082_5bb9_1346_60bc,
        ] {
            check(f64::from_bits(bits));
        }
        for x in [0.0, 5e-324, -1e-300, 1e-8, -0.5, 1.0] {
            check(x);
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(
            sin_cos(-0.0).0.to_bits(),
            0.0f64.to_bits(),
            "sin(−0) is +0 here"
        );
        // Beyond the range, and non-finite: the platform's result, to the bit.
        let edge = SIN_COS_MAX;
        for x in [edge, -edge, 1e6, -3.3e7, 1e300, f64::MAX] {
            let (s, c) = sin_cos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (x.sin().to_bits(), x.cos().to_bits()),
                "{x}"
            );
        }
        let below = f64::from_bits(edge.to_bits() - 1);
        check(below);
        check(-below);
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "sin_cos({x}) = ({s}, {c})");
        }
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
