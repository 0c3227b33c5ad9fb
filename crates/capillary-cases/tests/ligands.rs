//! Ligands at the study's physical spacing (docs/model.md §2.2): the particle's base carries N_L,0 = 60 ligands at
//! the same physical sites at every N_H, all bound at the start; the former per-element reading keeps its
//! grid-dependent count; bad spacings are refused naming the field.

mod support;

use capillary_cases::config::SceneConfig;
use capillary_cases::error::CasesError;
use capillary_cases::scene::{BuildOptions, Scene};

fn cfg(scene: &str, edit: &str) -> Result<SceneConfig, CasesError> {
    let e = capillary_cases::scenes::find(scene).unwrap();
    let c = SceneConfig::from_toml_str(&support::merged_toml(e.toml, edit), "<test>")?;
    c.validate()?;
    Ok(c)
}

/// Ligand sites in metres, and the number of bonds at t = 0.
fn sites(scene: &str, edit: &str) -> (Vec<[f64; 2]>, usize) {
    let c = cfg(scene, edit).unwrap();
    let s = Scene::build(&c, &BuildOptions::default()).unwrap();
    let link = s.particle_bonds().expect("an adhering particle");
    let v = s.particle().unwrap().vertices();
    let dx = s.units().dx();
    let out = link
        .population
        .ligands()
        .iter()
        .map(|l| {
            let x = l.site(v);
            [x.x * dx, x.y * dx]
        })
        .collect();
    (out, link.population.n_bound())
}

#[test]
fn the_base_carries_the_studys_60_ligands_at_the_same_sites_at_every_resolution() {
    for scene in ["cell_over_soft_particle", "cell_over_adhering_particle"] {
        let c = cfg(scene, "").unwrap();
        let p = c.particle.as_ref().unwrap();
        let (b, x_left) = (p.phys_base, p.phys_x - 0.5 * p.phys_base);
        let mut heights = Vec::new();
        for n_h in [30, 45, 60] {
            let (s, bound) = sites(scene, &format!("[lattice]\nn_h = {n_h}\n"));
            assert_eq!(
                s.len(),
                60,
                "{scene}, N_H = {n_h}: N_L,0 = 60 ligands on the 2 μm base (study, docs/model.md §1.1/§2.2)"
            );
            assert_eq!(
                bound, 60,
                "{scene}, N_H = {n_h}: every base ligand starts bound (gap 12.5 nm < y_cr = 25 nm)"
            );
            for (k, x) in s.iter().enumerate() {
                let want = x_left + (k as f64 + 0.5) * b / 60.0;
                assert!(
                    (x[0] - want).abs() < 1e-9 * b,
                    "{scene}, N_H = {n_h}: ligand {k} at x = {:.6e} m, expected (k + ½)·b/60 from the corner = \
                     {want:.6e} m",
                    x[0]
                );
            }
            // all on the flat base: one height per resolution
            let y0 = s[0][1];
            assert!(
                s.iter().all(|x| (x[1] - y0).abs() < 1e-12 * b),
                "{scene}: base not flat"
            );
            heights.push(y0);
        }
        if scene == "cell_over_adhering_particle" {
            // the rigid particle sits at the physical gap at every N_H
            for y in &heights {
                assert!(
                    (y - p.phys_gap).abs() < 1e-3 * p.phys_gap,
                    "rigid base at y = {y:.4e} m, expected the gap y_P0 = {:.4e} m",
                    p.phys_gap
                );
            }
        }
    }
}

#[test]
fn per_element_placement_keeps_the_grid_dependent_count() {
    // one ligand on every second base element of 1Δx: b/Δx · ½ = 4, 6, 8 at N_H = 30, 45, 60 (docs/model.md §2.2)
    for (n_h, want) in [(30, 4), (45, 6), (60, 8)] {
        let (s, bound) = sites(
            "cell_over_soft_particle",
            &format!(
                "[lattice]\nn_h = {n_h}\n[adhesion]\nligand_placement = \"per_element\"\nligand_density = 0.5\n"
            ),
        );
        assert_eq!(s.len(), want, "N_H = {n_h}: ρ_L = 0.5 of b/Δx elements");
        assert_eq!(bound, want, "N_H = {n_h}: all start bound");
    }
}

#[test]
fn bad_ligand_settings_are_refused_naming_the_field() {
    let field = |edit: &str| match cfg("cell_over_adhering_particle", edit) {
        Err(CasesError::OutOfRange { field, .. }) => field,
        other => panic!("{edit}: expected a range error, got {other:?}"),
    };
    for bad in ["0.0", "-1e-9", "1e-3", "1e-14"] {
        assert_eq!(
            field(&format!("[adhesion]\nphys_ligand_spacing = {bad}\n")),
            "adhesion.phys_ligand_spacing",
            "spacing {bad} m: no ligand on a 2 μm base, or more than the ligand limit"
        );
    }
    assert_eq!(
        field("[adhesion]\nligand_density = 0.3\n"),
        "adhesion.ligand_density",
        "ρ_L has no effect with ligand_placement = \"spacing\": refused, not ignored"
    );
    assert!(
        cfg(
            "cell_over_adhering_particle",
            "[adhesion]\nligand_placement = \"per_element\"\nligand_density = 0.3\n"
        )
        .is_ok()
    );
}
