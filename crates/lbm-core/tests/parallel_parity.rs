//! Serial and parallel runs are bitwise identical; a restored checkpoint continues bitwise.

use lbm_core::boundary::{Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
use lbm_core::{Guo, Lattice, Solver, Threads, Trt, Vec2};

fn channel(threads: Threads) -> Solver<Trt, Guo> {
    let lat = Lattice::channel(64, 23, false);
    let mut s = Solver::new(lat, Trt::with_tau(0.7).unwrap(), Guo)
        .unwrap()
        .with_threads(threads);
    // Small lattice: force the rayon path so that the parity test really compares it.
    s.set_parallel_min_nodes(0);
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
        .unwrap();
    s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
        .unwrap();
    s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, 0.02, &lat)))
        .unwrap();
    s.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
        .unwrap();
    for (k, f) in s.body_force_mut().iter_mut().enumerate() {
        *f = Vec2::new(1e-6 * (k % 7) as f64, -1e-6 * (k % 5) as f64);
    }
    s
}

#[test]
fn serial_and_parallel_runs_are_bitwise_identical() {
    let mut a = channel(Threads::Serial);
    let mut b = channel(Threads::Rayon);
    a.run(301).unwrap();
    b.run(301).unwrap();
    assert!(
        a.state() == b.state(),
        "populations differ between serial and rayon runs"
    );
}

#[test]
fn restored_checkpoint_continues_bitwise() {
    let mut a = channel(Threads::default());
    a.run(123).unwrap();
    let json = serde_json::to_string(&a.state()).unwrap();
    let mut b = channel(Threads::default());
    b.restore_state(serde_json::from_str(&json).unwrap())
        .unwrap();
    a.run(77).unwrap();
    b.run(77).unwrap();
    assert_eq!(a.time_step(), 200);
    assert!(
        a.state() == b.state(),
        "restored run diverged from the original"
    );
}

#[test]
fn serial_and_parallel_runs_are_bitwise_identical_on_periodic_lattices() {
    use lbm_core::{Bgk, NoForce};
    for lat in [Lattice::periodic(67, 41), Lattice::channel(50, 33, true)] {
        let make = |threads: Threads| {
            let mut s = Solver::new(lat, Bgk::new(0.9).unwrap(), NoForce)
                .unwrap()
                .with_threads(threads);
            s.set_parallel_min_nodes(0);
            // The rayon run with the kernel's software prefetch, the serial one without.
            s.set_prefetch_min_bytes(if threads == Threads::Serial {
                usize::MAX
            } else {
                0
            });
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
        let (mut a, mut b) = (make(Threads::Serial), make(Threads::Rayon));
        a.run(151).unwrap();
        b.run(151).unwrap();
        assert!(
            a.state() == b.state(),
            "populations differ between serial and rayon runs on {lat:?}"
        );
    }
}
