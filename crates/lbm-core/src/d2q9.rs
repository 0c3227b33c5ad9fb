//! The D2Q9 velocity set: numbering, weights, opposites, speed of sound.
//!
//! ```text
//!   6   2   5        e_0 = ( 0, 0)   w = 4/9
//!     \ | /          e_1..e_4 = axis-aligned at angle (i−1)π/2, w = 1/9
//!   3 - 0 - 1        e_5..e_8 = diagonal at angle (2i−9)π/4, w = 1/36
//!     / | \
//!   7   4   8        opposites: 1↔3, 2↔4, 5↔7, 6↔8
//! ```
//!
//! The numbering is that of the study (Coclite et al., eq. 3; docs/model.md §3.1). Lattice units:
//! Δx = Δt = 1, speed of sound c_s² = 1/3.

/// Number of discrete velocities.
pub const Q: usize = 9;

/// Discrete velocities e_i as integer lattice vectors `[e_x, e_y]`.
pub const C: [[i32; 2]; Q] = [
    [0, 0],
    [1, 0],
    [0, 1],
    [-1, 0],
    [0, -1],
    [1, 1],
    [-1, 1],
    [-1, -1],
    [1, -1],
];

/// Quadrature weights w_i (sum to 1).
pub const W: [f64; Q] = [
    4.0 / 9.0,
    1.0 / 9.0,
    1.0 / 9.0,
    1.0 / 9.0,
    1.0 / 9.0,
    1.0 / 36.0,
    1.0 / 36.0,
    1.0 / 36.0,
    1.0 / 36.0,
];

/// Index of the opposite velocity: `C[OPPOSITE[i]] == -C[i]`.
pub const OPPOSITE: [usize; Q] = [0, 3, 4, 1, 2, 7, 8, 5, 6];

/// Squared lattice speed of sound c_s² = 1/3 (lattice units).
pub const CS2: f64 = 1.0 / 3.0;

/// Second-order equilibrium f_i^eq = w_i ρ [1 + e_i·u/c_s² + (e_i·u)²/(2c_s⁴) − u²/(2c_s²)]
/// (docs/model.md §3.2), written into `out`.
///
/// Computed by opposite pairs: for a pair (i, ī) the even part w_i ρ (1 + 4.5(e_i·u)² − 1.5u²) is
/// shared and the odd part ±3 w_i ρ e_i·u changes sign, which halves the work of the cell loop.
#[inline(always)]
pub fn equilibrium(rho: f64, ux: f64, uy: f64, out: &mut [f64; Q]) {
    let (even, odd) = equilibrium_parts(rho, ux, uy);
    out[0] = even[0];
    for (k, (a, b)) in PAIRS.iter().enumerate() {
        out[*a] = even[k + 1] + odd[k];
        out[*b] = even[k + 1] - odd[k];
    }
}

/// The opposite pairs (i, ī) with i ∈ {1, 2, 5, 6}, in the order used by [`equilibrium_parts`].
pub const PAIRS: [(usize, usize); 4] = [(1, 3), (2, 4), (5, 7), (6, 8)];

/// Even and odd parts of the equilibrium by pair: `even[0]` is f_0^eq, `even[k + 1]` the common
/// even part of pair `PAIRS[k]`, `odd[k]` the odd part of its first member (the second gets −odd).
#[inline(always)]
pub fn equilibrium_parts(rho: f64, ux: f64, uy: f64) -> ([f64; 5], [f64; 4]) {
    let base = 1.0 - 1.5 * (ux * ux + uy * uy);
    let eu = [ux, uy, ux + uy, uy - ux];
    // Multiplications by the weights, not divisions: a division costs ~10× a multiply in the cell loop.
    let (w1, w2) = (rho * W[1], rho * W[5]);
    let wr = [w1, w1, w2, w2];
    let mut even = [W[0] * rho * base, 0.0, 0.0, 0.0, 0.0];
    let mut odd = [0.0; 4];
    for k in 0..4 {
        even[k + 1] = wr[k] * (4.5 * eu[k]).mul_add(eu[k], base);
        odd[k] = 3.0 * wr[k] * eu[k];
    }
    (even, odd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposite_reverses_velocity() {
        for i in 0..Q {
            let o = OPPOSITE[i];
            assert_eq!(C[o][0], -C[i][0], "OPPOSITE[{i}] x-component");
            assert_eq!(C[o][1], -C[i][1], "OPPOSITE[{i}] y-component");
            assert_eq!(OPPOSITE[o], i, "OPPOSITE is an involution");
        }
    }

    #[test]
    fn numbering_matches_study_angles() {
        // docs/model.md §3.1: i = 1..4 at angle (i−1)π/2, i = 5..8 at (2i−9)π/4.
        for i in 1..Q {
            let ang = if i <= 4 {
                (i as f64 - 1.0) * std::f64::consts::FRAC_PI_2
            } else {
                (2.0 * i as f64 - 9.0) * std::f64::consts::FRAC_PI_4
            };
            let n = if i <= 4 {
                1.0
            } else {
                std::f64::consts::SQRT_2
            };
            assert!((C[i][0] as f64 - n * ang.cos()).abs() < 1e-12, "e_{i} x");
            assert!((C[i][1] as f64 - n * ang.sin()).abs() < 1e-12, "e_{i} y");
        }
    }

    #[test]
    fn pair_equilibrium_matches_the_textbook_formula() {
        let (rho, ux, uy) = (1.03, 0.041, -0.027);
        let mut f = [0.0; Q];
        equilibrium(rho, ux, uy, &mut f);
        let usq = ux * ux + uy * uy;
        for i in 0..Q {
            let eu = C[i][0] as f64 * ux + C[i][1] as f64 * uy;
            let want =
                W[i] * rho * (1.0 + eu / CS2 + eu * eu / (2.0 * CS2 * CS2) - usq / (2.0 * CS2));
            assert!(
                (f[i] - want).abs() < 1e-16,
                "f_eq[{i}] = {} vs {want}",
                f[i]
            );
        }
    }

    #[test]
    fn weights_give_isotropic_moments() {
        let s: f64 = W.iter().sum();
        assert!((s - 1.0).abs() < 1e-15, "Σw = 1");
        for a in 0..2 {
            let m1: f64 = (0..Q).map(|i| W[i] * C[i][a] as f64).sum();
            assert!(m1.abs() < 1e-15, "Σ w e_a = 0");
            for b in 0..2 {
                let m2: f64 = (0..Q).map(|i| W[i] * (C[i][a] * C[i][b]) as f64).sum();
                let want = if a == b { CS2 } else { 0.0 };
                assert!((m2 - want).abs() < 1e-15, "Σ w e_a e_b = c_s² δ_ab");
            }
        }
    }
}
