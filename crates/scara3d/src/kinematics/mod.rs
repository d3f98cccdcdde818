//! kinematics (under construction in this session).
