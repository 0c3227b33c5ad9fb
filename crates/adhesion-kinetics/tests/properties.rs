//! Property tests: the vertex forces of `accumulate_forces` have the total force and the moment of the bond
//! forces −σ(y − λ)n applied at the ligand sites (the split to the vertices conserves both), and adding is
//! linear in the buffer.

use adhesion_kinetics::{
    BondPopulation, BondSpring, ConstantRates, KineticsMode, Ligand, Pt2, Substrate, Vec2, Wall,
};
use proptest::prelude::*;

/// Vertices (x, y), ligands (element, fraction), vertical displacements, σ, wall tilt.
type Config = (Vec<(f64, f64)>, Vec<(usize, f64)>, Vec<f64>, f64, f64);

fn config() -> impl Strategy<Value = Config> {
    (3usize..24).prop_flat_map(|n| {
        (
            proptest::collection::vec((-50.0..50.0f64, 0.0..24.0f64), n),
            proptest::collection::vec((0..n, 0.0..=1.0f64), 1..n),
            proptest::collection::vec(-30.0..30.0f64, n),
            0.0..5.0f64,
            -1.0..1.0f64,
        )
    })
}

proptest! {
    #[test]
    fn vertex_forces_conserve_total_force_and_moment((xy, lig, dy, sigma, tilt) in config()) {
        let n = xy.len();
        let v0: Vec<Pt2> = xy.iter().map(|&(x, y)| Pt2::new(x, y)).collect();
        // Unique elements: one ligand per chosen element.
        let mut seen = vec![false; n];
        let ligands: Vec<Ligand> = lig
            .iter()
            .filter(|(e, _)| !std::mem::replace(&mut seen[*e], true))
            .map(|&(e, f)| Ligand::new(e as u64, e, f).unwrap())
            .collect();
        let spring = BondSpring::with_half_rest_length(sigma, 25.0).unwrap();
        let mut pop = BondPopulation::<ConstantRates>::new(KineticsMode::Permanent, spring, ligands.clone(), n, 1)
            .unwrap();
        // A slightly tilted wall just below the vertices (gaps 0.1 … 24.6 before the move).
        let wall_obj = Wall::new(Pt2::new(0.0, -0.6), Vec2::new(tilt * 0.01, 1.0)).unwrap();
        let wall = Substrate::new(vec![wall_obj]);
        prop_assume!(pop.bind_in_range(&v0, &wall).unwrap() > 0);
        // Move the body: bonds stretch and compress.
        let v: Vec<Pt2> = v0.iter().zip(&dy).map(|(p, d)| Pt2::new(p.x, p.y + d)).collect();
        let base = Vec2::new(0.25, -0.5);
        let mut f = vec![base; n];
        pop.accumulate_forces(&v, &wall, &mut f).unwrap();
        let df: Vec<Vec2> = f.iter().map(|x| x - base).collect();

        let (mut total, mut moment) = (Vec2::zeros(), 0.0);
        for (l, b) in ligands.iter().zip(pop.bonds()) {
            if b.is_bound() {
                let a = v[l.element];
                let c = v[(l.element + 1) % n];
                let x = a + (c - a) * l.fraction;
                let y = (x - wall_obj.origin()).dot(&wall_obj.normal());
                let fl = -wall_obj.normal() * sigma * (y - 12.5);
                total += fl;
                moment += x.x * fl.y - x.y * fl.x;
            }
        }
        let got_total: Vec2 = df.iter().sum();
        let got_moment: f64 = v.iter().zip(&df).map(|(p, g)| p.x * g.y - p.y * g.x).sum();
        let scale = 1.0 + total.norm() * 100.0;
        prop_assert!((got_total - total).norm() <= 1e-12 * scale, "total {} vs {}", got_total, total);
        prop_assert!((got_moment - moment).abs() <= 1e-12 * scale * 100.0, "moment {} vs {}", got_moment, moment);
        prop_assert!((pop.total_force(&v, &wall).unwrap() - total).norm() <= 1e-12 * scale);
    }
}
