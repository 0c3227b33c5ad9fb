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
        e.contains("particle.phys_gap") && e.contains("-1e-8"),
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
        e.contains("cell.phys_diameter") && e.contains("8e-6") && e.contains("channel width"),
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
    assert!(
        e.contains("Mach") && (e.contains("0.1") || e.contains("1e-1")),
        "{e}"
    );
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

/// No run of more than 7 digits in a message (numbers in scientific notation, at most 6 significant digits).
fn assert_short_numbers(e: &str) {
    let mut run = 0;
    for c in e.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        assert!(run <= 7, "a number with more than 7 digits in: {e}");
    }
}

/// issue 21 items 5 and 6: every value `info` used to accept (or blame on another field) is refused up front,
/// naming the user's field with its value in scientific notation.
#[test]
fn validation_gaps_name_the_users_field_in_scientific_notation() {
    use capillary_cases::config::RateLawKind;
    type Edit = Box<dyn Fn(&mut SceneConfig)>;
    let cases: Vec<(&str, &str, Edit)> = vec![
        (
            "`contact.phys_particle_wall_range` = NaN",
            "in [0,",
            Box::new(|c| c.contact.phys_particle_wall_range = f64::NAN),
        ),
        (
            "`contact.phys_particle_wall_range` = -1e-6",
            "in [0,",
            Box::new(|c| c.contact.phys_particle_wall_range = -1e-6),
        ),
        (
            "`adhesion.phys_kbt` = 1e-300",
            "[1e-24, 1e-18] J",
            Box::new(|c| c.adhesion.as_mut().unwrap().phys_kbt = 1e-300),
        ),
        (
            "`adhesion.phys_kbt` = 1e300",
            "[1e-24, 1e-18] J",
            Box::new(|c| c.adhesion.as_mut().unwrap().phys_kbt = 1e300),
        ),
        (
            "`channel.phys_rho` = 1e300",
            "[1e-1, 1e5] kg/m³",
            Box::new(|c| c.channel.phys_rho = 1e300),
        ),
        (
            "`adhesion.phys_gamma` = 1e300",
            "(0, 1e-7] m",
            Box::new(|c| {
                let a = c.adhesion.as_mut().unwrap();
                a.rate_law = RateLawKind::Bell;
                a.phys_gamma = 1e300;
            }),
        ),
        (
            "`contact.repulsion_strength` = 1e300",
            "[0, 1e-2]",
            Box::new(|c| c.contact.repulsion_strength = 1e300),
        ),
        (
            "`cell.density_ratio` = 1e-300",
            "[1e-2, 100]",
            Box::new(|c| c.cell.as_mut().unwrap().density_ratio = 1e-300),
        ),
        (
            "`channel.phys_nu` = 1e300",
            "[1e-9, 1e-1] m²/s",
            Box::new(|c| c.channel.phys_nu = 1e300),
        ),
        (
            "`channel.phys_u_max` = 1e-300",
            "[1e-9, 1e2] m/s",
            Box::new(|c| c.channel.phys_u_max = 1e-300),
        ),
        (
            "`adhesion.kf_over_kr0` = 1e300",
            "(0, 1e12]",
            Box::new(|c| c.adhesion.as_mut().unwrap().kf_over_kr0 = 1e300),
        ),
    ];
    for (named, range, edit) in cases {
        let e = err_of(edit);
        assert!(e.contains(named), "expected {named} in: {e}");
        assert!(e.contains(range), "expected the range {range} in: {e}");
        assert_short_numbers(&e);
    }
}

/// Derived lattice numbers are reported as derived, with the user's field and its value.
#[test]
fn derived_numbers_are_reported_as_derived_under_the_users_field() {
    // within its own range, an affinity of 1e7 makes k_f0 Δt = 1e8 1/s · 4.3e-8 s ≈ 4.3 > 0.5
    let e = err_of(|c| c.adhesion.as_mut().unwrap().kf_over_kr0 = 1e7);
    assert!(
        e.contains("`adhesion.phys_k_r0` = 1e1")
            && e.contains("kf_over_kr0 = 1e7")
            && e.contains("k_f0 Δt (derived)"),
        "{e}"
    );
    assert_short_numbers(&e);
    // Bell with γ = 1e-7 m and k_BT = 1e-23 J, both in range: γσ(y_cr − λ)/k_BT = 1e-7 · 1.92e-4 · 12.5e-9 / 1e-23
    // = 2.4e4 > 700, k_off would overflow
    let e = err_of(|c| {
        let a = c.adhesion.as_mut().unwrap();
        a.rate_law = capillary_cases::config::RateLawKind::Bell;
        a.phys_gamma = 1e-7;
        a.phys_kbt = 1e-23;
    });
    assert!(
        e.contains("`adhesion.phys_gamma` = 1e-7")
            && e.contains("Bell exponent")
            && e.contains("(derived)"),
        "{e}"
    );
    // a stiff membrane: the explicit K_s limit, reported under cell.ca with its value
    let e = err_of(|c| c.cell.as_mut().unwrap().ca = 1e-5);
    assert!(
        e.contains("`cell.ca` = 1e-5") && e.contains("(derived)") && e.contains("K_s"),
        "{e}"
    );
    assert_short_numbers(&e);
}

/// issue 21 item 7: the memory a scene allocates is estimated and refused above the limit, before anything runs.
#[test]
fn memory_estimate_refuses_a_grid_above_the_limit() {
    use capillary_cases::config::{FLUID_BYTES_PER_NODE, memory_limit};
    let mut c = default_cfg();
    c.lattice.n_h = 1000;
    c.channel.length_ratio = 100.0;
    let conv = c.converter().unwrap();
    let need = c.memory_estimate(&conv);
    // 100 001 × 1001 nodes; one D2Q9 population buffer is 72 B per node = 7.2 GB (the single allocation that
    // aborted in the issue), and the fluid alone holds two of them plus its fields
    let nodes = 100_001u64 * 1001;
    assert!(
        need >= nodes * FLUID_BYTES_PER_NODE && nodes * 72 > 7_200_000_000,
        "estimate {need} B below the fluid's {} B",
        nodes * FLUID_BYTES_PER_NODE
    );
    let e = c.validate_memory(&conv, 2 << 30).unwrap_err().to_string();
    assert!(
        e.contains("`lattice.n_h` = 1000") && e.contains("GB") && e.contains("memory limit"),
        "{e}"
    );
    // the registered scenes fit in 100 MB; the machine's limit is positive
    let d = default_cfg();
    let conv = d.converter().unwrap();
    assert!(d.memory_estimate(&conv) < 100_000_000);
    d.validate_memory(&conv, 100_000_000).unwrap();
    assert!(memory_limit() > 0);
}

fn lattice_of(lattice: &str) -> Result<SceneConfig, String> {
    SceneConfig::from_toml_str(
        &format!("name = \"t\"\nscene = \"channel_poiseuille\"\n[lattice]\n{lattice}\n"),
        "t.toml",
    )
    .map_err(|e| e.to_string())
}

/// issue 21 item 9: `[lattice] tau = 1.0` alone runs at the physical Re, as documented, and every documented
/// combination can be written in TOML and round-trips through `config.toml`.
#[test]
fn every_documented_lattice_combination_is_writable_and_means_what_the_docs_say() {
    use lbm_core::units::LatticeChoice as L;
    let cases = [
        (
            "n_h = 30",
            L::TauAndReynolds {
                tau: 1.0,
                reynolds: 0.1,
            },
        ),
        ("tau = 0.8", L::Tau { tau: 0.8 }),
        (
            "simulated_re = 0.05",
            L::TauAndReynolds {
                tau: 1.0,
                reynolds: 0.05,
            },
        ),
        (
            "tau = 0.9\nsimulated_re = 0.2",
            L::TauAndReynolds {
                tau: 0.9,
                reynolds: 0.2,
            },
        ),
        (
            "u_max_lattice = 0.01\nsimulated_re = 0.1",
            L::VelocityAndReynolds {
                u_max: 0.01,
                reynolds: 0.1,
            },
        ),
    ];
    for (text, want) in cases {
        let c = lattice_of(text).unwrap();
        assert_eq!(c.lattice.choice().unwrap(), want, "[lattice] {text}");
        let back = SceneConfig::from_toml_str(&c.to_toml_string().unwrap(), "back").unwrap();
        assert_eq!(back, c, "[lattice] {text} round-trips");
    }
    // τ alone: the simulated Reynolds number is the physical one, u_max H/ν = 1.6e-3 · 7.5e-6 / 1.2e-6 = 1e-2
    let c = lattice_of("tau = 1.0").unwrap();
    let conv = c.converter().unwrap();
    let re_sim = conv.u_max() * conv.n_h() as f64 / conv.nu();
    assert!(
        (re_sim - 1e-2).abs() < 1e-12,
        "simulated Re {re_sim} ≠ physical 1e-2"
    );
    for bad in [
        "u_max_lattice = 0.01",
        "tau = 1.0\nu_max_lattice = 0.01\nsimulated_re = 0.1",
    ] {
        let e = lattice_of(bad).unwrap().validate().unwrap_err().to_string();
        assert!(
            e.contains("u_max_lattice") && e.contains("[lattice]"),
            "{bad}: {e}"
        );
    }
}

/// issue 21 item 9: fixed-length arrays refuse extra (or missing) elements.
#[test]
fn fixed_length_arrays_refuse_extra_elements() {
    for center in [
        "[5e-6, 3.75e-6, \"junk\", true]",
        "[5e-6, 3.75e-6, 1e-6]",
        "[5e-6]",
    ] {
        let text = DEFAULT_SCENE_TOML.replacen(
            "phys_center = [5.0e-6, 3.75e-6]",
            &format!("phys_center = {center}"),
            1,
        );
        assert_ne!(text, DEFAULT_SCENE_TOML, "the edit must apply");
        let e = SceneConfig::from_toml_str(&text, "x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("phys_center"), "{center}: {e}");
    }
}

/// issue 21 item 8: names that would leave the output root are refused.
#[test]
fn scene_names_that_escape_the_output_root_are_refused() {
    for name in ["..", "../x", ".", "/tmp/x", "", "a/b", ".cache", "a\\b"] {
        let e = err_of(|c| c.name = name.to_string());
        assert!(
            e.contains("`name`") && e.contains("not starting with"),
            "{name:?}: {e}"
        );
    }
    for ok in ["case_1", "h-b.0.25"] {
        let mut c = default_cfg();
        c.name = ok.into();
        c.validate().unwrap();
    }
}
