//! Pareto figures: error against CPU time, log–log, one colour per knob, the resolution ladders joined by lines
//! and the base setting circled. Drawn with plotters into an RGB buffer, encoded by
//! `capillary_cases::output::plot::encode_png`, text in the vendored DejaVu Sans of capillary-cases (the project's
//! PNG style, crates/capillary-cases/src/output/plot.rs).

use super::{AtlasError, Problem, Record};
use capillary_cases::output::plot::FONT;
use plotters::prelude::*;
use std::sync::OnceLock;

static FONT_OK: OnceLock<bool> = OnceLock::new();

fn ensure_font() -> Result<(), AtlasError> {
    let ok = *FONT_OK.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(AtlasError::Plot(
            "vendored DejaVuSans.ttf could not be registered".into(),
        ))
    }
}

fn perr(e: impl std::fmt::Display) -> AtlasError {
    AtlasError::Plot(e.to_string())
}

const PALETTE: [RGBColor; 10] = [
    RGBColor(200, 30, 30),
    RGBColor(30, 90, 200),
    RGBColor(20, 140, 60),
    RGBColor(230, 140, 0),
    RGBColor(140, 60, 170),
    RGBColor(0, 150, 160),
    RGBColor(120, 80, 40),
    RGBColor(220, 80, 160),
    RGBColor(90, 90, 90),
    RGBColor(150, 150, 0),
];

/// The Pareto front of a set of (cost, error) points: indices of the points no other point beats in both.
pub fn pareto_front(pts: &[(f64, f64)]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..pts.len())
        .filter(|&i| pts[i].0.is_finite() && pts[i].1.is_finite() && pts[i].1 > 0.0)
        .collect();
    idx.sort_by(|&a, &b| pts[a].0.total_cmp(&pts[b].0));
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in idx {
        if pts[i].1 < best {
            best = pts[i].1;
            front.push(i);
        }
    }
    front
}

/// Renders the Pareto figure of one problem's rows. Returns PNG bytes.
///
/// # Errors
/// [`AtlasError::Plot`] on drawing or encoding failures, or when no row has a positive finite error.
pub fn pareto_png(rows: &[&Record], problem: Problem) -> Result<Vec<u8>, AtlasError> {
    ensure_font()?;
    let usable: Vec<&Record> = rows
        .iter()
        .copied()
        .filter(|r| r.error.is_finite() && r.error > 0.0 && r.cpu_s > 0.0)
        .collect();
    if usable.is_empty() {
        return Err(AtlasError::Plot(format!(
            "{}: no run with a positive finite error to plot",
            problem.name()
        )));
    }
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
    for r in &usable {
        x0 = x0.min(r.cpu_s);
        x1 = x1.max(r.cpu_s);
        y0 = y0.min(r.error);
        y1 = y1.max(r.error);
    }
    // whole decades, so that a narrow range still shows labelled powers of ten
    let decade_lo = |v: f64| 10f64.powf(v.log10().floor());
    let decade_hi = |v: f64| 10f64.powf(v.log10().ceil());
    let (x0, x1) = (decade_lo(x0 / 1.3), decade_hi(x1 * 1.3));
    let (y0, y1) = (decade_lo(y0 / 1.5), decade_hi(y1 * 1.5));
    let mut knobs: Vec<&str> = Vec::new();
    for r in &usable {
        if !knobs.contains(&r.knob.as_str()) {
            knobs.push(&r.knob);
        }
    }
    let (w, h) = (1000u32, 750u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let metric = match problem {
            Problem::Poiseuille => "relative L2 velocity error (analytic)",
            Problem::SchaferTurek => "|C_D − 5.58|/5.58 (probe; reaction where marked)",
            Problem::Scene => "|δp_max − δp_max,ref|/δp_max,ref (finest N_H)",
        };
        let title = format!("{} — accuracy against cost", problem.name());
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(perr)?;
        chart
            .configure_mesh()
            .x_desc("CPU time of the run [s] (single thread)")
            .y_desc(metric)
            .label_style(("sans-serif", 14))
            .x_labels(12)
            .y_labels(12)
            .x_label_formatter(&|v| format!("{v:.2e}"))
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .draw()
            .map_err(perr)?;
        // Pareto front
        let pts: Vec<(f64, f64)> = usable.iter().map(|r| (r.cpu_s, r.error)).collect();
        let front: Vec<(f64, f64)> = pareto_front(&pts).iter().map(|&i| pts[i]).collect();
        if front.len() > 1 {
            chart
                .draw_series(LineSeries::new(
                    front,
                    ShapeStyle::from(&RGBColor(170, 170, 170)).stroke_width(6),
                ))
                .map_err(perr)?
                .label("Pareto front")
                .legend(|(x, y)| {
                    PathElement::new(
                        vec![(x, y), (x + 20, y)],
                        RGBColor(170, 170, 170).stroke_width(6),
                    )
                });
        }
        for (k, knob) in knobs.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let mut group: Vec<&&Record> = usable.iter().filter(|r| r.knob == *knob).collect();
            group.sort_by_key(|r| r.resolution);
            let p: Vec<(f64, f64)> = group.iter().map(|r| (r.cpu_s, r.error)).collect();
            if knob.starts_with("n_h") || knob.starts_with("n_d") {
                chart
                    .draw_series(LineSeries::new(p.clone(), color.stroke_width(2)))
                    .map_err(perr)?;
            }
            // the palette repeats after ten knobs: triangles from the eleventh on
            if k < PALETTE.len() {
                chart
                    .draw_series(p.iter().map(|&q| Circle::new(q, 5, color.filled())))
                    .map_err(perr)?
                    .label(knob.to_string())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
            } else {
                chart
                    .draw_series(p.iter().map(|&q| TriangleMarker::new(q, 7, color.filled())))
                    .map_err(perr)?
                    .label(knob.to_string())
                    .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 7, color.filled()));
            }
            for r in &group {
                let label = if r.is_base() {
                    format!("{} (base)", r.value)
                } else {
                    r.value.clone()
                };
                chart
                    .draw_series(std::iter::once(Text::new(
                        label,
                        (r.cpu_s * 1.06, r.error),
                        ("sans-serif", 12).into_font().color(&color),
                    )))
                    .map_err(perr)?;
                if r.is_base() {
                    chart
                        .draw_series(std::iter::once(Circle::new(
                            (r.cpu_s, r.error),
                            10,
                            BLACK.stroke_width(2),
                        )))
                        .map_err(perr)?;
                }
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(perr)?;
        root.present().map_err(perr)?;
    }
    capillary_cases::output::plot::encode_png(&buf, w, h).map_err(perr)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pareto_front_keeps_only_undominated_points() {
        let pts = [(1.0, 1.0), (2.0, 2.0), (3.0, 0.5), (0.5, 3.0), (4.0, 0.5)];
        assert_eq!(pareto_front(&pts), vec![3, 0, 2]);
    }
}
