//! One kinetics step (`update` + `accumulate_forces`) for 10 to 10 000 ligands.
//!
//! Setup: a flat chain of n vertices at gap 15 above the wall (in the capture window, stretch 2.5 with
//! y_cr = 25, λ = 12.5), one ligand per vertex (fraction 0), Dembo rates with k_on Δt ≈ 0.02 and
//! k_off Δt ≈ 0.01, so about two thirds are bound in steady state and most ligands draw every step.
//! Seeded, allocation-free in the measured loop.

use adhesion_kinetics::{
    BondPopulation, BondSpring, CounterRng, Dembo, KineticsMode, Ligand, Pt2, Substrate, Vec2,
};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

fn setup(n: usize, mode: KineticsMode<Dembo>) -> (BondPopulation<Dembo>, Vec<Pt2>, Substrate) {
    let spring = BondSpring::with_half_rest_length(0.01, 25.0).unwrap();
    let vertices: Vec<Pt2> = (0..n).map(|i| Pt2::new(i as f64, 15.0)).collect();
    let ligands: Vec<Ligand> = (0..n)
        .map(|i| Ligand::new(i as u64, i, 0.0).unwrap())
        .collect();
    let pop = BondPopulation::new(mode, spring, ligands, n, 7).unwrap();
    (pop, vertices, Substrate::bottom(0.0).unwrap())
}

fn kinetics(c: &mut Criterion) {
    let law = Dembo::new(0.02, 0.01, 0.0, 1.0).unwrap();
    let mut group = c.benchmark_group("kinetics_step");
    for &n in &[10usize, 100, 1_000, 10_000] {
        group.throughput(Throughput::Elements(n as u64));
        for (name, mode) in [
            ("dembo", KineticsMode::Kinetic(law)),
            ("permanent", KineticsMode::Permanent),
        ] {
            let (mut pop, vertices, substrate) = setup(n, mode);
            let mut forces = vec![Vec2::zeros(); n];
            let mut step = 0u64;
            // Reach the steady bound fraction before measuring.
            for _ in 0..300 {
                pop.update(step, 1.0, &vertices, &substrate).unwrap();
                step += 1;
            }
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    let r = pop
                        .update(step, 1.0, black_box(&vertices), &substrate)
                        .unwrap();
                    step += 1;
                    pop.accumulate_forces(&vertices, &substrate, &mut forces)
                        .unwrap();
                    black_box(r)
                })
            });
        }
    }
    group.finish();
}

/// Cost of one counter-based draw (seek to (stream, step) + one u64), the floor of a kinetic ligand step.
fn counter_draw(c: &mut Criterion) {
    let rng = CounterRng::new(42);
    let mut step = 0u64;
    c.bench_function("counter_draw", |b| {
        b.iter(|| {
            step += 1;
            black_box(rng.uniform(black_box(7), step))
        })
    });
}

criterion_group!(benches, kinetics, counter_draw);
criterion_main!(benches);
