//! Edge stretching, [`Stretching`] (docs/model.md §6.1, study eq. 7).
//!
//! Per edge i (vertices a = i, b = i + 1), with l = |x_b − x_a|, t = (x_b − x_a)/l:
//! E_i = ½ k_e,i (l − l₀)², F_a = +k_e,i (l − l₀) t, F_b = −F_a, i.e. F_1 = −k_s (l − l₀) r_12/l of the study.
//! The per-edge spring constant k_e,i depends on the [`StiffnessConvention`]. Exact gradient, no net force or
//! torque, invariant under rigid motions (tested).

use crate::error::{Result, positive};
use crate::force_model::{ForceModel, debug_check};
use crate::geometry::next;
use crate::mesh::Mesh;
use crate::{Pt2, Vec2};

/// How the user's stiffness `k_s` maps to the per-edge spring constant k_e.
///
/// - [`StiffnessConvention::Literal`] (default, the study's law as printed): k_e = k_s for every edge. The
///   membrane tension is T = k_s (l − l₀) = (k_s l₀) ε, so the effective continuum tension modulus is k_s l₀:
///   under marker refinement at fixed k_s the membrane gets softer. To converge, scale k_s ∝ 1/l₀ (keep k_s l₀
///   fixed). In lattice units with l₀ = 1 Δx this is the study's reading k_s = ρνu_max/Ca (docs/model.md §1.2).
/// - [`StiffnessConvention::TensionModulus`]: `k_s` is a continuum tension modulus K_s [force/length], and
///   k_e,i = K_s / l₀,i, so E = ½ K_s Σ (l − l₀)²/l₀ → ½ K_s ∮ ε² ds: results converge under refinement at
///   fixed K_s. Both conventions coincide when every l₀ = 1 (one lattice spacing).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum StiffnessConvention {
    /// k_e = k_s (study's literal law).
    #[default]
    Literal,
    /// k_e = K_s / l₀ (spacing-independent tension modulus).
    TensionModulus,
}

/// Edge stretching springs (docs/model.md §6.1).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stretching {
    k_s: f64,
    convention: StiffnessConvention,
}

impl Stretching {
    /// Stretching with stiffness `k_s` under the [`StiffnessConvention::Literal`] convention (the study's law).
    /// In lattice units k_s = ν u_max / Ca (docs/model.md §1.2, §2.1).
    ///
    /// # Errors
    /// [`crate::MembraneError::NonPositiveParameter`] if `k_s` is not finite and > 0.
    pub fn new(k_s: f64) -> Result<Self> {
        Self::with_convention(k_s, StiffnessConvention::Literal)
    }

    /// Stretching with an explicit [`StiffnessConvention`].
    ///
    /// # Errors
    /// [`crate::MembraneError::NonPositiveParameter`] if `k_s` is not finite and > 0.
    pub fn with_convention(k_s: f64, convention: StiffnessConvention) -> Result<Self> {
        Ok(Self {
            k_s: positive("k_s", k_s)?,
            convention,
        })
    }

    /// The stiffness parameter k_s as given.
    pub fn k_s(&self) -> f64 {
        self.k_s
    }

    /// The convention in force.
    pub fn convention(&self) -> StiffnessConvention {
        self.convention
    }

    /// Spring constant of an edge of rest length `l0`.
    #[inline]
    pub fn edge_constant(&self, l0: f64) -> f64 {
        match self.convention {
            StiffnessConvention::Literal => self.k_s,
            StiffnessConvention::TensionModulus => self.k_s / l0,
        }
    }

    /// Adds the tension of each edge, `T_i = k_e,i (l_i − l₀,i)` \[force\] (positive when stretched), to
    /// `out[i]`, at positions `x`. The force of edge i on its vertices is `±T_i t_i` (module doc), so the vertex
    /// force is `F_v = T_v t_v − T_{v−1} t_{v−1}`. `out` must have one entry per edge (`mesh.len()`).
    pub fn add_tensions(&self, mesh: &Mesh, x: &[Pt2], out: &mut [f64]) {
        let n = mesh.len();
        let l0 = mesh.rest_lengths();
        for (i, t) in out.iter_mut().enumerate().take(n) {
            let l = (x[next(i, n)] - x[i]).norm();
            *t += self.edge_constant(l0[i]) * (l - l0[i]);
        }
    }
}

impl ForceModel for Stretching {
    fn name(&self) -> &'static str {
        "stretching"
    }

    fn energy(&self, mesh: &Mesh, x: &[Pt2]) -> f64 {
        let n = mesh.len();
        let l0 = mesh.rest_lengths();
        (0..n)
            .map(|i| {
                let dl = (x[next(i, n)] - x[i]).norm() - l0[i];
                0.5 * self.edge_constant(l0[i]) * dl * dl
            })
            .sum()
    }

    fn accumulate_forces(&self, mesh: &Mesh, x: &[Pt2], f: &mut [Vec2]) {
        debug_check(mesh, x, f);
        let n = mesh.len();
        let l0 = mesh.rest_lengths();
        for i in 0..n {
            let j = next(i, n);
            let d = x[j] - x[i];
            let l = d.norm();
            let fa = d * (self.edge_constant(l0[i]) * (l - l0[i]) / l);
            f[i] += fa;
            f[j] -= fa;
        }
    }

    fn is_exact_gradient(&self) -> bool {
        true
    }

    /// Block Gershgorin bound of the Hessian at the reference state: each edge contributes a 2×2 block
    /// k_e t tᵀ (norm k_e) to its two diagonal blocks and to the off-diagonal pair, so
    /// λ ≤ maxᵢ 2 (k_e,i−1 + k_e,i) = 4 k_s for uniform edges (tight for the alternating mode of a regular polygon).
    /// Valid while every edge stays longer than l₀/2 (the transverse term k_e (1 − l₀/l) then has norm < k_e).
    fn stiffness_bound(&self, mesh: &Mesh) -> f64 {
        let n = mesh.len();
        let l0 = mesh.rest_lengths();
        (0..n)
            .map(|i| 2.0 * (self.edge_constant(l0[mesh.prev(i)]) + self.edge_constant(l0[i])))
            .fold(0.0, f64::max)
    }
}
