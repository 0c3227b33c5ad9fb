//! Accuracy–cost atlas: reference problems run across the numerical knobs, each run's error and cost.
//!
//! Problems ([`Problem`]):
//! - **plane Poiseuille** (lbm-core alone, analytic reference; [`poiseuille`]),
//! - **Schäfer–Turek 2D-1** at Re = 20 (lbm-core + ibm-mls, a fixed cylinder; published C_D, C_L, Δp;
//!   [`cylinder`]),
//! - **the study's scene** (the default scene of `capillary run`; δp max, N_L at t·u_max/H = 2 and 5 and the
//!   detachment time, each against the finest setting run; [`scene`]).
//!
//! The knobs are varied one at a time around a base setting (plus a ladder in the lattice resolution), not as a
//! full factorial. Every run is single-threaded (`Threads::Serial`) and records its wall time and the CPU time of
//! the thread that ran it ([`clock`]): the machine is shared, so wall time is contaminated and CPU time is the cost
//! figure used for the tables, the Pareto figures and MLUPS (`nodes · steps / CPU seconds / 10⁶`).
//!
//! Output ([`run_atlas`], [`write_outputs`]): a CSV of all runs ([`CSV_HEADER`]), a Markdown report with the tables,
//! the observed convergence orders in the resolution, the presets' error and cost, and one Pareto figure (error
//! against CPU time, log–log) per problem.

pub mod clock;
pub mod cylinder;
pub mod plot;
pub mod poiseuille;
pub mod presets;
pub mod report;
pub mod scene;

use clock::Elapsed;
use std::fmt;
use std::path::{Path, PathBuf};

/// Errors of the atlas.
#[derive(Debug)]
pub enum AtlasError {
    /// A physics crate rejected a setting, or a run went non-finite.
    Physics(String),
    /// Reading or writing a file.
    Io {
        /// The path.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// A CSV line that does not parse (line number, message).
    Csv(usize, String),
    /// Drawing a figure.
    Plot(String),
    /// Scene configuration error (capillary-cases).
    Scene(capillary_cases::CasesError),
}

impl fmt::Display for AtlasError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AtlasError::Physics(m) => write!(f, "atlas run failed: {m}"),
            AtlasError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            AtlasError::Csv(line, m) => write!(f, "atlas CSV line {line}: {m}"),
            AtlasError::Plot(m) => write!(f, "atlas figure: {m}"),
            AtlasError::Scene(e) => write!(f, "atlas scene: {e}"),
        }
    }
}

impl std::error::Error for AtlasError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            AtlasError::Io { source, .. } => Some(source),
            AtlasError::Scene(e) => Some(e),
            _ => None,
        }
    }
}

impl From<capillary_cases::CasesError> for AtlasError {
    fn from(e: capillary_cases::CasesError) -> Self {
        AtlasError::Scene(e)
    }
}

fn io_err(path: &Path, source: std::io::Error) -> AtlasError {
    AtlasError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Collision operator of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Collide {
    /// BGK, single relaxation time.
    Bgk,
    /// TRT with the magic parameter Λ = 3/16.
    Trt,
}

impl Collide {
    /// Name used in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Collide::Bgk => "bgk",
            Collide::Trt => "trt",
        }
    }
}

/// Which problems an atlas runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Problem {
    /// Plane Poiseuille (analytic).
    Poiseuille,
    /// Schäfer–Turek 2D-1 (published coefficients).
    SchaferTurek,
    /// The study's scene `cell_over_adhering_particle` (against its finest setting).
    Scene,
}

impl Problem {
    /// Name used in the CSV and the figure file names.
    pub fn name(self) -> &'static str {
        match self {
            Problem::Poiseuille => "poiseuille",
            Problem::SchaferTurek => "schafer_turek",
            Problem::Scene => "scene",
        }
    }
    /// All problems, in report order.
    pub const ALL: [Problem; 3] = [Problem::Poiseuille, Problem::SchaferTurek, Problem::Scene];
}

/// One atlas run: its setting (problem, knob, value), its error and its cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Problem name ([`Problem::name`]).
    pub problem: String,
    /// The knob varied from the base (`n_h`, `tau`, `kernel`, …; `base` for the base setting itself).
    pub knob: String,
    /// The knob's value in this run, as text.
    pub value: String,
    /// Lattice resolution: N_H (Poiseuille, scene) or N_D (Schäfer–Turek).
    pub resolution: usize,
    /// Name of the primary error metric.
    pub metric: String,
    /// Primary error (relative, dimensionless).
    pub error: f64,
    /// Wall-clock seconds.
    pub wall_s: f64,
    /// CPU seconds of the thread that ran the case.
    pub cpu_s: f64,
    /// CPU clock used ([`clock::CpuClock::name`]).
    pub cpu_clock: String,
    /// Lattice steps.
    pub steps: u64,
    /// Lattice nodes.
    pub nodes: usize,
    /// Million lattice-node updates per CPU second.
    pub mlups: f64,
    /// Further metrics and parameters (`name`, value).
    pub extra: Vec<(String, f64)>,
}

/// Header of the atlas CSV. `extra` holds `name=value` pairs separated by `;`.
pub const CSV_HEADER: &str =
    "problem,knob,value,resolution,metric,error,wall_s,cpu_s,cpu_clock,steps,nodes,mlups,extra";

impl Record {
    /// A record with knob `base` (set by the caller with [`Record::knob`]).
    pub fn new(
        problem: &str,
        resolution: usize,
        metric: &str,
        error: f64,
        el: Elapsed,
        steps: u64,
        nodes: usize,
    ) -> Self {
        Self {
            problem: problem.into(),
            knob: "base".into(),
            value: String::new(),
            resolution,
            metric: metric.into(),
            error,
            wall_s: el.wall,
            cpu_s: el.cpu,
            cpu_clock: el.clock.name().into(),
            steps,
            nodes,
            // below 1 ms of CPU the figure is clock resolution, not throughput
            mlups: if el.cpu >= 1e-3 {
                nodes as f64 * steps as f64 / el.cpu / 1e6
            } else {
                f64::NAN
            },
            extra: Vec::new(),
        }
    }

    /// Adds an extra metric.
    pub fn with(mut self, name: &str, value: f64) -> Self {
        self.extra.push((name.into(), value));
        self
    }

    /// Sets knob and value.
    pub fn knob(mut self, knob: &str, value: &str) -> Self {
        self.knob = knob.into();
        self.value = value.into();
        self
    }

    /// An extra metric by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.extra.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }

    /// Whether this row is the base setting (knob `base`, or flagged as the base value of a knob).
    pub fn is_base(&self) -> bool {
        self.knob == "base" || self.get("is_base") == Some(1.0)
    }

    /// One CSV line (no newline).
    pub fn to_csv(&self) -> String {
        let clean = |s: &str| s.replace([',', '\n', ';', '='], " ");
        let extra: Vec<String> = self
            .extra
            .iter()
            .map(|(n, v)| format!("{}={v:e}", clean(n)))
            .collect();
        format!(
            "{},{},{},{},{},{:e},{:.4},{:.4},{},{},{},{:.2},{}",
            clean(&self.problem),
            clean(&self.knob),
            clean(&self.value),
            self.resolution,
            clean(&self.metric),
            self.error,
            self.wall_s,
            self.cpu_s,
            clean(&self.cpu_clock),
            self.steps,
            self.nodes,
            self.mlups,
            extra.join(";")
        )
    }
}

/// Parses an atlas CSV (header [`CSV_HEADER`]).
///
/// # Errors
/// [`AtlasError::Csv`] naming the line for a wrong header, a wrong field count or a number that does not parse.
pub fn parse_csv(text: &str) -> Result<Vec<Record>, AtlasError> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim() == CSV_HEADER => {}
        Some((_, h)) => {
            return Err(AtlasError::Csv(
                1,
                format!("header `{h}`, expected `{CSV_HEADER}`"),
            ));
        }
        None => return Err(AtlasError::Csv(1, "empty file".into())),
    }
    let mut out = Vec::new();
    for (k, line) in lines {
        let n = k + 1;
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 13 {
            return Err(AtlasError::Csv(
                n,
                format!("{} fields, expected 13", f.len()),
            ));
        }
        let num = |i: usize| -> Result<f64, AtlasError> {
            f[i].trim()
                .parse::<f64>()
                .map_err(|e| AtlasError::Csv(n, format!("field {i} `{}`: {e}", f[i])))
        };
        let int = |i: usize| -> Result<u64, AtlasError> {
            f[i].trim()
                .parse::<u64>()
                .map_err(|e| AtlasError::Csv(n, format!("field {i} `{}`: {e}", f[i])))
        };
        let mut extra = Vec::new();
        for kv in f[12].split(';').filter(|s| !s.is_empty()) {
            let (name, v) = kv
                .split_once('=')
                .ok_or_else(|| AtlasError::Csv(n, format!("extra `{kv}` is not name=value")))?;
            let v: f64 = v
                .parse()
                .map_err(|e| AtlasError::Csv(n, format!("extra `{kv}`: {e}")))?;
            extra.push((name.to_string(), v));
        }
        out.push(Record {
            problem: f[0].into(),
            knob: f[1].into(),
            value: f[2].into(),
            resolution: int(3)? as usize,
            metric: f[4].into(),
            error: num(5)?,
            wall_s: num(6)?,
            cpu_s: num(7)?,
            cpu_clock: f[8].into(),
            steps: int(9)?,
            nodes: int(10)? as usize,
            mlups: num(11)?,
            extra,
        });
    }
    Ok(out)
}

/// The CSV text of a set of records (header included).
pub fn to_csv(records: &[Record]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for r in records {
        s.push_str(&r.to_csv());
        s.push('\n');
    }
    s
}

/// Least-squares slope of `−ln(error)` against `ln(resolution)`: the observed convergence order over a ladder
/// (None with fewer than two positive errors).
pub fn convergence_order(ladder: &[(usize, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = ladder
        .iter()
        .filter(|(n, e)| *n > 0 && *e > 0.0 && e.is_finite())
        .map(|(n, e)| ((*n as f64).ln(), e.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let m = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / m, sy / m);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (x, y) in &pts {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
    }
    (sxx > 0.0).then(|| -sxy / sxx)
}

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct AtlasOptions {
    /// Problems to run, in order.
    pub problems: Vec<Problem>,
    /// CI-sized smoke test: coarser ladders, fewer knob values, shorter runs.
    pub quick: bool,
    /// Cases run at once, each on its own thread (each case stays single-threaded; ≥ 1). More than one makes
    /// cases compete for memory bandwidth, which inflates their CPU time a little.
    pub jobs: usize,
    /// Run only the knobs named here (empty: all). Rows of other knobs are dropped before running; the base
    /// setting runs whenever a kept knob includes it.
    pub knobs: Vec<String>,
}

impl AtlasOptions {
    fn keep<S>(&self, cases: &mut Vec<(String, String, S)>) {
        if !self.knobs.is_empty() {
            cases.retain(|c| self.knobs.contains(&c.0));
        }
    }
}

/// Runs the atlas; `on_record` sees every record as it is produced (progress). Failed runs (a setting a physics
/// crate rejects, or a run that goes unstable) are recorded as rows with a non-finite error and the message in
/// `on_failure`, not as an abort, so that one unstable knob value does not lose the rest of the atlas.
///
/// # Errors
/// Only errors that make the whole atlas meaningless (none at present for Poiseuille and Schäfer–Turek; scene
/// configuration errors of the base scene).
pub fn run_atlas(
    opts: &AtlasOptions,
    on_record: &(dyn Fn(&Record) + Sync),
    on_failure: &(dyn Fn(&str, &str, &AtlasError) + Sync),
) -> Result<Vec<Record>, AtlasError> {
    let mut out = Vec::new();
    for p in &opts.problems {
        let recs = match p {
            Problem::Poiseuille => poiseuille_atlas(opts, on_record, on_failure),
            Problem::SchaferTurek => cylinder_atlas(opts, on_record, on_failure),
            Problem::Scene => scene::atlas(opts, on_record, on_failure)?,
        };
        out.extend(recs);
    }
    Ok(out)
}

/// Runs `f` over `items` on `jobs` threads (order kept); serially for `jobs <= 1`.
pub(crate) fn run_parallel<S: Sync, R: Send>(
    items: &[S],
    jobs: usize,
    f: &(dyn Fn(&S) -> R + Sync),
) -> Vec<R> {
    use rayon::prelude::*;
    if jobs <= 1 {
        return items.iter().map(f).collect();
    }
    match rayon::ThreadPoolBuilder::new().num_threads(jobs).build() {
        Ok(pool) => pool.install(|| items.par_iter().map(f).collect()),
        Err(_) => items.iter().map(f).collect(),
    }
}

/// Runs a list of (knob, value, setting) cases on `jobs` threads, one run per distinct setting (rows with an equal
/// setting reuse it and are flagged `reused_run`); `on_record` sees each run as it finishes.
pub(crate) fn run_cases<S: PartialEq + Clone + Sync>(
    cases: &[(String, String, S)],
    base: &S,
    jobs: usize,
    run: &(dyn Fn(&S) -> Result<Record, AtlasError> + Sync),
    on_record: &(dyn Fn(&Record) + Sync),
    on_failure: &(dyn Fn(&str, &str, &AtlasError) + Sync),
) -> Vec<Record> {
    // distinct settings with the first case naming them
    let mut distinct: Vec<(String, String, S)> = Vec::new();
    for c in cases {
        if !distinct.iter().any(|d| d.2 == c.2) {
            distinct.push(c.clone());
        }
    }
    let results = run_parallel(&distinct, jobs, &|(k, v, s)| {
        let r = run(s).map(|r| r.knob(k, v));
        match &r {
            Ok(rec) => on_record(rec),
            Err(e) => on_failure(k, v, e),
        }
        r.ok()
    });
    let mut out = Vec::new();
    for (knob, value, s) in cases {
        let Some(i) = distinct.iter().position(|d| d.2 == *s) else {
            continue;
        };
        let Some(r) = &results[i] else { continue };
        let mut r = r.clone();
        if distinct[i].0 != *knob || distinct[i].1 != *value {
            r.extra.push(("reused_run".into(), 1.0));
        }
        if s == base {
            r.extra.push(("is_base".into(), 1.0));
        }
        out.push(r.knob(knob, value));
    }
    out
}

fn poiseuille_atlas(
    opts: &AtlasOptions,
    on_record: &(dyn Fn(&Record) + Sync),
    on_failure: &(dyn Fn(&str, &str, &AtlasError) + Sync),
) -> Vec<Record> {
    use poiseuille::{Drive, PoiseuilleSetting};
    let (quick, jobs) = (opts.quick, opts.jobs);
    let base = PoiseuilleSetting::default();
    let mut cases: Vec<(String, String, PoiseuilleSetting)> = Vec::new();
    let ladder: &[usize] = if quick {
        &[8, 16, 32]
    } else {
        &[8, 16, 32, 64]
    };
    for &n in ladder {
        cases.push((
            "n_h".into(),
            n.to_string(),
            PoiseuilleSetting { n_h: n, ..base },
        ));
    }
    let bb_ladder: &[usize] = if quick {
        &[8, 16, 32]
    } else {
        &[8, 16, 32, 64]
    };
    for drive in [Drive::ForceBounceBack, Drive::ForceZouHe] {
        for &n in bb_ladder {
            cases.push((
                format!("n_h@{}", drive.name()),
                n.to_string(),
                PoiseuilleSetting {
                    n_h: n,
                    drive,
                    ..base
                },
            ));
        }
    }
    if !quick {
        for tau in [0.55, 0.8, 1.0, 1.5, 3.0] {
            cases.push((
                "tau".into(),
                format!("{tau}"),
                PoiseuilleSetting { tau, ..base },
            ));
        }
        for tau in [0.55, 0.8, 1.0, 1.5, 3.0] {
            cases.push((
                "tau@force_bounce_back".into(),
                format!("{tau}"),
                PoiseuilleSetting {
                    tau,
                    drive: Drive::ForceBounceBack,
                    ..base
                },
            ));
        }
        for re in [0.1, 1.0, 10.0] {
            cases.push((
                "re".into(),
                format!("{re}"),
                PoiseuilleSetting { re, ..base },
            ));
        }
        for c in [Collide::Bgk, Collide::Trt] {
            cases.push((
                "collision".into(),
                c.name().into(),
                PoiseuilleSetting {
                    collision: c,
                    ..base
                },
            ));
            cases.push((
                "collision@force_bounce_back".into(),
                c.name().into(),
                PoiseuilleSetting {
                    collision: c,
                    drive: Drive::ForceBounceBack,
                    ..base
                },
            ));
        }
        for d in [
            Drive::PressureZouHe,
            Drive::ForceZouHe,
            Drive::ForceBounceBack,
        ] {
            cases.push((
                "drive_walls".into(),
                d.name().into(),
                PoiseuilleSetting { drive: d, ..base },
            ));
        }
    }
    opts.keep(&mut cases);
    run_cases(&cases, &base, jobs, &poiseuille::run, on_record, on_failure)
}

fn cylinder_atlas(
    opts: &AtlasOptions,
    on_record: &(dyn Fn(&Record) + Sync),
    on_failure: &(dyn Fn(&str, &str, &AtlasError) + Sync),
) -> Vec<Record> {
    use cylinder::{CylinderSetting, KernelKind, LoadMethod};
    let (quick, jobs) = (opts.quick, opts.jobs);
    let base = if quick {
        CylinderSetting {
            n_d: 14,
            ..CylinderSetting::default()
        }
    } else {
        CylinderSetting::default()
    };
    let mut cases: Vec<(String, String, (CylinderSetting, LoadMethod))> = Vec::new();
    let ladder: &[usize] = if quick {
        &[10, 14, 18]
    } else {
        &[10, 20, 30, 40]
    };
    let b = (base, LoadMethod::Probe);
    for &n in ladder {
        cases.push((
            "n_d".into(),
            n.to_string(),
            (CylinderSetting { n_d: n, ..base }, LoadMethod::Probe),
        ));
    }
    for &n in ladder {
        cases.push((
            "n_d@reaction".into(),
            n.to_string(),
            (CylinderSetting { n_d: n, ..base }, LoadMethod::Reaction),
        ));
    }
    if !quick {
        for m in [LoadMethod::Probe, LoadMethod::Reaction] {
            cases.push((
                "load_method".into(),
                match m {
                    LoadMethod::Probe => "probe".into(),
                    LoadMethod::Reaction => "reaction".into(),
                    other => format!("{other:?}"),
                },
                (base, m),
            ));
        }
        for u in [0.05, 0.1, 0.15] {
            let tau = 3.0 * (2.0 * u / 3.0) * base.n_d as f64 / 20.0 + 0.5;
            cases.push((
                "u_max(tau)".into(),
                format!("{u} ({tau:.3})"),
                (CylinderSetting { u_max: u, ..base }, LoadMethod::Probe),
            ));
        }
        for c in [Collide::Bgk, Collide::Trt] {
            cases.push((
                "collision".into(),
                c.name().into(),
                (
                    CylinderSetting {
                        collision: c,
                        ..base
                    },
                    LoadMethod::Probe,
                ),
            ));
        }
        for k in KernelKind::ALL {
            cases.push((
                "kernel".into(),
                k.name().into(),
                (CylinderSetting { kernel: k, ..base }, LoadMethod::Probe),
            ));
        }
        for it in [1, 2, 3, 5, 10] {
            cases.push((
                "iterations".into(),
                it.to_string(),
                (
                    CylinderSetting {
                        iterations: it,
                        ..base
                    },
                    LoadMethod::Probe,
                ),
            ));
        }
        for sp in [0.5, 1.0, 1.5, 2.0] {
            cases.push((
                "marker_spacing".into(),
                format!("{sp}"),
                (
                    CylinderSetting {
                        marker_spacing: sp,
                        ..base
                    },
                    LoadMethod::Probe,
                ),
            ));
        }
        for r in [0.0, 0.3, 0.5] {
            cases.push((
                "retraction".into(),
                format!("{r}"),
                (
                    CylinderSetting {
                        retraction: r,
                        ..base
                    },
                    LoadMethod::Probe,
                ),
            ));
        }
        for r in [0.0, 0.5] {
            cases.push((
                "retraction@reaction".into(),
                format!("{r}"),
                (
                    CylinderSetting {
                        retraction: r,
                        ..base
                    },
                    LoadMethod::Reaction,
                ),
            ));
        }
        // the best two corrections measured at the base (docs/accuracy-cost.md): retracted markers with the
        // reaction load, and the probe contour, on a ladder of their own
        for &n in ladder.iter().filter(|&&n| n <= 30) {
            cases.push((
                "n_d@retracted_reaction".into(),
                n.to_string(),
                (
                    CylinderSetting {
                        n_d: n,
                        retraction: ibm_mls::RETRACTION_MLS_EXPONENTIAL,
                        ..base
                    },
                    LoadMethod::Reaction,
                ),
            ));
            cases.push((
                "n_d@probe_contour".into(),
                n.to_string(),
                (
                    CylinderSetting {
                        n_d: n,
                        probe_contour: true,
                        ..base
                    },
                    LoadMethod::Probe,
                ),
            ));
        }
        for d in [1.2, 2.0, 3.0] {
            cases.push((
                "probe_distance".into(),
                format!("{d}"),
                (
                    CylinderSetting {
                        probe_distance: d,
                        ..base
                    },
                    LoadMethod::Probe,
                ),
            ));
        }
        for (name, c) in [("element", false), ("contour", true)] {
            cases.push((
                "probe_integration".into(),
                name.into(),
                (
                    CylinderSetting {
                        probe_contour: c,
                        ..base
                    },
                    LoadMethod::Probe,
                ),
            ));
        }
        for (name, sp) in [
            ("plain", ibm_mls::Spreading::Plain),
            ("epsilon", ibm_mls::Spreading::Epsilon),
        ] {
            cases.push((
                "spreading".into(),
                name.into(),
                (
                    CylinderSetting {
                        spreading: sp,
                        ..base
                    },
                    LoadMethod::Probe,
                ),
            ));
        }
    }
    opts.keep(&mut cases);
    // one simulation serves both load methods: run each distinct setting once, then set the primary error per
    // method
    let mut sims: Vec<(String, String, CylinderSetting)> = Vec::new();
    for (k, v, (s, _)) in &cases {
        if !sims.iter().any(|d| d.2 == *s) {
            sims.push((k.clone(), v.clone(), *s));
        }
    }
    let sim_rows = run_cases(
        &sims,
        &base,
        jobs,
        &|s| cylinder::run(s, LoadMethod::Probe).map(|r| r.0),
        on_record,
        on_failure,
    );
    let mut out = Vec::new();
    for (knob, value, (s, m)) in &cases {
        let Some(i) = sims.iter().position(|d| d.2 == *s) else {
            continue;
        };
        let Some(r) = sim_rows
            .iter()
            .find(|r| r.knob == sims[i].0 && r.value == sims[i].1)
        else {
            continue;
        };
        let mut r = cylinder_primary(r.clone(), *m);
        r.extra.retain(|(n, _)| n != "is_base" && n != "reused_run");
        if sims[i].0 != *knob || sims[i].1 != *value {
            r.extra.push(("reused_run".into(), 1.0));
        }
        if (*s, *m) == b {
            r.extra.push(("is_base".into(), 1.0));
        }
        out.push(r.knob(knob, value));
    }
    out
}

/// Sets the primary error of a Schäfer–Turek record to the C_D error of `m`.
fn cylinder_primary(mut r: Record, m: cylinder::LoadMethod) -> Record {
    let (cd, cl) = match m {
        cylinder::LoadMethod::Probe => (r.get("cd_probe"), r.get("cl_probe")),
        cylinder::LoadMethod::Reaction => (r.get("cd_reaction"), r.get("cl_reaction")),
        _ => (None, None),
    };
    if let (Some(cd), Some(cl)) = (cd, cl) {
        r.error = (cd - cylinder::CD_REF).abs() / cylinder::CD_REF;
        for (n, v) in r.extra.iter_mut() {
            if n == "cl_rel_err" {
                *v = (cl - cylinder::CL_REF).abs() / cylinder::CL_REF;
            }
        }
        r.metric = match m {
            cylinder::LoadMethod::Probe => "cd_rel_err(probe)".into(),
            cylinder::LoadMethod::Reaction => "cd_rel_err(reaction)".into(),
            other => format!("cd_rel_err({other:?})"),
        };
    }
    r
}

/// Marker line in the report: text above it is hand-written and kept when the report is regenerated.
pub const GENERATED_MARKER: &str =
    "<!-- atlas:generated (everything below is written by `capillary atlas`) -->";

/// Writes `atlas.csv`, the Markdown report and the Pareto figures.
///
/// `csv_path` receives the CSV; `report_path` the Markdown; figures go to `figure_dir/atlas_<problem>.png` and
/// are linked from the report by `figure_link/atlas_<problem>.png`.
///
/// # Errors
/// [`AtlasError::Io`], [`AtlasError::Plot`].
pub fn write_outputs(
    records: &[Record],
    csv_path: &Path,
    report_path: &Path,
    figure_dir: &Path,
    figure_link: &str,
    csv_link: &str,
) -> Result<Vec<PathBuf>, AtlasError> {
    let mut written = Vec::new();
    for p in [csv_path, report_path] {
        if let Some(d) = p.parent()
            && !d.as_os_str().is_empty()
        {
            std::fs::create_dir_all(d).map_err(|e| io_err(d, e))?;
        }
    }
    std::fs::create_dir_all(figure_dir).map_err(|e| io_err(figure_dir, e))?;
    std::fs::write(csv_path, to_csv(records)).map_err(|e| io_err(csv_path, e))?;
    written.push(csv_path.to_path_buf());
    let mut figures = Vec::new();
    for p in Problem::ALL {
        let rows: Vec<&Record> = records.iter().filter(|r| r.problem == p.name()).collect();
        if rows.is_empty() {
            continue;
        }
        let png = plot::pareto_png(&rows, p)?;
        let name = format!("atlas_{}.png", p.name());
        let path = figure_dir.join(&name);
        std::fs::write(&path, png).map_err(|e| io_err(&path, e))?;
        written.push(path);
        figures.push((p, format!("{figure_link}/{name}")));
    }
    let generated = report::markdown(records, &figures, csv_link);
    // hand-written text above the marker of an existing report is kept
    let md = match std::fs::read_to_string(report_path) {
        Ok(old) if old.contains(GENERATED_MARKER) => {
            let keep = &old[..old.find(GENERATED_MARKER).unwrap_or(0)];
            // the hand-written part has the title: start the generated part at its first section
            let body = generated
                .find("\n## ")
                .map_or(&generated[..], |i| &generated[i + 1..]);
            format!("{keep}{GENERATED_MARKER}\n\n{body}")
        }
        _ => generated,
    };
    std::fs::write(report_path, md).map_err(|e| io_err(report_path, e))?;
    written.push(report_path.to_path_buf());
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn convergence_order_of_an_exact_power_law() {
        let ladder: Vec<(usize, f64)> = [8, 16, 32, 64]
            .iter()
            .map(|&n| (n, 3.0 * (n as f64).powf(-2.0)))
            .collect();
        let o = convergence_order(&ladder).unwrap();
        assert!((o - 2.0).abs() < 1e-12, "order {o} of e = 3 N^-2");
        assert!(convergence_order(&ladder[..1]).is_none());
    }

    #[test]
    fn csv_round_trip() {
        let el = Elapsed {
            wall: 1.5,
            cpu: 1.25,
            clock: clock::CpuClock::Schedstat,
        };
        let r = Record::new("poiseuille", 32, "rel_l2_u", 1.25e-4, el, 1000, 330)
            .with("tau", 0.8)
            .knob("tau", "0.8");
        let text = to_csv(std::slice::from_ref(&r));
        let back = parse_csv(&text).unwrap();
        assert_eq!(back.len(), 1);
        assert_eq!(back[0].error, r.error);
        assert_eq!(back[0].get("tau"), Some(0.8));
        assert_eq!(back[0].knob, "tau");
        assert!(parse_csv("a,b\n").is_err());
        assert!(parse_csv(&format!("{CSV_HEADER}\n1,2,3\n")).is_err());
    }
}
