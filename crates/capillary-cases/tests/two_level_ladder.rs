//! A two-level resolution ladder of the default (soft) scene in CI: `cell_over_soft_particle` at N_H = 30 and 45 to
//! t·u_max/H = 1 (the cell reaches the particle; δp peaks at t* ≈ 0.96–1.0), the same physical configuration at both
//! levels (docs/convergence.md). Checks that the physics groups do not change with the grid (the particle carries the
//! study's N_L,0 = 60 ligands at both levels and keeps them), that refining lowers δp towards the three-level
//! Richardson limit measured over whole runs (0.02017, docs/convergence.md: N_H = 30, 45, 60, order 1.74), and pins
//! both levels' δp(1) and r(1)/H at their measured values (22 December 2026).
//!
//! Cost: 108 000 + 243 000 coupled steps on 301 × 31 and 451 × 46 nodes (about 2 minutes on this machine).

use capillary_cases::config::SceneConfig;
use capillary_cases::run::{RunOptions, run_case};

/// δp and r/H at t* = 1, N_L,0 and the smallest N_L over the run.
fn level(n_h: usize) -> (f64, f64, f64, f64) {
    let mut cfg: SceneConfig = capillary_cases::scenes::find("cell_over_soft_particle")
        .unwrap()
        .config()
        .unwrap();
    cfg.name = format!("ladder_{n_h}");
    cfg.lattice.n_h = n_h;
    cfg.run.t_end = 1.0;
    cfg.output.png = false;
    cfg.output.vtk = false;
    let dir = std::env::temp_dir().join(format!("capillary-ladder-{n_h}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = RunOptions {
        out_dir: dir.clone(),
        resume: false,
        ..RunOptions::default()
    };
    run_case(&cfg, &opts, &mut |_| {}).unwrap_or_else(|e| panic!("N_H = {n_h}: {e}"));
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let params = std::fs::read_to_string(dir.join("parameters.csv")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (it, idp, ir, inl) = (col("t_star"), col("delta_p"), col("r_over_h"), col("n_l"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let last = rows.last().unwrap();
    assert!((last[it] - 1.0).abs() < 1e-9, "ends at t* = {}", last[it]);
    let nl_min = rows.iter().map(|r| r[inl]).fold(f64::MAX, f64::min);
    // N_L,0 from the parameter table's "ligands on the particle" row (lattice column)
    let n_l0 = params
        .lines()
        .find(|l| l.contains("ligands on the particle"))
        .and_then(|l| {
            l.split(',')
                .filter_map(|v| v.trim().trim_matches('"').parse::<f64>().ok())
                .next()
        })
        .expect("ligand row in parameters.csv");
    (last[idp], last[ir], n_l0, nl_min)
}

#[test]
fn default_scene_two_level_ladder_n_h_30_45() {
    let (dp30, r30, nl30, min30) = level(30);
    let (dp45, r45, nl45, min45) = level(45);
    println!(
        "N_H = 30: δp(1) {dp30:.6}, r/H {r30:.6}, N_L,0 {nl30}; N_H = 45: δp(1) {dp45:.6}, r/H {r45:.6}, N_L,0 {nl45}"
    );
    for (n, nl, min) in [(30, nl30, min30), (45, nl45, min45)] {
        assert_eq!(
            nl, 60.0,
            "N_H = {n}: the study's N_L,0 = 60 ligands at every resolution (docs/model.md §2.2)"
        );
        assert!(
            min >= 0.95,
            "N_H = {n}: the soft h/b = 0.25 particle keeps its bonds to t* = 1 (measured: at most one of 60 breaks \
             for a while and forms again), smallest N_L {min}"
        );
    }
    // refinement lowers δp towards the whole-run ladder's Richardson limit of δp max, 0.02017
    assert!(
        dp45 < dp30 && dp45 > 0.02017,
        "δp(1) must fall from N_H = 30 ({dp30:.6}) to 45 ({dp45:.6}) and stay above the three-level limit 0.02017 \
         (docs/convergence.md)"
    );
    assert!(
        (r45 / r30 - 1.0).abs() < 0.02,
        "r(1)/H changes by {:.2} % from N_H = 30 to 45 (measured −1.5 %; r_min converges fast, docs/convergence.md)",
        100.0 * (r45 / r30 - 1.0)
    );
    for (n, got, pin) in [
        (30, dp30, 0.025767),
        (45, dp45, 0.022947),
        (30, r30, 0.571279),
        (45, r45, 0.562731),
    ] {
        assert!(
            (got / pin - 1.0).abs() < 5e-3,
            "N_H = {n}: {got:.6} moved from the measured {pin} by more than 0.5 % (re-measure docs/convergence.md)"
        );
    }
}
