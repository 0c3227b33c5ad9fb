//! Range and geometry checks of the user's fields: [`SceneConfig::check_fields`]. The checks of the numbers
//! derived from them (stability numbers, bond rates, memory) run on the resolved scene
//! ([`crate::resolved::Resolved::new`]); [`SceneConfig::validate`] runs both.

use super::*;
use crate::error::{CasesError, sci};
use lbm_core::units::UnitConverter;

/// Bound on spring–mass stability numbers `S = λ Δt²/(4 m)` (λ a stiffness bound, m the mass it acts on): the
/// explicit vertex update is stable for `S < 1` (membrane crate, `membrane::integrator::STABILITY_LIMIT`).
pub const MEMBRANE_STABILITY_LIMIT: f64 = 1.0;

/// Upper bound on a particle's ligand count with `adhesion.ligand_placement = "spacing"` (each ligand costs a rate
/// evaluation per step; the study's particle has 60).
pub const MAX_LIGANDS: usize = 100_000;

/// Upper bound on `k Δt` for the per-step bond probabilities `1 − exp(−k Δt)` \[assumption: keeps at most one
/// event per site and step meaningful\].
pub const KINETIC_STEP_LIMIT: f64 = 0.5;

fn check(field: &str, value: f64, ok: bool, accepted: &str) -> Result<(), CasesError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(CasesError::range(field, sci(value), accepted))
    }
}

/// A number derived from user fields must be finite and within `[lo, hi]`; the error names the user's field
/// (`field` = its value) and reports the derived number as derived.
#[allow(clippy::too_many_arguments)]
pub(crate) fn check_derived(
    field: &str,
    value: f64,
    derived: &str,
    d: f64,
    lo: f64,
    hi: f64,
    why: &str,
) -> Result<(), CasesError> {
    if d.is_finite() && d >= lo && d <= hi {
        Ok(())
    } else {
        Err(CasesError::range(
            field,
            sci(value),
            format!(
                "gives {derived} (derived) = {}, accepted [{}, {}] ({why})",
                sci(d),
                sci(lo),
                sci(hi)
            ),
        ))
    }
}

fn check_pos(field: &str, value: f64) -> Result<(), CasesError> {
    check(field, value, value > 0.0, "must be finite and > 0")
}

/// Checks a name that becomes a directory under the output root (a scene's `name`, a sweep's `name`, a sweep
/// case): non-empty, at most 200 characters of `[A-Za-z0-9_.-]`, not starting with `.` (so neither `.`, `..`
/// nor a hidden directory such as the pre-relaxation `.cache`). A `/`, a `\\` or an absolute path cannot pass.
///
/// # Errors
/// [`CasesError::OutOfRange`] naming `field` and the name.
pub fn validate_name(field: &str, name: &str) -> Result<(), CasesError> {
    let ok = !name.is_empty()
        && name.len() <= 200
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
    if ok {
        Ok(())
    } else {
        Err(CasesError::range(
            field,
            format!("{name:?}"),
            "1–200 characters of [A-Za-z0-9_.-], not starting with `.` (it names a directory under the output \
             root: no `/`, `..` or absolute path)",
        ))
    }
}

impl SceneConfig {
    /// Checks every user field's range, the geometry and the lattice the fields select (Δx, Δt, u_max,lu, ν_lu
    /// and τ finite and in range, the step count); returns the converter. The first half of
    /// [`SceneConfig::validate`]: the numbers derived from the fields are checked on the resolved scene
    /// ([`crate::resolved::Resolved::new`]).
    ///
    /// # Errors
    /// As [`SceneConfig::validate`].
    pub(crate) fn check_fields(&self) -> Result<UnitConverter, CasesError> {
        validate_name("name", &self.name)?;
        let ch = &self.channel;
        check(
            "channel.phys_height",
            ch.phys_height,
            ch.phys_height >= 1e-9 && ch.phys_height < 1e-2,
            "in [1e-9, 1e-2) m",
        )?;
        check(
            "channel.length_ratio",
            ch.length_ratio,
            (1.0..=100.0).contains(&ch.length_ratio),
            "in [1, 100]",
        )?;
        // physical bands wide enough for any liquid in a micro-channel and narrow enough that every derived
        // lattice number stays finite (checked again below as derived numbers)
        check(
            "channel.phys_nu",
            ch.phys_nu,
            (1e-9..=1e-1).contains(&ch.phys_nu),
            "in [1e-9, 1e-1] m²/s (water 1e-6)",
        )?;
        check(
            "channel.phys_rho",
            ch.phys_rho,
            (1e-1..=1e5).contains(&ch.phys_rho),
            "in [1e-1, 1e5] kg/m³ (water 1e3)",
        )?;
        check(
            "channel.phys_u_max",
            ch.phys_u_max,
            (1e-9..=1e2).contains(&ch.phys_u_max),
            "in [1e-9, 1e2] m/s",
        )?;
        let lat = &self.lattice;
        if !(8..=1000).contains(&lat.n_h) {
            return Err(CasesError::range(
                "lattice.n_h",
                lat.n_h,
                "an integer in [8, 1000]",
            ));
        }
        check(
            "lattice.mach_limit",
            lat.mach_limit,
            (1e-3..=0.3).contains(&lat.mach_limit),
            "in [1e-3, 0.3]",
        )?;
        if let Some(tau) = lat.tau {
            check("lattice.tau", tau, tau > 0.5 && tau <= 20.0, "in (0.5, 20]")?;
        }
        if let Some(re) = lat.simulated_re {
            check(
                "lattice.simulated_re",
                re,
                re > 0.0 && re <= 10.0,
                "in (0, 10] (creeping to mildly inertial)",
            )?;
        }
        if let Some(u) = lat.u_max_lattice {
            check(
                "lattice.u_max_lattice",
                u,
                u > 0.0 && u < 0.2,
                "in (0, 0.2)",
            )?;
        }
        let conv = self.converter()?;
        for (name, d) in [
            ("Δx", conv.dx()),
            ("Δt", conv.dt()),
            ("u_max,lu", conv.u_max()),
            ("ν_lu", conv.nu()),
        ] {
            check_derived(
                "lattice.n_h",
                lat.n_h as f64,
                name,
                d,
                f64::MIN_POSITIVE,
                f64::MAX,
                "with channel.* and lattice.*: must be finite and > 0",
            )?;
        }
        let tau = conv.tau();
        check(
            "lattice.tau (derived)",
            tau,
            tau > 0.5 && tau <= 20.0,
            "in (0.5, 20]; adjust simulated_re or u_max_lattice",
        )?;
        let r = &self.run;
        check(
            "run.t_end",
            r.t_end,
            r.t_end > 0.0 && r.t_end <= 1e3,
            "in (0, 1000] (units of H/u_max)",
        )?;
        check(
            "run.sample_every",
            r.sample_every,
            r.sample_every > 0.0 && r.sample_every <= r.t_end,
            "in (0, run.t_end]",
        )?;
        check(
            "run.vtk_every",
            r.vtk_every,
            r.vtk_every >= 0.0,
            ">= 0 (0 disables)",
        )?;
        check(
            "run.checkpoint_every",
            r.checkpoint_every,
            r.checkpoint_every >= 0.0,
            ">= 0 (0 disables)",
        )?;
        let steps = conv.steps_for_convective_time(r.t_end);
        if steps.is_nan() || steps > 1e9 {
            return Err(CasesError::range(
                "run.t_end",
                sci(r.t_end),
                format!(
                    "needs {steps:.3e} lattice steps (> 1e9); lower lattice.n_h or raise lattice.simulated_re"
                ),
            ));
        }
        check(
            "ibm.iterations",
            self.ibm.iterations as f64,
            (1..=50).contains(&self.ibm.iterations),
            "an integer in [1, 50]",
        )?;
        check(
            "ibm.structure_substeps",
            self.ibm.structure_substeps as f64,
            (1..=MAX_MEMBRANE_SUBSTEPS).contains(&self.ibm.structure_substeps),
            "an integer in [1, 64]",
        )?;
        check(
            "ibm.probe_distance",
            self.ibm.probe_distance,
            self.ibm.probe_distance > 0.0 && self.ibm.probe_distance <= 5.0,
            "in (0, 5] lattice spacings",
        )?;
        let c = &self.contact;
        check(
            "contact.repulsion_range",
            c.repulsion_range,
            c.repulsion_range > 0.0 && c.repulsion_range <= 5.0,
            "in (0, 5] lattice spacings",
        )?;
        check(
            "contact.repulsion_strength",
            c.repulsion_strength,
            (0.0..=1e-2).contains(&c.repulsion_strength),
            "in [0, 1e-2] lattice units (the study's 8.84e-6; larger values launch the bodies)",
        )?;
        check(
            "contact.phys_particle_wall_range",
            c.phys_particle_wall_range,
            c.phys_particle_wall_range >= 0.0 && c.phys_particle_wall_range <= 0.1 * ch.phys_height,
            &format!(
                "in [0, {}] m (0 disables; at most channel.phys_height/10)",
                sci(0.1 * ch.phys_height)
            ),
        )?;

        // sections required by the scene kind
        let kind = self.scene;
        match (kind.needs_cell(), self.cell.is_some()) {
            (true, false) => {
                return Err(CasesError::Inconsistent(format!(
                    "scene `{}` needs a [cell] section",
                    kind.name()
                )));
            }
            (false, true) => {
                return Err(CasesError::Inconsistent(format!(
                    "scene `{}` has no cell: remove the [cell] section",
                    kind.name()
                )));
            }
            _ => {}
        }
        match (kind.needs_particle(), self.particle.is_some()) {
            (true, false) => {
                return Err(CasesError::Inconsistent(format!(
                    "scene `{}` needs a [particle] section",
                    kind.name()
                )));
            }
            (false, true) => {
                return Err(CasesError::Inconsistent(format!(
                    "scene `{}` has no particle: remove the [particle] section",
                    kind.name()
                )));
            }
            _ => {}
        }
        // [adhesion] with a fixed particle is ignored (σ = ∞: no kinetics, docs/model.md §7.2), so that sweeps can
        // vary `particle.mechanics` over a base with bonds; without any particle it is an error.
        if self.adhesion.is_some() && self.particle.is_none() {
            return Err(CasesError::Inconsistent(
                "[adhesion] given but the scene has no particle".into(),
            ));
        }
        let h = ch.phys_height;
        let len = ch.phys_length();
        let dx = conv.dx();
        if let Some(cell) = &self.cell {
            self.validate_cell(cell, h, len, dx)?;
        }
        if let Some(p) = &self.particle {
            self.validate_particle(p, h, len, dx)?;
            if self.has_bonds() {
                self.validate_adhesion(&self.adhesion_or_default(), p)?;
            }
        }
        if let (Some(cell), Some(p)) = (&self.cell, &self.particle) {
            // bounding-box test: the cell starts clear of the particle
            let r = 0.5 * cell.phys_diameter;
            let [cx, cy] = cell.phys_center;
            let [px, py] = p.phys_center();
            let hw = p.phys_half_width();
            let hh = 0.5 * p.phys_height();
            let overlap_x = (cx - px).abs() < r + hw + dx;
            let overlap_y = (cy - py).abs() < r + hh + dx;
            if overlap_x && overlap_y {
                return Err(CasesError::Inconsistent(format!(
                    "cell (centre ({cx:.3e}, {cy:.3e}) m, radius {r:.3e} m) overlaps the particle (centre \
                     ({px:.3e}, {py:.3e}) m, half-size {hw:.3e} × {hh:.3e} m) within one lattice spacing {dx:.3e} m"
                )));
            }
        }
        if let Some(t) = &self.train {
            self.validate_train(t, h, len, dx)?;
        }
        Ok(conv)
    }

    /// The train: 1–1000 cells that fit in the channel without overlapping (spacing above a diameter plus 2Δx;
    /// in the open channel the last cell starts clear of the inlet by 2Δx, in a periodic one the train fits in
    /// the period), and extra particles inside the channel, clear of each other.
    fn validate_train(&self, t: &TrainConfig, h: f64, len: f64, dx: f64) -> Result<(), CasesError> {
        let cell = self.cell.as_ref().ok_or_else(|| {
            CasesError::Inconsistent("a [train] needs a [cell] section to copy".into())
        })?;
        if !(1..=1000).contains(&t.cells) {
            return Err(CasesError::range(
                "train.cells",
                t.cells,
                "an integer in [1, 1000]",
            ));
        }
        match (t.phys_spacing, t.haematocrit) {
            (Some(_), Some(_)) | (None, None) => {
                return Err(CasesError::Inconsistent(
                    "[train] takes exactly one of phys_spacing and haematocrit".into(),
                ));
            }
            (None, Some(ht)) => check(
                "train.haematocrit",
                ht,
                ht > 0.0 && ht <= 0.6,
                "in (0, 0.6]",
            )?,
            (Some(s), None) => check_pos("train.phys_spacing", s)?,
        }
        let d = cell.phys_diameter;
        let s = t.spacing(d, h);
        let field = if t.phys_spacing.is_some() {
            "train.phys_spacing"
        } else {
            "train.haematocrit"
        };
        let value = t.phys_spacing.or(t.haematocrit).unwrap_or(f64::NAN);
        if t.cells > 1 {
            check_derived(
                field,
                value,
                "the spacing over (D + 2Δx)",
                s / (d + 2.0 * dx),
                1.0,
                f64::MAX,
                "consecutive cells must not overlap",
            )?;
        }
        let span = (t.cells - 1) as f64 * s;
        if self.channel.periodic {
            check_derived(
                field,
                value,
                "the train's length (cells × spacing) over the period L",
                t.cells as f64 * s.max(d + 2.0 * dx) / len,
                0.0,
                1.0,
                "the train must fit in the periodic segment",
            )?;
        } else {
            let x_last = cell.phys_center[0] - span - 0.5 * d;
            check_derived(
                "train.cells",
                t.cells as f64,
                "the last cell's upstream edge over Δx",
                x_last / dx,
                2.0,
                f64::MAX,
                "every cell starts inside the channel, 2Δx clear of the inlet",
            )?;
        }
        let p = self.particle.as_ref();
        for (k, &x) in t.phys_extra_particles_x.iter().enumerate() {
            let field = format!("train.phys_extra_particles_x[{k}]");
            let p = p.ok_or_else(|| {
                CasesError::Inconsistent("extra particles need a [particle] section to copy".into())
            })?;
            let hw = p.phys_half_width();
            check(
                &field,
                x,
                x - hw > 2.0 * dx && x + hw < len - 2.0 * dx,
                "inside the channel, 2Δx from its ends",
            )?;
            let mut xs = vec![p.phys_x];
            xs.extend_from_slice(&t.phys_extra_particles_x[..k]);
            if xs.iter().any(|&o| (o - x).abs() < 2.0 * hw + 2.0 * dx) {
                return Err(CasesError::range(
                    field,
                    sci(x),
                    "at least a particle base plus 2Δx from every other particle",
                ));
            }
            // the first cell must start clear of every particle (the [particle] one is checked above)
            let [cx, _] = cell.phys_center;
            if (cx - x).abs() < 0.5 * d + hw + dx && self.channel.periodic {
                return Err(CasesError::range(
                    field,
                    sci(x),
                    "clear of the first cell by one lattice spacing",
                ));
            }
        }
        Ok(())
    }

    fn validate_cell(
        &self,
        cell: &CellConfig,
        h: f64,
        len: f64,
        dx: f64,
    ) -> Result<(), CasesError> {
        let d = cell.phys_diameter;
        check_pos("cell.phys_diameter", d)?;
        if d >= h {
            return Err(CasesError::range(
                "cell.phys_diameter",
                sci(d),
                format!("must be smaller than the channel width channel.phys_height = {h:.4e} m"),
            ));
        }
        if d < 4.0 * dx {
            return Err(CasesError::range(
                "cell.phys_diameter",
                sci(d),
                format!(
                    "must span at least 4 lattice spacings (Δx = {dx:.3e} m); raise lattice.n_h"
                ),
            ));
        }
        let r = 0.5 * d;
        let [cx, cy] = cell.phys_center;
        // the cell outline must clear the walls by half a lattice spacing
        check(
            "cell.phys_center[1]",
            cy,
            cy - r >= 0.5 * dx && cy + r <= h - 0.5 * dx,
            &format!(
                "in [{:.4e}, {:.4e}] m so that the cell (radius {r:.3e} m) clears both walls by Δx/2",
                r + 0.5 * dx,
                h - r - 0.5 * dx
            ),
        )?;
        check(
            "cell.phys_center[0]",
            cx,
            cx - r >= 2.0 * dx && cx + r <= len - 2.0 * dx,
            &format!(
                "in [{:.4e}, {:.4e}] m (inside the channel, 2Δx from inlet and outlet)",
                r + 2.0 * dx,
                len - r - 2.0 * dx
            ),
        )?;
        check(
            "cell.ca",
            cell.ca,
            cell.ca > 0.0 && cell.ca <= 1.0,
            "in (0, 1]",
        )?;
        check(
            "cell.bending_ratio",
            cell.bending_ratio,
            cell.bending_ratio >= 0.0 && cell.bending_ratio <= 10.0,
            "in [0, 10]",
        )?;
        check(
            "cell.area_penalty",
            cell.area_penalty,
            cell.area_penalty >= 0.0 && cell.area_penalty <= 100.0,
            "in [0, 100]",
        )?;
        check(
            "cell.density_ratio",
            cell.density_ratio,
            (1e-2..=100.0).contains(&cell.density_ratio),
            "in [1e-2, 100]",
        )?;
        check(
            "cell.marker_spacing",
            cell.marker_spacing,
            (0.25..=1.75).contains(&cell.marker_spacing),
            "in [0.25, 1.75] lattice spacings (at 2Δx the cell leaks: A/A0 = 0.916 by step 900, docs/stability.md)",
        )?;
        check(
            "cell.relax_time",
            cell.relax_time,
            cell.relax_time > 0.0 && cell.relax_time <= 100.0,
            "in (0, 100] (units of H/u_max)",
        )?;
        Ok(())
    }

    fn validate_particle(
        &self,
        p: &ParticleConfig,
        h: f64,
        len: f64,
        dx: f64,
    ) -> Result<(), CasesError> {
        check_pos("particle.phys_base", p.phys_base)?;
        check(
            "particle.aspect_ratio",
            p.aspect_ratio,
            p.aspect_ratio > 0.0 && p.aspect_ratio <= 2.0,
            "in (0, 2]",
        )?;
        check(
            "particle.phys_gap",
            p.phys_gap,
            p.phys_gap > 0.0,
            "must be > 0 m: a particle touching or overlapping the wall (gap <= 0) is not allowed",
        )?;
        let wall_range = self.contact.phys_particle_wall_range;
        if p.phys_gap < wall_range {
            return Err(CasesError::range(
                "particle.phys_gap",
                sci(p.phys_gap),
                format!(
                    ">= contact.phys_particle_wall_range = {wall_range:.4e} m (inside it the wall repulsion ∝ d^(-5/2) \
                     launches the particle: a 1 nm gap throws a rigid particle 71Δx in one step, docs/stability.md)"
                ),
            ));
        }
        let ph = p.phys_height();
        if p.phys_gap + p.lift(dx) + ph >= h - dx {
            return Err(CasesError::range(
                "particle.aspect_ratio",
                sci(p.aspect_ratio),
                format!(
                    "particle top at {:.4e} m reaches the upper wall region (channel width {h:.4e} m minus Δx)",
                    p.phys_gap + ph
                ),
            ));
        }
        if ph < 1.5 * dx {
            return Err(CasesError::range(
                "particle.aspect_ratio",
                sci(p.aspect_ratio),
                format!(
                    "particle height {ph:.3e} m spans fewer than 1.5 lattice spacings (Δx = {dx:.3e} m); raise lattice.n_h"
                ),
            ));
        }
        let hw = p.phys_half_width();
        check(
            "particle.phys_x",
            p.phys_x,
            p.phys_x - hw >= 2.0 * dx && p.phys_x + hw <= len - 2.0 * dx,
            &format!(
                "in [{:.4e}, {:.4e}] m (inside the channel)",
                hw + 2.0 * dx,
                len - hw - 2.0 * dx
            ),
        )?;
        check(
            "particle.density_ratio",
            p.density_ratio,
            (1e-2..=100.0).contains(&p.density_ratio),
            "in [1e-2, 100]",
        )?;
        if p.mechanics == ParticleMechanics::Soft {
            check(
                "particle.ca",
                p.ca,
                p.ca > 0.0 && p.ca <= 1.0,
                "in (0, 1] for a soft particle",
            )?;
        }
        if p.mechanics == ParticleMechanics::Rigid
            && self.ibm.load_method == LoadMethod::Reaction
            && p.density_ratio < MIN_DENSITY_RATIO_REACTION
        {
            return Err(CasesError::range(
                "particle.density_ratio",
                sci(p.density_ratio),
                format!(
                    ">= {MIN_DENSITY_RATIO_REACTION} with ibm.load_method = \"reaction\" (the explicit reaction coupling of a free \
                     body diverges for lighter bodies, measured; use load_method = \"probe\", the study's)"
                ),
            ));
        }
        check(
            "particle.min_wall_gap",
            p.min_wall_gap,
            (0.0..=2.0).contains(&p.min_wall_gap),
            "in [0, 2] lattice spacings",
        )?;
        check(
            "particle.bending_size_ratio",
            p.bending_size_ratio,
            (0.0..=1.0).contains(&p.bending_size_ratio),
            "in [0, 1] (B/(k_s b²))",
        )?;
        check(
            "particle.area_penalty",
            p.area_penalty,
            (0.0..=100.0).contains(&p.area_penalty),
            "in [0, 100]",
        )?;
        check(
            "particle.marker_spacing",
            p.marker_spacing,
            (0.25..=2.0).contains(&p.marker_spacing),
            "in [0.25, 2] lattice spacings",
        )?;
        Ok(())
    }

    fn validate_adhesion(&self, a: &AdhesionConfig, p: &ParticleConfig) -> Result<(), CasesError> {
        check(
            "adhesion.ligand_density",
            a.ligand_density,
            a.ligand_density > 0.0 && a.ligand_density <= 1.0,
            "in (0, 1]",
        )?;
        if a.ligand_placement == LigandPlacement::Spacing {
            if a.ligand_density != AdhesionConfig::default().ligand_density {
                return Err(CasesError::range(
                    "adhesion.ligand_density",
                    sci(a.ligand_density),
                    "applies to adhesion.ligand_placement = \"per_element\" only; with \"spacing\" (the default) \
                     set adhesion.phys_ligand_spacing"
                        .to_string(),
                ));
            }
            check_pos("adhesion.phys_ligand_spacing", a.phys_ligand_spacing)?;
            let l = p.phys_ligand_path_length();
            let n = (l / a.phys_ligand_spacing).round();
            check(
                "adhesion.phys_ligand_spacing",
                a.phys_ligand_spacing,
                (1.0..=MAX_LIGANDS as f64).contains(&n),
                &format!(
                    "in [{:.4e}, {:.4e}] m: the particle's wall-facing surface of {:.4e} m would carry \
                     round(L/spacing) = {} ligands, accepted 1 to {MAX_LIGANDS}",
                    l / (MAX_LIGANDS as f64 + 0.49),
                    l / 0.5,
                    l,
                    sci(n)
                ),
            )?;
        }
        if let Some(n) = a.n_bonds_ref {
            check("adhesion.n_bonds_ref", n, n >= 1.0, ">= 1")?;
        }
        check_pos("adhesion.sigma_tilde", a.sigma_tilde)?;
        check_pos("adhesion.phys_y_cr", a.phys_y_cr)?;
        check(
            "adhesion.phys_rest_length",
            a.phys_rest_length,
            a.phys_rest_length > 0.0 && a.phys_rest_length < a.phys_y_cr,
            &format!("in (0, adhesion.phys_y_cr = {:.4e}) m", a.phys_y_cr),
        )?;
        if a.phys_y_cr <= p.phys_gap {
            return Err(CasesError::range(
                "adhesion.phys_y_cr",
                sci(a.phys_y_cr),
                format!(
                    "must exceed particle.phys_gap = {:.4e} m, else no bond can ever form",
                    p.phys_gap
                ),
            ));
        }
        check(
            "adhesion.kf_over_kr0",
            a.kf_over_kr0,
            a.kf_over_kr0 > 0.0 && a.kf_over_kr0 <= 1e12,
            "in (0, 1e12]",
        )?;
        check(
            "adhesion.phys_k_r0",
            a.phys_k_r0,
            a.phys_k_r0 > 0.0 && a.phys_k_r0 <= 1e9,
            "in (0, 1e9] 1/s",
        )?;
        check(
            "adhesion.sigma_ts_ratio",
            a.sigma_ts_ratio,
            (0.0..=10.0).contains(&a.sigma_ts_ratio),
            "in [0, 10] (< 1 slip, = 1 ideal, > 1 catch)",
        )?;
        check(
            "adhesion.phys_kbt",
            a.phys_kbt,
            (1e-24..=1e-18).contains(&a.phys_kbt),
            "in [1e-24, 1e-18] J (k_B T at 0.07 K to 72 000 K; 310 K is 4.28e-21)",
        )?;
        check(
            "adhesion.phys_gamma",
            a.phys_gamma,
            a.phys_gamma > 0.0 && a.phys_gamma <= 1e-7,
            "in (0, 1e-7] m (Bell's reactive compliance; typical 0.1–1 nm)",
        )?;
        Ok(())
    }

    /// The value of a dotted field as written in the canonical TOML (numbers in scientific notation), if present.
    pub(crate) fn field_value(&self, field: &str) -> Option<String> {
        let v = toml::Value::try_from(self).ok()?;
        let mut t = &v;
        for part in field.split('.') {
            t = t.get(part)?;
        }
        Some(match t {
            toml::Value::Float(x) => sci(*x),
            other => other.to_string(),
        })
    }
}
