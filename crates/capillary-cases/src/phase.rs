//! The swept-off phase diagram: for a base scene and a plane of two config fields, the critical boundary between
//! particles that stay attached and particles the flow sweeps off (docs/phase-diagram.md).
//!
//! A [`PhaseConfig`] names a base scene, a **row axis** (any config field and the values it takes, e.g. the
//! particle aspect ratio) and a **search axis** (a floating-point config field and an interval, e.g. the centre-line
//! velocity `channel.phys_u_max`, linear or logarithmic). For every row, the boundary on the search axis is found by
//! bisection with stochastic repeats: at each point `seeds` runs differ only in `run.seed` (the bond kinetics'
//! random stream), the detachment probability is estimated as the fraction `k/n` of runs swept off, with its Wilson
//! score interval (95 %), and the bisection keeps the bracket whose ends lie on either side of `p = ½`.
//!
//! **Swept off** ([`SweptOffCriterion`]): a run is swept off by `t·u_max/H = by_t_star` if at some sample
//! `t ≤ by_t_star` all its bonds are lost (`N_L = 0` after bonds existed) **and** the particle centroid has moved
//! at least `min_displacement_over_h · H` from where it started. Every run ends at `by_t_star` (`run.t_end` is set
//! to it): a scene runs only as long as the criterion needs.
//!
//! **Boundary** ([`BoundaryRow`]): with `a` the bracket end where `p̂ < ½` and `b` the one where `p̂ ≥ ½` after the
//! last round, the estimate is the crossing of `½` by the straight line through `(a, p̂_a)` and `(b, p̂_b)`
//! (in `log` of the value on a logarithmic axis). Its interval runs from the nearest evaluated point on the attached
//! side whose Wilson interval lies wholly below `½` to the nearest on the detached side whose interval lies wholly
//! above; where no such point exists the interval stops at the end of the search range and is marked censored.
//! With few seeds no point is significant (0 of 3 has the Wilson interval [0, 0.56]): five seeds is the smallest
//! number for which a unanimous point excludes `½`.
//!
//! The search is a pure function of the finished runs ([`PhasePlan::pending`]): a rerun replays the same points,
//! finds their runs finished (the sweep's reuse rule: same `config.hash`) and carries on, so an interrupted
//! diagram resumes where it stopped, on one machine or as job arrays on a cluster.
//!
//! ```toml
//! name = "phase_example"
//! base = "particle_alone"                     # a registered scene, or a TOML path relative to this file
//! seeds = 5
//! [set]                                       # overrides of the base scene (dotted keys)
//! "lattice.n_h" = 16
//! [criterion]
//! by_t_star = 2.0
//! min_displacement_over_h = 0.1
//! [rows]
//! field = "particle.aspect_ratio"
//! values = [0.25, 0.5]
//! [search]
//! field = "channel.phys_u_max"
//! lo = 1.6e-3
//! hi = 1.6e-1
//! scale = "log"
//! rounds = 3
//! ```

use crate::config::SceneConfig;
use crate::error::CasesError;
use crate::output::figdata::read_time_series;
use crate::output::{RunOutput, atomic::write_atomic};
use crate::scenes;
use crate::sweep::set_field;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The small phase diagram run in CI (Particle Alone, rigid, N_H = 16, about a minute on two cores).
pub const EXAMPLE_PHASE_TOML: &str = include_str!("../scenes/phase_example.toml");

/// Largest number of bisection rounds (the value labels keep 10 significant digits).
pub const MAX_ROUNDS: usize = 20;
/// Largest number of seeds per point.
pub const MAX_SEEDS: usize = 1000;
/// Two-sided 95 % normal quantile of the Wilson score interval.
pub const WILSON_Z: f64 = 1.959_963_984_540_054;

/// When a run counts as swept off (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweptOffCriterion {
    /// Time by which the particle must be swept off, `t·u_max/H` \[–\]; the runs end there. In (0, 1000].
    pub by_t_star: f64,
    /// Smallest displacement of the particle centroid from its start, over the channel width `H` \[–\]; ≥ 0
    /// (0: losing every bond is enough).
    #[serde(default)]
    pub min_displacement_over_h: f64,
}

/// The row axis: one diagram row per value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RowAxis {
    /// Dotted config field (e.g. `particle.aspect_ratio`, `adhesion.phys_ligand_spacing`, `cell.shape`).
    pub field: String,
    /// Values (TOML values of the field's type; at least one).
    pub values: Vec<toml::Value>,
}

/// Spacing of the search axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SearchScale {
    /// Midpoints `(a + b)/2`.
    #[default]
    Linear,
    /// Midpoints `√(a b)` (both ends > 0).
    Log,
}

/// The search axis: a floating-point field bisected between `lo` and `hi`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchAxis {
    /// Dotted config field of floating-point type (e.g. `channel.phys_u_max`, `particle.ca`).
    pub field: String,
    /// Lower end of the search interval (in the field's unit).
    pub lo: f64,
    /// Upper end (> lo).
    pub hi: f64,
    /// Linear or logarithmic bisection (default linear).
    #[serde(default)]
    pub scale: SearchScale,
    /// Bisection rounds after the two ends (1..=[`MAX_ROUNDS`]); the bracket shrinks by 2^rounds.
    pub rounds: usize,
}

/// Outcome of a marked point (e.g. a case of the study).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MarkOutcome {
    /// The particle kept bonds.
    Attached,
    /// The particle was swept off.
    Detached,
}

/// A point drawn on the figure with its outcome (e.g. the study's matrix).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mark {
    /// Row-axis value.
    pub row: toml::Value,
    /// Search-axis value.
    pub value: f64,
    /// Outcome reported.
    pub outcome: MarkOutcome,
    /// Label (e.g. "study").
    #[serde(default)]
    pub label: String,
}

/// A phase-diagram definition (`capillary phase PHASE.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseConfig {
    /// Diagram name (output under `out/<name>/`).
    pub name: String,
    /// Base scene: registered name or TOML path relative to the phase file.
    pub base: String,
    /// Overrides of the base scene: dotted key → value (applied before the axes).
    #[serde(default)]
    pub set: BTreeMap<String, toml::Value>,
    /// Runs per point, seeds `first_seed … first_seed + seeds − 1` (1..=[`MAX_SEEDS`]; default 5).
    #[serde(default = "default_seeds")]
    pub seeds: usize,
    /// First seed (default 1).
    #[serde(default = "default_first_seed")]
    pub first_seed: u64,
    /// Runs at once on this machine (default: the number of cores).
    #[serde(default)]
    pub parallel_runs: Option<usize>,
    /// The swept-off criterion.
    pub criterion: SweptOffCriterion,
    /// Row axis.
    pub rows: RowAxis,
    /// Search axis.
    pub search: SearchAxis,
    /// Points marked on the figure.
    #[serde(default)]
    pub mark: Vec<Mark>,
}

fn default_seeds() -> usize {
    5
}
fn default_first_seed() -> u64 {
    1
}

fn parse_err(origin: &str, e: impl std::fmt::Display) -> CasesError {
    CasesError::Parse {
        origin: origin.to_string(),
        message: e.to_string(),
    }
}

/// Label of a value in a run name.
fn label(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(x) => format!("{x:.9e}"),
        other => other
            .to_string()
            .replace([' ', '[', ']', ',', '"', '+'], "_"),
    }
}

/// A row value as written in `phase.csv`, `boundary.csv` and messages: a string as is, a float in the shortest
/// form that reads back to the same number (`0.25`, `3.3333333333e-8`), anything else as TOML.
pub fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(x) if *x == 0.0 || (1e-3..1e4).contains(&x.abs()) => format!("{x}"),
        toml::Value::Float(x) => format!("{x:e}"),
        other => other.to_string(),
    }
}

fn leaf(field: &str) -> &str {
    field.rsplit('.').next().unwrap_or(field)
}

/// Wilson score interval of `k` successes in `n` trials at [`WILSON_Z`] (Wilson 1927): centre
/// `(p̂ + z²/2n)/(1 + z²/n)`, half-width `z/(1 + z²/n) · √(p̂(1 − p̂)/n + z²/4n²)`. `(0, 1)` for `n = 0`.
pub fn wilson_interval(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (nf, z2) = (n as f64, WILSON_Z * WILSON_Z);
    let p = k as f64 / nf;
    let d = 1.0 + z2 / nf;
    let c = (p + z2 / (2.0 * nf)) / d;
    let h = WILSON_Z / d * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
    ((c - h).max(0.0), (c + h).min(1.0))
}

/// The validated plan of a diagram: the base scene's TOML and everything needed to make a run's config.
#[derive(Debug, Clone)]
pub struct PhasePlan {
    /// The definition.
    pub config: PhaseConfig,
    base: toml::Table,
}

/// One point of the plane and its seeds' outcomes.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// Row index.
    pub row: usize,
    /// Search-axis value.
    pub value: f64,
    /// Runs swept off.
    pub swept: usize,
    /// Runs.
    pub runs: usize,
}

impl PointResult {
    /// Estimated detachment probability `k/n`.
    pub fn p(&self) -> f64 {
        self.swept as f64 / self.runs.max(1) as f64
    }
}

/// One run's outcome under the criterion (a row of `phase.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRecord {
    /// Run name (its folder under `runs/`).
    pub run: String,
    /// Row index.
    pub row: usize,
    /// Row-axis value (its TOML text).
    pub row_value: String,
    /// Search-axis value.
    pub value: f64,
    /// Seed.
    pub seed: u64,
    /// Swept off by `by_t_star`.
    pub swept_off: bool,
    /// First sample time at which both conditions held \[t·u_max/H\].
    pub t_swept: Option<f64>,
    /// First time with `N_L = 0` (the run's `t_detach`).
    pub t_detach: Option<f64>,
    /// `N_L/N_L,0` at a quarter, half, three quarters of `by_t_star` and at its end.
    pub n_l_quarters: [Option<f64>; 4],
    /// Smallest `N_L/N_L,0`.
    pub n_l_min: Option<f64>,
    /// Largest displacement of the particle centroid from its start over `H`.
    pub displacement_max_over_h: f64,
    /// Wall-clock seconds of the run.
    pub wall_seconds: f64,
}

/// How a row's boundary came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryStatus {
    /// Detached (`p̂ ≥ ½`) above the boundary.
    DetachedAbove,
    /// Detached below the boundary.
    DetachedBelow,
    /// `p̂ ≥ ½` at both ends: swept off over the whole search range.
    DetachedEverywhere,
    /// `p̂ < ½` at both ends: attached over the whole search range.
    AttachedEverywhere,
}

/// The boundary of one row (a row of `boundary.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundaryRow {
    /// Row index.
    pub row: usize,
    /// Row-axis value (TOML text).
    pub row_value: String,
    /// What was found.
    pub status: BoundaryStatus,
    /// Estimated crossing of `p = ½` (None without a crossing in the range).
    pub estimate: Option<f64>,
    /// Lower end of the uncertainty interval (see the module docs).
    pub lower: Option<f64>,
    /// Upper end.
    pub upper: Option<f64>,
    /// The interval stops at an end of the search range (no significant point on that side).
    pub censored: bool,
    /// Final bracket (attached end, detached end) as values, ordered low–high.
    pub bracket: Option<(f64, f64)>,
    /// Points evaluated in this row.
    pub points: usize,
}

impl PhaseConfig {
    /// Parses a phase TOML.
    ///
    /// # Errors
    /// [`CasesError::Parse`] naming the key and line.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, CasesError> {
        toml::from_str(text).map_err(|e| parse_err(origin, e))
    }

    /// The embedded example ([`EXAMPLE_PHASE_TOML`]).
    ///
    /// # Errors
    /// Never for the embedded file (tested).
    pub fn example() -> Result<Self, CasesError> {
        Self::from_toml_str(EXAMPLE_PHASE_TOML, "<embedded phase_example.toml>")
    }

    /// Checks everything before any run starts: names, counts, the axes' fields and ranges (a config is built and
    /// validated at both ends of the search range for every row), and that the criterion can be evaluated for
    /// the scene (a particle with bonds: rigid or soft; `[adhesion]` may be absent, its defaults apply). `dir` resolves a relative base path.
    ///
    /// # Errors
    /// [`CasesError::OutOfRange`] naming the field, its value and the accepted range; [`CasesError::Parse`] for an
    /// unknown field or a value of the wrong type; [`CasesError::UnknownScene`]; [`CasesError::Inconsistent`] for
    /// a criterion the scene cannot evaluate.
    pub fn prepare(&self, dir: Option<&Path>) -> Result<PhasePlan, CasesError> {
        crate::config::validate_name("name", &self.name)?;
        if self.seeds == 0 || self.seeds > MAX_SEEDS {
            return Err(CasesError::range(
                "seeds",
                self.seeds,
                format!("an integer in [1, {MAX_SEEDS}] (runs per point)"),
            ));
        }
        if self.parallel_runs == Some(0) {
            return Err(CasesError::range(
                "parallel_runs",
                0,
                "an integer >= 1 (runs at once)",
            ));
        }
        let c = &self.criterion;
        if !(c.by_t_star.is_finite() && c.by_t_star > 0.0 && c.by_t_star <= 1000.0) {
            return Err(CasesError::range(
                "criterion.by_t_star",
                c.by_t_star,
                "a time t·u_max/H in (0, 1000]",
            ));
        }
        if !(c.min_displacement_over_h.is_finite() && c.min_displacement_over_h >= 0.0) {
            return Err(CasesError::range(
                "criterion.min_displacement_over_h",
                c.min_displacement_over_h,
                "a finite distance over H >= 0",
            ));
        }
        let s = &self.search;
        if !(s.lo.is_finite() && s.hi.is_finite() && s.lo < s.hi) {
            return Err(CasesError::range(
                "search.hi",
                s.hi,
                format!("finite and larger than search.lo = {}", s.lo),
            ));
        }
        if s.scale == SearchScale::Log && s.lo <= 0.0 {
            return Err(CasesError::range(
                "search.lo",
                s.lo,
                "> 0 on a logarithmic search axis",
            ));
        }
        if s.rounds == 0 || s.rounds > MAX_ROUNDS {
            return Err(CasesError::range(
                "search.rounds",
                s.rounds,
                format!("an integer in [1, {MAX_ROUNDS}] (bisection rounds)"),
            ));
        }
        if self.rows.values.is_empty() {
            return Err(CasesError::range("rows.values", "[]", "at least one value"));
        }
        for (what, f) in [("rows.field", &self.rows.field), ("search.field", &s.field)] {
            if f.is_empty() || f.split('.').any(str::is_empty) {
                return Err(CasesError::range(what, f, "a dotted config field"));
            }
            if ["name", "run.seed", "run.t_end"].contains(&f.as_str()) {
                return Err(CasesError::range(
                    what,
                    f,
                    "not `name`, `run.seed` or `run.t_end` (set by the diagram: run names, seeds, by_t_star)",
                ));
            }
        }
        if self.rows.field == s.field {
            return Err(CasesError::range(
                "search.field",
                &s.field,
                "a field other than rows.field",
            ));
        }
        for k in self.set.keys() {
            if ["name", "run.seed", "run.t_end"].contains(&k.as_str()) {
                return Err(CasesError::range(
                    format!("set.\"{k}\""),
                    k,
                    "not `name`, `run.seed` or `run.t_end` (set by the diagram)",
                ));
            }
        }
        let (text, origin) = match scenes::find(&self.base) {
            Ok(e) => (e.toml.to_string(), e.name.to_string()),
            Err(_) => {
                let p = dir.map_or_else(|| PathBuf::from(&self.base), |d| d.join(&self.base));
                if !p.is_file() {
                    return Err(CasesError::UnknownScene(self.base.clone()));
                }
                let t = std::fs::read_to_string(&p).map_err(|e| CasesError::io(&p, e))?;
                (t, p.display().to_string())
            }
        };
        let mut base: toml::Table = toml::from_str(&text).map_err(|e| parse_err(&origin, e))?;
        // the criterion needs bonds: the base scene itself (before any override) must have a particle
        if !base.contains_key("particle") {
            return Err(CasesError::Inconsistent(format!(
                "phase `{}`: the swept-off criterion needs a particle with bonds; the base scene `{}` has no \
                 particle",
                self.name, self.base
            )));
        }
        for (k, v) in &self.set {
            set_field(&mut base, k, v.clone())?;
        }
        set_field(
            &mut base,
            "run.t_end",
            toml::Value::Float(self.criterion.by_t_star),
        )?;
        let plan = PhasePlan {
            config: self.clone(),
            base,
        };
        // and a particle that carries bonds (rigid or soft; a `fixed` particle has none) in every run
        for r in 0..self.rows.values.len() {
            for v in [s.lo, s.hi] {
                let cfg = plan.case(r, v, self.first_seed)?;
                if !cfg.has_bonds() {
                    return Err(CasesError::Inconsistent(format!(
                        "phase `{}`: the swept-off criterion needs a particle with bonds, but run {} has a `fixed` \
                         particle (no bonds; use particle.mechanics = \"rigid\" or \"soft\")",
                        self.name,
                        plan.run_name(r, v, self.first_seed)
                    )));
                }
            }
        }
        Ok(plan)
    }
}

impl PhasePlan {
    /// Name of the run at `(row, value, seed)`: `<row leaf>-<row value>__<search leaf>-<value>__seed-<seed>`.
    pub fn run_name(&self, row: usize, value: f64, seed: u64) -> String {
        let c = &self.config;
        format!(
            "{}-{}__{}-{value:.9e}__seed-{seed}",
            leaf(&c.rows.field),
            label(&c.rows.values[row]),
            leaf(&c.search.field)
        )
    }

    /// The validated config of one run.
    ///
    /// # Errors
    /// As [`PhaseConfig::prepare`], prefixed by the run name.
    pub fn case(&self, row: usize, value: f64, seed: u64) -> Result<SceneConfig, CasesError> {
        let c = &self.config;
        let name = self.run_name(row, value, seed);
        let mut t = self.base.clone();
        set_field(&mut t, &c.rows.field, c.rows.values[row].clone())?;
        set_field(&mut t, &c.search.field, toml::Value::Float(value))?;
        set_field(&mut t, "run.seed", toml::Value::Integer(seed as i64))?;
        set_field(&mut t, "name", toml::Value::String(name.clone()))?;
        let cfg: SceneConfig = toml::Value::Table(t)
            .try_into()
            .map_err(|e: toml::de::Error| parse_err(&format!("phase run {name}"), e))?;
        cfg.validate().map_err(|e| match e {
            CasesError::OutOfRange {
                field,
                value,
                accepted,
            } => CasesError::OutOfRange {
                field,
                value,
                accepted: format!("{accepted} (phase run {name})"),
            },
            other => CasesError::Inconsistent(format!("phase run {name}: {other}")),
        })?;
        Ok(cfg)
    }

    /// The seeds of every point.
    pub fn seeds(&self) -> impl Iterator<Item = u64> + '_ {
        (0..self.config.seeds as u64).map(|k| self.config.first_seed + k)
    }

    /// The configs of every seed at the given points.
    ///
    /// # Errors
    /// As [`PhasePlan::case`].
    pub fn cases(&self, points: &[(usize, f64)]) -> Result<Vec<SceneConfig>, CasesError> {
        let mut out = Vec::new();
        for &(r, v) in points {
            for s in self.seeds() {
                out.push(self.case(r, v, s)?);
            }
        }
        Ok(out)
    }

    fn midpoint(&self, a: f64, b: f64) -> f64 {
        match self.config.search.scale {
            SearchScale::Linear => 0.5 * (a + b),
            SearchScale::Log => (a * b).sqrt(),
        }
    }

    /// Replays the bisection of row `r` over the evaluated points: `Ok(bracket)` when the row is finished (the
    /// final `(attached end, detached end)`, or None without a crossing), `Err(value)` for the next point to run.
    fn replay(
        &self,
        r: usize,
        done: &BTreeMap<(usize, u64), PointResult>,
    ) -> Result<Option<(f64, f64)>, f64> {
        let s = &self.config.search;
        let get = |v: f64| done.get(&(r, v.to_bits()));
        let lo = get(s.lo).ok_or(s.lo)?;
        let hi = get(s.hi).ok_or(s.hi)?;
        let (mut att, mut det) = match (lo.p() >= 0.5, hi.p() >= 0.5) {
            (false, true) => (s.lo, s.hi),
            (true, false) => (s.hi, s.lo),
            _ => return Ok(None),
        };
        for _ in 0..s.rounds {
            let m = self.midpoint(att, det);
            let pm = get(m).ok_or(m)?;
            if pm.p() >= 0.5 {
                det = m;
            } else {
                att = m;
            }
        }
        Ok(Some((att, det)))
    }

    /// The points still to run, given the evaluated ones (keys `(row, value.to_bits())`): the two ends of every
    /// row first, then one bisection midpoint per unfinished row. Empty when the diagram is finished.
    pub fn pending(&self, done: &BTreeMap<(usize, u64), PointResult>) -> Vec<(usize, f64)> {
        let s = &self.config.search;
        let mut out = Vec::new();
        for r in 0..self.config.rows.values.len() {
            let ends: Vec<f64> = [s.lo, s.hi]
                .into_iter()
                .filter(|v| !done.contains_key(&(r, v.to_bits())))
                .collect();
            if !ends.is_empty() {
                out.extend(ends.into_iter().map(|v| (r, v)));
                continue;
            }
            if let Err(v) = self.replay(r, done) {
                out.push((r, v));
            }
        }
        out
    }

    /// The boundary of every row from the evaluated points (see the module docs).
    pub fn boundaries(&self, done: &BTreeMap<(usize, u64), PointResult>) -> Vec<BoundaryRow> {
        let s = &self.config.search;
        let tr = |v: f64| match s.scale {
            SearchScale::Linear => v,
            SearchScale::Log => v.ln(),
        };
        let untr = |v: f64| match s.scale {
            SearchScale::Linear => v,
            SearchScale::Log => v.exp(),
        };
        (0..self.config.rows.values.len())
            .map(|r| {
                let pts: Vec<&PointResult> = done.values().filter(|p| p.row == r).collect();
                let row_value = value_text(&self.config.rows.values[r]);
                let mut row = BoundaryRow {
                    row: r,
                    row_value,
                    status: BoundaryStatus::AttachedEverywhere,
                    estimate: None,
                    lower: None,
                    upper: None,
                    censored: false,
                    bracket: None,
                    points: pts.len(),
                };
                let (att, det) = match self.replay(r, done) {
                    Ok(Some(b)) => b,
                    Ok(None) => {
                        let hi_p = done.get(&(r, s.hi.to_bits())).map_or(0.0, PointResult::p);
                        if hi_p >= 0.5 {
                            row.status = BoundaryStatus::DetachedEverywhere;
                        }
                        return row;
                    }
                    Err(_) => return row, // unfinished: reported as attached with no estimate
                };
                let above = det > att;
                row.status = if above {
                    BoundaryStatus::DetachedAbove
                } else {
                    BoundaryStatus::DetachedBelow
                };
                let pa = done[&(r, att.to_bits())].p();
                let pd = done[&(r, det.to_bits())].p();
                let (xa, xd) = (tr(att), tr(det));
                row.estimate = Some(untr(xa + (0.5 - pa) / (pd - pa) * (xd - xa)));
                row.bracket = Some((att.min(det), att.max(det)));
                // nearest significant points on each side
                let side = |p: &&PointResult, attached: bool| {
                    let on_att_side = if above {
                        p.value <= att
                    } else {
                        p.value >= att
                    };
                    let on_det_side = if above {
                        p.value >= det
                    } else {
                        p.value <= det
                    };
                    let (wl, wu) = wilson_interval(p.swept, p.runs);
                    if attached {
                        on_att_side && wu < 0.5
                    } else {
                        on_det_side && wl > 0.5
                    }
                };
                let nearest = |attached: bool, toward: f64| {
                    pts.iter()
                        .filter(|p| side(p, attached))
                        .map(|p| p.value)
                        .min_by(|a, b| (a - toward).abs().total_cmp(&(b - toward).abs()))
                };
                let a_sig = nearest(true, att);
                let d_sig = nearest(false, det);
                row.censored = a_sig.is_none() || d_sig.is_none();
                let (a_end, d_end) = if above { (s.lo, s.hi) } else { (s.hi, s.lo) };
                let a_b = a_sig.unwrap_or(a_end);
                let d_b = d_sig.unwrap_or(d_end);
                row.lower = Some(a_b.min(d_b));
                row.upper = Some(a_b.max(d_b));
                row
            })
            .collect()
    }
}

/// Evaluates the criterion on a finished run directory (its `summary.json` and `timeseries.csv`).
///
/// # Errors
/// [`CasesError::Io`]/[`CasesError::Parse`] if the files are missing or unreadable,
/// [`CasesError::Inconsistent`] if the series has no bond or particle column.
pub fn evaluate_run(
    dir: &Path,
    criterion: &SweptOffCriterion,
) -> Result<(Option<f64>, RunSeries), CasesError> {
    let out = RunOutput::new(dir);
    let summary = out.read_summary()?;
    let ts = read_time_series(&out.path("timeseries.csv"))?;
    let first = ts
        .samples
        .iter()
        .find_map(|s| s.particle_center)
        .ok_or_else(|| {
            CasesError::Inconsistent(format!(
                "{}: the time series has no particle centroid",
                dir.display()
            ))
        })?;
    let mut had_bonds = false;
    let mut t_swept = None;
    let mut disp_max = 0.0f64;
    let mut n_l_min: Option<f64> = None;
    let mut quarters = [None; 4];
    let by = criterion.by_t_star;
    let eps = 1e-9 * by.max(1.0);
    for s in ts.samples.iter().filter(|s| s.t_star <= by + eps) {
        let d = s.particle_center.map_or(0.0, |p| {
            ((p[0] - first[0]).powi(2) + (p[1] - first[1]).powi(2)).sqrt()
        });
        disp_max = disp_max.max(d);
        if let Some(n) = s.n_l {
            n_l_min = Some(n_l_min.map_or(n, |m: f64| m.min(n)));
            if n > 0.0 {
                had_bonds = true;
            }
            for (q, slot) in quarters.iter_mut().enumerate() {
                if s.t_star <= by * (q + 1) as f64 / 4.0 + eps {
                    *slot = Some(n);
                }
            }
            if t_swept.is_none() && had_bonds && n == 0.0 && d >= criterion.min_displacement_over_h
            {
                t_swept = Some(s.t_star);
            }
        }
    }
    if n_l_min.is_none() {
        return Err(CasesError::Inconsistent(format!(
            "{}: the time series has no bond column (N_L)",
            dir.display()
        )));
    }
    Ok((
        t_swept,
        RunSeries {
            t_detach: summary.t_detach,
            n_l_quarters: quarters,
            n_l_min,
            displacement_max_over_h: disp_max,
            wall_seconds: summary.wall_seconds,
        },
    ))
}

/// What [`evaluate_run`] reads besides the swept-off time.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSeries {
    /// The run's `t_detach`.
    pub t_detach: Option<f64>,
    /// `N_L/N_L,0` at the quarters of `by_t_star`.
    pub n_l_quarters: [Option<f64>; 4],
    /// Smallest `N_L/N_L,0`.
    pub n_l_min: Option<f64>,
    /// Largest centroid displacement over `H`.
    pub displacement_max_over_h: f64,
    /// Wall seconds.
    pub wall_seconds: f64,
}

/// Runs the cases of one round so that `<runs root>/<case name>/` holds each finished run (locally: the sweep's
/// runner; on a cluster: a job array). Returns the names of runs that failed with their errors.
pub type RoundRunner<'a> =
    dyn FnMut(usize, &[SceneConfig], &Path) -> Result<Vec<(String, String)>, CasesError> + 'a;

/// The finished diagram.
#[derive(Debug, Clone)]
pub struct PhaseReport {
    /// Every run, in order of rounds.
    pub runs: Vec<RunRecord>,
    /// Every point.
    pub points: Vec<PointResult>,
    /// The boundary per row.
    pub boundary: Vec<BoundaryRow>,
    /// Rounds run (including rounds whose runs were all reused).
    pub rounds: usize,
}

/// Runs the diagram under `root` (runs in `root/runs/`), round by round with `runner`, then writes
/// `phase.csv`, `boundary.csv`, `phase.json` and (with the `plots` feature) `phase.{png,svg}`.
///
/// # Errors
/// [`CasesError::RunsFailed`] listing the failed runs of a round (the diagram stops there; a rerun resumes),
/// and errors of the runner and of the output files.
pub fn run_phase(
    plan: &PhasePlan,
    root: &Path,
    runner: &mut RoundRunner<'_>,
    on_round: &mut dyn FnMut(usize, usize),
) -> Result<PhaseReport, CasesError> {
    let runs_root = root.join("runs");
    std::fs::create_dir_all(&runs_root).map_err(|e| CasesError::io(&runs_root, e))?;
    let mut done: BTreeMap<(usize, u64), PointResult> = BTreeMap::new();
    let mut records = Vec::new();
    let mut round = 0;
    loop {
        let pending = plan.pending(&done);
        if pending.is_empty() {
            break;
        }
        let cases = plan.cases(&pending)?;
        on_round(round, cases.len());
        let failed = runner(round, &cases, &runs_root)?;
        if !failed.is_empty() {
            return Err(CasesError::RunsFailed {
                job: format!("phase `{}`, round {round}", plan.config.name),
                failed: failed.iter().map(|(n, e)| format!("{n}: {e}")).collect(),
            });
        }
        for &(r, v) in &pending {
            let mut pt = PointResult {
                row: r,
                value: v,
                swept: 0,
                runs: 0,
            };
            for seed in plan.seeds() {
                let name = plan.run_name(r, v, seed);
                let (t_swept, series) =
                    evaluate_run(&runs_root.join(&name), &plan.config.criterion)?;
                pt.runs += 1;
                pt.swept += usize::from(t_swept.is_some());
                records.push(RunRecord {
                    run: name,
                    row: r,
                    row_value: value_text(&plan.config.rows.values[r]),
                    value: v,
                    seed,
                    swept_off: t_swept.is_some(),
                    t_swept,
                    t_detach: series.t_detach,
                    n_l_quarters: series.n_l_quarters,
                    n_l_min: series.n_l_min,
                    displacement_max_over_h: series.displacement_max_over_h,
                    wall_seconds: series.wall_seconds,
                });
            }
            done.insert((r, v.to_bits()), pt);
        }
        round += 1;
    }
    let report = PhaseReport {
        runs: records,
        points: done.values().cloned().collect(),
        boundary: plan.boundaries(&done),
        rounds: round,
    };
    write_phase_outputs(plan, root, &report)?;
    Ok(report)
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:.9e}"))
}

/// Writes `phase.csv` (one row per run), `boundary.csv` (one row per diagram row), `phase.json` (the definition,
/// the points with their Wilson intervals, the boundary, the provenance of this build) and the figure.
///
/// # Errors
/// [`CasesError::Output`]/[`CasesError::Io`].
pub fn write_phase_outputs(
    plan: &PhasePlan,
    root: &Path,
    report: &PhaseReport,
) -> Result<(), CasesError> {
    use std::fmt::Write as _;
    let c = &plan.config;
    let mut csv = format!(
        "run,row,{},{},seed,swept_off,t_swept,t_detach,n_l_q1,n_l_q2,n_l_q3,n_l_end,n_l_min,displacement_max_over_h,wall_seconds\n",
        c.rows.field, c.search.field
    );
    for r in &report.runs {
        let q = r.n_l_quarters;
        let _ = writeln!(
            csv,
            "{},{},{},{:.9e},{},{},{},{},{},{},{},{},{},{:.6e},{:.2}",
            r.run,
            r.row,
            r.row_value.replace(',', ";"),
            r.value,
            r.seed,
            u8::from(r.swept_off),
            opt(r.t_swept),
            opt(r.t_detach),
            opt(q[0]),
            opt(q[1]),
            opt(q[2]),
            opt(q[3]),
            opt(r.n_l_min),
            r.displacement_max_over_h,
            r.wall_seconds
        );
    }
    write_atomic(&root.join("phase.csv"), csv.as_bytes())?;
    let mut b = format!(
        "row,{},status,{}_boundary,lower,upper,censored,bracket_lo,bracket_hi,points\n",
        c.rows.field, c.search.field
    );
    for r in &report.boundary {
        let _ = writeln!(
            b,
            "{},{},{},{},{},{},{},{},{},{}",
            r.row,
            r.row_value.replace(',', ";"),
            serde_json::to_value(r.status)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default(),
            opt(r.estimate),
            opt(r.lower),
            opt(r.upper),
            u8::from(r.censored),
            opt(r.bracket.map(|x| x.0)),
            opt(r.bracket.map(|x| x.1)),
            r.points
        );
    }
    write_atomic(&root.join("boundary.csv"), b.as_bytes())?;
    let points: Vec<serde_json::Value> = report
        .points
        .iter()
        .map(|p| {
            let (lo, hi) = wilson_interval(p.swept, p.runs);
            serde_json::json!({
                "row": p.row, "row_value": value_text(&c.rows.values[p.row]), "value": p.value,
                "swept": p.swept, "runs": p.runs, "p": p.p(), "wilson_95": [lo, hi],
            })
        })
        .collect();
    let json = serde_json::json!({
        "definition": c,
        "criterion": "swept off: N_L = 0 after bonds existed and centroid displacement >= min_displacement_over_h·H \
                      at some sample t·u_max/H <= by_t_star",
        "rounds": report.rounds,
        "points": points,
        "boundary": report.boundary,
        "provenance": crate::provenance::Provenance::of_build(),
    });
    let text = serde_json::to_string_pretty(&json).map_err(|e| CasesError::Output {
        what: "phase.json".into(),
        message: e.to_string(),
    })?;
    write_atomic(&root.join("phase.json"), text.as_bytes())?;
    #[cfg(feature = "plots")]
    crate::output::plot::write_figure(
        root,
        "phase",
        &crate::output::plot::PhaseFigure { plan, report },
    )?;
    Ok(())
}

/// Runs the search of `plan` on a synthetic outcome (`swept(row, value)` of `runs` runs per point) instead of
/// simulations; returns the evaluated points and the number of rounds (tests of the search and the figure).
#[cfg(test)]
pub(crate) fn synthetic_search(
    plan: &PhasePlan,
    swept: &dyn Fn(usize, f64) -> usize,
    runs: usize,
) -> (BTreeMap<(usize, u64), PointResult>, usize) {
    let mut done = BTreeMap::new();
    let mut rounds = 0;
    loop {
        let pend = plan.pending(&done);
        if pend.is_empty() {
            break;
        }
        for (row, value) in pend {
            let point = PointResult {
                row,
                value,
                swept: swept(row, value),
                runs,
            };
            done.insert((row, value.to_bits()), point);
        }
        rounds += 1;
        assert!(rounds <= MAX_ROUNDS + 1, "the search ends");
    }
    (done, rounds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_matches_its_formula_at_known_points() {
        // Wilson (1927) at z = 1.96. For k = 0 the upper end is z²/(n + z²) exactly: 3.8416/8.8416 = 0.4345 (n = 5),
        // 3.8416/6.8416 = 0.5615 (n = 3); 5 of 10 gives [0.2366, 0.7634] (Brown, Cai & DasGupta 2001, Stat. Sci. 16).
        let src = "Wilson 1927 / Brown, Cai & DasGupta 2001, tolerance 1e-4";
        let (l, u) = wilson_interval(0, 5);
        assert!(
            l == 0.0 && (u - 0.434_5).abs() < 1e-4,
            "0/5: [{l}, {u}] against [0, 0.4345] ({src})"
        );
        let (l, u) = wilson_interval(0, 3);
        assert!(
            l == 0.0 && (u - 0.561_5).abs() < 1e-4,
            "0/3: [{l}, {u}] against [0, 0.5615] ({src})"
        );
        let (l, u) = wilson_interval(5, 10);
        assert!(
            (l - 0.236_6).abs() < 1e-4 && (u - 0.763_4).abs() < 1e-4,
            "5/10: [{l}, {u}] against [0.2366, 0.7634] ({src})"
        );
    }

    fn plan(scale: &str, rounds: usize) -> PhasePlan {
        PhaseConfig::from_toml_str(
            &format!(
                r#"
name = "t"
base = "particle_alone"
seeds = 5
[criterion]
by_t_star = 1.0
[rows]
field = "particle.aspect_ratio"
values = [0.25, 0.5]
[search]
field = "channel.phys_u_max"
lo = 1e-3
hi = 1e-1
scale = "{scale}"
rounds = {rounds}
"#
            ),
            "t",
        )
        .unwrap()
        .prepare(None)
        .unwrap()
    }

    /// A synthetic diagram: p = 1 above the threshold of each row, 0 below; the bisection must bracket it.
    #[test]
    fn bisection_brackets_a_known_threshold_and_the_boundary_lies_in_its_interval() {
        for (scale, thresholds) in [("linear", [0.0314, 0.07]), ("log", [0.0314, 0.0021])] {
            let p = plan(scale, 6);
            let (done, rounds) =
                synthetic_search(&p, &|r, v| if v >= thresholds[r] { 5 } else { 0 }, 5);
            assert_eq!(rounds, 7, "two ends then six rounds");
            for b in p.boundaries(&done) {
                let th = thresholds[b.row];
                let (lo, hi) = b.bracket.unwrap();
                assert!(lo < th && th <= hi, "{scale}: {th} in bracket [{lo}, {hi}]");
                let ratio = if scale == "log" {
                    (hi / lo).ln() / (1e2f64).ln()
                } else {
                    (hi - lo) / 0.099
                };
                assert!(
                    (ratio - 1.0 / 64.0).abs() < 1e-9,
                    "{scale}: bracket shrinks by 2^6 ({ratio})"
                );
                let (l, u) = (b.lower.unwrap(), b.upper.unwrap());
                assert!(
                    l <= th && th <= u && !b.censored,
                    "{scale}: {th} in [{l}, {u}]"
                );
                assert_eq!(b.status, BoundaryStatus::DetachedAbove);
            }
        }
    }

    #[test]
    fn rows_without_a_crossing_are_reported_as_such_and_need_no_bisection() {
        let p = plan("log", 3);
        let mut done = BTreeMap::new();
        for (r, swept) in [(0usize, 5usize), (1, 0)] {
            for v in [1e-3, 1e-1] {
                done.insert(
                    (r, f64::to_bits(v)),
                    PointResult {
                        row: r,
                        value: v,
                        swept,
                        runs: 5,
                    },
                );
            }
        }
        assert!(p.pending(&done).is_empty());
        let b = p.boundaries(&done);
        assert_eq!(b[0].status, BoundaryStatus::DetachedEverywhere);
        assert_eq!(b[1].status, BoundaryStatus::AttachedEverywhere);
        assert!(b[0].estimate.is_none() && b[1].estimate.is_none());
    }

    #[test]
    fn a_decreasing_probability_and_non_significant_points_widen_the_interval_to_the_range() {
        // p falls with the value; 2 of 3 and 1 of 3 are not significant at 95 %
        let p = plan("linear", 1);
        let mut done = BTreeMap::new();
        let mid = 0.5 * (1e-3 + 1e-1);
        for (v, k) in [(1e-3, 2usize), (1e-1, 1), (mid, 1)] {
            done.insert(
                (0, f64::to_bits(v)),
                PointResult {
                    row: 0,
                    value: v,
                    swept: k,
                    runs: 3,
                },
            );
            done.insert(
                (1, f64::to_bits(v)),
                PointResult {
                    row: 1,
                    value: v,
                    swept: k,
                    runs: 3,
                },
            );
        }
        let b = &p.boundaries(&done)[0];
        assert_eq!(b.status, BoundaryStatus::DetachedBelow);
        assert!(b.censored);
        assert_eq!((b.lower, b.upper), (Some(1e-3), Some(1e-1)));
        // crossing of the line through (1e-3, 2/3) and (mid, 1/3): halfway
        let e = b.estimate.unwrap();
        assert!((e - 0.5 * (1e-3 + mid)).abs() < 1e-12, "{e}");
    }

    #[test]
    fn bad_definitions_are_refused_naming_the_field_before_any_run() {
        let good = PhaseConfig::example().unwrap();
        assert!(good.prepare(None).is_ok());
        let check = |edit: &dyn Fn(&mut PhaseConfig), needle: &str| {
            let mut c = good.clone();
            edit(&mut c);
            let e = c.prepare(None).unwrap_err().to_string();
            assert!(e.contains(needle), "expected `{needle}` in: {e}");
        };
        check(&|c| c.rows.field = "particle.thickness".into(), "thickness");
        check(
            &|c| c.rows.values = vec![toml::Value::Float(5.0)],
            "particle.aspect_ratio",
        );
        check(&|c| c.search.field = "particle.bogus".into(), "bogus");
        check(&|c| c.search.lo = -1.0, "search.lo");
        check(&|c| c.search.hi = c.search.lo, "search.hi");
        check(&|c| c.search.rounds = 0, "search.rounds");
        check(&|c| c.seeds = 0, "seeds");
        check(&|c| c.criterion.by_t_star = f64::NAN, "criterion.by_t_star");
        check(&|c| c.search.field = "run.seed".into(), "run.seed");
        check(&|c| c.search.field = c.rows.field.clone(), "rows.field");
        check(
            &|c| {
                c.rows.field = "channel.phys_u_max".into();
                c.rows.values = vec![toml::Value::Float(1.6e-3)];
                c.search.field = "particle.aspect_ratio".into();
                c.search.scale = SearchScale::Linear;
                (c.search.lo, c.search.hi) = (0.25, 5.0);
            },
            "particle.aspect_ratio",
        );
        check(&|c| c.base = "cell_alone".into(), "needs a particle");
        check(
            &|c| {
                c.set.insert(
                    "particle.mechanics".into(),
                    toml::Value::String("fixed".into()),
                );
            },
            "`fixed` particle",
        );
        check(&|c| c.base = "no_such_scene".into(), "no_such_scene");
    }

    #[test]
    fn run_names_are_valid_directory_names_and_distinct_per_seed() {
        let p = plan("log", 3);
        let a = p.run_name(0, 1e-3, 1);
        let b = p.run_name(0, 1e-3, 2);
        assert_ne!(a, b);
        crate::config::validate_name("run", &a).unwrap();
        assert_eq!(
            a,
            "aspect_ratio-2.500000000e-1__phys_u_max-1.000000000e-3__seed-1"
        );
    }
}
