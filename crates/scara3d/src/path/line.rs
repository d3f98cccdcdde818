//! Straight line segment.

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is deliberate: it also rejects NaN"
)]

use super::curve::{Curve, CurvePoint};
use super::error::{PathError, check_point};
use crate::math::Vec3;

/// The segment C(u) = a + u (b − a), u ∈ [0, 1]: C' = b − a (m per unit u),
/// C'' = C''' = 0. Length |b − a|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Start point a, m.
    pub from: Vec3,
    /// End point b, m.
    pub to: Vec3,
}

impl Line {
    /// A segment from `from` to `to` (m).
    ///
    /// # Errors
    /// A non-finite coordinate (`from`, `to`), or `from == to` ([`PathError::ZeroLength`]).
    pub fn new(from: Vec3, to: Vec3) -> Result<Line, PathError> {
        let line = Line { from, to };
        line.validate()?;
        Ok(line)
    }
}

impl Curve for Line {
    fn domain(&self) -> (f64, f64) {
        (0.0, 1.0)
    }

    /// What [`Line::new`] checks: finite end points (`from`, `to`, m) at least
    /// 1e-12 m apart ([`PathError::ZeroLength`]).
    fn validate(&self) -> Result<(), PathError> {
        check_point("from", &self.from)?;
        check_point("to", &self.to)?;
        let length = (self.to - self.from).norm();
        if !(length >= 1e-12) {
            return Err(PathError::ZeroLength {
                field: String::new(),
                kind: "line".into(),
                length,
            });
        }
        Ok(())
    }

    fn eval(&self, u: f64) -> CurvePoint {
        let d = self.to - self.from;
        CurvePoint {
            p: self.from + d * u,
            d1: d,
            d2: Vec3::zeros(),
            d3: Vec3::zeros(),
        }
    }

    fn position(&self, u: f64) -> Vec3 {
        self.from + (self.to - self.from) * u
    }

    fn tangent(&self, _u: f64) -> Vec3 {
        self.to - self.from
    }

    fn constant_speed(&self) -> Option<f64> {
        Some((self.to - self.from).norm())
    }

    fn kind(&self) -> &'static str {
        "line"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_against_central_differences_and_errors() {
        let l = Line::new(Vec3::new(0.1, 0.2, 0.3), Vec3::new(-0.2, 0.4, 0.0)).unwrap();
        let h = 1e-6;
        for k in 1..10 {
            let u = f64::from(k) / 10.0;
            let (m, e, p) = (l.eval(u - h), l.eval(u), l.eval(u + h));
            assert!(((p.p - m.p) / (2.0 * h) - e.d1).norm() < 1e-9);
            assert!(((p.d1 - m.d1) / (2.0 * h) - e.d2).norm() < 1e-9);
            assert_eq!(e.d3, Vec3::zeros());
            assert_eq!(l.position(u), e.p);
            assert_eq!(l.tangent(u), e.d1);
        }
        assert!((l.eval(1.0).p - l.to).norm() < 1e-16);
        assert!(matches!(
            Line::new(Vec3::x(), Vec3::x()),
            Err(PathError::ZeroLength { .. })
        ));
        let e = Line::new(Vec3::new(f64::NAN, 0.0, 0.0), Vec3::x()).unwrap_err();
        assert!(e.to_string().starts_with("from = [NaN"), "{e}");
    }
}
