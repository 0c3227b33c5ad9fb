//! `capillary plot DIR` redraws the figures of a finished run directory (the same file set the run wrote) and of
//! a sweep directory (case figures, overview bar charts, multi-case panels); a directory that is neither is
//! refused with exit status 2 and a message naming DIR.

use std::path::{Path, PathBuf};
use std::process::Command;

fn capillary(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_capillary"))
        .args(args)
        .output()
        .expect("capillary runs")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("capillary-plot-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Figure files (`*.png`, `*.svg`) directly in `dir`, sorted.
fn figures(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png") || n.ends_with(".svg"))
        .collect();
    v.sort();
    v
}

/// A tiny finished run: the rigid adhering scene at N_H = 24 for 0.03 H/u_max (about 150 steps).
fn tiny_run(root: &Path) -> PathBuf {
    let mut c = capillary_cases::scenes::find("cell_over_adhering_particle")
        .unwrap()
        .config()
        .unwrap();
    c.lattice.n_h = 24;
    c.lattice.simulated_re = Some(0.05);
    c.run.t_end = 0.03;
    c.run.sample_every = 0.002;
    c.output.vtk = false;
    let toml = root.join("tiny.toml");
    std::fs::write(&toml, c.to_toml_string().unwrap()).unwrap();
    let dir = root.join("run");
    let out = capillary(&[
        "run",
        toml.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "tiny run: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

#[test]
fn plot_redraws_the_figures_of_a_run_and_of_a_sweep_directory() {
    let root = tmp("run");
    let dir = tiny_run(&root);
    let written = figures(&dir);
    assert_eq!(
        written,
        [
            "shapes.png",
            "shapes.svg",
            "timeseries.png",
            "timeseries.svg"
        ],
        "the run writes every figure as PNG and SVG"
    );
    assert!(
        dir.join("shapes.json").is_file(),
        "outline snapshots kept for redrawing"
    );
    let before: Vec<Vec<u8>> = written
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    for f in &written {
        std::fs::remove_file(dir.join(f)).unwrap();
    }
    let out = capillary(&["plot", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(figures(&dir), written, "plot redraws the same file set");
    // the same drawing code and data: byte-identical files
    for (f, b) in written.iter().zip(&before) {
        assert!(
            std::fs::read(dir.join(f)).unwrap() == *b,
            "{f} redrawn identically"
        );
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("timeseries.svg"),
        "lists what it wrote: {stdout}"
    );
    let svg = std::fs::read_to_string(dir.join("timeseries.svg")).unwrap();
    assert!(svg.contains("Circular cell over a rigid rectangular particle, h/b = 0.25"));

    // a sweep directory of that one case: case figures, overview, panels
    let sweep = root.join("sweep");
    let case = sweep.join("case_a");
    std::fs::create_dir_all(&case).unwrap();
    for f in [
        "config.toml",
        "timeseries.csv",
        "shapes.json",
        "summary.json",
    ] {
        std::fs::copy(dir.join(f), case.join(f)).unwrap();
    }
    let out = capillary(&["plot", sweep.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let sf = figures(&sweep);
    for stem in [
        "overview_delta_p_max",
        "overview_r_min_over_h",
        "overview_n_l_final",
        "overview_t_detach",
        "panels_circular_cell_rectangle_particles",
    ] {
        for ext in ["png", "svg"] {
            assert!(
                sf.contains(&format!("{stem}.{ext}")),
                "{stem}.{ext} in {sf:?}"
            );
        }
    }
    assert_eq!(figures(&case), written);
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn plot_refuses_a_directory_that_is_neither_with_exit_status_2() {
    let root = tmp("bad");
    for d in [root.clone(), root.join("missing")] {
        let out = capillary(&["plot", d.to_str().unwrap()]);
        assert_eq!(
            out.status.code(),
            Some(2),
            "exit status 2 for {}",
            d.display()
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("DIR") && err.contains("run directory") && err.contains("sweep directory"),
            "{err}"
        );
    }
    assert_eq!(
        std::fs::read_dir(&root).unwrap().count(),
        0,
        "nothing written"
    );
    std::fs::remove_dir_all(&root).unwrap();
}
