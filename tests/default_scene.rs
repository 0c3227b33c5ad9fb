//! The README's first command, end to end: `capillary run` with no argument runs the embedded default scene (a
//! circular cell over a soft adhering particle, h/b = 0.25) to t·u_max/H = 5 and leaves the CSV time series, the
//! PNG figures, the VTK collection and the JSON summary in `out/<scene>/`. The outcomes are checked against the
//! study's qualitative picture (docs/model.md §9.5): the cell stretches, approaches and passes the particle, the
//! soft particle keeps bonds at the end (the study keeps the soft h/b = 0.25 particle attached).
//!
//! Cost: the whole default run, 540 000 coupled steps on a 301 × 31 lattice (about 2 minutes on a quiet 2-core
//! machine, up to 5 under load).

use std::path::Path;
use std::process::Command;

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn capillary_run_without_arguments_completes_the_default_scene_with_every_output() {
    let dir = std::env::temp_dir().join(format!("capillary-default-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_capillary"))
        .arg("run")
        .current_dir(&dir)
        .output()
        .expect("run the capillary binary");
    assert!(
        out.status.success(),
        "`capillary run` failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = dir.join("out").join("cell_over_soft_particle");
    for f in [
        "config.toml",
        "parameters.md",
        "parameters.csv",
        "timeseries.csv",
        "summary.json",
        "timeseries.png",
        "shapes.png",
        "run.pvd",
    ] {
        assert!(run.join(f).is_file(), "{f} missing from {}", run.display());
    }
    let vtk = std::fs::read_dir(run.join("vtk")).unwrap().count();
    assert!(
        vtk >= 11,
        "{vtk} VTK files (t* = 0, 0.5, …, 5 of fluid and bodies expected)"
    );
    assert!(
        !run.join("checkpoint.json").exists(),
        "a finished run leaves no checkpoint"
    );

    let s: serde_json::Value = serde_json::from_str(&read(&run.join("summary.json"))).unwrap();
    let num = |k: &str| {
        s[k].as_f64()
            .unwrap_or_else(|| panic!("summary.json: `{k}` is not a number: {}", s[k]))
    };
    assert!(
        (num("t_end") - 5.0).abs() < 1e-3,
        "the run ends at t·u_max/H = 5, not {}",
        num("t_end")
    );
    let dp = num("delta_p_max");
    assert!(
        dp > 0.005 && dp < 0.2,
        "δp max = {dp}: the cell must stretch (study: 0.034–0.088 across the matrix, docs/model.md §9.5), by less than 20 %"
    );
    let (r0, rmin) = (num("r0_over_h"), num("r_min_over_h"));
    assert!(
        rmin < 0.55 && rmin < 0.6 * r0,
        "the cell passes over the particle: the smallest centroid distance is about their vertical offset \
         (H/2 minus the particle's centroid height, ≈ 0.45 H), r_min/H = {rmin} (r0/H = {r0})"
    );
    let nl = num("n_l_final");
    assert!(
        nl > 0.0 && nl <= 1.0,
        "the soft h/b = 0.25 particle ends with bonds (study: it stays attached), N_L = {nl}"
    );

    // the time series: finite, N_L in [0, 1], the cell passes the particle (r falls, then rises)
    let csv = read(&run.join("timeseries.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h.starts_with(name))
            .unwrap_or_else(|| panic!("column {name} missing: {header:?}"))
    };
    let (ir, inl) = (col("r_over_h"), col("n_l"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    assert!(rows.len() > 200, "{} samples", rows.len());
    for row in &rows {
        let n = row[inl];
        assert!((0.0..=1.0).contains(&n), "N_L = {n} outside [0, 1]");
        assert!(row[ir].is_finite(), "non-finite r/H in {row:?}");
    }
    let (kmin, r_min) =
        rows.iter().enumerate().fold(
            (0, f64::MAX),
            |a, (k, r)| if r[ir] < a.1 { (k, r[ir]) } else { a },
        );
    let r_end = rows.last().unwrap()[ir];
    assert!(
        kmin < rows.len() - 10 && r_end > r_min + 0.2,
        "the cell passes the particle: r/H falls to {r_min} (sample {kmin}) and rises to {r_end} at the end"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
