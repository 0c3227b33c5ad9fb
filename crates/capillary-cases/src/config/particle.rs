//! `[particle]`: the drug carrier on the lower wall (docs/model.md §1.1, §6.3, §7.2).

use super::BendingLaw;
use lbm_core::units::UnitConverter;
use serde::{Deserialize, Serialize};

/// Particle outline (docs/model.md §1.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ParticleShape {
    /// Rectangle of base `b` and height `h = aspect_ratio·b`.
    Rectangle,
    /// Circle of diameter `d = h = aspect_ratio·b` (same blockage as the rectangle).
    Circle,
}

/// How the particle moves (docs/model.md §6.3, §7.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ParticleMechanics {
    /// Immobile rigid body on the wall (σ = ∞, Ca = 0): no bond kinetics, `N_L ≡ 1` \[assumption, §7.2\].
    Fixed,
    /// Free rigid body (Ca = 0) with stochastic bonds.
    Rigid,
    /// Deformable membrane particle (Ca = `ca`) with stochastic bonds.
    Soft,
}

/// Drug-carrier particle on the lower wall (docs/model.md §1.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ParticleConfig {
    /// Outline; default rectangle.
    pub shape: ParticleShape,
    /// Mechanics; default soft.
    pub mechanics: ParticleMechanics,
    /// Base length `b` \[m\]; study: 2·10⁻⁶.
    pub phys_base: f64,
    /// Aspect ratio `h/b` \[–\]; study: 0.25, 0.5, 0.75, 1; accepted (0, 2].
    pub aspect_ratio: f64,
    /// Centroid abscissa `x_P0` \[m\]; study: 12.5·10⁻⁶.
    pub phys_x: f64,
    /// Gap between wall and particle bottom `y_P0` \[m\]; study: 12.5·10⁻⁹ \[assumption: a gap, §1.3.6\].
    pub phys_gap: f64,
    /// Particle over fluid density \[–\]; study: 1.1.
    pub density_ratio: f64,
    /// Capillary number of a soft particle \[–\]; study: 10⁻³ (ignored unless `mechanics = "soft"`).
    pub ca: f64,
    /// Bending stiffness of a soft particle relative to its size, `B/(k_s b²)` with `b = phys_base` (for circles
    /// too) \[–\]; default 1/128 = 0.0078125, accepted [0, 1]. A physical group: the bending modulus
    /// `B = bending_size_ratio · k_s · b²` \[J per unit depth\] does not change with `lattice.n_h` or the marker
    /// spacing (exact law: vertex constant `B/ℓ₀`; study's law: `k_b = B/Δx`, a force). The default is
    /// `B = 0.5 k_s Δx²` at N_H = 30 (b = 8Δx), the value measured there \[assumption, docs/model.md §10.5: the study
    /// does not give it. Measured at N_H = 30 with the exact law, in units of `k_s Δx²`: a rectangle with only
    /// stretching and area penalty has zero-energy shape modes and shears with the flow (its downstream corner
    /// moves with the fluid, folding by t·u_max/H ≈ 0.4), 0.1 folds by 0.45; 1 holds the shape but the detached,
    /// tilting particle of the default scene diverges at t·u_max/H ≈ 4–4.5; 0.5 runs that scene to t·u_max/H = 5
    /// (crate README)\]. It replaced the former `bending_ratio = B/(k_s Δx²)`, whose physical
    /// modulus fell as Δx² under refinement, leaving a hollow rectangle without shear stiffness in the limit.
    pub bending_size_ratio: f64,
    /// Bending law of a soft particle; default `exact` (−∇ of ½k_b(θ − θ₀)², energy-consistent); `seed` is the
    /// study's force law (not a gradient; at `B = k_s Δx²` it lets the enclosed area grow).
    pub bending_law: BendingLaw,
    /// Smallest wall gap of a **soft** particle's base in the fluid, over `Δx` \[–\]; default 0.5, accepted
    /// [0, 2]. The explicit immersed-boundary coupling of a membrane within ≲ 0.3Δx of the on-node wall is
    /// unstable (measured at N_H = 30: gap 0.05Δx and 0.25Δx fold by t·u_max/H ≈ 0.3, 0.5Δx stays within 0.1 %).
    /// When `phys_gap` is below it, the particle is lifted by `δ = min_wall_gap·Δx − phys_gap` and the bonds and the
    /// particle–wall repulsion are measured from a virtual wall at `y = δ`, so `λ`, `y_cr` and the bond forces are
    /// those of `phys_gap` \[assumption: the sub-grid gap is not resolved either way\]. Rigid particles are
    /// direct-forced and sit at `phys_gap` (stable at any gap). A larger lift trades anchoring for stability
    /// (measured on the study matrix's 24 soft cases, crate README): at 0.75 22 of 24 run instead of 14 and at
    /// 1.0 20, but the particles slide 2.5–3 times as far and the default scene's particle detaches; at 1.5 the
    /// thick particles slide ahead of the cell, which never reaches them.
    pub min_wall_gap: f64,
    /// Area-penalty coefficient `k_a` of a soft particle \[–\]; default 1.
    pub area_penalty: f64,
    /// Target element length over `Δx` \[–\]; accepted 0.25–2, default 0.5. Soft particles: 1Δx in the registered
    /// scenes (at 0.5Δx the bending modes are too stiff for the explicit coupling, crate README) \[assumption\].
    pub marker_spacing: f64,
}

impl Default for ParticleConfig {
    fn default() -> Self {
        Self {
            shape: ParticleShape::Rectangle,
            mechanics: ParticleMechanics::Soft,
            phys_base: 2.0e-6,
            aspect_ratio: 0.25,
            phys_x: 12.5e-6,
            phys_gap: 12.5e-9,
            density_ratio: 1.1,
            ca: 1.0e-3,
            bending_size_ratio: 1.0 / 128.0,
            bending_law: BendingLaw::Exact,
            area_penalty: 1.0,
            marker_spacing: 0.5,
            min_wall_gap: 0.5,
        }
    }
}

impl ParticleConfig {
    /// Particle height `h = aspect_ratio·b` \[m\] (circle: diameter).
    pub fn phys_height(&self) -> f64 {
        self.aspect_ratio * self.phys_base
    }
    /// Length of the wall-facing surface that carries ligands \[m\]: the base `b` of a rectangle; for a circle
    /// of diameter `d = h` the arc whose tangent is within 60° of the wall, `π d/3` (the elements the scenes
    /// select, docs/model.md §2.2).
    pub fn phys_ligand_path_length(&self) -> f64 {
        match self.shape {
            ParticleShape::Rectangle => self.phys_base,
            ParticleShape::Circle => std::f64::consts::PI * self.phys_height() / 3.0,
        }
    }
    /// Horizontal half-extent \[m\]: `b/2` (rectangle) or `h/2` (circle).
    pub fn phys_half_width(&self) -> f64 {
        match self.shape {
            ParticleShape::Rectangle => 0.5 * self.phys_base,
            ParticleShape::Circle => 0.5 * self.phys_height(),
        }
    }
    /// Centroid `(x, y)` \[m\]: `y = gap + h/2` (before any numerical lift, [`ParticleConfig::lift`]).
    pub fn phys_center(&self) -> [f64; 2] {
        [self.phys_x, self.phys_gap + 0.5 * self.phys_height()]
    }
    /// The particle's bending modulus over `k_s Δx²` on the converter's lattice \[–\]:
    /// `bending_size_ratio · (b/Δx)²` (see [`ParticleConfig::bending_size_ratio`]; 0.5 at N_H = 30).
    pub fn bending_ratio_lattice(&self, conv: &UnitConverter) -> f64 {
        let b = conv.length_to_lattice(self.phys_base);
        self.bending_size_ratio * b * b
    }
    /// Numerical lift of a soft particle's base \[m\] for a lattice spacing `dx`:
    /// `max(0, min_wall_gap·Δx − phys_gap)`; 0 for rigid and fixed particles (see [`ParticleConfig::min_wall_gap`]).
    pub fn lift(&self, dx: f64) -> f64 {
        match self.mechanics {
            ParticleMechanics::Soft => (self.min_wall_gap * dx - self.phys_gap).max(0.0),
            ParticleMechanics::Rigid | ParticleMechanics::Fixed => 0.0,
        }
    }
}
