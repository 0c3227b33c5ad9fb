//! Boundary markers fixed in the body frame, and their world positions and velocities.
//!
//! Discretisation of docs/model.md §5.1: a closed counter-clockwise chain of vertices `r_k` (body frame, relative to
//! the centroid); element `l` joins vertex `l` to vertex `l + 1 (mod n)`; its marker sits at the element centroid
//! (edge midpoint) `(r_l + r_{l+1})/2`, its weight is the element length `ds_l = |r_{l+1} − r_l|`, and its outward
//! unit normal is `(t_y, −t_x)` with `t` the unit tangent.
//!
//! World quantities for centroid `c`, rotation `R(θ)`, velocity `v` and angular velocity `ω`:
//! `x = c + R r`, `u = v + ω × (R r) = v + ω (−(R r)_y, (R r)_x)`, `n = R n_body`.

use crate::error::{Result, RigidBodyError};
use crate::{Pt2, Vec2};

/// Body-frame boundary chain with world-frame caches of vertices and markers.
///
/// All world buffers are allocated once at construction and overwritten in place by [`BodyMarkers::update`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BodyMarkers {
    body_vertices: Vec<Vec2>,
    body_markers: Vec<Vec2>,
    body_normals: Vec<Vec2>,
    weights: Vec<f64>,
    vertex_positions: Vec<Pt2>,
    vertex_velocities: Vec<Vec2>,
    positions: Vec<Pt2>,
    velocities: Vec<Vec2>,
    normals: Vec<Vec2>,
}

impl BodyMarkers {
    /// Markers of the closed counter-clockwise chain `vertices` (body frame, relative to the centroid).
    ///
    /// World buffers are initialised for the body at rest at the origin with angle 0; call
    /// [`BodyMarkers::update`] to place them.
    ///
    /// # Errors
    /// [`RigidBodyError::DegenerateShape`] for fewer than 3 vertices, a non-finite vertex or a zero-length element.
    pub fn from_vertices(vertices: Vec<Vec2>) -> Result<Self> {
        let n = vertices.len();
        if n < 3 {
            return Err(RigidBodyError::DegenerateShape {
                shape: "polygon",
                reason: format!("marker chain has {n} vertices, at least 3 required"),
            });
        }
        let mut body_markers = Vec::with_capacity(n);
        let mut body_normals = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n);
        for l in 0..n {
            let (a, b) = (vertices[l], vertices[(l + 1) % n]);
            let len = (b - a).norm();
            if !(len.is_finite() && len > 0.0) {
                return Err(RigidBodyError::DegenerateShape {
                    shape: "polygon",
                    reason: format!("element {l} has length {len} (must be finite and > 0)"),
                });
            }
            let t = (b - a) / len;
            body_markers.push(0.5 * (a + b));
            body_normals.push(Vec2::new(t.y, -t.x));
            weights.push(len);
        }
        let mut m = Self {
            vertex_positions: vec![Pt2::origin(); n],
            vertex_velocities: vec![Vec2::zeros(); n],
            positions: vec![Pt2::origin(); n],
            velocities: vec![Vec2::zeros(); n],
            normals: body_normals.clone(),
            body_vertices: vertices,
            body_markers,
            body_normals,
            weights,
        };
        m.update(Pt2::origin(), 0.0, Vec2::zeros(), 0.0);
        Ok(m)
    }

    /// Number of markers (= number of elements = number of vertices).
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// Always false (a chain has at least 3 markers); present for API symmetry with `len`.
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// Overwrites the world buffers for centroid `centroid`, angle `angle` \[rad, counter-clockwise\], velocity
    /// `velocity` and angular velocity `omega` \[rad/time\]: `x = c + R r`, `u = v + ω × R r`, `n = R n_body`.
    ///
    /// Allocation-free; `O(n)`.
    pub fn update(&mut self, centroid: Pt2, angle: f64, velocity: Vec2, omega: f64) {
        let (s, c) = angle.sin_cos();
        let rot = |r: Vec2| Vec2::new(c * r.x - s * r.y, s * r.x + c * r.y);
        for (k, r0) in self.body_vertices.iter().enumerate() {
            let r = rot(*r0);
            self.vertex_positions[k] = centroid + r;
            self.vertex_velocities[k] = velocity + omega * Vec2::new(-r.y, r.x);
        }
        for (l, r0) in self.body_markers.iter().enumerate() {
            let r = rot(*r0);
            self.positions[l] = centroid + r;
            self.velocities[l] = velocity + omega * Vec2::new(-r.y, r.x);
            self.normals[l] = rot(self.body_normals[l]);
        }
    }

    /// Body-frame vertices `r_k` relative to the centroid.
    pub fn body_vertices(&self) -> &[Vec2] {
        &self.body_vertices
    }
    /// Body-frame markers (element midpoints) relative to the centroid.
    pub fn body_markers(&self) -> &[Vec2] {
        &self.body_markers
    }
    /// Marker weights: element lengths `ds_l` \[length\] (rotation-invariant).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// World marker positions as of the last [`BodyMarkers::update`].
    pub fn positions(&self) -> &[Pt2] {
        &self.positions
    }
    /// World marker velocities `v + ω × r` as of the last update (the desired velocity `U^d` of direct forcing).
    pub fn velocities(&self) -> &[Vec2] {
        &self.velocities
    }
    /// World outward unit normals of the elements as of the last update.
    pub fn normals(&self) -> &[Vec2] {
        &self.normals
    }
    /// World vertex positions as of the last update (bond and contact models act on vertices).
    pub fn vertex_positions(&self) -> &[Pt2] {
        &self.vertex_positions
    }
    /// World vertex velocities `v + ω × r` as of the last update.
    pub fn vertex_velocities(&self) -> &[Vec2] {
        &self.vertex_velocities
    }
}
