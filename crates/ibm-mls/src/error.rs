//! The crate's error type.

/// Every failure of `ibm-mls`: bad input (sizes, positions, parameters) or a numerical breakdown (an ill-conditioned
/// MLS moment matrix, a singular ε system). No public function panics or returns NaN on bad input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IbmError {
    /// A grid axis is too short for the kernel's support (the support would wrap onto itself or leave the domain).
    #[error("grid axis {axis} has {len} nodes; the {kernel} kernel needs at least {min}")]
    GridTooSmall {
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// Number of nodes on that axis.
        len: usize,
        /// Minimum accepted number of nodes.
        min: usize,
        /// Kernel name.
        kernel: &'static str,
    },
    /// The grid has more nodes than a `u32` index can address.
    #[error("grid of {nx} x {ny} nodes exceeds the u32 node index limit ({limit})")]
    GridTooLarge {
        /// Nodes along x.
        nx: usize,
        /// Nodes along y.
        ny: usize,
        /// Largest accepted node count.
        limit: usize,
    },
    /// A slice has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    LengthMismatch {
        /// Which slice.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The required length.
        expected: usize,
    },
    /// A marker (or probe point) lies outside the domain along a non-periodic axis, or is not finite.
    /// Non-periodic axes span `[0, n − 1]` (on-node walls).
    #[error(
        "point {index} at ({x}, {y}) is outside the domain [0, {x_max}] x [0, {y_max}] or not finite"
    )]
    OutsideDomain {
        /// Marker (or element) index.
        index: usize,
        /// x position \[lu\].
        x: f64,
        /// y position \[lu\].
        y: f64,
        /// Upper bound along x \[lu\] (infinite when periodic).
        x_max: f64,
        /// Upper bound along y \[lu\] (infinite when periodic).
        y_max: f64,
    },
    /// The MLS moment matrix `A(X) = Σ W_k p_k p_kᵀ` at a marker is singular or its 1-norm condition number exceeds
    /// the accepted limit (`IbmConfig::max_condition`).
    #[error(
        "MLS moment matrix ill-conditioned at point {index} ({x}, {y}): condition number {condition:e} > {limit:e}"
    )]
    IllConditioned {
        /// Marker (or probe) index.
        index: usize,
        /// x position \[lu\].
        x: f64,
        /// y position \[lu\].
        y: f64,
        /// Estimated 1-norm condition number (infinite when singular).
        condition: f64,
        /// Accepted limit.
        limit: f64,
    },
    /// A parameter is out of its accepted range.
    #[error("parameter {name} = {value} is out of range: {accepted}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// The accepted range, in words.
        accepted: &'static str,
    },
    /// A marker weight (element length `ds`) is not finite and positive.
    #[error("marker {index} has element length ds = {ds}; must be finite and > 0")]
    InvalidElementLength {
        /// Marker index.
        index: usize,
        /// The value given \[lu\].
        ds: f64,
    },
    /// A body chain is degenerate (fewer than 3 vertices or a zero-length element).
    #[error("vertex chain is degenerate at element {element}: {reason}")]
    DegenerateChain {
        /// Element index.
        element: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// The ε system `B c = 1` of the Pinelli/Favier spreading is not positive definite (markers closer than the
    /// kernel can resolve: their stencil vectors are linearly dependent).
    #[error(
        "epsilon system not positive definite at marker {index} (markers too dense for the kernel)"
    )]
    EpsilonSingular {
        /// Marker index where the Cholesky factorisation found a non-positive pivot.
        index: usize,
    },
    /// A non-finite value appeared in the input fields or the results (e.g. ρ ≤ 0 at a support node).
    #[error("non-finite or non-positive value in {what} at marker {index}")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// Marker index.
        index: usize,
    },
    /// No stencil has been built yet, or it was built for a different marker count.
    #[error("support cache holds {cached} markers, call rebuild() first (asked for {asked})")]
    StaleCache {
        /// Markers in the cache.
        cached: usize,
        /// Markers asked for.
        asked: usize,
    },
}
