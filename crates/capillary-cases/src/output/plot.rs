//! Figures of a run and a sweep, each written as PNG and SVG from the same drawing code.
//!
//! | figure | content |
//! | --- | --- |
//! | [`TimeSeriesFigure`] (`timeseries.png/.svg`) | `δp`, `r/H`, `N_L/N_L,0` against `t·u_max/H`, with the study's reported values ([`study::STUDY_VALUES`]) and the Cell Alone baseline where they apply |
//! | [`ShapesFigure`] (`shapes.png/.svg`) | one zoomed, equal-aspect panel of the body outlines coloured by time, axes in `x/H`, `y/H`, walls where in view |
//! | [`OverviewFigure`] (`overview_<observable>.png/.svg`) | one summary number across the cases of a sweep |
//! | [`PanelsFigure`] (`panels_<cell>_cell_<shape>_particles.png/.svg`) | the study's Fig. 4-style multi-case panels of a sweep: `δp` and `N_L/N_L,0` for the cases of one cell shape, one curve per particle thickness, fixed / rigid / soft side by side |
//!
//! Labels use one subscript style throughout: ASCII underscores (`u_max`, `N_L,0`, `P_0`), units in brackets
//! (`[–]` for dimensionless groups). Every figure implements [`Figure`], whose `draw` is generic over the plotters
//! backend; [`render_png`] draws it into an RGB buffer and encodes it with [`encode_png`] (the one place PNG bytes
//! are made), [`render_svg`] into an SVG string. Text uses the vendored DejaVu Sans (`assets/`, registered once as
//! `sans-serif` for the bitmap backend; the SVG names the family `sans-serif`), so no system fonts are needed.
//! [`redraw()`] redraws every figure of a run or sweep directory from its files (`capillary plot DIR`).
//! Everything plotters-specific stays in this module and its submodules.

pub mod redraw;
pub mod study;

pub use redraw::{FigureFiles, redraw};

use super::atomic::write_atomic;
use crate::error::CasesError;
use crate::observables::{Pt2, Sample, TimeSeries};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use study::{Mark, Observable, StudyValue};

/// DejaVu Sans (bundled in `assets/` with its licence, `LICENSE-DejaVu.txt`), for other figure writers too.
pub static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static FONT_OK: OnceLock<bool> = OnceLock::new();

fn ensure_font() -> Result<(), CasesError> {
    let ok = *FONT_OK.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(CasesError::Output {
            what: "font".into(),
            message: "vendored DejaVuSans.ttf could not be registered".into(),
        })
    }
}

fn draw_err(e: impl std::fmt::Display) -> CasesError {
    CasesError::Output {
        what: "figure".into(),
        message: e.to_string(),
    }
}

/// Encodes an RGB8 buffer as PNG bytes.
///
/// # Errors
/// [`CasesError::Output`] if encoding fails or the buffer size is not `3·w·h`.
pub fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, CasesError> {
    if rgb.len() != 3 * w as usize * h as usize {
        return Err(draw_err(format!(
            "buffer of {} bytes for {w}×{h} RGB",
            rgb.len()
        )));
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(draw_err)?;
        wr.write_image_data(rgb).map_err(draw_err)?;
    }
    Ok(out)
}

/// Writes PNG bytes atomically.
///
/// # Errors
/// [`CasesError::Io`].
pub fn write_png(path: &Path, bytes: &[u8]) -> Result<(), CasesError> {
    write_atomic(path, bytes)
}

/// A figure drawn once for every backend.
pub trait Figure {
    /// Size in pixels (PNG) or SVG user units.
    fn size(&self) -> (u32, u32);
    /// Draws the figure on `root` (already filled white).
    ///
    /// # Errors
    /// [`CasesError::Output`] on drawing failures.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), CasesError>;
}

/// Renders a figure as PNG bytes.
///
/// # Errors
/// [`CasesError::Output`] on drawing or encoding failures.
pub fn render_png<F: Figure>(fig: &F) -> Result<Vec<u8>, CasesError> {
    ensure_font()?;
    let (w, h) = fig.size();
    let mut buf = vec![255u8; 3 * w as usize * h as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        fig.draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    encode_png(&buf, w, h)
}

/// Renders a figure as SVG text.
///
/// # Errors
/// [`CasesError::Output`] on drawing failures.
pub fn render_svg<F: Figure>(fig: &F) -> Result<String, CasesError> {
    ensure_font()?;
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, fig.size()).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        fig.draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    Ok(s)
}

/// Writes `<dir>/<stem>.png` and `<dir>/<stem>.svg` atomically, each carrying the provenance (PNG `tEXt` chunks,
/// an SVG comment) of the run in `dir` (its `provenance.json`) or, without one, of this build; returns both paths.
///
/// # Errors
/// [`CasesError::Output`] or [`CasesError::Io`].
pub fn write_figure<F: Figure>(
    dir: &Path,
    stem: &str,
    fig: &F,
) -> Result<Vec<PathBuf>, CasesError> {
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    // provenance: the run's (its provenance.json) in a run directory, this build's elsewhere (a sweep root)
    let prov = std::fs::read_to_string(dir.join(crate::output::PROVENANCE_FILE))
        .ok()
        .and_then(|t| serde_json::from_str::<crate::provenance::Provenance>(&t).ok())
        .unwrap_or_else(crate::provenance::Provenance::of_build);
    write_png(
        &png,
        &crate::output::png_with_provenance(&render_png(fig)?, Some(&prov))?,
    )?;
    let mut text = render_svg(fig)?;
    let comment = format!("<!-- {} -->\n", prov.line().replace("--", "- -"));
    let at = text.find("<svg").unwrap_or(0);
    text.insert_str(at, &comment);
    write_atomic(&svg, text.as_bytes())?;
    Ok(vec![png, svg])
}

// ---------------------------------------------------------------------------------------------------------------
// shared style

/// Colour of the run's `δp` curve.
pub const DELTA_P_COLOR: RGBColor = RGBColor(200, 30, 30);
/// Colour of the run's `r/H` curve.
pub const R_COLOR: RGBColor = RGBColor(30, 90, 200);
/// Colour of the run's `N_L/N_L,0` curve.
pub const N_L_COLOR: RGBColor = RGBColor(20, 140, 60);
/// Colour of the Cell Alone baseline (dashed).
pub const BASELINE_COLOR: RGBColor = RGBColor(90, 90, 90);
/// Colour of the study's reference marks.
pub const STUDY_COLOR: RGBColor = RGBColor(0, 0, 0);
/// Curve colours of a multi-case panel, one per particle thickness (in order of thickness).
pub const CASE_COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];
const GREY_TEXT: RGBColor = RGBColor(90, 90, 90);
const WALL_FILL: RGBColor = RGBColor(215, 215, 215);
const WALL_LINE: RGBColor = RGBColor(60, 60, 60);

/// Axis label of the advective time.
pub const T_LABEL: &str = "t·u_max/H [–]";
/// Axis label of the cell perimeter change.
pub const DELTA_P_LABEL: &str = "δp = (P − P_0)/P_0 [–]";
/// Axis label of the cell–particle distance.
pub const R_LABEL: &str = "r/H [–]";
/// Axis label of the bond fraction.
pub const N_L_LABEL: &str = "N_L/N_L,0 [–]";

const FAMILY: &str = "sans-serif";

/// Viridis colour ramp at `s ∈ [0, 1]` (piecewise linear through nine samples of matplotlib's viridis).
pub fn ramp(s: f64) -> RGBColor {
    const V: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let s = if s.is_finite() {
        s.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = s * (V.len() - 1) as f64;
    let k = (x.floor() as usize).min(V.len() - 2);
    let f = x - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    RGBColor(
        mix(V[k].0, V[k + 1].0),
        mix(V[k].1, V[k + 1].1),
        mix(V[k].2, V[k + 1].2),
    )
}

/// Draws a title band (title centred, 22 px) and a footnote line (12 px, grey) and returns the area between.
fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    footnote: &str,
) -> Result<DrawingArea<DB, Shift>, CasesError> {
    let (w, h) = root.dim_in_pixel();
    let (top, rest) = root.split_vertically(48);
    top.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, 26),
        TextStyle::from((FAMILY, 22).into_font()).pos(Pos::new(HPos::Center, VPos::Center)),
    ))
    .map_err(draw_err)?;
    let (body, foot) = rest.split_vertically(h.saturating_sub(48 + 24));
    if !footnote.is_empty() {
        foot.draw(&Text::new(
            footnote.to_string(),
            (12, 5),
            (FAMILY, 12).into_font().color(&GREY_TEXT),
        ))
        .map_err(draw_err)?;
    }
    Ok(body)
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Key {
    /// A solid line.
    Line(RGBColor),
    /// A solid line of a given width.
    LineW(RGBColor, u32),
    /// No sample (a note).
    Note,
    /// A dashed line (the Cell Alone baseline).
    Dashed(RGBColor),
    /// A dotted line (a reported level).
    Dotted(RGBColor),
    /// A diamond marker (a reported value at a time).
    Diamond(RGBColor),
}

/// Word-wraps `text` at `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for word in text.split(' ') {
        if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut cur));
        }
        if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(word);
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

fn diamond<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    r: i32,
    c: RGBColor,
) -> Result<(), CasesError> {
    area.draw(&Polygon::new(
        vec![(x, y - r), (x + r, y), (x, y + r), (x - r, y)],
        c.filled(),
    ))
    .map_err(draw_err)
}

/// Draws legend entries top-down in `area`, starting `y0` px from its top; wraps at `wrap_at` characters.
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    y0: i32,
    entries: &[(Key, String)],
    wrap_at: usize,
) -> Result<(), CasesError> {
    let mut y = y0;
    for (key, text) in entries {
        let yc = y + 8;
        match *key {
            Key::Line(c) => area
                .draw(&PathElement::new(
                    vec![(6, yc), (40, yc)],
                    c.stroke_width(3),
                ))
                .map_err(draw_err)?,
            Key::LineW(c, w) => area
                .draw(&PathElement::new(
                    vec![(6, yc), (40, yc)],
                    c.stroke_width(w),
                ))
                .map_err(draw_err)?,
            Key::Note => {}
            Key::Dashed(c) => {
                for x in [6, 20, 34] {
                    area.draw(&PathElement::new(
                        vec![(x, yc), (x + 8, yc)],
                        c.stroke_width(2),
                    ))
                    .map_err(draw_err)?;
                }
            }
            Key::Dotted(c) => {
                for x in (6..40).step_by(6) {
                    area.draw(&PathElement::new(
                        vec![(x, yc), (x + 2, yc)],
                        c.stroke_width(2),
                    ))
                    .map_err(draw_err)?;
                }
            }
            Key::Diamond(c) => diamond(area, (23, yc), 6, c)?,
        }
        let lines = wrap(text, wrap_at);
        for (k, line) in lines.iter().enumerate() {
            area.draw(&Text::new(
                line.clone(),
                (48, y + 17 * k as i32),
                (FAMILY, 14).into_font(),
            ))
            .map_err(draw_err)?;
        }
        y += 24 + 17 * lines.len().saturating_sub(1) as i32;
    }
    Ok(())
}

/// Range `[lo, hi]` of finite values with 6 % padding (a degenerate range is widened).
fn padded(vals: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = vals
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi {
        return None;
    }
    let (lo, hi) = if hi - lo < 1e-12 {
        let d = 0.5 * lo.abs().max(1e-3);
        (lo - d, hi + d)
    } else {
        (lo, hi)
    };
    let pad = 0.06 * (hi - lo);
    Some((lo - pad, hi + pad))
}

/// Points `(t·u_max/H, value)` of one observable.
fn points(ts: &TimeSeries, get: fn(&Sample) -> Option<f64>) -> Vec<(f64, f64)> {
    ts.samples
        .iter()
        .filter_map(|s| get(s).filter(|v| v.is_finite()).map(|v| (s.t_star, v)))
        .collect()
}

/// One observable of the time series: getter, axis label, curve colour, the study's observable.
type Panel = (
    fn(&Sample) -> Option<f64>,
    &'static str,
    RGBColor,
    Option<Observable>,
);

const PANELS: [Panel; 3] = [
    (
        |s| s.delta_p,
        DELTA_P_LABEL,
        DELTA_P_COLOR,
        Some(Observable::DeltaP),
    ),
    (|s| s.r_over_h, R_LABEL, R_COLOR, None),
    (
        |s| s.n_l,
        N_L_LABEL,
        N_L_COLOR,
        Some(Observable::BondFraction),
    ),
];

/// Whether a study mark lies inside the time axis `[0, t_max]`.
fn mark_in_view(v: &StudyValue, t_max: f64) -> bool {
    match v.mark {
        Mark::At { t_star } => t_star <= t_max * (1.0 + 1e-9),
        Mark::Level => true,
    }
}

/// Draws the Cell Alone baseline `b` (dashed, [`BASELINE_COLOR`]) up to `t_max`.
fn draw_baseline<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    b: &[(f64, f64)],
    t_max: f64,
) -> Result<(), CasesError> {
    chart
        .draw_series(DashedLineSeries::new(
            b.iter().copied().filter(|p| p.0 <= t_max),
            10,
            6,
            BASELINE_COLOR.stroke_width(2),
        ))
        .map_err(draw_err)?;
    Ok(())
}

/// Draws the curves, the baseline and the study marks of one panel on a built chart.
fn draw_marks<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    marks: &[&StudyValue],
    t_max: f64,
) -> Result<(), CasesError> {
    for v in marks {
        match v.mark {
            Mark::Level => {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(0.0, v.value), (t_max, v.value)],
                        2,
                        5,
                        STUDY_COLOR.stroke_width(2),
                    ))
                    .map_err(draw_err)?;
            }
            Mark::At { t_star } if mark_in_view(v, t_max) => {
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at((t_star, v.value))
                            + Polygon::new(
                                vec![(0, -7), (7, 0), (0, 7), (-7, 0)],
                                STUDY_COLOR.filled(),
                            ),
                    ))
                    .map_err(draw_err)?;
            }
            Mark::At { .. } => {}
        }
    }
    Ok(())
}

fn mark_key(v: &StudyValue, t_max: f64) -> (Key, String) {
    match v.mark {
        Mark::Level => (Key::Dotted(STUDY_COLOR), v.label.to_string()),
        Mark::At { .. } if mark_in_view(v, t_max) => {
            (Key::Diamond(STUDY_COLOR), v.label.to_string())
        }
        Mark::At { .. } => (
            Key::Diamond(STUDY_COLOR),
            format!("{} (beyond the time axis)", v.label),
        ),
    }
}

// ---------------------------------------------------------------------------------------------------------------
// time series

/// The time series of one run: `δp`, `r/H` and `N_L/N_L,0` against `t·u_max/H`, one panel per observable the run
/// has, with a legend column: the run, the Cell Alone baseline (dashed) and the study's reported values.
#[derive(Debug, Clone)]
pub struct TimeSeriesFigure<'a> {
    /// Title in words ([`study::scene_title`]).
    pub title: String,
    /// Small grey line under the figure (case name, resolution).
    pub footnote: String,
    /// The run's samples.
    pub series: &'a TimeSeries,
    /// Cell Alone case of the same cell shape (drawn dashed on the `δp` panel), with its legend text.
    pub baseline: Option<(&'a TimeSeries, String)>,
    /// The study's reported values that apply ([`study::values_for`]).
    pub study: Vec<&'static StudyValue>,
    /// End of the time axis (the run's `run.t_end`; the last sample's time if later).
    pub t_end: f64,
}

const TS_W: u32 = 1300;
const TS_LEGEND_W: u32 = 390;
const TS_PANEL_H: u32 = 290;

impl TimeSeriesFigure<'_> {
    fn panels(&self) -> Vec<&'static Panel> {
        PANELS
            .iter()
            .filter(|p| self.series.samples.iter().any(|s| p.0(s).is_some()))
            .collect()
    }

    fn t_max(&self) -> f64 {
        let last = self.series.samples.last().map_or(0.0, |s| s.t_star);
        self.t_end.max(last).max(1e-9)
    }
}

impl Figure for TimeSeriesFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let n = self.panels().len().max(1) as u32;
        (TS_W, 48 + 24 + 30 + n * TS_PANEL_H)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), CasesError> {
        let body = frame(root, &self.title, &self.footnote)?;
        let (charts, keys) = body.split_horizontally(TS_W - TS_LEGEND_W);
        let panels = self.panels();
        if panels.is_empty() {
            charts
                .draw(&Text::new(
                    "no observables recorded (a scene without bodies)",
                    (80, 80),
                    (FAMILY, 18).into_font(),
                ))
                .map_err(draw_err)?;
            return Ok(());
        }
        let t_max = self.t_max();
        let n = panels.len();
        let mut breaks = Vec::new();
        for k in 1..n {
            breaks.push((k as u32 * TS_PANEL_H) as i32);
        }
        let areas = charts.split_by_breakpoints::<i32, i32, _, _>([] as [i32; 0], breaks.clone());
        let key_areas = keys.split_by_breakpoints::<i32, i32, _, _>([] as [i32; 0], breaks);
        for (k, ((area, key_area), panel)) in areas.iter().zip(&key_areas).zip(&panels).enumerate()
        {
            let (get, label, color, obs) = **panel;
            let last = k + 1 == n;
            let pts = points(self.series, get);
            let base = match (&self.baseline, obs) {
                (Some((b, l)), Some(Observable::DeltaP)) => Some((points(b, get), l.clone())),
                _ => None,
            };
            let marks: Vec<&StudyValue> = self
                .study
                .iter()
                .copied()
                .filter(|v| Some(v.observable) == obs)
                .collect();
            let mut ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
            if let Some((b, _)) = &base {
                ys.extend(b.iter().filter(|p| p.0 <= t_max).map(|p| p.1));
            }
            ys.extend(
                marks
                    .iter()
                    .filter(|v| mark_in_view(v, t_max))
                    .map(|v| v.value),
            );
            match obs {
                Some(Observable::DeltaP) => ys.push(0.0),
                Some(Observable::BondFraction) => ys.extend([0.0, 1.0]),
                None => {}
            }
            let (lo, hi) = padded(ys).unwrap_or((0.0, 1.0));
            let mut chart = ChartBuilder::on(area)
                .margin_top(12)
                .margin_left(10)
                .margin_right(25)
                .margin_bottom(if last { 4 } else { 8 })
                .x_label_area_size(if last { 52 } else { 30 })
                .y_label_area_size(95)
                .build_cartesian_2d(0.0..t_max, lo..hi)
                .map_err(draw_err)?;
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(label)
                .label_style((FAMILY, 15))
                .axis_desc_style((FAMILY, 17))
                .light_line_style(RGBColor(238, 238, 238))
                .bold_line_style(RGBColor(215, 215, 215));
            if last {
                mesh.x_desc(T_LABEL);
            }
            mesh.draw().map_err(draw_err)?;
            if let Some((b, _)) = &base {
                draw_baseline(&mut chart, b, t_max)?;
            }
            draw_marks(&mut chart, &marks, t_max)?;
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(draw_err)?;
            let mut entries = vec![(Key::Line(color), "this run".to_string())];
            if let Some((_, l)) = &base {
                entries.push((Key::Dashed(BASELINE_COLOR), l.clone()));
            }
            entries.extend(marks.iter().map(|v| mark_key(v, t_max)));
            if entries.len() > 1 {
                legend(key_area, 18, &entries, 36)?;
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------------------------
// shapes

/// One snapshot of body outlines (coordinates in units of `H`).
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeSnapshot {
    /// Advective time of the snapshot.
    pub t_star: f64,
    /// Closed outlines (cell, particle, …) in units of H.
    pub outlines: Vec<Vec<Pt2>>,
}

/// The body outlines of a run in one zoomed panel, coloured by time (viridis, with a labelled colour bar of
/// `t·u_max/H`): axes `x/H`, `y/H` at equal aspect, the view cropped to the bodies' extent plus a margin of
/// [`ShapesFigure::MARGIN`] and to the channel, the walls (`y = 0`, `y = 1`) drawn where in view.
#[derive(Debug, Clone)]
pub struct ShapesFigure<'a> {
    /// Title in words.
    pub title: String,
    /// Small grey line under the figure.
    pub footnote: String,
    /// Snapshots in time order.
    pub snaps: &'a [ShapeSnapshot],
    /// Body names in outline order (`["cell", "particle"]`); the first body is drawn thicker.
    pub bodies: Vec<String>,
    /// Channel length `L/H` (crops the view).
    pub length_ratio: f64,
    /// End of the colour scale (`run.t_end`; the last snapshot's time if later).
    pub t_end: f64,
}

/// View of the shapes panel: `(x0, x1, y0, y1)` in units of `H` and the plot size in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ShapeView {
    x: (f64, f64),
    y: (f64, f64),
    px: (u32, u32),
}

impl ShapesFigure<'_> {
    /// Margin around the bodies' extent \[H\].
    pub const MARGIN: f64 = 0.12;
    const MAX_W: f64 = 1100.0;
    const MAX_H: f64 = 560.0;
    const Y_AXIS: u32 = 80;
    const X_AXIS: u32 = 60;
    const PAD: u32 = 25;
    const BAR_H: u32 = 125;

    fn view(&self) -> ShapeView {
        let pts = self.snaps.iter().flat_map(|s| s.outlines.iter().flatten());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for p in pts.filter(|p| p.x.is_finite() && p.y.is_finite()) {
            x0 = x0.min(p.x);
            x1 = x1.max(p.x);
            y0 = y0.min(p.y);
            y1 = y1.max(p.y);
        }
        if x0 > x1 {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        let m = Self::MARGIN;
        let l = if self.length_ratio > 0.0 {
            self.length_ratio
        } else {
            x1 + m
        };
        let (x0, x1) = ((x0 - m).max(0.0), (x1 + m).min(l));
        // the walls stay in view with a sliver of wall when the bodies come within the margin of them
        let (y0, y1) = ((y0 - m).max(-0.04), (y1 + m).min(1.04));
        let (xr, yr) = ((x1 - x0).max(1e-6), (y1 - y0).max(1e-6));
        let s = (Self::MAX_W / xr).min(Self::MAX_H / yr);
        ShapeView {
            x: (x0, x1),
            y: (y0, y1),
            px: ((s * xr).round() as u32, (s * yr).round() as u32),
        }
    }

    fn t_max(&self) -> f64 {
        let last = self.snaps.last().map_or(0.0, |s| s.t_star);
        self.t_end.max(last).max(1e-9)
    }

    fn chart_w(&self) -> u32 {
        self.view().px.0 + Self::Y_AXIS + 2 * Self::PAD
    }
}

impl Figure for ShapesFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let v = self.view();
        let w = self.chart_w().max(1000);
        (
            w,
            48 + 24 + v.px.1 + Self::X_AXIS + 2 * Self::PAD + Self::BAR_H,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), CasesError> {
        let body = frame(root, &self.title, &self.footnote)?;
        let v = self.view();
        let (w, _) = body.dim_in_pixel();
        let cw = self.chart_w();
        let left = (w.saturating_sub(cw) / 2) as i32;
        let (chart_area, bar_area) = body.split_vertically(v.px.1 + Self::X_AXIS + 2 * Self::PAD);
        let chart_area = chart_area.margin(0, 0, left, w as i32 - left - cw as i32);
        let mut chart = ChartBuilder::on(&chart_area)
            .margin(Self::PAD)
            .x_label_area_size(Self::X_AXIS)
            .y_label_area_size(Self::Y_AXIS)
            .build_cartesian_2d(v.x.0..v.x.1, v.y.0..v.y.1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("x/H [–]")
            .y_desc("y/H [–]")
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 17))
            .light_line_style(RGBColor(245, 245, 245))
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()
            .map_err(draw_err)?;
        // walls where in view: the solid outside shaded, the wall line dark
        for (wall, outside) in [(0.0, v.y.0), (1.0, v.y.1)] {
            if (v.y.0..=v.y.1).contains(&wall) {
                if (outside - wall).abs() > 1e-9 {
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(v.x.0, wall), (v.x.1, outside)],
                            WALL_FILL.filled(),
                        )))
                        .map_err(draw_err)?;
                }
                chart
                    .draw_series(LineSeries::new(
                        [(v.x.0, wall), (v.x.1, wall)],
                        WALL_LINE.stroke_width(3),
                    ))
                    .map_err(draw_err)?;
            }
        }
        let t_max = self.t_max();
        for snap in self.snaps {
            let c = ramp(snap.t_star / t_max);
            for (k, o) in snap.outlines.iter().enumerate() {
                let mut pts: Vec<(f64, f64)> = o.iter().map(|p| (p.x, p.y)).collect();
                if let Some(&first) = pts.first() {
                    pts.push(first);
                }
                let width = if k == 0 { 3 } else { 1 };
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(width)))
                    .map_err(draw_err)?;
            }
        }
        // colour bar under the panel, aligned with its left edge
        let (bw, _) = bar_area.dim_in_pixel();
        let bar_w = (v.px.0 + Self::Y_AXIS + 2 * Self::PAD)
            .clamp(500, 700)
            .min(bw);
        let (bar, keys) = bar_area.split_horizontally(left as u32 + bar_w);
        let bar = bar.margin(0, 0, left, 0);
        let mut cb = ChartBuilder::on(&bar)
            .margin_left(Self::PAD)
            .margin_right(Self::PAD)
            .margin_top(10)
            .margin_bottom(8)
            .x_label_area_size(62)
            .y_label_area_size(Self::Y_AXIS)
            .build_cartesian_2d(0.0..t_max, 0.0..1.0)
            .map_err(draw_err)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_y_axis()
            .x_desc(format!("outline colour: {T_LABEL}"))
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 16))
            .draw()
            .map_err(draw_err)?;
        let n = 120;
        cb.draw_series((0..n).map(|k| {
            let a = t_max * k as f64 / n as f64;
            let b = t_max * (k + 1) as f64 / n as f64;
            Rectangle::new([(a, 0.0), (b, 1.0)], ramp((a + b) / (2.0 * t_max)).filled())
        }))
        .map_err(draw_err)?;
        // ticks at the snapshot times
        cb.draw_series(self.snaps.iter().map(|s| {
            PathElement::new(
                vec![(s.t_star, 0.0), (s.t_star, 0.35)],
                WHITE.stroke_width(2),
            )
        }))
        .map_err(draw_err)?;
        let mut entries: Vec<(Key, String)> = Vec::new();
        let grey = RGBColor(110, 110, 110);
        for (k, b) in self.bodies.iter().enumerate() {
            let what = if k == 0 && self.bodies.len() > 1 {
                format!("{b} (thick outline)")
            } else if self.bodies.len() > 1 {
                format!("{b} (thin outline)")
            } else {
                b.clone()
            };
            entries.push((Key::LineW(grey, if k == 0 { 3 } else { 1 }), what));
        }
        entries.push((
            Key::LineW(WALL_LINE, 3),
            "channel wall, solid shaded".to_string(),
        ));
        entries.push((
            Key::Note,
            format!(
                "{} snapshots: white ticks on the colour bar",
                self.snaps.len()
            ),
        ));
        legend(&keys.margin(0, 0, 20, 0), 12, &entries, 46)
    }
}

// ---------------------------------------------------------------------------------------------------------------
// sweep overview

/// One bar of a sweep overview: case name and value (`None`: no value, e.g. the case failed or never detached).
pub type OverviewBar = (String, Option<f64>);

/// Horizontal bar chart of one observable across the cases of a sweep (one bar per case, labelled by case name;
/// cases without a value are listed with "–" and the reason in `missing`).
#[derive(Debug, Clone)]
pub struct OverviewFigure<'a> {
    /// Title in words.
    pub title: String,
    /// Axis label with units.
    pub value_label: String,
    /// Bars in case order.
    pub bars: &'a [OverviewBar],
    /// What a missing value means.
    pub missing: String,
}

const ROW: u32 = 22;

impl Figure for OverviewFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (
            1200,
            48 + 24 + 20 + 70 + ROW * self.bars.len().max(1) as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), CasesError> {
        let body = frame(root, &self.title, "")?;
        let (labels, plot) = body.split_horizontally(520);
        let hi = self
            .bars
            .iter()
            .filter_map(|b| b.1)
            .filter(|v| v.is_finite())
            .fold(0.0f64, |a, v| a.max(v.abs()))
            .max(1e-12);
        let n = self.bars.len().max(1);
        let top = 10u32;
        let xa = 60u32;
        let mut chart = ChartBuilder::on(&plot)
            .margin_top(top)
            .margin_bottom(10)
            .margin_right(30)
            .x_label_area_size(xa)
            .y_label_area_size(5)
            .build_cartesian_2d(0.0..1.1 * hi, 0.0..n as f64)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .disable_y_axis()
            .x_desc(self.value_label.as_str())
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 16))
            .draw()
            .map_err(draw_err)?;
        let color = RGBColor(30, 90, 200);
        chart
            .draw_series(self.bars.iter().enumerate().filter_map(|(k, (_, v))| {
                let y = (n - 1 - k) as f64;
                v.filter(|v| v.is_finite())
                    .map(|v| Rectangle::new([(0.0, y + 0.15), (v.abs(), y + 0.85)], color.filled()))
            }))
            .map_err(draw_err)?;
        let (_, ph) = plot.dim_in_pixel();
        let usable = ph.saturating_sub(top + 10 + xa) as f64;
        for (k, (name, v)) in self.bars.iter().enumerate() {
            let yc = top as f64 + usable * (k as f64 + 0.5) / n as f64;
            let text = match v {
                Some(x) => format!("{name}  {x:.4}"),
                None => format!("{name}  – ({})", self.missing),
            };
            labels
                .draw(&Text::new(
                    text,
                    (8, yc as i32),
                    TextStyle::from((FAMILY, 12).into_font())
                        .pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .map_err(draw_err)?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------------------------
// multi-case panels

/// One curve of a multi-case panel.
#[derive(Debug, Clone)]
pub struct Curve<'a> {
    /// Legend text (`h/b = 0.25`).
    pub label: String,
    /// Index into [`CASE_COLORS`].
    pub color: usize,
    /// Samples.
    pub series: &'a TimeSeries,
}

/// One column of a multi-case panel (one particle mechanics).
#[derive(Debug, Clone)]
pub struct PanelColumn<'a> {
    /// Column heading (`fixed particles`).
    pub heading: String,
    /// Curves, one per particle thickness.
    pub curves: Vec<Curve<'a>>,
    /// The study's values for the column's cases.
    pub study: Vec<&'static StudyValue>,
}

/// The study's Fig. 4-style panels of a sweep: for one cell shape, `δp` (top row) and `N_L/N_L,0` (bottom row)
/// against `t·u_max/H`, one column per particle mechanics (fixed, rigid, soft), one curve per particle thickness,
/// the Cell Alone case of the same cell dashed on every `δp` panel, the study's values marked. The `δp` panels
/// share one scale, as do the `N_L` panels.
#[derive(Debug, Clone)]
pub struct PanelsFigure<'a> {
    /// Title in words.
    pub title: String,
    /// Small grey line under the figure.
    pub footnote: String,
    /// Columns, left to right.
    pub columns: Vec<PanelColumn<'a>>,
    /// The Cell Alone case of the same cell shape and its legend text.
    pub baseline: Option<(&'a TimeSeries, String)>,
    /// End of the time axes.
    pub t_end: f64,
}

const COL_W: u32 = 430;
const ROW_H: u32 = 330;
const PANEL_LEGEND_W: u32 = 380;

impl PanelsFigure<'_> {
    fn has_bonds(&self) -> bool {
        self.columns
            .iter()
            .flat_map(|c| &c.curves)
            .any(|c| c.series.samples.iter().any(|s| s.n_l.is_some()))
    }

    fn t_max(&self) -> f64 {
        let last = self
            .columns
            .iter()
            .flat_map(|c| &c.curves)
            .filter_map(|c| c.series.samples.last().map(|s| s.t_star))
            .fold(0.0f64, f64::max);
        self.t_end.max(last).max(1e-9)
    }
}

impl Figure for PanelsFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let rows = if self.has_bonds() { 2 } else { 1 };
        (
            COL_W * self.columns.len().max(1) as u32 + PANEL_LEGEND_W,
            48 + 24 + 34 + rows * ROW_H,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), CasesError> {
        let body = frame(root, &self.title, &self.footnote)?;
        let ncol = self.columns.len().max(1) as u32;
        let (grid, keys) = body.split_horizontally(COL_W * ncol);
        let (heads, grid) = grid.split_vertically(34);
        let t_max = self.t_max();
        let rows: Vec<Panel> = if self.has_bonds() {
            vec![PANELS[0], PANELS[2]]
        } else {
            vec![PANELS[0]]
        };
        let nrow = rows.len();
        for (c, col) in self.columns.iter().enumerate() {
            heads
                .draw(&Text::new(
                    col.heading.clone(),
                    ((c as u32 * COL_W + COL_W / 2 + 45) as i32, 17),
                    TextStyle::from((FAMILY, 18).into_font())
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))
                .map_err(draw_err)?;
        }
        let cells = grid.split_evenly((nrow, ncol as usize));
        for (r, (get, label, _, obs)) in rows.iter().enumerate() {
            let is_dp = *obs == Some(Observable::DeltaP);
            // one scale per row: curves, baseline, marks in view
            let mut ys: Vec<f64> = vec![0.0];
            if !is_dp {
                ys.push(1.0);
            }
            for col in &self.columns {
                for cv in &col.curves {
                    ys.extend(points(cv.series, *get).iter().map(|p| p.1));
                }
                ys.extend(
                    col.study
                        .iter()
                        .filter(|v| Some(v.observable) == *obs && mark_in_view(v, t_max))
                        .map(|v| v.value),
                );
            }
            let base = self
                .baseline
                .as_ref()
                .filter(|_| is_dp)
                .map(|(b, _)| points(b, *get));
            if let Some(b) = &base {
                ys.extend(b.iter().filter(|p| p.0 <= t_max).map(|p| p.1));
            }
            let (lo, hi) = padded(ys).unwrap_or((0.0, 1.0));
            for (c, col) in self.columns.iter().enumerate() {
                let area = &cells[r * ncol as usize + c];
                let last = r + 1 == nrow;
                let mut chart = ChartBuilder::on(area)
                    .margin_top(8)
                    .margin_left(6)
                    .margin_right(18)
                    .margin_bottom(6)
                    .x_label_area_size(if last { 58 } else { 30 })
                    .y_label_area_size(if c == 0 { 90 } else { 60 })
                    .build_cartesian_2d(0.0..t_max, lo..hi)
                    .map_err(draw_err)?;
                let mut mesh = chart.configure_mesh();
                mesh.label_style((FAMILY, 14))
                    .axis_desc_style((FAMILY, 16))
                    .light_line_style(RGBColor(238, 238, 238))
                    .bold_line_style(RGBColor(215, 215, 215));
                if c == 0 {
                    mesh.y_desc(*label);
                }
                if last {
                    mesh.x_desc(T_LABEL);
                }
                mesh.draw().map_err(draw_err)?;
                if let Some(b) = &base {
                    draw_baseline(&mut chart, b, t_max)?;
                }
                let marks: Vec<&StudyValue> = col
                    .study
                    .iter()
                    .copied()
                    .filter(|v| Some(v.observable) == *obs)
                    .collect();
                draw_marks(&mut chart, &marks, t_max)?;
                for cv in &col.curves {
                    let color = CASE_COLORS[cv.color % CASE_COLORS.len()];
                    chart
                        .draw_series(LineSeries::new(
                            points(cv.series, *get),
                            color.stroke_width(2),
                        ))
                        .map_err(draw_err)?;
                }
            }
        }
        // one legend: thicknesses (colours), baseline, the study's marks (each once)
        let mut entries: Vec<(Key, String)> = Vec::new();
        let mut seen: Vec<(usize, &str)> = Vec::new();
        for cv in self.columns.iter().flat_map(|c| &c.curves) {
            if !seen.iter().any(|s| s.0 == cv.color) {
                seen.push((cv.color, &cv.label));
            }
        }
        seen.sort_by_key(|s| s.0);
        for (color, label) in seen {
            entries.push((
                Key::Line(CASE_COLORS[color % CASE_COLORS.len()]),
                label.to_string(),
            ));
        }
        if let Some((_, l)) = &self.baseline {
            entries.push((Key::Dashed(BASELINE_COLOR), l.clone()));
        }
        let mut labels: Vec<&str> = Vec::new();
        for v in self.columns.iter().flat_map(|c| &c.study) {
            if !labels.contains(&v.label) {
                labels.push(v.label);
                entries.push(mark_key(v, t_max));
            }
        }
        legend(&keys.margin(0, 0, 10, 0), 50, &entries, 38)
    }
}

// ---------------------------------------------------------------------------------------------------------------
// simple entry points (PNG bytes)

/// Renders the time-series figure of a run without reference marks or baseline (see [`TimeSeriesFigure`] for
/// the full figure). Returns PNG bytes.
///
/// # Errors
/// [`CasesError::Output`] on drawing or encoding failures.
pub fn time_series_png(ts: &TimeSeries, title: &str) -> Result<Vec<u8>, CasesError> {
    render_png(&TimeSeriesFigure {
        title: title.to_string(),
        footnote: String::new(),
        series: ts,
        baseline: None,
        study: Vec::new(),
        t_end: ts.samples.last().map_or(1.0, |s| s.t_star),
    })
}

/// Renders shape snapshots as one panel coloured by time ([`ShapesFigure`]; bodies unnamed). Returns PNG bytes.
///
/// # Errors
/// [`CasesError::Output`] on drawing or encoding failures.
pub fn shapes_png(
    snaps: &[ShapeSnapshot],
    length_ratio: f64,
    title: &str,
) -> Result<Vec<u8>, CasesError> {
    let n = snaps.iter().map(|s| s.outlines.len()).max().unwrap_or(0);
    render_png(&ShapesFigure {
        title: title.to_string(),
        footnote: String::new(),
        snaps,
        bodies: (1..=n).map(|k| format!("body {k}")).collect(),
        length_ratio,
        t_end: snaps.last().map_or(1.0, |s| s.t_star),
    })
}

/// Horizontal bar chart of one observable across the cases of a sweep ([`OverviewFigure`]). Returns PNG bytes.
///
/// # Errors
/// [`CasesError::Output`] on drawing or encoding failures.
pub fn overview_png(
    bars: &[OverviewBar],
    title: &str,
    value_label: &str,
    missing: &str,
) -> Result<Vec<u8>, CasesError> {
    render_png(&OverviewFigure {
        title: title.to_string(),
        value_label: value_label.to_string(),
        bars,
        missing: missing.to_string(),
    })
}

#[cfg(test)]
pub(crate) mod tests;

// ---------------------------------------------------------------------------------------------------------------
// phase diagram

/// The swept-off phase diagram (`phase.png/.svg`, [`crate::phase`]): every evaluated point coloured by its
/// detachment fraction (blue: attached in every run, red: swept off in every run) with `k/n` beside it, each row's
/// boundary estimate (black diamond) with its uncertainty interval (bar), the estimates joined, and marked points
/// (squares, filled red: reported swept off; hollow: reported attached). Row axis horizontal, search axis vertical
/// (logarithmic when the search is).
pub struct PhaseFigure<'a> {
    /// The diagram's plan.
    pub plan: &'a crate::phase::PhasePlan,
    /// Its results.
    pub report: &'a crate::phase::PhaseReport,
}

/// Blue-to-red colour of a detachment fraction in [0, 1].
pub fn detachment_color(p: f64) -> RGBColor {
    let p = p.clamp(0.0, 1.0);
    let mix = |a: u8, b: u8| (f64::from(a) + p * (f64::from(b) - f64::from(a))).round() as u8;
    RGBColor(mix(30, 215), mix(90, 40), mix(200, 40))
}

impl PhaseFigure<'_> {
    fn row_x(&self, r: usize) -> f64 {
        let vals = &self.plan.config.rows.values;
        if vals
            .iter()
            .all(|v| v.as_float().is_some() || v.as_integer().is_some())
        {
            vals[r]
                .as_float()
                .or_else(|| vals[r].as_integer().map(|i| i as f64))
                .unwrap_or(r as f64)
        } else {
            r as f64
        }
    }

    fn y(&self, v: f64) -> f64 {
        match self.plan.config.search.scale {
            crate::phase::SearchScale::Log => v.log10(),
            crate::phase::SearchScale::Linear => v,
        }
    }
}

impl Figure for PhaseFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 760)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), CasesError> {
        let c = &self.plan.config;
        let foot = format!(
            "swept off: N_L = 0 and centroid moved >= {} H by t·u_max/H = {}; {} seeds per point; bars: nearest \
             points whose 95 % Wilson interval excludes 1/2",
            c.criterion.min_displacement_over_h, c.criterion.by_t_star, c.seeds
        );
        let body = frame(root, &format!("Swept-off phase diagram: {}", c.name), &foot)?;
        let (plot, side) = body.split_horizontally(820);
        let n = c.rows.values.len();
        let xs: Vec<f64> = (0..n).map(|r| self.row_x(r)).collect();
        let (x0, x1) = padded(xs.iter().copied().chain(c.mark.iter().filter_map(|m| {
            c.rows
                .values
                .iter()
                .position(|v| v == &m.row)
                .map(|r| self.row_x(r))
        })))
        .unwrap_or((-1.0, 1.0));
        let (y0, y1) = padded([self.y(c.search.lo), self.y(c.search.hi)]).unwrap_or((0.0, 1.0));
        let log = c.search.scale == crate::phase::SearchScale::Log;
        let y_fmt = |y: &f64| {
            if log {
                short_sci(10f64.powf(*y))
            } else {
                short_sci(*y)
            }
        };
        let numeric_rows = c
            .rows
            .values
            .iter()
            .all(|v| v.as_float().is_some() || v.as_integer().is_some());
        let labels: Vec<String> = c.rows.values.iter().map(|v| v.to_string()).collect();
        let x_fmt = |x: &f64| {
            if numeric_rows {
                short_sci(*x)
            } else {
                let k = x.round();
                if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < labels.len() {
                    labels[k as usize].trim_matches('"').to_string()
                } else {
                    String::new()
                }
            }
        };
        let mut chart = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(90)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc(c.rows.field.as_str())
            .y_desc(format!(
                "{}{}",
                c.search.field,
                if log { " (log scale)" } else { "" }
            ))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 16))
            .draw()
            .map_err(draw_err)?;
        // attached and swept-off regions: each row's boundary (its estimate, or the end of the search range for a
        // row swept off or attached everywhere), joined row to row, the detached side shaded red, the other blue
        let above = !self
            .report
            .boundary
            .iter()
            .any(|b| b.status == crate::phase::BoundaryStatus::DetachedBelow);
        let (ylo, yhi) = (self.y(c.search.lo), self.y(c.search.hi));
        let mut edge: Vec<(f64, f64)> = self
            .report
            .boundary
            .iter()
            .filter_map(|b| {
                use crate::phase::BoundaryStatus as S;
                let y = match (b.status, b.estimate) {
                    (S::DetachedAbove | S::DetachedBelow, Some(e)) => self.y(e),
                    (S::DetachedEverywhere, _) => {
                        if above {
                            ylo
                        } else {
                            yhi
                        }
                    }
                    (S::AttachedEverywhere, _) if b.points >= 2 => {
                        if above {
                            yhi
                        } else {
                            ylo
                        }
                    }
                    _ => return None,
                };
                Some((xs[b.row], y))
            })
            .collect();
        edge.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let (Some(first), Some(last)) = (edge.first().copied(), edge.last().copied()) {
            let pad = if edge.len() == 1 {
                0.02 * (x1 - x0)
            } else {
                0.0
            };
            let mut line = edge.clone();
            line.insert(0, (first.0 - pad, first.1));
            line.push((last.0 + pad, last.1));
            let region = |to: f64| {
                let mut poly = line.clone();
                poly.push((last.0 + pad, to));
                poly.push((first.0 - pad, to));
                poly
            };
            let (det_to, att_to) = if above { (yhi, ylo) } else { (ylo, yhi) };
            chart
                .draw_series([
                    Polygon::new(region(det_to), RGBColor(250, 215, 210).filled()),
                    Polygon::new(region(att_to), RGBColor(212, 226, 248).filled()),
                ])
                .map_err(draw_err)?;
        }
        // marked points first (squares), the computed points drawn over them
        for m in &c.mark {
            let Some(r) = c.rows.values.iter().position(|v| v == &m.row) else {
                continue;
            };
            let (x, y) = (xs[r], self.y(m.value));
            let (px, py) = chart.backend_coord(&(x, y));
            let sq = [(px - 11, py - 11), (px + 11, py + 11)];
            let style = match m.outcome {
                crate::phase::MarkOutcome::Detached => detachment_color(1.0).filled(),
                crate::phase::MarkOutcome::Attached => BLACK.stroke_width(2),
            };
            plot.draw(&Rectangle::new(
                [
                    (
                        sq[0].0 - plot.get_base_pixel().0,
                        sq[0].1 - plot.get_base_pixel().1,
                    ),
                    (
                        sq[1].0 - plot.get_base_pixel().0,
                        sq[1].1 - plot.get_base_pixel().1,
                    ),
                ],
                style,
            ))
            .map_err(draw_err)?;
        }
        for p in &self.report.points {
            let at = (xs[p.row], self.y(p.value));
            chart
                .draw_series([Circle::new(at, 6, detachment_color(p.p()).filled())])
                .map_err(draw_err)?;
            let (px, py) = chart.backend_coord(&at);
            root.draw(&Text::new(
                format!("{}/{}", p.swept, p.runs),
                (px + 10, py),
                TextStyle::from((FAMILY, 11).into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(draw_err)?;
        }
        let est: Vec<(f64, f64)> = self
            .report
            .boundary
            .iter()
            .filter_map(|b| b.estimate.map(|e| (xs[b.row], self.y(e))))
            .collect();
        chart
            .draw_series([PathElement::new(est.clone(), BLACK.stroke_width(2))])
            .map_err(draw_err)?;
        for b in &self.report.boundary {
            if let (Some(l), Some(u)) = (b.lower, b.upper) {
                let x = xs[b.row];
                let dx = 0.012 * (x1 - x0);
                let style = if b.censored {
                    RGBColor(120, 120, 120).stroke_width(2)
                } else {
                    BLACK.stroke_width(2)
                };
                chart
                    .draw_series([
                        PathElement::new(vec![(x, self.y(l)), (x, self.y(u))], style),
                        PathElement::new(vec![(x - dx, self.y(l)), (x + dx, self.y(l))], style),
                        PathElement::new(vec![(x - dx, self.y(u)), (x + dx, self.y(u))], style),
                    ])
                    .map_err(draw_err)?;
            }
        }
        for &(x, y) in &est {
            let (px, py) = chart.backend_coord(&(x, y));
            diamond(root, (px, py), 7, BLACK)?;
        }
        let mut entries = vec![
            (
                Key::LineW(RGBColor(250, 215, 210), 12),
                "swept-off region".to_string(),
            ),
            (
                Key::LineW(RGBColor(212, 226, 248), 12),
                "attached region".to_string(),
            ),
            (
                Key::Diamond(detachment_color(0.0)),
                "attached in every run".to_string(),
            ),
            (
                Key::Diamond(detachment_color(0.5)),
                "half the runs swept off".to_string(),
            ),
            (
                Key::Diamond(detachment_color(1.0)),
                "swept off in every run".to_string(),
            ),
            (
                Key::Diamond(BLACK),
                "boundary estimate (p = 1/2)".to_string(),
            ),
            (Key::LineW(BLACK, 2), "uncertainty interval".to_string()),
            (
                Key::LineW(RGBColor(120, 120, 120), 2),
                "censored: stops at the search range".to_string(),
            ),
        ];
        if !c.mark.is_empty() {
            entries.push((
                Key::Note,
                "squares: marked points (filled: reported swept off, hollow: reported attached)"
                    .to_string(),
            ));
        }
        legend(&side, 30, &entries, 28)
    }
}

/// Short scientific label (`1.6e-3`, `0.25`).
fn short_sci(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-2..1e4).contains(&a) {
        let s = format!("{x:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        let s = format!("{x:.2e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
            None => s,
        }
    }
}
