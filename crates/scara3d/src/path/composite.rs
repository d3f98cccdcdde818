//! A sequence of curves joined end to start.

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is deliberate: it also rejects NaN"
)]

use super::curve::{Continuity, Curve, CurvePoint};
use super::error::{PathError, fmt_point};
use crate::math::{Vec3, is_finite3};

/// Largest allowed distance between the end of a segment and the start of the next, m.
pub const MAX_GAP: f64 = 1e-9;
/// Unit tangents whose difference |T₁ − T₂| (≈ the angle between them, rad) is at most
/// this count as continuous (a C1 joint).
pub const TANGENT_TOL: f64 = 1e-6;
/// Curvature vectors κN (1/m) count as continuous (a C2 joint) when
/// |K₁ − K₂| ≤ `CURVATURE_TOL_ABS + CURVATURE_TOL_REL · max(|K₁|, |K₂|)`.
pub const CURVATURE_TOL_ABS: f64 = 1e-6;
/// See [`CURVATURE_TOL_ABS`].
pub const CURVATURE_TOL_REL: f64 = 1e-6;

/// What a joint of a [`Composite`] looks like: geometric (arc-length) continuity, so
/// the report does not depend on how each segment is parametrised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// The joint between segment `index` and segment `index + 1`.
    pub index: usize,
    /// The composite parameter of the joint.
    pub u: f64,
    /// |end of segment index − start of segment index+1|, m.
    pub gap: f64,
    /// |T₁ − T₂| of the unit tangents (≈ the corner angle, rad); ∞ when a tangent
    /// vanishes there.
    pub tangent_jump: f64,
    /// |K₁ − K₂| of the curvature vectors dT/ds, 1/m.
    pub curvature_jump: f64,
    /// The class reached (C0, C1 or C2) with the tolerances of this module.
    pub class: Continuity,
}

/// Segments run one after the other: the composite parameter u ∈ [0, Σ wⱼ] (wⱼ the
/// width of segment j's domain) maps to segment j's own parameter aⱼ + (u − oⱼ),
/// with oⱼ = Σ_{k<j} w_k. At a joint the later segment is used. Continuity is the
/// lowest class of any segment and any joint; breakpoints are the joints and the
/// segments' own breakpoints.
#[derive(Debug)]
pub struct Composite {
    segments: Vec<Box<dyn Curve>>,
    /// oⱼ for j = 0..=n (o_n = total width).
    offsets: Vec<f64>,
    joints: Vec<Joint>,
    continuity: Continuity,
}

/// Unit tangent and curvature vector dT/ds from C', C''; None when C' vanishes.
fn frame(p: &CurvePoint) -> Option<(Vec3, Vec3)> {
    let sp = p.d1.norm();
    if !(sp > 1e-12) {
        return None;
    }
    let t = p.d1 / sp;
    Some((t, (p.d2 - t * p.d2.dot(&t)) / (sp * sp)))
}

impl Composite {
    /// Joins `segments` (at least one) and classifies every joint.
    ///
    /// # Errors
    /// No segment; a segment that fails its [`Curve::validate`] (the error names
    /// `segments[j].` and the field); a segment with an empty/reversed/non-finite
    /// domain or non-finite end points; a gap over [`MAX_GAP`] between consecutive
    /// segments (naming the joint and the gap).
    pub fn new(segments: Vec<Box<dyn Curve>>) -> Result<Composite, PathError> {
        if segments.is_empty() {
            return Err(PathError::invalid(
                "segments",
                "[]",
                "a composite needs at least one segment (a [[path.segments]] table each)",
            ));
        }
        let mut offsets = vec![0.0];
        for (j, s) in segments.iter().enumerate() {
            let field = format!("segments[{j}]");
            s.validate()
                .map_err(|e| e.prefixed(&format!("{field}.")).in_segment(&field))?;
            let (a, b) = s.domain();
            if !(a.is_finite() && b.is_finite() && a < b) {
                return Err(PathError::BadDomain {
                    field: format!("segments[{j}]"),
                    u0: a,
                    u1: b,
                });
            }
            for (u, p) in [(a, s.eval(a)), (b, s.eval(b))] {
                if !p.is_finite() {
                    return Err(PathError::NonFinite {
                        field: format!("segments[{j}]"),
                        kind: s.kind().into(),
                        param: s.parameter_name(),
                        u,
                        domain: [a, b],
                        detail: s.diagnose(u).unwrap_or_else(|| "a non-finite value".into()),
                    });
                }
            }
            let last = *offsets.last().unwrap_or(&0.0);
            offsets.push(last + (b - a));
        }
        let mut joints = Vec::with_capacity(segments.len() - 1);
        let mut continuity = segments
            .iter()
            .map(|s| s.continuity())
            .min()
            .unwrap_or(Continuity::C2);
        for j in 0..segments.len() - 1 {
            let l = segments[j].eval(segments[j].domain().1);
            let r = segments[j + 1].eval(segments[j + 1].domain().0);
            let gap = (l.p - r.p).norm();
            if !(gap <= MAX_GAP) || !is_finite3(&l.p) {
                return Err(PathError::Gap {
                    field: "segments".into(),
                    joint: j,
                    next: j + 1,
                    gap,
                    end: fmt_point(&l.p),
                    start: fmt_point(&r.p),
                });
            }
            let (tangent_jump, curvature_jump, class) = match (frame(&l), frame(&r)) {
                (Some((t1, k1)), Some((t2, k2))) => {
                    let tj = (t1 - t2).norm();
                    let kj = (k1 - k2).norm();
                    let class = if tj > TANGENT_TOL {
                        Continuity::C0
                    } else if kj > CURVATURE_TOL_ABS + CURVATURE_TOL_REL * k1.norm().max(k2.norm())
                    {
                        Continuity::C1
                    } else {
                        Continuity::C2
                    };
                    (tj, kj, class)
                }
                _ => (f64::INFINITY, f64::INFINITY, Continuity::C0),
            };
            continuity = continuity.min(class);
            joints.push(Joint {
                index: j,
                u: offsets[j + 1],
                gap,
                tangent_jump,
                curvature_jump,
                class,
            });
        }
        Ok(Composite {
            segments,
            offsets,
            joints,
            continuity,
        })
    }

    /// The joints, in order.
    #[must_use]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The segments, in order.
    #[must_use]
    pub fn segments(&self) -> &[Box<dyn Curve>] {
        &self.segments
    }

    /// The segment index j and its own parameter for composite parameter u.
    fn local(&self, u: f64) -> (usize, f64) {
        let n = self.segments.len();
        let j = self
            .offsets
            .partition_point(|&o| o <= u)
            .saturating_sub(1)
            .min(n - 1);
        (j, self.segments[j].domain().0 + (u - self.offsets[j]))
    }
}

impl Curve for Composite {
    fn domain(&self) -> (f64, f64) {
        (0.0, *self.offsets.last().unwrap_or(&0.0))
    }

    fn eval(&self, u: f64) -> CurvePoint {
        let (j, v) = self.local(u);
        self.segments[j].eval(v)
    }

    fn position(&self, u: f64) -> Vec3 {
        let (j, v) = self.local(u);
        self.segments[j].position(v)
    }

    fn tangent(&self, u: f64) -> Vec3 {
        let (j, v) = self.local(u);
        self.segments[j].tangent(v)
    }

    fn constant_speed_between(&self, a: f64, b: f64) -> Option<f64> {
        // The segment of the interval's middle, if the interval lies in it.
        let (j, _) = self.local(0.5 * (a + b));
        let (start, end) = (self.offsets[j], self.offsets[j + 1]);
        if !(a >= start && b <= end) {
            return None;
        }
        let v0 = self.segments[j].domain().0;
        self.segments[j].constant_speed_between(v0 + (a - start), v0 + (b - start))
    }

    fn continuity(&self) -> Continuity {
        self.continuity
    }

    fn breakpoints(&self) -> Vec<f64> {
        let mut out = Vec::new();
        for (j, s) in self.segments.iter().enumerate() {
            if j > 0 {
                out.push(self.offsets[j]);
            }
            let a = s.domain().0;
            out.extend(
                s.breakpoints()
                    .into_iter()
                    .map(|b| self.offsets[j] + (b - a)),
            );
        }
        out
    }

    fn kind(&self) -> &'static str {
        "composite"
    }

    fn evaluation_cost(&self) -> usize {
        self.segments
            .iter()
            .map(|s| s.evaluation_cost())
            .max()
            .unwrap_or(1)
    }

    fn segment_at(&self, u: f64) -> Option<(String, &dyn Curve, f64)> {
        let (j, v) = self.local(u);
        let seg = self.segments[j].as_ref();
        Some(match seg.segment_at(v) {
            Some((inner, c, w)) => (format!("segments[{j}].{inner}"), c, w),
            None => (format!("segments[{j}]"), seg, v),
        })
    }

    fn diagnose(&self, u: f64) -> Option<String> {
        let (j, v) = self.local(u);
        self.segments[j].diagnose(v).map(|d| {
            format!(
                "segments[{j}] ({}) at its parameter {}: {d}",
                self.segments[j].kind(),
                crate::math::Num(v)
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::{Arc, Helix, Line, Path};

    fn line(a: [f64; 3], b: [f64; 3]) -> Box<dyn Curve> {
        Box::new(Line::new(Vec3::from(a), Vec3::from(b)).unwrap())
    }

    #[test]
    fn classifies_hand_built_joints() {
        // Collinear lines (different parameter speeds): C2 geometrically.
        let c = Composite::new(vec![
            line([0.0; 3], [0.1, 0.0, 0.0]),
            line([0.1, 0.0, 0.0], [0.4, 0.0, 0.0]),
        ])
        .unwrap();
        assert_eq!(c.continuity(), Continuity::C2);
        // A corner: C0, with the corner angle reported.
        let c = Composite::new(vec![
            line([0.0; 3], [0.1, 0.0, 0.0]),
            line([0.1, 0.0, 0.0], [0.1, 0.1, 0.0]),
        ])
        .unwrap();
        assert_eq!(c.continuity(), Continuity::C0);
        assert!((c.joints()[0].tangent_jump - 2f64.sqrt()).abs() < 1e-12);
        // Line then tangent arc of radius 0.05: C1, curvature jump 1/R = 20.
        let arc = Arc::from_center(
            Vec3::new(0.1, 0.05, 0.0),
            Vec3::z(),
            Vec3::new(0.1, 0.0, 0.0),
            1.0,
        )
        .unwrap();
        let c = Composite::new(vec![line([0.0; 3], [0.1, 0.0, 0.0]), Box::new(arc)]).unwrap();
        assert_eq!(c.continuity(), Continuity::C1);
        assert!((c.joints()[0].curvature_jump - 20.0).abs() < 1e-9);
        // Two arcs of the same circle: C2.
        let a1 = Arc::from_center(Vec3::zeros(), Vec3::z(), Vec3::new(0.1, 0.0, 0.0), 1.0).unwrap();
        let a2 = Arc::from_center(Vec3::zeros(), Vec3::z(), a1.eval(1.0).p, 2.0).unwrap();
        let c = Composite::new(vec![Box::new(a1), Box::new(a2)]).unwrap();
        assert_eq!(c.continuity(), Continuity::C2);
        // Same circle continued the other way round: C0 (a cusp).
        let a3 = Arc::from_center(Vec3::zeros(), Vec3::z(), a1.eval(1.0).p, -0.5).unwrap();
        let c = Composite::new(vec![Box::new(a1), Box::new(a3)]).unwrap();
        assert_eq!(c.continuity(), Continuity::C0);
    }

    #[test]
    fn gap_is_an_error_naming_the_joint() {
        let e = Composite::new(vec![
            line([0.0; 3], [0.1, 0.0, 0.0]),
            line([0.1, 0.0, 0.0], [0.2, 0.0, 0.0]),
            line([0.2, 1e-6, 0.0], [0.3, 0.0, 0.0]),
        ])
        .unwrap_err();
        assert!(
            matches!(
                e,
                PathError::Gap {
                    joint: 1,
                    next: 2,
                    ..
                }
            ),
            "{e}"
        );
        assert!(
            e.to_string().contains("segment 1 ends") && e.to_string().contains("1e-6"),
            "{e}"
        );
        // Just below the limit is fine.
        assert!(
            Composite::new(vec![
                line([0.0; 3], [0.1, 0.0, 0.0]),
                line([0.1, 5e-10, 0.0], [0.2, 0.0, 0.0])
            ])
            .is_ok()
        );
        assert!(Composite::new(vec![]).is_err());
    }

    #[test]
    fn length_and_parameter_run_piece_after_piece() {
        let h = Helix::new(Vec3::new(0.1, 0.0, 0.0), 0.05, 0.01, 1.5, 0.0, Vec3::z()).unwrap();
        let start = h.eval(0.0).p;
        let end = h.eval(h.domain().1).p;
        let c = Composite::new(vec![
            line([0.0, 0.0, 0.0], [start.x, start.y, start.z]),
            Box::new(h),
            line([end.x, end.y, end.z], [end.x, end.y, end.z + 0.1]),
        ])
        .unwrap();
        let exact =
            start.norm() + 1.5 * ((std::f64::consts::TAU * 0.05f64).powi(2) + 1e-4).sqrt() + 0.1;
        let p = Path::new(Box::new(c), 1e-12).unwrap();
        assert!((p.length() - exact).abs() < 1e-12 * exact);
        let bp = p.curve().breakpoints();
        assert_eq!(bp.len(), 2);
        assert!(
            (bp[0] - 1.0).abs() < 1e-15
                && (bp[1] - (1.0 + std::f64::consts::TAU * 1.5)).abs() < 1e-12
        );
        // Finite differences away from the joints.
        let (_, u1) = p.domain();
        let d = 1e-6;
        for k in 1..100 {
            let u = u1 * f64::from(k) / 100.0;
            if bp.iter().any(|&b| (b - u).abs() < 2.0 * d) {
                continue;
            }
            let c = p.curve();
            let (m, e, q) = (c.eval(u - d), c.eval(u), c.eval(u + d));
            assert!(((q.p - m.p) / (2.0 * d) - e.d1).norm() < 1e-8);
            assert!(((q.d1 - m.d1) / (2.0 * d) - e.d2).norm() < 1e-8);
            assert!(((q.d2 - m.d2) / (2.0 * d) - e.d3).norm() < 1e-8);
        }
    }
}
