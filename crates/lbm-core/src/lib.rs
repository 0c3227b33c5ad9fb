//! # lbm-core — a validated, bandwidth-bound D2Q9 lattice Boltzmann solver
//!
//! A 2D lattice Boltzmann solver for weakly compressible, low-Mach flows, written for the
//! capillary workspace (the model of Coclite, Pascazio, de Tullio & Decuzzi, J. Fluids Struct.)
//! and usable on its own.
//!
//! * **Lattice**: D2Q9 ([`d2q9`]), numbering of the study (docs/model.md §3.1).
//! * **Collision**: [`Bgk`] and [`Trt`] (magic parameter Λ, default 3/16) behind the
//!   [`Collision`] trait, monomorphised in the cell loop.
//! * **Forcing**: [`Guo`] (Hermite form, consistent with TRT's two rates) or [`NoForce`] (no force
//!   code compiled in). The body-force density is a dense field the caller fills each step; the
//!   reported velocity is ρu = Σ f_i e_i + F/2.
//! * **Boundaries** ([`boundary`]): Zou–He velocity (any per-node profile, parabolic helper),
//!   pressure and on-node walls (resting or moving), a corner rule, halfway bounce-back, a
//!   convective outflow ([`boundary::ConvectiveOutflow`]), and periodic axes; attached boundaries
//!   can be changed during a run ([`Solver::boundary_mut`]: ramped inflow, new outlet density).
//! * **Kernel**: fused collide–stream, in-place AA pattern, structure of arrays, vectorised along
//!   rows and parallel over rows with rayon ([`Threads`]) or, on lattices too small for rayon's pool,
//!   on a [`Team`] of threads that spin between jobs ([`Solver::with_team`]); 144 B of memory traffic per node update,
//!   no allocation per step; serial and parallel runs are bitwise identical. On Linux the
//!   population storage asks for transparent huge pages, and large lattices are streamed with
//!   software prefetches ([`Solver::set_prefetch_min_bytes`]); both change no value. The cell
//!   loops pick their instruction set at run time ([`Simd`]: AVX2 + FMA on x86-64 CPUs that have
//!   them, whatever the build flags), with bitwise identical results.
//! * **Macroscopic fields**: density, pressure, velocity, deviatoric stress from the
//!   non-equilibrium populations (with the force correction).
//! * **Errors** ([`LbmError`]): τ out of range, Mach number too high, density outside the weakly
//!   compressible band, grid too small, missing or conflicting boundaries, Zou–He boundaries with
//!   BGK below τ = 0.565 (linearly unstable there, measured: [`boundary::BGK_ZOU_HE_TAU_MIN`]; use
//!   [`Trt`]), non-finite values (with the step and the node).
//!
//! ## Units and conventions
//! Lattice units throughout: Δx = Δt = 1, reference density ρ₀ = 1, c_s² = 1/3, pressure
//! p = c_s² ρ, kinematic viscosity ν = (τ − ½)/3. Node (i, j) sits at (i, j); dense fields are
//! indexed `j · nx + i`. Conversion from physical units is in [`units`].
//!
//! ## Example: force-driven channel
//! ```
//! use lbm_core::{Bgk, Guo, Lattice, Solver, Vec2};
//! use lbm_core::boundary::{Edge, ZouHeWall};
//!
//! let (nx, ny, tau) = (4, 21, 0.8);
//! let mut s = Solver::new(Lattice::channel(nx, ny, true), Bgk::new(tau)?, Guo)?;
//! s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))?;
//! s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))?;
//! let (h, u_max) = ((ny - 1) as f64, 0.01);
//! let nu = (tau - 0.5) / 3.0;
//! s.body_force_mut().fill(Vec2::new(8.0 * nu * u_max / (h * h), 0.0));
//! s.run(8000)?;
//! s.compute_macroscopic();
//! let centre = s.velocity()[s.lattice().index(0, ny / 2)].x;
//! assert!((centre - u_max).abs() < 1e-5 * u_max, "centre-line velocity {centre} vs u_max");
//! # Ok::<(), lbm_core::LbmError>(())
//! ```
//!
//! ## Features
//! * `parallel` — enables `Threads::Rayon` (rayon over rows). The choice stays a run-time
//!   argument; without the feature only [`Threads::Serial`] exists.
//! * `serde` — `Serialize`/`Deserialize` on [`SolverState`], [`PdfField`], [`Lattice`], the
//!   collision operators and the unit converter, for checkpoints.
#![cfg_attr(docsrs, feature(doc_cfg))]

pub mod boundary;
pub mod collision;
pub mod d2q9;
pub mod derived;
mod error;
mod field;
pub mod forcing;
mod kernel;
mod lattice;
mod parallel;
mod simd;
mod solver;
pub mod team;
pub mod units;

pub use collision::{Bgk, Collision, Rates, Trt};
pub use error::LbmError;
pub use field::PdfField;
pub use forcing::{Forcing, Guo, NoForce};
pub use lattice::Lattice;
pub use parallel::Threads;
pub use simd::Simd;
pub use solver::{
    DEFAULT_CHECK_INTERVAL, DEFAULT_DENSITY_LIMIT, DEFAULT_MACH_LIMIT, DEFAULT_PARALLEL_MIN_NODES,
    DEFAULT_PREFETCH_MIN_BYTES, Solver, SolverState,
};
pub use team::Team;

/// 2D vector of f64 (nalgebra), used for velocities and forces.
pub type Vec2 = nalgebra::Vector2<f64>;
