//! A stretched circular membrane relaxing back to its rest shape, against the analytic decay of its
//! breathing mode.
//!
//! A regular n-gon of rest radius R with edge springs only ([`Stretching`], k_e per edge) is inflated
//! uniformly to R(1 + ε) and stepped with zero fluid velocity. Every vertex then feels the radial force
//! F_r = −4 k_e sin²(π/n) δ (δ = r − R: two edges of tension k_e · 2 sin(π/n) δ, each with radial
//! component sin(π/n)), and the study's update x ← x + uΔt + ½(F/m_v)Δt² with u = 0 shrinks δ by the
//! factor g = 1 − 2 k_e sin²(π/n) Δt²/m_v per step, m_v = ρA₀/n. The shape stays a regular polygon, so
//! the radius must return to R (the rest shape) as δ₀ gᵏ, exactly: the edge length 2r sin(π/n) is linear
//! in r.
//!
//! Run: `cargo run --release --example breathing_mode` (in crates/membrane).

use membrane::{IntegratorParams, Membrane, Mesh, Pt2, Stretching, Vec2, shapes};

fn main() -> Result<(), membrane::MembraneError> {
    let (n, r0, eps, rho) = (32, 10.0, 0.05, 1.0);
    let centre = Pt2::new(0.0, 0.0);
    let mesh = Mesh::from_reference(shapes::circle_n(centre, r0, n)?)?;
    let m_v = rho * mesh.rest_area() / n as f64;
    // Spring constant for a decay factor g = 0.99 per step (far inside the explicit limit).
    let s2 = (std::f64::consts::PI / n as f64).sin().powi(2);
    let k_e = 0.01 * m_v / (2.0 * s2);
    let mut cell =
        Membrane::new(mesh, rho, IntegratorParams::default())?.with_model(Stretching::new(k_e)?)?;
    println!(
        "n = {n}, R = {r0}, k_e = {k_e:.4e}, m_v = {m_v:.4}, stability number S = {:.3}",
        cell.stability().stability_number
    );
    let inflated = shapes::circle_n(centre, r0 * (1.0 + eps), n)?;
    cell.set_positions(&inflated)?;

    let g = 1.0 - 2.0 * k_e * s2 / m_v;
    let u = vec![Vec2::zeros(); n];
    let radius =
        |c: &Membrane| c.positions().iter().map(|p| p.coords.norm()).sum::<f64>() / n as f64;
    println!("| step | r − R (measured) | δ₀ gᵏ (analytic) | relative difference |");
    println!("|---|---|---|---|");
    let mut worst: f64 = 0.0;
    for k in 1..=1000u32 {
        cell.step(&u)?;
        let got = radius(&cell) - r0;
        let want = r0 * eps * g.powi(k as i32);
        if want.abs() > 1e-9 * r0 {
            worst = worst.max((got / want - 1.0).abs());
        }
        if k % 200 == 0 {
            println!(
                "| {k} | {got:.6e} | {want:.6e} | {:.1e} |",
                got / want - 1.0
            );
        }
    }
    let final_err = (radius(&cell) - r0).abs() / r0;
    println!(
        "rest radius recovered to {final_err:.1e} of R after 1000 steps; largest relative deviation from \
         the analytic decay {worst:.1e} (the edge length is linear in r for a regular polygon, so the decay \
         is exact up to round-off)"
    );
    assert!(
        worst < 1e-8,
        "decay differs from δ₀gᵏ by {worst:.2e} (> 1e-8)"
    );
    Ok(())
}
