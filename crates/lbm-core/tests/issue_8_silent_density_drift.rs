//! Regression (stability at the extremes): a flow can leave the weakly compressible regime with every value finite
//! and every speed far below the Mach limit, and used to run on silently. Measured: a lid-driven 32² cavity at
//! τ = 1000 and lid Mach number 0.001 (Re = U N/ν ≈ 5·10⁻⁵) builds the pressure a creeping flow needs,
//! Δp ~ μU/L, i.e. Δρ/ρ₀ ~ Ma²/Re, concentrated at the lid corners, and reached |ρ − 1| = 0.69 by step 20 000. The solver's
//! check now stops it with `LbmError::DensityDeviation` naming the node, the density and the limit; the limits
//! given to the solver are validated (a NaN Mach limit used to disable the Mach check).

use lbm_core::boundary::{Edge, ZouHeWall};
use lbm_core::{Bgk, DEFAULT_DENSITY_LIMIT, Lattice, LbmError, NoForce, Solver, Vec2};

fn creeping_cavity() -> Solver<Bgk, NoForce> {
    let n = 32;
    let mut s = Solver::new(
        Lattice::channel(n, n, false),
        Bgk::new(1000.0).unwrap(),
        NoForce,
    )
    .unwrap();
    let u_lid = 0.001 / 3f64.sqrt();
    s.add_boundary(Box::new(ZouHeWall::new(Edge::North, Vec2::new(u_lid, 0.0))))
        .unwrap();
    for edge in [Edge::South, Edge::West, Edge::East] {
        s.add_boundary(Box::new(ZouHeWall::no_slip(edge))).unwrap();
    }
    s
}

#[test]
fn creeping_cavity_at_large_tau_is_stopped_by_the_density_check() {
    let mut s = creeping_cavity();
    let err = s
        .run(20_000)
        .expect_err("|ρ − 1| exceeds 0.1 within 20 000 steps");
    match err {
        LbmError::DensityDeviation {
            step, rho, limit, ..
        } => {
            assert_eq!(limit, DEFAULT_DENSITY_LIMIT);
            assert!(
                (rho - 1.0).abs() > limit && (rho - 1.0).abs() < limit + 0.02,
                "stopped at the first check past the limit: rho = {rho}, limit {limit}"
            );
            assert!(
                step > 6_000 && step <= 11_000,
                "measured |ρ − 1| = 0.40 at step 6000, 0.48 at 8000, 0.54 at 10 000; stopped at {step}"
            );
            assert_eq!(
                step % lbm_core::DEFAULT_CHECK_INTERVAL,
                0,
                "found by the periodic check"
            );
        }
        other => panic!("expected DensityDeviation, got {other:?}"),
    }
}

#[test]
fn without_the_band_the_same_cavity_drifts_far_from_rho0() {
    // The check is what stops the run: with the band off the values stay finite but |ρ − 1| grows past 0.5
    // (measured 0.69 at step 20 000), the silent garbage this test guards against.
    let mut s = creeping_cavity();
    s.set_density_limit(f64::INFINITY).unwrap();
    s.run(20_000).expect("finite, below the Mach limit");
    s.compute_macroscopic();
    let dev = s
        .density()
        .iter()
        .map(|r| (r - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(
        dev > 0.5,
        "max |ρ − 1| = {dev}, expected > 0.5 (measured 0.54)"
    );
}

#[test]
fn invalid_limits_are_refused() {
    let mut s = creeping_cavity();
    for bad in [f64::NAN, 0.0, -0.1, 1.5] {
        assert!(
            matches!(
                s.set_mach_limit(bad),
                Err(LbmError::InvalidLimit {
                    name: "mach_limit",
                    ..
                })
            ),
            "mach limit {bad} must be refused (accepted (0, 1])"
        );
    }
    for bad in [f64::NAN, 0.0, -1.0] {
        assert!(
            matches!(
                s.set_density_limit(bad),
                Err(LbmError::InvalidLimit {
                    name: "density_limit",
                    ..
                })
            ),
            "density limit {bad} must be refused (accepted > 0)"
        );
    }
    s.set_mach_limit(0.2).unwrap();
    s.set_density_limit(0.3).unwrap();
}

#[test]
fn initial_state_outside_the_density_band_is_refused() {
    // E.g. a developed channel flow at τ = 10, Ma = 0.29 on 65 × 17 nodes needs ρ_in = 1 + 24νu_max L/H² ≈ 2.1
    // at the inlet: refused before the first step, naming the node.
    let mut s = creeping_cavity();
    let err = s
        .initialize_equilibrium(|i, _| (if i == 3 { 1.6 } else { 1.0 }, Vec2::zeros()))
        .expect_err("ρ = 1.6 is outside |ρ − 1| <= 0.5");
    assert!(
        matches!(err, LbmError::DensityDeviation { step: 0, x: 3, y: 0, limit, .. } if limit == DEFAULT_DENSITY_LIMIT),
        "{err:?}"
    );
    s.initialize_equilibrium(|i, _| (if i == 3 { 1.4 } else { 1.0 }, Vec2::zeros()))
        .expect("ρ = 1.4 is inside the band");
}
