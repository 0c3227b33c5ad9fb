//! # ibm-mls: moving-least-squares immersed boundary for 2D lattices
//!
//! Couples Lagrangian bodies (closed vertex chains with markers at element centroids) to an Eulerian node grid:
//!
//! - **Kernels** ([`Kernel`]): MLS shape functions with the linear basis (1, x, y) on the 3×3 node block
//!   (Vanella & Balaras 2009, J. Comput. Phys. 228:6617), with an [`Exponential`] (α = 0.3, r_w = 1.5 Δx, default)
//!   or [`CubicSpline`] (r_w = 1.6 Δx) weight, their x and y derivatives; and the classic tensor-product
//!   [`Roma3`] (Roma, Grotberg & Peskin 1999) and [`Peskin4`] (Peskin 2002) functions behind the same trait.
//! - **Transfer** ([`Ibm`]): a support cache rebuilt once per step serves interpolation U = Σ φ_k u_k and spreading
//!   f_k += c_l φ_k F_l, its exact transpose scaled by c_l = ds_l/Δx ([`Spreading::Plain`]) or by the Pinelli/Favier
//!   ε correction ([`Spreading::Epsilon`], solved with faer).
//! - **Direct forcing** (Favier, Revell & Pinelli 2014, J. Comput. Phys. 261:145) for velocity-prescribing bodies:
//!   F_l = γ ρ (U^d − U) with γ = 2 (half-shift under Guo forcing, default) or γ = 1 (predictor–corrector), and
//!   multi-direct iterations; plain spreading of given forces for force-prescribing bodies (membranes).
//!   See [`DirectForcingScheme`] for which velocity to pass.
//! - **Loads**: the study's normal-probe method, F_l = (−p n + τ·n) l sampled 1.2 Δx along the outward normal
//!   ([`probe_loads_into`]; optionally integrated over the probe contour with the momentum flux,
//!   [`ProbeIntegration`]), and the direct-forcing reaction ([`Ibm::reactions_into`]).
//! - **Marker retraction** (Breugem 2012): markers on the chain offset inwards by r_d ([`offset_chain`],
//!   [`MarkerSet::fixed_retracted`], measured r_d in [`RETRACTION_MLS_EXPONENTIAL`]) so that the diffuse interface
//!   sits on the true surface.
//!
//! ## Units and conventions
//! Lattice units throughout: Δx = Δt = 1, ρ0 = 1, c_s² = 1/3, p = c_s² ρ. Node (i, j) sits at (i, j), flat index
//! `j·nx + i`; non-periodic axes have on-node walls at the first and last node and span \[0, n − 1\]; periodic axes
//! wrap (positions may be given unwrapped). Grid force fields are force densities (per node = per unit volume) and
//! every function **adds** to them. Marker forces F_l are force densities on the fluid; the force of marker l on the
//! fluid is c_l F_l Δx (per unit depth), and the force **on the body** is its opposite. Bodies are counter-clockwise
//! chains: the outward normal of edge a → b is (t_y, −t_x).
//!
//! The grid crosses the crate boundary as borrowed views ([`GridView`], [`GridForceMut`]); bodies as the
//! [`LagrangianBody`] trait, which this crate owns. No dependency on any other crate of the workspace (unless the
//! optional `lbm-core` feature is enabled). A rigid body of `capillary-rigid-body` gets its adapter from that
//! crate's `ibm` feature (`rigid_body::ibm::RigidMarkers`).
//!
//! ## Validation (measured; see VALIDATION.md in the crate directory)
//! Property tests: partition of unity, linear reproduction, derivative identities, exact linear fields and
//! gradients (MLS everywhere, walls included), adjointness and force/torque conservation of spreading. A direct-forced
//! cylinder: one plain pass leaves ≈ ½ of the slip, 10 multi-direct iterations ≤ 1.2 × 10⁻², ε spreading removes a
//! uniform slip exactly. Probe loads exact for linear pressure, 0.2 % for a potential vortex's viscous torque.
//! Schäfer–Turek 2D-1 (C_D 5.57–5.59) with lbm-core: with the markers on the surface both load methods err at first
//! order in Δx/D (N_D = 40: probe −4.8 %, reaction +5.4 %). Retracting the markers by
//! [`RETRACTION_MLS_EXPONENTIAL`] = 0.5 Δx ([`MarkerSet::fixed_retracted`], [`offset_chain`]; the value that
//! cancels the first-order term across resolutions) and keeping the Mach number low (u_max ∝ 1/N_D) gives a
//! reaction C_D of 5.558, 5.548, 5.550 at N_D = 20, 30, 40 (within 0.4 % of the range; a CI test asserts 2 % at
//! N_D = 20), and 5.49 by the probe tractions integrated over the probe contour
//! ([`ProbeIntegration::ProbeContour`]); the study's element rule stays 7–11 % low at these resolutions.
//!
//! ## Features
//! - `serde`: `Serialize`/`Deserialize` on parameters and small value types (forwards `nalgebra/serde-serialize`).
//! - `lbm-core`: `impl From<lbm_core::Lattice> for GridShape` (the one dependency on another workspace crate,
//!   optional; [`GridShape::new`] takes the same four values without it).
//!
//! ## Example
//! ```
//! use ibm_mls::{circle_vertices, GridShape, GridView, GridForceMut, Ibm, IbmConfig, MarkerSet, MlsExponential,
//!               LagrangianBody, Pt2, Vec2};
//! let shape = GridShape { nx: 40, ny: 30, periodic_x: true, periodic_y: false };
//! let rho = vec![1.0; shape.len()];
//! let u = vec![Vec2::new(0.05, 0.0); shape.len()];       // unforced velocity u* of the current populations
//! let mut force = vec![Vec2::zeros(); shape.len()];
//! // A fixed cylinder of radius 5 lu, markers 1.3 lu apart; 5 multi-direct iterations.
//! let mut body = MarkerSet::fixed_from_chain(&circle_vertices(Pt2::new(20.0, 15.0), 5.0, 24, 0.0))?;
//! let mut ibm = Ibm::new(MlsExponential::default(), IbmConfig { iterations: 5, ..IbmConfig::default() })?;
//! let grid = GridView { shape, rho: &rho, u: &u };
//! let report = ibm.couple(&mut [&mut body], &grid, &mut GridForceMut { shape, force: &mut force })?;
//! assert!(report.max_slip < 0.1 * 0.05);                  // post-force slip below 10% of the stream velocity
//! let drag: Vec2 = body.reactions.iter().sum();           // force on the body (reaction method)
//! assert!(drag.x > 0.0);
//! # Ok::<(), ibm_mls::IbmError>(())
//! ```
#![cfg_attr(docsrs, feature(doc_cfg))]

mod body;
mod epsilon;
mod error;
mod grid;
mod ibm;
mod kernel;
mod parallel;
mod probe;
mod weight;

pub use body::{
    Element, LagrangianBody, MarkerForcing, MarkerSet, RETRACTION_BREUGEM,
    RETRACTION_MLS_EXPONENTIAL, chain_elements, chain_elements_into, chain_signed_area,
    circle_vertices, offset_chain, offset_chain_into, split_to_vertices, total_force_and_torque,
};
pub use error::IbmError;
pub use grid::{CS2, GridForceMut, GridShape, GridView};
pub use ibm::{DirectForcingScheme, ForcingReport, Ibm, IbmConfig, Spreading};
pub use kernel::{Kernel, MAX_SUPPORT, Mls, Peskin4, Roma3, Stencil, StencilGradient};
pub use parallel::{MAX_PARTS, PartRunner};
pub use probe::{
    ElementLoad, FieldSample, LoadReport, Mat2, ProbeIntegration, ProbeParams, element_probe_load,
    probe_load_point, probe_loads_into, sample, sample_velocity,
};
pub use weight::{CubicSpline, Exponential, WeightFunction};

/// 2D vector, nalgebra `Vector2<f64>` (the workspace-wide alias).
pub type Vec2 = nalgebra::Vector2<f64>;
/// 2D point, nalgebra `Point2<f64>` (the workspace-wide alias).
pub type Pt2 = nalgebra::Point2<f64>;
/// MLS with the exponential weight (α = 0.3, r_w = 1.5 Δx): the default kernel of the workspace.
pub type MlsExponential = Mls<Exponential>;
/// MLS with the cubic-spline weight (r_w = 1.6 Δx).
pub type MlsCubic = Mls<CubicSpline>;
