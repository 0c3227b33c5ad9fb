//! # membrane — 2D elastic membranes as closed vertex chains
//!
//! Mechanics of the deformable bodies of the capillary study (Coclite, Pascazio, de Tullio, Decuzzi, arXiv
//! 2210.06043): red-cell sections and soft particles are closed chains of vertices with edge stretching, vertex
//! bending and an enclosed-area penalty (docs/model.md §6.1), advanced by the study's explicit vertex integrator
//! (docs/model.md §6.2), plus the study's short-range repulsion between bodies and against a flat wall. No fluid and
//! no immersed boundary here: a coupling crate interpolates the fluid velocity at the vertices, fills the
//! external-force buffer and exposes element markers to `ibm-mls`.
//!
//! ## Modules
//! - [`mesh`]: [`Mesh`], topology + stress-free reference (rest lengths, rest turning angles, rest area); chain
//!   validation (typed errors for < 3 vertices, zero-length edges, clockwise/zero area, self-intersection).
//! - [`force_model`]: the [`ForceModel`] trait (adds, never overwrites) and the serialisable [`Model`] enum.
//! - [`spring`] ([`Stretching`], [`StiffnessConvention`]), [`bending`] ([`Bending`], the study's law, not an
//!   exact gradient; [`ExactBending`]), [`area`] ([`AreaPenalty`]).
//! - [`repulsion`]: vertex–vertex repulsion between two bodies with a binned search, and a flat wall.
//! - [`integrator`]: parameters, stability number, sub-stepping; [`membrane`]: [`Membrane`], state and step.
//! - [`shapes`]: circle, ellipse, biconcave (Pozrikidis, with optional thickness rescaling to 0.481), rectangle.
//! - [`diagnostics`]: perimeter, area, centroid, δp, Taylor deformation, inclination, reduced area, energy.
//! - [`geometry`]: polygon helpers (shoelace area, turning angles, intersection search).
//!
//! ## Units and conventions
//! Unit-agnostic; documented in lattice units as the workspace uses them (Δx = Δt = 1, ρ₀ = 1). Vertices are
//! counter-clockwise (positive shoelace area); edge i joins vertex i to i + 1 mod n; the outward normal of edge
//! a → b is (t_y, −t_x). Stiffness: k_s per the study's literal law F = −k_s (l − l₀) r/l, or as a tension
//! modulus (k_e = K_s/l₀), see [`StiffnessConvention`]; k_a dimensionless with p_ref = 1/3 \[assumption\];
//! bending k_b a force (study's law) or an energy ([`ExactBending`]).
//!
//! ## The step
//! [`Membrane::step`]`(u_fluid)`: per sub-step, clear and recompute the internal forces, then
//! x ← x + u δt + (Δt/2m_v)(F_int + F_ext) δt; after the sub-steps, ẋ by the second-order backward formula,
//! x_prev ← x(t), and the external-force buffer is cleared. With one sub-step this is the study's
//! x(t+Δt) = x + uΔt + ½F/m Δt². The stability number S = λΔt²/(4 m_v s) is computed up front
//! ([`integrator`]): S ≥ 1 is an error or is sub-stepped automatically, never a silent blow-up.
//!
//! ## Features
//! - `serde`: `Serialize`/`Deserialize` for [`Mesh`], [`Membrane`] (built-in models; custom boxed models are
//!   skipped and must be re-attached), the models, parameters and diagnostics (forwards `nalgebra/serde-serialize`).
//!
//! ## Example
//! ```
//! use membrane::{shapes, AreaPenalty, IntegratorParams, Membrane, Mesh, Pt2, Stretching, Vec2};
//!
//! // A circular cell of radius 10 Δx, vertices 1 Δx apart, k_s = 0.01, k_a = 1, p_ref = 1/3.
//! let mesh = Mesh::from_reference(shapes::circle(Pt2::new(0.0, 0.0), 10.0, 1.0)?)?;
//! let mut cell = Membrane::new(mesh, 1.0, IntegratorParams::default())?
//!     .with_model(Stretching::new(0.01)?)?
//!     .with_model(AreaPenalty::default())?;
//! assert!(cell.stability().stability_number < 1.0);
//!
//! // Pull vertex 0 outwards for one step in a quiescent fluid.
//! cell.external_forces_mut()[0] += Vec2::new(1e-3, 0.0);
//! let still = vec![Vec2::zeros(); cell.len()];
//! cell.step(&still)?;
//! assert!(cell.positions()[0].x > 10.0);
//! assert!(cell.external_forces().iter().all(|f| f.norm() == 0.0)); // cleared by the step
//! println!("delta p = {:e}", cell.diagnostics().stretch_ratio);
//! # Ok::<(), membrane::MembraneError>(())
//! ```
#![cfg_attr(docsrs, feature(doc_cfg))]

pub mod area;
pub mod bending;
pub mod diagnostics;
pub mod error;
pub mod force_model;
pub mod geometry;
pub mod integrator;
pub mod membrane;
pub mod mesh;
pub mod repulsion;
pub mod shapes;
pub mod spring;

/// 2D vector (forces, velocities, displacements); the workspace-wide alias.
pub type Vec2 = nalgebra::Vector2<f64>;
/// 2D point (vertex positions); the workspace-wide alias.
pub type Pt2 = nalgebra::Point2<f64>;

pub use area::AreaPenalty;
pub use bending::{Bending, BendingWeights, ExactBending};
pub use diagnostics::Diagnostics;
pub use error::MembraneError;
pub use force_model::{ForceModel, Model};
pub use integrator::{IntegratorParams, StabilityInfo, StabilityPolicy, StepReport};
pub use membrane::Membrane;
pub use mesh::Mesh;
pub use repulsion::{
    RepulsionParams, RepulsionReport, RepulsionScratch, Truncation, Wall, accumulate_repulsion,
    accumulate_wall_repulsion,
};
pub use shapes::BiconcaveThickness;
pub use spring::{StiffnessConvention, Stretching};

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
