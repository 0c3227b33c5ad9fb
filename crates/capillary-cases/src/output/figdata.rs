//! The data a run's figures are drawn from, in files, so that `capillary plot DIR` can redraw them:
//! `shapes.json` (the outline snapshots of the shape figure, [`ShapeRecord`]) and the reader of `timeseries.csv`
//! ([`read_time_series`], the inverse of [`TimeSeries::to_csv`]).

use super::atomic::write_atomic;
use crate::error::CasesError;
use crate::observables::{Sample, TimeSeries};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// File name of the outline snapshots in a run directory.
pub const SHAPES_FILE: &str = "shapes.json";

/// Body outlines at one time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutlineSnapshot {
    /// Advective time `t·u_max/H` \[–\].
    pub t_star: f64,
    /// Closed outlines, one per body in [`ShapeRecord::bodies`] order, vertices `(x, y)/H` \[–\].
    pub outlines: Vec<Vec<[f64; 2]>>,
}

/// Contents of `shapes.json`: the outline snapshots of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapeRecord {
    /// Body names in outline order (`"cell"`, `"particle"`).
    pub bodies: Vec<String>,
    /// Channel length `L/H` \[–\].
    pub length_ratio: f64,
    /// The run's `run.t_end` \[t·u_max/H\].
    pub t_end: f64,
    /// Snapshots in time order.
    pub snapshots: Vec<OutlineSnapshot>,
}

impl ShapeRecord {
    /// Writes `dir/shapes.json` atomically.
    ///
    /// # Errors
    /// [`CasesError::Output`] or [`CasesError::Io`].
    pub fn write(&self, dir: &Path) -> Result<(), CasesError> {
        let text = serde_json::to_string(self).map_err(|e| CasesError::Output {
            what: SHAPES_FILE.into(),
            message: e.to_string(),
        })?;
        write_atomic(&dir.join(SHAPES_FILE), text.as_bytes())
    }

    /// Reads `dir/shapes.json` (`Ok(None)` if the file does not exist).
    ///
    /// # Errors
    /// [`CasesError::Io`] or [`CasesError::Parse`] for an unreadable or malformed file.
    pub fn read(dir: &Path) -> Result<Option<Self>, CasesError> {
        let p = dir.join(SHAPES_FILE);
        if !p.is_file() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&p).map_err(|e| CasesError::io(&p, e))?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| CasesError::Parse {
                origin: p.display().to_string(),
                message: e.to_string(),
            })
    }
}

/// Reads a `timeseries.csv` written by [`TimeSeries::to_csv`] (columns found by their header names; an empty
/// field is an absent value).
///
/// # Errors
/// [`CasesError::Io`]; [`CasesError::Parse`] naming the line and column of a malformed value or a missing
/// `step`/`t_star` column.
pub fn read_time_series(path: &Path) -> Result<TimeSeries, CasesError> {
    let text = std::fs::read_to_string(path).map_err(|e| CasesError::io(path, e))?;
    parse_time_series(&text, &path.display().to_string())
}

/// Parses the text of a `timeseries.csv` ([`read_time_series`]); `origin` names it in errors.
///
/// # Errors
/// [`CasesError::Parse`].
pub fn parse_time_series(text: &str, origin: &str) -> Result<TimeSeries, CasesError> {
    let perr = |message: String| CasesError::Parse {
        origin: origin.to_string(),
        message,
    };
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| perr("empty file".into()))?
        .split(',')
        .map(str::trim)
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    let (Some(i_step), Some(i_t)) = (col("step"), col("t_star")) else {
        return Err(perr(format!(
            "header `{}` lacks the `step` and `t_star` columns",
            header.join(",")
        )));
    };
    let opt_cols = [
        "delta_p",
        "r_over_h",
        "n_l",
        "cell_x",
        "cell_y",
        "particle_x",
        "particle_y",
    ]
    .map(col);
    let mut ts = TimeSeries::default();
    for (k, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let lineno = k + 2;
        let num = |i: Option<usize>, name: &str| -> Result<Option<f64>, CasesError> {
            match i.and_then(|i| f.get(i)).copied() {
                None | Some("") => Ok(None),
                Some(s) => s.parse::<f64>().map(Some).map_err(|_| {
                    perr(format!(
                        "line {lineno}, column `{name}`: `{s}` is not a number"
                    ))
                }),
            }
        };
        let step = f
            .get(i_step)
            .and_then(|s| s.parse::<u64>().ok())
            .ok_or_else(|| perr(format!("line {lineno}: `step` is not an integer")))?;
        let t_star = num(Some(i_t), "t_star")?
            .ok_or_else(|| perr(format!("line {lineno}: `t_star` is empty")))?;
        let [dp, r, nl, cx, cy, px, py] = opt_cols;
        let pair = |a: Option<f64>, b: Option<f64>| a.zip(b).map(|(a, b)| [a, b]);
        ts.push(Sample {
            step,
            t_star,
            delta_p: num(dp, "delta_p")?,
            r_over_h: num(r, "r_over_h")?,
            n_l: num(nl, "n_l")?,
            cell_center: pair(num(cx, "cell_x")?, num(cy, "cell_y")?),
            particle_center: pair(num(px, "particle_x")?, num(py, "particle_y")?),
        });
    }
    Ok(ts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_series_csv_round_trips() {
        let mut ts = TimeSeries::default();
        for k in 0..5 {
            ts.push(Sample {
                step: k * 10,
                t_star: k as f64 * 0.125,
                delta_p: Some(0.01 * k as f64),
                r_over_h: (k > 1).then_some(1.0 / (1.0 + k as f64)),
                n_l: None,
                cell_center: Some([0.5 + k as f64, 0.5]),
                particle_center: None,
            });
        }
        let back = parse_time_series(&ts.to_csv(), "t").unwrap();
        // to_csv writes 10 significant digits: equal to 1e-9 relative
        assert_eq!(back.samples.len(), 5);
        for (a, b) in ts.samples.iter().zip(&back.samples) {
            assert_eq!(a.step, b.step);
            assert!((a.t_star - b.t_star).abs() < 1e-12);
            assert_eq!(a.r_over_h.is_some(), b.r_over_h.is_some());
            assert!((a.delta_p.unwrap() - b.delta_p.unwrap()).abs() < 1e-12);
            assert_eq!(b.n_l, None);
            assert!((a.cell_center.unwrap()[0] - b.cell_center.unwrap()[0]).abs() < 1e-9);
        }
        let e = parse_time_series("step,t_star,delta_p\n1,0.1,abc\n", "ts.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("ts.csv") && e.contains("line 2") && e.contains("delta_p"),
            "{e}"
        );
        assert!(parse_time_series("a,b\n", "x").is_err());
    }
}
