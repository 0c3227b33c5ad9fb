//! Per-marker cost of the IBM kernels: support rebuild, interpolation, spreading, direct forcing (one coupled pass)
//! and probe loads, for each kernel, on 300 and 3000 markers (circles of radius 16 lu, 100 markers each, on a
//! 512 × 256 grid). Throughput is reported in markers per second.
//!
//! Run briefly: `cargo bench -p ibm-mls -- --warm-up-time 1 --measurement-time 3`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use ibm_mls::{
    Element, GridForceMut, GridShape, GridView, Ibm, IbmConfig, Kernel, MarkerSet, MlsCubic,
    MlsExponential, Peskin4, ProbeParams, Pt2, Roma3, Vec2, chain_elements, circle_vertices,
    probe_loads_into,
};
use std::hint::black_box;

const SHAPE: GridShape = GridShape {
    nx: 512,
    ny: 256,
    periodic_x: true,
    periodic_y: false,
};

fn bodies(n_markers: usize) -> (Vec<MarkerSet>, Vec<Element>) {
    let per = 100;
    let mut sets = Vec::new();
    let mut elements = Vec::new();
    for b in 0..n_markers / per {
        let c = Pt2::new(
            20.0 + 40.0 * (b % 12) as f64 + 0.3,
            20.0 + 40.0 * (b / 12) as f64 + 0.7,
        );
        let v = circle_vertices(c, 16.0, per, 0.05 * b as f64);
        sets.push(MarkerSet::fixed_from_chain(&v).unwrap());
        elements.extend(chain_elements(&v).unwrap());
    }
    (sets, elements)
}

fn fields() -> (Vec<f64>, Vec<Vec2>) {
    let n = SHAPE.len();
    let rho = (0..n)
        .map(|k| 1.0 + 1e-3 * ((k % 97) as f64 / 97.0))
        .collect();
    let u = (0..n)
        .map(|k| Vec2::new(0.05 + 1e-3 * ((k % 13) as f64), 1e-3 * ((k % 7) as f64)))
        .collect();
    (rho, u)
}

fn bench_kernel<K: Kernel>(c: &mut Criterion, kernel: K) {
    let (rho, u) = fields();
    let mut force = vec![Vec2::zeros(); SHAPE.len()];
    let mut g = c.benchmark_group(K::NAME);
    for n in [300usize, 3000] {
        let (mut sets, elements) = bodies(n);
        let pos: Vec<Pt2> = sets
            .iter()
            .flat_map(|s| s.positions.iter().copied())
            .collect();
        let ds: Vec<f64> = sets.iter().flat_map(|s| s.ds.iter().copied()).collect();
        let marker_f: Vec<Vec2> = (0..n)
            .map(|l| Vec2::new((l as f64).sin(), (l as f64).cos()) * 1e-3)
            .collect();
        let mut ibm = Ibm::new(kernel, IbmConfig::default()).unwrap();
        ibm.rebuild(&pos, &ds, SHAPE).unwrap();
        let mut out = vec![Vec2::zeros(); n];
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(BenchmarkId::new("rebuild", n), |b| {
            b.iter(|| ibm.rebuild(black_box(&pos), &ds, SHAPE).unwrap())
        });
        g.bench_function(BenchmarkId::new("interpolate", n), |b| {
            b.iter(|| {
                ibm.interpolate_vector_into(&SHAPE, black_box(&u), &mut out)
                    .unwrap()
            })
        });
        g.bench_function(BenchmarkId::new("spread", n), |b| {
            b.iter(|| {
                ibm.spread_into(
                    black_box(&marker_f),
                    &mut GridForceMut {
                        shape: SHAPE,
                        force: &mut force,
                    },
                )
                .unwrap()
            })
        });
        let grid = GridView {
            shape: SHAPE,
            rho: &rho,
            u: &u,
        };
        g.bench_function(BenchmarkId::new("couple_direct_forcing_1it", n), |b| {
            b.iter(|| {
                let mut refs: Vec<&mut dyn ibm_mls::LagrangianBody> = sets
                    .iter_mut()
                    .map(|s| s as &mut dyn ibm_mls::LagrangianBody)
                    .collect();
                ibm.couple(
                    &mut refs,
                    &grid,
                    &mut GridForceMut {
                        shape: SHAPE,
                        force: &mut force,
                    },
                )
                .unwrap()
            })
        });
        let mut ibm3 = Ibm::new(
            kernel,
            IbmConfig {
                iterations: 3,
                ..IbmConfig::default()
            },
        )
        .unwrap();
        g.bench_function(BenchmarkId::new("couple_direct_forcing_3it", n), |b| {
            b.iter(|| {
                let mut refs: Vec<&mut dyn ibm_mls::LagrangianBody> = sets
                    .iter_mut()
                    .map(|s| s as &mut dyn ibm_mls::LagrangianBody)
                    .collect();
                ibm3.couple(
                    &mut refs,
                    &grid,
                    &mut GridForceMut {
                        shape: SHAPE,
                        force: &mut force,
                    },
                )
                .unwrap()
            })
        });
        let params = ProbeParams::new(0.05).unwrap();
        let mut loads = vec![Default::default(); elements.len()];
        g.bench_function(BenchmarkId::new("probe_loads", n), |b| {
            b.iter(|| {
                probe_loads_into(
                    &kernel,
                    &grid,
                    black_box(&elements),
                    None,
                    &params,
                    Pt2::origin(),
                    &mut loads,
                )
                .unwrap()
            })
        });
    }
    g.finish();
}

fn benches(c: &mut Criterion) {
    bench_kernel(c, MlsExponential::default());
    bench_kernel(c, MlsCubic::default());
    bench_kernel(c, Roma3);
    bench_kernel(c, Peskin4);
}

criterion_group!(ibm, benches);
criterion_main!(ibm);
