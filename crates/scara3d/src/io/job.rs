//! Job files: the TOML document with `[arm]`, `[path]`, `[profile]`, `[output]` (and
//! optional `[checks]`) tables that a user writes to plan a motion.
//!
//! ```toml
//! [arm]
//! l1 = 0.30
//! l2 = 0.25
//! [path]
//! type = "line"
//! from = [0.30, 0.10, 0.10]
//! to = [0.30, -0.10, 0.20]
//! [profile]
//! type = "trapezoidal"
//! v_max = 0.2
//! a_max = 1.0
//! [output]
//! rate = 1000        # Hz
//! [checks]           # optional
//! singularity_radius = 0.005   # m: report the tool nearer the yaw axis than this
//! singularity_elbow = 0.02     # report |sin(θ2 − θ1)| below this
//! ```
//!
//! Every table rejects keys it does not know, with the key and its line and column.

use std::path::{Path as FsPath, PathBuf};

use serde::Deserialize;

use crate::kinematics::{Arm, ArmSpec, Branch, KinematicsError, SingularityGuard};
use crate::path::{Path, PathError, PathSpec};
use crate::plan::{
    DEFAULT_MAX_SAMPLES, DEFAULT_RATE, PlanError, RunOptions, SingularityThresholds, Trajectory,
};
use crate::profile::{Profile, ProfileError, ProfileSpec};

/// Largest job file read, bytes (a job is a few hundred bytes; this refuses a wrong
/// file before parsing it).
pub const MAX_JOB_BYTES: u64 = 1 << 20;

/// Failures of reading a job file.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is larger than [`MAX_JOB_BYTES`].
    #[error("{}: {}{bytes} bytes is too large for a job file (at most {MAX_JOB_BYTES})", path.display(), if *exact { "" } else { "more than " }, bytes = if *exact { *bytes } else { MAX_JOB_BYTES })]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size, or [`MAX_JOB_BYTES`] + 1 for a stream (a pipe, `/dev/stdin`) read
        /// until it passed the limit.
        bytes: u64,
        /// Whether `bytes` is the file's size.
        exact: bool,
    },
    /// Not valid TOML, or a key or value the job format does not allow (the message
    /// carries the line and column).
    #[error("invalid job file: {0}")]
    Toml(String),
    /// The `[arm]` table is invalid.
    #[error("[arm]: {0}")]
    Arm(#[from] KinematicsError),
    /// The `[path]` table is invalid.
    #[error("[path]: {0}")]
    Path(#[from] PathError),
    /// The `[profile]` table is invalid.
    #[error("[profile]: {0}")]
    Profile(#[from] ProfileError),
    /// An `[output]` or `[checks]` value is invalid.
    #[error("{field} = {value} is invalid: it must be {valid}")]
    Field {
        /// The key, e.g. `output.rate`.
        field: &'static str,
        /// The value as written.
        value: String,
        /// What is valid.
        valid: &'static str,
    },
    /// The parts do not fit together (e.g. the path leaves the workspace).
    #[error(transparent)]
    Plan(#[from] PlanError),
}

/// The `[output]` table.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the [output] table (rate, max_samples)"
)]
pub struct OutputSpec {
    /// Sampling rate, Hz. Default 1000.
    pub rate: Option<f64>,
    /// Largest number of samples allowed. Default 20 million.
    pub max_samples: Option<u64>,
}

/// The optional `[checks]` table.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the [checks] table (singularity_radius, singularity_elbow)"
)]
pub struct ChecksSpec {
    /// Report the tool nearer the yaw axis than this, m. Default 0.005.
    pub singularity_radius: Option<f64>,
    /// Report |sin(θ2 − θ1)| below this. Default 0.02.
    pub singularity_elbow: Option<f64>,
}

/// A job file as written: the tables before validation.
#[derive(Clone, Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a job: the tables [arm], [path] and [profile], and optionally [output] and [checks]"
)]
pub struct JobSpec {
    /// `[arm]`.
    pub arm: ArmSpec,
    /// `[path]`.
    pub path: PathSpec,
    /// `[profile]`.
    pub profile: ProfileSpec,
    /// `[output]`.
    #[serde(default)]
    pub output: OutputSpec,
    /// `[checks]`.
    #[serde(default)]
    pub checks: ChecksSpec,
}

/// A validated job: an arm, a branch, a path with its arc-length table, a profile
/// over its length, and the run options.
#[derive(Debug)]
pub struct Job {
    /// The arm with its limits.
    pub arm: Arm,
    /// The IK branch to keep.
    pub branch: Branch,
    /// The path.
    pub path: Path,
    /// The motion profile on the path's length.
    pub profile: Box<dyn Profile>,
    /// Sampling rate, fitting, sample limit and singularity thresholds.
    pub options: RunOptions,
}

impl JobSpec {
    /// Parses TOML text.
    pub fn from_toml(text: &str) -> Result<JobSpec, JobError> {
        toml::from_str(text).map_err(|e| JobError::Toml(crate::error::toml_error_line(text, &e)))
    }

    /// Validates every table and builds the job.
    pub fn build(&self) -> Result<Job, JobError> {
        let (arm, branch) = self.arm.build()?;
        let path = self.path.build()?;
        let profile = self.profile.build(path.length())?;
        let mut options = RunOptions {
            fit_joint_limits: self.profile.fit_joint_limits,
            ..RunOptions::default()
        };
        if let Some(rate) = self.output.rate {
            // The planner's own rule and message ("output.rate = … Hz is invalid").
            crate::plan::valid_rate(rate)?;
            options.rate = rate;
        }
        options.max_samples = self.output.max_samples.unwrap_or(DEFAULT_MAX_SAMPLES);
        if options.max_samples == 0 {
            return Err(JobError::Field {
                field: "output.max_samples",
                value: "0".into(),
                valid: "at least 1",
            });
        }
        let defaults = SingularityThresholds::default();
        let th = SingularityThresholds {
            radius: self.checks.singularity_radius.unwrap_or(defaults.radius),
            elbow: self.checks.singularity_elbow.unwrap_or(defaults.elbow),
        };
        if let Some((field, value, valid)) = crate::plan::invalid_threshold(&th) {
            return Err(JobError::Field {
                field,
                value: value.to_string(),
                valid,
            });
        }
        options.thresholds = th;
        debug_assert!(options.rate > 0.0 || options.rate == DEFAULT_RATE);
        Ok(Job {
            arm,
            branch,
            path,
            profile,
            options,
        })
    }
}

/// The text of the job (or arm) file at `path`, at most [`MAX_JOB_BYTES`] long
/// (UTF-8): a regular file is refused by its size before it is read, and any other
/// (a pipe, `/dev/stdin`, `/dev/zero`) is read only until it passes the limit
/// (found by review: `check /dev/zero` read 2 GB before running out of memory).
/// The path `-` reads standard input, the same way (on every platform).
///
/// # Errors
/// [`JobError::Read`] when the file cannot be read or is not UTF-8,
/// [`JobError::TooLarge`] beyond the limit.
pub fn read_job_text(path: &FsPath) -> Result<String, JobError> {
    let read_err = |e| JobError::Read {
        path: path.to_path_buf(),
        source: e,
    };
    if path == FsPath::new(STDIN) {
        return limited_text(path, std::io::stdin().lock());
    }
    let meta = std::fs::metadata(path).map_err(read_err)?;
    if meta.is_file() && meta.len() > MAX_JOB_BYTES {
        return Err(JobError::TooLarge {
            path: path.to_path_buf(),
            bytes: meta.len(),
            exact: true,
        });
    }
    limited_text(path, std::fs::File::open(path).map_err(read_err)?)
}

/// The path that names standard input for [`read_job_text`].
pub const STDIN: &str = "-";

/// At most [`MAX_JOB_BYTES`] of UTF-8 from `source`, the file `path` (for the
/// errors).
fn limited_text(path: &FsPath, source: impl std::io::Read) -> Result<String, JobError> {
    use std::io::Read as _;
    let mut text = String::new();
    source
        .take(MAX_JOB_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| JobError::Read {
            path: path.to_path_buf(),
            source: e,
        })?;
    if text.len() as u64 > MAX_JOB_BYTES {
        return Err(JobError::TooLarge {
            path: path.to_path_buf(),
            bytes: MAX_JOB_BYTES + 1,
            exact: false,
        });
    }
    Ok(text)
}

impl Job {
    /// Parses and validates TOML text.
    pub fn from_toml(text: &str) -> Result<Job, JobError> {
        JobSpec::from_toml(text)?.build()
    }

    /// Reads, parses and validates a job file.
    pub fn load(path: &FsPath) -> Result<Job, JobError> {
        Job::from_toml(&read_job_text(path)?)
    }

    /// Joins the parts into a trajectory (this also proves every point of the path
    /// reachable on the branch) and returns it with the run options.
    pub fn into_trajectory(self) -> Result<(Trajectory, RunOptions), JobError> {
        let traj = Trajectory::new(
            self.arm,
            self.branch,
            self.path,
            self.profile,
            SingularityGuard::default(),
        )?;
        Ok((traj, self.options))
    }
}
