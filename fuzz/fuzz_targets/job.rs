//! Arbitrary bytes as a job file: parse, validate, build the trajectory and plan a
//! few samples. Nothing may panic, and every sample that comes out must be finite.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scara3d::io::JobSpec;
use scara3d::plan;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(spec) = JobSpec::from_toml(text) else {
        return;
    };
    let Ok(job) = spec.build() else { return };
    let Ok((traj, mut options)) = job.into_trajectory() else {
        return;
    };
    // A low rate and a small cap: the fuzzer is after bad values, not long runs.
    options.rate = options.rate.min(20.0);
    options.max_samples = options.max_samples.min(400);
    options.threads = 1;
    let Ok((traj, _)) = plan::fit(traj, &options) else {
        return;
    };
    let _ = plan::run(
        &traj,
        &options,
        None,
        &mut |chunk, _| {
            for s in chunk {
                for (i, v) in s.row().iter().enumerate() {
                    assert!(
                        v.is_finite(),
                        "non-finite {} = {v} at t = {}",
                        plan::COLUMNS[i],
                        s.t
                    );
                }
            }
            Ok(())
        },
        &mut |_, _| {},
    );
});
