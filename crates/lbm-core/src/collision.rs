//! Collision operators: BGK (single relaxation time) and TRT (two relaxation times).
//!
//! Both are types implementing [`Collision`], so the cell loop is monomorphised for the operator
//! chosen (static dispatch, no per-cell branch). Rates are in lattice units (Δt = 1): the even
//! (viscous) moments relax at ω⁺ = 1/τ, giving the kinematic viscosity ν = c_s²(τ − ½) = (τ − ½)/3.

use crate::LbmError;
use crate::d2q9::{PAIRS, Q, equilibrium_parts};

/// Largest relaxation time accepted by [`Bgk::new`] and [`Trt::new`].
///
/// The lattice Boltzmann scheme stays linearly stable up to very large τ, but the error of
/// halfway bounce-back walls grows as τ² for BGK and the Mach-number constraint makes flows at
/// large τ pointless; 1000 is the upper end of the range exercised by the stability tests.
pub const TAU_MAX: f64 = 1000.0;

/// Relaxation rates of the even (viscous) and odd (kinetic) moment groups, in 1/Δt.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Rates {
    /// ω⁺, rate of the moments even in e (density, stress): 1/τ.
    pub even: f64,
    /// ω⁻, rate of the moments odd in e (momentum flux of third order); equals ω⁺ for BGK.
    pub odd: f64,
}

/// A collision operator: relaxes the populations of one node towards equilibrium.
pub trait Collision: Copy + Send + Sync + 'static {
    /// Short name for reports ("BGK", "TRT").
    const NAME: &'static str;
    /// Relax `f` in place towards f^eq(ρ, u): f_i ← f_i − Ω_i(f − f^eq). The forcing source is
    /// added by the caller afterwards.
    fn collide(&self, f: &mut [f64; Q], rho: f64, ux: f64, uy: f64);
    /// The even and odd relaxation rates (used by the forcing scheme).
    fn rates(&self) -> Rates;
    /// Relaxation time τ = 1/ω⁺ of the viscous moments.
    fn tau(&self) -> f64 {
        1.0 / self.rates().even
    }
    /// Kinematic viscosity ν = (τ − ½)/3 in lattice units.
    fn viscosity(&self) -> f64 {
        (self.tau() - 0.5) / 3.0
    }
}

fn check_tau(tau: f64) -> Result<(), LbmError> {
    if tau.is_finite() && tau > 0.5 && tau <= TAU_MAX {
        Ok(())
    } else {
        Err(LbmError::RelaxationTime {
            tau,
            min: 0.5,
            max: TAU_MAX,
        })
    }
}

/// Bhatnagar–Gross–Krook single-relaxation-time collision,
/// f_i ← f_i − (f_i − f_i^eq)/τ (docs/model.md §3.2).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bgk {
    omega: f64,
}

impl Bgk {
    /// BGK with relaxation time τ ∈ (½, [`TAU_MAX`]].
    pub fn new(tau: f64) -> Result<Self, LbmError> {
        check_tau(tau)?;
        Ok(Self { omega: 1.0 / tau })
    }
}

impl Collision for Bgk {
    const NAME: &'static str = "BGK";
    #[inline(always)]
    fn collide(&self, f: &mut [f64; Q], rho: f64, ux: f64, uy: f64) {
        let (even, odd) = equilibrium_parts(rho, ux, uy);
        let w = self.omega;
        f[0] = w.mul_add(even[0] - f[0], f[0]);
        for (k, &(a, b)) in PAIRS.iter().enumerate() {
            f[a] = w.mul_add(even[k + 1] + odd[k] - f[a], f[a]);
            f[b] = w.mul_add(even[k + 1] - odd[k] - f[b], f[b]);
        }
    }
    #[inline(always)]
    fn rates(&self) -> Rates {
        Rates {
            even: self.omega,
            odd: self.omega,
        }
    }
}

/// Two-relaxation-time collision (Ginzburg): the symmetric part f⁺ = (f_i + f_ī)/2 relaxes at
/// ω⁺ = 1/τ, the antisymmetric part f⁻ = (f_i − f_ī)/2 at ω⁻, fixed by the magic parameter
/// Λ = (1/ω⁺ − ½)(1/ω⁻ − ½).
///
/// Λ = 3/16 makes halfway bounce-back walls exact for plane Poiseuille flow at every τ
/// (Ginzburg, Verhaeghe & d'Humières 2008, Commun. Comput. Phys. 3:427); Λ = 1/4 is the most
/// stable choice. Reference for TRT in general: Krüger et al. 2017, *The Lattice Boltzmann
/// Method*, §10.7.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Trt {
    omega_plus: f64,
    omega_minus: f64,
    lambda: f64,
}

impl Trt {
    /// The default magic parameter Λ = 3/16.
    pub const DEFAULT_LAMBDA: f64 = 3.0 / 16.0;

    /// TRT with relaxation time τ ∈ (½, [`TAU_MAX`]] and magic parameter Λ > 0.
    pub fn new(tau: f64, lambda: f64) -> Result<Self, LbmError> {
        check_tau(tau)?;
        if !(lambda.is_finite() && lambda > 0.0) {
            return Err(LbmError::MagicParameter { lambda });
        }
        let tau_minus = lambda / (tau - 0.5) + 0.5;
        Ok(Self {
            omega_plus: 1.0 / tau,
            omega_minus: 1.0 / tau_minus,
            lambda,
        })
    }

    /// TRT with Λ = 3/16.
    pub fn with_tau(tau: f64) -> Result<Self, LbmError> {
        Self::new(tau, Self::DEFAULT_LAMBDA)
    }

    /// The magic parameter Λ.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }
}

impl Collision for Trt {
    const NAME: &'static str = "TRT";
    #[inline(always)]
    fn collide(&self, f: &mut [f64; Q], rho: f64, ux: f64, uy: f64) {
        let (even, odd) = equilibrium_parts(rho, ux, uy);
        let (wp, wm) = (self.omega_plus, self.omega_minus);
        f[0] = wp.mul_add(even[0] - f[0], f[0]);
        for (k, &(a, b)) in PAIRS.iter().enumerate() {
            // Symmetric and antisymmetric non-equilibrium parts of the pair.
            let plus = 0.5 * (f[a] + f[b]) - even[k + 1];
            let minus = 0.5 * (f[a] - f[b]) - odd[k];
            let d_plus = wp * plus;
            let d_minus = wm * minus;
            f[a] -= d_plus + d_minus;
            f[b] -= d_plus - d_minus;
        }
    }
    #[inline(always)]
    fn rates(&self) -> Rates {
        Rates {
            even: self.omega_plus,
            odd: self.omega_minus,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trt_with_equal_rates_is_bgk() {
        // Λ = (τ − ½)² gives τ⁻ = τ, i.e. BGK.
        let tau = 0.8;
        let trt = Trt::new(tau, (tau - 0.5) * (tau - 0.5)).unwrap();
        assert!((trt.rates().odd - 1.0 / tau).abs() < 1e-14);
        let bgk = Bgk::new(tau).unwrap();
        let mut f1 = [0.1, 0.12, 0.09, 0.11, 0.1, 0.03, 0.025, 0.028, 0.031];
        let mut f2 = f1;
        bgk.collide(&mut f1, 1.02, 0.01, -0.02);
        trt.collide(&mut f2, 1.02, 0.01, -0.02);
        for i in 0..Q {
            assert!((f1[i] - f2[i]).abs() < 1e-15, "direction {i}");
        }
    }

    #[test]
    fn tau_limits_are_refused() {
        for tau in [0.5, 0.3, f64::NAN, f64::INFINITY, TAU_MAX * 1.01] {
            assert!(
                matches!(Bgk::new(tau), Err(LbmError::RelaxationTime { .. })),
                "tau {tau}"
            );
        }
        assert!(Bgk::new(0.501).is_ok() && Bgk::new(TAU_MAX).is_ok());
        assert!(matches!(
            Trt::new(1.0, 0.0),
            Err(LbmError::MagicParameter { .. })
        ));
    }
}
