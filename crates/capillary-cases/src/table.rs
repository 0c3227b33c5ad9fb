//! The run's parameter table in the form of the study's (missing) Table 1: every parameter in SI, in lattice
//! units and as its dimensionless group, followed by the stability numbers and their limits.
//!
//! Printed at the start of every run and saved beside its output as `parameters.md` and `parameters.csv`. The
//! table renders a [`Resolved`] scene ([`ParameterTable::from_resolved`]): every lattice number comes from there,
//! the SI column converts them back for display, and the stability numbers are [`Resolved::stability`].
//!
//! Stiffness reading (docs/model.md §6.1, §10.1) \[assumption\]: the study's `k_s = ρνu_max/Ca` is a membrane
//! modulus (force per length); an element of rest length `ℓ₀` is a spring of constant `k_s Δx/ℓ₀`, equal to the
//! study's `k_s` when elements are one lattice spacing long. This keeps the membrane response independent of the
//! marker spacing.

use crate::config::MembraneVelocity;
use crate::config::{
    BendingLaw, LigandPlacement, LoadMethod, ParticleMechanics, RateLawKind, RigidWallContact,
};
use crate::error::CasesError;
use crate::resolved::{MembraneNumbers, Resolved};
use lbm_core::units::UnitConverter;
use std::fmt::Write as _;

/// The resolved numbers the table used to compute itself, at their former paths (they live in
/// [`crate::resolved`]).
pub use crate::resolved::{
    BICONCAVE_AREA_OVER_R2, BICONCAVE_PERIMETER_OVER_R, BodyEstimate, DENSITY_DROP_LIMIT,
    EXPLICIT_KA_LIMIT, EXPLICIT_KS_LIMIT, SCENE_INV_TAU_LIMIT, StabilityNumber, cell_estimate,
    grid_shape, ligand_count, particle_estimate, stability_numbers, total_steps,
};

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

/// What to look at when a run stops: for a failure of the explicit membrane coupling (a self-intersecting or
/// inverted chain, non-finite IB fields, a body leaving the domain or crossing a wall, the fluid's density or
/// Mach check), the membranes' explicit stiffness K_s against [`EXPLICIT_KS_LIMIT`] with the fields that move it,
/// and a soft particle's thickness in lattice spacings (a soft particle a few Δx thick is not resolved by the
/// 3Δx kernel: the matrix's soft cases fail at N_H = 30, docs/reproduction.md). Empty for other errors.
pub fn failure_hint(
    cfg: &crate::config::SceneConfig,
    conv: &UnitConverter,
    e: &CasesError,
) -> String {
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
    let Ok(r) = Resolved::compute(cfg, *conv) else {
        return String::new();
    };
    let mut parts: Vec<String> = Vec::new();
    for n in r
        .stability
        .iter()
        .filter(|n| n.name.starts_with("explicit membrane stiffness"))
    {
        parts.push(format!(
            "K_s = {:.3} lu of `{}` (limit {}, about half where two membranes meet; {})",
            n.value, n.field, n.limit, n.remedy
        ));
    }
    if let Some(p) = r
        .particle
        .as_ref()
        .filter(|p| p.mechanics == ParticleMechanics::Soft)
    {
        parts.push(format!(
            "the soft particle is {:.1}Δx thick (raise `lattice.n_h` to resolve it)",
            p.height
        ));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!("; explicit coupling: {}", parts.join("; "))
    }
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
/// ([`crate::resolved::bending_constant`]). `symbols` are the two laws' symbols; the ratio is `B/(k_s Δx²)` (exact
/// law) or `k_b/(k_s Δx)` (study's law); `group` overrides the dimensionless column (the particle's `B/(k_s b²)`).
fn bending_row(
    body: &str,
    symbols: [&'static str; 2],
    m: &MembraneNumbers,
    group: Option<(&'static str, f64)>,
    conv: &UnitConverter,
    source: &'static str,
) -> ParamRow {
    let (ratio, modulus) = (m.bending_ratio, m.bending_modulus);
    match m.bending_law {
        BendingLaw::Seed => row(
            format!("{body} bending constant (study's law, a force)"),
            symbols[0],
            Some(conv.force_to_physical(modulus)),
            "N",
            Some(modulus),
            Some(group.unwrap_or(("k_b/(k_s Δx)", ratio))),
            source,
        ),
        BendingLaw::Exact => row(
            format!("{body} bending modulus (exact law; vertex constant B/ℓ₀)"),
            symbols[1],
            Some(conv.force_to_physical(modulus) * conv.dx()),
            "J",
            Some(modulus),
            Some(group.unwrap_or(("B/(k_s Δx²)", ratio))),
            source,
        ),
    }
}

/// Channel, lattice and fluid rows.
fn channel_rows(r: &Resolved, rows: &mut Vec<ParamRow>) {
    let (cfg, conv, fl) = (&r.config, &r.units, &r.fluid);
    let ch = &cfg.channel;
    let s = conv.scales();
    let n_h = r.grid.n_h as f64;
    rows.extend([
        row(
            "channel width",
            "H",
            Some(ch.phys_height),
            "m",
            Some(n_h),
            None,
            "study",
        ),
        row(
            "channel length",
            "L",
            Some(ch.phys_length()),
            "m",
            Some(r.grid.length_exact),
            Some(("L/H", ch.length_ratio)),
            "study",
        ),
        row(
            "lattice spacing",
            "Δx",
            Some(conv.dx()),
            "m",
            Some(1.0),
            Some(("N_H = H/Δx", n_h)),
            "assumption",
        ),
        row(
            "time step",
            "Δt",
            Some(conv.dt()),
            "s",
            Some(1.0),
            Some(("Δt·u_max/H", fl.u_max / n_h)),
            "derived",
        ),
        row(
            "relaxation time",
            "τ",
            None,
            "",
            Some(fl.tau),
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
            Some(("Re = u_max H/ν", fl.reynolds_physical)),
            "study",
        ),
        row(
            "kinematic viscosity (simulated)",
            "ν_sim",
            Some(conv.velocity_to_physical(fl.nu) * conv.dx()),
            "m²/s",
            Some(fl.nu),
            Some(("Re_sim", fl.reynolds_simulated)),
            "assumption",
        ),
        row(
            "centre-line velocity",
            "u_max",
            Some(s.phys_u_max),
            "m/s",
            Some(fl.u_max),
            Some(("Ma", fl.mach)),
            "study",
        ),
        row(
            "end time",
            "t_end",
            Some(conv.time_to_physical(r.grid.steps_exact)),
            "s",
            Some(r.grid.steps_exact),
            Some(("t·u_max/H", cfg.run.t_end)),
            "config",
        ),
    ]);
}

/// Cell rows.
fn cell_rows(r: &Resolved, rows: &mut Vec<ParamRow>) {
    let (Some(c), Some(n)) = (r.config.cell.as_ref(), r.cell.as_ref()) else {
        return;
    };
    let conv = &r.units;
    let h = r.config.channel.phys_height;
    let rho = conv.scales().phys_rho;
    let (m, est) = (&n.membrane, &n.estimate);
    rows.push(row(
        format!("cell diameter ({:?})", c.shape).to_lowercase(),
        "D",
        Some(c.phys_diameter),
        "m",
        Some(n.diameter),
        Some(("D/H", c.phys_diameter / h)),
        "study",
    ));
    rows.push(row(
        "cell centre x",
        "x_c0",
        Some(c.phys_center[0]),
        "m",
        Some(n.center.x),
        Some(("x/H", c.phys_center[0] / h)),
        "study",
    ));
    rows.push(row(
        "cell centre y",
        "y_c0",
        Some(c.phys_center[1]),
        "m",
        Some(n.center.y),
        Some(("y/H", c.phys_center[1] / h)),
        "study",
    ));
    rows.push(row(
        "cell stretching modulus",
        "k_s",
        Some(conv.stiffness_to_physical(m.k_s)),
        "N/m",
        Some(m.k_s),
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
        m,
        None,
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
        Some(c.density_ratio * rho),
        "kg/m³",
        Some(c.density_ratio),
        Some(("ρ_c/ρ", c.density_ratio)),
        "study",
    ));
}

/// Particle rows.
fn particle_rows(r: &Resolved, rows: &mut Vec<ParamRow>) {
    let (Some(p), Some(n)) = (r.config.particle.as_ref(), r.particle.as_ref()) else {
        return;
    };
    let conv = &r.units;
    let h = r.config.channel.phys_height;
    let rho = conv.scales().phys_rho;
    let est = &n.estimate;
    rows.push(row(
        format!("particle base ({:?}, {:?})", p.shape, p.mechanics).to_lowercase(),
        "b",
        Some(p.phys_base),
        "m",
        Some(n.base),
        Some(("b/H", p.phys_base / h)),
        "study",
    ));
    rows.push(row(
        "particle height",
        "h",
        Some(p.phys_height()),
        "m",
        Some(n.height),
        Some(("h/b", p.aspect_ratio)),
        "study",
    ));
    rows.push(row(
        "particle centroid x",
        "x_P0",
        Some(p.phys_x),
        "m",
        Some(n.x),
        Some(("x/H", p.phys_x / h)),
        "study",
    ));
    rows.push(row(
        "particle wall gap",
        "y_P0",
        Some(p.phys_gap),
        "m",
        Some(n.gap),
        Some(("y_P0/Δx", n.gap)),
        "assumption",
    ));
    rows.push(row(
        "particle density ratio",
        "ρ_P/ρ",
        Some(p.density_ratio * rho),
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
    if let Some(m) = &n.membrane {
        rows.push(row(
            "particle stretching modulus",
            "k_s,P",
            Some(conv.stiffness_to_physical(m.k_s)),
            "N/m",
            Some(m.k_s),
            Some(("Ca_P", p.ca)),
            "study",
        ));
        rows.push(bending_row(
            "particle",
            ["k_b,P", "B_P"],
            m,
            Some(("B/(k_s b²)", p.bending_size_ratio)),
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

/// Bond rows.
fn bond_rows(r: &Resolved, rows: &mut Vec<ParamRow>) {
    let Some(b) = r.bonds.as_ref() else {
        return;
    };
    let a = r.config.adhesion_or_default();
    let ch = &r.config.channel;
    let kr0 = a.phys_k_r0;
    let kf0 = kr0 * a.kf_over_kr0;
    let t_adv = ch.phys_height / ch.phys_u_max;
    rows.extend([
        row(
            "bond stiffness",
            "σ",
            Some(b.sigma_phys),
            "N/m",
            Some(b.sigma),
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
                a.sigma_tilde / r.fluid.reynolds_physical,
            )),
            "derived",
        ),
        row(
            "bond formation cut-off",
            "y_cr",
            Some(a.phys_y_cr),
            "m",
            Some(b.y_cr),
            Some(("y_cr/H", a.phys_y_cr / ch.phys_height)),
            "study",
        ),
        row(
            "bond rest length",
            "λ = y_cr,eq",
            Some(a.phys_rest_length),
            "m",
            Some(b.rest_length),
            Some(("λ/y_cr", a.phys_rest_length / a.phys_y_cr)),
            "study",
        ),
        row(
            "forward rate",
            "k_f0",
            Some(kf0),
            "1/s",
            Some(b.k_f0_step),
            Some(("k_f0 H/u_max", kf0 * t_adv)),
            "assumption",
        ),
        row(
            "reverse rate",
            "k_r0",
            Some(kr0),
            "1/s",
            Some(b.k_r0),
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
            Some(a.sigma_ts_ratio * b.sigma_phys),
            "N/m",
            Some(b.sigma_ts),
            Some(("σ_ts/σ", a.sigma_ts_ratio)),
            "assumption",
        ),
        row(
            "thermal energy",
            "k_BT",
            Some(a.phys_kbt),
            "J",
            Some(b.k_bt),
            Some(("σλ²/(2k_BT)", b.elastic_over_thermal)),
            "assumption",
        ),
        match a.ligand_placement {
            LigandPlacement::Spacing => row(
                "ligand spacing",
                "s_L",
                Some(a.phys_ligand_spacing),
                "m",
                Some(r.units.length_to_lattice(a.phys_ligand_spacing)),
                None,
                // the study's b/60 (N_L,0 = 60 on its 2 μm base), or a value of the configuration
                if (a.phys_ligand_spacing / crate::config::STUDY_LIGAND_SPACING - 1.0).abs() < 1e-9
                {
                    "study (b/60: N_L,0 = 60 on the 2 μm base)"
                } else {
                    "config"
                },
            ),
            LigandPlacement::PerElement => row(
                "ligand density (fraction of elements)",
                "ρ_L",
                None,
                "",
                None,
                Some(("ρ_L", a.ligand_density)),
                "study",
            ),
        },
        row(
            "ligands on the particle",
            "N_lig",
            None,
            "",
            Some(b.ligands as f64),
            Some(("N_L,0 (reference)", b.n_ref_estimate)),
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

/// Contact and immersed-boundary rows (scenes with a body).
fn contact_rows(r: &Resolved, rows: &mut Vec<ParamRow>) {
    let Some(k) = r.contact.as_ref() else {
        return;
    };
    let (cfg, conv) = (&r.config, &r.units);
    rows.push(row(
        "repulsion range",
        "d_rep",
        Some(k.repulsion_range * conv.dx()),
        "m",
        Some(k.repulsion_range),
        Some(("d_rep/Δx", k.repulsion_range)),
        "assumption",
    ));
    rows.push(row(
        "repulsion prefactor",
        "c_rep",
        None,
        "",
        Some(k.repulsion_strength),
        None,
        "study",
    ));
    if let Some(p) = &cfg.particle
        && p.mechanics != ParticleMechanics::Fixed
        && let Some(cutoff_force) = k.particle_wall_cutoff_force
    {
        let d_pw = cfg.contact.phys_particle_wall_range;
        let d_lu = k.particle_wall_range;
        // a free rigid particle meets the wall as a constraint (default) or through the repulsion law
        let constrained = p.mechanics == ParticleMechanics::Rigid
            && cfg.contact.rigid_particle_wall == RigidWallContact::Constraint;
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
                format!("particle–wall law at its cut-off, C (Δx/d_pw)^(5/2) ({truncation})"),
                "F(d_pw)",
                None,
                "",
                Some(cutoff_force),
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
            MembraneVelocity::Adjoint => "adjoint",
            MembraneVelocity::Vertex => "vertex",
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
            LoadMethod::Probe => "probe",
            LoadMethod::Reaction => "reaction",
            LoadMethod::ReactionInternal => "reaction_internal",
        },
        None,
        "",
        None,
        None,
        "study (probe) / option",
    ));
    rows.push(row(
        "probe-load integration",
        cfg.ibm.probe_integration.name(),
        None,
        "",
        None,
        None,
        "study (element) / option",
    ));
    if let (Some(p), Some(n)) = (&cfg.particle, &r.particle)
        && n.lift_phys > 0.0
    {
        rows.push(row(
            "soft-particle numerical lift",
            "δ",
            Some(n.lift_phys),
            "m",
            Some(n.lift),
            Some(("(y_P0 + δ)/Δx", p.min_wall_gap)),
            "assumption (stability)",
        ));
    }
    rows.push(row(
        "load probe distance",
        "h_probe",
        Some(k.probe_distance * conv.dx()),
        "m",
        Some(k.probe_distance),
        Some(("h_probe/Δx", k.probe_distance)),
        "study",
    ));
}

impl ParameterTable {
    /// Builds the table for a validated configuration and its converter: [`ParameterTable::from_resolved`] of
    /// [`Resolved::compute`].
    ///
    /// # Errors
    /// As [`Resolved::compute`].
    pub fn new(cfg: &crate::config::SceneConfig, conv: &UnitConverter) -> Result<Self, CasesError> {
        Ok(Self::from_resolved(&Resolved::compute(cfg, *conv)?))
    }

    /// Renders a resolved scene: channel and fluid, cell, particle, bonds, contact and immersed-boundary rows,
    /// then [`Resolved::stability`].
    pub fn from_resolved(r: &Resolved) -> Self {
        let mut rows = Vec::new();
        channel_rows(r, &mut rows);
        cell_rows(r, &mut rows);
        particle_rows(r, &mut rows);
        bond_rows(r, &mut rows);
        contact_rows(r, &mut rows);
        Self {
            scene: r.config.name.clone(),
            rows,
            stability: r.stability.clone(),
            nodes: (r.grid.nx, r.grid.ny),
            steps: r.grid.steps,
        }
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
