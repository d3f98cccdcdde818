//! The capability traits every path implements.

use super::error::PathError;
use crate::math::Vec3;

/// A point of a curve with its first three derivatives with respect to the curve
/// parameter u: C(u) in m, C'(u) in m per unit of u, C''(u) in m per unit of u²,
/// C'''(u) in m per unit of u³.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CurvePoint {
    /// C(u), m.
    pub p: Vec3,
    /// C'(u).
    pub d1: Vec3,
    /// C''(u).
    pub d2: Vec3,
    /// C'''(u).
    pub d3: Vec3,
}

/// Four curve points by component ([`Curve::eval4`]): `p[j][i]` is component j
/// (x, y, z) of C at the i-th parameter, and likewise C', C'', C''' (units as
/// [`CurvePoint`]'s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CurvePoints4 {
    /// C, m.
    pub p: [[f64; 4]; 3],
    /// C'.
    pub d1: [[f64; 4]; 3],
    /// C''.
    pub d2: [[f64; 4]; 3],
    /// C'''.
    pub d3: [[f64; 4]; 3],
}

impl CurvePoints4 {
    /// The four points of `points`, by component.
    #[must_use]
    pub fn from_points(points: &[CurvePoint; 4]) -> CurvePoints4 {
        let by = |v: [&Vec3; 4]| {
            [
                [v[0].x, v[1].x, v[2].x, v[3].x],
                [v[0].y, v[1].y, v[2].y, v[3].y],
                [v[0].z, v[1].z, v[2].z, v[3].z],
            ]
        };
        let [a, b, c, d] = points;
        CurvePoints4 {
            p: by([&a.p, &b.p, &c.p, &d.p]),
            d1: by([&a.d1, &b.d1, &c.d1, &d.d1]),
            d2: by([&a.d2, &b.d2, &c.d2, &d.d2]),
            d3: by([&a.d3, &b.d3, &c.d3, &d.d3]),
        }
    }

    /// The i-th point (i < 4).
    #[must_use]
    pub fn point(&self, i: usize) -> CurvePoint {
        let at = |v: &[[f64; 4]; 3]| Vec3::new(v[0][i], v[1][i], v[2][i]);
        CurvePoint {
            p: at(&self.p),
            d1: at(&self.d1),
            d2: at(&self.d2),
            d3: at(&self.d3),
        }
    }
}

/// Smoothness of a curve over its whole domain (the lowest class at any joint).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Continuity {
    /// Continuous position only (a corner at some joint).
    C0,
    /// Continuous tangent (first derivative) but a jump in the second.
    C1,
    /// Continuous second derivative (or smoother).
    C2,
}

impl Continuity {
    /// Lower-case name, e.g. `"C2"`.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Continuity::C0 => "C0",
            Continuity::C1 => "C1",
            Continuity::C2 => "C2",
        }
    }
}

/// A parametric space curve C(u), u ∈ [u0, u1], with exact derivatives.
///
/// Implementations give C and its first three derivatives analytically (or by
/// automatic differentiation), never by finite differences. Evaluation must not
/// allocate. Outside the domain an implementation may extrapolate or clamp; callers
/// stay inside it.
pub trait Curve: Send + Sync + std::fmt::Debug {
    /// The parameter domain `(u0, u1)`, u0 < u1.
    fn domain(&self) -> (f64, f64);

    /// Checks the curve's own invariants, which its constructors establish: for a
    /// value built or changed by hand through public fields ([`super::Line`],
    /// [`super::Arc`], [`super::Helix`]). [`super::Path::new`] and
    /// [`super::Composite::new`] call it first. The default accepts (a curve whose
    /// fields are private is valid once built).
    ///
    /// # Errors
    /// The first broken invariant, naming the field, its value and what would be
    /// valid.
    fn validate(&self) -> Result<(), PathError> {
        Ok(())
    }

    /// C(u) and its first three derivatives. May contain non-finite numbers where the
    /// curve itself is undefined (a user formula such as `sqrt(t - 1)`); callers
    /// check with [`CurvePoint::is_finite`].
    fn eval(&self, u: f64) -> CurvePoint;

    /// [`Curve::eval`] at four parameters, by component: the same numbers, to the
    /// bit. The default calls `eval` four times; a curve may compute the four
    /// together (the cubic spline does, in SIMD lanes). The planner's sampling
    /// evaluates four runs of samples at a time with it.
    fn eval4(&self, u: [f64; 4]) -> CurvePoints4 {
        CurvePoints4::from_points(&u.map(|u| self.eval(u)))
    }

    /// C(u) only. The default evaluates everything; override when cheaper.
    fn position(&self, u: f64) -> Vec3 {
        self.eval(u).p
    }

    /// C'(u) only (the speed |C'| drives arc length). Override when cheaper.
    fn tangent(&self, u: f64) -> Vec3 {
        self.eval(u).d1
    }

    /// The speed |C'(u)| (m per unit of u) when it is the same at every u of the
    /// domain, as on a line, an arc or a helix: the arc length is then exactly
    /// s = |C'|·(u − u0), and [`super::Path::locate`] inverts it in closed form
    /// instead of by the table. `None` (the default) for every other curve. The
    /// claim is checked when the path is built (|C'| at nine points of every table
    /// interval and each interval's mean speed must agree with it to 10⁻¹²); an
    /// interval that fails the check is inverted by the table.
    fn constant_speed(&self) -> Option<f64> {
        None
    }

    /// The speed |C'| (m per unit of u) when it is the same at every u of [a, b]
    /// (inside the domain, between two consecutive breakpoints at most): as
    /// [`Curve::constant_speed`] by default; a composite path answers for its
    /// segment's lines and arcs. Checked like it when the path is built.
    fn constant_speed_between(&self, a: f64, b: f64) -> Option<f64> {
        let _ = (a, b);
        self.constant_speed()
    }

    /// The smoothness class over the whole domain.
    fn continuity(&self) -> Continuity {
        Continuity::C2
    }

    /// Interior parameters (strictly inside the domain, increasing) where the curve
    /// changes piece: a derivative of some order may jump there, so quadrature splits
    /// at these points. Empty for a curve that is analytic on its whole domain.
    /// Called once at set-up, never on a hot path.
    fn breakpoints(&self) -> Vec<f64> {
        Vec::new()
    }

    /// The job-file name of the path type, e.g. `"helix"`.
    fn kind(&self) -> &'static str;

    /// The name of the curve parameter in the job file and in messages: `"t"` for
    /// the formula paths (parametric, spherical), `"u"` otherwise.
    fn parameter_name(&self) -> &'static str {
        "u"
    }

    /// When `eval(u)` is not finite, a short explanation in words of why (e.g.
    /// "sqrt of a negative number (-0.25) in x = \"sqrt(t - 1)\""), for error messages.
    /// Slow path only.
    fn diagnose(&self, _u: f64) -> Option<String> {
        None
    }

    /// For a composite path: the segment that holds parameter `u`, innermost first
    /// when composites nest, as its field relative to this curve (`"segments[2]"`,
    /// `"segments[2].segments[0]"`), the segment's curve and `u` in its own
    /// parameter; so that errors found on the whole composite (not finite, no
    /// convergence) name the segment. `None` (the default) for a single path.
    fn segment_at(&self, u: f64) -> Option<(String, &dyn Curve, f64)> {
        let _ = u;
        None
    }

    /// The cost of one `eval` relative to the closed-form paths' (1, the default):
    /// for the formula paths, their compiled instructions per 16. The arc-length
    /// table's budget of intervals is [`super::MAX_TABLE_INTERVALS`] divided by it
    /// (at least 1024, and 128 per piece between breakpoints), so that a refusal or
    /// a table of long formulas takes seconds, not minutes (found by review: 100
    /// terms of `t^t` took 42 s to be refused). A composite's is its costliest
    /// segment's.
    fn evaluation_cost(&self) -> usize {
        1
    }
}

impl CurvePoint {
    /// True when C and all three derivatives are finite.
    #[must_use]
    #[inline]
    pub fn is_finite(&self) -> bool {
        // x·0 is ±0 for finite x and NaN otherwise: one comparison, no branches.
        let z = |v: &crate::math::Vec3| v.x * 0.0 + v.y * 0.0 + v.z * 0.0;
        z(&self.p) + z(&self.d1) + z(&self.d2) + z(&self.d3) == 0.0
    }
}
