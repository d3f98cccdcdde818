//! Tests of the fast paths added for issue 6, against independent references:
//! long sequential arc-length inversions (the Hermite steps and their drift bound)
//! against the closed-form arc length of a parabola, and the algebraic IK sines and
//! cosines against FK written out here and the forward differential map.

use scara3d::Vec3;
use scara3d::kinematics::{Arm, Branch, Elbow, Reach, SingularityGuard};
use scara3d::path::{Curve, CurvePoint, Path};
use scara3d::{CartesianState, JointState, Joints};

/// C(u) = (u, a u², 0), u ∈ [0, x1].
#[derive(Debug)]
struct Parabola {
    a: f64,
    x1: f64,
}

impl Curve for Parabola {
    fn domain(&self) -> (f64, f64) {
        (0.0, self.x1)
    }
    fn eval(&self, u: f64) -> CurvePoint {
        CurvePoint {
            p: Vec3::new(u, self.a * u * u, 0.0),
            d1: Vec3::new(1.0, 2.0 * self.a * u, 0.0),
            d2: Vec3::new(0.0, 2.0 * self.a, 0.0),
            d3: Vec3::zeros(),
        }
    }
    fn kind(&self) -> &'static str {
        "test-parabola"
    }
}

/// Closed form: ∫_0^x sqrt(1 + 4a²v²) dv = x sqrt(1 + 4a²x²)/2 + asinh(2ax)/(4a).
fn parabola_length(a: f64, x: f64) -> f64 {
    0.5 * x * (1.0 + 4.0 * a * a * x * x).sqrt() + (2.0 * a * x).asinh() / (4.0 * a)
}

/// 200 000 tiny forward steps (many more per table interval than the drift budget
/// allows, so the re-anchoring is exercised): every result within 2e-12·L of the
/// closed-form arc length, u non-decreasing, and equal to a cold inversion.
#[test]
fn long_sequential_inversion_stays_within_tolerance() {
    for (a, x1, tol) in [(2.0, 1.5, 1e-10), (0.3, 3.0, 1e-6), (5.0, 1.0, 1e-12)] {
        let p = Path::new(Box::new(Parabola { a, x1 }), tol).unwrap();
        let l = p.length();
        assert!((l - parabola_length(a, x1)).abs() <= tol * l);
        let n = 200_000;
        let mut cur = p.cursor();
        let mut prev = 0.0;
        let mut worst = 0.0f64;
        for i in 0..=n {
            let s = l * f64::from(i) / f64::from(n);
            let r = p.locate(s, &mut cur);
            assert!(r.u >= prev, "a={a}: u went back at s={s}");
            prev = r.u;
            assert_eq!(r.point, p.eval(r.u));
            if i % 97 == 0 || i == n {
                let err = (parabola_length(a, r.u) - s).abs();
                worst = worst.max(err / l);
                assert!(err <= 2e-12 * l, "a={a} tol={tol:e}: s={s}: {err:e}");
                let cold = p.u_at(s);
                assert!((cold - r.u).abs() * r.point.d1.norm() <= 4e-12 * l);
            }
        }
        assert!(worst < 2e-12, "{worst:e}");
    }
}

/// Steps of every size and direction, mixed: each result as accurate as a cold one.
#[test]
fn mixed_steps_agree_with_the_closed_form() {
    let (a, x1) = (1.5, 2.0);
    let p = Path::new(Box::new(Parabola { a, x1 }), 1e-10).unwrap();
    let l = p.length();
    let mut cur = p.cursor();
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut s = 0.0;
    for i in 0..20_000 {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let r = (state >> 11) as f64 / (1u64 << 53) as f64;
        let step = match i % 4 {
            0 => 1e-9 * l,
            1 => 1e-4 * l * r,
            2 => -1e-3 * l * r,
            _ => 0.05 * l * (r - 0.3),
        };
        s = (s + step).clamp(0.0, l);
        let u = p.locate(s, &mut cur).u;
        let err = (parabola_length(a, u) - s).abs();
        assert!(err <= 2e-12 * l, "step {i}: s={s}: {err:e}");
    }
}

/// The reference FK, written out from DESIGN.md.
fn fk_ref(arm: &Arm, q: &Joints) -> Vec3 {
    let r = arm.l1 * q.x.cos() + arm.l2 * q.y.cos() + arm.tool.d_r;
    Vec3::new(
        arm.base.x + r * q.z.sin(),
        arm.base.y + r * q.z.cos(),
        arm.base.z + arm.l1 * q.x.sin() + arm.l2 * q.y.sin() + arm.tool.d_z,
    )
}

/// IK on every branch over a grid of joint states: FK(IK(p)) = p to 1e-12 m, and the
/// joint rates of `inverse_state` reproduce the Cartesian state through
/// `forward_state` (the sines and cosines now come from the geometry, not from
/// sin/cos of the returned angles: both must agree).
#[test]
fn algebraic_ik_trig_round_trips_on_every_branch() {
    let arm = Arm {
        base: Vec3::new(0.1, -0.05, 0.2),
        tool: scara3d::kinematics::ToolOffset {
            d_r: 0.04,
            d_z: -0.03,
        },
        ..Arm::new(0.30, 0.22).unwrap()
    };
    let guard = SingularityGuard::default();
    let mut checked = 0;
    for i in 0..12 {
        for k in 0..12 {
            for m in 0..6 {
                let q = Joints::new(
                    -3.0 + 0.5 * f64::from(i) + 0.01,
                    -3.1 + 0.52 * f64::from(k),
                    -3.0 + 1.1 * f64::from(m),
                );
                let s = arm.singularity(&q);
                if s.radius < 1e-3 || s.elbow < 1e-3 {
                    continue;
                }
                let js = JointState {
                    q,
                    qd: Vec3::new(0.7, -1.1, 0.4),
                    qdd: Vec3::new(3.0, 2.0, -5.0),
                    qddd: Vec3::new(-20.0, 30.0, 10.0),
                };
                let cart: CartesianState = arm.forward_state(&js);
                let branch = arm.branch_of(&q);
                let p = fk_ref(&arm, &q);
                let qi = arm.inverse(&p, branch).unwrap();
                assert!((fk_ref(&arm, &qi) - p).norm() < 1e-12, "{q:?}");
                let back = arm.inverse_state(&cart, branch, q.z, &guard).unwrap();
                let tol = |x: &Vec3| 1e-8 * (1.0 + x.norm()) / s.elbow.min(s.radius);
                assert!((back.qd - js.qd).norm() < tol(&js.qd), "{q:?}");
                assert!((back.qdd - js.qdd).norm() < tol(&js.qdd), "{q:?}");
                assert!((back.qddd - js.qddd).norm() < 10.0 * tol(&js.qddd), "{q:?}");
                checked += 1;
            }
        }
    }
    assert!(checked > 500, "{checked}");
    // Every branch name is exercised.
    let p = Vec3::new(0.3, 0.2, 0.25);
    for elbow in [Elbow::Up, Elbow::Down] {
        for reach in [Reach::Front, Reach::Back] {
            let q = arm.inverse(&p, Branch { elbow, reach }).unwrap();
            assert!((fk_ref(&arm, &q) - p).norm() < 1e-12);
        }
    }
}
