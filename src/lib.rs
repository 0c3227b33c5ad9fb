//! # capillary
//!
//! Validated physics libraries for simulating deformable blood cells and drug-carrier particles
//! in narrow capillaries, after Coclite, Pascazio, de Tullio & Decuzzi, *Predicting the vascular
//! adhesion of deformable drug carriers in narrow capillaries traversed by blood cells*
//! (J. Fluids Struct.; arXiv:2210.06043).
//!
//! This root crate re-exports the workspace's crates and hosts the `capillary` command-line
//! program, the cross-crate validation tests, benchmarks and examples.
//!
//! | crate | what it owns |
//! | --- | --- |
//! | [`lbm_core`] | D2Q9 lattice Boltzmann fluid: BGK/TRT, Guo forcing, Zou–He and bounce-back boundaries |
//! | [`ibm_mls`] | moving-least-squares immersed-boundary transfer, direct forcing, probe-sampled loads |
//! | [`membrane`] | 2D elastic membranes: stretching, bending, area penalty, repulsion, cell shapes |
//! | [`adhesion_kinetics`] | stochastic, force-dependent ligand–receptor bonds |
//! | [`rigid_body`] | 2D rigid carriers: free, fixed or prescribed |
//! | [`capillary_cases`] | the study's scenes: coupling, configs in physical units, observables, output |
#![cfg_attr(docsrs, feature(doc_cfg))]

pub mod atlas;
pub mod cluster;

/// The model document, `docs/model.md`: every formula the crates implement, the study's parameters and each
/// assumption made where the study is silent, with references. The crate docs cite it by section
/// ("docs/model.md §6.1").
pub mod model {
    #![doc = include_str!("../docs/model.md")]
}

pub use adhesion_kinetics;
pub use capillary_cases;
pub use ibm_mls;
pub use lbm_core;
pub use membrane;
pub use rigid_body;

/// The types most programs start from.
pub mod prelude {
    pub use lbm_core::boundary::{BounceBack, Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
    pub use lbm_core::{Bgk, Guo, Lattice, NoForce, Solver, Threads, Trt, Vec2};
}
