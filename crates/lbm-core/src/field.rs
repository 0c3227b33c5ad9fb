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
//! traffic, the minimum for D2Q9 in double precision. On Linux the storage is allocated with
//! `madvise(MADV_HUGEPAGE)` (2 MiB pages: 18 streams over hundreds of MiB otherwise miss the TLB
//! on every 4 KiB page; measured +10–15 % on 4000 × 2000, docs/performance.md).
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
        let stride = Self::row_stride(lattice.nx);
        let len = stride * (lattice.ny + 2);
        // Arrays start 56 doubles (448 B) apart modulo 512 doubles (4 KiB).
        let array_stride = len.div_ceil(512) * 512 + 56;
        let data = zeroed_storage(array_stride * Q + 8);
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

    /// Row stride for `nx` lattice columns: ghost, `X0` offset and `nx` nodes, rounded up to 8.
    fn row_stride(nx: usize) -> usize {
        (X0 + nx + 1).div_ceil(8) * 8
    }

    /// Row stride of the storage (`nx + 9` rounded up to a multiple of 8).
    #[inline]
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// Bytes of population storage (nine arrays with their ghost layers and padding).
    #[inline]
    pub fn storage_bytes(&self) -> usize {
        self.data.len() * std::mem::size_of::<f64>()
    }

    /// Whether this storage has the shape of `lattice`.
    pub fn fits(&self, lattice: &Lattice) -> bool {
        self.nx == lattice.nx
            && self.ny == lattice.ny
            && self.stride == Self::row_stride(lattice.nx)
            && self.len == self.stride * (lattice.ny + 2)
            && self.array_stride >= self.len
            && self.base + self.array_stride * (Q - 1) + self.len <= self.data.len()
    }

    /// Copy the populations (ghosts included) and the parity of `other`, a field of the same
    /// shape ([`PdfField::fits`] the same lattice), into this storage.
    pub(crate) fn copy_from(&mut self, other: &PdfField) {
        debug_assert!(self.nx == other.nx && self.ny == other.ny && self.len == other.len);
        for (dst, src) in self.arrays_mut().into_iter().zip(other.arrays()) {
            dst.copy_from_slice(src);
        }
        self.swapped = other.swapped;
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

    /// The post-streaming populations f_q of the `len` nodes (i0 …, j) of one row, indexed by q: each a
    /// contiguous run of one array (the nine populations of a node lie in nine different arrays). Boundary
    /// conditions on a y-normal edge use it to treat a row of nodes in one loop that vectorises.
    pub(crate) fn row_runs(&mut self, j: usize, i0: usize, len: usize) -> [&mut [f64]; Q] {
        let starts: [usize; Q] =
            std::array::from_fn(|q| self.stream_slot(q, i0 as isize, j as isize).1);
        let swapped = self.swapped;
        let mut by_array = self.arrays_mut().map(Some);
        std::array::from_fn(|q| {
            let a = if swapped { OPPOSITE[q] } else { q };
            let arr = by_array[a].take().unwrap_or_default();
            &mut arr[starts[q]..starts[q] + len]
        })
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
    /// Only the slots the AA pattern uses are touched: slot `data[a][g]` of a ghost `g` is read
    /// by (odd step) or was written by (natural state) the lattice node `x = g − e_a`, so for each
    /// array `a` only the ghosts one step `e_a` outside the lattice matter (3 of the 9 arrays per
    /// ghost row or column).
    ///
    /// * Swapped state (odd step next): each such ghost slot gets a copy of the slot of the
    ///   ghost's periodic image, so the odd step reads the image's post-collision populations.
    /// * Natural state (after an odd step): the population written by node x into the ghost
    ///   `g = x + e_a` is moved to the periodic image of `g`, where it belongs.
    pub(crate) fn exchange_periodic(&mut self, periodic_x: bool, periodic_y: bool) {
        if !periodic_x && !periodic_y {
            return;
        }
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
        let fill = self.swapped;
        for a in 1..Q {
            let (ex, ey) = (C[a][0] as isize, C[a][1] as isize);
            let base = self.base + a * self.array_stride;
            let pair = |this: &mut Self, gi: isize, gj: isize| {
                let (Some(ii), Some(jj)) = (wrap(gi, nx, periodic_x), wrap(gj, ny, periodic_y))
                else {
                    return;
                };
                let (g, img) = (base + this.offset(gi, gj), base + this.offset(ii, jj));
                if fill {
                    this.data[g] = this.data[img];
                } else {
                    this.data[img] = this.data[g];
                }
            };
            // Ghost rows: sources on the first or last lattice row.
            if ey != 0 {
                let gj = if ey < 0 { -1 } else { ny };
                for i in 0..nx {
                    pair(self, i + ex, gj);
                }
            }
            // Ghost columns (rows inside the lattice; the corners were done above).
            if ex != 0 {
                let gi = if ex < 0 { -1 } else { nx };
                for j in 0..ny {
                    if (0..ny).contains(&(j + ey)) {
                        pair(self, gi, j + ey);
                    }
                }
            }
        }
    }
}

/// A zero-filled vector of `n` values whose pages the kernel is asked to back with transparent
/// huge pages (Linux `madvise(MADV_HUGEPAGE)`; elsewhere, or if refused, ordinary pages).
fn zeroed_storage(n: usize) -> Vec<f64> {
    let mut v: Vec<f64> = Vec::with_capacity(n);
    advise_huge_pages(v.as_mut_ptr() as usize, n * std::mem::size_of::<f64>());
    v.resize(n, 0.0);
    v
}

#[cfg(target_os = "linux")]
#[allow(unsafe_code)]
fn advise_huge_pages(addr: usize, bytes: usize) {
    const PAGE: usize = 4096;
    const MADV_HUGEPAGE: i32 = 14;
    unsafe extern "C" {
        fn madvise(addr: *mut std::ffi::c_void, len: usize, advice: i32) -> i32;
    }
    let start = addr.div_ceil(PAGE) * PAGE;
    let end = (addr + bytes) / PAGE * PAGE;
    if end > start + (2 << 20) {
        // SAFETY: [start, end) lies inside the allocation of `bytes` bytes at `addr`, owned by
        // the caller and not yet initialised; MADV_HUGEPAGE only changes how the kernel backs
        // these pages (contents and validity are unaffected) and a failure (return value −1,
        // e.g. THP disabled) leaves ordinary pages, so the result is ignored.
        unsafe {
            madvise(start as *mut std::ffi::c_void, end - start, MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge_pages(_addr: usize, _bytes: usize) {}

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
