//! Kinematics of the 3D SCARA arm: the arm model, closed-form forward and inverse
//! kinematics on all four branches, the Jacobian J, det J, J⁻¹ (closed form), J̇, and
//! the maps between Cartesian and joint states up to jerk.
//!
//! ## Conventions
//! Lengths in m, angles in rad, time in s. World frame z up; the yaw axis is vertical
//! through the shoulder `base = (x0, y0, z0)`. θ1 is the elevation of link 1 above
//! the horizontal, θ2 the ABSOLUTE elevation of link 2, θ3 the heading of the arm plane
//! from +y toward +x. The tool sits `d_r` further out and `d_z` higher than the wrist.
//!
//! ```text
//! r = L1 cos θ1 + L2 cos θ2 + d_r
//! x = x0 + r sin θ3,   y = y0 + r cos θ3,   z = z0 + L1 sin θ1 + L2 sin θ2 + d_z
//! ```
//!
//! Branches: reach front (θ3 = atan2(dx, dy)) or back (θ3 + π, the arm leans over the
//! yaw axis) × elbow up (θ2 − θ1 < 0) or down (θ2 − θ1 > 0).
//!
//! Singularities: det J = r · L1 · L2 · sin(θ2 − θ1) vanishes on the yaw axis (r = 0,
//! heading undefined) and with the arm stretched or folded (the workspace boundary).
//! [`Arm::singularity`] measures both; [`SingularityGuard`] refuses J⁻¹ near them with
//! an error, never Inf or NaN.
//!
//! Errata of the paper corrected here: J̇ row 2, column 2 is
//! `L2 S3 S2 θ̇3 − L2 C3 C2 θ̇2` (the paper prints L1); J⁻¹ has the closed form in
//! [`Arm::jacobian_inverse`].
//!
//! No function in this module allocates on the heap, except error messages.
//!
//! Input checking: the fallible functions ([`Arm::inverse`], [`Arm::inverse_state`],
//! [`Arm::jacobian_inverse`], [`Arm::try_forward`], [`Arm::validate`]) refuse NaN and
//! ±∞ with [`KinematicsError::NonFinite`] or a validation error. The infallible pure
//! maps ([`Arm::forward`], [`Arm::jacobian`], [`Arm::jacobian_det`],
//! [`Arm::jacobian_dot`], [`Arm::singularity`]) are the unchecked fast paths: finite
//! in, finite out; check untrusted input first with [`check_finite3`].
//!
//! ```
//! use scara3d::kinematics::{Arm, Branch};
//! use scara3d::Vec3;
//! let arm = Arm::new(0.30, 0.25)?;
//! let p = Vec3::new(0.3, 0.2, 0.1);
//! let q = arm.inverse(&p, Branch::default())?;
//! assert!((arm.forward(&q) - p).norm() < 1e-12);
//! # Ok::<(), scara3d::kinematics::KinematicsError>(())
//! ```

mod arm;
mod error;
mod forward;
mod inverse;
mod jacobian;
pub(crate) mod lanes;
#[cfg(target_arch = "x86_64")]
pub(crate) mod lanes_avx2;
mod limits;
pub(crate) mod sincos_lanes;

/// The joints' names in messages, joint 1 first.
pub(crate) const THETA: [&str; 3] = ["theta1", "theta2", "theta3"];
mod spec;
#[cfg(test)]
pub(crate) mod test_util;
pub(crate) mod trig;
mod trig_tables;

pub use arm::{
    Arm, Branch, Elbow, MAX_LINK, MIN_LINK, Reach, Singularity, SingularityGuard, ToolOffset,
};
pub use error::{KinematicsError, Num, Rate, Side, SingularityKind};
pub use forward::check_finite3;
pub use inverse::{BatchError, IkSolution, IkSolutions, MAX_UNWRAPPED_ANGLE, REACH_TOLERANCE};
pub use jacobian::PoseJacobian;
pub(crate) use lanes::LANES;
pub use limits::JointLimits;
pub use spec::{ArmSpec, LimitsSpec, YAW_TURNS, arm_from_toml};
