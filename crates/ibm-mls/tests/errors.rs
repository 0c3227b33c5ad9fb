//! Bad input is a typed error naming the parameter (or marker) and the limit; never a panic or a NaN.

use ibm_mls::{
    Exponential, GridForceMut, GridShape, GridView, Ibm, IbmConfig, IbmError, Kernel, Mls,
    MlsExponential, Peskin4, ProbeParams, Pt2, Stencil, Vec2, WeightFunction,
};

/// A degenerate weight with support 0.6 Δx: fine between nodes (4 nodes weigh), singular at a node (only one does).
#[derive(Debug, Clone, Copy)]
struct Narrow;
impl WeightFunction for Narrow {
    const NAME: &'static str = "narrow";
    fn support(&self) -> f64 {
        0.6
    }
    fn weight(&self, r: f64) -> f64 {
        if r <= 1.0 { 1.0 - r } else { 0.0 }
    }
    fn weight_derivative(&self, r: f64) -> f64 {
        if r <= 1.0 { -1.0 } else { 0.0 }
    }
}

const SHAPE: GridShape = GridShape {
    nx: 10,
    ny: 8,
    periodic_x: false,
    periodic_y: true,
};

#[test]
fn ill_conditioned_moment_matrix_names_the_marker_and_its_position() {
    let mut ibm = Ibm::new(Mls::new(Narrow), IbmConfig::default()).unwrap();
    let pos = [Pt2::new(2.5, 2.5), Pt2::new(4.0, 3.0)];
    let err = ibm.rebuild(&pos, &[1.0, 1.0], SHAPE).unwrap_err();
    match err {
        IbmError::IllConditioned {
            index,
            x,
            y,
            condition,
            ..
        } => {
            assert_eq!(
                (index, x, y),
                (1, 4.0, 3.0),
                "error must name marker 1 at (4, 3)"
            );
            assert!(
                condition.is_infinite() || condition > 1e8,
                "condition {condition}"
            );
        }
        e => panic!("expected IllConditioned, got {e:?}"),
    }
    assert!(
        err.to_string().contains("(4, 3)"),
        "message names the position: {err}"
    );
}

#[test]
fn markers_outside_the_domain_or_non_finite_are_errors() {
    let k = MlsExponential::default();
    let mut st = Stencil::default();
    for p in [
        Pt2::new(-0.01, 3.0),
        Pt2::new(9.01, 3.0),
        Pt2::new(f64::NAN, 1.0),
        Pt2::new(1.0, f64::INFINITY),
    ] {
        let r = k.build(7, p, &SHAPE, &mut st, None);
        assert!(
            matches!(r, Err(IbmError::OutsideDomain { index: 7, .. })),
            "{p:?}: {r:?}"
        );
    }
    // Periodic y: any finite y is accepted (wrapped).
    assert!(
        k.build(0, Pt2::new(3.0, -17.3), &SHAPE, &mut st, None)
            .is_ok()
    );
}

#[test]
fn bad_sizes_and_parameters_are_errors() {
    let mut ibm = Ibm::new(Peskin4, IbmConfig::default()).unwrap();
    let small = GridShape {
        nx: 3,
        ny: 8,
        periodic_x: true,
        periodic_y: true,
    };
    assert!(matches!(
        ibm.rebuild(&[Pt2::new(1.0, 1.0)], &[1.0], small),
        Err(IbmError::GridTooSmall {
            axis: "x",
            len: 3,
            min: 4,
            ..
        })
    ));
    assert!(matches!(
        ibm.rebuild(&[Pt2::new(1.0, 1.0)], &[], SHAPE),
        Err(IbmError::LengthMismatch { .. })
    ));
    assert!(matches!(
        ibm.rebuild(&[Pt2::new(1.0, 1.0)], &[0.0], SHAPE),
        Err(IbmError::InvalidElementLength { index: 0, .. })
    ));
    assert!(matches!(
        Ibm::new(
            Peskin4,
            IbmConfig {
                iterations: 0,
                ..IbmConfig::default()
            }
        ),
        Err(IbmError::InvalidParameter {
            name: "IbmConfig::iterations",
            ..
        })
    ));
    assert!(matches!(
        Exponential::new(0.3, 0.5),
        Err(IbmError::InvalidParameter { .. })
    ));
    assert!(matches!(
        ProbeParams::new(-1.0),
        Err(IbmError::InvalidParameter {
            name: "ProbeParams::mu",
            ..
        })
    ));
    // Using the cache before rebuild, or with a different marker count.
    let ibm2 = Ibm::new(MlsExponential::default(), IbmConfig::default()).unwrap();
    let mut out = vec![Vec2::zeros(); 2];
    let u = vec![Vec2::zeros(); SHAPE.len()];
    assert!(matches!(
        ibm2.interpolate_vector_into(&SHAPE, &u, &mut out),
        Err(IbmError::StaleCache { .. })
    ));
}

#[test]
fn non_positive_density_is_an_error_not_a_nan() {
    let mut ibm = Ibm::new(MlsExponential::default(), IbmConfig::default()).unwrap();
    ibm.rebuild(&[Pt2::new(4.2, 3.3)], &[1.0], SHAPE).unwrap();
    let mut rho = vec![1.0; SHAPE.len()];
    rho[SHAPE.index(4, 3)] = 0.0;
    let u = vec![Vec2::zeros(); SHAPE.len()];
    let mut f = vec![Vec2::zeros(); SHAPE.len()];
    let grid = GridView {
        shape: SHAPE,
        rho: &rho,
        u: &u,
    };
    let r = ibm.direct_forcing(
        &[Vec2::new(0.1, 0.0)],
        &grid,
        &mut GridForceMut {
            shape: SHAPE,
            force: &mut f,
        },
    );
    assert!(
        matches!(r, Err(IbmError::NonFinite { index: 0, .. })),
        "{r:?}"
    );
    assert!(f.iter().all(|v| v.x.is_finite() && v.y.is_finite()));
}

#[test]
fn retraction_and_probe_contour_reject_bad_geometry_with_typed_errors() {
    use ibm_mls::{
        MarkerSet, ProbeIntegration, chain_elements, circle_vertices, offset_chain,
        probe_loads_into,
    };
    let c = Pt2::new(20.0, 20.0);
    let circle = circle_vertices(c, 3.0, 20, 0.0);
    // Retracting by more than the radius reverses every edge.
    assert!(matches!(
        MarkerSet::fixed_retracted(&circle, 3.5),
        Err(IbmError::DegenerateChain { .. })
    ));
    assert!(matches!(
        MarkerSet::fixed_retracted(&circle, f64::INFINITY),
        Err(IbmError::InvalidParameter {
            name: "retraction",
            ..
        })
    ));
    assert!(matches!(
        offset_chain(&circle, 6.0),
        Err(IbmError::InvalidParameter { .. })
    ));
    // Probe-contour integration needs a closed chain: two elements are refused, not integrated.
    let shape = GridShape {
        nx: 40,
        ny: 40,
        periodic_x: false,
        periodic_y: false,
    };
    let rho = vec![1.0; shape.len()];
    let u = vec![Vec2::zeros(); shape.len()];
    let grid = GridView {
        shape,
        rho: &rho,
        u: &u,
    };
    let el = chain_elements(&circle).unwrap();
    let params = ProbeParams {
        integration: ProbeIntegration::ProbeContour,
        ..ProbeParams::new(0.1).unwrap()
    };
    let mut out = vec![Default::default(); 2];
    assert!(matches!(
        probe_loads_into(
            &MlsExponential::default(),
            &grid,
            &el[..2],
            None,
            &params,
            c,
            &mut out
        ),
        Err(IbmError::DegenerateChain { .. })
    ));
    // A probe contour of non-positive length (probe distance beyond the radius of curvature on a concave side) is
    // an error: a clockwise (inside-out) circle of radius 3 has normals pointing to the centre, so probes 4 Δx along
    // them cross it (l_p = l − h · 2 tan(π/20) < 0).
    let cw: Vec<Pt2> = circle.iter().rev().copied().collect();
    let el = chain_elements(&cw).unwrap();
    let mut out = vec![Default::default(); el.len()];
    let far = ProbeParams {
        distance: 4.0,
        ..params
    };
    assert!(matches!(
        probe_loads_into(
            &MlsExponential::default(),
            &grid,
            &el,
            None,
            &far,
            c,
            &mut out
        ),
        Err(IbmError::DegenerateChain { .. })
    ));
}
