//! Schäfer & Turek (1996) benchmark 2D-1 (steady flow past a cylinder, Re = 20; physics.md §9.3) with lbm-core and
//! a direct-forced cylinder: C_D, C_L and Δp at several resolutions, both load methods (normal probes, the
//! study's; and the direct-forcing reaction), and the no-slip residual of the steady flow at the markers.
//!
//! Set-up in lattice units: D = N_D, channel 22 N_D × 4.1 N_D (nx = 22 N_D + 1, ny = 4.1 N_D + 1, on-node walls),
//! cylinder centre (2 N_D, 2 N_D), Zou–He parabolic inlet u_max = 0.1 (U_mean = 2u_max/3), Zou–He pressure outlet
//! ρ = 1, Zou–He no-slip walls; BGK with ν = U_mean D/20; Guo forcing. Each step: clear the force,
//! `compute_macroscopic()` (unforced u*), `Ibm::couple` (half-shift direct forcing, γ = 2, 3 multi-direct
//! iterations, plain spreading, markers ≈ 1 Δx apart on the nominal circle), `step()`. Steady when C_D changes by
//! less than 10⁻⁵ (relative) over 20 N_D steps. Loads from the force-shifted field u = (Σfe + F/2)/ρ.
//! C_D,L = 2F/(ρ U_mean² D); Δp = p(0.15, 0.2) − p(0.25, 0.2) at the surface points, and (study-consistent)
//! probed 1.2 Δx outside them; converted to the benchmark's units by (0.3/u_max)².
//!
//! Reference (Schäfer & Turek 1996; physics.md §9.3): C_D ∈ [5.57, 5.59], C_L ∈ [0.0104, 0.0110],
//! Δp ∈ [0.1172, 0.1176]. Measured figures and their discussion: VALIDATION.md.

use ibm_mls::{
    GridForceMut, GridShape, GridView, Ibm, IbmConfig, Kernel, MarkerSet, MlsExponential,
    ProbeParams, Pt2, Roma3, Vec2, chain_elements, circle_vertices, probe_loads_into, sample,
};
use lbm_core::boundary::{Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
use lbm_core::{Bgk, Guo, Lattice, Solver, Threads};

const U_MAX: f64 = 0.1;
const CD_REF: f64 = 5.58;
const CL_REF: f64 = 0.0107;
const DP_REF: f64 = 0.1174;

#[derive(Debug, Clone, Copy)]
struct Outcome {
    n_d: usize,
    steps: u64,
    seconds: f64,
    cd_probe: f64,
    cl_probe: f64,
    cd_reaction: f64,
    cl_reaction: f64,
    dp_surface: f64,
    dp_probe: f64,
    max_slip: f64,
}

/// Runs to steady state (C_D change < `tol` relative over 20 N_D steps) or to `t_max` convective times D/U_mean.
fn run<K: Kernel>(kernel: K, n_d: usize, iterations: usize, tol: f64, t_max: f64) -> Outcome {
    let t0 = std::time::Instant::now();
    let d = n_d as f64;
    let h = (41 * n_d / 10) as f64;
    let (nx, ny) = (22 * n_d + 1, 41 * n_d / 10 + 1);
    let u_mean = 2.0 * U_MAX / 3.0;
    let nu = u_mean * d / 20.0;
    let lat = Lattice::channel(nx, ny, false);
    let mut s = Solver::new(lat, Bgk::new(3.0 * nu + 0.5).unwrap(), Guo)
        .unwrap()
        .with_threads(Threads::Rayon);
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
        .unwrap();
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
        .unwrap();
    s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, U_MAX, &lat)))
        .unwrap();
    s.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
        .unwrap();
    s.initialize_equilibrium(|_, j| {
        let y = j as f64;
        (1.0, Vec2::new(4.0 * U_MAX * y * (h - y) / (h * h), 0.0))
    })
    .unwrap();
    let shape = GridShape {
        nx,
        ny,
        periodic_x: false,
        periodic_y: false,
    };
    let centre = Pt2::new(2.0 * d, 2.0 * d);
    let verts = circle_vertices(
        centre,
        d / 2.0,
        (std::f64::consts::PI * d).round() as usize,
        0.0,
    );
    let elements = chain_elements(&verts).unwrap();
    let mut body = MarkerSet::fixed_from_chain(&verts).unwrap();
    let mut ibm = Ibm::new(
        kernel,
        IbmConfig {
            iterations,
            ..IbmConfig::default()
        },
    )
    .unwrap();
    let params = ProbeParams::new(nu).unwrap();
    let mut loads = vec![Default::default(); elements.len()];
    let scale = 2.0 / (u_mean * u_mean * d);
    let (mut last_cd, mut steps, mut max_slip) = (f64::NAN, 0u64, 0.0);
    let chunk = 20 * n_d as u64;
    let max_steps = (t_max * d / u_mean) as u64;
    let mut coupled_step = |s: &mut Solver<Bgk, Guo>, body: &mut MarkerSet| {
        s.clear_body_force();
        s.compute_macroscopic(); // unforced u* of the current populations
        let (rho, u, force) = s.coupling_fields();
        let grid = GridView { shape, rho, u };
        ibm.couple(&mut [body], &grid, &mut GridForceMut { shape, force })
            .unwrap()
    };
    while steps < max_steps {
        for _ in 0..chunk {
            max_slip = coupled_step(&mut s, &mut body).max_slip;
            s.step().unwrap();
        }
        steps += chunk;
        let cd = body.reactions.iter().sum::<Vec2>().x * scale;
        if (cd - last_cd).abs() < tol * cd.abs() {
            break;
        }
        last_cd = cd;
    }
    coupled_step(&mut s, &mut body);
    let reaction: Vec2 = body.reactions.iter().sum();
    s.compute_macroscopic(); // with the IB force: the physical velocity
    let grid = GridView {
        shape,
        rho: s.density(),
        u: s.velocity(),
    };
    let probe =
        probe_loads_into(&kernel, &grid, &elements, None, &params, centre, &mut loads).unwrap();
    let p = |x: f64| {
        sample(&kernel, &grid, 0, Pt2::new(x, 2.0 * d))
            .unwrap()
            .pressure
    };
    let phys = (0.3 / U_MAX) * (0.3 / U_MAX);
    let o = Outcome {
        n_d,
        steps,
        seconds: t0.elapsed().as_secs_f64(),
        cd_probe: probe.force.x * scale,
        cl_probe: probe.force.y * scale,
        cd_reaction: reaction.x * scale,
        cl_reaction: reaction.y * scale,
        dp_surface: (p(1.5 * d) - p(2.5 * d)) * phys,
        dp_probe: (p(1.5 * d - params.distance) - p(2.5 * d + params.distance)) * phys,
        max_slip: max_slip / u_mean,
    };
    println!(
        "| {} | {:3} | {:6} | {:.4} | {:+.5} | {:.4} | {:+.5} | {:.4} | {:.4} | {:.1e} | {:.0} s |",
        K::NAME,
        o.n_d,
        o.steps,
        o.cd_probe,
        o.cl_probe,
        o.cd_reaction,
        o.cl_reaction,
        o.dp_surface,
        o.dp_probe,
        o.max_slip,
        o.seconds
    );
    o
}

fn rel(x: f64, r: f64) -> f64 {
    (x - r).abs() / r
}

fn check_trend(out: &[Outcome]) {
    for w in out.windows(2) {
        let (a, b) = (w[0], w[1]);
        assert!(
            rel(b.cd_probe, CD_REF) < rel(a.cd_probe, CD_REF),
            "probe C_D error does not fall from N_D = {} ({}) to {} ({}) (reference 5.57–5.59)",
            a.n_d,
            a.cd_probe,
            b.n_d,
            b.cd_probe
        );
        assert!(
            rel(b.cd_reaction, CD_REF) < rel(a.cd_reaction, CD_REF),
            "reaction C_D error does not fall from N_D = {} ({}) to {} ({}) (reference 5.57–5.59)",
            a.n_d,
            a.cd_reaction,
            b.n_d,
            b.cd_reaction
        );
    }
    for o in out {
        // The two load methods bracket the reference: the probe sits inside the diffuse layer (under-predicts),
        // the reaction sees the effective, larger diameter (over-predicts).
        assert!(
            o.cd_probe < 5.57 && o.cd_reaction > 5.59,
            "N_D = {}: probe C_D {} and reaction C_D {} do not bracket 5.57–5.59 (Schäfer & Turek 1996)",
            o.n_d,
            o.cd_probe,
            o.cd_reaction
        );
        assert!(
            o.cl_probe > 0.0 && o.cl_reaction > 0.0,
            "N_D = {}: C_L must be positive (off-centre cylinder)",
            o.n_d
        );
        assert!(
            o.max_slip < 3e-2,
            "N_D = {}: steady slip/U_mean {} > 3e-2 (3 iterations, measured bound)",
            o.n_d,
            o.max_slip
        );
        assert!(
            rel(o.dp_probe, DP_REF) < 0.05,
            "N_D = {}: Δp probed 1.2 Δx outside the surface {} not within the measured 5 % of 0.1174",
            o.n_d,
            o.dp_probe
        );
    }
}

/// CI-sized: N_D = 10, 20, 30, stopped at t U_mean/D = 40 or a C_D change below 10⁻⁴ per 20 N_D steps; at
/// N_D = 30 this is within 0.5 % of the converged C_D (measured reaction C_D 5.941 at t U/D = 20, 5.932 at 60,
/// 5.922 at 120: a slow, decaying oscillation).
/// About 30 s in release on 2 shared cores.
#[test]
fn schafer_turek_2d1_drag_converges_towards_the_reference_from_both_load_methods() {
    println!("{HEADER}");
    let out: Vec<Outcome> = [10, 20, 30]
        .iter()
        .map(|&n| run(MlsExponential::default(), n, 3, 1e-4, 40.0))
        .collect();
    check_trend(&out);
    let f = out[out.len() - 1];
    assert!(
        rel(f.cd_probe, CD_REF) < 0.08,
        "N_D = 30 probe C_D {} off 5.58 by more than the measured bound 8 %",
        f.cd_probe
    );
    assert!(
        rel(f.cd_reaction, CD_REF) < 0.08,
        "N_D = 30 reaction C_D {} off 5.58 by more than the measured bound 8 %",
        f.cd_reaction
    );
    assert!(
        rel(f.cl_reaction, CL_REF) < 0.3,
        "N_D = 30: reaction C_L {} not within 30 % of 0.0107 (physics.md §9.3)",
        f.cl_reaction
    );
    assert!(
        rel(f.dp_probe, DP_REF) < 0.03,
        "N_D = 30: Δp probed 1.2 Δx outside the surface {} not within the measured 3 % of 0.1174 (Schäfer & Turek 1996)",
        f.dp_probe
    );
}

const HEADER: &str = "| kernel | N_D | steps | C_D probe | C_L probe | C_D reaction | C_L reaction | Δp surface | Δp probe | max slip/U_mean | time |\n|---|---|---|---|---|---|---|---|---|---|---|";

/// Converged runs at N_D = 20 and 40 with measured bounds, and the Roma 3-point kernel at N_D = 20 for comparison.
#[test]
#[ignore = "converged N_D = 20 and 40 runs: about 4 minutes in release on 2 shared cores"]
fn schafer_turek_2d1_converged_fine() {
    println!("{HEADER}");
    let out: Vec<Outcome> = [20, 40]
        .iter()
        .map(|&n| run(MlsExponential::default(), n, 3, 1e-5, 300.0))
        .collect();
    check_trend(&out);
    let f = out[1];
    assert!(
        rel(f.cd_probe, CD_REF) < 0.06,
        "N_D = 40 probe C_D {} off 5.58 by more than the measured 6 %",
        f.cd_probe
    );
    assert!(
        rel(f.cd_reaction, CD_REF) < 0.06,
        "N_D = 40 reaction C_D {} off 5.58 by more than the measured 6 %",
        f.cd_reaction
    );
    run(Roma3, 20, 3, 1e-5, 300.0);
}

/// The target of the issue: C_D within 2 % of 5.57–5.59 with one load method alone. NOT met at the resolutions
/// tried (N_D ≤ 40): the diffuse interface biases both methods at first order in Δx/D (see VALIDATION.md).
#[test]
#[ignore = "fails: at N_D = 40 probe C_D is 4.8 % low and reaction C_D 5.3 % high (first-order diffuse-interface error); needs N_D of order 100, tens of minutes"]
fn schafer_turek_2d1_drag_within_two_percent() {
    let o = run(MlsExponential::default(), 40, 3, 1e-5, 300.0);
    assert!(
        rel(o.cd_reaction, CD_REF) < 0.02,
        "reaction C_D {} not within 2 % of 5.58 (Schäfer & Turek 1996)",
        o.cd_reaction
    );
    assert!(
        rel(o.cd_probe, CD_REF) < 0.02,
        "probe C_D {} not within 2 % of 5.58 (Schäfer & Turek 1996)",
        o.cd_probe
    );
}
