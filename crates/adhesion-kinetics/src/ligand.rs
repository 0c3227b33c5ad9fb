//! Ligand sites on a body's elements and their selection by a ligand density ρ_L.

use crate::error::{AdhesionError, unit_closed};
use crate::rng::{CounterRng, PATTERN_STREAM_BASE};
use crate::{Pt2, Vec2};

/// A ligand site on element `element` of a closed chain, at `fraction` along it.
///
/// Element `e` of a chain of `n` vertices joins vertex `e` to vertex `(e + 1) mod n` (docs/model.md §5.1; CCW
/// order). The site is `x = (1 − f) v_e + f v_{e+1}` with `f = fraction ∈ [0, 1]`; `f = ½` is the element
/// centroid, the study's reading of the bond anchor [assumption, docs/model.md §6.4]. A bond force at the site is
/// split `(1 − f)` to `v_e` and `f` to `v_{e+1}` (½/½ at the centroid), which preserves total force and
/// moment.
///
/// `id` keys the ligand's random stream (see [`crate::rng`]), so it must be unique within a population and
/// below 2⁶³; [`ligands_from_density`] uses the element index.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Ligand {
    /// Unique id, the ligand's random stream.
    pub id: u64,
    /// Element index in the body's chain.
    pub element: usize,
    /// Position along the element, in `[0, 1]`.
    pub fraction: f64,
}

impl Ligand {
    /// Ligand with the given id, element and fraction.
    ///
    /// # Errors
    /// [`AdhesionError::InvalidParameter`] if `fraction` is not in `[0, 1]`.
    pub fn new(id: u64, element: usize, fraction: f64) -> Result<Self, AdhesionError> {
        unit_closed("ligand fraction", fraction)?;
        Ok(Self {
            id,
            element,
            fraction,
        })
    }

    /// Site position `x = (1 − f) v_e + f v_{e+1}` on the chain `vertices`.
    ///
    /// # Panics
    /// If `element ≥ vertices.len()` (the population checks the chain length before calling it).
    #[inline]
    pub fn site(&self, vertices: &[Pt2]) -> Pt2 {
        let n = vertices.len();
        let a = vertices[self.element];
        let b = vertices[if self.element + 1 == n {
            0
        } else {
            self.element + 1
        }];
        a + (b - a) * self.fraction
    }

    /// Adds `force` at the site to the element's two vertices, weights `(1 − f, f)`.
    #[inline]
    pub(crate) fn spread(&self, force: Vec2, forces: &mut [Vec2]) {
        let n = forces.len();
        let next = if self.element + 1 == n {
            0
        } else {
            self.element + 1
        };
        forces[self.element] += force * (1.0 - self.fraction);
        forces[next] += force * self.fraction;
    }
}

/// How [`ligands_from_density`] picks the ligand-bearing elements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum LigandPattern {
    /// Deterministic, evenly spread (the default): the `k`-th candidate element (k = 0, 1, …, in the order
    /// given) carries a ligand iff `⌊(k + 1) ρ_L⌋ > ⌊k ρ_L⌋`. This gives exactly `⌊n ρ_L⌋` ligands out of
    /// `n` candidates with gaps differing by at most one element; ρ_L = ½ takes every second element
    /// (k = 1, 3, 5, …), ρ_L = 1 all of them.
    #[default]
    Regular,
    /// Seeded random: each candidate element independently with probability ρ_L, using the counter-based
    /// ChaCha8 draw of `(seed, stream = 2⁶³ + element, step 0)`, so the choice for an element does not depend
    /// on the other candidates or their order. The count is Binomial(n, ρ_L).
    Random {
        /// Seed of the pattern (streams ≥ 2⁶³ never collide with kinetics streams).
        seed: u64,
    },
}

/// One ligand (id = element index) on each selected element of `elements`, at `fraction` along it, selected
/// with density `rho_l` (fraction of candidate elements carrying a ligand, docs/model.md §2.2: ρ_L = 0.5 in the
/// study) by `pattern`.
///
/// # Errors
/// [`AdhesionError::InvalidParameter`] if `rho_l` or `fraction` is not in `[0, 1]`.
///
/// # Example
/// ```
/// use adhesion_kinetics::{LigandPattern, ligands_from_density};
/// let l = ligands_from_density(0..8, 0.5, LigandPattern::Regular, 0.5).unwrap();
/// let elements: Vec<usize> = l.iter().map(|l| l.element).collect();
/// assert_eq!(elements, vec![1, 3, 5, 7]);
/// ```
pub fn ligands_from_density(
    elements: impl IntoIterator<Item = usize>,
    rho_l: f64,
    pattern: LigandPattern,
    fraction: f64,
) -> Result<Vec<Ligand>, AdhesionError> {
    unit_closed("rho_l", rho_l)?;
    unit_closed("ligand fraction", fraction)?;
    let mut out = Vec::new();
    match pattern {
        LigandPattern::Regular => {
            for (k, e) in elements.into_iter().enumerate() {
                let k = k as f64;
                if ((k + 1.0) * rho_l).floor() > (k * rho_l).floor() {
                    out.push(Ligand {
                        id: e as u64,
                        element: e,
                        fraction,
                    });
                }
            }
        }
        LigandPattern::Random { seed } => {
            let rng = CounterRng::new(seed);
            for e in elements {
                if rng.uniform(PATTERN_STREAM_BASE.wrapping_add(e as u64), 0) < rho_l {
                    out.push(Ligand {
                        id: e as u64,
                        element: e,
                        fraction,
                    });
                }
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_pattern_gives_floor_n_rho_evenly_spread_ligands() {
        for &(n, rho) in &[
            (120usize, 0.5),
            (100, 0.3),
            (37, 0.7),
            (10, 1.0),
            (10, 0.0),
            (1000, 0.9),
        ] {
            let l = ligands_from_density(0..n, rho, LigandPattern::Regular, 0.5).unwrap();
            let expected = (n as f64 * rho).floor() as usize;
            assert_eq!(l.len(), expected, "n = {n}, ρ_L = {rho}: count ⌊nρ⌋");
            // Gaps between consecutive ligand elements take at most two adjacent values.
            let gaps: Vec<usize> = l.windows(2).map(|w| w[1].element - w[0].element).collect();
            if let (Some(lo), Some(hi)) = (gaps.iter().min(), gaps.iter().max()) {
                assert!(hi - lo <= 1, "n = {n}, ρ = {rho}: gaps {lo}..{hi} not even");
            }
        }
        // The study's 60 ligands: 120 base elements at ρ_L = 0.5 (docs/model.md §2.2).
        let l = ligands_from_density(0..120, 0.5, LigandPattern::Regular, 0.5).unwrap();
        assert_eq!(l.len(), 60, "N_L,0 = 60 (docs/model.md §1.1)");
    }

    #[test]
    fn random_pattern_is_seeded_order_independent_and_binomial() {
        let n = 20_000usize;
        let rho = 0.3;
        let a = ligands_from_density(0..n, rho, LigandPattern::Random { seed: 9 }, 0.5).unwrap();
        let b = ligands_from_density((0..n).rev(), rho, LigandPattern::Random { seed: 9 }, 0.5)
            .unwrap();
        let mut eb: Vec<usize> = b.iter().map(|l| l.element).collect();
        eb.sort_unstable();
        let ea: Vec<usize> = a.iter().map(|l| l.element).collect();
        assert_eq!(ea, eb, "selection must not depend on candidate order");
        let c = ligands_from_density(0..n, rho, LigandPattern::Random { seed: 10 }, 0.5).unwrap();
        assert_ne!(a, c, "another seed gives another pattern");
        // Binomial(n, ρ): standard error √(nρ(1−ρ)) = 64.8; 4σ bound.
        let se = (n as f64 * rho * (1.0 - rho)).sqrt();
        let dev = (a.len() as f64 - n as f64 * rho).abs();
        assert!(
            dev < 4.0 * se,
            "count {} vs nρ = {}: |dev| {dev} > 4σ = {}",
            a.len(),
            n as f64 * rho,
            4.0 * se
        );
    }

    #[test]
    fn site_and_spread_use_linear_weights_and_wrap_the_chain() {
        let v = [Pt2::new(0.0, 0.0), Pt2::new(2.0, 0.0), Pt2::new(2.0, 2.0)];
        let l = Ligand::new(0, 2, 0.25).unwrap(); // element 2 joins v2 → v0
        let x = l.site(&v);
        assert!((x - Pt2::new(1.5, 1.5)).norm() < 1e-15, "site {x}");
        let mut f = [Vec2::zeros(); 3];
        l.spread(Vec2::new(0.0, -4.0), &mut f);
        assert_eq!(f[2], Vec2::new(0.0, -3.0));
        assert_eq!(f[0], Vec2::new(0.0, -1.0));
        assert!(Ligand::new(0, 0, 1.5).is_err());
        assert!(ligands_from_density(0..3, -0.1, LigandPattern::Regular, 0.5).is_err());
    }
}
