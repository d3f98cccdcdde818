//! Motion profiles against independent references: boundary conditions, central
//! finite differences, Gauss–Legendre quadrature of ṡ, hand-worked durations, the
//! optimality structure of the S-curve, and a seeded sweep over 100,000 parameter
//! sets per law family.

use scara3d::profile::{
    CamLimits, Cycloidal, ModifiedTrapezoidal, Polynomial, PolynomialOrder, Profile, ProfileError,
    SCurve, Trapezoidal,
};

/// splitmix64: a small seeded PRNG (no dependency).
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Log-uniform in [lo, hi].
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.uniform()).exp()
    }
}

/// Limits a law must respect (∞ where none applies).
#[derive(Clone, Copy, Debug)]
struct Limits {
    v: f64,
    a: f64,
    d: f64,
    j: f64,
}

/// The float just below `t`.
fn prev(t: f64) -> f64 {
    if t > 0.0 {
        f64::from_bits(t.to_bits() - 1)
    } else {
        t
    }
}

/// Invariants checked on every law in the sweep and the named tests. `times` are the
/// sample times (any order); the switch points and their left neighbours are added.
fn check_invariants(p: &dyn Profile, lim: &Limits, times: &mut Vec<f64>, what: &str) {
    let l = p.length();
    let big_t = p.duration();
    assert!(big_t.is_finite() && big_t >= 0.0, "{what}: T = {big_t}");
    let pk = p.peaks();
    let rel = 1.0 + 1e-9;
    assert!(
        !pk.v.is_nan() && pk.v <= lim.v * rel,
        "{what}: peak v {} > {}",
        pk.v,
        lim.v
    );
    assert!(
        !pk.a.is_nan() && pk.a <= lim.a * rel,
        "{what}: peak a {} > {}",
        pk.a,
        lim.a
    );
    assert!(
        !pk.d.is_nan() && pk.d <= lim.d * rel,
        "{what}: peak d {} > {}",
        pk.d,
        lim.d
    );
    assert!(
        !pk.j.is_nan() && pk.j <= lim.j * rel,
        "{what}: peak j {} > {}",
        pk.j,
        lim.j
    );
    let sw = p.switch_times();
    assert_eq!(sw[0], 0.0, "{what}");
    assert_eq!(*sw.last().unwrap(), big_t, "{what}");
    assert!(
        sw.windows(2).all(|w| w[0] < w[1]),
        "{what}: switches {sw:?}"
    );
    for &t in sw {
        times.push(t);
        times.push(prev(t));
    }
    times.push(-1.0);
    times.push(big_t * 2.0 + 1.0);
    times.sort_by(f64::total_cmp);
    let start = p.eval(0.0);
    assert_eq!((start.s, start.v), (0.0, 0.0), "{what}");
    let end = p.eval(big_t);
    assert_eq!((end.s, end.v, end.a, end.j), (l, 0.0, 0.0, 0.0), "{what}");
    // s(T⁻) = L: the formula of the last phase just before T, not the held value.
    let before_end = p.eval(prev(big_t));
    assert!(
        (before_end.s - l).abs() <= 1e-9 * l,
        "{what}: s(T-) = {} vs {l}",
        before_end.s
    );
    let mut last_s = f64::NEG_INFINITY;
    for &t in times.iter() {
        let e = p.eval(t);
        assert!(
            e.s.is_finite() && e.v.is_finite() && e.a.is_finite() && e.j.is_finite(),
            "{what}: non-finite sample at t = {t}: {e:?}"
        );
        assert!(
            e.s >= last_s - 4.0 * f64::EPSILON * l,
            "{what}: s decreases at t = {t}"
        );
        assert!(
            e.s >= 0.0 && e.s <= l,
            "{what}: s = {} outside [0, L] at {t}",
            e.s
        );
        last_s = last_s.max(e.s);
        assert!(
            e.v >= 0.0 && e.v <= lim.v * rel,
            "{what}: v = {} at {t}",
            e.v
        );
        assert!(
            e.a <= lim.a * rel && -e.a <= lim.d * rel,
            "{what}: a = {} at {t}",
            e.a
        );
        assert!(e.j.abs() <= lim.j * rel, "{what}: j = {} at {t}", e.j);
        assert!(
            e.v <= pk.v * rel && e.a <= pk.a * rel && -e.a <= pk.d * rel,
            "{what}"
        );
        assert!(
            e.j.abs() <= pk.j * rel,
            "{what}: j {} above peaks().j {}",
            e.j,
            pk.j
        );
    }
}

/// Checks ṡ, s̈, s⃛ against central differences of s, ṡ, s̈ on samples at least 2h
/// away from every switch point (where the law is smooth).
fn check_derivatives(p: &dyn Profile, what: &str) {
    let big_t = p.duration();
    let pk = p.peaks();
    let h = 1e-5 * big_t;
    let sw = p.switch_times();
    let mut checked = 0;
    for i in 1..400 {
        let t = big_t * (i as f64 + 0.37) / 400.0;
        if sw.iter().any(|&s| (s - t).abs() < 2.0 * h) || t + h >= big_t {
            continue;
        }
        let (lo, mid, hi) = (p.eval(t - h), p.eval(t), p.eval(t + h));
        let fd_v = (hi.s - lo.s) / (2.0 * h);
        let fd_a = (hi.v - lo.v) / (2.0 * h);
        let fd_j = (hi.a - lo.a) / (2.0 * h);
        let scale_v = pk.v.max(f64::MIN_POSITIVE);
        let scale_a = pk.a.max(pk.d);
        assert!(
            (fd_v - mid.v).abs() < 1e-6 * scale_v,
            "{what} t={t}: v {} fd {fd_v}",
            mid.v
        );
        assert!(
            (fd_a - mid.a).abs() < 1e-6 * scale_a,
            "{what} t={t}: a {} fd {fd_a}",
            mid.a
        );
        let scale_j = if pk.j.is_finite() {
            pk.j
        } else {
            scale_a / big_t
        };
        assert!(
            (fd_j - mid.j).abs() < 1e-5 * scale_j,
            "{what} t={t}: j {} fd {fd_j}",
            mid.j
        );
        checked += 1;
    }
    assert!(
        checked > 300,
        "{what}: only {checked} samples away from switches"
    );
}

/// ∫ṡ dt and ∫s̈ dt over each phase by 8-point Gauss–Legendre on 16 subintervals,
/// against the change of s and ṡ over that phase (and ∫ṡ over [0, T] against L).
fn check_quadrature(p: &dyn Profile, what: &str) {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let sw = p.switch_times();
    let mut total = 0.0;
    for k in 0..sw.len().saturating_sub(1) {
        let (a, b) = (sw[k], sw[k + 1]);
        let n = 16;
        let (mut int_v, mut int_a) = (0.0, 0.0);
        for m in 0..n {
            let lo = a + (b - a) * m as f64 / n as f64;
            let hi = a + (b - a) * (m + 1) as f64 / n as f64;
            let (c, r) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            for (x, w) in X.iter().zip(W) {
                for t in [c - r * x, c + r * x] {
                    let e = p.eval(t);
                    int_v += w * r * e.v;
                    int_a += w * r * e.a;
                }
            }
        }
        let (ea, eb) = (p.eval(a), p.eval(prev(b)));
        let l = p.length();
        assert!(
            (int_v - (eb.s - ea.s)).abs() < 1e-10 * l,
            "{what} phase {k}: ∫v {int_v}"
        );
        let dv = eb.v - ea.v;
        assert!(
            (int_a - dv).abs() < 1e-9 * p.peaks().v,
            "{what} phase {k}: ∫a {int_a} vs {dv}"
        );
        total += int_v;
    }
    assert!(
        (total - p.length()).abs() < 1e-10 * p.length(),
        "{what}: ∫v = {total}"
    );
}

fn full_check(p: &dyn Profile, lim: &Limits, what: &str) {
    let big_t = p.duration();
    let mut times: Vec<f64> = (0..=2000).map(|i| big_t * i as f64 / 2000.0).collect();
    check_invariants(p, lim, &mut times, what);
    check_derivatives(p, what);
    check_quadrature(p, what);
    // Sampled maxima reach the reported peaks (within the grid resolution).
    let mut m = [0.0f64; 4];
    let grid = (0..=20_000).map(|i| big_t * i as f64 / 20_000.0);
    let switches = p.switch_times().iter().flat_map(|&t| [t, prev(t)]);
    for t in grid.chain(switches) {
        let e = p.eval(t);
        m = [
            m[0].max(e.v),
            m[1].max(e.a),
            m[2].max(-e.a),
            m[3].max(e.j.abs()),
        ];
    }
    let pk = p.peaks();
    assert!(
        m[0] >= pk.v * (1.0 - 1e-6),
        "{what}: max v {} < {}",
        m[0],
        pk.v
    );
    assert!(
        m[1] >= pk.a * (1.0 - 1e-6),
        "{what}: max a {} < {}",
        m[1],
        pk.a
    );
    assert!(
        m[2] >= pk.d * (1.0 - 1e-6),
        "{what}: max d {} < {}",
        m[2],
        pk.d
    );
    if pk.j.is_finite() {
        assert!(
            m[3] >= pk.j * (1.0 - 1e-3),
            "{what}: max j {} < {}",
            m[3],
            pk.j
        );
    }
}

/// Representative cases of every law with their limits.
fn named_cases() -> Vec<(String, Box<dyn Profile>, Limits)> {
    let mut out: Vec<(String, Box<dyn Profile>, Limits)> = Vec::new();
    for (l, v, a, d, j) in [
        (1.0, 0.5, 1.0, 1.0, 4.0),   // cruise
        (1.0, 10.0, 1.0, 2.0, 4.0),  // v not reached
        (0.01, 10.0, 5.0, 3.0, 2.0), // v and a not reached
        (3.0, 1.0, 1.0, 2.0, 4.0),   // asymmetric with cruise
        (10.0, 10.0, 1.0, 4.0, 2.0), // v not reached, a reached, d not (Newton branch)
    ] {
        let lim = Limits { v, a, d, j };
        let tag = format!("L={l} v={v} a={a} d={d} j={j}");
        out.push((
            format!("trapezoidal {tag}"),
            Box::new(Trapezoidal::new(l, v, a, d).unwrap()),
            Limits {
                j: f64::INFINITY,
                ..lim
            },
        ));
        out.push((
            format!("modified-trapezoidal classic {tag}"),
            Box::new(ModifiedTrapezoidal::new(l, v, a, d, None).unwrap()),
            Limits {
                j: f64::INFINITY,
                ..lim
            },
        ));
        out.push((
            format!("modified-trapezoidal jerk {tag}"),
            Box::new(ModifiedTrapezoidal::new(l, v, a, d, Some(j)).unwrap()),
            lim,
        ));
        out.push((
            format!("s-curve {tag}"),
            Box::new(SCurve::new(l, v, a, d, j).unwrap()),
            lim,
        ));
        let cam = CamLimits {
            v_max: Some(v),
            a_max: Some(a),
            d_max: Some(d),
            j_max: Some(j),
        };
        out.push((
            format!("polynomial-345 {tag}"),
            Box::new(Polynomial::new(PolynomialOrder::P345, l, None, &cam).unwrap()),
            lim,
        ));
        out.push((
            format!("polynomial-4567 {tag}"),
            Box::new(Polynomial::new(PolynomialOrder::P4567, l, None, &cam).unwrap()),
            lim,
        ));
        out.push((
            format!("cycloidal {tag}"),
            Box::new(Cycloidal::new(l, None, &cam).unwrap()),
            lim,
        ));
    }
    out
}

#[test]
fn every_law_meets_boundary_derivative_and_quadrature_checks() {
    for (what, p, lim) in named_cases() {
        full_check(p.as_ref(), &lim, &what);
        // held outside [0, T], right-continuous at switches.
        assert_eq!(p.eval(-1.0), Default::default(), "{what}");
        assert_eq!(p.eval(p.duration() + 5.0).s, p.length(), "{what}");
        let pk = p.peaks();
        let (scale_a, scale_j) = (pk.a.max(pk.d), if pk.j.is_finite() { pk.j } else { 1.0 });
        for &t in p.switch_times() {
            let (at, right) = (p.eval(t), p.eval(t + 1e-10 * p.duration()));
            if t < p.duration() {
                assert!((at.a - right.a).abs() < 1e-6 * scale_a, "{what} at {t}");
                assert!((at.j - right.j).abs() < 1e-6 * scale_j, "{what} at {t}");
            }
        }
    }
}

#[test]
fn ends_at_rest_in_acceleration_where_the_law_says_so() {
    for (what, p, _) in named_cases() {
        let t_end = prev(p.duration());
        let (a0, a1) = (p.eval(0.0).a, p.eval(t_end).a);
        if what.starts_with("trapezoidal") {
            assert!(a0 > 0.0 && a1 < 0.0, "{what}");
        } else {
            assert!(a0.abs() < 1e-9 * p.peaks().a, "{what}: a(0) = {a0}");
            assert!(a1.abs() < 1e-6 * p.peaks().d, "{what}: a(T-) = {a1}");
        }
    }
}

/// Time-optimal S-curve structure (bang–singular–bang): at every instant either the
/// jerk is ±j_max, or the acceleration is held at +a_max / −d_max, or the speed is
/// v_max. With the boundary conditions this determines the law, independently of
/// the formulas used to build it.
#[test]
fn s_curve_has_the_time_optimal_structure() {
    let mut rng = SplitMix(7);
    for _ in 0..2000 {
        let l = rng.log_uniform(1e-3, 1e2);
        let (v, a, d, j) = (
            rng.log_uniform(0.1, 10.0),
            rng.log_uniform(0.1, 10.0),
            rng.log_uniform(0.1, 10.0),
            rng.log_uniform(0.1, 100.0),
        );
        let p = SCurve::new(l, v, a, d, j).unwrap();
        let big_t = p.duration();
        for i in 0..200 {
            let t = big_t * (i as f64 + 0.5) / 200.0;
            let e = p.eval(t);
            let tol = 1e-9;
            let bang = (e.j.abs() - j).abs() <= tol * j;
            let held = e.j == 0.0 && ((e.a - a).abs() <= tol * a || (e.a + d).abs() <= tol * d);
            let cruise = e.j == 0.0 && e.a == 0.0 && (e.v - v).abs() <= tol * v;
            assert!(
                bang || held || cruise,
                "L={l} v={v} a={a} d={d} j={j} t={t}: {e:?}"
            );
        }
    }
}

#[test]
fn hand_worked_durations() {
    // Trapezoidal L = 1, v = 0.5, a = 1 → T = 2.5 s; triangular L = 1, a = 1 → T = 2 s.
    assert!((Trapezoidal::new(1.0, 0.5, 1.0, 1.0).unwrap().duration() - 2.5).abs() < 1e-15);
    assert!((Trapezoidal::new(1.0, 2.0, 1.0, 1.0).unwrap().duration() - 2.0).abs() < 1e-15);
    // Exactly at the triangular threshold L = v²/a: no cruise, T = 2 v/a.
    let p = Trapezoidal::new(0.25, 0.5, 1.0, 1.0).unwrap();
    assert!((p.duration() - 1.0).abs() < 1e-15 && p.switch_times().len() == 3);
    // S-curve, all limits reached: L = 10, v = 2, a = 1, j = 1 → T = 8 s.
    assert!((SCurve::new(10.0, 2.0, 1.0, 1.0, 1.0).unwrap().duration() - 8.0).abs() < 1e-14);
    // S-curve, a_max not reached (v = 1 < a²/j = 4): T = 2·2√(v/j) + (L − 2)/v = 6 s.
    assert!((SCurve::new(4.0, 1.0, 2.0, 2.0, 1.0).unwrap().duration() - 6.0).abs() < 1e-14);
    // S-curve, v_max not reached, a not reached: v_p = (L√j/2)^{2/3}, T = 4√(v_p/j).
    let p = SCurve::new(16.0, 100.0, 100.0, 100.0, 1.0).unwrap();
    assert!((p.peaks().v - 8f64.powf(2.0 / 3.0)).abs() < 1e-13);
    assert!((p.duration() - 4.0 * 2.0).abs() < 1e-13);
    // S-curve, v_max not reached, a reached: v_p² + v_p − 10 = 0.
    let p = SCurve::new(10.0, 10.0, 1.0, 1.0, 1.0).unwrap();
    let vp = (41f64.sqrt() - 1.0) / 2.0;
    assert!((p.duration() - 2.0 * (vp + 1.0)).abs() < 1e-14);
    // Exactly v = a²/j: the acceleration just touches a_max, hold 0.
    let p = SCurve::new(10.0, 1.0, 1.0, 1.0, 1.0).unwrap();
    assert!((p.duration() - (4.0 + 8.0)).abs() < 1e-14 && p.peaks().a == 1.0);
    // Polynomial 3-4-5, fastest for v_max = 0.5 over L = 1: T = 1.875/0.5 = 3.75 s.
    let lim = CamLimits {
        v_max: Some(0.5),
        a_max: Some(100.0),
        ..CamLimits::default()
    };
    let p = Polynomial::new(PolynomialOrder::P345, 1.0, None, &lim).unwrap();
    assert!((p.duration() - 3.75).abs() < 1e-15);
    // 4-5-6-7: peak v = 35/16 L/T, so T = 2.1875 s for L = v = 1.
    let lim = CamLimits {
        v_max: Some(1.0),
        a_max: Some(100.0),
        ..CamLimits::default()
    };
    let p = Polynomial::new(PolynomialOrder::P4567, 1.0, None, &lim).unwrap();
    assert!((p.duration() - 2.1875).abs() < 1e-15);
    // Cycloidal acceleration-bound: T = √(2π L / a) = 1 for a = 2π, L = 1.
    let lim = CamLimits {
        v_max: Some(100.0),
        a_max: Some(std::f64::consts::TAU),
        ..CamLimits::default()
    };
    assert!((Cycloidal::new(1.0, None, &lim).unwrap().duration() - 1.0).abs() < 1e-15);
}

#[test]
fn zero_length_is_a_valid_motion() {
    let cam = CamLimits {
        v_max: Some(1.0),
        a_max: Some(1.0),
        ..CamLimits::default()
    };
    let laws: Vec<Box<dyn Profile>> = vec![
        Box::new(Trapezoidal::new(0.0, 1.0, 1.0, 1.0).unwrap()),
        Box::new(ModifiedTrapezoidal::new(0.0, 1.0, 1.0, 1.0, None).unwrap()),
        Box::new(SCurve::new(0.0, 1.0, 1.0, 1.0, 1.0).unwrap()),
        Box::new(Polynomial::new(PolynomialOrder::P345, 0.0, None, &cam).unwrap()),
        Box::new(Polynomial::new(PolynomialOrder::P4567, 0.0, Some(3.0), &cam).unwrap()),
        Box::new(Cycloidal::new(0.0, None, &cam).unwrap()),
    ];
    for p in laws {
        assert_eq!(p.duration(), 0.0, "{}", p.kind());
        assert_eq!(p.switch_times(), &[0.0]);
        for t in [-1.0, 0.0, 1.0] {
            assert_eq!(p.eval(t), Default::default(), "{}", p.kind());
        }
        assert_eq!(p.peaks(), Default::default());
    }
}

#[test]
fn bad_limits_name_the_field() {
    for (bad, field) in [
        (0.0, "v_max"),
        (-1.0, "v_max"),
        (f64::NAN, "v_max"),
        (f64::INFINITY, "v_max"),
    ] {
        let e = SCurve::new(1.0, bad, 1.0, 1.0, 1.0).unwrap_err();
        assert!(
            matches!(e, ProfileError::InvalidLimit { field: f, .. } if f == field),
            "{e}"
        );
    }
    let e = SCurve::new(1.0, 1.0, 1.0, 1.0, -3.0)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "profile.j_max = -3 m/s³ is invalid: it must be a finite number > 0"
    );
    let e = ModifiedTrapezoidal::new(1.0, 1.0, 1.0, f64::NAN, None)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("profile.d_max = NaN"), "{e}");
    let e = Trapezoidal::new(-1.0, 1.0, 1.0, 1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("L = -1 m"), "{e}");
    let cam = CamLimits {
        j_max: Some(0.0),
        ..CamLimits::default()
    };
    let e = Cycloidal::new(1.0, Some(1.0), &cam)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("profile.j_max = 0"), "{e}");
}

const SWEEP: usize = 100_000;

/// Sample times (the switch points are added by `check_invariants`): a handful
/// uniform over [0, T], and for one parameter set in 50 a grid of 2,000 points (a
/// fine grid for the monotonicity of s).
fn sweep_times(rng: &mut SplitMix, big_t: f64, times: &mut Vec<f64>) {
    times.clear();
    for _ in 0..12 {
        times.push(big_t * rng.uniform());
    }
    if rng.next_u64().is_multiple_of(50) {
        times.extend((0..=2000).map(|i| big_t * i as f64 / 2000.0));
    }
}

fn random_limits(rng: &mut SplitMix) -> (f64, Limits) {
    let l = if rng.uniform() < 0.01 {
        0.0
    } else {
        rng.log_uniform(1e-6, 1e3)
    };
    let lim = Limits {
        v: rng.log_uniform(1e-3, 1e4),
        a: rng.log_uniform(1e-3, 1e4),
        d: rng.log_uniform(1e-3, 1e4),
        j: rng.log_uniform(1e-3, 1e4),
    };
    (l, lim)
}

#[test]
fn sweep_trapezoidal() {
    let mut rng = SplitMix(0x5EED_0001);
    let mut times = Vec::with_capacity(64);
    for i in 0..SWEEP {
        let (l, lim) = random_limits(&mut rng);
        let d = if i % 3 == 0 { lim.a } else { lim.d };
        let p = Trapezoidal::new(l, lim.v, lim.a, d).unwrap();
        let lim = Limits {
            d,
            j: f64::INFINITY,
            ..lim
        };
        sweep_times(&mut rng, p.duration(), &mut times);
        check_invariants(&p, &lim, &mut times, &format!("trapezoidal L={l} {lim:?}"));
        if l > 0.0 {
            // time-optimal: the acceleration limits are always reached.
            assert_eq!((p.peaks().a, p.peaks().d), (lim.a, lim.d));
        }
    }
}

#[test]
fn sweep_modified_trapezoidal() {
    let mut rng = SplitMix(0x5EED_0002);
    let mut times = Vec::with_capacity(64);
    for i in 0..SWEEP {
        let (l, lim) = random_limits(&mut rng);
        let jerk = i % 2 == 0;
        let p = ModifiedTrapezoidal::new(l, lim.v, lim.a, lim.d, jerk.then_some(lim.j)).unwrap();
        let lim = if jerk {
            lim
        } else {
            Limits {
                j: f64::INFINITY,
                ..lim
            }
        };
        sweep_times(&mut rng, p.duration(), &mut times);
        check_invariants(
            &p,
            &lim,
            &mut times,
            &format!("modified-trapezoidal L={l} {lim:?}"),
        );
        if l > 0.0 {
            // the limits the law is built on are reached: a_max and d_max with the
            // classic proportions, j_max with jerk-limited ramps, v_max with a cruise.
            let pk = p.peaks();
            if jerk {
                assert!(
                    (pk.j - lim.j).abs() <= 1e-12 * lim.j,
                    "L={l} {lim:?}: {pk:?}"
                );
            } else {
                assert_eq!((pk.a, pk.d), (lim.a, lim.d), "L={l} {lim:?}");
            }
            if p.switch_times().len() == 8 {
                assert_eq!(pk.v, lim.v);
            }
        }
    }
}

#[test]
fn sweep_s_curve() {
    let mut rng = SplitMix(0x5EED_0003);
    let mut times = Vec::with_capacity(64);
    for i in 0..SWEEP {
        let (l, mut lim) = random_limits(&mut rng);
        if i % 3 == 0 {
            lim.d = lim.a;
        }
        let p = SCurve::new(l, lim.v, lim.a, lim.d, lim.j).unwrap();
        sweep_times(&mut rng, p.duration(), &mut times);
        check_invariants(&p, &lim, &mut times, &format!("s-curve L={l} {lim:?}"));
        if l > 0.0 {
            // time-optimal: the jerk limit is always used, v_max whenever there is a cruise.
            let pk = p.peaks();
            assert!(
                (pk.j - lim.j).abs() <= 1e-12 * lim.j,
                "L={l} {lim:?}: {pk:?}"
            );
            if p.switch_times().len() == 8 {
                assert_eq!(pk.v, lim.v);
            }
            // a_max is reached exactly when the peak speed allows a full jerk ramp.
            let v_star = lim.a * lim.a / lim.j;
            if pk.v > v_star * (1.0 + 1e-12) {
                assert_eq!(pk.a, lim.a, "L={l} {lim:?}: {pk:?}");
            } else if pk.v < v_star * (1.0 - 1e-12) {
                assert!(pk.a < lim.a, "L={l} {lim:?}: {pk:?}");
                assert!((pk.a * pk.a - pk.v * lim.j).abs() < 1e-12 * pk.v * lim.j);
            }
        }
    }
}

#[test]
fn sweep_cam_laws() {
    let mut rng = SplitMix(0x5EED_0004);
    let mut times = Vec::with_capacity(64);
    for i in 0..SWEEP {
        let (l, lim) = random_limits(&mut rng);
        let given = rng.uniform() < 0.3;
        let duration = given.then(|| rng.log_uniform(1e-3, 1e4));
        let cam = CamLimits {
            v_max: Some(lim.v),
            a_max: Some(lim.a),
            d_max: (i % 2 == 0).then_some(lim.d),
            j_max: (i % 3 != 0).then_some(lim.j),
        };
        let lim = Limits {
            d: cam.d_max.unwrap_or(lim.a),
            j: cam.j_max.unwrap_or(f64::INFINITY),
            ..lim
        };
        let p: Result<Box<dyn Profile>, ProfileError> =
            match i % 3 {
                0 => Polynomial::new(PolynomialOrder::P345, l, duration, &cam)
                    .map(|p| Box::new(p) as _),
                1 => Polynomial::new(PolynomialOrder::P4567, l, duration, &cam)
                    .map(|p| Box::new(p) as _),
                _ => Cycloidal::new(l, duration, &cam).map(|p| Box::new(p) as _),
            };
        let what = format!("cam {} L={l} T={duration:?} {cam:?}", i % 3);
        match p {
            Ok(p) => {
                sweep_times(&mut rng, p.duration(), &mut times);
                check_invariants(p.as_ref(), &lim, &mut times, &what);
                if let (Some(t), true) = (duration, l > 0.0) {
                    assert_eq!(p.duration(), t, "{what}");
                } else if l > 0.0 {
                    // fastest duration: the binding limit is reached exactly.
                    let pk = p.peaks();
                    let ratio = (pk.v / lim.v)
                        .max(pk.a / lim.a)
                        .max(pk.d / lim.d)
                        .max(pk.j / lim.j);
                    assert!((ratio - 1.0).abs() < 1e-12, "{what}: {pk:?}");
                }
            }
            Err(ProfileError::DurationTooShort {
                duration: t,
                shortest,
                ..
            }) => {
                // the shortest duration reported is the one the same limits build.
                assert!(t < shortest, "{what}");
                let fastest: Box<dyn Profile> = match i % 3 {
                    0 => Box::new(Polynomial::new(PolynomialOrder::P345, l, None, &cam).unwrap()),
                    1 => Box::new(Polynomial::new(PolynomialOrder::P4567, l, None, &cam).unwrap()),
                    _ => Box::new(Cycloidal::new(l, None, &cam).unwrap()),
                };
                assert_eq!(fastest.duration(), shortest, "{what}");
            }
            Err(e) => panic!("{what}: {e}"),
        }
    }
}

/// The S-curve against Ruckig (rsruckig, the pure-Rust port), an independent
/// time-optimal jerk-limited solver: same duration and same s(t), ṡ(t), s̈(t).
#[test]
fn s_curve_matches_ruckig() {
    use rsruckig::prelude::*;
    let mut rng = SplitMix(0x5EED_0005);
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 0.001);
    let mut traj = Trajectory::<1>::new(None);
    let mut worst = 0.0f64;
    let mut skipped = 0;
    for i in 0..20_000 {
        let l = rng.log_uniform(1e-6, 1e3);
        let (v, a, j) = (
            rng.log_uniform(1e-3, 1e4),
            rng.log_uniform(1e-3, 1e4),
            rng.log_uniform(1e-3, 1e4),
        );
        let d = if i % 2 == 0 {
            a
        } else {
            rng.log_uniform(1e-3, 1e4)
        };
        let ours = SCurve::new(l, v, a, d, j).unwrap();
        let mut input = InputParameter::<1>::new(None);
        input.target_position[0] = l;
        input.max_velocity[0] = v;
        input.max_acceleration[0] = a;
        input.min_acceleration = Some(daov_stack![-d]);
        input.max_jerk[0] = j;
        // Ruckig itself gives up on a few extreme ratios (e.g. a/d ~ 1e5): skip those.
        if otg.calculate(&input, &mut traj).is_err() {
            skipped += 1;
            continue;
        }
        let t_ref = traj.get_duration();
        let what = format!("L={l} v={v} a={a} d={d} j={j}");
        let rel = (ours.duration() - t_ref).abs() / t_ref;
        worst = worst.max(rel);
        assert!(
            rel < 1e-9,
            "{what}: T = {} vs Ruckig {t_ref}",
            ours.duration()
        );
        for k in 1..10 {
            let t = t_ref * k as f64 / 10.0;
            let (mut p, mut vel, mut acc) = (daov_stack![0.0], daov_stack![0.0], daov_stack![0.0]);
            traj.at_time(
                t,
                &mut Some(&mut p),
                &mut Some(&mut vel),
                &mut Some(&mut acc),
                &mut None,
                &mut None,
            );
            let e = ours.eval(t);
            assert!(
                (e.s - p[0]).abs() < 1e-8 * l,
                "{what} t={t}: s {} vs {}",
                e.s,
                p[0]
            );
            assert!(
                (e.v - vel[0]).abs() < 1e-7 * v,
                "{what} t={t}: v {} vs {}",
                e.v,
                vel[0]
            );
            assert!(
                (e.a - acc[0]).abs() < 1e-6 * a.max(d),
                "{what} t={t}: a {} vs {}",
                e.a,
                acc[0]
            );
        }
    }
    // measured: worst 6.8e-16 relative, 3 of 20,000 skipped.
    assert!(worst < 1e-12, "worst relative duration difference {worst}");
    assert!(skipped < 200, "Ruckig failed on {skipped} of 20000 cases");
}

/// Valid but extreme inputs (1e-300 … 1e300): every law is either built and then
/// never yields a NaN, an infinity or a broken limit, or refused with
/// `NotRepresentable` — never a panic or a NaN.
#[test]
fn extreme_inputs_are_built_or_refused_cleanly() {
    let mut rng = SplitMix(0x5EED_0006);
    let mut times = Vec::with_capacity(64);
    let (mut built, mut refused) = (0, 0);
    for i in 0..20_000 {
        let l = rng.log_uniform(1e-300, 1e300);
        let lim = Limits {
            v: rng.log_uniform(1e-300, 1e300),
            a: rng.log_uniform(1e-300, 1e300),
            d: rng.log_uniform(1e-300, 1e300),
            j: rng.log_uniform(1e-300, 1e300),
        };
        let duration = rng.log_uniform(1e-300, 1e300);
        let cam = CamLimits {
            v_max: Some(lim.v),
            a_max: Some(lim.a),
            d_max: Some(lim.d),
            j_max: Some(lim.j),
        };
        let inf_j = Limits {
            j: f64::INFINITY,
            ..lim
        };
        let no_limits = Limits {
            v: f64::INFINITY,
            a: f64::INFINITY,
            d: f64::INFINITY,
            j: f64::INFINITY,
        };
        let (p, lim): (Result<Box<dyn Profile>, ProfileError>, Limits) = match i % 7 {
            0 => (
                Trapezoidal::new(l, lim.v, lim.a, lim.d).map(|p| Box::new(p) as _),
                inf_j,
            ),
            1 => (
                ModifiedTrapezoidal::new(l, lim.v, lim.a, lim.d, None).map(|p| Box::new(p) as _),
                inf_j,
            ),
            2 => (
                ModifiedTrapezoidal::new(l, lim.v, lim.a, lim.d, Some(lim.j))
                    .map(|p| Box::new(p) as _),
                lim,
            ),
            3 => (
                SCurve::new(l, lim.v, lim.a, lim.d, lim.j).map(|p| Box::new(p) as _),
                lim,
            ),
            4 => (
                Polynomial::new(PolynomialOrder::P345, l, None, &cam).map(|p| Box::new(p) as _),
                lim,
            ),
            5 => (
                Polynomial::new(
                    PolynomialOrder::P4567,
                    l,
                    Some(duration),
                    &CamLimits::default(),
                )
                .map(|p| Box::new(p) as _),
                no_limits,
            ),
            _ => (Cycloidal::new(l, None, &cam).map(|p| Box::new(p) as _), lim),
        };
        let what = format!("law {} L={l:e} {lim:?} T={duration:e}", i % 7);
        match p {
            Ok(p) => {
                built += 1;
                sweep_times(&mut rng, p.duration(), &mut times);
                check_invariants(p.as_ref(), &lim, &mut times, &what);
            }
            Err(ProfileError::NotRepresentable { .. }) => refused += 1,
            Err(e) => panic!("{what}: {e}"),
        }
    }
    assert!(
        built > 10_000 && refused > 100,
        "built {built}, refused {refused}"
    );
}
