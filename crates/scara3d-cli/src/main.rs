//! `scara3d`: the command-line interface. It parses arguments, calls the library and
//! prints; all logic lives in the `scara3d` crate.
//!
//! Exit codes: 0 success, 1 a planning or validation failure, 2 a usage error, and
//! 128 + the signal number after SIGINT, SIGTERM or SIGHUP (130 for Ctrl-C), which
//! delete any partial output first: an interrupted run leaves no temporary file and
//! never replaces an existing output; 141 (128 + SIGPIPE) when standard output is
//! closed before everything is printed (`scara3d … | head`) and the command
//! otherwise succeeded, after any output file has been written. A command that
//! fails keeps its own exit code and its reason on stderr whether or not standard
//! output is still open (found by review: a broken limit behind `| true` exited 141
//! with nothing said).
#![allow(clippy::print_stdout, clippy::print_stderr)]

/// `println!` for a standard output that may be a closed pipe, where `println!`
/// panics (Rust ignores SIGPIPE): once a write finds the pipe closed, nothing more
/// is written to it and the command goes on to its end, where `main` exits with 141
/// (128 + SIGPIPE, as a shell reports a process that SIGPIPE ended) if it succeeded,
/// else with its own failure. Any other write error (a full disk) is kept the same
/// way: the command goes on, and ends with its own failure if it has one, else with
/// 1 and the write error on stderr (found by review: a broken limit with standard
/// output on a full disk was reported as the write error).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if !$crate::stdout_gone() {
            if let Err(e) = writeln!(std::io::stdout().lock(), $($arg)*) {
                $crate::stdout_failed(e);
            }
        }
    }};
}

mod arm_args;
mod kin;
mod planning;
mod plotting;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Exact motion planning for 3D SCARA arms.
#[derive(Debug, Parser)]
#[command(name = "scara3d", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Plan a job: sample the joint trajectory and write it (CSV, JSON or NPY).
    Plan(planning::PlanArgs),
    /// Plan and check a job without writing samples; print the summary.
    Check(planning::CheckArgs),
    /// Inverse kinematics: joint angles that put the tool at X Y Z (m).
    Ik(kin::IkArgs),
    /// Forward kinematics: tool position for joint angles T1 T2 T3 (rad).
    Fk(kin::FkArgs),
    /// The Jacobian J, its inverse, its derivative J̇ and det J at T1 T2 T3.
    Jacobian(kin::JacobianArgs),
    /// Plot a trajectory CSV (joint angles, velocities, accelerations, jerks; the path in 3D).
    Plot(plotting::PlotArgs),
}

/// A failure to report: the one-line reason and the exit code.
pub(crate) struct Failure {
    /// 1 for a planning or validation failure, 2 for a usage error.
    pub(crate) code: u8,
    /// One line (a longer diagnostic may follow on later lines).
    pub(crate) message: String,
}

impl Failure {
    /// A planning or validation failure (exit code 1).
    pub(crate) fn failed(message: impl std::fmt::Display) -> Self {
        Failure {
            code: 1,
            message: message.to_string(),
        }
    }

    /// A usage error (exit code 2).
    pub(crate) fn usage(message: impl std::fmt::Display) -> Self {
        Failure {
            code: 2,
            message: message.to_string(),
        }
    }
}

impl From<scara3d::Error> for Failure {
    fn from(e: scara3d::Error) -> Self {
        Failure::failed(e)
    }
}

/// On SIGINT, SIGTERM or SIGHUP: delete the temporary files of the outputs being
/// written and end with 128 + the signal number, as a shell reports a process the
/// signal killed.
#[cfg(unix)]
fn remove_partial_output_on_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    use std::io::Write;
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    // Should the thread not start, `signals` is dropped with the closure and the
    // default actions come back.
    let _ = std::thread::Builder::new()
        .name("scara3d-signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let removed = scara3d::io::remove_temporary_files();
                let name = match signal {
                    SIGINT => "SIGINT",
                    SIGTERM => "SIGTERM",
                    _ => "SIGHUP",
                };
                // Not `eprintln!`: it panics when stderr is gone (SIGHUP from a closed
                // terminal), and this thread must reach the exit.
                let what = if removed > 0 {
                    ": the partial output was deleted"
                } else {
                    ""
                };
                let _ = writeln!(std::io::stderr(), "interrupted by {name}{what}");
                std::process::exit(128 + signal);
            }
        });
}

/// The first failed write to standard output: `None` while every write succeeded.
static STDOUT_ERROR: std::sync::OnceLock<std::io::Error> = std::sync::OnceLock::new();

/// Whether a write to standard output has failed (see `outln!`).
pub(crate) fn stdout_gone() -> bool {
    STDOUT_ERROR.get().is_some()
}

/// After a failed write to standard output (see `outln!`): the error is kept (the
/// first one) and the command goes on; `main` reports it at the end.
pub(crate) fn stdout_failed(e: std::io::Error) {
    let _ = STDOUT_ERROR.set(e);
}

/// A command line clap refuses: help and version as clap prints them; any other
/// error as one line on stderr (DESIGN: a one-line reason), its lines folded in
/// (found by review: `ik 0 0.3` printed five lines), exit code 2.
fn usage_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    use std::io::Write;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        e.exit();
    }
    let text = e.render().to_string();
    let mut line = String::new();
    for l in text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("For more information"))
    {
        if !line.is_empty() {
            // A new sentence before "Usage:" and "tip:", else the list goes on.
            let new = l.starts_with("Usage:") || l.starts_with("tip:");
            line.push_str(if new { "; " } else { " " });
        }
        line.push_str(l);
    }
    let line = line.strip_prefix("error: ").unwrap_or(&line);
    let _ = writeln!(std::io::stderr(), "error: {line} (see --help)");
    ExitCode::from(2)
}

/// A negative number written with a signed exponent (`-1e-5`, `-2.5E+3`) in its
/// plain decimal form (`-0.00001`, `-2500`: Rust's `Display`, which reads back as
/// the same double): clap takes a negative number for a value only without a sign
/// in its exponent, and refused `ik 0.3 -1e-5 0.1` as an unknown option `-1`
/// (found by review). Any other argument is passed as it is (a negative number with
/// an unsigned exponent comes out in the plain form too: the same double).
fn plain_negative_number(arg: std::ffi::OsString) -> std::ffi::OsString {
    let Some(text) = arg.to_str() else {
        return arg;
    };
    if !text.starts_with('-') || !text.contains(['e', 'E']) {
        return arg;
    }
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => v.to_string().into(),
        _ => arg,
    }
}

fn main() -> ExitCode {
    #[cfg(unix)]
    remove_partial_output_on_signals();
    let cli = match Cli::try_parse_from(std::env::args_os().map(plain_negative_number)) {
        Ok(cli) => cli,
        Err(e) => return usage_error(e),
    };
    let result = match cli.command {
        Command::Plan(a) => planning::plan(a),
        Command::Check(a) => planning::check(a),
        Command::Ik(a) => kin::ik(a),
        Command::Fk(a) => kin::fk(a),
        Command::Jacobian(a) => kin::jacobian(a),
        Command::Plot(a) => plotting::plot(a),
    };
    match (result, STDOUT_ERROR.get()) {
        (Ok(()), None) => ExitCode::SUCCESS,
        (Ok(()), Some(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::from(141),
        (Ok(()), Some(e)) => {
            use std::io::Write;
            let _ = writeln!(
                std::io::stderr(),
                "error: cannot write to standard output: {e}"
            );
            ExitCode::from(1)
        }
        (Err(f), _) => {
            // Not `eprintln!`, which panics when stderr is closed.
            use std::io::Write;
            let _ = writeln!(std::io::stderr(), "error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
