//! Robustness of the library against bad input (issue 7): mutated job files, random
//! and hostile formulas, absurd sample counts, and the regression inputs found by the
//! fuzzers (`fuzz/`).
//!
//! The invariant everywhere: no panic, no hang, and either an `Err` whose message is
//! non-empty (and names the key where one is to blame), or a plan whose every sample
//! is finite. The reference for "names the key" is the mutation itself: the test
//! knows which key it broke.

use std::sync::OnceLock;
use std::sync::mpsc;
use std::time::Duration;

use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};
use scara3d::expr::Formula;
use scara3d::io::{Job, JobSpec};
use scara3d::plan::{self, Summary, ViolationKind};

/// Sampling rate used to plan mutated jobs, Hz (low: the point is the values, not
/// the density).
const RATE: f64 = 40.0;
/// Most samples one mutated job may plan.
const MAX_SAMPLES: u64 = 4000;
/// A case that takes longer than this is a hang (generous: CI runs on 2 loaded
/// cores; slowness short of a hang is measured and reported, not asserted).
const DEADLINE: Duration = Duration::from_secs(30);

/// The bundled example jobs, (file name, text), sorted.
fn examples() -> &'static [(String, String)] {
    static EX: OnceLock<Vec<(String, String)>> = OnceLock::new();
    EX.get_or_init(|| {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
        let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .map(|p| {
                (
                    p.file_name().unwrap().to_string_lossy().into_owned(),
                    std::fs::read_to_string(&p).unwrap(),
                )
            })
            .collect();
        v.sort();
        assert!(v.len() >= 10, "only {} examples", v.len());
        v
    })
}

/// How far a job got.
#[derive(Debug)]
enum Stage {
    /// `JobSpec::from_toml` refused it.
    Parse(String),
    /// `JobSpec::build` refused it.
    Build(String),
    /// `Job::into_trajectory` refused it.
    Trajectory(String),
    /// `plan::fit` or `plan::run` refused it.
    Run(String),
    /// Planned: this many samples, all finite, and the kinds of limit violation
    /// the checks reported.
    Planned(u64, Vec<ViolationKind>),
}

impl Stage {
    fn error(&self) -> Option<&str> {
        match self {
            Stage::Parse(e) | Stage::Build(e) | Stage::Trajectory(e) | Stage::Run(e) => Some(e),
            Stage::Planned(..) => None,
        }
    }
}

/// The text of the example whose file name starts with `prefix` (`"01-"`).
fn example(prefix: &str) -> String {
    examples()
        .iter()
        .find(|(n, _)| n.starts_with(prefix))
        .map(|(_, t)| t.clone())
        .unwrap_or_else(|| panic!("no example {prefix}"))
}

/// Runs `text` through the whole pipeline at a low rate with a small sample cap,
/// asserting that every error has a message and every sample (and the summary) is
/// finite. Panics (fails the test) on a non-finite value.
fn exercise(text: &str) -> Stage {
    let spec = match JobSpec::from_toml(text) {
        Ok(s) => s,
        Err(e) => return Stage::Parse(message(&e)),
    };
    let job = match spec.build() {
        Ok(j) => j,
        Err(e) => return Stage::Build(message(&e)),
    };
    let (traj, mut options) = match job.into_trajectory() {
        Ok(t) => t,
        Err(e) => return Stage::Trajectory(message(&e)),
    };
    options.rate = options.rate.min(RATE);
    options.max_samples = options.max_samples.min(MAX_SAMPLES);
    options.threads = 1;
    let fitted = options.fit_joint_limits;
    let traj = match plan::fit(traj, &options) {
        Ok((t, _)) => t,
        Err(e) => return Stage::Run(message(&e)),
    };
    let mut bad: Option<String> = None;
    let mut jump: Option<String> = None;
    let mut prev: Option<(f64, f64, scara3d::Vec3)> = None;
    let outcome = plan::run(
        &traj,
        &options,
        None,
        &mut |chunk, _| {
            for s in chunk {
                if bad.is_none()
                    && let Some((i, v)) = s.row().iter().enumerate().find(|(_, v)| !v.is_finite())
                {
                    bad = Some(format!("column {} = {v} at t = {}", plan::COLUMNS[i], s.t));
                }
                // Chord <= arc: the tool cannot move farther between two samples than
                // the path length travelled; where it does, the plan must say so.
                if let Some((t0, s0, p0)) = prev {
                    let chord = (s.cart.p - p0).norm();
                    let arc = s.s - s0;
                    if jump.is_none() && chord > arc * (1.0 + 1e-6) + 1e-8 {
                        jump = Some(format!(
                            "the tool jumps {chord} m between t = {t0} and t = {} s while the \
                             arc length grows by {arc} m",
                            s.t
                        ));
                    }
                }
                prev = Some((s.t, s.s, s.cart.p));
            }
            Ok(())
        },
        &mut |_, _| {},
    );
    if let Some(b) = bad {
        panic!("a bad sample escaped: {b}\njob:\n{text}");
    }
    let outcome = match outcome {
        Ok(o) => o,
        Err(e) => return Stage::Run(message(&e)),
    };
    let violations: Vec<ViolationKind> = outcome.report.violations.iter().map(|v| v.kind).collect();
    if let Some(j) = jump {
        assert!(
            violations.contains(&ViolationKind::ChordExceedsArc),
            "a hidden jump: {j}, but the report has {violations:?}\njob:\n{text}"
        );
    }
    let summary = Summary::new(&traj, &outcome, options.rate, fitted);
    let numbers = [summary.length, summary.duration, summary.time_scale]
        .into_iter()
        .chain(summary.peak_omega);
    for v in numbers {
        assert!(v.is_finite(), "non-finite summary value {v}\njob:\n{text}");
    }
    // A peak is infinite only where its rate is, at a step.
    for (peaks, joints, name) in [
        (summary.peak_alpha, summary.alpha, "alpha"),
        (summary.peak_jerk, summary.jerk, "jerk"),
    ] {
        for (v, j) in peaks.into_iter().zip(joints) {
            assert!(
                v.is_finite() || (v == f64::INFINITY && j.step_at.is_some()),
                "summary peak_{name} {v} with {j:?}\njob:\n{text}"
            );
            assert!(j.peak.is_finite(), "{name} {j:?}\njob:\n{text}");
        }
    }
    assert!(!summary.to_string().contains("NaN"), "{summary}");
    Stage::Planned(outcome.samples, violations)
}

/// The message of an error, asserted non-empty and without a panic-like text.
fn message(e: &dyn std::error::Error) -> String {
    let m = e.to_string();
    assert!(!m.trim().is_empty(), "empty error message: {e:?}");
    m
}

/// Runs `f` on its own thread and fails if it takes longer than [`DEADLINE`] (a hang
/// is a bug); a panic inside `f` fails the caller with its message.
fn within_deadline<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    let handle = std::thread::spawn(move || {
        let r = f();
        let _ = tx.send(());
        r
    });
    match rx.recv_timeout(DEADLINE) {
        Ok(()) => handle.join().unwrap(),
        Err(mpsc::RecvTimeoutError::Disconnected) => match handle.join() {
            Ok(r) => r,
            Err(p) => std::panic::resume_unwind(p),
        },
        Err(mpsc::RecvTimeoutError::Timeout) => {
            panic!("took more than {DEADLINE:?} (a hang): {what}")
        }
    }
}

fn exercise_timed(text: String) -> Stage {
    let what = text.clone();
    within_deadline(&what, move || exercise(&text))
}

// ---------------------------------------------------------------------------------
// Mutations of job files.

/// A step of the address of a value inside a TOML document.
#[derive(Clone, Debug, PartialEq)]
enum Seg {
    Key(String),
    Idx(usize),
}

/// Every value of the document with its address (tables and arrays included).
fn addresses(table: &toml::Table) -> Vec<Vec<Seg>> {
    fn walk(v: &toml::Value, at: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
        out.push(at.clone());
        match v {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    at.push(Seg::Key(k.clone()));
                    walk(v, at, out);
                    at.pop();
                }
            }
            toml::Value::Array(a) => {
                for (i, v) in a.iter().enumerate() {
                    at.push(Seg::Idx(i));
                    walk(v, at, out);
                    at.pop();
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    for (k, v) in table {
        let mut at = vec![Seg::Key(k.clone())];
        walk(v, &mut at, &mut out);
    }
    out
}

fn get_mut<'a>(table: &'a mut toml::Table, at: &[Seg]) -> &'a mut toml::Value {
    let Seg::Key(k) = &at[0] else { unreachable!() };
    let mut v = table.get_mut(k).unwrap();
    for s in &at[1..] {
        v = match (s, v) {
            (Seg::Key(k), toml::Value::Table(t)) => t.get_mut(k).unwrap(),
            (Seg::Idx(i), toml::Value::Array(a)) => &mut a[*i],
            _ => unreachable!(),
        };
    }
    v
}

/// The container of the value at `at` (None for a top-level key).
fn parent_mut<'a>(table: &'a mut toml::Table, at: &[Seg]) -> Option<&'a mut toml::Value> {
    (at.len() > 1).then(|| get_mut(table, &at[..at.len() - 1]))
}

/// The nearest key name of an address (the key of the array an element is in).
fn key_of(at: &[Seg]) -> String {
    at.iter()
        .rev()
        .find_map(|s| match s {
            Seg::Key(k) => Some(k.clone()),
            Seg::Idx(_) => None,
        })
        .unwrap()
}

fn is_number(v: &toml::Value) -> bool {
    matches!(v, toml::Value::Float(_) | toml::Value::Integer(_))
}

/// Every key any table of a job file may have (a renamed key must not land on one).
const KNOWN_KEYS: &[&str] = &[
    "arm",
    "path",
    "profile",
    "output",
    "checks",
    "l1",
    "l2",
    "base",
    "tool",
    "elbow",
    "reach",
    "limits",
    "theta1",
    "theta2",
    "theta3",
    "theta1_deg",
    "theta2_deg",
    "theta3_deg",
    "omega",
    "alpha",
    "jerk",
    "omega_deg",
    "alpha_deg",
    "jerk_deg",
    "type",
    "tolerance",
    "from",
    "to",
    "through",
    "center",
    "normal",
    "start",
    "angle",
    "angle_deg",
    "radius",
    "pitch",
    "turns",
    "start_angle",
    "start_angle_deg",
    "axis",
    "x",
    "y",
    "z",
    "t",
    "rho",
    "phi",
    "theta",
    "points",
    "u_end",
    "knots",
    "end",
    "start_tangent",
    "end_tangent",
    "segments",
    "v_max",
    "a_max",
    "d_max",
    "j_max",
    "duration",
    "fit_joint_limits",
    "rate",
    "max_samples",
    "singularity_radius",
    "singularity_elbow",
];

/// Numbers users get wrong.
const NASTY_FLOATS: &[f64] = &[
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    -1.0,
    1.0,
    1e308,
    -1e308,
    1e-308,
    -1e-308,
    5e-324,
    1e16,
    -1e16,
    1e-9,
];
const NASTY_INTS: &[i64] = &[
    i64::MAX,
    i64::MIN,
    0,
    -1,
    1,
    1 << 53,
    -(1 << 53),
    1_000_000_000,
];

/// What a mutation did, so the test knows what to expect of the result.
#[derive(Debug)]
enum Expect {
    /// Anything but a panic or a non-finite sample.
    Anything,
    /// An error that names this key.
    ErrNaming(String),
    /// An error, naming this key, with the line (1-based) where the key now stands.
    ErrNamingAtLine(String),
    /// If it fails for a missing key, the message names this key.
    MissingNames(String),
}

/// Applies mutation `kind` (with the choices `pick` and `val`) to the value at `at`.
/// Returns None when the mutation does not apply to that value.
fn mutate(doc: &toml::Table, at: &[Seg], kind: u8, val: usize) -> Option<(toml::Table, Expect)> {
    let mut d = doc.clone();
    let key = key_of(at);
    let cur = get_mut(&mut d, at).clone();
    let exp = match kind {
        // Delete a key (or an array element).
        0 => {
            match (parent_mut(&mut d, at), at.last().unwrap()) {
                (None, Seg::Key(k)) => {
                    d.remove(k);
                }
                (Some(toml::Value::Table(t)), Seg::Key(k)) => {
                    t.remove(k);
                }
                (Some(toml::Value::Array(a)), Seg::Idx(i)) => {
                    a.remove(*i);
                }
                _ => return None,
            }
            Expect::MissingNames(key)
        }
        // Rename a key: a typo (a letter dropped, doubled or an extra suffix).
        1 => {
            let Seg::Key(k) = at.last().unwrap() else {
                return None;
            };
            let chars: Vec<char> = k.chars().collect();
            let p = val % chars.len();
            let new: String = match val % 3 {
                0 if chars.len() > 1 => chars
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| *i != p)
                    .map(|(_, c)| c)
                    .collect(),
                1 => chars[..=p].iter().chain(&chars[p..]).collect(),
                _ => format!("{k}_x"),
            };
            if KNOWN_KEYS.contains(&new.as_str()) {
                return None;
            }
            let v = match parent_mut(&mut d, at) {
                None => d.remove(k).unwrap(),
                Some(toml::Value::Table(t)) => t.remove(k).unwrap(),
                _ => return None,
            };
            match parent_mut(&mut d, at) {
                None => d.insert(new.clone(), v),
                Some(toml::Value::Table(t)) => t.insert(new.clone(), v),
                _ => unreachable!(),
            };
            // The line is looked up in the serialised text.
            Expect::ErrNamingAtLine(new)
        }
        // A nasty float in place of a number.
        2 => {
            if !is_number(&cur) {
                return None;
            }
            let x = NASTY_FLOATS[val % NASTY_FLOATS.len()];
            *get_mut(&mut d, at) = toml::Value::Float(x);
            if x.is_finite() {
                Expect::Anything
            } else {
                Expect::ErrNaming(key)
            }
        }
        // A nasty integer in place of a number.
        3 => {
            if !is_number(&cur) {
                return None;
            }
            *get_mut(&mut d, at) = toml::Value::Integer(NASTY_INTS[val % NASTY_INTS.len()]);
            Expect::Anything
        }
        // A value of the wrong type.
        4 => {
            let replacement = match (&cur, val % 4) {
                (toml::Value::String(_), 0) => toml::Value::Float(0.5),
                (toml::Value::String(_), _) => toml::Value::Array(vec![]),
                (toml::Value::Boolean(_), _) => toml::Value::String("yes".into()),
                (toml::Value::Float(x), 0) => toml::Value::String(x.to_string()),
                (toml::Value::Integer(x), 0) => toml::Value::String(x.to_string()),
                (toml::Value::Float(_) | toml::Value::Integer(_), 1) => toml::Value::Boolean(true),
                (toml::Value::Float(x), _) => toml::Value::Array(vec![toml::Value::Float(*x)]),
                (toml::Value::Integer(x), _) => toml::Value::Array(vec![toml::Value::Integer(*x)]),
                // An array swapped for a scalar.
                (toml::Value::Array(a), _) => match a.first() {
                    Some(v) if is_number(v) => v.clone(),
                    _ => toml::Value::Float(0.25),
                },
                (toml::Value::Table(_), _) => toml::Value::Float(1.0),
                (toml::Value::Datetime(_), _) => return None,
            };
            *get_mut(&mut d, at) = replacement;
            // A table replaced by a number is reported at the table's key, not always
            // by name (toml reports the type mismatch at the header).
            Expect::ErrNaming(key)
        }
        // An empty array.
        5 => {
            if !matches!(cur, toml::Value::Array(_)) {
                return None;
            }
            *get_mut(&mut d, at) = toml::Value::Array(vec![]);
            Expect::ErrNaming(key)
        }
        // Reverse a [min, max] range.
        6 => {
            let toml::Value::Array(a) = &cur else {
                return None;
            };
            let range = matches!(
                key.as_str(),
                "t" | "theta1" | "theta2" | "theta3" | "theta1_deg" | "theta2_deg" | "theta3_deg"
            );
            let (Some(lo), Some(hi)) = (
                a.first().and_then(toml::Value::as_float_lossy),
                a.get(1).and_then(toml::Value::as_float_lossy),
            ) else {
                return None;
            };
            if !range || a.len() != 2 || lo >= hi {
                return None;
            }
            *get_mut(&mut d, at) =
                toml::Value::Array(vec![toml::Value::Float(hi), toml::Value::Float(lo)]);
            Expect::ErrNaming(key)
        }
        // Duplicate an array element (a repeated waypoint or control point).
        7 => {
            let toml::Value::Array(a) = get_mut(&mut d, at) else {
                return None;
            };
            if a.is_empty() {
                return None;
            }
            let i = val % a.len();
            let e = a[i].clone();
            a.insert(i, e);
            Expect::Anything
        }
        // A number scaled by a large or small factor (stays finite).
        _ => {
            let x = cur.as_float_lossy()?;
            let f = [1e3, 1e-3, -1.0, 1e6, 1e-6, 1.0 + 1e-12][val % 6];
            *get_mut(&mut d, at) = toml::Value::Float(x * f);
            Expect::Anything
        }
    };
    Some((d, exp))
}

/// `as_float` that also takes integers.
trait Lossy {
    fn as_float_lossy(&self) -> Option<f64>;
}
impl Lossy for toml::Value {
    fn as_float_lossy(&self) -> Option<f64> {
        match self {
            toml::Value::Float(x) => Some(*x),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        }
    }
}

/// The 1-based line of `text` where `key` stands as a key or a table header part.
fn line_of_key(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let l = l.trim_start().trim_start_matches('[');
            let head = l.split(['=', ']']).next().unwrap_or("").trim();
            head.split('.').any(|p| p.trim().trim_matches('"') == key)
        })
        .map(|i| i + 1)
}

fn check_expectation(text: &str, exp: &Expect, stage: &Stage) {
    match exp {
        Expect::Anything => {}
        Expect::ErrNaming(key) => {
            let e = stage
                .error()
                .unwrap_or_else(|| panic!("expected an error naming {key}, got {stage:?}\n{text}"));
            assert!(
                e.contains(key.as_str()),
                "error does not name `{key}`: {e}\njob:\n{text}"
            );
        }
        Expect::ErrNamingAtLine(key) => {
            let e = match stage {
                Stage::Parse(e) => e,
                other => panic!("unknown key `{key}` accepted: {other:?}\njob:\n{text}"),
            };
            let line = line_of_key(text, key).expect("renamed key in text");
            assert!(
                e.contains(key.as_str()) && e.contains(&format!("line {line}")),
                "unknown key `{key}` (line {line}) not located: {e}\njob:\n{text}"
            );
        }
        Expect::MissingNames(key) => {
            if let Some(e) = stage.error()
                && e.contains("missing")
            {
                assert!(
                    e.contains(key.as_str()),
                    "`{key}` deleted, but the error names another key: {e}\njob:\n{text}"
                );
            }
        }
    }
}

fn seeded(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..ProptestConfig::default()
    }
}

#[test]
fn every_example_plans_to_finite_samples() {
    for (name, text) in examples() {
        match exercise_timed(text.clone()) {
            Stage::Planned(n, v) => assert!(n > 1 && v.is_empty(), "{name}: {n} samples, {v:?}"),
            other => panic!("{name}: {other:?}"),
        }
    }
}

proptest! {
    #![proptest_config(seeded(600, 0x5ca7a3d))]

    /// Structured mutations of every example: deleted and misspelt keys, nasty
    /// numbers, wrong types, empty arrays, reversed ranges, repeated points.
    #[test]
    fn mutated_jobs_fail_cleanly_or_plan_finite(
        ex in any::<prop::sample::Index>(),
        addr in any::<prop::sample::Index>(),
        kind in 0u8..9,
        val in any::<usize>(),
    ) {
        let (name, text) = &examples()[ex.index(examples().len())];
        let doc: toml::Table = text.parse().unwrap();
        let all = addresses(&doc);
        let at = &all[addr.index(all.len())];
        let Some((mutated, exp)) = mutate(&doc, at, kind, val) else {
            return Ok(());
        };
        let out = toml::to_string(&mutated).unwrap();
        let stage = exercise_timed(out.clone());
        check_expectation(&out, &exp, &stage);
        let _ = name;
    }

    /// Raw text damage: truncation at any byte, a random byte inserted or replaced,
    /// and a line duplicated. Anything may happen but a panic or a non-finite sample.
    #[test]
    fn damaged_job_text_never_panics(
        ex in any::<prop::sample::Index>(),
        at in any::<prop::sample::Index>(),
        byte in any::<u8>(),
        kind in 0u8..4,
    ) {
        let (_, text) = &examples()[ex.index(examples().len())];
        let mut b = text.as_bytes().to_vec();
        let i = at.index(b.len());
        match kind {
            0 => b.truncate(i),
            1 => b.insert(i, byte),
            2 => b[i] = byte,
            _ => {
                let start = text[..i].rfind('\n').map_or(0, |p| p + 1);
                let end = text[i..].find('\n').map_or(text.len(), |p| i + p + 1);
                let line = b[start..end].to_vec();
                b.splice(end..end, line);
            }
        }
        // Job text comes from a file read as UTF-8: invalid bytes never reach the parser.
        if let Ok(s) = String::from_utf8(b) {
            let _ = exercise_timed(s);
        }
    }
}

#[test]
fn unknown_key_is_rejected_with_line_and_column() {
    let text = example("01-");
    let typo = text.replacen("v_max", "v_mx", 1);
    let line = typo.lines().position(|l| l.starts_with("v_mx")).unwrap() + 1;
    let e = JobSpec::from_toml(&typo).unwrap_err().to_string();
    assert!(e.contains("v_mx"), "{e}");
    assert!(e.contains(&format!("line {line}, column 1")), "{e}");
    assert!(!e.contains('\n'), "one line: {e}");
    // Misspelt table names and keys in nested tables are caught the same way.
    for (from, to) in [("[output]", "[outptu]"), ("l2 =", "l_2 =")] {
        let bad = text.replacen(from, to, 1);
        let e = JobSpec::from_toml(&bad).unwrap_err().to_string();
        let word = to.trim_matches(['[', ']', ' ', '=']);
        assert!(e.contains(word) && e.contains("line "), "{e}");
    }
}

/// An array with more numbers than its key takes is refused like one with fewer,
/// naming the line and the key (found by review: serde's fixed-size arrays read the
/// first numbers and toml ignored the rest, so `tool = [0.02, 0.0, 0.05]`, meant as a
/// height offset too, planned as `[0.02, 0.0]`).
#[test]
fn an_array_longer_than_its_key_takes_is_refused() {
    const ARM: &str = "[arm]\nl1 = 0.30\nl2 = 0.25\n";
    const LINE: &str =
        "[path]\ntype = \"line\"\nfrom = [0.25, 0.15, 0.05]\nto = [-0.10, 0.35, 0.20]\n";
    const PROFILE: &str = "[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n";
    let good = format!("{ARM}{LINE}{PROFILE}");
    JobSpec::from_toml(&good).unwrap();
    let spline = "[path]\ntype = \"spline\"\npoints = [[0.25, 0.15, 0.05], [0.1, 0.3, 0.1, 9.0], [-0.1, 0.35, 0.2]]\n";
    let param = "[path]\ntype = \"parametric\"\nx = \"0.2\"\ny = \"0.2 + 0.1*t\"\nz = \"0.1\"\nt = [0.0, 1.0, 2.0]\n";
    for (text, key, len, want) in [
        (
            format!("{ARM}tool = [0.02, 0.0, 0.05]\n{LINE}{PROFILE}"),
            "tool",
            3,
            2,
        ),
        (
            format!("{ARM}base = [0.0, 0.0, 0.1, 0.0]\n{LINE}{PROFILE}"),
            "base",
            4,
            3,
        ),
        (
            format!(
                "{ARM}[arm.limits]\nomega = [1.0, 2.0, 2.0, 2.0]\ntheta3 = [-3.0, 3.0, 0.0]\n{LINE}{PROFILE}"
            ),
            "omega",
            4,
            3,
        ),
        (
            good.replace(
                "from = [0.25, 0.15, 0.05]",
                "from = [0.25, 0.15, 0.05, 1.0]",
            ),
            "from",
            4,
            3,
        ),
        (format!("{ARM}{spline}{PROFILE}"), "points", 4, 3),
        (format!("{ARM}{param}{PROFILE}"), "t =", 3, 2),
    ] {
        let e = JobSpec::from_toml(&text).unwrap_err().to_string();
        let line = text.lines().position(|l| l.starts_with(key)).unwrap() + 1;
        assert!(
            e.contains(&format!(
                "invalid length {len}, expected an array of length {want}"
            )) && e.contains(&format!("line {line}")),
            "{e}"
        );
        assert!(!e.contains('\n'), "one line: {e}");
    }
    // Which point of a list.
    let e = JobSpec::from_toml(&format!("{ARM}{spline}{PROFILE}"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("item 1 of the list"), "{e}");
    // A string in a list of numbers is refused too (it was dropped unread).
    let e = JobSpec::from_toml(&format!(
        "{ARM}[arm.limits]\nomega = [1.0, 2.0, 2.0, \"x\"]\n{LINE}{PROFILE}"
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("omega") && e.contains("line 5"), "{e}");
}

/// |sin(θ2 − θ1)| is at most 1: an elbow threshold of 1 or more, which would refuse
/// every pose, is refused naming the key (found by review: 5 was accepted, and every
/// sample broke it); just below 1 is kept, and so is the radius's any size.
#[test]
fn an_elbow_threshold_of_one_or_more_is_refused() {
    let text = example("01-");
    for (value, ok) in [
        ("1.0", false),
        ("5", false),
        ("-0.1", false),
        ("0.999", true),
    ] {
        let job =
            format!("{text}\n[checks]\nsingularity_elbow = {value}\nsingularity_radius = 10.0\n");
        match Job::from_toml(&job) {
            Ok(_) => assert!(ok, "{value} was accepted"),
            Err(e) => {
                let e = e.to_string();
                assert!(!ok, "{value}: {e}");
                assert!(
                    e.contains("checks.singularity_elbow") && e.contains("[0, 1)"),
                    "{e}"
                );
            }
        }
    }
    // The run's own validation says the same.
    let (_, mut opts) = Job::from_toml(&text).unwrap().into_trajectory().unwrap();
    opts.thresholds.elbow = 1.0;
    let e = opts.validate().unwrap_err().to_string();
    assert!(
        e.contains("checks.singularity_elbow") && e.contains("[0, 1)"),
        "{e}"
    );
}

/// A job file is read only up to its size limit: a stream without end (`/dev/zero`)
/// is refused after 1 MiB (found by review: `check /dev/zero` read 2 GB before
/// running out of memory), a regular file by its size before it is read.
#[cfg(unix)]
#[test]
fn a_job_stream_is_read_only_up_to_the_size_limit() {
    use scara3d::io::{JobError, MAX_JOB_BYTES, read_job_text};
    match read_job_text(std::path::Path::new("/dev/zero")) {
        Err(e @ JobError::TooLarge { exact: false, .. }) => {
            let m = e.to_string();
            assert!(m.contains("/dev/zero: more than 1048576 bytes"), "{m}");
        }
        other => panic!("{other:?}"),
    }
    let dir = std::env::temp_dir().join(format!("scara3d-big-job-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.toml");
    std::fs::write(&big, "#".repeat(MAX_JOB_BYTES as usize + 10)).unwrap();
    match read_job_text(&big) {
        Err(
            e @ JobError::TooLarge {
                exact: true, bytes, ..
            },
        ) => {
            assert_eq!(bytes, MAX_JOB_BYTES + 10);
            assert!(
                e.to_string().contains(": 1048586 bytes is too large"),
                "{e}"
            );
        }
        other => panic!("{other:?}"),
    }
    let small = dir.join("small.toml");
    std::fs::write(&small, "# at the limit\n").unwrap();
    assert_eq!(read_job_text(&small).unwrap(), "# at the limit\n");
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------------------------
// Formulas.

/// A parametric job around a reachable point, with `x` given by the formula.
fn parametric_job(x: &str, t: [f64; 2]) -> String {
    format!(
        "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\nx = {}\n\
         y = \"0.35 + 0.02*t\"\nz = \"0.1\"\nt = [{}, {}]\n\
         [profile]\ntype = \"polynomial-345\"\nduration = 2.0\n[output]\nrate = 20\n",
        toml_str(x),
        t[0],
        t[1]
    )
}

/// A spherical job about the shoulder with ρ given by the formula.
fn spherical_job(rho: &str) -> String {
    format!(
        "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"spherical\"\ncenter = [0, 0, 0]\n\
         rho = {}\nphi = \"1 + 0.2*t\"\ntheta = \"0.1\"\nt = [0, 1]\n\
         [profile]\ntype = \"cycloidal\"\nduration = 2.0\n[output]\nrate = 20\n",
        toml_str(rho)
    )
}

/// A TOML basic string holding `s` (escaped by the toml crate itself).
fn toml_str(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// Hostile formulas: domain errors, overflow, huge exponents, deep nesting, long
/// text, unicode.
fn hostile_formulas() -> Vec<String> {
    let mut v: Vec<String> = [
        "1/0",
        "1/(t - t)",
        "sqrt(-1)",
        "sqrt(t - 0.5)",
        "ln(0)",
        "ln(t)",
        "log10(t - 1)",
        "t^1e6",
        "t^-1e6",
        "(t+1)^1e6",
        "exp(1e6)",
        "exp(700*t)",
        "exp(exp(exp(t)))",
        "1e308*t",
        "1e308*1e308",
        "-1e308*10",
        "1e400",
        "tan(pi/2)",
        "asin(2)",
        "acosh(0)",
        "atanh(1)",
        "atan2(0, 0)",
        "0^0",
        "0^-1",
        "t^0.5",
        "pow(t, t)",
        "pow(-1, 0.5)",
        "hypot(0, 0)",
        "abs(t - 0.5)",
        "min(1/t, 2)",
        "max(t, 1e308)",
        "sin(1e300*t)",
        "1e-320*t",
        "5e-324",
        "0.1*sin(1e3*t)",
        "t €",
        "t\u{0}",
        "π",
        "t\n+1",
        "sin(t",
        "sin(t))",
        "foo(t)",
        "x",
        "",
        "   ",
        "2^3^4^5^6",
        "--------t",
        "1e",
        ".",
        "1..2",
        "atan2(t)",
        "pow(t, 1, 2)",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.push(format!("{}t{}", "(".repeat(70), ")".repeat(70)));
    v.push(format!("{}t{}", "sin(".repeat(200), ")".repeat(200)));
    v.push(format!("{}t", "-".repeat(1000)));
    v.push(vec!["t"; 3000].join("+"));
    v.push(vec!["0.0001*t"; 2000].join("+"));
    v.push("t".repeat(5000));
    v.push(format!("0.1{}", "*1".repeat(3000)));
    v.push(format!("{}t", "2^".repeat(300)));
    v
}

#[test]
fn hostile_formulas_fail_cleanly_in_both_formula_paths() {
    for f in hostile_formulas() {
        for (job, field) in [
            (parametric_job(&f, [0.0, 1.0]), "path.x"),
            (spherical_job(&f), "path.rho"),
        ] {
            let stage = exercise_timed(job.clone());
            if let Some(e) = stage.error() {
                // The error is about the broken formula (or its consequence) …
                let about_formula = e.contains(field) || e.starts_with("[path]");
                let downstream = matches!(stage, Stage::Trajectory(_) | Stage::Run(_));
                assert!(
                    about_formula || downstream,
                    "formula {f:?}: the error does not name {field}: {e}"
                );
            }
        }
    }
}

#[test]
fn domain_errors_report_the_parameter_value() {
    // sqrt(t - 0.5) is undefined below t = 0.5: the message says where, and the
    // formula is really undefined there.
    for (f, t0) in [
        ("sqrt(t - 0.5)", 0.0),
        ("ln(t - 0.25)", 0.0),
        ("asin(2*t)", 0.0),
    ] {
        let e = match exercise_timed(parametric_job(f, [t0, 1.0])) {
            Stage::Build(e) => e,
            other => panic!("{f}: {other:?}"),
        };
        assert!(e.contains("path.x") || e.contains(" in x"), "{e}");
        let u = number_after(&e, "at t = ").unwrap_or_else(|| panic!("{e}"));
        assert!((t0..=1.0).contains(&u), "{e}");
        let formula = Formula::parse(f, "t").unwrap();
        assert!(
            !formula.eval(u).is_finite(),
            "{f}: reported t = {u} but the formula is finite there"
        );
        // It is where the trouble begins: finite just before (asin(2t) from t = 0.5).
        if u > t0 {
            assert!(formula.eval(u - 1e-12).is_finite(), "{f}: t = {u}");
            assert!((u - 0.5).abs() < 1e-12, "{f}: t = {u}");
        }
        assert!(formula.check(u).is_err());
    }
    // A pole between the quadrature nodes: the place reported is next to it.
    let e = match exercise_timed(parametric_job("1/(t - 0.75)", [0.7, 1.0])) {
        Stage::Build(e) => e,
        other => panic!("{other:?}"),
    };
    let u = number_after(&e, "u = ").unwrap_or_else(|| panic!("{e}"));
    assert!((u - 0.75).abs() < 1e-3, "{e}");
    // The formula engine itself names the variable's value.
    let f = Formula::parse("sqrt(t - 1)", "t").unwrap();
    let e = f.check(0.25).unwrap_err().to_string();
    assert!(
        e.contains("sqrt of a negative number (-0.75)") && e.contains("t = 0.25"),
        "{e}"
    );
    let e = Formula::parse("ln(t)", "t")
        .unwrap()
        .check(0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("ln") && e.contains("t = 0"), "{e}");
    let e = Formula::parse("1/t", "t")
        .unwrap()
        .check(0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("division by zero") && e.contains("t = 0"), "{e}");
}

/// The number that follows the first `marker` in `text`.
fn number_after(text: &str, marker: &str) -> Option<f64> {
    let at = text.split(marker).nth(1)?;
    let num: String = at
        .chars()
        .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | '-' | 'e' | '+'))
        .collect();
    num.trim_end_matches('.').parse().ok()
}

/// Random formulas from a small grammar (with hostile leaves and deep nesting).
fn formula_strategy() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        Just("t".to_string()),
        Just("pi".to_string()),
        Just("0".to_string()),
        Just("1e308".to_string()),
        Just("1e-308".to_string()),
        (-1e3f64..1e3).prop_map(|x| format!("{x}")),
        (0u32..40).prop_map(|n| n.to_string()),
    ];
    leaf.prop_recursive(12, 200, 3, |inner| {
        let f1 = prop::sample::select(scara3d::expr::function_names());
        prop_oneof![
            (
                inner.clone(),
                inner.clone(),
                prop::sample::select(vec!["+", "-", "*", "/", "^"])
            )
                .prop_map(|(a, b, o)| format!("({a}){o}({b})")),
            (f1, inner.clone(), inner.clone()).prop_map(|(f, a, b)| {
                match f {
                    "atan2" | "pow" | "min" | "max" | "hypot" => format!("{f}({a}, {b})"),
                    _ => format!("{f}({a})"),
                }
            }),
            inner.prop_map(|a| format!("-{a}")),
        ]
    })
}

proptest! {
    #![proptest_config(seeded(300, 0xf0_4417))]

    /// Random formulas: the engine never panics, `eval` and `check` agree on whether
    /// the result is finite, and a check error names the variable's value.
    #[test]
    fn random_formulas_eval_and_check_agree(f in formula_strategy(), t in -3.0f64..3.0) {
        let src = f.clone();
        within_deadline(&src, move || {
            let Ok(formula) = Formula::parse(&f, "t") else { return };
            let j = formula.eval(t);
            let v = formula.value(t);
            assert!(v == j.v || (v.is_nan() && j.v.is_nan()), "{f}: {v} vs {}", j.v);
            match formula.check(t) {
                Ok(c) => {
                    assert!(c.is_finite(), "{f}: check Ok with non-finite {c:?}");
                }
                Err(e) => {
                    let m = e.to_string();
                    assert!(m.contains("t = "), "{f}: {m}");
                }
            }
        });
    }

    /// Random formulas as a parametric x(t) and a spherical rho(t), planned.
    #[test]
    fn random_formulas_in_jobs_fail_cleanly_or_plan_finite(
        f in formula_strategy(),
        spherical in any::<bool>(),
    ) {
        let job = if spherical {
            spherical_job(&format!("0.4 + 0.01*({f})"))
        } else {
            parametric_job(&format!("0.05*({f})"), [0.0, 1.0])
        };
        let _ = exercise_timed(job);
    }

    /// Arbitrary strings (unicode included) never panic the formula parser.
    #[test]
    fn arbitrary_strings_never_panic_the_parser(s in "\\PC{0,300}", t in -10.0f64..10.0) {
        if let Ok(f) = Formula::parse(&s, "t") {
            let _ = f.eval(t);
            let _ = f.check(t);
        } else if let Err(e) = Formula::parse(&s, "t") {
            assert!(!e.to_string().is_empty());
        }
    }
}

// ---------------------------------------------------------------------------------
// Resources.

#[test]
fn absurd_sample_counts_are_refused_before_any_work() {
    let line = example("01-");
    // 1e7 Hz over a slow motion: far more than the default 20 million samples.
    let slow = line
        .replace("v_max = 0.20", "v_max = 0.0001")
        .replace("rate = 1000", "rate = 1e7");
    let (traj, options) = JobSpec::from_toml(&slow)
        .unwrap()
        .build()
        .unwrap()
        .into_trajectory()
        .unwrap();
    let mut seen = 0u64;
    let e = within_deadline("refusal", move || {
        plan::run(
            &traj,
            &options,
            None,
            &mut |chunk, _| {
                seen += chunk.len() as u64;
                Ok(())
            },
            &mut |_, _| {},
        )
        .map(|_| seen)
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("samples") && e.contains("max_samples"), "{e}");
    assert!(e.contains("20000000"), "the limit is named: {e}");
}

#[test]
fn tiny_speed_gives_a_sane_refusal_message() {
    // A speed limit of 1e-300 m/s makes the motion last ~1e300 s: refused, with the
    // real limit and a readable message (not a 300-digit number).
    let line = example("01-");
    let text = line.replace("v_max = 0.20", "v_max = 1e-300");
    let e = match exercise_timed(text) {
        Stage::Run(e) | Stage::Build(e) => e,
        other => panic!("{other:?}"),
    };
    assert!(e.len() < 400, "message of {} characters: {e}", e.len());
    assert!(!e.contains(&u64::MAX.to_string()), "misleading limit: {e}");
}

// ---------------------------------------------------------------------------------
// Bugs found by the tests above and by the fuzzers, kept as regressions.

/// x jumps by 5 cm in the last 1e-5 of its domain (t^1e6): the quadrature cannot see
/// the jump, and the plan used to move the tool 5 cm between two samples at rest,
/// reporting "violations none". It must be refused, or reported as a violation.
#[test]
fn abrupt_formula_is_refused_not_planned_as_a_jump() {
    let job = parametric_job("0.05*t^1000000", [0.0, 1.0]);
    match exercise_timed(job) {
        Stage::Build(e) => assert!(e.starts_with("[path]"), "{e}"),
        Stage::Planned(_, v) => assert!(v.contains(&ViolationKind::ChordExceedsArc), "{v:?}"),
        other => panic!("{other:?}"),
    }
}

/// rho = t^1e6 moves the tool 1 m at the very end: it is not "zero length".
#[test]
fn abrupt_spherical_radius_is_not_called_zero_length() {
    match exercise_timed(spherical_job("t^1000000")) {
        Stage::Build(e) => assert!(!e.contains("zero length"), "{e}"),
        other => panic!("{other:?}"),
    }
}

/// Inputs whose arc length cannot be tabulated are refused within the deadline
/// (they used to take 5 to 12 s each). The first is a fuzzer find (timeout).
#[test]
fn untabulatable_paths_are_refused_quickly() {
    let fuzz_timeout = "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"parametric\"\n\
        x = \"0.10*sin(2*t)\"\ny = \"0.35 + 0.05*cos(3*t)\"\nz = \"0.10 + 0.05*sin(t)\"\n\
        t = [0.0, 85307179586]\n[profile]\ntype = \"polynomial-345\"\nduration = 680\n\
        [output]\nrate = 5000\n";
    let spline = examples()
        .iter()
        .find(|(n, _)| n.starts_with("08-"))
        .map(|(_, t)| t.replace("[0.00, 0.42, 0.08]", "[1e16, 0.42, 0.08]"))
        .unwrap();
    for job in [
        fuzz_timeout.to_string(),
        parametric_job("0.05*(-atanh(t))", [0.0, 1.0]),
        // Fuzzer "slow unit" (21 s): a pole of 1/sin(2t) at t = pi/2.
        parametric_job("0.10/sin(2*t)", [0.0, std::f64::consts::TAU]),
        parametric_job("0.1*sin(1e5*t)", [0.0, 6.3]),
        spline,
    ] {
        match exercise_timed(job.clone()) {
            Stage::Build(e) => assert!(e.starts_with("[path]"), "{e}"),
            other => panic!("{other:?}\n{job}"),
        }
    }
}

/// A limit given in degrees is reported under the key the user wrote, in degrees.
#[test]
fn deg_limits_are_named_as_written() {
    let helix = example("03-");
    for (from, to) in [
        ("theta1_deg = [-10, 120]", "theta1_deg = [nan, 120]"),
        ("theta1_deg = [-10, 120]", "theta1_deg = [120, -10]"),
        ("theta2_deg = [-120, 60]", "theta2_deg = [-120, inf]"),
    ] {
        let e = match exercise_timed(helix.replace(from, to)) {
            Stage::Build(e) => e,
            other => panic!("{other:?}"),
        };
        let key = to.split(' ').next().unwrap();
        assert!(e.contains(key), "{to}: {e}");
        assert!(
            e.contains("120") || e.contains("inf"),
            "{to}: values as written: {e}"
        );
    }
}

/// Fuzzer crash (formula target): `value` and `eval` disagreed on the sign of a zero
/// (`min(0, -0)` is a tie broken by derivatives only in `eval`). They agree as
/// numbers, which is what the contract needs; the sign of a zero is not asserted.
#[test]
fn fuzz_formula_min_max_tie_of_signed_zeros() {
    let src = std::str::from_utf8(&[
        109, 97, 120, 40, 116, 44, 53, 41, 32, 42, 32, 109, 105, 110, 40, 116, 44, 45, 48, 41,
    ])
    .unwrap();
    assert_eq!(src, "max(t,5) * min(t,-0)");
    let f = Formula::parse(src, "t").unwrap();
    for t in [0.0, -0.0, 0.5, -1.0] {
        let (v, j) = (f.value(t), f.eval(t));
        assert!(v == j.v, "t = {t}: value {v}, eval {}", j.v);
        assert_eq!(f.check(t).unwrap().v, j.v);
    }
}

/// A rate so low that 1/rate overflows: the second sample was at t = inf.
#[test]
fn denormal_rate_never_yields_an_infinite_time() {
    let line = example("01-");
    for rate in ["5e-324", "1e-310", "1e-300"] {
        let text = line.replace("rate = 1000", &format!("rate = {rate}"));
        // Refused when the job is loaded (naming the rate), or planned finitely.
        let job = match JobSpec::from_toml(&text).unwrap().build() {
            Err(e) => {
                let e = e.to_string();
                assert!(e.contains("output.rate") && e.len() < 200, "{e}");
                continue;
            }
            Ok(job) => job,
        };
        let (traj, options) = job.into_trajectory().unwrap();
        let r = plan::run(
            &traj,
            &options,
            None,
            &mut |chunk, _| {
                assert!(chunk.iter().all(|s| s.row().iter().all(|v| v.is_finite())));
                Ok(())
            },
            &mut |_, _| {},
        );
        if let Err(e) = r {
            assert!(e.to_string().contains("rate"), "{e}");
        }
    }
}

/// A helix start angle of 1e16 (or i64::MAX) lost all precision: the tool jumped
/// 13 cm between two samples of a smooth helix, with "violations none". Under the
/// radian key such an angle is now refused (beyond one turn: degrees under the radian
/// key, seventeenth session); under `start_angle_deg` it plans a smooth motion.
#[test]
fn huge_helix_start_angle_plans_a_smooth_motion() {
    let helix = example("03-");
    for angle in [
        "1e16",
        "9223372036854775807",
        "-9007199254740992",
        "6.2831853071795864e12",
    ] {
        let text = helix.replace("start_angle = 0.0", &format!("start_angle = {angle}"));
        match exercise_timed(text) {
            Stage::Build(e) => assert!(
                e.contains("path.start_angle = ") && e.contains("start_angle_deg"),
                "{e}"
            ),
            other => panic!("start_angle = {angle}: {other:?}"),
        }
        let text = helix.replace("start_angle = 0.0", &format!("start_angle_deg = {angle}"));
        match exercise_timed(text) {
            Stage::Planned(n, v) => {
                assert!(
                    n > 1 && !v.contains(&ViolationKind::ChordExceedsArc),
                    "{v:?}"
                )
            }
            // Reaching a joint limit at another start angle is a clean outcome.
            Stage::Run(e) | Stage::Trajectory(e) => assert!(!e.is_empty()),
            other => panic!("start_angle_deg = {angle}: {other:?}"),
        }
    }
}

/// The longest run of consecutive digits in `s`.
fn longest_digit_run(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

/// Numbers in messages print short (found by the hunter: turns = 1e300, a centre at
/// 1e300, t = [0, 1e300] and u_end = 1e300 printed s, u and p with hundreds of digits;
/// a gap of 0.01 m printed as 1.0000000000000009e-2 and a zero length as 0e0; v_max =
/// 1e-300 said "1.845e19 samples", u64::MAX from saturation, for the 2e300 samples of
/// a 5e298 s motion at 40 Hz: L / v_max + v_max / a_max = 0.05 / 1e-300 s).
#[test]
fn huge_and_tiny_numbers_in_messages_print_short() {
    let arm = "[arm]\nl1 = 0.30\nl2 = 0.25\n";
    let s_curve = "[profile]\ntype = \"s-curve\"\nv_max = 0.15\na_max = 0.8\nj_max = 8.0\n";
    let helix = "type = \"helix\"\nradius = 0.05\npitch = 0.02\n";
    let line = |from: &str, to: &str| format!("type = \"line\"\nfrom = {from}\nto = {to}\n");
    let cases: Vec<(String, &str, &str)> = vec![
        (
            format!("{helix}center = [0.0, 0.35, 0.1]\nturns = 1e300\n"),
            s_curve,
            "at s = ",
        ),
        (
            format!("{helix}center = [1e300, 0.35, 0.1]\nturns = 1\n"),
            s_curve,
            "p = (1e300, 0.350000, 0.100000) m",
        ),
        (
            "type = \"parametric\"\nx = \"0.2\"\ny = \"0.3 + 0.01*t\"\nz = \"0.1\"\nt = [0, 1e300]\n".into(),
            s_curve,
            "at s = ",
        ),
        (
            "type = \"bezier\"\npoints = [[0.2, 0.3, 0.1], [0.2, 0.35, 0.1]]\nu_end = 1e300\n".into(),
            s_curve,
            "at s = ",
        ),
        (
            format!(
                "type = \"composite\"\n[[path.segments]]\n{}[[path.segments]]\n{}",
                line("[0.2, 0.3, 0.1]", "[0.2, 0.35, 0.1]"),
                line("[0.2, 0.36, 0.1]", "[0.2, 0.4, 0.1]")
            ),
            s_curve,
            "a gap of 0.01 m",
        ),
        (
            line("[0.2, 0.3, 0.1]", "[0.2, 0.3, 0.1]"),
            s_curve,
            "the line path has zero length (0 m)",
        ),
        (
            line("[0.2, 0.3, 0.1]", "[0.2, 0.35, 0.1]"),
            "[profile]\ntype = \"trapezoidal\"\nv_max = 1e-12\na_max = 1.0\n",
            "2.000e12 samples (5.000e10 s at 40 Hz)",
        ),
        (
            line("[0.2, 0.3, 0.1]", "[0.2, 0.35, 0.1]"),
            "[profile]\ntype = \"trapezoidal\"\nv_max = 1e-300\na_max = 1.0\n",
            "profile.v_max = 1e-300 m/s is out of range: give a value between 1e-12 and 1e12 m/s",
        ),
    ];
    for (path, profile, want) in cases {
        let text = format!("{arm}[path]\n{path}{profile}");
        let stage = exercise(&text);
        let e = stage
            .error()
            .unwrap_or_else(|| panic!("planned: {stage:?}\njob:\n{text}"));
        assert!(
            longest_digit_run(e) <= 12 && e.len() < 700,
            "a long number in: {e}\njob:\n{text}"
        );
        assert!(e.contains(want), "got: {e}\nwant: {want}\njob:\n{text}");
    }
}
