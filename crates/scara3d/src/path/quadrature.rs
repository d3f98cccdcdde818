//! Gauss–Kronrod G7–K15 quadrature, single interval and adaptive.
//!
//! The nodes and weights are QUADPACK's `qk15` (R. Piessens, E. de Doncker-Kapenga,
//! C. Überhuber, D. Kahaner, *QUADPACK: A Subroutine Package for Automatic
//! Integration*, Springer 1983), given to more digits than a double holds. The
//! 15-point Kronrod rule integrates polynomials of degree ≤ 22 exactly, the embedded
//! 7-point Gauss rule those of degree ≤ 13; |K15 − G7| estimates the error of G7 and
//! so bounds (very pessimistically, for a smooth integrand) the error of K15.

/// Kronrod abscissae on [−1, 1], largest first; the odd indices (1, 3, 5, 7) are the
/// 7-point Gauss abscissae, index 7 is the centre.
#[allow(
    clippy::excessive_precision,
    reason = "the published digits, kept for traceability"
)]
const XGK: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.0,
];

/// Kronrod weights for `XGK`.
#[allow(
    clippy::excessive_precision,
    reason = "the published digits, kept for traceability"
)]
const WGK: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];

/// Gauss weights for `XGK[1]`, `XGK[3]`, `XGK[5]` and the centre `XGK[7]`.
#[allow(
    clippy::excessive_precision,
    reason = "the published digits, kept for traceability"
)]
const WG: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// The result of one G7–K15 application on an interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Gk15 {
    /// The 15-point Kronrod estimate of ∫ f.
    pub(crate) value: f64,
    /// |K15 − G7|, an upper estimate of the error of `value`.
    pub(crate) error: f64,
    /// False when some sample of f was not finite; `bad_x` is then the first such x.
    pub(crate) finite: bool,
    /// First abscissa where f was not finite (meaningful when `finite` is false).
    pub(crate) bad_x: f64,
}

/// G7–K15 on [a, b]: 15 evaluations of `f`, no allocation.
pub(crate) fn gk15<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> Gk15 {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut finite = fc.is_finite();
    let mut bad_x = if finite { f64::NAN } else { c };
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for j in 0..7 {
        let dx = h * XGK[j];
        let (x1, x2) = (c - dx, c + dx);
        let (f1, f2) = (f(x1), f(x2));
        if finite && !(f1.is_finite() && f2.is_finite()) {
            finite = false;
            bad_x = if f1.is_finite() { x2 } else { x1 };
        }
        k += WGK[j] * (f1 + f2);
        if j % 2 == 1 {
            g += WG[j / 2] * (f1 + f2);
        }
    }
    Gk15 {
        value: k * h,
        error: ((k - g) * h).abs(),
        finite,
        bad_x,
    }
}

/// 15-point Kronrod value of ∫ₐᵇ f only (for the short partial integrals of the
/// arc-length inversion).
#[must_use]
pub(crate) fn k15<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> f64 {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut k = WGK[7] * f(c);
    for j in 0..7 {
        let dx = h * XGK[j];
        k += WGK[j] * (f(c - dx) + f(c + dx));
    }
    k * h
}

/// Integrates a scalar function over [a, b] by adaptive bisection with G7–K15 until
/// the summed error estimates are below `abs_tol`. Returns the value and the sum of
/// the error estimates. Test and reference helper; the arc-length table has its own
/// loop that also records the intervals.
#[cfg(test)]
pub(crate) fn integrate<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    abs_tol: f64,
) -> (f64, f64) {
    fn rec<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64, tol: f64, depth: u32) -> (f64, f64) {
        let r = gk15(f, a, b);
        if r.error <= tol || depth >= 40 {
            return (r.value, r.error);
        }
        let m = 0.5 * (a + b);
        let (v1, e1) = rec(f, a, m, 0.5 * tol, depth + 1);
        let (v2, e2) = rec(f, m, b, 0.5 * tol, depth + 1);
        (v1 + v2, e1 + e2)
    }
    rec(&mut f, a, b, abs_tol, 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫_{-1}^{1} x^k dx = 2/(k+1) for even k, 0 for odd k.
    fn moment(k: i32) -> f64 {
        if k % 2 == 1 {
            0.0
        } else {
            2.0 / f64::from(k + 1)
        }
    }

    #[test]
    fn kronrod_exact_to_degree_22_gauss_to_13() {
        for k in 0..=22 {
            let r = gk15(&mut |x: f64| x.powi(k), -1.0, 1.0);
            assert!(
                (r.value - moment(k)).abs() < 1e-14,
                "K15 degree {k}: {}",
                r.value
            );
            let g = r.value; // G7 = K15 ± error
            if k <= 13 {
                assert!(r.error < 1e-14, "G7 degree {k}: error {}", r.error);
            }
            let _ = g;
        }
        // Degree 14: G7 is no longer exact (its error is visible), K15 still is.
        let r = gk15(&mut |x: f64| x.powi(14), -1.0, 1.0);
        assert!(r.error > 1e-6);
        // Degree 24: K15 not exact either.
        let r = gk15(&mut |x: f64| x.powi(24), -1.0, 1.0);
        assert!((r.value - moment(24)).abs() > 1e-12);
    }

    #[test]
    fn weights_sum_to_two() {
        let k: f64 = WGK[7] + 2.0 * WGK[..7].iter().sum::<f64>();
        let g: f64 = WG[3] + 2.0 * WG[..3].iter().sum::<f64>();
        assert!((k - 2.0).abs() < 1e-15 && (g - 2.0).abs() < 1e-15);
    }

    #[test]
    fn adaptive_against_closed_forms() {
        // ∫_0^π sin = 2; ∫_0^1 1/(1+25x²) = atan(5)/5; ∫_0^1 sqrt(x) = 2/3 (singular derivative).
        let (v, _) = integrate(f64::sin, 0.0, std::f64::consts::PI, 1e-13);
        assert!((v - 2.0).abs() < 1e-13);
        let (v, _) = integrate(|x| 1.0 / (1.0 + 25.0 * x * x), 0.0, 1.0, 1e-13);
        assert!((v - 5f64.atan() / 5.0).abs() < 1e-13);
        let (v, _) = integrate(f64::sqrt, 0.0, 1.0, 1e-12);
        assert!((v - 2.0 / 3.0).abs() < 1e-11);
    }

    #[test]
    fn non_finite_is_flagged() {
        let r = gk15(&mut |x: f64| if x > 0.5 { f64::NAN } else { x }, 0.0, 1.0);
        assert!(!r.finite && r.bad_x > 0.5);
    }
}
