//! The `capillary` binary: listing, parameter tables, and bad input refused with a named field.

use std::process::Command;

fn capillary(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_capillary"))
        .args(args)
        .output()
        .expect("run the capillary binary")
}

#[test]
fn scenes_lists_the_registry() {
    let out = capillary(&["scenes"]);
    assert!(
        out.status.success(),
        "capillary scenes failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for name in ["channel_poiseuille", "cell_alone", "particle_alone"] {
        assert!(
            text.contains(name),
            "scene `{name}` missing from `capillary scenes`:\n{text}"
        );
    }
}

#[test]
fn info_prints_the_parameter_table_with_stability_numbers() {
    let out = capillary(&["info", "cell_alone"]);
    assert!(
        out.status.success(),
        "capillary info failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Mach") || text.contains("Ma"),
        "no lattice Mach number in the table:\n{text}"
    );
    assert!(
        text.contains("τ") || text.contains("tau"),
        "no relaxation time in the table:\n{text}"
    );
}

#[test]
fn unknown_key_is_refused_naming_it_and_writing_nothing() {
    let dir = std::env::temp_dir().join(format!("capillary-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/capillary-cases/scenes/cell_alone.toml"
    ))
    .unwrap();
    let bad = base.replacen("[lattice]", "[lattice]\nn_hh = 40", 1);
    let path = dir.join("bad.toml");
    std::fs::write(&path, bad).unwrap();
    let out_dir = dir.join("out");
    let out = capillary(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(!out.status.success(), "a misspelt key must be refused");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("n_hh"),
        "the error must name the unknown key `n_hh`:\n{err}"
    );
    assert!(
        !out_dir.exists(),
        "nothing may be written for a refused configuration"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn out_of_range_value_is_refused_naming_the_field() {
    let dir = std::env::temp_dir().join(format!("capillary-cli-range-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/capillary-cases/scenes/cell_alone.toml"
    ))
    .unwrap();
    let bad = base.replacen("tau = 1.0", "tau = 0.4", 1);
    let path = dir.join("bad_tau.toml");
    std::fs::write(&path, bad).unwrap();
    let out = capillary(&["info", path.to_str().unwrap()]);
    assert!(!out.status.success(), "τ = 0.4 must be refused");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("tau") || err.contains("τ"),
        "the error must name τ:\n{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
