//! Field sampling at arbitrary points and hydrodynamic loads by normal probes (physics.md §5.6; the study's
//! eqs. 14–15).

use crate::{CS2, Element, GridView, IbmError, Kernel, Pt2, Stencil, StencilGradient, Vec2};

/// Velocity-gradient tensor, entry (α, β) = ∂u_α/∂x_β \[1/lu·lu\] = \[lu/lu\].
pub type Mat2 = nalgebra::Matrix2<f64>;

/// Fields sampled at one point by a kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldSample {
    /// Density ρ \[lu\].
    pub rho: f64,
    /// Pressure p = c_s² ρ \[lu\].
    pub pressure: f64,
    /// Velocity u \[lu\].
    pub u: Vec2,
    /// Velocity gradient ∇u, entry (α, β) = ∂u_α/∂x_β \[lu\], from the kernel's shape-function derivatives.
    pub grad_u: Mat2,
}

/// Samples ρ, p = c_s²ρ, u and ∇u at point `x` \[lu\]: ρ(X) = Σ φ_k ρ_k, u(X) = Σ φ_k u_k,
/// ∂_β u_α(X) = Σ_k ∂_β φ_k u_α,k. Exact for linear fields with [`crate::Mls`] (anywhere, walls included).
/// `index` names the point in errors.
pub fn sample<K: Kernel>(
    kernel: &K,
    grid: &GridView<'_>,
    index: usize,
    x: Pt2,
) -> Result<FieldSample, IbmError> {
    grid.validate()?;
    grid.shape.validate(K::WIDTH, K::NAME)?;
    let mut st = Stencil::default();
    let mut g = StencilGradient::default();
    kernel.build(index, x, &grid.shape, &mut st, Some(&mut g))?;
    Ok(sample_with(&st, &g, grid))
}

#[inline]
fn sample_with(st: &Stencil, g: &StencilGradient, grid: &GridView<'_>) -> FieldSample {
    let n = st.len();
    let (mut rho, mut u, mut grad) = (0.0, Vec2::zeros(), Mat2::zeros());
    for (((k, p), dx), dy) in st.iter().zip(g.dx(n)).zip(g.dy(n)) {
        let uk = grid.u[k];
        rho += p * grid.rho[k];
        u += uk * p;
        grad[(0, 0)] += uk.x * dx;
        grad[(0, 1)] += uk.x * dy;
        grad[(1, 0)] += uk.y * dx;
        grad[(1, 1)] += uk.y * dy;
    }
    FieldSample {
        rho,
        pressure: CS2 * rho,
        u,
        grad_u: grad,
    }
}

/// Parameters of the probe load method.
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeParams {
    /// Probe distance h along the outward normal \[Δx\], default 1.2 (the study, physics.md §5.6).
    pub distance: f64,
    /// Dynamic viscosity μ = ρ0 ν \[lu\] (ν = c_s²(τ − ½) for BGK).
    pub mu: f64,
    /// Reference pressure p_ref \[lu\] subtracted from p (no effect on the net force of a closed chain).
    pub p_ref: f64,
}

impl ProbeParams {
    /// Probe parameters with the study's distance 1.2 Δx, viscosity `mu` \[lu\] and p_ref = 0.
    pub fn new(mu: f64) -> Result<Self, IbmError> {
        let p = Self {
            distance: 1.2,
            mu,
            p_ref: 0.0,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the parameters: distance in (0, 5] Δx, μ finite and ≥ 0, p_ref finite.
    pub fn validate(&self) -> Result<(), IbmError> {
        if !(self.distance > 0.0 && self.distance <= 5.0) {
            return Err(IbmError::InvalidParameter {
                name: "ProbeParams::distance",
                value: self.distance,
                accepted: "0 < distance <= 5 (grid spacings)",
            });
        }
        if !(self.mu >= 0.0 && self.mu.is_finite()) {
            return Err(IbmError::InvalidParameter {
                name: "ProbeParams::mu",
                value: self.mu,
                accepted: "finite and >= 0",
            });
        }
        if !self.p_ref.is_finite() {
            return Err(IbmError::InvalidParameter {
                name: "ProbeParams::p_ref",
                value: self.p_ref,
                accepted: "finite",
            });
        }
        Ok(())
    }
}

/// The probe load of one element.
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementLoad {
    /// Pressure at the probe (wall-corrected if accelerations were given), minus p_ref \[lu\].
    pub pressure: f64,
    /// Pressure force −(p − p_ref) n l \[lu force per unit depth\], on the body.
    pub pressure_force: Vec2,
    /// Viscous force (τ·n) l, τ = μ(∇u + ∇uᵀ) \[lu force per unit depth\], on the body.
    pub viscous_force: Vec2,
}

impl ElementLoad {
    /// Total element force F_l = −(p − p_ref) n l + (τ·n) l \[lu\], on the body.
    pub fn force(&self) -> Vec2 {
        self.pressure_force + self.viscous_force
    }
}

/// Sum of element loads and its moment.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadReport {
    /// Σ_l F_l \[lu force per unit depth\], on the body.
    pub force: Vec2,
    /// Pressure part Σ_l −(p_l − p_ref) n_l l_l \[lu\].
    pub pressure_force: Vec2,
    /// Viscous part Σ_l (τ_l·n_l) l_l \[lu\].
    pub viscous_force: Vec2,
    /// Σ_l (X_l − c) × F_l about the given centre \[lu\], z-component.
    pub torque: f64,
}

/// Hydrodynamic loads on a body by normal probes (physics.md §5.6; seed eqs. 14–15):
/// for element l with centroid X_l, outward normal n_l and length l_l, probe X_p = X_l + h n_l (h = 1.2 Δx);
/// p_l = c_s² ρ(X_p) − p_ref (plus ρ (a_l·n_l) h if `accelerations` are given: the wall pressure
/// p(X_p) − (∂p/∂n) h with ∂p/∂n = −ρ a·n, as in the `Loads` source); ∇u(X_p) from the kernel derivatives,
/// taken equal to the wall gradient; τ_l = μ(∇u + ∇uᵀ); F_l = −p_l n_l l_l + (τ_l·n_l) l_l.
///
/// Writes one [`ElementLoad`] per element into `out` (overwrites) and returns the totals with the torque about
/// `centre`. Split element forces to vertices with [`crate::split_to_vertices`]. Allocation-free.
pub fn probe_loads_into<K: Kernel>(
    kernel: &K,
    grid: &GridView<'_>,
    elements: &[Element],
    accelerations: Option<&[Vec2]>,
    params: &ProbeParams,
    centre: Pt2,
    out: &mut [ElementLoad],
) -> Result<LoadReport, IbmError> {
    grid.validate()?;
    params.validate()?;
    grid.shape.validate(K::WIDTH, K::NAME)?;
    crate::ibm::check_len("probe loads out", out.len(), elements.len())?;
    if let Some(a) = accelerations {
        crate::ibm::check_len("accelerations", a.len(), elements.len())?;
    }
    let mut st = Stencil::default();
    let mut g = StencilGradient::default();
    let mut rep = LoadReport::default();
    for (l, (e, o)) in elements.iter().zip(out.iter_mut()).enumerate() {
        let xp = e.centroid + e.normal * params.distance;
        kernel.build(l, xp, &grid.shape, &mut st, Some(&mut g))?;
        let s = sample_with(&st, &g, grid);
        let mut p = s.pressure - params.p_ref;
        if let Some(a) = accelerations {
            p += s.rho * a[l].dot(&e.normal) * params.distance;
        }
        let strain = s.grad_u + s.grad_u.transpose();
        let traction = strain * e.normal * params.mu;
        *o = ElementLoad {
            pressure: p,
            pressure_force: -e.normal * (p * e.length),
            viscous_force: traction * e.length,
        };
        if !(o.force().x.is_finite() && o.force().y.is_finite()) {
            return Err(IbmError::NonFinite {
                what: "probe load",
                index: l,
            });
        }
        rep.pressure_force += o.pressure_force;
        rep.viscous_force += o.viscous_force;
        let f = o.force();
        rep.force += f;
        let r = e.centroid - centre;
        rep.torque += r.x * f.y - r.y * f.x;
    }
    Ok(rep)
}
