//! Plane Poiseuille flow: force-driven (periodic) with Zou–He and bounce-back walls, and
//! pressure-driven with a Zou–He parabolic inlet and pressure outlet (docs/model.md §9.1).

mod common;
use common::force_driven_poiseuille;
use lbm_core::boundary::{Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
use lbm_core::{Bgk, Guo, Lattice, NoForce, Solver, Trt, Vec2};

const TAUS: [f64; 4] = [0.55, 1.0, 5.0, 50.0];

#[test]
fn zou_he_walls_reproduce_parabola_to_round_off_bgk_and_trt() {
    for tau in TAUS {
        // u_max scaled so that Ma stays small and the steady state is reached at every τ.
        let u_max = 1e-3;
        let e = force_driven_poiseuille(Bgk::new(tau).unwrap(), 21, true, u_max);
        eprintln!("Zou–He walls, BGK τ={tau}: relative L∞ error {e:.2e}");
        assert!(
            e <= 1e-9,
            "BGK τ={tau}: relative L∞ error {e:.3e} > 1e-9 (analytic parabola, docs/model.md §9.1)"
        );
        let e = force_driven_poiseuille(Trt::with_tau(tau).unwrap(), 21, true, u_max);
        eprintln!("Zou–He walls, TRT τ={tau}: relative L∞ error {e:.2e}");
        assert!(
            e <= 1e-9,
            "TRT τ={tau}: relative L∞ error {e:.3e} > 1e-9 (analytic parabola, docs/model.md §9.1)"
        );
    }
}

#[test]
fn bounce_back_trt_magic_three_sixteenths_is_exact_for_every_tau() {
    for tau in TAUS {
        let e = force_driven_poiseuille(Trt::with_tau(tau).unwrap(), 21, false, 1e-3);
        eprintln!("bounce-back, TRT Λ=3/16 τ={tau}: relative L∞ error {e:.2e}");
        assert!(
            e <= 1e-9,
            "TRT Λ=3/16 bounce-back τ={tau}: error {e:.3e} > 1e-9 (exact by Ginzburg, Verhaeghe & d'Humières 2008)"
        );
    }
}

#[test]
fn bounce_back_bgk_error_grows_with_tau_as_lambda_minus_three_sixteenths() {
    // For BGK Λ = (τ − ½)². The exact steady solution of TRT with halfway bounce-back walls is
    // the parabola plus a uniform slip u_s = F(4Λ − 3/4)/(6ν) (Ginzburg, Verhaeghe & d'Humières
    // 2008, Commun. Comput. Phys. 3:427; Ginzburg & d'Humières 2003, Phys. Rev. E 68:066614),
    // i.e. u_s/u_max = (16/3)(Λ − 3/16)/H² with F = 8νu_max/H²: zero at τ = ½ + √3/4, growing
    // as τ² beyond.
    let ny = 21;
    let h = ny as f64;
    let mut prev = 0.0;
    for tau in [1.5, 3.0, 6.0] {
        let e = force_driven_poiseuille(Bgk::new(tau).unwrap(), ny, false, 1e-3);
        let lambda: f64 = (tau - 0.5) * (tau - 0.5);
        let predicted = 16.0 / 3.0 * (lambda - 3.0 / 16.0) / (h * h);
        eprintln!("bounce-back, BGK τ={tau}: relative L∞ error {e:.4e}, predicted {predicted:.4e}");
        assert!(
            e > prev,
            "BGK bounce-back error must grow with τ: τ={tau} error {e:.3e} ≤ {prev:.3e}"
        );
        assert!(
            (e / predicted - 1.0).abs() < 0.01,
            "BGK τ={tau}: relative error {e:.4e}, predicted slip (16/3)(Λ−3/16)/H² = {predicted:.4e} (within 1%)"
        );
        prev = e;
    }
}

#[test]
fn bounce_back_bgk_converges_second_order() {
    let tau = 0.8;
    let errs: Vec<f64> = [11, 21, 41]
        .iter()
        .map(|&ny| force_driven_poiseuille(Bgk::new(tau).unwrap(), ny, false, 1e-3))
        .collect();
    eprintln!("bounce-back BGK τ=0.8, ny = 11, 21, 41: errors {errs:?}");
    let o1 = (errs[0] / errs[1]).ln() / (21.0f64 / 11.0).ln();
    let o2 = (errs[1] / errs[2]).ln() / (41.0f64 / 21.0).ln();
    assert!(
        (o1 - 2.0).abs() < 0.05 && (o2 - 2.0).abs() < 0.05,
        "bounce-back BGK τ=0.8 observed orders {o1:.3}, {o2:.3} (errors {errs:?}); expected 2 ± 0.05"
    );
}

#[test]
fn pressure_driven_channel_matches_poiseuille() {
    // Zou–He parabolic inlet (west), pressure outlet (east), Zou–He no-slip walls.
    // u_max small enough that the density change along the channel (compressibility, Δρ/ρ ≈
    // 3·8νu_max L/H²) stays below the 1e-3 tolerance.
    let (nx, ny, tau, u_max) = (101, 21, 0.8, 0.002);
    let lat = Lattice::channel(nx, ny, false);
    let mut s = Solver::new(lat, Bgk::new(tau).unwrap(), NoForce).unwrap();
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
        .unwrap();
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
        .unwrap();
    s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, u_max, &lat)))
        .unwrap();
    s.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
        .unwrap();
    let h = (ny - 1) as f64;
    let nu = (tau - 0.5) / 3.0;
    let steps = (25.0 * h * h / (nu * 9.87)) as u64 + 20 * nx as u64;
    s.run(steps).unwrap();
    s.compute_macroscopic();
    // Velocity profile at mid-channel, relative L2 error.
    let xm = nx / 2;
    let (mut num, mut den) = (0.0, 0.0);
    for j in 0..ny {
        let y = j as f64;
        let exact = 4.0 * u_max * y * (h - y) / (h * h);
        let u = s.velocity()[lat.index(xm, j)];
        num += (u.x - exact).powi(2) + u.y.powi(2);
        den += exact * exact;
    }
    let l2 = (num / den).sqrt();
    eprintln!("pressure-driven channel: profile relative L2 error {l2:.3e}");
    assert!(
        l2 < 1e-3,
        "profile relative L2 error {l2:.3e} ≥ 1e-3 (docs/model.md §9.1 tolerance A)"
    );
    // Pressure gradient in the middle half against −8μu_max/H² (μ = ρ₀ν).
    let p_mean = |i: usize| (1..ny - 1).map(|j| s.pressure(i, j)).sum::<f64>() / (ny - 2) as f64;
    let (x1, x2) = (nx / 4, 3 * nx / 4);
    let dpdx = (p_mean(x2) - p_mean(x1)) / (x2 - x1) as f64;
    let rho_mid = s.density()[lat.index(xm, ny / 2)];
    let want = -8.0 * rho_mid * nu * u_max / (h * h);
    let rel = (dpdx / want - 1.0).abs();
    eprintln!("pressure-driven channel: dp/dx relative error {rel:.3e}");
    assert!(
        rel < 0.01,
        "dp/dx = {dpdx:.5e}, analytic {want:.5e}: relative error {rel:.3e} ≥ 1% (8μu_max/H²)"
    );
    let dp_total = p_mean(0) - p_mean(nx - 1);
    let want_total = 8.0 * nu * u_max * (nx - 1) as f64 / (h * h);
    let rel_total = (dp_total / want_total - 1.0).abs();
    eprintln!("pressure-driven channel: total pressure drop relative error {rel_total:.3e}");
    assert!(
        rel_total < 0.01,
        "pressure drop over L = {dp_total:.5e}, analytic 8μu_max L/H² = {want_total:.5e}: error {rel_total:.3e} ≥ 1%"
    );
    // Wall shear stress from the non-equilibrium stress at the wall node.
    let tau_w = s.deviatoric_stress(xm, 0)[(0, 1)];
    let want_w = 4.0 * rho_mid * nu * u_max / h;
    let rel_w = (tau_w / want_w - 1.0).abs();
    eprintln!("pressure-driven channel: wall shear stress relative error {rel_w:.3e}");
    assert!(
        rel_w < 0.01,
        "wall shear {tau_w:.5e} vs 4μu_max/H = {want_w:.5e}: error {rel_w:.3e} ≥ 1%"
    );
}

#[test]
fn force_driven_stress_profile_matches_mu_du_dy() {
    // σ'_xy(y) = μ du/dy = 4μu_max(H − 2y)/H², checks the force term of the stress (docs/model.md §3.3).
    let (ny, tau, u_max) = (21, 0.9, 1e-3);
    let lat = Lattice::channel(2, ny, true);
    let mut s = Solver::new(lat, Trt::with_tau(tau).unwrap(), Guo).unwrap();
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
        .unwrap();
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
        .unwrap();
    let h = (ny - 1) as f64;
    let nu = (tau - 0.5) / 3.0;
    s.body_force_mut()
        .fill(Vec2::new(8.0 * nu * u_max / (h * h), 0.0));
    s.run((30.0 * h * h / (nu * 9.87)) as u64).unwrap();
    let mut err: f64 = 0.0;
    for j in 0..ny {
        let want = 4.0 * nu * u_max * (h - 2.0 * j as f64) / (h * h);
        err = err.max((s.deviatoric_stress(0, j)[(0, 1)] - want).abs());
    }
    let scale = 4.0 * nu * u_max / h;
    eprintln!(
        "force-driven stress profile: max |σ'_xy − μ du/dy| / τ_w = {:.2e}",
        err / scale
    );
    assert!(
        err / scale < 1e-6,
        "σ'_xy max error {:.3e} of the wall value (analytic μ du/dy)",
        err / scale
    );
}

#[test]
fn couette_profile_is_linear_to_round_off() {
    let (ny, u_wall) = (17, 0.01);
    for tau in [0.6, 1.0, 3.0] {
        let lat = Lattice::channel(3, ny, true);
        let mut s = Solver::new(lat, Bgk::new(tau).unwrap(), NoForce).unwrap();
        s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
            .unwrap();
        s.add_boundary(Box::new(ZouHeWall::new(
            Edge::North,
            Vec2::new(u_wall, 0.0),
        )))
        .unwrap();
        let h = (ny - 1) as f64;
        let nu = (tau - 0.5) / 3.0;
        s.run((30.0 * h * h / (nu * 9.87)) as u64).unwrap();
        s.compute_macroscopic();
        let mut err: f64 = 0.0;
        for j in 0..ny {
            let u = s.velocity()[lat.index(1, j)];
            err = err.max((u.x - u_wall * j as f64 / h).abs()).max(u.y.abs());
        }
        eprintln!("Couette τ={tau}: relative L∞ error {:.2e}", err / u_wall);
        assert!(
            err / u_wall < 1e-10,
            "Couette τ={tau}: relative L∞ error {:.3e} ≥ 1e-10 (linear profile)",
            err / u_wall
        );
    }
}
