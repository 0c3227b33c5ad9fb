//! Bond lifetimes under load, without rebinding (docs/model.md §7.3): a single bond under constant force
//! (mean and distribution), N bonds sharing a constant load (Bell), and catch versus slip behaviour (Dembo).

mod common;

use adhesion_kinetics::{
    Bell, BondPopulation, BondSpring, Dembo, EventKind, KineticsMode, RateLaw, Substrate,
};
use common::{flat_chain, mean_se, vertex_ligands};

/// Binds `n` ligands at gap `gap` (no rebinding: the law's k_on is 0), runs until every bond has ruptured
/// and returns the rupture counts (number of updates each bond lived).
fn lifetimes_in_updates<R: RateLaw>(
    law: R,
    spring: BondSpring,
    n: usize,
    gap: f64,
    seed: u64,
) -> Vec<u64> {
    let mut pop = BondPopulation::new(
        KineticsMode::Kinetic(law),
        spring,
        vertex_ligands(n),
        n,
        seed,
    )
    .unwrap();
    let v = flat_chain(n, gap);
    let wall = Substrate::bottom(0.0).unwrap();
    // Sites must be in the capture window for the initial bonds.
    assert_eq!(pop.bind_in_range(&v, &wall).unwrap(), n);
    let mut out = Vec::with_capacity(n);
    let mut step = 0;
    while pop.n_bound() > 0 {
        pop.update(step, 1.0, &v, &wall).unwrap();
        step += 1;
        for e in pop.last_events() {
            match e.kind {
                EventKind::Ruptured { updates, lifetime } => {
                    assert_eq!(
                        lifetime, updates as f64,
                        "lifetime [time] = updates × Δt with Δt = 1"
                    );
                    out.push(updates);
                }
                EventKind::Formed => panic!("no rebinding expected (k_on = 0)"),
            }
        }
        assert!(step < 1_000_000, "bonds never broke");
    }
    assert_eq!(out.len(), n);
    out
}

/// Kolmogorov–Smirnov distance between the sample of integer lifetimes and the CDF 1 − exp(−k t) at the
/// sample points t = 1, 2, … (the discrete lifetimes are exactly exponential at the step times).
fn ks_distance(sample: &[u64], k: f64) -> f64 {
    let n = sample.len() as f64;
    let max = *sample.iter().max().unwrap() as usize;
    let mut hist = vec![0usize; max + 1];
    for &s in sample {
        hist[s as usize] += 1;
    }
    let mut cum = 0usize;
    let mut d: f64 = 0.0;
    for (t, h) in hist.iter().enumerate() {
        // Just below t the empirical CDF is cum/n, at t it is (cum + h)/n; the model is continuous in between.
        let f_below = 1.0 - f64::exp(-k * (t as f64 - 1.0).max(0.0));
        let f_at = 1.0 - f64::exp(-k * t as f64);
        d = d.max((cum as f64 / n - f_below).abs());
        cum += h;
        d = d.max((cum as f64 / n - f_at).abs());
    }
    d
}

#[test]
fn single_bond_under_constant_force_has_exponential_lifetime_with_mean_dt_over_pr() {
    // Dembo slip bond: σ = 0.02, σ_ts = 0.005, k_BT = 1, stretch 5 ⇒ k_r = k_r0 exp(0.015·25/2).
    let (k_r0, sigma, sigma_ts, k_bt) = (0.02, 0.02, 0.005, 1.0);
    let spring = BondSpring::with_half_rest_length(sigma, 25.0).unwrap();
    let gap = 17.5;
    let dy = gap - spring.rest_length;
    let law = Dembo::new(0.0, k_r0, sigma_ts, k_bt).unwrap();
    let n = 100_000;
    let life = lifetimes_in_updates(law, spring, n, gap, 2026);
    let dt = 1.0;
    let k_r = k_r0 * f64::exp((sigma - sigma_ts) * dy * dy / (2.0 * k_bt)); // docs/model.md §7.1
    let p_r = 1.0 - f64::exp(-k_r * dt);
    let expected = dt / p_r;
    let x: Vec<f64> = life.iter().map(|&l| l as f64 * dt).collect();
    let (mean, se) = mean_se(&x);
    let rel = (mean / expected - 1.0).abs();
    let rel_se = se / expected;
    eprintln!(
        "single bond: mean {mean:.4} vs Δt/P_r = {expected:.4} (1/k_r + Δt/2 = {:.4}), rel {rel:.2e}, rel σ {rel_se:.2e}",
        1.0 / k_r + dt / 2.0
    );
    assert!(
        rel < 0.01 && rel < 4.0 * rel_se,
        "mean lifetime {mean} vs Δt/P_r = {expected}: rel {rel} above 1% or 4σ = {} (σ = {rel_se}, n = {n}, \
         docs/model.md §7.3)",
        4.0 * rel_se
    );
    let approx = 1.0 / k_r + dt / 2.0;
    assert!(
        (expected / approx - 1.0).abs() < 1e-3,
        "Δt/P_r = {expected} vs 1/k_r + Δt/2 = {approx} (docs/model.md §7.3)"
    );
    // KS against S(t) = exp(−k_r t); 0.1 % critical value of the Kolmogorov distribution, 1.949/√n
    // (conservative for a distribution evaluated at its atoms).
    let crit = 1.949 / (n as f64).sqrt();
    let d = ks_distance(&life, k_r);
    eprintln!("single bond KS: D = {d:.5}, 0.1% critical value {crit:.5}");
    assert!(
        d < crit,
        "KS distance {d} ≥ {crit} (α = 0.001): lifetimes are not exp(−k_r t)"
    );
    // Power check: the same sample is rejected against a rate 5 % off.
    let d_wrong = ks_distance(&life, 1.05 * k_r);
    assert!(
        d_wrong > crit,
        "KS test cannot tell a 5 % rate error: D = {d_wrong} ≤ {crit}"
    );
}

/// Exact mean emptying time of the discrete-time cluster: from i bonds each breaks independently with
/// p_i = 1 − exp(−k_r(F/i)Δt) in a step, so E_i = (Δt + Σ_{j<i} C(i, j) (1 − p_i)^j p_i^{i−j} E_j) / (1 − (1 − p_i)^i).
fn discrete_cluster_mean(n: usize, p: &[f64], dt: f64) -> f64 {
    let mut e = vec![0.0; n + 1];
    for i in 1..=n {
        let q = 1.0 - p[i];
        let mut s = dt;
        let mut binom = 1.0; // C(i, j)
        for (j, e_j) in e.iter().enumerate().take(i) {
            if j > 0 {
                binom = binom * (i - j + 1) as f64 / j as f64;
            }
            s += binom * q.powi(j as i32) * p[i].powi((i - j) as i32) * e_j;
        }
        e[i] = s / (1.0 - q.powi(i as i32));
    }
    e[n]
}

#[test]
fn bell_cluster_sharing_a_constant_load_lives_sum_of_one_over_i_k_r() {
    let n_bonds = 5;
    let n_clusters = 10_000;
    let (k_r0, gamma, k_bt, force) = (0.004, 1.0, 1.0, 2.0); // γF/k_BT = 2 for one bond
    let spring = BondSpring::with_half_rest_length(0.1, 25.0).unwrap();
    let law = Bell::new(0.0, k_r0, gamma, k_bt).unwrap();
    let k_r = |f: f64| k_r0 * f64::exp(gamma * f / k_bt); // Bell 1978, docs/model.md §7.1
    let dt = 1.0;
    let total = n_bonds * n_clusters;
    let mut pop = BondPopulation::new(
        KineticsMode::Kinetic(law),
        spring,
        vertex_ligands(total),
        total,
        77,
    )
    .unwrap();
    let wall = Substrate::bottom(0.0).unwrap();
    let mut v = flat_chain(total, spring.rest_length);
    assert_eq!(pop.bind_in_range(&v, &wall).unwrap(), total);

    let mut alive = vec![n_bonds; n_clusters];
    let mut death = vec![0u64; n_clusters];
    let mut step = 0u64;
    while pop.n_bound() > 0 {
        // Each surviving bond of a cluster with i bonds carries F/i: stretch F/(iσ).
        for (c, &i) in alive.iter().enumerate() {
            let y = if i > 0 {
                spring.rest_length + force / (i as f64 * spring.sigma)
            } else {
                100.0
            };
            for p in &mut v[c * n_bonds..(c + 1) * n_bonds] {
                p.y = y;
            }
        }
        pop.update(step, dt, &v, &wall).unwrap();
        step += 1;
        for e in pop.last_events() {
            let c = e.ligand_id as usize / n_bonds;
            alive[c] -= 1;
            if alive[c] == 0 {
                death[c] = step;
            }
        }
    }
    let x: Vec<f64> = death.iter().map(|&d| d as f64 * dt).collect();
    let (mean, se) = mean_se(&x);
    let continuous: f64 = (1..=n_bonds)
        .map(|i| 1.0 / (i as f64 * k_r(force / i as f64)))
        .sum();
    let p: Vec<f64> = (0..=n_bonds)
        .map(|i| {
            if i == 0 {
                0.0
            } else {
                1.0 - f64::exp(-k_r(force / i as f64) * dt)
            }
        })
        .collect();
    let discrete = discrete_cluster_mean(n_bonds, &p, dt);
    let max_kdt = k_r(force) * dt;
    eprintln!(
        "Bell cluster N = {n_bonds}: mean {mean:.3} ± {se:.3}, Σ 1/(i k_r(F/i)) = {continuous:.3}, \
         discrete-time exact {discrete:.3}"
    );
    assert!(
        (mean - discrete).abs() < 4.0 * se,
        "cluster lifetime {mean} vs discrete-time exact {discrete}: |dev| > 4σ = {}",
        4.0 * se
    );
    // Against the continuous-time formula (Erdmann & Schwarz 2004; docs/model.md §7.3): sampling error plus the
    // time-step bias, at most N·Δt/2 (each stage lasts Δt/P ≈ 1/k + Δt/2).
    let bias = n_bonds as f64 * dt / 2.0;
    assert!(
        (mean - continuous).abs() < 4.0 * se + bias,
        "cluster lifetime {mean} vs Σ 1/(i k_r(F/i)) = {continuous}: |dev| > 4σ + NΔt/2 = {} (max kΔt = {max_kdt})",
        4.0 * se + bias
    );
}

#[test]
fn dembo_lifetime_falls_with_force_for_slip_grows_for_catch_and_is_flat_for_ideal() {
    let (k_r0, sigma, k_bt) = (0.02, 0.02, 1.0);
    let spring = BondSpring::with_half_rest_length(sigma, 25.0).unwrap();
    let stretches = [0.0, 4.0, 8.0];
    let n = 10_000;
    for (name, sigma_ts, sign) in [
        ("slip", 0.01, -1.0),
        ("ideal", 0.02, 0.0),
        ("catch", 0.03, 1.0),
    ] {
        let law = Dembo::new(0.0, k_r0, sigma_ts, k_bt).unwrap();
        let mut stats = Vec::new();
        for (s, &dy) in stretches.iter().enumerate() {
            let life =
                lifetimes_in_updates(law, spring, n, spring.rest_length + dy, 100 + s as u64);
            let x: Vec<f64> = life.iter().map(|&l| l as f64).collect();
            let (mean, se) = mean_se(&x);
            let k_r = k_r0 * f64::exp((sigma - sigma_ts) * dy * dy / (2.0 * k_bt));
            let expected = 1.0 / (1.0 - f64::exp(-k_r));
            eprintln!(
                "{name}: force {:.3}: mean lifetime {mean:.3} ± {se:.3} (Δt/P_r = {expected:.3})",
                sigma * dy
            );
            assert!(
                (mean - expected).abs() < 4.0 * se,
                "{name} bond at F = {}: lifetime {mean} vs Δt/P_r = {expected}: |dev| > 4σ = {}",
                sigma * dy,
                4.0 * se
            );
            stats.push((mean, se));
        }
        for w in stats.windows(2) {
            let (d, sd) = (w[1].0 - w[0].0, (w[0].1.powi(2) + w[1].1.powi(2)).sqrt());
            if sign == 0.0 {
                assert!(
                    d.abs() < 4.0 * sd,
                    "ideal bond lifetime changed with force by {d} > 4σ = {}",
                    4.0 * sd
                );
            } else {
                assert!(
                    sign * d > 4.0 * sd,
                    "{name} bond: lifetime change {d} with force does not have sign {sign} beyond 4σ = {}",
                    4.0 * sd
                );
            }
        }
    }
}

/// The discrete mean lifetime Δt/P_r converges to the continuous 1/k_r at first order in Δt, with leading
/// error k_rΔt/2 (the bound quoted in `KineticsOptions::max_k_dt`). Measured over three time steps,
/// k_rΔt = 0.2, 0.1, 0.05, with 10⁵ bonds each.
#[test]
fn mean_lifetime_converges_to_one_over_k_r_at_first_order_in_dt() {
    use adhesion_kinetics::{ConstantRates, KineticsOptions};
    let k_r = 0.05;
    let n = 100_000;
    let spring = BondSpring::with_half_rest_length(1.0, 25.0).unwrap();
    let wall = Substrate::bottom(0.0).unwrap();
    let v = flat_chain(n, 12.5);
    let mut errs = Vec::new();
    // Same seed for all Δt (common random numbers): the errors are positively correlated, so the
    // independent-sample σ used below for the order is conservative.
    for &dt in &[4.0, 2.0, 1.0] {
        let law = ConstantRates::new(0.0, k_r).unwrap();
        let mut pop = BondPopulation::new(
            KineticsMode::Kinetic(law),
            spring,
            vertex_ligands(n),
            n,
            500,
        )
        .unwrap()
        .with_options(KineticsOptions {
            max_k_dt: 0.25,
            ..KineticsOptions::default()
        })
        .unwrap();
        pop.bind_in_range(&v, &wall).unwrap();
        let mut life = Vec::with_capacity(n);
        let mut step = 0;
        while pop.n_bound() > 0 {
            pop.update(step, dt, &v, &wall).unwrap();
            step += 1;
            life.extend(pop.last_events().iter().filter_map(|e| e.lifetime()));
        }
        let (mean, se) = mean_se(&life);
        // Relative error against 1/k_r and its standard error.
        let (e, se_e) = (mean * k_r - 1.0, se * k_r);
        let leading = 0.5 * k_r * dt;
        let exact = k_r * dt / (1.0 - f64::exp(-k_r * dt)) - 1.0;
        eprintln!(
            "k_rΔt = {}: relative error {e:.4} ± {se_e:.4} (exact {exact:.4}, k_rΔt/2 = {leading:.4})",
            k_r * dt
        );
        assert!(
            (e - exact).abs() < 4.0 * se_e,
            "k_rΔt = {}: relative lifetime error {e} vs k_rΔt/(1 − e^(−k_rΔt)) − 1 = {exact}: |dev| > 4σ = {}",
            k_r * dt,
            4.0 * se_e
        );
        // x/(1 − e^(−x)) − 1 = x/2 + x²/12 − x⁴/720 + …: between x/2 and x/2 + x²/12.
        let x = k_r * dt;
        assert!(
            exact > leading && exact < leading + x * x / 12.0,
            "discretisation error {exact} not in (k_rΔt/2, k_rΔt/2 + (k_rΔt)²/12) = ({leading}, {})",
            leading + x * x / 12.0
        );
        errs.push((e, se_e));
    }
    for w in errs.windows(2) {
        let order = (w[0].0 / w[1].0).log2();
        let sigma =
            ((w[0].1 / w[0].0).powi(2) + (w[1].1 / w[1].0).powi(2)).sqrt() / std::f64::consts::LN_2;
        eprintln!("observed order {order:.3} ± {sigma:.3}");
        assert!(
            (order - 1.0).abs() < 4.0 * sigma + 0.05,
            "observed order {order} not 1 within 4σ = {}",
            4.0 * sigma
        );
    }
}
