//! Circular arc.

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is deliberate: it also rejects NaN"
)]

use super::curve::{Curve, CurvePoint};
use super::error::{
    PathError, check_finite, check_perpendicular, check_point, check_positive, check_unit,
    fmt_point,
};
use crate::math::{Num, Vec3, is_finite3, sin_cos, unit};
use std::f64::consts::TAU;

/// A circular arc C(u) = c + R (cos u · e1 + sin u · e2), u ∈ [0, α] (u is the swept
/// angle in rad, so |C'| = R m/rad), with centre c, radius R > 0, orthonormal e1
/// (centre → start) and e2 (the direction of motion at the start), sweep α > 0 (may
/// exceed 2π for several turns).
///
/// C' = R(−sin u e1 + cos u e2), C'' = −R(cos u e1 + sin u e2), C''' = R(sin u e1 − cos u e2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    /// Centre c, m.
    pub center: Vec3,
    /// Radius R, m.
    pub radius: f64,
    /// Unit vector from the centre to the start point.
    pub e1: Vec3,
    /// Unit vector along the start tangent (⊥ e1).
    pub e2: Vec3,
    /// Swept angle α > 0, rad.
    pub sweep: f64,
}

impl Arc {
    /// The arc about `center` from `start`, turning by `angle` (rad) about `normal`
    /// with the right-hand rule: a positive angle turns counter-clockwise seen from
    /// the tip of `normal` (start → normal × (start − centre) direction), a negative
    /// one clockwise. |angle| may exceed 2π.
    ///
    /// # Errors
    /// Non-finite input; a zero `normal`; `start` at the centre, or so far from it
    /// (about 1e154 m) that the radius overflows; `start − center` not
    /// perpendicular to `normal` (more than 1e-9 · R out of plane); `angle` = 0.
    pub fn from_center(
        center: Vec3,
        normal: Vec3,
        start: Vec3,
        angle: f64,
    ) -> Result<Arc, PathError> {
        check_point("center", &center)?;
        check_point("normal", &normal)?;
        check_point("start", &start)?;
        check_finite("angle", angle, "rad")?;
        let Some(n) = unit(&normal) else {
            return Err(PathError::invalid(
                "normal",
                fmt_point(&normal),
                "the arc's plane normal must be a non-zero vector",
            ));
        };
        let r = start - center;
        let radius = r.norm();
        if !(radius >= 1e-12) {
            return Err(PathError::invalid(
                "start",
                fmt_point(&start),
                "the start point must differ from the centre",
            ));
        }
        if !radius.is_finite() {
            return Err(PathError::invalid(
                "start",
                fmt_point(&start),
                "the distance from the centre to the start overflows floating point \
                 (it must be below about 1e154 m)",
            ));
        }
        let off = r.dot(&n);
        if off.abs() > 1e-9 * radius {
            return Err(PathError::invalid(
                "start",
                fmt_point(&start),
                format!(
                    "start − center must be perpendicular to normal (it is {} m out of the plane)",
                    Num(off)
                ),
            ));
        }
        if angle == 0.0 {
            return Err(PathError::invalid(
                "angle",
                "0",
                "the swept angle must be non-zero (rad; positive = counter-clockwise about normal)",
            ));
        }
        let e1 = r / radius;
        let e2 = n.cross(&e1) * angle.signum();
        Ok(Arc {
            center,
            radius,
            e1,
            e2,
            sweep: angle.abs(),
        })
    }

    /// The arc from `p0` through `p1` to `p2` (on the circle through the three points).
    ///
    /// # Errors
    /// Non-finite input; points that coincide or are collinear (no unique circle);
    /// points so large or far apart (about 1e60 m) that the circle overflows.
    pub fn through(p0: Vec3, p1: Vec3, p2: Vec3) -> Result<Arc, PathError> {
        check_point("through[0]", &p0)?;
        check_point("through[1]", &p1)?;
        check_point("through[2]", &p2)?;
        let points = || {
            format!(
                "[{}, {}, {}]",
                fmt_point(&p0),
                fmt_point(&p1),
                fmt_point(&p2)
            )
        };
        let overflow = || {
            PathError::invalid(
                "through",
                points(),
                "the circle through these points overflows floating point (their \
                 coordinates and distances must be below about 1e60 m)",
            )
        };
        let a = p0 - p2;
        let b = p1 - p2;
        let axb = a.cross(&b);
        let scale = a.norm() * b.norm();
        if !(scale.is_finite() && axb.norm().is_finite()) {
            return Err(overflow());
        }
        if !(axb.norm() > 1e-12 * scale) || !(scale > 0.0) {
            return Err(PathError::invalid(
                "through",
                points(),
                "three distinct points that are not collinear",
            ));
        }
        // Circumcentre: p2 + ((|a|² b − |b|² a) × (a × b)) / (2 |a × b|²).
        let center = p2
            + (b * a.norm_squared() - a * b.norm_squared()).cross(&axb)
                / (2.0 * axb.norm_squared());
        let n = (p1 - p0).cross(&(p2 - p1)).normalize();
        let radius = (p0 - center).norm();
        let e1 = (p0 - center) / radius;
        let e2 = n.cross(&e1);
        let v = (p2 - center) / radius;
        let mut sweep = v.dot(&e2).atan2(v.dot(&e1));
        if sweep <= 0.0 {
            sweep += TAU;
        }
        let arc = Arc {
            center,
            radius,
            e1,
            e2,
            sweep,
        };
        // Points of about 1e60 m or more: the circumcentre's fifth powers overflow.
        if !(is_finite3(&center) && radius.is_finite() && is_finite3(&e2) && sweep.is_finite()) {
            return Err(overflow());
        }
        // (Not seen: the frame of nearly collinear points stays orthonormal to about
        // 1e-8, within the tolerance.)
        arc.validate().map_err(|e| {
            PathError::invalid(
                "through",
                points(),
                format!("the points are too nearly collinear for a circle through them ({e})"),
            )
        })?;
        Ok(arc)
    }
}

impl Curve for Arc {
    fn domain(&self) -> (f64, f64) {
        (0.0, self.sweep)
    }

    /// What the constructors establish: a finite `center` (m), a finite `radius` > 0
    /// (m), `e1` and `e2` finite unit vectors perpendicular to each
    /// other (within [`super::FRAME_TOLERANCE`]), a finite `sweep` > 0 (rad).
    fn validate(&self) -> Result<(), PathError> {
        check_point("center", &self.center)?;
        check_finite("radius", self.radius, "m")?;
        check_positive("radius", self.radius, "the arc's radius must be > 0 (m)")?;
        let builders = "Arc::from_center and Arc::through build";
        check_unit("e1", &self.e1, ("arc", builders))?;
        check_unit("e2", &self.e2, ("arc", builders))?;
        check_perpendicular(("e1", &self.e1), ("e2", &self.e2), builders)?;
        check_finite("sweep", self.sweep, "rad")?;
        check_positive(
            "sweep",
            self.sweep,
            "the swept angle must be > 0 (rad; the arc turns from e1 toward e2)",
        )
    }

    fn eval(&self, u: f64) -> CurvePoint {
        let (s, c) = sin_cos(u);
        let r = self.radius;
        let radial = self.e1 * c + self.e2 * s;
        let along = self.e2 * c - self.e1 * s;
        CurvePoint {
            p: self.center + radial * r,
            d1: along * r,
            d2: -radial * r,
            d3: -along * r,
        }
    }

    fn tangent(&self, u: f64) -> Vec3 {
        let (s, c) = sin_cos(u);
        (self.e2 * c - self.e1 * s) * self.radius
    }

    fn constant_speed(&self) -> Option<f64> {
        // |C'| = r |e2 cos u − e1 sin u| = r (e1, e2 orthonormal).
        Some(self.radius)
    }

    fn kind(&self) -> &'static str {
        "arc"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Path;

    fn fd_check(c: &dyn Curve) {
        crate::path::testing::assert_derivatives_match_differences(c, 40, 1e-5, 1e-8, &[]);
    }

    #[test]
    fn center_form_geometry_and_handedness() {
        let c = Vec3::new(0.3, 0.1, 0.2);
        let a = Arc::from_center(c, Vec3::z(), c + Vec3::new(0.1, 0.0, 0.0), 1.0).unwrap();
        // Positive angle about +z: counter-clockwise seen from above, so y increases.
        assert!(a.eval(0.1).p.y > c.y);
        let e = a.eval(1.0);
        assert!((e.p - (c + Vec3::new(0.1 * 1f64.cos(), 0.1 * 1f64.sin(), 0.0))).norm() < 1e-15);
        let b = Arc::from_center(c, Vec3::z(), c + Vec3::new(0.1, 0.0, 0.0), -1.0).unwrap();
        assert!(
            (b.eval(1.0).p - (c + Vec3::new(0.1 * 1f64.cos(), -0.1 * 1f64.sin(), 0.0))).norm()
                < 1e-15
        );
        fd_check(&a);
        fd_check(&b);
    }

    #[test]
    fn through_three_points() {
        let (p0, p1, p2) = (
            Vec3::new(0.2, 0.0, 0.1),
            Vec3::new(0.25, 0.1, 0.15),
            Vec3::new(0.1, 0.2, 0.3),
        );
        let a = Arc::through(p0, p1, p2).unwrap();
        assert!((a.eval(0.0).p - p0).norm() < 1e-14);
        assert!((a.eval(a.sweep).p - p2).norm() < 1e-14);
        // p1 lies on the arc between the ends: some u in (0, sweep) reaches it.
        let v = (p1 - a.center) / a.radius;
        let mut u1 = v.dot(&a.e2).atan2(v.dot(&a.e1));
        if u1 < 0.0 {
            u1 += TAU;
        }
        assert!(u1 > 0.0 && u1 < a.sweep && (a.eval(u1).p - p1).norm() < 1e-14);
        // Same for the reversed order (sweep > π case when p1 is the far side).
        let b = Arc::through(p0, p2, p1).unwrap();
        assert!((b.eval(b.sweep).p - p1).norm() < 1e-14);
        let v = (p2 - b.center) / b.radius;
        let mut u2 = v.dot(&b.e2).atan2(v.dot(&b.e1));
        if u2 < 0.0 {
            u2 += TAU;
        }
        assert!(u2 > 0.0 && u2 < b.sweep && (b.eval(u2).p - p2).norm() < 1e-14);
        assert!(
            b.sweep > std::f64::consts::PI,
            "the long way round: {}",
            b.sweep
        );
        fd_check(&a);
    }

    #[test]
    fn length_is_r_theta_at_every_tolerance() {
        let c = Vec3::new(0.3, 0.1, 0.2);
        let n = Vec3::new(0.3, -0.2, 1.0);
        let start = c + n.cross(&Vec3::x()).normalize() * 0.15;
        for &angle in &[0.3, 2.5, -4.0, 20.0] {
            for e in 6..=12 {
                let tol = 10f64.powi(-e);
                let p = Path::new(Box::new(Arc::from_center(c, n, start, angle).unwrap()), tol)
                    .unwrap();
                let exact = 0.15 * angle.abs();
                assert!(
                    (p.length() - exact).abs() <= tol * exact + 1e-15,
                    "{angle} {tol:e}"
                );
            }
        }
    }

    /// DESIGN: the normal may be any length. A normal of 1e200 (|n|² overflows) made
    /// the arc a straight chord (found by the hunter), one of 1e-300 (|n|²
    /// underflows) was refused as zero; every scale must give the same arc.
    #[test]
    fn normal_of_any_length_gives_the_same_arc() {
        let c = Vec3::new(0.1, 0.35, 0.1);
        let r = 0.1;
        // About +z: the quarter circle from (0.2, 0.35) counter-clockwise.
        // About a tilted normal: e1 ⊥ n by construction, e2 = n̂ × e1 in closed form.
        let tilted = Vec3::new(0.3, -0.2, 1.0);
        let t_hat = tilted / 1.13f64.sqrt();
        let t_e1 = Vec3::new(1.0, 0.0, -0.3) / 1.09f64.sqrt();
        let t_e2 = t_hat.cross(&t_e1);
        for (n, e1, e2) in [(Vec3::z(), Vec3::x(), Vec3::y()), (tilted, t_e1, t_e2)] {
            for scale in [1.0, 1e200, 1e-300, 1e300] {
                let angle = std::f64::consts::FRAC_PI_2;
                let a = Arc::from_center(c, n * scale, c + e1 * r, angle)
                    .unwrap_or_else(|e| panic!("{n:?} × {scale:e}: {e}"));
                for k in 0..=8 {
                    let u = angle * f64::from(k) / 8.0;
                    let want = c + (e1 * u.cos() + e2 * u.sin()) * r;
                    let got = a.eval(u).p;
                    assert!(
                        (got - want).norm() < 1e-15,
                        "{n:?} × {scale:e} at {u}: {got:?}"
                    );
                }
                let p = Path::new(Box::new(a), 1e-12).unwrap();
                let exact = r * angle;
                assert!(
                    (p.length() - exact).abs() < 1e-14,
                    "{n:?} × {scale:e}: length {} vs {exact}",
                    p.length()
                );
            }
        }
    }

    #[test]
    fn errors() {
        let c = Vec3::zeros();
        assert!(Arc::from_center(c, Vec3::zeros(), Vec3::x(), 1.0).is_err());
        assert!(Arc::from_center(c, Vec3::z(), c, 1.0).is_err());
        assert!(Arc::from_center(c, Vec3::z(), Vec3::new(1.0, 0.0, 0.1), 1.0).is_err());
        assert!(Arc::from_center(c, Vec3::z(), Vec3::x(), 0.0).is_err());
        assert!(Arc::from_center(c, Vec3::z(), Vec3::x(), f64::NAN).is_err());
        let e = Arc::through(Vec3::zeros(), Vec3::x(), Vec3::x() * 2.0).unwrap_err();
        assert!(e.to_string().contains("collinear"), "{e}");
        assert!(Arc::through(Vec3::zeros(), Vec3::zeros(), Vec3::x()).is_err());
    }

    /// Inputs whose circle overflows floating point are refused by the constructor,
    /// naming the job file's key (found by helper 53: they reached `validate`, which
    /// named the internal `radius` and `center`), and so is the job file.
    #[test]
    fn overflowing_circles_are_refused_naming_the_given_key() {
        let field = |e: PathError| match e {
            PathError::Invalid { field, .. } => field,
            other => panic!("{other}"),
        };
        let far = Vec3::new(1e160, 0.0, 0.0);
        let e = Arc::from_center(Vec3::zeros(), Vec3::z(), far, 1.0).unwrap_err();
        assert!(e.to_string().contains("overflows"), "{e}");
        assert_eq!(field(e), "start");
        for k in [1e70, 1e100, 1e150, 1e200] {
            let e = Arc::through(Vec3::x() * k, Vec3::y() * k, Vec3::x() * -k).unwrap_err();
            assert!(e.to_string().contains("overflows"), "{k}: {e}");
            assert_eq!(field(e), "through");
        }
        // Below the overflow, the same circle (scaled) is fine.
        let a = Arc::through(Vec3::x() * 1e50, Vec3::y() * 1e50, Vec3::x() * -1e50).unwrap();
        assert!(
            (a.radius / 1e50 - 1.0).abs() < 1e-15 && (a.sweep - std::f64::consts::PI).abs() < 1e-15
        );
        let job = |path: &str| {
            format!(
                "[arm]\nl1 = 0.3\nl2 = 0.25\n[path]\n{path}\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.1\na_max = 1.0\n"
            )
        };
        for (path, key) in [
            (
                "type = \"arc\"\nthrough = [[1e100, 0, 0], [0, 1e100, 0], [-1e100, 0, 0]]",
                "path.through",
            ),
            (
                "type = \"arc\"\ncenter = [0, 0, 0]\nnormal = [0, 0, 1]\nstart = [1e160, 0, 0]\nangle = 1.0",
                "path.start",
            ),
        ] {
            let e = crate::io::Job::from_toml(&job(path))
                .unwrap_err()
                .to_string();
            assert!(e.contains(key) && e.contains("overflows"), "{e}");
        }
    }
}
