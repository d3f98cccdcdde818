//! Integration tests of the path layer: every example path through the arc-length
//! inversion, checked against independent invariants.

#![allow(
    clippy::print_stderr,
    reason = "prints the measured evaluation counts (run with --nocapture)"
)]

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::prelude::*;
use scara3d::Vec3;
use scara3d::path::{Bezier, Curve, CurvePoint, Line, Path, PathSpec};

#[derive(serde::Deserialize)]
struct Job {
    path: PathSpec,
}

fn example_paths() -> Vec<(String, PathSpec)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut out = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().and_then(|e| e.to_str()) == Some("toml") {
            let job: Job = toml::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
            out.push((
                p.file_name().unwrap().to_string_lossy().into_owned(),
                job.path,
            ));
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// Counts evaluations of C' (the cost unit of arc length and its inverse).
#[derive(Debug)]
struct Counting {
    inner: Box<dyn Curve>,
    n: Arc<AtomicUsize>,
}

impl Curve for Counting {
    fn domain(&self) -> (f64, f64) {
        self.inner.domain()
    }
    fn eval(&self, u: f64) -> CurvePoint {
        self.n.fetch_add(1, Ordering::Relaxed);
        self.inner.eval(u)
    }
    fn tangent(&self, u: f64) -> Vec3 {
        self.n.fetch_add(1, Ordering::Relaxed);
        self.inner.tangent(u)
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.inner.breakpoints()
    }
    fn kind(&self) -> &'static str {
        self.inner.kind()
    }
}

/// The shortcuts `position` and `tangent` that curve types override for speed
/// return `eval`'s point and first derivative, bit for bit, on every example path
/// (at 2001 parameters through the domain, knots and both ends included).
#[test]
fn position_and_tangent_shortcuts_equal_eval_on_every_example() {
    for (name, spec) in example_paths() {
        let curve = spec.build_curve().unwrap();
        let (u0, u1) = curve.domain();
        let mut us: Vec<f64> = (0..=2000)
            .map(|i| u0 + (u1 - u0) * f64::from(i) / 2000.0)
            .collect();
        us.extend(curve.breakpoints());
        for u in us {
            let full = curve.eval(u);
            let (p, d1) = (curve.position(u), curve.tangent(u));
            for k in 0..3 {
                assert_eq!(p[k].to_bits(), full.p[k].to_bits(), "{name}: u = {u}");
                assert_eq!(d1[k].to_bits(), full.d1[k].to_bits(), "{name}: u = {u}");
            }
        }
    }
}

/// Where the curve's speed is constant (lines, arcs, helices, and the lines and
/// arcs of a composite path) the inversion is in closed form, u = u_k + (s − s_k)/g;
/// the same curve behind a wrapper that claims no constant speed goes through the
/// table's Hermite/Newton inversion (a second algorithm). Both agree, and the closed
/// form's speed derivatives are exactly zero.
#[test]
fn constant_speed_paths_invert_in_closed_form_as_the_table_does() {
    let mut uniform_share = Vec::new();
    for (name, spec) in example_paths() {
        let share = closed_form_against_table(&name, &spec);
        uniform_share.push((name, share));
    }
    // Every sample of the line, arc and helix examples, and the composite's (a line,
    // an arc, a line), is in closed form; none of the spline's.
    for (name, share) in &uniform_share {
        let all = ["line", "arc", "helix", "composite"]
            .iter()
            .any(|k| name.contains(k))
            && !name.contains("spline");
        let none = ["spline", "bezier", "parametric", "spherical"]
            .iter()
            .any(|k| name.contains(k));
        if all {
            assert_eq!(*share, 1.0, "{name}");
        } else if none {
            assert_eq!(*share, 0.0, "{name}");
        }
    }
    assert!(
        uniform_share.iter().filter(|(_, x)| *x == 1.0).count() >= 4,
        "{uniform_share:?}"
    );
    // A composite that alternates: a line, a Bézier (not of constant speed), an arc:
    // the inversion hands over between the closed form and the table's steps.
    let mixed: Job = toml::from_str(
        r#"
        [path]
        type = "composite"
        [[path.segments]]
        type = "line"
        from = [0.20, 0.20, 0.10]
        to = [0.20, 0.30, 0.10]
        [[path.segments]]
        type = "bezier"
        points = [[0.20, 0.30, 0.10], [0.20, 0.35, 0.10], [0.15, 0.40, 0.12], [0.10, 0.40, 0.12]]
        [[path.segments]]
        type = "arc"
        center = [0.10, 0.35, 0.12]
        normal = [0.0, 0.0, 1.0]
        start = [0.10, 0.40, 0.12]
        angle_deg = 60
        "#,
    )
    .unwrap();
    let share = closed_form_against_table("mixed composite", &mixed.path);
    assert!(share > 0.3 && share < 0.9, "{share}");
}

/// Locates 4001 evenly spaced arc lengths on `spec`'s path twice, in closed form
/// where it applies and by the table alone, and checks that they agree; returns the
/// share of them in closed form.
fn closed_form_against_table(name: &str, spec: &PathSpec) -> f64 {
    let fast = Path::new(spec.build_curve().unwrap(), 1e-10).unwrap();
    let general = Path::new(
        Box::new(Counting {
            inner: spec.build_curve().unwrap(),
            n: Arc::new(AtomicUsize::new(0)),
        }),
        1e-10,
    )
    .unwrap();
    assert_eq!(general.constant_speed(), None, "{name}");
    assert_eq!(
        general.constant_speed_at(0.5 * general.length()),
        None,
        "{name}"
    );
    let l = fast.length();
    assert!((l - general.length()).abs() <= 1e-15 * l, "{name}");
    if let Some(g) = fast.constant_speed() {
        let (u0, u1) = fast.domain();
        assert!(
            (l - g * (u1 - u0)).abs() <= 1e-12 * l,
            "{name}: L = {l}, g = {g}"
        );
    }
    let (mut cf, mut cg) = (fast.cursor(), general.cursor());
    let mut uniform = 0;
    let n = 4000;
    for i in 0..=n {
        let s = l * f64::from(i) / f64::from(n);
        let a = fast.locate(s, &mut cf);
        let b = general.locate(s, &mut cg);
        let scale = b.speed[0];
        assert!(
            (a.u - b.u).abs() * scale <= 2e-12 * l,
            "{name}: s = {s}: {} vs {}",
            a.u,
            b.u
        );
        assert!(
            (a.speed[0] - b.speed[0]).abs() <= 1e-12 * scale,
            "{name}: s = {s}"
        );
        assert_eq!(a.point, fast.eval(a.u), "{name}: s = {s}");
        assert!((fast.s_at(a.u) - s).abs() <= 2e-12 * l, "{name}: s = {s}");
        if let Some(g) = fast.constant_speed_at(s) {
            uniform += 1;
            assert_eq!(a.speed, [g, 0.0, 0.0], "{name}: s = {s}");
            let tiny = 1e-9 * g;
            assert!(
                b.speed[1].abs() <= tiny && b.speed[2].abs() <= tiny,
                "{name}"
            );
        }
    }
    f64::from(uniform) / f64::from(n + 1)
}

#[test]
fn sequential_locate_equals_cold_and_is_o1_on_every_example() {
    for (name, spec) in example_paths() {
        let n_evals = Arc::new(AtomicUsize::new(0));
        let counting = Counting {
            inner: spec.build_curve().unwrap(),
            n: Arc::clone(&n_evals),
        };
        let path = Path::new(Box::new(counting), 1e-10).unwrap();
        let counter = || n_evals.load(Ordering::Relaxed);
        let l = path.length();
        let n = 4000;
        let mut cursor = path.cursor();
        let mut evals = 0usize;
        let mut us = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let s = l * i as f64 / n as f64;
            let before = counter();
            let r = path.locate(s, &mut cursor);
            evals += counter() - before;
            assert!((path.s_at(r.u) - s).abs() <= 2e-12 * l, "{name}: s = {s}");
            us.push(r.u);
        }
        let per_sample = evals as f64 / (n + 1) as f64;
        eprintln!(
            "{name}: {} table intervals, {per_sample:.1} evaluations of C' per sequential sample",
            path.table_len()
        );
        assert!(
            per_sample < 40.0,
            "{name}: {per_sample} evaluations per sample"
        );
        let mut cold_evals = 0usize;
        let mut colds = 0usize;
        for (i, &u) in us.iter().enumerate().step_by(37) {
            let s = l * i as f64 / n as f64;
            let before = counter();
            let cold = path.u_at(s);
            cold_evals += counter() - before;
            colds += 1;
            let speed = path.eval(u).d1.norm();
            assert!(
                (cold - u).abs() * speed <= 4e-12 * l,
                "{name}: s = {s}: {u} vs {cold}"
            );
        }
        let per_cold = cold_evals as f64 / colds as f64;
        eprintln!("{name}: {per_cold:.1} evaluations per cold locate");
        assert!(
            per_cold < 100.0,
            "{name}: {per_cold} evaluations per cold locate"
        );
        // u increases with s.
        assert!(us.windows(2).all(|w| w[1] >= w[0]), "{name}");
    }
}

#[test]
fn speed_times_du_ds_is_one_on_every_example() {
    for (name, spec) in example_paths() {
        let path = spec.build().unwrap();
        let l = path.length();
        let h = 1e-6 * l;
        for k in 1..50 {
            let s = l * f64::from(k) / 50.0;
            let u = path.u_at(s);
            if path
                .curve()
                .breakpoints()
                .iter()
                .any(|&b| (path.s_at(b) - s).abs() < 2.0 * h)
            {
                continue;
            }
            let duds = (path.u_at(s + h) - path.u_at(s - h)) / (2.0 * h);
            let v = path.eval(u).d1.norm() * duds;
            assert!((v - 1.0).abs() < 1e-5, "{name}: s = {s}: |C'| du/ds = {v}");
        }
    }
}

#[test]
fn line_length_at_every_tolerance() {
    let a = Vec3::new(0.1, -0.2, 0.3);
    let b = Vec3::new(-0.4, 0.25, 0.05);
    for e in 6..=12 {
        let tol = 10f64.powi(-e);
        let p = Path::new(Box::new(Line::new(a, b).unwrap()), tol).unwrap();
        assert!((p.length() - (b - a).norm()).abs() <= tol * (b - a).norm() + 1e-16);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    /// u(s(u)) = u on random Bézier curves of degree 1..6, possibly extrapolated.
    #[test]
    fn bezier_round_trip(
        pts in prop::collection::vec((-0.3f64..0.3, -0.3f64..0.3, -0.3f64..0.3), 2..8),
        u_end in 1.0f64..1.3,
        fracs in prop::collection::vec(0.0f64..1.0, 10),
    ) {
        let pts: Vec<Vec3> = pts.into_iter().map(|(x, y, z)| Vec3::new(x, y, z)).collect();
        let Ok(path) = Path::new(Box::new(Bezier::new(pts, u_end).unwrap()), 1e-10) else {
            return Ok(()); // a degenerate (zero-length) draw
        };
        prop_assume!(path.length() > 1e-6);
        for f in fracs {
            let u = f * u_end;
            let s = path.s_at(u);
            let back = path.u_at(s);
            // Where the speed vanishes u(s) is flat; compare in s, and in u where it is not.
            prop_assert!((path.s_at(back) - s).abs() <= 2e-12 * path.length());
            let speed = path.eval(u).d1.norm();
            if speed > 1e-3 {
                prop_assert!((back - u).abs() < 1e-9, "u = {u}, back = {back}");
            }
        }
    }
}

fn spec(text: &str) -> PathSpec {
    toml::from_str::<Job>(text).unwrap().path
}

#[test]
fn formula_paths_closed_form_lengths_at_every_tolerance() {
    // Parabola (t, a t², 0) on [0, X]: X sqrt(1+4a²X²)/2 + asinh(2aX)/(4a).
    let (a, x) = (1.5f64, 1.2f64);
    let parabola = 0.5 * x * (1.0 + 4.0 * a * a * x * x).sqrt() + (2.0 * a * x).asinh() / (4.0 * a);
    // Circle of latitude: ρ = 0.2, θ = 0.5, φ = t on [0, 5]: 0.2 cos(0.5) · 5.
    let latitude = 0.2 * 0.5f64.cos() * 5.0;
    // Loxodrome-free check: a spherical "line" ρ = t, φ = 1, θ = -0.3 on [0.1, 0.4]: 0.3.
    for e in 6..=12 {
        let tol = 10f64.powi(-e);
        let cases = [
            (
                format!(
                    "[path]\ntype = \"parametric\"\nx = \"t\"\ny = \"{a}*t^2\"\nz = \"0\"\nt = [0, {x}]\ntolerance = {tol:e}\n"
                ),
                parabola,
            ),
            (
                format!(
                    "[path]\ntype = \"spherical\"\ncenter = [0.1, 0, 0]\nrho = \"0.2\"\nphi = \"t\"\ntheta = \"0.5\"\nt = [0, 5]\ntolerance = {tol:e}\n"
                ),
                latitude,
            ),
            (
                format!(
                    "[path]\ntype = \"spherical\"\ncenter = [0, 0, 0]\nrho = \"t\"\nphi = \"1\"\ntheta = \"-0.3\"\nt = [0.1, 0.4]\ntolerance = {tol:e}\n"
                ),
                0.3,
            ),
        ];
        for (text, exact) in cases {
            let p = spec(&text).build().unwrap();
            let err = (p.length() - exact).abs();
            assert!(
                err <= tol * exact + 1e-15,
                "tol {tol:e}: {text}: error {err:e}"
            );
        }
    }
}

#[test]
fn s_is_continuous_and_increasing_across_breakpoints() {
    for (name, spec) in example_paths() {
        let p = spec.build().unwrap();
        for b in p.curve().breakpoints() {
            let (l, m, r) = (p.s_at(b - 1e-9), p.s_at(b), p.s_at(b + 1e-9));
            assert!(l <= m && m <= r, "{name} at {b}");
            // One-sided speeds (a composite's parameter speed may jump at a joint).
            let (vl, vr) = (p.eval(b - 1e-9).d1.norm(), p.eval(b + 1e-9).d1.norm());
            assert!(
                r - l <= 1e-9 * (vl + vr) * 1.01 + 1e-15,
                "{name} at {b}: jump {}",
                r - l
            );
        }
    }
}

/// Waypoints too close or too far apart for a spline are refused saying so (found
/// by review: 1e-12 m apart read "the same point", and 1e300 m apart failed with the
/// internal "domain = [0, inf]").
#[test]
fn spline_waypoints_too_close_or_too_far_apart_say_so() {
    let job = |points: &str| format!("[path]\ntype = \"spline\"\npoints = {points}\n");
    let e = spec(&job(
        "[[0.2, 0.1, 0.0], [0.2, 0.1, 1e-13], [0.3, 0.1, 0.0]]",
    ))
    .build()
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("to 1e-12 m") && e.contains("points[0] and"),
        "{e}"
    );
    // Distances that overflow (from about 1e154 m): 1e160 m was said to make an
    // "infinitely long" polyline (found by review).
    for far in ["1e300", "1e160"] {
        let e = spec(&job(&format!(
            "[[0.0, 0.0, 0.0], [{far}, 0.0, 0.0], [{far}, {far}, 0.0]]"
        )))
        .build()
        .unwrap_err()
        .to_string();
        assert!(e.contains("too far apart") && !e.contains("inf]"), "{e}");
    }
}
