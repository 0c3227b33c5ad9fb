//! scratch diagnostics (not committed)
use capillary_cases::scene::{BuildOptions, Particle, Scene};
use capillary_cases::scenes;
fn main() {
    let name = std::env::args()
        .nth(1)
        .unwrap_or("cell_over_soft_particle".into());
    let n: u64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(20000);
    let mut cfg = scenes::find(&name).unwrap().config().unwrap();
    if let Ok(v) = std::env::var("BR") {
        cfg.particle.as_mut().unwrap().bending_ratio = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("MS") {
        cfg.particle.as_mut().unwrap().marker_spacing = v.parse().unwrap();
        if let Some(c) = cfg.cell.as_mut() {
            c.marker_spacing = v.parse().unwrap();
        }
    }
    if let Ok(v) = std::env::var("MECH") {
        cfg.particle.as_mut().unwrap().mechanics = match v.as_str() {
            "rigid" => capillary_cases::config::ParticleMechanics::Rigid,
            "fixed" => capillary_cases::config::ParticleMechanics::Fixed,
            _ => capillary_cases::config::ParticleMechanics::Soft,
        };
        if v == "fixed" {
            cfg.adhesion = None;
        }
    }
    if let Ok(v) = std::env::var("CA") {
        cfg.particle.as_mut().unwrap().ca = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("CBR") {
        cfg.cell.as_mut().unwrap().bending_ratio = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("CMS") {
        cfg.cell.as_mut().unwrap().marker_spacing = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("NH") {
        cfg.lattice.n_h = v.parse().unwrap();
    }
    let mut s = Scene::build(&cfg, &BuildOptions::default()).unwrap();
    let t0 = std::time::Instant::now();
    for k in 0..n {
        if let Err(e) = s.step() {
            println!("step {k}: {e}");
            break;
        }
        if k < 40 && k % 4 == 0 {
            if let Some(Particle::Soft(m)) = &s.particle {
                let x = m.membrane.positions();
                let v = m.membrane.velocities();
                let fi = m.membrane.internal_forces();
                println!(
                    "k={k} v0 y={:.4} vy={:.3e} Fint={:.3e},{:.3e} | v4 y={:.4} vy={:.3e} Fint_y={:.3e} | v12 y={:.4} vy={:.3e}",
                    x[0].y, v[0].y, fi[0].x, fi[0].y, x[4].y, v[4].y, fi[4].y, x[12].y, v[12].y
                );
            }
        }
        if k % (n / 10).max(1) == 0 {
            let v = s
                .particle
                .as_ref()
                .map(|p| p.vertices().to_vec())
                .unwrap_or_default();
            let miny = v.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
            let maxy = v.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
            let nb = s.adhesion.as_ref().map(|a| a.population.n_bound());
            let ext = match &s.particle {
                Some(Particle::Soft(m)) => m
                    .membrane
                    .internal_forces()
                    .iter()
                    .map(|f| f.norm())
                    .fold(0.0, f64::max),
                _ => 0.0,
            };
            if let Some(Particle::Soft(m)) = &s.particle {
                let d = m.membrane.diagnostics();
                let x = m.membrane.positions();
                let a0 = m.membrane.mesh().rest_area();
                let xs: Vec<String> = x
                    .iter()
                    .step_by(4)
                    .map(|p| format!("({:.2},{:.2})", p.x, p.y))
                    .collect();
                println!(
                    "   A/A0={:.4} P/P0-1={:.4} verts {}",
                    capillary_cases::observables::signed_area(x) / a0,
                    d.stretch_ratio,
                    xs.join(" ")
                );
            }
            println!(
                "step {k} t*={:.4} miny={miny:.4} maxy={maxy:.4} bonds={nb:?} max|F_int|={ext:.3e} sample={:?}",
                s.t_star(),
                s.sample().delta_p
            );
        }
    }
    println!("{n} steps in {:.2?}", t0.elapsed());
}
