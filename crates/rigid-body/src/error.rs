//! Typed errors of the rigid-body crate.
//!
//! Every variant names the offending parameter, its value and the accepted limit, so that bad input never panics
//! and never produces NaN (house style, `brief.md`).

/// Everything that can go wrong when building, loading or integrating a [`crate::RigidBody2`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RigidBodyError {
    /// A scalar parameter (radius, side, spacing, density, time step, …) is outside its accepted range.
    #[error("invalid parameter `{name}` = {value}: must be {limit}")]
    InvalidParameter {
        /// Name of the parameter as it appears in the API.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Human-readable accepted range, e.g. "finite and > 0".
        limit: &'static str,
    },
    /// The (effective) mass is not a finite positive number.
    ///
    /// Occurs with an explicit non-positive mass, or with
    /// [`crate::InternalFluid::RigidBodyApproximation`] when the fluid density is not smaller than the body density
    /// (effective mass `m (1 − ρ_f/ρ_p) ≤ 0`).
    #[error("non-positive {what} = {value}: must be finite and > 0")]
    NonPositiveMass {
        /// Which mass: "mass" or "effective mass m(1 − ρ_f/ρ_p)".
        what: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The (effective) moment of inertia about the centroid is not a finite positive number.
    #[error("non-positive {what} = {value}: must be finite and > 0")]
    NonPositiveInertia {
        /// Which inertia: "moment of inertia" or "effective moment of inertia I(1 − ρ_f/ρ_p)".
        what: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The shape cannot bound a rigid body (too few vertices, zero area, self-intersection, non-finite vertex).
    #[error("degenerate {shape}: {reason}")]
    DegenerateShape {
        /// Shape kind: "polygon", "disk", "ellipse" or "rectangle".
        shape: &'static str,
        /// What is wrong, with the offending index or value.
        reason: String,
    },
    /// A load (force or torque) handed to the body is NaN or infinite. The accumulators are left unchanged.
    #[error("non-finite {what} at index {index:?}: ({x}, {y})")]
    NonFiniteLoad {
        /// "marker force", "vertex force", "force", "torque" or "application point".
        what: &'static str,
        /// Marker or vertex index, `None` for a single load.
        index: Option<usize>,
        /// x component (or the torque value).
        x: f64,
        /// y component (0 for a torque).
        y: f64,
    },
    /// A slice handed to the body does not have one entry per marker (or vertex).
    #[error("length mismatch for {what}: expected {expected}, found {found}")]
    LengthMismatch {
        /// "marker forces", "vertex forces", "marker weights".
        what: &'static str,
        /// Required length.
        expected: usize,
        /// Provided length.
        found: usize,
    },
    /// The update would produce a non-finite state (overflow from extreme loads or time steps).
    /// Nothing was committed: the body keeps its previous state and its accumulated loads.
    #[error("integration would produce a non-finite state at step {step} (dt = {dt})")]
    NonFiniteState {
        /// Number of completed steps of the body.
        step: u64,
        /// The time step of the rejected update.
        dt: f64,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, RigidBodyError>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(RigidBodyError::InvalidParameter {
            name,
            value,
            limit: "finite and > 0",
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RigidBodyError::InvalidParameter {
            name,
            value,
            limit: "finite",
        })
    }
}
