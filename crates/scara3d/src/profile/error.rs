//! The error every profile constructor and the `[profile]` table report.

/// Why a motion profile could not be built. Every message names the job-file field
/// (`profile.a_max`, …), the value given and what would be valid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// A limit or duration that is zero, negative, NaN or infinite.
    #[error("profile.{field} = {value} {unit} is invalid: it must be a finite number > 0", value = crate::math::Num(*value))]
    InvalidLimit {
        /// The field, e.g. `"a_max"`.
        field: &'static str,
        /// The value given, in `unit`.
        value: f64,
        /// The unit of the field, e.g. `"m/s²"`.
        unit: &'static str,
    },
    /// A limit or duration of a profile table outside [[`MIN_VALUE`], [`MAX_VALUE`]]
    /// (SI units): beyond it the law's times and peaks (products of up to three of
    /// them) leave the range of floating point or of the checks' grids (found by
    /// review: v_max = a_max = 1e155 planned with an infinite peak acceleration,
    /// 1e250 failed with a NaN jerk, j_max = 1e-300 read as a duration of 0).
    #[error(
        "profile.{field} = {value} {unit} is out of range: give a value between {:e} and {:e} {unit}",
        MIN_VALUE,
        MAX_VALUE,
        value = crate::math::Num(*value)
    )]
    OutOfRange {
        /// The field, e.g. `"v_max"`.
        field: &'static str,
        /// The value given, in `unit`.
        value: f64,
        /// The unit of the field.
        unit: &'static str,
    },
    /// A path length that is negative, NaN or infinite (0 is a valid zero-length move).
    #[error("the path length L = {} m is invalid: it must be finite and >= 0", crate::math::Num(*value))]
    InvalidLength {
        /// The length given, m.
        value: f64,
    },
    /// A key the type needs is missing.
    #[error("profile.{field} is required by type \"{kind}\"{when}")]
    MissingKey {
        /// The missing field, e.g. `"j_max"`.
        field: &'static str,
        /// The job-file name of the profile type.
        kind: &'static str,
        /// When it is required (empty, or e.g. `" when profile.duration is not given"`).
        when: &'static str,
    },
    /// A key the type does not use (rejected rather than silently ignored).
    #[error("profile.{field} is not used by type \"{kind}\"{hint}")]
    UnusedKey {
        /// The field given, e.g. `"j_max"`.
        field: &'static str,
        /// The job-file name of the profile type.
        kind: &'static str,
        /// What to use instead (empty, or e.g. `"; use \"s-curve\" for a jerk limit"`).
        hint: &'static str,
    },
    /// A profile type name that is not one of [`crate::profile::ProfileKind::ALL`].
    #[error(
        "unknown profile type \"{name}\"; valid types: \"trapezoidal\", \
         \"modified-trapezoidal\", \"s-curve\", \"polynomial-345\", \"polynomial-4567\", \
         \"cycloidal\""
    )]
    UnknownType {
        /// The name given.
        name: String,
    },
    /// Limits so far apart that the motion is not representable in `f64` (e.g. a
    /// duration or a peak that would overflow).
    #[error(
        "the motion over L = {} m is not representable: its {quantity} would be \
         {}; bring the limits (and the duration) closer to the length's scale",
        crate::math::Num(*length),
        crate::math::Num(*value)
    )]
    NotRepresentable {
        /// The length, m.
        length: f64,
        /// What overflows, e.g. `"duration (s)"` or `"peak jerk (m/s³)"`.
        quantity: &'static str,
        /// The value it would take.
        value: f64,
    },
    /// A given duration shorter than a given limit allows.
    #[error(
        "profile.duration = {} s is too short for type \"{kind}\": \
         profile.{limit} = {} {unit} needs a duration of at least {} s",
        crate::math::apart(*duration, *shortest),
        crate::math::Num(*value),
        crate::math::up(*shortest)
    )]
    DurationTooShort {
        /// The job-file name of the profile type.
        kind: &'static str,
        /// The duration given, s.
        duration: f64,
        /// The limit that is broken, e.g. `"v_max"`.
        limit: &'static str,
        /// The value of that limit, in `unit`.
        value: f64,
        /// The unit of that limit.
        unit: &'static str,
        /// The shortest duration that respects every given limit, s.
        shortest: f64,
    },
}

/// The smallest limit or duration a profile table takes, in SI units (m/s, m/s²,
/// m/s³, s).
pub const MIN_VALUE: f64 = 1e-12;
/// The largest limit or duration a profile table takes, in SI units.
pub const MAX_VALUE: f64 = 1e12;

/// Checks that a limit or duration is finite and > 0.
pub(crate) fn check_positive(
    field: &'static str,
    value: f64,
    unit: &'static str,
) -> Result<f64, ProfileError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ProfileError::InvalidLimit { field, value, unit })
    }
}

/// Checks that a path length is finite and ≥ 0.
pub(crate) fn check_length(value: f64) -> Result<f64, ProfileError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ProfileError::InvalidLength { value })
    }
}
