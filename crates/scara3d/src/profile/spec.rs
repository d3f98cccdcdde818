//! The `[profile]` table of a job file and the factory that builds its law.
//!
//! ```toml
//! [profile]
//! type = "s-curve"   # | "trapezoidal" | "modified-trapezoidal" | "polynomial-345"
//!                    # | "polynomial-4567" | "cycloidal"
//! v_max = 0.2        # m/s along the path
//! a_max = 1.0        # m/s²
//! d_max = 0.8        # m/s², optional (defaults to a_max)
//! j_max = 20.0       # m/s³
//! # duration = 2.0   # s, polynomial and cycloidal laws only
//! fit_joint_limits = false
//! ```
//!
//! Keys per type (R required, O optional, – rejected):
//!
//! | type                   | v_max | a_max | d_max | j_max | duration |
//! |------------------------|-------|-------|-------|-------|----------|
//! | `trapezoidal`          | R     | R     | O     | –     | –        |
//! | `modified-trapezoidal` | R     | R     | O     | O     | –        |
//! | `s-curve`              | R     | R     | O     | R     | –        |
//! | `polynomial-345`, `polynomial-4567`, `cycloidal` | R¹ | R¹ | O | O | O |
//!
//! ¹ required when `duration` is not given; with both, the duration is checked
//! against the limits.

use super::cam::CamLimits;
use super::error::{MAX_VALUE, MIN_VALUE, ProfileError, check_positive};
use super::polynomial::PolynomialOrder;
use super::traits::Profile;
use super::{Cycloidal, ModifiedTrapezoidal, Polynomial, SCurve, Trapezoidal};
use serde::{Deserialize, Serialize};

/// The profile types a job file can name (`type = "…"` in `[profile]`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
pub enum ProfileKind {
    /// `"trapezoidal"`: [`Trapezoidal`].
    #[default]
    #[serde(rename = "trapezoidal")]
    Trapezoidal,
    /// `"modified-trapezoidal"`: [`ModifiedTrapezoidal`].
    #[serde(rename = "modified-trapezoidal")]
    ModifiedTrapezoidal,
    /// `"s-curve"`: [`SCurve`].
    #[serde(rename = "s-curve")]
    SCurve,
    /// `"polynomial-345"`: [`Polynomial`] of order [`PolynomialOrder::P345`].
    #[serde(rename = "polynomial-345")]
    Polynomial345,
    /// `"polynomial-4567"`: [`Polynomial`] of order [`PolynomialOrder::P4567`].
    #[serde(rename = "polynomial-4567")]
    Polynomial4567,
    /// `"cycloidal"`: [`Cycloidal`].
    #[serde(rename = "cycloidal")]
    Cycloidal,
}

impl ProfileKind {
    /// Every profile type, in the order of the documentation.
    pub const ALL: [ProfileKind; 6] = [
        ProfileKind::Trapezoidal,
        ProfileKind::ModifiedTrapezoidal,
        ProfileKind::SCurve,
        ProfileKind::Polynomial345,
        ProfileKind::Polynomial4567,
        ProfileKind::Cycloidal,
    ];

    /// The job-file name, e.g. `"s-curve"` (equal to [`Profile::kind`] of the law).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            ProfileKind::Trapezoidal => "trapezoidal",
            ProfileKind::ModifiedTrapezoidal => "modified-trapezoidal",
            ProfileKind::SCurve => "s-curve",
            ProfileKind::Polynomial345 => "polynomial-345",
            ProfileKind::Polynomial4567 => "polynomial-4567",
            ProfileKind::Cycloidal => "cycloidal",
        }
    }

    /// How this type uses a key of `[profile]`.
    fn usage(self, field: Field) -> Usage {
        const JERK: &str = "; use \"s-curve\" or \"modified-trapezoidal\" for a jerk limit";
        const DURATION: &str = "; use \"polynomial-345\", \"polynomial-4567\" or \
                                \"cycloidal\" for a given duration";
        match (self, field) {
            (ProfileKind::Trapezoidal, Field::JMax) => Usage::Unused(JERK),
            (
                ProfileKind::Trapezoidal | ProfileKind::ModifiedTrapezoidal | ProfileKind::SCurve,
                Field::Duration,
            ) => Usage::Unused(DURATION),
            (
                ProfileKind::Trapezoidal | ProfileKind::ModifiedTrapezoidal | ProfileKind::SCurve,
                Field::VMax | Field::AMax,
            )
            | (ProfileKind::SCurve, Field::JMax) => Usage::Required,
            _ => Usage::Optional,
        }
    }
}

impl<'de> Deserialize<'de> for ProfileKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        const NAMES: [&str; 6] = {
            let mut names = [""; 6];
            let mut i = 0;
            while i < names.len() {
                names[i] = ProfileKind::ALL[i].name();
                i += 1;
            }
            names
        };
        crate::serde_names::one_of(d, &NAMES, &ProfileKind::ALL)
    }
}

impl std::fmt::Display for ProfileKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ProfileKind {
    type Err = ProfileError;

    /// Parses a job-file name; an unknown name gives [`ProfileError::UnknownType`],
    /// whose message lists the valid names.
    fn from_str(name: &str) -> Result<Self, Self::Err> {
        ProfileKind::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| ProfileError::UnknownType {
                name: name.to_owned(),
            })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Field {
    VMax,
    AMax,
    DMax,
    JMax,
    Duration,
}

impl Field {
    const ALL: [Field; 5] = [
        Field::VMax,
        Field::AMax,
        Field::DMax,
        Field::JMax,
        Field::Duration,
    ];

    fn name(self) -> &'static str {
        match self {
            Field::VMax => "v_max",
            Field::AMax => "a_max",
            Field::DMax => "d_max",
            Field::JMax => "j_max",
            Field::Duration => "duration",
        }
    }

    fn unit(self) -> &'static str {
        match self {
            Field::VMax => "m/s",
            Field::AMax | Field::DMax => "m/s²",
            Field::JMax => "m/s³",
            Field::Duration => "s",
        }
    }
}

enum Usage {
    Required,
    Optional,
    Unused(&'static str),
}

/// The `[profile]` table of a job file (see the module documentation for the keys
/// each type needs). Unknown keys are rejected by the deserializer, with their line
/// and column; keys a type does not use are rejected by [`ProfileSpec::validate`].
///
/// ```
/// use scara3d::profile::{Profile, ProfileSpec};
/// let spec: ProfileSpec = toml::from_str(
///     "type = \"trapezoidal\"\nv_max = 0.5  # m/s\na_max = 1.0  # m/s²\n",
/// )
/// .unwrap();
/// let law = spec.build(1.0).unwrap(); // over L = 1 m
/// assert!((law.duration() - 2.5).abs() < 1e-15); // 0.5 s + 1.5 s + 0.5 s
/// let mid = law.eval(1.25);
/// assert!((mid.s - 0.5).abs() < 1e-15 && mid.v == 0.5);
///
/// let bad: ProfileSpec = toml::from_str(
///     "type = \"trapezoidal\"\nv_max = 0.5\na_max = 1.0\nj_max = 10.0\n",
/// )
/// .unwrap();
/// assert!(bad.build(1.0).unwrap_err().to_string().starts_with(
///     "profile.j_max is not used by type \"trapezoidal\"; use \"s-curve\""
/// ));
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, expecting = "the [profile] table with its type")]
pub struct ProfileSpec {
    /// The law, `type = "…"`.
    #[serde(rename = "type")]
    pub kind: ProfileKind,
    /// Speed limit along the path, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v_max: Option<f64>,
    /// Acceleration limit along the path, m/s².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_max: Option<f64>,
    /// Deceleration limit along the path, m/s² (defaults to `a_max`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub d_max: Option<f64>,
    /// Jerk limit along the path, m/s³.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub j_max: Option<f64>,
    /// Duration of the motion, s (cam laws only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Read by the planner: slow the profile down uniformly until every joint limit
    /// holds. Ignored by the profiles themselves.
    #[serde(default)]
    pub fit_joint_limits: bool,
}

impl ProfileSpec {
    fn get(&self, field: Field) -> Option<f64> {
        match field {
            Field::VMax => self.v_max,
            Field::AMax => self.a_max,
            Field::DMax => self.d_max,
            Field::JMax => self.j_max,
            Field::Duration => self.duration,
        }
    }

    /// Checks the keys without a length: no key the type does not use, every key it
    /// requires present, every value given finite, > 0 and within [[`MIN_VALUE`],
    /// [`MAX_VALUE`]] in SI units.
    ///
    /// # Errors
    /// [`ProfileError::UnusedKey`], [`ProfileError::MissingKey`] or
    /// [`ProfileError::InvalidLimit`] or [`ProfileError::OutOfRange`], each naming
    /// the field.
    pub fn validate(&self) -> Result<(), ProfileError> {
        let kind = self.kind.name();
        for field in Field::ALL {
            if let (Usage::Unused(hint), Some(_)) = (self.kind.usage(field), self.get(field)) {
                return Err(ProfileError::UnusedKey {
                    field: field.name(),
                    kind,
                    hint,
                });
            }
        }
        for field in Field::ALL {
            if let (Usage::Required, None) = (self.kind.usage(field), self.get(field)) {
                return Err(ProfileError::MissingKey {
                    field: field.name(),
                    kind,
                    when: "",
                });
            }
        }
        let cam = matches!(
            self.kind,
            ProfileKind::Polynomial345 | ProfileKind::Polynomial4567 | ProfileKind::Cycloidal
        );
        if cam && self.duration.is_none() {
            for field in [Field::VMax, Field::AMax] {
                if self.get(field).is_none() {
                    return Err(ProfileError::MissingKey {
                        field: field.name(),
                        kind,
                        when: " when profile.duration is not given",
                    });
                }
            }
        }
        for field in Field::ALL {
            if let Some(value) = self.get(field) {
                check_positive(field.name(), value, field.unit())?;
                if !(MIN_VALUE..=MAX_VALUE).contains(&value) {
                    return Err(ProfileError::OutOfRange {
                        field: field.name(),
                        value,
                        unit: field.unit(),
                    });
                }
            }
        }
        Ok(())
    }

    /// Validates the table and builds its law over the path length `length` (m,
    /// finite, ≥ 0; 0 gives a zero-length motion of duration 0).
    ///
    /// # Errors
    /// As [`ProfileSpec::validate`], plus [`ProfileError::InvalidLength`] and, for a
    /// cam law with both a duration and limits, [`ProfileError::DurationTooShort`].
    pub fn build(&self, length: f64) -> Result<Box<dyn Profile>, ProfileError> {
        self.validate()?;
        let missing = |field: &'static str| ProfileError::MissingKey {
            field,
            kind: self.kind.name(),
            when: "",
        };
        let v = || self.v_max.ok_or_else(|| missing("v_max"));
        let a = || self.a_max.ok_or_else(|| missing("a_max"));
        let d = || self.d_max.or(self.a_max).ok_or_else(|| missing("a_max"));
        let limits = CamLimits {
            v_max: self.v_max,
            a_max: self.a_max,
            d_max: self.d_max,
            j_max: self.j_max,
        };
        Ok(match self.kind {
            ProfileKind::Trapezoidal => Box::new(Trapezoidal::new(length, v()?, a()?, d()?)?),
            ProfileKind::ModifiedTrapezoidal => Box::new(ModifiedTrapezoidal::new(
                length,
                v()?,
                a()?,
                d()?,
                self.j_max,
            )?),
            ProfileKind::SCurve => Box::new(SCurve::new(
                length,
                v()?,
                a()?,
                d()?,
                self.j_max.ok_or_else(|| missing("j_max"))?,
            )?),
            ProfileKind::Polynomial345 => Box::new(Polynomial::new(
                PolynomialOrder::P345,
                length,
                self.duration,
                &limits,
            )?),
            ProfileKind::Polynomial4567 => Box::new(Polynomial::new(
                PolynomialOrder::P4567,
                length,
                self.duration,
                &limits,
            )?),
            ProfileKind::Cycloidal => Box::new(Cycloidal::new(length, self.duration, &limits)?),
        })
    }

    /// The same table slowed down uniformly by `factor` k ≥ 1 (any finite k > 0 works):
    /// v_max/k, a_max/k², d_max/k², j_max/k³, duration·k. Every law built from it over
    /// the same length is exactly s(t/k) of the original, lasting k T. For the
    /// planner's `fit_joint_limits`.
    #[must_use]
    pub fn time_scaled(&self, factor: f64) -> ProfileSpec {
        let k = factor;
        ProfileSpec {
            kind: self.kind,
            v_max: self.v_max.map(|v| v / k),
            a_max: self.a_max.map(|a| a / (k * k)),
            d_max: self.d_max.map(|d| d / (k * k)),
            j_max: self.j_max.map(|j| j / (k * k * k)),
            duration: self.duration.map(|t| t * k),
            fit_joint_limits: self.fit_joint_limits,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<ProfileSpec, String> {
        toml::from_str::<ProfileSpec>(text).map_err(|e| e.to_string())
    }

    #[test]
    fn every_kind_round_trips_its_name() {
        for k in ProfileKind::ALL {
            assert_eq!(k.name().parse::<ProfileKind>().unwrap(), k);
            let spec = parse(&format!(
                "type = \"{}\"\nduration = 10.0\nv_max = 1.0\na_max = 1.0\nj_max = 1.0\n",
                k.name()
            ));
            // duration is rejected by the limit-driven laws, accepted by the cam laws.
            let spec = spec.unwrap();
            let built = spec.build(1.0);
            match k {
                ProfileKind::Polynomial345
                | ProfileKind::Polynomial4567
                | ProfileKind::Cycloidal => {
                    assert_eq!(built.unwrap().kind(), k.name());
                }
                _ => assert!(
                    built
                        .unwrap_err()
                        .to_string()
                        .contains(" is not used by type")
                ),
            }
        }
    }

    #[test]
    fn unknown_type_lists_the_valid_ones() {
        let e = "bang-bang".parse::<ProfileKind>().unwrap_err().to_string();
        assert!(
            e.contains("\"bang-bang\"") && e.contains("\"s-curve\"") && e.contains("\"cycloidal\""),
            "{e}"
        );
        let e = parse("type = \"bang-bang\"\nv_max = 1.0\n").unwrap_err();
        assert!(
            e.contains("line 1") && e.contains("s-curve") && e.contains("polynomial-4567"),
            "{e}"
        );
    }

    #[test]
    fn unknown_key_is_rejected_with_line_and_column() {
        let e = parse("type = \"trapezoidal\"\nv_max = 1.0\nvmax = 2.0\n").unwrap_err();
        assert!(e.contains("line 3, column 1") && e.contains("vmax"), "{e}");
    }

    #[test]
    fn missing_type_and_missing_keys() {
        let e = parse("v_max = 1.0\n").unwrap_err();
        assert!(e.contains("type"), "{e}");
        let spec = parse("type = \"s-curve\"\nv_max = 1.0\na_max = 2.0\n").unwrap();
        let e = spec.build(1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "profile.j_max is required by type \"s-curve\""
        );
        let spec = parse("type = \"cycloidal\"\nv_max = 1.0\n").unwrap();
        let e = spec.build(1.0).unwrap_err().to_string();
        assert!(
            e.contains(
                "profile.a_max is required by type \"cycloidal\" when profile.duration is not given"
            ),
            "{e}"
        );
    }

    #[test]
    fn unused_key_is_rejected_with_a_hint() {
        let spec =
            parse("type = \"trapezoidal\"\nv_max = 1.0\na_max = 1.0\nj_max = 5.0\n").unwrap();
        let e = spec.build(1.0).unwrap_err().to_string();
        assert!(
            e.starts_with("profile.j_max is not used by type \"trapezoidal\"; use \"s-curve\""),
            "{e}"
        );
    }

    #[test]
    fn bad_values_name_the_field_and_value() {
        // Not finite or not > 0; then beyond what the law's products of up to three
        // values represent (found by review: 1e155 gave an infinite acceleration,
        // 1e250 a NaN, 1e-300 a duration of 0); the bounds themselves are kept.
        let invalid = "must be a finite number > 0";
        let range = "is out of range: give a value between 1e-12 and 1e12";
        for (field, bad, want) in [
            ("v_max", "0.0", invalid),
            ("a_max", "-1.0", invalid),
            ("d_max", "nan", invalid),
            ("j_max", "inf", invalid),
            ("v_max", "1e155", range),
            ("a_max", "1e250", range),
            ("j_max", "1e-300", range),
            ("d_max", "2e12", range),
        ] {
            let text = "type = \"s-curve\"\nv_max = 1.0\na_max = 1.0\nj_max = 1.0\n".to_owned();
            let text =
                text.replace(&format!("{field} = 1.0\n"), "") + &format!("{field} = {bad}\n");
            let e = parse(&text).unwrap().build(1.0).unwrap_err().to_string();
            assert!(e.starts_with(&format!("profile.{field} = ")), "{e}");
            assert!(e.contains(want), "{e}");
        }
        for (v, a, j) in [
            (MIN_VALUE, MIN_VALUE, MIN_VALUE),
            (MAX_VALUE, MAX_VALUE, MAX_VALUE),
        ] {
            let text = format!("type = \"s-curve\"\nv_max = {v:e}\na_max = {a:e}\nj_max = {j:e}\n");
            parse(&text).unwrap().validate().unwrap();
        }
        let spec = parse("type = \"polynomial-345\"\nduration = -2.0\n").unwrap();
        assert!(
            spec.build(1.0)
                .unwrap_err()
                .to_string()
                .starts_with("profile.duration = -2 s")
        );
        let spec = parse("type = \"trapezoidal\"\nv_max = 1.0\na_max = 1.0\n").unwrap();
        assert!(matches!(
            spec.build(-1.0),
            Err(ProfileError::InvalidLength { .. })
        ));
        assert!(matches!(
            spec.build(f64::INFINITY),
            Err(ProfileError::InvalidLength { .. })
        ));
        assert_eq!(spec.build(0.0).unwrap().duration(), 0.0);
    }

    #[test]
    fn d_max_defaults_to_a_max() {
        let spec = parse("type = \"trapezoidal\"\nv_max = 10.0\na_max = 2.0\n").unwrap();
        let p = spec.build(1.0).unwrap();
        assert_eq!(p.peaks().d, 2.0);
        assert!(!spec.fit_joint_limits);
    }

    /// Time scaling: the law built from `time_scaled(k)` equals s(t/k) (an identity of
    /// the limits' units, independent of each law's formulas).
    #[test]
    fn time_scaled_spec_is_the_time_scaled_law() {
        let specs = [
            "type = \"trapezoidal\"\nv_max = 0.7\na_max = 2.0\nd_max = 3.0\n",
            "type = \"modified-trapezoidal\"\nv_max = 0.7\na_max = 2.0\n",
            "type = \"modified-trapezoidal\"\nv_max = 0.7\na_max = 2.0\nj_max = 9.0\n",
            "type = \"s-curve\"\nv_max = 0.7\na_max = 2.0\nd_max = 1.5\nj_max = 9.0\n",
            "type = \"polynomial-345\"\nv_max = 0.7\na_max = 2.0\n",
            "type = \"polynomial-4567\"\nduration = 3.0\n",
            "type = \"cycloidal\"\nv_max = 0.7\na_max = 2.0\nj_max = 9.0\n",
        ];
        for text in specs {
            let spec = parse(text).unwrap();
            let k = 2.5;
            let p = spec.build(1.3).unwrap();
            let q = spec.time_scaled(k).build(1.3).unwrap();
            assert!(
                (q.duration() - k * p.duration()).abs() < 1e-12 * q.duration(),
                "{text}"
            );
            for i in 0..=50 {
                let t = p.duration() * i as f64 / 50.0 * 0.999_9;
                let (a, b) = (p.eval(t), q.eval(k * t));
                assert!((a.s - b.s).abs() < 1e-12, "{text} t={t}");
                assert!((a.v - k * b.v).abs() < 1e-11, "{text} t={t}");
                assert!((a.a - k * k * b.a).abs() < 1e-10, "{text} t={t}");
            }
        }
    }
}
