//! The run loop: validate, print and save the parameter table, (pre-relax bullet/parachute cells, cached), build
//! the scene, step to `run.t_end` while sampling the observables, writing VTK snapshots and atomic checkpoints,
//! then write the time series, summary and figures. [`run_case`] resumes from `checkpoint.json` bitwise
//! identically; [`run_sweep`] runs cases in parallel and skips finished ones.
//!
//! Nothing is written before the configuration has been validated, so bad input overwrites nothing.
//!
//! # One configuration per directory
//! A run directory belongs to one configuration: [`OWNER_FILE`] holds its
//! [`crate::provenance::config_hash`], and a checkpoint carries the hash and the canonical configuration.
//! [`run_case`] refuses ([`CasesError::Refused`], the message lists the fields that differ, e.g.
//! `` `cell.ca`: 1e-3 (checkpoint) vs 2e-3 (now) ``) to write into a directory holding a run of another
//! configuration unless [`RunOptions::force`] is set, which first removes the run outputs ([`clear_run_outputs`]);
//! a rerun of the same configuration replaces the old outputs the same way, so no stale figure, VTK frame or
//! summary survives. `--resume`:
//! - with a checkpoint of the same configuration continues it bitwise; only `run.t_end` may differ, and not end
//!   before the checkpoint's step;
//! - with a checkpoint of another configuration is refused;
//! - without a checkpoint starts from step 0 and says so ([`RunEvent::Message`]);
//! - on a finished run of the same configuration does nothing and returns its summary (and says so).
//!
//! # Interruption
//! [`RunOptions::stop`] is polled after every step: when set, the run finishes the step, writes a checkpoint and the
//! time series and returns [`CasesError::Interrupted`] (the CLI sets it on SIGINT/SIGTERM).

use crate::config::{CellShape, SceneConfig, SceneKind};
use crate::error::CasesError;
use crate::observables::{Summary, TimeSeries};
use crate::output::atomic::write_atomic;
use crate::output::figdata::{OutlineSnapshot, ShapeRecord};
use crate::output::vtk::PvdCollection;
use crate::output::{RunOutput, SUMMARY_FILE};
use crate::scene::{BuildOptions, Scene, SceneState};
use crate::table::ParameterTable;
use ibm_mls::Pt2;
use lbm_core::Threads;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Marker file of a run directory: the [`crate::provenance::config_hash`] of the configuration it belongs to.
pub const OWNER_FILE: &str = "config.hash";

/// Top-level files a run writes (with [`OWNER_FILE`]); [`clear_run_outputs`] removes them and the VTK frames.
pub const RUN_OUTPUTS: &[&str] = &[
    "config.toml",
    "parameters.md",
    "parameters.csv",
    "timeseries.csv",
    "summary.json",
    "timeseries.png",
    "timeseries.svg",
    "shapes.png",
    "shapes.svg",
    "run.pvd",
    "bodies.csv",
    "passages.csv",
    crate::output::PROVENANCE_FILE,
    crate::output::figdata::SHAPES_FILE,
    CHECKPOINT_FILE,
    OWNER_FILE,
];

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
    /// Members of the team of threads that runs the scene's coupled step (`--team`; 0 or 1: one thread; at most
    /// [`lbm_core::team::MAX_TEAM_SIZE`], a larger value is refused as `CasesError::OutOfRange` naming `team`
    /// before anything is written). Results do not depend on it.
    pub team: usize,
    /// Directory of cached pre-relaxed cell shapes (None: `<out_dir>/../.cache`).
    pub cache_dir: Option<PathBuf>,
    /// Stop after this many steps in this invocation (testing checkpoints; None: run to the end).
    pub max_steps: Option<u64>,
    /// Report per-stage wall-clock times at the end (`--profile`).
    pub profile: bool,
    /// Remove the run outputs of whatever run the directory holds before starting (`--force`), instead of
    /// refusing a directory of another configuration.
    pub force: bool,
    /// Polled after every step: when it reads `true` the run writes a checkpoint and the time series and returns
    /// [`CasesError::Interrupted`] (None: never).
    pub stop: Option<Arc<AtomicBool>>,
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
    /// [`crate::provenance::config_hash`] of the configuration that wrote it.
    #[serde(default)]
    config_hash: Option<String>,
    /// [`crate::provenance::canonical_config`] of that configuration (for the list of differing fields).
    #[serde(default)]
    config: Option<String>,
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
    if path.exists() {
        match read_cached_shape(&path) {
            Ok(v) => {
                events(RunEvent::Message(format!(
                    "pre-relaxed {:?} cell from cache {}",
                    cell.shape,
                    path.display()
                )));
                return Ok(Some(v));
            }
            Err(why) => events(RunEvent::Message(format!(
                "pre-relaxation cache {} is corrupt ({why}): recomputing it",
                path.display()
            ))),
        }
    }
    events(RunEvent::Message(format!(
        "pre-relaxing a {:?} cell for t·u_max/H = {} to make the {:?} shape",
        base, cell.relax_time, cell.shape
    )));
    let mut scene = Scene::build(&rc, &BuildOptions::default())?;
    let conv = *scene.units();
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

/// Reads a cached pre-relaxed outline: a JSON array of at least 3 finite `[x, y]` points.
fn read_cached_shape(path: &Path) -> Result<Vec<Pt2>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let v: Vec<[f64; 2]> = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    if v.len() < 3 {
        return Err(format!("{} points, need at least 3", v.len()));
    }
    if v.iter().flatten().any(|x| !x.is_finite()) {
        return Err("non-finite coordinates".into());
    }
    Ok(v.iter().map(|p| Pt2::new(p[0], p[1])).collect())
}

/// Flattens a TOML document into `(dotted key, value)` pairs, floats in scientific notation (arrays of
/// scalars stay one value).
pub fn flatten_toml(text: &str) -> Result<std::collections::BTreeMap<String, String>, String> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut std::collections::BTreeMap<String, String>) {
        match v {
            toml::Value::Table(t) => {
                for (k, x) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, x, out);
                }
            }
            toml::Value::Float(x) => {
                out.insert(prefix.to_string(), crate::error::sci(*x));
            }
            toml::Value::Array(a) => {
                let items: Vec<String> = a
                    .iter()
                    .map(|x| match x {
                        toml::Value::Float(f) => crate::error::sci(*f),
                        o => o.to_string(),
                    })
                    .collect();
                out.insert(prefix.to_string(), format!("[{}]", items.join(", ")));
            }
            other => {
                out.insert(prefix.to_string(), other.to_string());
            }
        }
    }
    let t: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    let mut out = std::collections::BTreeMap::new();
    walk("", &toml::Value::Table(t), &mut out);
    Ok(out)
}

/// The fields that differ between two configurations (TOML texts), as
/// `` `cell.ca`: 1e-3 (<old_label>) vs 2e-3 (now) `` lines, in key order; `(absent)` for a missing key.
///
/// # Errors
/// The parser message if either text is not TOML.
pub fn config_diff(old: &str, new: &str, old_label: &str) -> Result<Vec<String>, String> {
    let a = flatten_toml(old)?;
    let b = flatten_toml(new)?;
    let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
    Ok(keys
        .into_iter()
        .filter(|k| a.get(*k) != b.get(*k))
        .map(|k| {
            format!(
                "`{k}`: {} ({old_label}) vs {} (now)",
                a.get(k).map_or("(absent)", String::as_str),
                b.get(k).map_or("(absent)", String::as_str)
            )
        })
        .collect())
}

fn diff_list(d: &[String]) -> String {
    const MAX: usize = 12;
    let mut s = d.iter().take(MAX).cloned().collect::<Vec<_>>().join("; ");
    if d.len() > MAX {
        s.push_str(&format!("; and {} more", d.len() - MAX));
    }
    s
}

/// Whether `dir` holds outputs of a run (any of [`RUN_OUTPUTS`] or a VTK frame).
pub fn holds_run(dir: &Path) -> bool {
    RUN_OUTPUTS.iter().any(|f| dir.join(f).exists()) || !vtk_frames(dir).is_empty()
}

/// The VTK frames `vtk/fluid_<n>.vti` and `vtk/bodies_<n>.vtp` in `dir` with their index `n`.
fn vtk_frames(dir: &Path) -> Vec<(usize, PathBuf)> {
    let Ok(rd) = std::fs::read_dir(dir.join("vtk")) else {
        return Vec::new();
    };
    rd.flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let stem = name
                .strip_prefix("fluid_")
                .or_else(|| name.strip_prefix("bodies_"))
                .or_else(|| name.strip_prefix("bonds_"))?;
            let idx = stem.split('.').next()?.parse::<usize>().ok()?;
            Some((idx, e.path()))
        })
        .collect()
}

/// Removes the outputs of a run from `dir`: the files of [`RUN_OUTPUTS`], their `.tmp` leftovers and the VTK
/// frames (and `vtk/` if it is then empty). Other files are left alone.
///
/// # Errors
/// [`CasesError::Io`] naming the file that could not be removed.
pub fn clear_run_outputs(dir: &Path) -> Result<(), CasesError> {
    let rm = |p: &Path| match std::fs::remove_file(p) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(CasesError::io(p, e)),
    };
    for f in RUN_OUTPUTS {
        rm(&dir.join(f))?;
        rm(&dir.join(format!("{f}.tmp")))?;
    }
    for (_, p) in vtk_frames(dir) {
        rm(&p)?;
    }
    let _ = std::fs::remove_dir(dir.join("vtk"));
    Ok(())
}

/// How a run starts, decided before anything is written.
enum Start {
    Fresh,
    Resume(Box<Checkpoint>),
    Finished(Box<Summary>),
}

fn refused(path: &Path, reason: String) -> CasesError {
    CasesError::Refused {
        path: path.to_path_buf(),
        reason,
    }
}

/// Decides how the run in `out` starts (see the module docs); clears stale outputs when starting afresh.
fn plan_start(
    cfg: &SceneConfig,
    conv: &lbm_core::units::UnitConverter,
    out: &RunOutput,
    opts: &RunOptions,
    events: &mut dyn FnMut(RunEvent),
) -> Result<Start, CasesError> {
    let hash = crate::provenance::config_hash(cfg)?;
    let canonical = crate::provenance::canonical_config(cfg)?;
    let dir = out.root();
    let ckpt_path = out.path(CHECKPOINT_FILE);
    if opts.resume && !opts.force && ckpt_path.is_file() {
        let text = std::fs::read_to_string(&ckpt_path)
            .map_err(|e| refused(&ckpt_path, format!("cannot read the checkpoint: {e}")))?;
        let ck: Checkpoint = serde_json::from_str(&text).map_err(|e| {
            refused(
                &ckpt_path,
                format!("not a readable checkpoint ({e}); delete it, or run with --force to start afresh"),
            )
        })?;
        let (Some(ck_hash), Some(ck_cfg)) = (&ck.config_hash, &ck.config) else {
            return Err(refused(
                &ckpt_path,
                "the checkpoint carries no configuration hash (written by an older version): it cannot be matched to this configuration; run with --force to start afresh"
                    .into(),
            ));
        };
        if *ck_hash != hash {
            let diff = config_diff(ck_cfg, &canonical, "checkpoint").map_err(|e| {
                refused(
                    &ckpt_path,
                    format!("checkpoint configuration unreadable: {e}"),
                )
            })?;
            let others: Vec<String> = diff
                .iter()
                .filter(|d| !d.starts_with("`run.t_end`"))
                .cloned()
                .collect();
            if !others.is_empty() || diff.is_empty() {
                return Err(refused(
                    &ckpt_path,
                    format!(
                        "the checkpoint was written by another configuration; fields differ: {}. Resume with the checkpoint's configuration (config.toml), choose another --out, or run with --force to start afresh",
                        diff_list(&others)
                    ),
                ));
            }
            let total = crate::table::total_steps(cfg, conv);
            if total < ck.scene.step {
                return Err(CasesError::range(
                    "run.t_end",
                    crate::error::sci(cfg.run.t_end),
                    format!(
                        "ends at step {total}, before the checkpoint's step {} in {}; give a run.t_end at least as long as the checkpoint's time",
                        ck.scene.step,
                        ckpt_path.display()
                    ),
                ));
            }
            events(RunEvent::Message(format!(
                "resuming with a changed run.t_end ({})",
                diff_list(&diff)
            )));
        }
        return Ok(Start::Resume(Box::new(ck)));
    }
    if holds_run(dir) {
        let owner = std::fs::read_to_string(out.path(OWNER_FILE))
            .ok()
            .map(|t| t.trim().to_string());
        if opts.force {
            events(RunEvent::Message(format!(
                "--force: removing the run outputs in {}",
                dir.display()
            )));
        } else if owner.as_deref() == Some(hash.as_str()) {
            if opts.resume && out.is_finished() {
                events(RunEvent::Message(format!(
                    "{} holds the finished run of this configuration: nothing to resume (--force reruns it)",
                    dir.display()
                )));
                return Ok(Start::Finished(Box::new(out.read_summary()?)));
            }
            events(RunEvent::Message(if opts.resume {
                format!(
                    "--resume: no {CHECKPOINT_FILE} in {}, starting from step 0",
                    dir.display()
                )
            } else {
                format!(
                    "replacing the earlier run of this configuration in {}",
                    dir.display()
                )
            }));
        } else {
            let fields = std::fs::read_to_string(out.path("config.toml"))
                .ok()
                .and_then(|old| config_diff(&old, &canonical, "directory").ok())
                .filter(|d| !d.is_empty())
                .map_or_else(
                    || "its configuration is unknown (no config.hash marker)".to_string(),
                    |d| format!("fields differ: {}", diff_list(&d)),
                );
            return Err(refused(
                dir,
                format!(
                    "holds a run of another configuration ({fields}); choose another --out, or run with --force to remove its run outputs first"
                ),
            ));
        }
        clear_run_outputs(dir)?;
    } else if opts.resume {
        events(RunEvent::Message(format!(
            "--resume: no {CHECKPOINT_FILE} in {}, starting from step 0",
            dir.display()
        )));
    }
    Ok(Start::Fresh)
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
    // the team's threads start before anything is written: a refused size or a thread that cannot start
    // leaves the directory as it was
    let team = match opts.team {
        0 | 1 => None,
        n => Some(std::sync::Arc::new(lbm_core::Team::new(n).map_err(
            |e| CasesError::OutOfRange {
                field: "team".into(),
                value: n.to_string(),
                accepted: e,
            },
        )?)),
    };
    events(RunEvent::Table(table.to_markdown()));
    #[cfg(not(feature = "plots"))]
    if cfg.output.png {
        events(RunEvent::Message(
            "figures skipped: capillary-cases was built without its `plots` feature".into(),
        ));
    }
    let provenance = crate::provenance::Provenance::of(cfg)?;
    let out = RunOutput::new(&opts.out_dir).with_provenance(provenance.clone());
    let start = plan_start(cfg, &conv, &out, opts, events)?;
    if let Start::Finished(s) = start {
        return Ok(*s);
    }
    write_atomic(
        &out.path(OWNER_FILE),
        format!("{}\n", provenance.config_hash).as_bytes(),
    )?;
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
            team,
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
    if let Start::Resume(ck) = start {
        let ck = *ck;
        scene
            .restore(ck.scene)
            .map_err(|e| refused(&ckpt_path, format!("cannot restore the checkpoint: {e}")))?;
        series = ck.series;
        pvd = ck.pvd;
        snapshots = ck.snapshots;
        // frames written after the checkpoint (before an interruption) are rewritten or, past the end, removed
        let next = pvd.entries.iter().filter(|e| e.1 == 0).count();
        for (i, p) in vtk_frames(out.root()) {
            if i >= next {
                let _ = std::fs::remove_file(p);
            }
        }
        events(RunEvent::Message(format!(
            "resumed at step {} (t·u_max/H = {:.4})",
            scene.steps(),
            scene.t_star()
        )));
    } else {
        series.push(scene.sample());
        scene.record_bodies();
        snapshots.push((0.0, to_pairs(&scene.outlines())));
        if vtk_every.is_some() {
            scene.refresh_fields();
            if let Err(e) = write_vtk(&scene, &out, 0, &mut pvd) {
                let _ = out.write_time_series(&series);
                return Err(e);
            }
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
            let _ = write_body_outputs(&out, &scene);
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
            scene.record_bodies();
        }
        if n.is_multiple_of(snap_every) || n == total {
            snapshots.push((scene.t_star(), to_pairs(&scene.outlines())));
        }
        let written = (|| {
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
                write_checkpoint(cfg, &out, &scene, &series, &pvd, &snapshots)?;
                out.write_time_series(&series)?;
                write_body_outputs(&out, &scene)?;
            }
            Ok::<(), CasesError>(())
        })();
        if let Err(e) = written {
            // an output failure (disk full, VTK) keeps the computed time series readable
            let _ = out.write_time_series(&series);
            return Err(e);
        }
        if n < total
            && opts
                .stop
                .as_ref()
                .is_some_and(|s| s.load(Ordering::Relaxed))
        {
            write_checkpoint(cfg, &out, &scene, &series, &pvd, &snapshots)?;
            out.write_time_series(&series)?;
            return Err(CasesError::Interrupted {
                step: n,
                t_star: scene.t_star(),
            });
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
        let nodes = scene.fluid().lattice().len() as f64;
        msg.push_str(&format!(
            "\n  fluid throughput {:.1} MLUPS",
            nodes * (scene.steps() - first_step) as f64 / p[4].1.max(1e-12) / 1e6
        ));
        events(RunEvent::Message(msg));
    }
    if scene.steps() < total {
        // interrupted on purpose (max_steps): leave a checkpoint, no summary
        write_checkpoint(cfg, &out, &scene, &series, &pvd, &snapshots)?;
        return Ok(summary);
    }
    write_body_outputs(&out, &scene)?;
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
    #[cfg(feature = "plots")]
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
    #[cfg(not(feature = "plots"))]
    let _ = (series, note); // the figures need the `plots` feature
    Ok(())
}

/// `bodies.csv` (every body's observables per sample) for scenes with bodies, and `passages.csv` (`N_L` of each
/// particle after each cell has passed it) for scenes with cells and particles.
fn write_body_outputs(out: &RunOutput, scene: &Scene) -> Result<(), CasesError> {
    if scene.bodies().is_empty() {
        return Ok(());
    }
    write_atomic(&out.path("bodies.csv"), scene.body_log_csv().as_bytes())?;
    let has_cells = scene.first(crate::coupler::BodyRole::Cell).is_some();
    let has_particles = scene.first(crate::coupler::BodyRole::Particle).is_some();
    if has_cells && has_particles {
        write_atomic(&out.path("passages.csv"), scene.passages_csv().as_bytes())?;
    }
    Ok(())
}

fn write_checkpoint(
    cfg: &SceneConfig,
    out: &RunOutput,
    scene: &Scene,
    series: &TimeSeries,
    pvd: &PvdCollection,
    snapshots: &[(f64, Vec<Vec<[f64; 2]>>)],
) -> Result<(), CasesError> {
    let ck = Checkpoint {
        config_hash: Some(crate::provenance::config_hash(cfg)?),
        config: Some(crate::provenance::canonical_config(cfg)?),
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
    /// Skipped: `summary.json` present and the directory's [`OWNER_FILE`] hash equals the case's.
    Skipped(Summary),
    /// Run again because the finished or interrupted case in its directory was of another configuration
    /// (the reason lists the fields that differ).
    Recomputed(Summary, String),
    /// Failed with this error.
    Failed(CasesError),
}

/// Runs sweep cases under `root/<case>/` with at most `parallel` at once (rayon), skipping finished cases of the
/// same configuration ([`OWNER_FILE`] hash equal to the case's). Cases run with a serial fluid kernel (the
/// parallelism is across cases). Resumes interrupted cases from their checkpoints; a case directory of another
/// configuration (finished or not) is cleared and recomputed ([`CaseOutcome::Recomputed`]).
pub fn run_sweep(
    cases: &[SceneConfig],
    root: &Path,
    parallel: usize,
    on_case: &(dyn Fn(&str, &CaseOutcome) + Sync),
) -> Vec<(String, CaseOutcome)> {
    run_sweep_with_stop(cases, root, parallel, None, on_case)
}

/// [`run_sweep`] with an interruption flag passed to every case ([`RunOptions::stop`]).
pub fn run_sweep_with_stop(
    cases: &[SceneConfig],
    root: &Path,
    parallel: usize,
    stop: Option<Arc<AtomicBool>>,
    on_case: &(dyn Fn(&str, &CaseOutcome) + Sync),
) -> Vec<(String, CaseOutcome)> {
    use rayon::prelude::*;
    let work = |c: &SceneConfig| -> (String, CaseOutcome) {
        let dir = root.join(&c.name);
        let out = RunOutput::new(&dir);
        let hash = crate::provenance::config_hash(c).ok();
        let owner = std::fs::read_to_string(out.path(OWNER_FILE))
            .ok()
            .map(|t| t.trim().to_string());
        let same = hash.is_some() && owner == hash;
        // a directory of another configuration is recomputed from scratch, saying which fields changed
        let changed = (!same && holds_run(&dir)).then(|| {
            let now = crate::provenance::canonical_config(c).unwrap_or_default();
            std::fs::read_to_string(out.path("config.toml"))
                .ok()
                .and_then(|old| config_diff(&old, &now, "before").ok())
                .filter(|d| !d.is_empty())
                .map_or_else(
                    || "configuration changed (no matching config.hash)".to_string(),
                    |d| format!("configuration changed: {}", diff_list(&d)),
                )
        });
        let outcome = if stop.as_ref().is_some_and(|s| s.load(Ordering::Relaxed)) {
            // interrupted before this case started: leave its directory untouched
            CaseOutcome::Failed(CasesError::Interrupted {
                step: 0,
                t_star: 0.0,
            })
        } else if same && out.is_finished() {
            match out.read_summary() {
                Ok(s) => CaseOutcome::Skipped(s),
                Err(e) => CaseOutcome::Failed(e),
            }
        } else {
            let opts = RunOptions {
                out_dir: dir,
                resume: true,
                threads: Some(Threads::Serial),
                team: 1,
                cache_dir: Some(root.join(".cache")),
                max_steps: None,
                profile: false,
                force: changed.is_some(),
                stop: stop.clone(),
            };
            match (run_case(c, &opts, &mut |_| {}), changed) {
                (Ok(s), None) => CaseOutcome::Done(s),
                (Ok(s), Some(why)) => CaseOutcome::Recomputed(s, why),
                (Err(e), _) => CaseOutcome::Failed(e),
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

/// Writes the overview of a sweep under `root`: `overview.csv` (one row per case: status, every summary number, the
/// provenance of the run that made it (`code`, `git_commit`, `config_hash`; for a failed case this build's code and
/// commit), and for a failed case the simulated time `t_stopped` it stopped at and the error) and, with the `plots`
/// feature, one bar chart per observable (`overview_<observable>.{png,svg}`: δp max, r_min/H, final N_L, detachment
/// time); then redraws each case's figures with the Cell Alone case of its cell shape as baseline and the
/// multi-case panels (`panels_*.{png,svg}`, `output::plot::PanelsFigure`).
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
            CaseOutcome::Done(s) | CaseOutcome::Skipped(s) | CaseOutcome::Recomputed(s, _) => {
                let prov = match &s.provenance {
                    Some(p) => prov_cols(p, &p.config_hash),
                    None => ",,".into(),
                };
                let _ = writeln!(
                    csv,
                    "{name},{},{},{},{},{},{},{},{},{},{:.1},,{prov},",
                    match o {
                        CaseOutcome::Done(_) => "done",
                        CaseOutcome::Recomputed(..) => "recomputed",
                        _ => "skipped",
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
    {
        let listed: Vec<(String, Option<&Summary>, bool)> = results
            .iter()
            .map(|(name, o)| match o {
                CaseOutcome::Done(s) | CaseOutcome::Skipped(s) | CaseOutcome::Recomputed(s, _) => {
                    (name.clone(), Some(s), false)
                }
                CaseOutcome::Failed(_) => (name.clone(), None, true),
            })
            .collect();
        crate::output::plot::redraw::write_overview_figures(root, &listed)?;
        crate::output::plot::redraw::redraw_sweep_cases(root, true)?;
    }
    Ok(())
}

/// Whether a run directory holds a finished run (its `summary.json`; see [`OWNER_FILE`] for whose).
pub fn is_finished(dir: &Path) -> bool {
    dir.join(SUMMARY_FILE).is_file()
}
