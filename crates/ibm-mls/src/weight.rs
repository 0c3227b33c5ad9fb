//! MLS weight functions `w(r)`, r = |X − x_k| / r_w, and the tensor-product weight W = w(r_x) w(r_y)
//! (docs/model.md §5.2).

use crate::IbmError;

/// A one-dimensional MLS weight `w(r)` on the normalised distance r = |d| / r_w ∈ [0, ∞), zero for r > 1.
///
/// The 2D weight of node k for a point X is the tensor product `W_k = w(|X − x_k|/r_w) · w(|Y − y_k|/r_w)`.
/// Implement it to try another weight; the MLS kernel ([`crate::Mls`]) is generic over it (static dispatch).
pub trait WeightFunction: Copy + Send + Sync + 'static + core::fmt::Debug {
    /// Short name, used in error messages and bench labels.
    const NAME: &'static str;
    /// Support radius r_w \[Δx\]: the weight vanishes beyond this distance along each axis.
    fn support(&self) -> f64;
    /// w(r), r ≥ 0 the distance divided by the support radius \[dimensionless\]. Must be ≥ 0.
    fn weight(&self, r: f64) -> f64;
    /// dw/dr at r ≥ 0 \[dimensionless\].
    fn weight_derivative(&self, r: f64) -> f64;
}

/// Exponential (Gaussian-like) weight, the default (docs/model.md §5.2):
/// `w(r) = exp\[−(r/α)²\]` for r ≤ 1, else 0, with α = 0.3 and support r_w = 1.5 Δx.
///
/// Source: melt_IBM `um_MLS_3d.f90` (`Weight_W3`; part.in WCON = 0.3, WSCL = 1.5), the de Tullio/Verzicco lineage of
/// the study; chosen as default for that reason \[assumption, docs/model.md §10.3\].
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exponential {
    alpha: f64,
    support: f64,
}

impl Exponential {
    /// Default shape parameter α = 0.3 \[dimensionless\].
    pub const DEFAULT_ALPHA: f64 = 0.3;
    /// Default support radius r_w = 1.5 Δx.
    pub const DEFAULT_SUPPORT: f64 = 1.5;

    /// A weight with shape parameter `alpha` ∈ (0, 1] and support radius `support` ∈ \[1, 2\] Δx.
    ///
    /// The MLS stencil is the 3×3 node block around the nearest node, so a radius above 1.5 Δx only adds weight to
    /// nodes that are already in the block; below 1 Δx the moment matrix becomes singular at nodes.
    pub fn new(alpha: f64, support: f64) -> Result<Self, IbmError> {
        if !(alpha > 0.0 && alpha <= 1.0) {
            return Err(IbmError::InvalidParameter {
                name: "Exponential::alpha",
                value: alpha,
                accepted: "0 < alpha <= 1",
            });
        }
        check_support("Exponential::support", support)?;
        Ok(Self { alpha, support })
    }

    /// Shape parameter α.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
}

impl Default for Exponential {
    fn default() -> Self {
        Self {
            alpha: Self::DEFAULT_ALPHA,
            support: Self::DEFAULT_SUPPORT,
        }
    }
}

impl WeightFunction for Exponential {
    const NAME: &'static str = "mls-exponential";
    #[inline]
    fn support(&self) -> f64 {
        self.support
    }
    #[inline]
    fn weight(&self, r: f64) -> f64 {
        if r <= 1.0 {
            let q = r / self.alpha;
            (-q * q).exp()
        } else {
            0.0
        }
    }
    #[inline]
    fn weight_derivative(&self, r: f64) -> f64 {
        if r <= 1.0 {
            let q = r / self.alpha;
            -2.0 * q / self.alpha * (-q * q).exp()
        } else {
            0.0
        }
    }
}

/// Cubic-spline weight (docs/model.md §5.2), support r_w = 1.6 Δx by default:
/// `w(r) = 2/3 − 4r² + 4r³` (r ≤ ½), `4/3 − 4r + 4r² − (4/3) r³` (½ < r ≤ 1), else 0.
///
/// Source: mls_mod default `Weight_W1` with `ds = 1.60*delta`, after Liu & Gu's meshfree textbook.
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicSpline {
    support: f64,
}

impl CubicSpline {
    /// Default support radius r_w = 1.6 Δx.
    pub const DEFAULT_SUPPORT: f64 = 1.6;

    /// A cubic spline with support radius `support` ∈ \[1, 2\] Δx (see [`Exponential::new`] for the range).
    pub fn new(support: f64) -> Result<Self, IbmError> {
        check_support("CubicSpline::support", support)?;
        Ok(Self { support })
    }
}

impl Default for CubicSpline {
    fn default() -> Self {
        Self {
            support: Self::DEFAULT_SUPPORT,
        }
    }
}

impl WeightFunction for CubicSpline {
    const NAME: &'static str = "mls-cubic";
    #[inline]
    fn support(&self) -> f64 {
        self.support
    }
    #[inline]
    fn weight(&self, r: f64) -> f64 {
        if r <= 0.5 {
            2.0 / 3.0 - 4.0 * r * r + 4.0 * r * r * r
        } else if r <= 1.0 {
            4.0 / 3.0 - 4.0 * r + 4.0 * r * r - 4.0 / 3.0 * r * r * r
        } else {
            0.0
        }
    }
    #[inline]
    fn weight_derivative(&self, r: f64) -> f64 {
        if r <= 0.5 {
            -8.0 * r + 12.0 * r * r
        } else if r <= 1.0 {
            -4.0 + 8.0 * r - 4.0 * r * r
        } else {
            0.0
        }
    }
}

fn check_support(name: &'static str, support: f64) -> Result<(), IbmError> {
    if !(1.0..=2.0).contains(&support) {
        return Err(IbmError::InvalidParameter {
            name,
            value: support,
            accepted: "1 <= support <= 2 (grid spacings)",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_spline_is_c1_at_half_and_vanishes_at_one() {
        let w = CubicSpline::default();
        let (a, b) = (w.weight(0.5 - 1e-12), w.weight(0.5 + 1e-12));
        assert!(
            (a - b).abs() < 1e-10,
            "spline not continuous at r = 1/2: {a} vs {b}"
        );
        let (da, db) = (
            w.weight_derivative(0.5 - 1e-12),
            w.weight_derivative(0.5 + 1e-12),
        );
        assert!(
            (da - db).abs() < 1e-10,
            "spline derivative not continuous at 1/2: {da} vs {db}"
        );
        assert!(
            w.weight(1.0).abs() < 1e-14,
            "spline w(1) = {} != 0",
            w.weight(1.0)
        );
    }

    #[test]
    fn weight_derivatives_match_finite_differences() {
        let e = Exponential::default();
        let c = CubicSpline::default();
        for k in 1..99 {
            let r = k as f64 / 100.0 + 0.003;
            let h = 1e-6;
            let fd_e = (e.weight(r + h) - e.weight(r - h)) / (2.0 * h);
            let fd_c = (c.weight(r + h) - c.weight(r - h)) / (2.0 * h);
            assert!(
                (fd_e - e.weight_derivative(r)).abs() < 1e-6,
                "exp dw/dr at {r}"
            );
            assert!(
                (fd_c - c.weight_derivative(r)).abs() < 1e-6,
                "spline dw/dr at {r}"
            );
        }
    }

    #[test]
    fn bad_parameters_are_typed_errors() {
        assert!(matches!(
            Exponential::new(0.0, 1.5),
            Err(IbmError::InvalidParameter { .. })
        ));
        assert!(matches!(
            Exponential::new(0.3, f64::NAN),
            Err(IbmError::InvalidParameter { .. })
        ));
        assert!(matches!(
            CubicSpline::new(0.5),
            Err(IbmError::InvalidParameter { .. })
        ));
    }
}
