//! # capillary-cases
//!
//! Scenes of a deformable blood cell meeting an adhering drug carrier in a narrow capillary, after Coclite,
//! Pascazio, de Tullio & Decuzzi (J. Fluids Struct., arXiv 2210.06043): physical-unit configuration, the
//! Table-1-form parameter table, observables, output (CSV, JSON, PNG, VTK) and — in `coupling/` and `scene` —
//! the glue between the five physics crates.
//!
//! ## Units and conventions
//!
//! - Configs ([`config::SceneConfig`]) are TOML in SI: `phys_*` fields carry units in their docs; dimensionless
//!   groups (Ca, σ̃, ratios) are unprefixed. Unknown keys are rejected.
//! - The only conversion point is [`lbm_core::units::UnitConverter`] (docs/model.md §2.1). The simulated Reynolds
//!   number `lattice.simulated_re` may be raised above the study's 10⁻² for speed: the capillary number, the bond
//!   stiffness relative to the viscous scale `σ/(μ u_max)` and the kinetic rates times `H/u_max` stay fixed.
//! - Time is reported as `t u_max/H`; lengths in observables as multiples of `H`.
//! - Geometry: channel `0 ≤ x ≤ L`, `0 ≤ y ≤ H`, inlet at `x = 0`, the particle on the lower wall `y = 0`.
//!
//! ## Modules
//!
//! | module | content |
//! | --- | --- |
//! | [`coupler`] | the coupler over any number of bodies, its step order (the recipe), probes |
//! | [`builder`] | channel scenes (open or periodic) with any number of cells and particles, in lattice units |
//! | [`config`] | scene configuration, TOML loading, validation with named fields and ranges |
//! | [`resolved`] | every lattice-unit number of a validated scene, computed once; the study's dimensionless groups |
//! | [`table`] | parameter table (SI / lattice / dimensionless + stability numbers) of a resolved scene, Markdown and CSV |
//! | [`observables`] | δp, r, N_L/N_L,0, time series and summary |
//! | [`output`] | run directory, atomic writes, PNG figures, VTK `.vti`/`.vtp`/`.pvd` |
//! | [`provenance`] | code version, git commit and configuration hash carried by every output |
//! | [`scenes`] | registry of scenes with embedded default TOMLs |
//! | [`sweep`] | sweep definitions (any field an axis) and the study's matrix |
//! | [`phase`] | the swept-off phase diagram: bisection per row with seed repeats, Wilson intervals, boundary |
//!
//! ## Features
//!
//! - `plots` (off by default; the `capillary` program turns it on): the PNG figures (`timeseries.png`,
//!   `shapes.png`, the sweep overviews), drawn with plotters and the bundled DejaVu Sans (`assets/`, with its
//!   licence). Without it everything else is built and written as usual (tables, time series, summary, VTK,
//!   checkpoints) and the figures are skipped, whatever `output.png` says; `output::plot` is absent.
//! - The fluid kernel always has lbm-core's `parallel` feature (`Threads::Rayon`); sweeps run cases in parallel.
//!
//! ## Example
//!
//! ```
//! use capillary_cases::{config::SceneConfig, table::ParameterTable, DEFAULT_SCENE_TOML};
//! let cfg = SceneConfig::from_toml_str(DEFAULT_SCENE_TOML, "<embedded>").unwrap();
//! let conv = cfg.validate().unwrap();
//! let table = ParameterTable::new(&cfg, &conv).unwrap();
//! assert!(table.to_markdown().contains("Ca = ρνu_max/k_s"));
//! assert!(table.stability.iter().all(|s| s.ok()));
//! ```
#![cfg_attr(docsrs, feature(doc_cfg))]

pub mod builder;
pub mod config;
pub mod coupler;
pub mod coupling;
pub mod error;
pub mod observables;
pub mod output;
pub mod phase;
pub mod provenance;
pub mod resolved;
pub mod run;
pub mod scene;
pub mod scenes;
pub mod sweep;
pub mod table;

pub use error::{CasesError, PhysicsError};

/// The default scene of `capillary run`, embedded: a circular cell over a soft adhering particle, h/b = 0.25
/// (`cell_over_soft_particle`; its numerical settings and their measured limits are in the TOML header and the
/// crate README).
pub const DEFAULT_SCENE_TOML: &str = include_str!("../scenes/cell_over_soft_particle.toml");
