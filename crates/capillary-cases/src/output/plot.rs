//! PNG figures: time series (`δp`, `r/H`, `N_L/N_L,0` against `t u_max/H`) and shape snapshots (body outlines
//! between the channel walls).
//!
//! Drawing uses plotters with the `ab_glyph` text backend and the vendored DejaVu Sans (`assets/`, registered once
//! as `sans-serif`), renders into an RGB buffer (`BitMapBackend::with_buffer`) and encodes it with the `png`
//! crate. No system fonts or fontconfig are needed. Everything plotters-specific stays in this module.

use super::atomic::write_atomic;
use crate::error::CasesError;
use crate::observables::{Pt2, TimeSeries};
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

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
        what: "PNG figure".into(),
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

/// Renders the three time-series panels; panels without data are labelled "no data". Returns PNG bytes.
///
/// # Errors
/// [`CasesError::Output`] on drawing or encoding failures.
pub fn time_series_png(ts: &TimeSeries, title: &str) -> Result<Vec<u8>, CasesError> {
    ensure_font()?;
    let (w, h) = (900u32, 900u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let root = root
            .titled(title, ("sans-serif", 22).into_font())
            .map_err(draw_err)?;
        let panels = root.split_evenly((3, 1));
        let t_max = ts.samples.last().map_or(1.0, |s| s.t_star).max(1e-9);
        type Getter = fn(&crate::observables::Sample) -> Option<f64>;
        let series: [(&str, Getter, RGBColor); 3] = [
            ("δp = (P − P₀)/P₀", |s| s.delta_p, RGBColor(200, 30, 30)),
            ("r / H", |s| s.r_over_h, RGBColor(30, 90, 200)),
            ("N_L / N_L,0", |s| s.n_l, RGBColor(20, 140, 60)),
        ];
        for (area, (label, get, color)) in panels.iter().zip(series) {
            let pts: Vec<(f64, f64)> = ts
                .samples
                .iter()
                .filter_map(|s| get(s).map(|v| (s.t_star, v)))
                .collect();
            if pts.is_empty() {
                area.draw(&Text::new(
                    format!("{label}: no data"),
                    (60, 60),
                    ("sans-serif", 18).into_font(),
                ))
                .map_err(draw_err)?;
                continue;
            }
            let (mut lo, mut hi) = pts
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p.1), b.max(p.1))
                });
            if hi - lo < 1e-12 {
                lo -= 0.5 * lo.abs().max(1e-3);
                hi += 0.5 * hi.abs().max(1e-3);
            }
            let pad = 0.05 * (hi - lo);
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..t_max, (lo - pad)..(hi + pad))
                .map_err(draw_err)?;
            chart
                .configure_mesh()
                .x_desc("t·u_max/H")
                .y_desc(label)
                .label_style(("sans-serif", 14))
                .draw()
                .map_err(draw_err)?;
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(draw_err)?;
        }
        root.present().map_err(draw_err)?;
    }
    encode_png(&buf, w, h)
}

/// One snapshot of body outlines (coordinates in units of `H`).
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeSnapshot {
    /// Advective time of the snapshot.
    pub t_star: f64,
    /// Closed outlines (cell, particle, …) in units of H.
    pub outlines: Vec<Vec<Pt2>>,
}

/// Renders shape snapshots stacked vertically, each showing the channel walls (`y = 0`, `y = 1`) over
/// `0 ≤ x ≤ length_ratio`. Returns PNG bytes.
///
/// # Errors
/// [`CasesError::Output`] on drawing or encoding failures.
pub fn shapes_png(
    snaps: &[ShapeSnapshot],
    length_ratio: f64,
    title: &str,
) -> Result<Vec<u8>, CasesError> {
    ensure_font()?;
    let n = snaps.len().max(1);
    let panel_h = 170u32;
    let (w, h) = (1400u32, 50 + panel_h * n as u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let root = root
            .titled(title, ("sans-serif", 22).into_font())
            .map_err(draw_err)?;
        let colors = [
            RGBColor(200, 30, 30),
            RGBColor(30, 90, 200),
            RGBColor(20, 140, 60),
            BLACK,
        ];
        for (area, snap) in root.split_evenly((n, 1)).iter().zip(snaps) {
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .caption(
                    format!("t·u_max/H = {:.2}", snap.t_star),
                    ("sans-serif", 15),
                )
                .x_label_area_size(25)
                .y_label_area_size(40)
                .build_cartesian_2d(0.0..length_ratio, -0.05..1.05)
                .map_err(draw_err)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .label_style(("sans-serif", 12))
                .draw()
                .map_err(draw_err)?;
            for y in [0.0, 1.0] {
                chart
                    .draw_series(LineSeries::new(
                        [(0.0, y), (length_ratio, y)],
                        BLACK.stroke_width(3),
                    ))
                    .map_err(draw_err)?;
            }
            for (k, o) in snap.outlines.iter().enumerate() {
                let mut pts: Vec<(f64, f64)> = o.iter().map(|p| (p.x, p.y)).collect();
                if let Some(&first) = pts.first() {
                    pts.push(first);
                }
                chart
                    .draw_series(LineSeries::new(
                        pts,
                        colors[k % colors.len()].stroke_width(2),
                    ))
                    .map_err(draw_err)?;
            }
        }
        root.present().map_err(draw_err)?;
    }
    encode_png(&buf, w, h)
}

/// Writes PNG bytes atomically.
///
/// # Errors
/// [`CasesError::Io`].
pub fn write_png(path: &Path, bytes: &[u8]) -> Result<(), CasesError> {
    write_atomic(path, bytes)
}

/// One bar of a sweep overview: case name and value (`None`: no value, e.g. the case failed or never detached).
pub type OverviewBar = (String, Option<f64>);

/// Horizontal bar chart of one observable across the cases of a sweep (one bar per case, labelled by case name;
/// cases without a value are listed with "–" and the reason in `missing`). Returns PNG bytes.
///
/// # Errors
/// [`CasesError::Output`] on drawing or encoding failures.
pub fn overview_png(
    bars: &[OverviewBar],
    title: &str,
    value_label: &str,
    missing: &str,
) -> Result<Vec<u8>, CasesError> {
    ensure_font()?;
    let row = 22u32;
    let (w, h) = (1100u32, 120 + row * bars.len().max(1) as u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let root = root
            .titled(title, ("sans-serif", 20).into_font())
            .map_err(draw_err)?;
        let (labels, plot) = root.split_horizontally(430);
        let hi = bars
            .iter()
            .filter_map(|b| b.1)
            .fold(0.0f64, |a, v| a.max(v.abs()))
            .max(1e-12);
        let n = bars.len().max(1);
        let mut chart = ChartBuilder::on(&plot)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(5)
            .build_cartesian_2d(0.0..1.1 * hi, 0.0..n as f64)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .disable_y_axis()
            .x_desc(value_label)
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(draw_err)?;
        let color = RGBColor(30, 90, 200);
        chart
            .draw_series(bars.iter().enumerate().filter_map(|(k, (_, v))| {
                let y = (n - 1 - k) as f64;
                v.map(|v| Rectangle::new([(0.0, y + 0.15), (v.abs(), y + 0.85)], color.filled()))
            }))
            .map_err(draw_err)?;
        // case names aligned with the bars (the plot area starts 10 px below the title band)
        let top = 10.0;
        let usable = (h as f64 - 30.0) - top - 35.0 - 10.0;
        for (k, (name, v)) in bars.iter().enumerate() {
            let yc = top + usable * (k as f64 + 0.5) / n as f64;
            let text = match v {
                Some(x) => format!("{name}  {x:.4}"),
                None => format!("{name}  – ({missing})"),
            };
            labels
                .draw(&Text::new(
                    text,
                    (8, yc as i32 - 6),
                    ("sans-serif", 12).into_font(),
                ))
                .map_err(draw_err)?;
        }
        root.present().map_err(draw_err)?;
    }
    encode_png(&buf, w, h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observables::Sample;

    fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut r = dec.read_info().unwrap();
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        let info = r.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    #[test]
    fn time_series_figure_is_a_valid_png_with_ink() {
        let mut ts = TimeSeries::default();
        for k in 0..50 {
            let t = k as f64 * 0.1;
            ts.push(Sample {
                step: k,
                t_star: t,
                delta_p: Some(0.03 * (1.0 - (-t).exp())),
                r_over_h: Some(1.1 - 0.1 * t),
                n_l: None,
                cell_center: None,
                particle_center: None,
            });
        }
        let bytes = time_series_png(&ts, "test").unwrap();
        let (w, h, px) = decode(&bytes);
        assert_eq!((w, h), (900, 900));
        // red δp curve and blue r curve present (pure-colour pixels)
        let has = |c: [u8; 3]| px.chunks(3).any(|p| p == c);
        assert!(has([200, 30, 30]), "δp series drawn");
        assert!(has([30, 90, 200]), "r series drawn");
        // some dark text pixels (labels rendered with the vendored font)
        assert!(
            px.chunks(3)
                .filter(|p| p[0] < 60 && p[1] < 60 && p[2] < 60)
                .count()
                > 500
        );
    }

    #[test]
    fn shapes_figure_draws_walls_and_outlines() {
        let circle: Vec<Pt2> = (0..40)
            .map(|i| {
                let t = i as f64 / 40.0 * std::f64::consts::TAU;
                Pt2::new(0.67 + 0.45 * t.cos(), 0.5 + 0.45 * t.sin())
            })
            .collect();
        let snaps = [
            ShapeSnapshot {
                t_star: 0.0,
                outlines: vec![circle.clone()],
            },
            ShapeSnapshot {
                t_star: 1.0,
                outlines: vec![circle],
            },
        ];
        let bytes = shapes_png(&snaps, 10.0, "shapes").unwrap();
        let (w, h, px) = decode(&bytes);
        assert_eq!((w, h), (1400, 50 + 2 * 170));
        assert!(px.chunks(3).any(|p| p == [200, 30, 30]), "outline drawn");
        assert!(encode_png(&px[..10], 2, 2).is_err());
    }
}
