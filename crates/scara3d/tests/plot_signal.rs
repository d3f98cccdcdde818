//! An interrupted plot leaves no temporary file: a signal handler's
//! `io::remove_temporary_files` deletes the plot's as it does the trajectory
//! writers' (found by review: Ctrl-C during a large plot left
//! `.big.png.<pid>-0.tmp.png`). In a test binary of its own, since that call deletes
//! every temporary file of the process.
#![cfg(feature = "plot")]

use scara3d::plot::{PlotData, PlotOptions, render};

#[test]
fn a_plot_interrupted_while_drawing_leaves_no_temporary_file() {
    let dir = std::env::temp_dir().join(format!("scara3d-plot-signal-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut data = PlotData::new();
    for i in 0..20_000 {
        let t = i as f64 * 1e-3;
        let w = [t.sin(), (2.0 * t).cos(), 0.3 * t];
        data.push(t, [0.1 * t, 0.2, 0.3], w, w, w);
    }
    let out = dir.join("big.png");
    let options = PlotOptions {
        width: 8192,
        height: 8192,
        ..PlotOptions::default()
    };
    let target = out.clone();
    let drawing = std::thread::spawn(move || render(&data, &options, &target));
    let temp = |dir: &std::path::Path| {
        std::fs::read_dir(dir)
            .unwrap()
            .filter_map(Result::ok)
            .any(|e| e.file_name().to_string_lossy().contains(".tmp."))
    };
    // Wait for the temporary file, then do what the CLI's signal handler does.
    let start = std::time::Instant::now();
    while !temp(&dir) {
        assert!(
            !drawing.is_finished(),
            "the plot finished before its file was seen"
        );
        assert!(
            start.elapsed().as_secs() < 60,
            "no temporary file within 60 s"
        );
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    assert!(scara3d::io::remove_temporary_files() >= 1);
    assert!(!temp(&dir));
    // (The CLI ends the process here.) The bitmap encoder opens its file by name
    // when it writes, so a drawing that goes on may still complete; either way no
    // temporary file is left.
    let _ = drawing.join().unwrap();
    assert!(!temp(&dir));
    let _ = std::fs::remove_dir_all(&dir);
}
