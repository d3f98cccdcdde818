//! `plot`: read a trajectory CSV, draw it to PNG or SVG.
use crate::Failure;
use scara3d::io::same_destination;
use scara3d::kinematics::arm_from_toml;
use scara3d::plot::{
    ArmGeometry, MAX_SIDE, MIN_SIDE, PlotData, PlotFormat, PlotLimits, PlotOptions, render,
};
use std::path::PathBuf;

/// Arguments of `plot`.
#[derive(Debug, clap::Args)]
pub(crate) struct PlotArgs {
    /// The trajectory CSV (as written by `plan`; columns found by header name).
    traj: PathBuf,
    /// The picture to write; the format follows the extension: .png or .svg.
    #[arg(short, long, value_name = "FILE.png|FILE.svg")]
    output: PathBuf,
    /// Draw the arm (and its joint limits) from the [arm] table of this TOML file (a
    /// whole job file works).
    #[arg(long, value_name = "FILE.toml", conflicts_with_all = ["l1", "l2", "base", "tool"])]
    arm: Option<PathBuf>,
    /// Draw the arm with this link-1 length, m (needs --l2).
    #[arg(long, value_name = "M", requires = "l2", allow_negative_numbers = true)]
    l1: Option<f64>,
    /// Draw the arm with this link-2 length, m (needs --l1).
    #[arg(long, value_name = "M", requires = "l1", allow_negative_numbers = true)]
    l2: Option<f64>,
    /// Shoulder point of the drawn arm, m [default: 0 0 0] (with --l1/--l2).
    #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"], requires = "l1", allow_negative_numbers = true)]
    base: Option<Vec<f64>>,
    /// Tool offset of the drawn arm, m [default: 0 0] (with --l1/--l2).
    #[arg(long, num_args = 2, value_names = ["DR", "DZ"], requires = "l1", allow_negative_numbers = true)]
    tool: Option<Vec<f64>>,
    /// Image width, pixels, 600 to 8192.
    #[arg(long, value_name = "W", default_value_t = 1600,
          value_parser = clap::value_parser!(u32).range(i64::from(MIN_SIDE)..=i64::from(MAX_SIDE)))]
    width: u32,
    /// Image height, pixels, 600 to 8192.
    #[arg(long, value_name = "H", default_value_t = 1000,
          value_parser = clap::value_parser!(u32).range(i64::from(MIN_SIDE)..=i64::from(MAX_SIDE)))]
    height: u32,
    /// Title above the panels [default: sample count and time span].
    #[arg(long)]
    title: Option<String>,
    /// Do not draw the joint limits of the --arm file.
    #[arg(long)]
    no_limits: bool,
}

pub(crate) fn plot(a: PlotArgs) -> Result<(), Failure> {
    let (arm, limits) = match (&a.arm, a.l1, a.l2) {
        (Some(path), _, _) => {
            let text = scara3d::io::read_job_text(path)
                .map_err(|e| Failure::failed(format_args!("--arm {e}")))?;
            let (arm, _branch) = arm_from_toml(&text)
                .map_err(|e| Failure::failed(format_args!("{}: {e}", path.display())))?;
            let limits = if a.no_limits {
                PlotLimits::default()
            } else {
                PlotLimits::from(&arm.limits)
            };
            (Some(ArmGeometry::from(&arm)), limits)
        }
        (None, Some(l1), Some(l2)) => {
            let base = a.base.as_deref().unwrap_or(&[0.0, 0.0, 0.0]);
            let tool = a.tool.as_deref().unwrap_or(&[0.0, 0.0]);
            let arm = ArmGeometry {
                l1,
                l2,
                base: [base[0], base[1], base[2]],
                tool: [tool[0], tool[1]],
            };
            (Some(arm), PlotLimits::default())
        }
        _ => (None, PlotLimits::default()),
    };
    let options = PlotOptions {
        limits,
        arm,
        width: a.width,
        height: a.height,
        title: a.title,
    };
    // A wrong extension or bad options fail before the CSV is read.
    PlotFormat::from_path(&a.output).map_err(Failure::usage)?;
    crate::planning::check_parent_dir(&a.output, "-o")?;
    options.validate().map_err(Failure::failed)?;
    // The JSON and NPY outputs of `plan` hold the same samples, but `plot` reads the
    // CSV (found by review: a .json got "the header has no column `t`").
    let ext = a
        .traj
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if let Some(kind @ ("json" | "npy")) = ext.as_deref() {
        return Err(Failure::usage(format_args!(
            "{}: plot reads the CSV that plan writes, not {}; plan the job with -o FILE.csv",
            a.traj.display(),
            kind.to_ascii_uppercase()
        )));
    }
    // Writing the picture over its own input (a link to the CSV, or to the arm's
    // file) would destroy it (found by review).
    for (input, what) in [
        (Some(&a.traj), "the trajectory"),
        (a.arm.as_ref(), "the arm file"),
    ] {
        if let Some(input) = input
            && same_destination(&a.output, input)
        {
            return Err(Failure::usage(format!(
                "refusing to write the plot over {what} {}",
                input.display()
            )));
        }
    }
    let data = PlotData::from_csv_path(&a.traj).map_err(Failure::failed)?;
    if data.is_empty() {
        return Err(Failure::failed(format_args!(
            "{}: no samples after the header: nothing to plot",
            a.traj.display()
        )));
    }
    render(&data, &options, &a.output).map_err(Failure::failed)?;
    outln!(
        "wrote {} ({}×{}, {} sample{} drawn)",
        a.output.display(),
        a.width,
        a.height,
        data.len(),
        if data.len() == 1 { "" } else { "s" }
    );
    Ok(())
}
