//! The modified trapezoidal law of cam design, as a limit-driven profile.

use super::acd::{Acd, Ramp};
use super::error::{ProfileError, check_length, check_positive};

/// Modified trapezoidal law over the length L (m), limited by v_max (m/s), a_max
/// (acceleration), d_max (deceleration, m/s²) and optionally j_max (m/s³).
///
/// Each acceleration half rises along a quarter sine, holds, and falls along the
/// mirrored quarter sine; a cruise at v_max follows when there is room, then the
/// mirrored deceleration half (built with d_max). The jerk is finite (it jumps to its
/// peak at the start of each ramp, as in the cam-design law).
///
/// # Derivation of the shape factors
/// A ramp of duration t_r to the peak A is a(τ) = A sin(π τ/(2 t_r)), τ ∈ [0, t_r]. It
/// gains the speed ∫₀^{t_r} a = 2 A t_r/π and its jerk A π/(2 t_r) cos(π τ/(2 t_r))
/// peaks at τ = 0. A half (ramp, hold t_h, ramp down) therefore reaches
/// v_p = A (4 t_r/π + t_h) in t_acc = 2 t_r + t_h; its acceleration is symmetric about
/// the middle, so it covers exactly D = v_p t_acc / 2.
///
/// *Classic proportions* (no j_max): the cam law splits the rise into eighths, ramp
/// T/8, hold T/4, ramp T/8 for the acceleration half of duration T/2, i.e.
/// t_r = t_acc/4 and t_h = t_acc/2. Then v_p = A t_acc (1/π + 1/2), so the half
/// behaves like a constant acceleration a_eff = a_max (2 + π)/(2π) ≈ 0.818310 a_max:
/// t_acc = v_p/a_eff, D = v_p²/(2 a_eff), peak jerk 2π a_max/t_acc. Without cruise
/// (a = d) this is the textbook law: T = 2 t_acc, peak speed 2 L/T, peak acceleration
/// 8π/(2 + π) · L/T² ≈ 4.888 L/T², peak jerk 32π²/(2 + π) · L/T³ ≈ 61.43 L/T³. The
/// time-optimal peak speed is v_max when v_max²/(2 a_eff) + v_max²/(2 d_eff) ≤ L and
/// otherwise, in closed form, v_p = √(2 L a_eff d_eff/(a_eff + d_eff)).
///
/// *With j_max*: the ramp duration is set by the jerk, t_r = π A/(2 j_max). The peak
/// a_max is reached iff v_p ≥ 2 a_max²/j_max; then t_h = v_p/a_max − 4 t_r/π and
/// D = v_p²/(2 a_max) + (π/2 − 1) a_max v_p/j_max. Otherwise t_h = 0,
/// A = √(v_p j_max/2) and D = π v_p^{3/2}/(2 √(2 j_max)). Without cruise, v_p solves
/// D_acc + D_dec = L: v_p = (L √(2 j_max)/π)^{2/3} when neither peak is reached, the
/// root of v_p² (1/a + 1/d)/2 + v_p (π/2 − 1)(a + d)/j_max − L = 0 when both are, and
/// Newton's method on that convex increasing function when only one of a ≠ d is.
#[derive(Clone, Debug)]
pub struct ModifiedTrapezoidal {
    acd: Acd,
}

/// The ramp fraction of the classic law: each ramp lasts 1/4 of its half.
pub const CLASSIC_RAMP_FRACTION: f64 = 0.25;

impl ModifiedTrapezoidal {
    /// The law over `length` (m, finite, ≥ 0; 0 gives a zero-length motion of
    /// duration 0) with `v_max` (m/s), `a_max`, `d_max` (m/s²), each finite and > 0,
    /// and an optional `j_max` (m/s³, finite and > 0) that sets the ramp durations;
    /// `None` keeps the classic proportions (ramps of a quarter of each half).
    ///
    /// # Errors
    /// [`ProfileError::InvalidLength`] or [`ProfileError::InvalidLimit`] naming the field;
    /// [`ProfileError::NotRepresentable`] for limits so extreme that the duration or a
    /// peak would overflow `f64`.
    pub fn new(
        length: f64,
        v_max: f64,
        a_max: f64,
        d_max: f64,
        j_max: Option<f64>,
    ) -> Result<Self, ProfileError> {
        let length = check_length(length)?;
        let v_max = check_positive("v_max", v_max, "m/s")?;
        let a_max = check_positive("a_max", a_max, "m/s²")?;
        let d_max = check_positive("d_max", d_max, "m/s²")?;
        let ramp = match j_max {
            Some(j) => Ramp::Sine {
                j: check_positive("j_max", j, "m/s³")?,
            },
            None => Ramp::SineFraction {
                fraction: CLASSIC_RAMP_FRACTION,
            },
        };
        Ok(Self {
            acd: Acd::new(length, v_max, ramp, a_max, d_max).checked()?,
        })
    }
}

super::impl_profile_via_acd!(ModifiedTrapezoidal, "modified-trapezoidal");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::Profile;
    use std::f64::consts::PI;

    #[test]
    fn classic_law_has_the_textbook_coefficients() {
        // Cam tables: C_v = 2, C_a = 4.888, C_j = 61.43 for the full rise.
        let (length, a) = (1.0, 1.0);
        let p = ModifiedTrapezoidal::new(length, 1e3, a, a, None).unwrap();
        let t = p.duration();
        let pk = p.peaks();
        assert!((pk.v * t / length - 2.0).abs() < 1e-12);
        assert!(
            (pk.a * t * t / length - 4.888_124_6).abs() < 1e-6,
            "{}",
            pk.a * t * t
        );
        assert!(
            (pk.j * t.powi(3) / length - 61.425_4).abs() < 1e-3,
            "{}",
            pk.j * t.powi(3)
        );
        // switch points at T/8, 3T/8, T/2, 5T/8, 7T/8.
        let sw = p.switch_times();
        let expect = [0.0, 0.125, 0.375, 0.5, 0.625, 0.875, 1.0];
        assert_eq!(sw.len(), expect.len());
        for (s, e) in sw.iter().zip(expect) {
            assert!((s / t - e).abs() < 1e-14);
        }
        // closed-form duration: T = 2 √(L / a_eff), a_eff = a (2 + π)/(2π).
        let a_eff = a * (2.0 + PI) / (2.0 * PI);
        assert!((t - 2.0 * (length / a_eff).sqrt()).abs() < 1e-14);
    }

    #[test]
    fn jerk_limited_hand_cases() {
        // a = 1, j = π/2 → t_r = 1 s; v* = 2/j·1 = 4/π ≈ 1.27 ≤ v = 2: hold
        // 2 − 4/π s, half 2 + 2 − 4/π s, D = 4/2 + (π/2 − 1)·2/(π/2).
        let j = PI / 2.0;
        let p = ModifiedTrapezoidal::new(100.0, 2.0, 1.0, 1.0, Some(j)).unwrap();
        let half = 4.0 - 4.0 / PI;
        let dist = 2.0 + (PI / 2.0 - 1.0) * 2.0 / j;
        assert!((dist - 2.0 * half / 2.0).abs() < 1e-14);
        assert!((p.duration() - (2.0 * half + (100.0 - 2.0 * dist) / 2.0)).abs() < 1e-12);
        assert!((p.peaks().j - j).abs() < 1e-14);
        assert!((p.eval(0.0).j - j).abs() < 1e-14);
        // Neither peak reached: v_p = (L √(2j)/π)^{2/3}; L = π/√(2j) gives v_p = 1.
        let length = PI / (2.0 * j).sqrt();
        let p = ModifiedTrapezoidal::new(length, 5.0, 10.0, 10.0, Some(j)).unwrap();
        assert!((p.peaks().v - 1.0).abs() < 1e-14);
        assert!((p.peaks().a - (j / 2.0).sqrt()).abs() < 1e-14);
    }
}
