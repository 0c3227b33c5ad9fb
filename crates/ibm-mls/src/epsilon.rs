//! The ε-corrected spreading weights of Pinelli et al. (2010) and Favier, Revell & Pinelli (2014), for MLS or
//! tensor kernels; the only module that uses faer.
//!
//! In lattice units (Δx = 1) the marker system of docs/model.md §5.5, A ε = 1 with
//! A_lm = ds_m Σ_k φ_k(X_l) φ_k(X_m) and spreading coefficient c_l = ε_l ds_l, is the symmetric system
//!
//! B c = 1,  B_lm = Σ_k φ_k(X_l) φ_k(X_m),
//!
//! solved here for c directly. B is the Gram matrix of the markers' stencil vectors: symmetric positive
//! semi-definite, definite unless markers are so dense that their stencils are linearly dependent
//! ([`crate::IbmError::EpsilonSingular`]). It is block diagonal over groups of markers whose supports overlap
//! (usually one group per body); each block is factorised densely with faer's in-place Cholesky, O(s³) for a
//! group of s markers, so plan on s up to a few thousand. With c, interpolation after spreading reproduces uniform
//! marker values: Σ_m B_lm c_m = 1.

use crate::{IbmError, Stencil};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::prelude::{Reborrow, ReborrowMut};
use faer::{Conj, Mat, Par};

/// Reusable scratch for the ε system (capacity grows, never shrinks).
#[derive(Default)]
pub(crate) struct EpsilonSolver {
    triples: Vec<(u32, u32, f64)>,
    parent: Vec<usize>,
    order: Vec<usize>,
    local: Vec<usize>,
    mat: Option<Mat<f64>>,
    rhs: Option<Mat<f64>>,
    buf: Option<(usize, MemBuffer)>,
}

impl core::fmt::Debug for EpsilonSolver {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("EpsilonSolver")
            .field("triples", &self.triples.len())
            .finish_non_exhaustive()
    }
}

fn find(parent: &mut [usize], mut a: usize) -> usize {
    while parent[a] != a {
        parent[a] = parent[parent[a]];
        a = parent[a];
    }
    a
}

impl EpsilonSolver {
    /// Solves B c = 1 for the given stencils; writes c into `coeff` (length = number of stencils).
    /// Only markers with `mask[l]` (all if `None`) take part; the others keep their `coeff`.
    pub(crate) fn solve(
        &mut self,
        stencils: &[Stencil],
        mask: Option<&[bool]>,
        coeff: &mut [f64],
    ) -> Result<(), IbmError> {
        let n = stencils.len();
        debug_assert_eq!(coeff.len(), n);
        let take = |l: usize| mask.is_none_or(|m| m[l]);
        self.triples.clear();
        for (l, s) in stencils.iter().enumerate() {
            if !take(l) {
                continue;
            }
            for (node, phi) in s.iter() {
                self.triples.push((node as u32, l as u32, phi));
            }
        }
        self.triples.sort_unstable_by_key(|t| (t.0, t.1));
        // Union-find over markers sharing a node.
        self.parent.clear();
        self.parent.extend(0..n);
        let mut start = 0;
        while start < self.triples.len() {
            let node = self.triples[start].0;
            let mut end = start + 1;
            while end < self.triples.len() && self.triples[end].0 == node {
                let (a, b) = (self.triples[start].1 as usize, self.triples[end].1 as usize);
                let (ra, rb) = (find(&mut self.parent, a), find(&mut self.parent, b));
                if ra != rb {
                    self.parent[ra] = rb;
                }
                end += 1;
            }
            start = end;
        }
        for l in 0..n {
            let r = find(&mut self.parent, l);
            self.parent[l] = r;
        }
        // Group markers by root.
        self.order.clear();
        self.order.extend((0..n).filter(|&l| take(l)));
        let parent = &self.parent;
        self.order.sort_unstable_by_key(|&l| (parent[l], l));
        self.local.clear();
        self.local.resize(n, 0);
        let m = self.order.len();
        let mut g0 = 0;
        while g0 < m {
            let root = self.parent[self.order[g0]];
            let mut g1 = g0 + 1;
            while g1 < m && self.parent[self.order[g1]] == root {
                g1 += 1;
            }
            self.solve_group(g0, g1, coeff)?;
            g0 = g1;
        }
        Ok(())
    }

    fn solve_group(&mut self, g0: usize, g1: usize, coeff: &mut [f64]) -> Result<(), IbmError> {
        let s = g1 - g0;
        for (k, &l) in self.order[g0..g1].iter().enumerate() {
            self.local[l] = k;
        }
        let mat = match &mut self.mat {
            Some(m) if m.nrows() >= s => m,
            slot => slot.insert(Mat::zeros(s, s)),
        };
        let mut a = mat.as_mut().submatrix_mut(0, 0, s, s);
        a.fill(0.0);
        // B_lm = Σ_k φ_k(X_l) φ_k(X_m): loop over markers of the group and their stencil nodes, pairing through the
        // node-sorted triples.
        let mut t = 0;
        while t < self.triples.len() {
            let node = self.triples[t].0;
            let mut e = t + 1;
            while e < self.triples.len() && self.triples[e].0 == node {
                e += 1;
            }
            let first = self.triples[t].1 as usize;
            if self.parent[first] == self.parent[self.order[g0]] {
                for p in t..e {
                    let (_, lp, fp) = self.triples[p];
                    let ip = self.local[lp as usize];
                    for q in t..e {
                        let (_, lq, fq) = self.triples[q];
                        let iq = self.local[lq as usize];
                        a[(ip, iq)] += fp * fq;
                    }
                }
            }
            t = e;
        }
        let need = llt::factor::cholesky_in_place_scratch::<f64>(s, Par::Seq, Default::default())
            .or(llt::solve::solve_in_place_scratch::<f64>(s, 1, Par::Seq));
        let buf = match &mut self.buf {
            Some((cap, b)) if *cap >= s => b,
            slot => &mut slot.insert((s, MemBuffer::new(need))).1,
        };
        let stack = MemStack::new(buf);
        let reg = llt::factor::LltRegularization {
            dynamic_regularization_delta: 0.0,
            dynamic_regularization_epsilon: 0.0,
        };
        if let Err(llt::factor::LltError::NonPositivePivot { index }) =
            llt::factor::cholesky_in_place(a.rb_mut(), reg, Par::Seq, stack, Default::default())
        {
            return Err(IbmError::EpsilonSingular {
                index: self.order[g0 + index.min(s - 1)],
            });
        }
        let rhs = match &mut self.rhs {
            Some(r) if r.nrows() >= s => r,
            slot => slot.insert(Mat::zeros(s, 1)),
        };
        let mut b = rhs.as_mut().submatrix_mut(0, 0, s, 1);
        b.fill(1.0);
        llt::solve::solve_in_place_with_conj(a.rb(), Conj::No, b.rb_mut(), Par::Seq, stack);
        for (k, &l) in self.order[g0..g1].iter().enumerate() {
            let c = b[(k, 0)];
            if !c.is_finite() || c <= 0.0 {
                return Err(IbmError::EpsilonSingular { index: l });
            }
            coeff[l] = c;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GridShape, Kernel, MlsExponential, Pt2, Roma3, circle_vertices};

    fn gram<K: Kernel>(
        k: K,
        pts: &[Pt2],
        shape: &GridShape,
    ) -> (Vec<Stencil>, nalgebra::DMatrix<f64>) {
        let mut st = vec![Stencil::default(); pts.len()];
        for (l, p) in pts.iter().enumerate() {
            k.build(l, *p, shape, &mut st[l], None).unwrap();
        }
        let n = pts.len();
        let mut b = nalgebra::DMatrix::zeros(n, n);
        for l in 0..n {
            for m in 0..n {
                for (kl, pl) in st[l].iter() {
                    for (km, pm) in st[m].iter() {
                        if kl == km {
                            b[(l, m)] += pl * pm;
                        }
                    }
                }
            }
        }
        (st, b)
    }

    fn check<K: Kernel>(k: K) {
        let shape = GridShape {
            nx: 64,
            ny: 48,
            periodic_x: true,
            periodic_y: false,
        };
        let v = circle_vertices(Pt2::new(30.3, 23.7), 8.0, 40, 0.1);
        let (st, b) = gram(k, &v, &shape);
        let mut c = vec![0.0; v.len()];
        EpsilonSolver::default().solve(&st, None, &mut c).unwrap();
        let bc = &b * nalgebra::DVector::from_vec(c.clone());
        for (l, r) in bc.iter().enumerate() {
            assert!((r - 1.0).abs() < 1e-9, "{}: (B c)_{l} = {r} != 1", K::NAME);
        }
    }

    #[test]
    fn epsilon_solution_satisfies_the_marker_system() {
        check(Roma3);
        check(MlsExponential::default());
    }
}
