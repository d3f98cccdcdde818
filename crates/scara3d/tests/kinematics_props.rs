//! Property and error-path tests of `scara3d::kinematics` against independent
//! references: forward kinematics written out here, central finite differences, the
//! closed-form determinant and nalgebra's numeric one, exact derivatives of known
//! Cartesian and joint trajectories.

use proptest::prelude::*;
use scara3d::kinematics::{
    Arm, ArmSpec, Branch, Elbow, IkSolution, JointLimits, KinematicsError, Reach, Side,
    SingularityGuard, SingularityKind, ToolOffset, arm_from_toml,
};
use scara3d::{CartesianState, JointState, Joints, Mat3, Vec3};
use std::f64::consts::{PI, TAU};

/// Angle difference wrapped into (−π, π].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    if d > PI { d - TAU } else { d }
}

/// The reference forward kinematics, written from DESIGN.md independently of the crate.
fn fk_ref(arm: &Arm, q: &Joints) -> Vec3 {
    let r = arm.l1 * q[0].cos() + arm.l2 * q[1].cos() + arm.tool.d_r;
    Vec3::new(
        arm.base[0] + r * q[2].sin(),
        arm.base[1] + r * q[2].cos(),
        arm.base[2] + arm.l1 * q[0].sin() + arm.l2 * q[1].sin() + arm.tool.d_z,
    )
}

/// Signed radius r of a configuration (reference).
fn radius_ref(arm: &Arm, q: &Joints) -> f64 {
    arm.l1 * q[0].cos() + arm.l2 * q[1].cos() + arm.tool.d_r
}

/// The branch a configuration lies on, from the definitions (reference).
fn branch_ref(arm: &Arm, q: &Joints) -> Branch {
    Branch {
        elbow: if (q[1] - q[0]).sin() > 0.0 {
            Elbow::Down
        } else {
            Elbow::Up
        },
        reach: if radius_ref(arm, q) >= 0.0 {
            Reach::Front
        } else {
            Reach::Back
        },
    }
}

fn arm_strategy() -> impl Strategy<Value = Arm> {
    (
        0.05..1.0f64,
        0.05..1.0f64,
        prop::array::uniform3(-1.0..1.0f64),
        -0.2..0.2f64,
        -0.2..0.2f64,
    )
        .prop_map(|(l1, l2, b, d_r, d_z)| Arm {
            l1,
            l2,
            base: Vec3::new(b[0], b[1], b[2]),
            tool: ToolOffset { d_r, d_z },
            limits: JointLimits::default(),
        })
}

fn joints_strategy() -> impl Strategy<Value = Joints> {
    prop::array::uniform3(-PI..PI).prop_map(|a| Joints::new(a[0], a[1], a[2]))
}

/// True when q is comfortably away from both singularities.
fn well_conditioned(arm: &Arm, q: &Joints) -> bool {
    (q[1] - q[0]).sin().abs() > 0.05 && radius_ref(arm, q).abs() > 0.02
}

/// J by central differences of the reference FK, m/rad.
fn fd_jacobian(arm: &Arm, q: &Joints) -> Mat3 {
    let h = 1e-6;
    let mut m = Mat3::zeros();
    for k in 0..3 {
        let mut qp = *q;
        let mut qm = *q;
        qp[k] += h;
        qm[k] -= h;
        m.set_column(k, &((fk_ref(arm, &qp) - fk_ref(arm, &qm)) / (2.0 * h)));
    }
    m
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn ik_round_trips_on_every_branch(arm in arm_strategy(), q in joints_strategy()) {
        prop_assume!(well_conditioned(&arm, &q));
        let p = fk_ref(&arm, &q);
        prop_assert!((arm.forward(&q) - p).norm() < 1e-14);
        let own = branch_ref(&arm, &q);
        prop_assert_eq!(arm.branch_of(&q), own);
        let mut reachable = 0;
        for branch in Branch::ALL {
            match arm.inverse(&p, branch) {
                Ok(qi) => {
                    reachable += 1;
                    let err = (fk_ref(&arm, &qi) - p).norm();
                    prop_assert!(err < 1e-12, "branch {branch}: |FK(IK(p)) - p| = {err:e}");
                    prop_assert!(qi.iter().all(|a| *a > -PI && *a <= PI), "{qi:?}");
                    prop_assert_eq!(branch_ref(&arm, &qi).elbow, branch.elbow);
                    if branch == own {
                        for k in 0..3 {
                            let d = angle_diff(qi[k], q[k]);
                            prop_assert!(d.abs() < 1e-9, "theta{}: {} vs {}", k + 1, qi[k], q[k]);
                        }
                    }
                }
                Err(KinematicsError::Unreachable { distance_outside, .. }) => {
                    prop_assert!(branch.reach != own.reach, "own branch must be reachable");
                    prop_assert!(distance_outside > 0.0);
                }
                Err(e) => prop_assert!(false, "unexpected error {e}"),
            }
        }
        // solutions(): the same set, each through FK back to p.
        let sols = arm.solutions(&p);
        prop_assert_eq!(sols.len(), reachable);
        prop_assert_eq!(sols.into_iter().count(), reachable);
        prop_assert!(sols.get(own).is_some());
        for IkSolution { branch, q: qs } in sols.iter().copied() {
            prop_assert!((fk_ref(&arm, &qs) - p).norm() < 1e-12, "{branch}");
            prop_assert_eq!(Some(qs), arm.inverse(&p, branch).ok());
        }
    }

    #[test]
    fn jacobian_det_inverse_and_derivative(
        arm in arm_strategy(),
        q in joints_strategy(),
        qd in prop::array::uniform3(-3.0..3.0f64),
    ) {
        prop_assume!(well_conditioned(&arm, &q));
        let qd = Vec3::new(qd[0], qd[1], qd[2]);
        let j = arm.jacobian(&q);
        let fd = fd_jacobian(&arm, &q);
        prop_assert!((j - fd).abs().max() < 1e-8, "J vs FD: {}", (j - fd).abs().max());
        // det: closed form r L1 L2 sin(θ2 − θ1) and nalgebra's LU determinant.
        let det_ref = radius_ref(&arm, &q) * arm.l1 * arm.l2 * (q[1] - q[0]).sin();
        let det = arm.jacobian_det(&q);
        prop_assert!((det - det_ref).abs() < 1e-14, "{det} vs {det_ref}");
        prop_assert!((det - j.determinant()).abs() < 1e-13, "{det} vs {}", j.determinant());
        // J J⁻¹ = J⁻¹ J = I, and J⁻¹ equals nalgebra's numeric inverse.
        let ji = arm.jacobian_inverse(&q).unwrap();
        let cond = 1.0 / ((q[1] - q[0]).sin().abs() * radius_ref(&arm, &q).abs().min(1.0));
        prop_assert!((j * ji - Mat3::identity()).abs().max() < 1e-12 * cond);
        prop_assert!((ji * j - Mat3::identity()).abs().max() < 1e-12 * cond);
        let num = j.try_inverse().unwrap();
        prop_assert!((ji - num).abs().max() < 1e-10 * cond * cond);
        // J̇ against (J(q + h q̇) − J(q − h q̇)) / 2h.
        let h = 1e-6;
        let fd_dot = (arm.jacobian(&(q + qd * h)) - arm.jacobian(&(q - qd * h))) / (2.0 * h);
        let jd = arm.jacobian_dot(&q, &qd);
        prop_assert!((jd - fd_dot).abs().max() < 1e-7, "{}", (jd - fd_dot).abs().max());
        // Singularity measures from their definitions.
        let s = arm.singularity(&q);
        prop_assert!((s.radius - radius_ref(&arm, &q).abs()).abs() < 1e-15);
        prop_assert!((s.elbow - (q[1] - q[0]).sin().abs()).abs() < 1e-15);
    }

    /// forward_state against finite differences of FK along a cubic joint trajectory
    /// q(t) = q0 + q̇ t + q̈ t²/2 + q⃛ t³/6 (exact joint derivatives at t = 0).
    #[test]
    fn forward_state_matches_finite_differences(
        arm in arm_strategy(),
        q in joints_strategy(),
        d in prop::array::uniform9(-2.0..2.0f64),
    ) {
        let js = JointState {
            q,
            qd: Vec3::new(d[0], d[1], d[2]),
            qdd: Vec3::new(d[3], d[4], d[5]),
            qddd: Vec3::new(d[6], d[7], d[8]),
        };
        let qt = |t: f64| js.q + js.qd * t + js.qdd * (t * t / 2.0) + js.qddd * (t * t * t / 6.0);
        let p = |t: f64| fk_ref(&arm, &qt(t));
        // Central differences (error ∝ h²), Richardson-extrapolated to O(h⁴): tight
        // enough to catch a wrong coefficient in the third-order term.
        let fd_v = |h: f64| (p(h) - p(-h)) / (2.0 * h);
        let fd_a = |h: f64| (p(h) - p(0.0) * 2.0 + p(-h)) / (h * h);
        let fd_j = |h: f64| (p(2.0 * h) - p(h) * 2.0 + p(-h) * 2.0 - p(-2.0 * h)) / (2.0 * h * h * h);
        let rich = |f: &dyn Fn(f64) -> Vec3, h: f64| (f(h / 2.0) * 4.0 - f(h)) / 3.0;
        let (v, a, jk) = (rich(&fd_v, 2e-4), rich(&fd_a, 2e-3), rich(&fd_j, 4e-3));
        let c = arm.forward_state(&js);
        prop_assert!((c.p - p(0.0)).norm() < 1e-14);
        prop_assert!((c.v - v).norm() < 1e-9, "v {:?} vs {:?}", c.v, v);
        prop_assert!((c.a - a).norm() < 1e-7, "a {:?} vs {:?}", c.a, a);
        prop_assert!((c.j - jk).norm() < 1e-5, "j {:?} vs {:?}", c.j, jk);
    }

    /// inverse_state against finite differences of IK along a cubic Cartesian path
    /// p(t) = p0 + v t + a t²/2 + j t³/6 (exact ṗ, p̈, p⃛ at t = 0), on every branch.
    #[test]
    fn inverse_state_matches_finite_differences_of_ik(
        arm in arm_strategy(),
        q in joints_strategy(),
        d in prop::array::uniform9(-1.0..1.0f64),
        turns in -2i32..=2,
    ) {
        prop_assume!((q[1] - q[0]).sin().abs() > 0.2 && radius_ref(&arm, &q).abs() > 0.1);
        let p0 = fk_ref(&arm, &q);
        let scale = 0.2 * arm.l1.min(arm.l2);
        let v = Vec3::new(d[0], d[1], d[2]) * scale;
        let a = Vec3::new(d[3], d[4], d[5]) * scale;
        let jv = Vec3::new(d[6], d[7], d[8]) * scale;
        let pt = |t: f64| p0 + v * t + a * (t * t / 2.0) + jv * (t * t * t / 6.0);
        let guard = SingularityGuard::default();
        let mut checked_own = false;
        for branch in Branch::ALL {
            let Ok(q0) = arm.inverse(&p0, branch) else { continue };
            // Skip branches that are themselves near a singularity at p0.
            if (q0[1] - q0[0]).sin().abs() < 0.2 || radius_ref(&arm, &q0).abs() < 0.1 {
                continue;
            }
            let near = q0[2] + f64::from(turns) * TAU + 0.4;
            let cart = CartesianState { p: p0, v, a, j: jv };
            let js = arm.inverse_state(&cart, branch, near, &guard).unwrap();
            // θ3 is the 2π shift of the IK heading nearest `near`.
            prop_assert!((js.q[2] - (q0[2] + f64::from(turns) * TAU)).abs() < 1e-12);
            prop_assert!((js.q[0] - q0[0]).abs() < 1e-15 && (js.q[1] - q0[1]).abs() < 1e-15);
            // IK along the path, unwrapped to the start (no 2π jumps in 4h).
            let qt = |t: f64| {
                let mut qq = arm.inverse(&pt(t), branch).unwrap();
                for k in 0..3 {
                    qq[k] = js.q[k] + angle_diff(qq[k], js.q[k]);
                }
                qq
            };
            // Central differences (error ∝ h²), Richardson-extrapolated to O(h⁴).
            let fd_v = |h: f64| (qt(h) - qt(-h)) / (2.0 * h);
            let fd_a = |h: f64| (qt(h) - qt(0.0) * 2.0 + qt(-h)) / (h * h);
            let fd_j = |h: f64| {
                (qt(2.0 * h) - qt(h) * 2.0 + qt(-h) * 2.0 - qt(-2.0 * h)) / (2.0 * h * h * h)
            };
            let rich = |f: &dyn Fn(f64) -> Vec3, h: f64| (f(h / 2.0) * 4.0 - f(h)) / 3.0;
            let (v_ref, a_ref, j_ref) = (rich(&fd_v, 2e-4), rich(&fd_a, 2e-3), rich(&fd_j, 4e-3));
            // Truncation errors scale with the joint-rate scale Ω (rad/s) of the motion:
            // the k-th derivative is compared to within ε_k (1 + Ω^k).
            let omega = js.qd.norm() + js.qdd.norm().sqrt() + js.qddd.norm().cbrt();
            prop_assert!((js.qd - v_ref).norm() < 1e-8 * (1.0 + omega),
                "{branch}: qd {:?} vs {:?}", js.qd, v_ref);
            prop_assert!((js.qdd - a_ref).norm() < 1e-6 * (1.0 + omega.powi(2)),
                "{branch}: qdd {:?} vs {:?}", js.qdd, a_ref);
            prop_assert!((js.qddd - j_ref).norm() < 1e-4 * (1.0 + omega.powi(3)),
                "{branch}: qddd {:?} vs {:?}", js.qddd, j_ref);
            checked_own |= branch == branch_ref(&arm, &q);
        }
        prop_assert!(checked_own, "the branch of q must have been checked");
    }
}

/// θ3 stays continuous while the heading passes ±π (front: θ3 = φ; back: φ − π), and
/// θ̇3 equals the exact heading rate φ̇.
#[test]
fn theta3_is_continuous_through_pi() {
    let arm = Arm {
        base: Vec3::new(0.1, -0.2, 0.05),
        ..Arm::default()
    };
    let (rho, z, w) = (0.35, 0.1, 1.5); // circle radius m, height m, φ̇ rad/s
    let guard = SingularityGuard::default();
    for branch in Branch::ALL {
        let mut prev: Option<f64> = None;
        let phi0 = 2.0;
        for i in 0..=400 {
            let t = f64::from(i) * 0.005; // φ from 2.0 to 5.0 rad, through π
            let phi = phi0 + w * t;
            let (s, c) = phi.sin_cos();
            let cart = CartesianState {
                p: arm.base + Vec3::new(rho * s, rho * c, z),
                v: Vec3::new(rho * c * w, -rho * s * w, 0.0),
                a: Vec3::new(-rho * s * w * w, -rho * c * w * w, 0.0),
                j: Vec3::new(-rho * c * w * w * w, rho * s * w * w * w, 0.0),
            };
            let near = prev.unwrap_or(match branch.reach {
                Reach::Front => phi0,
                Reach::Back => phi0 - PI,
            });
            let js = arm.inverse_state(&cart, branch, near, &guard).unwrap();
            let expect = match branch.reach {
                Reach::Front => phi,
                Reach::Back => phi - PI,
            };
            assert!(
                (js.q[2] - expect).abs() < 1e-12,
                "{branch} t={t}: {} vs {expect}",
                js.q[2]
            );
            assert!((js.qd[2] - w).abs() < 1e-12, "{branch}: θ̇3 = {}", js.qd[2]);
            assert!(js.qdd[2].abs() < 1e-9 && js.qddd[2].abs() < 1e-8);
            // A horizontal circle about the yaw axis leaves θ1, θ2 at rest.
            assert!(js.qd[0].abs() < 1e-12 && js.qdd[0].abs() < 1e-9);
            if let Some(p) = prev {
                assert!((js.q[2] - p).abs() < 0.01, "jump {p} -> {}", js.q[2]);
            }
            prev = Some(js.q[2]);
        }
    }
}

#[test]
fn unreachable_beyond_and_inside_say_by_how_much() {
    let arm = Arm::default(); // 0.30, 0.25: annulus [0.05, 0.55] m
    let e = arm
        .inverse(&Vec3::new(0.9, 0.0, 0.0), Branch::default())
        .unwrap_err();
    match &e {
        KinematicsError::Unreachable {
            side,
            distance_outside,
            ..
        } => {
            assert_eq!(*side, Side::Beyond);
            assert!((distance_outside - 0.35).abs() < 1e-15);
        }
        other => panic!("{other}"),
    }
    let msg = e.to_string();
    assert!(
        msg.contains("point (0.9, 0, 0) is 0.35 m beyond the reach"),
        "{msg}"
    );
    assert!(msg.contains("[0.05, 0.55] m"), "{msg}");
    let e = arm
        .inverse(&Vec3::new(0.0, 0.02, 0.0), Branch::default())
        .unwrap_err();
    assert!(
        matches!(e, KinematicsError::Unreachable { side: Side::Inside, distance_outside, .. }
            if (distance_outside - 0.03).abs() < 1e-15),
        "{e}"
    );
    assert!(e.to_string().contains("0.03 m inside"), "{e}");
    assert!(arm.solutions(&Vec3::new(0.9, 0.0, 0.0)).is_empty());
}

#[test]
fn unreachable_on_one_reach_only_with_a_tool_offset() {
    // d_r = 0.1: on the front reach the wrist is 0.1 m nearer the axis, on the back
    // 0.1 m farther. ρ = 0.6: front |w| = 0.5 (reachable), back |w| = 0.7 (beyond).
    let arm = Arm {
        tool: ToolOffset { d_r: 0.1, d_z: 0.0 },
        ..Arm::default()
    };
    let p = Vec3::new(0.6, 0.0, 0.0);
    let s = arm.solutions(&p);
    assert_eq!(s.len(), 2);
    assert!(s.iter().all(|x| x.branch.reach == Reach::Front));
    let back = Branch {
        elbow: Elbow::Up,
        reach: Reach::Back,
    };
    let e = arm.inverse(&p, back).unwrap_err();
    assert!(
        matches!(e, KinematicsError::Unreachable { reach: Reach::Back, distance_outside, .. }
            if (distance_outside - 0.15).abs() < 1e-12),
        "{e}"
    );
}

#[test]
fn singular_states_are_errors_not_nan() {
    let arm = Arm::default();
    let guard = SingularityGuard::default();
    // On the yaw axis: IK still returns a finite solution; the rates are refused.
    let on_axis = Vec3::new(0.0, 0.0, 0.3);
    let q = arm.inverse(&on_axis, Branch::default()).unwrap();
    assert!((fk_ref(&arm, &q) - on_axis).norm() < 1e-12);
    assert!(arm.singularity(&q).radius < 1e-12);
    assert!(matches!(
        arm.jacobian_inverse(&q),
        Err(KinematicsError::Singular {
            kind: SingularityKind::YawAxis,
            ..
        })
    ));
    let cart = CartesianState {
        p: on_axis,
        v: Vec3::new(0.1, 0.0, 0.0),
        ..CartesianState::default()
    };
    let e = arm
        .inverse_state(&cart, Branch::default(), 1.25, &guard)
        .unwrap_err();
    assert!(
        matches!(e, KinematicsError::Singular { kind: SingularityKind::YawAxis, measure, .. } if measure < 1e-12),
        "{e}"
    );
    // Stretched: the point at exactly L1 + L2.
    let cart = CartesianState {
        p: Vec3::new(0.0, 0.55, 0.0),
        v: Vec3::new(0.0, 0.0, 0.1),
        ..CartesianState::default()
    };
    let e = arm
        .inverse_state(&cart, Branch::default(), 0.0, &guard)
        .unwrap_err();
    assert!(
        matches!(
            e,
            KinematicsError::Singular {
                kind: SingularityKind::Stretched,
                ..
            }
        ),
        "{e}"
    );
    // Folded (L1 = L2, point at the shoulder height, at the inner boundary).
    let arm2 = Arm::new(0.3, 0.2).unwrap();
    let q = arm2
        .inverse(&Vec3::new(0.0, 0.1, 0.0), Branch::default())
        .unwrap();
    let e = arm2.jacobian_inverse(&q).unwrap_err();
    assert!(
        matches!(
            e,
            KinematicsError::Singular {
                kind: SingularityKind::Folded,
                ..
            }
        ),
        "{e}"
    );
    // A guard of zero still never lets Inf/NaN through.
    let zero = SingularityGuard {
        min_radius: 0.0,
        min_elbow: 0.0,
    };
    let cart = CartesianState {
        p: on_axis,
        v: Vec3::new(0.1, 0.0, 0.0),
        ..CartesianState::default()
    };
    match arm.inverse_state(&cart, Branch::default(), 0.0, &zero) {
        Ok(js) => panic!("expected an error, got {js:?}"),
        Err(e) => assert!(
            matches!(
                e,
                KinematicsError::Singular { .. } | KinematicsError::NonFinite { .. }
            ),
            "{e}"
        ),
    }
}

#[test]
fn out_of_limit_names_the_joint() {
    let mut arm = Arm::default();
    arm.limits.position[1] = Some([-0.5, 0.5]);
    // p with θ2 = 1.0 on elbow down: from FK of a chosen q.
    let q = Joints::new(0.2, 1.0, 0.3);
    let p = fk_ref(&arm, &q);
    let branch = branch_ref(&arm, &q);
    let e = arm.inverse(&p, branch).unwrap_err();
    assert!(
        matches!(e, KinematicsError::JointLimit { joint: 2, value, min, max }
            if (value - 1.0).abs() < 1e-12 && min == -0.5 && max == 0.5),
        "{e}"
    );
    assert!(
        e.to_string()
            .starts_with("theta2 = 1 rad is outside its limits [-0.5, 0.5] rad"),
        "{e}"
    );
    // θ3 limits that need a 2π shift: heading −2.5 rad, allowed [3, 4].
    let mut arm = Arm::default();
    arm.limits.position[2] = Some([3.0, 4.0]);
    let q = Joints::new(0.2, -0.4, -2.5);
    let qi = arm
        .inverse(&fk_ref(&arm, &q), branch_ref(&arm, &q))
        .unwrap();
    assert!((qi[2] - (-2.5 + TAU)).abs() < 1e-12, "{qi:?}");
}

#[test]
fn invalid_arm_fields_and_non_finite_inputs() {
    let e = Arm::new(-0.3, 0.2).unwrap_err();
    assert!(
        matches!(e, KinematicsError::InvalidArm { field: "l1", value, .. } if value == -0.3),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("arm.l1 = -0.3 is invalid: need a length in [1e-6, 1e6] m")
    );
    // Beyond the range the IK's fourth powers of the lengths overflow (an arm of
    // 1e100 m gave NaN angles): refused, naming the field and the range.
    for (l1, l2, field) in [(1e100, 0.3, "l1"), (0.3, 1e-9, "l2"), (2e6, 1.0, "l1")] {
        let e = Arm::new(l1, l2).unwrap_err();
        assert!(
            matches!(e, KinematicsError::InvalidArm { field: f, .. } if f == field),
            "{e}"
        );
        assert!(e.to_string().contains("in [1e-6, 1e6] m"), "{e}");
    }
    assert!(Arm::new(1e6, 1e-6).is_ok());
    let e = Arm::new(0.3, f64::NAN).unwrap_err();
    assert!(
        matches!(e, KinematicsError::InvalidArm { field: "l2", .. }),
        "{e}"
    );
    let arm = Arm {
        base: Vec3::new(0.0, f64::INFINITY, 0.0),
        ..Arm::default()
    };
    assert!(matches!(
        arm.validate(),
        Err(KinematicsError::InvalidArm {
            field: "base[1]",
            ..
        })
    ));
    let mut arm = Arm::default();
    arm.limits.position[2] = Some([1.0, -1.0]);
    let e = arm.validate().unwrap_err();
    assert!(e.to_string().contains("limits.theta3 = [1, -1]"), "{e}");
    let arm = Arm::default();
    let e = arm
        .inverse(&Vec3::new(0.1, f64::NAN, 0.0), Branch::default())
        .unwrap_err();
    assert!(
        matches!(
            e,
            KinematicsError::NonFinite {
                field: "point.y",
                ..
            }
        ),
        "{e}"
    );
    let cart = CartesianState {
        p: Vec3::new(0.3, 0.2, 0.1),
        a: Vec3::new(0.0, 0.0, f64::NEG_INFINITY),
        ..CartesianState::default()
    };
    let e = arm
        .inverse_state(&cart, Branch::default(), 0.0, &SingularityGuard::default())
        .unwrap_err();
    assert!(
        matches!(
            e,
            KinematicsError::NonFinite {
                field: "acceleration.z",
                ..
            }
        ),
        "{e}"
    );
    let e = arm
        .inverse_state(
            &CartesianState {
                p: Vec3::new(0.3, 0.2, 0.1),
                ..CartesianState::default()
            },
            Branch::default(),
            f64::NAN,
            &SingularityGuard::default(),
        )
        .unwrap_err();
    assert!(
        matches!(
            e,
            KinematicsError::NonFinite {
                field: "theta3_near",
                ..
            }
        ),
        "{e}"
    );
    assert!(arm.solutions(&Vec3::new(f64::NAN, 0.0, 0.0)).is_empty());
}

#[test]
fn arm_spec_from_toml() {
    let text = r#"
        [arm]
        l1 = 0.4
        l2 = 0.35
        base = [0.1, 0.2, 0.3]
        tool = [0.05, -0.02]
        elbow = "down"
        reach = "back"
        [arm.limits]
        theta1_deg = [-90, 90]
        theta2 = [-2.0, 2.0]
        theta3_deg = [-180, 180]
        alpha_deg = [90, 180, 360]
        jerk = [100.0, 200.0, 300.0]

        [path]
        type = "line"
        from = [0.3, 0.0, 0.1]
        to = [0.3, 0.2, 0.1]
        [profile]
        type = "trapezoidal"
    "#;
    let (arm, branch) = arm_from_toml(text).unwrap();
    assert_eq!(
        branch,
        Branch {
            elbow: Elbow::Down,
            reach: Reach::Back
        }
    );
    assert_eq!(arm.l1, 0.4);
    assert_eq!(arm.base, Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(
        arm.tool,
        ToolOffset {
            d_r: 0.05,
            d_z: -0.02
        }
    );
    let deg = PI / 180.0;
    let [lo, hi] = arm.limits.position[0].unwrap();
    assert!((lo + 90.0 * deg).abs() < 1e-15 && (hi - 90.0 * deg).abs() < 1e-15);
    assert_eq!(arm.limits.position[1], Some([-2.0, 2.0]));
    assert!((arm.limits.position[2].unwrap()[1] - PI).abs() < 1e-15);
    assert!((arm.limits.acceleration[2].unwrap() - TAU).abs() < 1e-15);
    assert_eq!(arm.limits.velocity, [None; 3]);
    assert_eq!(arm.limits.jerk, [Some(100.0), Some(200.0), Some(300.0)]);

    // The same through the serde type directly (as the job file loader uses it).
    let spec: ArmSpec = toml::from_str("l1 = 0.3\nl2 = 0.25\n").unwrap();
    assert_eq!(spec.build().unwrap(), (Arm::default(), Branch::default()));

    // Unknown key, in [arm] and in [arm.limits]: rejected, named, one line.
    for bad in [
        "[arm]\nl1 = 0.3\nl2 = 0.25\nl3 = 0.1\n",
        "[arm]\nl1 = 0.3\nl2 = 0.25\n[arm.limits]\ntheta4 = [0, 1]\n",
    ] {
        let e = arm_from_toml(bad).unwrap_err().to_string();
        assert!(e.contains("l3") || e.contains("theta4"), "{e}");
        assert!(e.contains("line"), "{e}");
        assert!(!e.contains('\n'), "{e}");
    }
    // Both rad and _deg for one joint.
    let e = arm_from_toml(
        "[arm]\nl1 = 0.3\nl2 = 0.25\n[arm.limits]\nomega = [1, 1, 1]\nomega_deg = [1, 1, 1]\n",
    )
    .unwrap_err();
    assert!(
        matches!(e, KinematicsError::ConflictingKeys { key: "omega" }),
        "{e}"
    );
    // Wrong branch word.
    let e = arm_from_toml("[arm]\nl1 = 0.3\nl2 = 0.25\nreach = \"side\"\n").unwrap_err();
    assert!(e.to_string().contains("side"), "{e}");
}
