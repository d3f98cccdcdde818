//! The spherical ("polar") path of the paper's section 5.2, with its eq. 13 typo
//! corrected: ρ(t), φ(t) (azimuth), θ(t) (elevation) about a centre.

use crate::expr::{Formula, Jet3};
use crate::math::{Vec3, sin_cos};
use crate::path::curve::{Continuity, Curve, CurvePoint};
use crate::path::parametric::{
    ParametricError, VAR, check_domain, check_fields, diagnose_fields, kinks_of, parse_field,
    point_from_jets,
};

/// C(t) = c + ρ (cos θ cos φ, cos θ sin φ, sin θ), t ∈ [t0, t1], from three formulas
/// in `t`: ρ(t) in m, φ(t) the azimuth from +x toward +y and θ(t) the ELEVATION above
/// the horizontal plane, both in rad. (The paper's eq. 13 prints z = ρ sin φ; eq. 14
/// and this type use z = ρ sin θ.)
///
/// C', C'', C''' are exact: the formulas are evaluated as order-3 jets, and cos θ,
/// sin θ, cos φ, sin φ and the products are composed as jets (Faà di Bruno and
/// Leibniz, see [`crate::expr`]). The speed is
/// |C'| = √(ρ̇² + ρ² cos²θ φ̇² + ρ² θ̇²) (eq. 14, [`Spherical::arc_length_integrand`]).
///
/// Continuity C2 (analytic wherever finite), or C0 when a formula uses `abs`, `min`
/// or `max`.
#[derive(Clone, Debug)]
pub struct Spherical {
    center: Vec3,
    rho: Formula,
    phi: Formula,
    theta: Formula,
    t0: f64,
    t1: f64,
    /// Switch points of abs/min/max inside (t0, t1), increasing (the breakpoints).
    kinks: Vec<f64>,
}

impl Spherical {
    /// Parses ρ(t) (m), φ(t) and θ(t) (rad) about `center` (m) for t ∈ [t0, t1].
    ///
    /// # Errors
    /// [`ParametricError::Formula`] naming the field (`rho`, `phi` or `theta`) whose
    /// formula does not parse; [`ParametricError::Domain`] unless t0 < t1, both
    /// finite; [`ParametricError::NonFinite`] for a non-finite `center`.
    pub fn new(
        center: Vec3,
        rho: &str,
        phi: &str,
        theta: &str,
        t0: f64,
        t1: f64,
    ) -> Result<Spherical, ParametricError> {
        if !crate::math::is_finite3(&center) {
            return Err(ParametricError::NonFinite {
                field: "center",
                value: center,
            });
        }
        let rho = parse_field("rho", rho)?;
        let phi = parse_field("phi", phi)?;
        let theta = parse_field("theta", theta)?;
        check_domain(t0, t1)?;
        let kinks = kinks_of(&[&rho, &phi, &theta], t0, t1);
        Ok(Spherical {
            center,
            rho,
            phi,
            theta,
            t0,
            t1,
            kinks,
        })
    }

    /// The centre, m.
    #[must_use]
    pub fn center(&self) -> Vec3 {
        self.center
    }

    /// The formulas `[rho, phi, theta]`.
    #[must_use]
    pub fn formulas(&self) -> [&Formula; 3] {
        [&self.rho, &self.phi, &self.theta]
    }

    /// The paper's eq. 14 integrand √(ρ̇² + ρ² cos²θ φ̇² + ρ² θ̇²) at t, m per unit of
    /// t: the speed |C'(t)| computed from the spherical coordinates alone.
    #[must_use]
    pub fn arc_length_integrand(&self, t: f64) -> f64 {
        let (r, p, th) = (self.rho.eval(t), self.phi.eval(t), self.theta.eval(t));
        let c = th.v.cos();
        (r.d1 * r.d1 + r.v * r.v * c * c * p.d1 * p.d1 + r.v * r.v * th.d1 * th.d1).sqrt()
    }

    /// Evaluates step by step (slow) and reports the first field that fails at `t`.
    ///
    /// # Errors
    /// [`ParametricError::Formula`] with an [`crate::expr::ExprError::Eval`] naming
    /// the operation, its argument and `t`.
    pub fn check(&self, t: f64) -> Result<CurvePoint, ParametricError> {
        let [r, p, th] = check_fields(
            [
                ("rho", &self.rho),
                ("phi", &self.phi),
                ("theta", &self.theta),
            ],
            t,
        )?;
        Ok(self.map(r, p, th))
    }

    /// The mapping applied to jets: x = cx + ρ cos θ cos φ, y = cy + ρ cos θ sin φ,
    /// z = cz + ρ sin θ.
    #[inline]
    fn map(&self, rho: Jet3, phi: Jet3, theta: Jet3) -> CurvePoint {
        let rc = rho * theta.cos();
        let x = rc * phi.cos();
        let y = rc * phi.sin();
        let z = rho * theta.sin();
        point_from_jets(x, y, z, self.center)
    }
}

impl Curve for Spherical {
    fn evaluation_cost(&self) -> usize {
        super::parametric::formula_cost(&[&self.rho, &self.phi, &self.theta])
    }

    fn domain(&self) -> (f64, f64) {
        (self.t0, self.t1)
    }

    fn eval(&self, t: f64) -> CurvePoint {
        self.map(self.rho.eval(t), self.phi.eval(t), self.theta.eval(t))
    }

    fn position(&self, t: f64) -> Vec3 {
        let (r, p, th) = (self.rho.value(t), self.phi.value(t), self.theta.value(t));
        let (sp, cp) = sin_cos(p);
        let (st, ct) = sin_cos(th);
        self.center + Vec3::new(r * ct * cp, r * ct * sp, r * st)
    }

    fn continuity(&self) -> Continuity {
        if self.formulas().iter().all(|f| f.is_smooth()) {
            Continuity::C2
        } else {
            Continuity::C0
        }
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.kinks.clone()
    }

    fn kind(&self) -> &'static str {
        "spherical"
    }

    fn parameter_name(&self) -> &'static str {
        VAR
    }

    fn diagnose(&self, t: f64) -> Option<String> {
        diagnose_fields(
            &[
                ("rho", &self.rho),
                ("phi", &self.phi),
                ("theta", &self.theta),
            ],
            t,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn rel(a: &Vec3, b: &Vec3) -> f64 {
        (a - b).norm() / (1.0 + b.norm())
    }

    fn wobble() -> Spherical {
        Spherical::new(
            Vec3::new(0.1, -0.2, 0.3),
            "0.3 + 0.05*sin(3*t)",
            "t + 0.2*t^2",
            "0.4*cos(t) - 0.1",
            0.0,
            2.0 * PI,
        )
        .unwrap()
    }

    #[test]
    fn hand_computed_point() {
        // ρ = 2, φ = π/3, θ = π/6 about (1, 2, 3): cos θ = √3/2, so
        // x = 1 + 2·(√3/2)·(1/2) = 1 + √3/2, y = 2 + 2·(√3/2)·(√3/2) = 3.5, z = 3 + 2·(1/2) = 4.
        let s = Spherical::new(Vec3::new(1.0, 2.0, 3.0), "2", "pi/3", "pi/6", 0.0, 1.0).unwrap();
        let want = Vec3::new(1.0 + 3f64.sqrt() / 2.0, 3.5, 4.0);
        assert!((s.eval(0.5).p - want).norm() < 1e-15);
        assert!((s.position(0.5) - want).norm() < 1e-15);
        assert_eq!(s.eval(0.5).d1, Vec3::zeros());
        // ρ = t, φ = 0, θ = π/2: straight up from the centre at unit speed.
        let up = Spherical::new(Vec3::zeros(), "t", "0", "pi/2", 0.0, 1.0).unwrap();
        let p = up.eval(0.7);
        assert!((p.p - Vec3::new(0.0, 0.0, 0.7)).norm() < 1e-15);
        assert!((p.d1 - Vec3::z()).norm() < 1e-15);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let s = wobble();
        let h = 1e-5;
        for i in 0..=40 {
            let t = 2.0 * PI * f64::from(i) / 40.0;
            let p = s.eval(t);
            let (a, b) = (s.eval(t - h), s.eval(t + h));
            let fd1 = (s.position(t + h) - s.position(t - h)) / (2.0 * h);
            assert!(rel(&fd1, &p.d1) < 1e-9, "d1 at {t}: {fd1} vs {}", p.d1);
            assert!(rel(&((b.d1 - a.d1) / (2.0 * h)), &p.d2) < 1e-9, "d2 at {t}");
            assert!(rel(&((b.d2 - a.d2) / (2.0 * h)), &p.d3) < 1e-8, "d3 at {t}");
            assert!((s.position(t) - p.p).norm() < 1e-15);
        }
        assert_eq!(s.kind(), "spherical");
        assert_eq!(s.continuity(), Continuity::C2);
    }

    /// The paper's eq. 13 prints z = ρ sin φ; eq. 14 (the speed) only holds for
    /// z = ρ sin θ. This fails if the mapping uses the typo.
    #[test]
    fn regression_eq13_typo_z_is_rho_sin_theta() {
        let s = wobble();
        for i in 0..=40 {
            let t = 2.0 * PI * f64::from(i) / 40.0;
            let speed = s.eval(t).d1.norm();
            let eq14 = s.arc_length_integrand(t);
            assert!(
                (speed - eq14).abs() < 1e-13 * (1.0 + eq14),
                "t = {t}: |C'| = {speed}, eq. 14 = {eq14}"
            );
        }
        // Directly: φ = π/2 (sin φ = 1), θ = 0 (sin θ = 0): the point is on the
        // horizontal plane through the centre, not at height ρ.
        let s = Spherical::new(Vec3::zeros(), "1", "pi/2", "0", 0.0, 1.0).unwrap();
        let p = s.eval(0.0).p;
        assert!((p - Vec3::new(0.0, 1.0, 0.0)).norm() < 1e-15, "{p}");
        // And the typo's speed differs from eq. 14 for a moving φ: with z = ρ sin φ,
        // ρ = 1, θ = 0, φ = t the speed would be √(cos²θ + cos²φ) ≠ 1 = eq. 14.
        let s = Spherical::new(Vec3::zeros(), "1", "t", "0", 0.0, 1.0).unwrap();
        let t = 0.3f64;
        let typo_speed = (t.sin().powi(2) + t.cos().powi(2) + t.cos().powi(2)).sqrt();
        assert!((s.arc_length_integrand(t) - 1.0).abs() < 1e-15);
        assert!((s.eval(t).d1.norm() - 1.0).abs() < 1e-15);
        assert!((typo_speed - 1.0).abs() > 0.1);
    }

    #[test]
    fn errors_and_diagnose_name_the_field() {
        let c = Vec3::zeros();
        let e = Spherical::new(c, "1", "t", "sin(", 0.0, 1.0).unwrap_err();
        assert_eq!(e.field(), "theta");
        assert!(
            e.to_string()
                .starts_with("theta: unexpected end of formula"),
            "{e}"
        );
        let e = Spherical::new(c, "1", "phi", "0", 0.0, 1.0).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("phi: unknown variable 'phi' at column 1"),
            "{e}"
        );
        let e = Spherical::new(Vec3::new(f64::NAN, 0.0, 0.0), "1", "t", "0", 0.0, 1.0).unwrap_err();
        assert_eq!(e.field(), "center");
        assert!(e.to_string().contains("finite"), "{e}");
        let e = Spherical::new(c, "1", "t", "0", 2.0, 1.0).unwrap_err();
        assert_eq!(
            e,
            ParametricError::Domain {
                field: "t",
                t0: 2.0,
                t1: 1.0
            }
        );

        let s = Spherical::new(c, "sqrt(t)", "t", "asin(t)", -1.0, 2.0).unwrap();
        assert!(!s.eval(-0.25).is_finite());
        assert_eq!(
            s.diagnose(-0.25).unwrap(),
            "sqrt of a negative number (-0.25) in rho = \"sqrt(t)\""
        );
        assert_eq!(
            s.diagnose(1.5).unwrap(),
            "asin of a number outside [-1, 1] (1.5) in theta = \"asin(t)\""
        );
        assert_eq!(s.diagnose(0.5), None);
        assert_eq!(
            s.check(1.5).unwrap_err().to_string(),
            "theta: asin of a number outside [-1, 1] (1.5) at t = 1.5"
        );
    }
}
