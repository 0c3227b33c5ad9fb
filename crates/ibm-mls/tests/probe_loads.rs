//! Normal-probe loads (docs/model.md §5.6) against analytic fields sampled by MLS on a 64 × 64 wall-bounded grid,
//! for a regular 200-gon of radius R = 10 lu (centroid radius R_c = R cos(π/N), element length l = 2R sin(π/N)).
//!
//! - Linear pressure p = p0 + g·x, u = 0: MLS reproduces it exactly, so the probe force is the polygon sum
//!   F = −Σ_l p(X_l + h n_l) n_l l = −(R_c + h) l (N/2) g (Σ n nᵀ = N/2 I for a regular polygon) to round-off.
//! - The same with the acceleration correction p_wall = p(X_p) + ρ (a·n) h and a = −g/ρ (so ∂p/∂n = −ρ a·n
//!   holds): the probe then returns the wall pressure, F = −R_c l (N/2) g.
//! - Potential vortex u_θ = K/r around the polygon (the flow outside a cylinder spinning at Ω = K/R²):
//!   τ_rθ = −2μK/r², so the probe torque is Σ R_c τ_rθ(R_c + h) l = −2μK N l R_c/(R_c + h)²
//!   (→ −4πμΩR² as h → 0). MLS interpolates this curved field to second order: measured 2e-3 (exponential), 2e-4 (cubic); tolerance 5e-3.
//! - `ProbeIntegration::ProbeContour` (control-surface balance over the probe contour, the parallel polygon of apothem
//!   R_c + h, element length l_p = l (R_c + h)/R_c): linear pressure gives −(R_c + h) l_p (N/2) g exactly; the vortex
//!   torque with the probe-point arm is Σ (R_c + h) τ_rθ(R_c + h) l_p = −2μK N l/R_c, the same at every h (the
//!   torque transmitted through any circle of a potential vortex); a uniform stream's momentum flux cancels.

use ibm_mls::{
    CS2, GridShape, GridView, Kernel, MlsCubic, MlsExponential, ProbeIntegration, ProbeParams, Pt2,
    Vec2, chain_elements, circle_vertices, probe_loads_into,
};

const SHAPE: GridShape = GridShape {
    nx: 64,
    ny: 64,
    periodic_x: false,
    periodic_y: false,
};
const N: usize = 200;
const R: f64 = 10.0;

fn centre() -> Pt2 {
    Pt2::new(32.3, 31.8)
}

fn polygon() -> (f64, f64) {
    let a = std::f64::consts::PI / N as f64;
    (R * a.cos(), 2.0 * R * a.sin())
}

fn fields(p: impl Fn(f64, f64) -> f64, u: impl Fn(f64, f64) -> Vec2) -> (Vec<f64>, Vec<Vec2>) {
    let mut rho = vec![0.0; SHAPE.len()];
    let mut vel = vec![Vec2::zeros(); SHAPE.len()];
    for j in 0..SHAPE.ny {
        for i in 0..SHAPE.nx {
            let (x, y) = (i as f64, j as f64);
            rho[SHAPE.index(i, j)] = p(x, y) / CS2;
            vel[SHAPE.index(i, j)] = u(x, y);
        }
    }
    (rho, vel)
}

fn linear_pressure<K: Kernel>(kernel: K) {
    let g = Vec2::new(1e-3, -4e-4);
    let c = centre();
    let (rho, u) = fields(
        |x, y| 0.34 + g.x * (x - c.x) + g.y * (y - c.y),
        |_, _| Vec2::zeros(),
    );
    let grid = GridView {
        shape: SHAPE,
        rho: &rho,
        u: &u,
    };
    let el = chain_elements(&circle_vertices(c, R, N, 0.01)).unwrap();
    let params = ProbeParams::new(0.05).unwrap();
    let mut out = vec![Default::default(); N];
    let rep = probe_loads_into(&kernel, &grid, &el, None, &params, c, &mut out).unwrap();
    let (rc, l) = polygon();
    let exact = -g * ((rc + params.distance) * l * N as f64 / 2.0);
    let err = (rep.force - exact).norm() / exact.norm();
    println!(
        "{}: linear p, probe force {:?} vs exact {:?}, rel err {err:.2e}",
        K::NAME,
        rep.force,
        exact
    );
    assert!(
        err < 1e-9,
        "{}: probe pressure force rel. error {err} > 1e-9 (analytic polygon sum)",
        K::NAME
    );
    assert!(
        rep.viscous_force.norm() < 1e-14,
        "no viscous force in a fluid at rest: {:?}",
        rep.viscous_force
    );

    // With the acceleration correction and a = −g/ρ: wall pressure.
    let acc: Vec<Vec2> = el
        .iter()
        .map(|e| {
            let rho_p = (0.34 + g.dot(&(e.centroid + e.normal * params.distance - c))) / CS2;
            -g / rho_p
        })
        .collect();
    let rep = probe_loads_into(&kernel, &grid, &el, Some(&acc), &params, c, &mut out).unwrap();
    let exact = -g * (rc * l * N as f64 / 2.0);
    let err = (rep.force - exact).norm() / exact.norm();
    assert!(
        err < 1e-9,
        "{}: wall-corrected pressure force rel. error {err} > 1e-9",
        K::NAME
    );
}

#[test]
fn probe_pressure_force_of_a_linear_pressure_field_is_exact() {
    linear_pressure(MlsExponential::default());
    linear_pressure(MlsCubic::default());
}

#[test]
fn probe_viscous_torque_of_a_potential_vortex_matches_the_analytic_shear() {
    let c = centre();
    let k = 0.1; // u_θ(R) = 0.01 lu
    let mu = 0.1;
    let (rho, u) = fields(
        |x, y| {
            let r2 = (x - c.x).powi(2) + (y - c.y).powi(2);
            0.34 - 0.5 * k * k / r2.max(1.0)
        },
        |x, y| {
            let (dx, dy) = (x - c.x, y - c.y);
            let r2 = (dx * dx + dy * dy).max(1.0);
            Vec2::new(-dy, dx) * (k / r2)
        },
    );
    let grid = GridView {
        shape: SHAPE,
        rho: &rho,
        u: &u,
    };
    let el = chain_elements(&circle_vertices(c, R, N, 0.01)).unwrap();
    let params = ProbeParams::new(mu).unwrap();
    let (rc, l) = polygon();
    let exact = -2.0 * mu * k * N as f64 * l * rc / (rc + params.distance).powi(2);
    let mut out = vec![Default::default(); N];
    for (name, rep) in [
        (
            "mls-exponential",
            probe_loads_into(
                &MlsExponential::default(),
                &grid,
                &el,
                None,
                &params,
                c,
                &mut out,
            )
            .unwrap(),
        ),
        (
            "mls-cubic",
            probe_loads_into(&MlsCubic::default(), &grid, &el, None, &params, c, &mut out).unwrap(),
        ),
    ] {
        let err = (rep.torque - exact).abs() / exact.abs();
        println!(
            "{name}: vortex torque {:.6e} vs analytic {exact:.6e}, rel err {err:.2e}; |F| = {:.2e}",
            rep.torque,
            rep.force.norm()
        );
        assert!(
            err < 5e-3,
            "{name}: probe torque rel. error {err} > 5e-3 (analytic τ_rθ = −2μK/r²; measured 2e-3)"
        );
        // By symmetry the net force vanishes; allow the interpolation error of the curved field.
        assert!(
            rep.force.norm() < 1e-2 * exact.abs() / R,
            "{name}: net force {:?} not ≈ 0",
            rep.force
        );
    }
}

#[test]
fn probe_contour_integration_is_exact_for_linear_pressure_and_transmits_the_vortex_torque() {
    let c = centre();
    let el = chain_elements(&circle_vertices(c, R, N, 0.01)).unwrap();
    let (rc, l) = polygon();
    let mut out = vec![Default::default(); N];
    let kernel = MlsExponential::default();
    // Linear pressure, fluid at rest.
    let g = Vec2::new(1e-3, -4e-4);
    let (rho, u) = fields(
        |x, y| 0.34 + g.x * (x - c.x) + g.y * (y - c.y),
        |_, _| Vec2::zeros(),
    );
    let grid = GridView {
        shape: SHAPE,
        rho: &rho,
        u: &u,
    };
    for h in [0.5, 1.2, 2.0] {
        let params = ProbeParams {
            distance: h,
            integration: ProbeIntegration::ProbeContour,
            ..ProbeParams::new(0.05).unwrap()
        };
        let rep = probe_loads_into(&kernel, &grid, &el, None, &params, c, &mut out).unwrap();
        let lp = l * (rc + h) / rc;
        let exact = -g * ((rc + h) * lp * N as f64 / 2.0);
        let err = (rep.force - exact).norm() / exact.norm();
        assert!(
            err < 1e-9,
            "h = {h}: contour pressure force rel. error {err} > 1e-9 (analytic: −g × area of the contour polygon)"
        );
    }
    // Potential vortex: the torque through the contour does not depend on h.
    let (k, mu) = (0.1, 0.1);
    let (rho, u) = fields(
        |x, y| {
            let r2 = (x - c.x).powi(2) + (y - c.y).powi(2);
            0.34 - 0.5 * k * k / r2.max(1.0)
        },
        |x, y| {
            let (dx, dy) = (x - c.x, y - c.y);
            let r2 = (dx * dx + dy * dy).max(1.0);
            Vec2::new(-dy, dx) * (k / r2)
        },
    );
    let grid = GridView {
        shape: SHAPE,
        rho: &rho,
        u: &u,
    };
    let exact = -2.0 * mu * k * N as f64 * l / rc;
    for h in [1.2, 2.0, 3.0] {
        let params = ProbeParams {
            distance: h,
            integration: ProbeIntegration::ProbeContour,
            ..ProbeParams::new(mu).unwrap()
        };
        let rep = probe_loads_into(&kernel, &grid, &el, None, &params, c, &mut out).unwrap();
        let err = (rep.torque - exact).abs() / exact.abs();
        println!(
            "h = {h}: contour vortex torque {:.6e} vs {exact:.6e}, rel err {err:.2e}",
            rep.torque
        );
        assert!(
            err < 5e-3,
            "h = {h}: contour torque rel. error {err} > 5e-3 (analytic −2μK N l/R_c, independent of h)"
        );
    }
    // Uniform stream at uniform density: element fluxes ρU(U·n)l_p are non-zero but cancel on the closed contour.
    let (rho, u) = fields(|_, _| 0.34, |_, _| Vec2::new(0.07, -0.03));
    let grid = GridView {
        shape: SHAPE,
        rho: &rho,
        u: &u,
    };
    let params = ProbeParams {
        integration: ProbeIntegration::ProbeContour,
        ..ProbeParams::new(0.05).unwrap()
    };
    let rep = probe_loads_into(&kernel, &grid, &el, None, &params, c, &mut out).unwrap();
    let largest = out.iter().map(|o| o.force().norm()).fold(0.0, f64::max);
    assert!(
        largest > 1e-4,
        "element momentum fluxes should not vanish: {largest}"
    );
    assert!(
        rep.force.norm() < 1e-12,
        "uniform stream: net contour force {:?} != 0 (closed contour)",
        rep.force
    );
}
