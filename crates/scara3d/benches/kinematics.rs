//! Benchmarks of the kinematics hot paths (issue 6): closed-form IK of one point on
//! one branch, FK + J + J⁻¹ of one configuration (three calls, `fk_j_jinv`, or the
//! combined `Arm::pose_jacobian`), J̇, and `inverse_state`
//! (IK + q̇ + q̈ + q⃛). Every input set is a fixed ring of 256 reachable states
//! (a fixed-seed LCG), cycled so the branch predictor cannot learn a single input.
//!
//! Results go to `black_box` by reference, where they were built. By value, LLVM
//! moved the large ones into `black_box`'s slot with a `memcpy` call inside the
//! timed loop (176 bytes for `pose_jacobian`, 136 for `solutions`) and copied the
//! IK's 64-byte result twice on the stack, costs no caller pays (seventeenth
//! session: `pose_jacobian` 30.2 → 25.6 ns, `ik_one_branch` 38.7 → 34.0 ns;
//! BENCHMARKS.md).
//!
//! Run: `cargo bench -p scara3d --bench kinematics`.

use criterion::{Criterion, criterion_group, criterion_main};
use scara3d::kinematics::{Arm, Branch, SingularityGuard};
use scara3d::{CartesianState, JointState, Joints, Vec3};
use std::hint::black_box;
use std::time::Duration;

/// Ring size of the inputs.
const N: usize = 256;

/// A fixed-seed LCG in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// 256 configurations on the default branch (elbow up, reach front), away from the
/// singularities: θ2 − θ1 in [−2.6, −0.3], heading in (−π, π), r > 0.05 m.
fn configurations(arm: &Arm) -> Vec<Joints> {
    let mut rng = Lcg(0x2545_f491_4f6c_dd1d);
    let mut out = Vec::with_capacity(N);
    while out.len() < N {
        let t1 = rng.range(-0.5, 1.6);
        let t2 = t1 + rng.range(-2.6, -0.3);
        let t3 = rng.range(-3.1, 3.1);
        let q = Joints::new(t1, t2, t3);
        let r = arm.l1 * t1.cos() + arm.l2 * t2.cos();
        if r > 0.05 {
            out.push(q);
        }
    }
    out
}

/// Joint states (q from [`configurations`], rates of a few rad/s) and their
/// Cartesian states.
fn states(arm: &Arm) -> (Vec<JointState>, Vec<CartesianState>) {
    let mut rng = Lcg(0x9e37_79b9_7f4a_7c15);
    let qs = configurations(arm);
    let mut js = Vec::with_capacity(N);
    let mut cs = Vec::with_capacity(N);
    for q in qs {
        let mut v = || {
            Vec3::new(
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
            )
        };
        let s = JointState {
            q,
            qd: v(),
            qdd: v() * 10.0,
            qddd: v() * 100.0,
        };
        cs.push(arm.forward_state(&s));
        js.push(s);
    }
    (js, cs)
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(400))
        .measurement_time(Duration::from_millis(1500))
}

fn kinematics(c: &mut Criterion) {
    let arm = Arm::default();
    let branch = Branch::default();
    let guard = SingularityGuard::default();
    let qs = configurations(&arm);
    let points: Vec<Vec3> = qs.iter().map(|q| arm.forward(q)).collect();
    let (js, cs) = states(&arm);
    let mut g = c.benchmark_group("kinematics");

    let mut i = 0usize;
    g.bench_function("ik_one_branch", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(&arm.inverse(black_box(&points[i]), branch));
        });
    });
    // The batch API (four points at a time in SIMD lanes): per call of N points.
    let mut out = Vec::with_capacity(N);
    g.bench_function("ik_many_per_batch", |b| {
        b.iter(|| {
            arm.inverse_many(black_box(&points), branch, &mut out)
                .expect("reachable");
            black_box(&out);
        });
    });
    let mut i = 0usize;
    g.bench_function("ik_all_branches", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(&arm.solutions(black_box(&points[i])));
        });
    });
    let mut i = 0usize;
    g.bench_function("fk", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(&arm.forward(black_box(&qs[i])));
        });
    });
    let mut i = 0usize;
    g.bench_function("fk_j_jinv", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            let q = black_box(&qs[i]);
            let p = arm.forward(q);
            let j = arm.jacobian(q);
            let ji = arm.jacobian_inverse(q);
            black_box(&(p, j, ji));
        });
    });
    let mut i = 0usize;
    g.bench_function("pose_jacobian", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(&arm.pose_jacobian(black_box(&qs[i]), &guard));
        });
    });
    let mut i = 0usize;
    g.bench_function("jacobian_dot", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            let s = black_box(&js[i]);
            black_box(&arm.jacobian_dot(&s.q, &s.qd));
        });
    });
    let mut i = 0usize;
    g.bench_function("inverse_state", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            let near = js[i].q.z;
            black_box(&arm.inverse_state(black_box(&cs[i]), branch, near, &guard));
        });
    });
    let mut i = 0usize;
    g.bench_function("forward_state", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(&arm.forward_state(black_box(&js[i])));
        });
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = config();
    targets = kinematics
}
criterion_main!(benches);
