//! Two-state chain at fixed separation (docs/model.md §7.3) and detailed balance of the Dembo rates (§7.1).

mod common;

use adhesion_kinetics::{
    BondPopulation, BondSpring, Dembo, KineticsMode, KineticsOptions, RateLaw, Substrate,
};
use common::{flat_chain, vertex_ligands};

/// Dembo rates written out from docs/model.md §7.1 (independently of the crate's implementation).
fn dembo_reference(
    k_f0: f64,
    k_r0: f64,
    sigma: f64,
    sigma_ts: f64,
    k_bt: f64,
    dy: f64,
) -> (f64, f64) {
    let k_f = k_f0 * f64::exp(-sigma_ts * dy * dy / (2.0 * k_bt));
    let k_r = k_r0 * f64::exp((sigma - sigma_ts) * dy * dy / (2.0 * k_bt));
    (k_f, k_r)
}

#[test]
fn dembo_rates_satisfy_detailed_balance_for_any_transition_state_stiffness() {
    let (k_f0, k_r0, sigma, k_bt) = (8.5e3, 1.0, 0.7, 0.3);
    for &sigma_ts in &[0.0, 0.35, 0.7, 1.4, 5.0] {
        let law = Dembo::new(k_f0, k_r0, sigma_ts, k_bt).unwrap();
        for &dy in &[0.0, 0.1, -0.4, 0.9, 1.3] {
            let ratio = law.k_on(dy, sigma) / law.k_off(dy, sigma);
            let boltzmann = (k_f0 / k_r0) * f64::exp(-sigma * dy * dy / (2.0 * k_bt));
            let rel = (ratio / boltzmann - 1.0).abs();
            assert!(
                rel < 1e-12,
                "k_f/k_r = {ratio} vs (k_f0/k_r0)exp(−σΔy²/2k_BT) = {boltzmann} (σ_ts = {sigma_ts}, Δy = {dy}): \
                 rel {rel} > 1e-12 (detailed balance, docs/model.md §7.1)"
            );
            let (kf, kr) = dembo_reference(k_f0, k_r0, sigma, sigma_ts, k_bt, dy);
            assert!(
                (law.k_on(dy, sigma) / kf - 1.0).abs() < 1e-14,
                "k_f differs from docs/model.md §7.1"
            );
            assert!(
                (law.k_off(dy, sigma) / kr - 1.0).abs() < 1e-14,
                "k_r differs from docs/model.md §7.1"
            );
        }
    }
    // The study's zero-load affinity: k_f/(k_f + k_r) = 8500/8501 (docs/model.md §7.3).
    let law = Dembo::new(8.5e3, 1.0, 0.0, 1.0).unwrap();
    let pi = law.k_on(0.0, 1.0) / (law.k_on(0.0, 1.0) + law.k_off(0.0, 1.0));
    assert!(
        (pi - 0.999_882).abs() < 5e-7,
        "zero-load bound fraction {pi} vs 0.999882 (docs/model.md §7.3)"
    );
}

/// N independent two-state sites at a fixed stretch, all free at n = 0. The bound probability after n steps is
/// p_n = π(1 − rⁿ), π = P_f/(P_f + P_r), r = 1 − P_f − P_r (docs/model.md §7.3); the bound count is
/// Binomial(N, p_n), standard error √(p_n(1 − p_n)/N).
#[test]
fn two_state_chain_relaxes_as_geometric_and_reaches_pf_over_pf_plus_pr() {
    let n_sites = 20_000;
    let (k_f0, k_r0, sigma, sigma_ts, k_bt) = (0.06, 0.03, 0.02, 0.01, 1.0);
    let spring = BondSpring::with_half_rest_length(sigma, 25.0).unwrap();
    let gap = 16.0; // stretch 3.5, inside the capture window
    let dy = gap - spring.rest_length;
    let dt = 1.0;
    let (k_f, k_r) = dembo_reference(k_f0, k_r0, sigma, sigma_ts, k_bt, dy);
    let (p_f, p_r) = (1.0 - f64::exp(-k_f * dt), 1.0 - f64::exp(-k_r * dt));
    let pi = p_f / (p_f + p_r);
    let r = 1.0 - p_f - p_r;

    let law = Dembo::new(k_f0, k_r0, sigma_ts, k_bt).unwrap();
    let mut pop = BondPopulation::new(
        KineticsMode::Kinetic(law),
        spring,
        vertex_ligands(n_sites),
        n_sites,
        11,
    )
    .unwrap()
    .with_options(KineticsOptions {
        max_k_dt: 0.1,
        ..KineticsOptions::default()
    })
    .unwrap();
    let v = flat_chain(n_sites, gap);
    let wall = Substrate::bottom(0.0).unwrap();

    let checkpoints = [1usize, 3, 6, 12, 25, 50];
    let burn_in = 160; // r^160 ≈ 6e-7
    let n_steps = 420;
    let mut stationary_sum = 0.0;
    let mut stationary_n = 0.0;
    for n in 1..=n_steps {
        let rep = pop.update(n as u64, dt, &v, &wall).unwrap();
        let frac = rep.n_bound as f64 / n_sites as f64;
        if checkpoints.contains(&n) {
            let p_n = pi * (1.0 - r.powi(n as i32));
            let se = (p_n * (1.0 - p_n) / n_sites as f64).sqrt();
            eprintln!("relaxation step {n}: measured {frac:.5}, π(1 − rⁿ) = {p_n:.5}, σ = {se:.5}");
            assert!(
                (frac - p_n).abs() < 4.0 * se,
                "step {n}: bound fraction {frac} vs π(1 − rⁿ) = {p_n}: |dev| {} > 4σ = {} (σ = √(p(1−p)/N), \
                 docs/model.md §7.3)",
                (frac - p_n).abs(),
                4.0 * se
            );
        }
        if n > burn_in {
            stationary_sum += frac;
            stationary_n += 1.0;
        }
    }
    // Time average over T steps of N independent chains with lag-k correlation r^k:
    // Var ≈ π(1−π)/(N T) · (1 + r)/(1 − r).
    let mean = stationary_sum / stationary_n;
    let se = (pi * (1.0 - pi) / (n_sites as f64 * stationary_n) * (1.0 + r) / (1.0 - r)).sqrt();
    eprintln!("stationary: measured {mean:.5}, P_f/(P_f+P_r) = {pi:.5}, σ = {se:.5}");
    assert!(
        (mean - pi).abs() < 4.0 * se,
        "stationary bound fraction {mean} vs P_f/(P_f + P_r) = {pi}: |dev| {} > 4σ = {} (docs/model.md §7.3)",
        (mean - pi).abs(),
        4.0 * se
    );
    // The discrete stationary fraction approaches k_f/(k_f + k_r) to within max(k)Δt/2 (KineticsOptions doc).
    let pi_cont = k_f / (k_f + k_r);
    let bound = 0.5 * k_f.max(k_r) * dt;
    assert!(
        (pi / pi_cont - 1.0).abs() < bound,
        "P_f/(P_f+P_r) = {pi} vs k_f/(k_f+k_r) = {pi_cont}: relative gap above max(k)Δt/2 = {bound}"
    );
}
