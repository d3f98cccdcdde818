//! Names in job files (`elbow = "up"`, `type = "s-curve"`), read as strings so that
//! a value of another type is refused with the names it may take. serde's derived
//! enums, read by toml, said only "wanted string or table" for `elbow = 1`, naming
//! neither the choices nor that a table is not one (found by review).

use serde::de::{Deserializer, Error, Visitor};
use std::fmt;

/// The value of `values` whose name in `names` (same order) the input is: a wrong
/// type reads "invalid type: integer `1`, expected `up` or `down`", an unknown name
/// "unknown variant `left`, expected `up` or `down`".
pub(crate) fn one_of<'de, D: Deserializer<'de>, T: Copy>(
    d: D,
    names: &'static [&'static str],
    values: &[T],
) -> Result<T, D::Error> {
    struct Names(&'static [&'static str]);
    impl Visitor<'_> for Names {
        type Value = usize;
        /// As serde says it of an unknown name: "`up` or `down`", "one of `a`, `b`,
        /// `c`" (found by review: a wrong type and an unknown name quoted them
        /// differently).
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            match self.0 {
                [a, b] => write!(f, "`{a}` or `{b}`"),
                names => {
                    f.write_str("one of ")?;
                    for (i, n) in names.iter().enumerate() {
                        let sep = if i == 0 { "" } else { ", " };
                        write!(f, "{sep}`{n}`")?;
                    }
                    Ok(())
                }
            }
        }
        fn visit_str<E: Error>(self, v: &str) -> Result<usize, E> {
            self.0
                .iter()
                .position(|n| *n == v)
                .ok_or_else(|| E::unknown_variant(v, self.0))
        }
    }
    debug_assert_eq!(names.len(), values.len());
    let i = d.deserialize_str(Names(names))?;
    Ok(values[i])
}

#[cfg(test)]
mod tests {
    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Arm {
        elbow: crate::kinematics::Elbow,
    }

    #[test]
    fn a_name_of_the_wrong_type_or_unknown_says_the_choices() {
        let e = toml::from_str::<Arm>("elbow = 1").unwrap_err().to_string();
        assert!(
            e.contains("invalid type: integer `1`, expected `up` or `down`"),
            "{e}"
        );
        let e = toml::from_str::<Arm>("elbow = \"left\"")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown variant `left`, expected `up` or `down`"),
            "{e}"
        );
        let e = toml::from_str::<Arm>("[elbow]\nx = 1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected `up` or `down`"), "{e}");
        let a = toml::from_str::<Arm>("elbow = \"down\"").unwrap();
        assert_eq!(a.elbow, crate::kinematics::Elbow::Down);
    }
}
