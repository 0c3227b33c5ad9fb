//! Quick MLUPS probe: `cargo run --release -p lbm-core --features parallel --example kernel_timing NX NY STEPS THREADS`.
//! Prints the median MLUPS of the BGK step without force over five repetitions of STEPS steps
//! (criterion's bench `step` is the reference measurement; this is for quick side-by-side runs
//! with peers), and the medians of the even and odd AA steps timed one by one (each step
//! includes its periodic ghost exchange).

use lbm_core::{Bgk, Lattice, NoForce, Solver, Threads};
use std::time::Instant;

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[s.len() / 2]
}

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
    let (mut even, mut odd) = (Vec::new(), Vec::new());
    let nodes = (nx * ny) as f64;
    pool.install(|| {
        s.run(2).expect("warm-up");
        for _ in 0..5 {
            let t = Instant::now();
            s.run(steps as u64).expect("run");
            runs.push(nodes * steps as f64 / t.elapsed().as_secs_f64() / 1e6);
        }
        for _ in 0..steps.max(2) {
            let is_odd = s.pdfs().is_swapped();
            let t = Instant::now();
            s.step().expect("step");
            let m = nodes / t.elapsed().as_secs_f64() / 1e6;
            if is_odd { odd.push(m) } else { even.push(m) }
        }
    });
    println!(
        "RESULT lbm-core bgk nx={nx} ny={ny} threads={threads} mlups={:.1} runs={runs:.1?} even={:.1} odd={:.1}",
        median(&runs),
        median(&even),
        median(&odd)
    );
}
