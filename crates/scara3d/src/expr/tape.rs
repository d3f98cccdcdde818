//! The compiled form of a formula: a flat postfix instruction list run by a stack
//! machine over a fixed-size array on the Rust stack (no allocation per evaluation),
//! generic over the number type (plain `f64` for values, [`Jet3`] for derivatives) so
//! that both give bit-identical values (NaN for NaN, whatever its sign bit).

use super::jet::Jet3;
use crate::math::sin_cos;

/// A function of one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Func1 {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Asinh,
    Acosh,
    Atanh,
    Exp,
    Ln,
    Log10,
    Log2,
    Sqrt,
    Cbrt,
    Abs,
}

/// A function of two arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Func2 {
    Atan2,
    Pow,
    Min,
    Max,
    Hypot,
}

/// A function name the parser knows, with its arity.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Builtin {
    One(Func1),
    Two(Func2),
}

/// Every function name, in the order error messages list them.
pub(crate) const BUILTINS: &[(&str, Builtin)] = &[
    ("sin", Builtin::One(Func1::Sin)),
    ("cos", Builtin::One(Func1::Cos)),
    ("tan", Builtin::One(Func1::Tan)),
    ("asin", Builtin::One(Func1::Asin)),
    ("acos", Builtin::One(Func1::Acos)),
    ("atan", Builtin::One(Func1::Atan)),
    ("atan2", Builtin::Two(Func2::Atan2)),
    ("sinh", Builtin::One(Func1::Sinh)),
    ("cosh", Builtin::One(Func1::Cosh)),
    ("tanh", Builtin::One(Func1::Tanh)),
    ("asinh", Builtin::One(Func1::Asinh)),
    ("acosh", Builtin::One(Func1::Acosh)),
    ("atanh", Builtin::One(Func1::Atanh)),
    ("exp", Builtin::One(Func1::Exp)),
    ("ln", Builtin::One(Func1::Ln)),
    ("log", Builtin::One(Func1::Ln)),
    ("log10", Builtin::One(Func1::Log10)),
    ("log2", Builtin::One(Func1::Log2)),
    ("sqrt", Builtin::One(Func1::Sqrt)),
    ("cbrt", Builtin::One(Func1::Cbrt)),
    ("abs", Builtin::One(Func1::Abs)),
    ("pow", Builtin::Two(Func2::Pow)),
    ("min", Builtin::Two(Func2::Min)),
    ("max", Builtin::Two(Func2::Max)),
    ("hypot", Builtin::Two(Func2::Hypot)),
];

impl Func1 {
    /// The name used in messages.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Func1::Sin => "sin",
            Func1::Cos => "cos",
            Func1::Tan => "tan",
            Func1::Asin => "asin",
            Func1::Acos => "acos",
            Func1::Atan => "atan",
            Func1::Sinh => "sinh",
            Func1::Cosh => "cosh",
            Func1::Tanh => "tanh",
            Func1::Asinh => "asinh",
            Func1::Acosh => "acosh",
            Func1::Atanh => "atanh",
            Func1::Exp => "exp",
            Func1::Ln => "ln",
            Func1::Log10 => "log10",
            Func1::Log2 => "log2",
            Func1::Sqrt => "sqrt",
            Func1::Cbrt => "cbrt",
            Func1::Abs => "abs",
        }
    }
}

impl Func2 {
    /// The name used in messages.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Func2::Atan2 => "atan2",
            Func2::Pow => "pow",
            Func2::Min => "min",
            Func2::Max => "max",
            Func2::Hypot => "hypot",
        }
    }
}

/// One instruction of the stack machine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Op {
    /// Push a constant.
    Const(f64),
    /// Push the variable.
    Var,
    /// Negate the top.
    Neg,
    /// top + c.
    AddC(f64),
    /// top - c.
    SubC(f64),
    /// c - top.
    CSub(f64),
    /// top * c.
    MulC(f64),
    /// top / c.
    DivC(f64),
    /// c / top.
    CDiv(f64),
    /// Pop b, pop a, push a + b.
    Add,
    /// Pop b, pop a, push a - b.
    Sub,
    /// Pop b, pop a, push a * b.
    Mul,
    /// Pop b, pop a, push a / b.
    Div,
    /// Raise the top to a constant integer power.
    PowI(i32),
    /// Raise the top to a constant non-integer power.
    PowF(f64),
    /// Apply a function of one argument to the top.
    F1(Func1),
    /// Pop b, pop a, push f(a, b).
    F2(Func2),
}

impl Op {
    /// Change of the stack height.
    pub(crate) fn stack_effect(self) -> isize {
        match self {
            Op::Const(_) | Op::Var => 1,
            Op::Add | Op::Sub | Op::Mul | Op::Div | Op::F2(_) => -1,
            Op::Neg | Op::PowI(_) | Op::PowF(_) | Op::F1(_) => 0,
            Op::AddC(_) | Op::SubC(_) | Op::CSub(_) | Op::MulC(_) | Op::DivC(_) | Op::CDiv(_) => 0,
        }
    }

    /// True for the functions whose derivatives may jump (abs, min, max).
    pub(crate) fn is_non_smooth(self) -> bool {
        matches!(self, Op::F1(Func1::Abs) | Op::F2(Func2::Min | Func2::Max))
    }
}

/// The number types the machine runs on.
pub(crate) trait Scalar: Copy {
    /// The additive identity (stack filler).
    const ZERO: Self;
    /// A constant.
    fn constant(c: f64) -> Self;
    /// The variable at t.
    fn variable(t: f64) -> Self;
    /// Applies an instruction that is not a push.
    fn unary(self, op: Op) -> Self;
    /// Applies a binary instruction.
    fn binary(self, b: Self, op: Op) -> Self;
}

impl Scalar for f64 {
    const ZERO: f64 = 0.0;
    #[inline]
    fn constant(c: f64) -> f64 {
        c
    }
    #[inline]
    fn variable(t: f64) -> f64 {
        t
    }
    #[inline]
    fn unary(self, op: Op) -> f64 {
        let u = self;
        match op {
            Op::Neg => -u,
            Op::AddC(c) => u + c,
            Op::SubC(c) => u - c,
            Op::CSub(c) => c - u,
            Op::MulC(c) => u * c,
            Op::DivC(c) => u / c,
            Op::CDiv(c) => c / u,
            Op::PowI(n) => powi_f64(u, n),
            Op::PowF(p) => u.powf(p),
            Op::F1(f) => match f {
                // The jets' sin and cos (`Jet3::sin`), so that a value alone is the
                // jet's value to the bit.
                Func1::Sin => sin_cos(u).0,
                Func1::Cos => sin_cos(u).1,
                Func1::Tan => u.tan(),
                Func1::Asin => u.asin(),
                Func1::Acos => u.acos(),
                Func1::Atan => u.atan(),
                Func1::Sinh => u.sinh(),
                Func1::Cosh => u.cosh(),
                Func1::Tanh => u.tanh(),
                Func1::Asinh => u.asinh(),
                Func1::Acosh => u.acosh(),
                Func1::Atanh => u.atanh(),
                Func1::Exp => u.exp(),
                Func1::Ln => u.ln(),
                Func1::Log10 => u.log10(),
                Func1::Log2 => u.log2(),
                Func1::Sqrt => u.sqrt(),
                Func1::Cbrt => u.cbrt(),
                Func1::Abs => u.abs(),
            },
            _ => f64::NAN,
        }
    }
    #[inline]
    fn binary(self, b: f64, op: Op) -> f64 {
        let a = self;
        match op {
            Op::Add => a + b,
            Op::Sub => a - b,
            Op::Mul => a * b,
            Op::Div => a / b,
            Op::F2(f) => match f {
                Func2::Atan2 => a.atan2(b),
                Func2::Pow => {
                    if a > 0.0 {
                        a.powf(b)
                    } else {
                        f64::NAN
                    }
                }
                Func2::Min => {
                    if a.is_nan() || b.is_nan() {
                        f64::NAN
                    } else if b < a {
                        b
                    } else {
                        a
                    }
                }
                Func2::Max => {
                    if a.is_nan() || b.is_nan() {
                        f64::NAN
                    } else if b > a {
                        b
                    } else {
                        a
                    }
                }
                Func2::Hypot => a.hypot(b),
            },
            _ => f64::NAN,
        }
    }
}

/// u^n by the same binary exponentiation as [`Jet3::powi`] (bit-identical values).
#[inline]
fn powi_f64(u: f64, n: i32) -> f64 {
    let mut acc = 1.0;
    let mut base = u;
    let mut k = n.unsigned_abs();
    let mut first = true;
    while k > 0 {
        if k & 1 == 1 {
            acc = if first { base } else { acc * base };
            first = false;
        }
        k >>= 1;
        if k > 0 {
            base *= base;
        }
    }
    if n < 0 { 1.0 / acc } else { acc }
}

impl Scalar for Jet3 {
    const ZERO: Jet3 = Jet3::constant(0.0);
    #[inline]
    fn constant(c: f64) -> Jet3 {
        Jet3::constant(c)
    }
    #[inline]
    fn variable(t: f64) -> Jet3 {
        Jet3::variable(t)
    }
    #[inline]
    fn unary(self, op: Op) -> Jet3 {
        let u = self;
        match op {
            Op::Neg => -u,
            Op::AddC(c) => Jet3 { v: u.v + c, ..u },
            Op::SubC(c) => Jet3 { v: u.v - c, ..u },
            Op::CSub(c) => Jet3 {
                v: c - u.v,
                d1: -u.d1,
                d2: -u.d2,
                d3: -u.d3,
            },
            Op::MulC(c) => u.scale(c),
            Op::DivC(c) => Jet3 {
                v: u.v / c,
                d1: u.d1 / c,
                d2: u.d2 / c,
                d3: u.d3 / c,
            },
            Op::CDiv(c) => Jet3::constant(c) / u,
            Op::PowI(n) => u.powi(n),
            Op::PowF(p) => u.powf(p),
            Op::F1(f) => match f {
                Func1::Sin => u.sin(),
                Func1::Cos => u.cos(),
                Func1::Tan => u.tan(),
                Func1::Asin => u.asin(),
                Func1::Acos => u.acos(),
                Func1::Atan => u.atan(),
                Func1::Sinh => u.sinh(),
                Func1::Cosh => u.cosh(),
                Func1::Tanh => u.tanh(),
                Func1::Asinh => u.asinh(),
                Func1::Acosh => u.acosh(),
                Func1::Atanh => u.atanh(),
                Func1::Exp => u.exp(),
                Func1::Ln => u.ln(),
                Func1::Log10 => u.log10(),
                Func1::Log2 => u.log2(),
                Func1::Sqrt => u.sqrt(),
                Func1::Cbrt => u.cbrt(),
                Func1::Abs => u.abs(),
            },
            _ => Jet3::nan(),
        }
    }
    #[inline]
    fn binary(self, b: Jet3, op: Op) -> Jet3 {
        let a = self;
        match op {
            Op::Add => a + b,
            Op::Sub => a - b,
            Op::Mul => a * b,
            Op::Div => a / b,
            Op::F2(f) => match f {
                Func2::Atan2 => a.atan2(b),
                Func2::Pow => a.pow(b),
                Func2::Min => a.min(b),
                Func2::Max => a.max(b),
                Func2::Hypot => a.hypot(b),
            },
            _ => Jet3::nan(),
        }
    }
}

/// Applies one instruction to the stack `st` whose height is `*sp`.
#[inline]
pub(crate) fn step<S: Scalar>(st: &mut [S], sp: &mut usize, op: Op, t: f64) {
    match op {
        Op::Const(c) => {
            st[*sp] = S::constant(c);
            *sp += 1;
        }
        Op::Var => {
            st[*sp] = S::variable(t);
            *sp += 1;
        }
        Op::Add | Op::Sub | Op::Mul | Op::Div | Op::F2(_) => {
            *sp -= 1;
            let b = st[*sp];
            st[*sp - 1] = st[*sp - 1].binary(b, op);
        }
        Op::Neg
        | Op::AddC(_)
        | Op::SubC(_)
        | Op::CSub(_)
        | Op::MulC(_)
        | Op::DivC(_)
        | Op::CDiv(_)
        | Op::PowI(_)
        | Op::PowF(_)
        | Op::F1(_) => {
            st[*sp - 1] = st[*sp - 1].unary(op);
        }
    }
}

/// Runs `ops` on a stack of `N` slots (the caller guarantees the tape needs ≤ N).
///
/// The top of the stack is kept in a local (`top`), the array holds the values below
/// it: unary instructions then never touch memory. Same arithmetic as [`step`], so
/// the results are bit-identical.
#[inline]
pub(crate) fn run<S: Scalar, const N: usize>(ops: &[Op], t: f64) -> S {
    let mut st = [S::ZERO; N];
    // `sp` counts the values below `top`; `top` is valid once something was pushed.
    let mut sp = 0usize;
    let mut top = S::ZERO;
    let mut first = true;
    for &op in ops {
        match op {
            Op::Const(_) | Op::Var => {
                if first {
                    first = false;
                } else {
                    st[sp] = top;
                    sp += 1;
                }
                top = if let Op::Const(c) = op {
                    S::constant(c)
                } else {
                    S::variable(t)
                };
            }
            Op::Add | Op::Sub | Op::Mul | Op::Div | Op::F2(_) => {
                sp -= 1;
                top = st[sp].binary(top, op);
            }
            Op::Neg
            | Op::AddC(_)
            | Op::SubC(_)
            | Op::CSub(_)
            | Op::MulC(_)
            | Op::DivC(_)
            | Op::CDiv(_)
            | Op::PowI(_)
            | Op::PowF(_)
            | Op::F1(_) => {
                top = top.unary(op);
            }
        }
    }
    top
}

/// The largest stack height the tape reaches.
pub(crate) fn max_stack(ops: &[Op]) -> usize {
    let mut h: isize = 0;
    let mut m: isize = 0;
    for &op in ops {
        h += op.stack_effect();
        m = m.max(h);
    }
    m.max(0) as usize
}
