//! The immersed boundary's loops split over a [`PartRunner`] give bitwise the results of one thread: the stencil
//! build (by blocks of markers; the error of the same, lowest-numbered marker; every block built when a runner
//! skips parts) and the whole coupling pass (the force field spread by blocks of rows, the density snapshot and
//! the post-force velocities by blocks of markers), with force-prescribing and velocity-prescribing bodies and
//! two direct-forcing iterations.

use ibm_mls::{
    GridForceMut, GridShape, GridView, Ibm, IbmConfig, IbmError, LagrangianBody, MarkerSet,
    MlsCubic, PartRunner, Pt2, Stencil, Vec2, circle_vertices,
};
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

#[test]
fn split_coupling_passes_equal_one_thread_bitwise() {
    let rho: Vec<f64> = (0..SHAPE.len())
        .map(|k| 1.0 + 0.01 * ((k % 11) as f64 / 11.0))
        .collect();
    let u: Vec<Vec2> = (0..SHAPE.len())
        .map(|k| Vec2::new(0.04 + 0.002 * ((k % 5) as f64), 0.001 * ((k % 3) as f64)))
        .collect();
    let grid = GridView {
        shape: SHAPE,
        rho: &rho,
        u: &u,
    };
    let run = |runner: Option<Arc<dyn PartRunner>>| {
        let mut membrane =
            MarkerSet::fixed_from_chain(&circle_vertices(Pt2::new(11.2, 12.4), 5.0, 30, 0.0))
                .unwrap();
        membrane.prescribes_velocity = false;
        membrane.prescribed = (0..30)
            .map(|l| Vec2::new((l as f64).cos(), (l as f64 * 0.3).sin()) * 1e-3)
            .collect();
        let mut rigid =
            MarkerSet::fixed_from_chain(&circle_vertices(Pt2::new(28.7, 11.1), 6.0, 28, 0.2))
                .unwrap();
        rigid.prescribed = vec![Vec2::new(0.01, -0.005); 28];
        let mut ibm = Ibm::new(
            MlsCubic::default(),
            IbmConfig {
                iterations: 2,
                ..IbmConfig::default()
            },
        )
        .unwrap();
        ibm.set_runner(runner);
        let mut force = vec![Vec2::new(1e-4, 0.0); SHAPE.len()];
        let report = ibm
            .couple(
                &mut [&mut membrane as &mut dyn LagrangianBody, &mut rigid],
                &grid,
                &mut GridForceMut {
                    shape: SHAPE,
                    force: &mut force,
                },
            )
            .unwrap();
        let bits = |v: &[Vec2]| {
            v.iter()
                .map(|x| (x.x.to_bits(), x.y.to_bits()))
                .collect::<Vec<_>>()
        };
        (
            bits(&force),
            bits(&membrane.velocities),
            bits(&rigid.velocities),
            bits(&rigid.reactions),
            report.max_slip.to_bits(),
        )
    };
    let one = run(None);
    for parts in [2, 3, 7] {
        assert!(
            run(Some(Arc::new(Scoped(parts)))) == one,
            "coupling pass on {parts} parts differs from one thread's"
        );
    }
    assert!(
        run(Some(Arc::new(FirstOnly(3)))) == one,
        "a runner that skips parts"
    );
}
