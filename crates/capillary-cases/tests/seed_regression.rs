//! Qualitative regression against the study's reported outcomes (docs/model.md §9.5). Long (≈ 100 s each at the
//! default N_H = 30, simulated Re = 0.1), so ignored; run with `cargo test -p capillary-cases --release -- --ignored`.
//!
//! Measured on 2026-12-15 with the defaults (explicit-force membrane coupling, MLS cubic-spline
//! kernel, cell marker spacing 0.5 Δx, the study's k_b = 0 for the circular cell; study sweep, docs/reproduction.md):
//! - Cell Alone, circular: δp(t·u_max/H = 5) = 0.0183 (max 0.0216 at t* = 0.74), study 0.034 → NOT met (−46 %).
//!   With the exponential MLS weight it was 0.0449–0.0555 and still rising: the kernel's drift (crate README).
//! - Fixed rigid particle, h/b = 1: δp_max = 0.0611 at t* = 2.26, study 0.088 → NOT met (−31 %).
//!
//! The assertions use the study's numbers with a 25 % tolerance, so both tests currently fail; they are kept as
//! the honest statement of the gap.

use capillary_cases::config::ParticleMechanics;
use capillary_cases::run::{RunOptions, run_case};

fn run(cfg: &capillary_cases::config::SceneConfig) -> capillary_cases::observables::Summary {
    let dir = std::env::temp_dir().join(format!(
        "capillary-seed-{}-{}",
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

#[test]
#[ignore = "≈60 s; study δp → 0.034 not met (measured 0.0183, see module doc)"]
fn cell_alone_perimeter_change_matches_the_seed() {
    let cfg = capillary_cases::scenes::find("cell_alone")
        .unwrap()
        .config()
        .unwrap();
    let s = run(&cfg);
    let dp = s.delta_p_final.unwrap();
    assert!(
        (dp - 0.034).abs() < 0.25 * 0.034,
        "Cell Alone δp(t*=5) = {dp}, study 0.034 ± 25 % (docs/model.md §9.5)"
    );
}

#[test]
#[ignore = "≈70 s; study δp_max = 0.088 not met (measured 0.0611, see module doc)"]
fn fixed_particle_hb1_perimeter_peak_matches_the_seed() {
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
    let dp = s.delta_p_max.unwrap();
    assert!(
        (dp - 0.088).abs() < 0.25 * 0.088,
        "fixed h/b = 1 δp_max = {dp}, study 0.088 ± 25 % (docs/model.md §9.5)"
    );
}
