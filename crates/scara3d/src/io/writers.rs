//! Streaming trajectory writers. Memory stays constant however many samples pass.

use std::io::Write;
use std::path::Path;

use super::{AtomicFile, IoError};
use crate::plan::{COLUMNS, Sample};

/// Output file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values with the header of [`COLUMNS`]; floats printed in the
    /// shortest form that reads back to the same `f64` (round-trip exact).
    Csv,
    /// One JSON object: `{"columns": [...], "samples": [[...], ...]}`, floats
    /// round-trip exact.
    Json,
    /// NumPy `.npy` version 1.0: a little-endian float64 array of shape
    /// (samples, 27) in C order, columns as [`COLUMNS`].
    Npy,
}

impl Format {
    /// The format named by a file's extension (`.csv`, `.json`, `.npy`, any case).
    pub fn from_path(path: &Path) -> Result<Format, IoError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("csv") => Ok(Format::Csv),
            Some("json") => Ok(Format::Json),
            Some("npy") => Ok(Format::Npy),
            // `.csv` alone is a hidden file's name with no extension (found by
            // review: it was told to end in .csv).
            None if path.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                [".csv", ".json", ".npy"].contains(&n.to_ascii_lowercase().as_str())
            }) =>
            {
                Err(IoError::Invalid {
                    path: path.to_path_buf(),
                    reason:
                        "the file name is only an extension: give a name before it, such as out.csv"
                            .into(),
                })
            }
            _ => Err(IoError::Invalid {
                path: path.to_path_buf(),
                reason: "unknown output format: the file name must end in .csv, .json or .npy"
                    .into(),
            }),
        }
    }
}

/// Longest CSV or JSON field a finite `f64` can take, plus its separator: 24
/// characters (`-2.2250738585072014e-308`) and a comma, bytes.
const FIELD_MAX: usize = 25;

/// Bytes of the window each field is written into ([`put_field`]; it writes at
/// most [`FIELD_MAX`] of them): a fixed size, so that the window is an array.
const SLOT: usize = 32;

/// Longest CSV or JSON row, bytes: for JSON the `,[` before it, then 27 fields of
/// at most [`FIELD_MAX`] bytes each (the last one's comma becomes the `]` or the
/// newline).
const LINE_MAX: usize = 2 + COLUMNS.len() * FIELD_MAX;

/// Bytes of one NPY row: 27 little-endian `f64`.
const NPY_ROW: usize = COLUMNS.len() * 8;

impl Format {
    /// Appends the encoding of `samples` to `out`; `first` is the index of the first
    /// of them in the whole trajectory (JSON separates rows with commas). Pure, so
    /// chunks can be encoded on several threads and written in order. Refuses
    /// non-finite values, naming the column and the time.
    pub fn encode(self, first: u64, samples: &[Sample], out: &mut Vec<u8>) -> Result<(), IoError> {
        match self {
            Format::Csv => encode_text::<false>(first, samples, out),
            Format::Json => encode_text::<true>(first, samples, out),
            Format::Npy => encode_npy(samples, out),
        }
    }
}

/// A value on a 64-byte boundary (a cache line).
#[repr(align(64))]
struct Aligned<T>(T);

/// CSV (`JSON = false`) or JSON (`JSON = true`) rows of `samples`, appended to
/// `out`. Each row is formatted into one stack buffer (fixed-size copies, no
/// capacity check per field) and appended with a single copy.
fn encode_text<const JSON: bool>(
    first: u64,
    samples: &[Sample],
    out: &mut Vec<u8>,
) -> Result<(), IoError> {
    // One reservation for the whole chunk: no regrowth per row.
    out.reserve(samples.len() * LINE_MAX);
    // On cache lines of their own: where the frame put them used to decide whether
    // zmij's stores and the copies of its texts split across two lines (one layout
    // of this function's callers made every CSV row 10–20% slower, the same
    // instructions).
    let mut bufs = Aligned([zmij::Buffer::new(), zmij::Buffer::new()]);
    let bufs = &mut bufs.0;
    // The last field's slot may reach SLOT - FIELD_MAX bytes past the row.
    let mut line = Aligned([0u8; LINE_MAX + SLOT - FIELD_MAX]);
    let line = &mut line.0;
    let grid = TimeGrid::detect(first, samples);
    for (k, sample) in samples.iter().enumerate() {
        let row = sample.row();
        // The grid needs the sample's index; past u64::MAX there is none.
        let at = match first.checked_add(k as u64) {
            Some(index) => (grid, index),
            None => (None, 0),
        };
        let mut pos = 0;
        if JSON {
            if first > 0 || k > 0 {
                line[0] = b',';
                pos = 1;
            }
            line[pos] = b'[';
            pos += 1;
        }
        // One test for the whole row: if it passes, every value is below 1e16 in
        // magnitude (hence finite, and printed without an exponent sign).
        pos = if all_small(&row) {
            put_row::<false>(&row, at, bufs, line, pos)
        } else if all_finite(&row) {
            put_row::<true>(&row, at, bufs, line, pos)
        } else {
            return Err(non_finite(sample, &row));
        };
        // The last field's comma becomes the row's end.
        line[pos - 1] = if JSON { b']' } else { b'\n' };
        out.extend_from_slice(&line[..pos]);
    }
    Ok(())
}

/// Writes the 27 fields of finite `row`, each followed by a comma, into `line`
/// from `pos` on, and returns the position after the last comma. `BIG`: some
/// values may be 1e16 or more in magnitude. The time (the first field) of sample
/// `k` is written from the chunk's time `grid` when it lies on it.
///
/// Each text is copied after the next one is formatted (two zmij buffers in
/// turn): a copy that loaded a text right after zmij stored it would wait for those
/// stores to reach the cache (its loads span several of zmij's smaller stores,
/// which the CPU cannot forward), once per field.
#[inline(always)]
fn put_row<const BIG: bool>(
    row: &[f64; 27],
    (grid, k): (Option<TimeGrid>, u64),
    bufs: &mut [zmij::Buffer; 2],
    line: &mut [u8; LINE_MAX + SLOT - FIELD_MAX],
    mut pos: usize,
) -> usize {
    // pos <= 2 + 26 * FIELD_MAX below, so every slot fits.
    let time: &mut [u8; SLOT] = (&mut line[pos..pos + SLOT])
        .try_into()
        .expect("a slice of SLOT bytes");
    let timed = grid.and_then(|g| g.put(time, k, row[0]));
    let from = usize::from(timed.is_some());
    pos += timed.unwrap_or(0);
    // Two buffers in turn: a field's text is copied after the next one is
    // formatted.
    let [a, b] = bufs;
    let mut put = |pos: &mut usize, text: &[u8], v: f64| {
        let slot: &mut [u8; SLOT] = (&mut line[*pos..*pos + SLOT])
            .try_into()
            .expect("a slice of SLOT bytes");
        *pos += put_text::<BIG>(slot, text, v);
    };
    let values = &row[from..];
    let mut pending = (a.format_finite(values[0]).as_bytes(), values[0]);
    let mut pairs = values[1..].chunks_exact(2);
    for pair in &mut pairs {
        let next = b.format_finite(pair[0]).as_bytes();
        put(&mut pos, pending.0, pending.1);
        let after = a.format_finite(pair[1]).as_bytes();
        put(&mut pos, next, pair[0]);
        pending = (after, pair[1]);
    }
    if let [v] = *pairs.remainder() {
        let next = b.format_finite(v).as_bytes();
        put(&mut pos, pending.0, pending.1);
        pending = (next, v);
    }
    put(&mut pos, pending.0, pending.1);
    pos
}

/// The planner's time grid t = k / R (s) for sample k, with a rate R (Hz) that
/// divides 10⁶: then t·10⁶ = k·(10⁶/R) is a whole number, and t's shortest
/// round-trip text is that decimal (it has at most 15 significant digits for k ≤
/// 10⁹, and no other decimal of 15 digits or fewer rounds to the same `f64`: two
/// such decimals are further apart than the `f64` spacing), so it is written with
/// integer arithmetic instead of a float formatter: the same text.
#[derive(Clone, Copy, Debug, PartialEq)]
struct TimeGrid {
    /// R, Hz.
    rate: f64,
    /// 10⁶ / R.
    scale: u64,
}

impl TimeGrid {
    /// The grid of a chunk whose first sample has index `first`: R = k/t of its
    /// first sample with t > 0, rounded, if that is a whole divisor of 10⁶; every
    /// sample is still checked against it ([`TimeGrid::put`]).
    fn detect(first: u64, samples: &[Sample]) -> Option<TimeGrid> {
        let (i, sample) = samples.iter().enumerate().find(|(_, s)| s.t > 0.0)?;
        let rate = (first.checked_add(i as u64)? as f64 / sample.t).round();
        if !(1.0..=1e6).contains(&rate) || 1_000_000 % (rate as u64) != 0 {
            return None;
        }
        Some(TimeGrid {
            rate,
            scale: 1_000_000 / rate as u64,
        })
    }

    /// Writes the text of `t` followed by a comma at the start of `slot` and
    /// returns its length, if `t` is sample `k`'s time on the grid (bit for bit the
    /// planner's `k as f64 / R`), 0 or at least 1e-5 s (zmij's fixed notation) and
    /// below 10⁸ s; `None` otherwise.
    #[inline(always)]
    fn put(self, slot: &mut [u8; SLOT], k: u64, t: f64) -> Option<usize> {
        if k > 1_000_000_000 || (k as f64 / self.rate).to_bits() != t.to_bits() {
            return None;
        }
        // t·10⁶ ≤ 10¹⁵ (k ≤ 10⁹, 10⁶/R ≤ 10⁶).
        let micros = k * self.scale;
        if (micros > 0 && micros < 10) || micros >= 100_000_000_000_000 {
            return None;
        }
        let (whole, frac) = (micros / 1_000_000, micros % 1_000_000);
        // The whole seconds without leading zeros ("0" for none): the leading
        // zero digits are the low zero bytes of the digit word.
        let digits = digits8(whole as u32);
        let skip = if whole == 0 {
            7
        } else {
            digits.trailing_zeros() / 8
        };
        let mut n = (8 - skip) as usize;
        slot[..8].copy_from_slice(&((digits >> (8 * skip)) | ASCII_ZEROS).to_le_bytes());
        if frac != 0 {
            // Six decimals (as eight, the last two 0) less their trailing zeros:
            // the high zero bytes of the digit word.
            let digits = digits8(frac as u32 * 100);
            let places = (8 - digits.leading_zeros() / 8) as usize;
            slot[n] = b'.';
            slot[n + 1..n + 9].copy_from_slice(&(digits | ASCII_ZEROS).to_le_bytes());
            n += 1 + places;
        }
        slot[n] = b',';
        Some(n + 1)
    }
}

/// `b'0'` in each byte of a u64.
const ASCII_ZEROS: u64 = 0x3030_3030_3030_3030;

/// The eight decimal digits of `n` < 10⁸ (leading zeros included) as the bytes of
/// a u64, the most significant digit in the lowest byte (first in memory when
/// stored little-endian), each byte 0..=9. Lane arithmetic: n = 10⁴·a + b into two
/// 32-bit lanes, each of those 100·c + d into 16-bit lanes, each of those 10·e + f
/// into bytes; x/100 and x/10 as multiply-and-shift (exact for x < 10⁴ and
/// x < 100), with no carry from one lane into the bits the next keeps.
#[inline(always)]
fn digits8(n: u32) -> u64 {
    let x = u64::from(n / 10_000) | (u64::from(n % 10_000) << 32);
    let hundreds = ((x * 10_486) >> 20) & 0x0000_007f_0000_007f;
    let y = hundreds | ((x - hundreds * 100) << 16);
    let tens = ((y * 103) >> 10) & 0x000f_000f_000f_000f;
    tens | ((y - tens * 10) << 8)
}

/// NPY rows of `samples` (little-endian `f64`, [`COLUMNS`] order), appended to
/// `out` (each row's 216 bytes are stored with plain moves).
fn encode_npy(samples: &[Sample], out: &mut Vec<u8>) -> Result<(), IoError> {
    out.reserve(samples.len() * NPY_ROW);
    for sample in samples {
        let row = sample.row();
        if !all_finite(&row) {
            return Err(non_finite(sample, &row));
        }
        let mut bytes = [0u8; NPY_ROW];
        for (b, v) in bytes.chunks_exact_mut(8).zip(row) {
            b.copy_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&bytes);
    }
    Ok(())
}

/// True when the magnitudes of `row` add up to less than 1e16: then every value
/// is below 1e16 in magnitude, hence finite (a rounded sum of non-negative terms
/// is at least each term, and NaN or an infinity makes the sum NaN or infinite).
/// False may also mean a row of large but smaller values, for which the caller
/// takes the exact, slower path. Four independent lanes, no early exit: a few
/// vector adds.
#[inline]
fn all_small(row: &[f64; 27]) -> bool {
    lane_sum(row, f64::abs) < 1e16
}

/// True when every value of `row` is finite: x·0 is ±0 for finite x and NaN
/// otherwise, summed in four independent lanes (no chain of 27 dependent adds;
/// two vector registers).
#[inline]
fn all_finite(row: &[f64; 27]) -> bool {
    lane_sum(row, |v| v * 0.0) == 0.0
}

/// Σ f(v) over `row`, in four independent lanes (v₀, v₄, … in the first) added
/// pairwise at the end.
#[inline(always)]
fn lane_sum(row: &[f64; 27], f: impl Fn(f64) -> f64) -> f64 {
    let mut acc = [0.0f64; 4];
    let (quads, rest) = row.as_chunks::<4>();
    for q in quads {
        for (a, &v) in acc.iter_mut().zip(q) {
            *a += f(v);
        }
    }
    for (a, &v) in acc.iter_mut().zip(rest) {
        *a += f(v);
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// The error naming the first non-finite column of `row`, the row of `sample`.
#[cold]
#[inline(never)]
fn non_finite(sample: &Sample, row: &[f64; 27]) -> IoError {
    let i = row.iter().position(|v| !v.is_finite()).unwrap_or(0);
    IoError::NonFinite {
        column: COLUMNS[i],
        value: row[i],
        t: sample.t,
    }
}

/// Writes samples to a file atomically: nothing appears at the target until
/// [`TrajectoryWriter::finish`] succeeds.
#[derive(Debug)]
pub struct TrajectoryWriter {
    file: AtomicFile,
    format: Format,
    announced: u64,
    written: u64,
    line: Vec<u8>,
}

impl TrajectoryWriter {
    /// Opens `path` for `samples` rows in `format`. (NPY needs the count in its
    /// header; the other formats check it at the end too.)
    pub fn create(path: &Path, format: Format, samples: u64) -> Result<Self, IoError> {
        let mut file = AtomicFile::create(path)?;
        let io = |e| IoError::Io {
            path: path.to_path_buf(),
            source: e,
        };
        match format {
            Format::Csv => {
                let header = COLUMNS.join(",");
                writeln!(file, "{header}").map_err(io)?;
            }
            Format::Json => {
                let cols: Vec<String> = COLUMNS.iter().map(|c| format!("\"{c}\"")).collect();
                write!(file, "{{\"columns\":[{}],\"samples\":[", cols.join(",")).map_err(io)?;
            }
            Format::Npy => file.write_all(&npy_header(samples)).map_err(io)?,
        }
        Ok(TrajectoryWriter {
            file,
            format,
            announced: samples,
            written: 0,
            line: Vec::with_capacity(LINE_MAX),
        })
    }

    /// Appends one sample. Refuses non-finite values (the output is then dropped by
    /// the caller's error path, never half-written).
    pub fn write(&mut self, sample: &Sample) -> Result<(), IoError> {
        let mut line = std::mem::take(&mut self.line);
        line.clear();
        let r = self
            .format
            .encode(self.written, std::slice::from_ref(sample), &mut line)
            .and_then(|()| self.write_encoded(&line, 1));
        self.line = line;
        r
    }

    /// Appends bytes made by [`Format::encode`] for the next `samples` samples (the
    /// first of them must have been encoded with index [`TrajectoryWriter::written`]).
    /// [`IoError::CountMismatch`] when they would make more samples than announced
    /// (found by review: the count wrapped past u64::MAX, and `finish` then took a
    /// file of the header alone for one of 5 samples).
    pub fn write_encoded(&mut self, bytes: &[u8], samples: u64) -> Result<(), IoError> {
        let written = match self.written.checked_add(samples) {
            Some(w) if w <= self.announced => w,
            other => {
                return Err(IoError::CountMismatch {
                    announced: self.announced,
                    written: other.unwrap_or(u64::MAX),
                });
            }
        };
        // The path is copied for an error only (not once per chunk or sample).
        self.file.write_all(bytes).map_err(|e| IoError::Io {
            path: self.file.target().to_path_buf(),
            source: e,
        })?;
        self.written = written;
        Ok(())
    }

    /// The format being written.
    #[must_use]
    pub fn format(&self) -> Format {
        self.format
    }

    /// Samples written so far.
    #[must_use]
    pub fn written(&self) -> u64 {
        self.written
    }

    /// Closes the document, checks the count, and renames the file into place.
    /// `summary`, for JSON only, is added as a `"summary"` member (a JSON value).
    pub fn finish(mut self, summary: Option<&str>) -> Result<(), IoError> {
        if self.written != self.announced {
            return Err(IoError::CountMismatch {
                announced: self.announced,
                written: self.written,
            });
        }
        if self.format == Format::Json {
            let tail = match summary {
                Some(s) => format!("],\"summary\":{s}}}\n"),
                None => "]}\n".to_string(),
            };
            let target = self.file.target().to_path_buf();
            self.file
                .write_all(tail.as_bytes())
                .map_err(|e| IoError::Io {
                    path: target,
                    source: e,
                })?;
        }
        self.file.commit()
    }
}

/// Writes at the start of `slot` the shortest decimal form of a finite `v` that
/// reads back to the same `f64` (zmij), followed by a comma, and returns the bytes
/// written (comma included, at most [`FIELD_MAX`]). Integers lose their trailing
/// ".0", so that files stay compact, and exponents are written as `1e16`, `5e-9`
/// (no `+`; zmij writes `e+16`, and only from 1e16 up, so only `BIG` rows need the
/// test). The rest of the slot is overwritten with unspecified bytes.
#[cfg(test)]
fn put_field<const BIG: bool>(slot: &mut [u8; SLOT], buf: &mut zmij::Buffer, v: f64) -> usize {
    put_text::<BIG>(slot, buf.format_finite(v).as_bytes(), v)
}

/// [`put_field`] of `v` whose zmij text is `s`.
#[inline(always)]
fn put_text<const BIG: bool>(slot: &mut [u8; SLOT], s: &[u8], v: f64) -> usize {
    let n = s.len();
    let big = BIG && v.abs() >= 1e16;
    if n > 24 || big {
        return put_slow(slot, s, big);
    }
    // 17..=24 bytes (most values) first; copies that overlap, of fixed sizes.
    if n > 16 {
        slot[..16].copy_from_slice(&s[..16]);
        slot[n - 8..n].copy_from_slice(&s[n - 8..]);
    } else if n >= 8 {
        slot[..8].copy_from_slice(&s[..8]);
        slot[n - 8..n].copy_from_slice(&s[n - 8..]);
    } else if n >= 4 {
        slot[..4].copy_from_slice(&s[..4]);
        slot[n - 4..n].copy_from_slice(&s[n - 4..]);
    } else if n > 0 {
        slot[0] = s[0];
        slot[n / 2] = s[n / 2];
        slot[n - 1] = s[n - 1];
    }
    // "3.0" -> "3": the comma goes over the '.'.
    let n = if s.ends_with(b".0") { n - 2 } else { n };
    slot[n] = b',';
    n + 1
}

/// [`put_field`] the plain way, for `big` (`|v| >= 1e16`), and for a text longer
/// than zmij writes, were it ever so: `s` without a trailing ".0" and, if `big`,
/// without the exponent's `+`. zmij's texts are at most 24 bytes (17 digits, a
/// sign, a point and `e-308`), so the slot always holds them and the comma.
#[cold]
#[inline(never)]
fn put_slow(slot: &mut [u8; SLOT], s: &[u8], big: bool) -> usize {
    let s = s.strip_suffix(b".0").unwrap_or(s);
    let plus = if big {
        s.iter().position(|&c| c == b'+')
    } else {
        None
    };
    let mut n = 0;
    for (i, &c) in s.iter().enumerate() {
        if Some(i) != plus {
            slot[n] = c;
            n += 1;
        }
    }
    slot[n] = b',';
    n + 1
}

/// The text of a finite `v` as a CSV or JSON field ([`put_field`] without the
/// comma), appended to `out`. Checks on the way that both variants of
/// [`put_field`] agree where both apply (`|v| < 1e16`).
#[cfg(test)]
fn push_float(out: &mut Vec<u8>, buf: &mut zmij::Buffer, v: f64) {
    let mut slot = [0u8; SLOT];
    let n = put_field::<true>(&mut slot, buf, v);
    if v.abs() < 1e16 {
        let mut fast = [0u8; SLOT];
        let m = put_field::<false>(&mut fast, buf, v);
        assert_eq!(slot[..n], fast[..m], "{v:e}");
    }
    out.extend_from_slice(&slot[..n - 1]);
}

/// The NPY 1.0 header for a (samples, 27) little-endian float64 C-order array,
/// padded with spaces so that the data starts at a multiple of 64 bytes.
fn npy_header(samples: u64) -> Vec<u8> {
    let dict = format!(
        "{{'descr': '<f8', 'fortran_order': False, 'shape': ({samples}, {}), }}",
        COLUMNS.len()
    );
    // magic (6) + version (2) + header length (2) + dict + padding + '\n'
    let unpadded = 10 + dict.len() + 1;
    let total = unpadded.div_ceil(64) * 64;
    let header_len = total - 10;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header_len as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.resize(total - 1, b' ');
    out.push(b'\n');
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    fn sample(i: u64) -> Sample {
        let x = i as f64;
        let mut s = Sample {
            t: x * 1e-3,
            s: 0.1 * x,
            u: 1.0 / 3.0 + x,
            ..Sample::default()
        };
        s.cart.p = Vec3::new(x, -x, 1e-300 * x);
        s.joints.q = Vec3::new(std::f64::consts::PI, -0.0, 123456.789e10);
        s.joints.qddd = Vec3::new(5e-324, f64::MAX, f64::MIN_POSITIVE);
        s
    }

    fn dir() -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("scara3d-writers-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn csv_header_is_the_contract_and_floats_round_trip() {
        let path = dir().join("a.csv");
        let mut w = TrajectoryWriter::create(&path, Format::Csv, 3).unwrap();
        for i in 0..3 {
            w.write(&sample(i)).unwrap();
        }
        w.finish(None).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap();
        // DESIGN.md's contract, spelled out independently of COLUMNS.
        assert!(header.starts_with(
            "t,s,x,y,z,vx,vy,vz,ax,ay,az,theta1,theta2,theta3,omega1,omega2,omega3,alpha1,alpha2,alpha3"
        ));
        for (i, line) in lines.enumerate() {
            let parsed: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
            let want = sample(i as u64).row();
            assert_eq!(parsed.len(), want.len());
            for (a, b) in parsed.iter().zip(want.iter()) {
                assert_eq!(a.to_bits(), b.to_bits(), "{line}");
            }
        }
    }

    #[test]
    fn json_is_valid_and_round_trips() {
        let path = dir().join("a.json");
        let mut w = TrajectoryWriter::create(&path, Format::Json, 2).unwrap();
        w.write(&sample(0)).unwrap();
        w.write(&sample(7)).unwrap();
        w.finish(Some("{\"length\":1.5}")).unwrap();
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_eq!(v["columns"][13], "theta3");
        assert_eq!(v["summary"]["length"], 1.5);
        let row = v["samples"][1].as_array().unwrap();
        let want = sample(7).row();
        for (a, b) in row.iter().zip(want.iter()) {
            assert_eq!(a.as_f64().unwrap().to_bits(), b.to_bits());
        }
    }

    /// Reads the file by the NPY 1.0 specification, independently of `npy_header`.
    #[test]
    fn npy_follows_the_format_spec() {
        let path = dir().join("a.npy");
        let n = 5u64;
        let mut w = TrajectoryWriter::create(&path, Format::Npy, n).unwrap();
        for i in 0..n {
            w.write(&sample(i)).unwrap();
        }
        w.finish(None).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..6], b"\x93NUMPY");
        assert_eq!((bytes[6], bytes[7]), (1, 0));
        let hlen = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        let data_start = 10 + hlen;
        assert_eq!(data_start % 64, 0, "data must be 64-byte aligned");
        let header = std::str::from_utf8(&bytes[10..data_start]).unwrap();
        assert!(header.ends_with('\n'));
        assert!(header.contains("'descr': '<f8'"));
        assert!(header.contains("'fortran_order': False"));
        assert!(header.contains("'shape': (5, 27)"));
        let data = &bytes[data_start..];
        assert_eq!(data.len(), 5 * 27 * 8);
        for i in 0..5 {
            let want = sample(i as u64).row();
            for (j, w) in want.iter().enumerate() {
                let k = (i * 27 + j) * 8;
                let got = f64::from_le_bytes(data[k..k + 8].try_into().unwrap());
                assert_eq!(got.to_bits(), w.to_bits());
            }
        }
    }

    #[test]
    fn non_finite_and_count_mismatch_are_refused_and_leave_no_file() {
        let d = dir();
        let path = d.join("bad.csv");
        let mut w = TrajectoryWriter::create(&path, Format::Csv, 2).unwrap();
        let mut s = sample(1);
        s.joints.qd.y = f64::NAN;
        let e = w.write(&s).unwrap_err();
        assert!(e.to_string().contains("omega2"), "{e}");
        drop(w);
        assert!(!path.exists());
        let mut w = TrajectoryWriter::create(&path, Format::Csv, 2).unwrap();
        w.write(&sample(0)).unwrap();
        let e = w.finish(None).unwrap_err();
        assert!(matches!(
            e,
            IoError::CountMismatch {
                announced: 2,
                written: 1
            }
        ));
        assert!(!path.exists());
        // More than announced is refused when given, and a count that would wrap
        // past u64::MAX too (found by review: it wrapped to 5 and passed `finish`).
        let mut w = TrajectoryWriter::create(&path, Format::Csv, 5).unwrap();
        w.write(&sample(0)).unwrap();
        let e = w.write_encoded(b"", 5).unwrap_err();
        assert!(
            matches!(
                e,
                IoError::CountMismatch {
                    announced: 5,
                    written: 6
                }
            ),
            "{e}"
        );
        let e = w.write_encoded(b"", u64::MAX).unwrap_err();
        assert!(
            matches!(e, IoError::CountMismatch { announced: 5, .. }),
            "{e}"
        );
        assert_eq!(w.written(), 1);
        drop(w);
        assert!(!path.exists());
    }

    /// The formatted value read back by Rust's own parser (an independent
    /// implementation) is the same `f64`, bit for bit; the text is ryu's (the
    /// formatter this file used before, a second independent algorithm) with
    /// integers' ".0" dropped; and it is a plain CSV/JSON number.
    fn check_float(v: f64, buf: &mut zmij::Buffer, reference: &mut ryu::Buffer) {
        let mut out = Vec::new();
        push_float(&mut out, buf, v);
        let text = std::str::from_utf8(&out).unwrap();
        let back: f64 = text.parse().unwrap();
        assert_eq!(back.to_bits(), v.to_bits(), "{v:e} printed as {text}");
        let r = reference.format_finite(v);
        assert_eq!(text, r.strip_suffix(".0").unwrap_or(r), "{v:e}");
        assert!(
            text.bytes()
                .all(|c| c.is_ascii_digit() || c == b'.' || c == b'-' || c == b'e'),
            "{text}"
        );
        assert!(!text.ends_with(".0") && !text.starts_with('.'), "{text}");
    }

    #[test]
    fn floats_round_trip_and_match_a_second_formatter() {
        let mut buf = zmij::Buffer::new();
        let mut reference = ryu::Buffer::new();
        let mut check = |v: f64| check_float(v, &mut buf, &mut reference);
        // splitmix64: a reproducible stream of bit patterns.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        for _ in 0..100_000 {
            let v = f64::from_bits(next());
            if v.is_finite() {
                check(v);
            }
            // Subnormals, both signs.
            let m = next();
            check(f64::from_bits(m & 0x800f_ffff_ffff_ffff));
            // Trajectory-like magnitudes: 1e-12 .. 1e3.
            let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
            check(-u * 10f64.powi((next() % 16) as i32 - 12));
        }
        // Powers of ten and their neighbours, over the whole range.
        for e in -323..=308 {
            let p: f64 = format!("1e{e}").parse().unwrap();
            for k in -2i64..=2 {
                let b = (p.to_bits() as i64 + k) as u64;
                check(f64::from_bits(b));
                check(-f64::from_bits(b));
            }
        }
        // Powers of two and their neighbours.
        let powers_of_two = (0..52).map(|k| 1u64 << k).chain((1..2047).map(|e| e << 52));
        for bits in powers_of_two {
            check(f64::from_bits(bits));
            check(f64::from_bits(bits + 1));
            check(f64::from_bits(bits - 1));
        }
        // Integers, times on a 1 kHz grid, around 2^53 and the exponent switch.
        for i in 0..20_000u64 {
            check(i as f64);
            check(-(i as f64));
            check(i as f64 / 1000.0);
            check(((1u64 << 53) - 10_000 + i) as f64);
        }
        for v in [
            0.0,
            -0.0,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            1e15,
            9.999999999999998e15,
            1e16,
            1e-5,
            9.999999999999999e-6,
            123456.789e10,
        ] {
            check(v);
        }
        // Spelled out: no "+" in exponents, no ".0" on integers.
        let mut out = Vec::new();
        for v in [1e16, 1.5e300, 5e-9, 3.0, -0.0] {
            push_float(&mut out, &mut buf, v);
            out.push(b' ');
        }
        assert_eq!(out, b"1e16 1.5e300 5e-9 3 -0 ");
    }

    #[test]
    fn every_non_finite_column_is_named() {
        for i in 0..COLUMNS.len() {
            let mut row = sample(3).row();
            row[i] = if i % 2 == 0 {
                f64::NAN
            } else {
                f64::NEG_INFINITY
            };
            // Rebuild a sample whose row() has the bad value at i, through the
            // public fields (the row order is COLUMNS).
            let s = sample_from_row(&row);
            assert_eq!(s.row()[i].to_bits(), row[i].to_bits());
            for format in [Format::Csv, Format::Json, Format::Npy] {
                let mut out = Vec::new();
                let e = format.encode(0, &[sample(0), s], &mut out).unwrap_err();
                match e {
                    IoError::NonFinite { column, t, .. } => {
                        assert_eq!(column, COLUMNS[i]);
                        assert_eq!(t.to_bits(), s.t.to_bits());
                    }
                    other => panic!("{other}"),
                }
            }
        }
    }

    fn sample_from_row(r: &[f64; 27]) -> Sample {
        let mut s = Sample {
            t: r[0],
            s: r[1],
            u: r[20],
            ..Sample::default()
        };
        s.cart.p = Vec3::new(r[2], r[3], r[4]);
        s.cart.v = Vec3::new(r[5], r[6], r[7]);
        s.cart.a = Vec3::new(r[8], r[9], r[10]);
        s.joints.q = Vec3::new(r[11], r[12], r[13]);
        s.joints.qd = Vec3::new(r[14], r[15], r[16]);
        s.joints.qdd = Vec3::new(r[17], r[18], r[19]);
        s.cart.j = Vec3::new(r[21], r[22], r[23]);
        s.joints.qddd = Vec3::new(r[24], r[25], r[26]);
        s
    }

    #[test]
    fn format_from_extension() {
        assert_eq!(Format::from_path(Path::new("a.CSV")).unwrap(), Format::Csv);
        assert_eq!(
            Format::from_path(Path::new("x/a.npy")).unwrap(),
            Format::Npy
        );
        let e = Format::from_path(Path::new("a.txt")).unwrap_err();
        assert!(e.to_string().contains(".csv, .json or .npy"));
        for only in ["x/.csv", ".NPY", ".json"] {
            let e = Format::from_path(Path::new(only)).unwrap_err().to_string();
            assert!(
                e.contains("only an extension") && e.contains("out.csv"),
                "{e}"
            );
        }
    }

    /// splitmix64 from `seed`: a reproducible stream of bit patterns.
    fn splitmix(mut state: u64) -> impl FnMut() -> u64 {
        move || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }
    }

    /// Values for whole rows: (below 1e15 in magnitude) decimals of 1 to 17
    /// significant digits from 1e-25 on, so texts of every length in both
    /// notations; (wide) the extremes, integers, both zeros, values around 1e16
    /// and 1e-5 (where the notation changes) and random bit patterns.
    fn row_values() -> (Vec<f64>, Vec<f64>) {
        let mut next = splitmix(7);
        let mut small = vec![-0.0, 0.0, 5e-324, 1e-5, -9.999999999999999e-6, 1e15 - 1.0];
        let mut wide = vec![
            1e16,
            -1e16,
            1.7976931348623157e308,
            -1.7976931348623157e308,
            -2.2250738585072014e-308,
            f64::MIN_POSITIVE,
            9.999999999999998e15,
            1e15,
            123456789.0,
            -42.0,
            3.0,
            1e300,
            1.5e-300,
            0.1,
            -1.0 / 3.0,
        ];
        for _ in 0..2000 {
            let d = (next() % 17) as u32 + 1;
            let m = next() % 10u64.pow(d);
            // m * 10^e < 10^(d + e) <= 1e14.
            let e = (next() % u64::from(40 - d)) as i32 - 25;
            let sign = if next().is_multiple_of(2) { "" } else { "-" };
            small.push(format!("{sign}{m}e{e}").parse().unwrap());
            let bits = f64::from_bits(next());
            if bits.is_finite() {
                wide.push(bits);
            }
        }
        (small, wide)
    }

    /// The CSV field of `v` by a second formatter (ryu) with the integers' ".0"
    /// dropped: the independent reference of the writer's text.
    fn reference_field(v: f64, r: &mut ryu::Buffer) -> String {
        let s = r.format_finite(v);
        s.strip_suffix(".0").unwrap_or(s).to_string()
    }

    /// Whole rows through `Format::encode` (the row buffer, both row paths: all
    /// values below 1e16, and rows with larger ones, including rows whose sum of
    /// magnitudes overflows) against rows joined from ryu's texts, for CSV and for
    /// JSON (with and without the leading comma).
    #[test]
    fn rows_of_extreme_values_match_a_second_formatter() {
        let (small, wide) = row_values();
        let mut rows: Vec<[f64; 27]> = small
            .chunks_exact(27)
            .chain(wide.chunks_exact(27))
            .map(|c| c.try_into().unwrap())
            .collect();
        rows.push([f64::MAX; 27]);
        rows.push([-0.0; 27]);
        rows.push(std::array::from_fn(|i| if i == 13 { 1e16 } else { 0.5 }));
        rows.push(std::array::from_fn(|i| i as f64 * 1e15));
        let samples: Vec<Sample> = rows.iter().map(sample_from_row).collect();
        let mut r = ryu::Buffer::new();
        let mut lengths = [false; 25];
        let texts: Vec<Vec<String>> = samples
            .iter()
            .map(|s| {
                s.row()
                    .iter()
                    .map(|&v| {
                        let t = reference_field(v, &mut r);
                        lengths[t.len()] = true;
                        t
                    })
                    .collect()
            })
            .collect();
        assert!(lengths[1..].iter().all(|&l| l), "{lengths:?}");
        // Both row paths are taken, many times.
        let fast = samples.iter().filter(|s| all_small(&s.row())).count();
        assert!(fast > 50 && fast < samples.len() - 50, "{fast}");

        let mut csv = Vec::new();
        Format::Csv.encode(0, &samples, &mut csv).unwrap();
        let want: String = texts.iter().map(|t| t.join(",") + "\n").collect();
        assert_eq!(String::from_utf8(csv).unwrap(), want);

        for first in [0u64, 5] {
            let mut json = Vec::new();
            Format::Json.encode(first, &samples, &mut json).unwrap();
            let want: String = texts
                .iter()
                .enumerate()
                .map(|(k, t)| {
                    let sep = if first + k as u64 > 0 { "," } else { "" };
                    format!("{sep}[{}]", t.join(","))
                })
                .collect();
            assert_eq!(String::from_utf8(json).unwrap(), want);
        }

        // NPY, read back by the format's definition (little-endian f64 in
        // COLUMNS order), bit for bit.
        let mut npy = Vec::new();
        Format::Npy.encode(0, &samples, &mut npy).unwrap();
        assert_eq!(npy.len(), samples.len() * 27 * 8);
        for (bytes, s) in npy.chunks_exact(27 * 8).zip(&samples) {
            for (b, v) in bytes.chunks_exact(8).zip(s.row()) {
                assert_eq!(u64::from_le_bytes(b.try_into().unwrap()), v.to_bits());
            }
        }
    }

    /// The whole-row tests against the plain per-value definitions, on random
    /// rows with NaN, infinities, values at 1e16 and sums that overflow.
    #[test]
    fn row_tests_match_their_definitions() {
        let mut next = splitmix(11);
        let specials = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e16,
            -1e16,
            9.999999999999998e15,
            f64::MAX,
            -0.0,
            5e-324,
        ];
        for _ in 0..20_000 {
            let mut row: [f64; 27] = std::array::from_fn(|_| {
                let u = (next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                u * 10f64.powi((next() % 40) as i32 - 20)
            });
            for _ in 0..next() % 3 {
                row[(next() % 27) as usize] = specials[(next() % 9) as usize];
            }
            if next().is_multiple_of(4) {
                // Each below 1e16, the sum above: the test may say no.
                row = [4e14; 27];
                row[(next() % 27) as usize] = (next() % 4) as f64 * 3e15;
            }
            // Sound (never true with a value at 1e16 or above, or NaN), and true
            // whenever the magnitudes cannot add up to 1e16.
            if all_small(&row) {
                assert!(row.iter().all(|v| v.abs() < 1e16), "{row:?}");
            }
            if row.iter().all(|v| v.abs() < 1e16 / 32.0) {
                assert!(all_small(&row), "{row:?}");
            }
            assert_eq!(all_finite(&row), row.iter().all(|v| v.is_finite()));
        }
    }

    /// The digit words against the standard library's decimal text, on every
    /// boundary of a lane (10⁴ and 10² multiples ± 1) and about 10 000 spread values
    /// (all 10⁸ inputs were checked once, in a release build, by a review).
    #[test]
    fn digits8_are_the_decimal_digits() {
        let check = |n: u32| {
            let text = format!("{n:08}");
            let got = (digits8(n) | ASCII_ZEROS).to_le_bytes();
            assert_eq!(&got[..], text.as_bytes(), "{n}");
        };
        for base in (0..100_000_000u32).step_by(9_973) {
            check(base);
        }
        for hi in [0u32, 1, 9_999] {
            for mid in [0u32, 1, 99, 100, 9_900, 9_999] {
                for lo in [0u32, 1, 9, 10, 99] {
                    for n in [hi * 10_000 + mid, hi * 10_000 + mid + lo] {
                        check(n.min(99_999_999));
                    }
                }
            }
        }
        check(99_999_999);
    }

    /// The grid's text of t = k / R against zmij's (the writer's text for any
    /// value) and the standard library's parser, for every rate that divides 10⁶
    /// from 1 Hz to 1 MHz, the first 20 000 samples and large indices up to 10⁹.
    #[test]
    fn times_on_the_grid_are_the_float_formatters_text() {
        let mut buf = zmij::Buffer::new();
        // All 49 divisors of 10⁶.
        let rates = (1..=1_000_000u32).filter(|r| 1_000_000 % r == 0);
        for rate in rates.map(f64::from) {
            let grid = TimeGrid {
                rate,
                scale: (1e6 / rate) as u64,
            };
            let large = [
                999_999,
                1_000_000,
                3_599_648,
                123_456_789,
                999_999_999,
                1_000_000_000,
            ];
            let mut written = 0;
            for k in (0..20_000u64).chain(large) {
                let t = k as f64 / rate;
                let (mut got, mut want) = ([0u8; SLOT], [0u8; SLOT]);
                let Some(n) = grid.put(&mut got, k, t) else {
                    // Below 1e-5 s zmij writes an exponent, from 10⁸ s on the grid
                    // stops: left to zmij.
                    assert!(
                        (t > 0.0 && t < 1e-5) || t >= 1e8,
                        "k {k} at {rate} Hz refused"
                    );
                    continue;
                };
                written += 1;
                let m = put_field::<true>(&mut want, &mut buf, t);
                assert_eq!(got[..n], want[..m], "k {k} at {rate} Hz");
                let text = std::str::from_utf8(&got[..n - 1]).expect("ASCII");
                assert_eq!(
                    text.parse::<f64>().map(f64::to_bits),
                    Ok(t.to_bits()),
                    "{text}"
                );
            }
            assert!(written > 19_000, "{rate} Hz: {written}");
            // Off the grid, past 10⁹, or −0: the float formatter's business.
            let mut slot = [0u8; SLOT];
            let t = 7.0 / rate;
            assert_eq!(
                grid.put(&mut slot, 7, f64::from_bits(t.to_bits() + 1)),
                None
            );
            assert_eq!(grid.put(&mut slot, 8, t), None);
            assert_eq!(
                grid.put(&mut slot, 1_000_000_001, 1_000_000_001.0 / rate),
                None
            );
            assert_eq!(grid.put(&mut slot, 0, -0.0), None);
        }
    }

    /// The grid is found only for rates that divide 10⁶, and a chunk's text is the
    /// same with it, without it and with a wrong guess of it.
    #[test]
    fn the_time_grid_is_found_only_where_it_is() {
        let at = |rate: f64, first: u64| -> Vec<Sample> {
            (0..8)
                .map(|i| Sample {
                    t: (first + i) as f64 / rate,
                    s: 0.1 * i as f64,
                    ..Sample::default()
                })
                .collect()
        };
        let found = |rate, first| TimeGrid::detect(first, &at(rate, first)).map(|g| g.rate);
        assert_eq!(found(1000.0, 0), Some(1000.0));
        assert_eq!(found(1000.0, 4096), Some(1000.0));
        assert_eq!(found(250.0, 3), Some(250.0));
        assert_eq!(
            TimeGrid::detect(0, &at(1000.0, 0)).map(|g| g.scale),
            Some(1000)
        );
        // Rates that do not divide 10⁶: no grid.
        for rate in [997.0, 333.3, 3.0, 1e7] {
            assert_eq!(found(rate, 0), None, "{rate}");
        }
        // Only zeros: nothing to find it from.
        assert_eq!(TimeGrid::detect(0, &[Sample::default(); 3]), None);
        // Indices past u64::MAX: no grid, and rows as zmij writes them.
        let near_end = at(1000.0, 0);
        assert_eq!(TimeGrid::detect(u64::MAX, &near_end), None);
        for format in [Format::Csv, Format::Json] {
            let mut late = Vec::new();
            format.encode(u64::MAX - 2, &near_end, &mut late).unwrap();
            let mut early = Vec::new();
            format.encode(5, &near_end, &mut early).unwrap();
            assert_eq!(late, early, "{format:?}");
        }
        // Chunks encoded with their grid (or a wrong guess of it: 0.5 Hz rounds to
        // 1 Hz, whose times then fail the test of every sample) give the same bytes
        // as zmij alone.
        let mut buf = zmij::Buffer::new();
        for (rate, first) in [
            (1000.0, 5),
            (1e5, 0),
            (5e5, 0),
            (0.5, 0),
            (997.0, 9),
            (333.3, 1),
        ] {
            let samples = at(rate, first);
            let mut with = Vec::new();
            Format::Csv.encode(first, &samples, &mut with).unwrap();
            let mut without = Vec::new();
            for sample in &samples {
                for (i, v) in sample.row().into_iter().enumerate() {
                    let mut slot = [0u8; SLOT];
                    let n = put_field::<true>(&mut slot, &mut buf, v);
                    without.extend_from_slice(&slot[..n - 1]);
                    without.push(if i == 26 { b'\n' } else { b',' });
                }
            }
            let (with, without) = (String::from_utf8(with), String::from_utf8(without));
            assert_eq!(with.unwrap(), without.unwrap(), "{rate} Hz from {first}");
        }
    }
}
