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
            _ => Err(IoError::Invalid {
                path: path.to_path_buf(),
                reason: "unknown output format: the file name must end in .csv, .json or .npy"
                    .into(),
            }),
        }
    }
}

impl Format {
    /// Appends the encoding of `samples` to `out`; `first` is the index of the first
    /// of them in the whole trajectory (JSON separates rows with commas). Pure, so
    /// chunks can be encoded on several threads and written in order. Refuses
    /// non-finite values, naming the column and the time.
    pub fn encode(self, first: u64, samples: &[Sample], out: &mut Vec<u8>) -> Result<(), IoError> {
        let mut buf = ryu::Buffer::new();
        for (k, sample) in samples.iter().enumerate() {
            let row = sample.row();
            for (i, v) in row.iter().enumerate() {
                if !v.is_finite() {
                    return Err(IoError::NonFinite {
                        column: COLUMNS[i],
                        value: *v,
                        t: sample.t,
                    });
                }
            }
            match self {
                Format::Csv | Format::Json => {
                    let json = self == Format::Json;
                    if json {
                        if first + k as u64 > 0 {
                            out.push(b',');
                        }
                        out.push(b'[');
                    }
                    for (i, v) in row.iter().enumerate() {
                        if i > 0 {
                            out.push(b',');
                        }
                        push_float(out, &mut buf, *v);
                    }
                    out.push(if json { b']' } else { b'\n' });
                }
                Format::Npy => {
                    for v in row {
                        out.extend_from_slice(&v.to_le_bytes());
                    }
                }
            }
        }
        Ok(())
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
            line: Vec::with_capacity(27 * 24),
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
    pub fn write_encoded(&mut self, bytes: &[u8], samples: u64) -> Result<(), IoError> {
        let target = self.file.target().to_path_buf();
        self.file.write_all(bytes).map_err(|e| IoError::Io {
            path: target,
            source: e,
        })?;
        self.written += samples;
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

/// Appends the shortest round-trip decimal form of a finite `v` (ryu), written
/// without a trailing ".0" for integers so that files stay compact.
fn push_float(out: &mut Vec<u8>, buf: &mut ryu::Buffer, v: f64) {
    let s = buf.format_finite(v);
    let s = s.strip_suffix(".0").unwrap_or(s);
    out.extend_from_slice(s.as_bytes());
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
    }
}
