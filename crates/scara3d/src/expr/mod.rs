//! expr (under construction in this session).
