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
pub use error::{FRAME_TOLERANCE, PathError};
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

/// `Curve::validate` of the types with public fields.
#[cfg(test)]
mod validate_tests {
    use super::*;
    use crate::math::Vec3;

    /// The field an error names (`Invalid`'s field; the kind for a zero length).
    fn field_of(e: &PathError) -> String {
        match e {
            PathError::Invalid { field, .. } => field.clone(),
            PathError::ZeroLength { field, kind, .. } => format!("{field}|{kind}"),
            other => panic!("unexpected error {other}"),
        }
    }

    /// What every constructor builds passes its own `validate`: random lines, arcs
    /// from the centre form (start up to the allowed 1e-9 R out of the plane) and
    /// through three points (down to nearly collinear ones, whose circumcentre is
    /// far and whose frame the rounding bends most), helices on random axes with
    /// any start angle.
    #[test]
    fn what_the_constructors_build_is_valid() {
        let mut next = crate::kinematics::test_util::lcg(0x5a11_da7e);
        let mut v = |k: f64| Vec3::new(k * (next() - 0.5), k * (next() - 0.5), k * (next() - 0.5));
        for i in 0..3000 {
            let (a, b, c) = (v(1.0), v(1.0), v(1.0));
            Line::new(a, b).unwrap().validate().unwrap();
            let n = b.normalize();
            let r = (c - n * c.dot(&n)) + n * (1e-9 * 0.9 * (c - n * c.dot(&n)).norm());
            let angle = 20.0 * (a.x + 1e-3);
            let arc = Arc::from_center(a, b, a + r, angle).unwrap();
            arc.validate()
                .unwrap_or_else(|e| panic!("{i}: {e} of {arc:?}"));
            // Nearly collinear: the third point off the line through the first two
            // by a relative 10^-(i % 12).
            let bend = 10f64.powi(-(i % 12));
            let mid = (a + b) * 0.5 + c.cross(&(b - a)) * bend;
            if let Ok(arc) = Arc::through(a, mid, b) {
                arc.validate()
                    .unwrap_or_else(|e| panic!("{i}: {e} of {arc:?}"));
            }
            let helix =
                Helix::new(a, 0.1 + b.x.abs(), c.y, 0.3 + 4.0 * a.z.abs(), 1e3 * c.x, b).unwrap();
            helix
                .validate()
                .unwrap_or_else(|e| panic!("{i}: {e} of {helix:?}"));
        }
    }

    /// Broken hand-built values are refused by `Path::new` (and inside a composite,
    /// naming the segment), the field named: without the check, an arc with an
    /// unnormalised e1 is a valid curve (an ellipse) and would be planned.
    #[test]
    fn hand_built_curves_with_broken_fields_are_refused_by_name() {
        let line = Line::new(Vec3::new(0.2, 0.0, 0.1), Vec3::new(0.3, 0.1, 0.1)).unwrap();
        let arc = Arc::from_center(
            Vec3::new(0.3, 0.0, 0.1),
            Vec3::z(),
            Vec3::new(0.4, 0.0, 0.1),
            1.0,
        )
        .unwrap();
        let helix = Helix::new(Vec3::new(0.3, 0.0, 0.1), 0.05, 0.02, 2.0, 0.5, Vec3::z()).unwrap();
        let nan = f64::NAN;
        let cases: Vec<(Box<dyn Curve>, &str)> = vec![
            (
                Box::new(Line {
                    from: Vec3::new(nan, 0.0, 0.0),
                    ..line
                }),
                "from",
            ),
            (
                Box::new(Line {
                    to: line.from,
                    ..line
                }),
                "|line",
            ),
            (
                Box::new(Arc {
                    e1: arc.e1 * 2.0,
                    ..arc
                }),
                "e1",
            ),
            (
                Box::new(Arc {
                    e2: (arc.e2 + arc.e1 * 0.01).normalize(),
                    ..arc
                }),
                "e2",
            ),
            (Box::new(Arc { sweep: 0.0, ..arc }), "sweep"),
            (Box::new(Arc { sweep: nan, ..arc }), "sweep"),
            (
                Box::new(Arc {
                    radius: -0.1,
                    ..arc
                }),
                "radius",
            ),
            (
                Box::new(Arc {
                    center: Vec3::new(0.0, f64::INFINITY, 0.0),
                    ..arc
                }),
                "center",
            ),
            (
                Box::new(Helix {
                    e2: -helix.e2,
                    ..helix
                }),
                "e2",
            ),
            (
                Box::new(Helix {
                    e3: helix.e3 * 1.001,
                    ..helix
                }),
                "e3",
            ),
            (
                Box::new(Helix {
                    e1: helix.e2,
                    ..helix
                }),
                "e2",
            ),
            (
                Box::new(Helix {
                    start_angle: 1e16,
                    ..helix
                }),
                "start_angle",
            ),
            (
                Box::new(Helix {
                    turns: 0.0,
                    ..helix
                }),
                "turns",
            ),
            (
                Box::new(Helix {
                    radius: nan,
                    ..helix
                }),
                "radius",
            ),
        ];
        for (curve, field) in cases {
            let shown = format!("{curve:?}");
            let e = Path::new(curve, DEFAULT_TOLERANCE).expect_err(&shown);
            assert_eq!(field_of(&e), field, "{shown}: {e}");
            assert!(e.to_string().len() > 40, "{e}");
        }
        // Inside a composite: the segment's field.
        let bad = Arc {
            e1: arc.e1 * 2.0,
            ..arc
        };
        let e = Composite::new(vec![Box::new(line), Box::new(bad)]).unwrap_err();
        assert_eq!(field_of(&e), "segments[1].e1", "{e}");
        let e = Composite::new(vec![Box::new(Line {
            to: line.from,
            ..line
        })])
        .unwrap_err();
        assert_eq!(field_of(&e), "segments[0]|line", "{e}");
        // The valid ones still build, at the edge of the tolerance too.
        let tilted = Arc {
            e1: arc.e1 * (1.0 + 0.5 * FRAME_TOLERANCE),
            ..arc
        };
        for curve in [
            Box::new(line) as Box<dyn Curve>,
            Box::new(arc),
            Box::new(helix),
            Box::new(tilted),
        ] {
            Path::new(curve, DEFAULT_TOLERANCE).unwrap();
        }
    }
}
