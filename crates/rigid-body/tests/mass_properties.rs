//! Mass and moment of inertia against closed forms (textbook: disk m R²/2, ellipse m(a² + b²)/4, rectangle
//! m(b² + h²)/12, regular n-gon n R⁴ sin φ (2 + cos φ)/12 with φ = 2π/n) and against an independent polar quadrature.

use rigid_body::{MassProperties, RigidBody2, RigidBodyError, Shape2, Vec2};
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn disk_ellipse_rectangle_match_closed_forms() {
    let rho = 1.1;
    let (r, a, b, w, h) = (3.5, 4.0, 1.5, 2.0, 0.5);
    let cases = [
        (
            Shape2::disk(r).unwrap(),
            PI * r * r,
            0.5 * r * r,
            "disk m R²/2",
        ),
        (
            Shape2::ellipse(a, b).unwrap(),
            PI * a * b,
            0.25 * (a * a + b * b),
            "ellipse m(a²+b²)/4",
        ),
        (
            Shape2::rectangle(w, h).unwrap(),
            w * h,
            (w * w + h * h) / 12.0,
            "rectangle m(b²+h²)/12",
        ),
    ];
    for (shape, area, i_over_m, name) in cases {
        let body = RigidBody2::builder(shape).density(rho).build().unwrap();
        let m = rho * area;
        assert!(
            rel(body.mass(), m) < 1e-14,
            "{name}: mass {} vs ρA = {m}",
            body.mass()
        );
        assert!(
            rel(body.inertia(), m * i_over_m) < 1e-14,
            "{name}: inertia {} vs closed form {}",
            body.inertia(),
            m * i_over_m
        );
    }
}

/// Polar quadrature of a star-shaped region about the origin: A = ∫ r²/2 dθ, J = ∫ r⁴/4 dθ (periodic trapezoid,
/// spectrally accurate for smooth r(θ)). Independent of the closed forms in the crate.
fn polar_quadrature(r_of: impl Fn(f64) -> f64, n: usize) -> (f64, f64) {
    let d = 2.0 * PI / n as f64;
    (0..n).fold((0.0, 0.0), |(a, j), k| {
        let r = r_of(k as f64 * d);
        (a + 0.5 * r * r * d, j + 0.25 * r.powi(4) * d)
    })
}

#[test]
fn ellipse_inertia_matches_polar_quadrature() {
    let (a, b) = (4.0, 1.5);
    let (area, j) = polar_quadrature(
        |t| a * b / ((b * t.cos()).powi(2) + (a * t.sin()).powi(2)).sqrt(),
        4000,
    );
    let s = Shape2::ellipse(a, b).unwrap();
    assert!(
        rel(s.area(), area) < 1e-12,
        "ellipse area {} vs quadrature {area}",
        s.area()
    );
    assert!(
        rel(s.polar_moment(), j) < 1e-12,
        "ellipse J {} vs quadrature {j}",
        s.polar_moment()
    );
}

#[test]
fn polygon_formula_reproduces_rectangle_and_regular_ngon() {
    // Rectangle given as a polygon (off-centre, clockwise) must equal the rectangle closed form.
    let (w, h) = (2.0, 1.5);
    let corners = [
        Vec2::new(10.0, 5.0),
        Vec2::new(10.0, 5.0 + h),
        Vec2::new(10.0 + w, 5.0 + h),
        Vec2::new(10.0 + w, 5.0),
    ];
    let (poly, c) = Shape2::polygon(&corners).unwrap();
    assert!((c - Vec2::new(11.0, 5.75)).norm() < 1e-13, "centroid {c:?}");
    let j_rect = w * h * (w * w + h * h) / 12.0;
    assert!(
        rel(poly.polar_moment(), j_rect) < 1e-12,
        "polygon J {} vs bh(b²+h²)/12 = {j_rect}",
        poly.polar_moment()
    );

    // Regular n-gon of circumradius R: J = n R⁴ sin φ (2 + cos φ)/12, φ = 2π/n; → πR⁴/2 as n → ∞.
    let r = 2.0;
    let mut errs = Vec::new();
    for n in [16usize, 32, 64, 128] {
        let v: Vec<Vec2> = (0..n)
            .map(|k| {
                let t = 2.0 * PI * k as f64 / n as f64 + 0.3;
                Vec2::new(5.0 + r * t.cos(), -1.0 + r * t.sin())
            })
            .collect();
        let (p, _) = Shape2::polygon(&v).unwrap();
        let phi = 2.0 * PI / n as f64;
        let exact = n as f64 * r.powi(4) * phi.sin() * (2.0 + phi.cos()) / 12.0;
        assert!(
            rel(p.polar_moment(), exact) < 1e-12,
            "n-gon J {} vs {exact}",
            p.polar_moment()
        );
        errs.push(rel(p.polar_moment(), 0.5 * PI * r.powi(4)));
    }
    let orders: Vec<f64> = errs.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    for o in &orders {
        assert!(
            (o - 2.0).abs() < 0.05,
            "n-gon → disk inertia order {o} not 2 (errors {errs:?})"
        );
    }
}

#[test]
fn l_shape_uses_parallel_axis_about_its_centroid() {
    // L = [0,3]×[0,1] ∪ [0,1]×[1,3]; by hand: parts A1 = 3 (centroid (1.5, 0.5)), A2 = 2 (centroid (0.5, 2)).
    let v = [
        Vec2::new(0.0, 0.0),
        Vec2::new(3.0, 0.0),
        Vec2::new(3.0, 1.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(1.0, 3.0),
        Vec2::new(0.0, 3.0),
    ];
    let (s, c) = Shape2::polygon(&v).unwrap();
    let (a1, c1, j1) = (3.0, Vec2::new(1.5, 0.5), 3.0 * (9.0 + 1.0) / 12.0);
    let (a2, c2, j2) = (2.0, Vec2::new(0.5, 2.0), 2.0 * (1.0 + 4.0) / 12.0);
    let cc = (c1 * a1 + c2 * a2) / (a1 + a2);
    let j = j1 + a1 * (c1 - cc).norm_squared() + j2 + a2 * (c2 - cc).norm_squared();
    assert!((c - cc).norm() < 1e-14, "L centroid {c:?} vs {cc:?}");
    assert!(rel(s.area(), 5.0) < 1e-14);
    assert!(
        rel(s.polar_moment(), j) < 1e-13,
        "L-shape J {} vs parallel-axis {j}",
        s.polar_moment()
    );
}

#[test]
fn non_positive_mass_or_inertia_is_a_typed_error() {
    let s = Shape2::disk(1.0).unwrap();
    assert!(matches!(
        RigidBody2::builder(s.clone())
            .mass_properties(0.0, 1.0)
            .build(),
        Err(RigidBodyError::NonPositiveMass { what: "mass", .. })
    ));
    assert!(matches!(
        RigidBody2::builder(s.clone())
            .mass_properties(1.0, -1.0)
            .build(),
        Err(RigidBodyError::NonPositiveInertia { .. })
    ));
    assert!(matches!(
        RigidBody2::builder(s.clone())
            .mass_properties(f64::NAN, 1.0)
            .build(),
        Err(RigidBodyError::NonPositiveMass { .. })
    ));
    assert!(matches!(
        RigidBody2::builder(s.clone()).density(-1.1).build(),
        Err(RigidBodyError::InvalidParameter {
            name: "density",
            ..
        })
    ));
    assert!(matches!(
        MassProperties::from_shape(&s, 0.0),
        Err(RigidBodyError::InvalidParameter {
            name: "density",
            ..
        })
    ));
    let explicit = RigidBody2::builder(s)
        .mass_properties(2.0, 3.0)
        .build()
        .unwrap();
    assert_eq!((explicit.mass(), explicit.inertia()), (2.0, 3.0));
    assert!(rel(explicit.density(), 2.0 / PI) < 1e-14);
}
