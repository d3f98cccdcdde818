//! Bézier curve of any degree, with optional extrapolation past u = 1.

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is deliberate: it also rejects NaN"
)]

use super::curve::{Curve, CurvePoint};
use super::error::{PathError, check_finite, check_point};
use crate::math::Vec3;

/// Highest supported degree (the binomial coefficients stay far from overflow).
pub const MAX_BEZIER_DEGREE: usize = 200;

/// A Bézier curve B(u) = Σᵢ C(n,i) uⁱ (1 − u)ⁿ⁻ⁱ Pᵢ of degree n ≥ 1 with control
/// points P₀…Pₙ (m), on the domain [0, u_end]; u_end > 1 extrapolates the same
/// polynomial past P_n (paper 5.3), u_end < 1 stops early.
///
/// Derivatives are the hodographs: B' is the degree-(n−1) Bézier curve with control
/// points n (P_{i+1} − Pᵢ), and so on for B'' and B'''. Every evaluation uses the
/// Volk–Schumaker nested (Horner) form of the Bernstein sum in the ratio u/(1−u)
/// (for u ≤ ½) or (1−u)/u (for u > ½), whose ratio has magnitude ≤ 1 on [0, ∞):
/// O(n) operations, no allocation, no cancellation of large terms.
#[derive(Clone, Debug, PartialEq)]
pub struct Bezier {
    points: Vec<Vec3>,
    h1: Vec<Vec3>,
    h2: Vec<Vec3>,
    h3: Vec<Vec3>,
    u_end: f64,
}

/// The difference (hodograph) control points k (P_{i+1} − P_i) of a degree-k curve.
fn hodograph(p: &[Vec3]) -> Vec<Vec3> {
    let k = p.len().saturating_sub(1) as f64;
    p.windows(2).map(|w| (w[1] - w[0]) * k).collect()
}

/// The Bernstein sum of control points `p` (degree p.len() − 1) at u; zero when empty.
#[must_use]
pub(crate) fn bernstein(p: &[Vec3], u: f64) -> Vec3 {
    let Some(n) = p.len().checked_sub(1) else {
        return Vec3::zeros();
    };
    if n == 0 {
        return p[0];
    }
    let nf = n as f64;
    if u <= 0.5 {
        // (1−u)^n Σ C(n,i) P_i r^i, r = u/(1−u), Horner from i = n down.
        let r = u / (1.0 - u);
        let mut binom = 1.0; // C(n, n)
        let mut acc = p[n];
        for i in (0..n).rev() {
            binom = binom * (i + 1) as f64 / (nf - i as f64); // C(n, i) = C(n, i+1)(i+1)/(n−i)
            acc = acc * r + p[i] * binom;
        }
        acc * (1.0 - u).powi(n as i32)
    } else {
        // u^n Σ C(n,i) P_i q^(n−i), q = (1−u)/u, Horner from i = 0 up.
        let q = (1.0 - u) / u;
        let mut binom = 1.0; // C(n, 0)
        let mut acc = p[0];
        for (i, pi) in p.iter().enumerate().skip(1) {
            binom = binom * (nf - i as f64 + 1.0) / i as f64; // C(n, i) = C(n, i−1)(n−i+1)/i
            acc = acc * q + pi * binom;
        }
        acc * u.powi(n as i32)
    }
}

impl Bezier {
    /// A Bézier curve through control points `points` (at least 2, m) on [0, u_end].
    ///
    /// # Errors
    /// Fewer than 2 points, more than [`MAX_BEZIER_DEGREE`] + 1, a non-finite point, or
    /// `u_end` not finite and > 0.
    pub fn new(points: Vec<Vec3>, u_end: f64) -> Result<Bezier, PathError> {
        if points.len() < 2 {
            return Err(PathError::TooFewPoints {
                field: "points".into(),
                got: points.len(),
                need: 2,
            });
        }
        if points.len() > MAX_BEZIER_DEGREE + 1 {
            return Err(PathError::invalid(
                "points",
                format!("{} points", points.len()),
                format!(
                    "at most {} control points (degree {MAX_BEZIER_DEGREE})",
                    MAX_BEZIER_DEGREE + 1
                ),
            ));
        }
        for (i, p) in points.iter().enumerate() {
            check_point(&format!("points[{i}]"), p)?;
        }
        check_finite("u_end", u_end, "dimensionless")?;
        if !(u_end > 0.0) {
            return Err(PathError::invalid(
                "u_end",
                crate::math::Num(u_end).to_string(),
                "u_end must be > 0 (1 = the last control point; > 1 extrapolates)",
            ));
        }
        let h1 = hodograph(&points);
        let h2 = hodograph(&h1);
        let h3 = hodograph(&h2);
        Ok(Bezier {
            points,
            h1,
            h2,
            h3,
            u_end,
        })
    }

    /// The control points P₀…Pₙ, m.
    #[must_use]
    pub fn points(&self) -> &[Vec3] {
        &self.points
    }

    /// The degree n.
    #[must_use]
    pub fn degree(&self) -> usize {
        self.points.len() - 1
    }

    /// The end of the domain.
    #[must_use]
    pub fn u_end(&self) -> f64 {
        self.u_end
    }
}

impl Curve for Bezier {
    fn domain(&self) -> (f64, f64) {
        (0.0, self.u_end)
    }

    fn eval(&self, u: f64) -> CurvePoint {
        CurvePoint {
            p: bernstein(&self.points, u),
            d1: bernstein(&self.h1, u),
            d2: bernstein(&self.h2, u),
            d3: bernstein(&self.h3, u),
        }
    }

    fn position(&self, u: f64) -> Vec3 {
        bernstein(&self.points, u)
    }

    fn tangent(&self, u: f64) -> Vec3 {
        bernstein(&self.h1, u)
    }

    fn kind(&self) -> &'static str {
        "bezier"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Direct binomial formula Σ C(n,i) uⁱ(1−u)ⁿ⁻ⁱ Pᵢ with binomials from factorials.
    fn direct(p: &[Vec3], u: f64) -> Vec3 {
        let n = p.len() - 1;
        let fact = |k: usize| (1..=k).map(|x| x as f64).product::<f64>();
        p.iter().enumerate().fold(Vec3::zeros(), |acc, (i, pi)| {
            let c = fact(n) / (fact(i) * fact(n - i));
            acc + pi * (c * u.powi(i as i32) * (1.0 - u).powi((n - i) as i32))
        })
    }

    /// de Casteljau (a third algorithm) for position.
    fn casteljau(p: &[Vec3], u: f64) -> Vec3 {
        let mut q = p.to_vec();
        for r in 1..q.len() {
            for i in 0..q.len() - r {
                q[i] = q[i] * (1.0 - u) + q[i + 1] * u;
            }
        }
        q[0]
    }

    fn pts(n: usize) -> Vec<Vec3> {
        (0..=n)
            .map(|i| {
                let x = i as f64;
                Vec3::new(0.1 * x, (0.7 * x).sin() * 0.2, 0.05 * x * x - 0.1)
            })
            .collect()
    }

    #[test]
    fn against_direct_bernstein_sum_degrees_1_to_8() {
        for n in 1..=8 {
            let b = Bezier::new(pts(n), 1.6).unwrap();
            for k in 0..=32 {
                let u = 1.6 * f64::from(k) / 32.0;
                let e = b.eval(u);
                assert!((e.p - direct(&pts(n), u)).norm() < 1e-13, "n={n} u={u}");
                assert!((e.p - casteljau(&pts(n), u)).norm() < 1e-13, "n={n} u={u}");
            }
            // End points interpolate.
            assert!((b.eval(0.0).p - pts(n)[0]).norm() < 1e-15);
            assert!((b.eval(1.0).p - pts(n)[n]).norm() < 1e-14);
        }
    }

    #[test]
    fn derivatives_against_central_differences() {
        for n in 1..=8 {
            let b = Bezier::new(pts(n), 1.5).unwrap();
            let h = 1e-5;
            for k in 1..30 {
                let u = 1.5 * f64::from(k) / 30.0;
                let (m, e, p) = (b.eval(u - h), b.eval(u), b.eval(u + h));
                let fd1 = (p.p - m.p) / (2.0 * h);
                let fd2 = (p.d1 - m.d1) / (2.0 * h);
                let fd3 = (p.d2 - m.d2) / (2.0 * h);
                let sc = 1.0 + e.d1.norm() + e.d2.norm() + e.d3.norm();
                assert!((fd1 - e.d1).norm() < 1e-7 * sc, "n={n} u={u} d1");
                assert!((fd2 - e.d2).norm() < 1e-7 * sc, "n={n} u={u} d2");
                assert!((fd3 - e.d3).norm() < 1e-7 * sc, "n={n} u={u} d3");
            }
        }
    }

    #[test]
    fn extrapolated_cubic_matches_power_form() {
        // Cubic with P = (0,0,0),(1,0,0),(1,1,0),(0,1,1): power form
        // B(u) = P0 + 3u(P1−P0) + 3u²(P2−2P1+P0) + u³(P3−3P2+3P1−P0).
        let p = vec![
            Vec3::zeros(),
            Vec3::x(),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 1.0),
        ];
        let b = Bezier::new(p.clone(), 2.0).unwrap();
        let c1 = (p[1] - p[0]) * 3.0;
        let c2 = (p[2] - p[1] * 2.0 + p[0]) * 3.0;
        let c3 = p[3] - p[2] * 3.0 + p[1] * 3.0 - p[0];
        for &u in &[1.0, 1.2, 1.5, 1.99, 2.0] {
            let e = b.eval(u);
            assert!(
                (e.p - (p[0] + c1 * u + c2 * u * u + c3 * u * u * u)).norm() < 1e-13,
                "u={u}"
            );
            assert!((e.d1 - (c1 + c2 * (2.0 * u) + c3 * (3.0 * u * u))).norm() < 1e-12);
            assert!((e.d2 - (c2 * 2.0 + c3 * (6.0 * u))).norm() < 1e-12);
            assert!((e.d3 - c3 * 6.0).norm() < 1e-12);
        }
        assert_eq!(b.domain(), (0.0, 2.0));
    }

    #[test]
    fn errors() {
        assert!(matches!(
            Bezier::new(vec![Vec3::zeros()], 1.0),
            Err(PathError::TooFewPoints { got: 1, .. })
        ));
        assert!(Bezier::new(pts(3), 0.0).is_err());
        assert!(Bezier::new(pts(3), f64::NAN).is_err());
        let mut p = pts(3);
        p[2].y = f64::INFINITY;
        let e = Bezier::new(p, 1.0).unwrap_err();
        assert!(e.to_string().contains("points[2]"), "{e}");
    }
}
