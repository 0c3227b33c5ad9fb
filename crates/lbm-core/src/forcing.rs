//! Body-force schemes: Guo forcing and the force-free path.

use crate::collision::Rates;
use crate::d2q9::{PAIRS, Q, W};

/// A body-force scheme: how a force density F enters the velocity and the populations.
///
/// `ENABLED = false` ([`NoForce`]) compiles the cell loop without reading the force field at all.
pub trait Forcing: Copy + Send + Sync + 'static {
    /// Whether the scheme reads the body-force field.
    const ENABLED: bool;
    /// Short name for reports.
    const NAME: &'static str;
    /// Fraction of F/ρ added to Σ f e/ρ to give the reported (and equilibrium) velocity:
    /// ½ for Guo (ρu = Σ f_i e_i + F/2, docs/model.md §1.3 item 4).
    const VELOCITY_SHIFT: f64;
    /// Source term 𝓕_i added after collision, given the equilibrium velocity u and force F.
    fn source(ux: f64, uy: f64, fx: f64, fy: f64, rates: Rates, out: &mut [f64; Q]);
}

/// No body force: the force field is never read and no source is added.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NoForce;

impl Forcing for NoForce {
    const ENABLED: bool = false;
    const NAME: &'static str = "none";
    const VELOCITY_SHIFT: f64 = 0.0;
    #[inline(always)]
    fn source(_: f64, _: f64, _: f64, _: f64, _: Rates, out: &mut [f64; Q]) {
        *out = [0.0; Q];
    }
}

/// Guo, Zheng & Shi (2002, Phys. Rev. E 65:046308) forcing in its Hermite form, split by parity
/// so that it is second-order accurate with TRT too:
///
/// 𝓕_i = w_i [ (1 − ω⁻/2) · 3 e_i·F + (1 − ω⁺/2) · (9 (e_i·u)(e_i·F) − 3 u·F) ],
///
/// which for BGK (ω⁺ = ω⁻ = 1/τ) is the study's eq. 4,
/// 𝓕_i = (1 − 1/(2τ)) w_i [(e_i − u)/c_s² + (e_i·u) e_i/c_s⁴]·F. The velocity entering f^eq and
/// 𝓕 is u = (Σ f_i e_i + F/2)/ρ.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Guo;

impl Forcing for Guo {
    const ENABLED: bool = true;
    const NAME: &'static str = "Guo";
    const VELOCITY_SHIFT: f64 = 0.5;
    #[inline(always)]
    fn source(ux: f64, uy: f64, fx: f64, fy: f64, rates: Rates, out: &mut [f64; Q]) {
        let odd = 3.0 * (1.0 - 0.5 * rates.odd);
        let even = 1.0 - 0.5 * rates.even;
        let uf3 = 3.0 * (ux * fx + uy * fy);
        out[0] = W[0] * even * (-uf3);
        // Pairs (1,3), (2,4), (5,7), (6,8): e·u and e·F of the first member.
        let eu = [ux, uy, ux + uy, uy - ux];
        let ef = [fx, fy, fx + fy, fy - fx];
        let w = [W[1], W[2], W[5], W[6]];
        for (k, &(a, b)) in PAIRS.iter().enumerate() {
            let s_even = w[k] * even * (9.0 * eu[k]).mul_add(ef[k], -uf3);
            let s_odd = w[k] * odd * ef[k];
            out[a] = s_even + s_odd;
            out[b] = s_even - s_odd;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::d2q9::C;

    #[test]
    fn pair_form_matches_the_hermite_formula() {
        let (ux, uy, fx, fy) = (0.03, -0.02, 1e-3, 2e-3);
        let rates = Rates {
            even: 1.0 / 0.8,
            odd: 1.0 / 1.3,
        };
        let mut s = [0.0; Q];
        Guo::source(ux, uy, fx, fy, rates, &mut s);
        for i in 0..Q {
            let (ex, ey) = (C[i][0] as f64, C[i][1] as f64);
            let ef = ex * fx + ey * fy;
            let eu = ex * ux + ey * uy;
            let uf = ux * fx + uy * fy;
            let want = W[i]
                * ((1.0 - 0.5 * rates.odd) * 3.0 * ef
                    + (1.0 - 0.5 * rates.even) * (9.0 * eu * ef - 3.0 * uf));
            assert!(
                (s[i] - want).abs() < 1e-18,
                "source[{i}] = {} vs {want}",
                s[i]
            );
        }
    }
}
