//! Marker layout: the spacing rule shared with the membrane shape builders (rectangle corners, subdivision
//! n = max(1, round(L/ds)), start at the lower-left corner, counter-clockwise), element centroids and lengths.

use rigid_body::{Pt2, RigidBody2, Shape2, Vec2};
use std::f64::consts::PI;

#[test]
fn rectangle_markers_follow_the_membrane_rule() {
    // b × h = 2 × 0.5 at ds = 0.3: bottom/top n = round(6.67) = 7, sides n = round(1.67) = 2 (written by hand).
    let (b, h, ds) = (2.0, 0.5, 0.3);
    let (x0, y0) = (12.5, 0.2625);
    let body = RigidBody2::builder(Shape2::rectangle(b, h).unwrap())
        .centroid(Pt2::new(x0, y0))
        .spacing(ds)
        .build()
        .unwrap();
    let v = body.vertex_positions();
    assert_eq!(v.len(), 2 * 7 + 2 * 2);
    let mut expect = Vec::new();
    let ll = Vec2::new(x0 - b / 2.0, y0 - h / 2.0);
    for k in 0..7 {
        expect.push(ll + Vec2::new(b * k as f64 / 7.0, 0.0));
    }
    for k in 0..2 {
        expect.push(ll + Vec2::new(b, h * k as f64 / 2.0));
    }
    for k in 0..7 {
        expect.push(ll + Vec2::new(b - b * k as f64 / 7.0, h));
    }
    for k in 0..2 {
        expect.push(ll + Vec2::new(0.0, h - h * k as f64 / 2.0));
    }
    for (k, (p, e)) in v.iter().zip(&expect).enumerate() {
        assert!(
            (p.coords - e).norm() < 1e-12,
            "vertex {k}: {p:?} vs rule {e:?}"
        );
    }
    // markers at element midpoints, weights = element lengths, normals outward
    for l in 0..v.len() {
        let (a, c) = (v[l], v[(l + 1) % v.len()]);
        assert!(
            (body.marker_positions()[l] - Pt2::from((a.coords + c.coords) / 2.0)).norm() < 1e-12
        );
        assert!((body.marker_weights()[l] - (c - a).norm()).abs() < 1e-12);
        let n = body.marker_normals()[l];
        assert!(
            (body.marker_positions()[l] - body.centroid()).dot(&n) > 0.0,
            "normal {l} not outward"
        );
    }
    let total: f64 = body.marker_weights().iter().sum();
    assert!(
        (total - 2.0 * (b + h)).abs() < 1e-12,
        "weights sum {total} ≠ perimeter"
    );
}

#[test]
fn disk_vertices_at_equal_angle_and_ellipse_at_equal_arc_length() {
    let (r, ds) = (5.0, 1.0);
    let body = RigidBody2::builder(Shape2::disk(r).unwrap())
        .spacing(ds)
        .build()
        .unwrap();
    let n = (2.0 * PI * r / ds).round() as usize;
    assert_eq!(body.vertex_positions().len(), n, "n = round(2πR/ds)");
    for (k, p) in body.vertex_positions().iter().enumerate() {
        let t = 2.0 * PI * k as f64 / n as f64;
        assert!((p.coords - Vec2::new(r * t.cos(), r * t.sin())).norm() < 1e-12);
    }
    let (a, b) = (6.0, 2.0);
    let e = RigidBody2::builder(Shape2::ellipse(a, b).unwrap())
        .spacing(0.5)
        .build()
        .unwrap();
    // Perimeter of the 6 × 2 ellipse: 26.7298 (series in `ellipse_perimeter_matches_series_reference`),
    // n = round(26.73/0.5) = 53.
    let v = e.vertex_positions();
    let n = v.len();
    assert_eq!(n, 53);
    assert_eq!(
        v[0],
        Pt2::new(a, 0.0),
        "ellipse chain starts at parameter 0"
    );
    for p in v {
        let on = (p.x / a).powi(2) + (p.y / b).powi(2);
        assert!((on - 1.0).abs() < 1e-12, "vertex {p:?} off the ellipse");
    }
    // Equal arc length: measure each arc by fine quadrature of |γ'(t)| between consecutive vertices.
    let param = |p: &Pt2| (p.y / b).atan2(p.x / a).rem_euclid(2.0 * PI);
    let arc = |t0: f64, t1: f64| {
        let m = 2000;
        let h = (t1 - t0) / m as f64;
        (0..m)
            .map(|j| {
                let t = t0 + (j as f64 + 0.5) * h;
                (a * a * t.sin().powi(2) + b * b * t.cos().powi(2)).sqrt() * h
            })
            .sum::<f64>()
    };
    let arcs: Vec<f64> = (0..n)
        .map(|k| {
            let t0 = param(&v[k]);
            let mut t1 = param(&v[(k + 1) % n]);
            if t1 <= t0 {
                t1 += 2.0 * PI;
            }
            arc(t0, t1)
        })
        .collect();
    let mean = arcs.iter().sum::<f64>() / n as f64;
    let spread = arcs.iter().map(|s| (s - mean).abs()).fold(0.0, f64::max) / mean;
    assert!(
        spread < 1e-5,
        "ellipse arcs not equal: relative spread {spread}"
    );
}

#[test]
fn ellipse_perimeter_matches_series_reference() {
    // Complete elliptic integral series: P = π(a+b) Σ (binom(1/2, n))² hⁿ, independent of Ramanujan's formula.
    let (a, b) = (6.0f64, 2.0f64);
    let h = ((a - b) / (a + b)).powi(2);
    let mut sum = 0.0;
    let mut c = 1.0f64; // binom(1/2, n)
    for n in 0..60 {
        sum += c * c * h.powi(n);
        c *= (0.5 - n as f64) / (n as f64 + 1.0);
    }
    let p_ref = PI * (a + b) * sum;
    let p = Shape2::ellipse(a, b).unwrap().perimeter();
    assert!(
        ((p - p_ref) / p_ref).abs() < 1e-5,
        "Ramanujan II perimeter {p} vs series {p_ref}"
    );
}
