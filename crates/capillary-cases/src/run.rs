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
use crate::output::figdata::{OutlineSnapshot, ShapeRecord};
use crate::output::vtk::{GridField, ImageGeometry, PvdCollection, write_vti, write_vtp};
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
    let lat = scene.fluid.lattice();
    let dx = scene.units.dx();
    let geom = ImageGeometry {
        nx: lat.nx,
        ny: lat.ny,
        spacing: dx,
        origin: [0.0, 0.0],
    };
    // physical fields: velocity [m/s], pressure deviation [Pa] from p_ref, force density in lu
    let vel: Vec<_> = scene
        .fluid
        .velocity()
        .iter()
        .map(|u| u * scene.units.velocity_to_physical(1.0))
        .collect();
    let p: Vec<f64> = scene
        .fluid
        .density()
        .iter()
        .map(|r| scene.units.pressure_to_physical((r - 1.0) / 3.0))
        .collect();
    let fname = format!("vtk/fluid_{index:05}.vti");
    write_vti(
        &out.path(&fname),
        &geom,
        &[
            ("velocity", GridField::Vector(&vel)),
            ("pressure", GridField::Scalar(&p)),
            ("density_lu", GridField::Scalar(scene.fluid.density())),
        ],
    )?;
    let t = scene.t_star();
    pvd.push(t, 0, fname);
    let outlines: Vec<Vec<Pt2>> = scene
        .outlines()
        .iter()
        .map(|o| {
            o.iter()
                .map(|q| Pt2::new(q.x * scene.units.phys_h(), q.y * scene.units.phys_h()))
                .collect()
        })
        .collect();
    if !outlines.is_empty() {
        let refs: Vec<&[Pt2]> = outlines.iter().map(|o| o.as_slice()).collect();
        let bname = format!("vtk/bodies_{index:05}.vtp");
        write_vtp(&out.path(&bname), &refs)?;
        pvd.push(t, 1, bname);
    }
    pvd.write(&out.path("run.pvd"))
}

trait PhysH {
    fn phys_h(&self) -> f64;
}
impl PhysH for lbm_core::units::UnitConverter {
    fn phys_h(&self) -> f64 {
        self.scales().phys_length
    }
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
    let out = RunOutput::new(&opts.out_dir);
    out.write_config(cfg)?;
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
            let note = format!("up to the failure at t·u_max/H = {t_star:.2}");
            let _ = write_figures(&out, cfg, &series, &snapshots, Some(&note));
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
    write_figures(&out, cfg, &series, &snapshots, None)?;
    out.write_summary(&summary)?;
    let _ = std::fs::remove_file(&ckpt_path);
    Ok(summary)
}

/// Writes `shapes.json` (the outline snapshots, for a scene with bodies) and, with `output.png`, the run's
/// figures (`timeseries.{png,svg}`, `shapes.{png,svg}`; `note` is appended to their titles).
fn write_figures(
    out: &RunOutput,
    cfg: &SceneConfig,
    series: &TimeSeries,
    snapshots: &[(f64, Vec<Vec<[f64; 2]>>)],
    note: Option<&str>,
) -> Result<(), CasesError> {
    let n = snapshots.iter().map(|s| s.1.len()).max().unwrap_or(0);
    let names: &[&str] = match cfg.scene {
        SceneKind::CellOverParticle => &["cell", "particle"],
        SceneKind::CellAlone => &["cell"],
        SceneKind::ParticleAlone => &["particle"],
        SceneKind::ChannelPoiseuille => &[],
    };
    let record = (n > 0).then(|| ShapeRecord {
        bodies: (0..n)
            .map(|k| {
                names
                    .get(k)
                    .map_or_else(|| format!("body {}", k + 1), |s| s.to_string())
            })
            .collect(),
        length_ratio: cfg.channel.length_ratio,
        t_end: cfg.run.t_end,
        snapshots: snapshots
            .iter()
            .map(|(t, o)| OutlineSnapshot {
                t_star: *t,
                outlines: o.clone(),
            })
            .collect(),
    });
    if let Some(r) = &record {
        r.write(out.root())?;
    }
    if cfg.output.png {
        // drawn from the text of timeseries.csv, so that `capillary plot` redraws the same figures
        let drawn = crate::output::figdata::parse_time_series(&series.to_csv(), "timeseries.csv")?;
        crate::output::plot::redraw::write_run_figures(
            out.root(),
            cfg,
            &drawn,
            record.as_ref(),
            None,
            note,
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

/// Writes the overview of a sweep under `root`: `overview.csv` (one row per case: status, every summary number, and
/// for a failed case the simulated time `t_stopped` it stopped at and the error)
/// and one bar chart per observable (`overview_<observable>.{png,svg}`: δp max, r_min/H, final N_L, detachment
/// time); then redraws each case's figures with the Cell Alone case of its cell shape as baseline and the
/// multi-case panels (`panels_*.{png,svg}`, [`crate::output::plot::PanelsFigure`]).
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
    let mut csv = String::from(
        "case,status,delta_p_max,t_delta_p_max,delta_p_final,r0_over_h,r_min_over_h,t_detach,n_l_final,n_l_max,wall_seconds,t_stopped,error\n",
    );
    for (name, o) in results {
        match o {
            CaseOutcome::Done(s) | CaseOutcome::Skipped(s) => {
                let _ = writeln!(
                    csv,
                    "{name},{},{},{},{},{},{},{},{},{},{:.1},,",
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
                let _ = writeln!(csv, "{name},failed,,,,,,,,,,{t},{msg}");
            }
        }
    }
    write_atomic(&root.join("overview.csv"), csv.as_bytes())?;
    let listed: Vec<(String, Option<&Summary>, bool)> = results
        .iter()
        .map(|(name, o)| match o {
            CaseOutcome::Done(s) | CaseOutcome::Skipped(s) => (name.clone(), Some(s), false),
            CaseOutcome::Failed(_) => (name.clone(), None, true),
        })
        .collect();
    crate::output::plot::redraw::write_overview_figures(root, &listed)?;
    crate::output::plot::redraw::redraw_sweep_cases(root, true)?;
    Ok(())
}

/// Whether a run directory holds a finished run.
pub fn is_finished(dir: &Path) -> bool {
    dir.join(SUMMARY_FILE).is_file()
}
