//! Splitting the immersed boundary's per-marker loops over the caller's threads.

use std::sync::Mutex;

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

/// Runs `f` on every block of `blocks` (the first `parts` entries are `Some`), one block per runner part, and
/// returns the error of the lowest-numbered failing block — the one a single thread visiting the blocks in order
/// would have met first. Blocks a runner skipped run on the calling thread. Allocation-free.
pub(crate) fn run_blocks<T: Send>(
    runner: &dyn PartRunner,
    blocks: [Option<T>; MAX_PARTS],
    f: &(dyn Fn(T) -> Result<(), crate::IbmError> + Sync),
) -> Result<(), crate::IbmError> {
    let cells = blocks.map(Mutex::new);
    let errors: [Mutex<Option<crate::IbmError>>; MAX_PARTS] =
        std::array::from_fn(|_| Mutex::new(None));
    let go = |p: usize| {
        if let Some(b) = cells.get(p).and_then(|c| lock(c).take())
            && let Err(e) = f(b)
        {
            *lock(&errors[p]) = Some(e);
        }
    };
    runner.run(&go);
    for p in 0..MAX_PARTS {
        go(p);
    }
    for e in errors {
        if let Some(e) = e.into_inner().unwrap_or_else(|e| e.into_inner()) {
            return Err(e);
        }
    }
    Ok(())
}

/// Locks a mutex of a block split (a poisoned one still holds valid data: each block is taken once).
pub(crate) fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The runner to split a loop of `n` items over: one of more than one part, for at least two items per part.
pub(crate) fn active(
    runner: Option<&dyn PartRunner>,
    n: usize,
) -> Option<(&dyn PartRunner, usize)> {
    let r = runner?;
    let parts = r.parts().clamp(1, MAX_PARTS);
    (parts > 1 && n >= 2 * parts).then_some((r, parts))
}
