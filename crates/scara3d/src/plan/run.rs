//! One planning run: optional fitting to the joint limits, then a final pass that
//! streams every sample to a sink while checking it.

use super::check::push_flagged;
use super::peaks::{Candidates, PeakSources, Scan, magnitude_peaks};
use super::{Checker, PlanError, Report, Sample, SingularityThresholds, Trajectory};
use crate::io::IoError;
use std::sync::Arc;

/// Default sampling rate, Hz.
pub const DEFAULT_RATE: f64 = 1000.0;

/// Lowest sampling rate accepted, Hz (one sample per 11.6 days); below it the time
/// of the second sample, 1/rate, can overflow to infinity.
pub const MIN_RATE: f64 = 1e-6;

/// Highest sampling rate accepted, Hz.
pub const MAX_RATE: f64 = 1e7;

/// Default largest number of samples one run may produce (about 5.5 hours at 1 kHz);
/// more must be asked for explicitly with [`RunOptions::max_samples`].
pub const DEFAULT_MAX_SAMPLES: u64 = 20_000_000;

/// Fewest instants the checks (and the fitting) sample over the motion: an output
/// with fewer samples is also checked on a grid a whole multiple of its rate denser
/// ([`check_rate`]), so that what happens between its samples (a peak, a corner)
/// is found too. The extremes of the joint rates and angles are then searched for
/// between the grid's instants (`peaks.rs`).
pub const CHECK_INSTANTS: u64 = 20_000;

/// How far below the limits (relative) fitting aims. The peaks it scales by are
/// searched for between the grid's instants around the candidates (`peaks.rs`),
/// but the candidates are chosen by heuristic bounds: on the hunts' adversarial
/// jobs (hundreds of near-equal maxima) the peaks found still differ between rates
/// by up to about 1e-5, and a maximum narrower than the grid's spacing can be
/// missed by more (2.3e-3 on one).
const FIT_MARGIN: f64 = 1e-4;

/// Most passes the fitting may take before it gives up.
const MAX_FIT_PASSES: u32 = 12;

/// How to run a plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    /// Sampling rate, Hz (> 0). Default 1000.
    pub rate: f64,
    /// Refuse, before any work, a run of more samples than this. Default 20 million.
    pub max_samples: u64,
    /// Slow the profile uniformly to the fastest one that keeps every joint velocity,
    /// acceleration and jerk within its limit.
    pub fit_joint_limits: bool,
    /// Nearness to a singularity that the checks report.
    pub thresholds: SingularityThresholds,
    /// Worker threads for sampling, checking and encoding; 0 = one per available
    /// core; at most 32 are started. The output does not depend on it: chunks are
    /// cut at fixed sample indices and handed on in time order.
    pub threads: usize,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            rate: DEFAULT_RATE,
            max_samples: DEFAULT_MAX_SAMPLES,
            fit_joint_limits: false,
            thresholds: SingularityThresholds::default(),
            threads: 0,
        }
    }
}

/// The first singularity threshold of `t` out of its range, as (its job key, its
/// value, what is valid); the one rule of the job file and of
/// [`RunOptions::validate`]. The radius is a finite distance ≥ 0; the elbow's a
/// threshold on |sin(θ2 − θ1)|, which is at most 1, so in [0, 1): 1 or more would
/// refuse every pose (found by review: 5 was accepted, and every sample broke it).
pub(crate) fn invalid_threshold(
    t: &SingularityThresholds,
) -> Option<(&'static str, f64, &'static str)> {
    if !(t.radius.is_finite() && t.radius >= 0.0) {
        return Some((
            "checks.singularity_radius",
            t.radius,
            "a finite number >= 0",
        ));
    }
    if !(t.elbow >= 0.0 && t.elbow < 1.0) {
        return Some((
            "checks.singularity_elbow",
            t.elbow,
            "a number in [0, 1) (a threshold on |sin(theta2 - theta1)|, which is at most 1)",
        ));
    }
    None
}

/// [`PlanError::InvalidRate`] unless `rate` lies in [[`MIN_RATE`], [`MAX_RATE`]]
/// Hz: the one rule of the run's options, of [`Trajectory::sample_count`] and of
/// [`crate::plan::Sampler::fill`].
pub(crate) fn valid_rate(rate: f64) -> Result<(), PlanError> {
    if (MIN_RATE..=MAX_RATE).contains(&rate) {
        Ok(())
    } else {
        Err(PlanError::InvalidRate { value: rate })
    }
}

impl RunOptions {
    /// Checks the options: rate in [[`MIN_RATE`], [`MAX_RATE`]] Hz, thresholds
    /// non-negative, the elbow's below 1.
    pub fn validate(&self) -> Result<(), PlanError> {
        valid_rate(self.rate)?;
        if let Some((field, value, valid)) = invalid_threshold(&self.thresholds) {
            return Err(PlanError::InvalidOption {
                field,
                value,
                valid,
            });
        }
        Ok(())
    }
}

/// What a run produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The checks of the final pass.
    pub report: Report,
    /// Path length, m.
    pub length: f64,
    /// Duration of the final motion, s.
    pub duration: f64,
    /// Samples of the final pass.
    pub samples: u64,
    /// The time scale of the final motion (1 = the profile as given; < 1 = slowed
    /// down by fitting).
    pub time_scale: f64,
    /// Passes over the samples that fitting needed (0 without fitting).
    pub fit_passes: u32,
}

/// Slows `trajectory` uniformly until every joint velocity, acceleration and jerk
/// holds its limit at every sample at `options.rate`, and on a grid of at least
/// 20,000 instants over the motion (when
/// `options.fit_joint_limits`; otherwise returns it unchanged with 0 passes).
///
/// Slowing by λ scales joint velocities by λ, accelerations by λ² and jerks by λ³
/// exactly (q̇ = J⁻¹C'u̇ is linear in the path speed, q̈ and q⃛ are homogeneous of
/// degree 2 and 3 in it), so one pass gives the exact factor for the sampled
/// peaks; further passes only absorb the shift of the sampling instants.
/// Returns the slowed trajectory and the passes made. A position-limit or
/// singularity violation cannot be cured by slowing down and is left to the checks.
pub fn fit(
    mut trajectory: Trajectory,
    options: &RunOptions,
) -> Result<(Trajectory, u32), PlanError> {
    options.validate()?;
    let mut passes = 0;
    if !options.fit_joint_limits {
        return Ok((trajectory, 0));
    }
    loop {
        guard_count(&trajectory, options)?;
        // Peaks between the output samples count too: fit on the grid of at least
        // CHECK_INSTANTS instants that the checks use, denser than a coarse output.
        let dense = RunOptions {
            rate: check_rate(&trajectory, options)?,
            ..*options
        };
        let mut report = check_only(&trajectory, options, dense.rate)?;
        let last = Wants::of(std::slice::from_ref(&report));
        refine(&trajectory, options, dense.rate, last, &mut report)?;
        passes += 1;
        let f = report.fit_factor(trajectory.limits());
        if f >= 1.0 {
            return Ok((trajectory, passes));
        }
        if passes >= MAX_FIT_PASSES {
            return Err(PlanError::FitFailed {
                passes,
                scale: trajectory.time_scale(),
            });
        }
        // A sliver (FIT_MARGIN) below the exact factor of the peaks found: a second
        // local maximum nearly as high may lie elsewhere, and the slower motion is
        // sampled at other instants.
        let scale = trajectory.time_scale() * f * (1.0 - FIT_MARGIN);
        trajectory = trajectory.with_time_scale(scale)?;
    }
}

/// Receives each chunk of samples, in time order, with its encoding.
pub type Sink<'a> = dyn FnMut(&[Sample], &[u8]) -> Result<(), PlanError> + 'a;

/// Turns a chunk of samples into output bytes: `(index of the first sample, the
/// samples, the buffer to append to)`. Called from worker threads.
pub type Encoder<'a> = &'a (dyn Fn(u64, &[Sample], &mut Vec<u8>) -> Result<(), IoError> + Sync);

/// Samples `trajectory` at `options.rate`, checks every sample, and hands the
/// samples to `sink` in time order, chunk by chunk, with their encoding by
/// `encoder` (empty bytes without one). Sampling, checking and encoding run on
/// `options.threads` worker threads; `sink` and `progress(done, total)` run on the
/// calling thread. Refuses, before any work, a run of more than
/// `options.max_samples` samples. Memory stays bounded by a few chunks per thread,
/// however long the motion.
pub fn run(
    trajectory: &Trajectory,
    options: &RunOptions,
    encoder: Option<Encoder<'_>>,
    sink: &mut Sink<'_>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Outcome, PlanError> {
    options.validate()?;
    guard_count(trajectory, options)?;
    // A coarse output is checked between its samples too, on a denser grid (where
    // the peaks are searched for between its instants).
    let rate = check_rate(trajectory, options)?;
    let coarse = rate > options.rate;
    let mut report = check_pass(trajectory, options, encoder, sink, progress, !coarse)?;
    let last = if coarse {
        let dense = check_only(trajectory, options, rate)?;
        let wants = Wants::of(std::slice::from_ref(&dense));
        report.absorb_dense(dense);
        wants
    } else {
        Wants::of(std::slice::from_ref(&report))
    };
    refine(trajectory, options, rate, last, &mut report)?;
    report.drop_explained_rate_changes();
    Ok(Outcome {
        length: trajectory.length(),
        duration: trajectory.duration(),
        samples: report.samples,
        time_scale: trajectory.time_scale(),
        fit_passes: 0,
        report,
    })
}

/// How many times denser each grid of [`refine`] is than the one before.
const REFINE: f64 = 4.0;

/// Most grids [`refine`] adds (the last REFINE³ = 64 times denser than the first):
/// an undeclared acceleration step (a curvature step hidden in a formula) is
/// unresolved on every grid, and is reported after these.
const MAX_REFINEMENTS: u32 = 3;

/// A pass that only checks (no output), searching for the peaks between its
/// instants, at `rate` (Hz).
fn check_only(
    trajectory: &Trajectory,
    options: &RunOptions,
    rate: f64,
) -> Result<Report, PlanError> {
    let grid = RunOptions { rate, ..*options };
    check_pass(
        trajectory,
        &grid,
        None,
        &mut |_, _| Ok(()),
        &mut |_, _| {},
        true,
    )
}

/// What a pass's report asks of [`refine`].
#[derive(Clone)]
struct Wants {
    /// [`Report::unresolved`].
    unresolved: bool,
    /// [`Report::wants_denser`].
    denser: bool,
    /// Where to check again ([`Report::flagged`]; `None`: everywhere).
    flagged: Option<Vec<[f64; 3]>>,
}

impl Wants {
    /// What the reports of one refinement (in time order) ask, together.
    fn of(reports: &[Report]) -> Wants {
        let mut flagged = Some(Vec::new());
        for r in reports {
            flagged = match (flagged, &r.flagged) {
                (Some(mut all), Some(more)) => more
                    .iter()
                    .all(|&w| push_flagged(&mut all, w))
                    .then_some(all),
                _ => None,
            };
        }
        Wants {
            unresolved: reports.iter().any(Report::unresolved),
            denser: reports.iter().any(Report::wants_denser),
            flagged,
        }
    }
}

/// Checks `trajectory` again on grids [`REFINE`], REFINE², … times denser than
/// `rate` (Hz, the grid of the last pass, whose report wanted `last`) while its
/// instants do not resolve the motion ([`Report::unresolved`]), and once where they
/// only step ([`Report::wants_denser`]: a motion faster than the sampling also
/// makes steps, and a real step is seen again on the denser grid). Each denser grid
/// covers the stretches the last one flagged, each widened by [`WINDOW`] of its
/// intervals on either side ([`check_windows`]); the whole motion, on the worker
/// threads, when the stretches were too many (more than `MAX_FLAGGED`) or would
/// take half its instants. Each pass is folded into `report`, whose records of
/// those kinds it supersedes ([`Report::supersede`]). Stops at the first grid that
/// resolves the motion, after [`MAX_REFINEMENTS`] grids, above [`MAX_RATE`], or
/// before a grid of more than max(`options.max_samples`, [`DEFAULT_MAX_SAMPLES`])
/// instants: the last grid's records then stay, saying that the peaks there are
/// not certified.
fn refine(
    trajectory: &Trajectory,
    options: &RunOptions,
    mut rate: f64,
    mut last: Wants,
    report: &mut Report,
) -> Result<(), PlanError> {
    let most = options.max_samples.max(DEFAULT_MAX_SAMPLES);
    // Made when a window is first checked (its bends are sampled).
    let mut instants = None;
    for k in 0..MAX_REFINEMENTS {
        if !(last.unresolved || (last.denser && k == 0)) {
            break;
        }
        let next = rate * REFINE;
        if !next.is_finite() || next > MAX_RATE {
            break;
        }
        let whole = trajectory.sample_count(next)?;
        let spans = last
            .flagged
            .as_ref()
            .map(|f| windows(f, trajectory.duration()));
        let instants_of = |w: &[f64; 2]| (w[1] - w[0]) * next + 2.0;
        let in_windows = spans
            .as_ref()
            .map(|w| w.iter().map(instants_of).sum::<f64>());
        let passes = match (spans, in_windows) {
            (Some(w), Some(n)) if n < 0.5 * whole as f64 && n <= most as f64 => {
                let instants = instants.get_or_insert_with(|| Instants::of(trajectory, true));
                check_windows(trajectory, options, instants, next, &w)?
            }
            _ if whole <= most => vec![check_only(trajectory, options, next)?],
            _ => break,
        };
        last = Wants::of(&passes);
        report.supersede(&passes);
        for pass in passes {
            report.absorb_dense(pass);
        }
        rate = next;
    }
    Ok(())
}

/// How many intervals of the grid before a refinement a window of [`refine`]
/// reaches beyond each flagged stretch.
const WINDOW: f64 = 2.0;

/// The windows (s, increasing, disjoint) around the `flagged` stretches
/// ([`Report::flagged`]): each widened by [`WINDOW`] of its grid's intervals on
/// either side, clipped to [0, `end`], overlapping ones joined.
fn windows(flagged: &[[f64; 3]], end: f64) -> Vec<[f64; 2]> {
    let mut joined: Vec<[f64; 2]> = Vec::with_capacity(flagged.len());
    for &[a, b, h] in flagged {
        let w = [(a - WINDOW * h).max(0.0), (b + WINDOW * h).min(end)];
        match joined.last_mut() {
            Some(last) if w[0] <= last[1] => last[1] = last[1].max(w[1]),
            _ => joined.push(w),
        }
    }
    joined
}

/// A pass that only checks, over the `windows` [t0, t1] (s, increasing) of the
/// motion on the grid of `rate` (Hz): in each, the grid's instants from the last at
/// or before t0 to the first at or after t1, checked as a pass's (the steps and
/// resolution between them tested) and noted for the search of the extremes
/// between them, which then runs once for all the windows (the instants where the
/// motion may change abruptly are the whole pass's to check). The reports of the
/// windows in order, then the search's. On the calling thread, chunk by chunk.
fn check_windows(
    trajectory: &Trajectory,
    options: &RunOptions,
    instants: &Instants,
    rate: f64,
    windows: &[[f64; 2]],
) -> Result<Vec<Report>, PlanError> {
    let grid = RunOptions { rate, ..*options };
    let total = trajectory.sample_count(rate)?;
    let scan = Scan::thorough();
    let mut sources = PeakSources::new();
    let mut samples = Vec::new();
    let mut reports = Vec::with_capacity(windows.len() + 1);
    for &[t0, t1] in windows {
        let first = ((t0 * rate).floor().max(0.0) as u64).min(total);
        let end = (((t1 * rate).ceil().max(0.0) as u64).saturating_add(1)).min(total);
        let mut checker = instants.checker(trajectory, &grid);
        let mut start = first;
        while start < end {
            let stop = (start + CHUNK).min(end);
            samples.clear();
            samples.resize((stop - start) as usize, Sample::default());
            trajectory.sampler().fill(start, rate, &mut samples)?;
            checker.observe_chunk(&samples);
            sources.chunk(&scan.locate(&samples, checker.report()));
            start = stop;
        }
        reports.push(checker.finish());
    }
    let mut peaks = instants.checker(trajectory, &grid);
    sources.refine(trajectory, &mut peaks, 1.0 / rate)?;
    let mut found = peaks.finish();
    found.flagged = Some(Vec::new());
    reports.push(found);
    Ok(reports)
}

/// The rate (Hz) of the grid the checks run on: `options.rate` when the output has
/// at least [`CHECK_INSTANTS`] samples, otherwise the smallest whole multiple of it
/// (at least 2) that gives that many instants over the motion, so that every output
/// sample is (to rounding) an instant of the grid. Capped at [`MAX_RATE`]: for a
/// motion shorter than 2 ms the grid has fewer instants and need not hold the
/// output samples.
pub fn check_rate(trajectory: &Trajectory, options: &RunOptions) -> Result<f64, PlanError> {
    if trajectory.sample_count(options.rate)? >= CHECK_INSTANTS {
        return Ok(options.rate);
    }
    // Whole multiples m of the rate with m · (duration · rate) ≥ CHECK_INSTANTS.
    let intervals = trajectory.duration() * options.rate;
    let m = (CHECK_INSTANTS as f64 / intervals).ceil().max(2.0);
    let rate = m * options.rate;
    Ok(if rate.is_finite() {
        rate.min(MAX_RATE)
    } else {
        MAX_RATE
    })
}

/// Refuses a run of more samples than allowed, before any work.
pub fn guard_count(trajectory: &Trajectory, options: &RunOptions) -> Result<(), PlanError> {
    let n = trajectory.sample_count(options.rate)?;
    if n > options.max_samples {
        // The count itself where `sample_count` saturates (u64::MAX, 1.8e19, for a
        // 1e300 s motion, found by the hunter), as a float.
        let samples = if n == u64::MAX {
            (trajectory.duration() * options.rate).max(u64::MAX as f64)
        } else {
            n as f64
        };
        return Err(PlanError::TooManySamples {
            samples,
            limit: options.max_samples,
            rate: options.rate,
            duration: trajectory.duration(),
        });
    }
    Ok(())
}

/// Samples per chunk of work. Fixed, so that chunk boundaries and hence every
/// output bit do not depend on the number of threads. A chunk is sampled by
/// [`Trajectory::fill_split`]: four runs of 1024 samples, each from a cold
/// arc-length cursor, one sample of each at a time in SIMD lanes.
const CHUNK: u64 = 4096;

/// The instants where the motion may change abruptly, for the checkers.
struct Instants {
    /// `Trajectory::breakpoint_times`, s.
    breakpoints: Arc<[f64]>,
    /// `Trajectory::switch_times`, s.
    switches: Arc<[f64]>,
    /// All the instants whose two sides are checked (`Trajectory::critical_times`:
    /// these two and `Trajectory::bend_times`), s, increasing.
    all: Vec<f64>,
    /// How far from an instant its two sides are checked, s: 1e-9 of the duration
    /// (at least of 1 ms). The checks between samples leave the intervals within
    /// it of an instant to those of its sides.
    margin: f64,
    /// Whether the checkers test consecutive samples for steps that no instant
    /// declares ([`Checker::with_step_tests`]): not on a coarse output's own pass.
    steps: bool,
    /// The bends of near-cusps (`Trajectory::bend_times`) with their bend times
    /// ([`Checker::with_bends`]), s.
    bends: Arc<[[f64; 2]]>,
}

impl Instants {
    fn of(trajectory: &Trajectory, steps: bool) -> Instants {
        let (breakpoints, switches) = (trajectory.breakpoint_times(), trajectory.switch_times());
        let bend_times = trajectory.bend_times();
        let bends: Arc<[[f64; 2]]> = bend_times
            .iter()
            .filter_map(|&t| {
                let tau = super::peaks::bend_time(&trajectory.sample(t).ok()?);
                tau.is_finite().then_some([t, tau])
            })
            .collect();
        let mut all = [&breakpoints[..], &switches, &bend_times].concat();
        all.sort_by(f64::total_cmp);
        all.dedup();
        Instants {
            breakpoints: breakpoints.into(),
            switches: switches.into(),
            all,
            margin: 1e-9 * trajectory.duration().max(1e-3),
            steps,
            bends,
        }
    }

    /// A checker for `trajectory` that knows these instants.
    fn checker(&self, trajectory: &Trajectory, options: &RunOptions) -> Checker {
        Checker::new(trajectory.arm(), options.thresholds)
            .with_instants(
                Arc::clone(&self.breakpoints),
                Arc::clone(&self.switches),
                self.margin,
            )
            .with_bends(Arc::clone(&self.bends))
            .with_path(trajectory.shared_path())
            .with_step_tests(self.steps)
    }
}

/// What one chunk produced.
struct ChunkOut {
    samples: Vec<Sample>,
    bytes: Vec<u8>,
    checker: Checker,
    /// Where its largest joint rates are, for the search between the samples
    /// (boxed: 25 KB, which every slot of the delivery window and of the channel
    /// would otherwise hold, 4 MB in all).
    candidates: Box<Candidates>,
}

/// Samples, checks and encodes samples `first..end` into the (recycled) buffers
/// `samples` (resized only when its length differs: `fill` overwrites every
/// field) and `bytes` (cleared first).
fn process_chunk(
    trajectory: &Trajectory,
    options: &RunOptions,
    encoder: Option<Encoder<'_>>,
    (first, end): (u64, u64),
    (mut samples, mut bytes): (Vec<Sample>, Vec<u8>),
    (instants, scan): (&Instants, &Scan),
) -> Result<ChunkOut, PlanError> {
    let mut checker = instants.checker(trajectory, options);
    // Written in place (no move of each sample out of a Result and into the Vec),
    // four samples, and four FK checks, at a time. `fill_split` writes every field
    // of every sample, so a recycled buffer of the right length is not cleared
    // first (that was a second pass over 0.9 MB per chunk).
    let len = (end - first) as usize;
    if samples.len() != len {
        samples.clear();
        samples.resize(len, Sample::default());
    }
    trajectory.fill_split(first, options.rate, &mut samples)?;
    checker.observe_chunk(&samples);
    let candidates = Box::new(scan.locate(&samples, checker.report()));
    bytes.clear();
    if let Some(encode) = encoder {
        encode(first, &samples, &mut bytes)?;
    }
    Ok(ChunkOut {
        samples,
        bytes,
        checker,
        candidates,
    })
}

/// The number of worker threads `threads` asks for (0 = one per available core).
fn resolve_threads(threads: usize) -> usize {
    if threads > 0 {
        threads
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    }
}

/// Chunks that may be done but not yet delivered with `threads` workers: each
/// worker's current chunk, and as many again finished ahead of the oldest one
/// still being computed, at most [`MAX_WINDOW`]. Bounds memory to a few chunks per
/// thread, and to [`MAX_WINDOW`] chunks however many threads are asked for (found
/// by review: 1024 threads on 2 cores held 1.44 GB; workers beyond the window wait).
fn window(threads: usize) -> u64 {
    (2 * threads as u64 + 1).min(MAX_WINDOW)
}

/// The most chunks in flight, done or being computed (enough for [`MAX_WORKERS`]
/// busy workers; about 0.7 MB each as CSV).
const MAX_WINDOW: u64 = 2 * MAX_WORKERS as u64 + 1;

/// The most worker threads a pass starts, whatever `RunOptions::threads` asks for:
/// more would wait outside [`MAX_WINDOW`] holding their buffers. Each worker holds
/// about 5.6 MB (its chunk, its checks, its encoded text): `plan` of 2 M samples to
/// CSV peaks at 46 MB with 2 workers and 219 MB with 32 (1.44 GB with the 1024 that
/// were started before; found by review).
const MAX_WORKERS: usize = 32;

/// What the workers and the delivering thread share.
struct Window {
    /// Chunks handed to the sink so far (chunk k may start once k < delivered + window).
    delivered: u64,
    /// Set when the delivering thread stops early (an error): workers quit.
    stop: bool,
}

/// Stops the pass if a worker thread panics: the others then quit instead of
/// waiting at the window for the chunk that will never come, their senders drop,
/// and the delivering thread's receive fails (the scope re-raises the panic).
struct ReleaseOnPanic<'a>(&'a (std::sync::Mutex<Window>, std::sync::Condvar));

impl Drop for ReleaseOnPanic<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            let (lock, cond) = self.0;
            lock.lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .stop = true;
            cond.notify_all();
        }
    }
}

/// Stops the pass when dropped, however the delivering side ends: normally, on an
/// error, or by a panic in `sink`, `progress` or the merge (without it, workers
/// waiting at the window would sleep forever and the scope would never join).
struct StopOnDrop<'a>(&'a (std::sync::Mutex<Window>, std::sync::Condvar));

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        let (lock, cond) = self.0;
        lock.lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .stop = true;
        cond.notify_all();
    }
}

/// One pass over every sample. Worker threads take chunks in index order, sample,
/// check and encode each, and send it to the calling thread, which merges the
/// checks and hands the chunks to `sink` (e.g. a file write) in time order while
/// the workers go on. A worker waits before starting a chunk more than
/// [`window`] chunks ahead of delivery, and finished buffers are recycled, so
/// memory stays bounded and no page is faulted in twice. The first error in time
/// order is the one returned, whatever the number of threads. With
/// `search_peaks`, the extremes of the joint rates and angles are then searched
/// for between the samples, around the candidates the pass noted (`peaks.rs`), and
/// consecutive samples are tested for steps that no instant declares; without it
/// (a coarse output's own pass, whose denser grid does both) neither.
fn check_pass(
    trajectory: &Trajectory,
    options: &RunOptions,
    encoder: Option<Encoder<'_>>,
    sink: &mut Sink<'_>,
    progress: &mut dyn FnMut(u64, u64),
    search_peaks: bool,
) -> Result<Report, PlanError> {
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::sync::{Condvar, Mutex, PoisonError, mpsc};
    type Buffers = (Vec<Sample>, Vec<u8>);
    let total = trajectory.sample_count(options.rate)?;
    let chunks = total.div_ceil(CHUNK);
    let threads = resolve_threads(options.threads)
        .min(chunks.max(1) as usize)
        .min(MAX_WORKERS);
    let ahead = window(threads);
    // Where the motion may change abruptly: both sides are checked after the pass,
    // and the tests between samples leave the intervals that hold them to that.
    // A pass that does not search is a coarse output's own, whose denser grid tests
    // the steps between samples.
    let instants = Instants::of(trajectory, search_peaks);
    let mut checker = instants.checker(trajectory, options);
    // Where the joint rates' and angles' extremes may lie, to search around after.
    let mut sources = PeakSources::new();
    let scan = Scan::new(total, search_peaks);
    let mut chunk_peaks = Vec::new();
    let next = AtomicU64::new(0);
    let gate = (
        Mutex::new(Window {
            delivered: 0,
            stop: false,
        }),
        Condvar::new(),
    );
    let pool: Mutex<Vec<Buffers>> = Mutex::new(Vec::new());
    progress(0, total);
    let delivered = std::thread::scope(|scope| -> Result<(), PlanError> {
        let (tx, rx) = mpsc::channel::<(u64, Result<ChunkOut, PlanError>)>();
        for _ in 0..threads {
            let tx = tx.clone();
            let (next, gate, pool, shared) = (&next, &gate, &pool, (&instants, &scan));
            std::thread::Builder::new()
                .name("scara3d-sampler".into())
                .spawn_scoped(scope, move || {
                    let _release = ReleaseOnPanic(gate);
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        if k >= chunks {
                            return;
                        }
                        {
                            let (lock, cond) = gate;
                            let mut w = lock.lock().unwrap_or_else(PoisonError::into_inner);
                            while !w.stop && k >= w.delivered + ahead {
                                w = cond.wait(w).unwrap_or_else(PoisonError::into_inner);
                            }
                            if w.stop {
                                return;
                            }
                        }
                        let buffers = pool
                            .lock()
                            .unwrap_or_else(PoisonError::into_inner)
                            .pop()
                            .unwrap_or_default();
                        let first = k * CHUNK;
                        let bounds = (first, (first + CHUNK).min(total));
                        let out =
                            process_chunk(trajectory, options, encoder, bounds, buffers, shared);
                        if tx.send((k, out)).is_err() {
                            return;
                        }
                    }
                })
                .map_err(|e| {
                    PlanError::Output(format!("cannot start {threads} worker threads: {e}"))
                })?;
        }
        drop(tx);
        // Declared after `rx`, so dropped before it, also when unwinding.
        let stop = StopOnDrop(&gate);
        // Chunk k waits in slot k % ahead until all before it are delivered.
        let mut slots: Vec<Option<Result<ChunkOut, PlanError>>> =
            (0..ahead).map(|_| None).collect();
        let mut deliver = || -> Result<(), PlanError> {
            for k in 0..chunks {
                let slot = (k % ahead) as usize;
                while slots[slot].is_none() {
                    // Every sender gone with chunks missing: a worker panicked (the
                    // scope re-raises it).
                    let (i, out) = rx.recv().map_err(|_| {
                        PlanError::Output("a sampling worker thread stopped".into())
                    })?;
                    slots[(i % ahead) as usize] = Some(out);
                }
                let out = slots[slot].take().expect("slot filled above")?;
                sources.chunk(&out.candidates);
                chunk_peaks.push(magnitude_peaks(out.checker.report()));
                checker.merge(out.checker);
                sink(&out.samples, &out.bytes)?;
                pool.lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .push((out.samples, out.bytes));
                let (lock, cond) = &gate;
                lock.lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .delivered = k + 1;
                cond.notify_all();
                progress(((k + 1) * CHUNK).min(total), total);
            }
            Ok(())
        };
        let r = deliver();
        // Release workers waiting at the window (after an error), then join them.
        drop(stop);
        drop(rx);
        r
    });
    delivered?;
    sources.rescan(
        trajectory,
        &scan,
        (options.rate, CHUNK, total),
        &chunk_peaks,
        &instants.switches,
        threads,
    )?;
    // Both sides of every instant where the motion may change abruptly: a corner
    // or a curvature step of the path, an acceleration step of the profile, the
    // sharpest bend of a near-cusp.
    let delta = instants.margin;
    let end = trajectory.duration();
    for &t in &instants.all {
        // Outside the motion the arm is at rest at its start or end: a side there is
        // that rest state, placed at the motion's first or last instant (not at a
        // time before the start, which reports read as t = -0.000000 s).
        let mut before = trajectory.sample(t - delta)?;
        let mut after = trajectory.sample(t + delta)?;
        before.t = before.t.max(0.0);
        after.t = after.t.min(end);
        sources.instant([&before, &after]);
        checker.observe_instant(t, &before, &after);
    }
    // The extremes between the samples, around the candidates.
    if search_peaks {
        sources.refine(trajectory, &mut checker, 1.0 / options.rate)?;
    }
    Ok(checker.finish())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::Job;
    use std::sync::atomic::{AtomicU64, Ordering};

    /// A line job of about 60 000 samples at 5 kHz (15 chunks).
    fn line() -> (Trajectory, RunOptions) {
        let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"line\"\nfrom = [0.1, 0.3, 0.3]\nto = [0.2, 0.3, 0.2]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.012\na_max = 0.05\n";
        let (traj, mut options) = Job::from_toml(text).unwrap().into_trajectory().unwrap();
        options.rate = 5000.0;
        let n = traj.sample_count(options.rate).unwrap();
        assert!(n > 14 * CHUNK && n < 20 * CHUNK, "{n}");
        (traj, options)
    }

    /// The encoder fails on chunks 5 and 9; the error is chunk 5's and the sink has
    /// seen exactly chunks 0..5, complete and in order, for any number of threads.
    #[test]
    fn the_first_error_in_time_order_wins_and_nothing_after_it_is_delivered() {
        let (traj, mut options) = line();
        let encode = |first: u64, samples: &[Sample], out: &mut Vec<u8>| {
            let k = first / CHUNK;
            if k == 5 || k == 9 {
                return Err(IoError::Invalid {
                    path: format!("chunk{k}").into(),
                    reason: "test".into(),
                });
            }
            out.extend_from_slice(&first.to_le_bytes());
            assert_eq!(samples.len() as u64, CHUNK);
            Ok(())
        };
        for threads in [1, 2, 4] {
            options.threads = threads;
            let mut seen = Vec::new();
            let mut times = Vec::new();
            let err = run(
                &traj,
                &options,
                Some(&encode),
                &mut |samples, bytes| {
                    seen.push(u64::from_le_bytes(bytes.try_into().unwrap()));
                    times.extend(samples.iter().map(|s| s.t));
                    Ok(())
                },
                &mut |_, _| {},
            )
            .unwrap_err();
            assert!(err.to_string().contains("chunk5"), "{threads}: {err}");
            assert_eq!(seen, (0..5).map(|k| k * CHUNK).collect::<Vec<_>>());
            assert_eq!(times.len() as u64, 5 * CHUNK);
            for (i, t) in times.iter().enumerate() {
                assert_eq!(t.to_bits(), (i as f64 / options.rate).to_bits());
            }
        }
    }

    /// No chunk starts more than `window` chunks ahead of the one being delivered
    /// (memory stays bounded), and a refusing sink stops the pass at once.
    #[test]
    fn work_ahead_is_bounded_and_a_sink_error_stops_the_pass() {
        // Two chunks ahead per worker, and never more than MAX_WINDOW in all.
        assert_eq!((window(1), window(3), window(32)), (3, 7, 65));
        assert_eq!(window(1024), MAX_WINDOW);
        let (traj, mut options) = line();
        for threads in [1, 2, 3] {
            options.threads = threads;
            let started = AtomicU64::new(0);
            let encode = |first: u64, _: &[Sample], _: &mut Vec<u8>| {
                started.fetch_max(first / CHUNK, Ordering::SeqCst);
                Ok(())
            };
            let mut calls = 0u64;
            let err = run(
                &traj,
                &options,
                Some(&encode),
                &mut |_, _| {
                    let furthest = started.load(Ordering::SeqCst);
                    assert!(
                        furthest < calls + window(threads),
                        "{threads} threads: chunk {furthest} started while {calls} was delivered"
                    );
                    calls += 1;
                    if calls == 7 {
                        return Err(PlanError::Output("disk full".into()));
                    }
                    Ok(())
                },
                &mut |_, _| {},
            )
            .unwrap_err();
            assert_eq!(err.to_string(), "disk full");
            assert_eq!(calls, 7);
        }
    }

    /// A panicking worker does not leave the others waiting for its chunk: the
    /// pass ends and re-raises the panic (checked with a watchdog, not a timing).
    #[test]
    fn a_worker_panic_ends_the_pass() {
        let (traj, mut options) = line();
        options.threads = 2;
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let encode = |first: u64, _: &[Sample], _: &mut Vec<u8>| {
                assert!(first / CHUNK != 2, "injected failure");
                Ok(())
            };
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                run(
                    &traj,
                    &options,
                    Some(&encode),
                    &mut |_, _| Ok(()),
                    &mut |_, _| {},
                )
                .is_ok()
            }));
            let _ = tx.send(r.is_err());
        });
        let panicked = rx
            .recv_timeout(std::time::Duration::from_secs(120))
            .expect("the pass hung after a worker panicked");
        assert!(panicked);
    }

    /// Found by review: a panic in the sink or in the progress callback (on the
    /// calling thread) left the workers waiting at the window, and the pass hung
    /// joining them. Now it ends and re-raises the panic.
    #[test]
    fn a_sink_or_progress_panic_ends_the_pass() {
        for which in ["sink", "progress"] {
            let (traj, mut options) = line();
            options.threads = 2;
            let (tx, rx) = std::sync::mpsc::channel();
            std::thread::spawn(move || {
                let mut chunks = 0;
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    run(
                        &traj,
                        &options,
                        None,
                        &mut |_, _| {
                            chunks += 1;
                            assert!(which != "sink" || chunks < 2, "injected sink failure");
                            Ok(())
                        },
                        &mut |done, _| {
                            assert!(which != "progress" || done < CHUNK, "injected failure");
                        },
                    )
                    .is_ok()
                }));
                let _ = tx.send(r.is_err());
            });
            let panicked = rx
                .recv_timeout(std::time::Duration::from_secs(120))
                .unwrap_or_else(|_| panic!("the pass hung after the {which} panicked"));
            assert!(panicked, "{which}");
        }
    }

    #[test]
    fn progress_reaches_the_total_in_order() {
        let (traj, mut options) = line();
        options.threads = 2;
        let mut seen = Vec::new();
        let out = run(&traj, &options, None, &mut |_, _| Ok(()), &mut |d, t| {
            seen.push((d, t))
        })
        .unwrap();
        assert_eq!(seen.first(), Some(&(0, out.samples)));
        assert_eq!(seen.last(), Some(&(out.samples, out.samples)));
        assert!(seen.windows(2).all(|w| w[0].0 < w[1].0));
    }
}
