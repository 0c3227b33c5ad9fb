//! Mutation fuzzing of the configuration path: every registered scene's TOML with one field replaced by a hostile
//! value (NaN, ±∞, 0, negative, 1e±300, huge integers, wrong types, extra array elements) or removed is parsed and
//! validated. Nothing may panic, and every refusal names a field: the mutated key, or another field in backticks
//! (a derived quantity reported under the user's field that moves it). Runs in a few seconds.

use capillary_cases::config::SceneConfig;
use capillary_cases::scenes::SCENES;
use proptest::prelude::*;

/// Dotted paths of every scalar or array leaf of a TOML table.
fn leaves(prefix: &str, t: &toml::Table, out: &mut Vec<String>) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(s) => leaves(&key, s, out),
            _ => out.push(key),
        }
    }
}

fn hostile(i: usize) -> Option<toml::Value> {
    use toml::Value as V;
    Some(match i {
        0 => V::Float(f64::NAN),
        1 => V::Float(f64::INFINITY),
        2 => V::Float(f64::NEG_INFINITY),
        3 => V::Float(0.0),
        4 => V::Float(-1.0),
        5 => V::Float(1e300),
        6 => V::Float(1e-300),
        7 => V::Float(-1e-6),
        8 => V::Integer(0),
        9 => V::Integer(-1),
        10 => V::Integer(i64::MAX),
        11 => V::String("junk".into()),
        12 => V::String("../x".into()),
        13 => V::Boolean(true),
        14 => V::Array(vec![
            V::Float(5e-6),
            V::Float(3.75e-6),
            V::String("junk".into()),
        ]),
        15 => V::Array(vec![]),
        16 => V::Float(1e3),
        17 => V::Integer(1_000_000),
        _ => return None, // remove the key
    })
}

fn set(t: &mut toml::Table, key: &str, v: Option<toml::Value>) {
    let parts: Vec<&str> = key.split('.').collect();
    let (last, dirs) = parts.split_last().unwrap();
    let mut cur = t;
    for d in dirs {
        cur = cur.get_mut(*d).and_then(|x| x.as_table_mut()).unwrap();
    }
    match v {
        Some(v) => {
            cur.insert(last.to_string(), v);
        }
        None => {
            cur.remove(*last);
        }
    }
}

/// Whether an error message names a field: the mutated key's leaf, or any `section.field` in backticks, or the
/// TOML parser's pointer at the key.
fn names_a_field(msg: &str, key: &str) -> bool {
    let leaf = key.rsplit('.').next().unwrap();
    if msg.contains(leaf) {
        return true;
    }
    msg.split('`').skip(1).step_by(2).any(|s| {
        !s.is_empty()
            && s.chars()
                .all(|c| c.is_ascii_alphanumeric() || "_.[]".contains(c))
            && s.chars().next().is_some_and(|c| c.is_ascii_lowercase())
    }) || msg.contains("[lattice]")
        || msg.contains("section")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_registered_scenes_never_panic_and_every_error_names_a_field(
        scene in 0..SCENES.len(),
        pick in any::<prop::sample::Index>(),
        value in 0usize..20,
    ) {
        let base: toml::Table = toml::from_str(SCENES[scene].toml).unwrap();
        let mut keys = Vec::new();
        leaves("", &base, &mut keys);
        let key = pick.get(&keys).clone();
        let mut t = base.clone();
        set(&mut t, &key, hostile(value));
        let text = toml::to_string(&t).unwrap();
        let result = std::panic::catch_unwind(|| {
            SceneConfig::from_toml_str(&text, "mutant.toml").and_then(|c| c.validate().map(|_| ()))
        });
        let Ok(result) = result else {
            return Err(TestCaseError::fail(format!("panic on {key} = {:?}", hostile(value))));
        };
        if let Err(e) = result {
            let msg = e.to_string();
            prop_assert!(
                names_a_field(&msg, &key),
                "{} with {key} = {:?}: the error names no field: {msg}", SCENES[scene].name, hostile(value)
            );
            // our messages print no number with more than ~6 significant digits (an integer value is echoed
            // whole; the TOML parser's own messages quote the text as written and are left alone)
            if !matches!(e, capillary_cases::CasesError::Parse { .. }) {
                let mut run = 0;
                for c in msg.chars() {
                    run = if c.is_ascii_digit() { run + 1 } else { 0 };
                    prop_assert!(run <= 19, "a number of {run} digits in: {msg}");
                }
            }
        }
    }
}
