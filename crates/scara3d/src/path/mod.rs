//! Paths: space curves C(u) with exact derivatives, arc length and its inverse.

mod curve;

pub use curve::{Continuity, Curve, CurvePoint};
