//! Run-time choice of serial or parallel cell loops.

/// How the cell loops run. Results are bitwise identical either way (each node's arithmetic is
/// the same; only the order in which rows are visited differs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Threads {
    /// One thread.
    Serial,
    /// Rows distributed over rayon's global thread pool (feature `parallel`); set the number of
    /// threads with `RAYON_NUM_THREADS` or a custom pool.
    #[cfg(feature = "parallel")]
    Rayon,
}

impl Default for Threads {
    /// `Threads::Rayon` when the `parallel` feature is on, else [`Threads::Serial`].
    fn default() -> Self {
        #[cfg(feature = "parallel")]
        {
            Threads::Rayon
        }
        #[cfg(not(feature = "parallel"))]
        {
            Threads::Serial
        }
    }
}
