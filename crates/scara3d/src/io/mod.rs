//! Input and output: job files, and trajectory writers (CSV, JSON, NPY) that stream
//! samples to a file written atomically.

pub(crate) mod atomic;
mod job;
mod writers;

pub use atomic::{AtomicFile, remove_temporary_files, same_destination, same_file};
pub use job::{
    ChecksSpec, Job, JobError, JobSpec, MAX_JOB_BYTES, OutputSpec, STDIN, read_job_text,
};
pub use writers::{Format, TrajectoryWriter};

use std::path::PathBuf;

/// Failures of reading or writing files.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The operating system refused a read or write.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The path cannot be used as asked.
    #[error("{}: {reason}", path.display())]
    Invalid {
        /// The file concerned.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// A value to be written is NaN or infinite (never written: the file is dropped).
    #[error("refusing to write a non-finite value ({value}) in column {column} at t = {t} s")]
    NonFinite {
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
        /// Time of the sample, s.
        t: f64,
    },
    /// The writer was told one sample count and given another.
    #[error("the writer was given {written} samples where {announced} were announced")]
    CountMismatch {
        /// Samples announced in the header.
        announced: u64,
        /// Samples written.
        written: u64,
    },
}
