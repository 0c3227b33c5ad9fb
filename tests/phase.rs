//! `capillary phase`: the embedded example diagram runs on this machine, its criterion is re-evaluated here from
//! the runs' own time series, a rerun reuses every run, bad definitions are refused before anything is written,
//! and (where a Slurm is running: CI starts one with `.ci/slurm-up.sh`) the same diagram and a small sweep run
//! through Slurm job arrays give the same results as on this machine.

use std::path::{Path, PathBuf};
use std::process::Command;

fn capillary(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_capillary"))
        .args(args)
        .output()
        .expect("run the capillary binary")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("capillary-phase-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn ok(out: &std::process::Output, what: &str) -> String {
    assert!(
        out.status.success(),
        "{what} failed ({:?}):\nstdout:\n{}\nstderr:\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (head, rows)
}

fn col(head: &[String], name: &str) -> usize {
    head.iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("column {name} in {head:?}"))
}

/// The criterion read independently from a run's timeseries.csv: N_L = 0 after bonds existed and the centroid
/// displaced by at least `d_min` H, at some sample with t ≤ `by`.
fn swept_off_from_series(run: &Path, by: f64, d_min: f64) -> bool {
    let (head, rows) = csv(&run.join("timeseries.csv"));
    let (t, n, x, y) = (
        col(&head, "t_star"),
        col(&head, "n_l"),
        col(&head, "particle_x"),
        col(&head, "particle_y"),
    );
    let f = |r: &Vec<String>, k: usize| r[k].parse::<f64>().ok();
    let x0 = f(&rows[0], x).expect("particle x at t = 0");
    let y0 = f(&rows[0], y).expect("particle y at t = 0");
    let mut had = false;
    rows.iter().any(|r| {
        let (Some(ts), Some(nl)) = (f(r, t), f(r, n)) else {
            return false;
        };
        had |= nl > 0.0;
        let d = ((f(r, x).unwrap() - x0).powi(2) + (f(r, y).unwrap() - y0).powi(2)).sqrt();
        ts <= by + 1e-9 && had && nl == 0.0 && d >= d_min
    })
}

fn mtimes(runs: &Path) -> Vec<(String, std::time::SystemTime)> {
    let mut v: Vec<_> = std::fs::read_dir(runs)
        .expect("runs/")
        .filter_map(Result::ok)
        .filter(|e| e.path().join("summary.json").is_file())
        .map(|e| {
            let m = std::fs::metadata(e.path().join("summary.json"))
                .and_then(|m| m.modified())
                .expect("mtime");
            (e.file_name().to_string_lossy().into_owned(), m)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn example_diagram_runs_resumes_and_gives_the_same_boundary_through_slurm() {
    let local = tmp("local");
    let l = local.display().to_string();
    let stdout = ok(
        &capillary(&["phase", "--out", &l, "--jobs", "2"]),
        "capillary phase",
    );
    for f in [
        "phase.csv",
        "boundary.csv",
        "phase.json",
        "phase.png",
        "phase.svg",
    ] {
        assert!(local.join(f).is_file(), "{f} written:\n{stdout}");
    }
    // the example: 2 rows, the two ends and 4 bisection rounds, 5 seeds each (crates/capillary-cases/scenes/)
    let (ph, runs) = csv(&local.join("phase.csv"));
    assert_eq!(runs.len(), 2 * 6 * 5, "runs in phase.csv");
    let (swept, name, row) = (col(&ph, "swept_off"), col(&ph, "run"), col(&ph, "row"));
    let value = col(&ph, "channel.phys_u_max");
    // the criterion re-evaluated from each run's own series (by t·u_max/H = 2, displacement 0.1 H)
    for r in &runs {
        let dir = local.join("runs").join(&r[name]);
        assert_eq!(
            r[swept] == "1",
            swept_off_from_series(&dir, 2.0, 0.1),
            "criterion of {} read back from its timeseries.csv",
            r[name]
        );
    }
    let (bh, bounds) = csv(&local.join("boundary.csv"));
    assert_eq!(bounds.len(), 2, "one boundary per row");
    let (st, est, lo, hi) = (
        col(&bh, "status"),
        col(&bh, "channel.phys_u_max_boundary"),
        col(&bh, "lower"),
        col(&bh, "upper"),
    );
    let (blo, bhi) = (col(&bh, "bracket_lo"), col(&bh, "bracket_hi"));
    for b in &bounds {
        assert_eq!(
            b[st], "detached_above",
            "faster flow sweeps the particle off: {b:?}"
        );
        let p = |k: usize| b[k].parse::<f64>().expect("a number");
        let (e, l, u) = (p(est), p(lo), p(hi));
        assert!(
            l <= e && e <= u,
            "estimate {e} inside its interval [{l}, {u}]"
        );
        // four log-bisection rounds of [1.6e-3, 1.6e-1]: the bracket spans 100^(1/16)
        let ratio = (p(bhi) / p(blo)).ln() / 100f64.ln();
        assert!(
            (ratio - 1.0 / 16.0).abs() < 1e-9,
            "bracket width {ratio} of the log range"
        );
        // every run of the row below the bracket stayed attached, every one above it was swept off
        for r in runs.iter().filter(|r| r[row] == b[0]) {
            let v: f64 = r[value].parse().unwrap();
            if v < p(blo) * (1.0 - 1e-12) {
                assert_eq!(r[swept], "0", "attached below the boundary: {}", r[name]);
            }
            if v > p(bhi) * (1.0 + 1e-12) {
                assert_eq!(r[swept], "1", "swept off above the boundary: {}", r[name]);
            }
        }
    }
    // a thicker particle (h/b = 1) needs a faster flow than h/b = 0.5: measured 5.8e-2 vs 1.4e-1 m/s
    let e0: f64 = bounds[0][est].parse().unwrap();
    let e1: f64 = bounds[1][est].parse().unwrap();
    assert!(e1 > e0, "h/b = 1 boundary {e1} above h/b = 0.5's {e0}");
    // regression: the boundaries measured when the tool was built (docs/phase-diagram.md, "The example"), inside the
    // final brackets then found; the runs are deterministic (fixed seeds, counter-based bond draws)
    for (e, lo, hi, what) in [
        (e0, 5.06e-2, 6.75e-2, "h/b = 0.5"),
        (e1, 1.20e-1, 1.60e-1, "h/b = 1"),
    ] {
        assert!(
            (lo..=hi).contains(&e),
            "{what}: boundary u_max {e} m/s outside the measured bracket [{lo}, {hi}] (docs/phase-diagram.md)"
        );
    }

    // a rerun reuses every run (no summary rewritten) and reports the same boundary
    let before = mtimes(&local.join("runs"));
    let boundary_before = std::fs::read_to_string(local.join("boundary.csv")).unwrap();
    ok(&capillary(&["phase", "--out", &l, "--jobs", "2"]), "rerun");
    assert_eq!(mtimes(&local.join("runs")), before, "finished runs reused");
    assert_eq!(
        std::fs::read_to_string(local.join("boundary.csv")).unwrap(),
        boundary_before
    );

    if std::env::var("CAPILLARY_TEST_SLURM").as_deref() != Ok("1") {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI must start a Slurm for this test (.ci/slurm-up.sh writes CAPILLARY_TEST_SLURM=1 and SLURM_CONF)"
        );
        eprintln!(
            "no Slurm here (CAPILLARY_TEST_SLURM unset): the Slurm part of this test is skipped"
        );
        std::fs::remove_dir_all(&local).ok();
        return;
    }
    let slurm = tmp("slurm");
    let s = slurm.display().to_string();
    // at most 7 tasks per array: the first round's 20 runs go as three arrays
    let out = ok(
        &capillary(&["phase", "--slurm", "--array-limit", "7", "--out", &s]),
        "capillary phase --slurm",
    );
    assert_eq!(
        std::fs::read_to_string(slurm.join("boundary.csv")).unwrap(),
        boundary_before,
        "the Slurm diagram's boundary equals the local one:\n{out}"
    );
    let (_, sruns) = csv(&slurm.join("phase.csv"));
    let outcomes = |rs: &[Vec<String>]| -> Vec<(String, String)> {
        rs.iter()
            .map(|r| (r[name].clone(), r[swept].clone()))
            .collect()
    };
    assert_eq!(
        outcomes(&sruns),
        outcomes(&runs),
        "every run's outcome equal"
    );
    let round0 = slurm.join(".slurm/round-0");
    let ids = std::fs::read_to_string(round0.join("job_id")).expect("job_id");
    assert_eq!(
        ids.lines().count(),
        3,
        "20 tasks in arrays of at most 7: {ids}"
    );
    let logs = std::fs::read_dir(&round0)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.file_name().to_string_lossy().starts_with("task-"))
        })
        .count();
    assert_eq!(logs, 20, "one log per task");

    // a two-case sweep through one array equals the local sweep, case by case
    let sweep_file = tmp("sweep.toml");
    std::fs::write(
        &sweep_file,
        "name = \"slurm_sweep\"\n[[group]]\nbase = \"particle_alone\"\n[[group.axis]]\nfield = \"lattice.n_h\"\n\
         values = [16, 18]\n[[group.axis]]\nfield = \"run.t_end\"\nvalues = [0.3]\n\
         [[group.axis]]\nfield = \"particle.mechanics\"\nvalues = [\"rigid\"]\n",
    )
    .unwrap();
    let f = sweep_file.display().to_string();
    let (a, b) = (tmp("sweep-local"), tmp("sweep-slurm"));
    ok(
        &capillary(&["sweep", &f, "--out", &a.display().to_string()]),
        "local sweep",
    );
    ok(
        &capillary(&["sweep", &f, "--slurm", "--out", &b.display().to_string()]),
        "sweep --slurm",
    );
    for case in [
        "particle_alone__n_h-16__t_end-0.3__mechanics-rigid",
        "particle_alone__n_h-18__t_end-0.3__mechanics-rigid",
    ] {
        let ts = |d: &Path| std::fs::read_to_string(d.join(case).join("timeseries.csv")).unwrap();
        assert_eq!(
            ts(&a),
            ts(&b),
            "{case}: the Slurm task's time series equals the local one"
        );
    }
    for d in [&local, &slurm, &a, &b, &sweep_file] {
        let _ = std::fs::remove_dir_all(d);
        let _ = std::fs::remove_file(d);
    }
}

#[test]
fn slurm_without_its_commands_is_refused_before_anything_is_written() {
    let out_dir = tmp("no-slurm");
    let out = Command::new(env!("CARGO_BIN_EXE_capillary"))
        .args(["phase", "--slurm", "--out", &out_dir.display().to_string()])
        .env("PATH", "/nonexistent")
        .output()
        .expect("run the capillary binary");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "invalid input exits 2: {err}");
    assert!(err.contains("sbatch"), "the error names sbatch: {err}");
    assert!(!out_dir.exists(), "nothing written");
}

#[test]
fn bad_phase_definitions_are_refused_before_anything_is_written() {
    let example = capillary_cases::phase::EXAMPLE_PHASE_TOML;
    for (edit, needle) in [
        (
            (
                "field = \"particle.aspect_ratio\"",
                "field = \"particle.thicknes\"",
            ),
            "thicknes",
        ),
        (
            ("values = [0.5, 1.0]", "values = [0.5, 3.0]"),
            "particle.aspect_ratio",
        ),
        (("lo = 1.6e-3", "lo = -1.0"), "search.lo"),
        (
            ("base = \"particle_alone\"", "base = \"cell_alone\""),
            "needs a particle",
        ),
        (("seeds = 5", "seeds = 0"), "seeds"),
    ] {
        let text = example.replace(edit.0, edit.1);
        assert_ne!(text, example, "edit {edit:?} applies");
        let file = tmp(&format!("bad-{needle}.toml"));
        std::fs::write(&file, text).unwrap();
        let out_dir = tmp(&format!("bad-{needle}"));
        let out = capillary(&[
            "phase",
            &file.display().to_string(),
            "--out",
            &out_dir.display().to_string(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "invalid input exits 2: {err}");
        assert!(err.contains(needle), "the error names `{needle}`: {err}");
        assert!(!out_dir.exists(), "nothing written for {needle}");
        let _ = std::fs::remove_file(&file);
    }
}
