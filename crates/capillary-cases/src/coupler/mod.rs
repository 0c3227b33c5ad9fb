//! The coupler: one fluid, any number of bodies (membranes and rigid bodies, each with its own coupling), wall
//! bonds per body, contact between every pair of bodies that come within the contact range (found by a
//! bounding-box neighbour search, not by naming them), and the one documented step order.
//!
//! # The coupled step (the recipe)
//!
//! [`Coupler::step`] is the reference implementation of the step every scene of the workspace takes, and the
//! recipe for users who couple the physics crates themselves:
//!
//! 1. **`forces`** — Lagrangian forces on every body from the current fluid fields (ρ, u of the previous step):
//!    normal-probe hydrodynamic loads where the body asks for them (rigid bodies, membranes with the study's direct
//!    forcing; docs/model.md §5.6), wall contact ([`WallContact`]), body–body contact for every pair within the
//!    contact range, bond forces (§6.4). Explicitly coupled membranes turn their total vertex force into marker
//!    force densities `½(F_l + F_{l+1})/ds_l` (their external-force buffers are consumed: zero afterwards).
//! 2. **`advance`** — bodies move: explicit membranes with the adjoint velocity of their markers, direct-forcing
//!    membranes by `x + uΔt + ½F/m Δt²` (§6.2), rigid bodies integrate (§6.3; their load accumulators are cleared)
//!    and a free rigid body on its floor is held by the non-penetration constraint. Rigid bodies' new velocities
//!    are the desired marker velocities `U^d`.
//! 3. **`clear_force`** — the Eulerian force field is reset once: to zero, or to the uniform drive `G` of a
//!    periodic channel. With the fields of the previous step fresh, u moves with it to the unforced `u*` of the
//!    current populations, `u* = u + (G − F)/(2ρ)` where the force changes
//!    ([`lbm_core::Solver::reset_body_force_shifting_velocity`]); otherwise (the first step) the moments are
//!    recomputed in stage 4. One pass over the populations per step for the moments, not two.
//! 4. **`ibm`** — one [`ibm_mls::Ibm::couple`] over all bodies from `u*`: membrane forces spread, direct forcing
//!    at the velocity markers (γ = 2 half-shift under Guo forcing), the result added into the force field. Its
//!    stencils are kept: the next step's advection of explicit membranes interpolates with them.
//! 5. **`fluid`** — collide and stream with the Guo source and the boundaries, then the macroscopic fields
//!    (force-shifted velocity): fresh after every step in every scene, for the next step's loads and for output.
//! 6. **`kinetics`** — stochastic bond formation and rupture at the new positions (seeded counter-based RNG).
//! 7. **`probes`** — finiteness of the bodies and the fluid.
//!
//! Each stage has a postcondition that [`Coupler::set_verify`] checks every step (force field equal to the drive
//! after `clear_force`; marker forces consumed after `forces`; rigid loads cleared after `advance`; fields equal to
//! the macroscopic moments of the populations after `fluid`; every bond population updated at this step after
//! `kinetics`), so skipping or reordering a stage is caught by `tests/step_order.rs`.

pub mod body;
pub mod probe;

pub use body::{Body, BodyRole, Mechanics, WallContact};
pub use probe::{BondFraction, CentroidDistance, PerimeterChange, Probe};

use crate::config::LoadMethod;
use crate::coupling::adhesion::AdhesionLink;
use crate::coupling::contact::Contact;
use crate::coupling::fluid::Fluid;
use crate::coupling::grid::grid_shape;
use crate::coupling::kernel::SceneKernel;
use crate::coupling::membrane::{MembraneCoupling, MembraneVelocity};
use crate::coupling::team::TeamRunner;
use crate::error::CasesError;
use body::is_direct;
use ibm_mls::{GridForceMut, GridView, Ibm, ProbeIntegration, ProbeParams, Pt2, Vec2};
use rigid_body::RigidBody2;
use std::sync::Arc;

/// Names of the stages of [`Coupler::step`], in order.
pub const STAGES: [&str; 7] = [
    "forces",
    "advance",
    "clear_force",
    "ibm",
    "fluid",
    "kinetics",
    "probes",
];

pub use crate::resolved::P_REF;

/// Settings of the coupling that are not a body's or the fluid's own (resolved once, at build).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct CouplingSettings {
    /// Distance of the normal probes from the element centroid \[lu\] (`ibm.probe_distance`, docs/model.md §5.6).
    pub probe_distance: f64,
    /// Dynamic viscosity μ = ρν \[lu\] (ρ₀ = 1) used by the probe loads.
    pub mu: f64,
    /// Reference pressure subtracted by the probe loads \[lu\] ([`P_REF`]).
    pub p_ref: f64,
    /// Sub-steps of the explicit membrane advection (`ibm.structure_substeps`).
    pub structure_substeps: usize,
    /// Where explicit membranes sample the velocity that moves them (`ibm.membrane_velocity`).
    pub membrane_velocity: MembraneVelocity,
    /// How the probe samples become element loads: the study's element rule (default) or the probe-contour
    /// control-surface balance ([`ibm_mls::ProbeIntegration`]; docs/accuracy-cost.md measures both).
    pub probe_integration: ProbeIntegration,
}

impl CouplingSettings {
    /// The defaults of the study's scenes for a fluid of kinematic viscosity `nu` \[lu\]: probes at 1.2Δx,
    /// one advection sub-step, the adjoint membrane velocity.
    pub fn new(nu: f64) -> Self {
        Self {
            probe_distance: 1.2,
            mu: nu,
            p_ref: P_REF,
            structure_substeps: 1,
            membrane_velocity: MembraneVelocity::Adjoint,
            probe_integration: ProbeIntegration::Element,
        }
    }

    /// The probe parameters of these settings (distance, μ, p_ref, integration rule).
    pub fn probe_params(&self) -> ProbeParams {
        ProbeParams {
            distance: self.probe_distance,
            mu: self.mu,
            p_ref: self.p_ref,
            integration: self.probe_integration,
        }
    }
}

/// Bonds between one body and the receptor-coated lower wall.
#[derive(Debug)]
pub struct BondSet {
    /// Index of the body in the coupler.
    pub body: usize,
    /// The population, its substrate and `N_L,0`.
    pub link: AdhesionLink,
}

/// Diagnostics of one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    /// Step just completed (1-based count of steps taken).
    pub step: u64,
    /// Max slip `|U − U^d|` at the velocity markers after forcing \[lu\] (0 without bodies).
    pub max_slip: f64,
    /// Largest number of membrane sub-steps used by a direct-forcing membrane (0 without one).
    pub membrane_substeps: usize,
}

/// The coupled system (lattice units inside). Built by [`crate::builder::ChannelBuilder`] (or [`Coupler::new`]);
/// the build resolves every setting, and [`Coupler::step`] reads nothing else.
pub struct Coupler {
    fluid: Fluid,
    drive: Option<Vec2>,
    ibm: Option<Ibm<SceneKernel>>,
    kernel: SceneKernel,
    bodies: Vec<Body>,
    bonds: Vec<BondSet>,
    contact: Option<Contact>,
    settings: CouplingSettings,
    /// Contact pairs `(i, j, s)`: body j's periodic image shifted by `s` \[lu\] along x is within range of i.
    pairs: Vec<(usize, usize, f64)>,
    buf_a: Vec<Vec2>,
    buf_b: Vec<Vec2>,
    /// Body j's vertices shifted to its periodic image (a pair across the seam of a periodic channel).
    image: Vec<Pt2>,
    /// ρ and u are the moments of the current populations under the current force (set by every step's last
    /// stage; false after the build and after outside access to the fluid), so the next force reset can shift u
    /// instead of recomputing it.
    fields_fresh: bool,
    step: u64,
    stage_log: Option<Vec<&'static str>>,
    force_clears: u64,
    verify: bool,
    check_rho: Vec<f64>,
    check_u: Vec<Vec2>,
    profile: Option<([f64; 7], usize, std::time::Instant)>,
}

impl std::fmt::Debug for Coupler {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Coupler")
            .field("lattice", &self.fluid.lattice())
            .field("step", &self.step)
            .field(
                "bodies",
                &self.bodies.iter().map(Body::name).collect::<Vec<_>>(),
            )
            .field("bonds", &self.bonds.len())
            .field("drive", &self.drive)
            .finish()
    }
}

/// Checks that body names are unique and non-empty, and bonds refer to existing bodies.
fn check_bodies(bodies: &[Body], bonds: &[BondSet]) -> Result<(), CasesError> {
    for (i, b) in bodies.iter().enumerate() {
        if b.name().is_empty() {
            return Err(CasesError::Inconsistent(format!(
                "body {i} has an empty name"
            )));
        }
        if bodies[..i].iter().any(|o| o.name() == b.name()) {
            return Err(CasesError::Inconsistent(format!(
                "two bodies are named `{}`",
                b.name()
            )));
        }
    }
    for s in bonds {
        if s.body >= bodies.len() {
            return Err(CasesError::Inconsistent(format!(
                "bonds of body {} but the coupler has {} bodies",
                s.body,
                bodies.len()
            )));
        }
    }
    Ok(())
}

impl Coupler {
    /// Assembles a coupler. `ibm` is required when there are bodies (and unused without); `contact` is the
    /// contact model for bodies and walls (None: no contact at all); `drive` a uniform body force density
    /// \[lu\] re-applied every step (a periodic channel).
    ///
    /// # Errors
    /// [`CasesError::Inconsistent`] for bodies without an IBM, duplicate body names or bonds of a missing body.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        mut fluid: Fluid,
        drive: Option<Vec2>,
        ibm: Option<Ibm<SceneKernel>>,
        kernel: SceneKernel,
        bodies: Vec<Body>,
        bonds: Vec<BondSet>,
        contact: Option<Contact>,
        settings: CouplingSettings,
    ) -> Result<Self, CasesError> {
        check_bodies(&bodies, &bonds)?;
        if !bodies.is_empty() && ibm.is_none() {
            return Err(CasesError::Inconsistent(
                "a coupler with bodies needs an immersed boundary".into(),
            ));
        }
        if let Some(g) = drive {
            fluid.body_force_mut().iter_mut().for_each(|f| *f = g);
        }
        fluid.compute_macroscopic();
        // scratch sized once for every pair and the largest body, so no later step grows it
        let n = bodies.len();
        let largest = bodies.iter().map(|b| b.vertices().len()).max().unwrap_or(0);
        let mut ibm = ibm;
        if let (Some(ibm), Some(team)) = (&mut ibm, fluid.team()) {
            ibm.set_runner(Some(Arc::new(TeamRunner(Arc::clone(team)))));
        }
        Ok(Self {
            fluid,
            drive,
            ibm: if bodies.is_empty() { None } else { ibm },
            kernel,
            bodies,
            bonds,
            contact,
            settings,
            pairs: Vec::with_capacity(n * n.saturating_sub(1) / 2),
            buf_a: Vec::with_capacity(largest),
            buf_b: Vec::with_capacity(largest),
            image: Vec::with_capacity(largest),
            fields_fresh: false,
            step: 0,
            stage_log: None,
            force_clears: 0,
            verify: false,
            check_rho: Vec::new(),
            check_u: Vec::new(),
            profile: None,
        })
    }

    /// The fluid.
    pub fn fluid(&self) -> &Fluid {
        &self.fluid
    }

    /// The fluid, mutable (to change a boundary or the threads between steps). The next step then recomputes
    /// the moments before the immersed boundary instead of shifting the fresh ones.
    pub fn fluid_mut(&mut self) -> &mut Fluid {
        self.fields_fresh = false;
        &mut self.fluid
    }

    /// Runs the coupled step's parallel loops on `team` (None: one thread): the fluid's rows
    /// ([`lbm_core::Solver::with_team`]) and the immersed boundary's coupling pass — stencil build, density
    /// snapshot, post-force velocities by markers, spreading by rows ([`ibm_mls::Ibm::set_runner`]).
    /// Results are bitwise those of one thread, also when the team changes between steps (the fields stay fresh).
    pub fn set_team(&mut self, team: Option<Arc<lbm_core::Team>>) {
        if let Some(ibm) = &mut self.ibm {
            ibm.set_runner(
                team.as_ref()
                    .map(|t| Arc::new(TeamRunner(Arc::clone(t))) as Arc<dyn ibm_mls::PartRunner>),
            );
        }
        self.fluid.set_team(team);
    }

    /// The bodies, in the order they were added.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The bodies, mutable (e.g. to set a pre-relaxed shape before the first step).
    pub fn bodies_mut(&mut self) -> &mut [Body] {
        &mut self.bodies
    }

    /// The body named `name`.
    pub fn body(&self, name: &str) -> Option<&Body> {
        self.bodies.iter().find(|b| b.name() == name)
    }

    /// Index of the body named `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name() == name)
    }

    /// The bond sets (one per adhering body).
    pub fn bonds(&self) -> &[BondSet] {
        &self.bonds
    }

    /// The bond set of body `index`.
    pub fn bonds_of(&self, index: usize) -> Option<&AdhesionLink> {
        self.bonds.iter().find(|s| s.body == index).map(|s| &s.link)
    }

    /// The bond set of body `index`, mutable.
    pub fn bonds_of_mut(&mut self, index: usize) -> Option<&mut AdhesionLink> {
        self.bonds
            .iter_mut()
            .find(|s| s.body == index)
            .map(|s| &mut s.link)
    }

    /// Removes the bonds of body `index` (a body that no longer adheres); returns them.
    pub fn remove_bonds_of(&mut self, index: usize) -> Option<AdhesionLink> {
        let k = self.bonds.iter().position(|s| s.body == index)?;
        Some(self.bonds.remove(k).link)
    }

    /// Hydrodynamic load `(F, T)` on body `index` by the normal probes (docs/model.md §5.6, study eqs. 14–15) from
    /// the **current** fluid fields, with the coupler's kernel and settings (probe distance, μ, p_ref): elements of
    /// the body's vertex chain, `F = Σ_l F_l` \[lu force per unit depth, on the body\], `T = Σ_l (X_l − c) × F_l`
    /// about the body's centroid `c` (a rigid body's centroid, a membrane's area centroid), `X_l` the element
    /// centroids. Nothing is accumulated on the body: a read-out for fixed and free bodies alike (a fixed body takes
    /// no loads in [`Coupler::step`]). Allocates (a diagnostic, not a stage of the step).
    ///
    /// # Errors
    /// [`CasesError::Inconsistent`] for a missing body; [`CasesError::Physics`] from sampling (naming the body).
    pub fn probe_load(&self, index: usize) -> Result<(Vec2, f64), CasesError> {
        self.probe_load_with(index, &self.settings.probe_params())
    }

    /// [`Coupler::probe_load`] with other probe parameters (distance, μ, p_ref, integration rule; e.g. a second
    /// probe distance, or the probe-contour rule beside the study's element rule): the torque acts at the element
    /// centroids (element rule) or the probe points (probe contour). Allocates.
    ///
    /// # Errors
    /// As [`Coupler::probe_load`], and for a probe contour of non-positive length.
    pub fn probe_load_with(
        &self,
        index: usize,
        params: &ProbeParams,
    ) -> Result<(Vec2, f64), CasesError> {
        let b = self.bodies.get(index).ok_or_else(|| {
            CasesError::Inconsistent(format!(
                "probe load of body {index} but the coupler has {} bodies",
                self.bodies.len()
            ))
        })?;
        let centre = match b.as_rigid() {
            Some(r) => r.centroid(),
            None => crate::observables::centroid(b.vertices()),
        };
        let elements = ibm_mls::chain_elements(b.vertices())
            .map_err(|e| CasesError::physics("probe elements", e).in_body(b.name()))?;
        let grid = GridView {
            shape: grid_shape(&self.fluid.lattice()),
            rho: self.fluid.density(),
            u: self.fluid.velocity(),
        };
        let mut loads = vec![Vec2::zeros(); elements.len()];
        crate::coupling::grid::probe_loads_clamped(
            &self.kernel,
            &grid,
            &elements,
            params,
            &mut loads,
        )
        .map_err(|e| e.in_body(b.name()))?;
        let points: Vec<Pt2> = elements
            .iter()
            .map(|e| ibm_mls::probe_load_point(e, params))
            .collect();
        Ok(ibm_mls::total_force_and_torque(&points, &loads, centre))
    }

    /// Sum `(F, T)` of the direct-forcing reactions of the last forcing pass on rigid body `index` (the force **on
    /// the body** per marker, `−c_l F_l` of [`ibm_mls::Ibm::couple`]; torque about its centroid, arms to the marker
    /// positions), \[lu\]. `None` for a membrane or a missing body; zero before the first step. This is the bare
    /// reaction: for a free body it lacks the rate of change of the enclosed fluid momentum (see
    /// [`rigid_body::InternalFluid`]); for a fixed body it is its steady hydrodynamic load.
    pub fn reaction_load(&self, index: usize) -> Option<(Vec2, f64)> {
        match self.bodies.get(index)?.mechanics() {
            Mechanics::Rigid { body, scratch, .. } => {
                if scratch.reactions.is_empty() {
                    return Some((Vec2::zeros(), 0.0));
                }
                Some(ibm_mls::total_force_and_torque(
                    body.marker_positions(),
                    &scratch.reactions,
                    body.centroid(),
                ))
            }
            Mechanics::Membrane(_) => None,
        }
    }

    /// The immersed boundary (None without bodies).
    pub fn ibm(&self) -> Option<&Ibm<SceneKernel>> {
        self.ibm.as_ref()
    }

    /// The contact model (None: no contact).
    pub fn contact(&self) -> Option<&Contact> {
        self.contact.as_ref()
    }

    /// The uniform drive `G` \[lu\] (periodic channels), if any.
    pub fn drive(&self) -> Option<Vec2> {
        self.drive
    }

    /// The coupling settings.
    pub fn settings(&self) -> &CouplingSettings {
        &self.settings
    }

    /// The interpolation kernel shared by the IBM, the probes and the membrane advection.
    pub fn kernel(&self) -> &SceneKernel {
        &self.kernel
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// Number of times the Eulerian force field was reset.
    pub fn force_clears(&self) -> u64 {
        self.force_clears
    }

    /// Starts (or stops) recording stage names; returns the previous log.
    pub fn record_stages(&mut self, on: bool) -> Option<Vec<&'static str>> {
        std::mem::replace(
            &mut self.stage_log,
            if on { Some(Vec::new()) } else { None },
        )
    }

    /// Recorded stage names.
    pub fn stage_log(&self) -> &[&'static str] {
        self.stage_log.as_deref().unwrap_or(&[])
    }

    /// Turns the per-stage postcondition checks on or off (see the module doc; off by default: they cost one
    /// extra pass over the fluid fields per step). A failed check is [`CasesError::StageContract`].
    pub fn set_verify(&mut self, on: bool) {
        self.verify = on;
    }

    /// Turns per-stage wall-clock timing on (`--profile`).
    pub fn enable_profile(&mut self) {
        self.profile = Some(([0.0; 7], usize::MAX, std::time::Instant::now()));
    }

    /// Accumulated wall-clock seconds per stage (None unless profiling is on).
    pub fn profile(&self) -> Option<[(&'static str, f64); 7]> {
        self.profile
            .as_ref()
            .map(|(t, _, _)| std::array::from_fn(|k| (STAGES[k], t[k])))
    }

    fn mark(&mut self, stage: usize) {
        if let Some(log) = &mut self.stage_log {
            log.push(STAGES[stage]);
        }
        if let Some((t, last, since)) = &mut self.profile {
            let now = std::time::Instant::now();
            if *last < 7 {
                t[*last] += (now - *since).as_secs_f64();
            }
            *last = stage;
            *since = now;
        }
    }

    fn contract(&self, stage: usize, what: String) -> CasesError {
        CasesError::StageContract {
            stage: STAGES[stage],
            step: self.step + 1,
            what,
        }
    }

    /// One coupled step, in the order of the module doc (the contract; `tests/step_order.rs` pins it).
    ///
    /// # Errors
    /// [`CasesError::Physics`] from a physics crate (naming the body), [`CasesError::NonFinite`] naming the stage,
    /// [`CasesError::StageContract`] with verification on.
    pub fn step(&mut self) -> Result<StepReport, CasesError> {
        let shape = grid_shape(&self.fluid.lattice());
        let mut report = StepReport::default();
        // 1. forces
        self.mark(0);
        self.loads(shape)?;
        self.contact_forces()?;
        self.bond_forces()?;
        for b in &mut self.bodies {
            let r = match b.mechanics_mut() {
                Mechanics::Membrane(m) if m.coupling == MembraneCoupling::ExplicitForce => {
                    m.collect_forces()
                }
                _ => Ok(()),
            };
            // the body's name is copied only on error: nothing is allocated per step
            r.map_err(|e| e.in_body(b.name()))?;
        }
        if self.verify {
            self.verify_forces_consumed()?;
        }
        // 2. advance
        self.mark(1);
        report.membrane_substeps = self.advance(shape)?;
        if self.verify {
            self.verify_loads_cleared()?;
        }
        // 3. reset the force field once (to the drive); with fresh fields the velocity moves with it to the
        // unforced u* the immersed boundary starts from, without a second pass over the populations
        self.mark(2);
        let unshifted = self.ibm.is_some() && self.fields_fresh;
        if self.ibm.is_some() || self.drive.is_some() {
            let g = self.drive.unwrap_or_else(Vec2::zeros);
            if unshifted {
                self.fluid.reset_body_force_shifting_velocity(g);
            } else {
                self.fluid.clear_body_force();
                if self.drive.is_some() {
                    self.fluid.body_force_mut().iter_mut().for_each(|f| *f = g);
                }
            }
            self.force_clears += 1;
        }
        if self.verify {
            let g = self.drive.unwrap_or_else(Vec2::zeros);
            if let Some(k) = self.fluid.body_force().iter().position(|f| *f != g) {
                return Err(self.contract(
                    2,
                    format!(
                        "force density at node {k} is {:?}, expected the drive {g:?}",
                        self.fluid.body_force()[k]
                    ),
                ));
            }
        }
        // 4. immersed boundary
        self.mark(3);
        if let Some(ibm) = &mut self.ibm {
            if !unshifted {
                self.fluid.compute_macroscopic();
            }
            let (rho, u, force) = self.fluid.coupling_fields();
            let grid = GridView { shape, rho, u };
            let mut fm = GridForceMut { shape, force };
            let rep = ibm
                .couple(&mut self.bodies, &grid, &mut fm)
                .map_err(|e| CasesError::physics("ibm", e))?;
            report.max_slip = rep.max_slip;
        }
        // 5. fluid
        self.mark(4);
        self.fluid
            .step()
            .map_err(|e| CasesError::physics("fluid", e))?;
        self.fluid.compute_macroscopic();
        self.fields_fresh = true;
        if self.verify {
            self.verify_fields_fresh()?;
        }
        self.step += 1;
        // 6. kinetics
        self.mark(5);
        for s in &mut self.bonds {
            let b = &self.bodies[s.body];
            s.link
                .update(self.step, b.vertices())
                .map_err(|e| e.in_body(b.name()))?;
        }
        if self.verify
            && let Some(s) = self
                .bonds
                .iter()
                .find(|s| s.link.population.last_step() != Some(self.step))
        {
            return Err(CasesError::StageContract {
                stage: STAGES[5],
                step: self.step,
                what: format!(
                    "bonds of `{}` last updated at step {:?}",
                    self.bodies[s.body].name(),
                    s.link.population.last_step()
                ),
            });
        }
        // 7. probes
        self.mark(6);
        self.check_finite()?;
        if let Some((t, last, since)) = &mut self.profile {
            if *last < 7 {
                t[*last] += since.elapsed().as_secs_f64();
            }
            *last = usize::MAX;
        }
        report.step = self.step;
        Ok(report)
    }

    /// Stage 1a: hydrodynamic loads on the bodies that take them.
    fn loads(&mut self, shape: ibm_mls::GridShape) -> Result<(), CasesError> {
        let grid = GridView {
            shape,
            rho: self.fluid.density(),
            u: self.fluid.velocity(),
        };
        let k = &self.kernel;
        let probe_params = self.settings.probe_params();
        for b in &mut self.bodies {
            let free = b.is_free();
            let r = match b.mechanics_mut() {
                Mechanics::Membrane(m) if is_direct(m) => m
                    .accumulate_probe_loads(k, &grid, &probe_params)
                    .map(|_| ()),
                Mechanics::Rigid {
                    body,
                    scratch,
                    loads,
                } if free => match loads {
                    LoadMethod::Probe => scratch
                        .accumulate_probe_loads(body, k, &grid, &probe_params)
                        .map(|_| ()),
                    LoadMethod::Reaction => scratch.accumulate_reactions(body).map(|_| ()),
                    LoadMethod::ReactionInternal => {
                        scratch.accumulate_reactions(body).and_then(|_| {
                            let (p, l) = body
                                .enclosed_fluid_momentum(
                                    shape.nx,
                                    shape.ny,
                                    [shape.periodic_x, shape.periodic_y],
                                    grid.rho,
                                    grid.u,
                                )
                                .map_err(|e| CasesError::physics("enclosed fluid momentum", e))?;
                            let (dp, dl) = scratch
                                .internal
                                .update(p, l, 1.0)
                                .map_err(|e| CasesError::physics("enclosed fluid momentum", e))?;
                            body.add_force(dp)
                                .and_then(|()| body.add_torque(dl))
                                .map_err(|e| CasesError::physics("enclosed fluid momentum", e))
                        })
                    }
                },
                _ => Ok(()),
            };
            r.map_err(|e| e.in_body(b.name()))?;
        }
        Ok(())
    }

    /// Stage 1b: wall contact of every body, then body–body contact of every pair within range.
    fn contact_forces(&mut self) -> Result<(), CasesError> {
        let Some(contact) = &mut self.contact else {
            return Ok(());
        };
        for b in &mut self.bodies {
            let free = b.is_free();
            let wc = b.wall_contact();
            let r = match (b.mechanics_mut(), wc) {
                (_, WallContact::None) => Ok(()),
                (Mechanics::Membrane(m), WallContact::Channel) => {
                    let (x, f) = m.membrane.contact_view();
                    contact.walls(x, f)
                }
                (Mechanics::Membrane(m), WallContact::Floor) => {
                    let (x, f) = m.membrane.contact_view();
                    contact.particle_wall(x, f)
                }
                (Mechanics::Rigid { body, .. }, wc) if free => {
                    let on = match wc {
                        WallContact::Channel => true,
                        _ => contact.rigid_wall_repulsion(),
                    };
                    if on {
                        rigid_contact(&mut self.buf_a, body, |x, f| match wc {
                            WallContact::Channel => contact.walls(x, f),
                            _ => contact.particle_wall(x, f),
                        })
                    } else {
                        Ok(())
                    }
                }
                _ => Ok(()),
            };
            r.map_err(|e| e.in_body(b.name()))?;
        }
        // neighbour search: pairs whose bounding boxes come within the contact range (beyond it the hard
        // cut-off makes every vertex pair's force exactly zero); in a periodic channel also across the seam,
        // with body j's image one period away (the nearest image: bodies are shorter than half the period)
        let range = contact.range();
        let lat = self.fluid.lattice();
        let period = lat.nx as f64;
        let images: &[f64] = if lat.periodic_x {
            &[0.0, period, -period]
        } else {
            &[0.0]
        };
        self.pairs.clear();
        for i in 0..self.bodies.len() {
            let (lo_i, hi_i) = self.bodies[i].bounding_box();
            for j in i + 1..self.bodies.len() {
                let (lo_j, hi_j) = self.bodies[j].bounding_box();
                let gy = (lo_j.y - hi_i.y).max(lo_i.y - hi_j.y);
                for &s in images {
                    let gx = (lo_j.x + s - hi_i.x).max(lo_i.x - hi_j.x - s);
                    if gx.max(gy) <= range {
                        self.pairs.push((i, j, s));
                        break;
                    }
                }
            }
        }
        for &(i, j, s) in &self.pairs {
            let (head, tail) = self.bodies.split_at_mut(j);
            let (a, b) = (&mut head[i], &mut tail[0]);
            let (fa, fb) = (a.is_free(), b.is_free());
            // body j's vertices, shifted to the image within range when the pair is across the seam
            let image = &mut self.image;
            let r = match (a.mechanics_mut(), b.mechanics_mut()) {
                (Mechanics::Membrane(ma), Mechanics::Membrane(mb)) => {
                    let (x, f) = ma.membrane.contact_view();
                    let (y, g) = mb.membrane.contact_view();
                    let y = periodic_image(y, s, image);
                    contact.between(x, f, y, g)
                }
                (Mechanics::Membrane(ma), Mechanics::Rigid { body, .. }) => {
                    let (x, f) = ma.membrane.contact_view();
                    let y = body.vertex_positions();
                    reset(&mut self.buf_b, y.len());
                    let y = periodic_image(y, s, image);
                    contact
                        .between(x, f, y, &mut self.buf_b)
                        .and_then(|()| accumulate_if(fb, body, &self.buf_b))
                }
                (Mechanics::Rigid { body, .. }, Mechanics::Membrane(mb)) => {
                    let x = body.vertex_positions();
                    reset(&mut self.buf_a, x.len());
                    let (y, g) = mb.membrane.contact_view();
                    let y = periodic_image(y, s, image);
                    contact
                        .between(x, &mut self.buf_a, y, g)
                        .and_then(|()| accumulate_if(fa, body, &self.buf_a))
                }
                (Mechanics::Rigid { body: ba, .. }, Mechanics::Rigid { body: bb, .. }) => {
                    reset(&mut self.buf_a, ba.vertex_positions().len());
                    reset(&mut self.buf_b, bb.vertex_positions().len());
                    let y = bb.vertex_positions();
                    let y = periodic_image(y, s, image);
                    contact
                        .between(ba.vertex_positions(), &mut self.buf_a, y, &mut self.buf_b)
                        .and_then(|()| accumulate_if(fa, ba, &self.buf_a))
                        .and_then(|()| accumulate_if(fb, bb, &self.buf_b))
                }
            };
            r.map_err(|e| e.in_body(&format!("{}–{}", a.name(), b.name())))?;
        }
        Ok(())
    }

    /// Stage 1c: bond forces on the adhering bodies.
    fn bond_forces(&mut self) -> Result<(), CasesError> {
        for s in &mut self.bonds {
            let b = &mut self.bodies[s.body];
            let r = match b.mechanics_mut() {
                Mechanics::Membrane(m) => s.link.compute_forces(m.membrane.positions()).map(|f| {
                    for (e, fi) in m.membrane.external_forces_mut().iter_mut().zip(f) {
                        *e += fi;
                    }
                }),
                Mechanics::Rigid { body, .. } => s
                    .link
                    .compute_forces(body.vertex_positions())
                    .and_then(|f| {
                        body.accumulate_vertex_forces(f)
                            .map_err(|e| CasesError::physics("bond forces", e))
                    }),
            };
            r.map_err(|e| e.in_body(b.name()))?;
        }
        Ok(())
    }

    /// Stage 2: every body moves; returns the largest membrane sub-step count.
    fn advance(&mut self, shape: ibm_mls::GridShape) -> Result<usize, CasesError> {
        let grid = GridView {
            shape,
            rho: self.fluid.density(),
            u: self.fluid.velocity(),
        };
        let (k, s) = (&self.kernel, &self.settings);
        let mut substeps = 0;
        for (index, b) in self.bodies.iter_mut().enumerate() {
            let wc = b.wall_contact();
            let cached = self.ibm.as_ref().map(|ibm| (ibm, index));
            let r = match b.mechanics_mut() {
                Mechanics::Membrane(m) => match m.coupling {
                    MembraneCoupling::ExplicitForce => {
                        m.advect(k, &grid, s.structure_substeps, s.membrane_velocity, cached)
                    }
                    _ => m.advance(k, &grid).map(|rep| {
                        substeps = substeps.max(rep.substeps);
                    }),
                },
                Mechanics::Rigid { body, .. } => body
                    .integrate(1.0)
                    .map_err(|e| CasesError::physics("rigid step", e))
                    .and_then(|_| match (&self.contact, wc) {
                        (Some(c), WallContact::Floor) => c.constrain_rigid(body).map(|_| ()),
                        _ => Ok(()),
                    }),
            };
            r.map_err(|e| e.in_body(b.name()))?;
        }
        // periodic channel: an explicit membrane whose centroid crossed the seam moves by one period, so that
        // bounding boxes (contact pairs) and outputs stay in [0, L)
        let lat = self.fluid.lattice();
        if lat.periodic_x {
            let lx = lat.nx as f64;
            for b in &mut self.bodies {
                let r = match b.mechanics_mut() {
                    Mechanics::Membrane(m) if m.coupling == MembraneCoupling::ExplicitForce => {
                        let cx = crate::observables::centroid(m.vertices()).x;
                        let shift = if cx >= lx {
                            -lx
                        } else if cx < 0.0 {
                            lx
                        } else {
                            0.0
                        };
                        if shift != 0.0 {
                            m.translate(Vec2::new(shift, 0.0))
                        } else {
                            Ok(())
                        }
                    }
                    _ => Ok(()),
                };
                r.map_err(|e| e.in_body(b.name()))?;
            }
        }
        Ok(substeps)
    }

    fn verify_forces_consumed(&self) -> Result<(), CasesError> {
        for b in &self.bodies {
            if let Some(m) = b.as_membrane()
                && m.coupling == MembraneCoupling::ExplicitForce
                && let Some(v) = m
                    .membrane
                    .external_forces()
                    .iter()
                    .position(|f| *f != Vec2::zeros())
            {
                return Err(self.contract(
                    0,
                    format!(
                        "external force on vertex {v} of `{}` not consumed into marker forces",
                        b.name()
                    ),
                ));
            }
        }
        Ok(())
    }

    fn verify_loads_cleared(&self) -> Result<(), CasesError> {
        for b in &self.bodies {
            if let Some(r) = b.as_rigid()
                && (r.force() != Vec2::zeros() || r.torque() != 0.0)
            {
                return Err(self.contract(
                    1,
                    format!(
                        "loads of `{}` not cleared after integration: F = {:?}, T = {}",
                        b.name(),
                        r.force(),
                        r.torque()
                    ),
                ));
            }
        }
        Ok(())
    }

    fn verify_fields_fresh(&mut self) -> Result<(), CasesError> {
        self.check_rho.clear();
        self.check_rho.extend_from_slice(self.fluid.density());
        self.check_u.clear();
        self.check_u.extend_from_slice(self.fluid.velocity());
        self.fluid.compute_macroscopic();
        let stale = self
            .check_rho
            .iter()
            .zip(self.fluid.density())
            .position(|(a, b)| a.to_bits() != b.to_bits())
            .or_else(|| {
                self.check_u
                    .iter()
                    .zip(self.fluid.velocity())
                    .position(|(a, b)| a != b)
            });
        match stale {
            Some(k) => Err(self.contract(
                4,
                format!("ρ/u at node {k} are not the moments of the streamed populations"),
            )),
            None => Ok(()),
        }
    }

    fn check_finite(&self) -> Result<(), CasesError> {
        let bad = |x: &[Pt2]| x.iter().any(|p| !(p.x.is_finite() && p.y.is_finite()));
        for b in &self.bodies {
            if bad(b.vertices()) {
                return Err(CasesError::NonFinite {
                    stage: "advance",
                    step: self.step,
                }
                .in_body(b.name()));
            }
        }
        // fluid: a sample of the density field (the solver's own check runs every DEFAULT_CHECK_INTERVAL steps)
        if self
            .fluid
            .density()
            .iter()
            .step_by(7)
            .any(|r| !r.is_finite())
        {
            return Err(CasesError::NonFinite {
                stage: "fluid",
                step: self.step,
            });
        }
        Ok(())
    }

    /// Complete dynamic state for a checkpoint.
    pub fn state(&self) -> CouplerState {
        CouplerState {
            step: self.step,
            fluid: self.fluid.state(),
            bodies: self
                .bodies
                .iter()
                .map(|b| BodyState {
                    name: b.name().to_owned(),
                    mechanics: match b.mechanics() {
                        Mechanics::Membrane(m) => MechanicsState::Membrane(
                            // Membrane serialises plain data; to_value cannot fail for it
                            serde_json::to_value(&m.membrane).unwrap_or(serde_json::Value::Null),
                        ),
                        Mechanics::Rigid { body, scratch, .. } => MechanicsState::Rigid {
                            body: body.clone(),
                            reactions: scratch.reactions.clone(),
                            internal: scratch.internal.previous(),
                        },
                    },
                })
                .collect(),
            bonds: self
                .bonds
                .iter()
                .map(|s| (s.body, s.link.population.state().clone()))
                .collect(),
        }
    }

    /// Restores a state taken with [`Coupler::state`] from a coupler built the same way; the continuation is
    /// bitwise identical to the uninterrupted run.
    ///
    /// # Errors
    /// [`CasesError::Inconsistent`] if the state does not match the bodies; [`CasesError::Physics`].
    pub fn restore(&mut self, s: CouplerState) -> Result<(), CasesError> {
        if s.bodies.len() != self.bodies.len() || s.bonds.len() != self.bonds.len() {
            return Err(CasesError::Inconsistent(format!(
                "checkpoint has {} bodies and {} bond sets, the scene {} and {}",
                s.bodies.len(),
                s.bonds.len(),
                self.bodies.len(),
                self.bonds.len()
            )));
        }
        self.fluid
            .restore_state(s.fluid)
            .map_err(|e| CasesError::physics("restore fluid", e))?;
        // a checkpoint after a step holds that step's fresh moments (as an uninterrupted run has them)
        self.fields_fresh = s.step > 0;
        for (b, st) in self.bodies.iter_mut().zip(s.bodies) {
            if st.name != b.name() {
                return Err(CasesError::Inconsistent(format!(
                    "checkpoint body `{}` where the scene has `{}`",
                    st.name,
                    b.name()
                )));
            }
            let name = b.name().to_owned();
            match (b.mechanics_mut(), st.mechanics) {
                (Mechanics::Membrane(m), MechanicsState::Membrane(v)) => {
                    m.membrane = serde_json::from_value(v)
                        .map_err(|e| CasesError::physics("restore membrane", e).in_body(&name))?;
                    m.refresh_markers().map_err(|e| e.in_body(&name))?;
                }
                (
                    Mechanics::Rigid { body, scratch, .. },
                    MechanicsState::Rigid {
                        body: r,
                        reactions,
                        internal,
                    },
                ) => {
                    *body = r;
                    scratch.reactions = reactions;
                    scratch.internal = match internal {
                        Some((p, l)) => {
                            rigid_body::InternalMomentumRate::seeded(p, l).map_err(|e| {
                                CasesError::physics("restore rigid body", e).in_body(&name)
                            })?
                        }
                        None => rigid_body::InternalMomentumRate::new(),
                    };
                }
                _ => {
                    return Err(CasesError::Inconsistent(format!(
                        "checkpoint and scene differ in the mechanics of `{name}`"
                    )));
                }
            }
        }
        for (set, (body, st)) in self.bonds.iter_mut().zip(s.bonds) {
            if set.body != body {
                return Err(CasesError::Inconsistent(
                    "checkpoint and scene differ in which bodies adhere".into(),
                ));
            }
            set.link
                .population
                .restore(st)
                .map_err(|e| CasesError::physics("restore bonds", e))?;
        }
        self.step = s.step;
        Ok(())
    }
}

/// `y` itself, or (for a pair across the seam of a periodic channel, `shift ≠ 0`) `y` moved by `shift` along x into
/// `buf` (allocation-free once `buf` has grown to the largest body).
fn periodic_image<'a>(y: &'a [Pt2], shift: f64, buf: &'a mut Vec<Pt2>) -> &'a [Pt2] {
    if shift == 0.0 {
        return y;
    }
    buf.clear();
    buf.extend(y.iter().map(|p| Pt2::new(p.x + shift, p.y)));
    buf
}

fn reset(buf: &mut Vec<Vec2>, n: usize) {
    buf.clear();
    buf.resize(n, Vec2::zeros());
}

/// Contact forces on a rigid body's vertices through a scratch buffer, added to its loads.
fn rigid_contact(
    buf: &mut Vec<Vec2>,
    body: &mut RigidBody2,
    f: impl FnOnce(&[Pt2], &mut [Vec2]) -> Result<(), CasesError>,
) -> Result<(), CasesError> {
    reset(buf, body.vertex_positions().len());
    f(body.vertex_positions(), buf)?;
    body.accumulate_vertex_forces(buf)
        .map_err(|e| CasesError::physics("contact", e))
}

fn accumulate_if(free: bool, body: &mut RigidBody2, f: &[Vec2]) -> Result<(), CasesError> {
    if free {
        body.accumulate_vertex_forces(f)
            .map_err(|e| CasesError::physics("contact", e))?;
    }
    Ok(())
}

/// Serializable dynamic state of one body.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct BodyState {
    /// Body name (checked on restore).
    pub name: String,
    /// Its mechanics.
    pub mechanics: MechanicsState,
}

/// Serializable mechanics of one body.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MechanicsState {
    /// A membrane in its serde form.
    Membrane(serde_json::Value),
    /// A rigid body and the direct-forcing reactions of its last step (`ibm.load_method = "reaction"`).
    Rigid {
        /// The body.
        body: Box<RigidBody2>,
        /// Reactions per marker \[lu\].
        reactions: Vec<Vec2>,
        /// The last enclosed-fluid momentum `(P, L)` measured (`ibm.load_method = "reaction_internal"`).
        #[serde(default)]
        internal: Option<(Vec2, f64)>,
    },
}

/// Serializable dynamic state of a [`Coupler`] (checkpoints).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct CouplerState {
    /// Steps taken.
    pub step: u64,
    /// Fluid populations and fields.
    pub fluid: lbm_core::SolverState,
    /// Bodies, in order.
    pub bodies: Vec<BodyState>,
    /// Bond populations by body index.
    pub bonds: Vec<(usize, adhesion_kinetics::PopulationState)>,
}
