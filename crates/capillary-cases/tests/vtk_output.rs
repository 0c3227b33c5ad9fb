//! The VTK output of a short run: binary (appended raw) files with every listed field in SI, checked against the
//! analytic initial state (Poiseuille flow), the run's own summary and the body/fluid force balance; provenance
//! in every output; and a read-back with VTK's own readers (`tests/vtk_readback.py`, when Python's `vtk` is
//! installed: required when `CI=true`).

use capillary_cases::output::vtk::VtkFile;
use capillary_cases::run::{RunOptions, run_case};
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("capillary-vtk-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A short run of the soft-particle scene (a cell and a soft adhering particle: membranes, bonds) at N_H = 24.
fn short_run(dir: &Path) -> capillary_cases::observables::Summary {
    let mut c = capillary_cases::scenes::find("cell_over_soft_particle")
        .unwrap()
        .config()
        .unwrap();
    c.lattice.n_h = 24;
    c.lattice.simulated_re = Some(0.05); // K_s = ν u_max/Ca ≤ table::EXPLICIT_KS_LIMIT at N_H = 24
    c.run.t_end = 0.02;
    c.run.sample_every = 0.002;
    c.run.vtk_every = 0.01;
    c.run.checkpoint_every = 0.0;
    c.output.png = true;
    let opts = RunOptions {
        out_dir: dir.to_path_buf(),
        cache_dir: Some(dir.join("cache")),
        ..RunOptions::default()
    };
    run_case(&c, &opts, &mut |_| {}).unwrap()
}

fn read(p: &Path) -> VtkFile {
    let bytes = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    VtkFile::parse(&bytes).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

#[test]
fn vtk_snapshots_are_binary_si_fields_consistent_with_the_run() {
    let dir = tmp("fields");
    let s = short_run(&dir);
    let prov = s
        .provenance
        .clone()
        .expect("summary.json carries the provenance");
    let params = s
        .parameters
        .clone()
        .expect("summary.json carries the parameters");
    let si = |sym: &str| {
        params
            .rows
            .iter()
            .find(|r| r.symbol == sym)
            .and_then(|r| r.si)
            .unwrap_or_else(|| panic!("parameter {sym}"))
    };
    let (h, u_max, nu, rho) = (si("H"), si("u_max"), si("ν"), si("ρ"));
    let l = 10.0 * h;
    let fluid0 = read(&dir.join("vtk/fluid_00000.vti"));
    assert!(
        fluid0.header.contains("format=\"appended\"")
            && !fluid0.header.contains("format=\"ascii\" offset"),
        "binary appended arrays"
    );
    let nx: usize = fluid0
        .attribute("ImageData", "WholeExtent")
        .unwrap()
        .split(' ')
        .nth(1)
        .unwrap()
        .parse::<usize>()
        .unwrap()
        + 1;
    let ny = 25;
    let at = |i: usize, j: usize| j * nx + i;
    // t = 0: the Poiseuille initial state, u = 4u_max y(H − y)/H², p − p_outlet = 8ρνu_max (L − x)/H² (analytic;
    // the lattice density is initialised from the same law, and the SI scale uses the physical ν)
    let u = fluid0.array("PointData", "velocity").unwrap();
    let umax = (0..nx * ny)
        .map(|k| u[3 * k].hypot(u[3 * k + 1]))
        .fold(0.0, f64::max);
    assert!(
        close(umax, u_max, 1e-9),
        "|u| max {umax} m/s, Poiseuille u_max {u_max} m/s (1e-9)"
    );
    let p = fluid0.array("PointData", "pressure").unwrap();
    let p_in = 8.0 * rho * nu * u_max * l / (h * h);
    assert!(
        close(p[at(0, 12)], p_in, 1e-6),
        "inlet p − p_outlet {} Pa, analytic 8ρνu_max L/H² = {p_in} Pa",
        p[at(0, 12)]
    );
    let d = fluid0.array("PointData", "density").unwrap();
    assert!(
        close(d[at(nx - 1, 12)], rho, 1e-12),
        "outlet density {} kg/m³ = ρ",
        d[at(nx - 1, 12)]
    );
    // vorticity at the walls, ω = ∓4u_max/H (exact for the quadratic profile with the one-sided stencil)
    let w = fluid0.array("PointData", "vorticity").unwrap();
    let w_wall = 4.0 * u_max / h;
    assert!(
        close(w[at(nx / 2, 0)], -w_wall, 1e-6),
        "lower-wall ω {} 1/s vs −4u_max/H = {}",
        w[at(nx / 2, 0)],
        -w_wall
    );
    assert!(
        close(w[at(nx / 2, ny - 1)], w_wall, 1e-6),
        "upper-wall ω {} 1/s",
        w[at(nx / 2, ny - 1)]
    );
    assert_eq!(fluid0.array("FieldData", "TimeValue").unwrap(), &[0.0]);
    assert_eq!(fluid0.text("Config hash").unwrap(), prov.config_hash);
    assert_eq!(fluid0.text("Software").unwrap(), prov.code);
    assert!(
        fluid0.header.contains(&format!("<!-- {} -->", prov.line())),
        "provenance comment"
    );

    // the last snapshot (at the last step, the summary's final values): the viscous wall stress near the outlet, τ_w = 4ρνu_max/H (Poiseuille, 3 %:
    // the on-node Zou–He wall and the bodies upstream)
    let pvd = std::fs::read_to_string(dir.join("run.pvd")).unwrap();
    let last_index = pvd.matches("part=\"0\"").count() - 1;
    assert!(
        last_index >= 2,
        "snapshots at t* = 0, 0.01, 0.02 (and the last step):\n{pvd}"
    );
    let fluid2 = read(&dir.join(format!("vtk/fluid_{last_index:05}.vti")));
    let st = fluid2.array("PointData", "stress").unwrap();
    assert_eq!(st.len(), 9 * nx * ny, "9-component tensors");
    let tau_w = 4.0 * rho * nu * u_max / h;
    let k = at(nx - 10, 0);
    assert!(
        close(st[9 * k + 1], tau_w, 0.03),
        "wall σ′_xy {} Pa vs 4ρνu_max/H = {tau_w} Pa",
        st[9 * k + 1]
    );
    assert_eq!(st[9 * k + 1], st[9 * k + 3], "symmetric");
    for name in [
        "velocity",
        "pressure",
        "density",
        "force_density",
        "vorticity",
        "stress",
    ] {
        let v = fluid2
            .array("PointData", name)
            .unwrap_or_else(|| panic!("{name} missing"));
        assert!(v.iter().all(|x| x.is_finite()), "{name} finite");
    }
    // the IBM force field balances the vertex forces the membranes spread: Σ f ΔV = Σ_v F_v (explicit coupling,
    // the spreading weights sum to one), with ΔV = Δx³ (the study's slab of depth Δx)
    let dx = h / 24.0;
    let f = fluid2.array("PointData", "force_density").unwrap();
    let (fx, fy) = (0..nx * ny).fold((0.0, 0.0), |a, k| {
        (a.0 + f[3 * k] * dx.powi(3), a.1 + f[3 * k + 1] * dx.powi(3))
    });
    let bodies2 = read(&dir.join(format!("vtk/bodies_{last_index:05}.vtp")));
    let vf = bodies2.array("PointData", "force").unwrap();
    let (gx, gy) = vf
        .chunks(3)
        .fold((0.0, 0.0), |a, c| (a.0 + c[0], a.1 + c[1]));
    let scale = vf.chunks(3).map(|c| c[0].hypot(c[1])).sum::<f64>();
    assert!(scale > 0.0, "the membranes carry forces");
    assert!(
        (fx - gx).abs() <= 1e-6 * scale && (fy - gy).abs() <= 1e-6 * scale,
        "Σ f ΔV = ({fx:e}, {fy:e}) N vs Σ F_v = ({gx:e}, {gy:e}) N (scale Σ|F_v| = {scale:e})"
    );

    // bodies: two (cell, particle), the cell's perimeter change equals the summary's δp
    let bodies0 = read(&dir.join("vtk/bodies_00000.vtp"));
    let body = bodies2.array("PointData", "body").unwrap();
    assert_eq!(
        body.iter().fold(0.0f64, |m, b| m.max(*b)),
        1.0,
        "two bodies"
    );
    let perim = |f: &VtkFile| {
        let pts = f.array("Points", "Points").unwrap();
        let b = f.array("PointData", "body").unwrap();
        let c: Vec<(f64, f64)> = pts
            .chunks(3)
            .zip(b)
            .filter(|(_, b)| **b == 0.0)
            .map(|(p, _)| (p[0], p[1]))
            .collect();
        (0..c.len())
            .map(|i| {
                let (a, b) = (c[i], c[(i + 1) % c.len()]);
                (b.0 - a.0).hypot(b.1 - a.1)
            })
            .sum::<f64>()
    };
    let dp = perim(&bodies2) / perim(&bodies0) - 1.0;
    let want = s.delta_p_final.unwrap();
    assert!(
        (dp - want).abs() <= 1e-9 + 1e-6 * want.abs(),
        "perimeter change {dp} vs summary δp {want}"
    );
    let t = bodies2.array("CellData", "tension").unwrap();
    assert_eq!(
        t.len(),
        body.len(),
        "one tension per element (closed chains)"
    );
    assert!(
        t.iter().any(|x| *x != 0.0) && t.iter().all(|x| x.is_finite()),
        "tensions"
    );
    let v = bodies2.array("PointData", "velocity").unwrap();
    let vmax = v.chunks(3).map(|c| c[0].hypot(c[1])).fold(0.0, f64::max);
    assert!(
        vmax > 0.05 * u_max && vmax < u_max,
        "vertex speeds {vmax} m/s within the flow's range"
    );

    // bonds: the bonded fraction of the last snapshot is the summary's N_L
    let b0 = read(&dir.join("vtk/bonds_00000.vtp"));
    let b2 = read(&dir.join(format!("vtk/bonds_{last_index:05}.vtp")));
    let count = |f: &VtkFile| f.array("PointData", "bonded").unwrap().iter().sum::<f64>();
    assert!(count(&b0) > 0.0, "bonds at t = 0");
    assert_eq!(
        count(&b2) / count(&b0),
        s.n_l_final.unwrap(),
        "bonded fraction vs summary N_L"
    );
    let bf = b2.array("PointData", "bond_force").unwrap();
    let flags = b2.array("PointData", "bonded").unwrap();
    for (c, on) in bf.chunks(3).zip(flags) {
        assert!(
            *on == 1.0 || c == [0.0, 0.0, 0.0],
            "a free ligand carries no force"
        );
    }

    // the .pvd time is in seconds: the last entry is t_end·H/u_max
    let last: f64 = pvd
        .lines()
        .filter_map(|l| l.split("timestep=\"").nth(1))
        .map(|r| r.split('"').next().unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!(
        close(last, s.t_end * h / u_max, 1e-6),
        "last timestep {last} s vs t_end H/u_max"
    );
    assert_eq!(fluid2.array("FieldData", "t_star").unwrap(), &[s.t_end]);
    assert!(
        pvd.contains(&prov.config_hash),
        "run.pvd names the config hash"
    );

    // provenance in the other outputs
    let md = std::fs::read_to_string(dir.join("parameters.md")).unwrap();
    assert!(
        md.starts_with(&format!("Provenance: {}", prov.line())),
        "{md}"
    );
    let csv = std::fs::read_to_string(dir.join("parameters.csv")).unwrap();
    assert!(
        csv.starts_with(&format!("# provenance: {}\nkind,", prov.line())),
        "{csv}"
    );
    let side: capillary_cases::provenance::Provenance =
        serde_json::from_str(&std::fs::read_to_string(dir.join("provenance.json")).unwrap())
            .unwrap();
    assert_eq!(side, prov);
    assert_eq!(
        prov.config_hash,
        capillary_cases::provenance::config_hash(&SceneConfigFile::read(&dir)).unwrap()
    );
    for png in ["timeseries.png", "shapes.png"] {
        let bytes = std::fs::read(dir.join(png)).unwrap();
        let r = png::Decoder::new(std::io::Cursor::new(bytes))
            .read_info()
            .unwrap();
        let text = &r.info().uncompressed_latin1_text;
        for (k, v) in prov.metadata() {
            assert!(
                text.iter().any(|t| t.keyword == k && t.text == v),
                "{png}: tEXt {k} = {v}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The configuration as written into the run directory.
struct SceneConfigFile;
impl SceneConfigFile {
    fn read(dir: &Path) -> capillary_cases::config::SceneConfig {
        capillary_cases::config::SceneConfig::from_toml_file(&dir.join("config.toml")).unwrap()
    }
}

#[test]
fn vtk_files_read_back_with_the_vtk_library() {
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    let has_vtk = std::process::Command::new("python3")
        .args(["-c", "import numpy, vtkmodules.vtkIOXML"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_vtk {
        assert!(
            !ci,
            "CI=true but `python3 -c \"import numpy, vtkmodules.vtkIOXML\"` fails: install them (python3 -m pip install vtk numpy)"
        );
        eprintln!(
            "note: skipping the VTK read-back: Python's vtk/numpy are not installed (python3 -m pip install vtk numpy)"
        );
        return;
    }
    let dir = tmp("readback");
    short_run(&dir);
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/vtk_readback.py");
    let out = std::process::Command::new("python3")
        .arg(&script)
        .arg(&dir)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{text}");
    assert!(out.status.success(), "VTK read-back failed:\n{text}");
    assert!(text.contains("0 failure(s)"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
