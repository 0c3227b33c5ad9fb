//! Population storage: structure of arrays with one ghost layer, streamed in place (AA pattern).
//!
//! Nine arrays, one per direction, each of `stride · (ny + 2)` values: the lattice plus one ghost
//! layer on every side, row-major with x fastest; node i = 0 sits at storage column [`X0`] = 8 so
//! that rows start on a 64-byte cache line, and the row stride `nx + 9` is rounded up to a multiple
//! of 8. The nine arrays share one allocation and are staggered by
//! 448 bytes modulo 4 KiB, so that the nine read and nine write streams of the cell loop do not
//! alias in the L1 cache (measured: see docs/performance.md). Streaming is done in place with
//! the AA pattern (Bailey et al. 2009, *Accelerating lattice Boltzmann fluid flow simulations
//! using graphics processors*, ICPP): an even step reads and writes each node's own slots
//! (writing f*_i into the slot of ī), an odd step reads from and writes to the neighbours. Each
//! step therefore moves 9 reads + 9 writes of f64 per node (144 B) with no write-allocate
//! traffic, the minimum for D2Q9 in double precision.
//!
//! Because the storage location of a population depends on the parity of the step counter, all
//! access from outside the kernel goes through [`PdfField::get`], [`PdfField::set`] (the
//! post-streaming population f_i(x) that the next collision will read) and
//! [`PdfField::post_collision`] (the population f*_i(x) that left node x in the last step).
//!
//! | state | post-streaming f_i(x) is stored at | post-collision f*_i(x) of the last step at |
//! | --- | --- | --- |
//! | natural (even step next) | `data[i][x]` | `data[i][x + e_i]` |
//! | swapped (odd step next) | `data[ī][x − e_i]` | `data[ī][x]` |

use crate::Lattice;
use crate::d2q9::{C, OPPOSITE, Q};

/// Storage column of lattice node `i = 0` (the west ghost is at `X0 − 1`): a multiple of 8 so that
/// rows of f64 start on 64-byte boundaries.
pub const X0: usize = 8;

/// Nine population arrays with a ghost layer and the AA-pattern parity.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PdfField {
    nx: usize,
    ny: usize,
    stride: usize,
    /// Values per array (`stride · (ny + 2)`).
    len: usize,
    /// Distance between the starts of two consecutive arrays.
    array_stride: usize,
    /// Start of array 0 in `data` (chosen for 64-byte alignment; any value is correct).
    base: usize,
    data: Vec<f64>,
    /// `true` when the next kernel call is an odd (neighbour-addressing) step.
    pub(crate) swapped: bool,
}

impl PdfField {
    /// Zero-filled storage for `lattice` in the natural state.
    pub fn new(lattice: &Lattice) -> Self {
        let stride = (X0 + lattice.nx + 1).div_ceil(8) * 8;
        let len = stride * (lattice.ny + 2);
        // Arrays start 56 doubles (448 B) apart modulo 512 doubles (4 KiB).
        let array_stride = len.div_ceil(512) * 512 + 56;
        let data = vec![0.0; array_stride * Q + 8];
        let misalign = (data.as_ptr() as usize / std::mem::size_of::<f64>()) % 8;
        let base = (8 - misalign) % 8;
        Self {
            nx: lattice.nx,
            ny: lattice.ny,
            stride,
            len,
            array_stride,
            base,
            data,
            swapped: false,
        }
    }

    /// Row stride of the storage (`nx + 9` rounded up to a multiple of 8).
    #[inline]
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// Whether this storage has the shape of `lattice`.
    pub fn fits(&self, lattice: &Lattice) -> bool {
        self.nx == lattice.nx
            && self.ny == lattice.ny
            && self.len == self.stride * (lattice.ny + 2)
            && self.base + self.array_stride * (Q - 1) + self.len <= self.data.len()
    }

    /// The nine arrays (ghosts included), read-only.
    #[inline]
    pub fn arrays(&self) -> [&[f64]; Q] {
        std::array::from_fn(|q| {
            let start = self.base + q * self.array_stride;
            &self.data[start..start + self.len]
        })
    }

    /// The nine arrays as disjoint mutable slices.
    #[inline]
    pub fn arrays_mut(&mut self) -> [&mut [f64]; Q] {
        let (len, step) = (self.len, self.array_stride);
        let mut rest = &mut self.data[self.base..];
        let mut out: [&mut [f64]; Q] = Default::default();
        for (q, slot) in out.iter_mut().enumerate() {
            let (head, tail) =
                std::mem::take(&mut rest).split_at_mut(if q + 1 < Q { step } else { len });
            *slot = &mut head[..len];
            rest = tail;
        }
        out
    }

    #[inline(always)]
    fn at(&self, q: usize, o: usize) -> f64 {
        self.data[self.base + q * self.array_stride + o]
    }

    #[inline(always)]
    fn at_mut(&mut self, q: usize, o: usize) -> &mut f64 {
        &mut self.data[self.base + q * self.array_stride + o]
    }

    /// Whether the next step is an odd step (populations are in the swapped layout).
    #[inline]
    pub fn is_swapped(&self) -> bool {
        self.swapped
    }

    /// Storage offset of node (i, j); `i ∈ [−1, nx]`, `j ∈ [−1, ny]` (ghosts included).
    #[inline(always)]
    pub fn offset(&self, i: isize, j: isize) -> usize {
        debug_assert!(i >= -1 && i <= self.nx as isize && j >= -1 && j <= self.ny as isize);
        ((j + 1) as usize) * self.stride() + (X0 as isize + i) as usize
    }

    #[inline(always)]
    fn stream_slot(&self, q: usize, i: isize, j: isize) -> (usize, usize) {
        if self.swapped {
            (
                OPPOSITE[q],
                self.offset(i - C[q][0] as isize, j - C[q][1] as isize),
            )
        } else {
            (q, self.offset(i, j))
        }
    }

    /// Post-streaming population f_q at node (i, j): the value the next collision reads.
    #[inline(always)]
    pub fn get(&self, q: usize, i: usize, j: usize) -> f64 {
        let (a, o) = self.stream_slot(q, i as isize, j as isize);
        self.at(a, o)
    }

    /// Overwrite the post-streaming population f_q at node (i, j) (boundary conditions do this
    /// for the populations that streamed in from outside the domain).
    #[inline(always)]
    pub fn set(&mut self, q: usize, i: usize, j: usize, value: f64) {
        let (a, o) = self.stream_slot(q, i as isize, j as isize);
        *self.at_mut(a, o) = value;
    }

    /// The post-collision population f*_q that left node (i, j) during the last step (read by
    /// halfway bounce-back, which returns it to the same node reversed).
    #[inline(always)]
    pub fn post_collision(&self, q: usize, i: usize, j: usize) -> f64 {
        let (i, j) = (i as isize, j as isize);
        if self.swapped {
            self.at(OPPOSITE[q], self.offset(i, j))
        } else {
            self.at(q, self.offset(i + C[q][0] as isize, j + C[q][1] as isize))
        }
    }

    /// All nine post-streaming populations of node (i, j).
    #[inline]
    pub fn node(&self, i: usize, j: usize) -> [f64; Q] {
        std::array::from_fn(|q| self.get(q, i, j))
    }

    /// Overwrite all nine post-streaming populations of node (i, j).
    #[inline]
    pub fn set_node(&mut self, i: usize, j: usize, f: &[f64; Q]) {
        for (q, &v) in f.iter().enumerate() {
            self.set(q, i, j, v);
        }
    }

    /// Make the ghost layer of periodic axes consistent before an odd step, and fold back what
    /// an odd step wrote into the ghosts of periodic axes after it.
    ///
    /// * Swapped state (odd step next): every ghost whose periodic image is a lattice node gets
    ///   a copy of that node's nine slots, so the odd step reads the image's post-collision
    ///   populations.
    /// * Natural state (after an odd step): a population written by node x into the ghost
    ///   `g = x + e_q` is moved to the periodic image of `g`, where it belongs.
    pub(crate) fn exchange_periodic(&mut self, periodic_x: bool, periodic_y: bool) {
        if !periodic_x && !periodic_y {
            return;
        }
        let (nx, ny) = (self.nx as isize, self.ny as isize);
        for i in -1..=nx {
            self.exchange_one(i, -1, periodic_x, periodic_y);
            self.exchange_one(i, ny, periodic_x, periodic_y);
        }
        for j in 0..ny {
            self.exchange_one(-1, j, periodic_x, periodic_y);
            self.exchange_one(nx, j, periodic_x, periodic_y);
        }
    }

    #[inline]
    fn exchange_one(&mut self, gi: isize, gj: isize, periodic_x: bool, periodic_y: bool) {
        let (nx, ny) = (self.nx as isize, self.ny as isize);
        let wrap = |v: isize, n: isize, p: bool| -> Option<isize> {
            if (0..n).contains(&v) {
                Some(v)
            } else if p {
                Some(v.rem_euclid(n))
            } else {
                None
            }
        };
        let (Some(ii), Some(jj)) = (wrap(gi, nx, periodic_x), wrap(gj, ny, periodic_y)) else {
            return;
        };
        let g = self.offset(gi, gj);
        let img = self.offset(ii, jj);
        if self.swapped {
            for q in 0..Q {
                *self.at_mut(q, g) = self.at(q, img);
            }
        } else {
            for q in 0..Q {
                // Written by the lattice node g − e_q during the odd step?
                let (si, sj) = (gi - C[q][0] as isize, gj - C[q][1] as isize);
                if (0..nx).contains(&si) && (0..ny).contains(&sj) {
                    *self.at_mut(q, img) = self.at(q, g);
                }
            }
        }
    }
}

impl PartialEq for PdfField {
    /// Equal when the shapes, the parity and every stored population (ghosts included) agree;
    /// the position of the arrays inside the allocation does not matter.
    fn eq(&self, other: &Self) -> bool {
        self.nx == other.nx
            && self.ny == other.ny
            && self.stride == other.stride
            && self.swapped == other.swapped
            && self
                .arrays()
                .iter()
                .zip(other.arrays().iter())
                .all(|(a, b)| a == b)
    }
}
