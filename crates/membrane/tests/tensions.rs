//! Edge tensions (`Membrane::element_tensions_into`, `Stretching::add_tensions`) against the analytic tension of
//! a uniformly stretched circle, and against the stretching forces they imply.

use membrane::{
    AreaPenalty, IntegratorParams, Membrane, Mesh, Pt2, StiffnessConvention, Stretching, Vec2,
};

fn circle(n: usize, r: f64) -> Vec<Pt2> {
    (0..n)
        .map(|i| {
            let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            Pt2::new(r * t.cos(), r * t.sin())
        })
        .collect()
}

fn membrane(n: usize, r: f64, conv: StiffnessConvention, k_s: f64) -> Membrane {
    let mesh = Mesh::from_reference(circle(n, r)).unwrap();
    Membrane::new(mesh, 1.0, IntegratorParams::default())
        .unwrap()
        .with_model(Stretching::with_convention(k_s, conv).unwrap())
        .unwrap()
        .with_model(AreaPenalty::new(0.1, 1.0 / 3.0).unwrap())
        .unwrap()
}

#[test]
fn uniform_stretch_gives_the_analytic_tension() {
    // a circle scaled by (1 + ε): every edge has l = (1 + ε) l₀, so T = k_e ε l₀, i.e. K_s ε with the tension
    // modulus convention (k_e = K_s/l₀) and k_s ε l₀ with the literal one (k_e = k_s)
    let (n, r, eps, k_s) = (48, 10.0, 0.02, 0.3);
    let l0 = 2.0 * r * (std::f64::consts::PI / n as f64).sin();
    for (conv, want) in [
        (StiffnessConvention::TensionModulus, k_s * eps),
        (StiffnessConvention::Literal, k_s * eps * l0),
    ] {
        let mut m = membrane(n, r, conv, k_s);
        m.set_positions(&circle(n, r * (1.0 + eps))).unwrap();
        let mut t = vec![f64::NAN; n];
        m.element_tensions_into(&mut t).unwrap();
        for (i, ti) in t.iter().enumerate() {
            assert!(
                (ti - want).abs() < 1e-12 * want,
                "{conv:?} edge {i}: T = {ti}, analytic k_e ε l₀ = {want}"
            );
        }
    }
    let m = membrane(n, r, StiffnessConvention::Literal, k_s);
    assert!(m.element_tensions_into(&mut [0.0; 3]).is_err());
}

#[test]
fn tensions_reproduce_the_stretching_forces() {
    // F_v = T_v t_v − T_{v−1} t_{v−1} with the unit edge tangents t: the stretching force from the tensions
    let n = 40;
    let mesh = Mesh::from_reference(circle(n, 8.0)).unwrap();
    let s = Stretching::with_convention(0.7, StiffnessConvention::TensionModulus).unwrap();
    let x: Vec<Pt2> = circle(n, 8.0)
        .iter()
        .enumerate()
        .map(|(i, p)| Pt2::new(p.x * (1.0 + 0.1 * (i as f64).sin()), p.y * 1.05))
        .collect();
    let mut t = vec![0.0; n];
    s.add_tensions(&mesh, &x, &mut t);
    let mut f = vec![Vec2::zeros(); n];
    membrane::ForceModel::accumulate_forces(&s, &mesh, &x, &mut f);
    for v in 0..n {
        let (p, q) = ((v + n - 1) % n, (v + 1) % n);
        let tv = (x[q] - x[v]).normalize();
        let tp = (x[v] - x[p]).normalize();
        let from_t = tv * t[v] - tp * t[p];
        assert!(
            (from_t - f[v]).norm() < 1e-12 * f[v].norm().max(1e-12),
            "vertex {v}: from tensions {from_t:?}, stretching force {:?}",
            f[v]
        );
    }
}
