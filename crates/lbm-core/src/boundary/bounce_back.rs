//! Halfway bounce-back wall (Ladd 1994, J. Fluid Mech. 271:285; Krüger et al. 2017 §5.3).

use super::{Boundary, BoundaryKind, Edge, EdgeSpan};
use crate::d2q9::{C, OPPOSITE, Q, W};
use crate::{Lattice, LbmError, PdfField, Vec2};

/// Halfway bounce-back: a wall half a spacing outside the edge nodes, moving with `u_w`.
///
/// Each population that would stream in from the wall side is the one that left the same node
/// towards the wall, reversed: f_q(x, t + 1) = f*_q̄(x, t) + 6 w_q ρ_w e_q·u_w, with ρ_w = 1
/// (the reference density; documented approximation for moving walls). Mass is conserved
/// exactly at rest. With BGK the wall position error grows with τ; with TRT and Λ = 3/16 plane
/// Poiseuille flow is exact (tested).
#[derive(Clone, Debug)]
pub struct BounceBack {
    edge: Edge,
    velocity: Vec2,
    span: Option<EdgeSpan>,
    incoming: [usize; 3],
}

impl BounceBack {
    /// A halfway wall beyond `edge` moving tangentially with `velocity` (zero for no-slip).
    pub fn new(edge: Edge, velocity: Vec2) -> Self {
        let n = edge.inward_normal();
        let mut incoming = [0; 3];
        let mut k = 0;
        for q in 0..Q {
            if C[q][0] * n[0] + C[q][1] * n[1] > 0 {
                incoming[k] = q;
                k += 1;
            }
        }
        Self {
            edge,
            velocity,
            span: None,
            incoming,
        }
    }

    /// A resting wall.
    pub fn no_slip(edge: Edge) -> Self {
        Self::new(edge, Vec2::zeros())
    }
}

impl Boundary for BounceBack {
    fn name(&self) -> &'static str {
        "halfway bounce-back"
    }
    fn edge(&self) -> Edge {
        self.edge
    }
    fn kind(&self) -> BoundaryKind {
        BoundaryKind::HalfwayWall
    }
    fn max_speed(&self) -> f64 {
        self.velocity.norm()
    }
    fn rebuild(&mut self, _lattice: &Lattice, span: EdgeSpan) -> Result<(), LbmError> {
        self.span = Some(span);
        Ok(())
    }
    fn apply(&mut self, pdfs: &mut PdfField, _force: &[Vec2], lattice: &Lattice) {
        let Some(span) = self.span else { return };
        for k in span.start..span.end {
            let (i, j) = self.edge.node(lattice, k);
            for &q in &self.incoming {
                let eu = C[q][0] as f64 * self.velocity.x + C[q][1] as f64 * self.velocity.y;
                let v = pdfs.post_collision(OPPOSITE[q], i, j) + 6.0 * W[q] * eu;
                pdfs.set(q, i, j, v);
            }
        }
    }
}
