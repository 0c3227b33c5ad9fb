//! A run interrupted at a checkpoint and resumed produces bitwise the same time series as an uninterrupted run;
//! every output file of the run directory is written.

use capillary_cases::config::SceneConfig;
use capillary_cases::run::{RunOptions, run_case};

fn short_cfg() -> SceneConfig {
    let mut c = capillary_cases::scenes::find("cell_over_adhering_particle")
        .unwrap()
        .config()
        .unwrap();
    c.lattice.n_h = 24;
    c.lattice.simulated_re = Some(0.05); // K_s = ν u_max/Ca ≤ table::EXPLICIT_KS_LIMIT at N_H = 24
    c.run.t_end = 0.03;
    c.run.sample_every = 0.002;
    c.run.vtk_every = 0.01;
    c.run.checkpoint_every = 0.01;
    c
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("capillary-resume-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn resumed_run_is_bitwise_identical_to_an_uninterrupted_one() {
    let cfg = short_cfg();
    let a = tmp("straight");
    let b = tmp("resumed");
    let opts = |dir: &std::path::Path| RunOptions {
        out_dir: dir.to_path_buf(),
        cache_dir: Some(dir.join("cache")),
        ..RunOptions::default()
    };
    let sa = run_case(&cfg, &opts(&a), &mut |_| {}).unwrap();
    // interrupt after 400 steps, then resume to the end
    let mut first = opts(&b);
    first.max_steps = Some(400);
    run_case(&cfg, &first, &mut |_| {}).unwrap();
    assert!(
        b.join("checkpoint.json").is_file(),
        "checkpoint left by the interrupted run"
    );
    assert!(
        !b.join("summary.json").exists(),
        "no summary before the end"
    );
    let mut second = opts(&b);
    second.resume = true;
    let sb = run_case(&cfg, &second, &mut |_| {}).unwrap();
    let ta = std::fs::read(a.join("timeseries.csv")).unwrap();
    let tb = std::fs::read(b.join("timeseries.csv")).unwrap();
    assert!(ta == tb, "time series differ after resume");
    assert_eq!(sa.delta_p_max, sb.delta_p_max);
    assert_eq!(sa.n_l_final, sb.n_l_final);
    assert_eq!(sa.steps, sb.steps);
    for f in [
        "config.toml",
        "parameters.md",
        "parameters.csv",
        "timeseries.csv",
        "summary.json",
        "timeseries.png",
        "shapes.png",
        "run.pvd",
        "vtk/fluid_00000.vti",
        "vtk/bodies_00000.vtp",
    ] {
        assert!(b.join(f).is_file(), "missing output {f}");
    }
    assert!(
        !b.join("checkpoint.json").exists(),
        "checkpoint removed after completion"
    );
    let pvd = std::fs::read_to_string(b.join("run.pvd")).unwrap();
    assert_eq!(
        pvd,
        std::fs::read_to_string(a.join("run.pvd")).unwrap(),
        "the .pvd collection is identical after resume"
    );
    // the written config parses back to the same configuration
    let back = SceneConfig::from_toml_file(&b.join("config.toml")).unwrap();
    assert_eq!(back, cfg);
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn invalid_config_writes_nothing() {
    let mut cfg = short_cfg();
    cfg.particle.as_mut().unwrap().phys_gap = -1e-9;
    let d = tmp("invalid");
    let opts = RunOptions {
        out_dir: d.clone(),
        ..RunOptions::default()
    };
    let e = run_case(&cfg, &opts, &mut |_| {}).unwrap_err().to_string();
    assert!(e.contains("particle.phys_gap"), "{e}");
    assert!(!d.exists(), "nothing written for an invalid configuration");
}
