//! A disk settling under gravity against a linear drag, and spun up by a torque against a linear
//! rotational drag: the BDF2 update against the analytic exponential approach to terminal speed.
//!
//! Loads (per unit depth): F = m g − c v (weight and a Stokes-like drag, c [mass/time]) and
//! T = T₀ − c_r ω. From rest the analytic solutions are v(t) = v_t (1 − e^(−t c/m)), v_t = m g/c, and
//! ω(t) = ω_t (1 − e^(−t c_r/I)), ω_t = T₀/c_r, with the exact disk mass m = ρπR² and inertia I = ½mR².
//! The loads are evaluated from the current state each step (explicitly, as a coupled solver does), so
//! the error is the scheme's: first-order start-up plus second order, small for Δt c/m ≪ 1.
//!
//! Run: `cargo run --release --example settling_disk` (in crates/rigid-body).

use rigid_body::{Pt2, RigidBody2, RigidBodyError, Shape2, Vec2};

fn main() -> Result<(), RigidBodyError> {
    let (radius, rho, g) = (5.0, 1.1, 1e-4);
    let mut disk = RigidBody2::builder(Shape2::disk(radius)?)
        .density(rho)
        .centroid(Pt2::new(50.0, 50.0))
        .spacing(1.0)
        .build()?;
    let (m, inertia) = (disk.mass(), disk.inertia());
    let pi = std::f64::consts::PI;
    println!(
        "m = {m:.4} (ρπR² = {:.4}), I = {inertia:.4} (½mR² = {:.4})",
        rho * pi * radius * radius,
        0.5 * m * radius * radius
    );
    // Relaxation times m/c = I/c_r = 200 steps.
    let (dt, c, c_r, t0) = (1.0, m / 200.0, inertia / 200.0, 1e-3);
    let (v_t, w_t) = (m * g / c, t0 / c_r);
    println!("terminal speed m g/c = {v_t:.5e}, terminal spin T₀/c_r = {w_t:.5e}");
    println!("| t | v/v_t | analytic | ω/ω_t | analytic |");
    println!("|---|---|---|---|---|");
    let mut worst: f64 = 0.0;
    for k in 1..=1000u32 {
        let v = disk.velocity();
        disk.add_force(Vec2::new(0.0, -m * g) - c * v)?;
        disk.add_torque(t0 - c_r * disk.omega())?;
        disk.integrate(dt)?;
        let t = k as f64 * dt;
        let (vn, wn) = (-disk.velocity().y / v_t, disk.omega() / w_t);
        let (va, wa) = (1.0 - (-t * c / m).exp(), 1.0 - (-t * c_r / inertia).exp());
        worst = worst.max((vn - va).abs()).max((wn - wa).abs());
        if k % 200 == 0 {
            println!("| {t} | {vn:.5} | {va:.5} | {wn:.5} | {wa:.5} |");
        }
    }
    println!(
        "largest deviation from the analytic curves: {worst:.1e} of the terminal values (Δt c/m = {:.3})",
        dt * c / m
    );
    assert!(
        worst < 1e-2,
        "BDF2 off the analytic settling by {worst:.2e} (> 1 %)"
    );
    Ok(())
}
