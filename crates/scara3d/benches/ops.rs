//! A load-robust companion to the criterion benches (issue 6): each hot operation
//! runs in its own `#[inline(never)]` function for a fixed number of calls, and the
//! report gives, per call, the minimum and the median wall time over 9 rounds. The
//! minimum is the figure least disturbed by other processes on a shared machine.
//!
//! The same functions are the unit of the instruction counts in BENCHMARKS.md:
//! `valgrind --tool=callgrind` on this binary, then the inclusive instructions of
//! `ops::op_*` divided by the calls (`OPS_N`, default 20 000 per round).
//!
//! Results go to `black_box` by reference: a large one passed by value (or through
//! `.ok()`) is copied with a `memcpy` call in the timed loop, which no caller pays
//! (seventeenth session: `pose_jacobian` 31.6 → 23.4 ns, `pipeline_sample/line`
//! 131 → 117 ns).
//!
//! Run: `cargo bench -p scara3d --bench ops` (or `OPS_N=2000 OPS_ROUNDS=1` under
//! valgrind, see BENCHMARKS.md).

#![allow(clippy::print_stdout, reason = "this binary's output is its report")]

use scara3d::io::{Format, Job, JobSpec};
use scara3d::kinematics::{Arm, Branch, SingularityGuard};
use scara3d::path::PathSpec;
use scara3d::plan::Trajectory;
use scara3d::profile::{ProfileKind, ProfileSpec};
use scara3d::{CartesianState, JointState, Joints, Vec3};
use std::hint::black_box;
use std::time::Instant;

const LINE: &str = include_str!("../../../examples/01-line.toml");
const HELIX: &str = include_str!("../../../examples/03-helix.toml");
const SPLINE_SCURVE: &str = include_str!("../../../examples/07-spline.toml");

/// Ring size of the kinematics inputs.
const RING: usize = 256;

fn spline_trapezoidal() -> String {
    let head = SPLINE_SCURVE
        .split("[profile]")
        .next()
        .expect("the example has a [profile] table");
    format!("{head}[profile]\ntype = \"trapezoidal\"\nv_max = 0.30\na_max = 1.5\n")
}

fn trajectory(toml: &str) -> Trajectory {
    Job::from_toml(toml)
        .expect("job parses")
        .into_trajectory()
        .expect("trajectory plans")
        .0
}

/// Reachable joint states on the default branch (fixed-seed LCG), as in
/// benches/kinematics.rs.
fn states(arm: &Arm) -> (Vec<JointState>, Vec<CartesianState>) {
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    let mut rng = |lo: f64, hi: f64| {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((x >> 11) as f64 / (1u64 << 53) as f64)
    };
    let (mut js, mut cs) = (Vec::new(), Vec::new());
    while js.len() < RING {
        let t1 = rng(-0.5, 1.6);
        let t2 = t1 + rng(-2.6, -0.3);
        let q = Joints::new(t1, t2, rng(-3.1, 3.1));
        if arm.l1 * t1.cos() + arm.l2 * t2.cos() <= 0.05 {
            continue;
        }
        let mut v = |k: f64| Vec3::new(rng(-k, k), rng(-k, k), rng(-k, k));
        let s = JointState {
            q,
            qd: v(2.0),
            qdd: v(20.0),
            qddd: v(200.0),
        };
        cs.push(arm.forward_state(&s));
        js.push(s);
    }
    (js, cs)
}

#[inline(never)]
fn op_ik(arm: &Arm, points: &[Vec3], n: usize) {
    for i in 0..n {
        black_box(&arm.inverse(black_box(&points[i % RING]), Branch::default()));
    }
}

/// IK of the same points through the batch API (four at a time in SIMD lanes), per
/// point: `n` points in batches of the ring's size.
#[inline(never)]
fn op_ik_many(arm: &Arm, points: &[Vec3], n: usize) {
    let mut out = Vec::with_capacity(points.len());
    let mut done = 0;
    while done < n {
        let len = (n - done).min(points.len());
        arm.inverse_many(black_box(&points[..len]), Branch::default(), &mut out)
            .expect("reachable");
        black_box(&out);
        done += len;
    }
}

#[inline(never)]
fn op_forward(arm: &Arm, js: &[JointState], n: usize) {
    for i in 0..n {
        black_box(&arm.forward(black_box(&js[i % RING].q)));
    }
}

/// IK along a smooth sweep (consecutive points close together, as the planner
/// visits them; branch outcomes then repeat from call to call).
#[inline(never)]
fn op_ik_sweep(arm: &Arm, points: &[Vec3], n: usize) {
    for i in 0..n {
        black_box(&arm.inverse(black_box(&points[i % points.len()]), Branch::default()));
    }
}

#[inline(never)]
fn op_fk_j_jinv(arm: &Arm, js: &[JointState], n: usize) {
    for i in 0..n {
        let q = black_box(&js[i % RING].q);
        black_box(&(
            arm.forward(q),
            arm.jacobian(q),
            arm.jacobian_inverse(q).ok(),
        ));
    }
}

#[inline(never)]
fn op_pose_jacobian(arm: &Arm, js: &[JointState], n: usize) {
    let guard = SingularityGuard::default();
    for i in 0..n {
        black_box(&arm.pose_jacobian(black_box(&js[i % RING].q), &guard));
    }
}

#[inline(never)]
fn op_jacobian_dot(arm: &Arm, js: &[JointState], n: usize) {
    for i in 0..n {
        let s = black_box(&js[i % RING]);
        black_box(&arm.jacobian_dot(&s.q, &s.qd));
    }
}

#[inline(never)]
fn op_inverse_state(arm: &Arm, js: &[JointState], cs: &[CartesianState], n: usize) {
    let guard = SingularityGuard::default();
    for i in 0..n {
        let k = i % RING;
        black_box(&arm.inverse_state(black_box(&cs[k]), Branch::default(), js[k].q.z, &guard));
    }
}

#[inline(never)]
fn op_locate_sequential(path: &scara3d::path::Path, n: usize) {
    let l = path.length();
    let mut cursor = path.cursor();
    let steps = 10_000usize;
    for i in 0..n {
        let k = i % (steps + 1);
        if k == 0 {
            cursor = path.cursor();
        }
        black_box(path.locate(black_box(l * k as f64 / steps as f64), &mut cursor));
    }
}

#[inline(never)]
fn op_curve_eval(path: &scara3d::path::Path, n: usize) {
    let (u0, u1) = path.domain();
    for i in 0..n {
        let u = u0 + (u1 - u0) * ((i % 1000) as f64 + 0.5) / 1000.0;
        black_box(path.eval(black_box(u)));
    }
}

#[inline(never)]
fn op_profile_eval(p: &dyn scara3d::profile::Profile, n: usize) {
    let t_end = p.duration();
    for i in 0..n {
        let t = t_end * ((i % 1000) as f64 + 0.5) / 1000.0;
        black_box(p.eval(black_box(t)));
    }
}

#[inline(never)]
fn op_pipeline(traj: &Trajectory, n: usize) {
    let count = traj.sample_count(1000.0).expect("count") as usize;
    let mut sampler = traj.sampler();
    for i in 0..n {
        let k = i % count;
        if k == 0 {
            sampler = traj.sampler();
        }
        black_box(&sampler.at(black_box(k as f64 / 1000.0)));
    }
}

/// The pipeline as the planner runs it: `Sampler::fill` in buffers of 256 samples
/// (joint states four at a time in SIMD lanes), `n` samples in all.
#[inline(never)]
fn op_pipeline_fill(traj: &Trajectory, n: usize) {
    let count = traj.sample_count(1000.0).expect("count");
    let mut buf = vec![scara3d::plan::Sample::default(); 256];
    let mut sampler = traj.sampler();
    let (mut done, mut first) = (0, 0u64);
    while done < n {
        if first >= count {
            first = 0;
            sampler = traj.sampler();
        }
        let len = (n - done).min(256).min((count - first) as usize);
        sampler
            .fill(first, 1000.0, black_box(&mut buf[..len]))
            .expect("samples");
        black_box(&buf);
        first += len as u64;
        done += len;
    }
}

/// The pipeline as the planner's chunks run it: `Trajectory::fill_split` of
/// 4096-sample buffers (four runs of 1024 from fresh cursors, one sample of each in
/// SIMD lanes), `n` samples in all.
#[inline(never)]
fn op_pipeline_split(traj: &Trajectory, n: usize) {
    let count = traj.sample_count(1000.0).expect("count");
    let mut buf = vec![scara3d::plan::Sample::default(); 4096];
    let (mut done, mut first) = (0, 0u64);
    while done < n {
        if first >= count {
            first = 0;
        }
        let len = (n - done).min(4096).min((count - first) as usize);
        traj.fill_split(first, 1000.0, black_box(&mut buf[..len]))
            .expect("samples");
        black_box(&buf);
        first += len as u64;
        done += len;
    }
}

/// The pipeline through the public stream, `Trajectory::samples` (blocks of 64
/// computed ahead with `Sampler::fill`), `n` samples in all.
#[inline(never)]
fn op_pipeline_stream(traj: &Trajectory, n: usize) {
    let mut done = 0;
    while done < n {
        for s in traj.samples(1000.0).expect("count").take(n - done) {
            black_box(&s);
            done += 1;
        }
    }
}

/// CSV rows of `samples` (the first samples of a trajectory, from index 0), `n`
/// rows in all, encoded in blocks of up to `samples.len()` into one recycled
/// buffer, as `plan -o .csv` does per chunk.
#[inline(never)]
fn op_encode_csv(samples: &[scara3d::plan::Sample], n: usize) {
    let mut out = Vec::new();
    let mut done = 0;
    while done < n {
        let len = (n - done).min(samples.len());
        out.clear();
        Format::Csv
            .encode(0, black_box(&samples[..len]), &mut out)
            .expect("finite");
        black_box(&out);
        done += len;
    }
}

#[inline(never)]
fn op_planning(toml: &str, n: usize) {
    for _ in 0..n {
        black_box(trajectory(black_box(toml)));
    }
}

#[inline(never)]
fn op_build_job(spec: &JobSpec, n: usize) {
    for _ in 0..n {
        black_box(spec.build().ok());
    }
}

/// Runs `f(n)` `rounds` times; returns (min, median) ns per call.
fn time(rounds: usize, n: usize, mut f: impl FnMut(usize)) -> (f64, f64) {
    f(n.min(1000)); // warm up
    let mut per: Vec<f64> = (0..rounds)
        .map(|_| {
            let t = Instant::now();
            f(n);
            t.elapsed().as_secs_f64() * 1e9 / n as f64
        })
        .collect();
    per.sort_by(f64::total_cmp);
    (per[0], per[per.len() / 2])
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument selects ops by substring.
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let env = |k: &str, d: usize| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let n = env("OPS_N", 20_000);
    let rounds = env("OPS_ROUNDS", 9).max(1);

    let arm = Arm::default();
    let (js, cs) = states(&arm);
    let points: Vec<Vec3> = cs.iter().map(|c| c.p).collect();
    // 4096 points on a closed smooth joint-space loop: θ3 once around, the elbow
    // bending and stretching, every atan2 octant visited in order.
    let sweep: Vec<Vec3> = (0..4096)
        .map(|k| {
            let u = std::f64::consts::TAU * k as f64 / 4096.0;
            let t1 = 0.5 + 0.6 * (2.0 * u).sin();
            arm.forward(&Joints::new(t1, t1 - 1.4 + 0.9 * (3.0 * u).cos(), u - 3.1))
        })
        .collect();
    let spline_spec: PathSpec = JobSpec::from_toml(SPLINE_SCURVE).expect("parses").path;
    let spline_path = spline_spec.build().expect("builds");
    let trap = ProfileSpec {
        kind: ProfileKind::Trapezoidal,
        v_max: Some(0.3),
        a_max: Some(1.5),
        ..ProfileSpec::default()
    }
    .build(spline_path.length())
    .expect("profile");
    let spline_trap = spline_trapezoidal();
    let t_line = trajectory(LINE);
    let t_helix = trajectory(HELIX);
    let t_spline = trajectory(&spline_trap);
    let job_spec = JobSpec::from_toml(&spline_trap).expect("parses");
    let mut planned = vec![scara3d::plan::Sample::default(); 4096];
    t_spline
        .sampler()
        .fill(0, 1000.0, &mut planned)
        .expect("samples");
    let plan_n = (n / 100).max(1);

    type Op<'a> = (&'a str, usize, Box<dyn FnMut(usize) + 'a>);
    let ops: Vec<Op> = vec![
        ("ik_one_branch", n, Box::new(|k| op_ik(&arm, &points, k))),
        ("ik_sweep", n, Box::new(|k| op_ik_sweep(&arm, &sweep, k))),
        ("ik_many", n, Box::new(|k| op_ik_many(&arm, &points, k))),
        ("forward", n, Box::new(|k| op_forward(&arm, &js, k))),
        ("fk_j_jinv", n, Box::new(|k| op_fk_j_jinv(&arm, &js, k))),
        (
            "pose_jacobian",
            n,
            Box::new(|k| op_pose_jacobian(&arm, &js, k)),
        ),
        (
            "jacobian_dot",
            n,
            Box::new(|k| op_jacobian_dot(&arm, &js, k)),
        ),
        (
            "inverse_state",
            n,
            Box::new(|k| op_inverse_state(&arm, &js, &cs, k)),
        ),
        (
            "curve_eval/spline",
            n,
            Box::new(|k| op_curve_eval(&spline_path, k)),
        ),
        (
            "locate_sequential/spline",
            n,
            Box::new(|k| op_locate_sequential(&spline_path, k)),
        ),
        (
            "profile_eval/trapezoidal",
            n,
            Box::new(|k| op_profile_eval(trap.as_ref(), k)),
        ),
        (
            "pipeline_sample/line-trapezoidal",
            n,
            Box::new(|k| op_pipeline(&t_line, k)),
        ),
        (
            "pipeline_sample/helix-scurve",
            n,
            Box::new(|k| op_pipeline(&t_helix, k)),
        ),
        (
            "pipeline_sample/spline-trapezoidal",
            n,
            Box::new(|k| op_pipeline(&t_spline, k)),
        ),
        (
            "pipeline_fill/line-trapezoidal",
            n,
            Box::new(|k| op_pipeline_fill(&t_line, k)),
        ),
        (
            "pipeline_fill/spline-trapezoidal",
            n,
            Box::new(|k| op_pipeline_fill(&t_spline, k)),
        ),
        (
            "pipeline_split/line-trapezoidal",
            n,
            Box::new(|k| op_pipeline_split(&t_line, k)),
        ),
        (
            "pipeline_split/spline-trapezoidal",
            n,
            Box::new(|k| op_pipeline_split(&t_spline, k)),
        ),
        (
            "pipeline_stream/spline-trapezoidal",
            n,
            Box::new(|k| op_pipeline_stream(&t_spline, k)),
        ),
        (
            "encode_csv/spline-trapezoidal",
            n,
            Box::new(|k| op_encode_csv(&planned, k)),
        ),
        (
            "planning/spline-trapezoidal/build_job",
            plan_n,
            Box::new(|k| op_build_job(&job_spec, k)),
        ),
        (
            "planning/spline-trapezoidal/whole",
            plan_n,
            Box::new(|k| op_planning(&spline_trap, k)),
        ),
    ];
    println!(
        "{:<40} {:>12} {:>12}  calls/round",
        "op", "min ns", "median ns"
    );
    for (name, calls, mut f) in ops {
        if filter.as_deref().is_some_and(|p| !name.contains(p)) {
            continue;
        }
        let (min, med) = time(rounds, calls, &mut f);
        println!("{name:<40} {min:>12.1} {med:>12.1}  {calls}");
    }
}
