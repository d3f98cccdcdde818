//! Integration tests of `scara3d::plot`: reading trajectory CSVs, decimation, and
//! rendering PNG and SVG files atomically.
#![cfg(feature = "plot")]

use proptest::prelude::*;
use scara3d::plot::{
    ArmGeometry, PlotData, PlotDecimator, PlotError, PlotLimits, PlotOptions, render,
};
use std::io::Write;
use std::path::{Path, PathBuf};

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let dir = std::env::temp_dir().join(format!("scara3d-plot-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const ARM: ArmGeometry = ArmGeometry {
    l1: 0.30,
    l2: 0.25,
    base: [0.0, 0.0, 0.05],
    tool: [0.03, -0.02],
};

/// A helix-like motion defined in joint space: θ3 sweeps, θ1 and θ2 oscillate. The
/// position is the forward kinematics of DESIGN.md (r, x, y, z), ω and α the exact
/// time derivatives of the joint formulas.
fn synthetic(n: usize, duration: f64) -> PlotData {
    let mut d = PlotData::new();
    for i in 0..n {
        let t = if n > 1 {
            duration * i as f64 / (n - 1) as f64
        } else {
            0.0
        };
        let w = 2.0 * std::f64::consts::PI / duration;
        let q = [
            0.6 + 0.25 * (2.0 * w * t).sin(),
            -0.3 + 0.35 * (2.0 * w * t).cos(),
            -1.2 + 2.6 * t / duration,
        ];
        let qd = [
            0.25 * 2.0 * w * (2.0 * w * t).cos(),
            -0.35 * 2.0 * w * (2.0 * w * t).sin(),
            2.6 / duration,
        ];
        let qdd = [
            -0.25 * 4.0 * w * w * (2.0 * w * t).sin(),
            -0.35 * 4.0 * w * w * (2.0 * w * t).cos(),
            0.0,
        ];
        let r = ARM.l1 * q[0].cos() + ARM.l2 * q[1].cos() + ARM.tool[0];
        let p = [
            ARM.base[0] + r * q[2].sin(),
            ARM.base[1] + r * q[2].cos(),
            ARM.base[2] + ARM.l1 * q[0].sin() + ARM.l2 * q[1].sin() + ARM.tool[1],
        ];
        d.push(t, p, q, qd, qdd);
    }
    d
}

fn limits() -> PlotLimits {
    PlotLimits {
        position: [Some([-0.2, 1.2]), None, Some([-1.5, 1.6])],
        velocity: [Some(3.0), Some(4.0), None],
        acceleration: [None, Some(20.0), Some(12.0)],
        jerk: [Some(60.0), None, Some(1e4)],
    }
}

/// [`synthetic`] with the joint jerks: the exact third time derivatives of its joint
/// formulas.
fn synthetic_with_jerk(n: usize, duration: f64) -> PlotData {
    let d = synthetic(n, duration);
    let w = 2.0 * std::f64::consts::PI / duration;
    let mut out = PlotData::new();
    for i in 0..d.len() {
        let t = d.t[i];
        let jerk = [
            -0.25 * 8.0 * w * w * w * (2.0 * w * t).cos(),
            0.35 * 8.0 * w * w * w * (2.0 * w * t).sin(),
            0.0,
        ];
        out.push_with_jerk(t, d.position[i], d.theta[i], [d.omega[i], d.alpha[i], jerk]);
    }
    out
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

/// Copies a picture to `$SCARA3D_PLOT_OUT` when set, to look at it.
fn keep(path: &Path) {
    if let Some(dir) = std::env::var_os("SCARA3D_PLOT_OUT") {
        let dir = PathBuf::from(dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::copy(path, dir.join(path.file_name().unwrap())).unwrap();
    }
}

#[test]
fn renders_png_with_the_requested_size() {
    let dir = TempDir::new("png");
    let data = synthetic(2001, 4.0);
    let out = dir.path("helix.png");
    let options = PlotOptions {
        limits: limits(),
        arm: Some(ARM),
        width: 1600,
        height: 1000,
        title: None,
    };
    render(&data, &options, &out).unwrap();
    keep(&out);
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(png_size(&bytes), (1600, 1000));
    // Only the target remains: the temporary file was renamed.
    assert_eq!(dir.entries(), vec!["helix.png".to_string()]);

    let small = dir.path("small.png");
    let options = PlotOptions {
        width: 800,
        height: 600,
        ..options
    };
    render(&data, &options, &small).unwrap();
    keep(&small);
    assert_eq!(png_size(&std::fs::read(&small).unwrap()), (800, 600));
}

/// `data` drawn as an SVG named `name` in `dir` with [`limits`] and [`ARM`], and its
/// text.
fn svg_of(dir: &TempDir, data: &PlotData, name: &str) -> String {
    let out = dir.path(name);
    let options = PlotOptions {
        limits: limits(),
        arm: Some(ARM),
        ..PlotOptions::default()
    };
    render(data, &options, &out).unwrap();
    keep(&out);
    std::fs::read_to_string(&out).unwrap()
}

#[test]
fn renders_svg_with_text_as_text() {
    let dir = TempDir::new("svg");
    let text = svg_of(&dir, &synthetic(500, 2.0), "helix.svg");
    assert!(text.contains("<svg"));
    assert!(text.trim_end().ends_with("</svg>"));
    for label in [
        "θ [rad]",
        "ω [rad/s]",
        "α [rad/s²]",
        "t [s]",
        "x [m]",
        "y [m]",
    ] {
        assert!(text.contains(label), "the SVG lacks the label {label:?}");
    }
    assert!(text.contains("<text"));
    // Without jerks, no jerk panel.
    assert!(!text.contains("Joint jerks"));
}

#[test]
fn samples_with_jerks_get_a_jerk_panel_with_its_limits() {
    let dir = TempDir::new("svg-jerk");
    let data = synthetic_with_jerk(500, 2.0);
    let text = svg_of(&dir, &data, "jerk.svg");
    for label in [
        "Joint jerks",
        "jerk [rad/s³]",
        "jerk1",
        "jerk3 ±10000",
        "t [s]",
    ] {
        assert!(text.contains(label), "the SVG lacks {label:?}");
    }
    // The time axis is named once, under the last panel.
    assert_eq!(text.lines().filter(|l| l.trim() == "t [s]").count(), 1);
    // The PNG too, at the smallest size.
    let png = dir.path("jerk.png");
    let options = PlotOptions {
        limits: limits(),
        arm: Some(ARM),
        width: 600,
        height: 600,
        ..PlotOptions::default()
    };
    render(&data, &options, &png).unwrap();
    keep(&png);
    assert_eq!(png_size(&std::fs::read(&png).unwrap()), (600, 600));
    // There the panels are too short for the legend's list of limits off scale: it
    // moves into the panel's title (it was cut off at the panel's bottom).
    let small = dir.path("jerk-small.svg");
    render(&data, &options, &small).unwrap();
    keep(&small);
    let text = std::fs::read_to_string(&small).unwrap();
    assert!(
        text.contains("Joint jerks (limits off scale: jerk3 ±10000)"),
        "{}",
        text.lines()
            .filter(|l| l.contains("Joint"))
            .collect::<Vec<_>>()
            .join("\n")
    );
    assert!(!text.lines().any(|l| l.trim() == "scale:"));
}

const HEADER: &str =
    "t,s,x,y,z,vx,vy,vz,ax,ay,az,theta1,theta2,theta3,omega1,omega2,omega3,alpha1,alpha2,alpha3";

fn write_file(dir: &TempDir, name: &str, text: &str) -> PathBuf {
    let path = dir.path(name);
    let mut f = std::fs::File::create(&path).unwrap();
    f.write_all(text.as_bytes()).unwrap();
    path
}

/// Writes `data` as a CSV with the given column order (names from the contract)
/// plus an extra trailing column, from the samples' own values.
fn csv_text(data: &PlotData, order: &[&str]) -> String {
    let mut out = order.join(",");
    out.push_str(",extra\n");
    for i in 0..data.len() {
        let fields: Vec<String> = order
            .iter()
            .map(|name| {
                let v = match *name {
                    "t" => data.t[i],
                    "x" => data.position[i][0],
                    "y" => data.position[i][1],
                    "z" => data.position[i][2],
                    "theta1" => data.theta[i][0],
                    "theta2" => data.theta[i][1],
                    "theta3" => data.theta[i][2],
                    "omega1" => data.omega[i][0],
                    "omega2" => data.omega[i][1],
                    "omega3" => data.omega[i][2],
                    "alpha1" => data.alpha[i][0],
                    "alpha2" => data.alpha[i][1],
                    "alpha3" => data.alpha[i][2],
                    _ => 7.5, // s, vx, ...: not read by the plot
                };
                format!("{v:?}")
            })
            .collect();
        out.push_str(&fields.join(","));
        out.push_str(",whatever\n");
    }
    out
}

#[test]
fn csv_columns_are_found_by_name_in_any_order() {
    let dir = TempDir::new("csv-order");
    let data = synthetic(50, 1.0);
    let design: Vec<&str> = HEADER.split(',').collect();
    let mut shuffled = design.clone();
    shuffled.reverse();
    shuffled.swap(0, 7);
    for (name, order) in [("design.csv", &design), ("shuffled.csv", &shuffled)] {
        let path = write_file(&dir, name, &csv_text(&data, order));
        let back = PlotData::from_csv_path(&path).unwrap();
        // `{:?}` prints f64 round-trip exact, so the values come back bit for bit.
        assert_eq!(back, data, "{name}");
    }
}

#[test]
fn csv_missing_column_is_named() {
    let dir = TempDir::new("csv-missing");
    let header = HEADER.replace(",omega2", "");
    let path = write_file(&dir, "m.csv", &format!("{header}\n"));
    let e = PlotData::from_csv_path(&path).unwrap_err();
    assert!(
        matches!(
            e,
            PlotError::MissingColumn {
                column: "omega2",
                ..
            }
        ),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(msg.contains("line 1") && msg.contains("omega2"), "{msg}");
}

#[test]
fn csv_bad_number_names_line_and_column() {
    let dir = TempDir::new("csv-bad");
    let good = "0,0,0.1,0.2,0.3,0,0,0,0,0,0,0.1,0.2,0.3,0,0,0,0,0,0";
    let bad = "0.1,0,0.1,0.2,0.3,0,0,0,0,0,0,0.1,0.2x,0.3,0,0,0,0,0,0";
    let path = write_file(&dir, "b.csv", &format!("{HEADER}\n{good}\n{good}\n{bad}\n"));
    let msg = PlotData::from_csv_path(&path).unwrap_err().to_string();
    assert!(msg.contains("line 4"), "{msg}");
    assert!(msg.contains("column 13") && msg.contains("theta2"), "{msg}");
    assert!(msg.contains("0.2x"), "{msg}");
}

/// NaN, infinities and values whose axis would span more than the largest float
/// are refused with their place (found by review: x from −1.7e308 to 1.7e308 made
/// `plot` hang).
#[test]
fn csv_nan_inf_and_huge_values_are_errors_with_their_place() {
    let dir = TempDir::new("csv-nan");
    let good = "0,0,0.1,0.2,0.3,0,0,0,0,0,0,0.1,0.2,0.3,0,0,0,0,0,0";
    for (value, column, name, why) in [
        ("NaN", 5, "z", "not finite"),
        ("inf", 19, "alpha2", "not finite"),
        ("-Infinity", 1, "t", "not finite"),
        ("-1.7e308", 3, "x", "too large to plot"),
        ("9e307", 1, "t", "too large to plot"),
        ("2e300", 15, "omega1", "too large to plot"),
    ] {
        let mut fields: Vec<&str> = good.split(',').collect();
        fields[column - 1] = value;
        let bad = fields.join(",");
        let path = write_file(&dir, "n.csv", &format!("{HEADER}\n{good}\n{bad}\n"));
        let e = PlotData::from_csv_path(&path).unwrap_err();
        match &e {
            PlotError::Field {
                line,
                column: c,
                name: n,
                ..
            } => {
                assert_eq!((*line, *c, n.as_str()), (3, column, name), "{e}");
            }
            other => panic!("expected a field error, got {other:?}"),
        }
        assert!(e.to_string().contains(why), "{e}");
    }
}

/// Samples given to `render` are refused beyond 1e300 and out of time order (with
/// their place), and values up to 1e300 are drawn, in bounded time.
#[test]
fn values_too_large_to_plot_are_errors_and_large_ones_are_drawn() {
    let dir = TempDir::new("csv-huge");
    let good = "0,0,0.1,0.2,0.3,0,0,0,0,0,0,0.1,0.2,0.3,0,0,0,0,0,0";
    let mut data = synthetic(50, 1.0);
    data.push(1.1, [-1.7e308, 0.0, 0.0], [0.0; 3], [0.0; 3], [0.0; 3]);
    let e = render(&data, &PlotOptions::default(), &dir.path("h.svg")).unwrap_err();
    assert!(
        e.to_string().contains("sample 50: x = ") && e.to_string().contains("too large"),
        "{e}"
    );
    // Time goes forward: a row before the one above it is refused (it overflowed
    // the pixel coordinates: the time axis spans the first to the last row).
    let back = format!("{HEADER}\n{good}\n{}\n", good.replacen('0', "-1", 1));
    let e = PlotData::from_csv_path(&write_file(&dir, "b.csv", &back)).unwrap_err();
    assert!(
        e.to_string().contains("line 3, column 1 (`t`)") && e.to_string().contains("time order"),
        "{e}"
    );
    let mut data = synthetic(50, 1.0);
    data.push(0.5, [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    let e = render(&data, &PlotOptions::default(), &dir.path("b.svg")).unwrap_err();
    assert!(
        e.to_string().contains("sample 50: t = 0.5") && e.to_string().contains("time order"),
        "{e}"
    );
    let mut d = PlotDecimator::new();
    d.push(1.0, [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]).unwrap();
    assert!(d.push(0.5, [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]).is_err());
    // The largest accepted values, at both ends of every axis, are drawn.
    let mut data = synthetic(50, 1.0);
    data.push(1e300, [1e300; 3], [1e300; 3], [-1e300; 3], [1e300; 3]);
    data.push(
        2e300_f64.min(1e300),
        [-1e300; 3],
        [-1e300; 3],
        [1e300; 3],
        [-1e300; 3],
    );
    let out = dir.path("extreme.svg");
    let (tx, rx) = std::sync::mpsc::channel();
    let target = out.clone();
    std::thread::spawn(move || tx.send(render(&data, &PlotOptions::default(), &target).is_ok()));
    let done = rx.recv_timeout(std::time::Duration::from_secs(120));
    assert_eq!(
        done,
        Ok(true),
        "the plot of values of ±1e300 did not finish"
    );
    assert!(out.exists());
}

#[test]
fn csv_missing_file_names_the_path() {
    let msg = PlotData::from_csv_path(Path::new("/nonexistent/dir/traj.csv"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("/nonexistent/dir/traj.csv"), "{msg}");
}

/// The long-file path: a CSV much longer than the decimation bound is read with the
/// extremes of every series and the first and last sample intact.
#[test]
fn csv_long_file_is_decimated_keeping_extremes() {
    let dir = TempDir::new("csv-long");
    let data = synthetic(60_000, 30.0);
    let order: Vec<&str> = HEADER.split(',').collect();
    let path = write_file(&dir, "long.csv", &csv_text(&data, &order));
    let back = PlotData::from_csv_path(&path).unwrap();
    assert!(
        back.len() <= scara3d::plot::DEFAULT_MAX_POINTS + 26,
        "{}",
        back.len()
    );
    assert!(back.len() < data.len());
    assert_same_extremes(&data, &back);
}

/// Every series of `reduced` has the same minimum and maximum as in `full`, the same
/// first and last sample, and every reduced sample is one of the full samples, in
/// order.
fn assert_same_extremes(full: &PlotData, reduced: &PlotData) {
    type Get = fn(&PlotData, usize) -> f64;
    let getters: [(&str, Get); 13] = [
        ("t", |d, i| d.t[i]),
        ("x", |d, i| d.position[i][0]),
        ("y", |d, i| d.position[i][1]),
        ("z", |d, i| d.position[i][2]),
        ("theta1", |d, i| d.theta[i][0]),
        ("theta2", |d, i| d.theta[i][1]),
        ("theta3", |d, i| d.theta[i][2]),
        ("omega1", |d, i| d.omega[i][0]),
        ("omega2", |d, i| d.omega[i][1]),
        ("omega3", |d, i| d.omega[i][2]),
        ("alpha1", |d, i| d.alpha[i][0]),
        ("alpha2", |d, i| d.alpha[i][1]),
        ("alpha3", |d, i| d.alpha[i][2]),
    ];
    for (name, get) in getters {
        let fold = |d: &PlotData| {
            (0..d.len()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
                (lo.min(get(d, i)), hi.max(get(d, i)))
            })
        };
        assert_eq!(fold(full), fold(reduced), "extremes of {name}");
    }
    let row = |d: &PlotData, i: usize| (d.t[i], d.position[i], d.theta[i], d.omega[i], d.alpha[i]);
    assert_eq!(row(full, 0), row(reduced, 0), "first sample");
    assert_eq!(
        row(full, full.len() - 1),
        row(reduced, reduced.len() - 1),
        "last sample"
    );
    // A subsequence of the original samples.
    let mut j = 0;
    for i in 0..reduced.len() {
        while j < full.len() && row(full, j) != row(reduced, i) {
            j += 1;
        }
        assert!(
            j < full.len(),
            "reduced sample {i} is not an original sample in order"
        );
        j += 1;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// For random data, the decimated series keep the full data's min and max, the
    /// first and last sample, are a subsequence of it, and stay bounded.
    #[test]
    fn decimation_keeps_extremes_of_random_data(
        seed in any::<u64>(),
        n in 1usize..6000,
        max_points in 64usize..400,
    ) {
        // A small xorshift generator: values with spikes of random sign and size.
        let mut state = seed | 1;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut full = PlotData::new();
        let mut dec = PlotDecimator::with_max_points(max_points);
        for i in 0..n {
            let mut v = [0.0; 12];
            for x in &mut v {
                let r = next();
                *x = if r.abs() > 0.995 { r * 1e3 } else { r };
            }
            let t = i as f64 * 0.01;
            let p = [v[0], v[1], v[2]];
            let q = [v[3], v[4], v[5]];
            let w = [v[6], v[7], v[8]];
            let a = [v[9], v[10], v[11]];
            full.push(t, p, q, w, a);
            dec.push(t, p, q, w, a).unwrap();
        }
        let reduced = dec.finish();
        prop_assert!(reduced.len() <= max_points + 26, "{} > {}", reduced.len(), max_points + 26);
        assert_same_extremes(&full, &reduced);
        let via_method = full.decimated(max_points).unwrap();
        prop_assert_eq!(via_method, reduced);
    }
}

#[test]
fn unsupported_extension_is_an_error_listing_the_valid_ones() {
    let dir = TempDir::new("ext");
    for name in ["plot.jpg", "plot", "plot.pdf"] {
        let e = render(
            &synthetic(10, 1.0),
            &PlotOptions::default(),
            &dir.path(name),
        )
        .unwrap_err();
        assert!(matches!(e, PlotError::Format { .. }), "{e:?}");
        let msg = e.to_string();
        assert!(msg.contains(".png") && msg.contains(".svg"), "{msg}");
    }
    assert!(dir.entries().is_empty());
}

#[test]
fn a_failed_render_leaves_no_file_and_keeps_an_existing_one() {
    let dir = TempDir::new("fail");
    let out = write_file(&dir, "keep.png", "previous content");
    // Bad data: an error before drawing.
    let mut bad = synthetic(10, 1.0);
    bad.alpha[3][1] = f64::NAN;
    let e = render(&bad, &PlotOptions::default(), &out).unwrap_err();
    assert!(e.to_string().contains("alpha2"), "{e}");
    // Bad options.
    let tiny = PlotOptions {
        width: 10,
        ..PlotOptions::default()
    };
    let e = render(&synthetic(10, 1.0), &tiny, &out).unwrap_err();
    assert!(e.to_string().contains("width"), "{e}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous content");
    assert_eq!(dir.entries(), vec!["keep.png".to_string()]);

    // A failure after the image was drawn: the target is a directory, so the final
    // rename fails. The temporary file must be gone and the directory untouched.
    let target = dir.path("taken.svg");
    std::fs::create_dir(&target).unwrap();
    std::fs::write(target.join("inside"), "x").unwrap();
    let e = render(&synthetic(10, 1.0), &PlotOptions::default(), &target).unwrap_err();
    assert!(matches!(e, PlotError::Io { .. }), "{e:?}");
    assert_eq!(
        dir.entries(),
        vec!["keep.png".to_string(), "taken.svg".to_string()]
    );
    assert_eq!(std::fs::read_to_string(target.join("inside")).unwrap(), "x");

    // A missing directory.
    let e = render(
        &synthetic(10, 1.0),
        &PlotOptions::default(),
        &dir.path("no/such/dir/p.png"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("no/such/dir/p.png"), "{e}");
}

#[test]
fn an_existing_file_is_replaced_on_success() {
    let dir = TempDir::new("replace");
    let out = write_file(&dir, "p.png", "old");
    render(&synthetic(100, 1.0), &PlotOptions::default(), &out).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(png_size(&bytes), (1600, 1000));
    assert_eq!(dir.entries(), vec!["p.png".to_string()]);
}

#[test]
fn degenerate_data_renders() {
    let dir = TempDir::new("degenerate");
    let mut constant = PlotData::new();
    for i in 0..20 {
        constant.push(
            i as f64 * 0.1,
            [0.2, 0.1, 0.3],
            [0.5, -0.2, 0.0],
            [0.0; 3],
            [0.0; 3],
        );
    }
    let one = synthetic(1, 1.0);
    let cases = [
        ("empty.png", PlotData::new()),
        ("one.png", one.clone()),
        ("one.svg", one),
        ("constant.png", constant),
    ];
    for (name, data) in cases {
        let out = dir.path(name);
        let options = PlotOptions {
            arm: Some(ARM),
            limits: limits(),
            ..PlotOptions::default()
        };
        render(&data, &options, &out).unwrap_or_else(|e| panic!("{name}: {e}"));
        keep(&out);
        assert!(std::fs::metadata(&out).unwrap().len() > 0);
    }
}

#[test]
fn a_wrong_arm_is_flagged_in_the_picture() {
    let dir = TempDir::new("wrong-arm");
    let out = dir.path("wrong-arm.svg");
    let options = PlotOptions {
        arm: Some(ArmGeometry { l1: 0.35, ..ARM }),
        ..PlotOptions::default()
    };
    render(&synthetic(200, 1.0), &options, &out).unwrap();
    keep(&out);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("off the path"));
    // The right arm gives no warning.
    let options = PlotOptions {
        arm: Some(ARM),
        ..PlotOptions::default()
    };
    render(&synthetic(200, 1.0), &options, &out).unwrap();
    assert!(
        !std::fs::read_to_string(&out)
            .unwrap()
            .contains("off the path")
    );
}
