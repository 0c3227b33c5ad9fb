//! Criterion benches: internal force evaluation and one integration step per vertex (100–10,000 vertices), and
//! the binned repulsion search for two bodies in contact.
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use membrane::repulsion::{RepulsionParams, RepulsionScratch, accumulate_repulsion};
use membrane::{
    AreaPenalty, Bending, ForceModel, IntegratorParams, Membrane, Mesh, Pt2, Stretching, Vec2,
    shapes,
};
use std::hint::black_box;

fn cell(n: usize) -> Membrane {
    // Circle with unit spacing: radius n / 2π.
    let r = n as f64 / std::f64::consts::TAU;
    let mesh = Mesh::from_reference(shapes::circle_n(Pt2::origin(), r, n).unwrap()).unwrap();
    let mut m = Membrane::new(mesh, 1.0, IntegratorParams::default())
        .unwrap()
        .with_model(Stretching::new(0.01).unwrap())
        .unwrap()
        .with_model(Bending::new(1e-4).unwrap())
        .unwrap()
        .with_model(AreaPenalty::default())
        .unwrap();
    // Deform slightly so no force short-cuts apply.
    let x: Vec<Pt2> = m
        .positions()
        .iter()
        .map(|p| Pt2::new(p.x * 1.01, p.y * 0.99))
        .collect();
    m.set_positions(&x).unwrap();
    m
}

fn forces(c: &mut Criterion) {
    let mut g = c.benchmark_group("internal_forces");
    for &n in &[100usize, 1_000, 10_000] {
        let m = cell(n);
        let mut f = vec![Vec2::zeros(); n];
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                f.iter_mut().for_each(|v| *v = Vec2::zeros());
                for model in m.models() {
                    model.accumulate_forces(m.mesh(), m.positions(), &mut f);
                }
                black_box(&f);
            })
        });
    }
    g.finish();
}

fn step(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    for &n in &[100usize, 1_000, 10_000] {
        let mut m = cell(n);
        let u = vec![Vec2::zeros(); n];
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                black_box(m.step(&u).unwrap());
            })
        });
    }
    g.finish();
}

fn repulsion(c: &mut Criterion) {
    let mut g = c.benchmark_group("repulsion_two_bodies_in_contact");
    for &n in &[100usize, 1_000, 10_000] {
        let r = n as f64 / std::f64::consts::TAU;
        let a = shapes::circle_n(Pt2::origin(), r, n).unwrap();
        let b = shapes::circle_n(Pt2::new(2.0 * r + 1.0, 0.0), r, n).unwrap();
        let mut fa = vec![Vec2::zeros(); n];
        let mut fb = vec![Vec2::zeros(); n];
        let params = RepulsionParams::default();
        let mut scratch = RepulsionScratch::new();
        g.throughput(Throughput::Elements(2 * n as u64));
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |bch, _| {
            bch.iter(|| {
                let rep =
                    accumulate_repulsion(&a, &mut fa, &b, &mut fb, &params, &mut scratch).unwrap();
                black_box(rep);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, forces, step, repulsion);
criterion_main!(benches);
