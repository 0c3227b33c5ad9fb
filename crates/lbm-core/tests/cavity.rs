//! Lid-driven cavity at Re = 100 against Ghia, Ghia & Shin (1982, J. Comput. Phys. 48:387).

use lbm_core::boundary::{Edge, ZouHeWall};
use lbm_core::{Lattice, NoForce, Solver, Trt, Vec2};

/// Ghia et al. (1982), Table I, Re = 100: (y, u/U) on the vertical centre line.
const GHIA_U: [(f64, f64); 8] = [
    (0.9766, 0.84123),
    (0.9531, 0.68717),
    (0.8516, 0.23151),
    (0.6172, -0.13641),
    (0.5, -0.20581),
    (0.4531, -0.21090),
    (0.2813, -0.15662),
    (0.1016, -0.06434),
];

#[test]
fn cavity_re100_centre_line_matches_ghia() {
    let (n, re, u_lid) = (65usize, 100.0, 0.1);
    let tau = 3.0 * u_lid * (n - 1) as f64 / re + 0.5;
    let lat = Lattice {
        nx: n,
        ny: n,
        periodic_x: false,
        periodic_y: false,
    };
    let mut s = Solver::new(lat, Trt::with_tau(tau).unwrap(), NoForce).unwrap();
    s.add_boundary(Box::new(ZouHeWall::new(Edge::North, Vec2::new(u_lid, 0.0))))
        .unwrap();
    for e in [Edge::South, Edge::West, Edge::East] {
        s.add_boundary(Box::new(ZouHeWall::no_slip(e))).unwrap();
    }
    s.run(20_000).unwrap();
    s.compute_macroscopic();
    let mid = n / 2;
    let mut worst: f64 = 0.0;
    for (y, u_ref) in GHIA_U {
        let pos = y * (n - 1) as f64;
        let j0 = pos.floor() as usize;
        let t = pos - j0 as f64;
        let u = ((1.0 - t) * s.velocity()[lat.index(mid, j0)].x
            + t * s.velocity()[lat.index(mid, j0 + 1)].x)
            / u_lid;
        worst = worst.max((u - u_ref).abs());
    }
    eprintln!("cavity Re=100 N=65: max |u − u_Ghia|/U = {worst:.4}");
    assert!(
        worst < 0.02,
        "max |u − u_Ghia|/U = {worst:.4} ≥ 0.02 at N = 65 (Ghia et al. 1982, Re = 100)"
    );
}
