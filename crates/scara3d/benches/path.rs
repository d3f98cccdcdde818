//! Benchmarks of the path layer (issue 6), for every path type of the bundled
//! examples (examples/01…10): building the arc-length table at the relative
//! tolerances 1e-6, 1e-8, 1e-10 and 1e-12; one curve evaluation; the inverse arc
//! length u(s) per sample in sequence (warm cursor, s increasing by L/10 000 per
//! call, i.e. 1 kHz over a 10 s motion) and cold (a fresh cursor, pseudo-random s).
//!
//! Run: `cargo bench -p scara3d --bench path`.

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use scara3d::path::{Path, PathSpec};
use std::hint::black_box;
use std::time::Duration;

#[derive(serde::Deserialize)]
struct Job {
    path: PathSpec,
}

/// (type name, the `[path]` table of its example).
fn example_paths() -> Vec<(String, PathSpec)> {
    let texts = [
        include_str!("../../../examples/01-line.toml"),
        include_str!("../../../examples/02-arc.toml"),
        include_str!("../../../examples/03-helix.toml"),
        include_str!("../../../examples/04-parametric.toml"),
        include_str!("../../../examples/05-spherical.toml"),
        include_str!("../../../examples/06-bezier.toml"),
        include_str!("../../../examples/07-spline.toml"),
        include_str!("../../../examples/08-spherical-spline.toml"),
        include_str!("../../../examples/09-bezier-spline.toml"),
        include_str!("../../../examples/10-composite.toml"),
    ];
    texts
        .iter()
        .map(|t| {
            let job: Job = toml::from_str(t).expect("example parses");
            (job.path.kind.clone(), job.path)
        })
        .collect()
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1000))
}

fn arc_length_table(c: &mut Criterion) {
    let mut g = c.benchmark_group("arclength_table");
    for (kind, spec) in example_paths() {
        for tol in [1e-6, 1e-8, 1e-10, 1e-12] {
            let id = BenchmarkId::new(kind.as_str(), format!("{tol:e}"));
            g.bench_function(id, |b| {
                b.iter_batched(
                    || spec.build_curve().expect("example builds"),
                    |curve| black_box(Path::new(curve, black_box(tol)).expect("table")),
                    BatchSize::SmallInput,
                );
            });
        }
    }
    g.finish();
}

fn curve_eval(c: &mut Criterion) {
    let mut g = c.benchmark_group("curve_eval");
    for (kind, spec) in example_paths() {
        let path = spec.build().expect("example builds");
        let (u0, u1) = path.domain();
        let us: Vec<f64> = (0..256)
            .map(|i| u0 + (u1 - u0) * (f64::from(i) + 0.5) / 256.0)
            .collect();
        let mut i = 0usize;
        g.bench_function(kind.as_str(), |b| {
            b.iter(|| {
                i = (i + 1) % 256;
                black_box(path.eval(black_box(us[i])))
            });
        });
    }
    g.finish();
}

fn locate(c: &mut Criterion) {
    let mut g = c.benchmark_group("locate_sequential");
    let paths: Vec<(String, Path)> = example_paths()
        .into_iter()
        .map(|(k, s)| (k, s.build().expect("example builds")))
        .collect();
    for (kind, path) in &paths {
        let l = path.length();
        let steps = 10_000u32;
        let mut k = 0u32;
        let mut cursor = path.cursor();
        g.bench_function(kind.as_str(), |b| {
            b.iter(|| {
                k += 1;
                if k > steps {
                    k = 0;
                    cursor = path.cursor();
                }
                let s = l * f64::from(k) / f64::from(steps);
                black_box(path.locate(black_box(s), &mut cursor))
            });
        });
    }
    g.finish();
    let mut g = c.benchmark_group("locate_cold");
    for (kind, path) in &paths {
        let l = path.length();
        let ss: Vec<f64> = (0..256u32)
            .map(|i| l * f64::from((i * 97) % 256) / 255.0)
            .collect();
        let mut i = 0usize;
        g.bench_function(kind.as_str(), |b| {
            b.iter(|| {
                i = (i + 1) % 256;
                let mut cursor = path.cursor();
                black_box(path.locate(black_box(ss[i]), &mut cursor))
            });
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = config();
    targets = arc_length_table, curve_eval, locate
}
criterion_main!(benches);
