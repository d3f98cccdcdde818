//! Four `f64` lanes in one 256-bit AVX register ([`Y4`]), for CPUs of `pulp`'s V3
//! level (AVX, AVX2, FMA, BMI1/2, LZCNT, SSE4.2 and earlier; every x86-64-v3 CPU:
//! Intel Core since Haswell, 2013, AMD since Excavator, 2015), detected at run time.
//! (The lanes use AVX instructions only, but pulp has no token for AVX alone.)
//!
//! [`super::lanes::F4`] (`wide::f64x4`) chooses its implementation when the crate is
//! compiled: on baseline x86-64 it is two SSE2 registers, whatever CPU runs the
//! binary. [`Y4`] is the same four lanes in one register, written with the AVX
//! intrinsics through `pulp`'s safe wrappers: a [`V3`] token, which exists only
//! where the CPU has the features, proves them, and each value carries it (it is
//! zero-sized). The code that uses [`Y4`] should run inside [`V3::vectorize`], so
//! that it is compiled for those features and the wrappers inline into it: outside
//! it every operation is a call (the same bits, slowly; the tests do that).
//!
//! Every operation is the one [`F4`](super::lanes::F4) performs on baseline x86-64,
//! lane by lane, with the same result bits: IEEE add, sub, mul, div and sqrt (no
//! fused multiply-add: the kernels' roundings stay those of the `f64` instance);
//! abs, neg and copysign on the sign bit; max and min with `wide`'s rule (the other
//! operand when the second is NaN); ordered comparisons (`!=` unordered); blends on
//! all-ones or all-zero masks. So a kernel gives the same bits in [`Y4`], in
//! [`F4`](super::lanes::F4) and in `f64` (tested).

use super::lanes::{LANES, Lanes, Real};
use super::trig::atan2_select;
use core::arch::x86_64::{
    __m256d, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_NEQ_UQ, _CMP_UNORD_Q,
};
use pulp::x86::V3;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Four `f64` lanes in one AVX register, with the token that proves the CPU has AVX2
/// and FMA (zero-sized).
#[derive(Clone, Copy)]
pub(crate) struct Y4 {
    v: __m256d,
    s: V3,
}

/// A lane mask of [`Y4`]: all ones where true, all zeros where false.
#[derive(Clone, Copy)]
pub(crate) struct M4 {
    m: __m256d,
    s: V3,
}

impl Y4 {
    /// The lanes `a`.
    #[inline(always)]
    pub(crate) fn new(s: V3, a: [f64; LANES]) -> Y4 {
        Y4 {
            v: pulp::cast(a),
            s,
        }
    }

    /// The lanes as an array.
    #[inline(always)]
    pub(crate) fn to_array(self) -> [f64; LANES] {
        pulp::cast(self.v)
    }

    #[inline(always)]
    fn with(self, v: __m256d) -> Y4 {
        Y4 { v, s: self.s }
    }

    #[inline(always)]
    fn mask(self, m: __m256d) -> M4 {
        M4 { m, s: self.s }
    }
}

macro_rules! binary {
    ($tr:ident $f:ident $op:ident) => {
        impl $tr for Y4 {
            type Output = Y4;
            #[inline(always)]
            fn $f(self, rhs: Y4) -> Y4 {
                self.with(self.s.avx.$op(self.v, rhs.v))
            }
        }
    };
}
binary!(Add add _mm256_add_pd);
binary!(Sub sub _mm256_sub_pd);
binary!(Mul mul _mm256_mul_pd);
binary!(Div div _mm256_div_pd);

impl Neg for Y4 {
    type Output = Y4;
    #[inline(always)]
    fn neg(self) -> Y4 {
        let a = self.s.avx;
        self.with(a._mm256_xor_pd(self.v, a._mm256_set1_pd(-0.0)))
    }
}

macro_rules! mask_binary {
    ($tr:ident $f:ident $op:ident) => {
        impl $tr for M4 {
            type Output = M4;
            #[inline(always)]
            fn $f(self, rhs: M4) -> M4 {
                M4 {
                    m: self.s.avx.$op(self.m, rhs.m),
                    s: self.s,
                }
            }
        }
    };
}
mask_binary!(BitAnd bitand _mm256_and_pd);
mask_binary!(BitOr bitor _mm256_or_pd);

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        let a = self.s.avx;
        M4 {
            m: a._mm256_xor_pd(self.m, a._mm256_set1_pd(f64::from_bits(u64::MAX))),
            s: self.s,
        }
    }
}

macro_rules! comparison {
    ($($name:ident $imm:ident),*) => {
        $(
            #[inline(always)]
            fn $name(self, other: Y4) -> M4 {
                self.mask(self.s.avx._mm256_cmp_pd::<$imm>(self.v, other.v))
            }
        )*
    };
}

impl Real for Y4 {
    type Mask = M4;
    #[inline(always)]
    fn lit(self, v: f64) -> Y4 {
        self.with(self.s.avx._mm256_set1_pd(v))
    }
    #[inline(always)]
    fn sqrt(self) -> Y4 {
        self.with(self.s.avx._mm256_sqrt_pd(self.v))
    }
    #[inline(always)]
    fn abs(self) -> Y4 {
        let a = self.s.avx;
        self.with(a._mm256_and_pd(self.v, a._mm256_set1_pd(f64::from_bits(i64::MAX as u64))))
    }
    #[inline(always)]
    fn max(self, other: Y4) -> Y4 {
        // `wide`'s rule: the hardware max takes the second operand when either is
        // NaN, so a NaN second operand is replaced by the first.
        let a = self.s.avx;
        let nan = a._mm256_cmp_pd::<_CMP_UNORD_Q>(other.v, other.v);
        self.with(a._mm256_blendv_pd(a._mm256_max_pd(self.v, other.v), self.v, nan))
    }
    #[inline(always)]
    fn min(self, other: Y4) -> Y4 {
        let a = self.s.avx;
        let nan = a._mm256_cmp_pd::<_CMP_UNORD_Q>(other.v, other.v);
        self.with(a._mm256_blendv_pd(a._mm256_min_pd(self.v, other.v), self.v, nan))
    }
    #[inline(always)]
    fn copysign(self, sign: Y4) -> Y4 {
        let a = self.s.avx;
        let bit = a._mm256_set1_pd(-0.0);
        self.with(a._mm256_or_pd(
            a._mm256_and_pd(sign.v, bit),
            a._mm256_andnot_pd(bit, self.v),
        ))
    }
    comparison!(gt _CMP_GT_OQ, ge _CMP_GE_OQ, lt _CMP_LT_OQ, le _CMP_LE_OQ, ne _CMP_NEQ_UQ);
    #[inline(always)]
    fn select(m: M4, a: Y4, b: Y4) -> Y4 {
        a.with(m.s.avx._mm256_blendv_pd(b.v, a.v, m.m))
    }
    #[inline(always)]
    fn all(m: M4) -> bool {
        m.s.avx._mm256_movemask_pd(m.m) == 0b1111
    }
    #[inline(always)]
    fn atan2(self, x: Y4) -> Y4 {
        atan2_select(self, x)
    }
    #[inline]
    fn zip(self, other: Y4, f: impl Fn(f64, f64) -> f64) -> Y4 {
        let (a, b) = (self.to_array(), other.to_array());
        Y4::new(self.s, std::array::from_fn(|i| f(a[i], b[i])))
    }
}

/// [`Y4`], with the token that proves the CPU has the V3 level (AVX2, FMA, …).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(pub(crate) V3);

/// The environment variable that, set to anything but `0` or the empty string,
/// keeps the portable lanes on a CPU that has AVX2 (read once per process), and the
/// crate-target build of `Arm::inverse` and `Arm::inverse_state` instead of their
/// AVX2 copies (`lanes::run_scalar_in_best`): for comparing the two, and for running
/// the tests on the portable code. The results are the same either way; only the
/// speed differs.
pub(crate) const DISABLE_AVX2_VAR: &str = "SCARA3D_DISABLE_AVX2";

impl Avx2 {
    /// The lanes of this CPU, when it has the V3 level (detected once with std's
    /// `is_x86_feature_detected!`, which also checks that the OS saves the AVX
    /// registers; then cached) and [`DISABLE_AVX2_VAR`] does not turn them off.
    /// One load and one test once cached: the one-point entry points ask on every
    /// call (`lanes::run_scalar_in_best`).
    #[inline]
    pub(crate) fn detect() -> Option<Avx2> {
        static LANES: std::sync::OnceLock<Option<Avx2>> = std::sync::OnceLock::new();
        *LANES.get_or_init(|| {
            let allowed =
                std::env::var_os(DISABLE_AVX2_VAR).is_none_or(|v| v.is_empty() || v == "0");
            if allowed {
                V3::try_new().map(Avx2)
            } else {
                None
            }
        })
    }
}

impl Lanes for Avx2 {
    type L = Y4;
    #[inline(always)]
    fn load(self, a: [f64; LANES]) -> Y4 {
        Y4::new(self.0, a)
    }
    #[inline(always)]
    fn store(x: Y4) -> [f64; LANES] {
        x.to_array()
    }
    #[inline(always)]
    fn transpose(self, [a, b, c, d]: [Y4; LANES]) -> [Y4; LANES] {
        let x = self.0.avx;
        // [a0 b0 a2 b2], [a1 b1 a3 b3], and the same of c and d; then their halves.
        let (ab0, ab1) = (
            x._mm256_unpacklo_pd(a.v, b.v),
            x._mm256_unpackhi_pd(a.v, b.v),
        );
        let (cd0, cd1) = (
            x._mm256_unpacklo_pd(c.v, d.v),
            x._mm256_unpackhi_pd(c.v, d.v),
        );
        [
            a.with(x._mm256_permute2f128_pd::<0x20>(ab0, cd0)),
            a.with(x._mm256_permute2f128_pd::<0x20>(ab1, cd1)),
            a.with(x._mm256_permute2f128_pd::<0x31>(ab0, cd0)),
            a.with(x._mm256_permute2f128_pd::<0x31>(ab1, cd1)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::super::lanes::{F4, Portable};
    use super::*;

    /// Special values and ordinary ones: signed zeros, infinities, NaN, subnormals,
    /// the extremes, and numbers near 1 and π.
    fn values() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -2.5,
            3.0,
            std::f64::consts::PI,
            -std::f64::consts::FRAC_PI_2,
            1e-300,
            -1e-310,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
            // A signalling NaN and a quiet one with a payload.
            f64::from_bits(0x7ff0_0000_0000_0001),
            f64::from_bits(0xfff8_dead_beef_0001),
            1e154,
            -7e-17,
        ];
        // A fixed-seed LCG over magnitudes from 1e-8 to 1e8, both signs.
        let mut x: u64 = 0x0dd_ba11_5eed_0001;
        for _ in 0..200 {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            let sign = if x & 1 == 0 { 1.0 } else { -1.0 };
            v.push(sign * 10f64.powf(16.0 * u - 8.0));
        }
        v
    }

    /// Every operation of [`Y4`] gives, lane by lane and bit for bit, what
    /// [`F4`] (`wide`, the portable lanes) gives, on all pairs of the values above
    /// (each lane a different pair), masks included; a CPU without AVX2 skips it.
    #[test]
    fn every_operation_matches_the_portable_lanes_to_the_bit() {
        // (On a CPU without the V3 level nothing uses these lanes.)
        let Some(avx2) = Avx2::detect() else {
            return;
        };
        let v = values();
        let pairs: Vec<(f64, f64)> = v
            .iter()
            .flat_map(|&a| v.iter().map(move |&b| (a, b)))
            .collect();
        let bits = |a: [f64; LANES]| a.map(f64::to_bits);
        let mask = |m: [f64; LANES]| m.map(|x| x.to_bits() != 0);
        let mut checked = 0;
        for four in pairs.chunks_exact(LANES) {
            let (a, b): ([f64; LANES], [f64; LANES]) = (
                std::array::from_fn(|i| four[i].0),
                std::array::from_fn(|i| four[i].1),
            );
            let (ya, yb) = (avx2.load(a), avx2.load(b));
            let (fa, fb) = (Portable.load(a), Portable.load(b));
            let y = |x: Y4| bits(x.to_array());
            let f = |x: F4| bits(x.to_array());
            let ctx = format!("{a:?} with {b:?}");
            assert_eq!(y(ya + yb), f(fa + fb), "add {ctx}");
            assert_eq!(y(ya - yb), f(fa - fb), "sub {ctx}");
            assert_eq!(y(ya * yb), f(fa * fb), "mul {ctx}");
            assert_eq!(y(ya / yb), f(fa / fb), "div {ctx}");
            assert_eq!(y(-ya), f(-fa), "neg {ctx}");
            assert_eq!(y(Real::sqrt(ya)), f(Real::sqrt(fa)), "sqrt {ctx}");
            assert_eq!(y(Real::abs(ya)), f(Real::abs(fa)), "abs {ctx}");
            assert_eq!(y(Real::max(ya, yb)), f(Real::max(fa, fb)), "max {ctx}");
            assert_eq!(y(Real::min(ya, yb)), f(Real::min(fa, fb)), "min {ctx}");
            assert_eq!(
                y(Real::copysign(ya, yb)),
                f(Real::copysign(fa, fb)),
                "copysign {ctx}"
            );
            assert_eq!(y(ya.lit(b[0])), f(fa.lit(b[0])), "lit {ctx}");
            // (`Real::atan2`: `wide` has an `atan2` of its own, which method syntax
            // would pick for F4.)
            assert_eq!(
                y(Real::atan2(ya, yb)),
                f(Real::atan2(fa, fb)),
                "atan2 {ctx}"
            );
            let yzip = ya.zip(yb, f64::hypot);
            assert_eq!(y(yzip), f(fa.zip(fb, f64::hypot)), "zip {ctx}");
            let ym = |m: M4| {
                mask(Y4::select(m, ya.lit(f64::from_bits(u64::MAX)), ya.lit(0.0)).to_array())
            };
            let fm = |m: F4| {
                mask(F4::select(m, fa.lit(f64::from_bits(u64::MAX)), fa.lit(0.0)).to_array())
            };
            let (yg, fg) = (ya.gt(yb), fa.gt(fb));
            assert_eq!(ym(yg), fm(fg), "gt {ctx}");
            assert_eq!(ym(ya.ge(yb)), fm(fa.ge(fb)), "ge {ctx}");
            assert_eq!(ym(ya.lt(yb)), fm(fa.lt(fb)), "lt {ctx}");
            assert_eq!(ym(ya.le(yb)), fm(fa.le(fb)), "le {ctx}");
            let (yn, fnn) = (ya.ne(yb), fa.ne(fb));
            assert_eq!(ym(yn), fm(fnn), "ne {ctx}");
            assert_eq!(ym(yg & yn), fm(fg & fnn), "and {ctx}");
            assert_eq!(ym(yg | !yn), fm(fg | !fnn), "or, not {ctx}");
            assert_eq!(Y4::all(yn), F4::all(fnn), "all {ctx}");
            assert_eq!(
                y(Y4::select(yg, ya, yb)),
                f(F4::select(fg, fa, fb)),
                "select {ctx}"
            );
            checked += 1;
        }
        assert!(checked > 12_000, "{checked}");
    }
}
