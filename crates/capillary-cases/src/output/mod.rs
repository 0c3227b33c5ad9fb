//! Output of a run: the directory layout, atomic writes, CSV/JSON/PNG/VTK writers.
//!
//! Layout of `out/<scene>/` (written by [`RunOutput`]):
//!
//! | file | content |
//! | --- | --- |
//! | `config.toml` | the validated configuration, as run |
//! | `parameters.md`, `parameters.csv` | the Table-1-form parameter table ([`crate::table::ParameterTable`]) |
//! | `timeseries.csv` | `δp`, `r/H`, `N_L/N_L,0` against `t u_max/H` ([`crate::observables::TimeSeries::to_csv`]) |
//! | `summary.json` | [`crate::observables::Summary`]; its presence marks a finished case (sweeps skip it) |
//! | `timeseries.{png,svg}`, `shapes.{png,svg}` | figures ([`plot`]), redrawn by `capillary plot DIR` |
//! | `shapes.json` | the outline snapshots of the shape figure ([`figdata::ShapeRecord`]) |
//! | `vtk/fluid_<n>.vti`, `vtk/bodies_<n>.vtp`, `run.pvd` | VTK snapshots and their collection ([`vtk`]) |
//! | `checkpoint.json` | last checkpoint |
//!
//! Every file is written atomically ([`atomic::write_atomic`]).

pub mod atomic;
pub mod figdata;
pub mod plot;
pub mod vtk;

use crate::config::SceneConfig;
use crate::error::CasesError;
use crate::observables::{Summary, TimeSeries};
use crate::table::ParameterTable;
use std::path::{Path, PathBuf};

/// File name of the summary; its presence marks a finished run.
pub const SUMMARY_FILE: &str = "summary.json";

/// Writer for one run directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunOutput {
    root: PathBuf,
}

fn json_err(what: &str, e: serde_json::Error) -> CasesError {
    CasesError::Output {
        what: what.into(),
        message: e.to_string(),
    }
}

impl RunOutput {
    /// A writer rooted at `root` (created lazily by the first write).
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self { root: root.into() }
    }

    /// Root directory.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Path of a file in the run directory.
    pub fn path(&self, name: &str) -> PathBuf {
        self.root.join(name)
    }

    /// Whether the run has finished (its summary exists).
    pub fn is_finished(&self) -> bool {
        self.path(SUMMARY_FILE).is_file()
    }

    /// Writes `config.toml`.
    ///
    /// # Errors
    /// [`CasesError::Io`] or [`CasesError::Output`].
    pub fn write_config(&self, cfg: &SceneConfig) -> Result<(), CasesError> {
        atomic::write_atomic(&self.path("config.toml"), cfg.to_toml_string()?.as_bytes())
    }

    /// Writes `parameters.md` and `parameters.csv`.
    ///
    /// # Errors
    /// [`CasesError::Io`].
    pub fn write_table(&self, table: &ParameterTable) -> Result<(), CasesError> {
        atomic::write_atomic(&self.path("parameters.md"), table.to_markdown().as_bytes())?;
        atomic::write_atomic(&self.path("parameters.csv"), table.to_csv().as_bytes())
    }

    /// Writes `timeseries.csv`.
    ///
    /// # Errors
    /// [`CasesError::Io`].
    pub fn write_time_series(&self, ts: &TimeSeries) -> Result<(), CasesError> {
        atomic::write_atomic(&self.path("timeseries.csv"), ts.to_csv().as_bytes())
    }

    /// Writes `summary.json` (pretty JSON).
    ///
    /// # Errors
    /// [`CasesError::Io`] or [`CasesError::Output`].
    pub fn write_summary(&self, s: &Summary) -> Result<(), CasesError> {
        let text = serde_json::to_string_pretty(s).map_err(|e| json_err("summary.json", e))?;
        atomic::write_atomic(&self.path(SUMMARY_FILE), text.as_bytes())
    }

    /// Reads `summary.json` back.
    ///
    /// # Errors
    /// [`CasesError::Io`] or [`CasesError::Output`].
    pub fn read_summary(&self) -> Result<Summary, CasesError> {
        let p = self.path(SUMMARY_FILE);
        let text = std::fs::read_to_string(&p).map_err(|e| CasesError::io(&p, e))?;
        serde_json::from_str(&text).map_err(|e| json_err("summary.json", e))
    }

    /// Writes the time-series figure `timeseries.png`.
    ///
    /// # Errors
    /// [`CasesError::Output`] or [`CasesError::Io`].
    pub fn write_time_series_png(&self, ts: &TimeSeries, title: &str) -> Result<(), CasesError> {
        plot::write_png(
            &self.path("timeseries.png"),
            &plot::time_series_png(ts, title)?,
        )
    }

    /// Writes the shape-snapshot figure `shapes.png`.
    ///
    /// # Errors
    /// [`CasesError::Output`] or [`CasesError::Io`].
    pub fn write_shapes_png(
        &self,
        snaps: &[plot::ShapeSnapshot],
        length_ratio: f64,
        title: &str,
    ) -> Result<(), CasesError> {
        plot::write_png(
            &self.path("shapes.png"),
            &plot::shapes_png(snaps, length_ratio, title)?,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observables::Sample;

    #[test]
    fn summary_round_trips_through_json_and_marks_finished() {
        let dir = std::env::temp_dir().join(format!("capillary-out-{}", std::process::id()));
        let out = RunOutput::new(&dir);
        assert!(!out.is_finished());
        let mut ts = TimeSeries::default();
        ts.push(Sample {
            step: 3,
            t_star: 0.1,
            delta_p: Some(0.01),
            r_over_h: None,
            n_l: Some(1.0),
            cell_center: Some([0.5, 0.5]),
            particle_center: None,
        });
        let s = ts.summary("case");
        out.write_summary(&s).unwrap();
        out.write_time_series(&ts).unwrap();
        assert!(out.is_finished());
        assert_eq!(out.read_summary().unwrap(), s);
        let csv = std::fs::read_to_string(out.path("timeseries.csv")).unwrap();
        assert!(csv.starts_with("step,t_star,delta_p"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
