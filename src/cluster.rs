//! Running sweep cases and phase-diagram rounds as Slurm job arrays (`capillary sweep --slurm`,
//! `capillary phase --slurm`; docs/cluster.md).
//!
//! One round is one array: the driver writes each case's validated configuration to
//! `<work>/round-<k>/case-<i>.toml`, the list of those files to `tasks.txt` and the batch script `job.sh`
//! (`exec <this program> task tasks.txt $SLURM_ARRAY_TASK_ID --runs <runs root>`), submits it with
//! `sbatch --parsable --array=0-<n−1>` (several arrays of at most [`SlurmOptions::array_limit`] tasks for a large
//! round, each told its offset in the list through `CAPILLARY_TASK_OFFSET`), polls `squeue -j <id>` until every
//! array has left the queue and then reads
//! the run directories: a case is finished when its `summary.json` exists and its `config.hash` is the case's.
//! Queueing, placement, limits and retries are Slurm's (pass `--requeue`, `--account` … through
//! [`SlurmOptions::extra`]); runs already finished are not submitted again, so rerunning the command resumes.
//! Each array task writes its log to `<work>/round-<k>/task-<job id>_<array index>.log`.
//!
//! The run directories must be on a file system the compute nodes share with the driver, and the program path
//! (`std::env::current_exe`) must exist on the nodes.

use anyhow::{Context, Result, bail};
use capillary_cases::config::SceneConfig;
use capillary_cases::run::OWNER_FILE;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

/// Slurm submission options.
#[derive(Debug, Clone)]
pub struct SlurmOptions {
    /// `--partition` (default: the cluster's default partition).
    pub partition: Option<String>,
    /// `--time` per array task (Slurm's formats, e.g. `02:00:00`).
    pub time: Option<String>,
    /// `--cpus-per-task` (each case runs single-threaded; default 1).
    pub cpus_per_task: u32,
    /// Array throttle: at most this many tasks at once (`--array=0-N%M`).
    pub max_running: Option<usize>,
    /// Most tasks per array (a round with more cases is submitted as several arrays); keep it at or below the
    /// cluster's `MaxArraySize` (Slurm's default 1001 allows indices 0–1000). Default 1000.
    pub array_limit: usize,
    /// More `sbatch` arguments, passed as given (e.g. `--account=abc`, `--requeue`, `--mem=2G`).
    pub extra: Vec<String>,
    /// Shell lines run by each task before the case (e.g. `module load gcc`).
    pub prologue: Vec<String>,
    /// Poll interval of `squeue`.
    pub poll: Duration,
}

impl Default for SlurmOptions {
    fn default() -> Self {
        Self {
            partition: None,
            time: None,
            cpus_per_task: 1,
            max_running: None,
            array_limit: 1000,
            extra: Vec::new(),
            prologue: Vec::new(),
            poll: Duration::from_secs(2),
        }
    }
}

/// Whether `runs_root/<case>/` holds a finished run of exactly this configuration.
pub fn finished(case: &SceneConfig, runs_root: &Path) -> bool {
    let dir = runs_root.join(&case.name);
    let hash = capillary_cases::provenance::config_hash(case).ok();
    let owner = std::fs::read_to_string(dir.join(OWNER_FILE))
        .ok()
        .map(|t| t.trim().to_string());
    hash.is_some() && owner == hash && capillary_cases::run::is_finished(&dir)
}

fn sh_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn tool(name: &str) -> Command {
    Command::new(name)
}

/// Submits the unfinished `cases` of one round as a job array and waits for it; returns the cases that did not
/// finish with the last line of their task log. `work` holds the round's files; `job_name` names the array.
///
/// # Errors
/// `sbatch` or `squeue` cannot be run or refuse the job (their message is included); files cannot be written.
pub fn run_round(
    job_name: &str,
    round: usize,
    cases: &[SceneConfig],
    runs_root: &Path,
    work: &Path,
    opts: &SlurmOptions,
    on_submit: &mut dyn FnMut(&str, usize),
) -> Result<Vec<(String, String)>> {
    let todo: Vec<&SceneConfig> = cases.iter().filter(|c| !finished(c, runs_root)).collect();
    if todo.is_empty() {
        return Ok(Vec::new());
    }
    let dir = work.join(format!("round-{round}"));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let dir = dir.canonicalize()?;
    std::fs::create_dir_all(runs_root)?;
    let runs_abs = runs_root.canonicalize()?;
    let mut list = String::new();
    for (i, c) in todo.iter().enumerate() {
        let p = dir.join(format!("case-{i}.toml"));
        std::fs::write(&p, c.to_toml_string()?)
            .with_context(|| format!("writing {}", p.display()))?;
        list.push_str(&format!("{}\n", p.display()));
    }
    let tasks = dir.join("tasks.txt");
    std::fs::write(&tasks, list)?;
    let exe = std::env::current_exe().context("the path of this program")?;
    let mut script = String::from(
        "#!/bin/sh\n# one case of a capillary round (written by `capillary`)\nset -eu\n",
    );
    for line in &opts.prologue {
        script.push_str(line);
        script.push('\n');
    }
    script.push_str(&format!(
        "exec {} task {} \"$(( ${{CAPILLARY_TASK_OFFSET:-0}} + SLURM_ARRAY_TASK_ID ))\" --runs {}\n",
        sh_quote(&exe.display().to_string()),
        sh_quote(&tasks.display().to_string()),
        sh_quote(&runs_abs.display().to_string())
    ));
    let job = dir.join("job.sh");
    std::fs::write(&job, script)?;
    let limit = opts.array_limit.max(1);
    let mut ids = Vec::new();
    for offset in (0..todo.len()).step_by(limit) {
        let n = limit.min(todo.len() - offset);
        let id = submit(job_name, &job, &dir, offset, n, opts)?;
        on_submit(&id, n);
        ids.push((id, offset, n));
    }
    let list_ids: Vec<&str> = ids.iter().map(|(i, ..)| i.as_str()).collect();
    std::fs::write(dir.join("job_id"), format!("{}\n", list_ids.join("\n")))?;
    // the arrays are done when squeue no longer lists any of their tasks
    let joined = list_ids.join(",");
    loop {
        let q = tool("squeue")
            .args(["-h", "-j", &joined, "-o", "%i %T"])
            .output()
            .context("running `squeue`")?;
        let text = String::from_utf8_lossy(&q.stdout);
        let err = String::from_utf8_lossy(&q.stderr);
        if q.status.success() && text.trim().is_empty() {
            break;
        }
        if !q.status.success() {
            // finished jobs are purged from the controller after MinJobAge: then the id is unknown
            if err.contains("Invalid job id") {
                break;
            }
            bail!("squeue failed for job(s) {joined}: {}", err.trim());
        }
        std::thread::sleep(opts.poll);
    }
    let mut failed = Vec::new();
    for (id, offset, n) in &ids {
        for local in 0..*n {
            let c = todo[offset + local];
            if finished(c, runs_root) {
                continue;
            }
            let log = std::fs::read_to_string(dir.join(format!("task-{id}_{local}.log")))
                .unwrap_or_default();
            let last = log
                .lines()
                .rev()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("no task log (the task did not start)")
                .to_string();
            failed.push((c.name.clone(), format!("Slurm task {id}_{local}: {last}")));
        }
    }
    Ok(failed)
}

/// Submits one array of `n` tasks starting at line `offset` of the round's list; returns its job id.
fn submit(
    job_name: &str,
    job: &Path,
    dir: &Path,
    offset: usize,
    n: usize,
    opts: &SlurmOptions,
) -> Result<String> {
    let mut array = format!("0-{}", n - 1);
    if let Some(m) = opts.max_running {
        array.push_str(&format!("%{m}"));
    }
    let mut cmd = tool("sbatch");
    cmd.arg("--parsable")
        .arg(format!("--array={array}"))
        .arg(format!("--job-name={job_name}"))
        .arg(format!("--output={}", dir.join("task-%A_%a.log").display()))
        .arg(format!("--cpus-per-task={}", opts.cpus_per_task))
        .arg(format!("--chdir={}", dir.display()))
        .arg(format!("--export=ALL,CAPILLARY_TASK_OFFSET={offset}"));
    if let Some(p) = &opts.partition {
        cmd.arg(format!("--partition={p}"));
    }
    if let Some(t) = &opts.time {
        cmd.arg(format!("--time={t}"));
    }
    cmd.args(&opts.extra).arg(job);
    let out = cmd
        .output()
        .context("running `sbatch` (is Slurm installed and SLURM_CONF set?)")?;
    if !out.status.success() {
        bail!(
            "sbatch refused the array: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    let id = String::from_utf8_lossy(&out.stdout)
        .trim()
        .split(';')
        .next()
        .unwrap_or_default()
        .to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        bail!(
            "sbatch printed no job id: {:?}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
    Ok(id)
}

/// The case file of array task `index` in a `tasks.txt` list.
///
/// # Errors
/// The list cannot be read or has no line `index`.
pub fn task_case(list: &Path, index: usize) -> Result<PathBuf> {
    let text =
        std::fs::read_to_string(list).with_context(|| format!("reading {}", list.display()))?;
    text.lines()
        .nth(index)
        .map(PathBuf::from)
        .with_context(|| format!("{} has no task {index}", list.display()))
}
