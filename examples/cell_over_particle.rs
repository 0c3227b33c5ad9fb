//! A circular cell passing a rigid adhering particle, at a coarse resolution for a quick look: prints the
//! parameter table (Table-1 form), steps the coupled scene and prints δp, r/H and N_L/N_L,0 along the way.
//!
//! `cargo run --release --example cell_over_particle`

use capillary::capillary_cases::DEFAULT_SCENE_TOML;
use capillary::capillary_cases::config::SceneConfig;
use capillary::capillary_cases::scene::{BuildOptions, Scene};
use capillary::capillary_cases::table::ParameterTable;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut cfg = SceneConfig::from_toml_str(DEFAULT_SCENE_TOML, "<embedded>")?;
    cfg.lattice.n_h = 24;
    cfg.lattice.simulated_re = Some(0.2);
    let conv = cfg.validate()?;
    println!("{}", ParameterTable::new(&cfg, &conv)?);
    let mut scene = Scene::build(&cfg, &BuildOptions::default())?;
    let steps = conv.steps_for_convective_time(0.5) as u64;
    for k in 0..=steps {
        if k % (steps / 10).max(1) == 0 {
            let s = scene.sample();
            println!(
                "t·u_max/H = {:.3}  δp = {:+.5}  r/H = {:.4}  N_L/N_L,0 = {:.3}",
                s.t_star,
                s.delta_p.unwrap_or(0.0),
                s.r_over_h.unwrap_or(0.0),
                s.n_l.unwrap_or(0.0)
            );
        }
        scene.step()?;
    }
    Ok(())
}
