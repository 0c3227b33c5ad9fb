//! `Solver::step_with_moments` (boundaries and moments finished row by row behind the collide–stream sweep)
//! gives bitwise the populations, ρ and u of `Solver::step` followed by `Solver::compute_macroscopic`, on one
//! thread and on teams of every size, for every row-wise boundary (Zou–He velocity, pressure and walls with
//! their corner rule, halfway bounce-back, a moving lid), with a body force, on even and odd steps; and falls
//! back to the two passes where it cannot fuse (periodic axes, the convective outflow, rayon threads).

use lbm_core::boundary::{
    BounceBack, ConvectiveOutflow, Edge, ZouHePressure, ZouHeVelocity, ZouHeWall,
};
use lbm_core::{Bgk, Guo, Lattice, NoForce, Solver, Team, Threads, Trt, Vec2};
use std::sync::Arc;

#[derive(Clone, Copy, Debug)]
enum Walls {
    ZouHe,
    BounceBack,
    Lid,
    Convective,
}

fn channel(walls: Walls, nx: usize, ny: usize, team: Option<Arc<Team>>) -> Solver<Trt, Guo> {
    let lat = Lattice::channel(nx, ny, false);
    let mut s = Solver::new(lat, Trt::with_tau(0.7).unwrap(), Guo)
        .unwrap()
        .with_threads(Threads::Serial)
        .with_team(team);
    match walls {
        Walls::ZouHe | Walls::Convective => {
            s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
                .unwrap();
            s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
                .unwrap();
        }
        Walls::BounceBack => {
            s.add_boundary(Box::new(BounceBack::no_slip(Edge::South)))
                .unwrap();
            s.add_boundary(Box::new(BounceBack::no_slip(Edge::North)))
                .unwrap();
        }
        Walls::Lid => {
            s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
                .unwrap();
            s.add_boundary(Box::new(ZouHeWall::new(Edge::North, Vec2::new(0.03, 0.0))))
                .unwrap();
        }
    }
    s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, 0.02, &lat)))
        .unwrap();
    match walls {
        Walls::Convective => s
            .add_boundary(Box::new(ConvectiveOutflow::new(Edge::East, 0.02)))
            .unwrap(),
        _ => s
            .add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
            .unwrap(),
    };
    s.initialize_equilibrium(|i, j| {
        (
            1.0 + 1e-3 * ((3 * i + j) % 7) as f64,
            Vec2::new(0.01 * ((i * j) % 3) as f64, -0.005 * (j % 5) as f64),
        )
    })
    .unwrap();
    s
}

/// The coupled-step pattern: force reset shifting u, a new force, then the step and its moments, fused or not.
fn drive(s: &mut Solver<Trt, Guo>, steps: usize, fused: bool) {
    s.compute_macroscopic();
    for n in 0..steps {
        s.reset_body_force_shifting_velocity(Vec2::new(1e-7, 0.0));
        for (k, f) in s.body_force_mut().iter_mut().enumerate() {
            *f += Vec2::new(1e-6 * ((k + n) % 7) as f64, -1e-6 * (k % 5) as f64);
        }
        if fused {
            s.step_with_moments().unwrap();
        } else {
            s.step().unwrap();
            s.compute_macroscopic();
        }
    }
}

fn assert_same(a: &Solver<Trt, Guo>, b: &Solver<Trt, Guo>, what: &str) {
    assert!(a.state() == b.state(), "populations differ: {what}");
    assert!(a.density() == b.density(), "density differs: {what}");
    assert!(a.velocity() == b.velocity(), "velocity differs: {what}");
}

#[test]
fn fused_step_equals_step_then_moments_bitwise() {
    for walls in [
        Walls::ZouHe,
        Walls::BounceBack,
        Walls::Lid,
        Walls::Convective,
    ] {
        for (nx, ny) in [(64, 23), (40, 8), (31, 31)] {
            for team in [None, Some(2), Some(3), Some(5)] {
                let mut two_pass = channel(walls, nx, ny, None);
                drive(&mut two_pass, 151, false);
                let t = team.map(|n| Arc::new(Team::new(n).unwrap()));
                let mut fused = channel(walls, nx, ny, t);
                // an odd number of steps ends in the other parity than an even one
                drive(&mut fused, 151, true);
                assert_same(
                    &two_pass,
                    &fused,
                    &format!("{walls:?} {nx}×{ny} team {team:?}, 151 steps"),
                );
                drive(&mut fused, 1, true);
                drive(&mut two_pass, 1, false);
                assert_same(
                    &two_pass,
                    &fused,
                    &format!("{walls:?} {nx}×{ny} team {team:?}, 152 steps"),
                );
            }
        }
    }
}

#[test]
fn fused_step_falls_back_on_periodic_lattices_and_rayon() {
    for lat in [Lattice::periodic(37, 21), Lattice::channel(50, 17, true)] {
        let make = |threads: Threads, team: Option<Arc<Team>>| {
            let mut s = Solver::new(lat, Bgk::new(0.9).unwrap(), NoForce)
                .unwrap()
                .with_threads(threads)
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
                    Vec2::new(0.02 * ((i * j) % 3) as f64, 0.0),
                )
            })
            .unwrap();
            s
        };
        let mut a = make(Threads::Serial, None);
        let mut b = make(Threads::Serial, Some(Arc::new(Team::new(2).unwrap())));
        for _ in 0..41 {
            a.step().unwrap();
            a.compute_macroscopic();
            b.step_with_moments().unwrap();
        }
        assert!(
            a.state() == b.state() && a.density() == b.density() && a.velocity() == b.velocity()
        );
        #[cfg(feature = "parallel")]
        {
            let mut r = make(Threads::Rayon, None);
            for _ in 0..41 {
                r.step_with_moments().unwrap();
            }
            assert!(
                a.state() == r.state()
                    && a.density() == r.density()
                    && a.velocity() == r.velocity()
            );
        }
    }
}
