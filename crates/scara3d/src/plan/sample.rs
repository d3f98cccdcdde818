//! One time sample of a planned trajectory.

use crate::math::{CartesianState, JointState};

/// The state of the motion at one instant: time, arc length, curve parameter, the
/// Cartesian state of the tool point and the joint state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Time since the start of the motion, s.
    pub t: f64,
    /// Distance travelled along the path, m.
    pub s: f64,
    /// Speed along the path ṡ (the profile's, after time scaling), m/s.
    pub sd: f64,
    /// Curve parameter u(s) (the path's own parameter: t of a parametric path,
    /// u of a Bézier, …).
    pub u: f64,
    /// Tool position, velocity, acceleration and jerk in the world frame.
    pub cart: CartesianState,
    /// Joint angles and their first three time derivatives.
    pub joints: JointState,
}

/// Column names of a trajectory row, in order. The first 20 are the contract of
/// DESIGN.md (SI units, radians: `omega` = joint velocity, `alpha` = joint
/// acceleration); the rest follow them: the curve parameter `u`, the Cartesian jerk
/// `jx, jy, jz` (m/s³) and the joint jerks `jerk1..3` (rad/s³).
pub const COLUMNS: [&str; 27] = [
    "t", "s", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "theta1", "theta2", "theta3",
    "omega1", "omega2", "omega3", "alpha1", "alpha2", "alpha3", "u", "jx", "jy", "jz", "jerk1",
    "jerk2", "jerk3",
];

impl Sample {
    /// The sample as a row of [`COLUMNS`].
    #[must_use]
    pub fn row(&self) -> [f64; 27] {
        let c = &self.cart;
        let q = &self.joints;
        [
            self.t, self.s, c.p.x, c.p.y, c.p.z, c.v.x, c.v.y, c.v.z, c.a.x, c.a.y, c.a.z, q.q.x,
            q.q.y, q.q.z, q.qd.x, q.qd.y, q.qd.z, q.qdd.x, q.qdd.y, q.qdd.z, self.u, c.j.x, c.j.y,
            c.j.z, q.qddd.x, q.qddd.y, q.qddd.z,
        ]
    }
}
