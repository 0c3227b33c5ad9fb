//! A circular cell passing a rigid adhering particle (the registered scene `cell_over_adhering_particle`:
//! rectangular particle, h/b = 0.25, Ca = 0, bound to the wall), at a coarse resolution for a quick look:
//! prints the parameter table (Table-1 form), steps the coupled scene to t·u_max/H = 0.3 and prints δp, r/H
//! and N_L/N_L,0 along the way. The default scene (`capillary run`) has a soft particle instead.
//!
//! `cargo run --release --example cell_over_particle`

use capillary::capillary_cases::config::ParticleMechanics;
use capillary::capillary_cases::scene::{BuildOptions, Scene};
use capillary::capillary_cases::scenes;
use capillary::capillary_cases::table::ParameterTable;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut cfg = scenes::find("cell_over_adhering_particle")?.config()?;
    let particle = cfg.particle.as_ref().ok_or("the scene has no particle")?;
    assert_eq!(
        particle.mechanics,
        ParticleMechanics::Rigid,
        "the example is about a rigid particle"
    );
    cfg.lattice.n_h = 24;
    // Simulated Re 0.08 keeps the membrane stiffness K_s = ν u_max/Ca inside the explicit coupling's bound at
    // this resolution (Re 0.2 would need K_s = 0.23 > 0.1 and is refused).
    cfg.lattice.simulated_re = Some(0.08);
    let conv = cfg.validate()?;
    println!("{}", ParameterTable::new(&cfg, &conv)?);
    let mut scene = Scene::build(&cfg, &BuildOptions::default())?;
    let steps = conv.steps_for_convective_time(0.3) as u64;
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
