//! MLUPS of the fused D2Q9 step (BGK/TRT × with/without Guo force, 1 and 2 threads) beside a
//! memory-roofline probe measured in the same run.
//!
//! Run: `cargo bench -p lbm-core --features parallel --bench step`. Domains: 600 × 60 (the
//! study's channel at N_H = 60, cache-resident), 2000 × 1000 and 4000 × 2000 (memory-bound).
//! The roofline is an in-place scale of the nine f64 arrays of a 4000 × 2000 population storage
//! (`PdfField`: the kernel's layout and huge pages), all nine streams at once row by row (the
//! memory pattern of the AA step: 144 B per node, no write-allocate), reported in Mcell/s.
//!
//! Group `open_channel` (the scenes' fluid at N_H = 30: 301 × 31, BGK τ = 1, Guo force, parabolic Zou–He inlet,
//! pressure outlet, Zou–He walls, one thread): the step alone and the step then the moment pass
//! (`compute_macroscopic`), what a coupled step asks of the fluid. Run it alone with
//! `cargo bench -p lbm-core --features parallel --bench step -- open_channel`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use lbm_core::{
    Bgk, Collision, Forcing, Guo, Lattice, NoForce, PdfField, Solver, Threads, Trt, Vec2,
};
use std::hint::black_box;

const SIZES: [(usize, usize); 3] = [(600, 60), (2000, 1000), (4000, 2000)];

fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .expect("thread pool")
}

fn solver<C: Collision, F: Forcing>(c: C, f: F, nx: usize, ny: usize) -> Solver<C, F> {
    let mut s = Solver::new(Lattice::periodic(nx, ny), c, f).expect("solver");
    s.set_check_interval(0);
    s.set_parallel_min_nodes(0); // measure the thread choice as given
    if F::ENABLED {
        s.body_force_mut().fill(Vec2::new(1e-7, 0.0));
    }
    s
}

fn bench_kind<C: Collision, F: Forcing>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    c: C,
    f: F,
) {
    for (nx, ny) in SIZES {
        for threads in [1usize, 2] {
            let p = pool(threads);
            let mut s = solver(c, f, nx, ny).with_threads(if threads == 1 {
                Threads::Serial
            } else {
                Threads::Rayon
            });
            g.throughput(Throughput::Elements((nx * ny) as u64));
            g.bench_with_input(
                BenchmarkId::new(format!("{name}/{threads}t"), format!("{nx}x{ny}")),
                &(),
                |b, _| p.install(|| b.iter(|| s.step().expect("step"))),
            );
        }
    }
}

fn roofline(c: &mut Criterion) {
    let (nx, ny) = (4000usize, 2000usize);
    // The kernel's own population storage (nine arrays, huge pages, staggered), all nine
    // streams updated simultaneously row by row as the AA step does (stream.c's `update9`).
    let mut field = PdfField::new(&Lattice::periodic(nx, ny));
    let w = field.stride();
    let mut g = c.benchmark_group("roofline_update9");
    g.throughput(Throughput::Elements((nx * ny) as u64));
    for threads in [1usize, 2] {
        let p = pool(threads);
        g.bench_function(format!("{threads}t"), |b| {
            p.install(|| {
                b.iter(|| {
                    use rayon::prelude::*;
                    let scale = black_box(1.000_000_1);
                    let [a0, a1, a2, a3, a4, a5, a6, a7, a8] = field.arrays_mut();
                    (
                        a0.par_chunks_mut(w),
                        a1.par_chunks_mut(w),
                        a2.par_chunks_mut(w),
                        a3.par_chunks_mut(w),
                        a4.par_chunks_mut(w),
                        a5.par_chunks_mut(w),
                        a6.par_chunks_mut(w),
                        a7.par_chunks_mut(w),
                        a8.par_chunks_mut(w),
                    )
                        .into_par_iter()
                        .with_min_len(4)
                        .for_each(|(r0, r1, r2, r3, r4, r5, r6, r7, r8)| {
                            let n = r0.len();
                            let (r1, r2, r3, r4) =
                                (&mut r1[..n], &mut r2[..n], &mut r3[..n], &mut r4[..n]);
                            let (r5, r6, r7, r8) =
                                (&mut r5[..n], &mut r6[..n], &mut r7[..n], &mut r8[..n]);
                            for i in 0..n {
                                r0[i] *= scale;
                                r1[i] *= scale;
                                r2[i] *= scale;
                                r3[i] *= scale;
                                r4[i] *= scale;
                                r5[i] *= scale;
                                r6[i] *= scale;
                                r7[i] *= scale;
                                r8[i] *= scale;
                            }
                        });
                })
            })
        });
    }
    g.finish();
}

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("d2q9_step");
    g.sample_size(10);
    bench_kind(&mut g, "bgk", Bgk::new(0.8).unwrap(), NoForce);
    bench_kind(&mut g, "bgk_guo", Bgk::new(0.8).unwrap(), Guo);
    bench_kind(&mut g, "trt", Trt::with_tau(0.8).unwrap(), NoForce);
    bench_kind(&mut g, "trt_guo", Trt::with_tau(0.8).unwrap(), Guo);
    g.finish();
}

fn open_channel(c: &mut Criterion) {
    use lbm_core::boundary::{Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
    let (nx, ny) = (301usize, 31usize);
    let make = || {
        let lat = Lattice::channel(nx, ny, false);
        let mut s = Solver::new(lat, Bgk::new(1.0).unwrap(), Guo)
            .expect("solver")
            .with_threads(Threads::Serial);
        s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, 0.01, &lat)))
            .expect("inlet");
        s.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
            .expect("outlet");
        s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
            .expect("wall");
        s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
            .expect("wall");
        s.set_check_interval(0);
        s.body_force_mut().fill(Vec2::new(1e-7, 0.0));
        s
    };
    let mut g = c.benchmark_group("open_channel");
    g.throughput(Throughput::Elements((nx * ny) as u64));
    let mut s = make();
    g.bench_function("step", |b| b.iter(|| s.step().expect("step")));
    let mut s = make();
    g.bench_function("step_then_moments", |b| {
        b.iter(|| {
            s.step().expect("step");
            s.compute_macroscopic();
            black_box(s.density()[0])
        })
    });
    g.finish();
}

criterion_group!(benches, roofline, steps, open_channel);
criterion_main!(benches);
