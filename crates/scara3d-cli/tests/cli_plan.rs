//! End-to-end tests of `scara3d plan` and `scara3d check` on the bundled examples.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_scara3d"))
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("scara3d-cli-plan-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn one_line_error(o: &Output, code: i32) -> String {
    assert_eq!(o.status.code(), Some(code), "stderr: {}", stderr(o));
    let e = stderr(o);
    assert!(e.starts_with("error: "), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "one line expected: {e}");
    e
}

const HEADER: &str =
    "t,s,x,y,z,vx,vy,vz,ax,ay,az,theta1,theta2,theta3,omega1,omega2,omega3,alpha1,alpha2,alpha3";

#[test]
fn plan_writes_the_csv_contract_and_a_summary() {
    let d = tmp("csv");
    let out = d.join("helix.csv");
    let job = examples().join("03-helix.toml");
    let o = run(&[
        "plan",
        job.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--rate",
        "200",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    for word in ["length", "duration", "samples", "FK(q)", "violations  none"] {
        assert!(stdout.contains(word), "summary lacks {word}: {stdout}");
    }
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with(HEADER));
    let mut rows = 0;
    for line in lines {
        let fields: Vec<f64> = line.split(',').map(|f| f.parse::<f64>().unwrap()).collect();
        assert_eq!(fields.len(), 27);
        assert!(fields.iter().all(|v| v.is_finite()));
        rows += 1;
    }
    assert!(rows > 500, "{rows}");
}

#[test]
fn check_json_has_the_documented_keys() {
    let job = examples().join("03-helix.toml");
    let o = run(&["check", job.to_str().unwrap(), "--json", "--rate", "100"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in [
        "length",
        "duration",
        "samples",
        "max_position_error",
        "singularity_margin",
        "violations",
    ] {
        assert!(v.get(k).is_some(), "missing {k}: {v}");
    }
    for k in ["peak_omega", "peak_alpha"] {
        assert_eq!(v[k].as_array().unwrap().len(), 3, "{k}");
    }
    assert!(v.get("fit_scale").is_none());
    assert!(v["max_position_error"].as_f64().unwrap() < 1e-9);
    let o = run(&[
        "check",
        examples().join("11-fit-limits.toml").to_str().unwrap(),
        "--json",
        "--rate",
        "100",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let scale = v["fit_scale"].as_f64().unwrap();
    assert!(scale > 0.0 && scale < 1.0, "{scale}");
}

#[test]
fn plan_json_and_npy_outputs() {
    let d = tmp("formats");
    let job = examples().join("01-line.toml");
    let json = d.join("a.json");
    let o = run(&[
        "plan",
        job.to_str().unwrap(),
        "-o",
        json.to_str().unwrap(),
        "--rate",
        "100",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["columns"][0], "t");
    let n = v["samples"].as_array().unwrap().len() as u64;
    assert_eq!(v["summary"]["samples"].as_u64().unwrap(), n);
    let npy = d.join("a.npy");
    let o = run(&[
        "plan",
        job.to_str().unwrap(),
        "-o",
        npy.to_str().unwrap(),
        "--rate",
        "100",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&npy).unwrap();
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let hlen = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((bytes.len() - 10 - hlen) as u64, n * 27 * 8);
}

#[test]
fn failures_exit_nonzero_with_one_line_and_leave_files_alone() {
    let d = tmp("fail");
    // Unknown output extension: usage error.
    let job = examples().join("01-line.toml");
    let o = run(&[
        "plan",
        job.to_str().unwrap(),
        "-o",
        d.join("a.txt").to_str().unwrap(),
    ]);
    let e = one_line_error(&o, 2);
    assert!(e.contains(".csv"), "{e}");
    // Writing over the job file is refused and the job is untouched.
    let copy = d.join("job.toml");
    std::fs::copy(&job, &copy).unwrap();
    let before = std::fs::read(&copy).unwrap();
    let o = run(&["plan", copy.to_str().unwrap(), "-o", copy.to_str().unwrap()]);
    let e = one_line_error(&o, 2);
    assert!(e.contains("job file"), "{e}");
    assert_eq!(std::fs::read(&copy).unwrap(), before);
    // A bad job: exit 1, the reason names the key.
    let bad = d.join("bad.toml");
    std::fs::write(
        &bad,
        std::fs::read_to_string(&job)
            .unwrap()
            .replace("v_max", "v_mx"),
    )
    .unwrap();
    let good = d.join("good.csv");
    std::fs::write(&good, "precious").unwrap();
    let o = run(&["plan", bad.to_str().unwrap(), "-o", good.to_str().unwrap()]);
    let e = one_line_error(&o, 1);
    assert!(e.contains("v_mx"), "{e}");
    assert_eq!(std::fs::read_to_string(&good).unwrap(), "precious");
    // Missing job file.
    let o = run(&["check", d.join("nope.toml").to_str().unwrap()]);
    one_line_error(&o, 1);
}

#[test]
fn a_broken_limit_writes_nothing_unless_allowed() {
    let d = tmp("limits");
    let job = std::fs::read_to_string(examples().join("11-fit-limits.toml"))
        .unwrap()
        .replace("fit_joint_limits = true", "fit_joint_limits = false");
    let path = d.join("fast.toml");
    std::fs::write(&path, job).unwrap();
    let out = d.join("fast.csv");
    let o = run(&[
        "plan",
        path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--rate",
        "100",
    ]);
    let e = one_line_error(&o, 1);
    assert!(e.contains("violation") && e.contains("t = "), "{e}");
    assert!(!out.exists());
    let o = run(&[
        "plan",
        path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--rate",
        "100",
        "--fit",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.exists());
    let o = run(&["check", path.to_str().unwrap(), "--rate", "100"]);
    one_line_error(&o, 1);
}

#[test]
fn plan_with_plot_writes_a_png() {
    let d = tmp("plot");
    let out = d.join("h.csv");
    let png = d.join("h.png");
    let job = examples().join("03-helix.toml");
    let o = run(&[
        "plan",
        job.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--rate",
        "100",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    // The summary names both files (found by review: the plot went unmentioned).
    let stdout = String::from_utf8_lossy(&o.stdout);
    let first = stdout.lines().next().unwrap_or("");
    assert_eq!(
        first,
        format!("wrote       {}, {}", out.display(), png.display()),
        "{stdout}"
    );
}

/// A velocity peak between coarse output samples (the spline's |ω1| peaks at
/// 0.3929 rad/s, between the 10 Hz samples) is refused, said to lie between the
/// samples, and nothing is written; the summary names the denser grid.
#[test]
fn a_peak_between_coarse_samples_is_refused() {
    let d = tmp("coarse");
    let job = std::fs::read_to_string(examples().join("07-spline.toml"))
        .unwrap()
        .replace(
            "l2 = 0.25\n",
            "l2 = 0.25\n[arm.limits]\nomega = [0.39, 5.0, 5.0]\n",
        );
    let path = d.join("coarse.toml");
    std::fs::write(&path, job).unwrap();
    let out = d.join("coarse.csv");
    let args = ["plan", path.to_str().unwrap(), "-o", out.to_str().unwrap()];
    let o = run(&[&args[..], &["--rate", "10"]].concat());
    let e = one_line_error(&o, 1);
    assert!(
        e.contains("|omega1| = 0.3929") && e.contains("only between the output samples"),
        "{e}"
    );
    assert!(e.contains("--fit"), "{e}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("samples     37 at 10 Hz; also checked at ")
            && stdout.contains(" instants of denser grids"),
        "{stdout}"
    );
    assert!(!out.exists());
    // Fitted, it passes at the same rate.
    let o = run(&[&args[..], &["--rate", "10", "--fit"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.exists());
}

/// A step of a joint velocity (a corner) or acceleration (a trapezoid with jerk
/// limits) makes the next quantity infinite at an instant: the summary's table says
/// so (∞ and the instant, no positive margin; in JSON `step_at` and a `null`
/// margin) where it printed the finite peaks beside the violation, `--fit` says it
/// cannot cure them, and the jumps are placed at their instants, never before the
/// start, without words about output samples (found by review).
#[test]
fn infinite_rates_at_steps_are_shown_as_such() {
    let d = tmp("steps");
    let line = std::fs::read_to_string(examples().join("01-line.toml"))
        .unwrap()
        .replace(
            "reach = \"front\"\n",
            "reach = \"front\"\n[arm.limits]\njerk = [1000.0, 1000.0, 1000.0]\n",
        );
    let trap = d.join("trap.toml");
    std::fs::write(&trap, line).unwrap();
    let corner = d.join("corner.toml");
    std::fs::write(
        &corner,
        "[arm]\nl1 = 0.30\nl2 = 0.25\n[path]\ntype = \"composite\"\n[[path.segments]]\ntype = \"line\"\nfrom = [0.2, 0.2, 0.1]\nto = [0.2, 0.3, 0.1]\n[[path.segments]]\ntype = \"line\"\nfrom = [0.2, 0.3, 0.1]\nto = [0.1, 0.3, 0.1]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n",
    )
    .unwrap();
    // A θ3 limit broken from the start: its first place is t = 0, not the start's
    // outer side at t = -1.8e-9 s.
    let start = d.join("start.toml");
    std::fs::write(
        &start,
        "[arm]\nl1 = 0.30\nl2 = 0.25\n[arm.limits]\ntheta3_deg = [-30, 30]\n[path]\ntype = \"line\"\nfrom = [0.2, 0.2, 0.1]\nto = [-0.1, 0.3, 0.1]\n[profile]\ntype = \"trapezoidal\"\nv_max = 0.2\na_max = 1.0\n",
    )
    .unwrap();
    let o = run(&["check", start.to_str().unwrap(), "--json"]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let v = &j["violations"][0];
    assert_eq!(v["kind"], "position", "{v}");
    assert_eq!(v["first"]["t"].as_f64(), Some(0.0), "{v}");
    // (job, the quantities that are infinite: their JSON keys and first steps'
    // times). The corner's trapezoid steps its acceleration from the start: the
    // jerk is infinite there first, with no jerk limit too.
    for (job, keys) in [
        (&trap, &[("jerk", 0.0)][..]),
        (&corner, &[("alpha", 0.6), ("jerk", 0.0)][..]),
    ] {
        let job = job.to_str().unwrap();
        let o = run(&["check", job]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        let text = String::from_utf8_lossy(&o.stdout).into_owned();
        let rows: Vec<&str> = text.lines().filter(|l| l.starts_with("theta")).collect();
        assert_eq!(rows.len(), 3, "{text}");
        for row in rows {
            for (_, t0) in keys {
                assert!(row.contains(&format!("∞ at t={t0:.4}")), "{row}");
            }
            assert!(
                !row.contains("(+"),
                "no positive margin beside a step: {row}"
            );
        }
        for v in text.lines().filter(|l| l.starts_with("  - ")) {
            assert!(v.contains("jumps by"), "{v}");
            assert!(!v.contains("samples"), "{v}");
            assert!(!v.contains("t = -"), "{v}");
        }
        let o = run(&["check", job, "--json"]);
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        for &(key, t0) in keys {
            for q in j[key].as_array().unwrap() {
                let at = q["step_at"].as_f64().unwrap();
                assert!((at - t0).abs() < 1e-12, "{key}: {q}");
                if key == "jerk" && !q["limit"].is_null() {
                    assert!(q["margin"].is_null(), "{q}");
                }
            }
        }
        for v in j["violations"].as_array().unwrap() {
            for side in ["first", "worst"] {
                assert!(v[side]["t"].as_f64().unwrap() >= 0.0, "{v}");
            }
        }
        let fitted = run(&["check", job, "--fit"]);
        let text = String::from_utf8_lossy(&fitted.stdout);
        assert!(
            text.contains("slowing cannot cure the violations below")
                && !text.contains("already within"),
            "{text}"
        );
    }
}

/// `--allow-violations` writes the trajectory and the plot, exits 1, and says that
/// both were written (found by review: the message named the trajectory only).
#[test]
fn allow_violations_writes_and_names_every_file() {
    let d = tmp("allow");
    let job = std::fs::read_to_string(examples().join("01-line.toml"))
        .unwrap()
        .replace("[path]", "[arm.limits]\nomega = [0.1, 0.1, 0.1]\n\n[path]");
    let path = d.join("slow.toml");
    std::fs::write(&path, job).unwrap();
    let (out, svg) = (d.join("slow.csv"), d.join("slow.svg"));
    let o = run(&[
        "plan",
        path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
        "--allow-violations",
    ]);
    let e = one_line_error(&o, 1);
    assert!(
        e.contains(&format!(
            "{} and {} written anyway (--allow-violations)",
            out.display(),
            svg.display()
        )),
        "{e}"
    );
    assert!(out.exists() && svg.exists());
}

/// `-` reads the job from standard input: `check -` and `plan - -o FILE` give what
/// the file gives, byte for byte; `plan -` without `-o` is a usage error (there is
/// no file name to take the output's from).
#[test]
fn a_job_from_standard_input() {
    use std::io::Write as _;
    let d = tmp("stdin");
    let job = examples().join("01-line.toml");
    let text = std::fs::read(&job).unwrap();
    let piped = |args: &[&str]| {
        let mut child = bin()
            .args(args)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        child.stdin.take().unwrap().write_all(&text).unwrap();
        child.wait_with_output().unwrap()
    };
    let from_file = run(&["check", job.to_str().unwrap()]);
    let from_stdin = piped(&["check", "-"]);
    assert!(from_stdin.status.success(), "{}", stderr(&from_stdin));
    assert_eq!(from_stdin.stdout, from_file.stdout);
    let (a, b) = (d.join("a.csv"), d.join("b.csv"));
    assert!(
        run(&["plan", job.to_str().unwrap(), "-o", a.to_str().unwrap()])
            .status
            .success()
    );
    let o = piped(&["plan", "-", "-o", b.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let e = one_line_error(&piped(&["plan", "-"]), 2);
    assert!(e.contains("-o FILE.csv"), "{e}");
}
