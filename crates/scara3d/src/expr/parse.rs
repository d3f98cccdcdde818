//! Tokenizer and recursive-descent parser. The parser emits the postfix tape
//! directly (no syntax tree), folding constant sub-expressions as it goes.
//!
//! Grammar (lowest precedence first):
//!
//! ```text
//! expr    := term (('+' | '-') term)*            left-associative
//! term    := unary (('*' | '/') unary)*          left-associative
//! unary   := ('+' | '-') unary | power
//! power   := primary (('^' | '**') unary)?       right-associative: 2^3^2 = 2^9
//! primary := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
//! ```
//!
//! so `-2^2 = -4`, `2^-1 = 0.5`, `1-2-3 = -4`, `2*3^2 = 18`.

use super::error::{ExprError, make_snippet};
use super::tape::{BUILTINS, Builtin, Func2, Op, Scalar};
use super::{MAX_DEPTH, MAX_INSTRUCTIONS, MAX_LEN};

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    End,
}

#[derive(Clone, Debug)]
struct Token {
    tok: Tok,
    /// 1-based column of the first character.
    col: usize,
    /// The characters as written (for messages).
    text: String,
}

/// The parse result: the postfix tape.
pub(crate) struct Parsed {
    pub(crate) ops: Vec<Op>,
}

/// Checks the limits, tokenizes and parses `src` in the variable `var`.
pub(crate) fn parse(src: &str, var: &str) -> Result<Parsed, ExprError> {
    check_var_name(var)?;
    // Cheap length check first: a UTF-8 char is at most 4 bytes.
    if src.len() > 4 * MAX_LEN {
        return Err(ExprError::TooLong {
            len: src.chars().count(),
            max: MAX_LEN,
        });
    }
    let chars: Vec<char> = src.chars().collect();
    if chars.len() > MAX_LEN {
        return Err(ExprError::TooLong {
            len: chars.len(),
            max: MAX_LEN,
        });
    }
    if chars.iter().all(|c| c.is_whitespace()) {
        return Err(ExprError::Empty);
    }
    let tokens = tokenize(&chars)?;
    let mut p = Parser {
        tokens,
        pos: 0,
        chars: &chars,
        var,
        depth: 0,
        ops: Vec::new(),
    };
    p.expr()?;
    let t = p.peek().clone();
    if t.tok != Tok::End {
        return Err(p.unexpected_after_operand(&t));
    }
    if p.ops.len() > MAX_INSTRUCTIONS {
        return Err(ExprError::TooComplex {
            what: "instructions",
            count: p.ops.len(),
            max: MAX_INSTRUCTIONS,
        });
    }
    Ok(Parsed { ops: p.ops })
}

fn is_name_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_'
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

fn constant_value(name: &str) -> Option<f64> {
    match name {
        "pi" => Some(std::f64::consts::PI),
        "e" => Some(std::f64::consts::E),
        "tau" => Some(std::f64::consts::TAU),
        _ => None,
    }
}

fn builtin(name: &str) -> Option<(&'static str, Builtin)> {
    BUILTINS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, b)| (*n, *b))
}

fn check_var_name(var: &str) -> Result<(), ExprError> {
    let mut it = var.chars();
    let ok = match it.next() {
        Some(c) if c.is_ascii_alphabetic() => it.all(is_name_char),
        _ => false,
    };
    if !ok || constant_value(var).is_some() || builtin(var).is_some() {
        return Err(ExprError::BadVariableName {
            name: var.to_string(),
        });
    }
    Ok(())
}

fn syntax(chars: &[char], col: usize, message: String) -> ExprError {
    ExprError::Syntax {
        message,
        column: col,
        snippet: make_snippet(chars, col),
    }
}

fn tokenize(chars: &[char]) -> Result<Vec<Token>, ExprError> {
    let mut out = Vec::new();
    let mut i = 0;
    let n = chars.len();
    while i < n {
        let c = chars[i];
        let col = i + 1;
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let single = |tok: Tok| Token {
            tok,
            col,
            text: c.to_string(),
        };
        match c {
            '+' => out.push(single(Tok::Plus)),
            '-' => out.push(single(Tok::Minus)),
            '/' => out.push(single(Tok::Slash)),
            '^' => out.push(single(Tok::Caret)),
            '(' => out.push(single(Tok::LParen)),
            ')' => out.push(single(Tok::RParen)),
            ',' => out.push(single(Tok::Comma)),
            '*' => {
                if i + 1 < n && chars[i + 1] == '*' {
                    out.push(Token {
                        tok: Tok::Caret,
                        col,
                        text: "**".into(),
                    });
                    i += 1;
                } else {
                    out.push(single(Tok::Star));
                }
            }
            _ if c.is_ascii_digit() || c == '.' => {
                let start = i;
                while i < n && chars[i].is_ascii_digit() {
                    i += 1;
                }
                if i < n && chars[i] == '.' {
                    i += 1;
                    while i < n && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                }
                let mantissa_digits = chars[start..i].iter().any(|c| c.is_ascii_digit());
                let mut bad = !mantissa_digits;
                if i < n && (chars[i] == 'e' || chars[i] == 'E') {
                    // An exponent only if digits follow (optionally signed).
                    let mut j = i + 1;
                    if j < n && (chars[j] == '+' || chars[j] == '-') {
                        j += 1;
                    }
                    if j < n && chars[j].is_ascii_digit() {
                        while j < n && chars[j].is_ascii_digit() {
                            j += 1;
                        }
                        i = j;
                    } else {
                        // "2e" or "2e+": malformed unless it is a name like "2exp" (which
                        // is an error too, reported by the parser as a missing operator).
                        i = j;
                        bad = true;
                    }
                }
                let text: String = chars[start..i].iter().collect();
                if bad {
                    return Err(syntax(chars, col, format!("malformed number '{text}'")));
                }
                let v: f64 = text
                    .parse()
                    .map_err(|_| syntax(chars, col, format!("malformed number '{text}'")))?;
                if !v.is_finite() {
                    return Err(syntax(
                        chars,
                        col,
                        format!("number '{text}' is out of range (at most about 1.8e308)"),
                    ));
                }
                out.push(Token {
                    tok: Tok::Num(v),
                    col,
                    text,
                });
                continue;
            }
            _ if is_name_start(c) => {
                let start = i;
                while i < n && is_name_char(chars[i]) {
                    i += 1;
                }
                let text: String = chars[start..i].iter().collect();
                out.push(Token {
                    tok: Tok::Name(text.clone()),
                    col,
                    text,
                });
                continue;
            }
            _ => {
                let shown = if c.is_control() {
                    format!("{:?}", c)
                } else {
                    format!("'{c}'")
                };
                return Err(syntax(chars, col, format!("unexpected character {shown}")));
            }
        }
        i += 1;
    }
    out.push(Token {
        tok: Tok::End,
        col: n + 1,
        text: String::new(),
    });
    Ok(out)
}

/// A parsed sub-expression: where its code starts in the tape, and its value if it
/// folded to a single constant.
#[derive(Clone, Copy, Debug)]
struct Sub {
    start: usize,
    konst: Option<f64>,
}

struct Parser<'a> {
    tokens: Vec<Token>,
    pos: usize,
    chars: &'a [char],
    var: &'a str,
    depth: usize,
    ops: Vec<Op>,
}

impl Parser<'_> {
    fn peek(&self) -> &Token {
        &self.tokens[self.pos]
    }

    fn next(&mut self) -> Token {
        let t = self.tokens[self.pos].clone();
        if t.tok != Tok::End {
            self.pos += 1;
        }
        t
    }

    fn err(&self, col: usize, message: String) -> ExprError {
        syntax(self.chars, col, message)
    }

    fn enter(&mut self, col: usize) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ExprError::TooDeep {
                column: col,
                max: MAX_DEPTH,
                snippet: make_snippet(self.chars, col),
            });
        }
        Ok(())
    }

    fn leave(&mut self) {
        self.depth -= 1;
    }

    fn describe(t: &Token) -> String {
        match t.tok {
            Tok::End => "end of formula".to_string(),
            Tok::Num(_) => format!("number '{}'", t.text),
            _ => format!("'{}'", t.text),
        }
    }

    /// The error for a token that follows a complete operand where an operator or
    /// the end was expected.
    fn unexpected_after_operand(&self, t: &Token) -> ExprError {
        match t.tok {
            Tok::Num(_) | Tok::Name(_) | Tok::LParen => self.err(
                t.col,
                format!(
                    "unexpected {}: an operator is missing before it (write 2*t, not 2t)",
                    Self::describe(t)
                ),
            ),
            _ => self.err(t.col, format!("unexpected {}", Self::describe(t))),
        }
    }

    fn push_const(&mut self, c: f64) -> Sub {
        let start = self.ops.len();
        self.ops.push(Op::Const(c));
        Sub {
            start,
            konst: Some(c),
        }
    }

    /// Applies a unary op to `a`, folding a constant when the result is finite.
    fn apply_unary(&mut self, a: Sub, op: Op) -> Sub {
        if let Some(c) = a.konst {
            let r = c.unary(op);
            if r.is_finite() {
                self.ops.truncate(a.start);
                return self.push_const(r);
            }
        }
        self.ops.push(op);
        Sub {
            start: a.start,
            konst: None,
        }
    }

    /// Applies a binary op to `a` then `b`, folding constants when finite, and fusing
    /// one constant operand of an arithmetic op into the instruction (`t*2` becomes
    /// one `MulC(2)`).
    fn apply_binary(&mut self, a: Sub, b: Sub, op: Op) -> Sub {
        match (a.konst, b.konst) {
            (Some(x), Some(y)) => {
                let r = x.binary(y, op);
                if r.is_finite() {
                    self.ops.truncate(a.start);
                    return self.push_const(r);
                }
            }
            (None, Some(c)) => {
                let fused = match op {
                    Op::Add => Some(Op::AddC(c)),
                    Op::Sub => Some(Op::SubC(c)),
                    Op::Mul => Some(Op::MulC(c)),
                    Op::Div => Some(Op::DivC(c)),
                    _ => None,
                };
                if let Some(f) = fused {
                    self.ops.truncate(b.start);
                    self.ops.push(f);
                    return Sub {
                        start: a.start,
                        konst: None,
                    };
                }
            }
            (Some(c), None) => {
                let fused = match op {
                    Op::Add => Some(Op::AddC(c)),
                    Op::Sub => Some(Op::CSub(c)),
                    Op::Mul => Some(Op::MulC(c)),
                    Op::Div => Some(Op::CDiv(c)),
                    _ => None,
                };
                if let Some(f) = fused {
                    // The constant is the single instruction at a.start.
                    self.ops.remove(a.start);
                    self.ops.push(f);
                    return Sub {
                        start: a.start,
                        konst: None,
                    };
                }
            }
            (None, None) => {}
        }
        self.ops.push(op);
        Sub {
            start: a.start,
            konst: None,
        }
    }

    /// base ^ exponent: a constant integer exponent becomes exact repeated
    /// multiplication, another constant the power rule, a variable one exp(b ln a).
    fn apply_pow(&mut self, base: Sub, exponent: Sub) -> Sub {
        if let Some(p) = exponent.konst {
            self.ops.truncate(exponent.start);
            let op = if p.fract() == 0.0 && p.abs() <= f64::from(i32::MAX) {
                Op::PowI(p as i32)
            } else {
                Op::PowF(p)
            };
            return self.apply_unary(base, op);
        }
        self.apply_binary(base, exponent, Op::F2(Func2::Pow))
    }

    fn expr(&mut self) -> Result<Sub, ExprError> {
        let mut a = self.term()?;
        loop {
            let op = match self.peek().tok {
                Tok::Plus => Op::Add,
                Tok::Minus => Op::Sub,
                _ => return Ok(a),
            };
            self.next();
            let b = self.term()?;
            a = self.apply_binary(a, b, op);
        }
    }

    fn term(&mut self) -> Result<Sub, ExprError> {
        let mut a = self.unary()?;
        loop {
            let op = match self.peek().tok {
                Tok::Star => Op::Mul,
                Tok::Slash => Op::Div,
                _ => return Ok(a),
            };
            self.next();
            let b = self.unary()?;
            a = self.apply_binary(a, b, op);
        }
    }

    fn unary(&mut self) -> Result<Sub, ExprError> {
        let t = self.peek().clone();
        match t.tok {
            Tok::Minus | Tok::Plus => {
                self.next();
                self.enter(t.col)?;
                let a = self.unary()?;
                self.leave();
                Ok(if t.tok == Tok::Minus {
                    self.apply_unary(a, Op::Neg)
                } else {
                    a
                })
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Sub, ExprError> {
        let base = self.primary()?;
        let t = self.peek().clone();
        if t.tok == Tok::Caret {
            self.next();
            self.enter(t.col)?;
            let e = self.unary()?;
            self.leave();
            return Ok(self.apply_pow(base, e));
        }
        Ok(base)
    }

    fn primary(&mut self) -> Result<Sub, ExprError> {
        let t = self.next();
        match &t.tok {
            Tok::Num(v) => Ok(self.push_const(*v)),
            Tok::LParen => {
                self.enter(t.col)?;
                let a = self.expr()?;
                self.leave();
                self.close_paren(t.col)?;
                Ok(a)
            }
            Tok::Name(name) => {
                if self.peek().tok == Tok::LParen {
                    self.call(&t, name)
                } else if name == self.var {
                    let start = self.ops.len();
                    self.ops.push(Op::Var);
                    Ok(Sub { start, konst: None })
                } else if let Some(c) = constant_value(name) {
                    Ok(self.push_const(c))
                } else if builtin(name).is_some() {
                    Err(self.err(
                        t.col,
                        format!(
                            "function '{name}' needs its arguments in parentheses: {name}(...)"
                        ),
                    ))
                } else {
                    Err(ExprError::UnknownVariable {
                        name: name.clone(),
                        allowed: self.var.to_string(),
                        column: t.col,
                        snippet: make_snippet(self.chars, t.col),
                    })
                }
            }
            Tok::End => Err(self.err(
                t.col,
                "unexpected end of formula: an operand is missing".into(),
            )),
            _ => Err(self.err(t.col, format!("unexpected {}", Self::describe(&t)))),
        }
    }

    fn close_paren(&mut self, open_col: usize) -> Result<(), ExprError> {
        let c = self.peek().clone();
        match c.tok {
            Tok::RParen => {
                self.next();
                Ok(())
            }
            Tok::End => Err(self.err(
                c.col,
                format!("the '(' at column {open_col} is never closed: missing ')'"),
            )),
            Tok::Comma => Err(self.err(
                c.col,
                "unexpected ',' outside a function's arguments".into(),
            )),
            _ => Err(self.unexpected_after_operand(&c)),
        }
    }

    fn call(&mut self, name_tok: &Token, name: &str) -> Result<Sub, ExprError> {
        let col = name_tok.col;
        let Some((fname, b)) = builtin(name) else {
            if name == self.var || constant_value(name).is_some() {
                return Err(self.err(
                    col,
                    format!("'{name}' is not a function (write {name}*(...) to multiply)"),
                ));
            }
            return Err(ExprError::UnknownFunction {
                name: name.to_string(),
                suggestion: closest_function(name),
                column: col,
                snippet: make_snippet(self.chars, col),
            });
        };
        let open = self.next(); // '('
        self.enter(open.col)?;
        let mut args: Vec<Sub> = Vec::new();
        if self.peek().tok == Tok::RParen {
            self.next();
        } else {
            loop {
                args.push(self.expr()?);
                let c = self.peek().clone();
                match c.tok {
                    Tok::Comma => {
                        self.next();
                    }
                    Tok::RParen => {
                        self.next();
                        break;
                    }
                    Tok::End => {
                        return Err(self.err(
                            c.col,
                            format!(
                                "the call of {fname} at column {col} is never closed: missing ')'"
                            ),
                        ));
                    }
                    _ => return Err(self.unexpected_after_operand(&c)),
                }
            }
        }
        self.leave();
        let expected = match b {
            Builtin::One(_) => 1,
            Builtin::Two(_) => 2,
        };
        if args.len() != expected {
            return Err(ExprError::WrongArgCount {
                name: fname,
                expected,
                found: args.len(),
                column: col,
                snippet: make_snippet(self.chars, col),
            });
        }
        Ok(match b {
            Builtin::One(f) => self.apply_unary(args[0], Op::F1(f)),
            Builtin::Two(Func2::Pow) => self.apply_pow(args[0], args[1]),
            Builtin::Two(f) => self.apply_binary(args[0], args[1], Op::F2(f)),
        })
    }
}

/// The known function name closest to `name` (edit distance at most 2 and at most a
/// third of the name's length, or 1 for short names), if any.
fn closest_function(name: &str) -> Option<&'static str> {
    let lower = name.to_ascii_lowercase();
    let mut best: Option<(usize, &'static str)> = None;
    for (n, _) in BUILTINS {
        let d = levenshtein(&lower, n);
        if d <= 2 && d <= (name.len() / 3).max(1) && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, n));
        }
    }
    best.map(|(_, n)| n)
}

fn levenshtein(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}
