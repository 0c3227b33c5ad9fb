//! BGK with Zou–He boundaries near τ = ½ (issue: "lbm-core at the extremes of a plain channel").
//!
//! An independent cylinder harness found the channel (Zou–He parabolic inlet, pressure outlet, Zou–He
//! no-slip walls) diverging near the inlet–wall corner within 200–800 steps for τ = 0.518–0.554 with BGK.
//! Measured here: the corner rule is not the cause (the same divergence without any corner, on the walls of
//! a channel periodic in x, and with halfway bounce-back walls at the inlet), and the instability does not
//! depend on the Mach number: the Zou–He on-node conditions are linearly unstable with BGK below
//! τ ≈ 0.56 (see `lbm_core::boundary::BGK_ZOU_HE_TAU_MIN`). The solver therefore refuses them below
//! 0.565; TRT runs the same channel at τ = 0.518 and keeps the Poiseuille profile.

use lbm_core::boundary::{BGK_ZOU_HE_TAU_MIN, Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
use lbm_core::{Bgk, Collision, Guo, Lattice, LbmError, NoForce, Solver, Trt, Vec2};

/// The plain channel: parabolic Zou–He inlet (west), Zou–He pressure outlet ρ = 1 (east), Zou–He no-slip
/// walls, started from the Poiseuille profile at uniform density. Returns the solver after `steps` steps
/// (checks every 10 steps) or the first error with its step.
fn channel<C: Collision>(
    c: C,
    nx: usize,
    ny: usize,
    u_max: f64,
    steps: u64,
    check: bool,
) -> Result<Solver<C, NoForce>, (u64, LbmError)> {
    let lat = Lattice::channel(nx, ny, false);
    let h = (ny - 1) as f64;
    let mut s = Solver::new(lat, c, NoForce).map_err(|e| (0, e))?;
    s.set_boundary_stability_check(check);
    s.set_check_interval(10);
    let add = |s: &mut Solver<C, NoForce>, b: Box<dyn lbm_core::boundary::Boundary>| {
        s.add_boundary(b).map(|_| ()).map_err(|e| (0, e))
    };
    add(&mut s, Box::new(ZouHeWall::no_slip(Edge::South)))?;
    add(&mut s, Box::new(ZouHeWall::no_slip(Edge::North)))?;
    add(
        &mut s,
        Box::new(ZouHeVelocity::parabolic(Edge::West, u_max, &lat)),
    )?;
    add(&mut s, Box::new(ZouHePressure::new(Edge::East, 1.0)))?;
    s.initialize_equilibrium(|_, j| {
        let y = j as f64;
        (1.0, Vec2::new(4.0 * u_max * y * (h - y) / (h * h), 0.0))
    })
    .map_err(|e| (0, e))?;
    for k in 1..=steps {
        s.step().map_err(|e| (k, e))?;
    }
    Ok(s)
}

/// Force-driven channel periodic in x (60 × 42, no corner, no inlet) with Zou–He walls, started at rest
/// from a 10⁻⁴ density perturbation; the number of steps it ran before an error, or `steps`.
fn perturbed_periodic_walls<C: Collision>(c: C, steps: u64) -> u64 {
    let mut s = Solver::new(Lattice::channel(60, 42, true), c, Guo).unwrap();
    s.set_boundary_stability_check(false);
    s.set_check_interval(100);
    for e in [Edge::South, Edge::North] {
        s.add_boundary(Box::new(ZouHeWall::no_slip(e))).unwrap();
    }
    s.initialize_equilibrium(|i, j| {
        let phase = (7 * i + 3 * j) as f64 * 0.37;
        (1.0 + 1e-4 * phase.sin(), Vec2::zeros())
    })
    .unwrap();
    for k in 1..=steps {
        if s.step().is_err() {
            return k;
        }
    }
    steps
}

#[test]
fn bgk_with_zou_he_boundaries_below_the_measured_limit_is_refused_naming_tau() {
    let lat = Lattice::channel(101, 21, false);
    for tau in [0.518, 0.554, 0.56] {
        let mut s = Solver::new(lat, Bgk::new(tau).unwrap(), NoForce).unwrap();
        for b in [
            Box::new(ZouHeWall::no_slip(Edge::South)) as Box<dyn lbm_core::boundary::Boundary>,
            Box::new(ZouHeVelocity::parabolic(Edge::West, 0.01, &lat)),
            Box::new(ZouHePressure::new(Edge::East, 1.0)),
        ] {
            let r = s.add_boundary(b).map(|_| ());
            assert!(
                matches!(r, Err(LbmError::UnstableBoundary { tau: t, min_tau, .. })
                    if t == tau && min_tau == BGK_ZOU_HE_TAU_MIN),
                "BGK τ = {tau}: expected UnstableBoundary (min τ 0.565), got {r:?}"
            );
            let msg = r.unwrap_err().to_string();
            assert!(
                msg.contains(&format!("tau = {tau:e}")) && msg.contains("below tau = 5.65e-1"),
                "message must name τ and the bound in scientific notation: {msg}"
            );
        }
    }
    assert_eq!(BGK_ZOU_HE_TAU_MIN, 0.565, "the documented bound");
    // At the bound BGK is accepted, and TRT at any τ.
    let mut s = Solver::new(lat, Bgk::new(BGK_ZOU_HE_TAU_MIN).unwrap(), NoForce).unwrap();
    assert!(
        s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
            .is_ok()
    );
    let mut s = Solver::new(lat, Trt::with_tau(0.518).unwrap(), NoForce).unwrap();
    assert!(
        s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
            .is_ok()
    );
}

#[test]
fn bgk_zou_he_instability_brackets_the_bound() {
    // Below: the pure wall mode (no corner, no inlet) diverges; measured step 3 499 at τ = 0.56, 899 at 0.555.
    let below = perturbed_periodic_walls(Bgk::new(0.56).unwrap(), 20_000);
    assert!(
        below < 20_000,
        "BGK τ = 0.56 with Zou–He walls ran 20 000 steps from a 1e-4 perturbation: the instability the bound \
         0.565 refuses is gone (measured: diverged at step 3 499); re-measure BGK_ZOU_HE_TAU_MIN"
    );
    // At the bound: stable (measured 50 000 and 200 000 steps).
    let at = perturbed_periodic_walls(Bgk::new(BGK_ZOU_HE_TAU_MIN).unwrap(), 50_000);
    assert_eq!(
        at, 50_000,
        "BGK τ = 0.565 with Zou–He walls stopped at step {at} of 50 000: the bound is too low"
    );
    // TRT (Λ = 3/16) at τ = 0.518: stable.
    let trt = perturbed_periodic_walls(Trt::with_tau(0.518).unwrap(), 20_000);
    assert_eq!(
        trt, 20_000,
        "TRT τ = 0.518 with Zou–He walls stopped at step {trt}"
    );
}

#[test]
fn plain_channel_at_tau_0518_bgk_diverges_without_the_bound_trt_runs_20000_steps_with_poiseuille() {
    let (nx, ny, tau, u_max) = (101, 21, 0.518, 0.01);
    // BGK with the check turned off: the corner-region divergence of the issue (measured at step 169 on
    // the N_D = 20 cylinder channel at Re = 100; here within a few hundred steps).
    match channel(Bgk::new(tau).unwrap(), nx, ny, u_max, 20_000, false) {
        Err((k, e)) => eprintln!("BGK τ = {tau} without the bound: stopped at step {k}: {e}"),
        Ok(_) => panic!(
            "BGK τ = {tau} with Zou–He boundaries ran 20 000 steps: the measured instability is gone, \
             re-measure BGK_ZOU_HE_TAU_MIN"
        ),
    }
    // With the check: refused before anything runs.
    assert!(matches!(
        channel(Bgk::new(tau).unwrap(), nx, ny, u_max, 1, true),
        Err((0, LbmError::UnstableBoundary { .. }))
    ));
    // TRT: 20 000 steps, Poiseuille profile at mid-channel within the pressure-driven channel's 1e-3.
    let s = channel(Trt::with_tau(tau).unwrap(), nx, ny, u_max, 20_000, true)
        .unwrap_or_else(|(k, e)| panic!("TRT τ = {tau}: stopped at step {k}: {e}"));
    let mut s = s;
    s.compute_macroscopic();
    let (h, xm) = ((ny - 1) as f64, nx / 2);
    let (mut num, mut den) = (0.0, 0.0);
    for j in 0..ny {
        let y = j as f64;
        let exact = 4.0 * u_max * y * (h - y) / (h * h);
        let u = s.velocity()[s.lattice().index(xm, j)];
        num += (u.x - exact).powi(2) + u.y.powi(2);
        den += exact * exact;
    }
    let l2 = (num / den).sqrt();
    eprintln!("TRT τ = {tau}: 20 000 steps, mid-channel profile relative L2 error {l2:.3e}");
    assert!(
        l2 < 1e-3,
        "TRT τ = {tau}: profile relative L2 error {l2:.3e} ≥ 1e-3 (analytic parabola, tolerance of the \
         pressure-driven Poiseuille test)"
    );
}
