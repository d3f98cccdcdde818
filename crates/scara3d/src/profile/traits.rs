//! The capability trait every motion profile implements.

/// Arc length and its first three time derivatives at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProfileSample {
    /// Distance along the path s(t), m.
    pub s: f64,
    /// Path speed ṡ(t), m/s.
    pub v: f64,
    /// Path acceleration s̈(t), m/s².
    pub a: f64,
    /// Path jerk s⃛(t), m/s³.
    pub j: f64,
}

/// Largest magnitudes a profile reaches over [0, T].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProfilePeaks {
    /// max ṡ, m/s.
    pub v: f64,
    /// max s̈ (acceleration), m/s².
    pub a: f64,
    /// max −s̈ (deceleration), m/s².
    pub d: f64,
    /// max |s⃛|, m/s³ (∞ for a profile with jumps in acceleration, e.g. trapezoidal).
    pub j: f64,
}

/// A rest-to-rest motion law s(t) over a length L on [0, T].
///
/// `eval` is right-continuous at switch times and holds the end states outside
/// [0, T]: s = 0 before 0 and s = L after T, with zero derivatives. Evaluation is a
/// lookup plus a closed-form expression and never allocates.
pub trait Profile: Send + Sync + std::fmt::Debug {
    /// The length L covered, m.
    fn length(&self) -> f64;
    /// The duration T, s.
    fn duration(&self) -> f64;
    /// s, ṡ, s̈, s⃛ at time t (s).
    fn eval(&self, t: f64) -> ProfileSample;
    /// [`Profile::eval`] at four times (s): the same samples, to the bit. The
    /// default calls `eval` four times; the built-in profiles evaluate the four in
    /// one call. The planner's sampling evaluates four runs of samples at a time
    /// with it.
    fn eval4(&self, t: [f64; 4]) -> [ProfileSample; 4] {
        [
            self.eval(t[0]),
            self.eval(t[1]),
            self.eval(t[2]),
            self.eval(t[3]),
        ]
    }
    /// The largest speed, acceleration, deceleration and jerk over [0, T].
    fn peaks(&self) -> ProfilePeaks;
    /// The times (s), increasing, from 0 to T inclusive, where the law changes phase.
    fn switch_times(&self) -> &[f64];
    /// The job-file name of the profile type, e.g. `"s-curve"`.
    fn kind(&self) -> &'static str;
}
