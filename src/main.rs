//! `capillary` — command-line front end of the capillary workspace.
//!
//! ```text
//! capillary run [SCENE.toml] [--out DIR] [--resume] [--profile] [--threads serial|rayon]
//! capillary sweep [SWEEP.toml] [--out DIR] [--jobs N]
//! capillary scenes
//! capillary info SCENE.toml [--preset draft|default|fine]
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

use anyhow::{Context, Result, bail};
use capillary_cases::config::SceneConfig;
use capillary_cases::run::{CaseOutcome, RunEvent, RunOptions, run_case, run_sweep};
use capillary_cases::scenes::{self, SCENES};
use capillary_cases::sweep::SweepConfig;
use capillary_cases::table::ParameterTable;
use clap::{Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};

#[derive(Parser, Debug)]
#[command(
    name = "capillary",
    version,
    about = "Deformable cells and adhering carriers in a capillary (D2Q9 LBM + MLS IBM)"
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
    Run {
        /// Scene TOML file or registered scene name.
        scene: Option<String>,
        /// Output directory (default: out/<scene name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Continue from checkpoint.json in the output directory.
        #[arg(long)]
        resume: bool,
        /// Print wall-clock time per stage of the coupled step.
        #[arg(long)]
        profile: bool,
        /// Fluid kernel threads.
        #[arg(long, value_enum)]
        threads: Option<ThreadsArg>,
        #[arg(long, value_name = "NAME", long_help = capillary::atlas::presets::PRESETS_HELP)]
        /// Named set of overrides applied before validation: draft, default, fine.
        preset: Option<String>,
    },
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

fn load_scene(arg: Option<&str>) -> Result<SceneConfig> {
    match arg {
        None => Ok(SceneConfig::from_toml_str(
            capillary_cases::DEFAULT_SCENE_TOML,
            "<embedded default scene>",
        )?),
        Some(s) => {
            let p = Path::new(s);
            if p.is_file() {
                Ok(SceneConfig::from_toml_file(p)?)
            } else if let Ok(e) = scenes::find(s) {
                Ok(e.config()?)
            } else {
                bail!(
                    "`{s}` is neither a readable file nor a registered scene (see `capillary scenes`)"
                )
            }
        }
    }
}

fn with_preset(cfg: SceneConfig, preset: Option<&str>) -> Result<SceneConfig> {
    Ok(match preset {
        Some(p) => capillary::atlas::presets::apply(&cfg, p)?,
        None => cfg,
    })
}

fn cmd_run(
    scene: Option<String>,
    out: Option<PathBuf>,
    resume: bool,
    profile: bool,
    threads: Option<ThreadsArg>,
    preset: Option<String>,
) -> Result<()> {
    let cfg = with_preset(load_scene(scene.as_deref())?, preset.as_deref())?;
    // validate before anything touches the disk
    cfg.validate()?;
    let out_dir = out.unwrap_or_else(|| Path::new("out").join(&cfg.name));
    let threads = threads.map(|t| match t {
        ThreadsArg::Serial => lbm_core::Threads::Serial,
        ThreadsArg::Rayon => lbm_core::Threads::Rayon,
    });
    let opts = RunOptions {
        out_dir: out_dir.clone(),
        resume,
        threads,
        cache_dir: None,
        max_steps: None,
        profile,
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
        RunEvent::Table(t) => println!("{t}"),
        RunEvent::Message(m) => {
            if tty {
                bar.println(m)
            } else {
                eprintln!("{m}")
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
                eprintln!(
                    "t·u_max/H = {:.3}/{} (step {}/{}), elapsed {el:.0} s, ETA {eta:.0} s",
                    p.t_star, p.t_end, p.step, p.total
                );
                next_tenth = p.step * 10 / p.total.max(1) + 1;
            }
        }
    };
    let summary = run_case(&cfg, &opts, &mut on_event)?;
    bar.finish_and_clear();
    println!("{}", serde_json::to_string_pretty(&summary)?);
    println!("output written to {}", out_dir.display());
    Ok(())
}

fn cmd_sweep(sweep: Option<PathBuf>, out: Option<PathBuf>, jobs: Option<usize>) -> Result<()> {
    let (sc, dir) = match &sweep {
        None => (SweepConfig::study()?, None),
        Some(p) => {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            (
                SweepConfig::from_toml_str(&text, &p.display().to_string())?,
                p.parent().map(Path::to_path_buf),
            )
        }
    };
    // expand and validate every case before running any
    let cases = sc.expand(dir.as_deref())?;
    let root = out.unwrap_or_else(|| Path::new("out").join(&sc.name));
    let jobs = jobs
        .or(sc.parallel_cases)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    println!(
        "sweep `{}`: {} cases, {} at a time, under {}",
        sc.name,
        cases.len(),
        jobs,
        root.display()
    );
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
            CaseOutcome::Failed(e) => format!("FAILED  {name}: {e}"),
        };
        if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            bar.println(line);
        } else {
            eprintln!("{line}");
        }
        bar.inc(1);
    };
    let results = run_sweep(&cases, &root, jobs, &on_case);
    bar.finish_and_clear();
    capillary_cases::run::write_sweep_overview(&root, &results)?;
    println!(
        "overview: {} (overview.csv, overview_*.png)",
        root.display()
    );
    let failed = results
        .iter()
        .filter(|(_, o)| matches!(o, CaseOutcome::Failed(_)))
        .count();
    println!("{} cases: {} failed", results.len(), failed);
    if failed > 0 {
        bail!("{failed} sweep case(s) failed");
    }
    Ok(())
}

fn cmd_info(scene: &str, preset: Option<&str>) -> Result<()> {
    let cfg = with_preset(load_scene(Some(scene))?, preset)?;
    let conv = cfg.validate()?;
    let t = ParameterTable::new(&cfg, &conv)?;
    println!("{}", t.to_markdown());
    Ok(())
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
            eprintln!(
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
            )
        };
        let on_failure = |knob: &str, value: &str, e: &atlas::AtlasError| {
            eprintln!("skipped {knob} = {value}: {e}")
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
    println!("{} runs", records.len());
    for w in written {
        println!("wrote {}", w.display());
    }
    Ok(())
}

fn main() {
    let cli = Cli::parse();
    let command = cli.command.unwrap_or(Command::Run {
        scene: None,
        out: None,
        resume: false,
        profile: false,
        threads: None,
        preset: None,
    });
    let r = match command {
        Command::Run {
            scene,
            out,
            resume,
            profile,
            threads,
            preset,
        } => cmd_run(scene, out, resume, profile, threads, preset),
        Command::Sweep { sweep, out, jobs } => cmd_sweep(sweep, out, jobs),
        Command::Plot { dir } => capillary_cases::output::plot::redraw(&dir)
            .map(|files| files.iter().for_each(|f| println!("wrote {}", f.display())))
            .map_err(Into::into),
        Command::Scenes => {
            for e in SCENES {
                println!("{:<26} {}", e.name, e.summary);
            }
            Ok(())
        }
        Command::Info { scene, preset } => cmd_info(&scene, preset.as_deref()),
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
        eprintln!("error: {e:#}");
        let code = if e
            .downcast_ref::<capillary_cases::CasesError>()
            .is_some_and(|c| {
                matches!(
                    c,
                    capillary_cases::CasesError::OutOfRange { .. }
                        | capillary_cases::CasesError::Inconsistent(_)
                        | capillary_cases::CasesError::Parse { .. }
                        | capillary_cases::CasesError::Units(_)
                        | capillary_cases::CasesError::UnknownScene(_)
                )
            }) {
            2
        } else {
            1
        };
        std::process::exit(code);
    }
}
