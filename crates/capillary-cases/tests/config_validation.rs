//! Configuration errors name the field, the value and the accepted range; the parameter table carries the
//! docs/model.md §1.2/§2.1 numbers.

use capillary_cases::DEFAULT_SCENE_TOML;
use capillary_cases::config::SceneConfig;
use capillary_cases::table::ParameterTable;

fn default_cfg() -> SceneConfig {
    SceneConfig::from_toml_str(DEFAULT_SCENE_TOML, "<embedded>").unwrap()
}

fn err_of(edit: impl FnOnce(&mut SceneConfig)) -> String {
    let mut c = default_cfg();
    edit(&mut c);
    c.validate().expect_err("must be rejected").to_string()
}

#[test]
fn unknown_keys_are_rejected_with_their_name() {
    // a typo in the [cell] section (deserialised through its shape-default mirror)
    let text = DEFAULT_SCENE_TOML.replacen(
        "phys_diameter = 7.0e-6",
        "phys_diameter = 7.0e-6\nbendin_ratio = 0.0",
        1,
    );
    assert_ne!(text, DEFAULT_SCENE_TOML, "the typo must be injected");
    let e = SceneConfig::from_toml_str(&text, "x.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("bendin_ratio") && e.contains("x.toml"), "{e}");
    let e = SceneConfig::from_toml_str("name = \"a\"\nscene = \"warp_drive\"\n", "y.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("warp_drive"), "{e}");
}

#[test]
fn particle_touching_or_overlapping_the_wall_is_rejected() {
    let e = err_of(|c| c.particle.as_mut().unwrap().phys_gap = -1e-8);
    assert!(
        e.contains("particle.phys_gap") && e.contains("-0.00000001"),
        "{e}"
    );
    assert!(e.contains("overlapping the wall"), "{e}");
    let e = err_of(|c| c.particle.as_mut().unwrap().phys_gap = 0.0);
    assert!(e.contains("particle.phys_gap"), "{e}");
}

#[test]
fn cell_wider_than_the_channel_is_rejected() {
    let e = err_of(|c| c.cell.as_mut().unwrap().phys_diameter = 8e-6);
    assert!(
        e.contains("cell.phys_diameter") && e.contains("0.000008") && e.contains("channel width"),
        "{e}"
    );
    let e = err_of(|c| c.cell.as_mut().unwrap().phys_center = [5e-6, 3.0e-6]);
    assert!(
        e.contains("cell.phys_center[1]") && e.contains("clears both walls"),
        "{e}"
    );
}

#[test]
fn cell_overlapping_the_particle_is_rejected() {
    let e = err_of(|c| c.cell.as_mut().unwrap().phys_center = [12.5e-6, 3.75e-6]);
    assert!(e.contains("overlaps the particle"), "{e}");
}

#[test]
fn lattice_limits_are_enforced() {
    let e = err_of(|c| c.lattice.tau = Some(0.5));
    assert!(e.contains("lattice.tau") && e.contains("(0.5, 20]"), "{e}");
    // Ma = √3 u: with τ = 1, N_H = 30, Re_sim = 60 → u = 60/6/30 = 0.33 ≫ 0.1/√3
    let e = err_of(|c| c.lattice.simulated_re = Some(60.0));
    assert!(e.contains("lattice.simulated_re"), "{e}");
    let e = err_of(|c| {
        c.lattice.tau = None;
        c.lattice.u_max_lattice = Some(0.1);
        c.lattice.simulated_re = Some(5.0);
    });
    assert!(e.contains("Mach") && e.contains("0.1"), "{e}");
    let e = err_of(|c| c.lattice.n_h = 4);
    assert!(e.contains("lattice.n_h") && e.contains("[8, 1000]"), "{e}");
    let e = err_of(|c| {
        c.lattice.tau = None;
        c.lattice.simulated_re = None;
    });
    assert!(e.contains("tau"), "{e}");
}

#[test]
fn kinetic_step_limit_is_enforced() {
    // k_f0 Δt = 8.5e3 k_r0 Δt; at the default lattice Δt ≈ 1.6e-8 s … k_r0 = 1e4 1/s gives k_f0 Δt > 0.5
    let e = err_of(|c| c.adhesion.as_mut().unwrap().phys_k_r0 = 1e4);
    assert!(
        e.contains("adhesion.phys_k_r0") && e.contains("k_f0 Δt"),
        "{e}"
    );
}

#[test]
fn scene_kind_requires_its_sections() {
    let e = err_of(|c| c.cell = None);
    assert!(e.contains("needs a [cell] section"), "{e}");
    let e = err_of(|c| c.scene = capillary_cases::config::SceneKind::CellAlone);
    assert!(e.contains("has no particle"), "{e}");
}

#[test]
fn table_carries_the_physics_md_numbers() {
    // At the study's Re (τ = 1, N_H = 75) the table must reproduce docs/model.md §2.1 row 2: Δt = 1.39e-9 s,
    // k_s,lu = 3.70e-3, σ_lu = 3.70e-4; and §1.2: k_s = 1.92e-3 N/m, σ = 1.92e-4 N/m.
    let mut c = default_cfg();
    c.lattice.n_h = 75;
    c.lattice.tau = Some(1.0);
    c.lattice.simulated_re = None;
    c.run.t_end = 0.5;
    let conv = c.validate().unwrap();
    let t = ParameterTable::new(&c, &conv).unwrap();
    let find = |sym: &str| {
        t.rows
            .iter()
            .find(|r| r.symbol == sym)
            .unwrap_or_else(|| panic!("row {sym}"))
    };
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    assert!(
        rel(find("Δt").si.unwrap(), 1.39e-9) < 5e-3,
        "Δt (docs/model.md §2.1)"
    );
    let ks = find("k_s");
    assert!(
        rel(ks.lattice.unwrap(), 3.70e-3) < 5e-3,
        "k_s,lu {:?} (docs/model.md §2.1)",
        ks.lattice
    );
    assert!(
        rel(ks.si.unwrap(), 1.92e-3) < 1e-6,
        "k_s SI {:?} (docs/model.md §1.2)",
        ks.si
    );
    let sg = find("σ");
    assert!(
        rel(sg.lattice.unwrap(), 3.70e-4) < 5e-3,
        "σ_lu {:?} (docs/model.md §2.1)",
        sg.lattice
    );
    assert!(
        rel(sg.si.unwrap(), 1.92e-4) < 1e-6,
        "σ SI {:?} (docs/model.md §1.2)",
        sg.si
    );
    assert_eq!(
        t.nodes,
        (751, 76),
        "(10 N_H + 1)(N_H + 1) nodes (docs/model.md §2.1)"
    );
    // k_BT in units ρν²H: 3.96e-7 (docs/model.md §1.2)
    let kbt = find("k_BT").lattice.unwrap() / (conv.nu() * conv.nu() * 75.0);
    assert!(rel(kbt, 3.96e-7) < 5e-3, "k_BT/(ρν²H) {kbt}");
    let md = t.to_markdown();
    assert!(md.contains("lattice Mach") && md.contains("| ok |"), "{md}");
    let csv = t.to_csv();
    assert!(csv.lines().count() == t.rows.len() + t.stability.len() + 1);
}
