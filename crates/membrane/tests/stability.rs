//! The stability number (integrator.rs) against actual integration: a configuration just beyond the explicit
//! limit is rejected and, integrated anyway, blows up; one just inside is accepted and decays; automatic
//! sub-stepping makes the rejected one stable; a strongly unstable run ends in a typed error, never NaN.
//!
//! Setup: regular 64-gon, radius 10, stretching only, k_s = 0.05. The bound λ = 4 k_s is within ~1% of the
//! largest Hessian eigenvalue of this ring (alternating mode), so S = λΔt²/(4 m_v) = k_s/m_v is sharp here.
//! The density is chosen to set S.

mod common;

use common::*;
use membrane::{
    IntegratorParams, Membrane, MembraneError, Mesh, Pt2, StabilityPolicy, Stretching, Vec2,
};

const N: usize = 64;
const K_S: f64 = 0.05;

fn ring(s_target: f64, policy: StabilityPolicy) -> Result<Membrane, MembraneError> {
    let mesh = Mesh::from_reference(ngon(N, 10.0, 0.0)).unwrap();
    // S = 4 k_s Δt² / (4 m_v) = k_s / m_v, m_v = ρ A₀ / n  ⇒  ρ = k_s n / (S A₀).
    let density = K_S * N as f64 / (s_target * mesh.rest_area());
    let mut m = Membrane::new(
        mesh,
        density,
        IntegratorParams {
            policy,
            ..Default::default()
        },
    )?;
    m.add_model(Stretching::new(K_S).unwrap())?;
    let mut g = Lcg(2024);
    let x: Vec<Pt2> = m
        .positions()
        .iter()
        .map(|p| p + Vec2::new(g.sym(), g.sym()) * 1e-3)
        .collect();
    m.set_positions(&x)?;
    Ok(m)
}

/// Runs `steps` quiescent steps, returns (E0, E_end, largest relative one-step energy increase).
fn run(m: &mut Membrane, steps: usize) -> Result<(f64, f64, f64), MembraneError> {
    let u = vec![Vec2::zeros(); m.len()];
    let e0 = m.energy();
    let mut prev = e0;
    let mut worst_rise: f64 = 0.0;
    for _ in 0..steps {
        m.step(&u)?;
        let e = m.energy();
        worst_rise = worst_rise.max((e - prev) / prev.max(1e-300));
        prev = e;
    }
    Ok((e0, prev, worst_rise))
}

#[test]
fn just_inside_the_limit_is_accepted_and_decays() {
    let mut m = ring(0.95, StabilityPolicy::Reject).expect("S = 0.95 < 1 must be accepted");
    let s = m.stability().stability_number;
    assert!(
        (s - 0.95).abs() < 1e-12,
        "stability number {s} vs 0.95 (k_s/m_v)"
    );
    let (e0, e1, rise) = run(&mut m, 600).unwrap();
    eprintln!("S = 0.95: E {e0:e} -> {e1:e} after 600 steps, worst one-step rise {rise:e}");
    assert!(
        e1 < 0.05 * e0,
        "S = 0.95: energy {e0:e} -> {e1:e} should fall below 5% in 600 steps"
    );
    assert!(
        rise <= 1e-9,
        "S = 0.95: energy must not increase (stable gradient flow), worst rise {rise:e}"
    );
}

#[test]
fn just_beyond_the_limit_is_rejected_and_would_blow_up() {
    let err = ring(1.05, StabilityPolicy::Reject).unwrap_err();
    assert!(
        matches!(err, MembraneError::StabilityLimitExceeded { stability_number, .. } if (stability_number - 1.05).abs() < 1e-12),
        "S = 1.05 must be a typed error, got {err:?}"
    );
    // Integrated anyway: the alternating mode grows by |1 − 2S λ/λ_bound| ≈ 1.09 per step.
    let mut m = ring(1.05, StabilityPolicy::AllowUnstable).unwrap();
    let mut trace = Vec::new();
    for k in 0..8 {
        let (e0, e1, _) = run(&mut m, 25).unwrap();
        if k == 0 {
            trace.push(e0);
        }
        trace.push(e1);
    }
    eprintln!("S = 1.05 (forced): energy every 25 steps {trace:?}");
    let growth = trace[3] / trace[0];
    assert!(
        growth > 1e4,
        "S = 1.05 forced: energy grows by {growth:e} in 75 steps, expected > 1e4 (unstable)"
    );
    // Linear theory: the alternating mode's amplitude factor is 2 S λ_max/λ_bound − 1 with
    // λ_max ≥ 4 k_s cos²(π/n) (Rayleigh quotient of the tangential alternating mode), i.e. ≈ 1.0949 per step.
    let predicted = 2.0 * 1.05 * (std::f64::consts::PI / N as f64).cos().powi(2) - 1.0;
    let measured = (trace[2] / trace[1]).powf(1.0 / 50.0);
    assert!(
        (measured - predicted).abs() < 0.02 * predicted,
        "per-step amplitude growth {measured:.4} vs linear theory {predicted:.4} (±2%)"
    );
    // Beyond ~75 steps the amplitude saturates (edges rotate, the effective stiffness drops): a spurious
    // finite-amplitude period-2 oscillation, which is why the limit must be enforced up front.
}

#[test]
fn auto_substepping_stabilises_the_rejected_configuration() {
    let mut m = ring(1.05, StabilityPolicy::AutoSubstep { max_substeps: 16 }).unwrap();
    assert_eq!(m.stability().substeps, 3, "ceil(1.05 / 0.5) = 3 sub-steps");
    assert!((m.stability().stability_number - 0.35).abs() < 1e-12);
    let (e0, e1, rise) = run(&mut m, 600).unwrap();
    assert!(
        e1 < 0.05 * e0 && rise <= 1e-9,
        "auto sub-stepped: energy {e0:e} -> {e1:e}, worst rise {rise:e}"
    );
    assert!(matches!(
        ring(40.0, StabilityPolicy::AutoSubstep { max_substeps: 16 }),
        Err(MembraneError::TooManySubsteps {
            required: 80,
            max: 16
        })
    ));
}

#[test]
fn a_diverging_run_ends_in_a_typed_error_not_nan() {
    let mut m = ring(3.0, StabilityPolicy::AllowUnstable).unwrap();
    let u = vec![Vec2::zeros(); N];
    let mut outcome = None;
    for step in 0..5000 {
        if let Err(e) = m.step(&u) {
            outcome = Some((step, e));
            break;
        }
    }
    let (step, e) = outcome.expect("S = 3 must diverge within 5000 steps");
    assert!(
        matches!(e, MembraneError::NonFiniteState { .. }),
        "divergence reported as NonFiniteState, got {e:?}"
    );
    assert!(
        m.positions()
            .iter()
            .all(|p| p.x.is_finite() && p.y.is_finite()),
        "state restored to the last finite one"
    );
    eprintln!("S = 3 diverged at step {step}: {e}");
}

#[test]
fn sub_steps_integrate_the_same_law_more_finely() {
    // Same first-order law, finer time integration: after 5 steps the 1- and 4-sub-step trajectories differ by
    // a fraction of the displacement (O(δt) time-discretisation error), and not by zero (the sub-steps act).
    let mut a = ring(0.2, StabilityPolicy::Reject).unwrap();
    let mut b = ring(0.2, StabilityPolicy::Reject).unwrap();
    b.set_integrator(IntegratorParams {
        substeps: 4,
        ..Default::default()
    })
    .unwrap();
    assert_eq!(b.stability().substeps, 4);
    assert!(
        (b.stability().stability_number - 0.05).abs() < 1e-12,
        "S/s = 0.2/4"
    );
    let x0 = a.positions().to_vec();
    let (_, ea, _) = run(&mut a, 5).unwrap();
    let (e0, eb, _) = run(&mut b, 5).unwrap();
    assert!(eb < e0 && ea < e0, "both decay");
    let disp = a
        .positions()
        .iter()
        .zip(&x0)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max);
    let d = a
        .positions()
        .iter()
        .zip(b.positions())
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max);
    eprintln!("1 vs 4 sub-steps: max difference {d:e}, max displacement {disp:e}");
    assert!(
        d > 1e-3 * disp && d < 0.25 * disp,
        "1 vs 4 sub-steps differ by {d:e}, displacement {disp:e}"
    );
}
