//! The checks of a coarse output between its samples. Found in the seventh
//! session's notes and shown in the eighth: the spline example with an ω1 limit of
//! 0.39 rad/s (its peak is 0.3929 rad/s) planned at 10 Hz as "violations none",
//! because no 10 Hz sample lands near the peak; at 1 kHz it is refused. An output
//! with fewer than 20,000 samples is now also checked on a grid a whole multiple
//! of its rate denser ([`plan::check_rate`]), and what breaks only between the
//! output samples is reported as such.

use scara3d::io::Job;
use scara3d::plan::{self, Report, RunOptions, Trajectory, Violation, ViolationKind};

const OMEGA1_LIMIT: f64 = 0.39;

fn examples() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn trajectory(text: &str) -> (Trajectory, RunOptions) {
    Job::from_toml(text)
        .unwrap_or_else(|e| panic!("job: {e}"))
        .into_trajectory()
        .unwrap_or_else(|e| panic!("trajectory: {e}"))
}

fn report(traj: &Trajectory, opts: &RunOptions, rate: f64) -> Report {
    let opts = RunOptions { rate, ..*opts };
    plan::run(traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
        .unwrap()
        .report
}

/// The violation of `kind` of joint `joint` in `r`, a run at `rate` Hz.
fn violation(r: &Report, kind: ViolationKind, joint: u8, rate: f64) -> &Violation {
    r.violations
        .iter()
        .find(|v| v.kind == kind && v.joint == Some(joint))
        .unwrap_or_else(|| {
            panic!(
                "{rate} Hz: no {kind:?} of joint {joint} in {:?}",
                r.violations
            )
        })
}

/// The spline example with a velocity limit on joint 1 just below its peak.
fn limited_spline() -> (Trajectory, RunOptions) {
    let text = std::fs::read_to_string(examples().join("07-spline.toml")).unwrap();
    let text = text.replace(
        "l2 = 0.25\n",
        &format!("l2 = 0.25\n[arm.limits]\nomega = [{OMEGA1_LIMIT}, 5.0, 5.0]\n"),
    );
    trajectory(&text)
}

/// |ω1| at `t`.
fn omega1(traj: &Trajectory, t: f64) -> f64 {
    traj.sample(t).unwrap().joints.qd.x.abs()
}

/// The largest |ω1| over the motion, independently of the checker: the best of
/// 100,000 instants, then a golden-section search between its neighbours.
fn true_peak_omega1(traj: &Trajectory) -> (f64, f64) {
    let n = 100_000;
    let h = traj.duration() / n as f64;
    let best = (0..=n)
        .map(|k| k as f64 * h)
        .max_by(|&a, &b| omega1(traj, a).total_cmp(&omega1(traj, b)))
        .unwrap();
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = ((best - h).max(0.0), (best + h).min(traj.duration()));
    while b - a > 1e-12 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if omega1(traj, c) > omega1(traj, d) {
            b = d;
        } else {
            a = c;
        }
    }
    let t = 0.5 * (a + b);
    (t, omega1(traj, t))
}

#[test]
fn a_velocity_peak_between_coarse_samples_is_found_and_said_to_be_between_them() {
    let (traj, opts) = limited_spline();
    let (t_peak, peak) = true_peak_omega1(&traj);
    assert!(peak > OMEGA1_LIMIT, "the job must break its limit: {peak}");
    for rate in [0.5, 1.0, 3.0, 10.0, 100.0, 1000.0] {
        let r = report(&traj, &opts, rate);
        let v = violation(&r, ViolationKind::Velocity, 1, rate);
        // The search between the samples finds the true peak.
        let rel = (v.worst_value.abs() - peak) / peak;
        assert!(rel.abs() <= 1e-11, "{rate} Hz: {rel:e}");
        assert!(
            (v.worst.t - t_peak).abs() < 1e-3,
            "{rate} Hz: {}",
            v.worst.t
        );
        assert_eq!(r.peak_omega[0], v.worst_value.abs(), "{rate} Hz");
        assert!(v.between_samples, "{rate} Hz");
        // The output samples that break it, counted independently.
        let over = traj
            .samples(rate)
            .unwrap()
            .filter(|s| s.as_ref().unwrap().joints.qd.x.abs() > OMEGA1_LIMIT)
            .count() as u64;
        assert_eq!(v.samples, over, "{rate} Hz");
        assert!(v.samples > 0 || v.between_samples, "{rate} Hz");
        if over == 0 {
            let text = v.to_string();
            assert!(text.contains("only between the output samples"), "{text}");
        }
        assert!(r.dense_instants >= plan::CHECK_INSTANTS, "{rate} Hz");
        assert_eq!(r.samples, traj.sample_count(rate).unwrap(), "{rate} Hz");
    }
    // 10 Hz and 1 Hz have no sample near the peak: only the grid between them sees it.
    for rate in [1.0, 10.0] {
        let r = report(&traj, &opts, rate);
        assert!(
            r.violations
                .iter()
                .all(|v| v.samples == 0 && v.between_samples)
        );
    }
}

/// A dense output is checked at its samples, with no grid besides; its peak is
/// still the true one, found between the samples near the largest sampled value.
#[test]
fn a_dense_output_is_checked_at_its_samples_only() {
    let (traj, opts) = limited_spline();
    let rate = 2.0 * plan::CHECK_INSTANTS as f64 / traj.duration();
    assert_eq!(plan::check_rate(&traj, &opts).unwrap(), 6000.0);
    let opts = RunOptions { rate, ..opts };
    assert_eq!(plan::check_rate(&traj, &opts).unwrap(), rate);
    let r = report(&traj, &opts, rate);
    assert_eq!(r.dense_instants, 0);
    let (_, peak) = true_peak_omega1(&traj);
    assert_eq!(r.violations.len(), 1, "{:?}", r.violations);
    let v = &r.violations[0];
    assert!(v.samples > 0 && v.between_samples, "{v}");
    assert!((v.worst_value.abs() - peak).abs() <= 1e-11 * peak, "{v}");
}

/// The largest |q̇|, |q̈|, |q⃛| per joint, and [|ṗ|, |p̈|, 0] of the tool, over
/// 100,001 instants and both sides of every instant where the motion may change
/// abruptly: a reference that the checks' peaks (searched for between their grid's
/// instants) must not fall below.
fn scanned_peaks(traj: &Trajectory) -> [[f64; 3]; 4] {
    let n = 100_000;
    let h = traj.duration() / n as f64;
    let margin = 1e-9 * traj.duration().max(1e-3);
    let mut times: Vec<f64> = (0..=n).map(|k| k as f64 * h).collect();
    for t in traj.critical_times() {
        times.extend([t - margin, t + margin]);
    }
    let mut peaks = [[0.0f64; 3]; 4];
    for t in times {
        let s = traj.sample(t.clamp(0.0, traj.duration())).unwrap();
        let j = s.joints;
        for (k, v) in [j.qd, j.qdd, j.qddd].iter().enumerate() {
            for i in 0..3 {
                peaks[k][i] = peaks[k][i].max(v[i].abs());
            }
        }
        peaks[3][0] = peaks[3][0].max(s.cart.v.norm());
        peaks[3][1] = peaks[3][1].max(s.cart.a.norm());
    }
    peaks
}

/// Every example at coarse rates, at 1 kHz and at 20 kHz (a long pass, whose chunks
/// nearest each peak are scanned after it): the same joint-rate and tool peaks from
/// every grid (the maxima of the motion, not of its samples). Found by review: at
/// 20 kHz the jerk of `09-bezier-spline` came out 4.4e-8 short (its magnitudes
/// peak in more chunks than were scanned), and the tool's acceleration, not
/// searched for, differed between rates by 2e-5.
#[test]
fn every_example_at_coarse_rates_reports_the_peaks_of_a_dense_scan() {
    let mut files: Vec<_> = std::fs::read_dir(examples())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 11);
    for file in files {
        let (traj, opts) = trajectory(&std::fs::read_to_string(&file).unwrap());
        same_peaks_at_every_rate(&traj, &opts, &[0.7, 7.0, 1000.0, 20_000.0], &file.display());
    }
}

/// The joint rates' and the tool's peaks of `traj` at each of `rates`: the same at
/// every rate (to 1e-10), never below a scan five times denser than the checks'
/// grid (1e-12: a fresh sample's rounding), and above it by no more than the scan
/// misses between its instants (1e-4).
fn same_peaks_at_every_rate(
    traj: &Trajectory,
    opts: &RunOptions,
    rates: &[f64],
    name: &dyn std::fmt::Display,
) {
    let scan = scanned_peaks(traj);
    let mut first = None;
    let mut first_range = None;
    for &rate in rates {
        let r = report(traj, opts, rate);
        // The angles' ranges: the same at every rate too (a long pass's angle
        // extremes were once left unsearched: θ3's maximum of 04-parametric 6e-9 rad
        // short at 20 kHz).
        let range = *first_range.get_or_insert(r.theta_range);
        for (i, (now, then)) in r.theta_range.iter().zip(&range).enumerate() {
            for k in 0..2 {
                let (got, was) = (now[k], then[k]);
                assert!(
                    (got - was).abs() <= 1e-10 * was.abs().max(1.0),
                    "{name}, {rate} Hz, theta{} {}: {got} against {was} at {} Hz",
                    i + 1,
                    ["min", "max"][k],
                    rates[0]
                );
            }
        }
        // A smooth motion has no step between samples that the rates beneath do not
        // explain (no false alarm of the tests for undeclared steps), and its
        // samples or the denser grid resolve it.
        assert!(
            r.violations.iter().all(|v| !matches!(
                v.kind,
                ViolationKind::VelocityStepBetweenSamples
                    | ViolationKind::AccelerationStepBetweenSamples
                    | ViolationKind::Unresolved
            )),
            "{name}, {rate} Hz: {:?}",
            r.violations
        );
        let tool = [r.peak_speed, r.peak_acceleration, 0.0];
        let got = [r.peak_omega, r.peak_alpha, r.peak_jerk, tool];
        let first = *first.get_or_insert(got);
        for k in 0..4 {
            for i in 0..3 {
                let (got, want, was) = (got[k][i], scan[k][i], first[k][i]);
                let quantity = match k {
                    0..3 => format!("derivative {} of joint {}", k + 1, i + 1),
                    _ => ["the tool's speed", "the tool's acceleration", "nothing"][i].into(),
                };
                let what = format!(
                    "{name}, {rate} Hz, {quantity}: {got} against the scan's {want} and {was} at {} Hz",
                    rates[0]
                );
                assert!((got - was).abs() <= 1e-10 * was, "{what}");
                assert!(got >= want * (1.0 - 1e-12), "{what}");
                assert!(got <= want * (1.0 + 1e-4) + 1e-12, "{what}");
            }
        }
    }
}

/// The number of output samples at `rate` whose rate `d` (0 = velocity, 1 =
/// acceleration, 2 = jerk) of joint `i` exceeds `limit`, counted independently.
fn samples_over(traj: &Trajectory, rate: f64, d: usize, i: usize, limit: f64) -> u64 {
    traj.samples(rate)
        .unwrap()
        .filter(|s| {
            let j = s.as_ref().unwrap().joints;
            [j.qd, j.qdd, j.qddd][d][i].abs() > limit
        })
        .count() as u64
}

/// Found by review: the two sides of an instant (a profile switch, the end) were
/// counted as output samples, and the worst place could come before the first.
/// The line with acceleration limits just below its peaks, at 1 Hz (samples at 0,
/// 1, 2 s and the end): each count is that of the output samples over the limit,
/// and no first place is after its worst.
#[test]
fn only_output_samples_are_counted_and_the_first_place_is_never_after_the_worst() {
    let text = std::fs::read_to_string(examples().join("01-line.toml"))
        .unwrap()
        .replace("[path]", "[arm.limits]\nalpha = [2.0, 2.4, 3.3]\n\n[path]");
    let (traj, opts) = trajectory(&text);
    for rate in [1.0, 10.0, 1000.0] {
        let r = report(&traj, &opts, rate);
        // The three accelerations over their limits, each once: the changes of ω
        // between samples that their peaks explain (found by review as twins of
        // each, "only between the output samples") are not reported.
        assert_eq!(r.violations.len(), 3, "{rate} Hz: {:?}", r.violations);
        for v in &r.violations {
            assert!(v.first.t <= v.worst.t, "{rate} Hz: {v}");
            if v.kind == ViolationKind::Acceleration {
                let i = usize::from(v.joint.unwrap() - 1);
                let over = samples_over(&traj, rate, 1, i, v.limit);
                assert_eq!(v.samples, over, "{rate} Hz: {v}");
                assert!(v.between_samples || over > 0, "{rate} Hz: {v}");
            }
        }
    }
}

/// Found by review: on an arc about the yaw axis, ω3 is constant over the cruise,
/// and a limit a hair below it is broken at every sample there; the denser grid's
/// values, equal to rounding, took the worst place between the samples. The worst
/// stays at an output sample.
#[test]
fn a_plateau_broken_at_every_sample_keeps_its_worst_at_a_sample() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[arm.limits]\nomega = [5.0, 5.0, 0.4999999999]\n[path]\ntype = \"arc\"\ncenter = [0.0, 0.0, 0.1]\nnormal = [0.0, 0.0, 1.0]\nstart = [0.4, 0.0, 0.1]\nangle_deg = 90\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n";
    let (traj, opts) = trajectory(text);
    for rate in [1.0, 7.0] {
        let r = report(&traj, &opts, rate);
        let v = violation(&r, ViolationKind::Velocity, 3, rate);
        assert!(!v.between_samples, "{rate} Hz: {v}");
        assert_eq!(
            v.samples,
            samples_over(&traj, rate, 0, 2, v.limit),
            "{rate} Hz"
        );
        assert!(v.first.t <= v.worst.t, "{rate} Hz: {v}");
        // An excess of 2e-10 is printed with significant digits, not as 0.0%, in
        // the violation and in the summary's table (the hunt found "(by 0.0%)" and
        // "0.01 (-0.0000)").
        let text = v.to_string();
        assert!(text.contains("(by 2.00e-8%)"), "{text}");
        let opts = RunOptions { rate, ..opts };
        let out = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {}).unwrap();
        let summary = plan::Summary::new(&traj, &out, rate, false).to_string();
        assert!(summary.contains("0.4999999999 (-1.00e-10)"), "{summary}");
    }
}

/// Found by this session's hunt: a sphere whose radius ripples, where |q⃛1| has
/// two local maxima 7.9 ms apart whose values differ by 6.4e-5; the grid of a
/// coarse output sampled the lower one higher, and the search around it alone
/// reported a peak 6.4e-5 short, "violations none" at 0.5–7 Hz and a violation
/// from 10 Hz. Every local maximum that may be the largest is now searched around.
#[test]
fn near_equal_maxima_give_the_same_peak_at_every_rate() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"spherical\"\ncenter = [0.0, 0.0, 0.0]\nrho = \"0.40 + 0.01*sin(40*t + 1.1)\"\nphi = \"t\"\ntheta = \"0.1\"\nt = [0.0, 3.0]\n[profile]\ntype = \"polynomial-345\"\nduration = 3.0\n";
    let (traj, opts) = trajectory(text);
    same_peaks_at_every_rate(
        &traj,
        &opts,
        &[0.5, 1.0, 7.0, 10.0, 100.0],
        &"the rippled sphere",
    );
}

/// Found by this session's hunt: two Gaussian bumps of a line, the second 0.5%
/// lower, fitted to an α3 limit of 0.01 rad/s² at 10 Hz: the grid's largest |α3|
/// was on the lower bump, and the fitted motion broke the limit by 1.1e-3 (a scan
/// of it shows 0.0100108). The fitted motion now keeps the limit at every rate it
/// is fitted at, on a scan 5 times denser than the checks' grid.
#[test]
fn a_motion_fitted_at_a_coarse_rate_keeps_its_limit_between_the_samples() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[arm.limits]\nalpha = [1000.0, 1000.0, 0.01]\n[path]\ntype = \"parametric\"\nx = \"0.2*t - 0.1\"\ny = \"0.35 + 1e-6*exp(-((t-0.3)/5e-4)^2) + 0.995e-6*exp(-((t-0.7)/5e-4)^2)\"\nz = \"0.10\"\nt = [0.0, 1.0]\n[profile]\ntype = \"polynomial-345\"\nduration = 20.0\nfit_joint_limits = true\n";
    for rate in [1.0, 10.0] {
        let (traj, opts) = trajectory(text);
        let opts = RunOptions { rate, ..opts };
        let (fitted, _) = plan::fit(traj, &opts).unwrap();
        let alpha3 = scanned_peaks(&fitted)[1][2];
        assert!(alpha3 <= 0.01, "{rate} Hz: {alpha3}");
        assert!(
            report(&fitted, &opts, rate).violations.is_empty(),
            "{rate} Hz"
        );
    }
}

/// Found by this session's hunt: the smallest θ1 of the parametric example lies
/// between the samples, 1.6e-8 rad below a limit that 0.5, 1 and 1 kHz outputs
/// passed. The angles' extremes are searched for between the samples too.
#[test]
fn an_angle_limit_broken_between_the_samples_is_found_at_every_rate() {
    let text = std::fs::read_to_string(examples().join("04-parametric.toml"))
        .unwrap()
        .replace(
            "[path]",
            "[arm.limits]\ntheta1 = [0.78189516, 2.0]\n\n[path]",
        );
    let (traj, opts) = trajectory(&text);
    let mut lowest = None;
    for rate in [0.5, 1.0, 7.0, 1000.0] {
        let r = report(&traj, &opts, rate);
        let v = violation(&r, ViolationKind::Position, 1, rate);
        assert!(v.worst_value < 0.78189516, "{rate} Hz: {v}");
        let low = *lowest.get_or_insert(r.theta_range[0][0]);
        assert!((r.theta_range[0][0] - low).abs() < 1e-12, "{rate} Hz");
    }
}

/// Found by this session's second hunt: a line with a z ripple whose |q⃛2| peaks at
/// 65.1239 rad/s³ near t = 66.34 s, a sharp maximum that the 1 kHz samples see
/// 0.2% low, below another maximum's 64.9753. On a pass this long (133,000
/// samples) only the chunk holding the largest sampled value was searched, so the
/// peak came out 2.3e-3 short. Every chunk within 1% of the largest so far is now
/// scanned for its local maxima. Reference: the largest |q⃛2| of a 10 µs scan
/// around the peak.
#[test]
fn a_long_pass_finds_a_maximum_its_samples_see_low() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"-0.15 + 0.3*t\"\ny = \"0.35\"\nz = \"0.10 + 0.0001*(1 + 0.0001*sin(3.141592653589793*t))*sin(3000*t)\"\nt = [0.0, 1.0]\n[profile]\ntype = \"s-curve\"\nv_max = 0.0055\na_max = 0.05\nj_max = 0.5\n";
    let (traj, opts) = trajectory(text);
    let want = (0..=30_000)
        .map(|k| 66.2 + 1e-5 * f64::from(k))
        .map(|t| traj.sample(t).unwrap().joints.qddd.y.abs())
        .fold(0.0, f64::max);
    assert!(want > 65.12, "{want}");
    for rate in [1000.0, 700.0] {
        let r = report(&traj, &opts, rate);
        assert!(traj.sample_count(rate).unwrap() > 40_000);
        // Which chunks are searched depends on the chunks' figures alone, not on
        // which thread finished first (found by review).
        for threads in [1, 3] {
            let other = RunOptions { threads, ..opts };
            assert_eq!(
                report(&traj, &other, rate),
                r,
                "{rate} Hz, {threads} threads"
            );
        }
        let got = r.peak_jerk[1];
        assert!(
            got >= want * (1.0 - 1e-9) && got <= want * (1.0 + 1e-6),
            "{rate} Hz: {got} against {want}"
        );
    }
}

/// Found by the ninth session's hunt: a 1.5-turn helix about the yaw axis (ω3 about
/// 1.43 rad/s) at 0.4 Hz turns the base by 3.57 rad between output samples, which
/// the check of angles that jump by more than π refused ("theta3 jumps by
/// 3.571281 rad"), though nothing jumps. Between a coarse output's samples that
/// test is left to its denser grid: the job passes at every coarse rate, its
/// samples do turn by more than π, and a real jump is still refused (the unit tests
/// of the checker hold that).
#[test]
fn a_base_turning_more_than_half_a_turn_between_coarse_samples_is_no_jump() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"helix\"\ncenter = [0.0, 0.0, 0.05]\nradius = 0.35\npitch = 0.02\nturns = 1.5\nstart_angle = 0.0\n[profile]\ntype = \"s-curve\"\nv_max = 0.5\na_max = 2.0\nj_max = 20.0\n";
    let (traj, opts) = trajectory(text);
    for rate in [0.2, 0.4, 1.0, 1000.0] {
        let r = report(&traj, &opts, rate);
        assert!(r.violations.is_empty(), "{rate} Hz: {:?}", r.violations);
    }
    let turns: Vec<f64> = traj
        .samples(0.4)
        .unwrap()
        .map(|s| s.unwrap().joints.q.z)
        .collect();
    let largest = turns
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    assert!(largest > std::f64::consts::PI, "{largest}");
}

/// Found by the ninth session's hunt: a smooth fillet of radius 10 µm (a hyperbola,
/// `sqrt(u² + r²) - r`) crossed at 0.01 m/s bends in about 1 ms, and the joint jerks'
/// lobes beside it are narrower still: at 1 and 2 kHz the searches over the
/// sampling interval found |q⃛1| 2.1% short, and a jerk limit between the two was
/// "violations none" there and refused at 1.4 kHz. Where a search lands in a bend
/// faster than a few sampling intervals, the joint rates are scanned on the bend's
/// own time scale: the same peaks at every rate, equal to a scan at 0.2 µs over
/// the bend (an independent reference), and the limit refused at every rate.
#[test]
fn the_joint_rates_beside_a_bend_tighter_than_the_sampling_are_found() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[arm.limits]\njerk = [33400.0, 1e9, 1e9]\n[path]\ntype = \"parametric\"\nx = \"0.1*t\"\ny = \"0.35 + sqrt((0.1*t-0.0333)*(0.1*t-0.0333) + 1e-5*1e-5) - 1e-5\"\nz = \"0.1\"\nt = [0.0, 1.0]\n[profile]\ntype = \"s-curve\"\nv_max = 0.01\na_max = 1.0\nj_max = 10.0\n";
    let (traj, opts) = trajectory(text);
    // The bend: where the tool's acceleration peaks (v²/r = 10 m/s² at the apex),
    // located by a coarse scan, then scanned at 0.2 µs over ±5 ms.
    let n = 200_000;
    let t_end = traj.duration();
    let apex = (0..=n)
        .map(|k| traj.sample(k as f64 * t_end / n as f64).unwrap())
        .max_by(|a, b| a.cart.a.norm().total_cmp(&b.cart.a.norm()))
        .unwrap()
        .t;
    let mut jerk = [0.0f64; 3];
    for k in -25_000..=25_000 {
        let t = (apex + k as f64 * 2e-7).clamp(0.0, t_end);
        let j = traj.sample(t).unwrap().joints.qddd;
        for i in 0..3 {
            jerk[i] = jerk[i].max(j[i].abs());
        }
    }
    assert!(jerk[0] > 33400.0, "{jerk:?}");
    for rate in [500.0, 1000.0, 1400.0, 2000.0, 10_000.0] {
        let r = report(&traj, &opts, rate);
        for (i, &want) in jerk.iter().enumerate() {
            // The reference's spacing leaves it below the peak by up to ~1e-6.
            let got = r.peak_jerk[i];
            assert!(
                got >= want * (1.0 - 1e-12),
                "{rate} Hz, joint {}: {got} < {want}",
                i + 1
            );
            assert!(
                got <= want * (1.0 + 1e-5),
                "{rate} Hz, joint {}: {got} > {want}",
                i + 1
            );
        }
        violation(&r, ViolationKind::Jerk, 1, rate);
    }
}

/// Found by the ninth session's second review: a circle round (0, 0.35) of radius
/// 0.08 m every 6 s with an s-curve, 20,502 s long, so that even 1 Hz gives more
/// than 20,000 samples (no denser grid), with sparse outputs whose interval is
/// longer than the profile's ramps (0.1 s). At 5–7 Hz the test for undeclared steps
/// refused it (the whole start ramp lay between two samples, whose accelerations
/// do not explain the velocity's change); at 11–15 Hz |α2|, 0.2327 in the start
/// ramp, read 0.2263 (the largest sampled values lie all round the cruise, so the
/// first chunk was not scanned again) and a limit of 0.23 passed. Now the steps are
/// not tested across a profile switch, and the chunks holding the switch times are
/// scanned again: no step at 5–7 Hz, and the limit refused at every rate, its peak
/// the same as at 100 Hz.
#[test]
fn a_long_sparse_output_keeps_its_start_ramp() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[arm.limits]\njerk = [1e9, 1e9, 1e9]\nalpha = [10.0, 0.23, 10.0]\n[path]\ntype = \"parametric\"\nx = \"0.08*sin(t)\"\ny = \"0.35 + 0.08*cos(t)\"\nz = \"0.10\"\nt = [0.0, 21469.644194632645]\n[profile]\ntype = \"s-curve\"\nv_max = 0.08377580409572782\na_max = 2.0\nj_max = 20.0\n";
    let (traj, opts) = trajectory(text);
    let dense = report(&traj, &opts, 100.0).peak_alpha[1];
    assert!(dense > 0.23, "{dense}");
    for rate in [5.0, 7.0, 11.0, 14.0] {
        let r = report(&traj, &opts, rate);
        assert!(r.dense_instants == 0, "{rate} Hz");
        assert!(
            r.violations
                .iter()
                .all(|v| v.kind == ViolationKind::Acceleration),
            "{rate} Hz: {:?}",
            r.violations
        );
        let v = violation(&r, ViolationKind::Acceleration, 2, rate);
        assert!(
            (v.worst_value.abs() - dense).abs() <= 1e-9 * dense,
            "{rate} Hz: {v}"
        );
    }
}
