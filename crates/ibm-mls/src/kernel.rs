//! Transfer kernels: the stencil (support nodes and weights φ_k) of a point, behind one trait.
//!
//! Two families implement [`Kernel`]:
//! - [`Mls`]: moving-least-squares shape functions with the linear basis (1, x, y) on the 3×3 node block
//!   (Vanella & Balaras 2009, J. Comput. Phys. 228:6617; docs/model.md §5.2), generic over the [`WeightFunction`].
//!   Linear fields are reproduced exactly everywhere, walls included (the block is clamped inside the domain).
//! - [`Roma3`] and [`Peskin4`]: the classic tensor-product discrete delta functions, φ_k = δ(X − x_k)δ(Y − y_k)
//!   (Roma, Grotberg & Peskin 1999, J. Comput. Phys. 153:509; Peskin 2002, Acta Numerica 11:479). They reproduce
//!   constants and linear fields when the whole support lies inside the domain; near a non-periodic wall the nodes
//!   outside the domain are dropped and the 1D weights renormalised, which keeps Σφ = 1 but not linear
//!   reproduction (documented trade-off: MLS is the kernel to use near walls).
//!
//! φ_k is the dimensionless interpolation weight: U(X) = Σ_k φ_k u_k (so φ_k = δ̃ Δx² in Peskin's notation).

use crate::{GridShape, IbmError, Pt2, WeightFunction};
use nalgebra::{Matrix3, Vector3};

/// Largest support of any kernel of this crate (4 × 4 nodes, Peskin's 4-point function).
pub const MAX_SUPPORT: usize = 16;

/// Support of one point: up to [`MAX_SUPPORT`] node indices and weights φ_k \[dimensionless\].
///
/// Invariants (tested): Σ φ_k = 1; for [`Mls`] also Σ φ_k x_k = X (linear reproduction).
#[derive(Debug, Clone, Copy)]
pub struct Stencil {
    len: u8,
    nodes: [u32; MAX_SUPPORT],
    phi: [f64; MAX_SUPPORT],
}

impl Default for Stencil {
    fn default() -> Self {
        Self {
            len: 0,
            nodes: [0; MAX_SUPPORT],
            phi: [0.0; MAX_SUPPORT],
        }
    }
}

impl Stencil {
    /// Number of support nodes.
    #[inline]
    pub fn len(&self) -> usize {
        self.len as usize
    }
    /// Whether the stencil is empty (never, after a successful build).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// Flat node indices `j · nx + i` of the support.
    #[inline]
    pub fn nodes(&self) -> &[u32] {
        &self.nodes[..self.len()]
    }
    /// Weights φ_k \[dimensionless\], aligned with [`Stencil::nodes`].
    #[inline]
    pub fn phi(&self) -> &[f64] {
        &self.phi[..self.len()]
    }
    /// Iterator over (flat node index, φ_k).
    #[inline]
    pub fn iter(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.nodes()
            .iter()
            .zip(self.phi())
            .map(|(&n, &p)| (n as usize, p))
    }
    #[inline]
    fn push(&mut self, node: usize, phi: f64) -> usize {
        let k = self.len();
        self.nodes[k] = node as u32;
        self.phi[k] = phi;
        self.len += 1;
        k
    }
    fn clear(&mut self) {
        self.len = 0;
    }
}

/// x and y derivatives ∂φ_k/∂X, ∂φ_k/∂Y \[1/Δx\] of a [`Stencil`]'s weights, aligned with its nodes.
///
/// Invariants (tested): Σ ∂_Xφ_k = 0, Σ ∂_Xφ_k x_k = 1, Σ ∂_Xφ_k y_k = 0 (and y alike), so ∇ of a linear field is
/// exact.
#[derive(Debug, Clone, Copy)]
pub struct StencilGradient {
    dx: [f64; MAX_SUPPORT],
    dy: [f64; MAX_SUPPORT],
}

impl Default for StencilGradient {
    fn default() -> Self {
        Self {
            dx: [0.0; MAX_SUPPORT],
            dy: [0.0; MAX_SUPPORT],
        }
    }
}

impl StencilGradient {
    /// ∂φ_k/∂X for the first `len` nodes (take `len` from the stencil).
    pub fn dx(&self, len: usize) -> &[f64] {
        &self.dx[..len]
    }
    /// ∂φ_k/∂Y for the first `len` nodes.
    pub fn dy(&self, len: usize) -> &[f64] {
        &self.dy[..len]
    }
}

/// A transfer kernel: builds the [`Stencil`] (and optionally its [`StencilGradient`]) of a point on a grid.
///
/// Implemented by [`Mls`] (any [`WeightFunction`]), [`Roma3`] and [`Peskin4`]; [`crate::Ibm`] is generic over it,
/// so marker loops are statically dispatched.
pub trait Kernel: Copy + Send + Sync + 'static + core::fmt::Debug {
    /// Short name for messages and benchmark labels.
    const NAME: &'static str;
    /// Nodes per axis of the support; a grid axis needs at least this many nodes.
    const WIDTH: usize;

    /// Builds the stencil of point `x` \[lu\] (`index` names it in errors), and its gradient when `grad` is given.
    ///
    /// Errors: [`IbmError::OutsideDomain`] if `x` is not finite or outside `[0, n − 1]` on a non-periodic axis;
    /// [`IbmError::IllConditioned`] (MLS only) if the moment matrix is singular or too badly conditioned. Positions
    /// on periodic axes are wrapped. The grid must have been checked with at least [`Kernel::WIDTH`] nodes per axis.
    fn build(
        &self,
        index: usize,
        x: Pt2,
        shape: &GridShape,
        out: &mut Stencil,
        grad: Option<&mut StencilGradient>,
    ) -> Result<(), IbmError>;
}

/// Checks and wraps a point; returns its coordinates in `[0, n − 1]` (walls) or `[0, n)` (periodic).
#[inline]
pub(crate) fn locate(index: usize, x: Pt2, shape: &GridShape) -> Result<(f64, f64), IbmError> {
    let (x_max, y_max) = shape.upper_bounds();
    let err = || IbmError::OutsideDomain {
        index,
        x: x.x,
        y: x.y,
        x_max,
        y_max,
    };
    let wrap = |v: f64, n: usize, periodic: bool, max: f64| -> Option<f64> {
        if !v.is_finite() {
            return None;
        }
        if periodic {
            let w = v.rem_euclid(n as f64);
            Some(if w >= n as f64 { 0.0 } else { w })
        } else if (0.0..=max).contains(&v) {
            Some(v)
        } else {
            None
        }
    };
    let px = wrap(x.x, shape.nx, shape.periodic_x, x_max).ok_or_else(err)?;
    let py = wrap(x.y, shape.ny, shape.periodic_y, y_max).ok_or_else(err)?;
    Ok((px, py))
}

/// `i` wrapped into `[0, n)`. Stencil nodes are at most a few nodes outside, so one addition or subtraction
/// usually does it; the integer division of `rem_euclid` (tens of cycles) is only the fallback.
#[inline]
fn wrap_index(i: i64, n: usize) -> usize {
    let n = n as i64;
    let w = if i < 0 {
        i + n
    } else if i >= n {
        i - n
    } else {
        i
    };
    if (0..n).contains(&w) {
        w as usize
    } else {
        i.rem_euclid(n) as usize
    }
}

/// Moving-least-squares kernel with the linear basis p = (1, x, y) on the 3×3 block around the nearest node
/// (Vanella & Balaras 2009; docs/model.md §5.2), weight `W` ([`crate::Exponential`] by default).
///
/// With p_k = p(x_k − X) (the basis centred at the point, which leaves φ unchanged and keeps A well scaled):
/// A = Σ_k W_k p_k p_kᵀ, γ = A⁻¹ p(0), φ_k = γᵀ p_k W_k;
/// ∂_X γ = A⁻¹(∂_X p(0) − (∂_X A) γ), ∂_X A = Σ_k (∂_X W_k) p_k p_kᵀ, ∂_X φ_k = (∂_X γ)ᵀ p_k W_k + γᵀ p_k ∂_X W_k.
///
/// Near a non-periodic wall the block is clamped inside the domain (wall nodes in, none outside)
/// \[assumption, docs/model.md §5.2\]; on a periodic axis it wraps. The 1-norm condition number of A is checked against
/// [`Mls::max_condition`]; beyond it (or if A is singular) [`Kernel::build`] returns [`IbmError::IllConditioned`].
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mls<W: WeightFunction> {
    weight: W,
    max_condition: f64,
}

impl<W: WeightFunction> Mls<W> {
    /// Default condition-number limit 10⁸ \[dimensionless\]. The default weights stay below about 10³ everywhere, walls
    /// and corners included (tested), so the limit only fires on a degenerate custom weight.
    pub const DEFAULT_MAX_CONDITION: f64 = 1e8;

    /// MLS kernel with the given weight and the default condition limit.
    pub fn new(weight: W) -> Self {
        Self {
            weight,
            max_condition: Self::DEFAULT_MAX_CONDITION,
        }
    }

    /// Sets the accepted 1-norm condition number of the moment matrix (≥ 1).
    pub fn with_max_condition(mut self, max_condition: f64) -> Result<Self, IbmError> {
        if !(max_condition >= 1.0 && max_condition.is_finite()) {
            return Err(IbmError::InvalidParameter {
                name: "Mls::max_condition",
                value: max_condition,
                accepted: "finite and >= 1",
            });
        }
        self.max_condition = max_condition;
        Ok(self)
    }

    /// The weight function.
    pub fn weight(&self) -> &W {
        &self.weight
    }

    /// The accepted condition number.
    pub fn max_condition(&self) -> f64 {
        self.max_condition
    }
}

impl<W: WeightFunction + Default> Default for Mls<W> {
    fn default() -> Self {
        Self::new(W::default())
    }
}

#[inline]
fn norm1(m: &Matrix3<f64>) -> f64 {
    (0..3)
        .map(|c| m.column(c).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

#[inline]
fn block_centre(x: f64, n: usize, periodic: bool) -> i64 {
    let c = x.round() as i64;
    if periodic {
        c
    } else {
        c.clamp(1, n as i64 - 2)
    }
}

impl<W: WeightFunction> Kernel for Mls<W> {
    const NAME: &'static str = W::NAME;
    const WIDTH: usize = 3;

    fn build(
        &self,
        index: usize,
        x: Pt2,
        shape: &GridShape,
        out: &mut Stencil,
        grad: Option<&mut StencilGradient>,
    ) -> Result<(), IbmError> {
        let (px, py) = locate(index, x, shape)?;
        let cx = block_centre(px, shape.nx, shape.periodic_x);
        let cy = block_centre(py, shape.ny, shape.periodic_y);
        let rw = self.weight.support();
        let mut w = [0.0; 9];
        let mut dwx = [0.0; 9];
        let mut dwy = [0.0; 9];
        let mut p = [Vector3::zeros(); 9];
        let mut nodes = [0usize; 9];
        let mut a_up = [[0.0f64; 3]; 3];
        // the three x-factors of the tensor-product weight, computed once (not once per row)
        let mut wxs = [0.0; 3];
        let mut dwxs = [0.0; 3];
        for (a_, (wx, dwx_)) in (-1..=1).zip(wxs.iter_mut().zip(dwxs.iter_mut())) {
            let dx = (cx + a_) as f64 - px;
            let rx = dx.abs() / rw;
            *wx = self.weight.weight(rx);
            // ∂/∂X of w(|x_k − X|/r_w) = w'(r)·(−sign(dx))/r_w
            *dwx_ = if grad.is_some() {
                -self.weight.weight_derivative(rx) * dx.signum() / rw
            } else {
                0.0
            };
        }
        // the block's wrapped columns and row offsets, computed once (not once per node)
        let cols: [usize; 3] = std::array::from_fn(|m| wrap_index(cx + m as i64 - 1, shape.nx));
        let rows: [usize; 3] =
            std::array::from_fn(|m| shape.index(0, wrap_index(cy + m as i64 - 1, shape.ny)));
        let mut k = 0;
        for (b, &row) in (-1..=1).zip(&rows) {
            let yj = cy + b;
            let dy = yj as f64 - py; // node minus point
            let ry = dy.abs() / rw;
            let wy = self.weight.weight(ry);
            // ∂/∂Y of w(|y_k − Y|/r_w) = w'(r)·(−sign(dy))/r_w
            let dwy_ = if grad.is_some() {
                -self.weight.weight_derivative(ry) * dy.signum() / rw
            } else {
                0.0
            };
            for ((a_, &col), (&wx, &dwx_)) in (-1..=1).zip(&cols).zip(wxs.iter().zip(&dwxs)) {
                let xi = cx + a_;
                let dx = xi as f64 - px;
                w[k] = wx * wy;
                dwx[k] = dwx_ * wy;
                dwy[k] = wx * dwy_;
                p[k] = Vector3::new(1.0, dx, dy);
                nodes[k] = row + col;
                // A += p pᵀ W, entry by entry as (p_i p_j) W, the upper triangle only (A is symmetric)
                let pk = [1.0, dx, dy];
                for i in 0..3 {
                    for j in i..3 {
                        a_up[i][j] += (pk[i] * pk[j]) * w[k];
                    }
                }
                k += 1;
            }
        }
        let a = Matrix3::from_fn(|i, j| if i <= j { a_up[i][j] } else { a_up[j][i] });
        let ill = |condition: f64| IbmError::IllConditioned {
            index,
            x: x.x,
            y: x.y,
            condition,
            limit: self.max_condition,
        };
        let a_inv = a.try_inverse().ok_or_else(|| ill(f64::INFINITY))?;
        let cond = norm1(&a) * norm1(&a_inv);
        if !cond.is_finite() || cond > self.max_condition {
            return Err(ill(cond));
        }
        let gamma: Vector3<f64> = a_inv.column(0).into();
        out.clear();
        for k in 0..9 {
            out.push(nodes[k], gamma.dot(&p[k]) * w[k]);
        }
        if let Some(g) = grad {
            let mut dax = Matrix3::zeros();
            let mut day = Matrix3::zeros();
            for k in 0..9 {
                let ppt = p[k] * p[k].transpose();
                dax += ppt * dwx[k];
                day += ppt * dwy[k];
            }
            // p_k = p(x_k − X) with the centre held fixed at X, so ∂_X p(X − X) = (0, 1, 0).
            let dgx = a_inv * (Vector3::new(0.0, 1.0, 0.0) - dax * gamma);
            let dgy = a_inv * (Vector3::new(0.0, 0.0, 1.0) - day * gamma);
            for k in 0..9 {
                let gp = gamma.dot(&p[k]);
                g.dx[k] = dgx.dot(&p[k]) * w[k] + gp * dwx[k];
                g.dy[k] = dgy.dot(&p[k]) * w[k] + gp * dwy[k];
            }
        }
        Ok(())
    }
}

/// A one-dimensional discrete delta function for tensor-product kernels.
trait Delta1d {
    /// Nodes per axis.
    const WIDTH: usize;
    /// First node (unwrapped) of the support of coordinate x.
    fn first(x: f64) -> i64;
    /// δ(r) and dδ/dr.
    fn eval(r: f64) -> (f64, f64);
}

/// Roma, Grotberg & Peskin (1999) 3-point function (docs/model.md §5.5), r = |d|/Δx:
/// δ = (1 + √(1 − 3r²))/3 for r ≤ ½; (5 − 3r − √(1 − 3(1 − r)²))/6 for ½ < r ≤ 3/2; 0 beyond.
/// 2D weight φ_k = δ(X − x_k) δ(Y − y_k). Moments: Σδ = 1, Σ(x − x_k)δ = 0, Σδ² = 1/2.
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Roma3;

/// Peskin (2002) 4-point cosine-free function, r = |d|/Δx:
/// δ = (3 − 2r + √(1 + 4r − 4r²))/8 for r ≤ 1; (5 − 2r − √(−7 + 12r − 4r²))/8 for 1 < r ≤ 2; 0 beyond.
/// 2D weight φ_k = δ(X − x_k) δ(Y − y_k). Moments: Σδ = 1, Σ_even δ = Σ_odd δ = ½, Σ(x − x_k)δ = 0, Σδ² = 3/8.
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Peskin4;

impl Delta1d for Roma3 {
    const WIDTH: usize = 3;
    #[inline]
    fn first(x: f64) -> i64 {
        x.round() as i64 - 1
    }
    #[inline]
    fn eval(d: f64) -> (f64, f64) {
        let r = d.abs();
        let s = d.signum();
        if r <= 0.5 {
            let q = (1.0 - 3.0 * r * r).sqrt();
            ((1.0 + q) / 3.0, -d / q)
        } else if r <= 1.5 {
            let q = (1.0 - 3.0 * (1.0 - r) * (1.0 - r)).max(0.0).sqrt();
            let dd = if q > 0.0 {
                -0.5 * (1.0 + (1.0 - r) / q)
            } else {
                0.0
            };
            ((5.0 - 3.0 * r - q) / 6.0, s * dd)
        } else {
            (0.0, 0.0)
        }
    }
}

impl Delta1d for Peskin4 {
    const WIDTH: usize = 4;
    #[inline]
    fn first(x: f64) -> i64 {
        x.floor() as i64 - 1
    }
    #[inline]
    fn eval(d: f64) -> (f64, f64) {
        let r = d.abs();
        let s = d.signum();
        if r <= 1.0 {
            let q = (1.0 + 4.0 * r - 4.0 * r * r).sqrt();
            (
                (3.0 - 2.0 * r + q) / 8.0,
                s * (-2.0 + (2.0 - 4.0 * r) / q) / 8.0,
            )
        } else if r <= 2.0 {
            let q = (-7.0 + 12.0 * r - 4.0 * r * r).max(0.0).sqrt();
            let dd = if q > 0.0 {
                (-2.0 - (6.0 - 4.0 * r) / q) / 8.0
            } else {
                0.0
            };
            ((5.0 - 2.0 * r - q) / 8.0, s * dd)
        } else {
            (0.0, 0.0)
        }
    }
}

/// 1D weights of one axis: up to 4 (unwrapped node, wrapped index, δ, dδ/dX), renormalised if nodes were dropped.
#[inline]
fn axis_weights<D: Delta1d>(
    x: f64,
    n: usize,
    periodic: bool,
    out: &mut [(usize, f64, f64); 4],
) -> usize {
    let first = D::first(x);
    let mut m = 0;
    let (mut sum, mut dsum) = (0.0, 0.0);
    for a in 0..D::WIDTH as i64 {
        let i = first + a;
        if !periodic && (i < 0 || i >= n as i64) {
            continue;
        }
        // δ(X − x_k): derivative w.r.t. X is dδ/dr at r = X − x_k.
        let (v, dv) = D::eval(x - i as f64);
        out[m] = (wrap_index(i, n), v, dv);
        sum += v;
        dsum += dv;
        m += 1;
    }
    if !periodic && m < D::WIDTH {
        // Renormalise: φ̂ = φ/S, dφ̂ = (dφ S − φ dS)/S².
        for e in out.iter_mut().take(m) {
            let (v, dv) = (e.1, e.2);
            e.1 = v / sum;
            e.2 = (dv * sum - v * dsum) / (sum * sum);
        }
    }
    m
}

fn build_tensor<D: Delta1d>(
    index: usize,
    x: Pt2,
    shape: &GridShape,
    out: &mut Stencil,
    grad: Option<&mut StencilGradient>,
) -> Result<(), IbmError> {
    let (px, py) = locate(index, x, shape)?;
    let mut wx = [(0usize, 0.0, 0.0); 4];
    let mut wy = [(0usize, 0.0, 0.0); 4];
    let mx = axis_weights::<D>(px, shape.nx, shape.periodic_x, &mut wx);
    let my = axis_weights::<D>(py, shape.ny, shape.periodic_y, &mut wy);
    out.clear();
    let mut g = grad;
    for &(j, vy, dvy) in &wy[..my] {
        for &(i, vx, dvx) in &wx[..mx] {
            let k = out.push(shape.index(i, j), vx * vy);
            if let Some(g) = g.as_deref_mut() {
                g.dx[k] = dvx * vy;
                g.dy[k] = vx * dvy;
            }
        }
    }
    Ok(())
}

impl Kernel for Roma3 {
    const NAME: &'static str = "roma3";
    const WIDTH: usize = 3;
    fn build(
        &self,
        index: usize,
        x: Pt2,
        shape: &GridShape,
        out: &mut Stencil,
        grad: Option<&mut StencilGradient>,
    ) -> Result<(), IbmError> {
        build_tensor::<Self>(index, x, shape, out, grad)
    }
}

impl Kernel for Peskin4 {
    const NAME: &'static str = "peskin4";
    const WIDTH: usize = 4;
    fn build(
        &self,
        index: usize,
        x: Pt2,
        shape: &GridShape,
        out: &mut Stencil,
        grad: Option<&mut StencilGradient>,
    ) -> Result<(), IbmError> {
        build_tensor::<Self>(index, x, shape, out, grad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_index_is_the_euclidean_remainder_near_and_far_outside() {
        // the fast path (one period out) and the fallback (several periods out) against rem_euclid itself
        for n in [1usize, 2, 3, 5, 31] {
            for i in -4 * n as i64 - 3..=4 * n as i64 + 3 {
                assert_eq!(
                    wrap_index(i, n),
                    i.rem_euclid(n as i64) as usize,
                    "wrap_index({i}, {n})"
                );
            }
        }
    }

    fn moments<D: Delta1d>(x: f64) -> (f64, f64, f64, f64) {
        let mut w = [(0usize, 0.0, 0.0); 4];
        let m = axis_weights::<D>(x, 100, true, &mut w);
        let first = D::first(x);
        let (mut s0, mut s1, mut s2, mut d1) = (0.0, 0.0, 0.0, 0.0);
        for (a, e) in w[..m].iter().enumerate() {
            let xi = (first + a as i64) as f64;
            s0 += e.1;
            s1 += (x - xi) * e.1;
            s2 += e.1 * e.1;
            d1 += e.2 * xi;
        }
        (s0, s1, s2, d1)
    }

    #[test]
    fn delta_functions_satisfy_their_published_moments() {
        for k in 0..50 {
            let x = 10.0 + k as f64 / 50.0 + 0.0037;
            let (s0, s1, s2, d1) = moments::<Roma3>(x);
            assert!(
                (s0 - 1.0).abs() < 1e-14 && s1.abs() < 1e-14,
                "Roma Σδ={s0}, Σ(x−x_k)δ={s1} (Roma 1999)"
            );
            assert!(
                (s2 - 0.5).abs() < 1e-12,
                "Roma Σδ² = {s2} != 1/2 (Roma et al. 1999)"
            );
            assert!((d1 - 1.0).abs() < 1e-10, "Roma Σ δ' x_k = {d1} != 1");
            let (s0, s1, s2, d1) = moments::<Peskin4>(x);
            assert!(
                (s0 - 1.0).abs() < 1e-14 && s1.abs() < 1e-14,
                "Peskin Σδ={s0}, Σ(x−x_k)δ={s1} (Peskin 2002)"
            );
            assert!(
                (s2 - 0.375).abs() < 1e-12,
                "Peskin Σδ² = {s2} != 3/8 (Peskin 2002)"
            );
            assert!((d1 - 1.0).abs() < 1e-10, "Peskin Σ δ' x_k = {d1} != 1");
        }
    }

    #[test]
    fn delta_derivatives_match_finite_differences() {
        for k in 1..300 {
            let d = -2.1 + k as f64 * 0.0141;
            let h = 1e-7;
            for (name, f) in [
                ("roma", Roma3::eval as fn(f64) -> (f64, f64)),
                ("peskin", Peskin4::eval),
            ] {
                let fd = (f(d + h).0 - f(d - h).0) / (2.0 * h);
                assert!(
                    (fd - f(d).1).abs() < 1e-5,
                    "{name} dδ/dr at {d}: {} vs fd {fd}",
                    f(d).1
                );
            }
        }
    }
}
