//! Scene configuration in physical units: [`SceneConfig`] and its sections.
//!
//! Configs are TOML. Physical quantities are `phys_*` fields in SI with the unit in their doc; dimensionless
//! groups (capillary number, σ̃, ratios) are unprefixed. Unknown keys are rejected (`deny_unknown_fields`), every
//! section has the study's defaults (docs/model.md §1.1) where the study states a value and a documented
//! `[assumption]` where it does not (docs/model.md §10). [`SceneConfig::validate`] checks ranges and geometry and
//! names the offending field, its value and the accepted range.
//!
//! Coordinates: the channel spans `0 ≤ x ≤ L = length_ratio·H`, `0 ≤ y ≤ H`; the lower (south) wall is `y = 0`,
//! the inlet is `x = 0`.
//!
//! ```
//! use capillary_cases::config::SceneConfig;
//! let cfg = SceneConfig::from_toml_str(capillary_cases::DEFAULT_SCENE_TOML, "<embedded>").unwrap();
//! assert_eq!(cfg.name, "cell_over_soft_particle");
//! cfg.validate().unwrap();
//! ```

mod adhesion;
mod cell;
mod contact;
mod ibm;
mod lattice;
mod memory;
mod output;
mod particle;
mod run;
mod train;
mod validate;

pub use adhesion::{
    AdhesionConfig, BondGeometryKind, LigandPlacement, RateLawKind, STUDY_LIGAND_SPACING,
};
pub use cell::{BendingLaw, CellConfig, CellShape};
pub use contact::{ContactConfig, RigidWallContact};
pub use ibm::{
    IbmConfig, KernelKind, LoadMethod, MAX_MEMBRANE_SUBSTEPS, MIN_DENSITY_RATIO_REACTION,
    MembraneCoupling, MembraneVelocity, ProbeRule, SpreadingKind,
};
pub use lattice::{ChannelConfig, CollisionKind, LatticeConfig};
pub(crate) use memory::fmt_bytes;
pub use memory::{
    CHECKPOINT_BYTES_PER_NODE, COUPLING_BYTES_PER_NODE, FALLBACK_MEMORY_LIMIT,
    FLUID_BYTES_PER_NODE, MAX_MEMORY_ENV, MEMORY_FRACTION, VTK_BYTES_PER_NODE, memory_limit,
};
pub use output::OutputConfig;
pub use particle::{ParticleConfig, ParticleMechanics, ParticleShape};
pub use run::RunConfig;
pub use train::TrainConfig;
pub(crate) use validate::check_derived;
pub use validate::{KINETIC_STEP_LIMIT, MAX_LIGANDS, MEMBRANE_STABILITY_LIMIT, validate_name};

use crate::error::CasesError;
use lbm_core::units::UnitConverter;
use serde::{Deserialize, Serialize};

/// Which registered scene builds the run (see [`crate::scenes::SCENES`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SceneKind {
    /// Plain Poiseuille channel, no bodies (no IBM).
    ChannelPoiseuille,
    /// One cell in the channel, no particle (the study's "Cell Alone" baseline).
    CellAlone,
    /// One particle on the lower wall, no cell (the study's "Particle Alone" baseline).
    ParticleAlone,
    /// A cell released upstream of a particle on the lower wall.
    CellOverParticle,
}

impl SceneKind {
    /// Registry name (snake case, as in TOML).
    pub fn name(self) -> &'static str {
        match self {
            SceneKind::ChannelPoiseuille => "channel_poiseuille",
            SceneKind::CellAlone => "cell_alone",
            SceneKind::ParticleAlone => "particle_alone",
            SceneKind::CellOverParticle => "cell_over_particle",
        }
    }
    fn needs_cell(self) -> bool {
        matches!(self, SceneKind::CellAlone | SceneKind::CellOverParticle)
    }
    fn needs_particle(self) -> bool {
        matches!(self, SceneKind::ParticleAlone | SceneKind::CellOverParticle)
    }
}

/// A complete scene configuration (physical units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneConfig {
    /// Case name, used for the output directory `out/<name>/`: 1–200 characters of `[A-Za-z0-9_.-]`, not starting
    /// with `.` ([`validate_name`]).
    pub name: String,
    /// Registered scene that builds the run.
    pub scene: SceneKind,
    /// Channel and fluid.
    #[serde(default)]
    pub channel: ChannelConfig,
    /// Lattice resolution and relaxation.
    #[serde(default)]
    pub lattice: LatticeConfig,
    /// Time span and sampling.
    #[serde(default)]
    pub run: RunConfig,
    /// The cell, if the scene has one.
    #[serde(default)]
    pub cell: Option<CellConfig>,
    /// The particle, if the scene has one.
    #[serde(default)]
    pub particle: Option<ParticleConfig>,
    /// Bonds (used by rigid and soft particles; defaults apply if omitted).
    #[serde(default)]
    pub adhesion: Option<AdhesionConfig>,
    /// Immersed-boundary options.
    #[serde(default)]
    pub ibm: IbmConfig,
    /// Repulsion options.
    #[serde(default)]
    pub contact: ContactConfig,
    /// Output switches.
    #[serde(default)]
    pub output: OutputConfig,
    /// A train of cells (copies of `[cell]` upstream of it) and more particles (copies of `[particle]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub train: Option<TrainConfig>,
}

impl SceneConfig {
    /// Parses TOML text; `origin` names the source in error messages.
    ///
    /// # Errors
    /// [`CasesError::Parse`] for syntax errors, unknown keys or wrong types (the message names the key).
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, CasesError> {
        toml::from_str(text).map_err(|e| CasesError::Parse {
            origin: origin.to_string(),
            message: e.to_string(),
        })
    }

    /// Reads and parses a TOML file (no validation; call [`SceneConfig::validate`]).
    ///
    /// # Errors
    /// [`CasesError::Io`] or [`CasesError::Parse`].
    pub fn from_toml_file(path: &std::path::Path) -> Result<Self, CasesError> {
        let text = std::fs::read_to_string(path).map_err(|e| CasesError::io(path, e))?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Serialises to TOML.
    ///
    /// # Errors
    /// [`CasesError::Output`] if serialisation fails (it does not for valid configs).
    pub fn to_toml_string(&self) -> Result<String, CasesError> {
        toml::to_string_pretty(self).map_err(|e| CasesError::Output {
            what: "config TOML".into(),
            message: e.to_string(),
        })
    }

    /// The unit converter for this configuration.
    ///
    /// # Errors
    /// [`CasesError::Units`] (τ ≤ ½, Ma above `lattice.mach_limit`, non-positive scales) or
    /// [`CasesError::Inconsistent`] for an invalid lattice combination.
    pub fn converter(&self) -> Result<UnitConverter, CasesError> {
        let choice = self.lattice.choice()?;
        Ok(UnitConverter::with_mach_limit(
            self.channel.scales(),
            self.lattice.n_h,
            choice,
            self.lattice.mach_limit,
        )?)
    }

    /// Adhesion parameters in use (the configured ones or the defaults).
    pub fn adhesion_or_default(&self) -> AdhesionConfig {
        self.adhesion.clone().unwrap_or_default()
    }

    /// Whether the particle (if any) carries stochastic bonds.
    pub fn has_bonds(&self) -> bool {
        self.particle
            .as_ref()
            .is_some_and(|p| p.mechanics != ParticleMechanics::Fixed)
    }
}
