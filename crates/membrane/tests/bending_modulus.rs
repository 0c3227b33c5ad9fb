//! `ExactBending::from_modulus` gives a bending energy independent of the marker spacing: a circle of radius R (the
//! stress-free reference) mapped onto the ellipse a = R(1 + ε), b = R(1 − ε), each reference point at angle φ going
//! to (a cos φ, b sin φ). The turning-angle law measures the tangent's turn per reference arclength,
//! dθ/ds₀ = c λ, with c = (1 + 3ε cos 2φ)/R the ellipse's curvature and λ = 1 − ε cos 2φ the local stretch (first
//! order in ε), so dθ/ds₀ − 1/R = 2ε cos 2φ / R and the thin-rod energy is ½ B ∫ (dθ/ds₀ − c₀)² ds₀ = 2π B ε² / R.
//! A constant vertex k_b would instead halve the energy with each halving of the spacing.

use membrane::{ExactBending, ForceModel, Mesh, Pt2, shapes};

#[test]
fn exact_bending_modulus_is_independent_of_the_marker_spacing() {
    let (r, eps, b_mod) = (14.0, 0.01, 2.3e-4);
    let analytic = 2.0 * std::f64::consts::PI * b_mod * eps * eps / r;
    for spacing in [1.0, 0.5, 0.25] {
        let rest = shapes::circle(Pt2::origin(), r, spacing).unwrap();
        let x: Vec<Pt2> = rest
            .iter()
            .map(|p| Pt2::new(p.x * (1.0 + eps), p.y * (1.0 - eps)))
            .collect();
        let mesh = Mesh::from_reference(rest).unwrap();
        let e = ExactBending::from_modulus(b_mod, &mesh)
            .unwrap()
            .energy(&mesh, &x);
        let rel = (e / analytic - 1.0).abs();
        eprintln!("exact bending, spacing {spacing} Δx: E/E_continuum - 1 = {rel:.2e}");
        assert!(
            rel < 0.01,
            "bending energy at marker spacing {spacing}: {e:e} vs the continuum 2πBε²/R = {analytic:e} \
             (relative error {rel:.3} >= 1 %; measured 1.4e-3, 2.7e-4, 7e-6 at 1, 0.5, 0.25)"
        );
    }
}

#[test]
fn a_non_positive_modulus_is_refused() {
    let mesh = Mesh::from_reference(shapes::circle(Pt2::origin(), 5.0, 1.0).unwrap()).unwrap();
    for b in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            ExactBending::from_modulus(b, &mesh).is_err(),
            "B = {b} must be refused"
        );
    }
}
