//! The planner: path + profile + arm → a checked, time-sampled joint trajectory.
//!
//! At time t: s = s(t) from the profile → u = u(s) by arc-length inversion → C(u),
//! C', C'', C''' → p, ṗ, p̈, p⃛ (see [`Sampler::at`]) → IK on the kept branch with θ3
//! unwrapped → q̇ = J⁻¹ṗ, q̈ = J⁻¹(p̈ − J̇q̇), q⃛. Time maps to s through the
//! profile, never by proportion (the paper's eq. 18 holds only at constant speed).

mod check;
mod peaks;
mod run;
mod sample;
mod summary;
mod trajectory;

pub use check::{
    Checker, Place, RESOLUTION, Report, STEP_FACTOR, SingularityMargin, SingularityThresholds,
    Violation, ViolationKind,
};
pub(crate) use run::invalid_threshold;
pub(crate) use run::valid_rate;
pub use run::{
    CHECK_INSTANTS, DEFAULT_MAX_SAMPLES, DEFAULT_RATE, Encoder, MAX_RATE, MIN_RATE, Outcome,
    RunOptions, Sink, check_rate, fit, guard_count, run,
};
pub use sample::{COLUMNS, Sample};
pub use summary::{JointSummary, Summary};
pub use trajectory::{Sampler, Samples, Trajectory};

use crate::io::IoError;
use crate::kinematics::KinematicsError;
use crate::math::{Num, short};

/// Failures of planning.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// The arm cannot follow the path at a place (unreachable, singular, …).
    #[error("at {place}: {source}")]
    Kinematics {
        /// Where.
        place: Place,
        /// Why.
        source: KinematicsError,
    },
    /// The path evaluates to NaN or infinity at a place.
    #[error("the path is not finite at {place}{}", reason.as_ref().map(|r| format!(": {r}")).unwrap_or_default())]
    NonFinitePath {
        /// Where.
        place: Place,
        /// The path's own explanation, if it has one.
        reason: Option<String>,
    },
    /// |C'(u)| = 0 while moving: the path parameter is stationary (a cusp of the
    /// parametrisation, e.g. repeated Bézier control points).
    #[error(
        "the path's parameter speed |C'(u)| is zero or nearly zero at {place} while the tool moves: a cusp, or a parametrisation that stops there; remove repeated control points, split the path there, or reparametrise it"
    )]
    StationaryParameter {
        /// Where.
        place: Place,
    },
    /// A joint angle turns by a finite amount within a vanishing step of the path:
    /// in practice the heading θ3 where the path passes through the yaw axis.
    #[error(
        "a joint angle turns by {jump:.3} rad within a tiny step near s = {} m: the path passes through (or too close to) the yaw axis, where the heading theta3 is undefined",
        crate::math::fixed(*s, 6)
    )]
    AngleJump {
        /// Arc length, m.
        s: f64,
        /// Angle change, rad.
        jump: f64,
    },
    /// The arm, or the singularity guard, of a trajectory fails its `validate()`.
    #[error("the arm: {0}")]
    Arm(#[source] KinematicsError),
    /// The profile was built for another length than the path's.
    #[error("the profile covers {profile} m but the path is {path} m long")]
    LengthMismatch {
        /// Path length, m.
        path: f64,
        /// Profile length, m.
        profile: f64,
    },
    /// A time scale outside (0, 1e6].
    #[error("time scale {} is invalid: it must be a finite number in (0, 1e6]", Num(*value))]
    InvalidTimeScale {
        /// The value.
        value: f64,
    },
    /// A sampling rate that is not a finite positive number.
    #[error("output.rate = {} Hz is invalid: it must be a number of Hz in [{:e}, {:e}]", short(*value), MIN_RATE, MAX_RATE)]
    InvalidRate {
        /// The value, Hz.
        value: f64,
    },
    /// An option out of range.
    #[error("{field} = {} is invalid: it must be {valid}", Num(*value))]
    InvalidOption {
        /// The option's name.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is valid.
        valid: &'static str,
    },
    /// The run would produce more samples than allowed.
    #[error(
        "the plan would produce {}{} samples ({} s at {} Hz), more than the limit of {limit}; lower the rate or raise the limit (output.max_samples or --max-samples)",
        if *samples >= u64::MAX as f64 { "about " } else { "" },
        short(*samples),
        short(*duration),
        Num(*rate)
    )]
    TooManySamples {
        /// Samples the run would produce: exact below 2⁶⁴, else duration · rate
        /// (printed as "about …").
        samples: f64,
        /// The limit.
        limit: u64,
        /// Rate, Hz.
        rate: f64,
        /// Duration, s.
        duration: f64,
    },
    /// Fitting to the joint limits did not converge.
    #[error(
        "fitting to the joint limits did not converge after {passes} passes (time scale {scale})"
    )]
    FitFailed {
        /// Passes made.
        passes: u32,
        /// The last time scale tried.
        scale: f64,
    },
    /// Writing the output failed.
    #[error(transparent)]
    Io(#[from] IoError),
    /// A consumer of the samples (other than a file writer) refused one.
    #[error("{0}")]
    Output(String),
}

#[cfg(test)]
mod tests {
    use super::PlanError;

    /// Numbers in the planner's messages print in a few characters however large
    /// (found by the hunter: hundreds of digits), ordinary ones as before.
    #[test]
    fn messages_print_numbers_short() {
        let e = PlanError::AngleJump { s: 0.25, jump: 3.0 };
        assert!(e.to_string().contains("near s = 0.250000 m"), "{e}");
        let e = PlanError::AngleJump {
            s: 1e300,
            jump: 3.0,
        };
        assert!(e.to_string().contains("near s = 1e300 m"), "{e}");
        let e = PlanError::InvalidTimeScale { value: 1e300 };
        assert!(
            e.to_string().starts_with("time scale 1e300 is invalid"),
            "{e}"
        );
        let e = PlanError::InvalidOption {
            field: "x",
            value: -1e300,
            valid: "> 0",
        };
        assert!(e.to_string().starts_with("x = -1e300 is invalid"), "{e}");
        // The real count where the integer count saturates: 1e300 s at 1 kHz.
        let e = PlanError::TooManySamples {
            samples: 1e303,
            limit: 20_000_000,
            rate: 1000.0,
            duration: 1e300,
        };
        assert!(
            e.to_string().starts_with(
                "the plan would produce about 1.000e303 samples (1.000e300 s at 1000 Hz)"
            ),
            "{e}"
        );
        let e = PlanError::TooManySamples {
            samples: 1001.0,
            limit: 1000,
            rate: 1000.0,
            duration: 1.0,
        };
        assert!(
            e.to_string()
                .starts_with("the plan would produce 1001 samples (1 s at 1000 Hz)"),
            "{e}"
        );
    }
}
