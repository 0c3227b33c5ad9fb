//! A scene stepped on a team of threads (`lbm_core::Team`: the fluid's rows and the immersed boundary's stencil
//! build split over its members) gives bitwise the results of one thread: fluid populations and moments, every
//! body's vertices, the bonds. Checked on the study's default scene (two explicit membranes, contact, bonds), the
//! rigid adhering particle (probe loads, a rigid body on its floor) and the periodic cell train (four cells,
//! the body-force drive), with teams of 2 and 3 (blocks of unequal size).

use capillary_cases::scene::{BuildOptions, Scene};
use capillary_cases::scenes;
use lbm_core::Team;
use std::sync::Arc;

fn build(name: &str, team: usize) -> Scene {
    let cfg = scenes::find(name)
        .expect("registered scene")
        .config()
        .expect("embedded config");
    let opts = BuildOptions {
        team: (team > 1).then(|| Arc::new(Team::new(team).expect("team starts"))),
        ..BuildOptions::default()
    };
    Scene::build(&cfg, &opts).expect("scene builds")
}

#[test]
fn scenes_on_a_team_equal_one_thread_bitwise() {
    for name in [
        "cell_over_soft_particle",
        "cell_over_adhering_particle",
        "periodic_cell_train",
    ] {
        let mut one = build(name, 1);
        let mut teams = [build(name, 2), build(name, 3)];
        for step in 0..400 {
            one.step().expect("step on one thread");
            for t in &mut teams {
                t.step().expect("step on a team");
            }
            if step % 100 != 99 {
                continue;
            }
            for (t, size) in teams.iter().zip([2, 3]) {
                let (a, b) = (one.coupler(), t.coupler());
                assert!(
                    a.fluid().state() == b.fluid().state(),
                    "{name}: populations differ at step {} between one thread and a team of {size}",
                    step + 1
                );
                assert!(
                    a.fluid().density() == b.fluid().density()
                        && a.fluid().velocity() == b.fluid().velocity(),
                    "{name}: moments differ at step {} (team of {size})",
                    step + 1
                );
                for (ba, bb) in a.bodies().iter().zip(b.bodies()) {
                    assert!(
                        ba.vertices() == bb.vertices(),
                        "{name}: body `{}` differs at step {} (team of {size})",
                        ba.name(),
                        step + 1
                    );
                }
                for (sa, sb) in a.bonds().iter().zip(b.bonds()) {
                    assert!(
                        sa.link.population.bonds() == sb.link.population.bonds(),
                        "{name}: bonds differ at step {} (team of {size})",
                        step + 1
                    );
                }
            }
        }
    }
}

#[test]
fn a_team_larger_than_the_limit_is_refused_before_anything_is_written() {
    use capillary_cases::CasesError;
    use capillary_cases::run::{RunOptions, run_case};
    let cfg = scenes::find("cell_over_soft_particle")
        .expect("registered scene")
        .config()
        .expect("embedded config");
    let dir = std::env::temp_dir().join(format!("capillary-team-refused-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = RunOptions {
        out_dir: dir.clone(),
        team: lbm_core::team::MAX_TEAM_SIZE + 1,
        ..RunOptions::default()
    };
    match run_case(&cfg, &opts, &mut |_| {}) {
        Err(CasesError::OutOfRange { field, value, .. }) => {
            assert_eq!(field, "team");
            assert_eq!(value, (lbm_core::team::MAX_TEAM_SIZE + 1).to_string());
        }
        other => panic!("expected OutOfRange for `team`, got {other:?}"),
    }
    assert!(!dir.exists(), "a refused team size wrote {}", dir.display());
}
