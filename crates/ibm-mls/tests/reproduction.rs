//! Shape-function identities (docs/model.md §5.2, [derived]): partition of unity Σφ_k = 1, linear reproduction
//! Σφ_k x_k = X, derivative identities Σ∂_Xφ_k = 0, Σ∂_Xφ_k x_k = 1, Σ∂_Xφ_k y_k = 0 (y alike), derivatives equal
//! to finite differences of φ, and exact interpolation of linear fields and their gradients — for random points,
//! walls and corners included (MLS), interior and near walls (tensor kernels: partition of unity only near walls).

use ibm_mls::{
    CS2, GridShape, GridView, Kernel, MlsCubic, MlsExponential, Peskin4, Pt2, Roma3, Stencil,
    StencilGradient, Vec2, sample, sample_velocity,
};
use proptest::prelude::*;

const TOL: f64 = 1e-11;

/// Node coordinates of a flat index, unwrapped to the periodic image nearest to `x`.
fn node_xy(shape: &GridShape, k: usize, x: Pt2) -> (f64, f64) {
    let (mut xi, mut yj) = ((k % shape.nx) as f64, (k / shape.nx) as f64);
    if shape.periodic_x {
        xi += shape.nx as f64 * ((x.x - xi) / shape.nx as f64).round();
    }
    if shape.periodic_y {
        yj += shape.ny as f64 * ((x.y - yj) / shape.ny as f64).round();
    }
    (xi, yj)
}

fn identities<K: Kernel>(
    kernel: K,
    shape: GridShape,
    x: Pt2,
    linear: bool,
) -> Result<(), TestCaseError> {
    let mut st = Stencil::default();
    let mut g = StencilGradient::default();
    kernel
        .build(0, x, &shape, &mut st, Some(&mut g))
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let n = st.len();
    let (mut s0, mut sx, mut sy) = (0.0, 0.0, 0.0);
    let (mut dx0, mut dxx, mut dxy, mut dy0, mut dyx, mut dyy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (((k, p), gx), gy) in st.iter().zip(g.dx(n)).zip(g.dy(n)) {
        let (xi, yj) = node_xy(&shape, k, x);
        s0 += p;
        sx += p * xi;
        sy += p * yj;
        dx0 += gx;
        dxx += gx * xi;
        dxy += gx * yj;
        dy0 += gy;
        dyx += gy * xi;
        dyy += gy * yj;
    }
    // Compare with the wrapped point coordinates: unwrapped node images are nearest to x itself.
    prop_assert!(
        (s0 - 1.0).abs() < TOL,
        "{}: Σφ = {s0} != 1 at {x:?}",
        K::NAME
    );
    prop_assert!(
        dx0.abs() < 1e-9 && dy0.abs() < 1e-9,
        "{}: Σ∇φ = ({dx0}, {dy0}) != 0 at {x:?}",
        K::NAME
    );
    if linear {
        prop_assert!(
            (sx - x.x).abs() < 1e-10 && (sy - x.y).abs() < 1e-10,
            "{}: Σφx = ({sx}, {sy}) != {x:?}",
            K::NAME
        );
        prop_assert!(
            (dxx - 1.0).abs() < 1e-9 && dxy.abs() < 1e-9,
            "{}: Σ∂xφ (x, y) = ({dxx}, {dxy}) != (1, 0)",
            K::NAME
        );
        prop_assert!(
            dyx.abs() < 1e-9 && (dyy - 1.0).abs() < 1e-9,
            "{}: Σ∂yφ (x, y) = ({dyx}, {dyy}) != (0, 1)",
            K::NAME
        );
    }
    Ok(())
}

/// ∂φ_k/∂X against central differences of φ_k (same stencil nodes), relative to the largest derivative.
fn derivative_fd<K: Kernel>(kernel: K, shape: GridShape, x: Pt2) -> Result<(), TestCaseError> {
    let h = 1e-6;
    let mut st = Stencil::default();
    let mut g = StencilGradient::default();
    kernel.build(0, x, &shape, &mut st, Some(&mut g)).unwrap();
    let n = st.len();
    for (axis, d) in [(0, Vec2::new(h, 0.0)), (1, Vec2::new(0.0, h))] {
        let (mut sp, mut sm) = (Stencil::default(), Stencil::default());
        if kernel.build(0, x + d, &shape, &mut sp, None).is_err()
            || kernel.build(0, x - d, &shape, &mut sm, None).is_err()
        {
            return Ok(()); // on a wall: x ± h leaves the domain
        }
        if sp.nodes() != st.nodes() || sm.nodes() != st.nodes() {
            return Ok(()); // the stencil block changes within ±h: derivative not defined by differences here
        }
        let an = if axis == 0 { g.dx(n) } else { g.dy(n) };
        for k in 0..n {
            let fd = (sp.phi()[k] - sm.phi()[k]) / (2.0 * h);
            prop_assert!(
                (fd - an[k]).abs() < 1e-5,
                "{}: ∂φ_{k}/∂x{axis} = {} vs FD {fd} at {x:?}",
                K::NAME,
                an[k]
            );
        }
    }
    Ok(())
}

fn walls() -> GridShape {
    GridShape {
        nx: 12,
        ny: 9,
        periodic_x: false,
        periodic_y: false,
    }
}
fn periodic() -> GridShape {
    GridShape {
        nx: 10,
        ny: 7,
        periodic_x: true,
        periodic_y: true,
    }
}

/// Points anywhere in the wall-bounded domain [0, 11] × [0, 8], with a quarter of the draws snapped onto a wall.
fn wall_point() -> impl Strategy<Value = Pt2> {
    (0.0..=11.0f64, 0.0..=8.0f64, 0u8..8).prop_map(|(x, y, s)| match s {
        0 => Pt2::new(0.0, y),
        1 => Pt2::new(11.0, y),
        2 => Pt2::new(x, 0.0),
        3 => Pt2::new(11.0, 8.0),
        _ => Pt2::new(x, y),
    })
}

fn interior(x: Pt2, margin: f64) -> bool {
    x.x >= margin && x.x <= 11.0 - margin && x.y >= margin && x.y <= 8.0 - margin
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn mls_reproduces_linear_fields_everywhere_including_walls(x in wall_point()) {
        identities(MlsExponential::default(), walls(), x, true)?;
        identities(MlsCubic::default(), walls(), x, true)?;
    }

    #[test]
    fn mls_identities_hold_on_periodic_grids_with_unwrapped_positions(x in -30.0..30.0f64, y in -30.0..30.0f64) {
        identities(MlsExponential::default(), periodic(), Pt2::new(x, y), true)?;
        identities(MlsCubic::default(), periodic(), Pt2::new(x, y), true)?;
        identities(Roma3, periodic(), Pt2::new(x, y), true)?;
        identities(Peskin4, periodic(), Pt2::new(x, y), true)?;
    }

    #[test]
    fn tensor_kernels_reproduce_linear_fields_inside_and_sum_to_one_near_walls(x in wall_point()) {
        identities(Roma3, walls(), x, interior(x, 0.5))?;
        identities(Peskin4, walls(), x, interior(x, 1.0))?;
    }

    #[test]
    fn shape_function_derivatives_match_finite_differences(x in wall_point()) {
        derivative_fd(MlsExponential::default(), walls(), x)?;
        derivative_fd(MlsCubic::default(), walls(), x)?;
        if interior(x, 1.0) {
            derivative_fd(Roma3, walls(), x)?;
            derivative_fd(Peskin4, walls(), x)?;
        }
    }

    #[test]
    fn mls_samples_linear_fields_and_their_gradients_exactly(
        x in wall_point(),
        c in proptest::array::uniform9(-1.0..1.0f64),
    ) {
        let shape = walls();
        let ux = |x: f64, y: f64| c[0] + c[1] * x + c[2] * y;
        let uy = |x: f64, y: f64| c[3] + c[4] * x + c[5] * y;
        let rho = |x: f64, y: f64| 2.0 + c[6] + 0.1 * (c[7] * x + c[8] * y);
        let mut u = vec![Vec2::zeros(); shape.len()];
        let mut r = vec![0.0; shape.len()];
        for j in 0..shape.ny {
            for i in 0..shape.nx {
                let (xi, yj) = (i as f64, j as f64);
                u[shape.index(i, j)] = Vec2::new(ux(xi, yj), uy(xi, yj));
                r[shape.index(i, j)] = rho(xi, yj);
            }
        }
        let grid = GridView { shape, rho: &r, u: &u };
        for s in [sample(&MlsExponential::default(), &grid, 0, x).unwrap(), sample(&MlsCubic::default(), &grid, 0, x).unwrap()] {
            prop_assert!((s.u - Vec2::new(ux(x.x, x.y), uy(x.x, x.y))).norm() < 1e-10, "u(X) = {:?}", s.u);
            prop_assert!((s.pressure - CS2 * rho(x.x, x.y)).abs() < 1e-10, "p(X) = {}", s.pressure);
            let exact = ibm_mls::Mat2::new(c[1], c[2], c[4], c[5]);
            prop_assert!((s.grad_u - exact).abs().max() < 1e-9, "∇u = {:?}, exact {:?}", s.grad_u, exact);
        }
        // the velocity-only sampler is the same interpolation, bitwise, for every kernel
        prop_assert_eq!(sample_velocity(&MlsExponential::default(), &grid, 0, x).unwrap(), sample(&MlsExponential::default(), &grid, 0, x).unwrap().u);
        prop_assert_eq!(sample_velocity(&MlsCubic::default(), &grid, 0, x).unwrap(), sample(&MlsCubic::default(), &grid, 0, x).unwrap().u);
        if interior(x, 1.0) {
            prop_assert_eq!(sample_velocity(&Roma3, &grid, 0, x).unwrap(), sample(&Roma3, &grid, 0, x).unwrap().u);
            prop_assert_eq!(sample_velocity(&Peskin4, &grid, 0, x).unwrap(), sample(&Peskin4, &grid, 0, x).unwrap().u);
        }
    }
}

#[test]
fn default_weights_keep_the_moment_matrix_well_conditioned_at_walls_and_corners() {
    // The ill-conditioning check must not fire on the defaults: sweep a fine lattice of points including corners.
    let shape = walls();
    let strict = MlsExponential::default().with_max_condition(1e4).unwrap();
    let strict_c = MlsCubic::default().with_max_condition(1e4).unwrap();
    let mut st = Stencil::default();
    for a in 0..=110 {
        for b in 0..=80 {
            let x = Pt2::new(a as f64 * 0.1, b as f64 * 0.1);
            strict
                .build(0, x, &shape, &mut st, None)
                .unwrap_or_else(|e| panic!("exponential: {e}"));
            strict_c
                .build(0, x, &shape, &mut st, None)
                .unwrap_or_else(|e| panic!("cubic: {e}"));
        }
    }
}
