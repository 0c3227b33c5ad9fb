//! The crate's error type, [`CasesError`].

use std::path::PathBuf;

/// Errors of configuration, output and scene stepping.
///
/// Configuration errors name the offending field (dotted TOML path), its value and the accepted range, so the CLI
/// can print them verbatim.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CasesError {
    /// A configuration value lies outside its accepted range.
    #[error("invalid value for `{field}` = {value}: {accepted}")]
    OutOfRange {
        /// Dotted path of the field in the TOML file (e.g. `particle.aspect_ratio`).
        field: String,
        /// The value as written (or derived).
        value: String,
        /// Accepted range or the reason it was rejected.
        accepted: String,
    },
    /// Two configuration sections contradict each other (e.g. a particle overlapping the cell).
    #[error("inconsistent configuration: {0}")]
    Inconsistent(String),
    /// The TOML text could not be parsed or has unknown keys (the message names the key and line).
    #[error("cannot parse {origin}: {message}")]
    Parse {
        /// File name or `<embedded>`.
        origin: String,
        /// Parser message, including the key and location.
        message: String,
    },
    /// Unit conversion rejected the lattice parameters.
    #[error("lattice parameters: {0}")]
    Units(#[from] lbm_core::units::UnitsError),
    /// An I/O operation failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// File concerned.
        path: PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
    /// Encoding an output format failed (CSV, JSON, PNG, plot drawing).
    #[error("cannot write {what}: {message}")]
    Output {
        /// What was being written.
        what: String,
        /// Underlying message.
        message: String,
    },
    /// A non-finite value appeared while stepping a scene.
    #[error("non-finite value at stage `{stage}` of step {step}")]
    NonFinite {
        /// Stage of [`crate::scene::Scene::step`] where it was detected.
        stage: &'static str,
        /// Step number.
        step: u64,
    },
    /// A physics crate reported an error: its typed error is the [`std::error::Error::source`], so a caller can
    /// match it (`CasesError::Physics { source: PhysicsError::Lbm(LbmError::MachNumber { .. }), .. }`) and the
    /// CLI's `--verbose` prints the chain.
    #[error("{stage}{}: {source}", body.as_ref().map_or(String::new(), |b| format!(" ({b})")))]
    Physics {
        /// Stage of the coupled step or part of the build where it happened (`"fluid"`, `"cell membrane"`, …).
        stage: &'static str,
        /// The body concerned, by name, when the error belongs to one.
        body: Option<String>,
        /// The physics crate's error.
        #[source]
        source: PhysicsError,
    },
    /// A postcondition of a stage of the coupled step does not hold ([`crate::coupler::Coupler::set_verify`]): a
    /// stage was skipped or did not do its work.
    #[error("stage `{stage}` of step {step}: {what}")]
    StageContract {
        /// The stage whose postcondition failed.
        stage: &'static str,
        /// Step number.
        step: u64,
        /// What does not hold.
        what: String,
    },
    /// A run stopped at a step: the error of that step, with the simulated time it happened at.
    #[error("stopped at step {step} (t·u_max/H = {t_star:.3}): {cause}{hint}")]
    Stopped {
        /// Steps completed before the failing one.
        step: u64,
        /// Simulated time t·u_max/H reached.
        t_star: f64,
        /// The error of the failing step.
        cause: Box<CasesError>,
        /// The run's explicit-coupling numbers nearest their limits and the fields that move them
        /// ([`crate::table::failure_hint`]; empty when none applies), starting with `"; "`.
        hint: String,
    },
    /// The requested scene name is not registered.
    #[error("unknown scene `{0}` (see `capillary scenes`)")]
    UnknownScene(String),
    /// An existing file or directory refuses the request: a checkpoint or an output directory of another
    /// configuration (the message lists the fields that differ), a corrupt checkpoint or cache file, a finished
    /// run asked to resume. Nothing was written.
    #[error("{path}: {reason}")]
    Refused {
        /// The file or directory concerned.
        path: PathBuf,
        /// Why, and what to do instead.
        reason: String,
    },
    /// The run was interrupted (SIGINT/SIGTERM through [`crate::run::RunOptions::stop`]) after finishing a step;
    /// a checkpoint and the time series up to that step were written.
    #[error(
        "interrupted at step {step} (t·u_max/H = {t_star:.4}); checkpoint written, continue with --resume"
    )]
    Interrupted {
        /// Steps completed.
        step: u64,
        /// Simulated time t·u_max/H reached.
        t_star: f64,
    },
    /// Runs of a multi-run job (a phase-diagram round) failed; the finished ones are kept, a rerun resumes.
    #[error("{job}: {} run(s) failed (rerun to resume): {}", failed.len(), failed.join("; "))]
    RunsFailed {
        /// The job and round.
        job: String,
        /// `name: error` of each failed run.
        failed: Vec<String>,
    },
}

/// The typed error of one of the five physics crates (the `source` of [`CasesError::Physics`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PhysicsError {
    /// lbm-core (fluid solver, boundaries, fields).
    #[error(transparent)]
    Lbm(#[from] lbm_core::LbmError),
    /// ibm-mls (interpolation, spreading, direct forcing).
    #[error(transparent)]
    Ibm(#[from] ibm_mls::IbmError),
    /// capillary-membrane (shapes, mechanics, contact).
    #[error(transparent)]
    Membrane(#[from] membrane::MembraneError),
    /// capillary-rigid-body.
    #[error(transparent)]
    Rigid(#[from] rigid_body::RigidBodyError),
    /// adhesion-kinetics (bonds, rate laws).
    #[error(transparent)]
    Adhesion(#[from] adhesion_kinetics::AdhesionError),
    /// A checkpointed body state that does not deserialize.
    #[error(transparent)]
    State(#[from] serde_json::Error),
}

impl CasesError {
    /// [`CasesError::Physics`] at `stage`, no body named.
    pub fn physics(stage: &'static str, source: impl Into<PhysicsError>) -> Self {
        CasesError::Physics {
            stage,
            body: None,
            source: source.into(),
        }
    }

    /// Names the body of a [`CasesError::Physics`] or [`CasesError::NonFinite`] error (other errors unchanged).
    #[must_use]
    pub fn in_body(self, name: &str) -> Self {
        match self {
            CasesError::Physics { stage, source, .. } => CasesError::Physics {
                stage,
                body: Some(name.to_owned()),
                source,
            },
            other => other,
        }
    }
}

macro_rules! physics_from {
    ($($t:ty => $stage:literal),* $(,)?) => {$(
        impl From<$t> for CasesError {
            fn from(e: $t) -> Self {
                CasesError::physics($stage, e)
            }
        }
    )*};
}
physics_from!(
    lbm_core::LbmError => "lbm-core",
    ibm_mls::IbmError => "ibm-mls",
    membrane::MembraneError => "membrane",
    rigid_body::RigidBodyError => "rigid-body",
    adhesion_kinetics::AdhesionError => "adhesion-kinetics",
);

/// Formats a number for messages in scientific notation with at most 6 significant digits, trailing zeros
/// dropped: `1e300`, `2.5e-6`, `1.2e-6`, `NaN`, `inf`.
pub fn sci(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let s = format!("{x:.5e}");
    match s.split_once('e') {
        Some((m, e)) => {
            let m = if m.contains('.') {
                m.trim_end_matches('0').trim_end_matches('.')
            } else {
                m
            };
            format!("{m}e{e}")
        }
        None => s,
    }
}

impl CasesError {
    /// Shorthand for [`CasesError::OutOfRange`].
    pub fn range(
        field: impl Into<String>,
        value: impl ToString,
        accepted: impl Into<String>,
    ) -> Self {
        CasesError::OutOfRange {
            field: field.into(),
            value: value.to_string(),
            accepted: accepted.into(),
        }
    }

    /// Wraps an I/O error with its path.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        CasesError::Io {
            path: path.into(),
            source,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::sci;

    #[test]
    fn sci_prints_at_most_six_significant_digits() {
        assert_eq!(sci(1e300), "1e300");
        assert_eq!(sci(1e-300), "1e-300");
        assert_eq!(sci(2.5e-6), "2.5e-6");
        assert_eq!(sci(0.1 + 0.2), "3e-1");
        assert_eq!(sci(1.0 / 3.0), "3.33333e-1");
        assert_eq!(sci(f64::NAN), "NaN");
        assert_eq!(sci(-f64::INFINITY), "-inf");
    }
}
