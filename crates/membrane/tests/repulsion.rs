//! The study's repulsion law (docs/model.md §6.1) for pairs and a flat wall: values, direction, cut-off,
//! errors, scratch reuse, and that the binned search visits only nearby pairs.

use membrane::repulsion::{
    self, DEFAULT_CUTOFF, RepulsionParams, RepulsionScratch, SEED_REPULSION_STRENGTH, Truncation,
    Wall,
};
use membrane::{MembraneError, Pt2, Vec2, shapes};

#[test]
fn pair_force_follows_the_seed_law_and_cuts_off() {
    let c = 1e-4 / (8.0 * 2f64.sqrt());
    assert_eq!(SEED_REPULSION_STRENGTH, c);
    let params = RepulsionParams::default();
    assert_eq!(params.cutoff, DEFAULT_CUTOFF);
    let mut scratch = RepulsionScratch::new();
    for &d in &[0.25, 0.5, 1.0, 1.5, 1.999, 2.0, 2.5] {
        let a = [Pt2::new(0.3, -0.2)];
        let dir = Vec2::new(0.6, 0.8);
        let b = [a[0] + dir * d];
        let mut fa = [Vec2::zeros()];
        let mut fb = [Vec2::zeros()];
        let rep = repulsion::accumulate_repulsion(&a, &mut fa, &b, &mut fb, &params, &mut scratch)
            .unwrap();
        // F = C sqrt(Δx / d^5) below the cut-off (Δx = 1), pushing the vertices apart.
        let expected = if d < 2.0 {
            c * (1.0 / d.powi(5)).sqrt()
        } else {
            0.0
        };
        assert!(
            (fa[0] + dir * expected).norm() <= 1e-15 * expected.max(1e-30),
            "d = {d}: F_a = {:?}",
            fa[0]
        );
        assert!(
            (fb[0] - dir * expected).norm() <= 1e-15 * expected.max(1e-30),
            "d = {d}: F_b = {:?}",
            fb[0]
        );
        assert_eq!(rep.pairs, usize::from(d < 2.0));
    }
    // At d = 1 Δx the force is exactly the study's constant C = 8.84e-6.
    assert!((params.force_magnitude(1.0) - 8.838834764831844e-6).abs() < 1e-20);
    // Force-shifted truncation: continuous at the cut-off.
    let shifted = RepulsionParams {
        truncation: Truncation::ForceShifted,
        ..params
    };
    assert!(
        shifted.force_magnitude(2.0 - 1e-12).abs() < 1e-16
            && shifted.pair_energy(2.0 - 1e-12).abs() < 1e-20
    );
    // dx scaling: F ∝ √Δx.
    let coarse = RepulsionParams {
        dx: 4.0,
        cutoff: 8.0,
        ..params
    };
    assert!((coarse.force_magnitude(1.0) - 2.0 * c).abs() < 1e-20);
}

#[test]
fn wall_force_value_direction_and_errors() {
    let normal = Vec2::new(0.0, 1.0);
    let wall = Wall::new(Pt2::new(0.0, 0.0), normal).unwrap();
    let params = RepulsionParams::default();
    let x = [Pt2::new(0.0, 0.5), Pt2::new(3.0, 1.0), Pt2::new(-1.0, 2.5)];
    let mut f = [Vec2::zeros(); 3];
    let rep = repulsion::accumulate_wall_repulsion(&x, &mut f, &wall, &params).unwrap();
    let c = SEED_REPULSION_STRENGTH;
    assert!(
        (f[0] - normal * c * 0.5f64.powf(-2.5)).norm() < 1e-18,
        "wall force at d = 0.5"
    );
    assert!((f[1] - normal * c).norm() < 1e-18, "wall force at d = 1");
    assert_eq!(f[2], Vec2::zeros(), "beyond the cut-off");
    assert_eq!(rep.pairs, 2);
    assert!((rep.min_distance - 0.5).abs() < 1e-15);
    // Penetration and bad walls are typed errors.
    let below = [Pt2::new(0.0, -0.1)];
    let mut f1 = [Vec2::zeros()];
    assert!(matches!(
        repulsion::accumulate_wall_repulsion(&below, &mut f1, &wall, &params),
        Err(MembraneError::WallPenetration { vertex: 0, .. })
    ));
    assert!(matches!(
        Wall::new(Pt2::origin(), Vec2::new(0.0, 2.0)),
        Err(MembraneError::InvalidParameter { .. })
    ));
    assert!(matches!(
        Wall::new(Pt2::new(f64::NAN, 0.0), normal),
        Err(MembraneError::NonFiniteInput { .. })
    ));
}

#[test]
fn bad_input_is_a_typed_error() {
    let mut s = RepulsionScratch::new();
    let a = [Pt2::new(0.0, 0.0)];
    let b = [Pt2::new(0.0, 0.0)];
    let mut fa = [Vec2::zeros()];
    let mut fb = [Vec2::zeros()];
    let p = RepulsionParams::default();
    assert!(matches!(
        repulsion::accumulate_repulsion(&a, &mut fa, &b, &mut fb, &p, &mut s),
        Err(MembraneError::CoincidentVertices {
            vertex_a: 0,
            vertex_b: 0,
            ..
        })
    ));
    let mut short: [Vec2; 0] = [];
    assert!(matches!(
        repulsion::accumulate_repulsion(&a, &mut short, &b, &mut fb, &p, &mut s),
        Err(MembraneError::LengthMismatch { name: "fa", .. })
    ));
    for bad in [0.0, -1.0, f64::NAN] {
        let q = RepulsionParams { cutoff: bad, ..p };
        assert!(matches!(
            repulsion::accumulate_repulsion(&a, &mut fa, &b, &mut fb, &q, &mut s),
            Err(MembraneError::NonPositiveParameter {
                name: "repulsion.cutoff",
                ..
            })
        ));
    }
    let nan = [Pt2::new(f64::NAN, 0.0)];
    assert!(matches!(
        repulsion::accumulate_repulsion(&nan, &mut fa, &b, &mut fb, &p, &mut s),
        Err(MembraneError::NonFiniteInput {
            name: "a",
            index: 0
        })
    ));
}

#[test]
fn search_reuses_scratch_and_handles_sparse_and_distant_bodies() {
    // Two 2,000-vertex cells in contact: warm call, then the scratch must not grow.
    let r = 2000.0 / std::f64::consts::TAU;
    let a = shapes::circle_n(Pt2::origin(), r, 2000).unwrap();
    let b = shapes::circle_n(Pt2::new(2.0 * r + 1.2, 0.0), r, 2000).unwrap();
    let mut fa = vec![Vec2::zeros(); 2000];
    let mut fb = vec![Vec2::zeros(); 2000];
    let p = RepulsionParams::default();
    let mut s = RepulsionScratch::new();
    let first = repulsion::accumulate_repulsion(&a, &mut fa, &b, &mut fb, &p, &mut s).unwrap();
    let cap = s.capacity();
    for _ in 0..5 {
        let again = repulsion::accumulate_repulsion(&a, &mut fa, &b, &mut fb, &p, &mut s).unwrap();
        assert_eq!(again, first);
    }
    assert_eq!(s.capacity(), cap, "no reallocation after warm-up");
    assert!(
        first.pairs > 0 && (first.min_distance - 1.2).abs() < 1e-9,
        "contact found at the 1.2 gap"
    );
    // The total force on a is along −x (pushed away from b) and equal and opposite to b's.
    let ta: Vec2 = fa.iter().sum();
    let tb: Vec2 = fb.iter().sum();
    assert!(
        ta.x < 0.0 && (ta + tb).norm() < 1e-12 * ta.norm(),
        "action = reaction: {ta:?} vs {tb:?}"
    );
    // Far apart: nothing.
    let far: Vec<Pt2> = b.iter().map(|q| q + Vec2::new(100.0, 0.0)).collect();
    let none = repulsion::accumulate_repulsion(&a, &mut fa, &far, &mut fb, &p, &mut s).unwrap();
    assert_eq!(none.pairs, 0);
    // A sparse body b (3 vertices spread over 10^6 Δx) must not blow up the grid: still exact.
    let sparse = [
        Pt2::new(0.0, r + 0.5),
        Pt2::new(1e6, 0.0),
        Pt2::new(0.0, 1e6),
    ];
    let mut fs = [Vec2::zeros(); 3];
    let rep = repulsion::accumulate_repulsion(&a, &mut fa, &sparse, &mut fs, &p, &mut s).unwrap();
    assert!(
        rep.pairs >= 1 && s.capacity() < 10 * cap,
        "sparse body handled with a capped grid"
    );
}

#[test]
fn untruncated_force_is_the_law_beyond_the_cut_off_and_the_shift_of_the_shifted_one() {
    // C √(Δx/d⁵) (docs/model.md §6.1), evaluated from the formula; d_c = Δx/40 as the particle–wall contact at N_H = 30.
    let c = SEED_REPULSION_STRENGTH;
    let p = RepulsionParams {
        cutoff: 0.025,
        truncation: Truncation::ForceShifted,
        ..RepulsionParams::default()
    };
    for d in [0.01_f64, 0.025, 0.1, 2.0] {
        let law = c * (1.0 / d.powi(5)).sqrt();
        assert!(
            (p.untruncated_force(d) - law).abs() <= 1e-14 * law,
            "d = {d}: {} vs the law {law}",
            p.untruncated_force(d)
        );
    }
    // at the cut-off it is the hard truncation's jump (C·40^(5/2) = 0.0894) and the shifted force's offset
    let d = 0.02;
    let hard = RepulsionParams {
        truncation: Truncation::Hard,
        ..p
    };
    assert!(
        (hard.force_magnitude(d) - p.force_magnitude(d) - p.untruncated_force(0.025)).abs() < 1e-15,
        "hard − shifted = F(d_c)"
    );
    assert!((p.untruncated_force(0.025) - 0.0894).abs() < 1e-4);
}
