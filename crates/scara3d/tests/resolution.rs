//! Outputs sampled more sparsely than the motion moves. Found by review in the
//! ninth session: an output of 20,000 samples or more got no denser grid, so a
//! circle of period 2 s sampled at 1 Hz had every sample at the same phase and a
//! θ3 limit broken by 6e-4 rad read as kept; a line with a fast ripple (three
//! samples per period at 1 kHz) read |α2| 1.4% short. The checks now test whether
//! consecutive samples resolve the motion ([`ViolationKind::Unresolved`]) and
//! check it again on grids 4, 16, 64 times denser until they do.

use scara3d::io::Job;
use scara3d::plan::{self, Report, RunOptions, Trajectory, ViolationKind};

fn trajectory(text: &str) -> Trajectory {
    Job::from_toml(text)
        .unwrap_or_else(|e| panic!("job: {e}"))
        .into_trajectory()
        .unwrap_or_else(|e| panic!("trajectory: {e}"))
        .0
}

fn report(traj: &Trajectory, rate: f64) -> Report {
    let opts = RunOptions {
        rate,
        threads: 2,
        ..RunOptions::default()
    };
    plan::run(traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
        .unwrap()
        .report
}

/// A circle of radius 0.08 m about (0, 0.35) m, `turns` times round at 0.08π m/s
/// (a period of 2 s), with a trapezoidal profile; `limits` goes into `[arm.limits]`.
fn circle(turns: f64, limits: &str) -> String {
    let end = turns * 2.0 * std::f64::consts::PI;
    format!(
        "[arm]\nl1 = 0.30\nl2 = 0.25\n[arm.limits]\n{limits}\n[path]\ntype = \"parametric\"\nx = \"0.08*sin(t)\"\ny = \"0.35 + 0.08*cos(t)\"\nz = \"0.10\"\nt = [0.0, {end}]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.25132741228718347\na_max = 2.0\n"
    )
}

/// The heading θ3 = atan2(x, y) of the circle sweeps ±asin(0.08/0.35) (closed
/// form), whatever the rate: at 1 Hz (20,602 samples, no denser grid by count;
/// every sample at the same phase) and at 0.5 and 0.7 Hz (a denser grid of 1 and
/// 1.4 Hz by count, the first aliased too). A limit 3.6e-4 rad inside the sweep is
/// reported as broken at every rate. Before, the 1 Hz run read the sweep 6e-4 rad
/// short and "violations none".
#[test]
fn a_circle_sampled_at_its_own_period_sweeps_its_closed_form_heading() {
    let sweep = (0.08f64 / 0.35).asin();
    let traj = trajectory(&circle(10_300.0, "theta3 = [-1.0, 0.2300]"));
    for rate in [1.0, 0.5, 0.7] {
        let r = report(&traj, rate);
        let [lo, hi] = r.theta_range[2];
        assert!(
            (hi - sweep).abs() < 1e-9 && (lo + sweep).abs() < 1e-9,
            "{rate} Hz: theta3 in [{lo}, {hi}], the closed form ±{sweep}"
        );
        assert!(r.dense_instants > 0, "{rate} Hz: checked on no denser grid");
        let kinds: Vec<_> = r.violations.iter().map(|v| (v.kind, v.joint)).collect();
        assert_eq!(
            kinds,
            [(ViolationKind::Position, Some(3))],
            "{rate} Hz: {:?}",
            r.violations
        );
        assert!((r.violations[0].worst_value - sweep).abs() < 1e-9);
    }
}

/// A line along x with a z ripple of 12.5 nm at 2000 rad/s (about three samples
/// per period at 1 kHz): at 1 kHz (30,068 samples, no denser grid by count) the
/// peaks of the joint rates and the angles' ranges are those of a 20 kHz output
/// (63 samples per period, resolved by its own samples), to 1e-9 of each (the
/// jerks to 1e-7); before,
/// |α2| read 0.218773 at 1 kHz against 0.221978.
#[test]
fn a_ripple_faster_than_the_sampling_keeps_its_peaks() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"-0.1 + 0.2*t\"\ny = \"0.35\"\nz = \"0.10 + 1.25e-8*sin(60000*t)\"\nt = [0.0, 1.0]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.00666666\na_max = 0.1\n";
    let traj = trajectory(text);
    let fine = report(&traj, 20_000.0);
    assert_eq!(fine.dense_instants, 0, "20 kHz resolves it: {fine:?}");
    let r = report(&traj, 1000.0);
    assert!(r.violations.is_empty(), "{:?}", r.violations);
    assert!(r.dense_instants > 0, "1 kHz: checked on no denser grid");
    // The jerks to 1e-7: the identities test the angles and velocities, and the
    // jerks' peaks between samples are searched for heuristically (345.3673220 at
    // 1 kHz against 345.3673197).
    let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * b.abs().max(1e-3);
    for i in 0..3 {
        for (what, got, want, tol) in [
            ("omega", r.peak_omega[i], fine.peak_omega[i], 1e-9),
            ("alpha", r.peak_alpha[i], fine.peak_alpha[i], 1e-9),
            ("jerk", r.peak_jerk[i], fine.peak_jerk[i], 1e-7),
            (
                "min theta",
                r.theta_range[i][0],
                fine.theta_range[i][0],
                1e-9,
            ),
            (
                "max theta",
                r.theta_range[i][1],
                fine.theta_range[i][1],
                1e-9,
            ),
        ] {
            assert!(
                close(got, want, tol),
                "{what}{}: {got} against {want}",
                i + 1
            );
        }
    }
}

fn parametric(x: &str, y: &str, t: [f64; 2], profile: &str) -> String {
    format!(
        "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"{x}\"\ny = \"{y}\"\nz = \"0.10\"\nt = [{}, {}]\n[profile]\n{profile}\n",
        t[0], t[1]
    )
}

/// Found by review: a line with a corner rounded to 0.1 µm (`hypot(t, 1e-6)`),
/// crossed at 0.1 mm/s for 2829 s, was refused as unresolved at 200 Hz to 2 kHz:
/// the grids 4 to 64 times denser were each the whole motion's, and the 2.8 million
/// samples at 1 kHz left no room for them under the limit of 20 million instants.
/// The denser grids now cover the flagged intervals only (a few of them on either
/// side): at 1 kHz it passes, checked again at a few hundred instants.
#[test]
fn a_rounded_corner_is_checked_again_around_it_only() {
    let profile = "type = \"s-curve\"\nv_max = 0.0001\na_max = 0.001\nj_max = 0.01";
    let traj = trajectory(&parametric(
        "0.1*hypot(t, 1e-6)",
        "0.35 + 0.1*t",
        [-1.0, 1.0],
        profile,
    ));
    for rate in [100.0, 1000.0] {
        let r = report(&traj, rate);
        assert!(r.violations.is_empty(), "{rate} Hz: {:?}", r.violations);
        assert!(
            r.dense_instants > 0 && r.dense_instants < 10_000,
            "{rate} Hz: {} instants of denser grids",
            r.dense_instants
        );
    }
}

/// Found by review: an arc beside a base 3e4 m from the origin was refused as
/// unresolved at 100 Hz: its angles carry about 1e-11 rad of the coordinates'
/// rounding (3e4 m × 1.1e-16 / 0.3 m), which the identities' floor did not allow.
#[test]
fn a_base_far_from_the_origin_is_no_reason_to_refuse() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\nbase = [30000.0, -30000.0, 0.0]\n[path]\ntype = \"arc\"\nthrough = [[30000.2, -29999.75, 0.1], [30000.0, -29999.62, 0.15], [29999.8, -29999.75, 0.1]]\n[profile]\ntype = \"s-curve\"\nv_max = 0.2\na_max = 2.0\nj_max = 20.0\n";
    let traj = trajectory(text);
    for rate in [100.0, 1000.0] {
        let r = report(&traj, rate);
        assert!(r.violations.is_empty(), "{rate} Hz: {:?}", r.violations);
    }
}

/// Found by review: the circle of the first test followed by a nearly straight
/// stretch whose parametrisation slows sharply (a "near-cusp" of |C'| with a bend
/// time of about 1e9 s) read "violations none" at 1 Hz: the bend's window, eight
/// bend times on either side, covered the whole motion, and the resolution tests
/// skip the intervals beside a bend. Only a bend faster than the grid (its bend time
/// under four intervals) is skipped now: the heading's sweep is the closed form's
/// and its limit is broken.
#[test]
fn a_slow_bend_does_not_hide_an_aliased_circle() {
    let sweep = (0.08f64 / 0.35).asin();
    let end = 10_300.0 * 2.0 * std::f64::consts::PI;
    let text = format!(
        "[arm]\nl1 = 0.30\nl2 = 0.25\n[arm.limits]\ntheta3 = [-1.0, 0.2300]\n[path]\ntype = \"composite\"\n[[path.segments]]\ntype = \"parametric\"\nx = \"0.08*sin(t)\"\ny = \"0.35 + 0.08*cos(t)\"\nz = \"0.10\"\nt = [0.0, {end}]\n[[path.segments]]\ntype = \"parametric\"\nx = \"0.1*((t - 0.0495*atan((t-0.5)/0.05)) - 0.07282081987803488)/0.8543583602439302\"\ny = \"0.43 + 1e-9*t*t\"\nz = \"0.10\"\nt = [0.0, 1.0]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.25132741228718347\na_max = 2.0\n"
    );
    let traj = trajectory(&text);
    assert!(!traj.bend_times().is_empty(), "the slow bend is declared");
    let r = report(&traj, 1.0);
    let hi = r.theta_range[2][1];
    assert!(
        (hi - sweep).abs() < 1e-9,
        "theta3 up to {hi}, the closed form {sweep}"
    );
    let kinds: Vec<_> = r.violations.iter().map(|v| (v.kind, v.joint)).collect();
    assert_eq!(
        kinds,
        [(ViolationKind::Position, Some(3))],
        "{:?}",
        r.violations
    );
}

/// Found by review: a corner hidden in a formula (`sqrt((t − 0.3)² + 1e-300)`) at
/// 1 kHz was reported as breaking "no output sample", though the step lies between
/// two output samples: the grid 4 times denser that checks it again had replaced
/// the output's record. A step seen again keeps the output's count and first place.
#[test]
fn a_hidden_corner_seen_again_keeps_its_output_sample() {
    let profile = "type = \"s-curve\"\nv_max = 0.01\na_max = 0.1\nj_max = 1.0";
    let traj = trajectory(&parametric(
        "0.1*sqrt((t-0.3)*(t-0.3)+1e-300)",
        "0.35 + 0.1*t",
        [-1.0, 1.0],
        profile,
    ));
    let r = report(&traj, 1000.0);
    let steps: Vec<_> = r
        .violations
        .iter()
        .filter(|v| v.kind == ViolationKind::VelocityStepBetweenSamples)
        .collect();
    assert!(!steps.is_empty(), "{:?}", r.violations);
    for v in steps {
        assert_eq!(v.samples, 1, "{v}");
        assert!((v.first.u - 0.3).abs() < 1e-4, "{v}");
    }
}

/// Found by review (helper 34): a 1500 s line with a 700 Hz ripple lasting 1.2 s
/// was refused as unresolved at 1 kHz. The 4 kHz windows flagged more than 4096
/// intervals, so the next grid was to be the whole motion, 24 million instants,
/// above the limit of 20 million: refinement stopped. Flagged intervals within a
/// few intervals of one another are now one stretch, and the ripple's stretch is
/// checked again on its own: the motion passes, checked at a few tens of thousands
/// of instants; and a train of 0.3 ms pulses (helper 34's `tr0.5`, 5.6 s to check
/// before: a peak search for each window) passes with one search for all windows.
#[test]
fn a_long_fast_stretch_is_checked_again_as_one_window() {
    let ripple = "0.10 + 3e-11*0.5*(tanh((t-0.5)/1e-5) - tanh((t-0.5008)/1e-5))*sin(6597344.6*t)";
    let text = format!(
        "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"-0.1 + 0.2*t\"\ny = \"0.35\"\nz = \"{ripple}\"\nt = [0.0, 1.0]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.000133333\na_max = 0.05\n"
    );
    let r = report(&trajectory(&text), 1000.0);
    assert!(r.violations.is_empty(), "{:?}", r.violations);
    assert!(
        r.dense_instants > 4096 && r.dense_instants < 200_000,
        "{} instants of denser grids",
        r.dense_instants
    );
    let pulses = "0.10 + 1.8e-09*0.5*(tanh((t-0.49375)/0.0125) - tanh((t-0.50625)/0.0125))*exp(28.1448*(cos(25132.74123*t) - 1))";
    let text = format!(
        "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"-0.2 + 0.4*t\"\ny = \"0.35\"\nz = \"{pulses}\"\nt = [0.0, 1.0]\n[profile]\ntype = \"s-curve\"\nv_max = 0.01\na_max = 0.05\nj_max = 0.5\n"
    );
    let r = report(&trajectory(&text), 1000.0);
    assert!(r.violations.is_empty(), "{:?}", r.violations);
    assert!(r.dense_instants > 0, "checked again");
}
