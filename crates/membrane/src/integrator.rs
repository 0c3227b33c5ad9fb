//! The study's explicit vertex integrator: parameters, stability number and sub-stepping.
//!
//! **Update** (docs/model.md §6.2, study eqs. 16–18), per fluid step Δt:
//! x_v(t + Δt) = x_v(t) + u_v Δt + ½ (F_v/m_v) Δt², with u_v the fluid velocity interpolated at the vertex and
//! F_v the total force (internal models + the caller's external forces); then
//! ẋ_v(t + Δt) = [1.5 x_v(t + Δt) − 2 x_v(t) + 0.5 x_v(t − Δt)]/Δt (second-order backward formula; on the first
//! step after (re)initialisation, when x(t − Δt) is unknown, the first-order (x(t + Δt) − x(t))/Δt is used).
//! Vertex mass m_v = ρ_body A₀ / n (A₀ the rest area, unit depth).
//!
//! **Sub-steps** [derived reading]: the update is the forward-Euler step of the first-order law
//! dx/dt = u + μ F with mobility μ = Δt/(2 m_v) (the vertex velocity does not feed back into the position). With
//! s sub-steps of δt = Δt/s per fluid step this crate integrates *the same* law, x ← x + u δt + μ F δt with F
//! re-evaluated every sub-step and μ kept at Δt/(2m_v), so sub-stepping changes stability, not the physics;
//! s = 1 reproduces the study's update exactly. External forces and u are held over the sub-steps.
//!
//! **Stability number**: linearised about the reference state, one sub-step maps a perturbation by
//! (I − μ δt H), H the stiffness (Hessian of the elastic energy). It is stable iff μ δt λ_max(H) < 2, so
//! S = λ Δt δt / (4 m_v) = λ Δt² / (4 m_v s) must stay below 1, with λ = Σ_models λ_model ≥ λ_max(H) (Weyl's
//! inequality; each model's bound from [`crate::ForceModel::stiffness_bound`], e.g. 4 k_s for uniform springs,
//! k_a p_ref |∇A|²/A₀ for the area term). It is computed up front (construction, adding a model, changing the
//! parameters) and a configuration with S ≥ 1 is a typed error, or is sub-stepped automatically under
//! [`StabilityPolicy::AutoSubstep`] (to S ≤ [`AUTO_SUBSTEP_TARGET`]). A run that still diverges (large
//! deformations beyond the linearisation) is stopped with [`crate::MembraneError::NonFiniteState`].

use crate::error::{MembraneError, Result, positive};

/// Stability limit of the stability number S (explicit update stable for S < 1).
pub const STABILITY_LIMIT: f64 = 1.0;

/// Target stability number of automatic sub-stepping (margin of 2 below the limit).
pub const AUTO_SUBSTEP_TARGET: f64 = 0.5;

/// What to do when the stability number is at or beyond the limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum StabilityPolicy {
    /// Return [`MembraneError::StabilityLimitExceeded`] (default).
    #[default]
    Reject,
    /// Raise the sub-steps to reach S ≤ [`AUTO_SUBSTEP_TARGET`], up to `max_substeps`
    /// ([`MembraneError::TooManySubsteps`] beyond).
    AutoSubstep {
        /// Largest number of sub-steps allowed.
        max_substeps: usize,
    },
    /// Accept any S (for experiments and for tests that demonstrate the instability). A diverging run still
    /// ends in [`MembraneError::NonFiniteState`], never in silent NaNs.
    AllowUnstable,
}

/// Parameters of the vertex integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct IntegratorParams {
    /// Fluid time step Δt (lattice units: 1).
    pub dt: f64,
    /// Requested structural sub-steps per fluid step (≥ 1; the policy may raise it).
    pub substeps: usize,
    /// Policy beyond the explicit limit.
    pub policy: StabilityPolicy,
}

impl Default for IntegratorParams {
    /// Δt = 1, one sub-step, [`StabilityPolicy::Reject`].
    fn default() -> Self {
        Self {
            dt: 1.0,
            substeps: 1,
            policy: StabilityPolicy::Reject,
        }
    }
}

/// The stability assessment of a membrane's configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StabilityInfo {
    /// λ = Σ_models stiffness bounds [force/length].
    pub stiffness_bound: f64,
    /// Vertex mass m_v.
    pub vertex_mass: f64,
    /// S with one sub-step, λ Δt²/(4 m_v).
    pub stability_number_single: f64,
    /// Sub-steps that will be used.
    pub substeps: usize,
    /// S with those sub-steps, λ Δt²/(4 m_v s).
    pub stability_number: f64,
}

/// Evaluates the stability number and the sub-steps for stiffness bound `lambda`, vertex mass `mass`.
///
/// # Errors
/// [`MembraneError::NonPositiveParameter`] for Δt or mass, [`MembraneError::InvalidParameter`] for
/// `substeps == 0`, [`MembraneError::StabilityLimitExceeded`] (policy Reject), [`MembraneError::TooManySubsteps`].
pub fn assess_stability(
    lambda: f64,
    mass: f64,
    params: &IntegratorParams,
) -> Result<StabilityInfo> {
    let dt = positive("dt", params.dt)?;
    let mass = positive("vertex_mass", mass)?;
    if params.substeps == 0 {
        return Err(MembraneError::InvalidParameter {
            name: "substeps",
            value: 0.0,
            reason: "at least one sub-step per fluid step",
        });
    }
    if !(lambda.is_finite() && lambda >= 0.0) {
        return Err(MembraneError::InvalidParameter {
            name: "stiffness_bound",
            value: lambda,
            reason: "the models' stiffness bound must be finite and >= 0",
        });
    }
    let s1 = lambda * dt * dt / (4.0 * mass);
    let mut substeps = params.substeps;
    match params.policy {
        StabilityPolicy::Reject => {
            let s = s1 / substeps as f64;
            if s >= STABILITY_LIMIT {
                return Err(MembraneError::StabilityLimitExceeded {
                    stability_number: s,
                    limit: STABILITY_LIMIT,
                    substeps,
                });
            }
        }
        StabilityPolicy::AutoSubstep { max_substeps } => {
            if s1 / substeps as f64 > AUTO_SUBSTEP_TARGET {
                let required = (s1 / AUTO_SUBSTEP_TARGET).ceil();
                if required > max_substeps as f64 {
                    return Err(MembraneError::TooManySubsteps {
                        required: required.min(usize::MAX as f64) as usize,
                        max: max_substeps,
                    });
                }
                substeps = required as usize;
            }
        }
        StabilityPolicy::AllowUnstable => {}
    }
    Ok(StabilityInfo {
        stiffness_bound: lambda,
        vertex_mass: mass,
        stability_number_single: s1,
        substeps,
        stability_number: s1 / substeps as f64,
    })
}

/// What one [`crate::Membrane::step`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Sub-steps taken.
    pub substeps: usize,
    /// Stability number of the step.
    pub stability_number: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stability_number_formula_and_policies() {
        let p = IntegratorParams::default();
        let info = assess_stability(2.0, 1.0, &p).unwrap();
        assert!(
            (info.stability_number - 0.5).abs() < 1e-15,
            "S = λΔt²/(4m) = 0.5"
        );
        assert!(matches!(
            assess_stability(4.0, 1.0, &p),
            Err(MembraneError::StabilityLimitExceeded { .. })
        ));
        let auto = IntegratorParams {
            policy: StabilityPolicy::AutoSubstep { max_substeps: 10 },
            ..p
        };
        let info = assess_stability(9.0, 1.0, &auto).unwrap();
        assert_eq!(
            info.substeps, 5,
            "S1 = 2.25 -> ceil(2.25/0.5) = 5 sub-steps"
        );
        assert!(matches!(
            assess_stability(90.0, 1.0, &auto),
            Err(MembraneError::TooManySubsteps { .. })
        ));
        assert!(assess_stability(1.0, 0.0, &p).is_err());
        assert!(assess_stability(1.0, 1.0, &IntegratorParams { substeps: 0, ..p }).is_err());
    }
}
