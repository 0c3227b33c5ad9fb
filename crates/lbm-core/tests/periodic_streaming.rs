//! The in-place AA kernel with its periodic wrap-around against a plain two-lattice reference
//! (collide at every node, then push every population to `(x + e_q) mod (nx, ny)`), step by step
//! over both parities of the AA pattern, on fully periodic lattices with distinct values in
//! every slot (so that a population streamed to a wrong node or direction changes the result).
//!
//! The reference shares only the per-node collision and forcing formulas with the crate
//! (`Collision::collide`, `Forcing::source`); streaming, periodicity and the AA storage are
//! independent. Per-node arithmetic is identical, so agreement is expected to be exact.

use lbm_core::d2q9::{C, Q};
use lbm_core::{Bgk, Collision, Forcing, Guo, Lattice, NoForce, Solver, Trt, Vec2};

fn initial(i: usize, j: usize, q: usize) -> f64 {
    // Positive, O(1/9), different in every slot.
    0.1 + 0.01 * (((i * 7 + j * 13 + q * 5) % 17) as f64) / 17.0 + 1e-4 * q as f64
}

fn force_at(i: usize, j: usize) -> Vec2 {
    Vec2::new(
        1e-5 * ((i + 2 * j) % 5) as f64,
        -1e-5 * ((3 * i + j) % 7) as f64,
    )
}

/// One reference step on `f` (indexed `[j * nx + i][q]`).
fn reference_step<C: Collision, F: Forcing>(c: &C, lat: Lattice, f: &mut [[f64; Q]]) {
    let (nx, ny) = (lat.nx, lat.ny);
    let mut post = f.to_vec();
    for j in 0..ny {
        for i in 0..nx {
            let p = &mut post[j * nx + i];
            let rho: f64 = p[0] + p[1] + p[2] + p[3] + p[4] + p[5] + p[6] + p[7] + p[8];
            let jx = p[1] - p[3] + p[5] - p[6] - p[7] + p[8];
            let jy = p[2] - p[4] + p[5] + p[6] - p[7] - p[8];
            let fv = if F::ENABLED {
                force_at(i, j)
            } else {
                Vec2::zeros()
            };
            let inv = 1.0 / rho;
            let ux = (jx + F::VELOCITY_SHIFT * fv.x) * inv;
            let uy = (jy + F::VELOCITY_SHIFT * fv.y) * inv;
            c.collide(p, rho, ux, uy);
            if F::ENABLED {
                let mut src = [0.0; Q];
                F::source(ux, uy, fv.x, fv.y, c.rates(), &mut src);
                for q in 0..Q {
                    p[q] += src[q];
                }
            }
        }
    }
    for j in 0..ny {
        for i in 0..nx {
            for q in 0..Q {
                let ti = (i as i32 + C[q][0]).rem_euclid(nx as i32) as usize;
                let tj = (j as i32 + C[q][1]).rem_euclid(ny as i32) as usize;
                f[tj * nx + ti][q] = post[j * nx + i][q];
            }
        }
    }
}

fn compare<C: Collision, F: Forcing>(c: C, forcing: F, nx: usize, ny: usize, prefetch: bool) {
    let lat = Lattice::periodic(nx, ny);
    let mut s = Solver::new(lat, c, forcing).unwrap();
    s.set_check_interval(0);
    s.set_prefetch_min_bytes(if prefetch { 0 } else { usize::MAX });
    let mut f: Vec<[f64; Q]> = (0..nx * ny)
        .map(|k| std::array::from_fn(|q| initial(k % nx, k / nx, q)))
        .collect();
    for j in 0..ny {
        for i in 0..nx {
            s.set_populations(i, j, &f[j * nx + i]);
            s.body_force_mut()[lat.index(i, j)] = force_at(i, j);
        }
    }
    for step in 1..=6 {
        s.step().unwrap();
        reference_step::<C, F>(&c, lat, &mut f);
        for j in 0..ny {
            for i in 0..nx {
                let got = s.populations(i, j);
                let want = f[j * nx + i];
                assert!(
                    got == want,
                    "{} {}×{} prefetch {prefetch} step {step} node ({i}, {j}): AA kernel {got:?} \
                     vs two-lattice reference {want:?} (exact agreement expected: same per-node \
                     arithmetic)",
                    C::NAME,
                    nx,
                    ny
                );
            }
        }
    }
}

#[test]
fn aa_kernel_matches_two_lattice_reference_on_periodic_lattices() {
    // Odd and even sizes, a lattice narrower than one SIMD vector, one 2 nodes wide, and rows
    // longer than the prefetch distance (128 nodes) with a partial last cache line; with and
    // without the kernel's software prefetch.
    for (nx, ny) in [
        (13, 7),
        (16, 10),
        (3, 5),
        (2, 2),
        (37, 4),
        (203, 3),
        (136, 2),
    ] {
        for prefetch in [false, true] {
            compare(Bgk::new(0.8).unwrap(), NoForce, nx, ny, prefetch);
            compare(Trt::with_tau(0.63).unwrap(), Guo, nx, ny, prefetch);
        }
    }
}
