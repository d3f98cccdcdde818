//! The checks of the joint rates between consecutive samples: a velocity (an
//! acceleration) may change between two samples by no more than the acceleration
//! (jerk) limit times their interval (the mean value theorem). They catch corners
//! and curvature steps that the planner was not told of: found in the sixth
//! session, a kink written as `sqrt((t - c)*(t - c))` instead of `abs(t - c)` was
//! planned as "violations none" while ω2 jumped by 0.22 rad/s in one 1 ms step.

use scara3d::io::Job;
use scara3d::plan::{self, RunOptions, Trajectory, Violation, ViolationKind};

const LIMITS: &str = "[arm]\nl1 = 0.30\nl2 = 0.25\n[arm.limits]\nomega = [2.0, 2.0, 3.0]\nalpha = [10.0, 10.0, 15.0]\njerk = [200.0, 200.0, 300.0]\n";

const SCURVE: &str = "[profile]\ntype = \"s-curve\"\nv_max = 0.1\na_max = 1.0\nj_max = 10.0\n";

/// The corner's parameter in the formulas below.
const C: f64 = 0.44399;

/// A parametric line whose x has `kink` added (a function of t).
fn job(kink: &str) -> String {
    format!(
        "{LIMITS}\n[path]\ntype = \"parametric\"\nx = \"0.25 + (-0.4)*t + {kink}\"\ny = \"0.2 + 0.1*t\"\nz = \"0.05 + 0.05*t\"\nt = [0.0, 1.0]\n\n{SCURVE}"
    )
}

fn trajectory(text: &str) -> (Trajectory, RunOptions) {
    Job::from_toml(text)
        .unwrap_or_else(|e| panic!("job: {e}"))
        .into_trajectory()
        .unwrap_or_else(|e| panic!("trajectory: {e}"))
}

/// The violations of `text` at `rate` with `threads` worker threads.
fn violations(text: &str, rate: f64, threads: usize) -> Vec<Violation> {
    let (traj, mut opts) = trajectory(text);
    opts.rate = rate;
    opts.threads = threads;
    plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
        .unwrap()
        .report
        .violations
}

/// The spacing of the grid that a run of `text` at `rate` is checked on, s (finer
/// than the output's when that has fewer than 20,000 samples).
fn check_spacing(text: &str, rate: f64) -> f64 {
    let (traj, opts) = trajectory(text);
    1.0 / plan::check_rate(&traj, &RunOptions { rate, ..opts }).unwrap()
}

/// The spacing (s) of the grid that a step between samples is checked on at last:
/// `plan::run` checks once more on a grid 4 times denser than [`check_spacing`]'s
/// where consecutive instants step (a motion faster than the sampling steps too;
/// a real step is seen again).
fn step_spacing(text: &str, rate: f64) -> f64 {
    check_spacing(text, rate) / 4.0
}

fn of_kind(v: &[Violation], kind: ViolationKind, joint: u8) -> Violation {
    *v.iter()
        .find(|v| v.kind == kind && v.joint == Some(joint))
        .unwrap_or_else(|| panic!("no {kind:?} of joint {joint} in {v:?}"))
}

/// The corner written without `abs` is refused at the first sample past it, and
/// its mean acceleration is the jump that the checks of both sides of the declared
/// corner (the `abs` form, a second route) measure, over the interval of the grid
/// that the 1 kHz output (3,300 samples) is checked on.
#[test]
fn a_corner_written_without_abs_is_refused_at_its_place() {
    let hidden = job(&format!("0.3*sqrt((t - {C})*(t - {C}))"));
    let declared = job(&format!("0.3*abs(t - {C})"));
    let dt = check_spacing(&hidden, 1000.0);
    assert!(dt <= 1e-3 / 5.0, "{dt}");
    let jumps = violations(&declared, 1000.0, 1);
    // The velocity and (jerk limits being set) the acceleration jump there.
    assert!(
        jumps.iter().all(|v| matches!(
            v.kind,
            ViolationKind::VelocityJump | ViolationKind::AccelerationJump
        )),
        "{jumps:?}"
    );
    for threads in [1, 2] {
        let v = violations(&hidden, 1000.0, threads);
        // The jump steps the accelerations of the grid's intervals on its two sides
        // as well: their mean jerks break the jerk limits, and with no jerk at the
        // samples to explain it the acceleration steps (the tests for undeclared
        // steps).
        assert!(
            v.iter().all(|v| matches!(
                v.kind,
                ViolationKind::AccelerationBetweenSamples
                    | ViolationKind::JerkBetweenSamples
                    | ViolationKind::VelocityStepBetweenSamples
                    | ViolationKind::AccelerationStepBetweenSamples
            )),
            "{v:?}"
        );
        for joint in 1..=3 {
            let w = of_kind(&v, ViolationKind::AccelerationBetweenSamples, joint);
            // One output sample: the first past the corner; the worst is the first
            // instant of the denser grid past it (u̇ ≤ v_max / |C'| = 0.1 / 0.15).
            assert_eq!(w.samples, 1, "{w}");
            assert!(w.first.u > C && w.first.u - C < 1e-3 * 0.1 / 0.15, "{w}");
            assert!(w.between_samples, "{w}");
            assert!(w.worst.u > C && w.worst.u - C < dt * 0.1 / 0.15, "{w}");
            let jump = of_kind(&jumps, ViolationKind::VelocityJump, joint).worst_value;
            // Over the interval: the jump plus at most dt · |q̈| (q̈ < 3 rad/s² here).
            let over = w.worst_value * step_spacing(&hidden, 1000.0);
            assert!((over - jump).abs() < 3.0 * dt, "{over} against {jump}");
            // The same step as a step: not explained by the accelerations at its
            // samples, whatever the limits.
            let s = of_kind(&v, ViolationKind::VelocityStepBetweenSamples, joint);
            assert!(
                (s.worst_value - jump).abs() < 3.0 * dt,
                "{s} against {jump}"
            );
            assert_eq!(s.worst, w.worst, "{s}");
        }
        // Without the corner the same line passes.
        assert!(violations(&job("0.3*(t - 0.2)"), 1000.0, threads).is_empty());
    }
}

/// A curvature step written without `abs` ((t − c)·|t − c| as (t − c)·sqrt((t −
/// c)²)): the joint accelerations step by about 0.03–0.16 rad/s², less than the
/// jerk limit times 1 ms. Before the eighth session 1 kHz passed (the checks ran at
/// the output's samples only). Now every rate is checked on a grid of at least
/// 20,000 instants (about 6 kHz here), and once more on one 4 times denser where
/// consecutive instants step, where the step is more than the limit allows per
/// interval: refused at every rate, and its mean jerk times that grid's interval
/// is the step that the declared form's checks of both sides measure.
#[test]
fn a_curvature_step_written_without_abs_is_refused_where_the_rate_resolves_it() {
    let hidden = job(&format!("0.3*(t - {C})*sqrt((t - {C})*(t - {C}))"));
    let declared = job(&format!("0.3*(t - {C})*abs(t - {C})"));
    let steps = violations(&declared, 1000.0, 1);
    assert!(
        steps
            .iter()
            .all(|v| v.kind == ViolationKind::AccelerationJump),
        "{steps:?}"
    );
    let step = of_kind(&steps, ViolationKind::AccelerationJump, 2).worst_value;
    assert!(step < 200.0 * 1e-3, "{step}");
    for rate in [1.0, 100.0, 1000.0, 1e4, 1e5] {
        let v = violations(&hidden, rate, 2);
        // The jerk limits set, the step is tested as one too.
        assert!(
            v.iter().all(|v| matches!(
                v.kind,
                ViolationKind::JerkBetweenSamples | ViolationKind::AccelerationStepBetweenSamples
            )),
            "{v:?}"
        );
        let s = of_kind(&v, ViolationKind::AccelerationStepBetweenSamples, 2);
        assert!(
            (s.worst_value - step).abs() < 40.0 * check_spacing(&hidden, rate),
            "{s}"
        );
        let w = of_kind(&v, ViolationKind::JerkBetweenSamples, 2);
        // Worst on the grid the step is checked on again, between the samples.
        assert!(w.between_samples, "{w}");
        let dt = step_spacing(&hidden, rate);
        assert!(dt <= 1.0 / rate && dt < 200.0 / step, "{dt}");
        assert!(w.worst.u > C && w.worst.u - C < dt * 0.1 / 0.15, "{w}");
        // Over the interval: the step plus at most dt · |q⃛| (|q⃛| < 40 rad/s³).
        let over = w.worst_value * dt;
        assert!((over - step).abs() < 40.0 * dt, "{over} against {step}");
    }
}

/// No false alarm: every bundled example, on an arm whose acceleration limits (then
/// jerk limits) are 0.7 of the example's own peaks, fitted to them (so that the
/// motion touches those limits) and sampled from 1 Hz to 20 kHz, has no change of a
/// rate between samples beyond its limit (fitting samples at least 20,000 instants,
/// so the continuous peaks hold the limits to about 1e-7 of them).
#[test]
fn motions_fitted_to_their_limits_pass_at_every_rate() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 11, "{files:?}");
    let mut checked = 0;
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let mut job = Job::from_toml(&text).unwrap();
        job.arm.limits = Default::default();
        let (traj, mut opts) = job.into_trajectory().unwrap();
        opts.rate = 1000.0;
        let peaks = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
            .unwrap()
            .report;
        // Acceleration limits alone, then jerk limits alone: each is then the one
        // that fitting makes the motion touch.
        for binding in [1, 2] {
            let mut job = Job::from_toml(&text).unwrap();
            let l = &mut job.arm.limits;
            if binding == 1 {
                l.acceleration = peaks.peak_alpha.map(|a| Some(0.7 * a));
            } else {
                l.jerk = peaks.peak_jerk.map(|j| Some(0.7 * j));
            }
            let (traj, mut opts) = job.into_trajectory().unwrap();
            opts.fit_joint_limits = true;
            let (traj, _) = plan::fit(traj, &opts).unwrap();
            for rate in [1.0, 7.0, 50.0, 1000.0, 20_000.0] {
                opts.rate = rate;
                let v = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
                    .unwrap()
                    .report
                    .violations;
                let between = v.iter().find(|v| {
                    matches!(
                        v.kind,
                        ViolationKind::AccelerationBetweenSamples
                            | ViolationKind::JerkBetweenSamples
                            | ViolationKind::SpeedError
                            | ViolationKind::ArcLengthError
                    )
                });
                assert!(between.is_none(), "{} at {rate} Hz: {v:?}", file.display());
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 2 * 5 * files.len());
}

/// Found by review: an undeclared kink in the same sample interval as a profile
/// switch time (0.3 ms after the end of a trapezoidal acceleration phase, at
/// t = 0.1 s) was "violations none" at 1 kHz, because every interval holding any
/// critical time was skipped. A velocity never steps at a switch time (only s̈
/// does), so only path breakpoints skip the velocity test.
#[test]
fn a_hidden_kink_next_to_a_profile_switch_is_still_refused() {
    let text = format!(
        "{LIMITS}\n[path]\ntype = \"parametric\"\nx = \"0.25 - 0.4*t + 0.3*sqrt((t - 0.00709578)*(t - 0.00709578))\"\ny = \"0.2 + 0.1*t\"\nz = \"0.05 + 0.05*t\"\nt = [0.0, 1.0]\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.1\na_max = 1.0\n"
    )
    .replace("jerk = [200.0, 200.0, 300.0]\n", "");
    let (traj, _) = trajectory(&text);
    let switches = traj.switch_times();
    assert!(
        switches.iter().any(|t| (t - 0.1).abs() < 1e-12),
        "{switches:?}"
    );
    for threads in [1, 2] {
        let v = violations(&text, 1000.0, threads);
        let w = of_kind(&v, ViolationKind::AccelerationBetweenSamples, 2);
        // One output sample breaks it: the one just after the switch and the kink
        // (t = 0.1003 s); first and worst are the first instant past the kink on
        // the denser grid the 1 kHz output is checked on.
        assert_eq!(w.samples, 1, "{w}");
        let dt = check_spacing(&text, 1000.0);
        for t in [w.first.t, w.worst.t] {
            assert!(t > 0.1003 && t < 0.1003 + dt, "{w}");
        }
        assert!(w.worst_value > 100.0, "{w}");
    }
}

/// Found by review: a corner written with `min` whose parameter is a node of the
/// arc-length table was reported twice, as a jump at its instant and as a change
/// between samples "at a corner the path does not declare": the sample on the node
/// is already past the corner, while the instant found by bisection lies a hair
/// after that sample. Intervals within the instant checks' margin (1e-9 of the
/// duration) of a breakpoint are left to those checks.
#[test]
fn a_declared_corner_on_a_sample_is_reported_once() {
    let text = job("0.3*min(t, 0.5)");
    for rate in [1000.0, 1e5] {
        let v = violations(&text, rate, 2);
        assert!(!v.is_empty());
        assert!(
            v.iter().all(|v| matches!(
                v.kind,
                ViolationKind::VelocityJump | ViolationKind::AccelerationJump
            )),
            "at {rate} Hz: {v:?}"
        );
    }
}

/// Found by the ninth session's hunt: a corner written without `abs`
/// (`sqrt(u*u)`, `hypot(u, 0)`, `pow(u*u, 0.5)`) on an arm with no limits at all was
/// planned as "violations none" (the tests between samples need a limit, and no
/// instant is declared there), although the velocity jumps: an infinite
/// acceleration. The velocity's step between consecutive samples, unexplained by
/// the accelerations at both, is refused at every rate, as the declared form's jump
/// is, and measures that jump (the declared form's two sides, a second route).
#[test]
fn a_corner_written_without_abs_is_refused_without_any_limit() {
    let free = |kink: &str| {
        format!(
            "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"0.25 + (-0.4)*t + {kink}\"\ny = \"0.2 + 0.1*t\"\nz = \"0.05 + 0.05*t\"\nt = [0.0, 1.0]\n\n{SCURVE}"
        )
    };
    let declared = violations(&free(&format!("0.3*abs(t - {C})")), 1000.0, 1);
    for kink in [
        format!("0.3*sqrt((t - {C})*(t - {C}))"),
        format!("0.3*hypot(t - {C}, 0)"),
        format!("0.3*pow((t - {C})*(t - {C}), 0.5)"),
    ] {
        let hidden = free(&kink);
        for rate in [1.0, 10.0, 1000.0, 1e5] {
            let v = violations(&hidden, rate, 2);
            let dt = check_spacing(&hidden, rate);
            for joint in 1..=3 {
                let jump = of_kind(&declared, ViolationKind::VelocityJump, joint).worst_value;
                let s = of_kind(&v, ViolationKind::VelocityStepBetweenSamples, joint);
                assert!(
                    (s.worst_value - jump).abs() < 3.0 * dt,
                    "{kink} at {rate} Hz: {s} against {jump}"
                );
                assert!(
                    s.worst.u > C - 1e-9 && s.worst.u - C < dt * 0.1 / 0.15,
                    "{s}"
                );
            }
        }
    }
    // Without the corner: nothing.
    assert!(violations(&free("0.3*(t - 0.2)"), 1000.0, 1).is_empty());
}

/// A small corner hidden in a formula: a kink of 1.6° (`0.0005*sqrt((t−c)² +
/// 1e-20)` added to x), crossed at 0.1 m/s. Its velocity step at 1 kHz was below
/// what the accelerations beside it allow (100 Δt (|q̈a| + |q̈b|)), so it planned as
/// "violations none" (found by review in the ninth session). The samples do not
/// resolve a step, so the motion is checked again on a grid 4 times denser, where
/// the allowance is 4 times smaller: the step is refused at every rate, on every
/// joint, by the amount that the checks of both sides of the declared form
/// (`abs`) measure, and the same path without the kink passes.
#[test]
fn a_small_hidden_corner_is_refused_on_a_denser_grid() {
    let path = |kink: &str| {
        format!(
            "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"{kink}0.02*t\"\ny = \"0.35 + 0.03*sin(t)\"\nz = \"0.10\"\nt = [0.0, 3.0]\n\n{SCURVE}"
        )
    };
    let c = 1.2345678;
    let hidden = path(&format!("0.0005*sqrt((t-{c})*(t-{c}) + 1e-20) + "));
    let declared = path(&format!("0.0005*abs(t-{c}) + "));
    let (smooth, mut opts) = trajectory(&path(""));
    opts.rate = 1000.0;
    let r = plan::run(&smooth, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
        .unwrap()
        .report;
    assert!(r.violations.is_empty(), "{:?}", r.violations);
    let alpha = r.peak_alpha.iter().copied().fold(0.0, f64::max);
    let jumps = violations(&declared, 1000.0, 1);
    for rate in [100.0, 1000.0, 1e4] {
        let v = violations(&hidden, rate, 2);
        assert!(
            v.iter()
                .all(|v| v.kind == ViolationKind::VelocityStepBetweenSamples),
            "{rate} Hz: {v:?}"
        );
        for joint in 1..=3 {
            let s = of_kind(&v, ViolationKind::VelocityStepBetweenSamples, joint);
            let jump = of_kind(&jumps, ViolationKind::VelocityJump, joint).worst_value;
            assert!(s.worst.u > c && s.worst.u - c < 1e-3, "{s}");
            // The step over the interval: the jump plus at most dt · |q̈| on
            // either side (|q̈| at most the smooth path's peak, about).
            let dt = step_spacing(&hidden, rate);
            let off = (s.worst_value - jump).abs();
            assert!(off < 2.0 * alpha * dt, "{s} against {jump}");
        }
    }
}

/// The summary's table at the hidden corner: the acceleration and jerk peaks of the
/// samples are only lower bounds there (the corner's acceleration is infinite), so
/// their cells read "≥", with no margin, and the JSON names the first place; at the
/// declared corner (a second route: the step at the instant) they read "∞". The
/// columns stay aligned whatever the cells hold.
#[test]
fn the_summary_marks_peaks_that_are_only_lower_bounds() {
    let summary = |text: &str| {
        let (traj, mut opts) = trajectory(text);
        opts.rate = 1000.0;
        let outcome = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {}).unwrap();
        plan::Summary::new(&traj, &outcome, 1000.0, false)
    };
    let hidden = summary(&job(&format!("0.3*sqrt((t - {C})*(t - {C}))")));
    let declared = summary(&job(&format!("0.3*abs(t - {C})")));
    let smooth = summary(&job("0.3*(t - 0.2)"));
    for i in 0..3 {
        for j in [&hidden.alpha[i], &hidden.jerk[i]] {
            let t = j.exceeded_between.expect("a lower bound");
            // At the corner: where the declared one steps (within a sample).
            let at = declared.alpha[i].step_at.expect("a step");
            assert!((t - at).abs() <= 1e-3, "{t} against {at}");
            assert!(j.step_at.is_none());
        }
        assert!(hidden.omega[i].exceeded_between.is_none());
        assert!(declared.alpha[i].step_at.is_some());
        assert!(smooth.alpha[i].exceeded_between.is_none() && smooth.alpha[i].step_at.is_none());
    }
    let json = serde_json::to_string(&hidden).unwrap();
    assert!(json.contains("\"exceeded_between\""), "{json}");
    assert!(
        !serde_json::to_string(&smooth)
            .unwrap()
            .contains("exceeded_between")
    );
    // A cell wider than the columns' 24 characters (before, it pushed the rest of
    // its row out of line).
    let wide = summary(
        &job("0.3*(t - 0.2)").replace("omega = [2.0, 2.0, 3.0]", "omega = [2000000.5, 2.0, 3.0]"),
    );
    assert!(wide.to_string().contains(" / 2000000.5 (+"), "{wide}");
    for (s, mark) in [
        (&hidden, "≥"),
        (&declared, "∞ at t="),
        (&smooth, "(+"),
        (&wide, " / 2000000.5 (+"),
    ] {
        let text = s.to_string();
        let table: Vec<&str> = text
            .lines()
            .filter(|l| l.starts_with("joint ") || l.starts_with("theta"))
            .collect();
        assert_eq!(table.len(), 4, "{text}");
        assert!(
            table[1..].iter().all(|r| r.contains(mark)) || mark.starts_with(" / 2"),
            "{text}"
        );
        assert!(table[1].contains(mark), "{text}");
        // "range rad" and each row's range start in the same column (characters).
        let col = |l: &str, pat: &str| l[..l.find(pat).unwrap()].chars().count();
        let at = col(table[0], "range rad");
        for row in &table[1..] {
            assert_eq!(col(row, "["), at, "{text}");
        }
    }
}

/// A trapezoid's acceleration steps at its switch times: the joint jerks are
/// infinite there, also on joints without a jerk limit, where that breaks nothing
/// (found by review: the line example's jerk read 6.13 rad/s³, a number someone
/// would choose jerk limits by). The summary says "∞ at" the first one, the start
/// (t = 0: from rest to a_max at once), where the same job with jerk limits (a
/// second route) reports the step as a violation; an s-curve has no such step.
#[test]
fn an_acceleration_step_reads_as_infinite_jerk_without_a_jerk_limit() {
    let line = include_str!("../../../examples/01-line.toml");
    let run = |text: &str| {
        let (traj, mut opts) = trajectory(text);
        opts.rate = 1000.0;
        let outcome = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {}).unwrap();
        plan::Summary::new(&traj, &outcome, 1000.0, false)
    };
    let free = run(line);
    assert!(free.violations.is_empty(), "{free}");
    let limited = run(&line.replace(
        "reach = \"front\"",
        "reach = \"front\"\n[arm.limits]\njerk = [1e6, 1e6, 1e6]",
    ));
    for i in 0..3 {
        let t = free.jerk[i].step_at.expect("an infinite jerk");
        assert_eq!(t, 0.0);
        assert!(free.jerk[i].limit.is_none() && free.alpha[i].step_at.is_none());
        let v = of_kind(
            &limited.violations,
            ViolationKind::AccelerationJump,
            i as u8 + 1,
        );
        assert!((v.first.t - t).abs() < 1e-12, "{v}");
        assert_eq!(limited.jerk[i].step_at, Some(t));
    }
    assert_eq!(
        free.to_string().matches("∞ at t=0.0000").count(),
        3,
        "{free}"
    );
    let helix = run(include_str!("../../../examples/03-helix.toml"));
    assert!(helix.jerk.iter().all(|j| j.step_at.is_none()), "{helix}");
}
