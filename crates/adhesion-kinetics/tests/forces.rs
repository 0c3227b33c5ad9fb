//! Bond forces: F = −σ(y − λ) n per bond (docs/model.md §6.4, study eq. 13), split to the element's vertices,
//! accumulated into the caller's buffer.

use adhesion_kinetics::{
    BondPopulation, BondSpring, ConstantRates, KineticsMode, Ligand, Pt2, Substrate, Vec2, Wall,
};

fn permanent(ligands: Vec<Ligand>, n: usize, spring: BondSpring) -> BondPopulation<ConstantRates> {
    BondPopulation::new(KineticsMode::Permanent, spring, ligands, n, 0).unwrap()
}

/// A square of side 2 (CCW) with its base at height `y0`.
fn square(y0: f64) -> Vec<Pt2> {
    vec![
        Pt2::new(0.0, y0),
        Pt2::new(2.0, y0),
        Pt2::new(2.0, y0 + 2.0),
        Pt2::new(0.0, y0 + 2.0),
    ]
}

#[test]
fn stretched_bond_pulls_toward_the_wall_and_compressed_bond_pushes_away() {
    let spring = BondSpring::with_half_rest_length(3.0, 25.0).unwrap(); // λ = 12.5
    let wall = Substrate::bottom(0.0).unwrap();
    // Base element 0 (v0 → v1) carries a centroid ligand.
    for &(y0, sign) in &[(20.0, -1.0f64), (5.0, 1.0), (12.5, 0.0)] {
        let v = square(y0);
        let mut pop = permanent(vec![Ligand::new(0, 0, 0.5).unwrap()], 4, spring);
        assert_eq!(pop.bind_in_range(&v, &wall).unwrap(), 1);
        let mut f = vec![Vec2::zeros(); 4];
        pop.accumulate_forces(&v, &wall, &mut f).unwrap();
        let expected = -3.0 * (y0 - 12.5); // −σ(y − λ) along n = +y
        assert_eq!(
            f[0],
            Vec2::new(0.0, 0.5 * expected),
            "vertex 0 gets ½ (docs/model.md §6.4)"
        );
        assert_eq!(f[1], Vec2::new(0.0, 0.5 * expected), "vertex 1 gets ½");
        assert_eq!(f[2], Vec2::zeros());
        assert_eq!(f[3], Vec2::zeros());
        if sign == 0.0 {
            assert_eq!(expected, 0.0, "bond at rest length exerts no force");
        } else {
            assert_eq!(
                expected.signum(),
                sign,
                "sign convention at y0 = {y0}: stretched pulls, compressed pushes"
            );
        }
        assert_eq!(
            pop.total_force(&v, &wall).unwrap(),
            Vec2::new(0.0, expected)
        );
    }
}

#[test]
fn top_and_tilted_walls_pull_along_minus_their_normal() {
    let spring = BondSpring::with_half_rest_length(2.0, 25.0).unwrap();
    // Top wall at y = 100, site at y = 80: gap 20, stretch 7.5, pull toward +y with 15.
    let v = square(78.0); // top edge v2 → v3 at y = 80, element 2
    let channel = Substrate::channel(0.0, 100.0).unwrap();
    let mut pop = permanent(vec![Ligand::new(2, 2, 0.5).unwrap()], 4, spring);
    assert_eq!(pop.bind_in_range(&v, &channel).unwrap(), 1);
    assert!(
        matches!(
            pop.bonds()[0],
            adhesion_kinetics::BondState::Bound {
                wall: 1,
                formed_time,
                formed_update: 0,
                ..
            } if formed_time == 0.0
        ),
        "{:?}",
        pop.bonds()[0]
    );
    let f = pop.total_force(&v, &channel).unwrap();
    assert!(
        (f - Vec2::new(0.0, 15.0)).norm() < 1e-12,
        "top wall pull {f}"
    );

    // Wall through the origin with normal (1, 1)/√2; site at distance 20 along the normal.
    let n = Vec2::new(1.0, 1.0).normalize();
    let wall = Substrate::new(vec![Wall::new(Pt2::origin(), Vec2::new(1.0, 1.0)).unwrap()]);
    let site = Pt2::origin() + n * 20.0;
    let v = vec![
        site,
        site + Vec2::new(1.0, -1.0),
        site + Vec2::new(0.0, 3.0),
    ];
    let mut pop = permanent(vec![Ligand::new(0, 0, 0.0).unwrap()], 3, spring);
    assert_eq!(pop.bind_in_range(&v, &wall).unwrap(), 1);
    let f = pop.total_force(&v, &wall).unwrap();
    assert!(
        (f + n * 15.0).norm() < 1e-12,
        "tilted wall: F = {f}, expected −σ(y−λ)n = {}",
        -n * 15.0
    );
}

#[test]
fn forces_are_split_linearly_added_to_the_buffer_and_conserve_force_and_moment() {
    let spring = BondSpring::with_half_rest_length(1.0, 25.0).unwrap();
    let wall = Substrate::bottom(0.0).unwrap();
    // Tilted base so that the two sites have different gaps; ligand at f = 0.25 on element 0 and on element 3
    // (v3 → v0, wrapping the chain).
    let v = vec![
        Pt2::new(0.0, 10.0),
        Pt2::new(4.0, 14.0),
        Pt2::new(4.0, 30.0),
        Pt2::new(0.0, 18.0),
    ];
    let ligands = vec![
        Ligand::new(0, 0, 0.25).unwrap(),
        Ligand::new(3, 3, 0.75).unwrap(),
    ];
    let mut pop = permanent(ligands.clone(), 4, spring);
    assert_eq!(pop.bind_in_range(&v, &wall).unwrap(), 2);
    let init = Vec2::new(1.0, -2.0);
    let mut f = vec![init; 4];
    pop.accumulate_forces(&v, &wall, &mut f).unwrap();
    // Sites: (1, 11) on element 0; v3 + 0.75 (v0 − v3) = (0, 12) on element 3.
    let f0 = -(11.0 - 12.5); // +1.5
    let f3 = -(12.0 - 12.5); // +0.5
    let expected = [
        init + Vec2::new(0.0, 0.75 * f0 + 0.75 * f3),
        init + Vec2::new(0.0, 0.25 * f0),
        init,
        init + Vec2::new(0.0, 0.25 * f3),
    ];
    for (i, (a, b)) in f.iter().zip(&expected).enumerate() {
        assert!(
            (a - b).norm() < 1e-14,
            "vertex {i}: {a} vs {b} (adds to the buffer, linear split)"
        );
    }
    // Total force and moment about the origin equal those of the point forces at the sites.
    let df: Vec<Vec2> = f.iter().map(|x| x - init).collect();
    let total: Vec2 = df.iter().sum();
    assert!((total - Vec2::new(0.0, f0 + f3)).norm() < 1e-14);
    let moment: f64 = v.iter().zip(&df).map(|(p, g)| p.x * g.y - p.y * g.x).sum();
    let site_moment = 1.0 * f0 + 0.0 * f3;
    assert!(
        (moment - site_moment).abs() < 1e-13,
        "moment {moment} vs {site_moment}"
    );
}

#[test]
fn force_buffer_is_untouched_on_error() {
    let spring = BondSpring::with_half_rest_length(1.0, 25.0).unwrap();
    let channel = Substrate::channel(0.0, 100.0).unwrap();
    let v = vec![
        Pt2::new(0.0, 50.0),
        Pt2::new(2.0, 50.0),
        Pt2::new(2.0, 90.0),
        Pt2::new(0.0, 90.0),
    ];
    let mut pop = permanent(
        vec![
            Ligand::new(0, 2, 0.5).unwrap(),
            Ligand::new(1, 0, 0.5).unwrap(),
        ],
        4,
        spring,
    );
    assert_eq!(
        pop.bind_in_range(&v, &channel).unwrap(),
        1,
        "only the top edge is in range of the top wall"
    );
    let bottom_only = Substrate::bottom(0.0).unwrap();
    let mut f = vec![Vec2::new(1.0, 1.0); 4];
    let e = pop.accumulate_forces(&v, &bottom_only, &mut f).unwrap_err();
    assert!(
        matches!(
            e,
            adhesion_kinetics::AdhesionError::WallOutOfRange {
                wall: 1,
                n_walls: 1,
                ..
            }
        ),
        "{e}"
    );
    assert!(
        f.iter().all(|x| *x == Vec2::new(1.0, 1.0)),
        "forces modified on error"
    );
    let e = pop
        .accumulate_forces(&v, &channel, &mut f[..3])
        .unwrap_err();
    assert!(
        matches!(
            e,
            adhesion_kinetics::AdhesionError::LengthMismatch { what: "forces", .. }
        ),
        "{e}"
    );
    let mut bad = v.clone();
    bad[3].y = f64::NAN;
    let e = pop.accumulate_forces(&bad, &channel, &mut f).unwrap_err();
    assert!(
        matches!(
            e,
            adhesion_kinetics::AdhesionError::NonFiniteSite { ligand_id: 0, .. }
        ),
        "{e}"
    );
    assert!(
        f.iter().all(|x| *x == Vec2::new(1.0, 1.0)),
        "forces modified on error"
    );
}

#[test]
fn anchored_bond_resists_sliding_and_wall_normal_bond_does_not() {
    use adhesion_kinetics::{BondGeometry, KineticsOptions};
    // λ = 12.5, σ = 3; a square resting at the rest length, bonded, then slid by δ along the wall.
    let spring = BondSpring::with_half_rest_length(3.0, 25.0).unwrap();
    let wall = Substrate::bottom(0.0).unwrap();
    let delta = 5.0;
    for geometry in [BondGeometry::WallNormal, BondGeometry::Anchored] {
        let mut pop = permanent(vec![Ligand::new(0, 0, 0.5).unwrap()], 4, spring)
            .with_options(KineticsOptions {
                geometry,
                ..KineticsOptions::default()
            })
            .unwrap();
        let v = square(12.5);
        assert_eq!(pop.bind_in_range(&v, &wall).unwrap(), 1);
        // at formation both geometries exert nothing (ligand straight above its receptor, at rest length)
        assert!(pop.total_force(&v, &wall).unwrap().norm() < 1e-12);
        let slid: Vec<Pt2> = v.iter().map(|p| Pt2::new(p.x + delta, p.y)).collect();
        let f = pop.total_force(&slid, &wall).unwrap();
        match geometry {
            BondGeometry::WallNormal => assert!(
                f.norm() < 1e-12,
                "the study's wall-normal bond (eq. 13) is not stretched by sliding: {f:?}"
            ),
            BondGeometry::Anchored => {
                // analytic: y = √(λ² + δ²), F = −σ(y − λ)(δ, λ)/y (Hammer & Apte 1992 spring)
                let y = (12.5f64 * 12.5 + delta * delta).sqrt();
                let expected = Vec2::new(delta, 12.5) * (-3.0 * (y - 12.5) / y);
                assert!(
                    (f - expected).norm() < 1e-12,
                    "anchored bond force {f:?} != analytic {expected:?}"
                );
                assert!(f.x < 0.0, "the anchored bond pulls the body back upstream");
            }
            _ => unreachable!("only the two geometries above are iterated"),
        }
    }
}

#[test]
fn per_ligand_forces_are_the_bond_law_and_sum_to_the_total() {
    // two ligands on the base element (fractions ¼, ¾) of a square at y0 = 20, one on the top element (y = 22,
    // beyond the capture distance 21: stays free): each bound ligand carries −σ(y − λ) n = −3·9.5 ŷ, the free one
    // zero
    let spring = BondSpring::with_half_rest_length(3.0, 21.0).unwrap(); // λ = 10.5
    let wall = Substrate::bottom(0.0).unwrap();
    let v = square(20.0);
    let ligands = vec![
        Ligand::new(0, 0, 0.25).unwrap(),
        Ligand::new(1, 0, 0.75).unwrap(),
        Ligand::new(2, 2, 0.5).unwrap(),
    ];
    let mut pop = permanent(ligands, 4, spring);
    assert_eq!(pop.bind_in_range(&v, &wall).unwrap(), 2);
    let mut per = vec![Vec2::new(9.0, 9.0); 3];
    pop.ligand_forces_into(&v, &wall, &mut per).unwrap();
    let want = Vec2::new(0.0, -3.0 * (20.0 - 10.5));
    assert_eq!(per[0], want, "bound ligand 0: −σ(y − λ) n");
    assert_eq!(per[1], want, "bound ligand 1");
    assert_eq!(per[2], Vec2::zeros(), "free ligand: no force");
    let sum = per.iter().fold(Vec2::zeros(), |s, f| s + f);
    assert_eq!(sum, pop.total_force(&v, &wall).unwrap());
    assert_eq!(pop.ligands()[1].site(&v), Pt2::new(1.5, 20.0));
    assert!(pop.ligand_forces_into(&v, &wall, &mut per[..2]).is_err());
}
