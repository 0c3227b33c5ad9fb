//! Bad settings are refused with typed errors; a blow-up is stopped at the step it is detected.

use lbm_core::boundary::{BounceBack, Edge, ZouHeVelocity, ZouHeWall};
use lbm_core::{Bgk, Lattice, LbmError, NoForce, Solver, Trt, Vec2};

#[test]
fn relaxation_time_at_or_below_half_is_refused() {
    assert!(matches!(Bgk::new(0.5), Err(LbmError::RelaxationTime { tau, .. }) if tau == 0.5));
    assert!(matches!(
        Trt::with_tau(0.4999),
        Err(LbmError::RelaxationTime { .. })
    ));
}

#[test]
fn inlet_beyond_mach_limit_is_refused() {
    let lat = Lattice::channel(10, 10, false);
    let mut s = Solver::new(lat, Bgk::new(0.8).unwrap(), NoForce).unwrap();
    let r = s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, 0.2, &lat)));
    assert!(
        matches!(r, Err(LbmError::MachNumber { limit, .. }) if limit == lbm_core::DEFAULT_MACH_LIMIT),
        "{r:?}"
    );
    // just inside: Ma = 0.29
    assert!(
        s.add_boundary(Box::new(ZouHeVelocity::parabolic(
            Edge::West,
            0.29 / 3f64.sqrt(),
            &lat
        )))
        .is_ok()
    );
}

#[test]
fn too_small_grids_and_missing_or_conflicting_boundaries_are_refused() {
    assert!(matches!(
        Solver::new(
            Lattice::channel(10, 2, false),
            Bgk::new(0.8).unwrap(),
            NoForce
        ),
        Err(LbmError::GridTooSmall { .. })
    ));
    let mut s = Solver::new(
        Lattice::channel(10, 10, true),
        Bgk::new(0.8).unwrap(),
        NoForce,
    )
    .unwrap();
    assert!(matches!(
        s.add_boundary(Box::new(BounceBack::no_slip(Edge::West))),
        Err(LbmError::BoundaryConflict { .. })
    ));
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
        .unwrap();
    assert!(matches!(
        s.step(),
        Err(LbmError::MissingBoundary { edge: Edge::North })
    ));
    assert!(matches!(
        s.add_boundary(Box::new(BounceBack::no_slip(Edge::South))),
        Err(LbmError::BoundaryConflict { .. })
    ));
}

#[test]
fn non_finite_value_is_reported_with_step_and_node() {
    let mut s = Solver::new(Lattice::periodic(8, 6), Bgk::new(0.8).unwrap(), NoForce).unwrap();
    s.set_check_interval(10);
    s.run(5).unwrap();
    let mut f = s.populations(3, 2);
    f[4] = f64::NAN;
    s.set_populations(3, 2, &f);
    // The NaN spreads to neighbours in the following steps; the first bad node in scan order
    // at the check is reported.
    let err = s.run(10).unwrap_err();
    match err {
        LbmError::NonFinite { step, .. } => assert_eq!(step, 10, "check runs at step 10"),
        other => panic!("expected NonFinite, got {other:?}"),
    }
    let mut s = Solver::new(Lattice::periodic(8, 6), Bgk::new(0.8).unwrap(), NoForce).unwrap();
    s.set_check_interval(1);
    let mut f = s.populations(3, 2);
    f[0] = f64::INFINITY;
    s.set_populations(3, 2, &f);
    // After one step the infinite rest population stays at (3, 2): the first node in scan order
    // whose density is infinite is a neighbour that received part of it, or (3, 2) itself.
    match s.step().unwrap_err() {
        LbmError::NonFinite { step: 1, x, y } => assert!(
            (2..=4).contains(&x) && (1..=3).contains(&y),
            "node ({x}, {y})"
        ),
        other => panic!("expected NonFinite at step 1, got {other:?}"),
    }
}

#[test]
fn runaway_velocity_is_stopped_by_the_mach_check() {
    // A huge body force accelerates the fluid beyond the Mach limit; the check stops it.
    let mut s = Solver::new(
        Lattice::periodic(4, 4),
        Bgk::new(0.8).unwrap(),
        lbm_core::Guo,
    )
    .unwrap();
    s.set_check_interval(1);
    s.body_force_mut().fill(Vec2::new(0.05, 0.0));
    let err = s.run(100).unwrap_err();
    assert!(matches!(err, LbmError::MachNumber { .. }), "{err:?}");
}
