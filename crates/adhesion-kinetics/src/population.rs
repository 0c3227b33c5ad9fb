//! The bond population of one body: ligand states, the per-step stochastic update and the bond forces.

use crate::error::{AdhesionError, non_negative, positive};
use crate::events::{BondEvent, EventKind, StepReport};
use crate::ligand::Ligand;
use crate::rate_law::{RateLaw, step_probability};
use crate::rng::{CachedBlock, CounterRng, PATTERN_STREAM_BASE};
use crate::spring::BondSpring;
use crate::substrate::Substrate;
use crate::{Pt2, Vec2};

/// What the population does each step.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum KineticsMode<R> {
    /// Stochastic formation and rupture with the given rate law (docs/model.md §7.1).
    Kinetic(R),
    /// Infinite bond strength: a free ligand in the capture window binds at once (no draw), bonds never
    /// break, no rate is evaluated. This is the bond side of the study's σ = ∞ case; the study also holds the
    /// body immobile (docs/model.md §7.2), which is the rigid-body integrator's job, not this crate's. Bond
    /// forces still follow the spring's finite σ.
    Permanent,
    /// No adhesion at all: `update` only advances the step counter and clock, no ligand is visited, no bond
    /// ever forms and `accumulate_forces` adds nothing.
    Off,
}

/// Numerical options of the kinetics step.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct KineticsOptions {
    /// Accuracy limit on `k Δt` for every rate evaluated in a step (default 0.1), finite and > 0.
    ///
    /// `P = 1 − exp(−kΔt)` is exact for a constant rate over the step, but the discrete scheme allows one
    /// transition per ligand per step and holds the stretch fixed during it. With constant rates the mean bond
    /// lifetime is `Δt/P_r = (1/k_r)(1 + k_rΔt/2 + O(k_rΔt)²)` and the stationary bound fraction
    /// `P_f/(P_f + P_r)` differs from `k_f/(k_f + k_r)` by a relative amount below `max(k)Δt/2`; so the
    /// default bounds these discretisation errors by about 5 %. `update` returns
    /// [`AdhesionError::RateStepTooLarge`] instead of silently exceeding it.
    pub max_k_dt: f64,
    /// How a bond's length and force direction are measured (default [`BondGeometry::WallNormal`], the study's).
    #[cfg_attr(feature = "serde", serde(default))]
    pub geometry: BondGeometry,
}

impl Default for KineticsOptions {
    fn default() -> Self {
        Self {
            max_k_dt: 0.1,
            geometry: BondGeometry::WallNormal,
        }
    }
}

/// Geometry of a bond between a ligand site `x_l` and the wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum BondGeometry {
    /// The study's eq. 13 (docs/model.md §6.4): length `y = (x_l − o)·n`, the site's gap to the wall, and force
    /// `F = −σ(y − λ) n` along the wall normal. A bond then resists only wall-normal motion: a bonded body can
    /// slide along the wall without stretching it.
    #[default]
    WallNormal,
    /// Adhesive-dynamics spring (Hammer & Apte 1992, Biophys. J. 63:35; Dembo et al. 1988): the receptor is the
    /// wall point under the ligand when the bond forms, `x_r = o + s_r t` (stored in [`BondState::Bound`]), the
    /// length is `y = |x_l − x_r|` and the force `F = −σ(y − λ) (x_l − x_r)/y` acts along the bond, so sliding
    /// stretches it and raises its rupture rate. At formation (`x_l` straight above `x_r`) both geometries agree.
    Anchored,
}

/// State of one ligand.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum BondState {
    /// No bond.
    #[default]
    Free,
    /// Bonded to a receptor of wall `wall`.
    Bound {
        /// Index of the wall in the [`Substrate`].
        wall: usize,
        /// Population time at formation \[time\].
        formed_time: f64,
        /// Value of the update counter at formation.
        formed_update: u64,
        /// Tangential coordinate `s_r = (x_r − o)·t` of the receptor on the wall \[length\]: the foot of the
        /// ligand site at formation ([`BondGeometry::Anchored`]; unused by [`BondGeometry::WallNormal`]).
        #[cfg_attr(feature = "serde", serde(default))]
        anchor: f64,
    },
}

impl BondState {
    /// Whether the ligand is bonded.
    pub fn is_bound(&self) -> bool {
        matches!(self, BondState::Bound { .. })
    }
}

/// The complete dynamic state of a population: seed, bond states and counters. There is no hidden generator
/// state (draws are counter-based, [`crate::rng`]), so saving this (serde feature) and restoring it into a
/// population built with the same configuration continues the run bitwise identically.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PopulationState {
    /// Kinetics seed (ChaCha8 key).
    pub seed: u64,
    /// One state per ligand, in the population's ligand order.
    pub bonds: Vec<BondState>,
    /// Step index of the last `update`, `None` before the first.
    pub last_step: Option<u64>,
    /// Number of `update` calls so far.
    pub updates: u64,
    /// Population time: the sum of the `dt` of all updates \[time\].
    pub time: f64,
}

/// Ligand–receptor bonds between one body and a [`Substrate`], with stochastic, force-dependent kinetics.
///
/// # The step
/// Each fluid step the caller passes the body's current vertices (closed CCW chain) to
/// [`update`](Self::update); then [`accumulate_forces`](Self::accumulate_forces) adds the bond forces to the
/// body's vertex force buffer. In `update`, for every ligand, with its site `x` and gap `y` to a wall:
/// - free, `0 ≤ y < y_cr` on a wall that covers it (the first such wall): binds with probability
///   `P_f = 1 − exp(−k_on(y − λ) Δt)` (always, in [`KineticsMode::Permanent`]);
/// - bound to wall `w`: breaks with probability `P_r = 1 − exp(−k_off(y_w − λ) Δt)` (never, in `Permanent`),
///   whatever the gap (a stretched bond is not cut at `y_cr`; its rate grows instead).
///
/// An event happens when `u < P` with `u` the counter-based uniform of `(seed, ligand id, step)`
/// ([`crate::rng`]); a zero probability draws nothing. At most one transition per ligand per step. All
/// decisions are taken on the state at the start of the step, then committed, so the result is independent of
/// the ligand order, and an error leaves the population untouched.
#[derive(Clone, Debug)]
pub struct BondPopulation<R> {
    mode: KineticsMode<R>,
    spring: BondSpring,
    options: KineticsOptions,
    ligands: Vec<Ligand>,
    n_elements: usize,
    state: PopulationState,
    n_bound: usize,
    // Scratch, reused every step (capacity = number of ligands): pending transitions and the step's events.
    pending: Vec<(usize, Transition)>,
    events: Vec<BondEvent>,
    // The last random block of each ligand's stream (a block serves 8 steps; the draws are those of
    // `CounterRng::uniform` whatever it holds).
    rng_cache: Vec<CachedBlock>,
}

#[derive(Clone, Copy, Debug)]
enum Transition {
    Form(usize),
    Break,
}

impl<R: RateLaw> BondPopulation<R> {
    /// Population of `ligands` on a body of `n_elements` elements (= vertices of its closed chain), all free,
    /// with kinetics seed `seed` and default [`KineticsOptions`].
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] for an invalid spring or rate law or a ligand id ≥ 2⁶³ (reserved
    /// streams), [`AdhesionError::ElementOutOfRange`], [`AdhesionError::DuplicateLigandId`],
    /// [`AdhesionError::LengthMismatch`] if `n_elements` is 0.
    pub fn new(
        mode: KineticsMode<R>,
        spring: BondSpring,
        ligands: Vec<Ligand>,
        n_elements: usize,
        seed: u64,
    ) -> Result<Self, AdhesionError> {
        spring.validate()?;
        if let KineticsMode::Kinetic(law) = &mode {
            law.validate()?;
        }
        if n_elements == 0 {
            return Err(AdhesionError::LengthMismatch {
                what: "n_elements",
                got: 0,
                expected: 1,
            });
        }
        for l in &ligands {
            if l.element >= n_elements {
                return Err(AdhesionError::ElementOutOfRange {
                    ligand_id: l.id,
                    element: l.element,
                    n_elements,
                });
            }
            crate::error::unit_closed("ligand fraction", l.fraction)?;
            if l.id >= PATTERN_STREAM_BASE {
                return Err(AdhesionError::InvalidParameter {
                    name: "ligand id",
                    value: l.id as f64,
                    limit: "< 2^63 (streams >= 2^63 are reserved)",
                });
            }
        }
        let mut ids: Vec<u64> = ligands.iter().map(|l| l.id).collect();
        ids.sort_unstable();
        if let Some(w) = ids.windows(2).find(|w| w[0] == w[1]) {
            return Err(AdhesionError::DuplicateLigandId { ligand_id: w[0] });
        }
        let n = ligands.len();
        Ok(Self {
            mode,
            spring,
            options: KineticsOptions::default(),
            ligands,
            n_elements,
            state: PopulationState {
                seed,
                bonds: vec![BondState::Free; n],
                last_step: None,
                updates: 0,
                time: 0.0,
            },
            n_bound: 0,
            pending: Vec::with_capacity(n),
            rng_cache: vec![None; n],
            events: Vec::with_capacity(n),
        })
    }

    /// Replaces the numerical options.
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if `max_k_dt` is not finite and > 0.
    pub fn with_options(mut self, options: KineticsOptions) -> Result<Self, AdhesionError> {
        positive("max_k_dt", options.max_k_dt)?;
        self.options = options;
        Ok(self)
    }

    /// One kinetics step `step` of length `dt` \[time\] with the body at `vertices` (length `n_elements`).
    ///
    /// `step` is the random counter: it must strictly increase from call to call (it need not be contiguous,
    /// e.g. the fluid step index when kinetics runs every few fluid steps). Returns the counts; the events are
    /// in [`last_events`](Self::last_events) until the next call.
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] (`dt`), [`AdhesionError::StepNotIncreasing`],
    /// [`AdhesionError::LengthMismatch`] (`vertices`), [`AdhesionError::NonFiniteSite`],
    /// [`AdhesionError::WallOutOfRange`], [`AdhesionError::RateStepTooLarge`] when `k Δt` exceeds
    /// [`KineticsOptions::max_k_dt`], [`AdhesionError::InvalidRate`] for a broken user rate law. On error
    /// nothing changes (not even the step counter).
    pub fn update(
        &mut self,
        step: u64,
        dt: f64,
        vertices: &[Pt2],
        substrate: &Substrate,
    ) -> Result<StepReport, AdhesionError> {
        positive("dt", dt)?;
        if let Some(last) = self.state.last_step
            && step <= last
        {
            return Err(AdhesionError::StepNotIncreasing { step, last });
        }
        self.events.clear();
        self.pending.clear();
        if !matches!(self.mode, KineticsMode::Off) {
            self.check_vertices(vertices)?;
            let input = StepInput {
                step,
                dt,
                vertices,
                substrate,
            };
            if let Err(e) = self.decide(&input) {
                self.pending.clear();
                return Err(e);
            }
        }
        // Commit.
        let time = self.state.time + dt;
        let updates = self.state.updates + 1;
        let (mut formed, mut ruptured) = (0, 0);
        for &(i, tr) in &self.pending {
            let id = self.ligands[i].id;
            let bond = &mut self.state.bonds[i];
            match (tr, *bond) {
                (Transition::Form(wall), BondState::Free) => {
                    *bond = BondState::Bound {
                        wall,
                        formed_time: time,
                        formed_update: updates,
                        anchor: foot(&substrate.walls[wall], &self.ligands[i].site(vertices)),
                    };
                    self.events.push(BondEvent {
                        ligand_id: id,
                        wall,
                        step,
                        time,
                        kind: EventKind::Formed,
                    });
                    formed += 1;
                }
                (
                    Transition::Break,
                    BondState::Bound {
                        wall,
                        formed_time,
                        formed_update,
                        ..
                    },
                ) => {
                    *bond = BondState::Free;
                    let kind = EventKind::Ruptured {
                        lifetime: time - formed_time,
                        updates: updates - formed_update,
                    };
                    self.events.push(BondEvent {
                        ligand_id: id,
                        wall,
                        step,
                        time,
                        kind,
                    });
                    ruptured += 1;
                }
                _ => debug_assert!(false, "transition does not match the state"),
            }
        }
        self.pending.clear();
        self.n_bound = self.n_bound + formed - ruptured;
        self.state.time = time;
        self.state.updates = updates;
        self.state.last_step = Some(step);
        Ok(StepReport {
            formed,
            ruptured,
            n_bound: self.n_bound,
        })
    }

    /// Binds every free ligand whose site is in the capture window of a wall, deterministically and without
    /// advancing the clock: the initial condition "base bonds start closed" (docs/model.md §1.3 item 6). Bonds
    /// are stamped with the current time and update count; no event is recorded. Does nothing in
    /// [`KineticsMode::Off`]. Returns the number of bonds formed.
    ///
    /// # Errors
    /// [`AdhesionError::LengthMismatch`] (`vertices`), [`AdhesionError::NonFiniteSite`]; nothing changes on error.
    pub fn bind_in_range(
        &mut self,
        vertices: &[Pt2],
        substrate: &Substrate,
    ) -> Result<usize, AdhesionError> {
        if matches!(self.mode, KineticsMode::Off) {
            return Ok(0);
        }
        self.check_vertices(vertices)?;
        self.pending.clear();
        for (i, (l, b)) in self.ligands.iter().zip(&self.state.bonds).enumerate() {
            if b.is_bound() {
                continue;
            }
            let x = checked_site(l, vertices)?;
            if let Some((w, _)) = capture_wall(&self.spring, substrate, &x) {
                self.pending.push((i, Transition::Form(w)));
            }
        }
        let n = self.pending.len();
        for &(i, tr) in &self.pending {
            if let Transition::Form(wall) = tr {
                self.state.bonds[i] = BondState::Bound {
                    wall,
                    formed_time: self.state.time,
                    formed_update: self.state.updates,
                    anchor: foot(&substrate.walls[wall], &self.ligands[i].site(vertices)),
                };
            }
        }
        self.pending.clear();
        self.n_bound += n;
        Ok(n)
    }

    /// Adds the bond forces on the body to `forces` (one entry per vertex; adds, never overwrites).
    ///
    /// For each bond to wall `w` (normal `n`, pointing into the fluid) with the site at gap `y`:
    /// `F = −σ (y − λ) n`, split `(1 − f)` to vertex `e` and `f` to vertex `e + 1` (f = the ligand's fraction;
    /// ½/½ for the centroid, docs/model.md §6.4). A stretched bond (y > λ) pulls the body toward the wall. Nothing
    /// is added in [`KineticsMode::Off`].
    ///
    /// # Errors
    /// [`AdhesionError::LengthMismatch`] (`vertices` or `forces`), [`AdhesionError::WallOutOfRange`],
    /// [`AdhesionError::NonFiniteSite`]; `forces` is untouched on error.
    pub fn accumulate_forces(
        &self,
        vertices: &[Pt2],
        substrate: &Substrate,
        forces: &mut [Vec2],
    ) -> Result<(), AdhesionError> {
        if matches!(self.mode, KineticsMode::Off) || self.n_bound == 0 {
            return Ok(());
        }
        self.check_vertices(vertices)?;
        if forces.len() != self.n_elements {
            return Err(AdhesionError::LengthMismatch {
                what: "forces",
                got: forces.len(),
                expected: self.n_elements,
            });
        }
        // Validate first so that an error leaves `forces` untouched.
        for (l, b) in self.ligands.iter().zip(&self.state.bonds) {
            if let BondState::Bound { wall, .. } = *b {
                checked_wall(substrate, wall, l.id)?;
                checked_site(l, vertices)?;
            }
        }
        for (l, b) in self.ligands.iter().zip(&self.state.bonds) {
            if let BondState::Bound { wall, anchor, .. } = *b {
                let w = &substrate.walls[wall];
                let (y, dir) = bond_vector(self.options.geometry, w, &l.site(vertices), anchor);
                l.spread(dir * (-self.spring.tension(y)), forces);
            }
        }
        Ok(())
    }

    /// Per-ligand bond forces on the body \[force\] (diagnostic, e.g. output): `out[k]` is the force the bond of
    /// ligand k exerts at its site, `−σ(y − λ) d` with `d` the unit bond direction of the geometry
    /// ([`BondGeometry`]), and zero for a free ligand (or in [`KineticsMode::Off`]). Summed over the ligands it is
    /// [`total_force`](Self::total_force); split to the vertices it is what
    /// [`accumulate_forces`](Self::accumulate_forces) adds. Overwrites `out`.
    ///
    /// # Errors
    /// As [`accumulate_forces`](Self::accumulate_forces); [`AdhesionError::LengthMismatch`] if `out` does not
    /// have one entry per ligand. `out` is untouched on error.
    pub fn ligand_forces_into(
        &self,
        vertices: &[Pt2],
        substrate: &Substrate,
        out: &mut [Vec2],
    ) -> Result<(), AdhesionError> {
        self.check_vertices(vertices)?;
        if out.len() != self.ligands.len() {
            return Err(AdhesionError::LengthMismatch {
                what: "ligand forces",
                got: out.len(),
                expected: self.ligands.len(),
            });
        }
        let off = matches!(self.mode, KineticsMode::Off);
        for (l, b) in self.ligands.iter().zip(&self.state.bonds) {
            if let (BondState::Bound { wall, .. }, false) = (*b, off) {
                checked_wall(substrate, wall, l.id)?;
                checked_site(l, vertices)?;
            }
        }
        for ((l, b), o) in self
            .ligands
            .iter()
            .zip(&self.state.bonds)
            .zip(out.iter_mut())
        {
            *o = match (*b, off) {
                (BondState::Bound { wall, anchor, .. }, false) => {
                    let w = &substrate.walls[wall];
                    let (y, dir) = bond_vector(self.options.geometry, w, &l.site(vertices), anchor);
                    dir * (-self.spring.tension(y))
                }
                _ => Vec2::zeros(),
            };
        }
        Ok(())
    }

    /// Sum of the bond forces on the body \[force\] (diagnostic; same errors as
    /// [`accumulate_forces`](Self::accumulate_forces)).
    ///
    /// # Errors
    /// As [`accumulate_forces`](Self::accumulate_forces).
    pub fn total_force(
        &self,
        vertices: &[Pt2],
        substrate: &Substrate,
    ) -> Result<Vec2, AdhesionError> {
        let mut total = Vec2::zeros();
        if matches!(self.mode, KineticsMode::Off) {
            return Ok(total);
        }
        self.check_vertices(vertices)?;
        for (l, b) in self.ligands.iter().zip(&self.state.bonds) {
            if let BondState::Bound { wall, anchor, .. } = *b {
                let w = checked_wall(substrate, wall, l.id)?;
                let (y, dir) = bond_vector(
                    self.options.geometry,
                    w,
                    &checked_site(l, vertices)?,
                    anchor,
                );
                total += dir * (-self.spring.tension(y));
            }
        }
        Ok(total)
    }

    fn check_vertices(&self, vertices: &[Pt2]) -> Result<(), AdhesionError> {
        if vertices.len() == self.n_elements {
            Ok(())
        } else {
            Err(AdhesionError::LengthMismatch {
                what: "vertices",
                got: vertices.len(),
                expected: self.n_elements,
            })
        }
    }

    /// Phase 1 of `update`: fills `pending` from the state at the start of the step.
    fn decide(&mut self, input: &StepInput<'_>) -> Result<(), AdhesionError> {
        let StepInput {
            step,
            dt,
            vertices,
            substrate,
        } = *input;
        let sigma = self.spring.sigma;
        let limit = self.options.max_k_dt;
        let rng = CounterRng::new(self.state.seed);
        for (i, (l, b)) in self.ligands.iter().zip(&self.state.bonds).enumerate() {
            match (*b, &self.mode) {
                (BondState::Free, KineticsMode::Permanent) => {
                    let x = checked_site(l, vertices)?;
                    if let Some((w, _)) = capture_wall(&self.spring, substrate, &x) {
                        self.pending.push((i, Transition::Form(w)));
                    }
                }
                (BondState::Free, KineticsMode::Kinetic(law)) => {
                    let x = checked_site(l, vertices)?;
                    if let Some((w, y)) = capture_wall(&self.spring, substrate, &x) {
                        let stretch = self.spring.stretch(y);
                        let k = law.k_on(stretch, sigma);
                        let p = checked_probability("k_on", k, dt, limit, l.id, stretch)?;
                        if p > 0.0 && rng.uniform_cached(&mut self.rng_cache[i], l.id, step) < p {
                            self.pending.push((i, Transition::Form(w)));
                        }
                    }
                }
                (BondState::Bound { wall, anchor, .. }, KineticsMode::Kinetic(law)) => {
                    let w = checked_wall(substrate, wall, l.id)?;
                    let (y, _) = bond_vector(
                        self.options.geometry,
                        w,
                        &checked_site(l, vertices)?,
                        anchor,
                    );
                    let stretch = self.spring.stretch(y);
                    let k = law.k_off(stretch, sigma);
                    let p = checked_probability("k_off", k, dt, limit, l.id, stretch)?;
                    if p > 0.0 && rng.uniform_cached(&mut self.rng_cache[i], l.id, step) < p {
                        self.pending.push((i, Transition::Break));
                    }
                }
                (BondState::Bound { .. }, KineticsMode::Permanent) | (_, KineticsMode::Off) => {}
            }
        }
        Ok(())
    }
}

impl<R> BondPopulation<R> {
    /// Closed bonds N_L.
    pub fn n_bound(&self) -> usize {
        self.n_bound
    }

    /// N_L / N_L,0 for a reference count `n_l0` (the study reports N_L as a fraction of N_L,0 = 60,
    /// docs/model.md §1.1).
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if `n_l0` is 0.
    pub fn bound_fraction(&self, n_l0: usize) -> Result<f64, AdhesionError> {
        positive("n_l0", n_l0 as f64)?;
        Ok(self.n_bound as f64 / n_l0 as f64)
    }

    /// Number of ligands.
    pub fn n_ligands(&self) -> usize {
        self.ligands.len()
    }

    /// The ligands, in processing order.
    pub fn ligands(&self) -> &[Ligand] {
        &self.ligands
    }

    /// Bond state of each ligand (same order as [`ligands`](Self::ligands)).
    pub fn bonds(&self) -> &[BondState] {
        &self.state.bonds
    }

    /// Events of the last `update` (formations and ruptures, in ligand order).
    pub fn last_events(&self) -> &[BondEvent] {
        &self.events
    }

    /// Population time: sum of all `dt` so far \[time\].
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// Step index of the last `update`.
    pub fn last_step(&self) -> Option<u64> {
        self.state.last_step
    }

    /// The mode.
    pub fn mode(&self) -> &KineticsMode<R> {
        &self.mode
    }

    /// The bond spring.
    pub fn spring(&self) -> &BondSpring {
        &self.spring
    }

    /// The numerical options.
    pub fn options(&self) -> &KineticsOptions {
        &self.options
    }

    /// Number of elements of the body.
    pub fn n_elements(&self) -> usize {
        self.n_elements
    }

    /// The dynamic state (seed, bonds, counters), e.g. to checkpoint it with serde.
    pub fn state(&self) -> &PopulationState {
        &self.state
    }

    /// Restores a state saved from a population with the same configuration (mode, spring, ligands in the same
    /// order). The run then continues exactly as the saved one would have.
    ///
    /// # Errors
    /// [`AdhesionError::LengthMismatch`] if the bond count differs from the ligand count,
    /// [`AdhesionError::InvalidParameter`] for a time that is not finite and ≥ 0 or a bond formed in the
    /// future; nothing changes on error.
    pub fn restore(&mut self, state: PopulationState) -> Result<(), AdhesionError> {
        if state.bonds.len() != self.ligands.len() {
            return Err(AdhesionError::LengthMismatch {
                what: "bonds",
                got: state.bonds.len(),
                expected: self.ligands.len(),
            });
        }
        non_negative("time", state.time)?;
        for b in &state.bonds {
            if let BondState::Bound {
                formed_time,
                formed_update,
                ..
            } = *b
            {
                if !(formed_time.is_finite() && formed_time <= state.time) {
                    return Err(AdhesionError::InvalidParameter {
                        name: "formed_time",
                        value: formed_time,
                        limit: "finite and <= time",
                    });
                }
                if formed_update > state.updates {
                    return Err(AdhesionError::InvalidParameter {
                        name: "formed_update",
                        value: formed_update as f64,
                        limit: "<= updates",
                    });
                }
            }
        }
        self.n_bound = state.bonds.iter().filter(|b| b.is_bound()).count();
        self.state = state;
        self.events.clear();
        Ok(())
    }
}

#[derive(Clone, Copy)]
struct StepInput<'a> {
    step: u64,
    dt: f64,
    vertices: &'a [Pt2],
    substrate: &'a Substrate,
}

#[inline]
fn checked_site(l: &Ligand, vertices: &[Pt2]) -> Result<Pt2, AdhesionError> {
    let x = l.site(vertices);
    if x.x.is_finite() && x.y.is_finite() {
        Ok(x)
    } else {
        Err(AdhesionError::NonFiniteSite {
            ligand_id: l.id,
            element: l.element,
        })
    }
}

#[inline]
fn checked_wall(
    substrate: &Substrate,
    wall: usize,
    ligand_id: u64,
) -> Result<&crate::Wall, AdhesionError> {
    substrate
        .walls
        .get(wall)
        .ok_or(AdhesionError::WallOutOfRange {
            ligand_id,
            wall,
            n_walls: substrate.len(),
        })
}

/// Tangential coordinate of the foot of `x` on wall `w` (the receptor position of a bond formed at `x`).
#[inline]
fn foot(w: &crate::Wall, x: &Pt2) -> f64 {
    (x - w.origin()).dot(&w.tangent())
}

/// Bond length and unit direction (from the wall towards the ligand) for the chosen geometry.
#[inline]
fn bond_vector(geometry: BondGeometry, w: &crate::Wall, x: &Pt2, anchor: f64) -> (f64, Vec2) {
    match geometry {
        BondGeometry::WallNormal => (w.gap(x), w.normal()),
        BondGeometry::Anchored => {
            let d = x - (w.origin() + w.tangent() * anchor);
            let y = d.norm();
            if y > 0.0 {
                (y, d / y)
            } else {
                (0.0, w.normal())
            }
        }
    }
}

/// First wall whose capture window contains `x`, with the gap.
#[inline]
fn capture_wall(spring: &BondSpring, substrate: &Substrate, x: &Pt2) -> Option<(usize, f64)> {
    substrate.walls.iter().enumerate().find_map(|(w, wall)| {
        let y = wall.gap(x);
        (spring.in_capture_range(y) && wall.covers(x)).then_some((w, y))
    })
}

#[inline]
fn checked_probability(
    rate: &'static str,
    k: f64,
    dt: f64,
    limit: f64,
    ligand_id: u64,
    stretch: f64,
) -> Result<f64, AdhesionError> {
    if k.is_nan() || k < 0.0 {
        return Err(AdhesionError::InvalidRate {
            rate,
            value: k,
            stretch,
        });
    }
    let k_dt = k * dt;
    if k_dt <= limit {
        Ok(step_probability(k, dt))
    } else {
        Err(AdhesionError::RateStepTooLarge {
            rate,
            value: k,
            dt,
            k_dt,
            limit,
            ligand_id,
            stretch,
        })
    }
}
