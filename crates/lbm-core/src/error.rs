//! Errors of the lattice Boltzmann solver.

use thiserror::Error;

/// What can go wrong when building or stepping a [`Solver`](crate::Solver).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum LbmError {
    /// The relaxation time is at or below ½ (negative viscosity) or above the measured stable range.
    #[error("relaxation time tau = {tau} is outside the accepted range ({min}, {max}]")]
    RelaxationTime {
        /// The value given.
        tau: f64,
        /// Exclusive lower limit (½: ν = (τ − ½)/3 must be positive).
        min: f64,
        /// Inclusive upper limit.
        max: f64,
    },
    /// The TRT magic parameter Λ must be positive and finite.
    #[error("TRT magic parameter lambda = {lambda} must be positive and finite")]
    MagicParameter {
        /// The value given.
        lambda: f64,
    },
    /// A prescribed or initial velocity exceeds the lattice Mach limit.
    #[error(
        "lattice Mach number {mach:.4} (|u| = {speed:.4e}) of {what} exceeds the limit {limit}"
    )]
    MachNumber {
        /// Which input carried the velocity.
        what: &'static str,
        /// |u| in lattice units.
        speed: f64,
        /// |u|/c_s.
        mach: f64,
        /// The accepted maximum of |u|/c_s.
        limit: f64,
    },
    /// The grid is too small for the boundaries chosen.
    #[error("grid {nx} × {ny} is too small: {reason}")]
    GridTooSmall {
        /// Nodes along x.
        nx: usize,
        /// Nodes along y.
        ny: usize,
        /// Why.
        reason: String,
    },
    /// A boundary is attached to an edge of a periodic axis, or two boundaries claim one edge.
    #[error("boundary `{name}` on the {edge:?} edge: {reason}")]
    BoundaryConflict {
        /// Boundary name.
        name: &'static str,
        /// Edge it was attached to.
        edge: crate::boundary::Edge,
        /// What is wrong.
        reason: &'static str,
    },
    /// An edge of a non-periodic axis has no boundary.
    #[error("the {edge:?} edge lies on a non-periodic axis but has no boundary condition")]
    MissingBoundary {
        /// The open edge.
        edge: crate::boundary::Edge,
    },
    /// A field given by the caller has the wrong length.
    #[error("{what} has {got} entries, expected {expected}")]
    LengthMismatch {
        /// Which field.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The lattice size.
        expected: usize,
    },
    /// A population or macroscopic value is not finite (or density is not positive).
    #[error("non-finite or non-positive density/velocity at node ({x}, {y}) at step {step}")]
    NonFinite {
        /// Step counter when detected.
        step: u64,
        /// Node x index.
        x: usize,
        /// Node y index.
        y: usize,
    },
    /// The density left the accepted band |ρ/ρ₀ − 1| ≤ limit (ρ₀ = 1): the flow is no longer weakly
    /// compressible, so its velocity field is not a solution of the incompressible equations the
    /// scheme approximates (compressibility error O(Δρ/ρ₀)). Occurs for creeping flows at large τ,
    /// whose pressure drop Δp ~ μU/L gives Δρ/ρ₀ ~ Ma²/Re, for a boundary that leaks or injects
    /// mass, and in the last steps before a blow-up.
    #[error(
        "density {rho:.6} at node ({x}, {y}) at step {step} deviates from rho0 = 1 by more than the \
         limit {limit} (weakly compressible regime |rho - 1| <= limit)"
    )]
    DensityDeviation {
        /// Step counter when detected.
        step: u64,
        /// Node x index.
        x: usize,
        /// Node y index.
        y: usize,
        /// The density found.
        rho: f64,
        /// The accepted maximum of |ρ − 1|.
        limit: f64,
    },
    /// A run-time limit given to the solver (Mach or density limit) is not in its accepted range.
    #[error("{name} = {value} is invalid: must be {accepted}")]
    InvalidLimit {
        /// Which setter (`"mach_limit"`, `"density_limit"`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// The accepted range, in words.
        accepted: &'static str,
    },
    /// A boundary condition that is linearly unstable with the chosen collision operator at this τ
    /// (see [`crate::boundary::BGK_ZOU_HE_TAU_MIN`]). Refused when the boundary is attached or the
    /// boundaries are prepared, unless [`Solver::set_boundary_stability_check`](crate::Solver::set_boundary_stability_check)
    /// turned the check off.
    #[error(
        "boundary `{name}` on the {edge:?} edge with BGK at tau = {tau:e}: the Zou–He on-node \
         conditions are unstable with BGK below tau = {min_tau:e} (measured; accepted tau >= \
         {min_tau:e}); use TRT (Trt::with_tau), which is stable there, a larger tau, or halfway \
         bounce-back walls"
    )]
    UnstableBoundary {
        /// Boundary name.
        name: &'static str,
        /// Edge it was attached to.
        edge: crate::boundary::Edge,
        /// The relaxation time of the solver.
        tau: f64,
        /// The smallest τ at which the boundary is accepted with this collision operator.
        min_tau: f64,
    },
    /// A restored state does not fit this solver.
    #[error("checkpoint does not fit this solver: {0}")]
    StateMismatch(String),
}
