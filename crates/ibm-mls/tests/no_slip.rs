//! Fixed circular cylinder with direct forcing in a uniform stream: no-slip residual at the markers after forcing
//! (physics.md §5.4: "for a fixed cylinder the residual |U(X_l) − U^d|/U_ref after correction is O(10⁻²) or
//! smaller").
//!
//! The fluid is a synthetic unforced field u* = (U_ref, 0), ρ = 1 on a 64 × 48 grid; the post-force velocity is the
//! one the Guo-forced fluid reports, u* + Δf/(2ρ) (half-shift scheme). This isolates the transfer operator from the
//! flow solver: the residual is (I − I S Γ)ⁱ applied to the initial slip.

use ibm_mls::{
    DirectForcingScheme, GridForceMut, GridShape, GridView, Ibm, IbmConfig, Kernel, MarkerSet, MlsCubic, MlsExponential,
    Peskin4, Pt2, Roma3, Spreading, Vec2, circle_vertices,
};

const U_REF: f64 = 0.05;

fn slip<K: Kernel>(kernel: K, iterations: usize, spreading: Spreading, n_markers: usize) -> f64 {
    try_slip(kernel, iterations, spreading, n_markers).unwrap_or(f64::NAN)
}

fn try_slip<K: Kernel>(kernel: K, iterations: usize, spreading: Spreading, n_markers: usize) -> Result<f64, ibm_mls::IbmError> {
    let shape = GridShape { nx: 64, ny: 48, periodic_x: true, periodic_y: false };
    let rho = vec![1.0; shape.len()];
    let u = vec![Vec2::new(U_REF, 0.0); shape.len()];
    let mut force = vec![Vec2::zeros(); shape.len()];
    let verts = circle_vertices(Pt2::new(30.3, 23.7), 8.0, n_markers, 0.1);
    let mut body = MarkerSet::fixed_from_chain(&verts)?;
    let cfg = IbmConfig { iterations, spreading, scheme: DirectForcingScheme::HalfShift };
    let mut ibm = Ibm::new(kernel, cfg)?;
    let grid = GridView { shape, rho: &rho, u: &u };
    let rep = ibm.couple(&mut [&mut body], &grid, &mut GridForceMut { shape, force: &mut force })?;
    Ok(rep.max_slip / U_REF)
}

#[test]
fn explore() {
    for n in [32usize, 40, 50, 64] {
        for it in [1usize, 2, 3, 5, 10] {
            println!(
                "n={n} it={it}: exp {:.3e} eps {:.3e} | cubic {:.3e} | roma {:.3e} eps {:.3e} | peskin {:.3e}",
                slip(MlsExponential::default(), it, Spreading::Plain, n),
                slip(MlsExponential::default(), it, Spreading::Epsilon, n),
                slip(MlsCubic::default(), it, Spreading::Plain, n),
                slip(Roma3, it, Spreading::Plain, n),
                slip(Roma3, it, Spreading::Epsilon, n),
                slip(Peskin4, it, Spreading::Plain, n),
            );
        }
    }
}
