//! Taylor–Green vortex decay (docs/model.md §9.2): viscosity from the decay rate and the observed
//! order of convergence.

use lbm_core::d2q9::{C, CS2, Q, W, equilibrium};
use lbm_core::{Bgk, Lattice, NoForce, Solver, Vec2};
use std::f64::consts::PI;

struct Run {
    nu_measured: f64,
    l2_error: f64,
}

/// Periodic N × N vortex, amplitude `u0`, run `steps` steps. Initialised with the equilibrium
/// plus the first-order non-equilibrium part f^neq_i = −(τ w_i ρ/c_s²) Q_i:∇u,
/// Q_i = e_i e_i − c_s² I (Krüger et al. 2017 §5.5), so that no initial layer spoils the order.
fn taylor_green(n: usize, tau: f64, u0: f64, steps: u64) -> Run {
    let lat = Lattice::periodic(n, n);
    let mut s = Solver::new(lat, Bgk::new(tau).unwrap(), NoForce).unwrap();
    let k = 2.0 * PI / n as f64;
    let nu = (tau - 0.5) / 3.0;
    let field = |x: f64, y: f64, t: f64| {
        let d = (-2.0 * nu * k * k * t).exp();
        let ux = -u0 * (k * x).cos() * (k * y).sin() * d;
        let uy = u0 * (k * x).sin() * (k * y).cos() * d;
        let p = -0.25 * u0 * u0 * ((2.0 * k * x).cos() + (2.0 * k * y).cos()) * d * d;
        (ux, uy, p)
    };
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (i as f64, j as f64);
            let (ux, uy, p) = field(x, y, 0.0);
            let rho = 1.0 + p / CS2;
            let mut f = [0.0; Q];
            equilibrium(rho, ux, uy, &mut f);
            // ∇u of the analytic field.
            let dxux = u0 * k * (k * x).sin() * (k * y).sin();
            let dyux = -u0 * k * (k * x).cos() * (k * y).cos();
            let dxuy = u0 * k * (k * x).cos() * (k * y).cos();
            let dyuy = -u0 * k * (k * x).sin() * (k * y).sin();
            for q in 0..Q {
                let (ex, ey) = (C[q][0] as f64, C[q][1] as f64);
                let qxx = ex * ex - CS2;
                let qyy = ey * ey - CS2;
                let qxy = ex * ey;
                let contr = qxx * dxux + qyy * dyuy + qxy * (dxuy + dyux);
                f[q] -= tau * W[q] * rho / CS2 * contr;
            }
            s.set_populations(i, j, &f);
        }
    }
    let energy =
        |s: &Solver<Bgk, NoForce>| s.velocity().iter().map(|u| u.norm_squared()).sum::<f64>();
    s.compute_macroscopic();
    let e0 = energy(&s);
    s.run(steps).unwrap();
    s.compute_macroscopic();
    let e1 = energy(&s);
    // E ∝ exp(−4νk²t).
    let nu_measured = -(e1 / e0).ln() / (4.0 * k * k * steps as f64);
    let (mut num, mut den) = (0.0, 0.0);
    for j in 0..n {
        for i in 0..n {
            let (ux, uy, _) = field(i as f64, j as f64, steps as f64);
            let u = s.velocity()[lat.index(i, j)];
            num += (u - Vec2::new(ux, uy)).norm_squared();
            den += ux * ux + uy * uy;
        }
    }
    Run {
        nu_measured,
        l2_error: (num / den).sqrt(),
    }
}

#[test]
fn viscosity_from_decay_matches_tau() {
    let tau = 0.8;
    let n = 64;
    let nu = (tau - 0.5) / 3.0;
    let k = 2.0 * PI / n as f64;
    let steps = (0.5 / (2.0 * nu * k * k)) as u64; // half an amplitude decay time
    let r = taylor_green(n, tau, 0.01, steps);
    let rel = (r.nu_measured / nu - 1.0).abs();
    eprintln!(
        "Taylor–Green N=64: ν measured {:.7}, (τ−½)/3 = {nu:.7}",
        r.nu_measured
    );
    assert!(
        rel < 0.005,
        "ν measured {:.6} vs (τ−½)/3 = {nu:.6}: relative error {rel:.2e} ≥ 0.5% (docs/model.md §9.2)",
        r.nu_measured
    );
}

#[test]
fn converges_second_order_in_diffusive_scaling() {
    // Diffusive scaling: τ fixed, u0 ∝ 1/N (Mach ∝ Δx), time ∝ N², so the error falls as N⁻².
    let tau = 0.8;
    let nu = (tau - 0.5) / 3.0;
    let mut errs = Vec::new();
    for n in [32usize, 64, 128] {
        let k = 2.0 * PI / n as f64;
        let steps = (0.5 / (2.0 * nu * k * k)).round() as u64;
        let u0 = 0.01 * 32.0 / n as f64;
        errs.push(taylor_green(n, tau, u0, steps).l2_error);
    }
    let o1 = (errs[0] / errs[1]).log2();
    eprintln!("Taylor–Green L2 errors N=32,64,128: {errs:?}");
    let o2 = (errs[1] / errs[2]).log2();
    assert!(
        o1 >= 1.9 && o2 >= 1.9,
        "observed orders {o1:.3} (32→64), {o2:.3} (64→128), L2 errors {errs:?}: expected ≥ 1.9 (docs/model.md §9.2)"
    );
}
