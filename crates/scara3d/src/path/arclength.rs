//! Arc length s(u) and its inverse u(s): the [`Path`] type.
//!
//! The method and its error bound are documented on [`Path`].

#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is deliberate: it also rejects NaN"
)]

use super::curve::{Continuity, Curve, CurvePoint, CurvePoints4};
use super::error::PathError;
use super::quadrature::{Gk15, gk15, k15};
use crate::kinematics::lanes::{LANES, Lanes, Real, V};
use crate::math::{Num, Vec3};

/// The default relative tolerance of the arc length: |L − L_exact| ≤ 1e-10 · L.
pub const DEFAULT_TOLERANCE: f64 = 1e-10;

/// The inversion stops when |s(u) − s| ≤ `INVERSION_TOL · L`.
pub const INVERSION_TOL: f64 = 1e-12;

/// Smallest and largest accepted relative tolerance. Looser ones are refused (found
/// by review): bisected to 1e-2, the table accepted intervals across which G7 and
/// K15 agree by chance (a ripple of the speed sampled at the wrong phase), inside
/// which s(u) was off by up to 57% of the interval's length and not monotone, so the
/// inversion (to 1e-12 · L) ran its 100 Newton steps for nothing and the samples' u
/// went backwards while s advanced; at 1e-3 and 1e-4 the checks still saw chords
/// and arc lengths disagree. From 1e-5 down no such case is known; the range keeps
/// a decade of margin.
pub const TOL_RANGE: (f64, f64) = (1e-14, 1e-6);

/// Newton steps of [`Path::locate`]'s cold route before a step that does not at
/// least halve the previous one is replaced by a bisection.
const NEWTON_FREE_STEPS: u32 = 4;

/// Lengths below this are "zero", m.
const ZERO_LENGTH: f64 = 1e-12;

/// Initial number of intervals per smooth piece.
const INITIAL_SPLIT: usize = 8;

/// Bisection depth limit below the initial split (2⁻⁵⁰ of a piece).
const MAX_DEPTH: u32 = 50;

/// Most table intervals (about 2 MB of table); a curve that needs more (a formula
/// oscillating tens of thousands of times, or a pole) is refused with
/// [`PathError::NoConvergence`]. It also bounds the time a refusal takes (under a
/// second in a release build; 1e6 intervals took 5 to 12 s). A curve whose
/// evaluation costs more ([`Curve::evaluation_cost`], long formulas) gets
/// proportionally fewer, at least 1024.
pub const MAX_TABLE_INTERVALS: usize = 1 << 17;

/// The fewest table intervals any curve may take, however costly its evaluation.
const MIN_BUDGET: usize = 1 << 10;

/// A curve with its arc-length table: length, s(u) and the inverse u(s).
///
/// The arc length is s(u) = ∫_{u0}^{u} |C'(v)| dv, in m.
///
/// # Method (G7–K15 nodes and weights: QUADPACK `qk15`, Piessens et al. 1983)
/// - The domain is split at the curve's [`Curve::breakpoints`] into smooth pieces.
/// - Each piece is cut into 8 equal intervals and integrated with G7–K15 to get a
///   first length estimate L₀; then every interval [a, b] is bisected until its
///   error estimate |K15 − G7| is at most `tolerance · L₀ · (b − a)/(u1 − u0) / 2`
///   (`tolerance` in [`TOL_RANGE`]).
///   The accepted intervals form the table (u_k, s_k) with s_k the cumulative K15
///   values, so the length satisfies |L − L_exact| ≤ Σ|K15 − G7| ≤ tolerance · L / 2
///   up to rounding (the bound is pessimistic: it is the error of the 7-point rule;
///   K15's own error is orders of magnitude smaller on a smooth integrand). The bound
///   actually reached is [`Path::error_bound`].
/// - s(u) between two nodes is s_k + K15 on [u_k, u]: a subinterval of an accepted
///   interval, on which K15 is at least as accurate (its error scales like the width
///   to the 23rd power times a derivative of |C'|), so no more data per interval is
///   stored and s(u) stays continuous (it equals s_{k+1} at u_{k+1}). 15 evaluations
///   of |C'|, no allocation.
/// - u(s): the interval is found from the cursor (O(1) when s moves forward in small
///   steps, else a binary search). The start is the cursor's third-order Taylor
///   predictor of u(s) (from v = |C'|, v' and v'' at the previous sample) when it
///   falls inside the interval, else linear interpolation of the table. Then
///   safeguarded Newton on f(u) = s(u) − s with f' = |C'(u)|, keeping a bracket
///   [lo, hi] and bisecting whenever a Newton step leaves it or the speed vanishes.
///   It stops when |s(u) − s| ≤ 1e-12 · L (+ a rounding floor).
/// - Warm sequential steps (s moving forward inside the cursor's interval) skip the
///   K15 partial integral: s(u) = s(u_prev) + ∫ v over [u_prev, u] by the two-point
///   quintic Hermite rule on v, v', v'' at both ends (the previous ones are in the
///   cursor, the new ones come from the one evaluation of C that the result needs
///   anyway), with the difference to the cubic Hermite rule as its error estimate.
///   Estimates and rounding accumulate in the cursor; a step is taken only while that
///   bound stays within half the inversion tolerance and the result meets
///   |s(u) − s| ≤ tolerance − bound, so the guarantee is the K15 route's. A step
///   does not cross a table node: the first sample past one starts its step from
///   the node (s is the table's there; one more evaluation of C). Otherwise the
///   step re-anchors on the table with K15 as above. Measured on the examples at
///   4000 samples per path: 1.0 to 1.2 evaluations of C per sequential sample (was
///   about 16 with a K15 per sample), about 50 per cold call (two Newton steps;
///   fewer in the first two intervals, which a fresh cursor at u0 reaches by Hermite
///   steps from u0 or from the first node when they are short enough).
/// - The integrand |C'| is smooth inside a piece; at a cusp (|C'| = 0 with a kink)
///   the bisection concentrates intervals there and the Newton safeguard bisects.
/// - Limit: the table knows the curve only at its nodes. A feature of |C'| narrower
///   than their spacing (a dip or spike between two nodes) is missed, and the
///   lengths are then off by its size, which neither the error estimate nor the
///   tolerance accounts for; a kink that the curve does not declare as a
///   breakpoint is integrated, but is not a joint of the path for the planner.
#[derive(Debug)]
pub struct Path {
    curve: Box<dyn Curve>,
    tolerance: f64,
    /// Table nodes u_0 = u0 < u_1 < … < u_N = u1 (breakpoints are nodes).
    u: Vec<f64>,
    /// Cumulative arc length at the nodes, s_0 = 0, s_N = L, m.
    s: Vec<f64>,
    error_bound: f64,
    /// Per table interval k: the curve's constant speed g there (m per unit of u)
    /// when it claims one and the quadrature confirms it
    /// ([`Curve::constant_speed_between`]), else 0. On such an interval
    /// [`Path::locate`] is u = u_k + (s − s_k)/g.
    uniform: Vec<f64>,
}

/// Warm-start state for sequential [`Path::locate`] calls: the last interval, the
/// last parameter, its arc length, the speed v = |C'| and its first two derivatives
/// (for a third-order Taylor predictor of u(s)). Cheap to copy; one per sampling loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArcCursor {
    /// Index of the table interval of the last result.
    k: usize,
    /// Last parameter u.
    u: f64,
    /// s(u) at the last parameter, m.
    s: f64,
    /// v = |C'(u)| at the last parameter, m per unit of u.
    speed: f64,
    /// v' = dv/du = C'·C''/v at the last parameter.
    dspeed: f64,
    /// v'' = (|C''|² + C'·C''' − v'²)/v at the last parameter.
    ddspeed: f64,
    /// Bound on |s − s_exact(u)| accumulated by the Hermite steps since the last
    /// anchor on the table (a K15 value or a node), m.
    drift: f64,
}

impl ArcCursor {
    /// The cursor after a result at parameter u with arc length s and point `p`.
    fn at(k: usize, u: f64, s: f64, p: &CurvePoint) -> ArcCursor {
        ArcCursor::after(k, u, s, speed_derivatives(p), 0.0)
    }

    /// The cursor after a result in interval `k` at parameter u with arc length s,
    /// speed derivatives `[v, v', v'']` and accumulated `drift`.
    #[inline]
    fn after(k: usize, u: f64, s: f64, [speed, dspeed, ddspeed]: [f64; 3], drift: f64) -> Self {
        ArcCursor {
            k,
            u,
            s,
            speed,
            dspeed,
            ddspeed,
            drift,
        }
    }
}

/// u at arc length `s` by linear interpolation in a table interval from
/// [s_lo, s_hi] (m) to [u_lo, u_hi]: [`Path::locate`]'s start where the Taylor
/// predictor falls outside the interval. Out of line: inline, LLVM computed its
/// division for every call and selected the predictor afterwards (a division on
/// every sample's path).
#[cold]
#[inline(never)]
fn interpolated(s: f64, [s_lo, s_hi]: [f64; 2], [u_lo, u_hi]: [f64; 2]) -> f64 {
    u_lo + (s - s_lo) / (s_hi - s_lo) * (u_hi - u_lo)
}

/// [v, v', v''] of the speed v = |C'| at a point (v' = C'·C''/v,
/// v'' = (|C''|² + C'·C''' − v'²)/v); all 0 where v is not > 0 or any of them is
/// not finite.
#[inline]
fn speed_derivatives(p: &CurvePoint) -> [f64; 3] {
    let v = |a: &Vec3| [a.x, a.y, a.z];
    speed_derivatives_of(&v(&p.d1), &v(&p.d2), &v(&p.d3))
}

/// [`speed_derivatives`] of C' = `d1`, C'' = `d2`, C''' = `d3`, in any [`Real`]
/// (lane by lane: the `f64` instance's operations, in its order; the dot products
/// are nalgebra's, (x x' + y y') + z z').
#[inline(always)]
fn speed_derivatives_of<T: Real>(d1: &V<T>, d2: &V<T>, d3: &V<T>) -> [T; 3] {
    let dot = |a: &V<T>, b: &V<T>| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let speed = dot(d1, d1).sqrt();
    let zero = speed.lit(0.0);
    let inv = speed.lit(1.0) / speed;
    let dspeed = dot(d1, d2) * inv;
    let ddspeed = (dot(d2, d2) + dot(d1, d3) - dspeed * dspeed) * inv;
    // v > 0 (not NaN) and the sum finite (x·0 is 0 exactly for a finite x).
    let fine = speed.gt(zero) & !((speed + dspeed + ddspeed) * zero).ne(zero);
    [speed, dspeed, ddspeed].map(|x| T::select(fine, x, zero))
}

/// The third-order Taylor predictor of u(s) from a cursor at parameter `u_a`, a
/// step `ds` = s − s_a ahead, with speed derivatives `[v, v', v'']` there (v > 0):
/// du/ds = 1/v, d²u/ds² = −v'/v³, d³u/ds³ = (3v'² − v v'')/v⁵; in any [`Real`].
#[inline(always)]
fn predictor<T: Real>(u_a: T, ds: T, [v, v1, v2]: [T; 3]) -> T {
    let iv = v.lit(1.0) / v;
    let w = ds * iv;
    let third = w * (v.lit(3.0) * v1 * v1 - v * v2) * (iv * iv * v.lit(1.0 / 6.0));
    u_a + w * (v.lit(1.0) + w * (v.lit(-0.5) * v1 * iv + third))
}

/// One iterate of [`Path::locate`]'s Hermite step, from the cursor's end a (speed
/// derivatives `a` = [v, v', v''], arc length `s_a`, accumulated `drift_a`) to
/// u = u_a + `h`, whose speed derivatives are `b`: [s(u), the drift bound there],
/// in any [`Real`] (see [`Path::hermite_step`]).
#[inline(always)]
fn hermite_rule<T: Real>(h: T, a: [T; 3], b: [T; 3], s_a: T, drift_a: T) -> [T; 2] {
    let trap = h.lit(0.5) * h * (a[0] + b[0]);
    let d1 = h * h * (a[1] - b[1]);
    let d2 = h * h * h * (a[2] + b[2]);
    let q5 = trap + d1 * h.lit(1.0 / 10.0) + d2 * h.lit(1.0 / 120.0);
    let est = (d1 * h.lit(1.0 / 60.0) + d2 * h.lit(1.0 / 120.0)).abs();
    let s_u = s_a + q5;
    // Rounding of the sum and of the rule (a few ulps of each term).
    let round = h.lit(2.0 * f64::EPSILON) * s_u.abs() + h.lit(16.0 * f64::EPSILON) * q5.abs();
    [s_u, drift_a + est + round]
}

/// The route [`Path::locate`] takes for a clamped arc length `s` from a cursor.
#[derive(Clone, Copy, Debug)]
enum Route {
    /// A constant-speed interval `k` (speed `g`): u = u_k + (s − s_k)/g.
    Uniform { k: usize, g: f64, s: f64 },
    /// Within the tolerance of a node of interval `k`: u there, at arc length `s_u`.
    Node { k: usize, u: f64, s_u: f64 },
    /// Inside interval `k`: from the first iterate ([`Path::first_iterate`]),
    /// Hermite steps, else Newton, to |s(u) − s| ≤ `tol`.
    Inside { k: usize, s: f64, tol: f64 },
}

/// Four results of [`Path::locate_lanes`]: u, the curve point and the speed
/// derivatives in lanes (lane i is lane i's result where `done[i]`).
pub(crate) struct LocatedLanes<T> {
    /// The parameters u.
    pub(crate) u: T,
    /// C(u), C'(u), C''(u), C'''(u).
    pub(crate) point: [V<T>; 4],
    /// [v, v', v''] at u, as [`Located::speed`].
    pub(crate) speed: [T; 3],
    /// Which lanes hold their own result (and had their cursor advanced).
    pub(crate) done: [bool; LANES],
}

/// The result of [`Path::locate`]: the parameter u(s), the curve point there and the
/// derivatives of the arc-length rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Located {
    /// The parameter u with s(u) = s (to `1e-12 · L`).
    pub u: f64,
    /// C(u), C'(u), C''(u), C'''(u) at that parameter.
    pub point: CurvePoint,
    /// [v, v', v''] at u: v = ds/du = |C'| (m per unit of u), v' = dv/du = C'·C''/v
    /// and v'' = d²v/du² = (|C''|² + C'·C''' − v'²)/v; all three 0 where v is not > 0
    /// (a stationary point of the parametrisation) or not finite.
    pub speed: [f64; 3],
}

impl Path {
    /// Builds the arc-length table of `curve` to the relative `tolerance`
    /// ([`DEFAULT_TOLERANCE`] is 1e-10).
    ///
    /// # Errors
    /// The curve's own [`Curve::validate`] error (a line, arc or helix built by hand
    /// with broken fields); [`PathError::BadTolerance`] outside [`TOL_RANGE`],
    /// [1e-14, 1e-6]; [`PathError::BadDomain`] for an empty, reversed or non-finite
    /// domain; [`PathError::NonFinite`] when C or a
    /// derivative is NaN/∞ somewhere the table samples (with the parameter and the
    /// curve's own diagnosis); [`PathError::ZeroLength`] when L < 1e-12 m;
    /// [`PathError::NoConvergence`] when the tolerance cannot be met within
    /// [`MAX_TABLE_INTERVALS`] intervals.
    pub fn new(curve: Box<dyn Curve>, tolerance: f64) -> Result<Path, PathError> {
        curve.validate()?;
        if !(TOL_RANGE.0..=TOL_RANGE.1).contains(&tolerance) {
            return Err(PathError::BadTolerance {
                field: "tolerance".into(),
                value: tolerance,
            });
        }
        let (u0, u1) = curve.domain();
        if !(u0.is_finite() && u1.is_finite() && u0 < u1) {
            return Err(PathError::BadDomain {
                field: "domain".into(),
                u0,
                u1,
            });
        }
        let mut cuts = vec![u0];
        for b in curve.breakpoints() {
            if b > *cuts.last().unwrap_or(&u0) && b < u1 {
                cuts.push(b);
            }
        }
        cuts.push(u1);

        let kind = curve.kind();
        // In a composite, the segment where it happens, in its own terms.
        let non_finite_at = |c: &dyn Curve, u: f64| {
            let (field, c, u, domain) = match c.segment_at(u) {
                Some((field, seg, v)) => {
                    let (a, b) = seg.domain();
                    (field, seg, v, [a, b])
                }
                None => (String::new(), c, u, [u0, u1]),
            };
            PathError::NonFinite {
                field,
                kind: c.kind().into(),
                param: c.parameter_name(),
                u,
                domain,
                detail: c.diagnose(u).unwrap_or_else(|| {
                    let p = c.eval(u);
                    let values = format!(
                        "C = {:?}, C' = {:?}, C'' = {:?}, C''' = {:?}",
                        p.p.as_slice(),
                        p.d1.as_slice(),
                        p.d2.as_slice(),
                        p.d3.as_slice()
                    );
                    if p.is_finite() && !c.tangent(u).norm().is_finite() {
                        // Finite derivatives whose length overflows (found by review:
                        // "not finite" beside finite values).
                        format!(
                            "its speed |C'| overflows there ({values}): the parametrisation moves too fast for floating point (about 1e154 per unit of the parameter or more); rescale its parameter"
                        )
                    } else {
                        values
                    }
                }),
            }
        };
        let non_finite = |c: &dyn Curve, bad: f64| {
            // Where the trouble begins, not a quadrature node: the first failing point
            // of a uniform scan from the start, then bisection against the last good one.
            let at = |i: u32| u0 + (bad - u0) * (f64::from(i) / 1024.0);
            // What the quadrature found: a point that is not finite, or a speed |C'|
            // that is not (its length overflows; found by review: the scan looked for
            // the first only, found none and named the start).
            let fails = |u: f64| !c.eval(u).is_finite() || !c.tangent(u).norm().is_finite();
            let u = match (0..=1024).find(|&i| fails(at(i))) {
                Some(0) | None => at(0).min(bad),
                Some(i) => {
                    let (mut good, mut bad) = (at(i - 1), at(i));
                    for _ in 0..200 {
                        let m = 0.5 * (good + bad);
                        if !(m > good && m < bad) {
                            break;
                        }
                        if fails(m) {
                            bad = m;
                        } else {
                            good = m;
                        }
                    }
                    bad
                }
            };
            non_finite_at(c, u)
        };

        // First pass: coarse estimate of the length.
        let c: &dyn Curve = curve.as_ref();
        let mut speed = |v: f64| c.tangent(v).norm();
        // Each initial interval with its quadrature, which the second pass reuses.
        let mut initial: Vec<(f64, f64, Gk15)> =
            Vec::with_capacity(INITIAL_SPLIT * (cuts.len() - 1));
        let mut l0 = 0.0;
        for w in cuts.windows(2) {
            let h = (w[1] - w[0]) / INITIAL_SPLIT as f64;
            for i in 0..INITIAL_SPLIT {
                let a = w[0] + h * i as f64;
                let b = if i + 1 == INITIAL_SPLIT { w[1] } else { a + h };
                let r = gk15(&mut speed, a, b);
                if !r.finite {
                    return Err(non_finite(c, r.bad_x));
                }
                l0 += r.value;
                initial.push((a, b, r));
            }
        }
        if !(l0 >= ZERO_LENGTH) {
            // Not zero length when the ends are apart: the quadrature missed an abrupt
            // change between its nodes (t^1e6 moves only in the last 1e-5 of [0, 1]).
            let chord = (c.position(u1) - c.position(u0)).norm();
            if chord > ZERO_LENGTH {
                return Err(PathError::NoConvergence {
                    field: String::new(),
                    kind: kind.into(),
                    tolerance,
                    detail: format!(
                        "its ends are {} m apart but its speed integrates to {} m: it changes too abruptly between u = {} and u = {} (a jump in a formula?)",
                        Num(chord),
                        Num(l0),
                        Num(u0),
                        Num(u1)
                    ),
                });
            }
            return Err(PathError::ZeroLength {
                field: String::new(),
                kind: kind.into(),
                length: l0,
            });
        }

        // Second pass: adaptive bisection to the local tolerance.
        let per_u = 0.5 * tolerance * l0 / (u1 - u0);
        // Room for two levels of bisection of every initial interval without regrowth.
        let room = 4 * initial.len() + 1;
        let mut us = Vec::with_capacity(room);
        us.push(u0);
        let mut ss = Vec::with_capacity(room);
        ss.push(0.0);
        // Per interval: its constant speed |C'| where the curve claims one and |C'| at
        // nine points inside (an end may belong to the next piece of a composite) and
        // the interval's mean speed agree with it to 1e-12 (relative), else 0.
        let mut uniform = Vec::with_capacity(room);
        let agrees = |x: f64, g: f64| (x - g).abs() <= 1e-12 * g;
        let confirmed = |a: f64, b: f64, mean: f64, g: f64| {
            g.is_finite()
                && g > 0.0
                && agrees(mean, g)
                && (0..9).all(|i| {
                    agrees(
                        c.tangent(a + (b - a) * (f64::from(i) + 0.5) / 9.0).norm(),
                        g,
                    )
                })
        };
        let mut err = 0.0;
        // The intervals this curve may take: fewer for costly formulas (see
        // `Curve::evaluation_cost`), at least MIN_BUDGET and 128 per piece between
        // breakpoints (a composite of many costly segments needs some in each).
        let budget = (MAX_TABLE_INTERVALS / c.evaluation_cost().max(1))
            .max(MIN_BUDGET)
            .max(128 * (cuts.len() - 1))
            .min(MAX_TABLE_INTERVALS);
        // Intervals still to settle: ends, bisection depth, and the quadrature when
        // the first pass has it already (the same rule on the same interval).
        let mut stack: Vec<(f64, f64, u32, Option<Gk15>)> = Vec::with_capacity(initial.len() + 64);
        for &(a, b, r) in initial.iter().rev() {
            stack.push((a, b, 0, Some(r)));
        }
        while let Some((a, b, depth, known)) = stack.pop() {
            if us.len() + stack.len() > budget {
                let why = if budget < MAX_TABLE_INTERVALS {
                    format!(
                        ", the budget for formulas as long as these: {MAX_TABLE_INTERVALS} for short ones"
                    )
                } else {
                    String::new()
                };
                return Err(PathError::NoConvergence {
                    field: c.segment_at(a).map(|(f, _, _)| f).unwrap_or_default(),
                    kind: kind.into(),
                    tolerance,
                    detail: format!(
                        "more than {budget} intervals would be needed{why} (still refining near u = {})",
                        Num(a)
                    ),
                });
            }
            let r = match known {
                Some(r) => r,
                None => gk15(&mut speed, a, b),
            };
            if !r.finite {
                return Err(non_finite(c, r.bad_x));
            }
            let m = 0.5 * (a + b);
            if r.error <= per_u * (b - a) || depth >= MAX_DEPTH || !(m > a && m < b) {
                let last = *ss.last().unwrap_or(&0.0);
                us.push(b);
                ss.push(last + r.value);
                err += r.error;
                let g = c
                    .constant_speed_between(a, b)
                    .filter(|&g| confirmed(a, b, r.value / (b - a), g));
                uniform.push(g.unwrap_or(0.0));
            } else {
                stack.push((m, b, depth + 1, None));
                stack.push((a, m, depth + 1, None));
            }
        }
        // Every node must give a finite point with finite derivatives.
        for w in us.windows(2) {
            for v in [w[0], 0.5 * (w[0] + w[1])] {
                if !c.eval(v).is_finite() {
                    return Err(non_finite(c, v));
                }
            }
        }
        if !c.eval(u1).is_finite() {
            return Err(non_finite(c, u1));
        }
        let length = *ss.last().unwrap_or(&0.0);
        if !(length >= ZERO_LENGTH) {
            return Err(PathError::ZeroLength {
                field: String::new(),
                kind: kind.into(),
                length,
            });
        }
        if !(err <= tolerance * length) {
            return Err(PathError::NoConvergence {
                field: String::new(),
                kind: kind.into(),
                tolerance,
                detail: format!(
                    "the error estimate {} m exceeds tolerance · length = {} m (the speed |C'| is not integrable to this accuracy)",
                    Num(err),
                    Num(tolerance * length)
                ),
            });
        }
        Ok(Path {
            curve,
            tolerance,
            u: us,
            s: ss,
            error_bound: err,
            uniform,
        })
    }

    /// Builds the table with [`DEFAULT_TOLERANCE`].
    ///
    /// # Errors
    /// As [`Path::new`].
    pub fn with_default_tolerance(curve: Box<dyn Curve>) -> Result<Path, PathError> {
        Path::new(curve, DEFAULT_TOLERANCE)
    }

    /// The underlying curve.
    #[must_use]
    pub fn curve(&self) -> &dyn Curve {
        self.curve.as_ref()
    }

    /// Total arc length L, m.
    #[must_use]
    pub fn length(&self) -> f64 {
        *self.s.last().unwrap_or(&0.0)
    }

    /// The requested relative tolerance of the arc length.
    #[must_use]
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Σ |K15 − G7| over the table: an estimated upper bound of |L − L_exact|, m.
    ///
    /// An estimate from the curve's values at the quadrature nodes: a feature of
    /// |C'| narrower than the spacing of the nodes (a dip or spike of the parameter
    /// speed between them, e.g. a formula with a tanh step 1e-5 wide) is not seen,
    /// and the true error can then be far larger than this.
    #[must_use]
    pub fn error_bound(&self) -> f64 {
        self.error_bound
    }

    /// The curve's speed |C'| (m per unit of u) when it is constant
    /// ([`Curve::constant_speed`]) and every table interval confirmed it, so that
    /// [`Path::locate`] inverts s = |C'|·(u − u0) in closed form; `None` otherwise.
    #[must_use]
    pub fn constant_speed(&self) -> Option<f64> {
        let g = self.curve.constant_speed()?;
        self.uniform.iter().all(|&x| x == g).then_some(g)
    }

    /// The constant speed |C'| (m per unit of u) of the table interval that holds
    /// arc length `s` (m; clamped to [0, L]) when the curve has one there and the
    /// quadrature confirmed it, e.g. on the lines and arcs of a composite path (where
    /// [`Path::locate`] is then in closed form); `None` otherwise.
    #[must_use]
    pub fn constant_speed_at(&self, s: f64) -> Option<f64> {
        let g = self.uniform[self.interval_of_s(self.clamp_s(s), 0)];
        (g > 0.0).then_some(g)
    }

    /// Number of table intervals.
    #[must_use]
    pub fn table_len(&self) -> usize {
        self.u.len() - 1
    }

    /// The parameter domain (u0, u1) of the curve.
    #[must_use]
    pub fn domain(&self) -> (f64, f64) {
        (self.u[0], *self.u.last().unwrap_or(&self.u[0]))
    }

    /// The job-file name of the path type.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        self.curve.kind()
    }

    /// The smoothness class of the curve.
    #[must_use]
    pub fn continuity(&self) -> Continuity {
        self.curve.continuity()
    }

    /// C(u) and its first three derivatives (shorthand for `curve().eval(u)`).
    #[must_use]
    pub fn eval(&self, u: f64) -> CurvePoint {
        self.curve.eval(u)
    }

    /// The interval index k with u_k ≤ u ≤ u_{k+1} (u inside the domain).
    fn interval_of_u(&self, u: f64) -> usize {
        let n = self.u.len() - 1;
        self.u
            .partition_point(|&x| x <= u)
            .saturating_sub(1)
            .min(n - 1)
    }

    /// s(u) for u inside interval k.
    fn s_in(&self, k: usize, u: f64) -> f64 {
        let a = self.u[k];
        if u <= a {
            return self.s[k];
        }
        if u >= self.u[k + 1] {
            return self.s[k + 1];
        }
        let c = self.curve.as_ref();
        self.s[k] + k15(&mut |v: f64| c.tangent(v).norm(), a, u)
    }

    /// Arc length from u0 to u, m (u clamped to the domain). No allocation.
    #[must_use]
    pub fn s_at(&self, u: f64) -> f64 {
        let (u0, u1) = self.domain();
        if u.is_nan() || u <= u0 {
            return 0.0;
        }
        if u >= u1 {
            return self.length();
        }
        let k = self.interval_of_u(u);
        self.s_in(k, u)
    }

    /// The arc length from `a` to `b` (a ≤ b, both in the domain), m, integrated
    /// afresh without the table's values: |C'| by adaptive G7–K15 from 16 equal
    /// pieces of [a, b], cut again at every table node inside (so that a long span
    /// starts no coarser than the table), each bisected until its error estimate is
    /// below 1e-10 of its value (at most 24 levels deep, and at most 2000 G7–K15
    /// rules plus 8 per table node inside). A second algorithm for the table's
    /// `s_at(b) − s_at(a)`, finer than the table's nodes across a short stretch (e.g.
    /// between two samples): the checks use it where the motion suggests the table
    /// is wrong. `None` where |C'| is not finite, or where the rules ran out before
    /// every piece met its tolerance, or for a span that is not inside the domain
    /// in order (a NaN end too): the length is then not known (found by
    /// review: the budget, spent depth-first on the first pieces, left the rest
    /// unrefined, and [0, 3] of a rippled curve came out 2.3% short, a false
    /// disagreement with the table). No allocation.
    #[must_use]
    pub fn arc_between(&self, a: f64, b: f64) -> Option<f64> {
        // Outside the domain, reversed, or NaN: not known (found by review: NaN gave
        // 0, and a span beyond the ends integrated the curve's extrapolation).
        let (u0, u1) = self.domain();
        if !(u0 <= a && a <= b && b <= u1) {
            return None;
        }
        struct Budget {
            rules: usize,
            exhausted: bool,
        }
        fn rec<F: FnMut(f64) -> f64>(
            f: &mut F,
            a: f64,
            b: f64,
            depth: u32,
            budget: &mut Budget,
        ) -> f64 {
            let r = gk15(f, a, b);
            if !r.finite {
                return f64::NAN;
            }
            budget.rules = budget.rules.saturating_sub(1);
            if r.error <= 1e-10 * r.value.abs() || depth >= 24 {
                return r.value;
            }
            if budget.rules == 0 {
                budget.exhausted = true;
                return r.value;
            }
            let m = 0.5 * (a + b);
            rec(f, a, m, depth + 1, budget) + rec(f, m, b, depth + 1, budget)
        }
        let c = self.curve.as_ref();
        let mut speed = |v: f64| c.tangent(v).norm();
        // The table nodes strictly inside (a, b): indices first..last.
        let first = self.u.partition_point(|&x| x <= a);
        let last = self.u.partition_point(|&x| x < b).max(first);
        let mut budget = Budget {
            rules: 2000 + 8 * (last - first),
            exhausted: false,
        };
        let pieces = 16u32;
        let h = (b - a) / f64::from(pieces);
        let (mut node, mut from, mut sum) = (first, a, 0.0);
        for i in 0..pieces {
            let to = if i + 1 == pieces {
                b
            } else {
                a + h * f64::from(i + 1)
            };
            while node < last && self.u[node] < to {
                if self.u[node] > from {
                    sum += rec(&mut speed, from, self.u[node], 0, &mut budget);
                    from = self.u[node];
                }
                node += 1;
            }
            if to > from {
                sum += rec(&mut speed, from, to, 0, &mut budget);
                from = to;
            }
        }
        (sum.is_finite() && !budget.exhausted).then_some(sum)
    }

    /// A cursor at the start of the path, for sequential [`Path::locate`] calls.
    #[must_use]
    pub fn cursor(&self) -> ArcCursor {
        let u0 = self.u[0];
        ArcCursor::at(0, u0, 0.0, &self.curve.eval(u0))
    }

    /// `s` clamped to [0, L] (m), NaN as 0.
    #[inline]
    fn clamp_s(&self, s: f64) -> f64 {
        if s.is_nan() {
            0.0
        } else {
            crate::math::clamp(s, 0.0, self.length())
        }
    }

    /// The interval index k with s_k ≤ s < s_{k+1} (the last: s ≤ s_N), starting
    /// from the cursor's.
    #[inline(always)]
    fn interval_of_s(&self, s: f64, hint: usize) -> usize {
        let n = self.u.len() - 1;
        if hint < n {
            // Forward or backward walk of a few intervals, else binary search.
            let mut k = hint;
            for _ in 0..4 {
                if s < self.s[k] {
                    if k == 0 {
                        return 0;
                    }
                    k -= 1;
                } else if s >= self.s[k + 1] {
                    // At a node, the interval it begins (as the binary search
                    // below, and as a composite's curve takes the segment that
                    // begins at a breakpoint): found by review, a line-arc joint
                    // on a sample was located in the line's interval and evaluated
                    // on the arc, |ṗ| 0.05 of ṡ there.
                    if k + 1 == n {
                        return k;
                    }
                    k += 1;
                } else {
                    return k;
                }
            }
        }
        self.s
            .partition_point(|&x| x <= s)
            .saturating_sub(1)
            .min(n - 1)
    }

    /// The parameter u with s(u) = s, and the curve point there.
    ///
    /// `s` is clamped to [0, L] (NaN counts as 0). `cursor` is read as a warm start and
    /// updated; when s increases in steps of a few table intervals or less, a call
    /// costs O(1): usually one evaluation of C (the Hermite step of the type
    /// documentation), two just past a table node (the node and the step), else one
    /// or two Newton steps of 16 evaluations of C'. On a
    /// curve of constant speed g ([`Curve::constant_speed`]: a line, an arc, a helix)
    /// it is u = u0 + s/g and one evaluation of C, with g' = g'' = 0. Result:
    /// |s(u) − s| ≤ 1e-12 · L (+ rounding). No allocation.
    ///
    /// Where C' is not finite somewhere between the table's points (which were all
    /// finite when the path was built) so that s(u) cannot be computed, the result
    /// is a parameter where C' is not finite, with its point: check
    /// `point.is_finite()` (the planner does, and names the place).
    #[inline]
    pub fn locate(&self, s: f64, cursor: &mut ArcCursor) -> Located {
        match self.route(s, cursor) {
            Route::Uniform { k, g, s } => self.locate_uniform(k, g, s, cursor),
            Route::Node { k, u, s_u } => self.settle(k, u, s_u, cursor),
            Route::Inside { k, s, tol } => {
                if k == cursor.k + 1
                    && s >= cursor.s
                    && let Some(done) = self.step_from_node(k, s, tol, cursor)
                {
                    return done;
                }
                let u = self.warm_iterate(k, s, cursor);
                match self.hermite_step(k, s, u, tol, cursor) {
                    Some(done) => done,
                    None => self.newton(k, s, u, tol, cursor),
                }
            }
        }
    }

    /// [`Path::locate`] of four arc lengths `s`, lane i from `cursors[i]`, with the
    /// arithmetic of the warm routes (a constant-speed interval, or a Hermite step
    /// accepted at its first iterate) in the lanes of `kind`: where `done[i]`, lane i
    /// of the result is `locate(s[i], &mut cursors[i])`'s, to the bit, and
    /// `cursors[i]` is advanced as that call advances it. The other lanes need
    /// another route: their cursors are left as they were, and their lanes hold a
    /// copy of a done lane's values (valid numbers, for the caller's lane
    /// arithmetic); when no lane is done, nothing is evaluated and the lanes hold
    /// no result.
    #[inline(always)]
    pub(crate) fn locate_lanes<K: Lanes>(
        &self,
        kind: K,
        s: [f64; LANES],
        cursors: &mut [ArcCursor; LANES],
    ) -> LocatedLanes<K::L> {
        // By column, lane i in each: u, s, tol, u_a, s_a, v_a, v_a', v_a'', drift_a,
        // g (g > 0 on a constant-speed interval, else 0); and the intervals.
        const U: usize = 0;
        const S: usize = 1;
        const TOL: usize = 2;
        const G: usize = 9;
        let mut col = [[0.0; LANES]; 10];
        let mut interval = [0; LANES];
        let mut done = [false; LANES];
        let mut inside = [false; LANES];
        for (i, cur) in cursors.iter().enumerate() {
            let route = self.route(s[i], cur);
            let (u, s, tol, g) = match route {
                Route::Uniform { k, g, s } => {
                    (interval[i], done[i]) = (k, true);
                    (self.uniform_u(k, g, s), s, 0.0, g)
                }
                Route::Inside { k, s, tol } if self.hermite_applies(k, s, cur) => {
                    (interval[i], inside[i]) = (k, true);
                    (0.0, s, tol, 0.0)
                }
                _ => continue,
            };
            let c = [
                u,
                s,
                tol,
                cur.u,
                cur.s,
                cur.speed,
                cur.dspeed,
                cur.ddspeed,
                cur.drift,
                g,
            ];
            for (column, c) in col.iter_mut().zip(c) {
                column[i] = c;
            }
        }
        let lanes = |col: &[[f64; LANES]; 10], j: usize| kind.load(col[j]);
        // The lanes inside an interval: the predictor (their cursors' speeds are > 0).
        if inside.contains(&true) {
            let (u_a, ds) = (lanes(&col, 3), lanes(&col, S) - lanes(&col, 4));
            let speed = [lanes(&col, 5), lanes(&col, 6), lanes(&col, 7)];
            let taylor = K::store(predictor(u_a, ds, speed));
            for i in 0..LANES {
                if inside[i] {
                    let (k, cur) = (interval[i], &cursors[i]);
                    let u = self.first_iterate(k, col[S][i], taylor[i]);
                    col[U][i] = u;
                    done[i] = u >= cur.u && u < self.u[k + 1];
                }
            }
        }
        let mut c = CurvePoints4::default();
        if let Some(model) = done.iter().position(|&d| d) {
            for i in 0..LANES {
                if !done[i] {
                    for column in &mut col {
                        column[i] = column[model];
                    }
                }
            }
            c = self.curve.eval4(col[U]);
        }
        let col_l = |j: usize| kind.load(col[j]);
        // Written out (see `lanes::load3`).
        let v = |x: &[[f64; LANES]; 3]| [kind.load(x[0]), kind.load(x[1]), kind.load(x[2])];
        let point = [v(&c.p), v(&c.d1), v(&c.d2), v(&c.d3)];
        let (u, s_l, tol) = (col_l(U), col_l(S), col_l(TOL));
        let b = speed_derivatives_of(&point[1], &point[2], &point[3]);
        let a = [col_l(5), col_l(6), col_l(7)];
        let [s_u, drift] = hermite_rule(u - col_l(3), a, b, col_l(4), col_l(8));
        let f = s_u - s_l;
        let accepted = b[0].gt(u.lit(0.0)) & drift.le(u.lit(0.5) * tol) & f.abs().le(tol - drift);
        let g = col_l(G);
        let uniform = g.gt(u.lit(0.0));
        let zero = u.lit(0.0);
        let speed = [
            K::L::select(uniform, g, b[0]),
            K::L::select(uniform, zero, b[1]),
            K::L::select(uniform, zero, b[2]),
        ];
        // The cursors' arc lengths and drifts: a constant-speed interval's are s and 0.
        let ok = K::store(K::L::select(accepted | uniform, u.lit(1.0), zero));
        let s_u = K::store(K::L::select(uniform, s_l, s_u));
        let drift = K::store(K::L::select(uniform, zero, drift));
        let sp = [K::store(speed[0]), K::store(speed[1]), K::store(speed[2])];
        for i in 0..LANES {
            done[i] &= ok[i] == 1.0;
            if done[i] {
                let speed_i = [sp[0][i], sp[1][i], sp[2][i]];
                cursors[i] = ArcCursor::after(interval[i], col[U][i], s_u[i], speed_i, drift[i]);
            }
        }
        LocatedLanes {
            u,
            point,
            speed,
            done,
        }
    }

    /// The route of [`Path::locate`] for `s` (clamped to [0, L]) from `cursor`.
    #[inline(always)]
    fn route(&self, s: f64, cursor: &ArcCursor) -> Route {
        let length = self.length();
        let s = self.clamp_s(s);
        let k = self.interval_of_s(s, cursor.k);
        let g = self.uniform[k];
        if g > 0.0 {
            return Route::Uniform { k, g, s };
        }
        let (lo, hi) = (self.u[k], self.u[k + 1]);
        let (s_lo, s_hi) = (self.s[k], self.s[k + 1]);
        // (s is in [0, L], so max(|s|, L) is L.)
        let tol = INVERSION_TOL * length + 8.0 * f64::EPSILON * length;
        let near = tol.min(0.5 * (s_hi - s_lo));
        if s - s_lo <= near {
            return Route::Node {
                k,
                u: lo,
                s_u: s_lo,
            };
        }
        if s_hi - s <= near {
            return Route::Node {
                k,
                u: hi,
                s_u: s_hi,
            };
        }
        Route::Inside { k, s, tol }
    }

    /// [`Path::locate`] just past the node u_k, from the interval before (a Hermite
    /// step does not cross a node): the Hermite step from the node itself, where s
    /// is the table's, with `cursor` moved there on success; `None` (cursor left as
    /// it was) where it declines, for the K15 route. Out of line, so that the common
    /// route keeps its Hermite step inline.
    #[inline(never)]
    fn step_from_node(
        &self,
        k: usize,
        s: f64,
        tol: f64,
        cursor: &mut ArcCursor,
    ) -> Option<Located> {
        let lo = self.u[k];
        let mut node = ArcCursor::at(k, lo, self.s[k], &self.curve.eval(lo));
        let u = self.warm_iterate(k, s, &node);
        let done = self.hermite_step(k, s, u, tol, &mut node)?;
        *cursor = node;
        Some(done)
    }

    /// [`Path::first_iterate`] from `cursor`'s prediction.
    #[inline(always)]
    fn warm_iterate(&self, k: usize, s: f64, cursor: &ArcCursor) -> f64 {
        let (v, u_a, ds) = (cursor.speed, cursor.u, s - cursor.s);
        let taylor = predictor(u_a, ds, [v, cursor.dspeed, cursor.ddspeed]);
        self.first_iterate(k, s, if v > 0.0 { taylor } else { f64::NAN })
    }

    /// The first iterate for `s` inside interval `k`: the cursor's Taylor
    /// prediction `taylor` ([`predictor`]; NaN where the cursor's speed is not > 0)
    /// where it falls inside the interval, else linear interpolation in it.
    #[inline(always)]
    fn first_iterate(&self, k: usize, s: f64, taylor: f64) -> f64 {
        let (lo, hi) = (self.u[k], self.u[k + 1]);
        if taylor > lo && taylor < hi {
            taylor
        } else {
            interpolated(s, [self.s[k], self.s[k + 1]], [lo, hi])
        }
    }

    /// The parameter at arc length `s` in table interval `k`, where the curve's speed
    /// is the constant `g` (see [`Path::locate_uniform`]).
    #[inline(always)]
    fn uniform_u(&self, k: usize, g: f64, s: f64) -> f64 {
        let (lo, hi) = (self.u[k], self.u[k + 1]);
        crate::math::clamp(lo + (s - self.s[k]) / g, lo, hi)
    }

    /// [`Path::locate`] in table interval `k`, where the curve's speed is the
    /// constant `g` (m per unit of u), for `s` in it: s = s_k + g·(u − u_k) exactly,
    /// so u = u_k + (s − s_k)/g, and g' = g'' = 0.
    #[inline]
    fn locate_uniform(&self, k: usize, g: f64, s: f64, cursor: &mut ArcCursor) -> Located {
        let u = self.uniform_u(k, g, s);
        let point = self.curve.eval(u);
        *cursor = ArcCursor::after(k, u, s, [g, 0.0, 0.0], 0.0);
        Located {
            u,
            point,
            speed: [g, 0.0, 0.0],
        }
    }

    /// The end of [`Path::locate`] at parameter `u` of interval `k` with arc length
    /// `s_u`: the curve point there, and the cursor moved to it.
    #[inline]
    fn settle(&self, k: usize, u: f64, s_u: f64, cursor: &mut ArcCursor) -> Located {
        let point = self.curve.eval(u);
        *cursor = ArcCursor::at(k, u, s_u, &point);
        Located {
            u,
            point,
            speed: [cursor.speed, cursor.dspeed, cursor.ddspeed],
        }
    }

    /// [`Path::locate`] where the warm step declines: safeguarded Newton on
    /// s(u) − s with s(u) by K15 on interval `k` (bracket [u_k, u_k+1], bisection when
    /// a step leaves it), from `u`.
    #[cold]
    #[inline(never)]
    fn newton(&self, k: usize, s: f64, mut u: f64, tol: f64, cursor: &mut ArcCursor) -> Located {
        let (mut lo, mut hi) = (self.u[k], self.u[k + 1]);
        let c = self.curve.as_ref();
        let mut s_u = self.s_in(k, u);
        // The previous step's length, for the guard below (Numerical Recipes'
        // rtsafe): the bracket's width at first.
        let mut last_step = hi - lo;
        for i in 0..100 {
            if !s_u.is_finite() {
                return self.not_finite(k, u);
            }
            let f = s_u - s;
            if f.abs() <= tol {
                break;
            }
            if f > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let sp = c.tangent(u).norm();
            if !sp.is_finite() {
                return self.not_finite(k, u);
            }
            let mut next = u - f / sp;
            // Bisect when the step leaves the bracket or, after a few steps, when
            // it does not halve the previous one: |C'| is then not the slope of
            // s(u) there, and Newton could wander inside the bracket for all its
            // iterations (found by review: 100 iterations of 16 evaluations each and
            // a result 4e-4 m off at path.tolerance = 1e-2).
            let slow = i >= NEWTON_FREE_STEPS && 2.0 * (next - u).abs() > last_step;
            if !(next > lo && next < hi) || slow {
                next = 0.5 * (lo + hi);
            }
            last_step = (next - u).abs();
            if next == u || !(hi > lo) {
                break;
            }
            u = next;
            s_u = self.s_in(k, u);
        }
        self.settle(k, u, s_u, cursor)
    }

    /// The result of [`Path::locate`] where s(u) cannot be computed because |C'| is
    /// not finite somewhere in [u_k, u] (between the table's points, which were all
    /// finite): a parameter where C' is not finite (`u` itself, else the first K15
    /// node of [u_k, u] that is not), with its point, whose C' is not finite, so that
    /// the caller sees a curve that is not finite there instead of a parameter for
    /// the wrong arc length. The cursor is left as it was.
    #[cold]
    #[inline(never)]
    fn not_finite(&self, k: usize, u: f64) -> Located {
        let c = self.curve.as_ref();
        let bad = if c.tangent(u).norm().is_finite() {
            let q = gk15(&mut |v: f64| c.tangent(v).norm(), self.u[k], u);
            if q.finite { u } else { q.bad_x }
        } else {
            u
        };
        let mut point = c.eval(bad);
        point.d1 = c.tangent(bad);
        Located {
            u: bad,
            point,
            speed: [0.0; 3],
        }
    }

    /// The warm sequential step of [`Path::locate`]: from the cursor at (u_a, s_a)
    /// inside interval `k` to the parameter u ≥ u_a with s(u) = `s`, starting at the
    /// predictor `u`, with s(u) = s_a + ∫_{u_a}^{u} v by the two-point quintic Hermite
    /// rule on v, v', v'' at both ends (exact for quintics; error −h⁷ v⁽⁶⁾/100800),
    /// so each iterate costs one curve evaluation, which is also the result's point.
    ///
    /// Its error estimate is the difference to the cubic Hermite rule (error
    /// −h⁵ v⁽⁴⁾/720, far larger than the quintic's on a smooth piece, so the estimate
    /// is pessimistic); estimates and rounding add up in the cursor's `drift`, which
    /// must stay within half of `tol`, and the result must satisfy
    /// |s(u) − s| ≤ tol − drift, the K15 route's criterion with the drift included.
    /// Otherwise (a cursor in another interval, a backward step, a step too long for
    /// the rule, a stationary or non-finite point, or no convergence in three Newton
    /// steps) it returns None, leaving the cursor as it was, and the caller anchors
    /// on the table with K15. (A cursor on the interval's first node may start it:
    /// a fresh cursor at u0, or the node cursor of [`Path::step_from_node`].) On
    /// success the cursor is advanced to the result.
    #[inline]
    fn hermite_step(
        &self,
        k: usize,
        s: f64,
        mut u: f64,
        tol: f64,
        cur: &mut ArcCursor,
    ) -> Option<Located> {
        let hi = self.u[k + 1];
        if !self.hermite_applies(k, s, cur) {
            return None;
        }
        let budget = 0.5 * tol;
        let a = [cur.speed, cur.dspeed, cur.ddspeed];
        for _ in 0..3 {
            if !(u >= cur.u && u < hi) {
                return None;
            }
            let point = self.curve.eval(u);
            let b = speed_derivatives(&point);
            if !(b[0] > 0.0) {
                return None;
            }
            let [s_u, drift] = hermite_rule(u - cur.u, a, b, cur.s, cur.drift);
            if !(drift <= budget) {
                return None;
            }
            let f = s_u - s;
            if f.abs() <= tol - drift {
                *cur = ArcCursor::after(k, u, s_u, b, drift);
                return Some(Located { u, point, speed: b });
            }
            u -= f / b[0];
        }
        None
    }

    /// Whether [`Path::hermite_step`] may start from `cur` for `s` in interval `k`:
    /// the cursor in that interval (its first node included), with a speed > 0, and
    /// s not behind it.
    #[inline(always)]
    fn hermite_applies(&self, k: usize, s: f64, cur: &ArcCursor) -> bool {
        cur.k == k && cur.u >= self.u[k] && cur.u < self.u[k + 1] && cur.speed > 0.0 && s >= cur.s
    }

    /// u(s) from a cold start (a fresh cursor). See [`Path::locate`].
    #[must_use]
    pub fn u_at(&self, s: f64) -> f64 {
        let mut c = self.cursor();
        self.locate(s, &mut c).u
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    /// Parabola C(u) = (u, a u², 0), u ∈ [0, x1].
    #[derive(Debug)]
    struct Parabola {
        a: f64,
        x1: f64,
    }
    impl Curve for Parabola {
        fn domain(&self) -> (f64, f64) {
            (0.0, self.x1)
        }
        fn eval(&self, u: f64) -> CurvePoint {
            CurvePoint {
                p: Vec3::new(u, self.a * u * u, 0.0),
                d1: Vec3::new(1.0, 2.0 * self.a * u, 0.0),
                d2: Vec3::new(0.0, 2.0 * self.a, 0.0),
                d3: Vec3::zeros(),
            }
        }
        fn kind(&self) -> &'static str {
            "test-parabola"
        }
    }
    /// A curve that claims a constant speed it does not have: the parabola, or a
    /// helix whose frame is not orthonormal (its fields are public).
    #[derive(Debug)]
    struct Claims<C: Curve> {
        inner: C,
        speed: f64,
    }
    impl<C: Curve> Curve for Claims<C> {
        fn domain(&self) -> (f64, f64) {
            self.inner.domain()
        }
        fn eval(&self, u: f64) -> CurvePoint {
            self.inner.eval(u)
        }
        fn kind(&self) -> &'static str {
            "test-claims"
        }
        fn constant_speed(&self) -> Option<f64> {
            Some(self.speed)
        }
    }

    #[test]
    fn a_false_constant_speed_claim_is_refused_and_the_table_inverts() {
        // The parabola's speed ranges over [1, √5]; claims at both ends and between.
        let (a, x1) = (1.0, 1.0);
        for speed in [1.0, 5f64.sqrt(), 1.5, parabola_length(a, x1) / x1] {
            let path = Path::new(
                Box::new(Claims {
                    inner: Parabola { a, x1 },
                    speed,
                }),
                1e-10,
            )
            .unwrap();
            assert_eq!(path.constant_speed(), None, "claimed {speed}");
            let s = 0.3 * path.length();
            let u = path.u_at(s);
            let exact = parabola_length(a, u);
            assert!(
                (exact - s).abs() <= 1e-11,
                "claimed {speed}: {exact} vs {s}"
            );
        }
        // A helix with e1 and e2 not quite orthogonal (within the frame tolerance of
        // `Helix::validate`, which refuses more): |C'| varies, by about 1e-7
        // relative, so the claim (from the formula for an orthonormal frame) is
        // refused too, and the table's inversion is exact for the curve as it is.
        let mut helix =
            crate::path::Helix::new(Vec3::new(0.3, 0.0, 0.1), 0.05, 0.02, 2.0, 0.0, Vec3::z())
                .unwrap();
        let good = Path::new(Box::new(helix), 1e-10).unwrap();
        assert!(good.constant_speed().is_some());
        helix.e2 = (helix.e2 + helix.e1 * (0.5 * crate::path::FRAME_TOLERANCE)).normalize();
        let skewed = Path::new(Box::new(helix), 1e-10).unwrap();
        assert_eq!(skewed.constant_speed(), None);
        let s = 0.3 * skewed.length();
        let u = skewed.u_at(s);
        // The arc length to u by composite Simpson (an independent quadrature).
        let n = 20_000;
        let h = u / f64::from(n);
        let speed = |k: i32| helix.tangent(f64::from(k) * h).norm();
        let simpson = (1..n).map(|k| speed(k) * if k % 2 == 1 { 4.0 } else { 2.0 });
        let direct = h / 3.0 * (speed(0) + speed(n) + simpson.sum::<f64>());
        assert!(
            (direct - s).abs() <= 1e-11 * skewed.length(),
            "{direct} vs {s}"
        );
        // A true claim is kept: a line from (0.3, 0.1, 0) to (0.1, 0.3, 0.2) has
        // |C'| = 0.2·√3 and u = s / |C'|.
        let from = Vec3::new(0.3, 0.1, 0.0);
        let line = crate::path::Line::new(from, Vec3::new(0.1, 0.3, 0.2)).unwrap();
        let g = 0.2 * 3f64.sqrt();
        let path = Path::new(Box::new(line), 1e-10).unwrap();
        let claimed = path.constant_speed().unwrap();
        assert!(
            (claimed - g).abs() <= 2.0 * f64::EPSILON * g,
            "{claimed} vs {g}"
        );
        for i in 0..=10 {
            let s = path.length() * f64::from(i) / 10.0;
            let u = path.u_at(s);
            assert!((u - s / g).abs() <= 4.0 * f64::EPSILON, "{u} vs {}", s / g);
        }
    }

    /// Closed form: ∫_0^X sqrt(1 + 4a²x²) dx = X sqrt(1+4a²X²)/2 + asinh(2aX)/(4a).
    fn parabola_length(a: f64, x: f64) -> f64 {
        0.5 * x * (1.0 + 4.0 * a * a * x * x).sqrt() + (2.0 * a * x).asinh() / (4.0 * a)
    }

    /// C(u) = (u³, u, 0)·scale with a configurable domain, or a NaN region.
    #[derive(Debug)]
    struct Test {
        domain: (f64, f64),
        cube: bool,
        nan_above: f64,
        scale: f64,
    }
    impl Curve for Test {
        fn domain(&self) -> (f64, f64) {
            self.domain
        }
        fn eval(&self, u: f64) -> CurvePoint {
            let k = self.scale;
            let mut p = if self.cube {
                CurvePoint {
                    p: Vec3::new(u * u * u, 0.0, 0.0) * k,
                    d1: Vec3::new(3.0 * u * u, 0.0, 0.0) * k,
                    d2: Vec3::new(6.0 * u, 0.0, 0.0) * k,
                    d3: Vec3::new(6.0, 0.0, 0.0) * k,
                }
            } else {
                CurvePoint {
                    p: Vec3::new(u, 0.0, 0.0) * k,
                    d1: Vec3::x() * k,
                    ..Default::default()
                }
            };
            if u > self.nan_above {
                p.d1.y = (self.nan_above - u).sqrt();
            }
            p
        }
        fn kind(&self) -> &'static str {
            "test"
        }
        fn diagnose(&self, u: f64) -> Option<String> {
            (u > self.nan_above).then(|| format!("sqrt of {}", self.nan_above - u))
        }
    }

    #[test]
    fn parabola_length_at_every_tolerance() {
        for &(a, x1) in &[(1.0, 1.0), (3.0, 2.0), (0.05, 10.0)] {
            let exact = parabola_length(a, x1);
            for e in 6..=12 {
                let tol = 10f64.powi(-e);
                let p = Path::new(Box::new(Parabola { a, x1 }), tol).unwrap();
                let err = (p.length() - exact).abs();
                assert!(
                    err <= tol * exact + 1e-14 * exact,
                    "a={a} tol={tol:e}: err {err:e}"
                );
                assert!(p.error_bound() <= 0.5 * tol * exact * 1.01 + 1e-15);
            }
        }
    }

    #[test]
    fn s_at_matches_closed_form_inside() {
        let p = Path::new(Box::new(Parabola { a: 2.0, x1: 1.5 }), 1e-12).unwrap();
        let mut x = 0.0;
        while x <= 1.5 {
            let e = (p.s_at(x) - parabola_length(2.0, x)).abs();
            assert!(e < 1e-12 * p.length(), "x={x}: {e:e}");
            x += 0.0137;
        }
        assert_eq!(p.s_at(-1.0), 0.0);
        assert_eq!(p.s_at(9.0), p.length());
    }

    #[test]
    fn inverse_round_trip_sequential_and_cold() {
        let p = Path::new(Box::new(Parabola { a: 2.0, x1: 1.5 }), 1e-10).unwrap();
        let l = p.length();
        // u(s(u)) = u on pseudo-random u (fixed LCG seed).
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        for _ in 0..500 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let u = 1.5 * ((state >> 11) as f64 / (1u64 << 53) as f64);
            let back = p.u_at(p.s_at(u));
            assert!((back - u).abs() < 1e-11, "u={u} back={back}");
        }
        // Sequential == cold, and |s(u) - s| small.
        let mut cur = p.cursor();
        let n = 2000;
        for i in 0..=n {
            let s = l * f64::from(i) / f64::from(n);
            let seq = p.locate(s, &mut cur);
            let cold = p.u_at(s);
            assert!((seq.u - cold).abs() < 1e-11, "s={s}");
            assert!((p.s_at(seq.u) - s).abs() <= 2e-12 * l, "s={s}");
            assert_eq!(seq.point, p.eval(seq.u));
            // Independent check: x(s) from the closed form by bisection.
            let (mut lo, mut hi) = (0.0, 1.5);
            for _ in 0..200 {
                let m = 0.5 * (lo + hi);
                if parabola_length(2.0, m) < s {
                    lo = m
                } else {
                    hi = m
                }
            }
            assert!((seq.u - 0.5 * (lo + hi)).abs() < 1e-10, "s={s}");
        }
    }

    #[test]
    fn located_speed_derivatives_match_the_closed_form() {
        // C = (x, a x², 0): v = √(1 + 4a²x²), v' = 4a²x/v, v'' = 4a²/v³; both the
        // warm (Hermite) route and the cold (K15) route must carry them.
        let a = 2.0;
        let p = Path::new(Box::new(Parabola { a, x1: 1.5 }), 1e-10).unwrap();
        let l = p.length();
        let check = |r: &Located| {
            let x = r.u;
            let v = (1.0 + 4.0 * a * a * x * x).sqrt();
            let want = [v, 4.0 * a * a * x / v, 4.0 * a * a / (v * v * v)];
            for (i, (got, want)) in r.speed.iter().zip(want).enumerate() {
                let e = (got - want).abs();
                assert!(e <= 1e-13 * want.abs().max(1.0), "x={x} i={i}: {e:e}");
            }
        };
        let mut cur = p.cursor();
        for i in 0..=3000 {
            let s = l * f64::from(i) / 3000.0;
            check(&p.locate(s, &mut cur));
            check(&p.locate(s, &mut p.cursor()));
        }
    }

    #[test]
    fn speed_times_du_ds_is_one() {
        let p = Path::new(Box::new(Parabola { a: 1.0, x1: 2.0 }), 1e-12).unwrap();
        let h = 1e-5;
        for i in 1..20 {
            let s = p.length() * f64::from(i) / 20.0;
            let dudz = (p.u_at(s + h) - p.u_at(s - h)) / (2.0 * h);
            let speed = p.eval(p.u_at(s)).d1.norm();
            assert!((speed * dudz - 1.0).abs() < 1e-7, "s={s}: {}", speed * dudz);
        }
    }

    #[test]
    fn backwards_and_jumps_and_clamping() {
        let p = Path::new(Box::new(Parabola { a: 1.0, x1: 2.0 }), 1e-10).unwrap();
        let mut cur = p.cursor();
        for &s in &[3.0, 0.1, 4.5, 4.4, 0.0, -1.0, 1e9, f64::NAN, 2.0] {
            let r = p.locate(s, &mut cur);
            let sc = if s.is_nan() {
                0.0
            } else {
                s.clamp(0.0, p.length())
            };
            assert!((p.s_at(r.u) - sc).abs() <= 2e-12 * p.length(), "s={s}");
        }
    }

    #[test]
    fn zero_speed_point_uses_bisection() {
        // C = (u³, 0, 0) on [-1, 1]: speed 3u² vanishes at u = 0; s(u) = u³ + 1.
        let c = Test {
            domain: (-1.0, 1.0),
            cube: true,
            nan_above: f64::INFINITY,
            scale: 1.0,
        };
        let p = Path::new(Box::new(c), 1e-10).unwrap();
        assert!((p.length() - 2.0).abs() < 2e-10);
        for &s in &[0.5, 1.0, 1.0 + 1e-9, 1.7] {
            let u = p.u_at(s);
            assert!((u * u * u + 1.0 - s).abs() < 1e-11, "s={s} u={u}");
        }
    }

    /// C(u) = (u, a sin(ωu), 0): too many oscillations for the table.
    #[derive(Debug)]
    struct Wiggle;
    impl Curve for Wiggle {
        fn domain(&self) -> (f64, f64) {
            (0.0, 1.0)
        }
        fn eval(&self, u: f64) -> CurvePoint {
            let (a, w) = (1e-8, 1e8);
            let (s, c) = (w * u).sin_cos();
            CurvePoint {
                p: Vec3::new(u, a * s, 0.0),
                d1: Vec3::new(1.0, a * w * c, 0.0),
                d2: Vec3::new(0.0, -a * w * w * s, 0.0),
                d3: Vec3::new(0.0, -a * w * w * w * c, 0.0),
            }
        }
        fn kind(&self) -> &'static str {
            "test-wiggle"
        }
    }

    #[test]
    fn refuses_a_curve_it_cannot_resolve() {
        let e = Path::new(Box::new(Wiggle), 1e-10).unwrap_err();
        assert!(matches!(e, PathError::NoConvergence { .. }), "{e}");
        assert!(e.to_string().contains("loosen path.tolerance"), "{e}");
    }

    /// The same refusal in a segment of a composite names the segment (found by the
    /// hunter: errors of a segment said nothing of which one).
    #[test]
    fn a_segment_it_cannot_resolve_is_named() {
        use crate::path::composite::Composite;
        use crate::path::line::Line;
        let line = Line::new(Vec3::new(-1.0, 0.0, 0.0), Vec3::zeros()).unwrap();
        let c = Composite::new(vec![Box::new(line), Box::new(Wiggle)]).unwrap();
        let e = Path::new(Box::new(c), 1e-10).unwrap_err().prefixed("path.");
        assert!(matches!(e, PathError::NoConvergence { .. }), "{e}");
        assert!(
            e.to_string()
                .starts_with("path.segments[1]: the arc length of the composite path"),
            "{e}"
        );
    }

    #[test]
    fn errors() {
        let ok = || Test {
            domain: (0.0, 1.0),
            cube: false,
            nan_above: f64::INFINITY,
            scale: 1.0,
        };
        for tol in [0.0, -1.0, 1e-16, 0.5, 1e-2, 1.1e-6, f64::NAN] {
            assert!(matches!(
                Path::new(Box::new(ok()), tol),
                Err(PathError::BadTolerance { .. })
            ));
        }
        for d in [
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, f64::INFINITY),
            (f64::NAN, 1.0),
        ] {
            let c = Test { domain: d, ..ok() };
            assert!(matches!(
                Path::new(Box::new(c), 1e-10),
                Err(PathError::BadDomain { .. })
            ));
        }
        let c = Test {
            nan_above: 0.6,
            ..ok()
        };
        let e = Path::new(Box::new(c), 1e-10).unwrap_err();
        match &e {
            PathError::NonFinite { u, detail, .. } => {
                assert!(*u > 0.6 && detail.contains("sqrt of -"), "{e}");
            }
            _ => panic!("{e}"),
        }
        let c = Test { scale: 0.0, ..ok() };
        assert!(matches!(
            Path::new(Box::new(c), 1e-10),
            Err(PathError::ZeroLength { .. })
        ));
        assert!(e.to_string().contains("u = 0.6"), "{e}");
    }
}
