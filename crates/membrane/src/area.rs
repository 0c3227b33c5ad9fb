//! Enclosed-area penalty, [`AreaPenalty`] (docs/model.md §6.1, study eq. 9).
//!
//! With the shoelace area A (docs/model.md §1.3 item 2) and rest area A₀, each element l (outward unit normal n_l,
//! inward n_l⁻ = −n_l, length l_l) carries F_l = −k_a (1 − A/A₀) p_ref n_l⁻ l_l, split ½/½ to its two vertices.
//! Since Σ_{l ∋ i} ½ n_l l_l = ∂A/∂x_i for a counter-clockwise chain, the vertex force is
//! F_i = k_a p_ref (1 − A/A₀) ∂A/∂x_i = −∂E/∂x_i with E = ½ k_a p_ref A₀ (1 − A/A₀)² \[derived\]: an exact
//! gradient; A < A₀ pushes outward; Σ_l n_l l_l = 0 gives no net force or torque.
//!
//! Defaults: k_a = 1 \[study\], p_ref = c_s² ρ₀ = 1/3 in lattice units [assumption, docs/model.md §2.1, §10 item 5].

use crate::error::{Result, positive};
use crate::force_model::{ForceModel, debug_check};
use crate::geometry::{self, next, prev};
use crate::mesh::Mesh;
use crate::{Pt2, Vec2};

/// Default reference pressure p_ref = c_s² ρ₀ = 1/3 (lattice units) [assumption: the outlet pressure].
pub const DEFAULT_P_REF: f64 = 1.0 / 3.0;

/// Default area-penalty constant k_a = 1 [study, docs/model.md §1.1].
pub const DEFAULT_K_A: f64 = 1.0;

/// The enclosed-area penalty (docs/model.md §6.1).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AreaPenalty {
    k_a: f64,
    p_ref: f64,
}

impl Default for AreaPenalty {
    /// k_a = 1 \[study\], p_ref = 1/3 \[assumption\].
    fn default() -> Self {
        Self {
            k_a: DEFAULT_K_A,
            p_ref: DEFAULT_P_REF,
        }
    }
}

impl AreaPenalty {
    /// Area penalty with dimensionless `k_a` and reference pressure `p_ref` [force/length in 2D].
    ///
    /// # Errors
    /// [`crate::MembraneError::NonPositiveParameter`] unless both are finite and > 0.
    pub fn new(k_a: f64, p_ref: f64) -> Result<Self> {
        Ok(Self {
            k_a: positive("k_a", k_a)?,
            p_ref: positive("p_ref", p_ref)?,
        })
    }

    /// Penalty constant k_a (dimensionless).
    pub fn k_a(&self) -> f64 {
        self.k_a
    }

    /// Reference pressure p_ref.
    pub fn p_ref(&self) -> f64 {
        self.p_ref
    }
}

impl ForceModel for AreaPenalty {
    fn name(&self) -> &'static str {
        "area penalty"
    }

    fn energy(&self, mesh: &Mesh, x: &[Pt2]) -> f64 {
        let a0 = mesh.rest_area();
        let r = 1.0 - geometry::signed_area(x) / a0;
        0.5 * self.k_a * self.p_ref * a0 * r * r
    }

    fn accumulate_forces(&self, mesh: &Mesh, x: &[Pt2], f: &mut [Vec2]) {
        debug_check(mesh, x, f);
        let n = mesh.len();
        let c = 0.5 * self.k_a * self.p_ref * (1.0 - geometry::signed_area(x) / mesh.rest_area());
        if c == 0.0 {
            return;
        }
        for i in 0..n {
            let j = next(i, n);
            let g = geometry::outward_scaled_normal(&x[i], &x[j]) * c;
            f[i] += g;
            f[j] += g;
        }
    }

    fn is_exact_gradient(&self) -> bool {
        true
    }

    /// Exact largest eigenvalue of the reference Hessian, the rank-one k_a p_ref |∇A|²/A₀, with
    /// ∂A/∂x_i = ½ (y_{i+1} − y_{i−1}, −(x_{i+1} − x_{i−1})). Away from A = A₀ the Hessian gains
    /// −k_a p_ref (1 − A/A₀) ∇²A (spectral norm ≤ k_a p_ref |1 − A/A₀|), not included.
    fn stiffness_bound(&self, mesh: &Mesh) -> f64 {
        let x = mesh.reference();
        let n = x.len();
        let g2: f64 = (0..n)
            .map(|i| 0.25 * (x[next(i, n)] - x[prev(i, n)]).norm_squared())
            .sum();
        self.k_a * self.p_ref * g2 / mesh.rest_area()
    }
}
