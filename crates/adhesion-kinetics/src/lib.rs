//! Stochastic, force-dependent ligand–receptor bond kinetics between a body and flat receptor-coated walls
//! (docs/model.md §6.4, §7), with counter-based random draws that make every run reproducible bitwise.
//!
//! # Scope
//! Stands alone: no fluid, no membrane. It takes the body's vertex positions (a closed counter-clockwise chain,
//! docs/model.md §5.1) and returns forces. Per body, a [`BondPopulation`] holds the ligand sites ([`Ligand`]: an
//! element index and a fraction along it, chosen by a ligand density with [`ligands_from_density`]), their
//! bond states and the rate law; a [`Substrate`] is a list of straight receptor-bearing [`Wall`]s (either
//! channel wall, or any line).
//!
//! # Model
//! - Bond length `y` = gap from the ligand site to the wall along the wall normal (centroid-to-wall gap when the
//!   fraction is ½ [assumption, docs/model.md §6.4]). Formation only for `0 ≤ y < y_cr` (y_cr = 25 nm in the
//!   study).
//! - Spring force on the body `F = −σ (y − λ) n`, n the wall normal into the fluid, λ = y_cr/2
//!   ([`BondSpring`]), split to the element's vertices: a stretched bond pulls the body toward the wall.
//! - Rates behind the [`RateLaw`] trait: [`Dembo`] (slip, ideal, catch via σ versus σ_ts), [`Bell`],
//!   [`ConstantRates`], or a run-time choice [`RateModel`]; per-step probabilities `P = 1 − exp(−kΔt)`,
//!   with `kΔt` bounded by a documented accuracy limit ([`KineticsOptions::max_k_dt`]).
//! - Modes ([`KineticsMode`]): `Kinetic(law)`, `Permanent` (infinite strength, the study's σ = ∞: bonds form
//!   when in range and never break, no rates), `Off` (nothing at all).
//!
//! # Units
//! Unit-agnostic: any consistent set of length, time and energy. Rates [1/time], lengths \[length\], σ
//! [force/length = energy/length²], k_BT \[energy\], γ \[length\], forces \[force\]. In the coupled solver these are
//! lattice units (docs/model.md §2.1: σ_lu = σ̃ ν_lu²/N_H, rates × Δt_SI).
//!
//! # Reproducibility
//! The uniform used by ligand `id` at step `n` depends only on `(seed, id, n)` (ChaCha8 keyed by the kinetics seed,
//! stream = id, word position 2n; see [`rng`]). Decisions are taken on the state at the start of a step and
//! committed together. So histories do not depend on ligand order or thread count, and
//! [`PopulationState`] (seed + bonds + counters, serde) is the whole dynamic state.
//!
//! # Anatomy of a step
//! ```
//! use adhesion_kinetics::*;
//!
//! // A 2 × 0.5 particle (20 elements on its base) resting 12.5 above the bottom wall y = 0.
//! let n = 20;
//! let mut v: Vec<Pt2> = (0..=n).map(|i| Pt2::new(2.0 * i as f64 / n as f64, 12.5)).collect();
//! v.push(Pt2::new(2.0, 13.0));
//! v.push(Pt2::new(0.0, 13.0)); // closed CCW chain: base left→right, then the top
//! let n_elements = v.len();
//!
//! let spring = BondSpring::with_half_rest_length(1.0, 25.0)?; // σ, y_cr; λ = 12.5
//! let law = Dembo::new(8.5e-3, 1e-6, 0.5, 20.0)?; // k_f0, k_r0 [1/time], σ_ts, k_BT
//! let ligands = ligands_from_density(0..n, 0.5, LigandPattern::Regular, 0.5)?; // base only, ρ_L = ½
//! let substrate = Substrate::bottom(0.0)?;
//! let mut pop = BondPopulation::new(KineticsMode::Kinetic(law), spring, ligands, n_elements, 42)?;
//! assert_eq!(pop.bind_in_range(&v, &substrate)?, 10); // base bonds start closed
//!
//! let mut forces = vec![Vec2::zeros(); n_elements];
//! for step in 0..100 {
//!     v.iter_mut().for_each(|p| p.y += 0.01); // the body drifts away from the wall
//!     let report = pop.update(step, 1.0, &v, &substrate)?;
//!     forces.iter_mut().for_each(|f| *f = Vec2::zeros());
//!     pop.accumulate_forces(&v, &substrate, &mut forces)?; // adds
//!     assert_eq!(report.n_bound, pop.n_bound());
//! }
//! let fy: f64 = forces.iter().map(|f| f.y).sum();
//! assert!(pop.n_bound() == 0 || fy < 0.0, "stretched bonds pull the particle toward the wall");
//! # Ok::<(), AdhesionError>(())
//! ```
//!
//! # Features
//! - `serde`: `Serialize`/`Deserialize` on parameters, walls, ligands, modes, events and [`PopulationState`]
//!   (and `nalgebra/serde-serialize`).
#![cfg_attr(docsrs, feature(doc_cfg))]

pub mod error;
pub mod events;
pub mod ligand;
pub mod population;
pub mod rate_law;
pub mod rng;
pub mod spring;
pub mod substrate;

pub use error::AdhesionError;
pub use events::{BondEvent, EventKind, EventLog, StepReport};
pub use ligand::{Ligand, LigandPattern, ligands_along_path, ligands_from_density};
pub use population::{
    BondGeometry, BondPopulation, BondState, KineticsMode, KineticsOptions, PopulationState,
};
pub use rate_law::{Bell, BondRegime, ConstantRates, Dembo, RateLaw, RateModel, step_probability};
pub use rng::CounterRng;
pub use spring::BondSpring;
pub use substrate::{Substrate, Wall};

/// 2-D vector of `f64` (nalgebra), shared with the other crates of the workspace.
pub type Vec2 = nalgebra::Vector2<f64>;
/// 2-D point of `f64` (nalgebra), shared with the other crates of the workspace.
pub type Pt2 = nalgebra::Point2<f64>;

/// Compiles and runs the README example as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
