//! `[adhesion]`: the wall–particle bonds (docs/model.md §6.4, §7).

use serde::{Deserialize, Serialize};

/// Bond geometry (`adhesion.bond_geometry`, docs/model.md §6.4); see [`AdhesionConfig::bond_geometry`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum BondGeometryKind {
    /// Spring from the receptor anchored at formation to the ligand.
    Anchored,
    /// The study's eq. 13 read literally: wall-normal length and force (default).
    #[default]
    WallNormal,
}

/// The study's ligand spacing \[m\]: N_L,0 = 60 ligands on the b = 2 μm base (docs/model.md §1.1, §2.2).
pub const STUDY_LIGAND_SPACING: f64 = 2.0e-6 / 60.0;

/// Where the ligands sit (`adhesion.ligand_placement`, docs/model.md §2.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum LigandPlacement {
    /// At the physical spacing `adhesion.phys_ligand_spacing` along the wall-facing surface, several per element
    /// where elements are longer (default): the ligand count and sites do not depend on the grid (the study's
    /// N_L,0 = 60 on its 2 μm base at every N_H).
    #[default]
    Spacing,
    /// One ligand at the centroid of a fraction `adhesion.ligand_density` of the wall-facing elements (Coclite et al.
    /// 2017's reading of ρ_L): the count follows the marker spacing (4 on the 2 μm base at N_H = 30, 6 at 45).
    PerElement,
}

/// Bond-rate law (docs/model.md §7.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum RateLawKind {
    /// Dembo et al. 1988 spring model (default).
    Dembo,
    /// Bell 1978 (reactive compliance from `sigma_ts_ratio` is unused; `phys_gamma` used).
    Bell,
}

/// Wall–particle bonds (docs/model.md §6.4, §7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AdhesionConfig {
    /// Ligand placement: `spacing` (default, physical, grid-independent) or `per_element` (one ligand on a
    /// fraction `ligand_density` of the elements).
    pub ligand_placement: LigandPlacement,
    /// Ligand spacing along the wall-facing surface \[m\] (`ligand_placement = "spacing"`); default
    /// 2 μm/60 = 3.33·10⁻⁸, the study's N_L,0 = 60 ligands on its b = 2 μm base (docs/model.md §2.2: 120 elements of
    /// 16.7 nm at ρ_L = 0.5). `N = round(L/spacing)` ligands at `(k + ½) L/N` along the surface of length `L`.
    pub phys_ligand_spacing: f64,
    /// Fraction of particle base elements carrying a ligand `ρ_L` \[–\] (`ligand_placement = "per_element"` only);
    /// study: 0.5, accepted (0, 1].
    pub ligand_density: f64,
    /// Reference bond count `N_L,0` \[–\]; `N_L` is reported as bonds/N_L,0. Default: the initial bond count at
    /// this resolution (the study's 60 is its initial count at its unknown resolution, docs/model.md §2.2).
    pub n_bonds_ref: Option<f64>,
    /// Bond stiffness `σ̃ = σ H/(ρ ν²)` \[–\] (physical ν); study: 1 ⇔ 1.92·10⁻⁴ N/m.
    pub sigma_tilde: f64,
    /// Bonds form only for gaps below `y_cr` \[m\]; study: 25·10⁻⁹.
    pub phys_y_cr: f64,
    /// Bond rest length `λ = y_cr,eq` \[m\]; study: 12.5·10⁻⁹.
    pub phys_rest_length: f64,
    /// Affinity `k_f0/k_r0` \[–\]; study: 8.5·10³.
    pub kf_over_kr0: f64,
    /// Unstressed rupture rate `k_r0` \[1/s\]; default 10 \[assumption, docs/model.md §10.1: absolute value unknown\].
    pub phys_k_r0: f64,
    /// Transition-state stiffness over bond stiffness `σ_ts/σ` \[–\]; default 0.5 (slip bond) \[assumption\].
    pub sigma_ts_ratio: f64,
    /// Thermal energy `k_B T` \[J\]; default 4.28·10⁻²¹ (310 K) \[assumption\].
    pub phys_kbt: f64,
    /// Rate law; default Dembo.
    pub rate_law: RateLawKind,
    /// Bell reactive compliance `γ` \[m\]; default 0.5·10⁻⁹ \[assumption\] (Bell only).
    pub phys_gamma: f64,
    /// Bond geometry: `wall_normal` (default) or `anchored`. `wall_normal` is the study's eq. 13 read literally
    /// (docs/model.md §6.4): length = the ligand's gap to the wall, force along the wall normal, so a bonded particle
    /// slides along the wall without stretching its bonds (measured: the rigid adhering particle slides 0.34 H by
    /// t·u_max/H = 5 with all bonds intact). `anchored` ties each bond to the receptor under the ligand at formation
    /// (Hammer & Apte 1992 adhesive dynamics): length `|x_l − x_r|`, force along the bond, so sliding stretches
    /// bonds and raises their rupture rate \[assumption: the study calls `y_l` the bond length\]. A tangentially
    /// stretched anchored bond has a wall-ward component: measured at N_H = 30 with four per-element ligands and
    /// the wall repulsion, it pulled the rigid particle (gap 0.05Δx) into the wall (a typed contact error); with the
    /// default 60 ligands and either wall contact the run reaches t·u_max/H = 5 (N_L 1). Not the default because the
    /// study reads `y_l` as the gap.
    pub bond_geometry: BondGeometryKind,
}

impl Default for AdhesionConfig {
    fn default() -> Self {
        Self {
            ligand_placement: LigandPlacement::Spacing,
            phys_ligand_spacing: STUDY_LIGAND_SPACING,
            ligand_density: 0.5,
            n_bonds_ref: None,
            sigma_tilde: 1.0,
            phys_y_cr: 25e-9,
            phys_rest_length: 12.5e-9,
            kf_over_kr0: 8.5e3,
            phys_k_r0: 10.0,
            sigma_ts_ratio: 0.5,
            phys_kbt: 4.28e-21,
            rate_law: RateLawKind::Dembo,
            phys_gamma: 0.5e-9,
            bond_geometry: BondGeometryKind::WallNormal,
        }
    }
}
