//! plan (under construction in this session).
