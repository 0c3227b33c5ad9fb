//! The circular cell squeezed over a rigid adhering h/b = 0.5 particle (the study's matrix, physics.md §1.1):
//! without bending (the study's literal k_b = 0) the compressed membrane folds at the marker scale and stops with
//! a self-intersection of the cell at t·u_max/H = 2.20 (N_H = 30, τ = 1, Re_sim 0.1, seed 42); the shape default,
//! exact bending B = 0.005 k_s Δx² (`CellShape::default_bending`), carries it past that point intact.
//!
//! Cost: two runs of about 120 000 coupled steps on a 301 × 31 lattice (≈ 35 s each on this machine).

use capillary_cases::config::{BendingLaw, SceneConfig};
use capillary_cases::error::CasesError;
use capillary_cases::run::{RunOptions, run_case};

const T_END: f64 = 2.5;

fn squeezed(bending: Option<(f64, BendingLaw)>, tag: &str) -> Result<f64, CasesError> {
    let mut cfg = capillary_cases::scenes::find("cell_over_adhering_particle")
        .unwrap()
        .config()
        .unwrap();
    cfg.name = format!("squeezed_{tag}");
    cfg.particle.as_mut().unwrap().aspect_ratio = 0.5;
    cfg.run.t_end = T_END;
    cfg.output.png = false;
    cfg.output.vtk = false;
    if let Some((ratio, law)) = bending {
        let c = cfg.cell.as_mut().unwrap();
        c.bending_ratio = ratio;
        c.bending_law = law;
    }
    let cfg: SceneConfig = cfg;
    let dir = std::env::temp_dir().join(format!("capillary-squeeze-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = RunOptions {
        out_dir: dir.clone(),
        resume: false,
        threads: None,
        cache_dir: None,
        max_steps: None,
        profile: false,
    };
    let r = run_case(&cfg, &opts, &mut |_| {}).map(|s| s.delta_p_max.unwrap_or(f64::NAN));
    let _ = std::fs::remove_dir_all(&dir);
    r
}

#[test]
fn without_bending_the_squeezed_cell_folds() {
    match squeezed(Some((0.0, BendingLaw::Seed)), "kb0") {
        Ok(dp) => panic!(
            "the bending-free circular cell over the h/b = 0.5 rigid particle ran to t* = {T_END} (δp max {dp}): \
             the fold that CellShape::default_bending cures is gone, revisit the default"
        ),
        Err(CasesError::Stopped { t_star, cause, .. }) => {
            let c = cause.to_string();
            assert!(
                c.contains("cell: ") && c.contains("self-intersect"),
                "the bending-free squeezed cell should fold (self-intersection of the cell), got at t* = {t_star}: {c}"
            );
        }
        Err(e) => panic!("unexpected error: {e}"),
    }
}

#[test]
fn the_default_bending_carries_the_squeezed_cell_past_the_fold() {
    let dp = squeezed(None, "default").unwrap_or_else(|e| {
        panic!("the circular cell with its default bending over the h/b = 0.5 rigid particle failed: {e}")
    });
    assert!(
        dp > 0.005 && dp < 0.2,
        "δp max = {dp} by t* = {T_END}: the squeezed cell stretches (study: 0.034–0.088, physics.md §9.5)"
    );
}
