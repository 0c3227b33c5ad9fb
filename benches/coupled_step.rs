//! Cost of one coupled step: a scene without bodies against lbm-core's own step on the same lattice, and the
//! study's scenes — the default (a cell over a soft adhering particle), the rigid adhering particle and the
//! periodic train of four cells — with each scene's split by stage (the coupler's own stage timer over
//! 5 000 steps after the measurement, printed beside criterion's figures), each on one thread (`team_1`) and on a
//! team of two (`team_2`, `lbm_core::Team`: the fluid's rows and the stencil build split over two threads).
//!
//! `cargo bench -p capillary-sim --bench coupled_step -- --warm-up-time 1 --measurement-time 3`. A scene builds
//! only what it needs (no IBM, no kinetics in a plain channel), so `scene/channel_poiseuille` should match
//! `lbm_core/same_lattice`. docs/performance.md ("The coupled step") has the measured figures.

use capillary::capillary_cases::scene::{BuildOptions, Scene};
use capillary::capillary_cases::scenes;
use capillary::lbm_core::boundary::{Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
use capillary::lbm_core::{Bgk, Guo, Solver, Team};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::sync::Arc;

fn scene(name: &str) -> Scene {
    scene_on(name, 1)
}

fn scene_on(name: &str, team: usize) -> Scene {
    let cfg = scenes::find(name)
        .expect("registered scene")
        .config()
        .expect("embedded config");
    let opts = BuildOptions {
        team: (team > 1).then(|| Arc::new(Team::new(team).expect("team starts"))),
        ..BuildOptions::default()
    };
    Scene::build(&cfg, &opts).expect("scene builds")
}

fn plain_channel(c: &mut Criterion) {
    let mut s = scene("channel_poiseuille");
    let lat = s.fluid().lattice();
    let tau = s.units().tau();
    let u_max = s.units().u_max();
    let mut bare = Solver::new(lat, Bgk::new(tau).expect("tau"), Guo).expect("solver");
    bare.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
        .expect("south");
    bare.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
        .expect("north");
    bare.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, u_max, &lat)))
        .expect("inlet");
    bare.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
        .expect("outlet");
    let mut g = c.benchmark_group("plain_channel");
    g.throughput(Throughput::Elements(lat.len() as u64));
    g.bench_function("scene/channel_poiseuille", |b| {
        b.iter(|| s.step().expect("scene step"))
    });
    g.bench_function("lbm_core/same_lattice", |b| {
        b.iter(|| bare.step().expect("fluid step"))
    });
    g.finish();
}

fn study_scenes(c: &mut Criterion) {
    let mut g = c.benchmark_group("study_scene");
    g.sample_size(20);
    for name in [
        "cell_over_soft_particle",
        "cell_over_adhering_particle",
        "periodic_cell_train",
    ] {
        for team in [1, 2] {
            let mut s = scene_on(name, team);
            g.throughput(Throughput::Elements(s.fluid().lattice().len() as u64));
            g.bench_function(format!("scene/{name}/team_{team}"), |b| {
                b.iter(|| s.step().expect("scene step"))
            });
            // the split by stage of the same scene, continued
            s.coupler_mut().enable_profile();
            let steps = 5_000;
            for _ in 0..steps {
                s.step().expect("scene step");
            }
            let stages = s.coupler().profile().expect("profiling on");
            let total: f64 = stages.iter().map(|(_, t)| t).sum();
            let split: Vec<String> = stages
                .iter()
                .map(|(stage, t)| {
                    format!(
                        "{stage} {:.1} µs ({:.0} %)",
                        1e6 * t / steps as f64,
                        100.0 * t / total
                    )
                })
                .collect();
            println!(
                "{name} (team of {team}): {:.1} µs per step: {}",
                1e6 * total / steps as f64,
                split.join(", ")
            );
        }
    }
    g.finish();
}

criterion_group!(benches, plain_channel, study_scenes);
criterion_main!(benches);
