//! `capillary` — command-line front end of the capillary workspace.
//!
//! ```text
//! capillary run [SCENE.toml] [--out DIR] [--resume] [--force] [--dry-run] [--set KEY=VALUE]... [--profile]
//!               [--threads serial|rayon] [--preset draft|default|fine]
//! capillary sweep [SWEEP.toml] [--out DIR] [--jobs N]
//! capillary scenes
//! capillary info SCENE.toml [--set KEY=VALUE]... [--preset draft|default|fine]
//! capillary atlas [--problem poiseuille|schafer-turek|scene|all] [--quick] [--out DIR] [--docs] [--from-csv F]
//! ```
//!
//! `--preset NAME` (run, info) applies a named set of overrides to the scene before validation
//! (`capillary::atlas::presets`; values and measured error/cost in docs/accuracy-cost.md). `atlas` runs the
//! accuracy–cost atlas (`capillary::atlas`): reference problems across the numerical knobs, each run's error and
//! CPU/wall time, written as a CSV, a Markdown report and Pareto figures.
//!
//! Without a command, `capillary` does `capillary run` (so `cargo run --release` runs the default scene).
//! `run` without a file runs the embedded default scene (a circular cell over a soft adhering particle,
//! h/b = 0.25) and writes to `out/<scene>/`; a registered scene name (see `capillary scenes`) is accepted in
//! place of a file. `sweep` without a file runs the study's matrix under `out/<sweep>/<case>/`, cases in
//! parallel, skipping finished ones. Invalid input exits with status 2 and a message naming the field, its value
//! and the accepted range; nothing is written before the configuration is valid.
//!
//! `--set KEY=VALUE` (run, info; repeatable) sets a dotted field of the scene TOML before it is parsed, so it is
//! validated exactly like the file (`--set cell.ca=2e-3 --set run.seed=7`); the value is a TOML value, a bare
//! word is a string. A key that `--preset` also sets is refused. `run --dry-run` validates and prints what
//! `info` prints, and writes nothing.
//!
//! # Exit codes
//! | code | meaning |
//! | --- | --- |
//! | 0 | success (also when stdout is closed early, e.g. `capillary scenes \| head -1`: printing stops quietly and a run carries on writing its directory) |
//! | 1 | the run failed (a step diverged, a file could not be written, stdout full) |
//! | 2 | invalid input: a bad or unknown field or value, a missing/unreadable/non-UTF-8 scene file, a directory, an unknown scene, an unusable checkpoint, an output directory of another configuration; nothing was written |
//! | 130 | interrupted by SIGINT or SIGTERM: the current step was finished, a checkpoint and the time series written (continue with `--resume`) |

use anyhow::{Context, Result, bail};
use capillary_cases::config::SceneConfig;
use capillary_cases::run::{CaseOutcome, RunEvent, RunOptions, run_case};
use capillary_cases::scenes::{self, SCENES};
use capillary_cases::sweep::SweepConfig;
use capillary_cases::table::ParameterTable;
use clap::{Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// What `run` writes, and the exit codes (shown by `--help`).
const OUTPUTS_HELP: &str = "\
Outputs of `run` (in --out DIR, default out/<scene name>/):
  config.hash                 hash of the configuration the directory belongs to
  config.toml                 the validated configuration, as run
  parameters.md, .csv         the parameter table (also printed to stdout)
  timeseries.csv              δp, r/H, N_L/N_L,0 against t·u_max/H
  summary.json                the summary; its presence marks a finished run
  timeseries.png, shapes.png  figures (output.png)
  run.pvd, vtk/*.vti, *.vtp   VTK snapshots every run.vtk_every (output.vtk)
  checkpoint.json             last checkpoint (removed when the run finishes)
`sweep` writes one such directory per case under out/<sweep name>/<case>/ and
overview.csv, overview_*.png; pre-relaxed shapes are cached in .cache/.

A directory belongs to one configuration: a run of another configuration is
refused unless --force (which removes the run outputs first).

Exit codes: 0 success (also when stdout is closed early); 1 the run failed
(divergence, write error, stdout full); 2 invalid input (nothing written);
130 interrupted by SIGINT/SIGTERM (checkpoint written: continue with --resume).";

#[derive(Parser, Debug)]
#[command(
    name = "capillary",
    version,
    about = "Deformable cells and adhering carriers in a capillary (D2Q9 LBM + MLS IBM)",
    after_help = OUTPUTS_HELP
)]
struct Cli {
    /// What to do; without a command, `run` with the embedded default scene.
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum ThreadsArg {
    /// One thread.
    Serial,
    /// rayon over rows (bitwise identical results).
    Rayon,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum ProblemArg {
    /// Plane Poiseuille (analytic; lbm-core).
    Poiseuille,
    /// Schäfer–Turek 2D-1, Re = 20 (published; lbm-core + ibm-mls).
    SchaferTurek,
    /// The study's scene `cell_over_adhering_particle` (against its finest setting).
    Scene,
    /// All three.
    All,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one scene (default: the embedded cell over a soft adhering particle, h/b = 0.25).
    #[command(after_help = OUTPUTS_HELP)]
    Run(RunArgs),
    /// Run a sweep (default: the study's matrix); finished cases are skipped.
    Sweep {
        /// Sweep TOML file.
        sweep: Option<PathBuf>,
        /// Root output directory (default: out/<sweep name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Cases run at once (default: sweep file's parallel_cases, else the number of cores).
        #[arg(long)]
        jobs: Option<usize>,
        #[command(flatten)]
        slurm: SlurmArgs,
    },
    /// Swept-off phase diagram (default: the embedded small example): per row of a 2D parameter plane, the
    /// boundary between attached and swept-off particles on the search axis, by bisection with seed repeats.
    /// Writes phase.csv, boundary.csv, phase.json and phase.{png,svg} in --out, every run under runs/; finished
    /// runs are reused (rerun to resume). See docs/phase-diagram.md.
    Phase {
        /// Phase TOML file (see docs/phase-diagram.md; `capillary_cases::phase`).
        phase: Option<PathBuf>,
        /// Output directory (default: out/<phase name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Runs at once on this machine (default: the file's parallel_runs, else the number of cores).
        #[arg(long)]
        jobs: Option<usize>,
        #[command(flatten)]
        slurm: SlurmArgs,
    },
    /// One case of a Slurm array round (run by the array's batch script; see docs/cluster.md).
    #[command(hide = true)]
    Task {
        /// The round's tasks.txt (one case TOML path per line).
        list: PathBuf,
        /// Line of the list (the array task id).
        index: usize,
        /// Directory holding the run directories.
        #[arg(long)]
        runs: PathBuf,
    },
    /// Redraw the figures of a run or sweep directory from its files (timeseries.csv, config.toml, shapes.json):
    /// a run's timeseries.{png,svg} and shapes.{png,svg}; a sweep's case figures (Cell Alone baseline),
    /// overview_*.{png,svg} and the multi-case panels panels_*.{png,svg}. Exit status 2 if DIR is neither.
    Plot {
        /// Run directory (out/<scene>/) or sweep directory (out/<sweep>/).
        dir: PathBuf,
    },
    /// List the registered scenes.
    Scenes,
    /// Validate a scene and print its parameter table (writes nothing).
    Info {
        /// Scene TOML file or registered scene name.
        scene: String,
        /// Set a dotted field of the scene before validation, e.g. `--set cell.ca=2e-3` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[arg(long, value_name = "NAME", long_help = capillary::atlas::presets::PRESETS_HELP)]
        /// Named set of overrides applied before validation: draft, default, fine.
        preset: Option<String>,
    },
    /// Accuracy–cost atlas: reference problems across the numerical knobs (error, CPU and wall time per run).
    Atlas {
        /// Which problem(s) to run.
        #[arg(long, value_enum, default_value = "all")]
        problem: ProblemArg,
        /// CI-sized smoke test (coarse ladders, no knob sweeps, short runs; about a minute).
        #[arg(long)]
        quick: bool,
        /// Output directory for atlas.csv, accuracy-cost.md and figures/ (default out/atlas).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write into the documentation instead: docs/accuracy-cost.md, docs/figures/atlas_*.png and
        /// docs/figures/atlas_runs.csv.
        #[arg(long)]
        docs: bool,
        /// Cases run at once, each single-threaded (default 1; more share memory bandwidth and inflate CPU time
        /// a little).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Run only these knobs (comma-separated, e.g. `retraction,probe_distance`; default: all).
        #[arg(long, value_delimiter = ',')]
        knobs: Vec<String>,
        /// Do not run: re-render the report and figures from these atlas CSV files (merged).
        #[arg(long, num_args = 1..)]
        from_csv: Vec<PathBuf>,
    },
}

/// Running cases as Slurm job arrays (docs/cluster.md).
#[derive(clap::Args, Debug, Clone, Default)]
struct SlurmArgs {
    /// Run the cases as Slurm job arrays instead of on this machine (sbatch and squeue on PATH, the output
    /// directory on a file system the nodes share; see docs/cluster.md).
    #[arg(long)]
    slurm: bool,
    /// Slurm partition (default: the cluster's default).
    #[arg(long, requires = "slurm")]
    partition: Option<String>,
    /// Time limit per array task, in Slurm's format (e.g. 02:00:00).
    #[arg(long = "slurm-time", value_name = "TIME", requires = "slurm")]
    slurm_time: Option<String>,
    /// CPUs per array task (each case runs on one thread; default 1).
    #[arg(long, requires = "slurm")]
    cpus_per_task: Option<u32>,
    /// At most this many array tasks at once (sbatch --array=0-N%M).
    #[arg(long, requires = "slurm")]
    max_running: Option<usize>,
    /// Most tasks per array: a larger round is submitted as several arrays (keep it below the cluster's
    /// MaxArraySize; default 1000).
    #[arg(long, requires = "slurm")]
    array_limit: Option<usize>,
    /// Further sbatch argument, passed as given (repeatable), e.g. --sbatch-arg=--account=abc.
    #[arg(
        long = "sbatch-arg",
        value_name = "ARG",
        allow_hyphen_values = true,
        requires = "slurm"
    )]
    sbatch_arg: Vec<String>,
    /// Shell line run by each task before its case (repeatable), e.g. --slurm-prologue 'module load gcc'.
    #[arg(long = "slurm-prologue", value_name = "LINE", requires = "slurm")]
    slurm_prologue: Vec<String>,
}

impl SlurmArgs {
    fn options(&self) -> Result<capillary::cluster::SlurmOptions> {
        if self.cpus_per_task == Some(0) {
            return Err(invalid("--cpus-per-task 0: give at least 1"));
        }
        if self.max_running == Some(0) {
            return Err(invalid("--max-running 0: give at least 1"));
        }
        if self.array_limit == Some(0) {
            return Err(invalid("--array-limit 0: give at least 1"));
        }
        // refused before anything is written: Slurm's commands must be there
        for tool in ["sbatch", "squeue"] {
            let found = std::process::Command::new(tool)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success());
            if !found {
                return Err(invalid(format!(
                    "--slurm: `{tool} --version` does not run here (install Slurm's client commands or put them \
                     on PATH; docs/cluster.md)"
                )));
            }
        }
        Ok(capillary::cluster::SlurmOptions {
            partition: self.partition.clone(),
            time: self.slurm_time.clone(),
            cpus_per_task: self.cpus_per_task.unwrap_or(1),
            max_running: self.max_running,
            array_limit: self.array_limit.unwrap_or(1000),
            extra: self.sbatch_arg.clone(),
            prologue: self.slurm_prologue.clone(),
            ..Default::default()
        })
    }
}

/// Invalid input found by the CLI itself (file, scene name, `--set`, `--jobs`): exit code 2.
#[derive(Debug)]
struct Invalid(String);

impl std::fmt::Display for Invalid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Invalid {}

fn invalid(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(Invalid(msg.into()))
}

/// A sweep stopped by SIGINT/SIGTERM: exit code 130.
#[derive(Debug)]
struct SweepInterrupted;

impl std::fmt::Display for SweepInterrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(
            "sweep interrupted: finished cases are kept, running ones checkpointed; rerun the sweep to continue",
        )
    }
}

impl std::error::Error for SweepInterrupted {}

/// Writing to stdout failed with something else than a closed pipe (e.g. a full disk): exit code 1.
#[derive(Debug)]
struct StdoutError(std::io::Error);

impl std::fmt::Display for StdoutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot write to stdout: {}", self.0)
    }
}

impl std::error::Error for StdoutError {}

/// Set once stdout is closed (broken pipe): printing stops quietly.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Prints a line to stdout. A closed pipe is not an error (printing stops); any other failure is.
fn out_line(text: &str) -> Result<()> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut o = std::io::stdout().lock();
    match writeln!(o, "{text}").and_then(|()| o.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(e) => Err(anyhow::Error::new(StdoutError(e))),
    }
}

/// Prints a line to stderr, ignoring failures (a closed stderr must not abort a run).
fn err_line(text: &str) {
    let _ = writeln!(std::io::stderr(), "{text}");
}

/// The TOML text of a scene argument (file or registered name) and its origin for messages.
fn scene_text(arg: Option<&str>) -> Result<(String, String)> {
    let Some(s) = arg else {
        return Ok((
            capillary_cases::DEFAULT_SCENE_TOML.to_string(),
            "<embedded default scene>".into(),
        ));
    };
    let p = Path::new(s);
    if p.is_dir() {
        return Err(invalid(format!(
            "`{s}` is a directory, not a scene TOML file"
        )));
    }
    if p.is_file() {
        let bytes = std::fs::read(p).map_err(|e| invalid(format!("cannot read `{s}`: {e}")))?;
        let text = String::from_utf8(bytes)
            .map_err(|e| invalid(format!("`{s}` is not UTF-8 text ({e})")))?;
        return Ok((text, p.display().to_string()));
    }
    match scenes::find(s) {
        Ok(e) => Ok((e.toml.to_string(), format!("<embedded {}>", e.name))),
        Err(_) => Err(invalid(format!(
            "`{s}` is neither a readable file nor a registered scene (see `capillary scenes`)"
        ))),
    }
}

/// Parses `KEY=VALUE` of `--set`: the value as a TOML value, or a bare word as a string.
fn parse_set(arg: &str) -> Result<(String, toml::Value)> {
    let Some((k, v)) = arg.split_once('=') else {
        return Err(invalid(format!("--set `{arg}`: expected KEY=VALUE")));
    };
    let (k, v) = (k.trim(), v.trim());
    let key_ok = !k.is_empty()
        && k.split('.')
            .all(|p| !p.is_empty() && p.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'));
    if !key_ok {
        return Err(invalid(format!(
            "--set `{arg}`: the key must be a dotted field name such as `cell.ca`"
        )));
    }
    let value = match toml::from_str::<toml::Table>(&format!("v = {v}")) {
        Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(v.into())),
        Err(_) => toml::Value::String(v.into()),
    };
    Ok((k.to_string(), value))
}

/// Loads a scene, applies `--set` to its TOML before parsing (so it is validated like the file), then `--preset`.
fn load_scene(arg: Option<&str>, sets: &[String], preset: Option<&str>) -> Result<SceneConfig> {
    let (text, origin) = scene_text(arg)?;
    let cfg = if sets.is_empty() {
        SceneConfig::from_toml_str(&text, &origin)?
    } else {
        let mut table: toml::Table =
            toml::from_str(&text).map_err(|e| capillary_cases::CasesError::Parse {
                origin: origin.clone(),
                message: e.to_string(),
            })?;
        let preset_keys: Vec<String> = preset
            .and_then(|p| {
                capillary::atlas::presets::presets()
                    .into_iter()
                    .find(|x| x.name == p)
            })
            .map(|p| p.overrides.iter().map(|o| o.key.clone()).collect())
            .unwrap_or_default();
        for a in sets {
            let (k, v) = parse_set(a)?;
            if preset_keys.contains(&k) {
                return Err(invalid(format!(
                    "--set `{k}` conflicts with --preset, which sets it too"
                )));
            }
            capillary_cases::sweep::set_field(&mut table, &k, v)?;
        }
        let text = toml::to_string(&table).map_err(|e| invalid(format!("--set: {e}")))?;
        SceneConfig::from_toml_str(&text, &format!("{origin} with --set"))?
    };
    with_preset(cfg, preset)
}

fn with_preset(cfg: SceneConfig, preset: Option<&str>) -> Result<SceneConfig> {
    Ok(match preset {
        Some(p) => capillary::atlas::presets::apply(&cfg, p)?,
        None => cfg,
    })
}

/// Options of `capillary run` (the flags of [`Command::Run`]).
#[derive(clap::Args, Debug, Default)]
struct RunArgs {
    /// Scene TOML file or registered scene name.
    scene: Option<String>,
    /// Output directory (default: out/<scene name>/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Continue from checkpoint.json in the output directory (of the same configuration; only run.t_end may
    /// change). Without a checkpoint the run starts from step 0 and says so; a finished run is left alone.
    #[arg(long)]
    resume: bool,
    /// Remove the run outputs already in the output directory (of any configuration) before running.
    #[arg(long)]
    force: bool,
    /// Validate and print the parameter table (what `info` prints); write nothing.
    #[arg(long)]
    dry_run: bool,
    /// Set a dotted field of the scene before validation, e.g. `--set cell.ca=2e-3` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Print wall-clock time per stage of the coupled step.
    #[arg(long)]
    profile: bool,
    /// Fluid kernel threads.
    #[arg(long, value_enum)]
    threads: Option<ThreadsArg>,
    /// Threads of the one scene's coupled step (1–16): the fluid's rows and the immersed boundary's coupling
    /// pass split over a team of threads that spin between the step's loops (results do not depend on it;
    /// docs/performance.md measures it).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..=16))]
    team: u16,
    #[arg(long, value_name = "NAME", long_help = capillary::atlas::presets::PRESETS_HELP)]
    /// Named set of overrides applied before validation: draft, default, fine.
    preset: Option<String>,
}

/// A flag set by SIGINT/SIGTERM (a second signal exits at once with code 130).
fn stop_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // the order matters: the conditional exit sees the flag of an earlier signal
        let _ = signal_hook::flag::register_conditional_shutdown(sig, 130, Arc::clone(&flag));
        let _ = signal_hook::flag::register(sig, Arc::clone(&flag));
    }
    flag
}

fn cmd_run(a: RunArgs) -> Result<()> {
    let cfg = load_scene(a.scene.as_deref(), &a.set, a.preset.as_deref())?;
    // validate before anything touches the disk
    let conv = cfg.validate()?;
    let table = ParameterTable::new(&cfg, &conv)?;
    // printed before the run writes anything: a full stdout fails here, cleanly
    out_line(&table.to_markdown())?;
    let out_dir = a.out.unwrap_or_else(|| Path::new("out").join(&cfg.name));
    if a.dry_run {
        err_line(&format!(
            "dry run: valid; a run would write to {} (nothing written)",
            out_dir.display()
        ));
        return Ok(());
    }
    let threads = a.threads.map(|t| match t {
        ThreadsArg::Serial => lbm_core::Threads::Serial,
        ThreadsArg::Rayon => lbm_core::Threads::Rayon,
    });
    let opts = RunOptions {
        out_dir: out_dir.clone(),
        resume: a.resume,
        threads,
        team: usize::from(a.team),
        cache_dir: None,
        max_steps: None,
        profile: a.profile,
        force: a.force,
        stop: Some(stop_flag()),
    };
    let bar = ProgressBar::new(1);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40.cyan/blue} {msg} ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    // indicatif hides the bar when stderr is not a terminal: then print a line every 10 %
    let tty = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let started = std::time::Instant::now();
    let mut next_tenth = 1u64;
    let mut on_event = |ev: RunEvent| match ev {
        // printed above, before the run started
        RunEvent::Table(_) => {}
        RunEvent::Message(m) => {
            if tty {
                bar.println(m)
            } else {
                err_line(&m)
            }
        }
        RunEvent::Progress(p) => {
            bar.set_length(p.total);
            bar.set_position(p.step);
            bar.set_message(format!(
                "t·u_max/H = {:.3}/{}  step {}/{}",
                p.t_star, p.t_end, p.step, p.total
            ));
            if !tty && p.step * 10 >= next_tenth * p.total {
                let el = started.elapsed().as_secs_f64();
                let eta = el * (p.total - p.step) as f64 / p.step.max(1) as f64;
                err_line(&format!(
                    "t·u_max/H = {:.3}/{} (step {}/{}), elapsed {el:.0} s, ETA {eta:.0} s",
                    p.t_star, p.t_end, p.step, p.total
                ));
                next_tenth = p.step * 10 / p.total.max(1) + 1;
            }
        }
        _ => {}
    };
    let summary = run_case(&cfg, &opts, &mut on_event);
    bar.finish_and_clear();
    let summary = summary?;
    // a full stdout after the run is reported (exit 1); the outputs are complete on disk
    out_line(&serde_json::to_string_pretty(&summary)?)?;
    out_line(&format!("output written to {}", out_dir.display()))?;
    Ok(())
}

/// A sweep or phase definition: the embedded default without a file, else the file parsed by `parse`, with the
/// file's folder (relative paths in it resolve there). Read errors name `what` and the path.
fn definition<T>(
    file: Option<&Path>,
    what: &str,
    default: impl FnOnce() -> std::result::Result<T, capillary_cases::CasesError>,
    parse: impl FnOnce(&str, &str) -> std::result::Result<T, capillary_cases::CasesError>,
) -> Result<(T, Option<PathBuf>)> {
    let Some(p) = file else {
        return Ok((default()?, None));
    };
    if p.is_dir() {
        return Err(invalid(format!("{what} `{}` is a directory", p.display())));
    }
    let bytes = std::fs::read(p).map_err(|e| invalid(format!("{what} `{}`: {e}", p.display())))?;
    let text = String::from_utf8(bytes)
        .map_err(|e| invalid(format!("{what} `{}` is not UTF-8 text ({e})", p.display())))?;
    Ok((
        parse(&text, &p.display().to_string())?,
        p.parent().map(Path::to_path_buf),
    ))
}

/// Runs at once: `--jobs`, else the definition's own setting, else the number of cores.
fn jobs_or_cores(jobs: Option<usize>, configured: Option<usize>) -> usize {
    jobs.or(configured)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

fn cmd_sweep(
    sweep: Option<PathBuf>,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    slurm: &SlurmArgs,
) -> Result<()> {
    let (sc, dir) = definition(
        sweep.as_deref(),
        "sweep file",
        SweepConfig::study,
        SweepConfig::from_toml_str,
    )?;
    // expand and validate every case before running any
    let cases = sc.expand(dir.as_deref())?;
    let root = out.unwrap_or_else(|| Path::new("out").join(&sc.name));
    if jobs == Some(0) {
        return Err(invalid("--jobs 0: give at least 1 case at a time"));
    }
    let jobs = jobs_or_cores(jobs, sc.parallel_cases);
    out_line(&format!(
        "sweep `{}`: {} cases, {} at a time, under {}",
        sc.name,
        cases.len(),
        jobs,
        root.display()
    ))?;
    let bar = ProgressBar::new(cases.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "[{elapsed_precise}] {bar:40.cyan/blue} {pos}/{len} cases ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let on_case = |name: &str, o: &CaseOutcome| {
        let line = match o {
            CaseOutcome::Done(s) => format!("done    {name} ({:.1} s)", s.wall_seconds),
            CaseOutcome::Skipped(_) => format!("skipped {name} (finished earlier)"),
            CaseOutcome::Recomputed(s, why) => {
                format!("redone  {name} ({:.1} s; {why})", s.wall_seconds)
            }
            CaseOutcome::Failed(e) => format!("FAILED  {name}: {e}"),
        };
        if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            bar.println(line);
        } else {
            err_line(&line);
        }
        bar.inc(1);
    };
    let stop = stop_flag();
    let results = if slurm.slurm {
        let opts = slurm.options()?;
        let reused: Vec<bool> = cases
            .iter()
            .map(|c| capillary::cluster::finished(c, &root))
            .collect();
        let failed = capillary::cluster::run_round(
            &format!("capillary-{}", sc.name),
            0,
            &cases,
            &root,
            &root.join(".slurm"),
            &opts,
            &mut |id, n| err_line(&format!("submitted Slurm array {id} ({n} tasks)")),
        )?;
        cases
            .iter()
            .zip(reused)
            .map(|(c, was)| {
                let o = match failed.iter().find(|(n, _)| n == &c.name) {
                    Some((_, e)) => CaseOutcome::Failed(capillary_cases::CasesError::RunsFailed {
                        job: format!("sweep `{}`", sc.name),
                        failed: vec![e.clone()],
                    }),
                    None => match capillary_cases::output::RunOutput::new(root.join(&c.name))
                        .read_summary()
                    {
                        Ok(s) if was => CaseOutcome::Skipped(s),
                        Ok(s) => CaseOutcome::Done(s),
                        Err(e) => CaseOutcome::Failed(e),
                    },
                };
                on_case(&c.name, &o);
                (c.name.clone(), o)
            })
            .collect()
    } else {
        capillary_cases::run::run_sweep_with_stop(
            &cases,
            &root,
            jobs,
            Some(Arc::clone(&stop)),
            &on_case,
        )
    };
    bar.finish_and_clear();
    capillary_cases::run::write_sweep_overview(&root, &results)?;
    out_line(&format!(
        "overview: {} (overview.csv, overview_*.png)",
        root.display()
    ))?;
    let failed = results
        .iter()
        .filter(|(_, o)| matches!(o, CaseOutcome::Failed(_)))
        .count();
    out_line(&format!("{} cases: {} failed", results.len(), failed))?;
    if stop.load(Ordering::Relaxed) {
        return Err(anyhow::Error::new(SweepInterrupted));
    }
    if failed > 0 {
        bail!("{failed} sweep case(s) failed");
    }
    Ok(())
}

/// `capillary phase`: the swept-off phase diagram, on this machine or as Slurm job arrays.
fn cmd_phase(
    file: Option<PathBuf>,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    slurm: &SlurmArgs,
) -> Result<()> {
    use capillary_cases::phase::{PhaseConfig, run_phase};
    let (pc, dir) = definition(
        file.as_deref(),
        "phase file",
        PhaseConfig::example,
        PhaseConfig::from_toml_str,
    )?;
    if jobs == Some(0) {
        return Err(invalid("--jobs 0: give at least 1 run at a time"));
    }
    let opts = if slurm.slurm {
        Some(slurm.options()?)
    } else {
        None
    };
    // every axis value, range and the criterion checked before anything is written
    let plan = pc.prepare(dir.as_deref())?;
    let root = out.unwrap_or_else(|| Path::new("out").join(&pc.name));
    let jobs = jobs_or_cores(jobs, pc.parallel_runs);
    out_line(&format!(
        "phase `{}`: {} rows of {} × a search on {} in [{}, {}] ({} rounds), {} seeds per point, {} under {}",
        pc.name,
        pc.rows.values.len(),
        pc.rows.field,
        pc.search.field,
        pc.search.lo,
        pc.search.hi,
        pc.search.rounds,
        pc.seeds,
        if opts.is_some() {
            "Slurm arrays".to_string()
        } else {
            format!("{jobs} at a time")
        },
        root.display()
    ))?;
    let t0 = std::time::Instant::now();
    let stop = stop_flag();
    let slurm_dir = root.join(".slurm");
    let mut runner =
        |round: usize,
         cases: &[SceneConfig],
         runs: &Path|
         -> std::result::Result<Vec<(String, String)>, capillary_cases::CasesError> {
            if let Some(o) = &opts {
                capillary::cluster::run_round(
                    &format!("capillary-{}-r{round}", pc.name),
                    round,
                    cases,
                    runs,
                    &slurm_dir,
                    o,
                    &mut |id, n| err_line(&format!("  submitted Slurm array {id} ({n} tasks)")),
                )
                .map_err(|e| capillary_cases::CasesError::Output {
                    what: format!("the Slurm round {round}"),
                    message: format!("{e:#}"),
                })
            } else {
                let res = capillary_cases::run::run_sweep_with_stop(
                    cases,
                    runs,
                    jobs,
                    Some(Arc::clone(&stop)),
                    &|_, _| {},
                );
                Ok(res
                    .into_iter()
                    .filter_map(|(n, o)| match o {
                        CaseOutcome::Failed(e) => Some((n, e.to_string())),
                        _ => None,
                    })
                    .collect())
            }
        };
    let report = run_phase(&plan, &root, &mut runner, &mut |round, n| {
        err_line(&format!("round {round}: {n} runs"));
    });
    if stop.load(Ordering::Relaxed) {
        return Err(anyhow::Error::new(SweepInterrupted));
    }
    let report = report?;
    for b in &report.boundary {
        let f = |v: Option<f64>| v.map_or("–".to_string(), |x| format!("{x:.4e}"));
        out_line(&format!(
            "{} = {}: {:?}, boundary {} in [{}, {}]{}",
            pc.rows.field,
            b.row_value,
            b.status,
            f(b.estimate),
            f(b.lower),
            f(b.upper),
            if b.censored { " (censored)" } else { "" }
        ))?;
    }
    let cpu: f64 = report.runs.iter().map(|r| r.wall_seconds).sum();
    out_line(&format!(
        "{} runs in {} rounds, {:.1} s wall ({:.1} s summed over runs); phase.csv, boundary.csv, phase.json, \
         phase.png in {}",
        report.runs.len(),
        report.rounds,
        t0.elapsed().as_secs_f64(),
        cpu,
        root.display()
    ))?;
    Ok(())
}

/// `capillary task LIST INDEX --runs DIR`: one case of a Slurm array round (the sweep's runner on one case).
fn cmd_task(list: &Path, index: usize, runs: &Path) -> Result<()> {
    let path = capillary::cluster::task_case(list, index)?;
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let cfg = SceneConfig::from_toml_str(&text, &path.display().to_string())?;
    cfg.validate()?;
    let stop = stop_flag();
    let res = capillary_cases::run::run_sweep_with_stop(
        std::slice::from_ref(&cfg),
        runs,
        1,
        Some(stop),
        &|_, _| {},
    );
    for (name, o) in res {
        match o {
            CaseOutcome::Failed(e) => return Err(anyhow::Error::new(e).context(name)),
            CaseOutcome::Skipped(_) => out_line(&format!("skipped {name} (finished earlier)"))?,
            CaseOutcome::Done(s) | CaseOutcome::Recomputed(s, _) => {
                out_line(&format!("done {name} ({:.1} s)", s.wall_seconds))?;
            }
        }
    }
    Ok(())
}

/// `capillary plot DIR`: redraws the figures of a run or sweep directory and lists the files written.
fn plot_dir(dir: &Path) -> Result<()> {
    for f in capillary_cases::output::plot::redraw(dir)? {
        out_line(&format!("wrote {}", f.display()))?;
    }
    Ok(())
}

fn cmd_info(scene: &str, sets: &[String], preset: Option<&str>) -> Result<()> {
    let cfg = load_scene(Some(scene), sets, preset)?;
    let conv = cfg.validate()?;
    let t = ParameterTable::new(&cfg, &conv)?;
    out_line(&t.to_markdown())
}

fn cmd_atlas(
    problem: ProblemArg,
    quick: bool,
    out: Option<PathBuf>,
    docs: bool,
    jobs: usize,
    knobs: Vec<String>,
    from_csv: &[PathBuf],
) -> Result<()> {
    use capillary::atlas::{self, AtlasOptions, Problem};
    let records = if from_csv.is_empty() {
        let problems = match problem {
            ProblemArg::Poiseuille => vec![Problem::Poiseuille],
            ProblemArg::SchaferTurek => vec![Problem::SchaferTurek],
            ProblemArg::Scene => vec![Problem::Scene],
            ProblemArg::All => Problem::ALL.to_vec(),
        };
        let started = std::time::Instant::now();
        let on_record = |r: &atlas::Record| {
            err_line(&format!(
                "[{:6.0} s] {:<13} {:<24} {:<22} N={:<4} {} = {:.3e}  cpu {:.2} s  wall {:.2} s  {:.1} MLUPS",
                started.elapsed().as_secs_f64(),
                r.problem,
                r.knob,
                r.value,
                r.resolution,
                r.metric,
                r.error,
                r.cpu_s,
                r.wall_s,
                r.mlups
            ))
        };
        let on_failure = |knob: &str, value: &str, e: &atlas::AtlasError| {
            err_line(&format!("skipped {knob} = {value}: {e}"))
        };
        atlas::run_atlas(
            &AtlasOptions {
                problems,
                quick,
                jobs,
                knobs,
            },
            &on_record,
            &on_failure,
        )?
    } else {
        let mut all = Vec::new();
        for p in from_csv {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            all.extend(atlas::parse_csv(&text).with_context(|| p.display().to_string())?);
        }
        all
    };
    let written = if docs {
        atlas::write_outputs(
            &records,
            Path::new("docs/figures/atlas_runs.csv"),
            Path::new("docs/accuracy-cost.md"),
            Path::new("docs/figures"),
            "figures",
            "figures/atlas_runs.csv",
        )?
    } else {
        let dir = out.unwrap_or_else(|| Path::new("out").join("atlas"));
        atlas::write_outputs(
            &records,
            &dir.join("atlas.csv"),
            &dir.join("accuracy-cost.md"),
            &dir.join("figures"),
            "figures",
            "atlas.csv",
        )?
    };
    out_line(&format!("{} runs", records.len()))?;
    for w in written {
        out_line(&format!("wrote {}", w.display()))?;
    }
    Ok(())
}

/// Exit code of an error (see the module docs): 2 for invalid input, 130 for an interruption, 1 otherwise.
fn exit_code(e: &anyhow::Error) -> i32 {
    use capillary_cases::CasesError as E;
    if e.downcast_ref::<Invalid>().is_some() {
        return 2;
    }
    if e.downcast_ref::<SweepInterrupted>().is_some() {
        return 130;
    }
    match e.downcast_ref::<E>() {
        Some(E::Interrupted { .. }) => 130,
        Some(
            E::OutOfRange { .. }
            | E::Inconsistent(_)
            | E::Parse { .. }
            | E::Units(_)
            | E::UnknownScene(_)
            | E::Refused { .. },
        ) => 2,
        _ => 1,
    }
}

/// The error and its causes, each printed once (a cause whose text the message already contains is skipped, so
/// an OS message is not repeated).
fn error_text(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !text.contains(&c) {
            text.push_str(": ");
            text.push_str(&c);
        }
    }
    text
}

fn main() {
    let cli = Cli::parse();
    let command = cli.command.unwrap_or(Command::Run(RunArgs::default()));
    let r = match command {
        Command::Run(a) => cmd_run(a),
        Command::Sweep {
            sweep,
            out,
            jobs,
            slurm,
        } => cmd_sweep(sweep, out, jobs, &slurm),
        Command::Phase {
            phase,
            out,
            jobs,
            slurm,
        } => cmd_phase(phase, out, jobs, &slurm),
        Command::Task { list, index, runs } => cmd_task(&list, index, &runs),
        Command::Plot { dir } => plot_dir(&dir),
        Command::Scenes => SCENES
            .iter()
            .try_for_each(|e| out_line(&format!("{:<26} {}", e.name, e.summary))),
        Command::Info { scene, set, preset } => cmd_info(&scene, &set, preset.as_deref()),
        Command::Atlas {
            problem,
            quick,
            out,
            docs,
            jobs,
            knobs,
            from_csv,
        } => cmd_atlas(problem, quick, out, docs, jobs, knobs, &from_csv),
    };
    if let Err(e) = r {
        err_line(&format!("error: {}", error_text(&e)));
        std::process::exit(exit_code(&e));
    }
}
