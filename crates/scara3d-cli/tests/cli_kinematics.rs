//! End-to-end tests of `scara3d ik`, `fk` and `jacobian`: the binary is run, its JSON
//! parsed and checked against forward kinematics written out here from DESIGN.md and
//! against central finite differences of it (never against the binary's own output).
#![allow(clippy::needless_range_loop)] // matrix index loops read as the math

use serde_json::Value;
use std::f64::consts::PI;
use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_scara3d"))
        .args(args)
        .output()
        .expect("run scara3d")
}

/// Runs, expects exit 0 and an empty stderr, returns stdout.
fn ok(args: &[&str]) -> String {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?} failed: {stderr}");
    assert!(stderr.is_empty(), "{args:?}: stderr {stderr}");
    String::from_utf8(out.stdout).unwrap()
}

fn ok_json(args: &[&str]) -> Value {
    let s = ok(args);
    assert_eq!(s.trim_end().lines().count(), 1, "one JSON line: {s}");
    serde_json::from_str(&s).unwrap_or_else(|e| panic!("{args:?}: {e}: {s}"))
}

/// Runs, expects a non-zero exit `code` and exactly one line on stderr, returns it.
fn fails(args: &[&str], code: i32) -> String {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?}: no stdout on failure");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr:?}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    stderr
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Reference forward kinematics (DESIGN.md), m, rad.
fn fk_ref(l1: f64, l2: f64, base: [f64; 3], tool: [f64; 2], q: [f64; 3]) -> [f64; 3] {
    let r = l1 * q[0].cos() + l2 * q[1].cos() + tool[0];
    [
        base[0] + r * q[2].sin(),
        base[1] + r * q[2].cos(),
        base[2] + l1 * q[0].sin() + l2 * q[1].sin() + tool[1],
    ]
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn q_of(v: &Value, scale: f64) -> [f64; 3] {
    [
        num(&v["theta1"]) * scale,
        num(&v["theta2"]) * scale,
        num(&v["theta3"]) * scale,
    ]
}

fn mat(v: &Value) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in v.as_array().unwrap().iter().enumerate() {
        for (k, x) in row.as_array().unwrap().iter().enumerate() {
            m[i][k] = num(x);
        }
    }
    m
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn ik_json_maps_back_through_fk() {
    let v = ok_json(&["ik", "0.3", "0.2", "0.1", "--json"]);
    let obj = v.as_object().unwrap();
    assert_eq!(obj.len(), 3, "{v}");
    let q = q_of(&v, 1.0);
    assert!(dist(fk_ref(0.30, 0.25, [0.0; 3], [0.0; 2], q), [0.3, 0.2, 0.1]) < 1e-12);
    // Default branch: elbow up (θ2 − θ1 < 0), reach front (θ3 = atan2(x, y)).
    assert!((q[1] - q[0]).sin() < 0.0);
    assert!((q[2] - 0.3f64.atan2(0.2)).abs() < 1e-15);
    // Human output: labelled, with units.
    let s = ok(&["ik", "0.3", "0.2", "0.1"]);
    assert!(
        s.contains("theta1 = ") && s.contains(" rad") && s.contains("elbow up"),
        "{s}"
    );
}

#[test]
fn ik_branches_negative_numbers_and_arm_options() {
    let args = [
        "ik", "-0.35", "0.1", "-0.2", "--l1", "0.4", "--l2", "0.3", "--base", "-0.05", "0.02",
        "0.1", "--tool", "0.03", "-0.04", "--elbow", "down", "--reach", "back", "--json",
    ];
    let v = ok_json(&args);
    let q = q_of(&v, 1.0);
    let p = fk_ref(0.4, 0.3, [-0.05, 0.02, 0.1], [0.03, -0.04], q);
    assert!(dist(p, [-0.35, 0.1, -0.2]) < 1e-12, "{p:?}");
    assert!((q[1] - q[0]).sin() > 0.0, "elbow down");
    let r = 0.4 * q[0].cos() + 0.3 * q[1].cos() + 0.03;
    assert!(r < 0.0, "reach back leans over the yaw axis: r = {r}");
    // `--` also works for negative positionals.
    let v2 = ok_json(&["ik", "--json", "--", "-0.3", "0.2", "0.1"]);
    assert!(
        dist(
            fk_ref(0.3, 0.25, [0.0; 3], [0.0; 2], q_of(&v2, 1.0)),
            [-0.3, 0.2, 0.1]
        ) < 1e-12
    );
}

#[test]
fn ik_all_lists_four_branches() {
    let v = ok_json(&["ik", "0.25", "-0.1", "0.15", "--all", "--json"]);
    let list = v.as_array().unwrap();
    assert_eq!(list.len(), 4);
    let mut seen = Vec::new();
    for s in list {
        let q = q_of(s, 1.0);
        assert!(dist(fk_ref(0.3, 0.25, [0.0; 3], [0.0; 2], q), [0.25, -0.1, 0.15]) < 1e-12);
        let (e, r) = (s["elbow"].as_str().unwrap(), s["reach"].as_str().unwrap());
        assert_eq!(e == "down", (q[1] - q[0]).sin() > 0.0, "{s}");
        assert_eq!(s["within_limits"], Value::Bool(true));
        seen.push(format!("{e}/{r}"));
    }
    seen.sort();
    assert_eq!(seen, ["down/back", "down/front", "up/back", "up/front"]);
    let text = ok(&["ik", "0.25", "-0.1", "0.15", "--all"]);
    assert_eq!(text.lines().count(), 4, "{text}");
}

#[test]
fn deg_converts_in_and_out() {
    let rad = ok_json(&["ik", "0.3", "0.2", "0.1", "--json"]);
    let deg = ok_json(&["ik", "0.3", "0.2", "0.1", "--json", "--deg"]);
    // JSON keeps radians under the contract's keys (DESIGN: radians in every
    // output) and adds the degrees beside them.
    for k in ["theta1", "theta2", "theta3"] {
        assert_eq!(num(&deg[k]), num(&rad[k]), "{k}");
        let d = num(&deg[&format!("{k}_deg")]);
        assert!((d - num(&rad[k]) * 180.0 / PI).abs() < 1e-12, "{k}");
    }
    assert!(rad.get("theta1_deg").is_none());
    let text = ok(&["ik", "0.3", "0.2", "0.1", "--deg"]);
    let shown: f64 = text
        .split("theta1 = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap();
    assert!(
        (shown - num(&rad["theta1"]) * 180.0 / PI).abs() < 1e-6,
        "{text}"
    );
    for v in ok_json(&["ik", "0.3", "0.2", "0.1", "--json", "--deg", "--all"])
        .as_array()
        .unwrap()
    {
        let d = num(&v["theta2_deg"]);
        assert!((d - num(&v["theta2"]) * 180.0 / PI).abs() < 1e-12, "{v}");
    }
    // fk --deg: 90° up, 0°, heading 90° (+x): (0.25, 0, 0.30).
    let p = ok_json(&["fk", "90", "0", "90", "--deg", "--json"]);
    assert!((num(&p["x"]) - 0.25).abs() < 1e-15);
    assert!(num(&p["y"]).abs() < 1e-15);
    assert!((num(&p["z"]) - 0.30).abs() < 1e-15);
}

#[test]
fn fk_json_and_text() {
    let q = [0.5, -0.3, 1.0];
    let v = ok_json(&["fk", "0.5", "-0.3", "1", "--json"]);
    assert_eq!(v.as_object().unwrap().len(), 3);
    let p = [num(&v["x"]), num(&v["y"]), num(&v["z"])];
    assert!(dist(p, fk_ref(0.3, 0.25, [0.0; 3], [0.0; 2], q)) < 1e-15);
    let s = ok(&["fk", "0.5", "-0.3", "1"]);
    assert!(s.contains("x = ") && s.contains(" m"), "{s}");
    // With negative angles and tool offset.
    let v = ok_json(&[
        "fk", "-0.5", "-1.2", "-2.5", "--tool", "0.1", "0.05", "--json",
    ]);
    let p = [num(&v["x"]), num(&v["y"]), num(&v["z"])];
    assert!(
        dist(
            p,
            fk_ref(0.3, 0.25, [0.0; 3], [0.1, 0.05], [-0.5, -1.2, -2.5])
        ) < 1e-15
    );
}

#[test]
fn jacobian_json_against_finite_differences() {
    let (q, qd) = ([0.3, -0.4, 1.0], [1.0, -2.0, 0.5]);
    let v = ok_json(&[
        "jacobian", "0.3", "-0.4", "1", "--qdot", "1", "-2", "0.5", "--json",
    ]);
    let j = mat(&v["J"]);
    let ji = mat(&v["J_inv"]);
    let jd = mat(&v["J_dot"]);
    let fk = |q: [f64; 3]| fk_ref(0.3, 0.25, [0.0; 3], [0.0; 2], q);
    let h = 1e-6;
    for k in 0..3 {
        let (mut qp, mut qm) = (q, q);
        qp[k] += h;
        qm[k] -= h;
        let (a, b) = (fk(qp), fk(qm));
        for i in 0..3 {
            assert!(
                (j[i][k] - (a[i] - b[i]) / (2.0 * h)).abs() < 1e-8,
                "J[{i}][{k}]"
            );
        }
    }
    // J J⁻¹ = I.
    for i in 0..3 {
        for k in 0..3 {
            let s: f64 = (0..3).map(|m| j[i][m] * ji[m][k]).sum();
            assert!(
                (s - if i == k { 1.0 } else { 0.0 }).abs() < 1e-12,
                "JJ⁻¹[{i}][{k}]"
            );
        }
    }
    // det = r L1 L2 sin(θ2 − θ1).
    let r = 0.3 * q[0].cos() + 0.25 * q[1].cos();
    assert!((num(&v["det"]) - r * 0.3 * 0.25 * (q[1] - q[0]).sin()).abs() < 1e-15);
    // J̇ = d/dt J along q̇: FD of the FD Jacobian would be noisy, so use the exact
    // second partials of the reference FK by central differences of J's closed
    // columns: here J̇[i][k] = Σ_m ∂²p_i/∂q_k∂q_m q̇_m, by a second-order stencil.
    let h2 = 1e-4;
    for i in 0..3 {
        for k in 0..3 {
            let mut sum = 0.0;
            for m in 0..3 {
                let f = |dk: f64, dm: f64| {
                    let mut qq = q;
                    qq[k] += dk;
                    qq[m] += dm;
                    fk(qq)[i]
                };
                let d2 = (f(h2, h2) - f(h2, -h2) - f(-h2, h2) + f(-h2, -h2)) / (4.0 * h2 * h2);
                sum += d2 * qd[m];
            }
            assert!(
                (jd[i][k] - sum).abs() < 1e-6,
                "J_dot[{i}][{k}]: {} vs {sum}",
                jd[i][k]
            );
        }
    }
    assert_eq!(v["J_inv_error"], Value::Null);
    let text = ok(&["jacobian", "0.3", "-0.4", "1"]);
    assert!(
        text.contains("J (m/rad)") && text.contains("det J"),
        "{text}"
    );
}

#[test]
fn jacobian_at_singularity_has_null_inverse() {
    // Stretched arm: θ1 = θ2.
    let v = ok_json(&["jacobian", "0.3", "0.3", "0", "--json"]);
    assert_eq!(v["J_inv"], Value::Null);
    assert!(
        v["J_inv_error"].as_str().unwrap().contains("stretched"),
        "{v}"
    );
    assert!(num(&v["det"]).abs() < 1e-15);
    // Without --qdot, J̇ is the zero matrix (at rest).
    assert!(mat(&v["J_dot"]).iter().flatten().all(|x| *x == 0.0));
    let text = ok(&["jacobian", "0.3", "0.3", "0"]);
    assert!(text.contains("J^-1: undefined"), "{text}");
}

#[test]
fn arm_file_gives_lengths_branch_and_limits() {
    let file = temp_file(
        "cli_kin_arm.toml",
        "[arm]\nl1 = 0.4\nl2 = 0.3\nbase = [0.0, 0.0, 0.1]\nelbow = \"down\"\n\
         [arm.limits]\ntheta1_deg = [-80, 80]\n\n[path]\ntype = \"line\"\n",
    );
    let f = file.to_str().unwrap();
    let v = ok_json(&["ik", "0.35", "0.2", "0.3", "--arm", f, "--json"]);
    let q = q_of(&v, 1.0);
    assert!(
        dist(
            fk_ref(0.4, 0.3, [0.0, 0.0, 0.1], [0.0; 2], q),
            [0.35, 0.2, 0.3]
        ) < 1e-12
    );
    assert!((q[1] - q[0]).sin() > 0.0, "the file says elbow down");
    // --elbow overrides the file.
    let v = ok_json(&[
        "ik", "0.35", "0.2", "0.3", "--arm", f, "--elbow", "up", "--json",
    ]);
    assert!((q_of(&v, 1.0)[1] - q_of(&v, 1.0)[0]).sin() < 0.0);
    // fk refuses angles outside the limits, naming the joint; as given, not after a
    // 2π shift (found by review: 6.2 rad passed a ±80° joint, as 6.2 − 2π).
    let e = fails(&["fk", "1.5", "0", "0", "--arm", f], 1);
    assert!(e.contains("theta1"), "{e}");
    let e = fails(&["fk", "6.2", "0", "0", "--arm", f], 1);
    assert!(e.contains("theta1") && e.contains("6.2"), "{e}");
    // With --deg, in degrees (found by review: the limits came back in radians),
    // and with the digits that tell the angle from the limit it crossed.
    let e = fails(&["fk", "100", "0", "0", "--arm", f, "--deg"], 1);
    assert!(
        e.contains("theta1 = 100 deg is outside its limits [-80, 80] deg"),
        "{e}"
    );
    let e = fails(&["fk", "80.0000001", "0", "0", "--arm", f, "--deg"], 1);
    assert!(e.contains("theta1 = 80.00000"), "{e}");
    // Angles whose digits are lost to their turns are refused.
    let e = fails(&["fk", "1e300", "0", "0"], 1);
    assert!(e.contains("theta1 = 1e300 rad is too large"), "{e}");
    // The angles fix the branch: fk and jacobian take no branch options.
    for cmd in ["fk", "jacobian"] {
        let out = run(&[cmd, "0.5", "0.2", "0.1", "--elbow", "down"]);
        assert_eq!(out.status.code(), Some(2), "{cmd}");
        let out = run(&[cmd, "0.5", "0.2", "0.1", "--reach", "back"]);
        assert_eq!(out.status.code(), Some(2), "{cmd}");
    }
    // ik --all marks the solutions outside the limits.
    let v = ok_json(&["ik", "0.0", "0.2", "0.55", "--arm", f, "--all", "--json"]);
    let flags: Vec<bool> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["within_limits"].as_bool().unwrap())
        .collect();
    assert!(flags.contains(&true) && flags.contains(&false), "{v}");
    // --arm with --l1 is a usage error (clap).
    let out = run(&["ik", "0.3", "0.2", "0.1", "--arm", f, "--l1", "0.3"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn error_paths_exit_non_zero_with_one_line() {
    let e = fails(&["ik", "0.9", "0", "0"], 1);
    assert!(e.contains("0.35 m beyond the reach"), "{e}");
    assert!(e.contains("[0.05, 0.55] m"), "{e}");
    let e = fails(&["ik", "0.01", "0.0", "0.0", "--all"], 1);
    assert!(e.contains("inside"), "{e}");
    let e = fails(&["ik", "0", "0", "nan"], 1);
    assert!(e.contains("point.z") && e.contains("finite"), "{e}");
    let e = fails(&["fk", "0", "inf", "0"], 1);
    assert!(e.contains("theta2"), "{e}");
    let e = fails(&["jacobian", "0", "0.5", "0", "--qdot", "1", "nan", "0"], 1);
    assert!(e.contains("qdot[1]"), "{e}");
    let e = fails(&["fk", "0", "0", "0", "--l1", "-1", "--l2", "0.25"], 1);
    assert!(
        e.contains("arm.l1 = -1") && e.contains("[1e-6, 1e6] m"),
        "{e}"
    );
    // One link length alone would silently default the other: a usage error.
    let out = run(&["fk", "0", "0", "0", "--l1", "0.4"]);
    assert_eq!(out.status.code(), Some(2));
    let e = fails(&["fk", "0", "0", "0", "--l1", "0.3", "--l2", "0"], 1);
    assert!(e.contains("arm.l2 = 0"), "{e}");
    let missing = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("no_such_arm.toml");
    let e = fails(
        &[
            "ik",
            "0.3",
            "0.2",
            "0.1",
            "--arm",
            missing.to_str().unwrap(),
        ],
        1,
    );
    assert!(e.contains("no_such_arm.toml"), "{e}");
    let bad = temp_file("cli_kin_bad.toml", "[arm]\nl1 = 0.3\nl2 = 0.25\nl3 = 0.1\n");
    let e = fails(
        &["ik", "0.3", "0.2", "0.1", "--arm", bad.to_str().unwrap()],
        1,
    );
    assert!(e.contains("l3") && e.contains("line 4"), "{e}");
    let deg = temp_file(
        "cli_kin_both.toml",
        "[arm]\nl1 = 0.3\nl2 = 0.25\n[arm.limits]\ntheta1 = [0, 1]\ntheta1_deg = [0, 1]\n",
    );
    let e = fails(&["fk", "0", "0", "0", "--arm", deg.to_str().unwrap()], 1);
    assert!(e.contains("theta1_deg"), "{e}");
    // A usage error from the argument parser exits 2.
    let out = run(&["ik", "0.3", "0.2"]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&["ik", "1", "2", "3", "--elbow", "left"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("\"up\" or \"down\""));
}

/// `ik` said nothing at a singularity (found by review): on the yaw axis θ3 is
/// arbitrary (0 printed), stretched the elbow's branches meet. The text now notes
/// both, at the planner's default thresholds; elsewhere nothing; the JSON keeps
/// its three keys.
#[test]
fn ik_notes_a_singularity() {
    let axis = ok(&["ik", "0", "0", "0.1"]);
    assert!(
        axis.contains("near a singularity") && axis.contains("yaw axis"),
        "{axis}"
    );
    let stretched = ok(&["ik", "0", "0.55", "0"]);
    assert!(stretched.contains("stretched or folded"), "{stretched}");
    for all in ok(&["ik", "0", "0", "0.1", "--all"]).lines() {
        assert!(all.contains("yaw axis"), "{all}");
    }
    let plain = ok(&["ik", "0.1", "0.3", "0.1"]);
    assert!(!plain.contains("singularity"), "{plain}");
    let json = ok_json(&["ik", "0", "0", "0.1", "--json"]);
    assert_eq!(json.as_object().unwrap().len(), 3, "{json}");
}

/// A negative coordinate, angle or offset written with a signed exponent is a value,
/// as `-0.00001` is (found by review: `ik 0.3 -1e-5 0.1` exited 2 with "unexpected
/// argument '-1'"); the results equal those of the plain decimal form.
#[test]
fn negative_numbers_with_a_signed_exponent_are_values() {
    let plain = ok_json(&["ik", "0.3", "-0.00001", "0.1", "--json"]);
    for y in ["-1e-5", "-1E-5", "-1.0e-5", "-0.1e-4"] {
        assert_eq!(ok_json(&["ik", "0.3", y, "0.1", "--json"]), plain, "{y}");
    }
    assert_eq!(
        ok_json(&["fk", "0.1", "-2.5e+0", "-1e-3", "--json"]),
        ok_json(&["fk", "0.1", "-2.5", "-0.001", "--json"])
    );
    assert_eq!(
        ok_json(&[
            "ik", "0.3", "0.1", "0.1", "--base", "-1e-3", "0", "0", "--json"
        ]),
        ok_json(&[
            "ik", "0.3", "0.1", "0.1", "--base", "-0.001", "0", "0", "--json"
        ])
    );
    // Not a number: still an unknown option, refused as a usage error.
    let e = fails(&["ik", "0.3", "-1e-5x", "0.1"], 2);
    assert!(e.contains("unexpected argument"), "{e}");
}
