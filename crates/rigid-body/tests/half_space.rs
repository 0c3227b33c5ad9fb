//! The half-space contact constraint `RigidBody2::constrain_to_half_space`: a frictionless, perfectly inelastic
//! plane. References: a block on a frictionless incline slides with `s(t) = ½ g sin α t²` along the plane and
//! stays on it (elementary mechanics); a body clear of the plane is not touched.

use rigid_body::{BodyKind, Pt2, RigidBody2, RigidBodyError, Shape2, Vec2};

/// A 2 × 1 block, base parallel to a plane through the origin inclined by `alpha`, its base `gap` above it.
fn block_on_incline(alpha: f64, gap: f64) -> (RigidBody2, Vec2) {
    let n = Vec2::new(-alpha.sin(), alpha.cos());
    let c = Pt2::origin() + n * (gap + 0.5);
    let b = RigidBody2::builder(Shape2::rectangle(2.0, 1.0).unwrap())
        .density(1.1)
        .centroid(c)
        .angle(alpha)
        .spacing(0.25)
        .build()
        .unwrap();
    (b, n)
}

fn lowest(b: &RigidBody2, n: Vec2) -> f64 {
    b.vertex_positions()
        .iter()
        .map(|v| v.coords.dot(&n))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_block_on_a_frictionless_incline_slides_with_g_sin_alpha_and_stays_on_the_plane() {
    let (alpha, gap, g, dt, steps) = (0.3_f64, 0.025, 1e-3, 1.0, 2000);
    let (mut b, n) = block_on_incline(alpha, gap);
    let t_hat = Vec2::new(alpha.cos(), alpha.sin());
    let (c0, m) = (b.centroid(), b.mass());
    let mut contacts = 0;
    for _ in 0..steps {
        b.add_force(Vec2::new(0.0, -g * m)).unwrap();
        b.integrate(dt).unwrap();
        if b.constrain_to_half_space(Pt2::origin(), n, gap)
            .unwrap()
            .is_some()
        {
            contacts += 1;
        }
        let low = lowest(&b, n);
        assert!(
            (low - gap).abs() < 1e-9,
            "the block's base stays on the plane at the gap {gap}: lowest vertex at {low} (tolerance 1e-9)"
        );
    }
    assert_eq!(contacts, steps, "gravity presses the block on every step");
    let t = dt * steps as f64;
    let s = (b.centroid() - c0).dot(&t_hat);
    let s_exact = -0.5 * g * alpha.sin() * t * t;
    assert!(
        (s / s_exact - 1.0).abs() < 2e-3,
        "distance slid along the incline {s} against ½ g sin α t² = {s_exact} (BDF2 with its BDF1 start-up; \
         tolerance 0.2 %)"
    );
    let v_t = b.velocity().dot(&t_hat);
    let v_exact = -g * alpha.sin() * t;
    assert!(
        (v_t / v_exact - 1.0).abs() < 2e-3,
        "speed along the incline {v_t} against g sin α t = {v_exact} (tolerance 0.2 %)"
    );
    assert!(
        b.velocity().dot(&n).abs() < 1e-12,
        "inelastic: no normal velocity left ({})",
        b.velocity().dot(&n)
    );
    assert!(
        (b.angle() - alpha).abs() < 1e-15 && b.omega() == 0.0,
        "a centred load and a frictionless plane apply no torque: angle {} (was {alpha}), ω {}",
        b.angle(),
        b.omega()
    );
}

#[test]
fn a_falling_body_lands_without_bouncing_and_keeps_its_tangential_velocity() {
    let gap = 0.05;
    let u = 0.01;
    let mut b = RigidBody2::builder(Shape2::disk(1.0).unwrap())
        .density(1.1)
        .centroid(Pt2::new(0.0, 3.0))
        .velocity(Vec2::new(u, -0.02))
        .spacing(0.2)
        .build()
        .unwrap();
    let n = Vec2::new(0.0, 1.0);
    let mut first = None;
    for k in 0..400 {
        b.integrate(1.0).unwrap();
        if let Some(c) = b.constrain_to_half_space(Pt2::origin(), n, gap).unwrap()
            && first.is_none()
        {
            first = Some((k, c));
        }
        assert!(
            lowest(&b, n) >= gap - 1e-12,
            "step {k}: lowest vertex {} below the gap {gap}",
            lowest(&b, n)
        );
    }
    let (k, c) = first.expect("the body reaches the plane");
    assert!(
        (c.removed_normal_speed - 0.02).abs() < 1e-12 && c.depth > 0.0 && c.depth <= 0.02 + 1e-12,
        "landing at step {k}: the approach speed 0.02 is removed ({}), the overshoot is at most one step of it ({})",
        c.removed_normal_speed,
        c.depth
    );
    let y_rest = b.centroid().y;
    for _ in 0..200 {
        b.integrate(1.0).unwrap();
        let c = b.constrain_to_half_space(Pt2::origin(), n, gap).unwrap();
        assert!(
            c.is_none_or(|c| c.depth < 1e-14),
            "an unloaded body at rest on the plane does not move into it again (no BDF2 velocity left from the \
             landing): {c:?}"
        );
    }
    assert!(
        (b.centroid().y - y_rest).abs() < 1e-14 && b.velocity().y.abs() < 1e-14,
        "no bounce: y {} → {}, v_y {}",
        y_rest,
        b.centroid().y,
        b.velocity().y
    );
    assert!(
        (b.velocity().x - u).abs() < 1e-15,
        "frictionless: the tangential velocity {u} is kept ({})",
        b.velocity().x
    );
}

#[test]
fn a_corner_contact_lifts_the_body_by_the_depth_without_turning_it() {
    let mut b = RigidBody2::builder(Shape2::rectangle(2.0, 1.0).unwrap())
        .centroid(Pt2::new(0.0, 0.3))
        .angle(0.4)
        .spacing(0.25)
        .build()
        .unwrap();
    let n = Vec2::new(0.0, 1.0);
    let before = lowest(&b, n);
    let c = b
        .constrain_to_half_space(Pt2::origin(), n, 0.1)
        .unwrap()
        .expect("the lower corner is below the gap");
    assert!(
        (c.depth - (0.1 - before)).abs() < 1e-12 && (lowest(&b, n) - 0.1).abs() < 1e-12,
        "depth {} = g_min − lowest = {}; lowest vertex now {}",
        c.depth,
        0.1 - before,
        lowest(&b, n)
    );
    assert_eq!(b.angle(), 0.4, "the translation keeps the angle");
}

#[test]
fn a_body_clear_of_the_gap_and_a_fixed_body_are_left_untouched() {
    let mut b = RigidBody2::builder(Shape2::disk(1.0).unwrap())
        .centroid(Pt2::new(0.0, 1.2))
        .velocity(Vec2::new(0.0, -0.1))
        .build()
        .unwrap();
    let before = b.clone();
    assert_eq!(
        b.constrain_to_half_space(Pt2::origin(), Vec2::new(0.0, 1.0), 0.1)
            .unwrap(),
        None
    );
    assert_eq!(b, before, "clear of the gap: state bitwise unchanged");
    let mut f = RigidBody2::builder(Shape2::disk(1.0).unwrap())
        .centroid(Pt2::new(0.0, 0.5))
        .kind(BodyKind::Fixed)
        .build()
        .unwrap();
    let before = f.clone();
    assert_eq!(
        f.constrain_to_half_space(Pt2::origin(), Vec2::new(0.0, 1.0), 0.1)
            .unwrap(),
        None,
        "a fixed body is not moved even when it overlaps the half-space"
    );
    assert_eq!(f, before);
}

#[test]
fn bad_planes_are_refused_naming_the_parameter_and_leave_the_body_unchanged() {
    let mut b = RigidBody2::builder(Shape2::disk(1.0).unwrap())
        .centroid(Pt2::new(0.0, 0.5))
        .build()
        .unwrap();
    let before = b.clone();
    let cases = [
        (Pt2::new(f64::NAN, 0.0), Vec2::new(0.0, 1.0), 0.1, "point.x"),
        (Pt2::origin(), Vec2::new(0.0, 2.0), 0.1, "normal"),
        (Pt2::origin(), Vec2::new(0.0, 1.0), -0.1, "min_gap"),
        (Pt2::origin(), Vec2::new(0.0, 1.0), f64::INFINITY, "min_gap"),
    ];
    for (p, n, g, name) in cases {
        match b.constrain_to_half_space(p, n, g) {
            Err(RigidBodyError::InvalidParameter { name: got, .. }) => {
                assert_eq!(got, name, "the error names `{name}`");
            }
            other => panic!("plane ({p:?}, {n:?}, {g}) accepted: {other:?}"),
        }
        assert_eq!(b, before, "a refused plane leaves the body unchanged");
    }
}
