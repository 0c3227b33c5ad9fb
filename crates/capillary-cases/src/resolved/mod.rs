//! The configuration resolved once: [`Resolved`] holds every lattice-unit number a validated [`SceneConfig`]
//! implies — grid, relaxation, velocity, Mach and Reynolds numbers, each body's geometry and stiffnesses, the bond
//! parameters, the contact ranges and the stability numbers — computed in one place.
//!
//! [`Resolved::new`] validates ([`SceneConfig::validate`] is `Resolved::new(cfg).map(|r| r.units)`): the user's
//! fields are range-checked first, then the numbers derived from them are checked here, on the resolved values,
//! under the user's field that sets them. The parameter table ([`crate::table::ParameterTable`]) renders a
//! `Resolved`; the scene build reads the same numbers, so the table shows what the run uses.
//!
//! Units: lengths in lattice spacings `Δx` \[lu\], times in steps `Δt`, masses with `ρ_fluid = 1`, stiffnesses
//! and forces on the viscous scale of [`lbm_core::units::UnitConverter`] (docs/model.md §2.1). The study's
//! dimensionless groups (Ca → k_s, σ̃ → σ) are in [`groups`].
//!
//! Stiffness reading (docs/model.md §6.1, §10.1) \[assumption\]: the study's `k_s = ρνu_max/Ca` is a membrane
//! modulus (force per length); an element of rest length `ℓ₀` is a spring of constant `k_s Δx/ℓ₀`, equal to the
//! study's `k_s` when elements are one lattice spacing long.
//!
//! ```
//! use capillary_cases::{config::SceneConfig, resolved::Resolved, DEFAULT_SCENE_TOML};
//! let cfg = SceneConfig::from_toml_str(DEFAULT_SCENE_TOML, "<embedded>").unwrap();
//! let r = Resolved::new(&cfg).unwrap();
//! let cell = r.cell.as_ref().unwrap();
//! // Ca = ρνu_max/k_s (docs/model.md §1.2): k_s,lu = ν_lu u_lu / Ca
//! assert_eq!(cell.membrane.k_s, r.fluid.nu * r.fluid.u_max / cfg.cell.as_ref().unwrap().ca);
//! assert_eq!(r.grid.ny, cfg.lattice.n_h + 1);
//! assert!(r.stability.iter().all(|s| s.ok()));
//! ```

pub mod groups;
mod stability;
mod validate;

pub use stability::{
    DENSITY_DROP_LIMIT, EXPLICIT_KA_LIMIT, EXPLICIT_KS_LIMIT, SCENE_INV_TAU_LIMIT, StabilityNumber,
    stability_numbers,
};

use crate::config::{
    AdhesionConfig, BendingLaw, CellShape, LigandPlacement, ParticleMechanics, ParticleShape,
    SceneConfig,
};
use crate::error::CasesError;
use groups::StudyGroups;
use lbm_core::units::UnitConverter;
use membrane::{Mesh, Pt2};

/// Reference pressure `p_ref = c_s² ρ₀ = 1/3` \[lu\] (docs/model.md §2.1 \[assumption\]: the outlet pressure); the
/// area penalty's and the load probes' reference.
pub const P_REF: f64 = 1.0 / 3.0;

/// Area of the Evans–Fung biconcave contour over `R²`, `R` the half-width (docs/model.md §8.2) \[derived\].
pub const BICONCAVE_AREA_OVER_R2: f64 = 0.891_231;
/// Perimeter of the Evans–Fung biconcave contour over `R` (docs/model.md §8.2) \[derived\].
pub const BICONCAVE_PERIMETER_OVER_R: f64 = 4.928_845;

fn phys(stage: &'static str, e: impl Into<crate::error::PhysicsError>) -> CasesError {
    CasesError::physics(stage, e)
}

/// Every lattice-unit number of a validated scene (see the module doc). Built by [`Resolved::new`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Resolved {
    /// The configuration it was resolved from.
    pub config: SceneConfig,
    /// The unit converter (docs/model.md §2.1).
    pub units: UnitConverter,
    /// Grid and step count.
    pub grid: Grid,
    /// Fluid numbers.
    pub fluid: FluidNumbers,
    /// The cell, if the scene has one.
    pub cell: Option<CellNumbers>,
    /// The particle, if the scene has one.
    pub particle: Option<ParticleNumbers>,
    /// Bonds: present when the particle is rigid or soft ([`SceneConfig::has_bonds`]).
    pub bonds: Option<BondNumbers>,
    /// Contact: present when the scene has a body.
    pub contact: Option<ContactNumbers>,
    /// Stability numbers with their limits ([`stability_numbers`]).
    pub stability: Vec<StabilityNumber>,
}

/// Grid and run length.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Grid {
    /// Nodes along the channel, `round(L/Δx) + 1` (on-node walls).
    pub nx: usize,
    /// Nodes across the channel, `N_H + 1`.
    pub ny: usize,
    /// Lattice spacings across the channel, `N_H = H/Δx`.
    pub n_h: usize,
    /// Channel width `H = ny − 1` \[lu\].
    pub height: f64,
    /// Channel length `L = nx − 1` \[lu\] (the grid's; `length_exact` is `L/Δx` unrounded).
    pub length: f64,
    /// `L/Δx` unrounded \[lu\].
    pub length_exact: f64,
    /// Steps to `run.t_end`, `t_end N_H/u_lu` unrounded.
    pub steps_exact: f64,
    /// Steps to `run.t_end`, rounded up.
    pub steps: u64,
}

/// Fluid numbers (docs/model.md §2.1).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct FluidNumbers {
    /// BGK relaxation time `τ` \[steps\].
    pub tau: f64,
    /// Lattice kinematic viscosity `ν_lu = (τ − ½)/3` \[lu\].
    pub nu: f64,
    /// Lattice centre-line velocity `u_max,lu` \[Δx/Δt\].
    pub u_max: f64,
    /// Lattice Mach number `√3 u_max,lu` \[–\].
    pub mach: f64,
    /// Simulated Reynolds number `u_lu N_H/ν_lu` \[–\].
    pub reynolds_simulated: f64,
    /// Physical Reynolds number `u_max H/ν` \[–\].
    pub reynolds_physical: f64,
    /// Developed Poiseuille density drop over the channel, `24 ν_lu u_lu (L/H)/N_H` \[–\] (`ρ = 1 + 3p`,
    /// `dp/dx = −8 ν u_max/H²`, docs/model.md §1.2).
    pub density_drop: f64,
}

/// Elastic numbers of a membrane (the cell or a soft particle), docs/model.md §6.1.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct MembraneNumbers {
    /// Stretching modulus `k_s = ν_lu u_lu / Ca` \[lu\] (tension modulus: an element of rest length ℓ₀ is a spring
    /// `k_s Δx/ℓ₀`).
    pub k_s: f64,
    /// Bending law.
    pub bending_law: BendingLaw,
    /// Bending ratio on this lattice \[–\]: exact law `B/(k_s Δx²)`, study's law `k_b/(k_s Δx)` (cell: `bending_ratio`;
    /// particle: `bending_size_ratio (b/Δx)²`).
    pub bending_ratio: f64,
    /// `bending_ratio · k_s` \[lu\]: the continuum modulus `B` (exact law) or the vertex force constant `k_b`
    /// (study's law).
    pub bending_modulus: f64,
    /// Vertex bending constant `k_b` \[lu\] ([`bending_constant`] on the rest outline), `None` without bending
    /// (ratio 0: no bending model is added).
    pub k_b: Option<f64>,
    /// Area-penalty coefficient `k_a` \[–\] (0: none) with reference pressure [`P_REF`].
    pub area_penalty: f64,
    /// Explicit area stiffness `K_a = k_a p_ref P/A` \[lu\] on the estimated outline ([`BodyEstimate`]).
    pub area_stiffness: f64,
    /// Rest outline \[lu\] (counter-clockwise; the membrane's reference and initial shape).
    pub rest_outline: Vec<Pt2>,
}

/// The cell (docs/model.md §1.1, §6.1–6.2).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct CellNumbers {
    /// Initial centroid \[lu\].
    pub center: Pt2,
    /// Radius (biconcave: half-width) `D/(2Δx)` \[lu\].
    pub radius: f64,
    /// Diameter `D/Δx` \[lu\].
    pub diameter: f64,
    /// Target element length \[lu\].
    pub marker_spacing: f64,
    /// Body over fluid density \[–\].
    pub density_ratio: f64,
    /// Elastic numbers.
    pub membrane: MembraneNumbers,
    /// Geometry estimate (area, perimeter, vertex count, element length).
    pub estimate: BodyEstimate,
}

/// The particle (docs/model.md §1.1, §6.3).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ParticleNumbers {
    /// Mechanics.
    pub mechanics: ParticleMechanics,
    /// Outline.
    pub shape: ParticleShape,
    /// Centroid including the numerical lift \[lu\].
    pub center: Pt2,
    /// Base `b/Δx` \[lu\].
    pub base: f64,
    /// Height `h/Δx` \[lu\] (circle: diameter).
    pub height: f64,
    /// Centroid abscissa `x_P0/Δx` \[lu\].
    pub x: f64,
    /// Wall gap `y_P0/Δx` \[lu\] (before the lift).
    pub gap: f64,
    /// Numerical lift of a soft particle `δ/Δx` \[lu\] (0 for rigid and fixed ones; `particle.min_wall_gap`): the
    /// height of the virtual wall of the bonds and the particle–wall repulsion.
    pub lift: f64,
    /// Numerical lift `δ` \[m\].
    pub lift_phys: f64,
    /// Target element length \[lu\].
    pub marker_spacing: f64,
    /// Particle over fluid density \[–\].
    pub density_ratio: f64,
    /// Elastic numbers of a soft particle (`None` for rigid and fixed ones).
    pub membrane: Option<MembraneNumbers>,
    /// Geometry estimate.
    pub estimate: BodyEstimate,
}

/// The bonds (docs/model.md §6.4, §7), in lattice units.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct BondNumbers {
    /// Bond stiffness `σ = σ̃ ν_lu u_lu/Re` \[lu\] ([`StudyGroups::bond_stiffness_from_sigma_tilde`]).
    pub sigma: f64,
    /// Bond stiffness `σ = σ̃ ρ ν²/H` \[N/m\].
    pub sigma_phys: f64,
    /// Formation cut-off `y_cr/Δx` \[lu\].
    pub y_cr: f64,
    /// Rest length `λ/Δx` \[lu\].
    pub rest_length: f64,
    /// Unstressed rupture rate `k_r0 Δt` \[1/step\].
    pub k_r0: f64,
    /// Unstressed formation rate `k_f0 = k_r0 Δt · (k_f0/k_r0)` \[1/step\] (the kinetics').
    pub k_f0: f64,
    /// `k_f0 Δt` from the SI rate, `(k_r0 · k_f0/k_r0) Δt` \[1/step\] (equal to `k_f0` within round-off): the
    /// number the kinetic step limit checks and the table shows.
    pub k_f0_step: f64,
    /// Thermal energy `k_B T` \[lu\].
    pub k_bt: f64,
    /// Transition-state stiffness `σ_ts = (σ_ts/σ) σ` \[lu\] (Dembo).
    pub sigma_ts: f64,
    /// Bell's reactive compliance `γ/Δx` \[lu\].
    pub gamma: f64,
    /// Bell's exponent at the formation cut-off, `γ σ (y_cr − λ)/(k_B T)` \[–\] (SI).
    pub bell_exponent: f64,
    /// `σ λ²/(2 k_B T)` \[–\].
    pub elastic_over_thermal: f64,
    /// Substrate height: the lower wall or the lifted particle's virtual wall \[lu\].
    pub wall_y: f64,
    /// Estimated ligand count ([`ligand_count`]).
    pub ligands: usize,
    /// Reference bond count `N_L,0` of the table: `adhesion.n_bonds_ref` or the estimate (the run uses the
    /// initial bond count when unset).
    pub n_ref_estimate: f64,
}

/// Contact numbers (docs/model.md §6.1), in lattice units.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ContactNumbers {
    /// Body–body and cell–wall repulsion range \[lu\].
    pub repulsion_range: f64,
    /// Repulsion prefactor \[lu\].
    pub repulsion_strength: f64,
    /// Particle–wall range `d_pw/Δx` \[lu\] (0: off).
    pub particle_wall_range: f64,
    /// Height of the particle's floor \[lu\] (the particle's lift, 0 without one).
    pub particle_wall_y: f64,
    /// The particle–wall law at its cut-off, `C (Δx/d_pw)^{5/2}` \[lu\] (`None` when `contact.phys_particle_wall_range` is 0).
    pub particle_wall_cutoff_force: Option<f64>,
    /// Load-probe distance \[lu\].
    pub probe_distance: f64,
}

/// Geometry estimate of a body used for masses and marker counts (lattice units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyEstimate {
    /// Enclosed area \[lu²\].
    pub area: f64,
    /// Perimeter \[lu\].
    pub perimeter: f64,
    /// Number of vertices (= elements) at the configured marker spacing.
    pub n_vertices: usize,
    /// Mean element length \[lu\].
    pub ds: f64,
}

impl BodyEstimate {
    fn new(area: f64, perimeter: f64, spacing: f64) -> Self {
        let n = ((perimeter / spacing).round() as usize).max(8);
        Self {
            area,
            perimeter,
            n_vertices: n,
            ds: perimeter / n as f64,
        }
    }
    /// Vertex mass `ρ_body A / n_v` \[lu\] for a density ratio.
    pub fn vertex_mass(&self, density_ratio: f64) -> f64 {
        density_ratio * self.area / self.n_vertices as f64
    }
}

/// Geometry estimate of the configured cell (lattice units), if any.
pub fn cell_estimate(cfg: &SceneConfig, conv: &UnitConverter) -> Option<BodyEstimate> {
    let c = cfg.cell.as_ref()?;
    let r = conv.length_to_lattice(0.5 * c.phys_diameter);
    let (a, p) = match c.shape {
        CellShape::Circular | CellShape::Bullet => {
            (std::f64::consts::PI * r * r, 2.0 * std::f64::consts::PI * r)
        }
        CellShape::Biconcave | CellShape::Parachute => (
            BICONCAVE_AREA_OVER_R2 * r * r,
            BICONCAVE_PERIMETER_OVER_R * r,
        ),
    };
    Some(BodyEstimate::new(a, p, c.marker_spacing))
}

/// Geometry estimate of the configured particle (lattice units), if any.
pub fn particle_estimate(cfg: &SceneConfig, conv: &UnitConverter) -> Option<BodyEstimate> {
    let p = cfg.particle.as_ref()?;
    let b = conv.length_to_lattice(p.phys_base);
    let h = conv.length_to_lattice(p.phys_height());
    let (a, per) = match p.shape {
        ParticleShape::Rectangle => (b * h, 2.0 * (b + h)),
        ParticleShape::Circle => (
            std::f64::consts::PI * 0.25 * h * h,
            std::f64::consts::PI * h,
        ),
    };
    Some(BodyEstimate::new(a, per, p.marker_spacing))
}

/// Number of ligands on the particle (estimate before the bodies are built). `adhesion.ligand_placement =
/// "spacing"`: `round(L/spacing)` with `L` the wall-facing length ([`ParticleConfig::phys_ligand_path_length`]),
/// independent of the grid (60 for the study's 2 μm base); `"per_element"`: `round(ρ_L × base elements)`
/// (rectangle: elements on the base edge; circle: the lower 1/4 of the outline) \[assumption, docs/model.md §2.2\].
///
/// [`ParticleConfig::phys_ligand_path_length`]: crate::config::ParticleConfig::phys_ligand_path_length
pub fn ligand_count(cfg: &SceneConfig, conv: &UnitConverter) -> usize {
    let (Some(p), Some(est)) = (cfg.particle.as_ref(), particle_estimate(cfg, conv)) else {
        return 0;
    };
    let a = cfg.adhesion_or_default();
    if a.ligand_placement == LigandPlacement::Spacing {
        return (p.phys_ligand_path_length() / a.phys_ligand_spacing).round() as usize;
    }
    let base_elems = match p.shape {
        ParticleShape::Rectangle => conv.length_to_lattice(p.phys_base) / est.ds,
        ParticleShape::Circle => est.n_vertices as f64 / 4.0,
    };
    (a.ligand_density * base_elems).round() as usize
}

/// Grid size `(nx, ny) = (round(L/Δx) + 1, N_H + 1)` (on-node walls).
pub fn grid_shape(cfg: &SceneConfig, conv: &UnitConverter) -> (usize, usize) {
    let nx = (cfg.channel.length_ratio * conv.n_h() as f64).round() as usize + 1;
    (nx, conv.n_h() + 1)
}

/// Steps to reach `run.t_end`, rounded up.
pub fn total_steps(cfg: &SceneConfig, conv: &UnitConverter) -> u64 {
    conv.steps_for_convective_time(cfg.run.t_end).ceil() as u64
}

/// The vertex bending constant of a membrane \[lu\] from its configured ratio (docs/model.md §6.1):
///
/// - study's law (a force): `k_b = ratio · k_s · Δx`;
/// - exact law (an energy, `E = ½ k_b Σ (θ − θ₀)²`): the ratio fixes the continuum bending modulus
///   `B = ratio · k_s · Δx²`, and `k_b = B / ℓ̄₀` ([`membrane::ExactBending::from_modulus`]), so refining the markers
///   leaves the membrane's bending unchanged.
///
/// # Errors
/// [`CasesError::Physics`] for a non-positive modulus.
pub fn bending_constant(
    law: BendingLaw,
    ratio: f64,
    k_s: f64,
    mesh: &Mesh,
) -> Result<f64, CasesError> {
    match law {
        BendingLaw::Seed => Ok(ratio * k_s),
        BendingLaw::Exact => membrane::ExactBending::from_modulus(ratio * k_s, mesh)
            .map(|b| b.k_b())
            .map_err(|e| phys("bending modulus", e)),
    }
}

/// Elastic numbers of a membrane with rest outline `rest` (bending only when `ratio > 0`, as the build adds it).
#[allow(clippy::too_many_arguments)]
fn membrane_numbers(
    body: &'static str,
    rest: Vec<Pt2>,
    k_s: f64,
    law: BendingLaw,
    ratio: f64,
    bending_on: bool,
    area_penalty: f64,
    est: &BodyEstimate,
) -> Result<MembraneNumbers, CasesError> {
    let k_b = if bending_on {
        let mesh = Mesh::from_reference(rest.clone()).map_err(|e| phys(body, e))?;
        Some(bending_constant(law, ratio, k_s, &mesh)?)
    } else {
        None
    };
    Ok(MembraneNumbers {
        k_s,
        bending_law: law,
        bending_ratio: ratio,
        bending_modulus: ratio * k_s,
        k_b,
        area_penalty,
        area_stiffness: area_penalty * P_REF * est.perimeter / est.area,
        rest_outline: rest,
    })
}

impl BondNumbers {
    /// The bond parameters of `a` in lattice units on `conv`'s lattice, with the substrate at `wall_y` \[lu\]
    /// (the arithmetic `crate::coupling::adhesion::AdhesionLink::new` builds the population with); `ligands` and
    /// `n_ref_estimate` are set from `ligands`.
    ///
    /// # Errors
    /// [`CasesError::Units`] for a non-positive or non-finite `σ̃`.
    pub fn new(
        a: &AdhesionConfig,
        conv: &UnitConverter,
        wall_y: f64,
        ligands: usize,
    ) -> Result<Self, CasesError> {
        let sigma = conv.bond_stiffness_from_sigma_tilde(a.sigma_tilde)?;
        let sigma_phys = conv.bond_stiffness_physical(a.sigma_tilde);
        let rest_length = conv.length_to_lattice(a.phys_rest_length);
        let k_r0 = conv.rate_to_lattice(a.phys_k_r0);
        let k_bt = conv.energy_to_lattice(a.phys_kbt);
        Ok(Self {
            sigma,
            sigma_phys,
            y_cr: conv.length_to_lattice(a.phys_y_cr),
            rest_length,
            k_r0,
            k_f0: k_r0 * a.kf_over_kr0,
            k_f0_step: conv.rate_to_lattice(a.phys_k_r0 * a.kf_over_kr0),
            k_bt,
            sigma_ts: a.sigma_ts_ratio * sigma,
            gamma: conv.length_to_lattice(a.phys_gamma),
            bell_exponent: a.phys_gamma * sigma_phys * (a.phys_y_cr - a.phys_rest_length)
                / a.phys_kbt,
            elastic_over_thermal: sigma * rest_length * rest_length / (2.0 * k_bt),
            wall_y,
            ligands,
            n_ref_estimate: a.n_bonds_ref.unwrap_or(ligands as f64),
        })
    }
}

impl Resolved {
    /// Validates `cfg` and resolves it: the user's fields are range-checked, every lattice number is computed, and
    /// the derived numbers are checked (bond stiffness and Bell exponent, `k_f0 Δt`, the enforced stability numbers,
    /// the memory estimate), each refusal naming the user's field that sets the number.
    ///
    /// # Errors
    /// As [`SceneConfig::validate`].
    pub fn new(cfg: &SceneConfig) -> Result<Self, CasesError> {
        let conv = cfg.check_fields()?;
        let r = Self::compute(cfg, conv)?;
        r.check_derived()?;
        Ok(r)
    }

    /// Resolves `cfg` on the lattice of `conv` without validating (for a configuration known to be valid, e.g.
    /// to render the table of a validated one).
    ///
    /// # Errors
    /// [`CasesError::Units`] for a non-positive Ca or σ̃, [`CasesError::Physics`] when a membrane rejects the rest
    /// outline or bending modulus.
    pub fn compute(cfg: &SceneConfig, conv: UnitConverter) -> Result<Self, CasesError> {
        let (nx, ny) = grid_shape(cfg, &conv);
        let n_h = conv.n_h();
        let grid = Grid {
            nx,
            ny,
            n_h,
            height: (ny - 1) as f64,
            length: (nx - 1) as f64,
            length_exact: conv.length_to_lattice(cfg.channel.phys_length()),
            steps_exact: conv.steps_for_convective_time(cfg.run.t_end),
            steps: total_steps(cfg, &conv),
        };
        let fluid = FluidNumbers {
            tau: conv.tau(),
            nu: conv.nu(),
            u_max: conv.u_max(),
            mach: conv.mach(),
            reynolds_simulated: conv.simulated_reynolds(),
            reynolds_physical: conv.physical_reynolds(),
            density_drop: 24.0 * conv.nu() * conv.u_max() * cfg.channel.length_ratio / n_h as f64,
        };
        let cell = match (cfg.cell.as_ref(), cell_estimate(cfg, &conv)) {
            (Some(c), Some(estimate)) => {
                let center = Pt2::new(
                    conv.length_to_lattice(c.phys_center[0]),
                    conv.length_to_lattice(c.phys_center[1]),
                );
                let radius = conv.length_to_lattice(0.5 * c.phys_diameter);
                let rest = match c.shape {
                    CellShape::Circular | CellShape::Bullet => {
                        membrane::shapes::circle(center, radius, c.marker_spacing)
                    }
                    CellShape::Biconcave | CellShape::Parachute => membrane::shapes::biconcave(
                        center,
                        radius,
                        c.marker_spacing,
                        membrane::BiconcaveThickness::Pozrikidis,
                    ),
                }
                .map_err(|e| phys("cell shape", e))?;
                let k_s = conv.membrane_stiffness_from_ca(c.ca)?;
                let membrane = membrane_numbers(
                    "cell mesh",
                    rest,
                    k_s,
                    c.bending_law,
                    c.bending_ratio,
                    c.bending_ratio > 0.0,
                    c.area_penalty,
                    &estimate,
                )?;
                Some(CellNumbers {
                    center,
                    radius,
                    diameter: conv.length_to_lattice(c.phys_diameter),
                    marker_spacing: c.marker_spacing,
                    density_ratio: c.density_ratio,
                    membrane,
                    estimate,
                })
            }
            _ => None,
        };
        let particle = match (cfg.particle.as_ref(), particle_estimate(cfg, &conv)) {
            (Some(p), Some(estimate)) => {
                let c = p.phys_center();
                let lift_phys = p.lift(conv.dx());
                let lift = conv.length_to_lattice(lift_phys);
                let center = Pt2::new(
                    conv.length_to_lattice(c[0]),
                    conv.length_to_lattice(c[1]) + lift,
                );
                let base = conv.length_to_lattice(p.phys_base);
                let height = conv.length_to_lattice(p.phys_height());
                let membrane = if p.mechanics == ParticleMechanics::Soft {
                    let rest = match p.shape {
                        ParticleShape::Rectangle => {
                            membrane::shapes::rectangle(center, base, height, p.marker_spacing)
                        }
                        ParticleShape::Circle => {
                            membrane::shapes::circle(center, 0.5 * height, p.marker_spacing)
                        }
                    }
                    .map_err(|e| phys("particle shape", e))?;
                    let k_s = conv.membrane_stiffness_from_ca(p.ca)?;
                    Some(membrane_numbers(
                        "particle mesh",
                        rest,
                        k_s,
                        p.bending_law,
                        p.bending_ratio_lattice(&conv),
                        p.bending_size_ratio > 0.0,
                        p.area_penalty,
                        &estimate,
                    )?)
                } else {
                    None
                };
                Some(ParticleNumbers {
                    mechanics: p.mechanics,
                    shape: p.shape,
                    center,
                    base,
                    height,
                    x: conv.length_to_lattice(p.phys_x),
                    gap: conv.length_to_lattice(p.phys_gap),
                    lift,
                    lift_phys,
                    marker_spacing: p.marker_spacing,
                    density_ratio: p.density_ratio,
                    membrane,
                    estimate,
                })
            }
            _ => None,
        };
        let particle_lift = particle.as_ref().map_or(0.0, |p| p.lift);
        let bonds = if cfg.has_bonds() {
            Some(BondNumbers::new(
                &cfg.adhesion_or_default(),
                &conv,
                particle_lift,
                ligand_count(cfg, &conv),
            )?)
        } else {
            None
        };
        let contact = (cell.is_some() || particle.is_some()).then(|| {
            let d = conv.length_to_lattice(cfg.contact.phys_particle_wall_range);
            ContactNumbers {
                repulsion_range: cfg.contact.repulsion_range,
                repulsion_strength: cfg.contact.repulsion_strength,
                particle_wall_range: d,
                particle_wall_y: particle_lift,
                particle_wall_cutoff_force: (cfg.contact.phys_particle_wall_range > 0.0).then(
                    || {
                        crate::coupling::contact::particle_wall_params(&cfg.contact, d)
                            .untruncated_force(d)
                    },
                ),
                probe_distance: cfg.ibm.probe_distance,
            }
        });
        let stability = stability::numbers(
            cfg,
            &conv,
            &fluid,
            cell.as_ref(),
            particle.as_ref(),
            bonds.as_ref(),
        );
        Ok(Self {
            config: cfg.clone(),
            units: conv,
            grid,
            fluid,
            cell,
            particle,
            bonds,
            contact,
            stability,
        })
    }
}
