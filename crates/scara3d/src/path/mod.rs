//! Paths: space curves C(u) with exact derivatives, arc length and its inverse.
//!
//! Every path type implements [`Curve`]; [`Path`] adds the arc-length table (length,
//! s(u), u(s)). [`PathSpec`] is the job file's `[path]` table.

mod arclength;
mod curve;
mod error;
mod line;
mod quadrature;

pub use arclength::{ArcCursor, DEFAULT_TOLERANCE, INVERSION_TOL, Located, Path};
pub use curve::{Continuity, Curve, CurvePoint};
pub use error::PathError;
pub use line::Line;
