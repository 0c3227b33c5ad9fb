//! Property tests of the force models (docs/model.md §6.1, §9.4): force = −∇E by central differences for the exact
//! models; zero net force and torque; invariance under rigid motions. The study's bending law, which is not an
//! exact gradient (docs/model.md §6.1 [derived]), is tested for what it satisfies: force balance, its derived torque,
//! zero torque with the swapped weights, rigid-motion invariance, and a non-symmetric Jacobian.

mod common;

use common::*;
use membrane::repulsion::{self, RepulsionParams, Truncation, Wall};
use membrane::{
    AreaPenalty, Bending, BendingWeights, ExactBending, ForceModel, Mesh, Model, Pt2,
    StiffnessConvention, Stretching, Vec2,
};
use proptest::prelude::*;

/// A deformed chain: reference = noisy n-gon (unequal rest lengths and angles), current = affine map + noise.
#[derive(Debug, Clone)]
struct Case {
    mesh: Mesh,
    x: Vec<Pt2>,
}

fn case() -> impl Strategy<Value = Case> {
    (
        6usize..28,
        4.0f64..15.0,
        any::<u64>(),
        0.0f64..0.12,
        0.8f64..1.25,
        0.8f64..1.25,
        -0.2f64..0.2,
        0.0f64..0.12,
    )
        .prop_map(|(n, r, seed, noise_ref, sx, sy, shear, noise)| {
            let mut g = Lcg(seed);
            let spacing = std::f64::consts::TAU * r / n as f64;
            let reference: Vec<Pt2> = ngon(n, r, 0.3)
                .into_iter()
                .map(|p| p + Vec2::new(g.sym(), g.sym()) * (noise_ref * spacing))
                .collect();
            let mesh = Mesh::from_reference(reference.clone())
                .expect("small noise keeps the chain simple");
            let x = reference
                .iter()
                .map(|p| {
                    Pt2::new(sx * p.x + shear * p.y, sy * p.y)
                        + Vec2::new(g.sym(), g.sym()) * (noise * spacing)
                })
                .collect();
            Case { mesh, x }
        })
}

fn exact_models() -> impl Strategy<Value = Model> {
    prop_oneof![
        (1e-3f64..1.0).prop_map(|k| Model::from(Stretching::new(k).unwrap())),
        (1e-3f64..1.0).prop_map(|k| Model::from(
            Stretching::with_convention(k, StiffnessConvention::TensionModulus).unwrap()
        )),
        (0.5f64..2.0, 0.1f64..1.0).prop_map(|(k, p)| Model::from(AreaPenalty::new(k, p).unwrap())),
        (1e-3f64..1.0).prop_map(|k| Model::from(ExactBending::new(k).unwrap())),
    ]
}

fn all_models() -> impl Strategy<Value = Model> {
    prop_oneof![
        exact_models(),
        (1e-3f64..1.0).prop_map(|k| Model::from(
            Bending::with_weights(k, BendingWeights::TorqueFree).unwrap()
        )),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(192))]

    #[test]
    fn exact_models_force_is_minus_energy_gradient(c in case(), m in exact_models()) {
        prop_assert!(m.is_exact_gradient());
        let f = forces(&m, &c.mesh, &c.x);
        let fd = fd_force(&c.x, 1e-5, |y| m.energy(&c.mesh, y));
        let (d, fmax) = max_diff(&f, &fd);
        let tol = 1e-6 * fmax + 1e-10;
        prop_assert!(d <= tol, "{}: |F - (-grad E)|_max = {d:e} > {tol:e} (central differences, h = 1e-5)", m.name());
    }

    #[test]
    fn internal_forces_sum_to_zero_and_exert_no_torque(c in case(), m in all_models()) {
        let f = forces(&m, &c.mesh, &c.x);
        let (sf, tq, scale) = net(&c.x, &f);
        let fsum: f64 = f.iter().map(|v| v.norm()).sum();
        prop_assert!(sf.norm() <= 1e-12 * fsum + 1e-300, "{}: net force {sf:?} (should vanish, docs/model.md §9.4)", m.name());
        prop_assert!(tq.abs() <= 1e-11 * scale + 1e-300, "{}: net torque {tq:e}, scale {scale:e} (should vanish, docs/model.md §9.4)", m.name());
    }

    #[test]
    fn forces_and_energy_invariant_under_rigid_motion(
        c in case(), m in prop_oneof![all_models(), (1e-3f64..1.0).prop_map(|k| Model::from(Bending::new(k).unwrap()))],
        phi in -3.1f64..3.1, tx in -50.0f64..50.0, ty in -50.0f64..50.0,
    ) {
        let y = rigid(&c.x, phi, Vec2::new(tx, ty));
        let f = rotate(&forces(&m, &c.mesh, &c.x), phi);
        let g = forces(&m, &c.mesh, &y);
        let (d, fmax) = max_diff(&g, &f);
        prop_assert!(d <= 1e-9 * fmax + 1e-14, "{}: F(Rx+t) - R F(x) = {d:e} (max |F| {fmax:e})", m.name());
        let (e0, e1) = (m.energy(&c.mesh, &c.x), m.energy(&c.mesh, &y));
        prop_assert!((e0 - e1).abs() <= 1e-9 * e0.abs() + 1e-14, "{}: energy {e0:e} -> {e1:e} under rigid motion", m.name());
    }

    #[test]
    fn study_bending_balances_forces_and_has_the_derived_torque(c in case(), k_b in 1e-3f64..1.0) {
        // The study's weights: Σ F = 0, and net torque = Σ_v −k_b Δθ_v cos(θ_v/2)(l_right − l_left) [derived, see bending.rs].
        let m = Bending::new(k_b).unwrap();
        let f = forces(&m, &c.mesh, &c.x);
        let (sf, tq, scale) = net(&c.x, &f);
        let fsum: f64 = f.iter().map(|v| v.norm()).sum();
        prop_assert!(sf.norm() <= 1e-12 * fsum + 1e-300, "study bending: net force {sf:?} must vanish");
        let n = c.x.len();
        let mut expected = 0.0;
        for v in 0..n {
            let e1 = c.x[v] - c.x[(v + n - 1) % n];
            let e2 = c.x[(v + 1) % n] - c.x[v];
            let th = (e1.x * e2.y - e1.y * e2.x).atan2(e1.dot(&e2));
            let mut dth = th - c.mesh.rest_angles()[v];
            while dth > std::f64::consts::PI { dth -= std::f64::consts::TAU; }
            while dth <= -std::f64::consts::PI { dth += std::f64::consts::TAU; }
            expected += -k_b * dth * (0.5 * th).cos() * (e2.norm() - e1.norm());
        }
        prop_assert!((tq - expected).abs() <= 1e-10 * scale + 1e-300, "study bending torque {tq:e} != derived {expected:e}");
    }

    #[test]
    fn repulsion_is_gradient_newtonian_and_binned_equals_brute_force(
        na in 8usize..40, nb in 8usize..40, ra in 3.0f64..12.0, rb in 3.0f64..12.0, gap in 0.3f64..1.9,
        off in -4.0f64..4.0, seed in any::<u64>(), shifted in any::<bool>(), cutoff in 1.0f64..3.0,
    ) {
        let mut g = Lcg(seed);
        let a: Vec<Pt2> = ngon(na, ra, 0.1).into_iter().map(|p| p + Vec2::new(g.sym(), g.sym()) * 0.05).collect();
        let b: Vec<Pt2> = ngon(nb, rb, 0.7)
            .into_iter()
            .map(|p| p + Vec2::new(ra + rb + gap, off) + Vec2::new(g.sym(), g.sym()) * 0.05)
            .collect();
        let params = RepulsionParams {
            cutoff,
            truncation: if shifted { Truncation::ForceShifted } else { Truncation::Hard },
            ..RepulsionParams::default()
        };
        // Keep away from the cut-off kink and from very close pairs (finite differences).
        let dists: Vec<f64> = a.iter().flat_map(|p| b.iter().map(move |q| (p - q).norm())).collect();
        prop_assume!(dists.iter().all(|d| (d - cutoff).abs() > 1e-3 && *d > 0.2));
        let mut fa = vec![Vec2::zeros(); na];
        let mut fb = vec![Vec2::zeros(); nb];
        let mut scratch = repulsion::RepulsionScratch::new();
        let rep = repulsion::accumulate_repulsion(&a, &mut fa, &b, &mut fb, &params, &mut scratch).unwrap();
        // Brute force, written independently: F on a_i = |F|(d) (a_i − b_j)/d.
        let mut ba = vec![Vec2::zeros(); na];
        let mut bb = vec![Vec2::zeros(); nb];
        let mut pairs = 0;
        for (i, p) in a.iter().enumerate() {
            for (j, q) in b.iter().enumerate() {
                let r = p - q;
                let d = r.norm();
                if d < cutoff {
                    let mut mag = 1e-4 / (8.0 * 2f64.sqrt()) * d.powf(-2.5);
                    if shifted { mag -= 1e-4 / (8.0 * 2f64.sqrt()) * cutoff.powf(-2.5); }
                    ba[i] += r * (mag / d);
                    bb[j] -= r * (mag / d);
                    pairs += 1;
                }
            }
        }
        prop_assert_eq!(rep.pairs, pairs, "binned search must find every pair within the cut-off");
        let (da, ma) = max_diff(&fa, &ba);
        let (db, _) = max_diff(&fb, &bb);
        prop_assert!(da <= 1e-12 * ma + 1e-300 && db <= 1e-12 * ma + 1e-300, "binned vs brute force: {da:e}, {db:e}");
        let total: Vec2 = fa.iter().chain(fb.iter()).fold(Vec2::zeros(), |s, f| s + f);
        prop_assert!(total.norm() <= 1e-14 + 1e-12 * ma * (na + nb) as f64, "Newton's third law: total {total:?}");
        // −∇E by central differences with respect to body a's vertices.
        let fd = fd_force(&a, 1e-6, |y| repulsion::repulsion_energy(y, &b, &params).unwrap());
        let (d, fmax) = max_diff(&fa, &fd);
        prop_assert!(d <= 1e-6 * fmax + 1e-12, "repulsion: |F - (-grad E)| = {d:e} (max |F| {fmax:e})");
        // Rigid motion of both bodies together.
        let (phi, t) = (0.7, Vec2::new(3.0, -8.0));
        let (a2, b2) = (rigid(&a, phi, t), rigid(&b, phi, t));
        let mut fa2 = vec![Vec2::zeros(); na];
        let mut fb2 = vec![Vec2::zeros(); nb];
        repulsion::accumulate_repulsion(&a2, &mut fa2, &b2, &mut fb2, &params, &mut scratch).unwrap();
        let (dr, _) = max_diff(&fa2, &rotate(&fa, phi));
        prop_assert!(dr <= 1e-9 * ma + 1e-16, "repulsion not invariant under rigid motion: {dr:e}");
    }

    #[test]
    fn wall_repulsion_is_minus_gradient(n in 8usize..40, r in 3.0f64..12.0, gap in 0.3f64..1.5, angle in -3.1f64..3.1, seed in any::<u64>()) {
        let mut g = Lcg(seed);
        let normal = Vec2::new(angle.cos(), angle.sin());
        let wall = Wall::new(Pt2::new(1.0, 2.0), normal).unwrap();
        let centre = Pt2::new(1.0, 2.0) + normal * (r + gap);
        let x: Vec<Pt2> = ngon(n, r, 0.2).into_iter().map(|p| centre + p.coords + Vec2::new(g.sym(), g.sym()) * 0.05).collect();
        let params = RepulsionParams::default();
        prop_assume!(x.iter().all(|p| (wall.distance(p) - params.cutoff).abs() > 1e-3 && wall.distance(p) > 0.1));
        // the polygon's nearest vertex can sit farther than `gap` (sag of the n-gon): the gradient check needs a force
        prop_assume!(x.iter().any(|p| wall.distance(p) < params.cutoff));
        let mut f = vec![Vec2::zeros(); n];
        repulsion::accumulate_wall_repulsion(&x, &mut f, &wall, &params).unwrap();
        let fd = fd_force(&x, 1e-6, |y| repulsion::wall_repulsion_energy(y, &wall, &params).unwrap());
        let (d, fmax) = max_diff(&f, &fd);
        prop_assert!(fmax > 0.0, "the nearest vertex is within the cut-off");
        prop_assert!(d <= 1e-6 * fmax + 1e-12, "wall: |F - (-grad E)| = {d:e} (max |F| {fmax:e})");
    }
}

/// Numerical Jacobian J_ij = ∂F_i/∂x_j (central differences) of a model, flattened 2n × 2n.
fn jacobian(m: &dyn ForceModel, mesh: &Mesh, x: &[Pt2], h: f64) -> Vec<Vec<f64>> {
    let n2 = 2 * x.len();
    let mut jac = vec![vec![0.0; n2]; n2];
    let mut y = x.to_vec();
    for j in 0..n2 {
        let (v, c) = (j / 2, j % 2);
        let orig = y[v][c];
        y[v][c] = orig + h;
        let fp = forces(m, mesh, &y);
        y[v][c] = orig - h;
        let fm = forces(m, mesh, &y);
        y[v][c] = orig;
        for i in 0..n2 {
            jac[i][j] = (fp[i / 2][i % 2] - fm[i / 2][i % 2]) / (2.0 * h);
        }
    }
    jac
}

fn asymmetry(j: &[Vec<f64>]) -> f64 {
    let mut num = 0.0;
    let mut den = 0.0;
    for (a, row) in j.iter().enumerate() {
        for (b, v) in row.iter().enumerate() {
            num += (v - j[b][a]).powi(2);
            den += v * v;
        }
    }
    (num / den).sqrt()
}

#[test]
fn study_bending_is_not_a_gradient_exact_bending_is() {
    // A gradient field has a symmetric Jacobian (∂F_i/∂x_j = −∂²E/∂x_i∂x_j). On a chain with unequal edges the
    // study's law does not: docs/model.md §6.1 [derived] "force-conserving but not −∇V".
    let reference: Vec<Pt2> = vec![
        Pt2::new(0.0, 0.0),
        Pt2::new(2.0, 0.0),
        Pt2::new(3.0, 1.5),
        Pt2::new(2.5, 3.0),
        Pt2::new(0.5, 3.5),
        Pt2::new(-1.0, 1.5),
    ];
    let mesh = Mesh::from_reference(reference.clone()).unwrap();
    let x: Vec<Pt2> = reference
        .iter()
        .enumerate()
        .map(|(i, p)| p + Vec2::new(0.1 * (i as f64).sin(), 0.07 * i as f64))
        .collect();
    let study = Bending::new(0.5).unwrap();
    assert!(!study.is_exact_gradient());
    let a_study = asymmetry(&jacobian(&study, &mesh, &x, 1e-6));
    assert!(
        a_study > 0.05,
        "study bending Jacobian asymmetry {a_study:e} should be O(1) (not a gradient, docs/model.md §6.1)"
    );
    let exact = ExactBending::new(0.5).unwrap();
    let a_exact = asymmetry(&jacobian(&exact, &mesh, &x, 1e-6));
    assert!(
        a_exact < 1e-6,
        "exact bending Jacobian asymmetry {a_exact:e} should vanish (Hessian is symmetric)"
    );
}

#[test]
fn study_bending_seed_weights_torque_free_on_equal_edges_and_zero_at_rest() {
    // Current chain: regular 12-gon (equal edges); reference: a noisy 12-gon, so Δθ ≠ 0.
    let mut g = Lcg(7);
    let reference: Vec<Pt2> = ngon(12, 5.0, 0.0)
        .into_iter()
        .map(|p| p + Vec2::new(g.sym(), g.sym()) * 0.2)
        .collect();
    let mesh = Mesh::from_reference(reference.clone()).unwrap();
    let x = ngon(12, 5.0, 0.1);
    let m = Bending::new(0.3).unwrap();
    let f = forces(&m, &mesh, &x);
    let (sf, tq, scale) = net(&x, &f);
    assert!(scale > 1e-3, "the test chain must be loaded");
    assert!(
        sf.norm() < 1e-14 && tq.abs() < 1e-12 * scale,
        "the study's weights on equal edges: force {sf:?}, torque {tq:e}"
    );
    let f0 = forces(&m, &mesh, &reference);
    assert!(
        f0.iter().all(|v| v.norm() < 1e-15),
        "zero force in the reference state"
    );
}

#[test]
fn every_model_adds_into_the_buffer_never_overwrites() {
    let reference = ngon(10, 4.0, 0.0);
    let mesh = Mesh::from_reference(reference.clone()).unwrap();
    let x: Vec<Pt2> = reference
        .iter()
        .map(|p| Pt2::new(1.1 * p.x, 0.95 * p.y))
        .collect();
    let models: Vec<Model> = vec![
        Stretching::new(0.1).unwrap().into(),
        Bending::new(0.1).unwrap().into(),
        ExactBending::new(0.1).unwrap().into(),
        AreaPenalty::default().into(),
    ];
    for m in &models {
        let clean = forces(m, &mesh, &x);
        let offset = Vec2::new(0.25, -0.5);
        let mut f = vec![offset; 10];
        m.accumulate_forces(&mesh, &x, &mut f);
        for (a, b) in f.iter().zip(&clean) {
            assert!(
                (a - offset - b).norm() < 1e-15,
                "{} must add to the buffer",
                m.name()
            );
        }
        assert!(
            clean.iter().any(|v| v.norm() > 1e-6),
            "{}: the deformed test chain is loaded",
            m.name()
        );
    }
}
