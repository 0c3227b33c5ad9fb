//! The study's scenes: a [`Scene`] is a [`Coupler`] built from a validated [`SceneConfig`] through the
//! [`ChannelBuilder`], with the study's observables as probes. The bodies come from the configuration's
//! sections (a cell, a particle, a train of cells); the coupler does not know which is which.
//!
//! A scene builds only the parts it needs: no IBM in a plain channel, no kinetics for a fixed particle.

use crate::builder::{ChannelBuilder, ChannelDrive};
use crate::config::{CellShape, ParticleMechanics, ParticleShape, SceneConfig};
use crate::coupler::probe::{
    BondFraction, CentroidDistance, Passage, PassageBondFraction, PerimeterChange, Probe,
};
use crate::coupler::{Body, BodyRole, Coupler, CouplerState, CouplingSettings, WallContact};
use crate::coupling::adhesion::AdhesionLink;
use crate::coupling::fluid::Fluid;
use crate::coupling::membrane::MembraneBody;
use crate::error::CasesError;
use crate::observables::{Sample, centroid};
use crate::resolved::groups::StudyGroups;
use ibm_mls::Pt2;
use lbm_core::Threads;
use lbm_core::units::UnitConverter;
use membrane::{
    AreaPenalty, Bending, IntegratorParams, Membrane, Mesh, StabilityPolicy, StiffnessConvention,
    Stretching,
};
use rigid_body::{BodyKind, RigidBody2, Shape2};

pub use crate::config::MAX_MEMBRANE_SUBSTEPS;
pub use crate::coupler::{STAGES, StepReport};
pub use crate::resolved::{P_REF, bending_constant};

fn phys(stage: &'static str, e: impl Into<crate::error::PhysicsError>) -> CasesError {
    CasesError::physics(stage, e)
}

/// Options of [`Scene::build`] that are not part of the physics configuration.
#[derive(Debug, Clone, Default)]
pub struct BuildOptions {
    /// Thread choice of the fluid kernel.
    pub threads: Option<Threads>,
    /// A team of threads for the coupled step (None: one thread; see [`crate::builder::ChannelBuilder::team`]).
    pub team: Option<std::sync::Arc<lbm_core::Team>>,
    /// Pre-relaxed cell shape (bullet/parachute), vertex positions in lu relative to the centroid; the rest state
    /// stays the circular/biconcave one. Applied to every cell of the scene.
    pub prerelaxed_cell: Option<Vec<Pt2>>,
}

/// A coupled scene of the study (lattice units inside): the coupler, the unit converter and the study's
/// observables.
pub struct Scene {
    name: String,
    units: UnitConverter,
    coupler: Coupler,
    cell: Option<usize>,
    particle: Option<usize>,
    probes: Vec<Box<dyn Probe>>,
    passages: Vec<PassageBondFraction>,
    body_log: Vec<BodySample>,
}

/// One body's observables at a sample time (`bodies.csv`): centroid over `H`, `δp` of a membrane, `N_L/N_L,0` of
/// an adhering body.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BodySample {
    /// Lattice step.
    pub step: u64,
    /// `t u_max/H` \[–\].
    pub t_star: f64,
    /// Body name.
    pub body: String,
    /// Body role.
    pub role: BodyRole,
    /// Centroid `(x, y)/H` \[–\].
    pub center: [f64; 2],
    /// `δp` (membranes).
    pub delta_p: Option<f64>,
    /// `N_L/N_L,0` (bodies with bonds; 1 for a fixed one).
    pub n_l: Option<f64>,
}

impl std::fmt::Debug for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scene")
            .field("name", &self.name)
            .field("coupler", &self.coupler)
            .finish()
    }
}

impl Scene {
    /// Builds the scene for a configuration (validated here): the bodies of its sections in order (the cells,
    /// then the particles), the particle's bonds, the study's probes.
    ///
    /// # Errors
    /// Validation errors; [`CasesError::Physics`] when a physics crate rejects a derived parameter;
    /// [`CasesError::Inconsistent`] for a bullet/parachute cell without `prerelaxed_cell`.
    pub fn build(config: &SceneConfig, opts: &BuildOptions) -> Result<Self, CasesError> {
        let units = config.validate()?;
        let (nx, ny) = crate::resolved::grid_shape(config, &units);
        let particle_lift = config
            .particle
            .as_ref()
            .map_or(0.0, |p| units.length_to_lattice(p.lift(units.dx())));
        let mut settings = CouplingSettings::new(units.nu());
        settings.probe_distance = config.ibm.probe_distance;
        settings.structure_substeps = config.ibm.structure_substeps;
        settings.membrane_velocity = config.ibm.membrane_velocity;
        settings.probe_integration = config.ibm.probe_integration.integration();
        let mut b = ChannelBuilder::new(nx, ny, units.tau(), units.u_max())
            .collision(config.lattice.collision)
            .threads(opts.threads)
            .team(opts.team.clone())
            .ibm(
                config.ibm.kernel,
                config.ibm.spreading,
                config.ibm.iterations,
            )
            .settings(settings)
            .contact(Some((
                config.contact.clone(),
                units.length_to_lattice(config.contact.phys_particle_wall_range),
                particle_lift,
            )))
            .drive(if config.channel.periodic {
                ChannelDrive::Periodic
            } else {
                ChannelDrive::Inlet
            });
        let mut cell = None;
        let mut particle = None;
        for (k, centre) in cell_centres(config, &units).into_iter().enumerate() {
            let c = config.cell.as_ref().ok_or_else(|| {
                CasesError::Inconsistent("a train of cells needs a [cell] section".into())
            })?;
            let m = cell_body(config, c, centre, &units, opts)?;
            let name = if k == 0 {
                "cell".to_owned()
            } else {
                format!("cell_{k}")
            };
            cell.get_or_insert(k);
            b = b.membrane(name, BodyRole::Cell, m, WallContact::Channel);
        }
        let n_cells = cell_centres(config, &units).len();
        for (k, x) in particle_positions(config).into_iter().enumerate() {
            let p = config.particle.as_ref().ok_or_else(|| {
                CasesError::Inconsistent("extra particles need a [particle] section".into())
            })?;
            let name = if k == 0 {
                "particle".to_owned()
            } else {
                format!("particle_{k}")
            };
            let (body, link) = particle_body(config, p, x, &units, name)?;
            particle.get_or_insert(n_cells + k);
            b = b.body(body);
            if let Some(l) = link {
                b = b.bonds(l)?;
            }
        }
        let coupler = b.build()?;
        let h = units.n_h() as f64;
        let mut probes: Vec<Box<dyn Probe>> = Vec::new();
        if let Some(c) = cell {
            probes.push(Box::new(PerimeterChange { body: c }));
        }
        if let (Some(a), Some(p)) = (cell, particle) {
            probes.push(Box::new(CentroidDistance { a, b: p, scale: h }));
        }
        if let Some(p) = particle {
            probes.push(Box::new(BondFraction { body: p }));
        }
        // N_L of every particle after each cell has passed it
        let cells: Vec<usize> = coupler
            .bodies()
            .iter()
            .enumerate()
            .filter(|(_, b)| b.role() == BodyRole::Cell)
            .map(|(i, _)| i)
            .collect();
        let passages = if cells.is_empty() {
            Vec::new()
        } else {
            coupler
                .bodies()
                .iter()
                .enumerate()
                .filter(|(_, b)| b.role() == BodyRole::Particle)
                .map(|(i, _)| PassageBondFraction::new(i, cells.clone()))
                .collect()
        };
        let mut scene = Self {
            name: config.name.clone(),
            units,
            coupler,
            cell,
            particle,
            probes,
            passages,
            body_log: Vec::new(),
        };
        scene.observe_passages();
        Ok(scene)
    }

    /// Scene name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Unit converter.
    pub fn units(&self) -> &UnitConverter {
        &self.units
    }

    /// The coupler.
    pub fn coupler(&self) -> &Coupler {
        &self.coupler
    }

    /// The coupler, mutable.
    pub fn coupler_mut(&mut self) -> &mut Coupler {
        &mut self.coupler
    }

    /// The fluid.
    pub fn fluid(&self) -> &Fluid {
        self.coupler.fluid()
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body] {
        self.coupler.bodies()
    }

    /// The first body of role `role` and its index.
    pub fn first(&self, role: BodyRole) -> Option<(usize, &Body)> {
        self.bodies()
            .iter()
            .enumerate()
            .find(|(_, b)| b.role() == role)
    }

    /// The first cell's membrane (the cell of the study's observables).
    pub fn cell(&self) -> Option<&MembraneBody> {
        self.cell.and_then(|i| self.bodies()[i].as_membrane())
    }

    /// The first particle (the particle of the study's observables).
    pub fn particle(&self) -> Option<&Body> {
        self.particle.map(|i| &self.bodies()[i])
    }

    /// Bonds of the first particle.
    pub fn particle_bonds(&self) -> Option<&AdhesionLink> {
        self.particle.and_then(|i| self.coupler.bonds_of(i))
    }

    /// Adds a probe: its value is in [`Scene::probe_values`] after every step.
    pub fn add_probe(&mut self, p: Box<dyn Probe>) {
        self.probes.push(p);
    }

    /// Current values of all probes, by name.
    pub fn probe_values(&mut self) -> Vec<(String, Option<f64>)> {
        let c = &self.coupler;
        self.probes
            .iter_mut()
            .map(|p| (p.name(), p.sample(c)))
            .collect()
    }

    /// Kept for callers of earlier versions: the fields are fresh after every step in every scene.
    pub fn refresh_fields(&mut self) {}

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.coupler.steps()
    }

    /// Advective time `t u_max/H`.
    pub fn t_star(&self) -> f64 {
        self.units.convective_time(self.steps() as f64)
    }

    /// One coupled step ([`Coupler::step`]; the order is documented there).
    ///
    /// # Errors
    /// As [`Coupler::step`].
    pub fn step(&mut self) -> Result<StepReport, CasesError> {
        let r = self.coupler.step()?;
        self.observe_passages();
        Ok(r)
    }

    fn observe_passages(&mut self) {
        let c = &self.coupler;
        for p in &mut self.passages {
            p.sample(c);
        }
    }

    /// The passages of cells over particles so far: (particle name, passage) in order of the particles.
    pub fn passages(&self) -> Vec<(String, Passage)> {
        let b = self.coupler.bodies();
        self.passages
            .iter()
            .flat_map(|p| {
                let name = b[p.particle()].name().to_owned();
                p.passages().iter().map(move |x| (name.clone(), *x))
            })
            .collect()
    }

    /// Appends every body's observables at the current step to the per-body log ([`Scene::body_log`]).
    pub fn record_bodies(&mut self) {
        let h = self.units.n_h() as f64;
        let (step, t_star) = (self.steps(), self.t_star());
        let c = &self.coupler;
        for (i, b) in c.bodies().iter().enumerate() {
            let cc = centroid(b.vertices());
            self.body_log.push(BodySample {
                step,
                t_star,
                body: b.name().to_owned(),
                role: b.role(),
                center: [cc.x / h, cc.y / h],
                delta_p: b.as_membrane().map(MembraneBody::delta_p),
                n_l: BondFraction { body: i }.sample(c),
            });
        }
    }

    /// The per-body log recorded by [`Scene::record_bodies`].
    pub fn body_log(&self) -> &[BodySample] {
        &self.body_log
    }

    /// `bodies.csv`: one row per body and sample (`step,t_star,body,role,x_over_h,y_over_h,delta_p,n_l`, empty
    /// where undefined).
    pub fn body_log_csv(&self) -> String {
        let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.9e}"));
        let mut s = String::from("step,t_star,body,role,x_over_h,y_over_h,delta_p,n_l\n");
        for r in &self.body_log {
            s.push_str(&format!(
                "{},{:.6},{},{},{:.9e},{:.9e},{},{}\n",
                r.step,
                r.t_star,
                r.body,
                r.role.name(),
                r.center[0],
                r.center[1],
                opt(r.delta_p),
                opt(r.n_l)
            ));
        }
        s
    }

    /// `passages.csv`: one row per passage of a cell over a particle (`particle,cell,step,t_star,n_l`).
    pub fn passages_csv(&self) -> String {
        let b = self.coupler.bodies();
        let mut s = String::from("particle,cell,step,t_star,n_l\n");
        for (p, x) in self.passages() {
            s.push_str(&format!(
                "{p},{},{},{:.6},{:.9e}\n",
                b[x.cell].name(),
                x.step,
                self.units.convective_time(x.step as f64),
                x.n_l
            ));
        }
        s
    }

    /// Starts recording stage names (for tests of the step order); returns the previous log.
    pub fn record_stages(&mut self, on: bool) -> Option<Vec<&'static str>> {
        self.coupler.record_stages(on)
    }

    /// Recorded stage names.
    pub fn stage_log(&self) -> &[&'static str] {
        self.coupler.stage_log()
    }

    /// Number of times the Eulerian force field was reset.
    pub fn force_clears(&self) -> u64 {
        self.coupler.force_clears()
    }

    /// Turns per-stage wall-clock timing on (`--profile`).
    pub fn enable_profile(&mut self) {
        self.coupler.enable_profile();
    }

    /// Accumulated wall-clock seconds per stage (None unless profiling is on).
    pub fn profile(&self) -> Option<[(&'static str, f64); 7]> {
        self.coupler.profile()
    }

    /// The study's observables at the current step (of the first cell and the first particle).
    pub fn sample(&self) -> Sample {
        let h = self.units.n_h() as f64;
        let c = &self.coupler;
        let cc = self.cell.map(|i| centroid(c.bodies()[i].vertices()));
        let pc = self.particle.map(|i| centroid(c.bodies()[i].vertices()));
        let n_l = self
            .particle
            .and_then(|p| BondFraction { body: p }.sample(c));
        Sample {
            step: self.steps(),
            t_star: self.t_star(),
            delta_p: self.cell().map(MembraneBody::delta_p),
            r_over_h: match (cc, pc) {
                (Some(a), Some(b)) => Some((a - b).norm() / h),
                _ => None,
            },
            n_l,
            cell_center: cc.map(|c| [c.x / h, c.y / h]),
            particle_center: pc.map(|c| [c.x / h, c.y / h]),
        }
    }

    /// Body outlines in units of `H` (in body order: cells, then particles).
    pub fn outlines(&self) -> Vec<Vec<Pt2>> {
        let h = self.units.n_h() as f64;
        self.bodies()
            .iter()
            .map(|b| {
                b.vertices()
                    .iter()
                    .map(|p| Pt2::new(p.x / h, p.y / h))
                    .collect()
            })
            .collect()
    }

    /// The first cell's vertices relative to its centroid \[lu\] (for pre-relaxed shapes).
    pub fn cell_shape_relative(&self) -> Option<Vec<Pt2>> {
        self.cell().map(|c| {
            let x = c.vertices();
            let cc = centroid(x);
            x.iter().map(|p| Pt2::from(p - cc)).collect()
        })
    }

    /// Complete dynamic state for a checkpoint.
    pub fn state(&self) -> SceneState {
        SceneState {
            name: self.name.clone(),
            step: self.steps(),
            coupler: self.coupler.state(),
            body_log: self.body_log.clone(),
            passages: self.passages.clone(),
        }
    }

    /// Restores a state taken with [`Scene::state`] from a scene built with the same configuration; the
    /// continuation is bitwise identical to the uninterrupted run.
    ///
    /// # Errors
    /// [`CasesError::Inconsistent`] if the state does not match the scene; [`CasesError::Physics`].
    pub fn restore(&mut self, s: SceneState) -> Result<(), CasesError> {
        if s.name != self.name {
            return Err(CasesError::Inconsistent(format!(
                "checkpoint of `{}` cannot resume `{}`",
                s.name, self.name
            )));
        }
        if s.passages.len() != self.passages.len() {
            return Err(CasesError::Inconsistent(
                "checkpoint and scene differ in the particles watched for passages".into(),
            ));
        }
        self.coupler.restore(s.coupler)?;
        self.body_log = s.body_log;
        self.passages = s.passages;
        Ok(())
    }
}

/// Serializable dynamic state of a [`Scene`] (checkpoints).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SceneState {
    /// Scene name (checked on restore).
    pub name: String,
    /// Steps taken.
    pub step: u64,
    /// The coupler's state (fluid, bodies by name, bond populations).
    pub coupler: CouplerState,
    /// The per-body log so far.
    #[serde(default)]
    pub body_log: Vec<BodySample>,
    /// The passage probes (their passages and which side each cell is on).
    #[serde(default)]
    pub passages: Vec<PassageBondFraction>,
}

/// Centres of the scene's cells \[lu\]: the `[cell]` centre, then the train behind it (upstream, `train.cells − 1`
/// more at `train.phys_spacing`).
fn cell_centres(config: &SceneConfig, units: &UnitConverter) -> Vec<Pt2> {
    let Some(c) = &config.cell else {
        return Vec::new();
    };
    let x0 = units.length_to_lattice(c.phys_center[0]);
    let y0 = units.length_to_lattice(c.phys_center[1]);
    let (n, dx) = config.train.as_ref().map_or((1, 0.0), |t| {
        let s = t.spacing(c.phys_diameter, config.channel.phys_height);
        (t.cells, units.length_to_lattice(s))
    });
    (0..n).map(|k| Pt2::new(x0 - k as f64 * dx, y0)).collect()
}

/// Abscissae \[m\] of the scene's particles: the `[particle]` one, then `train.extra_particles_x`.
fn particle_positions(config: &SceneConfig) -> Vec<f64> {
    let Some(p) = &config.particle else {
        return Vec::new();
    };
    let mut xs = vec![p.phys_x];
    if let Some(t) = &config.train {
        xs.extend_from_slice(&t.phys_extra_particles_x);
    }
    xs
}

fn integrator(config: &SceneConfig) -> IntegratorParams {
    IntegratorParams {
        dt: 1.0,
        substeps: config.ibm.structure_substeps.max(1),
        policy: StabilityPolicy::AutoSubstep {
            max_substeps: MAX_MEMBRANE_SUBSTEPS,
        },
    }
}

/// The membrane of a cell of `[cell]` centred at `center` \[lu\].
fn cell_body(
    config: &SceneConfig,
    c: &crate::config::CellConfig,
    center: Pt2,
    units: &UnitConverter,
    opts: &BuildOptions,
) -> Result<MembraneBody, CasesError> {
    let integrator = integrator(config);
    let r = units.length_to_lattice(0.5 * c.phys_diameter);
    let rest = match c.shape {
        CellShape::Circular | CellShape::Bullet => {
            membrane::shapes::circle(center, r, c.marker_spacing)
        }
        CellShape::Biconcave | CellShape::Parachute => membrane::shapes::biconcave(
            center,
            r,
            c.marker_spacing,
            membrane::BiconcaveThickness::Pozrikidis,
        ),
    }
    .map_err(|e| phys("cell shape", e))?;
    let mesh = Mesh::from_reference(rest).map_err(|e| phys("cell mesh", e))?;
    let k_s = units.membrane_stiffness_from_ca(c.ca)?;
    let mut m = Membrane::new(mesh, c.density_ratio, integrator)
        .map_err(|e| phys("cell membrane", e))?
        .with_model(
            Stretching::with_convention(k_s, StiffnessConvention::TensionModulus)
                .map_err(|e| phys("cell stretching", e))?,
        )
        .map_err(|e| phys("cell membrane", e))?;
    if c.area_penalty > 0.0 {
        m.add_model(AreaPenalty::new(c.area_penalty, P_REF).map_err(|e| phys("cell area", e))?)
            .map_err(|e| phys("cell membrane", e))?;
    }
    if c.bending_ratio > 0.0 {
        let k_b = bending_constant(c.bending_law, c.bending_ratio, k_s, m.mesh())?;
        match c.bending_law {
            crate::config::BendingLaw::Seed => {
                m.add_model(Bending::new(k_b).map_err(|e| phys("cell bending", e))?)
            }
            crate::config::BendingLaw::Exact => {
                m.add_model(membrane::ExactBending::new(k_b).map_err(|e| phys("cell bending", e))?)
            }
        }
        .map_err(|e| phys("cell membrane", e))?;
    }
    if matches!(c.shape, CellShape::Bullet | CellShape::Parachute) {
        let rel = opts.prerelaxed_cell.as_ref().ok_or_else(|| {
            CasesError::Inconsistent(format!(
                "cell.shape = {:?} needs a pre-relaxed shape (run through capillary_cases::run)",
                c.shape
            ))
        })?;
        if rel.len() != m.len() {
            return Err(CasesError::Inconsistent(format!(
                "pre-relaxed cell has {} vertices, the rest shape {}",
                rel.len(),
                m.len()
            )));
        }
        let x: Vec<Pt2> = rel.iter().map(|p| center + p.coords).collect();
        m.set_positions(&x)
            .map_err(|e| phys("pre-relaxed cell", e))?;
    }
    MembraneBody::new(m, config.ibm.membrane_coupling)
}

/// The particle of `[particle]` at abscissa `x` \[m\] as a body named `name`, and its bonds with the wall
/// (None for a fixed particle).
fn particle_body(
    config: &SceneConfig,
    p: &crate::config::ParticleConfig,
    x: f64,
    units: &UnitConverter,
    name: String,
) -> Result<(Body, Option<AdhesionLink>), CasesError> {
    let integrator = integrator(config);
    let c = [x, p.phys_center()[1]];
    let lift = units.length_to_lattice(p.lift(units.dx()));
    let center = Pt2::new(
        units.length_to_lattice(c[0]),
        units.length_to_lattice(c[1]) + lift,
    );
    let b = units.length_to_lattice(p.phys_base);
    let hh = units.length_to_lattice(p.phys_height());
    let part = match p.mechanics {
        ParticleMechanics::Soft => {
            let outline = match p.shape {
                ParticleShape::Rectangle => {
                    membrane::shapes::rectangle(center, b, hh, p.marker_spacing)
                }
                ParticleShape::Circle => {
                    membrane::shapes::circle(center, 0.5 * hh, p.marker_spacing)
                }
            }
            .map_err(|e| phys("particle shape", e))?;
            let mesh = Mesh::from_reference(outline).map_err(|e| phys("particle mesh", e))?;
            let k_s = units.membrane_stiffness_from_ca(p.ca)?;
            let mut m = Membrane::new(mesh, p.density_ratio, integrator)
                .map_err(|e| phys("particle membrane", e))?
                .with_model(
                    Stretching::with_convention(k_s, StiffnessConvention::TensionModulus)
                        .map_err(|e| phys("particle stretching", e))?,
                )
                .map_err(|e| phys("particle membrane", e))?;
            if p.area_penalty > 0.0 {
                m.add_model(
                    AreaPenalty::new(p.area_penalty, P_REF)
                        .map_err(|e| phys("particle area", e))?,
                )
                .map_err(|e| phys("particle membrane", e))?;
            }
            if p.bending_size_ratio > 0.0 {
                let ratio = p.bending_ratio_lattice(units);
                let k_b = bending_constant(p.bending_law, ratio, k_s, m.mesh())?;
                match p.bending_law {
                    crate::config::BendingLaw::Seed => {
                        m.add_model(Bending::new(k_b).map_err(|e| phys("particle bending", e))?)
                    }
                    crate::config::BendingLaw::Exact => m.add_model(
                        membrane::ExactBending::new(k_b)
                            .map_err(|e| phys("particle bending", e))?,
                    ),
                }
                .map_err(|e| phys("particle membrane", e))?;
            }
            Body::membrane(
                name,
                BodyRole::Particle,
                MembraneBody::new(m, config.ibm.membrane_coupling)?,
                WallContact::Floor,
            )
        }
        ParticleMechanics::Rigid | ParticleMechanics::Fixed => {
            let shape = match p.shape {
                ParticleShape::Rectangle => Shape2::rectangle(b, hh),
                ParticleShape::Circle => Shape2::disk(0.5 * hh),
            }
            .map_err(|e| phys("particle shape", e))?;
            let kind = if p.mechanics == ParticleMechanics::Fixed {
                BodyKind::Fixed
            } else {
                BodyKind::Free
            };
            let body = RigidBody2::builder(shape)
                .density(p.density_ratio)
                .centroid(center)
                .spacing(p.marker_spacing)
                .kind(kind)
                .build()
                .map_err(|e| phys("rigid particle", e))?;
            Body::rigid(
                name,
                BodyRole::Particle,
                body,
                config.ibm.load_method,
                WallContact::Floor,
            )
        }
    };
    let mut adhesion = None;
    if p.mechanics != ParticleMechanics::Fixed {
        let a = config.adhesion_or_default();
        // ligand candidates: elements facing the wall (outward normal pointing down)
        let v = part.vertices();
        let n = v.len();
        let faces_wall = |l: usize| {
            let t = v[(l + 1) % n] - v[l];
            let len = t.norm();
            len > 0.0 && -t.x / len < -0.5
        };
        // the wall-facing path in chain order, from the candidate whose predecessor is not one (a path that
        // wraps past vertex 0 stays in one piece)
        let first = (0..n)
            .find(|&l| faces_wall(l) && !faces_wall((l + n - 1) % n))
            .unwrap_or(0);
        let candidates: Vec<usize> = (0..n)
            .map(|k| (first + k) % n)
            .filter(|&l| faces_wall(l))
            .collect();
        adhesion = Some(AdhesionLink::new(
            &a,
            units,
            candidates,
            v,
            config.run.seed,
            lift,
        )?);
    }
    Ok((part, adhesion))
}
