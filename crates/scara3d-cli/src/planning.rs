//! `plan` and `check`: load a job, plan it, check every sample, write and summarise.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use scara3d::io::{Format, Job, JobError, TrajectoryWriter, same_destination};
use scara3d::plan::{self, PlanError, RunOptions, Sample, Summary, Trajectory, ViolationKind};

use crate::Failure;

/// Options shared by `plan` and `check`.
#[derive(Debug, clap::Args)]
pub(crate) struct CommonArgs {
    /// The job file (TOML with [arm], [path], [profile]; optional [output], [checks]); `-` reads it from standard input.
    job: PathBuf,
    /// Sampling rate, Hz (default: [output] rate, else 1000).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    rate: Option<f64>,
    /// Slow the profile uniformly until every joint limit holds (as
    /// `fit_joint_limits = true` in [profile]).
    #[arg(long)]
    fit: bool,
    /// Allow more samples than the default limit of 20 million.
    #[arg(long, value_name = "N")]
    max_samples: Option<u64>,
    /// Worker threads for sampling, checking and (plan) formatting, 1 to 1024, of
    /// which at most 32 are started (default: one per core). The output is the same
    /// for any number.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
}

/// Arguments of `plan`.
#[derive(Debug, clap::Args)]
pub(crate) struct PlanArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Output file: .csv, .json or .npy (default: the job's name with .csv, in the
    /// current directory).
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Also draw the trajectory to this .png or .svg.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Write the output even when a limit is broken (the summary lists them); the
    /// command still ends with exit code 1 and the first violation on stderr.
    #[arg(long)]
    allow_violations: bool,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
}

/// Arguments of `check`.
#[derive(Debug, clap::Args)]
pub(crate) struct CheckArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
}

/// Loads the job, applies the command-line overrides and fits when asked.
fn prepare(a: &CommonArgs) -> Result<(Trajectory, RunOptions, bool), Failure> {
    // Read errors already name the file.
    let job = Job::load(&a.job).map_err(|e| match e {
        JobError::Read { .. } | JobError::TooLarge { .. } => Failure::failed(e),
        _ => Failure::failed(format!("{}: {e}", a.job.display())),
    })?;
    let (traj, mut options) = job
        .into_trajectory()
        .map_err(|e| Failure::failed(format!("{}: {e}", a.job.display())))?;
    if let Some(rate) = a.rate {
        if !(plan::MIN_RATE..=plan::MAX_RATE).contains(&rate) {
            return Err(Failure::usage(format!(
                "--rate {rate:?} is invalid: it must be a number of Hz in [1e-6, 1e7]"
            )));
        }
        options.rate = rate;
    }
    if let Some(n) = a.max_samples {
        if n == 0 {
            return Err(Failure::usage(
                "--max-samples 0 is invalid: it must be at least 1",
            ));
        }
        options.max_samples = n;
    }
    if let Some(n) = a.threads {
        if n == 0 || n > 1024 {
            return Err(Failure::usage(format!(
                "--threads {n} is invalid: it must be between 1 and 1024"
            )));
        }
        options.threads = n;
    }
    options.fit_joint_limits |= a.fit;
    let fitted = options.fit_joint_limits;
    let (traj, _passes) = plan::fit(traj, &options).map_err(|e| job_failure(&a.job, &e))?;
    Ok((traj, options, fitted))
}

/// A planning error, prefixed with the job file it concerns, as the job's own errors
/// are (found by review: the sample-count refusal named no file); an output file's
/// I/O error names that file instead.
fn job_failure(job: &Path, e: &PlanError) -> Failure {
    match e {
        PlanError::Io(_) => Failure::failed(e),
        _ => Failure::failed(format!("{}: {e}", job.display())),
    }
}

/// A progress bar on stderr that appears only when stderr is a terminal and the run
/// has already taken more than a second.
struct Progress {
    bar: Option<ProgressBar>,
    start: Instant,
    /// Whether stderr is a terminal, asked once (not once per chunk).
    terminal: bool,
}

impl Progress {
    fn new() -> Progress {
        Progress {
            bar: None,
            start: Instant::now(),
            terminal: std::io::stderr().is_terminal(),
        }
    }

    fn update(&mut self, done: u64, total: u64) {
        if self.bar.is_none() {
            if !self.terminal || self.start.elapsed() < Duration::from_secs(1) {
                return;
            }
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "{spinner} sampling [{bar:40}] {pos}/{len} samples ({eta} left)",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            bar.set_position(done);
        }
    }

    fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}

/// The failure of a plan that breaks limits; `wrote`, the files written anyway
/// (`--allow-violations`: the trajectory, then the plot), else empty.
fn violations_failure(summary: &Summary, wrote: &[&Path]) -> Failure {
    let first = summary
        .violations
        .first()
        .map(|v| v.to_string())
        .unwrap_or_default();
    let curable = |k: ViolationKind| k.cured_by_slowing();
    // A change between samples beyond a limit is a peak between them (which
    // fitting cures) or a jump (which it does not).
    let between = |k: ViolationKind| {
        matches!(
            k,
            ViolationKind::AccelerationBetweenSamples | ViolationKind::JerkBetweenSamples
        )
    };
    let any = |f: &dyn Fn(ViolationKind) -> bool| summary.violations.iter().any(|v| f(v.kind));
    let tail = match wrote {
        [_, ..] => format!("{} written anyway (--allow-violations)", joined(wrote, " and ")),
        [] if summary.fit_scale.is_some() => {
            "nothing written (the fitted motion still breaks these); use --allow-violations to write anyway".into()
        }
        [] if any(&curable) => {
            "nothing written; use --fit to slow down to the limits, or --allow-violations to write anyway".into()
        }
        [] if any(&between) => {
            "nothing written; --fit slows down to the limits if it is a peak between samples (not a corner), or use --allow-violations to write anyway".into()
        }
        [] => "nothing written (slowing down does not cure these); use --allow-violations to write anyway".into(),
    };
    Failure::failed(format!(
        "{} violation(s): {first}; {tail}",
        summary.violations.len()
    ))
}

/// `scara3d plan`.
pub(crate) fn plan(a: PlanArgs) -> Result<(), Failure> {
    let out = match &a.output {
        Some(p) => p.clone(),
        None if a.common.job == Path::new(scara3d::io::STDIN) => {
            return Err(Failure::usage(
                "plan - reads the job from standard input: name the output with -o FILE.csv (or .npy, .json)",
            ));
        }
        None => {
            let stem = a.common.job.file_stem().unwrap_or_default();
            PathBuf::from(stem).with_extension("csv")
        }
    };
    if same_destination(&out, &a.common.job) {
        return Err(Failure::usage(format!(
            "refusing to write the trajectory over the job file {}",
            a.common.job.display()
        )));
    }
    let format = Format::from_path(&out).map_err(Failure::usage)?;
    if let Some(p) = &a.plot {
        check_plot_extension(p)?;
        check_parent_dir(p, "--plot")?;
        if same_destination(p, &a.common.job) {
            return Err(Failure::usage(format!(
                "refusing to write the plot over the job file {}",
                a.common.job.display()
            )));
        }
        if same_destination(p, &out) {
            return Err(Failure::usage(format!(
                "--plot {} and -o {} are the same file: give the plot a file of its own",
                p.display(),
                out.display()
            )));
        }
    }
    check_parent_dir(&out, "-o")?;
    let (traj, options, fitted) = prepare(&a.common)?;
    let job = a.common.job.as_path();
    let count = traj
        .sample_count(options.rate)
        .map_err(|e| job_failure(job, &e))?;
    plan::guard_count(&traj, &options).map_err(|e| job_failure(job, &e))?;
    let mut writer = TrajectoryWriter::create(&out, format, count).map_err(Failure::failed)?;
    let mut plot = PlotCollector::new(a.plot.is_some());
    let mut progress = Progress::new();
    let encode =
        move |first: u64, samples: &[Sample], out: &mut Vec<u8>| format.encode(first, samples, out);
    let outcome = plan::run(
        &traj,
        &options,
        Some(&encode),
        &mut |samples, bytes| {
            for s in samples {
                plot.push(s)?;
            }
            writer
                .write_encoded(bytes, samples.len() as u64)
                .map_err(PlanError::from)
        },
        &mut |d, t| progress.update(d, t),
    );
    progress.finish();
    let outcome = outcome.map_err(|e| job_failure(job, &e))?;
    let summary = Summary::new(&traj, &outcome, options.rate, fitted);
    if !summary.violations.is_empty() && !a.allow_violations {
        drop(writer);
        print_summary(&summary, a.json, &[]);
        return Err(violations_failure(&summary, &[]));
    }
    // The plot first: if it fails, the trajectory is not written either (and an
    // earlier file at the target stays as it was).
    if let Some(p) = &a.plot {
        let title = format!(
            "{} — {} path, {} profile",
            a.common.job.display(),
            traj.path().kind(),
            traj.profile().kind()
        );
        plot.render(&traj, title, p)?;
    }
    let json = summary.to_json();
    writer
        .finish((format == Format::Json).then_some(json.as_str()))
        .map_err(Failure::failed)?;
    let wrote: Vec<&Path> = std::iter::once(out.as_path())
        .chain(a.plot.as_deref())
        .collect();
    print_summary(&summary, a.json, &wrote);
    if !summary.violations.is_empty() {
        return Err(violations_failure(&summary, &wrote));
    }
    Ok(())
}

/// `scara3d check`.
pub(crate) fn check(a: CheckArgs) -> Result<(), Failure> {
    let (traj, options, fitted) = prepare(&a.common)?;
    let mut progress = Progress::new();
    let outcome = plan::run(&traj, &options, None, &mut |_, _| Ok(()), &mut |d, t| {
        progress.update(d, t)
    });
    progress.finish();
    let outcome = outcome.map_err(|e| job_failure(&a.common.job, &e))?;
    let summary = Summary::new(&traj, &outcome, options.rate, fitted);
    print_summary(&summary, a.json, &[]);
    if !summary.violations.is_empty() {
        return Err(Failure::failed(format!(
            "{} violation(s): {}",
            summary.violations.len(),
            summary.violations[0]
        )));
    }
    Ok(())
}

/// The paths, shown, between `sep`.
fn joined(paths: &[&Path], sep: &str) -> String {
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    names.join(sep)
}

/// The summary, after the files written (the trajectory, then the plot).
fn print_summary(summary: &Summary, json: bool, wrote: &[&Path]) {
    if json {
        outln!("{}", summary.to_json());
    } else {
        if !wrote.is_empty() {
            outln!("wrote       {}", joined(wrote, ", "));
        }
        outln!("{summary}");
    }
}

/// Fails early, before any planning, when the folder of an output does not exist.
pub(crate) fn check_parent_dir(p: &Path, option: &str) -> Result<(), Failure> {
    match p.parent() {
        Some(d) if !d.as_os_str().is_empty() && !d.is_dir() => Err(Failure::failed(format!(
            "{option} {}: {} {}",
            p.display(),
            d.display(),
            if d.exists() {
                "is a file, not a folder"
            } else {
                "is not an existing folder"
            }
        ))),
        _ => Ok(()),
    }
}

fn check_plot_extension(p: &Path) -> Result<(), Failure> {
    let ext = p
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") | Some("svg") => Ok(()),
        _ => Err(Failure::usage(format!(
            "--plot {}: the file name must end in .png or .svg",
            p.display()
        ))),
    }
}

/// Collects a bounded, extreme-preserving selection of the samples for the plot.
struct PlotCollector {
    data: Option<scara3d::plot::PlotDecimator>,
}

impl PlotCollector {
    fn new(enabled: bool) -> PlotCollector {
        PlotCollector {
            data: enabled.then(scara3d::plot::PlotDecimator::new),
        }
    }

    fn push(&mut self, s: &Sample) -> Result<(), PlanError> {
        if let Some(d) = &mut self.data {
            let j = &s.joints;
            d.push_with_jerk(
                s.t,
                s.cart.p.into(),
                j.q.into(),
                [j.qd.into(), j.qdd.into(), j.qddd.into()],
            )
            .map_err(|e| PlanError::Output(e.to_string()))?;
        }
        Ok(())
    }

    fn render(self, traj: &Trajectory, title: String, out: &Path) -> Result<(), Failure> {
        let Some(data) = self.data else { return Ok(()) };
        let arm = traj.arm();
        let options = scara3d::plot::PlotOptions {
            limits: scara3d::plot::PlotLimits::from(&arm.limits),
            arm: Some(scara3d::plot::ArmGeometry {
                l1: arm.l1,
                l2: arm.l2,
                base: arm.base.into(),
                tool: [arm.tool.d_r, arm.tool.d_z],
            }),
            title: Some(title),
            ..Default::default()
        };
        scara3d::plot::render(&data.finish(), &options, out).map_err(Failure::failed)
    }
}
