//! The formula engine's error type.

/// Why a formula was refused, or why its evaluation failed.
///
/// The first line of the message stands alone ("unexpected ')' at column 7"); errors
/// with a position add the formula and a caret under the column on two more lines
/// ([`ExprError::summary`] gives the first line only). Columns are 1-based and count
/// characters.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExprError {
    /// The formula is empty or only blanks.
    #[error("empty formula: write an expression such as \"0.1*cos(t)\"")]
    Empty,
    /// The formula is longer than the limit.
    #[error("formula is {len} characters long; the limit is {max}")]
    TooLong {
        /// Its length, characters.
        len: usize,
        /// The limit, characters ([`super::MAX_LEN`]).
        max: usize,
    },
    /// Parentheses, function calls, unary signs or powers nest deeper than the limit.
    #[error("formula nests deeper than {max} levels at column {column}, near \"{snippet}\"")]
    TooDeep {
        /// Where the limit was crossed.
        column: usize,
        /// The limit ([`super::MAX_DEPTH`]).
        max: usize,
        /// The formula excerpt, `<here>` at the column.
        snippet: String,
    },
    /// The compiled formula is larger than the limit.
    #[error("formula needs {count} {what}; the limit is {max}")]
    TooComplex {
        /// What is too large, e.g. "instructions".
        what: &'static str,
        /// Its size.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A syntax error.
    #[error("{message} at column {column}, near \"{snippet}\"")]
    Syntax {
        /// What is wrong, e.g. "unexpected ')'".
        message: String,
        /// Where.
        column: usize,
        /// The formula excerpt, `<here>` at the column.
        snippet: String,
    },
    /// A name that is neither the variable nor a constant.
    #[error(
        "unknown variable '{name}' at column {column}; the only variable is '{allowed}' (constants: pi, e, tau); near \"{snippet}\""
    )]
    UnknownVariable {
        /// The name found.
        name: String,
        /// The one variable the formula may use.
        allowed: String,
        /// Where.
        column: usize,
        /// The formula excerpt, `<here>` at the column.
        snippet: String,
    },
    /// A function name that is not known.
    #[error("unknown function '{name}' at column {column}{}, near \"{snippet}\"; known: {}",
        suggestion.map(|s| format!(" (did you mean '{s}'?)")).unwrap_or_default(), known_functions())]
    UnknownFunction {
        /// The name found.
        name: String,
        /// The closest known name, if one is close.
        suggestion: Option<&'static str>,
        /// Where.
        column: usize,
        /// The formula excerpt, `<here>` at the column.
        snippet: String,
    },
    /// A known function called with the wrong number of arguments.
    #[error("{name} takes {expected} argument{}, {found} given at column {column}, near \"{snippet}\"",
        if *expected == 1 { "" } else { "s" })]
    WrongArgCount {
        /// The function.
        name: &'static str,
        /// How many it takes.
        expected: usize,
        /// How many were given.
        found: usize,
        /// Where the call starts.
        column: usize,
        /// The formula excerpt, `<here>` at the column.
        snippet: String,
    },
    /// The variable name given to the parser is not usable.
    #[error(
        "'{name}' cannot be a formula variable: use letters, digits and '_' starting with a letter, other than a constant (pi, e, tau) or a function name"
    )]
    BadVariableName {
        /// The name.
        name: String,
    },
    /// Evaluation produced a non-finite number (value or derivative).
    #[error("{message} at {var} = {}", super::Num(*at))]
    Eval {
        /// The operation that failed and its argument, e.g.
        /// "sqrt of a negative number (-0.25)".
        message: String,
        /// The variable's name.
        var: String,
        /// The variable's value where it happened.
        at: f64,
    },
}

/// The known function names, comma-separated, for messages.
pub(crate) fn known_functions() -> String {
    let names: Vec<&str> = super::tape::BUILTINS.iter().map(|(n, _)| *n).collect();
    names.join(", ")
}

impl ExprError {
    /// The 1-based column the error points at, when it has one.
    #[must_use]
    pub fn column(&self) -> Option<usize> {
        match self {
            ExprError::TooDeep { column, .. }
            | ExprError::Syntax { column, .. }
            | ExprError::UnknownVariable { column, .. }
            | ExprError::UnknownFunction { column, .. }
            | ExprError::WrongArgCount { column, .. } => Some(*column),
            _ => None,
        }
    }

    /// The message without the formula's excerpt.
    #[must_use]
    pub fn summary(&self) -> String {
        let full = self.to_string();
        let snippet = match self {
            ExprError::TooDeep { snippet, .. }
            | ExprError::Syntax { snippet, .. }
            | ExprError::UnknownVariable { snippet, .. }
            | ExprError::UnknownFunction { snippet, .. }
            | ExprError::WrongArgCount { snippet, .. } => snippet,
            _ => return full,
        };
        [", near", "; near"]
            .iter()
            .map(|sep| format!("{sep} \"{snippet}\""))
            .find(|part| full.contains(part.as_str()))
            .map_or_else(|| full.clone(), |part| full.replacen(&part, "", 1))
    }
}

/// An excerpt of `src` (at most about 60 characters) around the 1-based `column`,
/// on one line, with `<here>` at the column: `…sin(t) <here>cos(t)…` (the message
/// stays one line: found by review, the excerpt and a caret under it made three).
pub(crate) fn make_snippet(chars: &[char], column: usize) -> String {
    const HALF: usize = 30;
    let idx = column.saturating_sub(1).min(chars.len());
    let start = idx.saturating_sub(HALF);
    let end = (idx + HALF).min(chars.len());
    let show = |c: &char| if c.is_control() { ' ' } else { *c };
    let mut line = String::new();
    if start > 0 {
        line.push('…');
    }
    line.extend(chars[start..idx].iter().map(show));
    line.push_str("<here>");
    line.extend(chars[idx..end].iter().map(show));
    if end < chars.len() {
        line.push('…');
    }
    line
}
