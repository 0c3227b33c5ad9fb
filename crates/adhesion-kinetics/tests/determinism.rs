//! Reproducibility: the draw for a ligand at a step depends only on (seed, ligand id, step), so histories are
//! bitwise identical whatever the ligand order or thread split, and a restored state continues identically.

use adhesion_kinetics::{
    BondEvent, BondPopulation, BondSpring, BondState, Dembo, KineticsMode, Ligand, LigandPattern,
    Pt2, Substrate, Vec2, ligands_from_density,
};

const N: usize = 300;

/// A wavy chain sweeping in and out of the capture window of the bottom wall, so that bonds form, stretch
/// and rupture.
fn vertices(step: u64) -> Vec<Pt2> {
    (0..N)
        .map(|i| {
            Pt2::new(
                i as f64,
                12.0 + 10.0 * f64::sin(0.03 * step as f64 + 0.2 * i as f64),
            )
        })
        .collect()
}

fn population(ligands: Vec<Ligand>, seed: u64) -> BondPopulation<Dembo> {
    let law = Dembo::new(0.05, 0.01, 0.005, 1.0).unwrap();
    let spring = BondSpring::with_half_rest_length(0.01, 25.0).unwrap();
    BondPopulation::new(KineticsMode::Kinetic(law), spring, ligands, N, seed).unwrap()
}

fn all_ligands() -> Vec<Ligand> {
    ligands_from_density(0..N, 1.0, LigandPattern::Regular, 0.5).unwrap()
}

/// What is compared per step: events sorted by ligand id, bond states indexed by id, forces bit patterns.
#[derive(Debug, PartialEq)]
struct Record {
    events: Vec<BondEvent>,
    bonds: Vec<BondState>,
    forces: Vec<[u64; 2]>,
}

fn run(pop: &mut BondPopulation<Dembo>, steps: std::ops::Range<u64>) -> Vec<Record> {
    let wall = Substrate::bottom(0.0).unwrap();
    let mut out = Vec::new();
    for step in steps {
        let v = vertices(step);
        pop.update(step, 1.0, &v, &wall).unwrap();
        let mut events = pop.last_events().to_vec();
        events.sort_by_key(|e| e.ligand_id);
        let mut bonds = vec![BondState::Free; N];
        for (l, b) in pop.ligands().iter().zip(pop.bonds()) {
            bonds[l.id as usize] = *b;
        }
        let mut f = vec![Vec2::zeros(); N];
        pop.accumulate_forces(&v, &wall, &mut f).unwrap();
        let forces = f.iter().map(|f| [f.x.to_bits(), f.y.to_bits()]).collect();
        out.push(Record {
            events,
            bonds,
            forces,
        });
    }
    out
}

fn event_count(rec: &[Record]) -> (usize, usize) {
    let n: usize = rec.iter().map(|r| r.events.len()).sum();
    let bound_max = rec
        .iter()
        .map(|r| r.bonds.iter().filter(|b| b.is_bound()).count())
        .max()
        .unwrap();
    (n, bound_max)
}

#[test]
fn permuted_ligand_order_gives_bitwise_identical_histories() {
    let mut a = population(all_ligands(), 5);
    let mut permuted = all_ligands();
    permuted.reverse();
    for i in (0..N).step_by(3) {
        permuted.swap(i, (i * 7 + 11) % N);
    }
    assert_ne!(permuted, all_ligands());
    let mut b = population(permuted, 5);
    let ra = run(&mut a, 0..600);
    let rb = run(&mut b, 0..600);
    let (n_events, max_bound) = event_count(&ra);
    assert!(
        n_events > 500 && max_bound > 20,
        "scenario too quiet to test: {n_events} events, max N_L {max_bound}"
    );
    for (s, (x, y)) in ra.iter().zip(&rb).enumerate() {
        assert_eq!(x, y, "step {s}: permuted ligand order changed the history");
    }
    // The comparison can fail: another seed gives another history.
    let mut c = population(all_ligands(), 6);
    assert_ne!(run(&mut c, 0..600), ra, "seed has no effect");
}

#[test]
fn splitting_ligands_across_threads_gives_the_same_history() {
    let mut whole = population(all_ligands(), 8);
    let reference = run(&mut whole, 0..400);
    let parts: Vec<Vec<Ligand>> = (0..3)
        .map(|k| {
            all_ligands()
                .into_iter()
                .filter(|l| l.id % 3 == k)
                .collect()
        })
        .collect();
    let results: Vec<Vec<Record>> = std::thread::scope(|s| {
        let handles: Vec<_> = parts
            .into_iter()
            .map(|ligands| s.spawn(move || run(&mut population(ligands, 8), 0..400)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for step in 0..400 {
        let mut events: Vec<BondEvent> = results
            .iter()
            .flat_map(|r| r[step].events.iter().copied())
            .collect();
        events.sort_by_key(|e| e.ligand_id);
        assert_eq!(
            events, reference[step].events,
            "step {step}: thread split changed the events"
        );
        for (id, b) in reference[step].bonds.iter().enumerate() {
            assert_eq!(
                results[id % 3][step].bonds[id],
                *b,
                "step {step}, ligand {id}: bond state differs"
            );
        }
    }
}

#[test]
fn restored_state_continues_identically() {
    let mut a = population(all_ligands(), 13);
    run(&mut a, 0..250);
    let saved = a.state().clone();
    assert!(
        saved.bonds.iter().any(|b| b.is_bound()),
        "checkpoint should hold closed bonds"
    );
    let mut b = population(all_ligands(), 999); // the kinetics seed comes from the state
    b.restore(saved).unwrap();
    assert_eq!(b.n_bound(), a.n_bound());
    let ra = run(&mut a, 250..500);
    let rb = run(&mut b, 250..500);
    assert_eq!(ra, rb, "restored population diverged");
    assert_eq!(a.state(), b.state());
}

#[test]
fn restore_rejects_inconsistent_states() {
    let mut a = population(all_ligands(), 1);
    let mut s = a.state().clone();
    s.bonds.pop();
    assert!(a.restore(s).is_err(), "bond count must match the ligands");
    let mut s = a.state().clone();
    s.time = f64::NAN;
    assert!(a.restore(s).is_err(), "time must be finite");
    let mut s = a.state().clone();
    s.bonds[0] = BondState::Bound {
        wall: 0,
        formed_time: 1.0,
        formed_update: 0,
        anchor: 0.0,
    };
    assert!(
        a.restore(s).is_err(),
        "a bond cannot form after the current time"
    );
}

#[cfg(feature = "serde")]
#[test]
fn json_checkpoint_round_trips_and_continues_identically() {
    let mut a = population(all_ligands(), 21);
    run(&mut a, 0..300);
    let json = serde_json::to_string(a.state()).unwrap();
    let state: adhesion_kinetics::PopulationState = serde_json::from_str(&json).unwrap();
    assert_eq!(
        &state,
        a.state(),
        "JSON round trip of the state is not exact"
    );
    let mut b = population(all_ligands(), 0);
    b.restore(state).unwrap();
    assert_eq!(
        run(&mut a, 300..600),
        run(&mut b, 300..600),
        "JSON-restored population diverged"
    );
    // Configuration types serialise too.
    let law = Dembo::new(0.05, 0.01, 0.005, 1.0).unwrap();
    let mode = KineticsMode::Kinetic(law);
    let back: KineticsMode<Dembo> =
        serde_json::from_str(&serde_json::to_string(&mode).unwrap()).unwrap();
    assert_eq!(back, mode);
    let model = adhesion_kinetics::RateModel::Bell(
        adhesion_kinetics::Bell::new(0.1, 0.01, 0.5, 1.0).unwrap(),
    );
    let back: adhesion_kinetics::RateModel =
        serde_json::from_str(&serde_json::to_string(&model).unwrap()).unwrap();
    assert_eq!(back, model);
    let wall = Substrate::channel(0.0, 60.0).unwrap();
    let back: Substrate = serde_json::from_str(&serde_json::to_string(&wall).unwrap()).unwrap();
    assert_eq!(back, wall);
    // Deserialised walls are validated and normalised.
    let tilted: adhesion_kinetics::Wall =
        serde_json::from_str(r#"{"origin":[0.0,1.0],"normal":[0.0,2.0],"extent":null}"#).unwrap();
    assert_eq!(tilted.normal(), Vec2::new(0.0, 1.0));
    assert!(
        serde_json::from_str::<adhesion_kinetics::Wall>(
            r#"{"origin":[0.0,1.0],"normal":[0.0,0.0],"extent":null}"#
        )
        .is_err()
    );
    assert!(
        serde_json::from_str::<adhesion_kinetics::Wall>(
            r#"{"origin":[0.0,1.0],"normal":[0.0,1.0],"extent":[2.0,1.0]}"#
        )
        .is_err()
    );
}
