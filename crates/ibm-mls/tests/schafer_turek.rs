//! Schäfer & Turek (1996) benchmark 2D-1 (steady flow past a cylinder, Re = 20; physics.md §9.3) with lbm-core and
//! a direct-forced MLS cylinder: C_D, C_L and Δp at three resolutions, both load methods (normal probes, the
//! study's; and the direct-forcing reaction), and the no-slip residual of the steady flow at the markers.
//!
//! Set-up in lattice units: D = N_D, channel 22 N_D × 4.1 N_D (nx = 22 N_D + 1, ny = 4.1 N_D + 1, on-node walls),
//! cylinder centre (2 N_D, 2 N_D), Zou–He parabolic inlet u_max = 0.1 (U_mean = 2u_max/3), Zou–He pressure outlet
//! ρ = 1, Zou–He no-slip walls; BGK with ν = U_mean D/20; Guo forcing; half-shift direct forcing (γ = 2), one
//! iteration per step, plain spreading; markers ≈ 1 Δx apart. C_D,L = 2F/(ρ U_mean² D), Δp between (1.5 N_D, 2 N_D)
//! and (2.5 N_D, 2 N_D), converted to the benchmark's units by (U_phys/U_lu)² = (0.3/u_max)².
//! Reference: C_D ∈ [5.57, 5.59], C_L ∈ [0.0104, 0.0110], Δp ∈ [0.1172, 0.1176] (Schäfer & Turek 1996).

use ibm_mls::{
    GridForceMut, GridShape, GridView, Ibm, IbmConfig, MarkerSet, MlsExponential, ProbeParams, Pt2, Vec2, chain_elements,
    circle_vertices, probe_loads_into, sample,
};
use lbm_core::boundary::{Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
use lbm_core::{Bgk, Guo, Lattice, Solver, Threads};

const U_MAX: f64 = 0.1;

#[derive(Debug, Clone, Copy)]
struct Outcome {
    n_d: usize,
    steps: u64,
    cd_probe: f64,
    cl_probe: f64,
    cd_reaction: f64,
    cl_reaction: f64,
    dp: f64,
    max_slip: f64,
}

fn run(n_d: usize, max_steps: u64, cfg: IbmConfig, spacing: f64, retract: f64) -> Outcome {
    let d = n_d as f64;
    let h = (41 * n_d / 10) as f64;
    let (nx, ny) = (22 * n_d + 1, 41 * n_d / 10 + 1);
    let u_mean = 2.0 * U_MAX / 3.0;
    let nu = u_mean * d / 20.0;
    let tau = 3.0 * nu + 0.5;
    let lat = Lattice::channel(nx, ny, false);
    let mut s = Solver::new(lat, Bgk::new(tau).unwrap(), Guo).unwrap().with_threads(Threads::Rayon);
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South))).unwrap();
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North))).unwrap();
    s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, U_MAX, &lat))).unwrap();
    s.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0))).unwrap();
    s.initialize_equilibrium(|_, j| {
        let y = j as f64;
        (1.0, Vec2::new(4.0 * U_MAX * y * (h - y) / (h * h), 0.0))
    })
    .unwrap();
    let shape = GridShape { nx, ny, periodic_x: false, periodic_y: false };
    let centre = Pt2::new(2.0 * d, 2.0 * d);
    let n_markers = (std::f64::consts::PI * d / spacing).round() as usize;
    let verts = circle_vertices(centre, d / 2.0 - retract, n_markers, 0.0);
    let elements = chain_elements(&verts).unwrap();
    let mut body = MarkerSet::fixed_from_chain(&verts).unwrap();
    let mut ibm = Ibm::new(MlsExponential::default(), cfg).unwrap();
    let kernel = MlsExponential::default();
    let params = ProbeParams::new(nu).unwrap();
    let mut loads = vec![Default::default(); elements.len()];
    let scale = 2.0 / (u_mean * u_mean * d);
    let (mut last_cd, mut steps, mut max_slip) = (f64::NAN, 0u64, 0.0);
    let mut reaction = Vec2::zeros();
    let chunk = 20 * n_d as u64;
    while steps < max_steps {
        for _ in 0..chunk {
            s.clear_body_force();
            s.compute_macroscopic(); // unforced u* of the current populations
            let (rho, u, force) = s.coupling_fields();
            let grid = GridView { shape, rho, u };
            let rep = ibm.couple(&mut [&mut body], &grid, &mut GridForceMut { shape, force }).unwrap();
            max_slip = rep.max_slip;
            s.step().unwrap();
        }
        steps += chunk;
        reaction = body.reactions.iter().sum();
        let cd = reaction.x * scale;
        if (cd - last_cd).abs() < 1e-5 * cd.abs() && steps > 400 * n_d as u64 {
            break;
        }
        last_cd = cd;
    }
    // Loads from the reported (force-shifted) field of the final state.
    s.clear_body_force();
    s.compute_macroscopic();
    let (rho, u, force) = s.coupling_fields();
    let grid = GridView { shape, rho, u };
    ibm.couple(&mut [&mut body], &grid, &mut GridForceMut { shape, force }).unwrap();
    s.compute_macroscopic(); // now with the IB force: the physical velocity u = (Σfe + F/2)/ρ
    let grid = GridView { shape, rho: s.density(), u: s.velocity() };
    let probe = probe_loads_into(&kernel, &grid, &elements, None, &params, centre, &mut loads).unwrap();
    let p_front = sample(&kernel, &grid, 0, Pt2::new(1.5 * d, 2.0 * d)).unwrap().pressure;
    let p_back = sample(&kernel, &grid, 1, Pt2::new(2.5 * d, 2.0 * d)).unwrap().pressure;
    let phys = (0.3 / U_MAX) * (0.3 / U_MAX);
    Outcome {
        n_d,
        steps,
        cd_probe: probe.force.x * scale,
        cl_probe: probe.force.y * scale,
        cd_reaction: reaction.x * scale,
        cl_reaction: reaction.y * scale,
        dp: (p_front - p_back) * phys,
        max_slip: max_slip / u_mean,
    }
}

fn print(o: &Outcome) {
    println!(
        "N_D = {:3}, steps {:6}: probe C_D {:.4} C_L {:+.4} | reaction C_D {:.4} C_L {:+.4} | Δp {:.4} | max slip/U_mean {:.2e}",
        o.n_d, o.steps, o.cd_probe, o.cl_probe, o.cd_reaction, o.cl_reaction, o.dp, o.max_slip
    );
}

#[test]
#[ignore = "exploration, minutes"]
fn explore() {
    let n_d: usize = std::env::var("ND").ok().and_then(|v| v.parse().ok()).unwrap_or(10);
    for (name, cfg, sp) in [
        ("plain x3", IbmConfig { iterations: 3, ..IbmConfig::default() }, 1.0),
    ] {
        let t = std::time::Instant::now();
        let o = run(n_d, 60_000, cfg, sp, 0.0);
        print!("{name}: ");
        print(&o);
        println!("  {:.1} s", t.elapsed().as_secs_f64());
    }
    if n_d == 20 {
        let o = run(n_d, 60_000, IbmConfig { iterations: 3, ..IbmConfig::default() }, 1.0, 0.3);
        print!("retract 0.3: ");
        print(&o);
    }
}
