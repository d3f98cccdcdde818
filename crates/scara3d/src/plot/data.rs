//! The samples a plot draws, and a streaming decimator that keeps their extremes.

use super::PlotError;

/// Default bound on the samples kept by [`PlotDecimator`] (and drawn by
/// [`render`](super::render)).
pub const DEFAULT_MAX_POINTS: usize = 20_000;

/// Smallest accepted bound of [`PlotDecimator::with_max_points`]: one bucket keeps
/// up to 25 samples (its first one plus one minimum and one maximum per series).
const MIN_MAX_POINTS: usize = 64;

/// Values per sample: t, x, y, z, θ1..3, ω1..3, α1..3, jerk1..3 (0 when the samples
/// carry no jerk).
pub(super) const WIDTH: usize = 16;
/// Series whose extremes are kept: every value but t.
const SERIES: usize = WIDTH - 1;
/// Names of the values of a sample, in storage order.
const NAMES: [&str; WIDTH] = [
    "t", "x", "y", "z", "theta1", "theta2", "theta3", "omega1", "omega2", "omega3", "alpha1",
    "alpha2", "alpha3", "jerk1", "jerk2", "jerk3",
];

/// The samples of a trajectory as the plot needs them, one entry per sample in every
/// vector (all vectors have the same length).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlotData {
    /// Time, s.
    pub t: Vec<f64>,
    /// Tool position `[x, y, z]`, m.
    pub position: Vec<[f64; 3]>,
    /// Joint angles `[θ1, θ2, θ3]`, rad.
    pub theta: Vec<[f64; 3]>,
    /// Joint velocities `[ω1, ω2, ω3]`, rad/s.
    pub omega: Vec<[f64; 3]>,
    /// Joint accelerations `[α1, α2, α3]`, rad/s².
    pub alpha: Vec<[f64; 3]>,
    /// Joint jerks `[jerk1, jerk2, jerk3]`, rad/s³: empty when the samples carry none
    /// (a CSV without the `jerk1..3` columns, samples added with [`PlotData::push`]),
    /// else one entry per sample. When given, the plot has a fourth panel.
    pub jerk: Vec<[f64; 3]>,
}

impl PlotData {
    /// No samples.
    #[must_use]
    pub fn new() -> Self {
        PlotData::default()
    }

    /// Appends one sample as given (no decimation; for long streams use
    /// [`PlotDecimator`]): t in s, position in m, θ in rad, ω in rad/s, α in rad/s².
    pub fn push(
        &mut self,
        t: f64,
        position: [f64; 3],
        theta: [f64; 3],
        omega: [f64; 3],
        alpha: [f64; 3],
    ) {
        self.t.push(t);
        self.position.push(position);
        self.theta.push(theta);
        self.omega.push(omega);
        self.alpha.push(alpha);
    }

    /// [`PlotData::push`] with the joint jerks, rad/s³. Every sample of a `PlotData`
    /// has jerks or none has ([`PlotData::validate`] refuses a mix).
    pub fn push_with_jerk(
        &mut self,
        t: f64,
        position: [f64; 3],
        theta: [f64; 3],
        [omega, alpha, jerk]: [[f64; 3]; 3],
    ) {
        self.push(t, position, theta, omega, alpha);
        self.jerk.push(jerk);
    }

    /// Number of samples (the length of `t`).
    #[must_use]
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there is no sample.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Checks that every vector has the same length (`jerk` may also be empty) and
    /// every value is finite.
    pub fn validate(&self) -> Result<(), PlotError> {
        let n = self.t.len();
        for (field, len) in [
            ("position", self.position.len()),
            ("theta", self.theta.len()),
            ("omega", self.omega.len()),
            ("alpha", self.alpha.len()),
            ("jerk", self.jerk.len()),
        ] {
            if len != n && !(field == "jerk" && len == 0) {
                return Err(PlotError::Sample {
                    index: len.min(n),
                    field: format!("{field}.len()"),
                    value: len.to_string(),
                    reason: if field == "jerk" {
                        format!("jerk is empty or has as many samples as t ({n})")
                    } else {
                        format!("every series needs as many samples as t ({n})")
                    },
                });
            }
        }
        for i in 0..n {
            check_finite(i, &self.row(i))?;
            if i > 0 {
                check_order(i, self.t[i - 1], self.t[i])?;
            }
        }
        Ok(())
    }

    /// The samples reduced by a [`PlotDecimator`] bounded by `max_points` (at least
    /// 64): the first and last sample and every series' extremes are kept.
    pub fn decimated(&self, max_points: usize) -> Result<PlotData, PlotError> {
        self.validate()?;
        let mut d = PlotDecimator::with_max_points(max_points);
        d.jerk = Some(self.has_jerk());
        for i in 0..self.len() {
            d.push_row(self.row(i));
        }
        Ok(d.finish())
    }

    /// True when the samples carry joint jerks (a fourth panel).
    #[must_use]
    pub fn has_jerk(&self) -> bool {
        !self.jerk.is_empty()
    }

    /// Sample `i` as one row in storage order (see `NAMES`; the jerks 0 when there are
    /// none).
    fn row(&self, i: usize) -> [f64; WIDTH] {
        let mut v = [0.0; WIDTH];
        v[0] = self.t[i];
        v[1..4].copy_from_slice(&self.position[i]);
        v[4..7].copy_from_slice(&self.theta[i]);
        v[7..10].copy_from_slice(&self.omega[i]);
        v[10..13].copy_from_slice(&self.alpha[i]);
        if let Some(j) = self.jerk.get(i) {
            v[13..16].copy_from_slice(j);
        }
        v
    }

    /// Appends a row in storage order, with its jerks when `jerk`.
    fn push_values(&mut self, v: &[f64; WIDTH], jerk: bool) {
        let part = |k: usize| [v[k], v[k + 1], v[k + 2]];
        if jerk {
            self.push_with_jerk(v[0], part(1), part(4), [part(7), part(10), part(13)]);
        } else {
            self.push(v[0], part(1), part(4), part(7), part(10));
        }
    }
}

/// A sample as one row in storage order (see `NAMES`): `[omega, alpha, jerk]` in
/// `rates`.
fn row_of(t: f64, position: [f64; 3], theta: [f64; 3], rates: [[f64; 3]; 3]) -> [f64; WIDTH] {
    let mut v = [0.0; WIDTH];
    v[0] = t;
    v[1..4].copy_from_slice(&position);
    v[4..7].copy_from_slice(&theta);
    for (k, r) in rates.iter().enumerate() {
        v[7 + 3 * k..10 + 3 * k].copy_from_slice(r);
    }
    v
}

/// The error for sample `index` at time `t` after one at `before` (s), if t
/// decreases: the time axis spans the first to the last sample (found by review: a
/// sample outside that span overflowed the plot's pixel coordinates).
pub(super) fn check_order(index: usize, before: f64, t: f64) -> Result<(), PlotError> {
    if t >= before {
        return Ok(());
    }
    Err(PlotError::Sample {
        index,
        field: "t".to_string(),
        value: t.to_string(),
        reason: format!(
            "the samples must be in time order: t must not decrease, and the sample before has t = {before}"
        ),
    })
}

/// The largest magnitude of a value that can be plotted: an axis spans up to twice
/// it, and a span beyond the largest float (about 1.8e308) is infinite (found by
/// review: a column from −1.7e308 to 1.7e308 made the plot hang).
pub(super) const MAX_MAGNITUDE: f64 = 1e300;

fn check_finite(index: usize, v: &[f64; WIDTH]) -> Result<(), PlotError> {
    match v
        .iter()
        .position(|x| !x.is_finite() || x.abs() > MAX_MAGNITUDE)
    {
        None => Ok(()),
        Some(k) => Err(PlotError::Sample {
            index,
            field: NAMES[k].to_string(),
            value: crate::math::Num(v[k]).to_string(),
            reason: if v[k].is_finite() {
                format!("too large to plot: give a magnitude of at most {MAX_MAGNITUDE:e}")
            } else {
                "must be a finite number".to_string()
            },
        }),
    }
}

/// A sample with its position in the input stream.
#[derive(Clone, Copy, Debug)]
struct Row {
    index: u64,
    v: [f64; WIDTH],
}

/// The bucket being filled: its first sample and, per series, the sample holding the
/// minimum and the one holding the maximum (the earliest on ties).
#[derive(Clone, Debug)]
struct OpenBucket {
    n: u64,
    first: Row,
    min: [Row; SERIES],
    max: [Row; SERIES],
}

/// Streaming min/max decimation of trajectory samples, with bounded memory.
///
/// The stream is cut into buckets of consecutive samples. Of each bucket it keeps, as
/// real samples in their original order, the first one and for every series (x, y,
/// z, θ, ω, α and jerk of each joint) the one holding its minimum and the one
/// holding its maximum. When more than `max_points` samples are kept, neighbouring buckets are
/// merged pairwise (exact: the extremes of a union are among the extremes of its
/// parts) and the bucket length doubles. So every series' global minimum and maximum,
/// and the first and last sample, always survive, and at most `max_points` + 32
/// samples are held, however long the stream.
///
/// Jerks are given for every sample ([`PlotDecimator::push_with_jerk`]) or for none
/// ([`PlotDecimator::push`]); the first push decides. Streams shorter than `max_points` are
/// kept whole.
#[derive(Clone, Debug)]
pub struct PlotDecimator {
    max_points: usize,
    bucket_len: u64,
    rows: Vec<Row>,
    starts: Vec<usize>,
    open: Option<OpenBucket>,
    last: Option<Row>,
    seen: u64,
    /// Whether the samples carry jerks: decided by the first push (None before).
    pub(super) jerk: Option<bool>,
}

impl Default for PlotDecimator {
    /// Bounded by [`DEFAULT_MAX_POINTS`].
    fn default() -> Self {
        PlotDecimator::with_max_points(DEFAULT_MAX_POINTS)
    }
}

impl PlotDecimator {
    /// A decimator bounded by [`DEFAULT_MAX_POINTS`].
    #[must_use]
    pub fn new() -> Self {
        PlotDecimator::default()
    }

    /// A decimator keeping at most about `max_points` samples (raised to 64 if
    /// smaller).
    #[must_use]
    pub fn with_max_points(max_points: usize) -> Self {
        PlotDecimator {
            max_points: max_points.max(MIN_MAX_POINTS),
            bucket_len: 1,
            rows: Vec::new(),
            starts: Vec::new(),
            open: None,
            last: None,
            seen: 0,
            jerk: None,
        }
    }

    /// Number of samples pushed so far.
    #[must_use]
    pub fn seen(&self) -> u64 {
        self.seen
    }

    /// Adds one sample: t in s, position in m, θ in rad, ω in rad/s, α in rad/s².
    /// A value that is NaN, infinite or larger in magnitude than 1e300, or a t before
    /// the last sample's, is an error naming the sample and the field (the sample is
    /// then not added).
    pub fn push(
        &mut self,
        t: f64,
        position: [f64; 3],
        theta: [f64; 3],
        omega: [f64; 3],
        alpha: [f64; 3],
    ) -> Result<(), PlotError> {
        self.push_checked(row_of(t, position, theta, [omega, alpha, [0.0; 3]]), false)
    }

    /// [`PlotDecimator::push`] with the joint jerks, rad/s³. Errors as `push`, and
    /// when earlier samples were pushed without jerks.
    pub fn push_with_jerk(
        &mut self,
        t: f64,
        position: [f64; 3],
        theta: [f64; 3],
        rates: [[f64; 3]; 3],
    ) -> Result<(), PlotError> {
        self.push_checked(row_of(t, position, theta, rates), true)
    }

    /// Adds a row after checking it is finite and that it carries jerks as the
    /// earlier ones do.
    fn push_checked(&mut self, v: [f64; WIDTH], jerk: bool) -> Result<(), PlotError> {
        let index = usize::try_from(self.seen).unwrap_or(usize::MAX);
        if *self.jerk.get_or_insert(jerk) != jerk {
            return Err(PlotError::Sample {
                index,
                field: "jerk".to_string(),
                value: if jerk { "given" } else { "missing" }.to_string(),
                reason: format!(
                    "the samples before it were pushed {} jerks; give jerks for every sample or for none",
                    if jerk { "without" } else { "with" }
                ),
            });
        }
        check_finite(index, &v)?;
        if let Some(last) = &self.last {
            check_order(index, last.v[0], v[0])?;
        }
        self.push_row(v);
        Ok(())
    }

    /// Adds one sample already checked to be finite.
    pub(super) fn push_row(&mut self, v: [f64; WIDTH]) {
        let row = Row {
            index: self.seen,
            v,
        };
        self.seen += 1;
        self.last = Some(row);
        let full = match &mut self.open {
            None => {
                self.open = Some(OpenBucket {
                    n: 1,
                    first: row,
                    min: [row; SERIES],
                    max: [row; SERIES],
                });
                self.bucket_len <= 1
            }
            Some(b) => {
                b.n += 1;
                for k in 0..SERIES {
                    if row.v[k + 1] < b.min[k].v[k + 1] {
                        b.min[k] = row;
                    }
                    if row.v[k + 1] > b.max[k].v[k + 1] {
                        b.max[k] = row;
                    }
                }
                b.n >= self.bucket_len
            }
        };
        if full {
            self.close_open();
        }
    }

    /// The kept samples, in their original order.
    #[must_use]
    pub fn finish(mut self) -> PlotData {
        self.close_open();
        let mut out = PlotData::new();
        let jerk = self.jerk == Some(true);
        for r in &self.rows {
            out.push_values(&r.v, jerk);
        }
        if let Some(last) = self.last
            && self.rows.last().is_none_or(|r| r.index != last.index)
        {
            out.push_values(&last.v, jerk);
        }
        out
    }

    fn close_open(&mut self) {
        let Some(b) = self.open.take() else {
            return;
        };
        let mut picked = [b.first; 1 + 2 * SERIES];
        picked[1..=SERIES].copy_from_slice(&b.min);
        picked[SERIES + 1..].copy_from_slice(&b.max);
        picked.sort_unstable_by_key(|r| r.index);
        self.starts.push(self.rows.len());
        let mut prev = None;
        for r in picked {
            if prev != Some(r.index) {
                self.rows.push(r);
                prev = Some(r.index);
            }
        }
        while self.rows.len() > self.max_points && self.starts.len() > 1 {
            self.merge_pairs();
            self.bucket_len = self.bucket_len.saturating_mul(2);
        }
    }

    /// Merges buckets 0+1, 2+3, … keeping of each union its first sample and its
    /// per-series extremes.
    fn merge_pairs(&mut self) {
        let nb = self.starts.len();
        let end =
            |i: usize, starts: &[usize], len: usize| starts.get(i + 1).copied().unwrap_or(len);
        let mut rows = Vec::with_capacity(self.rows.len() / 2 + 2 * SERIES + 1);
        let mut starts = Vec::with_capacity(nb / 2 + 1);
        let mut i = 0;
        while i < nb {
            let lo = self.starts[i];
            let hi = if i + 1 < nb {
                end(i + 1, &self.starts, self.rows.len())
            } else {
                end(i, &self.starts, self.rows.len())
            };
            let slice = &self.rows[lo..hi];
            starts.push(rows.len());
            let mut pick = [0usize; 1 + 2 * SERIES];
            for k in 0..SERIES {
                let (mut imin, mut imax) = (0, 0);
                for (j, r) in slice.iter().enumerate() {
                    if r.v[k + 1] < slice[imin].v[k + 1] {
                        imin = j;
                    }
                    if r.v[k + 1] > slice[imax].v[k + 1] {
                        imax = j;
                    }
                }
                pick[1 + k] = imin;
                pick[1 + SERIES + k] = imax;
            }
            pick.sort_unstable();
            let mut prev = None;
            for j in pick {
                if prev != Some(j) {
                    rows.push(slice[j]);
                    prev = Some(j);
                }
            }
            i += 2;
        }
        self.rows = rows;
        self.starts = starts;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(i: usize) -> [f64; WIDTH] {
        let x = i as f64;
        let mut v = [0.0; WIDTH];
        v[0] = x * 1e-3;
        for (k, slot) in v.iter_mut().enumerate().skip(1) {
            *slot = (x * 0.013 * k as f64).sin() * k as f64 + (x * 0.0007).cos();
        }
        v
    }

    #[test]
    fn short_streams_are_kept_whole() {
        let mut d = PlotDecimator::with_max_points(100);
        d.jerk = Some(true);
        let mut full = PlotData::new();
        for i in 0..90 {
            d.push_row(sample(i));
            full.push_values(&sample(i), true);
        }
        assert_eq!(d.finish(), full);
    }

    #[test]
    fn long_streams_are_bounded_and_keep_extremes() {
        let n = 200_000;
        let mut d = PlotDecimator::with_max_points(500);
        d.jerk = Some(true);
        let mut lo = [f64::INFINITY; WIDTH];
        let mut hi = [f64::NEG_INFINITY; WIDTH];
        for i in 0..n {
            let v = sample(i);
            for k in 0..WIDTH {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
            d.push_row(v);
        }
        let out = d.finish();
        assert!(out.len() <= 500 + 32, "{}", out.len());
        assert!(out.len() >= 100, "{}", out.len());
        assert_eq!(out.row(0), sample(0));
        assert_eq!(out.row(out.len() - 1), sample(n - 1));
        for k in 0..WIDTH {
            let got_lo = (0..out.len())
                .map(|i| out.row(i)[k])
                .fold(f64::INFINITY, f64::min);
            let got_hi = (0..out.len())
                .map(|i| out.row(i)[k])
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(got_lo, lo[k], "min of {}", NAMES[k]);
            assert_eq!(got_hi, hi[k], "max of {}", NAMES[k]);
        }
        // Time order is preserved.
        assert!(out.t.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn push_rejects_non_finite_values() {
        let mut d = PlotDecimator::new();
        d.push(0.0, [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]).unwrap();
        let e = d
            .push(0.1, [0.0; 3], [0.0, f64::NAN, 0.0], [0.0; 3], [0.0; 3])
            .unwrap_err()
            .to_string();
        assert!(e.contains("sample 1") && e.contains("theta2"), "{e}");
        assert_eq!(d.seen(), 1);
        let mut p = PlotData::new();
        p.push(0.0, [0.0; 3], [0.0; 3], [f64::INFINITY, 0.0, 0.0], [0.0; 3]);
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("omega1"), "{e}");
    }

    #[test]
    fn validate_rejects_ragged_series() {
        let mut p = PlotData::new();
        p.push(0.0, [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
        p.alpha.clear();
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("alpha"), "{e}");
        // Jerks: none, or one per sample.
        let mut p = PlotData::new();
        p.push(0.0, [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
        p.validate().unwrap();
        p.push_with_jerk(0.1, [0.0; 3], [0.0; 3], [[0.0; 3]; 3]);
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("jerk.len()") && e.contains("empty or has as many"),
            "{e}"
        );
    }

    #[test]
    fn jerks_are_given_for_every_sample_or_none() {
        let mut d = PlotDecimator::new();
        d.push_with_jerk(
            0.0,
            [0.0; 3],
            [0.0; 3],
            [[0.0; 3], [0.0; 3], [1.0, 2.0, 3.0]],
        )
        .unwrap();
        let e = d
            .push(0.1, [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3])
            .unwrap_err()
            .to_string();
        assert!(e.contains("sample 1") && e.contains("with jerks"), "{e}");
        let e = d
            .push_with_jerk(0.1, [0.0; 3], [0.0; 3], [[0.0; 3], [0.0; 3], [f64::NAN; 3]])
            .unwrap_err()
            .to_string();
        assert!(e.contains("jerk1"), "{e}");
        let out = d.finish();
        assert_eq!(out.jerk, vec![[1.0, 2.0, 3.0]]);
        let mut d = PlotDecimator::new();
        d.push(0.0, [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]).unwrap();
        assert!(
            d.push_with_jerk(0.1, [0.0; 3], [0.0; 3], [[0.0; 3]; 3])
                .is_err()
        );
        assert!(!d.finish().has_jerk());
    }
}
