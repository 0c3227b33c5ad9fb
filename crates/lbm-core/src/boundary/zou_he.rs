//! Zou–He boundaries (Zou & He 1997, Phys. Fluids 9:1591): on-node velocity, pressure and wall
//! conditions, written once for any edge in the edge's own frame.
//!
//! With n the inward normal and t the tangent of the edge, the populations are split into
//! unknown (e·n > 0), outgoing (e·n < 0) and tangential (e·n = 0). With
//! S = Σ_tangential f + 2 Σ_outgoing f and the momentum to impose j = ρu − F/2 (Guo forcing,
//! docs/model.md §4):
//!
//! * velocity given: ρ = (S − F_n/2)/(1 − u_n);
//! * density (pressure p = ρ/3) given, u_t = 0: j_n = ρ − S;
//!
//! then the unknowns are
//! f_n = f_{−n} + (2/3) j_n,
//! f_{n+t} = f_{−n−t} − ½(f_t − f_{−t}) + j_n/6 + j_t/2,
//! f_{n−t} = f_{−n+t} + ½(f_t − f_{−t}) + j_n/6 − j_t/2,
//! which is docs/model.md §4 for each of the four edges. Substituted back, they return the imposed
//! ρ and Σ f e exactly (tested).
//!
//! **Corner rule** (nodes shared by two on-node edges, owned by the y-normal wall): with inward
//! normals n₁ (x-edge) and n₂ (y-edge) and j = ρ_c u_w − F/2, the three populations along n₁,
//! n₂ and n₁ + n₂ bounce back with the momentum term f_q = f_q̄ + 6 w_q e_q·j; the buried pair
//! n₁ − n₂, n₂ − n₁ shares what remains of the density ρ_c of the diagonal neighbour, split by
//! ±(n₁ − n₂)·j/12 so that Σ f e = j. At rest this is the usual rule f₁ = f₃, f₂ = f₄, f₅ = f₇,
//! f₆ = f₈ = ½[ρ_c − (f₀ + … )] of docs/model.md §4.

use super::{Boundary, BoundaryKind, Edge, EdgeSpan, check_profile_len};

/// Smallest BGK relaxation time accepted with a Zou–He boundary (wall, velocity or pressure).
///
/// Measured (lbm-core `tests/bgk_zou_he_stability.rs`): with BGK the Zou–He on-node conditions carry
/// a linearly unstable mode below τ ≈ 0.56, whatever the Mach number and the resolution. It is not a
/// property of the corner rule: a force-driven channel periodic in x with Zou–He walls and no corner,
/// started from a 10⁻⁴ density perturbation, diverges at step 899 (τ = 0.555) and 3 499 (τ = 0.56) and
/// runs 50 000 steps at τ = 0.565; the closed channel (parabolic Zou–He inlet, pressure outlet, Zou–He
/// walls, N_H = 41 and 82) diverges at every u_max from 0.005 to 0.16 for τ ≤ 0.56 (steps 149–4 649,
/// near the inlet–wall corner, where the start-up perturbation is strongest; the same with five other
/// corner treatments and with halfway bounce-back walls and the Zou–He inlet) and runs at τ ≥ 0.58;
/// at rest, from round-off alone, it diverges at τ = 0.52 by step 449 in the middle of a wall; a
/// perturbed plug flow between a Zou–He inlet and outlet, periodic in y (no wall), diverges at step 199
/// (τ = 0.52) and 1 199 (τ = 0.55). τ = 0.5625 and 0.565 run 200 000 steps of the periodic case. With
/// TRT (Λ = 3/16, odd rate ω⁻ far from 2) the same channels run at τ = 0.505–0.52. 0.565 is the
/// smallest τ measured stable; the refusal bound is that value.
pub const BGK_ZOU_HE_TAU_MIN: f64 = 0.565;
use crate::d2q9::{C, OPPOSITE, Q, W};
use crate::{Lattice, LbmError, PdfField, Vec2};

fn dir(e: [i32; 2]) -> usize {
    C.iter().position(|c| *c == e).expect("a D2Q9 velocity")
}

#[derive(Clone, Copy, Debug)]
enum Imposed {
    Velocity(Vec2),
    Density(f64),
}

/// Direction indices of one edge frame.
#[derive(Clone, Copy, Debug)]
struct Frame {
    n: [i32; 2],
    t: [i32; 2],
    q_n: usize,
    q_nt: usize,
    q_nmt: usize,
    q_t: usize,
    q_mt: usize,
}

impl Frame {
    fn new(edge: Edge) -> Self {
        let n = edge.inward_normal();
        let t = edge.tangent();
        Self {
            n,
            t,
            q_n: dir(n),
            q_nt: dir([n[0] + t[0], n[1] + t[1]]),
            q_nmt: dir([n[0] - t[0], n[1] - t[1]]),
            q_t: dir(t),
            q_mt: dir([-t[0], -t[1]]),
        }
    }

    /// The terms of S in the order [`Frame::apply`] adds them: each known population (e·n ≤ 0) with its factor
    /// (1 tangential, 2 outgoing), by increasing index.
    fn sum_terms(&self) -> [(usize, f64); 6] {
        let mut terms = [(0, 0.0); 6];
        let mut m = 0;
        for (q, c) in C.iter().enumerate() {
            let en = c[0] * self.n[0] + c[1] * self.n[1];
            if en <= 0 {
                terms[m] = (q, if en == 0 { 1.0 } else { 2.0 });
                m += 1;
            }
        }
        terms
    }

    /// [`Frame::apply`] with an imposed velocity `u` at a run of consecutive nodes of one row, from the runs `f`
    /// (indexed by population) of their post-streaming populations and their forces: the same operations in the
    /// same order node by node (so bitwise the same values), in a loop over the nodes that vectorises.
    fn apply_run(&self, f: [&mut [f64]; Q], force: &[Vec2], u: Vec2) {
        let len = force.len();
        let mut runs = f.map(Some);
        let unknown = [self.q_n, self.q_nt, self.q_nmt];
        let [w_n, w_nt, w_nmt] = unknown.map(|q| {
            let run = runs[q].take().unwrap_or_default();
            &mut run[..len]
        });
        // the six known populations (e·n ≤ 0), read-only
        let known: [&[f64]; Q] = runs.map(|r| match r {
            Some(run) => &run[..len],
            None => &[],
        });
        let [t0, t1, t2, t3, t4, t5] = self.sum_terms().map(|(q, k)| (known[q], k));
        let (o_n, o_nt, o_nmt) = (
            known[OPPOSITE[self.q_n]],
            known[OPPOSITE[self.q_nt]],
            known[OPPOSITE[self.q_nmt]],
        );
        let (f_t, f_mt) = (known[self.q_t], known[self.q_mt]);
        let (nx, ny) = (self.n[0] as f64, self.n[1] as f64);
        let (tx, ty) = (self.t[0] as f64, self.t[1] as f64);
        let un = u.x * nx + u.y * ny;
        let ut = u.x * tx + u.y * ty;
        for k in 0..len {
            // S = Σ_tangential f + 2 Σ_outgoing f, added in the order of `apply` (1·f is f exactly)
            let s = 0.0
                + t0.1 * t0.0[k]
                + t1.1 * t1.0[k]
                + t2.1 * t2.0[k]
                + t3.1 * t3.0[k]
                + t4.1 * t4.0[k]
                + t5.1 * t5.0[k];
            let fv = force[k];
            let f_n = fv.x * nx + fv.y * ny;
            let f_tan = fv.x * tx + fv.y * ty;
            let rho = (s - 0.5 * f_n) / (1.0 - un);
            let (jn, jt) = (rho * un - 0.5 * f_n, rho * ut - 0.5 * f_tan);
            let half_dt = 0.5 * (f_t[k] - f_mt[k]);
            w_n[k] = o_n[k] + (2.0 / 3.0) * jn;
            w_nt[k] = o_nt[k] - half_dt + jn / 6.0 + 0.5 * jt;
            w_nmt[k] = o_nmt[k] + half_dt + jn / 6.0 - 0.5 * jt;
        }
    }

    #[inline]
    fn apply(&self, pdfs: &mut PdfField, i: usize, j: usize, imposed: Imposed, force: Vec2) {
        let f = pdfs.node(i, j);
        let (n, t) = (self.n, self.t);
        let mut s = 0.0;
        for q in 0..Q {
            let en = C[q][0] * n[0] + C[q][1] * n[1];
            if en == 0 {
                s += f[q];
            } else if en < 0 {
                s += 2.0 * f[q];
            }
        }
        let f_n = force.x * n[0] as f64 + force.y * n[1] as f64;
        let f_t = force.x * t[0] as f64 + force.y * t[1] as f64;
        let (jn, jt) = match imposed {
            Imposed::Velocity(u) => {
                let un = u.x * n[0] as f64 + u.y * n[1] as f64;
                let ut = u.x * t[0] as f64 + u.y * t[1] as f64;
                let rho = (s - 0.5 * f_n) / (1.0 - un);
                (rho * un - 0.5 * f_n, rho * ut - 0.5 * f_t)
            }
            Imposed::Density(rho) => (rho - s, -0.5 * f_t),
        };
        let half_dt = 0.5 * (f[self.q_t] - f[self.q_mt]);
        pdfs.set(self.q_n, i, j, f[OPPOSITE[self.q_n]] + (2.0 / 3.0) * jn);
        pdfs.set(
            self.q_nt,
            i,
            j,
            f[OPPOSITE[self.q_nt]] - half_dt + jn / 6.0 + 0.5 * jt,
        );
        pdfs.set(
            self.q_nmt,
            i,
            j,
            f[OPPOSITE[self.q_nmt]] + half_dt + jn / 6.0 - 0.5 * jt,
        );
    }
}

/// Corner rule at node (i, j) with inward normals `n1` (x-edge) and `n2` (y-edge).
fn corner(
    pdfs: &mut PdfField,
    lattice: &Lattice,
    i: usize,
    j: usize,
    n2: [i32; 2],
    u: Vec2,
    force: &[Vec2],
) {
    let n1 = if i == 0 { [1, 0] } else { [-1, 0] };
    let (ci, cj) = (
        (i as i32 + n1[0] + n2[0]) as usize,
        (j as i32 + n1[1] + n2[1]) as usize,
    );
    let rho_c: f64 = pdfs.node(ci, cj).iter().sum();
    let fv = force[lattice.index(i, j)];
    let jx = rho_c * u.x - 0.5 * fv.x;
    let jy = rho_c * u.y - 0.5 * fv.y;
    let mut f = pdfs.node(i, j);
    for e in [n1, n2, [n1[0] + n2[0], n1[1] + n2[1]]] {
        let q = dir(e);
        f[q] = f[OPPOSITE[q]] + 6.0 * W[q] * (e[0] as f64 * jx + e[1] as f64 * jy);
    }
    let ea = [n1[0] - n2[0], n1[1] - n2[1]];
    let (qa, qb) = (dir(ea), dir([-ea[0], -ea[1]]));
    let others: f64 = (0..Q).filter(|&q| q != qa && q != qb).map(|q| f[q]).sum();
    let x = 0.5 * (rho_c - others);
    let d = (ea[0] as f64 * jx + ea[1] as f64 * jy) / 12.0;
    f[qa] = x + d;
    f[qb] = x - d;
    pdfs.set_node(i, j, &f);
}

/// Zou–He velocity inlet (or any velocity-prescribed open boundary) with a per-node profile.
///
/// # Changing it during a run (ramps, pulsatile inflow)
/// The imposed velocity at node k is `u_k = s · profile[k]` with a scale `s` (1 when built). Reach the attached
/// boundary with [`Solver::boundary_mut`](crate::Solver::boundary_mut)`::<ZouHeVelocity>(edge)` and change
/// [`ZouHeVelocity::set_scale`] (e.g. a linear ramp `s = min(1, n/N)` from rest, which avoids the pressure wave
/// of an impulsive start), [`ZouHeVelocity::profile_mut`] (in place, no allocation) or
/// [`ZouHeVelocity::set_profile`]. The solver re-checks the profile length and the Mach number of the new
/// velocities before its next step and refuses them with a typed error before anything is written.
#[derive(Clone, Debug)]
pub struct ZouHeVelocity {
    edge: Edge,
    profile: Vec<Vec2>,
    scale: f64,
    span: Option<EdgeSpan>,
    frame: Frame,
}

impl ZouHeVelocity {
    /// Prescribe `profile[k]` at the k-th node along `edge` (k counts along +y on west/east
    /// edges and +x on south/north); one entry per edge node.
    pub fn new(edge: Edge, profile: Vec<Vec2>) -> Self {
        Self {
            edge,
            profile,
            scale: 1.0,
            span: None,
            frame: Frame::new(edge),
        }
    }

    /// The same velocity at every node of the edge.
    pub fn uniform(edge: Edge, u: Vec2, lattice: &Lattice) -> Self {
        Self::new(edge, vec![u; edge.len(lattice)])
    }

    /// Plane-Poiseuille inflow between on-node walls at the two ends of the edge:
    /// u_n(s) = 4 u_max s (H − s)/H² along the inward normal, H = (edge nodes − 1),
    /// zero at the wall nodes (docs/model.md §4, west inlet profile).
    pub fn parabolic(edge: Edge, u_max: f64, lattice: &Lattice) -> Self {
        let len = edge.len(lattice);
        let h = (len.max(2) - 1) as f64;
        let n = edge.inward_normal();
        let profile = (0..len)
            .map(|k| {
                let s = k as f64;
                let un = 4.0 * u_max * s * (h - s) / (h * h);
                Vec2::new(un * n[0] as f64, un * n[1] as f64)
            })
            .collect();
        Self::new(edge, profile)
    }

    /// The profile, before the scale: the imposed velocity is [`ZouHeVelocity::scale`] × `profile()[k]`.
    pub fn profile(&self) -> &[Vec2] {
        &self.profile
    }

    /// The profile, to change in place (same length; the next step re-checks the Mach number).
    pub fn profile_mut(&mut self) -> &mut [Vec2] {
        &mut self.profile
    }

    /// Replace the profile (one entry per edge node; the next step refuses another length with
    /// [`LbmError::LengthMismatch`] and a speed beyond the Mach limit with [`LbmError::MachNumber`]).
    pub fn set_profile(&mut self, profile: Vec<Vec2>) {
        self.profile = profile;
    }

    /// Scale factor `s` of the imposed velocity `u_k = s · profile[k]` \[dimensionless\] (1 when built).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Set the scale factor `s` (e.g. `min(1, n/N)` to ramp an inflow up over N steps).
    ///
    /// # Errors
    /// [`LbmError::InvalidLimit`] for a non-finite `scale` (nothing changes). The Mach limit of the scaled
    /// profile is checked by the solver before its next step.
    pub fn set_scale(&mut self, scale: f64) -> Result<(), LbmError> {
        if !scale.is_finite() {
            return Err(LbmError::InvalidLimit {
                name: "ZouHeVelocity scale",
                value: scale,
                accepted: "finite",
            });
        }
        self.scale = scale;
        Ok(())
    }
}

impl Boundary for ZouHeVelocity {
    fn name(&self) -> &'static str {
        "Zou–He velocity"
    }
    fn bgk_tau_min(&self) -> Option<f64> {
        Some(BGK_ZOU_HE_TAU_MIN)
    }
    fn edge(&self) -> Edge {
        self.edge
    }
    fn kind(&self) -> BoundaryKind {
        BoundaryKind::Open
    }
    fn max_speed(&self) -> f64 {
        self.scale.abs() * self.profile.iter().map(|u| u.norm()).fold(0.0, f64::max)
    }
    fn rebuild(&mut self, lattice: &Lattice, span: EdgeSpan) -> Result<(), LbmError> {
        check_profile_len(self.name(), self.edge, lattice, self.profile.len())?;
        self.span = Some(span);
        Ok(())
    }
    fn apply(&mut self, pdfs: &mut PdfField, force: &[Vec2], lattice: &Lattice) {
        let Some(span) = self.span else { return };
        for k in span.start..span.end {
            let (i, j) = self.edge.node(lattice, k);
            let fv = force[lattice.index(i, j)];
            self.frame.apply(
                pdfs,
                i,
                j,
                Imposed::Velocity(self.scale * self.profile[k]),
                fv,
            );
        }
    }
}

/// Zou–He pressure (density) boundary with zero tangential velocity: p = c_s² ρ_out.
#[derive(Clone, Debug)]
pub struct ZouHePressure {
    edge: Edge,
    rho: f64,
    span: Option<EdgeSpan>,
    frame: Frame,
}

impl ZouHePressure {
    /// Impose density `rho` (pressure ρ/3) on `edge`.
    pub fn new(edge: Edge, rho: f64) -> Self {
        Self {
            edge,
            rho,
            span: None,
            frame: Frame::new(edge),
        }
    }

    /// The imposed density ρ_out \[lu\] (pressure `p = c_s² ρ_out`).
    pub fn density(&self) -> f64 {
        self.rho
    }

    /// Change the imposed density during a run (reach the attached boundary with
    /// [`Solver::boundary_mut`](crate::Solver::boundary_mut)).
    ///
    /// # Errors
    /// [`LbmError::InvalidLimit`] unless `rho` is finite and > 0 (nothing changes).
    pub fn set_density(&mut self, rho: f64) -> Result<(), LbmError> {
        if !(rho.is_finite() && rho > 0.0) {
            return Err(LbmError::InvalidLimit {
                name: "ZouHePressure density",
                value: rho,
                accepted: "finite and > 0",
            });
        }
        self.rho = rho;
        Ok(())
    }
}

impl Boundary for ZouHePressure {
    fn name(&self) -> &'static str {
        "Zou–He pressure"
    }
    fn bgk_tau_min(&self) -> Option<f64> {
        Some(BGK_ZOU_HE_TAU_MIN)
    }
    fn edge(&self) -> Edge {
        self.edge
    }
    fn kind(&self) -> BoundaryKind {
        BoundaryKind::Open
    }
    fn rebuild(&mut self, _lattice: &Lattice, span: EdgeSpan) -> Result<(), LbmError> {
        if !(self.rho.is_finite() && self.rho > 0.0) {
            return Err(LbmError::BoundaryConflict {
                name: self.name(),
                edge: self.edge,
                reason: "density must be positive and finite",
            });
        }
        self.span = Some(span);
        Ok(())
    }
    fn apply(&mut self, pdfs: &mut PdfField, force: &[Vec2], lattice: &Lattice) {
        let Some(span) = self.span else { return };
        for k in span.start..span.end {
            let (i, j) = self.edge.node(lattice, k);
            let fv = force[lattice.index(i, j)];
            self.frame.apply(pdfs, i, j, Imposed::Density(self.rho), fv);
        }
    }
}

/// Zou–He on-node wall, at rest or moving with velocity `u_w` (a lid, a Couette wall).
#[derive(Clone, Debug)]
pub struct ZouHeWall {
    edge: Edge,
    velocity: Vec2,
    span: Option<EdgeSpan>,
    frame: Frame,
}

impl ZouHeWall {
    /// A wall on the nodes of `edge` moving with `velocity` (zero for no-slip).
    pub fn new(edge: Edge, velocity: Vec2) -> Self {
        Self {
            edge,
            velocity,
            span: None,
            frame: Frame::new(edge),
        }
    }

    /// A no-slip wall.
    pub fn no_slip(edge: Edge) -> Self {
        Self::new(edge, Vec2::zeros())
    }

    /// The wall velocity `u_w` \[lu\].
    pub fn velocity(&self) -> Vec2 {
        self.velocity
    }

    /// Change the wall velocity during a run (a lid or Couette wall started gradually; reach the attached
    /// boundary with [`Solver::boundary_mut`](crate::Solver::boundary_mut)). The Mach number is checked by the
    /// solver before its next step.
    ///
    /// # Errors
    /// [`LbmError::InvalidLimit`] for a non-finite component (nothing changes).
    pub fn set_velocity(&mut self, velocity: Vec2) -> Result<(), LbmError> {
        if !(velocity.x.is_finite() && velocity.y.is_finite()) {
            return Err(LbmError::InvalidLimit {
                name: "ZouHeWall velocity",
                value: if velocity.x.is_finite() {
                    velocity.y
                } else {
                    velocity.x
                },
                accepted: "finite components",
            });
        }
        self.velocity = velocity;
        Ok(())
    }
}

impl Boundary for ZouHeWall {
    fn name(&self) -> &'static str {
        "Zou–He wall"
    }
    fn bgk_tau_min(&self) -> Option<f64> {
        Some(BGK_ZOU_HE_TAU_MIN)
    }
    fn edge(&self) -> Edge {
        self.edge
    }
    fn kind(&self) -> BoundaryKind {
        BoundaryKind::OnNodeWall
    }
    fn max_speed(&self) -> f64 {
        self.velocity.norm()
    }
    fn rebuild(&mut self, _lattice: &Lattice, span: EdgeSpan) -> Result<(), LbmError> {
        self.span = Some(span);
        Ok(())
    }
    fn apply(&mut self, pdfs: &mut PdfField, force: &[Vec2], lattice: &Lattice) {
        let Some(span) = self.span else { return };
        let mut start = span.start;
        let mut end = span.end;
        if span.corners[0] {
            let (i, j) = self.edge.node(lattice, span.start);
            corner(pdfs, lattice, i, j, self.frame.n, self.velocity, force);
            start += 1;
        }
        if span.corners[1] {
            let (i, j) = self.edge.node(lattice, span.end - 1);
            corner(pdfs, lattice, i, j, self.frame.n, self.velocity, force);
            end -= 1;
        }
        if self.edge.is_x_normal() {
            for k in start..end {
                let (i, j) = self.edge.node(lattice, k);
                let fv = force[lattice.index(i, j)];
                self.frame
                    .apply(pdfs, i, j, Imposed::Velocity(self.velocity), fv);
            }
        } else if start < end {
            // the nodes between the corners are consecutive in one row: one run of each population
            let (i0, j) = self.edge.node(lattice, start);
            let runs = pdfs.row_runs(j, i0, end - start);
            let at = lattice.index(i0, j);
            self.frame
                .apply_run(runs, &force[at..at + (end - start)], self.velocity);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Populations, ghosts included, from a fixed pseudo-random sequence near the rest weights.
    fn filled(lattice: &Lattice, swapped: bool) -> PdfField {
        let mut pdfs = PdfField::new(lattice);
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for (q, a) in pdfs.arrays_mut().into_iter().enumerate() {
            for v in a.iter_mut() {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                *v = W[q] * (1.0 + 0.1 * ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5));
            }
        }
        pdfs.swapped = swapped;
        pdfs
    }

    /// The wall's row of nodes between the corners, applied as one run, equals the node-by-node rule bit for bit,
    /// on both y-normal edges, in both parities of the storage, with a body force and a moving wall.
    #[test]
    fn a_wall_row_as_one_run_equals_the_node_rule_bitwise() {
        let lattice = Lattice::channel(37, 9, false);
        let force: Vec<Vec2> = (0..lattice.len())
            .map(|k| {
                Vec2::new(
                    1e-4 * ((k % 7) as f64 - 3.0),
                    -2e-4 * ((k % 5) as f64 - 2.0),
                )
            })
            .collect();
        for edge in [Edge::South, Edge::North] {
            for swapped in [false, true] {
                let velocity = Vec2::new(0.03, 0.0);
                let mut wall = ZouHeWall::new(edge, velocity);
                let span = EdgeSpan {
                    start: 0,
                    end: lattice.nx,
                    corners: [true, true],
                };
                wall.rebuild(&lattice, span).unwrap();
                let mut run = filled(&lattice, swapped);
                let before = run.clone();
                wall.apply(&mut run, &force, &lattice);
                let mut nodes = filled(&lattice, swapped);
                for k in [0, lattice.nx - 1] {
                    let (i, j) = edge.node(&lattice, k);
                    corner(&mut nodes, &lattice, i, j, wall.frame.n, velocity, &force);
                }
                for k in 1..lattice.nx - 1 {
                    let (i, j) = edge.node(&lattice, k);
                    let fv = force[lattice.index(i, j)];
                    wall.frame
                        .apply(&mut nodes, i, j, Imposed::Velocity(velocity), fv);
                }
                assert!(
                    run != before,
                    "the wall changed nothing ({edge:?}, swapped {swapped})"
                );
                assert!(
                    run == nodes,
                    "{edge:?} wall, swapped {swapped}: the row run differs from the node-by-node rule"
                );
            }
        }
    }
}
