//! Trajectory plots (PNG or SVG): joint angles, joint velocities, joint
//! accelerations and (when the samples carry them) joint jerks against time, the tool
//! path in 3D and from above, the arm drawn at a few instants.
//!
//! Compiled with the crate feature `plot` (on by default). Text is drawn with the
//! bundled DejaVu Sans Mono font through plotters' `ab_glyph` backend, so nothing
//! needs system font libraries.
//!
//! - [`PlotData`] holds the samples (t in s, tool position in m, joint angles in rad,
//!   joint velocities in rad/s, joint accelerations in rad/s², optionally joint jerks
//!   in rad/s³).
//!   [`PlotData::from_csv_path`] streams a trajectory CSV and decimates it while it
//!   reads ([`PlotDecimator`]: per time bucket it keeps the samples holding each
//!   series' minimum and maximum, plus the first and last sample), so memory stays
//!   bounded however long the file is.
//! - [`render`] draws the picture; the output format follows the file extension
//!   (`.png` or `.svg`) and the file is written atomically.
//!
//! ```no_run
//! use scara3d::plot::{render, ArmGeometry, PlotData, PlotOptions};
//! let data = PlotData::from_csv_path("helix.csv".as_ref())?;
//! let options = PlotOptions {
//!     arm: Some(ArmGeometry { l1: 0.30, l2: 0.25, ..ArmGeometry::default() }),
//!     ..PlotOptions::default()
//! };
//! render(&data, &options, "helix.png".as_ref())?;
//! # Ok::<(), scara3d::plot::PlotError>(())
//! ```

mod csv;
mod data;
mod geometry;
mod render;

pub use data::{DEFAULT_MAX_POINTS, PlotData, PlotDecimator};
pub use geometry::{ArmGeometry, ArmPose};
pub use render::{PlotFormat, render};

use std::path::PathBuf;

/// The columns [`PlotData::from_csv_path`] needs, by header name (any order; other
/// columns may be present and are ignored).
pub const REQUIRED_COLUMNS: [&str; 13] = [
    "t", "x", "y", "z", "theta1", "theta2", "theta3", "omega1", "omega2", "omega3", "alpha1",
    "alpha2", "alpha3",
];

/// The joint-jerk columns of a trajectory CSV (`plan` writes them after the
/// contract's columns): when all three are present, [`PlotData::from_csv_path`] reads
/// them and the plot has a jerk panel; when none is, it has not.
pub const JERK_COLUMNS: [&str; 3] = ["jerk1", "jerk2", "jerk3"];

/// Any failure of reading plot data or drawing a plot.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The CSV header lacks a column the plot needs.
    #[error(
        "{path}: line 1: the header has no column `{column}` (needed: {})",
        REQUIRED_COLUMNS.join(",")
    )]
    MissingColumn {
        /// The CSV file.
        path: PathBuf,
        /// The missing column name.
        column: &'static str,
    },
    /// A field of the CSV could not be used.
    #[error("{path}: line {line}, column {column} (`{name}`): {reason}")]
    Field {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// 1-based column number.
        column: usize,
        /// The column's header name.
        name: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// A line of the CSV is malformed as a whole (empty header, wrong field count,
    /// not UTF-8, duplicated header name).
    #[error("{path}: line {line}: {reason}")]
    Line {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// A sample given to [`PlotData`] or [`PlotDecimator`] is unusable.
    #[error("plot data: sample {index}: {field} = {value}: {reason}")]
    Sample {
        /// 0-based sample index.
        index: usize,
        /// The field, e.g. `theta2` or `t`.
        field: String,
        /// The offending value.
        value: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// A plot option is out of range.
    #[error("plot options: {field} = {value}: {reason}")]
    Option {
        /// The option, e.g. `width` or `arm.l1`.
        field: String,
        /// The offending value.
        value: String,
        /// What would be valid.
        reason: String,
    },
    /// The output file name does not end in a supported extension.
    #[error("{path}: unsupported plot format {extension:?}; valid: .png, .svg")]
    Format {
        /// The requested output file.
        path: PathBuf,
        /// Its extension (empty when it has none).
        extension: String,
    },
    /// plotters failed while drawing or encoding.
    #[error("{path}: drawing the plot failed: {reason}")]
    Draw {
        /// The requested output file.
        path: PathBuf,
        /// The backend's message.
        reason: String,
    },
}

/// Joint limits drawn as dashed horizontal lines in the joint panels. Every entry is
/// optional; [`Default`] draws none.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlotLimits {
    /// `[min, max]` of θ1, θ2, θ3, rad.
    pub position: [Option<[f64; 2]>; 3],
    /// Largest |ω| of joints 1..3, rad/s (drawn at ±value).
    pub velocity: [Option<f64>; 3],
    /// Largest |α| of joints 1..3, rad/s² (drawn at ±value).
    pub acceleration: [Option<f64>; 3],
    /// Largest |jerk| of joints 1..3, rad/s³ (drawn at ±value in the jerk panel).
    pub jerk: [Option<f64>; 3],
}

impl PlotLimits {
    /// Checks every given limit: finite, `min ≤ max`, maxima > 0.
    pub fn validate(&self) -> Result<(), PlotError> {
        for (j, p) in self.position.iter().enumerate() {
            if let Some([lo, hi]) = *p
                && !(lo.is_finite() && hi.is_finite() && lo <= hi)
            {
                return Err(option_error(
                    format!("limits.position[{j}]"),
                    format!("[{lo}, {hi}]"),
                    "must be finite [min, max] with min ≤ max (rad)",
                ));
            }
        }
        for (name, values, unit) in [
            ("velocity", &self.velocity, "rad/s"),
            ("acceleration", &self.acceleration, "rad/s²"),
            ("jerk", &self.jerk, "rad/s³"),
        ] {
            for (j, v) in values.iter().enumerate() {
                if let Some(v) = *v
                    && !(v.is_finite() && v > 0.0)
                {
                    return Err(option_error(
                        format!("limits.{name}[{j}]"),
                        v.to_string(),
                        &format!("must be a finite maximum > 0 ({unit})"),
                    ));
                }
            }
        }
        Ok(())
    }
}

impl From<&crate::kinematics::JointLimits> for PlotLimits {
    /// The position, velocity, acceleration and jerk limits of an arm.
    fn from(l: &crate::kinematics::JointLimits) -> Self {
        PlotLimits {
            position: l.position,
            velocity: l.velocity,
            acceleration: l.acceleration,
            jerk: l.jerk,
        }
    }
}

/// Smallest accepted image side, pixels.
pub const MIN_SIDE: u32 = 600;
/// Largest accepted image side, pixels.
pub const MAX_SIDE: u32 = 8192;

/// What to draw and how large.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotOptions {
    /// Joint limits to draw as lines.
    pub limits: PlotLimits,
    /// The arm's geometry; when given, the arm is drawn at a few instants.
    pub arm: Option<ArmGeometry>,
    /// Image width, pixels (SVG: user units), in [`MIN_SIDE`, `MAX_SIDE`].
    pub width: u32,
    /// Image height, pixels (SVG: user units), in [`MIN_SIDE`, `MAX_SIDE`].
    pub height: u32,
    /// Title above the panels; `None` draws a generic one.
    pub title: Option<String>,
}

impl Default for PlotOptions {
    /// 1600 × 1000 pixels, no limits, no arm, the generic title.
    fn default() -> Self {
        PlotOptions {
            limits: PlotLimits::default(),
            arm: None,
            width: 1600,
            height: 1000,
            title: None,
        }
    }
}

impl PlotOptions {
    /// Checks the size, the limits and the arm geometry.
    pub fn validate(&self) -> Result<(), PlotError> {
        for (field, v) in [("width", self.width), ("height", self.height)] {
            if !(MIN_SIDE..=MAX_SIDE).contains(&v) {
                return Err(option_error(
                    field.to_string(),
                    v.to_string(),
                    &format!("must be between {MIN_SIDE} and {MAX_SIDE} pixels"),
                ));
            }
        }
        self.limits.validate()?;
        if let Some(arm) = &self.arm {
            arm.validate()?;
        }
        Ok(())
    }
}

fn option_error(field: String, value: String, reason: &str) -> PlotError {
    PlotError::Option {
        field,
        value,
        reason: reason.to_string(),
    }
}
