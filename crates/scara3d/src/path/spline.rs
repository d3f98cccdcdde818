//! C2 cubic interpolating spline through waypoints (paper 5.4 (a)), and the knot and
//! end-condition options shared by the three splines.

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is deliberate: it also rejects NaN"
)]

use super::curve::{Curve, CurvePoint, CurvePoints4};
use super::error::{PathError, check_point, fmt_point};
use crate::kinematics::lanes::{Lanes, LanesOp, Real, V, load3, run_in_best_lanes, store3};
use crate::math::Vec3;

/// How the spline parameter is spaced between consecutive waypoints. Whatever the
/// choice, the knots are scaled so the parameter runs from 0 to the total chord
/// length Σ|Pᵢ₊₁ − Pᵢ| (m): a tangent of length 1 then means "about arc-length speed"
/// for every knot type.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Knots {
    /// Equal parameter steps.
    Uniform,
    /// Steps proportional to the chord |Pᵢ₊₁ − Pᵢ| (the default).
    #[default]
    Chord,
    /// Steps proportional to sqrt(|Pᵢ₊₁ − Pᵢ|) (Catmull–Rom's "centripetal").
    Centripetal,
}

impl Knots {
    /// The job-file name: `"uniform"`, `"chord"`, `"centripetal"`.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Knots::Uniform => "uniform",
            Knots::Chord => "chord",
            Knots::Centripetal => "centripetal",
        }
    }
}

/// The end conditions of an interpolating spline.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum EndCondition {
    /// C''(u) = 0 at both ends (the default).
    #[default]
    Natural,
    /// Given end tangents dC/du at the first and last waypoint, with u the spline
    /// parameter (which runs over the total chord length, see [`Knots`]); the tangent
    /// is dimensionless (m per m of parameter) and a unit vector gives roughly
    /// arc-length speed at that end.
    Clamped {
        /// dC/du at the first waypoint.
        start: Vec3,
        /// dC/du at the last waypoint.
        end: Vec3,
    },
}

/// Checks the waypoints (≥ 2, finite, no two consecutive equal) and returns the knot
/// vector t₀ = 0 < t₁ < … < tₙ = Σ|Pᵢ₊₁ − Pᵢ| (m).
///
/// # Errors
/// [`PathError::TooFewPoints`], a non-finite point, [`PathError::RepeatedPoint`]
/// when two consecutive points are closer than 1e-12 m, or [`PathError::Invalid`]
/// when their polyline's length overflows.
pub(crate) fn knot_vector(points: &[Vec3], knots: Knots) -> Result<Vec<f64>, PathError> {
    if points.len() < 2 {
        return Err(PathError::TooFewPoints {
            field: "points".into(),
            got: points.len(),
            need: 2,
        });
    }
    for (i, p) in points.iter().enumerate() {
        check_point(&format!("points[{i}]"), p)?;
    }
    let mut chords = Vec::with_capacity(points.len() - 1);
    for (i, w) in points.windows(2).enumerate() {
        let d = (w[1] - w[0]).norm();
        if !(d > 1e-12) {
            return Err(PathError::RepeatedPoint {
                field: "points".into(),
                i,
                j: i + 1,
                point: fmt_point(&w[0]),
            });
        }
        chords.push(d);
    }
    let total: f64 = chords.iter().sum();
    if !total.is_finite() {
        // Found by review: waypoints 1e300 m apart came out as "domain = [0, inf]".
        return Err(PathError::invalid(
            "points",
            "waypoints too far apart (their distances overflow)",
            "keep the coordinates below about 1e150 m",
        ));
    }
    let steps: Vec<f64> = chords
        .iter()
        .map(|&d| match knots {
            Knots::Uniform => 1.0,
            Knots::Chord => d,
            Knots::Centripetal => d.sqrt(),
        })
        .collect();
    let scale = total / steps.iter().sum::<f64>();
    let mut t = Vec::with_capacity(points.len());
    t.push(0.0);
    let mut acc = 0.0;
    for s in &steps {
        acc += s * scale;
        t.push(acc);
    }
    // The last knot is exactly the total chord length.
    if let Some(last) = t.last_mut() {
        *last = total;
    }
    Ok(t)
}

/// Checks a clamped end tangent is finite.
pub(crate) fn check_end(end: &EndCondition) -> Result<(), PathError> {
    if let EndCondition::Clamped { start, end } = end {
        check_point("start_tangent", start)?;
        check_point("end_tangent", end)?;
    }
    Ok(())
}

/// Solves a tridiagonal system by the Thomas algorithm (no pivoting; the systems
/// here are diagonally dominant). `sub[i]` multiplies x[i−1] in row i (sub[0] unused),
/// `diag[i]` x[i], `sup[i]` x[i+1] (last unused); `rhs` is overwritten with x.
pub(crate) fn thomas(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &mut [Vec3]) {
    let n = rhs.len();
    let mut c = vec![0.0; n];
    c[0] = sup[0] / diag[0];
    rhs[0] /= diag[0];
    for i in 1..n {
        let w = diag[i] - sub[i] * c[i - 1];
        c[i] = if i + 1 < n { sup[i] / w } else { 0.0 };
        let prev = rhs[i - 1];
        rhs[i] = (rhs[i] - prev * sub[i]) / w;
    }
    for i in (0..n - 1).rev() {
        let next = rhs[i + 1];
        rhs[i] -= next * c[i];
    }
}

/// A C2 cubic spline of 3-vectors in the second-derivative ("moment") form: on
/// [tᵢ, tᵢ₊₁] with h = tᵢ₊₁ − tᵢ, a = tᵢ₊₁ − t, b = t − tᵢ,
/// S = Mᵢ a³/6h + Mᵢ₊₁ b³/6h + (yᵢ/h − Mᵢ h/6) a + (yᵢ₊₁/h − Mᵢ₊₁ h/6) b,
/// with the moments M = S'' at the knots from the tridiagonal system
/// hᵢ₋₁ Mᵢ₋₁ + 2(hᵢ₋₁ + hᵢ) Mᵢ + hᵢ Mᵢ₊₁ = 6((yᵢ₊₁ − yᵢ)/hᵢ − (yᵢ − yᵢ₋₁)/hᵢ₋₁).
/// Used for Cartesian points and for spherical coordinates (ρ, φ, θ).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct MomentSpline {
    pub(crate) t: Vec<f64>,
    pub(crate) y: Vec<Vec3>,
    pub(crate) m: Vec<Vec3>,
    /// Piece i in the power basis of b = u − tᵢ: S = c₀ + c₁ b + c₂ b² + c₃ b³ with
    /// c₀ = yᵢ, c₁ = (yᵢ₊₁ − yᵢ)/h − h (2Mᵢ + Mᵢ₊₁)/6, c₂ = Mᵢ/2, c₃ = (Mᵢ₊₁ − Mᵢ)/6h
    /// (the moment form expanded once, so an evaluation needs no division).
    coef: Vec<[Vec3; 4]>,
}

impl MomentSpline {
    /// The spline through (tᵢ, yᵢ); `slopes` = Some((y'(t₀), y'(tₙ))) clamps the ends,
    /// None gives natural ends (S'' = 0). Needs ≥ 2 strictly increasing knots.
    pub(crate) fn new(t: Vec<f64>, y: Vec<Vec3>, slopes: Option<(Vec3, Vec3)>) -> MomentSpline {
        let n = t.len() - 1;
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let mut sub = vec![0.0; n + 1];
        let mut diag = vec![0.0; n + 1];
        let mut sup = vec![0.0; n + 1];
        let mut rhs = vec![Vec3::zeros(); n + 1];
        for i in 1..n {
            sub[i] = h[i - 1];
            diag[i] = 2.0 * (h[i - 1] + h[i]);
            sup[i] = h[i];
            rhs[i] = ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]) * 6.0;
        }
        match slopes {
            None => {
                diag[0] = 1.0;
                diag[n] = 1.0;
            }
            Some((s0, s1)) => {
                diag[0] = 2.0 * h[0];
                sup[0] = h[0];
                rhs[0] = ((y[1] - y[0]) / h[0] - s0) * 6.0;
                sub[n] = h[n - 1];
                diag[n] = 2.0 * h[n - 1];
                rhs[n] = (s1 - (y[n] - y[n - 1]) / h[n - 1]) * 6.0;
            }
        }
        thomas(&sub, &diag, &sup, &mut rhs);
        let m = rhs;
        let coef = (0..n)
            .map(|i| {
                let h = h[i];
                [
                    y[i],
                    (y[i + 1] - y[i]) / h - (m[i] * 2.0 + m[i + 1]) * (h / 6.0),
                    m[i] * 0.5,
                    (m[i + 1] - m[i]) / (6.0 * h),
                ]
            })
            .collect();
        MomentSpline { t, y, m, coef }
    }

    /// The piece index i with tᵢ ≤ u < tᵢ₊₁ (clamped to the first/last piece).
    #[inline]
    pub(crate) fn piece(&self, u: f64) -> usize {
        let n = self.t.len() - 1;
        // The number of knots ≤ u (the knots increase): counted without branches
        // over a few knots, by binary search over many.
        let at_or_below = if self.t.len() <= 16 {
            self.t.iter().map(|&x| usize::from(x <= u)).sum()
        } else {
            self.t.partition_point(|&x| x <= u)
        };
        at_or_below.saturating_sub(1).min(n - 1)
    }

    /// S, S', S'', S''' at u using piece i's polynomial (also outside the piece: the
    /// one-sided limits at its ends).
    #[inline(always)]
    pub(crate) fn eval_piece(&self, i: usize, u: f64) -> [Vec3; 4] {
        let v = |c: &Vec3| [c.x, c.y, c.z];
        let [c0, c1, c2, c3] = &self.coef[i];
        let [p, d1, d2, d3] = piece_values(u - self.t[i], [v(c0), v(c1), v(c2), v(c3)]);
        [
            Vec3::from(p),
            Vec3::from(d1),
            Vec3::from(d2),
            Vec3::from(d3),
        ]
    }

    /// S, S', S'', S''' at u.
    #[inline]
    pub(crate) fn eval(&self, u: f64) -> [Vec3; 4] {
        self.eval_piece(self.piece(u), u)
    }

    /// S at u (the joint-angle reference table needs the point only): the first
    /// entry of [`Self::eval`], by the same operations.
    #[inline]
    pub(crate) fn position(&self, u: f64) -> Vec3 {
        let i = self.piece(u);
        let b = u - self.t[i];
        let [c0, c1, c2, c3] = self.coef[i];
        c0 + (c1 + (c2 + c3 * b) * b) * b
    }

    /// S' at u (for the arc-length quadrature, which needs the speed only).
    #[inline]
    pub(crate) fn tangent(&self, u: f64) -> Vec3 {
        let i = self.piece(u);
        let b = u - self.t[i];
        let [_, c1, c2, c3] = self.coef[i];
        c1 + (c2 * 2.0 + c3 * (3.0 * b)) * b
    }

    /// The interior knots.
    pub(crate) fn interior_knots(&self) -> Vec<f64> {
        self.t[1..self.t.len() - 1].to_vec()
    }
}

/// S, S', S'', S''' of a piece with coefficients `c` (S = c₀ + c₁ b + c₂ b² + c₃ b³)
/// at b = u − tᵢ, in any [`Real`] (lane by lane, the `f64` instance's operations).
#[inline(always)]
fn piece_values<T: Real>(b: T, c: [V<T>; 4]) -> [V<T>; 4] {
    // (A named function per component, not a closure: inside `V3::vectorize` LLVM
    // left the closure out of line, its lane operations as calls.)
    let [x, y, z] = [
        piece_component(b, [c[0][0], c[1][0], c[2][0], c[3][0]]),
        piece_component(b, [c[0][1], c[1][1], c[2][1], c[3][1]]),
        piece_component(b, [c[0][2], c[1][2], c[2][2], c[3][2]]),
    ];
    [
        [x[0], y[0], z[0]],
        [x[1], y[1], z[1]],
        [x[2], y[2], z[2]],
        [x[3], y[3], z[3]],
    ]
}

/// One component of [`piece_values`]: the coefficients `[c0, c1, c2, c3]`.
#[inline(always)]
fn piece_component<T: Real>(b: T, [c0, c1, c2, c3]: [T; 4]) -> [T; 4] {
    let (two, six) = (b.lit(2.0), b.lit(6.0));
    [
        c0 + (c1 + (c2 + c3 * b) * b) * b,
        c1 + (c2 * two + c3 * (b.lit(3.0) * b)) * b,
        c2 * two + c3 * (six * b),
        c3 * six,
    ]
}

/// [`CubicSpline`]'s [`Curve::eval4`], for [`run_in_best_lanes`].
struct Four<'a> {
    spline: &'a MomentSpline,
    u: [f64; 4],
}

impl LanesOp for Four<'_> {
    type Output = CurvePoints4;
    #[inline(always)]
    fn run<K: Lanes>(self, kind: K) -> CurvePoints4 {
        let (sp, u) = (self.spline, self.u);
        let i = [
            sp.piece(u[0]),
            sp.piece(u[1]),
            sp.piece(u[2]),
            sp.piece(u[3]),
        ];
        let b = kind.load(u) - kind.load([sp.t[i[0]], sp.t[i[1]], sp.t[i[2]], sp.t[i[3]]]);
        let (c0, c1, c2, c3) = (
            &sp.coef[i[0]],
            &sp.coef[i[1]],
            &sp.coef[i[2]],
            &sp.coef[i[3]],
        );
        let c = [
            load3(kind, [&c0[0], &c1[0], &c2[0], &c3[0]]),
            load3(kind, [&c0[1], &c1[1], &c2[1], &c3[1]]),
            load3(kind, [&c0[2], &c1[2], &c2[2], &c3[2]]),
            load3(kind, [&c0[3], &c1[3], &c2[3], &c3[3]]),
        ];
        let v = piece_values(b, c);
        CurvePoints4 {
            p: store3::<K>(&v[0]),
            d1: store3::<K>(&v[1]),
            d2: store3::<K>(&v[2]),
            d3: store3::<K>(&v[3]),
        }
    }
}

/// The C2 cubic vector spline through waypoints P₀…Pₙ (paper 5.4 (a)): C(tᵢ) = Pᵢ on
/// the knots of [`Knots`] (domain [0, Σ|Pᵢ₊₁ − Pᵢ|]), solved in the moment form by
/// the Thomas algorithm. Continuity C2; breakpoints at the interior knots, where C'''
/// jumps.
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSpline {
    pub(crate) s: MomentSpline,
}

impl CubicSpline {
    /// The spline through `points` (m) with the given knot spacing and end conditions.
    ///
    /// # Errors
    /// Fewer than 2 points, a non-finite point or tangent, or repeated consecutive
    /// points (naming both indices).
    pub fn new(
        points: Vec<Vec3>,
        knots: Knots,
        end: EndCondition,
    ) -> Result<CubicSpline, PathError> {
        let t = knot_vector(&points, knots)?;
        check_end(&end)?;
        let slopes = match end {
            EndCondition::Natural => None,
            EndCondition::Clamped { start, end } => Some((start, end)),
        };
        Ok(CubicSpline {
            s: MomentSpline::new(t, points, slopes),
        })
    }

    /// The knots t₀…tₙ (parameter of each waypoint), m.
    #[must_use]
    pub fn knots(&self) -> &[f64] {
        &self.s.t
    }
}

impl Curve for CubicSpline {
    fn domain(&self) -> (f64, f64) {
        (0.0, *self.s.t.last().unwrap_or(&0.0))
    }

    fn eval(&self, u: f64) -> CurvePoint {
        let [p, d1, d2, d3] = self.s.eval(u);
        CurvePoint { p, d1, d2, d3 }
    }

    /// The four pieces' polynomials in SIMD lanes.
    fn eval4(&self, u: [f64; 4]) -> CurvePoints4 {
        run_in_best_lanes(Four { spline: &self.s, u })
    }

    fn position(&self, u: f64) -> Vec3 {
        self.s.position(u)
    }

    fn tangent(&self, u: f64) -> Vec3 {
        self.s.tangent(u)
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.s.interior_knots()
    }

    fn kind(&self) -> &'static str {
        "spline"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::lanes::Portable;

    /// Every number of four points, as bits.
    fn bits(c: &CurvePoints4) -> Vec<u64> {
        [c.p, c.d1, c.d2, c.d3]
            .iter()
            .flatten()
            .flatten()
            .map(|x| x.to_bits())
            .collect()
    }

    /// The spline's [`Curve::eval4`] (AVX2 lanes where the CPU has them, and the
    /// portable lanes) gives [`Curve::eval`]'s numbers at each parameter, to the bit:
    /// on natural, clamped and two-point splines, at parameters inside the pieces,
    /// on the knots, at both ends and beyond them (the end pieces' extrapolation),
    /// four different pieces in one call included. And the default `eval4` of a
    /// curve that does not override it is four `eval`s.
    #[test]
    fn four_parameters_at_once_give_the_bits_of_one_at_a_time() {
        let p = |x: f64, y: f64, z: f64| Vec3::new(x, y, z);
        let five = vec![
            p(0.30, 0.10, 0.05),
            p(0.20, 0.30, 0.15),
            p(0.00, 0.40, 0.10),
            p(-0.20, 0.30, 0.20),
            p(-0.30, 0.10, 0.10),
        ];
        let clamped = EndCondition::Clamped {
            start: p(0.0, 1.0, 0.0),
            end: p(-1.0, 0.0, 0.5),
        };
        let splines = [
            CubicSpline::new(five.clone(), Knots::Chord, EndCondition::Natural).unwrap(),
            CubicSpline::new(five, Knots::Centripetal, clamped).unwrap(),
            CubicSpline::new(
                vec![p(0.1, 0.2, 0.3), p(0.2, 0.1, 0.0)],
                Knots::Uniform,
                clamped,
            )
            .unwrap(),
        ];
        let mut next = crate::kinematics::test_util::lcg(0x9e37_79b9_7f4a_7c15);
        let mut compared = 0;
        for spline in &splines {
            let (u0, u1) = spline.domain();
            let mut special = spline.s.t.clone();
            special.extend([u0 - 0.3, u1 + 0.2, -0.0, f64::MIN_POSITIVE]);
            for round in 0..2000 {
                let u: [f64; 4] = std::array::from_fn(|i| {
                    if round % 5 == 0 {
                        special[(round + 3 * i) % special.len()]
                    } else {
                        u0 - 0.1 + (u1 - u0 + 0.2) * next()
                    }
                });
                let want = CurvePoints4::from_points(&u.map(|u| spline.eval(u)));
                let got = spline.eval4(u);
                let portable = Four {
                    spline: &spline.s,
                    u,
                }
                .run(Portable);
                assert_eq!(bits(&got), bits(&want), "{u:?}");
                assert_eq!(bits(&portable), bits(&want), "{u:?}");
                for (i, &ui) in u.iter().enumerate() {
                    assert_eq!(got.point(i), spline.eval(ui));
                }
                compared += 4;
            }
        }
        assert!(compared >= 24_000, "{compared}");
        let bezier = crate::path::Bezier::new(
            vec![p(0.2, 0.2, 0.05), p(0.25, 0.35, 0.1), p(0.1, 0.45, 0.15)],
            1.0,
        )
        .unwrap();
        let u = [0.0, 0.3, 0.71, 1.0];
        let want = CurvePoints4::from_points(&u.map(|u| bezier.eval(u)));
        assert_eq!(bits(&bezier.eval4(u)), bits(&want));
    }
}
