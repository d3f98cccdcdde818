//! Benchmarks of each motion profile's evaluation s, ṡ, s̈, s⃛ at one time (issue 6),
//! at 256 times spread over [0, T] (cycled), and of building each law.
//!
//! Run: `cargo bench -p scara3d --bench profile`.

use criterion::{Criterion, criterion_group, criterion_main};
use scara3d::profile::{Profile, ProfileKind, ProfileSpec};
use std::hint::black_box;
use std::time::Duration;

/// The length of the 5-waypoint spline of examples/07-spline.toml, roughly, m.
const LENGTH: f64 = 0.9;

/// The spec of each law with limits of the examples' size.
fn spec(kind: ProfileKind) -> ProfileSpec {
    let mut s = ProfileSpec {
        kind,
        v_max: Some(0.3),
        a_max: Some(1.5),
        ..ProfileSpec::default()
    };
    match kind {
        ProfileKind::SCurve | ProfileKind::ModifiedTrapezoidal => s.j_max = Some(20.0),
        _ => {}
    }
    s
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1000))
}

fn profiles(c: &mut Criterion) {
    let mut g = c.benchmark_group("profile_eval");
    for kind in ProfileKind::ALL {
        let p: Box<dyn Profile> = spec(kind).build(LENGTH).expect("profile builds");
        let t_end = p.duration();
        let ts: Vec<f64> = (0..256u32)
            .map(|i| t_end * (f64::from(i) + 0.5) / 256.0)
            .collect();
        let mut i = 0usize;
        g.bench_function(kind.name(), |b| {
            b.iter(|| {
                i = (i + 1) % 256;
                black_box(p.eval(black_box(ts[i])))
            });
        });
    }
    g.finish();
    let mut g = c.benchmark_group("profile_build");
    for kind in ProfileKind::ALL {
        let s = spec(kind);
        g.bench_function(kind.name(), |b| {
            b.iter(|| black_box(s.build(black_box(LENGTH)).expect("profile builds")));
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = config();
    targets = profiles
}
criterion_main!(benches);
