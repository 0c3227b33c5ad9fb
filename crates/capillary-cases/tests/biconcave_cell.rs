//! The biconcave cell alone (docs/model.md §1.1, §8) runs without self-intersection at N_H = 30 with its shape
//! defaults (1Δx markers, exact bending 0.01 about the biconcave reference, `CellShape::default_marker_spacing`,
//! `CellShape::default_bending`), and the 0.5Δx markers of the circular cell make it self-intersect when the vertex
//! velocity is sampled at the vertices (the failure those defaults were chosen against; the adjoint velocity, the
//! default, cures it too; crate README "Known limitations").

use capillary_cases::config::{BendingLaw, CellShape, SceneConfig};
use capillary_cases::scene::{BuildOptions, Scene};
use capillary_cases::sweep::SweepConfig;

const BICONCAVE_ALONE: &str = r#"
name = "biconcave_alone"
scene = "cell_alone"
[cell]
shape = "biconcave"
"#;

/// Steps `steps` times, checking the chain every 100 steps; returns the largest |A/A₀ − 1| seen, or the step
/// and message of the first failure.
fn run(cfg: &SceneConfig, steps: u64) -> Result<f64, (u64, String)> {
    let mut s = Scene::build(cfg, &BuildOptions::default()).unwrap();
    let a0 = s.cell().unwrap().membrane.mesh().rest_area();
    let mut worst: f64 = 0.0;
    for k in 1..=steps {
        s.step().map_err(|e| (k, e.to_string()))?;
        if k % 100 == 0 {
            let c = s.cell().unwrap();
            c.membrane
                .check_geometry()
                .map_err(|e| (k, e.to_string()))?;
            let a = membrane::geometry::signed_area(c.vertices());
            worst = worst.max((a / a0 - 1.0).abs());
        }
    }
    Ok(worst)
}

#[test]
fn biconcave_shape_defaults_are_one_lattice_spacing_and_exact_bending() {
    let cfg = SceneConfig::from_toml_str(BICONCAVE_ALONE, "<test>").unwrap();
    let c = cfg.cell.as_ref().unwrap();
    assert_eq!(c.marker_spacing, 1.0, "biconcave default marker spacing");
    assert_eq!(
        (c.bending_ratio, c.bending_law),
        (0.01, BendingLaw::Exact),
        "biconcave default bending"
    );
    // explicit keys win over the shape defaults; circular cells keep 0.5Δx markers and the study's k_b = 0
    let mut text = BICONCAVE_ALONE.to_string();
    text.push_str("marker_spacing = 0.75\nbending_ratio = 0.0\n");
    let c = SceneConfig::from_toml_str(&text, "<test>")
        .unwrap()
        .cell
        .unwrap();
    assert_eq!((c.marker_spacing, c.bending_ratio), (0.75, 0.0));
    let c = SceneConfig::from_toml_str(
        &BICONCAVE_ALONE.replace("biconcave\"", "circular\""),
        "<test>",
    )
    .unwrap()
    .cell
    .unwrap();
    assert_eq!(
        (c.marker_spacing, c.bending_ratio, c.bending_law),
        (0.5, 0.0, BendingLaw::Exact),
        "circular cell defaults: 0.5Δx markers and the study's k_b = 0 (CellShape::default_bending: with the \
         cubic-spline kernel the squeezed circular cell needs no regularisation, tests/squeezed_cell.rs)"
    );
    assert_eq!(
        CellShape::Parachute.default_bending(),
        CellShape::Biconcave.default_bending()
    );
}

#[test]
fn biconcave_cell_alone_runs_20000_steps_intact_with_its_area() {
    let cfg = SceneConfig::from_toml_str(BICONCAVE_ALONE, "<test>").unwrap();
    let t0 = std::time::Instant::now();
    let worst = run(&cfg, 20_000).unwrap_or_else(|(k, e)| {
        panic!("biconcave cell alone (N_H = 30, shape defaults) failed at step {k}: {e}")
    });
    eprintln!(
        "biconcave cell alone: 20 000 steps in {:.1} s, max |A/A0 - 1| = {worst:.3e}",
        t0.elapsed().as_secs_f64()
    );
    assert!(
        worst < 1e-4,
        "biconcave enclosed area drift {worst:e} >= 1e-4 over 20 000 steps (area penalty k_a = 1, docs/model.md §9.4: \
         k_a = 1 conserves the area of biconcave cells; measured max 5.4e-6 to t·u_max/H = 5)"
    );
}

#[test]
fn biconcave_cell_at_half_lattice_spacing_self_intersects_with_vertex_sampled_velocity_only() {
    // the configuration before the shape defaults: 0.5Δx markers, no bending. With the vertex velocity sampled at
    // the vertices (`ibm.membrane_velocity = "vertex"`, the former default) the edges cross at
    // step 69 888 (t·u_max/H = 1.29) with the cubic-spline kernel, at step 3 833 with the exponential MLS weight:
    // the growing mode is the zigzag of the vertices (adjacent edges strained in opposite senses), which the
    // midpoint forces cannot see. With the adjoint velocity (default) the zigzag is not driven and the same cell
    // runs. ≈ 30 s.
    let mut text = BICONCAVE_ALONE.to_string();
    text.push_str("marker_spacing = 0.5\nbending_ratio = 0.0\n");
    let adjoint = SceneConfig::from_toml_str(&text, "<test>").unwrap();
    text.push_str("[ibm]\nmembrane_velocity = \"vertex\"\n");
    let vertex = SceneConfig::from_toml_str(&text, "<test>").unwrap();
    match run(&vertex, 80_000) {
        Ok(worst) => panic!(
            "the 0.5Δx biconcave cell with vertex-sampled velocity ran 80 000 steps intact (max |A/A0 - 1| = \
             {worst:e}): the zigzag instability is gone, revisit MembraneVelocity"
        ),
        Err((k, e)) => assert!(
            e.contains("self-intersect"),
            "0.5Δx biconcave failure at step {k} should be a self-intersection, got: {e}"
        ),
    }
    let worst = run(&adjoint, 80_000).unwrap_or_else(|(k, e)| {
        panic!("the 0.5Δx biconcave cell with the adjoint velocity failed at step {k}: {e}")
    });
    assert!(
        worst < 1e-4,
        "0.5Δx biconcave cell, adjoint velocity: area drift {worst:e} >= 1e-4 over 80 000 steps"
    );
}

#[test]
fn study_sweep_cells_take_their_shape_defaults() {
    // the sweep sets `cell.shape` on base scenes that leave spacing and bending unset
    let cases = SweepConfig::study().unwrap().expand(None).unwrap();
    let mut seen = [0usize; 4];
    for c in cases.iter().filter_map(|c| c.cell.as_ref()) {
        let expected = (
            c.shape.default_marker_spacing(),
            c.shape.default_bending().0,
            c.shape.default_bending().1,
        );
        assert_eq!(
            (c.marker_spacing, c.bending_ratio, c.bending_law),
            expected,
            "{:?} cell of the study sweep",
            c.shape
        );
        seen[c.shape as usize] += 1;
    }
    assert!(
        seen.iter().all(|&k| k > 0),
        "every cell shape is in the sweep: {seen:?}"
    );
    assert_eq!(CellShape::Biconcave.default_marker_spacing(), 1.0);
    assert_eq!(CellShape::Circular.default_marker_spacing(), 0.5);
}

#[test]
fn a_run_that_fails_says_when_and_which_body_and_leaves_its_time_series() {
    // the 0.5Δx biconcave cell of the test above, through `run_case`: the error names the step, the simulated
    // time and the body, and the run directory keeps what was computed up to the failure. With the exponential
    // MLS weight and the vertex-sampled velocity it fails within 4 000 steps (with the default kernel at step
    // 69 888), which keeps this test short.
    use capillary_cases::error::CasesError;
    use capillary_cases::run::{RunOptions, run_case};
    let mut text = BICONCAVE_ALONE.to_string();
    text.push_str(
        "marker_spacing = 0.5\nbending_ratio = 0.0\n[output]\nvtk = false\n[ibm]\nkernel = \"mls_exponential\"\n\
         membrane_velocity = \"vertex\"\n",
    );
    let cfg = SceneConfig::from_toml_str(&text, "<test>").unwrap();
    let dir = std::env::temp_dir().join(format!("capillary-fail-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = RunOptions {
        out_dir: dir.join("run"),
        resume: false,
        threads: None,
        team: 1,
        cache_dir: None,
        max_steps: None,
        profile: false,
        ..RunOptions::default()
    };
    let e = run_case(&cfg, &opts, &mut |_| {}).unwrap_err();
    let msg = e.to_string();
    match &e {
        CasesError::Stopped {
            step,
            t_star,
            cause,
            hint,
        } => {
            assert!(
                hint.contains("K_s = ") && hint.contains("`cell.ca`"),
                "the hint names the explicit stiffness and its field: {hint}"
            );
            assert!(
                *step > 0 && *step < 6_000 && *t_star > 0.0 && *t_star < 0.2,
                "stopped at step {step}, t* = {t_star}: the 0.5Δx biconcave cell folds at step ~3 833 (t* ≈ 0.07)"
            );
            let c = cause.to_string();
            assert!(
                matches!(
                    &**cause,
                    CasesError::Physics {
                        body: Some(b),
                        source: capillary_cases::PhysicsError::Membrane(
                            membrane::MembraneError::SelfIntersecting { .. }
                        ),
                        ..
                    } if b == "cell"
                ) && c.contains("(cell)")
                    && c.contains("self-intersect"),
                "the cause names the body and carries the membrane crate's typed error: {c}"
            );
        }
        other => panic!("expected CasesError::Stopped, got {other:?}"),
    }
    assert!(msg.contains("t·u_max/H = "), "{msg}");
    let csv = std::fs::read_to_string(dir.join("run").join("timeseries.csv")).unwrap();
    assert!(
        csv.lines().count() >= 3,
        "the time series up to the failure is written (header + samples): {csv}"
    );
    assert!(
        dir.join("run").join("shapes.png").is_file(),
        "the shapes up to the failure are drawn"
    );
    assert!(
        !dir.join("run").join("summary.json").exists(),
        "a failed run writes no summary (a sweep reruns it)"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
