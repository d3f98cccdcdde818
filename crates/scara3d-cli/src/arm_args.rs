//! The arm options shared by `ik`, `fk` and `jacobian` (kinematics work in progress).
