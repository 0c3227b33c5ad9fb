//! The run loop: validate, print and save the parameter table, (pre-relax bullet/parachute cells, cached), build
//! the scene, step to `run.t_end` while sampling the observables, writing VTK snapshots and atomic checkpoints,
//! then write the time series, summary and figures. [`run_case`] resumes from `checkpoint.json` bitwise
//! identically; [`run_sweep`] runs cases in parallel and skips finished ones.
//!
//! Nothing is written before the configuration has been validated, so bad input overwrites nothing.

use crate::config::{CellShape, SceneConfig, SceneKind};
use crate::error::CasesError;
use crate::observables::{Summary, TimeSeries};
use crate::output::atomic::write_atomic;
#[cfg(feature = "plots")]
use crate::output::plot::ShapeSnapshot;
use crate::output::vtk::PvdCollection;
use crate::output::{RunOutput, SUMMARY_FILE};
use crate::scene::{BuildOptions, Scene, SceneState};
use crate::table::ParameterTable;
use ibm_mls::Pt2;
use lbm_core::Threads;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// File name of the checkpoint in the run directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";

/// Number of shape snapshots drawn in `shapes.png` (evenly spaced in time, both ends included).
pub const SHAPE_SNAPSHOTS: usize = 6;

/// Options of a run that are not physics.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Run directory (`out/<scene>/` by default in the CLI).
    pub out_dir: PathBuf,
    /// Continue from `checkpoint.json` if present.
    pub resume: bool,
    /// Fluid kernel threads (None: the lbm-core default).
    pub threads: Option<Threads>,
    /// Directory of cached pre-relaxed cell shapes (None: `<out_dir>/../.cache`).
    pub cache_dir: Option<PathBuf>,
    /// Stop after this many steps in this invocation (testing checkpoints; None: run to the end).
    pub max_steps: Option<u64>,
    /// Report per-stage wall-clock times at the end (`--profile`).
    pub profile: bool,
}

/// Progress information passed to the callback.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Steps done.
    pub step: u64,
    /// Steps in the run.
    pub total: u64,
    /// Advective time reached.
    pub t_star: f64,
    /// Target advective time.
    pub t_end: f64,
}

/// What a run reports through its callback.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum RunEvent {
    /// The parameter table (print it).
    Table(String),
    /// A message (pre-relaxation, resume, cache hits).
    Message(String),
    /// Progress (called every few hundred steps).
    Progress(Progress),
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Checkpoint {
    scene: SceneState,
    series: TimeSeries,
    pvd: PvdCollection,
    snapshots: Vec<(f64, Vec<Vec<[f64; 2]>>)>,
}

fn to_pairs(o: &[Vec<Pt2>]) -> Vec<Vec<[f64; 2]>> {
    o.iter()
        .map(|v| v.iter().map(|p| [p.x, p.y]).collect())
        .collect()
}

fn every(steps_per_unit: f64, interval: f64) -> Option<u64> {
    (interval > 0.0).then(|| ((interval * steps_per_unit).round() as u64).max(1))
}

pub use crate::provenance::fnv1a;

/// The pre-relaxed shape of a bullet (from circular) or parachute (from biconcave) cell: the cell alone is run in
/// the same flow for `cell.relax_time` and its final outline, relative to the centroid, is returned. Cached in
/// `cache_dir` under a hash of the configuration parts that determine it.
///
/// # Errors
/// Errors of the relaxation run; I/O errors of the cache.
pub fn prerelaxed_shape(
    cfg: &SceneConfig,
    cache_dir: &Path,
    events: &mut dyn FnMut(RunEvent),
) -> Result<Option<Vec<Pt2>>, CasesError> {
    let Some(cell) = &cfg.cell else {
        return Ok(None);
    };
    let base = match cell.shape {
        CellShape::Bullet => CellShape::Circular,
        CellShape::Parachute => CellShape::Biconcave,
        _ => return Ok(None),
    };
    let mut rc = cfg.clone();
    rc.scene = SceneKind::CellAlone;
    rc.particle = None;
    rc.adhesion = None;
    rc.name = format!("{}_prerelax", cfg.name);
    let mut c = cell.clone();
    c.shape = base;
    rc.cell = Some(c);
    rc.run.t_end = cell.relax_time;
    // the key covers everything that shapes the relaxed cell, not the output settings or the name
    let key_src = format!(
        "{:?}|{:?}|{:?}|{:?}|{:?}",
        rc.channel, rc.lattice, rc.cell, rc.ibm, rc.contact
    );
    let key = format!("{:016x}", fnv1a(key_src.as_bytes()));
    let path = cache_dir.join(format!("prerelaxed_{key}.json"));
    if let Ok(text) = std::fs::read_to_string(&path)
        && let Ok(v) = serde_json::from_str::<Vec<[f64; 2]>>(&text)
    {
        events(RunEvent::Message(format!(
            "pre-relaxed {:?} cell from cache {}",
            cell.shape,
            path.display()
        )));
        return Ok(Some(v.iter().map(|p| Pt2::new(p[0], p[1])).collect()));
    }
    events(RunEvent::Message(format!(
        "pre-relaxing a {:?} cell for t·u_max/H = {} to make the {:?} shape",
        base, cell.relax_time, cell.shape
    )));
    let mut scene = Scene::build(&rc, &BuildOptions::default())?;
    let conv = scene.units;
    let total = crate::table::total_steps(&rc, &conv);
    for _ in 0..total {
        scene.step()?;
    }
    let rel = scene.cell_shape_relative().unwrap_or_default();
    let pairs: Vec<[f64; 2]> = rel.iter().map(|p| [p.x, p.y]).collect();
    let text = serde_json::to_string(&pairs).map_err(|e| CasesError::Output {
        what: "pre-relaxed cache".into(),
        message: e.to_string(),
    })?;
    write_atomic(&path, text.as_bytes())?;
    Ok(Some(rel))
}

fn write_vtk(
    scene: &Scene,
    out: &RunOutput,
    index: usize,
    pvd: &mut PvdCollection,
) -> Result<(), CasesError> {
    // SI fields on the grid and the bodies, the .pvd time in seconds (output::snapshot)
    crate::output::snapshot::write_snapshot(scene, out, index, pvd)
}

/// Runs one case to `run.t_end` (or `opts.max_steps` more steps), writing the run directory.
///
/// # Errors
/// Validation errors before anything is written; physics, I/O and output errors afterwards.
pub fn run_case(
    cfg: &SceneConfig,
    opts: &RunOptions,
    events: &mut dyn FnMut(RunEvent),
) -> Result<Summary, CasesError> {
    let conv = cfg.validate()?;
    let table = ParameterTable::new(cfg, &conv)?;
    events(RunEvent::Table(table.to_markdown()));
    #[cfg(not(feature = "plots"))]
    if cfg.output.png {
        events(RunEvent::Message(
            "figures skipped: capillary-cases was built without its `plots` feature".into(),
        ));
    }
    let provenance = crate::provenance::Provenance::of(cfg)?;
    let out = RunOutput::new(&opts.out_dir).with_provenance(provenance.clone());
    out.write_config(cfg)?;
    out.write_provenance()?;
    out.write_table(&table)?;
    let cache = opts.cache_dir.clone().unwrap_or_else(|| {
        opts.out_dir
            .parent()
            .unwrap_or(Path::new("."))
            .join(".cache")
    });
    let prerelaxed = prerelaxed_shape(cfg, &cache, events)?;
    let mut scene = Scene::build(
        cfg,
        &BuildOptions {
            threads: opts.threads,
            prerelaxed_cell: prerelaxed,
        },
    )?;
    if opts.profile {
        scene.enable_profile();
    }
    let total = crate::table::total_steps(cfg, &conv);
    let spu = conv.steps_for_convective_time(1.0);
    let sample_every = every(spu, cfg.run.sample_every).unwrap_or(1);
    let vtk_every = if cfg.output.vtk {
        every(spu, cfg.run.vtk_every)
    } else {
        None
    };
    let ckpt_every = every(spu, cfg.run.checkpoint_every);
    let snap_every = (total / (SHAPE_SNAPSHOTS as u64 - 1)).max(1);

    let mut series = TimeSeries::default();
    let mut pvd = PvdCollection::default();
    let mut snapshots: Vec<(f64, Vec<Vec<[f64; 2]>>)> = Vec::new();
    let ckpt_path = out.path(CHECKPOINT_FILE);
    if opts.resume && ckpt_path.is_file() {
        let text =
            std::fs::read_to_string(&ckpt_path).map_err(|e| CasesError::io(&ckpt_path, e))?;
        let ck: Checkpoint = serde_json::from_str(&text).map_err(|e| CasesError::Parse {
            origin: ckpt_path.display().to_string(),
            message: e.to_string(),
        })?;
        scene.restore(ck.scene)?;
        series = ck.series;
        pvd = ck.pvd;
        snapshots = ck.snapshots;
        events(RunEvent::Message(format!(
            "resumed at step {} (t·u_max/H = {:.4})",
            scene.steps(),
            scene.t_star()
        )));
    } else {
        series.push(scene.sample());
        snapshots.push((0.0, to_pairs(&scene.outlines())));
        if vtk_every.is_some() {
            scene.refresh_fields();
            write_vtk(&scene, &out, 0, &mut pvd)?;
        }
    }
    let started = Instant::now();
    let first_step = scene.steps();
    let stop = opts
        .max_steps
        .map_or(total, |m| (scene.steps() + m).min(total));
    let report_every = (total / 500).clamp(1, 2000);
    while scene.steps() < stop {
        if let Err(e) = scene.step() {
            // Leave what was computed readable (time series, shapes up to the failure), then report when.
            let (step, t_star) = (scene.steps(), scene.t_star());
            snapshots.push((t_star, to_pairs(&scene.outlines())));
            let _ = out.write_time_series(&series);
            #[cfg(feature = "plots")]
            if cfg.output.png {
                let _ = write_shapes(&out, cfg, &snapshots, "shapes up to the failure");
            }
            let hint = crate::table::failure_hint(cfg, &conv, &e);
            return Err(CasesError::Stopped {
                step,
                t_star,
                cause: Box::new(e),
                hint,
            });
        }
        let n = scene.steps();
        if n.is_multiple_of(sample_every) || n == total {
            series.push(scene.sample());
        }
        if n.is_multiple_of(snap_every) || n == total {
            snapshots.push((scene.t_star(), to_pairs(&scene.outlines())));
        }
        if let Some(v) = vtk_every
            && (n.is_multiple_of(v) || n == total)
        {
            let index = pvd.entries.iter().filter(|e| e.1 == 0).count();
            scene.refresh_fields();
            write_vtk(&scene, &out, index, &mut pvd)?;
        }
        if let Some(c) = ckpt_every
            && n.is_multiple_of(c)
            && n < total
        {
            write_checkpoint(&out, &scene, &series, &pvd, &snapshots)?;
            out.write_time_series(&series)?;
        }
        if n.is_multiple_of(report_every) || n == stop {
            events(RunEvent::Progress(Progress {
                step: n,
                total,
                t_star: scene.t_star(),
                t_end: cfg.run.t_end,
            }));
        }
    }
    out.write_time_series(&series)?;
    let mut summary = series.summary(&cfg.name);
    summary.wall_seconds = started.elapsed().as_secs_f64();
    summary.provenance = Some(provenance);
    summary.parameters = Some(crate::provenance::ResolvedParameters::of(&table));
    if let Some(p) = scene.profile() {
        let tot: f64 = p.iter().map(|x| x.1).sum::<f64>().max(1e-12);
        let mut msg = format!(
            "profile over {} steps ({:.2} s in Scene::step):",
            scene.steps() - first_step,
            tot
        );
        for (name, secs) in p {
            msg.push_str(&format!(
                "\n  {name:<12} {secs:9.3} s  {:5.1} %",
                100.0 * secs / tot
            ));
        }
        let nodes = scene.fluid.lattice().len() as f64;
        msg.push_str(&format!(
            "\n  fluid throughput {:.1} MLUPS",
            nodes * (scene.steps() - first_step) as f64 / p[4].1.max(1e-12) / 1e6
        ));
        events(RunEvent::Message(msg));
    }
    if scene.steps() < total {
        // interrupted on purpose (max_steps): leave a checkpoint, no summary
        write_checkpoint(&out, &scene, &series, &pvd, &snapshots)?;
        return Ok(summary);
    }
    #[cfg(feature = "plots")]
    if cfg.output.png {
        out.write_time_series_png(&series, &format!("{} — time series", cfg.name))?;
        write_shapes(&out, cfg, &snapshots, "shapes")?;
    }
    out.write_summary(&summary)?;
    let _ = std::fs::remove_file(&ckpt_path);
    Ok(summary)
}

/// Draws `shapes.png` from the outline snapshots (nothing for a scene without bodies).
#[cfg(feature = "plots")]
fn write_shapes(
    out: &RunOutput,
    cfg: &SceneConfig,
    snapshots: &[(f64, Vec<Vec<[f64; 2]>>)],
    title: &str,
) -> Result<(), CasesError> {
    let snaps: Vec<ShapeSnapshot> = snapshots
        .iter()
        .map(|(t, o)| ShapeSnapshot {
            t_star: *t,
            outlines: o
                .iter()
                .map(|v| v.iter().map(|p| Pt2::new(p[0], p[1])).collect())
                .collect(),
        })
        .collect();
    if snaps.iter().any(|s| !s.outlines.is_empty()) {
        out.write_shapes_png(
            &snaps,
            cfg.channel.length_ratio,
            &format!("{} — {title}", cfg.name),
        )?;
    }
    Ok(())
}

fn write_checkpoint(
    out: &RunOutput,
    scene: &Scene,
    series: &TimeSeries,
    pvd: &PvdCollection,
    snapshots: &[(f64, Vec<Vec<[f64; 2]>>)],
) -> Result<(), CasesError> {
    let ck = Checkpoint {
        scene: scene.state(),
        series: series.clone(),
        pvd: pvd.clone(),
        snapshots: snapshots.to_vec(),
    };
    let text = serde_json::to_string(&ck).map_err(|e| CasesError::Output {
        what: "checkpoint".into(),
        message: e.to_string(),
    })?;
    write_atomic(&out.path(CHECKPOINT_FILE), text.as_bytes())
}

/// Outcome of one sweep case.
#[derive(Debug)]
pub enum CaseOutcome {
    /// Run now.
    Done(Summary),
    /// Skipped: `summary.json` already present.
    Skipped(Summary),
    /// Failed with this error.
    Failed(CasesError),
}

/// Runs sweep cases under `root/<case>/` with at most `parallel` at once (rayon), skipping finished cases.
/// Cases run with a serial fluid kernel (the parallelism is across cases). Resumes interrupted cases from their
/// checkpoints.
pub fn run_sweep(
    cases: &[SceneConfig],
    root: &Path,
    parallel: usize,
    on_case: &(dyn Fn(&str, &CaseOutcome) + Sync),
) -> Vec<(String, CaseOutcome)> {
    use rayon::prelude::*;
    let work = |c: &SceneConfig| -> (String, CaseOutcome) {
        let dir = root.join(&c.name);
        let out = RunOutput::new(&dir);
        let outcome = if out.is_finished() {
            match out.read_summary() {
                Ok(s) => CaseOutcome::Skipped(s),
                Err(e) => CaseOutcome::Failed(e),
            }
        } else {
            let opts = RunOptions {
                out_dir: dir,
                resume: true,
                threads: Some(Threads::Serial),
                cache_dir: Some(root.join(".cache")),
                max_steps: None,
                profile: false,
            };
            match run_case(c, &opts, &mut |_| {}) {
                Ok(s) => CaseOutcome::Done(s),
                Err(e) => CaseOutcome::Failed(e),
            }
        };
        on_case(&c.name, &outcome);
        (c.name.clone(), outcome)
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(parallel.max(1))
        .build();
    match pool {
        Ok(p) => p.install(|| cases.par_iter().map(work).collect()),
        Err(_) => cases.iter().map(work).collect(),
    }
}

/// Observables drawn across a sweep by [`write_sweep_overview`]: file stem, axis label, summary getter, and what a
/// missing value means.
#[cfg(feature = "plots")]
type OverviewSpec = (
    &'static str,
    &'static str,
    fn(&Summary) -> Option<f64>,
    &'static str,
);

#[cfg(feature = "plots")]
const OVERVIEWS: [OverviewSpec; 4] = [
    (
        "delta_p_max",
        "δp max (cell stretching)",
        |s| s.delta_p_max,
        "no cell",
    ),
    (
        "r_min_over_h",
        "r_min / H (closest cell–particle approach)",
        |s| s.r_min_over_h,
        "no cell or particle",
    ),
    (
        "n_l_final",
        "N_L / N_L,0 at t_end",
        |s| s.n_l_final,
        "no particle",
    ),
    (
        "t_detach",
        "detachment time t·u_max/H (N_L = 0)",
        |s| s.t_detach,
        "never detached",
    ),
];

/// Writes the overview of a sweep under `root`: `overview.csv` (one row per case: status, every summary number, the
/// provenance of the run that made it (`code`, `git_commit`, `config_hash`; for a failed case this build's code and
/// commit), and for a failed case the simulated time `t_stopped` it stopped at and the error)
/// and, with the `plots` feature, one bar chart per observable (`overview_<observable>.png`: δp max, r_min/H, final
/// N_L, detachment time).
/// Failed cases are listed with their error in the CSV and without a bar in the figures.
///
/// # Errors
/// [`CasesError::Output`] on write or drawing failures.
pub fn write_sweep_overview(
    root: &Path,
    results: &[(String, CaseOutcome)],
) -> Result<(), CasesError> {
    use std::fmt::Write as _;
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.6e}"));
    // provenance columns: the code and commit that made each case (a skipped case keeps its own), its config hash
    let build = crate::provenance::Provenance::of_build();
    let prov_cols = |p: &crate::provenance::Provenance, hash: &str| {
        let m = p.metadata();
        format!("{},{},{hash}", m[0].1, m[1].1).replace('\n', " ")
    };
    let mut csv = String::from(
        "case,status,delta_p_max,t_delta_p_max,delta_p_final,r0_over_h,r_min_over_h,t_detach,n_l_final,n_l_max,wall_seconds,t_stopped,code,git_commit,config_hash,error\n",
    );
    for (name, o) in results {
        match o {
            CaseOutcome::Done(s) | CaseOutcome::Skipped(s) => {
                let prov = match &s.provenance {
                    Some(p) => prov_cols(p, &p.config_hash),
                    None => ",,".into(),
                };
                let _ = writeln!(
                    csv,
                    "{name},{},{},{},{},{},{},{},{},{},{:.1},,{prov},",
                    if matches!(o, CaseOutcome::Done(_)) {
                        "done"
                    } else {
                        "skipped"
                    },
                    opt(s.delta_p_max),
                    opt(s.t_delta_p_max),
                    opt(s.delta_p_final),
                    opt(s.r0_over_h),
                    opt(s.r_min_over_h),
                    opt(s.t_detach),
                    opt(s.n_l_final),
                    opt(s.n_l_max),
                    s.wall_seconds
                );
            }
            CaseOutcome::Failed(e) => {
                let msg = e.to_string().replace([',', '\n'], ";");
                let t = match e {
                    CasesError::Stopped { t_star, .. } => format!("{t_star:.4}"),
                    _ => String::new(),
                };
                let _ = writeln!(
                    csv,
                    "{name},failed,,,,,,,,,,{t},{},{msg}",
                    prov_cols(&build, "")
                );
            }
        }
    }
    write_atomic(&root.join("overview.csv"), csv.as_bytes())?;
    #[cfg(feature = "plots")]
    for (stem, label, get, missing) in OVERVIEWS {
        let bars: Vec<crate::output::plot::OverviewBar> = results
            .iter()
            .map(|(name, o)| match o {
                CaseOutcome::Done(s) | CaseOutcome::Skipped(s) => (name.clone(), get(s)),
                CaseOutcome::Failed(_) => (format!("{name} [failed]"), None),
            })
            .collect();
        let png = crate::output::plot::overview_png(
            &bars,
            &format!("sweep overview: {label}"),
            label,
            missing,
        )?;
        crate::output::plot::write_png(
            &root.join(format!("overview_{stem}.png")),
            &crate::output::png_with_provenance(&png, Some(&build))?,
        )?;
    }
    Ok(())
}

/// Whether a run directory holds a finished run.
pub fn is_finished(dir: &Path) -> bool {
    dir.join(SUMMARY_FILE).is_file()
}
