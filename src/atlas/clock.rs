//! Wall and CPU clocks for the atlas.
//!
//! The machine the atlas runs on is shared, so wall time is contaminated by other processes; the CPU time of the
//! thread that runs a case is not (to first order: cache and memory-bandwidth contention still slow it). The Rust
//! standard library has no CPU clock, so it is read from Linux procfs, in this order:
//!
//! 1. `/proc/thread-self/schedstat`, first field: nanoseconds this thread has run on a CPU
//!    ([`CpuClock::Schedstat`], nanosecond resolution);
//! 2. `/proc/thread-self/stat`, fields 14 + 15 (`utime + stime`) in clock ticks of 1/100 s (`USER_HZ`, which Linux
//!    fixes at 100 for the procfs interface) ([`CpuClock::ThreadStat`], 10 ms resolution);
//! 3. `/proc/self/stat`, the same fields for the whole process ([`CpuClock::ProcessStat`]: includes every thread;
//!    atlas cases run single-threaded, so it is close while nothing else runs in the process);
//! 4. otherwise the wall clock ([`CpuClock::Wall`]; CPU time is then reported equal to wall time).
//!
//! The clock used is recorded with every atlas row.

use std::time::Instant;

/// Which source the CPU time came from (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CpuClock {
    /// `/proc/thread-self/schedstat` (ns of this thread on a CPU).
    Schedstat,
    /// `/proc/thread-self/stat` utime + stime (1/100 s ticks, this thread).
    ThreadStat,
    /// `/proc/self/stat` utime + stime (1/100 s ticks, whole process).
    ProcessStat,
    /// No procfs: wall time stands in for CPU time.
    Wall,
}

impl CpuClock {
    /// Short name written to the CSV.
    pub fn name(self) -> &'static str {
        match self {
            CpuClock::Schedstat => "thread-schedstat",
            CpuClock::ThreadStat => "thread-stat",
            CpuClock::ProcessStat => "process-stat",
            CpuClock::Wall => "wall",
        }
    }
}

fn schedstat() -> Option<f64> {
    let t = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = t.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn stat(path: &str) -> Option<f64> {
    let t = std::fs::read_to_string(path).ok()?;
    // the command name (field 2) is in parentheses and may contain spaces: fields after the last ')'
    let rest = &t[t.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    // rest starts at field 3 (state): utime is field 14 → index 11, stime field 15 → index 12
    let utime: f64 = f.get(11)?.parse().ok()?;
    let stime: f64 = f.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// CPU seconds of the calling thread (or process, or wall stand-in) and the clock it came from.
pub fn cpu_now(wall_origin: Instant) -> (f64, CpuClock) {
    if let Some(s) = schedstat() {
        (s, CpuClock::Schedstat)
    } else if let Some(s) = stat("/proc/thread-self/stat") {
        (s, CpuClock::ThreadStat)
    } else if let Some(s) = stat("/proc/self/stat") {
        (s, CpuClock::ProcessStat)
    } else {
        (wall_origin.elapsed().as_secs_f64(), CpuClock::Wall)
    }
}

/// A running measurement: wall time and CPU time since [`Stopwatch::start`].
#[derive(Debug, Clone, Copy)]
pub struct Stopwatch {
    wall: Instant,
    cpu0: f64,
    clock: CpuClock,
}

/// Wall seconds, CPU seconds and the CPU clock of a finished measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elapsed {
    /// Wall-clock seconds.
    pub wall: f64,
    /// CPU seconds of the measuring thread (see [`CpuClock`]).
    pub cpu: f64,
    /// The CPU clock used.
    pub clock: CpuClock,
}

impl Stopwatch {
    /// Starts both clocks.
    pub fn start() -> Self {
        let wall = Instant::now();
        let (cpu0, clock) = cpu_now(wall);
        Self { wall, cpu0, clock }
    }

    /// Time since start.
    pub fn elapsed(&self) -> Elapsed {
        let (c, clock) = cpu_now(self.wall);
        let wall = self.wall.elapsed().as_secs_f64();
        let cpu = if clock == self.clock {
            (c - self.cpu0).max(0.0)
        } else {
            wall
        };
        Elapsed {
            wall,
            cpu,
            clock: if clock == self.clock {
                clock
            } else {
                CpuClock::Wall
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpu_time_of_a_busy_loop_is_positive_and_at_most_wall() {
        let sw = Stopwatch::start();
        let mut x = 0.0f64;
        for i in 0..20_000_000u64 {
            x += (i as f64).sqrt();
        }
        std::hint::black_box(x);
        let e = sw.elapsed();
        assert!(
            e.cpu > 0.0,
            "CPU time {} of a busy loop not positive",
            e.cpu
        );
        // resolution of the tick clocks is 10 ms
        assert!(
            e.cpu <= e.wall + 0.02,
            "thread CPU time {} exceeds wall time {} ({:?})",
            e.cpu,
            e.wall,
            e.clock
        );
    }
}
