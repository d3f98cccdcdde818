//! Helpers shared by the kinematics unit tests.

/// Distance in units in the last place between two finite doubles (−0 and +0 are 0
/// apart; the sign of zero is tested separately where it matters).
pub(crate) fn ulps(a: f64, b: f64) -> u64 {
    let key = |v: f64| {
        let i = v.to_bits() as i64;
        if i < 0 { i64::MIN - i } else { i }
    };
    key(a).abs_diff(key(b))
}

/// A fixed-seed LCG with values in [0, 1).
pub(crate) fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}
