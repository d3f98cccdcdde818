//! The trajectory: time → s(t) → u(s) → C and its derivatives → p, ṗ, p̈, p⃛ → joints.

use crate::kinematics::lanes::{Lanes, LanesOp, Real, V, run_in_best_lanes};
use crate::kinematics::{Arm, Branch, JointLimits, KinematicsError, LANES, SingularityGuard};
use crate::math::{CartesianState, JointState, Vec3};
use crate::path::{ArcCursor, INVERSION_TOL, Path};
use crate::profile::Profile;

use super::{Place, PlanError, Sample};

/// Largest joint-angle change allowed between neighbouring nodes of the reference
/// table, rad. Beyond it the table is refined; it bounds how far the interpolated
/// reference can be from the true angle (a quarter of it), far below the π that
/// would make the unwrapping pick the wrong turn.
const MAX_ANGLE_STEP: f64 = std::f64::consts::FRAC_PI_4;

/// Nodes of the joint-angle reference table: first try, and the most it may grow to.
const REFERENCE_NODES_MIN: usize = 257;

/// Most nodes [`speed_minima`] scans |C'| at (16 MB of tangents at most).
const SPEED_NODES_MAX: usize = 1 << 20;
const REFERENCE_NODES_MAX: usize = 1 << 20;

/// Nodes of the reference table solved per batch (their points and solutions are
/// held only for the batch: 48 KiB).
const REFERENCE_BLOCK: usize = 1024;

/// Below this |C'(u)| (m per unit of u, relative to the path length) the path
/// parameter is stationary (a cusp of the parametrisation) and u̇ = ṡ/|C'| is undefined.
const MIN_PARAMETER_SPEED: f64 = 1e-12;

/// A planned motion: an arm, a branch, a path with its arc-length table, a profile on
/// that length, and a uniform time scale. Evaluating it is reproducible: the same
/// calls give the same samples to the bit. A sample reached in sequence
/// ([`Sampler::at`], [`Trajectory::samples`]) and one taken directly
/// ([`Trajectory::sample`], a fresh sampler) agree to the arc-length inversion's
/// tolerance (|Δs| ≤ 1e-12 of the length), not to the bit: their inversions start
/// from different places (found by review, the doc said "the same sample").
#[derive(Debug)]
pub struct Trajectory {
    arm: Arm,
    branch: Branch,
    path: std::sync::Arc<Path>,
    profile: Box<dyn Profile>,
    guard: SingularityGuard,
    /// Time scale λ ∈ (0, 1e6]: this trajectory runs the profile as s(λ t).
    scale: f64,
    /// Joint-angle references [θ1, θ2, θ3] at uniformly spaced curve parameters u
    /// over the domain, each unwrapped along the path and shifted by the 2π turn that
    /// fits its limit: IK returns angles in (−π, π], and every sampled angle is moved
    /// by the multiple of 2π that brings it nearest its reference, so no joint ever
    /// jumps by 2π between samples.
    reference: Vec<[f64; 3]>,
    /// The curve's domain (u0, u1).
    domain: (f64, f64),
    /// (nodes − 1)/(u1 − u0): reference-table intervals per unit of u.
    reference_scale: f64,
    /// nodes − 1, as a float (below 2²¹).
    reference_top: f64,
    /// The parameters of the sharp local minima of |C'| inside the path (see
    /// [`speed_minima`]): where a near-cusp bends the path hardest.
    speed_minima: Vec<f64>,
}

impl Trajectory {
    /// Joins an arm (with its limits), the IK branch to keep, a path and a profile
    /// whose length must be the path's. Builds the heading reference over the whole
    /// path, which also proves that every point of it is reachable on `branch`:
    /// otherwise the error names the first place where it leaves the workspace.
    ///
    /// Errors besides: [`PlanError::Arm`] when `arm` or `guard` fails its
    /// `validate()`; [`PlanError::InvalidOption`] for a profile whose duration is
    /// not finite and ≥ 0 (> 0 over a length > 0); [`PlanError::LengthMismatch`]
    /// (also for a length that is not finite). Found by review: a profile of
    /// duration −1 (the trait is public) made the checks panic, and an arm with a
    /// NaN limit switched that check off.
    pub fn new(
        arm: Arm,
        branch: Branch,
        path: Path,
        profile: Box<dyn Profile>,
        guard: SingularityGuard,
    ) -> Result<Trajectory, PlanError> {
        arm.validate().map_err(PlanError::Arm)?;
        guard.validate().map_err(PlanError::Arm)?;
        let (l, lp) = (path.length(), profile.length());
        let duration = profile.duration();
        if !(duration.is_finite() && duration >= 0.0 && (duration > 0.0 || lp == 0.0)) {
            return Err(PlanError::InvalidOption {
                field: "the profile's duration",
                value: duration,
                valid: "a finite number of s, > 0 for a motion of non-zero length",
            });
        }
        let gap = (l - lp).abs();
        if gap.is_nan() || gap > 1e-9 * l.max(1.0) {
            return Err(PlanError::LengthMismatch {
                path: l,
                profile: lp,
            });
        }
        let speed_minima = match speed_minima(&path) {
            Ok(minima) => minima,
            Err(u) => {
                let p = path.curve().position(u);
                return Err(PlanError::StationaryParameter {
                    place: Place::new(f64::NAN, path.s_at(u), u, &p),
                });
            }
        };
        let reference = reference_table(&arm, branch, &path)?;
        let domain = path.domain();
        let reference_top = (reference.len() - 1) as f64;
        let reference_scale = reference_top / (domain.1 - domain.0);
        Ok(Trajectory {
            arm,
            branch,
            path: std::sync::Arc::new(path),
            profile,
            guard,
            scale: 1.0,
            reference,
            domain,
            reference_scale,
            reference_top,
            speed_minima,
        })
    }

    /// The same motion run uniformly slower (`scale` < 1) or faster: s(t) becomes
    /// s(scale·t), so joint velocities scale by `scale`, accelerations by scale² and
    /// jerks by scale³, and the duration by 1/scale. `scale` must be in (0, 1e6],
    /// and large enough that the duration stays finite (found by review: 5e-324
    /// gave an infinite one).
    pub fn with_time_scale(mut self, scale: f64) -> Result<Trajectory, PlanError> {
        if !(scale.is_finite()
            && scale > 0.0
            && scale <= 1e6
            && (self.profile.duration() / scale).is_finite())
        {
            return Err(PlanError::InvalidTimeScale { value: scale });
        }
        self.scale = scale;
        Ok(self)
    }

    /// The arm.
    #[must_use]
    pub fn arm(&self) -> &Arm {
        &self.arm
    }
    /// The IK branch kept along the motion.
    #[must_use]
    pub fn branch(&self) -> Branch {
        self.branch
    }
    /// The path.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The path, shared (for the checks that integrate its arc length afresh).
    pub(crate) fn shared_path(&self) -> std::sync::Arc<Path> {
        std::sync::Arc::clone(&self.path)
    }
    /// The profile (before time scaling).
    #[must_use]
    pub fn profile(&self) -> &dyn Profile {
        self.profile.as_ref()
    }
    /// The time scale λ: the profile runs as s(λ t).
    #[must_use]
    pub fn time_scale(&self) -> f64 {
        self.scale
    }
    /// The joint limits checked along the motion.
    #[must_use]
    pub fn limits(&self) -> &JointLimits {
        &self.arm.limits
    }
    /// Path length L, m.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.path.length()
    }
    /// Duration T / λ, s.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.profile.duration() / self.scale
    }

    /// A sequential evaluator: samples taken in increasing time reuse the previous
    /// arc-length inversion, so each costs O(1).
    #[must_use]
    pub fn sampler(&self) -> Sampler<'_> {
        Sampler {
            traj: self,
            cursor: self.path.cursor(),
        }
    }

    /// The sample at time `t` (s); before 0 and after the duration the motion rests
    /// at its ends. [`PlanError::InvalidOption`] for a NaN `t`.
    pub fn sample(&self, t: f64) -> Result<Sample, PlanError> {
        self.sampler().at(t)
    }

    /// The samples at t = (`first` + k) / `rate` (s; `rate` in Hz) for k = 0, 1, …
    /// into `out`, as four runs: `out` is cut into four consecutive parts of
    /// ⌈len/4⌉ samples (the last ones shorter, or empty: 5 samples are parts of 2, 2,
    /// 1 and 0, stepped together as far as the shortest), and each part is sampled
    /// from a fresh cursor, the four together, one sample of each in SIMD lanes.
    /// Each part's samples are, to the bit, those of a fresh
    /// [`Trajectory::sampler`]'s [`Sampler::fill`] of that part alone. (Reached from
    /// another cursor, a sample agrees to the arc-length inversion's tolerance,
    /// |Δs| ≤ 1e-12 of the length, not to the bit: see [`Trajectory`].) The planner
    /// samples its 4096-sample chunks this way.
    ///
    /// Errors as [`Sampler::fill`] of the parts in order would: the first failing
    /// sample in time order (`out` is then left partly written).
    pub fn fill_split(&self, first: u64, rate: f64, out: &mut [Sample]) -> Result<(), PlanError> {
        fill_checks(first, rate, out.len())?;
        run_in_best_lanes(Split {
            traj: self,
            first,
            rate,
            out,
        })
    }

    /// [`Trajectory::fill_split`] after its checks, in the lanes of `kind`.
    #[inline(always)]
    fn fill_split_in<K: Lanes>(
        &self,
        kind: K,
        first: u64,
        rate: f64,
        out: &mut [Sample],
    ) -> Result<(), PlanError> {
        let n = out.len();
        let part = n.div_ceil(LANES);
        let (a, rest) = out.split_at_mut(part.min(n));
        let (b, rest) = rest.split_at_mut(part.min(rest.len()));
        let (c, d) = rest.split_at_mut(part.min(rest.len()));
        let mut parts = [a, b, c, d];
        let firsts: [u64; LANES] = std::array::from_fn(|i| first + (i * part).min(n) as u64);
        // The last part is the shortest: the steps of all four together.
        let steps = parts[LANES - 1].len();
        let mut cursors = [self.path.cursor(); LANES];
        if self
            .split_steps(kind, (firsts, rate), &mut parts, &mut cursors, steps)
            .is_err()
        {
            // The first error in time order: the first part that fails, alone.
            for (part, first) in parts.into_iter().zip(firsts) {
                self.sampler().fill_in(kind, first, rate, part)?;
            }
            return Ok(());
        }
        // The rest of the longer parts, each on from its cursor (in time order, so
        // an error there is the first).
        for ((part, first), cursor) in parts.into_iter().zip(firsts).zip(cursors) {
            let mut sampler = Sampler { traj: self, cursor };
            sampler.fill_in(kind, first + steps as u64, rate, &mut part[steps..])?;
        }
        Ok(())
    }

    /// The first `steps` samples of each of the four `parts` (part i starting at
    /// sample index `firsts[i]`, at `rate` Hz), each from its cursor, one sample of
    /// each at a time: the Cartesian state and the joint state in lanes where every
    /// lane is on the common route, and a lane that is not (the first sample of a
    /// table interval, a rejected Hermite iterate, a stationary point, an error) by
    /// [`Sampler::at_into`] from its cursor. Errors as some failing sample's (not
    /// necessarily the first in time order).
    #[inline(always)]
    #[allow(
        clippy::needless_range_loop,
        reason = "step k indexes four parts and their times"
    )]
    fn split_steps<K: Lanes>(
        &self,
        kind: K,
        (firsts, rate): ([u64; LANES], f64),
        parts: &mut [&mut [Sample]; LANES],
        cursors: &mut [ArcCursor; LANES],
        steps: usize,
    ) -> Result<(), PlanError> {
        let lambda = self.scale;
        let min_speed = MIN_PARAMETER_SPEED * self.path.length().max(1e-300);
        for k in 0..steps {
            let saved = *cursors;
            let t: [f64; LANES] = std::array::from_fn(|i| (firsts[i] + k as u64) as f64 / rate);
            let ps =
                self.profile
                    .eval4([lambda * t[0], lambda * t[1], lambda * t[2], lambda * t[3]]);
            let rates = ps.map(|p| {
                [
                    lambda * p.v,
                    lambda * lambda * p.a,
                    lambda * lambda * lambda * p.j,
                ]
            });
            let loc = self.path.locate_lanes(kind, ps.map(|p| p.s), cursors);
            if !loc.done.contains(&true) {
                for i in 0..LANES {
                    self.sample_from(&mut cursors[i], t[i], &mut parts[i][k])?;
                }
                continue;
            }
            let [p, d1, d2, d3] = &loc.point;
            let lane = |m: usize| kind.load([rates[0][m], rates[1][m], rates[2][m], rates[3][m]]);
            let [vel, acc, jerk] =
                cartesian_rates([lane(0), lane(1), lane(2)], loc.speed, [d1, d2, d3]);
            // `cartesian_into`'s checks: a finite point (x·0 is ±0 for a finite x),
            // and a speed above the stationary threshold.
            let zero = loc.u.lit(0.0);
            let z3 = |x: &V<K::L>| x[0] * zero + x[1] * zero + x[2] * zero;
            let finite = !(z3(p) + z3(d1) + z3(d2) + z3(d3)).ne(zero);
            let moving = loc.speed[0].gt(loc.u.lit(min_speed));
            let common = K::store(K::L::select(finite & moving, loc.u.lit(1.0), zero));
            let [n0, n1, n2] = self.reference_lanes(kind, loc.u);
            let state = self.arm.inverse_state_of_lanes(
                [p, &vel, &acc, &jerk],
                self.branch,
                n2,
                &self.guard,
            );
            let Some(js) = state else {
                // The kernel declines some lane: all four by the scalar path.
                *cursors = saved;
                for i in 0..LANES {
                    self.sample_from(&mut cursors[i], t[i], &mut parts[i][k])?;
                }
                continue;
            };
            // θ1 and θ2 unwrapped to their references as `unwrap_near` does: lane by
            // lane only where some lane is half a turn or more away (rare).
            let (inv_tau, half) = (zero.lit(1.0 / std::f64::consts::TAU), zero.lit(0.5));
            let (q0, q1) = (js.q[0], js.q[1]);
            let near_enough =
                ((n0 - q0) * inv_tau).abs().lt(half) & ((n1 - q1) * inv_tau).abs().lt(half);
            let (q0, q1) = if K::L::all(near_enough) {
                (q0, q1)
            } else {
                (q0.zip(n0, unwrap_near), q1.zip(n1, unwrap_near))
            };
            // The samples' 28 numbers in field order, four at a time, transposed so
            // that each lane value holds four consecutive numbers of one sample.
            // (Written out: `[_; 7].map` left the transposes out of line.)
            let rows = [
                kind.transpose([kind.load(t), kind.load(ps.map(|p| p.s)), lane(0), loc.u]),
                kind.transpose([p[0], p[1], p[2], vel[0]]),
                kind.transpose([vel[1], vel[2], acc[0], acc[1]]),
                kind.transpose([acc[2], jerk[0], jerk[1], jerk[2]]),
                kind.transpose([q0, q1, js.q[2], js.qd[0]]),
                kind.transpose([js.qd[1], js.qd[2], js.qdd[0], js.qdd[1]]),
                kind.transpose([js.qdd[2], js.qddd[0], js.qddd[1], js.qddd[2]]),
            ];
            for i in 0..LANES {
                if loc.done[i] && common[i] == 1.0 {
                    let [r0, r1, r2, r3, r4, r5, r6] = [
                        K::store(rows[0][i]),
                        K::store(rows[1][i]),
                        K::store(rows[2][i]),
                        K::store(rows[3][i]),
                        K::store(rows[4][i]),
                        K::store(rows[5][i]),
                        K::store(rows[6][i]),
                    ];
                    parts[i][k] = Sample {
                        t: r0[0],
                        s: r0[1],
                        sd: r0[2],
                        u: r0[3],
                        cart: CartesianState {
                            p: Vec3::new(r1[0], r1[1], r1[2]),
                            v: Vec3::new(r1[3], r2[0], r2[1]),
                            a: Vec3::new(r2[2], r2[3], r3[0]),
                            j: Vec3::new(r3[1], r3[2], r3[3]),
                        },
                        joints: JointState {
                            q: Vec3::new(r4[0], r4[1], r4[2]),
                            qd: Vec3::new(r4[3], r5[0], r5[1]),
                            qdd: Vec3::new(r5[2], r5[3], r6[0]),
                            qddd: Vec3::new(r6[1], r6[2], r6[3]),
                        },
                    };
                } else {
                    cursors[i] = saved[i];
                    self.sample_from(&mut cursors[i], t[i], &mut parts[i][k])?;
                }
            }
        }
        Ok(())
    }

    /// [`Sampler::at_into`] of time `t` into `out` from `cursor`, which it advances.
    fn sample_from(
        &self,
        cursor: &mut ArcCursor,
        t: f64,
        out: &mut Sample,
    ) -> Result<(), PlanError> {
        let mut sampler = Sampler {
            traj: self,
            cursor: *cursor,
        };
        let done = sampler.at_into(t, out);
        *cursor = sampler.cursor;
        done
    }

    /// The number of samples at `rate` Hz: times i/rate for i = 0, 1, … up to the
    /// first at or after the duration (the last one is the rest state at the end);
    /// `u64::MAX` when it would not fit. [`PlanError::InvalidRate`] for a rate
    /// outside [[`MIN_RATE`](super::MIN_RATE), [`MAX_RATE`](super::MAX_RATE)] Hz, as
    /// its message says (found by review: 5e-324 Hz was taken, and its second
    /// sample came at t = ∞).
    pub fn sample_count(&self, rate: f64) -> Result<u64, PlanError> {
        super::run::valid_rate(rate)?;
        let steps = (self.duration() * rate * (1.0 - 1e-12)).ceil();
        // Saturates: a count beyond u64 is refused by any sample limit anyway.
        if !(steps.is_finite() && steps < u64::MAX as f64) {
            return Ok(u64::MAX);
        }
        Ok((steps as u64).saturating_add(1))
    }

    /// The samples at `rate` Hz, as a stream (constant memory: a buffer of 64
    /// samples, 14 KiB, allocated once, that [`Sampler::fill`] computes ahead).
    /// Each item is, to the bit, what [`Sampler::at`] gives at that time in
    /// sequence; an error comes at the sample where sampling one at a time fails.
    pub fn samples(&self, rate: f64) -> Result<Samples<'_>, PlanError> {
        let count = self.sample_count(rate)?;
        Ok(Samples {
            sampler: self.sampler(),
            rate,
            next: 0,
            count,
            ahead: Vec::new(),
            pos: 0,
            single_until: 0,
        })
    }

    /// The instants (s, increasing) where the motion may change abruptly: the
    /// profile's switch times (where s̈ may step, e.g. trapezoidal), the times at
    /// which the tool crosses a breakpoint of the path (a corner or a curvature step
    /// of a composite), and those at which it passes a sharp minimum of |C'| (a
    /// near-cusp, whose bend may lie between two samples). The checks sample both
    /// sides of each.
    #[must_use]
    pub fn critical_times(&self) -> Vec<f64> {
        let mut times = self.switch_times();
        times.extend(self.breakpoint_times());
        times.extend(self.bend_times());
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }

    /// The profile's switch times after time scaling (s, increasing): where s̈ may
    /// step (the path speed ṡ never does).
    #[must_use]
    pub fn switch_times(&self) -> Vec<f64> {
        let lambda = self.scale;
        let mut times: Vec<f64> = self
            .profile
            .switch_times()
            .iter()
            .map(|&t| t / lambda)
            .filter(|t| t.is_finite())
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }

    /// The times (s, increasing) at which the tool crosses a breakpoint of the path
    /// inside it (a corner or a curvature step: a composite's joints, a kink of
    /// `abs`, `min` or `max` in a formula).
    #[must_use]
    pub fn breakpoint_times(&self) -> Vec<f64> {
        self.times_at(self.path.curve().breakpoints().into_iter())
    }

    /// The times (s, increasing) at which the tool passes a sharp minimum of |C'|
    /// inside the path: where a near-cusp bends it hardest.
    #[must_use]
    pub fn bend_times(&self) -> Vec<f64> {
        self.times_at(self.speed_minima.iter().copied())
    }

    /// The times (s, increasing) at which the tool passes the parameters `us` inside
    /// the path.
    fn times_at(&self, us: impl Iterator<Item = f64>) -> Vec<f64> {
        let lambda = self.scale;
        let mut times = Vec::new();
        let (t_end, length) = (self.profile.duration(), self.path.length());
        for u in us {
            let s = self.path.s_at(u);
            if !(s > 0.0 && s < length) {
                continue;
            }
            // The profile's s(t) is non-decreasing: bisect for the first t with s(t) ≥ s.
            let (mut lo, mut hi) = (0.0, t_end);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if self.profile.eval(mid).s < s {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            times.push(hi / lambda);
        }
        times.retain(|t| t.is_finite());
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }

    /// Joint-angle references at curve parameter u (linear interpolation).
    #[inline]
    fn reference_at(&self, u: f64) -> [f64; 3] {
        let n = self.reference.len() - 1;
        // The table has at most REFERENCE_NODES_MAX (2²⁰) nodes, so x and i fit a
        // u32, whose conversions to and from f64 are cheaper than a usize's on x86-64.
        let x = crate::math::clamp(
            (u - self.domain.0) * self.reference_scale,
            0.0,
            self.reference_top,
        );
        let k = (x as u32).min(n as u32 - 1);
        let (i, f) = (k as usize, x - f64::from(k));
        let (a, b) = (self.reference[i], self.reference[i + 1]);
        [
            a[0] + f * (b[0] - a[0]),
            a[1] + f * (b[1] - a[1]),
            a[2] + f * (b[2] - a[2]),
        ]
    }

    /// [`Trajectory::reference_at`] of four parameters `u` in the lanes of `kind`:
    /// the same numbers, to the bit (the same operations; `math::clamp` by its
    /// comparisons, signed zeros and NaN included).
    #[inline(always)]
    fn reference_lanes<K: Lanes>(&self, kind: K, u: K::L) -> [K::L; 3] {
        let n = self.reference.len() - 1;
        let x = (u - u.lit(self.domain.0)) * u.lit(self.reference_scale);
        let (zero, top) = (u.lit(0.0), u.lit(self.reference_top));
        let x = K::L::select(x.lt(zero), zero, K::L::select(x.gt(top), top, x));
        let xs = K::store(x);
        let last = n as u32 - 1;
        let k = [
            (xs[0] as u32).min(last),
            (xs[1] as u32).min(last),
            (xs[2] as u32).min(last),
            (xs[3] as u32).min(last),
        ];
        let f = x - kind.load([
            f64::from(k[0]),
            f64::from(k[1]),
            f64::from(k[2]),
            f64::from(k[3]),
        ]);
        let r = &self.reference;
        let (i0, i1, i2, i3) = (k[0] as usize, k[1] as usize, k[2] as usize, k[3] as usize);
        let (a0, a1, a2, a3) = (&r[i0], &r[i1], &r[i2], &r[i3]);
        let (b0, b1, b2, b3) = (&r[i0 + 1], &r[i1 + 1], &r[i2 + 1], &r[i3 + 1]);
        let a = [
            kind.load([a0[0], a1[0], a2[0], a3[0]]),
            kind.load([a0[1], a1[1], a2[1], a3[1]]),
            kind.load([a0[2], a1[2], a2[2], a3[2]]),
        ];
        let b = [
            kind.load([b0[0], b1[0], b2[0], b3[0]]),
            kind.load([b0[1], b1[1], b2[1], b3[1]]),
            kind.load([b0[2], b1[2], b2[2], b3[2]]),
        ];
        [
            a[0] + f * (b[0] - a[0]),
            a[1] + f * (b[1] - a[1]),
            a[2] + f * (b[2] - a[2]),
        ]
    }

    /// IK of `cart` on the kept branch, every angle unwrapped to its reference at u.
    #[inline]
    fn joints_at(&self, cart: &CartesianState, u: f64) -> Result<JointState, KinematicsError> {
        self.joints_near(cart, self.reference_at(u))
    }

    /// IK of `cart` on the kept branch, every angle unwrapped to `reference` (rad).
    #[inline]
    fn joints_near(
        &self,
        cart: &CartesianState,
        reference: [f64; 3],
    ) -> Result<JointState, KinematicsError> {
        let mut js = self
            .arm
            .inverse_state(cart, self.branch, reference[2], &self.guard)?;
        js.q.x = unwrap_near(js.q.x, reference[0]);
        js.q.y = unwrap_near(js.q.y, reference[1]);
        Ok(js)
    }
}

/// Builds the joint-angle references: IK on `branch` at uniformly spaced u (no
/// arc-length inversion needed: the sampler knows u), each angle unwrapped along the
/// path, refined until no step exceeds [`MAX_ANGLE_STEP`] and the polyline through
/// the nodes is within 1% of the path's length (a loop between two nodes, whose
/// ends coincide, shows in no step of the angles), then each joint shifted
/// by the 2π turn that fits its position limit. This also proves every node
/// reachable, so a path that leaves the workspace is refused before any sampling,
/// with the first place where it does.
fn reference_table(arm: &Arm, branch: Branch, path: &Path) -> Result<Vec<[f64; 3]>, PlanError> {
    // Reach and angles only: the limits are checked per sample, not here.
    let free = Arm {
        limits: JointLimits::default(),
        ..arm.clone()
    };
    let (u0, u1) = path.domain();
    let curve = path.curve();
    let mut nodes = REFERENCE_NODES_MIN;
    let (mut points, mut solutions) = (Vec::new(), Vec::new());
    loop {
        let u_at = |k: usize| u0 + (u1 - u0) * k as f64 / (nodes - 1) as f64;
        let mut table: Vec<[f64; 3]> = Vec::with_capacity(nodes);
        let mut worst_step = (0.0f64, 0.0f64);
        // The polyline through the nodes, against the path's length: a motion the
        // nodes do not see (a loop between two of them whose ends coincide) makes
        // the path far longer than the polyline.
        let (mut chords, mut last) = (0.0, None::<crate::math::Vec3>);
        // Blocks of nodes, so that the points and their solutions stay small beside
        // the table: four at a time in SIMD lanes, each angle `Arm::inverse`'s to the
        // bit, the error the first refused node's.
        for start in (0..nodes).step_by(REFERENCE_BLOCK) {
            let end = (start + REFERENCE_BLOCK).min(nodes);
            points.clear();
            points.extend((start..end).map(|k| curve.position(u_at(k))));
            for p in &points {
                if let Some(l) = last {
                    chords += (p - l).norm();
                }
                last = Some(*p);
            }
            free.inverse_many(&points, branch, &mut solutions)
                .map_err(|e| {
                    let u = u_at(start + e.index);
                    PlanError::Kinematics {
                        place: Place::new(f64::NAN, path.s_at(u), u, &points[e.index]),
                        source: e.error,
                    }
                })?;
            for (n, q) in solutions.iter().enumerate() {
                let u = u_at(start + n);
                let mut q = [q.x, q.y, q.z];
                if let Some(prev) = table.last() {
                    for i in 0..3 {
                        q[i] = unwrap_near(q[i], prev[i]);
                        let step = (q[i] - prev[i]).abs();
                        if step > worst_step.0 {
                            worst_step = (step, u);
                        }
                    }
                }
                table.push(q);
            }
        }
        let hidden = path.length() > 1.01 * chords + 1e-9 * path.length();
        let done = worst_step.0 <= MAX_ANGLE_STEP && !(hidden && nodes < REFERENCE_NODES_MAX);
        if done {
            for i in 0..3 {
                shift_into_limits(&mut table, i, arm.limits.position[i]);
            }
            return Ok(table);
        }
        if nodes >= REFERENCE_NODES_MAX {
            return Err(PlanError::AngleJump {
                s: path.s_at(worst_step.1),
                jump: worst_step.0,
            });
        }
        nodes = ((nodes - 1) * 4 + 1).min(REFERENCE_NODES_MAX);
    }
}

/// The sharp local minima of |C'| inside the path (their parameters, increasing), or
/// the error's parameter where the path's parameter stops inside its domain: a u
/// (not within 1e-9 of the domain's length from its ends) with |C'(u)| ≤ 1e-9 of the
/// largest |C'| seen.
/// There the tool either turns back (a cusp: the velocity flips between two
/// samples, an infinite acceleration that no sample shows) or u̇ = ṡ/|C'| and its
/// derivatives blow up; neither can be planned at speed. Found from |C'| at
/// [`REFERENCE_NODES_MIN`] equally spaced parameters: every local minimum below half
/// its larger neighbour (a zero between nodes makes one: |C'| rises at least
/// linearly from it), each piece between breakpoints scanned on its own (the
/// largest |C'| being the piece's), is refined by safeguarded Newton steps on (|C'|²)'/2 = C'·C''
/// (with C''' for its derivative) within its neighbours. Those that are not zeros
/// are where a near-cusp bends hardest: the checks sample the motion there.
fn speed_minima(path: &Path) -> Result<Vec<f64>, f64> {
    if path.constant_speed().is_some_and(|g| g > 0.0) {
        // A line, an arc, a helix: |C'| is the same everywhere.
        return Ok(Vec::new());
    }
    let (u0, u1) = path.domain();
    let curve = path.curve();
    // Each piece between breakpoints (a composite's segments, a spline's knots) on
    // its own: its share of the nodes, at least 33, and its own largest |C'|.
    let mut cuts = vec![u0];
    cuts.extend(
        curve
            .breakpoints()
            .into_iter()
            .filter(|&b| b > u0 && b < u1),
    );
    cuts.push(u1);
    cuts.dedup();
    let mut minima = Vec::new();
    // At least twice as many nodes as the arc-length table has intervals (found by
    // review: the 2500 strokes of a thin ellipse have 5000 tips of radius 5 µm, of
    // which 257 nodes saw a few; the table has tens of intervals per stroke).
    let total = REFERENCE_NODES_MIN
        .max(2 * path.table_len())
        .min(SPEED_NODES_MAX);
    for w in cuts.windows(2) {
        let (p0, p1) = (w[0], w[1]);
        let share = (total as f64 * (p1 - p0) / (u1 - u0)).ceil();
        let n = (share as usize).clamp(33, total);
        // Inner nodes jittered by up to a quarter of their spacing (a golden-ratio
        // sequence), so that no periodic feature lines up with the grid: cusps
        // spaced exactly like the nodes would all fall between them.
        let nodes: Vec<f64> = (0..n)
            .map(|k| {
                let jitter = if k == 0 || k == n - 1 {
                    0.0
                } else {
                    0.5 * ((k as f64 * 0.618_033_988_749_894_9).fract() - 0.5)
                };
                p0 + (p1 - p0) * (k as f64 + jitter) / (n - 1) as f64
            })
            .collect();
        piece_minima(curve, &nodes, &mut minima)?;
    }
    Ok(minima)
}

/// The minimum of |C'| in [a, b] by safeguarded Newton steps on g = C'·C'' (with
/// C''' for g'), bisecting where a step leaves the bracket, when g goes from − at a
/// to + at b; `None` otherwise. `span` (the piece's length in u) scales the stop.
fn stationary_in(curve: &dyn crate::path::Curve, mut a: f64, mut b: f64, span: f64) -> Option<f64> {
    let g = |u: f64| {
        let c = curve.eval(u);
        (c.d1.dot(&c.d2), c.d2.norm_squared() + c.d1.dot(&c.d3))
    };
    if !(g(a).0 < 0.0 && g(b).0 > 0.0) {
        return None;
    }
    let mut u = 0.5 * (a + b);
    for _ in 0..200 {
        let (gu, dg) = g(u);
        if gu == 0.0 {
            break;
        }
        if gu < 0.0 {
            a = u;
        } else {
            b = u;
        }
        let step = u - gu / dg;
        u = if step > a && step < b {
            step
        } else {
            0.5 * (a + b)
        };
        if b - a <= 1e-15 * span {
            break;
        }
    }
    Some(u)
}

/// The smallest of the minima of |C'| that [`stationary_in`] finds in the eighths of
/// [a, b], with |C'| there; `None` when none of them brackets one.
fn smallest_in_eighths(
    curve: &dyn crate::path::Curve,
    a: f64,
    b: f64,
    span: f64,
) -> Option<(f64, f64)> {
    (0..8)
        .filter_map(|e| {
            let (ea, eb) = (
                a + (b - a) * f64::from(e) / 8.0,
                a + (b - a) * f64::from(e + 1) / 8.0,
            );
            stationary_in(curve, ea, eb, span)
        })
        .map(|u| (u, curve.tangent(u).norm()))
        .min_by(|x, y| x.1.total_cmp(&y.1))
}

/// [`speed_minima`] on the piece [p0, p1] of the path with the `nodes` (increasing,
/// from p0 to p1, at least two), appending the sharp minima to `minima`; `Err(u)`
/// where the parameter stops.
fn piece_minima(
    curve: &dyn crate::path::Curve,
    nodes: &[f64],
    minima: &mut Vec<f64>,
) -> Result<(), f64> {
    let (n, p0, p1) = (nodes.len(), nodes[0], nodes[nodes.len() - 1]);
    let u_at = |k: usize| nodes[k];
    let tangent: Vec<crate::math::Vec3> = (0..n).map(|k| curve.tangent(u_at(k))).collect();
    let speed: Vec<f64> = tangent.iter().map(|t| t.norm()).collect();
    let top = speed.iter().copied().fold(0.0, f64::max);
    let edge = 1e-9 * (p1 - p0);
    // Where the direction turns back between two nodes, a zero of C' may lie
    // between them though no node shows a small |C'| (zeros aliased with the grid).
    for k in 0..n - 1 {
        if tangent[k].dot(&tangent[k + 1]) < 0.0
            && let Some((u, at)) = smallest_in_eighths(curve, u_at(k), u_at(k + 1), p1 - p0)
            && u - p0 > edge
            && p1 - u > edge
            && at <= 1e-9 * top
        {
            return Err(u);
        }
    }
    for k in 0..n {
        let (lo, hi) = (k.saturating_sub(1), (k + 1).min(n - 1));
        let v = speed[k];
        if !(v <= speed[lo] && v <= speed[hi] && v < 0.5 * speed[lo].max(speed[hi])) {
            continue;
        }
        // Newton on g = C'·C'' in [a, b] (or, when g does not go from − to + across
        // it, in each eighth of it that does: two zeros may share a node spacing),
        // keeping the parameter of the smallest |C'| found.
        let (a, b) = (u_at(lo), u_at(hi));
        let found = match stationary_in(curve, a, b, p1 - p0) {
            Some(x) => Some((x, curve.tangent(x).norm())),
            None => smallest_in_eighths(curve, a, b, p1 - p0),
        };
        let u = match found {
            Some((x, at)) if at < v => x,
            _ => u_at(k),
        };
        let inside = u - p0 > edge && p1 - u > edge;
        if inside && curve.tangent(u).norm() <= 1e-9 * top {
            return Err(u);
        }
        if inside && minima.last().is_none_or(|&m| m < u) {
            minima.push(u);
        }
    }
    Ok(())
}

/// `angle` shifted by the multiple of 2π that brings it nearest to `near`.
#[inline]
pub(crate) fn unwrap_near(angle: f64, near: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let turns = (near - angle) * (1.0 / tau);
    // `round` is a library call on baseline x86-64; skip it where it returns 0.
    if turns.abs() < 0.5 {
        angle
    } else {
        angle + turns.round() * tau
    }
}

/// Shifts joint `i` of the whole reference table by the 2π turn (nearest to none)
/// that puts its range inside `limit`, when one exists; otherwise leaves it (the
/// per-sample check then reports the violation).
fn shift_into_limits(table: &mut [[f64; 3]], i: usize, limit: Option<[f64; 2]>) {
    let min = table.iter().map(|q| q[i]).fold(f64::INFINITY, f64::min);
    let max = table.iter().map(|q| q[i]).fold(f64::NEG_INFINITY, f64::max);
    if let Some(k) = turn_into_limits(min, max, limit)
        && k != 0.0
    {
        for q in table.iter_mut() {
            q[i] += k * std::f64::consts::TAU;
        }
    }
}

/// The number of turns k (a whole number, as f64) with the smallest |k| (the
/// positive one of a tie) that puts the angles `[min, max]` (rad) inside `limit`
/// once shifted by 2πk, within 1e-12 rad; `None` without a limit or when no turn
/// fits. Any k, not only a few near none (the search stopped at three turns until
/// the seventeenth session: a window of [22, 28] rad for the base, from limits built
/// in code, was refused; a job's base limits lie within
/// [`YAW_TURNS`](crate::kinematics::YAW_TURNS) turns).
pub(crate) fn turn_into_limits(min: f64, max: f64, limit: Option<[f64; 2]>) -> Option<f64> {
    let [lo, hi] = limit?;
    let tau = std::f64::consts::TAU;
    let fits = |k: f64| min + k * tau >= lo - 1e-12 && max + k * tau <= hi + 1e-12;
    // The turns that fit are the whole numbers in [(lo − min)/2π, (hi − max)/2π]
    // (widened by the tolerance); the one nearest none is 0 clamped into it. The
    // quotients round, so the neighbours of the clamped value are tried too.
    let first = ((lo - 1e-12 - min) / tau).ceil();
    let last = ((hi + 1e-12 - max) / tau).floor();
    if !(first.is_finite() && last.is_finite() && first <= last + 1.0) {
        return None;
    }
    let near = if first > 0.0 {
        first
    } else if last < 0.0 {
        last
    } else {
        0.0
    };
    [near, near - 1.0, near + 1.0]
        .into_iter()
        .filter(|&k| fits(k))
        .min_by(|a, b| a.abs().total_cmp(&b.abs()).then(b.total_cmp(a)))
}

/// Sequential evaluation of a [`Trajectory`] (see [`Trajectory::sampler`]).
#[derive(Debug)]
pub struct Sampler<'a> {
    traj: &'a Trajectory,
    cursor: ArcCursor,
}

impl Sampler<'_> {
    /// The sample at time `t`, s.
    ///
    /// With λ the time scale and g(u) = |C'(u)|, g' = C'·C''/g and
    /// g'' = (|C''|² + C'·C''')/g − g'²/g (derivatives of the arc-length rate), the
    /// chain rule on s = σ(u), σ' = g gives ṡ = g u̇, s̈ = g' u̇² + g ü and
    /// s⃛ = g'' u̇³ + 3 g' u̇ ü + g u⃛, hence
    ///
    /// u̇ = ṡ/g,  ü = (s̈ − g' u̇²)/g,  u⃛ = (s⃛ − g'' u̇³ − 3 g' u̇ ü)/g,
    ///
    /// p = C, ṗ = C' u̇, p̈ = C'' u̇² + C' ü, p⃛ = C''' u̇³ + 3 C'' u̇ ü + C' u⃛
    /// (p̈ contains the centripetal term ṡ² κ N: the paper's eq. 20 drops it), then
    /// IK on the kept branch with θ3 unwrapped and q̇, q̈, q⃛ from the Jacobian maps.
    pub fn at(&mut self, t: f64) -> Result<Sample, PlanError> {
        let mut sample = Sample::default();
        self.at_into(t, &mut sample)?;
        Ok(sample)
    }

    /// [`Sampler::at`] written into `out` (for filling a buffer of samples without
    /// moving each one); on an error `out` is left partly written.
    pub fn at_into(&mut self, t: f64, out: &mut Sample) -> Result<(), PlanError> {
        if t.is_nan() {
            return Err(PlanError::InvalidOption {
                field: "the sample's time t",
                value: t,
                valid: "a time in s (before 0 and after the end the motion rests)",
            });
        }
        if let Pending::Joints(reference) = self.cartesian_into(t, out)? {
            out.joints =
                self.traj
                    .joints_near(&out.cart, reference)
                    .map_err(|e| PlanError::Kinematics {
                        place: Place::new(t, out.s, out.u, &out.cart.p),
                        source: e,
                    })?;
        }
        Ok(())
    }

    /// The samples at t = (`first` + k) / `rate` (s; `rate` in Hz) for k = 0, 1, …
    /// into `out`, in order: the same samples, to the bit, as [`Sampler::at_into`] at
    /// each time, with the joint states of four consecutive samples computed together
    /// in SIMD lanes (one AVX register on x86-64 CPUs with AVX2, FMA, BMI1/2 and
    /// LZCNT, detected at run time, two SSE2 registers otherwise: the same bits).
    /// Errors as the first failing [`Sampler::at_into`] would (`out` is then left
    /// partly written);
    /// [`PlanError::InvalidRate`] for a `rate` outside [[`MIN_RATE`](super::MIN_RATE),
    /// [`MAX_RATE`](super::MAX_RATE)] Hz, [`PlanError::InvalidOption`] when `first` +
    /// `out.len()` overflows a u64.
    pub fn fill(&mut self, first: u64, rate: f64, out: &mut [Sample]) -> Result<(), PlanError> {
        fill_checks(first, rate, out.len())?;
        run_in_best_lanes(Fill {
            sampler: self,
            first,
            rate,
            out,
        })
    }

    /// [`Sampler::fill`] after its checks, with the joint states in the lanes of
    /// `kind`.
    #[inline(always)]
    fn fill_in<K: Lanes>(
        &mut self,
        kind: K,
        first: u64,
        rate: f64,
        out: &mut [Sample],
    ) -> Result<(), PlanError> {
        let tr = self.traj;
        let time = |k: usize| (first + k as u64) as f64 / rate;
        let mut start = 0;
        for group in out.chunks_mut(LANES) {
            if let Ok(group) = <&mut [Sample; LANES]>::try_from(&mut *group) {
                let saved = self.cursor;
                let mut near = [[0.0; 3]; LANES];
                let mut pending = true;
                for (k, sample) in group.iter_mut().enumerate() {
                    match self.cartesian_into(time(start + k), sample) {
                        Ok(Pending::Joints(r)) => near[k] = r,
                        _ => {
                            pending = false;
                            break;
                        }
                    }
                }
                if pending {
                    let carts = [group[0].cart, group[1].cart, group[2].cart, group[3].cart];
                    let nears = [near[0][2], near[1][2], near[2][2], near[3][2]];
                    if let Some(joints) = tr
                        .arm
                        .inverse_state_lanes(kind, &carts, tr.branch, nears, &tr.guard)
                    {
                        for ((sample, mut js), r) in group.iter_mut().zip(joints).zip(near) {
                            js.q.x = unwrap_near(js.q.x, r[0]);
                            js.q.y = unwrap_near(js.q.y, r[1]);
                            sample.joints = js;
                        }
                        start += LANES;
                        continue;
                    }
                }
                // One sample of the four needs the scalar path: all four take it, from
                // the same cursor (the warm start), for the same results.
                self.cursor = saved;
            }
            for sample in group.iter_mut() {
                self.at_into(time(start), sample)?;
                start += 1;
            }
        }
        Ok(())
    }

    /// Everything of the sample at `t` but the joint state: `out.t`, `s`, `sd`, `u`
    /// and `cart`, and the reference angles at u for the IK to unwrap to; or the whole
    /// sample at a stationary point of the parametrisation ([`Pending::Nothing`]).
    #[inline]
    fn cartesian_into(&mut self, t: f64, out: &mut Sample) -> Result<Pending, PlanError> {
        let tr = self.traj;
        let lambda = tr.scale;
        let ps = tr.profile.eval(lambda * t);
        let (v, a, j) = (
            lambda * ps.v,
            lambda * lambda * ps.a,
            lambda * lambda * lambda * ps.j,
        );
        let loc = tr.path.locate(ps.s, &mut self.cursor);
        let c = &loc.point;
        let place = || Place::new(t, ps.s, loc.u, &c.p);
        if !c.is_finite() {
            return Err(PlanError::NonFinitePath {
                place: place(),
                reason: tr.path.curve().diagnose(loc.u),
            });
        }
        // g = |C'|, g' and g'' from the arc-length inversion, which computed them at u
        // (all 0 where g is not > 0, or where g' or g'' overflow).
        let [g, g1, g2] = loc.speed;
        let min_speed = MIN_PARAMETER_SPEED * tr.path.length().max(1e-300);
        if g <= min_speed {
            if c.d1.norm() > min_speed {
                // Finite C', C'', C''' whose speed derivatives overflow.
                return Err(PlanError::NonFinitePath {
                    place: place(),
                    reason: tr.path.curve().diagnose(loc.u),
                });
            }
            // A stationary point of the parametrisation (e.g. a Bézier whose first two
            // control points coincide). The tool moves along the unit tangent T, the
            // direction of the first non-zero derivative: ṗ = ṡ T, p̈ = s̈ T + ṡ² κ N,
            // p⃛ = s⃛ T + O(ṡ s̈ κ, ṡ³); near rest (ṡ ≤ 1e-6 of the peak speed) the
            // terms in ṡ² and beyond are below rounding and T-only states are exact
            // to that order. Moving through such a point at speed is refused. Within
            // the inversion's tolerance of a stationary end (INVERSION_TOL of the
            // length: u is not resolved there, and the output samples of a rate above
            // 1 MHz fall there), the tool has moved less than that tolerance: the
            // state is the T-only one too (its error, ṡ²κ with κ ~ 1/u, is about 1e-6
            // of s̈ there). Not so its jerk: where s̈ ≠ 0 at rest (a trapezoid), ṡκ
            // tends to a constant at such an end, and the T-only p⃛ lacks the term
            // 3 ṡ s̈ κ N, of order 1 (found by review: q⃛1 about 1 rad/s³ just outside
            // the window, 1e-6 inside it, over less than 1 µs); the jerks there are
            // underestimated, never overstated.
            // Near the point C − C(u0) ≈ C⁽ᵏ⁾ (u − u0)ᵏ / k!: leaving it (the start) the
            // tool moves along C⁽ᵏ⁾; arriving (the end, u < u0) along (−1)ᵏ⁻¹ C⁽ᵏ⁾,
            // so against C'' (found in the eighth session: the end's T-only states
            // had ṗ and p̈ of the wrong sign).
            let length = tr.path.length();
            let arriving = ps.s > 0.5 * length;
            // The window in which `Path::locate` leaves u at the end (its stopping
            // tolerance), twice: a narrower one refused the samples between the two
            // (found by review).
            let window =
                2.0 * (INVERSION_TOL * length + 8.0 * f64::EPSILON * ps.s.abs().max(length));
            let dir = [(c.d2, -1.0), (c.d3, 1.0)]
                .into_iter()
                .find(|(d, _)| d.norm() > 0.0)
                .map(|(d, sign)| d.normalize() * if arriving { sign } else { 1.0 });
            let unresolved = ps.s.min(length - ps.s) <= window;
            let slow = unresolved || v.abs() <= 1e-6 * lambda * tr.profile.peaks().v;
            *out = match dir {
                Some(dir) if slow => {
                    at_rest(tr, t, ps.s, loc.u, c.p, [dir * v, dir * a, dir * j], place)?
                }
                None if v == 0.0 && a == 0.0 && j == 0.0 => {
                    at_rest(tr, t, ps.s, loc.u, c.p, [Vec3::zeros(); 3], place)?
                }
                _ => return Err(PlanError::StationaryParameter { place: place() }),
            };
            return Ok(Pending::Nothing);
        }
        let v3 = |x: &Vec3| [x.x, x.y, x.z];
        let (d1, d2, d3) = (v3(&c.d1), v3(&c.d2), v3(&c.d3));
        let [vel, acc, jerk] = cartesian_rates([v, a, j], [g, g1, g2], [&d1, &d2, &d3]);
        let cart = CartesianState {
            p: c.p,
            v: Vec3::from(vel),
            a: Vec3::from(acc),
            j: Vec3::from(jerk),
        };
        out.t = t;
        out.s = ps.s;
        out.sd = v;
        out.u = loc.u;
        out.cart = cart;
        Ok(Pending::Joints(tr.reference_at(loc.u)))
    }
}

/// ṗ, p̈, p⃛ (m/s, m/s², m/s³) from ṡ, s̈, s⃛ (`[v, a, j]`, the profile's after
/// time scaling), the speed derivatives `[g, g', g'']` at u and C'(u), C''(u),
/// C'''(u), in any [`Real`] (formulas at [`Sampler::at`]).
#[inline(always)]
fn cartesian_rates<T: Real>(
    [v, a, j]: [T; 3],
    [g, g1, g2]: [T; 3],
    [d1, d2, d3]: [&V<T>; 3],
) -> [V<T>; 3] {
    let ig = v.lit(1.0) / g;
    let ud = v * ig;
    let udd = (a - g1 * ud * ud) * ig;
    let uddd = (j - g2 * ud * ud * ud - v.lit(3.0) * g1 * ud * udd) * ig;
    let (ud2, ud3, mixed) = (ud * ud, ud * ud * ud, v.lit(3.0) * ud * udd);
    [
        [d1[0] * ud, d1[1] * ud, d1[2] * ud],
        [
            d2[0] * ud2 + d1[0] * udd,
            d2[1] * ud2 + d1[1] * udd,
            d2[2] * ud2 + d1[2] * udd,
        ],
        [
            d3[0] * ud3 + d2[0] * mixed + d1[0] * uddd,
            d3[1] * ud3 + d2[1] * mixed + d1[1] * uddd,
            d3[2] * ud3 + d2[2] * mixed + d1[2] * uddd,
        ],
    ]
}

/// The checks of [`Sampler::fill`] and [`Trajectory::fill_split`]: `rate` (Hz) in
/// the valid range, and `first` + `len` (the buffer's length) within a u64.
fn fill_checks(first: u64, rate: f64, len: usize) -> Result<(), PlanError> {
    super::run::valid_rate(rate)?;
    if first.checked_add(len as u64).is_none() {
        return Err(PlanError::InvalidOption {
            field: "first sample index",
            value: first as f64,
            valid: "an index such that first + the buffer's length fits in a u64",
        });
    }
    Ok(())
}

/// [`Sampler::fill`]'s loop, for [`run_in_best_lanes`].
struct Fill<'s, 'a, 'o> {
    sampler: &'s mut Sampler<'a>,
    first: u64,
    rate: f64,
    out: &'o mut [Sample],
}

impl LanesOp for Fill<'_, '_, '_> {
    type Output = Result<(), PlanError>;
    #[inline(always)]
    fn run<K: Lanes>(self, kind: K) -> Self::Output {
        self.sampler.fill_in(kind, self.first, self.rate, self.out)
    }
}

/// [`Trajectory::fill_split`]'s loop, for [`run_in_best_lanes`].
struct Split<'a, 'o> {
    traj: &'a Trajectory,
    first: u64,
    rate: f64,
    out: &'o mut [Sample],
}

impl LanesOp for Split<'_, '_> {
    type Output = Result<(), PlanError>;
    #[inline(always)]
    fn run<K: Lanes>(self, kind: K) -> Self::Output {
        self.traj
            .fill_split_in(kind, self.first, self.rate, self.out)
    }
}

/// What [`Sampler::cartesian_into`] left to do.
enum Pending {
    /// The joint state, unwrapped to these reference angles (rad).
    Joints([f64; 3]),
    /// Nothing: the sample is complete.
    Nothing,
}

/// The sample of an instant (nearly) at rest at p, with the given velocity,
/// acceleration and jerk `[v, a, j]`.
fn at_rest(
    tr: &Trajectory,
    t: f64,
    s: f64,
    u: f64,
    p: Vec3,
    [v, a, j]: [Vec3; 3],
    place: impl Fn() -> Place,
) -> Result<Sample, PlanError> {
    let sd = v.norm();
    let cart = CartesianState { p, v, a, j };
    let joints = tr.joints_at(&cart, u).map_err(|e| PlanError::Kinematics {
        place: place(),
        source: e,
    })?;
    Ok(Sample {
        t,
        s,
        sd,
        u,
        cart,
        joints,
    })
}

/// Samples that [`Samples`] computes ahead at a time, with [`Sampler::fill`] (four
/// joint states at a time in SIMD lanes); 64 samples are 14 KiB.
const SAMPLES_BLOCK: usize = 64;

/// The samples of a trajectory at a fixed rate (see [`Trajectory::samples`]).
#[derive(Debug)]
pub struct Samples<'a> {
    sampler: Sampler<'a>,
    rate: f64,
    /// Index of the next sample to yield.
    next: u64,
    count: u64,
    /// Samples computed ahead; `ahead[pos..]` are not yielded yet.
    ahead: Vec<Sample>,
    pos: usize,
    /// Below this index samples come one at a time from [`Sampler::at`]: the rest
    /// of a block in which [`Sampler::fill`] failed, so that each item (the error
    /// included) is the one-at-a-time one.
    single_until: u64,
}

impl Samples<'_> {
    /// How many samples the stream yields in all.
    #[must_use]
    pub fn count_total(&self) -> u64 {
        self.count
    }
}

impl Iterator for Samples<'_> {
    type Item = Result<Sample, PlanError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.next >= self.count {
            return None;
        }
        let i = self.next;
        self.next += 1;
        if i < self.single_until {
            return Some(self.sampler.at(i as f64 / self.rate));
        }
        if self.pos == self.ahead.len() {
            // `count - i` ≥ 1, and i + n ≤ count fits in a u64.
            let n = (self.count - i).min(SAMPLES_BLOCK as u64) as usize;
            let saved = self.sampler.cursor;
            self.ahead.clear();
            self.ahead.resize(n, Sample::default());
            self.pos = 0;
            if self.sampler.fill(i, self.rate, &mut self.ahead).is_err() {
                // Redo this block one at a time from the same warm start: `fill`
                // evolves the cursor as `at` does, so the items are the same.
                // (`fill` fails where `at` does, so any redo window would give
                // these items; the rest of the block keeps a stream of errors from
                // filling the same block again for each of them, at the cost of
                // computing a failing block twice.)
                self.sampler.cursor = saved;
                self.ahead.clear();
                self.single_until = i + n as u64;
                return Some(self.sampler.at(i as f64 / self.rate));
            }
        }
        let sample = self.ahead[self.pos];
        self.pos += 1;
        Some(Ok(sample))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = usize::try_from(self.count - self.next).unwrap_or(usize::MAX);
        (left, Some(left))
    }
}

#[cfg(test)]
mod tests {
    /// `turn_into_limits` against a search over every turn count from −1000 to 1000
    /// (smallest |k| that fits, the positive one of a tie), on random ranges and
    /// windows near and far (up to about 600 turns away), and a window of [22, 28]
    /// rad for the base, which the earlier search (three turns at most) refused.
    #[test]
    fn the_turn_into_the_limits_is_the_nearest_that_fits() {
        let tau = std::f64::consts::TAU;
        let brute = |min: f64, max: f64, lo: f64, hi: f64| {
            (-1000..=1000)
                .map(f64::from)
                .filter(|k| min + k * tau >= lo - 1e-12 && max + k * tau <= hi + 1e-12)
                .min_by(|a, b| a.abs().total_cmp(&b.abs()).then(b.total_cmp(a)))
        };
        assert_eq!(
            turn_into_limits(-0.2783, 1.0304, Some([22.0, 28.0])),
            Some(4.0)
        );
        assert_eq!(
            turn_into_limits(-0.2783, 1.0304, Some([-28.0, -22.0])),
            Some(-4.0)
        );
        assert_eq!(
            turn_into_limits(-0.2783, 1.0304, Some([-3.0, 3.0])),
            Some(0.0)
        );
        assert_eq!(turn_into_limits(-0.2783, 1.0304, Some([0.0, 1.0])), None);
        assert_eq!(turn_into_limits(-0.2783, 1.0304, None), None);
        // A window of exactly one turn: both ends fit; the nearer turn wins.
        assert_eq!(turn_into_limits(0.0, tau, Some([0.0, tau])), Some(0.0));
        let mut next = crate::kinematics::test_util::lcg(0x005e_ed0f_7e11);
        let (mut found, mut none) = (0, 0);
        for n in 0..200_000 {
            let scale = [1.0, 10.0, 100.0, 2000.0][n % 4];
            let min = (2.0 * next() - 1.0) * scale;
            let max = min + next() * [0.5, 3.0, 7.0][n % 3];
            let lo = (2.0 * next() - 1.0) * scale;
            let hi = lo + next() * [1.0, 6.0, 20.0][n % 3];
            let want = brute(min, max, lo, hi);
            assert_eq!(
                turn_into_limits(min, max, Some([lo, hi])),
                want,
                "[{min}, {max}] into [{lo}, {hi}]"
            );
            if want.is_some() {
                found += 1;
            } else {
                none += 1;
            }
        }
        assert!(
            found > 30_000 && none > 30_000,
            "{found} fitted, {none} not"
        );
    }

    use super::*;
    use crate::io::Job;

    /// The bundled examples' jobs.
    fn examples() -> Vec<(std::path::PathBuf, String)> {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
        let mut paths: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        paths.sort();
        assert!(paths.len() >= 11, "{paths:?}");
        paths
            .into_iter()
            .map(|p| {
                let text = std::fs::read_to_string(&p).unwrap();
                (p, text)
            })
            .collect()
    }

    /// Every number of a sample, as bits.
    fn bits(s: &Sample) -> Vec<u64> {
        let (c, j) = (&s.cart, &s.joints);
        let mut v = vec![s.t, s.s, s.sd, s.u];
        for w in [c.p, c.v, c.a, c.j, j.q, j.qd, j.qdd, j.qddd] {
            v.extend([w.x, w.y, w.z]);
        }
        v.into_iter().map(f64::to_bits).collect()
    }

    /// [`Trajectory::reference_lanes`] gives [`Trajectory::reference_at`]'s numbers
    /// to the bit, in the portable lanes and in AVX2's where the CPU has them: at
    /// random parameters, on the table's nodes, at both ends, beyond them, and at
    /// signed zeros, on every bundled example.
    #[test]
    fn the_reference_angles_in_lanes_are_the_scalar_ones() {
        use crate::kinematics::lanes::Portable;
        let mut next = crate::kinematics::test_util::lcg(0x2545_f491_4f6c_dd1d);
        let mut compared = 0;
        for (path, text) in examples() {
            let (traj, _) = Job::from_toml(&text).unwrap().into_trajectory().unwrap();
            let (u0, u1) = traj.domain;
            let nodes = traj.reference.len() - 1;
            let node = |k: usize| u0 + (u1 - u0) * k as f64 / nodes as f64;
            let mut special = vec![
                u0,
                u1,
                u0 - 1.0,
                u1 + 1.0,
                0.0,
                -0.0,
                node(1),
                node(nodes - 1),
            ];
            special.push(f64::from_bits(u0.to_bits() + 1));
            for round in 0..500 {
                let u: [f64; LANES] = std::array::from_fn(|i| match round % 4 {
                    0 => special[(round / 4 + i) % special.len()],
                    1 => node((next() * nodes as f64) as usize),
                    _ => u0 + (u1 - u0) * (1.2 * next() - 0.1),
                });
                let want = u.map(|u| traj.reference_at(u).map(f64::to_bits));
                let lanes = |got: [[f64; LANES]; 3]| {
                    std::array::from_fn::<_, LANES, _>(|i| [0, 1, 2].map(|j| got[j][i].to_bits()))
                };
                let portable = traj.reference_lanes(Portable, Portable.load(u));
                let portable = lanes(portable.map(Portable::store));
                assert_eq!(portable, want, "{path:?} {u:?}");
                #[cfg(target_arch = "x86_64")]
                if let Some(avx2) = crate::kinematics::lanes_avx2::Avx2::detect() {
                    let got = traj.reference_lanes(avx2, avx2.load(u));
                    let got = lanes(got.map(crate::kinematics::lanes_avx2::Avx2::store));
                    assert_eq!(got, want, "{path:?} {u:?}");
                }
                compared += LANES;
            }
        }
        assert!(compared >= 20_000, "{compared}");
    }

    /// [`Trajectory::fill_split`] of `traj` at `rate` over its samples in buffers of
    /// the lengths `lens` (cycled), against a fresh sampler's [`Sampler::fill`] of
    /// each part and against its portable lanes: the same bits, or the same first
    /// error (the first failing part's). The number of samples before the first
    /// error (all of them when none).
    fn split_against_parts(traj: &Trajectory, rate: f64, lens: &[usize]) -> usize {
        let n = traj.sample_count(rate).unwrap() as usize;
        let mut first = 0;
        for &len in lens.iter().cycle() {
            if first >= n {
                break;
            }
            let len = len.min(n - first);
            let mut split = vec![Sample::default(); len];
            let got = traj.fill_split(first as u64, rate, &mut split);
            let mut portable = vec![Sample::default(); len];
            let lanes = crate::kinematics::lanes::Portable;
            let got_portable = traj.fill_split_in(lanes, first as u64, rate, &mut portable);
            let part = len.div_ceil(LANES).max(1);
            let mut want = Ok(());
            for (i, chunk) in split.chunks(part).enumerate() {
                let start = first + i * part;
                let mut fresh = vec![Sample::default(); chunk.len()];
                want = traj.sampler().fill(start as u64, rate, &mut fresh);
                if want.is_err() {
                    break;
                }
                for (k, (x, y)) in chunk.iter().zip(&fresh).enumerate() {
                    assert_eq!(bits(x), bits(y), "sample {}", start + k);
                }
            }
            match (got, got_portable, want) {
                (Ok(()), Ok(()), Ok(())) => {
                    for (k, (x, y)) in split.iter().zip(&portable).enumerate() {
                        assert_eq!(bits(x), bits(y), "portable lanes, sample {}", first + k);
                    }
                }
                (Err(a), Err(p), Err(b)) => {
                    assert_eq!(a.to_string(), b.to_string());
                    assert_eq!(p.to_string(), b.to_string());
                    return first;
                }
                (a, p, b) => panic!("split {a:?}, portable {p:?}, parts {b:?}"),
            }
            first += len;
        }
        n
    }

    /// [`Trajectory::fill_split`] where lanes leave the common route: a composite
    /// whose lines (closed-form u(s)) meet a Bézier (Hermite steps), so that lanes
    /// on either route share steps; a Bézier whose first two control points
    /// coincide (a stationary start, whose samples take the scalar path); and a path
    /// that passes within the singularity guard of the yaw axis, where sampling
    /// fails: the error is the one of the first part that fails. Also where θ2
    /// crosses ±π (a line on the front reach, and a Bézier on the back reach: the
    /// 2π unwrapping of θ1 and θ2 in lanes).
    #[test]
    fn a_split_fill_leaves_the_lanes_as_the_scalar_path_would() {
        let arm = "[arm]\nl1 = 0.30\nl2 = 0.25\n";
        let profile = "[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n";
        let mixed = format!(
            "{arm}[path]\ntype = \"composite\"\n\
             [[path.segments]]\ntype = \"line\"\nfrom = [0.2, 0.2, 0.1]\nto = [0.2, 0.3, 0.1]\n\
             [[path.segments]]\ntype = \"bezier\"\n\
             points = [[0.2, 0.3, 0.1], [0.2, 0.35, 0.1], [0.1, 0.4, 0.15], [0.0, 0.4, 0.1]]\n\
             [[path.segments]]\ntype = \"line\"\nfrom = [0.0, 0.4, 0.1]\nto = [-0.1, 0.4, 0.1]\n\
             {profile}"
        );
        let stationary = format!(
            "{arm}[path]\ntype = \"bezier\"\n\
             points = [[0.2, 0.2, 0.1], [0.2, 0.2, 0.1], [0.1, 0.4, 0.15], [0.0, 0.4, 0.1]]\n\
             {profile}"
        );
        // Passing 0.1 m from the yaw axis, refused by a guard of 0.12 m.
        let near_axis = format!(
            "{arm}[path]\ntype = \"bezier\"\n\
             points = [[-0.2, 0.1, 0.1], [-0.05, 0.1, 0.1], [0.2, 0.1, 0.1]]\n\
             {profile}"
        );
        let across_pi = format!(
            "{arm}[path]\ntype = \"line\"\nfrom = [0.0, 0.03, -0.08]\nto = [0.0, 0.03, -0.16]\n\
             [profile]\ntype = \"trapezoidal\"\nv_max = 0.05\na_max = 0.5\n"
        );
        let back = format!(
            "{arm}elbow = \"up\"\nreach = \"back\"\n[path]\ntype = \"bezier\"\n\
             points = [[0.0, -0.35, 0.10], [0.02, -0.36, -0.05], [0.0, -0.35, -0.40]]\n\
             {profile}"
        );
        for (name, text, fails) in [
            ("mixed", &mixed, false),
            ("stationary", &stationary, false),
            ("near the axis", &near_axis, true),
            ("θ2 across ±π", &across_pi, false),
            ("back reach", &back, false),
        ] {
            let traj = if fails {
                let job = Job::from_toml(text).unwrap();
                let guard = SingularityGuard {
                    min_radius: 0.12,
                    min_elbow: 1e-6,
                };
                Trajectory::new(job.arm, job.branch, job.path, job.profile, guard).unwrap()
            } else {
                Job::from_toml(text).unwrap().into_trajectory().unwrap().0
            };
            let n = traj.sample_count(1000.0).unwrap() as usize;
            assert!(n > 500, "{name}: {n}");
            for len in [4096, 333, 5] {
                let reached = split_against_parts(&traj, 1000.0, &[len]);
                assert_eq!(
                    reached < n,
                    fails,
                    "{name}, buffers of {len}: {reached} of {n}"
                );
            }
            if !fails {
                let q = |s: &Sample| [s.joints.q.x, s.joints.q.y];
                let mut all = vec![Sample::default(); n];
                traj.fill_split(0, 1000.0, &mut all).unwrap();
                let top = all.iter().flat_map(q).fold(0.0, f64::max);
                let crosses = top > std::f64::consts::PI;
                let expected = name.contains('π') || name == "back reach";
                assert_eq!(crosses, expected, "{name}: largest θ1, θ2 {top}");
            }
        }
    }

    /// [`Trajectory::fill_split`] of whole motions in one buffer at 20 kHz (runs of
    /// tens of thousands of samples, over which the Hermite steps' drift reaches
    /// its budget and the steps re-anchor on the table), against fresh fills of the
    /// parts.
    #[test]
    fn a_split_fill_of_long_runs_is_a_fresh_fill_of_each_part() {
        let mut compared = 0;
        for (path, text) in examples() {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if !["06-", "07-", "09-"].iter().any(|p| name.starts_with(p)) {
                continue;
            }
            let (traj, _) = Job::from_toml(&text).unwrap().into_trajectory().unwrap();
            let n = traj.sample_count(20_000.0).unwrap() as usize;
            assert!(n > 40_000, "{name}: {n}");
            compared += split_against_parts(&traj, 20_000.0, &[n]);
        }
        assert!(compared > 150_000, "{compared}");
    }

    /// [`Trajectory::fill_split`] refuses what [`Sampler::fill`] refuses, with its
    /// errors: a rate outside the valid range (0, NaN, ∞, beyond the most), and a
    /// first index whose buffer would run past u64::MAX, before sampling anything.
    #[test]
    fn a_split_fill_refuses_bad_rates_and_index_ranges() {
        let (_, text) = examples().swap_remove(6);
        let (traj, _) = Job::from_toml(&text).unwrap().into_trajectory().unwrap();
        let mut buf = vec![Sample::default(); 8];
        for rate in [
            0.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            2.0 * super::super::MAX_RATE,
        ] {
            let got = traj.fill_split(0, rate, &mut buf).unwrap_err();
            let want = traj.sampler().fill(0, rate, &mut buf).unwrap_err();
            assert!(
                matches!(got, PlanError::InvalidRate { .. }),
                "{rate}: {got}"
            );
            assert_eq!(got.to_string(), want.to_string());
        }
        let untouched = buf.clone();
        let got = traj.fill_split(u64::MAX - 3, 1000.0, &mut buf).unwrap_err();
        let text = got.to_string();
        assert!(
            matches!(
                got,
                PlanError::InvalidOption {
                    field: "first sample index",
                    ..
                }
            ),
            "{text}"
        );
        assert!(text.contains("fits in a u64"), "{text}");
        assert_eq!(buf, untouched, "nothing sampled");
        traj.fill_split(u64::MAX - 8, 1000.0, &mut buf).unwrap();
    }

    /// [`Trajectory::fill_split`] gives, to the bit, a fresh sampler's
    /// [`Sampler::fill`] of each of its four parts (itself checked against
    /// [`Sampler::at_into`] in `tests/planner.rs`), in the AVX2 lanes where the CPU
    /// has them and in the portable lanes, on every bundled example, also
    /// time-scaled at a rate that does not divide a second, for buffers of 4096
    /// samples (a planner chunk) and of lengths that leave the parts unequal or
    /// empty, wherever they start.
    #[test]
    fn a_split_fill_is_a_fresh_fill_of_each_part() {
        let mut compared = 0;
        for (path, text) in examples() {
            for (scale, rate) in [(1.0, 1000.0), (0.61, 997.3)] {
                let (traj, _) = Job::from_toml(&text).unwrap().into_trajectory().unwrap();
                let traj = traj.with_time_scale(scale).unwrap();
                let n = traj.sample_count(rate).unwrap() as usize;
                let lens = [4096, 0, 1, 2, 3, 5, 7, 10, 37, 1023];
                let done = split_against_parts(&traj, rate, &lens);
                assert_eq!(done, n, "{path:?}");
                compared += done;
            }
        }
        assert!(compared > 50_000, "{compared}");
    }

    /// [`Sampler::fill`] (AVX2 lanes where the CPU has them) and its portable lanes
    /// give the same samples to the bit, on every bundled example, also time-scaled
    /// at a rate that does not divide a second, and in buffers that end inside a
    /// four-sample group. (`tests/planner.rs` checks `fill` against `at_into`.)
    #[test]
    fn the_avx2_and_the_portable_lanes_fill_the_same_bits() {
        let mut compared = 0;
        for (path, text) in examples() {
            for (scale, rate) in [(1.0, 250.0), (0.61, 997.3)] {
                let (traj, _) = Job::from_toml(&text).unwrap().into_trajectory().unwrap();
                let traj = traj.with_time_scale(scale).unwrap();
                let n = traj.sample_count(rate).unwrap() as usize;
                let (mut a, mut b) = (traj.sampler(), traj.sampler());
                let mut first = 0;
                while first < n {
                    let len = 203.min(n - first);
                    let mut dispatched = vec![Sample::default(); len];
                    let mut portable = vec![Sample::default(); len];
                    a.fill(first as u64, rate, &mut dispatched).unwrap();
                    b.fill_in(
                        crate::kinematics::lanes::Portable,
                        first as u64,
                        rate,
                        &mut portable,
                    )
                    .unwrap();
                    for (k, (x, y)) in dispatched.iter().zip(&portable).enumerate() {
                        assert_eq!(bits(x), bits(y), "{path:?}, sample {}", first + k);
                    }
                    compared += len;
                    first += len;
                }
            }
        }
        assert!(compared > 20_000, "{compared}");
    }
}
