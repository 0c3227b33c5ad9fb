//! Fields derived from the macroscopic velocity for output and post-processing.
//!
//! [`vorticity_into`]: the out-of-plane vorticity `ω = ∂u_y/∂x − ∂u_x/∂y` by finite differences on the lattice
//! (spacing 1): second-order central differences `(f_{i+1} − f_{i−1})/2` inside and across periodic axes, and
//! second-order one-sided differences `(−3f_0 + 4f_1 − f_2)/2` (mirrored at the far end) on the first and last
//! node of a non-periodic axis (walls, inlet, outlet). Both stencils are exact for fields quadratic in each
//! coordinate (e.g. a Poiseuille profile, including its wall vorticity `∓4u_max/H`).
//! Units: `[u]/Δx`, i.e. `1/Δt` in lattice units.

use crate::{Lattice, LbmError, Vec2};

/// Derivative along one axis at index `k` of `n` samples read through `f`.
#[inline]
fn diff(n: usize, periodic: bool, k: usize, f: impl Fn(usize) -> f64) -> f64 {
    if n < 2 {
        return 0.0;
    }
    if periodic {
        let (p, m) = ((k + 1) % n, (k + n - 1) % n);
        return 0.5 * (f(p) - f(m));
    }
    if n == 2 {
        return f(1) - f(0);
    }
    if k == 0 {
        0.5 * (-3.0 * f(0) + 4.0 * f(1) - f(2))
    } else if k == n - 1 {
        0.5 * (3.0 * f(n - 1) - 4.0 * f(n - 2) + f(n - 3))
    } else {
        0.5 * (f(k + 1) - f(k - 1))
    }
}

/// Writes the vorticity `ω = ∂u_y/∂x − ∂u_x/∂y` of the velocity field `u` (flat index `j·nx + i`) into `out`
/// (module doc: stencils, units). Allocation-free.
///
/// # Errors
/// [`LbmError::LengthMismatch`] if `u` or `out` does not have `nx·ny` entries.
pub fn vorticity_into(lattice: &Lattice, u: &[Vec2], out: &mut [f64]) -> Result<(), LbmError> {
    let n = lattice.len();
    for (what, got) in [("velocity", u.len()), ("vorticity", out.len())] {
        if got != n {
            return Err(LbmError::LengthMismatch {
                what,
                got,
                expected: n,
            });
        }
    }
    let (nx, ny) = (lattice.nx, lattice.ny);
    for j in 0..ny {
        for i in 0..nx {
            let duy_dx = diff(nx, lattice.periodic_x, i, |k| u[j * nx + k].y);
            let dux_dy = diff(ny, lattice.periodic_y, j, |k| u[k * nx + i].x);
            out[j * nx + i] = duy_dx - dux_dy;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_shear_and_rotation_are_exact_everywhere() {
        // u = (a y + c x, b x): ω = b − a at every node, edges included (all stencils exact for linear fields)
        let lat = Lattice::channel(7, 5, false);
        let (a, b, c) = (0.3, -0.7, 0.11);
        let u: Vec<Vec2> = (0..lat.len())
            .map(|k| {
                let (i, j) = ((k % 7) as f64, (k / 7) as f64);
                Vec2::new(a * j + c * i, b * i)
            })
            .collect();
        let mut w = vec![0.0; lat.len()];
        vorticity_into(&lat, &u, &mut w).unwrap();
        for (k, v) in w.iter().enumerate() {
            assert!(
                (v - (b - a)).abs() < 1e-14,
                "node {k}: ω = {v}, analytic {}",
                b - a
            );
        }
    }

    #[test]
    fn poiseuille_vorticity_is_exact_at_the_walls() {
        // u_x = 4 U y (H − y)/H², ω = −∂u_x/∂y = −4U (H − 2y)/H² (analytic; quadratic, so the one-sided
        // second-order stencil at the walls is exact)
        let (nx, ny) = (4, 11);
        let h = (ny - 1) as f64;
        let uu = 0.05;
        let lat = Lattice::channel(nx, ny, true);
        let u: Vec<Vec2> = (0..lat.len())
            .map(|k| {
                let y = (k / nx) as f64;
                Vec2::new(4.0 * uu * y * (h - y) / (h * h), 0.0)
            })
            .collect();
        let mut w = vec![0.0; lat.len()];
        vorticity_into(&lat, &u, &mut w).unwrap();
        for j in 0..ny {
            let want = -4.0 * uu * (h - 2.0 * j as f64) / (h * h);
            for i in 0..nx {
                let got = w[lat.index(i, j)];
                assert!(
                    (got - want).abs() < 1e-15,
                    "({i}, {j}): ω = {got}, analytic {want}"
                );
            }
        }
        assert!(vorticity_into(&lat, &u[..3], &mut w).is_err());
    }
}
