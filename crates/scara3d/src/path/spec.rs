//! The job file's `[path]` table: [`PathSpec`].

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is deliberate: it also rejects NaN"
)]

use serde::Deserialize;

use super::arc::Arc;
use super::arclength::{DEFAULT_TOLERANCE, Path};
use super::bezier::Bezier;
use super::bezier_spline::BezierSpline;
use super::composite::Composite;
use super::curve::Curve;
use super::error::PathError;
use super::helix::Helix;
use super::line::Line;
use super::parametric::Parametric;
use super::spherical::Spherical;
use super::spherical_spline::SphericalSpline;
use super::spline::{CubicSpline, EndCondition, Knots};
use crate::math::{Num, Vec3, fixed};

/// The `[path]` table as written (before validation). Every key but `type` is
/// optional here; [`PathSpec::build`] checks which keys the type needs and allows.
///
/// One flat table with a `type` key; each type takes its own keys (below, with units).
/// Unknown keys are rejected by the TOML reader with the key, its line and column;
/// keys that exist but belong to another type are rejected with the list of keys the
/// type takes. Angles are radians; a key ending in `_deg` gives the same angle in
/// degrees (giving both is an error). Every table also takes an optional
/// `tolerance` (relative arc-length tolerance, default 1e-10) at the top level.
///
/// ```toml
/// [path]
/// type = "line"                    # from = [x, y, z], to = [x, y, z]   (m)
///
/// type = "arc"                     # through = [p0, p1, p2]: from p0 via p1 to p2
/// type = "arc"                     # center, normal, start (m), angle (rad, within one
///                                  # turn) or angle_deg (any, 720 = two turns):
///                                  # positive = counter-clockwise about normal
///
/// type = "helix"                   # center (axis point at the start height, m), radius (m),
///                                  # pitch (m per turn), turns, start_angle (rad within one
///                                  # turn, default 0) or start_angle_deg, axis (default
///                                  # [0, 0, 1])
///
/// type = "parametric"              # x, y, z = "formula in t" (m), t = [t0, t1]
/// type = "spherical"               # center (m), rho (m), phi, theta (rad) = "formula in t",
///                                  # t = [t0, t1]; x = cx + ρ cos θ cos φ, y = cy + ρ cos θ sin φ,
///                                  # z = cz + ρ sin θ (θ = elevation)
///
/// type = "bezier"                  # points = [p0, …, pn] (n ≥ 1), u_end (default 1; > 1 extrapolates)
///
/// type = "spline"                  # points (≥ 2), knots = "uniform" | "chord" (default) |
/// type = "bezier-spline"           # "centripetal", end = "natural" (default) | "clamped"
///                                  # with start_tangent, end_tangent (dC/du, u over the
///                                  # total chord length: a unit vector ≈ unit speed)
/// type = "spherical-spline"        # center, points, knots, end (+ tangents) as above
///
/// type = "composite"               # [[path.segments]] tables, each a path of any type
/// ```
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a path table with its type ([path], or one of a composite's [[path.segments]])"
)]
pub struct PathSpec {
    /// The path type: `line`, `arc`, `helix`, `parametric`, `spherical`, `bezier`,
    /// `spline`, `spherical-spline`, `bezier-spline` or `composite`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Relative arc-length tolerance (top-level table only), default 1e-10.
    pub tolerance: Option<f64>,
    /// line: start point, m.
    #[serde(default, deserialize_with = "crate::serde_arrays::option")]
    pub from: Option<[f64; 3]>,
    /// line: end point, m.
    #[serde(default, deserialize_with = "crate::serde_arrays::option")]
    pub to: Option<[f64; 3]>,
    /// arc: three points, start, via, end, m.
    #[serde(default, deserialize_with = "crate::serde_arrays::option_list")]
    pub through: Option<Vec<[f64; 3]>>,
    /// arc, helix, spherical, spherical-spline: centre, m.
    #[serde(default, deserialize_with = "crate::serde_arrays::option")]
    pub center: Option<[f64; 3]>,
    /// arc: plane normal (any length).
    #[serde(default, deserialize_with = "crate::serde_arrays::option")]
    pub normal: Option<[f64; 3]>,
    /// arc: start point, m.
    #[serde(default, deserialize_with = "crate::serde_arrays::option")]
    pub start: Option<[f64; 3]>,
    /// arc: swept angle, rad (positive = counter-clockwise about `normal`).
    pub angle: Option<f64>,
    /// arc: swept angle, degrees.
    pub angle_deg: Option<f64>,
    /// helix: radius, m.
    pub radius: Option<f64>,
    /// helix: rise per turn, m.
    pub pitch: Option<f64>,
    /// helix: number of turns (> 0).
    pub turns: Option<f64>,
    /// helix: start angle, rad (from the frame's e1, +x for the default axis).
    pub start_angle: Option<f64>,
    /// helix: start angle, degrees.
    pub start_angle_deg: Option<f64>,
    /// helix: axis direction, default `[0, 0, 1]`.
    #[serde(default, deserialize_with = "crate::serde_arrays::option")]
    pub axis: Option<[f64; 3]>,
    /// parametric: x(t) formula, m.
    pub x: Option<String>,
    /// parametric: y(t) formula, m.
    pub y: Option<String>,
    /// parametric: z(t) formula, m.
    pub z: Option<String>,
    /// parametric, spherical: parameter domain `[t0, t1]`.
    #[serde(default, deserialize_with = "crate::serde_arrays::option")]
    pub t: Option<[f64; 2]>,
    /// spherical: ρ(t) formula, m.
    pub rho: Option<String>,
    /// spherical: φ(t) formula (azimuth from +x toward +y), rad.
    pub phi: Option<String>,
    /// spherical: θ(t) formula (elevation), rad.
    pub theta: Option<String>,
    /// bezier: control points; splines: waypoints; m.
    #[serde(default, deserialize_with = "crate::serde_arrays::option_list")]
    pub points: Option<Vec<[f64; 3]>>,
    /// bezier: end of the domain (default 1; > 1 extrapolates).
    pub u_end: Option<f64>,
    /// splines: `"uniform"`, `"chord"` (default) or `"centripetal"`.
    pub knots: Option<String>,
    /// splines: `"natural"` (default) or `"clamped"`.
    pub end: Option<String>,
    /// splines, clamped: dC/du at the first waypoint.
    #[serde(default, deserialize_with = "crate::serde_arrays::option")]
    pub start_tangent: Option<[f64; 3]>,
    /// splines, clamped: dC/du at the last waypoint.
    #[serde(default, deserialize_with = "crate::serde_arrays::option")]
    pub end_tangent: Option<[f64; 3]>,
    /// composite: the segments, in order.
    pub segments: Option<Vec<PathSpec>>,
}

/// The keys each type takes (besides `type` and `tolerance`).
fn allowed(kind: &str) -> Option<&'static [&'static str]> {
    Some(match kind {
        "line" => &["from", "to"],
        "arc" => &["through", "center", "normal", "start", "angle", "angle_deg"],
        "helix" => &[
            "center",
            "radius",
            "pitch",
            "turns",
            "start_angle",
            "start_angle_deg",
            "axis",
        ],
        "parametric" => &["x", "y", "z", "t"],
        "spherical" => &["center", "rho", "phi", "theta", "t"],
        "bezier" => &["points", "u_end"],
        "spline" | "bezier-spline" => &["points", "knots", "end", "start_tangent", "end_tangent"],
        "spherical-spline" => &[
            "center",
            "points",
            "knots",
            "end",
            "start_tangent",
            "end_tangent",
        ],
        "composite" => &["segments"],
        _ => return None,
    })
}

/// The keys a path of type `kind` cannot do without (an arc has two forms, a clamped
/// spline needs its tangents: said by their own messages).
fn required(kind: &str) -> &'static [&'static str] {
    match kind {
        "line" => &["from", "to"],
        "helix" => &["center", "radius", "pitch", "turns"],
        "parametric" => &["x", "y", "z", "t"],
        "spherical" => &["center", "rho", "phi", "theta", "t"],
        "spherical-spline" => &["center", "points"],
        "bezier" | "spline" | "bezier-spline" => &["points"],
        "composite" => &["segments"],
        _ => &[],
    }
}

/// What a [`PathError::Missing`] of `key` says a `kind` needs: its required keys,
/// then the others it takes (`allowed`), a radian key and its `_deg` twin as one
/// (found by review: one list of all the keys read as if all were needed).
fn needs(kind: &str, key: &str, allowed: &[&str]) -> String {
    if matches!(key, "start_tangent" | "end_tangent") {
        return "start_tangent and end_tangent with end = \"clamped\"".into();
    }
    let req = required(kind);
    let and = |names: &[&str]| match names {
        [] => String::new(),
        [one] => (*one).to_string(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    };
    let optional: Vec<String> = allowed
        .iter()
        .filter(|k| !req.contains(k) && !k.ends_with("_deg"))
        .map(|k| {
            let twin = format!("{k}_deg");
            if allowed.contains(&twin.as_str()) {
                format!("{k} or {twin}")
            } else {
                (*k).to_string()
            }
        })
        .collect();
    let mut text = and(req);
    if !optional.is_empty() {
        text.push_str(&format!(" (optional: {})", optional.join(", ")));
    }
    text
}

fn v3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

impl PathSpec {
    /// The keys that are set, in declaration order (without `type`).
    fn set_keys(&self) -> Vec<&'static str> {
        let mut k = Vec::new();
        let mut add = |name: &'static str, set: bool| {
            if set {
                k.push(name);
            }
        };
        add("tolerance", self.tolerance.is_some());
        add("from", self.from.is_some());
        add("to", self.to.is_some());
        add("through", self.through.is_some());
        add("center", self.center.is_some());
        add("normal", self.normal.is_some());
        add("start", self.start.is_some());
        add("angle", self.angle.is_some());
        add("angle_deg", self.angle_deg.is_some());
        add("radius", self.radius.is_some());
        add("pitch", self.pitch.is_some());
        add("turns", self.turns.is_some());
        add("start_angle", self.start_angle.is_some());
        add("start_angle_deg", self.start_angle_deg.is_some());
        add("axis", self.axis.is_some());
        add("x", self.x.is_some());
        add("y", self.y.is_some());
        add("z", self.z.is_some());
        add("t", self.t.is_some());
        add("rho", self.rho.is_some());
        add("phi", self.phi.is_some());
        add("theta", self.theta.is_some());
        add("points", self.points.is_some());
        add("u_end", self.u_end.is_some());
        add("knots", self.knots.is_some());
        add("end", self.end.is_some());
        add("start_tangent", self.start_tangent.is_some());
        add("end_tangent", self.end_tangent.is_some());
        add("segments", self.segments.is_some());
        k
    }

    /// Validates the table and builds the path with its arc-length table (tolerance
    /// from `tolerance`, default [`DEFAULT_TOLERANCE`]).
    ///
    /// # Errors
    /// Any [`PathError`], naming the field as `path.<key>` (or
    /// `path.segments[i].<key>`).
    pub fn build(&self) -> Result<Path, PathError> {
        let curve = self.build_curve()?;
        let tol = self.tolerance.unwrap_or(DEFAULT_TOLERANCE);
        Path::new(curve, tol).map_err(|e| e.prefixed("path."))
    }

    /// Validates the table and builds the curve only (no arc-length table).
    ///
    /// # Errors
    /// Any [`PathError`], naming the field as `path.<key>`.
    pub fn build_curve(&self) -> Result<Box<dyn Curve>, PathError> {
        if let Some(t) = self.tolerance
            && !(1e-14..=0.1).contains(&t)
        {
            return Err(PathError::BadTolerance {
                field: "path.tolerance".into(),
                value: t,
            });
        }
        self.curve_at("path.", true)
    }

    fn curve_at(&self, prefix: &str, top: bool) -> Result<Box<dyn Curve>, PathError> {
        let kind = self.kind.as_str();
        let Some(keys) = allowed(kind) else {
            return Err(PathError::UnknownType {
                field: format!("{prefix}type"),
                value: self.kind.clone(),
            });
        };
        for key in self.set_keys() {
            if key == "tolerance" {
                if top {
                    continue;
                }
                return Err(PathError::invalid(
                    format!("{prefix}tolerance"),
                    self.tolerance
                        .map_or_else(String::new, |t| crate::math::Num(t).to_string()),
                    "set tolerance on the top-level [path] table, not on a segment",
                ));
            }
            if !keys.contains(&key) {
                return Err(PathError::NotForType {
                    field: format!("{prefix}{key}"),
                    kind: kind.into(),
                    allowed: keys.join(", "),
                });
            }
        }
        let missing = |key: &str| PathError::Missing {
            field: format!("{prefix}{key}"),
            kind: kind.into(),
            needs: needs(kind, key, keys),
        };
        let req3 = |v: Option<[f64; 3]>, key: &str| v.map(v3).ok_or_else(|| missing(key));
        let reqf = |v: Option<f64>, key: &str| v.ok_or_else(|| missing(key));
        let reqs = |v: &Option<String>, key: &str| v.clone().ok_or_else(|| missing(key));
        let deg =
            |rad: Option<f64>, degv: Option<f64>, key: &str| -> Result<Option<f64>, PathError> {
                match (rad, degv) {
                    (Some(_), Some(_)) => Err(PathError::DegConflict {
                        field: format!("{prefix}{key}"),
                    }),
                    (Some(r), None) => Ok(Some(r)),
                    (None, Some(d)) => Ok(Some(d.to_radians())),
                    (None, None) => Ok(None),
                }
            };
        // An angle in radians beyond one turn: degrees under the radian key
        // (`angle = 90` planned 14.3 turns of circle; `start_angle = 90` started
        // at 59°), found by review. Under the `_deg` key any value stands.
        let within_a_turn = |v: Option<f64>, key: &str, what: &str, more: &str| match v {
            Some(a) if a.is_finite() && a.abs() > std::f64::consts::TAU => Err(PathError::invalid(
                format!("{prefix}{key}"),
                format!(
                    "{} rad ({} turns)",
                    Num(a),
                    fixed(a / std::f64::consts::TAU, 2)
                ),
                format!(
                    "{what} in radians lies within one turn (|{key}| <= 6.283185 rad); degrees go under {key}_deg{more}"
                ),
            )),
            _ => Ok(()),
        };
        // (With the `_deg` twin given too, the conflict is the error, below.)
        within_a_turn(
            self.angle.filter(|_| self.angle_deg.is_none()),
            "angle",
            "an arc's angle",
            " (angle_deg = 720 for two turns; several turns are also a helix with pitch = 0)",
        )?;
        within_a_turn(
            self.start_angle.filter(|_| self.start_angle_deg.is_none()),
            "start_angle",
            "a start angle",
            "",
        )?;
        let pre = |e: PathError| e.prefixed(prefix);
        let curve: Box<dyn Curve> = match kind {
            "line" => {
                Box::new(Line::new(req3(self.from, "from")?, req3(self.to, "to")?).map_err(pre)?)
            }
            "arc" => {
                let angle = deg(self.angle, self.angle_deg, "angle")?;
                if let Some(t) = &self.through {
                    let other = [
                        ("center", self.center.is_some()),
                        ("normal", self.normal.is_some()),
                        ("start", self.start.is_some()),
                        ("angle", angle.is_some()),
                    ];
                    if let Some((key, _)) = other.iter().find(|(_, set)| *set) {
                        return Err(PathError::invalid(
                            format!("{prefix}{key}"),
                            "given with through",
                            "an arc is either through = [p0, p1, p2], or center, normal, start and angle; not both",
                        ));
                    }
                    if t.len() != 3 {
                        return Err(PathError::invalid(
                            format!("{prefix}through"),
                            format!("{} points", t.len()),
                            "exactly 3 points [start, via, end] (m)",
                        ));
                    }
                    Box::new(Arc::through(v3(t[0]), v3(t[1]), v3(t[2])).map_err(pre)?)
                } else {
                    let (Some(c), Some(n), Some(s), Some(a)) =
                        (self.center, self.normal, self.start, angle)
                    else {
                        let key = if self.center.is_none() {
                            "center"
                        } else if self.normal.is_none() {
                            "normal"
                        } else if self.start.is_none() {
                            "start"
                        } else {
                            "angle"
                        };
                        return Err(PathError::Missing {
                            field: format!("{prefix}{key}"),
                            kind: "arc".into(),
                            needs: "through = [p0, p1, p2], or center, normal, start and angle (or angle_deg)".into(),
                        });
                    };
                    Box::new(Arc::from_center(v3(c), v3(n), v3(s), a).map_err(pre)?)
                }
            }
            "helix" => {
                let start =
                    deg(self.start_angle, self.start_angle_deg, "start_angle")?.unwrap_or(0.0);
                Box::new(
                    Helix::new(
                        req3(self.center, "center")?,
                        reqf(self.radius, "radius")?,
                        reqf(self.pitch, "pitch")?,
                        reqf(self.turns, "turns")?,
                        start,
                        self.axis.map_or_else(Vec3::z, v3),
                    )
                    .map_err(pre)?,
                )
            }
            "parametric" => {
                let (x, y, z) = (
                    reqs(&self.x, "x")?,
                    reqs(&self.y, "y")?,
                    reqs(&self.z, "z")?,
                );
                let t = self.t.ok_or_else(|| missing("t"))?;
                Box::new(Parametric::new(&x, &y, &z, t[0], t[1]).map_err(|e| pre(e.into()))?)
            }
            "spherical" => {
                let c = req3(self.center, "center")?;
                let (r, p, th) = (
                    reqs(&self.rho, "rho")?,
                    reqs(&self.phi, "phi")?,
                    reqs(&self.theta, "theta")?,
                );
                let t = self.t.ok_or_else(|| missing("t"))?;
                Box::new(Spherical::new(c, &r, &p, &th, t[0], t[1]).map_err(|e| pre(e.into()))?)
            }
            "bezier" => {
                let pts = self.points.as_ref().ok_or_else(|| missing("points"))?;
                Box::new(
                    Bezier::new(
                        pts.iter().copied().map(v3).collect(),
                        self.u_end.unwrap_or(1.0),
                    )
                    .map_err(pre)?,
                )
            }
            "spline" | "bezier-spline" | "spherical-spline" => {
                let pts: Vec<Vec3> = self
                    .points
                    .as_ref()
                    .ok_or_else(|| missing("points"))?
                    .iter()
                    .copied()
                    .map(v3)
                    .collect();
                let knots = match self.knots.as_deref() {
                    None | Some("chord") => Knots::Chord,
                    Some("uniform") => Knots::Uniform,
                    Some("centripetal") => Knots::Centripetal,
                    Some(other) => {
                        return Err(PathError::invalid(
                            format!("{prefix}knots"),
                            format!("\"{other}\""),
                            "one of \"uniform\", \"chord\", \"centripetal\"",
                        ));
                    }
                };
                let end = match self.end.as_deref() {
                    None | Some("natural") => {
                        if let Some(key) = [
                            ("start_tangent", self.start_tangent),
                            ("end_tangent", self.end_tangent),
                        ]
                        .iter()
                        .find_map(|(k, v)| v.map(|_| *k))
                        {
                            return Err(PathError::invalid(
                                format!("{prefix}{key}"),
                                "given",
                                "end tangents are used only with end = \"clamped\"",
                            ));
                        }
                        EndCondition::Natural
                    }
                    Some("clamped") => EndCondition::Clamped {
                        start: req3(self.start_tangent, "start_tangent")?,
                        end: req3(self.end_tangent, "end_tangent")?,
                    },
                    Some(other) => {
                        return Err(PathError::invalid(
                            format!("{prefix}end"),
                            format!("\"{other}\""),
                            "\"natural\" or \"clamped\" (with start_tangent and end_tangent)",
                        ));
                    }
                };
                match kind {
                    "spline" => Box::new(CubicSpline::new(pts, knots, end).map_err(pre)?),
                    "bezier-spline" => Box::new(BezierSpline::new(pts, knots, end).map_err(pre)?),
                    _ => Box::new(
                        SphericalSpline::new(req3(self.center, "center")?, pts, knots, end)
                            .map_err(pre)?,
                    ),
                }
            }
            _ => {
                // "composite"
                let segs = self.segments.as_ref().ok_or_else(|| missing("segments"))?;
                let mut curves = Vec::with_capacity(segs.len());
                for (i, s) in segs.iter().enumerate() {
                    let field = format!("{prefix}segments[{i}]");
                    curves.push(
                        s.curve_at(&format!("{field}."), false)
                            .map_err(|e| e.in_segment(&field))?,
                    );
                }
                Box::new(Composite::new(curves).map_err(pre)?)
            }
        };
        Ok(curve)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::{Continuity, MAX_TABLE_INTERVALS};
    use std::f64::consts::{PI, TAU};

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Wrapper {
        path: PathSpec,
    }

    fn parse(text: &str) -> Result<PathSpec, String> {
        toml::from_str::<Wrapper>(text)
            .map(|w| w.path)
            .map_err(|e| e.to_string())
    }

    fn build(text: &str) -> Result<Path, String> {
        parse(text)?.build().map_err(|e| e.to_string())
    }

    /// A missing key's message names the keys the type needs, then the optional
    /// ones (found by review: one list of every key read as if all were needed).
    #[test]
    fn a_missing_key_says_what_is_needed_and_what_is_optional() {
        let e = build("[path]\ntype = \"helix\"\ncenter = [0, 0.3, 0]\npitch = 0.01\nturns = 1\n")
            .unwrap_err();
        assert_eq!(
            e,
            "path.radius is missing: a path of type \"helix\" needs center, radius, pitch and turns (optional: start_angle or start_angle_deg, axis)"
        );
        let e = build("[path]\ntype = \"line\"\nfrom = [0, 0.3, 0]\n").unwrap_err();
        assert_eq!(
            e,
            "path.to is missing: a path of type \"line\" needs from and to"
        );
        let e = build("[path]\ntype = \"bezier\"\n").unwrap_err();
        assert_eq!(
            e,
            "path.points is missing: a path of type \"bezier\" needs points (optional: u_end)"
        );
        let e = build(
            "[path]\ntype = \"spline\"\npoints = [[0.2, 0, 0], [0.3, 0, 0], [0.3, 0.1, 0]]\nend = \"clamped\"\n",
        )
        .unwrap_err();
        assert!(
            e.ends_with("needs start_tangent and end_tangent with end = \"clamped\""),
            "{e}"
        );
    }

    /// The arc-length table of a costly formula gets fewer intervals (found by
    /// review: 100 terms of `t^t` beside a fast ripple took 42 s to be refused at
    /// 131072 intervals; now a budget of MAX_TABLE_INTERVALS over the formula's cost);
    /// the same ripple alone keeps the whole budget, and a costly formula that needs
    /// few intervals still builds, to the same length as its short form.
    #[test]
    fn a_costly_formula_gets_a_smaller_table_budget() {
        let job = |x: &str| {
            format!(
                "[path]\ntype = \"parametric\"\nx = \"{x}\"\ny = \"0.35\"\nz = \"0.1\"\nt = [1, 2]\n"
            )
        };
        let pad = format!("1e-12*({})", vec!["t^t"; 100].join("+"));
        let ripple = "0.05*t+1e-5*sin(1e5*t)";
        let e = build(&job(&format!("{ripple}+{pad}"))).unwrap_err();
        assert!(
            e.contains("the budget for formulas as long as these"),
            "{e}"
        );
        let e = build(&job(ripple)).unwrap_err();
        assert!(
            e.contains(&format!("more than {MAX_TABLE_INTERVALS} intervals")),
            "{e}"
        );
        assert!(!e.contains("budget"), "{e}");
        let slow = build(&job(&format!("0.05*t+{pad}"))).unwrap();
        let plain = build(&job("0.05*t")).unwrap();
        // A straight line along x, monotone: its length is x(2) − x(1), 0.05 plus
        // 100 · 1e-12 · (2² − 1¹) = 3e-10 for the padding (closed form).
        assert!((plain.length() - 0.05).abs() < 1e-15, "{}", plain.length());
        assert!(
            (slow.length() - (0.05 + 3e-10)).abs() < 1e-15,
            "{}",
            slow.length()
        );
    }

    #[test]
    fn every_example_path_builds() {
        #[derive(Deserialize)]
        struct Job {
            path: PathSpec,
        }
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().and_then(|e| e.to_str()) != Some("toml") {
                continue;
            }
            let job: Job = toml::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
            let path = job
                .path
                .build()
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            assert_eq!(path.kind(), job.path.kind, "{}", p.display());
            assert!(path.length() > 0.0);
            n += 1;
        }
        assert!(n >= 10, "only {n} examples found");
    }

    #[test]
    fn every_type_with_closed_form_lengths() {
        let p = build("[path]\ntype = \"line\"\nfrom = [0, 0, 0]\nto = [0.3, 0.4, 0]\n").unwrap();
        assert!((p.length() - 0.5).abs() < 1e-15);
        let p = build(
            "[path]\ntype = \"arc\"\ncenter = [0.1, 0, 0]\nnormal = [0, 0, 1]\nstart = [0.3, 0, 0]\nangle_deg = 90\n",
        )
        .unwrap();
        assert!((p.length() - 0.2 * PI / 2.0).abs() < 1e-12);
        let p = build("[path]\ntype = \"helix\"\ncenter = [0, 0.3, 0]\nradius = 0.05\npitch = 0.02\nturns = 3\nstart_angle_deg = 45\n")
            .unwrap();
        assert!((p.length() - 3.0 * ((TAU * 0.05f64).powi(2) + 4e-4).sqrt()).abs() < 1e-11);
        assert!(
            (p.eval(0.0).p
                - Vec3::new(0.05 * (PI / 4.0).cos(), 0.3 + 0.05 * (PI / 4.0).sin(), 0.0))
            .norm()
                < 1e-15
        );
        // Parametric parabola x = t, y = t², length closed form.
        let p = build("[path]\ntype = \"parametric\"\nx = \"t\"\ny = \"t^2\"\nz = \"0.1\"\nt = [0, 1]\ntolerance = 1e-12\n").unwrap();
        let exact = 0.5 * 5f64.sqrt() + 2f64.asinh() / 4.0;
        assert!((p.length() - exact).abs() < 1e-12 * exact);
        // Spherical circle: rho = 0.2, phi = t, theta = 0.
        let p = build("[path]\ntype = \"spherical\"\ncenter = [0, 0, 0.1]\nrho = \"0.2\"\nphi = \"t\"\ntheta = \"0\"\nt = [0, 3]\n").unwrap();
        assert!((p.length() - 0.6).abs() < 1e-12);
        let p =
            build("[path]\ntype = \"bezier\"\npoints = [[0, 0, 0], [0.1, 0, 0]]\nu_end = 2.0\n")
                .unwrap();
        assert!((p.length() - 0.2).abs() < 1e-15);
        for kind in ["spline", "bezier-spline", "spherical-spline"] {
            let text = format!(
                "[path]\ntype = \"{kind}\"\n{}points = [[0.3, 0, 0], [0.2, 0.2, 0.1], [0, 0.3, 0]]\nknots = \"centripetal\"\nend = \"clamped\"\nstart_tangent = [0, 1, 0]\nend_tangent = [-1, 0, 0]\n",
                if kind == "spherical-spline" {
                    "center = [0, 0, 0]\n"
                } else {
                    ""
                }
            );
            let p = build(&text).unwrap();
            assert_eq!(p.kind(), kind);
            assert_eq!(p.curve().breakpoints().len(), 1);
        }
        let p = build(
            "[path]\ntype = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [0, 0, 0]\nto = [0.1, 0, 0]\n[[path.segments]]\ntype = \"line\"\nfrom = [0.1, 0, 0]\nto = [0.1, 0.2, 0]\n",
        )
        .unwrap();
        assert!((p.length() - 0.3).abs() < 1e-15);
        assert_eq!(p.continuity(), Continuity::C0);
    }

    #[test]
    fn unknown_key_keeps_its_line_and_column() {
        let e = parse("[path]\ntype = \"line\"\nfrom = [0, 0, 0]\nradiuss = 3\nto = [1, 0, 0]\n")
            .unwrap_err();
        assert!(e.contains("radiuss") && e.contains("line 4"), "{e}");
        // Inside a segment too.
        let e = parse(
            "[path]\ntype = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrm = [0, 0, 0]\n",
        )
        .unwrap_err();
        assert!(e.contains("frm") && e.contains("line 5"), "{e}");
        // A wrong-length point is located as well.
        let e = parse("[path]\ntype = \"line\"\nfrom = [0, 0]\nto = [1, 0, 0]\n").unwrap_err();
        assert!(e.contains("line 3"), "{e}");
    }

    #[test]
    fn errors_name_the_field() {
        let cases: &[(&str, &str)] = &[
            (
                "type = \"line\"\nfrom = [0, 0, 0]\nto = [1, 0, 0]\nradius = 1\n",
                "path.radius is not a key of type \"line\"; line takes from, to",
            ),
            ("type = \"line\"\nfrom = [0, 0, 0]\n", "path.to is missing"),
            (
                "type = \"lines\"\n",
                "path.type = \"lines\" is not a path type",
            ),
            (
                "type = \"line\"\nfrom = [0, 0, 0]\nto = [0, 0, 0]\n",
                "zero length",
            ),
            (
                "type = \"arc\"\ncenter = [0, 0, 0]\nnormal = [0, 0, 1]\nstart = [1, 0, 0]\nangle = 1\nangle_deg = 57\n",
                "path.angle and path.angle_deg both given",
            ),
            (
                "type = \"helix\"\ncenter = [0, 0, 0]\nradius = 1\npitch = 0\nturns = 1\nstart_angle = 0\nstart_angle_deg = 0\n",
                "path.start_angle and path.start_angle_deg",
            ),
            (
                "type = \"arc\"\nthrough = [[0, 0, 0], [1, 0, 0]]\n",
                "path.through",
            ),
            // Degrees under a radian key.
            (
                "type = \"arc\"\ncenter = [0, 0, 0]\nnormal = [0, 0, 1]\nstart = [1, 0, 0]\nangle = 90\n",
                "path.angle = 90 rad (14.32 turns): an arc's angle in radians lies within one turn (|angle| <= 6.283185 rad); degrees go under angle_deg (angle_deg = 720 for two turns; several turns are also a helix with pitch = 0)",
            ),
            (
                "type = \"arc\"\ncenter = [0, 0, 0]\nnormal = [0, 0, 1]\nstart = [1, 0, 0]\nangle = -7\n",
                "path.angle = -7 rad (-1.11 turns)",
            ),
            // Both keys: the conflict, not the turn.
            (
                "type = \"arc\"\ncenter = [0, 0, 0]\nnormal = [0, 0, 1]\nstart = [1, 0, 0]\nangle = 90\nangle_deg = 90\n",
                "path.angle and path.angle_deg both given",
            ),
            (
                "type = \"helix\"\ncenter = [0, 0, 0]\nradius = 1\npitch = 0\nturns = 1\nstart_angle = 90\n",
                "path.start_angle = 90 rad (14.32 turns): a start angle in radians lies within one turn (|start_angle| <= 6.283185 rad); degrees go under start_angle_deg",
            ),
            (
                "type = \"arc\"\nthrough = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]\n",
                "collinear",
            ),
            (
                "type = \"arc\"\nthrough = [[0, 0, 0], [1, 0, 0], [2, 1, 0]]\nangle = 1\n",
                "path.angle",
            ),
            (
                "type = \"spline\"\npoints = [[0, 0, 0], [1, 0, 0], [1, 0, 0], [2, 0, 0]]\n",
                "path.points[1] and path.points[2] are the same point",
            ),
            (
                "type = \"spline\"\npoints = [[0, 0, 0]]\n",
                "path.points has 1 point(s); at least 2",
            ),
            (
                "type = \"bezier\"\npoints = [[0, 0, 0]]\n",
                "path.points has 1 point(s)",
            ),
            (
                "type = \"bezier\"\npoints = [[0, 0, 0], [0, 0, 0], [0, 0, 0]]\n",
                "zero length",
            ),
            (
                "type = \"spline\"\npoints = [[0, 0, 0], [1, 0, 0]]\nknots = \"even\"\n",
                "path.knots = \"even\"",
            ),
            (
                "type = \"spline\"\npoints = [[0, 0, 0], [1, 0, 0]]\nend = \"clamped\"\nstart_tangent = [1, 0, 0]\n",
                "path.end_tangent is missing",
            ),
            (
                "type = \"spline\"\npoints = [[0, 0, 0], [1, 0, 0]]\nstart_tangent = [1, 0, 0]\n",
                "path.start_tangent",
            ),
            (
                "type = \"spherical-spline\"\ncenter = [0, 0, 0]\npoints = [[1, 0, 0], [0, 0, 1]]\n",
                "path.points[1]",
            ),
            (
                "type = \"parametric\"\nx = \"t\"\ny = \"t\"\nz = \"0\"\nt = [1, 0]\n",
                "path.t = [1, 0]",
            ),
            (
                "type = \"parametric\"\nx = \"t\"\ny = \"t\"\nz = \"0\"\nt = [1, 1]\n",
                "path.t",
            ),
            (
                "type = \"parametric\"\nx = \"t +* 2\"\ny = \"t\"\nz = \"0\"\nt = [0, 1]\n",
                "path.x",
            ),
            (
                "type = \"parametric\"\nx = \"sqrt(t - 0.5)\"\ny = \"t\"\nz = \"0\"\nt = [0, 1]\n",
                "not finite at t = 0: sqrt of a negative number (-0.5) in x = \"sqrt(t - 0.5)\"; it must be finite, with finite derivatives, on its whole domain t = [0, 1]",
            ),
            (
                // Finite values whose speed |C'| overflows: named as such, where it
                // starts, t = ln(sqrt(f64::MAX) / 0.1) = 357.193942 (closed form; found
                // by review: "not finite at t = 0" beside finite values).
                "type = \"parametric\"\nx = \"0.1*exp(t)\"\ny = \"0.3\"\nz = \"0.1\"\nt = [0, 1000]\n",
                "not finite at t = 357.193942: its speed |C'| overflows there",
            ),
            (
                "type = \"parametric\"\nx = \"0.1*t\"\ny = \"0.3\"\nz = \"0.1 + 1e200*t\"\nt = [0, 1]\n",
                "not finite at t = 0: its speed |C'| overflows there (C = [0.0, 0.3, 0.1], C' = [0.1, 0.0, 1e200]",
            ),
            (
                // The trouble starts at t = 1 exactly (ln 0), found by bisection.
                "type = \"parametric\"\nx = \"t\"\ny = \"0.3\"\nz = \"ln(1 - t)\"\nt = [0, 2]\n",
                "not finite at t = 1: ln of a non-positive number (0) in z = \"ln(1 - t)\"",
            ),
            (
                "type = \"spherical\"\ncenter = [0, 0, 0]\nrho = \"1\"\nphi = \"foo(t)\"\ntheta = \"0\"\nt = [0, 1]\n",
                "path.phi",
            ),
            (
                "type = \"line\"\nfrom = [0, 0, 0]\nto = [1, 0, 0]\ntolerance = 0\n",
                "path.tolerance = 0",
            ),
            (
                "type = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [0, 0, 0]\nto = [1, 0, 0]\ntolerance = 1e-8\n",
                "path.segments[0].tolerance",
            ),
            (
                "type = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [0, 0, 0]\nto = [1, 0, 0]\n[[path.segments]]\ntype = \"line\"\nfrom = [1, 0.001, 0]\nto = [2, 0, 0]\n",
                "path.segments: segment 0 ends at [1, 0, 0] but segment 1 starts at [1, 0.001, 0], a gap of 0.001 m",
            ),
            (
                "type = \"composite\"\n[[path.segments]]\ntype = \"helix\"\ncenter = [0, 0, 0]\nradius = -1\npitch = 0\nturns = 1\n",
                "path.segments[0].radius = -1",
            ),
            ("type = \"composite\"\n", "path.segments is missing"),
            // Errors of a segment name it, however deep (found by the hunter: a
            // zero-length line in segments[1] said "[path]: the line path has zero
            // length").
            (
                "type = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [0, 0, 0]\nto = [1, 0, 0]\n[[path.segments]]\ntype = \"line\"\nfrom = [1, 0, 0]\nto = [1, 0, 0]\n",
                "path.segments[1]: the line path has zero length",
            ),
            (
                "type = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [0, 0, 0]\nto = [1, 0, 0]\n[[path.segments]]\ntype = \"composite\"\n[[path.segments.segments]]\ntype = \"line\"\nfrom = [1, 0, 0]\nto = [1, 0, 0]\n",
                "path.segments[1].segments[0]: the line path has zero length",
            ),
            (
                // Not finite at the segment's start: found when the composite is made.
                "type = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [0, 0, 0]\nto = [1, 0, 0]\n[[path.segments]]\ntype = \"parametric\"\nx = \"1\"\ny = \"0.05*sqrt(t)\"\nz = \"0\"\nt = [0, 1]\n",
                "path.segments[1]: the parametric path is not finite at t = 0: sqrt at 0",
            ),
            (
                // Not finite inside the segment: found by the arc-length table, at the
                // segment's own parameter.
                "type = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [0, 0, 0]\nto = [1, 0, 0]\n[[path.segments]]\ntype = \"parametric\"\nx = \"1 + t\"\ny = \"sqrt((t - 0.5)^2 - 0.01) - sqrt(0.24)\"\nz = \"0\"\nt = [0, 1]\n",
                "path.segments[1]: the parametric path is not finite at t = 0.4",
            ),
            // Values of any magnitude print in a few characters (found by the hunter:
            // hundreds of digits).
            (
                "type = \"helix\"\ncenter = [0, 0, 0]\nradius = 1\npitch = 0\nturns = -1e300\n",
                "path.turns = -1e300: the number of turns must be > 0",
            ),
            (
                "type = \"bezier\"\npoints = [[0, 0, 0], [1, 0, 0]]\nu_end = -1e300\n",
                "path.u_end = -1e300: u_end must be > 0",
            ),
            (
                "type = \"parametric\"\nx = \"t\"\ny = \"t\"\nz = \"0\"\nt = [1e300, -1e300]\n",
                "path.t = [1e300, -1e300]: the domain must be finite with start < end",
            ),
            (
                "type = \"arc\"\ncenter = [1e300, 0, 0]\nnormal = [0, 0, 1]\nstart = [1e300, 0, 0]\nangle = 1\n",
                "path.start = [1e300, 0, 0]: the start point must differ from the centre",
            ),
            (
                "type = \"composite\"\nsegments = []\n",
                "path.segments = []: a composite needs at least one segment",
            ),
        ];
        for (body, want) in cases {
            let e = build(&format!("[path]\n{body}")).expect_err(body);
            assert!(e.contains(want), "for\n{body}\ngot: {e}\nwant: {want}");
        }
    }
}
