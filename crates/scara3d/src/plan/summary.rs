//! The summary of a planning run, for people (Display) and programs (JSON).

use serde::Serialize;

use super::{Outcome, Place, Trajectory, Violation, ViolationKind};

/// Peak and limit of one joint quantity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct JointSummary {
    /// Largest magnitude over the samples (and the instants between coarse samples);
    /// with [`JointSummary::step_at`], of the finite values either side of the step.
    /// In rad/s, rad/s² or rad/s³ for the velocity, acceleration or jerk it sums up.
    pub peak: f64,
    /// The limit, if any (same unit as `peak`).
    pub limit: Option<f64>,
    /// limit − peak (same unit; negative: over the limit), if limited; −∞ (`null` in JSON)
    /// when the quantity is infinite at an instant ([`JointSummary::step_at`]).
    pub margin: Option<f64>,
    /// The first time (s) at which the quantity is infinite, because one it is a
    /// rate of steps there: a velocity jump ([`ViolationKind::VelocityJump`]) for
    /// the acceleration and the jerk, an acceleration jump for the jerk (a violation,
    /// [`ViolationKind::AccelerationJump`], on a joint with a jerk limit; else
    /// [`super::Report::acceleration_steps`]). Absent when there is none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_at: Option<f64>,
    /// The first time (s) of a violation on this joint that says the quantity is
    /// larger between two samples than at any sample (a mean rate over an interval
    /// above the limit, a step between samples that nothing at the samples explains,
    /// or motion the samples do not resolve, [`ViolationKind::Unresolved`]): `peak`
    /// is then only a lower bound, and `margin` an upper bound. Absent when there is
    /// none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exceeded_between: Option<f64>,
}

/// The nearest approach to each singularity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MarginSummary {
    /// Smallest distance of the tool from the yaw axis, m.
    pub radius: f64,
    /// Where.
    pub radius_at: Place,
    /// Smallest |sin(θ2 − θ1)| (0 = stretched or folded).
    pub elbow: f64,
    /// Where.
    pub elbow_at: Place,
}

/// What a run did and found: the object `check --json` prints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Path type, e.g. "helix".
    pub path_type: &'static str,
    /// Continuity class of the path.
    pub continuity: &'static str,
    /// Profile type, e.g. "s-curve".
    pub profile_type: &'static str,
    /// Path length, m.
    pub length: f64,
    /// Duration, s.
    pub duration: f64,
    /// Output samples (each one checked).
    pub samples: u64,
    /// Sampling rate, Hz.
    pub rate: f64,
    /// Instants of the denser grid that a coarse output is also checked on
    /// ([`crate::plan::Report::dense_instants`]); 0 when the output has at least
    /// 20,000 samples.
    pub dense_instants: u64,
    /// Time scale of the motion (1 = the profile as given).
    pub time_scale: f64,
    /// The scale chosen by fitting to the joint limits (present only when fitting).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit_scale: Option<f64>,
    /// max |θ̇| per joint, rad/s.
    pub peak_omega: [f64; 3],
    /// max |θ̈| per joint, rad/s²: ∞ (`null` in JSON) where it is infinite at an
    /// instant (`alpha[i].step_at`; `alpha[i].peak` is then the largest finite value
    /// beside the step).
    pub peak_alpha: [f64; 3],
    /// max |θ⃛| per joint, rad/s³: ∞ (`null` in JSON) where it is infinite at an
    /// instant (`jerk[i].step_at`, as for `peak_alpha`).
    pub peak_jerk: [f64; 3],
    /// Velocity peaks against limits, per joint.
    pub omega: [JointSummary; 3],
    /// Acceleration peaks against limits, per joint.
    pub alpha: [JointSummary; 3],
    /// Jerk peaks against limits, per joint.
    pub jerk: [JointSummary; 3],
    /// [min, max] of each joint angle, rad.
    pub theta_range: [[f64; 2]; 3],
    /// max |ṗ|, m/s.
    pub peak_speed: f64,
    /// max |p̈|, m/s².
    pub peak_acceleration: f64,
    /// max |FK(q) − C(u)|, m.
    pub max_position_error: f64,
    /// max | |ṗ| − ṡ |, m/s.
    pub max_speed_error: f64,
    /// Smallest singularity margin: the smaller of the distance from the yaw axis
    /// (m) and |sin(θ2 − θ1)| is in `singularity`; this is their minimum as numbers.
    pub singularity_margin: f64,
    /// The nearest approach to each singularity.
    pub singularity: MarginSummary,
    /// Every limit broken.
    pub violations: Vec<Violation>,
}

/// The kinds of violation on a joint that [`joint`] reads: those that make its
/// quantity infinite at an instant (the quantity's integral jumps), and those that say
/// it is larger between two samples than at any sample.
struct Kinds<'a> {
    steps: &'a [ViolationKind],
    between: &'a [ViolationKind],
}

/// The summary of joint `i`'s quantity with `peak` and `limit`, infinite at the first
/// place of a violation of `kinds.steps` on that joint, a lower bound where one of
/// `kinds.between` is.
fn joint(
    peak: f64,
    limit: Option<f64>,
    violations: &[Violation],
    kinds: &Kinds<'_>,
    i: usize,
) -> JointSummary {
    let first = |of: &[ViolationKind]| {
        violations
            .iter()
            .filter(|v| of.contains(&v.kind) && v.joint == Some(i as u8 + 1))
            .map(|v| v.first.t)
            .reduce(f64::min)
    };
    let step_at = first(kinds.steps);
    JointSummary {
        peak,
        limit,
        margin: limit.map(|l| {
            if step_at.is_some() {
                f64::NEG_INFINITY
            } else {
                l - peak
            }
        }),
        step_at,
        exceeded_between: first(kinds.between),
    }
}

impl Summary {
    /// The summary of `outcome`, a run of `trajectory` at `rate` Hz; `fitted` says
    /// whether the time scale came from fitting.
    #[must_use]
    pub fn new(trajectory: &Trajectory, outcome: &Outcome, rate: f64, fitted: bool) -> Summary {
        let r = &outcome.report;
        let l = trajectory.limits();
        // Steps of a lower-order quantity make the acceleration or jerk infinite; no
        // violation kind steps the velocity (the path speed is continuous).
        let per = |peaks: [f64; 3], lim: [Option<f64>; 3], kinds: Kinds<'_>| {
            std::array::from_fn(|i| joint(peaks[i], lim[i], &r.violations, &kinds, i))
        };
        use ViolationKind::{
            AccelerationBetweenSamples, AccelerationJump, AccelerationStepBetweenSamples,
            JerkBetweenSamples, Unresolved, VelocityJump, VelocityStepBetweenSamples,
        };
        let mut summary = Summary {
            path_type: trajectory.path().kind(),
            continuity: trajectory.path().continuity().as_str(),
            profile_type: trajectory.profile().kind(),
            length: outcome.length,
            duration: outcome.duration,
            samples: outcome.samples,
            rate,
            dense_instants: r.dense_instants,
            time_scale: outcome.time_scale,
            fit_scale: fitted.then_some(outcome.time_scale),
            peak_omega: r.peak_omega,
            peak_alpha: r.peak_alpha,
            peak_jerk: r.peak_jerk,
            omega: per(
                r.peak_omega,
                l.velocity,
                Kinds {
                    steps: &[],
                    between: &[Unresolved],
                },
            ),
            alpha: per(
                r.peak_alpha,
                l.acceleration,
                Kinds {
                    steps: &[VelocityJump],
                    between: &[
                        VelocityStepBetweenSamples,
                        AccelerationBetweenSamples,
                        Unresolved,
                    ],
                },
            ),
            // A velocity step makes the jerk infinite too (the derivative of the
            // acceleration's impulse; found by review: a corner's jerk read 16.64).
            // So does one between samples, which nothing at the samples shows.
            jerk: {
                let mut jerk = per(
                    r.peak_jerk,
                    l.jerk,
                    Kinds {
                        steps: &[VelocityJump, AccelerationJump],
                        between: &[
                            VelocityStepBetweenSamples,
                            AccelerationStepBetweenSamples,
                            AccelerationBetweenSamples,
                            JerkBetweenSamples,
                            Unresolved,
                        ],
                    },
                );
                // An acceleration step on a joint without a jerk limit: infinite jerk
                // there too, though no violation.
                for (j, step) in jerk.iter_mut().zip(r.acceleration_steps) {
                    if let Some(t) = step {
                        j.step_at = Some(j.step_at.map_or(t, |s| s.min(t)));
                    }
                }
                jerk
            },
            theta_range: r.theta_range,
            peak_speed: r.peak_speed,
            peak_acceleration: r.peak_acceleration,
            max_position_error: r.max_position_error,
            max_speed_error: r.max_speed_error,
            singularity_margin: r.singularity.radius.min(r.singularity.elbow),
            singularity: MarginSummary {
                radius: r.singularity.radius,
                radius_at: r.singularity.radius_at,
                elbow: r.singularity.elbow,
                elbow_at: r.singularity.elbow_at,
            },
            violations: r.violations.clone(),
        };
        // A rate infinite at a step is infinite in the plain peaks too (`null` in
        // JSON), not the largest finite value beside the step, which the per-joint
        // summaries keep with their `step_at` (found by review: a script reading
        // `peak_jerk` of a trapezoid saw 5.05 rad/s³).
        for i in 0..3 {
            if summary.alpha[i].step_at.is_some() {
                summary.peak_alpha[i] = f64::INFINITY;
            }
            if summary.jerk[i].step_at.is_some() {
                summary.peak_jerk[i] = f64::INFINITY;
            }
        }
        summary
    }

    /// The summary as one JSON object (non-finite numbers become `null`).
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }
}

/// A peak with four decimals, or in [`crate::math::Num`]'s short form from 1e7 (a peak of 4e18
/// printed every digit, found by review).
fn four(x: f64) -> String {
    crate::math::fixed(x, 4)
}

/// A limit in the table: as written while that is at most 12 characters (30,
/// 0.25, 0.4999999999: a value typed, whose every digit may matter beside a peak
/// just over it), else as the violations' messages print it, nine significant
/// digits (a limit given in degrees, 100 deg/s, read 1.7453292519943295: found by
/// review, now 1.74532925), scientific from 1e7 (1e9, not 1000000000).
fn limit(l: f64) -> String {
    let plain = format!("{l}");
    if l.abs() >= 1e7 {
        format!("{l:e}")
    } else if plain.len() <= 12 {
        plain
    } else {
        crate::math::Num(l).to_string()
    }
}

/// A margin with its sign, as [`four`].
fn signed4(m: f64) -> String {
    if m >= 0.0 {
        format!("+{}", four(m))
    } else {
        four(m)
    }
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "path        {} ({}), length {:.6} m",
            self.path_type, self.continuity, self.length
        )?;
        write!(
            f,
            "profile     {}, duration {:.6} s",
            self.profile_type, self.duration
        )?;
        // What fitting cannot cure (angles, jumps, singularities) stays a violation.
        let remain = if self.violations.is_empty() {
            ""
        } else if self.violations.iter().all(|v| !v.kind.cured_by_slowing()) {
            "; slowing cannot cure the violations below"
        } else {
            "; the violations below remain"
        };
        match self.fit_scale {
            Some(s) if s < 1.0 => writeln!(
                f,
                " (slowed to fit the joint limits: time scale {s:.6}, the duration ×{:.6}{remain})",
                1.0 / s
            )?,
            Some(_) if remain.is_empty() => {
                writeln!(f, " (already within the joint limits: time scale 1)")?
            }
            Some(_) => writeln!(f, " (time scale 1{remain})")?,
            None => writeln!(f)?,
        }
        write!(f, "samples     {} at {} Hz", self.samples, self.rate)?;
        match self.dense_instants {
            0 => writeln!(f)?,
            n => writeln!(f, "; also checked at {n} instants of denser grids")?,
        }
        writeln!(
            f,
            "tool        peak speed {:.6} m/s, peak acceleration {:.6} m/s²",
            self.peak_speed, self.peak_acceleration
        )?;
        // The limits as written (all their digits: a limit of 0.4999999999 is not
        // 0.5), in scientific form from 1e7.
        let cell = |j: &JointSummary| match (j.step_at, j.limit, j.margin) {
            // Infinite at a step: no peak nor margin to print.
            (Some(t), Some(l), _) => format!("∞ at t={t:.4} / {}", limit(l)),
            (Some(t), None, _) => format!("∞ at t={t:.4}"),
            // Larger between samples than the peak of the samples: no margin.
            (None, Some(l), _) if j.exceeded_between.is_some() => {
                format!("≥{} / {}", four(j.peak), limit(l))
            }
            (None, None, _) if j.exceeded_between.is_some() => format!("≥{}", four(j.peak)),
            // Significant digits where four decimals would print ±0.0000.
            (None, Some(l), Some(m)) if m != 0.0 && m.abs() < 5e-5 => {
                format!("{} / {} ({:+.2e})", four(j.peak), limit(l), m)
            }
            (None, Some(l), Some(m)) => {
                format!("{} / {} ({})", four(j.peak), limit(l), signed4(m))
            }
            _ => four(j.peak),
        };
        let cells: [[String; 3]; 3] =
            std::array::from_fn(|i| [&self.omega[i], &self.alpha[i], &self.jerk[i]].map(&cell));
        let heads = [
            "peak |omega| rad/s",
            "peak |alpha| rad/s²",
            "peak |jerk| rad/s³",
        ];
        // Each column as wide as its widest cell (at least 24 characters).
        let widths: [usize; 3] = std::array::from_fn(|c| {
            cells
                .iter()
                .map(|row| row[c].chars().count())
                .chain([24, heads[c].chars().count()])
                .max()
                .unwrap_or(24)
        });
        writeln!(
            f,
            "joint       {:<w0$}  {:<w1$}  {:<w2$}  range rad",
            heads[0],
            heads[1],
            heads[2],
            w0 = widths[0],
            w1 = widths[1],
            w2 = widths[2]
        )?;
        for (i, row) in cells.iter().enumerate() {
            writeln!(
                f,
                "theta{}      {:<w0$}  {:<w1$}  {:<w2$}  [{:.4}, {:.4}]",
                i + 1,
                row[0],
                row[1],
                row[2],
                self.theta_range[i][0],
                self.theta_range[i][1],
                w0 = widths[0],
                w1 = widths[1],
                w2 = widths[2]
            )?;
        }
        writeln!(
            f,
            "singularity nearest the yaw axis {:.6} m (at t = {:.4} s); smallest |sin(theta2 - theta1)| {:.6} (at t = {:.4} s)",
            self.singularity.radius,
            self.singularity.radius_at.t,
            self.singularity.elbow,
            self.singularity.elbow_at.t
        )?;
        writeln!(
            f,
            "checks      max |FK(q) - C(u)| = {:.3e} m, max ||v| - s'| = {:.3e} m/s",
            self.max_position_error, self.max_speed_error
        )?;
        if self.violations.is_empty() {
            write!(f, "violations  none")
        } else {
            write!(f, "violations  {}", self.violations.len())?;
            for v in &self.violations {
                write!(f, "\n  - {v}")?;
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    /// The limits as the table prints them.
    #[test]
    fn limits_print_short() {
        let cases = [
            (30.0, "30"),
            (0.25, "0.25"),
            (2000.0, "2000"),
            (1.234_567_8, "1.2345678"),
            (1.234_567_891_234, "1.23456789"),
            (100f64.to_radians(), "1.74532925"),
            (0.390_045_678_901_234, "0.390045679"),
            (1.0e9, "1e9"),
            (0.000_123_456_789_1, "0.000123456789"),
            (3.5e-5, "0.000035"),
            (2.5, "2.5"),
        ];
        for (l, want) in cases {
            assert_eq!(super::limit(l), want, "{l}");
        }
    }

    use super::*;

    #[test]
    fn table_numbers_stay_short() {
        assert_eq!(four(2.04186), "2.0419");
        assert_eq!(four(4_047_277_153_073_955_840.0), "4.047277e18");
        assert_eq!(signed4(994.946), "+994.9460");
        assert_eq!(signed4(-3.2e9), "-3.2e9");
        assert_eq!(signed4(1e12), "+1e12");
        assert_eq!(limit(1e9), "1e9");
        assert_eq!(limit(1000.0), "1000");
        assert_eq!(limit(0.4999999999), "0.4999999999");
    }
}
