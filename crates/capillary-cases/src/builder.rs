//! Scenes in lattice units, in a few lines: [`ChannelBuilder`] assembles a [`Coupler`] for a straight channel
//! (open, with a parabolic Zou–He inlet and a pressure outlet, or periodic in x and driven by a uniform body
//! force, or plane Couette flow between moving walls) with any number of cells, particles and obstacles;
//! [`circular_membrane`], [`rigid_particle`] and [`rigid_disk`] make the bodies.
//!
//! ```
//! use capillary_cases::builder::{ChannelBuilder, circular_membrane, rigid_particle};
//! use capillary_cases::coupler::{BodyRole, WallContact};
//! use capillary_cases::config::LoadMethod;
//! use ibm_mls::Pt2;
//! use rigid_body::BodyKind;
//! // a 31-node channel (H = 30 Δx), τ = 0.8, u_max = 0.02: two cells over two adhering-size particles
//! let mut b = ChannelBuilder::new(181, 31, 0.8, 0.02);
//! for (k, x) in [40.0, 80.0].into_iter().enumerate() {
//!     let cell = circular_membrane(Pt2::new(x, 18.0), 8.0, 1.0, 5e-3, 1.0).unwrap();
//!     b = b.membrane(format!("cell_{k}"), BodyRole::Cell, cell, WallContact::Channel);
//! }
//! for (k, x) in [100.0, 140.0].into_iter().enumerate() {
//!     let p = rigid_particle(Pt2::new(x, 1.6), 6.0, 3.0, 1.0, BodyKind::Fixed).unwrap();
//!     b = b.rigid(format!("particle_{k}"), BodyRole::Particle, p, LoadMethod::Probe, WallContact::Floor);
//! }
//! let mut coupler = b.build().unwrap();
//! coupler.step().unwrap();
//! assert_eq!(coupler.bodies().len(), 4);
//! ```

use crate::config::{ContactConfig, KernelKind, LoadMethod, SpreadingKind};
use crate::coupler::{Body, BodyRole, BondSet, Coupler, CouplingSettings, WallContact};
use crate::coupling::adhesion::AdhesionLink;
use crate::coupling::contact::Contact;
use crate::coupling::fluid::{CollisionKind, Fluid};
use crate::coupling::kernel::SceneKernel;
use crate::coupling::membrane::{MembraneBody, MembraneCoupling};
use crate::error::CasesError;
use ibm_mls::{Ibm, IbmConfig, Pt2, Spreading, Vec2};
use lbm_core::boundary::{ConvectiveOutflow, Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
use lbm_core::{Lattice, Threads};
use membrane::{AreaPenalty, IntegratorParams, Membrane, Mesh, StiffnessConvention, Stretching};
use rigid_body::{BodyKind, RigidBody2, Shape2};

/// How the flow in the channel is driven.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ChannelDrive {
    /// Open channel: parabolic Zou–He velocity inlet (west), Zou–He pressure outlet `ρ = 1` (east).
    Inlet,
    /// Periodic in x, driven by the uniform body force density `G = 8 ρ ν u_max / H²` that gives the same
    /// Poiseuille profile `u = 4 u_max y(H − y)/H²` (docs/model.md §1.2), so the same Re.
    Periodic,
    /// Plane Couette flow: periodic in x, Zou–He moving walls, the lower wall (`j = 0`) at `−wall_speed`, the upper
    /// (`j = ny − 1`) at `+wall_speed` \[lu\], no body force. Shear rate `γ̇ = 2 wall_speed / H`; the developed
    /// profile `u_x = γ̇ (y − H/2)` (fluid at rest on the centre line). The builder's `u_max` is not used.
    Couette {
        /// Speed of each wall \[lu\]: finite, `|wall_speed| ≤ 0.1` (Ma ≤ 0.17, the low-Mach limit of the scenes).
        wall_speed: f64,
    },
}

/// The outlet (east edge) of an open channel ([`ChannelDrive::Inlet`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub enum Outlet {
    /// Zou–He pressure outlet, `ρ = 1` uniform across the edge (default; pins the absolute pressure).
    #[default]
    Pressure,
    /// lbm-core's convective (radiation) outflow `∂f/∂t + U ∂f/∂n = 0` for the unknown populations
    /// ([`lbm_core::boundary::ConvectiveOutflow`], Orlanski 1976, Yang 2013) with convection speed `speed` \[lu\]
    /// (e.g. the mean outflow velocity): vortices leave without the uniform pressure the Zou–He outlet imposes;
    /// the density level is then set by the start-up history.
    Convective {
        /// Convection speed U \[lu\], finite and > 0.
        speed: f64,
    },
}

impl ChannelDrive {
    /// Whether the channel is periodic in x.
    pub fn is_periodic(self) -> bool {
        !matches!(self, ChannelDrive::Inlet)
    }
}

/// An initial fluid state `(i, j) ↦ (ρ, u)` \[lu\] set as the equilibrium populations before the first step
/// ([`ChannelBuilder::initial_field`]).
#[derive(Clone)]
pub struct InitialField(std::sync::Arc<dyn Fn(usize, usize) -> (f64, Vec2) + Send + Sync>);

impl std::fmt::Debug for InitialField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("InitialField(..)")
    }
}

/// Builder of a channel [`Coupler`] (lattice units: `Δx = Δt = 1`, `ρ₀ = 1`; walls at `j = 0` and `j = ny − 1`,
/// `H = ny − 1`). The fluid starts from the developed flow of its drive (Poiseuille, or the linear Couette profile),
/// or from a given field ([`ChannelBuilder::initial_field`]).
#[derive(Debug)]
pub struct ChannelBuilder {
    nx: usize,
    ny: usize,
    tau: f64,
    u_max: f64,
    collision: CollisionKind,
    drive: ChannelDrive,
    outlet: Outlet,
    threads: Option<Threads>,
    team: Option<std::sync::Arc<lbm_core::Team>>,
    kernel: KernelKind,
    ibm: IbmConfig,
    settings: CouplingSettings,
    contact: Option<ContactSpec>,
    initial: Option<InitialField>,
    bodies: Vec<Body>,
    bonds: Vec<BondSet>,
}

#[derive(Debug)]
struct ContactSpec {
    config: ContactConfig,
    particle_wall_range: f64,
    floor_y: f64,
}

impl ChannelBuilder {
    /// An open channel of `nx × ny` nodes, BGK with relaxation time `tau`, centre-line velocity `u_max` \[lu\];
    /// the MLS kernel and IBM settings of the study's scenes, the study's contact law (`ContactConfig::default()`,
    /// particle floor at `y = 0`, particle–wall range 0.5Δx).
    pub fn new(nx: usize, ny: usize, tau: f64, u_max: f64) -> Self {
        let nu = (tau - 0.5) / 3.0;
        Self {
            nx,
            ny,
            tau,
            u_max,
            collision: CollisionKind::Bgk,
            drive: ChannelDrive::Inlet,
            outlet: Outlet::Pressure,
            threads: None,
            team: None,
            kernel: KernelKind::default(),
            ibm: IbmConfig::default(),
            settings: CouplingSettings::new(nu),
            contact: Some(ContactSpec {
                config: ContactConfig::default(),
                particle_wall_range: 0.5,
                floor_y: 0.0,
            }),
            initial: None,
            bodies: Vec::new(),
            bonds: Vec::new(),
        }
    }

    /// Collision operator.
    #[must_use]
    pub fn collision(mut self, c: CollisionKind) -> Self {
        self.collision = c;
        self
    }

    /// The outlet of the open channel (default [`Outlet::Pressure`]; ignored when the channel is periodic).
    #[must_use]
    pub fn outlet(mut self, o: Outlet) -> Self {
        self.outlet = o;
        self
    }

    /// How the flow is driven (default [`ChannelDrive::Inlet`]).
    #[must_use]
    pub fn drive(mut self, d: ChannelDrive) -> Self {
        self.drive = d;
        self
    }

    /// Starts the fluid from the equilibrium populations of `(i, j) ↦ (ρ, u)` \[lu\] instead of the developed
    /// flow of the drive (e.g. the uniform-density parabolic start of the Schäfer & Turek runs). The field is
    /// evaluated once per node at build; a non-finite or non-positive ρ is refused there by lbm-core.
    #[must_use]
    pub fn initial_field(
        mut self,
        f: impl Fn(usize, usize) -> (f64, Vec2) + Send + Sync + 'static,
    ) -> Self {
        self.initial = Some(InitialField(std::sync::Arc::new(f)));
        self
    }

    /// Thread choice of the fluid kernel (results are bitwise identical).
    #[must_use]
    pub fn threads(mut self, t: Option<Threads>) -> Self {
        self.threads = t;
        self
    }

    /// A team of threads for the coupled step ([`lbm_core::Team`]): the fluid's rows and the immersed boundary's
    /// coupling pass are split over its members (bitwise the results of one thread). None (default): one thread,
    /// or the [`ChannelBuilder::threads`] choice.
    #[must_use]
    pub fn team(mut self, team: Option<std::sync::Arc<lbm_core::Team>>) -> Self {
        self.team = team;
        self
    }

    /// Interpolation kernel, spreading and direct-forcing iterations of the immersed boundary.
    #[must_use]
    pub fn ibm(mut self, kernel: KernelKind, spreading: SpreadingKind, iterations: usize) -> Self {
        self.kernel = kernel;
        self.ibm = IbmConfig {
            spreading: match spreading {
                SpreadingKind::Plain => Spreading::Plain,
                SpreadingKind::Epsilon => Spreading::Epsilon,
            },
            iterations,
            ..IbmConfig::default()
        };
        self
    }

    /// Coupling settings (probe distance, μ, sub-steps, membrane velocity).
    #[must_use]
    pub fn settings(mut self, s: CouplingSettings) -> Self {
        self.settings = s;
        self
    }

    /// Contact law (lattice units), the particle–wall range \[lu\] and the particles' floor `y` \[lu\]
    /// (0, or the virtual wall of a lifted soft particle); `None` turns contact off.
    #[must_use]
    pub fn contact(mut self, c: Option<(ContactConfig, f64, f64)>) -> Self {
        self.contact = c.map(|(config, particle_wall_range, floor_y)| ContactSpec {
            config,
            particle_wall_range,
            floor_y,
        });
        self
    }

    /// Adds a body.
    #[must_use]
    pub fn body(mut self, b: Body) -> Self {
        self.bodies.push(b);
        self
    }

    /// Adds a membrane body.
    #[must_use]
    pub fn membrane(
        self,
        name: impl Into<String>,
        role: BodyRole,
        m: MembraneBody,
        wall: WallContact,
    ) -> Self {
        self.body(Body::membrane(name, role, m, wall))
    }

    /// Adds a rigid body.
    #[must_use]
    pub fn rigid(
        self,
        name: impl Into<String>,
        role: BodyRole,
        b: RigidBody2,
        loads: LoadMethod,
        wall: WallContact,
    ) -> Self {
        self.body(Body::rigid(name, role, b, loads, wall))
    }

    /// Bonds of the last body added with the wall.
    ///
    /// # Errors
    /// [`CasesError::Inconsistent`] when no body was added yet.
    pub fn bonds(mut self, link: AdhesionLink) -> Result<Self, CasesError> {
        let body = self
            .bodies
            .len()
            .checked_sub(1)
            .ok_or_else(|| CasesError::Inconsistent("bonds added before any body".into()))?;
        self.bonds.push(BondSet { body, link });
        Ok(self)
    }

    /// Channel width `H = ny − 1` \[lu\].
    pub fn width(&self) -> f64 {
        (self.ny - 1) as f64
    }

    /// Builds the coupler: the fluid with its boundaries at the developed flow (Poiseuille with the linear pressure
    /// drop `dp/dx = −8μu_max/H²` of the open channel, ρ = 1 at its outlet; uniform ρ = 1 when periodic; the
    /// linear profile `u_x = γ̇ (y − H/2)`, ρ = 1, for Couette) or at the given initial field, the IBM and contact
    /// when there are bodies.
    ///
    /// # Errors
    /// [`CasesError::OutOfRange`] for a Couette wall speed that is not finite or above 0.1;
    /// [`CasesError::Physics`] when lbm-core or ibm-mls refuse the settings; [`CasesError::Inconsistent`] for
    /// duplicate body names.
    pub fn build(self) -> Result<Coupler, CasesError> {
        let periodic = self.drive.is_periodic();
        let couette = match self.drive {
            ChannelDrive::Couette { wall_speed } => {
                if !(wall_speed.is_finite() && wall_speed.abs() <= 0.1) {
                    return Err(CasesError::OutOfRange {
                        field: "ChannelDrive::Couette::wall_speed".into(),
                        value: format!("{wall_speed:e}"),
                        accepted: "finite, |wall_speed| <= 1e-1 lattice units (Ma <= 0.17)".into(),
                    });
                }
                Some(wall_speed)
            }
            _ => None,
        };
        let lattice = Lattice::channel(self.nx, self.ny, periodic);
        let fl = |e| CasesError::physics("fluid", e);
        let mut fluid = Fluid::new(self.collision, lattice, self.tau).map_err(fl)?;
        if let Some(t) = self.threads {
            fluid.set_threads(t);
        }
        fluid.set_team(self.team.clone());
        let u_max = self.u_max;
        if !periodic {
            fluid
                .add_boundary(Box::new(ZouHeVelocity::parabolic(
                    Edge::West,
                    u_max,
                    &lattice,
                )))
                .map_err(fl)?;
            match self.outlet {
                Outlet::Pressure => fluid
                    .add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
                    .map_err(fl)?,
                Outlet::Convective { speed } => fluid
                    .add_boundary(Box::new(ConvectiveOutflow::new(Edge::East, speed)))
                    .map_err(fl)?,
            };
        }
        let h = self.width();
        let uw = couette.unwrap_or(0.0);
        if couette.is_some() {
            fluid
                .add_boundary(Box::new(ZouHeWall::new(Edge::South, Vec2::new(-uw, 0.0))))
                .map_err(fl)?;
            fluid
                .add_boundary(Box::new(ZouHeWall::new(Edge::North, Vec2::new(uw, 0.0))))
                .map_err(fl)?;
        } else {
            fluid
                .add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
                .map_err(fl)?;
            fluid
                .add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
                .map_err(fl)?;
        }
        let l = (self.nx - 1) as f64;
        let nu = (self.tau - 0.5) / 3.0;
        match (&self.initial, couette) {
            (Some(f), _) => fluid.initialize_equilibrium(|i, j| (f.0)(i, j)),
            (None, Some(uw)) => fluid.initialize_equilibrium(|_, j| {
                (1.0, Vec2::new(2.0 * uw / h * (j as f64 - 0.5 * h), 0.0))
            }),
            (None, None) => fluid.initialize_equilibrium(|i, j| {
                let y = j as f64;
                let ux = 4.0 * u_max * y * (h - y) / (h * h);
                let rho = if periodic {
                    1.0
                } else {
                    1.0 + 3.0 * 8.0 * nu * u_max * (l - i as f64) / (h * h)
                };
                (rho, Vec2::new(ux, 0.0))
            }),
        }
        .map_err(fl)?;
        fluid.compute_macroscopic();
        let drive = (self.drive == ChannelDrive::Periodic)
            .then(|| Vec2::new(8.0 * nu * u_max / (h * h), 0.0));
        let kernel = SceneKernel::new(self.kernel);
        let has_bodies = !self.bodies.is_empty();
        let ibm = if has_bodies {
            Some(Ibm::new(kernel, self.ibm).map_err(|e| CasesError::physics("ibm", e))?)
        } else {
            None
        };
        let contact = match (&self.contact, has_bodies) {
            (Some(c), true) => Some(Contact::new(
                &c.config,
                h,
                c.particle_wall_range,
                c.floor_y,
            )?),
            _ => None,
        };
        Coupler::new(
            fluid,
            drive,
            ibm,
            kernel,
            self.bodies,
            self.bonds,
            contact,
            self.settings,
        )
    }
}

/// A circular membrane of radius `r` about `center` with markers `spacing` apart \[lu\], the study's
/// stretching law with tension modulus `k_s` \[lu\] (docs/model.md §6.1) and an area penalty of strength
/// `area_penalty` (0: none), density ratio 1, explicit coupling.
///
/// # Errors
/// [`CasesError::Physics`] from the membrane crate (a radius too small for the spacing, a negative modulus).
pub fn circular_membrane(
    center: Pt2,
    r: f64,
    spacing: f64,
    k_s: f64,
    area_penalty: f64,
) -> Result<MembraneBody, CasesError> {
    let ph = |e| CasesError::physics("membrane", e);
    let mesh = Mesh::from_reference(membrane::shapes::circle(center, r, spacing).map_err(ph)?)
        .map_err(ph)?;
    let mut m = Membrane::new(mesh, 1.0, IntegratorParams::default())
        .map_err(ph)?
        .with_model(
            Stretching::with_convention(k_s, StiffnessConvention::TensionModulus).map_err(ph)?,
        )
        .map_err(ph)?;
    if area_penalty > 0.0 {
        m.add_model(AreaPenalty::new(area_penalty, crate::coupler::P_REF).map_err(ph)?)
            .map_err(ph)?;
    }
    MembraneBody::new(m, MembraneCoupling::ExplicitForce)
}

/// A rigid rectangle `base × height` \[lu\] centred at `center`, markers `spacing` apart, density ratio 1.
///
/// # Errors
/// [`CasesError::Physics`] from the rigid-body crate.
pub fn rigid_particle(
    center: Pt2,
    base: f64,
    height: f64,
    spacing: f64,
    kind: BodyKind,
) -> Result<RigidBody2, CasesError> {
    let ph = |e| CasesError::physics("rigid particle", e);
    RigidBody2::builder(Shape2::rectangle(base, height).map_err(ph)?)
        .centroid(center)
        .spacing(spacing)
        .kind(kind)
        .build()
        .map_err(ph)
}

/// A rigid disk of radius `radius` \[lu\] centred at `center`, markers about `spacing` apart on the circle
/// (`round(2πR/spacing)` vertices, rigid-body's rule), density ratio 1 (neutrally buoyant), true mass
/// ([`rigid_body::InternalFluid::Excluded`]: the right choice with probe loads, the outer-surface stress).
///
/// # Errors
/// [`CasesError::Physics`] from the rigid-body crate (a non-positive radius or spacing).
pub fn rigid_disk(
    center: Pt2,
    radius: f64,
    spacing: f64,
    kind: BodyKind,
) -> Result<RigidBody2, CasesError> {
    let ph = |e| CasesError::physics("rigid disk", e);
    RigidBody2::builder(Shape2::disk(radius).map_err(ph)?)
        .centroid(center)
        .spacing(spacing)
        .kind(kind)
        .build()
        .map_err(ph)
}
