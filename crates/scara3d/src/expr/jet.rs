//! Truncated Taylor arithmetic of order 3 ("jets"): forward-mode automatic
//! differentiation that carries a value and its first three derivatives.
//!
//! A [`Jet3`] `(v, d1, d2, d3)` stands for a function f of one parameter t at a point:
//! `v = f(t)`, `d1 = f'(t)`, `d2 = f''(t)`, `d3 = f'''(t)`. Every operation applies the
//! exact differentiation rule up to order 3, so the derivatives of any composition are
//! exact up to floating-point rounding, with a fixed cost per operation (no symbolic
//! expression is ever built, so nothing can grow).
//!
//! The two rules everything else follows from:
//!
//! - Leibniz (product): for h = f g,
//!   h' = f'g + fg', h'' = f''g + 2f'g' + fg'', h''' = f'''g + 3f''g' + 3f'g'' + fg'''.
//! - Faà di Bruno (composition): for h = g∘f with u = f(t),
//!   h' = g'(u) f', h'' = g''(u) f'² + g'(u) f'',
//!   h''' = g'''(u) f'³ + 3 g''(u) f' f'' + g'(u) f'''.
//!
//! Each elementary function therefore only supplies g(u), g'(u), g''(u), g'''(u); the
//! method doc comments state them.

use crate::math::sin_cos;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A value and its first three derivatives with respect to one parameter t:
/// `v = f(t)`, `d1 = f'(t)`, `d2 = f''(t)`, `d3 = f'''(t)` (units: those of f per
/// unit of t to the power 0, 1, 2, 3).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jet3 {
    /// f(t).
    pub v: f64,
    /// f'(t).
    pub d1: f64,
    /// f''(t).
    pub d2: f64,
    /// f'''(t).
    pub d3: f64,
}

impl Jet3 {
    /// A jet from its four components.
    #[must_use]
    #[inline]
    pub const fn new(v: f64, d1: f64, d2: f64, d3: f64) -> Jet3 {
        Jet3 { v, d1, d2, d3 }
    }

    /// A constant c: `(c, 0, 0, 0)`.
    #[must_use]
    #[inline]
    pub const fn constant(c: f64) -> Jet3 {
        Jet3 {
            v: c,
            d1: 0.0,
            d2: 0.0,
            d3: 0.0,
        }
    }

    /// The independent variable itself at t: `(t, 1, 0, 0)`.
    #[must_use]
    #[inline]
    pub const fn variable(t: f64) -> Jet3 {
        Jet3 {
            v: t,
            d1: 1.0,
            d2: 0.0,
            d3: 0.0,
        }
    }

    /// True when all four components are finite.
    #[must_use]
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.v.is_finite() && self.d1.is_finite() && self.d2.is_finite() && self.d3.is_finite()
    }

    /// A jet with every component NaN.
    #[must_use]
    #[inline]
    pub const fn nan() -> Jet3 {
        Jet3 {
            v: f64::NAN,
            d1: f64::NAN,
            d2: f64::NAN,
            d3: f64::NAN,
        }
    }

    /// Faà di Bruno to order 3: the jet of g∘f given g(u), g'(u), g''(u), g'''(u) at
    /// u = f(t) (`g = [g, g', g'', g''']`):
    /// (g∘f) = g, (g∘f)' = g'f', (g∘f)'' = g''f'² + g'f'',
    /// (g∘f)''' = g'''f'³ + 3g''f'f'' + g'f'''.
    #[must_use]
    #[inline]
    pub fn compose(self, g: [f64; 4]) -> Jet3 {
        let (f1, f2, f3) = (self.d1, self.d2, self.d3);
        Jet3 {
            v: g[0],
            d1: g[1] * f1,
            d2: g[2] * f1 * f1 + g[1] * f2,
            d3: g[3] * f1 * f1 * f1 + 3.0 * g[2] * f1 * f2 + g[1] * f3,
        }
    }

    /// Multiplies every component by the constant `k`.
    #[must_use]
    #[inline]
    pub fn scale(self, k: f64) -> Jet3 {
        Jet3 {
            v: self.v * k,
            d1: self.d1 * k,
            d2: self.d2 * k,
            d3: self.d3 * k,
        }
    }

    /// f²: Leibniz with g = f, i.e. (2ff', 2f'² + 2ff'', 6f'f'' + 2ff''').
    #[must_use]
    #[inline]
    pub fn square(self) -> Jet3 {
        self * self
    }

    /// fⁿ for an integer n, exact, by binary exponentiation with the product rule
    /// (n < 0 takes the reciprocal of f^|n| by the quotient rule). f⁰ = 1, also at f = 0.
    #[must_use]
    pub fn powi(self, n: i32) -> Jet3 {
        let mut acc = Jet3::constant(1.0);
        let mut base = self;
        let mut k = n.unsigned_abs();
        let mut first = true;
        while k > 0 {
            if k & 1 == 1 {
                acc = if first { base } else { acc * base };
                first = false;
            }
            k >>= 1;
            if k > 0 {
                base = base * base;
            }
        }
        if n < 0 {
            Jet3::constant(1.0) / acc
        } else {
            acc
        }
    }

    /// f^p for a constant real p: g(u) = u^p, g' = p u^(p-1), g'' = p(p-1) u^(p-2),
    /// g''' = p(p-1)(p-2) u^(p-3). Defined for f > 0 (and at f = 0 where these are
    /// finite); NaN for f < 0 unless p is an integer (use [`Jet3::powi`] for those).
    #[must_use]
    pub fn powf(self, p: f64) -> Jet3 {
        let u = self.v;
        let g = [
            u.powf(p),
            p * u.powf(p - 1.0),
            p * (p - 1.0) * u.powf(p - 2.0),
            p * (p - 1.0) * (p - 2.0) * u.powf(p - 3.0),
        ];
        self.compose(g)
    }

    /// f^g for a variable exponent: exp(g ln f), so f > 0 is required (NaN otherwise).
    /// With w = g ln f and P = f^g: P' = P w', P'' = P (w'² + w''),
    /// P''' = P (w'³ + 3w'w'' + w''').
    #[must_use]
    pub fn pow(self, g: Jet3) -> Jet3 {
        if self.v.is_nan() || self.v <= 0.0 {
            return Jet3::nan();
        }
        let w = g * self.ln();
        let p = self.v.powf(g.v);
        w.compose_exp_with_value(p)
    }

    /// exp∘w with the value taken as `p` (= exp(w.v), given more accurately).
    #[inline]
    fn compose_exp_with_value(self, p: f64) -> Jet3 {
        self.compose([p, p, p, p])
    }

    /// sin: g = sin u, g' = cos u, g'' = -sin u, g''' = -cos u.
    #[must_use]
    pub fn sin(self) -> Jet3 {
        let (s, c) = sin_cos(self.v);
        self.compose([s, c, -s, -c])
    }

    /// cos: g = cos u, g' = -sin u, g'' = -cos u, g''' = sin u.
    #[must_use]
    pub fn cos(self) -> Jet3 {
        let (s, c) = sin_cos(self.v);
        self.compose([c, -s, -c, s])
    }

    /// tan: with T = tan u, g' = 1 + T², g'' = 2T(1 + T²), g''' = 2(1 + T²)(1 + 3T²).
    #[must_use]
    pub fn tan(self) -> Jet3 {
        let t = self.v.tan();
        let s = 1.0 + t * t;
        self.compose([t, s, 2.0 * t * s, 2.0 * s * (1.0 + 3.0 * t * t)])
    }

    /// asin (domain [-1, 1], derivatives infinite at ±1): with q = 1 - u²,
    /// g' = q^(-1/2), g'' = u q^(-3/2), g''' = (1 + 2u²) q^(-5/2).
    #[must_use]
    pub fn asin(self) -> Jet3 {
        let u = self.v;
        let q = 1.0 - u * u;
        let r = 1.0 / q.sqrt();
        let r3 = r * r * r;
        self.compose([u.asin(), r, u * r3, (1.0 + 2.0 * u * u) * r3 * r * r])
    }

    /// acos (domain [-1, 1]): g = acos u and g', g'', g''' the negatives of asin's.
    #[must_use]
    pub fn acos(self) -> Jet3 {
        let u = self.v;
        let q = 1.0 - u * u;
        let r = 1.0 / q.sqrt();
        let r3 = r * r * r;
        self.compose([u.acos(), -r, -u * r3, -(1.0 + 2.0 * u * u) * r3 * r * r])
    }

    /// atan: with q = 1 + u², g' = 1/q, g'' = -2u/q², g''' = (6u² - 2)/q³.
    #[must_use]
    pub fn atan(self) -> Jet3 {
        let u = self.v;
        self.compose(atan_derivs(u, u.atan()))
    }

    /// sinh: g = sinh u, g' = cosh u, g'' = sinh u, g''' = cosh u.
    #[must_use]
    pub fn sinh(self) -> Jet3 {
        let (s, c) = (self.v.sinh(), self.v.cosh());
        self.compose([s, c, s, c])
    }

    /// cosh: g = cosh u, g' = sinh u, g'' = cosh u, g''' = sinh u.
    #[must_use]
    pub fn cosh(self) -> Jet3 {
        let (s, c) = (self.v.sinh(), self.v.cosh());
        self.compose([c, s, c, s])
    }

    /// tanh: with T = tanh u, g' = 1 - T², g'' = -2T(1 - T²), g''' = (1 - T²)(6T² - 2).
    #[must_use]
    pub fn tanh(self) -> Jet3 {
        let t = self.v.tanh();
        let s = 1.0 - t * t;
        self.compose([t, s, -2.0 * t * s, s * (6.0 * t * t - 2.0)])
    }

    /// asinh: with q = 1 + u², g' = q^(-1/2), g'' = -u q^(-3/2), g''' = (2u² - 1) q^(-5/2).
    #[must_use]
    pub fn asinh(self) -> Jet3 {
        let u = self.v;
        let r = 1.0 / (1.0 + u * u).sqrt();
        let r3 = r * r * r;
        self.compose([u.asinh(), r, -u * r3, (2.0 * u * u - 1.0) * r3 * r * r])
    }

    /// acosh (domain [1, ∞), derivatives infinite at 1): with q = u² - 1,
    /// g' = q^(-1/2), g'' = -u q^(-3/2), g''' = (2u² + 1) q^(-5/2).
    #[must_use]
    pub fn acosh(self) -> Jet3 {
        let u = self.v;
        let r = 1.0 / (u * u - 1.0).sqrt();
        let r3 = r * r * r;
        self.compose([u.acosh(), r, -u * r3, (2.0 * u * u + 1.0) * r3 * r * r])
    }

    /// atanh (domain (-1, 1)): with q = 1 - u², g' = 1/q, g'' = 2u/q², g''' = (2 + 6u²)/q³.
    #[must_use]
    pub fn atanh(self) -> Jet3 {
        let u = self.v;
        let r = 1.0 / (1.0 - u * u);
        self.compose([
            u.atanh(),
            r,
            2.0 * u * r * r,
            (2.0 + 6.0 * u * u) * r * r * r,
        ])
    }

    /// exp: g = g' = g'' = g''' = e^u.
    #[must_use]
    pub fn exp(self) -> Jet3 {
        let e = self.v.exp();
        self.compose([e, e, e, e])
    }

    /// Natural logarithm (domain u > 0): g' = 1/u, g'' = -1/u², g''' = 2/u³.
    #[must_use]
    pub fn ln(self) -> Jet3 {
        let u = self.v;
        if u.is_nan() || u <= 0.0 {
            // ln of 0 is -inf and of a negative NaN; the derivatives are meaningless.
            return Jet3 {
                v: u.ln(),
                d1: f64::NAN,
                d2: f64::NAN,
                d3: f64::NAN,
            };
        }
        let r = 1.0 / u;
        self.compose([u.ln(), r, -r * r, 2.0 * r * r * r])
    }

    /// Base-10 logarithm: ln(u) / ln(10) (domain u > 0).
    #[must_use]
    pub fn log10(self) -> Jet3 {
        let mut j = self.ln().scale(std::f64::consts::LOG10_E);
        j.v = self.v.log10();
        j
    }

    /// Base-2 logarithm: ln(u) / ln(2) (domain u > 0).
    #[must_use]
    pub fn log2(self) -> Jet3 {
        let mut j = self.ln().scale(std::f64::consts::LOG2_E);
        j.v = self.v.log2();
        j
    }

    /// Square root (domain u ≥ 0; the derivatives are infinite at 0): with s = √u,
    /// g' = 1/(2s), g'' = -1/(4s³), g''' = 3/(8s⁵).
    #[must_use]
    pub fn sqrt(self) -> Jet3 {
        let s = self.v.sqrt();
        let r = 1.0 / s;
        let r3 = r * r * r;
        self.compose([s, 0.5 * r, -0.25 * r3, 0.375 * r3 * r * r])
    }

    /// Cube root (all reals; the derivatives are infinite at 0): with c = ∛u,
    /// g' = 1/(3c²), g'' = -2/(9c⁵), g''' = 10/(27c⁸).
    #[must_use]
    pub fn cbrt(self) -> Jet3 {
        let c = self.v.cbrt();
        let r = 1.0 / c;
        let r2 = r * r;
        let r5 = r2 * r2 * r;
        self.compose([c, r2 / 3.0, -2.0 / 9.0 * r5, 10.0 / 27.0 * r5 * r2 * r])
    }

    /// |f|, with the derivatives FROM THE RIGHT (t → t⁺, the direction of travel): the
    /// jet times the sign of its first non-zero component (v, then f', f'', f'''), so
    /// at a zero of f the result is the one-sided Taylor jet of |f| for increasing t.
    #[must_use]
    pub fn abs(self) -> Jet3 {
        let s = self.right_sign();
        let mut j = self.scale(s);
        j.v = self.v.abs();
        j
    }

    /// Sign (+1 or -1) of the first non-zero component; +1 if all are zero; NaN if v is.
    #[inline]
    fn right_sign(&self) -> f64 {
        if self.v.is_nan() {
            return f64::NAN;
        }
        for c in [self.v, self.d1, self.d2, self.d3] {
            if c > 0.0 {
                return 1.0;
            }
            if c < 0.0 {
                return -1.0;
            }
        }
        1.0
    }

    /// The smaller of two jets. Where the values tie, the one that is smaller just to
    /// the right (t → t⁺: compared by f', then f'', then f''') is taken, so the
    /// derivatives are the right-hand ones. NaN if either value is NaN.
    #[must_use]
    pub fn min(self, other: Jet3) -> Jet3 {
        match self.cmp_right(&other) {
            None => Jet3::nan(),
            Some(std::cmp::Ordering::Greater) => other,
            Some(_) => self,
        }
    }

    /// The larger of two jets, ties broken to the right as in [`Jet3::min`].
    #[must_use]
    pub fn max(self, other: Jet3) -> Jet3 {
        match self.cmp_right(&other) {
            None => Jet3::nan(),
            Some(std::cmp::Ordering::Less) => other,
            Some(_) => self,
        }
    }

    /// Lexicographic comparison (v, d1, d2, d3); None if a value is NaN.
    fn cmp_right(&self, other: &Jet3) -> Option<std::cmp::Ordering> {
        if self.v.is_nan() || other.v.is_nan() {
            return None;
        }
        let a = [self.v, self.d1, self.d2, self.d3];
        let b = [other.v, other.d1, other.d2, other.d3];
        for (x, y) in a.iter().zip(b.iter()) {
            match x.partial_cmp(y) {
                Some(std::cmp::Ordering::Equal) => {}
                Some(o) => return Some(o),
                None => return Some(std::cmp::Ordering::Equal),
            }
        }
        Some(std::cmp::Ordering::Equal)
    }

    /// atan2(self, x) = the angle of the point (x, self) in (-π, π], self being y.
    /// Where |x| ≥ |y| the derivatives are those of atan(y/x), else those of
    /// -atan(x/y) (the two differ by a constant), which keeps the ratio in [-1, 1].
    /// Undefined (NaN derivatives) at (0, 0).
    #[must_use]
    pub fn atan2(self, x: Jet3) -> Jet3 {
        let y = self;
        let angle = y.v.atan2(x.v);
        if x.v.abs() >= y.v.abs() {
            let r = y / x;
            r.compose(atan_derivs(r.v, angle))
        } else {
            let r = x / y;
            let g = atan_derivs(r.v, angle);
            r.compose([angle, -g[1], -g[2], -g[3]])
        }
    }

    /// √(a² + b²) without overflow in the value. Differentiating h² = a² + b²:
    /// h' = (aa' + bb')/h, h'' = (a'² + aa'' + b'² + bb'' - h'²)/h,
    /// h''' = (aa''' + 3a'a'' + bb''' + 3b'b'' - 3h'h'')/h. Undefined derivatives at (0, 0).
    #[must_use]
    pub fn hypot(self, b: Jet3) -> Jet3 {
        let a = self;
        let h = a.v.hypot(b.v);
        let h1 = (a.v * a.d1 + b.v * b.d1) / h;
        let h2 = (a.d1 * a.d1 + a.v * a.d2 + b.d1 * b.d1 + b.v * b.d2 - h1 * h1) / h;
        let h3 =
            (a.v * a.d3 + 3.0 * a.d1 * a.d2 + b.v * b.d3 + 3.0 * b.d1 * b.d2 - 3.0 * h1 * h2) / h;
        Jet3 {
            v: h,
            d1: h1,
            d2: h2,
            d3: h3,
        }
    }
}

/// atan's [g, g', g'', g'''] at u, with the value given (so atan2 can pass its angle).
#[inline]
fn atan_derivs(u: f64, value: f64) -> [f64; 4] {
    let r = 1.0 / (1.0 + u * u);
    [value, r, -2.0 * u * r * r, (6.0 * u * u - 2.0) * r * r * r]
}

impl Add for Jet3 {
    type Output = Jet3;
    /// Sum, component by component.
    #[inline]
    fn add(self, o: Jet3) -> Jet3 {
        Jet3 {
            v: self.v + o.v,
            d1: self.d1 + o.d1,
            d2: self.d2 + o.d2,
            d3: self.d3 + o.d3,
        }
    }
}

impl Sub for Jet3 {
    type Output = Jet3;
    /// Difference, component by component.
    #[inline]
    fn sub(self, o: Jet3) -> Jet3 {
        Jet3 {
            v: self.v - o.v,
            d1: self.d1 - o.d1,
            d2: self.d2 - o.d2,
            d3: self.d3 - o.d3,
        }
    }
}

impl Neg for Jet3 {
    type Output = Jet3;
    /// Negation, component by component.
    #[inline]
    fn neg(self) -> Jet3 {
        Jet3 {
            v: -self.v,
            d1: -self.d1,
            d2: -self.d2,
            d3: -self.d3,
        }
    }
}

impl Mul for Jet3 {
    type Output = Jet3;
    /// Leibniz: (fg)' = f'g + fg', (fg)'' = f''g + 2f'g' + fg'',
    /// (fg)''' = f'''g + 3f''g' + 3f'g'' + fg'''.
    #[inline]
    fn mul(self, o: Jet3) -> Jet3 {
        let (a, b) = (self, o);
        Jet3 {
            v: a.v * b.v,
            d1: a.d1 * b.v + a.v * b.d1,
            d2: a.d2 * b.v + 2.0 * a.d1 * b.d1 + a.v * b.d2,
            d3: a.d3 * b.v + 3.0 * a.d2 * b.d1 + 3.0 * a.d1 * b.d2 + a.v * b.d3,
        }
    }
}

impl Div for Jet3 {
    type Output = Jet3;
    /// Quotient h = f/g from Leibniz applied to f = h g and solved for h's derivatives:
    /// h' = (f' - h g')/g, h'' = (f'' - 2h'g' - h g'')/g,
    /// h''' = (f''' - 3h''g' - 3h'g'' - h g''')/g.
    #[inline]
    fn div(self, o: Jet3) -> Jet3 {
        let (f, g) = (self, o);
        let r = 1.0 / g.v;
        let h0 = f.v / g.v;
        let h1 = (f.d1 - h0 * g.d1) * r;
        let h2 = (f.d2 - 2.0 * h1 * g.d1 - h0 * g.d2) * r;
        let h3 = (f.d3 - 3.0 * h2 * g.d1 - 3.0 * h1 * g.d2 - h0 * g.d3) * r;
        Jet3 {
            v: h0,
            d1: h1,
            d2: h2,
            d3: h3,
        }
    }
}
