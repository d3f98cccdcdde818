//! Checks at every sample: joint limits, nearness to singularities, and the
//! round-trip error |FK(q) − C(u)|.

use crate::kinematics::sincos_lanes::{Pose, pose_lanes, pose_one};
use crate::kinematics::{Arm, JointLimits};
use crate::math::Vec3;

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
        if self.t.is_finite() {
            write!(f, "t = {:.6} s, ", self.t)?;
        }
        write!(
            f,
            "s = {:.6} m, u = {:.6}, p = ({:.6}, {:.6}, {:.6}) m",
            self.s, self.u, self.p[0], self.p[1], self.p[2]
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
    /// backstop that should never fire.
    Jump,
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

    fn unit(self) -> &'static str {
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
    /// The limit: the bound crossed (position) or the largest allowed magnitude.
    pub limit: f64,
    /// The first sample where it broke.
    pub first: Place,
    /// The value there.
    pub first_value: f64,
    /// The sample where it was worst.
    pub worst: Place,
    /// The value there.
    pub worst_value: f64,
    /// Samples that broke it.
    pub samples: u64,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let unit = self.kind.unit();
        match (self.kind, self.joint) {
            (ViolationKind::Position, Some(j)) => write!(
                f,
                "theta{j} = {:.6} {unit} crosses its limit {:.6} {unit}",
                self.worst_value, self.limit
            )?,
            (ViolationKind::NearYawAxis, _) => write!(
                f,
                "tool {:.6} m from the yaw axis, nearer than the threshold {} m",
                self.worst_value, self.limit
            )?,
            (ViolationKind::VelocityJump, Some(j)) => write!(
                f,
                "omega{j} jumps by {:.6} rad/s at an instant (infinite joint acceleration): the path has a corner there; add a blend or stop at the corner",
                self.worst_value
            )?,
            (ViolationKind::AccelerationJump, Some(j)) => write!(
                f,
                "alpha{j} jumps by {:.6} rad/s² at an instant (infinite joint jerk, limit {} rad/s³): a curvature step of the path or an acceleration step of the profile; use a C2 path and a jerk-limited profile (s-curve, modified-trapezoidal)",
                self.worst_value, self.limit
            )?,
            (ViolationKind::ChordExceedsArc, _) => write!(
                f,
                "the tool moves {:.6} m between consecutive samples while the arc length advances {:.3e} m: the path has a feature finer than its arc-length table (a jump or spike in a formula?)",
                self.worst_value, self.limit
            )?,
            (ViolationKind::Jump, Some(j)) => write!(
                f,
                "theta{j} jumps by {:.6} rad between consecutive samples",
                self.worst_value
            )?,
            (ViolationKind::NearStretchedOrFolded, _) => write!(
                f,
                "arm nearly stretched or folded: |sin(theta2 - theta1)| = {:.6} below the threshold {}",
                self.worst_value, self.limit
            )?,
            (kind, j) => {
                let name = match kind {
                    ViolationKind::Velocity => "omega",
                    ViolationKind::Acceleration => "alpha",
                    _ => "jerk",
                };
                write!(
                    f,
                    "|{name}{}| = {:.6} {unit} exceeds its limit {} {unit} (by {:.1}%)",
                    j.unwrap_or(0),
                    self.worst_value.abs(),
                    self.limit,
                    100.0 * (self.worst_value.abs() / self.limit - 1.0)
                )?
            }
        }
        write!(
            f,
            "; worst at {}; first at {} ({} samples)",
            self.worst, self.first, self.samples
        )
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
    /// Every limit broken, in the order first broken.
    pub violations: Vec<Violation>,
}

/// What the checks between consecutive samples need of a sample.
#[derive(Clone, Copy, Debug)]
struct Edge {
    /// Joint angles, rad.
    q: Vec3,
    /// Tool position, m.
    p: Vec3,
    /// Arc length, m.
    s: f64,
}

impl Edge {
    fn of(sample: &Sample) -> Edge {
        Edge {
            q: sample.joints.q,
            p: sample.cart.p,
            s: sample.s,
        }
    }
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
    // Index into report.violations per (kind, joint) slot, or usize::MAX.
    slots: [usize; 24],
    bounds: Bounds,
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
                violations: Vec::new(),
            },
            slots: [usize::MAX; 24],
            first_q: None,
            last_q: None,
        }
    }

    /// Checks the two one-sided states `before` and `after` an instant where the
    /// motion may change abruptly (see `Trajectory::critical_times`): both against
    /// every limit, and for steps in the joint velocities (always reported: infinite
    /// acceleration) and accelerations (reported on joints with a jerk limit:
    /// infinite jerk). A step counts when it exceeds 100 times the smooth change
    /// across the window (its width times the next derivative on both sides), plus
    /// 1e-6 of the values on its two sides, plus 1e-12. Does not count as samples.
    pub fn observe_instant(&mut self, before: &Sample, after: &Sample) {
        // Limits and peaks of both sides; the checks between consecutive samples
        // are for the sample stream, which these two are not part of.
        let kb = kin_one(&self.arm, before);
        let ka = kin_one(&self.arm, after);
        self.observe_state(before, before.sd, &kb);
        self.observe_state(after, after.sd, &ka);
        let (a, b) = (&before.joints, &after.joints);
        // The smooth change over the window is about its width times the next
        // derivative; a step is anything well beyond that and beyond rounding.
        let width = (after.t - before.t).abs();
        for i in 0..3 {
            let joint = Some(i as u8 + 1);
            let dv = (b.qd[i] - a.qd[i]).abs();
            let smooth = 100.0 * width * (a.qdd[i].abs() + b.qdd[i].abs());
            if dv > smooth + 1e-6 * (a.qd[i].abs() + b.qd[i].abs()) + 1e-12 {
                let limit = self.limits.acceleration[i].unwrap_or(f64::INFINITY);
                self.record(
                    17 + i,
                    ViolationKind::VelocityJump,
                    joint,
                    limit,
                    dv,
                    dv,
                    Place::of(after),
                );
            }
            if let Some(jmax) = self.limits.jerk[i] {
                let da = (b.qdd[i] - a.qdd[i]).abs();
                let smooth = 100.0 * width * (a.qddd[i].abs() + b.qddd[i].abs());
                if da > smooth + 1e-6 * (a.qdd[i].abs() + b.qdd[i].abs()) + 1e-12 {
                    self.record(
                        20 + i,
                        ViolationKind::AccelerationJump,
                        joint,
                        jmax,
                        da,
                        da,
                        Place::of(after),
                    );
                }
            }
        }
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
    pub fn observe_chunk(&mut self, samples: &[Sample]) {
        for group in samples.chunks(4) {
            let kin = kin_of(&self.arm, group);
            for (sample, k) in group.iter().zip(&kin) {
                self.observe_one(sample, sample.sd, k);
            }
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
    }

    /// The checks between consecutive samples: no joint angle moves by more than π,
    /// and the tool moves no farther (the chord) than the arc length advances (a
    /// feature of the path finer than its arc-length table, such as a spike in a
    /// formula, would make the tool jump between samples).
    fn check_step(&mut self, before: &Edge, after: &Edge, place: &Place) {
        let pi = std::f64::consts::PI;
        for i in 0..3 {
            let step = (after.q[i] - before.q[i]).abs();
            if step > pi {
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
        let allowed = arc * (1.0 + 1e-6) + 1e-9 * (self.arm.l1 + self.arm.l2);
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
                samples: 1,
            });
            return;
        }
        let v = &mut self.report.violations[idx];
        v.samples += 1;
        if excess > excess_of(v) {
            v.worst = place;
            v.worst_value = value;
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
        if let (Some(last), Some((first, place))) = (self.last_q, later.first_q) {
            self.check_step(&last, &first, &place);
        }
        if self.first_q.is_none() {
            self.first_q = later.first_q;
        }
        self.last_q = later.last_q;
        let o = later.report;
        let r = &mut self.report;
        r.samples += o.samples;
        r.last_t = o.last_t;
        for i in 0..3 {
            raise(&mut r.peak_omega[i], o.peak_omega[i]);
            raise(&mut r.peak_alpha[i], o.peak_alpha[i]);
            raise(&mut r.peak_jerk[i], o.peak_jerk[i]);
            lower(&mut r.theta_range[i][0], o.theta_range[i][0]);
            raise(&mut r.theta_range[i][1], o.theta_range[i][1]);
        }
        raise(&mut r.peak_speed, o.peak_speed);
        raise(&mut r.peak_acceleration, o.peak_acceleration);
        raise(&mut r.max_position_error, o.max_position_error);
        raise(&mut r.max_speed_error, o.max_speed_error);
        if o.singularity.radius < r.singularity.radius {
            r.singularity.radius = o.singularity.radius;
            r.singularity.radius_at = o.singularity.radius_at;
        }
        if o.singularity.elbow < r.singularity.elbow {
            r.singularity.elbow = o.singularity.elbow;
            r.singularity.elbow_at = o.singularity.elbow_at;
        }
        for ov in o.violations {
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

/// How far past its limit a violation's worst value is (larger is worse).
fn excess_of(v: &Violation) -> f64 {
    match v.kind {
        ViolationKind::Position => (v.worst_value - v.limit).abs(),
        ViolationKind::NearYawAxis | ViolationKind::NearStretchedOrFolded => {
            v.limit - v.worst_value
        }
        ViolationKind::VelocityJump | ViolationKind::AccelerationJump => v.worst_value,
        ViolationKind::ChordExceedsArc => v.worst_value - v.limit,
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
    }
}

impl Report {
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
        let mut c = Checker::new(&arm, SingularityThresholds::default());
        let q = Vec3::new(0.3, -0.4, 0.2);
        for (t, w) in [(0.0, 0.5), (1.0, 1.5), (2.0, -3.0), (3.0, 1.2), (4.0, 0.1)] {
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
        assert_eq!((v.first.t, v.first_value), (1.0, 1.5));
        assert_eq!((v.worst.t, v.worst_value), (2.0, -3.0));
        assert_eq!(v.samples, 3);
        let msg = v.to_string();
        assert!(
            msg.contains("omega1") && msg.contains("t = 2.000000 s"),
            "{msg}"
        );
    }

    #[test]
    fn position_limit_keeps_the_bound_crossed() {
        let arm = limited_arm();
        let mut c = Checker::new(&arm, SingularityThresholds::default());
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
        let mut c = Checker::new(&arm, SingularityThresholds::default());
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
        let mut whole = Checker::new(&arm, th);
        for s in &samples {
            whole.observe(s, 0.0);
        }
        for cut in [1, 7, 20, 39] {
            let mut a = Checker::new(&arm, th);
            let mut b = Checker::new(&arm, th);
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
        let mut one = Checker::new(&arm, th);
        one.observe(&sample_at(&arm, 0.0, q(3.1), Vec3::zeros()), 0.0);
        one.observe(&sample_at(&arm, 0.1, q(-3.1), Vec3::zeros()), 0.0);
        let v = one.finish().violations;
        assert_eq!((v[0].kind, v[0].joint), (ViolationKind::Jump, Some(3)));
        assert!((v[0].worst_value - 6.2).abs() < 1e-12 && v[0].worst.t == 0.1);
        let mut a = Checker::new(&arm, th);
        let mut b = Checker::new(&arm, th);
        a.observe(&sample_at(&arm, 0.0, q(3.1), Vec3::zeros()), 0.0);
        b.observe(&sample_at(&arm, 0.1, q(-3.1), Vec3::zeros()), 0.0);
        a.merge(b);
        assert_eq!(a.report().violations.len(), 1);
        assert_eq!(a.report().violations[0].kind, ViolationKind::Jump);
        // A continuous motion past π is no jump.
        let mut c = Checker::new(&arm, th);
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
        let mut c = Checker::new(&arm, th);
        c.observe(&a, 0.0);
        c.observe(&b, 0.0);
        let v = c.finish().violations;
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].kind, ViolationKind::ChordExceedsArc);
        assert!((v[0].worst_value - chord).abs() < 1e-15);
        // An arc at least as long as the chord is fine.
        b.s = 1.0 + chord;
        let mut c = Checker::new(&arm, th);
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

    /// `observe_chunk` over chunks of 1, 3, 4, 5 and 4096 samples (so groups of four
    /// with every remainder, and chunk boundaries inside and between groups) gives the
    /// report of `observe` sample by sample, bit for bit, with the violations in the
    /// same order. The figures themselves are checked against the library's FK and
    /// singularity measures (glibc sin/cos) over the same samples.
    #[test]
    fn observe_chunk_equals_observe_sample_by_sample() {
        let mut kinds = std::collections::HashSet::new();
        for (arm, th, samples) in planned() {
            assert!(samples.len() > 4096 + 5, "{}", samples.len());
            let mut one = Checker::new(&arm, th);
            for s in &samples {
                one.observe(s, s.sd);
            }
            let want = report_bits(one.report());
            for len in [1, 3, 4, 5, 4096] {
                let mut c = Checker::new(&arm, th);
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
        for kind in [
            ViolationKind::Position,
            ViolationKind::Velocity,
            ViolationKind::Acceleration,
            ViolationKind::Jerk,
            ViolationKind::NearYawAxis,
            ViolationKind::NearStretchedOrFolded,
        ] {
            assert!(kinds.contains(&kind), "no {kind:?} among {kinds:?}");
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
            let mut alone = Checker::new(&arm, th);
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
            }
        }
    }

    /// Slowing by λ scales velocity by λ, acceleration by λ², jerk by λ³: the factor
    /// is the smallest of limit/peak, sqrt(limit/peak), cbrt(limit/peak).
    #[test]
    fn fit_factor_uses_the_power_of_each_derivative() {
        let arm = limited_arm();
        let mut r = Checker::new(&arm, SingularityThresholds::default()).finish();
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
}
