//! Modes (kinetic, permanent = σ = ∞, off), the capture distance, observables and typed errors.

use adhesion_kinetics::{
    AdhesionError, BondPopulation, BondSpring, BondState, ConstantRates, Dembo, EventKind,
    EventLog, KineticsMode, KineticsOptions, Ligand, Pt2, Substrate, Vec2,
};

fn chain(ys: &[f64]) -> Vec<Pt2> {
    ys.iter()
        .enumerate()
        .map(|(i, &y)| Pt2::new(i as f64, y))
        .collect()
}

fn ligands(n: usize) -> Vec<Ligand> {
    (0..n)
        .map(|i| Ligand::new(i as u64, i, 0.0).unwrap())
        .collect()
}

fn spring() -> BondSpring {
    BondSpring::with_half_rest_length(0.01, 25.0).unwrap()
}

#[test]
fn bonds_form_only_inside_the_capture_window() {
    // k_on Δt = 0.1 (the limit): a site inside binds within 1000 steps with probability 1 − 0.905^1000 ≈ 1.
    let law = ConstantRates::new(0.1, 0.0).unwrap();
    let ys = [24.999, 25.0, 25.001, 0.0, -1e-9, 40.0];
    let v = chain(&ys);
    let wall = Substrate::bottom(0.0).unwrap();
    let mut pop =
        BondPopulation::new(KineticsMode::Kinetic(law), spring(), ligands(6), 6, 3).unwrap();
    for step in 0..1000 {
        pop.update(step, 1.0, &v, &wall).unwrap();
    }
    let bound: Vec<bool> = pop.bonds().iter().map(BondState::is_bound).collect();
    assert_eq!(
        bound,
        vec![true, false, false, true, false, false],
        "capture window 0 ≤ y < y_cr = 25"
    );
}

#[test]
fn permanent_bonds_form_when_in_range_and_never_break() {
    let wall = Substrate::bottom(0.0).unwrap();
    let mut pop =
        BondPopulation::<Dembo>::new(KineticsMode::Permanent, spring(), ligands(3), 3, 0).unwrap();
    let mut v = chain(&[10.0, 30.0, 30.0]);
    let rep = pop.update(0, 1.0, &v, &wall).unwrap();
    assert_eq!(
        (rep.formed, rep.n_bound),
        (1, 1),
        "in-range ligand binds at once, out-of-range ones do not"
    );
    v[1].y = 20.0;
    let rep = pop.update(1, 1.0, &v, &wall).unwrap();
    assert_eq!(
        (rep.formed, rep.n_bound),
        (1, 2),
        "a ligand entering the window binds at once"
    );
    // Pull the bonds to a stretch where any Dembo law would exceed every k·dt limit: nothing breaks, no error.
    v[0].y = 1e6;
    v[1].y = 1e6;
    for step in 2..10_000 {
        let rep = pop.update(step, 1.0, &v, &wall).unwrap();
        assert_eq!(
            (rep.ruptured, rep.n_bound),
            (0, 2),
            "permanent bond broke at step {step}"
        );
    }
    let f = pop.total_force(&v, &wall).unwrap();
    assert!(
        (f.y + 2.0 * 0.01 * (1e6 - 12.5)).abs() < 1e-6,
        "permanent bonds still pull with σ(y − λ): {f}"
    );
}

#[test]
fn off_mode_does_nothing_at_all() {
    let wall = Substrate::bottom(0.0).unwrap();
    let mut pop =
        BondPopulation::<Dembo>::new(KineticsMode::Off, spring(), ligands(3), 3, 0).unwrap();
    let v = chain(&[10.0, 10.0, 10.0]);
    assert_eq!(pop.bind_in_range(&v, &wall).unwrap(), 0);
    for step in 0..100 {
        let rep = pop.update(step, 1.0, &v, &wall).unwrap();
        assert_eq!((rep.formed, rep.n_bound), (0, 0));
    }
    // Off mode does not even look at the vertices.
    assert!(pop.update(100, 1.0, &[], &wall).is_ok());
    let mut f = vec![Vec2::new(3.0, 4.0); 3];
    pop.accumulate_forces(&v, &wall, &mut f).unwrap();
    assert!(f.iter().all(|x| *x == Vec2::new(3.0, 4.0)));
    assert_eq!(pop.last_step(), Some(100));
    assert_eq!(pop.time(), 101.0);
}

#[test]
fn events_carry_times_and_lifetimes_and_fractions_are_normalised() {
    let law = ConstantRates::new(0.05, 0.08).unwrap();
    let wall = Substrate::bottom(0.0).unwrap();
    let n = 60;
    let v = chain(&vec![12.5; n]);
    let mut pop =
        BondPopulation::new(KineticsMode::Kinetic(law), spring(), ligands(n), n, 4).unwrap();
    assert_eq!(pop.bind_in_range(&v, &wall).unwrap(), n);
    assert_eq!(
        pop.bound_fraction(60).unwrap(),
        1.0,
        "N_L/N_L,0 = 1 at start (docs/model.md §1.3 item 6)"
    );
    assert!(pop.bound_fraction(0).is_err());
    let mut log = EventLog::new();
    let dt = 0.5;
    let mut formed_at = vec![0.0; n];
    let mut n_bound = n;
    for step in 0..400u64 {
        let rep = pop.update(10 + 3 * step, dt, &v, &wall).unwrap(); // steps need only increase
        log.record(pop.last_events());
        for e in pop.last_events() {
            assert_eq!(e.step, 10 + 3 * step);
            assert_eq!(
                e.time,
                pop.time(),
                "event time = population time at the end of the step"
            );
            let i = e.ligand_id as usize;
            match e.kind {
                EventKind::Formed => formed_at[i] = e.time,
                EventKind::Ruptured { lifetime, updates } => {
                    assert_eq!(
                        lifetime,
                        e.time - formed_at[i],
                        "lifetime = rupture time − formation time"
                    );
                    assert!(
                        (lifetime - updates as f64 * dt).abs() < 1e-9,
                        "lifetime = updates × Δt"
                    );
                    assert!(updates >= 1);
                }
            }
        }
        n_bound = n_bound + rep.formed - rep.ruptured;
        assert_eq!(rep.n_bound, n_bound);
        assert_eq!(
            pop.n_bound(),
            pop.bonds().iter().filter(|b| b.is_bound()).count()
        );
    }
    assert!((pop.time() - 200.0).abs() < 1e-12);
    assert!(
        log.n_formed() > 100 && log.n_ruptured() > 100,
        "{} / {}",
        log.n_formed(),
        log.n_ruptured()
    );
    let mean = log.mean_lifetime().unwrap();
    // Lifetimes are geometric in updates with P_r = 1 − e^{−0.04}: mean Δt/P_r = 12.75 (loose sanity bound,
    // censoring of long bonds biases it low).
    assert!(mean > 8.0 && mean < 16.0, "mean lifetime {mean}");
}

#[test]
fn rate_above_the_accuracy_limit_is_a_typed_error_and_leaves_the_state_unchanged() {
    // k_off = 1e-6 exp(0.01 Δy² / 0.2): negligible at rest, 1e-6 e^20 ≈ 485 at Δy = 20.
    let law = Dembo::new(0.05, 1e-6, 0.0, 0.1).unwrap();
    let wall = Substrate::bottom(0.0).unwrap();
    let mut pop =
        BondPopulation::new(KineticsMode::Kinetic(law), spring(), ligands(3), 3, 4).unwrap();
    let mut v = chain(&[12.5, 12.5, 40.0]);
    assert_eq!(pop.bind_in_range(&v, &wall).unwrap(), 2);
    pop.update(0, 1.0, &v, &wall).unwrap();
    assert_eq!(
        pop.n_bound(),
        2,
        "P_r = 1e-6 per step: bonds at rest survive (fixed seed)"
    );
    let before = pop.state().clone();

    // Formation: ligand 2 enters the window with k_on Δt = 0.05 · 3 = 0.15 > 0.1.
    v[2].y = 12.5;
    match pop.update(1, 3.0, &v, &wall) {
        Err(AdhesionError::RateStepTooLarge {
            rate,
            value,
            dt,
            k_dt,
            limit,
            ligand_id,
            ..
        }) => {
            assert_eq!(
                (rate, value, dt, limit, ligand_id),
                ("k_on", 0.05, 3.0, 0.1, 2)
            );
            assert!((k_dt - 0.15).abs() < 1e-15);
        }
        other => panic!("expected RateStepTooLarge for k_on, got {other:?}"),
    }
    assert_eq!(
        pop.state(),
        &before,
        "a failed update must not change the state"
    );

    // Rupture: stretch bond 1 by 20.
    v[2].y = 40.0;
    v[1].y = 32.5;
    let err = pop.update(1, 1.0, &v, &wall).unwrap_err();
    match err {
        AdhesionError::RateStepTooLarge {
            rate,
            value,
            limit,
            ligand_id,
            stretch,
            ..
        } => {
            assert_eq!((rate, ligand_id, limit, stretch), ("k_off", 1, 0.1, 20.0));
            let expected = 1e-6 * f64::exp(20.0);
            assert!(
                (value / expected - 1.0).abs() < 1e-12,
                "error reports the rate {value} vs {expected}"
            );
        }
        ref other => panic!("expected RateStepTooLarge for k_off, got {other:?}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("k_off") && msg.contains("limit 0.1"),
        "message names the rate and the limit: {msg}"
    );
    assert_eq!(
        pop.state(),
        &before,
        "a failed update must not change the state"
    );

    // Raising the documented limit lets the step run.
    let mut pop = pop
        .with_options(KineticsOptions {
            max_k_dt: 1e3,
            ..KineticsOptions::default()
        })
        .unwrap();
    assert!(pop.update(1, 1.0, &v, &wall).is_ok());
    assert!(
        pop.clone()
            .with_options(KineticsOptions {
                max_k_dt: f64::NAN,
                ..KineticsOptions::default()
            })
            .is_err()
    );
    assert!(
        pop.clone()
            .with_options(KineticsOptions {
                max_k_dt: 0.0,
                ..KineticsOptions::default()
            })
            .is_err()
    );
}

#[test]
fn overflowing_rates_are_reported_not_propagated_as_nan() {
    let law = Dembo::new(0.0, 1e-3, 0.0, 1e-6).unwrap();
    let wall = Substrate::bottom(0.0).unwrap();
    let mut pop =
        BondPopulation::new(KineticsMode::Kinetic(law), spring(), ligands(1), 1, 4).unwrap();
    pop.bind_in_range(&chain(&[12.5]), &wall).unwrap();
    let e = pop.update(0, 1.0, &chain(&[1e3]), &wall).unwrap_err();
    assert!(
        matches!(e, AdhesionError::RateStepTooLarge { rate: "k_off", value, .. } if value == f64::INFINITY),
        "{e}"
    );
}

#[test]
fn bad_inputs_are_typed_errors() {
    let law = ConstantRates::new(0.01, 0.01).unwrap();
    let wall = Substrate::bottom(0.0).unwrap();
    let mk = |l: Vec<Ligand>, n: usize| {
        BondPopulation::new(KineticsMode::Kinetic(law), spring(), l, n, 0)
    };
    assert!(matches!(
        mk(ligands(3), 2),
        Err(AdhesionError::ElementOutOfRange {
            element: 2,
            n_elements: 2,
            ..
        })
    ));
    let dup = vec![
        Ligand::new(5, 0, 0.5).unwrap(),
        Ligand::new(5, 1, 0.5).unwrap(),
    ];
    assert!(matches!(
        mk(dup, 2),
        Err(AdhesionError::DuplicateLigandId { ligand_id: 5 })
    ));
    let big = vec![Ligand {
        id: 1 << 63,
        element: 0,
        fraction: 0.5,
    }];
    assert!(matches!(
        mk(big, 1),
        Err(AdhesionError::InvalidParameter {
            name: "ligand id",
            ..
        })
    ));
    let frac = vec![Ligand {
        id: 0,
        element: 0,
        fraction: -0.5,
    }];
    assert!(matches!(
        mk(frac, 1),
        Err(AdhesionError::InvalidParameter {
            name: "ligand fraction",
            ..
        })
    ));
    assert!(mk(vec![], 0).is_err());
    let bad_law = ConstantRates {
        k_on: -1.0,
        k_off: 0.0,
    };
    let e = BondPopulation::new(KineticsMode::Kinetic(bad_law), spring(), ligands(1), 1, 0)
        .unwrap_err();
    assert!(
        matches!(
            e,
            AdhesionError::InvalidParameter {
                name: "k_on",
                value: -1.0,
                ..
            }
        ),
        "{e}"
    );

    let mut pop = mk(ligands(2), 2).unwrap();
    let v = chain(&[5.0, 5.0]);
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = pop.update(0, dt, &v, &wall).unwrap_err();
        assert!(
            matches!(e, AdhesionError::InvalidParameter { name: "dt", .. }),
            "{e}"
        );
    }
    let e = pop.update(0, 1.0, &v[..1], &wall).unwrap_err();
    assert!(
        matches!(
            e,
            AdhesionError::LengthMismatch {
                what: "vertices",
                got: 1,
                expected: 2
            }
        ),
        "{e}"
    );
    let e = pop
        .update(
            0,
            1.0,
            &[Pt2::new(0.0, f64::INFINITY), Pt2::new(1.0, 1.0)],
            &wall,
        )
        .unwrap_err();
    assert!(
        matches!(
            e,
            AdhesionError::NonFiniteSite {
                ligand_id: 0,
                element: 0
            }
        ),
        "{e}"
    );
    assert_eq!(
        pop.last_step(),
        None,
        "failed updates do not advance the step"
    );
    pop.update(7, 1.0, &v, &wall).unwrap();
    let e = pop.update(7, 1.0, &v, &wall).unwrap_err();
    assert_eq!(e, AdhesionError::StepNotIncreasing { step: 7, last: 7 });
}
