//! Wall–particle bonds: [`AdhesionLink`] holds a [`adhesion_kinetics::BondPopulation`] with the configured rate
//! law ([`AnyRateLaw`]), the receptor substrate (the lower wall `y = 0`) and the reference count `N_L,0`.

use crate::config::{AdhesionConfig, LigandPlacement, RateLawKind};
use crate::error::CasesError;
use crate::resolved::BondNumbers;
use adhesion_kinetics::{
    AdhesionError, Bell, BondGeometry, BondPopulation, BondSpring, Dembo, KineticsMode,
    KineticsOptions, LigandPattern, RateLaw, Substrate, ligands_along_path, ligands_from_density,
};
use ibm_mls::{Pt2, Vec2};
use lbm_core::units::UnitConverter;

/// The configured rate law (docs/model.md §7.1, §10.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyRateLaw {
    /// Dembo et al. 1988.
    Dembo(Dembo),
    /// Bell 1978.
    Bell(Bell),
}

impl RateLaw for AnyRateLaw {
    fn k_on(&self, stretch: f64, sigma: f64) -> f64 {
        match self {
            AnyRateLaw::Dembo(d) => d.k_on(stretch, sigma),
            AnyRateLaw::Bell(b) => b.k_on(stretch, sigma),
        }
    }
    fn k_off(&self, stretch: f64, sigma: f64) -> f64 {
        match self {
            AnyRateLaw::Dembo(d) => d.k_off(stretch, sigma),
            AnyRateLaw::Bell(b) => b.k_off(stretch, sigma),
        }
    }
    fn validate(&self) -> Result<(), AdhesionError> {
        match self {
            AnyRateLaw::Dembo(d) => d.validate(),
            AnyRateLaw::Bell(b) => b.validate(),
        }
    }
}

fn phys(stage: &'static str, e: impl Into<crate::error::PhysicsError>) -> CasesError {
    CasesError::physics(stage, e)
}

/// Bonds between one particle and the lower wall.
#[derive(Debug)]
pub struct AdhesionLink {
    /// The bond population (ligands on the particle's base elements).
    pub population: BondPopulation<AnyRateLaw>,
    /// Receptor-coated wall(s).
    pub substrate: Substrate,
    /// Reference bond count `N_L,0` (the initial bond count unless configured).
    pub n_ref: f64,
    forces: Vec<Vec2>,
}

impl AdhesionLink {
    /// Builds the population in lattice units: `σ_lu` from `σ̃`, `y_cr`, `λ` in Δx, rates × Δt, `k_BT` in lattice
    /// energy units (all through `conv`, as [`BondNumbers::new`] resolves them); ligands on `candidate_elements`
    /// (the wall-facing path, in chain order from one end): at the physical spacing `adhesion.phys_ligand_spacing`
    /// along it (`ligand_placement = "spacing"`, [`ligands_along_path`]), or one at the centroid of a fraction
    /// `ρ_L` of the elements (`"per_element"`, regular pattern, docs/model.md §2.2/§6.4); bonds in
    /// capture range at `vertices` start closed (docs/model.md §1.3.6). The receptor substrate is the line `y = wall_y` (0, or the virtual wall of a lifted
    /// soft particle, `particle.min_wall_gap`). The kinetic step limit is lifted (`max_k_dt = f64::MAX`): a rupture rate with
    /// `k Δt ≫ 1` breaks the bond within the step (P → 1), which is what the study's stretched bonds do
    /// \[assumption\]; formation rates are checked by config validation instead.
    ///
    /// # Errors
    /// [`CasesError::Physics`] from the kinetics crate (invalid parameters).
    pub fn new(
        cfg: &AdhesionConfig,
        conv: &UnitConverter,
        candidate_elements: Vec<usize>,
        vertices: &[Pt2],
        seed: u64,
        wall_y: f64,
    ) -> Result<Self, CasesError> {
        let b = BondNumbers::new(cfg, conv, wall_y, 0)?;
        let spring =
            BondSpring::new(b.sigma, b.rest_length, b.y_cr).map_err(|e| phys("bond spring", e))?;
        let law = match cfg.rate_law {
            RateLawKind::Dembo => AnyRateLaw::Dembo(
                Dembo::new(b.k_f0, b.k_r0, b.sigma_ts, b.k_bt).map_err(|e| phys("Dembo law", e))?,
            ),
            RateLawKind::Bell => AnyRateLaw::Bell(
                Bell::new(b.k_f0, b.k_r0, b.gamma, b.k_bt).map_err(|e| phys("Bell law", e))?,
            ),
        };
        let ligands = match cfg.ligand_placement {
            LigandPlacement::Spacing => ligands_along_path(
                vertices,
                &candidate_elements,
                conv.length_to_lattice(cfg.phys_ligand_spacing),
            ),
            LigandPlacement::PerElement => ligands_from_density(
                candidate_elements,
                cfg.ligand_density,
                LigandPattern::Regular,
                0.5,
            ),
        }
        .map_err(|e| phys("ligands", e))?;
        let substrate = Substrate::bottom(wall_y).map_err(|e| phys("substrate", e))?;
        let mut population = BondPopulation::new(
            KineticsMode::Kinetic(law),
            spring,
            ligands,
            vertices.len(),
            seed,
        )
        .map_err(|e| phys("bond population", e))?
        .with_options(KineticsOptions {
            max_k_dt: f64::MAX,
            geometry: match cfg.bond_geometry {
                crate::config::BondGeometryKind::Anchored => BondGeometry::Anchored,
                crate::config::BondGeometryKind::WallNormal => BondGeometry::WallNormal,
            },
        })
        .map_err(|e| phys("bond population", e))?;
        let initial = population
            .bind_in_range(vertices, &substrate)
            .map_err(|e| phys("initial bonds", e))?;
        let n_ref = cfg.n_bonds_ref.unwrap_or(initial as f64).max(1.0);
        Ok(Self {
            population,
            substrate,
            n_ref,
            forces: vec![Vec2::zeros(); vertices.len()],
        })
    }

    /// `N_L/N_L,0`.
    pub fn bond_fraction(&self) -> f64 {
        self.population.n_bound() as f64 / self.n_ref
    }

    /// Bond forces on the vertices (overwrites the internal buffer and returns it).
    ///
    /// # Errors
    /// [`CasesError::Physics`] from the kinetics crate.
    pub fn compute_forces(&mut self, vertices: &[Pt2]) -> Result<&[Vec2], CasesError> {
        self.forces.iter_mut().for_each(|f| *f = Vec2::zeros());
        self.population
            .accumulate_forces(vertices, &self.substrate, &mut self.forces)
            .map_err(|e| phys("bond forces", e))?;
        Ok(&self.forces)
    }

    /// One kinetics step (formation and rupture draws) at lattice step `step`, `Δt = 1`.
    ///
    /// # Errors
    /// [`CasesError::Physics`] from the kinetics crate.
    pub fn update(&mut self, step: u64, vertices: &[Pt2]) -> Result<(), CasesError> {
        self.population
            .update(step, 1.0, vertices, &self.substrate)
            .map_err(|e| phys("bond kinetics", e))?;
        Ok(())
    }
}
