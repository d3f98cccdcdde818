//! Motion profiles: rest-to-rest laws s(t) on the arc length.
//!
//! Every law covers a length L (m) from rest to rest in a duration T (s) computed in
//! closed form, within its limits (speed v_max in m/s, acceleration a_max and
//! deceleration d_max in m/s², jerk j_max in m/s³), and implements [`Profile`]:
//! - [`Trapezoidal`]: constant acceleration, cruise, constant deceleration
//!   (triangular when v_max is not reached);
//! - [`ModifiedTrapezoidal`]: the cam-design law with sine acceleration ramps;
//! - [`SCurve`]: the jerk-limited 7-phase law, time-optimal;
//! - [`Polynomial`] (3-4-5, 4-5-6-7) and [`Cycloidal`]: cam laws for a given duration or
//!   the shortest one that respects given limits.
//!
//! [`ProfileSpec`] is the job file's `[profile]` table; [`ProfileSpec::build`] makes
//! the law. Evaluation is a lookup over at most 7 phases plus a closed-form
//! expression, right-continuous at switch times, held outside [0, T], and never
//! allocates.

mod traits;

/// Implements [`Profile`] for a struct with an `acd: Acd` field.
macro_rules! impl_profile_via_acd {
    ($ty:ty, $kind:literal) => {
        impl $crate::profile::Profile for $ty {
            fn length(&self) -> f64 {
                self.acd.length()
            }
            fn duration(&self) -> f64 {
                self.acd.duration()
            }
            fn eval(&self, t: f64) -> $crate::profile::ProfileSample {
                self.acd.eval(t)
            }
            fn eval4(&self, t: [f64; 4]) -> [$crate::profile::ProfileSample; 4] {
                let x = &self.acd;
                [x.eval(t[0]), x.eval(t[1]), x.eval(t[2]), x.eval(t[3])]
            }
            fn peaks(&self) -> $crate::profile::ProfilePeaks {
                self.acd.peaks()
            }
            fn switch_times(&self) -> &[f64] {
                self.acd.switch_times()
            }
            fn kind(&self) -> &'static str {
                $kind
            }
        }
    };
}

/// Implements [`Profile`] for a struct with a `cam: Cam` field.
macro_rules! impl_profile_via_cam {
    ($ty:ty) => {
        impl $crate::profile::Profile for $ty {
            fn length(&self) -> f64 {
                self.cam.length()
            }
            fn duration(&self) -> f64 {
                self.cam.duration()
            }
            fn eval(&self, t: f64) -> $crate::profile::ProfileSample {
                self.cam.eval(t)
            }
            fn eval4(&self, t: [f64; 4]) -> [$crate::profile::ProfileSample; 4] {
                let x = &self.cam;
                [x.eval(t[0]), x.eval(t[1]), x.eval(t[2]), x.eval(t[3])]
            }
            fn peaks(&self) -> $crate::profile::ProfilePeaks {
                self.cam.peaks()
            }
            fn switch_times(&self) -> &[f64] {
                self.cam.switch_times()
            }
            fn kind(&self) -> &'static str {
                self.cam.kind()
            }
        }
    };
}

use impl_profile_via_acd;
use impl_profile_via_cam;

mod acd;
mod cam;
mod cycloidal;
mod error;
mod modified_trapezoidal;
mod polynomial;
mod scurve;
mod spec;
mod trapezoidal;

pub use cam::CamLimits;
pub use cycloidal::Cycloidal;
pub use error::{MAX_VALUE, MIN_VALUE, ProfileError};
pub use modified_trapezoidal::{CLASSIC_RAMP_FRACTION, ModifiedTrapezoidal};
pub use polynomial::{Polynomial, PolynomialOrder};
pub use scurve::SCurve;
pub use spec::{ProfileKind, ProfileSpec};
pub use traits::{Profile, ProfilePeaks, ProfileSample};
pub use trapezoidal::Trapezoidal;
