//! [`Ibm`]: the support cache, interpolation, spreading, direct forcing and the body-level coupling pass.

use crate::epsilon::EpsilonSolver;
use crate::parallel::{MAX_PARTS, PartRunner, active, block, run_blocks};
use crate::{
    GridForceMut, GridShape, GridView, IbmError, Kernel, LagrangianBody, MAX_SUPPORT,
    MarkerForcing, Pt2, Stencil, Vec2,
};
use std::sync::Arc;

/// How marker forces are spread to the grid (docs/model.md §5.5; choice §10.4).
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Spreading {
    /// Vanella–Balaras / de Tullio: f_k += c_l φ_k(X_l) F_l with c_l = ds_l/Δx (melt_IBM `cfac = sur*h/celvol`).
    /// Exactly the transpose of interpolation scaled by c_l.
    #[default]
    Plain,
    /// Pinelli (2010) / Favier, Revell & Pinelli (2014): c_l = ε_l ds_l/Δx with ε from the marker system
    /// (module `epsilon`, solved with faer). Re-solved at [`Ibm::rebuild`] only when marker positions or lengths
    /// changed (so a fixed body pays once); the first solve for a new marker count allocates. Applies to
    /// velocity-prescribing (direct-forcing) markers only: in [`Ibm::couple`] force-prescribing markers are left out
    /// of the ε system and always spread with c_l = ds_l/Δx, so their total force is conserved.
    Epsilon,
}

/// Which velocity the direct forcing corrects, and so the factor γ in F_l = γ ρ_l (U^d_l − U_l)/Δt.
///
/// With Guo forcing the reported velocity is u = (Σ f_i e_i + F/2)/ρ (lbm-core).
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum DirectForcingScheme {
    /// γ = 2, the workspace default (docs/model.md §5.4, last paragraph \[derived\]). Pass as `GridView::u` the
    /// velocity of the current populations with the force already in the field at entry (for lbm-core: fill the
    /// other forces, `compute_macroscopic()`, then couple; with an empty field this is the unforced u*). The force
    /// then acts only through the Guo half-shift, and the velocity the fluid reports at the markers after forcing is
    /// u + Δf/(2ρ).
    #[default]
    HalfShift,
    /// γ = 1, predictor–corrector (Favier, Revell & Pinelli 2014; LUMA): pass as `GridView::u` the predicted
    /// velocity of an unforced collide-and-stream; the corrected step then changes the velocity by Δf/ρ. The
    /// caller restores the populations and re-runs the step with the force. lbm-core has no single predictor
    /// call: the prediction is [`Solver::state`], an unforced [`Solver::step`] and
    /// [`Solver::compute_macroscopic`]; the correction is [`Solver::restore_state`], the force written into
    /// [`Solver::body_force_mut`] and the step again (twice the cost of a step, and a state copy):
    ///
    /// ```
    /// use ibm_mls::{DirectForcingScheme, GridForceMut, GridShape, GridView, Ibm, IbmConfig, MlsExponential,
    ///               Pt2, Vec2};
    /// use lbm_core::{Bgk, Guo, Lattice, Solver};
    /// # fn main() -> Result<(), Box<dyn std::error::Error>> {
    /// let (nx, ny) = (16, 12);
    /// let shape = GridShape { nx, ny, periodic_x: true, periodic_y: true };
    /// let mut s = Solver::new(Lattice::periodic(nx, ny), Bgk::new(0.8)?, Guo)?;
    /// s.initialize_equilibrium(|_, _| (1.0, Vec2::new(0.02, 0.0)))?;
    /// let cfg = IbmConfig { scheme: DirectForcingScheme::PredictorCorrector, ..IbmConfig::default() };
    /// let mut ibm = Ibm::new(MlsExponential::default(), cfg)?;
    /// ibm.rebuild(&[Pt2::new(8.0, 6.0)], &[1.0], shape)?;     // one marker held at rest
    ///
    /// // Predictor: an unforced step from a saved state.
    /// let saved = s.state();
    /// s.clear_body_force();
    /// s.step()?;
    /// s.compute_macroscopic();
    /// let at = |v: &[Vec2]| v[6 * nx + 8].x;                   // u_x at the marker's node
    /// let predicted = at(s.velocity());
    /// let mut force = vec![Vec2::zeros(); nx * ny];
    /// let grid = GridView { shape, rho: s.density(), u: s.velocity() };
    /// ibm.direct_forcing(&[Vec2::zeros()], &grid, &mut GridForceMut { shape, force: &mut force })?;
    ///
    /// // Corrector: back to the saved populations, the same step with the force.
    /// s.restore_state(saved)?;
    /// s.body_force_mut().copy_from_slice(&force);
    /// s.step()?;
    /// s.compute_macroscopic();
    /// let corrected = at(s.velocity());
    /// assert!(corrected < 0.9 * predicted, "the corrected step slows the fluid at the marker");
    /// # Ok(()) }
    /// ```
    ///
    /// [`Solver::state`]: https://docs.rs/lbm-core/latest/lbm_core/struct.Solver.html#method.state
    /// [`Solver::step`]: https://docs.rs/lbm-core/latest/lbm_core/struct.Solver.html#method.step
    /// [`Solver::compute_macroscopic`]: https://docs.rs/lbm-core/latest/lbm_core/struct.Solver.html#method.compute_macroscopic
    /// [`Solver::restore_state`]: https://docs.rs/lbm-core/latest/lbm_core/struct.Solver.html#method.restore_state
    /// [`Solver::body_force_mut`]: https://docs.rs/lbm-core/latest/lbm_core/struct.Solver.html#method.body_force_mut
    PredictorCorrector,
}

impl DirectForcingScheme {
    /// The factor γ: 2 for [`DirectForcingScheme::HalfShift`], 1 for [`DirectForcingScheme::PredictorCorrector`].
    pub fn gamma(self) -> f64 {
        match self {
            Self::HalfShift => 2.0,
            Self::PredictorCorrector => 1.0,
        }
    }
}

/// Parameters of an [`Ibm`].
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IbmConfig {
    /// Spreading coefficient: plain ds/Δx (default) or ε-corrected.
    pub spreading: Spreading,
    /// Direct-forcing scheme (γ = 2 half-shift, default; or γ = 1 predictor–corrector).
    pub scheme: DirectForcingScheme,
    /// Multi-direct forcing iterations (Luo et al. 2007; Breugem 2012), ≥ 1, default 1: each repeats
    /// U^(k) = I\[u + Δf^(k)/(γρ)\], F += γρ(U^d − U^(k)), Δf += S(F increment). More iterations lower the no-slip
    /// residual at the cost of one interpolation and one spreading each (an accuracy/cost knob).
    pub iterations: usize,
}

impl Default for IbmConfig {
    fn default() -> Self {
        Self {
            spreading: Spreading::Plain,
            scheme: DirectForcingScheme::HalfShift,
            iterations: 1,
        }
    }
}

impl IbmConfig {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), IbmError> {
        if self.iterations == 0 || self.iterations > 1000 {
            return Err(IbmError::InvalidParameter {
                name: "IbmConfig::iterations",
                value: self.iterations as f64,
                accepted: "1 <= iterations <= 1000",
            });
        }
        Ok(())
    }
}

/// Diagnostics of one forcing pass.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ForcingReport {
    /// Markers with prescribed velocity.
    pub velocity_markers: usize,
    /// Markers with prescribed force.
    pub force_markers: usize,
    /// max_l |U_l − U^d_l| \[lu\] over velocity markers after the last iteration, with U_l the post-force velocity.
    pub max_slip: f64,
    /// RMS of |U_l − U^d_l| \[lu\] over velocity markers after the last iteration.
    pub rms_slip: f64,
    /// Σ_l c_l F_l Δx \[lu\]: total force put into the fluid this pass (= Σ_k f_k Δx² added to the field).
    pub total_force_on_fluid: Vec2,
}

#[derive(Debug, Clone, Copy)]
struct BodySlot {
    start: usize,
    len: usize,
    velocity: bool,
}

/// Immersed-boundary transfer for a set of markers with kernel `K` (MLS by default in the workspace).
///
/// Holds the support cache (stencil per marker), the spreading coefficients c_l and all scratch buffers; after the
/// first steps with a given marker count nothing allocates (except [`Spreading::Epsilon`] re-solves, see there).
///
/// Anatomy of one step (see [`Ibm::couple`]): rebuild the cache from the marker positions, spread force-prescribing
/// bodies, direct-force velocity-prescribing bodies, hand the post-force velocities and reactions to the bodies.
///
/// Sign convention: marker forces F_l and the grid field f are forces **on the fluid**; the force on a body is the
/// opposite, −c_l F_l Δx per marker ([`Ibm::reactions_into`]).
#[derive(Debug)]
pub struct Ibm<K: Kernel> {
    kernel: K,
    config: IbmConfig,
    shape: Option<GridShape>,
    positions: Vec<Pt2>,
    ds: Vec<f64>,
    stencils: Vec<Stencil>,
    coeff: Vec<f64>,
    eps: EpsilonSolver,
    eps_positions: Vec<Pt2>,
    eps_ds: Vec<f64>,
    eps_coeff: Vec<f64>,
    eps_mask: Vec<bool>,
    eps_valid: bool,
    velocity_marker: Vec<bool>,
    desired: Vec<Vec2>,
    force: Vec<Vec2>,
    rho_m: Vec<f64>,
    u_m: Vec<Vec2>,
    entry: Vec<Vec2>,
    spread: Vec<Vec2>,
    bodies: Vec<BodySlot>,
    runner: Option<Arc<dyn PartRunner>>,
}

impl<K: Kernel> Ibm<K> {
    /// A new transfer operator with kernel `kernel` and parameters `config` (validated).
    pub fn new(kernel: K, config: IbmConfig) -> Result<Self, IbmError> {
        config.validate()?;
        Ok(Self {
            kernel,
            config,
            shape: None,
            positions: Vec::new(),
            ds: Vec::new(),
            stencils: Vec::new(),
            coeff: Vec::new(),
            eps: EpsilonSolver::default(),
            eps_positions: Vec::new(),
            eps_ds: Vec::new(),
            eps_coeff: Vec::new(),
            eps_mask: Vec::new(),
            eps_valid: false,
            velocity_marker: Vec::new(),
            desired: Vec::new(),
            force: Vec::new(),
            rho_m: Vec::new(),
            u_m: Vec::new(),
            entry: Vec::new(),
            spread: Vec::new(),
            bodies: Vec::new(),
            runner: None,
        })
    }

    /// Splits the per-marker stencil build of [`Ibm::couple`] and [`Ibm::rebuild`] over `runner`'s parts
    /// (contiguous blocks of markers; None: one thread, the default). The stencils, and so every result, are
    /// bitwise those of one thread (`tests/parallel_build.rs`). Pays off when the build is a large share of a
    /// step and the runner's threads are already awake (a spinning team).
    pub fn set_runner(&mut self, runner: Option<Arc<dyn PartRunner>>) {
        self.runner = runner;
    }

    /// The runner of [`Ibm::set_runner`], if any.
    pub fn runner(&self) -> Option<&Arc<dyn PartRunner>> {
        self.runner.as_ref()
    }

    /// The kernel.
    pub fn kernel(&self) -> &K {
        &self.kernel
    }

    /// The parameters.
    pub fn config(&self) -> &IbmConfig {
        &self.config
    }

    /// Number of markers in the cache.
    pub fn len(&self) -> usize {
        self.stencils.len()
    }

    /// Whether the cache holds no markers.
    pub fn is_empty(&self) -> bool {
        self.stencils.is_empty()
    }

    /// The cached stencils, one per marker.
    pub fn stencils(&self) -> &[Stencil] {
        &self.stencils
    }

    /// Spreading coefficients c_l \[dimensionless\] (ds_l/Δx, or ε_l ds_l/Δx).
    pub fn coefficients(&self) -> &[f64] {
        &self.coeff
    }

    /// Marker force densities F_l \[lu\] of the last forcing pass (force on the fluid per unit volume).
    pub fn marker_forces(&self) -> &[Vec2] {
        &self.force
    }

    /// Post-force marker velocities U_l \[lu\] of the last forcing pass.
    pub fn marker_velocities(&self) -> &[Vec2] {
        &self.u_m
    }

    /// Rebuilds the support cache for markers at `positions` \[lu\] with element lengths `ds` \[lu\] on `shape`.
    /// Call once per step (after the markers moved), before interpolating or spreading.
    ///
    /// Errors: length mismatch, non-positive ds, a grid too small for the kernel, a marker outside the domain,
    /// an ill-conditioned MLS moment matrix (naming the marker and its position), or a singular ε system.
    pub fn rebuild(
        &mut self,
        positions: &[Pt2],
        ds: &[f64],
        shape: GridShape,
    ) -> Result<(), IbmError> {
        if ds.len() != positions.len() {
            return Err(IbmError::LengthMismatch {
                what: "ds",
                got: ds.len(),
                expected: positions.len(),
            });
        }
        shape.validate(K::WIDTH, K::NAME)?;
        for (l, &d) in ds.iter().enumerate() {
            if !(d.is_finite() && d > 0.0) {
                return Err(IbmError::InvalidElementLength { index: l, ds: d });
            }
        }
        self.positions.clear();
        self.positions.extend_from_slice(positions);
        self.ds.clear();
        self.ds.extend_from_slice(ds);
        self.velocity_marker.clear();
        self.velocity_marker.resize(positions.len(), true);
        self.rebuild_cached(shape)
    }

    /// Rebuilds from `self.positions` and `self.ds` (already validated lengths).
    fn rebuild_cached(&mut self, shape: GridShape) -> Result<(), IbmError> {
        self.shape = None;
        self.stencils
            .resize(self.positions.len(), Stencil::default());
        build_stencils(
            &self.kernel,
            self.runner.as_deref(),
            &self.positions,
            &mut self.stencils,
            &shape,
        )?;
        self.coeff.clear();
        self.coeff.extend_from_slice(&self.ds);
        if self.config.spreading == Spreading::Epsilon {
            let same = self.eps_valid
                && self.eps_positions == self.positions
                && self.eps_ds == self.ds
                && self.eps_mask == self.velocity_marker;
            if same {
                self.coeff.copy_from_slice(&self.eps_coeff);
            } else {
                self.eps_valid = false;
                self.eps
                    .solve(&self.stencils, Some(&self.velocity_marker), &mut self.coeff)?;
                self.eps_mask.clone_from(&self.velocity_marker);
                self.eps_positions.clone_from(&self.positions);
                self.eps_ds.clone_from(&self.ds);
                self.eps_coeff.clone_from(&self.coeff);
                self.eps_valid = true;
            }
        }
        self.shape = Some(shape);
        Ok(())
    }

    fn cached_shape(&self, shape: &GridShape, markers: usize) -> Result<(), IbmError> {
        match self.shape {
            Some(s) if s == *shape && markers == self.stencils.len() => Ok(()),
            Some(s) if s != *shape => Err(IbmError::InvalidParameter {
                name: "grid shape (differs from the one given to rebuild)",
                value: (shape.nx * shape.ny) as f64,
                accepted: "the shape given to the last rebuild()",
            }),
            _ => Err(IbmError::StaleCache {
                cached: self.stencils.len(),
                asked: markers,
            }),
        }
    }

    /// Interpolates a vector field at the cached markers: `out\[l\] = Σ_k φ_k(X_l) field\[k\]` (docs/model.md §5.3).
    /// Overwrites `out`. Units: those of the field.
    pub fn interpolate_vector_into(
        &self,
        shape: &GridShape,
        field: &[Vec2],
        out: &mut [Vec2],
    ) -> Result<(), IbmError> {
        self.cached_shape(shape, out.len())?;
        check_len("field", field.len(), shape.len())?;
        for (o, s) in out.iter_mut().zip(&self.stencils) {
            *o = s
                .iter()
                .fold(Vec2::zeros(), |acc, (k, p)| acc + field[k] * p);
        }
        Ok(())
    }

    /// Interpolates a scalar field at the cached markers: `out\[l\] = Σ_k φ_k(X_l) field\[k\]`. Overwrites `out`.
    pub fn interpolate_scalar_into(
        &self,
        shape: &GridShape,
        field: &[f64],
        out: &mut [f64],
    ) -> Result<(), IbmError> {
        self.cached_shape(shape, out.len())?;
        check_len("field", field.len(), shape.len())?;
        for (o, s) in out.iter_mut().zip(&self.stencils) {
            *o = s.iter().fold(0.0, |acc, (k, p)| acc + field[k] * p);
        }
        Ok(())
    }

    /// Spreads marker force densities F_l \[lu\] to the grid: `f_k += Σ_l c_l φ_k(X_l) F_l` (docs/model.md §5.5), the
    /// exact transpose of interpolation scaled by c_l. Adds to the field, never overwrites.
    ///
    /// Conservation: Σ_k f_k Δx² = Σ_l c_l F_l Δx; adjointness: Σ_l c_l U_l·F_l = Σ_k u_k·f_k for U = I\[u\].
    pub fn spread_into(&self, forces: &[Vec2], out: &mut GridForceMut<'_>) -> Result<(), IbmError> {
        out.validate()?;
        self.cached_shape(&out.shape, forces.len())?;
        for ((s, &c), f) in self.stencils.iter().zip(&self.coeff).zip(forces) {
            let cf = f * c;
            for (k, p) in s.iter() {
                out.force[k] += cf * p;
            }
        }
        Ok(())
    }

    /// Direct forcing of all cached markers towards the desired velocities `desired` \[lu\] (docs/model.md §5.4):
    /// F_l = γ ρ_l (U^d_l − U_l), spread with [`Ibm::spread_into`], repeated `config.iterations` times
    /// (multi-direct), where U_l = Σ_k φ_k (u_k + Δf_k/(γ ρ_k)) and Δf is what this call added to the field.
    ///
    /// Adds to `force`. The marker forces (on the fluid) and the post-force velocities are kept
    /// ([`Ibm::marker_forces`], [`Ibm::marker_velocities`]); the force on the body is their opposite
    /// ([`Ibm::reactions_into`]). See [`DirectForcingScheme`] for which `grid.u` to pass.
    ///
    /// Treats every cached marker as velocity-prescribing: call it after [`Ibm::rebuild`] (not after
    /// [`Ibm::couple`], whose ε coefficients may leave force markers out).
    pub fn direct_forcing(
        &mut self,
        desired: &[Vec2],
        grid: &GridView<'_>,
        force: &mut GridForceMut<'_>,
    ) -> Result<ForcingReport, IbmError> {
        let n = self.stencils.len();
        check_len("desired", desired.len(), n)?;
        self.velocity_marker.clear();
        self.velocity_marker.resize(n, true);
        self.desired.clear();
        self.desired.extend_from_slice(desired);
        self.force.clear();
        self.force.resize(n, Vec2::zeros());
        self.forcing_pass(grid, force)
    }

    /// One coupled forcing pass over `bodies` (the body-level entry point, once per step).
    ///
    /// 1. Rebuild the support cache from all bodies' markers (concatenated in order).
    /// 2. Snapshot the force field at the supports, interpolate ρ at the markers.
    /// 3. Spread the forces of [`MarkerForcing::Force`] bodies (membranes).
    /// 4. Direct-force the [`MarkerForcing::Velocity`] bodies (rigid, fixed), `config.iterations` times; the velocity
    ///    they correct already includes step 3's forces.
    /// 5. Give every body its post-force velocities U_l = I\[u + Δf/(γρ)\] (the velocity the fluid will report at its
    ///    markers), and velocity bodies their reactions −c_l F_l (force on the body).
    ///
    /// Adds to `force`; the caller clears it once per step before adding drives. Allocation-free once the buffers
    /// have grown to the marker count.
    ///
    /// Generic over the body type: a slice of one concrete body type (an enum over a scene's body kinds, say)
    /// is coupled with static dispatch and no per-step list of references; `&mut [&mut dyn LagrangianBody]`
    /// works too (through the blanket impl for `&mut B`).
    pub fn couple<B: LagrangianBody>(
        &mut self,
        bodies: &mut [B],
        grid: &GridView<'_>,
        force: &mut GridForceMut<'_>,
    ) -> Result<ForcingReport, IbmError> {
        grid.validate()?;
        self.bodies.clear();
        let mut total = 0;
        for b in bodies.iter() {
            let len = b.marker_positions().len();
            if b.marker_weights().len() != len {
                return Err(IbmError::LengthMismatch {
                    what: "marker_weights",
                    got: b.marker_weights().len(),
                    expected: len,
                });
            }
            let (velocity, given) = match b.forcing() {
                MarkerForcing::Velocity(v) => (true, v.len()),
                MarkerForcing::Force(f) => (false, f.len()),
            };
            check_len("forcing()", given, len)?;
            self.bodies.push(BodySlot {
                start: total,
                len,
                velocity,
            });
            total += len;
        }
        // Concatenate positions and lengths into the scratch, then rebuild from it.
        shape_ok(&grid.shape, K::WIDTH, K::NAME)?;
        self.positions.clear();
        self.ds.clear();
        self.velocity_marker.clear();
        self.desired.clear();
        self.force.clear();
        for (b, slot) in bodies.iter().zip(&self.bodies) {
            self.positions.extend_from_slice(b.marker_positions());
            self.ds.extend_from_slice(b.marker_weights());
            self.velocity_marker
                .extend(std::iter::repeat_n(slot.velocity, slot.len));
            match b.forcing() {
                MarkerForcing::Velocity(v) => {
                    self.desired.extend_from_slice(v);
                    self.force
                        .extend(std::iter::repeat_n(Vec2::zeros(), slot.len));
                }
                MarkerForcing::Force(f) => {
                    self.desired
                        .extend(std::iter::repeat_n(Vec2::zeros(), slot.len));
                    self.force.extend_from_slice(f);
                }
            }
        }
        for (l, &d) in self.ds.iter().enumerate() {
            if !(d.is_finite() && d > 0.0) {
                return Err(IbmError::InvalidElementLength { index: l, ds: d });
            }
        }
        self.rebuild_cached(grid.shape)?;
        let report = self.forcing_pass(grid, force)?;
        for (b, slot) in bodies.iter_mut().zip(&self.bodies) {
            let range = slot.start..slot.start + slot.len;
            b.receive_velocities(&self.u_m[range.clone()]);
            if slot.velocity {
                // Reuse rho_m as no longer needed? Keep a separate pass: write reactions into `entry` scratch head.
                for l in range.clone() {
                    self.entry[l - slot.start] = -self.force[l] * self.coeff[l];
                }
                b.receive_forces(&self.entry[..slot.len]);
            }
        }
        Ok(report)
    }

    /// Interpolates `grid.u` at the markers of body `body` (its index in the list given to the last
    /// [`Ibm::couple`]) with the stencils built there: `out[l] = Σ_k φ_k(X_l) u_k`, bitwise what
    /// [`crate::sample_velocity`] gives at the same positions, without building the MLS stencils again. A body that
    /// is advected with the velocity at its force markers (explicit coupling) then builds one stencil per marker
    /// per step, shared by the spreading and the next step's interpolation.
    ///
    /// Returns `Ok(false)` and leaves `out` unchanged when the cache does not hold these markers — no couple yet,
    /// another body count or grid shape, or `positions` not exactly the markers the stencils were built at (the
    /// body moved since): the caller then samples with [`crate::sample_velocity`].
    ///
    /// # Errors
    /// [`IbmError::LengthMismatch`] if `out` and `positions` differ in length; those of [`GridView::validate`].
    pub fn interpolate_at_markers(
        &self,
        body: usize,
        positions: &[Pt2],
        grid: &GridView<'_>,
        out: &mut [Vec2],
    ) -> Result<bool, IbmError> {
        check_len("interpolation out", out.len(), positions.len())?;
        grid.validate()?;
        let Some(slot) = self.bodies.get(body) else {
            return Ok(false);
        };
        if self.shape != Some(grid.shape)
            || slot.len != positions.len()
            || self.stencils.len() < slot.start + slot.len
            || self.positions[slot.start..slot.start + slot.len] != *positions
        {
            return Ok(false);
        }
        for (o, st) in out
            .iter_mut()
            .zip(&self.stencils[slot.start..slot.start + slot.len])
        {
            *o = st.iter().fold(Vec2::zeros(), |u, (k, p)| u + grid.u[k] * p);
        }
        Ok(true)
    }

    /// Writes the direct-forcing reaction per marker, the force **on the body** −c_l F_l Δx [lu force per unit
    /// depth], of the last forcing pass into `out` (overwrites). For force-prescribing markers this is the force the
    /// body exerts on the fluid with the opposite sign.
    ///
    /// Their sum is the body load by the reaction method; for a moving body add the rate of change of the momentum
    /// of the fluid enclosed by it (not done here; zero for a fixed body in steady flow).
    pub fn reactions_into(&self, out: &mut [Vec2]) -> Result<(), IbmError> {
        check_len("reactions out", out.len(), self.force.len())?;
        for ((o, f), c) in out.iter_mut().zip(&self.force).zip(&self.coeff) {
            *o = -f * *c;
        }
        Ok(())
    }

    fn forcing_pass(
        &mut self,
        grid: &GridView<'_>,
        force: &mut GridForceMut<'_>,
    ) -> Result<ForcingReport, IbmError> {
        grid.validate()?;
        force.validate()?;
        let n = self.stencils.len();
        self.cached_shape(&grid.shape, n)?;
        if force.shape != grid.shape {
            return Err(IbmError::InvalidParameter {
                name: "GridForceMut::shape (differs from GridView::shape)",
                value: (force.shape.nx * force.shape.ny) as f64,
                accepted: "the same shape as the GridView",
            });
        }
        let gamma = self.config.scheme.gamma();
        let inv_gamma = 1.0 / gamma;
        let runner = self.runner.as_deref();
        // Snapshot of the field at the supports, and ρ at the markers (by blocks of markers on a runner).
        self.entry.resize(n * MAX_SUPPORT, Vec2::zeros());
        self.rho_m.resize(n, 0.0);
        self.u_m.resize(n, Vec2::zeros());
        self.spread.resize(n, Vec2::zeros());
        snapshot(
            runner,
            &self.stencils,
            grid,
            force.force,
            &mut self.entry,
            &mut self.rho_m,
        )?;
        let mut report = ForcingReport::default();
        // Force-prescribing markers first: the values to spread, then one spreading pass.
        for l in 0..n {
            if self.velocity_marker[l] {
                report.velocity_markers += 1;
                continue;
            }
            report.force_markers += 1;
            let cf = self.force[l] * self.coeff[l];
            if !(cf.x.is_finite() && cf.y.is_finite()) {
                return Err(IbmError::NonFinite {
                    what: "marker force",
                    index: l,
                });
            }
            self.spread[l] = cf;
        }
        if report.force_markers > 0 {
            spread(
                runner,
                grid.shape,
                &self.stencils,
                &self.velocity_marker,
                false,
                &self.spread,
                force.force,
            );
        }
        if report.velocity_markers > 0 {
            for _ in 0..self.config.iterations {
                // Jacobi sweep: all corrections from the same field, then spread.
                post_velocities(
                    runner,
                    &self.stencils,
                    &self.entry,
                    grid,
                    force.force,
                    inv_gamma,
                    Some(&self.velocity_marker),
                    &mut self.u_m,
                );
                for l in 0..n {
                    if !self.velocity_marker[l] {
                        continue;
                    }
                    let df = (self.desired[l] - self.u_m[l]) * (gamma * self.rho_m[l]);
                    if !(df.x.is_finite() && df.y.is_finite()) {
                        return Err(IbmError::NonFinite {
                            what: "direct-forcing marker force",
                            index: l,
                        });
                    }
                    self.force[l] += df;
                    self.spread[l] = df * self.coeff[l];
                }
                spread(
                    runner,
                    grid.shape,
                    &self.stencils,
                    &self.velocity_marker,
                    true,
                    &self.spread,
                    force.force,
                );
            }
        }
        // Post-force velocities and slip.
        post_velocities(
            runner,
            &self.stencils,
            &self.entry,
            grid,
            force.force,
            inv_gamma,
            None,
            &mut self.u_m,
        );
        let (mut max_slip, mut sum2) = (0.0f64, 0.0);
        for l in 0..n {
            report.total_force_on_fluid += self.force[l] * self.coeff[l];
            if self.velocity_marker[l] {
                let slip = (self.u_m[l] - self.desired[l]).norm();
                max_slip = max_slip.max(slip);
                sum2 += slip * slip;
            }
        }
        report.max_slip = max_slip;
        report.rms_slip = if report.velocity_markers > 0 {
            (sum2 / report.velocity_markers as f64).sqrt()
        } else {
            0.0
        };
        Ok(report)
    }
}

/// The post-force velocity at marker `l`: `Σ_k φ_k (u_k + (f_k − f⁰_k)/(γρ_k))`, with `f⁰` the force field at the
/// supports before this pass (`entry`).
fn post_velocity(
    s: &Stencil,
    entry: &[Vec2],
    grid: &GridView<'_>,
    field: &[Vec2],
    inv_gamma: f64,
) -> Vec2 {
    s.iter()
        .zip(entry)
        .fold(Vec2::zeros(), |acc, ((k, p), f0)| {
            acc + (grid.u[k] + (field[k] - f0) * (inv_gamma / grid.rho[k])) * p
        })
}

/// Copies the force field at every marker's support into `entry` and interpolates ρ at the markers into `rho_m`;
/// in blocks of markers over `runner` when there is one. Errors name the lowest-numbered bad marker.
fn snapshot(
    runner: Option<&dyn PartRunner>,
    stencils: &[Stencil],
    grid: &GridView<'_>,
    field: &[Vec2],
    entry: &mut [Vec2],
    rho_m: &mut [f64],
) -> Result<(), IbmError> {
    let serial = |l0: usize, entry: &mut [Vec2], rho_m: &mut [f64]| -> Result<(), IbmError> {
        for (i, (rm, e)) in rho_m
            .iter_mut()
            .zip(entry.chunks_mut(MAX_SUPPORT))
            .enumerate()
        {
            let l = l0 + i;
            let mut rho = 0.0;
            for (j, (k, p)) in stencils[l].iter().enumerate() {
                e[j] = field[k];
                let r = grid.rho[k];
                if !(r.is_finite() && r > 0.0) {
                    return Err(IbmError::NonFinite {
                        what: "grid density at a support node",
                        index: l,
                    });
                }
                rho += r * p;
            }
            if !(rho.is_finite() && rho > 0.0) {
                return Err(IbmError::NonFinite {
                    what: "interpolated density",
                    index: l,
                });
            }
            *rm = rho;
        }
        Ok(())
    };
    let n = stencils.len();
    let Some((runner, parts)) = active(runner, n) else {
        return serial(0, entry, rho_m);
    };
    let mut blocks: [Option<SnapshotBlock<'_>>; MAX_PARTS] = std::array::from_fn(|_| None);
    let (mut e_rest, mut r_rest) = (entry, rho_m);
    for (p, b) in blocks.iter_mut().take(parts).enumerate() {
        let r = block(p, parts, n);
        let (eh, et) = std::mem::take(&mut e_rest).split_at_mut(r.len() * MAX_SUPPORT);
        let (rh, rt) = std::mem::take(&mut r_rest).split_at_mut(r.len());
        (e_rest, r_rest) = (et, rt);
        *b = Some((r.start, eh, rh));
    }
    run_blocks(runner, blocks, &|(l0, e, r)| serial(l0, e, r))
}

/// The post-force velocity of every marker (of the markers with `mask[l]` when given) into `u_m`; in blocks of
/// markers over `runner` when there is one.
#[allow(clippy::too_many_arguments)]
fn post_velocities(
    runner: Option<&dyn PartRunner>,
    stencils: &[Stencil],
    entry: &[Vec2],
    grid: &GridView<'_>,
    field: &[Vec2],
    inv_gamma: f64,
    mask: Option<&[bool]>,
    u_m: &mut [Vec2],
) {
    let serial = |l0: usize, u: &mut [Vec2]| -> Result<(), IbmError> {
        for (i, o) in u.iter_mut().enumerate() {
            let l = l0 + i;
            if mask.is_some_and(|m| !m[l]) {
                continue;
            }
            let s = &stencils[l];
            let e = &entry[l * MAX_SUPPORT..l * MAX_SUPPORT + s.len()];
            *o = post_velocity(s, e, grid, field, inv_gamma);
        }
        Ok(())
    };
    let n = stencils.len();
    let result = match active(runner, n) {
        None => serial(0, u_m),
        Some((runner, parts)) => {
            let mut blocks: [Option<(usize, &mut [Vec2])>; MAX_PARTS] =
                std::array::from_fn(|_| None);
            let mut rest = u_m;
            for (p, b) in blocks.iter_mut().take(parts).enumerate() {
                let r = block(p, parts, n);
                let (h, t) = std::mem::take(&mut rest).split_at_mut(r.len());
                rest = t;
                *b = Some((r.start, h));
            }
            run_blocks(runner, blocks, &|(l0, u)| serial(l0, u))
        }
    };
    debug_assert!(result.is_ok(), "the velocity interpolation has no error");
}

/// Adds `Σ_l φ_k(X_l) cf_l` to the force field for the markers with `mask[l] == velocity` (force-prescribing
/// markers with `velocity = false`, velocity markers with `true`), marker by marker in index order at every
/// node. On a runner the field is split into blocks of rows, one per part, and each part adds, in the same
/// marker order, the contributions that fall in its rows: every node's sum is bitwise that of one thread.
fn spread(
    runner: Option<&dyn PartRunner>,
    shape: GridShape,
    stencils: &[Stencil],
    mask: &[bool],
    velocity: bool,
    cf: &[Vec2],
    field: &mut [Vec2],
) {
    let serial = |k0: usize, out: &mut [Vec2]| -> Result<(), IbmError> {
        let whole = k0 == 0 && out.len() == shape.nx * shape.ny;
        for (l, s) in stencils.iter().enumerate() {
            if mask[l] != velocity {
                continue;
            }
            let c = cf[l];
            if whole {
                for (k, p) in s.iter() {
                    out[k] += c * p;
                }
            } else {
                for (k, p) in s.iter() {
                    if let Some(o) = k.checked_sub(k0).and_then(|i| out.get_mut(i)) {
                        *o += c * p;
                    }
                }
            }
        }
        Ok(())
    };
    let result = match active(runner, shape.ny) {
        None => serial(0, field),
        Some((runner, parts)) => {
            let mut blocks: [Option<(usize, &mut [Vec2])>; MAX_PARTS] =
                std::array::from_fn(|_| None);
            let mut rest = field;
            for (p, b) in blocks.iter_mut().take(parts).enumerate() {
                let rows = block(p, parts, shape.ny);
                let (h, t) = std::mem::take(&mut rest).split_at_mut(rows.len() * shape.nx);
                rest = t;
                *b = Some((rows.start * shape.nx, h));
            }
            run_blocks(runner, blocks, &|(k0, out)| serial(k0, out))
        }
    };
    debug_assert!(result.is_ok(), "spreading has no error");
}

fn shape_ok(shape: &GridShape, width: usize, name: &'static str) -> Result<(), IbmError> {
    shape.validate(width, name)
}

#[inline]
pub(crate) fn check_len(what: &'static str, got: usize, expected: usize) -> Result<(), IbmError> {
    if got != expected {
        return Err(IbmError::LengthMismatch {
            what,
            got,
            expected,
        });
    }
    Ok(())
}

/// Builds the stencil of every marker, in contiguous blocks over `runner`'s parts when there is one (each block on
/// one part, each marker's arithmetic the same as on one thread). The error is that of the lowest-numbered
/// failing marker, as on one thread.
fn build_stencils<K: Kernel>(
    kernel: &K,
    runner: Option<&dyn PartRunner>,
    positions: &[Pt2],
    stencils: &mut [Stencil],
    shape: &GridShape,
) -> Result<(), IbmError> {
    let n = positions.len();
    let serial = |l0: usize, xs: &[Pt2], ss: &mut [Stencil]| -> Result<(), IbmError> {
        for (i, (x, s)) in xs.iter().zip(ss.iter_mut()).enumerate() {
            kernel.build(l0 + i, *x, shape, s, None)?;
        }
        Ok(())
    };
    let Some((runner, parts)) = active(runner, n) else {
        return serial(0, positions, stencils);
    };
    let mut blocks: [Option<BuildBlock<'_>>; MAX_PARTS] = std::array::from_fn(|_| None);
    let mut rest = stencils;
    for (p, b) in blocks.iter_mut().take(parts).enumerate() {
        let r = block(p, parts, n);
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(r.len());
        rest = tail;
        *b = Some((r.start, &positions[r], head));
    }
    run_blocks(runner, blocks, &|(l0, xs, ss)| serial(l0, xs, ss))
}

/// A block of the density snapshot: its first marker, the markers' support entries and ρ.
type SnapshotBlock<'a> = (usize, &'a mut [Vec2], &'a mut [f64]);

/// A block of the stencil build: its first marker, the markers' positions and stencils.
type BuildBlock<'a> = (usize, &'a [Pt2], &'a mut [Stencil]);
