//! Shape diagnostics of a closed chain: perimeter, area, centroid, stretching ratio δp, Taylor deformation,
//! inclination, reduced area.
//!
//! - δp = (P − P₀)/P₀, the study's relative perimeter change (docs/model.md §1.1 "observables").
//! - Taylor deformation D = (L − B)/(L + B), with L ≥ B the semi-axes of the ellipse having the same second area
//!   moments as the polygon: L/B = √(λ₁/λ₂), λ₁ ≥ λ₂ the eigenvalues of the central second-moment tensor
//!   [[I_xx, I_xy], [I_xy, I_yy]] (for an ellipse x²/a² + y²/b² ≤ 1: I_xx = πa³b/4, I_yy = πab³/4, so D =
//!   (a − b)/(a + b) exactly).
//! - Inclination φ = ½ atan2(2 I_xy, I_xx − I_yy) ∈ (−π/2, π/2], angle of the major axis with the x axis.
//! - Reduced area (swelling ratio) s* = 4πA/P² (docs/model.md §8.3; 1 for a circle).

use crate::geometry;
use crate::{Pt2, Vec2};

/// Diagnostics of one configuration (see the module doc for definitions).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Diagnostics {
    /// Perimeter P \[length\].
    pub perimeter: f64,
    /// Enclosed (shoelace) area A \[length²\].
    pub area: f64,
    /// Area centroid.
    pub centroid: Pt2,
    /// δp = (P − P₀)/P₀.
    pub stretch_ratio: f64,
    /// Taylor deformation D = (L − B)/(L + B) ∈ [0, 1).
    pub taylor_deformation: f64,
    /// Inclination of the major axis \[rad\], in (−π/2, π/2].
    pub inclination: f64,
    /// Reduced area 4πA/P².
    pub reduced_area: f64,
    /// Elastic energy Σ models (0 when computed from a bare polygon).
    pub elastic_energy: f64,
}

/// Perimeter P of the closed chain.
pub fn perimeter(x: &[Pt2]) -> f64 {
    geometry::perimeter(x)
}

/// Shoelace area A of the closed chain (positive counter-clockwise).
pub fn area(x: &[Pt2]) -> f64 {
    geometry::signed_area(x)
}

/// Area centroid of the polygon.
pub fn centroid(x: &[Pt2]) -> Pt2 {
    geometry::centroid(x)
}

/// Stretching ratio δp = (P − P₀)/P₀.
pub fn stretch_ratio(x: &[Pt2], rest_perimeter: f64) -> f64 {
    (geometry::perimeter(x) - rest_perimeter) / rest_perimeter
}

/// Reduced area 4πA/P².
pub fn reduced_area(x: &[Pt2]) -> f64 {
    let p = geometry::perimeter(x);
    4.0 * std::f64::consts::PI * geometry::signed_area(x) / (p * p)
}

/// Taylor deformation D and inclination φ of the equivalent-moment ellipse.
pub fn taylor_deformation_and_inclination(x: &[Pt2]) -> (f64, f64) {
    let (ixx, ixy, iyy) = geometry::second_moments(x);
    let mean = 0.5 * (ixx + iyy);
    let half_diff = (0.25 * (ixx - iyy) * (ixx - iyy) + ixy * ixy).sqrt();
    let l1 = mean + half_diff;
    let l2 = (mean - half_diff).max(0.0);
    let (a, b) = (l1.sqrt(), l2.sqrt());
    let d = if a + b > 0.0 { (a - b) / (a + b) } else { 0.0 };
    let mut phi = 0.5 * (2.0 * ixy).atan2(ixx - iyy);
    if phi <= -std::f64::consts::FRAC_PI_2 {
        phi += std::f64::consts::PI;
    }
    (d, phi)
}

/// All shape diagnostics; `elastic_energy` is left 0 (see [`crate::Membrane::diagnostics`]).
pub fn shape(x: &[Pt2], rest_perimeter: f64) -> Diagnostics {
    let (taylor_deformation, inclination) = taylor_deformation_and_inclination(x);
    Diagnostics {
        perimeter: perimeter(x),
        area: area(x),
        centroid: centroid(x),
        stretch_ratio: stretch_ratio(x, rest_perimeter),
        taylor_deformation,
        inclination,
        reduced_area: reduced_area(x),
        elastic_energy: 0.0,
    }
}

/// Net force Σ_i f_i and net torque Σ_i (x_i − o) × f_i about `origin` (z component).
pub fn net_force_and_torque(x: &[Pt2], f: &[Vec2], origin: &Pt2) -> (Vec2, f64) {
    let mut sf = Vec2::zeros();
    let mut tq = 0.0;
    for (p, fi) in x.iter().zip(f) {
        sf += fi;
        tq += geometry::cross(p - origin, *fi);
    }
    (sf, tq)
}
