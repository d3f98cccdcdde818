//! Circular helix.

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is deliberate: it also rejects NaN"
)]

use super::curve::{Curve, CurvePoint};
use super::error::{
    PathError, check_finite, check_perpendicular, check_point, check_positive, check_unit,
    fmt_point,
};

/// What the radius must be.
const RADIUS_RULE: &str = "the helix radius must be > 0 (m)";
/// What the number of turns must be.
const TURNS_RULE: &str = "the number of turns must be > 0 (fractions allowed)";
use crate::math::{Num, Vec3, sin_cos, unit};
use std::f64::consts::TAU;

/// A circular helix about an axis:
/// C(u) = c + R (cos(β + u) e1 + sin(β + u) e2) + (p / 2π) u e3, u ∈ [0, 2π N],
/// where u is the turned angle (rad), c the point of the axis at the start height, R
/// the radius, p the pitch (m per turn, either sign: negative descends along e3), N
/// the number of turns (> 0, fractional allowed), β the start angle (rad) and
/// (e1, e2, e3) a right-handed frame with e3 the unit axis. The rotation is
/// right-handed about e3. Length N · sqrt((2πR)² + p²).
///
/// The angle origin e1: for the default axis +z, e1 = +x and e2 = +y (β = 0 starts on
/// +x, β = π/2 on +y). For another axis, e1 is +x projected onto the plane ⊥ e3
/// (+y projected instead when |x̂ × e3| < 0.1, an axis close to ±x), and
/// e2 = e3 × e1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Helix {
    /// Point c of the axis at the start height, m.
    pub center: Vec3,
    /// Radius R > 0, m.
    pub radius: f64,
    /// Pitch p: rise along the axis per turn, m.
    pub pitch: f64,
    /// Number of turns N > 0.
    pub turns: f64,
    /// Start angle β, rad, measured from e1 toward e2.
    pub start_angle: f64,
    /// Angle origin e1 (unit, ⊥ e3).
    pub e1: Vec3,
    /// e2 = e3 × e1.
    pub e2: Vec3,
    /// Unit axis e3.
    pub e3: Vec3,
}

impl Helix {
    /// A helix; see the type's documentation for the meaning of each argument (m, rad).
    ///
    /// # Errors
    /// Non-finite input, `radius` ≤ 0, `turns` ≤ 0, or a zero `axis`.
    pub fn new(
        center: Vec3,
        radius: f64,
        pitch: f64,
        turns: f64,
        start_angle: f64,
        axis: Vec3,
    ) -> Result<Helix, PathError> {
        check_point("center", &center)?;
        check_point("axis", &axis)?;
        check_finite("radius", radius, "m")?;
        check_finite("pitch", pitch, "m per turn")?;
        check_finite("turns", turns, "turns")?;
        check_finite("start_angle", start_angle, "rad")?;
        check_positive("radius", radius, RADIUS_RULE)?;
        check_positive("turns", turns, TURNS_RULE)?;
        let Some(e3) = unit(&axis) else {
            return Err(PathError::invalid(
                "axis",
                fmt_point(&axis),
                "the helix axis must be a non-zero vector",
            ));
        };
        let pick = if Vec3::x().cross(&e3).norm() >= 0.1 {
            Vec3::x()
        } else {
            Vec3::y()
        };
        let e1 = (pick - e3 * pick.dot(&e3)).normalize();
        let e2 = e3.cross(&e1);
        Ok(Helix {
            center,
            radius,
            pitch,
            turns,
            // Reduced to [0, 2π): sin/cos of a huge angle (1e16 rad) have lost every
            // digit of the small increments u, so the helix would jump.
            start_angle: start_angle.rem_euclid(TAU),
            e1,
            e2,
            e3,
        })
    }
}

impl Curve for Helix {
    fn domain(&self) -> (f64, f64) {
        (0.0, TAU * self.turns)
    }

    /// What [`Helix::new`] establishes: a finite `center` (m), a finite `radius` > 0
    /// (m), a finite `pitch` (m per turn), a finite `turns` > 0, a `start_angle`
    /// within one turn (|β| ≤ 2π rad; `Helix::new` reduces any angle to [0, 2π),
    /// since the sines of a huge angle lose the small steps of u), and `e1`, `e2`,
    /// `e3` finite unit vectors, perpendicular to each other (within
    /// [`super::FRAME_TOLERANCE`]), right-handed (e2 = e3 × e1).
    fn validate(&self) -> Result<(), PathError> {
        check_point("center", &self.center)?;
        check_finite("radius", self.radius, "m")?;
        check_finite("pitch", self.pitch, "m per turn")?;
        check_finite("turns", self.turns, "turns")?;
        check_finite("start_angle", self.start_angle, "rad")?;
        check_positive("radius", self.radius, RADIUS_RULE)?;
        check_positive("turns", self.turns, TURNS_RULE)?;
        if !(self.start_angle.abs() <= TAU) {
            return Err(PathError::invalid(
                "start_angle",
                Num(self.start_angle).to_string(),
                "the start angle must lie within one turn, |start_angle| <= 2π rad \
                 (Helix::new reduces any angle to [0, 2π))",
            ));
        }
        let builders = "Helix::new builds";
        for (field, v) in [("e1", &self.e1), ("e2", &self.e2), ("e3", &self.e3)] {
            check_unit(field, v, ("helix", builders))?;
        }
        check_perpendicular(("e1", &self.e1), ("e2", &self.e2), builders)?;
        check_perpendicular(("e3", &self.e3), ("e1", &self.e1), builders)?;
        check_perpendicular(("e3", &self.e3), ("e2", &self.e2), builders)?;
        if !(self.e3.cross(&self.e1).dot(&self.e2) > 0.0) {
            return Err(PathError::invalid(
                "e2",
                fmt_point(&self.e2),
                format!(
                    "the frame must be right-handed: e2 = e3 × e1 = {} (this e2 is its \
                     opposite); Helix::new builds the frame",
                    fmt_point(&self.e3.cross(&self.e1))
                ),
            ));
        }
        Ok(())
    }

    fn eval(&self, u: f64) -> CurvePoint {
        let (s, c) = sin_cos(self.start_angle + u);
        let r = self.radius;
        let rise = self.pitch / TAU;
        let radial = self.e1 * c + self.e2 * s;
        let along = self.e2 * c - self.e1 * s;
        CurvePoint {
            p: self.center + radial * r + self.e3 * (rise * u),
            d1: along * r + self.e3 * rise,
            d2: -radial * r,
            d3: -along * r,
        }
    }

    fn tangent(&self, u: f64) -> Vec3 {
        let (s, c) = sin_cos(self.start_angle + u);
        (self.e2 * c - self.e1 * s) * self.radius + self.e3 * (self.pitch / TAU)
    }

    fn constant_speed(&self) -> Option<f64> {
        // |C'| = |r (e2 cos − e1 sin) + (pitch/2π) e3| = √(r² + (pitch/2π)²) (e1, e2,
        // e3 orthonormal).
        Some(self.radius.hypot(self.pitch / TAU))
    }

    fn kind(&self) -> &'static str {
        "helix"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Path;

    #[test]
    fn geometry_default_axis() {
        let c = Vec3::new(0.3, 0.0, 0.1);
        let h = Helix::new(c, 0.05, 0.02, 2.5, 0.0, Vec3::z()).unwrap();
        let e = h.eval(0.0);
        assert!((e.p - (c + Vec3::new(0.05, 0.0, 0.0))).norm() < 1e-16);
        // A quarter turn: on +y, risen by pitch/4.
        let q = h.eval(TAU / 4.0);
        assert!((q.p - (c + Vec3::new(0.0, 0.05, 0.005))).norm() < 1e-15);
        assert!((h.eval(TAU * 2.5).p.z - (0.1 + 0.05)).abs() < 1e-15);
    }

    #[test]
    fn derivatives_against_central_differences() {
        let h = Helix::new(
            Vec3::new(0.1, 0.2, 0.3),
            0.07,
            -0.03,
            1.7,
            0.4,
            Vec3::new(1.0, 0.5, 0.2),
        )
        .unwrap();
        let (_, u1) = h.domain();
        let d = 1e-5;
        for k in 1..40 {
            let u = u1 * f64::from(k) / 40.0;
            let (m, e, p) = (h.eval(u - d), h.eval(u), h.eval(u + d));
            assert!(((p.p - m.p) / (2.0 * d) - e.d1).norm() < 1e-9);
            assert!(((p.d1 - m.d1) / (2.0 * d) - e.d2).norm() < 1e-9);
            assert!(((p.d2 - m.d2) / (2.0 * d) - e.d3).norm() < 1e-9);
        }
        // The frame is right-handed and orthonormal.
        assert!((h.e1.cross(&h.e2) - h.e3).norm() < 1e-15 && h.e1.dot(&h.e3).abs() < 1e-15);
    }

    #[test]
    fn length_closed_form_at_every_tolerance() {
        for &(r, p, n) in &[(0.05, 0.02, 2.5), (0.1, 0.0, 1.0), (0.02, 0.3, 7.0)] {
            let exact = n * ((TAU * r) * (TAU * r) + p * p).sqrt();
            for e in 6..=12 {
                let tol = 10f64.powi(-e);
                let path = Path::new(
                    Box::new(Helix::new(Vec3::zeros(), r, p, n, 0.3, Vec3::z()).unwrap()),
                    tol,
                )
                .unwrap();
                assert!(
                    (path.length() - exact).abs() <= tol * exact + 1e-15,
                    "{r} {p} {n} {tol:e}"
                );
            }
        }
    }

    /// The axis is a direction of any length: one of 1e200 (|a|² overflows) was
    /// refused as a cusp and one of 1e-300 (|a|² underflows) as zero (found by the
    /// hunter). Every scale must give the documented helix.
    #[test]
    fn axis_of_any_length_gives_the_same_helix() {
        let c = Vec3::new(0.0, 0.35, 0.1);
        let (r, pitch, turns, beta) = (0.05, 0.02, 1.25, 30f64.to_radians());
        let tilted = Vec3::new(0.2, -0.4, 1.0);
        // The documented frame in closed form: e3 = a/|a|, e1 = x̂ projected ⊥ e3.
        let t3 = tilted / 1.2f64.sqrt();
        let t1 = (Vec3::x() - t3 * (0.2 / 1.2f64.sqrt())) / (1.0 - 0.04 / 1.2f64).sqrt();
        let t2 = t3.cross(&t1);
        for (axis, e1, e2, e3) in [
            (Vec3::z(), Vec3::x(), Vec3::y(), Vec3::z()),
            (tilted, t1, t2, t3),
        ] {
            for scale in [1.0, 1e200, 1e-300, 1e300] {
                let h = Helix::new(c, r, pitch, turns, beta, axis * scale)
                    .unwrap_or_else(|e| panic!("{axis:?} × {scale:e}: {e}"));
                for k in 0..=10 {
                    let u = TAU * turns * f64::from(k) / 10.0;
                    let want = c
                        + (e1 * (beta + u).cos() + e2 * (beta + u).sin()) * r
                        + e3 * (pitch / TAU * u);
                    let got = h.eval(u).p;
                    assert!(
                        (got - want).norm() < 1e-15,
                        "{axis:?} × {scale:e} at {u}: {got:?} vs {want:?}"
                    );
                }
                let path = Path::new(Box::new(h), 1e-12).unwrap();
                let exact = turns * ((TAU * r).powi(2) + pitch * pitch).sqrt();
                assert!(
                    (path.length() - exact).abs() < 1e-14,
                    "{axis:?} × {scale:e}: length {} vs {exact}",
                    path.length()
                );
            }
        }
    }

    #[test]
    fn errors() {
        let z = Vec3::zeros();
        assert!(Helix::new(z, 0.0, 0.1, 1.0, 0.0, Vec3::z()).is_err());
        assert!(Helix::new(z, 0.1, 0.1, 0.0, 0.0, Vec3::z()).is_err());
        assert!(Helix::new(z, 0.1, 0.1, 1.0, 0.0, z).is_err());
        assert!(Helix::new(z, 0.1, f64::NAN, 1.0, 0.0, Vec3::z()).is_err());
    }
}
