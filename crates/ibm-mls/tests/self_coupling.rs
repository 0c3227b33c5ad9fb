//! Translation invariance of the transfer kernels, measured by the self-coupling `S(X) = Σ_k φ_k(X)²`.
//!
//! Spreading a force `F` from a marker at `X` and interpolating the grid field back at `X` returns `S(X)·F` (before
//! the fluid responds), so `S` sets how strongly a marker feels its own force. A kernel whose `S` depends on where
//! `X` sits inside the grid cell lets two markers of the same membrane respond differently to the same force, which
//! feeds marker-scale drift (markers bunching in pairs along a chain) that nothing restores. Peskin (2002, Acta
//! Numerica 11:479, §6) builds his 4-point function so that `Σ_j δ(r − j)² = 3/8` for every `r`; the Roma–Grotberg–
//! Peskin (1999, J. Comput. Phys. 153:509) 3-point function has `1/2`. The tensor products are then exactly
//! invariant in 2D (`9/64` and `1/4`). The MLS kernels are not: their variation across a cell is measured here and
//! quoted in capillary-cases' `KernelKind` (why its default is the cubic spline).
//!
//! `cargo test -p ibm-mls --release --test self_coupling -- --nocapture` prints the table.

use ibm_mls::{GridShape, Kernel, MlsCubic, MlsExponential, Peskin4, Pt2, Roma3, Stencil};

/// (min, max) of `S(X)` over a 41 × 41 lattice of offsets in one interior cell.
fn self_coupling_range<K: Kernel>(kernel: K) -> (f64, f64) {
    let shape = GridShape {
        nx: 24,
        ny: 24,
        periodic_x: false,
        periodic_y: false,
    };
    let mut st = Stencil::default();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for a in 0..=40 {
        for b in 0..=40 {
            let x = Pt2::new(11.0 + a as f64 / 40.0, 11.0 + b as f64 / 40.0);
            kernel.build(0, x, &shape, &mut st, None).unwrap();
            let s: f64 = st.phi().iter().map(|p| p * p).sum();
            lo = lo.min(s);
            hi = hi.max(s);
        }
    }
    (lo, hi)
}

#[test]
fn tensor_kernels_have_a_constant_self_coupling() {
    for (name, (lo, hi), exact) in [
        ("peskin4", self_coupling_range(Peskin4), 9.0 / 64.0),
        ("roma3", self_coupling_range(Roma3), 0.25),
    ] {
        println!("{name}: S in [{lo:.6}, {hi:.6}]");
        assert!(
            (lo - exact).abs() < 1e-12 && (hi - exact).abs() < 1e-12,
            "{name}: Σφ² must be {exact} at every offset (Peskin 2002 §6; Roma et al. 1999), got [{lo}, {hi}]"
        );
    }
}

#[test]
fn mls_self_coupling_varies_across_the_cell() {
    // The bounds are the exponential weight's analytic limits, not fitted values. At a cell centre the MLS weights of
    // the four corner nodes are equal by symmetry and, with the outer nodes' weights ≈ e⁻¹⁰ of theirs, carry the
    // partition of unity alone: φ = 1/4 each, S = 4 · (1/4)² = 1/4. On a node the weight exp[−(r/0.3)²] (r in units
    // of r_w = 1.5Δx) gives its neighbours e^(−(1/1.5)²/0.09) ≈ 0.007 of the centre's, so φ is nearly the Kronecker
    // delta and S → 1 (nearest-node limit). The cubic spline (r_w = 1.6Δx) spreads a node over its neighbours and
    // varies less. Printed: exponential [0.2500, 0.9449] (×3.8), cubic spline [0.2496, 0.4860] (×1.95).
    let (elo, ehi) = self_coupling_range(MlsExponential::default());
    let (clo, chi) = self_coupling_range(MlsCubic::default());
    println!(
        "mls_exponential: S in [{elo:.4}, {ehi:.4}], max/min {:.2}",
        ehi / elo
    );
    println!(
        "mls_cubic_spline: S in [{clo:.4}, {chi:.4}], max/min {:.2}",
        chi / clo
    );
    assert!(
        (elo - 0.25).abs() < 1e-3,
        "MLS exponential: min S = {elo}, expected 1/4 (four equal corner weights at the cell centre)"
    );
    assert!(
        ehi > 0.9,
        "MLS exponential: max S = {ehi}, expected near 1 (nearest-node limit on a node, neighbours' weight ≈ 0.007)"
    );
    assert!(
        chi / clo < ehi / elo,
        "the cubic-spline weight must be more translation-invariant than the exponential one: {} vs {}",
        chi / clo,
        ehi / elo
    );
}
