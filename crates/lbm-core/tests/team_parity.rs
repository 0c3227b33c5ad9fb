//! A solver whose cell loops run on a [`Team`] gives bitwise the populations and moments of one thread, for
//! every team size (rows split into blocks of different sizes), on a walled channel with inlet, outlet and a
//! body force and on periodic lattices, through steps, moment passes and force resets.

use lbm_core::boundary::{Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
use lbm_core::{Bgk, Guo, Lattice, NoForce, Solver, Team, Threads, Trt, Vec2};
use std::sync::Arc;

fn channel(team: Option<Arc<Team>>) -> Solver<Trt, Guo> {
    let lat = Lattice::channel(64, 23, false);
    let mut s = Solver::new(lat, Trt::with_tau(0.7).unwrap(), Guo)
        .unwrap()
        .with_threads(Threads::Serial)
        .with_team(team);
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
        .unwrap();
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
        .unwrap();
    s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, 0.02, &lat)))
        .unwrap();
    s.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
        .unwrap();
    s
}

/// The coupled-step pattern: force reset shifting u, a new force, step, moments.
fn drive(s: &mut Solver<Trt, Guo>, steps: usize) {
    s.compute_macroscopic();
    for n in 0..steps {
        s.reset_body_force_shifting_velocity(Vec2::new(1e-7, 0.0));
        for (k, f) in s.body_force_mut().iter_mut().enumerate() {
            *f += Vec2::new(1e-6 * ((k + n) % 7) as f64, -1e-6 * (k % 5) as f64);
        }
        s.step().unwrap();
        s.compute_macroscopic();
    }
}

#[test]
fn team_runs_equal_one_thread_bitwise() {
    let mut serial = channel(None);
    drive(&mut serial, 301);
    for size in [2, 3, 4, 7] {
        let team = Arc::new(Team::new(size).unwrap());
        let mut t = channel(Some(team));
        drive(&mut t, 301);
        assert!(
            serial.state() == t.state(),
            "populations differ between one thread and a team of {size}"
        );
        assert!(
            serial.density() == t.density() && serial.velocity() == t.velocity(),
            "moments differ between one thread and a team of {size}"
        );
        assert!(
            serial.body_force() == t.body_force(),
            "force field differs between one thread and a team of {size}"
        );
    }
}

#[test]
fn team_runs_equal_one_thread_on_periodic_lattices() {
    for lat in [Lattice::periodic(67, 41), Lattice::channel(50, 33, true)] {
        let make = |team: Option<Arc<Team>>| {
            let mut s = Solver::new(lat, Bgk::new(0.9).unwrap(), NoForce)
                .unwrap()
                .with_threads(Threads::Serial)
                .with_team(team);
            if !lat.periodic_y {
                s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
                    .unwrap();
                s.add_boundary(Box::new(ZouHeWall::new(Edge::North, Vec2::new(0.05, 0.0))))
                    .unwrap();
            }
            s.initialize_equilibrium(|i, j| {
                (
                    1.0 + 0.01 * ((3 * i + j) % 7) as f64,
                    Vec2::new(0.02 * ((i * j) % 3) as f64, -0.01 * (j % 5) as f64),
                )
            })
            .unwrap();
            s
        };
        let mut a = make(None);
        let mut b = make(Some(Arc::new(Team::new(2).unwrap())));
        for _ in 0..157 {
            a.step().unwrap();
            b.step().unwrap();
        }
        a.compute_macroscopic();
        b.compute_macroscopic();
        assert!(a.state() == b.state(), "populations differ on {lat:?}");
        assert!(
            a.density() == b.density() && a.velocity() == b.velocity(),
            "moments differ on {lat:?}"
        );
    }
}

#[test]
fn a_team_larger_than_the_rows_runs_on_one_thread() {
    let lat = Lattice::periodic(8, 3);
    let make = |team| {
        let mut s = Solver::new(lat, Bgk::new(0.8).unwrap(), NoForce)
            .unwrap()
            .with_team(team);
        s.initialize_equilibrium(|i, j| (1.0 + 0.01 * (i + j) as f64, Vec2::zeros()))
            .unwrap();
        s
    };
    let mut a = make(None);
    let mut b = make(Some(Arc::new(Team::new(4).unwrap())));
    a.run(20).unwrap();
    b.run(20).unwrap();
    assert!(a.state() == b.state());
}
