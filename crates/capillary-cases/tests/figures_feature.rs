//! The PNG figures follow the `plots` cargo feature: with it a run writes `timeseries.png` and `shapes.png`;
//! without it the run writes every other output, draws nothing and says so through its events (`RunEvent::Message`).

use capillary_cases::run::{RunEvent, RunOptions, run_case};

#[test]
fn figures_are_written_exactly_when_the_plots_feature_is_on() {
    let mut cfg = capillary_cases::scenes::find("cell_over_adhering_particle")
        .unwrap()
        .config()
        .unwrap();
    cfg.lattice.n_h = 24;
    cfg.lattice.simulated_re = Some(0.05); // K_s = ν u_max/Ca ≤ table::EXPLICIT_KS_LIMIT at N_H = 24
    cfg.run.t_end = 0.01;
    cfg.run.sample_every = 0.002;
    cfg.run.vtk_every = 0.01;
    cfg.run.checkpoint_every = 0.01;
    cfg.output.png = true;
    let dir = std::env::temp_dir().join(format!("capillary-figures-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = RunOptions {
        out_dir: dir.clone(),
        cache_dir: Some(dir.join("cache")),
        ..RunOptions::default()
    };
    let mut messages = Vec::new();
    run_case(&cfg, &opts, &mut |e| {
        if let RunEvent::Message(m) = e {
            messages.push(m);
        }
    })
    .unwrap();
    for f in ["summary.json", "timeseries.csv", "parameters.md", "run.pvd"] {
        assert!(
            dir.join(f).is_file(),
            "{f} is written with or without figures"
        );
    }
    let skipped = messages.iter().any(|m| m.contains("figures skipped"));
    let plots = cfg!(feature = "plots");
    for f in ["timeseries.png", "shapes.png"] {
        assert_eq!(
            dir.join(f).is_file(),
            plots,
            "{f} is written exactly when the `plots` feature is on (on: {plots})"
        );
    }
    assert_eq!(
        skipped, !plots,
        "the run says it skipped the figures exactly when `plots` is off: {messages:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
