//! C2 spline of spherical coordinates about a centre (paper 5.4 (b)).

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is deliberate: it also rejects NaN"
)]

use super::curve::{Curve, CurvePoint};
use super::error::{PathError, check_point, fmt_point};
use super::spline::{EndCondition, Knots, MomentSpline, check_end, knot_vector};
use crate::math::{Vec3, sin_cos};
use std::f64::consts::{PI, TAU};

/// Waypoints closer than this to the centre are rejected, m.
const MIN_RHO: f64 = 1e-9;
/// Waypoints whose horizontal distance from the centre is below this fraction of ρ
/// sit at a pole (φ undefined) and are rejected.
const MIN_POLE: f64 = 1e-9;

/// A curve through waypoints whose spherical coordinates about a centre c are C2
/// cubic splines (moment form, the knots of [`Knots`] computed from the Cartesian
/// waypoints): ρ(u) the distance, φ(u) the azimuth from +x toward +y (unwrapped so
/// consecutive waypoints differ by at most π), θ(u) the elevation above the
/// horizontal plane through c. The curve is
/// x = cx + ρ cos θ cos φ, y = cy + ρ cos θ sin φ, z = cz + ρ sin θ,
/// with C', C'', C''' by the chain rule (exact, third order). Continuity C2.
///
/// End conditions apply to the spherical coordinates, not to the Cartesian curve:
/// "natural" means ρ'' = φ'' = θ'' = 0 at the ends, so the Cartesian C'' there is in
/// general not zero (it holds the centripetal terms of the motion about c). Clamped
/// end tangents are Cartesian dC/du; they are converted to (ρ', φ', θ') by
/// ρ' = C'·e_ρ, φ' = C'·e_φ / (ρ cos θ), θ' = C'·e_θ / ρ.
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalSpline {
    center: Vec3,
    /// Spline of (ρ, φ, θ) in (m, rad, rad).
    s: MomentSpline,
}

/// A scalar with its first three derivatives (forward-mode, order 3).
#[derive(Clone, Copy, Debug)]
struct Jet([f64; 4]);

impl Jet {
    fn mul(self, o: Jet) -> Jet {
        let (a, b) = (self.0, o.0);
        Jet([
            a[0] * b[0],
            a[1] * b[0] + a[0] * b[1],
            a[2] * b[0] + 2.0 * a[1] * b[1] + a[0] * b[2],
            a[3] * b[0] + 3.0 * a[2] * b[1] + 3.0 * a[1] * b[2] + a[0] * b[3],
        ])
    }
    /// (cos g, sin g) with derivatives by the chain rule.
    fn cos_sin(self) -> (Jet, Jet) {
        let [g, g1, g2, g3] = self.0;
        let (s, c) = sin_cos(g);
        let cos = Jet([
            c,
            -s * g1,
            -c * g1 * g1 - s * g2,
            s * g1 * g1 * g1 - 3.0 * c * g1 * g2 - s * g3,
        ]);
        let sin = Jet([
            s,
            c * g1,
            -s * g1 * g1 + c * g2,
            -c * g1 * g1 * g1 - 3.0 * s * g1 * g2 + c * g3,
        ]);
        (cos, sin)
    }
}

impl SphericalSpline {
    /// The spline through `points` (Cartesian, m) in spherical coordinates about
    /// `center` (m).
    ///
    /// # Errors
    /// Fewer than 2 points, a non-finite value, repeated consecutive points, a point
    /// at the centre or at a pole (straight above or below the centre, where φ is
    /// undefined).
    pub fn new(
        center: Vec3,
        points: Vec<Vec3>,
        knots: Knots,
        end: EndCondition,
    ) -> Result<SphericalSpline, PathError> {
        check_point("center", &center)?;
        let t = knot_vector(&points, knots)?;
        check_end(&end)?;
        let mut sph = Vec::with_capacity(points.len());
        let mut prev_phi = 0.0;
        for (i, p) in points.iter().enumerate() {
            let d = p - center;
            let rho = d.norm();
            if !(rho >= MIN_RHO) {
                return Err(PathError::invalid(
                    format!("points[{i}]"),
                    fmt_point(p),
                    format!(
                        "a waypoint must not sit at the centre {} (ρ = 0: direction undefined)",
                        fmt_point(&center)
                    ),
                ));
            }
            let horiz = d.x.hypot(d.y);
            if !(horiz > MIN_POLE * rho) {
                return Err(PathError::invalid(
                    format!("points[{i}]"),
                    fmt_point(p),
                    "a waypoint must not sit straight above or below the centre (a pole: azimuth φ undefined)",
                ));
            }
            let raw = d.y.atan2(d.x);
            let phi = if i == 0 {
                raw
            } else {
                // Unwrap: shift by a multiple of 2π to the nearest of prev_phi.
                let mut dphi = (raw - prev_phi) % TAU;
                if dphi > PI {
                    dphi -= TAU;
                } else if dphi <= -PI {
                    dphi += TAU;
                }
                prev_phi + dphi
            };
            prev_phi = phi;
            sph.push(Vec3::new(rho, phi, d.z.atan2(horiz)));
        }
        let slopes = match end {
            EndCondition::Natural => None,
            EndCondition::Clamped { start, end } => {
                let n = sph.len() - 1;
                Some((
                    to_spherical_rate(&sph[0], &start),
                    to_spherical_rate(&sph[n], &end),
                ))
            }
        };
        Ok(SphericalSpline {
            center,
            s: MomentSpline::new(t, sph, slopes),
        })
    }

    /// The centre, m.
    #[must_use]
    pub fn center(&self) -> Vec3 {
        self.center
    }

    /// The knots (parameter of each waypoint), m.
    #[must_use]
    pub fn knots(&self) -> &[f64] {
        &self.s.t
    }

    /// (ρ, φ, θ) of each waypoint (m, rad unwrapped, rad).
    #[must_use]
    pub fn spherical_points(&self) -> &[Vec3] {
        &self.s.y
    }

    fn map(&self, q: [Vec3; 4]) -> CurvePoint {
        let rho = Jet([q[0].x, q[1].x, q[2].x, q[3].x]);
        let phi = Jet([q[0].y, q[1].y, q[2].y, q[3].y]);
        let th = Jet([q[0].z, q[1].z, q[2].z, q[3].z]);
        let (cp, sp) = phi.cos_sin();
        let (ct, st) = th.cos_sin();
        let rc = rho.mul(ct);
        let x = rc.mul(cp).0;
        let y = rc.mul(sp).0;
        let z = rho.mul(st).0;
        CurvePoint {
            p: self.center + Vec3::new(x[0], y[0], z[0]),
            d1: Vec3::new(x[1], y[1], z[1]),
            d2: Vec3::new(x[2], y[2], z[2]),
            d3: Vec3::new(x[3], y[3], z[3]),
        }
    }

    #[cfg(test)]
    fn eval_piece(&self, i: usize, u: f64) -> CurvePoint {
        self.map(self.s.eval_piece(i, u))
    }
}

/// (ρ', φ', θ') from a Cartesian velocity v at spherical point (ρ, φ, θ).
fn to_spherical_rate(q: &Vec3, v: &Vec3) -> Vec3 {
    let (rho, phi, th) = (q.x, q.y, q.z);
    let (sp, cp) = sin_cos(phi);
    let (st, ct) = sin_cos(th);
    let e_rho = Vec3::new(ct * cp, ct * sp, st);
    let e_phi = Vec3::new(-sp, cp, 0.0);
    let e_th = Vec3::new(-st * cp, -st * sp, ct);
    Vec3::new(
        v.dot(&e_rho),
        v.dot(&e_phi) / (rho * ct),
        v.dot(&e_th) / rho,
    )
}

impl Curve for SphericalSpline {
    fn domain(&self) -> (f64, f64) {
        (0.0, *self.s.t.last().unwrap_or(&0.0))
    }

    fn eval(&self, u: f64) -> CurvePoint {
        self.map(self.s.eval(u))
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.s.interior_knots()
    }

    fn kind(&self) -> &'static str {
        "spherical-spline"
    }
}

#[cfg(test)]
#[allow(
    clippy::needless_range_loop,
    reason = "knot loops compare pieces i-1 and i"
)]
mod tests {
    use super::*;

    fn waypoints() -> Vec<Vec3> {
        // Winds 7.2 rad around the centre in azimuth (crosses φ = ±π once).
        (0..9)
            .map(|i| {
                let a = 0.9 * f64::from(i);
                Vec3::new(
                    0.2 + 0.1 * a.cos(),
                    0.1 + 0.1 * a.sin(),
                    0.1 + 0.02 * f64::from(i),
                )
            })
            .collect()
    }
    const C: Vec3 = Vec3::new(0.2, 0.1, 0.05);

    #[test]
    fn interpolates_is_c2_and_meets_end_conditions() {
        let clamped = EndCondition::Clamped {
            start: Vec3::new(0.0, 1.0, 0.2),
            end: Vec3::new(-0.5, 0.5, 0.0),
        };
        for knots in [Knots::Uniform, Knots::Chord, Knots::Centripetal] {
            for end in [EndCondition::Natural, clamped] {
                let s = SphericalSpline::new(C, waypoints(), knots, end).unwrap();
                let t = s.knots().to_vec();
                for (i, p) in waypoints().iter().enumerate() {
                    assert!((s.eval(t[i]).p - p).norm() < 1e-12, "waypoint {i}");
                }
                for i in 1..t.len() - 1 {
                    let (l, r) = (s.eval_piece(i - 1, t[i]), s.eval_piece(i, t[i]));
                    assert!((l.d1 - r.d1).norm() < 1e-10, "C1 at {i}");
                    assert!(
                        (l.d2 - r.d2).norm() < 1e-8 * (1.0 + l.d2.norm()),
                        "C2 at {i}"
                    );
                }
                // φ unwrapped: consecutive waypoints differ by less than π.
                for w in s.spherical_points().windows(2) {
                    assert!((w[1].y - w[0].y).abs() < PI);
                }
                assert!((s.spherical_points()[8].y - 7.2).abs() < 1e-12);
                let (a, b) = s.domain();
                if let EndCondition::Clamped { start, end } = end {
                    assert!(
                        (s.eval(a).d1 - start).norm() < 1e-12
                            && (s.eval(b).d1 - end).norm() < 1e-12
                    );
                }
                // Finite differences of each derivative.
                crate::path::testing::assert_derivatives_match_differences(&s, 150, 1e-6, 1e-7, &t);
            }
        }
    }

    #[test]
    fn circle_about_the_centre_stays_on_it() {
        // Waypoints on a horizontal circle about the centre: ρ and θ constant, so the
        // spline's ρ, θ splines are constant and the curve stays on the circle exactly.
        let pts: Vec<Vec3> = (0..7)
            .map(|i| {
                C + Vec3::new((0.5 * f64::from(i)).cos(), (0.5 * f64::from(i)).sin(), 0.0) * 0.1
            })
            .collect();
        let s = SphericalSpline::new(C, pts, Knots::Uniform, EndCondition::Natural).unwrap();
        let (_, b) = s.domain();
        for k in 0..=100 {
            let p = s.eval(b * f64::from(k) / 100.0).p - C;
            assert!((p.norm() - 0.1).abs() < 1e-14 && p.z.abs() < 1e-15);
        }
    }

    #[test]
    fn errors() {
        let mut p = waypoints();
        p[4] = C;
        let e = SphericalSpline::new(C, p, Knots::Chord, EndCondition::Natural).unwrap_err();
        assert!(
            e.to_string().contains("points[4]") && e.to_string().contains("centre"),
            "{e}"
        );
        let mut p = waypoints();
        p[2] = C + Vec3::new(0.0, 0.0, 0.3);
        let e = SphericalSpline::new(C, p, Knots::Chord, EndCondition::Natural).unwrap_err();
        assert!(
            e.to_string().contains("points[2]") && e.to_string().contains("pole"),
            "{e}"
        );
        let mut p = waypoints();
        p[6] = p[5];
        let e = SphericalSpline::new(C, p, Knots::Chord, EndCondition::Natural).unwrap_err();
        assert!(matches!(e, PathError::RepeatedPoint { i: 5, j: 6, .. }));
        assert!(
            SphericalSpline::new(C, vec![Vec3::x()], Knots::Chord, EndCondition::Natural).is_err()
        );
    }
}
