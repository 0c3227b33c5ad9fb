//! Named presets: sets of overrides applied to a [`SceneConfig`] before validation (`capillary run --preset NAME`,
//! `capillary info --preset NAME`), and the override mechanism the scene atlas uses for its knobs.
//!
//! An override is a dotted TOML key and a value (`lattice.n_h = 24`). It is applied to the configuration's TOML
//! form and the result is parsed back, so an unknown key is refused by the configuration's own
//! `deny_unknown_fields` check, naming the key. Overrides of an optional section the scene does not have (`cell.*`
//! in a scene without a cell, `particle.*`, `adhesion.*`) are skipped, so one preset serves every scene.
//!
//! The presets' values, error and cost are measured by `capillary atlas` (docs/accuracy-cost.md); the table
//! in [`PRESETS_HELP`] is printed by `capillary run --help`.

use capillary_cases::CasesError;
use capillary_cases::config::SceneConfig;

/// One override: dotted key and TOML value.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Dotted key, e.g. `lattice.n_h`.
    pub key: String,
    /// Value.
    pub value: toml::Value,
}

impl Override {
    /// An override from a key and anything TOML can hold.
    pub fn new(key: &str, value: impl Into<toml::Value>) -> Self {
        Self {
            key: key.into(),
            value: value.into(),
        }
    }
}

impl std::fmt::Display for Override {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {}", self.key, self.value)
    }
}

/// Optional sections: overrides into them are skipped when the scene does not have them.
const OPTIONAL_SECTIONS: [&str; 3] = ["cell", "particle", "adhesion"];

/// Applies overrides to a configuration (no validation; call [`SceneConfig::validate`] afterwards).
///
/// # Errors
/// [`CasesError::Parse`] naming the override if the key is unknown or the value has the wrong type.
pub fn apply_overrides(
    cfg: &SceneConfig,
    overrides: &[Override],
) -> Result<SceneConfig, CasesError> {
    let mut v = toml::Value::try_from(cfg).map_err(|e| CasesError::Parse {
        origin: "preset".into(),
        message: e.to_string(),
    })?;
    for o in overrides {
        let parts: Vec<&str> = o.key.split('.').collect();
        let Some((last, path)) = parts.split_last() else {
            continue;
        };
        // an optional section the scene does not have: skip
        if let Some(first) = path.first()
            && OPTIONAL_SECTIONS.contains(first)
            && v.get(*first).is_none()
        {
            continue;
        }
        let mut t = &mut v;
        for p in path {
            let table = t.as_table_mut().ok_or_else(|| CasesError::Parse {
                origin: format!("override `{o}`"),
                message: format!("`{p}` is not a table"),
            })?;
            t = table
                .entry((*p).to_string())
                .or_insert_with(|| toml::Value::Table(Default::default()));
        }
        let table = t.as_table_mut().ok_or_else(|| CasesError::Parse {
            origin: format!("override `{o}`"),
            message: "the parent of the key is not a table".into(),
        })?;
        table.insert((*last).to_string(), o.value.clone());
        // check each override on its own, so the error names it
        v.clone()
            .try_into::<SceneConfig>()
            .map_err(|e| CasesError::Parse {
                origin: format!("override `{o}`"),
                message: e.to_string(),
            })?;
    }
    v.try_into::<SceneConfig>().map_err(|e| CasesError::Parse {
        origin: "overrides".into(),
        message: e.to_string(),
    })
}

/// A named preset.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    /// Name (`--preset NAME`).
    pub name: &'static str,
    /// One-line purpose.
    pub summary: &'static str,
    /// The overrides.
    pub overrides: Vec<Override>,
}

/// The presets, coarsest first. Their values were chosen from the scene atlas (docs/accuracy-cost.md, measured on
/// `cell_over_adhering_particle` at its simulated Re 0.1). They set the resolution only: the simulated Re a scene
/// needs for the explicit membrane bound is the scene's (0.05 with a soft particle).
pub fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "draft",
            summary: "quick look: the coarsest lattice of the scene atlas (N_H = 28)",
            overrides: vec![Override::new("lattice.n_h", 28)],
        },
        Preset {
            name: "default",
            summary: "the registered scenes' resolution (N_H = 30)",
            overrides: vec![Override::new("lattice.n_h", 30)],
        },
        Preset {
            name: "fine",
            summary: "reference quality: N_H = 38 (the atlas's finest scene level, its reference)",
            overrides: vec![Override::new("lattice.n_h", 38)],
        },
    ]
}

/// Help text listing every preset and its overrides (kept equal to [`presets`] by a test).
pub const PRESETS_HELP: &str = "Named set of overrides applied to the scene before validation \
(measured error and cost: docs/accuracy-cost.md):
  draft    lattice.n_h = 28
  default  lattice.n_h = 30
  fine     lattice.n_h = 38
Presets set the resolution only; each scene keeps its simulated Re (0.1, or 0.05 with a soft particle).";

/// The preset called `name`.
///
/// # Errors
/// [`CasesError::OutOfRange`] naming `--preset`, the value and the accepted names.
pub fn find(name: &str) -> Result<Preset, CasesError> {
    let all = presets();
    let names: Vec<&str> = all.iter().map(|p| p.name).collect();
    all.iter()
        .find(|p| p.name == name)
        .cloned()
        .ok_or_else(|| CasesError::range("--preset", name, format!("one of {}", names.join(", "))))
}

/// Applies the preset called `name` to `cfg`.
///
/// # Errors
/// See [`find`] and [`apply_overrides`].
pub fn apply(cfg: &SceneConfig, name: &str) -> Result<SceneConfig, CasesError> {
    apply_overrides(cfg, &find(name)?.overrides)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> SceneConfig {
        SceneConfig::from_toml_str(capillary_cases::DEFAULT_SCENE_TOML, "<embedded>").unwrap()
    }

    #[test]
    fn help_lists_every_override_of_every_preset() {
        for p in presets() {
            let line = PRESETS_HELP
                .lines()
                .find(|l| l.trim_start().starts_with(p.name))
                .unwrap_or_else(|| panic!("preset {} missing from PRESETS_HELP", p.name));
            for o in &p.overrides {
                assert!(
                    line.contains(&o.to_string()),
                    "PRESETS_HELP line `{line}` lacks `{o}`"
                );
            }
        }
    }

    #[test]
    fn presets_validate_on_the_default_scene_and_change_n_h() {
        for p in presets() {
            let c = apply(&base(), p.name).unwrap();
            c.validate()
                .unwrap_or_else(|e| panic!("preset {} invalid: {e}", p.name));
        }
        assert_eq!(apply(&base(), "fine").unwrap().lattice.n_h, 38);
    }

    #[test]
    fn unknown_preset_and_unknown_key_are_refused_by_name() {
        let e = find("ultra").unwrap_err().to_string();
        assert!(e.contains("--preset") && e.contains("draft"), "{e}");
        let e = apply_overrides(&base(), &[Override::new("lattice.n_hh", 3)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("n_hh"), "{e}");
    }

    #[test]
    fn overrides_of_absent_optional_sections_are_skipped() {
        let mut c = base();
        c.cell = None;
        c.scene = capillary_cases::config::SceneKind::ParticleAlone;
        let out = apply_overrides(&c, &[Override::new("cell.marker_spacing", 0.75)]).unwrap();
        assert!(out.cell.is_none());
    }
}
