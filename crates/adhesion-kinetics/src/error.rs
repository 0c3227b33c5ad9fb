//! Typed errors of the crate.
//!
//! Every fallible call returns [`AdhesionError`]; each variant names the offending parameter (or rate, ligand,
//! wall), its value and the accepted limit, so that bad input never panics and never produces a NaN.

use thiserror::Error;

/// Errors returned by the adhesion-kinetics crate.
///
/// When an error is returned by [`crate::BondPopulation::update`], the population is left exactly as it was
/// before the call (decisions are computed first and committed only when the whole step is valid).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AdhesionError {
    /// A parameter is negative, zero where it must be positive, or not finite.
    #[error("invalid parameter {name} = {value}: must be {limit}")]
    InvalidParameter {
        /// Name of the parameter (e.g. `"k_r0"`, `"capture_distance"`).
        name: &'static str,
        /// Value that was given.
        value: f64,
        /// Accepted range in words (e.g. `"finite and >= 0"`).
        limit: &'static str,
    },

    /// A rate times the time step exceeds the documented accuracy limit
    /// ([`crate::KineticsOptions::max_k_dt`]), or the rate overflowed to infinity.
    #[error(
        "{rate} = {value} (ligand {ligand_id}, stretch {stretch}) with dt = {dt} gives k*dt = {k_dt}, above the \
         accuracy limit {limit}; reduce dt or raise KineticsOptions::max_k_dt"
    )]
    RateStepTooLarge {
        /// Which rate: `"k_on"` (formation) or `"k_off"` (rupture).
        rate: &'static str,
        /// Rate value [1/time].
        value: f64,
        /// Time step \[time\].
        dt: f64,
        /// Product k·dt (dimensionless).
        k_dt: f64,
        /// Accepted maximum of k·dt.
        limit: f64,
        /// Ligand whose rate was too large.
        ligand_id: u64,
        /// Bond stretch y − λ at which the rate was evaluated \[length\].
        stretch: f64,
    },

    /// A rate law returned a negative or NaN rate (a bug in a user-defined [`crate::RateLaw`]).
    #[error("{rate} = {value} at stretch {stretch} is not a rate: must be finite and >= 0")]
    InvalidRate {
        /// Which rate: `"k_on"` or `"k_off"`.
        rate: &'static str,
        /// Value returned by the law.
        value: f64,
        /// Stretch at which it was evaluated \[length\].
        stretch: f64,
    },

    /// A ligand refers to an element outside the body's chain.
    #[error("ligand {ligand_id} sits on element {element}, but the body has {n_elements} elements")]
    ElementOutOfRange {
        /// Ligand id.
        ligand_id: u64,
        /// Element index given.
        element: usize,
        /// Number of elements (= vertices of the closed chain).
        n_elements: usize,
    },

    /// Two ligands share an id (ids key the random streams, so they must be unique).
    #[error(
        "ligand id {ligand_id} appears more than once; ids key the random streams and must be unique"
    )]
    DuplicateLigandId {
        /// The repeated id.
        ligand_id: u64,
    },

    /// A slice has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    LengthMismatch {
        /// Which slice (`"vertices"`, `"forces"`, `"bonds"`).
        what: &'static str,
        /// Length given.
        got: usize,
        /// Length expected.
        expected: usize,
    },

    /// A ligand site position is not finite (a vertex is NaN or infinite).
    #[error("site of ligand {ligand_id} on element {element} is not finite")]
    NonFiniteSite {
        /// Ligand id.
        ligand_id: u64,
        /// Element index.
        element: usize,
    },

    /// A bond refers to a wall the substrate does not have.
    #[error(
        "bond of ligand {ligand_id} refers to wall {wall}, but the substrate has {n_walls} walls"
    )]
    WallOutOfRange {
        /// Ligand id.
        ligand_id: u64,
        /// Wall index stored in the bond.
        wall: usize,
        /// Number of walls in the substrate passed.
        n_walls: usize,
    },

    /// `update` was called with a step index that is not larger than the previous one (the step index is the
    /// random counter, so reusing it would repeat the same draws).
    #[error(
        "step {step} is not after the last processed step {last}; step indices must strictly increase"
    )]
    StepNotIncreasing {
        /// Step given.
        step: u64,
        /// Last processed step.
        last: u64,
    },
}

/// `Ok` if `value` is finite and `>= 0`.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, AdhesionError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(AdhesionError::InvalidParameter {
            name,
            value,
            limit: "finite and >= 0",
        })
    }
}

/// `Ok` if `value` is finite and `> 0`.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, AdhesionError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(AdhesionError::InvalidParameter {
            name,
            value,
            limit: "finite and > 0",
        })
    }
}

/// `Ok` if `value` is finite (any sign).
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, AdhesionError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(AdhesionError::InvalidParameter {
            name,
            value,
            limit: "finite",
        })
    }
}

/// `Ok` if `value` lies in the closed unit interval.
pub(crate) fn unit_closed(name: &'static str, value: f64) -> Result<f64, AdhesionError> {
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(AdhesionError::InvalidParameter {
            name,
            value,
            limit: "in [0, 1]",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validators_reject_nan_infinity_and_wrong_signs() {
        assert!(non_negative("x", f64::NAN).is_err());
        assert!(non_negative("x", -1e-300).is_err());
        assert!(non_negative("x", 0.0).is_ok());
        assert!(positive("x", 0.0).is_err());
        assert!(positive("x", f64::INFINITY).is_err());
        assert!(finite("x", f64::NEG_INFINITY).is_err());
        assert!(unit_closed("x", 1.0 + 1e-15).is_err());
        assert!(unit_closed("x", f64::NAN).is_err());
        let e = non_negative("k_r0", -2.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid parameter k_r0 = -2: must be finite and >= 0"
        );
    }
}
