//! Property tests of the formula engine.
//!
//! - Random expression trees are rendered to text, parsed, and checked against an
//!   independent evaluation of the tree in plain Rust (the value), against central
//!   finite differences of `value` (f', f''), and of the analytic f'' (f''').
//! - Random and mutated strings never make the parser, `eval` or `check` panic, and
//!   every error has a message and a column inside the formula.

use proptest::prelude::*;
use scara3d::expr::{ExprError, Formula, MAX_LEN};

/// A random expression. Functions with a restricted domain are wrapped so that their
/// argument stays inside it for every t (e.g. `ln(1 + a^2)`), which keeps the
/// function smooth, so that finite differences are a valid reference.
#[derive(Clone, Debug)]
enum E {
    Var,
    Const(f64),
    Add(Box<E>, Box<E>),
    Sub(Box<E>, Box<E>),
    Mul(Box<E>, Box<E>),
    /// a / (1.5 + sin(b))
    Div(Box<E>, Box<E>),
    Neg(Box<E>),
    Sin(Box<E>),
    Cos(Box<E>),
    /// exp(sin(a))
    ExpSin(Box<E>),
    Atan(Box<E>),
    Tanh(Box<E>),
    /// ln(1 + a^2)
    Ln(Box<E>),
    /// sqrt(2 + cos(a))
    Sqrt(Box<E>),
    /// a^n, n in 2..=4
    PowI(Box<E>, i32),
    /// (1 + a^2)^p, p non-integer
    PowF(Box<E>, f64),
    /// atan2(a, 2 + cos(b))
    Atan2(Box<E>, Box<E>),
    /// hypot(a, 0.5)
    Hypot(Box<E>),
    /// cbrt(2 + sin(a))
    Cbrt(Box<E>),
    /// (2 + sin(a))^(cos(b))
    Pow(Box<E>, Box<E>),
    /// asin(0.5*sin(a))
    Asin(Box<E>),
    /// sinh(sin(a)) / cosh(cos(a))
    SinhCosh(Box<E>),
}

impl E {
    fn text(&self) -> String {
        match self {
            E::Var => "t".into(),
            E::Const(c) => format!("({c})"),
            E::Add(a, b) => format!("({} + {})", a.text(), b.text()),
            E::Sub(a, b) => format!("({} - {})", a.text(), b.text()),
            E::Mul(a, b) => format!("{} * {}", a.text(), b.text()),
            E::Div(a, b) => format!("{} / (1.5 + sin({}))", a.text(), b.text()),
            E::Neg(a) => format!("(-{})", a.text()),
            E::Sin(a) => format!("sin({})", a.text()),
            E::Cos(a) => format!("cos({})", a.text()),
            E::ExpSin(a) => format!("exp(sin({}))", a.text()),
            E::Atan(a) => format!("atan({})", a.text()),
            E::Tanh(a) => format!("tanh({})", a.text()),
            E::Ln(a) => format!("ln(1 + ({})^2)", a.text()),
            E::Sqrt(a) => format!("sqrt(2 + cos({}))", a.text()),
            E::PowI(a, n) => format!("({})^{n}", a.text()),
            E::PowF(a, p) => format!("(1 + ({})**2)^{p}", a.text()),
            E::Atan2(a, b) => format!("atan2({}, 2 + cos({}))", a.text(), b.text()),
            E::Hypot(a) => format!("hypot({}, 0.5)", a.text()),
            E::Cbrt(a) => format!("cbrt(2 + sin({}))", a.text()),
            E::Pow(a, b) => format!("pow(2 + sin({}), cos({}))", a.text(), b.text()),
            E::Asin(a) => format!("asin(0.5*sin({}))", a.text()),
            E::SinhCosh(a) => format!("sinh(sin({0})) / cosh(cos({0}))", a.text()),
        }
    }

    /// The tree's value at t, computed directly (independent of the parser).
    fn value(&self, t: f64) -> f64 {
        match self {
            E::Var => t,
            E::Const(c) => *c,
            E::Add(a, b) => a.value(t) + b.value(t),
            E::Sub(a, b) => a.value(t) - b.value(t),
            E::Mul(a, b) => a.value(t) * b.value(t),
            E::Div(a, b) => a.value(t) / (1.5 + b.value(t).sin()),
            E::Neg(a) => -a.value(t),
            E::Sin(a) => a.value(t).sin(),
            E::Cos(a) => a.value(t).cos(),
            E::ExpSin(a) => a.value(t).sin().exp(),
            E::Atan(a) => a.value(t).atan(),
            E::Tanh(a) => a.value(t).tanh(),
            E::Ln(a) => (1.0 + a.value(t).powi(2)).ln(),
            E::Sqrt(a) => (2.0 + a.value(t).cos()).sqrt(),
            E::PowI(a, n) => a.value(t).powi(*n),
            E::PowF(a, p) => (1.0 + a.value(t).powi(2)).powf(*p),
            E::Atan2(a, b) => a.value(t).atan2(2.0 + b.value(t).cos()),
            E::Hypot(a) => a.value(t).hypot(0.5),
            E::Cbrt(a) => (2.0 + a.value(t).sin()).cbrt(),
            E::Pow(a, b) => (2.0 + a.value(t).sin()).powf(b.value(t).cos()),
            E::Asin(a) => (0.5 * a.value(t).sin()).asin(),
            E::SinhCosh(a) => a.value(t).sin().sinh() / a.value(t).cos().cosh(),
        }
    }
}

fn tree() -> impl Strategy<Value = E> {
    let leaf = prop_oneof![
        Just(E::Var),
        (-2.0f64..2.0).prop_map(|c| E::Const((c * 100.0).round() / 100.0))
    ];
    leaf.prop_recursive(4, 24, 2, |inner| {
        let b = move || inner.clone().prop_map(Box::new);
        prop_oneof![
            (b(), b()).prop_map(|(a, c)| E::Add(a, c)),
            (b(), b()).prop_map(|(a, c)| E::Sub(a, c)),
            (b(), b()).prop_map(|(a, c)| E::Mul(a, c)),
            (b(), b()).prop_map(|(a, c)| E::Div(a, c)),
            b().prop_map(E::Neg),
            b().prop_map(E::Sin),
            b().prop_map(E::Cos),
            b().prop_map(E::ExpSin),
            b().prop_map(E::Atan),
            b().prop_map(E::Tanh),
            b().prop_map(E::Ln),
            b().prop_map(E::Sqrt),
            (b(), 2i32..=4).prop_map(|(a, n)| E::PowI(a, n)),
            (
                b(),
                prop_oneof![Just(0.5), Just(1.5), Just(-0.75), Just(2.25)]
            )
                .prop_map(|(a, p)| E::PowF(a, p)),
            (b(), b()).prop_map(|(a, c)| E::Atan2(a, c)),
            b().prop_map(E::Hypot),
            b().prop_map(E::Cbrt),
            (b(), b()).prop_map(|(a, c)| E::Pow(a, c)),
            b().prop_map(E::Asin),
            b().prop_map(E::SinhCosh),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn jets_match_finite_differences(e in tree(), t in -1.5f64..1.5) {
        let src = e.text();
        let f = Formula::parse(&src, "t").map_err(|err| TestCaseError::fail(format!("{src}: {err}")))?;
        let j = f.eval(t);
        let scale = 1.0 + j.v.abs() + j.d1.abs() + j.d2.abs() + j.d3.abs();
        prop_assume!(j.is_finite() && scale < 1e4);

        // The parser and the machine against the direct evaluation of the tree.
        let direct = e.value(t);
        prop_assert!((j.v - direct).abs() <= 1e-12 * (1.0 + direct.abs()), "{src}: {} vs {direct}", j.v);
        prop_assert_eq!(f.value(t).to_bits(), j.v.to_bits());

        // f' and f'' against central differences of the value, f''' against central
        // differences of the analytic f''; each Richardson-extrapolated from steps h and
        // h/2 ((4 D(h/2) - D(h)) / 3, truncation error O(h^4)) so that the reference
        // stays accurate where the higher derivatives are large.
        let v = |x: f64| f.value(x);
        let d2 = |x: f64| f.eval(x).d2;
        let c1 = |h: f64| (v(t + h) - v(t - h)) / (2.0 * h);
        let c2 = |h: f64| (v(t + h) - 2.0 * v(t) + v(t - h)) / (h * h);
        let c3 = |h: f64| (d2(t + h) - d2(t - h)) / (2.0 * h);
        let rich = |d: &dyn Fn(f64) -> f64, h: f64| (4.0 * d(h / 2.0) - d(h)) / 3.0;
        let fd1 = rich(&c1, 2e-4);
        prop_assert!((j.d1 - fd1).abs() <= 1e-6 * scale, "{src} at {t}: d1 {} vs FD {fd1}", j.d1);
        let fd2 = rich(&c2, 2e-3);
        prop_assert!((j.d2 - fd2).abs() <= 1e-5 * scale, "{src} at {t}: d2 {} vs FD {fd2}", j.d2);
        let fd3 = rich(&c3, 2e-4);
        prop_assert!((j.d3 - fd3).abs() <= 1e-5 * scale, "{src} at {t}: d3 {} vs FD {fd3}", j.d3);

        // A finite evaluation passes the step-by-step check with the same numbers.
        let c = f.check(t).map_err(|err| TestCaseError::fail(format!("{src}: {err}")))?;
        prop_assert_eq!(c, j);
    }

    #[test]
    fn random_strings_never_panic(s in "[-+*/^(),.0-9a-z eE_]{0,60}", t in -3.0f64..3.0) {
        exercise(&s, t)?;
    }

    #[test]
    fn arbitrary_unicode_never_panics(s in any::<String>(), t in any::<f64>()) {
        exercise(&s, t)?;
    }

    #[test]
    fn mutated_formulas_never_panic(
        base in prop::sample::select(vec![
            "0.2 + 0.1*cos(2*pi*t)", "sqrt(1 - t^2)", "atan2(sin(t), cos(t))",
            "pow(t, 2.5) - ln(t)", "min(abs(t), 1e-3) * hypot(t, 2)", "-t^-2 ** 3",
            "exp(-t^2/2)/sqrt(tau)", "asin(t/2) + acos(t/3) + atanh(t/4)",
        ]),
        edits in prop::collection::vec((0usize..64, 0u8..3, prop::char::range(' ', '~')), 1..6),
        t in -2.0f64..2.0,
    ) {
        let mut chars: Vec<char> = base.chars().collect();
        for (pos, kind, c) in edits {
            let i = pos % (chars.len() + 1);
            match kind {
                0 => chars.insert(i, c),
                1 if i < chars.len() => { chars.remove(i); }
                _ if i < chars.len() => chars[i] = c,
                _ => chars.push(c),
            }
        }
        let s: String = chars.into_iter().collect();
        exercise(&s, t)?;
    }
}

/// 400 cases per property unless `PROPTEST_CASES` asks for more (long runs).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(400)
}

/// Parses `s` and, when it parses, evaluates it; checks the invariants of both.
fn exercise(s: &str, t: f64) -> Result<(), TestCaseError> {
    match Formula::parse(s, "t") {
        Ok(f) => {
            let j = f.eval(t);
            let (a, b) = (f.value(t), j.v);
            prop_assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{s}: {a} vs {b}"
            );
            match f.check(t) {
                Ok(c) => {
                    prop_assert!(c.is_finite());
                    prop_assert_eq!(c, j);
                }
                Err(e) => {
                    prop_assert!(matches!(e, ExprError::Eval { .. }), "{s}: {e}");
                    prop_assert!(!e.to_string().is_empty());
                }
            }
            // check() is at least as strict as eval().
            if !j.is_finite() {
                prop_assert!(
                    f.check(t).is_err(),
                    "{s} at {t}: eval not finite but check passed"
                );
            }
        }
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(!msg.is_empty());
            if let Some(col) = e.column() {
                let n = s.chars().count();
                prop_assert!(col >= 1 && col <= n + 1, "{s}: column {col} of {n}");
            }
            let too_long = matches!(e, ExprError::TooLong { .. });
            prop_assert!(s.chars().count() <= MAX_LEN || too_long, "{}", msg);
        }
    }
    Ok(())
}
