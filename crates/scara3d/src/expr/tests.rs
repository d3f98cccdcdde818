//! Unit tests of the formula engine: every function's derivatives against closed
//! forms written out by hand, the parser's precedence and errors, the limits.

use super::*;

fn f(src: &str) -> Formula {
    Formula::parse(src, "t").unwrap_or_else(|e| panic!("{src}: {e}"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// Checks `src` at each t against the hand-derived closed forms `r(t) = [f, f', f'', f''']`.
fn check_jet(src: &str, ts: &[f64], r: impl Fn(f64) -> [f64; 4]) {
    let fm = f(src);
    for &t in ts {
        let j = fm.eval(t);
        let e = r(t);
        let got = [j.v, j.d1, j.d2, j.d3];
        for k in 0..4 {
            assert!(
                close(got[k], e[k], 1e-11),
                "{src} at t = {t}: order {k}: got {}, expected {}",
                got[k],
                e[k]
            );
        }
        assert_eq!(
            fm.value(t).to_bits(),
            j.v.to_bits(),
            "{src}: value() differs from eval().v at {t}"
        );
    }
}

fn grid(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * (i as f64 + 0.5) / n as f64)
        .collect()
}

#[test]
fn trig_closed_forms() {
    let ts = grid(-3.0, 3.0, 25);
    check_jet("sin(t)", &ts, |t| [t.sin(), t.cos(), -t.sin(), -t.cos()]);
    check_jet("cos(t)", &ts, |t| [t.cos(), -t.sin(), -t.cos(), t.sin()]);
    let ts = grid(-1.4, 1.4, 25);
    check_jet("tan(t)", &ts, |t| {
        let sec2 = 1.0 / (t.cos() * t.cos());
        let tn = t.tan();
        [
            tn,
            sec2,
            2.0 * sec2 * tn,
            2.0 * sec2 * sec2 + 4.0 * sec2 * tn * tn,
        ]
    });
    let ts = grid(-0.95, 0.95, 25);
    check_jet("asin(t)", &ts, |t| {
        let q = 1.0 - t * t;
        [
            t.asin(),
            q.powf(-0.5),
            t * q.powf(-1.5),
            (1.0 + 2.0 * t * t) * q.powf(-2.5),
        ]
    });
    check_jet("acos(t)", &ts, |t| {
        let q = 1.0 - t * t;
        [
            t.acos(),
            -q.powf(-0.5),
            -t * q.powf(-1.5),
            -(1.0 + 2.0 * t * t) * q.powf(-2.5),
        ]
    });
    let ts = grid(-4.0, 4.0, 25);
    check_jet("atan(t)", &ts, |t| {
        let q = 1.0 + t * t;
        [
            t.atan(),
            1.0 / q,
            -2.0 * t / (q * q),
            (6.0 * t * t - 2.0) / (q * q * q),
        ]
    });
}

#[test]
fn atan2_matches_atan_and_unwraps_the_angle() {
    let ts = grid(-4.0, 4.0, 25);
    // atan2(t, 1) = atan(t); atan2(1, t) = π/2 - atan(t) (both branches of the ratio).
    check_jet("atan2(t, 1)", &ts, |t| {
        let q = 1.0 + t * t;
        [
            t.atan(),
            1.0 / q,
            -2.0 * t / (q * q),
            (6.0 * t * t - 2.0) / (q * q * q),
        ]
    });
    check_jet("atan2(1, t)", &ts, |t| {
        let q = 1.0 + t * t;
        [
            1.0f64.atan2(t),
            -1.0 / q,
            2.0 * t / (q * q),
            -(6.0 * t * t - 2.0) / (q * q * q),
        ]
    });
    // The angle of (cos t, sin t) is t on (-π, π): derivatives 1, 0, 0 in all quadrants.
    let ts = grid(-3.1, 3.1, 40);
    check_jet("atan2(2*sin(t), 2*cos(t))", &ts, |t| [t, 1.0, 0.0, 0.0]);
    // atan2(0, 0) has no derivative.
    assert!(!f("atan2(0*t, 0*t)").eval(1.0).is_finite());
}

#[test]
fn hyperbolic_closed_forms() {
    let ts = grid(-3.0, 3.0, 25);
    check_jet("sinh(t)", &ts, |t| [t.sinh(), t.cosh(), t.sinh(), t.cosh()]);
    check_jet("cosh(t)", &ts, |t| [t.cosh(), t.sinh(), t.cosh(), t.sinh()]);
    check_jet("tanh(t)", &ts, |t| {
        let s2 = 1.0 / (t.cosh() * t.cosh());
        let th = t.tanh();
        [th, s2, -2.0 * s2 * th, -2.0 * s2 * s2 + 4.0 * s2 * th * th]
    });
    check_jet("asinh(t)", &ts, |t| {
        let q = 1.0 + t * t;
        [
            t.asinh(),
            q.powf(-0.5),
            -t * q.powf(-1.5),
            (2.0 * t * t - 1.0) * q.powf(-2.5),
        ]
    });
    let ts = grid(1.05, 5.0, 25);
    check_jet("acosh(t)", &ts, |t| {
        let q = t * t - 1.0;
        [
            t.acosh(),
            q.powf(-0.5),
            -t * q.powf(-1.5),
            (2.0 * t * t + 1.0) * q.powf(-2.5),
        ]
    });
    let ts = grid(-0.9, 0.9, 25);
    check_jet("atanh(t)", &ts, |t| {
        let q = 1.0 - t * t;
        [
            t.atanh(),
            1.0 / q,
            2.0 * t / (q * q),
            (2.0 + 6.0 * t * t) / (q * q * q),
        ]
    });
}

#[test]
fn exp_log_root_closed_forms() {
    let ts = grid(-3.0, 3.0, 25);
    check_jet("exp(t)", &ts, |t| [t.exp(); 4]);
    check_jet("2^t", &ts, |t| {
        let l = 2f64.ln();
        let v = 2f64.powf(t);
        [v, l * v, l * l * v, l * l * l * v]
    });
    let ts = grid(0.1, 5.0, 25);
    check_jet("ln(t)", &ts, |t| {
        [t.ln(), 1.0 / t, -1.0 / (t * t), 2.0 / (t * t * t)]
    });
    check_jet("log(t)", &ts, |t| {
        [t.ln(), 1.0 / t, -1.0 / (t * t), 2.0 / (t * t * t)]
    });
    let l10 = 10f64.ln();
    check_jet("log10(t)", &ts, |t| {
        [
            t.log10(),
            1.0 / (t * l10),
            -1.0 / (t * t * l10),
            2.0 / (t * t * t * l10),
        ]
    });
    let l2 = 2f64.ln();
    check_jet("log2(t)", &ts, |t| {
        [
            t.log2(),
            1.0 / (t * l2),
            -1.0 / (t * t * l2),
            2.0 / (t * t * t * l2),
        ]
    });
    check_jet("sqrt(t)", &ts, |t| {
        [
            t.sqrt(),
            0.5 * t.powf(-0.5),
            -0.25 * t.powf(-1.5),
            0.375 * t.powf(-2.5),
        ]
    });
    check_jet("t^1.5", &ts, |t| {
        [
            t.powf(1.5),
            1.5 * t.sqrt(),
            0.75 / t.sqrt(),
            -0.375 * t.powf(-1.5),
        ]
    });
    check_jet("t^t", &ts, |t| {
        let v = t.powf(t);
        let l = t.ln() + 1.0;
        [
            v,
            v * l,
            v * (l * l + 1.0 / t),
            v * (l * l * l + 3.0 * l / t - 1.0 / (t * t)),
        ]
    });
    // cbrt on both signs: d/dt t^(1/3) = (1/3) t^(-2/3) etc., with t^(k/3) = cbrt(t)^k.
    let ts: Vec<f64> = grid(0.2, 4.0, 12)
        .into_iter()
        .flat_map(|t| [t, -t])
        .collect();
    check_jet("cbrt(t)", &ts, |t| {
        let c = t.cbrt();
        [
            c,
            1.0 / (3.0 * c * c),
            -2.0 / (9.0 * c.powi(5)),
            10.0 / (27.0 * c.powi(8)),
        ]
    });
}

#[test]
fn integer_powers_are_exact() {
    let ts = grid(-2.0, 2.0, 21);
    check_jet("t^3", &ts, |t| [t * t * t, 3.0 * t * t, 6.0 * t, 6.0]);
    check_jet("t**2", &ts, |t| [t * t, 2.0 * t, 2.0, 0.0]);
    check_jet("pow(t, 5)", &ts, |t| {
        [t.powi(5), 5.0 * t.powi(4), 20.0 * t.powi(3), 60.0 * t * t]
    });
    let nz: Vec<f64> = grid(0.1, 2.0, 10)
        .into_iter()
        .flat_map(|t| [t, -t])
        .collect();
    check_jet("t^-1", &nz, |t| {
        [1.0 / t, -1.0 / (t * t), 2.0 / t.powi(3), -6.0 / t.powi(4)]
    });
    check_jet("t^0", &[0.0, 1.0, -3.0], |_| [1.0, 0.0, 0.0, 0.0]);
    // Valid at a negative base and at zero (no exp(b ln a) detour).
    check_jet("t^3", &[0.0, -1.5], |t| {
        [t * t * t, 3.0 * t * t, 6.0 * t, 6.0]
    });
    check_jet("(t-1)^(1+1)", &[1.0], |_| [0.0, 0.0, 2.0, 0.0]);
}

#[test]
fn composites_closed_forms() {
    let ts = grid(-2.0, 2.0, 25);
    check_jet("sin(t^2)", &ts, |t| {
        let (s, c) = (t * t).sin_cos();
        [
            s,
            2.0 * t * c,
            2.0 * c - 4.0 * t * t * s,
            -12.0 * t * s - 8.0 * t * t * t * c,
        ]
    });
    check_jet("exp(sin(t))", &ts, |t| {
        let (s, c) = t.sin_cos();
        let e = s.exp();
        [e, c * e, (c * c - s) * e, (c * c * c - 3.0 * c * s - c) * e]
    });
    check_jet("t/(1+t^2)", &ts, |t| {
        let q = 1.0 + t * t;
        [
            t / q,
            (1.0 - t * t) / (q * q),
            (2.0 * t.powi(3) - 6.0 * t) / q.powi(3),
            (-6.0 * t.powi(4) + 36.0 * t * t - 6.0) / q.powi(4),
        ]
    });
    check_jet("hypot(t, 1)", &ts, |t| {
        let q = 1.0 + t * t;
        [
            q.sqrt(),
            t / q.sqrt(),
            q.powf(-1.5),
            -3.0 * t * q.powf(-2.5),
        ]
    });
    check_jet("hypot(3*t, 4*t)", &grid(0.1, 2.0, 10), |t| {
        [5.0 * t, 5.0, 0.0, 0.0]
    });
    check_jet("0.2 + 0.1*cos(2*pi*t)", &ts, |t| {
        let w = std::f64::consts::TAU;
        let (s, c) = (w * t).sin_cos();
        [
            0.2 + 0.1 * c,
            -0.1 * w * s,
            -0.1 * w * w * c,
            0.1 * w * w * w * s,
        ]
    });
}

#[test]
fn non_smooth_functions_take_right_hand_derivatives() {
    check_jet("abs(t)", &[-0.5], |_| [0.5, -1.0, 0.0, 0.0]);
    check_jet("abs(t)", &[0.0, 0.5], |t| [t, 1.0, 0.0, 0.0]);
    // -t at 0 increases its magnitude to the right with slope 1.
    check_jet("abs(-t)", &[0.0], |_| [0.0, 1.0, 0.0, 0.0]);
    // -t^3 at 0: first non-zero component is f''' = -6, so |f| has +6.
    check_jet("abs(-t^3)", &[0.0], |_| [0.0, 0.0, 0.0, 6.0]);
    check_jet("min(t, t^2)", &[0.5], |t| [t * t, 2.0 * t, 2.0, 0.0]);
    check_jet("min(t, t^2)", &[1.0, 2.0], |t| [t, 1.0, 0.0, 0.0]);
    check_jet("max(t, t^2)", &[1.0], |_| [1.0, 2.0, 2.0, 0.0]);
    check_jet("min(0, t)", &[0.0], |_| [0.0, 0.0, 0.0, 0.0]);
    check_jet("max(0, t)", &[0.0], |_| [0.0, 1.0, 0.0, 0.0]);
    assert!(!f("abs(t)").is_smooth());
    assert!(!f("max(t, 1)").is_smooth());
    assert!(f("sin(t)^2").is_smooth());
    // NaN propagates through min/max (f64::min would hide it).
    assert!(f("min(sqrt(t), 1)").value(-1.0).is_nan());
    assert!(f("max(1, sqrt(t))").eval(-1.0).v.is_nan());
}

#[test]
fn precedence_and_associativity() {
    let cases = [
        ("2^3^2", 512.0),
        ("-2^2", -4.0),
        ("1-2-3", -4.0),
        ("2*3^2", 18.0),
        ("8/4/2", 1.0),
        ("2**3**2", 512.0),
        ("2^-1", 0.5),
        ("-(2)^2", -4.0),
        ("(-2)^2", 4.0),
        ("--3", 3.0),
        ("+3 - -3", 6.0),
        ("1+2*3-4/2", 5.0),
        ("2*(3+4)", 14.0),
        ("pow(2, 10)", 1024.0),
        ("atan2(1, 1)*4", std::f64::consts::PI),
        ("tau - 2*pi", 0.0),
        ("ln(e)", 1.0),
        ("min(3, 2) + max(3, 2)", 5.0),
    ];
    for (src, want) in cases {
        let v = f(src).value(0.0);
        assert!(close(v, want, 1e-15), "{src} = {v}, expected {want}");
    }
    // With the variable.
    assert_eq!(f("-t^2").value(3.0), -9.0);
    assert_eq!(f("t-1-t").value(5.0), -1.0);
    assert_eq!(f("2^t^2").value(2.0), 16.0);
    // The variable name is a parameter.
    assert_eq!(Formula::parse("s*s + 1", "s").unwrap().value(2.0), 5.0);
}

#[test]
fn numbers() {
    let cases = [
        ("1e-3", 1e-3),
        (".5", 0.5),
        ("1.", 1.0),
        ("2.5E+4", 2.5e4),
        ("3e2", 300.0),
        ("007", 7.0),
        ("0.125", 0.125),
    ];
    for (src, want) in cases {
        assert_eq!(f(src).value(0.0), want, "{src}");
    }
}

#[test]
fn constants_fold() {
    let fm = f("2*pi*3 + sin(0)");
    assert_eq!(fm.instruction_count(), 1);
    assert!(fm.is_constant());
    assert!(!f("t*0").is_constant());
    // A constant that would not be finite is kept, so check() can explain it.
    let z = f("1/0 + t");
    assert!(!z.eval(1.0).is_finite());
    let e = z.check(1.0).unwrap_err();
    assert!(
        e.to_string().starts_with("division by zero at t = 1"),
        "{e}"
    );
}

fn err(src: &str) -> ExprError {
    match Formula::parse(src, "t") {
        Ok(_) => panic!("{src}: parsed, expected an error"),
        Err(e) => e,
    }
}

#[test]
fn syntax_errors_have_columns() {
    let cases: &[(&str, usize, &str)] = &[
        ("sin(t))", 7, "unexpected ')' at column 7"),
        (
            "1 +",
            4,
            "unexpected end of formula: an operand is missing at column 4",
        ),
        (
            "(t + 1",
            7,
            "the '(' at column 1 is never closed: missing ')' at column 7",
        ),
        ("2t", 2, "unexpected 't': an operator is missing before it"),
        ("t # 2", 3, "unexpected character '#' at column 3"),
        ("*t", 1, "unexpected '*' at column 1"),
        ("1e", 1, "malformed number '1e' at column 1"),
        ("t + .", 5, "malformed number '.' at column 5"),
        ("1e999", 1, "number '1e999' is out of range"),
        (
            "sin t",
            1,
            "function 'sin' needs its arguments in parentheses",
        ),
        ("t(2)", 1, "'t' is not a function"),
        (
            "sin(t",
            6,
            "the call of sin at column 1 is never closed: missing ')' at column 6",
        ),
        ("1, 2", 2, "unexpected ','"),
        ("(1, 2)", 3, "unexpected ','"),
        ("t^", 3, "unexpected end of formula"),
        ("sin(t) cos(t)", 8, "an operator is missing"),
    ];
    for &(src, col, msg) in cases {
        let e = err(src);
        assert_eq!(e.column(), Some(col), "{src}: {e}");
        assert!(e.to_string().contains(msg), "{src}: got {e}");
        // One line, the excerpt marked at the column (short: no ellipsis).
        let s = e.to_string();
        assert_eq!(s.lines().count(), 1, "{src}: {s}");
        let at = src
            .char_indices()
            .nth(col - 1)
            .map_or(src.len(), |(i, _)| i);
        let marked = format!("near \"{}<here>{}\"", &src[..at], &src[at..]);
        assert!(s.ends_with(&marked), "{src}: {s} (want {marked})");
        assert!(!e.summary().contains("<here>"), "{src}: {}", e.summary());
    }
}

#[test]
fn name_errors() {
    let e = err("x + 1");
    assert_eq!(e.column(), Some(1));
    let s = e.to_string();
    assert!(
        s.starts_with("unknown variable 'x' at column 1; the only variable is 't'"),
        "{s}"
    );

    let e = err("sine(t)");
    let s = e.summary();
    assert!(
        s.starts_with(
            "unknown function 'sine' at column 1 (did you mean 'sin'?); known: sin, cos, tan"
        ),
        "{s}"
    );
    let e = err("2*foo(t)");
    assert_eq!(e.column(), Some(3));
    assert!(!e.to_string().contains("did you mean"), "{e}");
    assert!(e.to_string().contains("hypot"));

    let e = err("atan2(t)");
    assert_eq!(e.summary(), "atan2 takes 2 arguments, 1 given at column 1");
    let e = err("1 + sin(t, 2)");
    assert_eq!(e.summary(), "sin takes 1 argument, 2 given at column 5");
    let e = err("cos()");
    assert_eq!(e.summary(), "cos takes 1 argument, 0 given at column 1");

    assert_eq!(err(""), ExprError::Empty);
    assert_eq!(err("   "), ExprError::Empty);
    for bad in ["", "2t", "pi", "sin", "a-b"] {
        assert!(
            matches!(
                Formula::parse("1", bad),
                Err(ExprError::BadVariableName { .. })
            ),
            "{bad}"
        );
    }
}

#[test]
fn limits_are_refused_with_the_limit() {
    // Too long: rejected by the length check, whatever the content.
    let long = "t+".repeat(2500) + "t";
    let e = err(&long);
    assert_eq!(
        e,
        ExprError::TooLong {
            len: 5001,
            max: MAX_LEN
        }
    );
    assert!(e.to_string().contains("4096"));
    let huge = "(".repeat(1_000_000);
    assert!(matches!(err(&huge), ExprError::TooLong { .. }));

    // Deep nesting of each kind, 1000 deep: refused without a stack overflow.
    for src in [
        "(".repeat(1000) + "t" + &")".repeat(1000),
        "-".repeat(1000) + "t",
        "t^".repeat(1000) + "t",
        "sin(".repeat(500) + "t" + &")".repeat(500),
    ] {
        let e = err(&src);
        assert!(matches!(e, ExprError::TooDeep { max: 64, .. }), "{e}");
        assert!(e.summary().contains("deeper than 64 levels"), "{e}");
    }
    // 63 parentheses inside a top-level expression are fine.
    let ok = "(".repeat(64) + "t" + &")".repeat(64);
    assert_eq!(f(&ok).value(2.0), 2.0);
    let too = "(".repeat(65) + "t" + &")".repeat(65);
    assert!(matches!(err(&too), ExprError::TooDeep { column: 65, .. }));
}

#[test]
fn check_names_the_failing_operation() {
    let cases: &[(&str, f64, &str)] = &[
        (
            "sqrt(t - 1)",
            0.75,
            "sqrt of a negative number (-0.25) at t = 0.75",
        ),
        ("1/t", 0.0, "division by zero at t = 0"),
        ("t/0", 1.0, "division by zero at t = 1"),
        (
            "2 - t*1e300*1e300",
            1.0,
            "the product 1e300 * 1e300 overflowed at t = 1",
        ),
        ("ln(t)", 0.0, "ln of a non-positive number (0) at t = 0"),
        (
            "log10(t - 2)",
            1.0,
            "log10 of a non-positive number (-1) at t = 1",
        ),
        (
            "asin(t)",
            2.0,
            "asin of a number outside [-1, 1] (2) at t = 2",
        ),
        (
            "acos(t)",
            1.0,
            "acos at 1: its derivative is infinite there at t = 1",
        ),
        (
            "sqrt(t)",
            0.0,
            "sqrt at 0: its derivative is infinite there at t = 0",
        ),
        (
            "t^1.5",
            -1.0,
            "a non-integer power (1.5) of a negative number (-1) at t = -1",
        ),
        (
            "t^-2",
            0.0,
            "division by zero (0 raised to the power -2) at t = 0",
        ),
        (
            "t^t",
            -1.0,
            "a power with a variable exponent needs a positive base (the base is -1)",
        ),
        ("exp(t)", 1000.0, "exp(1000) overflowed at t = 1000"),
        ("exp(t)", 1e20, "exp(1e20) overflowed at t = 1e20"),
        ("t^-1", 1e-320, "1e-320^-1 overflowed at t = 1e-320"),
        (
            "1/t",
            1e-320,
            "the quotient 1 / 1e-320 overflowed at t = 1e-320",
        ),
        ("atan2(t, t)", 0.0, "atan2(0, 0) is undefined at t = 0"),
        (
            "acosh(t)",
            0.5,
            "acosh of a number below 1 (0.5) at t = 0.5",
        ),
        ("atanh(t)", 1.0, "atanh of 1 is infinite at t = 1"),
        (
            "2 + 0.1*sqrt(t - 1)",
            0.0,
            "sqrt of a negative number (-1) at t = 0",
        ),
    ];
    for &(src, t, msg) in cases {
        let fm = f(src);
        assert!(!fm.eval(t).is_finite(), "{src} at {t} should not be finite");
        let e = fm.check(t).unwrap_err();
        assert!(
            e.to_string().starts_with(msg),
            "{src}: got '{e}', expected '{msg}'"
        );
    }
    // Where eval is finite, check agrees with it.
    let fm = f("sqrt(t) + t^2");
    assert_eq!(fm.check(4.0).unwrap(), fm.eval(4.0));
    assert!(
        fm.check(f64::NAN)
            .unwrap_err()
            .to_string()
            .contains("t is not finite")
    );
}

#[test]
fn formula_is_send_sync_and_eval_takes_shared_ref() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Formula>();
    let fm = std::sync::Arc::new(f("sin(t)*t"));
    let handles: Vec<_> = (0..4)
        .map(|i| {
            let fm = std::sync::Arc::clone(&fm);
            std::thread::spawn(move || fm.eval(f64::from(i)).v)
        })
        .collect();
    for (i, h) in handles.into_iter().enumerate() {
        let t = i as f64;
        assert_eq!(h.join().unwrap(), t.sin() * t);
    }
}

#[test]
fn wide_formulas_use_the_big_stacks() {
    // Right-nested sums need one stack slot per level: exercise every stack tier.
    for n in [5usize, 20, 60] {
        let src = "t+(".repeat(n) + "t" + &")".repeat(n);
        let fm = f(&src);
        let j = fm.eval(0.5);
        assert_eq!(j.v, 0.5 * (n as f64 + 1.0));
        assert_eq!(j.d1, n as f64 + 1.0);
    }
    // Four pending operands per level reach the largest tier.
    let src = "atan2(t, t+t*".repeat(60) + "t" + &")".repeat(60);
    let fm = f(&src);
    assert!(fm.stack > 128, "stack {}", fm.stack);
    assert!(fm.eval(0.3).is_finite());
}

#[test]
fn every_listed_function_parses_with_its_arity() {
    let names = function_names();
    assert_eq!(names.len(), 25);
    for name in names {
        let one = Formula::parse(&format!("{name}(0.5*t)"), "t");
        let two = Formula::parse(&format!("{name}(0.5*t, 0.25)"), "t");
        // Exactly one of the two arities is accepted, and the other is a count error.
        match (one, two) {
            (
                Ok(f),
                Err(ExprError::WrongArgCount {
                    expected: 1,
                    found: 2,
                    ..
                }),
            )
            | (
                Err(ExprError::WrongArgCount {
                    expected: 2,
                    found: 1,
                    ..
                }),
                Ok(f),
            ) => {
                // 0.5 at t = 1 is inside every domain but acosh's ([1, ∞)).
                let t = if name == "acosh" { 4.0 } else { 1.0 };
                assert!(f.eval(t).is_finite(), "{name}");
            }
            other => panic!("{name}: {other:?}"),
        }
    }
}
