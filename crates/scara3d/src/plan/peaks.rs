//! The peaks of the joint rates between the samples.
//!
//! A pass over samples sees each |q̇i|, |q̈i|, |q⃛i| only at its instants, so its
//! largest value falls short of the motion's by up to about the square of the
//! spacing times the rate's curvature (found on the bundled parametric example:
//! 1e-5 of the jerk at a 3 kHz grid, as much as fitting's margin). The worker
//! threads note where each chunk's largest values are (only those that may be the
//! pass's largest); after the pass a golden-section search over the sampling
//! interval on either side of each of the nine largest finds the local maximum
//! there, and where it is larger, that instant is checked too
//! ([`Checker::observe_peak`]). Every value
//! found is one of the motion's own (a sample at some instant), so the search can
//! raise a peak to the motion's but never past it.

use super::{Checker, PlanError, Report, Sample, Trajectory};
use std::sync::atomic::{AtomicU64, Ordering};

/// |q̇i|, |q̈i|, |q⃛i| of a report's peaks, by derivative then joint.
fn peaks(r: &Report) -> [[f64; 3]; 3] {
    [r.peak_omega, r.peak_alpha, r.peak_jerk]
}

/// |q̇i|, |q̈i|, |q⃛i| of one sample, by derivative then joint.
fn rates(s: &Sample) -> [[f64; 3]; 3] {
    let j = &s.joints;
    [j.qd, j.qdd, j.qddd].map(|v| [v.x.abs(), v.y.abs(), v.z.abs()])
}

/// The largest value of each joint rate over the chunks of a pass finished so far
/// (the bits of a non-negative double, which order as the values do), shared by
/// the worker threads so that a chunk looks for the place of its own largest
/// values only where they may be the pass's.
pub(super) struct SharedPeaks([[AtomicU64; 3]; 3]);

impl SharedPeaks {
    pub(super) fn new() -> SharedPeaks {
        SharedPeaks(Default::default())
    }

    /// The time of the first sample of `samples` with each of `chunk`'s largest
    /// values (its checks), for each value not below the largest of the chunks
    /// finished so far (which it then becomes); `None` for the others.
    pub(super) fn locate(&self, samples: &[Sample], chunk: &Report) -> [[Option<f64>; 3]; 3] {
        let want = peaks(chunk);
        let mut at = [[None; 3]; 3];
        for d in 0..3 {
            for i in 0..3 {
                let v = want[d][i];
                if v > 0.0 && v.to_bits() >= self.0[d][i].fetch_max(v.to_bits(), Ordering::Relaxed)
                {
                    at[d][i] = samples.iter().find(|s| rates(s)[d][i] == v).map(|s| s.t);
                }
            }
        }
        at
    }
}

/// The time of each joint rate's largest value in a pass, kept as the pass folds in
/// its chunks (in time order) and instants; `None` while that rate is zero.
pub(super) struct PeakSources([[Option<f64>; 3]; 3]);

impl PeakSources {
    pub(super) fn new() -> PeakSources {
        PeakSources([[None; 3]; 3])
    }

    /// Notes a chunk, whose checks are `chunk` and the places of whose largest
    /// values are `at` ([`SharedPeaks::locate`]), before it is merged into
    /// `current` (ties keep the earlier place, as the merge keeps the earlier value).
    pub(super) fn chunk(&mut self, current: &Report, chunk: &Report, at: &[[Option<f64>; 3]; 3]) {
        let (now, new) = (peaks(current), peaks(chunk));
        for d in 0..3 {
            for i in 0..3 {
                if new[d][i] > now[d][i] {
                    self.0[d][i] = at[d][i];
                }
            }
        }
    }

    /// Notes the two sides of an instant before `current` observes them.
    pub(super) fn instant(&mut self, current: &Report, sides: [&Sample; 2]) {
        let mut now = peaks(current);
        for side in sides {
            let v = rates(side);
            for d in 0..3 {
                for i in 0..3 {
                    if v[d][i] > now[d][i] {
                        now[d][i] = v[d][i];
                        self.0[d][i] = Some(side.t);
                    }
                }
            }
        }
    }

    /// Searches `h` s (the sampling interval) on either side of each largest
    /// sampled value for a larger one, and checks the instant of each larger one
    /// found with `checker` ([`Checker::observe_peak`]).
    pub(super) fn refine(
        &self,
        trajectory: &Trajectory,
        checker: &mut Checker,
        h: f64,
    ) -> Result<(), PlanError> {
        for (d, times) in self.0.iter().enumerate() {
            for (i, &t) in times.iter().enumerate() {
                let Some(t) = t else { continue };
                let best = peak_near(trajectory, t, h, |s| rates(s)[d][i])?;
                if rates(&best)[d][i] > peaks(checker.report())[d][i] {
                    checker.observe_peak(&best);
                }
            }
        }
        Ok(())
    }
}
/// Golden-section steps of [`peak_near`]: the bracket shrinks by 0.618 a step, so
/// 2h to below 1e-9 of it in 44.
const SEARCH_STEPS: usize = 44;

/// The sample with the largest `f` seen by a golden-section search for a maximum of
/// `f` over [t0 − h, t0 + h] (within the motion), t0 included.
fn peak_near(
    trajectory: &Trajectory,
    t0: f64,
    h: f64,
    f: impl Fn(&Sample) -> f64,
) -> Result<Sample, PlanError> {
    const G: f64 = 0.618_033_988_749_894_8; // (√5 − 1) / 2
    let end = trajectory.duration();
    let (mut lo, mut hi) = ((t0 - h).max(0.0), (t0 + h).min(end));
    let mut best = trajectory.sample(t0.clamp(0.0, end))?;
    let (mut c, mut d) = (hi - G * (hi - lo), lo + G * (hi - lo));
    let (mut sc, mut sd) = (trajectory.sample(c)?, trajectory.sample(d)?);
    for _ in 0..SEARCH_STEPS {
        for s in [&sc, &sd] {
            if f(s) > f(&best) {
                best = *s;
            }
        }
        if f(&sc) >= f(&sd) {
            (hi, d, sd) = (d, c, sc);
            c = hi - G * (hi - lo);
            sc = trajectory.sample(c)?;
        } else {
            (lo, c, sc) = (c, d, sd);
            d = lo + G * (hi - lo);
            sd = trajectory.sample(d)?;
        }
    }
    for s in [&sc, &sd] {
        if f(s) > f(&best) {
            best = *s;
        }
    }
    Ok(best)
}
