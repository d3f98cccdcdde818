//! The arm options shared by `ik`, `fk` and `jacobian`, the branch options of `ik`,
//! and the output options.

use crate::Failure;
use scara3d::Vec3;
use scara3d::kinematics::{Arm, Branch, Elbow, Reach, ToolOffset, arm_from_toml};
use std::path::PathBuf;

/// Which arm.
#[derive(Debug, clap::Args)]
pub(crate) struct ArmArgs {
    /// Read the arm from the [arm] table of this TOML file (a whole job file works).
    #[arg(long, value_name = "FILE.toml", conflicts_with_all = ["l1", "l2", "base", "tool"])]
    pub(crate) arm: Option<PathBuf>,
    /// Length of link 1, m (give --l2 too) [default: 0.30].
    #[arg(long, value_name = "M", allow_negative_numbers = true, requires = "l2")]
    pub(crate) l1: Option<f64>,
    /// Length of link 2, m (give --l1 too) [default: 0.25].
    #[arg(long, value_name = "M", allow_negative_numbers = true, requires = "l1")]
    pub(crate) l2: Option<f64>,
    /// Shoulder point (the yaw axis is vertical through it), m [default: 0 0 0].
    #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"], allow_negative_numbers = true)]
    pub(crate) base: Option<Vec<f64>>,
    /// Tool offset from the wrist: DR further out radially, DZ higher, m [default: 0 0].
    #[arg(long, num_args = 2, value_names = ["DR", "DZ"], allow_negative_numbers = true)]
    pub(crate) tool: Option<Vec<f64>>,
}

/// Which IK branch (`ik` only: `fk` and `jacobian` take the angles, which fix it).
#[derive(Debug, clap::Args)]
pub(crate) struct BranchArgs {
    /// Elbow branch: up (theta2 - theta1 < 0) or down (theta2 - theta1 > 0), the
    /// difference taken in (-pi, pi]; with --reach back the arm plane faces the
    /// other way and "up" puts the elbow below the shoulder-wrist line [default: the
    /// file's, else up].
    #[arg(long, value_name = "up|down")]
    pub(crate) elbow: Option<Elbow>,
    /// Reach branch: front (heading toward the tool) or back (leaning over the yaw
    /// axis) [default: the file's, else front].
    #[arg(long, value_name = "front|back")]
    pub(crate) reach: Option<Reach>,
}

impl ArmArgs {
    /// The validated arm these options describe, and the branch its file names
    /// (the default branch without a file).
    pub(crate) fn resolve(&self) -> Result<(Arm, Branch), Failure> {
        Ok(match &self.arm {
            Some(path) => {
                let text = scara3d::io::read_job_text(path)
                    .map_err(|e| Failure::failed(format_args!("--arm {e}")))?;
                arm_from_toml(&text)
                    .map_err(|e| Failure::failed(format_args!("{}: {e}", path.display())))?
            }
            None => {
                let d = Arm::default();
                let base = self.base.as_deref().unwrap_or(&[0.0, 0.0, 0.0]);
                let tool = self.tool.as_deref().unwrap_or(&[0.0, 0.0]);
                let arm = Arm {
                    l1: self.l1.unwrap_or(d.l1),
                    l2: self.l2.unwrap_or(d.l2),
                    base: Vec3::new(base[0], base[1], base[2]),
                    tool: ToolOffset {
                        d_r: tool[0],
                        d_z: tool[1],
                    },
                    limits: d.limits,
                };
                arm.validate().map_err(Failure::failed)?;
                (arm, Branch::default())
            }
        })
    }
}

impl BranchArgs {
    /// `branch` with the options given here in place of its own.
    pub(crate) fn over(&self, mut branch: Branch) -> Branch {
        if let Some(e) = self.elbow {
            branch.elbow = e;
        }
        if let Some(r) = self.reach {
            branch.reach = r;
        }
        branch
    }
}

/// Output options.
#[derive(Debug, clap::Args)]
pub(crate) struct FormatArgs {
    /// Angles in degrees instead of radians, in and out (`jacobian`: its --qdot in
    /// deg/s too). JSON keeps radians under "theta1".."theta3" and adds the degrees
    /// as "theta1_deg".."theta3_deg".
    #[arg(long)]
    pub(crate) deg: bool,
    /// Print one JSON value instead of text.
    #[arg(long)]
    pub(crate) json: bool,
}

impl FormatArgs {
    /// Radians from a user angle (degrees when `--deg`).
    pub(crate) fn angle_in(&self, v: f64) -> f64 {
        if self.deg { v.to_radians() } else { v }
    }

    /// A user angle (degrees when `--deg`) from radians.
    pub(crate) fn angle_out(&self, v: f64) -> f64 {
        if self.deg { v.to_degrees() } else { v }
    }

    /// The JSON object of joint angles `q` (rad): "theta1".."theta3" in radians
    /// (the contract of `ik --json`), and with `--deg` also "theta1_deg"..
    /// "theta3_deg" in degrees.
    pub(crate) fn angles_json(
        &self,
        q: &scara3d::Joints,
    ) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        for (i, v) in [q.x, q.y, q.z].into_iter().enumerate() {
            m.insert(format!("theta{}", i + 1), v.into());
        }
        if self.deg {
            for (i, v) in [q.x, q.y, q.z].into_iter().enumerate() {
                m.insert(format!("theta{}_deg", i + 1), v.to_degrees().into());
            }
        }
        m
    }

    /// The angle unit: `rad` or `deg`.
    pub(crate) fn angle_unit(&self) -> &'static str {
        if self.deg { "deg" } else { "rad" }
    }

    /// The message of a kinematics error, a joint's angle and limits in the unit of
    /// the output (found by review: `ik … --deg` said "… rad is outside its limits
    /// [-0.174532925, 2.0943951] rad" of a job whose limits were in degrees).
    pub(crate) fn kinematics_error(&self, e: &scara3d::kinematics::KinematicsError) -> String {
        use scara3d::kinematics::{KinematicsError, Num};
        match *e {
            KinematicsError::JointLimit {
                joint,
                value,
                min,
                max,
            } if self.deg => format!(
                "theta{joint} = {} deg is outside its limits [{}, {}] deg",
                scara3d::math::apart(
                    value.to_degrees(),
                    if value < min { min } else { max }.to_degrees()
                ),
                Num(min.to_degrees()),
                Num(max.to_degrees())
            ),
            _ => e.to_string(),
        }
    }
}
