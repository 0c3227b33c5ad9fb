//! Stability numbers of a resolved scene with their limits ([`StabilityNumber`]).

use super::{BondNumbers, CellNumbers, FluidNumbers, ParticleNumbers, Resolved};
use crate::config::{KINETIC_STEP_LIMIT, MEMBRANE_STABILITY_LIMIT, ParticleMechanics, SceneConfig};
use crate::error::CasesError;
use lbm_core::units::UnitConverter;

/// Scene limit on `1/(τ − ½)` (τ ≥ 0.6): the Zou–He channel is unstable at τ ≤ 0.55 (measured, docs/stability.md).
pub const SCENE_INV_TAU_LIMIT: f64 = 10.0 + 1e-9; // τ = 0.6 itself is accepted (rounding slack)
/// Limit on the developed Poiseuille density drop `24ν u_max L/H²` (lattice units) \[–\].
pub const DENSITY_DROP_LIMIT: f64 = 0.05;
/// Limit on the membrane stiffness `K_s = ν u_max/Ca` in lattice units under the explicit coupling. Measured on
/// full runs to t·u_max/H = 5 (docs/stability.md, "Explicit membrane bound"): a circular cell alone at N_H = 30,
/// τ = 1 runs at K_s = 0.093, self-intersects at t·u_max/H ≈ 2.6 at 0.111 and before 0.5 at 0.139 (the earlier bound
/// 0.2 came from 3000-step runs). Two membranes within a kernel width of each other need about half of it (the soft
/// default scene oscillates with period 2 at K_s = 0.093 and runs at 0.046).
pub const EXPLICIT_KS_LIMIT: f64 = 0.1;
/// Limit on the area-penalty stiffness `K_a = k_a p_ref P/A` in lattice units under the explicit coupling
/// (measured stable at 0.9, unstable at 1.8).
pub const EXPLICIT_KA_LIMIT: f64 = 1.0;

/// A stability number with its limit.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityNumber {
    /// Name of the number (e.g. `lattice Mach`).
    pub name: &'static str,
    /// Config field to change if it is violated.
    pub field: &'static str,
    /// Value.
    pub value: f64,
    /// Accepted upper bound (`value <= limit`); for `τ` the lower bound is checked in [`UnitConverter`].
    pub limit: f64,
    /// Why the limit exists.
    pub reason: &'static str,
    /// What to change.
    pub remedy: &'static str,
    /// Whether validation rejects a violation (false: reported only, e.g. membranes are sub-stepped
    /// automatically by `membrane::StabilityPolicy::AutoSubstep`).
    pub enforced: bool,
}

impl StabilityNumber {
    /// `value <= limit` and finite.
    pub fn ok(&self) -> bool {
        self.value.is_finite() && self.value <= self.limit
    }
}

/// Stability numbers of a configuration on `conv`'s lattice (lattice Mach, τ margin, Poiseuille density drop,
/// explicit membrane stiffnesses, membrane spring–mass numbers, kinetic step probability, bond spring–mass
/// number): [`Resolved::stability`] of [`Resolved::compute`].
///
/// # Errors
/// As [`Resolved::compute`].
pub fn stability_numbers(
    cfg: &SceneConfig,
    conv: &UnitConverter,
) -> Result<Vec<StabilityNumber>, CasesError> {
    Ok(Resolved::compute(cfg, *conv)?.stability)
}

/// Wall-facing (ligand-bearing) length of the configured particle \[m\], 0 without one.
fn cfg_particle_path(cfg: &SceneConfig) -> f64 {
    cfg.particle
        .as_ref()
        .map_or(0.0, |p| p.phys_ligand_path_length())
}

pub(super) fn numbers(
    cfg: &SceneConfig,
    conv: &UnitConverter,
    fluid: &FluidNumbers,
    cell: Option<&CellNumbers>,
    particle: Option<&ParticleNumbers>,
    bonds: Option<&BondNumbers>,
) -> Vec<StabilityNumber> {
    let mut out = vec![
        StabilityNumber {
            name: "lattice Mach √3·u_max,lu",
            field: "lattice.mach_limit",
            value: fluid.mach,
            limit: conv.mach_limit(),
            reason: "compressibility error O(Ma²)",
            remedy: "lower lattice.simulated_re or lattice.u_max_lattice, or raise lattice.n_h",
            enforced: true,
        },
        StabilityNumber {
            name: "1/(τ − ½)",
            field: "lattice.tau",
            value: 1.0 / (fluid.tau - 0.5),
            limit: SCENE_INV_TAU_LIMIT,
            reason: "the Zou–He channel blows up for τ <= 0.55 (measured, docs/stability.md); τ >= 0.6",
            remedy: "raise lattice.tau (with lattice.simulated_re fixed this lowers the steps too)",
            enforced: true,
        },
        StabilityNumber {
            name: "Poiseuille density drop 24ν u_max L/H²",
            field: "lattice.tau",
            value: fluid.density_drop,
            limit: DENSITY_DROP_LIMIT,
            reason: "a larger drop makes the channel compressible (τ = 5, N_H = 16: 0.21, pressure drop +27 %, \
                     mass +2.5 %, measured)",
            remedy: "lower lattice.tau or lattice.simulated_re, or raise lattice.n_h",
            enforced: true,
        },
    ];
    let explicit = cfg.ibm.membrane_coupling == crate::config::MembraneCoupling::ExplicitForce;
    let membranes = cell
        .map(|c| ("cell.ca", "cell.area_penalty", &c.membrane))
        .into_iter()
        .chain(particle.and_then(|p| {
            p.membrane
                .as_ref()
                .map(|m| ("particle.ca", "particle.area_penalty", m))
        }));
    if explicit {
        for (ca_field, ka_field, m) in membranes {
            out.push(StabilityNumber {
                name: "explicit membrane stiffness K_s = ν u_max/Ca (lu)",
                field: ca_field,
                value: m.k_s,
                limit: EXPLICIT_KS_LIMIT,
                reason: "cell alone, τ = 1, to t* = 5: K_s = 0.093 runs, 0.111 and 0.139 self-intersect (measured, docs/stability.md); two membranes in contact need about half",
                remedy: "raise the Ca, or lower lattice.simulated_re or lattice.tau",
                enforced: true,
            });
            out.push(StabilityNumber {
                name: "explicit area stiffness K_a = k_a p_ref P/A (lu)",
                field: ka_field,
                value: m.area_stiffness,
                limit: EXPLICIT_KA_LIMIT,
                reason: "cell alone at N_H = 16: K_a = 0.9 (k_a = 10) stable, 1.8 (k_a = 20) diverges (measured)",
                remedy: "lower the area penalty, or raise lattice.n_h",
                enforced: true,
            });
        }
    }
    if let Some(c) = cell {
        let est = &c.estimate;
        let k_edge = c.membrane.k_s / est.ds;
        out.push(StabilityNumber {
            name: "cell membrane S = 4k_e Δt²/(4 m_v)",
            field: "cell.ca",
            value: k_edge / est.vertex_mass(c.density_ratio),
            limit: MEMBRANE_STABILITY_LIMIT,
            reason: "membrane crate's S of the study's coupling (spring bound; sub-stepped); not used by the default explicit coupling",
            remedy: "lower lattice.simulated_re (or u_max_lattice), raise cell.ca, or coarsen cell.marker_spacing",
            enforced: false,
        });
    }
    if let Some(p) = particle {
        let est = &p.estimate;
        let m_v = est.vertex_mass(p.density_ratio);
        if let Some(m) = &p.membrane {
            out.push(StabilityNumber {
                name: "particle membrane S = 4k_e Δt²/(4 m_v)",
                field: "particle.ca",
                value: m.k_s / est.ds / m_v,
                limit: MEMBRANE_STABILITY_LIMIT,
                reason: "membrane crate's S of the study's coupling (spring bound; sub-stepped); not used by the default explicit coupling",
                remedy: "lower lattice.simulated_re, raise particle.ca, or raise lattice.n_h",
                enforced: false,
            });
        }
        if let Some(b) = bonds {
            out.push(StabilityNumber {
                name: "bond formation k_f0·Δt",
                field: "adhesion.phys_k_r0",
                value: b.k_f0_step,
                limit: KINETIC_STEP_LIMIT,
                reason: "per-step probability 1 − exp(−kΔt) must resolve the kinetics",
                remedy: "lower adhesion.phys_k_r0 or adhesion.kf_over_kr0, or refine lattice.n_h",
                enforced: true,
            });
            // soft: the bonds on a vertex of mass m_v (the ligands on one element length ds, at least one);
            // rigid: all ligands in parallel on the body mass
            let path = conv.length_to_lattice(cfg_particle_path(cfg));
            let per_vertex = if path > 0.0 {
                (b.ligands as f64 * est.ds / path).max(1.0)
            } else {
                1.0
            };
            let (stiff, mass) = match p.mechanics {
                ParticleMechanics::Soft => (b.sigma * per_vertex, m_v),
                _ => (
                    b.sigma * b.ligands.max(1) as f64,
                    p.density_ratio * est.area,
                ),
            };
            out.push(StabilityNumber {
                name: "bond spring S = σΔt²/(4m)",
                field: "adhesion.sigma_tilde",
                value: stiff / (4.0 * mass),
                limit: MEMBRANE_STABILITY_LIMIT,
                reason: "explicit update of the bonded vertices/body (same form as the membrane S)",
                remedy: "lower adhesion.sigma_tilde or lattice.simulated_re",
                enforced: true,
            });
        }
    }
    out
}
