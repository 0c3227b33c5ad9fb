//! Free motion under analytic loads: trajectories, spin and the measured order of accuracy of the schemes
//! (docs/model.md §6.3). References are closed-form solutions of `m v̇ = F`, `I ω̇ = M`.

use rigid_body::{Integrator, LoadExtrapolation, Pt2, RigidBody2, Shape2, StepScheme, Vec2};

fn disk_body(integrator: Integrator, extrapolation: LoadExtrapolation) -> RigidBody2 {
    RigidBody2::builder(Shape2::disk(2.0).unwrap())
        .density(1.1)
        .centroid(Pt2::new(1.0, -2.0))
        .velocity(Vec2::new(0.3, -0.1))
        .omega(0.05)
        .spacing(0.5)
        .integrator(integrator)
        .load_extrapolation(extrapolation)
        .build()
        .unwrap()
}

/// Observed orders between consecutive step halvings.
fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

const STEPS: [usize; 4] = [25, 50, 100, 200];

/// Error at T = 10 under a constant force and torque; returns (centroid error, angle error, marker error,
/// velocity error, spin error).
fn constant_load_errors(integrator: Integrator, n: usize) -> [f64; 5] {
    let mut b = disk_body(integrator, LoadExtrapolation::None);
    let (m, i) = (b.mass(), b.inertia());
    let f = Vec2::new(0.02, 0.01) * m;
    let torque = 0.003 * i;
    let t_end = 10.0;
    let dt = t_end / n as f64;
    let (c0, v0, th0, w0) = (b.centroid(), b.velocity(), b.angle(), b.omega());
    let r0 = b.marker_positions()[0] - c0;
    for _ in 0..n {
        b.add_force(f).unwrap();
        b.add_torque(torque).unwrap();
        b.integrate(dt).unwrap();
    }
    let t = b.time();
    assert!((t - t_end).abs() < 1e-12);
    let a = f / m;
    let alpha = torque / i;
    let c_exact = c0 + v0 * t + 0.5 * a * t * t;
    let th_exact = th0 + w0 * t + 0.5 * alpha * t * t;
    let v_exact = v0 + a * t;
    let w_exact = w0 + alpha * t;
    let rot = nalgebra::Rotation2::new(th_exact - th0);
    let marker_exact = c_exact + rot * r0;
    [
        (b.centroid() - c_exact).norm(),
        (b.angle() - th_exact).abs(),
        (b.marker_positions()[0] - marker_exact).norm(),
        (b.velocity() - v_exact).norm(),
        (b.omega() - w_exact).abs(),
    ]
}

#[test]
fn constant_force_and_torque_bdf2_is_second_order() {
    let errs: Vec<[f64; 5]> = STEPS
        .iter()
        .map(|&n| constant_load_errors(Integrator::Bdf2, n))
        .collect();
    for e in &errs {
        // Velocity and spin are exact for constant loads (BDF2 is exact on linear functions).
        assert!(
            e[3] < 1e-12,
            "BDF2 velocity error {} not exact (constant force)",
            e[3]
        );
        assert!(
            e[4] < 1e-12,
            "BDF2 spin error {} not exact (constant torque)",
            e[4]
        );
    }
    for (k, name) in [(0, "centroid"), (1, "angle"), (2, "marker")] {
        let series: Vec<f64> = errs.iter().map(|e| e[k]).collect();
        let p = orders(&series);
        println!("BDF2 constant load {name} errors {series:?} orders {p:?}");
        for o in &p {
            assert!(
                (o - 2.0).abs() < 0.1,
                "BDF2 {name} observed order {o} not 2 ± 0.1 (errors {series:?}; analytic x = x0 + v0 t + a t²/2)"
            );
        }
    }
    // The only error source is the BDF1 start-up: e_∞ = (3/4) a Δt² (derived: e^{n+1} = (4e^n − e^{n−1})/3,
    // e^1 = a Δt²/2). Check the constant, not just the slope.
    let dt = 10.0 / STEPS[3] as f64;
    let a = Vec2::new(0.02, 0.01).norm();
    let predicted = 0.75 * a * dt * dt;
    let e = errs[3][0];
    assert!(
        (e / predicted - 1.0).abs() < 1e-3,
        "BDF2 centroid error {e} differs from the start-up prediction 3aΔt²/4 = {predicted}"
    );
}

#[test]
fn constant_force_and_torque_symplectic_euler_is_first_order() {
    let errs: Vec<[f64; 5]> = STEPS
        .iter()
        .map(|&n| constant_load_errors(Integrator::SymplecticEuler, n))
        .collect();
    for (k, name) in [(0, "centroid"), (1, "angle"), (2, "marker")] {
        let series: Vec<f64> = errs.iter().map(|e| e[k]).collect();
        let p = orders(&series);
        println!("Euler constant load {name} errors {series:?} orders {p:?}");
        for o in &p {
            assert!(
                (o - 1.0).abs() < 0.1,
                "symplectic Euler {name} observed order {o} not 1 ± 0.1 (errors {series:?})"
            );
        }
    }
    // Centroid error is exactly a Δt T / 2 (derived: x^n = x0 + nΔt v0 + a Δt² n(n+1)/2).
    let dt = 10.0 / STEPS[0] as f64;
    let predicted = 0.5 * Vec2::new(0.02, 0.01).norm() * dt * 10.0;
    assert!(
        (errs[0][0] / predicted - 1.0).abs() < 1e-9,
        "Euler centroid error {} differs from a Δt T/2 = {predicted}",
        errs[0][0]
    );
}

/// Time-dependent load known at the new time level: F(t) = F0 cos(Ωt) applied as the study's u̇(t).
fn new_level_load_error(integrator: Integrator, n: usize) -> f64 {
    let mut b = disk_body(integrator, LoadExtrapolation::None);
    let m = b.mass();
    let (c0, v0) = (b.centroid(), b.velocity());
    let f0 = Vec2::new(0.05, -0.02) * m;
    let w = 0.7;
    let t_end = 10.0;
    let dt = t_end / n as f64;
    for k in 0..n {
        let t_new = (k + 1) as f64 * dt;
        b.add_force(f0 * (w * t_new).cos()).unwrap();
        b.integrate(dt).unwrap();
    }
    let t = t_end;
    let exact = c0 + v0 * t + f0 / (m * w * w) * (1.0 - (w * t).cos());
    (b.centroid() - exact).norm()
}

#[test]
fn time_varying_new_level_load_bdf2_is_second_order() {
    let errs: Vec<f64> = [200, 400, 800, 1600]
        .iter()
        .map(|&n| new_level_load_error(Integrator::Bdf2, n))
        .collect();
    let p = orders(&errs);
    println!("BDF2 new-level harmonic load errors {errs:?} orders {p:?}");
    for o in &p {
        assert!(
            (o - 2.0).abs() < 0.15,
            "BDF2 with new-level load: observed order {o} not 2 ± 0.15 (errors {errs:?}; analytic forced motion)"
        );
    }
}

/// Spring to the origin, F = −k x evaluated from the current (old-level) state: harmonic oscillator.
fn oscillator_error(integrator: Integrator, extrapolation: LoadExtrapolation, n: usize) -> f64 {
    let mut b = RigidBody2::builder(Shape2::rectangle(2.0, 1.0).unwrap())
        .density(1.1)
        .centroid(Pt2::new(1.0, 0.0))
        .integrator(integrator)
        .load_extrapolation(extrapolation)
        .build()
        .unwrap();
    let m = b.mass();
    let w = 0.5; // natural angular frequency
    let k = m * w * w;
    let t_end = 12.0;
    let dt = t_end / n as f64;
    for _ in 0..n {
        let x = b.centroid().coords;
        b.add_force(-k * x).unwrap();
        b.integrate(dt).unwrap();
    }
    (b.centroid().x - (w * t_end).cos()).abs()
}

#[test]
fn old_level_load_needs_extrapolation_for_second_order() {
    let cases = [
        (
            Integrator::Bdf2,
            LoadExtrapolation::Linear,
            2.0,
            "BDF2 + linear extrapolation",
        ),
        (
            Integrator::Bdf2,
            LoadExtrapolation::None,
            1.0,
            "BDF2, load as new-level (study eq. 19)",
        ),
        (
            Integrator::SymplecticEuler,
            LoadExtrapolation::None,
            1.0,
            "symplectic Euler",
        ),
    ];
    let steps = [400, 800, 1600, 3200];
    for (integ, ext, expected, name) in cases {
        let errs: Vec<f64> = steps
            .iter()
            .map(|&n| oscillator_error(integ, ext, n))
            .collect();
        let p = orders(&errs);
        println!("oscillator {name}: errors {errs:?} orders {p:?}");
        for o in &p {
            assert!(
                (o - expected).abs() < 0.15,
                "{name}: observed order {o} not {expected} ± 0.15 on x'' = −ω²x (errors {errs:?}, analytic cos ωt)"
            );
        }
    }
}

#[test]
fn start_up_is_bdf1_then_bdf2() {
    let mut b = disk_body(Integrator::Bdf2, LoadExtrapolation::None);
    assert_eq!(b.integrate(0.1).unwrap().scheme, StepScheme::Bdf1Startup);
    assert_eq!(b.integrate(0.1).unwrap().scheme, StepScheme::Bdf2);
    assert_eq!(b.integrate(0.1).unwrap().scheme, StepScheme::Bdf2);
    // A change of step restarts with BDF1 (constant-step BDF2).
    assert_eq!(b.integrate(0.05).unwrap().scheme, StepScheme::Bdf1Startup);
    assert_eq!(b.integrate(0.05).unwrap().scheme, StepScheme::Bdf2);
    b.set_state(Pt2::new(0.0, 0.0), 0.0, Vec2::zeros(), 0.0)
        .unwrap();
    assert_eq!(b.integrate(0.05).unwrap().scheme, StepScheme::Bdf1Startup);
    b.reset_history();
    assert_eq!(b.integrate(0.05).unwrap().scheme, StepScheme::Bdf1Startup);
}

#[test]
fn unloaded_body_moves_uniformly() {
    for integ in [Integrator::Bdf2, Integrator::SymplecticEuler] {
        let mut b = disk_body(integ, LoadExtrapolation::Linear);
        let (c0, v0, th0, w0) = (b.centroid(), b.velocity(), b.angle(), b.omega());
        for _ in 0..1000 {
            b.integrate(0.5).unwrap();
        }
        let t = b.time();
        let ec = (b.centroid() - (c0 + v0 * t)).norm();
        let eth = (b.angle() - (th0 + w0 * t)).abs();
        let scale = b.centroid().coords.norm();
        assert!(
            ec < 1e-13 * scale * 1000.0 && eth < 1e-13 * 1000.0 * b.angle().abs().max(1.0),
            "{integ:?}: uniform motion drift {ec}, {eth} beyond round-off (exact for a = 0)"
        );
    }
}
