//! Tests of the figures: each is a valid PNG with ink where it belongs, its SVG is well-formed XML carrying the
//! title and axis labels as text, and `redraw` rewrites the same files from a run directory's files.

use super::*;
use crate::observables::Sample;

/// Decodes PNG bytes into (width, height, RGB pixels).
pub(crate) fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    assert_eq!(info.color_type, png::ColorType::Rgb);
    (info.width, info.height, buf)
}

/// A minimal well-formedness check of XML (balanced, properly nested tags; quoted attributes; no stray `<`/`&`),
/// returning the unescaped character data. Panics with the offending position otherwise.
pub(crate) fn xml_text(doc: &str) -> Vec<String> {
    let mut stack: Vec<String> = Vec::new();
    let mut texts = Vec::new();
    let mut rest = doc;
    let mut seen_root = false;
    let unescape = |t: &str| -> String {
        let mut out = String::new();
        let mut r = t;
        while let Some(i) = r.find('&') {
            out.push_str(&r[..i]);
            let j = r[i..]
                .find(';')
                .unwrap_or_else(|| panic!("unterminated entity in {t:?}"));
            let ent = &r[i + 1..i + j];
            out.push_str(match ent {
                "amp" => "&",
                "lt" => "<",
                "gt" => ">",
                "quot" => "\"",
                "apos" => "'",
                e if e.starts_with('#') => "?",
                e => panic!("unknown entity &{e};"),
            });
            r = &r[i + j + 1..];
        }
        out.push_str(r);
        out
    };
    while let Some(i) = rest.find('<') {
        let text = &rest[..i];
        if !text.trim().is_empty() {
            assert!(
                !stack.is_empty(),
                "character data outside the root: {text:?}"
            );
            texts.push(unescape(text.trim()));
        }
        rest = &rest[i..];
        if rest.starts_with("<?") {
            let j = rest
                .find("?>")
                .expect("unterminated processing instruction");
            rest = &rest[j + 2..];
            continue;
        }
        if rest.starts_with("<!--") {
            let j = rest.find("-->").expect("unterminated comment");
            rest = &rest[j + 3..];
            continue;
        }
        if rest.starts_with("<!") {
            let j = rest.find('>').expect("unterminated declaration");
            rest = &rest[j + 1..];
            continue;
        }
        // find the tag end outside quotes
        let bytes = rest.as_bytes();
        let mut q: Option<u8> = None;
        let mut end = None;
        for (k, &b) in bytes.iter().enumerate().skip(1) {
            match q {
                Some(c) if b == c => q = None,
                Some(_) => {}
                None if b == b'"' || b == b'\'' => q = Some(b),
                None if b == b'<' => panic!("`<` inside a tag at {:?}", &rest[..k]),
                None if b == b'>' => {
                    end = Some(k);
                    break;
                }
                None => {}
            }
        }
        let end = end.expect("unterminated tag");
        let tag = &rest[1..end];
        rest = &rest[end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack
                .pop()
                .unwrap_or_else(|| panic!("closing </{name}> without an opening tag"));
            assert_eq!(open, name.trim(), "mis-nested tags");
        } else {
            let self_closing = tag.ends_with('/');
            let name: String = tag
                .trim_end_matches('/')
                .split_whitespace()
                .next()
                .expect("empty tag")
                .to_string();
            assert!(
                name.chars()
                    .all(|c| c.is_alphanumeric() || "-_:.".contains(c)),
                "bad tag name {name:?}"
            );
            if stack.is_empty() {
                assert!(!seen_root, "two root elements");
                seen_root = true;
            }
            if !self_closing {
                stack.push(name);
            }
        }
    }
    assert!(rest.trim().is_empty(), "trailing data after the root");
    assert!(stack.is_empty(), "unclosed tags {stack:?}");
    assert!(seen_root, "no root element");
    texts
}

fn sample_series(with_bonds: bool) -> TimeSeries {
    let mut ts = TimeSeries::default();
    for k in 0..=50 {
        let t = k as f64 * 0.1;
        ts.push(Sample {
            step: k,
            t_star: t,
            delta_p: Some(0.03 * (1.0 - (-t).exp())),
            r_over_h: Some(1.1 - 0.1 * t),
            n_l: with_bonds.then_some(1.0 - 0.1 * t),
            cell_center: None,
            particle_center: None,
        });
    }
    ts
}

/// Pixels of `c` in rows `y0..y1` and columns `x0..x1`.
fn count(px: &[u8], w: u32, (x0, x1): (u32, u32), (y0, y1): (u32, u32), c: [u8; 3]) -> usize {
    (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let i = 3 * (y * w + x) as usize;
            px[i..i + 3] == c
        })
        .count()
}

fn dark(px: &[u8], w: u32, (x0, x1): (u32, u32), (y0, y1): (u32, u32)) -> usize {
    (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let i = 3 * (y * w + x) as usize;
            px[i] < 80 && px[i + 1] < 80 && px[i + 2] < 80
        })
        .count()
}

fn rgb(c: RGBColor) -> [u8; 3] {
    [c.0, c.1, c.2]
}

fn default_scene() -> crate::config::SceneConfig {
    crate::config::SceneConfig::from_toml_str(crate::DEFAULT_SCENE_TOML, "<embedded>").unwrap()
}

#[test]
fn time_series_figure_has_its_curves_in_their_panels_and_labels_as_svg_text() {
    let ts = sample_series(true);
    let mut base = sample_series(false);
    for s in &mut base.samples {
        s.delta_p = s.delta_p.map(|d| 0.5 * d);
    }
    let cfg = default_scene();
    let fig = TimeSeriesFigure {
        title: study::scene_title(&cfg),
        footnote: "case test".into(),
        series: &ts,
        baseline: Some((&base, "Cell Alone, circular cell".into())),
        study: study::values_for(&cfg),
        t_end: 5.0,
    };
    let (w, h, px) = decode(&render_png(&fig).unwrap());
    assert_eq!((w, h), fig.size());
    assert_eq!((w, h), (TS_W, 48 + 24 + 30 + 3 * TS_PANEL_H));
    let plot_x = (0, TS_W - TS_LEGEND_W);
    let panel = |k: u32| (48 + k * TS_PANEL_H, 48 + (k + 1) * TS_PANEL_H);
    // each curve in its own panel, none in the others (the legend column's samples excluded)
    for (k, c) in [DELTA_P_COLOR, R_COLOR, N_L_COLOR].into_iter().enumerate() {
        for j in 0..3 {
            let n = count(&px, w, plot_x, panel(j), rgb(c));
            if j == k as u32 {
                assert!(n > 200, "curve {k} drawn in panel {k}: {n} pixels");
            } else {
                assert_eq!(n, 0, "curve {k} absent from panel {j}");
            }
        }
    }
    // the dashed baseline in the δp panel; the legend column has text and samples
    assert!(count(&px, w, plot_x, panel(0), rgb(BASELINE_COLOR)) > 50);
    assert!(dark(&px, w, (TS_W - TS_LEGEND_W, TS_W), panel(0)) > 300);
    // the title band is inked
    assert!(dark(&px, w, (0, w), (0, 48)) > 300);

    let svg = render_svg(&fig).unwrap();
    let text = xml_text(&svg).join(" ");
    for needle in [
        "Circular cell over a soft rectangular particle, h/b = 0.25",
        T_LABEL,
        DELTA_P_LABEL,
        R_LABEL,
        N_L_LABEL,
        "study, Cell Alone: δp = 0.034 at t·u_max/H = 5",
        "study, soft particles: δp_max = 0.062",
        "this run",
    ] {
        assert!(text.contains(needle), "SVG text has {needle:?}");
    }
    // one subscript style: no Unicode subscript digits or letters anywhere in the labels
    assert!(
        !text.chars().any(|c| ('\u{2080}'..='\u{209c}').contains(&c)),
        "ASCII subscripts only"
    );
}

#[test]
fn marks_beyond_the_time_axis_are_listed_not_drawn() {
    let mut ts = sample_series(false);
    ts.samples.truncate(11); // t ≤ 1
    let cfg = crate::scenes::find("cell_alone").unwrap().config().unwrap();
    let fig = TimeSeriesFigure {
        title: "t".into(),
        footnote: String::new(),
        series: &ts,
        baseline: None,
        study: study::values_for(&cfg),
        t_end: 1.0,
    };
    let text = xml_text(&render_svg(&fig).unwrap()).join(" ");
    assert!(text.contains("(beyond the time axis)"), "{text}");
    // only the δp panel (no r/H without a particle? r is recorded here, so two panels; no N_L)
    assert!(!text.contains(N_L_LABEL));
}

#[test]
fn shapes_figure_is_one_equal_aspect_panel_cropped_to_the_bodies() {
    let circle = |cx: f64| -> Vec<Pt2> {
        (0..60)
            .map(|i| {
                let t = i as f64 / 60.0 * std::f64::consts::TAU;
                Pt2::new(cx + 0.4 * t.cos(), 0.5 + 0.4 * t.sin())
            })
            .collect()
    };
    let rect: Vec<Pt2> = [(2.0, 0.0), (2.5, 0.0), (2.5, 0.12), (2.0, 0.12)]
        .iter()
        .map(|&(x, y)| Pt2::new(x, y))
        .collect();
    let snaps: Vec<ShapeSnapshot> = (0..6)
        .map(|k| ShapeSnapshot {
            t_star: k as f64,
            outlines: vec![circle(0.6 + 0.5 * k as f64), rect.clone()],
        })
        .collect();
    let fig = ShapesFigure {
        title: "Circular cell over a soft rectangular particle, h/b = 0.25: outlines".into(),
        footnote: String::new(),
        snaps: &snaps,
        bodies: vec!["cell".into(), "particle".into()],
        length_ratio: 10.0,
        t_end: 5.0,
    };
    let v = fig.view();
    // cropped: x from 0.2 − margin to 3.5 + margin (not the channel's 10 H); y from a sliver of the lower
    // wall (the particle sits on it) to the cell's top + margin
    assert!((v.x.0 - (0.2 - ShapesFigure::MARGIN)).abs() < 1e-9, "{v:?}");
    assert!((v.x.1 - (3.5 + ShapesFigure::MARGIN)).abs() < 1e-9, "{v:?}");
    assert_eq!(v.y.0, -0.04);
    assert!((v.y.1 - (0.9 + ShapesFigure::MARGIN)).abs() < 1e-9, "{v:?}");
    // equal aspect: pixels per H equal on both axes to within the rounding of one pixel
    let sx = v.px.0 as f64 / (v.x.1 - v.x.0);
    let sy = v.px.1 as f64 / (v.y.1 - v.y.0);
    assert!(
        (sx - sy).abs() / sx < 1.0 / v.px.1 as f64 + 1e-12,
        "{sx} vs {sy}"
    );

    let (w, h, px) = decode(&render_png(&fig).unwrap());
    assert_eq!((w, h), fig.size());
    // the first and last snapshot's colours (ramp ends) are in the panel; the walls are drawn
    let panel_rows = (
        48,
        48 + v.px.1 + ShapesFigure::X_AXIS + 2 * ShapesFigure::PAD,
    );
    assert!(count(&px, w, (0, w), panel_rows, rgb(ramp(0.0))) > 100);
    assert!(count(&px, w, (0, w), panel_rows, rgb(ramp(1.0))) > 100);
    assert!(count(&px, w, (0, w), panel_rows, rgb(WALL_LINE)) > 500);
    // the colour bar below the panel carries the ramp's middle (slice 60 of 120, coloured at its centre)
    let bar_rows = (panel_rows.1, h - 24);
    assert!(count(&px, w, (0, w), bar_rows, rgb(ramp(60.5 / 120.0))) > 50);
    assert_eq!(
        count(&px, w, (0, w), panel_rows, rgb(ramp(60.5 / 120.0))),
        0
    );

    let text = xml_text(&render_svg(&fig).unwrap()).join(" ");
    for needle in [
        "Circular cell over a soft rectangular particle, h/b = 0.25: outlines",
        "x/H [–]",
        "y/H [–]",
        "outline colour: t·u_max/H [–]",
        "cell (thick outline)",
    ] {
        assert!(text.contains(needle), "SVG text has {needle:?}");
    }
}

#[test]
fn overview_and_panel_figures_render_with_their_labels() {
    let bars = vec![
        ("a".to_string(), Some(0.02)),
        ("b [failed]".to_string(), None),
    ];
    let fig = OverviewFigure {
        title: "Sweep overview: largest cell stretching".into(),
        value_label: "δp_max [–]".into(),
        bars: &bars,
        missing: "no cell".into(),
    };
    let (w, h, px) = decode(&render_png(&fig).unwrap());
    assert_eq!((w, h), fig.size());
    assert!(
        count(&px, w, (520, w), (48, h), [30, 90, 200]) > 1000,
        "bar drawn"
    );
    let text = xml_text(&render_svg(&fig).unwrap()).join(" ");
    assert!(text.contains("δp_max [–]") && text.contains("b [failed]  – (no cell)"));

    let s1 = sample_series(true);
    let s2 = sample_series(true);
    let base = sample_series(false);
    let cfg = default_scene();
    let fig = PanelsFigure {
        title: "Circular cell over rectangular particles".into(),
        footnote: String::new(),
        columns: vec![
            PanelColumn {
                heading: "rigid particles".into(),
                curves: vec![Curve {
                    label: "h/b = 0.25".into(),
                    color: 0,
                    series: &s1,
                }],
                study: vec![],
            },
            PanelColumn {
                heading: "soft particles".into(),
                curves: vec![Curve {
                    label: "h/b = 0.5".into(),
                    color: 1,
                    series: &s2,
                }],
                study: study::values_for(&cfg),
            },
        ],
        baseline: Some((&base, "Cell Alone, circular cell".into())),
        t_end: 5.0,
    };
    let (w, h, px) = decode(&render_png(&fig).unwrap());
    assert_eq!(
        (w, h),
        (2 * COL_W + PANEL_LEGEND_W, 48 + 24 + 34 + 2 * ROW_H)
    );
    let top = (48 + 34, 48 + 34 + ROW_H);
    assert!(
        count(&px, w, (0, COL_W), top, rgb(CASE_COLORS[0])) > 100,
        "column 1 curve"
    );
    assert!(
        count(&px, w, (COL_W, 2 * COL_W), top, rgb(CASE_COLORS[1])) > 100,
        "column 2 curve"
    );
    assert_eq!(
        count(&px, w, (COL_W, 2 * COL_W), top, rgb(CASE_COLORS[0])),
        0
    );
    let text = xml_text(&render_svg(&fig).unwrap()).join(" ");
    for needle in [
        "rigid particles",
        "soft particles",
        DELTA_P_LABEL,
        N_L_LABEL,
        T_LABEL,
        "h/b = 0.5",
    ] {
        assert!(text.contains(needle), "SVG text has {needle:?}");
    }
}

#[test]
fn ramp_runs_from_viridis_purple_to_yellow() {
    assert_eq!(ramp(0.0), RGBColor(68, 1, 84));
    assert_eq!(ramp(1.0), RGBColor(253, 231, 37));
    assert_eq!(ramp(f64::NAN), ramp(0.0));
    assert_eq!(ramp(2.0), ramp(1.0));
    assert!(encode_png(&[0u8; 10], 2, 2).is_err());
}

#[test]
fn redraw_rewrites_the_figures_of_a_run_directory_from_its_files() {
    use crate::output::figdata::{OutlineSnapshot, ShapeRecord};
    let dir = std::env::temp_dir().join(format!("capillary-redraw-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = crate::output::RunOutput::new(&dir);
    let cfg = default_scene();
    out.write_config(&cfg).unwrap();
    let ts = sample_series(true);
    out.write_time_series(&ts).unwrap();
    let circle: Vec<[f64; 2]> = (0..40)
        .map(|i| {
            let t = i as f64 / 40.0 * std::f64::consts::TAU;
            [0.6 + 0.4 * t.cos(), 0.5 + 0.4 * t.sin()]
        })
        .collect();
    ShapeRecord {
        bodies: vec!["cell".into()],
        length_ratio: cfg.channel.length_ratio,
        t_end: 5.0,
        snapshots: vec![OutlineSnapshot {
            t_star: 0.0,
            outlines: vec![circle],
        }],
    }
    .write(&dir)
    .unwrap();
    out.write_summary(&ts.summary(&cfg.name)).unwrap();
    let files = redraw(&dir).unwrap();
    let mut names: Vec<String> = files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "shapes.png",
            "shapes.svg",
            "timeseries.png",
            "timeseries.svg"
        ]
    );
    for f in &files {
        assert!(f.is_file());
    }
    let svg = std::fs::read_to_string(dir.join("timeseries.svg")).unwrap();
    assert!(
        xml_text(&svg)
            .iter()
            .any(|t| t.contains(&study::scene_title(&cfg)))
    );
    // bad directories: a typed error naming DIR, nothing written
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let e = redraw(&empty).unwrap_err();
    assert!(matches!(e, CasesError::OutOfRange { .. }), "{e}");
    assert!(e.to_string().contains("run directory"), "{e}");
    assert_eq!(std::fs::read_dir(&empty).unwrap().count(), 0);
    assert!(redraw(&dir.join("missing")).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The phase figure of a synthetic diagram (p = 1 above a known threshold per row): the swept-off colour fills the
/// top of the plane and the attached colour its bottom, and the SVG names both axes' fields.
#[test]
fn phase_figure_shades_the_regions_on_either_side_of_the_boundary() {
    use crate::phase::{PhaseConfig, PhaseReport};
    let plan = PhaseConfig::example().unwrap().prepare(None).unwrap();
    let thresholds = [0.03, 0.07];
    let (done, _) =
        crate::phase::synthetic_search(&plan, &|r, v| if v >= thresholds[r] { 5 } else { 0 }, 5);
    let report = PhaseReport {
        runs: Vec::new(),
        points: done.values().cloned().collect(),
        boundary: plan.boundaries(&done),
        rounds: 5,
    };
    let fig = PhaseFigure {
        plan: &plan,
        report: &report,
    };
    let (w, _, px) = decode(&render_png(&fig).unwrap());
    let red = count(&px, w, (400, 500), (105, 140), [250, 215, 210]);
    let blue = count(&px, w, (400, 500), (600, 640), [212, 226, 248]);
    assert!(
        red > 1000,
        "swept-off region at the top (fast flow): {red} px"
    );
    assert!(
        blue > 2000,
        "attached region at the bottom (slow flow): {blue} px"
    );
    assert_eq!(
        count(&px, w, (400, 500), (105, 140), [212, 226, 248]),
        0,
        "no attached colour at the top"
    );
    let svg = render_svg(&fig).unwrap();
    let text = xml_text(&svg).join(" ");
    for label in [
        "particle.aspect_ratio",
        "channel.phys_u_max",
        "boundary estimate",
    ] {
        assert!(text.contains(label), "`{label}` in the SVG text");
    }
}
