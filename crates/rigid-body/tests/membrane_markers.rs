//! Rigid and soft particles share one discretisation: the vertex chains of `rigid-body` shapes equal those of the
//! `membrane` shape builders (same spacing rule, same start vertex, same orientation) for the study's rectangles,
//! circles and an ellipse. `membrane` is a dev-dependency only.

use rigid_body::{Pt2, RigidBody2, Shape2};

fn rigid_vertices(shape: Shape2, centre: Pt2, ds: f64) -> Vec<Pt2> {
    RigidBody2::builder(shape)
        .centroid(centre)
        .spacing(ds)
        .build()
        .unwrap()
        .vertex_positions()
        .to_vec()
}

fn max_distance(a: &[Pt2], b: &[Pt2]) -> f64 {
    assert_eq!(
        a.len(),
        b.len(),
        "vertex counts differ: rigid {} vs membrane {}",
        a.len(),
        b.len()
    );
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

#[test]
fn rectangle_markers_identical_to_membrane() {
    // The study's particles at N_H = 75 (Δx = 100 nm): b = 20, h = 5…20, centroid 0.125 + h/2 above the wall.
    for (h, ds) in [(5.0, 1.0), (10.0, 1.0), (15.0, 0.5), (20.0, 0.7)] {
        let c = Pt2::new(125.0, 0.125 + 0.5 * h);
        let rigid = rigid_vertices(Shape2::rectangle(20.0, h).unwrap(), c, ds);
        let soft = membrane::shapes::rectangle(c, 20.0, h, ds).unwrap();
        let e = max_distance(&rigid, &soft);
        assert!(
            e < 1e-12,
            "rectangle 20×{h} at ds {ds}: rigid and membrane vertices differ by {e}"
        );
    }
}

#[test]
fn circle_and_ellipse_markers_identical_to_membrane() {
    let c = Pt2::new(37.5, 40.0);
    for (r, ds) in [(35.0, 1.0), (5.0, 0.5), (2.5, 1.0)] {
        let rigid = rigid_vertices(Shape2::disk(r).unwrap(), c, ds);
        let soft = membrane::shapes::circle(c, r, ds).unwrap();
        let e = max_distance(&rigid, &soft);
        assert!(
            e < 1e-12,
            "disk R = {r} at ds {ds}: rigid and membrane vertices differ by {e}"
        );
    }
    let rigid = rigid_vertices(Shape2::ellipse(6.0, 2.0).unwrap(), c, 0.5);
    let soft = membrane::shapes::ellipse(c, 6.0, 2.0, 0.5).unwrap();
    let e = max_distance(&rigid, &soft);
    assert!(
        e < 1e-10,
        "ellipse 6×2 at ds 0.5: rigid and membrane vertices differ by {e}"
    );
}
