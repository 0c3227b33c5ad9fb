//! The solver: populations, body force, macroscopic fields, boundaries and the step.

use crate::boundary::{Boundary, BoundaryKind, Edge, EdgeSpan};
use crate::collision::Collision;
use crate::d2q9::{C, CS2, Q, equilibrium};
use crate::field::X0;
use crate::forcing::Forcing;
use crate::kernel;
use crate::simd::{Isa, Simd};
use crate::team::{MAX_TEAM_SIZE, Team};
use crate::{Lattice, LbmError, PdfField, Threads, Vec2};
use nalgebra::Matrix2;
use std::sync::Arc;

/// Default limit of the density deviation |ρ/ρ₀ − 1| checked by [`Solver::check`] (ρ₀ = 1).
///
/// A weakly compressible flow at the Mach limit 0.3 has density variations of order Ma² ≈ 0.09 in
/// the bulk; impulsively started flows show short transients above that at singular nodes (measured:
/// 1.109 at the inlet–wall corner of the Schäfer–Turek channel at step 100). The default 0.5 flags only
/// gross departures from the weakly compressible regime, which otherwise run on silently with finite
/// values and speeds below the Mach limit: a creeping flow at large τ (pressure drop Δp ~ μU/L,
/// Δρ/ρ₀ ~ Ma²/Re) or a boundary that leaks mass (measured: a lid-driven 32² cavity at
/// τ = 1000, Ma = 0.001 reaches |ρ − 1| = 0.69 by step 20 000). Tighten it with
/// [`Solver::set_density_limit`] to about the Ma² of the flow for production runs.
pub const DEFAULT_DENSITY_LIMIT: f64 = 0.5;

/// Default acceptance limit of the lattice Mach number |u|/c_s for prescribed and initial velocities,
/// also checked by [`Solver::check`] (change it with [`Solver::set_mach_limit`]). Compressibility
/// errors grow as Ma²; 0.3 is the usual upper end of the usable range for the D2Q9 second-order
/// equilibrium (Krüger et al. 2017, §7.3.2). This is a refusal bound, not an accuracy target: the unit
/// converter chooses lattice scalings against the tighter accuracy bound
/// [`units::ACCURACY_MACH_LIMIT`](crate::units::ACCURACY_MACH_LIMIT) (0.1, errors ≲ 1 %).
pub const DEFAULT_MACH_LIMIT: f64 = 0.3;

/// Default of [`Solver::set_parallel_min_nodes`]. Measured (docs/performance.md): a 600 × 60 lattice
/// (36 000 nodes) runs faster on one thread than on two, 2000 × 1000 much faster on two.
pub const DEFAULT_PARALLEL_MIN_NODES: usize = 100_000;

/// Default of [`Solver::set_prefetch_min_bytes`]: population storage size (64 MiB, about
/// 0.9 million nodes) from which the kernel issues software prefetches. Measured
/// (docs/performance.md): on 4000 × 2000 prefetching gains about 10 %; on cache-resident
/// lattices (600 × 60) the extra instructions cost more than they save.
pub const DEFAULT_PREFETCH_MIN_BYTES: usize = 64 << 20;

/// Default number of steps between two finiteness checks (see [`Solver::set_check_interval`]).
pub const DEFAULT_CHECK_INTERVAL: u64 = 100;

/// The serialisable state of a [`Solver`]: everything that evolves (boundaries and the collision
/// operator are configuration and are rebuilt by the caller).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SolverState {
    /// Lattice shape.
    pub lattice: Lattice,
    /// Step counter.
    pub step: u64,
    /// Populations (with the AA parity).
    pub pdfs: PdfField,
    /// Body-force density field.
    pub force: Vec<Vec2>,
    /// Density field as last computed.
    pub rho: Vec<f64>,
    /// Velocity field as last computed.
    pub u: Vec<Vec2>,
}

/// A D2Q9 lattice Boltzmann solver with collision operator `C` and forcing scheme `F`.
///
/// # One step
/// [`Solver::step`] runs the fused collide–stream kernel over all nodes (relaxation by `C`, the
/// source of `F` computed from the body-force field as it stands), then the periodic ghost
/// exchange, then the boundaries (y-normal edges first, then x-normal ones), and every
/// [`check interval`](Solver::set_check_interval) steps a finiteness check.
///
/// # Macroscopic fields
/// The density and velocity fields are *not* updated by `step` (that would add a pass over
/// memory). [`Solver::compute_macroscopic`] fills them from the current populations and the
/// current body force: ρ = Σ f_i, u = (Σ f_i e_i + F/2)/ρ (Guo; u = Σ f_i e_i/ρ without force).
/// Immersed-boundary coupling calls it with a cleared force field to get the unforced velocity.
pub struct Solver<C: Collision, F: Forcing> {
    lattice: Lattice,
    collision: C,
    forcing: F,
    pdfs: PdfField,
    force: Vec<Vec2>,
    rho: Vec<f64>,
    u: Vec<Vec2>,
    boundaries: Vec<Box<dyn Boundary>>,
    boundaries_ready: bool,
    threads: Threads,
    step: u64,
    check_interval: u64,
    mach_limit: f64,
    density_limit: f64,
    parallel_min_nodes: usize,
    prefetch_min_bytes: usize,
    boundary_stability_check: bool,
    simd: Simd,
    isa: Isa,
    team: Option<Arc<Team>>,
}

impl<C: Collision, F: Forcing> std::fmt::Debug for Solver<C, F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Solver")
            .field("lattice", &self.lattice)
            .field("collision", &C::NAME)
            .field("forcing", &F::NAME)
            .field("tau", &self.collision.tau())
            .field("step", &self.step)
            .field(
                "boundaries",
                &self
                    .boundaries
                    .iter()
                    .map(|b| (b.name(), b.edge()))
                    .collect::<Vec<_>>(),
            )
            .finish()
    }
}

impl<C: Collision, F: Forcing> Solver<C, F> {
    /// A solver on `lattice` at rest (ρ = 1, u = 0 everywhere), with no boundary attached yet.
    ///
    /// Errors if the lattice has fewer than 2 nodes along an axis, or fewer than 3 along a
    /// non-periodic axis (the corner rule needs an interior neighbour).
    pub fn new(lattice: Lattice, collision: C, forcing: F) -> Result<Self, LbmError> {
        let (nx, ny) = (lattice.nx, lattice.ny);
        let min_x = if lattice.periodic_x { 1 } else { 3 };
        let min_y = if lattice.periodic_y { 1 } else { 3 };
        if nx < min_x || ny < min_y {
            return Err(LbmError::GridTooSmall {
                nx,
                ny,
                reason: format!(
                    "need at least {min_x} × {min_y} nodes for these periodicity flags"
                ),
            });
        }
        let n = lattice.len();
        let mut s = Self {
            lattice,
            collision,
            forcing,
            pdfs: PdfField::new(&lattice),
            force: vec![Vec2::zeros(); n],
            rho: vec![1.0; n],
            u: vec![Vec2::zeros(); n],
            boundaries: Vec::new(),
            boundaries_ready: false,
            threads: Threads::default(),
            step: 0,
            check_interval: DEFAULT_CHECK_INTERVAL,
            mach_limit: DEFAULT_MACH_LIMIT,
            density_limit: DEFAULT_DENSITY_LIMIT,
            parallel_min_nodes: DEFAULT_PARALLEL_MIN_NODES,
            prefetch_min_bytes: DEFAULT_PREFETCH_MIN_BYTES,
            boundary_stability_check: true,
            simd: Simd::Auto,
            isa: Isa::select(Simd::Auto),
            team: None,
        };
        s.initialize_equilibrium(|_, _| (1.0, Vec2::zeros()))?;
        Ok(s)
    }

    /// Run the cell loops serially or with rayon (results are bitwise identical).
    pub fn with_threads(mut self, threads: Threads) -> Self {
        self.threads = threads;
        self
    }

    /// Change the thread choice.
    pub fn set_threads(&mut self, threads: Threads) {
        self.threads = threads;
    }

    /// Choose the compiled copy of the cell loops (default [`Simd::Auto`]: AVX2 + FMA when the
    /// CPU has them, detected here once). The formulas are the same in every copy and results
    /// are bitwise identical ([`Simd`]); [`Solver::kernel_isa`] tells which copy runs.
    pub fn with_simd(mut self, simd: Simd) -> Self {
        self.set_simd(simd);
        self
    }

    /// Change the choice of [`Solver::with_simd`] (the CPU is queried again).
    pub fn set_simd(&mut self, simd: Simd) {
        self.simd = simd;
        self.isa = Isa::select(simd);
    }

    /// The choice of compiled copy, as requested ([`Solver::with_simd`]).
    pub fn simd(&self) -> Simd {
        self.simd
    }

    /// The instruction set of the copy of the cell loops that actually runs, for provenance:
    /// `"avx2+fma"` (the copy [`Simd::Auto`] selects on x86-64 CPUs with AVX2 and FMA, or the
    /// build's copy when the build enables both, e.g. `-C target-cpu=native` on such a CPU),
    /// `"avx512f+fma"` or `"fma"` (the build's copy, by the build's target features), or
    /// `"baseline"` (the build's copy without FMA: on x86-64 SSE2, each `mul_add` a math-library
    /// call).
    pub fn kernel_isa(&self) -> &'static str {
        self.isa.name()
    }

    /// Lattices with fewer nodes than this run their cell loops serially even with
    /// `Threads::Rayon` (default [`DEFAULT_PARALLEL_MIN_NODES`]): on small lattices the
    /// synchronisation costs more than the second thread gains. Results are bitwise identical
    /// either way. 0 always uses the thread choice as given.
    pub fn set_parallel_min_nodes(&mut self, nodes: usize) {
        self.parallel_min_nodes = nodes;
    }

    /// The kernel prefetches its nine streams in software when the population storage
    /// ([`PdfField::storage_bytes`]) has at least this many bytes (default
    /// [`DEFAULT_PREFETCH_MIN_BYTES`]); 0 always, `usize::MAX` never. Results are bitwise
    /// identical either way (a prefetch changes no value).
    pub fn set_prefetch_min_bytes(&mut self, bytes: usize) {
        self.prefetch_min_bytes = bytes;
    }

    /// Runs the cell loops (the collide–stream kernel, the moment pass, the force reset) on `team`, its rows
    /// split into [`Team::size`] contiguous blocks, whatever the lattice size and the [`Threads`] choice;
    /// `None` returns to [`Threads`]. Periodic exchange, boundaries and checks stay on the calling thread.
    /// Every node's arithmetic is the same, so results are bitwise those of one thread
    /// (`tests/team_parity.rs`). A team pays off on lattices too small for rayon's pool (below
    /// [`DEFAULT_PARALLEL_MIN_NODES`]), where its members spin between loops instead of sleeping
    /// (docs/performance.md of the workspace measures it on the study's scenes). The team may be shared with
    /// the caller's own loops ([`Team::run`]).
    pub fn with_team(mut self, team: Option<Arc<Team>>) -> Self {
        self.team = team;
        self
    }

    /// Change the choice of [`Solver::with_team`].
    pub fn set_team(&mut self, team: Option<Arc<Team>>) {
        self.team = team;
    }

    /// The team the cell loops run on, if any ([`Solver::with_team`]).
    pub fn team(&self) -> Option<&Arc<Team>> {
        self.team.as_ref()
    }

    /// The thread choice actually used for this lattice.
    fn effective_threads(&self) -> Threads {
        if self.lattice.len() < self.parallel_min_nodes {
            Threads::Serial
        } else {
            self.threads
        }
    }

    /// Steps between two finiteness checks in [`Solver::step`] (0 disables them). Each check reads
    /// every population once, so its cost is 1/`interval` of a step's memory traffic.
    pub fn set_check_interval(&mut self, interval: u64) {
        self.check_interval = interval;
    }

    /// Accepted lattice Mach number |u|/c_s (default [`DEFAULT_MACH_LIMIT`]), used for prescribed
    /// and initial velocities and by [`Solver::check`].
    ///
    /// Errors with [`LbmError::InvalidLimit`] unless 0 < `limit` ≤ 1 (a NaN limit would disable the
    /// check silently, since every comparison with NaN is false; above 1 the D2Q9 equilibrium is
    /// meaningless).
    pub fn set_mach_limit(&mut self, limit: f64) -> Result<(), LbmError> {
        if !(limit > 0.0 && limit <= 1.0) {
            return Err(LbmError::InvalidLimit {
                name: "mach_limit",
                value: limit,
                accepted: "in (0, 1]",
            });
        }
        self.mach_limit = limit;
        Ok(())
    }

    /// Accepted density deviation |ρ − 1| checked by [`Solver::check`] (default
    /// [`DEFAULT_DENSITY_LIMIT`]); `f64::INFINITY` turns the check off (finiteness and positivity
    /// are still checked).
    ///
    /// Errors with [`LbmError::InvalidLimit`] for a limit that is not positive (or NaN).
    pub fn set_density_limit(&mut self, limit: f64) -> Result<(), LbmError> {
        if limit.is_nan() || limit <= 0.0 {
            return Err(LbmError::InvalidLimit {
                name: "density_limit",
                value: limit,
                accepted: "> 0 (f64::INFINITY disables the band check)",
            });
        }
        self.density_limit = limit;
        Ok(())
    }

    /// Whether boundaries that are linearly unstable with this collision operator at this τ are
    /// refused (default `true`; see [`Boundary::bgk_tau_min`] and
    /// [`boundary::BGK_ZOU_HE_TAU_MIN`](crate::boundary::BGK_ZOU_HE_TAU_MIN)). Turning it off is for
    /// studying the instability itself, or for flows known to stay free of perturbations (a
    /// force-driven channel started at rest reproduces the Poiseuille profile to round-off at
    /// τ = 0.55 with BGK, while any perturbation grows there).
    pub fn set_boundary_stability_check(&mut self, enabled: bool) {
        self.boundary_stability_check = enabled;
        self.boundaries_ready = false;
    }

    fn check_boundary_stability(&self, boundary: &dyn Boundary) -> Result<(), LbmError> {
        let rates = self.collision.rates();
        let tau = self.collision.tau();
        if let Some(min_tau) = boundary.bgk_tau_min()
            && self.boundary_stability_check
            && rates.odd == rates.even
            && tau < min_tau
        {
            return Err(LbmError::UnstableBoundary {
                name: boundary.name(),
                edge: boundary.edge(),
                tau,
                min_tau,
            });
        }
        Ok(())
    }

    /// Attach a boundary condition. Errors if its edge lies on a periodic axis or already has a
    /// boundary, if it prescribes a speed beyond the Mach limit, or if it is unstable with a BGK
    /// collision at this τ ([`LbmError::UnstableBoundary`]; Zou–He boundaries below
    /// [`boundary::BGK_ZOU_HE_TAU_MIN`](crate::boundary::BGK_ZOU_HE_TAU_MIN) = 0.565).
    pub fn add_boundary(&mut self, boundary: Box<dyn Boundary>) -> Result<&mut Self, LbmError> {
        self.check_boundary_stability(boundary.as_ref())?;
        let edge = boundary.edge();
        if edge.on_periodic_axis(&self.lattice) {
            return Err(LbmError::BoundaryConflict {
                name: boundary.name(),
                edge,
                reason: "this edge lies on a periodic axis",
            });
        }
        if self.boundaries.iter().any(|b| b.edge() == edge) {
            return Err(LbmError::BoundaryConflict {
                name: boundary.name(),
                edge,
                reason: "the edge already has a boundary",
            });
        }
        self.check_speed("boundary velocity", boundary.max_speed())?;
        self.boundaries.push(boundary);
        self.boundaries_ready = false;
        Ok(self)
    }

    /// The boundary attached to `edge`, as its concrete type `B` (`None` if the edge has no boundary or one of
    /// another type). Example: `solver.boundary::<ZouHeVelocity>(Edge::West)`.
    pub fn boundary<B: Boundary>(&self, edge: Edge) -> Option<&B> {
        let b = self.boundaries.iter().find(|b| b.edge() == edge)?;
        let any: &dyn std::any::Any = b.as_ref();
        any.downcast_ref::<B>()
    }

    /// The boundary attached to `edge`, mutable, as its concrete type `B` (`None` if the edge has no boundary or
    /// one of another type): to ramp an inflow, change a profile, an outlet density or a wall velocity during a
    /// run (see [`boundary`](crate::boundary), "Changing a boundary during a run"). The next [`Solver::step`]
    /// re-validates the boundaries ([`Boundary::rebuild`]: span and profile length; the Mach number of
    /// [`Boundary::max_speed`]; BGK stability) and returns the error before anything is written.
    ///
    /// ```
    /// use lbm_core::{Bgk, Lattice, NoForce, Solver};
    /// use lbm_core::boundary::{Edge, ZouHePressure, ZouHeVelocity, ZouHeWall};
    /// let lat = Lattice::channel(40, 11, false);
    /// let mut s = Solver::new(lat, Bgk::new(0.8)?, NoForce)?;
    /// s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::South)))?;
    /// s.add_boundary(Box::new(ZouHeWall::no_slip(Edge::North)))?;
    /// s.add_boundary(Box::new(ZouHeVelocity::parabolic(Edge::West, 0.05, &lat)))?;
    /// s.add_boundary(Box::new(ZouHePressure::new(Edge::East, 1.0)))?;
    /// let ramp = 100;
    /// for n in 1..=ramp {
    ///     // linear start-up of the inflow over `ramp` steps
    ///     s.boundary_mut::<ZouHeVelocity>(Edge::West).expect("a Zou–He inlet on the west edge")
    ///         .set_scale(n as f64 / ramp as f64)?;
    ///     s.step()?;
    /// }
    /// assert!(s.boundary_mut::<ZouHePressure>(Edge::West).is_none(), "wrong type: None");
    /// # Ok::<(), lbm_core::LbmError>(())
    /// ```
    pub fn boundary_mut<B: Boundary>(&mut self, edge: Edge) -> Option<&mut B> {
        let b = self.boundaries.iter_mut().find(|b| b.edge() == edge)?;
        let any: &mut dyn std::any::Any = b.as_mut();
        let b = any.downcast_mut::<B>()?;
        self.boundaries_ready = false;
        Some(b)
    }

    fn check_speed(&self, what: &'static str, speed: f64) -> Result<(), LbmError> {
        let mach = speed / CS2.sqrt();
        if !mach.is_finite() || mach > self.mach_limit {
            return Err(LbmError::MachNumber {
                what,
                speed,
                mach,
                limit: self.mach_limit,
            });
        }
        Ok(())
    }

    fn kind_of(&self, edge: Edge) -> Option<BoundaryKind> {
        self.boundaries
            .iter()
            .find(|b| b.edge() == edge)
            .map(|b| b.kind())
    }

    /// Check every edge of a non-periodic axis has a boundary, fix who owns the corners, and
    /// give each boundary its span of nodes. Called by [`Solver::step`] when needed.
    pub fn prepare_boundaries(&mut self) -> Result<(), LbmError> {
        if self.boundaries_ready {
            return Ok(());
        }
        let lat = self.lattice;
        for b in &self.boundaries {
            self.check_boundary_stability(b.as_ref())?;
            self.check_speed("boundary velocity", b.max_speed())?;
        }
        for edge in Edge::ALL {
            if !edge.on_periodic_axis(&lat) && self.kind_of(edge).is_none() {
                return Err(LbmError::MissingBoundary { edge });
            }
        }
        let both_closed = !lat.periodic_x && !lat.periodic_y;
        if both_closed {
            for edge in [Edge::South, Edge::North] {
                if self.kind_of(edge) == Some(BoundaryKind::Open) {
                    return Err(LbmError::BoundaryConflict {
                        name: "open boundary",
                        edge,
                        reason: "with both axes closed, the south and north edges must be walls \
                                 (they own the corners)",
                    });
                }
            }
        }
        let south_on_node = self.kind_of(Edge::South) == Some(BoundaryKind::OnNodeWall);
        let north_on_node = self.kind_of(Edge::North) == Some(BoundaryKind::OnNodeWall);
        for b in &mut self.boundaries {
            let edge = b.edge();
            let len = edge.len(&lat);
            let span = if edge.is_x_normal() {
                let start = usize::from(!lat.periodic_y && south_on_node);
                let end = len - usize::from(!lat.periodic_y && north_on_node);
                EdgeSpan {
                    start,
                    end,
                    corners: [false, false],
                }
            } else {
                let corners = both_closed && b.kind() == BoundaryKind::OnNodeWall;
                EdgeSpan {
                    start: 0,
                    end: len,
                    corners: [corners, corners],
                }
            };
            b.rebuild(&lat, span)?;
        }
        // y-normal edges first (they own corners), then x-normal ones.
        self.boundaries.sort_by_key(|b| b.edge().is_x_normal());
        self.boundaries_ready = true;
        Ok(())
    }

    /// Set every node to equilibrium f = f^eq(ρ, u) with `(ρ, u) = init(i, j)`; the body force
    /// is left as it is. Errors on a non-positive or non-finite density ([`LbmError::NonFinite`]), a
    /// density outside the band |ρ − 1| ≤ [`Solver::set_density_limit`]
    /// ([`LbmError::DensityDeviation`], naming the node), or a velocity beyond the Mach limit (the
    /// first offending node is named through the error's speed).
    pub fn initialize_equilibrium(
        &mut self,
        mut init: impl FnMut(usize, usize) -> (f64, Vec2),
    ) -> Result<(), LbmError> {
        let lat = self.lattice;
        for j in 0..lat.ny {
            for i in 0..lat.nx {
                let (rho, u) = init(i, j);
                if !(rho.is_finite() && rho > 0.0) {
                    return Err(LbmError::NonFinite {
                        step: self.step,
                        x: i,
                        y: j,
                    });
                }
                if (rho - 1.0).abs() > self.density_limit {
                    return Err(LbmError::DensityDeviation {
                        step: self.step,
                        x: i,
                        y: j,
                        rho,
                        limit: self.density_limit,
                    });
                }
                self.check_speed("initial velocity", u.norm())?;
                let mut f = [0.0; Q];
                equilibrium(rho, u.x, u.y, &mut f);
                self.pdfs.set_node(i, j, &f);
                let k = lat.index(i, j);
                self.rho[k] = rho;
                self.u[k] = u;
            }
        }
        Ok(())
    }

    /// One time step: fused collide–stream, periodic exchange, boundaries, periodic finiteness
    /// check. Returns [`LbmError::NonFinite`] with the step and node of the first bad value, or
    /// [`LbmError::MachNumber`] if the flow exceeded the Mach limit, when a check runs.
    pub fn step(&mut self) -> Result<(), LbmError> {
        self.prepare_boundaries()?;
        let prefetch = self.pdfs.storage_bytes() >= self.prefetch_min_bytes;
        match (self.pdfs.swapped, prefetch) {
            (true, true) => self.run_kernel::<true, true>(),
            (true, false) => self.run_kernel::<true, false>(),
            (false, true) => self.run_kernel::<false, true>(),
            (false, false) => self.run_kernel::<false, false>(),
        }
        self.pdfs.swapped = !self.pdfs.swapped;
        self.pdfs
            .exchange_periodic(self.lattice.periodic_x, self.lattice.periodic_y);
        for b in &mut self.boundaries {
            b.apply(&mut self.pdfs, &self.force, &self.lattice);
        }
        self.step += 1;
        if self.check_interval > 0 && self.step.is_multiple_of(self.check_interval) {
            self.check()?;
        }
        Ok(())
    }

    /// Run `n` steps, stopping at the first error.
    pub fn run(&mut self, n: u64) -> Result<(), LbmError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    fn run_kernel<const ODD: bool, const PREFETCH: bool>(&mut self) {
        let (nx, ny) = (self.lattice.nx, self.lattice.ny);
        let w = self.pdfs.stride();
        // Row of array k used by kernel row j is (j + 1 + dy_k), columns from (1 + dx_k).
        let off = |k: usize| -> (usize, usize) {
            if ODD {
                ((1 + C[k][1]) as usize, (X0 as i32 + C[k][0]) as usize)
            } else {
                (1, X0)
            }
        };
        let o: [(usize, usize); Q] = std::array::from_fn(off);
        let collision = self.collision;
        let isa = self.isa;
        let threads = self.effective_threads();
        let team = active_team(self.team.as_deref(), ny);
        let [d0, d1, d2, d3, d4, d5, d6, d7, d8] = self.pdfs.arrays_mut();
        let force = &self.force;
        macro_rules! call {
            ($r0:expr, $r1:expr, $r2:expr, $r3:expr, $r4:expr, $r5:expr, $r6:expr, $r7:expr, $r8:expr, $fr:expr) => {
                kernel::row_for::<C, F, ODD, PREFETCH>(
                    isa,
                    &collision,
                    &mut $r0[o[0].1..o[0].1 + nx],
                    &mut $r1[o[1].1..o[1].1 + nx],
                    &mut $r2[o[2].1..o[2].1 + nx],
                    &mut $r3[o[3].1..o[3].1 + nx],
                    &mut $r4[o[4].1..o[4].1 + nx],
                    &mut $r5[o[5].1..o[5].1 + nx],
                    &mut $r6[o[6].1..o[6].1 + nx],
                    &mut $r7[o[7].1..o[7].1 + nx],
                    &mut $r8[o[8].1..o[8].1 + nx],
                    $fr,
                )
            };
        }
        // the kernel rows of a block: array k's storage from the block's first row (shifted by o[k].0), and
        // the block's force rows
        let sweep = |a: &mut [&mut [f64]; Q], force_rows: &[Vec2]| {
            let [a0, a1, a2, a3, a4, a5, a6, a7, a8] = a;
            let mut it0 = a0.chunks_mut(w);
            let mut it1 = a1.chunks_mut(w);
            let mut it2 = a2.chunks_mut(w);
            let mut it3 = a3.chunks_mut(w);
            let mut it4 = a4.chunks_mut(w);
            let mut it5 = a5.chunks_mut(w);
            let mut it6 = a6.chunks_mut(w);
            let mut it7 = a7.chunks_mut(w);
            let mut it8 = a8.chunks_mut(w);
            for fr in force_rows.chunks(nx) {
                let (
                    Some(r0),
                    Some(r1),
                    Some(r2),
                    Some(r3),
                    Some(r4),
                    Some(r5),
                    Some(r6),
                    Some(r7),
                    Some(r8),
                ) = (
                    it0.next(),
                    it1.next(),
                    it2.next(),
                    it3.next(),
                    it4.next(),
                    it5.next(),
                    it6.next(),
                    it7.next(),
                    it8.next(),
                )
                else {
                    unreachable!("storage has ny + 2 rows")
                };
                call!(r0, r1, r2, r3, r4, r5, r6, r7, r8, fr);
            }
        };
        let mut from_first_row: [&mut [f64]; Q] = {
            let mut k = 0;
            [d0, d1, d2, d3, d4, d5, d6, d7, d8].map(|a| {
                let start = o[k].0 * w;
                k += 1;
                a.split_at_mut(start).1
            })
        };
        let force = &force[..nx * ny];
        if let Some(team) = team {
            let n = team.size();
            let mut parts: [Option<KernelBlock<'_>>; MAX_TEAM_SIZE] = std::array::from_fn(|_| None);
            let mut rest_force = force;
            for (p, part) in parts.iter_mut().take(n).enumerate() {
                let rows = block_rows(p, n, ny).len();
                let arrays = from_first_row.each_mut().map(|a| {
                    let (head, tail) = std::mem::take(a).split_at_mut(rows * w);
                    *a = tail;
                    head
                });
                let (fh, ft) = rest_force.split_at(rows * nx);
                rest_force = ft;
                *part = Some(KernelBlock { arrays, force: fh });
            }
            team.run_parts(&mut parts[..n], |_, block| {
                if let Some(b) = block {
                    sweep(&mut b.arrays, b.force);
                }
            });
            return;
        }
        match threads {
            Threads::Serial => sweep(&mut from_first_row, force),
            #[cfg(feature = "parallel")]
            Threads::Rayon => {
                use rayon::prelude::*;
                let min_rows = (16_384 / nx.max(1)).max(1);
                let [a0, a1, a2, a3, a4, a5, a6, a7, a8] = from_first_row;
                (
                    a0.par_chunks_mut(w).take(ny),
                    a1.par_chunks_mut(w).take(ny),
                    a2.par_chunks_mut(w).take(ny),
                    a3.par_chunks_mut(w).take(ny),
                    a4.par_chunks_mut(w).take(ny),
                    a5.par_chunks_mut(w).take(ny),
                    a6.par_chunks_mut(w).take(ny),
                    a7.par_chunks_mut(w).take(ny),
                    a8.par_chunks_mut(w).take(ny),
                    force.par_chunks(nx),
                )
                    .into_par_iter()
                    .with_min_len(min_rows)
                    .for_each(|(r0, r1, r2, r3, r4, r5, r6, r7, r8, fr)| {
                        call!(r0, r1, r2, r3, r4, r5, r6, r7, r8, fr);
                    });
            }
        }
    }

    /// Fill the density and velocity fields from the current populations and body force:
    /// ρ = Σ f_i, u = (Σ f_i e_i + s F)/ρ with s = `F::VELOCITY_SHIFT` (½ for Guo).
    pub fn compute_macroscopic(&mut self) {
        if self.pdfs.swapped {
            self.compute_macroscopic_impl::<true>();
        } else {
            self.compute_macroscopic_impl::<false>();
        }
    }

    fn compute_macroscopic_impl<const SWAPPED: bool>(&mut self) {
        let nx = self.lattice.nx;
        let w = self.pdfs.stride();
        let isa = self.isa;
        let threads = self.effective_threads();
        let data = self.pdfs.arrays();
        let force = &self.force;
        let row_slices = |j: usize| -> [&[f64]; Q] {
            std::array::from_fn(|k| {
                let (dy, dx) = if SWAPPED {
                    ((1 + C[k][1]) as usize, (X0 as i32 + C[k][0]) as usize)
                } else {
                    (1, X0)
                };
                let start = (j + dy) * w + dx;
                &data[k][start..start + nx]
            })
        };
        let fill = |j: usize, rr: &mut [f64], ur: &mut [Vec2]| {
            let fr = if F::ENABLED {
                &force[j * nx..(j + 1) * nx]
            } else {
                &force[..0]
            };
            kernel::moments_row_for::<F, SWAPPED>(isa, row_slices(j), fr, rr, ur);
        };
        if let Some(team) = active_team(self.team.as_deref(), self.lattice.ny) {
            let n = team.size();
            let ny = self.lattice.ny;
            let mut parts: [Option<MomentBlock<'_>>; MAX_TEAM_SIZE] = std::array::from_fn(|_| None);
            let (mut rho, mut u) = (&mut self.rho[..], &mut self.u[..]);
            for (p, part) in parts.iter_mut().take(n).enumerate() {
                let rows = block_rows(p, n, ny);
                let (rh, rt) = std::mem::take(&mut rho).split_at_mut(rows.len() * nx);
                let (uh, ut) = std::mem::take(&mut u).split_at_mut(rows.len() * nx);
                (rho, u) = (rt, ut);
                *part = Some((rows.start, rh, uh));
            }
            team.run_parts(&mut parts[..n], |_, block| {
                if let Some((j0, rb, ub)) = block {
                    for (jj, (rr, ur)) in rb.chunks_mut(nx).zip(ub.chunks_mut(nx)).enumerate() {
                        fill(*j0 + jj, rr, ur);
                    }
                }
            });
            return;
        }
        match threads {
            Threads::Serial => {
                for (j, (rr, ur)) in self
                    .rho
                    .chunks_mut(nx)
                    .zip(self.u.chunks_mut(nx))
                    .enumerate()
                {
                    fill(j, rr, ur);
                }
            }
            #[cfg(feature = "parallel")]
            Threads::Rayon => {
                use rayon::prelude::*;
                let min_rows = (16_384 / nx.max(1)).max(1);
                self.rho
                    .par_chunks_mut(nx)
                    .zip(self.u.par_chunks_mut(nx))
                    .enumerate()
                    .with_min_len(min_rows)
                    .for_each(|(j, (rr, ur))| fill(j, rr, ur));
            }
        }
    }

    /// Check every population is finite, every density positive and within the density band
    /// |ρ − 1| ≤ [`Solver::set_density_limit`], and every speed within the Mach limit; names the
    /// first offending node ([`LbmError::NonFinite`], [`LbmError::DensityDeviation`],
    /// [`LbmError::MachNumber`]).
    pub fn check(&self) -> Result<(), LbmError> {
        let lat = self.lattice;
        let limit = self.mach_limit * CS2.sqrt();
        for j in 0..lat.ny {
            for i in 0..lat.nx {
                let f = self.pdfs.node(i, j);
                let r: f64 = f.iter().sum();
                if !(r.is_finite() && r > 0.0) {
                    return Err(LbmError::NonFinite {
                        step: self.step,
                        x: i,
                        y: j,
                    });
                }
                if (r - 1.0).abs() > self.density_limit {
                    return Err(LbmError::DensityDeviation {
                        step: self.step,
                        x: i,
                        y: j,
                        rho: r,
                        limit: self.density_limit,
                    });
                }
                let jx = f[1] - f[3] + f[5] - f[6] - f[7] + f[8];
                let jy = f[2] - f[4] + f[5] + f[6] - f[7] - f[8];
                let speed = (jx * jx + jy * jy).sqrt() / r;
                if !speed.is_finite() {
                    return Err(LbmError::NonFinite {
                        step: self.step,
                        x: i,
                        y: j,
                    });
                }
                if speed > limit {
                    return Err(LbmError::MachNumber {
                        what: "flow velocity",
                        speed,
                        mach: speed / CS2.sqrt(),
                        limit: self.mach_limit,
                    });
                }
            }
        }
        Ok(())
    }

    /// Deviatoric (viscous) stress at node (i, j) from the non-equilibrium populations
    /// (docs/model.md §3.3; Krüger et al. 2017 §6.2):
    /// σ′ = −(1 − ω⁺/2) [Π^neq + ½(F u + u F)], Π^neq = Σ_i (f_i − f_i^eq) e_i e_i,
    /// with ρ, u (force-shifted) from the current populations and force. In Chapman–Enskog
    /// terms σ′ = ρν(∇u + ∇uᵀ).
    pub fn deviatoric_stress(&self, i: usize, j: usize) -> Matrix2<f64> {
        let f = self.pdfs.node(i, j);
        let rho: f64 = f.iter().sum();
        let fv = if F::ENABLED {
            self.force[self.lattice.index(i, j)]
        } else {
            Vec2::zeros()
        };
        let jx = f[1] - f[3] + f[5] - f[6] - f[7] + f[8];
        let jy = f[2] - f[4] + f[5] + f[6] - f[7] - f[8];
        let ux = (jx + F::VELOCITY_SHIFT * fv.x) / rho;
        let uy = (jy + F::VELOCITY_SHIFT * fv.y) / rho;
        let mut feq = [0.0; Q];
        equilibrium(rho, ux, uy, &mut feq);
        let mut pi = Matrix2::zeros();
        for q in 0..Q {
            let d = f[q] - feq[q];
            let (ex, ey) = (C[q][0] as f64, C[q][1] as f64);
            pi[(0, 0)] += d * ex * ex;
            pi[(0, 1)] += d * ex * ey;
            pi[(1, 1)] += d * ey * ey;
        }
        pi[(1, 0)] = pi[(0, 1)];
        let u = Vec2::new(ux, uy);
        let fu = (fv * u.transpose() + u * fv.transpose()) * 0.5;
        -(1.0 - 0.5 * self.collision.rates().even) * (pi + fu)
    }

    /// Pressure p = c_s² ρ at node (i, j) from the last computed density field.
    pub fn pressure(&self, i: usize, j: usize) -> f64 {
        CS2 * self.rho[self.lattice.index(i, j)]
    }

    /// Total mass Σ_nodes Σ_i f_i.
    pub fn mass(&self) -> f64 {
        let lat = self.lattice;
        (0..lat.ny)
            .map(|j| {
                (0..lat.nx)
                    .map(|i| self.pdfs.node(i, j).iter().sum::<f64>())
                    .sum::<f64>()
            })
            .sum()
    }

    /// Lattice shape.
    pub fn lattice(&self) -> Lattice {
        self.lattice
    }
    /// The collision operator.
    pub fn collision(&self) -> &C {
        &self.collision
    }
    /// The forcing scheme.
    pub fn forcing(&self) -> &F {
        &self.forcing
    }
    /// Kinematic viscosity ν = (τ − ½)/3 (lattice units).
    pub fn viscosity(&self) -> f64 {
        self.collision.viscosity()
    }
    /// Steps taken since construction (or since the restored checkpoint's origin).
    pub fn time_step(&self) -> u64 {
        self.step
    }
    /// Density field ρ (index `j·nx + i`) as of the last [`Solver::compute_macroscopic`].
    pub fn density(&self) -> &[f64] {
        &self.rho
    }
    /// Velocity field u (force-shifted) as of the last [`Solver::compute_macroscopic`].
    pub fn velocity(&self) -> &[Vec2] {
        &self.u
    }
    /// Body-force density field F (read by the next step; the caller clears and fills it).
    pub fn body_force(&self) -> &[Vec2] {
        &self.force
    }
    /// Mutable body-force density field.
    pub fn body_force_mut(&mut self) -> &mut [Vec2] {
        &mut self.force
    }
    /// Set the body force to zero everywhere.
    pub fn clear_body_force(&mut self) {
        self.force.fill(Vec2::zeros());
    }
    /// Sets the body force to `fill` everywhere and moves the velocity field to that force without reading the
    /// populations: wherever the force changes, `u ← u + s (fill − F)/ρ`, `s` the forcing's velocity shift
    /// (½ for Guo). The velocity `u = (Σ_i f_i c_i + s F)/ρ` is linear in F and ρ does not depend on it, so when
    /// ρ and u are the moments of the current populations under the current force (after
    /// [`Solver::compute_macroscopic`], with no population or force change since), the result equals setting the
    /// force and calling [`Solver::compute_macroscopic`] again, to round-off, for one pass over the force field
    /// instead of one over the populations. A coupled step uses it to get the velocity without the last step's
    /// immersed-boundary force (the unforced u* direct forcing starts from) from the force-shifted fields it
    /// computed after that step.
    pub fn reset_body_force_shifting_velocity(&mut self, fill: Vec2) {
        if !F::ENABLED {
            self.force.fill(fill);
            return;
        }
        let shift = |force: &mut [Vec2], u: &mut [Vec2], rho: &[f64]| {
            for ((f, u), r) in force.iter_mut().zip(u.iter_mut()).zip(rho) {
                if *f != fill {
                    *u += (fill - *f) * (F::VELOCITY_SHIFT / r);
                    *f = fill;
                }
            }
        };
        if let Some(team) = active_team(self.team.as_deref(), self.lattice.ny) {
            let (n, ny, nx) = (team.size(), self.lattice.ny, self.lattice.nx);
            let mut parts: [Option<ShiftBlock<'_>>; MAX_TEAM_SIZE] = std::array::from_fn(|_| None);
            let (mut f, mut u, mut r) = (&mut self.force[..], &mut self.u[..], &self.rho[..]);
            for (p, part) in parts.iter_mut().take(n).enumerate() {
                let len = block_rows(p, n, ny).len() * nx;
                let (fh, ft) = std::mem::take(&mut f).split_at_mut(len);
                let (uh, ut) = std::mem::take(&mut u).split_at_mut(len);
                let (rh, rt) = r.split_at(len);
                (f, u, r) = (ft, ut, rt);
                *part = Some((fh, uh, rh));
            }
            team.run_parts(&mut parts[..n], |_, block| {
                if let Some((f, u, r)) = block {
                    shift(f, u, r);
                }
            });
            return;
        }
        shift(&mut self.force, &mut self.u, &self.rho);
    }
    /// Disjoint borrows for one coupling pass: density and velocity to read, body force to write.
    pub fn coupling_fields(&mut self) -> (&[f64], &[Vec2], &mut [Vec2]) {
        (&self.rho, &self.u, &mut self.force)
    }
    /// The population storage (read-only).
    pub fn pdfs(&self) -> &PdfField {
        &self.pdfs
    }
    /// Post-streaming populations of node (i, j).
    pub fn populations(&self, i: usize, j: usize) -> [f64; Q] {
        self.pdfs.node(i, j)
    }
    /// Overwrite the post-streaming populations of node (i, j).
    pub fn set_populations(&mut self, i: usize, j: usize, f: &[f64; Q]) {
        self.pdfs.set_node(i, j, f);
    }

    /// A copy of the evolving state, for checkpoints.
    pub fn state(&self) -> SolverState {
        SolverState {
            lattice: self.lattice,
            step: self.step,
            pdfs: self.pdfs.clone(),
            force: self.force.clone(),
            rho: self.rho.clone(),
            u: self.u.clone(),
        }
    }

    /// Restore a state taken with [`Solver::state`] from a solver with the same lattice. The
    /// continuation is bitwise identical to the original run.
    pub fn restore_state(&mut self, state: SolverState) -> Result<(), LbmError> {
        let n = self.lattice.len();
        if state.lattice != self.lattice {
            return Err(LbmError::StateMismatch(format!(
                "lattice {:?} differs from the solver's {:?}",
                state.lattice, self.lattice
            )));
        }
        if state.force.len() != n
            || state.rho.len() != n
            || state.u.len() != n
            || !state.pdfs.fits(&self.lattice)
        {
            return Err(LbmError::StateMismatch(
                "field lengths differ from the lattice".into(),
            ));
        }
        self.step = state.step;
        // Copied into the existing storage, which keeps its huge-page backing (PdfField::new).
        self.pdfs.copy_from(&state.pdfs);
        self.force = state.force;
        self.rho = state.rho;
        self.u = state.u;
        Ok(())
    }
}

/// The team to split the rows over: one of more than one member, on a lattice of at least as many rows.
fn active_team(team: Option<&Team>, ny: usize) -> Option<&Team> {
    team.filter(|t| t.size() > 1 && ny >= t.size())
}

/// Rows of block `p` of `n` contiguous blocks of `ny` rows (sizes differ by at most one).
fn block_rows(p: usize, n: usize, ny: usize) -> std::ops::Range<usize> {
    p * ny / n..(p + 1) * ny / n
}

/// One team member's share of the collide–stream sweep: array k's storage from the block's first row (shifted
/// by the array's row offset) and the block's force rows.
struct KernelBlock<'a> {
    arrays: [&'a mut [f64]; Q],
    force: &'a [Vec2],
}

/// One team member's share of the moment pass: its first row, ρ and u of its rows.
type MomentBlock<'a> = (usize, &'a mut [f64], &'a mut [Vec2]);

/// One team member's share of the force reset: force, u and ρ of its rows.
type ShiftBlock<'a> = (&'a mut [Vec2], &'a mut [Vec2], &'a [f64]);
