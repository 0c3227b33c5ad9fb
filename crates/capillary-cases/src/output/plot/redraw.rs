//! Redrawing the figures of a run or sweep directory from its files (`capillary plot DIR`), and the figure
//! writers the run loop calls.
//!
//! A **run directory** holds `config.toml` and `timeseries.csv` (and `shapes.json` for the shape figure); its
//! figures are `timeseries.{png,svg}` and `shapes.{png,svg}`. A **sweep directory** holds run directories (one per
//! case) and, after `capillary sweep`, `overview.csv`; its figures are every case's figures (with the Cell Alone
//! case of the same cell shape as baseline), `overview_<observable>.{png,svg}` and the multi-case panels
//! `panels_<cell>_cell_<shape>_particles.{png,svg}` ([`super::PanelsFigure`]).

use super::study::{self, cell_words, mechanics_words, scene_title, thickness_words};
use super::{
    Curve, OverviewBar, OverviewFigure, PanelColumn, PanelsFigure, ShapeSnapshot, ShapesFigure,
    TimeSeriesFigure, write_figure,
};
use crate::config::{CellShape, ParticleMechanics, ParticleShape, SceneConfig, SceneKind};
use crate::error::CasesError;
use crate::observables::{Pt2, Summary, TimeSeries};
use crate::output::figdata::{ShapeRecord, read_time_series};
use crate::output::{RunOutput, SUMMARY_FILE};
use std::path::{Path, PathBuf};

/// Paths of the figure files written.
pub type FigureFiles = Vec<PathBuf>;

/// Whether `dir` is a run directory (`config.toml` and `timeseries.csv`).
pub fn is_run_dir(dir: &Path) -> bool {
    dir.join("config.toml").is_file() && dir.join("timeseries.csv").is_file()
}

/// The small grey line under a run's figures.
fn footnote(cfg: &SceneConfig, finished: bool) -> String {
    let mut s = format!(
        "case {} · N_H = {} · run.t_end = {}",
        cfg.name,
        cfg.lattice.n_h,
        study::short_number(cfg.run.t_end)
    );
    if !finished {
        s.push_str(" · unfinished run (no summary.json): curves end where it stopped");
    }
    s
}

/// Writes the figures of one run into `dir`: `timeseries.{png,svg}` and, when `shapes` has outlines,
/// `shapes.{png,svg}`. `baseline` is the Cell Alone case of the same cell shape (drawn dashed), `note` is appended
/// to the titles (e.g. "up to the failure").
///
/// # Errors
/// [`CasesError::Output`] or [`CasesError::Io`].
pub fn write_run_figures(
    dir: &Path,
    cfg: &SceneConfig,
    series: &TimeSeries,
    shapes: Option<&ShapeRecord>,
    baseline: Option<(&TimeSeries, String)>,
    note: Option<&str>,
) -> Result<FigureFiles, CasesError> {
    let finished = dir.join(SUMMARY_FILE).is_file() || note.is_none();
    let title = scene_title(cfg);
    let suffix = note.map_or(String::new(), |n| format!(" ({n})"));
    let mut files = write_figure(
        dir,
        "timeseries",
        &TimeSeriesFigure {
            title: format!("{title}{suffix}"),
            footnote: footnote(cfg, finished),
            series,
            baseline: baseline.filter(|_| cfg.scene != SceneKind::CellAlone),
            study: study::values_for(cfg),
            t_end: cfg.run.t_end,
        },
    )?;
    if let Some(rec) = shapes
        && rec.snapshots.iter().any(|s| !s.outlines.is_empty())
    {
        let mut snaps: Vec<ShapeSnapshot> = rec
            .snapshots
            .iter()
            .map(|s| ShapeSnapshot {
                t_star: s.t_star,
                outlines: s
                    .outlines
                    .iter()
                    .map(|o| o.iter().map(|p| Pt2::new(p[0], p[1])).collect())
                    .collect(),
            })
            .collect();
        // the end can be recorded twice (the last multiple of the snapshot interval and the last step, a few
        // steps apart): snapshots closer than 10⁻³ of the time axis are one
        let tol = 1e-3 * rec.t_end.max(1.0);
        snaps.dedup_by(|b, a| (b.t_star - a.t_star).abs() <= tol);
        files.extend(write_figure(
            dir,
            "shapes",
            &ShapesFigure {
                title: format!("{title}: outlines{suffix}"),
                footnote: footnote(cfg, finished),
                snaps: &snaps,
                bodies: rec.bodies.clone(),
                length_ratio: rec.length_ratio,
                t_end: rec.t_end,
            },
        )?);
    }
    Ok(files)
}

/// One case of a sweep directory, read from its files.
struct Case {
    name: String,
    dir: PathBuf,
    cfg: SceneConfig,
    series: TimeSeries,
    summary: Option<Summary>,
    status: Option<String>,
}

fn read_case(dir: &Path) -> Result<Case, CasesError> {
    let cfg = SceneConfig::from_toml_file(&dir.join("config.toml"))?;
    let series = read_time_series(&dir.join("timeseries.csv"))?;
    let out = RunOutput::new(dir);
    let summary = if out.is_finished() {
        Some(out.read_summary()?)
    } else {
        None
    };
    Ok(Case {
        name: dir
            .file_name()
            .map_or_else(|| cfg.name.clone(), |n| n.to_string_lossy().into_owned()),
        dir: dir.to_path_buf(),
        cfg,
        series,
        summary,
        status: None,
    })
}

/// Cases of a sweep directory: in `overview.csv` order with its status column when present, else every run
/// subdirectory by name.
fn read_cases(root: &Path) -> Result<Vec<Case>, CasesError> {
    let overview = root.join("overview.csv");
    let mut listed: Vec<(String, String)> = Vec::new();
    if let Ok(text) = std::fs::read_to_string(&overview) {
        for line in text.lines().skip(1) {
            let mut f = line.split(',');
            if let (Some(n), Some(s)) = (f.next(), f.next())
                && !n.is_empty()
            {
                listed.push((n.to_string(), s.to_string()));
            }
        }
    }
    let mut cases = Vec::new();
    if listed.is_empty() {
        let mut dirs: Vec<PathBuf> = std::fs::read_dir(root)
            .map_err(|e| CasesError::io(root, e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| is_run_dir(p))
            .collect();
        dirs.sort();
        for d in dirs {
            cases.push(read_case(&d)?);
        }
    } else {
        for (name, status) in listed {
            let d = root.join(&name);
            if is_run_dir(&d) {
                let mut c = read_case(&d)?;
                c.status = Some(status);
                cases.push(c);
            }
        }
    }
    Ok(cases)
}

/// The Cell Alone case among `cases` for `cfg`'s cell shape (same `lattice.n_h` preferred).
fn baseline_for<'a>(cases: &'a [Case], cfg: &SceneConfig) -> Option<&'a Case> {
    let shape = cfg.cell.as_ref()?.shape;
    let alone: Vec<&Case> = cases
        .iter()
        .filter(|c| {
            c.cfg.scene == SceneKind::CellAlone
                && c.cfg.cell.as_ref().is_some_and(|x| x.shape == shape)
        })
        .collect();
    alone
        .iter()
        .find(|c| c.cfg.lattice.n_h == cfg.lattice.n_h)
        .or(alone.first())
        .copied()
}

fn baseline_label(c: &Case) -> String {
    let shape = c.cfg.cell.as_ref().map_or("", |x| cell_words(x.shape));
    format!("Cell Alone, {shape} cell (case {})", c.name)
}

/// Observables of the sweep overview: file stem, title, axis label, summary getter, what a missing value means.
type OverviewSpec = (
    &'static str,
    &'static str,
    &'static str,
    fn(&Summary) -> Option<f64>,
    &'static str,
);

const OVERVIEWS: [OverviewSpec; 4] = [
    (
        "delta_p_max",
        "Sweep overview: largest cell stretching",
        "δp_max [–]",
        |s| s.delta_p_max,
        "no cell",
    ),
    (
        "r_min_over_h",
        "Sweep overview: closest cell–particle approach",
        "r_min/H [–]",
        |s| s.r_min_over_h,
        "no cell or particle",
    ),
    (
        "n_l_final",
        "Sweep overview: bond fraction at the end",
        "N_L/N_L,0 at t_end [–]",
        |s| s.n_l_final,
        "no particle",
    ),
    (
        "t_detach",
        "Sweep overview: detachment time (first N_L = 0)",
        "t·u_max/H at detachment [–]",
        |s| s.t_detach,
        "never detached",
    ),
];

/// Writes `overview_<observable>.{png,svg}` under `root` (δp_max, r_min/H, final N_L/N_L,0, detachment time):
/// one bar per case in `cases` order (`name`, its summary if finished, whether it failed).
///
/// # Errors
/// [`CasesError::Output`] or [`CasesError::Io`].
pub fn write_overview_figures(
    root: &Path,
    cases: &[(String, Option<&Summary>, bool)],
) -> Result<FigureFiles, CasesError> {
    let mut files = Vec::new();
    for (stem, title, label, get, missing) in OVERVIEWS {
        let bars: Vec<OverviewBar> = cases
            .iter()
            .map(|(name, s, failed)| match (s, failed) {
                (Some(s), _) => (name.clone(), get(s)),
                (None, true) => (format!("{name} [failed]"), None),
                (None, false) => (format!("{name} [unfinished]"), None),
            })
            .collect();
        files.extend(write_figure(
            root,
            &format!("overview_{stem}"),
            &OverviewFigure {
                title: title.to_string(),
                value_label: label.to_string(),
                bars: &bars,
                missing: missing.to_string(),
            },
        )?);
    }
    Ok(files)
}

fn particle_shape_words(s: ParticleShape) -> (&'static str, &'static str) {
    match s {
        ParticleShape::Rectangle => ("rectangle", "rectangular"),
        ParticleShape::Circle => ("circle", "circular"),
    }
}

/// Writes the multi-case panels of a sweep: one figure per (cell shape, particle shape) with cell-over-particle
/// cases.
fn write_panels(root: &Path, cases: &[Case]) -> Result<FigureFiles, CasesError> {
    let mut groups: Vec<(CellShape, ParticleShape)> = Vec::new();
    for c in cases
        .iter()
        .filter(|c| c.cfg.scene == SceneKind::CellOverParticle)
    {
        if let (Some(cell), Some(p)) = (&c.cfg.cell, &c.cfg.particle)
            && !groups.contains(&(cell.shape, p.shape))
        {
            groups.push((cell.shape, p.shape));
        }
    }
    let mut files = Vec::new();
    for (cell_shape, pshape) in groups {
        let members: Vec<&Case> = cases
            .iter()
            .filter(|c| {
                c.cfg.scene == SceneKind::CellOverParticle
                    && c.cfg.cell.as_ref().is_some_and(|x| x.shape == cell_shape)
                    && c.cfg.particle.as_ref().is_some_and(|p| p.shape == pshape)
            })
            .collect();
        // curve labels: the thickness, with the case name where two cases share it in one column
        let label_of = |c: &Case| -> String {
            let p = c
                .cfg
                .particle
                .as_ref()
                .map_or((pshape, 0.0), |p| (p.shape, p.aspect_ratio));
            let mech = c.cfg.particle.as_ref().map(|p| p.mechanics);
            let twins = members
                .iter()
                .filter(|o| {
                    o.cfg
                        .particle
                        .as_ref()
                        .map(|q| (q.aspect_ratio, q.mechanics))
                        == Some((p.1, mech.unwrap_or(ParticleMechanics::Fixed)))
                })
                .count();
            let mut l = thickness_words(p.0, p.1);
            if twins > 1 {
                l.push_str(&format!(" ({})", c.name));
            }
            l
        };
        let mut keyed: Vec<(f64, String)> = members
            .iter()
            .map(|c| {
                (
                    c.cfg.particle.as_ref().map_or(0.0, |p| p.aspect_ratio),
                    label_of(c),
                )
            })
            .collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        keyed.dedup_by(|a, b| a.1 == b.1);
        let mut columns = Vec::new();
        for mech in [
            ParticleMechanics::Fixed,
            ParticleMechanics::Rigid,
            ParticleMechanics::Soft,
        ] {
            let mut in_col: Vec<&Case> = members
                .iter()
                .copied()
                .filter(|c| c.cfg.particle.as_ref().is_some_and(|p| p.mechanics == mech))
                .collect();
            if in_col.is_empty() {
                continue;
            }
            in_col.sort_by(|a, b| {
                let ar = |c: &Case| c.cfg.particle.as_ref().map_or(0.0, |p| p.aspect_ratio);
                ar(a).total_cmp(&ar(b))
            });
            let mut study_vals: Vec<&'static study::StudyValue> = Vec::new();
            for c in &in_col {
                for v in study::values_for(&c.cfg) {
                    if !study_vals.iter().any(|w| std::ptr::eq(*w, v)) {
                        study_vals.push(v);
                    }
                }
            }
            let curves = in_col
                .iter()
                .map(|c| {
                    let mut label = label_of(c);
                    let color = keyed.iter().position(|k| k.1 == label).unwrap_or(0);
                    if c.summary.is_none() {
                        let t = c.series.samples.last().map_or(0.0, |s| s.t_star);
                        label.push_str(&format!(", stopped at {}", study::short_number(t)));
                    }
                    Curve {
                        label,
                        color,
                        series: &c.series,
                    }
                })
                .collect();
            columns.push(PanelColumn {
                heading: format!("{} particles", mechanics_words(mech)),
                curves,
                study: study_vals,
            });
        }
        let (stem_shape, adj) = particle_shape_words(pshape);
        let base = members.first().and_then(|c| baseline_for(cases, &c.cfg));
        let t_end = members.iter().map(|c| c.cfg.run.t_end).fold(0.0, f64::max);
        let cell = cell_words(cell_shape);
        let mut cellcap = cell.to_string();
        if let Some(f) = cellcap.get_mut(0..1) {
            f.make_ascii_uppercase();
        }
        let n_h: Vec<String> = {
            let mut v: Vec<usize> = members.iter().map(|c| c.cfg.lattice.n_h).collect();
            v.sort_unstable();
            v.dedup();
            v.iter().map(|n| n.to_string()).collect()
        };
        let stem_cell = match cell_shape {
            CellShape::Circular => "circular",
            CellShape::Biconcave => "biconcave",
            CellShape::Bullet => "bullet",
            CellShape::Parachute => "parachute",
        };
        files.extend(write_figure(
            root,
            &format!("panels_{stem_cell}_cell_{stem_shape}_particles"),
            &PanelsFigure {
                title: format!(
                    "{cellcap} cell over {adj} particles: fixed, rigid and soft, by thickness"
                ),
                footnote: format!(
                    "sweep {} · {} cases · N_H = {}",
                    root.file_name()
                        .map_or(String::new(), |n| n.to_string_lossy().into_owned()),
                    members.len(),
                    n_h.join(", ")
                ),
                columns,
                baseline: base.map(|b| (&b.series, baseline_label(b))),
                t_end,
            },
        )?);
    }
    Ok(files)
}

/// Redraws every figure of a sweep directory: each case's figures (baseline: the sweep's Cell Alone case of the
/// same cell shape; with `honour_png_flag`, only for cases with `output.png = true`), the overview bar charts and
/// the multi-case panels.
///
/// # Errors
/// [`CasesError::Io`], [`CasesError::Parse`] for unreadable case files, [`CasesError::Output`].
pub fn redraw_sweep(root: &Path, honour_png_flag: bool) -> Result<FigureFiles, CasesError> {
    let cases = read_cases(root)?;
    let listed: Vec<(String, Option<&Summary>, bool)> = cases
        .iter()
        .map(|c| {
            (
                c.name.clone(),
                c.summary.as_ref(),
                c.status.as_deref() == Some("failed"),
            )
        })
        .collect();
    let mut files = write_overview_figures(root, &listed)?;
    files.extend(cases_and_panels(root, &cases, honour_png_flag)?);
    Ok(files)
}

/// Redraws each case's figures and the multi-case panels of a sweep directory (not the overview bar charts:
/// [`write_overview_figures`]); see [`redraw_sweep`].
///
/// # Errors
/// As [`redraw_sweep`].
pub fn redraw_sweep_cases(root: &Path, honour_png_flag: bool) -> Result<FigureFiles, CasesError> {
    cases_and_panels(root, &read_cases(root)?, honour_png_flag)
}

fn cases_and_panels(
    root: &Path,
    cases: &[Case],
    honour_png_flag: bool,
) -> Result<FigureFiles, CasesError> {
    let mut files = Vec::new();
    for c in cases {
        if honour_png_flag && !c.cfg.output.png {
            continue;
        }
        let base = baseline_for(cases, &c.cfg).filter(|b| b.dir != c.dir);
        let shapes = ShapeRecord::read(&c.dir)?;
        files.extend(write_run_figures(
            &c.dir,
            &c.cfg,
            &c.series,
            shapes.as_ref(),
            base.map(|b| (&b.series, baseline_label(b))),
            c.summary.is_none().then_some("unfinished"),
        )?);
    }
    files.extend(write_panels(root, cases)?);
    Ok(files)
}

/// Redraws the figures of a run directory or a sweep directory from its files and returns the paths written.
///
/// A run directory's baseline is the Cell Alone case of the same cell shape among its siblings when its parent is
/// a sweep directory (has `overview.csv`), else none (the study's Cell Alone mark stands for it).
///
/// # Errors
/// [`CasesError::OutOfRange`] naming `DIR` when `dir` is neither a run nor a sweep directory (nothing is written);
/// [`CasesError::Io`] or [`CasesError::Parse`] for unreadable files; [`CasesError::Output`] on drawing failures.
pub fn redraw(dir: &Path) -> Result<FigureFiles, CasesError> {
    if is_run_dir(dir) {
        let c = read_case(dir)?;
        let shapes = ShapeRecord::read(dir)?;
        let siblings = match dir.parent() {
            Some(p) if p.join("overview.csv").is_file() => read_cases(p).unwrap_or_default(),
            _ => Vec::new(),
        };
        let base = baseline_for(&siblings, &c.cfg).filter(|b| b.name != c.name);
        let note = (c.summary.is_none()).then_some("unfinished");
        return write_run_figures(
            dir,
            &c.cfg,
            &c.series,
            shapes.as_ref(),
            base.map(|b| (&b.series, baseline_label(b))),
            note,
        );
    }
    let has_cases = dir.is_dir()
        && std::fs::read_dir(dir)
            .map_err(|e| CasesError::io(dir, e))?
            .filter_map(|e| e.ok())
            .any(|e| is_run_dir(&e.path()));
    if has_cases {
        return redraw_sweep(dir, false);
    }
    Err(CasesError::range(
        "DIR",
        dir.display(),
        "a run directory (config.toml and timeseries.csv, as `capillary run` writes) or a sweep directory \
         (subdirectories that are run directories, as `capillary sweep` writes)",
    ))
}
