//! The bending-free circular cell (the study's k_b = 0) squeezed over a rigid adhering h/b = 0.5 particle (the
//! study's matrix, docs/model.md §1.1), N_H = 30, τ = 1, Re_sim 0.1, seed 42: with docs/model.md §5.2's exponential MLS
//! weight, the vertex velocity sampled at the vertices (`MembraneVelocity::Vertex`) and the particle–wall
//! repulsion on the rigid particle (`RigidWallContact::Repulsion`; both the former defaults; four per-element ligands; with
//! the wall constraint the same run reaches t* = 2.5, δp max 0.058) the compressed membrane drifts into marker-scale folds and stops with a self-intersection of the cell at
//! t·u_max/H = 2.20; with the default cubic-spline weight (`KernelKind`: a translation-invariant enough kernel,
//! `crates/ibm-mls/tests/self_coupling.rs`) it passes that point intact, and so does the exponential weight with
//! the adjoint velocity (default).
//!
//! Cost: three runs of about 120 000 coupled steps on a 301 × 31 lattice (≈ 35 s each on this machine).

use capillary_cases::config::{
    BendingLaw, KernelKind, LigandPlacement, RigidWallContact, SceneConfig,
};
use capillary_cases::coupling::membrane::MembraneVelocity;
use capillary_cases::error::CasesError;
use capillary_cases::run::{RunOptions, run_case};

const T_END: f64 = 2.5;

fn squeezed(
    kernel: KernelKind,
    velocity: MembraneVelocity,
    wall: RigidWallContact,
    tag: &str,
) -> Result<f64, CasesError> {
    let mut cfg = capillary_cases::scenes::find("cell_over_adhering_particle")
        .unwrap()
        .config()
        .unwrap();
    cfg.name = format!("squeezed_{tag}");
    cfg.particle.as_mut().unwrap().aspect_ratio = 0.5;
    cfg.run.t_end = T_END;
    cfg.output.png = false;
    cfg.output.vtk = false;
    let c = cfg.cell.as_mut().unwrap();
    c.bending_ratio = 0.0;
    c.bending_law = BendingLaw::Seed;
    cfg.ibm.kernel = kernel;
    cfg.ibm.membrane_velocity = velocity;
    cfg.contact.rigid_particle_wall = wall;
    if tag == "exp" {
        // the fold below was measured (t* 2.20) with the four base ligands of the per-element placement; with the
        // 60 ligands of the default spacing placement the same run folds earlier (t* 1.39, measured)
        let mut a = cfg.adhesion_or_default();
        a.ligand_placement = LigandPlacement::PerElement;
        cfg.adhesion = Some(a);
    }
    let cfg: SceneConfig = cfg;
    let dir = std::env::temp_dir().join(format!("capillary-squeeze-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = RunOptions {
        out_dir: dir.clone(),
        resume: false,
        threads: None,
        team: 1,
        cache_dir: None,
        max_steps: None,
        profile: false,
        ..RunOptions::default()
    };
    let r = run_case(&cfg, &opts, &mut |_| {}).map(|s| s.delta_p_max.unwrap_or(f64::NAN));
    let _ = std::fs::remove_dir_all(&dir);
    r
}

#[test]
fn with_the_exponential_weight_and_vertex_sampled_velocity_the_squeezed_cell_folds() {
    match squeezed(
        KernelKind::MlsExponential,
        MembraneVelocity::Vertex,
        RigidWallContact::Repulsion,
        "exp",
    ) {
        Ok(dp) => panic!(
            "the bending-free circular cell over the h/b = 0.5 rigid particle ran to t* = {T_END} with the \
             exponential MLS weight (δp max {dp}): the drift that made the cubic spline the default is gone, revisit \
             KernelKind's default"
        ),
        Err(CasesError::Stopped { t_star, cause, .. }) => {
            let c = cause.to_string();
            assert!(
                c.contains("(cell)")
                    && c.contains("self-intersect")
                    && (2.0..2.4).contains(&t_star),
                "the squeezed cell should fold (self-intersection of the cell) at t* ≈ 2.20 (measured), got at \
                 t* = {t_star}: {c}"
            );
        }
        Err(e) => panic!("unexpected error: {e}"),
    }
}

#[test]
fn with_the_default_kernel_the_bending_free_squeezed_cell_runs() {
    let dp = squeezed(KernelKind::default(), MembraneVelocity::default(), RigidWallContact::Constraint, "default").unwrap_or_else(|e| {
        panic!("the bending-free circular cell over the h/b = 0.5 rigid particle failed with the default kernel: {e}")
    });
    assert!(
        dp > 0.005 && dp < 0.2,
        "δp max = {dp} by t* = {T_END}: the squeezed cell stretches (study: 0.034–0.088, docs/model.md §9.5)"
    );
}

#[test]
fn with_the_adjoint_velocity_the_exponential_weight_runs_too() {
    // the marker-scale folds were the zigzag mode of the vertices, driven by vertex-sampled velocities that the
    // midpoint forces cannot restore; the adjoint velocity (the default) does not drive it.
    // Same configuration as the folding run above except the velocity.
    let dp = squeezed(
        KernelKind::MlsExponential,
        MembraneVelocity::Adjoint,
        RigidWallContact::Repulsion,
        "exp_adjoint",
    )
    .unwrap_or_else(|e| {
        panic!("the squeezed cell with the exponential weight and the adjoint velocity failed: {e}")
    });
    assert!(
        dp > 0.005 && dp < 0.2,
        "δp max = {dp} by t* = {T_END}: the squeezed cell stretches (study: 0.034–0.088, docs/model.md §9.5)"
    );
}
