//! User formulas in one variable with exact first to third derivatives.
//!
//! A [`Formula`] is parsed once ([`Formula::parse`]) into a flat postfix instruction
//! list, then evaluated any number of times in truncated Taylor arithmetic of order 3
//! ([`Jet3`], forward-mode automatic differentiation): [`Formula::eval`] returns f(t),
//! f'(t), f''(t), f'''(t), exact up to floating-point rounding. There is no symbolic
//! differentiation, so there is no expression swell: the cost of a derivative is a
//! fixed small multiple of the cost of the value, whatever the formula (issue 7's
//! "differentiation whose result would blow up in size" cannot happen). Evaluation
//! never allocates: the machine's stack is an array on the Rust stack, sized when the
//! formula is compiled.
//!
//! # Syntax
//! - Numbers `2`, `0.5`, `.5`, `1.`, `1e-3`, `2.5E+4`; the variable (its name is given
//!   to the parser, normally `t`); constants `pi`, `e`, `tau` (= 2π).
//! - `+ - * /`, `^` or `**` for powers (right-associative: `2^3^2` = 512), unary `-`
//!   and `+` (binding looser than `^`: `-2^2` = -4), parentheses. No implicit
//!   multiplication: write `2*t`.
//! - Functions: `sin cos tan asin acos atan atan2(y, x) sinh cosh tanh asinh acosh
//!   atanh exp ln log` (natural) `log10 log2 sqrt cbrt abs pow(a, b) min(a, b)
//!   max(a, b) hypot(a, b)`. Angles in radians.
//!
//! # Semantics
//! - Integer constant powers (`t^2`, `t^-1`, `pow(t, 3)`) are exact repeated
//!   multiplication (binary exponentiation) and valid for every base (`0^0` = 1).
//!   Other constant powers (`t^1.5`) use the power rule and need a base ≥ 0; a
//!   variable exponent (`2^t`, `t^t`) is exp(b ln a) and needs a base > 0.
//! - `abs`, `min` and `max` are not differentiable where their argument changes sign
//!   or their arguments cross. There they give the derivatives FROM THE RIGHT (as t
//!   increases, the direction of travel): `abs(f)` is f times the sign of the first
//!   non-zero of f, f', f'', f'''; `min`/`max` break a tie in value by comparing f',
//!   then f'', then f'''. [`Formula::is_smooth`] is false for formulas that use them.
//! - `atan2(y, x)` is the angle of (x, y) in (-π, π], undefined (NaN derivatives) at
//!   (0, 0). `hypot(a, b)` = √(a² + b²) without overflow.
//! - Constant sub-expressions are folded when compiled (`2*pi` becomes one constant).
//!
//! # Errors and limits
//! Parse errors carry the 1-based column and an excerpt with a caret. Formulas longer
//! than [`MAX_LEN`] characters, nested deeper than [`MAX_DEPTH`] levels, or compiling
//! to more than [`MAX_INSTRUCTIONS`] instructions are refused before any work. Where a
//! formula is undefined (`sqrt(t - 1)` at t = 0) [`Formula::eval`] returns NaN or ±∞
//! components; [`Formula::check`] evaluates again step by step and names the failing
//! operation and its argument ("sqrt of a negative number (-1) at t = 0").

mod error;
mod jet;
mod kinks;
mod parse;
mod tape;

pub use error::ExprError;
pub use jet::Jet3;

use tape::{Func1, Func2, Op};

/// The longest formula accepted, characters.
pub const MAX_LEN: usize = 4096;
/// The deepest nesting accepted: each parenthesis, function call, unary sign and
/// power exponent opens one level.
pub const MAX_DEPTH: usize = 64;
/// The most instructions a compiled formula may have.
pub const MAX_INSTRUCTIONS: usize = 4096;
/// The most evaluation-stack slots a compiled formula may need.
pub const MAX_STACK: usize = 512;

/// The names of every function a formula may call.
#[must_use]
pub fn function_names() -> Vec<&'static str> {
    tape::BUILTINS.iter().map(|(n, _)| *n).collect()
}

/// A compiled formula f(t) in one variable.
///
/// Evaluate with [`Formula::eval`] (value and three exact derivatives),
/// [`Formula::value`] (value only, bit-identical to `eval(t).v`, or both NaN) or
/// [`Formula::check`] (slow, explains a non-finite result). `Send + Sync`; evaluation
/// takes `&self` and never allocates.
#[derive(Clone, Debug)]
pub struct Formula {
    src: String,
    var: String,
    ops: Vec<Op>,
    stack: usize,
    smooth: bool,
}

impl Formula {
    /// Parses and compiles `src`, a formula in the variable named `var` (letters,
    /// digits and `_`, starting with a letter, not a constant or function name).
    ///
    /// # Errors
    /// [`ExprError`] for an empty formula, a syntax error (with its column), an
    /// unknown variable or function, a wrong argument count, a bad `var`, or a formula
    /// over the limits [`MAX_LEN`], [`MAX_DEPTH`], [`MAX_INSTRUCTIONS`], [`MAX_STACK`].
    pub fn parse(src: &str, var: &str) -> Result<Formula, ExprError> {
        let parsed = parse::parse(src, var)?;
        let ops = parsed.ops;
        let stack = tape::max_stack(&ops);
        if stack > MAX_STACK {
            return Err(ExprError::TooComplex {
                what: "evaluation-stack slots",
                count: stack,
                max: MAX_STACK,
            });
        }
        let smooth = !ops.iter().any(|op| op.is_non_smooth());
        Ok(Formula {
            src: src.to_string(),
            var: var.to_string(),
            ops,
            stack,
            smooth,
        })
    }

    /// The formula as written.
    #[must_use]
    pub fn source(&self) -> &str {
        &self.src
    }

    /// The variable's name.
    #[must_use]
    pub fn variable(&self) -> &str {
        &self.var
    }

    /// False when the formula uses `abs`, `min` or `max`, whose derivatives may jump
    /// (see the module docs); true otherwise (analytic wherever it is finite).
    #[must_use]
    pub fn is_smooth(&self) -> bool {
        self.smooth
    }

    /// True when the formula does not depend on its variable (it folded to a constant).
    #[must_use]
    pub fn is_constant(&self) -> bool {
        !self.ops.contains(&Op::Var)
    }

    /// The number of compiled instructions.
    #[must_use]
    pub fn instruction_count(&self) -> usize {
        self.ops.len()
    }

    /// f(t), f'(t), f''(t), f'''(t) at `t`, exact up to rounding. Non-finite
    /// components (NaN, ±∞) where the formula or a derivative is undefined; see
    /// [`Formula::check`] for why. Never allocates.
    #[must_use]
    pub fn eval(&self, t: f64) -> Jet3 {
        self.run::<Jet3>(t)
    }

    /// f(t) only: bit-identical to `self.eval(t).v` (or both NaN), cheaper. Never allocates.
    #[must_use]
    pub fn value(&self, t: f64) -> f64 {
        self.run::<f64>(t)
    }

    fn run<S: tape::Scalar>(&self, t: f64) -> S {
        let ops = &self.ops;
        match self.stack {
            0..=8 => tape::run::<S, 8>(ops, t),
            9..=32 => tape::run::<S, 32>(ops, t),
            33..=128 => tape::run::<S, 128>(ops, t),
            _ => tape::run::<S, MAX_STACK>(ops, t),
        }
    }

    /// Evaluates like [`Formula::eval`], but step by step, and fails at the first
    /// operation whose result (value or a derivative) is not finite although its
    /// arguments were. Slow path (allocates); for error messages.
    ///
    /// Stricter than `eval`: `min(1/t, 2)` at t = 0 is finite under `eval` (the
    /// infinite branch is not taken) but refused here (division by zero).
    ///
    /// # Errors
    /// [`ExprError::Eval`] naming the operation and its argument, e.g. "sqrt of a
    /// negative number (-0.25) at t = 0.5", "division by zero at t = 0", "ln of a
    /// non-positive number (0) at t = 1", or "t is not finite (NaN)".
    pub fn check(&self, t: f64) -> Result<Jet3, ExprError> {
        let fail = |message: String| ExprError::Eval {
            message,
            var: self.var.clone(),
            at: t,
        };
        if !t.is_finite() {
            return Err(fail(format!("{} is not finite ({t})", self.var)));
        }
        let mut st: Vec<Jet3> = vec![Jet3::default(); self.stack.max(1)];
        let mut sp = 0usize;
        for &op in &self.ops {
            let (a, b) = match op.stack_effect() {
                -1 => (st[sp - 2], Some(st[sp - 1])),
                0 => (st[sp - 1], None),
                _ => (Jet3::default(), None),
            };
            tape::step(&mut st, &mut sp, op, t);
            let r = st[sp - 1];
            let args_finite = a.is_finite() && b.is_none_or(|b| b.is_finite());
            if !r.is_finite() && args_finite {
                return Err(fail(explain(op, a, b, r)));
            }
        }
        Ok(st[0])
    }
}

/// A number in a message: plain decimals for ordinary magnitudes, scientific notation
/// (`1e300`) for very large or small ones.
#[derive(Clone, Copy)]
pub(crate) struct Num(pub(crate) f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&v.abs()) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// Says in words why `op` applied to `a` (and `b`) gave the non-finite `r`.
fn explain(op: Op, a: Jet3, b: Option<Jet3>, r: Jet3) -> String {
    let (xv, yv) = (a.v, b.map_or(f64::NAN, |b| b.v));
    let (x, y) = (Num(xv), Num(yv));
    let deriv_only = r.v.is_finite();
    let overflow = |what: String| {
        if deriv_only {
            format!("a derivative of {what} overflowed")
        } else {
            format!("{what} overflowed")
        }
    };
    match op {
        Op::Const(_) | Op::Var => "a constant is not finite".to_string(),
        Op::Neg => overflow("a negation".to_string()),
        Op::AddC(c) => overflow(format!("the sum {x} + {}", Num(c))),
        Op::SubC(c) => overflow(format!("the difference {x} - {}", Num(c))),
        Op::CSub(c) => overflow(format!("the difference {} - {x}", Num(c))),
        Op::MulC(c) => overflow(format!("the product {x} * {}", Num(c))),
        Op::DivC(0.0) => "division by zero".to_string(),
        Op::DivC(c) => overflow(format!("the quotient {x} / {}", Num(c))),
        Op::CDiv(_) if xv == 0.0 => "division by zero".to_string(),
        Op::CDiv(c) => overflow(format!("the quotient {} / {x}", Num(c))),
        Op::Add => overflow(format!("the sum {x} + {y}")),
        Op::Sub => overflow(format!("the difference {x} - {y}")),
        Op::Mul => overflow(format!("the product {x} * {y}")),
        Op::Div if yv == 0.0 => "division by zero".to_string(),
        Op::Div => overflow(format!("the quotient {x} / {y}")),
        Op::PowI(n) if n < 0 && xv == 0.0 => {
            format!("division by zero (0 raised to the power {n})")
        }
        Op::PowI(n) => overflow(format!("{x}^{n}")),
        Op::PowF(p) if xv < 0.0 => {
            format!(
                "a non-integer power ({}) of a negative number ({x})",
                Num(p)
            )
        }
        Op::PowF(p) if xv == 0.0 => {
            format!("the power {} of 0: a derivative is infinite there", Num(p))
        }
        Op::PowF(p) => overflow(format!("{x}^{}", Num(p))),
        Op::F1(f) => explain_f1(f, xv, deriv_only),
        Op::F2(f) => match f {
            Func2::Atan2 if xv == 0.0 && yv == 0.0 => "atan2(0, 0) is undefined".to_string(),
            Func2::Hypot if xv == 0.0 && yv == 0.0 => {
                "hypot(0, 0): its derivative is undefined".to_string()
            }
            Func2::Pow if xv <= 0.0 => {
                format!("a power with a variable exponent needs a positive base (the base is {x})")
            }
            _ => overflow(format!("{}({x}, {y})", f.name())),
        },
    }
}

fn explain_f1(f: Func1, xv: f64, deriv_only: bool) -> String {
    let name = f.name();
    let x = Num(xv);
    let infinite_derivative =
        |at: &str| format!("{name} at {at}: its derivative is infinite there");
    match f {
        Func1::Sqrt if xv < 0.0 => format!("sqrt of a negative number ({x})"),
        Func1::Sqrt | Func1::Cbrt if xv == 0.0 => infinite_derivative("0"),
        Func1::Ln | Func1::Log10 | Func1::Log2 if xv <= 0.0 => {
            format!("{name} of a non-positive number ({x})")
        }
        Func1::Asin | Func1::Acos if xv.abs() > 1.0 => {
            format!("{name} of a number outside [-1, 1] ({x})")
        }
        Func1::Asin | Func1::Acos if xv.abs() == 1.0 => infinite_derivative(&x.to_string()),
        Func1::Acosh if xv < 1.0 => format!("acosh of a number below 1 ({x})"),
        Func1::Acosh if xv == 1.0 => infinite_derivative("1"),
        Func1::Atanh if xv.abs() > 1.0 => format!("atanh of a number outside (-1, 1) ({x})"),
        Func1::Atanh if xv.abs() == 1.0 => format!("atanh of {x} is infinite"),
        Func1::Tan => format!("tan near a pole (argument {x})"),
        _ if deriv_only => format!("a derivative of {name}({x}) overflowed"),
        _ => format!("{name}({x}) overflowed"),
    }
}

#[cfg(test)]
mod tests;
