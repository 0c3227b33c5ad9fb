//! The fused collide–stream kernel (AA pattern, structure of arrays, vectorised over a row).
//!
//! One call of [`row`] updates one lattice row. The nine population slices are passed as nine
//! separate `&mut [f64]` arguments so the compiler knows they do not alias and vectorises the
//! loop over the nodes of the row; each slice is already offset so that node `i` of the row
//! touches index `i` of every slice (see [`PdfField`](crate::PdfField) for the layout):
//!
//! * even step: `f_q = s[q][i]`, collide, `s[q̄][i] = f*_q`;
//! * odd step:  `f_q = s[q̄][i]`, collide, `s[q][i] = f*_q`, with `s[k]` the row `j + e_k,y` of
//!   array k shifted by `e_k,x`.
//!
//! [`row`] and [`moments_row`] are `#[inline(always)]`, as is every helper they call (collision,
//! forcing source, equilibrium), so each entry below compiles its own copy of the whole loop with
//! its own target features: [`row_for`] and [`moments_row_for`] run the copy selected by
//! [`Isa`](crate::simd::Isa) (see [`Simd`](crate::Simd); same source, bitwise identical results).

use crate::Vec2;
use crate::collision::Collision;
use crate::d2q9::Q;
use crate::forcing::Forcing;
use crate::simd::Isa;

/// Nodes per cache line of f64 (64 B).
const LINE: usize = 8;

/// How far ahead (in nodes) the row kernel prefetches each of its nine streams: 128 nodes =
/// 1 KiB = 16 cache lines per stream. Measured on the 4000 × 2000 lattice (docs/performance.md):
/// 128 and 256 gain about 10 % over no prefetch with one and two threads, 512 and 1024 less.
const PREFETCH_DISTANCE: usize = 128;

/// Hint the CPU to fetch the cache line holding `s[i]` into L1 (a no-op off x86-64). `i` must be
/// in bounds; the hint itself never faults and changes no value. Generic over the element type so
/// that the populations (`f64`) and the force field (`Vec2`) share the one `unsafe` block.
#[inline(always)]
fn prefetch<T>(s: &[T], i: usize) {
    debug_assert!(i < s.len());
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    // SAFETY: `_mm_prefetch` is `unsafe` only through its `target_feature(enable = "sse")`
    // attribute (SSE is part of the x86-64 baseline); a prefetch is a hint that reads no value
    // architecturally and cannot fault, and the address is that of an element of `s`.
    unsafe {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        _mm_prefetch::<_MM_HINT_T0>(s.as_ptr().add(i).cast::<i8>());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (s, i);
}

/// Prefetch the body force of the 8 nodes from `i` on (16 B per node: two cache lines).
#[inline(always)]
fn prefetch_force(force: &[Vec2], i: usize) {
    if i + LINE <= force.len() {
        prefetch(force, i);
        prefetch(force, i + LINE / 2);
    }
}

/// Update one row. `force` is the row's body-force density (ignored unless `F::ENABLED`).
/// `PREFETCH` adds software prefetches ahead of the nine streams (for lattices that do not fit
/// in the caches; on cache-resident ones the extra instructions only cost time).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn row<C: Collision, F: Forcing, const ODD: bool, const PREFETCH: bool>(
    collision: &C,
    s0: &mut [f64],
    s1: &mut [f64],
    s2: &mut [f64],
    s3: &mut [f64],
    s4: &mut [f64],
    s5: &mut [f64],
    s6: &mut [f64],
    s7: &mut [f64],
    s8: &mut [f64],
    force: &[Vec2],
) {
    let n = s0.len();
    let (s1, s2, s3, s4) = (&mut s1[..n], &mut s2[..n], &mut s3[..n], &mut s4[..n]);
    let (s5, s6, s7, s8) = (&mut s5[..n], &mut s6[..n], &mut s7[..n], &mut s8[..n]);
    let force = if F::ENABLED { &force[..n] } else { force };
    let rates = collision.rates();
    macro_rules! node {
        ($i:expr) => {{
            let i: usize = $i;
            let mut f: [f64; Q] = if ODD {
                [
                    s0[i], s3[i], s4[i], s1[i], s2[i], s7[i], s8[i], s5[i], s6[i],
                ]
            } else {
                [
                    s0[i], s1[i], s2[i], s3[i], s4[i], s5[i], s6[i], s7[i], s8[i],
                ]
            };
            let rho = f[0] + f[1] + f[2] + f[3] + f[4] + f[5] + f[6] + f[7] + f[8];
            let jx = f[1] - f[3] + f[5] - f[6] - f[7] + f[8];
            let jy = f[2] - f[4] + f[5] + f[6] - f[7] - f[8];
            let inv = 1.0 / rho;
            let (fx, fy) = if F::ENABLED {
                (force[i].x, force[i].y)
            } else {
                (0.0, 0.0)
            };
            let ux = (jx + F::VELOCITY_SHIFT * fx) * inv;
            let uy = (jy + F::VELOCITY_SHIFT * fy) * inv;
            collision.collide(&mut f, rho, ux, uy);
            if F::ENABLED {
                let mut src = [0.0; Q];
                F::source(ux, uy, fx, fy, rates, &mut src);
                for q in 0..Q {
                    f[q] += src[q];
                }
            }
            if ODD {
                s0[i] = f[0];
                s1[i] = f[1];
                s2[i] = f[2];
                s3[i] = f[3];
                s4[i] = f[4];
                s5[i] = f[5];
                s6[i] = f[6];
                s7[i] = f[7];
                s8[i] = f[8];
            } else {
                s0[i] = f[0];
                s3[i] = f[1];
                s4[i] = f[2];
                s1[i] = f[3];
                s2[i] = f[4];
                s7[i] = f[5];
                s8[i] = f[6];
                s5[i] = f[7];
                s6[i] = f[8];
            }
        }};
    }
    if !PREFETCH {
        for i in 0..n {
            node!(i);
        }
        return;
    }
    // Blocks of one cache line per stream; before each block, a software prefetch of the line
    // PREFETCH_DISTANCE nodes ahead in every stream (measured: docs/performance.md).
    let mut blk = 0;
    while blk < n {
        let ahead = blk + PREFETCH_DISTANCE;
        if ahead < n {
            prefetch(s0, ahead);
            prefetch(s1, ahead);
            prefetch(s2, ahead);
            prefetch(s3, ahead);
            prefetch(s4, ahead);
            prefetch(s5, ahead);
            prefetch(s6, ahead);
            prefetch(s7, ahead);
            prefetch(s8, ahead);
            if F::ENABLED {
                prefetch_force(force, ahead);
            }
        }
        let end = (blk + LINE).min(n);
        for i in blk..end {
            node!(i);
        }
        blk = end;
    }
}

/// Moments of one row: ρ = Σ f, u = (Σ f e + s F)/ρ with s = `F::VELOCITY_SHIFT`. The slices are
/// offset as for the kernel: `SWAPPED` reads `f_q = s[q̄][i]` (state before an odd step), else
/// `f_q = s[q][i]`.
#[inline(always)]
pub(crate) fn moments_row<F: Forcing, const SWAPPED: bool>(
    s: [&[f64]; Q],
    force: &[Vec2],
    rho: &mut [f64],
    u: &mut [Vec2],
) {
    let n = rho.len();
    let u = &mut u[..n];
    let [s0, s1, s2, s3, s4, s5, s6, s7, s8] = s;
    let (s0, s1, s2, s3, s4) = (&s0[..n], &s1[..n], &s2[..n], &s3[..n], &s4[..n]);
    let (s5, s6, s7, s8) = (&s5[..n], &s6[..n], &s7[..n], &s8[..n]);
    let force = if F::ENABLED { &force[..n] } else { force };
    for i in 0..n {
        let f: [f64; Q] = if SWAPPED {
            [
                s0[i], s3[i], s4[i], s1[i], s2[i], s7[i], s8[i], s5[i], s6[i],
            ]
        } else {
            [
                s0[i], s1[i], s2[i], s3[i], s4[i], s5[i], s6[i], s7[i], s8[i],
            ]
        };
        let r = f[0] + f[1] + f[2] + f[3] + f[4] + f[5] + f[6] + f[7] + f[8];
        let jx = f[1] - f[3] + f[5] - f[6] - f[7] + f[8];
        let jy = f[2] - f[4] + f[5] + f[6] - f[7] - f[8];
        let (fx, fy) = if F::ENABLED {
            (force[i].x, force[i].y)
        } else {
            (0.0, 0.0)
        };
        let inv = 1.0 / r;
        rho[i] = r;
        u[i] = Vec2::new(
            (jx + F::VELOCITY_SHIFT * fx) * inv,
            (jy + F::VELOCITY_SHIFT * fy) * inv,
        );
    }
}

/// [`row`] compiled with AVX2 and FMA, whatever the build's target features: `mul_add` becomes
/// `vfmadd…pd` and the loop is vectorised over 4 nodes. Safe to call only on a CPU with both
/// features, which [`Isa::Avx2Fma`] attests.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::too_many_arguments)]
fn row_avx2_fma<C: Collision, F: Forcing, const ODD: bool, const PREFETCH: bool>(
    collision: &C,
    s0: &mut [f64],
    s1: &mut [f64],
    s2: &mut [f64],
    s3: &mut [f64],
    s4: &mut [f64],
    s5: &mut [f64],
    s6: &mut [f64],
    s7: &mut [f64],
    s8: &mut [f64],
    force: &[Vec2],
) {
    row::<C, F, ODD, PREFETCH>(collision, s0, s1, s2, s3, s4, s5, s6, s7, s8, force);
}

/// [`moments_row`] compiled with AVX2 and FMA (see [`row_avx2_fma`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn moments_row_avx2_fma<F: Forcing, const SWAPPED: bool>(
    s: [&[f64]; Q],
    force: &[Vec2],
    rho: &mut [f64],
    u: &mut [Vec2],
) {
    moments_row::<F, SWAPPED>(s, force, rho, u);
}

/// [`row`] in the copy selected by `isa` (arguments as for [`row`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn row_for<C: Collision, F: Forcing, const ODD: bool, const PREFETCH: bool>(
    isa: Isa,
    collision: &C,
    s0: &mut [f64],
    s1: &mut [f64],
    s2: &mut [f64],
    s3: &mut [f64],
    s4: &mut [f64],
    s5: &mut [f64],
    s6: &mut [f64],
    s7: &mut [f64],
    s8: &mut [f64],
    force: &[Vec2],
) {
    match isa {
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        // SAFETY: `row_avx2_fma` is `unsafe` to call only through its `target_feature(enable =
        // "avx2,fma")` attribute; `Isa::Avx2Fma` is constructed only by `Isa::select` after
        // `is_x86_feature_detected!` reported both AVX2 and FMA on this CPU.
        Isa::Avx2Fma => unsafe {
            row_avx2_fma::<C, F, ODD, PREFETCH>(
                collision, s0, s1, s2, s3, s4, s5, s6, s7, s8, force,
            )
        },
        Isa::Baseline => {
            row::<C, F, ODD, PREFETCH>(collision, s0, s1, s2, s3, s4, s5, s6, s7, s8, force)
        }
    }
}

/// [`moments_row`] in the copy selected by `isa` (arguments as for [`moments_row`]).
#[inline(always)]
pub(crate) fn moments_row_for<F: Forcing, const SWAPPED: bool>(
    isa: Isa,
    s: [&[f64]; Q],
    force: &[Vec2],
    rho: &mut [f64],
    u: &mut [Vec2],
) {
    match isa {
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        // SAFETY: as in `row_for`: the target features of `moments_row_avx2_fma` (AVX2, FMA)
        // were detected on this CPU before `Isa::Avx2Fma` was constructed.
        Isa::Avx2Fma => unsafe { moments_row_avx2_fma::<F, SWAPPED>(s, force, rho, u) },
        Isa::Baseline => moments_row::<F, SWAPPED>(s, force, rho, u),
    }
}
