//! `ik`, `fk`, `jacobian`: parse, call the library, print.

use crate::Failure;
use crate::arm_args::{ArmArgs, BranchArgs, FormatArgs};
use scara3d::kinematics::{Num, check_finite3};
use scara3d::{Joints, Mat3, Vec3};
use serde_json::{Value, json};

/// Arguments of `ik`.
#[derive(Debug, clap::Args)]
pub(crate) struct IkArgs {
    /// Tool point x, m.
    #[arg(allow_negative_numbers = true)]
    x: f64,
    /// Tool point y, m.
    #[arg(allow_negative_numbers = true)]
    y: f64,
    /// Tool point z, m.
    #[arg(allow_negative_numbers = true)]
    z: f64,
    /// Every solution (up to four, each with its branch and whether it is within the
    /// joint limits) instead of the one on --elbow/--reach.
    #[arg(long)]
    all: bool,
    #[command(flatten)]
    arm: ArmArgs,
    #[command(flatten)]
    branch: BranchArgs,
    #[command(flatten)]
    fmt: FormatArgs,
}

/// Arguments of `fk`.
#[derive(Debug, clap::Args)]
pub(crate) struct FkArgs {
    /// theta1: elevation of link 1 above the horizontal, rad (deg with --deg).
    #[arg(allow_negative_numbers = true)]
    t1: f64,
    /// theta2: ABSOLUTE elevation of link 2 above the horizontal, rad (deg with --deg).
    #[arg(allow_negative_numbers = true)]
    t2: f64,
    /// theta3: heading of the arm plane from +y toward +x, rad (deg with --deg).
    #[arg(allow_negative_numbers = true)]
    t3: f64,
    #[command(flatten)]
    arm: ArmArgs,
    #[command(flatten)]
    fmt: FormatArgs,
}

/// Arguments of `jacobian`. J, J⁻¹, J̇ and det J are always printed in SI units with
/// radians (m/rad, rad/m, m/(rad s), m³/rad³); --deg only changes the input angles
/// and --qdot (deg, deg/s). In --json, "J_inv" is null when the configuration is
/// singular and "J_inv_error" says why.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Output is in SI units with radians whatever --deg says: J in m/rad, J^-1 in rad/m, J_dot in m/(rad s), det J in m^3/rad^3 (--deg only changes the input angles and --qdot). --json prints {\"J\", \"J_inv\", \"J_inv_error\", \"J_dot\", \"det\", \"qdot\", \"singularity\"}: 3x3 matrices as row-major nested arrays; J_inv is null at a singular configuration and J_inv_error says why; without --qdot, J_dot is the zero matrix (at rest)."
)]
pub(crate) struct JacobianArgs {
    /// theta1, rad (deg with --deg).
    #[arg(allow_negative_numbers = true)]
    t1: f64,
    /// theta2 (absolute), rad (deg with --deg).
    #[arg(allow_negative_numbers = true)]
    t2: f64,
    /// theta3, rad (deg with --deg).
    #[arg(allow_negative_numbers = true)]
    t3: f64,
    /// Joint velocities for J̇, rad/s (deg/s with --deg) [default: 0 0 0].
    #[arg(long, num_args = 3, value_names = ["A", "B", "C"], allow_negative_numbers = true)]
    qdot: Option<Vec<f64>>,
    #[command(flatten)]
    arm: ArmArgs,
    #[command(flatten)]
    fmt: FormatArgs,
}

fn print_json(v: &Value) {
    outln!("{v}");
}

fn rows(m: &Mat3) -> Value {
    json!([
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
    ])
}

fn print_matrix(title: &str, m: &Mat3) {
    outln!("{title}:");
    for i in 0..3 {
        outln!(
            "  [{:>14} {:>14} {:>14}]",
            Num(m[(i, 0)]).to_string(),
            Num(m[(i, 1)]).to_string(),
            Num(m[(i, 2)]).to_string()
        );
    }
}

fn joints_in(fmt: &FormatArgs, t1: f64, t2: f64, t3: f64) -> Result<Joints, Failure> {
    let q = Joints::new(fmt.angle_in(t1), fmt.angle_in(t2), fmt.angle_in(t3));
    check_finite3(["theta1", "theta2", "theta3"], &q).map_err(Failure::failed)?;
    Ok(q)
}

/// `scara3d ik X Y Z`: joint angles on the chosen branch, or every solution with --all.
pub(crate) fn ik(a: IkArgs) -> Result<(), Failure> {
    let (arm, branch) = a.arm.resolve()?;
    let branch = a.branch.over(branch);
    let p = Vec3::new(a.x, a.y, a.z);
    let f = &a.fmt;
    let u = f.angle_unit();
    if !a.all {
        let q = arm
            .inverse(&p, branch)
            .map_err(|e| Failure::failed(f.kinematics_error(&e)))?;
        if f.json {
            print_json(&Value::Object(f.angles_json(&q)));
        } else {
            outln!(
                "theta1 = {} {u}, theta2 = {} {u}, theta3 = {} {u}  ({branch}){}",
                Num(f.angle_out(q.x)),
                Num(f.angle_out(q.y)),
                Num(f.angle_out(q.z)),
                near_singularity(&arm, &q),
            );
        }
        return Ok(());
    }
    let sols = arm.solutions(&p);
    if sols.is_empty() {
        // Reachable on no branch: report why on the requested one.
        return Err(match arm.inverse(&p, branch) {
            Err(e) => Failure::failed(f.kinematics_error(&e)),
            Ok(_) => Failure::failed("no inverse-kinematics solution"),
        });
    }
    let mut list = Vec::with_capacity(sols.len());
    for s in &sols {
        let (q, limit_error) = match arm.limits.fit_position(&s.q) {
            Ok(q) => (q, None),
            Err(e) => (s.q, Some(f.kinematics_error(&e))),
        };
        if f.json {
            let mut m = f.angles_json(&q);
            m.insert("elbow".into(), s.branch.elbow.to_string().into());
            m.insert("reach".into(), s.branch.reach.to_string().into());
            m.insert("within_limits".into(), limit_error.is_none().into());
            list.push(Value::Object(m));
        } else {
            outln!(
                "{:<25} theta1 = {} {u}, theta2 = {} {u}, theta3 = {} {u}{}{}",
                format!("{}:", s.branch),
                Num(f.angle_out(q.x)),
                Num(f.angle_out(q.y)),
                Num(f.angle_out(q.z)),
                limit_error
                    .map(|e| format!("  [outside limits: {e}]"))
                    .unwrap_or_default(),
                near_singularity(&arm, &q),
            );
        }
    }
    if f.json {
        print_json(&Value::Array(list));
    }
    Ok(())
}

/// A note for the text output of `ik` when `q` is nearer a singularity than the
/// planner's checks allow by default (`[checks]` of a job: 0.005 m from the yaw
/// axis, |sin(θ2 − θ1)| 0.02), else nothing: there θ3, or the elbow's branch, is
/// (nearly) arbitrary and the joint rates of a motion would be (nearly) infinite.
fn near_singularity(arm: &scara3d::kinematics::Arm, q: &Joints) -> String {
    let th = scara3d::plan::SingularityThresholds::default();
    let s = arm.singularity(q);
    let mut notes = Vec::new();
    if s.radius < th.radius {
        notes.push(format!(
            "{} m from the yaw axis: theta3 is (nearly) arbitrary there",
            Num(s.radius)
        ));
    }
    if s.elbow < th.elbow {
        notes.push(format!(
            "|sin(theta2 - theta1)| = {}: the arm is (nearly) stretched or folded, where the elbow's branches meet",
            Num(s.elbow)
        ));
    }
    if notes.is_empty() {
        String::new()
    } else {
        format!("  [near a singularity: {}]", notes.join("; "))
    }
}

/// `scara3d fk T1 T2 T3`: the tool point. Angles outside the arm's position limits,
/// as given, are refused naming the joint: a joint limited to ±170° cannot stand at
/// 6.2 rad, though 6.2 − 2π is within its range (found by review: the check took
/// the 2π shift, as IK's choice of a turn does).
pub(crate) fn fk(a: FkArgs) -> Result<(), Failure> {
    let (arm, _) = a.arm.resolve()?;
    let q = joints_in(&a.fmt, a.t1, a.t2, a.t3)?;
    arm.limits
        .check_position(&q)
        .map_err(|e| Failure::failed(a.fmt.kinematics_error(&e)))?;
    let p = arm.try_forward(&q).map_err(Failure::failed)?;
    if a.fmt.json {
        print_json(&json!({"x": p.x, "y": p.y, "z": p.z}));
    } else {
        outln!("x = {} m, y = {} m, z = {} m", Num(p.x), Num(p.y), Num(p.z));
    }
    Ok(())
}

/// `scara3d jacobian T1 T2 T3 [--qdot A B C]`: J, det J, J⁻¹ (or why it is undefined)
/// and J̇.
pub(crate) fn jacobian(a: JacobianArgs) -> Result<(), Failure> {
    let (arm, _) = a.arm.resolve()?;
    let f = &a.fmt;
    let q = joints_in(f, a.t1, a.t2, a.t3)?;
    let qd = match a.qdot.as_deref() {
        Some(v) => Vec3::new(f.angle_in(v[0]), f.angle_in(v[1]), f.angle_in(v[2])),
        None => Vec3::zeros(),
    };
    check_finite3(["qdot[0]", "qdot[1]", "qdot[2]"], &qd).map_err(Failure::failed)?;
    let j = arm.jacobian(&q);
    let det = arm.jacobian_det(&q);
    let ji = arm.jacobian_inverse(&q);
    let jd = arm.jacobian_dot(&q, &qd);
    let s = arm.singularity(&q);
    if f.json {
        let (ji_v, ji_err) = match &ji {
            Ok(m) => (rows(m), Value::Null),
            Err(e) => (Value::Null, Value::String(e.to_string())),
        };
        print_json(&json!({
            "J": rows(&j),
            "J_inv": ji_v,
            "J_inv_error": ji_err,
            "J_dot": rows(&jd),
            "det": det,
            "qdot": [qd.x, qd.y, qd.z],
            "singularity": {"radius": s.radius, "elbow": s.elbow},
        }));
    } else {
        print_matrix("J (m/rad)", &j);
        outln!("det J = {} m^3/rad^3", Num(det));
        outln!(
            "singularity measures: |r| = {} m, |sin(theta2 - theta1)| = {}",
            Num(s.radius),
            Num(s.elbow)
        );
        match &ji {
            Ok(m) => print_matrix("J^-1 (rad/m)", m),
            Err(e) => outln!("J^-1: undefined: {e}"),
        }
        print_matrix(
            &format!(
                "J_dot (m/(rad s)) at qdot = [{}, {}, {}] rad/s",
                Num(qd.x),
                Num(qd.y),
                Num(qd.z)
            ),
            &jd,
        );
    }
    Ok(())
}
