//! One planning run: optional fitting to the joint limits, then a final pass that
//! streams every sample to a sink while checking it.

use super::{Checker, PlanError, Report, Sample, SingularityThresholds, Trajectory};

/// Default sampling rate, Hz.
pub const DEFAULT_RATE: f64 = 1000.0;

/// Default largest number of samples one run may produce (about 5.5 hours at 1 kHz);
/// more must be asked for explicitly with [`RunOptions::max_samples`].
pub const DEFAULT_MAX_SAMPLES: u64 = 20_000_000;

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
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            rate: DEFAULT_RATE,
            max_samples: DEFAULT_MAX_SAMPLES,
            fit_joint_limits: false,
            thresholds: SingularityThresholds::default(),
        }
    }
}

impl RunOptions {
    /// Checks the options: rate finite and positive, thresholds non-negative.
    pub fn validate(&self) -> Result<(), PlanError> {
        if !(self.rate.is_finite() && self.rate > 0.0) {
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
/// holds its limit at every sample at `options.rate` (when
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
        let report = check_pass(&trajectory, options, &mut |_| Ok(()), &mut |_, _| {})?;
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
        // A sliver below the exact factor, so that sampling the slower motion at
        // slightly different instants does not land just above the limit again.
        let scale = trajectory.time_scale() * f * (1.0 - 1e-9);
        trajectory = trajectory.with_time_scale(scale)?;
    }
}

/// Samples `trajectory` at `options.rate`, checks every sample and hands it to
/// `sink` in time order; `progress(done, total)` is called now and then. Refuses,
/// before any work, a run of more than `options.max_samples` samples.
pub fn run(
    trajectory: &Trajectory,
    options: &RunOptions,
    sink: &mut dyn FnMut(&Sample) -> Result<(), PlanError>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Outcome, PlanError> {
    options.validate()?;
    guard_count(trajectory, options)?;
    let report = check_pass(trajectory, options, sink, progress)?;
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

/// One pass over every sample: check each and hand it to `sink`.
fn check_pass(
    trajectory: &Trajectory,
    options: &RunOptions,
    sink: &mut dyn FnMut(&Sample) -> Result<(), PlanError>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Report, PlanError> {
    let mut checker = Checker::new(trajectory.arm(), options.thresholds);
    let samples = trajectory.samples(options.rate)?;
    let total = samples.count_total();
    let lambda = trajectory.time_scale();
    for (i, sample) in samples.enumerate() {
        let sample = sample?;
        let speed = lambda * trajectory.profile().eval(lambda * sample.t).v;
        checker.observe(&sample, speed);
        sink(&sample)?;
        if i % 8192 == 0 {
            progress(i as u64, total);
        }
    }
    progress(total, total);
    Ok(checker.finish())
}
