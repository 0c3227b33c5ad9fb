//! The corpus of bad scenes in `tests/bad_scenes/`: each file's first line is `# expect: <fragment>`, an optional
//! second line `# base: <registered scene>` (default `cell_over_soft_particle`), and the rest a TOML overlay merged
//! into that valid scene (one or two lines added to a small valid scene). Each must be refused by parsing or
//! validation with a message containing the fragment, and without a panic.

use capillary_cases::config::SceneConfig;

fn merge(base: &mut toml::Table, overlay: toml::Table) {
    for (k, v) in overlay {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

#[test]
fn every_bad_scene_of_the_corpus_is_refused_with_its_expected_message() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_scenes");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 20, "corpus has {} files", files.len());
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        let expect = lines
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{}: first line must be `# expect: …`", path.display()))
            .to_string();
        let base_name = text
            .lines()
            .nth(1)
            .and_then(|l| l.strip_prefix("# base: "))
            .unwrap_or("cell_over_soft_particle");
        let entry = capillary_cases::scenes::find(base_name).unwrap();
        let mut base: toml::Table = toml::from_str(entry.toml).unwrap();
        let overlay: toml::Table = toml::from_str(&text)
            .unwrap_or_else(|e| panic!("{}: overlay is not TOML: {e}", path.display()));
        merge(&mut base, overlay);
        let merged = toml::to_string(&base).unwrap();
        let err = match SceneConfig::from_toml_str(&merged, &path.display().to_string()) {
            Err(e) => e.to_string(),
            Ok(cfg) => match cfg.validate() {
                Err(e) => e.to_string(),
                Ok(_) => panic!(
                    "{}: accepted, expected an error with {expect:?}",
                    path.display()
                ),
            },
        };
        assert!(
            err.contains(&expect),
            "{}: expected {expect:?} in the error:\n{err}",
            path.display()
        );
    }
}
