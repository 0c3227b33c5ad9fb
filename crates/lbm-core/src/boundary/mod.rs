//! Boundary conditions, applied once per step to the populations that streamed in from outside.
//!
//! Boundaries are trait objects ([`Boundary`]) attached to one of the four [`Edge`]s of a
//! non-periodic axis. After the fused collide–stream kernel, the solver applies first the
//! boundaries of the y-normal edges (south, north), then those of the x-normal edges (west,
//! east). Each one overwrites, at its nodes, the post-streaming populations f_i with e_i
//! pointing into the domain (the "unknowns"), reading the others.
//!
//! # Corners
//! When both axes are non-periodic, the south and north boundaries must be walls
//! ([`ZouHeWall`] or [`BounceBack`]). An on-node wall ([`ZouHeWall`]) owns the two corner nodes
//! of its edge and treats them with the corner rule of [`zou_he`] (bounce-back of the
//! non-equilibrium part plus a buried pair fixed by the density of the diagonal neighbour); the
//! x-normal boundaries then act on the rows in between. A halfway wall ([`BounceBack`]) lies
//! half a spacing outside its row, so the x-normal boundaries act on every row, after it.
//!
//! # Outflow
//! [`ZouHePressure`] fixes the density (and a zero tangential velocity) on its edge: it reflects pressure waves
//! with coefficient −1. [`ConvectiveOutflow`] extrapolates the unknown populations with the convective
//! (Orlanski-type radiation) condition ∂f/∂t + U ∂f/∂n = 0 and lets waves and vortices leave (see there for the
//! measured reflection).
//!
//! # Changing a boundary during a run
//! [`Solver::boundary_mut`](crate::Solver::boundary_mut)`::<B>(edge)` returns the attached boundary as its
//! concrete type: ramp an inflow ([`ZouHeVelocity::set_scale`]), change a profile
//! ([`ZouHeVelocity::profile_mut`]), an outlet density ([`ZouHePressure::set_density`]) or a wall velocity
//! ([`ZouHeWall::set_velocity`]). The solver re-validates (span, profile length, Mach number) before the next step.
//!
//! # Stability with BGK near τ = ½
//! The Zou–He conditions ([`ZouHeWall`], [`ZouHeVelocity`], [`ZouHePressure`]) are linearly unstable
//! with BGK for τ below [`BGK_ZOU_HE_TAU_MIN`] (measured; see there): the solver refuses them with
//! [`LbmError::UnstableBoundary`]. TRT and halfway bounce-back ([`BounceBack`]) are stable there.
//!
//! # Body force at boundary nodes
//! With Guo forcing the reported velocity is u = (Σ f e + F/2)/ρ, so Zou–He boundaries impose
//! Σ f e = ρ u_w − F/2 at nodes that carry a body force F (docs/model.md §4, last paragraph).

mod bounce_back;
mod convective;
pub mod zou_he;

pub use bounce_back::BounceBack;
pub use convective::ConvectiveOutflow;
pub use zou_he::{BGK_ZOU_HE_TAU_MIN, ZouHePressure, ZouHeVelocity, ZouHeWall};

use crate::{Lattice, LbmError, PdfField, Vec2};

/// One of the four edges of the lattice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Edge {
    /// `i = 0`, inward normal +x.
    West,
    /// `i = nx − 1`, inward normal −x.
    East,
    /// `j = 0`, inward normal +y.
    South,
    /// `j = ny − 1`, inward normal −y.
    North,
}

impl Edge {
    /// All four edges.
    pub const ALL: [Edge; 4] = [Edge::West, Edge::East, Edge::South, Edge::North];

    /// Inward unit normal as integer vector.
    pub fn inward_normal(self) -> [i32; 2] {
        match self {
            Edge::West => [1, 0],
            Edge::East => [-1, 0],
            Edge::South => [0, 1],
            Edge::North => [0, -1],
        }
    }

    /// Unit tangent (+x for south/north, +y for west/east).
    pub fn tangent(self) -> [i32; 2] {
        match self {
            Edge::West | Edge::East => [0, 1],
            Edge::South | Edge::North => [1, 0],
        }
    }

    /// Whether the edge is normal to x (west or east).
    pub fn is_x_normal(self) -> bool {
        matches!(self, Edge::West | Edge::East)
    }

    /// Number of nodes along the edge.
    pub fn len(self, lattice: &Lattice) -> usize {
        if self.is_x_normal() {
            lattice.ny
        } else {
            lattice.nx
        }
    }

    /// Lattice node `(i, j)` of the `k`-th node along the edge (k counts along the tangent).
    pub fn node(self, lattice: &Lattice, k: usize) -> (usize, usize) {
        match self {
            Edge::West => (0, k),
            Edge::East => (lattice.nx - 1, k),
            Edge::South => (k, 0),
            Edge::North => (k, lattice.ny - 1),
        }
    }

    /// Whether the axis this edge closes is periodic in `lattice`.
    pub fn on_periodic_axis(self, lattice: &Lattice) -> bool {
        if self.is_x_normal() {
            lattice.periodic_x
        } else {
            lattice.periodic_y
        }
    }
}

/// Where a boundary sits relative to its row of nodes (decides who owns corner nodes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoundaryKind {
    /// A wall on the boundary nodes themselves (Zou–He no-slip or moving wall).
    OnNodeWall,
    /// A wall half a spacing outside the boundary nodes (bounce-back).
    HalfwayWall,
    /// An inflow or outflow (velocity or pressure) boundary.
    Open,
}

/// The nodes of an edge a boundary acts on, fixed by the solver from the other boundaries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeSpan {
    /// First node index along the edge.
    pub start: usize,
    /// One past the last node index along the edge.
    pub end: usize,
    /// Whether node `start` (resp. `end − 1`) is a corner this boundary treats with the corner rule.
    pub corners: [bool; 2],
}

/// A boundary condition on one edge.
///
/// `Any` is a supertrait so that the solver can hand an attached boundary back as its concrete type
/// ([`Solver::boundary`](crate::Solver::boundary), [`Solver::boundary_mut`](crate::Solver::boundary_mut)); every
/// `'static` type satisfies it. After `boundary_mut` the solver calls [`Boundary::rebuild`] again before its next
/// step, so `rebuild` must keep any time history a boundary carries when the lattice and span are unchanged.
pub trait Boundary: std::any::Any + Send + Sync {
    /// Short name for errors and reports.
    fn name(&self) -> &'static str;
    /// The edge it is attached to.
    fn edge(&self) -> Edge;
    /// Wall on the nodes, wall half a spacing out, or open boundary.
    fn kind(&self) -> BoundaryKind;
    /// Largest speed it prescribes (lattice units), for the Mach-number check.
    fn max_speed(&self) -> f64 {
        0.0
    }
    /// Smallest relaxation time τ at which this boundary is linearly stable with a single-relaxation-time
    /// (BGK) collision, if it has one (measured; `None`: no such limit known). The solver refuses the
    /// boundary below it with [`LbmError::UnstableBoundary`]; TRT is not affected.
    fn bgk_tau_min(&self) -> Option<f64> {
        None
    }
    /// Called by the solver when the boundary is attached: check it fits `lattice` and store
    /// the span of edge nodes it acts on.
    fn rebuild(&mut self, lattice: &Lattice, span: EdgeSpan) -> Result<(), LbmError>;
    /// Overwrite the unknown post-streaming populations at its nodes. `force` is the body-force
    /// density field (index `j·nx + i`), used for the force-corrected momentum constraint.
    fn apply(&mut self, pdfs: &mut PdfField, force: &[Vec2], lattice: &Lattice);
}

/// Check a prescribed velocity profile has one entry per edge node.
pub(crate) fn check_profile_len(
    name: &'static str,
    edge: Edge,
    lattice: &Lattice,
    len: usize,
) -> Result<(), LbmError> {
    let _ = name;
    if len != edge.len(lattice) {
        return Err(LbmError::LengthMismatch {
            what: "boundary velocity profile",
            got: len,
            expected: edge.len(lattice),
        });
    }
    Ok(())
}
