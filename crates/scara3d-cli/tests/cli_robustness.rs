//! Robustness of the `scara3d` binary (issue 7): exit codes, one-line errors, absurd
//! sample counts refused before any work, output files that are never truncated or
//! replaced by a failed plan, the job file never overwritten, and mutated job files
//! that never make the binary panic or write a non-finite number.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_scara3d"))
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn example(prefix: &str) -> PathBuf {
    std::fs::read_dir(examples())
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with(prefix))
        })
        .unwrap_or_else(|| panic!("no example {prefix}*"))
}

fn example_text(prefix: &str) -> String {
    std::fs::read_to_string(example(prefix)).unwrap()
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("scara3d-cli-robust-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts the exit code and that stderr is exactly one line starting `error: `;
/// returns that line.
fn one_line_error(o: &Output, code: i32) -> String {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "stderr: {e}");
    assert!(e.starts_with("error: "), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "one line expected: {e}");
    assert!(e.len() > "error: ".len() + 5, "{e}");
    e
}

/// The hidden temporary output files (`.NAME.PID.tmp`) in `d`.
fn temp_files(d: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().ends_with(".tmp"))
        })
        .collect()
}

/// Waits (up to 30 s) until a temporary output file in `d` holds data, or `child`
/// has ended; true when one does.
fn wait_for_temp_data(d: &Path, child: &mut std::process::Child) -> bool {
    let start = std::time::Instant::now();
    while start.elapsed().as_secs() < 30 {
        if temp_files(d)
            .iter()
            .any(|t| std::fs::metadata(t).is_ok_and(|m| m.len() > 0))
        {
            return true;
        }
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    false
}

/// The names in a directory, sorted.
fn entries(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn exit_codes_success_failure_usage() {
    let d = tmp("codes");
    let out = d.join("ok.csv");
    let o = run(&["plan", s(&example("01-")), "-o", s(&out), "--rate", "50"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        o.stderr.is_empty(),
        "success prints nothing on stderr: {}",
        stderr(&o)
    );
    // Usage errors: 2 (clap's own, and the binary's checks of argument values).
    for args in [
        vec!["plan"],
        vec!["plan", s(&example("01-")), "--bogus"],
        vec!["plan", s(&example("01-")), "--rate", "abc"],
        vec!["frobnicate"],
        vec!["ik", "0.1", "0.2"],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).starts_with("error: "),
            "{args:?}: {}",
            stderr(&o)
        );
        // One line, as DESIGN says (clap's own took five: the error, the missing
        // argument, the usage and a hint, found by review).
        assert_eq!(
            stderr(&o).trim_end().lines().count(),
            1,
            "{args:?}: {}",
            stderr(&o)
        );
    }
    let o = run(&["ik", "0.1", "0.2"]);
    let e = stderr(&o);
    assert!(
        e.contains("<Z>") && e.contains("Usage: scara3d ik <X> <Y> <Z>"),
        "{e}"
    );
    // Help and version still print as clap prints them, with exit code 0.
    for args in [["plan", "--help"], ["--version", ""]] {
        let args: Vec<&str> = args.into_iter().filter(|a| !a.is_empty()).collect();
        let o = run(&args);
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        assert!(String::from_utf8_lossy(&o.stdout).lines().count() >= 1);
    }
    for args in [
        vec!["plan", s(&example("01-")), "--rate", "nan", "-o", s(&out)],
        vec!["plan", s(&example("01-")), "--rate=-5", "-o", s(&out)],
        vec!["plan", s(&example("01-")), "--rate", "1e9", "-o", s(&out)],
        vec![
            "plan",
            s(&example("01-")),
            "--max-samples",
            "0",
            "-o",
            s(&out),
        ],
        vec!["plan", s(&example("01-")), "-o", s(&d.join("out.txt"))],
        vec!["check", s(&example("01-")), "--rate", "inf"],
    ] {
        let e = one_line_error(&run(&args), 2);
        assert!(!e.contains("NaN") || e.contains("--rate NaN"), "{e}");
    }
    // A negative rate written as two arguments is the rate's value, not a flag.
    let e = one_line_error(
        &run(&["plan", s(&example("01-")), "--rate", "-1", "-o", s(&out)]),
        2,
    );
    assert!(
        e.contains("--rate -1.0 is invalid") && e.contains("[1e-6, 1e7]"),
        "{e}"
    );
    // Planning and validation failures: 1, one line.
    let bad = d.join("bad.toml");
    std::fs::write(&bad, example_text("01-").replace("l1 = 0.30", "l1 = -0.30")).unwrap();
    let e = one_line_error(&run(&["check", s(&bad)]), 1);
    assert!(e.contains("arm.l1 = -0.3"), "{e}");
    let far = d.join("far.toml");
    std::fs::write(
        &far,
        example_text("01-").replace("to = [-0.10, 0.35, 0.20]", "to = [2, 2, 2]"),
    )
    .unwrap();
    let e = one_line_error(&run(&["check", s(&far)]), 1);
    assert!(e.contains("reach"), "{e}");
    let e = one_line_error(&run(&["check", s(&d.join("missing.toml"))]), 1);
    assert!(e.contains("missing.toml"), "{e}");
    let e = one_line_error(&run(&["ik", "nan", "0", "0"]), 1);
    assert!(e.contains("NaN"), "{e}");
    one_line_error(&run(&["fk", "0", "0", "inf"]), 1);
}

#[test]
fn unknown_key_in_a_job_is_one_line_with_line_and_column() {
    let d = tmp("typo");
    let job = d.join("typo.toml");
    let text = example_text("01-").replacen("v_max", "v_mx", 1);
    let line = text.lines().position(|l| l.starts_with("v_mx")).unwrap() + 1;
    std::fs::write(&job, text).unwrap();
    let e = one_line_error(&run(&["check", s(&job)]), 1);
    assert!(
        e.contains("v_mx") && e.contains(&format!("line {line}, column 1")),
        "{e}"
    );
    // The line as written, not the library's snippet folded into " | " pieces.
    assert!(
        e.contains("(in `v_mx = 0.20`)") && !e.contains(" | "),
        "{e}"
    );
    // A wrong type and a syntax error: where, what, and the line.
    for (text, want) in [
        (
            "[arm]\nl1 = 0.3\nl2 = \"x\"\n",
            "line 3, column 6: invalid type: string \"x\", expected a number (in `l2 = \"x\"`)",
        ),
        (
            "[arm\nl1 = 0.3\n",
            "line 1, column 5: unclosed table, expected `]` (in `[arm`)",
        ),
    ] {
        std::fs::write(&job, text).unwrap();
        let e = one_line_error(&run(&["check", s(&job)]), 1);
        assert!(e.contains(want), "{e}");
    }
}

#[test]
fn absurd_sample_counts_are_refused_before_any_work_unless_raised() {
    let d = tmp("count");
    let out = d.join("out.csv");
    // 1e7 Hz over a 2.35 s line: 23.5 million samples, over the default limit.
    let e = one_line_error(
        &run(&["plan", s(&example("01-")), "--rate", "1e7", "-o", s(&out)]),
        1,
    );
    assert!(e.contains("samples") && e.contains("--max-samples"), "{e}");
    assert!(entries(&d).is_empty(), "{:?}", entries(&d));
    // A slow motion (v_max 1e-6 m/s: about 5 days) at the default rate: refused.
    let slow = d.join("slow.toml");
    std::fs::write(
        &slow,
        example_text("01-").replace("v_max = 0.20", "v_max = 1e-6"),
    )
    .unwrap();
    let e = one_line_error(&run(&["check", s(&slow)]), 1);
    assert!(e.contains("20000000"), "the limit is named: {e}");
    // The job's own limit is obeyed, and --max-samples raises it.
    let capped = d.join("capped.toml");
    std::fs::write(
        &capped,
        example_text("01-").replace("rate = 1000", "rate = 100\nmax_samples = 50"),
    )
    .unwrap();
    let e = one_line_error(&run(&["plan", s(&capped), "-o", s(&out)]), 1);
    assert!(e.contains("limit of 50"), "{e}");
    // Named after the job, as the job's other errors are (plan and check alike).
    assert!(
        e.starts_with(&format!("error: {}: the plan would produce", s(&capped))),
        "{e}"
    );
    let e = one_line_error(&run(&["check", s(&capped)]), 1);
    assert!(
        e.starts_with(&format!("error: {}: the plan would produce", s(&capped))),
        "{e}"
    );
    assert!(!out.exists());
    let o = run(&["plan", s(&capped), "-o", s(&out), "--max-samples", "1000"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
    assert!(rows > 50 && rows < 1000, "{rows}");
}

#[test]
fn failed_plans_never_touch_the_target_nor_leave_temp_files() {
    let d = tmp("atomic");
    let out = d.join("out.csv");
    let good = "a good file from an earlier run\n";
    // Limits broken: every sample is written to the temporary file, then the plan
    // fails at the end (no --allow-violations).
    let job = d.join("violating.toml");
    std::fs::write(
        &job,
        example_text("11-").replace("fit_joint_limits = true", "fit_joint_limits = false"),
    )
    .unwrap();
    for ext in ["csv", "json", "npy"] {
        let out = d.join(format!("out.{ext}"));
        std::fs::write(&out, good).unwrap();
        let e = one_line_error(&run(&["plan", s(&job), "-o", s(&out), "--rate", "200"]), 1);
        assert!(
            e.contains("violation") && e.contains("nothing written"),
            "{e}"
        );
        assert_eq!(std::fs::read_to_string(&out).unwrap(), good, "{ext}");
    }
    // An invalid job: nothing written.
    let bad = d.join("bad.toml");
    std::fs::write(
        &bad,
        example_text("01-").replace("a_max = 1.0", "a_max = nan"),
    )
    .unwrap();
    std::fs::write(&out, good).unwrap();
    let e = one_line_error(&run(&["plan", s(&bad), "-o", s(&out)]), 1);
    assert!(e.contains("a_max"), "{e}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), good);
    // Too many samples: refused before the file is opened.
    let e = one_line_error(
        &run(&["plan", s(&example("01-")), "-o", s(&out), "--rate", "1e7"]),
        1,
    );
    assert!(e.contains("samples"), "{e}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), good);
    // Only the jobs and the untouched targets remain: no temporary file.
    assert_eq!(
        entries(&d),
        [
            "bad.toml",
            "out.csv",
            "out.json",
            "out.npy",
            "violating.toml"
        ]
    );
    // A target whose directory does not exist: an error naming it, nothing created.
    let nowhere = d.join("no/such/dir/out.csv");
    let e = one_line_error(&run(&["plan", s(&example("01-")), "-o", s(&nowhere)]), 1);
    assert!(e.contains("no/such/dir/out.csv"), "{e}");
    assert!(!d.join("no").exists());
    // A target inside a file: said so (was "the folder … does not exist").
    let file = d.join("afile");
    std::fs::write(&file, "x").unwrap();
    let e = one_line_error(
        &run(&["plan", s(&example("01-")), "-o", s(&file.join("out.csv"))]),
        1,
    );
    assert!(e.contains("is a file, not a folder"), "{e}");
    std::fs::remove_file(&file).unwrap();
    // A target that is a directory.
    let dir_target = d.join("adir.csv");
    std::fs::create_dir(&dir_target).unwrap();
    let e = one_line_error(&run(&["plan", s(&example("01-")), "-o", s(&dir_target)]), 1);
    assert!(e.contains("adir.csv"), "{e}");
    assert!(dir_target.is_dir() && entries(&dir_target).is_empty());
}

#[test]
fn killed_plan_leaves_the_target_untouched() {
    let d = tmp("kill");
    let out = d.join("out.csv");
    let good = "a good file from an earlier run\n";
    std::fs::write(&out, good).unwrap();
    // A long plan: the helix at 2 MHz (about 15 million samples).
    let mut child = bin()
        .args([
            "plan",
            s(&example("03-")),
            "-o",
            s(&out),
            "--rate",
            "2e6",
            "--threads",
            "1",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the temporary file exists and has data, then kill the process.
    wait_for_temp_data(&d, &mut child);
    let _ = child.kill();
    let status = child.wait().unwrap();
    assert!(
        !status.success(),
        "the plan finished before it could be killed"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), good);
}

#[test]
fn refuses_to_write_over_the_job_file() {
    let d = tmp("self");
    let job = d.join("job.toml");
    let text = example_text("01-");
    std::fs::write(&job, &text).unwrap();
    let link = d.join("link.csv");
    #[cfg(unix)]
    std::os::unix::fs::symlink(&job, &link).unwrap();
    let sub = d.join("sub");
    std::fs::create_dir(&sub).unwrap();
    let dotted = sub.join("..").join("job.toml");
    let mut targets = vec![job.clone(), dotted];
    if link.exists() {
        targets.push(link);
    }
    for target in targets {
        let e = one_line_error(&run(&["plan", s(&job), "-o", s(&target)]), 2);
        assert!(e.contains("job file"), "{e}");
        assert_eq!(std::fs::read_to_string(&job).unwrap(), text);
    }
    // The default output name is the job's stem with .csv, never the job itself.
    let o = bin()
        .current_dir(&d)
        .args(["plan", "job.toml", "--rate", "20"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&job).unwrap(), text);
    assert!(d.join("job.csv").exists());
}

// ---------------------------------------------------------------------------------
// Mutated jobs through the binary.

const NASTY: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-308",
    "9223372036854775807",
    "\"0.3\"",
    "[]",
    "true",
];

/// Replaces the value of the `n`-th `key = value` line of `text` with `value`.
fn replace_value(text: &str, n: usize, value: &str) -> Option<(String, String)> {
    let lines: Vec<&str> = text.lines().collect();
    let assigns: Vec<usize> = (0..lines.len())
        .filter(|&i| {
            let l = lines[i].trim_start();
            !l.starts_with('#') && !l.starts_with('[') && l.contains(" = ")
        })
        .collect();
    let i = *assigns.get(n % assigns.len().max(1))?;
    let (key, rest) = lines[i].split_once(" = ")?;
    // Keep multi-line arrays well-formed: only single-line values are replaced.
    if rest.trim_start().starts_with('[') && !rest.contains(']') {
        return None;
    }
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    out[i] = format!("{key} = {value}");
    Some((out.join("\n") + "\n", key.trim().to_string()))
}

/// A fixed-seed xorshift64* generator: the sweep below is the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A nasty value in a key of an example, 48 times over (seeded): exit 0 or 1 (never
/// a panic's 101 or a signal), a one-line `error:` on failure and no file left, and
/// a CSV with only finite numbers on success.
#[test]
fn mutated_jobs_exit_cleanly_and_write_only_finite_numbers() {
    let mut names: Vec<PathBuf> = std::fs::read_dir(examples())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    names.sort();
    let mut rng = Rng(0x5ca7_a3d0_0c11_0007);
    let d = tmp("sweep");
    let (mut ok, mut failed) = (0, 0);
    for case in 0..48 {
        let text = std::fs::read_to_string(&names[rng.below(names.len())]).unwrap();
        let value = NASTY[rng.below(NASTY.len())];
        let Some((mutated, key)) = replace_value(&text, rng.below(1000), value) else {
            continue;
        };
        let job = d.join(format!("job{case}.toml"));
        std::fs::write(&job, &mutated).unwrap();
        let out = d.join(format!("out{case}.csv"));
        let o = run(&[
            "plan",
            s(&job),
            "-o",
            s(&out),
            "--rate",
            "20",
            "--max-samples",
            "5000",
        ]);
        match o.status.code() {
            Some(0) => {
                ok += 1;
                let csv = std::fs::read_to_string(&out).unwrap();
                for line in csv.lines().skip(1) {
                    for f in line.split(',') {
                        let x: f64 = f.parse().unwrap();
                        assert!(x.is_finite(), "{f} in {line}\njob:\n{mutated}");
                    }
                }
                std::fs::remove_file(&out).unwrap();
            }
            Some(1) => {
                failed += 1;
                let e = one_line_error(&o, 1);
                assert!(!out.exists(), "failed plan left {}", out.display());
                if value == "nan" {
                    assert!(e.contains(&key), "NaN in `{key}` but: {e}\n{mutated}");
                }
            }
            other => panic!("exit {other:?}: {}\njob:\n{mutated}", stderr(&o)),
        }
        std::fs::remove_file(&job).unwrap();
        assert!(entries(&d).is_empty(), "left behind: {:?}", entries(&d));
    }
    assert!(ok > 0 && failed > 0, "{ok} planned, {failed} refused");
}

// ---------------------------------------------------------------------------------
// Bugs found here, kept as regressions.

/// A plot that cannot be written is refused before the trajectory replaces a good
/// file (it used to write the CSV, then fail with exit 1 on the plot).
#[test]

fn unwritable_plot_fails_before_the_trajectory_is_written() {
    let d = tmp("plot");
    let out = d.join("out.csv");
    let good = "a good file from an earlier run\n";
    std::fs::write(&out, good).unwrap();
    let plot = d.join("no/such/dir/p.png");
    let e = one_line_error(
        &run(&[
            "plan",
            s(&example("01-")),
            "-o",
            s(&out),
            "--rate",
            "20",
            "--plot",
            s(&plot),
        ]),
        1,
    );
    assert!(e.contains("p.png"), "{e}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), good);
    assert_eq!(entries(&d), ["out.csv"]);
}

/// A motion of ~1e12 s (at the smallest v_max a profile takes): refused, naming the
/// real limit, in a readable line; a v_max below that range is refused naming it.
#[test]
fn endless_motion_is_refused_with_the_real_limit() {
    let d = tmp("endless");
    let job = d.join("endless.toml");
    for (v_max, want) in [
        ("1e-12", "20000000"),
        ("1e-300", "profile.v_max = 1e-300 m/s is out of range"),
    ] {
        std::fs::write(
            &job,
            example_text("01-").replace("v_max = 0.20", &format!("v_max = {v_max}")),
        )
        .unwrap();
        for cmd in ["check", "plan"] {
            let e = one_line_error(
                &run(&[cmd, s(&job), "-o", s(&d.join("o.csv"))]
                    [..if cmd == "check" { 2 } else { 4 }]),
                1,
            );
            assert!(e.contains(want), "{cmd}: {e}");
            assert!(e.len() < 400, "{cmd}: {} characters: {e}", e.len());
        }
    }
}

/// A missing job file is named once.
#[test]

fn missing_job_file_is_named_once() {
    let d = tmp("nojob");
    let job = d.join("nope.toml");
    let e = one_line_error(&run(&["check", s(&job)]), 1);
    assert_eq!(e.matches("nope.toml").count(), 1, "{e}");
}

/// Ctrl-C (SIGINT) or SIGTERM while a long plan is being written: the process ends
/// with 128 + the signal number, the partial output (the hidden temporary file) is
/// gone and an existing output keeps its old contents. Before, the temporary file
/// stayed behind.
#[cfg(unix)]
#[test]
fn an_interrupted_plan_leaves_no_partial_output() {
    // examples/07 slowed to about an hour: far longer than the test waits.
    let job = example_text("07")
        .replace("type = \"s-curve\"", "type = \"trapezoidal\"")
        .lines()
        .filter(|l| !l.starts_with("j_max"))
        .collect::<Vec<_>>()
        .join("\n")
        .replace("v_max = 0.30", "v_max = 0.0003");
    // (signal, exit code, whether stderr is closed before the signal: found by
    // review, the handler's message then panicked and the run went on to the end.)
    for (signal, code, closed) in [
        ("INT", 130, false),
        ("TERM", 143, false),
        ("HUP", 129, true),
    ] {
        let d = tmp(&format!("signal-{signal}"));
        let job_path = d.join("job.toml");
        std::fs::write(&job_path, &job).unwrap();
        let out = d.join("out.csv");
        std::fs::write(&out, "old contents").unwrap();
        let mut child = bin()
            .args([
                "plan",
                s(&job_path),
                "-o",
                s(&out),
                "--max-samples",
                "100000000",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until the temporary file exists and has data in it.
        assert!(
            wait_for_temp_data(&d, &mut child),
            "no temporary output appeared"
        );
        if closed {
            drop(child.stderr.take());
        }
        let status = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let output = child.wait_with_output().unwrap();
        let e = stderr(&output);
        assert_eq!(output.status.code(), Some(code), "SIG{signal}: {e}");
        if !closed {
            assert!(e.contains(&format!("interrupted by SIG{signal}")), "{e}");
        }
        assert!(
            temp_files(&d).is_empty(),
            "SIG{signal}: the temporary file is still there"
        );
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "old contents");
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// The hint of a refused plan: `--fit` where slowing down can cure what broke (a
/// peak above a limit; a change between samples if it is a peak), never for a
/// corner crossed at speed, nor once fitted.
#[test]
fn the_hint_names_fit_only_where_slowing_can_cure() {
    let d = tmp("hint");
    let out = d.join("out.csv");
    let fixable = d.join("fixable.toml");
    std::fs::write(
        &fixable,
        example_text("11-").replace("fit_joint_limits = true", "fit_joint_limits = false"),
    )
    .unwrap();
    let e = one_line_error(&run(&["plan", s(&fixable), "-o", s(&out)]), 1);
    assert!(e.contains("use --fit"), "{e}");
    let limits = "[arm]\nl1 = 0.30\nl2 = 0.25\n[arm.limits]\nalpha = [10.0, 10.0, 15.0]\n";
    let profile = "[profile]\ntype = \"s-curve\"\nv_max = 0.1\na_max = 1.0\nj_max = 10.0\n";
    for kink in ["abs(t - 0.44399)", "sqrt((t - 0.44399)*(t - 0.44399))"] {
        let job = d.join("corner.toml");
        std::fs::write(
            &job,
            format!("{limits}\n[path]\ntype = \"parametric\"\nx = \"0.25 - 0.4*t + 0.3*{kink}\"\ny = \"0.2 + 0.1*t\"\nz = \"0.05 + 0.05*t\"\nt = [0.0, 1.0]\n\n{profile}"),
        )
        .unwrap();
        let fitted = one_line_error(&run(&["plan", s(&job), "-o", s(&out), "--fit"]), 1);
        assert!(
            fitted.contains("the fitted motion still breaks these") && !fitted.contains("--fit"),
            "{fitted}"
        );
        let e = one_line_error(&run(&["plan", s(&job), "-o", s(&out)]), 1);
        if kink.starts_with("abs") {
            assert!(
                e.contains("jumps by")
                    && e.contains("slowing down does not cure")
                    && !e.contains("--fit"),
                "{e}"
            );
        } else {
            assert!(
                e.contains("between consecutive samples")
                    && e.contains("--fit slows down to the limits if it is a peak"),
                "{e}"
            );
        }
        assert!(!out.exists());
    }
}

/// Standard output on a full disk (`/dev/full`): a failing command still says why
/// and keeps its exit code, a succeeding one exits 1 with the write error (found by
/// review: a broken limit was reported as the write error).
#[cfg(target_os = "linux")]
#[test]
fn a_full_stdout_keeps_the_failure_or_reports_the_write() {
    let d = tmp("full");
    let job = d.join("slow-joints.toml");
    std::fs::write(
        &job,
        example_text("01-").replace("[path]", "[arm.limits]\nomega = [0.1, 0.1, 0.1]\n\n[path]"),
    )
    .unwrap();
    let full = |args: &[&str]| {
        bin()
            .args(args)
            .stdin(Stdio::null())
            .stdout(
                std::fs::OpenOptions::new()
                    .write(true)
                    .open("/dev/full")
                    .unwrap(),
            )
            .stderr(Stdio::piped())
            .output()
            .unwrap()
    };
    let o = full(&["check", s(&job)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("violation") && !e.contains("standard output"),
        "{e}"
    );
    let o = full(&["fk", "0.5", "-0.3", "1"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("cannot write to standard output"), "{e}");
}

/// The binary run with `args`, its standard output a pipe whose reader is gone.
fn run_with_closed_stdout(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    bin()
        .args(args)
        .stdin(Stdio::null())
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

/// Standard output closed before anything is printed (`scara3d … | head`): every
/// command that prints ends with 141 (128 + SIGPIPE) and nothing on stderr, never a
/// panic (Rust ignores SIGPIPE, so `println!` would panic with 101); `plan` has
/// written its output file in full by then.
#[test]
fn a_closed_stdout_ends_quietly_with_141() {
    let d = tmp("pipe");
    let out = d.join("line.csv");
    let line = example("01-");
    let cases: [Vec<&str>; 5] = [
        vec!["ik", "0.1", "0.3", "0.1", "--all"],
        vec!["fk", "0.5", "-0.3", "1", "--json"],
        vec!["jacobian", "0.5", "-0.3", "1"],
        vec!["check", s(&line)],
        vec!["plan", s(&line), "-o", s(&out)],
    ];
    for args in &cases {
        let o = run_with_closed_stdout(args);
        assert_eq!(o.status.code(), Some(141), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o), "", "{args:?}");
    }
    let text = std::fs::read_to_string(&out).unwrap();
    let expected = run(&["check", s(&line), "--json"]);
    let samples = String::from_utf8_lossy(&expected.stdout);
    let n: usize = samples
        .split("\"samples\":")
        .nth(1)
        .and_then(|r| r.split(',').next())
        .and_then(|v| v.parse().ok())
        .unwrap();
    assert_eq!(text.lines().count(), n + 1, "header and every sample");
}

/// A command that fails behind a closed standard output keeps its exit code and
/// its reason on stderr (found by review: a broken limit behind `| true` exited
/// 141 with nothing said, as a success would have); one that fails before printing
/// anything (a bad job) did so already.
#[test]
fn a_failure_behind_a_closed_stdout_still_says_why() {
    let d = tmp("pipe-fail");
    let out = d.join("line.csv");
    let job = d.join("slow-joints.toml");
    std::fs::write(
        &job,
        example_text("01-").replace("[path]", "[arm.limits]\nomega = [0.1, 0.1, 0.1]\n\n[path]"),
    )
    .unwrap();
    let bad = d.join("bad.toml");
    std::fs::write(&bad, example_text("01-").replace("l1 = 0.30", "l1 = -0.30")).unwrap();
    let cases: [(Vec<&str>, &str); 4] = [
        (vec!["check", s(&job)], "violation"),
        (vec!["plan", s(&job), "-o", s(&out)], "nothing written"),
        (vec!["check", s(&job), "--json"], "violation"),
        (vec!["check", s(&bad)], "l1"),
    ];
    for (args, reason) in &cases {
        let o = run_with_closed_stdout(args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert!(
            e.starts_with("error: ") && e.contains(reason),
            "{args:?}: {e}"
        );
        assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
    }
    assert!(!out.exists());
}

/// The plot never lands on a file the command reads or writes besides it: through
/// a link to the job file, to the trajectory's `-o` file (not there yet), or, for
/// `plot`, to its input CSV (found by review: each was overwritten, exit 0).
#[cfg(unix)]
#[test]
fn a_plot_through_a_link_never_overwrites_the_job_nor_the_trajectory() {
    use std::os::unix::fs::symlink;
    let d = tmp("plotlink");
    let job = d.join("job.toml");
    std::fs::write(&job, example_text("01-")).unwrap();
    symlink("job.toml", d.join("p.png")).unwrap();
    symlink("o.csv", d.join("q.png")).unwrap();
    let before = std::fs::read(&job).unwrap();
    let out = d.join("o.csv");
    let plan_with_plot = |plot: &str| {
        let plot = d.join(plot);
        one_line_error(
            &run(&["plan", s(&job), "-o", s(&out), "--plot", s(&plot)]),
            2,
        )
    };
    let e = plan_with_plot("p.png");
    assert!(e.contains("over the job file"), "{e}");
    let e = plan_with_plot("q.png");
    assert!(e.contains("are the same file"), "{e}");
    assert_eq!(std::fs::read(&job).unwrap(), before);
    assert!(!out.exists());
    // `plot` over its own input.
    let o = run(&["plan", s(&job), "-o", s(&out)]);
    assert!(o.status.success());
    let csv = std::fs::read(&out).unwrap();
    let e = one_line_error(&run(&["plot", s(&out), "-o", s(&d.join("q.png"))]), 2);
    assert!(e.contains("over the trajectory"), "{e}");
    assert_eq!(std::fs::read(&out).unwrap(), csv);
    let e = one_line_error(
        &run(&["plot", s(&out), "-o", s(&d.join("p.png")), "--arm", s(&job)]),
        2,
    );
    assert!(e.contains("over the arm file"), "{e}");
    assert_eq!(std::fs::read(&job).unwrap(), before);
}
