//! One planning run: optional fitting to the joint limits, then a final pass that
//! streams every sample to a sink while checking it.

use super::{Checker, PlanError, Report, Sample, SingularityThresholds, Trajectory};
use crate::io::IoError;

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

/// Fewest instants a fitting pass samples over the motion, so that peaks between
/// coarse output samples are found too (the excess between samples then falls as
/// the square of the spacing: about 1e-7 of the limit, within [`FIT_MARGIN`]).
const FIT_SAMPLES: f64 = 20_000.0;

/// How far below the limits (relative) fitting aims, to cover peaks between the
/// instants of its grid.
const FIT_MARGIN: f64 = 1e-5;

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
    /// core. The output does not depend on it: chunks are cut at fixed sample
    /// indices and handed on in time order.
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

impl RunOptions {
    /// Checks the options: rate in [[`MIN_RATE`], [`MAX_RATE`]] Hz, thresholds
    /// non-negative.
    pub fn validate(&self) -> Result<(), PlanError> {
        if !(MIN_RATE..=MAX_RATE).contains(&self.rate) {
            return Err(PlanError::InvalidRate { value: self.rate });
        }
        for (field, v) in [
            ("checks.singularity_radius", self.thresholds.radius),
            ("checks.singularity_elbow", self.thresholds.elbow),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(PlanError::InvalidOption {
                    field,
                    value: v,
                    valid: "a finite number >= 0",
                });
            }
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
        // Peaks between the output samples count too: fit on a grid of at least
        // FIT_SAMPLES instants, denser than the output when that is coarse.
        let dense = RunOptions {
            rate: options
                .rate
                .max(FIT_SAMPLES / trajectory.duration().max(1e-9))
                .min(MAX_RATE),
            max_samples: options.max_samples.max(FIT_SAMPLES as u64 + 2),
            ..*options
        };
        let report = check_pass(
            &trajectory,
            &dense,
            None,
            &mut |_, _| Ok(()),
            &mut |_, _| {},
        )?;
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
        // A sliver (1e-5) below the exact factor: the grid misses peaks between its
        // instants by about 1e-7 of the limit (the square of the spacing), and the
        // slower motion is sampled at other instants.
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
    let report = check_pass(trajectory, options, encoder, sink, progress)?;
    Ok(Outcome {
        length: trajectory.length(),
        duration: trajectory.duration(),
        samples: report.samples,
        time_scale: trajectory.time_scale(),
        fit_passes: 0,
        report,
    })
}

/// Refuses a run of more samples than allowed, before any work.
pub fn guard_count(trajectory: &Trajectory, options: &RunOptions) -> Result<(), PlanError> {
    let n = trajectory.sample_count(options.rate)?;
    if n > options.max_samples {
        return Err(PlanError::TooManySamples {
            samples: n as f64,
            limit: options.max_samples,
            rate: options.rate,
            duration: trajectory.duration(),
        });
    }
    Ok(())
}

/// Samples per chunk of work. Fixed, so that chunk boundaries (where sampling
/// starts from a cold arc-length cursor) and hence every output bit do not depend
/// on the number of threads.
const CHUNK: u64 = 4096;

/// What one chunk produced.
struct ChunkOut {
    samples: Vec<Sample>,
    bytes: Vec<u8>,
    checker: Checker,
}

fn process_chunk(
    trajectory: &Trajectory,
    options: &RunOptions,
    encoder: Option<Encoder<'_>>,
    first: u64,
    end: u64,
) -> Result<ChunkOut, PlanError> {
    let mut checker = Checker::new(trajectory.arm(), options.thresholds);
    let mut sampler = trajectory.sampler();
    let mut samples = Vec::with_capacity((end - first) as usize);
    for i in first..end {
        let sample = sampler.at(i as f64 / options.rate)?;
        checker.observe(&sample, sample.sd);
        samples.push(sample);
    }
    // Room for a CSV row of 27 shortest-form floats, so the buffer never regrows.
    let mut bytes = Vec::with_capacity(if encoder.is_some() {
        samples.len() * 27 * 25
    } else {
        0
    });
    if let Some(encode) = encoder {
        encode(first, &samples, &mut bytes)?;
    }
    Ok(ChunkOut {
        samples,
        bytes,
        checker,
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

/// One pass over every sample: sample, check and encode chunks in parallel, then
/// merge the checks and hand the chunks to `sink` in time order. The calling thread
/// delivers batch k (to `sink`, e.g. a file) while the pool computes batch k + 1.
fn check_pass(
    trajectory: &Trajectory,
    options: &RunOptions,
    encoder: Option<Encoder<'_>>,
    sink: &mut Sink<'_>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Report, PlanError> {
    use rayon::prelude::*;
    type Batch = Vec<Result<ChunkOut, PlanError>>;
    let total = trajectory.sample_count(options.rate)?;
    let threads = resolve_threads(options.threads);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| PlanError::Output(format!("cannot start {threads} worker threads: {e}")))?;
    let mut checker = Checker::new(trajectory.arm(), options.thresholds);
    // Two chunks per thread per batch keeps every core busy while bounding memory.
    let batch = CHUNK * 2 * threads as u64;
    let compute = |start: u64| -> Batch {
        let end = (start + batch).min(total);
        let bounds: Vec<(u64, u64)> = (start..end)
            .step_by(CHUNK as usize)
            .map(|a| (a, (a + CHUNK).min(end)))
            .collect();
        bounds
            .par_iter()
            .map(|&(a, b)| process_chunk(trajectory, options, encoder, a, b))
            .collect()
    };
    progress(0, total);
    let mut current: Option<(Batch, u64)> = None;
    let mut start = 0;
    loop {
        let mut next: Option<(Batch, u64)> = None;
        let mut delivered: Result<(), PlanError> = Ok(());
        pool.in_place_scope(|scope| {
            if start < total {
                let slot = &mut next;
                let compute = &compute;
                let first = start;
                scope.spawn(move |_| {
                    *slot = Some((compute(first), (first + batch).min(total)));
                });
            }
            if let Some((outs, end)) = current.take() {
                delivered = (|| -> Result<(), PlanError> {
                    for out in outs {
                        let out = out?;
                        checker.merge(out.checker);
                        sink(&out.samples, &out.bytes)?;
                    }
                    progress(end, total);
                    Ok(())
                })();
            }
        });
        delivered?;
        match next {
            Some((outs, end)) => {
                current = Some((outs, end));
                start = end;
            }
            None => break,
        }
    }
    // Both sides of every instant where the motion may change abruptly: a corner
    // or a curvature step of the path, an acceleration step of the profile.
    let delta = 1e-9 * trajectory.duration().max(1e-3);
    for t in trajectory.critical_times() {
        let before = trajectory.sample(t - delta)?;
        let after = trajectory.sample(t + delta)?;
        checker.observe_instant(&before, &after);
    }
    Ok(checker.finish())
}
