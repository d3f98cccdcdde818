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
    ArcCursor, DEFAULT_TOLERANCE, INVERSION_TOL, Located, MAX_TABLE_INTERVALS, Path,
};
pub use bezier::{Bezier, MAX_BEZIER_DEGREE};
pub use bezier_spline::BezierSpline;
pub use composite::{CURVATURE_TOL_ABS, CURVATURE_TOL_REL, Composite, Joint, MAX_GAP, TANGENT_TOL};
pub use curve::{Continuity, Curve, CurvePoint};
pub use error::PathError;
pub use helix::Helix;
pub use line::Line;
pub use parametric::{Parametric, ParametricError};
pub use spec::PathSpec;
pub use spherical::Spherical;
pub use spherical_spline::SphericalSpline;
pub use spline::{CubicSpline, EndCondition, Knots};
