//! io (under construction in this session).
