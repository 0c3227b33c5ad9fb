//! Quick MLUPS probe: `cargo run --release -p lbm-core --features parallel --example kernel_timing NX NY STEPS THREADS`.
//! Prints the median MLUPS of the BGK step without force over five repetitions (criterion's
//! bench `step` is the reference measurement; this is for quick side-by-side runs with peers).

use lbm_core::{Bgk, Lattice, NoForce, Solver, Threads};
use std::time::Instant;

fn main() {
    let a: Vec<usize> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("integer argument"))
        .collect();
    let (nx, ny, steps, threads) = (
        a.first().copied().unwrap_or(4000),
        a.get(1).copied().unwrap_or(2000),
        a.get(2).copied().unwrap_or(20),
        a.get(3).copied().unwrap_or(2),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    let mut s = Solver::new(
        Lattice::periodic(nx, ny),
        Bgk::new(0.8).expect("tau"),
        NoForce,
    )
    .expect("solver")
    .with_threads(if threads == 1 {
        Threads::Serial
    } else {
        Threads::Rayon
    });
    s.set_check_interval(0);
    let mut runs = Vec::new();
    pool.install(|| {
        s.run(2).expect("warm-up");
        for _ in 0..5 {
            let t = Instant::now();
            s.run(steps as u64).expect("run");
            runs.push((nx * ny * steps) as f64 / t.elapsed().as_secs_f64() / 1e6);
        }
    });
    let mut sorted = runs.clone();
    sorted.sort_by(f64::total_cmp);
    println!(
        "RESULT lbm-core bgk nx={nx} ny={ny} threads={threads} mlups={:.1} runs={runs:.1?}",
        sorted[2]
    );
}
