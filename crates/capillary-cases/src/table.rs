//! The run's parameter table in the form of the study's (missing) Table 1: every parameter in SI, in lattice
//! units and as its dimensionless group, followed by the stability numbers and their limits.
//!
//! Printed at the start of every run and saved beside its output as `parameters.md` and `parameters.csv`.
//!
//! Stiffness reading (docs/model.md §6.1, §10.1) \[assumption\]: the study's `k_s = ρνu_max/Ca` is a membrane
//! modulus (force per length); an element of rest length `ℓ₀` is a spring of constant `k_s Δx/ℓ₀`, equal to the
//! study's `k_s` when elements are one lattice spacing long. This keeps the membrane response independent of the
//! marker spacing.

use crate::config::{
    CellShape, KINETIC_STEP_LIMIT, MEMBRANE_STABILITY_LIMIT, ParticleMechanics, ParticleShape,
    RateLawKind, SceneConfig,
};
use crate::error::CasesError;
use lbm_core::units::UnitConverter;
use std::fmt::Write as _;

/// Area of the Evans–Fung biconcave contour over `R²`, `R` the half-width (docs/model.md §8.2) \[derived\].
pub const BICONCAVE_AREA_OVER_R2: f64 = 0.891_231;
/// Perimeter of the Evans–Fung biconcave contour over `R` (docs/model.md §8.2) \[derived\].
pub const BICONCAVE_PERIMETER_OVER_R: f64 = 4.928_845;

/// One row of the parameter table.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamRow {
    /// Parameter name.
    pub name: String,
    /// Symbol as in docs/model.md.
    pub symbol: &'static str,
    /// Value in SI (None if dimensionless only).
    pub si: Option<f64>,
    /// SI unit (empty for dimensionless).
    pub unit: &'static str,
    /// Value in lattice units (None if not meaningful).
    pub lattice: Option<f64>,
    /// Dimensionless group: name and value.
    pub group: Option<(&'static str, f64)>,
    /// Provenance tag: `study`, `derived`, `assumption` or `config`.
    pub source: &'static str,
}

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

/// Number of ligand-bearing base elements: `round(ρ_L × base elements)` (rectangle: elements on the base edge;
/// circle: elements within `y_cr` of the wall at rest are counted the same way, i.e. the lower 1/4 of the outline)
/// \[assumption, docs/model.md §2.2\].
pub fn ligand_count(cfg: &SceneConfig, conv: &UnitConverter) -> usize {
    let (Some(p), Some(est)) = (cfg.particle.as_ref(), particle_estimate(cfg, conv)) else {
        return 0;
    };
    let base_elems = match p.shape {
        ParticleShape::Rectangle => conv.length_to_lattice(p.phys_base) / est.ds,
        ParticleShape::Circle => est.n_vertices as f64 / 4.0,
    };
    (cfg.adhesion_or_default().ligand_density * base_elems).round() as usize
}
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

/// What to look at when a run stops: for a failure of the explicit membrane coupling (a self-intersecting or
/// inverted chain, non-finite IB fields, a body leaving the domain or crossing a wall, the fluid's density or
/// Mach check), the membranes' explicit stiffness K_s against [`EXPLICIT_KS_LIMIT`] with the fields that move it,
/// and a soft particle's thickness in lattice spacings (a soft particle a few Δx thick is not resolved by the
/// 3Δx kernel: the matrix's soft cases fail at N_H = 30, docs/reproduction.md). Empty for other errors.
pub fn failure_hint(cfg: &SceneConfig, conv: &UnitConverter, e: &CasesError) -> String {
    let coupling = match e {
        CasesError::Physics { stage, .. } => matches!(
            *stage,
            "membrane advection"
                | "membrane markers"
                | "membrane forces"
                | "membrane step"
                | "ibm"
                | "contact"
                | "fluid"
        ),
        CasesError::NonFinite { .. } => true,
        _ => false,
    };
    if !coupling || (cfg.cell.is_none() && cfg.particle.is_none()) {
        return String::new();
    }
    let mut parts: Vec<String> = Vec::new();
    if let Ok(numbers) = stability_numbers(cfg, conv) {
        for n in numbers
            .iter()
            .filter(|n| n.name.starts_with("explicit membrane stiffness"))
        {
            parts.push(format!(
                "K_s = {:.3} lu of `{}` (limit {}, about half where two membranes meet; {})",
                n.value, n.field, n.limit, n.remedy
            ));
        }
    }
    if let Some(p) = cfg
        .particle
        .as_ref()
        .filter(|p| p.mechanics == ParticleMechanics::Soft)
    {
        let h = p.aspect_ratio * p.phys_base / conv.dx();
        parts.push(format!(
            "the soft particle is {h:.1}Δx thick (raise `lattice.n_h` to resolve it)"
        ));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!("; explicit coupling: {}", parts.join("; "))
    }
}

/// Stability numbers of a configuration (lattice Mach, τ margin, membrane spring–mass numbers, kinetic step
/// probabilities, bond spring–mass number).
///
/// # Errors
/// [`CasesError::Units`] if the membrane stiffness cannot be formed (non-positive Ca).
pub fn stability_numbers(
    cfg: &SceneConfig,
    conv: &UnitConverter,
) -> Result<Vec<StabilityNumber>, CasesError> {
    let mut out = vec![
        StabilityNumber {
            name: "lattice Mach √3·u_max,lu",
            field: "lattice.mach_limit",
            value: conv.mach(),
            limit: conv.mach_limit(),
            reason: "compressibility error O(Ma²)",
            remedy: "lower lattice.simulated_re or lattice.u_max_lattice, or raise lattice.n_h",
            enforced: true,
        },
        StabilityNumber {
            name: "1/(τ − ½)",
            field: "lattice.tau",
            value: 1.0 / (conv.tau() - 0.5),
            limit: SCENE_INV_TAU_LIMIT,
            reason: "the Zou–He channel blows up for τ <= 0.55 (measured, docs/stability.md); τ >= 0.6",
            remedy: "raise lattice.tau (with lattice.simulated_re fixed this lowers the steps too)",
            enforced: true,
        },
        StabilityNumber {
            name: "Poiseuille density drop 24ν u_max L/H²",
            field: "lattice.tau",
            value: 24.0 * conv.nu() * conv.u_max() * cfg.channel.length_ratio / conv.n_h() as f64,
            limit: DENSITY_DROP_LIMIT,
            reason: "a larger drop makes the channel compressible (τ = 5, N_H = 16: 0.21, pressure drop +27 %, \
                     mass +2.5 %, measured)",
            remedy: "lower lattice.tau or lattice.simulated_re, or raise lattice.n_h",
            enforced: true,
        },
    ];
    let explicit =
        cfg.ibm.membrane_coupling == crate::coupling::membrane::MembraneCoupling::ExplicitForce;
    let membranes = cfg
        .cell
        .as_ref()
        .map(|c| {
            (
                "cell.ca",
                "cell.area_penalty",
                c.ca,
                c.area_penalty,
                cell_estimate(cfg, conv),
            )
        })
        .into_iter()
        .chain(cfg.particle.as_ref().and_then(|p| {
            (p.mechanics == ParticleMechanics::Soft).then(|| {
                (
                    "particle.ca",
                    "particle.area_penalty",
                    p.ca,
                    p.area_penalty,
                    particle_estimate(cfg, conv),
                )
            })
        }));
    for (ca_field, ka_field, ca, k_a, est) in membranes {
        if !explicit {
            break;
        }
        out.push(StabilityNumber {
            name: "explicit membrane stiffness K_s = ν u_max/Ca (lu)",
            field: ca_field,
            value: conv.membrane_stiffness_from_ca(ca)?,
            limit: EXPLICIT_KS_LIMIT,
            reason: "cell alone, τ = 1, to t* = 5: K_s = 0.093 runs, 0.111 and 0.139 self-intersect (measured, docs/stability.md); two membranes in contact need about half",
            remedy: "raise the Ca, or lower lattice.simulated_re or lattice.tau",
            enforced: true,
        });
        if let Some(est) = est {
            out.push(StabilityNumber {
                name: "explicit area stiffness K_a = k_a p_ref P/A (lu)",
                field: ka_field,
                value: k_a * crate::scene::P_REF * est.perimeter / est.area,
                limit: EXPLICIT_KA_LIMIT,
                reason: "cell alone at N_H = 16: K_a = 0.9 (k_a = 10) stable, 1.8 (k_a = 20) diverges (measured)",
                remedy: "lower the area penalty, or raise lattice.n_h",
                enforced: true,
            });
        }
    }
    if let (Some(c), Some(est)) = (cfg.cell.as_ref(), cell_estimate(cfg, conv)) {
        let ks = conv.membrane_stiffness_from_ca(c.ca)?;
        let k_edge = ks / est.ds;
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
    if let (Some(p), Some(est)) = (cfg.particle.as_ref(), particle_estimate(cfg, conv)) {
        let m_v = est.vertex_mass(p.density_ratio);
        if p.mechanics == ParticleMechanics::Soft {
            let ks = conv.membrane_stiffness_from_ca(p.ca)?;
            out.push(StabilityNumber {
                name: "particle membrane S = 4k_e Δt²/(4 m_v)",
                field: "particle.ca",
                value: ks / est.ds / m_v,
                limit: MEMBRANE_STABILITY_LIMIT,
                reason: "membrane crate's S of the study's coupling (spring bound; sub-stepped); not used by the default explicit coupling",
                remedy: "lower lattice.simulated_re, raise particle.ca, or raise lattice.n_h",
                enforced: false,
            });
        }
        if p.mechanics != ParticleMechanics::Fixed {
            let a = cfg.adhesion_or_default();
            let sigma = conv.bond_stiffness_from_sigma_tilde(a.sigma_tilde)?;
            let kf_dt = conv.rate_to_lattice(a.phys_k_r0 * a.kf_over_kr0);
            out.push(StabilityNumber {
                name: "bond formation k_f0·Δt",
                field: "adhesion.phys_k_r0",
                value: kf_dt,
                limit: KINETIC_STEP_LIMIT,
                reason: "per-step probability 1 − exp(−kΔt) must resolve the kinetics",
                remedy: "lower adhesion.phys_k_r0 or adhesion.kf_over_kr0, or refine lattice.n_h",
                enforced: true,
            });
            // soft: one bond on a vertex of mass m_v; rigid: all ligands in parallel on the body mass
            let (stiff, mass) = match p.mechanics {
                ParticleMechanics::Soft => (sigma, m_v),
                _ => (
                    sigma * ligand_count(cfg, conv).max(1) as f64,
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
    Ok(out)
}

/// The full table.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterTable {
    /// Scene name.
    pub scene: String,
    /// Parameter rows.
    pub rows: Vec<ParamRow>,
    /// Stability numbers.
    pub stability: Vec<StabilityNumber>,
    /// Lattice nodes `nx × ny`.
    pub nodes: (usize, usize),
    /// Steps to `run.t_end`.
    pub steps: u64,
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

fn row(
    name: impl Into<String>,
    symbol: &'static str,
    si: Option<f64>,
    unit: &'static str,
    lattice: Option<f64>,
    group: Option<(&'static str, f64)>,
    source: &'static str,
) -> ParamRow {
    ParamRow {
        name: name.into(),
        symbol,
        si,
        unit,
        lattice,
        group,
        source,
    }
}

/// The bending row of a membrane (`body` = "cell" or "particle"): the study's law as a vertex force constant
/// `k_b = ratio·k_s Δx` \[N\], the exact law as the continuum modulus `B = ratio·k_s Δx²` \[J\]
/// ([`crate::scene::bending_constant`]). `symbols` are the two laws' symbols.
/// `ratio` is `B/(k_s Δx²)` (exact law) or `k_b/(k_s Δx)` (study's law); `group` overrides the dimensionless
/// column (the particle's `B/(k_s b²)`).
#[allow(clippy::too_many_arguments)]
fn bending_row(
    body: &str,
    symbols: [&'static str; 2],
    law: crate::config::BendingLaw,
    ratio: f64,
    group: Option<(&'static str, f64)>,
    ks: f64,
    conv: &UnitConverter,
    source: &'static str,
) -> ParamRow {
    match law {
        crate::config::BendingLaw::Seed => row(
            format!("{body} bending constant (study's law, a force)"),
            symbols[0],
            Some(conv.force_to_physical(ratio * ks)),
            "N",
            Some(ratio * ks),
            Some(group.unwrap_or(("k_b/(k_s Δx)", ratio))),
            source,
        ),
        crate::config::BendingLaw::Exact => row(
            format!("{body} bending modulus (exact law; vertex constant B/ℓ₀)"),
            symbols[1],
            Some(conv.force_to_physical(ratio * ks) * conv.dx()),
            "J",
            Some(ratio * ks),
            Some(group.unwrap_or(("B/(k_s Δx²)", ratio))),
            source,
        ),
    }
}

impl ParameterTable {
    /// Builds the table for a validated configuration.
    ///
    /// # Errors
    /// As [`stability_numbers`].
    pub fn new(cfg: &SceneConfig, conv: &UnitConverter) -> Result<Self, CasesError> {
        let ch = &cfg.channel;
        let s = conv.scales();
        let mut rows = vec![
            row(
                "channel width",
                "H",
                Some(ch.phys_height),
                "m",
                Some(conv.n_h() as f64),
                None,
                "study",
            ),
            row(
                "channel length",
                "L",
                Some(ch.phys_length()),
                "m",
                Some(conv.length_to_lattice(ch.phys_length())),
                Some(("L/H", ch.length_ratio)),
                "study",
            ),
            row(
                "lattice spacing",
                "Δx",
                Some(conv.dx()),
                "m",
                Some(1.0),
                Some(("N_H = H/Δx", conv.n_h() as f64)),
                "assumption",
            ),
            row(
                "time step",
                "Δt",
                Some(conv.dt()),
                "s",
                Some(1.0),
                Some(("Δt·u_max/H", conv.u_max() / conv.n_h() as f64)),
                "derived",
            ),
            row(
                "relaxation time",
                "τ",
                None,
                "",
                Some(conv.tau()),
                None,
                "assumption",
            ),
            row(
                "collision operator",
                cfg.lattice.collision.name(),
                None,
                "",
                None,
                None,
                "study (bgk) / option",
            ),
            row(
                "fluid density",
                "ρ",
                Some(s.phys_rho),
                "kg/m³",
                Some(1.0),
                None,
                "study",
            ),
            row(
                "kinematic viscosity (physical)",
                "ν",
                Some(s.phys_nu),
                "m²/s",
                None,
                Some(("Re = u_max H/ν", conv.physical_reynolds())),
                "study",
            ),
            row(
                "kinematic viscosity (simulated)",
                "ν_sim",
                Some(conv.velocity_to_physical(conv.nu()) * conv.dx()),
                "m²/s",
                Some(conv.nu()),
                Some(("Re_sim", conv.simulated_reynolds())),
                "assumption",
            ),
            row(
                "centre-line velocity",
                "u_max",
                Some(s.phys_u_max),
                "m/s",
                Some(conv.u_max()),
                Some(("Ma", conv.mach())),
                "study",
            ),
            row(
                "end time",
                "t_end",
                Some(conv.time_to_physical(conv.steps_for_convective_time(cfg.run.t_end))),
                "s",
                Some(conv.steps_for_convective_time(cfg.run.t_end)),
                Some(("t·u_max/H", cfg.run.t_end)),
                "config",
            ),
        ];
        if let (Some(c), Some(est)) = (cfg.cell.as_ref(), cell_estimate(cfg, conv)) {
            let ks = conv.membrane_stiffness_from_ca(c.ca)?;
            rows.push(row(
                format!("cell diameter ({:?})", c.shape).to_lowercase(),
                "D",
                Some(c.phys_diameter),
                "m",
                Some(conv.length_to_lattice(c.phys_diameter)),
                Some(("D/H", c.phys_diameter / ch.phys_height)),
                "study",
            ));
            rows.push(row(
                "cell centre x",
                "x_c0",
                Some(c.phys_center[0]),
                "m",
                Some(conv.length_to_lattice(c.phys_center[0])),
                Some(("x/H", c.phys_center[0] / ch.phys_height)),
                "study",
            ));
            rows.push(row(
                "cell centre y",
                "y_c0",
                Some(c.phys_center[1]),
                "m",
                Some(conv.length_to_lattice(c.phys_center[1])),
                Some(("y/H", c.phys_center[1] / ch.phys_height)),
                "study",
            ));
            rows.push(row(
                "cell stretching modulus",
                "k_s",
                Some(conv.stiffness_to_physical(ks)),
                "N/m",
                Some(ks),
                Some(("Ca = ρνu_max/k_s", c.ca)),
                "study",
            ));
            let bending_source = if c.bending_ratio == 0.0 {
                "study"
            } else {
                "assumption"
            };
            rows.push(bending_row(
                "cell",
                ["k_b", "B"],
                c.bending_law,
                c.bending_ratio,
                None,
                ks,
                conv,
                bending_source,
            ));
            rows.push(row(
                "cell area penalty",
                "k_a",
                None,
                "",
                Some(c.area_penalty),
                Some(("k_a", c.area_penalty)),
                "study",
            ));
            rows.push(row(
                "cell element length",
                "ds",
                Some(conv.length_to_physical(est.ds)),
                "m",
                Some(est.ds),
                Some(("n_v (vertices)", est.n_vertices as f64)),
                "assumption",
            ));
            rows.push(row(
                "cell density ratio",
                "ρ_c/ρ",
                Some(c.density_ratio * s.phys_rho),
                "kg/m³",
                Some(c.density_ratio),
                Some(("ρ_c/ρ", c.density_ratio)),
                "study",
            ));
        }
        if let (Some(p), Some(est)) = (cfg.particle.as_ref(), particle_estimate(cfg, conv)) {
            rows.push(row(
                format!("particle base ({:?}, {:?})", p.shape, p.mechanics).to_lowercase(),
                "b",
                Some(p.phys_base),
                "m",
                Some(conv.length_to_lattice(p.phys_base)),
                Some(("b/H", p.phys_base / ch.phys_height)),
                "study",
            ));
            rows.push(row(
                "particle height",
                "h",
                Some(p.phys_height()),
                "m",
                Some(conv.length_to_lattice(p.phys_height())),
                Some(("h/b", p.aspect_ratio)),
                "study",
            ));
            rows.push(row(
                "particle centroid x",
                "x_P0",
                Some(p.phys_x),
                "m",
                Some(conv.length_to_lattice(p.phys_x)),
                Some(("x/H", p.phys_x / ch.phys_height)),
                "study",
            ));
            rows.push(row(
                "particle wall gap",
                "y_P0",
                Some(p.phys_gap),
                "m",
                Some(conv.length_to_lattice(p.phys_gap)),
                Some(("y_P0/Δx", conv.length_to_lattice(p.phys_gap))),
                "assumption",
            ));
            rows.push(row(
                "particle density ratio",
                "ρ_P/ρ",
                Some(p.density_ratio * s.phys_rho),
                "kg/m³",
                Some(p.density_ratio),
                Some(("ρ_P/ρ", p.density_ratio)),
                "study",
            ));
            rows.push(row(
                "particle element length",
                "ds",
                Some(conv.length_to_physical(est.ds)),
                "m",
                Some(est.ds),
                Some(("n_v (vertices)", est.n_vertices as f64)),
                "assumption",
            ));
            if p.mechanics == ParticleMechanics::Soft {
                let ks = conv.membrane_stiffness_from_ca(p.ca)?;
                rows.push(row(
                    "particle stretching modulus",
                    "k_s,P",
                    Some(conv.stiffness_to_physical(ks)),
                    "N/m",
                    Some(ks),
                    Some(("Ca_P", p.ca)),
                    "study",
                ));
                rows.push(bending_row(
                    "particle",
                    ["k_b,P", "B_P"],
                    p.bending_law,
                    p.bending_ratio_lattice(conv),
                    Some(("B/(k_s b²)", p.bending_size_ratio)),
                    ks,
                    conv,
                    "assumption",
                ));
                rows.push(row(
                    "particle area penalty",
                    "k_a,P",
                    None,
                    "",
                    Some(p.area_penalty),
                    Some(("k_a", p.area_penalty)),
                    "study",
                ));
            }
        }
        if cfg.has_bonds() {
            let a = cfg.adhesion_or_default();
            let sigma = conv.bond_stiffness_from_sigma_tilde(a.sigma_tilde)?;
            let sigma_si = conv.bond_stiffness_physical(a.sigma_tilde);
            let kr0 = a.phys_k_r0;
            let kf0 = kr0 * a.kf_over_kr0;
            let t_adv = ch.phys_height / ch.phys_u_max;
            let kbt_lu = conv.energy_to_lattice(a.phys_kbt);
            let stretch = conv.length_to_lattice(a.phys_rest_length);
            rows.extend([
                row(
                    "bond stiffness",
                    "σ",
                    Some(sigma_si),
                    "N/m",
                    Some(sigma),
                    Some(("σ̃ = σH/(ρν²)", a.sigma_tilde)),
                    "study",
                ),
                row(
                    "bond stiffness / viscous scale",
                    "σ/(μu_max)",
                    None,
                    "",
                    None,
                    Some((
                        "σ̃/Re (kept fixed)",
                        a.sigma_tilde / conv.physical_reynolds(),
                    )),
                    "derived",
                ),
                row(
                    "bond formation cut-off",
                    "y_cr",
                    Some(a.phys_y_cr),
                    "m",
                    Some(conv.length_to_lattice(a.phys_y_cr)),
                    Some(("y_cr/H", a.phys_y_cr / ch.phys_height)),
                    "study",
                ),
                row(
                    "bond rest length",
                    "λ = y_cr,eq",
                    Some(a.phys_rest_length),
                    "m",
                    Some(stretch),
                    Some(("λ/y_cr", a.phys_rest_length / a.phys_y_cr)),
                    "study",
                ),
                row(
                    "forward rate",
                    "k_f0",
                    Some(kf0),
                    "1/s",
                    Some(conv.rate_to_lattice(kf0)),
                    Some(("k_f0 H/u_max", kf0 * t_adv)),
                    "assumption",
                ),
                row(
                    "reverse rate",
                    "k_r0",
                    Some(kr0),
                    "1/s",
                    Some(conv.rate_to_lattice(kr0)),
                    Some(("k_r0 H/u_max", kr0 * t_adv)),
                    "assumption",
                ),
                row(
                    "affinity",
                    "k_f0/k_r0",
                    None,
                    "",
                    None,
                    Some(("k_f0/k_r0", a.kf_over_kr0)),
                    "study",
                ),
                row(
                    "transition-state stiffness",
                    "σ_ts",
                    Some(a.sigma_ts_ratio * sigma_si),
                    "N/m",
                    Some(a.sigma_ts_ratio * sigma),
                    Some(("σ_ts/σ", a.sigma_ts_ratio)),
                    "assumption",
                ),
                row(
                    "thermal energy",
                    "k_BT",
                    Some(a.phys_kbt),
                    "J",
                    Some(kbt_lu),
                    Some(("σλ²/(2k_BT)", sigma * stretch * stretch / (2.0 * kbt_lu))),
                    "assumption",
                ),
                row(
                    "ligand density",
                    "ρ_L",
                    None,
                    "",
                    None,
                    Some(("ρ_L", a.ligand_density)),
                    "study",
                ),
                row(
                    "ligand-bearing elements",
                    "N_lig",
                    None,
                    "",
                    Some(ligand_count(cfg, conv) as f64),
                    Some((
                        "N_L,0 (reference)",
                        a.n_bonds_ref.unwrap_or(ligand_count(cfg, conv) as f64),
                    )),
                    "derived",
                ),
                row(
                    "rate law",
                    match a.rate_law {
                        RateLawKind::Dembo => "Dembo 1988",
                        RateLawKind::Bell => "Bell 1978",
                    },
                    None,
                    "",
                    None,
                    None,
                    "assumption",
                ),
            ]);
        }
        if cfg.cell.is_some() || cfg.particle.is_some() {
            rows.push(row(
                "repulsion range",
                "d_rep",
                Some(cfg.contact.repulsion_range * conv.dx()),
                "m",
                Some(cfg.contact.repulsion_range),
                Some(("d_rep/Δx", cfg.contact.repulsion_range)),
                "assumption",
            ));
            rows.push(row(
                "repulsion prefactor",
                "c_rep",
                None,
                "",
                Some(cfg.contact.repulsion_strength),
                None,
                "study",
            ));
            if let Some(p) = &cfg.particle
                && p.mechanics != ParticleMechanics::Fixed
                && cfg.contact.phys_particle_wall_range > 0.0
            {
                let d_pw = cfg.contact.phys_particle_wall_range;
                let d_lu = conv.length_to_lattice(d_pw);
                // a free rigid particle meets the wall as a constraint (default) or through the repulsion law
                let constrained = p.mechanics == ParticleMechanics::Rigid
                    && cfg.contact.rigid_particle_wall
                        == crate::config::RigidWallContact::Constraint;
                rows.push(row(
                    if constrained {
                        "particle–wall contact: outline held at this gap (constraint, no force law)"
                    } else {
                        "particle–wall repulsion range"
                    },
                    "d_pw",
                    Some(d_pw),
                    "m",
                    Some(d_lu),
                    Some(("d_pw/Δx", d_lu)),
                    "assumption",
                ));
                if !constrained {
                    let truncation = match cfg.contact.particle_wall_truncation {
                        membrane::Truncation::Hard => "hard: the force jumps by it",
                        membrane::Truncation::ForceShifted => "force_shifted: subtracted, no jump",
                        _ => "a truncation this table does not describe (membrane::Truncation)",
                    };
                    rows.push(row(
                        format!(
                            "particle–wall law at its cut-off, C (Δx/d_pw)^(5/2) ({truncation})"
                        ),
                        "F(d_pw)",
                        None,
                        "",
                        Some(
                            crate::coupling::contact::particle_wall_params(&cfg.contact, d_lu)
                                .untruncated_force(d_lu),
                        ),
                        None,
                        "derived",
                    ));
                }
            }
            rows.push(row(
                "IB transfer kernel",
                cfg.ibm.kernel.name(),
                None,
                "",
                None,
                None,
                "assumption (mls_cubic_spline; study reading mls_exponential) / option",
            ));
            rows.push(row(
                "membrane vertex velocity (explicit coupling)",
                match cfg.ibm.membrane_velocity {
                    crate::coupling::membrane::MembraneVelocity::Adjoint => "adjoint",
                    crate::coupling::membrane::MembraneVelocity::Vertex => "vertex",
                },
                None,
                "",
                None,
                None,
                "assumption (adjoint: the transpose of the midpoint force transfer) / option",
            ));
            rows.push(row(
                "multi-direct forcing iterations",
                "N_it",
                None,
                "",
                Some(cfg.ibm.iterations as f64),
                None,
                "option",
            ));
            rows.push(row(
                "rigid-particle load method",
                match cfg.ibm.load_method {
                    crate::config::LoadMethod::Probe => "probe",
                    crate::config::LoadMethod::Reaction => "reaction",
                },
                None,
                "",
                None,
                None,
                "study (probe) / option",
            ));
            if let Some(p) = &cfg.particle {
                let lift = p.lift(conv.dx());
                if lift > 0.0 {
                    rows.push(row(
                        "soft-particle numerical lift",
                        "δ",
                        Some(lift),
                        "m",
                        Some(lift / conv.dx()),
                        Some(("(y_P0 + δ)/Δx", p.min_wall_gap)),
                        "assumption (stability)",
                    ));
                }
            }
            rows.push(row(
                "load probe distance",
                "h_probe",
                Some(cfg.ibm.probe_distance * conv.dx()),
                "m",
                Some(cfg.ibm.probe_distance),
                Some(("h_probe/Δx", cfg.ibm.probe_distance)),
                "study",
            ));
        }
        Ok(Self {
            scene: cfg.name.clone(),
            rows,
            stability: stability_numbers(cfg, conv)?,
            nodes: grid_shape(cfg, conv),
            steps: total_steps(cfg, conv),
        })
    }

    /// Markdown rendering (headings, parameter table, stability table).
    pub fn to_markdown(&self) -> String {
        let f = |v: Option<f64>| v.map(|x| format!("{x:.4e}")).unwrap_or_else(|| "–".into());
        let mut s = String::new();
        let _ = writeln!(s, "# Parameters of `{}` (Table-1 form)\n", self.scene);
        let _ = writeln!(
            s,
            "Grid {} × {} nodes, {} steps.\n",
            self.nodes.0, self.nodes.1, self.steps
        );
        s.push_str("| parameter | symbol | SI | unit | lattice | dimensionless group | source |\n");
        s.push_str("| --- | --- | --- | --- | --- | --- | --- |\n");
        for r in &self.rows {
            let g = r
                .group
                .map(|(n, v)| format!("{n} = {v:.4e}"))
                .unwrap_or_else(|| "–".into());
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} |",
                r.name,
                r.symbol,
                f(r.si),
                if r.unit.is_empty() { "–" } else { r.unit },
                f(r.lattice),
                g,
                r.source
            );
        }
        s.push_str("\n## Stability numbers\n\n| number | value | limit | status | reason |\n| --- | --- | --- | --- | --- |\n");
        for n in &self.stability {
            let _ = writeln!(
                s,
                "| {} | {:.4e} | {} | {} | {} |",
                n.name,
                n.value,
                n.limit,
                match (n.ok(), n.enforced) {
                    (true, _) => "ok",
                    (false, true) => "VIOLATED",
                    (false, false) => "above limit: sub-stepped",
                },
                n.reason
            );
        }
        s
    }

    /// CSV rendering: `kind,name,symbol,si,unit,lattice,group,group_value,source` (stability rows use kind
    /// `stability`, with `si` = value and `lattice` = limit).
    pub fn to_csv(&self) -> String {
        let q = |x: &str| format!("\"{}\"", x.replace('"', "\"\""));
        let f = |v: Option<f64>| v.map(|x| format!("{x:e}")).unwrap_or_default();
        let mut s = String::from("kind,name,symbol,si,unit,lattice,group,group_value,source\n");
        for r in &self.rows {
            let (gn, gv) = r
                .group
                .map(|(n, v)| (n, format!("{v:e}")))
                .unwrap_or(("", String::new()));
            let _ = writeln!(
                s,
                "parameter,{},{},{},{},{},{},{},{}",
                q(&r.name),
                q(r.symbol),
                f(r.si),
                q(r.unit),
                f(r.lattice),
                q(gn),
                gv,
                r.source
            );
        }
        for n in &self.stability {
            let _ = writeln!(
                s,
                "stability,{},{},{:e},,{:e},{},,{}",
                q(n.name),
                q(n.field),
                n.value,
                n.limit,
                q(n.reason),
                if n.ok() { "ok" } else { "violated" }
            );
        }
        s
    }
}

impl std::fmt::Display for ParameterTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.to_markdown())
    }
}
