//! Load accumulation and its lifetime: `integrate()` clears the accumulators (a documented contract of `RigidBody2::integrate`), symmetric
//! loads give no torque, marker velocities are v + ω × r, and bad loads are typed errors that change nothing.

use proptest::prelude::*;
use rigid_body::{
    BodyKind, Integrator, InternalFluid, InternalMomentumRate, LoadExtrapolation, Pt2, RigidBody2,
    RigidBodyError, Shape2, Trajectory, Vec2,
};

fn body(shape: Shape2) -> RigidBody2 {
    RigidBody2::builder(shape)
        .density(1.1)
        .centroid(Pt2::new(40.0, 12.0))
        .angle(0.4)
        .velocity(Vec2::new(0.01, -0.002))
        .omega(0.003)
        .spacing(0.7)
        .build()
        .unwrap()
}

fn shapes() -> Vec<Shape2> {
    vec![
        Shape2::disk(5.0).unwrap(),
        Shape2::ellipse(6.0, 2.5).unwrap(),
        Shape2::rectangle(20.0, 5.0).unwrap(),
    ]
}

#[test]
fn integrate_clears_the_accumulators_for_every_kind() {
    let kinds = [
        BodyKind::Free,
        BodyKind::Fixed,
        BodyKind::Prescribed(Trajectory::Steady {
            velocity: Vec2::new(0.1, 0.0),
            omega: 0.0,
        }),
    ];
    for kind in kinds {
        let mut b = RigidBody2::builder(Shape2::disk(3.0).unwrap())
            .kind(kind)
            .build()
            .unwrap();
        b.add_force(Vec2::new(1.0, 2.0)).unwrap();
        b.add_torque(0.5).unwrap();
        assert_eq!(b.force(), Vec2::new(1.0, 2.0));
        let rep = b.integrate(1.0).unwrap();
        assert_eq!(
            (rep.force, rep.torque),
            (Vec2::new(1.0, 2.0), 0.5),
            "{kind:?}: report keeps the consumed load"
        );
        assert_eq!(
            b.force(),
            Vec2::zeros(),
            "{kind:?}: force not cleared by integrate()"
        );
        assert_eq!(
            b.torque(),
            0.0,
            "{kind:?}: torque not cleared by integrate()"
        );
        assert_eq!(b.last_report(), Some(rep));
    }
    // A free body with no new load after a loaded step does not accelerate again (Euler: v stays v¹).
    let mut b = RigidBody2::builder(Shape2::disk(3.0).unwrap())
        .integrator(Integrator::SymplecticEuler)
        .build()
        .unwrap();
    b.add_force(Vec2::new(b.mass(), 0.0)).unwrap();
    b.integrate(1.0).unwrap();
    let v1 = b.velocity();
    b.integrate(1.0).unwrap();
    assert_eq!(b.velocity(), v1, "second step used a stale load");
    assert!((v1.x - 1.0).abs() < 1e-15, "v = F/m Δt = 1, got {}", v1.x);
}

#[test]
fn marker_forces_sum_to_force_and_torque_about_centroid() {
    for s in shapes() {
        let mut b = body(s);
        let c = b.centroid();
        let n = b.markers().len();
        let f: Vec<Vec2> = (0..n)
            .map(|l| Vec2::new((l as f64).sin(), (0.3 * l as f64).cos()))
            .collect();
        let (mut fe, mut me) = (Vec2::zeros(), 0.0);
        for (x, fl) in b.marker_positions().iter().zip(&f) {
            fe += fl;
            me += (x.x - c.x) * fl.y - (x.y - c.y) * fl.x;
        }
        b.accumulate_marker_forces(&f).unwrap();
        b.accumulate_marker_forces(&f).unwrap(); // accumulates, never overwrites
        assert!((b.force() - 2.0 * fe).norm() < 1e-12 * fe.norm().max(1.0));
        assert!((b.torque() - 2.0 * me).abs() < 1e-10 * me.abs().max(1.0));
        // vertex forces use vertex positions
        b.clear_loads();
        let fv = vec![Vec2::new(0.0, 1.0); n];
        b.accumulate_vertex_forces(&fv).unwrap();
        let mv: f64 = b.vertex_positions().iter().map(|x| x.x - c.x).sum();
        assert!(
            (b.torque() - mv).abs() < 1e-9,
            "vertex torque {} vs Σ(x−c)×f {mv}",
            b.torque()
        );
    }
}

#[test]
fn symmetric_loads_give_no_torque() {
    for s in shapes() {
        let name = s.name();
        let mut b = body(s);
        // Uniform pressure on the outer surface: −p n_l ds_l (no net force on a closed chain, no torque).
        let p = 0.37;
        let f: Vec<Vec2> = b
            .marker_normals()
            .iter()
            .zip(b.marker_weights())
            .map(|(n, ds)| -p * n * *ds)
            .collect();
        b.accumulate_marker_forces(&f).unwrap();
        assert!(
            b.force().norm() < 1e-12,
            "{name}: uniform pressure net force {}",
            b.force().norm()
        );
        assert!(
            b.torque().abs() < 1e-11,
            "{name}: uniform pressure torque {}",
            b.torque()
        );
        // A uniform force density on a centrally symmetric chain: F = N f, M = 0.
        b.clear_loads();
        let g = vec![Vec2::new(0.2, -0.5); b.markers().len()];
        b.accumulate_marker_forces(&g).unwrap();
        assert!(
            b.torque().abs() < 1e-10,
            "{name}: uniform marker force gave torque {}",
            b.torque()
        );
        // Tangential traction τ t_l ds_l gives exactly M = τ Σ r_l × (x_{l+1} − x_l) = 2 τ A_chain.
        b.clear_loads();
        let tau = 0.01;
        let fv: Vec<Vec2> = b
            .marker_normals()
            .iter()
            .zip(b.marker_weights())
            .map(|(n, ds)| tau * Vec2::new(-n.y, n.x) * *ds)
            .collect();
        b.accumulate_marker_forces(&fv).unwrap();
        let bv = b.markers().body_vertices();
        let a2: f64 = (0..bv.len())
            .map(|k| bv[k].perp(&bv[(k + 1) % bv.len()]))
            .sum();
        assert!(
            (b.torque() - tau * a2).abs() < 1e-12 * a2,
            "{name}: shear couple {} vs 2τA = {}",
            b.torque(),
            tau * a2
        );
    }
}

#[test]
fn bad_loads_are_typed_errors_and_change_nothing() {
    let mut b = body(Shape2::disk(2.0).unwrap());
    b.add_force(Vec2::new(1.0, 0.0)).unwrap();
    let n = b.markers().len();
    let mut f = vec![Vec2::new(0.1, 0.1); n];
    f[3].y = f64::NAN;
    assert!(matches!(
        b.accumulate_marker_forces(&f),
        Err(RigidBodyError::NonFiniteLoad {
            what: "marker force",
            index: Some(3),
            ..
        })
    ));
    assert!(matches!(
        b.accumulate_marker_forces(&f[..n - 1]),
        Err(RigidBodyError::LengthMismatch { expected, found, .. }) if expected == n && found == n - 1
    ));
    assert!(matches!(
        b.add_torque(f64::INFINITY),
        Err(RigidBodyError::NonFiniteLoad { what: "torque", .. })
    ));
    assert!(matches!(
        b.add_force(Vec2::new(f64::NAN, 0.0)),
        Err(RigidBodyError::NonFiniteLoad { what: "force", .. })
    ));
    // Overflowing sum of finite forces is caught too.
    let big = vec![Vec2::new(f64::MAX, 0.0); n];
    assert!(matches!(
        b.accumulate_marker_forces(&big),
        Err(RigidBodyError::NonFiniteLoad { .. })
    ));
    assert_eq!(
        b.force(),
        Vec2::new(1.0, 0.0),
        "a rejected load modified the accumulator"
    );
    assert_eq!(b.torque(), 0.0);
    // Invalid dt: nothing happens.
    let snapshot = b.clone();
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            b.integrate(dt),
            Err(RigidBodyError::InvalidParameter { name: "dt", .. })
        ));
    }
    assert_eq!(b, snapshot);
    // An update that overflows is rejected without committing.
    b.clear_loads();
    b.add_force(Vec2::new(f64::MAX, 0.0)).unwrap();
    let snapshot = b.clone();
    assert!(matches!(
        b.integrate(1e300),
        Err(RigidBodyError::NonFiniteState { .. })
    ));
    assert_eq!(b, snapshot, "failed integrate changed the body");
}

#[test]
fn fixed_body_never_moves() {
    let mut b = RigidBody2::builder(Shape2::rectangle(2.0, 1.0).unwrap())
        .centroid(Pt2::new(5.0, 1.0))
        .velocity(Vec2::new(1.0, 1.0))
        .omega(1.0)
        .kind(BodyKind::Fixed)
        .build()
        .unwrap();
    assert_eq!(
        (b.velocity(), b.omega()),
        (Vec2::zeros(), 0.0),
        "fixed body got an initial velocity"
    );
    let x0 = b.marker_positions().to_vec();
    for _ in 0..100 {
        b.add_force(Vec2::new(3.0, -7.0)).unwrap();
        b.add_torque(2.0).unwrap();
        b.integrate(1.0).unwrap();
    }
    assert_eq!(b.centroid(), Pt2::new(5.0, 1.0));
    assert_eq!(b.angle(), 0.0);
    assert_eq!(b.marker_positions(), &x0[..]);
    assert!(b.marker_velocities().iter().all(|u| *u == Vec2::zeros()));
    b.set_state(Pt2::new(6.0, 1.0), 0.0, Vec2::new(1.0, 0.0), 1.0)
        .unwrap();
    assert_eq!(
        (b.velocity(), b.omega()),
        (Vec2::zeros(), 0.0),
        "set_state gave a fixed body a velocity"
    );
}

#[test]
fn prescribed_motion_follows_the_trajectory() {
    let (amp, th_amp, w) = (Vec2::new(0.5, 0.2), 0.1, 0.3);
    let mut b = RigidBody2::builder(Shape2::disk(3.0).unwrap())
        .centroid(Pt2::new(10.0, 10.0))
        .angle(0.2)
        .kind(BodyKind::Prescribed(Trajectory::Harmonic {
            amplitude: amp,
            angle_amplitude: th_amp,
            angular_frequency: w,
        }))
        .build()
        .unwrap();
    assert!(
        (b.velocity() - amp * w).norm() < 1e-15,
        "initial prescribed velocity"
    );
    for _ in 0..37 {
        b.add_force(Vec2::new(100.0, 0.0)).unwrap(); // ignored
        b.integrate(0.5).unwrap();
    }
    let t = 18.5;
    let (s, c) = (w * t).sin_cos();
    assert!((b.centroid() - (Pt2::new(10.0, 10.0) + amp * s)).norm() < 1e-12);
    assert!((b.angle() - (0.2 + th_amp * s)).abs() < 1e-14);
    assert!((b.velocity() - amp * w * c).norm() < 1e-14);
    assert!((b.omega() - th_amp * w * c).abs() < 1e-14);
}

#[test]
fn marker_velocity_is_time_derivative_of_marker_position() {
    // Central difference of the positions of a prescribed body against the stored v + ω × r (independent route).
    let tr = Trajectory::Steady {
        velocity: Vec2::new(0.3, -0.2),
        omega: 0.05,
    };
    let mut b = RigidBody2::builder(Shape2::ellipse(4.0, 2.0).unwrap())
        .centroid(Pt2::new(1.0, 2.0))
        .angle(0.7)
        .kind(BodyKind::Prescribed(tr))
        .build()
        .unwrap();
    let h = 1e-4;
    b.integrate(1.0).unwrap();
    let x_minus = b.marker_positions().to_vec();
    b.integrate(h).unwrap();
    let u = b.marker_velocities().to_vec();
    b.integrate(h).unwrap();
    let x_plus = b.marker_positions();
    let err = x_plus
        .iter()
        .zip(&x_minus)
        .zip(&u)
        .map(|((p, m), u)| ((p - m) / (2.0 * h) - u).norm())
        .fold(0.0, f64::max);
    assert!(
        err < 1e-8,
        "marker velocity differs from d/dt of marker position by {err} (central difference, O(h²))"
    );
}

proptest! {
    #[test]
    fn marker_velocities_equal_v_plus_omega_cross_r(
        cx in -100.0..100.0f64, cy in -100.0..100.0f64, th in -10.0..10.0f64,
        vx in -1.0..1.0f64, vy in -1.0..1.0f64, w in -1.0..1.0f64, which in 0usize..3,
    ) {
        let mut b = body(shapes().swap_remove(which));
        b.set_state(Pt2::new(cx, cy), th, Vec2::new(vx, vy), w).unwrap();
        let c = b.centroid();
        for (x, u) in b.marker_positions().iter().zip(b.marker_velocities()) {
            let r = x - c;
            let expect = Vec2::new(vx - w * r.y, vy + w * r.x);
            prop_assert!((u - expect).norm() < 1e-12, "u {u:?} vs v + ω×r {expect:?}");
        }
        // rigid: marker distances from the centroid are those of the body frame
        for (x, r0) in b.marker_positions().iter().zip(b.markers().body_markers()) {
            prop_assert!(((x - c).norm() - r0.norm()).abs() < 1e-11);
        }
        // symmetric shapes: a force field uniform over the markers gives no torque at any pose
        let g = vec![Vec2::new(vx, vy); b.markers().len()];
        b.clear_loads();
        b.accumulate_marker_forces(&g).unwrap();
        prop_assert!(b.torque().abs() < 1e-9, "torque {}", b.torque());
    }
}

#[test]
fn rigid_body_approximation_subtracts_internal_fluid_mass() {
    let shape = Shape2::disk(4.0).unwrap();
    let b = RigidBody2::builder(shape.clone())
        .density(1.1)
        .internal_fluid(InternalFluid::RigidBodyApproximation { fluid_density: 1.0 })
        .integrator(Integrator::SymplecticEuler)
        .build()
        .unwrap();
    let factor = 1.0 - 1.0 / 1.1;
    assert!((b.effective_mass() - b.mass() * factor).abs() < 1e-12 * b.mass());
    assert!((b.effective_inertia() - b.inertia() * factor).abs() < 1e-12 * b.inertia());
    let mut b = b;
    b.add_force(Vec2::new(1.0, 0.0)).unwrap();
    b.integrate(1.0).unwrap();
    assert!(
        (b.velocity().x - 1.0 / (b.mass() * factor)).abs() < 1e-12,
        "a = F/(m(1 − ρ_f/ρ_p))"
    );
    // Neutrally buoyant: singular, rejected with the effective mass named.
    let e = RigidBody2::builder(shape)
        .density(1.0)
        .internal_fluid(InternalFluid::RigidBodyApproximation { fluid_density: 1.0 })
        .build()
        .unwrap_err();
    assert!(
        matches!(e, RigidBodyError::NonPositiveMass { what, value } if what.starts_with("effective") && value == 0.0),
        "{e}"
    );
}

#[test]
fn internal_momentum_rate_is_a_backward_difference() {
    let mut r = InternalMomentumRate::new();
    assert_eq!(
        r.update(Vec2::new(1.0, 2.0), 3.0, 0.5).unwrap(),
        (Vec2::zeros(), 0.0)
    );
    let (dp, dl) = r.update(Vec2::new(2.0, 1.0), 4.0, 0.5).unwrap();
    assert_eq!((dp, dl), (Vec2::new(2.0, -2.0), 2.0));
    assert!(r.update(Vec2::new(f64::NAN, 0.0), 0.0, 1.0).is_err());
    assert!(r.update(Vec2::zeros(), 0.0, 0.0).is_err());
    let _ = LoadExtrapolation::Linear;
}

#[cfg(feature = "serde")]
#[test]
fn checkpoint_round_trip_continues_identically() {
    let mut a = body(Shape2::rectangle(20.0, 5.0).unwrap());
    for _ in 0..3 {
        a.add_force(Vec2::new(1e-3, 2e-4)).unwrap();
        a.add_torque(1e-3).unwrap();
        a.integrate(1.0).unwrap();
    }
    a.add_force(Vec2::new(5e-4, 0.0)).unwrap(); // pending load is part of the state
    let json = serde_json::to_string(&a).unwrap();
    let mut b: RigidBody2 = serde_json::from_str(&json).unwrap();
    assert_eq!(a, b, "round trip changed the body");
    for _ in 0..5 {
        for x in [&mut a, &mut b] {
            x.add_torque(-2e-3).unwrap();
            x.integrate(1.0).unwrap();
        }
    }
    assert_eq!(a, b, "restored body diverged (history not checkpointed?)");
}
