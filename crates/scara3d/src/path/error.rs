//! The error type of the path module.

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is deliberate: it also rejects NaN"
)]

use crate::math::Num;

/// Everything that can go wrong while building a path or its arc-length table.
///
/// Messages name the job-file field (e.g. `path.points[3]`), the offending value and
/// what would be valid. Constructors called directly from Rust name their argument
/// (`points[3]`); the job-file layer prefixes `path.` (or `path.segments[2].`) with
/// [`PathError::prefixed`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError {
    /// A value is out of its valid range or otherwise unusable.
    #[error("{field} = {value}: {expected}")]
    Invalid {
        /// The field, e.g. `path.radius`.
        field: String,
        /// The offending value, formatted.
        value: String,
        /// What would be valid.
        expected: String,
    },
    /// A key the path type needs is missing.
    #[error("{field} is missing: a path of type \"{kind}\" needs {needs}")]
    Missing {
        /// The missing field, e.g. `path.to`.
        field: String,
        /// The path type.
        kind: String,
        /// The keys this type needs, then those it takes besides, e.g. "center,
        /// radius, pitch and turns (optional: start_angle or start_angle_deg, axis)".
        needs: String,
    },
    /// A key that exists in the job-file schema but does not belong to this type.
    #[error("{field} is not a key of type \"{kind}\"; {kind} takes {allowed}")]
    NotForType {
        /// The field, e.g. `path.radius`.
        field: String,
        /// The path type.
        kind: String,
        /// The keys this type takes.
        allowed: String,
    },
    /// An unknown `type`.
    #[error(
        "{field} = \"{value}\" is not a path type; valid: line, arc, helix, parametric, spherical, bezier, spline, spherical-spline, bezier-spline, composite"
    )]
    UnknownType {
        /// The field, `path.type`.
        field: String,
        /// The given type.
        value: String,
    },
    /// A quantity is given both in radians and in degrees.
    #[error(
        "{field} and {field}_deg both given: give the angle once (radians, or degrees under {field}_deg)"
    )]
    DegConflict {
        /// The radian key, e.g. `path.angle`.
        field: String,
    },
    /// Fewer waypoints or control points than the type needs.
    #[error("{field} has {got} point(s); at least {need} are needed")]
    TooFewPoints {
        /// The field, e.g. `path.points`.
        field: String,
        /// Number given.
        got: usize,
        /// Minimum number.
        need: usize,
    },
    /// Two consecutive waypoints coincide (a spline cannot pass twice through a point
    /// with a strictly increasing knot).
    #[error(
        "{field}[{i}] and {field}[{j}] are the same point {point}, to 1e-12 m: consecutive waypoints must be farther apart"
    )]
    RepeatedPoint {
        /// The field, e.g. `path.points`.
        field: String,
        /// Index of the first point.
        i: usize,
        /// Index of the second point (i + 1).
        j: usize,
        /// The point, formatted, m.
        point: String,
    },
    /// A path whose length is zero (or below 1e-12 m).
    #[error(
        "{}the {kind} path has zero length ({} m): it must move",
        at(field),
        Num(*length)
    )]
    ZeroLength {
        /// The segment of a composite it is (`path.segments[2]`); empty for the
        /// path itself.
        field: String,
        /// The path type.
        kind: String,
        /// Its computed length, m.
        length: f64,
    },
    /// The curve gives a non-finite value (NaN or ±∞) at some parameter.
    #[error(
        "{}the {kind} path is not finite at {param} = {}: {detail}; it must be finite, with finite derivatives, on its whole domain {param} = [{}, {}]",
        at(field), Num(*u), Num(domain[0]), Num(domain[1])
    )]
    NonFinite {
        /// The segment of a composite it is (`path.segments[2]`); empty for the
        /// path itself.
        field: String,
        /// The path type.
        kind: String,
        /// The name of the parameter, `"t"` (formula paths) or `"u"`.
        param: &'static str,
        /// Where it starts: the first failing parameter of a scan from the start of
        /// the domain, refined by bisection.
        u: f64,
        /// The parameter domain [start, end].
        domain: [f64; 2],
        /// Why, from [`crate::path::Curve::diagnose`] when it knows.
        detail: String,
    },
    /// An empty, reversed or non-finite parameter domain.
    #[error("{field} = [{}, {}]: the domain must be finite with start < end", Num(*u0), Num(*u1))]
    BadDomain {
        /// The field, e.g. `path.t`.
        field: String,
        /// Start.
        u0: f64,
        /// End.
        u1: f64,
    },
    /// Arc-length tolerance outside its range.
    #[error(
        "{field} = {value:e}: the relative arc-length tolerance must lie in [{:e}, {:e}]{}",
        super::TOL_RANGE.0,
        super::TOL_RANGE.1,
        if *value > super::TOL_RANGE.1 { " (a looser table need not resolve the speed |C'| between its nodes)" } else { "" }
    )]
    BadTolerance {
        /// The field, `path.tolerance` or `tolerance`.
        field: String,
        /// The given value.
        value: f64,
    },
    /// The arc length could not be computed to the requested tolerance.
    #[error(
        "{}the arc length of the {kind} path does not converge to the relative tolerance {}: {detail}; loosen path.tolerance (at most {:e}) or smooth the path",
        at(field),
        Num(*tolerance),
        super::TOL_RANGE.1
    )]
    NoConvergence {
        /// The segment of a composite where it fails (`path.segments[2]`); empty for
        /// the path itself.
        field: String,
        /// The path type.
        kind: String,
        /// The requested relative tolerance.
        tolerance: f64,
        /// What went wrong.
        detail: String,
    },
    /// Consecutive segments of a composite do not meet.
    #[error(
        "{field}: segment {joint} ends at {end} but segment {next} starts at {start}, a gap of {} m (at most 1e-9 m allowed)",
        Num(*gap)
    )]
    Gap {
        /// The field, `path.segments`.
        field: String,
        /// Index of the segment that ends.
        joint: usize,
        /// Index of the segment that starts (joint + 1).
        next: usize,
        /// The gap, m.
        gap: f64,
        /// End point of segment `joint`, formatted.
        end: String,
        /// Start point of segment `next`, formatted.
        start: String,
    },
    /// A formula (parametric or spherical path) that does not parse, names an unknown
    /// variable or function, or cannot be differentiated.
    #[error("{field}: {message}")]
    Formula {
        /// The field, e.g. `path.x`.
        field: String,
        /// The formula engine's message (with the position in the formula).
        message: String,
    },
}

/// `"{field}: "` in front of a message about a segment, nothing for the path itself.
fn at(field: &str) -> String {
    if field.is_empty() {
        String::new()
    } else {
        format!("{field}: ")
    }
}

impl PathError {
    /// The same error with `prefix` put in front of its field name (`"path."` turns
    /// `points[3]` into `path.points[3]`). Errors about the path itself (zero length,
    /// not finite, no convergence, with an empty field) are unchanged; see
    /// [`PathError::in_segment`].
    #[must_use]
    pub fn prefixed(self, prefix: &str) -> PathError {
        let p = |f: String| format!("{prefix}{f}");
        let p_some = |f: String| if f.is_empty() { f } else { p(f) };
        match self {
            PathError::Invalid {
                field,
                value,
                expected,
            } => PathError::Invalid {
                field: p(field),
                value,
                expected,
            },
            PathError::Missing { field, kind, needs } => PathError::Missing {
                field: p(field),
                kind,
                needs,
            },
            PathError::NotForType {
                field,
                kind,
                allowed,
            } => PathError::NotForType {
                field: p(field),
                kind,
                allowed,
            },
            PathError::UnknownType { field, value } => PathError::UnknownType {
                field: p(field),
                value,
            },
            PathError::DegConflict { field } => PathError::DegConflict { field: p(field) },
            PathError::TooFewPoints { field, got, need } => PathError::TooFewPoints {
                field: p(field),
                got,
                need,
            },
            PathError::RepeatedPoint { field, i, j, point } => PathError::RepeatedPoint {
                field: p(field),
                i,
                j,
                point,
            },
            PathError::BadDomain { field, u0, u1 } => PathError::BadDomain {
                field: p(field),
                u0,
                u1,
            },
            PathError::BadTolerance { field, value } => PathError::BadTolerance {
                field: p(field),
                value,
            },
            PathError::Gap {
                field,
                joint,
                next,
                gap,
                end,
                start,
            } => PathError::Gap {
                field: p(field),
                joint,
                next,
                gap,
                end,
                start,
            },
            PathError::Formula { field, message } => PathError::Formula {
                field: p(field),
                message,
            },
            PathError::ZeroLength {
                field,
                kind,
                length,
            } => PathError::ZeroLength {
                field: p_some(field),
                kind,
                length,
            },
            PathError::NonFinite {
                field,
                kind,
                param,
                u,
                domain,
                detail,
            } => PathError::NonFinite {
                field: p_some(field),
                kind,
                param,
                u,
                domain,
                detail,
            },
            PathError::NoConvergence {
                field,
                kind,
                tolerance,
                detail,
            } => PathError::NoConvergence {
                field: p_some(field),
                kind,
                tolerance,
                detail,
            },
        }
    }

    /// The error of the segment `segment` (e.g. `path.segments[2]`) of a composite:
    /// an error about the whole of that segment's path (zero length, not finite, no
    /// convergence), which has no field of its own, is said to be that segment's.
    /// Errors that name a field already name it in full (`path.segments[2].radius`).
    #[must_use]
    pub fn in_segment(mut self, segment: &str) -> PathError {
        if let PathError::ZeroLength { field, .. }
        | PathError::NonFinite { field, .. }
        | PathError::NoConvergence { field, .. } = &mut self
            && field.is_empty()
        {
            *field = segment.to_string();
        }
        self
    }

    /// Shorthand for [`PathError::Invalid`].
    pub(crate) fn invalid(
        field: impl Into<String>,
        value: impl Into<String>,
        expected: impl Into<String>,
    ) -> Self {
        PathError::Invalid {
            field: field.into(),
            value: value.into(),
            expected: expected.into(),
        }
    }
}

/// Formats a point as `[x, y, z]`, each coordinate as [`Num`] (9 significant digits,
/// scientific beyond 1e9), m.
pub(crate) fn fmt_point(p: &crate::math::Vec3) -> String {
    format!("[{}, {}, {}]", Num(p.x), Num(p.y), Num(p.z))
}

/// Checks that a point is finite; `field` names it in the error.
pub(crate) fn check_point(field: &str, p: &crate::math::Vec3) -> Result<(), PathError> {
    if crate::math::is_finite3(p) {
        Ok(())
    } else {
        Err(PathError::invalid(
            field,
            fmt_point(p),
            "every coordinate must be a finite number (m)",
        ))
    }
}

/// How far from unit length, and from perpendicular (the cosine of the angle
/// between two of them), the frame vectors of an [`super::Arc`] or a
/// [`super::Helix`] built by hand may be: their `validate` refuses frames beyond
/// it. It catches a frame that is not one (an unnormalised or skewed vector); a
/// nearly orthonormal frame still gives the right motion, since the constant speed
/// such a curve claims is checked to 10⁻¹² when its path is built, and the table
/// inverts the arc length where it fails.
pub const FRAME_TOLERANCE: f64 = 1e-6;

/// Checks that `v` (the frame vector `field` of a `kind`, whose constructors are
/// named by `builders`) is finite and of unit length within [`FRAME_TOLERANCE`].
pub(crate) fn check_unit(
    field: &str,
    v: &crate::math::Vec3,
    (kind, builders): (&str, &str),
) -> Result<(), PathError> {
    let n = v.norm();
    if crate::math::is_finite3(v) && (n - 1.0).abs() <= FRAME_TOLERANCE {
        return Ok(());
    }
    Err(PathError::invalid(
        field,
        fmt_point(v),
        format!(
            "the {kind}'s frame vectors must be finite unit vectors (this one's length is {}; \
             1 within {FRAME_TOLERANCE} is valid); {builders} the frame",
            Num(n)
        ),
    ))
}

/// Checks that the frame vectors `a` and `b` (fields `field_a`, `field_b`, both
/// unit) are perpendicular within [`FRAME_TOLERANCE`]; `builders` names the
/// constructors that build such a frame.
pub(crate) fn check_perpendicular(
    (field_a, a): (&str, &crate::math::Vec3),
    (field_b, b): (&str, &crate::math::Vec3),
    builders: &str,
) -> Result<(), PathError> {
    let cos = a.dot(b);
    if cos.abs() <= FRAME_TOLERANCE {
        return Ok(());
    }
    Err(PathError::invalid(
        field_b,
        fmt_point(b),
        format!(
            "must be perpendicular to {field_a} = {} (their dot product is {}; at most \
             {FRAME_TOLERANCE} in magnitude is valid); {builders} the frame",
            fmt_point(a),
            Num(cos)
        ),
    ))
}

/// Checks that `v` (the field `field`) is > 0, else the error says `expected`.
pub(crate) fn check_positive(field: &str, v: f64, expected: &str) -> Result<(), PathError> {
    if v > 0.0 {
        Ok(())
    } else {
        Err(PathError::invalid(field, Num(v).to_string(), expected))
    }
}

/// Checks that a scalar is finite; `field` names it in the error.
pub(crate) fn check_finite(field: &str, v: f64, unit: &str) -> Result<f64, PathError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(PathError::invalid(
            field,
            Num(v).to_string(),
            format!("must be a finite number ({unit})"),
        ))
    }
}

impl From<super::parametric::ParametricError> for PathError {
    fn from(e: super::parametric::ParametricError) -> PathError {
        use super::parametric::ParametricError as P;
        match e {
            P::Formula { field, source } => PathError::Formula {
                field: field.into(),
                message: source.to_string(),
            },
            P::Domain { field, t0, t1 } => PathError::BadDomain {
                field: field.into(),
                u0: t0,
                u1: t1,
            },
            P::NonFinite { field, value } => PathError::invalid(
                field,
                fmt_point(&value),
                "every coordinate must be a finite number (m)",
            ),
        }
    }
}
