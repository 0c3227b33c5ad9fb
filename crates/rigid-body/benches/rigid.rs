//! Per-step cost of a rigid body's marker work: world-marker update (positions, velocities v + ω × r, normals) and
//! load accumulation (force and torque about the centroid) for 100–10,000 markers, plus one full `integrate`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rigid_body::{Pt2, RigidBody2, Shape2, Vec2};
use std::f64::consts::PI;
use std::hint::black_box;

fn body_with_markers(n: usize) -> RigidBody2 {
    let r = 50.0;
    RigidBody2::builder(Shape2::disk(r).unwrap())
        .density(1.1)
        .centroid(Pt2::new(100.0, 60.0))
        .velocity(Vec2::new(1e-3, -2e-4))
        .omega(1e-4)
        .spacing(2.0 * PI * r / n as f64)
        .build()
        .unwrap()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("rigid_markers");
    for n in [100usize, 1_000, 10_000] {
        let mut body = body_with_markers(n);
        assert_eq!(body.markers().len(), n);
        // Deterministic loads (no RNG needed).
        let forces: Vec<Vec2> = (0..n)
            .map(|l| Vec2::new((l as f64 * 0.37).sin(), (l as f64 * 0.11).cos()) * 1e-6)
            .collect();
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new("update_markers", n), &n, |b, _| {
            b.iter(|| {
                body.update_markers();
                black_box(body.marker_velocities()[0]);
            })
        });
        g.bench_with_input(
            BenchmarkId::new("accumulate_marker_forces", n),
            &n,
            |b, _| {
                b.iter(|| {
                    body.accumulate_marker_forces(black_box(&forces)).unwrap();
                    black_box(body.torque());
                })
            },
        );
        g.bench_with_input(
            BenchmarkId::new("accumulate_and_integrate", n),
            &n,
            |b, _| {
                b.iter(|| {
                    body.accumulate_marker_forces(black_box(&forces)).unwrap();
                    black_box(body.integrate(1.0).unwrap());
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
