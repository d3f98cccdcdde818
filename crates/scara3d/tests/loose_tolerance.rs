//! The arc-length table at the loosest accepted tolerances keeps s(u) accurate,
//! monotone and invertible, and looser ones are refused (found by review: at 1e-2 a
//! rippled formula's s(u) was off by 1.4e-3 m inside an interval and not monotone,
//! the inversion ran 100 Newton steps and returned u 4e-4 m off, and the checks saw
//! u go backwards while s advanced; at 1e-3 and 1e-4 chords and arc lengths still
//! disagreed).

use scara3d::path::{Parametric, Path, PathError, TOL_RANGE};

/// The arc length from 0 to each of `n` equal steps of [0, t1], by composite
/// Simpson on |C'| with `m` panels per step: a second algorithm, independent of
/// the table's Gauss–Kronrod rules.
fn simpson_table(path: &Path, t1: f64, n: usize, m: usize) -> Vec<f64> {
    let c = path.curve();
    let speed = |u: f64| c.tangent(u).norm();
    let mut out = vec![0.0];
    let mut acc = 0.0;
    for i in 0..n {
        let (a, b) = (t1 * i as f64 / n as f64, t1 * (i + 1) as f64 / n as f64);
        let h = (b - a) / m as f64;
        let mut sum = speed(a) + speed(b);
        for j in 1..m {
            sum += speed(a + h * j as f64) * if j % 2 == 1 { 4.0 } else { 2.0 };
        }
        acc += sum * h / 3.0;
        out.push(acc);
    }
    out
}

#[test]
fn a_loose_tolerance_keeps_s_of_u_accurate_monotone_and_invertible() {
    // x' = 0.05 + 0.1 cos(500 t) changes sign: |C'| dips sharply 160 times.
    let (x, y, z, t1) = (
        "0.25 + 0.05*t + 0.0002*sin(500*t)",
        "0.15 + 0.1*t",
        "0.05 + 0.05*t",
        1.0,
    );
    let n = 4000;
    let mut reference = None;
    for tol in [1e-10, 1e-8, TOL_RANGE.1] {
        let c = Parametric::new(x, y, z, 0.0, t1).unwrap();
        let p = Path::new(Box::new(c), tol).unwrap();
        let r = reference.get_or_insert_with(|| simpson_table(&p, t1, n, 64));
        let l = p.length();
        // The length to the requested tolerance, against the second algorithm.
        assert!(
            (l - r[n]).abs() <= tol * l,
            "tol {tol:e}: L {l} vs {}",
            r[n]
        );
        // s(u) non-decreasing on a fine grid.
        let mut prev = 0.0;
        for i in 0..=100_000 {
            let s = p.s_at(t1 * f64::from(i) / 100_000.0);
            assert!(
                s >= prev,
                "tol {tol:e}: s(u) decreases at step {i}: {s} < {prev}"
            );
            prev = s;
        }
        // The inversion meets its tolerance, cold and sequential, and u(s) is
        // non-decreasing along the sequence.
        let mut cur = p.cursor();
        let mut prev_u = 0.0;
        for i in 0..=20_000 {
            let s = l * f64::from(i) / 20_000.0;
            let cold = p.u_at(s);
            assert!(
                (p.s_at(cold) - s).abs() <= 2e-12 * l,
                "tol {tol:e}: cold u({s}) misses by {:e} m",
                (p.s_at(cold) - s).abs()
            );
            let seq = p.locate(s, &mut cur).u;
            assert!(seq >= prev_u, "tol {tol:e}: u went back at s = {s}");
            prev_u = seq;
        }
        // s(u) against the reference on a grid (inside the table's intervals).
        let mut worst = 0.0f64;
        for (i, want) in r.iter().enumerate() {
            let u = t1 * i as f64 / n as f64;
            worst = worst.max((p.s_at(u) - want).abs());
        }
        // The documented bound (tolerance · L).
        assert!(worst <= tol * l, "tol {tol:e}: s(u) off by {worst:e} m");
    }
}

#[test]
fn tolerances_looser_than_the_range_are_refused_by_name() {
    // With the digits that tell it from the bound; the reason only when too loose.
    let too_tight = Path::new(
        Box::new(Parametric::new("t", "0.1", "0.1", 0.0, 1.0).unwrap()),
        1e-16,
    )
    .unwrap_err()
    .to_string();
    assert!(
        too_tight.contains("tolerance = 1e-16") && !too_tight.contains("looser"),
        "{too_tight}"
    );
    for tol in [1.000_000_1e-6, 1.01e-6, 1e-4, 1e-2, 0.1] {
        let c = Parametric::new("0.25 + 0.05*t", "0.15 + 0.1*t", "0.05", 0.0, 1.0).unwrap();
        let e = Path::new(Box::new(c), tol).unwrap_err();
        assert!(matches!(e, PathError::BadTolerance { .. }), "{e}");
        assert!(e.to_string().contains("[1e-14, 1e-6]"), "{e}");
        assert!(
            e.to_string().contains(&format!("tolerance = {tol:e}")),
            "{e}"
        );
        assert!(e.to_string().contains("looser table"), "{e}");
    }
    let job =
        "[path]\ntype = \"line\"\nfrom = [0.2, 0.1, 0.1]\nto = [0.2, 0.3, 0.1]\ntolerance = 1e-3\n";
    #[derive(serde::Deserialize)]
    struct Job {
        path: scara3d::path::PathSpec,
    }
    let e = toml::from_str::<Job>(job)
        .unwrap()
        .path
        .build()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("path.tolerance = 1e-3") && e.contains("[1e-14, 1e-6]"),
        "{e}"
    );
}
