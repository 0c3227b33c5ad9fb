//! End to end: short coarse runs of the study's scenes checked against its qualitative outcomes
//! (docs/model.md §9.5): a cell squeezed past a fixed particle stretches more than the cell alone, passes it (the
//! cell–particle distance falls, then rises), and a fixed particle keeps N_L ≡ 1; a rigid adhering particle
//! alone stays bound. At the default N_H = 30 and short (t·u_max/H = 2) so that it runs in CI.

use capillary_cases::config::{ParticleMechanics, SceneConfig, SceneKind};
use capillary_cases::scene::{BuildOptions, Scene};
use capillary_cases::scenes;

fn coarse(name: &str) -> SceneConfig {
    let mut c = scenes::find(name).unwrap().config().unwrap();
    c.lattice.n_h = 30; // the registered default; coarser grids put the cell within 0.5Δx of the walls
    c.run.t_end = 2.0;
    c
}

/// Runs to `t_end`, returns (δp max, r series, N_L series) sampled every 200 steps.
fn run(c: &SceneConfig) -> (f64, Vec<f64>, Vec<f64>) {
    let mut s = Scene::build(c, &BuildOptions::default()).unwrap();
    let (mut dp, mut r, mut nl) = (0.0f64, Vec::new(), Vec::new());
    while s.t_star() < c.run.t_end {
        s.step().unwrap_or_else(|e| panic!("{}: {e}", c.name));
        if s.steps().is_multiple_of(200) {
            let x = s.sample();
            if let Some(d) = x.delta_p {
                dp = dp.max(d);
            }
            if let Some(v) = x.r_over_h {
                r.push(v);
            }
            if let Some(v) = x.n_l {
                nl.push(v);
            }
        }
    }
    (dp, r, nl)
}

#[test]
fn cell_squeezed_past_a_fixed_particle_stretches_more_than_alone_and_passes_it() {
    let alone = coarse("cell_alone");
    let mut fixed = coarse("cell_over_adhering_particle");
    let p = fixed.particle.as_mut().unwrap();
    p.mechanics = ParticleMechanics::Fixed;
    p.aspect_ratio = 1.0;
    fixed.adhesion = None;
    let (dp_alone, _, _) = run(&alone);
    let (dp_fixed, r, nl) = run(&fixed);
    assert!(
        dp_alone > 0.0,
        "the cell alone stretches in Poiseuille flow (δp > 0; study: δp → 0.034): {dp_alone}"
    );
    assert!(
        dp_fixed > 1.2 * dp_alone,
        "a fixed h/b = 1 particle stretches the cell more than the flow alone (study: δp max 0.088 vs 0.034): \
         fixed {dp_fixed}, alone {dp_alone}"
    );
    let (k_min, r_min) = r
        .iter()
        .enumerate()
        .fold((0, f64::MAX), |a, (k, &v)| if v < a.1 { (k, v) } else { a });
    assert!(
        r_min < r[0] && r_min < *r.last().unwrap() && k_min > 0 && k_min < r.len() - 1,
        "the cell approaches and passes the particle (r/H falls to {r_min} at sample {k_min} of {}, from {} to {})",
        r.len(),
        r[0],
        r.last().unwrap()
    );
    assert!(
        nl.iter().all(|&v| v == 1.0),
        "a fixed particle keeps N_L ≡ 1 (σ = ∞, docs/model.md §7.2)"
    );
}

#[test]
fn rigid_adhering_particle_alone_stays_bound() {
    let mut c = coarse("particle_alone");
    assert_eq!(c.scene, SceneKind::ParticleAlone);
    let p = c.particle.as_mut().unwrap();
    p.mechanics = ParticleMechanics::Rigid;
    p.aspect_ratio = 0.75;
    p.marker_spacing = 0.5; // the rigid scenes' spacing (particle_alone's 1Δx is for its soft particle)
    c.run.t_end = 1.0;
    let (_, _, nl) = run(&c);
    let last = *nl.last().unwrap();
    assert!(
        last > 0.0 && last <= 1.5,
        "without a cell the adhering particle stays bound (study: Particle Alone plateaus, N_L = 0.41 for soft \
         h/b = 0.75): N_L = {last}"
    );
}
