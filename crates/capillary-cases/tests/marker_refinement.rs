//! The membrane stiffness is a tension modulus (k_e = K_s/ℓ₀, `StiffnessConvention::TensionModulus`), so the cell's
//! response does not depend on the marker spacing at fixed Δx and Ca (the requirement; physics.md §6.1).
//!
//! Measured (N_H = 24, t·u_max/H = 0.2): δp = 0.00996, 0.01055, 0.01023 at 1.0, 0.7, 0.5 Δx — a 6 % spread, not a
//! monotonic convergence. Below 0.5 Δx the explicit coupling becomes unstable (k_e = K_s/ℓ₀ grows as ℓ₀ shrinks;
//! 0.35 and 0.25 Δx exceed the lattice Mach limit within t* = 0.2), so finer markers are not tested.

use capillary_cases::scene::{BuildOptions, Scene};

fn delta_p_at(spacing: f64) -> f64 {
    let mut cfg = capillary_cases::scenes::find("cell_alone")
        .unwrap()
        .config()
        .unwrap();
    cfg.lattice.n_h = 24;
    cfg.lattice.simulated_re = Some(0.05); // K_s = ν u_max/Ca ≤ table::EXPLICIT_KS_LIMIT at N_H = 24
    cfg.cell.as_mut().unwrap().marker_spacing = spacing;
    let mut s = Scene::build(&cfg, &BuildOptions::default()).unwrap();
    let steps = s.units.steps_for_convective_time(0.2) as u64;
    for _ in 0..steps {
        s.step().unwrap();
    }
    s.sample().delta_p.unwrap()
}

#[test]
fn cell_deformation_is_insensitive_to_marker_spacing() {
    let d = [1.0, 0.7, 0.5].map(delta_p_at);
    eprintln!("δp(t* = 0.2) at marker spacing 1.0, 0.7, 0.5 Δx: {d:?}");
    assert!(
        d.iter().all(|x| x.is_finite() && *x > 0.0),
        "the cell stretches: {d:?}"
    );
    let (lo, hi) = d
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
    assert!(
        (hi - lo) < 0.1 * lo,
        "δp spread over marker spacings 1.0–0.5 Δx below 10 %: {d:?}"
    );
}

#[test]
fn exact_bending_modulus_is_independent_of_the_marker_spacing() {
    // A circle of radius R (the stress-free reference) mapped onto the ellipse a = R(1 + ε), b = R(1 − ε), each
    // reference point at angle φ going to (a cos φ, b sin φ). The turning-angle law measures the tangent's turn per
    // reference arclength, dθ/ds₀ = c λ with c = (1 + 3ε cos 2φ)/R the ellipse's curvature and λ = 1 − ε cos 2φ
    // the local stretch (first order in ε), so dθ/ds₀ − 1/R = 2ε cos 2φ / R and the continuum energy is
    // ½ B ∫ (dθ/ds₀ − c₀)² ds₀ = 2π B ε² / R. The scene's vertex constant k_b = B/ℓ₀ (`scene::bending_constant`)
    // must give that energy at every marker spacing (a constant k_b would halve it with each halving of ℓ₀).
    use capillary_cases::config::BendingLaw;
    use capillary_cases::scene::bending_constant;
    use membrane::{ExactBending, ForceModel, Mesh, Pt2};
    let (r, eps, ratio, k_s) = (14.0, 0.01, 0.005, 0.046);
    let b_mod = ratio * k_s; // B = ratio · k_s · Δx², Δx = 1
    let analytic = 2.0 * std::f64::consts::PI * b_mod * eps * eps / r;
    for spacing in [1.0, 0.5, 0.25] {
        let rest = membrane::shapes::circle(Pt2::origin(), r, spacing).unwrap();
        let x: Vec<Pt2> = rest
            .iter()
            .map(|p| Pt2::new(p.x * (1.0 + eps), p.y * (1.0 - eps)))
            .collect();
        let mesh = Mesh::from_reference(rest).unwrap();
        let k_b = bending_constant(BendingLaw::Exact, ratio, k_s, &mesh);
        let e = ExactBending::new(k_b).unwrap().energy(&mesh, &x);
        let rel = (e / analytic - 1.0).abs();
        eprintln!("exact bending, spacing {spacing} Δx: E/E_continuum - 1 = {rel:.2e}");
        assert!(
            rel < 0.01,
            "bending energy at marker spacing {spacing} Δx: {e:e} vs the continuum 2πBε²/R = {analytic:e} \
             (relative error {rel:.3} >= 1 %; measured 1.4e-3, 2.7e-4, 7e-6): the exact law's modulus must not depend on the markers"
        );
    }
}
