//! Output of a run: the directory layout, atomic writes, CSV/JSON/PNG/VTK writers.
//!
//! Layout of `out/<scene>/` (written by [`RunOutput`]):
//!
//! | file | content |
//! | --- | --- |
//! | `config.hash` | the [`crate::provenance::config_hash`] of the configuration the directory belongs to ([`crate::run::OWNER_FILE`]) |
//! | `config.toml` | the validated configuration, as run |
//! | `parameters.md`, `parameters.csv` | the Table-1-form parameter table ([`crate::table::ParameterTable`]) |
//! | `timeseries.csv` | `δp`, `r/H`, `N_L/N_L,0` against `t u_max/H` ([`crate::observables::TimeSeries::to_csv`]) |
//! | `summary.json` | [`crate::observables::Summary`]; its presence marks a finished case (sweeps skip it when `config.hash` matches) |
//! | `timeseries.{png,svg}`, `shapes.{png,svg}` | figures (`plot`, with the `plots` feature), redrawn by `capillary plot DIR` |
//! | `shapes.json` | the outline snapshots of the shape figure ([`figdata::ShapeRecord`]) |
//! | `vtk/fluid_<n>.vti`, `vtk/bodies_<n>.vtp`, `vtk/bonds_<n>.vtp`, `run.pvd` | VTK snapshots and their collection ([`vtk`], [`snapshot`]) |
//! | `provenance.json` | [`crate::provenance::Provenance`] of the run (covers `config.toml` and `timeseries.csv`) |
//! | `checkpoint.json` | last checkpoint, with the configuration hash and canonical configuration that wrote it |
//! | `config.hash` | the configuration hash this directory belongs to |
//!
//! Every file is written atomically ([`atomic::write_atomic`]). A directory belongs to one configuration: a run of
//! another configuration is refused, and a new run first removes the old run outputs
//! ([`crate::run::clear_run_outputs`]), so no stale figure, frame or summary is left (see [`crate::run`]).
//!
//! # Provenance
//! With [`RunOutput::with_provenance`], every output names the code version, git commit (and dirty flag) and
//! the configuration hash ([`crate::provenance`]): `summary.json` has a `provenance` object and the resolved
//! `parameters`; `parameters.md` starts with a `Provenance:` line and `parameters.csv` with a `# provenance:`
//! comment line; the PNG figures carry `tEXt` chunks `Software`, `Source commit` and `Config hash`
//! ([`png_with_text`]); the VTK files carry an XML comment and string field data ([`vtk`]).
//! `timeseries.csv` stays a plain CSV (its readers take the first line as the header): the sidecar
//! `provenance.json` covers it.

pub mod atomic;
pub mod figdata;
#[cfg(feature = "plots")]
pub mod plot;
pub mod snapshot;
pub mod vtk;

use crate::config::SceneConfig;
use crate::error::CasesError;
use crate::observables::{Summary, TimeSeries};
use crate::provenance::Provenance;
use crate::table::ParameterTable;
use std::path::{Path, PathBuf};

/// File name of the summary; its presence marks a finished run.
pub const SUMMARY_FILE: &str = "summary.json";

/// File name of the provenance sidecar.
pub const PROVENANCE_FILE: &str = "provenance.json";

/// Writer for one run directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunOutput {
    root: PathBuf,
    provenance: Option<Provenance>,
}

/// CRC-32 (ISO 3309 / ITU-T V.42, reflected polynomial 0xEDB88320), as PNG chunks use (PNG specification,
/// W3C 2003, §5.5 and Annex D).
fn crc32(parts: &[&[u8]]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for part in parts {
        for &b in *part {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xedb8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
    }
    !c
}

/// Adds `tEXt` chunks (keyword, text) right after the `IHDR` chunk of PNG bytes (PNG specification §11.3.4.3:
/// keyword of 1–79 Latin-1 characters, a zero byte, the text). Non-Latin-1 characters are replaced by `?`.
///
/// # Errors
/// [`CasesError::Output`] if `png` does not start with a PNG signature and an `IHDR` chunk, or a keyword is
/// empty or longer than 79 bytes.
pub fn png_with_text(png: &[u8], chunks: &[(&str, &str)]) -> Result<Vec<u8>, CasesError> {
    const SIG: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let bad = |m: String| CasesError::Output {
        what: "PNG metadata".into(),
        message: m,
    };
    // signature (8) + IHDR length (4) + type (4) + 13 data bytes + CRC (4)
    let ihdr_end = 8 + 4 + 4 + 13 + 4;
    if png.len() < ihdr_end || png[..8] != SIG || &png[12..16] != b"IHDR" {
        return Err(bad("not a PNG stream starting with IHDR".into()));
    }
    let latin1 = |s: &str| -> Vec<u8> {
        s.chars()
            .map(|c| {
                if (c as u32) < 256 {
                    c as u32 as u8
                } else {
                    b'?'
                }
            })
            .collect()
    };
    let mut out = Vec::with_capacity(
        png.len()
            + chunks
                .iter()
                .map(|(k, v)| k.len() + v.len() + 13)
                .sum::<usize>(),
    );
    out.extend_from_slice(&png[..ihdr_end]);
    for (k, v) in chunks {
        let key = latin1(k);
        if key.is_empty() || key.len() > 79 || key.contains(&0) {
            return Err(bad(format!(
                "tEXt keyword {k:?}: 1–79 Latin-1 characters, no NUL"
            )));
        }
        let mut data = key;
        data.push(0);
        data.extend(latin1(v).into_iter().filter(|b| *b != 0));
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        out.extend_from_slice(b"tEXt");
        out.extend_from_slice(&data);
        out.extend_from_slice(&crc32(&[b"tEXt", &data]).to_be_bytes());
    }
    out.extend_from_slice(&png[ihdr_end..]);
    Ok(out)
}

/// PNG bytes tagged with the provenance's metadata ([`Provenance::metadata`]), or unchanged without one.
///
/// # Errors
/// As [`png_with_text`].
pub fn png_with_provenance(png: &[u8], p: Option<&Provenance>) -> Result<Vec<u8>, CasesError> {
    match p {
        None => Ok(png.to_vec()),
        Some(p) => {
            let m = p.metadata();
            let chunks: Vec<(&str, &str)> = m.iter().map(|(k, v)| (*k, v.as_str())).collect();
            png_with_text(png, &chunks)
        }
    }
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
        Self {
            root: root.into(),
            provenance: None,
        }
    }

    /// The same writer, stamping every file it writes with `p` (module doc, "Provenance").
    pub fn with_provenance(mut self, p: Provenance) -> Self {
        self.provenance = Some(p);
        self
    }

    /// The provenance stamped on the outputs, if any.
    pub fn provenance(&self) -> Option<&Provenance> {
        self.provenance.as_ref()
    }

    /// Writes the sidecar `provenance.json` (nothing without a provenance).
    ///
    /// # Errors
    /// [`CasesError::Io`] or [`CasesError::Output`].
    pub fn write_provenance(&self) -> Result<(), CasesError> {
        let Some(p) = &self.provenance else {
            return Ok(());
        };
        let text = serde_json::to_string_pretty(p).map_err(|e| json_err(PROVENANCE_FILE, e))?;
        atomic::write_atomic(&self.path(PROVENANCE_FILE), text.as_bytes())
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

    /// Writes `parameters.md` and `parameters.csv`, each headed by the provenance line if there is one
    /// (`Provenance: …` in Markdown, a `# provenance: …` comment line in the CSV).
    ///
    /// # Errors
    /// [`CasesError::Io`].
    pub fn write_table(&self, table: &ParameterTable) -> Result<(), CasesError> {
        let (mut md, mut csv) = (String::new(), String::new());
        if let Some(p) = &self.provenance {
            md = format!("Provenance: {}\n\n", p.line());
            csv = format!("# provenance: {}\n", p.line());
        }
        md.push_str(&table.to_markdown());
        csv.push_str(&table.to_csv());
        atomic::write_atomic(&self.path("parameters.md"), md.as_bytes())?;
        atomic::write_atomic(&self.path("parameters.csv"), csv.as_bytes())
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
    #[cfg(feature = "plots")]
    pub fn write_time_series_png(&self, ts: &TimeSeries, title: &str) -> Result<(), CasesError> {
        plot::write_png(
            &self.path("timeseries.png"),
            &png_with_provenance(&plot::time_series_png(ts, title)?, self.provenance())?,
        )
    }

    /// Writes the shape-snapshot figure `shapes.png`.
    ///
    /// # Errors
    /// [`CasesError::Output`] or [`CasesError::Io`].
    #[cfg(feature = "plots")]
    pub fn write_shapes_png(
        &self,
        snaps: &[plot::ShapeSnapshot],
        length_ratio: f64,
        title: &str,
    ) -> Result<(), CasesError> {
        plot::write_png(
            &self.path("shapes.png"),
            &png_with_provenance(
                &plot::shapes_png(snaps, length_ratio, title)?,
                self.provenance(),
            )?,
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

    #[test]
    fn crc32_matches_the_standard_check_value() {
        // CRC-32/ISO-HDLC check value of "123456789" (the catalogue of parametrised CRC algorithms)
        assert_eq!(crc32(&[b"1234", b"56789"]), 0xcbf4_3926);
    }

    #[cfg(feature = "plots")]
    #[test]
    fn png_text_chunks_are_read_back_by_the_png_decoder() {
        let cfg =
            crate::config::SceneConfig::from_toml_str(crate::DEFAULT_SCENE_TOML, "<embedded>")
                .unwrap();
        let p = Provenance::of(&cfg).unwrap();
        let px = vec![200u8; 3 * 4 * 3];
        let plain = plot::encode_png(&px, 4, 3).unwrap();
        let tagged = png_with_provenance(&plain, Some(&p)).unwrap();
        // the png crate checks every chunk's CRC and parses tEXt (an independent reader)
        let dec = png::Decoder::new(std::io::Cursor::new(&tagged));
        let mut r = dec.read_info().unwrap();
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        r.next_frame(&mut buf).unwrap();
        assert_eq!(&buf[..px.len()], &px[..], "image data unchanged");
        let text: Vec<(String, String)> = r
            .info()
            .uncompressed_latin1_text
            .iter()
            .map(|t| (t.keyword.clone(), t.text.clone()))
            .collect();
        for (k, v) in p.metadata() {
            assert!(
                text.contains(&(k.to_string(), v.clone())),
                "tEXt {k} = {v} missing: {text:?}"
            );
        }
        assert!(png_with_text(&tagged[1..], &[("a", "b")]).is_err());
        assert!(png_with_text(&plain, &[("", "b")]).is_err());
    }
}
