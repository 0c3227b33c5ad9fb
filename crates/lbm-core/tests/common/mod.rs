//! Shared helpers for the validation tests (not a test target itself).
#![allow(dead_code, missing_docs)]

use lbm_core::boundary::{BounceBack, Edge, ZouHeWall};
use lbm_core::{Collision, Guo, Lattice, Solver, Vec2};

/// Force-driven plane Poiseuille in a channel periodic in x, run to steady state; returns the
/// relative L∞ error of u_x against the analytic parabola (walls at `y0`, `y1`).
pub fn force_driven_poiseuille<C: Collision>(
    collision: C,
    ny: usize,
    on_node: bool,
    u_max: f64,
) -> f64 {
    let lat = Lattice::channel(2, ny, true);
    let mut s = Solver::new(lat, collision, Guo).unwrap();
    // The figures are of the unperturbed flow: at τ = 0.55 BGK with Zou–He walls is below the refusal
    // bound lbm_core::boundary::BGK_ZOU_HE_TAU_MIN (a perturbation would grow), but this start-up from rest
    // stays on the Poiseuille solution to round-off.
    s.set_boundary_stability_check(false);
    if on_node {
        s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
            .unwrap();
        s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
            .unwrap();
    } else {
        s.add_boundary(Box::new(BounceBack::no_slip(Edge::South)))
            .unwrap();
        s.add_boundary(Box::new(BounceBack::no_slip(Edge::North)))
            .unwrap();
    }
    let (y0, y1) = if on_node {
        (0.0, (ny - 1) as f64)
    } else {
        (-0.5, ny as f64 - 0.5)
    };
    let h = y1 - y0;
    let nu = collision.viscosity();
    let fx = 8.0 * nu * u_max / (h * h);
    s.body_force_mut().fill(Vec2::new(fx, 0.0));
    // Slowest mode decays as exp(−ν π² t / H²); run until it is below 1e-13.
    // Non-hydrodynamic modes relax at ω⁺ = 1/τ: also wait 400τ steps for them (mixed modes decay slower than ω⁺).
    let steps = (30.0 * h * h / (nu * std::f64::consts::PI.powi(2))).ceil() as u64
        + (400.0 * collision.tau()) as u64
        + 200;
    s.run(steps).unwrap();
    s.compute_macroscopic();
    let mut err: f64 = 0.0;
    for j in 0..ny {
        let y = j as f64;
        let exact = 4.0 * u_max * (y - y0) * (y1 - y) / (h * h);
        let got = s.velocity()[lat.index(0, j)];
        err = err.max((got.x - exact).abs()).max(got.y.abs());
    }
    err / u_max
}
