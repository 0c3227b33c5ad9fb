//! The `capillary` binary: listing, parameter tables, and bad input refused with a named field.

use std::process::Command;

fn capillary(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_capillary"))
        .args(args)
        .output()
        .expect("run the capillary binary")
}

#[test]
fn scenes_lists_the_registry() {
    let out = capillary(&["scenes"]);
    assert!(
        out.status.success(),
        "capillary scenes failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for name in ["channel_poiseuille", "cell_alone", "particle_alone"] {
        assert!(
            text.contains(name),
            "scene `{name}` missing from `capillary scenes`:\n{text}"
        );
    }
}

#[test]
fn info_prints_the_parameter_table_with_stability_numbers() {
    let out = capillary(&["info", "cell_alone"]);
    assert!(
        out.status.success(),
        "capillary info failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Mach") || text.contains("Ma"),
        "no lattice Mach number in the table:\n{text}"
    );
    assert!(
        text.contains("τ") || text.contains("tau"),
        "no relaxation time in the table:\n{text}"
    );
}

#[test]
fn unknown_key_is_refused_naming_it_and_writing_nothing() {
    let dir = std::env::temp_dir().join(format!("capillary-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/capillary-cases/scenes/cell_alone.toml"
    ))
    .unwrap();
    let bad = base.replacen("[lattice]", "[lattice]\nn_hh = 40", 1);
    let path = dir.join("bad.toml");
    std::fs::write(&path, bad).unwrap();
    let out_dir = dir.join("out");
    let out = capillary(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(!out.status.success(), "a misspelt key must be refused");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("n_hh"),
        "the error must name the unknown key `n_hh`:\n{err}"
    );
    assert!(
        !out_dir.exists(),
        "nothing may be written for a refused configuration"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn out_of_range_value_is_refused_naming_the_field() {
    let dir = std::env::temp_dir().join(format!("capillary-cli-range-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/capillary-cases/scenes/cell_alone.toml"
    ))
    .unwrap();
    let bad = base.replacen("tau = 1.0", "tau = 0.4", 1);
    let path = dir.join("bad_tau.toml");
    std::fs::write(&path, bad).unwrap();
    let out = capillary(&["info", path.to_str().unwrap()]);
    assert!(!out.status.success(), "τ = 0.4 must be refused");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("tau") || err.contains("τ"),
        "the error must name τ:\n{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("capillary-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs the binary with its stdout already closed (the read end of the pipe dropped): every write is EPIPE.
fn with_closed_stdout(args: &[&str]) -> std::process::Output {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    Command::new(env!("CARGO_BIN_EXE_capillary"))
        .args(args)
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .output()
        .expect("run the capillary binary")
}

/// A short, cheap run of the Cell Alone scene (270 steps on 301 × 31 nodes).
const SHORT: [&str; 6] = [
    "--set",
    "run.t_end=0.005",
    "--set",
    "run.sample_every=0.001",
    "--set",
    "run.vtk_every=0.0",
];

/// issue 21 item 1: a closed stdout (`| head -1`, `| true`) is not a panic: printing stops, exit 0, and `run`
/// still writes its directory.
#[test]
fn closed_stdout_is_a_quiet_exit_not_a_panic() {
    for args in [&["info", "cell_alone"][..], &["scenes"][..]] {
        let out = with_closed_stdout(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    let d = tmp("closed-run");
    let mut args = vec!["run", "cell_alone", "--out", d.to_str().unwrap()];
    args.extend(SHORT);
    let out = with_closed_stdout(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(d.join("summary.json").is_file(), "the run finished: {err}");
    let _ = std::fs::remove_dir_all(&d);
}

/// issue 21 item 1: a full stdout (`> /dev/full`) is a clean error with exit code 1, and `run` writes nothing.
#[test]
fn full_stdout_is_a_clean_error() {
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let out = Command::new(env!("CARGO_BIN_EXE_capillary"))
        .args(["info", "cell_alone"])
        .stdout(full())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot write to stdout")
            && err.contains("No space left")
            && !err.contains("panicked"),
        "{err}"
    );
    let d = tmp("full-run");
    let out = Command::new(env!("CARGO_BIN_EXE_capillary"))
        .args(["run", "cell_alone", "--out", d.to_str().unwrap()])
        .args(SHORT)
        .stdout(full())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        !d.exists(),
        "nothing written when the table cannot be printed"
    );
}

/// issue 21 item 9: every invalid input exits 2 — missing file, directory, unknown scene, non-UTF-8 file, a bad
/// checkpoint, `--jobs 0` — and an I/O error prints the OS message once.
#[test]
fn invalid_input_exits_2_and_os_messages_print_once() {
    let d = tmp("exit2");
    std::fs::create_dir_all(&d).unwrap();
    let latin1 = d.join("latin1.toml");
    std::fs::write(&latin1, b"name = \"caf\xe9\"\n").unwrap();
    let missing = d.join("missing.toml");
    for (args, fragment) in [
        (
            vec!["info", missing.to_str().unwrap()],
            "neither a readable file",
        ),
        (vec!["info", d.to_str().unwrap()], "is a directory"),
        (vec!["info", "warp_drive"], "registered scene"),
        (vec!["info", latin1.to_str().unwrap()], "not UTF-8"),
        (vec!["sweep", missing.to_str().unwrap()], "sweep file"),
        (vec!["sweep", "--jobs", "0"], "--jobs 0"),
        (vec!["info", "cell_alone", "--set", "cell.caa=1"], "caa"),
        (
            vec!["info", "cell_alone", "--set", "lattice.n_h=4"],
            "lattice.n_h",
        ),
        (vec!["info", "cell_alone", "--set", "nonsense"], "KEY=VALUE"),
    ] {
        let out = capillary(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(fragment),
            "{args:?}: expected {fragment:?} in {err}"
        );
    }
    // a corrupt checkpoint: refused naming the file, exit 2
    let run_dir = d.join("run");
    std::fs::create_dir_all(&run_dir).unwrap();
    std::fs::write(run_dir.join("checkpoint.json"), "{ torn").unwrap();
    let mut args = vec![
        "run",
        "cell_alone",
        "--resume",
        "--out",
        run_dir.to_str().unwrap(),
    ];
    args.extend(SHORT);
    let out = capillary(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("checkpoint.json"), "{err}");
    // an output directory that cannot be created: exit 1, the OS message once
    let mut args = vec!["run", "cell_alone", "--out", "/dev/null/x"];
    args.extend(SHORT);
    let out = capillary(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.matches("Not a directory").count(), 1, "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

/// issue 22 item 6: `--set` is validated like the TOML, `run --dry-run` prints what `info` prints and writes
/// nothing, `--help` lists the outputs and the exit codes.
#[test]
fn set_dry_run_and_help() {
    let info = capillary(&["info", "cell_alone", "--set", "cell.ca=2e-3"]);
    assert!(
        info.status.success(),
        "{}",
        String::from_utf8_lossy(&info.stderr)
    );
    let base = capillary(&["info", "cell_alone"]);
    assert_ne!(info.stdout, base.stdout, "--set cell.ca changes the table");
    let d = tmp("dry");
    let dry = capillary(&[
        "run",
        "cell_alone",
        "--set",
        "cell.ca=2e-3",
        "--dry-run",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(
        dry.status.success(),
        "{}",
        String::from_utf8_lossy(&dry.stderr)
    );
    assert_eq!(
        dry.stdout, info.stdout,
        "run --dry-run prints what info prints"
    );
    assert!(!d.exists(), "--dry-run writes nothing");
    let help = capillary(&["--help"]);
    let text = String::from_utf8_lossy(&help.stdout);
    for f in [
        "summary.json",
        "timeseries.csv",
        "checkpoint.json",
        "config.hash",
        "Exit codes",
        "130",
    ] {
        assert!(text.contains(f), "--help lacks {f}:\n{text}");
    }
    let run_help = capillary(&["run", "--help"]);
    let text = String::from_utf8_lossy(&run_help.stdout);
    assert!(
        text.contains("--set") && text.contains("--dry-run") && text.contains("summary.json"),
        "{text}"
    );
}

/// issue 21 item 9: SIGINT finishes the current step, writes a checkpoint and the time series and exits 130;
/// `--resume` then finishes the run.
#[test]
fn sigint_checkpoints_and_exits_130() {
    let d = tmp("sigint");
    let child = Command::new(env!("CARGO_BIN_EXE_capillary"))
        .args(["run", "cell_alone", "--out", d.to_str().unwrap()])
        .args(["--set", "run.t_end=0.5", "--set", "run.vtk_every=0.0"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // wait until the run has started stepping (its config is written before the first step)
    let t0 = std::time::Instant::now();
    while !d.join("parameters.md").exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    std::thread::sleep(std::time::Duration::from_millis(500));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted at step"), "{err}");
    assert!(d.join("checkpoint.json").is_file() && d.join("timeseries.csv").is_file());
    assert!(!d.join("summary.json").exists());
    let resumed = capillary(&[
        "run",
        "cell_alone",
        "--out",
        d.to_str().unwrap(),
        "--set",
        "run.t_end=0.5",
        "--set",
        "run.vtk_every=0.0",
        "--resume",
    ]);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert!(d.join("summary.json").is_file());
    let _ = std::fs::remove_dir_all(&d);
}
