//! The stencil build split over a [`PartRunner`] gives bitwise the stencils of one thread, reports the error of
//! the same (lowest-numbered) marker, and still builds every block when a runner skips parts.

use ibm_mls::{GridShape, Ibm, IbmConfig, IbmError, MlsCubic, PartRunner, Pt2, Stencil};
use std::sync::Arc;

/// Runs every part on its own scoped thread (a test runner; a real one keeps its threads).
#[derive(Debug)]
struct Scoped(usize);
impl PartRunner for Scoped {
    fn parts(&self) -> usize {
        self.0
    }
    fn run(&self, job: &(dyn Fn(usize) + Sync)) {
        std::thread::scope(|s| {
            for p in 0..self.0 {
                s.spawn(move || job(p));
            }
        });
    }
}

/// A faulty runner that runs only part 0.
#[derive(Debug)]
struct FirstOnly(usize);
impl PartRunner for FirstOnly {
    fn parts(&self) -> usize {
        self.0
    }
    fn run(&self, job: &(dyn Fn(usize) + Sync)) {
        job(0);
    }
}

const SHAPE: GridShape = GridShape {
    nx: 40,
    ny: 24,
    periodic_x: true,
    periodic_y: false,
};

fn markers(n: usize) -> (Vec<Pt2>, Vec<f64>) {
    let pos = (0..n)
        .map(|l| {
            let a = std::f64::consts::TAU * l as f64 / n as f64;
            Pt2::new(20.0 + 7.3 * a.cos(), 12.0 + 5.1 * a.sin())
        })
        .collect();
    (pos, vec![0.8; n])
}

fn bits(s: &[Stencil]) -> Vec<Vec<(usize, u64)>> {
    s.iter()
        .map(|st| st.iter().map(|(k, p)| (k, p.to_bits())).collect())
        .collect()
}

#[test]
fn split_builds_equal_one_thread_bitwise() {
    let (pos, ds) = markers(57);
    let mut one = Ibm::new(MlsCubic::default(), IbmConfig::default()).unwrap();
    one.rebuild(&pos, &ds, SHAPE).unwrap();
    let reference = bits(one.stencils());
    let runners: [Arc<dyn PartRunner>; 4] = [
        Arc::new(Scoped(2)),
        Arc::new(Scoped(3)),
        Arc::new(Scoped(16)),
        Arc::new(FirstOnly(4)),
    ];
    for r in runners {
        let name = format!("{r:?}");
        let mut split = Ibm::new(MlsCubic::default(), IbmConfig::default()).unwrap();
        split.set_runner(Some(r));
        split.rebuild(&pos, &ds, SHAPE).unwrap();
        assert!(
            bits(split.stencils()) == reference,
            "stencils built with {name} differ from one thread's"
        );
    }
}

#[test]
fn split_builds_report_the_first_failing_marker() {
    // markers 20 and 40 lie outside the non-periodic y range: one thread names marker 20
    let (mut pos, ds) = markers(57);
    pos[20].y = -3.0;
    pos[40].y = 30.0;
    let err = |runner: Option<Arc<dyn PartRunner>>| -> IbmError {
        let mut ibm = Ibm::new(MlsCubic::default(), IbmConfig::default()).unwrap();
        ibm.set_runner(runner);
        ibm.rebuild(&pos, &ds, SHAPE).unwrap_err()
    };
    let one = err(None).to_string();
    assert!(one.contains("20"), "one thread names marker 20: {one}");
    for parts in [2, 3, 5] {
        let split = err(Some(Arc::new(Scoped(parts)))).to_string();
        assert_eq!(split, one, "{parts} parts report another error");
    }
}
