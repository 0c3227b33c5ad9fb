//! The crate's error type, [`MembraneError`].
//!
//! Every variant names the offending parameter or element, the value found and, where there is one, the accepted
//! limit, so that a user's configuration error can be fixed from the message alone.

use thiserror::Error;

/// Errors returned by the membrane crate (degenerate geometry, invalid parameters, unstable or diverging runs).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MembraneError {
    /// A closed chain needs at least three vertices.
    #[error("a closed chain needs at least {min} vertices, got {n}")]
    TooFewVertices {
        /// Number of vertices supplied.
        n: usize,
        /// Minimum accepted (3).
        min: usize,
    },
    /// An edge (from vertex `edge` to vertex `edge + 1 mod n`) is shorter than the accepted minimum.
    #[error(
        "edge {edge} has length {length:e}, below the minimum {min:e} (coincident consecutive vertices)"
    )]
    ZeroLengthEdge {
        /// Edge index (edge i joins vertex i to vertex i + 1 mod n).
        edge: usize,
        /// Its length.
        length: f64,
        /// The minimum accepted length ([`crate::mesh::MIN_RELATIVE_EDGE_LENGTH`] × chain extent).
        min: f64,
    },
    /// Two non-adjacent edges of the chain intersect or touch.
    #[error("the chain self-intersects: edges {edge_a} and {edge_b} cross")]
    SelfIntersecting {
        /// First edge index.
        edge_a: usize,
        /// Second edge index.
        edge_b: usize,
    },
    /// The shoelace area is zero or negative: the vertices are clockwise or collinear (the crate requires
    /// counter-clockwise order).
    #[error("the enclosed (shoelace) area is {area:e} <= 0; vertices must be counter-clockwise")]
    NonPositiveArea {
        /// Signed shoelace area found.
        area: f64,
    },
    /// A parameter that must be strictly positive (stiffness, mass, density, time step, spacing, ...) is not.
    #[error("parameter `{name}` = {value:e} must be > 0 and finite")]
    NonPositiveParameter {
        /// Parameter name.
        name: &'static str,
        /// Value supplied.
        value: f64,
    },
    /// A parameter is outside its accepted range (other than the simple positivity rule).
    #[error("parameter `{name}` = {value:e} is invalid: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Value supplied.
        value: f64,
        /// The accepted range, in words.
        reason: &'static str,
    },
    /// An input value (coordinate, velocity, force) is NaN or infinite.
    #[error("input `{name}` has a non-finite value at index {index}")]
    NonFiniteInput {
        /// Which input slice.
        name: &'static str,
        /// First offending index.
        index: usize,
    },
    /// A slice has the wrong length.
    #[error("`{name}` has length {got}, expected {expected}")]
    LengthMismatch {
        /// Which slice.
        name: &'static str,
        /// Expected length (number of vertices).
        expected: usize,
        /// Length supplied.
        got: usize,
    },
    /// The explicit structural update would be unstable: the stability number of
    /// [`crate::integrator::StabilityInfo`] is not below the limit, and the policy forbids sub-stepping.
    #[error(
        "stability number S = {stability_number:.4} >= {limit} with {substeps} sub-step(s) \
         (explicit limit exceeded; raise the sub-steps, lower k_s/k_a/k_b, raise the density, \
         or use StabilityPolicy::AutoSubstep)"
    )]
    StabilityLimitExceeded {
        /// Stability number with the requested sub-steps.
        stability_number: f64,
        /// The limit (1 for the linearised update).
        limit: f64,
        /// Sub-steps per fluid step used.
        substeps: usize,
    },
    /// Automatic sub-stepping would need more sub-steps than allowed.
    #[error("automatic sub-stepping needs {required} sub-steps, above the allowed maximum {max}")]
    TooManySubsteps {
        /// Sub-steps needed to reach the target stability number.
        required: usize,
        /// Maximum allowed by the policy.
        max: usize,
    },
    /// The state became non-finite (NaN or infinite) during a step: the run diverged.
    #[error("non-finite {quantity} at vertex {vertex} during {stage}")]
    NonFiniteState {
        /// Stage of the step (e.g. "internal forces", "position update").
        stage: &'static str,
        /// Quantity (e.g. "position", "force").
        quantity: &'static str,
        /// Vertex index.
        vertex: usize,
    },
    /// Two vertices of different bodies coincide (distance below [`crate::repulsion::MIN_CONTACT_DISTANCE`]), so
    /// the repulsion direction is undefined and its magnitude infinite.
    #[error(
        "vertex {vertex_a} of body a and vertex {vertex_b} of body b are {distance:e} apart (coincident)"
    )]
    CoincidentVertices {
        /// Vertex index in body a.
        vertex_a: usize,
        /// Vertex index in body b.
        vertex_b: usize,
        /// Their distance.
        distance: f64,
    },
    /// A vertex lies on or behind a repulsive wall (signed distance <= minimum).
    #[error("vertex {vertex} is at signed distance {distance:e} from the wall (on or behind it)")]
    WallPenetration {
        /// Vertex index.
        vertex: usize,
        /// Signed distance along the wall normal.
        distance: f64,
    },
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, MembraneError>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(MembraneError::NonPositiveParameter { name, value })
    }
}
