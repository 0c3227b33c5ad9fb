//! Records the git commit and a dirty flag of the source tree at build time (for provenance in every output).
//! Outside a git checkout (a published crate) both are "unknown".
//!
//! The script reruns when HEAD, the branch it points to, the packed refs or the index change (paths from
//! `git rev-parse --git-path`, so that linked worktrees resolve to the shared refs), and when a source of the
//! workspace changes (its `crates/` and `src/` trees and manifests), which can flip the dirty flag.
use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn rerun_if_exists(p: &str) {
    if Path::new(p).exists() {
        println!("cargo:rerun-if-changed={p}");
    }
}

fn main() {
    let commit = git(&["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty = match git(&["status", "--porcelain", "--untracked-files=no"]) {
        Some(s) if s.is_empty() => "false",
        Some(_) => "true",
        None => "unknown",
    };
    println!("cargo:rustc-env=CAPILLARY_GIT_COMMIT={commit}");
    println!("cargo:rustc-env=CAPILLARY_GIT_DIRTY={dirty}");
    if git(&["rev-parse", "--git-dir"]).is_some() {
        let mut paths = vec!["HEAD".to_string(), "packed-refs".into(), "index".into()];
        if let Some(r) = git(&["symbolic-ref", "-q", "HEAD"]) {
            paths.push(r);
        }
        for p in paths {
            if let Some(full) = git(&["rev-parse", "--path-format=absolute", "--git-path", &p]) {
                rerun_if_exists(&full);
            }
        }
        if let Some(top) = git(&["rev-parse", "--show-toplevel"]) {
            for sub in ["crates", "src", "Cargo.toml", "Cargo.lock"] {
                rerun_if_exists(&format!("{top}/{sub}"));
            }
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
