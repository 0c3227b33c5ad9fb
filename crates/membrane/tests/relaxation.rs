//! Relaxation without fluid (docs/model.md §9.4): with u = 0 the study's update is a damped (overdamped,
//! first-order) relaxation x ← x + (Δt²/2m) F, so a deformed cell must return to its stress-free shape, and
//! with k_a = 1 the area must stay close to A₀ while the cell is held deformed.
//!
//! Shape is compared up to rigid motion: edge lengths against l₀, turning angles against θ₀, area against A₀,
//! Taylor deformation against 0.

mod common;

use common::*;
use membrane::{
    AreaPenalty, ExactBending, IntegratorParams, Membrane, Mesh, Pt2, StabilityPolicy, Stretching,
    Vec2, diagnostics,
};

struct ShapeError {
    edge: f64,
    angle: f64,
    area: f64,
    taylor: f64,
}

fn shape_error(m: &Membrane) -> ShapeError {
    let x = m.positions();
    let n = x.len();
    let mesh = m.mesh();
    let mut edge: f64 = 0.0;
    let mut angle: f64 = 0.0;
    for i in 0..n {
        let l = (x[(i + 1) % n] - x[i]).norm();
        edge = edge.max((l / mesh.rest_lengths()[i] - 1.0).abs());
        let e1 = x[i] - x[(i + n - 1) % n];
        let e2 = x[(i + 1) % n] - x[i];
        let th = (e1.x * e2.y - e1.y * e2.x).atan2(e1.dot(&e2));
        angle = angle.max((th - mesh.rest_angles()[i]).abs());
    }
    let area = (diagnostics::area(x) / mesh.rest_area() - 1.0).abs();
    let (taylor, _) = diagnostics::taylor_deformation_and_inclination(x);
    ShapeError {
        edge,
        angle,
        area,
        taylor,
    }
}

fn cell(k_b: Option<f64>) -> Membrane {
    // Radius 10 Δx, 63 vertices (spacing ≈ 1 Δx), ρ = 1, k_s = 0.01, k_a = 1, p_ref = 1/3.
    let mesh = Mesh::from_reference(ngon(63, 10.0, 0.0)).unwrap();
    let mut m = Membrane::new(mesh, 1.0, IntegratorParams::default())
        .unwrap()
        .with_model(Stretching::new(0.01).unwrap())
        .unwrap()
        .with_model(AreaPenalty::default())
        .unwrap();
    if let Some(k) = k_b {
        m.add_model(ExactBending::new(k).unwrap()).unwrap();
    }
    m
}

fn relax(m: &mut Membrane, steps: usize) -> f64 {
    let u = vec![Vec2::zeros(); m.len()];
    let mut worst_area: f64 = 0.0;
    for _ in 0..steps {
        m.step(&u).unwrap();
        worst_area =
            worst_area.max((diagnostics::area(m.positions()) / m.mesh().rest_area() - 1.0).abs());
    }
    worst_area
}

#[test]
fn stretched_circle_returns_to_rest_shape() {
    // Uniform 20% dilation, no bending (the study's cells have k_b = 0).
    let mut m = cell(None);
    let x: Vec<Pt2> = m
        .positions()
        .iter()
        .map(|p| Pt2::from(p.coords * 1.2))
        .collect();
    m.set_positions(&x).unwrap();
    relax(&mut m, 4000);
    let e = shape_error(&m);
    eprintln!(
        "stretched: edge {:e}, angle {:e}, area {:e}, D {:e}",
        e.edge, e.angle, e.area, e.taylor
    );
    assert!(
        e.edge < 1e-6,
        "edge-length error {:e} after relaxation (tolerance 1e-6)",
        e.edge
    );
    assert!(
        e.area < 1e-6,
        "area error {:e} after relaxation (tolerance 1e-6)",
        e.area
    );
    assert!(
        e.taylor < 1e-6,
        "Taylor deformation {:e} after relaxation (tolerance 1e-6)",
        e.taylor
    );
    assert!(
        m.diagnostics().stretch_ratio.abs() < 1e-6,
        "delta p back to 0"
    );
}

/// A small, well-conditioned cell for the shape-mode tests: 24 vertices on radius 4 (spacing ≈ 1.05 Δx),
/// k_s = 0.05, k_a = 1, p_ref = 1/3, exact bending k_b = 0.05, density 0.25 (S ≈ 0.5). Gradient relaxation
/// damps a mode of stiffness λ at rate Δt²λ/(2m) per step, so long-wave modes of a large, light-stiffness cell
/// (ρ = 1, k_s = 0.01, 63 vertices) take ~10⁵ steps without fluid; this cell relaxes in ~10⁴.
fn small_cell() -> Membrane {
    let mesh = Mesh::from_reference(ngon(24, 4.0, 0.0)).unwrap();
    Membrane::new(mesh, 0.25, IntegratorParams::default())
        .unwrap()
        .with_model(Stretching::new(0.05).unwrap())
        .unwrap()
        .with_model(AreaPenalty::default())
        .unwrap()
        .with_model(ExactBending::new(0.05).unwrap())
        .unwrap()
}

#[test]
fn sheared_circle_returns_to_rest_shape_with_area_held() {
    // Simple shear x += 0.3 y (area-preserving). With k_b = 0 the elliptic mode has no linear restoring force
    // at fixed edge lengths and area (n − 4 soft modes [derived]: 2n − 3 rigid − n lengths − 1 area), so this
    // test uses exact bending.
    let mut m = small_cell();
    let s = m.stability().stability_number;
    assert!(s > 0.3 && s < 1.0, "S = {s}, intended ~0.5");
    let x: Vec<Pt2> = m
        .positions()
        .iter()
        .map(|p| Pt2::new(p.x + 0.3 * p.y, p.y))
        .collect();
    m.set_positions(&x).unwrap();
    let d0 = diagnostics::taylor_deformation_and_inclination(m.positions()).0;
    let worst_area = relax(&mut m, 12_000);
    let e = shape_error(&m);
    eprintln!(
        "sheared: D0 {d0:e}; edge {:e}, angle {:e}, area {:e}, D {:e}; worst area {worst_area:e}",
        e.edge, e.angle, e.area, e.taylor
    );
    assert!(d0 > 0.1, "initial shear gives D = {d0}");
    assert!(
        e.edge < 1e-5 && e.angle < 1e-5,
        "edge {:e} / angle {:e} errors after relaxation (tolerance 1e-5)",
        e.edge,
        e.angle
    );
    assert!(
        e.taylor < 1e-5,
        "Taylor deformation {:e} after relaxation (tolerance 1e-5)",
        e.taylor
    );
    // Area stays within 0.1% throughout (k_a = 1 "conserves the enclosed area", docs/model.md §9.4).
    assert!(
        worst_area < 1e-3,
        "area deviation up to {worst_area:e} while relaxing (tolerance 1e-3)"
    );
}

/// Equilibrium radius of a regular n-gon (rest radius r0) under an outward radial force f per vertex, with
/// stretching k and area penalty k_a p_ref. Radial balance at a vertex [derived]:
/// f + k_a p_ref (1 − A/A₀) R sin(2π/n) = 2 k (2R sin(π/n) − l₀) sin(π/n), A = ½ n R² sin(2π/n).
fn inflated_radius(n: usize, r0: f64, k: f64, kp: f64, f: f64) -> f64 {
    let nf = n as f64;
    let (s1, s2) = (
        (std::f64::consts::PI / nf).sin(),
        (std::f64::consts::TAU / nf).sin(),
    );
    let l0 = 2.0 * r0 * s1;
    let a0 = 0.5 * nf * r0 * r0 * s2;
    let g = |r: f64| {
        2.0 * k * (2.0 * r * s1 - l0) * s1 - f - kp * (1.0 - 0.5 * nf * r * r * s2 / a0) * r * s2
    };
    let (mut lo, mut hi) = (r0, 2.0 * r0);
    assert!(g(lo) < 0.0 && g(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

#[test]
fn inflated_polygon_matches_analytic_equilibrium() {
    let n = 63;
    let f = 0.01;
    let mut m = cell(None);
    let dirs: Vec<Vec2> = m.positions().iter().map(|p| p.coords.normalize()).collect();
    let u = vec![Vec2::zeros(); n];
    for _ in 0..6000 {
        for (e, d) in m.external_forces_mut().iter_mut().zip(&dirs) {
            *e += d * f;
        }
        m.step(&u).unwrap();
    }
    let r_num = m.positions().iter().map(|p| p.coords.norm()).sum::<f64>() / n as f64;
    let r_exact = inflated_radius(n, 10.0, 0.01, 1.0 / 3.0, f);
    let area_dev = diagnostics::area(m.positions()) / m.mesh().rest_area() - 1.0;
    eprintln!("inflated: R = {r_num:.10} vs analytic {r_exact:.10}; area deviation {area_dev:e}");
    assert!(
        (r_num - r_exact).abs() < 1e-9 * r_exact,
        "equilibrium radius {r_num} vs analytic {r_exact} (1e-9)"
    );
}

#[test]
fn pulled_cell_keeps_its_area_within_the_laplace_estimate() {
    // Two opposite point loads ±F along x (vertices 0 and 12 of the 24-gon), held until steady. Laplace: the
    // pressure jump k_a p_ref (1 − A/A₀) balances a tension ~F/2 over curvature 1/R, so |1 − A/A₀| ~ F/(2R k_a
    // p_ref) [derived]; the documented tolerance is twice that, F/(R k_a p_ref).
    let mut m = small_cell();
    assert_eq!(m.integrator().policy, StabilityPolicy::Reject);
    let load = 0.01;
    let u = vec![Vec2::zeros(); 24];
    let mut worst: f64 = 0.0;
    for _ in 0..12_000 {
        m.external_forces_mut()[0] += Vec2::new(load, 0.0);
        m.external_forces_mut()[12] -= Vec2::new(load, 0.0);
        m.step(&u).unwrap();
        worst = worst.max((diagnostics::area(m.positions()) / m.mesh().rest_area() - 1.0).abs());
    }
    let d = m.diagnostics();
    let speed = m.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max);
    let tol = load / (4.0 * 1.0 / 3.0);
    eprintln!(
        "pulled: D = {:.5}, delta p = {:.5e}, worst |dA/A0| = {worst:e} (tol {tol:e}), max speed {speed:e}",
        d.taylor_deformation, d.stretch_ratio
    );
    assert!(
        d.taylor_deformation > 0.02,
        "the load must deform the cell (D = {})",
        d.taylor_deformation
    );
    assert!(
        speed < 1e-7,
        "steady state reached (max vertex speed {speed:e})"
    );
    assert!(
        worst < tol,
        "area deviation {worst:e} while deformed exceeds F/(R k_a p_ref) = {tol:e}"
    );
}

/// A user model: uniform internal pressure p, E = −p A, F_i = p ∂A/∂x_i (exercises `add_custom_model`).
#[derive(Debug)]
struct Pressure(f64);

impl membrane::ForceModel for Pressure {
    fn name(&self) -> &'static str {
        "pressure"
    }
    fn energy(&self, _mesh: &Mesh, x: &[Pt2]) -> f64 {
        -self.0 * diagnostics::area(x)
    }
    fn accumulate_forces(&self, _mesh: &Mesh, x: &[Pt2], f: &mut [Vec2]) {
        let n = x.len();
        for i in 0..n {
            let d = x[(i + 1) % n] - x[(i + n - 1) % n];
            f[i] += Vec2::new(d.y, -d.x) * (0.5 * self.0);
        }
    }
    fn is_exact_gradient(&self) -> bool {
        true
    }
    fn stiffness_bound(&self, _mesh: &Mesh) -> f64 {
        self.0 // ‖p ∇²A‖ ≤ p
    }
}

fn pressurised_radius(n: usize, convention: membrane::StiffnessConvention) -> f64 {
    let r0 = 8.0;
    let mesh = Mesh::from_reference(ngon(n, r0, 0.0)).unwrap();
    let mut m = Membrane::new(mesh, 0.05, IntegratorParams::default())
        .unwrap()
        .with_model(Stretching::with_convention(0.05, convention).unwrap())
        .unwrap()
        .with_model(AreaPenalty::new(1.0, 0.01).unwrap())
        .unwrap();
    m.add_custom_model(Box::new(Pressure(2e-3))).unwrap();
    relax(&mut m, 6000);
    let speed = m.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max);
    assert!(
        speed < 1e-10,
        "n = {n}: not at equilibrium (speed {speed:e})"
    );
    m.positions().iter().map(|p| p.coords.norm()).sum::<f64>() / n as f64
}

#[test]
fn tension_modulus_convention_converges_under_marker_refinement() {
    // Continuum equilibrium of a pressurised ring with tension T = K_s (R/R₀ − 1) [derived, Laplace]:
    // K_s (R/R₀ − 1) = (p + k_a p_ref (1 − R²/R₀²)) R. The polygon adds a factor cos(π/n) on the right, so
    // with k_e = K_s/l₀ (TensionModulus) R_n → R_cont with error O(1/n²); with the literal k_s the
    // effective modulus k_s l₀ falls as 1/n and R_n does not converge.
    use membrane::StiffnessConvention::{Literal, TensionModulus};
    let (r0, ks, kp, p) = (8.0, 0.05, 0.01, 2e-3);
    let g = |r: f64| ks * (r / r0 - 1.0) - (p + kp * (1.0 - r * r / (r0 * r0))) * r;
    let (mut lo, mut hi) = (r0, 2.0 * r0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    let r_cont = 0.5 * (lo + hi);
    let mut errors = Vec::new();
    for n in [24usize, 48, 96] {
        let r = pressurised_radius(n, TensionModulus);
        let rel = (r - r_cont).abs() / (r_cont - r0);
        eprintln!(
            "TensionModulus n = {n}: R = {r:.8}, continuum {r_cont:.8}, relative deflection error {rel:e}"
        );
        assert!(
            rel < 1.5 / (n * n) as f64,
            "n = {n}: deflection error {rel:e} > 1.5/n^2 (polygon factor cos(pi/n))"
        );
        errors.push(rel);
    }
    let order = (errors[0] / errors[2]).log2() / 2.0;
    assert!(
        (order - 2.0).abs() < 0.2,
        "observed convergence order {order:.3}, expected 2"
    );
    let (a, b) = (
        pressurised_radius(24, Literal),
        pressurised_radius(96, Literal),
    );
    eprintln!("Literal: R(24) = {a:.6}, R(96) = {b:.6}");
    assert!(
        (a - b).abs() > 0.1 * (a - r0),
        "literal k_s: R(24) = {a}, R(96) = {b} should differ (no convergence)"
    );
}
