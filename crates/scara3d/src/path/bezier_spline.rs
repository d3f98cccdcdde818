//! C2 cubic Bézier spline through waypoints (paper 5.4 (c)).

use super::bezier::bernstein;
use super::curve::{Curve, CurvePoint};
use super::error::PathError;
use super::spline::{EndCondition, Knots, check_end, knot_vector, thomas};
use crate::math::Vec3;

/// A piecewise cubic Bézier curve through waypoints P₀…Pₙ whose control points
/// satisfy the C1 and C2 joint relations (paper 5.4 (c)).
///
/// Piece i runs over [tᵢ, tᵢ₊₁] (h = tᵢ₊₁ − tᵢ, local w = (u − tᵢ)/h) with control
/// points Pᵢ, Pᵢ + h mᵢ/3, Pᵢ₊₁ − h mᵢ₊₁/3, Pᵢ₊₁, where mᵢ = C'(tᵢ): this makes the
/// curve C1 by construction. C2 at tᵢ (equal second differences scaled by 1/h²) gives
/// the tridiagonal "slope" system
/// mᵢ₋₁/hᵢ₋₁ + 2(1/hᵢ₋₁ + 1/hᵢ) mᵢ + mᵢ₊₁/hᵢ = 3((Pᵢ − Pᵢ₋₁)/hᵢ₋₁² + (Pᵢ₊₁ − Pᵢ)/hᵢ²),
/// with natural ends 2m₀ + m₁ = 3(P₁ − P₀)/h₀ (C''(t₀) = 0; likewise at tₙ) or clamped
/// ends m₀, mₙ given (see [`EndCondition`]). Solved by the Thomas algorithm. In
/// position it is the same curve as [`super::CubicSpline`] (the C2 interpolating
/// cubic is unique), computed by a different algorithm.
#[derive(Clone, Debug, PartialEq)]
pub struct BezierSpline {
    t: Vec<f64>,
    /// Control points of each piece.
    ctrl: Vec<[Vec3; 4]>,
}

impl BezierSpline {
    /// The spline through `points` (m) with the given knot spacing and end conditions.
    ///
    /// # Errors
    /// Fewer than 2 points, a non-finite point or tangent, or repeated consecutive
    /// points (naming both indices).
    pub fn new(
        points: Vec<Vec3>,
        knots: Knots,
        end: EndCondition,
    ) -> Result<BezierSpline, PathError> {
        let t = knot_vector(&points, knots)?;
        check_end(&end)?;
        let n = points.len() - 1;
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let mut sub = vec![0.0; n + 1];
        let mut diag = vec![0.0; n + 1];
        let mut sup = vec![0.0; n + 1];
        let mut rhs = vec![Vec3::zeros(); n + 1];
        for i in 1..n {
            sub[i] = 1.0 / h[i - 1];
            diag[i] = 2.0 * (1.0 / h[i - 1] + 1.0 / h[i]);
            sup[i] = 1.0 / h[i];
            rhs[i] = ((points[i] - points[i - 1]) / (h[i - 1] * h[i - 1])
                + (points[i + 1] - points[i]) / (h[i] * h[i]))
                * 3.0;
        }
        match end {
            EndCondition::Natural => {
                diag[0] = 2.0;
                sup[0] = 1.0;
                rhs[0] = (points[1] - points[0]) * (3.0 / h[0]);
                sub[n] = 1.0;
                diag[n] = 2.0;
                rhs[n] = (points[n] - points[n - 1]) * (3.0 / h[n - 1]);
            }
            EndCondition::Clamped { start, end } => {
                diag[0] = 1.0;
                rhs[0] = start;
                diag[n] = 1.0;
                rhs[n] = end;
            }
        }
        thomas(&sub, &diag, &sup, &mut rhs);
        let m = rhs;
        let ctrl = (0..n)
            .map(|i| {
                [
                    points[i],
                    points[i] + m[i] * (h[i] / 3.0),
                    points[i + 1] - m[i + 1] * (h[i] / 3.0),
                    points[i + 1],
                ]
            })
            .collect();
        Ok(BezierSpline { t, ctrl })
    }

    /// The control points of each cubic piece, m.
    #[must_use]
    pub fn control_points(&self) -> &[[Vec3; 4]] {
        &self.ctrl
    }

    /// The knots t₀…tₙ, m.
    #[must_use]
    pub fn knots(&self) -> &[f64] {
        &self.t
    }

    /// C and its derivatives at u with piece i's polynomial.
    pub(crate) fn eval_piece(&self, i: usize, u: f64) -> CurvePoint {
        let h = self.t[i + 1] - self.t[i];
        let w = (u - self.t[i]) / h;
        let b = &self.ctrl[i];
        let d1 = [
            (b[1] - b[0]) * 3.0,
            (b[2] - b[1]) * 3.0,
            (b[3] - b[2]) * 3.0,
        ];
        let d2 = [(d1[1] - d1[0]) * 2.0, (d1[2] - d1[1]) * 2.0];
        let d3 = d2[1] - d2[0];
        CurvePoint {
            p: bernstein(b, w),
            d1: bernstein(&d1, w) / h,
            d2: bernstein(&d2, w) / (h * h),
            d3: d3 / (h * h * h),
        }
    }

    fn piece(&self, u: f64) -> usize {
        let n = self.t.len() - 1;
        self.t
            .partition_point(|&x| x <= u)
            .saturating_sub(1)
            .min(n - 1)
    }
}

impl Curve for BezierSpline {
    fn domain(&self) -> (f64, f64) {
        (0.0, *self.t.last().unwrap_or(&0.0))
    }

    fn eval(&self, u: f64) -> CurvePoint {
        self.eval_piece(self.piece(u), u)
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.t[1..self.t.len() - 1].to_vec()
    }

    fn kind(&self) -> &'static str {
        "bezier-spline"
    }
}

#[cfg(test)]
#[allow(
    clippy::needless_range_loop,
    reason = "knot loops compare pieces i-1 and i"
)]
mod tests {
    use super::*;
    use crate::path::CubicSpline;

    fn waypoints() -> Vec<Vec3> {
        vec![
            Vec3::new(0.30, 0.00, 0.10),
            Vec3::new(0.32, 0.05, 0.12),
            Vec3::new(0.25, 0.12, 0.20),
            Vec3::new(0.20, 0.10, 0.05),
            Vec3::new(0.22, -0.05, 0.08),
            Vec3::new(0.35, -0.02, 0.15),
        ]
    }

    fn ends() -> [EndCondition; 2] {
        [
            EndCondition::Natural,
            EndCondition::Clamped {
                start: Vec3::new(0.0, 1.0, 0.0),
                end: Vec3::new(0.6, 0.0, 0.8),
            },
        ]
    }

    /// Interpolation, C2 at the knots, end conditions, finite differences.
    fn check_spline(
        c: &dyn Curve,
        t: &[f64],
        left: &dyn Fn(usize, f64) -> CurvePoint,
        pts: &[Vec3],
        end: EndCondition,
    ) {
        let n = t.len() - 1;
        for (i, (ti, pi)) in t.iter().zip(pts).enumerate() {
            assert!((c.eval(*ti).p - pi).norm() < 1e-12, "waypoint {i}");
        }
        for i in 1..n {
            let (l, r) = (left(i - 1, t[i]), left(i, t[i]));
            assert!((l.p - r.p).norm() < 1e-12, "C0 at knot {i}");
            assert!(
                (l.d1 - r.d1).norm() < 1e-10 * (1.0 + l.d1.norm()),
                "C1 at knot {i}"
            );
            assert!(
                (l.d2 - r.d2).norm() < 1e-8 * (1.0 + l.d2.norm()),
                "C2 at knot {i}"
            );
        }
        let (a, b) = c.domain();
        match end {
            EndCondition::Natural => {
                assert!(c.eval(a).d2.norm() < 1e-9 && c.eval(b).d2.norm() < 1e-9);
            }
            EndCondition::Clamped { start, end } => {
                assert!(
                    (c.eval(a).d1 - start).norm() < 1e-12 && (c.eval(b).d1 - end).norm() < 1e-12
                );
            }
        }
        crate::path::testing::assert_derivatives_match_differences(c, 200, 1e-6, 1e-7, t);
        assert_eq!(c.breakpoints(), t[1..n].to_vec());
    }

    #[test]
    fn both_splines_interpolate_are_c2_and_meet_end_conditions() {
        for knots in [Knots::Uniform, Knots::Chord, Knots::Centripetal] {
            for end in ends() {
                let a = CubicSpline::new(waypoints(), knots, end).unwrap();
                let ta = a.knots().to_vec();
                let fa = |i: usize, u: f64| {
                    let [p, d1, d2, d3] = a.s.eval_piece(i, u);
                    CurvePoint { p, d1, d2, d3 }
                };
                check_spline(&a, &ta, &fa, &waypoints(), end);
                let c = BezierSpline::new(waypoints(), knots, end).unwrap();
                let tc = c.knots().to_vec();
                check_spline(&c, &tc, &|i, u| c.eval_piece(i, u), &waypoints(), end);
                // Second algorithm: (a) moments and (c) Bézier slopes give the same curve.
                assert_eq!(ta, tc);
                let (u0, u1) = a.domain();
                for k in 0..=300 {
                    let u = u0 + (u1 - u0) * f64::from(k) / 300.0;
                    let (x, y) = (a.eval(u), c.eval(u));
                    assert!((x.p - y.p).norm() < 1e-13, "{knots:?} {end:?} p at {u}");
                    assert!((x.d1 - y.d1).norm() < 1e-11, "d1 at {u}");
                    assert!((x.d2 - y.d2).norm() < 1e-9, "d2 at {u}");
                    assert!(
                        (x.d3 - y.d3).norm() < 1e-7 * (1.0 + x.d3.norm()),
                        "d3 at {u}"
                    );
                }
            }
        }
    }

    #[test]
    fn clamped_spline_reproduces_a_cubic() {
        // Points on the cubic q(u) = a + b u + c u² + d u³ at its own knots; the clamped
        // spline with q' at the ends must be q itself (cubic precision).
        let (a, b, c, d) = (
            Vec3::new(0.1, 0.2, 0.0),
            Vec3::new(1.0, 0.0, 0.5),
            Vec3::new(-0.3, 0.4, 0.1),
            Vec3::new(0.05, -0.1, 0.2),
        );
        let q = |u: f64| a + b * u + c * (u * u) + d * (u * u * u);
        let dq = |u: f64| b + c * (2.0 * u) + d * (3.0 * u * u);
        // Uniform knots are tᵢ = i T / n with T the total chord, so the samples
        // q(i/n) sit at the knots and the spline must equal S(t) = q(t / T).
        let pts: Vec<Vec3> = (0..6).map(|i| q(f64::from(i) / 5.0)).collect();
        let big_t = *knot_vector(&pts, Knots::Uniform).unwrap().last().unwrap();
        let end = EndCondition::Clamped {
            start: dq(0.0) / big_t,
            end: dq(1.0) / big_t,
        };
        for sp in [
            Box::new(CubicSpline::new(pts.clone(), Knots::Uniform, end).unwrap()) as Box<dyn Curve>,
            Box::new(BezierSpline::new(pts.clone(), Knots::Uniform, end).unwrap()),
        ] {
            let (_, u1) = sp.domain();
            for j in 0..=50 {
                let s = u1 * f64::from(j) / 50.0;
                assert!(
                    (sp.eval(s).p - q(s / u1)).norm() < 1e-13,
                    "{} at {s}",
                    sp.kind()
                );
            }
            assert!((u1 - big_t).abs() < 1e-15);
        }
    }

    #[test]
    fn natural_spline_through_evenly_spaced_collinear_points_is_the_line() {
        let pts: Vec<Vec3> = (0..5)
            .map(|i| Vec3::new(0.1, 0.2, 0.3) * f64::from(i))
            .collect();
        let s = BezierSpline::new(pts.clone(), Knots::Chord, EndCondition::Natural).unwrap();
        let (_, u1) = s.domain();
        for j in 0..=40 {
            let u = u1 * f64::from(j) / 40.0;
            let e = s.eval(u);
            assert!((e.p - pts[4] * (u / u1)).norm() < 1e-14 && e.d2.norm() < 1e-12);
        }
    }

    #[test]
    fn errors_name_the_points() {
        let mut p = waypoints();
        p[3] = p[2];
        for e in [
            CubicSpline::new(p.clone(), Knots::Chord, EndCondition::Natural).unwrap_err(),
            BezierSpline::new(p, Knots::Chord, EndCondition::Natural).unwrap_err(),
        ] {
            assert!(
                matches!(e, PathError::RepeatedPoint { i: 2, j: 3, .. }),
                "{e}"
            );
            assert!(e.to_string().contains("points[2] and points[3]"), "{e}");
        }
        let e =
            CubicSpline::new(vec![Vec3::zeros()], Knots::Chord, EndCondition::Natural).unwrap_err();
        assert!(matches!(
            e,
            PathError::TooFewPoints {
                got: 1,
                need: 2,
                ..
            }
        ));
        let end = EndCondition::Clamped {
            start: Vec3::new(f64::NAN, 0.0, 0.0),
            end: Vec3::x(),
        };
        let e = BezierSpline::new(waypoints(), Knots::Chord, end).unwrap_err();
        assert!(e.to_string().contains("start_tangent"), "{e}");
        // Two points work (natural: the line; clamped: a Hermite cubic).
        let two = vec![Vec3::zeros(), Vec3::x()];
        assert!(CubicSpline::new(two.clone(), Knots::Uniform, EndCondition::Natural).is_ok());
        assert!(BezierSpline::new(two, Knots::Uniform, ends()[1]).is_ok());
    }
}
