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

/// Ligands at a physical spacing along a path of elements: `N = round(L/spacing)` ligands (ids `0..N`) at the
/// arc lengths `s_k = (k + ½) L/N` of the path, `L` the summed length of `elements` on the chain `vertices`.
///
/// `elements` is the path in the order it is walked (consecutive elements of the chain, e.g. a particle's base
/// from one corner to the other); each ligand is placed on the element containing `s_k`, at the fraction of its
/// length there ([`Ligand::site`]; its bond force goes to the element's two vertices with the same linear
/// weights), so an element longer than the spacing carries several ligands and one shorter carries none. This makes the ligand count and positions a property of the surface, not
/// of the marker spacing: on a straight base whose corners are vertices the sites are at `(k + ½) b/N` from the
/// first corner for every discretisation of the base \[docs/model.md §2.2: the study's N_L,0 = 60 ligands on its
/// 2 μm base, 33.3 nm apart\]. Element `e` joins vertex `e` to vertex `(e + 1) mod n`. Zero-length elements carry
/// no ligand; a path of zero length gives none.
///
/// # Errors
/// [`AdhesionError::InvalidParameter`] if `spacing` is not finite and > 0, or a vertex of the path is not
/// finite; [`AdhesionError::ElementOutOfRange`] for an element index `≥ vertices.len()` (reported with
/// `ligand_id` = its position in `elements`).
///
/// # Example
/// ```
/// use adhesion_kinetics::{Pt2, ligands_along_path};
/// // a 2 μm base in four elements of 0.5 μm, ligands 1/3 μm apart: six, at (k + ½)/3 μm
/// let v: Vec<Pt2> = (0..5).map(|i| Pt2::new(0.5 * i as f64, 0.0)).chain([Pt2::new(1.0, 1.0)]).collect();
/// let l = ligands_along_path(&v, &[0, 1, 2, 3], 1.0 / 3.0).unwrap();
/// assert_eq!(l.len(), 6);
/// let x: Vec<f64> = l.iter().map(|l| l.site(&v).x).collect();
/// for (k, x) in x.iter().enumerate() {
///     assert!((x - (k as f64 + 0.5) / 3.0).abs() < 1e-12);
/// }
/// ```
pub fn ligands_along_path(
    vertices: &[Pt2],
    elements: &[usize],
    spacing: f64,
) -> Result<Vec<Ligand>, AdhesionError> {
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(AdhesionError::InvalidParameter {
            name: "ligand spacing",
            value: spacing,
            limit: "finite and > 0",
        });
    }
    let n = vertices.len();
    let mut total = 0.0;
    for (k, &e) in elements.iter().enumerate() {
        if e >= n {
            return Err(AdhesionError::ElementOutOfRange {
                ligand_id: k as u64,
                element: e,
                n_elements: n,
            });
        }
        let (a, b) = (vertices[e], vertices[(e + 1) % n]);
        for c in [a.x, a.y, b.x, b.y] {
            if !c.is_finite() {
                return Err(AdhesionError::InvalidParameter {
                    name: "path vertex coordinate",
                    value: c,
                    limit: "finite",
                });
            }
        }
        total += (b - a).norm();
    }
    let count = (total / spacing).round();
    if count < 1.0 {
        return Ok(Vec::new());
    }
    let count = count as usize;
    let step = total / count as f64;
    let mut out = Vec::with_capacity(count);
    let (mut start, mut k) = (0.0, 0usize);
    for &e in elements {
        let len = (vertices[(e + 1) % n] - vertices[e]).norm();
        if len <= 0.0 {
            continue;
        }
        let end = start + len;
        // every site s_k = (k + ½) step in [start, end) lies on this element (the last one takes the rest)
        while k < count {
            let s = (k as f64 + 0.5) * step;
            if s >= end {
                break;
            }
            out.push(Ligand {
                id: k as u64,
                element: e,
                fraction: ((s - start) / len).clamp(0.0, 1.0),
            });
            k += 1;
        }
        start = end;
    }
    // `start` sums the lengths in the order `total` did, so the last site, half a step below `total`, was placed.
    debug_assert_eq!(out.len(), count);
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

    /// A straight 2 μm base (study: N_L,0 = 60 ligands, docs/model.md §2.2) cut into 8, 12, 24 and 60 equal
    /// elements and into uneven ones: the same 60 sites at (k + ½)·b/60 every time.
    #[test]
    fn ligands_along_a_path_do_not_depend_on_the_elements() {
        let b = 2.0;
        let spacing = b / 60.0;
        let base = |cuts: &[f64]| -> Vec<Pt2> {
            // vertices at the cuts along y = 0.1, closed over the top
            let mut v: Vec<Pt2> = cuts.iter().map(|&x| Pt2::new(x, 0.1)).collect();
            v.push(Pt2::new(b, 0.6));
            v.push(Pt2::new(0.0, 0.6));
            v
        };
        let uniform = |m: usize| (0..=m).map(|i| b * i as f64 / m as f64).collect::<Vec<_>>();
        let uneven = vec![0.0, 0.013, 0.5, 0.51, 1.2, 1.9, 1.95, 2.0];
        for cuts in [uniform(8), uniform(12), uniform(24), uniform(60), uneven] {
            let v = base(&cuts);
            let path: Vec<usize> = (0..cuts.len() - 1).collect();
            let l = ligands_along_path(&v, &path, spacing).unwrap();
            assert_eq!(
                l.len(),
                60,
                "{} elements: N = round(b/spacing) = 60",
                path.len()
            );
            for (k, lig) in l.iter().enumerate() {
                assert_eq!(lig.id, k as u64, "ids are the ordinals");
                let x = lig.site(&v);
                let want = (k as f64 + 0.5) * b / 60.0;
                assert!(
                    (x.x - want).abs() < 1e-12 && (x.y - 0.1).abs() < 1e-15,
                    "{} elements: ligand {k} at {x}, expected ({want}, 0.1)",
                    path.len()
                );
                assert!(path.contains(&lig.element) && (0.0..=1.0).contains(&lig.fraction));
            }
        }
    }

    #[test]
    fn ligands_along_a_path_refuse_bad_input_and_skip_empty_elements() {
        let v = [
            Pt2::new(0.0, 0.0),
            Pt2::new(1.0, 0.0),
            Pt2::new(1.0, 0.0),
            Pt2::new(0.5, 1.0),
        ];
        // element 1 has zero length: no ligand on it
        let l = ligands_along_path(&v, &[0, 1], 0.25).unwrap();
        assert_eq!(l.len(), 4);
        assert!(l.iter().all(|l| l.element == 0), "{l:?}");
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(
                matches!(
                    ligands_along_path(&v, &[0], bad),
                    Err(AdhesionError::InvalidParameter {
                        name: "ligand spacing",
                        ..
                    })
                ),
                "spacing {bad} must be refused"
            );
        }
        assert!(matches!(
            ligands_along_path(&v, &[0, 7], 0.25),
            Err(AdhesionError::ElementOutOfRange {
                element: 7,
                n_elements: 4,
                ..
            })
        ));
        // a path shorter than half a spacing carries none
        assert!(ligands_along_path(&v, &[0], 3.0).unwrap().is_empty());
    }
}
