//! Plane Poiseuille flow against the analytic parabola (docs/model.md §9.1), lbm-core alone.
//!
//! Diffusive scaling: at fixed τ and channel Reynolds number `Re = u_max H/ν`, `u_max = Re ν/H`, so the Mach
//! number falls as `1/N_H` and the steps to a given diffusive time `t ν/H²` grow as `N_H²`.
//!
//! Variants ([`Drive`]):
//! - pressure-driven (the scenes' set-up): Zou–He parabolic inlet `u_max` (west), Zou–He pressure outlet `ρ = 1`
//!   (east), Zou–He on-node no-slip walls (`H = ny − 1`), channel length `L = 5H`, no body force. Error: relative
//!   L2 of `u` over the mid-channel column against `4u_max y(H − y)/H²`; also the relative error of the mean
//!   pressure gradient over the middle half against `−8ρνu_max/H²`. Its error is the compressibility of the
//!   weakly compressible scheme (density varies along x by `3Δp`), `∝ Ma² ∝ N_H⁻²` in this scaling.
//! - force-driven, periodic in x (the same 5H × H domain, so costs compare), Guo body force `F_x = 8ρνu_max/H²`, with Zou–He on-node walls
//!   (`H = ny − 1`; exact up to round-off and the transient) or halfway bounce-back walls (`H = ny`, walls half a
//!   spacing outside the edge nodes; BGK error `(16/3)(Λ − 3/16)/H²` with `Λ = (τ − ½)²`, TRT Λ = 3/16 exact).
//!
//! Every run starts from rest (`ρ = 1`, `u = 0`) and runs `T = 3` diffusive times `H²/ν` (the slowest mode
//! decays as `exp(−π²νt/H²)`, to `1.4·10⁻¹³`) plus `400τ` steps for the non-hydrodynamic modes and, for the
//! pressure-driven channel, `20 nx` steps of acoustic transit.

use super::clock::Stopwatch;
use super::{AtlasError, Collide, Record};
use lbm_core::boundary::{BounceBack, Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
use lbm_core::{Bgk, Collision, Forcing, Guo, Lattice, NoForce, Solver, Threads, Trt, Vec2};

/// Drive and wall treatment of the Poiseuille channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drive {
    /// Zou–He parabolic inlet, Zou–He pressure outlet, Zou–He no-slip walls, L = 5H.
    PressureZouHe,
    /// Periodic in x, Guo body force, Zou–He on-node walls.
    ForceZouHe,
    /// Periodic in x, Guo body force, halfway bounce-back walls.
    ForceBounceBack,
}

impl Drive {
    /// Name used in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Drive::PressureZouHe => "pressure_zou_he",
            Drive::ForceZouHe => "force_zou_he",
            Drive::ForceBounceBack => "force_bounce_back",
        }
    }
}

/// One Poiseuille setting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoiseuilleSetting {
    /// Lattice spacings across the channel `N_H` (= H in lattice units).
    pub n_h: usize,
    /// Relaxation time τ (ν = (τ − ½)/3).
    pub tau: f64,
    /// Channel Reynolds number `u_max H/ν`.
    pub re: f64,
    /// BGK or TRT (Λ = 3/16).
    pub collision: Collide,
    /// Drive and walls.
    pub drive: Drive,
}

impl Default for PoiseuilleSetting {
    /// The base of the atlas: pressure-driven Zou–He channel, BGK, τ = 1, Re = 1, N_H = 32.
    fn default() -> Self {
        Self {
            n_h: 32,
            tau: 1.0,
            re: 1.0,
            collision: Collide::Bgk,
            drive: Drive::PressureZouHe,
        }
    }
}

/// Diffusive times `t ν/H²` each run lasts.
pub const DIFFUSIVE_TIMES: f64 = 3.0;

fn lbm(e: lbm_core::LbmError) -> AtlasError {
    AtlasError::Physics(format!("lbm-core: {e}"))
}

/// Runs one setting and returns its record (knob and value filled by the caller).
///
/// # Errors
/// [`AtlasError::Physics`] if lbm-core rejects the setting (τ, Mach number) or the run goes non-finite.
pub fn run(s: &PoiseuilleSetting) -> Result<Record, AtlasError> {
    match s.collision {
        Collide::Bgk => run_with(Bgk::new(s.tau).map_err(lbm)?, s),
        Collide::Trt => run_with(Trt::with_tau(s.tau).map_err(lbm)?, s),
    }
}

fn run_with<C: Collision>(c: C, s: &PoiseuilleSetting) -> Result<Record, AtlasError> {
    match s.drive {
        Drive::PressureZouHe => pressure_driven(c, s),
        Drive::ForceZouHe | Drive::ForceBounceBack => force_driven(c, s),
    }
}

fn steps_for(h: f64, nu: f64, tau: f64, nx: usize, pressure: bool) -> u64 {
    let mut n = (DIFFUSIVE_TIMES * h * h / nu).ceil() as u64 + (400.0 * tau).ceil() as u64;
    if pressure {
        n += 20 * nx as u64;
    }
    n
}

fn finish<C: Collision, F: Forcing>(
    solver: &mut Solver<C, F>,
    steps: u64,
) -> Result<super::clock::Elapsed, AtlasError> {
    let sw = Stopwatch::start();
    solver.run(steps).map_err(lbm)?;
    solver.compute_macroscopic();
    Ok(sw.elapsed())
}

fn pressure_driven<C: Collision>(c: C, s: &PoiseuilleSetting) -> Result<Record, AtlasError> {
    let ny = s.n_h + 1;
    let nx = 5 * s.n_h + 1;
    let h = s.n_h as f64;
    let nu = c.viscosity();
    let u_max = s.re * nu / h;
    let lat = Lattice::channel(nx, ny, false);
    let mut sol = Solver::new(lat, c, NoForce)
        .map_err(lbm)?
        .with_threads(Threads::Serial);
    sol.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
        .map_err(lbm)?;
    sol.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
        .map_err(lbm)?;
    sol.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, u_max, &lat)))
        .map_err(lbm)?;
    sol.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))
        .map_err(lbm)?;
    let steps = steps_for(h, nu, c.tau(), nx, true);
    let el = finish(&mut sol, steps)?;
    let xm = nx / 2;
    let (mut num, mut den) = (0.0, 0.0);
    for j in 0..ny {
        let y = j as f64;
        let exact = 4.0 * u_max * y * (h - y) / (h * h);
        let u = sol.velocity()[lat.index(xm, j)];
        num += (u.x - exact).powi(2) + u.y.powi(2);
        den += exact * exact;
    }
    let l2 = (num / den).sqrt();
    let p_mean = |i: usize| (1..ny - 1).map(|j| sol.pressure(i, j)).sum::<f64>() / (ny - 2) as f64;
    let (x1, x2) = (nx / 4, 3 * nx / 4);
    let dpdx = (p_mean(x2) - p_mean(x1)) / (x2 - x1) as f64;
    let rho_mid = sol.density()[lat.index(xm, ny / 2)];
    let want = -8.0 * rho_mid * nu * u_max / (h * h);
    let dpdx_err = (dpdx / want - 1.0).abs();
    Ok(
        Record::new("poiseuille", s.n_h, "rel_l2_u", l2, el, steps, lat.len())
            .with("dpdx_rel_err", dpdx_err)
            .with("tau", c.tau())
            .with("u_max", u_max)
            .with("mach", u_max * 3f64.sqrt()),
    )
}

fn force_driven<C: Collision>(c: C, s: &PoiseuilleSetting) -> Result<Record, AtlasError> {
    let on_node = s.drive == Drive::ForceZouHe;
    let ny = if on_node { s.n_h + 1 } else { s.n_h };
    // same domain as the pressure-driven channel (L = 5H) so that costs compare; the flow is x-independent
    let lat = Lattice::channel(5 * s.n_h, ny, true);
    let mut sol = Solver::new(lat, c, Guo)
        .map_err(lbm)?
        .with_threads(Threads::Serial);
    if on_node {
        sol.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))
            .map_err(lbm)?;
        sol.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))
            .map_err(lbm)?;
    } else {
        sol.add_boundary(Box::new(BounceBack::no_slip(Edge::South)))
            .map_err(lbm)?;
        sol.add_boundary(Box::new(BounceBack::no_slip(Edge::North)))
            .map_err(lbm)?;
    }
    let (y0, y1) = if on_node {
        (0.0, (ny - 1) as f64)
    } else {
        (-0.5, ny as f64 - 0.5)
    };
    let h = y1 - y0;
    let nu = c.viscosity();
    let u_max = s.re * nu / h;
    sol.body_force_mut()
        .fill(Vec2::new(8.0 * nu * u_max / (h * h), 0.0));
    let steps = steps_for(h, nu, c.tau(), lat.nx, false);
    let el = finish(&mut sol, steps)?;
    let (mut num, mut den) = (0.0, 0.0);
    let mut peak: f64 = 0.0;
    for j in 0..ny {
        let y = j as f64;
        let exact = 4.0 * u_max * (y - y0) * (y1 - y) / (h * h);
        let u = sol.velocity()[lat.index(0, j)];
        num += (u.x - exact).powi(2) + u.y.powi(2);
        den += exact * exact;
        peak = peak.max(u.x);
    }
    let l2 = (num / den).sqrt();
    Ok(
        Record::new("poiseuille", s.n_h, "rel_l2_u", l2, el, steps, lat.len())
            .with("tau", c.tau())
            .with("u_max", u_max)
            .with("mach", u_max * 3f64.sqrt()),
    )
}
