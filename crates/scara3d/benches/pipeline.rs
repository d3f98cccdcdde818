//! Benchmarks of the whole per-sample pipeline and of planning (issue 6).
//!
//! - `pipeline_sample/*`: one `Sampler::at(t)` (profile → u(s) → C, C', C'', C''' →
//!   p, ṗ, p̈, p⃛ → IK with θ3 unwrapped → q̇, q̈, q⃛), with t increasing at 1 kHz and
//!   the sampler restarted at the end of the motion: a line (examples/01-line.toml),
//!   the helix (examples/03-helix.toml), and the 5-waypoint spline of
//!   examples/07-spline.toml with a trapezoidal profile (the comparison) and
//!   with the example's own S-curve.
//! - `pipeline_fill/*`, `pipeline_split/*`: the same jobs as the planner samples
//!   them, per sample: `Sampler::fill` of 256-sample buffers (joint states four at a
//!   time in SIMD lanes), and `Trajectory::fill_split` of 4096-sample chunks (four
//!   runs of 1024, one sample of each at a time in lanes: the planner's way).
//! - `planning/*`: for the spline job with the trapezoidal profile, parsing the TOML,
//!   building the job (spline, arc-length table, profile), joining it into a
//!   trajectory (the θ3 reference table), and all three in one.
//!
//! A sample goes to `black_box` by reference, as in benches/kinematics.rs, where
//! results passed by value were copied with `memcpy` inside the timed loop (this
//! bench's loop had no such copy, and reads the same either way).
//!
//! Run: `cargo bench -p scara3d --bench pipeline`.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use scara3d::io::{Job, JobSpec};
use scara3d::plan::Trajectory;
use std::hint::black_box;
use std::time::Duration;

const LINE: &str = include_str!("../../../examples/01-line.toml");
const HELIX: &str = include_str!("../../../examples/03-helix.toml");
const SPLINE_SCURVE: &str = include_str!("../../../examples/07-spline.toml");

/// examples/07-spline.toml with the trapezoidal profile of the comparison.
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

fn config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_millis(2000))
}

fn pipeline(c: &mut Criterion) {
    let spline = spline_trapezoidal();
    let jobs: [(&str, &str); 4] = [
        ("line-trapezoidal", LINE),
        ("helix-scurve", HELIX),
        ("spline-trapezoidal", &spline),
        ("spline-scurve", SPLINE_SCURVE),
    ];
    let mut g = c.benchmark_group("pipeline_sample");
    for (name, toml) in jobs {
        let traj = trajectory(toml);
        let n = traj.sample_count(1000.0).expect("sample count");
        let mut k = 0u64;
        let mut sampler = traj.sampler();
        g.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                if k >= n {
                    k = 0;
                    sampler = traj.sampler();
                }
                let t = k as f64 / 1000.0;
                black_box(&sampler.at(black_box(t)).expect("sample"));
            });
        });
    }
    g.finish();

    // As the planner's passes sample: `Sampler::fill` over buffers of 256 (joint
    // states four at a time in SIMD lanes); throughput per sample.
    let mut g = c.benchmark_group("pipeline_fill");
    g.throughput(criterion::Throughput::Elements(256));
    for (name, toml) in jobs {
        let traj = trajectory(toml);
        let n = traj.sample_count(1000.0).expect("sample count");
        let mut buf = vec![scara3d::plan::Sample::default(); 256];
        let mut first = 0u64;
        let mut sampler = traj.sampler();
        g.bench_function(name, |b| {
            b.iter(|| {
                if first + 256 > n {
                    first = 0;
                    sampler = traj.sampler();
                }
                sampler
                    .fill(first, 1000.0, black_box(&mut buf))
                    .expect("samples");
                first += 256;
                black_box(&buf);
            });
        });
    }
    g.finish();

    // As the planner samples its chunks: `Trajectory::fill_split` over buffers of
    // 4096 (four runs of 1024 from fresh cursors, one sample of each at a time in
    // SIMD lanes); throughput per sample.
    // (Motions shorter than a chunk are one buffer of all their samples.)
    let mut g = c.benchmark_group("pipeline_split");
    for (name, toml) in jobs {
        let traj = trajectory(toml);
        let n = traj.sample_count(1000.0).expect("sample count");
        let len = n.min(4096);
        g.throughput(criterion::Throughput::Elements(len));
        let mut buf = vec![scara3d::plan::Sample::default(); len as usize];
        let mut first = 0u64;
        g.bench_function(name, |b| {
            b.iter(|| {
                if first + len > n {
                    first = 0;
                }
                traj.fill_split(first, 1000.0, black_box(&mut buf))
                    .expect("samples");
                first += len;
                black_box(&buf);
            });
        });
    }
    g.finish();

    let mut g = c.benchmark_group("planning");
    g.bench_function("spline-trapezoidal/parse_toml", |b| {
        b.iter(|| black_box(JobSpec::from_toml(black_box(&spline)).expect("parses")));
    });
    let spec = JobSpec::from_toml(&spline).expect("parses");
    g.bench_function("spline-trapezoidal/build_job", |b| {
        b.iter(|| black_box(spec.build().expect("builds")));
    });
    g.bench_function("spline-trapezoidal/into_trajectory", |b| {
        b.iter_batched(
            || spec.build().expect("builds"),
            |job| black_box(job.into_trajectory().expect("plans")),
            BatchSize::SmallInput,
        );
    });
    g.bench_function("spline-trapezoidal/whole", |b| {
        b.iter(|| black_box(trajectory(black_box(&spline))));
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = config();
    targets = pipeline
}
criterion_main!(benches);
