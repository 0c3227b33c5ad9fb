//! The bond spring: stiffness σ, rest length λ and capture distance y_cr (docs/model.md §6.4, §7).

use crate::error::{AdhesionError, non_negative, positive};

/// Linear spring of a ligand–receptor bond, with the capture distance for formation.
///
/// - Force on the body from a bond of length `y` (gap from site to wall, along the wall normal `n`, which points
///   from the wall into the fluid): `F = −σ (y − λ) n` (docs/model.md §6.4, study eq. 13). A stretched bond
///   (`y > λ`) pulls the body toward the wall, a compressed one (`y < λ`) pushes it away; the magnitude is
///   `σ |y − λ|`.
/// - A free ligand can bind only while its gap lies in the capture window `0 ≤ y < y_cr` [assumption: the
///   bond length is a non-negative distance, so a site that has crossed the wall plane cannot bind; a bond
///   that exists keeps acting, and pushes such a site back out].
///
/// Units: any consistent set (length L, energy E): `σ` [E/L² = force/length], `λ`, `y_cr` \[L\]. In the study
/// (docs/model.md §1.1–1.2) σ = 1 in units of ρν²/H (= 1.92×10⁻⁴ N/m; in lattice units σ_lu = σ̃ ν_lu²/N_H),
/// y_cr = 25 nm and λ = y_cr,eq = y_cr/2 = 12.5 nm. The study's σ = ∞ case is not a stiffness: use
/// [`crate::KineticsMode::Permanent`] (and a kinematically fixed body), not a huge σ.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BondSpring {
    /// Spring constant σ [force/length], finite and ≥ 0. Enters both the force and the Dembo/Bell rates.
    pub sigma: f64,
    /// Rest length λ = y_cr,eq \[length\], finite and ≥ 0.
    pub rest_length: f64,
    /// Capture distance y_cr \[length\], finite and > 0: free ligands bind only when `0 ≤ y < y_cr`.
    pub capture_distance: f64,
}

impl BondSpring {
    /// Spring with the given σ, λ and y_cr, validated.
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if σ or λ is negative or not finite, or y_cr is not finite and > 0.
    pub fn new(sigma: f64, rest_length: f64, capture_distance: f64) -> Result<Self, AdhesionError> {
        let s = Self {
            sigma,
            rest_length,
            capture_distance,
        };
        s.validate()?;
        Ok(s)
    }

    /// The study's reading: λ = y_cr / 2 (docs/model.md §1.1, "y_cr,eq = 0.5 y_cr").
    ///
    /// # Errors
    /// As [`BondSpring::new`].
    pub fn with_half_rest_length(sigma: f64, capture_distance: f64) -> Result<Self, AdhesionError> {
        Self::new(sigma, 0.5 * capture_distance, capture_distance)
    }

    /// Checks the invariants listed on the fields.
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] naming the first invalid field.
    pub fn validate(&self) -> Result<(), AdhesionError> {
        non_negative("sigma", self.sigma)?;
        non_negative("rest_length", self.rest_length)?;
        positive("capture_distance", self.capture_distance)?;
        Ok(())
    }

    /// Stretch `y − λ` of a bond of length `y` \[length\].
    #[inline]
    pub fn stretch(&self, y: f64) -> f64 {
        y - self.rest_length
    }

    /// Signed tension `σ (y − λ)` \[force\]: positive when stretched. The force on the body is this times `−n`.
    #[inline]
    pub fn tension(&self, y: f64) -> f64 {
        self.sigma * (y - self.rest_length)
    }

    /// Whether a free ligand at gap `y` is in the capture window `0 ≤ y < y_cr`.
    #[inline]
    pub fn in_capture_range(&self, y: f64) -> bool {
        (0.0..self.capture_distance).contains(&y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn study_spring_has_rest_length_half_the_capture_distance() {
        let s = BondSpring::with_half_rest_length(2.0, 25.0).unwrap();
        assert_eq!(s.rest_length, 12.5, "λ = y_cr/2 (docs/model.md §1.1)");
        assert_eq!(s.tension(12.5), 0.0);
        assert_eq!(s.tension(20.0), 15.0, "σ(y − λ) = 2·7.5");
        assert_eq!(
            s.tension(10.0),
            -5.0,
            "compressed bond has negative tension"
        );
        assert!(s.in_capture_range(0.0) && s.in_capture_range(24.999));
        assert!(!s.in_capture_range(25.0) && !s.in_capture_range(-1e-12));
    }

    #[test]
    fn invalid_springs_are_rejected_with_the_parameter_named() {
        let e = BondSpring::new(f64::INFINITY, 1.0, 2.0).unwrap_err();
        assert!(
            matches!(e, AdhesionError::InvalidParameter { name: "sigma", .. }),
            "{e}"
        );
        let e = BondSpring::new(1.0, -1.0, 2.0).unwrap_err();
        assert!(
            matches!(
                e,
                AdhesionError::InvalidParameter {
                    name: "rest_length",
                    ..
                }
            ),
            "{e}"
        );
        let e = BondSpring::new(1.0, 1.0, 0.0).unwrap_err();
        assert!(
            matches!(
                e,
                AdhesionError::InvalidParameter {
                    name: "capture_distance",
                    ..
                }
            ),
            "{e}"
        );
    }
}
