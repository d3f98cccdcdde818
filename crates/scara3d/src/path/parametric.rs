//! The parametric path of the paper's section 5.1: C(t) = (x(t), y(t), z(t)) from
//! three user formulas, with exact derivatives by order-3 automatic differentiation.

use crate::expr::{ExprError, Formula, Jet3};
use crate::math::Vec3;
use crate::path::curve::{Continuity, Curve, CurvePoint};

/// The formula variable of both formula paths.
pub(crate) const VAR: &str = "t";

/// Why a parametric or spherical path could not be built, naming the argument (`x`,
/// `y`, `z`, `rho`, `phi`, `theta`, `t` or `center`). The job-file layer puts `path.`
/// (or `path.segments[i].`) in front of the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParametricError {
    /// A formula did not parse, or (from a `check`) failed to evaluate.
    #[error("{field}: {source}")]
    Formula {
        /// The formula's field, e.g. `"x"` or `"rho"`.
        field: &'static str,
        /// The formula engine's error (with its column where it has one).
        source: ExprError,
    },
    /// The parameter domain [t0, t1] is not finite or not increasing.
    #[error("{field} = [{t0}, {t1}]: the domain must be finite with t0 < t1")]
    Domain {
        /// The field, `"t"`.
        field: &'static str,
        /// Start of the domain.
        t0: f64,
        /// End of the domain.
        t1: f64,
    },
    /// A point argument has a non-finite coordinate.
    #[error("{field} = [{}, {}, {}]: every coordinate must be a finite number (m)", value.x, value.y, value.z)]
    NonFinite {
        /// The field, e.g. `"center"`.
        field: &'static str,
        /// The given point, m.
        value: Vec3,
    },
}

impl ParametricError {
    /// The field the error concerns (without any `path.` prefix).
    #[must_use]
    pub fn field(&self) -> &'static str {
        match self {
            ParametricError::Formula { field, .. }
            | ParametricError::Domain { field, .. }
            | ParametricError::NonFinite { field, .. } => field,
        }
    }
}

/// Parses one formula in `t`, naming `field` in the error.
pub(crate) fn parse_field(field: &'static str, src: &str) -> Result<Formula, ParametricError> {
    Formula::parse(src, VAR).map_err(|source| ParametricError::Formula { field, source })
}

/// The switch points of the non-smooth operations (`abs`, `min`, `max`) of every
/// formula inside (t0, t1), merged, increasing, without duplicates: the curve's
/// breakpoints (see [`Formula::kinks`]).
pub(crate) fn kinks_of(formulas: &[&Formula], t0: f64, t1: f64) -> Vec<f64> {
    let mut all: Vec<f64> = formulas.iter().flat_map(|f| f.kinks(t0, t1)).collect();
    all.sort_by(f64::total_cmp);
    all.dedup();
    all
}

/// Checks a domain [t0, t1]: finite and t0 < t1.
pub(crate) fn check_domain(t0: f64, t1: f64) -> Result<(), ParametricError> {
    if t0.is_finite() && t1.is_finite() && t0 < t1 {
        Ok(())
    } else {
        Err(ParametricError::Domain { field: "t", t0, t1 })
    }
}

/// For `Curve::diagnose`: the first field whose formula fails step by step at `t`,
/// as `sqrt of a negative number (-0.25) in x = "sqrt(t - 1)"`.
pub(crate) fn diagnose_fields(fields: &[(&'static str, &Formula)], t: f64) -> Option<String> {
    for (name, f) in fields {
        if let Err(e) = f.check(t) {
            let src = f.source();
            return Some(match e {
                ExprError::Eval { message, .. } => format!("{message} in {name} = {src:?}"),
                other => format!("{other} in {name} = {src:?}"),
            });
        }
    }
    None
}

/// `check` for several fields: the jets, or the first field's evaluation error.
pub(crate) fn check_fields<const N: usize>(
    fields: [(&'static str, &Formula); N],
    t: f64,
) -> Result<[Jet3; N], ParametricError> {
    let mut out = [Jet3::default(); N];
    for (o, (field, f)) in out.iter_mut().zip(fields) {
        *o = f
            .check(t)
            .map_err(|source| ParametricError::Formula { field, source })?;
    }
    Ok(out)
}

/// C(t) = (x(t), y(t), z(t)), t ∈ [t0, t1], from three formulas in `t` (m, with t in
/// the user's own unit). C', C'', C''' are exact (order-3 jets, see [`crate::expr`]).
///
/// Continuity C2 (analytic wherever finite), or C0 when a formula uses `abs`, `min`
/// or `max`, whose derivatives may jump: where they switch branch inside the domain
/// (found when the path is built, [`Formula::kinks`]) are the curve's breakpoints,
/// so the arc-length table splits there and the planner checks both sides (a corner
/// such as `x = "abs(t - 1)"` is reported as a velocity jump).
#[derive(Clone, Debug)]
pub struct Parametric {
    x: Formula,
    y: Formula,
    z: Formula,
    t0: f64,
    t1: f64,
    /// Switch points of abs/min/max inside (t0, t1), increasing.
    kinks: Vec<f64>,
}

impl Parametric {
    /// Parses the three formulas (variable `t`) for t ∈ [t0, t1].
    ///
    /// # Errors
    /// [`ParametricError::Formula`] naming the field (`x`, `y` or `z`) whose formula
    /// does not parse; [`ParametricError::Domain`] unless t0 < t1, both finite.
    pub fn new(x: &str, y: &str, z: &str, t0: f64, t1: f64) -> Result<Parametric, ParametricError> {
        let x = parse_field("x", x)?;
        let y = parse_field("y", y)?;
        let z = parse_field("z", z)?;
        check_domain(t0, t1)?;
        let kinks = kinks_of(&[&x, &y, &z], t0, t1);
        Ok(Parametric {
            x,
            y,
            z,
            t0,
            t1,
            kinks,
        })
    }

    /// The formulas `[x, y, z]`.
    #[must_use]
    pub fn formulas(&self) -> [&Formula; 3] {
        [&self.x, &self.y, &self.z]
    }

    /// Evaluates step by step (slow) and reports the first field that fails at `t`.
    ///
    /// # Errors
    /// [`ParametricError::Formula`] with an [`ExprError::Eval`] naming the operation,
    /// its argument and `t`.
    pub fn check(&self, t: f64) -> Result<CurvePoint, ParametricError> {
        let [x, y, z] = check_fields([("x", &self.x), ("y", &self.y), ("z", &self.z)], t)?;
        Ok(point_from_jets(x, y, z, Vec3::zeros()))
    }
}

/// The curve point of three coordinate jets, offset by `origin` (m).
#[inline]
pub(crate) fn point_from_jets(x: Jet3, y: Jet3, z: Jet3, origin: Vec3) -> CurvePoint {
    CurvePoint {
        p: Vec3::new(origin.x + x.v, origin.y + y.v, origin.z + z.v),
        d1: Vec3::new(x.d1, y.d1, z.d1),
        d2: Vec3::new(x.d2, y.d2, z.d2),
        d3: Vec3::new(x.d3, y.d3, z.d3),
    }
}

/// [`Curve::evaluation_cost`] of a curve made of `formulas`: their compiled
/// instructions per 16, at least 1.
pub(crate) fn formula_cost(formulas: &[&Formula]) -> usize {
    (formulas
        .iter()
        .map(|f| f.instruction_count())
        .sum::<usize>()
        / 16)
        .max(1)
}

impl Curve for Parametric {
    fn evaluation_cost(&self) -> usize {
        formula_cost(&[&self.x, &self.y, &self.z])
    }

    fn domain(&self) -> (f64, f64) {
        (self.t0, self.t1)
    }

    fn eval(&self, t: f64) -> CurvePoint {
        point_from_jets(
            self.x.eval(t),
            self.y.eval(t),
            self.z.eval(t),
            Vec3::zeros(),
        )
    }

    fn position(&self, t: f64) -> Vec3 {
        Vec3::new(self.x.value(t), self.y.value(t), self.z.value(t))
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
        "parametric"
    }

    fn parameter_name(&self) -> &'static str {
        VAR
    }

    fn diagnose(&self, t: f64) -> Option<String> {
        diagnose_fields(&[("x", &self.x), ("y", &self.y), ("z", &self.z)], t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: &Vec3, b: &Vec3) -> f64 {
        (a - b).norm() / (1.0 + b.norm())
    }

    #[test]
    fn derivatives_match_closed_form_and_finite_differences() {
        // A helix with a varying pitch: closed forms written out by hand.
        let c =
            Parametric::new("0.2 + 0.1*cos(2*t)", "0.1*sin(2*t)", "0.05*t^2", -1.0, 2.0).unwrap();
        for i in 0..=30 {
            let t = -1.0 + 3.0 * f64::from(i) / 30.0;
            let p = c.eval(t);
            let (s, co) = (2.0 * t).sin_cos();
            let want = CurvePoint {
                p: Vec3::new(0.2 + 0.1 * co, 0.1 * s, 0.05 * t * t),
                d1: Vec3::new(-0.2 * s, 0.2 * co, 0.1 * t),
                d2: Vec3::new(-0.4 * co, -0.4 * s, 0.1),
                d3: Vec3::new(0.8 * s, -0.8 * co, 0.0),
            };
            assert!(
                rel(&p.p, &want.p) < 1e-15 && rel(&p.d1, &want.d1) < 1e-15,
                "t = {t}"
            );
            assert!(
                rel(&p.d2, &want.d2) < 1e-15 && rel(&p.d3, &want.d3) < 1e-15,
                "t = {t}"
            );
            // Central differences: of the position for C', of C' for C'', of C'' for C'''.
            let h = 1e-5;
            let (a, b) = (c.eval(t - h), c.eval(t + h));
            let fd1 = (c.position(t + h) - c.position(t - h)) / (2.0 * h);
            assert!(rel(&fd1, &p.d1) < 1e-9, "d1 at {t}");
            assert!(rel(&((b.d1 - a.d1) / (2.0 * h)), &p.d2) < 1e-9, "d2 at {t}");
            assert!(rel(&((b.d2 - a.d2) / (2.0 * h)), &p.d3) < 1e-9, "d3 at {t}");
            assert_eq!(c.position(t), p.p);
        }
        assert_eq!(c.domain(), (-1.0, 2.0));
        assert_eq!(c.kind(), "parametric");
        assert_eq!(c.continuity(), Continuity::C2);
    }

    #[test]
    fn errors_name_the_field() {
        let e = Parametric::new("t", "sine(t)", "0", 0.0, 1.0).unwrap_err();
        assert_eq!(e.field(), "y");
        let s = e.to_string();
        assert!(
            s.starts_with(
                "y: unknown function 'sine' at column 1 (did you mean 'sin'?), near \"<here>sine(t)\"; known: sin, cos"
            ),
            "{s}"
        );
        let e = Parametric::new("t", "0", "t +", 0.0, 1.0).unwrap_err();
        assert!(
            e.to_string().starts_with("z: unexpected end of formula"),
            "{e}"
        );
        let e = Parametric::new("u", "0", "0", 0.0, 1.0).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("x: unknown variable 'u' at column 1; the only variable is 't'"),
            "{e}"
        );
        for (t0, t1) in [
            (1.0, 1.0),
            (1.0, 0.0),
            (f64::NAN, 1.0),
            (0.0, f64::INFINITY),
        ] {
            let e = Parametric::new("t", "0", "0", t0, t1).unwrap_err();
            assert_eq!(e.field(), "t");
            assert!(
                e.to_string()
                    .contains("the domain must be finite with t0 < t1"),
                "{e}"
            );
        }
    }

    #[test]
    fn diagnose_names_the_field_and_the_operation() {
        let c = Parametric::new("t", "0.1*ln(t)", "sqrt(t - 1)", 0.0, 2.0).unwrap();
        assert!(!c.eval(0.0).is_finite());
        assert_eq!(
            c.diagnose(0.0).unwrap(),
            "ln of a non-positive number (0) in y = \"0.1*ln(t)\""
        );
        assert_eq!(
            c.diagnose(0.75).unwrap(),
            "sqrt of a negative number (-0.25) in z = \"sqrt(t - 1)\""
        );
        assert_eq!(c.diagnose(1.5), None);
        let e = c.check(0.75).unwrap_err();
        assert_eq!(
            e.to_string(),
            "z: sqrt of a negative number (-0.25) at t = 0.75"
        );
        assert_eq!(c.check(1.5).unwrap(), c.eval(1.5));
    }

    #[test]
    fn non_smooth_formulas_are_reported_c0() {
        let c = Parametric::new("t", "abs(t - 0.5)", "0", 0.0, 1.0).unwrap();
        assert_eq!(c.continuity(), Continuity::C0);
    }
}
