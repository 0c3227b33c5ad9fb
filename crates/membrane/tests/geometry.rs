//! Shape builders and diagnostics against analytic and published geometry (docs/model.md §8, polygon formulas).

mod common;

use common::*;
use membrane::diagnostics;
use membrane::shapes::{self, BiconcaveThickness, SEED_REDUCED_AREA};
use membrane::{AreaPenalty, Bending, ExactBending, MembraneError, Mesh, Pt2, Stretching, Vec2};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn edge_range(x: &[Pt2]) -> (f64, f64) {
    let n = x.len();
    let l: Vec<f64> = (0..n).map(|i| (x[(i + 1) % n] - x[i]).norm()).collect();
    (
        l.iter().cloned().fold(f64::INFINITY, f64::min),
        l.iter().cloned().fold(0.0, f64::max),
    )
}

#[test]
fn biconcave_area_perimeter_reduced_area_match_physics_8_2() {
    let r = 60.0;
    let x = shapes::biconcave(Pt2::new(5.0, -3.0), r, 0.5, BiconcaveThickness::Pozrikidis).unwrap();
    let mesh = Mesh::from_reference(x.clone()).unwrap();
    let a = mesh.rest_area() / (r * r);
    let p = mesh.rest_perimeter() / r;
    let s = diagnostics::reduced_area(&x);
    assert!(
        (a - 0.8912).abs() < 5e-4,
        "biconcave area {a} R^2 vs 0.8912 R^2 ± 5e-4 (docs/model.md §8.2)"
    );
    assert!(
        (p - 4.9288).abs() < 5e-4,
        "biconcave perimeter {p} R vs 4.9288 R ± 5e-4 (docs/model.md §8.2)"
    );
    eprintln!(
        "biconcave n = {}: A = {a:.6} R^2, P = {p:.6} R, s* = {s:.6}",
        x.len()
    );
    assert!(
        (s - 0.4610).abs() < 1e-3,
        "biconcave reduced area {s} vs 0.4610 ± 0.001 (docs/model.md §8.2)"
    );
    // The smooth curve's value (20,000-vertex polygon), to the table's 4 digits.
    let smooth = shapes::biconcave_reduced_area(1.0);
    assert!(
        (smooth - 0.4610).abs() < 5e-5,
        "smooth-curve reduced area {smooth} vs 0.4610 (docs/model.md §8.2)"
    );
    // Vertex spacing is controlled: all edges within 1% of the requested 0.5.
    let (lo, hi) = edge_range(&x);
    assert!(
        lo > 0.495 && hi < 0.505,
        "biconcave edge lengths in [{lo}, {hi}], requested 0.5 ± 1%"
    );
    // Orientation and centring.
    assert!(mesh.rest_area() > 0.0, "counter-clockwise");
    let c = diagnostics::centroid(&x);
    assert!(
        (c - Pt2::new(5.0, -3.0)).norm() < 1e-6 * r,
        "centroid {c:?} at the requested centre"
    );
}

#[test]
fn biconcave_thickness_profile_matches_physics_8_2() {
    // Dimple (centre) thickness 0.207 R; maximum thickness 2 × 0.32809 R at x = ±0.700 R (docs/model.md §8.2).
    let top = shapes::biconcave_point(1.0, 1.0, 0.0);
    let bottom = shapes::biconcave_point(1.0, 1.0, PI);
    assert!(
        (top.y - bottom.y - 0.207).abs() < 1e-12,
        "dimple thickness {} vs 0.207 R",
        top.y - bottom.y
    );
    let (mut best_y, mut best_x) = (0.0, 0.0);
    for k in 0..=200_000 {
        let chi = -FRAC_PI_2 + PI * k as f64 / 200_000.0;
        let p = shapes::biconcave_point(1.0, 1.0, chi);
        if p.y > best_y {
            best_y = p.y;
            best_x = p.x;
        }
    }
    assert!(
        (best_y - 0.32809).abs() < 2e-5,
        "max half-thickness {best_y} vs 0.32809 R (docs/model.md §8.2)"
    );
    assert!(
        (best_x.abs() - 0.700).abs() < 1e-3,
        "max thickness at |x| = {} vs 0.700 R",
        best_x.abs()
    );
}

#[test]
fn biconcave_rescaled_to_seed_reduced_area() {
    // docs/model.md §8.3: reaching 0.481 needs the y amplitude × 1.109 (prefactor 0.5546).
    let scale = shapes::biconcave_scale_for_reduced_area(SEED_REDUCED_AREA).unwrap();
    assert!(
        (scale - 1.109).abs() < 1e-3,
        "thickness factor {scale} vs 1.109 ± 0.001 (docs/model.md §8.3)"
    );
    assert!(
        (0.5 * scale - 0.5546).abs() < 5e-4,
        "prefactor {} vs 0.5546 (docs/model.md §8.3)",
        0.5 * scale
    );
    let x = shapes::biconcave(
        Pt2::origin(),
        35.0,
        1.0,
        BiconcaveThickness::ReducedArea(SEED_REDUCED_AREA),
    )
    .unwrap();
    let s = diagnostics::reduced_area(&x);
    eprintln!(
        "rescaled biconcave: factor {scale:.6}, polygon s* = {s:.6} (n = {})",
        x.len()
    );
    assert!(
        (s - 0.481).abs() < 1e-3,
        "rescaled biconcave polygon reduced area {s} vs 0.481 ± 0.001 (seed)"
    );
    assert!(matches!(
        shapes::biconcave_scale_for_reduced_area(0.99),
        Err(MembraneError::InvalidParameter {
            name: "reduced_area",
            ..
        })
    ));
}

#[test]
fn circle_polygon_exact() {
    for &(r, n) in &[(1.0, 3usize), (10.0, 63), (35.0, 220), (3.5, 1000)] {
        let x = shapes::circle_n(Pt2::new(2.0, 1.0), r, n).unwrap();
        let nf = n as f64;
        let p_exact = 2.0 * nf * r * (PI / nf).sin();
        let a_exact = 0.5 * nf * r * r * (TAU / nf).sin();
        let p = diagnostics::perimeter(&x);
        let a = diagnostics::area(&x);
        assert!(
            (p - p_exact).abs() < 1e-12 * p_exact,
            "n-gon perimeter {p} vs 2nR sin(pi/n) = {p_exact}"
        );
        assert!(
            (a - a_exact).abs() < 1e-12 * a_exact,
            "n-gon area {a} vs nR^2 sin(2pi/n)/2 = {a_exact}"
        );
        let mesh = Mesh::from_reference(x).unwrap();
        let sum: f64 = mesh.rest_angles().iter().sum();
        assert!((sum - TAU).abs() < 1e-10, "turning angles sum {sum} vs 2pi");
    }
    let x = shapes::circle(Pt2::origin(), 10.0, 0.5).unwrap();
    assert_eq!(x.len(), 126, "n = round(2 pi 10 / 0.5) = 126");
}

#[test]
fn rectangle_polygon_exact_with_sharp_corners() {
    let b = 20.0;
    for &ratio in &[0.25, 0.5, 0.75, 1.0] {
        let h = ratio * b;
        let x = shapes::rectangle(Pt2::new(50.0, 5.0), b, h, 1.0).unwrap();
        let mesh = Mesh::from_reference(x.clone()).unwrap();
        assert!(
            (mesh.rest_perimeter() - 2.0 * (b + h)).abs() < 1e-12 * b,
            "rectangle perimeter vs 2(b+h)"
        );
        assert!(
            (mesh.rest_area() - b * h).abs() < 1e-11 * b * h,
            "rectangle area {} vs b h = {}",
            mesh.rest_area(),
            b * h
        );
        let corners = mesh
            .rest_angles()
            .iter()
            .filter(|t| (**t - FRAC_PI_2).abs() < 1e-12)
            .count();
        let flat = mesh
            .rest_angles()
            .iter()
            .filter(|t| t.abs() < 1e-12)
            .count();
        assert_eq!(
            corners, 4,
            "four sharp corners with rest angle pi/2 (h/b = {ratio})"
        );
        assert_eq!(corners + flat, x.len(), "all other rest angles are 0");
        // Bottom side at y = centre − h/2 (the base that binds to the wall).
        assert!((x[0].y - (5.0 - h / 2.0)).abs() < 1e-12 && (x[0].x - 40.0).abs() < 1e-12);
        // Corners keep their rest angle: no bending force in the reference state, for both bending laws.
        for m in [
            &Bending::new(1.0).unwrap() as &dyn membrane::ForceModel,
            &ExactBending::new(1.0).unwrap(),
        ] {
            let f = forces(m, &mesh, &x);
            assert!(
                f.iter().all(|v| v.norm() < 1e-14),
                "{}: no force at rest on a rectangle",
                m.name()
            );
        }
    }
}

#[test]
fn ellipse_area_taylor_deformation_and_inclination() {
    let (a, b) = (30.0, 15.0);
    let x = shapes::ellipse(Pt2::origin(), a, b, 0.5).unwrap();
    let area = diagnostics::area(&x);
    assert!(
        (area - PI * a * b).abs() < 2e-4 * PI * a * b,
        "ellipse area {area} vs pi a b within 2e-4"
    );
    let (d, incl) = diagnostics::taylor_deformation_and_inclination(&x);
    let d_exact = (a - b) / (a + b);
    assert!(
        (d - d_exact).abs() < 1e-4,
        "Taylor D {d} vs (a-b)/(a+b) = {d_exact}"
    );
    assert!(incl.abs() < 1e-6, "inclination {incl} vs 0");
    for &phi in &[0.3, -1.2, 1.5] {
        let y = rigid(&x, phi, Vec2::new(4.0, 7.0));
        let (d2, incl2) = diagnostics::taylor_deformation_and_inclination(&y);
        assert!((d2 - d).abs() < 1e-10, "D invariant under rotation");
        assert!(
            (incl2 - phi).abs() < 1e-6,
            "inclination {incl2} vs rotation {phi}"
        );
    }
    let (lo, hi) = edge_range(&x);
    assert!(
        lo > 0.495 && hi < 0.505,
        "ellipse edges in [{lo}, {hi}], requested 0.5 ± 1%"
    );
    let circle = shapes::circle_n(Pt2::origin(), 5.0, 64).unwrap();
    let (dc, _) = diagnostics::taylor_deformation_and_inclination(&circle);
    assert!(dc < 1e-12, "regular polygon D = {dc} vs 0");
}

#[test]
fn stretch_ratio_of_scaled_circle() {
    let x = shapes::circle_n(Pt2::origin(), 10.0, 50).unwrap();
    let mesh = Mesh::from_reference(x.clone()).unwrap();
    let y: Vec<Pt2> = x.iter().map(|p| Pt2::from(p.coords * 1.05)).collect();
    let dp = diagnostics::stretch_ratio(&y, mesh.rest_perimeter());
    assert!(
        (dp - 0.05).abs() < 1e-13,
        "delta p of a 5% dilation = {dp}, expected 0.05"
    );
}

#[test]
fn degenerate_input_gives_typed_errors() {
    let p = |x: f64, y: f64| Pt2::new(x, y);
    assert!(matches!(
        Mesh::from_reference(vec![p(0.0, 0.0), p(1.0, 0.0)]),
        Err(MembraneError::TooFewVertices { n: 2, min: 3 })
    ));
    assert!(matches!(
        Mesh::from_reference(vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 0.0), p(0.0, 1.0)]),
        Err(MembraneError::ZeroLengthEdge { edge: 1, .. })
    ));
    assert!(matches!(
        Mesh::from_reference(vec![p(0.0, 0.0), p(0.0, 1.0), p(1.0, 1.0), p(1.0, 0.0)]),
        Err(MembraneError::NonPositiveArea { .. })
    ));
    assert!(matches!(
        Mesh::from_reference(vec![p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0)]),
        Err(MembraneError::NonPositiveArea { .. })
    ));
    // Figure-eight with positive net area: self-intersecting.
    let eight = vec![
        p(0.0, 0.0),
        p(3.0, 0.0),
        p(3.0, 2.0),
        p(1.0, -1.0),
        p(0.0, 1.0),
    ];
    assert!(matches!(
        Mesh::from_reference(eight),
        Err(MembraneError::SelfIntersecting { .. })
    ));
    assert!(matches!(
        Mesh::from_reference(vec![p(0.0, 0.0), p(f64::NAN, 0.0), p(0.0, 1.0)]),
        Err(MembraneError::NonFiniteInput { index: 1, .. })
    ));
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Stretching::new(bad),
            Err(MembraneError::NonPositiveParameter { name: "k_s", .. })
        ));
        assert!(matches!(
            Bending::new(bad),
            Err(MembraneError::NonPositiveParameter { name: "k_b", .. })
        ));
        assert!(matches!(
            ExactBending::new(bad),
            Err(MembraneError::NonPositiveParameter { name: "k_b", .. })
        ));
        assert!(matches!(
            AreaPenalty::new(bad, 1.0),
            Err(MembraneError::NonPositiveParameter { name: "k_a", .. })
        ));
        assert!(matches!(
            AreaPenalty::new(1.0, bad),
            Err(MembraneError::NonPositiveParameter { name: "p_ref", .. })
        ));
        assert!(shapes::circle(Pt2::origin(), bad, 1.0).is_err());
        assert!(shapes::circle(Pt2::origin(), 1.0, bad).is_err());
        assert!(shapes::rectangle(Pt2::origin(), 1.0, bad, 1.0).is_err());
    }
    assert!(matches!(
        shapes::circle(Pt2::origin(), 1.0, 1e-12),
        Err(MembraneError::InvalidParameter { .. })
    ));
    let mesh = Mesh::from_reference(shapes::circle_n(Pt2::origin(), 5.0, 20).unwrap()).unwrap();
    for bad in [0.0, -2.0, f64::NAN] {
        assert!(matches!(
            membrane::Membrane::new(mesh.clone(), bad, Default::default()),
            Err(MembraneError::NonPositiveParameter {
                name: "density",
                ..
            })
        ));
    }
}

#[test]
fn large_chain_validation_is_fast_and_finds_late_crossings() {
    // 10,000-vertex circle: validation must be near-linear (the grid search), and a crossing introduced far
    // along the chain must be found.
    let mut x = shapes::circle_n(Pt2::origin(), 1600.0, 10_000).unwrap();
    let t = std::time::Instant::now();
    Mesh::from_reference(x.clone()).unwrap();
    assert!(
        t.elapsed().as_secs_f64() < 1.0,
        "validation of 10k vertices took {:?}",
        t.elapsed()
    );
    x.swap(7000, 7001); // local bow tie: edges 6999→7001 and 7000→7002 cross
    assert!(matches!(
        Mesh::from_reference(x),
        Err(MembraneError::SelfIntersecting { .. })
    ));
}
