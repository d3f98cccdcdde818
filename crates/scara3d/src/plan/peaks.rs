//! The extremes of the joint motion between the samples.
//!
//! A pass over samples sees each joint rate |q̇i|, |q̈i|, |q⃛i|, each angle θi and
//! the tool's speed and acceleration only at its instants, so its largest
//! (smallest) value falls short of the motion's by up to about the square of the
//! spacing times the curvature (found on
//! the bundled parametric example: 1e-5 of the jerk at a 3 kHz grid, as much as
//! fitting's margin; 2.6e-3 on a narrow `tanh` step). After a pass, a
//! golden-section search over the sampling interval on either side of each
//! candidate finds the local extreme there; where it is beyond any value seen, that
//! instant is checked too ([`Checker::observe_peak`]). Every value found is one of
//! the motion's own (a sample at some instant), so the search can move an extreme
//! to the motion's but never past it.
//!
//! The candidates. On a pass of at most [`THOROUGH`] samples (the denser grid of a
//! coarse output, and fitting on it) every chunk is scanned as it is made; on a
//! longer pass, each chunk notes where its angles' extremes are, and after the pass,
//! for each magnitude (a joint rate, the tool's speed or acceleration), the chunk
//! holding its largest value and the next (not beside it) where that is within
//! [`TIED`] are sampled again, on the pass's threads, and scanned for it. What is
//! scanned depends
//! on the chunks' figures alone, so the result is the same for any number of
//! threads (found by review: a first version let the workers share the largest
//! rate so far, which made it depend on which chunk finished first). A scan notes, per
//! quantity, each local maximum of the samples by its bound (its value plus a
//! quarter of its second difference, twice what a parabola through the three
//! samples can rise between them), and for the joint rates each interval whose
//! mean rate (the change of the quantity below it over the interval) is above both
//! ends: by the mean value theorem the rate reaches that mean inside, a maximum
//! narrower than the spacing. The largest [`CANDIDATES`] of each kind are kept, and
//! searched around from the largest bound down until the bounds fall below the
//! value found (branch and bound). Found by this session's hunts: a rippled sphere
//! whose |q⃛1| has two maxima 7.9 ms apart (6.4e-5 short when only the largest
//! sample was searched around), two Gaussian bumps (`--fit` on the lower one broke
//! α3 by 1.1e-3), a line with a z ripple whose sharpest |q⃛2| maximum the 1 kHz
//! samples see 0.2% low (2.3e-3 short on a long pass). Where a search lands in a
//! bend of the path faster than a few sampling intervals (a fillet of 1–10 µm
//! crossed at 0.01–0.1 m/s: the joint rates' lobes beside it are narrower than the
//! interval, 2.1–40% short before), the joint rates are scanned on the bend's own
//! time scale ([`around_event`]). The bounds are heuristic:
//! on jobs with hundreds of near-equal maxima the peaks found still differ between
//! rates by up to about 1e-5, and a maximum much narrower than the spacing can be
//! missed (fitting keeps a margin of 1e-4 for that).

use super::{Checker, PlanError, Report, Sample, Trajectory};

/// Most candidates searched around per quantity and pass.
const CANDIDATES: usize = 64;

/// Passes of at most this many samples note every local maximum near the largest
/// (see the module's documentation).
pub(super) const THOROUGH: u64 = 40_000;

/// The quantities searched: |q̇i|, |q̈i|, |q⃛i| (0–8, by derivative then joint),
/// θi (9–11) and −θi (12–14), the tool's speed |ṗ| (15) and acceleration |p̈| (16),
/// each for its largest value.
const QUANTITIES: usize = 17;

/// The magnitudes among the quantities (the joint rates and the tool's), in the
/// order of [`magnitude_peaks`]: those a long pass scans for in the chunks nearest
/// their largest values.
const MAGNITUDES: usize = 11;

/// Quantity `q` of the magnitude `m` (< [`MAGNITUDES`]).
const fn magnitude(m: usize) -> usize {
    if m < 9 { m } else { m + 6 }
}

/// The largest value of each quantity in a report (−min for the −θi).
fn extremes(r: &Report) -> [f64; QUANTITIES] {
    let mut x = [0.0; QUANTITIES];
    for i in 0..3 {
        x[i] = r.peak_omega[i];
        x[3 + i] = r.peak_alpha[i];
        x[6 + i] = r.peak_jerk[i];
        x[9 + i] = r.theta_range[i][1];
        x[12 + i] = -r.theta_range[i][0];
    }
    x[15] = r.peak_speed;
    x[16] = r.peak_acceleration;
    x
}

/// The quantities of one sample.
#[inline(always)]
fn values(s: &Sample) -> [f64; QUANTITIES] {
    // Written out: `from_fn(|q| value(s, q))` with a match per quantity made a
    // long pass's scans of /tmp/short100k.toml 22.0 M instructions, this 15.0 M.
    let j = &s.joints;
    let (q, w, a, k) = (j.q, j.qd, j.qdd, j.qddd);
    [
        w.x.abs(),
        w.y.abs(),
        w.z.abs(),
        a.x.abs(),
        a.y.abs(),
        a.z.abs(),
        k.x.abs(),
        k.y.abs(),
        k.z.abs(),
        q.x,
        q.y,
        q.z,
        -q.x,
        -q.y,
        -q.z,
        s.cart.v.norm(),
        s.cart.a.norm(),
    ]
}

/// For each joint rate q < 9, the signed quantity whose time derivative it is: θi
/// for q̇i, q̇i for q̈i, q̈i for q⃛i.
#[inline(always)]
fn belows(s: &Sample) -> [f64; 9] {
    let j = &s.joints;
    let (q, w, a) = (j.q, j.qd, j.qdd);
    [q.x, q.y, q.z, w.x, w.y, w.z, a.x, a.y, a.z]
}

/// Quantity `q` of one sample: [`values`]`(s)[q]` (tested), one at a time.
#[inline(always)]
fn value(s: &Sample, q: usize) -> f64 {
    let (j, i) = (&s.joints, q % 3);
    match q {
        0..3 => j.qd[i].abs(),
        3..6 => j.qdd[i].abs(),
        6..9 => j.qddd[i].abs(),
        9..12 => j.q[i],
        12..15 => -j.q[i],
        15 => s.cart.v.norm(),
        _ => s.cart.a.norm(),
    }
}

/// Whether quantity `q` is a magnitude, a joint rate's or the tool's (0 throughout
/// means nothing to search for), rather than an angle.
fn is_magnitude(q: usize) -> bool {
    !(9..15).contains(&q)
}

/// The [`CANDIDATES`] largest bounds of one quantity seen so far with their times
/// (bound, s), largest first; of equal bounds the earliest noted first.
#[derive(Clone, Copy, Debug)]
pub(super) struct Top {
    len: usize,
    items: [(f64, f64); CANDIDATES],
}

impl Default for Top {
    fn default() -> Top {
        Top {
            len: 0,
            items: [(0.0, 0.0); CANDIDATES],
        }
    }
}

impl Top {
    #[inline(always)]
    fn insert(&mut self, bound: f64, t: f64) {
        // Most local maxima are below the kept ones: one comparison.
        if self.len == CANDIDATES && bound <= self.items[CANDIDATES - 1].0 {
            return;
        }
        self.insert_slow(bound, t);
    }

    #[inline(never)]
    fn insert_slow(&mut self, bound: f64, t: f64) {
        let at = self.items[..self.len]
            .iter()
            .position(|&(b, _)| bound > b)
            .unwrap_or(self.len);
        if at == CANDIDATES {
            return;
        }
        self.len = (self.len + 1).min(CANDIDATES);
        self.items.copy_within(at..self.len - 1, at + 1);
        self.items[at] = (bound, t);
    }

    fn merge(&mut self, other: &Top) {
        for &(b, t) in &other.items[..other.len] {
            self.insert(b, t);
        }
    }
}

/// The candidates of a chunk, or of a pass: per quantity, the local maxima of the
/// samples by their bounds, and (for the joint rates) the intervals whose mean of
/// the rate, the change of the quantity below it over the interval, is above both
/// ends (by the mean value theorem the rate reaches that mean inside: a peak
/// narrower than the spacing), by that mean. Kept apart, so that the intervals
/// over a corner (a mean as large as the jump over the interval) do not crowd out
/// the local maxima.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Candidates {
    maxima: [Top; QUANTITIES],
    means: [Top; 9],
}

/// Where a pass's workers look for candidates: on a pass of at most [`THOROUGH`]
/// samples every chunk is scanned as it is made; on a longer one a chunk notes
/// only where its angles' extremes are, and the chunks near the largest rates are
/// scanned after the pass ([`PeakSources::rescan`]), so that what is scanned
/// depends on the chunks' figures alone, never on which thread finished first.
pub(super) struct Scan {
    /// Whether the pass searches for extremes at all.
    on: bool,
    thorough: bool,
}

impl Scan {
    /// For a pass of `total` samples that searches for extremes (`on`) or not.
    pub(super) fn new(total: u64, on: bool) -> Scan {
        Scan {
            on,
            thorough: total <= THOROUGH,
        }
    }

    /// For a pass that notes every local maximum whatever its length (the windows
    /// of a refinement, which are not scanned again after their pass).
    pub(super) fn thorough() -> Scan {
        Scan {
            on: true,
            thorough: true,
        }
    }

    /// The candidates of `samples`, a chunk whose checks are `chunk` (none when the
    /// pass does not search).
    pub(super) fn locate(&self, samples: &[Sample], chunk: &Report) -> Candidates {
        let want = extremes(chunk);
        let mut found = Candidates::default();
        if !self.on {
            return found;
        }
        if self.thorough {
            let any = std::array::from_fn(|q| !(is_magnitude(q) && want[q] == 0.0));
            scan(samples, &any, &mut found);
            return found;
        }
        for q in (0..QUANTITIES).filter(|&q| !is_magnitude(q)) {
            // An angle that rises through the chunk has its extreme at the end: one
            // look there instead of a search (unless a plateau ends there).
            let n = samples.len();
            let at = match samples {
                [.., a, b] if value(b, q) == want[q] && value(a, q) != want[q] => Some(n - 1),
                _ => samples.iter().position(|s| value(s, q) == want[q]),
            };
            if let Some(i) = at {
                // Its bound as a scan's (the value plus a quarter of the second
                // difference), which ranks it among the others as the scans' do (with
                // the value itself as its bound, and candidates at their bound's level
                // skipped, θ3's maximum of 04-parametric at 20 kHz stayed 6e-9 rad
                // short in this session).
                let x = want[q];
                let curve = match (i.checked_sub(1), samples.get(i + 1)) {
                    (Some(p), Some(next)) => {
                        (value(&samples[p], q) - 2.0 * x + value(next, q)).abs()
                    }
                    (Some(p), None) => (x - value(&samples[p], q)).abs(),
                    (None, Some(next)) => (x - value(next, q)).abs(),
                    (None, None) => 0.0,
                };
                found.maxima[q].insert(x + 0.25 * curve, samples[i].t);
            }
        }
        found
    }
}

/// Notes in `found` the local maxima of `samples` (the first of a plateau; the
/// ends count) by their bounds, and the intervals by their mean rates, of each
/// quantity `q` with `any[q]`, in one pass.
fn scan(samples: &[Sample], any: &[bool; QUANTITIES], found: &mut Candidates) {
    let (mut prev, mut here) = ([f64::NEG_INFINITY; QUANTITIES], [0.0; QUANTITIES]);
    let mut low = [0.0; 9];
    if let Some(first) = samples.first() {
        (here, low) = (values(first), belows(first));
    }
    for (k, s) in samples.iter().enumerate() {
        let after = samples.get(k + 1);
        let next = after.map_or([f64::NEG_INFINITY; QUANTITIES], values);
        for q in 0..QUANTITIES {
            let (p, x, n) = (prev[q], here[q], next[q]);
            if p < x && x >= n && any[q] {
                let curve = if p.is_finite() && n.is_finite() {
                    (p - 2.0 * x + n).abs()
                } else {
                    (x - p.max(n)).abs()
                };
                found.maxima[q].insert(x + 0.25 * curve, s.t);
            }
        }
        if let Some(a) = after {
            let dt = a.t - s.t;
            let per = 1.0 / dt;
            let high = belows(a);
            for q in 0..9 {
                let mean = (high[q] - low[q]).abs() * per;
                if mean > here[q].max(next[q]) && any[q] {
                    found.means[q].insert(mean, s.t + 0.5 * dt);
                }
            }
            low = high;
        }
        (prev, here) = (here, next);
    }
}

/// Chunks of a long pass sampled again and scanned after it for each magnitude
/// ([`PeakSources::rescan`]): the one whose largest value of it is the pass's, and
/// the next nearest where its largest is within [`TIED`] of the pass's (a maximum
/// of nearly the same height elsewhere, which may be the higher between samples).
const RESCANNED: usize = 2;

/// How far (relative) below a long pass's largest magnitude the largest of a
/// chunk other than the largest's is still scanned for it after the pass.
const TIED: f64 = 1e-3;

/// The largest magnitudes of a chunk's checks (for [`PeakSources::rescan`]), in
/// the order of [`magnitude`].
pub(super) fn magnitude_peaks(chunk: &Report) -> [f64; MAGNITUDES] {
    let x = extremes(chunk);
    std::array::from_fn(|m| x[magnitude(m)])
}

/// The candidates of a pass, gathered as it folds in its chunks and instants.
pub(super) struct PeakSources(Candidates);

impl PeakSources {
    pub(super) fn new() -> PeakSources {
        PeakSources(Candidates::default())
    }

    /// Notes a chunk's candidates ([`SharedPeaks::locate`]).
    pub(super) fn chunk(&mut self, found: &Candidates) {
        for (mine, theirs) in self.0.maxima.iter_mut().zip(&found.maxima) {
            mine.merge(theirs);
        }
        for (mine, theirs) in self.0.means.iter_mut().zip(&found.means) {
            mine.merge(theirs);
        }
    }

    /// After a long pass (not [`Scan`]'s thorough kind), whose chunks of
    /// `chunk_len` samples at `rate` Hz had the largest magnitudes `chunk_peaks`
    /// (in order): samples again, bit for bit, for each magnitude the [`RESCANNED`]
    /// chunks whose largest value of it is nearest (relative) the pass's, where it
    /// is within [`TIED`] of it and not next to one taken, and scans each (on
    /// `threads` threads) for the magnitudes it was chosen for. Per magnitude, so that every one's largest chunk is scanned: a first
    /// version took the 4 chunks nearest in any magnitude, which on a motion whose
    /// magnitudes peak in more than 4 chunks left some unscanned (found by review:
    /// the jerk of `examples/09-bezier-spline.toml` at 20 kHz 4.4e-8 short).
    pub(super) fn rescan(
        &mut self,
        trajectory: &Trajectory,
        scan_kind: &Scan,
        (rate, chunk_len, total): (f64, u64, u64),
        chunk_peaks: &[[f64; MAGNITUDES]],
        switches: &[f64],
        threads: usize,
    ) -> Result<(), PlanError> {
        if scan_kind.thorough || !scan_kind.on {
            return Ok(());
        }
        let mut largest = [0.0f64; MAGNITUDES];
        for p in chunk_peaks {
            for (l, &v) in largest.iter_mut().zip(p) {
                *l = l.max(v);
            }
        }
        // For each chunk, the magnitudes it is scanned for.
        let mut chosen = vec![[false; QUANTITIES]; chunk_peaks.len()];
        let mut order: Vec<usize> = Vec::with_capacity(chunk_peaks.len());
        for m in (0..MAGNITUDES).filter(|&m| largest[m] > 0.0) {
            order.clear();
            order.extend(
                (0..chunk_peaks.len()).filter(|&k| chunk_peaks[k][m] >= (1.0 - TIED) * largest[m]),
            );
            // Nearest first, then the earlier chunk.
            order.sort_by(|&a, &b| {
                chunk_peaks[b][m]
                    .total_cmp(&chunk_peaks[a][m])
                    .then(a.cmp(&b))
            });
            // The next ones only where not next to one taken: a maximum at the
            // boundary of two chunks is one maximum, which the search around the
            // first's candidates reaches across it.
            let mut taken: Vec<usize> = Vec::with_capacity(RESCANNED);
            for &k in &order {
                if taken.len() == RESCANNED {
                    break;
                }
                if taken.iter().all(|&t| t.abs_diff(k) > 1) {
                    taken.push(k);
                    chosen[k][magnitude(m)] = true;
                }
            }
        }
        // The chunks holding a switch time of the profile, for every magnitude: a
        // ramp of the profile shorter than the sampling interval puts a peak there
        // that no sample shows, while near-equal maxima elsewhere (a long cruise
        // round a circle) hold the largest sampled values (found by review: |α2|
        // of a 20,502 s circle with an s-curve, 0.2327 at its start, read 0.2263 at
        // 11-15 Hz, under a 0.23 limit).
        for &t in switches {
            let k = ((t * rate).max(0.0) / chunk_len as f64) as usize;
            if let Some(any) = chosen.get_mut(k.min(chunk_peaks.len().saturating_sub(1))) {
                for m in 0..MAGNITUDES {
                    any[magnitude(m)] = true;
                }
            }
        }
        let work: Vec<(usize, &[bool; QUANTITIES])> = chosen
            .iter()
            .enumerate()
            .filter(|(_, any)| any.contains(&true))
            .collect();
        // The chunks on `threads` threads, each scanned alone; their candidates are
        // noted in chunk order (the same for any number of threads).
        // One buffer per thread, reused for its chunks.
        let rescan_one = |&(k, any): &(usize, &[bool; QUANTITIES]), buffer: &mut Vec<Sample>| {
            let first = k as u64 * chunk_len;
            buffer.clear();
            buffer.resize(chunk_len.min(total - first) as usize, Sample::default());
            // As the pass sampled the chunk (`process_chunk`): the same bits.
            trajectory.fill_split(first, rate, buffer)?;
            let mut found = Box::new(Candidates::default());
            scan(buffer, any, &mut found);
            Ok::<_, PlanError>(found)
        };
        let threads = threads.clamp(1, work.len().max(1));
        let mut found: Vec<Option<Result<Box<Candidates>, PlanError>>> =
            work.iter().map(|_| None).collect();
        std::thread::scope(|scope| {
            let handles: Vec<_> = (0..threads)
                .map(|w| {
                    let (work, rescan_one) = (&work, &rescan_one);
                    scope.spawn(move || {
                        let mut buffer = Vec::new();
                        (w..work.len())
                            .step_by(threads)
                            .map(|i| (i, rescan_one(&work[i], &mut buffer)))
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            for h in handles {
                // A panic in a scan is the planner's bug: passed on as one.
                for (i, r) in h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)) {
                    found[i] = Some(r);
                }
            }
        });
        for r in found.into_iter().flatten() {
            self.chunk(&*r?);
        }
        Ok(())
    }

    /// Notes the two sides of an instant.
    pub(super) fn instant(&mut self, sides: [&Sample; 2]) {
        for side in sides {
            for (q, (top, v)) in self.0.maxima.iter_mut().zip(values(side)).enumerate() {
                if !(is_magnitude(q) && v == 0.0) {
                    top.insert(v, side.t);
                }
            }
        }
    }

    /// Searches `h` s (the sampling interval) on either side of each candidate whose
    /// bound reaches its quantity's largest sampled value (in `checker`) for a
    /// larger value, and checks the instant of each one beyond all seen with
    /// `checker` ([`Checker::observe_peak`]).
    pub(super) fn refine(
        &self,
        trajectory: &Trajectory,
        checker: &mut Checker,
        h: f64,
    ) -> Result<(), PlanError> {
        // Largest bound first, until the bounds fall below the value found so far
        // (branch and bound: each bound is about twice what its maximum can rise
        // above its samples). Of the candidates whose bound is the value found to
        // rounding (the value itself: the largest sample, a side of an instant) one
        // is searched: after a search there that finds nothing higher, the others
        // are a plateau's (the tool's speed while cruising made 64 such candidates,
        // each searched in vain), while skipping the first lost the peak beside an
        // instant (07-spline's |α2| 1.9e-9 short at 7 Hz, found in this session).
        let tops = self.0.maxima.iter().enumerate();
        let mut events = Vec::new();
        for (q, top) in tops.chain(self.0.means.iter().enumerate()) {
            let mut fruitless = false;
            for &(bound, t) in &top.items[..top.len] {
                let found = extremes(checker.report())[q];
                let level = bound <= found + ROUNDING * found.abs();
                if bound < found || (level && fruitless) {
                    break;
                }
                let best = peak_near(trajectory, t, h, |s| value(s, q))?;
                fruitless = level && best.is_none_or(|b| value(&b, q) <= found);
                if let Some(best) = best {
                    // A bend faster than the sampling resolves (once per bend).
                    let known = |e: &Sample| (e.t - best.t).abs() <= EVENT_SPAN * bend_time(e) + h;
                    if bend_time(&best) < EVENT * h && !events.iter().any(known) {
                        events.push(best);
                    }
                    if value(&best, q) > extremes(checker.report())[q] {
                        checker.observe_peak(&best);
                    }
                }
            }
        }
        for event in &events {
            around_event(trajectory, checker, event)?;
        }
        Ok(())
    }
}

/// The bend time ([`bend_time`]) below which, in sampling intervals, an instant
/// found by a search lies in a bend that the sampling does not resolve
/// ([`around_event`]): the joint jerks' lobes beside a bend are several times
/// narrower than the bend.
pub(super) const EVENT: f64 = 4.0;

/// The time the tool takes to turn by a radian at `s`: |ṗ|² / |ṗ × p̈| = 1/(|ṗ| κ)
/// (s), +∞ on a straight stretch or at rest.
pub(super) fn bend_time(s: &Sample) -> f64 {
    let (v, a) = (s.cart.v, s.cart.a);
    let turn = v.cross(&a).norm();
    if turn > 0.0 {
        v.norm_squared() / turn
    } else {
        f64::INFINITY
    }
}

/// The span of [`around_event`]'s scan on either side of the event, in units of its
/// [`bend_time`].
pub(super) const EVENT_SPAN: f64 = 8.0;

/// The instants of [`around_event`]'s scan.
const EVENT_PROBES: usize = 129;

/// Searches the joint rates around `event`, an instant found by a search where the
/// path bends faster than the sampling resolves: its [`bend_time`] (a bend of
/// radius r crossed at speed v takes r/v) is below [`EVENT`] sampling intervals.
/// The joint rates' own peaks there sit beside the bend's centre, in lobes
/// narrower than the sampling interval that a search over that interval does not
/// look into (found by the ninth session's hunt: a 1 µm fillet crossed at 0.1 m/s,
/// whose |α3| peaks 40% above what the searches found at 1 kHz, and a 10 µm one at
/// 0.01 m/s, whose |q⃛1| peaks 2.1% above at 1–2 kHz). So each joint rate is
/// scanned over ±[`EVENT_SPAN`] bend times at [`EVENT_PROBES`] instants, and
/// searched around its largest; a value beyond all seen is checked.
fn around_event(
    trajectory: &Trajectory,
    checker: &mut Checker,
    event: &Sample,
) -> Result<(), PlanError> {
    let scale = bend_time(event);
    if !(scale.is_finite() && scale > 0.0) {
        return Ok(());
    }
    let end = trajectory.duration();
    let lo = (event.t - EVENT_SPAN * scale).max(0.0);
    let hi = (event.t + EVENT_SPAN * scale).min(end);
    let step = (hi - lo) / (EVENT_PROBES - 1) as f64;
    let mut probes = Vec::with_capacity(EVENT_PROBES);
    for k in 0..EVENT_PROBES {
        match trajectory.sample(lo + k as f64 * step) {
            Ok(s) => probes.push(s),
            Err(PlanError::StationaryParameter { .. }) => {}
            Err(e) => return Err(e),
        }
    }
    for q in 0..9 {
        let top = probes
            .iter()
            .reduce(|a, b| if value(b, q) > value(a, q) { b } else { a });
        let Some(top) = top else {
            continue;
        };
        let best = peak_near(trajectory, top.t, step, |s| value(s, q))?;
        if let Some(best) = best
            && value(&best, q) > extremes(checker.report())[q]
        {
            checker.observe_peak(&best);
        }
    }
    Ok(())
}

/// How far (relative) a candidate's bound must rise above the value found for a
/// search around it: beyond a few roundings of the samples' values.
const ROUNDING: f64 = 1e-14;

/// Golden-section steps of [`peak_near`]: the bracket shrinks by 0.618 a step, so
/// 2h to below 1e-9 of it in 44.
const SEARCH_STEPS: usize = 44;

/// The sample with the largest `f` seen (if any) by a golden-section search for a maximum of
/// `f` over [t0 − h, t0 + h] (within the motion), t0 included. An instant where
/// the motion cannot be sampled because the path's parameter rests there (just
/// after a start on a Bézier's repeated first control point, where the output's
/// samples do not fall either) counts as no value; any other failure is the
/// motion's and is returned.
fn peak_near(
    trajectory: &Trajectory,
    t0: f64,
    h: f64,
    f: impl Fn(&Sample) -> f64,
) -> Result<Option<Sample>, PlanError> {
    const G: f64 = 0.618_033_988_749_894_8; // (√5 − 1) / 2
    let end = trajectory.duration();
    let probe = |t: f64| match trajectory.sample(t) {
        Ok(s) => Ok(Some(s)),
        Err(PlanError::StationaryParameter { .. }) => Ok(None),
        Err(e) => Err(e),
    };
    let value = |s: &Option<Sample>| s.as_ref().map_or(f64::NEG_INFINITY, &f);
    let (mut lo, mut hi) = ((t0 - h).max(0.0), (t0 + h).min(end));
    let mut best = probe(t0.clamp(0.0, end))?;
    let (mut c, mut d) = (hi - G * (hi - lo), lo + G * (hi - lo));
    let (mut sc, mut sd) = (probe(c)?, probe(d)?);
    for _ in 0..SEARCH_STEPS {
        for s in [&sc, &sd] {
            if value(s) > value(&best) {
                best = *s;
            }
        }
        if value(&sc) >= value(&sd) {
            (hi, d, sd) = (d, c, sc);
            c = hi - G * (hi - lo);
            sc = probe(c)?;
        } else {
            (lo, c, sc) = (c, d, sd);
            d = lo + G * (hi - lo);
            sd = probe(d)?;
        }
    }
    for s in [&sc, &sd] {
        if value(s) > value(&best) {
            best = *s;
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    /// `values` (written out for the scans) and `value` (one quantity, for the
    /// probes) map the same quantities, each checked against its definition.
    #[test]
    fn values_and_value_agree_with_the_definitions() {
        let mut s = Sample::default();
        s.joints.q = Vec3::new(0.1, -0.2, 0.3);
        s.joints.qd = Vec3::new(-1.0, 2.0, -3.0);
        s.joints.qdd = Vec3::new(4.0, -5.0, 6.0);
        s.joints.qddd = Vec3::new(-7.0, 8.0, -9.0);
        s.cart.v = Vec3::new(3.0, 4.0, 0.0);
        s.cart.a = Vec3::new(0.0, 6.0, 8.0);
        let want = [
            1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 0.1, -0.2, 0.3, -0.1, 0.2, -0.3, 5.0, 10.0,
        ];
        let all = values(&s);
        for q in 0..QUANTITIES {
            assert_eq!(all[q], want[q], "{q}");
            assert_eq!(value(&s, q), want[q], "{q}");
        }
        let mags: Vec<usize> = (0..MAGNITUDES).map(magnitude).collect();
        let expected: Vec<usize> = (0..QUANTITIES).filter(|&q| is_magnitude(q)).collect();
        assert_eq!(mags, expected);
    }
}
