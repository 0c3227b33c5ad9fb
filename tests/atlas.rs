//! Smoke test of the accuracy–cost atlas (`capillary atlas --quick`): a tiny atlas of every problem, its errors
//! against the references, their decrease with the lattice resolution, and the CSV, report and figures it writes.
//! About a minute in release on 2 shared cores.

use capillary::atlas::{
    self, AtlasOptions, Problem, Record, convergence_order, parse_csv, write_outputs,
};

fn ladder(rows: &[Record], problem: &str, knob: &str) -> Vec<(usize, f64)> {
    let mut v: Vec<(usize, f64)> = rows
        .iter()
        .filter(|r| r.problem == problem && r.knob == knob)
        .map(|r| (r.resolution, r.error))
        .collect();
    v.sort_by_key(|p| p.0);
    v
}

fn assert_decreasing(l: &[(usize, f64)], what: &str) {
    assert!(
        l.len() >= 3,
        "{what}: ladder has {} levels, expected 3",
        l.len()
    );
    for w in l.windows(2) {
        assert!(
            w[1].1 < w[0].1,
            "{what}: error does not fall from N = {} ({:.4e}) to N = {} ({:.4e})",
            w[0].0,
            w[0].1,
            w[1].0,
            w[1].1
        );
    }
}

#[test]
fn quick_atlas_errors_fall_with_resolution_and_outputs_parse() {
    let failures = std::sync::Mutex::new(Vec::new());
    let rows = atlas::run_atlas(
        &AtlasOptions {
            problems: Problem::ALL.to_vec(),
            quick: true,
            jobs: 2,
            knobs: Vec::new(),
        },
        &|_| {},
        &|k, v, e| failures.lock().unwrap().push(format!("{k} = {v}: {e}")),
    )
    .expect("quick atlas runs");
    let failures = failures.into_inner().unwrap();
    assert!(failures.is_empty(), "quick atlas runs failed: {failures:?}");

    // --- Poiseuille (analytic, docs/model.md §9.1) ---
    // pressure-driven Zou–He channel: the compressibility error ∝ Ma² ∝ N_H⁻² in diffusive scaling
    let p = ladder(&rows, "poiseuille", "n_h");
    assert_decreasing(&p, "pressure-driven Poiseuille L2 error");
    let o = convergence_order(&p).unwrap();
    assert!(
        (1.8..=2.2).contains(&o),
        "pressure-driven Poiseuille: observed order {o:.3} not second order (2 ± 0.2; errors {p:?})"
    );
    // force-driven, halfway bounce-back, BGK τ = 1: the exact discrete solution is the parabola plus a uniform
    // slip u_s/u_max = (16/3)(Λ − 3/16)/H², Λ = (τ − ½)² (Ginzburg, Verhaeghe & d'Humières 2008); the relative L2
    // error over the nodes is u_s / rms(parabola at the nodes).
    let bb = ladder(&rows, "poiseuille", "n_h@force_bounce_back");
    assert_decreasing(&bb, "bounce-back Poiseuille L2 error");
    for &(n, e) in &bb {
        let h = n as f64;
        let rms = ((0..n)
            .map(|j| {
                let y = j as f64 + 0.5;
                (4.0 * y * (h - y) / (h * h)).powi(2)
            })
            .sum::<f64>()
            / h)
            .sqrt();
        let want = 16.0 / 3.0 * (0.25 - 3.0 / 16.0) / (h * h) / rms;
        assert!(
            (e / want - 1.0).abs() < 0.01,
            "bounce-back BGK τ = 1, N_H = {n}: L2 error {e:.5e}, analytic slip predicts {want:.5e} (within 1 %)"
        );
    }
    // force-driven with Zou–He on-node walls: exact to round-off (docs/model.md §9.1 B: < 1e-6)
    for (n, e) in ladder(&rows, "poiseuille", "n_h@force_zou_he") {
        assert!(
            e < 1e-9,
            "force-driven Zou–He Poiseuille N_H = {n}: L2 error {e:.3e} ≥ 1e-9 (exact up to round-off)"
        );
    }

    // --- Schäfer–Turek 2D-1 (C_D 5.57–5.59, Schäfer & Turek 1996) ---
    for knob in ["n_d", "n_d@reaction"] {
        let st = ladder(&rows, "schafer_turek", knob);
        assert_decreasing(&st, &format!("Schäfer–Turek C_D error ({knob})"));
        let last = st.last().unwrap().1;
        assert!(
            last < 0.15,
            "Schäfer–Turek {knob}: C_D error {last:.3} at N_D = 18 above the measured 15 % (reference 5.57–5.59)"
        );
    }

    // --- scene: against its finest level ---
    let sc = ladder(&rows, "scene", "n_h");
    assert!(sc.len() >= 3, "scene ladder has {} levels", sc.len());
    let reference = rows
        .iter()
        .find(|r| r.problem == "scene" && r.get("is_reference") == Some(1.0))
        .expect("scene reference row");
    assert_eq!(
        reference.error, 0.0,
        "the reference has no error against itself"
    );
    let coarse: Vec<(usize, f64)> = sc.iter().copied().filter(|p| p.1 > 0.0).collect();
    assert!(!coarse.is_empty(), "no coarser scene level measured");
    for w in coarse.windows(2) {
        assert!(
            w[1].1 < w[0].1,
            "scene δp max error against the finest level does not fall from N_H = {} ({:.3e}) to {} ({:.3e})",
            w[0].0,
            w[0].1,
            w[1].0,
            w[1].1
        );
    }
    for r in &rows {
        assert!(
            r.cpu_s >= 0.0 && r.wall_s > 0.0 && r.steps > 0,
            "bad cost in {r:?}"
        );
        assert!(r.error.is_finite(), "non-finite error in {r:?}");
    }

    // --- outputs: CSV parses back to the same rows, report and figures exist ---
    let dir = std::env::temp_dir().join(format!("capillary-atlas-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let written = write_outputs(
        &rows,
        &dir.join("atlas.csv"),
        &dir.join("accuracy-cost.md"),
        &dir.join("figures"),
        "figures",
        "atlas.csv",
    )
    .expect("atlas outputs written");
    let text = std::fs::read_to_string(dir.join("atlas.csv")).unwrap();
    let back = parse_csv(&text).expect("atlas CSV parses");
    assert_eq!(back.len(), rows.len(), "CSV rows");
    for (a, b) in back.iter().zip(&rows) {
        assert_eq!(
            (&a.problem, &a.knob, &a.value),
            (&b.problem, &b.knob, &b.value)
        );
        assert!(
            (a.error - b.error).abs() <= 1e-12 * b.error.abs(),
            "error {} read back as {}",
            b.error,
            a.error
        );
        assert_eq!(a.steps, b.steps);
    }
    for p in ["poiseuille", "schafer_turek", "scene"] {
        let f = dir.join("figures").join(format!("atlas_{p}.png"));
        let bytes = std::fs::read(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert_eq!(&bytes[1..4], b"PNG", "{} is not a PNG", f.display());
        assert!(written.contains(&f));
    }
    let md = std::fs::read_to_string(dir.join("accuracy-cost.md")).unwrap();
    assert!(
        md.contains("Observed convergence order") && md.contains("figures/atlas_poiseuille.png"),
        "report lacks the order table or the figure link"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn preset_flag_overrides_the_scene_and_refuses_unknown_names() {
    let bin = env!("CARGO_BIN_EXE_capillary");
    let out = std::process::Command::new(bin)
        .args(["info", "cell_alone", "--preset", "fine"])
        .output()
        .expect("run capillary");
    assert!(
        out.status.success(),
        "capillary info --preset fine failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("N_H = H/Δx = 3.8000e1"),
        "preset `fine` (lattice.n_h = 38) not applied:\n{text}"
    );
    let bad = std::process::Command::new(bin)
        .args(["info", "cell_alone", "--preset", "ultra"])
        .output()
        .expect("run capillary");
    assert_eq!(
        bad.status.code(),
        Some(2),
        "unknown preset must exit with 2"
    );
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("--preset") && err.contains("draft, default, fine"),
        "error does not name the flag and the accepted presets: {err}"
    );
    let help = std::process::Command::new(bin)
        .args(["run", "--help"])
        .output()
        .expect("run capillary");
    let help = String::from_utf8_lossy(&help.stdout);
    for p in capillary::atlas::presets::presets() {
        for o in &p.overrides {
            assert!(
                help.contains(&o.to_string()),
                "`capillary run --help` does not document `{o}` of preset {}",
                p.name
            );
        }
    }
}
