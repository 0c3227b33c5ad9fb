//! Vertex bending on turning angles: the study's law [`Bending`] and an exact-gradient variant [`ExactBending`].
//!
//! At vertex v with incoming edge e₁ = x_v − x_{v−1} (length l_left) and outgoing edge e₂ = x_{v+1} − x_v
//! (length l_right), θ_v = atan2(e₁ × e₂, e₁ · e₂) is the signed turning angle (positive at a convex corner of a
//! counter-clockwise chain) and Δθ = wrap(θ_v − θ₀,v) ∈ (−π, π]. The study's "angle between the two elements" is
//! read as this turning angle: with the interior angle (π − θ) the study's signs would make a bent vertex bend
//! further, so the turning angle is the only stable reading \[derived\].
//!
//! **Study's law** (docs/model.md §6.1, study eq. 8 with the typo "l_left t l_right" read as l_left + l_right):
//! n_v = (n̂₁ + n̂₂)/|n̂₁ + n̂₂| (outward unit normals of the two edges),
//! F_{v−1} = k_b Δθ w_left n_v, F_v = −k_b Δθ n_v, F_{v+1} = k_b Δθ w_right n_v, with
//! [`BendingWeights::Seed`]: w_left = l_left/(l_left + l_right), w_right = l_right/(l_left + l_right).
//! Here k_b is a force \[force\], not an energy. **This is not the gradient of V = ½ k_b Σ (θ − θ₀)²** (docs/model.md
//! §6.1 \[derived\]); it conserves momentum (the three forces sum to zero) but each vertex triple exerts the net
//! torque τ_v = −k_b Δθ cos(θ_v/2) (l_right − l_left) [derived: t̂₁ × n_v = t̂₂ × n_v = −cos(θ/2) for the
//! bisector normal], non-zero on chains with unequal edges (tested). The swapped weights,
//! [`BendingWeights::TorqueFree`] (w_left = l_right/(l_l + l_r), w_right = l_left/(l_l + l_r)), are torque-free
//! on any chain; they coincide with the study's when l_left = l_right.
//!
//! **Exact bending** ([`ExactBending`]): E = ½ k_b Σ_v Δθ_v², with ∂θ_v/∂x_{v−1} = −n̂₁/l_left,
//! ∂θ_v/∂x_{v+1} = −n̂₂/l_right, ∂θ_v/∂x_v = n̂₁/l_left + n̂₂/l_right, so F_{v−1} = k_b Δθ n̂₁/l_left,
//! F_v = −k_b Δθ (n̂₁/l_left + n̂₂/l_right), F_{v+1} = k_b Δθ n̂₂/l_right. Here k_b is an energy. Continuum limit:
//! with θ ≈ c l, E → ½ (k_b l) ∮ (c − c₀)² ds, so a spacing-independent bending modulus κ needs k_b = κ / l.

use crate::error::{Result, positive};
use crate::force_model::{ForceModel, debug_check};
use crate::geometry::{self, next, prev};
use crate::mesh::Mesh;
use crate::{Pt2, Vec2};

/// Weights distributing the study's bending reaction to the two neighbours of a vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum BendingWeights {
    /// The study's corrected weights: left neighbour l_left/(l_left + l_right), right l_right/(l_left + l_right).
    /// Force-conserving; torque-free only where l_left = l_right.
    #[default]
    Seed,
    /// Swapped weights: left l_right/(l_left + l_right), right l_left/(l_left + l_right). Force- and torque-free
    /// on any chain [derived, docs/model.md §6.1].
    TorqueFree,
}

/// Local geometry of the corner at one vertex.
struct Corner {
    dtheta: f64,
    l1: f64,
    l2: f64,
    n1: Vec2,
    n2: Vec2,
}

#[inline]
fn corner(x: &[Pt2], theta0: f64, v: usize) -> Corner {
    let n = x.len();
    let e1 = x[v] - x[prev(v, n)];
    let e2 = x[next(v, n)] - x[v];
    let l1 = e1.norm();
    let l2 = e2.norm();
    let theta = geometry::turning_angle(e1, e2);
    Corner {
        dtheta: geometry::wrap_angle(theta - theta0),
        l1,
        l2,
        n1: Vec2::new(e1.y, -e1.x) / l1,
        n2: Vec2::new(e2.y, -e2.x) / l2,
    }
}

fn angle_energy(k_b: f64, mesh: &Mesh, x: &[Pt2]) -> f64 {
    let th0 = mesh.rest_angles();
    (0..mesh.len())
        .map(|v| {
            let d = corner(x, th0[v], v).dtheta;
            0.5 * k_b * d * d
        })
        .sum()
}

/// The study's vertex bending law (docs/model.md §6.1). Not an exact energy gradient (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bending {
    k_b: f64,
    weights: BendingWeights,
}

impl Bending {
    /// The study's law with its own weights ([`BendingWeights::Seed`]); `k_b` is a force \[force\].
    /// The study's cells have k_b = 0: then add no bending model at all.
    ///
    /// # Errors
    /// [`crate::MembraneError::NonPositiveParameter`] unless `k_b` is finite and > 0.
    pub fn new(k_b: f64) -> Result<Self> {
        Self::with_weights(k_b, BendingWeights::Seed)
    }

    /// The study's law with a chosen weight convention.
    ///
    /// # Errors
    /// [`crate::MembraneError::NonPositiveParameter`] unless `k_b` is finite and > 0.
    pub fn with_weights(k_b: f64, weights: BendingWeights) -> Result<Self> {
        Ok(Self {
            k_b: positive("k_b", k_b)?,
            weights,
        })
    }

    /// Bending constant k_b \[force\].
    pub fn k_b(&self) -> f64 {
        self.k_b
    }

    /// Weight convention.
    pub fn weights(&self) -> BendingWeights {
        self.weights
    }

    #[inline]
    fn split(&self, l1: f64, l2: f64) -> (f64, f64) {
        let s = l1 + l2;
        match self.weights {
            BendingWeights::Seed => (l1 / s, l2 / s),
            BendingWeights::TorqueFree => (l2 / s, l1 / s),
        }
    }
}

impl ForceModel for Bending {
    fn name(&self) -> &'static str {
        "bending (study's law)"
    }

    /// The nominal energy V = ½ k_b Σ Δθ² the study states; the force is *not* its gradient.
    fn energy(&self, mesh: &Mesh, x: &[Pt2]) -> f64 {
        angle_energy(self.k_b, mesh, x)
    }

    fn accumulate_forces(&self, mesh: &Mesh, x: &[Pt2], f: &mut [Vec2]) {
        debug_check(mesh, x, f);
        let n = mesh.len();
        let th0 = mesh.rest_angles();
        for v in 0..n {
            let c = corner(x, th0[v], v);
            if c.dtheta == 0.0 {
                continue;
            }
            let sum = c.n1 + c.n2;
            let norm = sum.norm();
            // A hairpin (θ = ±π) has no bisector; fall back to the incoming edge's normal.
            let nv = if norm > 1e-12 { sum / norm } else { c.n1 };
            let (wl, wr) = self.split(c.l1, c.l2);
            let g = nv * (self.k_b * c.dtheta);
            f[prev(v, n)] += g * wl;
            f[v] -= g;
            f[next(v, n)] += g * wr;
        }
    }

    fn is_exact_gradient(&self) -> bool {
        false
    }

    /// Row-sum bound of the force Jacobian at the reference state, maxᵢ Σ_v |w_v,i| k_b Σ_j |∂θ_v/∂x_j|.
    /// The Jacobian is not symmetric, so this bounds its spectral radius only (a heuristic for stability).
    fn stiffness_bound(&self, mesh: &Mesh) -> f64 {
        let n = mesh.len();
        let x = mesh.reference();
        let mut best: f64 = 0.0;
        for i in 0..n {
            let mut s = 0.0;
            for (v, role) in [(prev(i, n), 2usize), (i, 1), (next(i, n), 0)] {
                let c = corner(x, 0.0, v);
                let (wl, wr) = self.split(c.l1, c.l2);
                let w = match role {
                    0 => wl,
                    1 => 1.0,
                    _ => wr,
                };
                let grad_sum = 1.0 / c.l1 + (c.n1 / c.l1 + c.n2 / c.l2).norm() + 1.0 / c.l2;
                s += w * grad_sum;
            }
            best = best.max(self.k_b * s);
        }
        best
    }
}

/// Exact-gradient bending on turning angles, E = ½ k_b Σ_v (θ_v − θ₀,v)² (k_b an energy). See the module doc.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ExactBending {
    k_b: f64,
}

impl ExactBending {
    /// Exact bending with constant `k_b` \[energy\].
    ///
    /// # Errors
    /// [`crate::MembraneError::NonPositiveParameter`] unless `k_b` is finite and > 0.
    pub fn new(k_b: f64) -> Result<Self> {
        Ok(Self {
            k_b: positive("k_b", k_b)?,
        })
    }

    /// Exact bending with the continuum bending modulus `B` \[energy × length\] of a thin rod, E = ½ B ∫ (dθ/ds₀ −
    /// c₀)² ds₀: `k_b = B / ℓ̄₀`, ℓ̄₀ the mesh's mean rest edge length. A chain of turning angles Δθ = (dθ/ds₀) ℓ₀
    /// stores ½ k_b ℓ₀ ∫ (dθ/ds₀ − c₀)² ds₀, so this constant makes the membrane's bending independent of the marker
    /// spacing (`tests/bending_modulus.rs`: against the continuum energy of an elliptic deformation).
    ///
    /// # Errors
    /// [`crate::MembraneError::NonPositiveParameter`] unless `B` is finite and > 0.
    pub fn from_modulus(modulus: f64, mesh: &Mesh) -> Result<Self> {
        let b = positive("B", modulus)?;
        let l0 = mesh.rest_perimeter() / mesh.len().max(1) as f64;
        Self::new(b / l0)
    }

    /// Bending constant k_b \[energy\].
    pub fn k_b(&self) -> f64 {
        self.k_b
    }
}

impl ForceModel for ExactBending {
    fn name(&self) -> &'static str {
        "bending (exact gradient)"
    }

    fn energy(&self, mesh: &Mesh, x: &[Pt2]) -> f64 {
        angle_energy(self.k_b, mesh, x)
    }

    fn accumulate_forces(&self, mesh: &Mesh, x: &[Pt2], f: &mut [Vec2]) {
        debug_check(mesh, x, f);
        let n = mesh.len();
        let th0 = mesh.rest_angles();
        for v in 0..n {
            let c = corner(x, th0[v], v);
            if c.dtheta == 0.0 {
                continue;
            }
            let k = self.k_b * c.dtheta;
            let g1 = c.n1 * (k / c.l1);
            let g2 = c.n2 * (k / c.l2);
            f[prev(v, n)] += g1;
            f[v] -= g1 + g2;
            f[next(v, n)] += g2;
        }
    }

    fn is_exact_gradient(&self) -> bool {
        true
    }

    /// Block Gershgorin bound of the reference Hessian k_b Σ_v g_v g_vᵀ (g_v = ∇θ_v):
    /// λ ≤ maxᵢ k_b Σ_v |g_v,i| Σ_j |g_v,j| (= 16 k_b/l² for uniform edges l).
    fn stiffness_bound(&self, mesh: &Mesh) -> f64 {
        let n = mesh.len();
        let x = mesh.reference();
        let mut best: f64 = 0.0;
        for i in 0..n {
            let mut s = 0.0;
            for (v, role) in [(prev(i, n), 2usize), (i, 1), (next(i, n), 0)] {
                let c = corner(x, 0.0, v);
                let gv = (c.n1 / c.l1 + c.n2 / c.l2).norm();
                let own = match role {
                    0 => 1.0 / c.l1,
                    1 => gv,
                    _ => 1.0 / c.l2,
                };
                s += own * (1.0 / c.l1 + gv + 1.0 / c.l2);
            }
            best = best.max(self.k_b * s);
        }
        best
    }
}
