//! End-to-end tests of the planner against independent references: the FK
//! invariant, finite differences of the sampled trajectory itself, closed forms
//! (v²/R on a circle), and the contract of every bundled example.

mod common;

use scara3d::io::Job;
use scara3d::plan::{self, RunOptions, Sample, Trajectory, ViolationKind};

fn trajectory(text: &str) -> (Trajectory, RunOptions) {
    Job::from_toml(text)
        .unwrap_or_else(|e| panic!("job: {e}"))
        .into_trajectory()
        .unwrap_or_else(|e| panic!("trajectory: {e}"))
}

const ARM: &str = "[arm]\nl1 = 0.30\nl2 = 0.25\n";

fn helix_job(extra_arm: &str, profile: &str) -> String {
    format!(
        "{ARM}{extra_arm}\n[path]\ntype = \"helix\"\ncenter = [0.0, 0.35, 0.05]\nradius = 0.08\npitch = 0.03\nturns = 2.0\nstart_angle = 0.0\n\n[profile]\n{profile}\n"
    )
}

const SCURVE: &str = "type = \"s-curve\"\nv_max = 0.25\na_max = 1.0\nj_max = 10.0";

fn all_samples(traj: &Trajectory, rate: f64) -> Vec<Sample> {
    traj.samples(rate)
        .unwrap()
        .map(|s| s.unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

#[test]
fn fk_of_every_sample_is_on_the_path() {
    let (traj, _) = trajectory(&helix_job("", SCURVE));
    let arm = traj.arm().clone();
    let mut n = 0;
    for s in all_samples(&traj, 200.0) {
        let p = arm.forward(&s.joints.q);
        let c = traj.path().curve().position(s.u);
        assert!(
            (p - c).norm() < 1e-9,
            "t = {}: |FK(q) - C(u)| = {}",
            s.t,
            (p - c).norm()
        );
        assert!((s.cart.p - c).norm() < 1e-12);
        n += 1;
    }
    assert!(n > 100);
}

/// q̇, q̈, q⃛ and ṗ, p̈, p⃛ against central differences of the sampled trajectory
/// (random access at t ± h): independent of the chain-rule formulas.
#[test]
fn derivatives_match_finite_differences_of_the_trajectory() {
    let (traj, _) = trajectory(&helix_job("", SCURVE));
    let t_end = traj.duration();
    let h = 1e-4;
    for k in 1..40 {
        let t = t_end * k as f64 / 40.0 + 1.234e-3;
        let [m, c, p] = [t - h, t, t + h].map(|t| traj.sample(t).unwrap());
        let fd = |a: f64, b: f64| (b - a) / (2.0 * h);
        for i in 0..3 {
            let checks = [
                ("qd", c.joints.qd[i], fd(m.joints.q[i], p.joints.q[i])),
                ("qdd", c.joints.qdd[i], fd(m.joints.qd[i], p.joints.qd[i])),
                ("v", c.cart.v[i], fd(m.cart.p[i], p.cart.p[i])),
                ("a", c.cart.a[i], fd(m.cart.v[i], p.cart.v[i])),
            ];
            for (name, exact, approx) in checks {
                let tol = 1e-5 * (1.0 + exact.abs());
                assert!(
                    (exact - approx).abs() < tol,
                    "{name}[{i}] at t = {t}: exact {exact}, finite difference {approx}"
                );
            }
        }
        // Jerks: away from the S-curve's switch instants the jerk is smooth.
        let sw = traj.profile().switch_times();
        if sw.iter().all(|&ts| (ts - t).abs() > 10.0 * h) {
            for i in 0..3 {
                let approx = fd(m.joints.qdd[i], p.joints.qdd[i]);
                let exact = c.joints.qddd[i];
                assert!(
                    (exact - approx).abs() < 1e-4 * (1.0 + exact.abs()),
                    "qddd[{i}] at t = {t}: exact {exact}, finite difference {approx}"
                );
                let approx = fd(m.cart.a[i], p.cart.a[i]);
                let exact = c.cart.j[i];
                assert!((exact - approx).abs() < 1e-4 * (1.0 + exact.abs()));
            }
        }
    }
}

#[test]
fn speed_along_the_path_is_the_profiles() {
    let (traj, _) = trajectory(&helix_job("", SCURVE));
    for s in all_samples(&traj, 100.0) {
        let sdot = traj.profile().eval(s.t).v;
        assert!((s.cart.v.norm() - sdot).abs() < 1e-9, "t = {}", s.t);
        let s_prof = traj.profile().eval(s.t).s;
        assert!((traj.path().s_at(s.u) - s_prof).abs() < 1e-9);
    }
}

/// The paper's eq. 20 scales C'' by the path acceleration a(t), which is zero at
/// cruise: it predicts no acceleration on a circle at constant speed. The true
/// acceleration is centripetal, v²/R.
#[test]
fn circle_at_constant_speed_has_centripetal_acceleration_v2_over_r_not_eq20() {
    let r = 0.1;
    let v = 0.2;
    let text = format!(
        "{ARM}\n[path]\ntype = \"arc\"\ncenter = [0.0, 0.35, 0.1]\nnormal = [0.0, 0.0, 1.0]\nstart = [0.1, 0.35, 0.1]\nangle = 6.0\n\n[profile]\ntype = \"trapezoidal\"\nv_max = {v}\na_max = 2.0\n"
    );
    let (traj, _) = trajectory(&text);
    let mut cruise = 0;
    for s in all_samples(&traj, 500.0) {
        let ps = traj.profile().eval(s.t);
        if (ps.v - v).abs() < 1e-12 && ps.a == 0.0 {
            cruise += 1;
            let a = s.cart.a.norm();
            assert!(
                (a - v * v / r).abs() < 1e-9,
                "|a| = {a}, v²/R = {}",
                v * v / r
            );
        }
    }
    assert!(
        cruise > 100,
        "the profile must cruise for this test to mean anything"
    );
}

#[test]
fn theta3_stays_continuous_through_plus_minus_pi() {
    // Behind the arm: the heading passes atan2(0, -0.3) = π.
    let text = format!(
        "{ARM}\n[path]\ntype = \"line\"\nfrom = [0.2, -0.3, 0.1]\nto = [-0.2, -0.3, 0.1]\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n"
    );
    let (traj, _) = trajectory(&text);
    let samples = all_samples(&traj, 500.0);
    let first = samples.first().unwrap().joints.q.z;
    let last = samples.last().unwrap().joints.q.z;
    let expect_first = 0.2f64.atan2(-0.3);
    assert!((first - expect_first).abs() < 1e-9);
    // Continuous: it ends beyond π rather than jumping to −π.
    let expect_last = (-0.2f64).atan2(-0.3) + std::f64::consts::TAU;
    assert!((last - expect_last).abs() < 1e-9, "last θ3 = {last}");
    for w in samples.windows(2) {
        assert!((w[1].joints.q.z - w[0].joints.q.z).abs() < 0.01);
    }
}

#[test]
fn a_helix_beyond_reach_is_rejected_with_its_place() {
    let text = format!(
        "{ARM}\n[path]\ntype = \"helix\"\ncenter = [0.0, 0.35, 0.05]\nradius = 0.30\npitch = 0.03\nturns = 1.0\nstart_angle = 0.0\n\n[profile]\n{SCURVE}\n"
    );
    let err = Job::from_toml(&text)
        .unwrap()
        .into_trajectory()
        .unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("s = ") && msg.contains("p = ("), "{msg}");
    assert!(
        msg.to_lowercase().contains("reach") || msg.contains("workspace"),
        "{msg}"
    );
}

#[test]
fn joint_limit_violation_is_reported_and_fitting_cures_it() {
    // The helix at these speeds peaks near 0.68, 0.61, 0.92 rad/s, 2.6-2.8 rad/s² and
    // 25-33 rad/s³ per joint: every limit below is broken.
    let limits = "[arm.limits]\nomega = [0.5, 0.5, 0.6]\nalpha = [2.0, 2.0, 2.0]\njerk = [20.0, 20.0, 20.0]\n";
    let (traj, mut opts) = trajectory(&helix_job(limits, SCURVE));
    let limit = *traj.limits();
    let out = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {}).unwrap();
    let v = &out.report.violations;
    assert!(!v.is_empty(), "the fast profile must break a limit");
    assert!(
        v.iter()
            .any(|v| v.kind == ViolationKind::Velocity && v.joint.is_some())
    );
    let first = v[0];
    assert!(first.worst_value.abs() > first.limit);

    opts.fit_joint_limits = true;
    opts.rate = 50.0;
    let (slow, passes) = plan::fit(traj, &opts).unwrap();
    assert!(passes >= 1);
    assert!(slow.time_scale() < 1.0);
    let out = plan::run(&slow, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {}).unwrap();
    assert!(
        out.report.violations.is_empty(),
        "{:?}",
        out.report.violations
    );
    // Independently of the checker: every sample within every limit, also at a
    // much denser rate than the one fitted at, with offset instants (the review
    // found up to 0.14% excess between samples at a coarse rate).
    for s in all_samples(&slow, opts.rate)
        .into_iter()
        .chain((0..30_000).map(|k| {
            slow.sample(1.3e-5 + k as f64 * slow.duration() / 30_000.0)
                .unwrap()
        }))
    {
        for i in 0..3 {
            assert!(
                s.joints.qd[i].abs() <= limit.velocity[i].unwrap(),
                "{} > {} at t = {}",
                s.joints.qd[i].abs(),
                limit.velocity[i].unwrap(),
                s.t
            );
            assert!(s.joints.qdd[i].abs() <= limit.acceleration[i].unwrap());
            assert!(s.joints.qddd[i].abs() <= limit.jerk[i].unwrap());
        }
    }
    // And fitting is tight: some limit is nearly reached (within 2%).
    let r = &out.report;
    let tight = (0..3).any(|i| {
        r.peak_omega[i] > 0.98 * limit.velocity[i].unwrap()
            || r.peak_alpha[i] > 0.98 * limit.acceleration[i].unwrap()
            || r.peak_jerk[i] > 0.98 * limit.jerk[i].unwrap()
    });
    assert!(tight, "fitting should slow down no more than needed: {r:?}");
}

#[test]
fn time_scaling_scales_joint_derivatives_by_powers_of_lambda() {
    let (traj, _) = trajectory(&helix_job("", SCURVE));
    let t0 = 1.3;
    let a = traj.sample(t0).unwrap();
    let lambda = 0.6;
    let slow = traj.with_time_scale(lambda).unwrap();
    let b = slow.sample(t0 / lambda).unwrap();
    assert!((a.joints.q - b.joints.q).norm() < 1e-12);
    assert!((a.joints.qd * lambda - b.joints.qd).norm() < 1e-10);
    assert!((a.joints.qdd * lambda.powi(2) - b.joints.qdd).norm() < 1e-9);
    assert!((a.joints.qddd * lambda.powi(3) - b.joints.qddd).norm() < 1e-8);
}

#[test]
fn sequential_and_random_access_agree() {
    let (traj, _) = trajectory(&helix_job("", SCURVE));
    for s in all_samples(&traj, 50.0) {
        let r = traj.sample(s.t).unwrap();
        assert!((r.joints.q - s.joints.q).norm() < 1e-12, "t = {}", s.t);
        assert!((r.u - s.u).abs() < 1e-12);
    }
}

#[test]
fn samples_start_and_end_at_rest_on_the_path_ends() {
    let (traj, _) = trajectory(&helix_job("", SCURVE));
    let samples = all_samples(&traj, 1000.0);
    let (first, last) = (samples[0], *samples.last().unwrap());
    assert_eq!(first.t, 0.0);
    assert!(last.t >= traj.duration() && last.t < traj.duration() + 1e-3);
    assert_eq!(first.s, 0.0);
    assert!((last.s - traj.length()).abs() < 1e-12);
    for s in [first, last] {
        assert!(s.cart.v.norm() < 1e-12 && s.joints.qd.norm() < 1e-12);
    }
    assert_eq!(samples.len() as u64, traj.sample_count(1000.0).unwrap());
}

#[test]
fn absurd_sample_counts_are_refused_before_any_work() {
    let (traj, mut opts) = trajectory(&helix_job("", SCURVE));
    opts.rate = 1e7;
    opts.max_samples = 1000;
    let mut called = false;
    let err = plan::run(
        &traj,
        &opts,
        None,
        &mut |_, _| {
            called = true;
            Ok(())
        },
        &mut |_, _| {},
    )
    .unwrap_err();
    assert!(!called);
    assert!(
        err.to_string().contains("more than the limit of 1000"),
        "{err}"
    );
}

#[test]
fn every_bundled_example_plans_cleanly() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut seen = 0;
    let mut paths = std::collections::BTreeSet::new();
    let mut profiles = std::collections::BTreeSet::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let job = Job::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let (traj, mut opts) = job
            .into_trajectory()
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        opts.rate = opts.rate.min(200.0);
        let (traj, _) = plan::fit(traj, &opts).unwrap();
        let out = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(
            out.report.violations.is_empty(),
            "{}: {:?}",
            p.display(),
            out.report.violations
        );
        assert!(out.report.max_position_error < 1e-9, "{}", p.display());
        assert!(out.report.max_speed_error < 1e-8, "{}", p.display());
        paths.insert(traj.path().kind());
        profiles.insert(traj.profile().kind());
        seen += 1;
    }
    assert!(seen >= 11);
    for k in [
        "line",
        "arc",
        "helix",
        "parametric",
        "spherical",
        "bezier",
        "spline",
        "spherical-spline",
        "bezier-spline",
        "composite",
    ] {
        assert!(paths.contains(k), "no example of path type {k}");
    }
    for k in [
        "trapezoidal",
        "modified-trapezoidal",
        "s-curve",
        "polynomial-345",
        "polynomial-4567",
        "cycloidal",
    ] {
        assert!(profiles.contains(k), "no example of profile type {k}");
    }
}

/// Chunks are cut at fixed sample indices, so the encoded output is the same bit
/// for bit whatever the number of threads.
#[test]
fn output_is_identical_for_any_number_of_threads() {
    let (traj, mut opts) = trajectory(&helix_job("", SCURVE));
    opts.rate = 3000.0;
    let format = scara3d::io::Format::Csv;
    let encode =
        move |first: u64, samples: &[Sample], out: &mut Vec<u8>| format.encode(first, samples, out);
    let mut outputs = Vec::new();
    for threads in [1, 2, 3] {
        opts.threads = threads;
        let mut bytes = Vec::new();
        let mut count = 0;
        let out = plan::run(
            &traj,
            &opts,
            Some(&encode),
            &mut |samples, b| {
                count += samples.len() as u64;
                bytes.extend_from_slice(b);
                Ok(())
            },
            &mut |_, _| {},
        )
        .unwrap();
        assert_eq!(count, out.samples);
        outputs.push((bytes, out.report));
    }
    assert!(outputs[0].0.len() > 1_000_000);
    for o in &outputs[1..] {
        assert!(o.0 == outputs[0].0, "bytes differ between thread counts");
        assert_eq!(o.1, outputs[0].1);
    }
    // And the chunked encoding equals one sequential pass, sample by sample.
    let mut seq = Vec::new();
    for (i, s) in traj.samples(opts.rate).unwrap().enumerate() {
        format.encode(i as u64, &[s.unwrap()], &mut seq).unwrap();
    }
    let a = String::from_utf8(outputs[0].0.clone()).unwrap();
    let b = String::from_utf8(seq).unwrap();
    for (la, lb) in a.lines().zip(b.lines()) {
        let fa: Vec<f64> = la.split(',').map(|x| x.parse().unwrap()).collect();
        let fb: Vec<f64> = lb.split(',').map(|x| x.parse().unwrap()).collect();
        for (x, y) in fa.iter().zip(&fb) {
            assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{la}\n{lb}");
        }
    }
    assert_eq!(a.lines().count(), b.lines().count());
}

fn line_job(to: &str) -> String {
    format!(
        "{ARM}\n[path]\ntype = \"line\"\nfrom = [0.1, 0.3, 0.3]\nto = {to}\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n"
    )
}

#[test]
fn a_path_through_the_yaw_axis_is_refused_with_its_place() {
    let err = Job::from_toml(&line_job("[-0.1, -0.3, 0.3]"))
        .unwrap()
        .into_trajectory()
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("yaw axis") && err.contains("s = 0.316"),
        "{err}"
    );
}

#[test]
fn passing_near_the_yaw_axis_is_a_reported_violation_never_a_nan() {
    let (traj, mut opts) = trajectory(&line_job("[-0.1, -0.29, 0.3]"));
    opts.rate = 100.0;
    let out = plan::run(
        &traj,
        &opts,
        None,
        &mut |samples, _| {
            assert!(
                samples
                    .iter()
                    .all(|s| s.row().iter().all(|v| v.is_finite()))
            );
            Ok(())
        },
        &mut |_, _| {},
    )
    .unwrap();
    let v = &out.report.violations;
    assert_eq!(v.len(), 1, "{v:?}");
    assert_eq!(v[0].kind, ViolationKind::NearYawAxis);
    assert!(v[0].worst_value < 0.005 && v[0].worst.t > 1.6 && v[0].worst.t < 1.7);
}

/// Every joint angle is continuous (no 2π jumps between samples), on the front and
/// the back reach; checked on the samples themselves, independently of the checker.
fn assert_continuous(text: &str) -> Vec<Sample> {
    let (traj, _) = trajectory(text);
    let samples = all_samples(&traj, 100.0);
    for w in samples.windows(2) {
        for i in 0..3 {
            let step = (w[1].joints.q[i] - w[0].joints.q[i]).abs();
            // At most |ω|·Δt plus a little curvature: far below any 2π jump.
            let bound = w[0].joints.qd[i].abs().max(w[1].joints.qd[i].abs()) * 0.01 * 1.5 + 1e-6;
            assert!(
                step <= bound,
                "theta{} steps by {step} at t = {}",
                i + 1,
                w[1].t
            );
        }
    }
    samples
}

#[test]
fn theta2_stays_continuous_through_plus_minus_pi_front_reach() {
    // Found by review: θ2 went 3.14078 → −3.14041 between two samples.
    let text = format!(
        "{ARM}\n[path]\ntype = \"line\"\nfrom = [0.0, 0.03, -0.08]\nto = [0.0, 0.03, -0.16]\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.05\na_max = 0.5\n"
    );
    let s = assert_continuous(&text);
    let max = s.iter().map(|s| s.joints.q.y).fold(f64::MIN, f64::max);
    assert!(
        max > std::f64::consts::PI,
        "the motion must cross θ2 = π: max {max}"
    );
}

#[test]
fn theta2_stays_continuous_on_the_back_reach_and_fits_a_shifted_limit() {
    let path = "[path]\ntype = \"line\"\nfrom = [0.0, -0.35, 0.10]\nto = [0.0, -0.35, -0.40]\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n";
    let text = format!("{ARM}elbow = \"up\"\nreach = \"back\"\n\n{path}");
    assert_continuous(&text);
    // With θ2 limited to [0, 6.2] the continuous branch fits after a 2π turn: no
    // violation (the review found a false one).
    let text = format!(
        "{ARM}elbow = \"up\"\nreach = \"back\"\n[arm.limits]\ntheta2 = [0.0, 6.2]\n\n{path}"
    );
    let (traj, mut opts) = trajectory(&text);
    opts.rate = 100.0;
    let out = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {}).unwrap();
    assert!(
        out.report.violations.is_empty(),
        "{:?}",
        out.report.violations
    );
    let [lo, hi] = out.report.theta_range[1];
    assert!(lo >= 0.0 && hi <= 6.2, "θ2 in [{lo}, {hi}]");
}

/// A base whose window is three turns away ([18, 21] or [−20, −17] rad: a yaw axis counted from a
/// cable's wound-up end) gets the whole motion shifted by 6π into it, and every
/// sample's θ3 is the unlimited plan's plus 6π (within rounding), θ1 and θ2 the
/// same to the bit; four turns away too, beyond the earlier search's three.
#[test]
fn a_base_window_several_turns_away_gets_the_motion_shifted_into_it() {
    let line = "[path]\ntype = \"line\"\nfrom = [0.25, 0.15, 0.05]\nto = [-0.10, 0.35, 0.20]\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n";
    let free = all_samples(&trajectory(&format!("{ARM}\n{line}")).0, 100.0);
    for (window, turns) in [([18.0, 21.0], 3.0), ([-20.0, -17.0], -3.0)] {
        let text = format!(
            "{ARM}[arm.limits]\ntheta3 = [{}, {}]\n\n{line}",
            window[0], window[1]
        );
        assert!(violations_of(&text).is_empty(), "{window:?}");
        let shifted = all_samples(&trajectory(&text).0, 100.0);
        assert_eq!(shifted.len(), free.len());
        for (a, b) in shifted.iter().zip(&free) {
            let want = b.joints.q.z + turns * std::f64::consts::TAU;
            assert!(
                (a.joints.q.z - want).abs() < 1e-12,
                "{} vs {want}",
                a.joints.q.z
            );
            assert!(
                a.joints.q.z >= window[0] && a.joints.q.z <= window[1],
                "{}",
                a.joints.q.z
            );
            assert_eq!((a.joints.q.x, a.joints.q.y), (b.joints.q.x, b.joints.q.y));
        }
    }
    // Four turns away, beyond the earlier search's three (found by review): a line
    // whose θ3 lies in [−2.8, −2.1] rad fits [24, 25] rad after 8π.
    let far = "[path]\ntype = \"line\"\nfrom = [-0.10, 0.35, 0.05]\nto = [-0.25, 0.15, 0.20]\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n";
    let text = format!("{ARM}[arm.limits]\ntheta3 = [24.0, 25.0]\n\n{far}");
    assert!(violations_of(&text).is_empty());
    let free = all_samples(&trajectory(&format!("{ARM}\n{far}")).0, 100.0);
    let shifted = all_samples(&trajectory(&text).0, 100.0);
    for (a, b) in shifted.iter().zip(&free) {
        let want = b.joints.q.z + 4.0 * std::f64::consts::TAU;
        assert!(
            (a.joints.q.z - want).abs() < 1e-12,
            "{} vs {want}",
            a.joints.q.z
        );
        assert!((24.0..=25.0).contains(&a.joints.q.z), "{}", a.joints.q.z);
    }
}

/// A trapezoid's acceleration steps at its switch times (from 0 to a_max at t = 0,
/// a closed form), so each joint's jerk is infinite there: the summary's plain
/// `peak_jerk` says ∞ (`null` in JSON), not the largest finite jerk beside the step,
/// which `jerk[i].peak` keeps with `step_at` = 0 (found by review: a script reading
/// `peak_jerk` saw 5.05 rad/s³). An S-curve's jerk is finite: the two agree.
#[test]
fn an_infinite_jerk_is_infinite_in_the_summary_peaks_and_null_in_json() {
    let summary = |text: &str| {
        let (traj, mut opts) = trajectory(text);
        opts.rate = 100.0;
        let out = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {}).unwrap();
        plan::Summary::new(&traj, &out, opts.rate, false)
    };
    let line = "[path]\ntype = \"line\"\nfrom = [0.25, 0.15, 0.05]\nto = [-0.10, 0.35, 0.20]\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n";
    let s = summary(&format!("{ARM}\n{line}"));
    for j in 0..3 {
        assert_eq!(s.peak_jerk[j], f64::INFINITY, "{:?}", s.jerk[j]);
        assert_eq!(s.jerk[j].step_at, Some(0.0));
        assert!(s.jerk[j].peak.is_finite() && s.jerk[j].peak > 0.0);
        // The acceleration itself is finite.
        assert!(s.peak_alpha[j].is_finite() && s.peak_alpha[j] == s.alpha[j].peak);
    }
    assert!(
        s.to_json().contains("\"peak_jerk\":[null,null,null]"),
        "{}",
        s.to_json()
    );
    let s = summary(&helix_job("", SCURVE));
    for j in 0..3 {
        assert!(s.jerk[j].step_at.is_none());
        assert_eq!(s.peak_jerk[j], s.jerk[j].peak);
        assert!(s.peak_jerk[j].is_finite());
    }
}

fn violations_of(text: &str) -> Vec<scara3d::plan::Violation> {
    let (traj, mut opts) = trajectory(text);
    opts.rate = 100.0;
    plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
        .unwrap()
        .report
        .violations
}

const CORNER_PATH: &str = "[path]\ntype = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [0.20, 0.20, 0.10]\nto = [0.20, 0.35, 0.10]\n[[path.segments]]\ntype = \"line\"\nfrom = [0.20, 0.35, 0.10]\nto = [0.05, 0.35, 0.10]\n";

/// Of two corners, the larger jump is the worst, also on a joint without an
/// acceleration limit (found by review: the 5.7° kink's 0.0017 rad/s stayed the
/// worst beside the 84° corner's 0.376). The jump there is J⁻¹ Δṗ at the corner
/// point, with Δṗ = v (d₂ − d₁) at the cruise speed v = 0.1 m/s.
#[test]
fn the_worst_of_two_corners_is_the_larger_jump_without_limits() {
    let text = format!(
        "{ARM}\n[path]\ntype = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [-0.1, 0.3, 0.1]\nto = [0.0, 0.3, 0.1]\n[[path.segments]]\ntype = \"line\"\nfrom = [0.0, 0.3, 0.1]\nto = [0.1, 0.31, 0.1]\n[[path.segments]]\ntype = \"line\"\nfrom = [0.1, 0.31, 0.1]\nto = [0.1, 0.41, 0.1]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.1\na_max = 0.5\n"
    );
    let arm = scara3d::kinematics::Arm::default();
    let corner = scara3d::Vec3::new(0.1, 0.31, 0.1);
    let q = arm
        .inverse(&corner, scara3d::kinematics::Branch::default())
        .unwrap();
    let d1 = scara3d::Vec3::new(0.1, 0.01, 0.0).normalize();
    let d2 = scara3d::Vec3::new(0.0, 1.0, 0.0);
    let jump = arm.jacobian_inverse(&q).unwrap() * ((d2 - d1) * 0.1);
    let v = violations_of(&text);
    let mut seen = 0;
    for v in v.iter().filter(|v| v.kind == ViolationKind::VelocityJump) {
        let j = usize::from(v.joint.unwrap()) - 1;
        // The 84° corner is at u = 2, the kink at u = 1.
        if jump[j].abs() > 1e-3 {
            assert!((v.worst.u - 2.0).abs() < 1e-6, "{v}: u = {}", v.worst.u);
            assert!(
                (v.worst_value - jump[j].abs()).abs() < 1e-6 * jump[j].abs().max(1.0),
                "{v} vs {}",
                jump[j]
            );
            seen += 1;
        }
    }
    assert!(seen >= 2, "{v:?}");
}

/// Found by review: a 90° corner crossed at speed was "violations none", though the
/// tool velocity steps there (infinite acceleration).
#[test]
fn a_corner_crossed_at_speed_is_an_infinite_acceleration_violation() {
    let text = format!(
        "{ARM}\n{CORNER_PATH}\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n"
    );
    let v = violations_of(&text);
    assert!(!v.is_empty());
    for v in &v {
        assert_eq!(v.kind, ViolationKind::VelocityJump, "{v}");
        // At the corner: s = 0.15 m.
        assert!((v.worst.s - 0.15).abs() < 1e-6, "{v}");
    }
}

/// Found in session 2: a corner written inside a formula (`abs`, `min`, `max`) was
/// "violations none" — it was no breakpoint, so neither side of it was checked. The
/// corner of x = 0.1|t − 1| lies at t = 1, s = |C(1) − C(0)| = √(0.1² + 0.05²) m, and
/// the yaw velocity steps there (θ3 = atan2(x, y) turns back); ρ, hence θ1 and θ2,
/// have zero slope on both sides, so only θ3 jumps. min/max corners likewise, on a
/// spherical path.
#[test]
fn a_corner_inside_a_formula_is_an_infinite_acceleration_violation() {
    let profile = "[profile]\ntype = \"polynomial-345\"\nduration = 4.0\n";
    let text = format!(
        "{ARM}\n[path]\ntype = \"parametric\"\nx = \"0.10*abs(t - 1)\"\ny = \"0.35\"\nz = \"0.10 + 0.05*t\"\nt = [0.0, 2.0]\n\n{profile}"
    );
    let v = violations_of(&text);
    assert_eq!(v.len(), 1, "{v:?}");
    assert_eq!(v[0].kind, ViolationKind::VelocityJump, "{}", v[0]);
    assert_eq!(v[0].joint, Some(3), "{}", v[0]);
    let s_corner = (0.1f64 * 0.1 + 0.05 * 0.05).sqrt();
    assert!((v[0].worst.s - s_corner).abs() < 1e-8, "{}", v[0]);
    // The same line without the corner (x = 0.1 (1 − t) is smooth) passes.
    let smooth = text.replace("0.10*abs(t - 1)", "0.10*(1 - t)");
    assert!(violations_of(&smooth).is_empty());
    // A spherical path whose radius is the smaller of two lines: a corner where they
    // cross (t = 0.5); the polar angle min(...) never switches inside [0, 2].
    let text = format!(
        "{ARM}\n[path]\ntype = \"spherical\"\ncenter = [0.0, 0.0, 0.1]\nrho = \"min(0.30 + 0.1*t, 0.40 - 0.1*t)\"\nphi = \"1.2 + 0.1*t\"\ntheta = \"min(0.1*t, 1)\"\nt = [0.0, 2.0]\n\n{profile}"
    );
    let v = violations_of(&text);
    assert!(!v.is_empty());
    for v in &v {
        assert_eq!(v.kind, ViolationKind::VelocityJump, "{v}");
        // Reported just after the corner: 1e-9 of the duration later.
        assert!(
            (v.worst.u - 0.5).abs() < 1e-7,
            "u = {:e}: {v}",
            v.worst.u - 0.5
        );
    }
}

/// A C1 joint (line into a tangent arc) steps the curvature: infinite joint jerk,
/// reported where a jerk limit is set and only then.
#[test]
fn a_curvature_step_breaks_a_jerk_limit_only_where_one_is_set() {
    let example = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/10-composite.toml"),
    )
    .unwrap();
    assert!(violations_of(&example).is_empty());
    let limited = example.replace(
        "l2 = 0.25\n",
        "l2 = 0.25\n[arm.limits]\njerk = [100.0, 100.0, 100.0]\n",
    );
    let v = violations_of(&limited);
    assert!(!v.is_empty());
    assert!(
        v.iter().all(|v| v.kind == ViolationKind::AccelerationJump),
        "{v:?}"
    );
}

/// A trapezoidal profile steps the path acceleration at its switch times: infinite
/// joint jerk wherever a jerk limit is set.
#[test]
fn a_trapezoidal_profile_breaks_any_joint_jerk_limit() {
    let example = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/01-line.toml"),
    )
    .unwrap();
    let limited = example.replace(
        "reach = \"front\"\n",
        "reach = \"front\"\n[arm.limits]\njerk = [50.0, 50.0, 50.0]\n",
    );
    let v = violations_of(&limited);
    assert!(!v.is_empty());
    assert!(
        v.iter().all(|v| v.kind == ViolationKind::AccelerationJump),
        "{v:?}"
    );
    // The same motion with an S-curve has finite jerk: it can be fitted.
    let smooth = limited.replace(
        "type = \"trapezoidal\"",
        "type = \"s-curve\"\nj_max = 5.0\nfit_joint_limits = true",
    );
    let (traj, opts) = trajectory(&smooth);
    let (traj, _) = plan::fit(traj, &opts).unwrap();
    let out = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {}).unwrap();
    assert!(
        out.report.violations.is_empty(),
        "{:?}",
        out.report.violations
    );
}

/// Found by review: a Bézier whose first two control points coincide (C'(0) = 0, a
/// standard smooth start) could not be planned at all. At rest the tool leaves along
/// C''(0) ∝ P2 − P0 with acceleration s̈(0).
#[test]
fn a_bezier_with_a_repeated_first_control_point_plans() {
    let text = format!(
        "{ARM}\n[path]\ntype = \"bezier\"\npoints = [[0.20, 0.20, 0.05], [0.20, 0.20, 0.05], [0.10, 0.45, 0.15], [-0.05, 0.40, 0.20]]\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n"
    );
    let (traj, _) = trajectory(&text);
    let s0 = traj.sample(0.0).unwrap();
    let dir = scara3d::Vec3::new(-0.10, 0.25, 0.10).normalize();
    assert!((s0.cart.a - dir * 1.0).norm() < 1e-9, "{:?}", s0.cart.a);
    assert_eq!(s0.cart.v.norm(), 0.0);
    // Just after the start, the exact derivatives agree with finite differences.
    let h = 1e-5;
    for t in [1e-3, 1e-2, 0.05] {
        let [m, c, p] = [t - h, t, t + h].map(|t| traj.sample(t).unwrap());
        for i in 0..3 {
            let fd = (p.cart.p[i] - m.cart.p[i]) / (2.0 * h);
            assert!((c.cart.v[i] - fd).abs() < 1e-6, "v at t = {t}");
            let fd = (p.joints.q[i] - m.joints.q[i]) / (2.0 * h);
            assert!(
                (c.joints.qd[i] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                "qd at t = {t}"
            );
        }
    }
    let (traj, mut opts) = trajectory(&text);
    opts.rate = 200.0;
    let out = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {}).unwrap();
    assert!(out.report.violations.is_empty() && out.report.max_position_error < 1e-9);
    // Found in the eighth session: within the arc-length inversion's tolerance of
    // the start (s ≤ 1e-12 of the length, t up to about 1 µs here) u is not
    // resolved, and the samples of a rate above 1 MHz were refused as "the tool
    // moves through a stationary parameter". There the state is the tangent's:
    // ṗ = a t T and p̈ = a T (the trapezoid's closed form, a = 1 m/s²), to 1e-5.
    let (traj, _) = trajectory(&text);
    for t in [1e-7, 3e-7, 8.47e-7, 1.2e-6, 2e-6, 1e-5] {
        let s = traj.sample(t).unwrap_or_else(|e| panic!("t = {t}: {e}"));
        assert!(
            (s.cart.v - dir * t).norm() <= 1e-5 * t,
            "v at t = {t}: {:?}",
            s.cart.v
        );
        assert!(
            (s.cart.a - dir).norm() <= 1e-5,
            "a at t = {t}: {:?}",
            s.cart.a
        );
    }
    // Found by review: between the tolerance `Path::locate` stops at (which adds
    // 8 ulps of the length) and the window above, samples were refused; with
    // a_max = 0.76346173599 the 1 MHz sample at 1 µs fell there.
    let gap = text.replace("a_max = 1.0", "a_max = 0.76346173599");
    let (traj, _) = trajectory(&gap);
    traj.sample(1e-6).unwrap();
    // The same path backwards, arriving on its repeated last control point:
    // ṗ = a (T_end − t) T and p̈ = −a T, with T the direction it arrives along.
    let back = text.replace(
        "[[0.20, 0.20, 0.05], [0.20, 0.20, 0.05], [0.10, 0.45, 0.15], [-0.05, 0.40, 0.20]]",
        "[[-0.05, 0.40, 0.20], [0.10, 0.45, 0.15], [0.20, 0.20, 0.05], [0.20, 0.20, 0.05]]",
    );
    let (traj, _) = trajectory(&back);
    let end = traj.duration();
    for left in [1e-7, 3e-7, 8.47e-7, 1.2e-6, 2e-6, 1e-5] {
        let what = format!("{left} s before the end");
        let s = traj
            .sample(end - left)
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        assert!(
            (s.cart.v + dir * left).norm() <= 1e-5 * left,
            "v {what}: {:?}",
            s.cart.v
        );
        assert!((s.cart.a - dir).norm() <= 1e-5, "a {what}: {:?}", s.cart.a);
    }
}

/// Found by the robustness tests: x = 0.05 t^1e6 rises 5 cm in the last 1e-5 of the
/// domain, finer than any arc-length table resolves, and the tool jumped 5 cm
/// between two samples with "violations none". The chord between consecutive
/// samples can never exceed the arc length they advance: that catches it.
#[test]
fn a_spike_finer_than_the_arc_length_table_is_reported_not_followed() {
    let text = format!(
        "{ARM}\n[path]\ntype = \"parametric\"\nx = \"0.05*t^1000000\"\ny = \"0.35 + 0.05*t\"\nz = \"0.1\"\nt = [0.0, 1.0]\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n"
    );
    match Job::from_toml(&text).unwrap().into_trajectory() {
        // Refusing the path outright is fine too.
        Err(_) => {}
        Ok(_) => {
            let v = violations_of(&text);
            assert!(
                v.iter().any(|v| v.kind == ViolationKind::ChordExceedsArc),
                "{v:?}"
            );
        }
    }
}

/// `Sampler::fill` (joint states four at a time in SIMD lanes, as the planner's
/// passes run) gives every sample to the bit as `Sampler::at_into` one at a time,
/// on every bundled example and on a line grazing the yaw axis (lanes declined near
/// it), for buffers that are and are not multiples of four.
#[test]
fn batched_sampling_is_one_at_a_time_sampling_to_the_bit() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut jobs: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().and_then(|e| e.to_str()) == Some("toml"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    jobs.push(line_job("[-0.1, -0.29, 0.3]"));
    // A stationary start of the parametrisation (the at-rest path of the sampler).
    jobs.push(format!(
        "{ARM}\n[path]\ntype = \"bezier\"\npoints = [[0.20, 0.20, 0.05], [0.20, 0.20, 0.05], [0.10, 0.45, 0.15], [-0.05, 0.40, 0.20]]\n\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n"
    ));
    let fields = |s: &Sample| {
        let j = &s.joints;
        let c = &s.cart;
        let mut v = vec![s.t, s.s, s.sd, s.u];
        for w in [c.p, c.v, c.a, c.j, j.q, j.qd, j.qdd, j.qddd] {
            v.extend([w.x, w.y, w.z]);
        }
        v.into_iter().map(f64::to_bits).collect::<Vec<_>>()
    };
    let mut compared = 0;
    for (j, text) in jobs.iter().enumerate() {
        let (traj, _) = trajectory(text);
        // Every third job time-scaled, at a rate that is not a divisor of a second.
        let (traj, rate) = if j % 3 == 0 {
            (traj.with_time_scale(0.37).unwrap(), 997.3)
        } else {
            (traj, 200.0)
        };
        let n = traj.sample_count(rate).unwrap();
        let mut one = traj.sampler();
        let single: Vec<Sample> = (0..n)
            .map(|i| {
                let mut s = Sample::default();
                one.at_into(i as f64 / rate, &mut s).map(|()| s)
            })
            .collect::<Result<_, _>>()
            .unwrap_or_else(|e| panic!("{e}"));
        for len in [7, 4096] {
            let mut sampler = traj.sampler();
            let mut first = 0u64;
            while first < n {
                let mut buf = vec![Sample::default(); len.min((n - first) as usize)];
                sampler.fill(first, rate, &mut buf).unwrap();
                for (k, s) in buf.iter().enumerate() {
                    let i = first as usize + k;
                    assert_eq!(
                        fields(s),
                        fields(&single[i]),
                        "sample {i}, buffers of {len}"
                    );
                    compared += 1;
                }
                first += buf.len() as u64;
            }
        }
    }
    assert!(compared > 10_000, "{compared}");
}

/// Where sampling fails mid-stream (a singularity guard the joint reference table
/// does not check), `Sampler::fill` returns the error the first failing
/// `Sampler::at_into` returns, for every start index and buffer length (so also
/// when a four-sample group is sent back to the scalar path); and it refuses a bad
/// rate or an index range that overflows, instead of sampling nonsense times.
#[test]
fn batched_sampling_fails_where_one_at_a_time_fails() {
    let job = Job::from_toml(&line_job("[-0.1, -0.29, 0.3]")).unwrap();
    let guard = scara3d::kinematics::SingularityGuard {
        min_radius: 0.12,
        min_elbow: 1e-6,
    };
    let traj = Trajectory::new(job.arm, job.branch, job.path, job.profile, guard).unwrap();
    let rate = 500.0;
    let n = traj.sample_count(rate).unwrap();
    // The first sample that fails, one at a time; starts around it put the failure
    // at every position of a four-sample group.
    let mut one = traj.sampler();
    let f = (0..n)
        .find(|&i| {
            one.at_into(i as f64 / rate, &mut Sample::default())
                .is_err()
        })
        .expect("the guard stops the line near the yaw axis");
    let mut failed = 0;
    for first in [0u64, 1, 2, 3, 5, f.saturating_sub(9)]
        .into_iter()
        .chain(f.saturating_sub(4)..=f)
    {
        for len in [1u64, 2, 3, 4, 5, 6, 7, 8, 9, 4096] {
            let len = len.min(n - first);
            let mut one = traj.sampler();
            let want = (0..len).find_map(|k| {
                let mut s = Sample::default();
                one.at_into((first + k) as f64 / rate, &mut s)
                    .err()
                    .map(|e| e.to_string())
            });
            let mut buf = vec![Sample::default(); len as usize];
            let got = traj
                .sampler()
                .fill(first, rate, &mut buf)
                .err()
                .map(|e| e.to_string());
            assert_eq!(got, want, "first {first}, length {len}");
            failed += usize::from(got.is_some());
        }
    }
    assert!(failed >= 40, "the guard must stop many of these: {failed}");
    let mut buf = vec![Sample::default(); 9];
    for bad in [0.0, -5.0, f64::NAN, f64::INFINITY] {
        let e = traj.sampler().fill(0, bad, &mut buf).unwrap_err();
        assert!(matches!(e, plan::PlanError::InvalidRate { .. }), "{e}");
    }
    let e = traj
        .sampler()
        .fill(u64::MAX - 2, rate, &mut buf)
        .unwrap_err();
    assert!(e.to_string().contains("first sample index"), "{e}");
}

/// Every field of a sample, as bits.
fn sample_bits(s: &Sample) -> Vec<u64> {
    let (j, c) = (&s.joints, &s.cart);
    let mut v = vec![s.t, s.s, s.sd, s.u];
    for w in [c.p, c.v, c.a, c.j, j.q, j.qd, j.qdd, j.qddd] {
        v.extend([w.x, w.y, w.z]);
    }
    v.into_iter().map(f64::to_bits).collect()
}

/// `Trajectory::samples` (blocks of samples computed ahead with `Sampler::fill`)
/// yields, item for item and to the bit, what one `Sampler::at` per time in
/// sequence gives: on every bundled example (a count that is no multiple of the
/// block), time-scaled at an odd rate, and where sampling fails mid-stream (the
/// error at the same item, and the items after it, which the stream goes on to
/// yield, the same too).
#[test]
fn the_sample_stream_is_one_at_a_time_sampling_to_the_bit() {
    let item = |r: Result<Sample, plan::PlanError>| match r {
        Ok(s) => Ok(sample_bits(&s)),
        Err(e) => Err(e.to_string()),
    };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut trajectories: Vec<(Trajectory, f64)> = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) == Some("toml") {
            let (traj, _) = trajectory(&std::fs::read_to_string(&path).unwrap());
            trajectories.push((traj.with_time_scale(0.61).unwrap(), 333.3));
        }
    }
    let job = Job::from_toml(&line_job("[-0.1, -0.29, 0.3]")).unwrap();
    let guard = scara3d::kinematics::SingularityGuard {
        min_radius: 0.12,
        min_elbow: 1e-6,
    };
    let failing = Trajectory::new(job.arm, job.branch, job.path, job.profile, guard).unwrap();
    trajectories.push((failing, 500.0));
    let (mut items, mut errors) = (0, 0);
    for (traj, rate) in &trajectories {
        let n = traj.sample_count(*rate).unwrap();
        let mut one = traj.sampler();
        let want: Vec<_> = (0..n).map(|i| item(one.at(i as f64 / rate))).collect();
        let got: Vec<_> = traj.samples(*rate).unwrap().map(item).collect();
        assert_eq!(got.len(), want.len());
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            assert_eq!(g, w, "item {i} of {n}");
        }
        items += n;
        errors += want.iter().filter(|w| w.is_err()).count();
    }
    assert!(items > 10_000, "{items}");
    assert!(errors > 0, "the guarded line must fail somewhere");
}

/// A line whose point (`which` = 0) or derivative (1, 2, 3) is NaN on a short
/// stretch between the points where the arc-length and reference tables sample
/// it: the tables are built, and sampling reaches the stretch.
#[derive(Debug)]
struct PoisonedLine {
    line: scara3d::path::Line,
    bad: (f64, f64),
    which: usize,
}

impl scara3d::path::Curve for PoisonedLine {
    fn domain(&self) -> (f64, f64) {
        self.line.domain()
    }
    fn eval(&self, u: f64) -> scara3d::path::CurvePoint {
        let mut c = self.line.eval(u);
        if u > self.bad.0 && u < self.bad.1 {
            [&mut c.p, &mut c.d1, &mut c.d2, &mut c.d3][self.which].y = f64::NAN;
        }
        c
    }
    fn kind(&self) -> &'static str {
        "poisoned line"
    }
    fn diagnose(&self, u: f64) -> Option<String> {
        (u > self.bad.0 && u < self.bad.1).then(|| format!("poisoned at u = {u}"))
    }
}

/// A path that is NaN between the tables' nodes is refused where sampling meets
/// it, with the place and the path's own diagnosis, and the same error by every
/// route: the stream (four samples at a time), one sample at a time, and the
/// chunked, threaded run. No NaN reaches a sample.
#[test]
fn a_nan_between_the_table_nodes_is_an_error_at_its_place_by_every_route() {
    use scara3d::Vec3;
    use scara3d::path::Line;
    use scara3d::plan::PlanError;
    for which in 0..4 {
        let line = Line::new(Vec3::new(0.25, 0.2, 0.05), Vec3::new(-0.15, 0.3, 0.1)).unwrap();
        let curve = PoisonedLine {
            line,
            bad: (0.5001, 0.5005),
            which,
        };
        let traj = common::trapezoidal_trajectory(Box::new(curve));
        let rate = 1000.0;
        let mut first_error = None;
        for (i, item) in traj.samples(rate).unwrap().enumerate() {
            match item {
                Ok(s) => {
                    assert!(s.row().iter().all(|v| v.is_finite()), "sample {i}");
                    assert!(!(s.u > 0.5001 && s.u < 0.5005), "sample {i} at u = {}", s.u);
                }
                Err(e) => {
                    first_error = Some((i, e));
                    break;
                }
            }
        }
        let (i, streamed) = first_error.unwrap_or_else(|| panic!("C^({which}): no error"));
        let PlanError::NonFinitePath { place, reason } = &streamed else {
            panic!("C^({which}), sample {i}: {streamed}");
        };
        assert!(place.u > 0.5001 && place.u < 0.5005, "{place:?}");
        assert_eq!(place.t, i as f64 / rate);
        assert_eq!(
            reason.as_deref(),
            Some(format!("poisoned at u = {}", place.u).as_str())
        );
        // One sample at a time from a fresh sampler: the same samples before it, the
        // same error at it.
        let mut sampler = traj.sampler();
        for k in 0..i {
            sampler.at(k as f64 / rate).unwrap();
        }
        let single = sampler.at(i as f64 / rate).unwrap_err();
        assert_eq!(single.to_string(), streamed.to_string());
        // The chunked run refuses the motion with the same error.
        for threads in [1, 2] {
            let opts = RunOptions {
                rate,
                threads,
                ..RunOptions::default()
            };
            let run = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {});
            let err = run.map(|o| o.samples).expect_err("the run fails");
            assert_eq!(
                err.to_string(),
                streamed.to_string(),
                "C^({which}): {threads} threads"
            );
        }
    }
}
