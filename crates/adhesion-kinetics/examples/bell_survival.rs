//! Survival of stretched bonds under Bell's law, against the analytic exponential.
//!
//! N ligands on a flat base held at a fixed gap y above the wall, all bound at t = 0, no rebinding
//! (k_f0 = 0). Each bond has the tension F = σ(y − λ) and the Bell rupture rate
//! k_r = k_r0 exp(γ|F|/k_BT) (Bell 1978, Science 200:618). With per-step rupture probability
//! P = 1 − exp(−k_r Δt) the bound fraction after n steps is exactly exp(−k_r nΔt) in expectation, and a
//! bond's lifetime (recorded at the step it breaks) has the mean Δt/(1 − exp(−k_r Δt)) ≈ 1/k_r + Δt/2.
//! The measured figures must agree within the binomial sampling error.
//!
//! Run: `cargo run --release --example bell_survival` (in crates/adhesion-kinetics).

use adhesion_kinetics::{
    AdhesionError, Bell, BondPopulation, BondSpring, EventKind, KineticsMode, Ligand, Pt2,
    Substrate,
};

fn main() -> Result<(), AdhesionError> {
    let n = 4000usize;
    let (sigma, y_cr, gap) = (1.0, 25.0, 14.0); // λ = y_cr/2 = 12.5: stretch 1.5, F = 1.5
    let (k_r0, gamma, k_bt, dt) = (1e-3, 0.5, 0.75, 1.0); // γF/k_BT = 1
    // A base of n unit elements at the gap, closed by one vertex above it.
    let mut v: Vec<Pt2> = (0..=n).map(|i| Pt2::new(i as f64, gap)).collect();
    v.push(Pt2::new(0.0, gap + 1.0));
    let ligands = (0..n)
        .map(|e| Ligand::new(e as u64, e, 0.5))
        .collect::<Result<Vec<_>, _>>()?;
    let spring = BondSpring::with_half_rest_length(sigma, y_cr)?;
    let law = Bell::new(0.0, k_r0, gamma, k_bt)?;
    let wall = Substrate::bottom(0.0)?;
    let mut pop = BondPopulation::new(KineticsMode::Kinetic(law), spring, ligands, v.len(), 7)?;
    pop.bind_in_range(&v, &wall)?;
    assert_eq!(pop.n_bound(), n, "every ligand starts bound");

    let force = sigma * spring.stretch(gap);
    let k_r = k_r0 * (gamma * force.abs() / k_bt).exp();
    println!("N = {n}, F = σ(y − λ) = {force}, k_r = k_r0 exp(γF/k_BT) = {k_r:.5e} per step");
    println!("| t | N_L/N (measured) | exp(−k_r t) (analytic) | difference / binomial σ |");
    println!("|---|---|---|---|");
    let (mut lifetimes, mut worst) = (Vec::new(), 0.0f64);
    for step in 1..=1500u64 {
        pop.update(step, dt, &v, &wall)?;
        lifetimes.extend(
            pop.last_events()
                .iter()
                .filter(|e| matches!(e.kind, EventKind::Ruptured { .. }))
                .filter_map(|e| e.lifetime()),
        );
        if step % 250 == 0 {
            let t = step as f64 * dt;
            let got = pop.n_bound() as f64 / n as f64;
            let want = (-k_r * t).exp();
            let z = (got - want) / (want * (1.0 - want) / n as f64).sqrt();
            worst = worst.max(z.abs());
            println!("| {t} | {got:.4} | {want:.4} | {z:+.2} |");
        }
    }
    // Lifetimes are k Δt with k geometric (p = 1 − e^{−k_r Δt}), seen only up to the last step N: the
    // analytic mean of the observed ones is Σ_{k ≤ N} kΔt p q^{k−1} / (1 − q^N).
    let mean = lifetimes.iter().sum::<f64>() / lifetimes.len() as f64;
    let (p, n_steps) = (1.0 - (-k_r * dt).exp(), 1500);
    let q = 1.0 - p;
    let trunc = (1..=n_steps)
        .map(|k| k as f64 * dt * p * q.powi(k - 1))
        .sum::<f64>()
        / (1.0 - q.powi(n_steps));
    let sd = ((1..=n_steps)
        .map(|k| (k as f64 * dt - trunc).powi(2) * p * q.powi(k - 1))
        .sum::<f64>()
        / (1.0 - q.powi(n_steps)))
    .sqrt();
    let se = sd / (lifetimes.len() as f64).sqrt();
    println!(
        "mean lifetime of the {} bonds that broke by t = {n_steps}: {mean:.2}, analytic {trunc:.2} ({:+.2} \
         standard errors); untruncated mean Δt/(1 − e^(−k_r Δt)) = {:.1}",
        lifetimes.len(),
        (mean - trunc) / se,
        dt / p
    );
    assert!(
        worst < 4.0,
        "bound fraction off the exponential by {worst:.1} binomial σ"
    );
    assert!(
        ((mean - trunc) / se).abs() < 4.0,
        "mean lifetime {mean} vs truncated analytic {trunc}"
    );
    Ok(())
}
