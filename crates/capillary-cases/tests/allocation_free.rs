//! The coupled step allocates nothing: over 1 000 steps after a warm-up (the buffers grow to their working size
//! during the first steps), the global allocator counts zero allocations and reallocations, for the study's
//! default scene (a cell over a soft particle: two explicit membranes, contact, bonds), the rigid adhering
//! particle (probe loads on a rigid body, the non-penetration constraint) and the periodic cell train (four
//! cells, contact pairs, the periodic seam and the body-force drive).
//!
//! Each scene is run on one thread and on a team of two (`lbm_core::Team`: the fluid's rows and the stencil build
//! split over two threads, whose jobs must not allocate either).
//!
//! One test in this binary: the allocator's counters are global, so nothing else may run beside it.

use capillary_cases::scene::{BuildOptions, Scene};
use capillary_cases::scenes;
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

#[test]
fn a_thousand_coupled_steps_allocate_nothing() {
    for name in [
        "cell_over_soft_particle",
        "cell_over_adhering_particle",
        "periodic_cell_train",
    ] {
        for team in [1, 2] {
            let cfg = scenes::find(name)
                .expect("registered scene")
                .config()
                .expect("embedded config");
            let opts = BuildOptions {
                team: (team > 1).then(|| std::sync::Arc::new(lbm_core::Team::new(team).unwrap())),
                ..BuildOptions::default()
            };
            let mut s = Scene::build(&cfg, &opts).expect("scene builds");
            for _ in 0..200 {
                s.step().expect("warm-up step");
            }
            let region = Region::new(GLOBAL);
            for _ in 0..1000 {
                s.step().expect("coupled step");
            }
            let c = region.change();
            assert!(
                c.allocations == 0 && c.reallocations == 0,
                "{name} (team of {team}): 1000 coupled steps after the warm-up made {} allocations and {} \
             reallocations ({} bytes): a stage allocates per step",
                c.allocations,
                c.reallocations,
                c.bytes_allocated
            );
        }
    }
}
