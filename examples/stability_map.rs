//! Stability maps at the extremes of the parameters: sweeps each parameter to and past its limits with
//! short runs on small grids, classifies every run (stable with invariants checked / refused before the start /
//! stopped by a typed error / GARBAGE), prints the tables (Markdown) and draws the maps to
//! `docs/figures/stability_*.png`. The same harness (`tests/stability_support`) backs `tests/stability.rs`.
//!
//! ```sh
//! cargo run --release --example stability_map            # all maps and sweeps, a few minutes on 2 cores
//! cargo run --release --example stability_map -- lbm     # only the plain lbm-core map (seconds)
//! ```

#[path = "../tests/stability_support/mod.rs"]
mod support;

use capillary::capillary_cases::config::{ParticleMechanics, SceneConfig};
use capillary::capillary_cases::output::plot::{encode_png, write_png};
use plotters::prelude::*;
use std::path::Path;
use support::*;

/// One map: a grid of outcomes over two parameters.
struct Map {
    file: &'static str,
    title: String,
    x_name: &'static str,
    y_name: &'static str,
    x_labels: Vec<String>,
    y_labels: Vec<String>,
    /// cells[j][i]: outcome at (x_i, y_j).
    cells: Vec<Vec<Outcome>>,
}

fn color(o: &Outcome) -> RGBColor {
    match o {
        Outcome::Stable { .. } => RGBColor(120, 190, 120),
        Outcome::Refused(_) => RGBColor(185, 185, 185),
        Outcome::Stopped { .. } => RGBColor(240, 170, 70),
        Outcome::Garbage { .. } => RGBColor(210, 40, 40),
    }
}

fn letter(o: &Outcome) -> &'static str {
    match o {
        Outcome::Stable { .. } => "S",
        Outcome::Refused(_) => "R",
        Outcome::Stopped { .. } => "X",
        Outcome::Garbage { .. } => "!",
    }
}

fn draw_err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

fn draw_map(m: &Map) -> Result<Vec<u8>, String> {
    use capillary::capillary_cases::output::plot::FONT;
    // registering twice is harmless (the same bytes under the same name)
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "font registration failed".to_string())?;
    let (w, h) = (1000u32, 700u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let (main, legend) = root.split_horizontally(800);
        let nx = m.x_labels.len() as i32;
        let ny = m.y_labels.len() as i32;
        let mut chart = ChartBuilder::on(&main)
            .caption(&m.title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(60)
            .y_label_area_size(90)
            .build_cartesian_2d(0f64..nx as f64, 0f64..ny as f64)
            .map_err(draw_err)?;
        let xl = m.x_labels.clone();
        let yl = m.y_labels.clone();
        let fx = move |v: &f64| {
            let i = (v - 0.5).round();
            if (v - 0.5 - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < xl.len() {
                xl[i as usize].clone()
            } else {
                String::new()
            }
        };
        let fy = move |v: &f64| {
            let j = (v - 0.5).round();
            if (v - 0.5 - j).abs() < 1e-6 && j >= 0.0 && (j as usize) < yl.len() {
                yl[j as usize].clone()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(m.x_name)
            .y_desc(m.y_name)
            .x_labels(4 * nx as usize + 1)
            .y_labels(4 * ny as usize + 1)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(draw_err)?;
        for (j, row) in m.cells.iter().enumerate() {
            for (i, o) in row.iter().enumerate() {
                let (x0, y0) = (i as f64, j as f64);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0 + 0.03, y0 + 0.03), (x0 + 0.97, y0 + 0.97)],
                        color(o).filled(),
                    )))
                    .map_err(draw_err)?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        letter(o),
                        (x0 + 0.42, y0 + 0.62),
                        ("sans-serif", 18).into_font(),
                    )))
                    .map_err(draw_err)?;
            }
        }
        let entries = [
            (
                Outcome::Stable {
                    steps: 0,
                    area_err: 0.0,
                    mass_err: 0.0,
                },
                "S  stable, invariants held",
            ),
            (
                Outcome::Refused(String::new()),
                "R  refused before the start",
            ),
            (
                Outcome::Stopped {
                    step: 0,
                    message: String::new(),
                },
                "X  stopped by a typed error",
            ),
            (
                Outcome::Garbage {
                    step: 0,
                    what: String::new(),
                },
                "!  GARBAGE (none expected)",
            ),
        ];
        for (k, (o, text)) in entries.iter().enumerate() {
            let y = 80 + 40 * k as i32;
            legend
                .draw(&Rectangle::new([(5, y), (25, y + 20)], color(o).filled()))
                .map_err(draw_err)?;
            legend
                .draw(&Text::new(
                    *text,
                    (30, y + 3),
                    ("sans-serif", 11).into_font(),
                ))
                .map_err(draw_err)?;
        }
        root.present().map_err(draw_err)?;
    }
    encode_png(&buf, w, h).map_err(draw_err)
}

fn print_map(m: &Map) {
    println!("\n### {}\n", m.title);
    print!("| {} \\ {} |", m.y_name, m.x_name);
    for x in &m.x_labels {
        print!(" {x} |");
    }
    println!();
    println!("|{}", " --- |".repeat(m.x_labels.len() + 1));
    for (j, row) in m.cells.iter().enumerate().rev() {
        print!("| {} |", m.y_labels[j]);
        for o in row {
            print!(" {} |", o.short());
        }
        println!();
    }
    // the distinct messages, once each
    let mut seen = std::collections::BTreeSet::new();
    for o in m.cells.iter().flatten() {
        let msg = o.message();
        if !msg.is_empty() && seen.insert((o.class(), field_of(&msg))) {
            println!("\n- {}: `{}`", o.class(), msg);
        }
    }
}

fn save(m: &Map) {
    print_map(m);
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("docs/figures")
        .join(m.file);
    match draw_map(m).and_then(|png| write_png(&path, &png).map_err(draw_err)) {
        Ok(()) => eprintln!("wrote {}", path.display()),
        Err(e) => eprintln!("could not draw {}: {e}", path.display()),
    }
}

fn fmt_g(v: f64) -> String {
    if v.is_infinite() {
        "∞".into()
    } else if v != 0.0 && (v.abs() < 1e-2 || v.abs() >= 1e4) {
        format!("{v:.0e}")
    } else {
        format!("{v}")
    }
}

/// Plain lbm-core: Mach number against τ in the channel of the scenes (65 × 17 nodes, L = 4H).
fn lbm_map() -> Map {
    let taus = [
        0.5, 0.501, 0.51, 0.55, 0.6, 1.0, 10.0, 100.0, 1000.0, 1000.5,
    ];
    let machs = [0.01, 0.05, 0.1, 0.2, 0.29, 0.31];
    let cells = machs
        .iter()
        .map(|&ma| {
            taus.iter()
                .map(|&t| channel_outcome(t, ma, 65, 17, 3000))
                .collect()
        })
        .collect();
    Map {
        file: "stability_lbm_mach_tau.png",
        title: "lbm-core channel 65×17, 3000 steps: lattice Mach vs τ".into(),
        x_name: "τ",
        y_name: "Ma = u_max/c_s",
        x_labels: taus.iter().map(|&t| fmt_g(t)).collect(),
        y_labels: machs.iter().map(|&m| fmt_g(m)).collect(),
        cells,
    }
}

/// Cell alone at N_H = 16: membrane capillary number against τ.
fn ca_map(steps: u64) -> Map {
    let taus = [0.51, 0.52, 0.55, 0.6, 1.0, 2.0, 5.0, 20.0, 20.5];
    let cas = [1e-6, 1e-5, 1e-4, 3e-4, 1e-3, 1e-2, 1e-1, 1.0, 1.5];
    let cells = cas
        .iter()
        .map(|&ca| {
            taus.iter()
                .map(|&tau| {
                    let mut cfg = base_scene("cell_alone", 16);
                    cfg.lattice.tau = Some(tau);
                    cfg.cell.as_mut().unwrap().ca = ca;
                    scene_outcome(&cfg, steps, 100)
                })
                .collect()
        })
        .collect();
    Map {
        file: "stability_ca_tau.png",
        title: format!("cell alone, N_H = 16, Re_sim = 0.05, {steps} steps: Ca vs τ"),
        x_name: "τ",
        y_name: "Ca = ρνu_max/k_s",
        x_labels: taus.iter().map(|&t| fmt_g(t)).collect(),
        y_labels: cas.iter().map(|&c| fmt_g(c)).collect(),
        cells,
    }
}

/// Rigid adhering particle alone (h/b = 0.75) at N_H = 12: bond stiffness σ̃ against the simulated Re.
fn sigma_map(steps: u64) -> Map {
    let res = [0.01, 0.1, 1.0, 10.0, 12.0];
    let sigmas = [1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0, 1e3, f64::INFINITY];
    let cells = sigmas
        .iter()
        .map(|&sigma| {
            res.iter()
                .map(|&re| {
                    let mut cfg = sigma_scene(re);
                    if sigma.is_infinite() {
                        // σ = ∞ is the fixed particle (docs/model.md §7.2), not a number
                        cfg.particle.as_mut().unwrap().mechanics = ParticleMechanics::Fixed;
                    } else {
                        cfg.adhesion.as_mut().unwrap().sigma_tilde = sigma;
                    }
                    scene_outcome(&cfg, steps, 100)
                })
                .collect()
        })
        .collect();
    Map {
        file: "stability_sigma_re.png",
        title: format!(
            "rigid particle alone, N_H = 12, τ = 1, {steps} steps: σ̃ vs Re_sim (∞: fixed)"
        ),
        x_name: "simulated Re",
        y_name: "σ̃ = σH/(ρν²)",
        x_labels: res.iter().map(|&r| fmt_g(r)).collect(),
        y_labels: sigmas.iter().map(|&s| fmt_g(s)).collect(),
        cells,
    }
}

/// The σ map's scene: particle_alone with a rigid particle (h/b = 0.75, markers 0.5Δx) at N_H = 12, τ = 1, Re = `re`.
fn sigma_scene(re: f64) -> SceneConfig {
    let mut cfg = base_scene("particle_alone", 12);
    cfg.lattice.tau = Some(1.0);
    cfg.lattice.simulated_re = Some(re);
    cfg.lattice.mach_limit = 0.3;
    cfg.particle.as_mut().unwrap().mechanics = ParticleMechanics::Rigid;
    // the rigid particle's spacing of the registered rigid scenes and of `tests/stability.rs` (particle_alone's
    // 1Δx is its soft particle's; with the former hard particle–wall cut-off, the rigid
    // particle reached the wall by step 139 at 1Δx)
    cfg.particle.as_mut().unwrap().marker_spacing = 0.5;
    if cfg.adhesion.is_none() {
        cfg.adhesion = Some(Default::default());
    }
    cfg
}

/// One-parameter sweeps: (parameter, value, outcome).
fn line_sweeps(steps: u64) -> Vec<(String, String, Outcome)> {
    let mut out = Vec::new();
    let mut push = |p: &str, v: String, o: Outcome| {
        eprintln!("{p} = {v}: {}", o.short());
        out.push((p.to_string(), v, o));
    };
    // area penalty k_a on the cell
    for ka in [0.0, 1e-3, 1.0, 10.0, 20.0, 100.0, 101.0] {
        let mut cfg = base_scene("cell_alone", 16);
        cfg.cell.as_mut().unwrap().area_penalty = ka;
        push(
            "cell.area_penalty k_a",
            fmt_g(ka),
            scene_outcome(&cfg, steps, 100),
        );
    }
    // particle-wall gap, rigid and soft
    for mech in [ParticleMechanics::Rigid, ParticleMechanics::Soft] {
        for gap in [12.5e-9, 1e-9, 1e-12, 0.0, -1e-9] {
            let mut cfg = sigma_scene(0.1);
            cfg.particle.as_mut().unwrap().mechanics = mech;
            cfg.particle.as_mut().unwrap().phys_gap = gap;
            push(
                &format!("particle.phys_gap ({mech:?})"),
                format!("{gap:e} m"),
                scene_outcome(&cfg, steps, 100),
            );
        }
    }
    // cell width against the channel width (N_H = 16 and 32)
    for n_h in [16, 32] {
        for d_over_h in [0.8, 0.9333, 0.95, 0.97, 0.99, 1.0] {
            let mut cfg = base_scene("cell_alone", n_h);
            let h = cfg.channel.phys_height;
            let c = cfg.cell.as_mut().unwrap();
            c.phys_diameter = d_over_h * h;
            c.phys_center[1] = 0.5 * h;
            push(
                &format!("cell.phys_diameter/H (N_H = {n_h})"),
                format!("{d_over_h}"),
                scene_outcome(&cfg, steps, 100),
            );
        }
    }
    // marker spacing of the cell and of a soft particle
    for ms in [0.25, 0.3, 0.5, 1.0, 1.5, 1.75, 2.0, 2.5, 3.0] {
        let mut cfg = base_scene("cell_alone", 16);
        cfg.cell.as_mut().unwrap().marker_spacing = ms;
        push(
            "cell.marker_spacing",
            format!("{ms} Δx"),
            scene_outcome(&cfg, steps, 100),
        );
    }
    for ms in [0.25, 0.3, 0.5, 1.0, 2.0, 3.0] {
        let mut cfg = sigma_scene(0.1);
        cfg.particle.as_mut().unwrap().marker_spacing = ms;
        push(
            "particle.marker_spacing (rigid)",
            format!("{ms} Δx"),
            scene_outcome(&cfg, steps, 100),
        );
    }
    // scene-level Mach limit and τ/N_H combinations that build a large pressure drop
    for (tau, n_h, re, ml) in [
        (1.0, 16, 0.1, 0.3),
        (1.0, 16, 0.1, 0.31),
        (0.52, 16, 0.1, 0.1),
        (0.55, 16, 0.1, 0.1),
        (0.6, 16, 0.1, 0.1),
        (5.0, 16, 0.1, 0.1),
        (20.0, 8, 0.1, 0.3),
        (20.0, 8, 1.0, 0.3),
    ] {
        // plain channel: the fluid alone
        let mut cfg = base_scene("channel_poiseuille", n_h);
        cfg.lattice.tau = Some(tau);
        cfg.lattice.simulated_re = Some(re);
        cfg.lattice.mach_limit = ml;
        push(
            "channel: lattice (τ, N_H, Re, mach_limit)",
            format!("({tau}, {n_h}, {re}, {ml})"),
            scene_outcome(&cfg, steps, 100),
        );
    }
    out
}

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    let t0 = std::time::Instant::now();
    if which == "all" || which == "lbm" {
        save(&lbm_map());
        eprintln!("lbm map: {:.1?}", t0.elapsed());
    }
    if which == "all" || which == "ca" {
        save(&ca_map(3000));
        eprintln!("Ca map: {:.1?}", t0.elapsed());
    }
    if which == "all" || which == "sigma" {
        save(&sigma_map(3000));
        eprintln!("σ map: {:.1?}", t0.elapsed());
    }
    if which == "all" || which == "lines" {
        let rows = line_sweeps(3000);
        println!(
            "\n### One-parameter sweeps\n\n| parameter | value | outcome | message |\n| --- | --- | --- | --- |"
        );
        for (p, v, o) in rows {
            println!(
                "| {p} | {v} | {} | {} |",
                o.short(),
                o.message().replace('|', "/")
            );
        }
        eprintln!("sweeps: {:.1?}", t0.elapsed());
    }
}
