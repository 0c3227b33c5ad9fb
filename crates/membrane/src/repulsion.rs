//! Short-range repulsion between vertices of different bodies, and between a body and a flat wall.
//!
//! **Law** (docs/model.md §6.1, study): for two vertices at distance d (lattice units),
//! |F| = C √(Δx / d⁵), C = 10⁻⁴/(8√2) ([`SEED_REPULSION_STRENGTH`]), directed along the separation so that it
//! pushes the vertices apart (F on vertex 1 = |F| (x₁ − x₂)/d, equal and opposite on vertex 2). The study's
//! "n₁⁻" is read as this separation direction \[assumption\]. It acts only for d < d_c, the cut-off, which the
//! study does not state: default d_c = 2Δx [assumption, docs/model.md §6.1 "minimum allowed distance Δx"]. The
//! truncation is [`Truncation::Hard`] by default (the literal law up to d_c, zero beyond); the energy is shifted
//! to vanish at d_c, E(d) = (2/3) C √Δx (d^{−3/2} − d_c^{−3/2}). [`Truncation::ForceShifted`] subtracts F(d_c)
//! so the force is continuous.
//!
//! **Wall**: the same law with d the signed distance of a vertex from a flat wall (a point and a unit normal
//! pointing into the fluid), force along the normal. A vertex at d ≤ [`MIN_CONTACT_DISTANCE`] Δx is an error.
//!
//! **Search**: [`accumulate_repulsion`] bins body b's vertices on a uniform grid of cell size ≥ d_c (counting
//! sort into reused [`RepulsionScratch`] buffers) and visits, for each vertex of body a, the 3 × 3 neighbouring
//! cells only: O(n_a + n_b + pairs), no allocation once the buffers have grown. The grid is capped at
//! 4 n_b + 64 cells (cells grow when body b is sparse).

use crate::error::{MembraneError, Result, positive};
use crate::{Pt2, Vec2};

/// The study's repulsion strength C = 10⁻⁴/(8√2) in lattice units (docs/model.md §6.1).
pub const SEED_REPULSION_STRENGTH: f64 = 1e-4 / (8.0 * std::f64::consts::SQRT_2);

/// Default cut-off d_c = 2Δx [assumption, docs/model.md §6.1, §10 item 5].
pub const DEFAULT_CUTOFF: f64 = 2.0;

/// Distance (in units of Δx) below which two vertices, or a vertex and a wall, count as touching: an error.
pub const MIN_CONTACT_DISTANCE: f64 = 1e-9;

/// How the force is cut off at d_c.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Truncation {
    /// The literal law for d < d_c, zero beyond (force jumps by F(d_c) at the cut-off).
    #[default]
    Hard,
    /// F(d) − F(d_c) for d < d_c: continuous force, energy with a linear correction.
    ForceShifted,
}

/// Parameters of the repulsion law. Fields are public; every entry point validates them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RepulsionParams {
    /// Strength C [force × length^{2}] (default [`SEED_REPULSION_STRENGTH`]).
    pub strength: f64,
    /// Grid spacing Δx entering √(Δx/d⁵) \[length\] (default 1).
    pub dx: f64,
    /// Cut-off distance d_c \[length\] (default [`DEFAULT_CUTOFF`] = 2Δx).
    pub cutoff: f64,
    /// Truncation at the cut-off (default [`Truncation::Hard`]).
    pub truncation: Truncation,
}

impl Default for RepulsionParams {
    fn default() -> Self {
        Self {
            strength: SEED_REPULSION_STRENGTH,
            dx: 1.0,
            cutoff: DEFAULT_CUTOFF,
            truncation: Truncation::Hard,
        }
    }
}

impl RepulsionParams {
    /// Checks strength, dx and cutoff are finite and > 0.
    ///
    /// # Errors
    /// [`MembraneError::NonPositiveParameter`] naming the field.
    pub fn validate(&self) -> Result<()> {
        positive("repulsion.strength", self.strength)?;
        positive("repulsion.dx", self.dx)?;
        positive("repulsion.cutoff", self.cutoff)?;
        Ok(())
    }

    #[inline]
    fn raw_force(&self, d: f64) -> f64 {
        self.strength * (self.dx / (d * d * d * d * d)).sqrt()
    }

    #[inline]
    fn raw_energy(&self, d: f64) -> f64 {
        (2.0 / 3.0) * self.strength * self.dx.sqrt() * d.powf(-1.5)
    }

    /// The law without its cut-off, C √(Δx/d⁵) at distance `d`: the jump of a [`Truncation::Hard`] cut-off at
    /// d = d_c, and the shift that [`Truncation::ForceShifted`] subtracts.
    pub fn untruncated_force(&self, d: f64) -> f64 {
        self.raw_force(d)
    }

    /// Magnitude of the repulsive force at distance `d` (zero for d ≥ d_c).
    pub fn force_magnitude(&self, d: f64) -> f64 {
        if d >= self.cutoff {
            return 0.0;
        }
        match self.truncation {
            Truncation::Hard => self.raw_force(d),
            Truncation::ForceShifted => self.raw_force(d) - self.raw_force(self.cutoff),
        }
    }

    /// Pair energy at distance `d`, with −dE/dd = [`RepulsionParams::force_magnitude`] and E(d_c) = 0.
    pub fn pair_energy(&self, d: f64) -> f64 {
        if d >= self.cutoff {
            return 0.0;
        }
        let e = self.raw_energy(d) - self.raw_energy(self.cutoff);
        match self.truncation {
            Truncation::Hard => e,
            Truncation::ForceShifted => e + self.raw_force(self.cutoff) * (d - self.cutoff),
        }
    }
}

/// A flat repulsive wall: a point on it and the unit normal pointing into the fluid (towards the bodies).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Wall {
    point: Pt2,
    normal: Vec2,
}

impl Wall {
    /// A wall through `point` with unit `normal` (|normal| = 1 within 10⁻⁹).
    ///
    /// # Errors
    /// [`MembraneError::NonFiniteInput`] for a non-finite point; [`MembraneError::InvalidParameter`] for a
    /// normal that is not of unit length.
    pub fn new(point: Pt2, normal: Vec2) -> Result<Self> {
        if !(point.x.is_finite() && point.y.is_finite()) {
            return Err(MembraneError::NonFiniteInput {
                name: "wall.point",
                index: 0,
            });
        }
        let len = normal.norm();
        if !len.is_finite() || (len - 1.0).abs() > 1e-9 {
            return Err(MembraneError::InvalidParameter {
                name: "wall.normal (length)",
                value: len,
                reason: "the wall normal must be a unit vector (|n| = 1 within 1e-9)",
            });
        }
        Ok(Self { point, normal })
    }

    /// A point on the wall.
    pub fn point(&self) -> Pt2 {
        self.point
    }

    /// The unit normal, pointing into the fluid.
    pub fn normal(&self) -> Vec2 {
        self.normal
    }

    /// Signed distance of `p` from the wall (positive on the fluid side).
    pub fn distance(&self, p: &Pt2) -> f64 {
        (p - self.point).dot(&self.normal)
    }
}

/// What a repulsion call found.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RepulsionReport {
    /// Number of interacting pairs (vertex–vertex or vertex–wall) within the cut-off.
    pub pairs: usize,
    /// Smallest distance among the interacting pairs (∞ if none).
    pub min_distance: f64,
}

/// Reusable buffers of the binning search (owned by the caller, one per thread).
#[derive(Debug, Clone, Default)]
pub struct RepulsionScratch {
    cell_start: Vec<usize>,
    items: Vec<usize>,
    cell_of: Vec<usize>,
}

impl RepulsionScratch {
    /// Empty scratch; buffers grow on first use and are reused afterwards.
    pub fn new() -> Self {
        Self::default()
    }

    /// Total capacity held (elements), to check that warm calls do not reallocate.
    pub fn capacity(&self) -> usize {
        self.cell_start.capacity() + self.items.capacity() + self.cell_of.capacity()
    }
}

fn check_lengths(name_x: &'static str, x: &[Pt2], name_f: &'static str, f: &[Vec2]) -> Result<()> {
    if x.len() != f.len() {
        return Err(MembraneError::LengthMismatch {
            name: name_f,
            expected: x.len(),
            got: f.len(),
        });
    }
    if let Some(index) = x.iter().position(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(MembraneError::NonFiniteInput {
            name: name_x,
            index,
        });
    }
    Ok(())
}

/// Adds the vertex–vertex repulsion between body `a` (positions `a`, forces `fa`) and body `b` into both force
/// buffers (equal and opposite pair forces; never overwrites). See the module doc for the law and the search.
///
/// On `Err` the buffers may already hold part of the contributions: discard them.
///
/// # Errors
/// [`MembraneError::LengthMismatch`], [`MembraneError::NonFiniteInput`], invalid `params`
/// ([`RepulsionParams::validate`]), [`MembraneError::CoincidentVertices`] when two vertices are closer than
/// [`MIN_CONTACT_DISTANCE`] Δx.
pub fn accumulate_repulsion(
    a: &[Pt2],
    fa: &mut [Vec2],
    b: &[Pt2],
    fb: &mut [Vec2],
    params: &RepulsionParams,
    scratch: &mut RepulsionScratch,
) -> Result<RepulsionReport> {
    params.validate()?;
    check_lengths("a", a, "fa", fa)?;
    check_lengths("b", b, "fb", fb)?;
    let mut report = RepulsionReport {
        pairs: 0,
        min_distance: f64::INFINITY,
    };
    if a.is_empty() || b.is_empty() {
        return Ok(report);
    }
    let rc = params.cutoff;
    let rc2 = rc * rc;
    let dmin = MIN_CONTACT_DISTANCE * params.dx;
    let (lo, hi) = crate::geometry::bounding_box(b);
    let w = hi.x - lo.x;
    let h = hi.y - lo.y;
    // Cell size ≥ cut-off, grown so that the grid has at most 4 n_b + 64 cells.
    let max_cells = (4 * b.len() + 64) as f64;
    let mut cell = rc;
    let cells_at = |c: f64| ((w / c).floor() + 1.0) * ((h / c).floor() + 1.0);
    if cells_at(cell) > max_cells {
        cell *= (cells_at(cell) / max_cells).sqrt();
        while cells_at(cell) > max_cells {
            cell *= 1.25;
        }
    }
    let nx = (w / cell).floor() as usize + 1;
    let ny = (h / cell).floor() as usize + 1;
    let ncell = nx * ny;
    let s = scratch;
    s.cell_start.clear();
    s.cell_start.resize(ncell + 1, 0);
    s.cell_of.clear();
    for p in b {
        let cx = (((p.x - lo.x) / cell) as usize).min(nx - 1);
        let cy = (((p.y - lo.y) / cell) as usize).min(ny - 1);
        let c = cy * nx + cx;
        s.cell_of.push(c);
        s.cell_start[c + 1] += 1;
    }
    for c in 0..ncell {
        s.cell_start[c + 1] += s.cell_start[c];
    }
    s.items.clear();
    s.items.resize(b.len(), 0);
    // Fill using cell_of as a moving cursor per cell: iterate in reverse with the end offsets.
    for (j, &c) in s.cell_of.iter().enumerate().rev() {
        s.cell_start[c + 1] -= 1;
        let slot = s.cell_start[c + 1];
        s.items[slot] = j;
    }
    // After the reverse fill, cell_start[c + 1] holds the start of cell c; shift back to standard CSR.
    for c in 0..ncell {
        s.cell_start[c] = s.cell_start[c + 1];
    }
    s.cell_start[ncell] = b.len();
    let (xlo, xhi, ylo, yhi) = (lo.x - rc, hi.x + rc, lo.y - rc, hi.y + rc);
    for (i, p) in a.iter().enumerate() {
        if p.x < xlo || p.x > xhi || p.y < ylo || p.y > yhi {
            continue;
        }
        let cx = ((p.x - lo.x) / cell).floor() as i64;
        let cy = ((p.y - lo.y) / cell).floor() as i64;
        let x0 = (cx - 1).max(0) as usize;
        let x1 = ((cx + 1).min(nx as i64 - 1)).max(0) as usize;
        let y0 = (cy - 1).max(0) as usize;
        let y1 = ((cy + 1).min(ny as i64 - 1)).max(0) as usize;
        for yy in y0..=y1 {
            for xx in x0..=x1 {
                let c = yy * nx + xx;
                for &j in &s.items[s.cell_start[c]..s.cell_start[c + 1]] {
                    let r = p - b[j];
                    let d2 = r.norm_squared();
                    if d2 >= rc2 {
                        continue;
                    }
                    let d = d2.sqrt();
                    if d <= dmin {
                        return Err(MembraneError::CoincidentVertices {
                            vertex_a: i,
                            vertex_b: j,
                            distance: d,
                        });
                    }
                    let force = r * (params.force_magnitude(d) / d);
                    fa[i] += force;
                    fb[j] -= force;
                    report.pairs += 1;
                    report.min_distance = report.min_distance.min(d);
                }
            }
        }
    }
    Ok(report)
}

/// Total pair energy Σ_{i∈a, j∈b} E(|a_i − b_j|) by brute force, O(n_a n_b): for diagnostics and tests.
///
/// # Errors
/// Invalid `params`, or [`MembraneError::CoincidentVertices`].
pub fn repulsion_energy(a: &[Pt2], b: &[Pt2], params: &RepulsionParams) -> Result<f64> {
    params.validate()?;
    let dmin = MIN_CONTACT_DISTANCE * params.dx;
    let mut e = 0.0;
    for (i, p) in a.iter().enumerate() {
        for (j, q) in b.iter().enumerate() {
            let d = (p - q).norm();
            if d < params.cutoff {
                if d <= dmin {
                    return Err(MembraneError::CoincidentVertices {
                        vertex_a: i,
                        vertex_b: j,
                        distance: d,
                    });
                }
                e += params.pair_energy(d);
            }
        }
    }
    Ok(e)
}

/// Adds the wall repulsion on the vertices `x` into `f` (never overwrites): for signed distance
/// 0 < d < d_c, F = |F|(d) n (the wall normal). The wall's reaction is not returned.
///
/// # Errors
/// [`MembraneError::LengthMismatch`], [`MembraneError::NonFiniteInput`], invalid `params`,
/// [`MembraneError::WallPenetration`] for a vertex at d ≤ [`MIN_CONTACT_DISTANCE`] Δx (on or behind the wall);
/// on `Err`, `f` may hold partial contributions.
pub fn accumulate_wall_repulsion(
    x: &[Pt2],
    f: &mut [Vec2],
    wall: &Wall,
    params: &RepulsionParams,
) -> Result<RepulsionReport> {
    params.validate()?;
    check_lengths("x", x, "f", f)?;
    let dmin = MIN_CONTACT_DISTANCE * params.dx;
    let mut report = RepulsionReport {
        pairs: 0,
        min_distance: f64::INFINITY,
    };
    for (i, p) in x.iter().enumerate() {
        let d = wall.distance(p);
        if d >= params.cutoff {
            continue;
        }
        if d <= dmin {
            return Err(MembraneError::WallPenetration {
                vertex: i,
                distance: d,
            });
        }
        f[i] += wall.normal * params.force_magnitude(d);
        report.pairs += 1;
        report.min_distance = report.min_distance.min(d);
    }
    Ok(report)
}

/// Wall energy Σ_i E(d_i) with E as [`RepulsionParams::pair_energy`].
///
/// # Errors
/// Invalid `params`, or [`MembraneError::WallPenetration`].
pub fn wall_repulsion_energy(x: &[Pt2], wall: &Wall, params: &RepulsionParams) -> Result<f64> {
    params.validate()?;
    let dmin = MIN_CONTACT_DISTANCE * params.dx;
    let mut e = 0.0;
    for (i, p) in x.iter().enumerate() {
        let d = wall.distance(p);
        if d < params.cutoff {
            if d <= dmin {
                return Err(MembraneError::WallPenetration {
                    vertex: i,
                    distance: d,
                });
            }
            e += params.pair_energy(d);
        }
    }
    Ok(e)
}
