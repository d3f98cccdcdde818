//! Paths: space curves C(u) with exact derivatives, arc length and its inverse.
//!
//! Every path type implements [`Curve`]; [`Path`] adds the arc-length table (length,
//! s(u), u(s)). [`PathSpec`] is the job file's `[path]` table.

mod arc;
mod arclength;
mod bezier;
mod bezier_spline;
mod composite;
mod curve;
mod error;
mod helix;
mod line;
mod parametric;
mod quadrature;
mod spec;
mod spherical;
mod spherical_spline;
mod spline;

pub use arc::Arc;
pub use arclength::{
    ArcCursor, DEFAULT_TOLERANCE, INVERSION_TOL, Located, MAX_TABLE_INTERVALS, Path, TOL_RANGE,
};
pub use bezier::{Bezier, MAX_BEZIER_DEGREE};
pub use bezier_spline::BezierSpline;
pub use composite::{CURVATURE_TOL_ABS, CURVATURE_TOL_REL, Composite, Joint, MAX_GAP, TANGENT_TOL};
pub use curve::{Continuity, Curve, CurvePoint, CurvePoints4};
pub use error::PathError;
pub use helix::Helix;
pub use line::Line;
pub use parametric::{Parametric, ParametricError};
pub use spec::PathSpec;
pub use spherical::Spherical;
pub use spherical_spline::SphericalSpline;
pub use spline::{CubicSpline, EndCondition, Knots};

/// Helpers shared by the unit tests of the path types.
#[cfg(test)]
pub(crate) mod testing {
    use super::Curve;

    /// Checks C', C'', C''' of `c` against central differences (step `h`) of the
    /// derivative one order lower, at n - 1 evenly spaced interior parameters,
    /// skipping those within 2h of a parameter in `skip` (knots, where a derivative
    /// may jump). The tolerance is `tol` times (1 + |C'| + |C''| + |C'''|).
    pub(crate) fn assert_derivatives_match_differences(
        c: &dyn Curve,
        n: u32,
        h: f64,
        tol: f64,
        skip: &[f64],
    ) {
        let (a, b) = c.domain();
        for k in 1..n {
            let u = a + (b - a) * f64::from(k) / f64::from(n);
            if skip.iter().any(|&x| (x - u).abs() < 2.0 * h) {
                continue;
            }
            let (m, e, p) = (c.eval(u - h), c.eval(u), c.eval(u + h));
            let sc = 1.0 + e.d1.norm() + e.d2.norm() + e.d3.norm();
            assert!(
                ((p.p - m.p) / (2.0 * h) - e.d1).norm() < tol * sc,
                "d1 at {u}"
            );
            assert!(
                ((p.d1 - m.d1) / (2.0 * h) - e.d2).norm() < tol * sc,
                "d2 at {u}"
            );
            assert!(
                ((p.d2 - m.d2) / (2.0 * h) - e.d3).norm() < tol * sc,
                "d3 at {u}"
            );
        }
    }
}
