//! # scara3d — exact motion planning for 3D SCARA arms
//!
//! The arm: two links (lengths L1, L2) in a vertical plane that yaws about a vertical
//! axis through the shoulder point `base` (the geometry of Marlin's TPARA and of
//! Dobot- and uArm-style arms, whose forearm motor angle is absolute).
//!
//! ## Conventions
//! - Lengths in metres, time in seconds, angles in radians everywhere in the library
//!   and in every output. Input files accept degrees only under keys ending in `_deg`.
//! - World frame z up. `θ1` is the elevation of link 1 above the horizontal, `θ2` the
//!   ABSOLUTE elevation of link 2 above the horizontal, `θ3` the heading of the arm
//!   plane measured from +y toward +x.
//! - Forward kinematics, with the tool offset (d_r, d_z):
//!   r = L1 cos θ1 + L2 cos θ2 + d_r, x = x0 + r sin θ3, y = y0 + r cos θ3,
//!   z = z0 + L1 sin θ1 + L2 sin θ2 + d_z.
//!
//! ## Errata in the source paper that this crate corrects
//! 1. Eq. 13 prints z = ρ sin φ; the spherical mapping is z = ρ sin θ (θ = elevation).
//! 2. Eq. 18 maps time to arc length by proportion, which holds only at constant
//!    speed; the planner maps time → s(t) → u(s) exactly.
//! 3. Eq. 20 divides by |S| (the position) where |S'| belongs and drops the
//!    centripetal acceleration; the planner uses p̈ = C'' u̇² + C' ü.
//! 4. Eq. 23, row 2, column 2 of J̇ prints L1 where L2 belongs: −L2 C3 C2 θ̇2.
//! 5. J⁻¹ has a closed form (see [`kinematics`]); no numeric inversion is needed.
//!
//! ## Modules
//! - [`kinematics`]: the arm, FK, IK on all four branches, J, J⁻¹, J̇.
//! - [`expr`]: user formulas with exact derivatives (order-3 automatic differentiation).
//! - [`path`]: curves with exact derivatives, arc length and its inverse.
//! - [`profile`]: rest-to-rest motion laws on the arc length.
//! - [`plan`]: path + profile + arm → a checked, time-sampled joint trajectory.
//! - [`io`]: job files and trajectory writers (CSV, JSON, NPY).

pub mod error;
pub mod expr;
pub mod io;
pub mod kinematics;
pub mod math;
pub mod path;
pub mod plan;
#[cfg(feature = "plot")]
pub mod plot;
pub mod profile;
mod serde_arrays;
mod serde_names;

pub use error::Error;
pub use math::{CartesianState, JointState, Joints, Mat3, Vec3};
