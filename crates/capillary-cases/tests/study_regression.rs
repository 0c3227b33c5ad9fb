//! Regression of the study's qualitative outcomes that this code does not reach (docs/model.md §9.5;
//! docs/reproduction.md keeps the gap). Each test pins the value measured with the defaults, and names the
//! study's number and the gap in its assertion message: a change of the model that moves the figure fails
//! here and must be re-measured (and the reproduction table updated), whichever way it moves.
//!
//! Measured with the defaults (explicit-force membrane coupling with the adjoint vertex velocity, MLS
//! cubic-spline kernel, cell marker spacing 0.5 Δx, the study's k_b = 0 for the circular cell, rigid-wall
//! constraint; N_H = 30, simulated Re = 0.1; re-measured by these tests: 0.01567, 0.02144, 0.05977):
//! - Cell Alone, circular: δp(t·u_max/H = 5) = 0.0157 (max 0.0214 early, then a plateau); the study reports
//!   0.034 (−54 %).
//! - Fixed rigid particle, h/b = 1, circular cell: δp_max = 0.0598; the study reports 0.088 (−32 %).
//!
//! The full runs take about 100 s each in release (more on a shared machine), so they are ignored for cost;
//! `cell_alone_early_peak_is_pinned` is the short variant CI runs (t·u_max/H ≤ 1, the early δp maximum).

use capillary_cases::config::ParticleMechanics;
use capillary_cases::run::{RunOptions, run_case};

/// Relative band of the pinned values: run-to-run they are bitwise reproducible, so this only absorbs
/// round-off-level changes (e.g. a reordered sum) and flags any modelling change.
const PIN: f64 = 0.01;

fn run(cfg: &capillary_cases::config::SceneConfig) -> capillary_cases::observables::Summary {
    let dir = std::env::temp_dir().join(format!(
        "capillary-study-{}-{}",
        std::process::id(),
        cfg.name
    ));
    let mut c = cfg.clone();
    c.output.vtk = false;
    c.output.png = false;
    let s = run_case(
        &c,
        &RunOptions {
            out_dir: dir.clone(),
            ..RunOptions::default()
        },
        &mut |_| {},
    )
    .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    s
}

fn pinned(what: &str, got: f64, pin: f64, study: f64) {
    let gap = got / study - 1.0;
    eprintln!(
        "{what}: {got:.5} (pinned {pin}, the study {study}, gap {:+.0} %)",
        100.0 * gap
    );
    assert!(
        (got / pin - 1.0).abs() < PIN,
        "{what} = {got:.5}: moved from the pinned {pin} by more than {:.0} % (the study reports {study}; \
         the gap was {:+.0} %, now {:+.0} %): re-measure and update docs/reproduction.md",
        100.0 * PIN,
        100.0 * (pin / study - 1.0),
        100.0 * gap
    );
}

fn cell_alone() -> capillary_cases::config::SceneConfig {
    capillary_cases::scenes::find("cell_alone")
        .unwrap()
        .config()
        .unwrap()
}

#[test]
#[ignore = "cost: about 100 s in release (the CI variant is cell_alone_early_peak_is_pinned)"]
fn cell_alone_perimeter_change_is_pinned_below_the_study() {
    let s = run(&cell_alone());
    pinned(
        "Cell Alone δp(t·u_max/H = 5)",
        s.delta_p_final.unwrap(),
        0.0157,
        0.034,
    );
    pinned("Cell Alone δp max", s.delta_p_max.unwrap(), 0.0214, 0.034);
}

#[test]
fn cell_alone_early_peak_is_pinned() {
    let mut cfg = cell_alone();
    cfg.name = "cell_alone_t1".into();
    cfg.run.t_end = 1.0;
    let s = run(&cfg);
    pinned(
        "Cell Alone δp max over t·u_max/H ≤ 1",
        s.delta_p_max.unwrap(),
        0.0214,
        0.034,
    );
}

#[test]
#[ignore = "cost: about 100 s in release"]
fn fixed_particle_hb1_perimeter_peak_is_pinned_below_the_study() {
    let mut cfg = capillary_cases::scenes::find("cell_over_adhering_particle")
        .unwrap()
        .config()
        .unwrap();
    cfg.name = "fixed_hb1".into();
    let p = cfg.particle.as_mut().unwrap();
    p.mechanics = ParticleMechanics::Fixed;
    p.aspect_ratio = 1.0;
    cfg.adhesion = None;
    let s = run(&cfg);
    pinned(
        "fixed h/b = 1 δp_max",
        s.delta_p_max.unwrap(),
        0.0598,
        0.088,
    );
}
