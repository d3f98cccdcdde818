//! The crate-wide error: one variant per domain, each wrapping that domain's enum.

/// Any error scara3d reports. Each domain has its own enum (with the field, the
/// value and what would be valid in its message); this one wraps them so that a
/// caller can use `?` across domains and handle every failure in one place.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The arm model, kinematics or the `[arm]` table.
    #[error(transparent)]
    Kinematics(#[from] crate::kinematics::KinematicsError),
    /// A user formula.
    #[error(transparent)]
    Expr(#[from] crate::expr::ExprError),
    /// A path or the `[path]` table.
    #[error(transparent)]
    Path(#[from] crate::path::PathError),
    /// A motion profile or the `[profile]` table.
    #[error(transparent)]
    Profile(#[from] crate::profile::ProfileError),
    /// Planning and checking a trajectory.
    #[error(transparent)]
    Plan(#[from] crate::plan::PlanError),
    /// Reading a job file.
    #[error(transparent)]
    Job(#[from] crate::io::JobError),
    /// Writing an output file.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// Drawing a plot.
    #[cfg(feature = "plot")]
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
}

/// A TOML error of `text` in one line (job files and `[arm]` files alike): where (line and column), what, and the line
/// as written, e.g. ``line 17, column 1: unknown field `vmax`, expected one of …
/// (in `vmax = 0.20`)``. The library's own text spans several lines (a snippet with
/// a caret), which folded into one read `| 17 | vmax = … | ^^^^ |` (found by
/// review).
pub(crate) fn toml_error_line(text: &str, e: &toml::de::Error) -> String {
    let what = e
        .message()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
        // serde's names of the number types, in the words of the job file.
        .replace("expected f64", "expected a number")
        .replace("expected u64", "expected a positive whole number");
    let Some(span) = e.span() else {
        return what;
    };
    let at = span.start.min(text.len());
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[start..].chars().count() + 1;
    // A missing table, or a link length missing from an `[arm]` that only a
    // sub-table opened: toml points at the first table, or at the sub-table's
    // header, which misled ("missing field `path` (in `[arm]`)", "missing field `l1`
    // (in `[arm.limits]`)": found by review).
    let missing = what
        .strip_prefix("missing field `")
        .and_then(|r| r.split_once('`'))
        .map(|(field, _)| field);
    match missing {
        // `[arm]` is also all that an `--arm` file needs.
        Some("arm") => return "the file has no [arm] table".into(),
        Some(table @ ("path" | "profile")) => {
            return format!(
                "the file has no [{table}] table (a job needs [arm], [path] and [profile])"
            );
        }
        Some(field @ ("l1" | "l2")) => {
            let (link, e_g) = if field == "l1" { (1, 0.30) } else { (2, 0.25) };
            return format!(
                "line {line}, column {column}: [arm] has no {field}, the length of link {link} in m (e.g. {field} = {e_g:.2})"
            );
        }
        _ => {}
    }
    let written = text[start..].lines().next().unwrap_or("").trim();
    // The line without its comment, and short.
    let written = written.split(" #").next().unwrap_or(written).trim_end();
    let written: String = written.chars().take(60).collect();
    format!("line {line}, column {column}: {what} (in `{written}`)")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each domain's error converts with `?` and keeps its message.
    #[test]
    fn domain_errors_convert_and_keep_their_message() {
        fn arm() -> Result<(), Error> {
            crate::kinematics::Arm::new(-1.0, 0.25)?;
            Ok(())
        }
        fn job() -> Result<(), Error> {
            crate::io::Job::from_toml("[arm]\nl1 = 0.3\n")?;
            Ok(())
        }
        let e = arm().unwrap_err();
        assert!(matches!(e, Error::Kinematics(_)));
        assert!(e.to_string().contains("l1"), "{e}");
        let e = job().unwrap_err();
        assert!(matches!(e, Error::Job(_)));
        assert!(e.to_string().contains("l2"), "{e}");
    }

    /// A missing table is named as such, and a link length missing from an `[arm]`
    /// that only `[arm.limits]` opened as `[arm]`'s (found by review: "missing field
    /// `path` (in `[arm]`)" and "missing field `l1` (in `[arm.limits]`)").
    #[test]
    fn missing_tables_and_link_lengths_are_named_where_they_belong() {
        let arm = "[arm]\nl1 = 0.3\nl2 = 0.25\n";
        let path = "[path]\ntype = \"line\"\nfrom = [0.2, 0.1, 0]\nto = [0.2, 0.2, 0]\n";
        let profile = "[profile]\ntype = \"trapezoidal\"\nv_max = 0.1\na_max = 1\n";
        for (text, table) in [
            (format!("{arm}{profile}"), "path"),
            (format!("{path}{profile}"), "arm"),
            (format!("{arm}{path}"), "profile"),
        ] {
            let e = crate::io::JobSpec::from_toml(&text)
                .unwrap_err()
                .to_string();
            assert!(
                e.contains(&format!("the file has no [{table}] table")) && !e.contains("(in `"),
                "{e}"
            );
        }
        let text = format!("[arm.limits]\nomega = [1, 1, 1]\n[arm]\nl2 = 0.25\n{path}{profile}");
        let e = crate::io::JobSpec::from_toml(&text)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("[arm] has no l1, the length of link 1 in m"),
            "{e}"
        );
        // Numbers are "a number", not serde's f64.
        let text = format!("{}{path}{profile}", arm.replace("0.3", "\"0.3\""));
        let e = crate::io::JobSpec::from_toml(&text)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("invalid type: string \"0.3\", expected a number"),
            "{e}"
        );
    }
}
