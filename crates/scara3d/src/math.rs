//! Scalar and vector aliases and the state types shared by every module.
//!
//! Every length is in metres, every time in seconds and every angle in radians.

/// A 3-vector of `f64` (a point or a derivative of one, in metres and seconds).
pub type Vec3 = nalgebra::Vector3<f64>;

/// A 3×3 matrix of `f64` (Jacobians and their inverses and derivatives).
pub type Mat3 = nalgebra::Matrix3<f64>;

/// Joint angles `[θ1, θ2, θ3]` in radians: θ1 is the elevation of link 1 above the
/// horizontal, θ2 the ABSOLUTE elevation of link 2 above the horizontal, θ3 the
/// heading of the arm plane measured from +y toward +x.
pub type Joints = Vec3;

/// Position and its first three time derivatives of the tool point, in the world
/// frame (z up).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CartesianState {
    /// Position p, m.
    pub p: Vec3,
    /// Velocity ṗ, m/s.
    pub v: Vec3,
    /// Acceleration p̈, m/s².
    pub a: Vec3,
    /// Jerk p⃛, m/s³.
    pub j: Vec3,
}

/// Joint angles and their first three time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointState {
    /// Angles q = [θ1, θ2, θ3], rad.
    pub q: Joints,
    /// Angular velocities q̇, rad/s.
    pub qd: Vec3,
    /// Angular accelerations q̈, rad/s².
    pub qdd: Vec3,
    /// Angular jerks q⃛, rad/s³.
    pub qddd: Vec3,
}

/// True when every component of `v` is finite (neither NaN nor ±∞).
#[must_use]
#[inline]
pub fn is_finite3(v: &Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

/// A number in a short form for messages: plain when moderate, scientific when very
/// large or small (a 1e300-second motion or a 5e-324 Hz rate must not print
/// hundreds of digits).
pub(crate) fn short(x: f64) -> String {
    if x == 0.0 || (x.is_finite() && x.abs() >= 1e-4 && x.abs() < 1e6) {
        let s = format!("{x:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{x:.3e}")
    }
}
