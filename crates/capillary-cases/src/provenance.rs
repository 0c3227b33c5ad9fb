//! Provenance of a result: the code that produced it and the configuration it ran.
//!
//! Every output of a run carries a [`Provenance`]: the crate version, the git commit of the source tree it was
//! built from (with a dirty flag; `unknown` outside a checkout) and a hash of the *resolved* configuration
//! ([`config_hash`]). Two runs with the same hash ran the same configuration; a checkpoint or a finished case
//! whose hash differs from the configuration asked for was made by another configuration.

use crate::config::SceneConfig;
use serde::{Deserialize, Serialize};

/// A stable 64-bit FNV-1a hash (Fowler–Noll–Vo, variant 1a: offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3). Not cryptographic: it detects changes, it does not authenticate.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The canonical text of a configuration: its TOML serialisation with every field present (defaults filled in),
/// in the declaration order of the config structs. Equal configurations give equal text.
///
/// # Errors
/// [`crate::CasesError::Parse`] if the configuration cannot be serialised (it always can for a config that
/// was parsed from TOML).
pub fn canonical_config(cfg: &SceneConfig) -> Result<String, crate::CasesError> {
    toml::to_string(cfg).map_err(|e| crate::CasesError::Parse {
        origin: "configuration (canonical form)".into(),
        message: e.to_string(),
    })
}

/// Hash of the resolved configuration, `fnv1a64:` and 16 hex digits, over [`canonical_config`].
///
/// # Errors
/// As [`canonical_config`].
pub fn config_hash(cfg: &SceneConfig) -> Result<String, crate::CasesError> {
    Ok(format!(
        "fnv1a64:{:016x}",
        fnv1a(canonical_config(cfg)?.as_bytes())
    ))
}

/// What produced a result: code version, source commit and configuration hash.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// Program name and crate version, e.g. `capillary-cases 0.1.0`.
    pub code: String,
    /// Git commit of the source tree at build time (`unknown` outside a git checkout).
    pub git_commit: String,
    /// `true` when the tree had uncommitted changes to tracked files at build time (`unknown` outside git).
    pub git_dirty: String,
    /// [`config_hash`] of the configuration that ran.
    pub config_hash: String,
}

impl Provenance {
    /// The provenance of a run of `cfg` with this build.
    ///
    /// # Errors
    /// As [`config_hash`].
    pub fn of(cfg: &SceneConfig) -> Result<Self, crate::CasesError> {
        Ok(Self {
            code: format!("{} {}", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION")),
            git_commit: env!("CAPILLARY_GIT_COMMIT").to_string(),
            git_dirty: env!("CAPILLARY_GIT_DIRTY").to_string(),
            config_hash: config_hash(cfg)?,
        })
    }

    /// One line for file headers: `capillary-cases 0.1.0, commit <sha>[ (dirty)], config fnv1a64:…`.
    pub fn line(&self) -> String {
        let dirty = match self.git_dirty.as_str() {
            "true" => " (dirty)",
            "false" => "",
            _ => " (dirty: unknown)",
        };
        format!(
            "{}, commit {}{}, config {}",
            self.code, self.git_commit, dirty, self.config_hash
        )
    }
}

/// One row of the parameter table in machine-readable form ([`crate::table::ParamRow`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResolvedParameter {
    /// Parameter name.
    pub name: String,
    /// Symbol.
    pub symbol: String,
    /// Value in SI (None if dimensionless only).
    pub si: Option<f64>,
    /// SI unit (empty for dimensionless).
    pub unit: String,
    /// Value in lattice units (None if not meaningful).
    pub lattice: Option<f64>,
    /// Dimensionless group name (None without one).
    pub group: Option<String>,
    /// Dimensionless group value.
    pub group_value: Option<f64>,
    /// Where the value comes from: the study, derived, an assumption, or the configuration.
    pub source: String,
}

/// The resolved parameter set of a run: the grid, the step count and every row of the parameter table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResolvedParameters {
    /// Lattice nodes `[nx, ny]`.
    pub nodes: [usize; 2],
    /// Steps to `run.t_end`.
    pub steps: u64,
    /// The rows of the parameter table, in its order.
    pub rows: Vec<ResolvedParameter>,
}

impl ResolvedParameters {
    /// The machine-readable form of a parameter table.
    pub fn of(table: &crate::table::ParameterTable) -> Self {
        Self {
            nodes: [table.nodes.0, table.nodes.1],
            steps: table.steps,
            rows: table
                .rows
                .iter()
                .map(|r| ResolvedParameter {
                    name: r.name.clone(),
                    symbol: r.symbol.to_string(),
                    si: r.si,
                    unit: r.unit.to_string(),
                    lattice: r.lattice,
                    group: r.group.map(|g| g.0.to_string()),
                    group_value: r.group.map(|g| g.1),
                    source: r.source.to_string(),
                })
                .collect(),
        }
    }
}

impl Provenance {
    /// The provenance of this build alone (no configuration: `config_hash` is `none`), for outputs that
    /// gather several runs such as a sweep overview.
    pub fn of_build() -> Self {
        Self {
            code: format!("{} {}", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION")),
            git_commit: env!("CAPILLARY_GIT_COMMIT").to_string(),
            git_dirty: env!("CAPILLARY_GIT_DIRTY").to_string(),
            config_hash: "none".into(),
        }
    }

    /// `key: value` pairs for file metadata (PNG tEXt chunks, VTK field data): `Software`, `Source commit`
    /// (with ` (dirty)` for a modified tree), `Config hash`.
    pub fn metadata(&self) -> [(&'static str, String); 3] {
        let dirty = match self.git_dirty.as_str() {
            "false" => "",
            "true" => " (dirty)",
            _ => " (dirty: unknown)",
        };
        [
            ("Software", self.code.clone()),
            ("Source commit", format!("{}{dirty}", self.git_commit)),
            ("Config hash", self.config_hash.clone()),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // FNV-1a 64-bit reference values (Fowler, Noll, Vo: the FNV test suite): "" and "a", "foobar".
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn config_hash_is_stable_and_changes_with_any_field() {
        let a = SceneConfig::from_toml_str(crate::DEFAULT_SCENE_TOML, "<embedded>").unwrap();
        let mut b = a.clone();
        assert_eq!(config_hash(&a).unwrap(), config_hash(&b).unwrap());
        b.run.seed += 1;
        assert_ne!(
            config_hash(&a).unwrap(),
            config_hash(&b).unwrap(),
            "a changed run.seed must change the hash"
        );
        let p = Provenance::of(&a).unwrap();
        assert!(p.line().contains(&p.config_hash) && p.code.starts_with("capillary-cases "));
        assert_eq!(p.metadata()[2].1, p.config_hash);
        assert_eq!(Provenance::of_build().git_commit, p.git_commit);
    }
}
