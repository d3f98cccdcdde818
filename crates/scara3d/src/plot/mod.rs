//! plot (under construction in this session).
