//! Plain Poiseuille channel in the study's units: build the registered `channel_poiseuille` scene at a coarse
//! resolution, run a few hundred steps and compare the centre-line velocity with the analytic u_max
//! (docs/model.md §9.1).
//!
//! `cargo run --release --example channel_flow`

use capillary::capillary_cases::scene::{BuildOptions, Scene};
use capillary::capillary_cases::scenes;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut cfg = scenes::find("channel_poiseuille")?.config()?;
    cfg.lattice.n_h = 20;
    let mut scene = Scene::build(&cfg, &BuildOptions::default())?;
    for _ in 0..500 {
        scene.step()?;
    }
    let lat = scene.fluid.lattice();
    let u = scene.fluid.velocity()[lat.index(lat.nx / 2, lat.ny / 2)].x;
    let u_phys = scene.units.velocity_to_physical(u);
    println!(
        "centre-line velocity {u_phys:.6e} m/s (analytic {:.6e} m/s), t·u_max/H = {:.4}",
        cfg.channel.phys_u_max,
        scene.t_star()
    );
    Ok(())
}
