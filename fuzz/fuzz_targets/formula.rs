//! Arbitrary bytes as a formula in t: parse, then evaluate and check at a few t.
//! Nothing may panic; `value` must equal `eval(t).v`, a successful `check` must be
//! finite, and a failed one must name the variable's value.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scara3d::expr::Formula;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(f) = Formula::parse(src, "t") else {
        return;
    };
    for t in [0.0, 0.5, -1.0, 1.0, 3.0, 1e-300, -1e300] {
        let j = f.eval(t);
        let v = f.value(t);
        // Equal as numbers (`min(t, -0)` at t = 0 may give 0 on one path and -0 on
        // the other: a tie of min/max in value is broken by the derivatives in `eval`).
        assert!(
            v == j.v || (v.is_nan() && j.v.is_nan()),
            "value {v} and eval {} differ at t = {t}",
            j.v
        );
        match f.check(t) {
            Ok(c) => assert!(c.is_finite(), "check Ok but not finite: {c:?}"),
            Err(e) => assert!(e.to_string().contains("t = "), "{e}"),
        }
    }
});
