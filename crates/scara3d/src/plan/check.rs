//! Checks at every sample: joint limits, nearness to singularities, and the
//! round-trip error |FK(q) − C(u)|.

use super::peaks::{EVENT, EVENT_SPAN};
use crate::kinematics::lanes::{F4, Real, TrigL, point_from};
use crate::kinematics::sincos_lanes::{Pose, pose_lanes, pose_one, sin_cos_lanes};
use crate::kinematics::{Arm, JointLimits};
use crate::math::Vec3;
use crate::path::{INVERSION_TOL, Path};
use std::sync::Arc;

use super::Sample;

/// Where something happened along the motion.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Place {
    /// Time, s (NaN when the place was found before timing, e.g. while checking
    /// reachability along the path).
    pub t: f64,
    /// Arc length, m.
    pub s: f64,
    /// Curve parameter.
    pub u: f64,
    /// Tool position, m.
    pub p: [f64; 3],
}

impl Place {
    /// Whether `other` is this place to the bit (NaN coordinates included).
    fn same_bits(&self, other: &Place) -> bool {
        let bits = |p: &Place| [p.t, p.s, p.u, p.p[0], p.p[1], p.p[2]].map(f64::to_bits);
        bits(self) == bits(other)
    }

    /// A place from its parts.
    #[must_use]
    pub fn new(t: f64, s: f64, u: f64, p: &Vec3) -> Place {
        Place {
            t,
            s,
            u,
            p: [p.x, p.y, p.z],
        }
    }

    fn of(sample: &Sample) -> Place {
        Place::new(sample.t, sample.s, sample.u, &sample.cart.p)
    }
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = |v: f64| crate::math::fixed(v, 6);
        if self.t.is_finite() {
            write!(f, "t = {} s, ", x(self.t))?;
        }
        write!(
            f,
            "s = {} m, u = {}, p = ({}, {}, {}) m",
            x(self.s),
            x(self.u),
            x(self.p[0]),
            x(self.p[1]),
            x(self.p[2])
        )
    }
}

/// What a violation is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ViolationKind {
    /// A joint angle outside its range (rad).
    Position,
    /// |joint velocity| above its limit (rad/s).
    Velocity,
    /// |joint acceleration| above its limit (rad/s²).
    Acceleration,
    /// |joint jerk| above its limit (rad/s³).
    Jerk,
    /// The tool closer to the yaw axis than the threshold (m).
    NearYawAxis,
    /// The arm nearer stretched or folded than the threshold (|sin(θ2 − θ1)|).
    NearStretchedOrFolded,
    /// A joint velocity jumps at an instant (rad/s): the joint acceleration is
    /// infinite there (a corner of the path, crossed at speed). No motor can follow.
    VelocityJump,
    /// A joint acceleration jumps at an instant (rad/s²) on a joint with a jerk
    /// limit: the joint jerk is infinite there (a curvature step of the path, or a
    /// profile whose acceleration steps, such as trapezoidal).
    AccelerationJump,
    /// The tool moves farther between consecutive samples (the chord, m) than the
    /// arc length advances: the path has a feature finer than its arc-length table
    /// (a jump or a spike in a formula), so the tool would jump.
    ChordExceedsArc,
    /// A joint angle changes by more than π between consecutive samples (rad): a
    /// jump no motor can follow. The planner unwraps every angle, so this is a
    /// backstop that should never fire. Not tested between a coarse output's own
    /// samples, which may lie farther apart than the motion takes to turn by π
    /// (its denser grid is tested; [`Checker::with_step_tests`]).
    Jump,
    /// A joint velocity changes between two consecutive samples by more than its
    /// acceleration limit allows over their interval: the value is the mean
    /// acceleration |Δq̇| / Δt (rad/s²). By the mean value theorem the acceleration
    /// then breaks its limit somewhere between the two samples, or the velocity
    /// jumps: a corner of the path that the planner was not told of (e.g. a formula
    /// with a kink written without `abs`, `min` or `max`, such as `sqrt(x*x)`).
    /// Intervals that hold a breakpoint of the path (a velocity never steps at a
    /// profile switch time) are left to the checks of both sides of that instant
    /// ([`ViolationKind::VelocityJump`]). Not reported by `plan::run` where the
    /// joint's peak acceleration is as large ([`Report::drop_explained_rate_changes`]).
    AccelerationBetweenSamples,
    /// A joint acceleration changes between two consecutive samples by more than
    /// its jerk limit allows over their interval: the value is the mean jerk
    /// |Δq̈| / Δt (rad/s³). The jerk then breaks its limit between the samples, or
    /// the acceleration jumps (a curvature step the planner was not told of).
    /// Intervals that hold a profile switch time or a breakpoint of the path are
    /// left to the checks of both sides of that instant
    /// ([`ViolationKind::AccelerationJump`]). Not reported by `plan::run` where the
    /// joint's peak jerk is as large ([`Report::drop_explained_rate_changes`]).
    JerkBetweenSamples,
    /// The tool's speed |ṗ| differs from the profile's path speed |ṡ| (m/s) by more
    /// than 1e-6 of it (plus 1e-12 m/s): the path's arc length is wrong there, so
    /// the tool does not move as planned (a curve that claims a constant speed it
    /// does not have?). The value is |ṗ|, the limit |ṡ|.
    SpeedError,
    /// The arc length advances between consecutive samples by a different amount
    /// than the path is long between their curve parameters, integrated afresh
    /// (m): the arc-length table is wrong there (a dip of |C'| narrower than the
    /// spacing of its nodes), so the tool lags or leads its planned place. Looked
    /// for where the motion suggests it: the tool's velocities at the two samples
    /// within about 1° of each other, the chord along them (or against them: the
    /// tool moved back), and the arc longer than the chord by more than the
    /// curvature at the samples explains (100 κ²a³/24 for an arc a, plus 1e-6 of
    /// it); it counts when the two lengths differ by more than 1e-6 of the arc
    /// (plus the inversion's tolerance). The value is the table's advance, the
    /// limit the integrated length. Intervals that hold a breakpoint of the path
    /// are left to the checks of both sides of it. A checker without the path
    /// ([`Checker::with_path`]) reports the suspicion itself.
    ArcLengthError,
    /// A joint velocity changes between two consecutive samples by more than
    /// [`STEP_FACTOR`] times what the accelerations at both samples explain
    /// (Δt (|q̈a| + |q̈b|), plus 1e-6 of the velocities and 1e-12 rad/s): a corner of
    /// the path that no breakpoint declares (a kink in a formula written without
    /// `abs`, `min` or `max`, such as `sqrt(x*x)` or `hypot(x, 0)`), whatever the
    /// limits (an infinite acceleration), or an acceleration peak narrower than the
    /// sampling interval. The value is the change (rad/s), the limit the most the
    /// test allows. Tested on every pass but a coarse output's own (its denser grid
    /// is tested), and left out where an instant of [`Checker::with_instants`] (a
    /// breakpoint or a profile switch time) lies in the interval: the checks of its
    /// sides report a step there, and a profile ramp shorter than the interval may
    /// lie between the samples.
    VelocityStepBetweenSamples,
    /// The same for a joint acceleration against the jerks at both samples, on
    /// joints with a jerk limit (as [`ViolationKind::AccelerationJump`]): a
    /// curvature step that no breakpoint declares, or a jerk peak narrower than the
    /// sampling interval (rad/s²).
    AccelerationStepBetweenSamples,
    /// The samples do not resolve a joint's motion between them, so its peaks there
    /// may lie anywhere (found by review: a circle of period 2 s sampled at 0.5 Hz,
    /// every sample at the same phase, read a θ3 limit as kept). Two identities that
    /// a motion smooth on the scale of the interval h keeps to O(h⁵), the
    /// trapezoidal rule with its end correction, q_b − q_a = h (q̇_a + q̇_b)/2 −
    /// h² (q̈_b − q̈_a)/12 and the same one derivative up, fail by more than
    /// [`RESOLUTION`] of the size of their terms (a sinusoid sampled fewer than
    /// about 7 times per period, at any phase; a smooth motion at 1 kHz misses by
    /// 1e-12 or less). The value is the larger of the two defects relative to its
    /// terms, the limit [`RESOLUTION`]. `plan::run` checks the motion again around
    /// such intervals (everywhere when they are too many) on
    /// grids 4, 16, 64 times denser until they resolve it, and reports this only if
    /// the densest does not (or the next would take more instants than allowed):
    /// then the peaks there are not certified. Tested where the
    /// steps between samples are ([`Checker::with_step_tests`]), and left out where
    /// a breakpoint or a profile switch time lies in the interval (the motion may
    /// step there) and beside a bend faster than the grid ([`Checker::with_bends`]).
    Unresolved,
}

impl ViolationKind {
    /// Whether a uniform slow-down of the motion can cure it.
    #[must_use]
    pub fn cured_by_slowing(self) -> bool {
        matches!(
            self,
            ViolationKind::Velocity | ViolationKind::Acceleration | ViolationKind::Jerk
        )
    }

    /// The unit of a violation's `limit` and values: rad, rad/s, rad/s², rad/s³, m,
    /// m/s, or none (a ratio: the elbow's |sin(θ2 − θ1)|, the resolution's identities).
    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            ViolationKind::Position => "rad",
            ViolationKind::Velocity => "rad/s",
            ViolationKind::Acceleration => "rad/s²",
            ViolationKind::Jerk => "rad/s³",
            ViolationKind::NearYawAxis => "m",
            ViolationKind::NearStretchedOrFolded => "",
            ViolationKind::Jump => "rad",
            ViolationKind::ChordExceedsArc => "m",
            ViolationKind::VelocityJump => "rad/s",
            ViolationKind::AccelerationJump => "rad/s²",
            ViolationKind::AccelerationBetweenSamples => "rad/s²",
            ViolationKind::JerkBetweenSamples => "rad/s³",
            ViolationKind::SpeedError => "m/s",
            ViolationKind::ArcLengthError => "m",
            ViolationKind::VelocityStepBetweenSamples => "rad/s",
            ViolationKind::AccelerationStepBetweenSamples => "rad/s²",
            ViolationKind::Unresolved => "",
        }
    }
}

/// One limit broken along the motion: where it first broke and where it was worst.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Violation {
    /// What was broken.
    pub kind: ViolationKind,
    /// The joint (1, 2 or 3), for joint limits.
    pub joint: Option<u8>,
    /// The limit: the bound crossed (position) or the largest allowed magnitude, in
    /// the unit of [`ViolationKind::unit`] (rad, rad/s, …, m).
    pub limit: f64,
    /// The first sample where it broke.
    pub first: Place,
    /// The value there (the unit of `limit`).
    pub first_value: f64,
    /// The sample where it was worst.
    pub worst: Place,
    /// The value there (the unit of `limit`).
    pub worst_value: f64,
    /// Output samples that broke it; 0 when only instants between them did (the
    /// denser grid of a coarse output, a peak found between the samples, the two
    /// sides of an instant where the motion may change abruptly).
    pub samples: u64,
    /// Whether the worst place is an instant between the output samples rather than
    /// an output sample: an instant of the denser grid that a coarse output is also
    /// checked on ([`Report::dense_instants`]), the place of a joint rate's peak
    /// found between the samples ([`Checker::observe_peak`]), or a side of an
    /// instant ([`Checker::observe_instant`]); such a place becomes the worst only
    /// when it is worse by more than rounding (1e-12). With `samples == 0` the
    /// limit breaks only between the output samples.
    pub between_samples: bool,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::math::{Num, fixed};
        let unit = self.kind.unit();
        match (self.kind, self.joint) {
            (ViolationKind::Position, Some(j)) => write!(
                f,
                "theta{j} = {} {unit} crosses its limit {} {unit} (by {:.3e} {unit})",
                fixed(self.worst_value, 6),
                fixed(self.limit, 6),
                (self.worst_value - self.limit).abs(),
            )?,
            (ViolationKind::NearYawAxis, _) => write!(
                f,
                "tool {} m from the yaw axis, nearer than the threshold {} m",
                fixed(self.worst_value, 6),
                Num(self.limit),
            )?,
            (ViolationKind::VelocityJump, Some(j)) => write!(
                f,
                "omega{j} jumps by {} rad/s at an instant (infinite joint acceleration): the path has a corner there (round it with an arc segment, or split the job at the corner: a job's profile starts and ends at rest), or the profile's speed changes there faster than can be resolved (an a_max so large that its ramp lasts less than about 1e-9 of the motion's duration)",
                fixed(self.worst_value, 6),
            )?,
            (ViolationKind::AccelerationJump, Some(j)) => write!(
                f,
                "alpha{j} jumps by {} rad/s² at an instant (infinite joint jerk, limit {} rad/s³): a curvature step of the path or an acceleration step of the profile; use a C2 path and a jerk-limited profile (s-curve, modified-trapezoidal)",
                fixed(self.worst_value, 6),
                Num(self.limit),
            )?,
            (ViolationKind::ChordExceedsArc, _) => write!(
                f,
                "the tool moves {} m between consecutive samples while the arc length advances {:.3e} m: the path has a feature finer than its arc-length table (a jump or spike in a formula?)",
                fixed(self.worst_value, 6),
                self.limit,
            )?,
            (ViolationKind::AccelerationBetweenSamples, Some(j)) => write!(
                f,
                "omega{j} changes between consecutive samples faster than alpha{j}'s limit allows: a mean |alpha{j}| of {} rad/s² over the interval, against the limit {} rad/s²; the acceleration breaks its limit between the samples, or the velocity jumps at a corner the path does not declare (a kink in a formula written without abs, min or max?); sampling more densely shows which",
                fixed(self.worst_value, 6),
                Num(self.limit),
            )?,
            (ViolationKind::JerkBetweenSamples, Some(j)) => write!(
                f,
                "alpha{j} changes between consecutive samples faster than jerk{j}'s limit allows: a mean |jerk{j}| of {} rad/s³ over the interval, against the limit {} rad/s³; the jerk breaks its limit between the samples, or the acceleration jumps at a curvature step the path does not declare; sampling more densely shows which",
                fixed(self.worst_value, 6),
                Num(self.limit),
            )?,
            (ViolationKind::ArcLengthError, _) if self.limit < 0.0 => write!(
                f,
                "the arc length advances {:.9e} m between consecutive samples where the curve's parameter goes back along {:.9e} m of the path (integrated afresh): the arc-length table is wrong there (|C'| with a dip narrower than its spacing?), so the tool is not where the profile puts it",
                self.worst_value, -self.limit,
            )?,
            (ViolationKind::ArcLengthError, _) => write!(
                f,
                "the arc length advances {:.9e} m between consecutive samples where the path between them is {:.9e} m long (integrated afresh): the arc-length table is wrong there (|C'| with a dip narrower than its spacing?), so the tool is not where the profile puts it",
                self.worst_value, self.limit,
            )?,
            (ViolationKind::SpeedError, _) => write!(
                f,
                "the tool moves at {:.9} m/s where the profile's path speed is {:.9} m/s: the path's arc length is wrong there (does its curve claim a constant speed it does not have?)",
                self.worst_value, self.limit,
            )?,
            (ViolationKind::VelocityStepBetweenSamples, Some(j)) => write!(
                f,
                "omega{j} changes by {} rad/s between consecutive samples, more than the accelerations at both samples explain (at most {} rad/s): a corner the path does not declare (a kink in a formula written without abs, min or max, such as sqrt(x*x)?), or an acceleration peak narrower than the sampling interval",
                crate::math::Num(self.worst_value),
                crate::math::Num(self.limit)
            )?,
            (ViolationKind::AccelerationStepBetweenSamples, Some(j)) => write!(
                f,
                "alpha{j} changes by {} rad/s² between consecutive samples, more than the jerks at both samples explain (at most {} rad/s², jerk limit set): a curvature step the path does not declare, or a jerk peak narrower than the sampling interval",
                crate::math::Num(self.worst_value),
                crate::math::Num(self.limit)
            )?,
            (ViolationKind::Unresolved, Some(j)) => write!(
                f,
                "theta{j} moves between consecutive samples in a way they do not resolve (their Taylor identities fail by {} of their terms, against {}): a motion faster than the sampling, whose peaks between the samples are not certified; sample more densely or raise max_samples (which bounds the denser grids), slow the profile or smooth the path",
                crate::math::Num(self.worst_value),
                crate::math::Num(self.limit)
            )?,
            (ViolationKind::Jump, Some(j)) => write!(
                f,
                "theta{j} jumps by {} rad between consecutive samples",
                fixed(self.worst_value, 6),
            )?,
            (ViolationKind::NearStretchedOrFolded, _) => write!(
                f,
                "arm nearly stretched or folded: |sin(theta2 - theta1)| = {} below the threshold {}",
                fixed(self.worst_value, 6),
                Num(self.limit),
            )?,
            (kind, j) => {
                let name = match kind {
                    ViolationKind::Velocity => "omega",
                    ViolationKind::Acceleration => "alpha",
                    _ => "jerk",
                };
                let by = 100.0 * (self.worst_value.abs() / self.limit - 1.0);
                // Significant digits where one decimal would print 0.0%.
                let by = if by < 0.05 {
                    format!("{by:.2e}")
                } else {
                    fixed(by, 1)
                };
                write!(
                    f,
                    "|{name}{}| = {} {unit} exceeds its limit {} {unit} (by {by}%)",
                    j.unwrap_or(0),
                    fixed(self.worst_value.abs(), 6),
                    Num(self.limit),
                )?
            }
        }
        // A jump is at an instant, not at a sample: where, and nothing of samples.
        if matches!(
            self.kind,
            ViolationKind::VelocityJump | ViolationKind::AccelerationJump
        ) {
            return if self.first == self.worst {
                write!(f, "; at {}", self.worst)
            } else {
                write!(f, "; largest at {}; first at {}", self.worst, self.first)
            };
        }
        let breaks = match self.samples {
            1 => "1 output sample breaks it".to_string(),
            n => format!("{n} output samples break it"),
        };
        match (self.between_samples, self.samples) {
            (true, 0) => write!(
                f,
                "; worst at {}; first at {}: only between the output samples (no output sample breaks it)",
                self.worst, self.first
            ),
            (true, _) => write!(
                f,
                "; worst at {}, between the output samples; first at {} ({breaks})",
                self.worst, self.first
            ),
            (false, _) if self.first == self.worst => {
                write!(f, "; at {} ({breaks})", self.worst)
            }
            (false, _) => write!(
                f,
                "; worst at {}; first at {} ({breaks})",
                self.worst, self.first
            ),
        }
    }
}

/// Thresholds of "near a singularity" for the checks (larger than the hard guard at
/// which J⁻¹ is refused).
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingularityThresholds {
    /// The tool nearer the yaw axis than this is reported, m. Default 0.005.
    #[serde(default = "default_radius")]
    pub radius: f64,
    /// |sin(θ2 − θ1)| below this is reported (arm stretched or folded). Default
    /// 0.02 (about 1.15°).
    #[serde(default = "default_elbow")]
    pub elbow: f64,
}

fn default_radius() -> f64 {
    0.005
}
fn default_elbow() -> f64 {
    0.02
}

impl Default for SingularityThresholds {
    fn default() -> Self {
        SingularityThresholds {
            radius: default_radius(),
            elbow: default_elbow(),
        }
    }
}

/// The nearest approach to each singularity over the motion.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SingularityMargin {
    /// Smallest distance of the tool from the yaw axis, m.
    pub radius: f64,
    /// Where.
    pub radius_at: Place,
    /// Smallest |sin(θ2 − θ1)| (0 = stretched or folded).
    pub elbow: f64,
    /// Where.
    pub elbow_at: Place,
}

/// Everything the checks found over one pass of samples.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Report {
    /// Samples checked.
    pub samples: u64,
    /// Time of the last sample, s.
    pub last_t: f64,
    /// max |θ̇| per joint, rad/s.
    pub peak_omega: [f64; 3],
    /// max |θ̈| per joint, rad/s².
    pub peak_alpha: [f64; 3],
    /// max |θ⃛| per joint, rad/s³.
    pub peak_jerk: [f64; 3],
    /// [min, max] of each joint angle, rad.
    pub theta_range: [[f64; 2]; 3],
    /// max |ṗ|, m/s.
    pub peak_speed: f64,
    /// max |p̈|, m/s².
    pub peak_acceleration: f64,
    /// Nearest approach to the singularities.
    pub singularity: SingularityMargin,
    /// max |FK(q) − C(u)| over the samples, m: the round-trip check of IK.
    pub max_position_error: f64,
    /// max | |ṗ| − ṡ | over the samples, m/s: the speed along the path is the
    /// profile's.
    pub max_speed_error: f64,
    /// Instants of the denser grids the motion is also checked on, those that
    /// coincide with output samples included: the grid of a coarse output (fewer
    /// than 20,000 samples over the motion; at least 20,000 instants, unless its
    /// rate is capped at `plan::MAX_RATE`, for a motion shorter than 2 ms), and the
    /// grids 4, 16, 64 times denser than the last where its instants did not
    /// resolve the motion ([`ViolationKind::Unresolved`]) or stepped. 0 for an
    /// output whose own samples resolve it, and for a checker's own report.
    pub dense_instants: u64,
    /// Per joint without a jerk limit, the first instant (s) where its acceleration
    /// steps (a profile's acceleration step, such as a trapezoid's, or a curvature
    /// step of the path): its jerk is infinite there, which `peak_jerk` (of the
    /// finite values either side) does not show. On a joint with a jerk limit such a
    /// step is a violation ([`ViolationKind::AccelerationJump`]) instead. `None`
    /// where there is none.
    pub acceleration_steps: [Option<f64>; 3],
    /// Every limit broken: in the order first broken at the samples, then those
    /// broken first at the two sides of an instant where the motion may change
    /// abruptly (a corner, a curvature or acceleration step), then those broken only
    /// between the output samples ([`Violation::between_samples`]).
    pub violations: Vec<Violation>,
    /// Where a denser pass would supersede records (the instants did not resolve
    /// the motion, or stepped: [`Report::wants_denser`]): `[t_a, t_b, h]`, the
    /// intervals between consecutive instants that did, joined where one begins
    /// within [`JOIN`] intervals of the last one's end, with the grid's spacing h
    /// (s), in time order, at most [`MAX_FLAGGED`]; `None` when there were more.
    /// `plan::run` checks the motion again there (or, when `None`, everywhere) on a
    /// denser grid.
    #[serde(skip)]
    pub(crate) flagged: Option<Vec<[f64; 3]>>,
}

/// Most stretches a [`Report`] lists as wanting a denser grid.
pub(crate) const MAX_FLAGGED: usize = 4096;

/// Flagged intervals closer than this many intervals of the grid are one stretch
/// of [`Report::flagged`] (a fast motion over many intervals is one stretch, found
/// by review: a 1.2 s ripple flagged more than 4096 intervals).
const JOIN: f64 = 4.0;

/// Appends the flagged stretch `w` = [t_a, t_b, h] to `list`, joined to the last
/// when it begins within [`JOIN`] of its intervals of that one's end; `false` when
/// the list is full.
pub(crate) fn push_flagged(list: &mut Vec<[f64; 3]>, w: [f64; 3]) -> bool {
    if let Some(last) = list.last_mut()
        && w[0] <= last[1] + JOIN * w[2]
    {
        last[1] = last[1].max(w[1]);
        return true;
    }
    if list.len() < MAX_FLAGGED {
        list.push(w);
        return true;
    }
    false
}

/// What the checks between consecutive samples need of a sample.
#[derive(Clone, Copy, Debug)]
struct Edge {
    /// Time, s.
    t: f64,
    /// Joint angles, rad.
    q: Vec3,
    /// Joint velocities, rad/s.
    qd: Vec3,
    /// Joint accelerations, rad/s².
    qdd: Vec3,
    /// Joint jerks, rad/s³.
    qddd: Vec3,
    /// Tool position, m.
    p: Vec3,
    /// Arc length, m.
    s: f64,
    /// Curve parameter.
    u: f64,
    /// Tool velocity, m/s.
    v: Vec3,
    /// Tool acceleration, m/s².
    a: Vec3,
}

impl Edge {
    fn of(sample: &Sample) -> Edge {
        Edge {
            u: sample.u,
            v: sample.cart.v,
            a: sample.cart.a,
            t: sample.t,
            q: sample.joints.q,
            qd: sample.joints.qd,
            qdd: sample.joints.qdd,
            qddd: sample.joints.qddd,
            p: sample.cart.p,
            s: sample.s,
        }
    }
}

/// The largest | |ṗ| − |ṡ| | (m/s) allowed at a path speed |ṡ| = `sd` (m/s): 1e-6 of
/// it plus 1e-12 m/s (the sampled tool speed agrees with it to about 1e-16).
#[inline(always)]
fn speed_slack<R: Real>(sd: R) -> R {
    sd * sd.lit(1e-6) + sd.lit(1e-12)
}

/// The curvature |v × a| / |v|³ (1/m) of a path travelled at velocity `v` (m/s) with
/// acceleration `a` (m/s²); NaN at rest. The same operations for `f64` and lanes.
#[inline(always)]
fn curvature<R: Real>(v: [R; 3], a: [R; 3]) -> R {
    let c = [
        v[1] * a[2] - v[2] * a[1],
        v[2] * a[0] - v[0] * a[2],
        v[0] * a[1] - v[1] * a[0],
    ];
    let cross = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    cross / (speed * speed * speed)
}

/// Whether the chord between two samples can be shorter than the arc `arc` (m)
/// between them by more than [`short_of_arc`] allows: whether it is shorter by
/// more than 1e-6 of the arc plus `slack` (m), the part of that allowance that
/// does not depend on the path's curvature. The same operations for `f64` and lanes.
#[inline(always)]
fn maybe_short<R: Real>(chord: R, arc: R, slack: R) -> R::Mask {
    Real::gt(arc - chord, arc * arc.lit(1e-6) + slack)
}

/// Whether the chord `chord` (m, the vector `d`) between two samples is shorter than
/// the arc `arc` (m) between them by more than the path can bend there, which makes
/// the arc-length table suspect there. Where the tool's velocities `va`, `vb` (m/s)
/// at the two samples point within about 1° of each other and the chord runs along
/// them or against them (the path runs nearly straight, as far as the samples
/// show; against: the tool moved back), the arc may exceed the chord by 100 κ²a³/24
/// (the bend of a circle of the larger curvature κ at the two samples, from the
/// velocities and the accelerations `aa`, `ab` (m/s²), is κ²a³/24 to leading order;
/// the margin lets the curvature between the samples be ten times that at them),
/// plus 1e-6 of the arc, plus `slack` (m). No test at rest (a zero velocity), nor
/// where the direction turns more between the samples (a bend whose size the
/// samples do not show). Implies [`maybe_short`]. The same operations for `f64`
/// and lanes.
#[inline(always)]
fn short_of_arc<R: Real>(
    chord: R,
    arc: R,
    d: [R; 3],
    (va, aa): ([R; 3], [R; 3]),
    (vb, ab): ([R; 3], [R; 3]),
    slack: R,
) -> R::Mask {
    let dot = |x: [R; 3], y: [R; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    let (na, nb) = (dot(va, va).sqrt(), dot(vb, vb).sqrt());
    let cos = arc.lit(1.0 - 1.5e-4);
    let (da, db) = (dot(va, d), dot(vb, d));
    let forward = Real::gt(da, cos * na * chord) & Real::gt(db, cos * nb * chord);
    let back = Real::lt(da, -(cos * na * chord)) & Real::lt(db, -(cos * nb * chord));
    let aligned = Real::gt(dot(va, vb), cos * na * nb) & (forward | back);
    let bend = curvature(va, aa).max(curvature(vb, ab)) * arc;
    // (x + arc·1e-6) + slack ≥ arc·1e-6 + slack for x ≥ 0: implies `maybe_short`.
    let room = arc * bend * bend * arc.lit(100.0 / 24.0) + arc * arc.lit(1e-6) + slack;
    aligned & Real::gt(arc - chord, room)
}

/// The instants of [`Checker::with_instants`] and the bends of
/// [`Checker::with_bends`].
#[derive(Clone, Debug)]
struct Instants {
    breakpoints: Arc<[f64]>,
    switches: Arc<[f64]>,
    margin: f64,
    /// [time, bend time] (s), by time.
    bends: Arc<[[f64; 2]]>,
}

impl Instants {
    /// Whether a breakpoint lies in [a − margin, b + margin].
    fn breakpoint_within(&self, a: f64, b: f64) -> bool {
        self.within(&self.breakpoints, a, b)
    }

    /// Whether a breakpoint or a switch time lies in [a − margin, b + margin].
    fn any_within(&self, a: f64, b: f64) -> bool {
        self.breakpoint_within(a, b) || self.within(&self.switches, a, b)
    }

    /// Whether [a − margin, b + margin], an interval of a grid of spacing `h`
    /// (s), meets the window of a bend faster than the grid: one whose bend time τ
    /// is below `peaks::EVENT` intervals (where the peak search scans the joint
    /// rates on the bend's own scale), its window `peaks::EVENT_SPAN` τ on either
    /// side, widened by `peaks::EVENT` intervals: beside a bend the path's curvature
    /// changes on the scale of the distance to it (a power law: a thin ellipse's
    /// tips), so the intervals next to its window fail the identities on any grid.
    /// A slower bend is the grid's to resolve (found by review: a near-cusp of a
    /// parametrisation on a nearly straight stretch, τ ≈ 1e9 s, made every interval
    /// of the motion "beside a bend").
    fn bend_within(&self, a: f64, b: f64, h: f64) -> bool {
        let (a, b) = (a - self.margin, b + self.margin);
        let reach = (EVENT_SPAN + 1.0) * EVENT * h;
        let i = self.bends.partition_point(|x| x[0] < a - reach);
        self.bends[i..]
            .iter()
            .take_while(|x| x[0] <= b + reach)
            .filter(|x| x[1] < EVENT * h)
            .any(|&[t, tau]| {
                let w = EVENT_SPAN * tau + EVENT * h;
                t + w >= a && t - w <= b
            })
    }

    fn within(&self, times: &[f64], a: f64, b: f64) -> bool {
        let i = times.partition_point(|&x| x < a - self.margin);
        times.get(i).is_some_and(|&x| x <= b + self.margin)
    }
}

/// The number of (kind, joint) slots of [`slot_of`].
const SLOTS: usize = 41;

/// How many times the change that the next derivative at both ends explains a rate
/// must change by to count as a step: across the two sides of an instant
/// ([`ViolationKind::VelocityJump`], [`ViolationKind::AccelerationJump`]) and
/// between consecutive samples ([`ViolationKind::VelocityStepBetweenSamples`],
/// [`ViolationKind::AccelerationStepBetweenSamples`]).
pub const STEP_FACTOR: f64 = 100.0;

/// The largest change of a rate with values `a`, `b` (and derivatives `da`, `db`)
/// at two instants `dt` apart that a smooth motion makes:
/// [`STEP_FACTOR`] · dt · (|da| + |db|) + 1e-6 (|a| + |b|) + 1e-12, the same
/// arithmetic in lanes (so that the lane test passes on all the scalar one records).
#[inline(always)]
fn step_allowance<R: Real>(dt: R, [a, b]: [R; 2], [da, db]: [R; 2]) -> R {
    dt.lit(STEP_FACTOR) * dt * (da.abs() + db.abs())
        + dt.lit(1e-6) * (a.abs() + b.abs())
        + dt.lit(1e-12)
}

/// How far, relative to the size of their terms, the identities of
/// [`ViolationKind::Unresolved`] may fail between consecutive samples of a motion
/// they resolve: a sinusoid sampled n times per period fails them by at most
/// 9.1e-3 at n = 4, 1.7e-3 at n = 6, 5.4e-4 at n = 8 (over every phase), and by at
/// least 4.9e-1 at n = 1, 2.1e-2 at n = 3 (any phase: the samples of an aliased
/// motion cannot hide it).
pub const RESOLUTION: f64 = 1e-3;

/// The defects of the two identities of [`ViolationKind::Unresolved`] for one
/// joint over an interval of `h` s, with its angles `q` (rad) and rates `qd`,
/// `qdd`, `qddd` (rad/s, rad/s², rad/s³) at both ends, each beside the most it may
/// be: [`RESOLUTION`] times the size of its terms plus what rounding may make it,
/// so that a joint whose motion is rounding noise is not counted. Returns
/// `[[|defect_q|, allowed_q], [|defect_q̇|, allowed_q̇]]` (rad, rad/s).
///
/// The rounding allowed, with `speed` the sum of all joints' |q̇| at both ends and
/// `arm` the sum of the tool's speeds at both ends over the arm's reach (rad/s):
/// - angles: 1e-12 (1 rad + |q_a| + |q_b|) + 1e-9 h `arm` + `noise` + `far` (rad),
///   where `noise` is what the arc-length inversion's tolerance moves the joint by
///   (near a rest the samples' arc lengths are within it of one another, and the
///   tool stands still between them while its rates do not) and `far` the
///   coordinates' relative rounding ([`coordinate_noise`]);
/// - rates: (1e-12 + `far`) `speed` + 1e-9 `arm` (rad/s): a joint's rates may be
///   rounding noise of its formula far above their own size (found: a heading
///   that turns by a `tanh` step rests at 3e-12 rad/s, from 1 + tanh rounded).
///
/// The same arithmetic in lanes and scalar, so the lane filter lets through all
/// that [`Checker::check_step`] records.
#[inline(always)]
fn resolution<R: Real>(
    h: R,
    [q, qd, qdd, qddd]: [[R; 2]; 4],
    speed: R,
    arm: R,
    noise: R,
    far: R,
) -> [[R; 2]; 2] {
    let k = |v| h.lit(v);
    let (half, twelfth) = (h * k(0.5), h * h * k(1.0 / 12.0));
    let level = |x: [R; 2], d: [R; 2], dd: [R; 2], floor: R| {
        let defect = (x[1] - x[0]) - half * (d[0] + d[1]) + twelfth * (dd[1] - dd[0]);
        let terms = half * (d[0].abs() + d[1].abs()) + twelfth * (dd[0].abs() + dd[1].abs());
        [defect.abs(), k(RESOLUTION) * terms + floor]
    };
    let angles = k(1e-12) * (k(1.0) + q[0].abs() + q[1].abs()) + k(1e-9) * h * arm + noise + far;
    [
        level(q, qd, qdd, angles),
        level(qd, qdd, qddd, (k(1e-12) + far) * speed + k(1e-9) * arm),
    ]
}

/// The relative rounding of the arm-frame coordinates when the tool is far from the
/// world origin (found by review: an arc beside a base 3e4 m away, whose angles
/// carry 1e-11 rad of coordinate rounding): (|pa| + |pb|) times `per_link`, which
/// is 1e-15 / min(L1, L2) (1/m), from the tool's distances `pa`, `pb` from the
/// origin (m). [`resolution`]'s `far`.
#[inline(always)]
fn coordinate_noise<R: Real>(pa: R, pb: R, per_link: R) -> R {
    (pa + pb) * per_link
}

/// How far (rad) the arc-length inversion's tolerance `ds` (m) may move a joint
/// whose rates are `qd` at two samples: `ds` times the joint's rate per metre along
/// the path, (|q̇a| + |q̇b|) / (|ṗa| + |ṗb|), with `per_speed` = 1 / (|ṗa| + |ṗb| +
/// the smallest positive f64) (s/m) from the tool's speeds; 0 at rest.
#[inline(always)]
fn inversion_noise<R: Real>(ds: R, qd: [R; 2], per_speed: R) -> R {
    ds * (qd[0].abs() + qd[1].abs()) * per_speed
}

/// 1 / (`a` + `b` + the smallest positive f64): [`inversion_noise`]'s `per_speed`
/// from the tool's speeds `a`, `b` at two samples (m/s).
#[inline(always)]
fn per_speed<R: Real>(a: R, b: R) -> R {
    a.lit(1.0) / (a + b + a.lit(f64::MIN_POSITIVE))
}

/// The relative slack of the limits in the tests between samples (rounding of the
/// times and of the rates).
const BETWEEN_SCALE: f64 = 1.0 + 1e-6;

/// The largest change of a rate (velocity or acceleration, values `a` and `b` at the
/// two samples) over `dt` seconds that a `limit` on its derivative allows, with the
/// slack for rounding: `limit · dt · (1 + 1e-6) + 1e-9 (|a| + |b|) + 1e-12`. +∞
/// without a limit (NaN when dt = 0 too: the comparison `change > allowed` is then
/// false).
#[inline(always)]
fn allowed_change(limit: f64, dt: f64, a: f64, b: f64) -> f64 {
    limit * dt * BETWEEN_SCALE + 1e-9 * (a.abs() + b.abs()) + 1e-12
}

/// Accumulates a [`Report`] sample by sample, in constant memory.
#[derive(Debug)]
pub struct Checker {
    arm: Arm,
    limits: JointLimits,
    thresholds: SingularityThresholds,
    report: Report,
    // The angles and place of the first and of the latest sample seen, for the
    // jump check (also across chunks, in `merge`).
    first_q: Option<(Edge, Place)>,
    last_q: Option<Edge>,
    // The instants (s, increasing) whose both sides `observe_instant` checks, and
    // the margin (s) by which an interval between samples holds one: the tests
    // between samples leave the steps there to those checks.
    instants: Instants,
    // The path, to integrate its arc length afresh where the table looks wrong.
    path: Option<Arc<Path>>,
    // The slack of the chord tests, m: 1e-9 of the arm's reach, plus twice the
    // arc-length inversion's tolerance when the path is known.
    arc_slack: f64,
    // Twice the arc-length inversion's tolerance when the path is known (else 0),
    // m: how far the tool may lie from its arc length, for `check_resolution`.
    s_noise: f64,
    // 1 / the arm's reach L1 + L2, 1/m.
    per_reach: f64,
    // 1e-15 / min(L1, L2), 1/m: [`coordinate_noise`]'s factor.
    per_link: f64,
    // Index into report.violations per (kind, joint) slot, or usize::MAX.
    slots: [usize; SLOTS],
    bounds: Bounds,
    // Whether the state being recorded is an instant between the output samples
    // (`observe_peak`): its records count no sample and mark their worst place.
    between: bool,
    // Whether the steps between consecutive samples that no instant declares are
    // tested (`with_step_tests`).
    step_tests: bool,
    // Whether the samples are tested for resolving the motion, where the steps are
    // (`with_resolution_tests`).
    resolution_tests: bool,
}

/// The joint limits as plain numbers for the per-sample comparisons, ±∞ where no
/// limit is set: position [lo, hi] (rad) and the largest |velocity| (rad/s),
/// |acceleration| (rad/s²) and |jerk| (rad/s³), per joint.
#[derive(Clone, Copy, Debug)]
struct Bounds {
    lo: [f64; 3],
    hi: [f64; 3],
    /// [velocity, acceleration, jerk][joint].
    max: [[f64; 3]; 3],
}

impl Bounds {
    fn of(l: &JointLimits) -> Bounds {
        let inf = f64::INFINITY;
        let rate = |v: [Option<f64>; 3]| v.map(|m| m.unwrap_or(inf));
        Bounds {
            lo: l.position.map(|p| p.map_or(-inf, |[lo, _]| lo)),
            hi: l.position.map(|p| p.map_or(inf, |[_, hi]| hi)),
            max: [rate(l.velocity), rate(l.acceleration), rate(l.jerk)],
        }
    }
}

impl Checker {
    /// A checker for `arm`'s limits with the given singularity thresholds.
    #[must_use]
    pub fn new(arm: &Arm, thresholds: SingularityThresholds) -> Checker {
        let far = Place {
            t: f64::NAN,
            s: f64::NAN,
            u: f64::NAN,
            p: [f64::NAN; 3],
        };
        Checker {
            arm: arm.clone(),
            limits: arm.limits,
            bounds: Bounds::of(&arm.limits),
            thresholds,
            report: Report {
                samples: 0,
                last_t: 0.0,
                peak_omega: [0.0; 3],
                peak_alpha: [0.0; 3],
                peak_jerk: [0.0; 3],
                theta_range: [[f64::INFINITY, f64::NEG_INFINITY]; 3],
                peak_speed: 0.0,
                peak_acceleration: 0.0,
                singularity: SingularityMargin {
                    radius: f64::INFINITY,
                    radius_at: far,
                    elbow: f64::INFINITY,
                    elbow_at: far,
                },
                max_position_error: 0.0,
                max_speed_error: 0.0,
                dense_instants: 0,
                acceleration_steps: [None; 3],
                violations: Vec::new(),
                flagged: Some(Vec::new()),
            },
            slots: [usize::MAX; SLOTS],
            between: false,
            first_q: None,
            last_q: None,
            instants: Instants {
                breakpoints: Arc::from([]),
                switches: Arc::from([]),
                margin: 0.0,
                bends: Arc::from([]),
            },
            path: None,
            arc_slack: 1e-9 * (arm.l1 + arm.l2),
            s_noise: 0.0,
            per_reach: 1.0 / (arm.l1 + arm.l2),
            per_link: 1e-15 / arm.l1.min(arm.l2),
            step_tests: true,
            resolution_tests: true,
        }
    }

    /// Whether to test consecutive samples for steps of a joint velocity (or, with
    /// a jerk limit, acceleration) that no instant declares
    /// ([`ViolationKind::VelocityStepBetweenSamples`],
    /// [`ViolationKind::AccelerationStepBetweenSamples`]) and for angles that move
    /// by more than π ([`ViolationKind::Jump`]); on by default. These tests assume
    /// samples dense against the motion (a coarse output's 1 s spacing may hold a
    /// whole swing of a velocity whose accelerations at the two samples are small,
    /// or a genuine turn of the base by more than π: found by the ninth session's
    /// hunt, a helix refused at 0.4 Hz with "theta3 jumps by 3.57 rad"), so
    /// `plan::run` turns them off on a coarse output's own pass and applies them to
    /// the denser grid that pass is checked on (whose instants include the
    /// output's).
    #[must_use]
    pub fn with_step_tests(mut self, on: bool) -> Checker {
        self.step_tests = on;
        self
    }

    /// Whether consecutive samples are tested for resolving the motion between them
    /// ([`ViolationKind::Unresolved`]; default on, and only where the steps are
    /// tested, [`Checker::with_step_tests`]). Off for samples whose rates are not
    /// the derivatives of their angles (made by hand).
    #[must_use]
    pub fn with_resolution_tests(mut self, on: bool) -> Checker {
        self.resolution_tests = on;
        self
    }

    /// The path the samples follow: where the motion suggests that the arc-length
    /// table is wrong between two samples, the checks integrate its length there
    /// afresh and report only a real disagreement
    /// ([`ViolationKind::ArcLengthError`]); and the chord tests allow for the arc
    /// length's inversion tolerance (`INVERSION_TOL` of its length, twice).
    #[must_use]
    pub fn with_path(mut self, path: Arc<Path>) -> Checker {
        self.s_noise = 2.0 * INVERSION_TOL * path.length();
        self.arc_slack += self.s_noise;
        self.path = Some(path);
        self
    }

    /// The instants where the motion may change abruptly, whose both sides
    /// [`Checker::observe_instant`] checks (s, increasing): `breakpoints`, where the
    /// tool crosses a breakpoint of the path (`Trajectory::breakpoint_times`: a
    /// corner or a curvature step), and `switches`, the profile's switch times
    /// (`Trajectory::switch_times`: where s̈, never ṡ, may step). An interval between
    /// consecutive samples that holds one of them, widened by `margin` (s) on both
    /// sides, is left out of the tests between samples of what may step there, so
    /// that a step the planner knows of is reported once, as a jump at its instant:
    /// [`ViolationKind::AccelerationBetweenSamples`] and
    /// [`ViolationKind::ArcLengthError`] at breakpoints,
    /// [`ViolationKind::JerkBetweenSamples`] at both.
    #[must_use]
    pub fn with_instants(
        mut self,
        breakpoints: Arc<[f64]>,
        switches: Arc<[f64]>,
        margin: f64,
    ) -> Checker {
        self.instants = Instants {
            breakpoints,
            switches,
            margin,
            ..self.instants
        };
        self
    }

    /// The bends of the path's near-cusps, `[time, bend time]` (s, by time; the bend
    /// time |ṗ|²/|ṗ × p̈| is the time the tool takes to turn by a radian there):
    /// the intervals between samples beside a bend faster than the grid are left
    /// out of the resolution tests ([`ViolationKind::Unresolved`]), as the peak
    /// search scans the joint rates there on the bend's own scale (`plan::run`;
    /// found on a thin ellipse, whose 5 µm tips crossed at 0.5 m/s take 10 µs).
    #[must_use]
    pub fn with_bends(mut self, bends: Arc<[[f64; 2]]>) -> Checker {
        self.instants.bends = bends;
        self
    }

    /// Checks the two one-sided states `before` and `after` an instant where the
    /// motion may change abruptly (see `Trajectory::critical_times`): both against
    /// every limit, and for steps in the joint velocities (always reported: infinite
    /// acceleration) and accelerations (reported on joints with a jerk limit:
    /// infinite jerk). A step counts when it exceeds 100 times the smooth change
    /// across the window (its width times the next derivative on both sides), plus
    /// 1e-6 of the values on its two sides, plus 1e-12. A step is placed at the
    /// instant `at` (s), with the rest of its place (s, u, p) from `after`. Does not
    /// count as samples.
    pub fn observe_instant(&mut self, at: f64, before: &Sample, after: &Sample) {
        // Limits and peaks of both sides; the checks between consecutive samples
        // are for the sample stream, which these two are not part of. They are not
        // output samples: their records count none.
        self.between = true;
        self.observe_instant_sides(at, before, after);
        self.between = false;
    }

    fn observe_instant_sides(&mut self, at: f64, before: &Sample, after: &Sample) {
        let kb = kin_one(&self.arm, before);
        let ka = kin_one(&self.arm, after);
        self.observe_state(before, before.sd, &kb);
        self.observe_state(after, after.sd, &ka);
        let (a, b) = (&before.joints, &after.joints);
        // The smooth change over the window is about its width times the next
        // derivative; a step is anything well beyond that and beyond rounding.
        let width = (after.t - before.t).abs();
        let place = Place {
            t: at,
            ..Place::of(after)
        };
        for i in 0..3 {
            let joint = Some(i as u8 + 1);
            let dv = (b.qd[i] - a.qd[i]).abs();
            if dv > step_allowance(width, [a.qd[i], b.qd[i]], [a.qdd[i], b.qdd[i]]) {
                let limit = self.limits.acceleration[i].unwrap_or(f64::INFINITY);
                self.record(
                    17 + i,
                    ViolationKind::VelocityJump,
                    joint,
                    limit,
                    dv,
                    dv,
                    place,
                );
            }
            let da = (b.qdd[i] - a.qdd[i]).abs();
            if da > step_allowance(width, [a.qdd[i], b.qdd[i]], [a.qddd[i], b.qddd[i]]) {
                match self.limits.jerk[i] {
                    Some(jmax) => self.record(
                        20 + i,
                        ViolationKind::AccelerationJump,
                        joint,
                        jmax,
                        da,
                        da,
                        place,
                    ),
                    // No limit to break, but the jerk is infinite there: the summary
                    // says so (found by review: a trapezoid's jerk read 6.13).
                    None => earliest(&mut self.report.acceleration_steps[i], at),
                }
            }
        }
    }

    /// Checks the state of `sample`, an instant between the output samples where a
    /// search found a joint rate larger, or an angle beyond, than at any sample
    /// (`plan::run` looks near the largest sampled values): its limits and peaks, as for a sample,
    /// but a violation it records counts no sample and, where it is the worst,
    /// is marked [`Violation::between_samples`].
    pub fn observe_peak(&mut self, sample: &Sample) {
        let kin = kin_one(&self.arm, sample);
        self.between = true;
        self.observe_state(sample, sample.sd, &kin);
        self.between = false;
    }

    /// Checks one sample; `path_speed` is the profile's ṡ at it (m/s).
    ///
    /// The FK round trip and the singularity measures use the arithmetic of one lane
    /// of [`Checker::observe_chunk`]'s four-lane kernel (the same bits), so the report
    /// does not depend on how the samples were grouped.
    pub fn observe(&mut self, sample: &Sample, path_speed: f64) {
        let kin = kin_one(&self.arm, sample);
        self.observe_one(sample, path_speed, &kin);
    }

    /// Checks consecutive samples, each with its own ṡ (`Sample::sd`, m/s) as the
    /// path speed: the same report, violation records and order as
    /// `for s in samples { self.observe(s, s.sd) }`, bit for bit, with the forward
    /// kinematics and singularity measures of four samples computed at a time.
    ///
    /// Each group of four samples goes through the lanes at once: its figures, the
    /// running peaks and ranges, the limit and step tests. The peaks of a group are
    /// folded into the running ones by `b > a ? b : a` (as one at a time), which keeps
    /// the earliest of equal values in any grouping, so every peak and range has the
    /// bits of the sample-by-sample pass. A group in which any test may record a
    /// violation is recorded sample by sample in order (the records and their order
    /// as one at a time); the first sample ever seen and a remainder of fewer than
    /// four take the one-at-a-time path.
    pub fn observe_chunk(&mut self, samples: &[Sample]) {
        let mut rest = samples;
        if self.last_q.is_none()
            && let Some((first, tail)) = rest.split_first()
        {
            // No step check before it: take it alone, so that every sample of a
            // group below has a predecessor.
            let kin = kin_one(&self.arm, first);
            self.observe_one(first, first.sd, &kin);
            rest = tail;
        }
        let (groups, remainder) = rest.as_chunks::<4>();
        if let (Some(last), Some(prev)) = (groups.last(), self.last_q) {
            let mut run = Run::start(&self.report, prev);
            let consts = LaneConsts::of(self);
            for group in groups {
                self.observe_group(&mut run, &consts, group);
            }
            run.finish(&mut self.report, &last[3], groups.len());
            self.last_q = Some(run.prev);
        }
        if !remainder.is_empty() {
            let kin = kin_of(&self.arm, remainder);
            for (sample, k) in remainder.iter().zip(&kin) {
                self.observe_one(sample, sample.sd, k);
            }
        }
    }

    /// [`Checker::observe_one`] of four consecutive samples in lanes (lane `l` is
    /// `g[l]`), the running figures in `run`.
    #[inline(never)]
    fn observe_group(&mut self, run: &mut Run, c: &LaneConsts, g: &[Sample; 4]) {
        let at = |f: fn(&Sample) -> f64| lanes_of(g, f);
        let q = [
            at(|s| s.joints.q.x),
            at(|s| s.joints.q.y),
            at(|s| s.joints.q.z),
        ];
        let p = [at(|s| s.cart.p.x), at(|s| s.cart.p.y), at(|s| s.cart.p.z)];
        let kin = kin_lanes(&self.arm, &q, &p);
        let p = p.map(F4::new);

        // Peaks and ranges of the joints: per sample, the twelve joint values as three
        // lane vectors (angles, then |rates|), folded in sample order.
        let mut hi = [F4::splat(f64::NEG_INFINITY); 3];
        let mut lo = F4::splat(f64::INFINITY);
        for s in g {
            let v = joint_lanes(s);
            lo = lower4(lo, v[0]);
            hi[0] = raise4(hi[0], v[0] & ANGLES_THEN_ABS);
            hi[1] = raise4(hi[1], v[1].abs());
            hi[2] = raise4(hi[2], v[2].abs());
        }
        for (acc, group) in run.hi.iter_mut().zip(hi) {
            *acc = raise4(*acc, group);
        }
        run.lo = lower4(run.lo, lo);

        // The tool's speed, acceleration and speed error (lane by lane, as `norm`).
        let v = [at(|s| s.cart.v.x), at(|s| s.cart.v.y), at(|s| s.cart.v.z)].map(F4::new);
        let a = [at(|s| s.cart.a.x), at(|s| s.cart.a.y), at(|s| s.cart.a.z)].map(F4::new);
        let sd = F4::new(at(|s| s.sd));
        let speed = norm4(v);
        run.speed = raise4(run.speed, speed);
        run.acceleration = raise4(run.acceleration, norm4(a));
        let speed_error = (speed - sd.abs()).abs();
        run.speed_error = raise4(run.speed_error, speed_error);
        run.position_error = raise4(run.position_error, kin.err);

        // The nearest approaches, with their places: the first lane of the smallest.
        let sing = &mut self.report.singularity;
        if kin.radius.simd_lt(F4::splat(sing.radius)).any() {
            let r = kin.radius.to_array();
            if let Some(l) = first_below(&r, sing.radius) {
                sing.radius = r[l];
                sing.radius_at = Place::of(&g[l]);
            }
        }
        if kin.elbow.simd_lt(F4::splat(sing.elbow)).any() {
            let e = kin.elbow.to_array();
            if let Some(l) = first_below(&e, sing.elbow) {
                sing.elbow = e[l];
                sing.elbow_at = Place::of(&g[l]);
            }
        }

        // The steps from the previous sample (lane 0: the last of the previous group).
        let prev = run.prev;
        let before = |now: &[f64; 4], last: f64| F4::new([last, now[0], now[1], now[2]]);
        let step = |j: usize| (F4::new(q[j]) - before(&q[j], prev.q[j])).abs();
        let jump = step(0).simd_gt(c.pi) | step(1).simd_gt(c.pi) | step(2).simd_gt(c.pi);
        let pa = p.map(F4::to_array);
        let d = [0, 1, 2].map(|j| p[j] - before(&pa[j], prev.p[j]));
        let chord = norm4(d);
        let s_now = at(|s| s.s);
        let arc = (F4::new(s_now) - before(&s_now, prev.s)).abs();
        let allowed = arc * c.arc_scale + c.chord_slack;
        // The chord shorter than the arc by more than the curvature explains (the
        // curvatures and directions only where the chord is short at all).
        let mut short = maybe_short(chord, arc, c.chord_slack);
        if short.any() {
            let va = [0, 1, 2].map(|j| before(&v[j].to_array(), prev.v[j]));
            let aa = [0, 1, 2].map(|j| before(&a[j].to_array(), prev.a[j]));
            short = short_of_arc(chord, arc, d, (va, aa), (v, a), c.chord_slack);
        }
        // The changes of the joint rates against what the limits of their
        // derivatives allow: a test a little looser than `allowed_change` (which
        // `check_step` applies to what it lets through), +∞ or NaN (never true)
        // where no limit is set.
        let mut rates = F4::splat(0.0).simd_gt(F4::splat(1.0));
        if c.any_rate_limit || c.steps {
            let t_now = at(|s| s.t);
            let dt = F4::new(t_now) - before(&t_now, prev.t);
            let qd = [
                at(|s| s.joints.qd.x),
                at(|s| s.joints.qd.y),
                at(|s| s.joints.qd.z),
            ];
            let qdd = [
                at(|s| s.joints.qdd.x),
                at(|s| s.joints.qdd.y),
                at(|s| s.joints.qdd.z),
            ];
            // Each rate now and at the sample before, as lanes.
            let pair = |now: &[f64; 4], last: f64| [before(now, last), F4::new(*now)];
            // Whether the samples resolve the motion: `check_resolution`'s arithmetic.
            if c.resolution {
                let qddd = [
                    at(|s| s.joints.qddd.x),
                    at(|s| s.joints.qddd.y),
                    at(|s| s.joints.qddd.z),
                ];
                let w = [0, 1, 2].map(|i| pair(&qd[i], prev.qd[i]));
                let joint_speed = w
                    .iter()
                    .fold(F4::splat(0.0), |acc, w| acc + (w[0].abs() + w[1].abs()));
                let tool = [before(&speed.to_array(), prev.v.norm()), speed];
                let ds = F4::splat(c.s_noise);
                let arm = (tool[0] + tool[1]) * F4::splat(c.per_reach);
                let per = per_speed(tool[0], tool[1]);
                let reach_now = norm4(p);
                let far = coordinate_noise(
                    before(&reach_now.to_array(), prev.p.norm()),
                    reach_now,
                    F4::splat(c.per_link),
                );
                for i in 0..3 {
                    let x = [
                        pair(&q[i], prev.q[i]),
                        w[i],
                        pair(&qdd[i], prev.qdd[i]),
                        pair(&qddd[i], prev.qddd[i]),
                    ];
                    let noise = inversion_noise(ds, w[i], per);
                    let [[d0, a0], [d1, a1]] = resolution(dt, x, joint_speed, arm, noise, far);
                    rates |= d0.simd_gt(a0) | d1.simd_gt(a1);
                }
            }
            for i in 0..3 {
                let (v, a) = (pair(&qd[i], prev.qd[i]), pair(&qdd[i], prev.qdd[i]));
                if c.any_rate_limit {
                    rates |= (v[1] - v[0]).abs().simd_gt(c.rate_limit[i][0] * dt)
                        | (a[1] - a[0]).abs().simd_gt(c.rate_limit[i][1] * dt);
                }
                // The steps that no instant declares: `check_undeclared_steps`'s
                // arithmetic.
                if c.steps {
                    rates |= (v[1] - v[0]).abs().simd_gt(step_allowance(dt, v, a));
                    if c.jerk_limited[i] {
                        let jerks = [
                            at(|s| s.joints.qddd.x),
                            at(|s| s.joints.qddd.y),
                            at(|s| s.joints.qddd.z),
                        ][i];
                        let j = pair(&jerks, prev.qddd[i]);
                        rates |= (a[1] - a[0]).abs().simd_gt(step_allowance(dt, a, j));
                    }
                }
            }
        }

        // Anything to record: the same comparisons as the one-at-a-time tests.
        let suspect = rates
            | speed_error.simd_gt(speed_slack(sd.abs()))
            | hi[0].simd_gt(c.hi[0])
            | hi[1].simd_gt(c.hi[1])
            | hi[2].simd_gt(c.hi[2])
            | lo.simd_lt(c.lo)
            | kin.radius.simd_lt(c.radius)
            | kin.elbow.simd_lt(c.elbow)
            | jump
            | chord.simd_gt(allowed)
            | short;
        if suspect.any() {
            self.record_group(g, &kin, &prev);
        }
        run.prev = Edge::of(&g[3]);
    }

    /// The violations of a group of four samples after `prev`, one sample at a time
    /// in order: exactly the records of [`Checker::observe_one`] on each (the slow
    /// path of [`Checker::observe_group`]).
    #[cold]
    #[inline(never)]
    fn record_group(&mut self, g: &[Sample; 4], kin: &KinLanes, prev: &Edge) {
        let (err, radius, elbow) = (
            kin.err.to_array(),
            kin.radius.to_array(),
            kin.elbow.to_array(),
        );
        let mut last = *prev;
        for (l, sample) in g.iter().enumerate() {
            let k = Kin {
                err: err[l],
                radius: radius[l],
                elbow: elbow[l],
            };
            self.record_state(sample, sample.sd, &k);
            let edge = Edge::of(sample);
            self.check_step(&last, &edge, &Place::of(sample));
            last = edge;
        }
    }

    /// [`Checker::observe`] with the kinematic figures of the sample given.
    #[inline]
    fn observe_one(&mut self, sample: &Sample, path_speed: f64, kin: &Kin) {
        self.report.samples += 1;
        self.report.last_t = sample.t;
        self.observe_state(sample, path_speed, kin);
        let edge = Edge::of(sample);
        if let Some(last) = self.last_q {
            self.check_step(&last, &edge, &Place::of(sample));
        } else {
            self.first_q = Some((edge, Place::of(sample)));
        }
        self.last_q = Some(edge);
    }

    /// The checks of one state on its own: peaks, limits, singularity nearness and
    /// the round-trip errors (not the checks between consecutive samples); `kin` holds
    /// the sample's FK error and singularity measures (from [`kin_of`]).
    #[inline]
    fn observe_state(&mut self, sample: &Sample, path_speed: f64, kin: &Kin) {
        let r = &mut self.report;
        let js = &sample.joints;
        for i in 0..3 {
            let (q, w, a, j) = (js.q[i], js.qd[i], js.qdd[i], js.qddd[i]);
            raise(&mut r.peak_omega[i], w.abs());
            raise(&mut r.peak_alpha[i], a.abs());
            raise(&mut r.peak_jerk[i], j.abs());
            lower(&mut r.theta_range[i][0], q);
            raise(&mut r.theta_range[i][1], q);
        }
        let speed = sample.cart.v.norm();
        raise(&mut r.peak_speed, speed);
        raise(&mut r.peak_acceleration, sample.cart.a.norm());
        raise(&mut r.max_speed_error, (speed - path_speed.abs()).abs());
        raise(&mut r.max_position_error, kin.err);
        let sing = kin;
        if sing.radius < r.singularity.radius {
            r.singularity.radius = sing.radius;
            r.singularity.radius_at = Place::of(sample);
        }
        if sing.elbow < r.singularity.elbow {
            r.singularity.elbow = sing.elbow;
            r.singularity.elbow_at = Place::of(sample);
        }
        self.record_state(sample, path_speed, kin);
    }

    /// The violations of one state on its own: joint limits and singularity nearness
    /// (the part of [`Checker::observe_state`] that records).
    #[inline]
    fn record_state(&mut self, sample: &Sample, path_speed: f64, sing: &Kin) {
        let js = &sample.joints;
        // Plain comparisons against ±∞ where no limit is set; the records are cold.
        for i in 0..3 {
            let q = js.q[i];
            if q < self.bounds.lo[i] || q > self.bounds.hi[i] {
                self.record_position(i, q, sample);
            }
            for (k, value) in [js.qd[i], js.qdd[i], js.qddd[i]].into_iter().enumerate() {
                if value.abs() > self.bounds.max[k][i] {
                    self.record_rate(k, i, value, sample);
                }
            }
        }
        if sing.radius < self.thresholds.radius {
            let th = self.thresholds.radius;
            self.record(
                12,
                ViolationKind::NearYawAxis,
                None,
                th,
                sing.radius,
                th - sing.radius,
                Place::of(sample),
            );
        }
        if sing.elbow < self.thresholds.elbow {
            let th = self.thresholds.elbow;
            self.record(
                13,
                ViolationKind::NearStretchedOrFolded,
                None,
                th,
                sing.elbow,
                th - sing.elbow,
                Place::of(sample),
            );
        }
        let (speed, sd) = (sample.cart.v.norm(), path_speed.abs());
        if (speed - sd).abs() > speed_slack(sd) {
            self.record(
                30,
                ViolationKind::SpeedError,
                None,
                sd,
                speed,
                (speed - sd).abs(),
                Place::of(sample),
            );
        }
    }

    /// The steps between consecutive samples that no instant declares
    /// ([`ViolationKind::VelocityStepBetweenSamples`],
    /// [`ViolationKind::AccelerationStepBetweenSamples`]).
    fn check_undeclared_steps(&mut self, before: &Edge, after: &Edge, place: &Place) -> [bool; 3] {
        let dt = after.t - before.t;
        let mut stepped = [false; 3];
        for (i, step) in stepped.iter_mut().enumerate() {
            let joint = Some(i as u8 + 1);
            let v = [before.qd[i], after.qd[i]];
            let a = [before.qdd[i], after.qdd[i]];
            let j = [before.qddd[i], after.qddd[i]];
            let tests = [
                (ViolationKind::VelocityStepBetweenSamples, v, a, true),
                (
                    ViolationKind::AccelerationStepBetweenSamples,
                    a,
                    j,
                    self.limits.jerk[i].is_some(),
                ),
            ];
            for (k, (kind, x, d, on)) in tests.into_iter().enumerate() {
                let change = (x[1] - x[0]).abs();
                let allowed = step_allowance(dt, x, d);
                // Not where an instant lies between the two: a breakpoint may step
                // either; at a profile switch the acceleration may step, and a whole
                // ramp of the profile may lie between two sparse samples, whose
                // accelerations then do not explain the velocity's change (found by
                // review: a circle with an s-curve, 20,502 s at 7 Hz, was refused
                // at its start).
                if on && change > allowed && !self.instants.any_within(before.t, after.t) {
                    let slot = 32 + 3 * k + i;
                    self.record(slot, kind, joint, allowed, change, change - allowed, *place);
                    *step = true;
                    self.flag(before.t, after.t);
                }
            }
        }
        stepped
    }

    /// Whether the two samples resolve each joint's motion between them
    /// ([`ViolationKind::Unresolved`]), but for the joints that `stepped` between
    /// them (a step fails the identities too, and is reported as such).
    fn check_resolution(&mut self, before: &Edge, after: &Edge, place: &Place, stepped: [bool; 3]) {
        let (a, b) = (before.t, after.t);
        let h = b - a;
        if self.instants.any_within(a, b) || self.instants.bend_within(a, b, h) {
            return;
        }
        let speed: f64 = (0..3).map(|i| before.qd[i].abs() + after.qd[i].abs()).sum();
        let v = [before.v.norm(), after.v.norm()];
        let arm = (v[0] + v[1]) * self.per_reach;
        let per = per_speed(v[0], v[1]);
        let far = coordinate_noise(before.p.norm(), after.p.norm(), self.per_link);
        for i in (0..3).filter(|&i| !stepped[i]) {
            let pair = |v: &Vec3, w: &Vec3| [v[i], w[i]];
            let rates = [
                pair(&before.q, &after.q),
                pair(&before.qd, &after.qd),
                pair(&before.qdd, &after.qdd),
                pair(&before.qddd, &after.qddd),
            ];
            let noise = inversion_noise(self.s_noise, rates[1], per);
            let [[d0, a0], [d1, a1]] = resolution(h, rates, speed, arm, noise, far);
            if d0 > a0 || d1 > a1 {
                // Relative to what is allowed, in units of RESOLUTION.
                let ratio = (d0 / a0).max(d1 / a1) * RESOLUTION;
                let excess = ratio - RESOLUTION;
                let joint = Some(i as u8 + 1);
                self.record(
                    38 + i,
                    ViolationKind::Unresolved,
                    joint,
                    RESOLUTION,
                    ratio,
                    excess,
                    *place,
                );
                self.flag(before.t, after.t);
            }
        }
    }

    /// Notes the interval [a, b] (s) between consecutive samples as wanting a denser
    /// grid ([`Report::flagged`]).
    fn flag(&mut self, a: f64, b: f64) {
        if let Some(list) = &mut self.report.flagged
            && !push_flagged(list, [a, b, b - a])
        {
            self.report.flagged = None;
        }
    }

    /// The checks between consecutive samples: no joint angle moves by more than π;
    /// the tool moves no farther (the chord) than the arc length advances (a
    /// feature of the path finer than its arc-length table, such as a spike in a
    /// formula, would make the tool jump between samples); and no joint velocity
    /// (acceleration) changes by more than its acceleration (jerk) limit allows
    /// over the interval, unless an instant of [`Checker::with_instants`] where it
    /// may step lies in it.
    fn check_step(&mut self, before: &Edge, after: &Edge, place: &Place) {
        let dt = after.t - before.t;
        for i in 0..3 {
            let joint = Some(i as u8 + 1);
            let rates = [
                (
                    ViolationKind::AccelerationBetweenSamples,
                    before.qd[i],
                    after.qd[i],
                ),
                (
                    ViolationKind::JerkBetweenSamples,
                    before.qdd[i],
                    after.qdd[i],
                ),
            ];
            for (k, (kind, a, b)) in rates.into_iter().enumerate() {
                let limit = self.bounds.max[k + 1][i];
                let change = (b - a).abs();
                if change > allowed_change(limit, dt, a, b) && dt > 0.0 {
                    // A velocity may step only at a breakpoint of the path, an
                    // acceleration at a switch time of the profile too.
                    let known = if k == 0 {
                        self.instants.breakpoint_within(before.t, after.t)
                    } else {
                        self.instants.any_within(before.t, after.t)
                    };
                    if !known {
                        let mean = change / dt;
                        let slot = 24 + 3 * k + i;
                        self.record(slot, kind, joint, limit, mean, mean - limit, *place);
                    }
                }
            }
        }
        if self.step_tests && dt > 0.0 {
            let stepped = self.check_undeclared_steps(before, after, place);
            if self.resolution_tests {
                self.check_resolution(before, after, place, stepped);
            }
        }
        let pi = std::f64::consts::PI;
        for i in 0..3 {
            let step = (after.q[i] - before.q[i]).abs();
            if self.step_tests && step > pi {
                let joint = Some(i as u8 + 1);
                self.record(
                    14 + i,
                    ViolationKind::Jump,
                    joint,
                    pi,
                    step,
                    step - pi,
                    *place,
                );
            }
        }
        let chord = (after.p - before.p).norm();
        let arc = (after.s - before.s).abs();
        let allowed = arc * (1.0 + 1e-6) + self.arc_slack;
        if chord > allowed {
            self.record(
                23,
                ViolationKind::ChordExceedsArc,
                None,
                arc,
                chord,
                chord - arc,
                *place,
            );
        }
        let slack = self.arc_slack;
        let xyz = |v: Vec3| [v.x, v.y, v.z];
        if maybe_short(chord, arc, slack)
            && short_of_arc(
                chord,
                arc,
                xyz(after.p - before.p),
                (xyz(before.v), xyz(before.a)),
                (xyz(after.v), xyz(after.a)),
                slack,
            )
            && !self.instants.breakpoint_within(before.t, after.t)
        {
            self.check_arc(before, after, place);
        }
    }

    /// Where the motion suggests the arc-length table is wrong between two samples:
    /// their advance of s against the path's length between their parameters,
    /// integrated afresh ([`Path::arc_between`]), signed by the direction of u. A
    /// [`ViolationKind::ArcLengthError`] when they differ by more than 1e-6 of the
    /// advance plus the slack of the chord tests; no verdict where that length is
    /// not known; without the path, the suspicion itself is one (with the chord as
    /// the length).
    #[cold]
    #[inline(never)]
    fn check_arc(&mut self, before: &Edge, after: &Edge, place: &Place) {
        let advance = after.s - before.s;
        let length = match &self.path {
            Some(path) => {
                let (a, b) = (before.u.min(after.u), before.u.max(after.u));
                match path.arc_between(a, b) {
                    Some(l) => l.copysign(after.u - before.u),
                    // Not known (|C'| not finite, or the rules ran out): no verdict.
                    None => return,
                }
            }
            None => (after.p - before.p).norm(),
        };
        let off = (advance - length).abs();
        if off > advance.abs() * 1e-6 + self.arc_slack {
            self.record(
                31,
                ViolationKind::ArcLengthError,
                None,
                length,
                advance,
                off,
                *place,
            );
        }
    }

    /// Records joint `i`'s position `q` outside its range (the slow path).
    #[cold]
    #[inline(never)]
    fn record_position(&mut self, i: usize, q: f64, sample: &Sample) {
        let (lo, hi) = (self.bounds.lo[i], self.bounds.hi[i]);
        let (limit, excess) = if q < lo { (lo, lo - q) } else { (hi, q - hi) };
        let joint = Some(i as u8 + 1);
        self.record(
            i,
            ViolationKind::Position,
            joint,
            limit,
            q,
            excess,
            Place::of(sample),
        );
    }

    /// Records joint `i`'s rate of order `k` (0 velocity, 1 acceleration, 2 jerk)
    /// beyond its limit (the slow path).
    #[cold]
    #[inline(never)]
    fn record_rate(&mut self, k: usize, i: usize, value: f64, sample: &Sample) {
        let kind = [
            ViolationKind::Velocity,
            ViolationKind::Acceleration,
            ViolationKind::Jerk,
        ][k];
        let max = self.bounds.max[k][i];
        let joint = Some(i as u8 + 1);
        self.record(
            3 + 3 * k + i,
            kind,
            joint,
            max,
            value,
            value.abs() - max,
            Place::of(sample),
        );
    }

    /// Records a broken limit; `excess` ranks how bad it is (larger is worse).
    #[allow(clippy::too_many_arguments)]
    fn record(
        &mut self,
        slot: usize,
        kind: ViolationKind,
        joint: Option<u8>,
        limit: f64,
        value: f64,
        excess: f64,
        place: Place,
    ) {
        let idx = self.slots[slot];
        if idx == usize::MAX {
            self.slots[slot] = self.report.violations.len();
            self.report.violations.push(Violation {
                kind,
                joint,
                limit,
                first: place,
                first_value: value,
                worst: place,
                worst_value: value,
                samples: u64::from(!self.between),
                between_samples: self.between,
            });
            return;
        }
        let v = &mut self.report.violations[idx];
        if self.between {
            fold_between(v, (place, value), (place, value, limit, excess));
            return;
        }
        v.samples += 1;
        if excess > excess_of(v) {
            v.worst = place;
            v.worst_value = value;
            v.between_samples = false;
            // A position limit can be crossed on either side: keep the bound crossed.
            v.limit = limit;
        }
    }

    /// Folds in the checks of the samples that come right after this checker's (a
    /// later chunk of the same motion), as if one checker had seen them all in order:
    /// ties keep the earlier place.
    pub fn merge(&mut self, later: Checker) {
        if later.report.samples == 0 {
            return;
        }
        // The step into `later`'s first sample is checked after that sample's own
        // state records and before any later sample's, as sample by sample (a
        // sample's limits, then its steps), so the records keep that order.
        let mut boundary = match (self.last_q, later.first_q) {
            (Some(last), Some((first, place))) => Some((last, first, place)),
            _ => None,
        };
        if self.first_q.is_none() {
            self.first_q = later.first_q;
        }
        self.last_q = later.last_q;
        let o = later.report;
        let r = &mut self.report;
        r.samples += o.samples;
        r.last_t = o.last_t;
        r.fold_extrema(&o);
        for ov in o.violations {
            // Bit for bit: a place with a NaN coordinate is its own (`!=` would
            // run the step before that sample's own records).
            if let Some((last, first, place)) = boundary
                && !ov.first.same_bits(&place)
            {
                self.check_step(&last, &first, &place);
                boundary = None;
            }
            let slot = slot_of(ov.kind, ov.joint);
            let idx = self.slots[slot];
            if idx == usize::MAX {
                self.slots[slot] = self.report.violations.len();
                self.report.violations.push(ov);
                continue;
            }
            let v = &mut self.report.violations[idx];
            v.samples += ov.samples;
            if excess_of(&ov) > excess_of(v) {
                v.worst = ov.worst;
                v.worst_value = ov.worst_value;
                v.limit = ov.limit;
            }
        }
        if let Some((last, first, place)) = boundary {
            self.check_step(&last, &first, &place);
        }
        // The later intervals after those of this checker and of the boundary.
        if let (Some(list), Some(more)) = (&mut self.report.flagged, o.flagged) {
            if !more.into_iter().all(|w| push_flagged(list, w)) {
                self.report.flagged = None;
            }
        } else {
            self.report.flagged = None;
        }
    }

    /// The report so far.
    #[must_use]
    pub fn report(&self) -> &Report {
        &self.report
    }

    /// The finished report.
    #[must_use]
    pub fn finish(self) -> Report {
        self.report
    }
}

/// `*acc = max(*acc, v)`, keeping `*acc` when `v` is NaN or equal (so the earlier
/// of two tied values, also of ±0, in the pass and in [`Checker::merge`] alike): one
/// `maxsd`, where `f64::max` adds a NaN fix-up of four instructions.
#[inline(always)]
fn raise(acc: &mut f64, v: f64) {
    if v > *acc {
        *acc = v;
    }
}

/// `*acc = min(*acc, v)`, keeping `*acc` when `v` is NaN or equal (see [`raise`]).
#[inline(always)]
fn lower(acc: &mut f64, v: f64) {
    if v < *acc {
        *acc = v;
    }
}

/// The kinematic figures of one sample for the checks.
#[derive(Clone, Copy, Debug, Default)]
struct Kin {
    /// |FK(q) − p|, m: the round trip of the IK.
    err: f64,
    /// |r|, the tool's distance from the yaw axis, m.
    radius: f64,
    /// |sin(θ2 − θ1)|, dimensionless.
    elbow: f64,
}

/// [`Kin`] of up to four samples (lane i of the result is `group[i]`'s; lanes past
/// `group.len()` are padding), by the four-lane FK of `pose_lanes`. Lane i depends on
/// `group[i]` only, so any grouping gives the same figures.
#[inline]
fn kin_of(arm: &Arm, group: &[Sample]) -> [Kin; 4] {
    debug_assert!(group.len() <= 4);
    let mut q = [[0.0; 4]; 3];
    let mut p = [[0.0; 4]; 3];
    for (lane, s) in group.iter().take(4).enumerate() {
        for j in 0..3 {
            q[j][lane] = s.joints.q[j];
            p[j][lane] = s.cart.p[j];
        }
    }
    let pose = pose_lanes(arm, &q);
    let mut out = [Kin::default(); 4];
    for (i, k) in out.iter_mut().enumerate() {
        let lane = Pose {
            p: [pose.p[0][i], pose.p[1][i], pose.p[2][i]],
            r: pose.r[i],
            d: pose.d[i],
        };
        *k = kin_from(&lane, [p[0][i], p[1][i], p[2][i]]);
    }
    out
}

/// [`Kin`] of one sample by the arithmetic of one lane of [`kin_of`] (the same bits).
#[inline]
fn kin_one(arm: &Arm, sample: &Sample) -> Kin {
    let q = &sample.joints.q;
    let p = &sample.cart.p;
    kin_from(&pose_one(arm, [q.x, q.y, q.z]), [p.x, p.y, p.z])
}

/// The figures from the FK pose of a sample and its tool position `p` (m).
#[inline(always)]
fn kin_from(pose: &Pose, p: [f64; 3]) -> Kin {
    let dx = pose.p[0] - p[0];
    let dy = pose.p[1] - p[1];
    let dz = pose.p[2] - p[2];
    Kin {
        err: (dx * dx + dy * dy + dz * dz).sqrt(),
        radius: pose.r.abs(),
        elbow: pose.d.abs(),
    }
}

/// `f` of each sample of a group, lane `l` of the result is `f(&g[l])`.
#[inline(always)]
fn lanes_of(g: &[Sample; 4], f: impl Fn(&Sample) -> f64) -> [f64; 4] {
    [f(&g[0]), f(&g[1]), f(&g[2]), f(&g[3])]
}

/// [`Kin`] of four samples in lanes.
#[derive(Clone, Copy, Debug)]
struct KinLanes {
    /// |FK(q) − p| per lane, m.
    err: F4,
    /// |r| per lane, m.
    radius: F4,
    /// |sin(θ2 − θ1)| per lane, dimensionless.
    elbow: F4,
}

/// [`Kin`] of four samples from their joint angles `q[j][lane]` (rad) and tool
/// positions `p[j][lane]` (m): the kinematics' FK and D (`TrigL::from_parts`,
/// `point_from`: the arithmetic of `pose_lanes`) and [`kin_from`], in their order,
/// on whole lane vectors (IEEE lane by lane, so each lane has the bits of
/// [`kin_one`] for its sample; tested).
#[inline(always)]
fn kin_lanes(arm: &Arm, q: &[[f64; 4]; 3], p: &[[f64; 4]; 3]) -> KinLanes {
    let t1 = sin_cos_lanes(q[0]);
    let t2 = sin_cos_lanes(q[1]);
    let t3 = sin_cos_lanes(q[2]);
    // The kinematics' own FK and D, generic over the lane type.
    let f = F4::new;
    let t = TrigL::from_parts(
        arm,
        [
            f(t1.sin),
            f(t1.cos),
            f(t2.sin),
            f(t2.cos),
            f(t3.sin),
            f(t3.cos),
        ],
    );
    let [x, y, z] = point_from(arm, &t);
    let dx = x - F4::new(p[0]);
    let dy = y - F4::new(p[1]);
    let dz = z - F4::new(p[2]);
    KinLanes {
        err: (dx * dx + dy * dy + dz * dz).sqrt(),
        radius: t.r.abs(),
        elbow: t.d.abs(),
    }
}

/// |v| lane by lane, in the order of `Vec3::norm` (((x² + y²) + z²), then √).
#[inline(always)]
fn norm4(v: [F4; 3]) -> F4 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Whether `wide`'s `fast_max`/`fast_min` are x86's `MAXPD`/`MINPD` here, whose
/// rule on ties, ±0 and NaN is exactly [`raise`]'s and [`lower`]'s (see [`raise4`]).
const MINMAX_IS_X86: bool = cfg!(all(
    any(target_arch = "x86", target_arch = "x86_64"),
    target_feature = "sse2"
));

/// [`raise`] lane by lane: `v > acc ? v : acc` (keeps `acc` for a NaN `v` and for an
/// equal one, ±0 included). On x86 that is exactly `MAXPD v, acc` (`wide`'s
/// `fast_max` there), one instruction where the compare and blend take five;
/// elsewhere the compare and blend (tested either way).
#[inline(always)]
fn raise4(acc: F4, v: F4) -> F4 {
    extreme4::<true, MINMAX_IS_X86>(acc, v)
}

/// [`lower`] lane by lane: `v < acc ? v : acc` (`MINPD v, acc` on x86, see
/// [`raise4`]).
#[inline(always)]
fn lower4(acc: F4, v: F4) -> F4 {
    extreme4::<false, MINMAX_IS_X86>(acc, v)
}

/// [`raise4`] (`UP`) or [`lower4`], with `fast_max`/`fast_min` (`X86`, only where
/// [`MINMAX_IS_X86`]) or with the compare and blend.
#[inline(always)]
fn extreme4<const UP: bool, const X86: bool>(acc: F4, v: F4) -> F4 {
    use crate::kinematics::lanes::Real;
    match (UP, X86) {
        (true, true) => v.fast_max(acc),
        (false, true) => v.fast_min(acc),
        (true, false) => <F4 as Real>::select(v.simd_gt(acc), v, acc),
        (false, false) => <F4 as Real>::select(v.simd_lt(acc), v, acc),
    }
}

/// The first lane of the smallest of `v` below `best` (NaN never is), as
/// `for l in 0..4 { if v[l] < best { best = v[l] } }` would leave it.
#[inline(always)]
fn first_below(v: &[f64; 4], mut best: f64) -> Option<usize> {
    let mut at = None;
    for (l, &x) in v.iter().enumerate() {
        if x < best {
            best = x;
            at = Some(l);
        }
    }
    at
}

/// All bits set (a lane kept by `&`).
const KEEP: f64 = f64::from_bits(u64::MAX);
/// All bits but the sign (`&` gives |x|).
const ABS: f64 = f64::from_bits(!(1 << 63));
/// `&` with it keeps the three angles of [`joint_lanes`]'s first vector and takes
/// |θ̇1| of its last lane.
const ANGLES_THEN_ABS: F4 = F4::new([KEEP, KEEP, KEEP, ABS]);

/// The twelve joint values of a sample as three lane vectors:
/// [θ1, θ2, θ3, θ̇1], [θ̇2, θ̇3, θ̈1, θ̈2], [θ̈3, θ⃛1, θ⃛2, θ⃛3].
#[inline(always)]
fn joint_lanes(s: &Sample) -> [F4; 3] {
    let j = &s.joints;
    [
        F4::new([j.q.x, j.q.y, j.q.z, j.qd.x]),
        F4::new([j.qd.y, j.qd.z, j.qdd.x, j.qdd.y]),
        F4::new([j.qdd.z, j.qddd.x, j.qddd.y, j.qddd.z]),
    ]
}

/// The running figures of [`Checker::observe_chunk`] over its groups, in lanes.
struct Run {
    /// Running maxima in the layout of [`joint_lanes`] (after `&` with
    /// [`ANGLES_THEN_ABS`] and |·|): [θ1, θ2, θ3 max, |θ̇1|], [|θ̇2|, |θ̇3|, |θ̈1|,
    /// |θ̈2|], [|θ̈3|, |θ⃛1|, |θ⃛2|, |θ⃛3|].
    hi: [F4; 3],
    /// Running minima of θ1, θ2, θ3 (lanes 0–2; lane 3 unused).
    lo: F4,
    /// Running max |ṗ| (m/s), |p̈| (m/s²), ||ṗ| − |ṡ|| (m/s) and |FK(q) − p| (m), per
    /// lane (each lane over its own samples: folded together at the end).
    speed: F4,
    acceleration: F4,
    speed_error: F4,
    position_error: F4,
    /// The latest sample's edge.
    prev: Edge,
}

impl Run {
    /// The running figures of `r`, after the sample of `prev`.
    fn start(r: &Report, prev: Edge) -> Run {
        let (w, a, j, t) = (r.peak_omega, r.peak_alpha, r.peak_jerk, r.theta_range);
        Run {
            hi: [
                F4::new([t[0][1], t[1][1], t[2][1], w[0]]),
                F4::new([w[1], w[2], a[0], a[1]]),
                F4::new([a[2], j[0], j[1], j[2]]),
            ],
            lo: F4::new([t[0][0], t[1][0], t[2][0], f64::INFINITY]),
            speed: F4::splat(r.peak_speed),
            acceleration: F4::splat(r.peak_acceleration),
            speed_error: F4::splat(r.max_speed_error),
            position_error: F4::splat(r.max_position_error),
            prev,
        }
    }

    /// Writes the running figures back into `r`, after `groups` groups of four
    /// ending with `last`. The tool's maxima are of non-negative values (norms and
    /// magnitudes: never −0), whose maximum is one value whatever the order; the
    /// lanes are folded in lane order, as the pass would.
    fn finish(&self, r: &mut Report, last: &Sample, groups: usize) {
        let [h0, h1, h2] = self.hi.map(F4::to_array);
        let lo = self.lo.to_array();
        r.theta_range = [[lo[0], h0[0]], [lo[1], h0[1]], [lo[2], h0[2]]];
        r.peak_omega = [h0[3], h1[0], h1[1]];
        r.peak_alpha = [h1[2], h1[3], h2[0]];
        r.peak_jerk = [h2[1], h2[2], h2[3]];
        for (acc, lanes) in [
            (&mut r.peak_speed, self.speed),
            (&mut r.peak_acceleration, self.acceleration),
            (&mut r.max_speed_error, self.speed_error),
            (&mut r.max_position_error, self.position_error),
        ] {
            for v in lanes.to_array() {
                raise(acc, v);
            }
        }
        r.samples += 4 * groups as u64;
        r.last_t = last.t;
    }
}

/// The per-checker constants of [`Checker::observe_group`]'s tests, in lanes.
struct LaneConsts {
    /// The largest allowed values in the layout of [`Run::hi`]: upper angle bounds
    /// (rad) and rate limits (rad/s, rad/s², rad/s³), +∞ where none.
    hi: [F4; 3],
    /// The lower angle bounds (rad) in lanes 0–2, −∞ where none (and in lane 3).
    lo: F4,
    /// The singularity thresholds, m and dimensionless.
    radius: F4,
    elbow: F4,
    /// π, the largest step of a joint angle between samples, rad.
    pi: F4,
    /// The chord allowed for an arc a is `a · arc_scale + chord_slack` (m).
    arc_scale: F4,
    chord_slack: F4,
    /// Per joint, the acceleration and jerk limits (rad/s², rad/s³; +∞ where none)
    /// for the tests of the rates between samples: limit · dt is never above
    /// [`allowed_change`]'s (limit · dt) · (1 + 1e-6) + (terms ≥ 0), rounding being
    /// monotone, so the lane test lets through all that `check_step` records.
    rate_limit: [[F4; 2]; 3],
    /// Whether any acceleration or jerk limit is set.
    any_rate_limit: bool,
    /// Whether the steps between samples are tested ([`Checker::with_step_tests`]).
    steps: bool,
    /// Whether the samples are tested for resolving the motion
    /// ([`Checker::with_resolution_tests`], where the steps are tested).
    resolution: bool,
    /// Per joint, whether it has a jerk limit (its acceleration steps are tested).
    jerk_limited: [bool; 3],
    /// [`Checker`]'s `s_noise`, m.
    s_noise: f64,
    /// 1 / the arm's reach L1 + L2, 1/m.
    per_reach: f64,
    /// [`Checker`]'s `per_link`, 1/m.
    per_link: f64,
}

impl LaneConsts {
    fn of(c: &Checker) -> LaneConsts {
        let b = &c.bounds;
        let [v, a, j] = b.max;
        LaneConsts {
            hi: [
                F4::new([b.hi[0], b.hi[1], b.hi[2], v[0]]),
                F4::new([v[1], v[2], a[0], a[1]]),
                F4::new([a[2], j[0], j[1], j[2]]),
            ],
            lo: F4::new([b.lo[0], b.lo[1], b.lo[2], f64::NEG_INFINITY]),
            radius: F4::splat(c.thresholds.radius),
            elbow: F4::splat(c.thresholds.elbow),
            pi: F4::splat(std::f64::consts::PI),
            arc_scale: F4::splat(1.0 + 1e-6),
            chord_slack: F4::splat(c.arc_slack),
            rate_limit: [0, 1, 2].map(|i| [F4::splat(a[i]), F4::splat(j[i])]),
            any_rate_limit: a.iter().chain(&j).any(|l| l.is_finite()),
            steps: c.step_tests,
            resolution: c.step_tests && c.resolution_tests,
            jerk_limited: c.limits.jerk.map(|l| l.is_some()),
            s_noise: c.s_noise,
            per_reach: c.per_reach,
            per_link: c.per_link,
        }
    }
}

/// Whether a denser pass over the same motion supersedes the records of `kind`
/// ([`Report::supersede`]).
fn superseded(kind: ViolationKind) -> bool {
    matches!(
        kind,
        ViolationKind::Unresolved
            | ViolationKind::VelocityStepBetweenSamples
            | ViolationKind::AccelerationStepBetweenSamples
    )
}

/// How far past its limit a violation's worst value is (larger is worse).
/// Whether `excess` is worse than `old` by more than rounding (1e-12 of the value
/// or limit): a place between the samples takes the worst only then, so that a
/// plateau broken at every sample keeps its worst at a sample.
fn beats(excess: f64, old: f64, value: f64, limit: f64) -> bool {
    // An infinite limit (a jump on a joint without the limit it breaks) scales
    // nothing: with it in the tolerance no place ever beat the first (found by
    // review: of two corners, the 5.7° one stayed the worst beside an 84° one).
    let scale = if limit.is_finite() {
        value.abs().max(limit.abs())
    } else {
        value.abs()
    };
    excess > old + 1e-12 * scale
}

/// Folds a place between the output samples into `v`: the first place moves to
/// `first` when earlier (so that the first is never after the worst), the worst to
/// `worst` (place, value, limit crossed, excess) when it [`beats`] it, marked
/// [`Violation::between_samples`]; no sample is counted.
fn fold_between(v: &mut Violation, first: (Place, f64), worst: (Place, f64, f64, f64)) {
    if first.0.t < v.first.t {
        (v.first, v.first_value) = first;
    }
    let (place, value, limit, excess) = worst;
    if beats(excess, excess_of(v), value, limit) {
        v.worst = place;
        v.worst_value = value;
        v.limit = limit;
        v.between_samples = true;
    }
}

fn excess_of(v: &Violation) -> f64 {
    match v.kind {
        ViolationKind::Position => (v.worst_value - v.limit).abs(),
        ViolationKind::NearYawAxis | ViolationKind::NearStretchedOrFolded => {
            v.limit - v.worst_value
        }
        ViolationKind::VelocityJump | ViolationKind::AccelerationJump => v.worst_value,
        ViolationKind::ChordExceedsArc => v.worst_value - v.limit,
        ViolationKind::SpeedError => (v.worst_value - v.limit).abs(),
        ViolationKind::ArcLengthError => (v.worst_value - v.limit).abs(),
        _ => v.worst_value.abs() - v.limit,
    }
}

/// The slot of a (kind, joint) pair in [`Checker::slots`]: the index used by
/// `observe` (position 0–2, velocity 3–5, acceleration 6–8, jerk 9–11, yaw axis 12,
/// stretched or folded 13).
fn slot_of(kind: ViolationKind, joint: Option<u8>) -> usize {
    let j = usize::from(joint.unwrap_or(1).clamp(1, 3)) - 1;
    match kind {
        ViolationKind::Position => j,
        ViolationKind::Velocity => 3 + j,
        ViolationKind::Acceleration => 6 + j,
        ViolationKind::Jerk => 9 + j,
        ViolationKind::NearYawAxis => 12,
        ViolationKind::NearStretchedOrFolded => 13,
        ViolationKind::Jump => 14 + j,
        ViolationKind::VelocityJump => 17 + j,
        ViolationKind::AccelerationJump => 20 + j,
        ViolationKind::ChordExceedsArc => 23,
        ViolationKind::AccelerationBetweenSamples => 24 + j,
        ViolationKind::JerkBetweenSamples => 27 + j,
        ViolationKind::SpeedError => 30,
        ViolationKind::ArcLengthError => 31,
        ViolationKind::VelocityStepBetweenSamples => 32 + j,
        ViolationKind::AccelerationStepBetweenSamples => 35 + j,
        ViolationKind::Unresolved => 38 + j,
    }
}

/// `slot` lowered to `t` (s), or set to it when empty.
fn earliest(slot: &mut Option<f64>, t: f64) {
    if slot.is_none_or(|s| t < s) {
        *slot = Some(t);
    }
}

impl Report {
    /// Folds in `dense`, the report of a check pass over the same motion on a
    /// denser grid of instants (a coarse output's check between its samples): the
    /// peaks, ranges and errors become those of both, the singularity margins the
    /// smaller (ties keep this report's place), and a limit broken on the grid is
    /// added, or raises this report's worst value of it, marked
    /// [`Violation::between_samples`]. The samples and first places stay this
    /// report's where it has them.
    pub fn absorb_dense(&mut self, dense: Report) {
        self.dense_instants += dense.samples;
        self.fold_extrema(&dense);
        for dv in dense.violations {
            let same = |v: &&mut Violation| v.kind == dv.kind && v.joint == dv.joint;
            match self.violations.iter_mut().find(same) {
                Some(v) => {
                    let worst = (dv.worst, dv.worst_value, dv.limit, excess_of(&dv));
                    fold_between(v, (dv.first, dv.first_value), worst);
                }
                None => self.violations.push(Violation {
                    samples: 0,
                    between_samples: true,
                    ..dv
                }),
            }
        }
    }

    /// Whether the samples of the pass did not resolve the motion somewhere
    /// ([`ViolationKind::Unresolved`]).
    #[must_use]
    pub fn unresolved(&self) -> bool {
        self.violations
            .iter()
            .any(|v| v.kind == ViolationKind::Unresolved)
    }

    /// Whether a denser pass over the same motion would supersede some of this
    /// pass's records ([`Report::supersede`]): where its samples did not
    /// resolve the motion, or stepped between them.
    #[must_use]
    pub fn wants_denser(&self) -> bool {
        self.violations.iter().any(|v| superseded(v.kind))
    }

    /// Drops the records that the `denser` passes over the same motion (a grid
    /// denser than this report's, over the motion or over windows of it) supersede,
    /// before their reports are folded in ([`Report::absorb_dense`]): where the
    /// instants did not resolve the motion ([`ViolationKind::Unresolved`]), and the
    /// steps between them ([`ViolationKind::VelocityStepBetweenSamples`],
    /// [`ViolationKind::AccelerationStepBetweenSamples`]) of a joint that the denser
    /// passes do not see step too: a motion faster than the sampling steps as well
    /// (found on a line with a 160 Hz ripple at 666 Hz). A step seen again (a
    /// corner no breakpoint declares) keeps its output samples and first place,
    /// and its worst is folded in (found by review: a corner's record read "no
    /// output sample breaks it" at an output sample).
    pub fn supersede(&mut self, denser: &[Report]) {
        let seen = |kind, joint| {
            denser.iter().any(|r| {
                r.violations
                    .iter()
                    .any(|v| v.kind == kind && v.joint == joint)
            })
        };
        self.violations.retain(|v| {
            !superseded(v.kind) || (v.kind != ViolationKind::Unresolved && seen(v.kind, v.joint))
        });
    }

    /// Drops the changes of a joint rate between samples
    /// ([`ViolationKind::AccelerationBetweenSamples`],
    /// [`ViolationKind::JerkBetweenSamples`]) that the rate's own peak explains: a
    /// mean acceleration (jerk) over an interval no larger than the joint's peak
    /// acceleration (jerk) to 1e-6, which then breaks the limit itself and is
    /// reported as such. What remains is a change no peak found accounts for: a jump, or a
    /// peak between the samples larger than any found. `plan::run` calls it last,
    /// after the peaks were searched for between the samples.
    pub fn drop_explained_rate_changes(&mut self) {
        let (alpha, jerk) = (self.peak_alpha, self.peak_jerk);
        self.violations.retain(|v| {
            let peak = match (v.kind, v.joint) {
                (ViolationKind::AccelerationBetweenSamples, Some(j)) => alpha[usize::from(j) - 1],
                (ViolationKind::JerkBetweenSamples, Some(j)) => jerk[usize::from(j) - 1],
                _ => return true,
            };
            // 1e-6: the rounding of a change over a short interval (a twin of
            // +7e-11 at 500 kHz, found by this session's hunt).
            v.worst_value > peak * (1.0 + 1e-6)
        });
    }

    /// Folds in the peaks, ranges, errors and singularity margins of `o` (of other
    /// samples or instants of the same motion): the larger peaks and errors, the
    /// wider ranges, the smaller margins (ties keep this report's place).
    fn fold_extrema(&mut self, o: &Report) {
        for i in 0..3 {
            if let Some(t) = o.acceleration_steps[i] {
                earliest(&mut self.acceleration_steps[i], t);
            }
            raise(&mut self.peak_omega[i], o.peak_omega[i]);
            raise(&mut self.peak_alpha[i], o.peak_alpha[i]);
            raise(&mut self.peak_jerk[i], o.peak_jerk[i]);
            lower(&mut self.theta_range[i][0], o.theta_range[i][0]);
            raise(&mut self.theta_range[i][1], o.theta_range[i][1]);
        }
        raise(&mut self.peak_speed, o.peak_speed);
        raise(&mut self.peak_acceleration, o.peak_acceleration);
        raise(&mut self.max_position_error, o.max_position_error);
        raise(&mut self.max_speed_error, o.max_speed_error);
        let s = &mut self.singularity;
        if o.singularity.radius < s.radius {
            s.radius = o.singularity.radius;
            s.radius_at = o.singularity.radius_at;
        }
        if o.singularity.elbow < s.elbow {
            s.elbow = o.singularity.elbow;
            s.elbow_at = o.singularity.elbow_at;
        }
    }

    /// The uniform time scale factor (≤ 1) that brings every velocity, acceleration and
    /// jerk peak within `limits`, given that slowing by λ scales them by λ, λ², λ³.
    /// 1 when every peak is already within its limit.
    #[must_use]
    pub fn fit_factor(&self, limits: &JointLimits) -> f64 {
        let mut f: f64 = 1.0;
        for i in 0..3 {
            if let Some(m) = limits.velocity[i]
                && self.peak_omega[i] > m
            {
                f = f.min(m / self.peak_omega[i]);
            }
            if let Some(m) = limits.acceleration[i]
                && self.peak_alpha[i] > m
            {
                f = f.min((m / self.peak_alpha[i]).sqrt());
            }
            if let Some(m) = limits.jerk[i]
                && self.peak_jerk[i] > m
            {
                f = f.min((m / self.peak_jerk[i]).cbrt());
            }
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Arm;
    use crate::math::Vec3;

    /// A checker without the resolution tests ([`Checker::with_resolution_tests`]):
    /// the samples of these tests are made by hand, their rates not the
    /// derivatives of their angles.
    fn plain(arm: &Arm, th: SingularityThresholds) -> Checker {
        Checker::new(arm, th).with_resolution_tests(false)
    }

    /// A place prints six decimals as before, and a huge value (s, u or a coordinate
    /// of 1e300, found by the hunter with hundreds of digits) in a few characters.
    #[test]
    fn a_place_prints_short() {
        let p = Place::new(4.0, 0.1, 2.5, &Vec3::new(0.2, 0.35, -0.1));
        assert_eq!(
            p.to_string(),
            "t = 4.000000 s, s = 0.100000 m, u = 2.500000, p = (0.200000, 0.350000, -0.100000) m"
        );
        let p = Place::new(
            1e300,
            1.2296689117361802e297,
            2.5e298,
            &Vec3::new(1e300, 0.35, -7.8125e295),
        );
        assert_eq!(
            p.to_string(),
            "t = 1e300 s, s = 1.229669e297 m, u = 2.5e298, p = (1e300, 0.350000, -7.8125e295) m"
        );
    }

    /// A violation's values print like a place's: six decimals while short, a few
    /// characters for a huge one (a joint velocity of 3e300 rad/s, a limit of 1e300).
    #[test]
    fn a_violation_prints_huge_values_short() {
        let at = Place::new(0.5, 0.1, 0.2, &Vec3::new(0.2, 0.35, 0.1));
        let v = |worst_value: f64, limit: f64| Violation {
            kind: ViolationKind::Velocity,
            joint: Some(2),
            limit,
            first: at,
            first_value: worst_value,
            worst: at,
            worst_value,
            samples: 1,
            between_samples: false,
        };
        let msg = v(3.0, 2.0).to_string();
        assert!(
            msg.starts_with("|omega2| = 3.000000 rad/s exceeds its limit 2 rad/s (by 50.0%)"),
            "{msg}"
        );
        let msg = v(-3e300, 1e-300).to_string();
        assert!(
            msg.starts_with("|omega2| = 3e300 rad/s exceeds its limit 1e-300 rad/s (by inf%)"),
            "{msg}"
        );
        let msg = v(3e300, 1e300).to_string();
        assert!(
            msg.starts_with("|omega2| = 3e300 rad/s exceeds its limit 1e300 rad/s (by 200.0%)"),
            "{msg}"
        );
    }

    fn sample_at(arm: &Arm, t: f64, q: Vec3, qd: Vec3) -> Sample {
        let mut s = Sample {
            t,
            s: t,
            u: t,
            ..Sample::default()
        };
        s.joints.q = q;
        s.joints.qd = qd;
        s.cart.p = arm.forward(&q);
        s
    }

    /// Flagged intervals within four intervals of the last stretch's end join it
    /// (by hand: 1 ms intervals); farther ones begin a stretch; a full list takes
    /// a new stretch no more, but still joins.
    #[test]
    fn flagged_intervals_join_into_stretches() {
        let h = 1e-3;
        let mut list = Vec::new();
        for w in [
            [0.0, h, h],
            [h, 2.0 * h, h],
            [5.0 * h, 6.0 * h, h],
            [11.0 * h, 12.0 * h, h],
        ] {
            assert!(push_flagged(&mut list, w));
        }
        // 5 ms begins 3 intervals after 2 ms (joins); 11 ms begins 5 after 6 ms.
        assert_eq!(list, vec![[0.0, 6.0 * h, h], [11.0 * h, 12.0 * h, h]]);
        let mut full: Vec<[f64; 3]> = (0..MAX_FLAGGED)
            .map(|k| {
                let a = 10.0 * k as f64 * h;
                [a, a + h, h]
            })
            .collect();
        let end = full[MAX_FLAGGED - 1][1];
        assert!(push_flagged(&mut full, [end + h, end + 2.0 * h, h]));
        assert!(!push_flagged(
            &mut full,
            [end + 10.0 * h, end + 11.0 * h, h]
        ));
        assert_eq!(full.len(), MAX_FLAGGED);
    }

    /// The resolution test against the closed form of a sinusoid: joint i moves as
    /// c_i + 0.1 sin(2πt + ψ_i) rad, with its exact rates, sampled n times per
    /// period. At six samples per period or fewer the identities fail at every
    /// phase (by at least 1.6e-3 of their terms at n = 6, [`RESOLUTION`]'s figures),
    /// at eight or more they hold at every phase (within 5.4e-4); and four samples
    /// at a time in lanes give one at a time's report to the bit.
    #[test]
    fn a_sinusoid_sampled_six_times_per_period_or_fewer_is_unresolved() {
        let arm = Arm::default();
        let th = SingularityThresholds::default();
        let w = 2.0 * std::f64::consts::PI;
        let sample = |t: f64, psi: f64| {
            let mut s = Sample {
                t,
                s: t,
                u: t,
                ..Sample::default()
            };
            // The d-th derivative of 0.1 sin(w t + ψ_i).
            let f = |i: usize, d: i32| {
                let x = w * t + psi + 2.0 * i as f64;
                let trig = [x.sin(), x.cos(), -x.sin(), -x.cos()][d as usize];
                0.1 * w.powi(d) * trig
            };
            let v = |d: i32| Vec3::new(f(0, d), f(1, d), f(2, d));
            s.joints.q = Vec3::new(0.3, -0.6, 0.2) + v(0);
            (s.joints.qd, s.joints.qdd, s.joints.qddd) = (v(1), v(2), v(3));
            s.cart.p = arm.forward(&s.joints.q);
            s
        };
        for n in [1.0, 2.0, 3.0, 4.5, 6.0, 8.0, 12.0, 100.0] {
            for phase in 0..12 {
                let psi = f64::from(phase) * 0.53;
                let samples: Vec<Sample> = (0..41).map(|k| sample(f64::from(k) / n, psi)).collect();
                let mut one = Checker::new(&arm, th);
                for s in &samples {
                    one.observe(s, 0.0);
                }
                let mut lanes = Checker::new(&arm, th);
                lanes.observe_chunk(&samples);
                assert_eq!(lanes.report(), one.report(), "n = {n}, phase {phase}");
                let r = one.finish();
                // Unresolved, or where the samples see a velocity step with no
                // acceleration to explain it (such as at n = 2 with q̈ = 0 at the
                // samples), a step: either makes `plan::run` check on a denser grid.
                let flagged: Vec<_> = r
                    .violations
                    .iter()
                    .filter(|v| {
                        matches!(
                            v.kind,
                            ViolationKind::Unresolved | ViolationKind::VelocityStepBetweenSamples
                        )
                    })
                    .collect();
                let what = format!("n = {n}, phase {phase}: {flagged:?}");
                assert_eq!(r.wants_denser(), !flagged.is_empty(), "{what}");
                if n <= 6.0 {
                    // Every interval of every joint.
                    for joint in 1..=3 {
                        let of = flagged.iter().filter(|v| v.joint == Some(joint));
                        assert_eq!(of.map(|v| v.samples).sum::<u64>(), 40, "{what}");
                    }
                    let unresolved = flagged
                        .iter()
                        .filter(|v| v.kind == ViolationKind::Unresolved);
                    assert!(unresolved.clone().all(|v| v.worst_value > 1.6e-3), "{what}");
                } else {
                    assert!(flagged.is_empty(), "{what}");
                }
            }
        }
    }

    /// A change between samples explained by the joint's peak (to 1e-6: the
    /// rounding of a change over a short interval) is dropped; one beyond it, a
    /// jump, stays.
    #[test]
    fn rate_changes_explained_by_the_peak_are_dropped() {
        let mut c = plain(&Arm::default(), SingularityThresholds::default());
        c.report.peak_alpha = [2.0, 3.0, 4.0];
        c.report.peak_jerk = [20.0, 30.0, 40.0];
        let place = Place::new(0.5, 0.5, 0.5, &Vec3::zeros());
        let kinds = [
            (
                ViolationKind::AccelerationBetweenSamples,
                1,
                2.0 * (1.0 + 7e-11),
            ),
            (
                ViolationKind::AccelerationBetweenSamples,
                2,
                3.0 * (1.0 + 1e-5),
            ),
            (ViolationKind::JerkBetweenSamples, 3, 40.0),
            (ViolationKind::JerkBetweenSamples, 1, 20.0 * 1.5),
            (ViolationKind::Acceleration, 1, 2.0),
        ];
        for (k, joint, value) in kinds {
            c.record(
                slot_of(k, Some(joint)),
                k,
                Some(joint),
                1.0,
                value,
                value,
                place,
            );
        }
        let mut r = c.finish();
        r.drop_explained_rate_changes();
        let left: Vec<_> = r.violations.iter().map(|v| (v.kind, v.joint)).collect();
        assert_eq!(
            left,
            [
                (ViolationKind::AccelerationBetweenSamples, Some(2)),
                (ViolationKind::JerkBetweenSamples, Some(1)),
                (ViolationKind::Acceleration, Some(1)),
            ]
        );
    }

    fn limited_arm() -> Arm {
        let mut arm = Arm::default();
        arm.limits.velocity = [Some(1.0), None, Some(2.0)];
        arm.limits.acceleration = [Some(4.0), None, None];
        arm.limits.jerk = [None, Some(27.0), None];
        arm.limits.position = [None, None, Some([-1.0, 1.0])];
        arm
    }

    #[test]
    fn records_first_and_worst_place_of_each_violation() {
        let arm = limited_arm();
        // The velocities step without accelerations: no test for undeclared steps.
        let mut c = plain(&arm, SingularityThresholds::default()).with_step_tests(false);
        let q = Vec3::new(0.3, -0.4, 0.2);
        // 2 s apart: no velocity change is more than the acceleration limit allows.
        for (t, w) in [(0.0, 0.5), (2.0, 1.5), (4.0, -3.0), (6.0, 1.2), (8.0, 0.1)] {
            c.observe(&sample_at(&arm, t, q, Vec3::new(w, 0.0, 0.0)), 0.0);
        }
        let r = c.finish();
        assert_eq!(r.samples, 5);
        assert_eq!(r.peak_omega[0], 3.0);
        assert_eq!(r.violations.len(), 1);
        let v = r.violations[0];
        assert_eq!(
            (v.kind, v.joint, v.limit),
            (ViolationKind::Velocity, Some(1), 1.0)
        );
        assert_eq!((v.first.t, v.first_value), (2.0, 1.5));
        assert_eq!((v.worst.t, v.worst_value), (4.0, -3.0));
        assert_eq!(v.samples, 3);
        let msg = v.to_string();
        assert!(
            msg.contains("omega1") && msg.contains("t = 4.000000 s"),
            "{msg}"
        );
    }

    #[test]
    fn position_limit_keeps_the_bound_crossed() {
        let arm = limited_arm();
        let mut c = plain(&arm, SingularityThresholds::default());
        c.observe(
            &sample_at(&arm, 0.0, Vec3::new(0.3, -0.4, 1.2), Vec3::zeros()),
            0.0,
        );
        c.observe(
            &sample_at(&arm, 1.0, Vec3::new(0.3, -0.4, -1.5), Vec3::zeros()),
            0.0,
        );
        let v = c.finish().violations[0];
        assert_eq!(v.kind, ViolationKind::Position);
        assert_eq!((v.first_value, v.worst_value, v.limit), (1.2, -1.5, -1.0));
    }

    #[test]
    fn singularity_nearness_is_reported_with_its_place() {
        let arm = Arm::default();
        let mut c = plain(&arm, SingularityThresholds::default());
        // Stretched arm: θ1 = θ2.
        c.observe(
            &sample_at(&arm, 0.5, Vec3::new(0.2, 0.2 + 1e-3, 0.0), Vec3::zeros()),
            0.0,
        );
        let r = c.finish();
        assert!(r.singularity.elbow < 2e-3);
        assert_eq!(r.singularity.elbow_at.t, 0.5);
        assert_eq!(r.violations[0].kind, ViolationKind::NearStretchedOrFolded);
    }

    /// Checking samples in two chunks and merging equals checking them in one go.
    #[test]
    fn merging_chunks_equals_one_pass() {
        let arm = limited_arm();
        let th = SingularityThresholds::default();
        let samples: Vec<Sample> = (0..40)
            .map(|k| {
                let t = k as f64 * 0.1;
                let q = Vec3::new(0.3 + 0.02 * t, -0.4, 1.3 * (t - 2.0).sin());
                let qd = Vec3::new(1.4 * (3.0 * t).sin(), 0.2, 2.5 * (t * 1.7).cos());
                sample_at(&arm, t, q, qd)
            })
            .collect();
        let mut whole = plain(&arm, th);
        for s in &samples {
            whole.observe(s, 0.0);
        }
        for cut in [1, 7, 20, 39] {
            let mut a = plain(&arm, th);
            let mut b = plain(&arm, th);
            for s in &samples[..cut] {
                a.observe(s, 0.0);
            }
            for s in &samples[cut..] {
                b.observe(s, 0.0);
            }
            a.merge(b);
            assert_eq!(a.report(), whole.report(), "cut at {cut}");
        }
        assert!(whole.report().violations.len() >= 3);
    }

    /// A 2π wrap between consecutive samples is reported, within a chunk and across
    /// the boundary of two merged chunks.
    #[test]
    fn angle_jumps_are_reported_even_across_chunks() {
        let arm = Arm::default();
        let th = SingularityThresholds::default();
        let q = |z: f64| Vec3::new(0.3, -0.4, z);
        let mut one = plain(&arm, th);
        one.observe(&sample_at(&arm, 0.0, q(3.1), Vec3::zeros()), 0.0);
        one.observe(&sample_at(&arm, 0.1, q(-3.1), Vec3::zeros()), 0.0);
        let v = one.finish().violations;
        assert_eq!((v[0].kind, v[0].joint), (ViolationKind::Jump, Some(3)));
        assert!((v[0].worst_value - 6.2).abs() < 1e-12 && v[0].worst.t == 0.1);
        let mut a = plain(&arm, th);
        let mut b = plain(&arm, th);
        a.observe(&sample_at(&arm, 0.0, q(3.1), Vec3::zeros()), 0.0);
        b.observe(&sample_at(&arm, 0.1, q(-3.1), Vec3::zeros()), 0.0);
        a.merge(b);
        assert_eq!(a.report().violations.len(), 1);
        assert_eq!(a.report().violations[0].kind, ViolationKind::Jump);
        // A continuous motion past π is no jump.
        let mut c = plain(&arm, th);
        c.observe(&sample_at(&arm, 0.0, q(3.1), Vec3::zeros()), 0.0);
        c.observe(&sample_at(&arm, 0.1, q(3.2), Vec3::zeros()), 0.0);
        assert!(c.finish().violations.is_empty());
    }

    /// The tool may not move farther between two samples than the arc length says.
    #[test]
    fn a_chord_longer_than_the_arc_is_reported() {
        let arm = Arm::default();
        let th = SingularityThresholds::default();
        let q = Vec3::new(0.3, -0.4, 0.1);
        let mut a = sample_at(&arm, 0.0, q, Vec3::zeros());
        let mut b = sample_at(&arm, 0.1, q + Vec3::new(0.0, 0.0, 0.2), Vec3::zeros());
        let chord = (b.cart.p - a.cart.p).norm();
        a.s = 1.0;
        b.s = 1.0 + 0.5 * chord;
        let mut c = plain(&arm, th);
        c.observe(&a, 0.0);
        c.observe(&b, 0.0);
        let v = c.finish().violations;
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].kind, ViolationKind::ChordExceedsArc);
        assert!((v[0].worst_value - chord).abs() < 1e-15);
        // An arc at least as long as the chord is fine.
        b.s = 1.0 + chord;
        let mut c = plain(&arm, th);
        c.observe(&a, 0.0);
        c.observe(&b, 0.0);
        assert!(c.finish().violations.is_empty());
    }

    /// Every number of a report as bits, labelled (NaN-safe, bit-exact comparison).
    fn report_bits(r: &Report) -> Vec<(String, u64)> {
        let mut out = Vec::new();
        let mut f = |name: &str, v: f64| out.push((name.to_owned(), v.to_bits()));
        let place = |f: &mut dyn FnMut(&str, f64), name: &str, p: &Place| {
            f(&format!("{name}.t"), p.t);
            f(&format!("{name}.s"), p.s);
            f(&format!("{name}.u"), p.u);
            for (i, v) in p.p.iter().enumerate() {
                f(&format!("{name}.p[{i}]"), *v);
            }
        };
        f("samples", r.samples as f64);
        f("last_t", r.last_t);
        for i in 0..3 {
            f(&format!("peak_omega[{i}]"), r.peak_omega[i]);
            f(&format!("peak_alpha[{i}]"), r.peak_alpha[i]);
            f(&format!("peak_jerk[{i}]"), r.peak_jerk[i]);
            f(&format!("theta_range[{i}][0]"), r.theta_range[i][0]);
            f(&format!("theta_range[{i}][1]"), r.theta_range[i][1]);
        }
        f("peak_speed", r.peak_speed);
        f("peak_acceleration", r.peak_acceleration);
        f("singularity.radius", r.singularity.radius);
        place(&mut f, "singularity.radius_at", &r.singularity.radius_at);
        f("singularity.elbow", r.singularity.elbow);
        place(&mut f, "singularity.elbow_at", &r.singularity.elbow_at);
        f("max_position_error", r.max_position_error);
        f("max_speed_error", r.max_speed_error);
        for (k, v) in r.violations.iter().enumerate() {
            let name = format!("violations[{k}] {:?} {:?}", v.kind, v.joint);
            f(&format!("{name}.limit"), v.limit);
            place(&mut f, &format!("{name}.first"), &v.first);
            f(&format!("{name}.first_value"), v.first_value);
            place(&mut f, &format!("{name}.worst"), &v.worst);
            f(&format!("{name}.worst_value"), v.worst_value);
            f(&format!("{name}.samples"), v.samples as f64);
        }
        out
    }

    /// Planned trajectories with violations of every per-sample kind: the spline of
    /// examples/07 with tight limits, a base and a tool offset, and thresholds wide
    /// enough that both singularity nearness checks fire; a line passing 4 mm from
    /// the yaw axis.
    fn planned() -> Vec<(Arm, SingularityThresholds, Vec<Sample>)> {
        let spline = "[arm]\nl1 = 0.30\nl2 = 0.25\nbase = [0.01, 0.02, 0.03]\ntool = [0.02, -0.01]\n\
            [arm.limits]\ntheta3 = [-0.5, 0.5]\nomega = [0.5, 0.4, 0.6]\nalpha = [2.0, 3.0, 1.0]\njerk = [20.0, 30.0, 10.0]\n\
            [path]\ntype = \"spline\"\npoints = [[0.30, 0.10, 0.05], [0.20, 0.30, 0.15], [0.00, 0.40, 0.10], [-0.20, 0.30, 0.20], [-0.30, 0.10, 0.10]]\n\
            knots = \"chord\"\nend = \"natural\"\n\
            [profile]\ntype = \"s-curve\"\nv_max = 0.30\na_max = 1.5\nj_max = 20.0\n\
            [output]\nrate = 3000\n\
            [checks]\nsingularity_radius = 0.3\nsingularity_elbow = 0.9\n";
        let line = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"line\"\nfrom = [0.004, -0.2, 0.2]\nto = [0.004, 0.2, 0.2]\n\
            [profile]\ntype = \"trapezoidal\"\nv_max = 0.1\na_max = 0.5\n[output]\nrate = 2000\n";
        [spline, line]
            .iter()
            .map(|text| {
                let (traj, options) = crate::io::Job::from_toml(text)
                    .unwrap()
                    .into_trajectory()
                    .unwrap();
                let samples: Vec<Sample> = traj
                    .samples(options.rate)
                    .unwrap()
                    .collect::<Result<_, _>>()
                    .unwrap();
                (traj.arm().clone(), options.thresholds, samples)
            })
            .collect()
    }

    /// `observe_chunk` over chunks of 1 to 5, 7, 8, 9 and 4096 samples (so groups of four
    /// with every remainder, and chunk boundaries inside and between groups) gives the
    /// report of `observe` sample by sample, bit for bit, with the violations in the
    /// same order. The figures themselves are checked against the library's FK and
    /// singularity measures (glibc sin/cos) over the same samples.
    #[test]
    fn observe_chunk_equals_observe_sample_by_sample() {
        let mut kinds = std::collections::HashSet::new();
        for (arm, th, samples) in planned() {
            assert!(samples.len() > 4096 + 5, "{}", samples.len());
            let mut one = plain(&arm, th);
            for s in &samples {
                one.observe(s, s.sd);
            }
            let want = report_bits(one.report());
            for len in [1, 2, 3, 4, 5, 7, 8, 9, 4096] {
                let mut c = plain(&arm, th);
                for chunk in samples.chunks(len) {
                    c.observe_chunk(chunk);
                }
                let got = report_bits(c.report());
                assert_eq!(got.len(), want.len(), "chunks of {len}");
                for (g, w) in got.iter().zip(&want) {
                    assert_eq!(g, w, "chunks of {len}");
                }
                assert_eq!(c.report(), one.report(), "chunks of {len}");
            }
            // Against the library: the nearest approaches and the round-trip error.
            let r = one.report();
            let scale = arm.l1 + arm.l2;
            let radius = samples
                .iter()
                .map(|s| arm.singularity(&s.joints.q).radius)
                .fold(f64::INFINITY, f64::min);
            let elbow = samples
                .iter()
                .map(|s| arm.singularity(&s.joints.q).elbow)
                .fold(f64::INFINITY, f64::min);
            let err = samples
                .iter()
                .map(|s| (arm.forward(&s.joints.q) - s.cart.p).norm())
                .fold(0.0, f64::max);
            assert!((r.singularity.radius - radius).abs() <= 1e-15 * scale);
            assert!((r.singularity.elbow - elbow).abs() <= 1e-15);
            assert!((r.max_position_error - err).abs() <= 1e-15 * scale);
            assert!(r.max_position_error < 1e-12, "{}", r.max_position_error);
            kinds.extend(r.violations.iter().map(|v| v.kind));
        }
        for kind in STATE_KINDS {
            assert!(kinds.contains(&kind), "no {kind:?} among {kinds:?}");
        }
    }

    /// A deterministic stream of pseudo-random indices (64-bit LCG, high bits).
    struct Pick(u64);

    impl Pick {
        fn next(&mut self) -> usize {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 33) as usize
        }
        fn of(&mut self, set: &[f64]) -> f64 {
            set[self.next() % set.len()]
        }
    }

    /// Samples made to tell a lane implementation from the one-at-a-time pass: every
    /// value drawn from a few, so that equal peaks, equal excesses and equal minima
    /// fall in different lanes of a group; ±0 among the angles and rates (with
    /// `angles` all ≥ 0 or all ≤ 0 the range ends on a zero of either sign); values
    /// exactly at a limit (not broken) and ± the same amount beyond it (equal
    /// excess, different worst value); repeats of an earlier sample with a later
    /// time (ties in every figure, and a chord with no arc); a NaN or a huge angle
    /// now and then. Rates are for [`limited_arm`].
    fn tricky_samples(arm: &Arm, n: usize, seed: u64, angles: &[f64]) -> Vec<Sample> {
        const NAN: f64 = f64::NAN;
        let rates = [
            0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 1.5, -1.5, 2.0, -2.0, 4.0, -4.0, 27.0, -27.0, 30.0,
            -30.0,
        ];
        let tool = [0.0, -0.0, 0.1, -0.1, 0.2, 0.2];
        let mut pick = Pick(seed);
        let mut out: Vec<Sample> = Vec::with_capacity(n);
        let mut s = 0.0;
        for k in 0..n {
            let t = k as f64 * 1e-3;
            if k >= 2 && pick.next().is_multiple_of(3) {
                let mut again = out[k - 1 - pick.next() % 2];
                again.t = t;
                out.push(again);
                continue;
            }
            let rare = |pick: &mut Pick, v: f64, odd: f64| {
                if pick.next().is_multiple_of(61) {
                    odd
                } else {
                    v
                }
            };
            let mut q = Vec3::zeros();
            for j in 0..3 {
                let a = pick.of(angles);
                let odd = if pick.next().is_multiple_of(2) {
                    NAN
                } else {
                    1e7
                };
                q[j] = rare(&mut pick, a, odd);
            }
            let mut sample = Sample {
                t,
                s,
                sd: pick.of(&tool),
                u: t,
                ..Sample::default()
            };
            for j in 0..3 {
                let w = pick.of(&rates);
                sample.joints.qd[j] = rare(&mut pick, w, NAN);
                sample.joints.qdd[j] = pick.of(&rates);
                sample.joints.qddd[j] = pick.of(&rates);
                let v = pick.of(&tool);
                sample.cart.v[j] = rare(&mut pick, v, NAN);
                sample.cart.a[j] = pick.of(&tool);
            }
            sample.joints.q = q;
            let miss = Vec3::new(pick.of(&[0.0, 0.0, 1e-9, -1e-9, 1e-3]), 0.0, 0.0);
            sample.cart.p = arm.forward(&q) + miss;
            s += pick.of(&[0.0, 0.0, 1e-3, 0.5, 2.0]);
            out.push(sample);
        }
        out
    }

    /// Asserts that `observe_chunk` over `samples` cut into chunks of every length
    /// of `lens` (and into chunks of cycling uneven lengths) gives the report of
    /// `observe` sample by sample, bit for bit; returns that report.
    fn assert_chunked_is_one_at_a_time(
        arm: &Arm,
        th: SingularityThresholds,
        samples: &[Sample],
        lens: &[usize],
        what: &str,
    ) -> Report {
        assert_chunked_is_one_at_a_time_steps(arm, th, samples, lens, what, true)
    }

    /// [`assert_chunked_is_one_at_a_time`] with the tests for undeclared steps on
    /// or off ([`Checker::with_step_tests`]).
    fn assert_chunked_is_one_at_a_time_steps(
        arm: &Arm,
        th: SingularityThresholds,
        samples: &[Sample],
        lens: &[usize],
        what: &str,
        steps: bool,
    ) -> Report {
        let mut one = plain(arm, th).with_step_tests(steps);
        for s in samples {
            one.observe(s, s.sd);
        }
        let want = report_bits(one.report());
        let mut cuts: Vec<Vec<usize>> = lens.iter().map(|&len| vec![len]).collect();
        cuts.push(vec![1, 4, 3, 7, 2, 8, 5, 4, 6, 9, 11]);
        for cut in &cuts {
            let mut c = plain(arm, th).with_step_tests(steps);
            let (mut at, mut k) = (0, 0);
            while at < samples.len() {
                let end = (at + cut[k % cut.len()]).min(samples.len());
                c.observe_chunk(&samples[at..end]);
                (at, k) = (end, k + 1);
            }
            let got = report_bits(c.report());
            assert_eq!(got.len(), want.len(), "{what}, chunks of {cut:?}");
            for (g, w) in got.iter().zip(&want) {
                assert_eq!(g, w, "{what}, chunks of {cut:?}");
            }
        }
        one.finish()
    }

    /// The kinds of violation of one state on its own (limits and singularities).
    const STATE_KINDS: [ViolationKind; 6] = [
        ViolationKind::Position,
        ViolationKind::Velocity,
        ViolationKind::Acceleration,
        ViolationKind::Jerk,
        ViolationKind::NearYawAxis,
        ViolationKind::NearStretchedOrFolded,
    ];

    /// The arm (limits set, base offset) and singularity thresholds of the
    /// tricky-sample tests.
    fn tricky_arm() -> (Arm, SingularityThresholds) {
        let mut arm = limited_arm();
        arm.base = Vec3::new(0.01, -0.02, 0.03);
        let th = SingularityThresholds {
            radius: 0.3,
            elbow: 0.5,
        };
        (arm, th)
    }

    /// Angle sets for [`tricky_samples`], cycled by seed: mixed, rising, falling.
    const TRICKY_ANGLES: [&[f64]; 3] = [
        &[0.0, -0.0, 0.3, -0.4, 0.3, 1.0, 1.2, -1.5, 3.0, -3.0, 0.5],
        &[0.0, -0.0, 0.25, 0.25, 0.7],
        &[0.0, -0.0, -0.25, -0.6],
    ];

    /// The lanes of `observe_chunk` against the one-at-a-time pass on samples made to
    /// differ (see [`tricky_samples`]): ties of peaks, minima and worst values
    /// across lanes keep the earliest; ±0 at the ends of the angle ranges keep the
    /// first zero's sign; violations are recorded in the order first broken, with
    /// the same first and worst places, whatever lane of a group they fall in. The
    /// samples are checked to contain what the test is about.
    #[test]
    fn lanes_keep_ties_signs_and_record_order_of_one_at_a_time() {
        let (arm, th) = tricky_arm();
        let lens = [1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 64, 4096];
        let mut kinds = std::collections::HashSet::new();
        let (mut first_lanes, mut worst_lanes) = ([0; 4], [0; 4]);
        let mut zero_signs = std::collections::HashSet::new();
        let (mut worst_ties, mut min_ties) = (0, 0);
        for seed in 0..24u64 {
            let angles = TRICKY_ANGLES[seed as usize % 3];
            let samples = tricky_samples(&arm, 600, seed, angles);
            let what = format!("seed {seed}");
            let r = assert_chunked_is_one_at_a_time(&arm, th, &samples, &lens, &what);
            for v in &r.violations {
                kinds.insert(v.kind);
                // Lane of the sample within its group, for chunks of 4 after the first
                // sample (taken alone).
                let lane = |t: f64| ((t * 1e3).round() as usize + 3) % 4;
                first_lanes[lane(v.first.t)] += 1;
                worst_lanes[lane(v.worst.t)] += 1;
            }
            // The worst θ̇1 (beyond its limit) reached with both signs: a tie of
            // excess whose worst value tells which sample was kept.
            let signs: std::collections::HashSet<bool> = samples
                .iter()
                .filter(|s| s.joints.qd.x.abs() == r.peak_omega[0])
                .map(|s| s.joints.qd.x.is_sign_negative())
                .collect();
            worst_ties += usize::from(signs.len() == 2);
            // The nearest approach reached by several samples (a tie of minima).
            let nearest = samples
                .iter()
                .filter(|s| kin_one(&arm, s).radius == r.singularity.radius)
                .count();
            min_ties += usize::from(nearest >= 2);
            for range in r.theta_range {
                for end in range {
                    if end == 0.0 {
                        zero_signs.insert(end.is_sign_negative());
                    }
                }
            }
        }
        for kind in STATE_KINDS
            .into_iter()
            .chain([ViolationKind::Jump, ViolationKind::ChordExceedsArc])
        {
            assert!(kinds.contains(&kind), "no {kind:?} among {kinds:?}");
        }
        assert!(first_lanes.iter().all(|&n| n > 0), "{first_lanes:?}");
        assert!(worst_lanes.iter().all(|&n| n > 0), "{worst_lanes:?}");
        assert_eq!(zero_signs.len(), 2, "both +0 and -0 should end some range");
        assert!(worst_ties > 0 && min_ties > 0, "{worst_ties} {min_ties}");
    }

    /// Each kind of violation alone, in each lane of a group (and in the first
    /// sample, taken alone): a quiet motion within every limit with one sample
    /// changed to break one limit. The lane tests must send that group to the
    /// records by themselves (no other violation nearby to do it), and the report
    /// is the one-at-a-time report, bit for bit, naming that sample first.
    #[test]
    fn a_lone_violation_is_recorded_in_every_lane() {
        let arm = limited_arm();
        let th = SingularityThresholds::default();
        let quiet = |k: usize| {
            let q = Vec3::new(0.3, -0.4, 0.2 + 1e-3 * k as f64);
            let mut s = sample_at(&arm, k as f64, q, Vec3::zeros());
            s.s = k as f64;
            s
        };
        // θ2 with the tool on the yaw axis for θ1 = 1.2: L1 cos θ1 + L2 cos θ2 = 0.
        let on_axis = (-arm.l1 * 1.2f64.cos() / arm.l2).acos();
        type Change = fn(&mut Sample, f64);
        let changes: [(ViolationKind, Change); 13] = [
            (ViolationKind::Position, |s, _| s.joints.q.z = -1.2),
            (ViolationKind::Position, |s, _| s.joints.q.z = 1.3),
            (ViolationKind::Velocity, |s, _| s.joints.qd.x = -1.5),
            (ViolationKind::Acceleration, |s, _| s.joints.qdd.x = 5.0),
            (ViolationKind::Jerk, |s, _| s.joints.qddd.y = 30.0),
            (ViolationKind::NearYawAxis, |s, on_axis| {
                s.joints.q.x = 1.2;
                s.joints.q.y = on_axis;
            }),
            (ViolationKind::NearStretchedOrFolded, |s, _| {
                s.joints.q.y = 0.3 + 1e-3
            }),
            (ViolationKind::Jump, |s, _| s.joints.q.x += 3.5),
            (ViolationKind::ChordExceedsArc, |s, _| s.s -= 1.0),
            // On the moving motion below: the arcs to and from it are longer than
            // the chords by 0.5 m.
            (ViolationKind::ArcLengthError, |s, _| s.s -= 0.5),
            (ViolationKind::Velocity, |s, _| s.joints.qd.z = f64::NAN),
            // Within every limit (θ2 has no velocity or acceleration limit, its jerk
            // limit is 27 rad/s³), but with no rate beneath to explain them.
            (ViolationKind::VelocityStepBetweenSamples, |s, _| {
                s.joints.qd.y = 0.5
            }),
            (ViolationKind::AccelerationStepBetweenSamples, |s, _| {
                s.joints.qdd.y = 20.0
            }),
        ];
        for (kind, change) in changes {
            // The tests of dense samples only for their own kinds (a changed rate is
            // a step).
            let steps = matches!(
                kind,
                ViolationKind::VelocityStepBetweenSamples
                    | ViolationKind::AccelerationStepBetweenSamples
                    | ViolationKind::Jump
            );
            for k in 0..10 {
                let mut samples: Vec<Sample> = (0..24).map(quiet).collect();
                if kind == ViolationKind::ArcLengthError {
                    // Moving: the tool's velocity along the motion (a central
                    // difference per second), its speed the path's, s the sum of
                    // the chords.
                    let p: Vec<Vec3> = samples.iter().map(|s| s.cart.p).collect();
                    let mut s = 0.0;
                    for (i, x) in samples.iter_mut().enumerate() {
                        let (lo, hi) = (i.saturating_sub(1), (i + 1).min(p.len() - 1));
                        x.cart.v = (p[hi] - p[lo]) / (hi - lo) as f64;
                        x.sd = x.cart.v.norm();
                        if i > 0 {
                            s += (p[i] - p[i - 1]).norm();
                        }
                        x.s = s;
                    }
                    assert!(
                        one_at_a_time_steps(&arm, th, &samples, steps)
                            .violations
                            .is_empty()
                    );
                }
                change(&mut samples[k], on_axis);
                let p = samples[k].joints.q;
                samples[k].cart.p = arm.forward(&p);
                let what = format!("{kind:?} at sample {k}");
                let r = assert_chunked_is_one_at_a_time_steps(
                    &arm,
                    th,
                    &samples,
                    &[1, 3, 4, 5, 24],
                    &what,
                    steps,
                );
                if samples[k].joints.qd.z.is_nan() {
                    assert!(r.violations.is_empty(), "{what}: {:?}", r.violations);
                    continue;
                }
                // The steps are between samples: the first sample has none before
                // it (a jump there shows as the jump back; a short arc is no chord).
                let step = steps || kind == ViolationKind::Jump;
                let want = match (kind, k) {
                    (_, 0) if step => Some((kind, 1.0, 1)),
                    _ if step => Some((kind, k as f64, 2)),
                    (ViolationKind::ChordExceedsArc, 0) => None,
                    (ViolationKind::ArcLengthError, 0) => Some((kind, 1.0, 1)),
                    (ViolationKind::ArcLengthError, _) => Some((kind, k as f64, 2)),
                    _ => Some((kind, k as f64, 1)),
                };
                let got = r.violations.first().map(|v| (v.kind, v.first.t, v.samples));
                assert_eq!(got, want, "{what}");
                assert!(r.violations.len() <= 1, "{what}: {:?}", r.violations);
            }
        }
    }

    /// The records of one group, by hand: in sample order, and within a sample in
    /// the order of the one-at-a-time checks (per joint: position, then velocity,
    /// acceleration, jerk; then the singularities; then the steps). Lane 1 breaks
    /// θ3's range, lane 2 θ̇1's limit and θ3's range again (worse), lane 3 θ̇1's
    /// limit by as much with the other sign, and jumps θ1 by more than π.
    #[test]
    fn records_within_a_group_keep_the_sample_order() {
        let arm = limited_arm();
        let th = SingularityThresholds::default();
        let q = Vec3::new(0.3, -0.4, 0.2);
        let mut samples: Vec<Sample> = (0..9)
            .map(|k| sample_at(&arm, k as f64, q, Vec3::zeros()))
            .collect();
        for (k, s) in samples.iter_mut().enumerate() {
            s.s = k as f64;
        }
        let at = |k: usize, q: Vec3, w: f64| {
            let mut s = sample_at(&arm, k as f64, q, Vec3::new(w, 0.0, 0.0));
            s.s = k as f64;
            s
        };
        // Samples 1..5 are one group after the first sample, taken alone.
        samples[2] = at(2, Vec3::new(0.3, -0.4, 1.2), 0.0);
        samples[3] = at(3, Vec3::new(0.3, -0.4, 1.5), 1.5);
        samples[4] = at(4, Vec3::new(0.3 + 3.5, -0.4, 0.2), -1.5);
        samples[5] = at(5, Vec3::new(0.3 + 3.5, -0.4, 0.2), 0.0);
        // θ̇1 steps (with no acceleration) from sample 2 to 3, 3 to 4 (the worst,
        // by 3) and 4 to 5: recorded after sample 3's own velocity.
        let want = [
            (ViolationKind::Position, Some(3), 2.0, 3.0, 1.5),
            (ViolationKind::Velocity, Some(1), 3.0, 3.0, 1.5),
            (
                ViolationKind::VelocityStepBetweenSamples,
                Some(1),
                3.0,
                4.0,
                3.0,
            ),
            (ViolationKind::Jump, Some(1), 4.0, 4.0, 3.5),
        ];
        for len in [1, 4, 9] {
            let mut c = plain(&arm, th);
            for chunk in samples.chunks(len) {
                c.observe_chunk(chunk);
            }
            let v = &c.report().violations;
            let got: Vec<_> = v
                .iter()
                .map(|v| (v.kind, v.joint, v.first.t, v.worst.t, v.worst_value))
                .collect();
            assert_eq!(got.len(), want.len(), "chunks of {len}: {got:?}");
            for (g, w) in got.iter().zip(&want) {
                assert_eq!(
                    (g.0, g.1, g.2, g.3),
                    (w.0, w.1, w.2, w.3),
                    "chunks of {len}"
                );
                assert!((g.4 - w.4).abs() < 1e-12, "chunks of {len}: {g:?}");
            }
            assert_eq!(v[1].samples, 2);
            assert_eq!(v[1].worst_value, 1.5, "the earlier of two equal excesses");
        }
    }

    /// `raise4` and `lower4` are `raise` and `lower` in every lane, on the values
    /// where a max or min instruction could differ: NaN on either side, ties of ±0
    /// and ±∞.
    #[test]
    fn lane_raise_and_lower_are_the_scalar_rules() {
        let vals = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
        ];
        for i in 0..vals.len() {
            let lanes: [f64; 4] = std::array::from_fn(|l| vals[(i + l) % vals.len()]);
            for &v in &vals {
                let vs: [f64; 4] = std::array::from_fn(|l| {
                    if l % 2 == 0 {
                        v
                    } else {
                        vals[(i + 3 * l) % vals.len()]
                    }
                });
                let up = raise4(F4::new(lanes), F4::new(vs)).to_array();
                let down = lower4(F4::new(lanes), F4::new(vs)).to_array();
                // The other targets' form gives the same bits (tested here too).
                let blend_up = extreme4::<true, false>(F4::new(lanes), F4::new(vs)).to_array();
                let blend_down = extreme4::<false, false>(F4::new(lanes), F4::new(vs)).to_array();
                assert_eq!(up.map(f64::to_bits), blend_up.map(f64::to_bits));
                assert_eq!(down.map(f64::to_bits), blend_down.map(f64::to_bits));
                for l in 0..4 {
                    let (mut hi, mut lo) = (lanes[l], lanes[l]);
                    raise(&mut hi, vs[l]);
                    lower(&mut lo, vs[l]);
                    assert_eq!(
                        up[l].to_bits(),
                        hi.to_bits(),
                        "raise {} by {}",
                        lanes[l],
                        vs[l]
                    );
                    assert_eq!(
                        down[l].to_bits(),
                        lo.to_bits(),
                        "lower {} by {}",
                        lanes[l],
                        vs[l]
                    );
                }
            }
        }
    }

    /// A sample's figures do not depend on its neighbours in a group: the same
    /// sample alone (the one-lane arithmetic of `observe`), padded alone in a group
    /// of four, or after 0 to 3 other samples in a group, gives the same FK error and
    /// singularity measures, bit for bit. Samples at angles next to multiples of
    /// π/2 (many turns unwrapped) keep the checker's FK error at rounding level, which
    /// a wrong quadrant or sign in the lane FK would break by a link length.
    #[test]
    fn figures_are_independent_of_grouping_and_right_at_every_quadrant() {
        let arm = Arm {
            base: Vec3::new(0.1, -0.2, 0.3),
            ..Arm::default()
        };
        let th = SingularityThresholds::default();
        let mut all = Vec::new();
        for turns in [0.0, 2.0, -7.0, 15_000.0] {
            for k in -4..=4 {
                let a = f64::from(k) * std::f64::consts::FRAC_PI_2 + turns * std::f64::consts::TAU;
                for d in [-1e-6, 0.0, 3e-7] {
                    let q = Vec3::new(a + d + 0.1, -a - 0.3, a + d);
                    all.push(sample_at(&arm, 0.0, q, Vec3::zeros()));
                }
            }
        }
        for s in &all {
            let mut alone = plain(&arm, th);
            alone.observe(s, 0.0);
            let alone = alone.finish();
            assert!(alone.max_position_error < 1e-15, "{:?}", s.joints.q);
            for before in 0..4 {
                let mut group: Vec<Sample> = all[..before].to_vec();
                group.push(*s);
                let last = group.len() - 1;
                // Same FK error and measures as alone, whatever precedes it.
                let kin = kin_of(&arm, &group)[last];
                let padded = kin_of(&arm, std::slice::from_ref(s))[0];
                let solo = kin_one(&arm, s);
                let bits = |k: Kin| [k.err, k.radius, k.elbow].map(f64::to_bits);
                assert_eq!(bits(kin), bits(solo));
                assert_eq!(bits(padded), bits(solo));
                // The whole-vector kernel of `observe_group`, with `s` in each lane.
                let mut four = [all[0], all[1], all[2], all[3]];
                four[before] = *s;
                let at = |f: fn(&Sample) -> f64| lanes_of(&four, f);
                let q = [
                    at(|s| s.joints.q.x),
                    at(|s| s.joints.q.y),
                    at(|s| s.joints.q.z),
                ];
                let p = [at(|s| s.cart.p.x), at(|s| s.cart.p.y), at(|s| s.cart.p.z)];
                let k = kin_lanes(&arm, &q, &p);
                let lane = |v: F4| v.to_array()[before];
                let lanes = Kin {
                    err: lane(k.err),
                    radius: lane(k.radius),
                    elbow: lane(k.elbow),
                };
                assert_eq!(bits(lanes), bits(solo));
            }
        }
    }

    /// `norm4` is `Vec3::norm` in every lane, to the bit (the speed, the
    /// acceleration and the chord of `observe_group` depend on it).
    /// κ = |v × a| / |v|³ against closed forms: a circle of radius R run at any
    /// speed with any tangential acceleration (κ = 1/R), and a helix of radius r and
    /// pitch 2πc (κ = r / (r² + c²)); in lanes, the bits of each lane's scalar value;
    /// NaN at rest.
    #[test]
    fn curvature_is_the_closed_form() {
        for (r, w, tangential) in [(0.08, 2.0, 0.0), (0.3, 0.5, 1.5), (1e-3, 40.0, -3.0)] {
            // At angle 0 on x² + y² = r²: v = r w ŷ, a = −r w² x̂ + tangential ŷ.
            let v = [0.0, r * w, 0.0];
            let a = [-r * w * w, tangential, 0.0];
            let k = curvature(v, a);
            assert!((k * r - 1.0).abs() < 1e-14, "{k} against {}", 1.0 / r);
        }
        let (r, c, w) = (0.05, 0.01, 3.0);
        // p = (r cos wt, r sin wt, c w t) at t = 0.
        let v = [0.0, r * w, c * w];
        let a = [-r * w * w, 0.0, 0.0];
        let want = r / (r * r + c * c);
        assert!((curvature(v, a) / want - 1.0).abs() < 1e-14);
        let lanes = curvature(
            [
                F4::new([0.0, 0.0, 1.0, 0.0]),
                F4::new([0.3, 0.15, 0.0, 0.0]),
                F4::splat(0.0),
            ],
            [
                F4::new([-0.9, -0.3, 0.0, 1.0]),
                F4::new([0.0, 2.0, 5.0, 0.0]),
                F4::splat(0.0),
            ],
        )
        .to_array();
        let one = [
            curvature([0.0, 0.3, 0.0], [-0.9, 0.0, 0.0]),
            curvature([0.0, 0.15, 0.0], [-0.3, 2.0, 0.0]),
            curvature([1.0, 0.0, 0.0], [0.0, 5.0, 0.0]),
        ];
        for l in 0..3 {
            assert_eq!(lanes[l].to_bits(), one[l].to_bits());
        }
        assert!(lanes[3].is_nan() && curvature([0.0; 3], [1.0, 0.0, 0.0]).is_nan());
    }

    #[test]
    fn lane_norm_is_vec3_norm() {
        let mut pick = Pick(7);
        let parts = [
            0.1,
            -0.2,
            0.3,
            1e-3,
            7.0,
            -0.0,
            1.0 / 3.0,
            2.0f64.sqrt(),
            1e150,
            1e-160,
        ];
        for _ in 0..2000 {
            let v: [[f64; 4]; 3] = std::array::from_fn(|_| {
                std::array::from_fn(|_| pick.of(&parts) * pick.of(&[1.0, 1.1, 0.7, -3.3]))
            });
            let n = norm4(v.map(F4::new)).to_array();
            for l in 0..4 {
                let want = Vec3::new(v[0][l], v[1][l], v[2][l]).norm();
                assert_eq!(n[l].to_bits(), want.to_bits(), "{v:?} lane {l}");
            }
        }
    }

    /// Slowing by λ scales velocity by λ, acceleration by λ², jerk by λ³: the factor
    /// is the smallest of limit/peak, sqrt(limit/peak), cbrt(limit/peak).
    #[test]
    fn fit_factor_uses_the_power_of_each_derivative() {
        let arm = limited_arm();
        let mut r = plain(&arm, SingularityThresholds::default()).finish();
        assert_eq!(r.fit_factor(&arm.limits), 1.0);
        r.peak_omega = [2.0, 100.0, 1.0];
        assert_eq!(r.fit_factor(&arm.limits), 0.5);
        r.peak_alpha = [16.0, 0.0, 0.0];
        assert_eq!(r.fit_factor(&arm.limits), 0.5);
        r.peak_alpha = [25.0, 0.0, 0.0];
        assert!((r.fit_factor(&arm.limits) - 0.4).abs() < 1e-15);
        r.peak_jerk = [0.0, 27.0 * 1000.0, 0.0];
        assert!((r.fit_factor(&arm.limits) - 0.1).abs() < 1e-15);
    }

    fn one_at_a_time(arm: &Arm, th: SingularityThresholds, samples: &[Sample]) -> Report {
        one_at_a_time_steps(arm, th, samples, true)
    }

    fn one_at_a_time_steps(
        arm: &Arm,
        th: SingularityThresholds,
        samples: &[Sample],
        steps: bool,
    ) -> Report {
        let mut one = plain(arm, th).with_step_tests(steps);
        for s in samples {
            one.observe(s, s.sd);
        }
        one.finish()
    }

    fn first_diff(got: &Report, want: &Report) -> Option<String> {
        let (g, w) = (report_bits(got), report_bits(want));
        if g.len() != w.len() {
            return Some(format!(
                "len {} vs {}: {:?}\n vs {:?}",
                g.len(),
                w.len(),
                got.violations
                    .iter()
                    .map(|v| (v.kind, v.joint))
                    .collect::<Vec<_>>(),
                want.violations
                    .iter()
                    .map(|v| (v.kind, v.joint))
                    .collect::<Vec<_>>()
            ));
        }
        for (a, b) in g.iter().zip(&w) {
            if a != b {
                return Some(format!("{a:?} vs {b:?}"));
            }
        }
        None
    }

    /// As run.rs does: a fresh checker per chunk (`observe_chunk`, and `observe`
    /// sample by sample), merged in order, against one checker sample by sample over
    /// the whole motion: the same report, record order included (a sample's limits
    /// before its steps also at a chunk boundary). From the fifth session's review.
    #[test]
    fn per_chunk_checkers_merged_in_order_are_one_at_a_time() {
        let (arm, th) = tricky_arm();
        let mut new_fail = 0;
        let mut old_fail = 0;
        let mut msgs = Vec::new();
        for seed in 0..48u64 {
            let angles = TRICKY_ANGLES[seed as usize % 3];
            let samples = tricky_samples(&arm, 400, seed, angles);
            let want = one_at_a_time(&arm, th, &samples);
            for len in [1usize, 2, 3, 4, 5, 6, 7, 8, 9, 13, 17, 64] {
                // new path
                let mut c = plain(&arm, th);
                let mut o = plain(&arm, th);
                for chunk in samples.chunks(len) {
                    let mut k = plain(&arm, th);
                    k.observe_chunk(chunk);
                    c.merge(k);
                    let mut k = plain(&arm, th);
                    for s in chunk {
                        k.observe(s, s.sd);
                    }
                    o.merge(k);
                }
                let (cr, or) = (c.finish(), o.finish());
                if let Some(d) = first_diff(&cr, &or) {
                    new_fail += 1;
                    msgs.push(format!("NEW vs OLD-merge seed {seed} len {len}: {d}"));
                }
                if let Some(d) = first_diff(&or, &want) {
                    old_fail += 1;
                    if msgs.len() < 12 {
                        msgs.push(format!("OLD-merge vs one seed {seed} len {len}: {d}"));
                    }
                }
            }
        }
        assert_eq!((new_fail, old_fail), (0, 0), "{msgs:#?}");
    }

    /// Each of the 12 rate limits, each end of each position range and a 2π wrap
    /// of each joint, alone at each of samples 1–9 of a quiet motion: the lanes
    /// record it as sample by sample does (a swapped limit in the lane constants is
    /// caught here; neighbouring violations would hide it). From the fifth
    /// session's review.
    #[test]
    fn every_limit_alone_is_recorded_in_every_lane() {
        let mut arm = Arm::default();
        arm.limits.velocity = [Some(1.0), Some(1.0), Some(1.0)];
        arm.limits.acceleration = [Some(4.0), Some(4.0), Some(4.0)];
        arm.limits.jerk = [Some(27.0), Some(27.0), Some(27.0)];
        arm.limits.position = [
            Some([-10.0, 10.0]),
            Some([-10.0, 10.0]),
            Some([-10.0, 10.0]),
        ];
        let th = SingularityThresholds::default();
        let quiet = |k: usize| {
            let q = Vec3::new(0.3, -0.4, 0.2 + 1e-3 * k as f64);
            let mut s = sample_at(&arm, k as f64, q, Vec3::zeros());
            s.s = k as f64;
            s
        };
        let mut missing = Vec::new();
        for what in 0..(3 * 11) {
            let (j, kind) = (what % 3, what / 3);
            // The tests of dense samples only for their own kinds (the jump 5 and the
            // steps 9, 10): every other change is a step with no rate beneath to
            // explain it.
            let steps = kind == 5 || kind >= 9;
            for k in 1..10 {
                let mut samples: Vec<Sample> = (0..24).map(quiet).collect();
                if kind == 6 || kind == 7 {
                    // 0.1 s after the sample before it: a rate within its own limit
                    // that changes faster than the next derivative's limit allows.
                    for x in &mut samples[k..] {
                        x.t -= 0.9;
                    }
                }
                let s = &mut samples[k];
                match kind {
                    0 => s.joints.qd[j] = -1.5,
                    1 => s.joints.qdd[j] = 5.0,
                    2 => s.joints.qddd[j] = -30.0,
                    3 => s.joints.q[j] = 12.5,
                    4 => s.joints.q[j] = -12.5,
                    5 => {
                        for x in &mut samples[k..] {
                            x.joints.q[j] += 3.5;
                        }
                    }
                    6 => s.joints.qd[j] = 0.9,
                    7 => s.joints.qdd[j] = -3.0,
                    // A path speed with the tool at rest.
                    8 => s.sd = [1e-9, -0.5, 2.0][j],
                    // Within the limits of the rate and of its derivative (1 s apart),
                    // but with no derivative at the samples to explain the change.
                    9 => s.joints.qd[j] = 0.5,
                    _ => s.joints.qdd[j] = 2.0,
                }
                for x in samples.iter_mut() {
                    let q = x.joints.q;
                    x.cart.p = arm.forward(&q);
                }
                let want = one_at_a_time_steps(&arm, th, &samples, steps);
                assert!(!want.violations.is_empty(), "{what} {k}");
                if kind >= 6 {
                    let (alone, joint) = [
                        (ViolationKind::AccelerationBetweenSamples, Some(j as u8 + 1)),
                        (ViolationKind::JerkBetweenSamples, Some(j as u8 + 1)),
                        (ViolationKind::SpeedError, None),
                        (ViolationKind::VelocityStepBetweenSamples, Some(j as u8 + 1)),
                        (
                            ViolationKind::AccelerationStepBetweenSamples,
                            Some(j as u8 + 1),
                        ),
                    ][kind - 6];
                    let v = &want.violations;
                    assert_eq!(v.len(), 1, "{what} {k} {v:?}");
                    assert_eq!((v[0].kind, v[0].joint), (alone, joint));
                    assert_eq!(v[0].first.t, samples[k].t);
                }
                let mut c = plain(&arm, th).with_step_tests(steps);
                c.observe_chunk(&samples);
                if first_diff(c.report(), &want).is_some() {
                    missing.push((j, kind, k));
                }
            }
        }
        assert!(missing.is_empty(), "{missing:?}");
    }
}
