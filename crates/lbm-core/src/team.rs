//! A small team of threads that stays awake between jobs, for lattices too small for a work-stealing pool.
//!
//! A coupled step on a scene lattice (a few thousand to a few hundred thousand nodes) runs the fluid's cell
//! loops for a few tens of microseconds at a time, separated by tens of microseconds of serial structure work.
//! A pool whose idle threads go to sleep pays a wake-up (a futex call, microseconds) per loop, more than the loop
//! gains on two cores. A [`Team`] keeps its threads spinning for [`Team::spin`] after each job, so the next job
//! starts within a cache-line transfer; only after that long without work does a thread park.
//!
//! The calling thread is member 0 and works too: a team of size n starts n − 1 threads. Every job is split into
//! parts by the caller ([`Team::run`]: part p of n, or [`Team::run_parts`]: one payload per part), and results do
//! not depend on which thread ran which part, so a solver on a team gives bitwise the results of one thread.

use std::cell::UnsafeCell;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Largest team size (the solver splits its rows into at most this many parts without allocating).
pub const MAX_TEAM_SIZE: usize = 16;

/// How long a team member spins after a job before it parks, unless set with [`Team::with_spin`]: longer than
/// the serial gap between two fluid loops of a coupled step (≈ 0.1 ms on the study's scenes), short enough that
/// an idle team stops using its cores within a millisecond.
pub const DEFAULT_SPIN: Duration = Duration::from_micros(1000);

/// A job as the workers see it: a type-erased pointer to the caller's closure and the function that calls it.
#[derive(Clone, Copy)]
struct JobRef {
    data: *const (),
    call: unsafe fn(*const (), usize),
}

/// Calls the closure behind `data` (of type `F`) for part `part`.
///
/// # Safety
/// `data` must point to a live `F`.
#[allow(unsafe_code)]
unsafe fn call_job<F: Fn(usize) + Sync>(data: *const (), part: usize) {
    // SAFETY: the caller guarantees `data` points to a live `F` (`Team::run` keeps it alive until every
    // member has returned from this call).
    let f = unsafe { &*data.cast::<F>() };
    f(part);
}

/// A value alone on its cache lines (128 bytes: two 64-byte lines, as adjacent-line prefetchers fetch pairs), so
/// that the members spinning on one counter do not slow the writes of another.
#[repr(align(128))]
struct Padded<T>(T);

impl<T> std::ops::Deref for Padded<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.0
    }
}

struct Shared {
    /// Incremented by the caller to post a job (and at shutdown).
    epoch: Padded<AtomicU64>,
    /// Members other than the caller that finished the current job.
    done: Padded<AtomicUsize>,
    /// The current job; written by the caller only while no member runs one (see `Team::run`).
    job: UnsafeCell<Option<JobRef>>,
    stop: AtomicBool,
    panicked: AtomicBool,
    /// Members parked (waiting on `wake`).
    sleepers: AtomicUsize,
    lock: Mutex<()>,
    wake: Condvar,
    spin: Duration,
}

// SAFETY: `job` is the only field that is not `Sync` by itself. It is written by the one thread that holds the
// team's `busy` flag, before it publishes the write with a release increment of `epoch`, and only after every
// member has acknowledged the previous job with a release increment of `done` (read with acquire); members read
// it only after an acquire load of `epoch` that observed the new value. So no read races with a write.
#[allow(unsafe_code)]
unsafe impl Sync for Shared {}
// SAFETY: the raw pointer in `job` is only dereferenced under the protocol above, on any thread.
#[allow(unsafe_code)]
unsafe impl Send for Shared {}

/// A fixed team of `size` threads (the caller and `size − 1` spawned ones) that spin between jobs.
///
/// Jobs are run with [`Team::run`] or [`Team::run_parts`]; each call returns when every part is done. Calls from
/// several threads at once, or from inside a job, do not wait for each other: the later one runs its parts one
/// after another on its own thread (same results, no parallelism). Dropping the team stops and joins its threads.
pub struct Team {
    shared: Arc<Shared>,
    workers: Vec<JoinHandle<()>>,
    busy: AtomicBool,
    size: usize,
}

impl std::fmt::Debug for Team {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Team")
            .field("size", &self.size)
            .field("spin", &self.shared.spin)
            .finish()
    }
}

impl Team {
    /// A team of `size` members (1 ≤ size ≤ [`MAX_TEAM_SIZE`]), spinning [`DEFAULT_SPIN`] between jobs.
    ///
    /// # Errors
    /// A message naming the size and its limits, or the operating system's error when a thread cannot start.
    pub fn new(size: usize) -> Result<Self, String> {
        Self::with_spin(size, DEFAULT_SPIN)
    }

    /// A team of `size` members whose threads spin for `spin` after each job before they park (a zero `spin`
    /// parks at once, the behaviour of a sleeping pool).
    ///
    /// # Errors
    /// As [`Team::new`].
    pub fn with_spin(size: usize, spin: Duration) -> Result<Self, String> {
        if !(1..=MAX_TEAM_SIZE).contains(&size) {
            return Err(format!(
                "team size {size} is outside 1..={MAX_TEAM_SIZE} (one member is the calling thread)"
            ));
        }
        let shared = Arc::new(Shared {
            epoch: Padded(AtomicU64::new(0)),
            done: Padded(AtomicUsize::new(0)),
            job: UnsafeCell::new(None),
            stop: AtomicBool::new(false),
            panicked: AtomicBool::new(false),
            sleepers: AtomicUsize::new(0),
            lock: Mutex::new(()),
            wake: Condvar::new(),
            spin,
        });
        let mut team = Team {
            shared: Arc::clone(&shared),
            workers: Vec::with_capacity(size - 1),
            busy: AtomicBool::new(false),
            size,
        };
        for index in 1..size {
            let s = Arc::clone(&shared);
            let handle = std::thread::Builder::new()
                .name(format!("lbm-team-{index}"))
                .spawn(move || worker(&s, index))
                .map_err(|e| format!("cannot start team thread {index} of {size}: {e}"))?;
            team.workers.push(handle);
        }
        Ok(team)
    }

    /// Number of members, the calling thread included.
    pub fn size(&self) -> usize {
        self.size
    }

    /// How long a member spins after a job before it parks.
    pub fn spin(&self) -> Duration {
        self.shared.spin
    }

    /// Runs `f(p)` for every part p in 0..[`Team::size`], part p on member p (part 0 on the calling thread), and
    /// returns when all are done. A panic in a part is re-raised here after every part has finished.
    #[allow(unsafe_code)]
    pub fn run<F: Fn(usize) + Sync>(&self, f: F) {
        if self.size == 1
            || self
                .busy
                .compare_exchange(false, true, Ordering::Acquire, Ordering::Relaxed)
                .is_err()
        {
            for p in 0..self.size {
                f(p);
            }
            return;
        }
        let sh = &*self.shared;
        // SAFETY: this thread holds `busy`, and the previous job (if any) was acknowledged by every member
        // (`done` read with acquire below before `busy` was released), so no member reads `job` now.
        unsafe {
            *sh.job.get() = Some(JobRef {
                data: (&raw const f).cast::<()>(),
                call: call_job::<F>,
            });
        }
        sh.done.store(0, Ordering::Relaxed);
        sh.epoch.fetch_add(1, Ordering::SeqCst);
        if sh.sleepers.load(Ordering::SeqCst) > 0 {
            let _g = sh.lock.lock().unwrap_or_else(|e| e.into_inner());
            sh.wake.notify_all();
        }
        let mine = catch_unwind(AssertUnwindSafe(|| f(0)));
        // `f` must outlive every member's call: wait for all of them, even after a panic of part 0
        let others = self.size - 1;
        let mut spins = 0u32;
        while sh.done.load(Ordering::Acquire) < others {
            spins = spins.wrapping_add(1);
            if spins.is_multiple_of(1024) {
                std::thread::yield_now();
            } else {
                std::hint::spin_loop();
            }
        }
        let theirs = sh.panicked.swap(false, Ordering::Relaxed);
        self.busy.store(false, Ordering::Release);
        if let Err(e) = mine {
            resume_unwind(e);
        }
        if theirs {
            panic!("a part of a team job panicked on a team thread");
        }
    }

    /// Runs `f(p, &mut parts[p])` for every payload, member m taking parts m, m + size, m + 2·size, …, and
    /// returns when all are done (as [`Team::run`]). Each payload is handed to exactly one call.
    #[allow(unsafe_code)]
    pub fn run_parts<T: Send, F: Fn(usize, &mut T) + Sync>(&self, parts: &mut [T], f: F) {
        let n = parts.len();
        let base = SendPtr(parts.as_mut_ptr());
        let size = self.size;
        self.run(|m| {
            let base = &base;
            let mut p = m;
            while p < n {
                // SAFETY: `p < n` is in bounds, and member m visits only indices ≡ m (mod size), so no two
                // calls get the same payload; `parts` is borrowed mutably for the whole of `run`, which
                // returns only after every member is done.
                let part = unsafe { &mut *base.0.add(p) };
                f(p, part);
                p += size;
            }
        });
    }
}

/// A raw pointer that may cross to the team's threads (see the SAFETY note in [`Team::run_parts`]).
struct SendPtr<T>(*mut T);
// SAFETY: the pointee payloads are `Send`, and `run_parts` gives each to exactly one thread.
#[allow(unsafe_code)]
unsafe impl<T: Send> Sync for SendPtr<T> {}

impl Drop for Team {
    fn drop(&mut self) {
        let sh = &*self.shared;
        sh.stop.store(true, Ordering::SeqCst);
        sh.epoch.fetch_add(1, Ordering::SeqCst);
        {
            let _g = sh.lock.lock().unwrap_or_else(|e| e.into_inner());
            sh.wake.notify_all();
        }
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

/// A member's loop: wait for a new epoch (spinning, then parked), run its part, acknowledge.
#[allow(unsafe_code)]
fn worker(sh: &Shared, index: usize) {
    let mut seen = 0u64;
    loop {
        seen = wait_for_epoch(sh, seen);
        if sh.stop.load(Ordering::Acquire) {
            return;
        }
        // SAFETY: the acquire load in `wait_for_epoch` observed the caller's release increment, which follows
        // its write of `job`; the caller does not write `job` again before this member's `done` increment.
        let job = unsafe { *sh.job.get() };
        if let Some(job) = job {
            // SAFETY: `Team::run` keeps the closure alive until every member has incremented `done`.
            let r = catch_unwind(AssertUnwindSafe(|| unsafe { (job.call)(job.data, index) }));
            if r.is_err() {
                sh.panicked.store(true, Ordering::Relaxed);
            }
        }
        sh.done.fetch_add(1, Ordering::Release);
    }
}

/// Waits until the epoch differs from `seen` and returns it: spins for the team's spin time, then parks.
fn wait_for_epoch(sh: &Shared, seen: u64) -> u64 {
    let start = Instant::now();
    let mut spins = 0u32;
    loop {
        let e = sh.epoch.load(Ordering::Acquire);
        if e != seen {
            return e;
        }
        spins = spins.wrapping_add(1);
        if spins.is_multiple_of(256) && start.elapsed() >= sh.spin {
            break;
        }
        std::hint::spin_loop();
    }
    let mut g = sh.lock.lock().unwrap_or_else(|e| e.into_inner());
    sh.sleepers.fetch_add(1, Ordering::SeqCst);
    loop {
        let e = sh.epoch.load(Ordering::SeqCst);
        if e != seen {
            sh.sleepers.fetch_sub(1, Ordering::SeqCst);
            return e;
        }
        g = sh.wake.wait(g).unwrap_or_else(|e| e.into_inner());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;

    #[test]
    fn every_part_runs_once_per_job() {
        for size in 1..=4 {
            let team = Team::new(size).unwrap();
            let counts: Vec<AtomicUsize> = (0..size).map(|_| AtomicUsize::new(0)).collect();
            for _ in 0..1000 {
                team.run(|p| {
                    counts[p].fetch_add(1, Ordering::Relaxed);
                });
            }
            for (p, c) in counts.iter().enumerate() {
                assert_eq!(
                    c.load(Ordering::Relaxed),
                    1000,
                    "part {p} of a team of {size}"
                );
            }
        }
    }

    #[test]
    fn parts_get_their_own_payload() {
        let team = Team::new(3).unwrap();
        let mut parts: Vec<Vec<usize>> = (0..7).map(|_| Vec::new()).collect();
        team.run_parts(&mut parts, |p, v| v.push(p));
        for (p, v) in parts.iter().enumerate() {
            assert_eq!(v, &[p], "payload {p}");
        }
    }

    #[test]
    fn parked_members_wake_up() {
        let team = Team::with_spin(2, Duration::ZERO).unwrap();
        let hits = AtomicUsize::new(0);
        for _ in 0..50 {
            std::thread::sleep(Duration::from_millis(1));
            team.run(|_| {
                hits.fetch_add(1, Ordering::Relaxed);
            });
        }
        assert_eq!(hits.load(Ordering::Relaxed), 100);
    }

    #[test]
    fn a_nested_call_runs_serially() {
        let team = Team::new(2).unwrap();
        let hits = AtomicUsize::new(0);
        team.run(|_| {
            team.run(|_| {
                hits.fetch_add(1, Ordering::Relaxed);
            });
        });
        assert_eq!(hits.load(Ordering::Relaxed), 4);
    }

    #[test]
    fn a_panic_in_a_member_reaches_the_caller() {
        let team = Team::new(2).unwrap();
        let r = catch_unwind(AssertUnwindSafe(|| {
            team.run(|p| {
                if p == 1 {
                    panic!("part 1");
                }
            })
        }));
        assert!(r.is_err());
        // the team is usable afterwards
        let hits = AtomicUsize::new(0);
        team.run(|_| {
            hits.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(hits.load(Ordering::Relaxed), 2);
    }

    #[test]
    fn sizes_outside_the_limits_are_refused() {
        assert!(Team::new(0).unwrap_err().contains("team size 0"));
        assert!(Team::new(MAX_TEAM_SIZE + 1).is_err());
    }
}
