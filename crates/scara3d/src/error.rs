//! The crate-wide error: one variant per domain, each wrapping that domain's enum.

/// Any error scara3d reports. Each domain has its own enum; this one wraps them so a
/// caller (the CLI) can handle every failure in one place.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An I/O failure, with the file it concerns.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: std::path::PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}
