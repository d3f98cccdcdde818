//! Helpers shared by the integration tests.

use scara3d::kinematics::{Arm, Branch, SingularityGuard};
use scara3d::path::{Curve, Path};
use scara3d::plan::Trajectory;
use scara3d::profile::{ProfileKind, ProfileSpec};

/// `curve` with its arc-length table at 1e-10, run by a trapezoidal profile of
/// v_max = 0.1 m/s and a_max = 1 m/s² on the default arm and branch.
pub(crate) fn trapezoidal_trajectory(curve: Box<dyn Curve>) -> Trajectory {
    let path = Path::new(curve, 1e-10).unwrap();
    let profile = ProfileSpec {
        kind: ProfileKind::Trapezoidal,
        v_max: Some(0.1),
        a_max: Some(1.0),
        ..ProfileSpec::default()
    }
    .build(path.length())
    .unwrap();
    Trajectory::new(
        Arm::default(),
        Branch::default(),
        path,
        profile,
        SingularityGuard::default(),
    )
    .unwrap()
}
