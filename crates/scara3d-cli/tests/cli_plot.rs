//! End-to-end tests of `scara3d plot` on CSV files the tests write.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_scara3d");
const HEADER: &str =
    "t,s,x,y,z,vx,vy,vz,ax,ay,az,theta1,theta2,theta3,omega1,omega2,omega3,alpha1,alpha2,alpha3";

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let dir =
            std::env::temp_dir().join(format!("scara3d-cli-plot-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A trajectory defined in joint space (θ3 sweeping, θ1 and θ2 oscillating) for the
/// arm L1 = 0.3 m, L2 = 0.25 m at the origin; positions by DESIGN.md's forward
/// kinematics, joint rates and accelerations exact.
fn write_csv(path: &Path, n: usize) {
    let (l1, l2) = (0.3_f64, 0.25_f64);
    let mut text = String::from(HEADER);
    text.push('\n');
    for i in 0..n {
        let t = 2.0 * i as f64 / (n - 1) as f64;
        let w = std::f64::consts::PI;
        let q = [
            0.5 + 0.2 * (w * t).sin(),
            -0.2 + 0.3 * (w * t).cos(),
            -1.0 + t,
        ];
        let qd = [0.2 * w * (w * t).cos(), -0.3 * w * (w * t).sin(), 1.0];
        let qdd = [
            -0.2 * w * w * (w * t).sin(),
            -0.3 * w * w * (w * t).cos(),
            0.0,
        ];
        let r = l1 * q[0].cos() + l2 * q[1].cos();
        let p = [
            r * q[2].sin(),
            r * q[2].cos(),
            l1 * q[0].sin() + l2 * q[1].sin(),
        ];
        let row = [
            t, 0.0, p[0], p[1], p[2], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, q[0], q[1], q[2], qd[0], qd[1],
            qd[2], qdd[0], qdd[1], qdd[2],
        ];
        let fields: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    std::fs::write(path, text).unwrap();
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n");
    (
        u32::from_be_bytes(b[16..20].try_into().unwrap()),
        u32::from_be_bytes(b[20..24].try_into().unwrap()),
    )
}

#[test]
fn plots_png_and_svg_with_and_without_an_arm() {
    let dir = TempDir::new("ok");
    let csv = dir.path("traj.csv");
    write_csv(&csv, 400);
    let png = dir.path("out.png");
    let o = run(&[
        "plot",
        csv.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--l1",
        "0.3",
        "--l2",
        "0.25",
        "--width",
        "1200",
        "--height",
        "800",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(png_size(&png), (1200, 800));

    let svg = dir.path("out.svg");
    let o = run(&["plot", csv.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("θ [rad]"));
    // No arm given: none drawn.
    assert!(!text.contains("arm at t"));
}

#[test]
fn arm_from_a_toml_file_draws_the_arm_and_its_limits() {
    let dir = TempDir::new("toml");
    let csv = dir.path("traj.csv");
    write_csv(&csv, 100);
    let toml = dir.path("arm.toml");
    std::fs::write(
        &toml,
        "[arm]\nl1 = 0.3\nl2 = 0.25\n[arm.limits]\nomega = [2.0, 2.0, 3.0]\n",
    )
    .unwrap();
    let svg = dir.path("arm.svg");
    let o = run(&[
        "plot",
        csv.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--arm",
        toml.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("arm at t"));
    assert!(text.contains("limit"));
    // The arm matches the trajectory: no warning.
    assert!(!text.contains("off the path"), "the right arm was flagged");

    // A bad arm file: exit 1, one line naming the file.
    std::fs::write(&toml, "[arm]\nl1 = -0.3\nl2 = 0.25\n").unwrap();
    let o = run(&[
        "plot",
        csv.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--arm",
        toml.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("arm.toml"), "{}", stderr(&o));
    assert_eq!(stderr(&o).trim_end().lines().count(), 1, "{}", stderr(&o));
}

#[test]
fn bad_input_exits_1_with_one_line() {
    let dir = TempDir::new("bad");
    let csv = dir.path("bad.csv");
    std::fs::write(
        &csv,
        format!("{HEADER}\n0,0,0.1,0.2,0.3,0,0,0,0,0,0,0.1,nan,0.3,0,0,0,0,0,0\n"),
    )
    .unwrap();
    let out = dir.path("bad.png");
    let o = run(&["plot", csv.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("line 2") && e.contains("theta2"), "stderr: {e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(!out.exists());

    let o = run(&[
        "plot",
        dir.path("missing.csv").to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("missing.csv"));

    // A picture inside a file: said so (was the OS's "Not a directory").
    let o = run(&[
        "plot",
        csv.to_str().unwrap(),
        "-o",
        csv.join("p.png").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("is a file, not a folder"),
        "{}",
        stderr(&o)
    );
    // A header and no sample: nothing to plot, no picture (was "0 samples drawn").
    let empty = dir.path("empty.csv");
    std::fs::write(&empty, format!("{HEADER}\n")).unwrap();
    let o = run(&["plot", empty.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no samples"), "{}", stderr(&o));
    assert!(!out.exists());
    // The JSON and NPY outputs: plot reads the CSV (was "the header has no column").
    for name in ["traj.json", "traj.NPY"] {
        let other = dir.path(name);
        std::fs::write(&other, "{}").unwrap();
        let o = run(&["plot", other.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(stderr(&o).contains("plot reads the CSV"), "{}", stderr(&o));
        assert!(!out.exists());
    }
}

#[test]
fn usage_errors_exit_2() {
    let dir = TempDir::new("usage");
    let csv = dir.path("traj.csv");
    write_csv(&csv, 10);
    let c = csv.to_str().unwrap();
    // Unsupported extension.
    let o = run(&["plot", c, "-o", dir.path("x.jpg").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains(".png") && stderr(&o).contains(".svg"));
    // --l1 without --l2.
    let o = run(&[
        "plot",
        c,
        "-o",
        dir.path("x.png").to_str().unwrap(),
        "--l1",
        "0.3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    // A width out of range.
    let o = run(&[
        "plot",
        c,
        "-o",
        dir.path("x.png").to_str().unwrap(),
        "--width",
        "5",
    ]);
    assert_eq!(o.status.code(), Some(2));
    // No output.
    let o = run(&["plot", c]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!dir.path("x.png").exists());
}

/// `plot --help` gives the image size's range, the library's.
#[test]
fn help_gives_the_image_size_range() {
    let o = run(&["plot", "--help"]);
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    let range = format!("{} to {}", scara3d::plot::MIN_SIDE, scara3d::plot::MAX_SIDE);
    for flag in ["--width", "--height"] {
        let line = help
            .lines()
            .find(|l| l.contains(flag))
            .unwrap_or_else(|| panic!("{flag} in {help}"));
        assert!(line.contains(&range), "{line}");
    }
}
