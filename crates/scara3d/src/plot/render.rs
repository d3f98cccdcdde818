//! Drawing the plot with plotters (bitmap or SVG backend) and writing it atomically.

use std::error::Error as StdError;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::data::DEFAULT_MAX_POINTS;
use super::geometry::ArmPose;
use super::{ArmGeometry, PlotData, PlotError, PlotLimits, PlotOptions};

/// The font family every text uses; the bundled font is registered under it.
const FONT: &str = "sans-serif";
/// The bundled font (DejaVu Sans Mono; license in `assets/DejaVu-LICENSE.txt`).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSansMono.ttf");

/// Colours of joints 1..3 (Okabe–Ito: blue, vermillion, bluish green).
const JOINT_COLORS: [RGBColor; 3] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
];
const PATH_COLOR: RGBColor = RGBColor(40, 40, 140);
const SHADOW_COLOR: RGBColor = RGBColor(160, 160, 200);
const ARM_COLOR: RGBColor = RGBColor(60, 60, 60);
const START_COLOR: RGBColor = RGBColor(0, 150, 60);
const END_COLOR: RGBColor = RGBColor(200, 20, 20);
const WARN_COLOR: RGBColor = RGBColor(190, 0, 0);
/// Number of instants at which the arm is drawn.
const ARM_INSTANTS: usize = 5;
/// A tool point further than this from the path's point means the arm geometry does
/// not belong to the trajectory, m.
const ARM_MISMATCH_TOLERANCE: f64 = 1e-4;

type DrawResult<T = ()> = Result<T, Box<dyn StdError>>;

/// Draws `data` into `out`; the format follows the extension: `.png` (RGB bitmap) or
/// `.svg` (text kept as text). Anything else is [`PlotError::Format`].
///
/// Panels: joint angles (rad), joint velocities (rad/s), joint accelerations
/// (rad/s²) and, when `data` has them, joint jerks (rad/s³) against time (s), each
/// with the three joints, a legend and the given limits as dashed lines; the tool path in 3D and seen from above (x–y, equal
/// scales), with the start and end marked and, when `options.arm` is given, the arm
/// (base → elbow → wrist → tool) at 5 evenly spaced instants. More
/// than [`DEFAULT_MAX_POINTS`] samples are first decimated (extremes kept).
///
/// The file is written atomically: the image goes to a temporary file in the same
/// directory, renamed over `out` only when complete; on any error the temporary file
/// is removed and an existing `out` is left untouched.
pub fn render(data: &PlotData, options: &PlotOptions, out: &Path) -> Result<(), PlotError> {
    let format = PlotFormat::from_path(out)?;
    options.validate()?;
    data.validate()?;
    let reduced;
    let data = if data.len() > DEFAULT_MAX_POINTS {
        reduced = data.decimated(DEFAULT_MAX_POINTS)?;
        &reduced
    } else {
        data
    };
    ensure_font(out)?;
    let temp = TempFile::create(out, format)?;
    let size = (options.width, options.height);
    let drawn = match format {
        PlotFormat::Png => {
            // The backend is dropped at the end of this block, before the temporary
            // file is renamed or removed (its Drop may still write the file).
            let root = BitMapBackend::new(&temp.path, size).into_drawing_area();
            draw(&root, true, data, options).and_then(|()| Ok(root.present()?))
        }
        PlotFormat::Svg => {
            let mut text = String::new();
            let result = {
                let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
                draw(&root, false, data, options).and_then(|()| Ok(root.present()?))
            };
            result.and_then(|()| Ok(std::fs::write(&temp.path, text.as_bytes())?))
        }
    };
    match drawn {
        Ok(()) => temp.commit(out),
        Err(e) => Err(PlotError::Draw {
            path: out.to_path_buf(),
            reason: e.to_string(),
        }),
    }
}

/// The picture formats [`render`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlotFormat {
    /// PNG, an RGB bitmap.
    Png,
    /// SVG, vector graphics with text kept as text.
    Svg,
}

impl PlotFormat {
    /// The format named by the extension of `out` (`.png` or `.svg`, any case), else
    /// [`PlotError::Format`]. Lets a caller reject a bad name before long work.
    pub fn from_path(out: &Path) -> Result<PlotFormat, PlotError> {
        let ext = out
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "png" => Ok(PlotFormat::Png),
            "svg" => Ok(PlotFormat::Svg),
            _ => Err(PlotError::Format {
                path: out.to_path_buf(),
                extension: out
                    .extension()
                    .map(|e| e.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            }),
        }
    }

    fn extension(self) -> &'static str {
        match self {
            PlotFormat::Png => "png",
            PlotFormat::Svg => "svg",
        }
    }
}

/// A temporary file beside the target, removed on drop unless committed.
struct TempFile {
    path: PathBuf,
    /// Where the rename lands (the target with its links followed) and the
    /// permissions the new file takes at the commit (after the encoder, which opens
    /// the file by its path, has written it).
    dest: crate::io::atomic::Destination,
    committed: bool,
}

impl TempFile {
    fn create(target: &Path, format: PlotFormat) -> Result<TempFile, PlotError> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let io = |source| PlotError::Io {
            path: target.to_path_buf(),
            source,
        };
        let dest = crate::io::atomic::destination(target).map_err(|reason| {
            io(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                reason,
            ))
        })?;
        let name = dest.real.file_name().ok_or_else(|| {
            io(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the output path has no file name",
            ))
        })?;
        let suffix = format!(
            ".{}-{}.tmp.{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed),
            // The bitmap encoder picks the format from the extension.
            format.extension()
        );
        let path = dest.dir.join(crate::io::atomic::temp_name(name, &suffix));
        // On the list that a signal handler deletes (`io::remove_temporary_files`)
        // before the file exists, so that no instant leaves it behind (found by
        // review: an interrupted plot left its temporary file).
        crate::io::atomic::track(path.clone());
        let file = TempFile {
            path,
            dest,
            committed: false,
        };
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&file.path)
            .map_err(|e| io(file.dest.explain(e)))?;
        Ok(file)
    }

    fn commit(mut self, target: &Path) -> Result<(), PlotError> {
        let io = |source| PlotError::Io {
            path: target.to_path_buf(),
            source,
        };
        if let Some(p) = self.dest.permissions.take() {
            std::fs::set_permissions(&self.path, p).map_err(io)?;
        }
        std::fs::rename(&self.path, &self.dest.real).map_err(io)?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.path);
        }
        crate::io::atomic::forget(&self.path);
    }
}

fn ensure_font(out: &Path) -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Draw {
            path: out.to_path_buf(),
            reason: "the bundled font (DejaVu Sans Mono) could not be loaded".to_string(),
        })
    }
}

/// Sizes that scale with the image.
#[derive(Clone, Copy, Debug)]
struct Scale {
    s: f64,
}

impl Scale {
    /// Sizes shrink and grow slower than the image (exponent 0.7), so text stays
    /// legible in small pictures and does not balloon in large ones.
    fn new(width: u32, height: u32) -> Scale {
        let s = (f64::from(width) / 1600.0).min(f64::from(height) / 1000.0);
        Scale {
            s: s.max(0.25).powf(0.7),
        }
    }
    /// `v` pixels at the reference size 1600 × 1000, at least 1.
    fn px(self, v: f64) -> u32 {
        (v * self.s).round().max(1.0) as u32
    }
    /// A line width: `v` pixels at the reference size, at least 2.
    fn line(self, v: f64) -> u32 {
        self.px(v).max(2)
    }
    fn pxi(self, v: f64) -> i32 {
        self.px(v) as i32
    }
    fn font(self, v: f64) -> TextStyle<'static> {
        TextStyle::from(FontDesc::new(
            FontFamily::Name(FONT),
            (v * self.s).max(9.0),
            FontStyle::Normal,
        ))
    }
}

fn draw<DB>(
    root: &DrawingArea<DB, Shift>,
    bitmap: bool,
    data: &PlotData,
    options: &PlotOptions,
) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    let sc = Scale::new(options.width, options.height);
    let pen = Pen { root, bitmap };
    root.fill(&WHITE)?;
    let title = match &options.title {
        Some(t) => t.clone(),
        None => default_title(data),
    };
    let body = root.titled(&title, sc.font(26.0))?;
    let (w, h) = body.dim_in_pixel();
    // Landscape: joint panels on the left, the path views on the right. Portrait:
    // the path views side by side on top, the joint panels below.
    let (joints, views) = if h < w * 9 / 10 {
        let (left, right) = body.split_horizontally(w * 54 / 100);
        (
            left.margin(0, sc.px(6.0), sc.px(8.0), sc.px(4.0)),
            right.margin(0, sc.px(6.0), sc.px(4.0), sc.px(8.0)),
        )
    } else {
        let (top, bottom) = body.split_vertically(h * 40 / 100);
        (
            bottom.margin(sc.px(4.0), sc.px(6.0), sc.px(8.0), sc.px(8.0)),
            top.margin(0, sc.px(4.0), sc.px(4.0), sc.px(8.0)),
        )
    };
    let lim = &options.limits;
    let mut series = vec![
        ("Joint angles", "θ", "rad", &data.theta, position_lines(lim)),
        (
            "Joint velocities",
            "ω",
            "rad/s",
            &data.omega,
            symmetric_lines(&lim.velocity),
        ),
        (
            "Joint accelerations",
            "α",
            "rad/s²",
            &data.alpha,
            symmetric_lines(&lim.acceleration),
        ),
    ];
    if data.has_jerk() {
        series.push((
            "Joint jerks",
            "jerk",
            "rad/s³",
            &data.jerk,
            symmetric_lines(&lim.jerk),
        ));
    }
    let last = series.len() - 1;
    let panels = joints.split_evenly((series.len(), 1));
    for (i, (area, (name, sym, unit, values, lines))) in panels.iter().zip(series).enumerate() {
        time_panel(
            area,
            sc,
            &pen,
            &TimePanel {
                title: name,
                symbol: sym,
                unit,
                t: &data.t,
                values,
                limits: lines,
                x_desc: i == last,
            },
        )?;
    }

    let (vw, vh) = views.dim_in_pixel();
    let (view_3d, view_top) = if vh >= vw {
        views.split_vertically(vh * 56 / 100)
    } else {
        views.split_horizontally(vw * 55 / 100)
    };
    let scene = Scene::new(data, options.arm.as_ref());
    path_3d(&view_3d, sc, &pen, &scene)?;
    top_view(&view_top, sc, &pen, &scene)?;
    Ok(())
}

fn default_title(data: &PlotData) -> String {
    match (data.t.first(), data.t.last()) {
        (Some(a), Some(_)) if data.len() == 1 => {
            format!("scara3d trajectory: 1 sample, t = {} s", fmt_num(*a))
        }
        (Some(a), Some(b)) => format!(
            "scara3d trajectory: {} samples, t = {} … {} s",
            data.len(),
            fmt_num(*a),
            fmt_num(*b)
        ),
        _ => "scara3d trajectory: no samples".to_string(),
    }
}

/// A number printed short: 4 significant digits, no trailing zeros.
fn fmt_num(v: f64) -> String {
    // Ticks computed as sums of steps land near zero as ±1e-17 and the like.
    if v.abs() < 1e-10 {
        return "0".to_string();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// How many tick labels fit along `length` pixels at one per `spacing` pixels,
/// between 2 and `max`.
fn tick_count(length: u32, spacing: u32, max: usize) -> usize {
    ((length / spacing.max(1)) as usize).clamp(2, max)
}

/// Per joint, the horizontal lines to draw (rad).
fn position_lines(lim: &PlotLimits) -> [Vec<f64>; 3] {
    lim.position
        .map(|p| p.map(|[lo, hi]| vec![lo, hi]).unwrap_or_default())
}

/// Per joint, ±limit.
fn symmetric_lines(lim: &[Option<f64>; 3]) -> [Vec<f64>; 3] {
    lim.map(|v| v.map(|v| vec![-v, v]).unwrap_or_default())
}

/// A range `[lo, hi]` of the given values, padded by 6 %, never empty: a constant
/// series gets ±max(10 % of its value, `floor_half`).
fn padded_range(values: impl Iterator<Item = f64>, floor_half: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (-floor_half, floor_half);
    }
    let span = hi - lo;
    let mid = 0.5 * (lo + hi);
    if span <= 1e-9 * (1.0 + mid.abs()) {
        let half = (0.1 * mid.abs()).max(floor_half);
        return (mid - half, mid + half);
    }
    (lo - 0.06 * span, hi + 0.06 * span)
}

/// The legend of a time panel, pixels at the reference size: the first row's
/// offset, a joint's or the limit's row, the two header rows of the limits off
/// scale ("limits off", "scale:") together, and one such limit's row. The drawing
/// and the test of whether the list fits use the same numbers.
const LEGEND_TOP: f64 = 16.0;
const LEGEND_ROW: f64 = 24.0;
const OFF_HEAD_ROWS: f64 = 36.0;
const OFF_ROW: f64 = 17.0;

struct TimePanel<'a> {
    title: &'a str,
    symbol: &'a str,
    unit: &'a str,
    t: &'a [f64],
    values: &'a [[f64; 3]],
    limits: [Vec<f64>; 3],
    x_desc: bool,
}

fn time_panel<DB>(
    area: &DrawingArea<DB, Shift>,
    sc: Scale,
    pen: &Pen<'_, DB>,
    p: &TimePanel<'_>,
) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    let area = area.margin(sc.px(6.0), 0, 0, 0);
    let (shown, off_scale) = split_limits(p.values, &p.limits);
    // Limits far outside the data would squash it; they are listed instead: in the
    // legend, or where the legend has no room for them (a short panel), in the title.
    let off_lines: Vec<(usize, String)> = off_scale
        .iter()
        .enumerate()
        .filter(|(_, v)| !v.is_empty())
        .map(|(j, v)| (j, format!("{}{} {}", p.symbol, j + 1, limit_text(v))))
        .collect();
    let has_limit_row = shown.iter().any(|l| !l.is_empty());
    let legend_needs = LEGEND_TOP
        + LEGEND_ROW * (3.0 + f64::from(u8::from(has_limit_row)))
        + if off_lines.is_empty() {
            0.0
        } else {
            OFF_HEAD_ROWS + OFF_ROW * off_lines.len() as f64
        };
    let (_, h) = area.dim_in_pixel();
    let in_title = !off_lines.is_empty() && sc.px(legend_needs + 34.0) > h;
    let title = if in_title {
        let list: Vec<&str> = off_lines.iter().map(|(_, l)| l.as_str()).collect();
        format!("{} (limits off scale: {})", p.title, list.join(", "))
    } else {
        p.title.to_string()
    };
    let area = area.titled(&title, sc.font(19.0))?;
    let (w, _) = area.dim_in_pixel();
    let legend_w = sc.px(92.0);
    let (chart_area, legend_area) = area.split_horizontally(w.saturating_sub(legend_w));

    let (t0, t1) = match (p.t.first(), p.t.last()) {
        (Some(&a), Some(&b)) if b > a => (a, b),
        (Some(&a), Some(_)) => (a - 0.5, a + 0.5),
        _ => (0.0, 1.0),
    };
    let values = p
        .values
        .iter()
        .flat_map(|v| v.iter().copied())
        .chain(shown.iter().flatten().copied());
    let (y0, y1) = padded_range(values, 1.0);

    let mut chart = ChartBuilder::on(&chart_area)
        .margin_top(sc.px(4.0))
        .margin_right(sc.px(6.0))
        .x_label_area_size(sc.px(if p.x_desc { 46.0 } else { 26.0 }))
        .y_label_area_size(sc.px(86.0))
        .build_cartesian_2d(t0..t1, y0..y1)?;
    let y_desc = format!("{} [{}]", p.symbol, p.unit);
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(tick_count(pw, sc.px(100.0), 10))
        .y_labels(tick_count(ph, sc.px(45.0), 8))
        .label_style(sc.font(14.0))
        .axis_desc_style(sc.font(16.0))
        .light_line_style(BLACK.mix(0.04))
        .bold_line_style(BLACK.mix(0.12))
        .x_label_formatter(&|v| fmt_num(*v))
        .y_label_formatter(&|v| fmt_num(*v))
        .y_desc(y_desc);
    if p.x_desc {
        mesh.x_desc("t [s]");
    }
    mesh.draw()?;

    if p.values.is_empty() {
        draw_note(&chart_area, sc, "no samples")?;
    }
    let stroke = sc.line(2.0);
    for j in 0..3 {
        let color = JOINT_COLORS[j];
        let line = thin(
            p.t.iter()
                .zip(p.values)
                .map(|(&t, v)| chart.backend_coord(&(t, v[j]))),
        );
        pen.line(&line, &color, stroke)?;
        if p.values.len() == 1 {
            chart.draw_series(std::iter::once(Circle::new(
                (p.t[0], p.values[0][j]),
                sc.pxi(4.0),
                color.filled(),
            )))?;
        }
        for &y in &shown[j] {
            chart.draw_series(DashedLineSeries::new(
                [(t0, y), (t1, y)],
                sc.pxi(10.0),
                sc.pxi(6.0),
                color.mix(0.85).stroke_width(sc.px(1.5)),
            ))?;
        }
    }

    // The legend, beside the chart so it never hides data.
    let font = sc.font(16.0);
    let x0 = sc.pxi(8.0);
    let line_len = sc.pxi(26.0);
    let mut y = sc.pxi(LEGEND_TOP);
    let dy = sc.pxi(LEGEND_ROW);
    for (j, color) in JOINT_COLORS.iter().enumerate() {
        legend_area.draw(&PathElement::new(
            [(x0, y), (x0 + line_len, y)],
            color.stroke_width(sc.px(3.0)),
        ))?;
        legend_area.draw(&Text::new(
            format!("{}{}", p.symbol, j + 1),
            (x0 + line_len + sc.pxi(6.0), y - sc.pxi(8.0)),
            font.clone(),
        ))?;
        y += dy;
    }
    if has_limit_row {
        legend_area.draw(&DashedPathElement::new(
            [(x0, y), (x0 + line_len, y)],
            sc.pxi(6.0),
            sc.pxi(4.0),
            BLACK.mix(0.7).stroke_width(stroke),
        ))?;
        legend_area.draw(&Text::new(
            "limit",
            (x0 + line_len + sc.pxi(6.0), y - sc.pxi(8.0)),
            font.clone(),
        ))?;
        y += dy;
    }
    if !off_lines.is_empty() && !in_title {
        let small = sc.font(13.0);
        legend_area.draw(&Text::new(
            "limits off",
            (x0, y - sc.pxi(8.0)),
            small.clone(),
        ))?;
        y += sc.pxi(OFF_ROW);
        legend_area.draw(&Text::new("scale:", (x0, y - sc.pxi(8.0)), small.clone()))?;
        y += sc.pxi(OFF_HEAD_ROWS - OFF_ROW);
        for (j, line) in off_lines {
            legend_area.draw(&Text::new(
                line,
                (x0, y - sc.pxi(8.0)),
                small.color(&JOINT_COLORS[j]),
            ))?;
            y += sc.pxi(OFF_ROW);
        }
    }
    Ok(())
}

/// Splits the joints' limit lines into those drawn and those of joints with a limit
/// so far from the data (more than [`OFF_SCALE`] data half-spans from its middle)
/// that including it would squash the data. With no data or constant data every
/// limit is drawn.
fn split_limits(values: &[[f64; 3]], limits: &[Vec<f64>; 3]) -> ([Vec<f64>; 3], [Vec<f64>; 3]) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.iter().flatten() {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo);
    let mut shown: [Vec<f64>; 3] = Default::default();
    let mut off: [Vec<f64>; 3] = Default::default();
    for j in 0..3 {
        // A joint's limits go together, so a pair is never half drawn.
        let far = limits[j].iter().any(|v| (v - mid).abs() > OFF_SCALE * half);
        if half.is_finite() && half > 0.0 && far {
            off[j].clone_from(&limits[j]);
        } else {
            shown[j].clone_from(&limits[j]);
        }
    }
    (shown, off)
}

/// A limit line is drawn when within this many data half-spans of the data's middle.
const OFF_SCALE: f64 = 4.0;

/// `±v` for a symmetric pair, else the values joined by `/`.
fn limit_text(values: &[f64]) -> String {
    match values {
        [a, b] if *a == -*b => format!("±{}", fmt_num(a.abs())),
        _ => values
            .iter()
            .map(|v| fmt_num(*v))
            .collect::<Vec<_>>()
            .join("/"),
    }
}

fn draw_note<DB>(area: &DrawingArea<DB, Shift>, sc: Scale, text: &str) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    let grey = BLACK.mix(0.5);
    let style = sc
        .font(20.0)
        .color(&grey)
        .pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Center,
        ));
    area.draw(&Text::new(
        text.to_string(),
        ((w / 2) as i32, (h / 2) as i32),
        style,
    ))?;
    Ok(())
}

/// What the two path views draw: the path, the arm poses and their instants.
struct Scene<'a> {
    path: &'a [[f64; 3]],
    poses: Vec<(f64, ArmPose)>,
    /// Largest distance between the arm's tool point and the path, m.
    mismatch: f64,
}

impl<'a> Scene<'a> {
    fn new(data: &'a PlotData, arm: Option<&ArmGeometry>) -> Scene<'a> {
        let mut poses = Vec::new();
        let mut mismatch: f64 = 0.0;
        if let Some(arm) = arm
            && !data.is_empty()
        {
            for (p, q) in data.position.iter().zip(&data.theta) {
                let tool = arm.pose(*q).tool;
                mismatch = mismatch.max(dist(tool, *p));
            }
            let (t0, t1) = (data.t[0], data.t[data.len() - 1]);
            let n = ARM_INSTANTS.min(data.len());
            let mut last_index = None;
            for k in 0..n {
                let target = if n == 1 {
                    t0
                } else {
                    t0 + (t1 - t0) * k as f64 / (n - 1) as f64
                };
                let i = nearest_index(&data.t, target);
                if last_index != Some(i) {
                    poses.push((data.t[i], arm.pose(data.theta[i])));
                    last_index = Some(i);
                }
            }
        }
        Scene {
            path: &data.position,
            poses,
            mismatch,
        }
    }

    /// Every point either view must show.
    fn points(&self) -> impl Iterator<Item = [f64; 3]> + '_ {
        self.path.iter().copied().chain(
            self.poses
                .iter()
                .flat_map(|(_, p)| [p.base, p.elbow, p.wrist, p.tool]),
        )
    }

    /// The instants of the drawn poses, light to dark, a few per line.
    fn arm_instants_lines(&self) -> Vec<String> {
        let times: Vec<String> = self.poses.iter().map(|(t, _)| fmt_num(*t)).collect();
        let mut lines: Vec<String> = times.chunks(3).map(|c| c.join(", ")).collect();
        lines.push("(light → dark)".to_string());
        lines
    }

    /// Grey level of pose `k`: later poses darker.
    /// Opaque (the bitmap pen overdraws a line several times).
    fn pose_color(&self, k: usize) -> RGBColor {
        let a = match self.poses.len() {
            0 | 1 => 1.0,
            n => 0.3 + 0.7 * k as f64 / (n - 1) as f64,
        };
        let blend = |c: u8| (255.0 * (1.0 - a) + f64::from(c) * a).round() as u8;
        RGBColor(blend(ARM_COLOR.0), blend(ARM_COLOR.1), blend(ARM_COLOR.2))
    }
}

/// The vertices of a polyline (pixels) that are at least [`THIN_PX`] from the
/// previous kept one (always the first and the last): a line through thousands of
/// sub-pixel segments draws slowly and no better.
fn thin(points: impl Iterator<Item = (i32, i32)>) -> Vec<(i32, i32)> {
    let mut out: Vec<(i32, i32)> = Vec::new();
    let mut pending = None;
    for px in points {
        let keep = match out.last() {
            None => true,
            Some(last) => {
                let dx = i64::from(px.0 - last.0);
                let dy = i64::from(px.1 - last.1);
                dx * dx + dy * dy >= THIN_PX * THIN_PX
            }
        };
        if keep {
            out.push(px);
            pending = None;
        } else {
            pending = Some(px);
        }
    }
    if let Some(px) = pending {
        out.push(px);
    }
    out
}

/// Draws polylines given in absolute pixels on the root area.
struct Pen<'r, DB: DrawingBackend> {
    root: &'r DrawingArea<DB, Shift>,
    /// Bitmap output: plotters fills lines wider than 1 px as polygons with
    /// truncated vertices, which come out jagged; such a line is drawn instead as
    /// width × width anti-aliased 1 px lines offset by whole pixels.
    bitmap: bool,
}

impl<DB> Pen<'_, DB>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    fn line<C: Color>(&self, px: &[(i32, i32)], color: &C, width: u32) -> DrawResult {
        if px.len() < 2 {
            return Ok(());
        }
        if !self.bitmap || width <= 1 {
            self.root
                .draw(&PathElement::new(px.to_vec(), color.stroke_width(width)))?;
            return Ok(());
        }
        let w = width as i32;
        let lo = -(w - 1) / 2;
        let style = color.stroke_width(1);
        for dx in lo..lo + w {
            for dy in lo..lo + w {
                let shifted: Vec<(i32, i32)> = px.iter().map(|p| (p.0 + dx, p.1 + dy)).collect();
                self.root.draw(&PathElement::new(shifted, style))?;
            }
        }
        Ok(())
    }
}

/// Smallest distance between drawn polyline vertices, pixels.
const THIN_PX: i64 = 2;

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Index of the sample whose time is nearest `target` (`t` non-empty; any order).
fn nearest_index(t: &[f64], target: f64) -> usize {
    let mut best = 0;
    for (i, &ti) in t.iter().enumerate() {
        if (ti - target).abs() < (t[best] - target).abs() {
            best = i;
        }
    }
    best
}

fn path_3d<DB>(
    area: &DrawingArea<DB, Shift>,
    sc: Scale,
    pen: &Pen<'_, DB>,
    scene: &Scene<'_>,
) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    let area = area.titled("Tool path in 3D (m)", sc.font(19.0))?;
    let (legend_area, chart_area) = area.split_horizontally(sc.px(170.0));
    // Equal scales: every axis spans the same length around the centre.
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in scene.points() {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let (mid, half) = if lo[0].is_finite() {
        let span = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
        let half = if span > 1e-12 { 0.55 * span } else { 0.05 };
        (
            [
                0.5 * (lo[0] + hi[0]),
                0.5 * (lo[1] + hi[1]),
                0.5 * (lo[2] + hi[2]),
            ],
            half,
        )
    } else {
        ([0.0; 3], 0.5)
    };
    let range = |k: usize| (mid[k] - half)..(mid[k] + half);
    // plotters' 3D y axis is vertical: chart (X, Y, Z) = world (x, z, y).
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(sc.px(10.0))
        .build_cartesian_3d(range(0), range(2), range(1))?;
    chart.with_projection(|mut pb| {
        pb.yaw = 0.6;
        pb.pitch = 0.35;
        pb.scale = 0.85;
        pb.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(sc.font(13.0))
        .x_labels(5)
        .y_labels(5)
        .z_labels(5)
        .x_formatter(&|v| fmt_num(*v))
        .y_formatter(&|v| fmt_num(*v))
        .z_formatter(&|v| fmt_num(*v))
        .max_light_lines(2)
        .light_grid_style(BLACK.mix(0.05))
        .draw()?;
    let w = |p: [f64; 3]| (p[0], p[2], p[1]);

    // Axis names beside the edges that carry each axis's ticks (with this camera:
    // x along the floor's y-max edge, y along its x-max edge, z up the x-min, y-max
    // corner), outside the tick labels. Found by review: the names sat at the far
    // ends of the other axes' edges, "x" beside the y ticks.
    let name_style = sc.font(17.0).color(&BLACK);
    let ends = [
        ("x", [mid[0], mid[1] + half * 1.35, mid[2] - half]),
        ("y", [mid[0] + half * 1.35, mid[1], mid[2] - half]),
        ("z", [mid[0] - half, mid[1] + half, mid[2] + half * 1.12]),
    ];
    for (name, p) in ends {
        chart.draw_series(std::iter::once(Text::new(name, w(p), name_style.clone())))?;
    }

    let stroke = sc.line(2.0);
    // The path's shadow on the floor of the box, for depth.
    let floor = mid[2] - half;
    let shadow = thin(
        scene
            .path
            .iter()
            .map(|p| chart.as_coord_spec().translate(&w([p[0], p[1], floor]))),
    );
    pen.line(&shadow, &SHADOW_COLOR, 1)?;
    let line = thin(
        scene
            .path
            .iter()
            .map(|p| chart.as_coord_spec().translate(&w(*p))),
    );
    pen.line(&line, &PATH_COLOR, stroke)?;
    for (k, (_, pose)) in scene.poses.iter().enumerate() {
        let color = scene.pose_color(k);
        let arm = [pose.base, pose.elbow, pose.wrist, pose.tool]
            .map(|p| chart.as_coord_spec().translate(&w(p)));
        pen.line(&arm, &color, sc.line(3.0))?;
        chart.draw_series(
            [pose.elbow, pose.wrist]
                .into_iter()
                .map(|p| Circle::new(w(p), sc.pxi(3.5), color.filled())),
        )?;
    }
    if let Some(first) = scene.poses.first() {
        let b = first.1.base;
        // The yaw axis: vertical through the base.
        chart.draw_series(DashedLineSeries::new(
            [
                w([b[0], b[1], mid[2] - half]),
                w([b[0], b[1], mid[2] + half]),
            ],
            sc.pxi(8.0),
            sc.pxi(6.0),
            ARM_COLOR.mix(0.6).stroke_width(sc.px(1.5)),
        ))?;
        chart.draw_series(std::iter::once(Circle::new(
            w(b),
            sc.pxi(5.0),
            ARM_COLOR.filled(),
        )))?;
    }
    endpoint_markers_3d(&mut chart, sc, scene, w)?;

    // Legend and notes in a column left of the chart.
    let font = sc.font(15.0);
    let x0 = sc.pxi(10.0);
    let text_x = x0 + sc.pxi(30.0);
    let mut y = sc.pxi(10.0);
    let dy = sc.pxi(22.0);
    let line_len = sc.pxi(24.0);
    let mid_y = |y: i32| y + sc.pxi(8.0);
    legend_area.draw(&PathElement::new(
        [(x0, mid_y(y)), (x0 + line_len, mid_y(y))],
        PATH_COLOR.stroke_width(sc.px(3.0)),
    ))?;
    legend_area.draw(&Text::new("path", (text_x, y), font.clone()))?;
    y += dy;
    let r = sc.pxi(5.0);
    legend_area.draw(&Circle::new(
        (x0 + line_len / 2, mid_y(y)),
        r,
        START_COLOR.filled(),
    ))?;
    legend_area.draw(&Text::new("start", (text_x, y), font.clone()))?;
    y += dy;
    let c = (x0 + line_len / 2, mid_y(y));
    legend_area.draw(&Rectangle::new(
        [(c.0 - r, c.1 - r), (c.0 + r, c.1 + r)],
        END_COLOR.filled(),
    ))?;
    legend_area.draw(&Text::new("end", (text_x, y), font.clone()))?;
    y += dy;
    if !scene.poses.is_empty() {
        legend_area.draw(&Circle::new(
            (x0 + line_len / 2, mid_y(y)),
            r,
            ARM_COLOR.filled(),
        ))?;
        legend_area.draw(&Text::new("base", (text_x, y), font.clone()))?;
        y += dy;
        legend_area.draw(&PathElement::new(
            [(x0, mid_y(y)), (x0 + line_len, mid_y(y))],
            ARM_COLOR.stroke_width(sc.px(3.0)),
        ))?;
        legend_area.draw(&Text::new("arm at t [s]:", (text_x, y), font.clone()))?;
        y += dy;
        for line in scene.arm_instants_lines() {
            legend_area.draw(&Text::new(line, (text_x, y), font.clone()))?;
            y += dy;
        }
        if scene.mismatch > ARM_MISMATCH_TOLERANCE {
            y += dy / 2;
            let warn = font.color(&WARN_COLOR);
            for line in [
                "warning: the arm's".to_string(),
                "tool point is up to".to_string(),
                format!("{} mm off the path", fmt_num(scene.mismatch * 1e3)),
                "(wrong arm?)".to_string(),
            ] {
                legend_area.draw(&Text::new(line, (x0, y), warn.clone()))?;
                y += dy;
            }
        }
    }
    if scene.path.is_empty() {
        draw_note(&chart_area, sc, "no samples")?;
    }
    Ok(())
}

fn endpoint_markers_3d<DB, CT, F>(
    chart: &mut ChartContext<'_, DB, CT>,
    sc: Scale,
    scene: &Scene<'_>,
    w: F,
) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    CT: CoordTranslate<From = (f64, f64, f64)>,
    F: Fn([f64; 3]) -> (f64, f64, f64),
{
    if let (Some(&a), Some(&b)) = (scene.path.first(), scene.path.last()) {
        let r = sc.pxi(5.0);
        chart.draw_series(std::iter::once(Circle::new(w(a), r, START_COLOR.filled())))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at(w(b)) + Rectangle::new([(-r, -r), (r, r)], END_COLOR.filled()),
        ))?;
    }
    Ok(())
}

fn top_view<DB>(
    area: &DrawingArea<DB, Shift>,
    sc: Scale,
    pen: &Pen<'_, DB>,
    scene: &Scene<'_>,
) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    let area = area.titled("Top view, x–y (m)", sc.font(19.0))?;
    let (w, h) = area.dim_in_pixel();
    let margin = sc.px(8.0);
    let x_label = sc.px(44.0);
    let y_label = sc.px(70.0);
    let pw = f64::from(w.saturating_sub(2 * margin + y_label).max(10));
    let ph = f64::from(h.saturating_sub(2 * margin + x_label).max(10));
    let (x0, x1) = padded_range(scene.points().map(|p| p[0]), 0.05);
    let (y0, y1) = padded_range(scene.points().map(|p| p[1]), 0.05);
    // Equal scales: metres per pixel the same on both axes.
    let mpp = ((x1 - x0) / pw).max((y1 - y0) / ph);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (hx, hy) = (0.5 * mpp * pw, 0.5 * mpp * ph);
    let mut chart = ChartBuilder::on(&area)
        .margin(margin)
        .x_label_area_size(x_label)
        .y_label_area_size(y_label)
        .build_cartesian_2d((cx - hx)..(cx + hx), (cy - hy)..(cy + hy))?;
    chart
        .configure_mesh()
        .x_labels(tick_count(pw as u32, sc.px(90.0), 8))
        .y_labels(tick_count(ph as u32, sc.px(45.0), 8))
        .label_style(sc.font(14.0))
        .axis_desc_style(sc.font(16.0))
        .light_line_style(BLACK.mix(0.04))
        .bold_line_style(BLACK.mix(0.12))
        .x_label_formatter(&|v| fmt_num(*v))
        .y_label_formatter(&|v| fmt_num(*v))
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()?;
    let xy = |p: [f64; 3]| (p[0], p[1]);
    let line = thin(scene.path.iter().map(|p| chart.backend_coord(&xy(*p))));
    pen.line(&line, &PATH_COLOR, sc.line(2.0))?;
    for (k, (_, pose)) in scene.poses.iter().enumerate() {
        let color = scene.pose_color(k);
        let arm =
            [pose.base, pose.elbow, pose.wrist, pose.tool].map(|p| chart.backend_coord(&xy(p)));
        pen.line(&arm, &color, sc.line(3.0))?;
        chart.draw_series(
            [pose.elbow, pose.wrist]
                .into_iter()
                .map(|p| Circle::new(xy(p), sc.pxi(3.5), color.filled())),
        )?;
    }
    if let Some((_, pose)) = scene.poses.first() {
        chart.draw_series(std::iter::once(Circle::new(
            xy(pose.base),
            sc.pxi(5.0),
            ARM_COLOR.filled(),
        )))?;
    }
    if let (Some(&a), Some(&b)) = (scene.path.first(), scene.path.last()) {
        let r = sc.pxi(5.0);
        chart.draw_series(std::iter::once(Circle::new(xy(a), r, START_COLOR.filled())))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at(xy(b)) + Rectangle::new([(-r, -r), (r, r)], END_COLOR.filled()),
        ))?;
    }
    if scene.path.is_empty() {
        draw_note(&area, sc, "no samples")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padded_range_is_never_empty() {
        let (a, b) = padded_range([2.0, 2.0].into_iter(), 1.0);
        assert!(a < 2.0 && b > 2.0 && (b - a - 2.0).abs() < 1e-12);
        let (a, b) = padded_range(std::iter::empty(), 1.0);
        assert_eq!((a, b), (-1.0, 1.0));
        let (a, b) = padded_range([0.0, 1.0].into_iter(), 1.0);
        assert!(a < 0.0 && b > 1.0);
    }

    #[test]
    fn far_limits_are_listed_not_drawn() {
        let values = [[-1.0, 0.5, 2.0], [0.0, 1.0, -2.0]];
        // Data in [-2, 2]: middle 0, half-span 2, so lines up to 8 away are drawn.
        let limits = [vec![-3.0, 3.0], vec![-40.0, 40.0], vec![-1.0, 8.5]];
        let (shown, off) = split_limits(&values, &limits);
        assert_eq!(shown, [vec![-3.0, 3.0], vec![], vec![]]);
        assert_eq!(off, [vec![], vec![-40.0, 40.0], vec![-1.0, 8.5]]);
        assert_eq!(limit_text(&off[1]), "±40");
        assert_eq!(limit_text(&[-2.5, 1.0]), "-2.5/1");
        // Constant data: every limit is drawn.
        let (shown, off) = split_limits(&[[0.0; 3]], &limits);
        assert_eq!(shown, limits);
        assert!(off.iter().all(Vec::is_empty));
    }

    #[test]
    fn fmt_num_is_short() {
        assert_eq!(fmt_num(0.30000000000000004), "0.3");
        assert_eq!(fmt_num(12.5), "12.5");
        assert_eq!(fmt_num(-0.0125), "-0.0125");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(-5.551e-17), "0");
        assert_eq!(fmt_num(1234.0), "1234");
    }

    #[test]
    fn nearest_index_picks_the_closest_time() {
        let t = [0.0, 0.1, 0.2, 0.3];
        assert_eq!(nearest_index(&t, 0.16), 2);
        assert_eq!(nearest_index(&t, -5.0), 0);
        assert_eq!(nearest_index(&t, 5.0), 3);
    }

    #[test]
    fn format_follows_the_extension() {
        assert_eq!(
            PlotFormat::from_path(Path::new("a.PNG")).unwrap(),
            PlotFormat::Png
        );
        assert_eq!(
            PlotFormat::from_path(Path::new("a.svg")).unwrap(),
            PlotFormat::Svg
        );
        let e = PlotFormat::from_path(Path::new("a.jpg"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(".png") && e.contains(".svg") && e.contains("jpg"),
            "{e}"
        );
        assert!(PlotFormat::from_path(Path::new("noext")).is_err());
    }
}
