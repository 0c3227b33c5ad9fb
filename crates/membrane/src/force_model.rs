//! The [`ForceModel`] trait every internal membrane force implements, and the closed, serialisable [`Model`] enum
//! of the built-in models.
//!
//! Contract of [`ForceModel::accumulate_forces`]: it **adds** the model's vertex forces into `f` and never
//! overwrites or clears it. Preconditions (checked in debug builds only; [`crate::Membrane`] checks them for
//! users): `x.len() == f.len() == mesh.len()`, finite positions, no zero-length edge.

use crate::area::AreaPenalty;
use crate::bending::{Bending, ExactBending};
use crate::mesh::Mesh;
use crate::spring::Stretching;
use crate::{Pt2, Vec2};

/// An internal force model of one closed chain (stretching, bending, area penalty, or a user's own).
pub trait ForceModel: Send + Sync + std::fmt::Debug {
    /// Short name for diagnostics ("stretching", "bending", ...).
    fn name(&self) -> &'static str;

    /// The model's energy E(x) [force × length] (for a model that is not an exact gradient, the nominal energy
    /// it is derived from; see [`ForceModel::is_exact_gradient`]).
    fn energy(&self, mesh: &Mesh, x: &[Pt2]) -> f64;

    /// Adds the model's force on every vertex into `f` (never overwrites).
    fn accumulate_forces(&self, mesh: &Mesh, x: &[Pt2], f: &mut [Vec2]);

    /// True if the force is exactly −∇E of [`ForceModel::energy`] (tested by central differences).
    fn is_exact_gradient(&self) -> bool;

    /// An upper bound λ on the largest eigenvalue of the force Jacobian −∂F/∂x near the reference state
    /// [force/length]. Used by the stability number of [`crate::integrator`]; for gradient models this is a
    /// bound on the Hessian's spectral radius (block Gershgorin or exact rank-one value).
    fn stiffness_bound(&self, mesh: &Mesh) -> f64;
}

/// The built-in force models, as a closed enum so that a [`crate::Membrane`] with them serialises (checkpointing).
/// Dispatch is one `match` per model per evaluation, the loop over vertices is inside each model.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Model {
    /// Edge stretching, docs/model.md §6.1.
    Stretching(Stretching),
    /// The study's bending law (not an exact gradient), docs/model.md §6.1.
    Bending(Bending),
    /// Exact-gradient bending on turning angles.
    ExactBending(ExactBending),
    /// Enclosed-area penalty, docs/model.md §6.1.
    AreaPenalty(AreaPenalty),
}

impl Model {
    fn inner(&self) -> &dyn ForceModel {
        match self {
            Model::Stretching(m) => m,
            Model::Bending(m) => m,
            Model::ExactBending(m) => m,
            Model::AreaPenalty(m) => m,
        }
    }
}

impl ForceModel for Model {
    fn name(&self) -> &'static str {
        self.inner().name()
    }
    fn energy(&self, mesh: &Mesh, x: &[Pt2]) -> f64 {
        self.inner().energy(mesh, x)
    }
    fn accumulate_forces(&self, mesh: &Mesh, x: &[Pt2], f: &mut [Vec2]) {
        match self {
            Model::Stretching(m) => m.accumulate_forces(mesh, x, f),
            Model::Bending(m) => m.accumulate_forces(mesh, x, f),
            Model::ExactBending(m) => m.accumulate_forces(mesh, x, f),
            Model::AreaPenalty(m) => m.accumulate_forces(mesh, x, f),
        }
    }
    fn is_exact_gradient(&self) -> bool {
        self.inner().is_exact_gradient()
    }
    fn stiffness_bound(&self, mesh: &Mesh) -> f64 {
        self.inner().stiffness_bound(mesh)
    }
}

impl From<Stretching> for Model {
    fn from(m: Stretching) -> Self {
        Model::Stretching(m)
    }
}
impl From<Bending> for Model {
    fn from(m: Bending) -> Self {
        Model::Bending(m)
    }
}
impl From<ExactBending> for Model {
    fn from(m: ExactBending) -> Self {
        Model::ExactBending(m)
    }
}
impl From<AreaPenalty> for Model {
    fn from(m: AreaPenalty) -> Self {
        Model::AreaPenalty(m)
    }
}

#[inline]
pub(crate) fn debug_check(mesh: &Mesh, x: &[Pt2], f: &[Vec2]) {
    debug_assert_eq!(x.len(), mesh.len(), "positions length != mesh length");
    debug_assert_eq!(f.len(), mesh.len(), "force buffer length != mesh length");
}
