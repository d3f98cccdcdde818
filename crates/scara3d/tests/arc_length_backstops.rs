//! The sample checks that catch an arc length that is wrong where the table or a
//! curve's claim cannot see it: found by the sixth session's adversarial tests, a
//! curve that claimed a constant speed it has only outside a narrow dip was planned
//! as "violations none" with the tool 90% slow in the dip.
//!
//! The curve: a straight line A → B run with the parameter speed
//! φ'(u) = 1 − D sech²((u − c)/w), a dip of depth D and width w; its arc length is
//! |B − A| φ(u) with φ(u) = u − D w tanh((u − c)/w) (a closed form).

mod common;

use scara3d::Vec3;
use scara3d::path::{Curve, CurvePoint, Path};
use scara3d::plan::{self, Report, RunOptions, Trajectory, Violation, ViolationKind};

const A: [f64; 3] = [0.25, 0.2, 0.05];
const B: [f64; 3] = [-0.15, 0.3, 0.1];

#[derive(Debug)]
struct DipLine {
    /// Where the dip is, in u.
    c: f64,
    /// Its width, in u.
    w: f64,
    /// Its depth (the parameter speed falls to 1 − depth of its value).
    depth: f64,
    /// Whether the curve claims the constant speed |B − A| (false in the dip).
    claim: bool,
}

impl DipLine {
    /// φ and its first three derivatives at u.
    fn phi(&self, u: f64) -> [f64; 4] {
        let (d, w) = (self.depth, self.w);
        let th = ((u - self.c) / w).tanh();
        let s2 = 1.0 - th * th;
        [
            u - d * w * th,
            1.0 - d * s2,
            2.0 * d / w * s2 * th,
            2.0 * d / (w * w) * s2 * (1.0 - 3.0 * th * th),
        ]
    }

    fn ends() -> (Vec3, Vec3) {
        (Vec3::new(A[0], A[1], A[2]), Vec3::new(B[0], B[1], B[2]))
    }
}

impl Curve for DipLine {
    fn domain(&self) -> (f64, f64) {
        (0.0, 1.0)
    }

    fn eval(&self, u: f64) -> CurvePoint {
        let (a, b) = DipLine::ends();
        let d = b - a;
        let f = self.phi(u);
        CurvePoint {
            p: a + d * f[0],
            d1: d * f[1],
            d2: d * f[2],
            d3: d * f[3],
        }
    }

    fn constant_speed(&self) -> Option<f64> {
        let (a, b) = DipLine::ends();
        self.claim.then(|| (b - a).norm())
    }

    fn kind(&self) -> &'static str {
        "dip line"
    }
}

fn trajectory(curve: DipLine) -> Trajectory {
    common::trapezoidal_trajectory(Box::new(curve))
}

/// The checks of `traj` run at `rate` Hz on `threads` threads.
fn report(traj: &Trajectory, rate: f64, threads: usize) -> Report {
    let opts = RunOptions {
        rate,
        threads,
        ..RunOptions::default()
    };
    plan::run(traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
        .unwrap()
        .report
}

fn violations(traj: &Trajectory, rate: f64, threads: usize) -> Vec<Violation> {
    report(traj, rate, threads).violations
}

/// A false claim of constant speed: the planner maps s to u = s / |B − A|, so in
/// the dip the tool moves at |ṗ| = φ'(u) ṡ. That is a `SpeedError` at the dip, whose
/// worst |ṗ| / ṡ is φ'(u) at its place (the closed form); the honest curve (no
/// claim: the arc-length table) has none.
#[test]
fn a_false_constant_speed_claim_is_a_speed_error_at_the_dip() {
    let dip = |claim| DipLine {
        c: 0.44399,
        w: 1e-4,
        depth: 0.9,
        claim,
    };
    let lying = trajectory(dip(true));
    let honest = trajectory(dip(false));
    for (rate, threads) in [(1000.0, 1), (1000.0, 2), (10_000.0, 2)] {
        let v = violations(&lying, rate, threads);
        let e = v
            .iter()
            .find(|v| v.kind == ViolationKind::SpeedError)
            .unwrap_or_else(|| panic!("no speed error at {rate} Hz: {v:?}"));
        let curve = dip(true);
        assert!((e.worst.u - curve.c).abs() < 3.0 * curve.w, "{e}");
        let ratio = e.worst_value / e.limit;
        let want = curve.phi(e.worst.u)[1];
        assert!((ratio - want).abs() < 1e-9, "{ratio} against {want}: {e}");
        assert!(ratio < 0.5, "{e}");
        let v = violations(&honest, rate, threads);
        assert!(
            v.iter().all(|v| v.kind != ViolationKind::SpeedError),
            "{v:?}"
        );
    }
}

/// A narrow dip of |C'| in a formula, between the arc-length table's nodes: the
/// table's length is then too long (the quadrature does not see the dip), and the
/// tool lags s by the difference from the dip on. Swept over widths and places: each
/// job whose table length is off from the closed form by more than 1e-9 m is refused
/// at the dip, by the chord against the arc (longer: `ChordExceedsArc`) or by the
/// arc against its length integrated afresh where a straight line cannot explain
/// a chord shorter than it (`ArcLengthError`). Before, 2 of 12 such jobs passed
/// with "violations none".
#[test]
fn a_dip_the_table_misses_is_refused_at_the_dip() {
    let (a, b) = DipLine::ends();
    let len = (b - a).norm();
    let mut wrong = 0;
    for w in [1e-5, 3e-5] {
        for k in 0..6 {
            let curve = DipLine {
                c: 0.44399 + 3.7e-5 * k as f64,
                w,
                depth: 0.9,
                claim: false,
            };
            let phi = format!("(t - {}*tanh((t - {})/{w}))", curve.depth * w, curve.c);
            let coord = |i: usize| format!("{} + ({})*{phi}", A[i], B[i] - A[i]);
            let text = format!(
                "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"{}\"\ny = \"{}\"\nz = \"{}\"\nt = [0.0, 1.0]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.1\na_max = 1.0\n",
                coord(0),
                coord(1),
                coord(2)
            );
            let (traj, _) = scara3d::io::Job::from_toml(&text)
                .unwrap()
                .into_trajectory()
                .unwrap();
            let truth = len * (curve.phi(1.0)[0] - curve.phi(0.0)[0]);
            if (traj.length() - truth).abs() <= 1e-9 {
                continue;
            }
            wrong += 1;
            for threads in [1, 2] {
                let v = violations(&traj, 1000.0, threads);
                let chord = v
                    .iter()
                    .find(|v| {
                        matches!(
                            v.kind,
                            ViolationKind::ArcLengthError | ViolationKind::ChordExceedsArc
                        )
                    })
                    .unwrap_or_else(|| {
                        panic!(
                            "w {w}, c {}: length off by {:e} m, yet {v:?}",
                            curve.c,
                            traj.length() - truth
                        )
                    });
                // First at the dip: within a sample's travel (Δu ≤ 0.1 / 0.42 · 1 ms).
                // (The worst may be where the table's interval ends, at u = 0.5,
                // where its error comes back: a second wrong step.)
                assert!((chord.first.u - curve.c).abs() < 3e-4, "{chord}");
            }
        }
    }
    assert!(wrong >= 6, "only {wrong} of the 12 dips fool the table");
}

/// No false alarm: random splines, Béziers and wavy formulas (whose arc-length
/// tables are right), sampled from 1 Hz to 1 kHz, have no `SpeedError` and no
/// `ArcLengthError`, however coarsely a sample interval spans their bends (near-cusps
/// of random splines included: 1800 such CLI runs were clean before this test; it
/// failed on a first version of the chord test without its 1° gate).
#[test]
fn smooth_random_paths_pass_at_every_rate() {
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut runs = 0;
    for i in 0..36 {
        let points: Vec<String> = (0..3 + i % 5)
            .map(|_| {
                let (r, a, z) = (0.15 + 0.35 * next(), 5.0 * next() - 2.5, 0.4 * next() - 0.1);
                format!("[{}, {}, {}]", r * f64::cos(a), r * f64::sin(a), z)
            })
            .collect();
        let path = match i % 3 {
            0 => format!(
                "type = \"spline\"\npoints = [{}]\nknots = \"{}\"\n",
                points.join(", "),
                ["uniform", "chord", "centripetal"][i / 3 % 3]
            ),
            1 => format!(
                "type = \"bezier\"\npoints = [{}]\n",
                points[..points.len().min(6)].join(", ")
            ),
            _ => format!(
                "type = \"parametric\"\nx = \"0.3 + {a}*sin({f}*t) + 0.02*t\"\ny = \"0.05 + {b}*cos({g}*t)\"\nz = \"0.1 + {a}*sin({g}*t)*cos({f}*t)\"\nt = [0.0, 2.0]\n",
                a = 0.005 + 0.075 * next(),
                b = 0.005 + 0.075 * next(),
                f = 1.0 + 39.0 * next(),
                g = 1.0 + 39.0 * next()
            ),
        };
        let profile = format!(
            "type = \"s-curve\"\nv_max = {}\na_max = {}\nj_max = {}\n",
            0.05 + next(),
            0.2 + 5.0 * next(),
            2.0 + 50.0 * next()
        );
        let text = format!("[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\n{path}\n[profile]\n{profile}");
        // A random path may leave the arm's reach: not what this test is about
        // (but no other refusal: a stationary parameter, say, would be a false one).
        let traj = match scara3d::io::Job::from_toml(&text)
            .unwrap_or_else(|e| panic!("{e}\n{text}"))
            .into_trajectory()
        {
            Ok((traj, _)) => traj,
            Err(scara3d::io::JobError::Plan(plan::PlanError::Kinematics { .. })) => continue,
            Err(e) => panic!("{e}\n{text}"),
        };
        for rate in [1.0, 3.0, 10.0, 30.0, 100.0, 1000.0] {
            let v = violations(&traj, rate, 1);
            assert!(
                v.iter().all(|v| !matches!(
                    v.kind,
                    ViolationKind::SpeedError | ViolationKind::ArcLengthError
                )),
                "{text}\nat {rate} Hz: {v:?}"
            );
            runs += 1;
        }
    }
    assert!(runs >= 24 * 6, "only {} of 36 paths in reach", runs / 6);
}

/// The parametric job of a line A → B run with `phi` as its parameter (a formula in
/// t), with an S-curve profile.
fn line_job(phi: &str) -> String {
    let coord = |i: usize| format!("{} + ({})*({phi})", A[i], B[i] - A[i]);
    format!(
        "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"{}\"\ny = \"{}\"\nz = \"{}\"\nt = [0.0, 1.0]\n[profile]\ntype = \"s-curve\"\nv_max = 0.1\na_max = 1.0\nj_max = 10.0\n",
        coord(0),
        coord(1),
        coord(2)
    )
}

fn planned(text: &str) -> Trajectory {
    scara3d::io::Job::from_toml(text)
        .unwrap_or_else(|e| panic!("{e}"))
        .into_trajectory()
        .unwrap_or_else(|e| panic!("{e}"))
        .0
}

/// Found by review: a straight line with a 10 µm ripple of 10 mm period (a right
/// table: its length is the closed form) was refused at 5–40 Hz, because samples on
/// the ripple's inflection points (curvature 0) with the velocities within 1° made
/// the chord look too short for the curvature seen. Such a suspicion is now settled
/// by integrating the length between the two samples afresh.
#[test]
fn a_fine_ripple_on_a_line_passes_at_every_rate() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"-0.2 + 0.4*t\"\ny = \"0.35 + 0.00001*sin(251.32741228718345*t)\"\nz = \"0.1\"\nt = [0.0, 1.0]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n";
    let traj = planned(text);
    for rate in [5.0, 8.0, 10.0, 17.0, 20.0, 37.0, 38.0, 40.0, 1012.0, 1055.0] {
        let v = violations(&traj, rate, 2);
        assert!(v.is_empty(), "at {rate} Hz: {v:?}");
    }
}

/// Found by review: a dip right after the start (c = 3 µ in u, from rest) makes the
/// table 12 µm too long; at 10 kHz the tool then moved back 2.3 µm in the step where
/// the sampler re-anchors on the table, with both velocities forward, which neither
/// chord test looked at. The step is now an `ArcLengthError`. Its disagreement is
/// the change of the table's error e(u) = s_table(u) − s(u) (s(u) in closed form)
/// over the run of samples that ends there: a run starts from a cold cursor on
/// the table and then follows the true arc length, and the planner samples its
/// chunks as runs of 1024 samples (`Trajectory::fill_split`), so the worst step
/// is where a run starts, and the run before it started 1024 samples earlier.
#[test]
fn a_step_back_of_the_tool_is_an_arc_length_error() {
    let phi = "t - 2.7e-5*tanh((t - 3e-6)/3e-5)";
    let traj = planned(&line_job(phi));
    let curve = DipLine {
        c: 3e-6,
        w: 3e-5,
        depth: 0.9,
        claim: false,
    };
    let (a, b) = DipLine::ends();
    let truth = (b - a).norm() * (curve.phi(1.0)[0] - curve.phi(0.0)[0]);
    let table_error = traj.length() - truth;
    assert!(table_error > 1e-5, "{table_error}");
    for threads in [1, 2] {
        let v = violations(&traj, 10_000.0, threads);
        let e = v
            .iter()
            .find(|v| v.kind == ViolationKind::ArcLengthError)
            .unwrap_or_else(|| panic!("{v:?}"));
        assert!(e.limit < 0.0, "the tool moved back: {e}");
        // Said as such, not as a path of negative length (found by review).
        let text = e.to_string();
        assert!(text.contains("parameter goes back along "), "{text}");
        assert!(!text.contains(" 1 output samples"), "{text}");
        let rate = 10_000.0;
        let index = (e.worst.t * rate).round();
        assert_eq!(index % 1024.0, 0.0, "{text}");
        let start = traj.sample((index - 1024.0) / rate).unwrap().u;
        let exact = |u: f64| (b - a).norm() * (curve.phi(u)[0] - curve.phi(0.0)[0]);
        let error = |u: f64| traj.path().s_at(u) - exact(u);
        let expected = error(e.worst.u) - error(start);
        let off = e.worst_value - e.limit;
        assert!(
            (off - expected).abs() < 1e-7 && expected > 1e-6,
            "{off} against {expected} (the table's error at the end {table_error})"
        );
    }
}

/// Found by review: a 2000 m path (2500 strokes of a thin ellipse, 67 minutes) was
/// refused at 1 kHz by both chord tests on the arc-length inversion's tolerance
/// alone (1e-12 of the length: 2e-9 m, above the fixed slack of 5.5e-10 m). The chord
/// tests now allow twice that tolerance.
#[test]
fn a_long_path_passes_the_chord_tests() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"0.2*sin(t)\"\ny = \"0.35 + 0.001*cos(t)\"\nz = \"0.1\"\nt = [0.0, 15708.0]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.5\na_max = 1.0\n";
    let traj = planned(text);
    assert!(traj.length() > 1999.0, "{}", traj.length());
    // Every tip (u = π/2 + kπ inside the domain: 5000 of them, radius 5 µm) is a
    // bend whose sides the checks sample; 257 nodes of |C'| saw a few of them, and
    // the checks then found the motion beside the others unresolved.
    assert_eq!(traj.bend_times().len(), 5000);
    let v = violations(&traj, 1000.0, 2);
    assert!(v.is_empty(), "{v:?}");
}

/// `Path::arc_between`, the second algorithm of the arc-length check, against the
/// closed form |B − A| (φ(b) − φ(a)) across a dip the table misses (w = 1e-5) and
/// away from it, over a sample's span and less.
#[test]
fn arc_between_is_the_closed_form_across_a_dip() {
    let curve = DipLine {
        c: 0.44399,
        w: 1e-5,
        depth: 0.9,
        claim: false,
    };
    let (a, b) = DipLine::ends();
    let len = (b - a).norm();
    let path = Path::new(Box::new(curve), 1e-10).unwrap();
    let curve = DipLine {
        c: 0.44399,
        w: 1e-5,
        depth: 0.9,
        claim: false,
    };
    let truth = |x: f64, y: f64| len * (curve.phi(y)[0] - curve.phi(x)[0]);
    // The table does miss it.
    assert!((path.length() - truth(0.0, 1.0)).abs() > 1e-6);
    for (x, y) in [
        (0.4439, 0.4442),
        (0.44398, 0.44400),
        (0.44, 0.45),
        (0.1, 0.1003),
        (0.44399, 0.44399),
    ] {
        let got = path.arc_between(x, y).unwrap();
        assert!(
            (got - truth(x, y)).abs() < 1e-13,
            "[{x}, {y}]: {got} against {}",
            truth(x, y)
        );
    }
}

/// `Path::arc_between` over a long span of a rippled curve (hundreds of dips of
/// |C'|), against composite Simpson with 2^20 panels and against the table: found by
/// review, its budget was spent depth-first on the first of its 16 pieces and
/// [0, 3] came out 2.3% short, which the checks would have reported as the table's
/// error.
#[test]
fn arc_between_is_right_over_a_long_rippled_span() {
    let c = scara3d::path::Parametric::new(
        "0.25 + 0.05*t + 0.0002*sin(500*t)",
        "0.15 + 0.1*t",
        "0.05 + 0.05*t",
        0.0,
        3.0,
    )
    .unwrap();
    let path = Path::new(Box::new(c), 1e-10).unwrap();
    let speed = |u: f64| path.curve().tangent(u).norm();
    for (a, b) in [(0.0, 3.0), (0.3, 2.9), (1.0, 1.5)] {
        let n = 1 << 20;
        let h = (b - a) / f64::from(n);
        let mut sum = speed(a) + speed(b);
        for j in 1..n {
            sum += speed(a + h * f64::from(j)) * if j % 2 == 1 { 4.0 } else { 2.0 };
        }
        let simpson = sum * h / 3.0;
        let got = path.arc_between(a, b).unwrap();
        assert!(
            (got - simpson).abs() <= 1e-10 * simpson,
            "[{a}, {b}]: {got} against Simpson's {simpson}"
        );
        let table = path.s_at(b) - path.s_at(a);
        assert!(
            (got - table).abs() <= 1e-9 * simpson,
            "{got} against the table's {table}"
        );
    }
    // Reversed, NaN or outside the domain: not known.
    for (a, b) in [
        (2.0, 1.0),
        (f64::NAN, 1.0),
        (0.5, f64::NAN),
        (-1.0, 2.0),
        (0.0, 3.5),
    ] {
        assert_eq!(path.arc_between(a, b), None, "[{a}, {b}]");
    }
}

/// The place where planning `text` is refused for a stationary parameter (panics on
/// any other outcome).
fn stationary_place(text: &str) -> scara3d::plan::Place {
    match scara3d::io::Job::from_toml(text).unwrap().into_trajectory() {
        Err(scara3d::io::JobError::Plan(plan::PlanError::StationaryParameter { place })) => place,
        Err(e) => panic!("{e}\n{text}"),
        Ok(_) => panic!("planned through a stationary parameter:\n{text}"),
    }
}

/// Found by the seventh session's hunt: where the path's parameter stops inside its
/// domain (|C'| = 0), the tool either turns back — a cubic Bézier's cusp, or a
/// spherical path that touches its pole with a stationary polar angle — with its
/// velocity flipping between two samples, an infinite acceleration no sample shows
/// ("violations none" at any rate), or u̇ = ṡ/|C'| blows up (a line run as t³: one
/// sample had a jerk of 2e8 m/s³). Each is refused before sampling, at the place of
/// the zero (closed forms: B'(1/2) = 0; θ' = 0 at t = 0.5013; (t³)' = 0 at 0), while
/// a zero at an end of the domain (repeated end control points) still plans.
#[test]
fn a_stationary_parameter_inside_the_path_is_refused_at_its_place() {
    let arm = "[arm]\nl1 = 0.30\nl2 = 0.25\n";
    let profile = "[profile]\ntype = \"s-curve\"\nv_max = 0.1\na_max = 1.0\nj_max = 10.0\n";
    let cases = [
        (
            "type = \"bezier\"\npoints = [[0.15, 0.25, 0.10], [0.25, 0.35, 0.10], [0.15, 0.35, 0.10], [0.25, 0.25, 0.10]]\n",
            0.5,
        ),
        (
            "type = \"spherical\"\ncenter = [0.0, 0.3, 0.0]\nrho = \"0.2\"\nphi = \"1.0 + 0.5*t\"\ntheta = \"1.5707963267948966 - 2*(t-0.5013)^2\"\nt = [0.0, 1.0]\n",
            0.5013,
        ),
        (
            "type = \"parametric\"\nx = \"0.2 + 0.05*t^3\"\ny = \"0.3\"\nz = \"0.1\"\nt = [-1.0, 0.9]\n",
            0.0,
        ),
    ];
    for (path, at) in cases {
        let place = stationary_place(&format!("{arm}[path]\n{path}{profile}"));
        assert!((place.u - at).abs() < 1e-6, "u = {} against {at}", place.u);
    }
    // Repeated control points at the start: C'(0) = 0, at rest there; it plans.
    let text = format!(
        "{arm}[path]\ntype = \"bezier\"\npoints = [[0.15, 0.25, 0.10], [0.15, 0.25, 0.10], [0.25, 0.35, 0.10], [0.25, 0.30, 0.10]]\n{profile}"
    );
    let traj = planned(&text);
    assert!(violations(&traj, 1000.0, 2).is_empty());
}

/// The cusp above with its last control point moved by 0.1 µm: no zero of |C'| any
/// more but a loop about 1e-8 m across that the tool runs at 0.1 m/s between two
/// samples ("violations none" and a peak tool acceleration of 3.9 m/s² before). The
/// sharp minimum of |C'| is now a critical instant: its sides (1e-9 of the duration
/// from it) show the velocity turning (a jump at that scale). Since the eighth
/// session the search for the joint rates' peaks between samples lands on the tip
/// itself (the sides are 2e-10 m from it), so the summary's tool acceleration is the
/// bend's v²κ at the minimum (κ = |C' × C''| / |C'|³ from the curve, about 1e12
/// m/s²) where before it was about 1e5 m/s².
#[test]
fn a_near_cusp_is_checked_where_it_bends() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"bezier\"\npoints = [[0.15, 0.25, 0.10], [0.25, 0.35, 0.10], [0.15, 0.35, 0.10], [0.2500001, 0.25, 0.10]]\n[profile]\ntype = \"s-curve\"\nv_max = 0.1\na_max = 1.0\nj_max = 10.0\n";
    let traj = planned(text);
    let r = report(&traj, 1000.0, 2);
    assert!(
        r.violations
            .iter()
            .any(|v| v.kind == ViolationKind::VelocityJump),
        "{:?}",
        r.violations
    );
    // The bend at the minimum of |C'| (u = 1/2 to first order): κ from the curve.
    let c = traj.path().curve().eval(0.5);
    let kappa = c.d1.cross(&c.d2).norm() / c.d1.norm().powi(3);
    let bend = 0.1f64.powi(2) * kappa;
    assert!(
        (r.peak_acceleration - bend).abs() < 1e-6 * bend,
        "{} against {bend}",
        r.peak_acceleration
    );
}

/// Found by review: the scan of |C'| covered a composite's whole domain with one
/// grid, so a Bézier cusp after a 40-turn helix (its whole parameter span between
/// two nodes) was planned through, and a monotone cubic line after a tiny fast
/// segment was refused (its |C'| compared with the other segment's). Each piece
/// between breakpoints is now scanned on its own.
#[test]
fn each_segment_of_a_composite_is_scanned_on_its_own() {
    let arm = "[arm]\nl1 = 0.30\nl2 = 0.25\n";
    let profile = "[profile]\ntype = \"s-curve\"\nv_max = 0.1\na_max = 0.5\nj_max = 5.0\n";
    let helix_then_cusp = format!(
        "{arm}[path]\ntype = \"composite\"\n[[path.segments]]\ntype = \"helix\"\ncenter = [0.1, 0.3, 0.0]\nradius = 0.05\npitch = 0.002\nturns = 40\nstart_angle = 0\n[[path.segments]]\ntype = \"bezier\"\npoints = [[0.15, 0.3, 0.08], [0.35, 0.4, 0.08], [0.15, 0.4, 0.08], [0.35, 0.3, 0.08]]\n{profile}"
    );
    let place = stationary_place(&helix_then_cusp);
    // The Bézier's middle: B'(1/2) = 0, the point (0.25, 0.375, 0.08).
    let want = [0.25, 0.375, 0.08];
    for (got, want) in place.p.iter().zip(want) {
        assert!((got - want).abs() < 1e-9, "{place}");
    }
    let fast_then_cubic = format!(
        "{arm}[path]\ntype = \"composite\"\n[[path.segments]]\ntype = \"parametric\"\nx = \"0.1 + 100000000*t\"\ny = \"0.3\"\nz = \"0.1\"\nt = [0, 1e-9]\n[[path.segments]]\ntype = \"parametric\"\nx = \"0.2 + 0.1*(t^3 + 0.01*t)\"\ny = \"0.3\"\nz = \"0.1\"\nt = [0, 1]\n{profile}"
    );
    let traj = planned(&fast_then_cubic);
    assert!(violations(&traj, 1000.0, 2).is_empty());
}

/// Found by review: a line run back and forth, x = 0.2 + 0.05 sin t over 128 or 256
/// periods, has its cusps (|C'| = 0 at t = π/2 + kπ) exactly between the scan's
/// nodes, where |C'| is largest; it was planned at 1–7 Hz. The scan now also looks
/// between two nodes whose directions point apart, and the first cusp is refused at
/// its place.
#[test]
fn cusps_aliased_with_the_scan_are_refused() {
    for periods in [128.0, 256.0] {
        let end = periods * 2.0 * std::f64::consts::PI;
        let text = format!(
            "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"0.2 + 0.05*sin(t)\"\ny = \"0.3\"\nz = \"0.1\"\nt = [0.0, {end}]\n[profile]\ntype = \"s-curve\"\nv_max = 0.1\na_max = 0.5\nj_max = 5.0\n"
        );
        let place = stationary_place(&text);
        let k = ((place.u - std::f64::consts::FRAC_PI_2) / std::f64::consts::PI).round();
        let cusp = std::f64::consts::FRAC_PI_2 + k * std::f64::consts::PI;
        assert!(
            (place.u - cusp).abs() < 1e-6,
            "{periods} periods: u = {}",
            place.u
        );
    }
}

/// Found by the seventh session's hunt: a smooth path (radius 0.25 m) that turns
/// the heading θ3 a full 2π within 1e-3 of its parameter lay between two nodes of
/// the heading reference, whose ends coincide, so no step of the angles showed it:
/// the samples then jumped by 2π ("theta3 jumps by 6.28 rad", refused). The
/// reference is now refined until the polyline through its nodes is within 1% of
/// the path's length; the motion plans with θ3 turning once, continuously.
#[test]
fn a_full_turn_between_reference_nodes_plans() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = \"0.25*sin(pi*(1+tanh((t-0.501)/0.0002)))\"\ny = \"0.25*cos(pi*(1+tanh((t-0.501)/0.0002)))\"\nz = \"0.1 + 0.1*t\"\nt = [0.0, 1.0]\n[profile]\ntype = \"polynomial-345\"\nduration = 10.0\n";
    let traj = planned(text);
    let opts = RunOptions {
        rate: 1000.0,
        threads: 2,
        ..RunOptions::default()
    };
    let r = plan::run(&traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
        .unwrap()
        .report;
    assert!(r.violations.is_empty(), "{:?}", r.violations);
    // θ3 = atan2(x, y) runs from π to 3π (one turn), unwrapped.
    let [lo, hi] = r.theta_range[2];
    assert!(
        (hi - lo - 2.0 * std::f64::consts::PI).abs() < 1e-6,
        "[{lo}, {hi}]"
    );
}

/// Found by review (helper 33): a composite of a 0.2 m line and a half circle of
/// radius 1 cm whose joint falls on a sample (t = 4.1 s at 1 kHz) was refused with
/// "the tool moves at 0.0025 m/s where the profile's path speed is 0.05 m/s": the
/// arc length at the joint was located in the line's table interval (u̇ = ṡ / the
/// line's |C'|) and the curve evaluated on the arc, which begins there. A node
/// now belongs to the interval it begins, as the segment does; the tool's speed is
/// the profile's at every sample, and the joint still has its two sides checked.
#[test]
fn a_joint_on_a_sample_moves_at_the_profiles_speed() {
    let text = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [-0.1, 0.35, 0.05]\nto = [0.1, 0.35, 0.05]\n[[path.segments]]\ntype = \"arc\"\ncenter = [0.1, 0.35, 0.06]\nnormal = [0.0, -1.0, 0.0]\nstart = [0.1, 0.35, 0.05]\nangle_deg = 180\n[[path.segments]]\ntype = \"line\"\nfrom = [0.1, 0.35, 0.07]\nto = [-0.1, 0.35, 0.07]\n[profile]\ntype = \"s-curve\"\nv_max = 0.05\na_max = 0.5\nj_max = 5.0\n";
    let traj = planned(text);
    // The joint's time is a sample's.
    let joint = traj.breakpoint_times()[0];
    assert!(
        (joint * 1000.0 - (joint * 1000.0).round()).abs() < 1e-6,
        "{joint}"
    );
    for threads in [1, 2] {
        let r = report(&traj, 1000.0, threads);
        assert!(r.violations.is_empty(), "{:?}", r.violations);
        assert!(r.max_speed_error < 1e-12, "{}", r.max_speed_error);
    }
    let mut sampler = traj.sampler();
    let s = sampler.at(joint).unwrap();
    assert!(
        (s.cart.v.norm() - s.sd).abs() < 1e-12,
        "{} against {}",
        s.cart.v.norm(),
        s.sd
    );
}
