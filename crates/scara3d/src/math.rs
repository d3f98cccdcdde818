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

/// The unit vector along `v`, for any finite non-zero `v` however long or short: `v`
/// is divided by its largest |component| before the norm is taken, so |v|² neither
/// overflows (a normal of length 1e200) nor underflows (1e-300), and the result is
/// `v / |v|` to rounding. `None` when `v` is zero or not finite.
#[must_use]
pub fn unit(v: &Vec3) -> Option<Vec3> {
    if !is_finite3(v) {
        return None;
    }
    let m = v.x.abs().max(v.y.abs()).max(v.z.abs());
    if m == 0.0 {
        return None;
    }
    // Every component of w lies in [-1, 1] and one is ±1, so 1 ≤ |w| ≤ √3.
    let w = v / m;
    Some(w / w.norm())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_of_any_finite_non_zero_vector() {
        let v = Vec3::new(3.0, -4.0, 12.0);
        let want = Vec3::new(3.0, -4.0, 12.0) / 13.0;
        // From the largest doubles down to subnormals: |v|² would overflow or
        // underflow for most of these.
        for scale in [1.0, 1e300, 1e200, 1e-200, 1e-300, 1e-310, f64::MAX / 13.0] {
            let u = unit(&(v * scale)).unwrap();
            assert!((u - want).norm() < 4e-16, "{scale:e}: {u:?}");
        }
        let all = f64::MAX;
        let u = unit(&Vec3::new(all, all, -all)).unwrap();
        let third = 1.0 / 3f64.sqrt();
        assert!(
            (u - Vec3::new(third, third, -third)).norm() < 4e-16,
            "{u:?}"
        );
        let tiny = unit(&Vec3::new(0.0, 5e-324, 0.0)).unwrap();
        assert_eq!(tiny, Vec3::y());
        assert_eq!(unit(&Vec3::zeros()), None);
        assert_eq!(unit(&Vec3::new(f64::NAN, 1.0, 0.0)), None);
        assert_eq!(unit(&Vec3::new(0.0, f64::INFINITY, 0.0)), None);
    }
}
