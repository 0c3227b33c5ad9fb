//! Splitting the immersed boundary's per-marker loops over the caller's threads.

/// Runs the independent parts of a loop on several threads. [`crate::Ibm::set_runner`] hands one to the immersed
/// boundary, which then splits its per-marker stencil build into [`PartRunner::parts`] contiguous blocks of
/// markers, one per part. Implemented by the caller for its own thread team (this crate starts no thread); the
/// stencils do not depend on it: each marker's arithmetic is the same on every thread.
pub trait PartRunner: Send + Sync + core::fmt::Debug {
    /// Number of parts a loop is split into (1: no splitting).
    fn parts(&self) -> usize;
    /// Runs `job(p)` for every part p in `0..self.parts()`, in any order and on any threads, and returns when all
    /// are done.
    fn run(&self, job: &(dyn Fn(usize) + Sync));
}

/// Largest number of blocks a loop is split into (more parts than this leave the extra ones idle).
pub const MAX_PARTS: usize = 16;

/// Block `p` of `n` contiguous blocks of `len` items (sizes differ by at most one).
pub(crate) fn block(p: usize, n: usize, len: usize) -> core::ops::Range<usize> {
    p * len / n..(p + 1) * len / n
}
