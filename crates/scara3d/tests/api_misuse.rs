//! The library's API under inputs that its constructors and `validate()` would
//! refuse, built by hand (found by review, helper 41): each is refused with an
//! error naming what is wrong, never a panic and never a NaN inside an `Ok`.

use scara3d::Vec3;
use scara3d::kinematics::{Arm, Branch, KinematicsError, SingularityGuard};
use scara3d::path::{Line, Path};
use scara3d::plan::{PlanError, Trajectory};
use scara3d::profile::{Profile, ProfilePeaks, ProfileSample, Trapezoidal};

fn line() -> Path {
    let c = Line::new(Vec3::new(0.25, 0.15, 0.05), Vec3::new(0.2, 0.3, 0.1)).unwrap();
    Path::new(Box::new(c), 1e-10).unwrap()
}

/// A profile written by a user (the trait is public) whose length or duration
/// lies: the motion of a trapezoid, with the two figures given.
#[derive(Debug)]
struct Lying {
    inner: Trapezoidal,
    length: f64,
    duration: f64,
}

impl Profile for Lying {
    fn length(&self) -> f64 {
        self.length
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn eval(&self, t: f64) -> ProfileSample {
        self.inner.eval(t)
    }
    fn peaks(&self) -> ProfilePeaks {
        self.inner.peaks()
    }
    fn switch_times(&self) -> &[f64] {
        self.inner.switch_times()
    }
    fn kind(&self) -> &'static str {
        "lying"
    }
}

fn trajectory(
    arm: Arm,
    guard: SingularityGuard,
    length: Option<f64>,
    duration: Option<f64>,
) -> Result<Trajectory, PlanError> {
    let path = line();
    let inner = Trapezoidal::new(path.length(), 0.1, 1.0, 1.0).unwrap();
    let profile = Lying {
        length: length.unwrap_or(path.length()),
        duration: duration.unwrap_or(inner.duration()),
        inner,
    };
    Trajectory::new(arm, Branch::default(), path, Box::new(profile), guard)
}

/// A duration of −1 made the checks panic (`clamp` with min > max); NaN lengths
/// and durations passed.
#[test]
fn a_profile_whose_duration_or_length_is_not_a_number_is_refused() {
    let ok = || (Arm::default(), SingularityGuard::default());
    for d in [-1.0, f64::NAN, f64::INFINITY, 0.0] {
        let (arm, guard) = ok();
        let e = trajectory(arm, guard, None, Some(d)).unwrap_err();
        assert!(matches!(e, PlanError::InvalidOption { .. }), "{d}: {e}");
        assert!(e.to_string().contains("the profile's duration"), "{e}");
    }
    for l in [f64::NAN, -1.0, 1e9] {
        let (arm, guard) = ok();
        let e = trajectory(arm, guard, Some(l), None).unwrap_err();
        assert!(matches!(e, PlanError::LengthMismatch { .. }), "{l}: {e}");
    }
    let (arm, guard) = ok();
    assert!(trajectory(arm, guard, None, None).is_ok());
}

/// An arm or a guard that fails `validate()` is refused by name (a NaN velocity
/// limit switched its check off; a NaN guard the refusal of J⁻¹).
#[test]
fn an_arm_or_guard_that_fails_validate_is_refused() {
    let mut arm = Arm::default();
    arm.limits.velocity[0] = Some(f64::NAN);
    let e = trajectory(arm, SingularityGuard::default(), None, None).unwrap_err();
    assert!(matches!(e, PlanError::Arm(_)), "{e}");
    let arm = Arm {
        l1: -1.0,
        ..Arm::default()
    };
    let e = trajectory(arm, SingularityGuard::default(), None, None).unwrap_err();
    assert!(e.to_string().contains("l1"), "{e}");
    let guard = SingularityGuard {
        min_radius: f64::NAN,
        ..SingularityGuard::default()
    };
    let e = trajectory(Arm::default(), guard, None, None).unwrap_err();
    assert!(e.to_string().contains("min_radius"), "{e}");
}

/// Times and rates that are not numbers of the motion: refused, not sampled at
/// NaN or ∞.
#[test]
fn nan_times_and_extreme_rates_and_scales_are_refused() {
    let t = trajectory(Arm::default(), SingularityGuard::default(), None, None).unwrap();
    assert!(matches!(
        t.sample(f64::NAN),
        Err(PlanError::InvalidOption { .. })
    ));
    assert!(t.sample(-1.0).is_ok() && t.sample(1e300).is_ok());
    for rate in [5e-324, 1e-7, 1e8, f64::NAN, 0.0] {
        assert!(
            matches!(t.sample_count(rate), Err(PlanError::InvalidRate { .. })),
            "{rate}"
        );
        assert!(t.samples(rate).is_err(), "{rate}");
        let mut buf = vec![scara3d::plan::Sample::default(); 4];
        assert!(t.sampler().fill(0, rate, &mut buf).is_err(), "{rate}");
    }
    let e = t.with_time_scale(5e-324).unwrap_err();
    assert!(matches!(e, PlanError::InvalidTimeScale { .. }), "{e}");
}

/// IK of an arm never validated, whose squared lengths overflow, gave NaN angles
/// inside an `Ok` on every branch: now the arm's own error, and no solutions.
#[test]
fn ik_of_an_unvalidated_arm_never_returns_nan() {
    let arm = Arm {
        l1: 1e300,
        l2: 1e300,
        ..Arm::default()
    };
    for branch in Branch::ALL {
        let e = arm.inverse(&Vec3::new(0.1, 0.3, 0.1), branch).unwrap_err();
        assert!(matches!(e, KinematicsError::InvalidArm { .. }), "{e}");
    }
    assert!(arm.solutions(&Vec3::new(0.1, 0.3, 0.1)).is_empty());
}
