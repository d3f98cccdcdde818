//! The planner: path + profile + arm → a checked, time-sampled joint trajectory.

mod sample;

pub use sample::{COLUMNS, Sample};
