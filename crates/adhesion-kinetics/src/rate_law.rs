//! Force-dependent formation and rupture rates: the [`RateLaw`] trait, the Dembo spring model, Bell's model and
//! constant rates (docs/model.md §7.1).
//!
//! Units: rates in 1/time, stretches in length, σ in force/length, k_BT in energy, γ in length, all in one
//! consistent unit system (lattice units in the coupled solver). Per-step probabilities are
//! `P = 1 − exp(−k Δt)` ([`step_probability`]).

use crate::error::{AdhesionError, non_negative, positive};

/// A law for the formation rate of a free ligand and the rupture rate of a bond.
///
/// Both rates are functions of the stretch `Δy = y − λ` of the (possible) bond, where `y` is the site's gap to
/// the wall and λ the spring's rest length, and of the spring constant σ of the population's
/// [`crate::BondSpring`] (passed in, so that the force and the rates always use the same σ, docs/model.md §7.2).
///
/// Contract: for finite input both methods return a rate that is `≥ 0` (possibly `+∞` on overflow, which the
/// population reports as [`AdhesionError::RateStepTooLarge`]); never NaN.
pub trait RateLaw: Send + Sync {
    /// Formation (forward) rate `k_f` [1/time] of a free ligand whose bond would have stretch `stretch` \[length\],
    /// with spring constant `sigma` [force/length].
    fn k_on(&self, stretch: f64, sigma: f64) -> f64;

    /// Rupture (reverse) rate `k_r` [1/time] of a bond at stretch `stretch` \[length\], spring constant `sigma`.
    fn k_off(&self, stretch: f64, sigma: f64) -> f64;

    /// Checks the law's parameters.
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] naming the first invalid parameter.
    fn validate(&self) -> Result<(), AdhesionError>;
}

/// Per-step event probability of a Poisson process of rate `k` over `dt`: `P = 1 − exp(−k dt)`, computed as
/// `−expm1(−k dt)` so that small `k dt` keeps full relative precision.
#[inline]
pub fn step_probability(k: f64, dt: f64) -> f64 {
    -(-k * dt).exp_m1()
}

/// Slip, ideal or catch character of a Dembo bond (docs/model.md §7.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum BondRegime {
    /// σ > σ_ts: the rupture rate grows with force (lifetime falls).
    Slip,
    /// σ = σ_ts: the rupture rate is independent of force.
    Ideal,
    /// σ < σ_ts: the rupture rate falls with force (lifetime grows).
    Catch,
}

/// Dembo's spring-bond model (Dembo et al. 1988, Proc. R. Soc. B 234:55; docs/model.md §7.1):
///
/// ```text
/// k_f(Δy) = k_f0 · exp(−σ_ts Δy² / (2 k_BT))
/// k_r(Δy) = k_r0 · exp((σ − σ_ts) Δy² / (2 k_BT)),     Δy = y − λ
/// ```
///
/// so that `k_f/k_r = (k_f0/k_r0) · exp(−σ Δy²/(2 k_BT))` (detailed balance with the spring energy
/// `σΔy²/2`). With the bond tension `F = σΔy`, `k_r = k_r0 exp[(σ − σ_ts) F² / (2σ² k_BT)]`. The spring
/// constant σ and rest length λ are those of the population's [`crate::BondSpring`]; σ_ts is the
/// transition-state stiffness: σ > σ_ts slip, σ = σ_ts ideal, σ < σ_ts catch.
///
/// The study fixes only `k_f0/k_r0 = 8.5×10³` (docs/model.md §1.1); absolute k_f0, k_r0, σ_ts and k_BT are open
/// choices (docs/model.md §10). The authors' exact form is not verified (docs/model.md §7.1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Dembo {
    /// Unstressed formation rate k_f0 [1/time], finite and ≥ 0.
    pub k_f0: f64,
    /// Unstressed rupture rate k_r0 [1/time], finite and ≥ 0.
    pub k_r0: f64,
    /// Transition-state spring constant σ_ts [force/length], finite and ≥ 0.
    pub sigma_ts: f64,
    /// Thermal energy k_BT \[energy\], finite and > 0 (k_BT(310 K) = 3.96×10⁻⁷ ρν²H, docs/model.md §1.2).
    pub k_bt: f64,
}

impl Dembo {
    /// Validated Dembo law.
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if a rate or σ_ts is negative or not finite, or k_BT is not > 0.
    pub fn new(k_f0: f64, k_r0: f64, sigma_ts: f64, k_bt: f64) -> Result<Self, AdhesionError> {
        let d = Self {
            k_f0,
            k_r0,
            sigma_ts,
            k_bt,
        };
        d.validate()?;
        Ok(d)
    }

    /// Slip, ideal or catch for a spring constant `sigma`.
    pub fn regime(&self, sigma: f64) -> BondRegime {
        if sigma > self.sigma_ts {
            BondRegime::Slip
        } else if sigma < self.sigma_ts {
            BondRegime::Catch
        } else {
            BondRegime::Ideal
        }
    }
}

impl RateLaw for Dembo {
    #[inline]
    fn k_on(&self, stretch: f64, _sigma: f64) -> f64 {
        self.k_f0 * (-self.sigma_ts * stretch * stretch / (2.0 * self.k_bt)).exp()
    }

    #[inline]
    fn k_off(&self, stretch: f64, sigma: f64) -> f64 {
        self.k_r0 * ((sigma - self.sigma_ts) * stretch * stretch / (2.0 * self.k_bt)).exp()
    }

    fn validate(&self) -> Result<(), AdhesionError> {
        non_negative("k_f0", self.k_f0)?;
        non_negative("k_r0", self.k_r0)?;
        non_negative("sigma_ts", self.sigma_ts)?;
        positive("k_bt", self.k_bt)?;
        Ok(())
    }
}

/// Bell's model (Bell 1978, Science 200:618; as used by Chang, Tees & Hammer 2000; docs/model.md §7.1):
///
/// ```text
/// k_r(F) = k_r0 · exp(γ |F| / k_BT),   F = σ (y − λ)
/// k_f    = k_f0  (constant inside the capture window)
/// ```
///
/// γ is the reactive compliance (distance to the transition state). \[assumption\] The force enters through its
/// magnitude, so a compressed bond is weakened like a stretched one; the formation rate does not depend on the
/// gap within the capture window.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bell {
    /// Formation rate k_f0 [1/time] inside the capture window, finite and ≥ 0.
    pub k_f0: f64,
    /// Unstressed rupture rate k_r0 [1/time], finite and ≥ 0.
    pub k_r0: f64,
    /// Reactive compliance γ \[length\], finite and ≥ 0.
    pub gamma: f64,
    /// Thermal energy k_BT \[energy\], finite and > 0.
    pub k_bt: f64,
}

impl Bell {
    /// Validated Bell law.
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if a rate or γ is negative or not finite, or k_BT is not > 0.
    pub fn new(k_f0: f64, k_r0: f64, gamma: f64, k_bt: f64) -> Result<Self, AdhesionError> {
        let b = Self {
            k_f0,
            k_r0,
            gamma,
            k_bt,
        };
        b.validate()?;
        Ok(b)
    }

    /// Rupture rate at bond tension `force` \[force\]: `k_r0 exp(γ|F|/k_BT)`.
    #[inline]
    pub fn k_off_at_force(&self, force: f64) -> f64 {
        self.k_r0 * (self.gamma * force.abs() / self.k_bt).exp()
    }
}

impl RateLaw for Bell {
    #[inline]
    fn k_on(&self, _stretch: f64, _sigma: f64) -> f64 {
        self.k_f0
    }

    #[inline]
    fn k_off(&self, stretch: f64, sigma: f64) -> f64 {
        self.k_off_at_force(sigma * stretch)
    }

    fn validate(&self) -> Result<(), AdhesionError> {
        non_negative("k_f0", self.k_f0)?;
        non_negative("k_r0", self.k_r0)?;
        non_negative("gamma", self.gamma)?;
        positive("k_bt", self.k_bt)?;
        Ok(())
    }
}

/// Force-independent rates (the two-state chain of docs/model.md §7.3; also a reference for tests).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ConstantRates {
    /// Formation rate [1/time], finite and ≥ 0.
    pub k_on: f64,
    /// Rupture rate [1/time], finite and ≥ 0.
    pub k_off: f64,
}

impl ConstantRates {
    /// Validated constant rates.
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if a rate is negative or not finite.
    pub fn new(k_on: f64, k_off: f64) -> Result<Self, AdhesionError> {
        let c = Self { k_on, k_off };
        c.validate()?;
        Ok(c)
    }
}

impl RateLaw for ConstantRates {
    #[inline]
    fn k_on(&self, _stretch: f64, _sigma: f64) -> f64 {
        self.k_on
    }

    #[inline]
    fn k_off(&self, _stretch: f64, _sigma: f64) -> f64 {
        self.k_off
    }

    fn validate(&self) -> Result<(), AdhesionError> {
        non_negative("k_on", self.k_on)?;
        non_negative("k_off", self.k_off)?;
        Ok(())
    }
}

/// A run-time choice among the crate's laws (e.g. read from a scene config, docs/model.md §10 item 2), with
/// static dispatch by `match`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum RateModel {
    /// [`Dembo`] spring model.
    Dembo(Dembo),
    /// [`Bell`] model.
    Bell(Bell),
    /// [`ConstantRates`].
    Constant(ConstantRates),
}

impl RateLaw for RateModel {
    #[inline]
    fn k_on(&self, stretch: f64, sigma: f64) -> f64 {
        match self {
            RateModel::Dembo(l) => l.k_on(stretch, sigma),
            RateModel::Bell(l) => l.k_on(stretch, sigma),
            RateModel::Constant(l) => l.k_on(stretch, sigma),
        }
    }

    #[inline]
    fn k_off(&self, stretch: f64, sigma: f64) -> f64 {
        match self {
            RateModel::Dembo(l) => l.k_off(stretch, sigma),
            RateModel::Bell(l) => l.k_off(stretch, sigma),
            RateModel::Constant(l) => l.k_off(stretch, sigma),
        }
    }

    fn validate(&self) -> Result<(), AdhesionError> {
        match self {
            RateModel::Dembo(l) => l.validate(),
            RateModel::Bell(l) => l.validate(),
            RateModel::Constant(l) => l.validate(),
        }
    }
}

/// Boxed laws (including `Box<dyn RateLaw>`) are laws: one virtual call per ligand per step.
impl<R: RateLaw + ?Sized> RateLaw for Box<R> {
    #[inline]
    fn k_on(&self, stretch: f64, sigma: f64) -> f64 {
        (**self).k_on(stretch, sigma)
    }

    #[inline]
    fn k_off(&self, stretch: f64, sigma: f64) -> f64 {
        (**self).k_off(stretch, sigma)
    }

    fn validate(&self) -> Result<(), AdhesionError> {
        (**self).validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_probability_is_one_minus_exp() {
        for &(k, dt) in &[(0.0, 1.0), (1e-12, 1.0), (0.3, 0.5), (5.0, 2.0)] {
            let p = step_probability(k, dt);
            let reference = 1.0 - f64::exp(-k * dt);
            assert!(
                (p - reference).abs() <= 1e-15,
                "P({k},{dt}) = {p} vs 1 − e^(−kΔt) = {reference}"
            );
        }
        // Small kΔt keeps relative precision: P ≈ kΔt − (kΔt)²/2.
        let p = step_probability(1e-12, 1.0);
        assert!((p / 1e-12 - 1.0).abs() < 1e-11, "P(1e-12) = {p}");
    }

    #[test]
    fn dembo_rates_at_zero_stretch_are_the_unstressed_rates() {
        let d = Dembo::new(8.5e3, 1.0, 0.3, 2.0).unwrap();
        assert_eq!(d.k_on(0.0, 1.0), 8.5e3);
        assert_eq!(d.k_off(0.0, 1.0), 1.0);
        assert_eq!(d.regime(1.0), BondRegime::Slip);
        assert_eq!(d.regime(0.3), BondRegime::Ideal);
        assert_eq!(d.regime(0.1), BondRegime::Catch);
    }

    #[test]
    fn bell_rupture_rate_grows_exponentially_with_force_magnitude() {
        let b = Bell::new(0.0, 2.0, 0.5, 4.0).unwrap();
        // k_r = k_r0 exp(γ F / k_BT) with F = σ Δy = 3 · 2 = 6: exp(0.5·6/4) = exp(0.75).
        let k = b.k_off(2.0, 3.0);
        assert!((k - 2.0 * 0.75f64.exp()).abs() < 1e-14, "Bell k_r = {k}");
        assert_eq!(b.k_off(-2.0, 3.0), k, "|F| enters [assumption]");
        assert_eq!(b.k_on(7.0, 3.0), 0.0);
    }

    #[test]
    fn rate_model_and_boxed_laws_dispatch_to_the_wrapped_law() {
        let d = Dembo::new(3.0, 2.0, 0.4, 1.5).unwrap();
        let b = Bell::new(1.0, 2.0, 0.5, 4.0).unwrap();
        let m = [RateModel::Dembo(d), RateModel::Bell(b)];
        let boxed: [Box<dyn RateLaw>; 2] = [Box::new(d), Box::new(b)];
        for &(dy, sigma) in &[(0.0, 1.0), (0.7, 2.0), (-1.2, 0.3)] {
            assert_eq!(m[0].k_on(dy, sigma), d.k_on(dy, sigma));
            assert_eq!(m[0].k_off(dy, sigma), d.k_off(dy, sigma));
            assert_eq!(m[1].k_off(dy, sigma), b.k_off(dy, sigma));
            assert_eq!(boxed[0].k_off(dy, sigma), d.k_off(dy, sigma));
            assert_eq!(boxed[1].k_on(dy, sigma), b.k_on(dy, sigma));
        }
        let bad = RateModel::Constant(ConstantRates {
            k_on: f64::NAN,
            k_off: 0.0,
        });
        assert!(bad.validate().is_err());
        assert!((Box::new(bad) as Box<dyn RateLaw>).validate().is_err());
    }

    #[test]
    fn invalid_rate_parameters_are_rejected_by_name() {
        let e = Dembo::new(1.0, -1.0, 0.0, 1.0).unwrap_err();
        assert!(
            matches!(e, AdhesionError::InvalidParameter { name: "k_r0", .. }),
            "{e}"
        );
        let e = Dembo::new(1.0, 1.0, 0.0, 0.0).unwrap_err();
        assert!(
            matches!(e, AdhesionError::InvalidParameter { name: "k_bt", .. }),
            "{e}"
        );
        let e = Bell::new(f64::NAN, 1.0, 0.0, 1.0).unwrap_err();
        assert!(
            matches!(e, AdhesionError::InvalidParameter { name: "k_f0", .. }),
            "{e}"
        );
        let e = Bell::new(1.0, 1.0, f64::INFINITY, 1.0).unwrap_err();
        assert!(
            matches!(e, AdhesionError::InvalidParameter { name: "gamma", .. }),
            "{e}"
        );
        let e = ConstantRates::new(1.0, f64::NEG_INFINITY).unwrap_err();
        assert!(
            matches!(e, AdhesionError::InvalidParameter { name: "k_off", .. }),
            "{e}"
        );
    }
}
