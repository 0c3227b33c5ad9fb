//! [`Fluid`]: the scene's lattice Boltzmann solver with the collision operator chosen at run time
//! (`lattice.collision`), dispatched once per call (the cell loop inside stays statically dispatched).

use lbm_core::{Bgk, Guo, LbmError, Solver, SolverState, Threads, Trt, Vec2};

pub use crate::config::CollisionKind;

/// The scene's fluid: a Guo-forced D2Q9 solver with BGK or TRT collision.
#[derive(Debug)]
pub enum Fluid {
    /// BGK collision.
    Bgk(Solver<Bgk, Guo>),
    /// TRT collision (Λ = 3/16).
    Trt(Solver<Trt, Guo>),
}

macro_rules! each {
    ($self:expr, $s:ident => $body:expr) => {
        match $self {
            Fluid::Bgk($s) => $body,
            Fluid::Trt($s) => $body,
        }
    };
}

impl Fluid {
    /// An empty solver (no boundaries yet) on `lattice` with relaxation time `tau`.
    ///
    /// # Errors
    /// [`LbmError`] for an invalid `tau` or lattice.
    pub fn new(
        kind: CollisionKind,
        lattice: lbm_core::Lattice,
        tau: f64,
    ) -> Result<Self, LbmError> {
        Ok(match kind {
            CollisionKind::Bgk => Self::Bgk(Solver::new(lattice, Bgk::new(tau)?, Guo)?),
            CollisionKind::Trt => Self::Trt(Solver::new(lattice, Trt::with_tau(tau)?, Guo)?),
        })
    }

    /// Which collision operator runs.
    pub fn kind(&self) -> CollisionKind {
        match self {
            Self::Bgk(_) => CollisionKind::Bgk,
            Self::Trt(_) => CollisionKind::Trt,
        }
    }

    /// Lattice shape.
    pub fn lattice(&self) -> lbm_core::Lattice {
        each!(self, s => s.lattice())
    }
    /// Kinematic viscosity ν = (τ − ½)/3 \[lu\].
    pub fn viscosity(&self) -> f64 {
        each!(self, s => s.viscosity())
    }
    /// Density field ρ as of the last [`Fluid::compute_macroscopic`].
    pub fn density(&self) -> &[f64] {
        each!(self, s => s.density())
    }
    /// Force-shifted velocity field as of the last [`Fluid::compute_macroscopic`] \[lu\].
    pub fn velocity(&self) -> &[Vec2] {
        each!(self, s => s.velocity())
    }
    /// Body-force density field F \[lu\] (written by the IBM, read by the next fluid step).
    pub fn body_force(&self) -> &[Vec2] {
        each!(self, s => s.body_force())
    }
    /// Deviatoric (viscous) stress at node (i, j) \[lu\], from the non-equilibrium populations
    /// ([`lbm_core::Solver::deviatoric_stress`]).
    pub fn deviatoric_stress(&self, i: usize, j: usize) -> nalgebra::Matrix2<f64> {
        each!(self, s => s.deviatoric_stress(i, j))
    }
    /// Density, velocity and the writable body-force density field, borrowed together (IBM coupling).
    pub fn coupling_fields(&mut self) -> (&[f64], &[Vec2], &mut [Vec2]) {
        each!(self, s => s.coupling_fields())
    }
    /// The writable body-force density field \[lu\] (a uniform drive, say).
    pub fn body_force_mut(&mut self) -> &mut [Vec2] {
        each!(self, s => s.body_force_mut())
    }
    /// Sets the body-force density to zero everywhere.
    pub fn clear_body_force(&mut self) {
        each!(self, s => s.clear_body_force())
    }
    /// Sets the body force to `fill` everywhere and shifts u to it without a pass over the populations
    /// ([`lbm_core::Solver::reset_body_force_shifting_velocity`]; ρ and u must be fresh).
    pub fn reset_body_force_shifting_velocity(&mut self, fill: Vec2) {
        each!(self, s => s.reset_body_force_shifting_velocity(fill))
    }
    /// Recomputes ρ and the force-shifted u from the populations.
    pub fn compute_macroscopic(&mut self) {
        each!(self, s => s.compute_macroscopic())
    }
    /// Thread choice of the kernel (bitwise identical results).
    pub fn set_threads(&mut self, threads: Threads) {
        each!(self, s => s.set_threads(threads))
    }
    /// Runs the fluid's cell loops on `team` (rows split over its members, bitwise the results of one thread;
    /// [`lbm_core::Solver::with_team`]); None: back to the thread choice.
    pub fn set_team(&mut self, team: Option<std::sync::Arc<lbm_core::Team>>) {
        each!(self, s => s.set_team(team))
    }
    /// The team the fluid's cell loops run on, if any.
    pub fn team(&self) -> Option<&std::sync::Arc<lbm_core::Team>> {
        each!(self, s => s.team())
    }
    /// Adds a boundary condition.
    ///
    /// # Errors
    /// [`LbmError`] if the boundary does not fit the lattice.
    pub fn add_boundary(
        &mut self,
        boundary: Box<dyn lbm_core::boundary::Boundary>,
    ) -> Result<(), LbmError> {
        each!(self, s => s.add_boundary(boundary).map(|_| ()))
    }
    /// Sets every node to equilibrium with `(ρ, u) = init(i, j)`.
    ///
    /// # Errors
    /// [`LbmError`] for a non-positive density or a velocity beyond the Mach limit.
    pub fn initialize_equilibrium(
        &mut self,
        init: impl FnMut(usize, usize) -> (f64, Vec2),
    ) -> Result<(), LbmError> {
        each!(self, s => s.initialize_equilibrium(init))
    }
    /// One collide–stream step with the boundaries.
    ///
    /// # Errors
    /// [`LbmError`] from the solver (non-finite value, Mach limit).
    pub fn step(&mut self) -> Result<(), LbmError> {
        each!(self, s => s.step())
    }
    /// Serialisable state (checkpoints).
    pub fn state(&self) -> SolverState {
        each!(self, s => s.state())
    }
    /// Restores a state taken with [`Fluid::state`].
    ///
    /// # Errors
    /// [`LbmError`] if the state does not fit the solver.
    pub fn restore_state(&mut self, state: SolverState) -> Result<(), LbmError> {
        each!(self, s => s.restore_state(state))
    }
}
