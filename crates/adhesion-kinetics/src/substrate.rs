//! Receptor-bearing flat walls.

use crate::error::{AdhesionError, finite};
use crate::{Pt2, Vec2};

/// A straight receptor-coated wall: the line through `origin` with unit normal `normal`, which points from
/// the wall into the fluid (towards the bodies that may bind).
///
/// - Gap of a point `x`: `y = (x − origin) · n` (negative behind the wall).
/// - Tangent `t = (n_y, −n_x)` (the normal turned clockwise; `+x` for the bottom wall `n = +y`); the
///   tangential coordinate is `s = (x − origin) · t`. With an `extent = Some([s_min, s_max])` receptors exist
///   only for `s_min ≤ s ≤ s_max`; `None` means the whole line.
///
/// Lattice convention of the workspace: the channel's on-node walls are `y = 0` (bottom, `n = +y`) and
/// `y = ny − 1` (top, `n = −y`); see [`Wall::bottom`], [`Wall::top`], [`Substrate::channel`].
///
/// With the `serde` feature a deserialised wall goes through [`Wall::new`] and [`Wall::with_extent`], so a
/// zero or non-finite normal or an inverted extent is rejected and the normal is normalised.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "WallRepr"))]
pub struct Wall {
    origin: Pt2,
    normal: Vec2,
    extent: Option<[f64; 2]>,
}

impl Wall {
    /// Wall through `origin` with normal direction `normal` (normalised here).
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if the origin is not finite or the normal is zero or not finite.
    pub fn new(origin: Pt2, normal: Vec2) -> Result<Self, AdhesionError> {
        finite("wall origin x", origin.x)?;
        finite("wall origin y", origin.y)?;
        finite("wall normal x", normal.x)?;
        finite("wall normal y", normal.y)?;
        let len = normal.norm();
        if !(len.is_finite() && len > 0.0) {
            return Err(AdhesionError::InvalidParameter {
                name: "wall normal length",
                value: len,
                limit: "finite and > 0",
            });
        }
        Ok(Self {
            origin,
            normal: normal / len,
            extent: None,
        })
    }

    /// Horizontal bottom wall at height `y` with normal `+y` (the channel's wall `j = 0` for `y = 0`).
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if `y` is not finite.
    pub fn bottom(y: f64) -> Result<Self, AdhesionError> {
        Self::new(Pt2::new(0.0, y), Vec2::new(0.0, 1.0))
    }

    /// Horizontal top wall at height `y` with normal `−y` (the channel's wall `j = ny − 1` for `y = ny − 1`).
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if `y` is not finite.
    pub fn top(y: f64) -> Result<Self, AdhesionError> {
        Self::new(Pt2::new(0.0, y), Vec2::new(0.0, -1.0))
    }

    /// Restricts the receptors to the tangential range `s_min ≤ s ≤ s_max` (see the type doc for `s`).
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if a bound is not finite or `s_max < s_min`.
    pub fn with_extent(mut self, s_min: f64, s_max: f64) -> Result<Self, AdhesionError> {
        finite("wall extent s_min", s_min)?;
        finite("wall extent s_max", s_max)?;
        if s_max < s_min {
            return Err(AdhesionError::InvalidParameter {
                name: "wall extent s_max",
                value: s_max,
                limit: ">= s_min",
            });
        }
        self.extent = Some([s_min, s_max]);
        Ok(self)
    }

    /// Point on the wall line.
    pub fn origin(&self) -> Pt2 {
        self.origin
    }

    /// Unit normal, pointing from the wall into the fluid.
    pub fn normal(&self) -> Vec2 {
        self.normal
    }

    /// Unit tangent `t = (n_y, −n_x)`.
    pub fn tangent(&self) -> Vec2 {
        Vec2::new(self.normal.y, -self.normal.x)
    }

    /// Receptor range along the tangent, if restricted.
    pub fn extent(&self) -> Option<[f64; 2]> {
        self.extent
    }

    /// Gap `y = (x − origin) · n` of point `x` \[length\]; negative behind the wall.
    #[inline]
    pub fn gap(&self, x: &Pt2) -> f64 {
        (x - self.origin).dot(&self.normal)
    }

    /// Whether the foot of `x` on the wall lies inside the receptor extent (always true without an extent).
    #[inline]
    pub fn covers(&self, x: &Pt2) -> bool {
        match self.extent {
            None => true,
            Some([lo, hi]) => {
                let s = (x - self.origin).dot(&self.tangent());
                lo <= s && s <= hi
            }
        }
    }
}

/// Unvalidated serde form of [`Wall`].
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct WallRepr {
    origin: Pt2,
    normal: Vec2,
    extent: Option<[f64; 2]>,
}

#[cfg(feature = "serde")]
impl TryFrom<WallRepr> for Wall {
    type Error = AdhesionError;

    fn try_from(r: WallRepr) -> Result<Self, AdhesionError> {
        let w = Wall::new(r.origin, r.normal)?;
        match r.extent {
            Some([lo, hi]) => w.with_extent(lo, hi),
            None => Ok(w),
        }
    }
}

/// The set of receptor-bearing walls a population can bind to. Wall indices (positions in this list) are
/// stored in the bonds, so pass the same substrate to every call of a population.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Substrate {
    /// The walls; a free ligand in range of several binds to the lowest index.
    pub walls: Vec<Wall>,
}

impl Substrate {
    /// Substrate from a list of walls.
    pub fn new(walls: Vec<Wall>) -> Self {
        Self { walls }
    }

    /// One bottom wall at height `y` (normal `+y`).
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if `y` is not finite.
    pub fn bottom(y: f64) -> Result<Self, AdhesionError> {
        Ok(Self::new(vec![Wall::bottom(y)?]))
    }

    /// Both channel walls: index 0 the bottom at `y_bottom` (normal `+y`), index 1 the top at `y_top`
    /// (normal `−y`). For a lattice channel of `ny` nodes: `channel(0.0, (ny − 1) as f64)`.
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if a height is not finite or `y_top <= y_bottom`.
    pub fn channel(y_bottom: f64, y_top: f64) -> Result<Self, AdhesionError> {
        let bottom = Wall::bottom(y_bottom)?;
        let top = Wall::top(y_top)?;
        if y_top <= y_bottom {
            return Err(AdhesionError::InvalidParameter {
                name: "y_top",
                value: y_top,
                limit: "> y_bottom",
            });
        }
        Ok(Self::new(vec![bottom, top]))
    }

    /// Number of walls.
    pub fn len(&self) -> usize {
        self.walls.len()
    }

    /// Whether there is no wall (then nothing binds).
    pub fn is_empty(&self) -> bool {
        self.walls.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gap_is_signed_distance_along_the_normal_for_any_orientation() {
        // Wall through (1, 2) with normal (1, 1)/√2: point (2, 3) is √2 away.
        let w = Wall::new(Pt2::new(1.0, 2.0), Vec2::new(3.0, 3.0)).unwrap();
        assert!((w.gap(&Pt2::new(2.0, 3.0)) - 2f64.sqrt()).abs() < 1e-15);
        assert!(
            (w.gap(&Pt2::new(0.0, 1.0)) + 2f64.sqrt()).abs() < 1e-15,
            "behind the wall is negative"
        );
        assert!(
            w.gap(&Pt2::new(2.0, 1.0)).abs() < 1e-15,
            "points on the line have zero gap"
        );
        assert!((w.normal().norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn channel_walls_face_each_other() {
        let s = Substrate::channel(0.0, 30.0).unwrap();
        let x = Pt2::new(7.0, 1.5);
        assert_eq!(s.walls[0].gap(&x), 1.5);
        assert_eq!(s.walls[1].gap(&x), 28.5);
        assert_eq!(s.walls[0].tangent(), Vec2::new(1.0, 0.0));
        assert!(Substrate::channel(1.0, 1.0).is_err());
    }

    #[test]
    fn extent_limits_the_receptor_strip() {
        let w = Wall::bottom(0.0).unwrap().with_extent(2.0, 4.0).unwrap();
        assert!(w.covers(&Pt2::new(3.0, 1.0)));
        assert!(!w.covers(&Pt2::new(4.5, 1.0)));
        assert!(Wall::bottom(0.0).unwrap().with_extent(4.0, 2.0).is_err());
        assert!(Wall::new(Pt2::origin(), Vec2::zeros()).is_err());
        assert!(Wall::new(Pt2::new(f64::NAN, 0.0), Vec2::new(0.0, 1.0)).is_err());
    }
}
