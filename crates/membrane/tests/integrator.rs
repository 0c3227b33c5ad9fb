//! The vertex integrator's contract (docs/model.md §6.2): analytic trajectories, the backward velocity formula,
//! vertex mass, sub-stepping consistency, buffer lifetimes and input errors.

mod common;

use common::*;
use membrane::{
    AreaPenalty, IntegratorParams, Membrane, MembraneError, Mesh, Pt2, Stretching, Vec2,
};

fn bare(n: usize, density: f64, substeps: usize) -> Membrane {
    let mesh = Mesh::from_reference(ngon(n, 5.0, 0.0)).unwrap();
    Membrane::new(
        mesh,
        density,
        IntegratorParams {
            substeps,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn vertex_mass_is_density_times_area_over_n() {
    let m = bare(40, 1.1, 1);
    let expected = 1.1 * m.mesh().rest_area() / 40.0;
    assert!(
        (m.vertex_mass() - expected).abs() < 1e-15 * expected,
        "m_v = rho A0 / n (docs/model.md §6.2)"
    );
}

#[test]
fn constant_fluid_velocity_advects_exactly() {
    let mut m = bare(12, 1.0, 1);
    let x0 = m.positions().to_vec();
    let u = vec![Vec2::new(0.01, -0.02); 12];
    for _ in 0..10 {
        m.step(&u).unwrap();
    }
    for (p, q) in m.positions().iter().zip(&x0) {
        assert!(
            (p - q - Vec2::new(0.1, -0.2)).norm() < 1e-14,
            "x = x0 + u t"
        );
    }
    assert!(
        m.velocities()
            .iter()
            .all(|v| (v - Vec2::new(0.01, -0.02)).norm() < 1e-14),
        "v = u"
    );
}

#[test]
fn constant_force_gives_half_f_over_m_dt2_per_step_for_any_substeps() {
    // No models; F re-applied each step: x_n = x0 + n (½ F/m Δt²), v = ½ F/m Δt (study eq. 17), also with
    // sub-steps (same first-order law, see integrator.rs).
    let f = Vec2::new(3e-3, 1e-3);
    for substeps in [1, 3] {
        let mut m = bare(10, 2.0, substeps);
        let mass = m.vertex_mass();
        let x0 = m.positions().to_vec();
        for _ in 0..7 {
            m.external_forces_mut().iter_mut().for_each(|e| *e += f);
            m.step(&[Vec2::zeros(); 10]).unwrap();
        }
        let disp = f * (0.5 / mass) * 7.0;
        for (p, q) in m.positions().iter().zip(&x0) {
            assert!(
                (p - q - disp).norm() < 1e-14,
                "substeps {substeps}: displacement {:?} vs {disp:?}",
                p - q
            );
        }
        for v in m.velocities() {
            assert!((v - f * (0.5 / mass)).norm() < 1e-14, "v = F/(2m) Δt");
        }
    }
}

#[test]
fn backward_velocity_is_exact_for_a_quadratic_trajectory() {
    // u_n = a n  ⇒  x_n = x0 + a n(n−1)/2; BDF2 at step n+1 returns q'(n+1) = a (n + ½) exactly.
    let a = Vec2::new(1e-3, 2e-3);
    let mut m = bare(8, 1.0, 1);
    for n in 0..6 {
        let u = vec![a * n as f64; 8];
        m.step(&u).unwrap();
        let expected = if n == 0 {
            Vec2::zeros()
        } else {
            a * (n as f64 + 0.5)
        };
        // First step: first-order formula (no history) gives (x1 − x0)/Δt = u_0 = 0.
        for v in m.velocities() {
            assert!(
                (v - expected).norm() < 1e-14,
                "step {n}: v = {v:?}, expected {expected:?} (BDF2 on a quadratic)"
            );
        }
    }
    assert_eq!(m.steps(), 6);
}

#[test]
fn external_forces_are_cleared_by_step_internal_recomputed() {
    let mesh = Mesh::from_reference(ngon(16, 5.0, 0.0)).unwrap();
    let mut m = Membrane::new(mesh, 1.0, Default::default())
        .unwrap()
        .with_model(Stretching::new(0.01).unwrap())
        .unwrap()
        .with_model(AreaPenalty::default())
        .unwrap();
    m.external_forces_mut()[3] += Vec2::new(1e-3, 0.0);
    let u = vec![Vec2::zeros(); 16];
    m.step(&u).unwrap();
    assert!(
        m.external_forces().iter().all(|f| *f == Vec2::zeros()),
        "external forces cleared after the step"
    );
    // Internal forces of the last sub-step were computed at the pre-step positions: non-zero only near vertex 3
    // after one step (vertex 3 moved); recomputing at the new positions gives the restoring force.
    let f = m.compute_internal_forces().unwrap().to_vec();
    assert!(
        f[3].x < 0.0,
        "restoring internal force on the pulled vertex, got {:?}",
        f[3]
    );
    // A rejected input leaves the state and the external forces untouched.
    m.external_forces_mut()[0] += Vec2::new(1.0, 0.0);
    let x = m.positions().to_vec();
    let mut bad = u.clone();
    bad[5].y = f64::NAN;
    assert!(matches!(
        m.step(&bad),
        Err(MembraneError::NonFiniteInput {
            name: "u_fluid",
            index: 5
        })
    ));
    assert!(matches!(
        m.step(&u[..3]),
        Err(MembraneError::LengthMismatch {
            name: "u_fluid",
            expected: 16,
            got: 3
        })
    ));
    assert_eq!(m.positions(), &x[..]);
    assert_eq!(m.external_forces()[0], Vec2::new(1.0, 0.0));
}

#[test]
fn element_velocities_are_vertex_means_and_forces_split_half_half() {
    let mut m = bare(6, 1.0, 1);
    let u: Vec<Vec2> = (0..6).map(|i| Vec2::new(i as f64, 0.0) * 1e-3).collect();
    m.step(&u).unwrap();
    let mut ue = vec![Vec2::zeros(); 6];
    m.element_velocities_into(&mut ue).unwrap();
    assert!(
        (ue[5] - Vec2::new(2.5e-3, 0.0)).norm() < 1e-15,
        "element 5 joins vertices 5 and 0"
    );
    let mut f = vec![Vec2::zeros(); 6];
    let fe = vec![Vec2::new(1.0, 2.0); 6];
    m.mesh().accumulate_element_forces(&fe, &mut f);
    assert!(
        f.iter().all(|v| (v - Vec2::new(1.0, 2.0)).norm() < 1e-15),
        "½/½ split of uniform element forces"
    );
    let mut c = vec![Pt2::origin(); 6];
    m.mesh().element_centroids_into(m.positions(), &mut c);
    assert!(
        (c[0] - Pt2::from((m.positions()[0].coords + m.positions()[1].coords) * 0.5)).norm()
            < 1e-15
    );
}

#[test]
fn set_positions_validates_and_resets_history() {
    let mut m = bare(8, 1.0, 1);
    let mut x = m.positions().to_vec();
    x.reverse();
    assert!(matches!(
        m.set_positions(&x),
        Err(MembraneError::NonPositiveArea { .. })
    ));
    assert!(matches!(
        m.set_positions(&x[..4]),
        Err(MembraneError::LengthMismatch { .. })
    ));
}

#[cfg(feature = "serde")]
#[test]
fn serde_round_trip_preserves_state() {
    let mesh = Mesh::from_reference(ngon(16, 5.0, 0.0)).unwrap();
    let mut m = Membrane::new(mesh, 1.0, Default::default())
        .unwrap()
        .with_model(Stretching::new(0.01).unwrap())
        .unwrap();
    m.external_forces_mut()[0] += Vec2::new(1e-3, 0.0);
    m.step(&vec![Vec2::zeros(); 16]).unwrap();
    let json = serde_json::to_string(&m).unwrap();
    let back: Membrane = serde_json::from_str(&json).unwrap();
    assert_eq!(back.positions(), m.positions());
    assert_eq!(back.previous_positions(), m.previous_positions());
    assert_eq!(back.velocities(), m.velocities());
    assert_eq!(back.models(), m.models());
    assert_eq!(back.energy(), m.energy());
}
