//! Forces about a non-convex stress-free reference: the biconcave section (docs/model.md §8), whose dimples carry
//! negative rest turning angles. The study's cells bend (if at all) about this reference curvature, so every
//! model must vanish there and the exact bending law must stay −∇E on perturbed biconcave chains.

use membrane::{
    AreaPenalty, BiconcaveThickness, ExactBending, ForceModel, Mesh, Model, Pt2,
    StiffnessConvention, Stretching, Vec2, shapes,
};

/// The cell of the capillary scenes at N_H = 30: half-width 14 Δx, elements 1 Δx (and 0.5 Δx).
fn biconcave_mesh(spacing: f64) -> Mesh {
    let x = shapes::biconcave(
        Pt2::new(20.0, 15.0),
        14.0,
        spacing,
        BiconcaveThickness::Pozrikidis,
    )
    .unwrap();
    Mesh::from_reference(x).unwrap()
}

fn models() -> Vec<Model> {
    vec![
        Stretching::with_convention(0.09, StiffnessConvention::TensionModulus)
            .unwrap()
            .into(),
        ExactBending::new(0.0046).unwrap().into(),
        AreaPenalty::default().into(),
    ]
}

/// Deterministic perturbation of amplitude `a` (a few modes, no RNG dependency).
fn perturbed(mesh: &Mesh, a: f64) -> Vec<Pt2> {
    mesh.reference()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let s = i as f64;
            p + Vec2::new((0.7 * s).sin() + 0.3 * (2.9 * s).cos(), (1.3 * s).cos()) * a
        })
        .collect()
}

#[test]
fn biconcave_reference_is_non_convex_and_force_free_for_every_model() {
    for spacing in [0.5, 1.0] {
        let mesh = biconcave_mesh(spacing);
        let min_angle = mesh.rest_angles().iter().cloned().fold(f64::MAX, f64::min);
        assert!(
            min_angle < -0.01,
            "the biconcave dimples are concave (negative rest turning angle), got min θ₀ = {min_angle}"
        );
        for m in models() {
            let mut f = vec![Vec2::zeros(); mesh.len()];
            m.accumulate_forces(&mesh, mesh.reference(), &mut f);
            let fmax = f.iter().map(|v| v.norm()).fold(0.0, f64::max);
            let e = m.energy(&mesh, mesh.reference());
            assert!(
                fmax < 1e-13 && e.abs() < 1e-20,
                "{} at the stress-free biconcave reference (spacing {spacing}): max |F| = {fmax:e} (< 1e-13), \
                 E = {e:e} (exact zero of ½k(θ − θ₀)², ½k(l − l₀)², area penalty)",
                m.name()
            );
        }
    }
}

#[test]
fn exact_bending_is_minus_energy_gradient_on_a_perturbed_biconcave_chain() {
    let mesh = biconcave_mesh(1.0);
    let x = perturbed(&mesh, 0.05);
    let m = ExactBending::new(0.0046).unwrap();
    let mut f = vec![Vec2::zeros(); mesh.len()];
    m.accumulate_forces(&mesh, &x, &mut f);
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    let fscale = f.iter().map(|v| v.norm()).fold(0.0, f64::max);
    assert!(
        fscale > 1e-6,
        "the perturbation bends the chain: max |F| = {fscale:e}"
    );
    for i in 0..mesh.len() {
        for d in 0..2 {
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[i][d] += h;
            xm[i][d] -= h;
            let g = (m.energy(&mesh, &xp) - m.energy(&mesh, &xm)) / (2.0 * h);
            worst = worst.max((f[i][d] + g).abs());
        }
    }
    assert!(
        worst < 1e-6 * fscale,
        "exact bending about the biconcave reference: max |F + ∇E| = {worst:e} (central differences, h = 1e-6; \
         tolerance 1e-6 × max |F| = {fscale:e})"
    );
}
