//! Scalar and vector aliases and the state types shared by every module.
//!
//! Every length is in metres, every time in seconds and every angle in radians.

/// (sin x, cos x) for x in radians, within 2 ulp of the platform's (the table
/// method of `kinematics::trig`, about a third of the cost): for the paths and the
/// formula jets as for the kinematics.
pub(crate) use crate::kinematics::trig::sin_cos;

/// A 3-vector of `f64` (a point or a derivative of one, in metres and seconds).
pub type Vec3 = nalgebra::Vector3<f64>;

/// A 3×3 matrix of `f64` (Jacobians and their inverses and derivatives).
pub type Mat3 = nalgebra::Matrix3<f64>;

/// Joint angles `[θ1, θ2, θ3]` in radians: θ1 is the elevation of link 1 above the
/// horizontal, θ2 the ABSOLUTE elevation of link 2 above the horizontal, θ3 the
/// heading of the arm plane measured from +y toward +x.
pub type Joints = Vec3;

/// Position and its first three time derivatives of the tool point, in the world
/// frame (z up).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CartesianState {
    /// Position p, m.
    pub p: Vec3,
    /// Velocity ṗ, m/s.
    pub v: Vec3,
    /// Acceleration p̈, m/s².
    pub a: Vec3,
    /// Jerk p⃛, m/s³.
    pub j: Vec3,
}

/// Joint angles and their first three time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointState {
    /// Angles q = [θ1, θ2, θ3], rad.
    pub q: Joints,
    /// Angular velocities q̇, rad/s.
    pub qd: Vec3,
    /// Angular accelerations q̈, rad/s².
    pub qdd: Vec3,
    /// Angular jerks q⃛, rad/s³.
    pub qddd: Vec3,
}

/// `x` limited to [lo, hi] as `f64::clamp` limits it (lo below, hi above, x
/// otherwise; NaN stays NaN), for bounds the caller knows to be ordered: without
/// `f64::clamp`'s assertion that lo ≤ hi, whose test and panic path cost the
/// sampler's hot paths a few instructions each time (sixteenth session: 8.6 per
/// sample in the profile's evaluation alone).
#[inline(always)]
pub(crate) fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    let x = if x < lo { lo } else { x };
    if x > hi { hi } else { x }
}

/// True when every component of `v` is finite (neither NaN nor ±∞).
#[must_use]
#[inline]
pub fn is_finite3(v: &Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

/// The unit vector along `v`, for any finite non-zero `v` however long or short: `v`
/// is divided by its largest |component| before the norm is taken, so |v|² neither
/// overflows (a normal of length 1e200) nor underflows (1e-300), and the result is
/// `v / |v|` to rounding. `None` when `v` is zero or not finite.
#[must_use]
pub fn unit(v: &Vec3) -> Option<Vec3> {
    if !is_finite3(v) {
        return None;
    }
    let m = v.x.abs().max(v.y.abs()).max(v.z.abs());
    if m == 0.0 {
        return None;
    }
    // Every component of w lies in [-1, 1] and one is ±1, so 1 ≤ |w| ≤ √3.
    let w = v / m;
    Some(w / w.norm())
}

/// A number formatted for a message, the one form every message uses: plain decimals
/// with at most 9 significant digits for ordinary magnitudes (1e-4 ≤ |x| < 1e9),
/// scientific notation with at most 7 otherwise (`1e300`, not three hundred digits;
/// `5e-324`), trailing zeros trimmed, `0` and `-0` printed as `0` (so "0.35" rather
/// than "0.35000000000000003", "0.01" rather than "1.0000000000000009e-2").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if !v.is_finite() {
            return write!(f, "{v}");
        }
        if v == 0.0 {
            return f.write_str("0");
        }
        let mag = v.abs();
        let mut buf = [0u8; 48];
        if !(1e-4..1e9).contains(&mag) {
            // 7 significant digits in scientific notation, mantissa zeros trimmed.
            let mut w = SliceWriter {
                buf: &mut buf,
                len: 0,
            };
            std::fmt::write(&mut w, format_args!("{v:.6e}"))?;
            let len = w.len;
            let s = core::str::from_utf8(&buf[..len]).map_err(|_| std::fmt::Error)?;
            let (mant, exp) = s.split_once('e').ok_or(std::fmt::Error)?;
            let mant = mant.trim_end_matches('0').trim_end_matches('.');
            return write!(f, "{mant}e{exp}");
        }
        // 9 significant digits in fixed notation.
        let int_digits = mag.log10().floor() as i32 + 1;
        let decimals = (9 - int_digits).clamp(0, 12) as usize;
        let mut w = SliceWriter {
            buf: &mut buf,
            len: 0,
        };
        std::fmt::write(&mut w, format_args!("{v:.decimals$}"))?;
        let len = w.len;
        let s = core::str::from_utf8(&buf[..len]).map_err(|_| std::fmt::Error)?;
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.')
        } else {
            s
        };
        if s == "-0" {
            f.write_str("0")
        } else {
            f.write_str(s)
        }
    }
}

/// A `fmt::Write` into a fixed stack buffer (no heap).
struct SliceWriter<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl std::fmt::Write for SliceWriter<'_> {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        let b = s.as_bytes();
        let end = self.len + b.len();
        if end > self.buf.len() {
            return Err(std::fmt::Error);
        }
        self.buf[self.len..end].copy_from_slice(b);
        self.len = end;
        Ok(())
    }
}

/// `x` with `decimals` fixed decimals (`t = 0.954167 s`, figures that line up, the
/// form of places on a path) while |x| < 1e7; as [`Num`] beyond (`1e300`, not three
/// hundred digits), and for NaN and ±∞.
pub(crate) fn fixed(x: f64, decimals: usize) -> String {
    if x.abs() < 1e7 {
        format!("{x:.decimals$}")
    } else {
        Num(x).to_string()
    }
}

/// A number in a short form for messages: plain when moderate, scientific when very
/// large or small (a 1e300-second motion or a 5e-324 Hz rate must not print
/// hundreds of digits).
/// `value` as [`Num`] prints it, or with every digit (the shortest text that reads
/// back to it) where [`Num`]'s nine digits would make it read as `bound` though it
/// differs: a message saying "170 deg is outside [-170, 170]" or a duration "too
/// short … at least" itself (found by review).
#[must_use]
pub fn apart(value: f64, bound: f64) -> String {
    let (v, b) = (Num(value).to_string(), Num(bound).to_string());
    if v == b && value != bound {
        full(value)
    } else {
        v
    }
}

/// `x` as [`Num`] prints it if that reads back to x or more, else with every digit:
/// a minimum that the user may copy and have accepted (found by review: "at least
/// 3.50638258 s", and 3.50638258 was refused as too short).
#[must_use]
pub fn up(x: f64) -> String {
    let s = Num(x).to_string();
    if s.parse::<f64>().is_ok_and(|p| p >= x) {
        s
    } else {
        full(x)
    }
}

/// Every digit of `x`: the shortest text that reads back to it, plain for ordinary
/// magnitudes, scientific beyond.
fn full(x: f64) -> String {
    if (1e-4..1e9).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

pub(crate) fn short(x: f64) -> String {
    if x == 0.0 || (x.is_finite() && x.abs() >= 1e-4 && x.abs() < 1e6) {
        let s = format!("{x:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{x:.3e}")
    }
}

#[cfg(test)]
mod tests {
    /// `clamp` is `f64::clamp` to the bit for ordered bounds: on random values
    /// around and outside random ranges, and on ±0, equal bounds, infinities and
    /// NaN.
    #[test]
    fn clamp_is_the_standard_clamp_for_ordered_bounds() {
        let mut next = crate::kinematics::test_util::lcg(0x0bad_5eed);
        let mut values: Vec<f64> = vec![0.0, -0.0, 1.0, -1.0, f64::INFINITY, f64::NEG_INFINITY];
        values.extend((0..2000).map(|_| (next() - 0.5) * 10.0));
        for &x in values.iter().chain([f64::NAN].iter()) {
            for (lo, hi) in [
                (0.0, 1.0),
                (-0.0, 0.0),
                (0.0, 0.0),
                (-0.0, -0.0),
                (-2.5, 3.0),
                (1.0, 1.0),
                (f64::NEG_INFINITY, 0.0),
                (0.0, f64::INFINITY),
                (next() - 1.0, next()),
            ] {
                assert_eq!(
                    super::clamp(x, lo, hi).to_bits(),
                    x.clamp(lo, hi).to_bits(),
                    "{x} in [{lo}, {hi}]"
                );
            }
        }
    }

    /// The digits that tell a value from its bound, and a minimum printed so that
    /// it is accepted when copied.
    #[test]
    fn apart_and_up_keep_the_digits_that_matter() {
        assert_eq!(super::apart(170.000_000_1, 170.0), "170.0000001");
        assert_eq!(super::apart(171.0, 170.0), "171");
        assert_eq!(super::apart(1.000_000_1e-6, 1e-6), "1.0000001e-6");
        let min = 3.506_382_581_674_982_7;
        let printed: f64 = super::up(min).parse().unwrap();
        assert!(printed >= min, "{}", super::up(min));
        assert_eq!(super::up(2.5), "2.5");
    }

    use super::*;

    #[test]
    fn unit_of_any_finite_non_zero_vector() {
        let v = Vec3::new(3.0, -4.0, 12.0);
        let want = Vec3::new(3.0, -4.0, 12.0) / 13.0;
        // From the largest doubles down to subnormals: |v|² would overflow or
        // underflow for most of these.
        for scale in [1.0, 1e300, 1e200, 1e-200, 1e-300, 1e-310, f64::MAX / 13.0] {
            let u = unit(&(v * scale)).unwrap();
            assert!((u - want).norm() < 4e-16, "{scale:e}: {u:?}");
        }
        let all = f64::MAX;
        let u = unit(&Vec3::new(all, all, -all)).unwrap();
        let third = 1.0 / 3f64.sqrt();
        assert!(
            (u - Vec3::new(third, third, -third)).norm() < 4e-16,
            "{u:?}"
        );
        let tiny = unit(&Vec3::new(0.0, 5e-324, 0.0)).unwrap();
        assert_eq!(tiny, Vec3::y());
        assert_eq!(unit(&Vec3::zeros()), None);
        assert_eq!(unit(&Vec3::new(f64::NAN, 1.0, 0.0)), None);
        assert_eq!(unit(&Vec3::new(0.0, f64::INFINITY, 0.0)), None);
    }

    #[test]
    fn fixed_decimals_while_short_then_num() {
        assert_eq!(fixed(0.954167, 6), "0.954167");
        assert_eq!(fixed(4.0, 6), "4.000000");
        assert_eq!(fixed(0.0, 6), "0.000000");
        assert_eq!(fixed(-9_999_999.0, 6), "-9999999.000000");
        assert_eq!(fixed(1e300, 6), "1e300");
        assert_eq!(fixed(-1.2296689117361802e297, 6), "-1.229669e297");
        assert_eq!(fixed(f64::NAN, 6), "NaN");
        assert_eq!(fixed(f64::NEG_INFINITY, 6), "-inf");
    }

    #[test]
    fn numbers_print_short() {
        assert_eq!(Num(0.35000000000000003).to_string(), "0.35");
        assert_eq!(Num(-0.0).to_string(), "0");
        assert_eq!(Num(1e-6).to_string(), "1e-6");
        assert_eq!(Num(-2.5e12).to_string(), "-2.5e12");
        assert_eq!(Num(123.456789012).to_string(), "123.456789");
        assert_eq!(Num(-1.0).to_string(), "-1");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
        // Computed values that are "0.01" and "0" to a reader (found by the hunter:
        // "a gap of 1.0000000000000009e-2 m", "zero length (0e0 m)"), and user values
        // of any magnitude in a few characters, not hundreds of digits.
        assert_eq!(Num(0.36 - 0.35).to_string(), "0.01");
        assert_eq!(Num(0.0).to_string(), "0");
        assert_eq!(Num(1e300).to_string(), "1e300");
        assert_eq!(Num(-1e-300).to_string(), "-1e-300");
        assert_eq!(Num(5e-324).to_string(), "4.940656e-324");
        assert_eq!(Num(f64::MAX).to_string(), "1.797693e308");
    }
}
