//! Reading a trajectory CSV by its header names, streaming and decimating.

use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use super::data::{DEFAULT_MAX_POINTS, MAX_MAGNITUDE, PlotData, PlotDecimator, WIDTH};
use super::{JERK_COLUMNS, PlotError, REQUIRED_COLUMNS};

impl PlotData {
    /// Reads a trajectory CSV (the `plan` output; DESIGN.md "Contracts").
    ///
    /// Columns are found by their header names `t, x, y, z, theta1..3, omega1..3,
    /// alpha1..3` (SI units: s, m, rad, rad/s, rad/s²), in any order, and the joint
    /// jerks `jerk1..3` (rad/s³) when all three are there ([`JERK_COLUMNS`]: `plan`
    /// writes them; a CSV without them is plotted without the jerk panel); other
    /// columns are allowed and ignored. Blank lines are skipped. The file is streamed line by line
    /// and decimated while it is read ([`PlotDecimator`] with [`DEFAULT_MAX_POINTS`]),
    /// so memory stays bounded for millions of rows while every series' minimum and
    /// maximum and the first and last sample are kept.
    ///
    /// Errors name the file, the line and, for a field, the column: a missing or
    /// duplicated column, a row with the wrong number of fields, a field that is not a
    /// number, or one that is NaN or infinite, and some of the jerk columns without the
    /// others.
    pub fn from_csv_path(path: &Path) -> Result<PlotData, PlotError> {
        let file = File::open(path).map_err(|source| PlotError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        read_csv(
            BufReader::with_capacity(1 << 16, file),
            path,
            DEFAULT_MAX_POINTS,
        )
    }
}

/// The longest line a trajectory CSV may have, bytes (a row of `plan` is under 1 KiB).
const MAX_LINE: usize = 1 << 20;

/// Reads line `line_no` (1-based) of `reader` into `buf`, up to [`MAX_LINE`] bytes
/// (found by review: a file without newlines, such as `/dev/zero`, was read whole
/// until memory ran out); returns the bytes read, 0 at the end.
fn read_line<R: BufRead>(
    reader: &mut R,
    buf: &mut Vec<u8>,
    path: &Path,
    line_no: u64,
) -> Result<usize, PlotError> {
    let n = reader
        .by_ref()
        .take(MAX_LINE as u64 + 1)
        .read_until(b'\n', buf)
        .map_err(|source| PlotError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    if buf.len() > MAX_LINE {
        return Err(PlotError::Line {
            path: path.to_path_buf(),
            line: line_no,
            reason: format!(
                "longer than {MAX_LINE} bytes: not a trajectory CSV (a row of `plan` is under 1 KiB)"
            ),
        });
    }
    Ok(n)
}

/// A field as a message shows it: at most 40 characters (found by review: a 300 MB
/// field was printed whole).
fn excerpt(field: &str) -> String {
    match field.char_indices().nth(40) {
        Some((cut, _)) => format!("{}…", &field[..cut]),
        None => field.to_string(),
    }
}

/// Streams CSV text from `reader` (named `path` in errors) into a decimator bounded by
/// `max_points`.
pub(super) fn read_csv<R: BufRead>(
    mut reader: R,
    path: &Path,
    max_points: usize,
) -> Result<PlotData, PlotError> {
    let line_err = |line: u64, reason: String| PlotError::Line {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut buf = Vec::with_capacity(512);
    let mut line_no: u64 = 0;

    // The header: the first non-blank line.
    let header: Vec<String> = loop {
        buf.clear();
        let n = read_line(&mut reader, &mut buf, path, line_no + 1)?;
        line_no += 1;
        if n == 0 {
            return Err(line_err(
                line_no,
                "the file is empty; expected a header line naming the columns".to_string(),
            ));
        }
        let text = std::str::from_utf8(&buf)
            .map_err(|e| line_err(line_no, format!("not valid UTF-8 text ({e})")))?;
        let text = text.trim_start_matches('\u{feff}').trim();
        if !text.is_empty() {
            break text.split(',').map(|s| s.trim().to_string()).collect();
        }
    };
    let header_line = line_no;

    // Which field feeds which value (storage order of REQUIRED_COLUMNS, then the
    // jerks).
    let mut slot_of: Vec<Option<usize>> = vec![None; header.len()];
    let jerks: Vec<&str> = JERK_COLUMNS
        .into_iter()
        .filter(|c| header.iter().any(|h| h == c))
        .collect();
    let jerk = !jerks.is_empty();
    if jerk && jerks.len() < JERK_COLUMNS.len() {
        let missing: Vec<&str> = JERK_COLUMNS
            .into_iter()
            .filter(|c| !jerks.contains(c))
            .collect();
        return Err(line_err(
            header_line,
            format!(
                "the header has {} but not {}: give all of {} or none",
                jerks.join(","),
                missing.join(","),
                JERK_COLUMNS.join(",")
            ),
        ));
    }
    let wanted = REQUIRED_COLUMNS
        .iter()
        .chain(JERK_COLUMNS.iter().filter(|_| jerk));
    for (slot, want) in wanted.enumerate() {
        let mut found = header
            .iter()
            .enumerate()
            .filter(|(_, h)| h.as_str() == *want);
        match (found.next(), found.next()) {
            (None, _) => {
                return Err(PlotError::MissingColumn {
                    path: path.to_path_buf(),
                    column: want,
                });
            }
            (Some((_, _)), Some((j, _))) => {
                return Err(line_err(
                    header_line,
                    format!("column `{want}` appears twice (again as column {})", j + 1),
                ));
            }
            (Some((j, _)), None) => slot_of[j] = Some(slot),
        }
    }

    let mut decimator = PlotDecimator::with_max_points(max_points);
    decimator.jerk = Some(jerk);
    let mut row = [0.0_f64; WIDTH];
    let mut previous_t: Option<f64> = None;
    loop {
        buf.clear();
        let n = read_line(&mut reader, &mut buf, path, line_no + 1)?;
        if n == 0 {
            break;
        }
        line_no += 1;
        let text = std::str::from_utf8(&buf)
            .map_err(|e| line_err(line_no, format!("not valid UTF-8 text ({e})")))?;
        let text = text.trim_end_matches(['\n', '\r']);
        if text.trim().is_empty() {
            continue;
        }
        let mut count = 0;
        for (j, field) in text.split(',').enumerate() {
            count = j + 1;
            let Some(Some(slot)) = slot_of.get(j) else {
                continue;
            };
            let field = field.trim();
            let field_err = |reason: String| PlotError::Field {
                path: path.to_path_buf(),
                line: line_no,
                column: j + 1,
                name: header[j].clone(),
                reason,
            };
            let value: f64 = field.parse().map_err(|_| {
                field_err(format!(
                    "`{}` is not a number; expected a finite decimal number",
                    excerpt(field)
                ))
            })?;
            if !value.is_finite() {
                return Err(field_err(format!(
                    "`{}` is not finite; expected a finite decimal number",
                    excerpt(field)
                )));
            }
            if value.abs() > MAX_MAGNITUDE {
                return Err(field_err(format!(
                    "`{}` is too large to plot; expected a magnitude of at most {MAX_MAGNITUDE:e}",
                    excerpt(field)
                )));
            }
            row[*slot] = value;
        }
        if count != header.len() {
            return Err(line_err(
                line_no,
                format!(
                    "{count} fields, but the header (line {header_line}) has {} columns",
                    header.len()
                ),
            ));
        }
        if let Some(before) = previous_t
            && row[0] < before
        {
            let column = slot_of.iter().position(|s| *s == Some(0)).unwrap_or(0);
            return Err(PlotError::Field {
                path: path.to_path_buf(),
                line: line_no,
                column: column + 1,
                name: "t".to_string(),
                reason: format!(
                    "t = {} comes after t = {before}: the rows must be in time order (t must not decrease)",
                    row[0]
                ),
            });
        }
        previous_t = Some(row[0]);
        decimator.push_row(row);
    }
    Ok(decimator.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<PlotData, PlotError> {
        read_csv(text.as_bytes(), Path::new("mem.csv"), DEFAULT_MAX_POINTS)
    }

    const HEADER: &str = "t,s,x,y,z,vx,vy,vz,ax,ay,az,theta1,theta2,theta3,omega1,omega2,omega3,alpha1,alpha2,alpha3";

    #[test]
    fn reads_the_design_header() {
        let text = format!(
            "{HEADER}\n0,0,1,2,3,0,0,0,0,0,0,0.1,0.2,0.3,1,2,3,10,20,30\n\
             0.5,0,4,5,6,0,0,0,0,0,0,0.4,0.5,0.6,4,5,6,40,50,60\r\n\n"
        );
        let d = read(&text).unwrap();
        assert_eq!(d.t, vec![0.0, 0.5]);
        assert_eq!(d.position, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
        assert_eq!(d.theta[1], [0.4, 0.5, 0.6]);
        assert_eq!(d.omega[0], [1.0, 2.0, 3.0]);
        assert_eq!(d.alpha[1], [40.0, 50.0, 60.0]);
        assert!(!d.has_jerk());
    }

    #[test]
    fn reads_the_jerk_columns_plan_writes() {
        let text = format!(
            "{HEADER},u,jx,jy,jz,jerk1,jerk2,jerk3\n\
             0,0,1,2,3,0,0,0,0,0,0,0.1,0.2,0.3,1,2,3,10,20,30,0,7,8,9,100,200,300\n\
             0.5,0,4,5,6,0,0,0,0,0,0,0.4,0.5,0.6,4,5,6,40,50,60,1,7,8,9,-1,-2,-3.5\n"
        );
        let d = read(&text).unwrap();
        assert_eq!(d.jerk, vec![[100.0, 200.0, 300.0], [-1.0, -2.0, -3.5]]);
        assert_eq!(d.alpha[1], [40.0, 50.0, 60.0]);
        // In another order too.
        let text = "jerk3,t,x,y,z,theta1,theta2,theta3,omega1,omega2,omega3,alpha1,alpha2,alpha3,jerk2,jerk1\n\
                    3,0,0,0,0,0,0,0,0,0,0,0,0,0,2,1\n";
        assert_eq!(read(text).unwrap().jerk, vec![[1.0, 2.0, 3.0]]);
    }

    #[test]
    fn some_jerk_columns_without_the_others_is_an_error() {
        let e = read(&format!("{HEADER},jerk1,jerk3\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 1") && e.contains("jerk1,jerk3 but not jerk2"),
            "{e}"
        );
        let e = read(&format!("{HEADER},jerk1,jerk2,jerk3,jerk2\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("`jerk2` appears twice"), "{e}");
    }

    /// A stream without newlines ends in an error, not in reading it whole (found by
    /// review: `plot /dev/zero` ran out of memory); so does a row past the limit, on
    /// its line; a long field is shown in part.
    #[test]
    fn lines_are_bounded_and_long_fields_are_shown_in_part() {
        let endless = std::io::BufReader::new(std::io::repeat(b'0'));
        let e = read_csv(endless, Path::new("zero"), DEFAULT_MAX_POINTS)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1: longer than 1048576 bytes"), "{e}");
        let row = "0,".repeat(MAX_LINE / 2 + 1);
        let e = read(&format!("{HEADER}\n{row}\n")).unwrap_err().to_string();
        assert!(e.contains("line 2: longer than"), "{e}");
        let field = "x".repeat(1000);
        let e = read(&format!(
            "{HEADER}\n{field},0,1,2,3,0,0,0,0,0,0,0.1,0.2,0.3,1,2,3,10,20,30\n"
        ))
        .unwrap_err()
        .to_string();
        assert!(
            e.contains(&format!("`{}…` is not a number", "x".repeat(40))),
            "{e}"
        );
        assert!(e.len() < 300, "{e}");
    }

    #[test]
    fn header_only_gives_no_samples() {
        assert!(read(&format!("{HEADER}\n")).unwrap().is_empty());
    }

    #[test]
    fn empty_file_is_an_error() {
        let e = read("").unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("empty"), "{e}");
    }

    #[test]
    fn wrong_field_count_names_the_line() {
        let text = format!("{HEADER}\n0,0,1,2,3\n");
        let e = read(&text).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("5 fields"), "{e}");
    }

    #[test]
    fn duplicated_column_is_an_error() {
        let e = read("t,x,y,z,theta1,theta2,theta3,omega1,omega2,omega3,alpha1,alpha2,alpha3,x\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`x` appears twice"), "{e}");
    }
}
