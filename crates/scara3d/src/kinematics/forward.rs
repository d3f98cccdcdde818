//! Forward kinematics: joint angles → tool point.

use super::arm::Arm;
use super::error::KinematicsError;
use super::trig::sin_cos3;
use crate::math::{Joints, Vec3};

impl Arm {
    /// The tool point (world frame, m) for joint angles `q` = [θ1, θ2, θ3] (rad):
    ///
    /// ```text
    /// r = L1 cos θ1 + L2 cos θ2 + d_r
    /// x = x0 + r sin θ3,  y = y0 + r cos θ3,  z = z0 + L1 sin θ1 + L2 sin θ2 + d_z
    /// ```
    #[must_use]
    #[inline(always)]
    pub fn forward(&self, q: &Joints) -> Vec3 {
        let [s1, c1, s2, c2, s3, c3] = sin_cos3(q.x, q.y, q.z);
        let r = self.l1 * c1 + self.l2 * c2 + self.tool.d_r;
        Vec3::new(
            self.base.x + r * s3,
            self.base.y + r * c3,
            self.base.z + self.l1 * s1 + self.l2 * s2 + self.tool.d_z,
        )
    }
}

impl Arm {
    /// [`Arm::forward`] for untrusted input: errors with
    /// [`KinematicsError::NonFinite`] (naming `theta1`…`theta3`) when an angle is NaN
    /// or infinite, instead of returning NaN coordinates, and with
    /// [`KinematicsError::AngleTooLarge`] beyond
    /// [`MAX_UNWRAPPED_ANGLE`](super::MAX_UNWRAPPED_ANGLE), where the angle's
    /// digits are lost to its turns (found by review: `fk 1e300 0 0` printed noise).
    pub fn try_forward(&self, q: &Joints) -> Result<Vec3, KinematicsError> {
        check_finite3(super::THETA, q)?;
        for (field, v) in super::THETA.into_iter().zip([q.x, q.y, q.z]) {
            if v.abs() > super::MAX_UNWRAPPED_ANGLE {
                return Err(KinematicsError::AngleTooLarge {
                    field,
                    value: v,
                    max: super::MAX_UNWRAPPED_ANGLE,
                });
            }
        }
        Ok(self.forward(q))
    }
}

/// Errors with [`KinematicsError::NonFinite`] naming `names[i]` for the first
/// component of `v` that is NaN or infinite.
pub fn check_finite3(names: [&'static str; 3], v: &Vec3) -> Result<(), KinematicsError> {
    for (i, field) in names.into_iter().enumerate() {
        if !v[i].is_finite() {
            return Err(KinematicsError::NonFinite { field, value: v[i] });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn hand_computed_poses() {
        let arm = Arm::default(); // 0.30, 0.25
        // Stretched horizontally along +y.
        let p = arm.forward(&Joints::new(0.0, 0.0, 0.0));
        assert!((p - Vec3::new(0.0, 0.55, 0.0)).norm() < 1e-15);
        // Link 1 straight up, link 2 horizontal, heading +x.
        let p = arm.forward(&Joints::new(FRAC_PI_2, 0.0, FRAC_PI_2));
        assert!((p - Vec3::new(0.25, 0.0, 0.30)).norm() < 1e-15);
        // Base and tool offsets add as stated.
        let arm = Arm {
            base: Vec3::new(1.0, 2.0, 3.0),
            tool: super::super::ToolOffset {
                d_r: 0.05,
                d_z: -0.1,
            },
            ..Arm::default()
        };
        let p = arm.forward(&Joints::new(0.0, 0.0, 0.0));
        assert!((p - Vec3::new(1.0, 2.6, 2.9)).norm() < 1e-15);
    }
}
