//! Lid-driven cavity at Re = 100: writes the centre-line velocity profiles to CSV.
//!
//! `cargo run --release --example lid_driven_cavity [N] [OUT.csv]` (in crates/lbm-core)
//!
//! A square cavity of N × N nodes (default 129) with Zou–He walls on all four sides, the north
//! one moving at U = 0.1 (lattice units), TRT collision with τ chosen so that Re = U (N − 1)/ν =
//! 100. The steady state is written as two blocks of CSV: u_x/U along the vertical centre line
//! (x = ½) and u_y/U along the horizontal one (y = ½), with coordinates scaled to [0, 1], next to
//! the reference values of Ghia, Ghia & Shin (1982, J. Comput. Phys. 48:387, Table I/II, Re = 100)
//! at the points they tabulate.

use lbm_core::boundary::{Edge, ZouHeWall};
use lbm_core::{Lattice, NoForce, Solver, Trt, Vec2};
use std::io::Write;

/// Ghia et al. (1982) Re = 100: (y, u) on the vertical centre line.
const GHIA_U: [(f64, f64); 17] = [
    (1.0, 1.0),
    (0.9766, 0.84123),
    (0.9688, 0.78871),
    (0.9609, 0.73722),
    (0.9531, 0.68717),
    (0.8516, 0.23151),
    (0.7344, 0.00332),
    (0.6172, -0.13641),
    (0.5, -0.20581),
    (0.4531, -0.21090),
    (0.2813, -0.15662),
    (0.1719, -0.10150),
    (0.1016, -0.06434),
    (0.0703, -0.04775),
    (0.0625, -0.04192),
    (0.0547, -0.03717),
    (0.0, 0.0),
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map(|a| a.parse()).transpose()?.unwrap_or(129);
    let out = args
        .next()
        .unwrap_or_else(|| "lid_driven_cavity.csv".into());
    let (re, u_lid) = (100.0, 0.1);
    let nu = u_lid * (n - 1) as f64 / re;
    let tau = 3.0 * nu + 0.5;
    let lat = Lattice {
        nx: n,
        ny: n,
        periodic_x: false,
        periodic_y: false,
    };
    let mut s = Solver::new(lat, Trt::with_tau(tau)?, NoForce)?;
    s.add_boundary(Box::new(ZouHeWall::new(Edge::North, Vec2::new(u_lid, 0.0))))?;
    for e in [Edge::South, Edge::West, Edge::East] {
        s.add_boundary(Box::new(ZouHeWall::no_slip(e)))?;
    }
    // Run to steady state: stop when the centre-line profile changes by < 1e-7 U per 1000 steps.
    let mid = n / 2;
    let profile = |s: &Solver<Trt, NoForce>| {
        (0..n)
            .map(|j| s.velocity()[lat.index(mid, j)].x)
            .collect::<Vec<_>>()
    };
    let mut last = vec![0.0; n];
    for k in 0..1000 {
        s.run(1000)?;
        s.compute_macroscopic();
        let p = profile(&s);
        let change = p
            .iter()
            .zip(&last)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / u_lid;
        last = p;
        if change < 1e-7 {
            eprintln!("steady after {} steps (τ = {tau:.4})", (k + 1) * 1000);
            break;
        }
    }
    let mut w = std::io::BufWriter::new(std::fs::File::create(&out)?);
    writeln!(
        w,
        "# lid-driven cavity, Re = 100, N = {n}, TRT tau = {tau:.5}; reference: Ghia, Ghia & Shin 1982"
    )?;
    writeln!(w, "line,coordinate,velocity_over_U")?;
    for j in 0..n {
        writeln!(
            w,
            "vertical_u,{:.6},{:.6}",
            j as f64 / (n - 1) as f64,
            s.velocity()[lat.index(mid, j)].x / u_lid
        )?;
    }
    for i in 0..n {
        writeln!(
            w,
            "horizontal_v,{:.6},{:.6}",
            i as f64 / (n - 1) as f64,
            s.velocity()[lat.index(i, mid)].y / u_lid
        )?;
    }
    // Compare with Ghia's points (linear interpolation of our profile).
    let mut worst: f64 = 0.0;
    for (y, u_ref) in GHIA_U {
        let pos = y * (n - 1) as f64;
        let j0 = (pos.floor() as usize).min(n - 2);
        let t = pos - j0 as f64;
        let u = ((1.0 - t) * s.velocity()[lat.index(mid, j0)].x
            + t * s.velocity()[lat.index(mid, j0 + 1)].x)
            / u_lid;
        writeln!(w, "ghia_vertical_u,{y:.4},{u_ref:.5}")?;
        worst = worst.max((u - u_ref).abs());
    }
    eprintln!("wrote {out}; max |u − u_Ghia|/U on the vertical centre line = {worst:.4}");
    Ok(())
}
