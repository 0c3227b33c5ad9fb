//! Parameter sweeps: [`SweepConfig`] expands groups of axes over base scenes into concrete [`SceneConfig`]s.
//!
//! Any config field is an axis: `field` is its dotted TOML path (`particle.aspect_ratio`, `lattice.n_h`,
//! `cell.shape`), `values` the TOML values it takes; a group's cases are the Cartesian product of its axes. The
//! case name is `<base>__<leaf>-<value>__…`, so reruns find finished cases (their `summary.json`) and skip them.
//!
//! ```toml
//! name = "thickness"
//! [[group]]
//! base = "cell_over_adhering_particle"        # a registered scene, or a TOML path relative to the sweep file
//! [[group.axis]]
//! field = "particle.aspect_ratio"
//! values = [0.25, 0.5]
//! ```

use crate::config::SceneConfig;
use crate::error::CasesError;
use crate::scenes;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The study's matrix (docs/model.md §1.1): cells × thickness × particle mechanics, the Cell-Alone and
/// Particle-Alone baselines and circular particles of the same blockage.
pub const STUDY_SWEEP_TOML: &str = include_str!("../scenes/study_sweep.toml");

/// One sweep axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// Dotted path of the config field (e.g. `particle.aspect_ratio`).
    pub field: String,
    /// Values taken (TOML values of the field's type).
    pub values: Vec<toml::Value>,
}

/// A group: a base scene and the axes varied over it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepGroup {
    /// Registered scene name or TOML path (relative to the sweep file).
    pub base: String,
    /// Axes (Cartesian product); none means the base alone.
    #[serde(default)]
    pub axis: Vec<Axis>,
}

/// A sweep definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepConfig {
    /// Sweep name (output goes to `out/<name>/<case>/`).
    pub name: String,
    /// Number of cases run at once (default: the number of rayon threads).
    #[serde(default)]
    pub parallel_cases: Option<usize>,
    /// Groups (at least one; an empty sweep is refused by [`SweepConfig::expand`]).
    #[serde(default)]
    pub group: Vec<SweepGroup>,
}

fn parse_err(origin: &str, e: impl std::fmt::Display) -> CasesError {
    CasesError::Parse {
        origin: origin.to_string(),
        message: e.to_string(),
    }
}

fn value_label(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string().replace([' ', '[', ']', ','], "_"),
    }
}

/// Sets `field` (dotted path) to `value` in a TOML table, creating intermediate tables.
///
/// # Errors
/// [`CasesError::OutOfRange`] if a path component exists but is not a table.
pub fn set_field(
    table: &mut toml::Table,
    field: &str,
    value: toml::Value,
) -> Result<(), CasesError> {
    let parts: Vec<&str> = field.split('.').collect();
    let (last, dirs) = parts.split_last().expect("split yields at least one part");
    let mut t = table;
    for d in dirs {
        let entry = t
            .entry(d.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry.as_table_mut().ok_or_else(|| {
            CasesError::range(field, d, "path component is not a table in the base scene")
        })?;
    }
    t.insert(last.to_string(), value);
    Ok(())
}

impl SweepConfig {
    /// Parses a sweep TOML.
    ///
    /// # Errors
    /// [`CasesError::Parse`] with the key and location.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, CasesError> {
        toml::from_str(text).map_err(|e| parse_err(origin, e))
    }

    /// The study's default matrix ([`STUDY_SWEEP_TOML`]).
    ///
    /// # Errors
    /// Never for the embedded file (tested).
    pub fn study() -> Result<Self, CasesError> {
        Self::from_toml_str(STUDY_SWEEP_TOML, "<embedded study_sweep.toml>")
    }

    /// Expands the sweep into validated cases. `dir` resolves relative base paths.
    ///
    /// # Errors
    /// [`CasesError::Parse`] when a field value has the wrong type or an unknown field is named,
    /// [`CasesError::OutOfRange`]/[`CasesError::Inconsistent`] from validation of a case (prefixed by its name),
    /// [`CasesError::UnknownScene`] for a missing base.
    pub fn expand(&self, dir: Option<&Path>) -> Result<Vec<SceneConfig>, CasesError> {
        crate::config::validate_name("name", &self.name)?;
        if self.parallel_cases == Some(0) {
            return Err(CasesError::range(
                "parallel_cases",
                0,
                "an integer >= 1 (cases run at once)",
            ));
        }
        let mut out = Vec::new();
        for g in &self.group {
            let (base_text, base_name) = match scenes::find(&g.base) {
                Ok(e) => (e.toml.to_string(), e.name.to_string()),
                Err(_) => {
                    let p =
                        dir.map_or_else(|| Path::new(&g.base).to_path_buf(), |d| d.join(&g.base));
                    if !p.is_file() {
                        return Err(CasesError::UnknownScene(g.base.clone()));
                    }
                    let text = std::fs::read_to_string(&p).map_err(|e| CasesError::io(&p, e))?;
                    let stem = p
                        .file_stem()
                        .map_or("case".into(), |s| s.to_string_lossy().into_owned());
                    (text, stem)
                }
            };
            let base: toml::Table =
                toml::from_str(&base_text).map_err(|e| parse_err(&g.base, e))?;
            // Cartesian product by odometer
            let dims: Vec<usize> = g.axis.iter().map(|a| a.values.len()).collect();
            if dims.contains(&0) {
                return Err(CasesError::Inconsistent(format!(
                    "sweep group `{}` has an axis without values",
                    g.base
                )));
            }
            let total: usize = dims.iter().product();
            for k in 0..total {
                let mut t = base.clone();
                let mut name = base_name.clone();
                let mut rem = k;
                for (a, &d) in g.axis.iter().zip(&dims) {
                    let v = &a.values[rem % d];
                    rem /= d;
                    set_field(&mut t, &a.field, v.clone())?;
                    let leaf = a.field.rsplit('.').next().unwrap_or(&a.field);
                    name.push_str(&format!("__{leaf}-{}", value_label(v)));
                }
                set_field(&mut t, "name", toml::Value::String(name.clone()))?;
                let cfg: SceneConfig = toml::Value::Table(t)
                    .try_into()
                    .map_err(|e: toml::de::Error| parse_err(&format!("sweep case {name}"), e))?;
                cfg.validate()
                    .map_err(|e| CasesError::Inconsistent(format!("sweep case {name}: {e}")))?;
                out.push(cfg);
            }
        }
        if out.is_empty() {
            return Err(CasesError::Inconsistent(format!(
                "sweep `{}` has no cases: add a [[group]] with a `base` scene",
                self.name
            )));
        }
        let mut names: Vec<&str> = out.iter().map(|c| c.name.as_str()).collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(CasesError::Inconsistent(format!(
                "sweep produces the case `{}` twice",
                w[0]
            )));
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{CellShape, ParticleMechanics};

    #[test]
    fn study_matrix_expands_to_the_seed_cases() {
        let cases = SweepConfig::study().unwrap().expand(None).unwrap();
        // 4 cells × 4 h/b × 3 mechanics + 4 Cell Alone + 4 h/b × 2 Particle Alone + 4 h/b × 2 circular particles
        assert_eq!(
            cases.len(),
            48 + 4 + 8 + 8,
            "study matrix size (docs/model.md §1.1)"
        );
        let parachute_fixed = cases
            .iter()
            .filter(|c| {
                c.cell
                    .as_ref()
                    .is_some_and(|x| x.shape == CellShape::Parachute)
                    && c.particle
                        .as_ref()
                        .is_some_and(|p| p.mechanics == ParticleMechanics::Fixed)
            })
            .count();
        assert_eq!(parachute_fixed, 4);
    }

    #[test]
    fn axis_sets_any_field_and_bad_values_name_the_field() {
        let s = SweepConfig::from_toml_str(
            r#"
name = "t"
[[group]]
base = "cell_over_adhering_particle"
[[group.axis]]
field = "lattice.n_h"
values = [36, 40]
"#,
            "t",
        )
        .unwrap();
        let cases = s.expand(None).unwrap();
        assert_eq!(cases.len(), 2);
        assert_eq!(cases[1].lattice.n_h, 40);
        assert_eq!(cases[1].name, "cell_over_adhering_particle__n_h-40");
        let bad = SweepConfig::from_toml_str(
            r#"
name = "t"
[[group]]
base = "cell_over_adhering_particle"
[[group.axis]]
field = "particle.aspect_ratio"
values = [5.0]
"#,
            "t",
        )
        .unwrap();
        let e = bad.expand(None).unwrap_err().to_string();
        assert!(
            e.contains("particle.aspect_ratio") && e.contains("(0, 2]"),
            "{e}"
        );
        let unknown = SweepConfig::from_toml_str(
            r#"
name = "t"
[[group]]
base = "cell_over_adhering_particle"
[[group.axis]]
field = "particle.thickness"
values = [1.0]
"#,
            "t",
        )
        .unwrap();
        let e = unknown.expand(None).unwrap_err().to_string();
        assert!(e.contains("thickness"), "unknown field named: {e}");
    }
}
