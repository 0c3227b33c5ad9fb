//! Grid shape and periodicity.

/// Shape of a 2D lattice and which axes are periodic.
///
/// Node `(i, j)`, `0 ≤ i < nx`, `0 ≤ j < ny`, sits at position `(i, j)` in lattice units; dense
/// fields are stored row-major with `x` fastest, flat index `j * nx + i`
/// ([`Lattice::index`]). A non-periodic axis ends at its first and last node, where a boundary
/// condition must be attached (on-node Zou–He walls lie on those nodes; halfway bounce-back
/// walls lie half a spacing outside them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Lattice {
    /// Number of nodes along x.
    pub nx: usize,
    /// Number of nodes along y.
    pub ny: usize,
    /// Whether x wraps around.
    pub periodic_x: bool,
    /// Whether y wraps around.
    pub periodic_y: bool,
}

impl Lattice {
    /// A lattice periodic along both axes.
    pub fn periodic(nx: usize, ny: usize) -> Self {
        Self {
            nx,
            ny,
            periodic_x: true,
            periodic_y: true,
        }
    }

    /// A channel: periodic along x (if `periodic_x`), walls at `j = 0` and `j = ny − 1`.
    pub fn channel(nx: usize, ny: usize, periodic_x: bool) -> Self {
        Self {
            nx,
            ny,
            periodic_x,
            periodic_y: false,
        }
    }

    /// Number of nodes, `nx · ny`.
    #[inline]
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Whether the lattice has no node.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Flat index `j · nx + i` of node `(i, j)`.
    #[inline]
    pub fn index(&self, i: usize, j: usize) -> usize {
        j * self.nx + i
    }
}
