//! The copies of the cell loops selected by `Simd::Auto` (on x86-64 with AVX2 and FMA: compiled
//! with those features) and `Simd::Baseline` (the build's own target features) give bitwise
//! identical populations and moments.
//!
//! They must: both are compiled from the same source, nothing is reassociated, and `f64::mul_add`
//! is the correctly rounded fused multiply–add in both (the `vfmadd` instruction in one, the math
//! library's `fma` in a build without FMA in its target features). A copy that rounded a·b before
//! adding c (a·b + c instead of `mul_add`), or summed in another order, would differ in the last
//! bit within a few steps and fail here.
//!
//! The comparison is between two different machine codes only when the build's target features
//! lack AVX2 or FMA (a plain `cargo test`, without the workspace's `-C target-cpu=native`): then
//! `Simd::Auto` runs the AVX2 + FMA copy and `Simd::Baseline` the SSE2 one, which the first test
//! checks through `Solver::kernel_isa`. With `-C target-cpu=native` on such a CPU both names are
//! the same copy and the test checks the knob only.

use lbm_core::boundary::{BounceBack, Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
use lbm_core::{Bgk, Collision, Forcing, Guo, Lattice, NoForce, Simd, Solver, Threads, Trt, Vec2};

/// Every bit of the populations (all nodes, all directions) and of the last computed density and
/// velocity fields.
fn bits<C: Collision, F: Forcing>(s: &Solver<C, F>) -> Vec<u64> {
    let lat = s.lattice();
    let mut out = Vec::new();
    for j in 0..lat.ny {
        for i in 0..lat.nx {
            out.extend(s.populations(i, j).iter().map(|f| f.to_bits()));
        }
    }
    out.extend(s.density().iter().map(|r| r.to_bits()));
    out.extend(
        s.velocity()
            .iter()
            .flat_map(|u| [u.x.to_bits(), u.y.to_bits()]),
    );
    out
}

/// Largest |u| of the last computed velocity field (to make sure the flow is not at rest, where
/// every copy would agree trivially).
fn max_speed<C: Collision, F: Forcing>(s: &Solver<C, F>) -> f64 {
    s.velocity().iter().map(|u| u.norm()).fold(0.0, f64::max)
}

/// Runs `make(Simd::Auto)` and `make(Simd::Baseline)` side by side for `steps` steps, comparing
/// populations and moments bitwise after `steps / 2` (the moments pass on one AA parity) and
/// after `steps` (odd: the other parity).
fn assert_bitwise<C: Collision, F: Forcing>(
    what: &str,
    steps: u64,
    make: impl Fn(Simd) -> Solver<C, F>,
) {
    let mut a = make(Simd::Auto);
    let mut b = make(Simd::Baseline);
    assert_eq!((a.simd(), b.simd()), (Simd::Auto, Simd::Baseline));
    for n in [steps / 2, steps - steps / 2] {
        a.run(n).unwrap();
        b.run(n).unwrap();
        a.compute_macroscopic();
        b.compute_macroscopic();
        assert!(max_speed(&a) > 1e-4, "{what}: the flow is at rest");
        assert!(
            bits(&a) == bits(&b),
            "{what}, step {}: populations or moments differ between Simd::Auto ({}) and \
             Simd::Baseline ({}); both copies of the cell loops are compiled from one source with \
             correctly rounded mul_add and no reassociation, so they must agree bit for bit",
            a.time_step(),
            a.kernel_isa(),
            b.kernel_isa(),
        );
    }
}

/// A force field that varies from node to node (so every lane of a vector sees other values).
fn ripple(k: usize) -> Vec2 {
    Vec2::new(2e-6 * (1 + k % 7) as f64, -1e-6 * (k % 5) as f64)
}

#[test]
fn auto_selects_the_avx2_fma_copy_where_the_cpu_has_it() {
    let s = Solver::new(Lattice::periodic(9, 5), Bgk::new(0.8).unwrap(), NoForce).unwrap();
    assert_eq!(s.simd(), Simd::Auto, "Simd::Auto is the default");
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        assert!(
            s.kernel_isa().contains("fma"),
            "Simd::Auto on a CPU with AVX2 and FMA runs {}",
            s.kernel_isa()
        );
        let wide = ["avx2+fma", "avx512f+fma"];
        assert!(wide.contains(&s.kernel_isa()), "{}", s.kernel_isa());
    }
    let b = s.with_simd(Simd::Baseline);
    let static_fma = cfg!(target_feature = "fma");
    assert_eq!(
        b.kernel_isa() == "baseline",
        !static_fma,
        "Simd::Baseline runs the build's copy: {}",
        b.kernel_isa()
    );
}

#[test]
fn trt_guo_zou_he_channel_is_bitwise_identical() {
    // 61 nodes wide: not a multiple of the vector width (4 or 8), so the remainder loop runs too.
    let lat = Lattice::channel(61, 23, false);
    assert_bitwise("TRT + Guo, Zou–He channel 61 × 23", 301, |simd| {
        let mut s = Solver::new(lat, Trt::with_tau(0.7).unwrap(), Guo)
            .unwrap()
            .with_simd(simd)
            .with_threads(Threads::Serial);
        s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
            .unwrap();
        s.add_boundary(Box::new(ZouHeWall::new(Edge::North, Vec2::new(0.01, 0.0))))
            .unwrap();
        s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, 0.03, &lat)))
            .unwrap();
        s.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
            .unwrap();
        for (k, f) in s.body_force_mut().iter_mut().enumerate() {
            *f = ripple(k);
        }
        s
    });
}

#[test]
fn bgk_guo_bounce_back_channel_is_bitwise_identical() {
    let lat = Lattice::channel(37, 19, true);
    assert_bitwise("BGK + Guo, bounce-back channel 37 × 19", 300, |simd| {
        let mut s = Solver::new(lat, Bgk::new(0.62).unwrap(), Guo)
            .unwrap()
            .with_simd(simd)
            .with_threads(Threads::Serial);
        s.add_boundary(Box::new(BounceBack::no_slip(Edge::South)))
            .unwrap();
        s.add_boundary(Box::new(BounceBack::new(Edge::North, Vec2::new(0.02, 0.0))))
            .unwrap();
        for (k, f) in s.body_force_mut().iter_mut().enumerate() {
            *f = ripple(k) * 10.0;
        }
        s
    });
}

#[test]
fn unforced_periodic_flows_with_and_without_prefetch_are_bitwise_identical() {
    // 203 nodes wide: wider than the prefetch distance, so the prefetching kernel's hints fall
    // inside the row. The second run turns prefetching on for both copies.
    for (lat, prefetch_min_bytes) in [
        (Lattice::periodic(29, 13), usize::MAX),
        (Lattice::periodic(203, 11), 0),
    ] {
        let init = |i: usize, j: usize| {
            (
                1.0 + 0.01 * ((3 * i + j) % 7) as f64,
                Vec2::new(0.03 * ((i * j) % 3) as f64, -0.02 * (j % 5) as f64),
            )
        };
        let what = format!("BGK, no force, periodic {} × {}", lat.nx, lat.ny);
        assert_bitwise(&what, 201, |simd| {
            let mut s = Solver::new(lat, Bgk::new(0.9).unwrap(), NoForce)
                .unwrap()
                .with_simd(simd)
                .with_threads(Threads::Serial);
            s.set_prefetch_min_bytes(prefetch_min_bytes);
            s.initialize_equilibrium(init).unwrap();
            s
        });
        let what = format!("TRT Λ = 1/4, no force, periodic {} × {}", lat.nx, lat.ny);
        assert_bitwise(&what, 201, |simd| {
            let mut s = Solver::new(lat, Trt::new(0.9, 0.25).unwrap(), NoForce)
                .unwrap()
                .with_simd(simd)
                .with_threads(Threads::Serial);
            s.set_prefetch_min_bytes(prefetch_min_bytes);
            s.initialize_equilibrium(init).unwrap();
            s
        });
    }
}

#[cfg(feature = "parallel")]
#[test]
fn rayon_runs_are_bitwise_identical_across_copies() {
    let lat = Lattice::channel(61, 23, false);
    assert_bitwise("TRT + Guo, Zou–He channel 61 × 23, rayon", 201, |simd| {
        let mut s = Solver::new(lat, Trt::with_tau(0.7).unwrap(), Guo)
            .unwrap()
            .with_simd(simd)
            .with_threads(Threads::Rayon);
        // Small lattice: force the rayon path.
        s.set_parallel_min_nodes(0);
        s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
            .unwrap();
        s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
            .unwrap();
        s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, 0.03, &lat)))
            .unwrap();
        s.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
            .unwrap();
        for (k, f) in s.body_force_mut().iter_mut().enumerate() {
            *f = ripple(k);
        }
        s
    });
}
