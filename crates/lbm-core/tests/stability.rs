//! The accepted τ range (½, 1000] runs stably at its ends for a decaying shear wave at Ma ≈ 0.05.

use lbm_core::{Bgk, Collision, Lattice, NoForce, Solver, Trt, Vec2};

fn shear_wave<C: Collision>(c: C, steps: u64) -> Result<f64, lbm_core::LbmError> {
    let n = 32;
    let u0 = 0.03; // Ma ≈ 0.052
    let mut s = Solver::new(Lattice::periodic(n, n), c, NoForce)?;
    s.set_check_interval(50);
    s.initialize_equilibrium(|_, j| {
        (
            1.0,
            Vec2::new(
                u0 * (2.0 * std::f64::consts::PI * j as f64 / n as f64).sin(),
                0.0,
            ),
        )
    })?;
    s.run(steps)?;
    s.compute_macroscopic();
    Ok(s.velocity().iter().map(|u| u.norm()).fold(0.0, f64::max))
}

#[test]
fn extremes_of_the_tau_range_run_stably() {
    for tau in [0.501, 1000.0] {
        let umax = shear_wave(Bgk::new(tau).unwrap(), 5000)
            .expect("BGK at the edge of the τ range must stay stable");
        assert!(
            umax.is_finite() && umax <= 0.03 * 1.0001,
            "BGK τ={tau}: max |u| = {umax} grew beyond the initial 0.03"
        );
        let umax = shear_wave(Trt::with_tau(tau).unwrap(), 5000)
            .expect("TRT at the edge of the τ range must stay stable");
        assert!(
            umax.is_finite() && umax <= 0.03 * 1.0001,
            "TRT τ={tau}: max |u| = {umax} grew beyond the initial 0.03"
        );
    }
}
