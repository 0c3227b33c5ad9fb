//! Interpolation/spreading adjointness and conservation (docs/model.md §5.5), for random markers near walls too:
//! - adjointness Σ_l c_l U_l·F_l Δx = Σ_k u_k·f_k Δx² with U = I[u], f = S[F] (c_l = ds_l/Δx, or ε-corrected);
//! - total force Σ_k f_k Δx² = Σ_l c_l F_l Δx (every kernel, everywhere: Σφ = 1);
//! - torque Σ_k x_k × f_k Δx² = Σ_l X_l × c_l F_l Δx (MLS everywhere; tensor kernels with their support inside).

use ibm_mls::{
    GridForceMut, GridShape, Ibm, IbmConfig, Kernel, MlsCubic, MlsExponential, Peskin4, Pt2, Roma3,
    Vec2,
};
use proptest::prelude::*;

const SHAPE: GridShape = GridShape {
    nx: 16,
    ny: 12,
    periodic_x: false,
    periodic_y: false,
};

fn markers() -> impl Strategy<Value = Vec<(Pt2, f64, Vec2)>> {
    proptest::collection::vec(
        (
            0.0..=15.0f64,
            0.0..=11.0f64,
            0.2..2.0f64,
            -1.0..1.0f64,
            -1.0..1.0f64,
            0u8..6,
        ),
        1..40,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|(x, y, ds, fx, fy, s)| {
                let p = match s {
                    0 => Pt2::new(0.0, y),
                    1 => Pt2::new(x, 11.0),
                    _ => Pt2::new(x, y),
                };
                (p, ds, Vec2::new(fx, fy))
            })
            .collect()
    })
}

fn field(seed: u64, n: usize) -> Vec<Vec2> {
    // Deterministic pseudo-random field (SplitMix64).
    let mut s = seed;
    let mut next = || {
        s = s.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        ((z ^ (z >> 31)) as f64 / u64::MAX as f64) * 2.0 - 1.0
    };
    (0..n).map(|_| Vec2::new(next(), next())).collect()
}

fn check<K: Kernel>(
    kernel: K,
    m: &[(Pt2, f64, Vec2)],
    seed: u64,
    torque: bool,
) -> Result<(), TestCaseError> {
    let pos: Vec<Pt2> = m.iter().map(|t| t.0).collect();
    let ds: Vec<f64> = m.iter().map(|t| t.1).collect();
    let f: Vec<Vec2> = m.iter().map(|t| t.2).collect();
    let mut ibm = Ibm::new(kernel, IbmConfig::default()).unwrap();
    ibm.rebuild(&pos, &ds, SHAPE).unwrap();
    let u = field(seed, SHAPE.len());
    let mut ui = vec![Vec2::zeros(); m.len()];
    ibm.interpolate_vector_into(&SHAPE, &u, &mut ui).unwrap();
    let mut grid_f = vec![Vec2::zeros(); SHAPE.len()];
    ibm.spread_into(
        &f,
        &mut GridForceMut {
            shape: SHAPE,
            force: &mut grid_f,
        },
    )
    .unwrap();
    let c = ibm.coefficients();
    let lhs: f64 = (0..m.len()).map(|l| c[l] * ui[l].dot(&f[l])).sum();
    let rhs: f64 = u.iter().zip(&grid_f).map(|(a, b)| a.dot(b)).sum();
    prop_assert!(
        (lhs - rhs).abs() < 1e-12 * (1.0 + lhs.abs()),
        "{}: Σ c U·F = {lhs} != Σ u·f = {rhs}",
        K::NAME
    );
    let total_m: Vec2 = (0..m.len()).map(|l| f[l] * c[l]).sum();
    let total_g: Vec2 = grid_f.iter().sum();
    prop_assert!(
        (total_m - total_g).norm() < 1e-12 * (1.0 + total_m.norm()),
        "{}: force {total_m:?} != {total_g:?}",
        K::NAME
    );
    if torque {
        let tq_m: f64 = (0..m.len())
            .map(|l| c[l] * (pos[l].x * f[l].y - pos[l].y * f[l].x))
            .sum();
        let tq_g: f64 = grid_f
            .iter()
            .enumerate()
            .map(|(k, g)| (k % SHAPE.nx) as f64 * g.y - (k / SHAPE.nx) as f64 * g.x)
            .sum();
        prop_assert!(
            (tq_m - tq_g).abs() < 1e-10 * (1.0 + tq_m.abs()),
            "{}: torque {tq_m} != {tq_g}",
            K::NAME
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn spreading_is_the_scaled_transpose_of_interpolation_and_conserves_force_and_torque(m in markers(), seed in any::<u64>()) {
        check(MlsExponential::default(), &m, seed, true)?;
        check(MlsCubic::default(), &m, seed, true)?;
        // Tensor kernels: adjoint and force everywhere; torque only when every support lies inside the walls.
        let inside = |r: f64| m.iter().all(|t| t.0.x >= r && t.0.x <= 15.0 - r && t.0.y >= r && t.0.y <= 11.0 - r);
        check(Roma3, &m, seed, inside(1.5))?;
        check(Peskin4, &m, seed, inside(2.0))?;
    }
}

#[test]
fn epsilon_coefficients_keep_adjointness_and_conservation() {
    // Markers 1.3 Δx apart on a circle: the ε system is well posed for both kernels.
    let v = ibm_mls::circle_vertices(Pt2::new(7.6, 5.4), 3.5, 17, 0.2);
    let m: Vec<(Pt2, f64, Vec2)> = ibm_mls::chain_elements(&v)
        .unwrap()
        .iter()
        .enumerate()
        .map(|(l, e)| {
            (
                e.centroid,
                e.length,
                Vec2::new((l as f64).sin(), (l as f64 * 0.7).cos()),
            )
        })
        .collect();
    for seed in 0..5 {
        {
            let spreading = ibm_mls::Spreading::Epsilon;
            let cfg = IbmConfig {
                spreading,
                ..IbmConfig::default()
            };
            let pos: Vec<Pt2> = m.iter().map(|t| t.0).collect();
            let ds: Vec<f64> = m.iter().map(|t| t.1).collect();
            let mut ibm = Ibm::new(MlsExponential::default(), cfg).unwrap();
            ibm.rebuild(&pos, &ds, SHAPE).unwrap();
            let u = field(seed, SHAPE.len());
            let mut ui = vec![Vec2::zeros(); m.len()];
            ibm.interpolate_vector_into(&SHAPE, &u, &mut ui).unwrap();
            let mut g = vec![Vec2::zeros(); SHAPE.len()];
            let f: Vec<Vec2> = m.iter().map(|t| t.2).collect();
            ibm.spread_into(
                &f,
                &mut GridForceMut {
                    shape: SHAPE,
                    force: &mut g,
                },
            )
            .unwrap();
            let c = ibm.coefficients();
            assert!(
                c.iter().all(|&c| c > 0.0),
                "ε coefficients must be positive: {c:?}"
            );
            let lhs: f64 = (0..m.len()).map(|l| c[l] * ui[l].dot(&f[l])).sum();
            let rhs: f64 = u.iter().zip(&g).map(|(a, b)| a.dot(b)).sum();
            assert!((lhs - rhs).abs() < 1e-12, "ε adjointness: {lhs} vs {rhs}");
            let tm: Vec2 = (0..m.len()).map(|l| f[l] * c[l]).sum();
            let tg: Vec2 = g.iter().sum();
            assert!((tm - tg).norm() < 1e-12, "ε total force: {tm:?} vs {tg:?}");
        }
    }
}
