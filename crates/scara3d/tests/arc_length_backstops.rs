//! The sample checks that catch an arc length that is wrong where the table or a
//! curve's claim cannot see it: found by the sixth session's adversarial tests, a
//! curve that claimed a constant speed it has only outside a narrow dip was planned
//! as "violations none" with the tool 90% slow in the dip.
//!
//! The curve: a straight line A → B run with the parameter speed
//! φ'(u) = 1 − D sech²((u − c)/w), a dip of depth D and width w; its arc length is
//! |B − A| φ(u) with φ(u) = u − D w tanh((u − c)/w) (a closed form).

use scara3d::Vec3;
use scara3d::kinematics::{Arm, Branch, SingularityGuard};
use scara3d::path::{Curve, CurvePoint, Path};
use scara3d::plan::{self, RunOptions, Trajectory, Violation, ViolationKind};
use scara3d::profile::{ProfileKind, ProfileSpec};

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
    let path = Path::new(Box::new(curve), 1e-10).unwrap();
    let profile = ProfileSpec {
        kind: ProfileKind::Trapezoidal,
        v_max: Some(0.1),
        a_max: Some(1.0),
        ..ProfileSpec::default()
    }
    .build(path.length())
    .unwrap();
    Trajectory::new(
        Arm::default(),
        Branch::default(),
        path,
        profile,
        SingularityGuard::default(),
    )
    .unwrap()
}

fn violations(traj: &Trajectory, rate: f64, threads: usize) -> Vec<Violation> {
    let opts = RunOptions {
        rate,
        threads,
        ..RunOptions::default()
    };
    plan::run(traj, &opts, None, &mut |_, _| Ok(()), &mut |_, _| {})
        .unwrap()
        .report
        .violations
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
/// at the dip, by the chord against the arc (longer: `ChordExceedsArc`; shorter:
/// `ChordShortOfArc`, which a straight line cannot explain). Before the two-sided
/// check, 2 of 12 such jobs passed with "violations none".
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
                            ViolationKind::ChordShortOfArc | ViolationKind::ChordExceedsArc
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
/// `ChordShortOfArc`, however coarsely a sample interval spans their bends (near-cusps
/// of random splines included: 1800 such CLI runs were clean before this test).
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
        // A random path may leave the arm's reach: not what this test is about.
        let Ok((traj, _)) = scara3d::io::Job::from_toml(&text)
            .unwrap_or_else(|e| panic!("{e}\n{text}"))
            .into_trajectory()
        else {
            continue;
        };
        for rate in [1.0, 3.0, 10.0, 30.0, 100.0, 1000.0] {
            let v = violations(&traj, rate, 1);
            assert!(
                v.iter().all(|v| !matches!(
                    v.kind,
                    ViolationKind::SpeedError | ViolationKind::ChordShortOfArc
                )),
                "{text}\nat {rate} Hz: {v:?}"
            );
            runs += 1;
        }
    }
    assert!(runs >= 24 * 6, "only {} of 36 paths in reach", runs / 6);
}
